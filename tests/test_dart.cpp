// primer's dynamics against DART (an independent engine, with real contact), and the DART plant
// in closed loop. DART loads the same URDF; the comparisons go through DART's own kinematics
// (world Jacobians, classical accelerations of body points), never through primer's formulas.
#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>

#include <dart/constraint/ContactConstraint.hpp>
#include <dart/dynamics/FreeJoint.hpp>

#include "primer/dart/campaign.hpp"
#include "primer/dart/five_link_scenario.hpp"
#include "primer/hzd/gait.hpp"
#include "primer/model/dynamics.hpp"
#include "primer/model/robots.hpp"
#include "primer/model/stance.hpp"
#include "primer/sim/plant.hpp"
#include "dart_vlip.hpp"
#include "random_states.hpp"

using namespace primer;

namespace {

struct Setup {
  Model m;
  Gait gait;
  std::string urdf;
};

std::vector<Setup> bipeds() {
  std::vector<Setup> out;
  {
    Model m = fiveLinkBiped();
    Gait g = loadGait(modelPath("five_link_gait.txt"), m);
    out.push_back({std::move(m), std::move(g), modelPath("five_link_biped.urdf")});
  }
  {
    Model m = threeLinkBiped();
    Gait g = loadGait(modelPath("three_link_gait.txt"), m);
    out.push_back({std::move(m), std::move(g), modelPath("three_link_biped.urdf")});
  }
  return out;
}

/// q̇_DART = T q̇ at the plant's configuration q (the velocity map is linear in q̇).
Eigen::MatrixXd velocityMap(DartBipedPlant& p, const Eigen::VectorXd& q) {
  const int n = int(p.skeleton()->getNumDofs());
  Eigen::MatrixXd T(n, q.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    p.setState(q, Eigen::VectorXd::Unit(q.size(), i));
    T.col(i) = p.skeleton()->getVelocities();
  }
  return T;
}

/// The DART body of the physical stance foot and its foot point.
::dart::dynamics::BodyNode* stanceBody(const DartBipedPlant& p, const Setup& s) {
  const std::string& link = p.stanceLeg() ? s.m.bodies[s.gait.relabeling.swing.body].name : s.m.bodies[s.m.contact.body].name;
  return p.skeleton()->getBodyNode(link);
}

/// The joint accelerations of DART mapped to the controller's coordinates, p_1's from the stance
/// foot point's classical acceleration and the pitch's from the stance link's angular one.
Eigen::VectorXd accelerations(const DartBipedPlant& p, const Setup& s, const Eigen::MatrixXd& T) {
  const Model& m = s.m;
  const Eigen::VectorXd a = p.skeleton()->getAccelerations();
  Eigen::VectorXd qdd(m.nq);
  for (int i : m.shapeCoordinates())
    for (Eigen::Index k = 3; k < a.size(); ++k)
      if (std::abs(T(k, i)) == 1.0) qdd(i) = T(k, i) * a(k);  // the DART joint carrying ±coordinate i
  auto* b = stanceBody(p, s);
  const Eigen::Vector3d pa = b->getLinearAcceleration(m.contact.point);
  qdd(m.p1[0]) = pa.x();
  qdd(m.p1[1]) = pa.z();
  qdd(m.qn) = b->getAngularAcceleration().y();
  return qdd;
}

/// The plant's own input (joint forces, thrusts) for u, and an optional force F (world x, z) on
/// the stance foot point.
void applyInputs(DartBipedPlant& p, const Setup& s, const Eigen::VectorXd& u, const Eigen::VectorXd* F = nullptr) {
  p.skeleton()->clearExternalForces();
  p.setInput(u);
  p.applyInput();
  if (F) stanceBody(p, s)->addExtForce(Eigen::Vector3d((*F)(0), 0, (*F)(1)), s.m.contact.point, false, true);
}

/// Calls check(s, p, q, q̇, u) on `trials` random states and inputs of each biped, for either
/// stance leg (p is the biped's plant, with its legs swapped for the second half).
template <class Check>
void forRandomStates(unsigned seed, int trials, Check check) {
  std::mt19937 rng(seed);
  for (auto& s : bipeds()) {
    DartBipedPlant p(s.m, s.urdf, s.gait.relabeling);
    for (int leg = 0; leg < 2; ++leg) {
      if (leg) p.swapLegs();
      for (int trial = 0; trial < trials; ++trial) {
        const Eigen::VectorXd q = test::randomConfiguration(s.m, rng), dq = test::randomVector(s.m.nq, rng, 2.0);
        const Eigen::VectorXd u = test::randomInput(s.m, rng);
        check(s, p, q, dq, u);
      }
    }
  }
}

}  // namespace

