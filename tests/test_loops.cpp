// Spatial bipeds with closed-chain legs (model/loop_closure.hpp, the point-foot stance of
// model/urdf_loader.hpp, vectored thrusters): the loader's coordinates and closed configuration,
// the loops' Jacobian and J̇q̇ against finite differences of their residual, the closure's errors,
// the constrained stance against its defining equations, and the drift a simulator's projection
// removes. DART's check of the same terms is test_dart_loops.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <random>
#include <string>

#include "primer/hzd/impact.hpp"
#include "primer/hzd/relabel_check.hpp"
#include "primer/model/loop_closure.hpp"
#include "primer/model/robots.hpp"
#include "primer/model/stance.hpp"
#include "primer/model/urdf_loader.hpp"
#include "pinned_step.hpp"
#include "random_states.hpp"

using namespace primer;
using Catch::Matchers::Contains;

namespace {

const std::string kRod = std::string(PRIMER_TEST_DATA) + "/rod_biped.urdf";

StanceOptions pointFoot(const std::string& link = "left_tarsus") {
  StanceOptions o;
  o.contact_link = link;
  o.contact_point = Eigen::Vector3d(0, 0, -0.2);
  o.kind = StanceKind::Spatial;
  o.point_foot = true;
  return o;
}

Model rodBiped() { return loadModel(kRod, pointFoot()); }

Eigen::VectorXd residual(const Model& m, Data<double>& d, const Eigen::VectorXd& q) {
  forwardKinematics(m, d, q);
  loopResidual(m, d);
  return d.loop.phi;
}

/// The robot's text with `from` replaced by `to` (once).
std::string edited(const std::string& from, const std::string& to) {
  std::ifstream in(kRod);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  const std::size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("Point-foot stance: three passive rotations at the contact, q_n the stance pitch", "[loops]") {
  const Model m = rodBiped();
  CHECK(m.stance == StanceKind::Spatial);
  CHECK(m.nc() == 3);
  CHECK(m.nq == 16);
  CHECK(m.coordinate_names[0] == "stance_yaw");
  CHECK(m.coordinate_names[1] == "stance_roll");
  CHECK(m.coordinate_names[m.qn] == "stance_pitch");
  CHECK(m.coordinate_names[m.p1[0]] == "p1_x");
  CHECK(m.nu() == 10);  // per side: hip roll, hip pitch, knee and thruster pitch motors, one thrust
  for (const char* passive : {"stance_yaw", "stance_roll", "stance_pitch", "left_ankle", "right_ankle"})
    CHECK(m.findInput(passive) < 0);
  // The foot point at p_1, at any configuration.
  std::mt19937 rng(3);
  Data<double> d(m);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(m, rng);
    forwardKinematics(m, d, q);
    CHECK((pointPosition(d, m.contact) - q.segment(m.p1[0], 3)).norm() < 1e-14);
  }
  // The stance link's orientation is Rz(yaw) Ry(pitch) Rx(roll), in that order.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq);
  q(m.coordinate("stance_yaw")) = 0.3;
  q(m.qn) = -0.4;
  q(m.coordinate("stance_roll")) = 0.2;
  forwardKinematics(m, d, q);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX())).toRotationMatrix();
  CHECK((d.R[m.contact.body] - R).norm() < 1e-14);
  // A planar stance refuses the option; the phase joint can be another stance rotation.
  StanceOptions planar = pointFoot();
  planar.kind = StanceKind::Planar;
  CHECK_THROWS_WITH(loadModel(kRod, planar), Contains("point_foot is for a spatial stance"));
  StanceOptions yaw = pointFoot();
  yaw.phase_joint = "stance_yaw";
  CHECK(loadModel(kRod, yaw).coordinate_names.back() == "stance_yaw");
}

