#pragma once
// Closed-loop planar biped as a hybrid system for HybridSimulator (sim/hybrid_simulator.hpp).
//
//   state   x = [q; q̇] (size 2 nq) in stance, p_1 held fixed (its rows have q̈ = 0);
//   flow    q̈ = qdd0 + qdd_u u (stance dynamics, eq 1 with p̈_1 = 0), u from the IO-linearising
//           controller (ioLinearizingControl, virtual_constraints.hpp) with the primer input ω;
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
};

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
        m_(m), vc_(vc), g_(g), rl_(rl), ws_(m, vc.size()), dg_(m), di_(m), q_(m.nq), dq_(m.nq), qn_(m.nq), dqn_(m.nq), u_(Eigen::VectorXd::Zero(m.nu())),
        F_(Eigen::VectorXd::Zero(m.nc())), y_(Eigen::VectorXd::Zero(vc.size())) {
    vc.validate(m);
  }

  // Inputs held between control updates (a governor may change them in afterStep's hook).
  const Model& model() const { return m_; }
  const VirtualConstraints& constraints() const { return vc_; }
  const ControllerGains& gains() const { return g_; }
  const Relabeling& relabeling() const { return rl_; }

  double ground_height = 0;  ///< z of the flat ground
  double arm_phase = 0.5;    ///< the guard is armed for s > arm_phase
  Eigen::VectorXd omega;     ///< primer input ω of eq 7 (zero: the designed gait)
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
    dx.tail(n).noalias() += ws_.model.qdd_u * ws_.u;
  }

  /// Swing-foot height while armed (s > arm_phase and the foot moving down), else +1.
  double guard(double, const Eigen::VectorXd& x) {
    const int n = m_.nq;
    const double s = (vc_.phase.dot(x.head(n)) - vc_.theta_plus) / vc_.dtheta();
    if (!(s > arm_phase)) return 1.0;
    forwardKinematics(m_, dg_, x.head(n));
    forwardVelocities(m_, dg_, x.tail(n));
    if (!(pointVelocity(dg_, rl_.swing).z() < 0)) return 1.0;
    return pointPosition(dg_, rl_.swing).z() - ground_height;
  }

  void reset(double t, Eigen::VectorXd& x) {
    const int n = m_.nq;
    q_ = x.head(n);
    dq_ = x.tail(n);
    StepRecord r;
    r.index = int(steps_.size());
    r.t_start = t_step_start_;
    r.t_impact = t;
    r.period = t - t_step_start_;
    r.s_minus = (vc_.phase.dot(q_) - vc_.theta_plus) / vc_.dtheta();
    r.x_minus = x;
    const ImpactResult imp = impactMap(m_, di_, rl_, q_, dq_);
    r.status = imp.status;
    if (imp.status != Status::Ok) {
      steps_.push_back(r);
      fail(imp.status, "impact map failed");
      return;
    }
    r.impulse = imp.impulse;
    r.friction_ratio = imp.frictionRatio();
    forwardKinematics(m_, di_, q_);
    forwardVelocities(m_, di_, imp.dq_plus);
    r.liftoff_velocity = pointVelocity(di_, m_.contact).z();
    relabel(m_, di_, rl_, q_, imp.dq_plus, qn_, dqn_);
    r.step_length = qn_(m_.p1[0]) - q_(m_.p1[0]);
    x.head(n) = qn_;
    x.tail(n) = dqn_;
    r.x_plus = x;
    steps_.push_back(r);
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
    F_ = ws_.model.F0;
    F_.noalias() += ws_.model.Lambda * u_;
    y_ = ws_.y;
    s_ = ws_.s;
    const double Fz = F_(F_.size() - 1), Fx = F_(0);
    stats_.min_normal_force = std::min(stats_.min_normal_force, Fz);
    stats_.max_friction_ratio = std::max(stats_.max_friction_ratio, Fz > 0 ? std::abs(Fx) / Fz
                                                                           : std::numeric_limits<double>::infinity());
    for (std::size_t k = 0; k < m_.actuators.size(); ++k) {
      stats_.max_abs_torque = std::max(stats_.max_abs_torque, std::abs(u_(int(k))));
      if (m_.actuators[k].effort_limit > 0)
        stats_.max_torque_ratio =
            std::max(stats_.max_torque_ratio, std::abs(u_(int(k))) / m_.actuators[k].effort_limit);
    }
    stats_.max_output_error = std::max(stats_.max_output_error, y_.cwiseAbs().maxCoeff());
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
  Eigen::VectorXd q_, dq_, qn_, dqn_, u_, F_, y_;
  double s_ = 0;
  double t_step_start_ = 0;
  std::vector<StepRecord> steps_;
  WalkStats stats_;
  Status status_ = Status::Ok;
  std::string message_;
};

}  // namespace primer
