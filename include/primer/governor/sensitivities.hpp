#pragma once
// Steps 1-2 of primerUpdate: each constraint's predicted minimum over the horizon and its
// sensitivity to σ, by finite differences of the exact prediction or tangent-linear on the table.
#include <algorithm>

#include "primer/governor/prediction.hpp"
#include "primer/governor/tabulated_prediction.hpp"
#include "primer/governor/transient_prediction.hpp"
#include "primer/model/config.hpp"

namespace primer {

/// ∂c_i/∂σ_j by forward differences of the exact prediction, into pd.dcds: for `columns` outputs
/// j from `first` on (cyclic), the prediction from (θ, θ̇) at σ + h e_j (h = PrimerParams::fd_step,
/// at most max_points points; < 0: the horizon) minus the nominal one in pd.C0, each at its
/// constraint's minimum pd.kmin. Returns 0, or −1 on a fault (in pd.report).
template <class D1, class D2>
int finiteDifferenceSensitivities(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                                  const PrimerGovernor& gov, PrimerData& pd, double theta, double dtheta,
                                  const Eigen::MatrixBase<D1>& sigma, const Eigen::MatrixBase<D2>& u_free,
                                  int first, int columns, int max_points = -1) {
  const double h = gov.params.fd_step;
  const int nC = gov.constraints.size(), n = vc.size();
  for (int r = 0; r < columns; ++r) {
    const int j = (first + r) % n;
    pd.sig_tmp = sigma;
    pd.sig_tmp(j) += h;
    const int Kj = predictConstraints(m, vc, g, gov, pd, theta, dtheta, pd.sig_tmp, u_free, pd.C1, max_points);
    if (Kj < 1) return -1;
    for (int i = 0; i < nC; ++i) {
      const int k = std::min(pd.kmin[std::size_t(i)], Kj - 1);
      pd.dcds(i, j) = (pd.C1(k, i) - pd.C0(k, i)) / h;
    }
  }
  return 0;
}

/// Steps 1-2 of primerUpdate: the nominal prediction on Γ_σ (each constraint's minimum over the
/// horizon, pd.cmin, and where it occurs, pd.kmin; pd.c0 and pd.v0 at the current point), then
/// the sensitivities ∂c_i/∂σ of those minima, pd.dcds: σ moves the steady state *and* the internal
/// state's path along eq 9. Only the points up to the latest minimum are used. Exact path: finite
/// differences of the whole prediction (stopped there); tabulated: tangent-linear
/// (tabulatedSensitivities). `columns` outputs are differentiated (all, or in turn from
/// pd.next_output). Returns 0, −1 on a fault (in the report) or, with `tabulated`, kTableMiss
/// when the table cannot serve the tick.
template <class D1>
int predictMinima(const Model& m, const VirtualConstraints& vc, const ControllerGains& g, const PrimerGovernor& gov,
                  PrimerData& pd, const HzdData& ctrl, const Eigen::MatrixBase<D1>& u_free, bool tabulated,
                  bool all_columns, int columns) {
  const PrimerParams& P = gov.params;
  const int nC = gov.constraints.size();
  const int first = all_columns ? 0 : pd.next_output;
  pd.step_rows = P.horizon_points;
  pd.impact_ahead = false;
  const int K = tabulated ? detail::predictTabulated(m, vc, g, gov, pd, ctrl.outputs.theta, ctrl.outputs.dtheta,
                                                     pd.sigma, u_free, pd.C0, first, columns)
                          : predictConstraints(m, vc, g, gov, pd, ctrl.outputs.theta, ctrl.outputs.dtheta, pd.sigma,
                                               u_free, pd.C0, -1, &pd.v0);
  if (K < 0) return K;
  if (tabulated) pd.v0 = pd.path_v.col(0);
  pd.c0 = pd.C0.row(0).transpose();
  const int transient_rows = std::min(K, pd.step_rows);  // before the sensitivities' predictions
  detail::predictTransient(vc, gov, pd, ctrl, transient_rows);
  std::fill(pd.rows_needed.begin(), pd.rows_needed.end(), 0);
  int needed = 1;
  for (int i = 0; i < nC; ++i) {
    int kmin = 0;
    pd.cmin(i) = (pd.C0.col(i).head(K) + pd.T.col(i).head(K)).minCoeff(&kmin);
    pd.kmin[std::size_t(i)] = kmin;
    pd.rows_needed[std::size_t(kmin)] = 1;
    needed = std::max(needed, kmin + 1);
  }
  if (tabulated) {
    detail::tabulatedSensitivities(m, vc, g, gov, pd, K, u_free, first, columns);
    detail::transientSensitivities(vc, gov, pd, transient_rows);
    return 0;
  }
  if (finiteDifferenceSensitivities(m, vc, g, gov, pd, ctrl.outputs.theta, ctrl.outputs.dtheta, pd.sigma, u_free, first,
                                    columns, needed) < 0)
    return -1;
  detail::transientSensitivities(vc, gov, pd, transient_rows);
  return 0;
}

namespace detail {
/// The touchdown's friction c_I and ∂c_I/∂σ (impact_friction.hpp) into pd.report.impact_friction
/// and pd.impact_dcds, after a prediction of this tick reached the impact: the output error at
/// the impact is e = Φ(t) z̃ with z̃ = (y − σ, ẏ) measured now (as for the state constraints), so
/// σ + h e_j moves it by −h Φ(t) e_j.
PRIMER_INLINE Status impactSensitivity(const Model& m, const VirtualConstraints& vc, const PrimerGovernor& gov,
                                       PrimerData& pd, const HzdData& ctrl);
}  // namespace detail

/// Steps 1-2 of a tick: predictMinima on the zero-dynamics tables when they are enabled
/// (PrimerParams::table_nodes > 0) and can serve the tick, else on the exact prediction from the
/// start. Sets pd.report.tabulated; returns 0 or −1 on a fault (in the report).
template <class D1>
int predictTick(const Model& m, const VirtualConstraints& vc, const ControllerGains& g, const PrimerGovernor& gov,
                PrimerData& pd, const HzdData& ctrl, const Eigen::MatrixBase<D1>& u_free, bool all_columns,
                int columns) {
  // The controller tracks r(s) + c(s) + σ during a post-impact transition: so does the prediction,
  // on the transition's own table until the transition ends.
  detail::copyTransition(ctrl, pd.hzd);
  const bool transition = ctrl.outputs.transition.active(ctrl.outputs.s);
  if (!transition) pd.hzd.outputs.transition.end = -1;  // over: not to be applied again past an impact
  int pr = kTableMiss;
  if (gov.params.table_nodes > 0 && pd.table.begin(m, vc, g, pd.sigma) &&
      (!transition || pd.transition_table.begin(m, vc, g, pd.sigma, &ctrl.outputs.transition)))
    pr = predictMinima(m, vc, g, gov, pd, ctrl, u_free, true, all_columns, columns);
  pd.report.tabulated = pr != kTableMiss;
  if (!pd.report.tabulated) pr = predictMinima(m, vc, g, gov, pd, ctrl, u_free, false, all_columns, columns);
  return pr;
}

#if PRIMER_DEFINITIONS

namespace detail {
PRIMER_INLINE Status impactSensitivity(const Model& m, const VirtualConstraints& vc, const PrimerGovernor& gov,
                                       PrimerData& pd, const HzdData& ctrl) {
  const int n = vc.size();
  const double h = gov.params.fd_step, mu = pd.constraint_values.friction;
  const Eigen::MatrixXd& phi = pd.transient.phi[std::size_t(std::min(pd.impact_row + 1, int(pd.transient.phi.size()) - 1))];
  pd.impact_error.setZero();
  const double dtheta = pd.impact_dtheta;
  if (gov.params.output_transient) {
    for (int j = 0; j < n; ++j) {
      pd.z(j) = ctrl.outputs.y(j) - pd.sigma(j);
      pd.z(n + j) = ctrl.outputs.dy(j);
    }
    pd.impact_error.noalias() = phi * pd.z;
  }
  double& c = pd.report.impact_friction;
  Status st = impactFrictionMargin(m, vc, gov.impact, pd.hzd, pd.impact, pd.sigma, pd.impact_error, dtheta, mu,
                                   pd.impact_sigma, pd.impact_theta, c);  // from the last tick's touchdown
  for (int j = 0; j < n && st == Status::Ok; ++j) {
    pd.sig_tmp = pd.sigma;
    pd.sig_tmp(j) += h;
    pd.phiz = pd.impact_error;
    if (gov.params.output_transient) pd.phiz -= h * phi.col(j);
    double cj = 0, theta_j = pd.impact_theta;
    st = impactFrictionMargin(m, vc, gov.impact, pd.hzd, pd.impact, pd.sig_tmp, pd.phiz, dtheta, mu, pd.impact_sigma,
                              theta_j, cj);
    pd.impact_dcds(j) = (cj - c) / h;
  }
  return st;
}
}  // namespace detail

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
