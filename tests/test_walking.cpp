// Walking of the two planar bipeds with their shipped gaits (models/*_gait.txt): impact map
// invariants, transversality (eq 5 (eq:transversality)) and the Section 3 deformation claims, the restricted
// and
// full-state Poincaré maps, and closed-loop walking from perturbed states.
#include <catch2/catch.hpp>

#include <random>

#include "primer/hzd/gait.hpp"
#include "primer/hzd/gait_report.hpp"
#include "primer/hzd/poincare.hpp"
#include "primer/hzd/transversality.hpp"
#include "primer/model/robots.hpp"
#include "hzd_fixtures.hpp"

using namespace primer;

namespace {

struct Biped {
  std::string name;
  Model model;
  Gait gait;
};

std::vector<Biped> bipeds() {
  std::vector<Biped> out;
  {
    Model m = threeLinkBiped();
    Gait g = loadGait(modelPath("three_link_gait.txt"), m);
    out.push_back({"three-link", std::move(m), std::move(g)});
  }
  {
    Model m = fiveLinkBiped();
    Gait g = loadGait(modelPath("five_link_gait.txt"), m);
    out.push_back({"five-link", std::move(m), std::move(g)});
  }
  return out;
}

// Total linear momentum Σ m v_com in world coordinates.
Eigen::Vector3d linearMomentum(const Model& m, Data<double>& d, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& dq) {
  forwardKinematics(m, d, q);
  forwardVelocities(m, d, dq);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < m.bodies.size(); ++i)
    p += d.R[i] * (spatialInertia(m.bodies[i]) * d.v[i]).tail<3>();
  return p;
}

Eigen::VectorXd randomVector(std::mt19937& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = u(rng);
  return v;
}

}  // namespace

TEST_CASE("Impact map conserves angular momentum about the impact point", "[walk][impact]") {
  std::mt19937 rng(11);
  for (auto& b : bipeds()) {
    INFO(b.name);
    const Model& m = b.model;
    const Relabeling& rl = b.gait.relabeling;
    Data<double> d(m);
    for (int k = 0; k < 30; ++k) {
      const Eigen::VectorXd q = randomVector(rng, m.nq, -0.6, 0.6);
      const Eigen::VectorXd dq = randomVector(rng, m.nq, -2.0, 2.0);
      forwardKinematics(m, d, q);
      const Eigen::Vector3d p2 = pointPosition(d, rl.swing);
      const Vec3<double> L0 = angularMomentum(m, d, q, dq, p2);
      const ImpactResult imp = impactMap(m, d, rl, q, dq);
      REQUIRE(imp.status == Status::Ok);
      const Vec3<double> L1 = angularMomentum(m, d, q, imp.dq_plus, p2);
      CHECK(std::abs(L1.y() - L0.y()) < 1e-9 * (1 + std::abs(L0.y())));
      // The impulse acts at p2 only, so linear momentum changes by exactly the impulse.
      const Eigen::Vector3d dP = linearMomentum(m, d, q, imp.dq_plus) - linearMomentum(m, d, q, dq);
      CHECK(std::abs(dP.x() - imp.impulse(0)) < 1e-9 * (1 + imp.impulse.norm()));
      CHECK(std::abs(dP.z() - imp.impulse(1)) < 1e-9 * (1 + imp.impulse.norm()));
      forwardKinematics(m, d, q);
      forwardVelocities(m, d, imp.dq_plus);
      CHECK(pointVelocity(d, rl.swing).norm() < 1e-10);  // new stance foot at rest
      Eigen::VectorXd qn, dqn;
      relabel(m, d, rl, q, imp.dq_plus, qn, dqn);
      for (int c : m.p1) CHECK(std::abs(dqn(c)) < 1e-10);
      CHECK(std::abs(qn(m.p1[0]) - p2.x()) < 1e-12);
    }
  }
}

TEST_CASE("Relabelling twice is the identity", "[walk][impact]") {
  std::mt19937 rng(5);
  for (auto& b : bipeds()) {
    INFO(b.name);
    const Model& m = b.model;
    Data<double> d(m);
    for (int k = 0; k < 30; ++k) {
      const Eigen::VectorXd q = randomVector(rng, m.nq, -1.0, 1.0);
      const Eigen::VectorXd dq = randomVector(rng, m.nq, -3.0, 3.0);
      Eigen::VectorXd q1, dq1, q2, dq2;
      relabel(m, d, b.gait.relabeling, q, dq, q1, dq1);
      CHECK((q1 - q).norm() > 1e-3);  // it did something
      relabel(m, d, b.gait.relabeling, q1, dq1, q2, dq2);
      CHECK((q2 - q).norm() < 1e-12);
      CHECK((dq2 - dq).norm() < 1e-11);
    }
  }
}

