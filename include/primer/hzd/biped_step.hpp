#pragma once
// One step of a planar biped, shared by the HZD closed loop (closed_loop.hpp) and the primed
// walker (sim/biped_walker.hpp): the swing-foot guard, the impact reset and its record, the
// extremes seen over a run, and the state on the manifold at (θ, θ̇).
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>
#include "primer/hzd/impact.hpp"
#include "primer/hzd/zero_dynamics.hpp"
#include "primer/model/config.hpp"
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

/// Guard of a planar biped (shared by HzdClosedLoop and sim/biped_walker.hpp): the swing-foot
/// height above the ground while armed (phase s > arm_phase and the swing foot moving down),
/// else +1, so lift-off and mid-step scuffing do not trigger an impact.
PRIMER_INLINE double swingFootGuard(const Model& m, const VirtualConstraints& vc, const Relabeling& rl,
                                    Data<double>& d, const Eigen::VectorXd& x, double arm_phase,
                                    double ground_height);

/// Reset map of a planar biped (shared by HzdClosedLoop and sim/biped_walker.hpp): rigid impact
/// (impactMap) then relabelling (relabel), in place on x = [q; q̇]. Fills the step record r
/// (index and t_start are the caller's); on failure x is left unchanged and r.status says why.
PRIMER_INLINE Status impactReset(const Model& m, const VirtualConstraints& vc, const Relabeling& rl,
                                 Data<double>& d, double t, Eigen::VectorXd& x, StepRecord& r);

#if PRIMER_DEFINITIONS

PRIMER_INLINE double swingFootGuard(const Model& m, const VirtualConstraints& vc, const Relabeling& rl,
                                    Data<double>& d, const Eigen::VectorXd& x, double arm_phase,
                                    double ground_height) {
  const int n = m.nq;
  const double s = (vc.phase.dot(x.head(n)) - vc.theta_plus) / vc.phaseSpan();
  if (!(s > arm_phase)) return 1.0;
  forwardKinematics(m, d, x.head(n));
  forwardVelocities(m, d, x.tail(n));
  if (!(pointVelocity(d, rl.swing).z() < 0)) return 1.0;
  return pointPosition(d, rl.swing).z() - ground_height;
}

PRIMER_INLINE Status impactReset(const Model& m, const VirtualConstraints& vc, const Relabeling& rl,
                                 Data<double>& d, double t, Eigen::VectorXd& x, StepRecord& r) {
  const int n = m.nq;
  const Eigen::VectorXd q = x.head(n), dq = x.tail(n);
  r.t_impact = t;
  r.period = t - r.t_start;
  r.s_minus = (vc.phase.dot(q) - vc.theta_plus) / vc.phaseSpan();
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

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