TEST_CASE("DART plant: the stance coordinates map onto DART and back, for either stance leg", "[dart]") {
  forRandomStates(11, 20, [](const Setup& s, DartBipedPlant& p, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                             const Eigen::VectorXd&) {
    p.setState(q, dq);
    Eigen::VectorXd q2, dq2;
    p.state(q2, dq2);
    CHECK((q2 - q).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((dq2 - dq).cwiseAbs().maxCoeff() < 1e-12);
    // The foot point is at p_1 in DART's own kinematics.
    const Eigen::Vector3d f = p.footPosition();
    CHECK(std::abs(f.x() - q(s.m.p1[0])) < 1e-12);
    CHECK(std::abs(f.y()) < 1e-12);
    CHECK(std::abs(f.z() - q(s.m.p1[1])) < 1e-12);
  });
}

TEST_CASE("DART plant: a negated relabelling maps the compass biped's relative hip for either stance leg", "[dart]") {
  StanceOptions so;
  so.contact_link = "left_leg";
  so.contact_point = Eigen::Vector3d(0, 0, -1.0);
  Setup s{loadModel(modelPath("compass_biped.urdf"), so), Gait{}, modelPath("compass_biped.urdf")};
  s.gait.relabeling = Relabeling::make(s.m, {}, {"hip"}, "right_leg", Eigen::Vector3d(0, 0, -1.0));
  const Model& m = s.m;
  DartBipedPlant p(m, s.urdf, s.gait.relabeling);
  Data<double> d(m);
  std::mt19937 rng(17);
  for (int leg = 0; leg < 2; ++leg) {
    if (leg) p.swapLegs();
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng), dq = test::randomVector(m.nq, rng, 2.0);
      p.setState(q, dq);
      // The model's swing foot is DART's other foot, wherever the legs' names put it.
      forwardKinematics(m, d, q);
      CHECK((p.footPosition(false) - pointPosition(d, s.gait.relabeling.swing)).norm() < 1e-12);
      const Eigen::MatrixXd T = velocityMap(p, q);
      const Eigen::MatrixXd D = massMatrix(m, d, q);
      CHECK((D - T.transpose() * p.skeleton()->getMassMatrix() * T).cwiseAbs().maxCoeff() < 1e-11 * test::scaleOf(D));
      // A hip torque reaches the physical hip with the relabelling's sign: the accelerations agree.
      p.setState(q, dq);
      const Eigen::VectorXd u = test::randomInput(m, rng);
      const Eigen::VectorXd qdd = D.ldlt().solve(inputMatrix(m, d, q) * u - nonlinearEffects(m, d, q, dq));
      applyInputs(p, s, u);
      p.skeleton()->computeForwardDynamics();
      CHECK((qdd - accelerations(p, s, T)).cwiseAbs().maxCoeff() < 1e-9 * test::scaleOf(qdd));
    }
  }
}

TEST_CASE("DART plant: mass matrix, bias forces and inputs agree with DART's", "[dart]") {
  forRandomStates(12, 10, [](const Setup& s, DartBipedPlant& p, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                             const Eigen::VectorXd& u) {
    const Model& m = s.m;
    Data<double> d(m);
    const Eigen::MatrixXd T = velocityMap(p, q);
    p.setState(q, dq);
    // D = Tᵀ D_DART T (the kinetic energies agree for every q̇), and the energies themselves.
    const Eigen::MatrixXd D = massMatrix(m, d, q);
    const Eigen::MatrixXd Dd = T.transpose() * p.skeleton()->getMassMatrix() * T;
    CHECK((D - Dd).cwiseAbs().maxCoeff() < 1e-11 * test::scaleOf(D));
    const double ke = kineticEnergy(m, d, q, dq);
    CHECK(std::abs(ke - p.skeleton()->computeKineticEnergy()) < 1e-11 * std::max(1.0, ke));
    // The potential energy from DART's centre of mass (DART's computePotentialEnergy() puts
    // each body's mass at its frame origin, not at its COM: not comparable).
    const double pe = -p.skeleton()->getMass() * m.gravity.dot(p.skeleton()->getCOM());
    CHECK(std::abs(potentialEnergy(m, d, q) - pe) < 1e-11 * std::max(1.0, std::abs(pe)));
    // Free flight under u and gravity: q̈ = D⁻¹(B u − H) against DART's forward dynamics.
    const Eigen::VectorXd H = nonlinearEffects(m, d, q, dq);
    const Eigen::MatrixXd B = inputMatrix(m, d, q);
    const Eigen::VectorXd qdd = D.ldlt().solve(B * u - H);
    applyInputs(p, s, u);
    p.skeleton()->computeForwardDynamics();
    const Eigen::VectorXd qdd_dart = accelerations(p, s, T);
    CHECK((qdd - qdd_dart).cwiseAbs().maxCoeff() < 1e-9 * test::scaleOf(qdd));
  });
}

