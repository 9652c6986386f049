#pragma once
// Fast rigid-body algorithms for the control tick (stance dynamics, restriction dynamics): the
// quantities of dynamics.hpp (D, H, G, inverse dynamics, B) computed with spatial vectors in world
// axes about one reference point o, Featherstone's "world-coordinates" variants:
//   - one kinematics pass (worldKinematics) serves every algorithm of an evaluation;
//   - motion subspaces S_i, inertias and forces all live in the same frame, so the recursions need
//     no per-body 6x6 coordinate transforms and composite inertias add without transforms;
//   - massless bodies (the virtual p_1 chain, the VLIP's leg links) carry no force and are skipped
//     in the force computations; subtrees without mass are skipped in the CRBA.
// The reference point o is the stance contact (not the world origin), so lever arms stay short
// however far the robot walks (the dynamics are translation invariant).
// dynamics.hpp stays the reference implementation (body frame, checked against KDL in
// tests/test_kdl.cpp); tests/test_world_dynamics.cpp checks these against it. After
// worldKinematics, Data's R and p are valid (as after forwardKinematics), X, E, r, v, a, f are not.
// Planar models (WorldWorkspace::planar: the bipeds) run the same recursions restricted to the
// plane: the recursions (world::crba, rnea, restrictionTerms) are written once over either algebra,
// 3-vectors instead of spatial 6-vectors (world_algebra.hpp); world_kinematics.hpp has the
// kinematics pass, world::planar its 2x2 rotations.
#include "primer/model/world_algebra.hpp"
#include "primer/model/world_kinematics.hpp"

