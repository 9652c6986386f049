// The plant's departures from the controller's picture (include/primer/sim/plant.hpp): the
// inertial error, the sensor's delay and noise, and a push, each against a law that does not use
// the code under test: the impulse-momentum balance about the stance foot, the statistics of the
// noise, a ramp's delayed value.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "primer/hzd/gait.hpp"
#include "primer/model/robots.hpp"
#include "primer/sim/biped_walker.hpp"
#include "primer/sim/five_link_scenario.hpp"
#include "primer/sim/plant.hpp"
#include "random_states.hpp"

using namespace primer;
using primer::test::randomConfiguration;
using primer::test::randomVector;

namespace {

/// Angular momentum of the robot about the world point c, from the bodies' centre-of-mass
/// velocities and angular velocities (not from the mass matrix).
Eigen::Vector3d angularMomentum(const Model& m, const Eigen::VectorXd& x, const Eigen::Vector3d& c) {
  Data<double> d(m);
  forwardKinematics(m, d, x.head(m.nq));
  forwardVelocities(m, d, x.tail(m.nq));
  Eigen::Vector3d H = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    const Body& b = m.bodies[i];
    const BodyPoint com{int(i), b.com};
    const Eigen::Vector3d w = d.R[i] * d.v[i].head<3>();
    H += b.mass * (pointPosition(d, com) - c).cross(pointVelocity(d, com)) +
         d.R[i] * b.inertia_com * d.R[i].transpose() * w;
  }
  return H;
}

Eigen::Vector3d linearMomentum(const Model& m, const Eigen::VectorXd& x) {
  Data<double> d(m);
  forwardKinematics(m, d, x.head(m.nq));
  forwardVelocities(m, d, x.tail(m.nq));
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < m.bodies.size(); ++i)
    p += m.bodies[i].mass * pointVelocity(d, BodyPoint{int(i), m.bodies[i].com});
  return p;
}

}  // namespace

TEST_CASE("perturbInertia: every factor in its band, reproducible from the seed", "[plant][inertia]") {
  const Model nominal = fiveLinkBiped();
  Model a = nominal, b = nominal, c = nominal;
  perturbInertia(a, 0.1, 7);
  perturbInertia(b, 0.1, 7);
  perturbInertia(c, 0.1, 8);
  bool differs = false;
  for (std::size_t i = 0; i < nominal.bodies.size(); ++i) {
    const Body &n = nominal.bodies[i], &p = a.bodies[i];
    if (n.mass > 0) CHECK(std::abs(p.mass / n.mass - 1) <= 0.1 + 1e-12);
    for (int k = 0; k < 3; ++k)
      if (n.com(k) != 0) CHECK(std::abs(p.com(k) / n.com(k) - 1) <= 0.1 + 1e-12);
    if (n.inertia_com(0, 0) > 0) CHECK(std::abs(p.inertia_com(0, 0) / n.inertia_com(0, 0) - 1) <= 0.1 + 1e-12);
    CHECK(p.mass == b.bodies[i].mass);
    differs = differs || p.mass != c.bodies[i].mass;
  }
  CHECK(differs);
  Model z = nominal;
  perturbInertia(z, 0.0, 3);
  for (std::size_t i = 0; i < nominal.bodies.size(); ++i) CHECK(z.bodies[i].mass == nominal.bodies[i].mass);
  CHECK_THROWS_AS(perturbInertia(z, 1.0, 3), InputError);
  CHECK_THROWS_AS(perturbInertia(z, -0.1, 3), InputError);
}

