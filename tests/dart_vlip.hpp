#pragma once
// The 3D VLIP's URDF in DART, for test_dart's cross-checks: the coordinates, DART's mass matrix,
// bias forces and input map. DART cannot step this robot: its leg and foot are massless, so the
// free skeleton (DART runs the free tree and treats contacts as impulses) has the mass matrix of
// one point mass, rank 3 of 6, and its forward dynamics is singular. Only the pinned stance is
// regular, and the test solves it from DART's terms (docs/dart.md).
//
// DART's floating root is replaced by a translational joint at the foot, which keeps the world
// orientation as primer's spatial stance does. The controller's coordinates q = [pendulum, leg,
// p1_x, p1_y, p1_z, heading] live in a frame that each touchdown mirrors (hzd/impact.hpp,
// vlipMirroredTouchdown): world = origin + M q_frame with M = diag(1, parity, 1), and the world
// heading is parity · heading. M commutes with rotations about y and reverses those about z, so
// a thrust along d in the controller's body frame is M d in DART's body frame.
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/DegreeOfFreedom.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/dynamics/TranslationalJoint.hpp>

#include <string>
#include <vector>

#include "primer/dart/ground.hpp"
#include "primer/model/errors.hpp"
#include "primer/model/model.hpp"

namespace primer::test {

class DartVlip {
 public:
  /// m: the controller's model of the VLIP URDF at `urdf` (spatial stance, phase joint
  /// "heading").
  DartVlip(const Model& m, const std::string& urdf) : m_(m) {
    if (m.stance != StanceKind::Spatial) throw ModelError("DartVlip: " + m.source + " is not a spatial model");
    skel_ = loadUrdf(urdf);
    ::dart::dynamics::TranslationalJoint::Properties root;
    root.mName = "foot_position";
    skel_->getRootBodyNode()->changeParentJointType<::dart::dynamics::TranslationalJoint>(root);
    skel_->setGravity(m.gravity);
    for (const int i : m.shapeCoordinates()) {
      dof_.push_back(dofIndex(m.coordinate_names[i]));
      coord_.push_back(i);
    }
    dof_.push_back(dofIndex(m.coordinate_names[m.qn]));
    coord_.push_back(m.qn);
    foot_ = body(m.bodies[m.contact.body].name);
    foot_point_ = m.contact.point;
    for (const auto& t : m.thrusters) thruster_body_.push_back(body(m.bodies[t.at.body].name));
  }

  const Model& model() const { return m_; }
  const ::dart::dynamics::SkeletonPtr& skeleton() const { return skel_; }

  /// The controller's frame: its origin in the world and its parity (+1, or −1 when mirrored).
  void setFrame(const Eigen::Vector3d& origin, int parity) {
    if (parity != 1 && parity != -1) throw InputError("DartVlip::setFrame: parity must be +1 or -1");
    origin_ = origin;
    parity_ = parity;
  }
  int parity() const { return parity_; }

  /// The robot's state from the controller's (q, q̇).
  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
    checkSize(q, "q");
    checkSize(dq, "dq");
    Eigen::VectorXd pos(Eigen::Index(skel_->getNumDofs())), vel(pos.size());
    for (int k = 0; k < 3; ++k) {
      const double s = k == 1 ? parity_ : 1;
      pos(k) = origin_(k) + s * q(m_.p1[std::size_t(k)]);
      vel(k) = s * dq(m_.p1[std::size_t(k)]);
    }
    for (std::size_t k = 0; k < coord_.size(); ++k) {
      const double s = coord_[k] == m_.qn ? parity_ : 1;
      pos(dof_[k]) = s * q(coord_[k]);
      vel(dof_[k]) = s * dq(coord_[k]);
    }
    skel_->setPositions(pos);
    skel_->setVelocities(vel);
  }

  /// The controller's (q, q̇) of the robot's present state.
  void state(Eigen::VectorXd& q, Eigen::VectorXd& dq) const {
    const Eigen::VectorXd pos = skel_->getPositions(), vel = skel_->getVelocities();
    q.resize(m_.nq);
    dq = rates(vel);
    for (int k = 0; k < 3; ++k) q(m_.p1[std::size_t(k)]) = (k == 1 ? parity_ : 1) * (pos(k) - origin_(k));
    for (std::size_t k = 0; k < coord_.size(); ++k) q(coord_[k]) = (coord_[k] == m_.qn ? parity_ : 1) * pos(dof_[k]);
  }

  /// DART's generalised rates (velocities or accelerations) in the controller's coordinates: the
  /// map is constant (signs and an order).
  Eigen::VectorXd rates(const Eigen::VectorXd& v) const {
    Eigen::VectorXd r(m_.nq);
    for (int k = 0; k < 3; ++k) r(m_.p1[std::size_t(k)]) = (k == 1 ? parity_ : 1) * v(k);
    for (std::size_t k = 0; k < coord_.size(); ++k) r(coord_[k]) = (coord_[k] == m_.qn ? parity_ : 1) * v(dof_[k]);
    return r;
  }

  /// The generalised force of u = [leg force; thrusters] on DART's coordinates: the leg's joint
  /// force, and each thrust through DART's Jacobian of its point.
  Eigen::VectorXd generalizedInput(const Eigen::VectorXd& u) const {
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(Eigen::Index(skel_->getNumDofs()));
    for (std::size_t a = 0; a < m_.actuators.size(); ++a)
      for (std::size_t k = 0; k < coord_.size(); ++k)
        if (coord_[k] == m_.actuators[a].q_index)
          tau(dof_[k]) = (coord_[k] == m_.qn ? parity_ : 1) * u(Eigen::Index(a));
    const Eigen::Vector3d mirror(1, parity_, 1);
    for (std::size_t k = 0; k < m_.thrusters.size(); ++k) {
      const Thruster& t = m_.thrusters[k];
      auto* b = thruster_body_[k];
      const Eigen::Vector3d point = mirror.cwiseProduct(t.at.point);
      const Eigen::Vector3d f = b->getWorldTransform().linear() * mirror.cwiseProduct(t.direction) *
                                u(Eigen::Index(m_.actuators.size() + k));
      tau += skel_->getLinearJacobian(b, point).transpose() * f;
    }
    return tau;
  }

  /// World position of the foot point.
  Eigen::Vector3d footPosition() const { return foot_->getWorldTransform() * foot_point_; }

 private:
  int dofIndex(const std::string& joint) const { return primer::dofIndex(*skel_, joint); }
  ::dart::dynamics::BodyNode* body(const std::string& link) const { return bodyNode(*skel_, link); }
  void checkSize(const Eigen::VectorXd& x, const char* what) const {
    if (x.size() != m_.nq)
      throw InputError(std::string("DartVlip: ") + what + " has size " + std::to_string(x.size()) +
                       ", the model has nq = " + std::to_string(m_.nq));
  }

  const Model& m_;
  ::dart::dynamics::SkeletonPtr skel_;
  ::dart::dynamics::BodyNode* foot_ = nullptr;
  Eigen::Vector3d foot_point_ = Eigen::Vector3d::Zero();
  std::vector<int> coord_, dof_;
  std::vector<::dart::dynamics::BodyNode*> thruster_body_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  int parity_ = 1;
};

}  // namespace primer::test
