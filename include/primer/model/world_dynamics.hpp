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
// plane (world::planar): 3-vectors instead of spatial 6-vectors, 2x2 rotations instead of 3x3.
//
// Spatial inertia about o in world axes, (m, h, I) with h = m (c − o) and I the rotational inertia
// about o: I · (ω, v) = (I ω + h × v, m v − h × ω).
#include "primer/model/kinematics.hpp"

namespace primer {

namespace world {

/// I · x for the spatial inertia (mass, h, I) about o: (I ω + h × v, m v − h × ω).
template <class S>
EIGEN_ALWAYS_INLINE Vec6<S> inertiaTimes(double mass, const Vec3<S>& h, const Mat3<S>& I, const Vec6<S>& x) {
  Vec6<S> f;
  const Vec3<S> w = x.template head<3>(), v = x.template tail<3>();
  f.template head<3>() = I * w + h.cross(v);
  f.template tail<3>() = mass * v - h.cross(w);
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

/// The recursions of a planar model (WorldWorkspace::planar): motion vectors (ω_y, v_x, v_z),
/// force vectors (n_y, f_x, f_z), inertias (I_yy about o, h_x, h_z) with the mass apart. Each
/// function is its 3D namesake restricted to the plane.
namespace planar {
// Scalar chains accumulate into named Scalars (t = a; t += b; ...): Eigen's AutoDiffScalar can
// give a constant (empty derivatives) the size of a variable's only when one operand of a sum
// is a plain value, not when both are expressions. For double this is the same arithmetic.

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
    w.Sp[i] = Vec3<S>(S(a), Sx, Sz);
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
    w.Ip[i] = Vec3<S>(Iyy, cx * mass, cz * mass);
  }
}

template <class S>
void massMatrix(const Model& m, Data<S>& d) {
  WorldWorkspace<S>& w = d.world;
  const int nb = int(m.bodies.size());
  for (int i = 0; i < nb; ++i) {
    if (w.massive[i]) w.Ipc[i] = w.Ip[i];
    else w.Ipc[i].setZero();
  }
  for (int i = nb - 1; i >= 0; --i) {
    const int p = m.bodies[i].parent;
    if (p >= 0 && w.sub_massive[i]) w.Ipc[p] += w.Ipc[i];
  }
  for (int i = 0; i < nb; ++i) {
    const int qi = m.bodies[i].joint.q_index;
    if (!w.sub_massive[i]) {
      d.D(qi, qi) = S(0);
      for (int j = m.bodies[i].parent; j >= 0; j = m.bodies[j].parent) {
        const int qj = m.bodies[j].joint.q_index;
        d.D(qi, qj) = d.D(qj, qi) = S(0);
      }
      continue;
    }
    const Vec3<S> F = inertiaTimes<S>(w.mc[i], w.Ipc[i], w.Sp[i]);
    d.D(qi, qi) = w.Sp[i].dot(F);
    for (int j = m.bodies[i].parent; j >= 0; j = m.bodies[j].parent) {
      const int qj = m.bodies[j].joint.q_index;
      d.D(qi, qj) = w.Sp[j].dot(F);
      d.D(qj, qi) = d.D(qi, qj);
    }
  }
}

/// Gravity as a planar acceleration: −g in the plane.
template <class S>
Vec3<S> gravityAcceleration(const Model& m, double scale) {
  return Vec3<S>(S(0), S(-scale * m.gravity.x()), S(-scale * m.gravity.z()));
}

template <class S, class D1, class D2, class D3>
void rnea(const Model& m, Data<S>& d, const Eigen::MatrixBase<D1>& qd, const Eigen::MatrixBase<D2>& qdd,
          double gravity_scale, Eigen::MatrixBase<D3>& tau) {
  WorldWorkspace<S>& w = d.world;
  const int nb = int(m.bodies.size());
  const Vec3<S> a0 = gravityAcceleration<S>(m, gravity_scale);
  for (int i = 0; i < nb; ++i) {
    const Body& b = m.bodies[i];
    const int k = b.joint.q_index;
    const Vec3<S> vJ = w.Sp[i] * qd(k);
    if (b.parent < 0) {
      w.vp[i] = vJ;
      w.ap[i] = a0 + w.Sp[i] * qdd(k);
    } else {
      w.vp[i] = w.vp[b.parent] + vJ;
      w.ap[i] = w.ap[b.parent] + w.Sp[i] * qdd(k) + crossM<S>(w.vp[i], vJ);
    }
    if (w.massive[i]) {
      const Vec3<S> Iv = inertiaTimes<S>(b.mass, w.Ip[i], w.vp[i]);
      w.fp[i] = inertiaTimes<S>(b.mass, w.Ip[i], w.ap[i]) + crossF<S>(w.vp[i], Iv);
    } else {
      w.fp[i].setZero();
    }
  }
  for (int i = nb - 1; i >= 0; --i) {
    const Body& b = m.bodies[i];
    tau(b.joint.q_index) = w.Sp[i].dot(w.fp[i]);
    if (b.parent >= 0 && w.sub_massive[i]) w.fp[b.parent] += w.fp[i];
  }
}

template <class S, class D1, class D2, class D3, class D4, class D5>
void restrictionTerms(const Model& m, Data<S>& d, const Eigen::MatrixBase<D1>& qd, const Eigen::MatrixBase<D2>& qdd,
                      Eigen::MatrixBase<D3>& Dqd, Eigen::MatrixBase<D4>& bias, Eigen::MatrixBase<D5>& G) {
  WorldWorkspace<S>& w = d.world;
  const int nb = int(m.bodies.size());
  const Vec3<S> a0 = gravityAcceleration<S>(m, 1.0);
  for (int i = 0; i < nb; ++i) {
    const Body& b = m.bodies[i];
    const int k = b.joint.q_index;
    const Vec3<S> vJ = w.Sp[i] * qd(k);
    if (b.parent < 0) {
      w.vp[i] = vJ;
      w.ap[i] = w.Sp[i] * qdd(k);
    } else {
      w.vp[i] = w.vp[b.parent] + vJ;
      w.ap[i] = w.ap[b.parent] + w.Sp[i] * qdd(k) + crossM<S>(w.vp[i], vJ);
    }
    if (w.massive[i]) {
      const Vec3<S> Iv = inertiaTimes<S>(b.mass, w.Ip[i], w.vp[i]);
      w.fp[i] = inertiaTimes<S>(b.mass, w.Ip[i], w.ap[i]) + crossF<S>(w.vp[i], Iv);
      w.fp3[i] = Iv;
      w.fp2[i] = inertiaTimes<S>(b.mass, w.Ip[i], a0);
    } else {
      w.fp[i].setZero();
      w.fp2[i].setZero();
      w.fp3[i].setZero();
    }
  }
  for (int i = nb - 1; i >= 0; --i) {
    const Body& b = m.bodies[i];
    const int k = b.joint.q_index;
    Dqd(k) = w.Sp[i].dot(w.fp3[i]);
    bias(k) = w.Sp[i].dot(w.fp[i]);
    G(k) = w.Sp[i].dot(w.fp2[i]);
    if (b.parent >= 0 && w.sub_massive[i]) {
      w.fp[b.parent] += w.fp[i];
      w.fp2[b.parent] += w.fp2[i];
      w.fp3[b.parent] += w.fp3[i];
    }
  }
}

template <class S>
void inputMatrix(const Model& m, Data<S>& d) {
  const WorldWorkspace<S>& w = d.world;
  const int na = int(m.actuators.size());
  for (std::size_t t = 0; t < m.thrusters.size(); ++t) {
    const Thruster& th = m.thrusters[t];
    const int bi = th.at.body;
    const S c = d.R[bi](0, 0), s = d.R[bi](0, 2);
    S x, z, dx, dz;  // the thrust's point relative to o, and its direction
    rotate(c, s, th.at.point.x(), th.at.point.z(), x, z);
    x += d.p[bi].x();
    x -= w.o.x();
    z += d.p[bi].z();
    z -= w.o.z();
    rotate(c, s, th.direction.x(), th.direction.z(), dx, dz);
    S ny = z * dx;  // moment of a unit thrust about o
    ny -= x * dz;
    const int col = na + int(t);
    for (int j = bi; j >= 0; j = m.bodies[j].parent) {
      S Bj = w.Sp[j](0) * ny;
      Bj += w.Sp[j](1) * dx;
      Bj += w.Sp[j](2) * dz;
      d.B(m.bodies[j].joint.q_index, col) = Bj;
    }
  }
}

}  // namespace planar

}  // namespace world

