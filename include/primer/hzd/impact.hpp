#pragma once
// Rigid impact map and leg relabelling for planar and point-foot spatial bipeds, and the
// touchdown map of the VLIP.
//
// Impact (Westervelt et al. 2007, ch. 3; Hurmuzlu-Marghitu): over the full coordinates q (p_1 is
// a coordinate, so this is the "extended" model), the swing foot hits the ground inelastically
// and without slip while the old stance foot lifts off; the loop closures (model.hpp) hold with
// their own impulses Λ:
//   D(q) (q̇⁺ − q̇⁻) = J_2ᵀ F_imp + J_lᵀ Λ,   J_2 q̇⁺ = 0,   J_l q̇⁺ = 0,
// solved as one linear system. Then the legs are relabelled so the new stance leg occupies the
// stance slots of the same model; a spatial biped's in the world mirrored y -> −y, so that every
// step looks like the first (the left leg's coordinates hold the new stance leg).
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "primer/model/cholesky.hpp"
#include "primer/model/config.hpp"
#include "primer/model/dynamics.hpp"
#include "primer/model/loop_closure.hpp"
#include "primer/model/world_dynamics.hpp"

namespace primer {

/// How to swap the legs at impact: the swing contact point, pairs of coordinates that trade
/// values (left/right joints of a symmetric robot) and coordinates that change sign (a relative
/// angle between the legs, as in a compass biped: hip⁺ = −hip⁻; in a spatial biped, mirrored, the
/// joints about x or z and slides along y: roll and yaw). Planar models and point-foot spatial
/// ones (StanceOptions::point_foot).
struct Relabeling {
  BodyPoint swing;        ///< the swing foot contact point
  std::vector<int> perm;  ///< q_new(i) = sign[i] q_old(perm[i]) for joint coordinates
  std::vector<double> sign;  ///< ±1 (identity elsewhere: perm[i] = i, sign[i] = 1)