TEST_CASE("DART plant: perturbed inertias reach DART's bodies", "[dart]") {
  // sim/plant.hpp's perturbInertia on the controller's model, given to DART: DART's mass matrix
  // is then the perturbed model's, not the nominal one's.
  std::mt19937 rng(14);
  Setup s = bipeds().front();  // the five-link biped: one URDF link per body
  Model perturbed = s.m;
  perturbInertia(perturbed, 0.1, 7);
  DartBipedPlant p(s.m, s.urdf, s.gait.relabeling);
  p.setInertias(perturbed);
  Data<double> d(perturbed), dn(s.m);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(s.m, rng);
    const Eigen::MatrixXd T = velocityMap(p, q);
    const Eigen::MatrixXd Dd = T.transpose() * p.skeleton()->getMassMatrix() * T;
    const Eigen::MatrixXd D = massMatrix(perturbed, d, q);
    CHECK((D - Dd).cwiseAbs().maxCoeff() < 1e-11 * test::scaleOf(D));
    CHECK((massMatrix(s.m, dn, q) - Dd).cwiseAbs().maxCoeff() > 1e-3 * test::scaleOf(D));
  }
  // A model that merges links (the three-link biped's hip mass on the torso) is refused.
  Setup t = bipeds().back();
  DartBipedPlant p3(t.m, t.urdf, t.gait.relabeling);
  CHECK_THROWS_WITH(p3.setInertias(t.m), Catch::Contains("merges URDF links"));
}

TEST_CASE("DART plant: pinned stance accelerations and the GRF agree with DART's", "[dart]") {
  // primer's stance GRF, applied in DART as an external force at the foot, must hold the foot
  // still (zero classical acceleration) and give primer's joint and pitch accelerations.
  forRandomStates(13, 10, [](const Setup& s, DartBipedPlant& p, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                             const Eigen::VectorXd& u) {
    const Model& m = s.m;
    Data<double> d(m);
    REQUIRE(stanceAcceleration(m, d, q, dq, u) == Status::Ok);
    const Eigen::MatrixXd T = velocityMap(p, q);
    p.setState(q, dq);
    const Eigen::VectorXd F = d.F;
    applyInputs(p, s, u, &F);
    p.skeleton()->computeForwardDynamics();
    const Eigen::VectorXd qdd_dart = accelerations(p, s, T);
    const double scale = test::scaleOf(d.qdd);
    CHECK(std::abs(qdd_dart(m.p1[0])) < 1e-9 * scale);
    CHECK(std::abs(qdd_dart(m.p1[1])) < 1e-9 * scale);
    CHECK((qdd_dart - d.qdd).cwiseAbs().maxCoeff() < 1e-9 * scale);
  });
}

TEST_CASE("DART plant: the rigid impact map agrees with DART's impact on good ground", "[dart]") {
  // At the gait's pre-impact state the swing foot meets the ground; one DART step of h = 1e-6 s
  // with both feet on the ground (the LCP decides which contact pushes) against primer's impact
  // map (the old stance foot leaves without an impulse). The step's smooth part moves the
  // velocities by O(h · q̈) ≈ 1e-4 (q̈ ≲ 100), the tolerance.
  const double erp = ::dart::constraint::ContactConstraint::getErrorReductionParameter();
  ::dart::constraint::ContactConstraint::setErrorReductionParameter(0);  // no penetration correction
  for (auto& s : bipeds()) {
    const Model& m = s.m;
    DartOptions o;
    o.time_step = 1e-6;
    o.foot_radius = 1e-5;
    // FCL: with DART's analytic detector the three-link biped's post-impact velocities differ
    // from the map by 8e-4 (the tolerance's 2.5 times; the five-link's agree); not yet analysed.
    o.detector = DartDetector::Fcl;
    DartBipedPlant p(m, s.urdf, s.gait.relabeling, o);
    p.setFriction(1.0);
    Data<double> d(m);
    const double ratio = impactVelocityRatio(m, s.gait.vc, s.gait.gains, s.gait.dtheta_plus);
    Eigen::VectorXd x = stateOnManifold(m, s.gait.vc, s.gait.vc.theta_minus, s.gait.dtheta_plus / ratio);
    Eigen::VectorXd q = x.head(m.nq), dq = x.tail(m.nq);
    forwardKinematics(m, d, q);
    const double swing_z = pointPosition(d, s.gait.relabeling.swing).z();
    INFO(m.source << ": swing foot height at theta_minus " << swing_z);
    REQUIRE(std::abs(swing_z) < 1e-6);
    q(m.p1[1]) -= 2e-6;  // both feet just below the surface, so that DART sees both contacts
    const ImpactResult imp = impactMap(m, d, s.gait.relabeling, q, dq);
    REQUIRE(imp.status == Status::Ok);
    p.setState(q, dq);
    p.step();
    REQUIRE(p.swingContact().touching);
    Eigen::VectorXd q2, dq2;
    p.state(q2, dq2);
    const double scale = test::scaleOf(dq);
    CHECK((dq2.head(m.nq - 3) - imp.dq_plus.head(m.nq - 3)).cwiseAbs().maxCoeff() < 1e-4 * scale);
    CHECK(std::abs(dq2(m.qn) - imp.dq_plus(m.qn)) < 1e-4 * scale);
    // The impulse on the new stance foot: DART's contact force times its step.
    const Eigen::Vector3d J = p.swingContact().force * o.time_step;
    CHECK(std::abs(J.x() - imp.impulse(0)) < 2e-3 * std::abs(imp.impulse(1)));
    CHECK(std::abs(J.z() - imp.impulse(1)) < 2e-3 * std::abs(imp.impulse(1)));
    // The old stance foot leaves with no impulse.
    CHECK(p.stanceContact().force.norm() * o.time_step < 1e-3 * std::abs(imp.impulse(1)));
  }
  ::dart::constraint::ContactConstraint::setErrorReductionParameter(erp);
}

