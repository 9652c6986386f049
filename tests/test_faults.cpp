// Numerical faults (docs/reliability.md): every NaN/Inf in a state, input or parameter, every
// singularity and every infeasibility comes back as a clear error or Status, never as NaN, and
// the controller's output after a fault is predictable (the last valid input, a bounded σ).
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <utility>
#include <vector>
#include <limits>
#include <memory>
#include <string>

#include "primer/hzd/gait.hpp"
#include "primer/hzd/vlip_gait.hpp"
#include "primer/hzd/closed_loop.hpp"
#include "primer/control/primed_controller.hpp"
#include "primer/hzd/transversality.hpp"
#include "primer/primer.hpp"
#include "primer/integrate/hybrid_simulator.hpp"
#include "hzd_fixtures.hpp"

using namespace primer;
using Catch::Matchers::Contains;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

/// The VLIP under the primed controller, built as in include/primer/sim/vlip_scenario.hpp: LIP target gait,
/// the paper's constraints (pendulum ≥ 5°, friction cone μ = 0.7, F_n ≥ 20 N), thruster window.
struct VlipSetup {
  Model m = vlip();
  VlipGait gait = designVlipGait(m, VlipGaitSpec{});
  ControllerGains g = gains();
  std::unique_ptr<PrimedController> c;

  static ControllerGains gains() {
    ControllerGains g;
    g.Kp = 1600.0 * Eigen::MatrixXd::Identity(2, 2);
    g.Kd = 80.0 * Eigen::MatrixXd::Identity(2, 2);
    g.control_inputs = {0, 1};
    return g;
  }
  ConstraintStack paper() const {
    ConstraintStack cs(m);
    cs.minCoordinate("pendulum", 5.0 * M_PI / 180, "pendulum angle").frictionCone(0.7).minNormalForce(20.0);
    return cs;
  }
  explicit VlipSetup(ConstraintStack* cs = nullptr) {
    PrimerParams p;
    p.horizon = 0.12;
    p.horizon_points = 10;
    p.impact_velocity_ratio = 1.0;
    c = std::make_unique<PrimedController>(
        PrimedController{&m, gait.vc, g, PrimerGovernor(cs ? *cs : paper(), g, p), ThrusterWindow{}, true, true});
    c->window.thrusters = {2};
    c->window.orbit = OrbitTable::build(m, gait.vc, g, gait.dtheta_plus, Eigen::VectorXd::Zero(m.nu()));
  }
  /// A state on the target manifold at phase s (inside the thruster window for s in [0.05, 0.4]).
  Eigen::VectorXd state(double s) const {
    HzdData ws(m, 2);
    manifoldState(m, gait.vc, ws, gait.vc.theta_plus + s * gait.vc.phaseSpan(), gait.dtheta_plus, Eigen::VectorXd::Zero(2));
    Eigen::VectorXd x(2 * m.nq);
    x << ws.zd.q, ws.zd.dq;
    return x;
  }
};

/// Shipped three-link gait on its model.
struct ThreeLink {
  Model m = threeLinkBiped();
  Gait gait = loadGait(modelPath("three_link_gait.txt"), m);
};

bool sameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!(a(i) == b(i))) return false;
  return true;
}

}  // namespace

