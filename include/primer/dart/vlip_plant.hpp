#pragma once
// The paper's 3D VLIP template in DART with two light legs (issue 37). DART cannot step the VLIP's
// URDF (its massless leg makes the free skeleton singular, docs/dart.md), so this plant is built
// with DART's API: the body's point mass on a free joint and two legs, each a hip with two
// rotations at the body's centre, a light thigh, a prismatic length and a light foot carrying the
// foot sphere. The controller stays the template's (massless leg); the legs' mass and the swing
// leg's servo are model error it does not know.
//
// Mass properties (DartVlipOptions): the body has the primer model's mass of its "body" link and
// the rotational inertia of a uniform sphere of body_radius (0.1 m: 2/5 m r², 0.0188 kg m² for
// 4.7 kg); each leg with its foot has leg_mass_fraction of it (2 %): thigh_share (3/4) in the
// thigh, its centre of mass thigh_com (0.1 m) below the hip, the rest at the foot; each leg link
// turns with the inertia of a uniform 2 cm sphere of its mass (small, positive for DART). Nothing
// holds the body's orientation (the stance hip is passive), so the swing leg's reaction turns it,
// about 0.45 rad per step at 2 %: a point mass has no orientation, the controller does not see it,
// and the swing servo's target is placed in the world.
//
// Coordinates. The controller's q = [θ, L, p1_x, p1_y, p1_z, φ] of the stance leg live in a frame
// that each touchdown mirrors (hzd/impact.hpp, vlipMirroredTouchdown): world = origin + M q_frame,
// M = diag(1, parity, 1). p_1 is the stance foot sphere's centre (the foot link's origin, where
// the length joint ends; foot_radius above its contact point on flat ground), so L is the length
// joint and the frame's origin at a touchdown is the new foot's centre. (θ, L, φ) are the
// spherical coordinates of the body's centre about p_1 in the frame (as detail::vlipFromMass),
// with rates from the velocity relative to the foot: p_1 is measured, and moves while the foot
// slides (or rolls: the sphere's centre moves foot_radius per radian). The chart: θ > 0, φ in
// (−π, π].
//
// Inputs u = [leg force; thrust_pitch; thrust_yaw]: the leg force is the stance length joint's
// force, the stance hip is passive (no torque), and each thrust is an external force at the
// body's centre along the controller's body axis (primer's kinematics of the "body" link at the
// measured q, so the direction is the controller's exactly) mirrored into the world by M.
//
// The swing leg's servo: a PD on its hip angles and length towards a foot target relative to the
// body, with the target's rate as feedforward and DART's gravity forces compensated. Gains from a
// natural frequency ω and damping ratio ζ on the leg's own inertia: K = I ω², D = 2 ζ ω I, with I
// the leg's inertia about the hip (hip angles) or the foot's mass (length). ω = 100 rad/s
// (servo_frequency, 16 Hz) is well above the step's 2–2.5 Hz, so the foot follows the target
// within 2.5 mm, and ω h = 0.025 at DART's 0.25 ms step.
//
// The swing foot's target (swingTarget), with s = (φ − θ⁺)/(θ⁻ − θ⁺) the gait's phase: from where
// the foot lifted off to the template's touchdown point p_td = m + (m − p_1) in the horizontal
// plane, m the mass at s = 1 (vlipMirroredTouchdown: the mirror image of the mass's offset). At
// s = 1 the mass's azimuth about p_1 is θ⁻, so p_td = p_1 + 2 ρ (cos θ⁻, sin θ⁻) in the frame with
// ρ = L sin θ the mass's horizontal distance then; its estimate is the present ρ plus the
// reference's change from s to 1 (r(s) of the gait's outputs θ and L): exact at s = 1 and nearly
// still, so the foot lands where the template puts it, nearly at rest. (The present offset
// mirrored, the point the template would take now, moves at twice the mass's speed: a foot that
// follows it lands sliding at about 1.4 m/s, and the state after the touchdown carries the foot's
// speed into the controller's transition, which then walks 20 % slower than the template.)
// Horizontally xy = (1 − b) lift-off + b p_td with b = 3s² − 2s³ (at rest at both ends);
// vertically the sphere on the ground plus a clearance bump c sin(π s), continued downwards past
// s = 1 (so a late foot still lands).
//
// Two corrections of DART's contact, both per plant (reseatStanceFoot, alignFriction): a loaded
// stance foot that DART's solver lets drift out of the ground by less than 1 µm is put back,
// and each foot's friction pyramid is turned to its leg's horizontal direction.
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/DegreeOfFreedom.hpp>
#include <dart/dynamics/FreeJoint.hpp>
#include <dart/dynamics/PrismaticJoint.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/dynamics/UniversalJoint.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "primer/dart/ground.hpp"
#include "primer/hzd/bezier.hpp"
#include "primer/hzd/impact.hpp"
#include "primer/hzd/virtual_constraints.hpp"
#include "primer/model/errors.hpp"
#include "primer/model/kinematics.hpp"
#include "primer/model/model.hpp"

