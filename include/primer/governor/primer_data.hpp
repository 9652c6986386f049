#pragma once
// The primer's workspace (PrimerData, one per controller and thread) and the report of a tick.
#include <algorithm>
#include <limits>
#include <vector>

#include "primer/governor/primer_params.hpp"
#include "primer/hzd/zero_dynamics_table.hpp"
#include "primer/model/config.hpp"

namespace primer {

/// What the governor decided in one tick, for logs and plots.
struct PrimerReport {
  Status status = Status::Ok;
  bool recovering = false;  ///< a steady-state violation was predicted
  int violations = 0;       ///< constraints whose predicted minimum is below zero
  int unreachable = -1;     ///< a violated constraint σ cannot move (Status::Unreachable), or −1
  int critical = -1;        ///< constraint with the smallest normalised margin (the stack's size:
                            ///< the touchdown's friction, governor/impact_friction.hpp)
  double margin = std::numeric_limits<double>::infinity();  ///< its margin in σ units
  double accel_bound = std::numeric_limits<double>::infinity();  ///< the ‖σ̈‖ bound of this tick
  double phase_at_fault = 0;  ///< θ where a fault was found: the prediction point, or for lost
                              ///< transversality the θ at which α crosses zero
  bool tabulated = false;     ///< the prediction used the zero-dynamics table (table_nodes > 0)
  bool impact_ahead = false;  ///< the horizon reaches the impact, and c_I joined the field
  double impact_friction = std::numeric_limits<double>::quiet_NaN();  ///< c_I(σ) when it did
  bool touchdown_bound = false;  ///< σ was projected back so as not to delay the touchdown
};

/// One point of the tabulated prediction: the internal state and where it sits in the table.
struct TabulatedPoint {
  double theta = 0, dtheta = 0, ddtheta = 0;
  bool transition = false;  ///< on the transition's table (PrimerData::transition_table)
  ZeroDynamicsTable::Stencil stencil;
};

/// Workspace of the governor (one per controller/thread).
struct PrimerData {
  HzdData hzd;                 ///< restriction-dynamics scratch
  Eigen::VectorXd sigma;       ///< applied offset σ (state of the governor)
  Eigen::VectorXd sigma_rate;  ///< σ̇ of the last tick
  Eigen::VectorXd v, c, cmin;  ///< constraint argument, values, horizon minima
  Eigen::MatrixXd C0, C1;      ///< constraint values along the nominal / perturbed prediction
  Eigen::MatrixXd T;           ///< the output transient's share of C0 (state constraints)
  std::vector<int> kmin;       ///< horizon index of each constraint's minimum
  Eigen::VectorXd v0;          ///< v at the current internal state
  Eigen::MatrixXd dcds;        ///< ∂c_i/∂σ at those points (rows)
  Eigen::MatrixXd grad_v;      ///< ∂c/∂v at the current point
  Eigen::VectorXd c0, sig_tmp, rho, z, gz, phiz, tmp_n, unit, gain_col;
  // Tabulated prediction (table_nodes > 0): each point's state, stencil, coefficients, v, the
  // manifold's ν and ν', and tangents (rows 3j … 3j + 2: ∂θ, ∂θ̇, ∂θ̈ by σ_j), for the
  // tangent-linear sensitivities.
  std::vector<TabulatedPoint> path;
  Eigen::MatrixXd path_w, path_v, path_nu, path_dnu, path_tangent;
  Eigen::VectorXd tan_a, tan_b, dv;  ///< ∂θ/∂σ, ∂θ̇/∂σ at the current point; ∂v/∂σ_j
  Eigen::RowVectorXd grad_row;       ///< a custom constraint's gradient
  ImpactImpulseData impact;          ///< the touchdown's friction (PrimerGovernor::impact)
  Eigen::RowVectorXd impact_dcds;    ///< ∂c_I/∂σ
  Eigen::RowVectorXd touchdown_dz;   ///< ∂z_sw(θ⁻)/∂σ (the touchdown bound)
  Eigen::VectorXd impact_error, impact_sigma;  ///< output error predicted at the impact; scratch
  double impact_theta = std::numeric_limits<double>::quiet_NaN();  ///< the last predicted touchdown
  PrimerReport report;
  bool dcds_valid = false;  ///< dcds holds every column from this step (sensitivity_outputs > 0)
  int next_output = 0;      ///< the round-robin's next column
  int step_rows = 0;        ///< prediction points before the next impact (the transient ends there)
  bool impact_ahead = false;  ///< a prediction of this tick crossed θ⁻,
  int impact_row = 0;         ///< after this point of it,
  double impact_dtheta = 0;   ///< at this phase rate θ̇⁻
  double last_theta = 0;    ///< θ of the last tick (a step boundary invalidates dcds)
  std::vector<char> rows_needed;  ///< horizon points whose perturbed constraints the sensitivities use
  ZeroDynamicsTable table;        ///< tabulated zero dynamics (used when table_nodes > 0)
  ZeroDynamicsTable transition_table;  ///< the same on the post-impact transition's manifold
  OutputTransient transient;      ///< e^{A t_k} at the prediction's points
  ConstraintValues constraint_values;  ///< μ and the bounds this tick (from the stack's defaults;
                                       ///< the caller may change them between ticks)

