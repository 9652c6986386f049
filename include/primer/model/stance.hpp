#pragma once
// Stance dynamics with the contact point held fixed (p̈_1 = 0), as affine functions of the input:
//   q̈ = qdd0 + qdd_u u,   F = F0 + Lambda u,
// where u = [u_act; u_thrust] and F is the ground reaction force on the robot at p_1 (world
// frame, [x, z] planar or [x, y, z] spatial). From eq 1 with B_s of eq 8: the p_1 rows give F,
// the other rows give q̈ with p̈_1 = 0. D, H and B come from the world-coordinates algorithms
// (world_dynamics.hpp; one kinematics pass); after the call d.D, d.H, d.B, d.R and d.p are valid.
#include "primer/model/dynamics.hpp"
#include "primer/model/world_dynamics.hpp"

namespace primer {

template <class S, class D1, class D2>
Status stanceDynamics(const Model& m, Data<S>& d, const Eigen::MatrixBase<D1>& q,
                      const Eigen::MatrixBase<D2>& qd) {
  if (!detail::allFinite(q) || !detail::allFinite(qd)) return Status::NonFiniteInput;
  detail::checkSize<S>(m, qd, "qd");
  // D, H and B from one kinematics pass, in world coordinates (world_dynamics.hpp).
  worldKinematics(m, d, q);
  worldMassMatrix(m, d);
  worldRnea(m, d, qd, Eigen::Matrix<S, Eigen::Dynamic, 1>::Zero(m.nq), 1.0, d.H);
  worldInputMatrix(m, d);
  // Finite state but non-finite D, H or B: a model parameter (mass, inertia, origin) is not finite,
  // or the state is so large that they overflow. Without this check a NaN D passes the Cholesky
  // factorisation (NaN compares false with 0) and reads as a singular mass matrix.
  if (!detail::allFinite(d.D) || !detail::allFinite(d.H) || !detail::allFinite(d.B)) return Status::NonFiniteInput;
  const auto& P = d.pinned;
  const int np = int(P.size()), nc = m.nc(), nu = m.nu();
  for (int c = 0; c < np; ++c) {
    for (int r = 0; r < np; ++r) d.Dpp(r, c) = d.D(P[r], P[c]);
    for (int r = 0; r < nc; ++r) d.Dcp(r, c) = d.D(m.p1[r], P[c]);
  }
  d.Dpp_llt.compute(d.Dpp);
  if (d.Dpp_llt.info() != Eigen::Success) return Status::SingularMassMatrix;
  for (int r = 0; r < np; ++r) {
    d.rhs_p(r) = -d.H(P[r]);
    for (int k = 0; k < nu; ++k) d.rhs_pu(r, k) = d.B(P[r], k);
  }
  d.Dpp_llt.solveInPlace(d.rhs_p);
  if (nu > 0) d.Dpp_llt.solveInPlace(d.rhs_pu);  // a passive model: no (empty) solve
  d.qdd0.setZero();
  d.qdd_u.setZero();
  for (int r = 0; r < np; ++r) {
    d.qdd0(P[r]) = d.rhs_p(r);
    for (int k = 0; k < nu; ++k) d.qdd_u(P[r], k) = d.rhs_pu(r, k);
  }
  for (int r = 0; r < nc; ++r) {
    d.F0(r) = d.H(m.p1[r]);
    for (int k = 0; k < nu; ++k) d.Lambda(r, k) = -d.B(m.p1[r], k);
  }
  d.F0.noalias() += d.Dcp * d.rhs_p;
  if (nu > 0) d.Lambda.noalias() += d.Dcp * d.rhs_pu;
  if (!detail::allFinite(d.qdd0) || !detail::allFinite(d.F0)) return Status::SingularMassMatrix;
  return Status::Ok;
}

}  // namespace primer
