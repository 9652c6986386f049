// The touchdown by θ⁻ (governor/touchdown_bound.hpp): the swing foot's height at θ⁻ on Γ_σ and its
// σ-gradient, the projection onto the offsets that do not delay the touchdown, and what it changes
// in closed loop on the pinned plant. The Winter walker in DART is the ctest your_robot_walk_dart.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "primer/governor/touchdown_bound.hpp"
#include "primer/hzd/gait.hpp"
#include "primer/model/robots.hpp"
#include "primer/sim/five_link_scenario.hpp"

using namespace primer;

namespace {
const char* gaitFile(const Model& m) { return m.nq == 7 ? "five_link_gait.txt" : "three_link_gait.txt"; }

/// The swing foot's height at θ⁻ on Γ_σ, from the configuration built by hand (q_out = r(1) + σ,
/// q_n from θ⁻ = cᵀq) and forward kinematics: independent of swingHeightAtEnd's manifold code.
double heightByHand(const Model& m, const Gait& g, const Eigen::VectorXd& sigma) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq);
  const Eigen::MatrixXd& a = g.vc.bezier_coeffs;
  double rest = g.vc.theta_minus;
  for (int i = 0; i < g.vc.size(); ++i) {
    const int k = g.vc.outputs[std::size_t(i)];
    q(k) = a(i, a.cols() - 1) + sigma(i);  // a Bézier polynomial ends at its last coefficient
    rest -= g.vc.phase(k) * q(k);
  }
  q(m.qn) = rest / g.vc.phase(m.qn);
  Data<double> d(m);
  forwardKinematics(m, d, q);
  return pointPosition(d, g.relabeling.swing).z();
}
}  // namespace

TEST_CASE("The swing foot's height at theta- and its sigma-gradient", "[touchdown]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (const Model& m : {fiveLinkBiped(), threeLinkBiped()}) {
    const Gait g = loadGait(modelPath(gaitFile(m)), m);
    const int n = g.vc.size();
    HzdData ws(m, n);
    Eigen::RowVectorXd dz(n), dz_h(n);
    // The designed gait reaches the ground at θ⁻ (the gait file's impact is there).
    const TouchdownBound b = touchdownBound(m, g.vc, g.relabeling.swing);
    CHECK(std::abs(b.height) < 1e-6);
    for (int k = 0; k < 20; ++k) {
      Eigen::VectorXd sigma(n);
      for (int i = 0; i < n; ++i) sigma(i) = u(rng);
      const double z = swingHeightAtEnd(m, g.vc, g.relabeling.swing, ws, sigma, dz);
      INFO(m.source << " sample " << k);
      CHECK(z == Approx(heightByHand(m, g, sigma)).margin(1e-12));
      const double h = 1e-6;
      for (int i = 0; i < n; ++i) {
        Eigen::VectorXd sp = sigma, sm = sigma;
        sp(i) += h;
        sm(i) -= h;
        dz_h(i) = (heightByHand(m, g, sp) - heightByHand(m, g, sm)) / (2 * h);
      }
      CHECK((dz - dz_h).norm() <= 1e-7 * std::max(1.0, dz_h.norm()));
    }
  }
}

TEST_CASE("projectTouchdown leaves admissible offsets alone and puts the others on the bound", "[touchdown]") {
  const Model m = fiveLinkBiped();
  const Gait g = loadGait(modelPath(gaitFile(m)), m);
  const int n = g.vc.size();
  const TouchdownBound b = touchdownBound(m, g.vc, g.relabeling.swing);
  HzdData ws(m, n);
  Eigen::RowVectorXd dz(n), dz0(n);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  int projected = 0, kept = 0;
  for (int k = 0; k < 40; ++k) {
    Eigen::VectorXd sigma(n);
    for (int i = 0; i < n; ++i) sigma(i) = u(rng);
    const double before = heightByHand(m, g, sigma);
    swingHeightAtEnd(m, g.vc, g.relabeling.swing, ws, sigma, dz0);
    const Eigen::VectorXd start = sigma;
    const bool moved = projectTouchdown(m, g.vc, b, ws, sigma, dz);
    INFO("sample " << k << " height before " << before);
    CHECK(moved == (before > b.height));
    if (!moved) {
      CHECK(sigma == start);
      ++kept;
      continue;
    }
    ++projected;
    // On the bound, having moved (to first order) along the height's gradient only: the
    // nearest admissible offset.
    CHECK(heightByHand(m, g, sigma) <= b.height);
    CHECK(heightByHand(m, g, sigma) == Approx(b.height).margin(1e-9));
    const Eigen::VectorXd step = sigma - start;
    CHECK(std::abs(step.normalized().dot(dz0.transpose().normalized())) > 0.99);
  }
  CHECK(projected >= 5);
  CHECK(kept >= 5);
}

TEST_CASE("Five-link on the low-friction patch: the touchdown bound keeps the plant's touchdowns at theta-",
          "[touchdown][five_link]") {
  // The plant's touchdown is where the swing foot meets the ground (the walker's event), so a σ
  // that lifts the foot at θ⁻ shows as a phase s⁻ > 1 at impact.
  const Model m = fiveLinkBiped();
  const Gait g = loadGait(modelPath(gaitFile(m)), m);
  const TouchdownBound b = touchdownBound(m, g.vc, g.relabeling.swing);
  HzdData ws(m, g.vc.size());
  Eigen::RowVectorXd dz(g.vc.size());
  five_link_scenario::Config cfg;
  auto latest = [](const five_link_scenario::Result& r) {
    double s = 0;
    for (const auto& st : r.steps) s = std::max(s, st.s_minus);
    return s;
  };
  auto highest = [&](const five_link_scenario::Result& r) {
    double z = -1;
    for (const auto& smp : r.samples)
      z = std::max(z, swingHeightAtEnd(m, g.vc, g.relabeling.swing, ws, smp.sigma, dz) - b.height);
    return z;
  };
  // The bound alone (without the step bounds, which hold the swing knee straighter from the first
  // step on, the walk without the bound slips at its first, delayed touchdown: s = 1.06).
  cfg.step_bounds = false;
  cfg.touchdown_bound = false;
  const five_link_scenario::Result off = five_link_scenario::run(cfg);
  cfg.touchdown_bound = true;
  const five_link_scenario::Result on = five_link_scenario::run(cfg);
  INFO("latest touchdown s: off " << latest(off) << ", on " << latest(on) << "; highest foot at theta- over the bound: off "
                                  << highest(off) << " m, on " << highest(on) << " m");
  CHECK(highest(off) > 1e-3);  // without the bound the governor does delay the touchdown here
  CHECK(highest(on) <= 1e-9);
  CHECK(latest(on) < latest(off));
  CHECK(on.summary.falls == 0);
  CHECK(on.summary.violationFraction() <= 0.001);
  cfg.step_bounds = true;  // the shipped governor
  const five_link_scenario::Result both = five_link_scenario::run(cfg);
  CHECK(highest(both) <= 1e-9);
  CHECK(both.summary.falls == 0);
  CHECK(both.summary.violationFraction() <= 0.001);
}
