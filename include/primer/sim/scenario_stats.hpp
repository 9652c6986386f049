#pragma once
// What the primer scenarios (vlip_scenario.hpp, five_link_scenario.hpp) share: the violation
// bookkeeping of their summaries, the hybrid system that runs a walker and records every
// control period, and a run with instantaneous events (a kick, a push) on the state.
#include <algorithm>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "primer/integrate/hybrid_simulator.hpp"
#include "primer/model/status.hpp"
#include "primer/sim/control_loop.hpp"
#include "primer/sim/plant.hpp"

namespace primer::scenario {

/// Constraint violations over the samples of a run: a sample violates when its smallest true
/// constraint value is below −kTolerance; an episode is a run of consecutive violating samples.
struct ViolationStats {
  static constexpr double kTolerance = 1e-6;
  long samples = 0, violating = 0;
  long saturated = 0;            ///< samples whose input demand the plant clamped
  int falls = 0;                 ///< 1 when the walk ended early: a lift-off, a slip or a fault
  double fall_time = -1;         ///< s, when it did (-1: it walked to the end)
  double max_violation = 0;      ///< largest −min_i c_i over the samples (0 if none)
  double longest_episode = 0;    ///< s, longest run of consecutive violating samples
  std::vector<double> episodes;  ///< s, length of every episode (the last one closed by finish())
  double torque_sum = 0, thrust_sum = 0;  ///< Σ over the samples of the applied inputs' mean |u|
  long held_ticks = 0;           ///< control ticks that returned Held (PrimedControllerData::held_ticks)
  long fault_ticks = 0;          ///< fault ticks the walk went on through, with the last valid command (ControlLoop)
  bool gave_up = false;          ///< the walk ended in a controller fault lasting to its end (WalkEnd)
  double violationFraction() const { return samples ? double(violating) / samples : 1.0; }
  double saturatedFraction() const { return samples ? double(saturated) / samples : 0.0; }
  /// Mean |joint torque| (N m) and mean |thrust| (N) over the samples of the inputs given to input().
  double meanTorque() const { return input_samples_ ? torque_sum / double(input_samples_) : 0.0; }
  double meanThrust() const { return input_samples_ ? thrust_sum / double(input_samples_) : 0.0; }

  /// The applied input u of a sample: its first `actuators` entries joint torques, the rest thrusts.
  void input(const Eigen::VectorXd& u, int actuators) {
    const int nt = int(u.size()) - actuators;
    if (actuators > 0) torque_sum += u.head(actuators).cwiseAbs().mean();
    if (nt > 0) thrust_sum += u.tail(nt).cwiseAbs().mean();
    ++input_samples_;
  }

  /// The sample at time t of a run sampled every dt, whose smallest constraint value is cmin and
  /// whose input was clamped or not.
  void add(double t, double cmin, double dt, bool clamped = false) {
    ++samples;
    saturated += clamped;
    end_ = t + dt;
    if (cmin < -kTolerance) {
      ++violating;
      max_violation = std::max(max_violation, -cmin);
      if (start_ < 0) start_ = t;
      longest_episode = std::max(longest_episode, t - start_ + dt);
    } else {
      close(t);
    }
  }
  /// Closes an episode still open at the end of the run. A run that stopped early counts as a
  /// fall, whatever stopped it (a lift-off or a slip at time t, or the controller giving up: a
  /// fault, a non-finite state), at t or, where the walker did not say, after the last sample.
  void finish(primer::Status stop = primer::Status::Ok, double t = -1) {
    close(end_);
    if (stop != primer::Status::Ok) {
      falls = 1;
      fall_time = t >= 0 ? t : end_;
    }
  }

