#pragma once
// A point-foot spatial biped from its URDF in DART (the Harpy-class robot, model/robots.hpp harpy()):
// the controller's stance model (re-rooted at its foot, with loop closures and thrusters) judged
// by an engine that knows nothing of it. DART's skeleton is the URDF's open tree on a free root
// (the URDF's own root link); every URDF joint keeps its name.
//
// - Loops: each of the model's loop closures (a fixed distance between points on two links) is a
//   light rod in DART (rod_mass, 1 g; its inertia a thin rod's) on a ball joint at the first
//   link's point, held at the second link's point by DART's BallJointConstraint.
// - Contact: the URDF's collision shapes (Harpy: a 5 mm sphere at each foot whose lowest point is
//   the model's contact point) against DART's ground box (dart/ground.hpp), Coulomb friction μ on
//   both; nothing pins a foot.
// - Inputs: u = [joint motors; thrusts] as the model orders them; each motor is its joint's force
//   in DART, each thrust an external force along its thruster's axis at its point, on its link (a
//   vectored thruster's link turns with its pitch joint in DART too).
//
// Coordinates. The controller's (q, q̇) is the stance model's: p_1 the stance foot's contact point,
// the stance rotations the Z-Y-X angles of the stance foot link (hzd/impact.hpp, relabel), the
// joints by name. After each touchdown the controller's frame is the world mirrored y -> −y
// (parity −1: positions and velocities M x, rotations M R M, angular velocities −M ω, M = diag(1,
// −1, 1)) and its left leg is DART's right one: the model's coordinate i is DART's joint of
// coordinate perm[i] times sign[i] (the Relabeling's), its contact link DART's swing link, each
// motor and thruster its counterpart's (the thruster on the link that the swapped joint moves).
// So the controller sees every step as its first, as on the pinned plant.
#include <dart/constraint/BallJointConstraint.hpp>
#include <dart/constraint/ConstraintSolver.hpp>
#include <dart/dynamics/BallJoint.hpp>
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/DegreeOfFreedom.hpp>
#include <dart/dynamics/FreeJoint.hpp>
#include <dart/dynamics/Skeleton.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "primer/dart/ground.hpp"
#include "primer/hzd/impact.hpp"
#include "primer/model/kinematics.hpp"
#include "primer/model/loop_closure.hpp"
#include "primer/model/spatial.hpp"

namespace primer {

class DartSpatialPlant {
 public:
  /// m: the controller's point-foot spatial stance model of `urdf`; rl: its relabelling (the swing
  /// foot's point and the joints that swap and change sign); both must outlive the plant.
  /// ModelError naming what DART's skeleton lacks (a joint, a link, a thruster's counterpart).
  DartSpatialPlant(const Model& m, const std::string& urdf, const Relabeling& rl, const DartOptions& o = {})
      : m_(m), rl_(rl), d_(m), opt_(o) {
    if (m.stance != StanceKind::Spatial || !m.point_foot)
      throw ModelError("DartSpatialPlant: " + m.source + " is not a point-foot spatial stance model");
    if (int(rl.perm.size()) != m.nq) throw ModelError("DartSpatialPlant: the relabelling is for another model");
    skel_ = loadUrdf(urdf);
    root_ = skel_->getRootBodyNode();
    root_->changeParentJointType<::dart::dynamics::FreeJoint>();
    root_body_ = m.frame(root_->getName()).body;
    for (int i = 0; i < m.nq; ++i) {
      const auto* dof = skel_->getDof(m.coordinate_names[std::size_t(i)]);
      if (!dof) continue;  // p_1 and the stance rotations: the root's pose carries them
      coord_.push_back(i);
    }
    for (int i : coord_) dof_.push_back(int(skel_->getDof(m.coordinate_names[std::size_t(i)])->getIndexInSkeleton()));
    if (int(coord_.size()) + 6 != m.nq)
      throw ModelError("DartSpatialPlant: DART's skeleton of " + urdf + " lacks some of the model's joints");
    foot_[0] = bodyNode(*skel_, m.bodies[std::size_t(m.contact.body)].name);
    foot_[1] = bodyNode(*skel_, m.bodies[std::size_t(rl.swing.body)].name);
    for (int k = 0; k < 2; ++k) {
      foot_shape_[k] = collisionShape(foot_[k]);
      if (!foot_shape_[k])
        throw ModelError("DartSpatialPlant: " + urdf + ": the foot link '" + foot_[k]->getName() +
                         "' (and the links welded to it) has no <collision> (the contact's shape)");
    }
    // The motors' and thrusters' counterparts in the mirrored frame.
    for (const Actuator& a : m.actuators) {
      motor_dof_[0].push_back(dofIndex(*skel_, a.name));
      motor_dof_[1].push_back(dofIndex(*skel_, m.coordinate_names[std::size_t(rl.perm[std::size_t(a.q_index)])]));
      motor_sign_.push_back(rl.sign[std::size_t(a.q_index)]);
    }
    for (std::size_t t = 0; t < m.thrusters.size(); ++t) {
      const int j = m.bodies[std::size_t(m.thrusters[t].at.body)].joint.q_index;
      int mirror = int(t);
      if (j >= 0 && rl.perm[std::size_t(j)] != j) {
        mirror = -1;
        for (std::size_t s = 0; s < m.thrusters.size(); ++s)
          if (m.bodies[std::size_t(m.thrusters[s].at.body)].joint.q_index == rl.perm[std::size_t(j)]) mirror = int(s);
        if (mirror < 0)
          throw ModelError("DartSpatialPlant: thruster '" + m.thrusters[t].name + "' has no counterpart on the link that '" +
                           m.coordinate_names[std::size_t(rl.perm[std::size_t(j)])] + "' moves");
      }
      thruster_mirror_.push_back(mirror);
      thruster_body_.push_back(bodyNode(*skel_, m.bodies[std::size_t(m.thrusters[t].at.body)].name));
    }
    buildRods();
    skel_->setGravity(m.gravity);
    world_ = makeWorld(o, m.gravity);
    world_->addSkeleton(skel_);
    ground_shape_ = addGround(*world_, o);
    setFriction(0.7);
    u_ = Eigen::VectorXd::Zero(m.nu());
  }