TEST_CASE("DART ground: Coulomb friction with the ground's coefficient", "[dart]") {
  // A 2 kg ball on the ground, pulled sideways by k μ m g: it sticks for k < 1 and accelerates at
  // (k − 1) μ g for k > 1. The ball's own coefficient is larger, so this also checks that the
  // contact takes the ground's (the smaller) coefficient.
  for (const DartSolver solver : {DartSolver::Pgs, DartSolver::Dantzig}) {
    for (const double k : {0.8, 1.3}) {
      DartOptions o;
      o.solver = solver;
      auto world = makeWorld(o, Eigen::Vector3d(0, 0, -9.81));
      auto* ground = addGround(*world, o);
      const double mu = 0.3, mass = 2.0;
      ground->getDynamicsAspect()->setFrictionCoeff(mu);
      auto ball = ::dart::dynamics::Skeleton::create("ball");
      auto pair = ball->createJointAndBodyNodePair<::dart::dynamics::FreeJoint>();
      pair.second->setMass(mass);
      auto* shape = addFootSphere(*pair.second, Eigen::Vector3d::Zero(), 0.05);
      shape->getDynamicsAspect()->setFrictionCoeff(1.0);
      world->addSkeleton(ball);
      // Rolling is blocked by a large rotational inertia, so that the ball slides or sticks.
      pair.second->setMomentOfInertia(1e6, 1e6, 1e6);
      for (int i = 0; i < 4000; ++i) {
        pair.second->addExtForce(Eigen::Vector3d(k * mu * mass * 9.81, 0, 0), Eigen::Vector3d(0, 0, 0.05));
        world->step();
      }
      const double t = 4000 * o.time_step;
      const double x = pair.second->getWorldTransform().translation().x();
      INFO(toString(solver) << " k = " << k << ": x after " << t << " s = " << x);
      if (k < 1) CHECK(std::abs(x) < 1e-4);
      else CHECK(x == Approx(0.5 * (k - 1) * mu * 9.81 * t * t).epsilon(0.03));
    }
  }
}

namespace {
/// A 2 kg ball of radius 0.05 m dropped 1 mm onto the ground at x, left to settle for 0.1 s: the
/// last step's contacts.
::dart::collision::CollisionResult settledBall(const DartOptions& o, double x) {
  auto world = makeWorld(o, Eigen::Vector3d(0, 0, -9.81));
  addGround(*world, o);
  auto ball = ::dart::dynamics::Skeleton::create("ball");
  auto pair = ball->createJointAndBodyNodePair<::dart::dynamics::FreeJoint>();
  pair.second->setMass(2.0);
  addFootSphere(*pair.second, Eigen::Vector3d::Zero(), 0.05);
  world->addSkeleton(ball);
  Eigen::Vector6d pos = Eigen::Vector6d::Zero();
  pos.tail<3>() = Eigen::Vector3d(x, 0.2, 1e-3);
  ball->setPositions(pos);
  for (int i = 0; i < 400; ++i) world->step();
  return world->getLastCollisionResult();
}
}  // namespace

TEST_CASE("DART ground: the default detector is analytic, one contact at the sphere's lowest point", "[dart]") {
  // DART's own detector (the default) gives a resting sphere one contact, below its centre, that
  // carries its weight, wherever the ground box is and however long it is. FCL (DART's default,
  // offered for comparison) meshes both shapes; it is not held to this.
  for (const double x : {0.0, 3.7, -12.3}) {
    for (const auto& [length, centre] : {std::pair{1000.0, 0.0}, {50.0, 0.0}, {1000.0, 20.0}, {40.0, -5.0}}) {
      DartOptions o;
      o.ground_length = length;
      o.ground_x = centre;
      const auto result = settledBall(o, x);
      INFO("ball at x = " << x << ", ground " << length << " m long centred at x = " << centre);
      REQUIRE(result.getNumContacts() == 1);
      const auto& k = result.getContact(0);
      CHECK(std::abs(k.point.x() - x) < 1e-6);
      CHECK(std::abs(k.point.y() - 0.2) < 1e-6);
      CHECK(std::abs(k.point.z()) < 1e-3);
      CHECK(std::abs(std::abs(k.normal.z()) - 1) < 1e-9);
      CHECK(std::abs(k.force.norm() - 2.0 * 9.81) < 0.02 * 2.0 * 9.81);
    }
  }
  // The box is where its options put it: a ball at x = 30 rests on a 40 m box centred at 20 and
  // falls past the end of one centred at -5.
  DartOptions moved;
  moved.ground_length = 40;
  moved.ground_x = 20;
  CHECK(settledBall(moved, 30).getNumContacts() == 1);
  moved.ground_x = -5;
  CHECK(settledBall(moved, 30).getNumContacts() == 0);
  DartOptions fcl;
  fcl.detector = DartDetector::Fcl;
  CHECK(settledBall(fcl, 0.0).getNumContacts() >= 1);
}