TEST_CASE("Faults: NaN or Inf in the state, dt or the primer state gives NonFiniteInput, the input stays the last valid one",
          "[faults][nan]") {
  VlipSetup v;
  PrimedControllerData d(*v.c);
  const Eigen::VectorXd x = v.state(0.2);
  const int nq = v.m.nq;
  const Eigen::VectorXd q = x.head(nq), dq = x.tail(nq);
  const Status ok = controlTick(*v.c, d, q, dq, 1e-3);
  REQUIRE((ok == Status::Ok || ok == Status::Infeasible));
  const Eigen::VectorXd u_good = d.ctrl.u, sigma_good = d.primer.sigma;
  REQUIRE(u_good.allFinite());
  for (double bad : {kNaN, kInf, -kInf}) {
    for (int i = 0; i < nq; ++i) {
      INFO("coordinate " << i << " = " << bad);
      Eigen::VectorXd qb = q, dqb = dq;
      qb(i) = bad;
      CHECK(controlTick(*v.c, d, qb, dq, 1e-3) == Status::NonFiniteInput);
      dqb(i) = bad;
      CHECK(controlTick(*v.c, d, q, dqb, 1e-3) == Status::NonFiniteInput);
      CHECK(sameBits(d.ctrl.u, u_good));
      CHECK(sameBits(d.primer.sigma, sigma_good));
    }
    CHECK(controlTick(*v.c, d, q, dq, bad) == Status::NonFiniteInput);
    // A corrupted primer state σ (or ω): reported, never turned into an input.
    PrimedControllerData e(*v.c);
    e.ctrl.u = u_good;
    e.primer.sigma(1) = bad;
    CHECK(controlTick(*v.c, e, q, dq, 1e-3) == Status::NonFiniteInput);
    CHECK(sameBits(e.ctrl.u, u_good));
    // The building blocks report it too.
    HzdData ws(v.m, 2);
    Eigen::VectorXd omega = Eigen::VectorXd::Zero(2), u_free = Eigen::VectorXd::Zero(v.m.nu());
    omega(0) = bad;
    CHECK(ioLinearizingControl(v.m, v.gait.vc, v.g, ws, q, dq, omega, u_free) == Status::NonFiniteInput);
    omega(0) = 0;
    u_free(2) = bad;
    CHECK(ioLinearizingControl(v.m, v.gait.vc, v.g, ws, q, dq, omega, u_free) == Status::NonFiniteInput);
    ManifoldPoint p;
    CHECK(restrictionDynamics(v.m, v.gait.vc, v.g, ws, v.gait.vc.theta_plus, 1.0, omega, u_free, p) ==
          Status::NonFiniteInput);
    u_free(2) = 0;
    CHECK(restrictionDynamics(v.m, v.gait.vc, v.g, ws, bad, 1.0, omega, u_free, p) == Status::NonFiniteInput);
    CHECK(restrictionDynamics(v.m, v.gait.vc, v.g, ws, v.gait.vc.theta_plus, bad, omega, u_free, p) ==
          Status::NonFiniteInput);
    CHECK(stanceDynamics(v.m, ws.model, q, dq * bad) == Status::NonFiniteInput);
    CHECK(stanceAcceleration(v.m, ws.model, q, dq, Eigen::VectorXd::Constant(v.m.nu(), bad)) ==
          Status::NonFiniteInput);
    CHECK(stanceAcceleration(v.m, ws.model, q, dq * bad, Eigen::VectorXd::Zero(v.m.nu())) == Status::NonFiniteInput);
  }
  // After the faults, the same state gives the same input again.
  PrimedControllerData fresh(*v.c);
  REQUIRE(controlTick(*v.c, fresh, q, dq, 1e-3) == ok);
  CHECK(sameBits(fresh.ctrl.u, u_good));
}

TEST_CASE("Faults: a NaN gain or gait coefficient gives NonFiniteInput, not a singularity", "[faults][nan]") {
  VlipSetup v;
  const Eigen::VectorXd x = v.state(0.2);
  const int nq = v.m.nq;
  const Eigen::VectorXd q = x.head(nq), dq = x.tail(nq);
  for (double bad : {kNaN, kInf}) {
    INFO("bad = " << bad);
    {  // a gain: refused when the data is built; set afterwards, the tick reports it
      PrimedController c = *v.c;
      c.gains.Kd(1, 1) = bad;
      CHECK_THROWS_AS(PrimedControllerData(c), InputError);
      c = *v.c;
      PrimedControllerData d(c);
      c.gains.Kd(1, 1) = bad;
      CHECK(controlTick(c, d, q, dq, 1e-3) == Status::NonFiniteInput);
      CHECK(d.ctrl.u.allFinite());
      ControllerGains g = v.g;
      g.Kp(0, 0) = bad;
      CHECK_THROWS_AS(PrimerGovernor(v.paper(), g), InputError);
    }
    {  // a Bezier coefficient of the gait (in and outside the thruster window)
      PrimedController c = *v.c;
      c.vc.bezier_coeffs(0, 3) = bad;
      CHECK_THROWS_AS(PrimedControllerData(c), ModelError);
      c = *v.c;
      PrimedControllerData d(c);
      c.vc.bezier_coeffs(0, 3) = bad;
      CHECK(controlTick(c, d, q, dq, 1e-3) == Status::NonFiniteInput);
      const Eigen::VectorXd y = v.state(0.6);
      CHECK(controlTick(c, d, y.head(nq), y.tail(nq), 1e-3) == Status::NonFiniteInput);
      CHECK(d.ctrl.u.allFinite());
      CHECK_THROWS_AS(c.vc.validate(v.m), ModelError);
    }
    {  // the phase boundaries
      VirtualConstraints vc = v.gait.vc;
      vc.theta_minus = bad;
      HzdData ws(v.m, 2);
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(2), uf = Eigen::VectorXd::Zero(v.m.nu());
      CHECK(ioLinearizingControl(v.m, vc, v.g, ws, q, dq, zero, uf) == Status::NonFiniteInput);
      ManifoldPoint p;
      CHECK(restrictionDynamics(v.m, vc, v.g, ws, v.gait.vc.theta_plus, 1.0, zero, uf, p) == Status::NonFiniteInput);
    }
  }
  // A gait file with a non-finite coefficient never loads.
  ThreeLink t;
  const std::string text = "model: three_link_biped.urdf\noutputs: left_hip right_hip\nphase: stance_pitch 1\n"
                           "theta_plus: -0.2\ntheta_minus: 0.2\ndegree: 1\nalpha left_hip: 0 nan\n"
                           "alpha right_hip: 0 1\nkp: 400\nkd: 40\ncontrol_inputs: left_hip right_hip\n"
                           "swap: left_hip right_hip\nswing_link: right_leg\nswing_point: 0 0 -1\ndtheta_plus: 1\n";
  REQUIRE_THROWS_AS(parseGait(text, t.m, "nan_gait.txt"), ModelError);
  CHECK_THROWS_WITH(parseGait(text, t.m, "nan_gait.txt"), Contains("nan_gait.txt") && Contains("alpha left_hip"));
}

