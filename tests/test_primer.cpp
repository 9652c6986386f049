// Tests of the primer layer: deformation (eqs 6–8, 12 (eq:output-dyn, eq:deformed-manifold, eq:ss_sol,
// eq:ss-rep-set) and Section 3's control law), constraint stack, governor update law,
// thruster window, and the paper's VLIP scenario under RK4.
#include <catch2/catch.hpp>

#include "hzd_fixtures.hpp"
#include "table_use.hpp"
#include "primer/sim/vlip_scenario.hpp"

using namespace primer;

namespace {

/// Integrates the pinned stance closed loop with constant ω from (q, dq) for T seconds (RK4,
/// continuous-time IO-linearising law). Returns the final state.
Eigen::VectorXd closedLoop(const test::Setup& s, const Eigen::VectorXd& omega, Eigen::VectorXd x, double T,
                           double h = 1e-3) {
  const Model& m = s.model;
  HzdData ws(m, s.vc.size());
  const Eigen::VectorXd u_free = Eigen::VectorXd::Zero(m.nu());
  auto f = [&](double, const Eigen::VectorXd& xx) {
    Eigen::VectorXd dx(2 * m.nq);
    REQUIRE(ioLinearizingControl(m, s.vc, s.gains, ws, xx.head(m.nq), xx.tail(m.nq), omega, u_free) == Status::Ok);
    dx << xx.tail(m.nq), ws.model.qdd0 + ws.model.qdd_u * ws.u;
    return dx;
  };
  for (double t = 0; t < T - 1e-12; t += h) x = rk4Step(f, t, x, h);
  return x;
}

Eigen::VectorXd manifoldStart(const test::Setup& s, const Eigen::VectorXd& sigma, double dtheta) {
  HzdData ws(s.model, s.vc.size());
  manifoldState(s.model, s.vc, ws, s.vc.theta_plus + 0.3 * s.vc.phaseSpan(), dtheta, sigma);
  Eigen::VectorXd x(2 * s.model.nq);
  x << ws.zd.q, ws.zd.dq;
  return x;
}

}  // namespace

TEST_CASE("Constant primer: outputs converge to the steady state of eqs 7, 8 (eq:deformed-manifold, eq:ss_sol)", "[primer][deformation]") {
  std::mt19937 rng(3);
  for (auto s : {test::fiveLink(rng), test::threeLink(rng), test::vlipSetup(rng)}) {
    const int n = s.vc.size();
    const Deformation def(s.gains.Kp, s.gains.Kd);
    Eigen::VectorXd omega(n);
    for (int i = 0; i < n; ++i) omega(i) = (i % 2 ? -1.0 : 1.0) * 0.4;  // rad/s (m/s for the leg)
    // The closed loop itself says where the outputs settle (below): σ from eq 8 (eq:ss_sol) must be that.
    const Eigen::VectorXd sigma = def.steadyOutput(omega);
    // Start on the undeformed manifold; after 0.4 s (8 time constants of the PD) y = σ, ẏ = 0.
    const double dth = s.model.stance == StanceKind::Spatial ? -3.0 : 0.4;  // stays inside the step
    const Eigen::VectorXd x = closedLoop(s, omega, manifoldStart(s, Eigen::VectorXd::Zero(n), dth), 0.4);
    HzdData ws(s.model, n);
    evaluateOutputs(s.vc, ws, x.head(s.model.nq), x.tail(s.model.nq));
    // IO linearisation makes the error exactly linear: with critically damped gains
    // (K_p = λ², K_d = 2λ) and y(0) = ẏ(0) = 0, y − σ = −σ (1 + λt) e^{−λt}.
    const double lam = std::sqrt(s.gains.Kp(0, 0)), T = 0.4;
    const Eigen::VectorXd expected = sigma * (1 - (1 + lam * T) * std::exp(-lam * T));
    CHECK((ws.outputs.y - expected).norm() < 1e-6 * sigma.norm());
    CHECK((ws.outputs.dy - sigma * lam * lam * T * std::exp(-lam * T)).norm() < 1e-5 * sigma.norm());
    // Eq 12 (eq:ss-rep-set): the primed state z = (y, −(ẏ + ω)) approaches the locus Y_ω.
    CHECK(def.locusResidual(ws.outputs.y, ws.outputs.dy, omega).norm() < 0.01 * sigma.norm());
  }
}

