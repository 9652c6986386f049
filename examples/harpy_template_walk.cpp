// harpy_template_walk [--help]: the Harpy-class biped on its pinned foot through the VLIP template
// (docs/harpy.md): the decoupling matrix with the torso's yaw held and left free, then the first
// walks (how many steps, how and when each ended). Prints the numbers docs/harpy.md quotes.
#include <cstdio>
#include <cstring>
#include <random>
#include <map>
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

/// The walk from the gait's first state (the free yaw's embedding unless `yaw`).
TemplateWalkResult walk(const Model& m, const Relabeling& rl, const TemplateGait& g, bool yaw, double mu,
                        double speed_share) {
  const TemplateEmbedding e = embedding(m, yaw);
  Eigen::VectorXd guess = Eigen::Map<const Eigen::VectorXd>(m.closed_configuration.data(), m.nq), q, qd;
  guess(m.coordinate("left_knee")) = guess(m.coordinate("right_knee")) = 0.3;
  templateInitialState(m, e, g, guess, q, qd);
  TemplateWalkConfig cfg;
  cfg.mu = mu;
  cfg.speed_share = speed_share;
  cfg.t_end = 6;
  return walkTemplate(m, e, g, rl, cfg, q, qd);
}

/// Random gaits (height, lateral distance, speed, step time, thrust share drawn from the ranges
/// printed) at μ 0.6, with and without the speed loop: the falls of each by kind.
void family(const Model& m, const Model& v, const Relabeling& rl, unsigned seed, int count) {
  std::printf("family  seed %u, %d gaits: height [0.45, 0.52] m, lateral [0.03, 0.08] m, speed [0.1, 0.4] m/s, "
              "step time [0.28, 0.42] s, thrust share [0.25, 0.4]; mu 0.6, 6 s\n", seed, count);
  for (const double share : {TemplateWalkConfig().speed_share, 0.0}) {
    std::map<std::string, int> falls;
    int fell = 0;
    double worst_ratio = 0;
    std::mt19937 rng(seed);  // the same gaits for both
    for (int k = 0; k < count; ++k) {
      auto pick = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
      TemplateGaitSpec spec;
      spec.vlip = {pick(0.45, 0.52), pick(0.03, 0.08), pick(0.1, 0.4), pick(0.28, 0.42), 10};
      spec.thrust_share = pick(0.25, 0.4);
      const TemplateWalkResult r = walk(m, rl, designTemplateGait(v, m, spec), false, 0.6, share);
      if (r.fell()) {
        ++fell;
        ++falls[toString(r.status)];
      } else {
        worst_ratio = std::max(worst_ratio, r.max_friction_ratio);
      }
    }
    std::printf("family  %-15s falls %d of %d", share > 0 ? "speed loop" : "no speed loop", fell, count);
    for (const auto& [kind, n] : falls) std::printf("; %s %d", kind.c_str(), n);
    std::printf("; the walks' max friction ratio %.3f\n", worst_ratio);
  }
}

int main(int argc, char** argv) {
  if (argc > 1 && (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h"))) {
    std::printf("harpy_template_walk [--family [--seed N]]: Harpy through the VLIP template on the pinned foot\n"
                "(docs/harpy.md); --family walks 40 random gaits with and without the speed loop\n");
    return 0;
  }
  const bool family_run = argc > 1 && !std::strcmp(argv[1], "--family");
  const bool seeded = family_run && argc == 4 && !std::strcmp(argv[2], "--seed") &&
                      std::strspn(argv[3], "0123456789") == std::strlen(argv[3]) && *argv[3];
  if (argc > 1 && !(family_run && (argc == 2 || seeded))) {
    std::fprintf(stderr, "harpy_template_walk: unknown arguments; usage: harpy_template_walk [--family [--seed N]]\n");
    return 2;
  }
  const Model m = harpy(), v = vlip();
  if (family_run) {
    family(m, v, relabeling(m), seeded ? unsigned(std::stoul(argv[3])) : 1u, 40);
    return 0;
  }
  for (const bool yaw : {true, false})
    for (const double pitch : {0.0, 0.5}) decoupling(m, yaw, pitch);

  const Relabeling rl = relabeling(m);
  TemplateGaitSpec spec;
  spec.vlip = {0.5, 0.05, 0.25, 0.35, 10};  // height, lateral, speed, step time, Bezier degree
  const TemplateGait g = designTemplateGait(v, m, spec);
  struct Case {
    const char* name;
    bool yaw;
    double mu, speed_share;
  };
  const double loop = TemplateWalkConfig().speed_share;
  for (const Case& c : {Case{"yaw free, mu 0.7", false, 0.7, loop}, Case{"yaw free, mu 0.5", false, 0.5, loop},
                        Case{"no speed loop, mu 0.7", false, 0.7, 0}, Case{"no speed loop, mu inf", false, 1e9, 0},
                        Case{"yaw held, mu 0.7", true, 0.7, loop}}) {
    const TemplateWalkResult r = walk(m, rl, g, c.yaw, c.mu, c.speed_share);
    std::string steps;
    const std::size_t ns = r.step_times.size();
    for (std::size_t k = 0; k < ns; ++k)
      if (k < 4 || k + 1 == ns) {
        char one[16];
        std::snprintf(one, sizeof one, " %.3f", r.step_times[k] - (k ? r.step_times[k - 1] : 0.0));
        steps += (k > 4 && k + 1 == ns ? " ..." : "") + std::string(one);
      }
    std::printf("walk  %-22s steps %2d, %s at t = %.3f s; max |y| %.4f, max friction ratio %.3f, min normal force "
                "%.1f N, inputs at a limit in %.0f %% of periods; step times%s s\n",
                c.name, r.steps, r.fell() ? toString(r.status) : "t_end reached", r.t, r.max_output_error,
                r.max_friction_ratio, r.min_normal_force, 100 * r.saturated_fraction, steps.c_str());
  }
  return 0;
}