TEST_CASE("Faults: a NaN model parameter is refused by the loader and the constraint stack, reported by the hot path",
          "[faults][nan]") {
  VlipSetup v;
  // The URDF loader refuses non-finite numbers, naming the file and the element.
  std::string urdf = "<robot name='r'><link name='shin'><inertial><mass value='nan'/></inertial></link></robot>";
  StanceOptions o;
  o.contact_link = "shin";
  CHECK_THROWS_WITH(loadModelFromString(urdf, o, "nan.urdf"), Contains("nan.urdf") && Contains("mass"));
  o.gravity.z() = kNaN;
  CHECK_THROWS_WITH(loadModelFromString("<robot name='r'><link name='shin'/></robot>", o, "g.urdf"),
                    Contains("g.urdf") && Contains("gravity"));
  // A thruster limit corrupted after loading: the constraint stack refuses it (naming the thruster),
  // the thruster window reports it.
  Model bad = v.m;
  bad.thrusters[1].max_thrust = kNaN;  // u index 2: the window's yaw thruster
  CHECK_THROWS_WITH(ConstraintStack(bad).thrustLimits(), Contains(bad.thrusters[1].name) && Contains("not finite"));
  HzdData ws(bad, 2);
  Eigen::VectorXd u_free = Eigen::VectorXd::Zero(bad.nu());
  const double th = v.gait.vc.theta_plus + 0.2 * v.gait.vc.phaseSpan();
  CHECK(windowThrust(bad, v.gait.vc, v.g, v.c->window, ws, th, v.gait.dtheta_plus, Eigen::VectorXd::Zero(2), u_free) ==
        Status::NonFiniteInput);
  CHECK(u_free.allFinite());
  // A corrupted mass: the dynamics report NonFiniteInput (not a singular mass matrix, not NaN).
  Model heavy = v.m;
  heavy.bodies.back().mass = kNaN;
  const Eigen::VectorXd x = v.state(0.6);
  Data<double> d(heavy);
  CHECK(stanceDynamics(heavy, d, x.head(heavy.nq), x.tail(heavy.nq)) == Status::NonFiniteInput);
  HzdData hz(heavy, 2);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(2), uf = Eigen::VectorXd::Zero(heavy.nu());
  CHECK(ioLinearizingControl(heavy, v.gait.vc, v.g, hz, x.head(heavy.nq), x.tail(heavy.nq), zero, uf) ==
        Status::NonFiniteInput);
  ManifoldPoint p;
  CHECK(restrictionDynamics(heavy, v.gait.vc, v.g, hz, th, 1.0, zero, uf, p) == Status::NonFiniteInput);
}