TEST_CASE("Sensor: the delay returns a ramp's value that long ago, the noise has its standard deviation",
          "[plant][sensor]") {
  const double dt = 1e-3;
  SECTION("delay, interpolated between ticks") {
    SensorSpec s;
    s.delay = 1.5e-3;
    Sensor sensor(1, s, dt);
    Eigen::VectorXd x(2);
    for (int k = 0; k < 10; ++k) {
      const double t = k * dt;
      x << 2 * t, -3 * t;  // a ramp: its value at t − delay is known in closed form
      const Eigen::VectorXd& y = sensor.measure(x);
      const double td = std::max(0.0, t - s.delay);
      if (k >= 2) {
        CHECK(y(0) == Approx(2 * td).margin(1e-12));
        CHECK(y(1) == Approx(-3 * td).margin(1e-12));
      }
    }
    sensor.restart();  // after an impact only the new state is known
    x << 5, 6;
    const Eigen::VectorXd& y = sensor.measure(x);
    CHECK(y(0) == 5);
    CHECK(y(1) == 6);
  }
  SECTION("noise") {
    SensorSpec s;
    s.noise_q = 1e-3;
    s.noise_dq = 2e-2;
    s.seed = 11;
    Sensor sensor(3, s, dt);
    const Eigen::VectorXd x = Eigen::VectorXd::Constant(6, 0.5);
    const int N = 20000;
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(6), sq = Eigen::VectorXd::Zero(6);
    for (int k = 0; k < N; ++k) {
      const Eigen::VectorXd e = sensor.measure(x) - x;
      sum += e;
      sq += e.cwiseAbs2();
    }
    for (int i = 0; i < 6; ++i) {
      const double sd = i < 3 ? s.noise_q : s.noise_dq;
      CHECK(std::abs(sum(i) / N) < 4 * sd / std::sqrt(double(N)));
      CHECK(std::sqrt(sq(i) / N) == Approx(sd).epsilon(0.03));
    }
  }
  SECTION("bad specifications are refused") {
    SensorSpec s;
    s.delay = -1e-3;
    CHECK_THROWS_AS(Sensor(2, s, dt), InputError);
    s.delay = 0;
    s.noise_q = -1;
    CHECK_THROWS_AS(Sensor(2, s, dt), InputError);
  }
}

TEST_CASE("applyPush: the robot's angular momentum about the stance foot changes by r x P", "[plant][push]") {
  // The ground's impulse acts at the stance foot, so about that point only the push's moment
  // changes the angular momentum; the linear momentum changes by P plus the ground's impulse.
  for (const Model& m : {fiveLinkBiped(), vlip()}) {
    std::mt19937 rng(5);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = randomConfiguration(m, rng), dq = randomVector(m.nq, rng, 1.0);
      Eigen::VectorXd x(2 * m.nq);
      x << q, dq;
      for (int k : m.p1) x(m.nq + k) = 0;  // the stance foot at rest
      Push push;
      push.link = m.stance == StanceKind::Planar ? "torso" : "body";
      // The VLIP's mass is a point on a frame with no roll joint: a push off the mass would
      // meet the structure's moment about the leg, so it is pushed at the mass.
      push.point = m.stance == StanceKind::Planar ? Eigen::Vector3d(0.01, 0, 0.05) : Eigen::Vector3d::Zero();
      std::uniform_real_distribution<double> u(-3, 3);
      push.impulse = Eigen::Vector3d(u(rng), m.stance == StanceKind::Planar ? 0.0 : u(rng), u(rng));
      Data<double> d(m);
      forwardKinematics(m, d, q);
      const Eigen::Vector3d foot = pointPosition(d, m.contact);
      const Eigen::Vector3d at = pointPosition(d, m.point(push.link, push.point));
      const Eigen::Vector3d H0 = angularMomentum(m, x, foot), p0 = linearMomentum(m, x);
      Eigen::VectorXd after = x;
      const Eigen::VectorXd ground = applyPush(m, d, push, after);
      const Eigen::Vector3d dH = angularMomentum(m, after, foot) - H0;
      const Eigen::Vector3d expected = (at - foot).cross(push.impulse);
      if (m.stance == StanceKind::Planar) {
        CHECK(dH.y() == Approx(expected.y()).margin(1e-9 * (1 + expected.norm())));
      } else {
        for (int i = 0; i < 3; ++i) CHECK(dH(i) == Approx(expected(i)).margin(1e-9 * (1 + expected.norm())));
      }
      Eigen::Vector3d G = Eigen::Vector3d::Zero();
      if (m.stance == StanceKind::Planar) G << ground(0), 0, ground(1);
      else G = ground.head<3>();
      const Eigen::Vector3d dp = linearMomentum(m, after) - p0;
      for (int i = 0; i < 3; ++i) CHECK(dp(i) == Approx(push.impulse(i) + G(i)).margin(1e-9));
      for (int k : m.p1) CHECK(after(m.nq + k) == 0);
    }
  }
}