TEST_CASE("Loop closures: declared in the URDF, closed at load, their passive joints dependent", "[loops]") {
  const Model m = rodBiped();
  REQUIRE(m.loops.size() == 2);
  CHECK(m.nl() == 2);
  CHECK(m.loops[0].name == "left_rod");
  CHECK(m.loops[0].distance == 0.29);
  CHECK(m.loops[0].rows == 1);
  // The cycle: the femur's point to the tarsus' through the knee and the ankle.
  const std::vector<int> cycle = m.loopCoordinates(m.loops[1]);
  REQUIRE(cycle.size() == 2);
  CHECK(m.coordinate_names[cycle[0]].find("right_") == 0);
  std::vector<std::string> names;
  for (int k : cycle) names.push_back(m.coordinate_names[k]);
  CHECK(std::find(names.begin(), names.end(), "right_knee") != names.end());
  CHECK(std::find(names.begin(), names.end(), "right_ankle") != names.end());
  // The ankles are passive but dependent: no "unactuated" warning names them.
  for (const std::string& w : m.warnings) CHECK(w.find("ankle") == std::string::npos);
  // The closed configuration closes and is the nearest to zero: q lies in the span of Jᵀ.
  Data<double> d(m);
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(m.closed_configuration.data(), m.nq);
  CHECK(residual(m, d, q).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(q.cwiseAbs().maxCoeff() > 1e-3);  // the rod is 1 cm short of the straight leg's: zero is open
  Eigen::MatrixXd J = d.loop.J;
  for (int k : m.p1) J.col(k).setZero();
  const Eigen::VectorXd off_span = q - J.transpose() * (J * J.transpose()).ldlt().solve(J * q);
  CHECK(off_span.norm() < 1e-9);
  // A guess of the user's is where the search starts.
  StanceOptions o = pointFoot();
  o.closure_guess.assign(std::size_t(m.nq), 0.0);
  o.closure_guess[std::size_t(m.coordinate("left_knee"))] = 1.0;
  const Model bent = loadModel(kRod, o);
  CHECK(bent.closed_configuration[std::size_t(m.coordinate("left_knee"))] > 0.5);
}

TEST_CASE("Loop closures: J is the derivative of φ and J̇q̇ that of J q̇, by central differences", "[loops]") {
  const Model m = rodBiped();
  Data<double> d(m), dh(m);
  std::mt19937 rng(5);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = test::randomConfiguration(m, rng), qd = test::randomVector(m.nq, rng, 2.0);
    forwardKinematics(m, d, q);
    loopTerms(m, d, qd);
    Eigen::MatrixXd Jfd(m.nl(), m.nq);
    for (int i = 0; i < m.nq; ++i) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(m.nq, i) * h;
      Jfd.col(i) = (residual(m, dh, q + e) - residual(m, dh, q - e)) / (2 * h);
    }
    CHECK((Jfd - d.loop.J).cwiseAbs().maxCoeff() < 1e-8);
    for (int k : m.p1) CHECK(d.loop.J.col(k).isZero(0));  // every loop point hangs from p_1
    // d/dt (J q̇) at q̈ = 0 along q̇: J̇ q̇.
    forwardKinematics(m, dh, q + h * qd);
    loopResidual(m, dh);
    const Eigen::VectorXd plus = dh.loop.J * qd;
    forwardKinematics(m, dh, q - h * qd);
    loopResidual(m, dh);
    const Eigen::VectorXd minus = dh.loop.J * qd;
    CHECK(((plus - minus) / (2 * h) - d.loop.gamma).cwiseAbs().maxCoeff() < 1e-6 * test::scaleOf(d.loop.gamma));
  }
}

TEST_CASE("Loop closures: coincident points closing a planar four-bar in space are redundant", "[loops]") {
  // The rod's far end held on a point of the tarsus instead (the rod's length added to the
  // point's height):
  const std::string text = edited("<point link=\"left_tarsus\" xyz=\"-0.05 0 0.05\"/>\n    <distance value=\"0.29\"/>",
                                  "<point link=\"left_tarsus\" xyz=\"-0.05 0 0.34\"/>");
  // Spatial: the left loop is now three rows of a planar four-bar, one of them the others' (its
  // joints' axes are parallel, so the points never part sideways): redundant.
  CHECK_THROWS_WITH(loadModelFromString(text, pointFoot(), "coincident.urdf"),
                    Contains("coincident.urdf: loop 'left_rod' is redundant"));
}

