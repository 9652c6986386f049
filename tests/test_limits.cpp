// The primer under real limits (docs/primer.md, docs/reliability.md): input bounds and saturation,
// the circular friction cone, the control tick's contract, the contact a pinned-foot walker hides,
// and the governor's parts (the output transient, the taper, the rate bound, the repulsion)
// tested where they live, against closed forms.
#include <catch2/catch.hpp>

#include <random>

#include <cmath>
#include <limits>
#include <memory>

#include "primer/primer.hpp"

using namespace primer;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The VLIP under the primed controller with the paper's constraints and the input limits.
struct Vlip {
  Model m = vlip();
  VlipGait gait = designVlipGait(m, VlipGaitSpec{});
  ControllerGains g = gains(40.0);
  std::unique_ptr<PrimedController> c;

  static ControllerGains gains(double wn) {
    ControllerGains g;
    g.Kp = wn * wn * Eigen::MatrixXd::Identity(2, 2);
    g.Kd = 2 * wn * Eigen::MatrixXd::Identity(2, 2);
    g.control_inputs = {0, 1};
    return g;
  }
  ConstraintStack stack() const {
    ConstraintStack cs(m);
    cs.minCoordinate("pendulum", 5.0 * M_PI / 180, "pendulum angle").frictionCone(0.7).minNormalForce(20.0);
    cs.actuatorLimits().thrustLimits();
    return cs;
  }
  explicit Vlip(PrimerParams p = params()) {
    c = std::make_unique<PrimedController>(
        PrimedController{&m, gait.vc, g, PrimerGovernor(stack(), g, p), ThrusterWindow{}, true, true});
    c->window.thrusters = {2};
    c->window.orbit = OrbitTable::build(m, gait.vc, g, gait.dtheta_plus, Eigen::VectorXd::Zero(m.nu()));
  }
  static PrimerParams params() {
    PrimerParams p;
    p.horizon = 0.12;
    p.horizon_points = 10;
    p.impact_velocity_ratio = 1.0;
    return p;
  }
  Eigen::VectorXd state(double s, const Eigen::VectorXd& sigma = Eigen::VectorXd::Zero(2)) const {
    HzdData ws(m, 2);
    manifoldState(m, gait.vc, ws, gait.vc.theta_plus + s * gait.vc.phaseSpan(), gait.dtheta_plus, sigma);
    Eigen::VectorXd x(2 * m.nq);
    x << ws.zd.q, ws.zd.dq;
    return x;
  }
};

bool inside(const Model& m, const Eigen::VectorXd& u) {
  for (int k = 0; k < m.nu(); ++k)
    if (!(u(k) >= inputLower(m, k) && u(k) <= inputUpper(m, k))) return false;
  return true;
}

}  // namespace

TEST_CASE("Input limits are the URDF's and saturation clamps to them", "[limits][inputs]") {
  // The values the shipped URDF files declare (models/*.urdf): independent of the loader's code.
  const Model five = fiveLinkBiped(), v = vlip();
  for (int k = 0; k < 4; ++k) {
    CHECK(inputLower(five, k) == -150.0);
    CHECK(inputUpper(five, k) == 150.0);
  }
  CHECK(inputLower(five, 4) == -120.0);  // the reversible torso thruster
  CHECK(inputUpper(five, 4) == 120.0);
  CHECK(inputUpper(v, 0) == 400.0);  // leg force
  CHECK(inputLower(v, 1) == -40.0);
  CHECK(inputUpper(v, 2) == 40.0);
  Eigen::VectorXd u(3);
  u << 500.0, -41.0, 12.0;
  CHECK(saturate(v, u) == 2);
  CHECK(u(0) == 400.0);
  CHECK(u(1) == -40.0);
  CHECK(u(2) == 12.0);
  CHECK(saturate(v, u) == 0);
  // A thruster that only pushes saturates at 0 from below.
  Model one_way = v;
  one_way.thrusters[0].reversible = false;
  u << 0.0, -5.0, 0.0;
  CHECK(saturate(one_way, u) == 1);
  CHECK(u(1) == 0.0);
}