/// Body poses (d.R, d.p, as forwardKinematics) and the world-frame quantities about the stance
/// contact o: motion subspaces d.world.S and, for bodies with mass, d.world.h and d.world.I.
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
    Vec6<S>& Si = w.S[i];
    Si.template head<3>() = sa;
    Si.template tail<3>() = R * b.S.tail<3>().cast<S>() + r.cross(sa);
    if (!w.massive[i]) continue;
    const Vec3<S> cw = R * b.com.cast<S>() + r;
    w.h[i] = b.mass * cw;
    const S cc = cw.squaredNorm();
    Mat3<S> I = -b.mass * (cw * cw.transpose());
    I.diagonal().array() += b.mass * cc;
    if (w.rotational[i]) I += R * b.inertia_com.cast<S>() * R.transpose();
    w.I[i] = I;
  }
}

/// Mass matrix D(q) into d.D by the composite-rigid-body algorithm in world coordinates
/// (after worldKinematics).
template <class S>
const MatX<S>& worldMassMatrix(const Model& m, Data<S>& d) {
  if (d.world.planar) {
    world::planar::massMatrix(m, d);
    return d.D;
  }
  WorldWorkspace<S>& w = d.world;
  const int nb = int(m.bodies.size());
  for (int i = 0; i < nb; ++i) {
    if (w.massive[i]) {
      w.hc[i] = w.h[i];
      w.Ic[i] = w.I[i];
    } else {
      w.hc[i].setZero();
      w.Ic[i].setZero();
    }
  }
  for (int i = nb - 1; i >= 0; --i) {
    const int p = m.bodies[i].parent;
    if (p >= 0 && w.sub_massive[i]) {
      w.hc[p] += w.hc[i];
      w.Ic[p] += w.Ic[i];
    }
  }
  for (int i = 0; i < nb; ++i) {
    const int qi = m.bodies[i].joint.q_index;
    if (!w.sub_massive[i]) {  // no mass at or below i: its row and column of D are zero
      d.D(qi, qi) = S(0);
      for (int j = m.bodies[i].parent; j >= 0; j = m.bodies[j].parent) {
        const int qj = m.bodies[j].joint.q_index;
        d.D(qi, qj) = d.D(qj, qi) = S(0);
      }
      continue;
    }
    const Vec6<S> F = world::inertiaTimes<S>(w.mc[i], w.hc[i], w.Ic[i], w.S[i]);
    d.D(qi, qi) = w.S[i].dot(F);
    for (int j = m.bodies[i].parent; j >= 0; j = m.bodies[j].parent) {
      const int qj = m.bodies[j].joint.q_index;
      d.D(qi, qj) = w.S[j].dot(F);
      d.D(qj, qi) = d.D(qi, qj);
    }
  }
  return d.D;
}

