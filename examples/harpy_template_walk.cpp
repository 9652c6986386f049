// harpy_template_walk [--help]: the Harpy-class biped on its pinned foot through the VLIP template
// (docs/harpy.md): the decoupling matrix with the torso's yaw held and left free, then the first
// walks (how many steps, how and when each ended). Prints the numbers docs/harpy.md quotes.
#include <cstdio>
#include <cstring>
#include <string>

#include "primer/hzd/task_space_law.hpp"
#include "primer/hzd/template_gait.hpp"
#include "primer/model/robots.hpp"
#include "primer/sim/template_walker.hpp"

using namespace primer;

namespace {

TemplateEmbedding embedding(const Model& m, bool yaw) {
  return makeTemplateEmbedding(m, EmbeddingOptions{"torso", yaw, {{"right_foot", Eigen::Vector3d(0, 0, -0.027)}},
                                                   {"left_thruster_pitch", "right_thruster_pitch"}});
}

Relabeling relabeling(const Model& m) {
  std::vector<std::pair<std::string, std::string>> swaps;
  for (const char* j : {"hip_roll", "hip_pitch", "knee", "tarsus", "thruster_pitch"})
    swaps.push_back({std::string("left_") + j, std::string("right_") + j});
  return Relabeling::make(m, swaps, {"left_hip_roll", "right_hip_roll"}, "right_foot", {0, 0, -0.027});
}

/// The decoupling matrix's smallest singular value and the output row that dominates its
/// direction, at a pose with the swing foot lifted and the thrusters at `pitch`.
void decoupling(const Model& m, bool yaw, double pitch) {
  const TemplateEmbedding e = embedding(m, yaw);
  TaskLawData w(m, e);
  Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(m.closed_configuration.data(), m.nq);
  q(m.coordinate("right_hip_pitch")) = 0.3;
  q(m.coordinate("right_knee")) = 0.6;
  q(m.coordinate("left_thruster_pitch")) = q(m.coordinate("right_thruster_pitch")) = pitch;
  q = closeLoops(m, q);
  if (taskSpaceOutputs(m, e, w, q, Eigen::VectorXd::Zero(m.nq)) != Status::Ok) return;
  OutputReference ref(e.size());
  ref.yd = w.outputs.h;
  Eigen::VectorXd u(m.nu());
  const Eigen::MatrixXd K = Eigen::MatrixXd::Identity(e.size(), e.size());
  taskSpaceInput(e, w, ref, K, K, Eigen::VectorXd::Zero(m.nq), u);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(w.A, Eigen::ComputeFullU);
  const int last = int(svd.singularValues().size()) - 1;
  Eigen::Index row;
  svd.matrixU().col(last).cwiseAbs().maxCoeff(&row);
  std::printf("decoupling  yaw %-5s thruster pitch %.1f: %2d x %2d, smallest singular value %.3g (%.0f %% %s)\n",
              yaw ? "held" : "free", pitch, int(w.A.rows()), int(w.A.cols()), svd.singularValues()(last),
              100 * std::abs(svd.matrixU()(row, last)), e.names[std::size_t(row)].c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h"))) {
    std::printf("harpy_template_walk: Harpy through the VLIP template on the pinned foot (docs/harpy.md)\n");
    return 0;
  }
  const Model m = harpy(), v = vlip();
  for (const bool yaw : {true, false})
    for (const double pitch : {0.0, 0.5}) decoupling(m, yaw, pitch);

  const Relabeling rl = relabeling(m);
  TemplateGaitSpec spec;
  spec.vlip = {0.5, 0.05, 0.25, 0.35, 10};  // height, lateral, speed, step time, Bezier degree
  const TemplateGait g = designTemplateGait(v, m, spec);
  struct Case {
    const char* name;
    bool yaw;
    double mu;
  };
  for (const Case& c : {Case{"yaw free, mu 0.7", false, 0.7}, Case{"yaw free, mu unbounded", false, 1e9},
                        Case{"yaw held, mu 0.7", true, 0.7}}) {
    const TemplateEmbedding e = embedding(m, c.yaw);
    Eigen::VectorXd guess = Eigen::Map<const Eigen::VectorXd>(m.closed_configuration.data(), m.nq), q, qd;
    guess(m.coordinate("left_knee")) = guess(m.coordinate("right_knee")) = 0.3;
    templateInitialState(m, e, g, guess, q, qd);
    TemplateWalkConfig cfg;
    cfg.mu = c.mu;
    cfg.t_end = 6;
    const TemplateWalkResult r = walkTemplate(m, e, g, rl, cfg, q, qd);
    std::printf("walk  %-24s steps %d, %s at t = %.3f s; max |y| %.4f, max friction ratio %.3f, min normal force "
                "%.1f N, inputs at a limit in %.0f %% of periods\n",
                c.name, r.steps, r.fell() ? toString(r.status) : "t_end reached", r.t, r.max_output_error,
                r.max_friction_ratio, r.min_normal_force, 100 * r.saturated_fraction);
  }
  return 0;
}
