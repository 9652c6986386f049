// Spatial bipeds with closed-chain legs against DART (an independent engine): the mass matrix and
// the energies, and the constrained point-foot stance. DART sees the URDF's open tree on a free
// root (tests/dart_tree.hpp); primer's GRF at the foot and its loop forces at the rods' ends,
// applied in DART as external forces beside the inputs, must hold the foot still, keep the rods'
// length (φ̈ = 0 from DART's own point accelerations) and give primer's joint and stance
// accelerations (the latter from the Z-Y-X rates in closed form).
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include <dart/constraint/BallJointConstraint.hpp>
#include <dart/constraint/ConstraintSolver.hpp>
#include <dart/dynamics/BallJoint.hpp>
#include <dart/simulation/World.hpp>

#include "primer/dart/template_walker.hpp"
#include "primer/hzd/harpy_template.hpp"
#include "primer/hzd/impact.hpp"
#include "primer/sim/template_walker.hpp"
#include "primer/model/loop_closure.hpp"
#include "primer/model/robots.hpp"
#include "primer/model/stance.hpp"
#include "primer/model/urdf_loader.hpp"
#include "dart_tree.hpp"
#include "pinned_step.hpp"
#include "random_states.hpp"

using namespace primer;

namespace {

struct Robot {
  std::string urdf;
  StanceOptions stance;
};

std::vector<Robot> robots() {
  StanceOptions rod;
  rod.contact_link = "left_tarsus";
  rod.contact_point = Eigen::Vector3d(0, 0, -0.2);
  rod.kind = StanceKind::Spatial;
  rod.point_foot = true;
  StanceOptions rod_right = rod;
  rod_right.contact_link = "right_tarsus";
  StanceOptions harpy = rod;  // the shipped Harpy-class robot (model/robots.hpp, harpy())
  harpy.contact_link = "left_foot";
  harpy.contact_point = Eigen::Vector3d(0, 0, -0.027);
  StanceOptions harpy_right = harpy;
  harpy_right.contact_link = "right_foot";
  const std::string rod_urdf = std::string(PRIMER_TEST_DATA) + "/rod_biped.urdf", harpy_urdf = modelPath("harpy.urdf");
  return {{rod_urdf, rod}, {rod_urdf, rod_right}, {harpy_urdf, harpy}, {harpy_urdf, harpy_right}};
}

/// The stance link's world angular velocity and acceleration from the Z-Y-X rates (yaw ψ, pitch
/// θ, roll φ): ω = ψ̇ z + θ̇ R_z y + φ̇ R_z R_y x, differentiated.
void eulerRates(double psi, double th, double dpsi, double dth, double dphi, double ddpsi, double ddth, double ddphi,
                Eigen::Vector3d& w, Eigen::Vector3d& dw) {
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(psi, z).toRotationMatrix();
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(th, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d y1 = Rz * Eigen::Vector3d::UnitY(), x2 = Rz * Ry * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d w1 = dpsi * z, w2 = w1 + dth * y1;
  w = w2 + dphi * x2;
  dw = ddpsi * z + ddth * y1 + dth * w1.cross(y1) + ddphi * x2 + dphi * w2.cross(x2);
}

}  // namespace

TEST_CASE("DART loops: mass matrix, energies, the constrained point-foot stance and the CoM's and bodies' Jacobians agree with DART's", "[dart][loops]") {
  std::mt19937 rng(21);
  int states = 0;
  for (const Robot& r : robots()) {
    const Model m = loadModel(r.urdf, r.stance);
    Data<double> d(m);
    test::DartTree dart(m, r.urdf);
    auto skel = dart.skeleton();
    const int n = int(skel->getNumDofs());
    for (int trial = 0; trial < 50; ++trial, ++states) {
      Eigen::VectorXd q, qd;
      test::randomClosedState(m, rng, q, qd);
      const Eigen::VectorXd u = test::randomInput(m, rng);
      // D = Tᵀ M_DART T with q̇_DART = T q̇ (linear in q̇ at fixed q), and the energies.
      const Eigen::MatrixXd T = dart.velocityMap(q);
      dart.setState(q, qd);
      const Eigen::MatrixXd D = massMatrix(m, d, q);
      CHECK((D - T.transpose() * skel->getMassMatrix() * T).cwiseAbs().maxCoeff() < 1e-11 * test::scaleOf(D));
      const double ke = kineticEnergy(m, d, q, qd);
      CHECK(std::abs(ke - skel->computeKineticEnergy()) < 1e-10 * std::max(1.0, ke));
      const double pe = -skel->getMass() * m.gravity.dot(skel->getCOM());
      CHECK(std::abs(potentialEnergy(m, d, q) - pe) < 1e-10 * std::max(1.0, std::abs(pe)));

      // primer's stance with its loops, then DART's forward dynamics of the open tree under the
      // same inputs, the GRF at the foot and ±λ at each loop's points.
      REQUIRE(stanceAcceleration(m, d, q, qd, u) == Status::Ok);
      forwardKinematics(m, d, q);
      skel->clearExternalForces();
      Eigen::VectorXd tau = Eigen::VectorXd::Zero(n);
      for (std::size_t k = 0; k < m.actuators.size(); ++k)
        tau(int(skel->getDof(m.actuators[k].name)->getIndexInSkeleton())) = u(int(k));
      skel->setForces(tau);
      for (std::size_t t = 0; t < m.thrusters.size(); ++t) {
        const Thruster& th = m.thrusters[t];  // its body is its URDF link (no merged frame)
        const double ut = u(int(m.actuators.size() + t));
        skel->getBodyNode(m.bodies[th.at.body].name)
            ->addExtForce(ut * th.direction, th.at.point, true, true);  // in the link's frame, at its point
      }
      auto* foot = dart.body(r.stance.contact_link);
      foot->addExtForce(d.F, r.stance.contact_point, false, true);
      int row = 0;
      for (const LoopClosure& l : m.loops) {
        const Eigen::Vector3d pa = pointPosition(d, l.a), pb = pointPosition(d, l.b);
        const Eigen::Vector3d e = (pa - pb).normalized();
        const Eigen::Vector3d force = d.lambda(row++) * e;
        // The points in the URDF links' frames (the rod's links are not merged in this robot).
        dart.body(m.bodies[l.a.body].name)->addExtForce(force, l.a.point, false, true);
        dart.body(m.bodies[l.b.body].name)->addExtForce(-force, l.b.point, false, true);
      }
      skel->computeForwardDynamics();
      const double scale = test::scaleOf(d.qdd);
      // The foot holds still.
      CHECK(foot->getLinearAcceleration(r.stance.contact_point).norm() < 1e-10 * scale);
      // The joints accelerate as primer says.
      const Eigen::VectorXd qdd_dart = dart.jointAccelerations();
      for (int i : dart.jointCoordinates()) CHECK(std::abs(qdd_dart(i) - d.qdd(i)) < 1e-10 * scale);
      // The stance link turns as primer's Z-Y-X accelerations say.
      Eigen::Vector3d w, dw;
      const int iy = m.coordinate("stance_yaw"), ir = m.coordinate("stance_roll"), ip = m.qn;
      eulerRates(q(iy), q(ip), qd(iy), qd(ip), qd(ir), d.qdd(iy), d.qdd(ip), d.qdd(ir), w, dw);
      CHECK((foot->getAngularVelocity() - w).norm() < 1e-12 * std::max(1.0, w.norm()));
      CHECK((foot->getAngularAcceleration() - dw).norm() < 1e-10 * scale);
      // Every rod keeps its length: φ̈ = e·r̈ + (|ṙ|² − (e·ṙ)²)/|r| = 0 from DART's points.
      for (const LoopClosure& l : m.loops) {
        auto* ba = dart.body(m.bodies[l.a.body].name);
        auto* bb = dart.body(m.bodies[l.b.body].name);
        const Eigen::Vector3d rr = ba->getWorldTransform() * l.a.point - bb->getWorldTransform() * l.b.point;
        const Eigen::Vector3d rv = ba->getLinearVelocity(l.a.point) - bb->getLinearVelocity(l.b.point);
        const Eigen::Vector3d ra = ba->getLinearAcceleration(l.a.point) - bb->getLinearAcceleration(l.b.point);
        const double nn = rr.norm(), er = rr.dot(rv) / nn;
        CHECK(std::abs(rr.dot(ra) / nn + (rv.squaredNorm() - er * er) / nn) < 1e-10 * scale);
        CHECK(std::abs(nn - l.distance) < 1e-12);
      }
      // The centre of mass's and every body's angular Jacobian and J̇q̇ (the template embedding's
      // terms) against DART's velocities and accelerations.
      forwardKinematics(m, d, q);
      biasAccelerations(m, d, qd);
      Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, m.nq);
      comJacobian(m, d, J);
      CHECK((skel->getCOM() - centerOfMass(m, d)).norm() < 1e-12);
      CHECK((skel->getCOMLinearVelocity() - J * qd).norm() < 1e-12 * test::scaleOf(qd));
      CHECK((skel->getCOMLinearAcceleration() - J * d.qdd - comBias(m, d)).norm() < 1e-10 * scale);
      for (std::size_t i = 0; i < m.bodies.size(); ++i) {
        const auto* b = skel->getBodyNode(m.bodies[i].name);
        if (!b) continue;  // a virtual body of the stance (p_1, the stance rotations)
        angularJacobian(m, d, int(i), J);
        const Eigen::Vector3d dw = d.R[i] * d.a[i].head<3>();
        CHECK((b->getAngularVelocity() - J * qd).norm() < 1e-12 * test::scaleOf(qd));
        CHECK((b->getAngularAcceleration() - J * d.qdd - dw).norm() < 1e-10 * scale);
      }
    }
  }
  CHECK(states >= 200);
}