TEST_CASE("The shift deformation keeps relative degree and transversality", "[primer][deformation]") {
  std::mt19937 rng(4);
  for (auto s : {test::fiveLink(rng), test::threeLink(rng), test::vlipSetup(rng)}) {
    const Model& m = s.model;
    const int n = s.vc.size();
    HzdData a(m, n), b(m, n), ctrl(m, n);
    const Eigen::VectorXd u_free = Eigen::VectorXd::Zero(m.nu());
    for (int k = 0; k < 20; ++k) {
      const double th = s.vc.theta_plus + (k + 0.5) / 20 * s.vc.phaseSpan();
      const Eigen::VectorXd sigma = Eigen::VectorXd::Constant(n, 0.05);
      ManifoldPoint p0, p1;
      REQUIRE(restrictionDynamics(m, s.vc, s.gains, a, th, 1.0, Eigen::VectorXd::Zero(n), u_free, p0) == Status::Ok);
      REQUIRE(restrictionDynamics(m, s.vc, s.gains, b, th, 1.0, sigma, u_free, p1) == Status::Ok);
      // null(∂h/∂q) = ν is the same on the deformed manifold (Section 3).
      CHECK((a.zd.nu - b.zd.nu).norm() < 1e-14);
      CHECK(std::abs(p1.alpha) > 0.1 * std::abs(p0.alpha));  // eq 5 (eq:transversality) does not vanish
      // Relative degree 2: the decoupling matrix stays invertible on Γ_σ.
      REQUIRE(ioLinearizingControl(m, s.vc, s.gains, ctrl, b.zd.q, b.zd.dq, Eigen::VectorXd::Zero(n), u_free) ==
              Status::Ok);
      CHECK(ctrl.io.LgLfh_lu.rcond() > 1e-6);
    }
  }
}

TEST_CASE("Extra condition: a rate-bounded primer keeps the outputs within the predicted tube", "[primer][rate]") {
  // Outputs follow σ(t) through K_p/(s² + K_d s + K_p); for |σ̇| ≤ ρ the lag is at most
  // (k_d/k_p) ρ once transients decay. Ramp σ at ρ and check the bound on the full model.
  std::mt19937 rng(5);
  test::Setup s = test::threeLink(rng);
  const Model& m = s.model;
  const double kp = s.gains.Kp(0, 0), kd = s.gains.Kd(0, 0), rho = 0.5;
  HzdData ws(m, 2);
  Eigen::VectorXd x = manifoldStart(s, Eigen::VectorXd::Zero(2), 0.8);
  const Eigen::VectorXd u_free = Eigen::VectorXd::Zero(m.nu());
  const Deformation def(s.gains.Kp, s.gains.Kd);
  double worst = 0, t = 0;
  const double h = 1e-3;
  for (int k = 0; k < 300; ++k, t += h) {
    const Eigen::VectorXd sigma = Eigen::VectorXd::Constant(2, rho * t);
    const Eigen::VectorXd omega = def.omega_of_sigma * sigma;
    auto f = [&](double, const Eigen::VectorXd& xx) {
      Eigen::VectorXd dx(2 * m.nq);
      REQUIRE(ioLinearizingControl(m, s.vc, s.gains, ws, xx.head(m.nq), xx.tail(m.nq), omega, u_free) == Status::Ok);
      dx << xx.tail(m.nq), ws.model.qdd0 + ws.model.qdd_u * ws.u;
      return dx;
    };
    x = rk4Step(f, t, x, h);
    evaluateOutputs(s.vc, ws, x.head(m.nq), x.tail(m.nq));
    if (t > 0.15)
      worst = std::max(worst, (ws.outputs.y - Eigen::VectorXd::Constant(2, rho * (t + h))).cwiseAbs().maxCoeff());
  }
  CHECK(worst <= 1.05 * kd / kp * rho);
  CHECK(worst >= 0.5 * kd / kp * rho);  // the bound is tight: the lag is real
}