TEST_CASE("DART ground: a leaning leg's contact holds its static ratio with PGS, Dantzig caps it", "[dart]") {
  // A 2 kg, 1 m rod on a 1 mm foot sphere, 30° from vertical, pushed into the ground along its
  // axis with 2 m g (gravity off): static friction needs tan 30° = 0.577 of μ = 0.7. PGS holds it.
  // DART's Dantzig solver (ODE's) sets each friction bound once per step from the normal impulse
  // solved with friction at zero; where friction raises the normal force (a contact off the
  // centre of mass: a leg) the reachable ratio falls below μ, here to about 0.46, and the foot
  // slides, while the solver reports success (docs/dart.md, "The solver").
  for (const DartSolver solver : {DartSolver::Pgs, DartSolver::Dantzig}) {
    DartOptions o;
    o.solver = solver;
    auto world = makeWorld(o, Eigen::Vector3d::Zero());
    addGround(*world, o)->getDynamicsAspect()->setFrictionCoeff(0.7);
    auto rod = ::dart::dynamics::Skeleton::create("rod");
    auto* body = rod->createJointAndBodyNodePair<::dart::dynamics::FreeJoint>().second;
    const double mass = 2.0, L = 1.0, r = 1e-3, tilt = M_PI / 6;
    ::dart::dynamics::Inertia I;
    I.setMass(mass);
    I.setMoment(mass * L * L / 12, mass * L * L / 12, 1e-6, 0, 0, 0);
    body->setInertia(I);
    addFootSphere(*body, Eigen::Vector3d(0, 0, -L / 2), r)->getDynamicsAspect()->setFrictionCoeff(0.7);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()).toRotationMatrix();
    pose.translation() = -pose.linear() * Eigen::Vector3d(0, 0, -L / 2);  // the foot's lowest point at the origin
    ::dart::dynamics::FreeJoint::setTransformOf(body, pose);
    world->addSkeleton(rod);
    const auto foot = [&] { return Eigen::Vector3d(body->getWorldTransform() * Eigen::Vector3d(0, 0, -L / 2)); };
    const Eigen::Vector3d start = foot();
    for (int i = 0; i < 4000; ++i) {
      const Eigen::Vector3d axis = body->getWorldTransform().linear() * Eigen::Vector3d::UnitZ();
      body->addExtForce(-2 * mass * 9.81 * axis, Eigen::Vector3d::Zero(), false, true);
      world->step();
    }
    const double moved = (foot() - start).head<2>().norm();
    INFO(toString(solver) << ": the foot moved " << moved << " m in 1 s");
    if (solver == DartSolver::Pgs) CHECK(moved < 1e-3);
    else CHECK(moved > 0.1);
  }
}

TEST_CASE("DART options: bad values are refused naming the field or flag", "[dart]") {
  DartOptions o;
  o.ground_length = 0;
  CHECK_THROWS_WITH(makeWorld(o, Eigen::Vector3d(0, 0, -9.81)), Catch::Contains("DartOptions.ground_length"));
  o = DartOptions{};
  o.time_step = std::nan("");
  CHECK_THROWS_WITH(makeWorld(o, Eigen::Vector3d(0, 0, -9.81)), Catch::Contains("DartOptions.time_step"));
  o = DartOptions{};
  CHECK(parseDartFlag("--detector", "fcl", o));
  CHECK(o.detector == DartDetector::Fcl);
  CHECK(parseDartFlag("--time-step", "5e-4", o));
  CHECK(o.time_step == 5e-4);
  CHECK(parseDartFlag("--ground-x", "-20", o));
  CHECK(o.ground_x == -20);
  CHECK_FALSE(parseDartFlag("--mu-floor", "0.3", o));
  CHECK_THROWS_WITH(parseDartFlag("--detector", "bullet", o), Catch::Contains("--detector: 'bullet'"));
  CHECK_THROWS_WITH(parseDartFlag("--time-step", "3e-4", o), Catch::Contains("does not divide"));
  CHECK_THROWS_WITH(parseDartFlag("--ground-length", "-1", o), Catch::Contains("--ground-length"));
  CHECK(describe(DartOptions{}).find("detector=dart") != std::string::npos);
}