  /// Builds the relabelling from coordinate-name pairs, negated coordinate names and the swing
  /// contact link/point. Throws ModelError if it would not be an involution (relabelling twice is
  /// the identity) or touches p_1 or q_n, which the impact sets from the new stance foot.
  PRIMER_INLINE static Relabeling make(const Model& m, const std::vector<std::pair<std::string, std::string>>& swaps,
                                       const std::vector<std::string>& negated, const std::string& swing_link,
                                       const Eigen::Vector3d& swing_point);
};

/// Result of an impact: post-impact velocity (old labels) and the impulsive GRF on the new
/// stance foot (world [x, z] planar, [x, y, z] spatial, N·s).
struct ImpactResult {
  Eigen::VectorXd dq_plus;
  Eigen::VectorXd impulse;
  Eigen::VectorXd loop_impulse;  ///< the loop closures' impulses Λ (nl; the sign of their forces λ)
  Status status = Status::Ok;
  /// |F_t| / F_n of the impulse; the impact is admissible when F_n > 0 and this is ≤ μ.
  double frictionRatio() const { return std::abs(impulse(0)) / impulse(impulse.size() - 1); }
};

/// Rigid impact at the swing foot (planar: [x, z] components of the contact), the loops held.
PRIMER_INLINE ImpactResult impactMap(const Model& m, Data<double>& d, const Relabeling& rl,
                                     const Eigen::VectorXd& q, const Eigen::VectorXd& dq_minus);

/// Workspace of impactImpulse (one per thread): sized for the model, reused without allocation.
struct ImpactImpulseData {
  Eigen::MatrixXd L;       ///< D, then its Cholesky factor (nq × nq)
  Eigen::MatrixXd DiJt;    ///< D⁻¹ J_2ᵀ over the contact rows (nq × nc)
  Eigen::MatrixXd Lambda;  ///< J_2 D⁻¹ J_2ᵀ, then its Cholesky factor (nc × nc)
  Eigen::VectorXd impulse; ///< F_imp, world [x, z] (planar) or [x, y, z] (spatial), N s
  PRIMER_INLINE explicit ImpactImpulseData(const Model& m);
};

/// The impulse of the rigid impact above alone, without allocation: eliminating q̇⁺ gives
///   F_imp = −(J_2 D⁻¹ J_2ᵀ)⁻¹ J_2 q̇⁻,
/// linear in q̇⁻. Into w.impulse; SingularMassMatrix when D or J_2 D⁻¹ J_2ᵀ is not positive definite.
/// A model with loop closures is InvalidArgument (their impulses are not eliminated here: use
/// impactMap).
PRIMER_INLINE Status impactImpulse(const Model& m, Data<double>& d, const BodyPoint& swing, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& dq_minus, ImpactImpulseData& w);

/// Swaps the legs: the swing foot becomes the stance foot at p_1, q_n becomes the pitch of the
/// new stance link (a point-foot spatial biped: its stance rotations become the new stance link's
/// Z-Y-X angles), joint coordinates are permuted and negated. A spatial biped is relabelled in
/// the world mirrored y -> −y: positions and velocities M x (M = diag(1, −1, 1)), rotations
/// M R M, angular velocities −M ω. Relabelling twice is the identity.
PRIMER_INLINE void relabel(const Model& m, Data<double>& d, const Relabeling& rl, const Eigen::VectorXd& q,
                           const Eigen::VectorXd& dq, Eigen::VectorXd& q_new, Eigen::VectorXd& dq_new);

/// A point-foot spatial model's stance coordinates from its stance foot: p_1 and ṗ_1 the contact
/// point's position and velocity, the stance rotations the Z-Y-X angles of the foot link's world
/// rotation R = Rz(yaw) Ry(pitch) Rx(roll) and their rates E⁻¹ ω (ω world); other entries unchanged.
PRIMER_INLINE void setPointFootStance(const Model& m, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                                      const Eigen::Matrix3d& R, const Eigen::Vector3d& w, Eigen::VectorXd& q,
                                      Eigen::VectorXd& dq);

/// VLIP touchdown: the massless leg is placed at a new foot point; the point mass keeps its
/// position and velocity (a massless leg carries no momentum), so the new (θ, L, φ) and their
/// rates follow from spherical coordinates of the mass about the new foot. Coordinates are the
/// shipped VLIP's q = [pendulum θ, leg L, p1_x, p1_y, p1_z, heading φ].
PRIMER_INLINE void vlipTouchdown(const Model& m, Data<double>& d, const Eigen::VectorXd& q,
                                 const Eigen::VectorXd& dq, const Eigen::Vector3d& new_foot,
                                 Eigen::VectorXd& q_new, Eigen::VectorXd& dq_new);

/// VLIP touchdown for alternating feet, expressed in the mirrored stance frame so that every step
/// looks like the first: the new foot is placed on the ground at the mirror image of the mass's
/// horizontal offset (relative position (x, y) -> (−x, −y)), then the world is reflected y -> −y.
/// The mass's position and velocity are continuous (massless leg); in the new frame the foot is
/// at the origin, φ -> π − φ, θ and L are unchanged, and the velocity is reflected.
PRIMER_INLINE void vlipMirroredTouchdown(const Model& m, Data<double>& d, const Eigen::VectorXd& q,
                                         const Eigen::VectorXd& dq, Eigen::VectorXd& q_new,
                                         Eigen::VectorXd& dq_new);

namespace detail {
/// VLIP coordinates (θ, L, φ) and rates of a mass at `rel` from the foot with velocity v:
/// v = e_r L̇ + e_θ L θ̇ + e_φ L sinθ φ̇. Other coordinates keep q's values, rates of p_1 are zero.
PRIMER_INLINE void vlipFromMass(const Model& m, const Eigen::Vector3d& rel, const Eigen::Vector3d& v,
                                Eigen::VectorXd& q, Eigen::VectorXd& dq);
}  // namespace detail

#if PRIMER_DEFINITIONS

PRIMER_INLINE Relabeling Relabeling::make(const Model& m, const std::vector<std::pair<std::string, std::string>>& swaps,
                                          const std::vector<std::string>& negated, const std::string& swing_link,
                                          const Eigen::Vector3d& swing_point) {
  if (m.stance != StanceKind::Planar && !m.point_foot)
    throw ModelError(m.source + ": leg relabelling is defined for planar models and point-foot spatial ones "
                     "(StanceOptions::point_foot); the VLIP's touchdown is vlipMirroredTouchdown");
  Relabeling r;
  r.swing = m.point(swing_link, swing_point);
  r.perm.resize(m.nq);
  r.sign.assign(m.nq, 1.0);
  for (int i = 0; i < m.nq; ++i) r.perm[i] = i;
  auto joint = [&](const std::string& name, const char* what) {
    const int i = m.coordinate(name);
    const bool stance_turn = m.point_foot && (name == "stance_yaw" || name == "stance_roll");
    if (i == m.qn || stance_turn || std::find(m.p1.begin(), m.p1.end(), i) != m.p1.end())
      throw ModelError(m.source + ": relabelling: '" + name + "' cannot be " + what +
                       " (p_1, q_n and the stance rotations follow from the new stance foot)");
    return i;
  };
  for (const auto& [a, b] : swaps) {
    const int ia = joint(a, "swapped"), ib = joint(b, "swapped");
    if (ia == ib || r.perm[ia] != ia || r.perm[ib] != ib)
      throw ModelError(m.source + ": relabelling: swap '" + a + " " + b +
                       "' must pair two coordinates that no other swap uses");
    r.perm[ia] = ib;
    r.perm[ib] = ia;
  }
  for (const auto& n : negated) r.sign[joint(n, "negated")] = -1.0;
  for (int i = 0; i < m.nq; ++i)
    if (r.sign[i] != r.sign[r.perm[i]])
      throw ModelError(m.source + ": relabelling: '" + m.coordinate_names[i] + "' is swapped with '" +
                       m.coordinate_names[r.perm[i]] + "'; negate both or neither");
  return r;
}

PRIMER_INLINE ImpactResult impactMap(const Model& m, Data<double>& d, const Relabeling& rl,
                                     const Eigen::VectorXd& q, const Eigen::VectorXd& dq_minus) {
  ImpactResult res;
  if (!q.allFinite() || !dq_minus.allFinite()) {
    res.status = Status::NonFiniteInput;
    return res;
  }
  massMatrix(m, d, q);
  pointJacobian(m, d, rl.swing, d.J);
  loopResidual(m, d);
  const int nq = m.nq, nl = m.nl();
  std::vector<int> rows;  // contact directions: planar x and z
  rows = m.stance == StanceKind::Planar ? std::vector<int>{0, 2} : std::vector<int>{0, 1, 2};
  const int nc = int(rows.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(nq + nc + nl, nq + nc + nl);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(nq + nc + nl);
  A.topLeftCorner(nq, nq) = d.D;
  for (int c = 0; c < nc; ++c) {
    A.block(0, nq + c, nq, 1) = -d.J.row(rows[c]).transpose();
    A.block(nq + c, 0, 1, nq) = d.J.row(rows[c]);
  }
  for (int r = 0; r < nl; ++r) {
    A.block(0, nq + nc + r, nq, 1) = -d.loop.J.row(r).transpose();
    A.block(nq + nc + r, 0, 1, nq) = d.loop.J.row(r);
  }
  b.head(nq) = d.D * dq_minus;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  if (!lu.isInvertible()) {
    res.status = Status::SingularMassMatrix;
    return res;
  }
  const Eigen::VectorXd x = lu.solve(b);
  res.dq_plus = x.head(nq);
  res.impulse = x.segment(nq, nc);
  res.loop_impulse = x.tail(nl);
  return res;
}

PRIMER_INLINE ImpactImpulseData::ImpactImpulseData(const Model& m)
    : L(m.nq, m.nq), DiJt(m.nq, m.nc()), Lambda(m.nc(), m.nc()), impulse(m.nc()) {}

PRIMER_INLINE Status impactImpulse(const Model& m, Data<double>& d, const BodyPoint& swing, const Eigen::VectorXd& q,
                                   const Eigen::VectorXd& dq_minus, ImpactImpulseData& w) {
  if (!q.allFinite() || !dq_minus.allFinite()) return Status::NonFiniteInput;
  if (!m.loops.empty()) return Status::InvalidArgument;
  worldKinematics(m, d, q);  // the stance dynamics' kinematics and mass matrix
  w.L = worldMassMatrix(m, d);
  pointJacobian(m, d, swing, d.J);
  if (!detail::choleskyInPlace(w.L)) return Status::SingularMassMatrix;
  const int nc = m.nc();
  for (int c = 0; c < nc; ++c)  // contact rows: planar x and z, spatial x, y and z
    w.DiJt.col(c) = d.J.row(nc == 2 ? 2 * c : c).transpose();
  for (int c = 0; c < nc; ++c) w.impulse(c) = -w.DiJt.col(c).dot(dq_minus);  // −J_2 q̇⁻
  detail::choleskySolveInPlace(w.L, w.DiJt);
  for (int r = 0; r < nc; ++r)
    for (int c = 0; c <= r; ++c) w.Lambda(r, c) = d.J.row(nc == 2 ? 2 * r : r).dot(w.DiJt.col(c));
  if (!detail::choleskyInPlace(w.Lambda)) return Status::SingularMassMatrix;
  detail::choleskySolveInPlace(w.Lambda, w.impulse);
  return Status::Ok;
}

PRIMER_INLINE void relabel(const Model& m, Data<double>& d, const Relabeling& rl, const Eigen::VectorXd& q,
                           const Eigen::VectorXd& dq, Eigen::VectorXd& q_new, Eigen::VectorXd& dq_new) {
  forwardKinematics(m, d, q);
  forwardVelocities(m, d, dq);
  const Eigen::Vector3d p2 = pointPosition(d, rl.swing);
  const Eigen::Vector3d v2 = pointVelocity(d, rl.swing);
  const Eigen::Matrix3d R2 = d.R[rl.swing.body];
  const Eigen::Vector3d w2 = R2 * d.v[rl.swing.body].head<3>();
  q_new.resize(m.nq);
  dq_new.resize(m.nq);
  for (int i = 0; i < m.nq; ++i) {
    q_new(i) = rl.sign[i] * q(rl.perm[i]);
    dq_new(i) = rl.sign[i] * dq(rl.perm[i]);
  }
  if (m.stance == StanceKind::Spatial) {
    // The mirrored world: the new stance link's pose and velocity seen in a mirror y -> −y.
    const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
    const Eigen::Matrix3d R = M * R2 * M;
    setPointFootStance(m, M * p2, M * v2, R, -(M * w2), q_new, dq_new);
    return;
  }
  q_new(m.p1[0]) = p2.x();
  q_new(m.p1[1]) = p2.z();
  dq_new(m.p1[0]) = v2.x();
  dq_new(m.p1[1]) = v2.z();
  // The stance body's world rotation is Rot_y(q_n); the new stance link is the old swing link.
  q_new(m.qn) = std::atan2(R2(0, 2), R2(0, 0));
  dq_new(m.qn) = w2.y();
}

PRIMER_INLINE void setPointFootStance(const Model& m, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                                      const Eigen::Matrix3d& R, const Eigen::Vector3d& w, Eigen::VectorXd& q,
                                      Eigen::VectorXd& dq) {
  for (int k = 0; k < 3; ++k) {
    q(m.p1[std::size_t(k)]) = p(k);
    dq(m.p1[std::size_t(k)]) = v(k);
  }
  const Eigen::Vector3d angles = zyxAngles(R), rates = zyxRateMatrix(angles).partialPivLu().solve(w);
  const int iy = m.coordinate("stance_yaw"), ir = m.coordinate("stance_roll");
  q(ir) = angles(0);
  q(m.qn) = angles(1);
  q(iy) = angles(2);
  dq(ir) = rates(0);
  dq(m.qn) = rates(1);
  dq(iy) = rates(2);
}

namespace detail {
PRIMER_INLINE void vlipFromMass(const Model& m, const Eigen::Vector3d& rel, const Eigen::Vector3d& v,
                                Eigen::VectorXd& q, Eigen::VectorXd& dq) {
  const int ith = m.coordinate("pendulum"), il = m.coordinate("leg"), iph = m.qn;
  const double L = rel.norm(), th = std::acos(std::clamp(rel.z() / L, -1.0, 1.0));
  const double ph = std::atan2(rel.y(), rel.x());
  q(ith) = th;
  q(il) = L;
  q(iph) = ph;
  const Eigen::Vector3d er = rel / L;
  const Eigen::Vector3d eth(std::cos(th) * std::cos(ph), std::cos(th) * std::sin(ph), -std::sin(th));
  const Eigen::Vector3d eph(-std::sin(ph), std::cos(ph), 0);
  dq = Eigen::VectorXd::Zero(m.nq);
  dq(il) = er.dot(v);
  dq(ith) = eth.dot(v) / L;
  dq(iph) = eph.dot(v) / (L * std::sin(th));
}
}  // namespace detail

PRIMER_INLINE void vlipTouchdown(const Model& m, Data<double>& d, const Eigen::VectorXd& q,
                                 const Eigen::VectorXd& dq, const Eigen::Vector3d& new_foot,
                                 Eigen::VectorXd& q_new, Eigen::VectorXd& dq_new) {
  const BodyPoint mass{m.frame("body").body, Eigen::Vector3d::Zero()};
  forwardKinematics(m, d, q);
  forwardVelocities(m, d, dq);
  q_new = q;
  for (int k = 0; k < 3; ++k) q_new(m.p1[k]) = new_foot(k);
  detail::vlipFromMass(m, pointPosition(d, mass) - new_foot, pointVelocity(d, mass), q_new, dq_new);
}

PRIMER_INLINE void vlipMirroredTouchdown(const Model& m, Data<double>& d, const Eigen::VectorXd& q,
                                         const Eigen::VectorXd& dq, Eigen::VectorXd& q_new,
                                         Eigen::VectorXd& dq_new) {
  const BodyPoint mass{m.frame("body").body, Eigen::Vector3d::Zero()};
  forwardKinematics(m, d, q);
  forwardVelocities(m, d, dq);
  const Eigen::Vector3d foot(q(m.p1[0]), q(m.p1[1]), q(m.p1[2]));
  const Eigen::Vector3d rel = pointPosition(d, mass) - foot;
  const Eigen::Vector3d v = pointVelocity(d, mass);
  q_new = q;
  for (int k = 0; k < 3; ++k) q_new(m.p1[k]) = 0.0;
  detail::vlipFromMass(m, Eigen::Vector3d(-rel.x(), rel.y(), rel.z()), Eigen::Vector3d(v.x(), -v.y(), v.z()),
                       q_new, dq_new);
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