TEST_CASE("Constraint stack: names, values and gradients", "[primer][constraints]") {
  const Model m = vlip();
  ConstraintStack cs(m);
  cs.minCoordinate("pendulum", 0.1, "pendulum angle").frictionPyramid(0.5).minNormalForce(20).thrustLimits().actuatorLimits();
  cs.add("leg below 0.9 m", [&](const Eigen::VectorXd& v, GradientRef g) {
    g.setZero();
    g(cs.layout().q(m.coordinate("leg"))) = -2 * v(cs.layout().q(m.coordinate("leg")));
    return 0.81 - std::pow(v(cs.layout().q(m.coordinate("leg"))), 2);
  });
  REQUIRE(cs.size() == 1 + 4 + 1 + 4 + 2 + 1);
  CHECK(cs.index("friction y -") == 4);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd v(cs.layout().size()), c(cs.size()), c2(cs.size());
  for (int i = 0; i < v.size(); ++i) v(i) = 50 * u(rng);
  v(cs.layout().q(m.coordinate("leg"))) = 0.8;
  Eigen::MatrixXd G(cs.size(), v.size());
  cs.evaluate(v, c, &G);
  const double Fn = v(cs.layout().F(2)), Fx = v(cs.layout().F(0)), Fy = v(cs.layout().F(1));
  CHECK(c(0) == Approx(v(m.coordinate("pendulum")) - 0.1));
  CHECK(c(1) == Approx(0.5 * Fn + Fx));
  CHECK(c(2) == Approx(0.5 * Fn - Fx));
  CHECK(c(4) == Approx(0.5 * Fn - Fy));
  CHECK(c(5) == Approx(Fn - 20));
  CHECK(c(cs.size() - 1) == Approx(0.81 - 0.64));
  // Gradients against central differences.
  for (int j = 0; j < v.size(); ++j) {
    Eigen::VectorXd vp = v, vm = v;
    vp(j) += 1e-6;
    vm(j) -= 1e-6;
    cs.evaluate(vp, c, nullptr);
    cs.evaluate(vm, c2, nullptr);
    CHECK(((c - c2) / 2e-6 - G.col(j)).norm() < 1e-6);
  }
  // Run-time values: μ and a bound from ConstraintValues; the stack keeps its own.
  ConstraintValues values = cs.defaults();
  CHECK(values.friction == 0.5);
  values.friction = 0.2;
  values.offset(0) = -0.3;
  cs.evaluate(v, values, c, nullptr);
  CHECK(c(1) == Approx(0.2 * Fn + Fx));
  CHECK(c(0) == Approx(v(m.coordinate("pendulum")) - 0.3));
  Eigen::RowVectorXd scratch(v.size());
  const Eigen::VectorXd dv = Eigen::VectorXd::Unit(v.size(), cs.layout().F(2));
  CHECK(cs.derivative(1, v, values, dv, scratch) == Approx(0.2));
  CHECK(cs.derivative(1, v, dv, scratch) == Approx(0.5));
  cs.evaluate(v, c, nullptr);
  CHECK(c(1) == Approx(0.5 * Fn + Fx));
  CHECK_THROWS_AS(cs.index("no such constraint"), Error);
}

