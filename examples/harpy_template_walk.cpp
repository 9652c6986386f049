// harpy_template_walk [--help] [--family [--seed N] [--seconds S] [--inertia-error E] [--sensor Q,DQ,D]
//   [--heading-share H]]:
// the Harpy-class biped on its pinned foot through the VLIP template (docs/harpy.md): the decoupling
// matrix with the torso's yaw held and left free, the walks with and without the thrusters' loops
// (how many steps, how and when each ended) and the walking orbit's Poincaré map; --family: the
// loops' paired ablation on random gaits, on a plant with inertia error and a noisy, late sensor if
// asked. Prints the numbers docs/harpy.md quotes.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <random>
#include <map>
#include <string>

#include "primer/hzd/harpy_template.hpp"
#include "primer/hzd/task_space_law.hpp"
#include "primer/hzd/template_gait.hpp"
#include "primer/model/robots.hpp"
#include "primer/sim/template_poincare.hpp"
#include "primer/sim/template_walker.hpp"

using namespace primer;

namespace {

/// The decoupling matrix's smallest singular value and the output row that dominates its
/// direction, at a pose with the swing foot lifted and the thrusters at `pitch`.
void decoupling(const Model& m, bool yaw, double pitch) {
  const TemplateEmbedding e = harpyEmbedding(m, yaw);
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

/// The thrusters' loops a walk runs (TemplateWalkConfig's shares; 0: off).
struct Loops {
  const char* name;
  double speed, heading;
};
const Loops kBoth{"speed + heading", 0.25, 0.125}, kSpeed{"speed only", 0.25, 0}, kNone{"no loops", 0, 0};

TemplateWalkConfig config(const Loops& l, double mu) {
  TemplateWalkConfig cfg;
  cfg.mu = mu;
  cfg.control.speed_share = l.speed;
  cfg.control.heading_share = l.heading;
  cfg.t_end = 6;
  return cfg;
}

TemplateWalkResult walk(const Model& m, const Relabeling& rl, const TemplateGait& g, bool yaw,
                        const TemplateWalkConfig& cfg) {
  const TemplateEmbedding e = harpyEmbedding(m, yaw);
  Eigen::VectorXd q, qd;
  harpyFirstState(m, e, g, q, qd);
  return walkTemplate(m, e, g, rl, cfg, q, qd);
}

/// The walk's Poincaré map (template_poincare.hpp): its fixed point from the state after 12 steps,
/// the step time there and the largest eigenvalues' moduli of its Jacobian.
void poincare(const Model& m, const Relabeling& rl, const TemplateGait& g, const Loops& l) {
  const TemplateEmbedding e = harpyEmbedding(m, false);
  Eigen::VectorXd q, qd;
  harpyFirstState(m, e, g, q, qd);
  const TemplateOrbit o = templateOrbit(m, e, g, rl, config(l, 1e9), q, qd, 12, 4);
  if (o.status != Status::Ok) {
    std::printf("poincare  %-15s no orbit (%s, residual %.2g)\n", l.name, toString(o.status), o.residual);
    return;
  }
  const Eigen::VectorXcd& ev = o.eigenvalues;
  std::vector<double> mod;
  for (Eigen::Index k = 0; k < ev.size(); ++k) mod.push_back(std::abs(ev(k)));
  std::sort(mod.rbegin(), mod.rend());
  std::printf("poincare  %-15s fixed point (residual %.1e), step time %.4f s, largest |eigenvalues| %.3f %.3f %.3f "
              "(%d of them): %s\n",
              l.name, o.residual, o.step_time, mod[0], mod[1], mod[2], int(mod.size()), mod[0] < 1 ? "stable" : "unstable");
}

/// Random gaits (height, lateral distance, speed, step time, thrust share drawn from the ranges
/// printed) at μ 0.6, with each set of the thrusters' loops: the falls of each by kind.
/// How the family's plant differs from the controller's model and measurement.
struct PlantError {
  double inertia = 0;  ///< perturbInertia's fraction, a seed per gait
  SensorSpec sensor;
};

void family(const Model& m, const Model& v, const Relabeling& rl, unsigned seed, int count, double seconds,
            const PlantError& plant, double heading_share) {
  std::printf("family  seed %u, %d gaits: height [0.45, 0.52] m, lateral [0.03, 0.08] m, speed [0.1, 0.4] m/s, "
              "step time [0.28, 0.42] s, thrust share [0.25, 0.4]; mu 0.6, %g s; inertia error %g, sensor noise %g rad, "
              "%g rad/s, delay %g s; heading share %g\n", seed, count, seconds, plant.inertia, plant.sensor.noise_q,
              plant.sensor.noise_dq, plant.sensor.delay, heading_share);
  const Loops both{kBoth.name, kBoth.speed, heading_share};
  for (const Loops& l : {both, kSpeed, kNone}) {
    std::map<std::string, int> falls;
    int fell = 0;
    double worst_ratio = 0;
    std::mt19937 rng(seed);  // the same gaits for each
    for (int k = 0; k < count; ++k) {
      auto pick = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
      TemplateGaitSpec spec;
      spec.vlip = {pick(0.45, 0.52), pick(0.03, 0.08), pick(0.1, 0.4), pick(0.28, 0.42), 10};
      spec.thrust_share = pick(0.25, 0.4);
      TemplateWalkConfig cfg = config(l, 0.6);
      cfg.t_end = seconds;
      cfg.inertia_error = plant.inertia;
      cfg.inertia_seed = 1000u * seed + unsigned(k);
      cfg.sensor = plant.sensor;
      cfg.sensor.seed = 1000u * seed + unsigned(k);
      const TemplateWalkResult r = walk(m, rl, designTemplateGait(v, m, spec), false, cfg);
      if (r.fell()) {
        ++fell;
        ++falls[toString(r.status)];
      } else {
        worst_ratio = std::max(worst_ratio, r.max_friction_ratio);
      }
    }
    std::printf("family  %-15s falls %2d of %d", l.name, fell, count);
    for (const auto& [kind, n] : falls) std::printf("; %s %d", kind.c_str(), n);
    std::printf("; the walks' max friction ratio %.3f\n", worst_ratio);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h"))) {
    std::printf("harpy_template_walk [--family [--seed N] [--seconds S] [--inertia-error E]\n"
                "  [--sensor NOISE_Q,NOISE_DQ,DELAY] [--heading-share H]]: Harpy through the VLIP template on the\n"
                "pinned foot (docs/harpy.md); --family walks 40 random gaits for S s (6) with each set of the\n"
                "thrusters' loops (the heading's at H of omega), the plant's inertias perturbed by up to E and the\n"
                "state measured with that noise and delay\n");
    return 0;
  }
  // --family [--seed N] [--seconds S] [--inertia-error E] [--sensor NOISE_Q,NOISE_DQ,DELAY]
  const bool family_run = argc > 1 && !std::strcmp(argv[1], "--family");
  unsigned seed = 1;
  double seconds = 6;
  PlantError plant;
  double heading_share = kBoth.heading;
  bool ok = argc == 1 || family_run;
  const auto number = [](const char* a, double& x) {
    char* end = nullptr;
    x = std::strtod(a, &end);
    return end != a && *end == 0 && std::isfinite(x) && x >= 0;
  };
  for (int i = 2; ok && i < argc; i += 2) {
    double x = 0;
    const char* a = i + 1 < argc ? argv[i + 1] : "";
    if (!std::strcmp(argv[i], "--seed") && number(a, x) && x == std::floor(x)) seed = unsigned(x);
    else if (!std::strcmp(argv[i], "--seconds") && number(a, x) && x > 0) seconds = x;
    else if (!std::strcmp(argv[i], "--inertia-error") && number(a, x) && x < 1) plant.inertia = x;
    else if (!std::strcmp(argv[i], "--heading-share") && number(a, x)) heading_share = x;
    else if (!std::strcmp(argv[i], "--sensor")) {
      double v3[3];
      std::string rest = a;
      for (int k = 0; k < 3 && ok; ++k) {
        const std::size_t comma = rest.find(',');
        ok = (k < 2) == (comma != std::string::npos) && number(rest.substr(0, comma).c_str(), v3[k]);
        rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
      }
      plant.sensor.noise_q = v3[0];
      plant.sensor.noise_dq = v3[1];
      plant.sensor.delay = v3[2];
    } else ok = false;
  }
  if (!ok) {
    std::fprintf(stderr, "harpy_template_walk: bad arguments; usage: harpy_template_walk [--family [--seed N] "
                         "[--seconds S] [--inertia-error E] [--sensor NOISE_Q,NOISE_DQ,DELAY] [--heading-share H]]\n");
    return 2;
  }
  const Model m = harpy(), v = vlip();
  if (family_run) {
    family(m, v, harpyRelabeling(m), seed, 40, seconds, plant, heading_share);
    return 0;
  }
  for (const bool yaw : {true, false})
    for (const double pitch : {0.0, 0.5}) decoupling(m, yaw, pitch);

  const Relabeling rl = harpyRelabeling(m);
  const TemplateGait g = harpyGait(m, v);
  struct Case {
    const char* name;
    Loops loops;
    bool yaw;
    double mu;
  };
  for (const Case& c : {Case{"loops, mu 0.7", kBoth, false, 0.7}, Case{"loops, mu 0.5", kBoth, false, 0.5},
                        Case{"speed loop only, mu 0.7", kSpeed, false, 0.7}, Case{"no loops, mu 0.7", kNone, false, 0.7},
                        Case{"no loops, mu inf", kNone, false, 1e9}, Case{"yaw held, mu 0.7", kBoth, true, 0.7}}) {
    const TemplateWalkResult r = walk(m, rl, g, c.yaw, config(c.loops, c.mu));
    std::string steps;
    const std::size_t ns = r.step_times.size();
    for (std::size_t k = 0; k < ns; ++k)
      if (k < 4 || k + 1 == ns) {
        char one[16];
        std::snprintf(one, sizeof one, " %.3f", r.step_times[k] - (k ? r.step_times[k - 1] : 0.0));
        steps += (k > 4 && k + 1 == ns ? " ..." : "") + std::string(one);
      }
    std::printf("walk  %-24s steps %2d, %s at t = %.3f s; max |y| %.4f, max friction ratio %.3f (the template's %.3f, "
                "the gap up to %.3f; 0 before any period), min normal force %.1f N, inputs at a limit in %.0f %% of periods; step times%s s\n",
                c.name, r.steps, r.fell() ? toString(r.status) : "t_end reached", r.t, r.max_output_error,
                r.max_friction_ratio, r.max_template_friction_ratio,
                std::isfinite(r.max_friction_ratio_gap) ? r.max_friction_ratio_gap : 0.0, r.min_normal_force,
                100 * r.saturated_fraction, steps.c_str());
  }
  for (const Loops& l : {kBoth, kSpeed}) poincare(m, rl, g, l);
  return 0;
}