TEST_CASE("DART plant: with the analytic detector the ground box's size and place do not change a walk",
          "[dart]") {
  // The primed walk onto the patch (2.5 s, three touchdowns on it) on the default ground box, a
  // 50 m one, and the default one moved 20 m along x: the same touchdowns and slide to rounding.
  five_link_scenario::Config cfg;
  cfg.t_end = 2.5;
  DartOptions o;
  const dart_five_link::Result ref = dart_five_link::run(cfg, o, false);
  REQUIRE(ref.fall == DartFall::None);
  for (const auto& [length, centre] : {std::pair{50.0, 0.0}, {1000.0, 20.0}}) {
    o.ground_length = length;
    o.ground_x = centre;
    const dart_five_link::Result r = dart_five_link::run(cfg, o, false);
    INFO("ground " << length << " m centred at " << centre << ": slide " << 1000 * r.slide << " mm against "
                   << 1000 * ref.slide);
    CHECK(r.fall == DartFall::None);
    CHECK(r.touchdowns == ref.touchdowns);
    CHECK(std::abs(r.slide - ref.slide) < 1e-6);
  }
}

TEST_CASE("DART plant: the gait walks on good ground in DART as on the pinned foot", "[dart]") {
  // μ 0.7 throughout: the primed and unprimed five-link controllers walk 6 s in DART without a
  // fall, the stance foot slides less than a millimetre over the run, and the steps last as long
  // as the pinned-foot walker's (sim/biped_walker.hpp) within 2 % over the first five. (Primed
  // without the thruster window, its default since the DART ablation, the gait held deformed by
  // the knee's step bounds is not periodic: its steps lengthen, 0.54 to 1.0 s by the seventh, on
  // both plants, and the two drift apart by a few per cent; docs/dart.md.)
  five_link_scenario::Config cfg;
  cfg.patch_start = 1e9;
  for (const bool primed : {false, true}) {
    cfg.primer = cfg.relief = primed;
    const dart_five_link::Result r = dart_five_link::run(cfg, DartOptions{}, false);
    const five_link_scenario::Result pinned = five_link_scenario::run(cfg, false);
    INFO((primed ? "primed" : "unprimed") << ": " << r.message);
    CHECK(r.fall == DartFall::None);
    CHECK(r.slide < 1e-3);
    const int n = std::min({r.touchdowns, int(pinned.steps.size()), 5});
    REQUIRE(n >= 5);
    CHECK(std::abs(r.touchdowns - int(pinned.steps.size())) <= 1);
    for (int i = 2; i < n; ++i) {
      const double dart_period = r.steps[i].t_end - r.steps[i].t_start;
      CHECK(dart_period == Approx(pinned.steps[i].period).epsilon(0.02));
    }
  }
}

TEST_CASE("DART plant: a measurement lost for 30 ms and a dead thruster are walked through", "[dart][fault]") {
  // Faults while walking (sim/fault.hpp) reach DART's plant as they reach the pinned one: the loss
  // is walked through on the last command (30 fault ticks), the thruster applies nothing.
  five_link_scenario::Config cfg;
  cfg.patch_start = 1e9;
  cfg.t_end = 3.0;
  cfg.plant.fault = Fault{Fault::Kind::SensorLost, 1.2, 0.03};
  const dart_five_link::Result lost = dart_five_link::run(cfg, DartOptions{}, false);
  INFO(lost.message);
  CHECK(lost.fall == DartFall::None);
  CHECK(lost.stats.fault_ticks >= 29);
  CHECK(lost.stats.fault_ticks <= 31);
  cfg.mu_patch = 0.25;  // the relief thrusts on this patch
  cfg.patch_start = 1.0;
  const int thruster = fiveLinkBiped().findInput("torso_thruster");
  cfg.plant.fault = Fault{Fault::Kind::ThrusterDead, 0.3, std::numeric_limits<double>::infinity(), thruster};
  const dart_five_link::Result dead = dart_five_link::run(cfg, DartOptions{}, true);
  double demanded = 0;
  for (const DartSample& s : dead.samples)
    if (s.t > 0.31) {
      CHECK(s.u(thruster) == 0.0);
      demanded = std::max(demanded, std::abs(s.u_demand(thruster)));
    }
  CHECK(demanded > 1.0);
}

TEST_CASE("DART plant: primed on the patch, the touchdown's friction keeps the landing foot from sliding",
          "[dart]") {
  // The gait's impact needs |F_x|/F_n = 0.43 and the patch has μ 0.3: kept for the stance force
  // only, the primed walk lands sliding at every touchdown (docs/dart.md). With the touchdown's
  // friction (governor/impact_friction.hpp) it walks the patch sliding less: 50.6 against 70.1 mm
  // with the window off (its default since the DART ablation; under half with it on). The family's
  // ablation is the mechanism's real test (docs/dart.md, "Ablation": 114 cases better, 1 worse).
  five_link_scenario::Config cfg;
  cfg.impact_friction = false;
  const dart_five_link::Result off = dart_five_link::run(cfg, DartOptions{}, false);
  cfg.impact_friction = true;
  const dart_five_link::Result on = dart_five_link::run(cfg, DartOptions{}, false);
  INFO("slide without " << 1000 * off.slide << " mm, with " << 1000 * on.slide << " mm; " << on.message);
  CHECK(on.fall == DartFall::None);
  CHECK(on.touchdowns >= 10);
  CHECK(on.slide < 0.8 * off.slide);
}

