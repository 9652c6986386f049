#pragma once
// The classic scalar reference governor (Gilbert and Kolmanovsky), as a comparator of the primer:
// the baseline of the benchmarks (bench/, docs/benchmarks.md), not primer's update law
// (governor/primer_update.hpp). It runs on the same deformation, prediction and constraint stack:
//
//   v⁺ = v + κ (r − v),   κ ∈ [0, κ_max] the largest value for which the prediction on Γ_{v⁺} is
//                          admissible, found by bisection,
//
// with v the manifold offset σ (eq 7 (eq:deformed-manifold)), r = 0 the target (the undeformed
// gait), and "admissible"
// meaning every constraint of the stack, evaluated on the steady states along the internal-state
// path predicted by the restriction dynamics (eq 10 (eq:rest-dyn)) over the governor's horizon, is ≥ margin
// (predictConstraints, the primer's own prediction; transients ignored as in Section 4).
// κ_max = min(1, σ̇_max dt / ‖r − v‖) when rate_limited: the same bound on σ̇ as the primer's
// "extra condition" (PrimerParams::max_rate), so that the outputs can follow v.
//
// The textbook RG presumes that the applied v is admissible and keeps it (κ = 0) otherwise; with
// constraints that move (a friction patch, the internal state sweeping the step) v can become
// inadmissible, and the classic RG, started at the target, then never leaves it. `recover`
// (off by default: the textbook RG) adds the natural extension: when v itself is inadmissible, v
// moves at σ̇_max along the normalised sum of the σ-gradients of the violated predicted minima
// (finite differences of the whole prediction, as the primer's sensitivities).
//
// Cost per tick: one prediction when the full step is admissible; 2 + bisection_steps predictions
// otherwise (each horizon_points restriction-dynamics evaluations); 1 + n_out with recovery.
// Allocation-free after construction (workspace: PrimerData).
#include <cmath>

#include "primer/control/primed_controller.hpp"

namespace primer::compare {

struct ScalarRGParams {
  int bisection_steps = 10;  ///< bisection iterations on κ (resolution κ_max / 2^steps)
  bool rate_limited = true;  ///< κ_max from PrimerParams::max_rate (false: κ_max = 1)
  bool recover = false;      ///< leave an inadmissible v along the violated gradients (extension)
  double margin = 0.0;       ///< admissible means every predicted c_i ≥ margin
};

namespace detail {
/// Smallest predicted constraint value over the horizon on Γ_σ (−inf on a fault of the
/// prediction, so that a faulty candidate is inadmissible).
template <class D1, class D2>
double predictedMinimum(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                        const PrimerGovernor& gov, PrimerData& pd, double th, double thd,
                        const Eigen::MatrixBase<D1>& sigma, const Eigen::MatrixBase<D2>& u_free) {
  const int K = predictConstraints(m, vc, g, gov, pd, th, thd, sigma, u_free, pd.C0);
  if (K < 1) return -std::numeric_limits<double>::infinity();
  return pd.C0.topRows(K).minCoeff();
}
}  // namespace detail

/// One scalar-RG tick at the controller state of this tick (`ctrl`, after ioLinearizingControl):
/// updates pd.sigma, pd.sigma_rate and pd.report (recovering = the current v is inadmissible,
/// margin = smallest predicted constraint value at the new v). Returns Ok, Infeasible when the
/// current v is inadmissible and cannot be improved (classic RG), or a fault of the prediction.
template <class D1>
Status scalarReferenceGovernorUpdate(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                                     const PrimerGovernor& gov, const ScalarRGParams& rp, PrimerData& pd,
                                     const HzdData& ctrl, const Eigen::MatrixBase<D1>& u_free, double dt) {
  const PrimerParams& P = gov.params;
  PrimerReport& rep = pd.report;
  rep = PrimerReport{};
  if (!std::isfinite(dt)) return rep.status = Status::NonFiniteInput;
  const double th = ctrl.outputs.theta, thd = ctrl.outputs.dtheta;
  const double dist = pd.sigma.norm();  // ‖r − v‖ with r = 0
  const double kmax = rp.rate_limited && dist > 0 ? std::min(1.0, P.max_rate * dt / dist) : 1.0;
  auto admissible = [&](double kappa, double& cmin) {
    pd.sig_tmp = (1.0 - kappa) * pd.sigma;  // v + κ (r − v)
    cmin = detail::predictedMinimum(m, vc, g, gov, pd, th, thd, pd.sig_tmp, u_free);
    return cmin >= rp.margin;
  };
  double cmin = 0;
  pd.tmp_n = pd.sigma;  // v before the update
  if (dist > 0 && admissible(kmax, cmin)) {  // the whole (rate-limited) step toward r
    pd.sigma = pd.sig_tmp;
  } else {
    double c_now = 0;
    const bool now_ok = admissible(0.0, c_now);
    if (now_ok && dist > 0) {  // bisection: lo admissible, hi not
      double lo = 0, hi = kmax, c_lo = c_now;
      for (int it = 0; it < rp.bisection_steps; ++it) {
        const double mid = 0.5 * (lo + hi);
        double c_mid = 0;
        if (admissible(mid, c_mid)) {
          lo = mid;
          c_lo = c_mid;
        } else {
          hi = mid;
        }
      }
      pd.sigma = (1.0 - lo) * pd.tmp_n;
      cmin = c_lo;
    } else {
      cmin = c_now;
      if (!now_ok) {
        rep.recovering = true;
        if (rp.recover) {
          // Gradients of the violated predicted minima (forward differences of the prediction).
          const int K = predictConstraints(m, vc, g, gov, pd, th, thd, pd.sigma, u_free, pd.C0);
          if (K < 1) return rep.status = pd.report.status;
          const int nC = gov.constraints.size(), n = vc.size();
          for (int i = 0; i < nC; ++i) {
            int k = 0;
            pd.cmin(i) = pd.C0.col(i).head(K).minCoeff(&k);
            pd.kmin[i] = k;
          }
          if (finiteDifferenceSensitivities(m, vc, g, gov, pd, th, thd, pd.sigma, u_free, 0, n) < 0)
            return rep.status = pd.report.status;
          pd.rho.setZero();
          for (int i = 0; i < nC; ++i) {
            const double gn = pd.dcds.row(i).norm();
            if (pd.cmin(i) < rp.margin && gn > 1e-9) pd.rho += pd.dcds.row(i).transpose() / gn;
          }
          const double rn = pd.rho.norm();
          if (rn > 1e-12) pd.sigma += (P.max_rate * dt / rn) * pd.rho;
          rep.status = Status::Ok;
        } else {
          rep.status = Status::Infeasible;  // classic RG: keep the inadmissible v
        }
      }
    }
  }
  pd.sigma = pd.sigma.cwiseMax(-P.max_offset).cwiseMin(P.max_offset);
  pd.sigma_rate = (pd.sigma - pd.tmp_n) / dt;
  rep.margin = cmin;
  return rep.status;
}

/// The scalar RG as a PrimedController::governor_override (the benchmarks' comparator).
inline PrimedController::GovernorOverride scalarReferenceGovernor(ScalarRGParams params = {}) {
  return [params](const PrimedController& c, PrimedControllerData& d, const Eigen::Ref<const Eigen::VectorXd>&,
                  const Eigen::Ref<const Eigen::VectorXd>&, double dt) {
    return scalarReferenceGovernorUpdate(*c.model, c.vc, c.gains, c.governor, params, d.primer, d.ctrl, d.u_free, dt);
  };
}

}  // namespace primer::compare