TEST_CASE("The circular friction cone: values, gradient, and how much looser the pyramid is", "[limits][cone]") {
  const Model m = vlip();
  ConstraintStack cone(m), pyramid(m);
  cone.frictionCone(0.5);
  pyramid.frictionPyramid(0.5);
  REQUIRE(cone.size() == 1);
  REQUIRE(pyramid.size() == 4);
  const ConstraintLayout& L = cone.layout();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(L.size()), c(1), cp(4);
  Eigen::MatrixXd G(1, L.size());
  // At 45° in the tangent plane with ‖F_t‖ = 1.2 μ F_n: each axis carries 0.85 μ F_n, so the
  // pyramid holds and the cone (the physics) is violated.
  const double fn = 100.0, ft = 1.2 * 0.5 * fn;
  v(L.F(0)) = ft / std::sqrt(2.0);
  v(L.F(1)) = -ft / std::sqrt(2.0);
  v(L.F(2)) = fn;
  cone.evaluate(v, c, &G);
  pyramid.evaluate(v, cp, nullptr);
  CHECK(c(0) == Approx(0.5 * fn - ft));
  CHECK(cp.minCoeff() > 0);
  // Gradient against central differences, away from F_t = 0.
  for (int j : {L.F(0), L.F(1), L.F(2)}) {
    Eigen::VectorXd vp = v, vm = v, a(1), b(1);
    vp(j) += 1e-6;
    vm(j) -= 1e-6;
    cone.evaluate(vp, a, nullptr);
    cone.evaluate(vm, b, nullptr);
    CHECK((a(0) - b(0)) / 2e-6 == Approx(G(0, j)).margin(1e-6));
  }
  // The directional derivative agrees with the gradient.
  Eigen::VectorXd dv = Eigen::VectorXd::Random(L.size());
  Eigen::RowVectorXd scratch(L.size());
  CHECK(cone.derivative(0, v, dv, scratch) == Approx(G.row(0).dot(dv)));
  // At F_t = 0: c = μ F_n with the subgradient μ e_n (finite, no NaN).
  v(L.F(0)) = v(L.F(1)) = 0;
  cone.evaluate(v, c, &G);
  CHECK(c(0) == Approx(0.5 * fn));
  CHECK(G(0, L.F(2)) == 0.5);
  CHECK(G(0, L.F(0)) == 0.0);
  CHECK(G.allFinite());
  // Planar contact: the cone is its two faces.
  const Model five = fiveLinkBiped();
  ConstraintStack planar(five);
  planar.frictionCone(0.3);
  CHECK(planar.size() == 2);
  CHECK(planar[0].name == "friction x +");
}

TEST_CASE("Contact: lift-off and slip of a pinned foot", "[limits][contact]") {
  Eigen::Vector3d F(3.0, 4.0, 10.0);  // ‖F_t‖ = 5
  CHECK(contactStatus(F, 0.5) == Status::Ok);
  CHECK(contactStatus(F, 0.49) == Status::Slip);
  F.z() = -1.0;
  CHECK(contactStatus(F, 10.0) == Status::LiftOff);
  Eigen::Vector2d planar(-2.0, 4.0);
  CHECK(contactStatus(planar, 0.5) == Status::Ok);
  CHECK(contactStatus(planar, 0.4) == Status::Slip);
}

TEST_CASE("Tick contract: wrong sizes and dt <= 0 return InvalidArgument, keep u and σ, never throw", "[limits][tick]") {
  Vlip v;
  PrimedControllerData d(*v.c);
  const Eigen::VectorXd x = v.state(0.3);
  const int nq = v.m.nq;
  Status st = Status::Ok;
  for (int k = 0; k < 20; ++k) st = controlTick(*v.c, d, x.head(nq), x.tail(nq), 1e-3);
  REQUIRE(!isFault(st));
  d.primer.sigma << 0.01, -0.02;  // a state the faults below must not touch
  const Eigen::VectorXd u0 = d.u, s0 = d.primer.sigma;
  const Eigen::VectorXd longer = Eigen::VectorXd::Zero(nq + 1), shorter = Eigen::VectorXd::Zero(nq - 1);
  CHECK_NOTHROW(st = controlTick(*v.c, d, longer, x.tail(nq), 1e-3));
  CHECK(st == Status::InvalidArgument);
  CHECK_NOTHROW(st = controlTick(*v.c, d, x.head(nq), shorter, 1e-3));
  CHECK(st == Status::InvalidArgument);
  for (double dt : {0.0, -1e-3}) {
    INFO("dt = " << dt);
    CHECK(controlTick(*v.c, d, x.head(nq), x.tail(nq), dt) == Status::InvalidArgument);
    CHECK(d.primer.report.status == Status::InvalidArgument);
  }
  CHECK(controlTick(*v.c, d, x.head(nq), x.tail(nq), kNaN) == Status::NonFiniteInput);
  CHECK(d.u == u0);
  CHECK(d.primer.sigma == s0);
  // And the tick goes on normally afterwards.
  CHECK(!isFault(controlTick(*v.c, d, x.head(nq), x.tail(nq), 1e-3)));
  CHECK(d.primer.sigma.allFinite());
  // The contract is the tick's, not the governor's: without the primer dt <= 0 is refused too.
  PrimedController plain = *v.c;
  plain.primer_enabled = false;
  PrimedControllerData dp(plain);
  CHECK(controlTick(plain, dp, x.head(nq), x.tail(nq), 0.0) == Status::InvalidArgument);
  CHECK(dp.u == Eigen::VectorXd::Zero(v.m.nu()));  // no valid tick yet: the input is still zero
}