/// Inverse dynamics in world coordinates (after worldKinematics):
/// tau = D(q) qdd + C(q, qd) qd + gravity_scale · G(q).
template <class S, class D1, class D2, class D3>
void worldRnea(const Model& m, Data<S>& d, const Eigen::MatrixBase<D1>& qd, const Eigen::MatrixBase<D2>& qdd,
               double gravity_scale, const Eigen::MatrixBase<D3>& tau_out) {
  auto& tau = const_cast<Eigen::MatrixBase<D3>&>(tau_out);
  if (d.world.planar) return world::planar::rnea(m, d, qd, qdd, gravity_scale, tau);
  WorldWorkspace<S>& w = d.world;
  const int nb = int(m.bodies.size());
  Vec6<S> a0 = Vec6<S>::Zero();
  a0.template tail<3>() = -(gravity_scale * m.gravity).cast<S>();
  for (int i = 0; i < nb; ++i) {
    const Body& b = m.bodies[i];
    const int k = b.joint.q_index;
    const Vec6<S> vJ = w.S[i] * qd(k);
    if (b.parent < 0) {
      w.v[i] = vJ;
      w.a[i] = a0 + w.S[i] * qdd(k);
    } else {
      w.v[i] = w.v[b.parent] + vJ;
      w.a[i] = w.a[b.parent] + w.S[i] * qdd(k) + world::crossM<S>(w.v[i], vJ);
    }
    if (w.massive[i]) {
      const Vec6<S> Iv = world::inertiaTimes<S>(b.mass, w.h[i], w.I[i], w.v[i]);
      w.f[i] = world::inertiaTimes<S>(b.mass, w.h[i], w.I[i], w.a[i]) + world::crossF<S>(w.v[i], Iv);
    } else {
      w.f[i].setZero();
    }
  }
  for (int i = nb - 1; i >= 0; --i) {
    const Body& b = m.bodies[i];
    tau(b.joint.q_index) = w.S[i].dot(w.f[i]);
    if (b.parent >= 0 && w.sub_massive[i]) w.f[b.parent] += w.f[i];
  }
}

