#pragma once
// Restriction (zero) dynamics on the (possibly deformed) manifold, eqs 5, 9 and 10.
//
// On Γ_σ = {q_out = r(s(θ)) + σ, q̇_out = r' ṡ}, with θ = cᵀq the phase:
//   q̇ = ν θ̇,  q̈ = ν θ̈ + ν' θ̇²,  ν_out = r_s/Δθ, ν_n = (1 − c_outᵀ ν_out)/c_n, ν' likewise.
// Left-multiplying eq 1 (pinned rows) by B*, the annihilator of the control-input columns
// (B* = [0, …, 0, 1] when joint motors drive the outputs, as in the paper):
//   α θ̈ = −β_1 θ̇² − β_2 + B* B_free u_free                                  (eq 9)
//   α   = B* D ν                       (eq 5; with θ = q_n, ν = [r'; 1])
//   β_1 = B* (D ν' + Σ_k νᵀ Γ_k ν e_k) (eq 10: Γ_k Christoffel symbols; the sum is C(q, ν) ν)
//   β_2 = B* G(q)
// The control inputs and GRF on the manifold then follow algebraically from the pinned rows and
// the p_1 rows of eq 1.
#include "primer/hzd/virtual_constraints.hpp"

namespace primer {

/// Everything the restriction dynamics says at one point (θ, θ̇) of the manifold.
struct ManifoldPoint {
  double theta = 0, dtheta = 0, ddtheta = 0;
  double alpha = 0, beta1 = 0, beta2 = 0, thrust = 0;  ///< thrust = B* B_free u_free
};

/// Configuration and velocity on the manifold Γ_σ at (θ, θ̇) into ws.q, ws.dq, ws.nu, ws.dnu.
/// p_1 is taken from ws.q (set it to the stance foot position; dynamics do not depend on it).
template <class D1>
void manifoldState(const Model& m, const VirtualConstraints& vc, HzdData& ws, double theta,
                   double dtheta, const Eigen::MatrixBase<D1>& sigma) {
  const double Dth = vc.dtheta();
  ws.s = (theta - vc.theta_plus) / Dth;
  bezier(vc.alpha, ws.s, ws.r, ws.dr, ws.ddr);
  const int n = vc.size();
  const double cn = vc.phase(m.qn);
  double rest = theta, nu_c = 0, dnu_c = 0;
  ws.nu.setZero();
  ws.dnu.setZero();
  for (int i = 0; i < n; ++i) {
    const int k = vc.outputs[i];
    ws.q(k) = ws.r(i) + sigma(i);
    ws.nu(k) = ws.dr(i) / Dth;
    ws.dnu(k) = ws.ddr(i) / (Dth * Dth);
    rest -= vc.phase(k) * ws.q(k);
    nu_c += vc.phase(k) * ws.nu(k);
    dnu_c += vc.phase(k) * ws.dnu(k);
  }
  ws.q(m.qn) = rest / cn;
  ws.nu(m.qn) = (1.0 - nu_c) / cn;
  ws.dnu(m.qn) = -dnu_c / cn;
  ws.dq = ws.nu * dtheta;
  ws.theta = theta;
  ws.dtheta = dtheta;
}

/// α, β_1, β_2 (eqs 5, 9, 10) and θ̈ at (θ, θ̇) on Γ_σ; also the manifold's control inputs
/// (ws.u, with the free inputs from u_free) and GRF (ws.F). Returns LostTransversality when α
/// vanishes (|α| below alpha_tol), SingularDecoupling when the control columns lose rank,
/// NonFiniteInput for a NaN/Inf in (θ, θ̇), σ, u_free, the gait or the model (never NaN).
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
  // A non-finite gait parameter (α, phase, θ±) or p_1 in ws.q: report it, not a singularity.
  if (!ws.q.allFinite() || !ws.nu.allFinite() || !ws.dnu.allFinite()) return Status::NonFiniteInput;
  Data<double>& d = ws.model;
  massMatrix(m, d, ws.q);
  inputMatrix(m, d, ws.q);
  if (!d.D.allFinite() || !d.B.allFinite()) return Status::NonFiniteInput;  // a model parameter
  const auto& P = d.pinned;
  const int np = int(P.size()), n = vc.size();
  // B*: projection of e_qn onto the left null space of the control columns, normalised.
  for (int j = 0; j < n; ++j) ws.Bc.col(j) = d.B(P, g.control_inputs[j]);
  ws.BtB.noalias() = ws.Bc.transpose() * ws.Bc;
  ws.BtB_llt.compute(ws.BtB);
  if (ws.BtB_llt.info() != Eigen::Success) return Status::SingularDecoupling;
  ws.bstar.setZero();
  ws.bstar(np - 1) = 1.0;  // q_n is the last pinned coordinate
  ws.w_o.noalias() = ws.Bc.transpose() * ws.bstar;
  ws.BtB_llt.solveInPlace(ws.w_o);
  ws.bstar.noalias() -= ws.Bc * ws.w_o;
  const double nb = ws.bstar.norm();
  if (!(nb > 1e-12)) return Status::SingularDecoupling;
  ws.bstar /= nb;
  // α = B* D ν (eq 5).
  ws.rhs_p.noalias() = d.D(P, P) * ws.nu(P);
  out.alpha = ws.bstar.dot(ws.rhs_p);
  // β_1 = B*(D ν' + C(q, ν) ν) (eq 10): C(q,ν)ν is RNEA at q̇ = ν, q̈ = ν', no gravity.
  rnea(m, d, ws.q, ws.nu, ws.dnu, 0.0);
  out.beta1 = ws.bstar.dot(d.tau(P));
  gravityVector(m, d, ws.q);
  out.beta2 = ws.bstar.dot(d.G(P));
  ws.u = u_free;
  for (int k : g.control_inputs) ws.u(k) = 0.0;
  ws.tmp_q.noalias() = d.B * ws.u;
  out.thrust = ws.bstar.dot(ws.tmp_q(P));
  out.theta = theta;
  out.dtheta = dtheta;
  if (!(std::abs(out.alpha) > alpha_tol)) return Status::LostTransversality;
  out.ddtheta = (-out.beta1 * dtheta * dtheta - out.beta2 + out.thrust) / out.alpha;  // eq 9
  // Manifold accelerations, then control inputs from the pinned rows of eq 1 (least squares is
  // exact there: the residual lies in span(Bc) by construction of θ̈), then GRF from the p_1 rows.
  ws.ddq = ws.nu * out.ddtheta + ws.dnu * (dtheta * dtheta);
  for (int k : m.p1) ws.ddq(k) = 0.0;
  rnea(m, d, ws.q, ws.dq, ws.ddq);  // D q̈ + H
  ws.tmp_q = d.tau - ws.tmp_q;      // minus the free inputs' generalised forces
  ws.w_o.noalias() = ws.Bc.transpose() * ws.tmp_q(P);
  ws.BtB_llt.solveInPlace(ws.w_o);
  for (int j = 0; j < n; ++j) ws.u(g.control_inputs[j]) = ws.w_o(j);
  ws.tmp_q.noalias() = d.B * ws.u;
  for (int c = 0; c < m.nc(); ++c) ws.F(c) = d.tau(m.p1[c]) - ws.tmp_q(m.p1[c]);
  return Status::Ok;
}

}  // namespace primer
