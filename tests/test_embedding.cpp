// The template embedding of the Harpy-class biped (hzd/template_embedding.hpp) and the task-space
// law on it (hzd/task_space_law.hpp): the outputs against their defining geometry, their Jacobian
// and J̇q̇ against central differences of h along a curve, and the closed loop on the pinned,
// closed-chain stance against the closed-form solution of ÿ + K_d ẏ + K_p y = 0.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "primer/hzd/task_space_law.hpp"
#include "primer/hzd/template_gait.hpp"
#include "primer/hzd/template_thrust.hpp"
#include "primer/hzd/thrust_map.hpp"
#include "primer/integrate/rk4.hpp"
#include "primer/model/robots.hpp"
#include "primer/sim/template_poincare.hpp"
#include "primer/hzd/harpy_template.hpp"
#include "primer/sim/template_walker.hpp"
#include "random_states.hpp"

using namespace primer;

namespace {

EmbeddingOptions harpyOptions() {
  return {"torso", true, {{"right_foot", Eigen::Vector3d(0, 0, -0.027)}}, {"left_thruster_pitch", "right_thruster_pitch"}};
}

Eigen::VectorXd outputsAt(const Model& m, const TemplateEmbedding& e, Data<double>& d, EmbeddingData& ed,
                          const Eigen::VectorXd& q) {
  evaluateEmbedding(m, e, d, ed, q, Eigen::VectorXd::Zero(m.nq));
  Eigen::VectorXd h(e.size() + 1);
  h << ed.h, ed.phi;
  return h;
}

/// A closed state of Harpy in its walking range: the stance leg near straight, the swing foot
/// lifted, thrusters tilted forward, the torso near upright.
void walkingState(const Model& m, std::mt19937& rng, Eigen::VectorXd& q, Eigen::VectorXd& qd) {
  q = Eigen::Map<const Eigen::VectorXd>(m.closed_configuration.data(), m.nq);
  auto set = [&](const char* name, double lo, double hi) { q(m.coordinate(name)) = test::uniform(rng, lo, hi); };
  set("stance_pitch", -0.15, 0.15);
  set("stance_roll", -0.1, 0.1);
  set("stance_yaw", -0.3, 0.3);
  set("left_hip_pitch", -0.3, 0.3);
  set("left_knee", 0.1, 0.4);
  set("right_hip_pitch", -0.4, 0.4);
  set("right_knee", 0.3, 0.8);
  set("left_thruster_pitch", 0.3, 0.7);
  set("right_thruster_pitch", 0.3, 0.7);
  q = closeLoops(m, q);
  qd = test::randomVector(m.nq, rng, 1.0);
  for (int k : m.p1) qd(k) = 0;
  Data<double> d(m);
  projectOntoLoops(m, d, q, qd);
}

}  // namespace