TEST_CASE("Shipped gaits are hybrid invariant with admissible impacts", "[walk][impact][gait]") {
  for (auto& b : bipeds()) {
    INFO(b.name);
    const Model& m = b.model;
    const Gait& g = b.gait;
    const ManifoldImpact imp = manifoldImpact(m, g.vc, g.relabeling);
    REQUIRE(imp.status == Status::Ok);
    CHECK(std::abs(imp.swing_height) < 1e-9);  // swing foot on the ground at s = 1
    CHECK(imp.invariance_error < 1e-9);        // impact lands on the manifold at s = 0
    CHECK(imp.swing_vz < 0);                   // foot comes down
    CHECK(imp.impulse(1) > 0);                 // impulsive normal force pushes up
    CHECK(imp.liftoff_velocity > 0);           // old stance foot leaves the ground
    // Closed loop from a perturbed post-impact state: every impact admissible on μ = 0.6.
    HzdClosedLoop sys(m, g.vc, g.gains, g.relabeling);
    Eigen::VectorXd x = stateOnManifold(m, g.vc, g.vc.theta_plus, 1.03 * g.dtheta_plus);
    SimOptions o;
    o.max_events = 5;
    const SimResult r = simulate(sys, x, 0.0, 10.0, 1e-3, o);
    REQUIRE(r.status == Status::Ok);
    REQUIRE(sys.steps().size() == 5);
    for (const StepRecord& s : sys.steps()) {
      CHECK(s.status == Status::Ok);
      CHECK(s.impulse(1) > 0);
      CHECK(s.friction_ratio == Approx(std::abs(s.impulse(0)) / s.impulse(1)));
      CHECK(s.friction_ratio <= 0.6);
      CHECK(s.liftoff_velocity > 0);
      CHECK(s.period > 0.2);
      CHECK(s.s_minus == Approx(1.0).margin(0.05));
      CHECK(s.x_minus.size() == 2 * m.nq);
      CHECK(s.x_plus.size() == 2 * m.nq);
    }
  }
}

TEST_CASE("Transversality (eq 5 (eq:transversality)) and decoupling rank hold along the shipped gaits", "[walk][transversality]") {
  for (auto& b : bipeds()) {
    INFO(b.name);
    const TransversalityReport t = transversalityAlongGait(b.model, b.gait.vc, b.gait.gains, 100);
    CHECK(t.status == Status::Ok);
    CHECK_FALSE(t.alpha_changes_sign);
    CHECK(t.min_abs_alpha > 1.0);
    CHECK(t.min_rcond > 1e-3);
    CHECK(t.s_min_alpha >= 0.0);
    CHECK(t.s_min_alpha <= 1.0);
    CHECK(t.samples == 101);
  }
}

TEST_CASE("Shift deformation keeps null(dh/dq) and eq 5 (eq:transversality) (Section 3)", "[walk][transversality][deform]") {
  std::mt19937 rng(3);
  for (auto& b : bipeds()) {
    INFO(b.name);
    const Model& m = b.model;
    const VirtualConstraints& vc = b.gait.vc;
    const TransversalityReport t0 = transversalityAlongGait(m, vc, b.gait.gains, 50);
    HzdData w0(m, vc.size()), w1(m, vc.size()), wo(m, vc.size());
    w0.zd.q.setZero();
    w1.zd.q.setZero();
    for (int k = 0; k < 10; ++k) {
      const Eigen::VectorXd sigma = randomVector(rng, vc.size(), -0.05, 0.05);
      for (double s : {0.1, 0.5, 0.9}) {
        const double th = vc.theta_plus + s * vc.phaseSpan();
        manifoldState(m, vc, w0, th, 1.0, Eigen::VectorXd::Zero(vc.size()));
        manifoldState(m, vc, w1, th, 1.0, sigma);
        // The tangent ν = [r'; 1] (general phase: zero_dynamics.hpp) does not depend on σ ...
        CHECK((w1.zd.nu - w0.zd.nu).norm() < 1e-14);
        CHECK((w1.zd.q - w0.zd.q).norm() > 1e-4);  // ... although the manifold moved
        // ... and spans null(∂h/∂q) on the shifted manifold.
        evaluateOutputs(vc, wo, w1.zd.q, w1.zd.nu);
        CHECK(wo.outputs.dy.norm() < 1e-12);
        CHECK((wo.outputs.y - (w1.zd.q(vc.outputs) - w0.zd.q(vc.outputs))).norm() < 1e-12);  // y = σ
      }
      const TransversalityReport t = transversalityAlongGait(m, vc, b.gait.gains, 50, sigma);
      CHECK(t.status == Status::Ok);
      CHECK_FALSE(t.alpha_changes_sign);
      CHECK(t.min_abs_alpha > 0.5 * t0.min_abs_alpha);  // modest shift, modest change
      CHECK(t.min_rcond > 1e-3);                        // relative degree {2, ..., 2} kept
    }
  }
}