TEST_CASE("DART loops: the spatial impact with the loops held, in DART's mass matrix and Jacobians", "[dart][loops]") {
  // primer's impulses at the swing foot and the rods' ends, applied to DART's skeleton as the
  // velocity change M_DART⁻¹ Σ J_DARTᵀ P (DART's inertia and kinematics), must give primer's q̇⁺ and
  // stop the swing foot and the rods' stretching in DART's own point velocities.
  std::mt19937 rng(23);
  const Model m = harpy();
  const std::string urdf = modelPath("harpy.urdf");
  const Relabeling rl = harpyRelabeling(m);
  Data<double> d(m);
  test::DartTree dart(m, urdf);
  auto skel = dart.skeleton();
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q, qd;
    test::randomClosedState(m, rng, q, qd);
    const ImpactResult imp = impactMap(m, d, rl, q, qd);
    REQUIRE(imp.status == Status::Ok);
    const Eigen::MatrixXd T = dart.velocityMap(q);
    dart.setState(q, qd);
    forwardKinematics(m, d, q);
    auto* swing = dart.body("right_foot");
    Eigen::VectorXd p = skel->getLinearJacobian(swing, Eigen::Vector3d(0, 0, -0.027)).transpose() * imp.impulse;
    int row = 0;
    std::vector<Eigen::MatrixXd> rod_jacobians;
    for (const LoopClosure& l : m.loops) {
      const Eigen::Vector3d e = (pointPosition(d, l.a) - pointPosition(d, l.b)).normalized();
      const Eigen::MatrixXd Ja = skel->getLinearJacobian(dart.body(m.bodies[l.a.body].name), l.a.point);
      const Eigen::MatrixXd Jb = skel->getLinearJacobian(dart.body(m.bodies[l.b.body].name), l.b.point);
      rod_jacobians.push_back(e.transpose() * (Ja - Jb));
      p += rod_jacobians.back().transpose() * imp.loop_impulse(row++);
    }
    const Eigen::VectorXd v_plus = skel->getVelocities() + skel->getMassMatrix().ldlt().solve(p);
    const double scale = test::scaleOf(T * qd);
    CHECK((v_plus - T * imp.dq_plus).cwiseAbs().maxCoeff() < 1e-9 * scale);
    CHECK((skel->getLinearJacobian(swing, Eigen::Vector3d(0, 0, -0.027)) * v_plus).norm() < 1e-9 * scale);
    for (const Eigen::MatrixXd& Jr : rod_jacobians) CHECK(std::abs((Jr * v_plus)(0)) < 1e-9 * scale);
  }
}