TEST_CASE("Loop closures: bad declarations are refused naming the file, the loop and the fix", "[loops]") {
  CHECK_THROWS_WITH(loadModelFromString(edited("<distance value=\"0.29\"/>", "<distance value=\"0.9\"/>"), pointFoot(),
                                        "far.urdf"),
                    Contains("far.urdf: loop 'left_rod' does not close"));
  CHECK_THROWS_WITH(loadModelFromString(edited("<distance value=\"0.29\"/>", "<distance value=\"-1\"/>"), pointFoot(),
                                        "neg.urdf"),
                    Contains("neg.urdf: loop 'left_rod': <distance value> must be finite and >= 0"));
  CHECK_THROWS_WITH(loadModelFromString(edited("link=\"left_tarsus\" xyz", "link=\"left_tarsal\" xyz"), pointFoot(),
                                        "typo.urdf"),
                    Contains("typo.urdf: loop 'left_rod' names unknown link 'left_tarsal'"));
  CHECK_THROWS_WITH(loadModelFromString(edited("    <distance value=\"0.29\"/>\n", "<point link=\"torso\"/>"),
                                        pointFoot(), "three.urdf"),
                    Contains("three.urdf: loop 'left_rod' needs exactly two <point"));
  CHECK_THROWS_WITH(loadModelFromString(edited("<loop name=\"right_rod\">", "<loop name=\"left_rod\">"), pointFoot(),
                                        "twice.urdf"),
                    Contains("twice.urdf: loop 'left_rod' is declared twice"));
  CHECK_THROWS_WITH(loadModelFromString(edited("link=\"left_tarsus\" xyz", "link=\"left_femur\" xyz"), pointFoot(),
                                        "rigid.urdf"),
                    Contains("rigid.urdf: loop 'left_rod': both points are on one rigid body"));
  // The same closure in code as in the file: one line.
  std::string bare = edited("<loop name=\"left_rod\">", "<!--");
  bare = bare.replace(bare.find("</loop>"), 7, "-->");
  StanceOptions o = pointFoot();
  o.loops.push_back({"left_rod", "left_femur", {-0.05, 0, -0.25}, "left_tarsus", {-0.05, 0, 0.05}, 0.29});
  const Model code = loadModelFromString(bare, o, "code.urdf"), file = rodBiped();
  REQUIRE(code.nl() == 2);
  CHECK(code.loops[1].name == "left_rod");  // the file's loops first, then the options'
  CHECK(std::abs(code.closed_configuration[std::size_t(code.coordinate("left_ankle"))] -
                 file.closed_configuration[std::size_t(file.coordinate("left_ankle"))]) < 1e-12);
}

TEST_CASE("Constrained stance: D q̈ + H = B u + [F on p_1] + Jᵀλ and J q̈ + J̇q̇ = 0, affine in u", "[loops]") {
  const Model m = rodBiped();
  Data<double> d(m), d2(m);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q, qd;
    test::randomClosedState(m, rng, q, qd);
    const Eigen::VectorXd u = test::randomInput(m, rng);
    REQUIRE(stanceAcceleration(m, d, q, qd, u) == Status::Ok);
    Eigen::VectorXd gen = d.B * u + d.loop.J.transpose() * d.lambda - d.H;
    for (int r = 0; r < 3; ++r) gen(m.p1[r]) += d.F(r);
    // Relative to the largest term: the tarsi's small inertias make the system stiff (cond ~1e6).
    const double scale = std::max({test::scaleOf(d.D * d.qdd), test::scaleOf(d.H), test::scaleOf(d.B * u),
                                   test::scaleOf(d.loop.J.transpose() * d.lambda)});
    CHECK((d.D * d.qdd - gen).cwiseAbs().maxCoeff() < 1e-10 * scale);
    CHECK((d.loop.J * d.qdd + d.loop.gamma).cwiseAbs().maxCoeff() < 1e-10 * test::scaleOf(d.qdd));
    for (int k : m.p1) CHECK(d.qdd(k) == 0);
    // The affine form at the same u.
    REQUIRE(stanceDynamics(m, d2, q, qd) == Status::Ok);
    CHECK((d2.qdd0 + d2.qdd_u * u - d.qdd).cwiseAbs().maxCoeff() < 1e-10 * test::scaleOf(d.qdd));
    CHECK((d2.F0 + d2.Lambda * u - d.F).cwiseAbs().maxCoeff() < 1e-10 * scale);
    CHECK((d2.lambda0 + d2.lambda_u * u - d.lambda).cwiseAbs().maxCoeff() < 1e-10 * test::scaleOf(d.lambda));
  }
}

