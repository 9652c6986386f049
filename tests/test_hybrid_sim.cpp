// HybridSimulator (integrate/hybrid_simulator.hpp) and CsvLog (integrate/csv_log.hpp) on systems with
// known solutions: a falling ball (RK4 is exact for its quadratic trajectory, so the event time
// is known to rounding), a bouncing ball, a blow-up, and a stop requested by the system.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "primer/integrate/csv_log.hpp"
#include "primer/integrate/hybrid_simulator.hpp"

using namespace primer;

namespace {

// x = [z, v]; ż = v, v̇ = −g; guard z; reset v ← −e v.
struct Ball {
  double g = 9.81, e = 0.8;
  int after_steps = 0, resets = 0;
  double last_t = -1;
  bool monotone = true;
  void flow(double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
    dx(0) = x(1);
    dx(1) = -g;
  }
  double guard(double, const Eigen::VectorXd& x) const { return x(0); }
  void reset(double, Eigen::VectorXd& x) {
    x(1) = -e * x(1);
    ++resets;
  }
  void afterStep(double t, const Eigen::VectorXd&) {
    monotone = monotone && t > last_t;
    last_t = t;
    ++after_steps;
  }
};

// ẋ = x²: blows up at t = 1/x0.
struct BlowUp {
  void flow(double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) { dx = x.cwiseProduct(x); }
  double guard(double, const Eigen::VectorXd&) { return 1.0; }
  void reset(double, Eigen::VectorXd&) {}
  void afterStep(double, const Eigen::VectorXd&) {}
};

// Reports a failure after t > 0.3.
struct Quitter {
  double t_now = 0;
  void flow(double, const Eigen::VectorXd&, Eigen::VectorXd& dx) { dx.setOnes(); }
  double guard(double, const Eigen::VectorXd&) { return 1.0; }
  void reset(double, Eigen::VectorXd&) {}
  void afterStep(double t, const Eigen::VectorXd&) { t_now = t; }
  Status status() const { return t_now > 0.3 ? Status::SingularDecoupling : Status::Ok; }
  std::string message() const { return "quitter gave up"; }
};

}  // namespace

TEST_CASE("Event of a falling ball is located to better than 1e-9 s", "[sim][event]") {
  for (double h : {1e-2, 3.7e-3, 1e-3}) {
    Ball b;
    Eigen::VectorXd x0(2);
    x0 << 1.3, 0.4;
    SimOptions o;
    o.max_events = 1;
    const SimResult r = simulate(b, x0, 0.0, 5.0, h, o);
    REQUIRE(r.status == Status::Ok);
    REQUIRE(r.reason == StopReason::MaxEvents);
    REQUIRE(r.event_times.size() == 1);
    // z(t) = z0 + v0 t − g t²/2 = 0.
    const double t_hit = (x0(1) + std::sqrt(x0(1) * x0(1) + 2 * b.g * x0(0))) / b.g;
    CHECK(std::abs(r.event_times[0] - t_hit) < 1e-9);
    // Reset applied: upward velocity e·|v⁻|.
    const double v_minus = x0(1) - b.g * t_hit;
    CHECK(std::abs(r.x(1) + b.e * v_minus) < 1e-8);
    CHECK(std::abs(r.x(0)) < 1e-8);
    CHECK(b.resets == 1);
    CHECK(b.after_steps == r.steps);  // once per accepted step
    CHECK(b.monotone);
  }
}

TEST_CASE("Bouncing ball: event times follow the restitution law", "[sim][event]") {
  Ball b;
  Eigen::VectorXd x0(2);
  x0 << 1.0, 0.0;
  const SimResult r = simulate(b, x0, 0.0, 2.5, 2e-3);
  REQUIRE(r.status == Status::Ok);
  CHECK(r.reason == StopReason::EndTime);
  CHECK(std::abs(r.t - 2.5) < 1e-12);
  REQUIRE(r.event_times.size() >= 3);
  // Flight time between bounces k and k+1 is 2 v_k / g with v_{k+1} = e v_k.
  const double v1 = std::sqrt(2 * b.g * 1.0);
  double t = std::sqrt(2.0 / b.g), v = b.e * v1;
  for (std::size_t k = 0; k < r.event_times.size(); ++k) {
    CHECK(std::abs(r.event_times[k] - t) < 1e-9);
    t += 2 * v / b.g;
    v *= b.e;
  }
}

TEST_CASE("Guard fires only on a crossing from positive to non-positive", "[sim][event]") {
  Ball b;
  Eigen::VectorXd x0(2);
  x0 << -0.5, -1.0;  // starts below ground: guard never positive, no event
  const SimResult r = simulate(b, x0, 0.0, 0.5, 1e-2);
  CHECK(r.event_times.empty());
  CHECK(b.resets == 0);
}

TEST_CASE("Divergence is reported with a diagnostic", "[sim][diverge]") {
  BlowUp s;
  Eigen::VectorXd x0(2);
  x0 << 1.0, 0.5;
  const SimResult r = simulate(s, x0, 0.0, 2.0, 1e-3);
  CHECK(r.status == Status::Diverged);
  CHECK(r.reason == StopReason::Diverged);
  CHECK(r.t < 1.0 + 1e-2);  // blow-up of the first component at t = 1
  CHECK(r.message.find("component 0") != std::string::npos);
  SimOptions o;
  o.state_bound = 10;
  const SimResult r2 = simulate(s, x0, 0.0, 2.0, 1e-3, o);
  CHECK(r2.status == Status::Diverged);
  CHECK(r2.t < 0.95);  // x(t) = 1/(1 − t) passes 10 at t = 0.9
  CHECK(r2.message.find("exceeds") != std::string::npos);
}

TEST_CASE("A system status stops the run with its message", "[sim]") {
  Quitter s;
  const SimResult r = simulate(s, Eigen::VectorXd::Zero(3), 0.0, 1.0, 0.1);
  CHECK(r.status == Status::SingularDecoupling);
  CHECK(r.reason == StopReason::SystemStop);
  CHECK(r.message.find("quitter gave up") != std::string::npos);
  CHECK(r.t < 0.45);
  CHECK_THROWS_AS(simulate(s, Eigen::VectorXd::Zero(3), 0.0, 1.0, -0.1), InputError);
}

TEST_CASE("CsvLog writes a header and rows of the header's width", "[sim][csv]") {
  const std::string path = "test_hybrid_sim_log.csv";
  {
    CsvLog log(path, concatNames({{"t"}, CsvLog::names("q_", {"a", "b"}), {"u"}}));
    Eigen::Vector2d q(1.5, -2.25);
    log.row(0.125, q, 3.0);
    CHECK_THROWS_AS(log.row(1.0, q), InputError);  // one value short
  }
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  CHECK(header == "t,q_a,q_b,u");
  CHECK(row == "0.125,1.5,-2.25,3");
  std::remove(path.c_str());
}
