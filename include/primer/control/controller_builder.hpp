#pragma once
// One call from a model and a gait to a primed controller (docs/primer.md, "The controller
// builder"): the constraint stack from named options, the output gains, the primer's parameters
// from the parameter rule, the thruster window and the contact relief by thruster name, and the
// orbit table and impact velocity ratio computed from the gait.
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "primer/governor/parameter_rule.hpp"
#include "primer/control/primed_controller.hpp"
#include "primer/hzd/gait.hpp"
#include "primer/model/config.hpp"

namespace primer {

/// A bound on one coordinate, by name.
struct CoordinateBound {
  std::string coordinate;
  double value = 0;
  std::string name = "";  ///< the constraint's name (default: "<coordinate> <= max" or ">= min")
};

/// A constraint of the user's, c(v) >= 0 on v = [q; q̇; u; F] (ConstraintLayout), with its gradient
/// (ConstraintStack::add). It must not throw: a NaN value makes the tick a NonFiniteInput fault.
struct CustomConstraint {
  std::string name;
  std::function<double(const Eigen::VectorXd& v, GradientRef grad)> function;
};

/// What the controller keeps and how it acts, by name. Every field has a default rule.
struct ControllerOptions {
  // The governor's constraints (governor/constraints.hpp); μ and the offsets stay run-time values.
  double mu = 0.6;                    ///< friction cone |F_t| ≤ μ F_n; ≤ 0: no cone
  bool impact_friction = true;        ///< also the touchdown impulse in the cone (planar bipeds, with the cone)
  bool touchdown_bound = true;        ///< σ does not delay the touchdown past θ⁻ (planar bipeds)
  bool step_bounds = true;            ///< the configuration bounds over the whole step (step_bounds.hpp)
  double min_normal_force = std::numeric_limits<double>::quiet_NaN();  ///< F_n ≥ this (N); NaN: 0.3 m g; ≤ 0: none
  double torque_fraction = 1.0;       ///< |u_k| ≤ this × the URDF effort of each joint motor
  bool thrust_limits = true;          ///< the thrusters' URDF bounds
  std::vector<CoordinateBound> max_coordinates, min_coordinates;  ///< state bounds q_i ≤ / ≥ value
  std::vector<CustomConstraint> custom_constraints;  ///< the user's own, after the named ones
  // The IO-linearising controller.
  double wn = 0;                      ///< output bandwidth (rad/s): Kp = wn², Kd = 2 wn; 0: the gait's gains
  // The governor.
  bool primer = true;                 ///< false: the gait's controller, unprimed
  std::optional<PrimerParams> params; ///< default: the parameter rule for the gait (ruleParams)
  // Thrusters, by name.
  bool window = false;                ///< the thruster window (hybrid invariance of the deformed manifold);
                                      ///< off: in DART it doubles the falls (docs/dart.md, "Ablation")
  std::optional<std::vector<std::string>> window_thrusters;  ///< default: every thruster
  double window_begin = ThrusterWindow::default_begin, window_end = ThrusterWindow::default_end;
  double window_gain = ThrusterWindow::default_gain;
  std::vector<std::string> relief_thrusters;  ///< contact relief by thrust (filters/contact_relief.hpp); empty: off
};

/// θ̇⁺/θ̇⁻ of the gait's zero dynamics at its fixed point (the zero dynamics do not depend on the
/// output gains; g only builds the table).
PRIMER_INLINE double impactVelocityRatio(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                                         double dtheta_plus);

/// The constraint stack of the options.
PRIMER_INLINE ConstraintStack controllerConstraints(const Model& m, const ControllerOptions& o);

/// A primed controller for model m (which must outlive it) walking gait g. Throws InputError or
/// ModelError naming the option or name that does not fit.
PRIMER_INLINE PrimedController buildController(const Model& m, const Gait& g, const ControllerOptions& o = {});

#if PRIMER_DEFINITIONS

PRIMER_INLINE double impactVelocityRatio(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                                         double dtheta_plus) {
  const OrbitTable t = OrbitTable::build(m, vc, g, dtheta_plus, Eigen::VectorXd::Zero(m.nu()));
  double dth, slope;
  t.at(vc.theta_minus, dth, slope);
  return dtheta_plus / dth;
}

PRIMER_INLINE ConstraintStack controllerConstraints(const Model& m, const ControllerOptions& o) {
  ConstraintStack cs(m);
  if (o.mu > 0) cs.frictionCone(o.mu);
  const double f_min = std::isnan(o.min_normal_force) ? 0.3 * m.totalMass() * m.gravity.norm() : o.min_normal_force;
  if (f_min > 0) cs.minNormalForce(f_min);
  if (!m.actuators.empty()) cs.actuatorLimits(o.torque_fraction);
  if (o.thrust_limits && !m.thrusters.empty()) cs.thrustLimits();
  for (const auto& b : o.max_coordinates) cs.maxCoordinate(b.coordinate, b.value, b.name);
  for (const auto& b : o.min_coordinates) cs.minCoordinate(b.coordinate, b.value, b.name);
  for (const auto& k : o.custom_constraints) {
    if (k.name.empty() || !k.function)
      throw InputError(m.source + ": ControllerOptions.custom_constraints: each needs a name and a function");
    cs.add(k.name, k.function);
  }
  return cs;
}

namespace detail {
PRIMER_INLINE std::vector<int> thrusterInputs(const Model& m, const std::vector<std::string>& names, const char* what) {
  std::vector<int> k;
  for (const auto& n : names) {
    int idx = -1;
    for (std::size_t t = 0; t < m.thrusters.size(); ++t)
      if (m.thrusters[t].name == n) idx = int(m.actuators.size() + t);
    if (idx < 0) {
      std::string list;
      for (const auto& t : m.thrusters) list += (list.empty() ? "" : ", ") + t.name;
      throw InputError(m.source + ": ControllerOptions." + what + ": no thruster '" + n + "' (the model has: " +
                       (list.empty() ? "none" : list) + ")");
    }
    k.push_back(idx);
  }
  return k;
}
}  // namespace detail

PRIMER_INLINE PrimedController buildController(const Model& m, const Gait& g, const ControllerOptions& o) {
  g.vc.validate(m);
  if (!(o.wn >= 0) || !std::isfinite(o.wn)) throw InputError(m.source + ": ControllerOptions.wn must be >= 0");
  if (!(o.torque_fraction > 0)) throw InputError(m.source + ": ControllerOptions.torque_fraction must be positive");
  ControllerGains gains = g.gains;
  if (o.wn > 0) {
    const int n = g.vc.size();
    gains.Kp = o.wn * o.wn * Eigen::MatrixXd::Identity(n, n);
    gains.Kd = 2 * o.wn * Eigen::MatrixXd::Identity(n, n);
  }
  PrimerParams pp = o.params ? *o.params : ruleParams(m, g.vc, gains, g.dtheta_plus);
  if (!std::isfinite(pp.impact_velocity_ratio))
    pp.impact_velocity_ratio = impactVelocityRatio(m, g.vc, g.gains, g.dtheta_plus);
  std::vector<std::string> all;
  for (const auto& t : m.thrusters) all.push_back(t.name);
  const std::vector<int> window = detail::thrusterInputs(m, o.window_thrusters ? *o.window_thrusters : all, "window_thrusters");
  PrimedController c{&m, g.vc, gains, PrimerGovernor(controllerConstraints(m, o), gains, pp), ThrusterWindow{},
                     o.primer, o.window && !window.empty()};
  c.window.s_begin = o.window_begin;
  c.window.s_end = o.window_end;
  c.window.gain = o.window_gain;
  c.window.thrusters = window;
  if (o.impact_friction && o.mu > 0 && m.stance == StanceKind::Planar) c.governor.impact = {true, g.relabeling.swing};
  if (o.touchdown_bound && m.stance == StanceKind::Planar)
    c.governor.touchdown = touchdownBound(m, g.vc, g.relabeling.swing);
  if (o.step_bounds) c.governor.step_bounds = stepBounds(m, g.vc, c.governor.constraints);
  if (o.primer) c.relief.thrusters = detail::thrusterInputs(m, o.relief_thrusters, "relief_thrusters");
  c.window.orbit = OrbitTable::build(m, g.vc, gains, g.dtheta_plus, Eigen::VectorXd::Zero(m.nu()));
  return c;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