TEST_CASE("Vectored thrust: a thruster on a pitch joint turns with it, its column is the thrust's virtual work",
          "[loops]") {
  const Model m = rodBiped();
  Data<double> d(m);
  const int tk = m.findInput("left_thrust");
  REQUIRE(tk >= 0);
  const int pitch = m.coordinate("left_thruster_pitch");
  std::mt19937 rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q = test::randomConfiguration(m, rng);
    const double delta = test::uniform(rng, -1.5, 1.5);
    q(pitch) = delta;
    forwardKinematics(m, d, q);
    // In the torso's frame the thrust points along (sin δ, 0, cos δ): the URDF's +z turned about y.
    const Thruster& t = m.thrusters[std::size_t(tk - int(m.actuators.size()))];
    const Eigen::Vector3d dir = d.R[m.frame("torso").body].transpose() * d.R[t.at.body] * t.direction;
    CHECK((dir - Eigen::Vector3d(std::sin(delta), 0, std::cos(delta))).norm() < 1e-14);
    // Its column of B: the power of a unit thrust at its point, for any q̇ (the point's velocity by
    // a central difference of its position along q̇).
    const Eigen::MatrixXd B = inputMatrix(m, d, q);
    const Eigen::VectorXd qd = test::randomVector(m.nq, rng, 1.0);
    const double h = 1e-6;
    Data<double> dh(m);
    forwardKinematics(m, dh, q + h * qd);
    const Eigen::Vector3d xp = pointPosition(dh, t.at);
    forwardKinematics(m, dh, q - h * qd);
    const Eigen::Vector3d v = (xp - pointPosition(dh, t.at)) / (2 * h);
    forwardKinematics(m, d, q);
    const Eigen::Vector3d f = d.R[t.at.body] * t.direction;
    CHECK(std::abs(B.col(tk).dot(qd) - f.dot(v)) < 1e-8);
  }
}

TEST_CASE("Loop closures: a passive fall drifts off the manifold under RK4, the projection holds it", "[loops]") {
  // Stance on the pinned foot with u = 0, 0.4 s at h = 1 ms: the loops' residual grows with the
  // integration error; projectOntoLoops after every step keeps it at rounding.
  const Model m = rodBiped();
  Data<double> d(m);
  Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(m.closed_configuration.data(), m.nq), qd0 =
                                                                                                      Eigen::VectorXd::Zero(m.nq);
  q0(m.qn) = 0.1;  // leaning forward
  q0 = closeLoops(m, q0);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(m.nu());
  double drift_free = 0, drift_projected = 0;
  for (const bool project : {false, true}) {
    Eigen::VectorXd q = q0, qd = qd0;
    for (int k = 0; k < 400; ++k) {
      test::pinnedStep(m, d, q, qd, u, 1e-3);
      if (project) projectOntoLoops(m, d, q, qd);
      (project ? drift_projected : drift_free) =
          std::max(project ? drift_projected : drift_free, residual(m, d, q).cwiseAbs().maxCoeff());
    }
  }
  CHECK(drift_free > 1e-12);
  CHECK(drift_projected < 1e-13);
}

