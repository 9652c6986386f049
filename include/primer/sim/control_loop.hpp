#pragma once
// The walkers' control step (sim/biped_walker.hpp, sim/vlip_walker.hpp, dart/biped_walker.hpp,
// dart/vlip_walker.hpp), as a robot's control loop runs it: what the world asks and what the
// governor is told at time t, the measurement (the sensor, then an injected fault), the control
// tick, and the input the plant applies (the command saturated at the model's limits, then the
// fault). A controller fault does not stop the loop: the tick keeps its last valid command, which
// the plant goes on applying; a walk whose controller is still faulting at its end did not walk
// (a fall of kind fault, at the start of that streak).
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include "primer/control/primed_controller.hpp"
#include "primer/sim/fault.hpp"
#include "primer/sim/plant.hpp"

namespace primer {

/// The controller's faults over a walk.
struct FaultStreak {
  long ticks = 0;              ///< fault ticks over the walk
  double since = -1;           ///< s, start of the present streak (-1: none)
  Status status = Status::Ok;  ///< the present streak's first status
  void tick(Status st, double t) {
    if (!isFault(st)) {
      since = -1;
      return;
    }
    ++ticks;
    if (since < 0) {
      since = t;
      status = st;
    }
  }
};

class ControlLoop {
 public:
  /// world(t, values): what the world asks at time t (μ under the stance foot, bounds), applied to
  /// the governor's values (what it is told) and to the truth alike.
  using World = std::function<void(double, ConstraintValues&)>;

  ControlLoop(const PrimedController& c, World world)
      : c_(c), d_(c), truth_(c.governor.constraints.defaults()), world_(std::move(world)),
        u_(Eigen::VectorXd::Zero(c.model->nu())), xm_(2 * c.model->nq), before_(Eigen::VectorXd::Zero(2 * c.model->nq)) {}

  /// What the governor is told at time t in place of the world's truth (empty: the truth).
  World told;
  /// s, the control period (set before setSensor).
  double dt = 1e-3;

  /// The controller measures the state through this sensor.
  void setSensor(const SensorSpec& s) {
    if (s.exact()) sensor_.reset();
    else sensor_.emplace(c_.model->nq, s, dt);
  }
  /// A fault injected between the plant and the controller (InputError if it does not fit the model).
  void setFault(const Fault& f) {
    validate(f, *c_.model);
    fault_ = f;
  }
  /// After an impact: the sensor's history is in the other leg's labels.
  void restart() {
    if (sensor_) sensor_->restart();
  }

  /// One control tick at time t of the true state x = [q; q̇]: the tick's status; input() is
  /// what the plant applies until the next tick.
  Status tick(double t, const Eigen::VectorXd& x) {
    const Model& m = *c_.model;
    const int nq = m.nq;
    if (world_) world_(t, truth_);
    if (told) told(t, d_.primer.constraint_values);
    else if (world_) world_(t, d_.primer.constraint_values);
    xm_ = sensor_ ? sensor_->measure(x) : x;
    faultyMeasurement(fault_, t, xm_, before_);
    const Status st = controlTick(c_, d_, xm_.head(nq), xm_.tail(nq), dt);
    streak_.tick(st, t);
    u_ = d_.u;  // on a fault, the last valid command
    saturated_ = saturate(m, u_) + d_.saturated;  // the plant's own clamp (a no-op after the tick's)
    faultyInput(m, fault_, t, u_);
    return st;
  }

  const PrimedController& controller() const { return c_; }
  const PrimedControllerData& data() const { return d_; }
  /// Mutable controller state (e.g. to impose a deformation σ while the governor is off).
  PrimedControllerData& data() { return d_; }
  /// The input the plant applies, and the controller's demand before saturation.
  const Eigen::VectorXd& input() const { return u_; }
  const Eigen::VectorXd& demand() const { return d_.ctrl.u; }
  /// Inputs clamped at the last tick.
  int saturated() const { return saturated_; }
  /// The world's truth at the last tick (what the plant's contact and the true constraints use).
  const ConstraintValues& truth() const { return truth_; }
  const FaultStreak& faults() const { return streak_; }
  /// Whether the controller is still faulting (since faults().since, with faults().status).
  bool faulting() const { return streak_.since >= 0; }
  const Fault& fault() const { return fault_; }

 private:
  const PrimedController& c_;
  PrimedControllerData d_;
  ConstraintValues truth_;
  World world_;
  std::optional<Sensor> sensor_;
  Fault fault_;
  FaultStreak streak_;
  Eigen::VectorXd u_, xm_, before_;
  int saturated_ = 0;
};

/// How a walk ended: the simulation's stop (status, time, message) unless it walked to the end with
/// its controller still faulting, which is a fall of that fault at the start of its streak.
struct WalkEnd {
  Status status = Status::Ok;
  double time = -1;  ///< s (-1: it walked to the end)
  std::string message;
  bool gave_up = false;  ///< the controller's fault, not the plant, ended it
};
inline WalkEnd walkEnd(Status stop, double time, const std::string& message, const ControlLoop& loop) {
  if (stop != Status::Ok) return {stop, time, message};
  if (!loop.faulting()) return {};
  return {loop.faults().status, loop.faults().since,
          std::string("control tick: ") + toString(loop.faults().status) + " from t = " +
              std::to_string(loop.faults().since) + " s until the end",
          true};
}

}  // namespace primer