namespace primer {

/// The legs, the body's inertia and the swing servo of DartVlipPlant.
struct DartVlipOptions {
  double leg_mass_fraction = 0.02;  ///< each leg with its foot, of the body's mass (at most 0.02, issue 37)
  double thigh_share = 0.75;        ///< of a leg's mass in its thigh; the rest is at the foot
  double thigh_com = 0.1;           ///< m, the thigh's centre of mass below the hip
  double body_radius = 0.1;         ///< m, the body turns as a uniform sphere of this radius
  double servo_frequency = 100;     ///< rad/s, the swing servo's natural frequency ω
  double servo_damping = 1;         ///< its damping ratio ζ
  double clearance = 0.04;          ///< m, the swing foot's bump at mid-step
  double fall_height = 0.3;         ///< m: the body's centre below this height is a fall (the leg's
                                    ///< lower limit in the URDF: below it the template's leg could not hold it)
};

/// InputError naming the field of o that cannot build the plant.
inline void validate(const DartVlipOptions& o) {
  const auto need = [](bool ok, const char* what) {
    if (!ok) throw InputError(std::string("DartVlipOptions.") + what);
  };
  need(o.leg_mass_fraction > 0 && o.leg_mass_fraction <= 0.02, "leg_mass_fraction must be in (0, 0.02]");
  need(o.thigh_share > 0 && o.thigh_share < 1, "thigh_share must be in (0, 1)");
  need(o.thigh_com >= 0 && o.thigh_com < 0.3, "thigh_com must be in [0, 0.3) m (inside the shortest leg)");
  need(o.body_radius > 0 && std::isfinite(o.body_radius), "body_radius must be positive and finite");
  need(o.servo_frequency > 0 && std::isfinite(o.servo_frequency), "servo_frequency must be positive and finite");
  need(o.servo_damping > 0 && std::isfinite(o.servo_damping), "servo_damping must be positive and finite");
  need(o.clearance >= 0 && std::isfinite(o.clearance), "clearance must be finite and not negative");
  need(std::isfinite(o.fall_height), "fall_height must be finite");
}

class DartVlipPlant {
 public:
  /// m: the controller's VLIP model (primer::vlip(): spatial stance, coordinates "pendulum" and
  /// "leg", the leg's one joint motor, thrusters on "body"); it must outlive the plant. vc: the
  /// gait's virtual constraints, whose phase the swing servo follows.
  DartVlipPlant(const Model& m, const VirtualConstraints& vc, const DartVlipOptions& vo = {},
                const DartOptions& o = {})
      : m_(m), d_(m), vo_(vo), opt_(o) {
    if (m.stance != StanceKind::Spatial) throw ModelError("DartVlipPlant: " + m.source + " is not a spatial model");
    validate(vo);
    validate(o);
    vc.validate(m);
    if (m.findCoordinate("pendulum") < 0 || m.findCoordinate("leg") < 0)
      throw ModelError("DartVlipPlant: " + m.source + " has no coordinates 'pendulum' and 'leg' (the VLIP's)");
    if (m.actuators.size() != 1 || m.actuators[0].q_index != m.findCoordinate("leg"))
      throw ModelError("DartVlipPlant: " + m.source + " must have one joint motor, on 'leg'");
    pendulum_ = m.coordinate("pendulum");
    leg_coordinate_ = m.coordinate("leg");
    body_index_ = m.frame("body").body;
    for (const auto& t : m.thrusters)
      if (t.at.body != body_index_)
        throw ModelError("DartVlipPlant: thruster '" + t.name + "' is not on the link 'body'");
    if (vc.phase != Eigen::VectorXd::Unit(m.nq, m.qn))
      throw ModelError("DartVlipPlant: the gait's phase must be the heading q_n (the VLIP's)");
    for (int k = 0; k < vc.size(); ++k) {
      if (vc.outputs[std::size_t(k)] == pendulum_) out_pendulum_ = k;
      if (vc.outputs[std::size_t(k)] == leg_coordinate_) out_leg_ = k;
    }
    if (out_pendulum_ < 0 || out_leg_ < 0)
      throw ModelError("DartVlipPlant: the gait's outputs must include 'pendulum' and 'leg'");
    phase_ = vc.phase;
    theta_plus_ = vc.theta_plus;
    theta_minus_ = vc.theta_minus;
    span_ = vc.phaseSpan();
    bezier_ = vc.bezier_coeffs;
    r_.resize(vc.size());
    dr_.resize(vc.size());
    ddr_.resize(vc.size());
    bezier(bezier_, 1.0, r_, dr_, ddr_);
    rho_end_ref_ = r_(out_leg_) * std::sin(r_(out_pendulum_));
    body_mass_ = m.bodies[std::size_t(body_index_)].mass;
    if (!(body_mass_ > 0)) throw ModelError("DartVlipPlant: the link 'body' of " + m.source + " has no mass");
    build();
    world_ = makeWorld(o, m.gravity);
    world_->addSkeleton(skel_);
    ground_shape_ = addGround(*world_, o);
    setFriction(1.0);
    origin_ = Eigen::Vector3d(0, 0, o.ground_height + o.foot_radius);  // p_1 = 0: the sphere on the ground
    u_ = Eigen::VectorXd::Zero(m.nu());
    tau_ = Eigen::VectorXd::Zero(Eigen::Index(skel_->getNumDofs()));
  }

