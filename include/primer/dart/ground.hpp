#pragma once
// The DART world of the plants (dart/biped_plant.hpp, dart/vlip_plant.hpp): the URDF loaded as
// primer reads it, a flat box for the ground, spheres at the point feet, the LCP solver.
//
// Friction model: Coulomb with the same coefficient on the ground and on each foot. DART combines
// the two shapes' coefficients by their minimum (so the ground's μ is the contact's) and applies
// it per tangent direction (a pyramid whose faces are the x and y axes: in the x-z plane of a
// planar robot it is the circular cone, as F_y = 0). Solver: DART's projected Gauss–Seidel by
// default; DART's default Dantzig solver stops applying friction near |F_t|/F_n ≈ 0.33 on the
// five-link biped even with μ = 0.7 (docs/dart.md), so it is offered only for comparison.
#include <dart/constraint/BoxedLcpConstraintSolver.hpp>
#include <dart/constraint/DantzigBoxedLcpSolver.hpp>
#include <dart/constraint/PgsBoxedLcpSolver.hpp>
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/DegreeOfFreedom.hpp>
#include <dart/dynamics/Joint.hpp>
#include <dart/dynamics/BoxShape.hpp>
#include <dart/dynamics/ShapeNode.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/dynamics/SphereShape.hpp>
#include <dart/dynamics/WeldJoint.hpp>
#include <dart/simulation/World.hpp>
#include <dart/utils/urdf/DartLoader.hpp>

#include <memory>
#include <string>

#include "primer/model/errors.hpp"

namespace primer {

enum class DartSolver { Pgs, Dantzig };

inline const char* toString(DartSolver s) { return s == DartSolver::Pgs ? "pgs" : "dantzig"; }

/// How the DART plant is built.
struct DartOptions {
  double time_step = 2.5e-4;  ///< s, DART's step (the control period must be a multiple of it)
  double foot_radius = 1e-3;  ///< m, the sphere at each point foot (its lowest point at the foot)
  DartSolver solver = DartSolver::Pgs;
  double ground_height = 0;   ///< m, z of the ground's surface
};

/// DART's skeleton of a URDF file. A link without <inertial> is massless, as primer reads it
/// (DART's loader would give it 1 kg and a unit inertia); its moment of inertia is 1e-12 kg m²,
/// as DART refuses (with a warning) an exact zero.
inline ::dart::dynamics::SkeletonPtr loadUrdf(const std::string& urdf) {
  ::dart::utils::DartLoader::Options options;
  options.mDefaultInertia = ::dart::dynamics::Inertia(0, Eigen::Vector3d::Zero(), 1e-12 * Eigen::Matrix3d::Identity());
  ::dart::utils::DartLoader loader(options);
  auto skel = loader.parseSkeleton(urdf);
  if (!skel) throw ModelError(urdf + ": DART could not load it");
  return skel;
}

/// The index in DART's skeleton of the one-DOF joint `joint` (the URDF joint's name).
inline int dofIndex(const ::dart::dynamics::Skeleton& skel, const std::string& joint) {
  const auto* j = skel.getJoint(joint);
  if (!j || j->getNumDofs() != 1)
    throw ModelError("DART's skeleton '" + skel.getName() + "' has no one-DOF joint named '" + joint + "'");
  return int(j->getDof(0)->getIndexInSkeleton());
}

/// DART's body of the URDF link `link`.
inline ::dart::dynamics::BodyNode* bodyNode(::dart::dynamics::Skeleton& skel, const std::string& link) {
  auto* b = skel.getBodyNode(link);
  if (!b) throw ModelError("DART's skeleton '" + skel.getName() + "' has no link named '" + link + "'");
  return b;
}

/// A world with DART's boxed-LCP constraint solver of `o.solver`, time step and gravity.
inline ::dart::simulation::WorldPtr makeWorld(const DartOptions& o, const Eigen::Vector3d& gravity) {
  auto world = ::dart::simulation::World::create("primer");
  world->setTimeStep(o.time_step);
  world->setGravity(gravity);
  std::shared_ptr<::dart::constraint::BoxedLcpSolver> lcp;
  if (o.solver == DartSolver::Pgs) lcp = std::make_shared<::dart::constraint::PgsBoxedLcpSolver>();
  else lcp = std::make_shared<::dart::constraint::DantzigBoxedLcpSolver>();
  world->setConstraintSolver(std::make_unique<::dart::constraint::BoxedLcpConstraintSolver>(lcp, nullptr));
  return world;
}

/// Adds the flat ground (its surface at z = o.ground_height) to `world`; returns its shape, whose
/// friction coefficient is the ground's.
inline ::dart::dynamics::ShapeNode* addGround(::dart::simulation::World& world, const DartOptions& o) {
  auto ground = ::dart::dynamics::Skeleton::create("ground");
  auto pair = ground->createJointAndBodyNodePair<::dart::dynamics::WeldJoint>();
  Eigen::Isometry3d tf = Eigen::Isometry3d::Identity();
  tf.translation() = Eigen::Vector3d(0, 0, o.ground_height - 0.5);
  pair.first->setTransformFromParentBodyNode(tf);
  auto* shape = pair.second->createShapeNodeWith<::dart::dynamics::CollisionAspect, ::dart::dynamics::DynamicsAspect>(
      std::make_shared<::dart::dynamics::BoxShape>(Eigen::Vector3d(1000, 10, 1)));
  shape->getDynamicsAspect()->setRestitutionCoeff(0);
  ground->setMobile(false);
  world.addSkeleton(ground);
  return shape;
}

/// A sphere of `radius` on `body` whose lowest point is the body point p while the body's z axis
/// is vertical (a point foot; inelastic).
inline ::dart::dynamics::ShapeNode* addFootSphere(::dart::dynamics::BodyNode& body, const Eigen::Vector3d& p,
                                                  double radius) {
  auto* shape = body.createShapeNodeWith<::dart::dynamics::CollisionAspect, ::dart::dynamics::DynamicsAspect>(
      std::make_shared<::dart::dynamics::SphereShape>(radius));
  Eigen::Isometry3d tf = Eigen::Isometry3d::Identity();
  tf.translation() = p + Eigen::Vector3d(0, 0, radius);
  shape->setRelativeTransform(tf);
  shape->getDynamicsAspect()->setRestitutionCoeff(0);
  return shape;
}

}  // namespace primer