  const Model& model() const { return m_; }
  const DartOptions& options() const { return opt_; }
  const ::dart::simulation::WorldPtr& world() const { return world_; }
  const ::dart::dynamics::SkeletonPtr& skeleton() const { return skel_; }
  double time() const { return world_->getTime(); }
  /// +1, or −1 while the controller's frame is the mirrored world.
  int parity() const { return parity_; }
  /// DART's body of the stance (or swing) foot: the model's body that carries its contact point.
  ::dart::dynamics::BodyNode* foot(bool stance = true) const { return foot_[side(stance)]; }

  /// The ground's friction coefficient (and the feet's, so that the contact's is μ).
  void setFriction(double mu) {
    mu_ = mu;
    ground_shape_->getDynamicsAspect()->setFrictionCoeff(mu);
    for (auto* s : foot_shape_) s->getDynamicsAspect()->setFrictionCoeff(mu);
  }
  double friction() const { return mu_; }

  /// Poses DART at the controller's (q, q̇) in the present frame (the loops must be closed, e.g.
  /// closeLoops): the joints by name, the root link's pose and velocity from the model's
  /// kinematics, each rod from its first point to its second, turning with them.
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    checkCoordinates(m_, q, "DartSpatialPlant::setState", "q");
    checkCoordinates(m_, qd, "DartSpatialPlant::setState", "qd");
    forwardKinematics(m_, d_, q);
    forwardVelocities(m_, d_, qd);
    Eigen::VectorXd pos = skel_->getPositions(), vel = Eigen::VectorXd::Zero(Eigen::Index(skel_->getNumDofs()));
    for (std::size_t k = 0; k < coord_.size(); ++k) {
      const int i = coord_[k];
      pos(dartDof(i)) = sign(i) * q(i);
      vel(dartDof(i)) = sign(i) * qd(i);
    }
    skel_->setPositions(pos);
    skel_->setVelocities(vel);
    const Eigen::Matrix3d M = mirror();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = M * d_.R[std::size_t(root_body_)] * M;
    T.translation() = M * d_.p[std::size_t(root_body_)];
    ::dart::dynamics::FreeJoint::setTransformOf(root_, T);
    Eigen::Matrix<double, 6, 1> v = d_.v[std::size_t(root_body_)];  // body frame [ω; v]
    v.head<3>() = (parity_ * (M * v.head<3>())).eval();  // a pseudovector: det(M) M ω
    v.tail<3>() = (M * v.tail<3>()).eval();
    static_cast<::dart::dynamics::FreeJoint*>(root_->getParentJoint())->setRelativeSpatialVelocity(v);
    poseRods();
  }

  /// The controller's (q, q̇) of DART's present state in the present frame.
  void measure(Eigen::VectorXd& q, Eigen::VectorXd& qd) const {
    q.resize(m_.nq);
    qd.resize(m_.nq);
    const Eigen::VectorXd pos = skel_->getPositions(), vel = skel_->getVelocities();
    for (int i : coord_) {
      q(i) = sign(i) * pos(dartDof(i));
      qd(i) = sign(i) * vel(dartDof(i));
    }
    const Eigen::Matrix3d M = mirror();
    const auto* f = foot(true);
    const Eigen::Vector3d& point = footPointOf(stance_);
    const Eigen::Vector3d p = M * (f->getWorldTransform() * point);
    const Eigen::Vector3d v = M * f->getLinearVelocity(point);
    const Eigen::Matrix3d R = M * f->getWorldTransform().linear() * M;
    const Eigen::Vector3d w = parity_ * (M * f->getAngularVelocity());
    setPointFootStance(m_, p, v, R, w, q, qd);
  }

