#pragma once
// The DART world of the plants (dart/biped_plant.hpp, dart/vlip_plant.hpp): the URDF loaded as
// primer reads it, a flat box for the ground, spheres at the point feet, the LCP solver.
//
// Friction model: Coulomb with the same coefficient on the ground and on each foot. DART combines
// the two shapes' coefficients by their minimum (so the ground's μ is the contact's) and applies
// it per tangent direction (a pyramid whose faces are the x and y axes: in the x-z plane of a
// planar robot it is the circular cone, as F_y = 0). Solver and detector: dart/options.hpp.
#include <dart/collision/CollisionObject.hpp>
#include <dart/collision/CollisionResult.hpp>
#include <dart/collision/dart/DARTCollisionDetector.hpp>
#include <dart/collision/fcl/FCLCollisionDetector.hpp>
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
#include <dart/common/LocalResourceRetriever.hpp>
#include <dart/common/Uri.hpp>
#include <dart/utils/CompositeResourceRetriever.hpp>
#include <dart/utils/PackageResourceRetriever.hpp>
#include <dart/utils/urdf/DartLoader.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "primer/dart/options.hpp"
#include "primer/model/errors.hpp"
#include "primer/model/urdf_loader.hpp"

namespace primer {

/// DART's skeleton of a URDF file. A link without <inertial> is massless, as primer reads it
/// (DART's loader would give it 1 kg and a unit inertia); its moment of inertia is 1e-12 kg m²,
/// as DART refuses (with a warning) an exact zero.
///
/// DART reads the text of primer's XML pass (detail::prepareUrdf: the same robot as the Model),
/// and nothing DART would abort the process on or fail without a reason reaches it: a relative
/// path is made absolute (DART cannot open one), a missing, unreadable or non-XML file, a sphere,
/// box, cylinder or mesh scale that is not > 0 (DART asserts) and a mesh file that does not exist
/// (resolved as DART does: relative to the URDF's folder, file://, package://) are ModelErrors
/// naming the file and the element. A package://NAME/... mesh is looked up in a folder NAME above
/// the URDF (the ROS layout) and in ROS_PACKAGE_PATH, and that folder is given to DART.
inline ::dart::dynamics::SkeletonPtr loadUrdf(const std::string& urdf) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path path = fs::absolute(urdf, ec).lexically_normal();
  const std::string file = ec ? urdf : path.string();
  if (!fs::exists(path, ec)) throw ModelError(file + ": no such file");
  if (fs::is_directory(path, ec)) throw ModelError(file + ": is a folder, not a URDF file");
  std::ifstream in(path);
  if (!in) throw ModelError(file + ": cannot be read (check its permissions)");
  std::stringstream text;
  text << in.rdbuf();
  TiXmlDocument doc;
  std::vector<std::string> warnings;  // the Model built from this file carries them
  const detail::PreparedUrdf prepared = detail::prepareUrdf(doc, text.str(), file, warnings);
  std::vector<std::string> log;
  if (!detail::parseUrdfCaptured(prepared.text, log)) {
    std::string said;
    for (const std::string& l : log) said += (said.empty() ? ": " : "; ") + l;
    throw ModelError(file + ": urdfdom rejected the model" + said);
  }
  const std::vector<detail::MeshRef> meshes = detail::checkGeometry(file, prepared.robot);

  // The retrievers DART's loader builds for itself, here so that the meshes are found through them.
  auto local = std::make_shared<::dart::common::LocalResourceRetriever>();
  auto package = std::make_shared<::dart::utils::PackageResourceRetriever>(local);
  auto retriever = std::make_shared<::dart::utils::CompositeResourceRetriever>();
  retriever->addSchemaRetriever("file", local);
  retriever->addSchemaRetriever("package", package);
  const ::dart::common::Uri base = ::dart::common::Uri::createFromPath(file);
  auto packageFolder = [&](const std::string& name) -> std::string {
    for (fs::path d = path.parent_path(); !d.empty(); d = d.parent_path()) {
      if (d.filename() == name) return d.string();
      if (d == d.parent_path()) break;
    }
    const char* ros = std::getenv("ROS_PACKAGE_PATH");
    std::stringstream dirs(ros ? ros : "");
    for (std::string d; std::getline(dirs, d, ':');) {
      if (d.empty()) continue;
      if (fs::path(d).filename() == name && fs::is_directory(d, ec)) return d;
      if (fs::is_directory(fs::path(d) / name, ec)) return (fs::path(d) / name).string();
    }
    return "";
  };
  for (const detail::MeshRef& mesh : meshes) {
    const std::string what = file + ": link '" + mesh.link + "' " + mesh.element + " <mesh filename='" + mesh.filename + "'>";
    ::dart::common::Uri uri;
    if (!uri.fromRelativeUri(base, mesh.filename))
      throw ModelError(what + ": not a path or URI DART can read; give the mesh's path relative to the URDF's folder");
    const std::string scheme = uri.mScheme.get_value_or("file");
    std::string resolved = uri.getFilesystemPath();  // the file DART will open
    if (scheme == "package") {
      const std::string name = uri.mAuthority.get_value_or("");
      const std::string folder = packageFolder(name);
      if (folder.empty())
        throw ModelError(what + ": no package '" + name + "' found (a folder '" + name + "' above " +
                         path.parent_path().string() + ", or in ROS_PACKAGE_PATH); DART reads package:// from a "
                         "known package folder only: set ROS_PACKAGE_PATH, or give the mesh's path relative to the "
                         "URDF's folder");
      package->addPackageDirectory(name, folder);
      resolved = (fs::path(folder) / fs::path(uri.mPath.get_value_or("")).relative_path()).string();
    } else if (scheme != "file") {
      throw ModelError(what + ": DART reads meshes from files and package:// URIs here, not " + scheme +
                       "://; give the mesh's path relative to the URDF's folder");
    }
    if (!retriever->exists(uri))
      throw ModelError(what + ": the mesh file " + resolved + " does not exist (a relative path is read from the " +
                       (scheme == "package" ? "package's folder" : "URDF's folder") + ")");
  }

