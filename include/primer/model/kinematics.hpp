#pragma once
// Forward kinematics, point positions, Jacobians, J̇q̇ and the centre of mass.
#include "primer/model/data.hpp"

namespace primer {

namespace detail {
template <class S, class Derived>
void checkSize(const Model& m, const Eigen::MatrixBase<Derived>& x, const char* what) {
  if (x.size() != m.nq)
    throw InputError(std::string(what) + " has size " + std::to_string(x.size()) + ", model " +
                     m.source + " has nq = " + std::to_string(m.nq));
}
}  // namespace detail

/// Body poses for configuration q: fills E, r, X (parent-relative) and R, p (world).
template <class S, class Derived>
void forwardKinematics(const Model& m, Data<S>& d, const Eigen::MatrixBase<Derived>& q) {
  detail::checkSize<S>(m, q, "q");
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    const Body& b = m.bodies[i];
    const Joint& j = b.joint;
    const S qi = q(j.q_index);
    // X_parent_body = pre * M(q) * post as (R_pb, p_pb).
    Mat3<S> Rm;
    Vec3<S> pm;
    if (j.type == JointType::Revolute) {
      Rm = axisRotation<S>(j.axis, qi);
      pm.setZero();
    } else {
      Rm.setIdentity();
      pm = j.axis.cast<S>() * qi;
    }
    const Mat3<S> Rpre = j.pre.R.cast<S>();
    const Mat3<S> Rpb = Rpre * Rm * j.post.R.cast<S>();
    const Vec3<S> ppb = Rpre * (Rm * j.post.p.cast<S>() + pm) + j.pre.p.cast<S>();
    d.E[i] = Rpb.transpose();
    d.r[i] = ppb;
    d.X[i] = motionTransform<S>(d.E[i], d.r[i]);
    if (b.parent < 0) {
      d.R[i] = Rpb;
      d.p[i] = ppb;
    } else {
      d.R[i] = d.R[b.parent] * Rpb;
      d.p[i] = d.R[b.parent] * ppb + d.p[b.parent];
    }
  }
}

/// World position of a body point (after forwardKinematics).
template <class S>
Vec3<S> pointPosition(const Data<S>& d, const BodyPoint& pt) {
  return d.R[pt.body] * pt.point.cast<S>() + d.p[pt.body];
}

/// World-frame 3 x nq Jacobian of a body point (after forwardKinematics), written into J.
template <class S, class Derived>
void pointJacobian(const Model& m, const Data<S>& d, const BodyPoint& pt,
                   const Eigen::MatrixBase<Derived>& J_out) {
  auto& J = const_cast<Eigen::MatrixBase<Derived>&>(J_out);
  J.setZero();
  const Vec3<S> x = pointPosition(d, pt);
  for (int i = pt.body; i >= 0; i = m.bodies[i].parent) {
    const Eigen::Matrix<double, 6, 1>& Si = m.bodies[i].S;
    const Vec3<S> w = d.R[i] * Si.head<3>().cast<S>();
    J.col(m.bodies[i].joint.q_index) = d.R[i] * Si.tail<3>().cast<S>() + w.cross(x - d.p[i]);
  }
}

/// Body spatial velocities (body frame) for (q, qd); requires forwardKinematics(q) first.
template <class S, class Derived>
void forwardVelocities(const Model& m, Data<S>& d, const Eigen::MatrixBase<Derived>& qd) {
  detail::checkSize<S>(m, qd, "qd");
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    const Body& b = m.bodies[i];
    const Vec6<S> vJ = b.S.cast<S>() * qd(b.joint.q_index);
    d.v[i] = b.parent < 0 ? vJ : Vec6<S>(d.X[i] * d.v[b.parent] + vJ);
  }
}

/// World velocity of a body point (after forwardKinematics and forwardVelocities).
template <class S>
Vec3<S> pointVelocity(const Data<S>& d, const BodyPoint& pt) {
  const Vec6<S>& v = d.v[pt.body];
  const Vec3<S> c = pt.point.cast<S>();
  return d.R[pt.body] * (v.template tail<3>() + v.template head<3>().cross(c));
}

/// The bodies' velocities and velocity-product accelerations (the spatial accelerations when
/// q̈ = 0, without gravity) into d.v and d.a; after forwardKinematics(q).
template <class S, class Derived>
void biasAccelerations(const Model& m, Data<S>& d, const Eigen::MatrixBase<Derived>& qd) {
  forwardVelocities(m, d, qd);
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    const Body& b = m.bodies[i];
    const Vec6<S> vJ = b.S.cast<S>() * qd(b.joint.q_index);
    const Vec6<S> c = crossMotion<S>(d.v[i], vJ);
    d.a[i] = b.parent < 0 ? c : Vec6<S>(d.X[i] * d.a[b.parent] + c);
  }
}