  /// The input held until the next call: motors and thrusts in the model's order, in the
  /// controller's frame (the plant gives each to its counterpart while the frame is mirrored).
  void setInput(const Eigen::VectorXd& u) {
    if (u.size() != m_.nu())
      throw InputError("DartSpatialPlant::setInput: u has size " + std::to_string(u.size()) + ", the model has nu = " +
                       std::to_string(m_.nu()));
    u_ = u;
  }

  /// One DART step under the held input.
  void step() {
    const int s = parity_ > 0 ? 0 : 1;
    for (std::size_t k = 0; k < m_.actuators.size(); ++k)
      skel_->setForce(std::size_t(motor_dof_[s][k]), (s ? motor_sign_[k] : 1.0) * u_(Eigen::Index(k)));
    for (std::size_t t = 0; t < m_.thrusters.size(); ++t) {
      const std::size_t a = s ? std::size_t(thruster_mirror_[t]) : t;
      const Thruster& th = m_.thrusters[a];
      thruster_body_[a]->addExtForce(u_(Eigen::Index(m_.actuators.size() + t)) * th.direction, th.at.point, true, true);
    }
    world_->step();
  }

  /// The swing foot landed: it is the stance foot now and the controller's frame is mirrored.
  void switchStance() {
    parity_ = -parity_;
    stance_ = 1 - stance_;
  }

  /// The contact of the stance (or swing) foot after the last step.
  DartContact contact(bool stance = true) const {
    const auto* shape = foot_shape_[side(stance)];
    return footContact(*world_, shape, *shape->getBodyNodePtr());
  }
  /// The world position of the stance (or swing) foot's contact point.
  Eigen::Vector3d footPoint(bool stance = true) const {
    const int s = side(stance);
    return foot_[s]->getWorldTransform() * footPointOf(s);
  }
  /// True when a body other than the feet touches the ground.
  bool bodyOnGround() const {
    const auto& result = world_->getLastCollisionResult();
    for (std::size_t c = 0; c < result.getNumContacts(); ++c) {
      const auto& k = result.getContact(c);
      const auto* a = k.collisionObject1->getShapeFrame();
      const auto* b = k.collisionObject2->getShapeFrame();
      const auto* other = a == ground_shape_ ? b : b == ground_shape_ ? a : nullptr;
      if (other && other != foot_shape_[0] && other != foot_shape_[1]) return true;
    }
    return false;
  }
  /// The largest error of the rods' lengths against the loops' distances, m.
  double rodError() const {
    double e = 0;
    for (std::size_t r = 0; r < rods_.size(); ++r) {
      const LoopClosure& l = m_.loops[r];
      const Eigen::Vector3d a = rod_a_[r]->getWorldTransform() * l.a.point, b = rod_b_[r]->getWorldTransform() * l.b.point;
      const Eigen::Vector3d tip = rods_[r]->getWorldTransform() * Eigen::Vector3d(0, 0, l.distance);
      e = std::max({e, (tip - b).norm(), std::abs((a - b).norm() - l.distance)});
    }
    return e;
  }

  double rod_mass = 1e-3;  ///< kg, each rod's (before the first setState)

 private:
  int side(bool stance) const { return stance ? stance_ : 1 - stance_; }
  // The contact point on DART's foot link 0 (the model's contact link) or 1 (its swing link).
  const Eigen::Vector3d& footPointOf(int s) const { return s == 0 ? m_.contact.point : rl_.swing.point; }
  Eigen::Matrix3d mirror() const { return Eigen::Vector3d(1, parity_, 1).asDiagonal(); }
  // DART's DOF of the model's coordinate i in the present frame, and its sign.
  int dartDof(int i) const {
    const int j = parity_ > 0 ? i : rl_.perm[std::size_t(i)];
    for (std::size_t k = 0; k < coord_.size(); ++k)
      if (coord_[k] == j) return dof_[k];
    return -1;
  }
  double sign(int i) const { return parity_ > 0 ? 1.0 : rl_.sign[std::size_t(i)]; }

  // The first collision shape on b or on a link welded to it (a fixed joint's child).
  static ::dart::dynamics::ShapeNode* collisionShape(::dart::dynamics::BodyNode* b) {
    for (std::size_t s = 0; s < b->getNumShapeNodes(); ++s)
      if (b->getShapeNode(s)->getCollisionAspect()) return b->getShapeNode(s);
    for (std::size_t c = 0; c < b->getNumChildBodyNodes(); ++c) {
      auto* child = b->getChildBodyNode(c);
      if (child->getParentJoint()->getNumDofs() == 0)
        if (auto* s = collisionShape(child)) return s;
    }
    return nullptr;
  }

