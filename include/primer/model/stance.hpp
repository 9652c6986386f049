#pragma once
// Stance dynamics with the contact point held fixed (p̈_1 = 0), as affine functions of the input:
//   q̈ = qdd0 + qdd_u u,   F = F0 + Lambda u,
// where u = [u_act; u_thrust] and F is the ground reaction force on the robot at p_1 (world
// frame, [x, z] planar or [x, y, z] spatial). From eq 1 with B_s of eq 8: the p_1 rows give F,
// the other rows give q̈ with p̈_1 = 0.
#include "primer/model/dynamics.hpp"

namespace primer {

template <class S, class D1, class D2>
Status stanceDynamics(const Model& m, Data<S>& d, const Eigen::MatrixBase<D1>& q,
                      const Eigen::MatrixBase<D2>& qd) {
  if (!detail::allFinite(q) || !detail::allFinite(qd)) return Status::NonFiniteInput;
  massMatrix(m, d, q);
  nonlinearEffects(m, d, q, qd);
  inputMatrix(m, d, q);
  // Finite state but non-finite D, H or B: a model parameter (mass, inertia, origin) is not finite,
  // or the state is so large that they overflow. Without this check a NaN D passes the Cholesky
  // factorisation (NaN compares false with 0) and reads as a singular mass matrix.
  if (!detail::allFinite(d.D) || !detail::allFinite(d.H) || !detail::allFinite(d.B)) return Status::NonFiniteInput;
  const auto& P = d.pinned;
  d.Dpp = d.D(P, P);
  d.Dcp = d.D(m.p1, P);
  d.Dpp_llt.compute(d.Dpp);
  if (d.Dpp_llt.info() != Eigen::Success) return Status::SingularMassMatrix;
  d.rhs_p = -d.H(P);
  d.Dpp_llt.solveInPlace(d.rhs_p);
  d.rhs_pu = d.B(P, Eigen::all);
  if (m.nu() > 0) d.Dpp_llt.solveInPlace(d.rhs_pu);  // a passive model: no (empty) solve
  d.qdd0.setZero();
  d.qdd0(P) = d.rhs_p;
  d.qdd_u.setZero();
  d.qdd_u(P, Eigen::all) = d.rhs_pu;
  d.F0 = d.H(m.p1);
  d.F0.noalias() += d.Dcp * d.rhs_p;
  d.Lambda = -d.B(m.p1, Eigen::all);
  if (m.nu() > 0) d.Lambda.noalias() += d.Dcp * d.rhs_pu;
  if (!detail::allFinite(d.qdd0) || !detail::allFinite(d.F0)) return Status::SingularMassMatrix;
  return Status::Ok;
}

}  // namespace primer