/// J̇q̇ of a body point in world coordinates from d.v and d.a (after biasAccelerations).
template <class S>
Vec3<S> pointBias(const Data<S>& d, const BodyPoint& pt) {
  const Vec6<S>& v = d.v[pt.body];
  const Vec6<S>& a = d.a[pt.body];
  const Vec3<S> x = pt.point.cast<S>();
  const Vec3<S> w = v.template head<3>();
  const Vec3<S> vo = v.template tail<3>();
  const Vec3<S> acc = a.template tail<3>() + a.template head<3>().cross(x) + w.cross(vo + w.cross(x));
  return d.R[pt.body] * acc;
}

/// J̇(q, qd) qd of a body point in world coordinates: its acceleration when q̈ = 0, no gravity.
template <class S, class Derived>
Vec3<S> pointAccelerationBias(const Model& m, Data<S>& d, const Eigen::MatrixBase<Derived>& qd,
                              const BodyPoint& pt) {
  biasAccelerations(m, d, qd);
  return pointBias(d, pt);
}

/// World-frame 3 x nq rotational Jacobian of a body, ω = J q̇ (after forwardKinematics).
template <class S, class Derived>
void angularJacobian(const Model& m, const Data<S>& d, int body, const Eigen::MatrixBase<Derived>& J_out) {
  auto& J = const_cast<Eigen::MatrixBase<Derived>&>(J_out);
  J.setZero();
  for (int i = body; i >= 0; i = m.bodies[i].parent)
    J.col(m.bodies[i].joint.q_index) = d.R[i] * m.bodies[i].S.template head<3>().template cast<S>();
}

/// Centre of mass in world coordinates (after forwardKinematics).
template <class S>
Vec3<S> centerOfMass(const Model& m, const Data<S>& d) {
  Vec3<S> c = Vec3<S>::Zero();
  for (std::size_t i = 0; i < m.bodies.size(); ++i)
    c += m.bodies[i].mass * (d.R[i] * m.bodies[i].com.cast<S>() + d.p[i]);
  return c / S(m.totalMass());
}

/// The centre of mass's 3 x nq Jacobian into J (after forwardKinematics), one pass from the
/// leaves: column k is the mass-weighted velocity of the bodies joint k carries,
/// (axis' linear part) m_sub + ω_k × (m_sub c_sub − m_sub p_k), divided by the total mass.
template <class S, class Derived>
void comJacobian(const Model& m, Data<S>& d, const Eigen::MatrixBase<Derived>& J_out) {
  auto& J = const_cast<Eigen::MatrixBase<Derived>&>(J_out);
  J.setZero();
  const std::size_t nb = m.bodies.size();
  // d.f as scratch: per body, [m_sub c_sub (world); m_sub] of the subtree it roots.
  for (std::size_t i = 0; i < nb; ++i) {
    const Body& b = m.bodies[i];
    d.f[i].template head<3>() = b.mass * (d.R[i] * b.com.cast<S>() + d.p[i]);
    d.f[i](3) = S(b.mass);
  }
  for (std::size_t i = nb; i-- > 0;) {
    const Body& b = m.bodies[i];
    if (b.parent >= 0) d.f[std::size_t(b.parent)].template head<4>() += d.f[i].template head<4>();
    const Vec3<S> w = d.R[i] * b.S.template head<3>().template cast<S>();
    const Vec3<S> v = d.R[i] * b.S.template tail<3>().template cast<S>();
    const Vec3<S> mc = d.f[i].template head<3>();
    J.col(b.joint.q_index) += v * d.f[i](3) + w.cross(mc - d.f[i](3) * d.p[i]);
  }
  J /= S(m.totalMass());
}

/// J̇q̇ of the centre of mass (after biasAccelerations).
template <class S>
Vec3<S> comBias(const Model& m, const Data<S>& d) {
  Vec3<S> a = Vec3<S>::Zero();
  for (std::size_t i = 0; i < m.bodies.size(); ++i)
    a += m.bodies[i].mass * pointBias(d, BodyPoint{int(i), m.bodies[i].com});
  return a / S(m.totalMass());
}

}  // namespace primer