TEST_CASE("The tick's command is inside the limits, with a count of the clamped inputs", "[limits][tick]") {
  Vlip v;
  PrimedControllerData d(*v.c);
  // A large output error: the linearising law asks for more pitch thrust than the robot has.
  Eigen::VectorXd x = v.state(0.3);
  x(v.m.coordinate("pendulum")) += 0.3;
  const int nq = v.m.nq;
  REQUIRE(!isFault(controlTick(*v.c, d, x.head(nq), x.tail(nq), 1e-3)));
  CHECK(std::abs(d.ctrl.u(1)) > 40.0);  // the demand
  CHECK(inside(v.m, d.u));
  CHECK(d.saturated >= 1);
  CHECK(d.saturated_ticks == 1);
  CHECK(std::abs(d.u(1)) == 40.0);
}

TEST_CASE("Infeasible: u finite and inside the limits, a violation σ cannot move is Unreachable and named",
          "[limits][status]") {
  {
    Vlip v;
    ConstraintStack cs(v.m);
    cs.minCoordinate("pendulum", 0.5).maxCoordinate("pendulum", 0.2);  // no θ satisfies both
    PrimedController c{&v.m, v.gait.vc, v.g, PrimerGovernor(cs, v.g, Vlip::params()), v.c->window, true, true};
    PrimedControllerData d(c);
    const Eigen::VectorXd x = v.state(0.3);
    bool infeasible = false;
    for (int k = 0; k < 800; ++k) {  // σ climbs toward θ ≥ 0.5 until θ ≤ 0.2 pulls back
      const Status st = controlTick(c, d, x.head(v.m.nq), x.tail(v.m.nq), 1e-3);
      REQUIRE(!isFault(st));
      infeasible = infeasible || st == Status::Infeasible;
      CHECK(d.u.allFinite());
      CHECK(inside(v.m, d.u));
    }
    CHECK(infeasible);
  }
  {
    // The yaw thruster is a free input (the window's, off here): no σ changes it, so a bound on it
    // that fails is a violation σ cannot move.
    Vlip v;
    ConstraintStack cs(v.m);
    cs.minNormalForce(20.0).linear("yaw thrust >= 1 N", {{cs.layout().u(2), 1.0}}, -1.0);
    PrimedController c{&v.m, v.gait.vc, v.g, PrimerGovernor(cs, v.g, Vlip::params()), v.c->window, true, false};
    PrimedControllerData d(c);
    const Eigen::VectorXd x = v.state(0.33);
    const Status st = controlTick(c, d, x.head(v.m.nq), x.tail(v.m.nq), 1e-3);
    CHECK(st == Status::Unreachable);
    CHECK(d.primer.report.unreachable == cs.index("yaw thrust >= 1 N"));
    CHECK(d.primer.report.violations >= 1);
    CHECK(std::string(toString(st)).find("cannot move") != std::string::npos);
    CHECK(inside(v.m, d.u));
  }
}

TEST_CASE("Controller validation: mismatched gains, foreign stacks and bad windows are refused at construction",
          "[limits][validate]") {
  Vlip v;
  PrimedController c = *v.c;
  c.gains.Kp *= 2.0;  // the governor's P and σ–ω map were built from the other gains
  CHECK_THROWS_AS(PrimedControllerData(c), InputError);
  CHECK_THROWS_WITH(PrimedControllerData(c), Catch::Matchers::Contains("other gains"));
  PrimedController w = *v.c;
  w.window.thrusters = {0};  // the leg actuator is no thruster
  CHECK_THROWS_AS(PrimedControllerData(w), InputError);
  const Model five = fiveLinkBiped();
  PrimedController f = *v.c;
  f.governor = PrimerGovernor(ConstraintStack(five), v.g);
  CHECK_THROWS_WITH(PrimedControllerData(f), Catch::Matchers::Contains("another model"));
  CHECK_NOTHROW(PrimedControllerData(*v.c));
}

