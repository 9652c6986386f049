#pragma once
// What the primer scenarios (vlip_scenario.hpp, five_link_scenario.hpp) share: the violation
// bookkeeping of their summaries and the hybrid system that runs a walker and records every
// control period.
#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "primer/model/errors.hpp"

namespace scenario {

/// Constraint violations over the samples of a run: a sample violates when its smallest true
/// constraint value is below −kTolerance; an episode is a run of consecutive violating samples.
struct ViolationStats {
  static constexpr double kTolerance = 1e-6;
  long samples = 0, violating = 0;
  double max_violation = 0;      ///< largest −min_i c_i over the samples (0 if none)
  double longest_episode = 0;    ///< s, longest run of consecutive violating samples
  std::vector<double> episodes;  ///< s, length of every episode (the last one closed by finish())
  double violationFraction() const { return samples ? double(violating) / samples : 1.0; }

  /// The sample at time t of a run sampled every dt, whose smallest constraint value is cmin.
  void add(double t, double cmin, double dt) {
    ++samples;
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
  /// Closes an episode still open at the end of the run.
  void finish() { close(end_); }

 private:
  void close(double t_end) {
    if (start_ >= 0) episodes.push_back(t_end - start_);
    start_ = -1;
  }
  double start_ = -1, end_ = 0;
};

/// The hybrid system of simulate() (sim/hybrid_simulator.hpp) for a walker (VlipWalker,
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

}  // namespace scenario
