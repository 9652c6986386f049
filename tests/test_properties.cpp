// Property tests of the model layer over many seeded random states per shipped model
// (PRIMER_PROPERTY_SAMPLES, 10⁴ by default; sanitizer builds use fewer, see tests/CMakeLists.txt).
// Each sample costs a few O(bodies) passes, so the whole file takes well under a second in Release.
//
// Invariants, each checked at every sample:
//  1. D(q) symmetric; positive definite (bipeds), stance block positive definite and full D of rank 3
//     (VLIP: a point mass in six coordinates).
//  2. Kinetic energy from body velocities equals ½ q̇ᵀ D q̇.
//  3. Passivity, q̇ᵀ (Ḋ − 2C) q̇ = 0, without forming C: along q(t) = q + t q̇ + ½ t² q̈,
//     dT/dt = q̇ᵀ D q̈ + ½ q̇ᵀ Ḋ q̇ and q̇ᵀ (τ − G) = q̇ᵀ D q̈ + q̇ᵀ C q̇ with τ = RNEA(q, q̇, q̈), so
//     2 (dT/dt − q̇ᵀ (τ − G)) = q̇ᵀ (Ḋ − 2C) q̇. dT/dt by a 4th-order central difference of T
//     (kinematics only; a 2nd-order one is off by ~1e-7 for the five-link, whose torso turns at
//     up to ~12 rad/s here).
//  4. Gravity does work at the rate the potential falls: q̇ᵀ G = dV/dt (same difference).
//  5. Stance dynamics (p̈_1 = 0) for a random input u: the contact point sits at p_1 and does not
//     accelerate (J_c q̈ + J̇_c q̇ = 0), and eq 1 (eq:full-model) holds with the GRF in the p_1 rows:
//     D q̈ + H − B u = S_p1ᵀ F.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "primer/model/dynamics.hpp"
#include "primer/model/robots.hpp"
#include "primer/model/stance.hpp"
#include "random_states.hpp"

#ifndef PRIMER_PROPERTY_SAMPLES
#define PRIMER_PROPERTY_SAMPLES 10000
#endif

using namespace primer;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using namespace primer::test;

namespace {

constexpr int kSamples = PRIMER_PROPERTY_SAMPLES;

struct Named {
  const char* name;
  Model model;
};

std::vector<Named> models() { return {{"five_link_biped", fiveLinkBiped()}, {"three_link_biped", threeLinkBiped()}, {"vlip", vlip()}}; }

/// f'(0) by the 4th-order central difference (f(−2h) − 8 f(−h) + 8 f(h) − f(2h)) / 12h.
template <class F>
double derivative(F&& f, double h) {
  return (f(-2 * h) - 8 * f(-h) + 8 * f(h) - f(2 * h)) / (12 * h);
}

}  // namespace

TEST_CASE("Property: D symmetric positive definite (VLIP: stance block), T = ½ q̇ᵀDq̇", "[property][mass]") {
  for (const Named& nm : models()) {
    const char* name = nm.name;
    const Model& m = nm.model;
    INFO(name << ", " << kSamples << " samples");
    std::mt19937 rng(1001);
    Data<double> d(m);
    const bool vlip = m.stance == StanceKind::Spatial;
    double worst_asym = 0, worst_min_eig = 1, worst_T = 0, worst_rank_gap = 0;
    int failures = 0;
    for (int s = 0; s < kSamples; ++s) {
      const VectorXd q = randomConfiguration(m, rng), qd = randomVector(m.nq, rng, 3.0);
      const MatrixXd& D = massMatrix(m, d, q);
      const double scale = std::max(1.0, maxAbs(D));
      worst_asym = std::max(worst_asym, maxAbs(D - D.transpose()) / scale);
      const MatrixXd block = vlip ? MatrixXd(D(d.pinned, d.pinned)) : D;
      const Eigen::SelfAdjointEigenSolver<MatrixXd> es(block, Eigen::EigenvaluesOnly);
      const double ratio = es.eigenvalues().minCoeff() / es.eigenvalues().maxCoeff();
      worst_min_eig = std::min(worst_min_eig, ratio);
      if (!(ratio > 0)) ++failures;
      if (vlip) {
        // Rank 3: the three smallest eigenvalues of the full D vanish, the fourth does not.
        const VectorXd ev = Eigen::SelfAdjointEigenSolver<MatrixXd>(D, Eigen::EigenvaluesOnly).eigenvalues();
        worst_rank_gap = std::max(worst_rank_gap, std::abs(ev(2)) / ev(m.nq - 1));
        if (!(ev(3) > 1e-6 * ev(m.nq - 1))) ++failures;
      }
      const double T = kineticEnergy(m, d, q, qd), Tq = 0.5 * qd.dot(D * qd);
      worst_T = std::max(worst_T, std::abs(T - Tq) / std::max(1.0, Tq));
    }
    INFO("max asymmetry " << worst_asym << ", min eigenvalue ratio " << worst_min_eig << ", T error " << worst_T
                          << ", VLIP rank gap " << worst_rank_gap);
    CHECK(failures == 0);
    CHECK(worst_asym <= 1e-14);
    CHECK(worst_min_eig > 0);
    CHECK(worst_T <= 1e-12);
    CHECK(worst_rank_gap <= 1e-12);
  }
}