TEST_CASE("The thruster window says what it did", "[limits][window]") {
  Vlip v;
  HzdData ws(v.m, 2);
  Eigen::VectorXd u_free = Eigen::VectorXd::Zero(v.m.nu());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(2);
  WindowState state = WindowState::Acting;
  const double th_in = v.gait.vc.theta_plus + 0.2 * v.gait.vc.phaseSpan();
  const double th_out = v.gait.vc.theta_plus + 0.7 * v.gait.vc.phaseSpan();
  REQUIRE(windowThrust(v.m, v.gait.vc, v.g, v.c->window, ws, th_out, v.gait.dtheta_plus, zero, u_free, &state) ==
          Status::Ok);
  CHECK(state == WindowState::Off);
  REQUIRE(windowThrust(v.m, v.gait.vc, v.g, v.c->window, ws, th_in, v.gait.dtheta_plus, zero, u_free, &state) ==
          Status::Ok);
  CHECK((state == WindowState::Acting || state == WindowState::Saturated));
  // Far from the orbit the yaw thruster saturates.
  REQUIRE(windowThrust(v.m, v.gait.vc, v.g, v.c->window, ws, th_in, 0.2 * v.gait.dtheta_plus, zero, u_free, &state) ==
          Status::Ok);
  CHECK(state == WindowState::Saturated);
  CHECK(std::abs(u_free(2)) == 40.0);
  // A thruster along the leg cannot turn φ: the window says so instead of staying silent.
  Model along = v.m;
  along.thrusters[1].direction = Eigen::Vector3d::UnitZ();
  REQUIRE(windowThrust(along, v.gait.vc, v.g, v.c->window, ws, th_in, v.gait.dtheta_plus, zero, u_free, &state) ==
          Status::Ok);
  CHECK(state == WindowState::CannotAct);
  CHECK(u_free(2) == 0.0);
}

// ---- The explicit reference governor's parts, against closed forms -------------------------

TEST_CASE("Output transient: e^{At} against the critically damped closed form and an eigendecomposition",
          "[limits][transient]") {
  for (double wn : {5.0, 40.0}) {
    const ControllerGains g = Vlip::gains(wn);
    const double h = 0.01;
    const OutputTransient tr(g.Kp, g.Kd, h, 8);
    REQUIRE(tr.phi.size() == 8);
    for (int k = 0; k < 8; ++k) {
      // ë + 2w ė + w² e = 0: e(t) = e^{−wt} ((1 + wt) e0 + t ė0), ė(t) = e^{−wt} (−w² t e0 + (1 − wt) ė0).
      const double t = k * h, x = std::exp(-wn * t);
      const Eigen::MatrixXd& P = tr.phi[std::size_t(k)];
      for (int i = 0; i < 2; ++i) {
        CHECK(P(i, i) == Approx(x * (1 + wn * t)).margin(1e-12));
        CHECK(P(i, 2 + i) == Approx(x * t).margin(1e-12));
        CHECK(P(2 + i, i) == Approx(-x * wn * wn * t).margin(1e-9));
        CHECK(P(2 + i, 2 + i) == Approx(x * (1 - wn * t)).margin(1e-12));
      }
      CHECK(std::abs(P(0, 1)) < 1e-14);  // decoupled outputs
    }
  }
  // Coupled gains: against V e^{Λt} V⁻¹ from the eigendecomposition of A.
  ControllerGains g = Vlip::gains(20.0);
  g.Kp(0, 1) = 90.0;
  g.Kd(1, 0) = -6.0;
  const Eigen::MatrixXd A = errorDynamicsMatrix(g.Kp, g.Kd);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  const OutputTransient tr(g.Kp, g.Kd, 0.02, 4);
  for (int k = 0; k < 4; ++k) {
    const double t = 0.02 * k;
    const Eigen::VectorXcd l = (es.eigenvalues() * t).array().exp();
    const Eigen::MatrixXd ref = (es.eigenvectors() * l.asDiagonal() * es.eigenvectors().inverse()).real();
    CHECK((tr.phi[std::size_t(k)] - ref).norm() < 1e-9 * (1 + ref.norm()));
  }
  // Gains whose output error does not decay are refused.
  ControllerGains bad = Vlip::gains(10.0);
  bad.Kd *= -1.0;
  CHECK_THROWS_WITH(PrimerGovernor(ConstraintStack(vlip()), bad), Catch::Matchers::Contains("not stable"));
}

