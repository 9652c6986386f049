#pragma once
// World-frame kinematics for the world-coordinates recursions (world_dynamics.hpp): body poses and,
// about the stance contact o, the motion subspaces and inertias in world axes; planar models run
// it with 2x2 rotations (world::planar), which also gives a thruster's unit planar force.
#include "primer/model/kinematics.hpp"

namespace primer {

namespace world {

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

}  // namespace primer