TEST_CASE("DART loops: a passive fall on the pinned foot, DART's rods against primer's closures", "[dart][loops]") {
  // Harpy leaning 0.1 rad on its pinned left foot, u = 0, 0.2 s. DART has no distance constraint:
  // each rod is a light body (1 g) on a ball joint at its femur point, held on its tarsus point by
  // a BallJointConstraint, and the foot is held on the world by another. primer: the constrained
  // stance under RK4 (1 ms) with projectOntoLoops after each step. The joints must move alike, and
  // each simulator's rod length stays near 0.32 m (docs/models.md, "Drift").
  namespace dd = ::dart::dynamics;
  const Model m = harpy();
  Data<double> d(m);
  Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(m.closed_configuration.data(), m.nq);
  q0(m.qn) = 0.1;
  q0 = closeLoops(m, q0);
  test::DartTree dart(m, modelPath("harpy.urdf"));
  auto skel = dart.skeleton();
  dart.setState(q0, Eigen::VectorXd::Zero(m.nq));
  forwardKinematics(m, d, q0);
  auto world = ::dart::simulation::World::create();
  world->setGravity(m.gravity);
  std::vector<dd::BodyNode*> rods;
  std::vector<std::shared_ptr<::dart::constraint::BallJointConstraint>> holds;
  for (const LoopClosure& l : m.loops) {
    // The rod from the femur point a to the tarsus point b, along its body z.
    const Eigen::Vector3d pa = pointPosition(d, l.a), pb = pointPosition(d, l.b);
    auto* femur = dart.body(m.bodies[l.a.body].name);
    dd::BallJoint::Properties jp;
    jp.mName = l.name + "_ball";
    jp.mT_ParentBodyToJoint = Eigen::Isometry3d::Identity();
    jp.mT_ParentBodyToJoint.translation() = l.a.point;
    dd::BodyNode::Properties bp;
    bp.mName = l.name;
    bp.mInertia.setMass(1e-3);
    bp.mInertia.setLocalCOM(Eigen::Vector3d(0, 0, l.distance / 2));
    const double Ir = 1e-3 * l.distance * l.distance / 12;
    bp.mInertia.setMoment(Ir, Ir, 1e-8, 0, 0, 0);
    auto pair = skel->createJointAndBodyNodePair<dd::BallJoint>(femur, jp, bp);
    const Eigen::Matrix3d Rw = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), pb - pa).toRotationMatrix();
    pair.first->setPositions(dd::BallJoint::convertToPositions(femur->getWorldTransform().linear().transpose() * Rw));
    rods.push_back(pair.second);
    holds.push_back(std::make_shared<::dart::constraint::BallJointConstraint>(pair.second,
                                                                              dart.body(m.bodies[l.b.body].name), pb));
  }
  auto* foot = dart.body("left_foot");
  holds.push_back(std::make_shared<::dart::constraint::BallJointConstraint>(foot, pointPosition(d, m.contact)));
  world->addSkeleton(skel);
  world->setTimeStep(1e-4);
  for (auto& h : holds) world->getConstraintSolver()->addConstraint(h);
  double dart_drift = 0;
  for (int k = 0; k < 2000; ++k) {
    world->step();
    for (std::size_t r = 0; r < rods.size(); ++r) {
      const LoopClosure& l = m.loops[r];
      const Eigen::Vector3d tip = rods[r]->getWorldTransform() * Eigen::Vector3d(0, 0, l.distance);
      const Eigen::Vector3d b = dart.body(m.bodies[l.b.body].name)->getWorldTransform() * l.b.point;
      const Eigen::Vector3d a = dart.body(m.bodies[l.a.body].name)->getWorldTransform() * l.a.point;
      dart_drift = std::max({dart_drift, (tip - b).norm(), std::abs((a - b).norm() - l.distance)});
    }
  }
  // primer's fall.
  Eigen::VectorXd q = q0, qd = Eigen::VectorXd::Zero(m.nq);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(m.nu());
  double primer_drift = 0;
  for (int k = 0; k < 200; ++k) {
    test::pinnedStep(m, d, q, qd, u, 1e-3);
    projectOntoLoops(m, d, q, qd);
    forwardKinematics(m, d, q);
    loopResidual(m, d);
    primer_drift = std::max(primer_drift, d.loop.phi.cwiseAbs().maxCoeff());
  }
  INFO("rod length drift over the fall: DART " << dart_drift << " m, primer " << primer_drift << " m");
  CHECK(primer_drift < 1e-13);
  CHECK(dart_drift < 1e-6);
  // The same fall: every URDF joint within 2 mrad after 0.2 s (DART's 1 g rods and its first-order
  // step are the difference).
  Eigen::VectorXd qdart = Eigen::VectorXd::Zero(m.nq);
  for (int i : dart.jointCoordinates()) qdart(i) = skel->getDof(m.coordinate_names[i])->getPosition();
  double moved = 0;
  for (int i : dart.jointCoordinates()) {
    INFO(m.coordinate_names[i] << ": primer " << q(i) << ", DART " << qdart(i) << ", from " << q0(i));
    CHECK(std::abs(q(i) - qdart(i)) < 2e-3);
    moved = std::max(moved, std::abs(q(i) - q0(i)));
  }
  CHECK(moved > 0.05);  // it did fall
}