TEST_CASE("Governor: a feasible target keeps σ = 0 and σ returns to 0 after a constraint-active phase",
          "[primer][governor]") {
  // Only the pendulum-angle bound, 0.5°: the target passes the foot at 4.3°, farther from the
  // bound (in σ units, c / ‖∂c/∂σ‖) than the repulsion's influence margin ζ = 0.03 rad, so the
  // primer must not move.
  vlip_scenario::Config cfg;
  cfg.params.zeta = 0.03;
  cfg.min_pendulum_deg = 0.5;
  cfg.min_normal_force = -1e9;
  cfg.mu_good = cfg.mu_patch = 1e3;
  const auto feasible = vlip_scenario::run(true, cfg);
  REQUIRE(feasible.summary.status == Status::Ok);
  CHECK(feasible.summary.violating == 0);
  double max_sigma = 0;
  for (const auto& s : feasible.samples) max_sigma = std::max(max_sigma, s.sigma.cwiseAbs().maxCoeff());
  CHECK(max_sigma == 0.0);

  // The bound rises to 5° between 0.4 s and 1.2 s: σ moves, then returns exactly to zero.
  cfg.pendulum_bound_deg = [](double t) { return t >= 0.4 && t < 1.2 ? 5.0 : 0.5; };
  cfg.t_end = 2.4;
  const auto active = vlip_scenario::run(true, cfg);
  REQUIRE(active.summary.status == Status::Ok);
  double during = 0, after = 0;
  for (const auto& s : active.samples) {
    const double a = s.sigma.cwiseAbs().maxCoeff();
    if (s.t > 0.4 && s.t < 1.2) during = std::max(during, a);
    if (s.t > 1.8) after = std::max(after, a);
  }
  CHECK(during > 0.01);
  CHECK(after == 0.0);
}

TEST_CASE("Governor: an infeasible constraint stack is reported and σ stays bounded", "[primer][governor]") {
  std::mt19937 rng(8);
  test::Setup s = test::vlipSetup(rng);
  const Model& m = s.model;
  ConstraintStack cs(m);
  // θ ≥ 0.5 and θ ≤ 0.2 cannot both hold: no admissible σ.
  cs.minCoordinate("pendulum", 0.5).maxCoordinate("pendulum", 0.2);
  PrimerParams pp;
  pp.horizon_points = 3;
  const PrimerGovernor gov(cs, s.gains, pp);
  PrimerData pd(m, s.vc, gov);
  HzdData ctrl(m, 2);
  const Eigen::VectorXd x = manifoldStart(s, Eigen::VectorXd::Zero(2), -3.0);
  const Eigen::VectorXd u_free = Eigen::VectorXd::Zero(m.nu());
  bool reported = false;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::VectorXd omega = gov.deformation.omega_of_sigma * pd.sigma;
    REQUIRE(ioLinearizingControl(m, s.vc, s.gains, ctrl, x.head(m.nq), x.tail(m.nq), omega, u_free) == Status::Ok);
    const Status st = primerUpdate(m, s.vc, s.gains, gov, pd, ctrl, u_free, 1e-3);
    reported = reported || st == Status::Infeasible;
    REQUIRE(pd.sigma.allFinite());
  }
  CHECK(reported);
  CHECK(pd.sigma.cwiseAbs().maxCoeff() <= pp.max_offset);  // degrades to a bounded compromise
}

