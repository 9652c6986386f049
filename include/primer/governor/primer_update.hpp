#pragma once
// The primer update law: an optimization-free explicit reference governor (ERG; Nicotra and
// Garone) acting on the manifold offset σ (eq 7 (eq:deformed-manifold)), as laid out in docs/primer.md.
//
//   σ̇ = σ̇_max · ρ(σ) / max(1, ‖ρ‖)   (no violation predicted)
//   σ̇ = σ̇_max · ρ / ‖ρ‖              (a violation is predicted: recover)
//
// - Prediction: the internal state (θ, θ̇) is propagated along the restriction dynamics
//   (eq 10 (eq:rest-dyn)) on Γ_σ (with the post-impact transition c(s) while the controller tracks it) over a short
//   horizon; the constraints are evaluated on those steady-state points (inputs and GRF are
//   algebraic there, as in Section 4 of the paper), and the state constraints also carry the
//   output error's closed-form decay e^{At} z̃ (output_transient.hpp), which replaces the ERG's
//   dynamic safety margin (docs/theory.md, "The output transient").
// - Navigation field ρ: attraction to the target σ_r = 0 (the undeformed gait) plus repulsion from
//   each predicted constraint boundary within the influence margin ζ, along its σ-gradient; once
//   the horizon reaches the impact, also from the touchdown's friction (impact_friction.hpp).
// - The touchdown by θ⁻: σ is projected onto the offsets that leave the swing foot no higher at θ⁻
//   than the gait does (touchdown_bound.hpp).
// - The "extra condition" for convergence to Γ_σ with time-varying σ is the rate bound σ̇_max: the
//   outputs follow σ through the stable filter K_p/(s² + K_d s + K_p), so the tracking error stays
//   below ‖K_d K_p⁻¹‖ σ̇_max (scalar gains: k_d/k_p · σ̇_max) once transients decay (tested).
// - Input-aware acceleration bound: through the same filter (eq 6 (eq:output-dyn)) the outputs' ÿ
//   stay below sup ‖σ̈‖ (its impulse response is positive with unit gain), so the input a moving σ adds to the
//   steady state is at most |(L_gL_fh)⁻¹| σ̈; σ̈ is bounded so that this fits in the margin the
//   steady-state inputs leave to the model's limits, σ̇ so that it can reverse within the
//   prediction horizon (a violation seen at its end is still met) and brake in time for the
//   impact taper.
#include <algorithm>
#include <cmath>

#include "primer/governor/navigation.hpp"
#include "primer/governor/rate_limits.hpp"
#include "primer/governor/sensitivities.hpp"