  /// table_phases: node phases of the zero-dynamics table (used when params.table_nodes > 0);
  /// empty: table_nodes nodes uniform in s (PrimedControllerData passes OrbitTable::tablePhases
  /// of the thruster window's target orbit when it has one).
  PRIMER_INLINE PrimerData(const Model& m, const VirtualConstraints& vc, const PrimerGovernor& gov,
                           std::vector<double> table_phases = {});
};

#if PRIMER_DEFINITIONS

PRIMER_INLINE PrimerData::PrimerData(const Model& m, const VirtualConstraints& vc, const PrimerGovernor& gov,
                                     std::vector<double> table_phases)
    : hzd(m, vc.size()), sigma(Eigen::VectorXd::Zero(vc.size())), sigma_rate(Eigen::VectorXd::Zero(vc.size())),
      v(Eigen::VectorXd::Zero(gov.constraints.layout().size())), c(gov.constraints.size()),
      cmin(gov.constraints.size()),
      C0(std::max(1, gov.params.horizon_points), gov.constraints.size()),
      C1(std::max(1, gov.params.horizon_points), gov.constraints.size()),
      T(std::max(1, gov.params.horizon_points), gov.constraints.size()), kmin(gov.constraints.size()),
      v0(gov.constraints.layout().size()),
      dcds(gov.constraints.size(), vc.size()),
      grad_v(gov.constraints.size(), gov.constraints.layout().size()), c0(gov.constraints.size()),
      sig_tmp(vc.size()), rho(vc.size()), z(2 * vc.size()), gz(2 * vc.size()), phiz(2 * vc.size()),
      tmp_n(vc.size()), unit(vc.size()), gain_col(vc.size()), tan_a(vc.size()), tan_b(vc.size()),
      dv(gov.constraints.layout().size()), grad_row(gov.constraints.layout().size()), impact(m),
      impact_dcds(vc.size()), touchdown_dz(vc.size()), impact_error(2 * vc.size()), impact_sigma(vc.size()),
      rows_needed(std::size_t(std::max(1, gov.params.horizon_points)), 0),
      table(m, vc.size(),
            table_phases.empty() ? ZeroDynamicsTable::uniformPhases(gov.params.table_nodes) : std::move(table_phases),
            gov.params.table_tolerance, gov.params.table_accuracy),
      transition_table(m, vc.size(), table.phases(), gov.params.table_tolerance, gov.params.table_accuracy),
      transient(gov.deformation.Kp, gov.deformation.Kd,
                predictionStep(gov.params), gov.params.horizon_points),
      constraint_values(gov.constraints.defaults()) {
  const int points = std::max(1, gov.params.horizon_points);
  path.resize(std::size_t(points));
  path_w.resize(table.size(), points);
  path_v.resize(v.size(), points);
  path_nu.resize(m.nq, points);
  path_dnu.resize(m.nq, points);
  path_tangent.resize(3 * vc.size(), points);
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