  ::dart::utils::DartLoader::Options options;
  options.mResourceRetriever = retriever;
  options.mDefaultInertia = ::dart::dynamics::Inertia(0, Eigen::Vector3d::Zero(), 1e-12 * Eigen::Matrix3d::Identity());
  ::dart::utils::DartLoader loader(options);
  auto skel = loader.parseSkeletonString(prepared.text, base);
  if (!skel)
    throw ModelError(file + ": DART could not build a skeleton from it, though its XML, urdfdom's reading of it, its "
                     "geometry sizes and its mesh files were checked: is a mesh in a format DART's mesh reader "
                     "(assimp) cannot read? (DART printed its reason on stderr)");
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

/// A world with DART's boxed-LCP constraint solver of `o.solver`, the collision detector of
/// `o.detector`, time step and gravity.
inline ::dart::simulation::WorldPtr makeWorld(const DartOptions& o, const Eigen::Vector3d& gravity) {
  validate(o);
  auto world = ::dart::simulation::World::create("primer");
  world->setTimeStep(o.time_step);
  world->setGravity(gravity);
  std::shared_ptr<::dart::constraint::BoxedLcpSolver> lcp;
  if (o.solver == DartSolver::Pgs) lcp = std::make_shared<::dart::constraint::PgsBoxedLcpSolver>();
  else lcp = std::make_shared<::dart::constraint::DantzigBoxedLcpSolver>();
  world->setConstraintSolver(std::make_unique<::dart::constraint::BoxedLcpConstraintSolver>(lcp, nullptr));
  if (o.detector == DartDetector::Dart)
    world->getConstraintSolver()->setCollisionDetector(::dart::collision::DARTCollisionDetector::create());
  else
    world->getConstraintSolver()->setCollisionDetector(::dart::collision::FCLCollisionDetector::create());
  return world;
}

/// Adds the flat ground (its surface at z = o.ground_height) to `world`; returns its shape, whose
/// friction coefficient is the ground's.
inline ::dart::dynamics::ShapeNode* addGround(::dart::simulation::World& world, const DartOptions& o) {
  auto ground = ::dart::dynamics::Skeleton::create("ground");
  auto pair = ground->createJointAndBodyNodePair<::dart::dynamics::WeldJoint>();
  Eigen::Isometry3d tf = Eigen::Isometry3d::Identity();
  tf.translation() = Eigen::Vector3d(o.ground_x, 0, o.ground_height - 0.5);
  pair.first->setTransformFromParentBodyNode(tf);
  auto* shape = pair.second->createShapeNodeWith<::dart::dynamics::CollisionAspect, ::dart::dynamics::DynamicsAspect>(
      std::make_shared<::dart::dynamics::BoxShape>(Eigen::Vector3d(o.ground_length, 10, 1)));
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

/// A foot's contact after a DART step.
struct DartContact {
  bool touching = false;                            ///< the foot has a contact with the ground
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< ground force on the foot, world, N
  Eigen::Vector3d slip_velocity = Eigen::Vector3d::Zero();  ///< the foot's material point at the contact, world, m/s
  double normal() const { return force.z(); }
  double tangential() const { return std::hypot(force.x(), force.y()); }
  /// |F_t|/F_n, or +inf without a positive normal force.
  double ratio() const { return normal() > 0 ? tangential() / normal() : HUGE_VAL; }
  double slipSpeed() const { return std::hypot(slip_velocity.x(), slip_velocity.y()); }
};

/// Throws InputError unless x has the model's nq entries (who: the plant, what: the argument).
inline void checkCoordinates(const Model& m, const Eigen::VectorXd& x, const char* who, const char* what) {
  if (x.size() != m.nq)
    throw InputError(std::string(who) + ": " + what + " has size " + std::to_string(x.size()) + ", the model has nq = " +
                     std::to_string(m.nq));
}

/// The contact of the foot sphere `shape` on `body` with the ground in the world's last collision
/// result: the summed force on the foot, the slip velocity of the foot's material point there.
inline DartContact footContact(const ::dart::simulation::World& world, const ::dart::dynamics::ShapeFrame* shape,
                               const ::dart::dynamics::BodyNode& body) {
  DartContact fc;
  const auto& result = world.getLastCollisionResult();
  for (std::size_t c = 0; c < result.getNumContacts(); ++c) {
    const auto& k = result.getContact(c);
    const bool first = k.collisionObject1->getShapeFrame() == shape;
    if (!first && k.collisionObject2->getShapeFrame() != shape) continue;
    fc.touching = true;
    fc.force += first ? k.force : Eigen::Vector3d(-k.force);
    const Eigen::Vector3d local = body.getWorldTransform().inverse() * k.point;
    fc.slip_velocity = body.getLinearVelocity(local);
  }
  return fc;
}

}  // namespace primer
