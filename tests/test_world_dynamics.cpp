// The fast world-coordinates algorithms (model/world_dynamics.hpp) against the reference
// body-frame ones (model/dynamics.hpp, themselves checked against KDL in test_kdl.cpp), and the
// hot-path users built on them (stanceDynamics, restrictionDynamics) against the direct formulas,
// on random states of the three shipped models, near and far from the world origin.
#include <catch2/catch.hpp>

#include <random>

#include "primer/hzd/gait.hpp"
#include "primer/hzd/zero_dynamics.hpp"
#include "primer/model/robots.hpp"
#include "primer/model/world_dynamics.hpp"
#include "random_states.hpp"

using namespace primer;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using namespace primer::test;

namespace {

/// A random configuration with p_1 moved by p1_offset (far from the world origin when large).
VectorXd randomState(const Model& m, std::mt19937& rng, double p1_offset) {
  VectorXd q = randomConfiguration(m, rng);
  for (int k : m.p1) q(k) += p1_offset;
  return q;
}

std::vector<Model> models() { return {vlip(), threeLinkBiped(), fiveLinkBiped()}; }

}  // namespace

TEST_CASE("World-coordinates algorithms equal the body-frame reference", "[world_dynamics]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (const Model& m : models()) {
    INFO(m.source);
    Data<double> ref(m), w(m);
    for (double offset : {0.0, 1e3}) {
      INFO("p_1 offset " << offset);
      for (int s = 0; s < 50; ++s) {
        const VectorXd q = randomState(m, rng, offset);
        VectorXd qd(m.nq), qdd(m.nq);
        for (int i = 0; i < m.nq; ++i) {
          qd(i) = u(rng);
          qdd(i) = 3 * u(rng);
        }
        worldKinematics(m, w, q);
        forwardKinematics(m, ref, q);
        for (std::size_t i = 0; i < m.bodies.size(); ++i) {
          CHECK((w.R[i] - ref.R[i]).cwiseAbs().maxCoeff() == 0.0);  // same arithmetic
          CHECK((w.p[i] - ref.p[i]).cwiseAbs().maxCoeff() == 0.0);
        }
        const MatrixXd D = massMatrix(m, ref, q);
        CHECK((worldMassMatrix(m, w) - D).cwiseAbs().maxCoeff() <= 1e-12 * scaleOf(D));
        const MatrixXd B = inputMatrix(m, ref, q);
        CHECK((worldInputMatrix(m, w) - B).cwiseAbs().maxCoeff() <= 1e-12 * scaleOf(B));
        VectorXd tau(m.nq), G(m.nq);
        for (double gs : {0.0, 1.0, 0.3}) {
          const VectorXd t = rnea(m, ref, q, qd, qdd, gs);
          worldRnea(m, w, qd, qdd, gs, tau);
          CHECK((tau - t).cwiseAbs().maxCoeff() <= 1e-11 * scaleOf(t));
        }
        // The restriction dynamics' three inverse dynamics in one pass: D qd, D qdd + C(q, qd) qd, G.
        VectorXd Dqd(m.nq), bias(m.nq);
        worldRestrictionTerms(m, w, qd, qdd, Dqd, bias, G);
        const VectorXd g = gravityVector(m, ref, q), Dq = D * qd, b = rnea(m, ref, q, qd, qdd, 0.0);
        CHECK((G - g).cwiseAbs().maxCoeff() <= 1e-12 * scaleOf(g));
        CHECK((Dqd - Dq).cwiseAbs().maxCoeff() <= 1e-12 * scaleOf(Dq));
        CHECK((bias - b).cwiseAbs().maxCoeff() <= 1e-11 * scaleOf(b));
      }
    }
  }
}

