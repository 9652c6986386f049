#pragma once
// Closed-loop planar biped as a hybrid system for HybridSimulator (integrate/hybrid_simulator.hpp).
//
//   state   x = [q; q̇] (size 2 nq) in stance, p_1 held fixed (its rows have q̈ = 0);
//   flow    q̈ = qdd0 + qdd_u u (stance dynamics, eq 1 (eq:full-model) with p̈_1 = 0),
//           u from the IO-linearising
//           controller (ioLinearizingControl, virtual_constraints.hpp) with the primer input ω,
//           saturated at the model's limits;
//   guard   swing-foot height above the ground, armed only past phase s > arm_phase and while the
//           swing foot moves down (so lift-off and mid-step scuffing do not trigger it);
//   reset   rigid impact (impactMap) followed by leg relabelling (relabel), impact.hpp.
// Each impact is recorded (impulsive GRF, friction ratio, pre/post-impact states, period).
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "primer/hzd/biped_step.hpp"
#include "primer/model/config.hpp"

namespace primer {

/// The full-order planar biped under the IO-linearising law, as a hybrid system (flow, guard,
/// reset) for HybridSimulator and the full-state Poincaré map (poincare.hpp).
class HzdClosedLoop {
 public:
  PRIMER_INLINE HzdClosedLoop(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                              const Relabeling& rl);

  // Inputs held between control updates (a governor may change them in afterStep's hook).
  const Model& model() const { return m_; }
  const VirtualConstraints& virtualConstraints() const { return vc_; }
  const ControllerGains& gains() const { return g_; }
  const Relabeling& relabeling() const { return rl_; }

  double ground_height = 0;  ///< z of the flat ground
  double arm_phase = 0.5;    ///< the guard is armed for s > arm_phase
  Eigen::VectorXd omega;     ///< primer input ω of eq 6 (eq:output-dyn) (zero: the designed gait)
  Eigen::VectorXd u_free;    ///< inputs outside control_inputs (thrusters), held
  /// Called at the end of afterStep (after u, F, y are updated): logging, control-rate logic.
  std::function<void(double, const Eigen::VectorXd&, const HzdClosedLoop&)> on_step;

  int stateSize() const { return 2 * m_.nq; }

  PRIMER_INLINE void flow(double, const Eigen::VectorXd& x, Eigen::VectorXd& dx);

  /// Swing-foot height while armed (s > arm_phase and the foot moving down), else +1.
  double guard(double, const Eigen::VectorXd& x) {
    return swingFootGuard(m_, vc_, rl_, dg_, x, arm_phase, ground_height);
  }

  PRIMER_INLINE void reset(double t, Eigen::VectorXd& x);

  /// Control, GRF and outputs at the accepted state (for logs and statistics), then the hook.
  PRIMER_INLINE void afterStep(double t, const Eigen::VectorXd& x);

  Status status() const { return status_; }
  std::string message() const { return message_; }
  const std::vector<StepRecord>& steps() const { return steps_; }
  const WalkStats& stats() const { return stats_; }
  /// Input, GRF ([x, z] on the robot at p_1), outputs y and phase s at the last afterStep.
  const Eigen::VectorXd& input() const { return u_; }
  const Eigen::VectorXd& grf() const { return F_; }
  const Eigen::VectorXd& outputs() const { return y_; }
  double phase() const { return s_; }

  /// Forgets records, statistics and failures; the next step is taken to start at t0.
  PRIMER_INLINE void restart(double t0 = 0);

 private:
  PRIMER_INLINE void fail(Status st, const char* what);

  const Model& m_;
  VirtualConstraints vc_;
  ControllerGains g_;
  Relabeling rl_;
  HzdData ws_;
  Data<double> dg_, di_;
  Eigen::VectorXd u_, F_, y_, u_flow_;
  double s_ = 0;
  double t_step_start_ = 0;
  std::vector<StepRecord> steps_;
  WalkStats stats_;
  Status status_ = Status::Ok;
  std::string message_;
};

#if PRIMER_DEFINITIONS

PRIMER_INLINE HzdClosedLoop::HzdClosedLoop(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                                           const Relabeling& rl)
    : omega(Eigen::VectorXd::Zero(vc.size())), u_free(Eigen::VectorXd::Zero(m.nu())),
      m_(m), vc_(vc), g_(g), rl_(rl), ws_(m, vc.size()), dg_(m), di_(m), u_(Eigen::VectorXd::Zero(m.nu())),
      F_(Eigen::VectorXd::Zero(m.nc())), y_(Eigen::VectorXd::Zero(vc.size())), u_flow_(Eigen::VectorXd::Zero(m.nu())) {
  vc.validate(m);
}

PRIMER_INLINE void HzdClosedLoop::flow(double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
  const int n = m_.nq;
  const Status st = ioLinearizingControl(m_, vc_, g_, ws_, x.head(n), x.tail(n), omega, u_free);
  if (st != Status::Ok) {
    fail(st, "controller failed in flow");
    dx.setZero();
    return;
  }
  dx.head(n) = x.tail(n);
  dx.tail(n) = ws_.model.qdd0;
  u_flow_ = ws_.u;
  saturate(m_, u_flow_);  // the motors and thrusters apply at most their limits
  dx.tail(n).noalias() += ws_.model.qdd_u * u_flow_;
}

PRIMER_INLINE void HzdClosedLoop::reset(double t, Eigen::VectorXd& x) {
  StepRecord r;
  r.index = int(steps_.size());
  r.t_start = t_step_start_;
  const Status st = impactReset(m_, vc_, rl_, di_, t, x, r);
  steps_.push_back(r);
  if (st != Status::Ok) {
    fail(st, "impact map failed");
    return;
  }
  t_step_start_ = t;
}

PRIMER_INLINE void HzdClosedLoop::afterStep(double t, const Eigen::VectorXd& x) {
  const int n = m_.nq;
  const Status st = ioLinearizingControl(m_, vc_, g_, ws_, x.head(n), x.tail(n), omega, u_free);
  if (st != Status::Ok) {
    fail(st, "controller failed");
    return;
  }
  u_ = ws_.u;
  saturate(m_, u_);
  F_ = ws_.model.F0;
  F_.noalias() += ws_.model.Lambda * u_;
  y_ = ws_.outputs.y;
  s_ = ws_.outputs.s;
  stats_.add(m_, u_, F_, y_);
  if (on_step) on_step(t, x, *this);
}

PRIMER_INLINE void HzdClosedLoop::restart(double t0) {
  steps_.clear();
  stats_ = WalkStats{};
  status_ = Status::Ok;
  message_.clear();
  t_step_start_ = t0;
}

PRIMER_INLINE void HzdClosedLoop::fail(Status st, const char* what) {
  if (status_ != Status::Ok) return;
  status_ = st;
  std::ostringstream os;
  os << what << " at phase s = " << ws_.outputs.s << ": " << toString(st);
  message_ = os.str();
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