TEST_CASE("Property: passivity q̇ᵀ(Ḋ − 2C)q̇ = 0 and gravity power q̇ᵀG = dV/dt", "[property][passivity]") {
  for (const Named& nm : models()) {
    const char* name = nm.name;
    const Model& m = nm.model;
    INFO(name << ", " << kSamples << " samples");
    std::mt19937 rng(2002);
    Data<double> d(m);
    const double eps = 1e-4;
    double worst_passivity = 0, worst_gravity = 0;
    for (int s = 0; s < kSamples; ++s) {
      const VectorXd q = randomConfiguration(m, rng), qd = randomVector(m.nq, rng, 3.0), qdd = randomVector(m.nq, rng, 10.0);
      // dT/dt along q(t) = q + t q̇ + ½ t² q̈ (q̇(t) = q̇ + t q̈).
      const double dT = derivative(
          [&](double t) { return kineticEnergy(m, d, VectorXd(q + t * qd + 0.5 * t * t * qdd), VectorXd(qd + t * qdd)); },
          eps);
      const VectorXd tau = rnea(m, d, q, qd, qdd);
      const VectorXd G = gravityVector(m, d, q);
      const double power = qd.dot(tau - G);
      // Scale: the size of the terms that must cancel (q̇ᵀDq̈ and the quadratic velocity terms).
      const double T = kineticEnergy(m, d, q, qd);
      const double scale = std::max({1.0, std::abs(dT), std::abs(power), T * qd.norm()});
      worst_passivity = std::max(worst_passivity, std::abs(2 * (dT - power)) / scale);
      const double dV = derivative([&](double t) { return potentialEnergy(m, d, VectorXd(q + t * qd)); }, eps);
      worst_gravity = std::max(worst_gravity, std::abs(qd.dot(G) - dV) / std::max(1.0, std::abs(dV)));
    }
    INFO("max relative passivity residual " << worst_passivity << ", gravity power residual " << worst_gravity);
    // 4th-order differences with step 1e-4: truncation and round-off ~1e-10 of the scale; an error
    // in a Coriolis or gravity term shows up at O(1).
    CHECK(worst_passivity <= 1e-8);
    CHECK(worst_gravity <= 1e-8);
  }
}

TEST_CASE("Property: stance dynamics keeps p̈_1 = 0 and satisfies eq 1 (eq:full-model) with the GRF", "[property][stance]") {
  for (const Named& nm : models()) {
    const char* name = nm.name;
    const Model& m = nm.model;
    INFO(name << ", " << kSamples << " samples");
    std::mt19937 rng(3003);
    Data<double> d(m), e(m);
    double worst_pos = 0, worst_acc = 0, worst_eq1 = 0;
    int not_ok = 0;
    for (int s = 0; s < kSamples; ++s) {
      const VectorXd q = randomConfiguration(m, rng);
      VectorXd qd = randomVector(m.nq, rng, 3.0);
      for (int k : m.p1) qd(k) = 0;  // the stance foot is at rest
      const VectorXd u = randomInput(m, rng);
      if (stanceDynamics(m, d, q, qd) != Status::Ok) {
        ++not_ok;
        continue;
      }
      const VectorXd qdd = d.qdd0 + d.qdd_u * u;
      const VectorXd F = d.F0 + d.Lambda * u;
      // The contact point is at p_1 and does not accelerate.
      forwardKinematics(m, e, q);
      const Vector3d pc = pointPosition(e, m.contact);
      MatrixXd J(3, m.nq);
      pointJacobian(m, e, m.contact, J);
      const Vector3d acc = J * qdd + pointAccelerationBias(m, e, qd, m.contact);
      const double acc_scale = std::max(1.0, qdd.cwiseAbs().maxCoeff());
      if (m.stance == StanceKind::Planar) {
        worst_pos = std::max({worst_pos, std::abs(pc.x() - q(m.p1[0])), std::abs(pc.y()), std::abs(pc.z() - q(m.p1[1]))});
        worst_acc = std::max(worst_acc, acc.cwiseAbs().maxCoeff() / acc_scale);
      } else {
        for (int k = 0; k < 3; ++k) worst_pos = std::max(worst_pos, std::abs(pc(k) - q(m.p1[k])));
        worst_acc = std::max(worst_acc, acc.cwiseAbs().maxCoeff() / acc_scale);
      }
      // Eq 1: D q̈ + H − B u is zero on the pinned rows and equals F on the p_1 rows.
      VectorXd r = rnea(m, e, q, qd, qdd);
      inputMatrix(m, e, q);
      const double eq_scale = std::max({1.0, r.cwiseAbs().maxCoeff(), (e.B * u).cwiseAbs().maxCoeff()});
      r -= e.B * u;
      for (int k = 0; k < m.nc(); ++k) r(m.p1[k]) -= F(k);
      worst_eq1 = std::max(worst_eq1, r.cwiseAbs().maxCoeff() / eq_scale);
    }
    INFO("not ok " << not_ok << ", contact position " << worst_pos << ", contact acceleration " << worst_acc
                   << ", eq 1 (eq:full-model) residual " << worst_eq1);
    CHECK(not_ok == 0);
    CHECK(worst_pos <= 1e-12);
    CHECK(worst_acc <= 1e-9);
    CHECK(worst_eq1 <= 1e-9);
  }
}