TEST_CASE("Faults: a NaN friction coefficient, bound or custom constraint is refused or reported, never ignored",
          "[faults][nan]") {
  VlipSetup v;
  ConstraintStack cs = v.paper();
  CHECK_THROWS_WITH(ConstraintStack(v.m).minNormalForce(kNaN), Contains("normal force"));
  CHECK_THROWS_AS(ConstraintStack(v.m).frictionCone(kNaN), InputError);
  CHECK_THROWS_AS(ConstraintStack(v.m).frictionCone(-0.1), InputError);
  CHECK(cs.defaults().friction == 0.7);
  {
    // Run-time values the tick cannot use: reported, u and σ keep the last valid tick's.
    VlipSetup w(&cs);
    PrimedControllerData d(*w.c);
    const Eigen::VectorXd x = w.state(0.6);
    const auto tick = [&] { return controlTick(*w.c, d, x.head(w.m.nq), x.tail(w.m.nq), 1e-3); };
    REQUIRE_FALSE(isFault(tick()));
    const Eigen::VectorXd u_good = d.u, sigma_good = d.primer.sigma;
    const ConstraintValues good = d.primer.constraint_values;
    const int bound = cs.index("pendulum angle");
    const std::vector<std::pair<std::function<void(ConstraintValues&)>, Status>> bad = {
        {[](ConstraintValues& c) { c.friction = kNaN; }, Status::NonFiniteInput},
        {[](ConstraintValues& c) { c.friction = -0.1; }, Status::InvalidArgument},
        {[bound](ConstraintValues& c) { c.offset(bound) = kInf; }, Status::NonFiniteInput},
        {[](ConstraintValues& c) { c.offset.resize(2); }, Status::InvalidArgument},
    };
    for (const auto& [spoil, expected] : bad) {
      d.primer.constraint_values = good;
      spoil(d.primer.constraint_values);
      CHECK(tick() == expected);
      CHECK(d.primer.report.status == expected);
      CHECK(sameBits(d.u, u_good));
      CHECK(sameBits(d.primer.sigma, sigma_good));
    }
    d.primer.constraint_values = good;
    CHECK_FALSE(isFault(tick()));
  }
  // A custom constraint that returns NaN: the governor reports NonFiniteInput with the phase.
  ConstraintStack custom = v.paper();
  custom.add("broken sensor", [](const Eigen::VectorXd&, GradientRef grad) {
    grad.setZero();
    return std::numeric_limits<double>::quiet_NaN();
  });
  VlipSetup w(&custom);
  PrimedControllerData d(*w.c);
  const Eigen::VectorXd x = w.state(0.6);
  CHECK(controlTick(*w.c, d, x.head(w.m.nq), x.tail(w.m.nq), 1e-3) == Status::NonFiniteInput);
  CHECK(d.primer.report.status == Status::NonFiniteInput);
  CHECK(d.primer.report.phase_at_fault == Approx(w.gait.vc.phase.dot(x.head(w.m.nq))));
  CHECK(d.primer.sigma.allFinite());
  CHECK(d.ctrl.u.allFinite());
}

TEST_CASE("Faults: dependent outputs or inputs give SingularDecoupling and keep the last input", "[faults][singular]") {
  ThreeLink t;
  const Model& m = t.m;
  const VirtualConstraints& vc = t.gait.vc;
  const Eigen::VectorXd x = stateOnManifold(m, vc, vc.theta_plus + 0.4 * vc.phaseSpan(), t.gait.dtheta_plus);
  const Eigen::VectorXd q = x.head(m.nq), dq = x.tail(m.nq);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(vc.size()), uf = Eigen::VectorXd::Zero(m.nu());
  HzdData ws(m, vc.size());
  REQUIRE(ioLinearizingControl(m, vc, t.gait.gains, ws, q, dq, zero, uf) == Status::Ok);
  const Eigen::VectorXd u_good = ws.u;
  // Two outputs on the same coordinate with the same reference: rows of ∂h/∂q are equal.
  VirtualConstraints dup = vc;
  dup.outputs = {vc.outputs[0], vc.outputs[0]};
  dup.bezier_coeffs.row(1) = dup.bezier_coeffs.row(0);
  CHECK(ioLinearizingControl(m, dup, t.gait.gains, ws, q, dq, zero, uf) == Status::SingularDecoupling);
  CHECK(sameBits(ws.u, u_good));
  // Two outputs driven by the same input: columns of L_gL_fh are equal.
  ControllerGains same = t.gait.gains;
  same.control_inputs = {0, 0};
  CHECK(ioLinearizingControl(m, vc, same, ws, q, dq, zero, uf) == Status::SingularDecoupling);
  CHECK(sameBits(ws.u, u_good));
  // The transversality scan reports it too.
  CHECK(transversalityAlongGait(m, vc, same, 10).status == Status::SingularDecoupling);
}

