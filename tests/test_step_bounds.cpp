// The step's configuration bounds (governor/step_bounds.hpp): each bound's worst value over the
// step on Γ_σ against a configuration built by hand, which constraints are step bounds, and what
// they change in closed loop on a campaign case.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "primer/control/controller_builder.hpp"
#include "primer/governor/step_bounds.hpp"
#include "primer/hzd/gait.hpp"
#include "primer/model/robots.hpp"
#include "primer/sim/campaign.hpp"

using namespace primer;

namespace {
const char* gaitFile(const Model& m) { return m.nq == 7 ? "five_link_gait.txt" : "three_link_gait.txt"; }

/// The configuration on Γ_σ at phase s from the Bernstein sum written out (q_out = r(s) + σ, q_n
/// from θ = cᵀq): independent of manifoldState and bezier().
Eigen::VectorXd configurationByHand(const Model& m, const VirtualConstraints& vc, double s, const Eigen::VectorXd& sigma) {
  const Eigen::MatrixXd& a = vc.bezier_coeffs;
  const int M = int(a.cols()) - 1;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq);
  double rest = vc.theta_plus + s * vc.phaseSpan();
  for (int i = 0; i < vc.size(); ++i) {
    double r = 0, binom = 1;
    for (int k = 0; k <= M; ++k) {
      r += a(i, k) * binom * std::pow(s, k) * std::pow(1 - s, M - k);
      binom = binom * (M - k) / (k + 1);
    }
    const int c = vc.outputs[std::size_t(i)];
    q(c) = r + sigma(i);
    rest -= vc.phase(c) * q(c);
  }
  q(m.qn) = rest / vc.phase(m.qn);
  return q;
}
}  // namespace

TEST_CASE("stepBounds: a configuration bound's worst over the step, against the configuration by hand",
          "[step_bounds]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  for (const Model& m : {fiveLinkBiped(), threeLinkBiped()}) {
    const Gait g = loadGait(modelPath(gaitFile(m)), m);
    const int n = g.vc.size();
    // A bound on every coordinate each way, with bounds the gait meets and misses; the stack's
    // other constraints (inputs, forces) and a bound on the phase alone are not step bounds.
    ConstraintStack cs(m);
    cs.frictionCone(0.7).actuatorLimits();
    for (int k = 0; k < m.nq; ++k) {
      cs.maxCoordinate(m.coordinate_names[std::size_t(k)], 0.3);
      cs.minCoordinate(m.coordinate_names[std::size_t(k)], -0.3);
    }
    std::vector<std::pair<int, double>> phase_terms;
    for (int k = 0; k < m.nq; ++k)
      if (g.vc.phase(k) != 0) phase_terms.push_back({k, g.vc.phase(k)});
    cs.linear("phase", phase_terms, 0.0);
    const StepBounds sb = stepBounds(m, g.vc, cs);
    INFO(m.source);
    // σ moves the outputs, and q_n where the phase depends on an output; not the stance foot.
    bool qn_moves = false;
    for (int k : g.vc.outputs) qn_moves = qn_moves || g.vc.phase(k) != 0;
    REQUIRE(int(sb.bounds.size()) == 2 * (n + int(qn_moves)));
    for (const StepBound& b : sb.bounds) {
      CHECK(cs[b.constraint].kind == Constraint::Kind::Linear);
      CHECK(cs[b.constraint].name != "phase");
    }
    ConstraintValues values = cs.defaults();
    values.offset(cs.index(m.coordinate_names[std::size_t(g.vc.outputs[0])] + " <= max")) = 0.45;  // run-time bounds are read
    Eigen::VectorXd v = Eigen::VectorXd::Zero(cs.layout().size()), c(cs.size());
    for (int t = 0; t < 10; ++t) {
      Eigen::VectorXd sigma(n);
      for (int i = 0; i < n; ++i) sigma(i) = u(rng);
      Eigen::VectorXd worst = Eigen::VectorXd::Constant(cs.size(), 1e9);
      for (int p = 0; p <= 4000; ++p) {
        v.head(m.nq) = configurationByHand(m, g.vc, p / 4000.0, sigma);
        cs.evaluate(v, values, c, nullptr);
        worst = worst.cwiseMin(c);
      }
      for (const StepBound& b : sb.bounds) {
        INFO(cs[b.constraint].name << ", sample " << t);
        CHECK(stepBoundValue(b, values, sigma) == Approx(worst(b.constraint)).margin(1e-6));
      }
    }
  }
}

TEST_CASE("Five-link campaign case 0: the step bounds keep the knee bound the horizon sees too late",
          "[step_bounds][five_link]") {
  // Case 0 with exact knowledge (the oracle): on the patch (μ 0.44) the touchdown's friction and
  // bound leave σ where the next step's swing knee passes its bound before the horizon shows it.
  using namespace primer::campaign;
  const Case k = drawCase(Family::full(Robot::FiveLink), 0);
  const Method oracle = governorMethods().back();
  REQUIRE(oracle.oracle);
  const auto ns = std::make_shared<std::vector<double>>();
  five_link_scenario::Config cfg = fiveLinkConfig(k, oracle, ns);
  auto kneeViolations = [&](const five_link_scenario::Result& r) {
    const auto& names = r.constraint_names;  // the swing knee's bound
    const Eigen::Index knee = std::find(names.begin(), names.end(), "right_knee flexion") - names.begin();
    REQUIRE(knee < Eigen::Index(names.size()));
    int count = 0;
    for (const auto& s : r.samples) count += s.c(knee) < -1e-6;
    return count;
  };
  cfg.step_bounds = false;
  const five_link_scenario::Result off = five_link_scenario::run(cfg);
  cfg.step_bounds = true;
  const five_link_scenario::Result on = five_link_scenario::run(cfg);
  INFO("knee bound violated in " << kneeViolations(off) << " samples without the step bounds, " << kneeViolations(on)
                                 << " with them");
  CHECK(kneeViolations(off) > 50);
  CHECK(kneeViolations(on) == 0);
  CHECK(on.summary.falls == 0);
  CHECK(on.summary.violationFraction() == 0);
}
