#pragma once
// Closed-loop planar biped as a hybrid system for HybridSimulator (sim/hybrid_simulator.hpp).
//
//   state   x = [q; q̇] (size 2 nq) in stance, p_1 held fixed (its rows have q̈ = 0);
//   flow    q̈ = qdd0 + qdd_u u (stance dynamics, eq 1 with p̈_1 = 0), u from the IO-linearising
//           controller (ioLinearizingControl, virtual_constraints.hpp) with the primer input ω,
//           saturated at the model's limits;
//   guard   swing-foot height above the ground, armed only past phase s > arm_phase and while the
//           swing foot moves down (so lift-off and mid-step scuffing do not trigger it);
//   reset   rigid impact (impactMap) followed by leg relabelling (relabel), impact.hpp.
// Each impact is recorded (impulsive GRF, friction ratio, pre/post-impact states, period).
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "primer/hzd/impact.hpp"
#include "primer/hzd/zero_dynamics.hpp"
#include "primer/model/input_limits.hpp"

namespace primer {

/// What happened at one impact.
struct StepRecord {
  int index = 0;                 ///< 0 for the first impact of a run
  double t_start = 0;            ///< start of the step that ended here
  double t_impact = 0;
  double period = 0;             ///< t_impact − t_start
  double s_minus = 0;            ///< phase s at impact (1 on the designed orbit)
  Eigen::VectorXd x_minus;       ///< pre-impact [q; q̇], labels of the step that ended
  Eigen::VectorXd x_plus;        ///< post-impact [q; q̇] after relabelling
  Eigen::VectorXd impulse;       ///< impulsive GRF on the new stance foot, world [x, z] (N s)
  double friction_ratio = 0;     ///< |impulse_x| / impulse_z
  double step_length = 0;        ///< new stance foot x − old stance foot x
  double liftoff_velocity = 0;   ///< vertical velocity of the old stance foot just after impact
  Status status = Status::Ok;
};

/// Extremes seen over the accepted steps of a run (continuous phase).
struct WalkStats {
  double max_friction_ratio = 0;  ///< max |F_x| / F_z of the stance GRF
  double min_normal_force = std::numeric_limits<double>::infinity();
  double max_torque_ratio = 0;    ///< max |u_k| / effort_limit_k over joint actuators
  double max_abs_torque = 0;      ///< max |u_k| over joint actuators (N m)
  double max_output_error = 0;    ///< max |y_i|