TEST_CASE("DART plant: unprimed on the low-friction patch, the stance foot slides or the robot falls", "[dart]") {
  five_link_scenario::Config cfg;
  cfg.primer = cfg.relief = false;
  const dart_five_link::Result r = dart_five_link::run(cfg, DartOptions{}, false);
  INFO(r.message << ", slide " << 1000 * r.slide << " mm");
  CHECK((r.fall != DartFall::None || r.slide >= 0.02));
  CHECK(r.fall != DartFall::Fault);
}

namespace {
/// DART's angular momentum about the point c (world), summed over its bodies.
Eigen::Vector3d angularMomentum(const ::dart::dynamics::Skeleton& skel, const Eigen::Vector3d& c) {
  Eigen::Vector3d H = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < skel.getNumBodyNodes(); ++i) {
    const auto* b = skel.getBodyNode(i);
    const Eigen::Matrix3d R = b->getWorldTransform().linear();
    const Eigen::Vector3d w = b->getAngularVelocity();  // world
    H += b->getMass() * (b->getCOM() - c).cross(b->getCOMLinearVelocity()) +
         R * b->getInertia().getMoment() * R.transpose() * w;
  }
  return H;
}
}  // namespace

TEST_CASE("DART plant: a push delivers its impulse to the robot's momentum", "[dart]") {
  // In flight (no contact), one DART step from the same state with and without a push P at a
  // point r of the torso: the linear momenta differ by P and the angular momenta about the
  // centre of mass c by (r − c) × P, to O(h) (momenta are read after the step has moved the
  // bodies: 5e-5 of P here, h = 0.25 ms).
  Setup s = bipeds().front();
  DartBipedPlant p(s.m, s.urdf, s.gait.relabeling);
  const Eigen::VectorXd x = stateOnManifold(s.m, s.gait.vc, s.gait.vc.theta_plus, s.gait.dtheta_plus);
  Eigen::VectorXd q = x.head(s.m.nq);
  q(s.m.p1[1]) = 2.0;  // 2 m above the ground
  p.setInput(Eigen::VectorXd::Zero(s.m.nu()));
  auto skel = p.skeleton();
  const Eigen::Vector3d P(12, 0, -5), point(0, 0, 0.3);
  p.setState(q, x.tail(s.m.nq));
  const Eigen::Vector3d r = skel->getBodyNode("torso")->getWorldTransform() * point, c = skel->getCOM();
  Eigen::Vector3d L[2], H[2];
  for (int pushed = 0; pushed < 2; ++pushed) {
    p.setState(q, x.tail(s.m.nq));
    if (pushed) p.push("torso", point, P);
    p.step();
    CHECK_FALSE(p.stanceContact().touching);
    L[pushed] = skel->getMass() * skel->getCOMLinearVelocity();
    H[pushed] = angularMomentum(*skel, c);
  }
  CHECK((L[1] - L[0] - P).norm() < 1e-3 * P.norm());
  CHECK((H[1] - H[0] - (r - c).cross(P)).norm() < 1e-2 * (r - c).cross(P).norm());
}

TEST_CASE("DART campaign: a case of the family runs in DART and reports its slide", "[dart]") {
  const campaign::Case k = campaign::drawCase(campaign::Family::quick(campaign::Robot::FiveLink), 0);
  const campaign::Method primed{"primed", true, {}, false, true};
  const campaign::Outcome o = campaign::runCaseDart(k, primed);
  CHECK(o.plant == "dart");
  CHECK(o.slide_mm >= 0);
  CHECK(o.samples > 0);
  CHECK(o.tick_median_ns > 0);
  const std::string line = campaign::toJson(k, primed, o);
  CHECK(line.find("\"plant\":\"dart\"") != std::string::npos);
  CHECK(line.find("\"slide_mm\":") != std::string::npos);
  CHECK(line.find("\"settings\":\"solver=pgs detector=dart") != std::string::npos);
  // The VLIP's case runs on its two-legged DART plant (dart/vlip_plant.hpp).
  const campaign::Case v = campaign::drawCase(campaign::Family::quick(campaign::Robot::Vlip), 0);
  const campaign::Outcome ov = campaign::runCaseDart(v, primed);
  INFO(ov.fall << ": " << ov.message);
  CHECK(ov.plant == "dart");
  CHECK(ov.steps > 0);
  CHECK(ov.slide_mm >= 0);
}

TEST_CASE("DART campaign: the walks whose controller gave up no longer end in a fault", "[dart]") {
  // Cases of the full family (seed 1) whose primed walk ended in a controller fault (lost
  // transversality after a touchdown) before the held tick (docs/dart.md, "The held tick"); 17,
  // 30 and 35 were the FCL detector's. None may end in a fault now; each says how it ended.
  campaign::Family f = campaign::Family::full(campaign::Robot::FiveLink);
  f.mu_floor = campaign::ruleFrictionFloor(f);  // as primer_campaign sets it
  const campaign::Method primed = campaign::methodNamed("primed", "test", campaign::governorMethods());
  for (const int i : {12, 17, 22, 24, 30, 35}) {
    const campaign::Case k = campaign::drawCase(f, i);
    const campaign::Outcome o = campaign::runCaseDart(k, primed);
    INFO("case " << i << ": " << o.fall << " at " << o.fall_time << " s, " << o.steps << " steps, held "
                 << o.held_ticks << " ticks; " << o.message);
    CHECK(o.fall != "fault");
    CHECK(o.steps > 0);
    CHECK((o.fall == "none") == (o.fall_time < 0));
  }
}

