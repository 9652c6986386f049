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
// 3-vectors instead of spatial 6-vectors; world::planar has the kinematics with 2x2 rotations.
//
// Spatial inertia about o in world axes, (m, h, I) with h = m (c − o) and I the rotational inertia
// about o: I · (ω, v) = (I ω + h × v, m v − h × ω).
#include "primer/model/kinematics.hpp"

namespace primer {

namespace world {

/// I · x for the spatial inertia (mass, h, I) about o: (I ω + h × v, m v − h × ω).
template <class S>
EIGEN_ALWAYS_INLINE Vec6<S> inertiaTimes(double mass, const WorldInertia<S>& In, const Vec6<S>& x) {
  Vec6<S> f;
  const Vec3<S> w = x.template head<3>(), v = x.template tail<3>();
  f.template head<3>() = In.I * w + In.h.cross(v);
  f.template tail<3>() = mass * v - In.h.cross(w);
  return f;
}

/// Motion cross product v × m (as crossMotion, inlined).
template <class S>
EIGEN_ALWAYS_INLINE Vec6<S> crossM(const Vec6<S>& v, const Vec6<S>& m) {
  Vec6<S> out;
  const Vec3<S> w = v.template head<3>(), u = v.template tail<3>(), ma = m.template head<3>();
  out.template head<3>() = w.cross(ma);
  out.template tail<3>() = w.cross(m.template tail<3>()) + u.cross(ma);
  return out;
}

/// Force cross product v ×* f (as crossForce, inlined).
template <class S>
EIGEN_ALWAYS_INLINE Vec6<S> crossF(const Vec6<S>& v, const Vec6<S>& f) {
  Vec6<S> out;
  const Vec3<S> w = v.template head<3>(), u = v.template tail<3>(), fl = f.template tail<3>();
  out.template head<3>() = w.cross(f.template head<3>()) + u.cross(fl);
  out.template tail<3>() = w.cross(fl);
  return out;
}

// The same three operations in the planar algebra of a planar model (WorldWorkspace::planar):
// motion (ω_y, v_x, v_z), force (n_y, f_x, f_z), inertia (I_yy about o, h_x, h_z) with the mass
// apart; each is its 3D namesake restricted to the plane. Scalar chains accumulate into named
// Scalars (t = a; t += b; ...): Eigen's AutoDiffScalar can give a constant (empty derivatives) the
// size of a variable's only when one operand of a sum is a plain value, not when both are
// expressions. For double this is the same arithmetic.

template <class S>
EIGEN_ALWAYS_INLINE Vec3<S> inertiaTimes(double mass, const Vec3<S>& I, const Vec3<S>& x) {
  S n = I(0) * x(0);
  n += I(2) * x(1);
  n -= I(1) * x(2);
  S fx = x(1) * mass;
  fx += I(2) * x(0);
  S fz = x(2) * mass;
  fz -= I(1) * x(0);
  return Vec3<S>(n, fx, fz);
}

template <class S>
EIGEN_ALWAYS_INLINE Vec3<S> crossM(const Vec3<S>& v, const Vec3<S>& m) {
  S x = v(0) * m(2);
  x -= m(0) * v(2);
  S z = m(0) * v(1);
  z -= v(0) * m(1);
  return Vec3<S>(S(0), x, z);
}

template <class S>
EIGEN_ALWAYS_INLINE Vec3<S> crossF(const Vec3<S>& v, const Vec3<S>& f) {
  S n = v(2) * f(1);
  n -= v(1) * f(2);
  return Vec3<S>(n, v(0) * f(2), -(v(0) * f(1)));
}

/// −g scaled, as a motion vector of the algebra (the base acceleration that adds gravity).
template <class Motion>
Motion gravityMotion(const Model& m, double scale) {
  using S = typename Motion::Scalar;
  Motion a = Motion::Zero();
  if constexpr (Motion::RowsAtCompileTime == 6) a.template tail<3>() = -(scale * m.gravity).cast<S>();
  else a << S(0), S(-scale * m.gravity.x()), S(-scale * m.gravity.z());
  return a;
}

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

/// Planar kinematics (worldKinematics of a planar model) and the unit thrust force.
namespace planar {

/// (c x + s z, c z − s x): the x-z part of a rotation about y applied to (x, z).
template <class S>
EIGEN_ALWAYS_INLINE void rotate(const S& c, const S& s, double x, double z, S& out_x, S& out_z) {
  out_x = c * x;
  out_x += s * z;
  out_z = c * z;
  out_z -= s * x;
}

/// A body's world rotation about y from its (cos, sin) = (R(0, 0), R(0, 2)).
template <class S>
EIGEN_ALWAYS_INLINE void setRotation(Mat3<S>& R, const S& c, const S& s) {
  R << c, S(0), s, S(0), S(1), S(0), -s, S(0), c;
}

template <class S, class Derived>
void kinematics(const Model& m, Data<S>& d, const Eigen::MatrixBase<Derived>& q) {
  using std::cos;
  using std::sin;
  WorldWorkspace<S>& w = d.world;
  const int nb = int(m.bodies.size());
  for (int i = 0; i < nb; ++i) {
    const Body& b = m.bodies[i];
    const Joint& j = b.joint;
    const auto& P = w.pb[i];
    const S qi = q(j.q_index);
    // X_parent_body = pre * Motion(q) * post: its rotation (c, s) about y is the fixed one times
    // the joint's (rotations about one axis commute); its translation is pre(Motion(q) post.p).
    S c, s, tx, tz;
    if (P.sign != 0) {
      const S cq = cos(qi), sq = P.sign * sin(qi);
      rotate(cq, sq, j.post.p.x(), j.post.p.z(), tx, tz);
      c = cq * P.c_fix;  // cos and sin of the fixed angle plus the joint's
      c -= sq * P.s_fix;
      s = cq * P.s_fix;
      s += sq * P.c_fix;
    } else {
      tx = qi * j.axis.x();
      tx += j.post.p.x();
      tz = qi * j.axis.z();
      tz += j.post.p.z();
      c = S(P.c_fix);
      s = S(P.s_fix);
    }
    S px = tx * P.c_pre, pz = tz * P.c_pre;
    px += tz * P.s_pre;
    px += j.pre.p.x();
    pz -= tx * P.s_pre;
    pz += j.pre.p.z();
    const double py = j.pre.p.y() + j.post.p.y();
    if (b.parent < 0) {
      setRotation(d.R[i], c, s);
      d.p[i] = Vec3<S>(px, S(py), pz);
    } else {
      const int p = b.parent;
      const S cp = d.R[p](0, 0), sp = d.R[p](0, 2);
      S cw = cp * c, sw = sp * c, x = cp * px, z = cp * pz, y = d.p[p].y();
      cw -= sp * s;
      sw += cp * s;
      setRotation(d.R[i], cw, sw);
      x += sp * pz;
      x += d.p[p].x();
      z -= sp * px;
      z += d.p[p].z();
      y += py;
      d.p[i] = Vec3<S>(x, y, z);
    }
  }
  const BodyPoint& ct = m.contact;
  w.o.noalias() = d.R[ct.body] * ct.point.cast<S>();
  w.o += d.p[ct.body];
  for (int i = 0; i < nb; ++i) {
    const auto& P = w.pb[i];
    const S c = d.R[i](0, 0), s = d.R[i](0, 2);
    const S rx = d.p[i].x() - w.o.x(), rz = d.p[i].z() - w.o.z();
    const double a = P.S(0);
    S Sx, Sz;
    rotate(c, s, P.S(1), P.S(2), Sx, Sz);
    Sx -= rz * a;
    Sz += rx * a;
    w.plane.S[i] = Vec3<S>(S(a), Sx, Sz);
    if (!w.massive[i]) continue;
    const double mass = m.bodies[i].mass;
    S cx, cz;  // COM relative to o
    rotate(c, s, P.com_x, P.com_z, cx, cz);
    cx += rx;
    cz += rz;
    S Iyy = cx * cx;
    Iyy += cz * cz;
    Iyy *= mass;
    Iyy += P.Iyy;
    w.plane.I[i] = Vec3<S>(Iyy, cx * mass, cz * mass);
  }
}

/// A unit thrust of thruster th as a planar force about o: (moment n_y, f_x, f_z).
template <class S>
Vec3<S> unitThrust(const Data<S>& d, const Thruster& th) {
  const WorldWorkspace<S>& w = d.world;
  const int bi = th.at.body;
  const S c = d.R[bi](0, 0), s = d.R[bi](0, 2);
  S x, z, dx, dz;  // the thrust's point relative to o, and its direction
  rotate(c, s, th.at.point.x(), th.at.point.z(), x, z);
  x += d.p[bi].x();
  x -= w.o.x();
  z += d.p[bi].z();
  z -= w.o.z();
  rotate(c, s, th.direction.x(), th.direction.z(), dx, dz);
  S ny = z * dx;
  ny -= x * dz;
  return Vec3<S>(ny, dx, dz);
}

}  // namespace planar

}  // namespace world

/// Body poses (d.R, d.p, as forwardKinematics) and the world-frame quantities about the stance
/// contact o: motion subspaces and, for bodies with mass, inertias (d.world.spatial, or
/// d.world.plane for a planar model).
template <class S, class Derived>
void worldKinematics(const Model& m, Data<S>& d, const Eigen::MatrixBase<Derived>& q) {
  detail::checkSize<S>(m, q, "q");
  if (d.world.planar) return world::planar::kinematics(m, d, q);
  WorldWorkspace<S>& w = d.world;
  const int nb = int(m.bodies.size());
  for (int i = 0; i < nb; ++i) {
    const Body& b = m.bodies[i];
    const Joint& j = b.joint;
    const S qi = q(j.q_index);
    // X_parent_body = pre * M(q) * post, skipping the identity factors (exact: same R, p as
    // forwardKinematics).
    Mat3<S> Rpb;
    Vec3<S> ppb;
    if (j.type == JointType::Revolute) {
      using std::cos;
      using std::sin;
      const Mat3<S> Rm = Mat3<S>::Identity() + sin(qi) * w.K[i].template cast<S>() +
                         (S(1) - cos(qi)) * w.K2[i].template cast<S>();
      if (w.pre_rot[i] && w.post_rot[i]) Rpb = j.pre.R.cast<S>() * Rm * j.post.R.cast<S>();
      else if (w.pre_rot[i]) Rpb = j.pre.R.cast<S>() * Rm;
      else if (w.post_rot[i]) Rpb = Rm * j.post.R.cast<S>();
      else Rpb = Rm;
      if (w.post_tr[i]) ppb = Rm * j.post.p.cast<S>();
      else ppb.setZero();
    } else {
      if (w.pre_rot[i] && w.post_rot[i]) Rpb = j.pre.R.cast<S>() * j.post.R.cast<S>();
      else if (w.pre_rot[i]) Rpb = j.pre.R.cast<S>();
      else if (w.post_rot[i]) Rpb = j.post.R.cast<S>();
      else Rpb.setIdentity();
      ppb = j.post.p.cast<S>() + j.axis.cast<S>() * qi;
    }
    if (w.pre_rot[i]) ppb = j.pre.R.cast<S>() * ppb;
    if (w.pre_tr[i]) ppb += j.pre.p.cast<S>();
    if (b.parent < 0) {
      d.R[i] = Rpb;
      d.p[i] = ppb;
    } else {
      const int p = b.parent;
      if (w.rot_free[i]) d.R[i] = d.R[p];
      else d.R[i].noalias() = d.R[p] * Rpb;
      d.p[i].noalias() = d.R[p] * ppb;
      d.p[i] += d.p[p];
    }
  }
  const BodyPoint& c = m.contact;
  w.o.noalias() = d.R[c.body] * c.point.cast<S>();
  w.o += d.p[c.body];
  for (int i = 0; i < nb; ++i) {
    const Body& b = m.bodies[i];
    const Mat3<S>& R = d.R[i];
    const Vec3<S> r = d.p[i] - w.o;
    const Vec3<S> sa = R * b.S.head<3>().cast<S>();
    Vec6<S>& Si = w.spatial.S[i];
    Si.template head<3>() = sa;
    Si.template tail<3>() = R * b.S.tail<3>().cast<S>() + r.cross(sa);
    if (!w.massive[i]) continue;
    const Vec3<S> cw = R * b.com.cast<S>() + r;
    w.spatial.I[i].h = b.mass * cw;
    const S cc = cw.squaredNorm();
    Mat3<S> I = -b.mass * (cw * cw.transpose());
    I.diagonal().array() += b.mass * cc;
    if (w.rotational[i]) I += R * b.inertia_com.cast<S>() * R.transpose();
    w.spatial.I[i].I = I;
  }
}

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
///   bias = D(q) qdd + C(q, qd) qd without gravity   (eq 11 (eq:beta1)'s D ν' + C(q, ν) ν for qd = ν, qdd =
///   ν'),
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
