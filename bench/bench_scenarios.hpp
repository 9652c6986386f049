#pragma once
// The examples' scenarios run with any governor (PrimedController::governor_override), for the
// comparison "at equal constraint outcome": the constraint violation fraction (true constraints at
// the actual state, input and GRF, as the examples count them), the largest violation, the RMS
// deviation of the outputs from the undeformed target r(s), and the governor's time per tick
// (each call timed; the primer is run through the same timed wrapper around primerUpdate, the
// default path's computation).
//   vlip       vlip_scenario::run (examples/vlip_scenario.hpp), the vlip_primer example;
//   five_link  the five_link_primer scenario (examples/five_link_scenario.hpp: its Config,
//              constraints and impact ratio) run here with the same BipedWalker loop as its run(),
//              which has no governor hook.
#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "primer/sim/biped_walker.hpp"
#include "vlip_scenario.hpp"

#if __has_include("five_link_scenario.hpp")
#include "five_link_scenario.hpp"
#define PRIMER_BENCH_HAVE_FIVE_LINK_SCENARIO 1
#endif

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
}  // namespace detail

/// The vlip_primer scenario (primed = false: the target, unprimed).
inline ScenarioOutcome runVlipScenario(const GovernorFactory& factory, bool primed = true,
                                       vlip_scenario::Config cfg = {}) {
  using namespace primer;
  auto ns = std::make_shared<std::vector<double>>();
  ns->reserve(std::size_t(cfg.t_end / cfg.control_dt) + 16);
  // The governor is built for the scenario's own controller: build an identical one here (same
  // model, gait and Config) for the factory, which only reads sizes and parameters from it.
  const Model m = vlip();
  const VlipGait gait = designVlipGait(m, cfg.gait);
  const PrimedController proto = vlip_scenario::makeController(m, gait, cfg, primed);
  cfg.governor_override = detail::timed(factory ? factory(proto) : PrimedController::GovernorOverride{}, ns);
  const auto t0 = std::chrono::steady_clock::now();
  const vlip_scenario::Result r = vlip_scenario::run(primed, cfg, true);
  ScenarioOutcome out;
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.simulated_s = cfg.t_end;
  out.samples = r.summary.samples;
  out.violating = r.summary.violating;
  out.max_violation = r.summary.max_violation;
  out.steps = r.summary.steps;
  out.status = r.summary.status;
  out.message = r.summary.message;
  double dev = 0, sig = 0;
  for (const auto& s : r.samples) {
    dev += std::pow(s.q(0) - s.theta_target, 2) + std::pow(s.q(1) - s.L_target, 2);
    sig += s.sigma.squaredNorm();
  }
  if (!r.samples.empty()) {
    out.rms_deviation = std::sqrt(dev / double(r.samples.size()));
    out.rms_sigma = std::sqrt(sig / double(r.samples.size()));
  }
  detail::timingStats(*ns, out);
  return out;
}

#ifdef PRIMER_BENCH_HAVE_FIVE_LINK_SCENARIO
/// The five_link_primer scenario (same Config, constraints, controller and walker as
/// five_link_scenario::run) with a governor override; primed = false: the target, unprimed.
inline ScenarioOutcome runFiveLinkScenario(const GovernorFactory& factory, bool primed = true,
                                           const five_link_scenario::Config& cfg = {}) {
  using namespace primer;
  const Model m = fiveLinkBiped();
  const Gait gait = loadGait(modelPath("five_link_gait.txt"), m);
  const int n = gait.vc.size();
  ControllerGains g = gait.gains;
  g.Kp = cfg.wn * cfg.wn * Eigen::MatrixXd::Identity(n, n);
  g.Kd = 2 * cfg.wn * Eigen::MatrixXd::Identity(n, n);
  PrimerParams pp = cfg.params;
  if (!std::isfinite(pp.impact_velocity_ratio)) pp.impact_velocity_ratio = five_link_scenario::impactVelocityRatio(m, gait);
  PrimedController c{&m, gait.vc, g, PrimerGovernor(five_link_scenario::constraints(m, cfg), g, pp), ThrusterWindow{},
                     primed, cfg.window};
  c.window.s_begin = cfg.window_begin;
  c.window.s_end = cfg.window_end;
  c.window.gain = cfg.window_gain;
  c.window.thrusters = {int(m.actuators.size())};
  c.window.orbit = OrbitTable::build(m, gait.vc, g, gait.dtheta_plus, Eigen::VectorXd::Zero(m.nu()));
  auto ns = std::make_shared<std::vector<double>>();
  ns->reserve(std::size_t(cfg.t_end / cfg.control_dt) + 16);
  c.governor_override = detail::timed(factory ? factory(c) : PrimedController::GovernorOverride{}, ns);
  BipedWalker walker(c, gait.relabeling, BipedWalker::friction([&](double t) { return cfg.friction(t); }));
  walker.setControlPeriod(cfg.control_dt);
  walker.setTransition(cfg.transition);
  const Eigen::VectorXd x0 = stateOnManifold(m, gait.vc, gait.vc.theta_plus, cfg.dtheta0_scale * gait.dtheta_plus);
  ScenarioOutcome out;
  Eigen::VectorXd r(n), dr(n), ddr(n);
  double dev = 0, sig = 0;
  struct System {
    BipedWalker& w;
    std::function<void(double, const Eigen::VectorXd&)> record;
    void flow(double t, const Eigen::VectorXd& x, Eigen::VectorXd& dx) { w.flow(t, x, dx); }
    double guard(double t, const Eigen::VectorXd& x) { return w.guard(t, x); }
    void reset(double t, Eigen::VectorXd& x) { w.reset(t, x); }
    void afterStep(double t, const Eigen::VectorXd& x) {
      w.afterStep(t, x);
      record(t, x);
    }
    Status status() const { return w.status(); }
    std::string message() const { return w.message(); }
  } sys{walker, [&](double, const Eigen::VectorXd& x) {
          const double cmin = walker.constraintValues().minCoeff();
          ++out.samples;
          if (cmin < -1e-6) {
            ++out.violating;
            out.max_violation = std::max(out.max_violation, -cmin);
          }
          const double s = (gait.vc.phase.dot(x.head(m.nq)) - gait.vc.theta_plus) / gait.vc.dtheta();
          bezier(gait.vc.alpha, s, r, dr, ddr);
          for (int i = 0; i < n; ++i) dev += std::pow(x(gait.vc.outputs[i]) - r(i), 2);
          sig += walker.data().primer.sigma.squaredNorm();
        }};
  const auto t0 = std::chrono::steady_clock::now();
  const SimResult sr = simulate(sys, x0, 0.0, cfg.t_end, cfg.control_dt);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.simulated_s = sr.t;
  out.status = sr.status;
  out.message = sr.message;
  out.steps = int(walker.steps().size());
  if (out.samples) {
    out.rms_deviation = std::sqrt(dev / double(out.samples));
    out.rms_sigma = std::sqrt(sig / double(out.samples));
  }
  detail::timingStats(*ns, out);
  return out;
}
#endif

}  // namespace primer_bench