/// The three inverse dynamics of the restriction dynamics in one pass (after worldKinematics):
///   Dqd  = D(q) qd                                  (inverse dynamics at q̇ = 0, q̈ = qd, no gravity),
///   bias = D(q) qdd + C(q, qd) qd without gravity   (eq 10's D ν' + C(q, ν) ν for qd = ν, qdd = ν'),
///   G    = G(q).
template <class S, class D1, class D2, class D3, class D4, class D5>
void worldRestrictionTerms(const Model& m, Data<S>& d, const Eigen::MatrixBase<D1>& qd,
                           const Eigen::MatrixBase<D2>& qdd, const Eigen::MatrixBase<D3>& Dqd_out,
                           const Eigen::MatrixBase<D4>& bias_out, const Eigen::MatrixBase<D5>& G_out) {
  auto& Dqd = const_cast<Eigen::MatrixBase<D3>&>(Dqd_out);
  auto& bias = const_cast<Eigen::MatrixBase<D4>&>(bias_out);
  auto& G = const_cast<Eigen::MatrixBase<D5>&>(G_out);
  if (d.world.planar) return world::planar::restrictionTerms(m, d, qd, qdd, Dqd, bias, G);
  WorldWorkspace<S>& w = d.world;
  const int nb = int(m.bodies.size());
  const Vec3<S> a0 = -m.gravity.cast<S>();
  for (int i = 0; i < nb; ++i) {
    const Body& b = m.bodies[i];
    const int k = b.joint.q_index;
    const Vec6<S> vJ = w.S[i] * qd(k);
    if (b.parent < 0) {
      w.v[i] = vJ;
      w.a[i] = w.S[i] * qdd(k);
    } else {
      w.v[i] = w.v[b.parent] + vJ;
      w.a[i] = w.a[b.parent] + w.S[i] * qdd(k) + world::crossM<S>(w.v[i], vJ);
    }
    if (w.massive[i]) {
      const Vec6<S> Iv = world::inertiaTimes<S>(b.mass, w.h[i], w.I[i], w.v[i]);
      w.f[i] = world::inertiaTimes<S>(b.mass, w.h[i], w.I[i], w.a[i]) + world::crossF<S>(w.v[i], Iv);
      w.f3[i] = Iv;  // D qd: the inertia times the acceleration field qd (= the velocity field)
      w.f2[i].template head<3>() = w.h[i].cross(a0);
      w.f2[i].template tail<3>() = b.mass * a0;
    } else {
      w.f[i].setZero();
      w.f2[i].setZero();
      w.f3[i].setZero();
    }
  }
  for (int i = nb - 1; i >= 0; --i) {
    const Body& b = m.bodies[i];
    const int k = b.joint.q_index;
    Dqd(k) = w.S[i].dot(w.f3[i]);
    bias(k) = w.S[i].dot(w.f[i]);
    G(k) = w.S[i].dot(w.f2[i]);
    if (b.parent >= 0 && w.sub_massive[i]) {
      w.f[b.parent] += w.f[i];
      w.f2[b.parent] += w.f2[i];
      w.f3[b.parent] += w.f3[i];
    }
  }
}

/// Input matrix B(q) of eq 8 into d.B (after worldKinematics), as inputMatrix.
template <class S>
const MatX<S>& worldInputMatrix(const Model& m, Data<S>& d) {
  const WorldWorkspace<S>& w = d.world;
  d.B.setZero();
  const int na = int(m.actuators.size());
  for (int k = 0; k < na; ++k) d.B(m.actuators[k].q_index, k) = S(1);
  if (w.planar) {
    world::planar::inputMatrix(m, d);
    return d.B;
  }
  for (std::size_t t = 0; t < m.thrusters.size(); ++t) {
    const Thruster& th = m.thrusters[t];
    const int bi = th.at.body;
    const Vec3<S> x = d.R[bi] * th.at.point.cast<S>() + d.p[bi] - w.o;
    const Vec3<S> dir = d.R[bi] * th.direction.cast<S>();
    const Vec3<S> n = x.cross(dir);  // moment of a unit thrust about o
    const int col = na + int(t);
    for (int j = bi; j >= 0; j = m.bodies[j].parent)
      d.B(m.bodies[j].joint.q_index, col) = w.S[j].template head<3>().dot(n) + w.S[j].template tail<3>().dot(dir);
  }
  return d.B;
}

}  // namespace primer
