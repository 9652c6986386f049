#include <catch2/catch.hpp>

#include "hzd_fixtures.hpp"

using namespace primer;
using Catch::Matchers::WithinAbs;

namespace {
std::vector<test::Setup> allSetups(std::mt19937& rng) {
  return {test::fiveLink(rng), test::threeLink(rng), test::vlipSetup(rng)};
}
}  // namespace

TEST_CASE("Bezier endpoint and derivative identities", "[hzd][bezier]") {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int M = 1; M <= 7; ++M) {
    Eigen::MatrixXd a(3, M + 1);
    for (int i = 0; i < a.size(); ++i) a(i) = u(rng);
    Eigen::VectorXd b(3), db(3), ddb(3);
    bezier(a, 0.0, b, db, ddb);
    CHECK((b - a.col(0)).norm() < 1e-14);
    CHECK((db - M * (a.col(1) - a.col(0))).norm() < 1e-12);
    bezier(a, 1.0, b, db, ddb);
    CHECK((b - a.col(M)).norm() < 1e-14);
    CHECK((db - M * (a.col(M) - a.col(M - 1))).norm() < 1e-12);
    // Derivatives against central differences at interior points.
    for (double s : {0.13, 0.5, 0.87}) {
      const double h = 1e-5;
      Eigen::VectorXd bp(3), bm(3), dbp(3), dbm(3), t(3);
      bezier(a, s + h, bp, dbp, t);
      bezier(a, s - h, bm, dbm, t);
      bezier(a, s, b, db, ddb);
      CHECK((db - (bp - bm) / (2 * h)).norm() < 1e-7 * (1 + db.norm()));
      CHECK((ddb - (dbp - dbm) / (2 * h)).norm() < 1e-6 * (1 + ddb.norm()));
    }
  }
}

TEST_CASE("Restriction dynamics equal the full closed loop on the manifold", "[hzd][zero]") {
  std::mt19937 rng(7);
  for (auto& s : allSetups(rng)) {
    const Model& m = s.model;
    s.vc.validate(m);
    HzdData rd(m, s.vc.size()), cl(m, s.vc.size());
    std::uniform_real_distribution<double> th(s.vc.theta_plus, s.vc.theta_minus), dth(0.2, 2.0),
        sig(-0.05, 0.05);
    const Eigen::VectorXd u_free = Eigen::VectorXd::Zero(m.nu());
    for (int k = 0; k < 100; ++k) {
      Eigen::VectorXd sigma(s.vc.size());
      for (int i = 0; i < sigma.size(); ++i) sigma(i) = k % 2 ? sig(rng) : 0.0;
      ManifoldPoint p;
      REQUIRE(restrictionDynamics(m, s.vc, s.gains, rd, th(rng), dth(rng), sigma, u_free, p) ==
              Status::Ok);
      // Full model on the same state: with the state on Γ_σ and ω = −K_d⁻¹ K_p σ the commanded
      // output acceleration is zero, i.e. the state stays on the deformed manifold.
      const Eigen::VectorXd omega = -s.gains.Kd.inverse() * s.gains.Kp * sigma;
      REQUIRE(ioLinearizingControl(m, s.vc, s.gains, cl, rd.zd.q, rd.zd.dq, omega, u_free) == Status::Ok);
      const Data<double>& d = cl.model;
      const Eigen::VectorXd ddq = d.qdd0 + d.qdd_u * cl.u;
      const double ddtheta_full = s.vc.phase.dot(ddq);
      CHECK_THAT(ddtheta_full, WithinAbs(p.ddtheta, 1e-8 * (1 + std::abs(p.ddtheta))));
      // Inputs and GRF on the manifold are the closed loop's.
      CHECK((cl.u - rd.u).norm() < 1e-7 * (1 + cl.u.norm()));
      const Eigen::VectorXd F = d.F0 + d.Lambda * cl.u;
      CHECK((F - rd.zd.F).norm() < 1e-7 * (1 + F.norm()));
    }
  }
}

TEST_CASE("The decoupling matrix' condition estimate: Eigen's rcond(), exact for 2 x 2", "[hzd][rcond]") {
  // ioLinearizingControl refuses L_gL_fh when this is at most ControllerGains::min_rcond.
  const Model m = vlip();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n : {2, 3, 4}) {
    RcondWorkspace ws(n);
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::MatrixXd A(n, n);
      for (int i = 0; i < A.size(); ++i) A(i) = u(rng) * std::pow(10.0, 3 * u(rng));
      const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A);
      const double rc = rcondEstimate(A, lu, ws);
      if (n == 2) {
        const double exact = 1.0 / (A.cwiseAbs().colwise().sum().maxCoeff() *
                                    A.inverse().cwiseAbs().colwise().sum().maxCoeff());
        CHECK(rc == Approx(exact).epsilon(1e-10));
        CHECK(rc <= lu.rcond() * (1 + 1e-12));  // Higham's estimate bounds ‖A⁻¹‖₁ from below
      } else {
        CHECK(rc == Approx(lu.rcond()).epsilon(1e-12));
      }
    }
  }
  RcondWorkspace ws(2);
  Eigen::MatrixXd S(2, 2);
  S << 1, 2, 2, 4;  // rank 1
  CHECK(rcondEstimate(S, Eigen::PartialPivLU<Eigen::MatrixXd>(S), ws) == 0.0);
  // Two equal rows of a 4 x 4 give an exact zero pivot; Eigen's estimate can stay positive there.
  RcondWorkspace ws4(4);
  Eigen::MatrixXd T(4, 4);
  T << 2, -1, 3, 0.5, 1, 4, -2, 1, 1, 4, -2, 1, 0.3, 2, 1, -1;
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu4(T);
  REQUIRE(lu4.matrixLU()(3, 3) == 0.0);
  CHECK(rcondEstimate(T, lu4, ws4) == 0.0);
}