namespace primer {

namespace world {

// The recursions, written once for both algebras (R: WorldWorkspace's spatial or plane state,
// after worldKinematics).

/// Composite-rigid-body algorithm: D(q) into D.
template <class S, class R>
void crba(const Model& m, const WorldWorkspace<S>& w, R& r, MatX<S>& D) {
  const int nb = int(m.bodies.size());
  for (int i = 0; i < nb; ++i) {
    if (w.massive[i]) r.Ic[i] = r.I[i];
    else r.Ic[i].setZero();
  }
  for (int i = nb - 1; i >= 0; --i) {
    const int p = m.bodies[i].parent;
    if (p >= 0 && w.sub_massive[i]) r.Ic[p] += r.Ic[i];
  }
  for (int i = 0; i < nb; ++i) {
    const int qi = m.bodies[i].joint.q_index;
    if (!w.sub_massive[i]) {  // no mass at or below i: its row and column of D are zero
      D(qi, qi) = S(0);
      for (int j = m.bodies[i].parent; j >= 0; j = m.bodies[j].parent) {
        const int qj = m.bodies[j].joint.q_index;
        D(qi, qj) = D(qj, qi) = S(0);
      }
      continue;
    }
    const typename R::Motion F = inertiaTimes<S>(w.mc[i], r.Ic[i], r.S[i]);
    D(qi, qi) = r.S[i].dot(F);
    for (int j = m.bodies[i].parent; j >= 0; j = m.bodies[j].parent) {
      const int qj = m.bodies[j].joint.q_index;
      D(qi, qj) = r.S[j].dot(F);
      D(qj, qi) = D(qi, qj);
    }
  }
}

/// Forward pass of the inverse dynamics: velocities, accelerations (base acceleration a0) and
/// body forces at (qd, qdd); with `terms`, also f3 = I v (D qd's forces) and f2 = I a_g with
/// a_g = −g (gravity's).
template <class S, class R, class D1, class D2>
void forwardPass(const Model& m, const WorldWorkspace<S>& w, R& r, const Eigen::MatrixBase<D1>& qd,
                 const Eigen::MatrixBase<D2>& qdd, const typename R::Motion& a0, bool terms) {
  using Motion = typename R::Motion;
  const int nb = int(m.bodies.size());
  const Motion ag = terms ? gravityMotion<Motion>(m, 1.0) : Motion::Zero();
  for (int i = 0; i < nb; ++i) {
    const Body& b = m.bodies[i];
    const int k = b.joint.q_index;
    const Motion vJ = r.S[i] * qd(k);
    if (b.parent < 0) {
      r.v[i] = vJ;
      r.a[i] = a0 + r.S[i] * qdd(k);
    } else {
      r.v[i] = r.v[b.parent] + vJ;
      r.a[i] = r.a[b.parent] + r.S[i] * qdd(k) + crossM<S>(r.v[i], vJ);
    }
    if (w.massive[i]) {
      const Motion Iv = inertiaTimes<S>(b.mass, r.I[i], r.v[i]);
      r.f[i] = inertiaTimes<S>(b.mass, r.I[i], r.a[i]) + crossF<S>(r.v[i], Iv);
      if (terms) {
        r.f3[i] = Iv;  // D qd: the inertia times the acceleration field qd (= the velocity field)
        r.f2[i] = inertiaTimes<S>(b.mass, r.I[i], ag);
      }
    } else {
      r.f[i].setZero();
      if (terms) {
        r.f2[i].setZero();
        r.f3[i].setZero();
      }
    }
  }
}

/// Inverse dynamics: tau = D(q) qdd + C(q, qd) qd + gravity_scale · G(q).
template <class S, class R, class D1, class D2, class D3>
void rnea(const Model& m, const WorldWorkspace<S>& w, R& r, const Eigen::MatrixBase<D1>& qd,
          const Eigen::MatrixBase<D2>& qdd, double gravity_scale, Eigen::MatrixBase<D3>& tau) {
  forwardPass(m, w, r, qd, qdd, gravityMotion<typename R::Motion>(m, gravity_scale), false);
  for (int i = int(m.bodies.size()) - 1; i >= 0; --i) {
    const Body& b = m.bodies[i];
    tau(b.joint.q_index) = r.S[i].dot(r.f[i]);
    if (b.parent >= 0 && w.sub_massive[i]) r.f[b.parent] += r.f[i];
  }
}

/// worldRestrictionTerms' three inverse dynamics in one pass.
template <class S, class R, class D1, class D2, class D3, class D4, class D5>
void restrictionTerms(const Model& m, const WorldWorkspace<S>& w, R& r, const Eigen::MatrixBase<D1>& qd,
                      const Eigen::MatrixBase<D2>& qdd, Eigen::MatrixBase<D3>& Dqd, Eigen::MatrixBase<D4>& bias,
                      Eigen::MatrixBase<D5>& G) {
  forwardPass(m, w, r, qd, qdd, R::Motion::Zero().eval(), true);
  for (int i = int(m.bodies.size()) - 1; i >= 0; --i) {
    const Body& b = m.bodies[i];
    const int k = b.joint.q_index;
    Dqd(k) = r.S[i].dot(r.f3[i]);
    bias(k) = r.S[i].dot(r.f[i]);
    G(k) = r.S[i].dot(r.f2[i]);
    if (b.parent >= 0 && w.sub_massive[i]) {
      r.f[b.parent] += r.f[i];
      r.f2[b.parent] += r.f2[i];
      r.f3[b.parent] += r.f3[i];
    }
  }
}

/// Thruster column of B: each joint from the thruster's body to the root transmits S_j · F of the
/// unit thrust force F (about o).
template <class R, class Force, class S>
void thrustColumn(const Model& m, const R& r, const Force& F, int body, int col, MatX<S>& B) {
  for (int j = body; j >= 0; j = m.bodies[j].parent) B(m.bodies[j].joint.q_index, col) = r.S[j].dot(F);
}

}  // namespace world

/// Mass matrix D(q) into d.D by the composite-rigid-body algorithm in world coordinates
/// (after worldKinematics).
template <class S>
const MatX<S>& worldMassMatrix(const Model& m, Data<S>& d) {
  WorldWorkspace<S>& w = d.world;
  if (w.planar) world::crba(m, w, w.plane, d.D);
  else world::crba(m, w, w.spatial, d.D);
  return d.D;
}

/// Inverse dynamics in world coordinates (after worldKinematics):
/// tau = D(q) qdd + C(q, qd) qd + gravity_scale · G(q).
template <class S, class D1, class D2, class D3>
void worldRnea(const Model& m, Data<S>& d, const Eigen::MatrixBase<D1>& qd, const Eigen::MatrixBase<D2>& qdd,
               double gravity_scale, const Eigen::MatrixBase<D3>& tau_out) {
  auto& tau = const_cast<Eigen::MatrixBase<D3>&>(tau_out);
  WorldWorkspace<S>& w = d.world;
  if (w.planar) world::rnea(m, w, w.plane, qd, qdd, gravity_scale, tau);
  else world::rnea(m, w, w.spatial, qd, qdd, gravity_scale, tau);
}

/// The three inverse dynamics of the restriction dynamics in one pass (after worldKinematics):
///   Dqd  = D(q) qd                                  (inverse dynamics at q̇ = 0, q̈ = qd, no gravity),
///   bias = D(q) qdd + C(q, qd) qd without gravity   (eq 11 (eq:beta1)'s D ν' + C(q, ν) ν
///                                                     for qd = ν, qdd = ν'),
///   G    = G(q).
template <class S, class D1, class D2, class D3, class D4, class D5>
void worldRestrictionTerms(const Model& m, Data<S>& d, const Eigen::MatrixBase<D1>& qd,
                           const Eigen::MatrixBase<D2>& qdd, const Eigen::MatrixBase<D3>& Dqd_out,
                           const Eigen::MatrixBase<D4>& bias_out, const Eigen::MatrixBase<D5>& G_out) {
  auto& Dqd = const_cast<Eigen::MatrixBase<D3>&>(Dqd_out);
  auto& bias = const_cast<Eigen::MatrixBase<D4>&>(bias_out);
  auto& G = const_cast<Eigen::MatrixBase<D5>&>(G_out);
  WorldWorkspace<S>& w = d.world;
  if (w.planar) world::restrictionTerms(m, w, w.plane, qd, qdd, Dqd, bias, G);
  else world::restrictionTerms(m, w, w.spatial, qd, qdd, Dqd, bias, G);
}

/// Input matrix B(q) of eq 9 (eq:ctrl-matrix) into d.B (after worldKinematics), as inputMatrix.
template <class S>
const MatX<S>& worldInputMatrix(const Model& m, Data<S>& d) {
  const WorldWorkspace<S>& w = d.world;
  d.B.setZero();
  const int na = int(m.actuators.size());
  for (int k = 0; k < na; ++k) d.B(m.actuators[k].q_index, k) = S(1);
  for (std::size_t t = 0; t < m.thrusters.size(); ++t) {
    const Thruster& th = m.thrusters[t];
    const int bi = th.at.body, col = na + int(t);
    if (w.planar) {
      world::thrustColumn(m, w.plane, world::planar::unitThrust(d, th), bi, col, d.B);
      continue;
    }
    const Vec3<S> x = d.R[bi] * th.at.point.cast<S>() + d.p[bi] - w.o;
    Vec6<S> F;  // a unit thrust about o: (moment, force)
    F.template tail<3>() = d.R[bi] * th.direction.cast<S>();
    F.template head<3>() = x.cross(F.template tail<3>().eval());
    world::thrustColumn(m, w.spatial, F, bi, col, d.B);
  }
  return d.B;
}

}  // namespace primer