TEST_CASE("Faults: L_gL_fh loses rank exactly where α vanishes (scaled phase, Section 3)", "[faults][singular]") {
  // With one degree of underactuation and full-rank control columns, L_gL_fh x = 0 needs
  // D_pp ν ∈ range(B_c), i.e. α = B* D ν = 0: the decoupling matrix is singular where eq 5 (eq:transversality)
  // fails.
  ThreeLink t;
  const Model& m = t.m;
  const ControllerGains& g = t.gait.gains;
  const test::ScaledPhase sp = test::scaledPhase(m, t.gait.vc, g, 0.5);
  HzdData ws(m, 2);
  ws.zd.q.setZero();
  manifoldState(m, sp.vc, ws, sp.theta0, 1.0, Eigen::VectorXd::Zero(2));
  REQUIRE((ws.zd.q - sp.q0).norm() < 1e-12);
  const Eigen::VectorXd q = ws.zd.q, dq = ws.zd.dq, zero = Eigen::VectorXd::Zero(2), uf = Eigen::VectorXd::Zero(m.nu());
  HzdData c(m, 2);
  CHECK(ioLinearizingControl(m, sp.vc, g, c, q, dq, zero, uf) == Status::SingularDecoupling);
  CHECK(c.io.LgLfh_lu.rcond() < g.min_rcond);
  CHECK(c.u.allFinite());
  // Away from that point the same constraints are regular.
  manifoldState(m, sp.vc, ws, sp.vc.theta_plus + 0.1 * sp.vc.phaseSpan(), 1.0, zero);
  const Eigen::VectorXd q1 = ws.zd.q, dq1 = ws.zd.dq;
  CHECK(ioLinearizingControl(m, sp.vc, g, c, q1, dq1, zero, uf) == Status::Ok);
  // The scan along the gait finds both failures at s = 0.5.
  const TransversalityReport rep = transversalityAlongGait(m, sp.vc, g, 100);
  CHECK(rep.status != Status::Ok);
  CHECK(rep.s_min_alpha == Approx(0.5));
  CHECK(rep.s_min_rcond == Approx(0.5));
  CHECK(rep.alpha_changes_sign);
}

TEST_CASE("Faults: a vanishing α is reported by the governor with the phase where it happens", "[faults][transversality]") {
  ThreeLink t;
  const Model& m = t.m;
  const ControllerGains& g = t.gait.gains;
  const double s0 = 0.3;  // θ0 ≠ 0 (at s0 = 0.5 the symmetric gait has θ0 = 0, the report's default)
  const test::ScaledPhase sp = test::scaledPhase(m, t.gait.vc, g, s0);
  REQUIRE(std::abs(sp.theta0) > 0.05);
  ConstraintStack cs(m);
  cs.minNormalForce(0.0).frictionCone(1.0);
  const PrimerGovernor gov(cs, g);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(2), uf = Eigen::VectorXd::Zero(m.nu());

  SECTION("at the singular point itself") {
    PrimerData pd(m, sp.vc, gov);
    HzdData ctrl(m, 2);
    ctrl.zd.q.setZero();
    manifoldState(m, sp.vc, ctrl, sp.theta0, 1.0, zero);
    const Eigen::VectorXd q = ctrl.zd.q, dq = ctrl.zd.dq;
    evaluateOutputs(sp.vc, ctrl, q, dq);
    CHECK(primerUpdate(m, sp.vc, g, gov, pd, ctrl, uf, 1e-3) == Status::LostTransversality);
    CHECK(pd.report.status == Status::LostTransversality);
    CHECK(pd.report.phase_at_fault == sp.theta0);
    CHECK(pd.sigma.allFinite());
  }
  SECTION("ahead, within the prediction horizon: the governor warns before the controller fails") {
    // Approach s0 from either side, moving toward it. For this gait the zero of α attracts the
    // zero dynamics from both sides (θ̈ points toward θ0, ~140 rad/s² at 0.004 rad), so the
    // internal state really reaches it; the controller is still regular at the start
    // (|α| ≈ 0.3 against ≈ 24 on the gait) and the prediction steps over α = 0.
    int reported = 0;
    for (double side : {-1.0, 1.0}) {
      const double th = sp.theta0 + side * 0.01 * std::abs(sp.vc.phaseSpan());
      const double thd = -side * 0.5;
      HzdData ctrl(m, 2), ws(m, 2);
      ws.zd.q.setZero();
      manifoldState(m, sp.vc, ws, th, thd, zero);
      const Eigen::VectorXd q = ws.zd.q, dq = ws.zd.dq;
      REQUIRE(ioLinearizingControl(m, sp.vc, g, ctrl, q, dq, zero, uf) == Status::Ok);
      PrimerData pd(m, sp.vc, gov);
      const Status st = primerUpdate(m, sp.vc, g, gov, pd, ctrl, uf, 1e-3);
      INFO("side " << side << ": " << toString(st) << ", phase at fault " << pd.report.phase_at_fault
                   << ", θ0 = " << sp.theta0);
      CHECK(pd.sigma.allFinite());
      if (st == Status::LostTransversality) {
        ++reported;
        // Located where α vanishes (regula falsi on α(θ)), not just between two horizon points.
        CHECK(pd.report.phase_at_fault == Approx(sp.theta0).margin(1e-9));
      }
    }
    CHECK(reported == 2);
  }
}

