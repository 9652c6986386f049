#pragma once
// A planar biped in DART (an engine primer did not write): the same URDF as the controller's
// model, a planar base joint (x, z, pitch in the world x-z plane), a sphere at each point foot on
// a flat ground with Coulomb friction, and DART's LCP contact solver. Nothing pins the stance
// foot: it slips when the ground cannot supply the friction, and lifts off when the normal force
// would be negative.
//
// The controller works in its stance coordinates q = [joints; p_1; stance pitch] with the stance
// leg always called by the model's stance link (model/model.hpp). The plant maps them onto the
// physical legs: while the model's swing link is the physical stance leg, a joint coordinate i
// is sign[i] × the physical joint named perm[i] (the gait's relabelling, hzd/impact.hpp), and
// p_1 and the pitch are those of that leg's foot. swapLegs() moves the stance to the other foot (a touchdown).
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/DegreeOfFreedom.hpp>
#include <dart/dynamics/PlanarJoint.hpp>
#include <dart/dynamics/Skeleton.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "primer/dart/ground.hpp"
#include "primer/hzd/impact.hpp"
#include "primer/model/errors.hpp"
#include "primer/model/model.hpp"

namespace primer {

class DartBipedPlant {
 public:
  /// m: the controller's model of the URDF at `urdf` (planar); rl: the gait's relabelling (its
  /// swing point is the other foot).
  DartBipedPlant(const Model& m, const std::string& urdf, const Relabeling& rl, const DartOptions& o = {})
      : m_(m), rl_(rl), opt_(o) {
    if (m.stance != StanceKind::Planar) throw ModelError("DartBipedPlant: " + m.source + " is not a planar model");
    validate(o);
    skel_ = loadUrdf(urdf);
    ::dart::dynamics::PlanarJoint::Properties base;
    base.mName = "planar_base";
    base.setZXPlane();  // positions (z, x, pitch about +y)
    skel_->getRootBodyNode()->changeParentJointType<::dart::dynamics::PlanarJoint>(base);
    skel_->setGravity(m.gravity);
    for (const int i : m.shapeCoordinates()) {
      dof_.push_back(dofIndex(m.coordinate_names[i]));
      dof_swapped_.push_back(dofIndex(m.coordinate_names[rl.perm[i]]));
      sign_swapped_.push_back(rl.sign[i]);
      coord_.push_back(i);
    }
    foot_[0] = foot(m.bodies[m.contact.body].name, m.contact.point);
    foot_[1] = foot(m.bodies[rl.swing.body].name, rl.swing.point);
    for (const auto& t : m.thrusters) thruster_body_.push_back(body(m.bodies[t.at.body].name));

    world_ = makeWorld(o, m.gravity);
    world_->addSkeleton(skel_);
    ground_shape_ = addGround(*world_, o);
    setFriction(1.0);
    u_ = Eigen::VectorXd::Zero(m.nu());
  }

  const Model& model() const { return m_; }
  const Relabeling& relabeling() const { return rl_; }
  const DartOptions& options() const { return opt_; }
  const ::dart::simulation::WorldPtr& world() const { return world_; }
  const ::dart::dynamics::SkeletonPtr& skeleton() const { return skel_; }
  double time() const { return world_->getTime(); }
  /// 0 while the model's stance link is the physical stance leg, 1 after an odd number of swaps.
  int stanceLeg() const { return stance_; }
  /// The controller's frame is the world's x–z plane, never mirrored (DartVlipPlant::parity).
  int parity() const { return 1; }

  /// The ground's friction coefficient (and the feet's, so that the contact's is μ).
  void setFriction(double mu) {
    mu_ = mu;
    ground_shape_->getDynamicsAspect()->setFrictionCoeff(mu);
    for (auto& f : foot_) f.shape->getDynamicsAspect()->setFrictionCoeff(mu);
  }
  double friction() const { return mu_; }