TEST_CASE("Gain check: the Routh-Hurwitz test agrees with the eigenvalues of A", "[transient][gains]") {
  // Random (coupled, non-symmetric) gains of 1 to 4 outputs, scaled like real ones (ω_n up to
  // 60 rad/s), against the largest real part from Eigen's eigensolver; cases within 1e-6 of the
  // imaginary axis are skipped (either answer is right there).
  std::mt19937 rng(20);
  std::uniform_real_distribution<double> u(-1, 1), w(1, 60);
  int stable = 0, unstable = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + trial % 4;
    const double wn = w(rng);
    Eigen::MatrixXd Kp = wn * wn * Eigen::MatrixXd::Identity(n, n), Kd = 2 * wn * Eigen::MatrixXd::Identity(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        Kp(i, j) += 0.8 * wn * wn * u(rng);
        Kd(i, j) += 1.5 * wn * u(rng);
      }
    const Eigen::MatrixXd A = errorDynamicsMatrix(Kp, Kd);
    const double re = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().real().maxCoeff();
    if (std::abs(re) < 1e-6 * wn) continue;
    INFO("trial " << trial << ", n = " << n << ", max Re λ = " << re);
    CHECK(isHurwitz(A) == (re < 0));
    (re < 0 ? stable : unstable)++;
  }
  CHECK(stable > 100);  // both answers are exercised
  CHECK(unstable > 20);
  // Closed forms: λ² + k_d λ + k_p is stable iff k_p > 0 and k_d > 0.
  for (double kp : {-1.0, 0.0, 1e-3, 400.0})
    for (double kd : {-1.0, 0.0, 1e-3, 40.0}) {
      INFO("kp = " << kp << ", kd = " << kd);
      CHECK(isHurwitz(errorDynamicsMatrix(Eigen::MatrixXd::Constant(1, 1, kp), Eigen::MatrixXd::Constant(1, 1, kd))) ==
            (kp > 0 && kd > 0));
    }
  CHECK_FALSE(isHurwitz(Eigen::MatrixXd::Zero(2, 2)));
  CHECK_FALSE(isHurwitz(Eigen::MatrixXd::Constant(2, 2, std::nan(""))));
}

namespace {
/// A governor with one state constraint θ ≥ lower (Γ_i's one-dimensional case) at a VLIP state on
/// the manifold, with output error e in θ (position) and de (velocity).
struct OneBound {
  Vlip v;
  ConstraintStack cs{v.m};
  std::unique_ptr<PrimerGovernor> gov;
  std::unique_ptr<PrimerData> pd;
  HzdData ctrl{v.m, 2};
  Eigen::VectorXd u_free = Eigen::VectorXd::Zero(v.m.nu());
  double margin = 0;  ///< c at the steady state

  OneBound(double lower_offset, PrimerParams p) {
    const Eigen::VectorXd x = v.state(0.3);
    const double theta = x(v.m.coordinate("pendulum"));
    cs.minCoordinate("pendulum", theta - lower_offset, "pendulum angle");
    margin = lower_offset;
    gov = std::make_unique<PrimerGovernor>(cs, v.g, p);
    pd = std::make_unique<PrimerData>(v.m, v.gait.vc, *gov);
  }
  /// Runs the controller at the manifold state with output error (e, de) on θ and one governor tick.
  Status tick(double e, double de, double dt = 1e-3) {
    Eigen::VectorXd x = v.state(0.3);
    x(v.m.coordinate("pendulum")) += e;
    x(v.m.nq + v.m.coordinate("pendulum")) += de;
    const Eigen::VectorXd omega = gov->deformation.omega_of_sigma * pd->sigma;
    REQUIRE(ioLinearizingControl(v.m, v.gait.vc, v.g, ctrl, x.head(v.m.nq), x.tail(v.m.nq), omega, u_free) ==
            Status::Ok);
    return primerUpdate(v.m, v.gait.vc, v.g, *gov, *pd, ctrl, u_free, dt);
  }
};
}  // namespace

