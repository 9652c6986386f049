// The classic scalar reference governor (compare/scalar_reference_governor.hpp), the benchmarks'
// comparator of the primer: largest admissible step toward the target by bisection, rate limit,
// classic behaviour on an inadmissible v and the recovery extension, σ = 0 on a feasible target.
#include <catch2/catch.hpp>

#include "primer/compare/scalar_reference_governor.hpp"
#include "primer/sim/vlip_scenario.hpp"

using namespace primer;
using namespace primer::compare;

namespace {

constexpr double kDeg = M_PI / 180;

/// The VLIP scenario's controller with only the pendulum-angle bound θ ≥ bound_deg.
struct Fixture {
  Model m = vlip();
  VlipGait gait = designVlipGait(m, VlipGaitSpec{});
  vlip_scenario::Config cfg;
  PrimedController c = vlip_scenario::makeController(m, gait, cfg, true);
  PrimerGovernor gov;
  PrimerData pd;
  HzdData ctrl;
  Eigen::VectorXd u_free = Eigen::VectorXd::Zero(m.nu());

  explicit Fixture(double bound_deg)
      : gov(ConstraintStack(m).minCoordinate("pendulum", bound_deg * kDeg), c.gains, c.governor.params),
        pd(m, gait.vc, gov), ctrl(m, 2) {}

  /// Controller state at phase s on the undeformed orbit (θ̇ from the thruster window's table).
  void at(double s) {
    const double th = gait.vc.theta_plus + s * gait.vc.phaseSpan();
    double thd, slope;
    c.window.orbit.at(th, thd, slope);
    ctrl.outputs.theta = th;
    ctrl.outputs.dtheta = thd;
  }
  double predictedMin(const Eigen::VectorXd& sigma) {
    PrimerData tmp(m, gait.vc, gov);
    return compare::detail::predictedMinimum(m, gait.vc, c.gains, gov, tmp, ctrl.outputs.theta, ctrl.outputs.dtheta, sigma,
                                    u_free);
  }
};

}  // namespace

TEST_CASE("Scalar RG: the largest admissible step toward the target, by bisection", "[scalar_rg]") {
  Fixture f(5.0);  // the target passes the foot at about 4.3°: inadmissible around mid-stance
  f.at(0.45);
  const Eigen::Vector2d v0(0.05, 0.0);  // +2.9° on the pendulum angle: admissible
  REQUIRE(f.predictedMin(v0) > 0);
  REQUIRE(f.predictedMin(Eigen::Vector2d::Zero()) < 0);
  ScalarRGParams p;
  p.rate_limited = false;  // κ_max = 1: the bisection alone decides
  p.bisection_steps = 12;
  f.pd.sigma = v0;
  REQUIRE(scalarReferenceGovernorUpdate(f.m, f.gait.vc, f.c.gains, f.gov, p, f.pd, f.ctrl, f.u_free, 1e-3) ==
          Status::Ok);
  const Eigen::VectorXd v1 = f.pd.sigma;
  // On the segment from v0 to r = 0, admissible, and one bisection resolution further is not.
  CHECK(v1(1) == 0.0);
  CHECK(v1(0) > 0.0);
  CHECK(v1(0) < v0(0));
  CHECK(f.predictedMin(v1) >= 0);
  const double step = v0(0) / (1 << p.bisection_steps);
  CHECK(f.predictedMin(Eigen::Vector2d(v1(0) - 2 * step, 0.0)) < 0);
  CHECK(f.pd.report.margin >= 0);
  CHECK_FALSE(f.pd.report.recovering);
}

TEST_CASE("Scalar RG: rate limit toward an admissible target, and σ = 0 stays 0", "[scalar_rg]") {
  Fixture f(0.5);  // far from the target: the target is admissible everywhere
  f.at(0.5);
  const ScalarRGParams p;  // rate-limited (PrimerParams::max_rate)
  f.pd.sigma = Eigen::Vector2d(0.03, -0.04);
  const double dt = 1e-3, rate = f.gov.params.max_rate;
  REQUIRE(scalarReferenceGovernorUpdate(f.m, f.gait.vc, f.c.gains, f.gov, p, f.pd, f.ctrl, f.u_free, dt) == Status::Ok);
  CHECK(f.pd.sigma.norm() == Approx(0.05 - rate * dt).epsilon(1e-12));
  CHECK(f.pd.sigma(0) / f.pd.sigma(1) == Approx(-0.75));  // along r − v
  for (int k = 0; k < 100; ++k)
    REQUIRE(scalarReferenceGovernorUpdate(f.m, f.gait.vc, f.c.gains, f.gov, p, f.pd, f.ctrl, f.u_free, dt) == Status::Ok);
  CHECK(f.pd.sigma.norm() == 0.0);  // reached within 0.05 / (rate dt) ticks, then held
  REQUIRE(scalarReferenceGovernorUpdate(f.m, f.gait.vc, f.c.gains, f.gov, p, f.pd, f.ctrl, f.u_free, dt) == Status::Ok);
  CHECK(f.pd.sigma.norm() == 0.0);
}

TEST_CASE("Scalar RG: classic keeps an inadmissible v, recovery leaves it", "[scalar_rg]") {
  Fixture f(5.0);
  f.at(0.45);
  ScalarRGParams classic;
  f.pd.sigma.setZero();  // the target itself is inadmissible here
  CHECK(scalarReferenceGovernorUpdate(f.m, f.gait.vc, f.c.gains, f.gov, classic, f.pd, f.ctrl, f.u_free, 1e-3) ==
        Status::Infeasible);
  CHECK(f.pd.report.recovering);
  CHECK(f.pd.sigma.norm() == 0.0);
  ScalarRGParams rec;
  rec.recover = true;
  const double before = f.predictedMin(f.pd.sigma);
  for (int k = 0; k < 20; ++k)
    REQUIRE(scalarReferenceGovernorUpdate(f.m, f.gait.vc, f.c.gains, f.gov, rec, f.pd, f.ctrl, f.u_free, 1e-3) ==
            Status::Ok);
  CHECK(f.pd.sigma(0) > 0);  // a larger pendulum angle
  CHECK(f.pd.sigma.norm() <= 20 * f.gov.params.max_rate * 1e-3 + 1e-12);
  CHECK(f.predictedMin(f.pd.sigma) > before);
}

TEST_CASE("Scalar RG in the VLIP scenario: a feasible target keeps σ = 0", "[scalar_rg]") {
  vlip_scenario::Config cfg;  // as test_primer's feasible case: the target satisfies everything
  cfg.min_pendulum_deg = 0.5;
  cfg.min_normal_force = -1e9;
  cfg.mu_good = cfg.mu_patch = 1e3;
  cfg.t_end = 1.0;
  cfg.governor_override = scalarReferenceGovernor();
  const auto r = vlip_scenario::run(true, cfg);
  REQUIRE(r.summary.status == Status::Ok);
  CHECK(r.summary.violating == 0);
  double max_sigma = 0;
  for (const auto& s : r.samples) max_sigma = std::max(max_sigma, s.sigma.cwiseAbs().maxCoeff());
  CHECK(max_sigma == 0.0);
}
