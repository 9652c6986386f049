// The contact guard (governor/contact_guard.hpp): the demand onto the normal force's margin with
// the least change, checked against the stance forces of a separate solve, which constraints it
// guards, and what it changes in closed loop under sensor noise.
#include <catch2/catch.hpp>

#include <random>

#include "hzd_fixtures.hpp"
#include "primer/governor/contact_guard.hpp"
#include "primer/sim/vlip_scenario.hpp"

using namespace primer;

namespace {
/// The weighted norm the guard's change is least in: each input in its own range.
double rangeNorm(const Model& m, const Eigen::VectorXd& du) {
  double s = 0;
  for (int j = 0; j < m.nu(); ++j) s += std::pow(du(j) / (inputUpper(m, j) - inputLower(m, j)), 2);
  return std::sqrt(s);
}
}  // namespace

namespace {
/// A stance state of setup s on its manifold at a fraction of the step.
void manifoldPoint(const test::Setup& s, double fraction, Eigen::VectorXd& q, Eigen::VectorXd& dq) {
  HzdData ws(s.model, s.vc.size());
  manifoldState(s.model, s.vc, ws, s.vc.theta_plus + fraction * s.vc.phaseSpan(),
                s.model.stance == StanceKind::Spatial ? -2.0 : 0.5, Eigen::VectorXd::Zero(s.vc.size()));
  q = ws.zd.q;
  dq = ws.zd.dq;
}

/// The contact force of demand u at (q, dq), from the forward dynamics' own solve.
Eigen::VectorXd forceOf(const Model& m, const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const Eigen::VectorXd& u) {
  Data<double> fwd(m);
  REQUIRE(stanceAcceleration(m, fwd, q, dq, u) == Status::Ok);
  return fwd.F;
}
}  // namespace

TEST_CASE("contactGuard: the demand onto the normal force's margin, the least change in the inputs' ranges",
          "[contact_guard]") {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (auto s : {test::fiveLink(rng), test::threeLink(rng), test::vlipSetup(rng)}) {
    // Limits far beyond the demands, so that no input stops at one (below: the model's own).
    Model& m = s.model;
    for (auto& a : m.actuators) a.effort_limit *= 1e3;
    for (auto& t : m.thrusters) t.max_thrust *= 1e3;
    INFO(m.source);
    const double f_min = 20;
    ConstraintStack cs(m);
    cs.minNormalForce(f_min).actuatorLimits().minCoordinate(m.coordinate_names[0], 10.0);  // the last never holds
    const ConstraintValues values = cs.defaults();
    const int fn = cs.layout().nc - 1;  // the normal force in F
    const ContactGuard guard;
    GuardData law(m.nu());
    for (int t = 0; t < 5; ++t) {
      Eigen::VectorXd q, dq;
      manifoldPoint(s, 0.2 + 0.15 * t, q, dq);
      Data<double> d(m);
      REQUIRE(stanceDynamics(m, d, q, dq) == Status::Ok);
      // A demand whose normal force is 5 N: the guard moves u for the force alone, and the
      // coordinate bound it cannot move is left alone.
      Eigen::VectorXd u(m.nu());
      for (int j = 0; j < m.nu(); ++j) u(j) = 1e-3 * inputUpper(m, j) * normal(rng);
      const Eigen::RowVectorXd g = d.Lambda.row(fn);
      u -= (d.F0(fn) + g.dot(u) - 5.0) / g.squaredNorm() * g.transpose();
      Eigen::VectorXd guarded = u;
      REQUIRE(contactGuard(m, cs, values, guard, d, guarded, law) == GuardState::Acting);
      CHECK(forceOf(m, q, dq, guarded)(fn) == Approx(f_min * (1 + guard.margin)).epsilon(1e-9));
      // Least change: every other demand with that force moves further, in the inputs' ranges
      // (small steps both ways along random directions that keep F_n: the first-order test).
      const Eigen::VectorXd du = guarded - u;
      for (int k = 0; k < 20; ++k) {
        Eigen::VectorXd p(m.nu());
        for (int j = 0; j < m.nu(); ++j) p(j) = normal(rng) * (inputUpper(m, j) - inputLower(m, j));
        p -= g.dot(p) / g.squaredNorm() * g.transpose();  // keeps F_n
        p *= 1e-3 * rangeNorm(m, du) / rangeNorm(m, p);
        CHECK(rangeNorm(m, du + p) >= rangeNorm(m, du));
        CHECK(rangeNorm(m, du - p) >= rangeNorm(m, du));
      }
      // A demand above the margin, and the guard switched off, leave u as it is.
      const Eigen::VectorXd above = u + 2 * du;
      Eigen::VectorXd again = above;
      CHECK(contactGuard(m, cs, values, guard, d, again, law) == GuardState::Off);
      CHECK(again == above);
      again = u;
      CHECK(contactGuard(m, cs, values, ContactGuard{false}, d, again, law) == GuardState::Off);
      CHECK(again == u);
    }
  }
}

