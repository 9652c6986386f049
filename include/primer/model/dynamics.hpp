#pragma once
// Rigid-body dynamics of the stance model, eq 1 (eq:full-model): D(q) q̈ + H(q, q̇) = B(q) u.
// D by the composite-rigid-body algorithm, H by recursive Newton-Euler, both O(bodies) and
// templated on Scalar (double or AutoDiff; the Christoffel symbols are in christoffel.hpp).
#include <Eigen/Dense>

#include "primer/model/kinematics.hpp"

namespace primer {

/// Inverse dynamics: d.tau = D(q) qdd + C(q, qd) qd + gravity_scale * G(q).
template <class S, class D1, class D2, class D3>
const VecX<S>& rnea(const Model& m, Data<S>& d, const Eigen::MatrixBase<D1>& q,
                    const Eigen::MatrixBase<D2>& qd, const Eigen::MatrixBase<D3>& qdd,
                    double gravity_scale = 1.0) {
  detail::checkSize<S>(m, qdd, "qdd");
  forwardKinematics(m, d, q);
  forwardVelocities(m, d, qd);
  Vec6<S> a0 = Vec6<S>::Zero();
  a0.template tail<3>() = -(gravity_scale * m.gravity).cast<S>();  // gravity as base acceleration
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    const Body& b = m.bodies[i];
    const int k = b.joint.q_index;
    const Vec6<S> Si = b.S.cast<S>();
    const Vec6<S> ap = b.parent < 0 ? Vec6<S>(d.X[i] * a0) : Vec6<S>(d.X[i] * d.a[b.parent]);
    d.a[i] = ap + Si * qdd(k) + crossMotion<S>(d.v[i], Si * qd(k));
    const Mat6<S> I = spatialInertia(b).cast<S>();
    d.f[i] = I * d.a[i] + crossForce<S>(d.v[i], Vec6<S>(I * d.v[i]));
  }
  for (int i = int(m.bodies.size()) - 1; i >= 0; --i) {
    const Body& b = m.bodies[i];
    d.tau(b.joint.q_index) = b.S.cast<S>().dot(d.f[i]);
    if (b.parent >= 0) d.f[b.parent] += d.X[i].transpose() * d.f[i];
  }
  return d.tau;
}

/// Mass matrix D(q) (eq 1 (eq:full-model)) into d.D, by the composite-rigid-body algorithm.
template <class S, class Derived>
const MatX<S>& massMatrix(const Model& m, Data<S>& d, const Eigen::MatrixBase<Derived>& q) {
  forwardKinematics(m, d, q);
  const int nb = int(m.bodies.size());
  for (int i = 0; i < nb; ++i) d.Ic[i] = spatialInertia(m.bodies[i]).cast<S>();
  for (int i = nb - 1; i >= 0; --i) {
    const int p = m.bodies[i].parent;
    if (p >= 0) d.Ic[p] += d.X[i].transpose() * d.Ic[i] * d.X[i];
  }
  for (int i = 0; i < nb; ++i) {
    Vec6<S> F = d.Ic[i] * m.bodies[i].S.cast<S>();
    const int qi = m.bodies[i].joint.q_index;
    d.D(qi, qi) = m.bodies[i].S.cast<S>().dot(F);
    for (int j = i; m.bodies[j].parent >= 0;) {
      F = d.X[j].transpose() * F;
      j = m.bodies[j].parent;
      const int qj = m.bodies[j].joint.q_index;
      d.D(qi, qj) = F.dot(m.bodies[j].S.cast<S>());
      d.D(qj, qi) = d.D(qi, qj);
    }
  }
  return d.D;
}

/// H(q, qd) = C(q, qd) qd + G(q) of eq 1 (eq:full-model) into d.H.
template <class S, class D1, class D2>
const VecX<S>& nonlinearEffects(const Model& m, Data<S>& d, const Eigen::MatrixBase<D1>& q,
                                const Eigen::MatrixBase<D2>& qd) {
  rnea(m, d, q, qd, VecX<S>::Zero(m.nq));
  d.H = d.tau;
  return d.H;
}

/// Gravity vector G(q) into d.G.
template <class S, class D1>
const VecX<S>& gravityVector(const Model& m, Data<S>& d, const Eigen::MatrixBase<D1>& q) {
  rnea(m, d, q, VecX<S>::Zero(m.nq), VecX<S>::Zero(m.nq));  // expressions: no allocation
  d.G = d.tau;
  return d.G;
}

/// Input matrix B(q) of eq 9 (eq:ctrl-matrix) for u = [u_act; u_thrust] into d.B: unit columns for joint
/// actuators, (∂p_thrust/∂q)ᵀ · direction for thrusters. The contact block (selector of p_1)
/// is implicit: F enters the p_1 rows of eq 1 (eq:full-model) directly.
template <class S, class Derived>
const MatX<S>& inputMatrix(const Model& m, Data<S>& d, const Eigen::MatrixBase<Derived>& q) {
  forwardKinematics(m, d, q);
  d.B.setZero();
  const int na = int(m.actuators.size());
  for (int k = 0; k < na; ++k) d.B(m.actuators[k].q_index, k) = S(1);
  for (std::size_t t = 0; t < m.thrusters.size(); ++t) {
    const Thruster& th = m.thrusters[t];
    pointJacobian(m, d, th.at, d.J);
    const Vec3<S> dir = d.R[th.at.body] * th.direction.cast<S>();
    d.B.col(na + int(t)).noalias() = d.J.transpose() * dir;
  }
  return d.B;
}

template <class S, class D1, class D2>
S kineticEnergy(const Model& m, Data<S>& d, const Eigen::MatrixBase<D1>& q,
                const Eigen::MatrixBase<D2>& qd) {
  forwardKinematics(m, d, q);
  forwardVelocities(m, d, qd);
  S T(0);
  for (std::size_t i = 0; i < m.bodies.size(); ++i)
    T += S(0.5) * d.v[i].dot(spatialInertia(m.bodies[i]).cast<S>() * d.v[i]);
  return T;
}

template <class S, class D1>
S potentialEnergy(const Model& m, Data<S>& d, const Eigen::MatrixBase<D1>& q) {
  forwardKinematics(m, d, q);
  return -S(m.totalMass()) * m.gravity.cast<S>().dot(centerOfMass(m, d));
}

/// Total angular momentum about a world point, in world coordinates.
template <class S, class D1, class D2>
Vec3<S> angularMomentum(const Model& m, Data<S>& d, const Eigen::MatrixBase<D1>& q,
                        const Eigen::MatrixBase<D2>& qd, const Vec3<S>& about) {
  forwardKinematics(m, d, q);
  forwardVelocities(m, d, qd);
  Vec3<S> L = Vec3<S>::Zero();
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    const Vec6<S> h = spatialInertia(m.bodies[i]).cast<S>() * d.v[i];  // about body origin
    const Vec3<S> f = d.R[i] * h.template tail<3>();
    L += d.R[i] * h.template head<3>() + (d.p[i] - about).cross(f);
  }
  return L;
}

}  // namespace primer