TEST_CASE("Thruster window drives the internal state to the target orbit", "[primer][window]") {
  std::mt19937 rng(9);
  const Model m = vlip();
  const VlipGait gait = designVlipGait(m, VlipGaitSpec{});
  test::Setup s{m, gait.vc, test::defaultGains(2, {0, 1})};
  ThrusterWindow w;
  w.thrusters = {2};
  w.s_begin = 0.0;
  w.s_end = 1.0;
  w.orbit = OrbitTable::build(m, gait.vc, s.gains, gait.dtheta_plus, Eigen::VectorXd::Zero(m.nu()));
  // The table is the zero dynamics' orbit: integrating eq 10 (eq:rest-dyn) in time reproduces it.
  HzdData ws(m, 2);
  ManifoldPoint p;
  double th = gait.vc.theta_plus, thd = gait.dtheta_plus;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(2), u0 = Eigen::VectorXd::Zero(m.nu());
  for (int k = 0; k < 2000 && (th - gait.vc.theta_minus) * (gait.vc.theta_plus - gait.vc.theta_minus) > 0; ++k) {
    auto acc = [&](double a, double b) {
      REQUIRE(restrictionDynamics(m, gait.vc, s.gains, ws, a, b, zero, u0, p) == Status::Ok);
      return p.ddtheta;
    };
    const double h = 1e-4;
    const double k1 = acc(th, thd), k2 = acc(th + h / 2 * thd, thd + h / 2 * k1),
                 k3 = acc(th + h / 2 * (thd + h / 2 * k1), thd + h / 2 * k2),
                 k4 = acc(th + h * (thd + h / 2 * k2), thd + h * k3);
    th += h * thd + h * h / 6 * (k1 + k2 + k3);
    thd += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    double target, slope;
    w.orbit.at(th, target, slope);
    CHECK(thd == Approx(target).epsilon(1e-3));
  }
  // Starting 20 % slow, the window's thrust pulls θ̇ toward θ̇*(θ) on the manifold.
  th = gait.vc.theta_plus + 0.1 * gait.vc.phaseSpan();
  double target, slope;
  w.orbit.at(th, target, slope);
  Eigen::VectorXd u_free = Eigen::VectorXd::Zero(m.nu());
  REQUIRE(windowThrust(m, gait.vc, s.gains, w, ws, th, 0.8 * target, zero, u_free) == Status::Ok);
  REQUIRE(restrictionDynamics(m, gait.vc, s.gains, ws, th, 0.8 * target, zero, u_free, p) == Status::Ok);
  ManifoldPoint free;
  HzdData ws2(m, 2);
  REQUIRE(restrictionDynamics(m, gait.vc, s.gains, ws2, th, 0.8 * target, zero, u0, free) == Status::Ok);
  CHECK(std::abs(u_free(2)) > 0);
  CHECK((p.ddtheta - free.ddtheta) * (target - 0.8 * target) > 0);  // accelerates toward the orbit
}

TEST_CASE("VLIP scenario of the paper: primed satisfies the constraints, unprimed does not", "[primer][vlip]") {
  // Inputs saturated at the URDF limits and counted as constraints, the circular cone, and a slip
  // or lift-off ends the run (include/primer/sim/vlip_scenario.hpp).
  const vlip_scenario::Config cfg;
  const auto unprimed = vlip_scenario::run(false, cfg, false);
  const auto primed = vlip_scenario::run(true, cfg, false);
  INFO("unprimed " << unprimed.summary.violationFraction() << " (" << unprimed.summary.message << ") primed "
                   << primed.summary.violationFraction() << " longest episode " << primed.summary.longest_episode
                   << " saturated " << primed.summary.saturatedFraction() << " (" << primed.summary.message << ")");
  CHECK(unprimed.summary.violationFraction() >= 0.10);  // the scenario really is hard
  CHECK(unprimed.summary.falls == 1);                     // the target slips on the patch
  REQUIRE(primed.summary.status == Status::Ok);
  CHECK(primed.summary.falls == 0);
  CHECK(primed.summary.violationFraction() <= 0.01);
  CHECK(primed.summary.saturatedFraction() <= 0.01);
  CHECK(primed.summary.longest_episode <= 0.050);
  // Walking continues for the whole run: at least one step per 0.6 s (without the thruster window
  // the deformed gait's steps lengthen from the target's 0.4 s).
  CHECK(primed.summary.steps >= int(cfg.t_end / 0.6));
  CHECK(primed.summary.samples >= long(cfg.t_end / cfg.control_dt) - 2);
}