TEST_CASE("Output transient: the predicted state constraint carries the error's closed-form decay",
          "[limits][transient]") {
  PrimerParams p = Vlip::params();
  p.input_aware = false;
  const double wn = 40.0, h = p.horizon / (p.horizon_points - 1);
  for (double de : {0.0, -1.5}) {
    INFO("velocity error " << de);
    const double e = 0.004;  // θ − σ: the output starts above σ, moving down toward the bound at de
    OneBound on(0.02, p);
    on.tick(e, de);
    p.output_transient = false;
    OneBound off(0.02, p);
    off.tick(e, de);
    p.output_transient = true;
    // c = θ − lower with ∂c/∂θ = 1: its transient share is e(t_k) of the closed form (the
    // present point, k = 0, keeps the steady state).
    CHECK(on.pd->T(0, 0) == 0.0);
    for (int k = 0; k < p.horizon_points; ++k) {
      const double t = k * h, x = std::exp(-wn * t);
      if (k > 0) CHECK(on.pd->T(k, 0) == Approx(x * ((1 + wn * t) * e + t * de)).margin(1e-12));
      CHECK(off.pd->T(k, 0) == 0.0);
      CHECK(on.pd->C0(k, 0) == Approx(off.pd->C0(k, 0)).margin(1e-12));  // the same steady state
    }
    const int K = p.horizon_points;
    CHECK(on.pd->cmin(0) == Approx((on.pd->C0.col(0).head(K) + on.pd->T.col(0).head(K)).minCoeff()).margin(1e-12));
    CHECK(off.pd->cmin(0) == Approx(off.pd->C0.col(0).head(K).minCoeff()).margin(1e-12));
    if (de < 0) CHECK(on.pd->cmin(0) < off.pd->cmin(0) - 0.005);  // heading for the bound: seen earlier
  }
}

TEST_CASE("Output transient: the sensitivities are the derivatives of the predicted minima", "[limits][transient]") {
  PrimerParams p = Vlip::params();
  p.input_aware = false;
  // ∂cmin/∂σ by central differences of whole predictions (fresh data each time, the same measured
  // state, so that y − σ moves with σ) against pd.dcds, which adds the transient's share −Φ_kᵀ g
  // to the steady state's.
  const Eigen::Vector2d s0(0.003, 0.0);
  const double y = s0(0) + 0.004, dy = -1.5, eps = 1e-5;
  OneBound at(0.02, p);
  at.pd->sigma = s0;
  at.tick(y, dy);
  for (int j = 0; j < 2; ++j) {
    OneBound a(0.02, p), b(0.02, p);
    a.pd->sigma = s0 + eps * Eigen::Vector2d::Unit(j);
    b.pd->sigma = s0 - eps * Eigen::Vector2d::Unit(j);
    a.tick(y, dy);
    b.tick(y, dy);
    const double fd = (a.pd->cmin(0) - b.pd->cmin(0)) / (2 * eps);
    INFO("column " << j);
    CHECK(at.pd->dcds(0, j) == Approx(fd).margin(2e-3 * (1 + std::abs(fd))));
  }
  // The steady state alone would say σ_θ moves this minimum one for one; near the transient's
  // minimum the output has hardly begun to follow σ.
  p.output_transient = false;
  OneBound off(0.02, p);
  off.pd->sigma = s0;
  off.tick(y, dy);
  CHECK(off.pd->dcds(0, 0) == Approx(1.0).margin(0.1));
  CHECK(at.pd->dcds(0, 0) < off.pd->dcds(0, 0) - 0.1);
}

TEST_CASE("ERG: the rate bound ‖σ̇‖ <= σ̇_max holds per tick, and the taper stops σ at the impact", "[limits][erg]") {
  PrimerParams p = Vlip::params();
  p.input_aware = false;
  // Tapered rate: full until 1 − taper, linear to 0 at s = 1.
  const Vlip v(p);
  const VirtualConstraints& vc = v.gait.vc;
  const auto at = [&](double s) { return taperedRate(vc, p, vc.theta_plus + s * vc.phaseSpan()); };
  CHECK(at(0.5) == p.max_rate);
  CHECK(at(1 - p.impact_taper) == Approx(p.max_rate));
  CHECK(at(1 - p.impact_taper / 2) == Approx(p.max_rate / 2));
  CHECK(at(1.0) == 0.0);
  CHECK(at(1.05) == 0.0);
  // A predicted violation (θ ≥ θ_ss + 0.01) makes the governor recover at the full rate: the per-tick
  // step is exactly σ̇_max dt mid-step, and tapered near the impact.
  OneBound ob(-0.01, p);
  for (double dt : {1e-3, 5e-3}) {
    ob.pd->sigma.setZero();
    ob.pd->sigma_rate.setZero();
    const Eigen::VectorXd before = ob.pd->sigma;
    ob.tick(0.0, 0.0, dt);
    CHECK(ob.pd->report.recovering);
    CHECK((ob.pd->sigma - before).norm() == Approx(p.max_rate * dt));
  }
}

