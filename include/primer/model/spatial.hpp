#pragma once
// Minimal spatial (6D) algebra in Featherstone's convention: motion vectors are [angular; linear],
// force vectors are [moment; force], all expressed in a body frame. Templated on Scalar so that
// the same code runs with double and Eigen::AutoDiffScalar.
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "primer/model/config.hpp"

namespace primer {

template <class S> using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S> using Mat3 = Eigen::Matrix<S, 3, 3>;
template <class S> using Vec6 = Eigen::Matrix<S, 6, 1>;
template <class S> using Mat6 = Eigen::Matrix<S, 6, 6>;
template <class S> using VecX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <class S> using MatX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;

/// Rigid transform mapping child coordinates to parent coordinates: x_parent = R x_child + p.
struct Transform {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  PRIMER_INLINE Transform operator*(const Transform& o) const;
  PRIMER_INLINE Transform inverse() const;
  PRIMER_INLINE Eigen::Vector3d apply(const Eigen::Vector3d& x) const;
};

template <class S>
Mat3<S> skew(const Vec3<S>& v) {
  Mat3<S> m;
  m << S(0), -v.z(), v.y(), v.z(), S(0), -v.x(), -v.y(), v.x(), S(0);
  return m;
}

/// Rotation by angle q about unit axis a (Rodrigues).
template <class S>
Mat3<S> axisRotation(const Eigen::Vector3d& a, const S& q) {
  using std::cos;
  using std::sin;
  const Mat3<S> K = skew<S>(a.cast<S>());
  return Mat3<S>::Identity() + sin(q) * K + (S(1) - cos(q)) * (K * K);
}

/// Motion cross product v x m.
template <class S>
Vec6<S> crossMotion(const Vec6<S>& v, const Vec6<S>& m) {
  Vec6<S> out;
  const Vec3<S> w = v.template head<3>(), u = v.template tail<3>();
  out.template head<3>() = w.cross(m.template head<3>());
  out.template tail<3>() = w.cross(m.template tail<3>()) + u.cross(m.template head<3>());
  return out;
}

/// Force cross product v x* f.
template <class S>
Vec6<S> crossForce(const Vec6<S>& v, const Vec6<S>& f) {
  Vec6<S> out;
  const Vec3<S> w = v.template head<3>(), u = v.template tail<3>();
  out.template head<3>() = w.cross(f.template head<3>()) + u.cross(f.template tail<3>());
  out.template tail<3>() = w.cross(f.template tail<3>());
  return out;
}

/// Spatial transform (6x6) of motion vectors from parent to child coordinates, given the child's
/// orientation E (parent->child rotation) and the child origin r in parent coordinates.
template <class S>
Mat6<S> motionTransform(const Mat3<S>& E, const Vec3<S>& r) {
  Mat6<S> X;
  X.template topLeftCorner<3, 3>() = E;
  X.template topRightCorner<3, 3>().setZero();
  X.template bottomLeftCorner<3, 3>() = -E * skew<S>(r);
  X.template bottomRightCorner<3, 3>() = E;
  return X;
}

/// Spatial inertia about a body frame's origin from mass, COM and rotational inertia about the COM.
PRIMER_INLINE Eigen::Matrix<double, 6, 6> spatialInertia(double m, const Eigen::Vector3d& c,
                                                         const Eigen::Matrix3d& Ic);

#if PRIMER_DEFINITIONS

PRIMER_INLINE Transform Transform::operator*(const Transform& o) const { return {R * o.R, R * o.p + p}; }
PRIMER_INLINE Transform Transform::inverse() const { return {R.transpose(), -(R.transpose() * p)}; }
PRIMER_INLINE Eigen::Vector3d Transform::apply(const Eigen::Vector3d& x) const { return R * x + p; }

PRIMER_INLINE Eigen::Matrix<double, 6, 6> spatialInertia(double m, const Eigen::Vector3d& c,
                                                         const Eigen::Matrix3d& Ic) {
  Eigen::Matrix<double, 6, 6> I;
  const Eigen::Matrix3d C = skew<double>(c);
  I.topLeftCorner<3, 3>() = Ic + m * C * C.transpose();
  I.topRightCorner<3, 3>() = m * C;
  I.bottomLeftCorner<3, 3>() = m * C.transpose();
  I.bottomRightCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  return I;
}

#endif  // PRIMER_DEFINITIONS

/// Z-Y-X angles (roll φ, pitch θ, yaw ψ) of R = Rz(ψ) Ry(θ) Rx(φ).
inline Eigen::Vector3d zyxAngles(const Eigen::Matrix3d& R) {
  return Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
                         std::atan2(R(1, 0), R(0, 0)));
}

/// E with ω = E (φ̇, θ̇, ψ̇) for the world-frame angular velocity of R = Rz(ψ) Ry(θ) Rx(φ):
/// ω = ψ̇ e_z + θ̇ Rz e_y + φ̇ Rz Ry e_x, so E = [Rz Ry e_x, Rz e_y, e_z].
inline Eigen::Matrix3d zyxRateMatrix(const Eigen::Vector3d& angles) {
  const double ct = std::cos(angles(1)), st = std::sin(angles(1)), cs = std::cos(angles(2)), ss = std::sin(angles(2));
  Eigen::Matrix3d E;
  E << cs * ct, -ss, 0, ss * ct, cs, 0, -st, 0, 1;
  return E;
}

}  // namespace primer