  /// The robot's state from the controller's stance coordinates (q, q̇) of the current stance leg.
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
    checkSize(q, "q");
    checkSize(dq, "dq");
    const auto& idx = stance_ ? dof_swapped_ : dof_;
    Eigen::VectorXd pos = Eigen::VectorXd::Zero(Eigen::Index(skel_->getNumDofs()));
    for (std::size_t k = 0; k < coord_.size(); ++k) pos(idx[k]) = sign(k) * q(coord_[k]);
    skel_->setPositions(pos);
    // The root's pose that puts the stance foot at p_1 with the stance link at its pitch.
    const Foot& f = foot_[stance_];
    const Eigen::Isometry3d T0 = f.body->getWorldTransform();
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.linear() = Eigen::AngleAxisd(q(m_.qn), Eigen::Vector3d::UnitY()).toRotationMatrix();
    target.translation() = Eigen::Vector3d(q(m_.p1[0]), 0, q(m_.p1[1])) - target.linear() * f.point;
    const Eigen::Isometry3d root = target * T0.inverse();
    pos(0) = root.translation().z();
    pos(1) = root.translation().x();
    pos(2) = std::atan2(root.linear()(0, 2), root.linear()(0, 0));
    skel_->setPositions(pos);
    // Velocities: the joints' rates as given, the root's so that the foot point and the stance
    // link move as (ṗ_1, pitch rate) say: three rows of the foot's world Jacobian.
    Eigen::VectorXd vel = Eigen::VectorXd::Zero(pos.size());
    for (std::size_t k = 0; k < coord_.size(); ++k) vel(idx[k]) = sign(k) * dq(coord_[k]);
    const ::dart::math::Jacobian J = skel_->getWorldJacobian(f.body, f.point);
    Eigen::Matrix3d A;
    Eigen::Vector3d b(dq(m_.qn), dq(m_.p1[0]), dq(m_.p1[1]));
    const int rows[3] = {1, 3, 5};  // angular y, linear x, linear z
    for (int r = 0; r < 3; ++r) {
      A.row(r) = J.row(rows[r]).head<3>();
      b(r) -= J.row(rows[r]).tail(J.cols() - 3).dot(vel.tail(vel.size() - 3));
    }
    vel.head<3>() = A.partialPivLu().solve(b);
    skel_->setVelocities(vel);
  }

  /// The controller's stance coordinates of the robot's present state (the current stance leg).
  void state(Eigen::VectorXd& q, Eigen::VectorXd& dq) const {
    q.resize(m_.nq);
    dq.resize(m_.nq);
    const auto& idx = stance_ ? dof_swapped_ : dof_;
    const Eigen::VectorXd pos = skel_->getPositions(), vel = skel_->getVelocities();
    for (std::size_t k = 0; k < coord_.size(); ++k) {
      q(coord_[k]) = sign(k) * pos(idx[k]);
      dq(coord_[k]) = sign(k) * vel(idx[k]);
    }
    const Foot& f = foot_[stance_];
    const Eigen::Isometry3d T = f.body->getWorldTransform();
    const Eigen::Vector3d p = T * f.point;
    q(m_.p1[0]) = p.x();
    q(m_.p1[1]) = p.z();
    q(m_.qn) = std::atan2(T.linear()(0, 2), T.linear()(0, 0));
    const Eigen::Vector3d v = f.body->getLinearVelocity(f.point);
    dq(m_.p1[0]) = v.x();
    dq(m_.p1[1]) = v.z();
    dq(m_.qn) = f.body->getAngularVelocity().y();
  }

  /// The input u = [joint motors; thrusters] (the controller's order, applied as given) until the
  /// next call.
  void setInput(const Eigen::VectorXd& u) {
    if (u.size() != m_.nu()) throw InputError("DartBipedPlant::setInput: u has size " + std::to_string(u.size()) +
                                              ", the model has nu = " + std::to_string(m_.nu()));
    u_ = u;
  }

  /// Puts the held input on DART's skeleton: joint forces, and each thruster's force at its point
  /// (DART clears both after a step).
  void applyInput() {
    const auto& idx = stance_ ? dof_swapped_ : dof_;
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(Eigen::Index(skel_->getNumDofs()));
    for (std::size_t a = 0; a < m_.actuators.size(); ++a)
      for (std::size_t k = 0; k < coord_.size(); ++k)
        if (coord_[k] == m_.actuators[a].q_index) tau(idx[k]) = sign(k) * u_(Eigen::Index(a));
    skel_->setForces(tau);
    for (std::size_t k = 0; k < m_.thrusters.size(); ++k) {
      const Thruster& t = m_.thrusters[k];
      const double thrust = u_(Eigen::Index(m_.actuators.size() + k));
      thruster_body_[k]->addExtForce(thrust * t.direction, t.at.point, true, true);
    }
  }

  /// One DART step of time_step under the held input; then the contacts are read.
  void step() {
    applyInput();
    if (push_body_) {
      push_body_->addExtForce(push_force_, push_point_, false, true);
      push_body_ = nullptr;
    }
    world_->step();
    readContacts();
  }