TEST_CASE("Template embedding: the VLIP's coordinates of the centre of mass, the torso's angles, the swing foot",
          "[embedding]") {
  const Model m = harpy();
  const TemplateEmbedding e = harpyEmbedding(m, true);
  REQUIRE(e.size() == m.nu());  // 10 outputs for 8 motors and 2 thrusts
  Data<double> d(m);
  EmbeddingData ed(m, e);
  std::mt19937 rng(7);
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd q, qd;
    walkingState(m, rng, q, qd);
    evaluateEmbedding(m, e, d, ed, q, qd);
    // c − p rebuilt from (φ, θ, L), the centre of mass summed body by body.
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    double mass = 0;
    for (std::size_t i = 0; i < m.bodies.size(); ++i) {
      c += m.bodies[i].mass * (d.R[i] * m.bodies[i].com + d.p[i]);
      mass += m.bodies[i].mass;
    }
    const Eigen::Vector3d r = c / mass - pointPosition(d, m.contact);
    const double th = ed.h(0), L = ed.h(1);
    CHECK((L * Eigen::Vector3d(std::sin(th) * std::cos(ed.phi), std::sin(th) * std::sin(ed.phi), std::cos(th)) - r)
              .norm() < 1e-12);
    // The torso's rotation rebuilt from its Z-Y-X angles.
    const Eigen::Matrix3d R = d.R[std::size_t(m.frame("torso").body)] * m.frame("torso").in_body.R;
    const Eigen::Matrix3d Rzyx = (Eigen::AngleAxisd(ed.h(4), Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(ed.h(3), Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(ed.h(2), Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
    CHECK((Rzyx - R).norm() < 1e-12);
    CHECK((ed.h.segment<3>(5) - pointPosition(d, m.point("right_foot", {0, 0, -0.027}))).norm() < 1e-14);
    CHECK(ed.h(8) == q(m.coordinate("left_thruster_pitch")));
  }
}

TEST_CASE("Template embedding: J and J̇q̇ are the first and second derivatives of h, by central differences",
          "[embedding]") {
  // Along the curve q(t) = q + t q̇ + t² q̈ / 2: dh/dt = J q̇ and d²h/dt² = J q̈ + J̇q̇ at t = 0, for
  // every output and the phase φ.
  const Model m = harpy();
  const TemplateEmbedding e = harpyEmbedding(m, true);
  Data<double> d(m);
  EmbeddingData ed(m, e);
  std::mt19937 rng(11);
  const double eps = 1e-4;
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd q, qd;
    walkingState(m, rng, q, qd);
    const Eigen::VectorXd qdd = test::randomVector(m.nq, rng, 3.0);
    auto at = [&](double t) { return outputsAt(m, e, d, ed, q + t * qd + 0.5 * t * t * qdd); };
    const Eigen::VectorXd hp = at(eps), h0 = at(0), hm = at(-eps);
    const Eigen::VectorXd rate = (at(eps / 100) - at(-eps / 100)) / (2 * eps / 100),
                          second = (hp - 2 * h0 + hm) / (eps * eps);
    evaluateEmbedding(m, e, d, ed, q, qd);
    Eigen::VectorXd rate_a(e.size() + 1), second_a(e.size() + 1);
    rate_a << ed.dh, ed.dphi;
    second_a << ed.J * qdd + ed.bias, ed.Jphi.dot(qdd) + ed.phi_bias;
    INFO("state " << k);
    CHECK((rate - rate_a).cwiseAbs().maxCoeff() < 1e-8 * std::max(1.0, rate_a.cwiseAbs().maxCoeff()));
    CHECK((second - second_a).cwiseAbs().maxCoeff() < 1e-4 * std::max(1.0, second_a.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("Task-space law on the closed-chain stance: the outputs obey ÿ + K_d ẏ + K_p y = 0", "[embedding]") {
  // The pinned Harpy (loops held by the stance dynamics, the law evaluated at every RK4 stage),
  // 0.3 s from an output error, against the critically damped closed form of each row,
  // y(t) = (y0 + (ẏ0 + ω y0) t) e^(−ω t). The reference depends on the phase (θ_d and the swing
  // foot's x move with φ), so the chain rule through φ is in the loop too. Inputs are not
  // saturated here: this checks the law, not the walker.
  const Model m = harpy();
  const TemplateEmbedding e = harpyEmbedding(m, true);
  const int n = e.size();
  TaskLawData w(m, e);
  std::mt19937 rng(3);
  Eigen::VectorXd q, qd;
  walkingState(m, rng, q, qd);
  qd *= 0.2;
  for (int k : m.p1) qd(k) = 0;
  projectOntoLoops(m, w.model, q, qd);
  const double om = 20;
  const Eigen::MatrixXd Kp = om * om * Eigen::MatrixXd::Identity(n, n), Kd = 2 * om * Eigen::MatrixXd::Identity(n, n);
  // y_d(φ) = h(q0) − offset + slope (φ − φ0) + curvature (φ − φ0)²: the error starts at `offset`.
  evaluateEmbedding(m, e, w.model, w.outputs, q, qd);
  const double phi0 = w.outputs.phi;
  const Eigen::VectorXd offset = test::randomVector(n, rng, 0.02);
  Eigen::VectorXd slope = Eigen::VectorXd::Zero(n), curvature = Eigen::VectorXd::Zero(n);
  slope(0) = 0.3;
  slope(5) = -0.2;
  curvature(0) = 0.5;
  const Eigen::VectorXd base = w.outputs.h - offset;
  OutputReference ref(n);
  auto reference = [&](double phi) {
    const double s = phi - phi0;
    ref.yd = base + slope * s + curvature * s * s;
    ref.dyd = slope + 2 * curvature * s;
    ref.ddyd = 2 * curvature;
  };
  Eigen::VectorXd u(m.nu());
  auto flow = [&](double, const Eigen::VectorXd& x) {
    REQUIRE(taskSpaceOutputs(m, e, w, x.head(m.nq), x.tail(m.nq)) == Status::Ok);
    reference(w.outputs.phi);
    REQUIRE(taskSpaceInput(e, w, ref, Kp, Kd, x.tail(m.nq), u) == Status::Ok);
    REQUIRE(stanceAcceleration(m, w.model, x.head(m.nq), x.tail(m.nq), u) == Status::Ok);
    Eigen::VectorXd dx(2 * m.nq);
    dx << x.tail(m.nq), w.model.qdd;
    return dx;
  };
  Eigen::VectorXd x(2 * m.nq);
  x << q, qd;
  flow(0, x);
  const Eigen::VectorXd y0 = w.y, dy0 = w.dy;
  REQUIRE(y0.isApprox(offset, 1e-12));
  const double h = 1e-3;
  double worst = 0;
  for (int k = 1; k <= 300; ++k) {
    x = rk4Step(flow, 0.0, x, h);
    flow(0, x);  // y and ẏ at the new state
    const double t = k * h;
    const Eigen::VectorXd expected = (y0 + (dy0 + om * y0) * t) * std::exp(-om * t);
    worst = std::max(worst, (w.y - expected).cwiseAbs().maxCoeff());
  }
  CHECK(worst < 1e-7);  // against errors of 2e-2 (RK4's error at h = 1 ms and ω = 20 is ~1e-9)
  CHECK(w.y.cwiseAbs().maxCoeff() < 0.02 * 0.2);  // converged: 0.3 s is six time constants
}

TEST_CASE("Task-space law: sizes and a rank-deficient decoupling are statuses, u untouched", "[embedding]") {
  const Model m = harpy();
  const TemplateEmbedding e = harpyEmbedding(m, true);
  TaskLawData w(m, e);
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(m.closed_configuration.data(), m.nq);
  const Eigen::VectorXd qd = Eigen::VectorXd::Zero(m.nq);
  const int n = e.size();
  const Eigen::MatrixXd K = Eigen::MatrixXd::Identity(n, n);
  OutputReference ref(n);
  Eigen::VectorXd u = Eigen::VectorXd::Constant(m.nu(), 7.0);
  CHECK(taskSpaceControl(m, e, w, ref, K, K, q, qd, u, 1.0) == Status::SingularDecoupling);
  CHECK(taskSpaceControl(m, e, w, ref, Eigen::MatrixXd::Identity(n - 1, n - 1), K, q, qd, u) == Status::InvalidArgument);
  Eigen::VectorXd bad = q;
  bad(0) = std::nan("");
  CHECK(taskSpaceControl(m, e, w, ref, K, K, bad, qd, u) == Status::NonFiniteInput);
  CHECK((u.array() == 7.0).all());
  // Two rows that are one output: the decoupling matrix loses rank.
  EmbeddingOptions o = harpyOptions();
  o.joints = {"left_thruster_pitch", "left_thruster_pitch"};
  const TemplateEmbedding twice = makeTemplateEmbedding(m, o);
  TaskLawData w2(m, twice);
  CHECK(taskSpaceControl(m, twice, w2, ref, K, K, q, qd, u) == Status::SingularDecoupling);
  CHECK((u.array() == 7.0).all());
  CHECK_THROWS_WITH(makeTemplateEmbedding(m, EmbeddingOptions{"torsoo", true, {}, {}}), Catch::Matchers::Contains("torsoo"));
  CHECK_THROWS_WITH(makeTemplateEmbedding(fiveLinkBiped(), EmbeddingOptions{"torso", true, {}, {}}),
                    Catch::Matchers::Contains("spatial"));
}

TEST_CASE("Thrust map: the thrusters' force at the map's angles, by the model's kinematics, what it cannot make",
          "[embedding]") {
  const Model m = harpy();
  const ThrustMap map = makeThrustMap(m, "torso");
  REQUIRE(map.thrusters.size() == 2);
  CHECK(std::abs(std::abs(map.axis.y()) - 1) < 1e-12);  // both pitch about the torso's y axis
  const double tmax = m.thrusters[0].max_thrust;
  Data<double> d(m);
  ThrustSplit split(2);
  std::mt19937 rng(5);
  // The sum of the thrusters' forces with their links turned to the map's angles, world frame.
  auto made = [&](Eigen::VectorXd q) {
    for (std::size_t k = 0; k < 2; ++k) q(map.thrusters[k].joint) = split.angle(int(k));
    forwardKinematics(m, d, q);
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < 2; ++k) {
      const Thruster& th = m.thrusters[std::size_t(map.thrusters[k].thruster)];
      f += split.thrust(int(k)) * (d.R[std::size_t(th.at.body)] * th.direction);
    }
    return f;
  };
  for (int k = 0; k < 50; ++k) {
    Eigen::VectorXd q, qd;
    walkingState(m, rng, q, qd);
    forwardKinematics(m, d, q);
    const Eigen::Matrix3d R = d.R[std::size_t(map.torso)] * map.torso_in_body;
    const Eigen::Vector3d x = R.col(0), y = R.col(1), z = R.col(2);
    // In the torso's x-z plane, upward, within 2 x max: made exactly, nothing left.
    const double fx = test::uniform(rng, -40, 40), fz = test::uniform(rng, 5, 60);
    REQUIRE(splitThrust(m, map, R, fx * x + fz * z, split) == Status::Ok);
    CHECK(!split.clamped);
    CHECK((made(q) - (fx * x + fz * z)).norm() < 1e-12);
    CHECK(split.unproduced.norm() < 1e-12);
    CHECK(split.thrust(0) == Approx(std::hypot(fx, fz) / 2));
    // A sideways part is what a pitch-vectored pair cannot make.
    const double fy = test::uniform(rng, -20, 20);
    REQUIRE(splitThrust(m, map, R, fx * x + fy * y + fz * z, split) == Status::Ok);
    CHECK((made(q) - (fx * x + fz * z)).norm() < 1e-12);
    CHECK((split.unproduced - fy * y).norm() < 1e-12);
    // Downward (fans push one way): the angles stop at their range, the thrust at its bound.
    REQUIRE(splitThrust(m, map, R, 30 * x - 10 * z, split) == Status::Ok);
    CHECK(split.clamped);
    CHECK((made(q) - split.produced).norm() < 1e-12);
    CHECK(split.produced.dot(z) >= -1e-12);
    CHECK(split.thrust(0) == Approx(15));  // 30 N forward shared, the downward 10 N left over
    for (int j = 0; j < 2; ++j) CHECK(std::abs(std::abs(split.angle(j)) - M_PI / 2) < 1e-12);
    REQUIRE(splitThrust(m, map, R, 300 * z, split) == Status::Ok);
    CHECK(split.clamped);
    CHECK(split.thrust(0) == tmax);
    CHECK((split.unproduced - (300 - 2 * tmax) * z).norm() < 1e-9);
  }
  ThrustSplit wrong(3);
  CHECK(splitThrust(m, map, Eigen::Matrix3d::Identity(), Eigen::Vector3d::UnitZ(), wrong) == Status::InvalidArgument);
  CHECK(splitThrust(m, map, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(NAN), split) ==
        Status::NonFiniteInput);
  // The VLIP's thrusters sit on its body, moved by the prismatic leg: not vectored.
  CHECK_THROWS_WITH(makeThrustMap(vlip(), "body"), Catch::Matchers::Contains("thruster_pitch"));
}

namespace {

/// Harpy's walk through the template: the torso's yaw left free (docs/harpy.md, "The embedding").
struct HarpyWalk {
  Model m = harpy();
  TemplateEmbedding e;
  TemplateGait g;
  Relabeling rl;
  Eigen::VectorXd q, qd;
  HarpyWalk() {
    e = harpyEmbedding(m);
    g = harpyGait(m, vlip());
    rl = harpyRelabeling(m);
    harpyFirstState(m, e, g, q, qd);
  }
};

}  // namespace

TEST_CASE("Template gait: the first state is the linear inverted pendulum's, in reduced gravity", "[embedding]") {
  // The LIP at height z in gravity (1 − κ) g, mirrored onto the left stance: at t = −T/2 the
  // centre of mass is at (−v/ω sinh(ωT/2), −w cosh(ωT/2), z) from the foot, moving at
  // (v cosh(ωT/2), w ω sinh(ωT/2), 0) (Kajita's closed form); the swing foot rests where the last
  // stance foot was; the loops are closed and the torso level.
  const HarpyWalk h;
  const VlipGaitSpec& v = h.g.spec.vlip;
  const double om = std::sqrt((1 - h.g.spec.thrust_share) * 9.81 / v.height), a = om * v.duration / 2;
  Data<double> d(h.m);
  EmbeddingData ed(h.m, h.e);
  evaluateEmbedding(h.m, h.e, d, ed, h.q, h.qd);
  CHECK((ed.r - Eigen::Vector3d(-v.speed / om * std::sinh(a), -v.lateral * std::cosh(a), v.height)).norm() < 2e-3);
  CHECK((ed.dr - Eigen::Vector3d(v.speed * std::cosh(a), v.lateral * om * std::sinh(a), 0)).norm() < 2e-2);
  CHECK(h.g.foothold.x() == Approx(2 * v.speed / om * std::sinh(a)));
  CHECK(h.g.foothold.y() == Approx(-2 * v.lateral * std::cosh(a)));
  forwardKinematics(h.m, d, h.q);
  forwardVelocities(h.m, d, h.qd);
  CHECK((pointPosition(d, h.rl.swing) - Eigen::Vector3d(-h.g.foothold.x(), h.g.foothold.y(), 0)).norm() < 1e-10);
  CHECK(pointVelocity(d, h.rl.swing).norm() < 1e-10);
  loopResidual(h.m, d);
  CHECK(d.loop.phi.cwiseAbs().maxCoeff() < 1e-10);
  CHECK(std::abs(ed.h(2)) < 1e-10);  // roll
  CHECK(std::abs(ed.h(3)) < 1e-10);  // pitch
  CHECK(std::abs(templatePhase(h.g, ed.phi)) < 1e-10);
  CHECK(ed.dphi == Approx(h.g.dphi_plus));
}

TEST_CASE("Template gait: the references' φ-derivatives, and the post-impact transition's start and end",
          "[embedding]") {
  const HarpyWalk h;
  Data<double> d(h.m);
  EmbeddingData ed(h.m, h.e);
  evaluateEmbedding(h.m, h.e, d, ed, h.q, h.qd);
  const int n = h.e.size();
  OutputReference ref(n), rp(n), rm(n);
  const Eigen::Vector3d foot = Eigen::Vector3d::Zero(), start(-h.g.foothold.x(), h.g.foothold.y(), 0);
  OutputTransition tr;
  tr.coeffs = Eigen::MatrixXd::Zero(n, 4);
  std::mt19937 rng(9);
  const Eigen::VectorXd y = test::randomVector(n, rng, 0.02), dy = test::randomVector(n, rng, 0.2);
  beginTemplateTransition(h.g, ed, y, dy, 0.35, tr);
  REQUIRE(tr.end > tr.begin);
  const double phi0 = ed.phi, eps = 1e-5;
  const OutputTransition* none = nullptr;
  for (const OutputTransition* t : {none, static_cast<const OutputTransition*>(&tr)}) {
    for (double s : {0.02, 0.3, 0.6, 0.95, 1.05}) {
      EmbeddingData at = ed;
      auto eval = [&](double phi, OutputReference& out) {
        at.phi = phi;
        templateReference(h.g, h.e, at, foot, start, out, t);
      };
      const double phi = phi0 - s * h.g.vlip.vc.phaseSpan();
      eval(phi, ref);
      eval(phi + eps, rp);
      eval(phi - eps, rm);
      INFO("s = " << s << (t ? " with the transition" : ""));
      CHECK((ref.dyd - (rp.yd - rm.yd) / (2 * eps)).cwiseAbs().maxCoeff() < 1e-6);
      CHECK((ref.ddyd - (rp.dyd - rm.dyd) / (2 * eps)).cwiseAbs().maxCoeff() < 1e-4);
    }
  }
  // At the step's start the transition cancels the error: y = 0 and ẏ = 0 against it.
  templateReference(h.g, h.e, ed, foot, start, ref);
  rp = ref;
  templateReference(h.g, h.e, ed, foot, start, rp, &tr);
  CHECK((rp.yd - ref.yd - y).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(((rp.dyd - ref.dyd) * ed.dphi - dy).cwiseAbs().maxCoeff() < 1e-12);
  // And is gone (with its slope) at its end.
  EmbeddingData late = ed;
  late.phi = phi0 - (tr.end + 1e-9) * h.g.vlip.vc.phaseSpan();
  templateReference(h.g, h.e, late, foot, start, ref);
  templateReference(h.g, h.e, late, foot, start, rp, &tr);
  CHECK((rp.yd - ref.yd).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("Template gait: the orbit's velocity at a heading is the LIP's at the time it has that heading",
          "[embedding]") {
  // Kajita's closed form, mirrored: c − p = (v/ω sinh ωt, −w cosh ωt, z), ċ = (v cosh ωt, −w ω sinh ωt, 0).
  const HarpyWalk h;
  const VlipGaitSpec& v = h.g.spec.vlip;
  const double om = std::sqrt((1 - h.g.spec.thrust_share) * 9.81 / v.height);
  CHECK(h.g.lip_omega == Approx(om));
  for (double t = -v.duration / 2; t <= v.duration / 2 + 1e-12; t += v.duration / 16) {
    const double phi = std::atan2(-v.lateral * std::cosh(om * t), v.speed / om * std::sinh(om * t));
    INFO("t = " << t);
    CHECK((templateVelocity(h.g, phi) -
           Eigen::Vector3d(v.speed * std::cosh(om * t), -v.lateral * om * std::sinh(om * t), 0))
              .norm() < 1e-9);
  }
  // Beyond the step's headings the velocity stays the step's end's.
  const double a = om * v.duration / 2;
  const double late = std::atan2(-v.lateral * std::cosh(2 * a), v.speed / om * std::sinh(2 * a));
  CHECK((templateVelocity(h.g, late) - Eigen::Vector3d(v.speed * std::cosh(a), -v.lateral * om * std::sinh(a), 0))
            .norm() < 1e-9);
}

TEST_CASE("Template thrust: κ m g up on the orbit, m k_v times the velocity error across, the split makes it",
          "[embedding]") {
  const HarpyWalk h;
  const ThrustMap map = makeThrustMap(h.m, "torso");
  Data<double> d(h.m);
  EmbeddingData ed(h.m, h.e);
  ThrustSplit split(2);
  Eigen::Vector3d F;
  double M = 0;
  const double mg = h.m.totalMass() * 9.81, kappa = h.g.spec.thrust_share;
  // The first state is on the orbit (its velocity to the Bezier fit's 2 cm/s): the force is κ m g
  // up, a few newtons at most across.
  evaluateEmbedding(h.m, h.e, d, ed, h.q, h.qd);
  REQUIRE(templateThrust(h.m, h.g, map, d, ed, 5, 5, F, M, split) == Status::Ok);
  CHECK(F.z() == Approx(kappa * mg));
  CHECK(F.head<2>().norm() < h.m.totalMass() * 5 * 0.02);
  // 10 % faster everywhere: m k_v times a tenth of ċ more against it; the level torso's pair makes
  // all of it but the sideways part, its angles tilted to F's direction in their plane.
  const Eigen::Vector3d F0 = F, dc = ed.dr;
  const Eigen::VectorXd qd = 1.1 * h.qd;
  evaluateEmbedding(h.m, h.e, d, ed, h.q, qd);
  REQUIRE(templateThrust(h.m, h.g, map, d, ed, 5, 5, F, M, split) == Status::Ok);
  CHECK((F - F0 + h.m.totalMass() * 5 * 0.1 * Eigen::Vector3d(dc.x(), dc.y(), 0)).norm() < 1e-9);
  const Eigen::Matrix3d R = d.R[std::size_t(map.torso)] * map.torso_in_body;
  const Eigen::Vector3d side = R.col(1), Ft = R.transpose() * F;
  CHECK((split.unproduced - split.unproduced.dot(side) * side).norm() < 1e-9);
  CHECK(split.thrust.sum() == Approx(std::hypot(Ft.x(), Ft.z())));
  CHECK(std::abs(split.angle(0)) == Approx(std::atan2(std::abs(Ft.x()), Ft.z())));
  CHECK(split.angle(1) == Approx(split.angle(0)));
  // Gain 0: straight up, no moment.
  REQUIRE(templateThrust(h.m, h.g, map, d, ed, 0, 0, F, M, split) == Status::Ok);
  CHECK((F - Eigen::Vector3d(0, 0, kappa * mg)).norm() < 1e-9);
  CHECK(M == 0);
  // Turned 0.1 rad left and still: M = −I_ψ k² ψ, made by opposite pitches; I_ψ is the mass
  // matrix's stance-yaw entry (the whole robot turning about the vertical through the foot).
  Eigen::VectorXd q = h.q;
  q(h.m.coordinate("stance_yaw")) += 0.1;
  evaluateEmbedding(h.m, h.e, d, ed, q, Eigen::VectorXd::Zero(h.m.nq));
  massMatrix(h.m, d, q);
  const double I = d.D(h.m.coordinate("stance_yaw"), h.m.coordinate("stance_yaw"));
  CHECK(yawInertia(h.m, d, pointPosition(d, h.m.contact)) == Approx(I).epsilon(1e-12));
  REQUIRE(templateThrust(h.m, h.g, map, d, ed, 5, 5, F, M, split) == Status::Ok);
  CHECK(M == Approx(-I * 25 * 0.1));
  CHECK(split.moment == Approx(M));
  CHECK(std::abs(split.angle(0) - split.angle(1)) > 0.01);  // opposite tilts on the common one
  const Eigen::Vector3d side_turned = (d.R[std::size_t(map.torso)] * map.torso_in_body).col(1);
  CHECK((split.unproduced - split.unproduced.dot(side_turned) * side_turned).norm() < 1e-9);
  // A moment alone, by forces that cancel: made by the model's thrusters at the split's angles
  // (the pitch joints do not move the torso).
  forwardKinematics(h.m, d, h.q);
  const Eigen::Matrix3d Rs = d.R[std::size_t(map.torso)] * map.torso_in_body;
  REQUIRE(splitThrust(h.m, map, Rs, Eigen::Vector3d(0, 0, 20), split, 0.8) == Status::Ok);
  Eigen::VectorXd qs = h.q;
  for (int k = 0; k < 2; ++k) qs(map.thrusters[std::size_t(k)].joint) = split.angle(k);
  forwardKinematics(h.m, d, qs);
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), at = Eigen::Vector3d::Zero();
  double mz = 0;
  for (int k = 0; k < 2; ++k) at += pointPosition(d, h.m.thrusters[std::size_t(k)].at) / 2;
  for (int k = 0; k < 2; ++k) {
    const Thruster& th = h.m.thrusters[std::size_t(map.thrusters[std::size_t(k)].thruster)];
    const Eigen::Vector3d fk = split.thrust(k) * (d.R[std::size_t(th.at.body)] * th.direction);
    f += fk;
    mz += (pointPosition(d, th.at) - at).cross(fk).z();
  }
  CHECK((f - Eigen::Vector3d(0, 0, 20)).norm() < 1e-9);
  CHECK(mz == Approx(0.8));
  CHECK(split.moment == Approx(0.8));
}

TEST_CASE("Template walker: the speed loop walks on the pinned foot at mu 0.5, without it the walk slips, and says so",
          "[embedding]") {
  HarpyWalk h;
  TemplateWalkConfig cfg;
  cfg.mu = 0.5;
  cfg.t_end = 3;
  const TemplateWalkResult r = walkTemplate(h.m, h.e, h.g, h.rl, cfg, h.q, h.qd);
  INFO(toString(r.status) << " at " << r.t);
  CHECK(!r.fell());
  CHECK(r.t == Approx(cfg.t_end));
  CHECK(r.steps >= 8);  // about 0.3 s a step
  CHECK(int(r.step_times.size()) == r.steps);
  CHECK(r.max_friction_ratio < cfg.mu);
  CHECK(r.min_normal_force > 0);
  // The template's ratio on its orbit: |c − p|_xy / z, at most the LIP's at the step's ends,
  // √((v/ω sinh(ωT/2))² + (w cosh(ωT/2))²) / z (2 mm of the Bezier fit and the output errors
  // aside); the full robot asks for more, which is the gap.
  const VlipGaitSpec& v = h.g.spec.vlip;
  const double a = h.g.lip_omega * v.duration / 2;
  CHECK(r.max_template_friction_ratio <
        std::hypot(v.speed / h.g.lip_omega * std::sinh(a), v.lateral * std::cosh(a)) / v.height + 0.03);
  CHECK(r.max_friction_ratio_gap > 0);
  // The steps settle: the last two last as long within 5 ms (a walk that speeds up shortens them).
  REQUIRE(r.steps >= 3);
  const std::size_t k = r.step_times.size() - 1;
  CHECK(std::abs((r.step_times[k] - r.step_times[k - 1]) - (r.step_times[k - 1] - r.step_times[k - 2])) < 5e-3);
  // On a plant whose inertias are off by up to 10 %, seen through a noisy sensor 1 ms late, it
  // still walks; its steps are not the exact walk's (the plant and the sensor are in the loop).
  TemplateWalkConfig off = cfg;
  off.inertia_error = 0.1;
  off.inertia_seed = 3;
  off.sensor.noise_q = 1e-3;
  off.sensor.noise_dq = 1e-2;
  off.sensor.delay = 1e-3;
  const TemplateWalkResult r_off = walkTemplate(h.m, h.e, h.g, h.rl, off, h.q, h.qd);
  INFO(toString(r_off.status) << " at " << r_off.t);
  CHECK(!r_off.fell());
  REQUIRE(r_off.steps >= 3);
  CHECK(std::abs(r_off.step_times[2] - r.step_times[2]) > 1e-4);
  // Without the speed loop the full robot's zero dynamics leave the template's orbit: the steps
  // shorten and the friction demand grows until the foot slips (docs/harpy.md).
  cfg.control.speed_share = cfg.control.heading_share = 0;
  cfg.mu = 0.7;
  const TemplateWalkResult slip = walkTemplate(h.m, h.e, h.g, h.rl, cfg, h.q, h.qd);
  CHECK(slip.fell());
  CHECK(slip.status == Status::Slip);
  CHECK(slip.t < cfg.t_end);
  CHECK(slip.max_friction_ratio >= cfg.mu);
  CHECK(slip.max_output_error < 0.05);  // the law held the outputs until then
  // A state the law cannot use ends the walk at once, as a fall of that kind.
  Eigen::VectorXd bad = h.q;
  bad(3) = std::nan("");
  const TemplateWalkResult fault = walkTemplate(h.m, h.e, h.g, h.rl, cfg, bad, h.qd);
  CHECK(fault.status == Status::NonFiniteInput);
  CHECK(fault.t == 0);
  CHECK(fault.steps == 0);
}

namespace {

/// u of the law for a 1 cm output offset on HarpyWalk's first state, and the output law's residual
/// ÿ + K_d ẏ + K_p y (zero when the law holds), with u's stance dynamics applied.
double lawResidual(const HarpyWalk& h, TaskLawData& w, Eigen::VectorXd& u) {
  const int n = h.e.size();
  const Eigen::MatrixXd Kp = 400 * Eigen::MatrixXd::Identity(n, n), Kd = 40 * Eigen::MatrixXd::Identity(n, n);
  OutputReference ref(n);
  REQUIRE(taskSpaceOutputs(h.m, h.e, w, h.q, h.qd) == Status::Ok);
  std::mt19937 rng(4);
  ref.yd = w.outputs.h + test::randomVector(n, rng, 0.01);
  REQUIRE(taskSpaceInput(h.e, w, ref, Kp, Kd, h.qd, u) == Status::Ok);
  REQUIRE(stanceAcceleration(h.m, w.model, h.q, h.qd, u) == Status::Ok);
  const Eigen::VectorXd yddot = w.Jy * w.model.qdd + (w.b - w.Jy * w.model.qdd0);  // J_y q̈ + J̇_y q̇
  return (yddot + Kd * w.dy + Kp * w.y).cwiseAbs().maxCoeff() / std::max(1.0, yddot.cwiseAbs().maxCoeff());
}

}  // namespace

TEST_CASE("Task-space law with a spare input: the outputs' law holds, u nearest u₀, or meeting an input row",
          "[embedding]") {
  // Harpy with the torso's yaw left free: 9 outputs, 10 inputs. A u = v − b exactly, and u − u₀
  // has no part in A's null space in the scaled inputs (S⁻¹(u − u₀) ⟂ null(A S)); with the
  // thrusters' sum as an input row, that sum is met exactly instead.
  const HarpyWalk h;
  REQUIRE(h.e.size() == h.m.nu() - 1);
  Eigen::VectorXd u(h.m.nu());
  TaskLawData w(h.m, h.e);
  w.u_nominal.tail(2).setConstant(7.0);
  CHECK(lawResidual(h, w, u) < 1e-8);
  const Eigen::MatrixXd N = Eigen::FullPivLU<Eigen::MatrixXd>(w.A * w.scale.asDiagonal()).kernel();
  REQUIRE(N.cols() == 1);
  const Eigen::VectorXd z = (u - w.u_nominal).cwiseQuotient(w.scale);
  CHECK(std::abs(N.col(0).normalized().dot(z)) < 1e-9 * std::max(1.0, z.norm()));

  TaskLawData row(h.m, h.e, 1);
  row.input_rows(0, 8) = row.input_rows(0, 9) = 1;  // the two thrusts
  row.input_values(0) = 17.0;
  CHECK(lawResidual(h, row, u) < 1e-8);
  CHECK(u(8) + u(9) == Approx(17.0).epsilon(1e-12));
}

TEST_CASE("Template Poincaré map: the walk's orbit is a fixed point, its Jacobian predicts the steps, stable "
          "with the heading loop",
          "[embedding][poincare]") {
  HarpyWalk h;
  TemplateWalkConfig cfg;
  cfg.t_end = 1e9;
  const auto settled = [&](const TemplateWalkConfig& c, Eigen::VectorXd& q, Eigen::VectorXd& qd) {
    q = h.q;
    qd = h.qd;
    TemplateWalker walker(h.m, h.e, h.g, h.rl, c);
    TemplateWalkResult res;
    double t = 0;
    for (int k = 0; k < 12; ++k) REQUIRE(walker.step(q, qd, t, res) == Status::Ok);
  };
  Eigen::VectorXd q, qd;
  settled(cfg, q, qd);
  TemplatePoincare P(h.m, h.e, h.g, h.rl, cfg);
  Eigen::VectorXd z = P.fromState(q, qd);
  REQUIRE(P.fixedPoint(z, 4) == Status::Ok);
  CHECK(P.residual < 1e-9);
  Eigen::MatrixXd J;
  REQUIRE(P.jacobian(z, J) == Status::Ok);
  double largest = 0;
  const Eigen::VectorXcd ev = eigenvaluesOf(J);
  for (Eigen::Index k = 0; k < ev.size(); ++k) largest = std::max(largest, std::abs(ev(k)));
  CHECK(largest < 1);
  // Five steps from a small perturbation against J⁵ times it: the Jacobian is the steps' linearisation.
  std::mt19937 rng(4);
  const Eigen::VectorXd dz = 1e-5 * test::randomVector(P.size(), rng, 1.0);
  Eigen::VectorXd zk = z + dz, next, lin = dz;
  for (int k = 0; k < 5; ++k) {
    REQUIRE(P.map(zk, next) == Status::Ok);
    zk = next;
    lin = J * lin;
  }
  CHECK(((zk - z) - lin).norm() < 0.05 * lin.norm() + 1e-9);
  // Without the heading loop the orbit's yaw mode is not damped (docs/harpy.md): an eigenvalue
  // on or outside the unit circle.
  TemplateWalkConfig speed_only = cfg;
  speed_only.control.heading_share = 0;
  settled(speed_only, q, qd);
  TemplatePoincare Ps(h.m, h.e, h.g, h.rl, speed_only);
  Eigen::VectorXd zs = Ps.fromState(q, qd);
  REQUIRE(Ps.fixedPoint(zs, 4) == Status::Ok);
  REQUIRE(Ps.jacobian(zs, J) == Status::Ok);
  double largest_speed_only = 0;
  const Eigen::VectorXcd evs = eigenvaluesOf(J);
  for (Eigen::Index k = 0; k < evs.size(); ++k) largest_speed_only = std::max(largest_speed_only, std::abs(evs(k)));
  CHECK(largest_speed_only > 0.99);
}