TEST_CASE("Round-robin sensitivities: one column per tick, all after a step boundary", "[primer][governor]") {
  const Model m = vlip();
  vlip_scenario::Config cfg;
  const VlipGait gait = designVlipGait(m, cfg.gait);
  PrimedController exact = vlip_scenario::makeController(m, gait, cfg, true);
  cfg.params.sensitivity_outputs = 1;
  PrimedController rr = vlip_scenario::makeController(m, gait, cfg, true);
  const VirtualConstraints& vc = gait.vc;
  const int n = vc.size();
  REQUIRE(n == 2);
  const Eigen::Vector2d sigma0(0.02, -0.01);
  auto state = [&](double s) {
    HzdData ws(m, n);
    ws.zd.q.setZero();
    double thd, slope;
    exact.window.orbit.at(vc.theta_plus + s * vc.phaseSpan(), thd, slope);
    manifoldState(m, vc, ws, vc.theta_plus + s * vc.phaseSpan(), thd, sigma0);
    Eigen::VectorXd x(2 * m.nq);
    x << ws.zd.q, ws.zd.dq;
    return x;
  };
  auto tick = [&](const PrimedController& c, PrimedControllerData& d, const Eigen::VectorXd& x) {
    d.primer.sigma = sigma0;
    d.primer.sigma_rate.setZero();
    const Status st = controlTick(c, d, x.head(m.nq), x.tail(m.nq), 1e-3);
    REQUIRE(!isFault(st));
    return d.primer.dcds;
  };
  auto same = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, int col) {
    return (a.col(col) - b.col(col)).norm() <= 1e-12 * (1.0 + b.col(col).norm());
  };
  const Eigen::VectorXd xa = state(0.2), xb = state(0.5);
  PrimedControllerData de(exact), dr(rr);
  const Eigen::MatrixXd exact_a = tick(exact, de, xa), exact_b = tick(exact, de, xb);
  // The columns must depend on the state, or the test below could not fail.
  REQUIRE((exact_a - exact_b).norm() > 1e-6 * exact_b.norm());
  // First tick: no earlier columns, so all of them.
  Eigen::MatrixXd g = tick(rr, dr, xa);
  CHECK((same(g, exact_a, 0) && same(g, exact_a, 1)));
  // Later in the same step: column 0 now, column 1 from the earlier tick; next tick column 1.
  g = tick(rr, dr, xb);
  CHECK(same(g, exact_b, 0));
  CHECK(same(g, exact_a, 1));
  CHECK_FALSE(same(g, exact_b, 1));
  g = tick(rr, dr, xb);
  CHECK((same(g, exact_b, 0) && same(g, exact_b, 1)));
  // θ moved backwards (a new step): the kept columns belong to the old step, so all are redone.
  g = tick(rr, dr, xa);
  CHECK((same(g, exact_a, 0) && same(g, exact_a, 1)));
}

TEST_CASE("VLIP scenario with the exact prediction, and with round-robin sensitivities", "[primer][vlip]") {
  for (int variant = 0; variant < 2; ++variant) {
    vlip_scenario::Config cfg;
    if (variant == 0) cfg.params.table_nodes = 0;         // no zero-dynamics table
    else cfg.params.sensitivity_outputs = 1;              // one sensitivity column per tick
    const auto primed = vlip_scenario::run(true, cfg, false);
    INFO((variant == 0 ? "exact prediction" : "round-robin") << ": primed " << primed.summary.violationFraction()
                                                              << " longest episode " << primed.summary.longest_episode);
    REQUIRE(primed.summary.status == Status::Ok);
    CHECK(primed.summary.violationFraction() <= 0.01);
    CHECK(primed.summary.longest_episode <= 0.050);
    CHECK(primed.summary.steps >= int(cfg.t_end / 0.6));
  }
}

TEST_CASE("VLIP scenario: the zero-dynamics table serves the ticks at a fraction of the exact cost",
          "[primer][vlip][table]") {
  vlip_scenario::Config cfg;
  test::TableUse use;
  cfg.governor_override = use.hook();
  const auto primed = vlip_scenario::run(true, cfg, false);
  REQUIRE(primed.summary.status == Status::Ok);
  CHECK(primed.summary.violationFraction() <= 0.01);
  REQUIRE(use.ticks > 2900);
  INFO("tabulated " << use.tabulated << " of " << use.ticks << " ticks (" << use.tabulated_transition << " of "
                    << use.transition << " during transitions), " << use.evaluationsPerTick() << " evaluations a tick");
  CHECK(use.tabulated >= 0.99 * use.ticks);
  CHECK(use.tabulated_transition >= 0.99 * use.transition);
  CHECK(use.transition >= 0.1 * use.ticks);
  CHECK(use.evaluationsPerTick() < 3.0);  // the exact prediction: (1 + n_out) × horizon_points = 30
}