TEST_CASE("ERG: the repulsion points into the admissible side of a near boundary", "[limits][erg]") {
  PrimerParams p = Vlip::params();
  p.input_aware = false;
  // The boundary θ ≥ θ_ss − 0.02 lies within the influence margin ζ = 0.06 of σ = 0.
  OneBound ob(0.02, p);
  ob.tick(0.0, 0.0);
  const int i = 0;
  const Eigen::RowVectorXd grad = ob.pd->dcds.row(i);
  REQUIRE(grad.norm() > 0);
  CHECK(grad(0) > 0);  // raising σ_θ raises θ, so moves away from the bound
  // At σ = 0 the attraction vanishes: ρ is the repulsion alone, along +∂c/∂σ with the ERG's weight.
  const double ct = ob.pd->cmin(i) / grad.norm();
  REQUIRE(ct < p.zeta);
  const Eigen::VectorXd expected = (p.zeta - ct) / (p.zeta - p.delta) * grad.transpose() / grad.norm();
  CHECK((ob.pd->rho - expected).norm() < 1e-12);
  CHECK(ob.pd->sigma(0) > 0);  // σ moved away from the boundary
}

TEST_CASE("Input-aware acceleration: the bound follows the steady-state inputs' margin", "[limits][erg]") {
  PrimerParams p = Vlip::params();
  OneBound ob(0.02, p);
  ob.tick(0.0, 0.0);
  const double A = ob.pd->report.accel_bound;
  REQUIRE(std::isfinite(A));
  REQUIRE(A > 0);
  // Closed form at this state: M = (L_gL_fh)⁻¹, margin_j to the nearer limit of the steady input.
  const Eigen::MatrixXd M = ob.ctrl.io.LgLfh.inverse();
  const ConstraintLayout& L = ob.cs.layout();
  double expected = std::numeric_limits<double>::infinity();
  for (int j = 0; j < 2; ++j) {
    const double u = ob.pd->v0(L.u(j));
    const double margin = std::min(inputUpper(ob.v.m, j) - u, u - inputLower(ob.v.m, j));
    expected = std::min(expected, margin / M.row(j).cwiseAbs().sum());
  }
  CHECK(A == Approx(expected));
  // No rate change beyond A dt from one tick to the next.
  ob.pd->sigma.setZero();
  ob.pd->sigma_rate.setZero();
  OneBound rec(-0.01, p);  // a predicted violation asks for the full rate at once
  rec.tick(0.0, 0.0);
  CHECK(rec.pd->sigma_rate.norm() <= rec.pd->report.accel_bound * 1e-3 * (1 + 1e-12));
}

TEST_CASE("Prediction: it runs on the manifold the controller tracks, through the post-impact transition",
          "[limits][prediction]") {
  Vlip v;
  PrimedController c = *v.c;
  c.window_enabled = false;
  const int nq = v.m.nq;
  // Just after a touchdown the state is off the manifold by (e, ė); the walker starts the
  // transition c(s) from it (beginTransition) and the controller tracks r(s) + c(s) + σ.
  Eigen::VectorXd x = v.state(0.02);
  const int th = v.m.coordinate("pendulum"), L = v.m.coordinate("leg");
  x(th) += 0.03;
  x(nq + L) -= 0.2;
  // The prediction's first point is the steady state of that manifold at the measured phase: its
  // outputs are the controller's reference r + c plus σ (here y = σ, so exactly the state's),
  // on the exact path and on the transition's table alike.
  for (const int nodes : {0, 20}) {
    INFO("table nodes " << nodes);
    c.governor.params.table_nodes = nodes;
    PrimedControllerData d(c);
    beginTransition(c.vc, d.ctrl, x.head(nq), x.tail(nq), d.primer.sigma, 0.2);
    REQUIRE(!isFault(controlTick(c, d, x.head(nq), x.tail(nq), 1e-3)));
    CHECK(d.primer.report.tabulated == (nodes > 0));
    const Eigen::VectorXd& v0 = d.primer.v0;
    CHECK(v0(th) == Approx(x(th)).margin(1e-9));
    CHECK(v0(L) == Approx(x(L)).margin(1e-9));
  }
}

