#pragma once
// The algebra of the world-coordinates recursions (world_dynamics.hpp): spatial inertia times a
// motion, the motion and force cross products and gravity as a base acceleration, for spatial
// 6-vectors and for the planar 3-vectors of a planar model.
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

}  // namespace world

}  // namespace primer
