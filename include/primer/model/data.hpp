#pragma once
// Preallocated workspace for the algorithms (Pinocchio-style Data): one per thread, sized once
// from a Model, so that the control tick never allocates for Scalar = double.
#include <vector>

#include <Eigen/Cholesky>

#include "primer/model/model.hpp"

namespace primer {

template <class Scalar>
struct Data {
  using S = Scalar;
  // Kinematics, per body.
  std::vector<Mat3<S>> E;  ///< rotation parent -> body coordinates
  std::vector<Vec3<S>> r;  ///< body origin in parent coordinates
  std::vector<Mat3<S>> R;  ///< rotation body -> world
  std::vector<Vec3<S>> p;  ///< body origin in world
  std::vector<Mat6<S>> X;  ///< motion transform parent -> body
  std::vector<Vec6<S>> v, a, f;
  std::vector<Mat6<S>> Ic;  ///< composite inertias (CRBA)
  // Dynamics, in q coordinates.
  MatX<S> D;    ///< mass matrix D(q) (eq 1)
  VecX<S> H;    ///< Coriolis + centrifugal + gravity H(q, qd) (eq 1)
  VecX<S> G;    ///< gravity only
  VecX<S> tau;  ///< output of rnea
  MatX<S> B;    ///< input matrix for u = [u_act; u_thrust] (eq 8 without the contact block)
  MatX<S> J;    ///< scratch 3 x nq point Jacobian
  // Stance dynamics q̈ = qdd0 + qdd_u u, F = F0 + Lambda u (p̈_1 = 0).
  std::vector<int> pinned;  ///< indices of q that are not p_1 (ends with q_n)
  MatX<S> Dpp, Dcp;         ///< D restricted to pinned rows/cols, and the p_1 rows
  Eigen::LLT<MatX<S>> Dpp_llt;
  VecX<S> qdd0;             ///< nq, p_1 entries are zero
  MatX<S> qdd_u;            ///< nq x nu
  VecX<S> F0;               ///< nc
  MatX<S> Lambda;           ///< nc x nu
  VecX<S> rhs_p;            ///< scratch, size of pinned
  MatX<S> rhs_pu;           ///< scratch, pinned x nu

  explicit Data(const Model& m)
      : E(m.bodies.size()), r(m.bodies.size()), R(m.bodies.size()), p(m.bodies.size()),
        X(m.bodies.size()), v(m.bodies.size()), a(m.bodies.size()), f(m.bodies.size()),
        Ic(m.bodies.size()),
        D(MatX<S>::Zero(m.nq, m.nq)), H(VecX<S>::Zero(m.nq)), G(VecX<S>::Zero(m.nq)),
        tau(VecX<S>::Zero(m.nq)), B(MatX<S>::Zero(m.nq, m.nu())), J(MatX<S>::Zero(3, m.nq)),
        Dpp_llt(m.nq - m.nc()), qdd0(VecX<S>::Zero(m.nq)), qdd_u(MatX<S>::Zero(m.nq, m.nu())),
        F0(VecX<S>::Zero(m.nc())), Lambda(MatX<S>::Zero(m.nc(), m.nu())) {
    for (int i = 0; i < m.nq; ++i) {
      bool is_p1 = false;
      for (int k : m.p1) is_p1 = is_p1 || k == i;
      if (!is_p1) pinned.push_back(i);
    }
    const int np = int(pinned.size());
    Dpp = MatX<S>::Zero(np, np);
    Dcp = MatX<S>::Zero(m.nc(), np);
    rhs_p = VecX<S>::Zero(np);
    rhs_pu = MatX<S>::Zero(np, m.nu());
  }
};

}  // namespace primer