TEST_CASE("Prediction: with the impact's velocity ratio it continues into the next step", "[limits][prediction]") {
  Vlip v;
  const VirtualConstraints& vc = v.gait.vc;
  ConstraintStack cs(v.m);
  // c = ±(φ − φ_0) grows along the step: its smallest value is where φ is closest to the step's
  // start, i.e. right after the impact when the prediction goes through it.
  const double phi0 = vc.theta_plus - 0.1 * vc.phaseSpan();
  if (vc.phaseSpan() > 0) cs.minCoordinate("heading", phi0, "heading");
  else cs.maxCoordinate("heading", phi0, "heading");
  PrimerParams p = Vlip::params();
  const PrimerGovernor gov(cs, v.g, p);
  PrimerData pd(v.m, vc, gov);
  HzdData ctrl(v.m, 2);
  const Eigen::VectorXd x = v.state(0.97), u_free = Eigen::VectorXd::Zero(v.m.nu());
  REQUIRE(ioLinearizingControl(v.m, vc, v.g, ctrl, x.head(v.m.nq), x.tail(v.m.nq), Eigen::VectorXd::Zero(2), u_free) ==
          Status::Ok);
  REQUIRE(!isFault(primerUpdate(v.m, vc, v.g, gov, pd, ctrl, u_free, 1e-3)));
  CHECK(pd.kmin[0] > 0);  // the minimum lies after the impact
  CHECK(pd.cmin(0) < pd.c0(0));
}

TEST_CASE("Contact relief: the torso thruster keeps the five-link's friction demand inside the cone",
          "[limits][relief]") {
  const Model m = fiveLinkBiped();
  const Gait gait = loadGait(modelPath("five_link_gait.txt"), m);
  ConstraintStack cs(m);
  cs.frictionCone(0.3).actuatorLimits().thrustLimits();
  const int torso = int(m.actuators.size());
  PrimedController c{&m, gait.vc, gait.gains, PrimerGovernor(cs, gait.gains), ThrusterWindow{}, false, false};
  // Late in the step the gait asks for |F_x| / F_n up to 0.5 (models/five_link_gait.txt: designed
  // for good ground), far above μ = 0.3.
  const OrbitTable orbit = OrbitTable::build(m, gait.vc, gait.gains, gait.dtheta_plus, Eigen::VectorXd::Zero(m.nu()));
  double thd, slope;
  const double th = gait.vc.theta_plus + 0.97 * gait.vc.phaseSpan();
  orbit.at(th, thd, slope);
  const Eigen::VectorXd x = stateOnManifold(m, gait.vc, th, thd);
  const Eigen::VectorXd q = x.head(m.nq), dq = x.tail(m.nq);
  Data<double> dd(m);
  const auto ratio = [&](const Eigen::VectorXd& u) {  // |F_x| / F_n from the stance dynamics themselves
    REQUIRE(stanceDynamics(m, dd, q, dq) == Status::Ok);
    const Eigen::VectorXd F = dd.F0 + dd.Lambda * u;
    return std::abs(F(0)) / F(1);
  };
  PrimedControllerData off(c);
  REQUIRE(controlTick(c, off, q, dq, 1e-3) == Status::Ok);
  REQUIRE(ratio(off.u) > 0.3);  // without relief the foot would slip
  c.relief.thrusters = {torso};
  PrimedControllerData on(c);
  REQUIRE(controlTick(c, on, q, dq, 1e-3) == Status::Ok);
  CHECK(on.relief == ReliefState::Acting);
  CHECK(std::abs(on.u(torso)) > 0);
  CHECK(ratio(on.u) <= (1 - c.relief.friction_margin) * 0.3 + 1e-9);
  CHECK(inside(m, on.u));
  // The joint inputs are the linearising law's for that thrust (the outputs' accelerations are
  // unchanged): ÿ from the stance dynamics with and without relief agree.
  const auto outputAccel = [&](const Eigen::VectorXd& u) {
    const Eigen::VectorXd qdd = dd.qdd0 + dd.qdd_u * u;
    Eigen::VectorXd a(gait.vc.size());
    for (int i = 0; i < gait.vc.size(); ++i) a(i) = off.ctrl.outputs.Jy.row(i).dot(qdd);
    return a;
  };
  CHECK((outputAccel(on.u) - outputAccel(off.u)).norm() < 1e-8 * (1 + outputAccel(off.u).norm()));
}