TEST_CASE("Faults: where the governor cannot predict but the law can act, the tick holds σ and returns Held",
          "[faults][transversality]") {
  // The three-link biped on a scaled phase whose α vanishes at θ0, 0.01 of the span away and
  // moving toward it (the previous test's state): the governor's prediction steps over α = 0
  // (LostTransversality), while the IO-linearising law at the measured state is regular. The
  // tick does not give up: σ stays, u is the law's demand at that σ (finite, inside the limits),
  // the report names the cause and where, and the count goes up; once the state is transversal
  // again the tick is Ok.
  ThreeLink t;
  const Model& m = t.m;
  const ControllerGains& g = t.gait.gains;
  const test::ScaledPhase sp = test::scaledPhase(m, t.gait.vc, g, 0.3);
  ConstraintStack cs(m);
  cs.minNormalForce(0.0).frictionCone(1.0);
  PrimedController c{&m, sp.vc, g, PrimerGovernor(cs, g), ThrusterWindow{}, true, false};
  PrimedControllerData d(c);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(2);
  HzdData ws(m, 2), law(m, 2);
  ws.zd.q.setZero();
  manifoldState(m, sp.vc, ws, sp.theta0 - 0.01 * std::abs(sp.vc.phaseSpan()), 0.5, zero);
  const Eigen::VectorXd q = ws.zd.q, dq = ws.zd.dq;
  d.primer.sigma << 0.01, -0.02;
  const Eigen::VectorXd sigma = d.primer.sigma;
  const Status st = controlTick(c, d, q, dq, 1e-3);
  INFO(toString(st) << "; governor: " << toString(d.primer.report.status));
  REQUIRE(st == Status::Held);
  CHECK_FALSE(isFault(st));
  CHECK(d.primer.report.status == Status::LostTransversality);
  // Where α vanishes on the manifold deformed by σ: ahead of θ, near the undeformed zero θ0.
  const double th = sp.vc.phase.dot(q), dir = sp.vc.phaseSpan() > 0 ? 1.0 : -1.0;
  CHECK(dir * (d.primer.report.phase_at_fault - th) > 0);
  CHECK(std::abs(d.primer.report.phase_at_fault - sp.theta0) < 0.01 * std::abs(sp.vc.phaseSpan()));
  CHECK(sameBits(d.primer.sigma, sigma));
  CHECK(d.held_ticks == 1);
  // u: the law's demand at the held σ (ω = the deformation's map of σ), saturated.
  const Eigen::VectorXd omega = c.governor.deformation.omega_of_sigma * sigma;
  REQUIRE(ioLinearizingControl(m, sp.vc, g, law, q, dq, omega, Eigen::VectorXd::Zero(m.nu())) == Status::Ok);
  Eigen::VectorXd u = law.u;
  saturate(m, u);
  CHECK((d.u - u).cwiseAbs().maxCoeff() < 1e-12 * (1 + u.cwiseAbs().maxCoeff()));
  CHECK(d.u.allFinite());
  // Past the singular point, the rest of the step transversal: not held again, the count kept.
  manifoldState(m, sp.vc, ws, sp.vc.theta_plus + 0.7 * sp.vc.phaseSpan(), 1.0, zero);
  const Eigen::VectorXd q2 = ws.zd.q, dq2 = ws.zd.dq;
  CHECK_FALSE(isFault(controlTick(c, d, q2, dq2, 1e-3)));
  CHECK(d.status != Status::Held);
  CHECK(d.held_ticks == 1);
}

TEST_CASE("Faults: a controller fault at the measured state is this tick's PrimerReport, with its phase",
          "[faults][transversality]") {
  // The three-link biped on a scaled phase at its singular point: controlTick's controller
  // fails (SingularDecoupling, since det L_gL_fh = 0 where α = 0); the report names it at θ0
  // instead of keeping the previous tick's report.
  ThreeLink t;
  const Model& m = t.m;
  const ControllerGains& g = t.gait.gains;
  const test::ScaledPhase sp = test::scaledPhase(m, t.gait.vc, g, 0.3);
  REQUIRE(std::abs(sp.theta0) > 0.05);
  ConstraintStack cs(m);
  cs.minNormalForce(0.0);
  // Primer off: its prediction would see the zero of α ahead and report LostTransversality first
  // (the previous test); here the controller itself meets the singular point.
  PrimedController c{&m, sp.vc, g, PrimerGovernor(cs, g), ThrusterWindow{}, false, false};
  PrimedControllerData d(c);
  HzdData ws(m, 2);
  ws.zd.q.setZero();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(2);
  manifoldState(m, sp.vc, ws, sp.vc.theta_plus + 0.1 * sp.vc.phaseSpan(), 1.0, zero);
  Eigen::VectorXd q = ws.zd.q, dq = ws.zd.dq;
  REQUIRE(controlTick(c, d, q, dq, 1e-3) == Status::Ok);
  const Eigen::VectorXd u_good = d.ctrl.u;
  manifoldState(m, sp.vc, ws, sp.theta0, 1.0, zero);
  q = ws.zd.q;
  dq = ws.zd.dq;
  CHECK(controlTick(c, d, q, dq, 1e-3) == Status::SingularDecoupling);
  CHECK(d.primer.report.status == Status::SingularDecoupling);
  CHECK(d.primer.report.phase_at_fault == Approx(sp.theta0).margin(1e-12));
  CHECK(sameBits(d.ctrl.u, u_good));
}

