#pragma once
// The primer's exact prediction: the internal state (θ, θ̇) propagated along the restriction
// dynamics (eq 10 (eq:rest-dyn)) on Γ_σ over the horizon, through a predicted impact, with the constraint
// values at every point (step 1 of primerUpdate, docs/primer.md).
#include <cmath>

#include "primer/governor/primer_data.hpp"
#include "primer/model/config.hpp"

namespace primer {

/// Fills v = [q; q̇; u; F] from the restriction-dynamics workspace.
PRIMER_INLINE void packManifold(const Model& m, const HzdData& ws, Eigen::VectorXd& v);

/// Steady-state constraint values on Γ_σ at (θ, θ̇) into pd.c (v packed into pd.v).
template <class D1, class D2>
Status steadyStateConstraints(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                              const PrimerGovernor& gov, PrimerData& pd, double theta, double dtheta,
                              const Eigen::MatrixBase<D1>& sigma, const Eigen::MatrixBase<D2>& u_free,
                              ManifoldPoint& mp) {
  const Status st = restrictionDynamics(m, vc, g, pd.hzd, theta, dtheta, sigma, u_free, mp);
  if (st != Status::Ok) return st;
  packManifold(m, pd.hzd, pd.v);
  gov.constraints.evaluate(pd.v, pd.constraint_values, pd.c, nullptr);
  return Status::Ok;
}

namespace detail {
/// The θ in the bracket (a, b) where α (eq 5 (eq:transversality)) crosses zero on Γ_σ, given
/// α(a) = fa and α(b) = fb
/// of opposite signs: Illinois regula falsi on α(θ), which depends on the configuration only.
/// Fault path only (a few restriction-dynamics evaluations, no allocation).
template <class D1, class D2>
double alphaZero(const Model& m, const VirtualConstraints& vc, const ControllerGains& g, HzdData& ws,
                 double a, double fa, double b, double fb, const Eigen::MatrixBase<D1>& sigma,
                 const Eigen::MatrixBase<D2>& u_free) {
  ManifoldPoint p;
  double c = 0.5 * (a + b);
  int side = 0;
  for (int it = 0; it < 80; ++it) {
    c = (a * fb - b * fa) / (fb - fa);
    if (!(c > std::min(a, b) && c < std::max(a, b))) c = 0.5 * (a + b);
    const Status st = restrictionDynamics(m, vc, g, ws, c, 0.0, sigma, u_free, p);
    if (st != Status::Ok || std::abs(b - a) <= 1e-13 * (1.0 + std::abs(c))) return c;  // α ≈ 0 or converged
    if ((p.alpha > 0) == (fa > 0)) {
      a = c;
      fa = p.alpha;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = c;
      fb = p.alpha;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  return c;
}

/// After a prediction step: when θ passed θ⁻, continues into the next step (θ from θ⁺ on, θ̇
/// scaled by the impact's velocity ratio). Returns kSameStep, kNextStep, or kEnd when the ratio
/// is not known (the prediction ends with the step).
enum StepChange { kSameStep, kNextStep, kEnd };
PRIMER_INLINE StepChange nextStep(const VirtualConstraints& vc, const PrimerParams& P, double dir, double& th,
                                  double& thd);

/// A prediction crossed θ⁻ after point k at phase rate θ̇⁻ (for the touchdown's friction).
PRIMER_INLINE void noteImpact(PrimerData& pd, int k, double dtheta_minus);

/// The post-impact transition in pd.hzd (predictTick) belongs to the current step only: a
/// prediction switches it off past a predicted impact, and this puts it back when it returns.
struct RestoreTransition {
  HzdData& ws;
  double end;
  ~RestoreTransition() { ws.outputs.transition.end = end; }
};

}  // namespace detail

/// Propagates (θ, θ̇) along eq 10 (eq:rest-dyn) on Γ_σ from the measured internal state and stores every
/// horizon point's constraint values as a row of C. Returns the number of points, or −1 on a
/// fault (status and phase in the report). Stops after max_points points (< 0: the horizon).
/// v_first, if given, receives v = [q; q̇; u; F] of the first point (the current steady state).
template <class D1, class D2>
int predictConstraints(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                       const PrimerGovernor& gov, PrimerData& pd, double th, double thd,
                       const Eigen::MatrixBase<D1>& sigma, const Eigen::MatrixBase<D2>& u_free,
                       Eigen::MatrixXd& C, int max_points = -1, Eigen::VectorXd* v_first = nullptr) {
  const PrimerParams& P = gov.params;
  const int points = max_points < 0 ? P.horizon_points : std::min(max_points, P.horizon_points);
  const double h = predictionStep(P);
  const double dir = vc.phaseSpan() > 0 ? 1.0 : -1.0;
  detail::RestoreTransition restore{pd.hzd, pd.hzd.outputs.transition.end};
  ManifoldPoint mp;
  double prev_alpha = 0, prev_th = th;  // prev_alpha = 0: no previous point on this step
  int k = 0;
  for (; k < points; ++k) {
    const Status st = steadyStateConstraints(m, vc, g, gov, pd, th, thd, sigma, u_free, mp);
    if (st != Status::Ok) {
      pd.report.status = st;
      pd.report.phase_at_fault = th;
      return -1;
    }
    // α changed sign since the previous point: the prediction stepped over a zero of α (loss of
    // transversality, eq 5 (eq:transversality)), where eq 10 (eq:rest-dyn) is singular. Report it
    // at the θ where α crosses zero,
    // instead of predicting through the singularity.
    if (prev_alpha * mp.alpha < 0) {
      pd.report.status = Status::LostTransversality;
      pd.report.phase_at_fault = detail::alphaZero(m, vc, g, pd.hzd, prev_th, prev_alpha, th, mp.alpha, sigma, u_free);
      return -1;
    }
    // A custom constraint, friction coefficient or bound that evaluates to NaN/Inf.
    if (!pd.c.allFinite()) {
      pd.report.status = Status::NonFiniteInput;
      pd.report.phase_at_fault = th;
      return -1;
    }
    prev_alpha = mp.alpha;
    prev_th = th;
    C.row(k) = pd.c.transpose();
    if (k == 0 && v_first) *v_first = pd.v;
    thd += mp.ddtheta * h;  // semi-implicit Euler along eq 10 (eq:rest-dyn)
    th += thd * h;
    const double thd_minus = thd;
    const detail::StepChange step = detail::nextStep(vc, P, dir, th, thd);
    if (step != detail::kSameStep) detail::noteImpact(pd, k, thd_minus);
    if (step == detail::kEnd) return k + 1;
    if (step == detail::kNextStep) {
      if (pd.step_rows > k + 1) pd.step_rows = k + 1;
      prev_alpha = 0;  // a new step: α of the old one is not comparable
      pd.hzd.outputs.transition.end = -1;
    }
  }
  return k;
}

#if PRIMER_DEFINITIONS

PRIMER_INLINE void packManifold(const Model& m, const HzdData& ws, Eigen::VectorXd& v) {
  v.segment(0, m.nq) = ws.zd.q;
  v.segment(m.nq, m.nq) = ws.zd.dq;
  v.segment(2 * m.nq, m.nu()) = ws.u;
  v.segment(2 * m.nq + m.nu(), m.nc()) = ws.zd.F;
}

namespace detail {
PRIMER_INLINE StepChange nextStep(const VirtualConstraints& vc, const PrimerParams& P, double dir, double& th,
                                  double& thd) {
  if (!(dir * (th - vc.theta_minus) > 0)) return kSameStep;
  if (!std::isfinite(P.impact_velocity_ratio)) return kEnd;
  th = vc.theta_plus + (th - vc.theta_minus);
  thd *= P.impact_velocity_ratio;
  return kNextStep;
}

PRIMER_INLINE void noteImpact(PrimerData& pd, int k, double dtheta_minus) {
  pd.impact_ahead = true;
  pd.impact_row = k;
  pd.impact_dtheta = dtheta_minus;
}
}  // namespace detail

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
