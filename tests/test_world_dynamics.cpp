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

/// Random joint velocities in [−2, 2] and accelerations in [−6, 6].
void randomMotion(const Model& m, std::mt19937& rng, VectorXd& qd, VectorXd& qdd) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  qd.resize(m.nq);
  qdd.resize(m.nq);
  for (int i = 0; i < m.nq; ++i) {
    qd(i) = u(rng);
    qdd(i) = 3 * u(rng);
  }
}

}  // namespace

TEST_CASE("World-coordinates algorithms equal the body-frame reference", "[world_dynamics]") {
  std::mt19937 rng(7);
  for (const Model& m : models()) {
    const bool is_planar = Data<double>(m).world.planar;
    // The bipeds move in the x-z plane and run the planar recursions; the 3D ones must agree too.
    CHECK(is_planar == (m.stance == StanceKind::Planar));
    for (bool planar : {true, false}) {
      if (planar && !is_planar) continue;
      INFO(m.source);
      Data<double> ref(m), w(m);
      w.world.planar = planar;
      INFO("planar recursions " << planar);
      for (double offset : {0.0, 1e3}) {
        INFO("p_1 offset " << offset);
        for (int s = 0; s < 50; ++s) {
          const VectorXd q = randomState(m, rng, offset);
          VectorXd qd, qdd;
          randomMotion(m, rng, qd, qdd);
          worldKinematics(m, w, q);
          forwardKinematics(m, ref, q);
          // The 3D recursions repeat forwardKinematics' arithmetic; the planar ones compose 2x2 rotations.
          const double pose_tol = planar ? 1e-14 : 0.0;
          for (std::size_t i = 0; i < m.bodies.size(); ++i) {
            CHECK((w.R[i] - ref.R[i]).cwiseAbs().maxCoeff() <= pose_tol);
            CHECK((w.p[i] - ref.p[i]).cwiseAbs().maxCoeff() <= pose_tol * (1 + offset));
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
    const double th = vc.theta_plus + (0.05 + 0.9 * (u(rng) + 1) / 2) * vc.phaseSpan();
    const double thd = 1.0 + 0.3 * u(rng);
    VectorXd sigma(vc.size()), u_free = VectorXd::Zero(m.nu());
    for (int i = 0; i < vc.size(); ++i) sigma(i) = 0.05 * u(rng);
    u_free(m.nu() - 1) = 20 * u(rng);  // the torso thruster, a free input
    ws.zd.q.setZero();
    ManifoldPoint p;
    REQUIRE(restrictionDynamics(m, vc, g, ws, th, thd, sigma, u_free, p) == Status::Ok);
    const MatrixXd D = massMatrix(m, ref, ws.zd.q);
    const MatrixXd B = inputMatrix(m, ref, ws.zd.q);
    const VectorXd Dnu = D * ws.zd.nu;
    const VectorXd bias = rnea(m, ref, ws.zd.q, ws.zd.nu, ws.zd.dnu, 0.0);
    const VectorXd G = gravityVector(m, ref, ws.zd.q);
    VectorXd uf = u_free;
    for (int k : g.control_inputs) uf(k) = 0;
    const VectorXd Bu = B * uf;
    const double alpha = ws.zd.bstar.dot(Dnu(P)), beta1 = ws.zd.bstar.dot(bias(P)), beta2 = ws.zd.bstar.dot(G(P));
    const double thrust = ws.zd.bstar.dot(Bu(P));
    CHECK(p.alpha == Approx(alpha).epsilon(1e-10));
    CHECK(p.beta1 == Approx(beta1).epsilon(1e-10));
    CHECK(p.beta2 == Approx(beta2).epsilon(1e-10));
    CHECK(p.thrust == Approx(thrust).margin(1e-10));
    const double dd = (-beta1 * thd * thd - beta2 + thrust) / alpha;
    CHECK(p.ddtheta == Approx(dd).epsilon(1e-10));
    VectorXd ddq = ws.zd.nu * dd + ws.zd.dnu * thd * thd;
    for (int k : m.p1) ddq(k) = 0;
    const VectorXd tau = rnea(m, ref, ws.zd.q, VectorXd(ws.zd.nu * thd), ddq);
    // Manifold inputs reproduce the pinned rows of eq 1 (eq:full-model); the GRF are its p_1 rows.
    const VectorXd r = tau - B * ws.u;
    CHECK(VectorXd(r(P)).cwiseAbs().maxCoeff() <= 1e-9 * scaleOf(tau));
    for (int c = 0; c < m.nc(); ++c) CHECK(ws.zd.F(c) == Approx(r(m.p1[c])).margin(1e-9 * scaleOf(tau)));
  }
}

TEST_CASE("Planar recursions equal the 3D ones with fixed rotations and offsets in the plane", "[world_dynamics]") {
  // The shipped bipeds have no fixed rotations: give every joint pre and post rotations about y,
  // offsets (also along y, which the plane ignores) and the COMs out-of-plane components.
  Model m = fiveLinkBiped();
  const auto Ry = [](double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); };
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    Joint& j = m.bodies[i].joint;
    j.pre.R = Ry(0.3 + 0.1 * double(i)) * j.pre.R;
    j.post.R = j.post.R * Ry(-0.2 * double(i));
    j.pre.p += Eigen::Vector3d(0.01, 0.02 * double(i), -0.03);
    j.post.p += Eigen::Vector3d(-0.02, 0.01, 0.04);
    m.bodies[i].com.y() += 0.05;
    // The motion subspace in the body frame follows post (as the loader computes it).
    const Transform inv = j.post.inverse();
    const Eigen::Vector3d axis = j.type == JointType::Revolute ? j.axis : Eigen::Vector3d::Zero();
    m.bodies[i].S.head<3>() = inv.R * axis;
    m.bodies[i].S.tail<3>() = inv.R * (j.axis - axis) + inv.p.cross(inv.R * axis);
  }
  m.thrusters.push_back({"test_thruster", {3, Eigen::Vector3d(0.1, 0.05, -0.2)}, Eigen::Vector3d(0.6, 0.0, 0.8), 10.0, true});
  Data<double> planar(m), full(m);
  REQUIRE(planar.world.planar);
  full.world.planar = false;
  std::mt19937 rng(11);
  for (int s = 0; s < 50; ++s) {
    const VectorXd q = randomState(m, rng, s % 2 ? 0.0 : 50.0);
    VectorXd qd, qdd;
    randomMotion(m, rng, qd, qdd);
    worldKinematics(m, planar, q);
    worldKinematics(m, full, q);
    for (std::size_t i = 0; i < m.bodies.size(); ++i) {
      CHECK((planar.R[i] - full.R[i]).cwiseAbs().maxCoeff() <= 1e-14);
      CHECK((planar.p[i] - full.p[i]).cwiseAbs().maxCoeff() <= 1e-12);
    }
    const MatrixXd D = worldMassMatrix(m, full);
    CHECK((worldMassMatrix(m, planar) - D).cwiseAbs().maxCoeff() <= 1e-12 * scaleOf(D));
    const MatrixXd B = worldInputMatrix(m, full);
    CHECK((worldInputMatrix(m, planar) - B).cwiseAbs().maxCoeff() <= 1e-12 * scaleOf(B));
    VectorXd t1(m.nq), t2(m.nq), a1(m.nq), a2(m.nq), b1(m.nq), b2(m.nq);
    worldRnea(m, full, qd, qdd, 0.7, t1);
    worldRnea(m, planar, qd, qdd, 0.7, t2);
    CHECK((t2 - t1).cwiseAbs().maxCoeff() <= 1e-11 * scaleOf(t1));
    worldRestrictionTerms(m, full, qd, qdd, a1, b1, t1);
    worldRestrictionTerms(m, planar, qd, qdd, a2, b2, t2);
    CHECK((a2 - a1).cwiseAbs().maxCoeff() <= 1e-12 * scaleOf(a1));
    CHECK((b2 - b1).cwiseAbs().maxCoeff() <= 1e-11 * scaleOf(b1));
    CHECK((t2 - t1).cwiseAbs().maxCoeff() <= 1e-12 * scaleOf(t1));
  }
  // Any joint or fixed rotation out of the plane makes the model spatial.
  Model tilted = m;
  tilted.bodies[2].joint.post.R = Eigen::AngleAxisd(1e-3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  CHECK_FALSE(Data<double>(tilted).world.planar);
  Model skew = m;
  skew.bodies[3].joint.axis = Eigen::Vector3d(0.1, 1.0, 0.0).normalized();
  CHECK_FALSE(Data<double>(skew).world.planar);
  CHECK_FALSE(Data<double>(vlip()).world.planar);
}