  void buildRods() {
    namespace dd = ::dart::dynamics;
    for (const LoopClosure& l : m_.loops) {
      if (!(l.distance > 0))
        throw ModelError("DartSpatialPlant: loop '" + l.name + "' makes two points coincide (only rods are built)");
      auto* a = bodyNode(*skel_, m_.bodies[std::size_t(l.a.body)].name);
      auto* b = bodyNode(*skel_, m_.bodies[std::size_t(l.b.body)].name);
      dd::BallJoint::Properties jp;
      jp.mName = l.name + "_ball";
      jp.mT_ParentBodyToJoint = Eigen::Isometry3d::Identity();
      jp.mT_ParentBodyToJoint.translation() = l.a.point;
      dd::BodyNode::Properties bp;
      bp.mName = l.name;
      bp.mInertia.setMass(rod_mass);
      bp.mInertia.setLocalCOM(Eigen::Vector3d(0, 0, l.distance / 2));
      const double I = rod_mass * l.distance * l.distance / 12;
      bp.mInertia.setMoment(I, I, 1e-3 * I, 0, 0, 0);
      auto pair = skel_->createJointAndBodyNodePair<dd::BallJoint>(a, jp, bp);
      rods_.push_back(pair.second);
      rod_a_.push_back(a);
      rod_b_.push_back(b);
    }
  }

  // Each rod along its points, turning so that its end follows the second point's velocity.
  void poseRods() {
    namespace dd = ::dart::dynamics;
    for (std::size_t r = 0; r < rods_.size(); ++r) {
      const LoopClosure& l = m_.loops[r];
      const Eigen::Vector3d pa = rod_a_[r]->getWorldTransform() * l.a.point, pb = rod_b_[r]->getWorldTransform() * l.b.point;
      const Eigen::Matrix3d Rw =
          Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), pb - pa).toRotationMatrix();
      auto* joint = static_cast<dd::BallJoint*>(rods_[r]->getParentJoint());
      joint->setPositions(dd::BallJoint::convertToPositions(rod_a_[r]->getWorldTransform().linear().transpose() * Rw));
      const Eigen::Vector3d rel = pb - pa,
                            dv = rod_b_[r]->getLinearVelocity(l.b.point) - rod_a_[r]->getLinearVelocity(l.a.point);
      const Eigen::Vector3d w = rel.cross(dv) / rel.squaredNorm();
      joint->setVelocities(Rw.transpose() * (w - rod_a_[r]->getAngularVelocity()));
      const double nn = rel.norm();
      if (std::abs(nn - l.distance) > 1e-6)
        throw InputError("DartSpatialPlant::setState: loop '" + l.name + "' is open by " +
                         std::to_string(nn - l.distance) + " m (close the loops first: closeLoops)");
    }
    // The constraints hold the rods' ends where they are now.
    for (auto& h : holds_) world_->getConstraintSolver()->removeConstraint(h);
    holds_.clear();
    for (std::size_t r = 0; r < rods_.size(); ++r)
      holds_.push_back(std::make_shared<::dart::constraint::BallJointConstraint>(
          rods_[r], rod_b_[r], rod_b_[r]->getWorldTransform() * m_.loops[r].b.point));
    if (world_)
      for (auto& h : holds_) world_->getConstraintSolver()->addConstraint(h);
  }

  const Model& m_;
  const Relabeling& rl_;
  Data<double> d_;
  DartOptions opt_;
  ::dart::dynamics::SkeletonPtr skel_;
  ::dart::simulation::WorldPtr world_;
  ::dart::dynamics::BodyNode* root_ = nullptr;
  int root_body_ = -1;
  std::vector<int> coord_, dof_;
  ::dart::dynamics::BodyNode* foot_[2] = {nullptr, nullptr};
  ::dart::dynamics::ShapeNode* foot_shape_[2] = {nullptr, nullptr};
  ::dart::dynamics::ShapeNode* ground_shape_ = nullptr;
  std::vector<int> motor_dof_[2];
  std::vector<double> motor_sign_;
  std::vector<int> thruster_mirror_;
  std::vector<::dart::dynamics::BodyNode*> thruster_body_;
  std::vector<::dart::dynamics::BodyNode*> rods_, rod_a_, rod_b_;
  std::vector<std::shared_ptr<::dart::constraint::BallJointConstraint>> holds_;
  Eigen::VectorXd u_;
  double mu_ = 0.7;
  int parity_ = 1, stance_ = 0;
};

}  // namespace primer