TEST_CASE("Faults: an infeasible constraint stack is reported through controlTick, σ and the input stay bounded",
          "[faults][infeasible]") {
  VlipSetup base;
  ConstraintStack cs(base.m);
  cs.minCoordinate("pendulum", 0.5).maxCoordinate("pendulum", 0.2);  // θ ≥ 0.5 and θ ≤ 0.2
  VlipSetup v(&cs);
  PrimedControllerData d(*v.c);
  const Eigen::VectorXd x = v.state(0.6);
  int infeasible = 0;
  for (int k = 0; k < 1500; ++k) {
    const Status st = controlTick(*v.c, d, x.head(v.m.nq), x.tail(v.m.nq), 1e-3);
    REQUIRE((st == Status::Ok || st == Status::Infeasible));
    infeasible += st == Status::Infeasible;
    REQUIRE(d.primer.sigma.allFinite());
    REQUIRE(d.ctrl.u.allFinite());
    REQUIRE(d.primer.sigma.cwiseAbs().maxCoeff() <= v.c->governor.params.max_offset);
  }
  CHECK(infeasible > 0);
}

namespace {
/// Pinned stance of a planar biped under the IO-linearising controller, no impacts.
struct PinnedLoop {
  const Model& m;
  const VirtualConstraints& vc;
  ControllerGains g;
  HzdData ws;
  Eigen::VectorXd zero, uf;
  Status st = Status::Ok;
  PinnedLoop(const Model& mm, const VirtualConstraints& v, const ControllerGains& gg)
      : m(mm), vc(v), g(gg), ws(mm, v.size()), zero(Eigen::VectorXd::Zero(v.size())), uf(Eigen::VectorXd::Zero(mm.nu())) {}
  void flow(double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
    const Status s = ioLinearizingControl(m, vc, g, ws, x.head(m.nq), x.tail(m.nq), zero, uf);
    if (s != Status::Ok) st = s;
    dx << x.tail(m.nq), ws.model.qdd0 + ws.model.qdd_u * ws.u;
  }
  double guard(double, const Eigen::VectorXd&) { return 1.0; }
  void reset(double, Eigen::VectorXd&) {}
  void afterStep(double, const Eigen::VectorXd&) {}
  Status status() const { return st; }
};

/// A naive user system: integrates the passive stance dynamics and, when they fail, the
/// accelerations it could not compute (NaN). Its status says why.
struct NaiveStance {
  const Model& m;
  Data<double> d;
  Status st = Status::Ok;
  explicit NaiveStance(const Model& mm) : m(mm), d(mm) {}
  void flow(double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
    const Status s = stanceDynamics(m, d, x.head(m.nq), x.tail(m.nq));
    if (s != Status::Ok) {
      st = s;
      dx.setConstant(std::numeric_limits<double>::quiet_NaN());
      return;
    }
    dx << x.tail(m.nq), d.qdd0;
  }
  double guard(double, const Eigen::VectorXd&) { return 1.0; }
  void reset(double, Eigen::VectorXd&) {}
  void afterStep(double, const Eigen::VectorXd&) {}
  Status status() const { return st; }
  std::string message() const { return std::string("stance dynamics: ") + toString(st); }
};
}  // namespace

TEST_CASE("Faults: a diverging simulation stops with StopReason::Diverged and a diagnostic", "[faults][diverge]") {
  ThreeLink t;
  const Model& m = t.m;
  const VirtualConstraints& vc = t.gait.vc;
  // Destabilising output gains (K_d < 0: ÿ = −K_p y + 40 ẏ, a double pole at +20 1/s) bypass the
  // gait loader's positive-definiteness check; the outputs grow like e^{20 t}.
  ControllerGains g = t.gait.gains;
  g.Kd = -g.Kd;
  PinnedLoop sys(m, vc, g);
  Eigen::VectorXd x0 = stateOnManifold(m, vc, vc.theta_plus + 0.3 * vc.phaseSpan(), t.gait.dtheta_plus);
  x0(vc.outputs[0]) += 1e-3;
  SimOptions opt;
  opt.state_bound = 1e3;
  const SimResult r = simulate(sys, x0, 0.0, 5.0, 1e-3, opt);
  INFO(r.message);
  CHECK(r.status == Status::Diverged);
  CHECK(r.reason == StopReason::Diverged);
  CHECK(r.t < 2.0);
  CHECK_THAT(r.message, Contains("state component") && Contains("exceeds the bound"));
  CHECK(r.x.cwiseAbs().maxCoeff() > opt.state_bound);

  // Non-finite state: the diagnostic says so and carries the system's own cause.
  Model broken = m;
  broken.bodies.back().inertia_com(1, 1) = std::numeric_limits<double>::quiet_NaN();
  NaiveStance naive(broken);
  const SimResult n = simulate(naive, x0, 0.0, 1.0, 1e-3);
  INFO(n.message);
  CHECK(n.status == Status::Diverged);
  CHECK(n.reason == StopReason::Diverged);
  CHECK(n.steps <= 1);
  CHECK_THAT(n.message, Contains("non-finite") && Contains("the system reports") &&
                            Contains(toString(Status::NonFiniteInput)));
}

