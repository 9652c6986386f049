#pragma once
// The primer's immutable description: its parameters (PrimerParams), and PrimerGovernor, which
// holds them with the constraint stack and the σ–ω map (eqs 7, 8, 12 (eq:deformed-manifold, eq:ss_sol,
// eq:ss-rep-set)) and checks the gains.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "primer/governor/constraints.hpp"
#include "primer/governor/deformation.hpp"
#include "primer/governor/impact_friction.hpp"
#include "primer/governor/output_transient.hpp"
#include "primer/governor/step_bounds.hpp"
#include "primer/governor/touchdown_bound.hpp"
#include "primer/hzd/virtual_constraints.hpp"
#include "primer/model/config.hpp"

namespace primer {

struct PrimerParams {
  double horizon = 0.08;    ///< s, prediction of the internal state
  int horizon_points = 8;   ///< evaluation points over the horizon (horizon and points are read
                            ///< when PrimerData is built)
  double max_rate = 1.5;    ///< σ̇_max, output units per second (the "extra condition")
  double impact_velocity_ratio = std::numeric_limits<double>::quiet_NaN();  ///< θ̇⁺/θ̇⁻ of the
      ///< gait's phase reset; when set, the prediction continues into the next step
  double eta = 0.01;        ///< attraction smoothing radius (σ units)
  double zeta = 0.06;       ///< influence margin of the repulsion (σ units)
  double delta = 0.01;      ///< static safety margin (σ units)
  double fd_step = 1e-5;    ///< finite-difference step for ∂c/∂σ (exact prediction; on the table
                            ///< they are tangent-linear)
  double max_offset = 0.5;  ///< box bound on each |σ_i|
  double max_accel = std::numeric_limits<double>::infinity();  ///< bound on ‖σ̈‖: limits the
      ///< output accelerations (and so the inputs) a moving deformation demands
  bool output_transient = true;  ///< add the output error's decay e^{At} z̃ to the predicted state
      ///< constraints (output_transient.hpp)
  bool input_aware = true;  ///< also bound ‖σ̈‖ by the steady-state inputs' margin to the model's
      ///< limits (inputAccelBound), and brake σ̇ in time for the impact taper
  double impact_taper = 0.1;  ///< phase interval before the impact over which σ̇_max tapers to 0:
      ///< the deformed manifold is impact-invariant only if σ does not move through the impact
  int sensitivity_outputs = 0;  ///< outputs whose sensitivity columns ∂c/∂σ_j are re-differentiated
      ///< per tick, in turn (round-robin; the others keep their values from earlier ticks of the
      ///< same step); 0: all of them every tick (exact). 1 makes an exact tick 2 predictions instead
      ///< of 1 + n_out (docs/benchmarks.md); the first tick of a step and the tick after a fault
      ///< always differentiate all
  int table_nodes = 0;  ///< > 0: the prediction interpolates tabulated zero dynamics with this many
      ///< nodes over the step (zero_dynamics_table.hpp) instead of evaluating eqs 10, 11 (eq:rest-dyn, eq:beta1) at every
      ///< point; 0: exact evaluation. Read when PrimerData is built. A tick the table cannot serve (θ
      ///< outside it, a fault near θ, α changing sign) falls back to the exact prediction
  double table_tolerance = 0.05;  ///< widest σ distance (∞-norm, output units) at which a table
      ///< node is kept before it is re-evaluated at the current σ
  double table_accuracy = 1e-3;   ///< relative error of a node's σ-linearisation that its own
      ///< tolerance aims at (measured at each re-evaluation; within table_tolerance / 64 … table_tolerance)
};

/// The prediction's time step: horizon_points points over the horizon.
inline double predictionStep(const PrimerParams& P) { return P.horizon / std::max(1, P.horizon_points - 1); }

/// Immutable governor description: constraints, parameters and the σ–ω map.
struct PrimerGovernor {
  ConstraintStack constraints;
  PrimerParams params;
  Deformation deformation;
  ImpactFriction impact;  ///< the touchdown impulse in the cone at the stack's μ (off by default)
  TouchdownBound touchdown;  ///< σ does not delay the touchdown past θ⁻ (off by default)
  StepBounds step_bounds;    ///< the configuration bounds over the whole step (off by default)

  PRIMER_INLINE PrimerGovernor(ConstraintStack c, const ControllerGains& g, PrimerParams p = {});

 private:
  PRIMER_INLINE static const PrimerParams& checkedParams(const PrimerParams& p);
  PRIMER_INLINE static const ControllerGains& checkedGains(const ControllerGains& g);
};

#if PRIMER_DEFINITIONS

PRIMER_INLINE PrimerGovernor::PrimerGovernor(ConstraintStack c, const ControllerGains& g, PrimerParams p)
    : constraints(std::move(c)), params(checkedParams(p)), deformation(checkedGains(g).Kp, g.Kd) {
  if (!isHurwitz(errorDynamicsMatrix(g.Kp, g.Kd)))
    throw InputError("PrimerGovernor: the output-error dynamics are not stable for these gains "
                     "(A = [[0, I], [-Kp, -Kd]] has an eigenvalue with real part >= 0)");
}

PRIMER_INLINE const PrimerParams& PrimerGovernor::checkedParams(const PrimerParams& p) {
  auto refuse = [](const char* what) { throw InputError(std::string("PrimerGovernor: PrimerParams::") + what); };
  if (!(std::isfinite(p.horizon) && p.horizon > 0))
    refuse("horizon must be finite and positive (s); governor/parameter_rule.hpp derives one from the gait");
  if (p.horizon_points < 1) refuse("horizon_points must be at least 1");
  if (!(std::isfinite(p.max_rate) && p.max_rate > 0)) refuse("max_rate must be finite and positive");
  if (!(p.max_offset > 0)) refuse("max_offset must be positive");
  if (!(p.eta > 0 && p.zeta >= 0 && p.delta >= 0)) refuse("eta must be positive, zeta and delta not negative");
  if (p.table_nodes < 0) refuse("table_nodes must be 0 (exact prediction) or positive");
  return p;
}

PRIMER_INLINE const ControllerGains& PrimerGovernor::checkedGains(const ControllerGains& g) {
  if (g.Kp.rows() != g.Kp.cols() || g.Kd.rows() != g.Kp.rows() || g.Kd.cols() != g.Kp.rows())
    throw InputError("PrimerGovernor: Kp and Kd must be square and of the same size");
  if (!g.Kp.allFinite() || !g.Kd.allFinite()) throw InputError("PrimerGovernor: gains are not finite");
  return g;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