namespace primer {

/// One governor tick of length dt at the measured state. `ctrl` is the controller workspace of
/// this tick (after ioLinearizingControl at the same state), used for the internal state, the
/// output error and the transient. Updates pd.sigma and pd.report; returns the status.
template <class D1>
Status primerUpdate(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                    const PrimerGovernor& gov, PrimerData& pd, const HzdData& ctrl,
                    const Eigen::MatrixBase<D1>& u_free, double dt) {
  const PrimerParams& P = gov.params;
  const int nC = gov.constraints.size(), n = vc.size();
  PrimerReport& rep = pd.report;
  rep = PrimerReport{};
  // Columns kept from earlier ticks are only valid within the same step and after a good tick.
  const double dir = vc.phaseSpan() > 0 ? 1.0 : -1.0;
  if (dir * (ctrl.outputs.theta - pd.last_theta) < 0) pd.dcds_valid = false;
  pd.last_theta = ctrl.outputs.theta;
  const bool all_columns = P.sensitivity_outputs <= 0 || P.sensitivity_outputs >= n || !pd.dcds_valid;
  pd.dcds_valid = false;  // until this tick completes
  if (!std::isfinite(dt) || !(dt > 0)) {
    rep.status = std::isfinite(dt) ? Status::InvalidArgument : Status::NonFiniteInput;
    rep.phase_at_fault = ctrl.outputs.theta;
    return rep.status;
  }
  // 1-2. Predicted minima and their sensitivities, on the table when it is enabled; a tick it
  //      cannot serve is predicted exactly from the start.
  const int columns = all_columns ? n : P.sensitivity_outputs;
  if (predictTick(m, vc, g, gov, pd, ctrl, u_free, all_columns, columns) < 0) return rep.status;
  if (!all_columns) pd.next_output = (pd.next_output + columns) % n;
  // 2b. The touchdown's friction, once the horizon reaches the impact (impact_friction.hpp).
  if (gov.impact.enabled && pd.impact_ahead) {
    const Status st = detail::impactSensitivity(m, vc, gov, pd, ctrl);
    if (st != Status::Ok) {
      rep.status = st;
      rep.phase_at_fault = vc.theta_minus;
      return st;
    }
    rep.impact_ahead = true;
  }
  // 3. Navigation field: attraction to σ_r = 0 plus repulsion from near boundaries.
  const double dist = pd.sigma.norm();
  const bool violated = navigationField(gov, pd);
  bool conflict = false;
  if (violated) {
    for (int i = 0; i < nC; ++i)
      if (pd.cmin(i) < 0 && pd.dcds.row(i).dot(pd.rho) <= 0) conflict = true;
    if (rep.impact_ahead && rep.impact_friction < 0 && pd.impact_dcds.dot(pd.rho) <= 0) conflict = true;
  }
  // 4. Update σ (explicit Euler at the control rate), the rate tapering to zero at the impact and
  //    its change bounded by the inputs' margin.
  const double rn = pd.rho.norm();
  rep.accel_bound = P.input_aware ? std::min(P.max_accel, inputAccelBound(m, g, pd, ctrl, gov.constraints.layout()))
                                  : P.max_accel;
  double rate = taperedRate(vc, P, ctrl.outputs.theta);
  if (P.input_aware)  // a rate it can reverse within the horizon, and stop from before the impact
    rate = std::min({rate, 0.5 * rep.accel_bound * P.horizon,
                     brakingRate(vc, ctrl.outputs.theta, ctrl.outputs.dtheta, rep.accel_bound)});
  rep.recovering = violated;
  const bool stalled = violated && !(rn > 1e-12);  // the field vanishes at a predicted violation
  if (violated && !stalled) pd.tmp_n = (rate / rn) * pd.rho;
  else if (violated) pd.tmp_n.setZero();
  else pd.tmp_n = (rate / std::max(1.0, rn)) * pd.rho;
  limitAcceleration(rep.accel_bound, pd, pd.tmp_n, dt);
  if (!violated && rep.margin > P.zeta && dist <= rate * dt) {
    pd.sigma.setZero();  // attraction alone acts and reaches the target within this tick
    pd.sigma_rate.setZero();
  } else {
    pd.sigma += dt * pd.tmp_n;
    pd.sigma_rate = pd.tmp_n;
  }
  pd.sigma = pd.sigma.cwiseMax(-P.max_offset).cwiseMin(P.max_offset);
  // 5. The touchdown by θ⁻: σ back onto the offsets that do not delay it (touchdown_bound.hpp).
  //    The box stays the hard bound: where the projection's steps along ∂z/∂σ leave it (far from
  //    the orbit), σ is clamped back, and the touchdown bound holds only as far as the box allows.
  if (gov.touchdown.enabled && projectTouchdown(m, vc, gov.touchdown, pd.hzd, pd.sigma, pd.touchdown_dz)) {
    rep.touchdown_bound = true;
    pd.sigma = pd.sigma.cwiseMin(P.max_offset).cwiseMax(-P.max_offset);  // back into the box
  }
  rep.status = rep.unreachable >= 0 ? Status::Unreachable : conflict || stalled ? Status::Infeasible : Status::Ok;
  pd.dcds_valid = true;
  return rep.status;
}

}  // namespace primer