TEST_CASE("DART spatial plant: the controller's state round trips through DART in both frames, and DART's robot is the mirrored one", "[dart][loops][harpy]") {
  // DartSpatialPlant poses DART from the stance model's (q, q̇) and measures it back; in the
  // mirrored frame (after a touchdown) DART's robot is the model's mirrored in y with its legs
  // swapped. Independent of the mapping: DART's centre of mass, its velocity, the kinetic energy
  // and the stance foot's contact point against primer's, mirrored.
  std::mt19937 rng(29);
  const Model m = harpy();
  const Relabeling rl = harpyRelabeling(m);
  Data<double> d(m);
  DartSpatialPlant plant(m, modelPath("harpy.urdf"), rl);
  for (int trial = 0; trial < 40; ++trial) {
    if (trial == 20) plant.switchStance();
    const double parity = plant.parity();
    const Eigen::Matrix3d M = Eigen::Vector3d(1, parity, 1).asDiagonal();
    Eigen::VectorXd q, qd, q2, qd2;
    test::randomClosedState(m, rng, q, qd);
    projectOntoLoops(m, d, q, qd);
    plant.setState(q, qd);
    plant.measure(q2, qd2);
    CHECK((q2 - q).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((qd2 - qd).cwiseAbs().maxCoeff() < 1e-12 * test::scaleOf(qd));
    CHECK(plant.rodError() < 1e-12);
    forwardKinematics(m, d, q);
    forwardVelocities(m, d, qd);
    Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, m.nq);
    comJacobian(m, d, J);
    const auto& skel = plant.skeleton();
    const double rods = 2 * plant.rod_mass;  // DART's rods are not in the model
    CHECK(std::abs(skel->getMass() - rods - m.totalMass()) < 1e-12);
    INFO("parity " << parity);
    // DART's centre of mass is the model's and its rods' (each a rigid rod from a to b: its centre
    // of mass at the midpoint, moving at the mean of its ends' velocities).
    Eigen::Vector3d c = m.totalMass() * centerOfMass(m, d), v = m.totalMass() * (J * qd);
    for (const LoopClosure& l : m.loops) {
      c += plant.rod_mass * (pointPosition(d, l.a) + pointPosition(d, l.b)) / 2;
      v += plant.rod_mass * (pointVelocity(d, l.a) + pointVelocity(d, l.b)) / 2;
    }
    c /= skel->getMass();
    v /= skel->getMass();
    CHECK((skel->getCOM() - M * c).norm() < 1e-12);
    CHECK((skel->getCOMLinearVelocity() - M * v).norm() < 1e-12 * test::scaleOf(qd));
    CHECK((plant.footPoint() - M * pointPosition(d, m.contact)).norm() < 1e-12);
    CHECK((plant.footPoint(false) - M * pointPosition(d, rl.swing)).norm() < 1e-12);
  }
}