TEST_CASE("Scaling deformation w q_n in the phase can make eq 5 (eq:transversality) vanish (Section 3)", "[walk][transversality][deform]") {
  for (auto& b : bipeds()) {
    INFO(b.name);
    const Model& m = b.model;
    const VirtualConstraints& vc = b.gait.vc;
    const ControllerGains& g = b.gait.gains;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(vc.size()), uf = Eigen::VectorXd::Zero(m.nu());
    for (double s0 : {0.3, 0.5, 0.8}) {
      INFO("s0 = " << s0);
      const test::ScaledPhase sp = test::scaledPhase(m, vc, g, s0);
      const Eigen::VectorXd& q0 = sp.q0;
      const double w_star = sp.w;
      INFO("w* = " << w_star);
      REQUIRE(std::isfinite(w_star));
      CHECK(std::abs(w_star - 1.0) > 0.1);  // a genuine rescaling, not the designed phase
      auto scaled = [&](double w) { return test::scaledConstraints(m, vc, q0, s0, w); };
      const VirtualConstraints vw = scaled(w_star);
      HzdData wz(m, vc.size());
      wz.zd.q.setZero();
      ManifoldPoint pz;
      const Status st = restrictionDynamics(m, vw, g, wz, vw.theta_plus + s0 * vw.phaseSpan(), 1.0, zero, uf, pz);
      CHECK((wz.zd.q - q0).norm() < 1e-12);
      CHECK(st == Status::LostTransversality);
      CHECK(std::abs(pz.alpha) < 1e-9);
      // α changes sign across w*: the scaling family passes through a transversality loss.
      ManifoldPoint pa, pb;
      const VirtualConstraints va = scaled(w_star * 0.9), vb = scaled(w_star * 1.1);
      restrictionDynamics(m, va, g, wz, va.theta_plus + s0 * va.phaseSpan(), 1.0, zero, uf, pa);
      restrictionDynamics(m, vb, g, wz, vb.theta_plus + s0 * vb.phaseSpan(), 1.0, zero, uf, pb);
      CHECK(pa.alpha * pb.alpha < 0);
      // The designed phase (w = 1) is transversal at the same point.
      CHECK(std::abs(sp.alpha0) > 1.0);
    }
  }
}

TEST_CASE("Restricted Poincaré map: fixed point, eigenvalue, time-domain check", "[walk][poincare]") {
  for (auto& b : bipeds()) {
    INFO(b.name);
    const Model& m = b.model;
    const Gait& g = b.gait;
    const ZeroDynamicsMap zd = zeroDynamicsMap(m, g.vc, g.gains, g.relabeling, 400);
    REQUIRE(zd.status == Status::Ok);
    const double v = zd.fixedPoint();
    REQUIRE(std::isfinite(v));
    CHECK(v > 0);
    CHECK(v == Approx(g.dtheta_plus).epsilon(1e-6));  // the file's fixed point
    CHECK(zd(v) == Approx(v).epsilon(1e-12));
    CHECK(std::abs(zd.eigenvalue()) < 1);
    // Eigenvalue against a finite difference of the map.
    const double e = 1e-5 * v;
    CHECK((zd(v + e) - zd(v - e)) / (2 * e) == Approx(zd.eigenvalue()).epsilon(1e-5));
    // Time-domain integration of eq 10 (eq:rest-dyn) from θ⁺ to θ⁻ with the simulator, then θ̇⁺ = δ θ̇⁻.
    struct Zero {
      const Model& m;
      const Gait& g;
      HzdData ws;
      void flow(double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
        ManifoldPoint p;
        restrictionDynamics(m, g.vc, g.gains, ws, x(0), x(1), Eigen::VectorXd::Zero(g.vc.size()),
                            Eigen::VectorXd::Zero(m.nu()), p);
        dx << x(1), p.ddtheta;
      }
      double guard(double, const Eigen::VectorXd& x) const { return g.vc.theta_minus - x(0); }
      void reset(double, Eigen::VectorXd&) {}
      void afterStep(double, const Eigen::VectorXd&) {}
    } sys{m, g, HzdData(m, g.vc.size())};
    sys.ws.zd.q.setZero();
    Eigen::VectorXd x0(2);
    x0 << g.vc.theta_plus, v;
    SimOptions o;
    o.max_events = 1;
    const SimResult r = simulate(sys, x0, 0.0, 5.0, 1e-3, o);
    REQUIRE(r.event_times.size() == 1);
    CHECK(zd.delta * r.x(1) == Approx(v).epsilon(1e-6));
    CHECK(r.event_times[0] == Approx(zd.stepTime(v)).epsilon(1e-4));
  }
}

