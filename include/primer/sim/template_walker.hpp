#pragma once
// A spatial biped walking on its pinned foot through its template (template_gait.hpp): the
// task-space law (task_space_law.hpp) at every control period, its input held over the period and
// saturated at the model's limits, the stance flow by RK4 with the loop closures projected after
// each step (projectOntoLoops), and a rigid impact with the mirrored relabelling (impact.hpp) when
// the swing foot reaches the ground after mid-step. When an input is spare (the torso's yaw left
// free) the thrusters run the template's speed loop (template_thrust.hpp): their pitch references
// and the row that holds their thrusts' sum come from the split of κ m g ẑ plus the force that
// pulls the centre of mass's velocity to the template orbit's. The walk ends in a fall on a lift-off or a slip
// of the stance foot (its GRF against μ and the circular cone), an impact the ground cannot give
// (a pulling or sliding impulse), a law that gives up (its Status) or a state that leaves its
// finite range; the result says which and when. The plant is the controller's model (the pinned
// plant is the model's own check; DART judges the contact).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "primer/hzd/impact.hpp"
#include "primer/hzd/task_space_law.hpp"
#include "primer/hzd/template_gait.hpp"
#include "primer/hzd/template_thrust.hpp"
#include "primer/integrate/rk4.hpp"
#include "primer/model/input_limits.hpp"