TEST_CASE("DART VLIP: coordinates, mass matrix, bias forces, inputs and the pinned stance against DART's", "[dart]") {
  // The 3D VLIP on a translational root, in a frame of either parity (a touchdown mirrors the
  // controller's coordinates; tests/dart_vlip.hpp). DART cannot step this robot (its free
  // skeleton is singular), so the pinned stance is solved from DART's own terms: its mass
  // matrix, its bias forces (RNEA) and its Jacobians for the thrusts, mapped by the constant
  // velocity map T (q̇_DART = T q̇).
  std::mt19937 rng(15);
  const Model m = vlip();
  Data<double> d(m);
  test::DartVlip p(m, modelPath("vlip_thrusters.urdf"));
  auto skel = p.skeleton();
  const int n = int(skel->getNumDofs());
  for (const int parity : {1, -1}) {
    p.setFrame(Eigen::Vector3d(test::uniform(rng, -1, 1), test::uniform(rng, -1, 1), 0), parity);
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng), dq = test::randomVector(m.nq, rng, 2.0);
      const Eigen::VectorXd u = test::randomInput(m, rng);
      p.setState(q, dq);
      Eigen::VectorXd q2, dq2;
      p.state(q2, dq2);
      CHECK((q2 - q).cwiseAbs().maxCoeff() < 1e-12);
      CHECK((dq2 - dq).cwiseAbs().maxCoeff() < 1e-12);
      // The mass in DART where the controller's kinematics, mirrored, put it.
      forwardKinematics(m, d, q);
      const Eigen::Vector3d mass_ctrl = pointPosition(d, m.point("body", Eigen::Vector3d::Zero()));
      const Eigen::Vector3d mass_world = skel->getBodyNode("body")->getWorldTransform().translation();
      CHECK((mass_world - p.footPosition() -
             Eigen::Vector3d(1, parity, 1).cwiseProduct(mass_ctrl - q.segment(m.p1[0], 3))).norm() < 1e-12);
      Eigen::MatrixXd T(n, m.nq);
      for (int i = 0; i < m.nq; ++i) {
        p.setState(q, Eigen::VectorXd::Unit(m.nq, i));
        T.col(i) = skel->getVelocities();
      }
      p.setState(q, dq);
      const Eigen::MatrixXd D = massMatrix(m, d, q);
      const Eigen::MatrixXd Dd = T.transpose() * skel->getMassMatrix() * T;
      CHECK((D - Dd).cwiseAbs().maxCoeff() < 1e-11 * test::scaleOf(D));
      const double ke = kineticEnergy(m, d, q, dq);
      CHECK(std::abs(ke - skel->computeKineticEnergy()) < 1e-11 * std::max(1.0, ke));
      const Eigen::VectorXd H = nonlinearEffects(m, d, q, dq);
      const Eigen::VectorXd Hd = T.transpose() * skel->getCoriolisAndGravityForces();
      CHECK((H - Hd).cwiseAbs().maxCoeff() < 1e-11 * test::scaleOf(H));
      const Eigen::VectorXd Bu = inputMatrix(m, d, q) * u, Bud = T.transpose() * p.generalizedInput(u);
      CHECK((Bu - Bud).cwiseAbs().maxCoeff() < 1e-11 * test::scaleOf(Bu));
      // The pinned stance from DART's terms: p_1 held, D q̈ + H = B u + [F on the p_1 rows].
      REQUIRE(stanceAcceleration(m, d, q, dq, u) == Status::Ok);
      const std::vector<int> rest = {0, 1, m.qn};  // pendulum, leg, heading
      Eigen::Matrix3d Drr;
      Eigen::Vector3d rhs;
      for (int a = 0; a < 3; ++a) {
        rhs(a) = Bud(rest[a]) - Hd(rest[a]);
        for (int b = 0; b < 3; ++b) Drr(a, b) = Dd(rest[a], rest[b]);
      }
      const Eigen::Vector3d qdd_r = Drr.ldlt().solve(rhs);
      Eigen::VectorXd qdd_dart = Eigen::VectorXd::Zero(m.nq);
      for (int a = 0; a < 3; ++a) qdd_dart(rest[a]) = qdd_r(a);
      const Eigen::VectorXd F_dart = (Dd * qdd_dart + Hd - Bud).segment(m.p1[0], 3);
      CHECK((qdd_dart - d.qdd).cwiseAbs().maxCoeff() < 1e-9 * test::scaleOf(d.qdd));
      CHECK((F_dart - d.F).cwiseAbs().maxCoeff() < 1e-9 * test::scaleOf(d.F));
    }
  }
}