TEST_CASE("contactGuard: the demand into the friction cone narrowed by the margin, inputs within their limits",
          "[contact_guard]") {
  std::mt19937 rng(12);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (auto s : {test::fiveLink(rng), test::threeLink(rng), test::vlipSetup(rng)}) {
    const Model& m = s.model;
    INFO(m.source);
    // The VLIP's leg is massless: its ground force lies along the leg whatever the inputs, so no
    // input moves the friction ratio and only the normal force's bound can be held.
    const bool ratio_fixed = m.stance == StanceKind::Spatial;
    const double mu = 0.15, f_min = 5.0;
    ConstraintStack cs(m);
    cs.frictionCone(mu).minNormalForce(f_min);  // the pyramid's faces on a planar contact, the circle in 3D
    const ConstraintValues values = cs.defaults();
    const int nc = cs.layout().nc;
    const ContactGuard guard;
    GuardData law(m.nu());
    int acted = 0, outside = 0;
    for (int t = 0; t < 40; ++t) {
      Eigen::VectorXd q, dq;
      manifoldPoint(s, 0.1 + 0.02 * t, q, dq);
      Data<double> d(m);
      REQUIRE(stanceDynamics(m, d, q, dq) == Status::Ok);
      // A demand inside the limits; random, so that many leave the cone.
      Eigen::VectorXd u(m.nu());
      for (int j = 0; j < m.nu(); ++j) u(j) = std::clamp(0.3 * inputUpper(m, j) * normal(rng), inputLower(m, j), inputUpper(m, j));
      Eigen::VectorXd guarded = u;
      const GuardState st = contactGuard(m, cs, values, guard, d, guarded, law);
      for (int j = 0; j < m.nu(); ++j) {  // the guard never takes an input past its limits
        CHECK(guarded(j) >= inputLower(m, j));
        CHECK(guarded(j) <= inputUpper(m, j));
      }
      const Eigen::VectorXd F0 = forceOf(m, q, dq, u), F = forceOf(m, q, dq, guarded);
      const double fn = F(nc - 1), ft = F.head(nc - 1).norm(), tol = 1e-7 * (1 + std::abs(fn));
      outside += F0.head(nc - 1).norm() > (1 - guard.margin) * mu * F0(nc - 1) || F0(nc - 1) < f_min * (1 + guard.margin);
      const bool cone = ft <= (1 - guard.margin) * mu * fn + tol, bound = fn >= f_min * (1 + guard.margin) - tol;
      INFO("state " << int(st) << " F " << F.transpose());
      switch (st) {
        case GuardState::Off: CHECK(guarded == u); break;
        case GuardState::Acting: CHECK((cone && bound)); ++acted; break;
        case GuardState::BoundsOnly: CHECK(bound); break;
        case GuardState::Infeasible: CHECK(guarded == u); break;
      }
      // With the friction part off, the bounds alone: the cone is left as the law's demand had it.
      ContactGuard bounds_only;
      bounds_only.friction = false;
      Eigen::VectorXd b = u;
      const GuardState sb = contactGuard(m, cs, values, bounds_only, d, b, law);
      if (F0(nc - 1) >= f_min * (1 + guard.margin)) CHECK(b == u);
      else CHECK((sb == GuardState::Acting && forceOf(m, q, dq, b)(nc - 1) >= f_min * (1 + guard.margin) - tol));
      if (ratio_fixed) {
        CHECK(st != GuardState::Acting);
        if (F0(nc - 1) < f_min) CHECK(bound);  // the bound alone, where the cone cannot be met
        if (F0(nc - 1) > 0 && fn > 0)
          CHECK(ft / fn == Approx(F0.head(nc - 1).norm() / F0(nc - 1)).epsilon(1e-9));
      }
    }
    INFO(outside << " demands outside, " << acted << " moved inside");
    if (!ratio_fixed) {
      CHECK(outside >= 10);
      CHECK(acted >= outside * 3 / 4);  // the limits decide few of these
    }
  }
}

TEST_CASE("contactGuard: which constraints are on the contact force alone", "[contact_guard]") {
  const Model m = vlip();
  ConstraintStack cs(m);
  cs.minNormalForce(20).frictionCone(0.7).actuatorLimits().thrustLimits().minCoordinate("pendulum", 0.1);
  const ConstraintLayout& L = cs.layout();
  cs.linear("tangential force", {{L.F(0), 1.0}}, 50.0).linear("mixed", {{L.F(0), 1.0}, {L.u(0), 1.0}}, 0.0);
  int guarded = 0;
  for (int i = 0; i < cs.size(); ++i) guarded += isContactForceConstraint(cs[i], L);
  CHECK(guarded == 3);
  for (const char* name : {"normal force", "tangential force", "friction cone"})
    CHECK(isContactForceConstraint(cs[cs.index(name)], L));
  CHECK_FALSE(isContactForceConstraint(cs[cs.index("mixed")], L));
}

TEST_CASE("contactGuard: under sensor noise the VLIP keeps its normal force; without the guard it does not",
          "[contact_guard][vlip]") {
  // The shipped scenario on good ground throughout, with the campaign family's largest sensor
  // noise: the IO-linearising law passes the velocity noise to the leg force (K_d ẏ), and for a
  // tick the demand pulls F_n below its 20 N bound although the manifold keeps it far above.
  vlip_scenario::Config cfg;
  cfg.mu_patch = cfg.mu_good;
  cfg.plant.sensor.noise_q = 1e-3;
  cfg.plant.sensor.noise_dq = 0.02;
  cfg.plant.sensor.delay = 2e-3;
  auto normalForceViolations = [&](bool guard) {
    cfg.contact_guard = guard;
    const vlip_scenario::Result r = vlip_scenario::run(true, cfg);
    REQUIRE(r.summary.status == Status::Ok);
    int k = 0;
    for (std::size_t i = 0; i < r.constraint_names.size(); ++i)
      if (r.constraint_names[i] == "normal force") k = int(i);
    int n = 0;
    for (const auto& s : r.samples) n += s.c(k) < -1e-6;
    return n;
  };
  CHECK(normalForceViolations(false) > 0);
  CHECK(normalForceViolations(true) == 0);
}
