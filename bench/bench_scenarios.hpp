#pragma once
// The examples' scenarios run with any governor (PrimedController::governor_override), for the
// comparison "at equal constraint outcome": the constraint violation fraction (true constraints at
// the actual state, input and GRF, as the examples count them), the largest violation, the RMS
// deviation of the outputs from the undeformed target r(s), and the governor's time per tick
// (each call timed; the primer is run through the same timed wrapper around primerUpdate, the
// default path's computation). The runs are the examples' own: primer::vlip_scenario::run
// (include/primer/sim/vlip_scenario.hpp) and primer::five_link_scenario::run
// (include/primer/sim/five_link_scenario.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "primer/sim/five_link_scenario.hpp"
#include "primer/sim/vlip_scenario.hpp"

namespace primer_bench {

struct ScenarioOutcome {
  long samples = 0, violating = 0;
  double max_violation = 0;
  double rms_deviation = 0;  ///< RMS over samples of ‖q_out − r(s)‖ (output units)
  double rms_sigma = 0;      ///< RMS over samples of ‖σ‖
  double gov_median_ns = 0, gov_mean_ns = 0, gov_p99_ns = 0;
  double wall_s = 0, simulated_s = 0;
  int steps = 0;
  primer::Status status = primer::Status::Ok;
  std::string message;
  double violationFraction() const { return samples ? double(violating) / samples : 1.0; }
};

/// Factory of a governor for a built controller (empty: the primer).
using GovernorFactory = std::function<primer::PrimedController::GovernorOverride(const primer::PrimedController&)>;

namespace detail {
/// Wraps a governor (or the primer) with a timer that records each call's duration.
inline primer::PrimedController::GovernorOverride timed(primer::PrimedController::GovernorOverride inner,
                                                        std::shared_ptr<std::vector<double>> ns) {
  return [inner, ns](const primer::PrimedController& c, primer::PrimedControllerData& d,
                     const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
                     double dt) {
    const auto t0 = std::chrono::steady_clock::now();
    const primer::Status st =
        inner ? inner(c, d, q, dq, dt)
              : primer::primerUpdate(*c.model, c.vc, c.gains, c.governor, d.primer, d.ctrl, d.u_free, dt);
    ns->push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count());
    return st;
  };
}

inline void timingStats(std::vector<double> ns, ScenarioOutcome& out) {
  if (ns.empty()) return;
  std::sort(ns.begin(), ns.end());
  out.gov_median_ns = ns[ns.size() / 2];
  out.gov_p99_ns = ns[std::min(ns.size() - 1, std::size_t(0.99 * double(ns.size())))];
  double s = 0;
  for (double v : ns) s += v;
  out.gov_mean_ns = s / double(ns.size());
}

template <class Summary>
void outcome(const Summary& sum, double simulated_s, ScenarioOutcome& out) {
  out.samples = sum.samples;
  out.violating = sum.violating;
  out.max_violation = sum.max_violation;
  out.steps = sum.steps;
  out.status = sum.status;
  out.message = sum.message;
  out.simulated_s = simulated_s;
}

/// Runs a scenario with the governor made by the factory for a controller built like the
/// scenario's (same model, gait and Config), timing every governor call and the whole run.
/// rms(sample) is the squared output deviation of one sample.
template <class Config, class Proto, class Run, class Deviation>
ScenarioOutcome timedRun(const GovernorFactory& factory, Config cfg, Proto proto, Run run, Deviation dev2) {
  auto ns = std::make_shared<std::vector<double>>();
  ns->reserve(std::size_t(cfg.t_end / cfg.control_dt) + 16);
  const primer::PrimedController c = proto(cfg);
  cfg.governor_override = timed(factory ? factory(c) : primer::PrimedController::GovernorOverride{}, ns);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run(cfg);
  ScenarioOutcome out;
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double dev = 0, sig = 0;
  for (const auto& s : r.samples) {
    dev += dev2(s);
    sig += s.sigma.squaredNorm();
  }
  if (!r.samples.empty()) {
    out.rms_deviation = std::sqrt(dev / double(r.samples.size()));
    out.rms_sigma = std::sqrt(sig / double(r.samples.size()));
  }
  outcome(r.summary, r.samples.empty() ? 0.0 : r.samples.back().t + cfg.control_dt, out);
  timingStats(*ns, out);
  return out;
}
}  // namespace detail

/// The vlip_primer scenario (primed = false: the target, unprimed).
inline ScenarioOutcome runVlipScenario(const GovernorFactory& factory, bool primed = true,
                                       const primer::vlip_scenario::Config& cfg = {}) {
  using namespace primer;
  const Model m = vlip();
  const VlipGait gait = designVlipGait(m, cfg.gait);
  return detail::timedRun(
      factory, cfg, [&](const primer::vlip_scenario::Config& c) { return primer::vlip_scenario::makeController(m, gait, c, primed); },
      [&](const primer::vlip_scenario::Config& c) { return primer::vlip_scenario::run(primed, c, true); },
      [](const primer::vlip_scenario::Sample& s) {
        return std::pow(s.q(0) - s.theta_target, 2) + std::pow(s.q(1) - s.L_target, 2);
      });
}

/// The five_link_primer scenario (primed = false: the target, unprimed).
inline ScenarioOutcome runFiveLinkScenario(const GovernorFactory& factory, bool primed = true,
                                           primer::five_link_scenario::Config cfg = {}) {
  using namespace primer;
  cfg.primer = primed;
  const Model m = fiveLinkBiped();
  const Gait gait = loadGait(modelPath("five_link_gait.txt"), m);
  return detail::timedRun(
      factory, cfg, [&](const primer::five_link_scenario::Config& c) { return primer::five_link_scenario::makeController(m, gait, c); },
      [](const primer::five_link_scenario::Config& c) { return primer::five_link_scenario::run(c, true); },
      [&](const primer::five_link_scenario::Sample& s) {
        double d = 0;
        for (int i = 0; i < gait.vc.size(); ++i) d += std::pow(s.q(gait.vc.outputs[i]) - s.r(i), 2);
        return d;
      });
}

}  // namespace primer_bench