TEST_CASE("BipedWalker: the plant's own model and the sensor reach the run", "[plant][walker]") {
  // Three runs of the five-link scenario on good ground: nominal; a heavier plant (the flow, the
  // GRF and the impact use it: the normal force grows with the plant's weight); a delayed sensor
  // (the outcome changes, the walk goes on).
  five_link_scenario::Config cfg;
  cfg.t_end = 1.5;
  cfg.patch_start = 1e9;
  const auto nominal = five_link_scenario::run(cfg);
  five_link_scenario::Config heavy = cfg;
  heavy.plant.inertia_error = 0.2;
  heavy.plant.inertia_seed = 3;
  const auto perturbed = five_link_scenario::run(heavy);
  Model plant = fiveLinkBiped();
  perturbInertia(plant, 0.2, 3);
  const double weight_ratio = plant.totalMass() / fiveLinkBiped().totalMass();
  REQUIRE(std::abs(weight_ratio - 1) > 0.02);
  double fn_nominal = 0, fn_perturbed = 0;
  const std::size_t n = std::min(nominal.samples.size(), perturbed.samples.size());
  for (std::size_t i = 0; i < n; ++i) {
    fn_nominal += nominal.samples[i].F(1);
    fn_perturbed += perturbed.samples[i].F(1);
  }
  // The mean normal force is the weight (the centre of mass returns each step): the plant's.
  CHECK(fn_perturbed / fn_nominal == Approx(weight_ratio).epsilon(0.05));
  // The flow is the plant's: before the first impact (0.1 s; the steps take about 0.5 s) the
  // controller, with the nominal model, does not keep the heavier plant on the nominal path.
  REQUIRE(n > 100);
  REQUIRE(nominal.steps.front().t_impact > 0.2);
  CHECK((perturbed.samples[100].q - nominal.samples[100].q).norm() > 1e-6);
  five_link_scenario::Config late = cfg;
  late.plant.sensor.delay = 2e-3;
  const auto delayed = five_link_scenario::run(late);
  CHECK(delayed.summary.status == Status::Ok);
  REQUIRE(delayed.samples.size() > 100);
  CHECK((delayed.samples[100].u - nominal.samples[100].u).norm() > 1e-6);
}

TEST_CASE("Walkers: the governor is told its μ, the plant keeps the ground's", "[plant][told]") {
  const Model m = fiveLinkBiped();
  const Gait gait = loadGait(modelPath("five_link_gait.txt"), m);
  five_link_scenario::Config cfg;
  const PrimedController c = five_link_scenario::makeController(m, gait, cfg);
  BipedWalker walker(c, gait.relabeling, BipedWalker::friction([](double) { return 0.7; }));
  walker.setToldWorld(BipedWalker::friction([](double t) { return t < 0.5 ? 0.3 : 0.4; }));
  const Eigen::VectorXd x = stateOnManifold(m, gait.vc, gait.vc.theta_plus, gait.dtheta_plus);
  walker.control(0.0, x);
  CHECK(walker.data().primer.constraint_values.friction == 0.3);
  CHECK(walker.trueValues().friction == 0.7);
  walker.control(0.6, x);
  CHECK(walker.data().primer.constraint_values.friction == 0.4);
  CHECK(walker.trueValues().friction == 0.7);
}