namespace primer {

struct TemplateWalkConfig {
  double t_end = 2.0;
  double control_dt = 1e-3;  ///< the law's period; also the RK4 step
  double mu = 0.7;           ///< the ground's friction coefficient
  double omega = 20;         ///< the outputs' bandwidth: K_p = ω² I, K_d = 2 ω I (critically damped)
  double transition = 0.35;  ///< the post-impact transition's length in s (0: none)
  double speed_share = 0.25; ///< the speed loop's gain k_v = speed_share ω (template_thrust.hpp): a
                             ///< quarter of the outputs' bandwidth, so that the thrusters' pitch (an
                             ///< output at ω) follows it; 0: thrust straight up, no speed loop
};

struct TemplateWalkResult {
  int steps = 0;
  double t = 0;                      ///< where the walk ended
  Status status = Status::Ok;        ///< Ok: t_end reached; else what ended it
  bool fell() const { return status != Status::Ok; }
  double max_output_error = 0;       ///< max |y| over the walk
  double max_friction_ratio = 0;     ///< max |F_t| / F_n of the stance GRF
  double min_normal_force = std::numeric_limits<double>::infinity();
  double saturated_fraction = 0;     ///< share of control periods with an input at its limit
  std::vector<double> step_times;    ///< the impacts' times
};

/// Walks from (q, q̇) (a step's start, e.g. templateInitialState) until t_end or a fall.
PRIMER_INLINE TemplateWalkResult walkTemplate(const Model& m, const TemplateEmbedding& e, const TemplateGait& g,
                                              const Relabeling& rl, const TemplateWalkConfig& cfg,
                                              Eigen::VectorXd q, Eigen::VectorXd qd);

#if PRIMER_DEFINITIONS

PRIMER_INLINE TemplateWalkResult walkTemplate(const Model& m, const TemplateEmbedding& e, const TemplateGait& g,
                                              const Relabeling& rl, const TemplateWalkConfig& cfg,
                                              Eigen::VectorXd q, Eigen::VectorXd qd) {
  const int n = e.size(), nq = m.nq, nu = m.nu();
  // The thrusters carry the weight the template leaves them, κ m g in all, shared equally (the
  // nominal input; the motors idle at u₀). With a spare input their sum is a row of the law, set
  // with their pitch references by the speed loop.
  const bool spare = e.size() < nu;
  TaskLawData w(m, e, spare ? 1 : 0);
  const double weight = g.spec.thrust_share * m.totalMass() * -m.gravity.z();
  for (std::size_t k = 0; k < m.thrusters.size(); ++k) {
    const int i = int(m.actuators.size() + k);
    w.u_nominal(i) = weight / double(m.thrusters.size());
    if (spare) w.input_rows(0, i) = 1;
  }
  ThrustMap map;
  std::vector<int> pitch_rows;  // the embedding's row of each vectored thruster's pitch
  if (spare) {
    if (e.torso < 0) throw ModelError(m.source + ": walkTemplate's speed loop needs the torso in the embedding");
    map = makeThrustMap(m, m.bodies[std::size_t(e.torso)].name);
    const int first = 2 + e.torsoRows() + 3 * int(e.points.size());
    for (const VectoredThruster& v : map.thrusters) {
      const auto it = std::find(e.joints.begin(), e.joints.end(), v.joint);
      if (it == e.joints.end())
        throw ModelError(m.source + ": walkTemplate's speed loop turns thruster '" + m.thrusters[std::size_t(v.thruster)].name +
                         "', whose pitch joint the embedding must hold (EmbeddingOptions::joints)");
      pitch_rows.push_back(first + int(it - e.joints.begin()));
    }
  }
  ThrustSplit split(int(map.thrusters.size()));
  Eigen::Vector3d thrust_force;
  OutputReference ref(n);
  OutputTransition tr;
  tr.coeffs = Eigen::MatrixXd::Zero(n, 4);
  const Eigen::MatrixXd Kp = cfg.omega * cfg.omega * Eigen::MatrixXd::Identity(n, n),
                        Kd = 2 * cfg.omega * Eigen::MatrixXd::Identity(n, n);
  Data<double> d(m);
  Eigen::VectorXd u(nu), us(nu), x(2 * nq), dx(2 * nq);
  TemplateWalkResult res;
  forwardKinematics(m, d, q);
  Eigen::Vector3d swing_start = pointPosition(d, rl.swing), foot = pointPosition(d, m.contact);
  const auto flow = [&](double, const Eigen::VectorXd& xs) {
    dx.head(nq) = xs.tail(nq);
    if (stanceAcceleration(m, d, xs.head(nq), xs.tail(nq), us) == Status::Ok) dx.tail(nq) = d.qdd;
    else dx.tail(nq).setConstant(std::numeric_limits<double>::quiet_NaN());  // ends the walk: Diverged
    return dx;
  };
  int ticks = 0, saturated = 0;
  double t = 0;
  const auto end = [&](Status st) {
    res.status = st;
    res.t = t;
    res.saturated_fraction = ticks ? double(saturated) / ticks : 0;
    return res;
  };
  while (t < cfg.t_end - 1e-12) {
    Status st = taskSpaceOutputs(m, e, w, q, qd);
    if (st == Status::Ok) {
      templateReference(g, e, w.outputs, foot, swing_start, ref, &tr);
      if (spare) st = templateThrust(m, g, map, w.model, w.outputs, cfg.speed_share * cfg.omega, thrust_force, split);
    }
    if (st == Status::Ok && spare) {
      for (std::size_t k = 0; k < pitch_rows.size(); ++k) {
        ref.yd(pitch_rows[k]) = split.angle(int(k));
        ref.dyd(pitch_rows[k]) = ref.ddyd(pitch_rows[k]) = 0;
      }
      w.input_values(0) = split.thrust.sum();
    }
    if (st == Status::Ok) st = taskSpaceInput(e, w, ref, Kp, Kd, qd, u);
    if (st != Status::Ok) return end(st);
    res.max_output_error = std::max(res.max_output_error, w.y.cwiseAbs().maxCoeff());
    bool sat = false;
    for (int k = 0; k < nu; ++k) {
      us(k) = std::clamp(u(k), inputLower(m, k), inputUpper(m, k));
      sat = sat || us(k) != u(k);
    }
    ++ticks;
    saturated += sat;
    x << q, qd;
    x = rk4Step(flow, t, x, cfg.control_dt);
    t += cfg.control_dt;
    q = x.head(nq);
    qd = x.tail(nq);
    if (!q.allFinite() || !qd.allFinite()) return end(Status::Diverged);
    projectOntoLoops(m, d, q, qd);
    if (stanceAcceleration(m, d, q, qd, us) != Status::Ok) return end(Status::SingularMassMatrix);
    const double fn = d.F(2), ratio = std::hypot(d.F(0), d.F(1)) / fn;
    res.min_normal_force = std::min(res.min_normal_force, fn);
    if (!(fn > 0)) return end(Status::LiftOff);
    res.max_friction_ratio = std::max(res.max_friction_ratio, ratio);
    if (ratio > cfg.mu) return end(Status::Slip);
    forwardKinematics(m, d, q);
    if (pointPosition(d, rl.swing).z() <= 0 && templatePhase(g, w.outputs.phi) > 0.5) {
      const ImpactResult imp = impactMap(m, d, rl, q, qd);
      if (imp.status != Status::Ok) return end(imp.status);
      if (!(imp.impulse(2) > 0) || std::hypot(imp.impulse(0), imp.impulse(1)) > cfg.mu * imp.impulse(2))
        return end(imp.impulse(2) > 0 ? Status::Slip : Status::LiftOff);
      Eigen::VectorXd qn, dqn;
      relabel(m, d, rl, q, imp.dq_plus, qn, dqn);
      q = qn;
      qd = dqn;
      forwardKinematics(m, d, q);
      swing_start = pointPosition(d, rl.swing);
      foot = pointPosition(d, m.contact);
      ++res.steps;
      res.step_times.push_back(t);
      // The outputs' error right after the impact, against the reference without a transition.
      if (taskSpaceOutputs(m, e, w, q, qd) == Status::Ok) {
        tr.end = -1;
        templateReference(g, e, w.outputs, foot, swing_start, ref);
        w.y = w.outputs.h - ref.yd;
        w.dy = w.outputs.dh - ref.dyd * w.outputs.dphi;
        beginTemplateTransition(g, w.outputs, w.y, w.dy, cfg.transition, tr);
      }
    }
  }
  return end(Status::Ok);
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
