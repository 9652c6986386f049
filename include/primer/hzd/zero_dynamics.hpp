#pragma once
// Restriction (zero) dynamics on the (possibly deformed) manifold, eqs 5, 10 (eq:transversality, eq:rest-dyn)
// and 10.
//
// On Γ_σ = {q_out = r(s(θ)) + σ, q̇_out = r' ṡ}, with θ = cᵀq the phase:
//   q̇ = ν θ̇,  q̈ = ν θ̈ + ν' θ̇²,  ν_out = r_s/Δθ, ν_n = (1 − c_outᵀ ν_out)/c_n, ν' likewise.
// Left-multiplying eq 1 (eq:full-model) (pinned rows) by B*, the annihilator of the control-input columns
// (B* = [0, …, 0, 1] when joint motors drive the outputs, as in the paper):
//   α θ̈ = −β_1 θ̇² − β_2 + B* B_free u_free                                  (eq 10 (eq:rest-dyn))
//   α   = B* D ν                       (eq 5 (eq:transversality); with θ = q_n, ν = [r'; 1])
//   β_1 = B* (D ν' + Σ_k νᵀ Γ_k ν e_k) (eq 11 (eq:beta1): Γ_k Christoffel symbols; the sum is C(q, ν) ν)
//   β_2 = B* G(q)
// The control inputs and GRF on the manifold then follow algebraically from the pinned rows and
// the p_1 rows of eq 1.
#include "primer/hzd/virtual_constraints.hpp"
#include "primer/model/cholesky.hpp"
#include "primer/model/config.hpp"