  const Model& model() const { return m_; }
  const DartOptions& options() const { return opt_; }
  const DartVlipOptions& vlipOptions() const { return vo_; }
  const ::dart::simulation::WorldPtr& world() const { return world_; }
  const ::dart::dynamics::SkeletonPtr& skeleton() const { return skel_; }
  double time() const { return world_->getTime(); }
  /// DART's body (the point mass) and the stance (or swing) leg's foot link.
  ::dart::dynamics::BodyNode* body() const { return body_; }
  ::dart::dynamics::BodyNode* foot(bool stance = true) const { return leg_[stance ? stance_ : 1 - stance_].foot; }
  /// DART's DOF indices of the stance (or swing) leg: [hip pitch, hip roll, length].
  std::array<int, 3> legDofs(bool stance = true) const {
    const Leg& l = leg_[stance ? stance_ : 1 - stance_];
    return {l.hip[0], l.hip[1], l.length};
  }
  /// The mass of one leg with its foot, kg.
  double legMass() const { return leg_mass_; }
  /// 0 or 1: which of DART's legs is the stance leg.
  int stanceLeg() const { return stance_; }
  /// +1, or −1 while the controller's frame is mirrored (y → −y).
  int parity() const { return parity_; }
  /// World position of the controller's frame's origin.
  const Eigen::Vector3d& origin() const { return origin_; }

  /// The controller's frame: its origin in the world and its parity (+1 or −1). By default the
  /// origin is foot_radius above the ground's surface (p_1 = 0: the foot sphere on the ground).
  void setFrame(const Eigen::Vector3d& origin, int parity) {
    if (parity != 1 && parity != -1) throw InputError("DartVlipPlant::setFrame: parity must be +1 or -1");
    origin_ = origin;
    parity_ = parity;
  }

  /// The body's mass in kg (the legs keep theirs, the body its radius of gyration), e.g. that of
  /// a model whose inertias sim/plant.hpp's perturbInertia changed.
  void setBodyMass(double mass) {
    if (!(mass > 0 && std::isfinite(mass))) throw InputError("DartVlipPlant::setBodyMass: mass must be positive and finite");
    body_->setInertia(sphereInertia(mass, Eigen::Vector3d::Zero(), vo_.body_radius));
  }

  /// The ground's friction coefficient (and the feet's, so that the contact's is μ).
  void setFriction(double mu) {
    mu_ = mu;
    ground_shape_->getDynamicsAspect()->setFrictionCoeff(mu);
    for (auto& l : leg_) l.shape->getDynamicsAspect()->setFrictionCoeff(mu);
  }
  double friction() const { return mu_; }