  /// Accounts for one accepted sample: joint torques u (actuators first), GRF F ([x, z] on the
  /// robot at p_1) and output errors y.
  template <class D1, class D2, class D3>
  void add(const Model& m, const Eigen::MatrixBase<D1>& u, const Eigen::MatrixBase<D2>& F,
           const Eigen::MatrixBase<D3>& y) {
    const double Fz = F(F.size() - 1), Fx = F(0);
    min_normal_force = std::min(min_normal_force, Fz);
    max_friction_ratio =
        std::max(max_friction_ratio, Fz > 0 ? std::abs(Fx) / Fz : std::numeric_limits<double>::infinity());
    for (std::size_t k = 0; k < m.actuators.size(); ++k) {
      max_abs_torque = std::max(max_abs_torque, std::abs(u(int(k))));
      if (m.actuators[k].effort_limit > 0)
        max_torque_ratio = std::max(max_torque_ratio, std::abs(u(int(k))) / m.actuators[k].effort_limit);
    }
    if (y.size()) max_output_error = std::max(max_output_error, y.cwiseAbs().maxCoeff());
  }
};

/// Guard of a planar biped (shared by WalkingBiped and sim/biped_walker.hpp): the swing-foot
/// height above the ground while armed (phase s > arm_phase and the swing foot moving down),
/// else +1, so lift-off and mid-step scuffing do not trigger an impact.
inline double swingFootGuard(const Model& m, const VirtualConstraints& vc, const Relabeling& rl,
                             Data<double>& d, const Eigen::VectorXd& x, double arm_phase,
                             double ground_height) {
  const int n = m.nq;
  const double s = (vc.phase.dot(x.head(n)) - vc.theta_plus) / vc.dtheta();
  if (!(s > arm_phase)) return 1.0;
  forwardKinematics(m, d, x.head(n));
  forwardVelocities(m, d, x.tail(n));
  if (!(pointVelocity(d, rl.swing).z() < 0)) return 1.0;
  return pointPosition(d, rl.swing).z() - ground_height;
}

/// Reset map of a planar biped (shared by WalkingBiped and sim/biped_walker.hpp): rigid impact
/// (impactMap) then relabelling (relabel), in place on x = [q; q̇]. Fills the step record r
/// (index and t_start are the caller's); on failure x is left unchanged and r.status says why.
inline Status impactReset(const Model& m, const VirtualConstraints& vc, const Relabeling& rl,
                          Data<double>& d, double t, Eigen::VectorXd& x, StepRecord& r) {
  const int n = m.nq;
  const Eigen::VectorXd q = x.head(n), dq = x.tail(n);
  r.t_impact = t;
  r.period = t - r.t_start;
  r.s_minus = (vc.phase.dot(q) - vc.theta_plus) / vc.dtheta();
  r.x_minus = x;
  const ImpactResult imp = impactMap(m, d, rl, q, dq);
  r.status = imp.status;
  if (imp.status != Status::Ok) return imp.status;
  r.impulse = imp.impulse;
  r.friction_ratio = imp.frictionRatio();
  forwardKinematics(m, d, q);
  forwardVelocities(m, d, imp.dq_plus);
  r.liftoff_velocity = pointVelocity(d, m.contact).z();
  Eigen::VectorXd qn, dqn;
  relabel(m, d, rl, q, imp.dq_plus, qn, dqn);
  r.step_length = qn(m.p1[0]) - q(m.p1[0]);
  x.head(n) = qn;
  x.tail(n) = dqn;
  r.x_plus = x;
  return Status::Ok;
}

/// Configuration and velocity [q; q̇] on the manifold Γ_σ at (θ, θ̇), p_1 = 0.
inline Eigen::VectorXd stateOnManifold(const Model& m, const VirtualConstraints& vc, double theta,
                                       double dtheta, const Eigen::VectorXd& sigma = Eigen::VectorXd()) {
  HzdData ws(m, vc.size());
  ws.q.setZero();
  const Eigen::VectorXd sg = sigma.size() ? sigma : Eigen::VectorXd::Zero(vc.size());
  manifoldState(m, vc, ws, theta, dtheta, sg);
  Eigen::VectorXd x(2 * m.nq);
  x << ws.q, ws.dq;
  for (int k : m.p1) x(k) = 0.0;
  return x;
}

class WalkingBiped {
 public:
  WalkingBiped(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
               const Relabeling& rl)
      : omega(Eigen::VectorXd::Zero(vc.size())), u_free(Eigen::VectorXd::Zero(m.nu())),
        m_(m), vc_(vc), g_(g), rl_(rl), ws_(m, vc.size()), dg_(m), di_(m), u_(Eigen::VectorXd::Zero(m.nu())),
        F_(Eigen::VectorXd::Zero(m.nc())), y_(Eigen::VectorXd::Zero(vc.size())), u_flow_(Eigen::VectorXd::Zero(m.nu())) {
    vc.validate(m);
  }

  // Inputs held between control updates (a governor may change them in afterStep's hook).
  const Model& model() const { return m_; }
  const VirtualConstraints& constraints() const { return vc_; }
  const ControllerGains& gains() const { return g_; }
  const Relabeling& relabeling() const { return rl_; }

  double ground_height = 0;  ///< z of the flat ground
  double arm_phase = 0.5;    ///< the guard is armed for s > arm_phase
  Eigen::VectorXd omega;     ///< primer input ω of eq 6 (zero: the designed gait)
  Eigen::VectorXd u_free;    ///< inputs outside control_inputs (thrusters), held
  /// Called at the end of afterStep (after u, F, y are updated): logging, control-rate logic.
  std::function<void(double, const Eigen::VectorXd&, const WalkingBiped&)> on_step;

  int stateSize() const { return 2 * m_.nq; }

  void flow(double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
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

  /// Swing-foot height while armed (s > arm_phase and the foot moving down), else +1.
  double guard(double, const Eigen::VectorXd& x) {
    return swingFootGuard(m_, vc_, rl_, dg_, x, arm_phase, ground_height);
  }

  void reset(double t, Eigen::VectorXd& x) {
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

  /// Control, GRF and outputs at the accepted state (for logs and statistics), then the hook.
  void afterStep(double t, const Eigen::VectorXd& x) {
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
    y_ = ws_.y;
    s_ = ws_.s;
    stats_.add(m_, u_, F_, y_);
    if (on_step) on_step(t, x, *this);
  }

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
  void restart(double t0 = 0) {
    steps_.clear();
    stats_ = WalkStats{};
    status_ = Status::Ok;
    message_.clear();
    t_step_start_ = t0;
  }

 private:
  void fail(Status st, const char* what) {
    if (status_ != Status::Ok) return;
    status_ = st;
    std::ostringstream os;
    os << what << " at phase s = " << ws_.s << ": " << toString(st);
    message_ = os.str();
  }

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

}  // namespace primer