TEST_CASE("Faults: a misconfigured controller throws InputError instead of reading out of bounds", "[faults][config]") {
  ThreeLink t;
  const Model& m = t.m;
  const VirtualConstraints& vc = t.gait.vc;
  const Eigen::VectorXd x = stateOnManifold(m, vc, vc.theta_plus + 0.4 * vc.phaseSpan(), t.gait.dtheta_plus);
  const Eigen::VectorXd q = x.head(m.nq), dq = x.tail(m.nq);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(2), uf = Eigen::VectorXd::Zero(m.nu());
  HzdData ws(m, 2);
  ControllerGains g = t.gait.gains;
  g.control_inputs = {0, 7};  // the model has three inputs (two joints, one thruster)
  CHECK_THROWS_AS(ioLinearizingControl(m, vc, g, ws, q, dq, zero, uf), InputError);
  g = t.gait.gains;
  g.control_inputs = {0};
  CHECK_THROWS_AS(ioLinearizingControl(m, vc, g, ws, q, dq, zero, uf), InputError);
  g = t.gait.gains;
  g.Kp = Eigen::MatrixXd::Identity(3, 3);
  CHECK_THROWS_AS(ioLinearizingControl(m, vc, g, ws, q, dq, zero, uf), InputError);
  CHECK_THROWS_AS(PrimerGovernor(ConstraintStack(m), g), InputError);
  // Parameters the update law cannot use, each refused with the field's name.
  for (int k = 0; k < 6; ++k) {
    PrimerParams bad_p;
    const char* field[] = {"horizon", "horizon", "horizon_points", "max_rate", "max_offset", "table_nodes"};
    if (k == 0) bad_p.horizon = std::numeric_limits<double>::quiet_NaN();
    if (k == 1) bad_p.horizon = -0.1;
    if (k == 2) bad_p.horizon_points = 0;
    if (k == 3) bad_p.max_rate = std::numeric_limits<double>::infinity();
    if (k == 4) bad_p.max_offset = 0;
    if (k == 5) bad_p.table_nodes = -4;
    CHECK_THROWS_WITH(PrimerGovernor(ConstraintStack(m), t.gait.gains, bad_p),
                      Catch::Contains(std::string("PrimerParams::") + field[k]));
  }
  VirtualConstraints bad = vc;
  bad.outputs[1] = m.nq + 3;
  CHECK_THROWS_AS(ioLinearizingControl(m, bad, t.gait.gains, ws, q, dq, zero, uf), InputError);
  ManifoldPoint p;
  CHECK_THROWS_AS(restrictionDynamics(m, bad, t.gait.gains, ws, 0.0, 1.0, zero, uf, p), InputError);
  CHECK_THROWS_AS(ioLinearizingControl(m, vc, t.gait.gains, ws, q, dq, Eigen::VectorXd::Zero(3), uf), InputError);
  CHECK_THROWS_AS(ConstraintStack(m).linear("far", {{1000, 1.0}}, 0.0), InputError);
  // Thruster window: inputs that are not thrusters, and an orbit table that was never built.
  VlipSetup v;
  ThrusterWindow w = v.c->window;
  HzdData vw(v.m, 2);
  Eigen::VectorXd u_free = Eigen::VectorXd::Zero(v.m.nu());
  const double th = v.gait.vc.theta_plus + 0.2 * v.gait.vc.phaseSpan();
  w.thrusters = {0};  // the leg actuator
  CHECK_THROWS_AS(windowThrust(v.m, v.gait.vc, v.g, w, vw, th, 1.0, zero, u_free), InputError);
  w.thrusters = {5};
  CHECK_THROWS_AS(windowThrust(v.m, v.gait.vc, v.g, w, vw, th, 1.0, zero, u_free), InputError);
  w.thrusters = {2};
  w.orbit = OrbitTable{};
  CHECK_THROWS_AS(windowThrust(v.m, v.gait.vc, v.g, w, vw, th, v.gait.dtheta_plus, zero, u_free), InputError);
}