  /// The robot's state from the controller's (q, q̇) of the stance leg, in the present frame: the
  /// stance foot at p_1 moving at ṗ_1, the body where q puts the mass, upright and not turning,
  /// and the swing foot where the previous step's foot was (the mirror image of the mass's
  /// horizontal offset, on p_1's height: a step's start on the template's orbit), at rest.
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
    checkSize(q, "q");
    checkSize(dq, "dq");
    forwardKinematics(m_, d_, q);
    const Eigen::Vector3d rel = pointPosition(d_, massPoint()) - p1(q);
    const Eigen::Vector3d foot_w = toWorld(p1(q));
    const Eigen::Vector3d swing = foot_w + 2 * Eigen::Vector3d(rel.x(), parity_ * rel.y(), 0);
    setState(q, dq, swing, Eigen::Vector3d::Zero());
  }

  /// As above with the swing foot's centre at `swing_foot` moving at `swing_velocity` (world).
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const Eigen::Vector3d& swing_foot,
                const Eigen::Vector3d& swing_velocity) {
    checkSize(q, "q");
    checkSize(dq, "dq");
    forwardKinematics(m_, d_, q);
    forwardVelocities(m_, d_, dq);
    const BodyPoint mass = massPoint();
    const Eigen::Vector3d body_w = toWorld(pointPosition(d_, mass)), v_body = mirror(pointVelocity(d_, mass));
    const Eigen::Vector3d foot_w = toWorld(p1(q)), v_foot = mirror(p1(dq));
    // Positions: the body upright at the mass, each leg pointing at its foot.
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = body_w;
    Eigen::VectorXd pos = Eigen::VectorXd::Zero(Eigen::Index(skel_->getNumDofs()));
    pos.head<6>() = ::dart::dynamics::FreeJoint::convertToPositions(T);
    const Eigen::Vector3d target[2] = {foot_w, swing_foot};
    for (int k = 0; k < 2; ++k) {
      const Leg& l = leg_[k == 0 ? stance_ : 1 - stance_];
      double a = 0, b = 0, len = 0;
      legAngles(target[k] - body_w, a, b, len);
      pos(l.hip[0]) = a;
      pos(l.hip[1]) = b;
      pos(l.length) = len;
    }
    skel_->setPositions(pos);
    // Velocities: the body's, then each leg's three rates from its foot's world Jacobian (DART's).
    skel_->setVelocities(Eigen::VectorXd::Zero(pos.size()));
    free_->setAngularVelocity(Eigen::Vector3d::Zero());
    free_->setLinearVelocity(v_body);
    Eigen::VectorXd vel = skel_->getVelocities();
    const Eigen::Vector3d target_v[2] = {v_foot, swing_velocity};
    for (int k = 0; k < 2; ++k) {
      const Leg& l = leg_[k == 0 ? stance_ : 1 - stance_];
      const ::dart::math::LinearJacobian J = skel_->getLinearJacobian(l.foot);
      Eigen::Matrix3d A;
      const int cols[3] = {l.hip[0], l.hip[1], l.length};
      for (int c = 0; c < 3; ++c) A.col(c) = J.col(cols[c]);
      const Eigen::Vector3d x = A.partialPivLu().solve(target_v[k] - J * vel);
      for (int c = 0; c < 3; ++c) vel(cols[c]) = x(c);
    }
    skel_->setVelocities(vel);
    lift_off_ = swing_foot;
  }

  /// The controller's (q, q̇) of the present state: p_1 the stance foot's centre in the frame,
  /// (θ, L, φ) and their rates from the body's centre relative to it (spherical coordinates,
  /// as detail::vlipFromMass).
  void state(Eigen::VectorXd& q, Eigen::VectorXd& dq) const {
    q.resize(m_.nq);
    const ::dart::dynamics::BodyNode* f = leg_[stance_].foot;
    const Eigen::Vector3d foot_w = f->getWorldTransform().translation(), v_foot = f->getLinearVelocity();
    const Eigen::Vector3d body_w = body_->getWorldTransform().translation(), v_body = body_->getLinearVelocity();
    const Eigen::Vector3d p = mirror(foot_w - origin_), v = mirror(v_foot);
    for (int k = 0; k < 3; ++k) q(m_.p1[std::size_t(k)]) = p(k);
    spherical(mirror(body_w - foot_w), mirror(v_body - v_foot), q, dq);
    for (int k = 0; k < 3; ++k) dq(m_.p1[std::size_t(k)]) = v(k);
  }

  /// The gait's phase s of the controller's (q, q̇), and its rate.
  double phase(const Eigen::VectorXd& q) const { return (phase_.dot(q) - theta_plus_) / span_; }
  double phaseRate(const Eigen::VectorXd& dq) const { return phase_.dot(dq) / span_; }

  /// The input u = [leg force; thrusters] (the controller's order, applied as given) until the
  /// next call.
  void setInput(const Eigen::VectorXd& u) {
    if (u.size() != m_.nu()) throw InputError("DartVlipPlant::setInput: u has size " + std::to_string(u.size()) +
                                              ", the model has nu = " + std::to_string(m_.nu()));
    u_ = u;
  }

  /// Puts the held input alone (no servo) on DART's skeleton at its present state: the stance
  /// length joint's force and the thrusts at the body's centre (DART clears both after a step).
  void applyInput() {
    state(q_, dq_);
    inputForces(q_);
    skel_->setForces(tau_);
  }

  /// One DART step of time_step under the held input and the swing servo; then the contacts are
  /// read.
  void step() {
    reseatStanceFoot();
    alignFriction();
    state(q_, dq_);
    inputForces(q_);
    servo(q_, dq_);
    skel_->setForces(tau_);
    if (push_pending_) {
      body_->addExtForce(push_force_, Eigen::Vector3d::Zero(), false, true);
      push_pending_ = false;
    }
    world_->step();
    readContacts();
  }

  /// An impulse P (N s, in the controller's frame, as sim/plant.hpp's applyPush takes it) at the
  /// body's centre, delivered as the force P/h over the next DART step.
  void push(const Eigen::Vector3d& impulse) {
    push_force_ = mirror(impulse) / opt_.time_step;
    push_pending_ = true;
  }

  /// The stance foot's and the swing foot's contacts after the last step.
  const DartContact& stanceContact() const { return contact_[stance_]; }
  const DartContact& swingContact() const { return contact_[1 - stance_]; }

  /// The swing foot becomes the stance foot (at its touchdown): the frame is mirrored and its
  /// origin moves to the new foot's centre, as vlipMirroredTouchdown's; the old stance foot is
  /// where the new swing foot lifts off from.
  void swapLegs() {
    lift_off_ = leg_[stance_].foot->getWorldTransform().translation();
    stance_ = 1 - stance_;
    parity_ = -parity_;
    origin_ = leg_[stance_].foot->getWorldTransform().translation();
  }

  /// World position of the stance (or swing) foot's centre.
  Eigen::Vector3d footPosition(bool stance = true) const { return foot(stance)->getWorldTransform().translation(); }
  /// World position of the body's centre (the mass).
  Eigen::Vector3d bodyPosition() const { return body_->getWorldTransform().translation(); }
  /// The body's centre above the ground, m.
  double bodyHeight() const { return bodyPosition().z() - opt_.ground_height; }

  /// The swing foot's target at the controller's (q, q̇) of the present state: world position p
  /// and velocity v of its centre (the header's rule).
  void swingTarget(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, Eigen::Vector3d& p, Eigen::Vector3d& v) const {
    const double s = phase(q), ds = phaseRate(dq);
    const bool inside = s > 0 && s < 1;
    const double sc = std::clamp(s, 0.0, 1.0), dsc = inside ? ds : 0.0;
    // The mass's horizontal distance from the foot at s = 1: the present one plus the reference's
    // change from s to 1 (exact at s = 1).
    const double th = q(pendulum_), L = q(leg_coordinate_);
    const double rho = L * std::sin(th), drho = dq(leg_coordinate_) * std::sin(th) + L * std::cos(th) * dq(pendulum_);
    bezier(bezier_, sc, r_, dr_, ddr_);
    const double rho_ref = r_(out_leg_) * std::sin(r_(out_pendulum_));
    const double drho_ref = dr_(out_leg_) * std::sin(r_(out_pendulum_)) +
                            r_(out_leg_) * std::cos(r_(out_pendulum_)) * dr_(out_pendulum_);
    const double rho_end = rho + rho_end_ref_ - rho_ref, drho_end = drho - drho_ref * dsc;
    // The touchdown point in the frame, on the ground: p_1 + 2 ρ(1) (cos θ⁻, sin θ⁻).
    const Eigen::Vector3d dir(std::cos(theta_minus_), std::sin(theta_minus_), 0);
    Eigen::Vector3d td = toWorld(p1(q) + 2 * rho_end * dir), v_td = mirror(p1(dq) + 2 * drho_end * dir);
    td.z() = opt_.ground_height + opt_.foot_radius;
    v_td.z() = 0;
    // From the lift-off point, at rest at both ends (smoothstep b), with the bump.
    const double b = sc * sc * (3 - 2 * sc), db = 6 * sc * (1 - sc) * dsc;
    p = (1 - b) * lift_off_ + b * td;
    v = db * (td - lift_off_) + b * v_td;
    const double c = vo_.clearance;
    if (inside) {
      p.z() += c * std::sin(M_PI * s);
      v.z() += c * M_PI * std::cos(M_PI * s) * ds;
    } else if (s >= 1) {
      p.z() -= c * M_PI * (s - 1);
      v.z() -= c * M_PI * ds;
    }
  }

 private:
  struct Leg {
    ::dart::dynamics::BodyNode* thigh = nullptr;
    ::dart::dynamics::BodyNode* foot = nullptr;
    ::dart::dynamics::ShapeNode* shape = nullptr;
    int hip[2] = {0, 0};  ///< DOF indices: pitch (about the body's y), then roll (the thigh's x)
    int length = 0;       ///< DOF index of the length joint
  };

  static ::dart::dynamics::Inertia sphereInertia(double mass, const Eigen::Vector3d& com, double radius) {
    return ::dart::dynamics::Inertia(mass, com, 0.4 * mass * radius * radius * Eigen::Matrix3d::Identity());
  }

  void build() {
    namespace dd = ::dart::dynamics;
    skel_ = dd::Skeleton::create("vlip_two_legs");
    skel_->setGravity(m_.gravity);
    auto root = skel_->createJointAndBodyNodePair<dd::FreeJoint>();
    free_ = root.first;
    free_->setName("body_free");
    body_ = root.second;
    body_->setName("body");
    body_->setInertia(sphereInertia(body_mass_, Eigen::Vector3d::Zero(), vo_.body_radius));
    leg_mass_ = vo_.leg_mass_fraction * body_mass_;
    thigh_mass_ = vo_.thigh_share * leg_mass_;
    foot_mass_ = leg_mass_ - thigh_mass_;
    constexpr double kLinkRadius = 0.02;  // each leg link's inertia: a uniform 2 cm sphere's
    link_inertia_ = 0.4 * leg_mass_ * kLinkRadius * kLinkRadius;  // the thigh's and the foot's together
    for (int k = 0; k < 2; ++k) {
      const std::string n = std::to_string(k);
      // The hip: pitch about the body's y, then roll about the thigh's x. Its singularity (the leg
      // along the body's y) is far from a leg that points down, whatever the body's pitch.
      auto hip = skel_->createJointAndBodyNodePair<dd::UniversalJoint>(body_);
      hip.first->setName("hip_" + n);
      hip.first->setAxis1(Eigen::Vector3d::UnitY());
      hip.first->setAxis2(Eigen::Vector3d::UnitX());
      hip.second->setName("thigh_" + n);
      hip.second->setInertia(sphereInertia(thigh_mass_, Eigen::Vector3d(0, 0, -vo_.thigh_com), kLinkRadius));
      // The length: the foot along the thigh's −z, at the joint's value from the hip.
      auto len = skel_->createJointAndBodyNodePair<dd::PrismaticJoint>(hip.second);
      len.first->setName("length_" + n);
      len.first->setAxis(-Eigen::Vector3d::UnitZ());
      len.second->setName("foot_" + n);
      len.second->setInertia(sphereInertia(foot_mass_, Eigen::Vector3d::Zero(), kLinkRadius));
      Leg& l = leg_[k];
      l.thigh = hip.second;
      l.foot = len.second;
      // The sphere's centre at the foot link's origin (addFootSphere puts it radius above p).
      l.shape = addFootSphere(*l.foot, Eigen::Vector3d(0, 0, -opt_.foot_radius), opt_.foot_radius);
      l.shape->getDynamicsAspect()->setFirstFrictionDirectionFrame(dd::Frame::World());  // alignFriction's axes
      l.hip[0] = int(hip.first->getDof(0)->getIndexInSkeleton());
      l.hip[1] = int(hip.first->getDof(1)->getIndexInSkeleton());
      l.length = int(len.first->getDof(0)->getIndexInSkeleton());
    }
  }

  /// The leg's hip angles (pitch a, roll b) and length that put its foot at r from the hip, r in
  /// the world: the foot direction in the body's frame is (−sin a cos b, sin b, −cos a cos b).
  void legAngles(const Eigen::Vector3d& r_world, double& a, double& b, double& len) const {
    const Eigen::Vector3d r = body_->getWorldTransform().linear().transpose() * r_world;
    len = r.norm();
    b = std::asin(std::clamp(r.y() / len, -1.0, 1.0));
    a = std::atan2(-r.x(), -r.z());
  }

  /// DART's PGS lets a loaded contact drift out of the ground: the solver leaves the foot a small
  /// separating velocity (about 2e-4 m/s here, 5e-8 m per step) and its penetration correction
  /// pushes out too, so the sphere's depth crosses zero and a step finds no contact. With a foot
  /// 200 times lighter than the body that step gives it the leg force's kick, u h / m_foot ≈
  /// 0.5 m/s, which the controller's leg loop (tuned for a pinned foot) amplifies until the foot
  /// flies. So a stance foot that carried more than kLoad in the last step and is now less than
  /// kDrift above the ground is put back kSeat into it along its leg (a move below 1e-6 m). A real
  /// lift-off is not held: it needs the normal force gone first, or, when the leg force turns
  /// negative within a step, it leaves by u h² / m_foot ≈ 1e-3 m in that step.
  void reseatStanceFoot() {
    constexpr double kLoad = 1.0, kDrift = 1e-6, kSeat = 1e-8;
    if (!contact_[stance_].touching || contact_[stance_].normal() < kLoad) return;
    const Leg& l = leg_[stance_];
    const Eigen::Vector3d foot_w = l.foot->getWorldTransform().translation();
    const double gap = foot_w.z() - opt_.foot_radius - opt_.ground_height;
    if (gap < 0 || gap >= kDrift) return;
    const Eigen::Vector3d leg = foot_w - body_->getWorldTransform().translation();
    const double down = -leg.z() / leg.norm();  // the foot's descent per unit of leg length
    if (down < 0.1) return;                      // a leg near the horizontal: leave it
    skel_->setPosition(std::size_t(l.length), skel_->getPosition(std::size_t(l.length)) + (gap + kSeat) / down);
  }

  /// DART's Coulomb limit is per tangent axis, a pyramid whose axes are the world's x and y by
  /// default: a leg's force at 45° to them would hold up to √2 μ. Each foot's first axis is put
  /// along its leg's horizontal direction, which a light leg's force follows, so that force meets
  /// μ where the circular cone (the controller's constraint) puts it.
  void alignFriction() {
    const Eigen::Vector3d body_w = body_->getWorldTransform().translation();
    for (auto& l : leg_) {
      Eigen::Vector3d d = body_w - l.foot->getWorldTransform().translation();
      d.z() = 0;
      if (d.norm() < 1e-9) continue;
      l.shape->getDynamicsAspect()->setFirstFrictionDirection(d.normalized());
    }
  }

  /// tau_ = the input's joint forces (the stance length's); the thrusts added to the body.
  void inputForces(const Eigen::VectorXd& q) {
    tau_.setZero();
    tau_(leg_[stance_].length) = u_(0);
    if (m_.thrusters.empty()) return;
    forwardKinematics(m_, d_, q);
    const Eigen::Matrix3d& R = d_.R[std::size_t(body_index_)];
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < m_.thrusters.size(); ++k)
      f += u_(Eigen::Index(1 + k)) * (R * m_.thrusters[k].direction);
    body_->addExtForce(mirror(f), Eigen::Vector3d::Zero(), false, true);
  }

  /// Adds the swing servo's joint forces to tau_ (the header's rule).
  void servo(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
    const Leg& l = leg_[1 - stance_];
    Eigen::Vector3d p, v;
    swingTarget(q, dq, p, v);
    const Eigen::Isometry3d& T = body_->getWorldTransform();
    const Eigen::Vector3d r = p - T.translation();
    const Eigen::Vector3d w = body_->getAngularVelocity();
    const Eigen::Vector3d rb_dot = T.linear().transpose() * (v - body_->getLinearVelocity() - w.cross(r));
    double a = 0, b = 0, len = 0;
    legAngles(r, a, b, len);
    // Desired rates: the leg's Jacobian columns in the body frame are orthogonal, of lengths
    // len cos b (pitch), len (roll) and 1 (length).
    const double sa = std::sin(a), ca = std::cos(a), sb = std::sin(b), cb = std::cos(b);
    const Eigen::Vector3d ja(-ca * cb, 0, sa * cb), jb(sa * sb, cb, ca * sb), jl(-sa * cb, sb, -ca * cb);
    const double da = ja.dot(rb_dot) / (len * cb * cb), db = jb.dot(rb_dot) / len, dl = jl.dot(rb_dot);
    const Eigen::VectorXd pos = skel_->getPositions(), vel = skel_->getVelocities();
    const Eigen::VectorXd& g = skel_->getGravityForces();
    const double wn = vo_.servo_frequency, zeta = vo_.servo_damping;
    const double L = pos(l.length);
    const double I = thigh_mass_ * vo_.thigh_com * vo_.thigh_com + foot_mass_ * L * L + link_inertia_;
    const auto wrap = [](double x) { return std::remainder(x, 2 * M_PI); };
    tau_(l.hip[0]) = I * (wn * wn * wrap(a - pos(l.hip[0])) + 2 * zeta * wn * (da - vel(l.hip[0]))) + g(l.hip[0]);
    tau_(l.hip[1]) = I * (wn * wn * wrap(b - pos(l.hip[1])) + 2 * zeta * wn * (db - vel(l.hip[1]))) + g(l.hip[1]);
    tau_(l.length) = foot_mass_ * (wn * wn * (len - L) + 2 * zeta * wn * (dl - vel(l.length))) + g(l.length);
  }

  /// (θ, L, φ) and their rates of the mass at rel from the foot moving at v relative to it
  /// (hzd/impact.hpp). q keeps its other entries; dq's others are zero.
  void spherical(const Eigen::Vector3d& rel, const Eigen::Vector3d& v, Eigen::VectorXd& q, Eigen::VectorXd& dq) const {
    detail::vlipFromMass(m_, rel, v, q, dq);
  }

  BodyPoint massPoint() const { return {body_index_, Eigen::Vector3d::Zero()}; }
  Eigen::Vector3d p1(const Eigen::VectorXd& x) const {
    return Eigen::Vector3d(x(m_.p1[0]), x(m_.p1[1]), x(m_.p1[2]));
  }
  /// M x: the frame's vector in the world (and back: M is its own inverse).
  Eigen::Vector3d mirror(const Eigen::Vector3d& x) const { return Eigen::Vector3d(x.x(), parity_ * x.y(), x.z()); }
  Eigen::Vector3d toWorld(const Eigen::Vector3d& x_frame) const { return origin_ + mirror(x_frame); }
  void checkSize(const Eigen::VectorXd& x, const char* what) const { checkCoordinates(m_, x, "DartVlipPlant", what); }
  void readContacts() {
    for (int i = 0; i < 2; ++i) contact_[i] = footContact(*world_, leg_[i].shape, *leg_[i].foot);
  }

  const Model& m_;
  Data<double> d_;  ///< primer's kinematics of the controller's model (the mass, the thrust axes)
  DartVlipOptions vo_;
  DartOptions opt_;
  int body_index_ = -1, pendulum_ = -1, leg_coordinate_ = -1;  ///< the "body" link's body; q's θ and L
  Eigen::VectorXd phase_;
  double theta_plus_ = 0, theta_minus_ = 1, span_ = 1;
  Eigen::MatrixXd bezier_;                   ///< the gait's outputs r(s) (VirtualConstraints::bezier_coeffs)
  int out_pendulum_ = -1, out_leg_ = -1;     ///< rows of θ and L in it
  double rho_end_ref_ = 0;                   ///< the reference's horizontal mass distance at s = 1
  mutable Eigen::VectorXd r_, dr_, ddr_;     ///< r(s) and its derivatives (swingTarget's workspace)
  double body_mass_ = 0, leg_mass_ = 0, thigh_mass_ = 0, foot_mass_ = 0, link_inertia_ = 0;
  ::dart::dynamics::SkeletonPtr skel_;
  ::dart::dynamics::FreeJoint* free_ = nullptr;
  ::dart::dynamics::BodyNode* body_ = nullptr;
  ::dart::simulation::WorldPtr world_;
  ::dart::dynamics::ShapeNode* ground_shape_ = nullptr;
  Leg leg_[2];
  DartContact contact_[2];
  int stance_ = 0, parity_ = 1;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d lift_off_ = Eigen::Vector3d::Zero();  ///< where the swing foot's step began (world)
  Eigen::VectorXd u_, tau_, q_, dq_;
  Eigen::Vector3d push_force_ = Eigen::Vector3d::Zero();
  bool push_pending_ = false;
  double mu_ = 1.0;
};

}  // namespace primer