TEST_CASE("DART spatial plant: Harpy walks through the template in DART as on the pinned plant, and falls without the thrusters' loops", "[dart][loops][harpy]") {
  const HarpyTemplate h;
  const Model& m = h.model;
  const Relabeling& rl = h.relabeling;
  const TemplateEmbedding& e = h.embedding;
  const TemplateGait& g = h.gait;
  // The pinned plant's walk: its step time after 3 s.
  TemplateWalkConfig pinned;
  pinned.t_end = 3;
  const TemplateWalkResult p = walkTemplate(m, e, g, rl, pinned, h.q, h.qd);
  REQUIRE_FALSE(p.fell());
  const std::size_t np = p.step_times.size();
  const double pinned_step = p.step_times[np - 1] - p.step_times[np - 2];

  DartTemplateWalkConfig cfg;
  cfg.t_end = 3;
  DartSpatialPlant plant(m, modelPath("harpy.urdf"), rl);
  const DartTemplateWalkResult w = walkTemplateDart(plant, e, g, rl, cfg, h.q, h.qd);
  INFO("DART: " << w.steps << " steps, " << toString(w.fall) << " at " << w.t << " s, slide " << w.slide
                << " m, max ratio " << w.max_friction_ratio);
  CHECK_FALSE(w.fell());
  CHECK(w.steps >= 8);
  CHECK(w.slide < 5e-3);
  CHECK(w.max_rod_error < 1e-5);
  const std::size_t n = w.step_times.size();
  REQUIRE(n >= 2);
  const double step = w.step_times[n - 1] - w.step_times[n - 2];
  INFO("step time: DART " << step << " s, pinned " << pinned_step << " s");
  CHECK(std::abs(step - pinned_step) < 0.03 * pinned_step);
  CHECK(plant.parity() == (n % 2 ? -1 : 1));

  DartTemplateWalkConfig off = cfg;
  off.control.speed_share = off.control.heading_share = 0;
  DartSpatialPlant plant_off(m, modelPath("harpy.urdf"), rl);
  const DartTemplateWalkResult f = walkTemplateDart(plant_off, e, g, rl, off, h.q, h.qd);
  CHECK(f.fell());
}