  /// The bodies' masses, centres of mass and inertias from `plant` (the controller's model with
  /// other inertial parameters, e.g. sim/plant.hpp's perturbInertia): each primer body sets the
  /// DART body of the same link. Refused for a model whose bodies merge several URDF links.
  void setInertias(const Model& plant) {
    if (plant.bodies.size() != m_.bodies.size())
      throw InputError("DartBipedPlant::setInertias: " + plant.source + " has other bodies than the controller's model");
    for (std::size_t i = 0; i < plant.bodies.size(); ++i) {
      const Body& b = plant.bodies[i];
      if (b.joint.is_virtual && b.mass == 0) continue;  // p_1's frames: no URDF link
      auto* node = body(b.name);
      if (std::abs(node->getMass() - m_.bodies[i].mass) > 1e-9 * std::max(1.0, m_.bodies[i].mass))
        throw InputError("DartBipedPlant::setInertias: body '" + b.name +
                         "' merges URDF links (fixed joints), whose DART bodies cannot share its inertia");
      node->setInertia(::dart::dynamics::Inertia(b.mass, b.com, b.inertia_com));
    }
  }

  /// An impulse P (N s, world) at a point of a link (its frame), delivered as the force P/h over
  /// the next DART step.
  void push(const std::string& link, const Eigen::Vector3d& point, const Eigen::Vector3d& impulse) {
    push_body_ = body(link);
    push_point_ = point;
    push_force_ = impulse / opt_.time_step;
  }

  /// The stance foot's and the swing foot's contacts after the last step.
  const DartContact& stanceContact() const { return contact_[stance_]; }
  const DartContact& swingContact() const { return contact_[1 - stance_]; }

  /// The swing foot becomes the stance foot (after its touchdown).
  void swapLegs() { stance_ = 1 - stance_; }

  /// World position of the stance (or swing) foot point.
  Eigen::Vector3d footPosition(bool stance = true) const {
    const Foot& f = foot_[stance ? stance_ : 1 - stance_];
    return f.body->getWorldTransform() * f.point;
  }

  /// The lowest body origin other than the feet' bodies (hips, knees), m above the ground: a
  /// fall when it reaches the ground.
  double lowestBodyHeight() const {
    double z = HUGE_VAL;
    for (std::size_t i = 0; i < skel_->getNumBodyNodes(); ++i) {
      const auto* b = skel_->getBodyNode(i);
      if (b == foot_[0].body || b == foot_[1].body) continue;
      z = std::min(z, b->getWorldTransform().translation().z() - opt_.ground_height);
    }
    for (const auto& f : foot_)  // the knees: the foot bodies' origins
      z = std::min(z, f.body->getWorldTransform().translation().z() - opt_.ground_height);
    return z;
  }

 private:
  struct Foot {
    ::dart::dynamics::BodyNode* body = nullptr;
    Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< the model's foot point, body frame
    ::dart::dynamics::ShapeNode* shape = nullptr;
  };

  int dofIndex(const std::string& joint) const { return primer::dofIndex(*skel_, joint); }
  ::dart::dynamics::BodyNode* body(const std::string& link) const { return bodyNode(*skel_, link); }
  Foot foot(const std::string& link, const Eigen::Vector3d& p) {
    Foot f{body(link), p, nullptr};
    f.shape = addFootSphere(*f.body, p, opt_.foot_radius);
    return f;
  }
  void checkSize(const Eigen::VectorXd& x, const char* what) const { checkCoordinates(m_, x, "DartBipedPlant", what); }
  void readContacts() {
    for (int i = 0; i < 2; ++i) contact_[i] = footContact(*world_, foot_[i].shape, *foot_[i].body);
  }

  const Model& m_;
  Relabeling rl_;
  DartOptions opt_;
  ::dart::dynamics::SkeletonPtr skel_;
  ::dart::simulation::WorldPtr world_;
  ::dart::dynamics::ShapeNode* ground_shape_ = nullptr;
  std::vector<int> coord_, dof_, dof_swapped_;
  std::vector<double> sign_swapped_;  ///< the relabelling's sign of each shape coordinate
  double sign(std::size_t k) const { return stance_ ? sign_swapped_[k] : 1.0; }
  std::vector<::dart::dynamics::BodyNode*> thruster_body_;
  ::dart::dynamics::BodyNode* push_body_ = nullptr;
  Eigen::Vector3d push_point_ = Eigen::Vector3d::Zero(), push_force_ = Eigen::Vector3d::Zero();
  Foot foot_[2];
  DartContact contact_[2];
  Eigen::VectorXd u_;
  double mu_ = 1.0;
  int stance_ = 0;
};

}  // namespace primer
