#pragma once
// The primer's prediction on the zero-dynamics tables (PrimerParams::table_nodes > 0: Γ_σ's, and
// during a post-impact transition the transition's) and its tangent-linear sensitivities
// (docs/theory.md, "Tabulated restriction dynamics").
#include <algorithm>

#include "primer/governor/prediction.hpp"

namespace primer {

/// What the tabulated prediction returns when the table cannot serve a tick (the caller then
/// predicts exactly).
constexpr int kTableMiss = -2;

namespace detail {
/// predictConstraints on the zero-dynamics tables (PrimerParams::table_nodes > 0; before a
/// post-impact transition's end the transition's): the same points and rules, the coefficients of
/// eqs 10, 11 (eq:rest-dyn, eq:beta1) and of the inputs and GRF interpolated instead of
/// evaluated (zero_dynamics_table.hpp). Along the way it propagates the
/// path's tangents for the `columns` outputs from `first` on (cyclic), a_j = ∂θ/∂σ_j and
/// b_j = ∂θ̇/∂σ_j, zero at the measured state, by differentiating its own recursion (eq 10
/// (eq:rest-dyn) differentiated; docs/theory.md):
///   ∂θ̈ = (−θ̈ ∂α − θ̇² ∂β_1 − ∂β_2 + ∂b_fᵀ u_f − 2 β_1 θ̇ b_j) / α,  ∂w = ∂w/∂σ_j + a_j ∂w/∂θ,
///   b_j ← b_j + h ∂θ̈,  a_j ← a_j + h b_j  (b_j scales with θ̇ at a phase reset),
/// and keeps each point's coefficients, v, ν, ν' and stencil for tabulatedSensitivities. Returns the
/// number of points, −1 on a fault, or kTableMiss when the table cannot serve the prediction
/// (θ outside it, a fault near θ, α changing sign or vanishing): the caller then predicts
/// exactly, which reports any fault.
template <class D1, class D2>
int predictTabulated(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                     const PrimerGovernor& gov, PrimerData& pd, double th, double thd,
                     const Eigen::MatrixBase<D1>& sigma, const Eigen::MatrixBase<D2>& u_free, Eigen::MatrixXd& C,
                     int first = 0, int columns = 0) {
  const PrimerParams& P = gov.params;
  const double h = predictionStep(P);
  const double dir = vc.phaseSpan() > 0 ? 1.0 : -1.0;
  const int n = vc.size(), nf = pd.table.dynamicsSize() - 3;
  RestoreTransition restore{pd.hzd, pd.hzd.outputs.transition.end};
  pd.tan_a.setZero();
  pd.tan_b.setZero();
  double alpha0 = 0;
  int k = 0;
  for (; k < P.horizon_points; ++k) {
    // Before the transition's end its own table (begun by predictTick), after it Γ_σ's.
    const bool transition = pd.hzd.outputs.transition.active((th - vc.theta_plus) / vc.phaseSpan());
    ZeroDynamicsTable& T = transition ? pd.transition_table : pd.table;
    const Eigen::VectorXd& w = T.coefficients();
    const Eigen::VectorXd& wt = T.thetaDerivative();
    const Eigen::MatrixXd& ws = T.sigmaDerivative();
    if (!T.interpolate(th, T.size())) return kTableMiss;
    double alpha = 0;
    const double ddth = T.ddtheta(w, thd, u_free, alpha);  // eq 10 (eq:rest-dyn)
    if (k == 0) alpha0 = alpha;
    if (!(alpha * alpha0 > 0) || !(std::abs(alpha) > 1e-9) || !std::isfinite(ddth)) return kTableMiss;
    manifoldState(m, vc, pd.hzd, th, thd, sigma);  // q, q̇ = ν θ̇ on Γ_σ
    T.inputsAndForces(w, g, ddth, thd, u_free, pd.hzd.u, pd.hzd.zd.F);
    packManifold(m, pd.hzd, pd.v);
    gov.constraints.evaluate(pd.v, pd.constraint_values, pd.c, nullptr);
    if (!pd.c.allFinite()) {  // a custom constraint, friction coefficient or bound
      pd.report.status = Status::NonFiniteInput;
      pd.report.phase_at_fault = th;
      return -1;
    }
    C.row(k) = pd.c.transpose();
    TabulatedPoint& pt = pd.path[std::size_t(k)];
    pt.theta = th;
    pt.dtheta = thd;
    pt.ddtheta = ddth;
    pt.transition = transition;
    pt.stencil = T.stencil();
    pd.path_w.col(k) = w;
    pd.path_v.col(k) = pd.v;
    pd.path_nu.col(k) = pd.hzd.zd.nu;
    pd.path_dnu.col(k) = pd.hzd.zd.dnu;
    if (columns > 0) T.differentiate(pt.stencil, T.dynamicsSize(), first, columns);
    for (int r = 0; r < columns; ++r) {
      const int j = (first + r) % n;
      const double a = pd.tan_a(j), b = pd.tan_b(j);
      double thrust = 0;
      for (int f = 0; f < nf; ++f) thrust += (ws(3 + f, j) + a * wt(3 + f)) * u_free(T.freeInput(f));
      const double dddth = (-ddth * (ws(0, j) + a * wt(0)) - thd * thd * (ws(1, j) + a * wt(1)) -
                            (ws(2, j) + a * wt(2)) + thrust - 2 * w(1) * thd * b) / alpha;
      pd.path_tangent(3 * j, k) = a;
      pd.path_tangent(3 * j + 1, k) = b;
      pd.path_tangent(3 * j + 2, k) = dddth;
      pd.tan_b(j) = b + h * dddth;
      pd.tan_a(j) = a + h * pd.tan_b(j);
    }
    thd += ddth * h;  // semi-implicit Euler along eq 10 (eq:rest-dyn)
    th += thd * h;
    const double thd_minus = thd;
    const StepChange step = nextStep(vc, P, dir, th, thd);
    if (step != kSameStep) noteImpact(pd, k, thd_minus);
    if (step == kEnd) return k + 1;
    if (step == kNextStep) {
      pd.tan_b *= P.impact_velocity_ratio;
      if (pd.step_rows > k + 1) pd.step_rows = k + 1;
      pd.hzd.outputs.transition.end = -1;
    }
  }
  return k;
}

/// The sensitivities ∂c_i/∂σ_j of the tabulated prediction's minima, tangent-linear: at each point
/// where a minimum lies (pd.rows_needed), ∂c = ∂c/∂v · ∂v with the path tangents, ν and ν' that
/// predictTabulated kept (same `first`, `columns`),
///   ∂q = ν a_j + ∂q/∂σ_j,  ∂q̇ = ν' θ̇ a_j + ν b_j (Γ_σ, eq 7 (eq:deformed-manifold)),  ∂u, ∂F from the affine
///   coefficients of eq 1 (eq:full-model)'s pinned and p_1 rows (zero_dynamics_table.hpp),
/// ∂w = ∂w/∂σ_j + a_j ∂w/∂θ. This replaces the n_out perturbed predictions of the exact path.
template <class D>
void tabulatedSensitivities(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                            const PrimerGovernor& gov, PrimerData& pd, int K, const Eigen::MatrixBase<D>& u_free,
                            int first, int columns) {
  const int n = vc.size(), nq = m.nq, nu = m.nu(), nf = pd.table.dynamicsSize() - 3, rows = n + m.nc(),
            nC = gov.constraints.size(), base = pd.table.dynamicsSize();
  const double cn = vc.phase(m.qn);
  for (int k = 0; k < K; ++k) {
    if (!pd.rows_needed[std::size_t(k)]) continue;
    const TabulatedPoint& pt = pd.path[std::size_t(k)];
    ZeroDynamicsTable& T = pt.transition ? pd.transition_table : pd.table;
    const Eigen::VectorXd& wt = T.thetaDerivative();
    const Eigen::MatrixXd& ws = T.sigmaDerivative();
    const auto w = pd.path_w.col(k);
    pd.v = pd.path_v.col(k);
    T.differentiate(pt.stencil, T.size(), first, columns);
    const auto nu_k = pd.path_nu.col(k), dnu_k = pd.path_dnu.col(k);  // ν, ν' of the point
    const double thd = pt.dtheta, z[3] = {pt.ddtheta, thd * thd, 1.0};
    for (int r = 0; r < columns; ++r) {
      const int j = (first + r) % n;
      const double a = pd.path_tangent(3 * j, k), b = pd.path_tangent(3 * j + 1, k),
                   dddth = pd.path_tangent(3 * j + 2, k);
      const auto dw = [&](int e) { return ws(e, j) + a * wt(e); };
      // ∂v = [∂q; ∂q̇; ∂u; ∂F] (p_1 and the free inputs do not move with σ).
      pd.dv.setZero();
      for (int i = 0; i < n; ++i) {
        const int q = vc.outputs[std::size_t(i)];
        pd.dv(q) = nu_k(q) * a + (i == j ? 1.0 : 0.0);
        pd.dv(nq + q) = dnu_k(q) * thd * a + nu_k(q) * b;
      }
      pd.dv(m.qn) = nu_k(m.qn) * a - vc.phase(vc.outputs[std::size_t(j)]) / cn;
      pd.dv(nq + m.qn) = dnu_k(m.qn) * thd * a + nu_k(m.qn) * b;
      const double dz[2] = {dddth, 2 * thd * b};
      for (int e = 0; e < rows; ++e) {
        double v = w(base + e) * dz[0] + w(base + rows + e) * dz[1];
        for (int c = 0; c < 3; ++c) v += dw(base + c * rows + e) * z[c];
        for (int f = 0; f < nf; ++f) v += dw(base + (3 + f) * rows + e) * u_free(T.freeInput(f));
        if (e < n) pd.dv(2 * nq + g.control_inputs[std::size_t(e)]) = v;
        else pd.dv(2 * nq + nu + e - n) = v;
      }
      for (int i = 0; i < nC; ++i)
        if (pd.kmin[std::size_t(i)] == k) pd.dcds(i, j) = gov.constraints.derivative(i, pd.v, pd.constraint_values, pd.dv, pd.grad_row);
    }
  }
}
}  // namespace detail

}  // namespace primer