TEST_CASE("Harpy-class biped: the shipped model loads clean, with its loops, vectored thrusters and point foot",
          "[loops][harpy]") {
  const Model m = harpy();
  CHECK(m.warnings.empty());
  CHECK(m.totalMass() == Approx(4.9).epsilon(1e-12));
  CHECK(m.nq == 16);
  CHECK(m.nl() == 2);
  CHECK(m.nu() == 10);  // per side: thruster pitch, hip roll, hip pitch, knee; two thrusts
  CHECK(m.findInput("left_tarsus") < 0);
  for (const LoopClosure& l : m.loops) CHECK(l.distance == 0.32);
  // Stance, loops closed, no input: the foot carries the robot's weight less what it accelerates.
  Data<double> d(m);
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(m.closed_configuration.data(), m.nq);
  CHECK(residual(m, d, q).cwiseAbs().maxCoeff() < 1e-12);
  REQUIRE(stanceDynamics(m, d, q, Eigen::VectorXd::Zero(m.nq)) == Status::Ok);
  // Momentum balance from rest, no input: F + m g = m a_com, a_com = J_com q̈ by a central
  // difference of the centre of mass along q̈.
  const double h = 1e-5;
  Data<double> dh(m);
  auto com = [&](const Eigen::VectorXd& x) {
    forwardKinematics(m, dh, x);
    return centerOfMass(m, dh);
  };
  const Eigen::Vector3d acom = (com(q + h * d.qdd0) - com(q - h * d.qdd0)) / (2 * h);
  CHECK((d.F0 + m.totalMass() * m.gravity - m.totalMass() * acom).norm() < 1e-6 * m.totalMass() * 9.81);
}

namespace {

/// Harpy's left/right relabelling: the legs' and thrusters' joints swap, the roll joints change
/// sign (mirrored y -> −y), the right foot's sole is the swing foot.
Relabeling harpyRelabeling(const Model& m) {
  std::vector<std::pair<std::string, std::string>> swaps;
  for (const char* j : {"hip_roll", "hip_pitch", "knee", "tarsus", "thruster_pitch"})
    swaps.push_back({std::string("left_") + j, std::string("right_") + j});
  return Relabeling::make(m, swaps, {"left_hip_roll", "right_hip_roll"}, "right_foot", {0, 0, -0.027});
}

std::string mirrorName(const std::string& link) {
  if (link.rfind("left_", 0) == 0) return "right_" + link.substr(5);
  if (link.rfind("right_", 0) == 0) return "left_" + link.substr(6);
  return link;
}

}  // namespace

TEST_CASE("Spatial relabelling: the robot seen in the mirror, left and right swapped, twice is the identity",
          "[loops][harpy]") {
  const Model m = harpy();
  const Relabeling rl = harpyRelabeling(m);
  Data<double> d(m), d2(m);
  std::mt19937 rng(13);
  const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
  for (int trial = 0; trial < 30; ++trial) {
    Eigen::VectorXd q, qd;
    test::randomClosedState(m, rng, q, qd);
    Eigen::VectorXd q1, qd1, q2, qd2;
    relabel(m, d, rl, q, qd, q1, qd1);
    // Every link where its mirror image was, moving as the mirror image moved.
    forwardKinematics(m, d, q);
    forwardVelocities(m, d, qd);
    forwardKinematics(m, d2, q1);
    forwardVelocities(m, d2, qd1);
    for (const Frame& f : m.frames) {
      const BodyPoint here = m.point(f.name, Eigen::Vector3d::Zero()), there = m.point(mirrorName(f.name), {0, 0, 0});
      CHECK((pointPosition(d2, here) - M * pointPosition(d, there)).norm() < 1e-12);
      CHECK((pointVelocity(d2, here) - M * pointVelocity(d, there)).norm() < 1e-11 * test::scaleOf(qd));
    }
    // The new stance foot at p_1, still closed; and back again.
    CHECK((pointPosition(d2, m.contact) - q1.segment(m.p1[0], 3)).norm() < 1e-12);
    CHECK(residual(m, d2, q1).cwiseAbs().maxCoeff() < 1e-11);
    relabel(m, d, rl, q1, qd1, q2, qd2);
    forwardKinematics(m, d, q);
    CHECK((q2 - q).cwiseAbs().maxCoeff() < 1e-11);
    CHECK((qd2 - qd).cwiseAbs().maxCoeff() < 1e-10 * test::scaleOf(qd));
  }
  CHECK_THROWS_WITH(Relabeling::make(m, {{"stance_yaw", "left_knee"}}, {}, "right_foot", {0, 0, -0.027}),
                    Contains("'stance_yaw' cannot be swapped (p_1, q_n and the stance rotations follow"));
  CHECK_THROWS_WITH(Relabeling::make(vlip(), {}, {}, "foot", {0, 0, 0}), Contains("the VLIP's touchdown is"));
}