TEST_CASE("stanceDynamics equals the direct formulas from D, H, B", "[world_dynamics]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Model& m : models()) {
    INFO(m.source);
    Data<double> ref(m), d(m);
    const auto& P = d.pinned;
    for (int s = 0; s < 30; ++s) {
      const VectorXd q = randomState(m, rng, 0.5);
      VectorXd qd(m.nq);
      for (int i = 0; i < m.nq; ++i) qd(i) = u(rng);
      REQUIRE(stanceDynamics(m, d, q, qd) == Status::Ok);
      const MatrixXd D = massMatrix(m, ref, q);
      const VectorXd H = nonlinearEffects(m, ref, q, qd);
      const MatrixXd B = inputMatrix(m, ref, q);
      const MatrixXd Dpp = D(P, P);
      const VectorXd qdd0 = Dpp.llt().solve(-VectorXd(H(P)));
      const MatrixXd qddu = Dpp.llt().solve(MatrixXd(B(P, Eigen::all)));
      VectorXd F0 = H(m.p1);
      F0 += D(m.p1, P) * qdd0;
      MatrixXd Lambda = -B(m.p1, Eigen::all);
      Lambda += D(m.p1, P) * qddu;
      CHECK((VectorXd(d.qdd0(P)) - qdd0).cwiseAbs().maxCoeff() <= 1e-10 * scaleOf(qdd0));
      CHECK((MatrixXd(d.qdd_u(P, Eigen::all)) - qddu).cwiseAbs().maxCoeff() <= 1e-10 * scaleOf(qddu));
      CHECK((d.F0 - F0).cwiseAbs().maxCoeff() <= 1e-10 * scaleOf(F0));
      CHECK((d.Lambda - Lambda).cwiseAbs().maxCoeff() <= 1e-10 * scaleOf(Lambda));
    }
  }
}

TEST_CASE("restrictionDynamics equals its definition by two inverse dynamics", "[world_dynamics]") {
  // Reference: α = B* D ν, β_1 = B* RNEA(q, ν, ν', no gravity), β_2 = B* G, then the manifold
  // input and GRF from a second full inverse dynamics at (q, ν θ̇, ν θ̈ + ν' θ̇²).
  const Model m = fiveLinkBiped();
  const Gait gait = loadGait(modelPath("five_link_gait.txt"), m);
  const VirtualConstraints& vc = gait.vc;
  const ControllerGains& g = gait.gains;
  HzdData ws(m, vc.size());
  Data<double> ref(m);
  const auto& P = ref.pinned;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int s = 0; s < 40; ++s) {
    const double th = vc.theta_plus + (0.05 + 0.9 * (u(rng) + 1) / 2) * vc.dtheta();
    const double thd = 1.0 + 0.3 * u(rng);
    VectorXd sigma(vc.size()), u_free = VectorXd::Zero(m.nu());
    for (int i = 0; i < vc.size(); ++i) sigma(i) = 0.05 * u(rng);
    u_free(m.nu() - 1) = 20 * u(rng);  // the torso thruster, a free input
    ws.q.setZero();
    ManifoldPoint p;
    REQUIRE(restrictionDynamics(m, vc, g, ws, th, thd, sigma, u_free, p) == Status::Ok);
    const MatrixXd D = massMatrix(m, ref, ws.q);
    const MatrixXd B = inputMatrix(m, ref, ws.q);
    const VectorXd Dnu = D * ws.nu;
    const VectorXd bias = rnea(m, ref, ws.q, ws.nu, ws.dnu, 0.0);
    const VectorXd G = gravityVector(m, ref, ws.q);
    VectorXd uf = u_free;
    for (int k : g.control_inputs) uf(k) = 0;
    const VectorXd Bu = B * uf;
    const double alpha = ws.bstar.dot(Dnu(P)), beta1 = ws.bstar.dot(bias(P)), beta2 = ws.bstar.dot(G(P));
    const double thrust = ws.bstar.dot(Bu(P));
    CHECK(p.alpha == Approx(alpha).epsilon(1e-10));
    CHECK(p.beta1 == Approx(beta1).epsilon(1e-10));
    CHECK(p.beta2 == Approx(beta2).epsilon(1e-10));
    CHECK(p.thrust == Approx(thrust).margin(1e-10));
    const double dd = (-beta1 * thd * thd - beta2 + thrust) / alpha;
    CHECK(p.ddtheta == Approx(dd).epsilon(1e-10));
    VectorXd ddq = ws.nu * dd + ws.dnu * thd * thd;
    for (int k : m.p1) ddq(k) = 0;
    const VectorXd tau = rnea(m, ref, ws.q, VectorXd(ws.nu * thd), ddq);
    // Manifold inputs reproduce the pinned rows of eq 1; the GRF are its p_1 rows.
    const VectorXd r = tau - B * ws.u;
    CHECK(VectorXd(r(P)).cwiseAbs().maxCoeff() <= 1e-9 * scaleOf(tau));
    for (int c = 0; c < m.nc(); ++c) CHECK(ws.F(c) == Approx(r(m.p1[c])).margin(1e-9 * scaleOf(tau)));
  }
}