 private:
  void close(double t_end) {
    if (start_ >= 0) episodes.push_back(t_end - start_);
    start_ = -1;
  }
  double start_ = -1, end_ = 0;
  long input_samples_ = 0;
};

/// Prints how each of a pair of runs ended (summaries derived from ViolationStats, with the run's
/// stop `status`, `message` and `steps`) and the examples' summary line (docs/primer.md):
///   NAME: unprimed_violation_fraction=F1 primed_violation_fraction=F2 primed_max_violation=V
///         primed_recovery_ms=R samples=N primed_saturated_fraction=S primed_falls=K1 unprimed_falls=K2
///         primed_steps=S1 unprimed_steps=S2
template <class Summary>
void printSummary(const char* name, const Summary& unprimed, const Summary& primed) {
  for (const Summary* r : {&unprimed, &primed}) {
    std::printf("%s: %d steps, %ld held ticks, ", r == &primed ? "primed" : "unprimed", r->steps, r->held_ticks);
    if (r->falls)
      std::printf("fell at t = %.3f s (%s: %s)\n", r->fall_time, primer::toString(r->status), r->message.c_str());
    else
      std::printf("walked to the end\n");
  }
  std::printf("%s: unprimed_violation_fraction=%.4f primed_violation_fraction=%.4f primed_max_violation=%.4g "
              "primed_recovery_ms=%.0f samples=%ld primed_saturated_fraction=%.4f primed_falls=%d unprimed_falls=%d "
              "primed_steps=%d unprimed_steps=%d\n",
              name, unprimed.violationFraction(), primed.violationFraction(), primed.max_violation,
              1e3 * primed.longest_episode, primed.samples, primed.saturatedFraction(), primed.falls, unprimed.falls,
              primed.steps, unprimed.steps);
}

/// The hybrid system of simulate() (integrate/hybrid_simulator.hpp) for a walker (VlipWalker,
/// BipedWalker), with hooks: before_control runs before the walker's control update of each
/// period, before_reset before each impact reset, record after each period.
template <class Walker>
struct RecordedWalker {
  Walker& w;
  std::function<void(double, const Eigen::VectorXd&)> record;
  std::function<void(double, const Eigen::VectorXd&)> before_control;
  std::function<void()> before_reset;

  void flow(double t, const Eigen::VectorXd& x, Eigen::VectorXd& dx) { w.flow(t, x, dx); }
  double guard(double t, const Eigen::VectorXd& x) { return w.guard(t, x); }
  void reset(double t, Eigen::VectorXd& x) {
    if (before_reset) before_reset();
    w.reset(t, x);
  }
  void afterStep(double t, const Eigen::VectorXd& x) {
    if (before_control) before_control(t, x);
    w.afterStep(t, x);
    if (record) record(t, x);
  }
  primer::Status status() const { return w.status(); }
  std::string message() const { return w.message(); }
};

/// An instantaneous change of the state at time t (a kick, a push).
struct StateEvent {
  double t;
  std::function<void(Eigen::VectorXd&)> apply;
};

/// simulate() from (x0, 0) to t_end, stopping at each event in [0, t_end) in time order to apply
/// it. The result is the last segment's (its status the first non-Ok one).
template <class Sys>
primer::SimResult simulateWithEvents(Sys& sys, Eigen::VectorXd x0, double t_end, double dt,
                                     std::vector<StateEvent> events) {
  std::sort(events.begin(), events.end(), [](const StateEvent& a, const StateEvent& b) { return a.t < b.t; });
  double t = 0;
  for (const StateEvent& e : events) {
    if (!(e.t >= t && e.t < t_end)) continue;
    primer::SimResult sr = primer::simulate(sys, x0, t, e.t, dt);
    if (sr.status != primer::Status::Ok) return sr;
    x0 = sr.x;
    t = sr.t;
    e.apply(x0);
  }
  return primer::simulate(sys, x0, t, t_end, dt);
}

/// A scenario's walk: simulateWithEvents from x0 for cfg.t_end at cfg.control_dt, with cfg's
/// push on the plant model `plant` after the other events.
template <class Sys, class Config>
primer::SimResult simulateScenario(Sys& sys, const Eigen::VectorXd& x0, const Config& cfg, const primer::Model& plant,
                                   std::vector<StateEvent> events = {}) {
  primer::Data<double> dp(plant);
  if (cfg.plant.push.time >= 0)
    events.push_back({cfg.plant.push.time, [&](Eigen::VectorXd& x) { primer::applyPush(plant, dp, cfg.plant.push, x); }});
  return simulateWithEvents(sys, x0, cfg.t_end, cfg.control_dt, std::move(events));
}

/// The end of a scenario's summary: how the walk ended (walkEnd: a fall, or the controller's
/// fault that lasted to the end), the controller's held and fault ticks.
template <class Summary, class Walker>
void finishSummary(Summary& sum, const primer::SimResult& sr, const Walker& walker) {
  const primer::WalkEnd end = primer::walkEnd(sr.status, walker.fallTime(), sr.message, walker.loop());
  sum.finish(end.status, end.time);
  sum.held_ticks = walker.data().held_ticks;
  sum.fault_ticks = walker.loop().faults().ticks;
  sum.gave_up = end.gave_up;
  sum.status = end.status;
  sum.message = end.message;
}

}  // namespace primer::scenario