TEST_CASE("Impact with loop closures: the foot stops, the rods keep their length, energy is lost, not made",
          "[loops][harpy]") {
  const Model m = harpy();
  const Relabeling rl = harpyRelabeling(m);
  Data<double> d(m);
  std::mt19937 rng(17);
  for (int trial = 0; trial < 30; ++trial) {
    Eigen::VectorXd q, qd;
    test::randomClosedState(m, rng, q, qd);
    const ImpactResult imp = impactMap(m, d, rl, q, qd);
    REQUIRE(imp.status == Status::Ok);
    REQUIRE(imp.loop_impulse.size() == 2);
    forwardKinematics(m, d, q);
    pointJacobian(m, d, rl.swing, d.J);
    loopResidual(m, d);
    const double scale = test::scaleOf(qd);
    CHECK((d.J * imp.dq_plus).norm() < 1e-10 * scale);
    CHECK((d.loop.J * imp.dq_plus).norm() < 1e-10 * scale);
    const double before = kineticEnergy(m, d, q, qd), after = kineticEnergy(m, d, q, imp.dq_plus);
    CHECK(after <= before * (1 + 1e-12));
    // The momentum the impulses change: D Δq̇ = J_2ᵀ F + J_lᵀ Λ.
    const Eigen::MatrixXd D = massMatrix(m, d, q);
    pointJacobian(m, d, rl.swing, d.J);
    loopResidual(m, d);
    const Eigen::VectorXd lhs = D * (imp.dq_plus - qd), rhs = d.J.transpose() * imp.impulse +
                                                              d.loop.J.transpose() * imp.loop_impulse;
    CHECK((lhs - rhs).cwiseAbs().maxCoeff() < 1e-10 * test::scaleOf(lhs));
  }
  ImpactImpulseData w(m);
  Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(m.closed_configuration.data(), m.nq);
  CHECK(impactImpulse(m, d, rl.swing, q, Eigen::VectorXd::Zero(m.nq), w) == Status::InvalidArgument);
}

TEST_CASE("Spatial relabelling check: the right one passes, a roll not negated is found and its fix named",
          "[loops][harpy]") {
  const Model m = harpy();
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(m.closed_configuration.data(), m.nq);
  const RelabelingCheck ok = relabelingCheck(m, harpyRelabeling(m), q);
  CHECK(ok.ok());
  CHECK(ok.error < 1e-9);
  std::vector<std::pair<std::string, std::string>> swaps;
  for (const char* j : {"hip_roll", "hip_pitch", "knee", "tarsus", "thruster_pitch"})
    swaps.push_back({std::string("left_") + j, std::string("right_") + j});
  const Relabeling unmirrored = Relabeling::make(m, swaps, {}, "right_foot", {0, 0, -0.027});
  const RelabelingCheck bad = relabelingCheck(m, unmirrored, q);
  REQUIRE(!bad.ok());
  CHECK_THAT(bad.problem, Contains("it is right with 'left_hip_roll' and 'right_hip_roll' negated as well"));
  const Relabeling half = Relabeling::make(m, {swaps[0], swaps[1], swaps[3], swaps[4]}, {"left_hip_roll", "right_hip_roll"},
                                           "right_foot", {0, 0, -0.027});
  CHECK_THAT(relabelingCheck(m, half, q).problem, Contains("swapped as well"));
}