TEST_CASE("Full-state Poincaré map: fixed point agrees with the zero dynamics, |eig| < 1", "[walk][poincare]") {
  for (auto& b : bipeds()) {
    INFO(b.name);
    const Model& m = b.model;
    const Gait& g = b.gait;
    FullStatePoincare P(m, g.vc, g.gains, g.relabeling, 2e-3);  // RK4 at 500 Hz: ample here
    Eigen::VectorXd z = P.fromState(stateOnManifold(m, g.vc, g.vc.theta_plus, 1.02 * g.dtheta_plus));
    REQUIRE(P.fixedPoint(z, 6, 1e-8) == Status::Ok);
    const Eigen::VectorXd x = P.toState(z);
    const double dth_full = g.vc.phase.dot(x.tail(m.nq));
    CHECK(dth_full == Approx(g.dtheta_plus).epsilon(1e-3));
    // On the fixed point the outputs vanish: the periodic orbit lies in the zero dynamics.
    HzdData ws(m, g.vc.size());
    evaluateOutputs(g.vc, ws, x.head(m.nq), x.tail(m.nq));
    CHECK(ws.outputs.y.norm() < 1e-6);
    CHECK(ws.outputs.dy.norm() < 1e-5);
    Eigen::MatrixXd J;
    REQUIRE(P.jacobian(z, J) == Status::Ok);
    const Eigen::VectorXcd ev = FullStatePoincare::eigenvalues(J);
    INFO("eigenvalues " << ev.transpose());
    CHECK(ev.cwiseAbs().maxCoeff() < 1);
    // The slowest mode is the zero dynamics' (the outputs contract much faster).
    const ZeroDynamicsMap zd = zeroDynamicsMap(m, g.vc, g.gains, g.relabeling, 400);
    CHECK(ev.cwiseAbs().maxCoeff() == Approx(std::abs(zd.eigenvalue())).epsilon(1e-2));
  }
}

TEST_CASE("Both bipeds walk 50 steps from perturbed states", "[walk][sim]") {
  std::mt19937 rng(21);
  for (auto& b : bipeds()) {
    INFO(b.name);
    const Model& m = b.model;
    const Gait& g = b.gait;
    HzdClosedLoop sys(m, g.vc, g.gains, g.relabeling);
    Eigen::VectorXd x = stateOnManifold(m, g.vc, g.vc.theta_plus, g.dtheta_plus);
    // Perturb the outputs (a few hundredths of a radian) and all velocities (±5 %).
    for (int k : g.vc.outputs) x(k) += std::uniform_real_distribution<double>(-0.02, 0.02)(rng);
    for (int i = 0; i < m.nq; ++i)
      if (i != m.p1[0] && i != m.p1[1]) x(m.nq + i) *= 1 + std::uniform_real_distribution<double>(-0.05, 0.05)(rng);
    SimOptions o;
    o.max_events = 50;
    const SimResult r = simulate(sys, x, 0.0, 60.0, 2e-3, o);
    INFO(r.message);
    REQUIRE(r.status == Status::Ok);
    REQUIRE(sys.steps().size() == 50);
    const StepRecord& last = sys.steps().back();
    const ZeroDynamicsMap zd = zeroDynamicsMap(m, g.vc, g.gains, g.relabeling, 400);
    CHECK(last.period == Approx(zd.stepTime(g.dtheta_plus)).epsilon(2e-2));  // back on the orbit
    double walked = 0;
    for (const auto& s : sys.steps()) walked += s.step_length;
    CHECK(walked > 50 * 0.3);
    CHECK(sys.stats().min_normal_force > 0);
    CHECK(sys.stats().max_friction_ratio < 0.6);
    CHECK(sys.stats().max_torque_ratio < 1.0);
  }
}