namespace primer {

/// Everything the restriction dynamics says at one point (θ, θ̇) of the manifold.
struct ManifoldPoint {
  double theta = 0, dtheta = 0, ddtheta = 0;
  double alpha = 0, beta1 = 0, beta2 = 0, thrust = 0;  ///< thrust = B* B_free u_free
};

/// Configuration and velocity on the manifold Γ_σ at (θ, θ̇) into ws.zd.q, ws.zd.dq, ws.zd.nu, ws.zd.dnu.
/// p_1 is taken from ws.zd.q (set it to the stance foot position; dynamics do not depend on it).
/// While ws holds an active post-impact transition c(s) (beginTransition, copyTransition), the
/// manifold is the one the controller tracks then, q_out = r(s) + c(s) + σ.
template <class D1>
void manifoldState(const Model& m, const VirtualConstraints& vc, HzdData& ws, double theta,
                   double dtheta, const Eigen::MatrixBase<D1>& sigma) {
  const double Dth = vc.phaseSpan();
  ws.outputs.s = (theta - vc.theta_plus) / Dth;
  bezier(vc.bezier_coeffs, ws.outputs.s, ws.outputs.r, ws.outputs.dr, ws.outputs.ddr);
  detail::addTransition(ws);
  const int n = vc.size();
  const double cn = vc.phase(m.qn);
  double rest = theta, nu_c = 0, dnu_c = 0;
  ws.zd.nu.setZero();
  ws.zd.dnu.setZero();
  for (int i = 0; i < n; ++i) {
    const int k = vc.outputs[i];
    ws.zd.q(k) = ws.outputs.r(i) + sigma(i);
    ws.zd.nu(k) = ws.outputs.dr(i) / Dth;
    ws.zd.dnu(k) = ws.outputs.ddr(i) / (Dth * Dth);
    rest -= vc.phase(k) * ws.zd.q(k);
    nu_c += vc.phase(k) * ws.zd.nu(k);
    dnu_c += vc.phase(k) * ws.zd.dnu(k);
  }
  ws.zd.q(m.qn) = rest / cn;
  ws.zd.nu(m.qn) = (1.0 - nu_c) / cn;
  ws.zd.dnu(m.qn) = -dnu_c / cn;
  ws.zd.dq = ws.zd.nu * dtheta;
  ws.outputs.theta = theta;
  ws.outputs.dtheta = dtheta;
}

namespace detail {
/// The θ̇-independent part of the restriction dynamics at θ on Γ_σ (after manifoldState): one
/// world-coordinates kinematics pass, B, and one three-fold inverse-dynamics pass for D ν,
/// D ν' + C(q, ν) ν and G (no mass matrix), then the control columns Bc on the pinned rows, the
/// Cholesky factor of BcᵀBc (ws.zd.BtB), B* (ws.zd.bstar) and α, β_1, β_2 into p (eqs 5, 11
/// (eq:transversality, eq:beta1)). Shared by
/// restrictionDynamics and the tabulated zero dynamics (zero_dynamics_table.hpp).
PRIMER_INLINE Status manifoldProjection(const Model& m, const ControllerGains& g, HzdData& ws, ManifoldPoint& p);
}  // namespace detail

/// α, β_1, β_2 (eqs 5, 10, 11 (eq:transversality, eq:rest-dyn, eq:beta1)) and θ̈ at (θ, θ̇) on
/// Γ_σ; also the manifold's control inputs
/// (ws.u, with the free inputs from u_free) and GRF (ws.zd.F). Returns LostTransversality when α
/// vanishes (|α| below alpha_tol), SingularDecoupling when the control columns lose rank,
/// NonFiniteInput for a NaN/Inf in (θ, θ̇), σ, u_free, the gait or the model (never NaN).
/// The hot path of the exact primer prediction ((1 + n_out) × horizon_points calls a tick):
/// one world-coordinates kinematics pass and one three-fold inverse-dynamics pass, no mass matrix
/// (ws.model.D is not computed here; call massMatrix for it); after the call ws.model holds B, G,
/// tau (the left side of eq 1 (eq:full-model) on the manifold), R and p at ws.zd.q.
template <class D1, class D2>
Status restrictionDynamics(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                           HzdData& ws, double theta, double dtheta,
                           const Eigen::MatrixBase<D1>& sigma, const Eigen::MatrixBase<D2>& u_free,
                           ManifoldPoint& out, double alpha_tol = 1e-9) {
  detail::checkControllerShape(m, vc, g, sigma.size(), u_free.size());
  if (!std::isfinite(theta) || !std::isfinite(dtheta) || !detail::allFinite(sigma) ||
      !detail::allFinite(u_free) || !detail::phaseFinite(vc))
    return Status::NonFiniteInput;
  manifoldState(m, vc, ws, theta, dtheta, sigma);
  const Status proj = detail::manifoldProjection(m, g, ws, out);  // α, β_1, β_2
  if (proj != Status::Ok) return proj;
  Data<double>& d = ws.model;
  const auto& pinned = d.pinned;
  const int np = int(pinned.size()), n = vc.size(), nq = m.nq, nu = m.nu();
  ws.u = u_free;
  for (int k : g.control_inputs) ws.u(k) = 0.0;
  const auto Bu = [&](Eigen::VectorXd& out) {  // out = B u (generalised forces of the inputs)
    for (int r = 0; r < nq; ++r) {
      double v = 0;
      for (int k = 0; k < nu; ++k) v += d.B(r, k) * ws.u(k);
      out(r) = v;
    }
  };
  Bu(ws.tmp_q);  // the free inputs only
  out.thrust = 0;
  for (int r = 0; r < np; ++r) out.thrust += ws.zd.bstar(r) * ws.tmp_q(pinned[r]);
  out.theta = theta;
  out.dtheta = dtheta;
  if (!(std::abs(out.alpha) > alpha_tol)) return Status::LostTransversality;
  out.ddtheta = (-out.beta1 * dtheta * dtheta - out.beta2 + out.thrust) / out.alpha;  // eq 10 (eq:rest-dyn)
  // Manifold accelerations q̈ = ν θ̈ + ν' θ̇², and the left side of eq 1 (eq:full-model) at
  // (q, ν θ̇, q̈) without a
  // second inverse dynamics: C(q, q̇) q̇ is quadratic in q̇, so
  //   D q̈ + C(q, ν θ̇) ν θ̇ + G = θ̈ (D ν) + θ̇² (D ν' + C(q, ν) ν) + G.
  const double dth2 = dtheta * dtheta;
  for (int r = 0; r < nq; ++r) {
    ws.zd.ddq(r) = ws.zd.nu(r) * out.ddtheta + ws.zd.dnu(r) * dth2;
    d.tau(r) = out.ddtheta * ws.zd.Dnu(r) + dth2 * ws.zd.bias(r) + d.G(r);
  }
  for (int k : m.p1) ws.zd.ddq(k) = 0.0;
  // Control inputs from the pinned rows of eq 1 (eq:full-model) (least squares is exact there:
  // the residual lies
  // in span(Bc) by construction of θ̈), then GRF from the p_1 rows.
  for (int j = 0; j < n; ++j) {
    double v = 0;
    for (int r = 0; r < np; ++r) v += ws.zd.Bc(r, j) * (d.tau(pinned[r]) - ws.tmp_q(pinned[r]));
    ws.w_o(j) = v;
  }
  detail::choleskySolveInPlace(ws.zd.BtB, ws.w_o);
  for (int j = 0; j < n; ++j) ws.u(g.control_inputs[j]) = ws.w_o(j);
  Bu(ws.tmp_q);
  for (int c = 0; c < m.nc(); ++c) ws.zd.F(c) = d.tau(m.p1[c]) - ws.tmp_q(m.p1[c]);
  return Status::Ok;
}

/// Configuration and velocity [q; q̇] on the manifold Γ_σ at (θ, θ̇), p_1 = 0.
PRIMER_INLINE Eigen::VectorXd stateOnManifold(const Model& m, const VirtualConstraints& vc, double theta,
                                              double dtheta, const Eigen::VectorXd& sigma = Eigen::VectorXd());

#if PRIMER_DEFINITIONS

namespace detail {
PRIMER_INLINE Status manifoldProjection(const Model& m, const ControllerGains& g, HzdData& ws, ManifoldPoint& p) {
  // A non-finite gait parameter (α, phase, θ±) or p_1 in ws.zd.q: report it, not a singularity.
  // (Sums: a NaN or Inf entry makes the sum non-finite; cheaper than testing every entry.)
  if (!std::isfinite(ws.zd.q.sum() + ws.zd.nu.sum() + ws.zd.dnu.sum())) return Status::NonFiniteInput;
  Data<double>& d = ws.model;
  // One kinematics pass serves B and the three inverse dynamics (world_dynamics.hpp):
  // D ν (q̇ = 0, q̈ = ν), D ν' + C(q, ν) ν (q̇ = ν, q̈ = ν', no gravity, eq 11 (eq:beta1)) and G.
  worldKinematics(m, d, ws.zd.q);
  worldInputMatrix(m, d);
  worldRestrictionTerms(m, d, ws.zd.nu, ws.zd.dnu, ws.zd.Dnu, ws.zd.bias, d.G);
  if (!std::isfinite(ws.zd.Dnu.sum() + ws.zd.bias.sum() + d.G.sum() + d.B.sum()))
    return Status::NonFiniteInput;  // a model parameter
  const auto& pinned = d.pinned;
  const int np = int(pinned.size()), n = int(g.control_inputs.size());
  // B*: projection of e_qn onto the left null space of the control columns, normalised:
  // B* ∝ e_qn − Bc (BcᵀBc)⁻¹ Bcᵀ e_qn (BcᵀBc factorised in place, ws.zd.BtB holds its Cholesky factor).
  for (int j = 0; j < n; ++j)
    for (int r = 0; r < np; ++r) ws.zd.Bc(r, j) = d.B(pinned[r], g.control_inputs[j]);
  for (int j = 0; j < n; ++j)
    for (int i = j; i < n; ++i) {
      double v = 0;
      for (int r = 0; r < np; ++r) v += ws.zd.Bc(r, i) * ws.zd.Bc(r, j);
      ws.zd.BtB(i, j) = v;
    }
  if (!detail::choleskyInPlace(ws.zd.BtB)) return Status::SingularDecoupling;
  for (int j = 0; j < n; ++j) ws.w_o(j) = ws.zd.Bc(np - 1, j);  // Bcᵀ e_qn (q_n is the last pinned coordinate)
  detail::choleskySolveInPlace(ws.zd.BtB, ws.w_o);
  double nb2 = 0;
  for (int r = 0; r < np; ++r) {
    double v = r == np - 1 ? 1.0 : 0.0;
    for (int j = 0; j < n; ++j) v -= ws.zd.Bc(r, j) * ws.w_o(j);
    ws.zd.bstar(r) = v;
    nb2 += v * v;
  }
  const double nb = std::sqrt(nb2);
  if (!(nb > 1e-12)) return Status::SingularDecoupling;
  ws.zd.bstar /= nb;
  // α = B* D ν (eq 5 (eq:transversality)), β_1 = B*(D ν' + C(q, ν) ν), β_2 = B* G (eq 11 (eq:beta1)), over the
  // pinned rows.
  p.alpha = p.beta1 = p.beta2 = 0;
  for (int r = 0; r < np; ++r) {
    p.alpha += ws.zd.bstar(r) * ws.zd.Dnu(pinned[r]);
    p.beta1 += ws.zd.bstar(r) * ws.zd.bias(pinned[r]);
    p.beta2 += ws.zd.bstar(r) * d.G(pinned[r]);
  }
  return Status::Ok;
}
}  // namespace detail

PRIMER_INLINE Eigen::VectorXd stateOnManifold(const Model& m, const VirtualConstraints& vc, double theta,
                                              double dtheta, const Eigen::VectorXd& sigma) {
  HzdData ws(m, vc.size());
  ws.zd.q.setZero();
  const Eigen::VectorXd sg = sigma.size() ? sigma : Eigen::VectorXd::Zero(vc.size());
  manifoldState(m, vc, ws, theta, dtheta, sg);
  Eigen::VectorXd x(2 * m.nq);
  x << ws.zd.q, ws.zd.dq;
  for (int k : m.p1) x(k) = 0.0;
  return x;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
