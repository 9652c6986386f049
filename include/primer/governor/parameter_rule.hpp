#pragma once
// The primer's parameters from the gait, for any robot and case (docs/primer.md, "The parameter
// rule"): the horizon a fraction of the step time (what the governor must see coming at the end
// of a step, where friction fails, is a third of a step away when a deformation started then
// still has time to act), a fixed number of points over it, and the table's nodes from the
// Bezier degree. The margins and the rate bound stay PrimerParams' defaults: they are in σ
// units, the outputs' own, for every robot.
#include <algorithm>

#include "primer/governor/primer_params.hpp"
#include "primer/hzd/orbit_table.hpp"
#include "primer/model/config.hpp"

namespace primer {

struct ParameterRule {
  double horizon_fraction = 0.3;  ///< horizon = this × the undeformed step time
  int horizon_points = 10;
  int nodes_per_degree = 4;       ///< table nodes = max(min_nodes, this × Bezier degree)
  int min_nodes = 40;
};

/// The rule's horizon (s) for the gait (vc, θ̇⁺) under the gains g.
PRIMER_INLINE double ruleHorizon(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                                 double dtheta_plus, const ParameterRule& rule = {});

/// PrimerParams for the gait (vc, θ̇⁺) under the gains g: the horizon, its points and the
/// table's nodes by the rule; base's other fields are kept (impact_velocity_ratio is the robot's
/// impact, not the rule's).
PRIMER_INLINE PrimerParams ruleParams(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                                      double dtheta_plus, PrimerParams base = {}, const ParameterRule& rule = {});

#if PRIMER_DEFINITIONS

PRIMER_INLINE double ruleHorizon(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                                 double dtheta_plus, const ParameterRule& rule) {
  return rule.horizon_fraction * OrbitTable::build(m, vc, g, dtheta_plus, Eigen::VectorXd::Zero(m.nu())).stepTime();
}

PRIMER_INLINE PrimerParams ruleParams(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                                      double dtheta_plus, PrimerParams base, const ParameterRule& rule) {
  base.horizon = ruleHorizon(m, vc, g, dtheta_plus, rule);
  base.horizon_points = rule.horizon_points;
  const int degree = int(vc.bezier_coeffs.cols()) - 1;
  base.table_nodes = std::max(rule.min_nodes, rule.nodes_per_degree * degree);
  return base;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
