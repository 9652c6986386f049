// Physics tests of the model layer (model/dynamics.hpp, model/stance.hpp, model/kinematics.hpp,
// integrate/rk4.hpp) on the three shipped models. Every check is a physical invariant or a comparison
// with an independent computation (finite differences, AutoDiff, closed forms, Newton's laws);
// no number is copied from a run. Random states come from std::mt19937 with fixed seeds.
//
// Tolerances used below (and why):
//  - exact identities evaluated in double (symmetry, residuals of linear solves, Newton's law,
//    Euler-Lagrange with AutoDiff derivatives): 1e-9 relative to the size of the terms;
//  - central finite differences with step 1e-6: 1e-6 relative (truncation ~1e-12, round-off
//    ~1e-10 of the entries' scale);
//  - RK4 energy drift over 5 s at 1 kHz: 1e-6 of the energy scale of the motion.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

#include "primer/model/christoffel.hpp"

#include "primer/model/dynamics.hpp"
#include "primer/model/robots.hpp"
#include "primer/model/stance.hpp"
#include "primer/integrate/rk4.hpp"
#include "random_states.hpp"

using namespace primer;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
using namespace primer::test;

namespace {

struct NamedModel {
  std::string name;
  Model model;
};

const std::vector<NamedModel>& allModels() {
  static const std::vector<NamedModel> models{
      {"five_link_biped", fiveLinkBiped()}, {"three_link_biped", threeLinkBiped()}, {"vlip", vlip()}};
  return models;
}

bool isVlip(const Model& m) { return m.stance == StanceKind::Spatial; }

/// A stance velocity: random, with ṗ_1 = 0.
VectorXd randomStanceVelocity(const Model& m, std::mt19937& rng, double scale) {
  VectorXd qd = randomVector(m.nq, rng, scale);
  for (int k : m.p1) qd(k) = 0;
  return qd;
}

MatrixXd massMatrixAt(const Model& m, const VectorXd& q) {
  Data<double> d(m);
  return massMatrix(m, d, q);
}

/// Contact force F (nc entries) as a world 3-vector.
Vector3d contactForceWorld(const Model& m, const VectorXd& F) {
  if (m.stance == StanceKind::Planar) return Vector3d(F(0), 0, F(1));
  return Vector3d(F(0), F(1), F(2));
}

/// Selector S_p1 (nc x nq) of the p_1 coordinates.
MatrixXd p1Selector(const Model& m) {
  MatrixXd S = MatrixXd::Zero(m.nc(), m.nq);
  for (int k = 0; k < m.nc(); ++k) S(k, m.p1[k]) = 1;
  return S;
}

/// Sum of the thruster forces in world coordinates for u = [u_act; u_thrust].
Vector3d totalThrust(const Model& m, const VectorXd& q, const VectorXd& u) {
  Data<double> d(m);
  forwardKinematics(m, d, q);
  Vector3d f = Vector3d::Zero();
  const int na = int(m.actuators.size());
  for (int t = 0; t < int(m.thrusters.size()); ++t)
    f += u(na + t) * (d.R[m.thrusters[t].at.body] * m.thrusters[t].direction);
  return f;
}

/// Centre-of-mass acceleration from q̈ by summing body COM point accelerations J q̈ + J̇ q̇.
Vector3d comAcceleration(const Model& m, const VectorXd& q, const VectorXd& qd, const VectorXd& qdd) {
  Data<double> d(m);
  forwardKinematics(m, d, q);
  MatrixXd J(3, m.nq);
  Vector3d acc = Vector3d::Zero();
  for (int i = 0; i < int(m.bodies.size()); ++i) {
    if (m.bodies[i].mass <= 0) continue;
    const BodyPoint c{i, m.bodies[i].com};
    pointJacobian(m, d, c, J);
    acc += m.bodies[i].mass * (J * qdd + pointAccelerationBias(m, d, qd, c));
  }
  return acc / m.totalMass();
}

struct ComState {
  Vector3d c, v;
};

/// Centre of mass position and velocity, from the body COM points.
ComState comState(const Model& m, const VectorXd& q, const VectorXd& qd) {
  Data<double> d(m);
  forwardKinematics(m, d, q);
  forwardVelocities(m, d, qd);
  ComState s{Vector3d::Zero(), Vector3d::Zero()};
  for (int i = 0; i < int(m.bodies.size()); ++i) {
    const BodyPoint c{i, m.bodies[i].com};
    s.c += m.bodies[i].mass * pointPosition(d, c);
    s.v += m.bodies[i].mass * pointVelocity(d, c);
  }
  s.c /= m.totalMass();
  s.v /= m.totalMass();
  return s;
}

/// Angular momentum about the centre of mass, world coordinates, from each body's COM velocity,
/// world angular velocity and rotational inertia about its COM.
Vector3d angularMomentumAboutCom(const Model& m, const VectorXd& q, const VectorXd& qd) {
  Data<double> d(m);
  forwardKinematics(m, d, q);
  forwardVelocities(m, d, qd);
  const Vector3d c = centerOfMass(m, d);
  Vector3d L = Vector3d::Zero();
  for (int i = 0; i < int(m.bodies.size()); ++i) {
    const Body& b = m.bodies[i];
    const BodyPoint ci{i, b.com};
    const Vector3d w = d.R[i] * d.v[i].head<3>();
    const Eigen::Matrix3d Iw = d.R[i] * b.inertia_com * d.R[i].transpose();
    L += Iw * w + b.mass * (pointPosition(d, ci) - c).cross(pointVelocity(d, ci));
  }
  return L;
}

double deriv(const AD& x, int i) { return x.derivatives().size() ? x.derivatives()(i) : 0.0; }

/// AutoDiff vector with value v and derivative seeds e_{offset+i} out of n.
VecX<AD> seeded(const VectorXd& v, int n, int offset) {
  VecX<AD> a(v.size());
  for (int i = 0; i < v.size(); ++i) a(i) = AD(v(i), n, offset + i);
  return a;
}

VecX<AD> constantAD(const VectorXd& v, int n) {
  VecX<AD> a(v.size());
  for (int i = 0; i < v.size(); ++i) a(i) = AD(v(i), VectorXd::Zero(n));
  return a;
}

MatrixXd values(const MatX<AD>& A) {
  MatrixXd V(A.rows(), A.cols());
  for (int r = 0; r < A.rows(); ++r)
    for (int c = 0; c < A.cols(); ++c) V(r, c) = A(r, c).value();
  return V;
}

/// Column i of the derivative: dA/dx_i.
MatrixXd derivative(const MatX<AD>& A, int i) {
  MatrixXd V(A.rows(), A.cols());
  for (int r = 0; r < A.rows(); ++r)
    for (int c = 0; c < A.cols(); ++c) V(r, c) = deriv(A(r, c), i);
  return V;
}

/// Free-flight accelerations: the full, unconstrained D q̈ + H = 0 over all coordinates.
/// For the VLIP D has rank 3 (one point mass in six coordinates: the massless leg and foot do not
/// determine θ̈, L̈, p̈_1 separately); the system is consistent (H lies in the range of D) and we
/// take its minimum-norm solution, which moves the mass exactly as the unique physical solution.
struct FreeFlight {
  const Model& m;
  Data<double> d;
  Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod;
  explicit FreeFlight(const Model& model) : m(model), d(model), cod(model.nq, model.nq) {
    cod.setThreshold(1e-10);
  }
  void operator()(double, const VectorXd& x, VectorXd& dx) {
    const int n = m.nq;
    massMatrix(m, d, x.head(n));
    nonlinearEffects(m, d, x.head(n), x.tail(n));
    dx.head(n) = x.tail(n);
    if (isVlip(m)) {
      cod.compute(d.D);
      dx.tail(n) = cod.solve(-d.H);
    } else {
      dx.tail(n) = d.D.llt().solve(-d.H);
    }
  }
};

/// Pinned stance: q̈ = qdd0 + qdd_u u(q, q̇) with the contact point fixed (p̈_1 = 0).
template <class Control>
struct Pinned {
  const Model& m;
  Data<double> d;
  Control control;
  Pinned(const Model& model, Control c) : m(model), d(model), control(c) {}
  void operator()(double, const VectorXd& x, VectorXd& dx) {
    const int n = m.nq;
    const VectorXd q = x.head(n), qd = x.tail(n);
    const Status s = stanceDynamics(m, d, q, qd);
    if (s != Status::Ok) throw Error(std::string("stanceDynamics failed: ") + toString(s));
    dx.head(n) = qd;
    dx.tail(n) = d.qdd0 + d.qdd_u * control(q, qd);
  }
};

Model withoutGravity(const Model& m) {
  Model z = m;
  z.gravity.setZero();
  return z;
}

}  // namespace

// --------------------------------------------------------------------------------------------
TEST_CASE("mass matrix is symmetric and positive definite", "[dynamics][mass]") {
  std::mt19937 rng(20240601);
  for (const auto& [name, m] : allModels()) {
    INFO(name);
    Data<double> d(m);
    double worst_asym = 0, worst_min_eig = std::numeric_limits<double>::infinity();
    for (int s = 0; s < 1000; ++s) {
      const VectorXd q = randomConfiguration(m, rng);
      const MatrixXd D = massMatrix(m, d, q);
      worst_asym = std::max(worst_asym, maxAbs(D - D.transpose()) / scaleOf(D));
      if (!isVlip(m)) {
        // Rigid bodies in the plane, coordinates [joints; p_1; pitch] parametrise the planar
        // configuration space globally: D is positive definite everywhere.
        const Eigen::SelfAdjointEigenSolver<MatrixXd> es(D);
        worst_min_eig = std::min(worst_min_eig, es.eigenvalues().minCoeff() / es.eigenvalues().maxCoeff());
      } else {
        // VLIP: a point mass in six coordinates, so the full D is positive semi-definite of rank
        // exactly 3; positive definiteness holds for the stance block (θ, L, φ) away from θ = 0.
        const Eigen::SelfAdjointEigenSolver<MatrixXd> es(D);
        const VectorXd ev = es.eigenvalues();  // ascending
        const double top = ev(m.nq - 1);
        CHECK(std::abs(ev(0)) <= 1e-12 * top);
        CHECK(std::abs(ev(2)) <= 1e-12 * top);
        CHECK(ev(3) > 1e-6 * top);
        Data<double> dd(m);
        const MatrixXd Dpp = D(dd.pinned, dd.pinned);
        const Eigen::SelfAdjointEigenSolver<MatrixXd> ep(Dpp);
        worst_min_eig = std::min(worst_min_eig, ep.eigenvalues().minCoeff() / ep.eigenvalues().maxCoeff());
      }
    }
    CHECK(worst_asym <= 1e-14);
    CHECK(worst_min_eig > 0);
  }
}

TEST_CASE("VLIP mass matrix equals the point-mass closed form m JᵀJ", "[dynamics][mass][vlip]") {
  // Mass position x = p1 + L (sinθ cosφ, sinθ sinφ, cosθ) (heading φ about world z, then the
  // pendulum θ about the rotated y axis, then the leg along the rotated z axis).
  const Model& m = allModels()[2].model;
  const int th = m.coordinate("pendulum"), L = m.coordinate("leg"), ph = m.coordinate("heading");
  const double mass = m.totalMass();
  std::mt19937 rng(7);
  Data<double> d(m);
  for (int s = 0; s < 200; ++s) {
    const VectorXd q = randomConfiguration(m, rng);
    const double t = q(th), l = q(L), p = q(ph);
    MatrixXd J = MatrixXd::Zero(3, m.nq);
    J.col(th) = l * Vector3d(std::cos(t) * std::cos(p), std::cos(t) * std::sin(p), -std::sin(t));
    J.col(L) = Vector3d(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
    J.col(ph) = l * std::sin(t) * Vector3d(-std::sin(p), std::cos(p), 0);
    for (int k = 0; k < 3; ++k) J(k, m.p1[k]) = 1;
    const MatrixXd D = massMatrix(m, d, q);
    INFO("q = " << q.transpose());
    REQUIRE(maxAbs(D - mass * J.transpose() * J) <= 1e-12 * scaleOf(D));
    // Stance block: m diag(L², 1, L² sin²θ); its smallest eigenvalue vanishes at θ = 0.
    CHECK(D(ph, ph) == Approx(mass * l * l * std::sin(t) * std::sin(t)).epsilon(1e-12));
  }
}

TEST_CASE("kinetic energy is ½ q̇ᵀ D q̇ and G is the gradient of the potential energy", "[dynamics]") {
  std::mt19937 rng(11);
  for (const auto& [name, m] : allModels()) {
    INFO(name);
    Data<double> d(m);
    for (int s = 0; s < 200; ++s) {
      const VectorXd q = randomConfiguration(m, rng);
      const VectorXd qd = randomVector(m.nq, rng, 2.0);
      const MatrixXd D = massMatrix(m, d, q);
      const double T = kineticEnergy(m, d, q, qd);
      REQUIRE(T == Approx(0.5 * qd.dot(D * qd)).epsilon(1e-12).margin(1e-12));
      const VectorXd G = gravityVector(m, d, q);
      VectorXd grad(m.nq);
      const double eps = 1e-6;
      for (int i = 0; i < m.nq; ++i) {
        VectorXd qp = q, qm = q;
        qp(i) += eps;
        qm(i) -= eps;
        grad(i) = (potentialEnergy(m, d, qp) - potentialEnergy(m, d, qm)) / (2 * eps);
      }
      INFO("G = " << G.transpose() << "\n∇V = " << grad.transpose());
      REQUIRE(maxAbs(G - grad) <= 1e-6 * scaleOf(G));
    }
  }
}

TEST_CASE("Ḋ − 2C is skew-symmetric and C q̇ + G reproduces H", "[dynamics][coriolis]") {
  std::mt19937 rng(12);
  for (const auto& [name, m] : allModels()) {
    INFO(name);
    Data<double> d(m);
    for (int s = 0; s < 100; ++s) {
      const VectorXd q = randomConfiguration(m, rng);
      const VectorXd qd = randomVector(m.nq, rng, 2.0);
      // Ḋ by central differences along q̇ (independent of the AutoDiff inside coriolisMatrix).
      const double eps = 1e-6;
      const MatrixXd Ddot =
          (massMatrixAt(m, q + eps * qd) - massMatrixAt(m, q - eps * qd)) / (2 * eps);
      const MatrixXd C = coriolisMatrix(m, q, qd);
      const MatrixXd N = Ddot - 2 * C;
      INFO("Ḋ − 2C = \n" << N);
      REQUIRE(maxAbs(N + N.transpose()) <= 1e-6 * scaleOf(Ddot));
      // The Christoffel-based C against recursive Newton-Euler.
      const VectorXd H = nonlinearEffects(m, d, q, qd);
      const VectorXd G = gravityVector(m, d, q);
      REQUIRE(maxAbs(C * qd + G - H) <= 1e-9 * scaleOf(H));
    }
  }
}

TEST_CASE("D, H and G with AutoDiff: same values, derivatives match finite differences",
          "[dynamics][autodiff]") {
  std::mt19937 rng(13);
  for (const auto& [name, m] : allModels()) {
    INFO(name);
    const int n = m.nq;
    Data<double> d(m);
    Data<AD> da(m);
    for (int s = 0; s < 30; ++s) {
      const VectorXd q = randomConfiguration(m, rng);
      const VectorXd qd = randomVector(n, rng, 2.0);
      const double eps = 1e-6;

      // D(q): values and ∂D/∂q_i against central differences.
      const MatrixXd D = massMatrix(m, d, q);
      massMatrix(m, da, seeded(q, n, 0));
      REQUIRE(maxAbs(values(da.D) - D) <= 1e-12 * scaleOf(D));
      std::vector<MatrixXd> dD(n);
      for (int i = 0; i < n; ++i) {
        VectorXd qp = q, qm = q;
        qp(i) += eps;
        qm(i) -= eps;
        const MatrixXd fd = (massMatrixAt(m, qp) - massMatrixAt(m, qm)) / (2 * eps);
        dD[i] = derivative(da.D, i);
        INFO("∂D/∂q_" << i << " AD\n" << dD[i] << "\nFD\n" << fd);
        REQUIRE(maxAbs(dD[i] - fd) <= 1e-6 * scaleOf(D));
      }

      // H(q, q̇): derivatives with respect to [q; q̇].
      const VectorXd H = nonlinearEffects(m, d, q, qd);
      nonlinearEffects(m, da, seeded(q, 2 * n, 0), seeded(qd, 2 * n, n));
      const MatrixXd Hv = values(da.H);
      REQUIRE(maxAbs(Hv - H) <= 1e-12 * scaleOf(H));
      MatrixXd dHdq(n, n), dHdqd(n, n);
      for (int i = 0; i < n; ++i) {
        dHdq.col(i) = derivative(da.H, i);
        dHdqd.col(i) = derivative(da.H, n + i);
      }
      MatrixXd fdq(n, n), fdqd(n, n);
      for (int i = 0; i < n; ++i) {
        VectorXd qp = q, qm = q, vp = qd, vm = qd;
        qp(i) += eps;
        qm(i) -= eps;
        vp(i) += eps;
        vm(i) -= eps;
        // (copies: the algorithms return references into d)
        const VectorXd Hqp = nonlinearEffects(m, d, qp, qd), Hqm = nonlinearEffects(m, d, qm, qd);
        const VectorXd Hvp = nonlinearEffects(m, d, q, vp), Hvm = nonlinearEffects(m, d, q, vm);
        fdq.col(i) = (Hqp - Hqm) / (2 * eps);
        fdqd.col(i) = (Hvp - Hvm) / (2 * eps);
      }
      REQUIRE(maxAbs(dHdq - fdq) <= 1e-6 * scaleOf(H));
      REQUIRE(maxAbs(dHdqd - fdqd) <= 1e-6 * scaleOf(H));
      // H is quadratic in q̇ with Christoffel symbols symmetric in (i, j): ∂H/∂q̇ = 2 C.
      REQUIRE(maxAbs(dHdqd - 2 * coriolisMatrix(m, q, qd)) <= 1e-9 * scaleOf(H));

      // Euler-Lagrange from D alone: H_k = (Ḋ q̇)_k − ½ q̇ᵀ ∂D/∂q_k q̇ + G_k.
      const VectorXd G = gravityVector(m, d, q);
      MatrixXd Ddot = MatrixXd::Zero(n, n);
      for (int i = 0; i < n; ++i) Ddot += dD[i] * qd(i);
      VectorXd el = Ddot * qd + G;
      for (int k = 0; k < n; ++k) el(k) -= 0.5 * qd.dot(dD[k] * qd);
      INFO("H   = " << H.transpose() << "\nE-L = " << el.transpose());
      REQUIRE(maxAbs(el - H) <= 1e-9 * scaleOf(H));

      // G(q): value, and ∂G/∂q is the Hessian of V, hence symmetric; it matches differences.
      gravityVector(m, da, seeded(q, n, 0));
      REQUIRE(maxAbs(values(da.G) - G) <= 1e-12 * scaleOf(G));
      MatrixXd dG(n, n), fdG(n, n);
      for (int i = 0; i < n; ++i) {
        dG.col(i) = derivative(da.G, i);
        VectorXd qp = q, qm = q;
        qp(i) += eps;
        qm(i) -= eps;
        const VectorXd Gp = gravityVector(m, d, qp), Gm = gravityVector(m, d, qm);
        fdG.col(i) = (Gp - Gm) / (2 * eps);
      }
      REQUIRE(maxAbs(dG - fdG) <= 1e-6 * scaleOf(G));
      REQUIRE(maxAbs(dG - dG.transpose()) <= 1e-9 * scaleOf(G));
    }
  }
}

TEST_CASE("rnea and stanceDynamics instantiated with AutoDiff give the double values",
          "[dynamics][autodiff]") {
  std::mt19937 rng(14);
  for (const auto& [name, m] : allModels()) {
    INFO(name);
    const int n = m.nq;
    Data<double> d(m);
    Data<AD> da(m);
    for (int s = 0; s < 20; ++s) {
      const VectorXd q = randomConfiguration(m, rng);
      const VectorXd qd = randomStanceVelocity(m, rng, 2.0);
      const VectorXd qdd = randomVector(n, rng, 5.0);
      const VectorXd tau = rnea(m, d, q, qd, qdd);
      rnea(m, da, seeded(q, n, 0), constantAD(qd, n), constantAD(qdd, n));
      REQUIRE(maxAbs(values(da.tau) - tau) <= 1e-12 * scaleOf(tau));
      // ∂τ/∂q̈ = D: seed the accelerations.
      rnea(m, da, constantAD(q, n), constantAD(qd, n), seeded(qdd, n, 0));
      MatrixXd dtau(n, n);
      for (int i = 0; i < n; ++i) dtau.col(i) = derivative(da.tau, i);
      const MatrixXd D = massMatrix(m, d, q);
      REQUIRE(maxAbs(dtau - D) <= 1e-12 * scaleOf(D));

      REQUIRE(stanceDynamics(m, d, q, qd) == Status::Ok);
      REQUIRE(stanceDynamics(m, da, seeded(q, n, 0), constantAD(qd, n)) == Status::Ok);
      CHECK(maxAbs(values(da.qdd0) - d.qdd0) <= 1e-10 * scaleOf(d.qdd0));
      CHECK(maxAbs(values(da.qdd_u) - d.qdd_u) <= 1e-10 * scaleOf(d.qdd_u));
      CHECK(maxAbs(values(da.F0) - d.F0) <= 1e-10 * scaleOf(d.F0));
      CHECK(maxAbs(values(da.Lambda) - d.Lambda) <= 1e-10 * scaleOf(d.Lambda));
      const VectorXd u = VectorXd::Ones(m.nu());
      REQUIRE(stanceAcceleration(m, da, seeded(q, n, 0), constantAD(qd, n), constantAD(u, n)) == Status::Ok);
      const VectorXd qdd_u = d.qdd0 + d.qdd_u * u;
      CHECK(maxAbs(values(da.qdd) - qdd_u) <= 1e-10 * std::max(1.0, scaleOf(qdd_u)));
      // The AutoDiff derivative of the stance accelerations and GRF matches differences.
      const double eps = 1e-6;
      Data<double> dp(m), dm(m);
      for (int i = 0; i < n; ++i) {
        VectorXd qp = q, qm = q;
        qp(i) += eps;
        qm(i) -= eps;
        REQUIRE(stanceDynamics(m, dp, qp, qd) == Status::Ok);
        REQUIRE(stanceDynamics(m, dm, qm, qd) == Status::Ok);
        const VectorXd fd_qdd = (dp.qdd0 - dm.qdd0) / (2 * eps);
        const VectorXd fd_F = (dp.F0 - dm.F0) / (2 * eps);
        CHECK(maxAbs(derivative(da.qdd0, i) - fd_qdd) <= 1e-5 * scaleOf(d.qdd0));
        CHECK(maxAbs(derivative(da.F0, i) - fd_F) <= 1e-5 * scaleOf(d.F0));
      }
    }
  }
}

TEST_CASE("point Jacobian and J̇q̇ match finite differences", "[kinematics]") {
  std::mt19937 rng(15);
  for (const auto& [name, m] : allModels()) {
    INFO(name);
    const int n = m.nq;
    Data<double> d(m), dp(m), dm(m);
    for (int s = 0; s < 100; ++s) {
      const VectorXd q = randomConfiguration(m, rng);
      const VectorXd qd = randomVector(n, rng, 2.0);
      std::vector<BodyPoint> points{m.contact};
      for (const auto& t : m.thrusters) points.push_back(t.at);
      for (int i = 0; i < int(m.bodies.size()); ++i)
        points.push_back({i, Vector3d(uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5))});
      const double eps = 1e-6;
      for (const BodyPoint& pt : points) {
        forwardKinematics(m, d, q);
        MatrixXd J(3, n), Jp(3, n), Jm(3, n), fd(3, n);
        pointJacobian(m, d, pt, J);
        for (int i = 0; i < n; ++i) {
          VectorXd qp = q, qm = q;
          qp(i) += eps;
          qm(i) -= eps;
          forwardKinematics(m, dp, qp);
          forwardKinematics(m, dm, qm);
          fd.col(i) = (pointPosition(dp, pt) - pointPosition(dm, pt)) / (2 * eps);
        }
        INFO("body " << pt.body << " point " << pt.point.transpose());
        REQUIRE(maxAbs(J - fd) <= 1e-6 * scaleOf(J));
        // Velocity from the body twists equals J q̇.
        forwardVelocities(m, d, qd);
        REQUIRE(maxAbs(pointVelocity(d, pt) - J * qd) <= 1e-12 * scaleOf(J * qd));
        // J̇ q̇ = d/dt (J(q) q̇) along q̇, by central differences of J(q ± ε q̇) q̇.
        forwardKinematics(m, dp, VectorXd(q + eps * qd));
        forwardKinematics(m, dm, VectorXd(q - eps * qd));
        pointJacobian(m, dp, pt, Jp);
        pointJacobian(m, dm, pt, Jm);
        const Vector3d fd_bias = (Jp - Jm) * qd / (2 * eps);
        const Vector3d bias = pointAccelerationBias(m, d, qd, pt);
        REQUIRE(maxAbs(bias - fd_bias) <= 1e-6 * std::max(1.0, fd_bias.norm()));
      }
    }
  }
}

TEST_CASE("stance dynamics keeps the contact fixed and satisfies eq 1 (eq:full-model) with the GRF",
          "[stance]") {
  std::mt19937 rng(16);
  for (const auto& [name, m] : allModels()) {
    INFO(name);
    const int n = m.nq;
    Data<double> d(m), dk(m), da(m);
    const MatrixXd Sp = p1Selector(m);
    for (int s = 0; s < 200; ++s) {
      const VectorXd q = randomConfiguration(m, rng);
      const VectorXd qd = randomStanceVelocity(m, rng, 2.0);
      const VectorXd u = randomInput(m, rng);
      REQUIRE(stanceDynamics(m, d, q, qd) == Status::Ok);
      const VectorXd qdd = d.qdd0 + d.qdd_u * u;
      const VectorXd F = d.F0 + d.Lambda * u;
      INFO("q = " << q.transpose() << "\nqd = " << qd.transpose() << "\nu = " << u.transpose());
      for (int k : m.p1) REQUIRE(qdd(k) == 0.0);
      // The simulator's form at this u (one solve) is the same q̈ and F.
      REQUIRE(stanceAcceleration(m, da, q, qd, u) == Status::Ok);
      CHECK(maxAbs(da.qdd - qdd) <= 1e-12 * std::max(1.0, scaleOf(qdd)));
      CHECK(maxAbs(da.F - F) <= 1e-12 * std::max(1.0, scaleOf(F)));
      // Contact point acceleration, computed independently: J q̈ + J̇ q̇ = 0.
      forwardKinematics(m, dk, q);
      MatrixXd J(3, n);
      pointJacobian(m, dk, m.contact, J);
      const Vector3d acc = J * qdd + pointAccelerationBias(m, dk, qd, m.contact);
      REQUIRE(acc.norm() <= 1e-9 * std::max(1.0, (J * qdd).norm()));
      // Full eq 1 (eq:full-model) with the contact force in the p_1 rows: D q̈ + H = B u + S_p1ᵀ F.
      const MatrixXd D = massMatrix(m, dk, q);
      const VectorXd H = nonlinearEffects(m, dk, q, qd);
      const MatrixXd B = inputMatrix(m, dk, q);
      const VectorXd r = D * qdd + H - B * u - Sp.transpose() * F;
      const double scale = std::max({1.0, (D * qdd).norm(), H.norm(), (B * u).norm()});
      REQUIRE(r.norm() <= 1e-12 * scale);
      // Newton's second law for the whole robot: M c̈ = F + Σ thrust + M g.
      const Vector3d cdd = comAcceleration(m, q, qd, qdd);
      const Vector3d ext = contactForceWorld(m, F) + totalThrust(m, q, u) + m.totalMass() * m.gravity;
      REQUIRE((m.totalMass() * cdd - ext).norm() <= 1e-9 * std::max(1.0, ext.norm()));
    }
  }
}

TEST_CASE("static biped poses: GRF carries the weight", "[stance][statics]") {
  std::mt19937 rng(17);
  for (int which = 0; which < 2; ++which) {
    const auto& [name, m] = allModels()[which];
    INFO(name);
    const int n = m.nq, na = int(m.actuators.size());
    const int pitch = m.qn;
    const double W = m.totalMass() * -m.gravity.z();
    Data<double> d(m), dk(m);
    const VectorXd zero = VectorXd::Zero(n);
    int tested_joint_only = 0, tested_thrust = 0;
    for (int s = 0; s < 100; ++s) {
      VectorXd q = randomConfiguration(m, rng);
      forwardKinematics(m, dk, q);
      const Vector3d foot = pointPosition(dk, m.contact);

      // (a) Joint torques only: rotate about the contact so that the COM is straight above the
      // foot; then gravity has no moment about the foot and a static solution with zero thrust
      // exists: u_joints = G_joints, F = [0, M g].
      for (int it = 0; it < 3; ++it) {
        forwardKinematics(m, dk, q);
        const Vector3d r = centerOfMass(m, dk) - foot;
        q(pitch) += std::atan2(-r.x(), r.z());
      }
      forwardKinematics(m, dk, q);
      const Vector3d r = centerOfMass(m, dk) - foot;
      REQUIRE(std::abs(r.x()) <= 1e-12);
      REQUIRE(r.z() > 0);
      REQUIRE(stanceDynamics(m, d, q, zero) == Status::Ok);
      const MatrixXd A = d.qdd_u(d.pinned, Eigen::seqN(0, na));
      const VectorXd b = -d.qdd0(d.pinned);
      const VectorXd ua = A.colPivHouseholderQr().solve(b);
      REQUIRE((A * ua - b).norm() <= 1e-9 * std::max(1.0, b.norm()));
      VectorXd u = VectorXd::Zero(m.nu());
      u.head(na) = ua;
      const VectorXd F = d.F0 + d.Lambda * u;
      INFO("q = " << q.transpose() << "\nu = " << u.transpose() << "\nF = " << F.transpose());
      CHECK(std::abs(F(0)) <= 1e-9 * W);
      CHECK(F(1) == Approx(W).epsilon(1e-9));
      const VectorXd G = gravityVector(m, dk, q);
      for (int k = 0; k < na; ++k) CHECK(ua(k) == Approx(G(m.actuators[k].q_index)).margin(1e-9 * W));
      ++tested_joint_only;

      // (b) Any pose, with the torso thruster: the square system [joints, thrust] gives q̈ = 0.
      // Statics: F + f_thrust + M g = 0, and the moments of gravity and thrust about the foot
      // cancel.
      VectorXd q2 = randomConfiguration(m, rng);
      forwardKinematics(m, dk, q2);
      const Thruster& th = m.thrusters.at(0);
      const Vector3d xt = pointPosition(dk, th.at) - pointPosition(dk, m.contact);
      const Vector3d dir = dk.R[th.at.body] * th.direction;
      if (std::abs(xt.cross(dir).y()) < 0.2) continue;  // thrust line too close to the foot
      REQUIRE(stanceDynamics(m, d, q2, zero) == Status::Ok);
      const MatrixXd A2 = d.qdd_u(d.pinned, Eigen::all);
      REQUIRE(A2.rows() == A2.cols());
      const VectorXd u2 = A2.partialPivLu().solve(VectorXd(-d.qdd0(d.pinned)));
      const VectorXd qdd2 = d.qdd0 + d.qdd_u * u2;
      REQUIRE(qdd2.norm() <= 1e-9);
      const VectorXd F2 = d.F0 + d.Lambda * u2;
      const Vector3d fth = totalThrust(m, q2, u2);
      const Vector3d net = contactForceWorld(m, F2) + fth + m.totalMass() * m.gravity;
      INFO("q2 = " << q2.transpose() << "\nu2 = " << u2.transpose() << "\nF2 = " << F2.transpose());
      CHECK(net.norm() <= 1e-9 * W);
      CHECK(F2(0) == Approx(-fth.x()).margin(1e-9 * W));
      CHECK(F2(1) == Approx(W - fth.z()).margin(1e-9 * W));
      forwardKinematics(m, dk, q2);
      const Vector3d rc = centerOfMass(m, dk) - pointPosition(dk, m.contact);
      const Vector3d moment = rc.cross(m.totalMass() * m.gravity) + xt.cross(fth);
      CHECK(std::abs(moment.y()) <= 1e-9 * W);
      ++tested_thrust;
    }
    CHECK(tested_joint_only == 100);
    CHECK(tested_thrust >= 50);
  }
}

TEST_CASE("static VLIP: leg force balances the weight component along the leg", "[stance][statics][vlip]") {
  const Model& m = allModels()[2].model;
  const int th = m.coordinate("pendulum"), ph = m.coordinate("heading");
  REQUIRE(m.actuators.size() == 1);
  REQUIRE(m.actuators[0].name == "leg");
  const double mass = m.totalMass(), g = -m.gravity.z();
  std::mt19937 rng(18);
  Data<double> d(m);
  const VectorXd zero = VectorXd::Zero(m.nq);
  for (int s = 0; s < 200; ++s) {
    const VectorXd q = randomConfiguration(m, rng);
    const double t = q(th), p = q(ph);
    INFO("q = " << q.transpose());
    REQUIRE(stanceDynamics(m, d, q, zero) == Status::Ok);
    // With u = 0 the massless free leg transmits nothing: the mass falls freely, F = 0.
    CHECK(d.F0.norm() <= 1e-9 * mass * g);
    const MatrixXd A = d.qdd_u(d.pinned, Eigen::all);
    REQUIRE(A.rows() == 3);
    REQUIRE(A.cols() == 3);
    const VectorXd u = A.partialPivLu().solve(VectorXd(-d.qdd0(d.pinned)));
    REQUIRE((d.qdd0 + d.qdd_u * u).norm() <= 1e-9);
    const Vector3d eL(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
    const Vector3d weight = mass * m.gravity;
    // Leg force = weight component along the leg; thrust cancels the perpendicular component.
    CHECK(u(0) == Approx(mass * g * std::cos(t)).epsilon(1e-9));
    const Vector3d fth = totalThrust(m, q, u);
    CHECK((fth + (weight - weight.dot(eL) * eL)).norm() <= 1e-9 * mass * g);
    // The GRF is along the leg: F_N = f_L cosθ, F_x = f_L sinθ cosφ, F_y = f_L sinθ sinφ.
    const VectorXd F = d.F0 + d.Lambda * u;
    CHECK(F(2) == Approx(u(0) * std::cos(t)).epsilon(1e-9));
    CHECK(F(0) == Approx(u(0) * std::sin(t) * std::cos(p)).margin(1e-9 * mass * g));
    CHECK(F(1) == Approx(u(0) * std::sin(t) * std::sin(p)).margin(1e-9 * mass * g));
    CHECK(F(2) == Approx(mass * g * std::cos(t) * std::cos(t)).epsilon(1e-9));
  }
}

// --------------------------------------------------------------------------------------------
// Energy of passive (or conservatively actuated) motion under RK4, 5 s at 1 kHz.
// Bound: |E(t) − E(0)| ≤ kDriftBound · E_scale for all t, with E_scale = max_t T(t), the largest
// kinetic energy of the motion (with gravity, the energy that is exchanged between T and V; without
// gravity, T itself). kDriftBound = 1e-6, except for the pinned bipeds: they fall about their foot as
// chaotic five- or three-link pendulums reaching several rad/s, and RK4 at 1 kHz leaves a relative
// drift of order 1e-6 there, so their bound is 1e-5. In every case the drift must also shrink by at
// least 10x when h is halved (RK4: 16x), which shows that what remains is discretisation error
// that vanishes with h, not energy created or destroyed by the model (e.g. by a GRF doing work).
namespace {
constexpr double kHorizon = 5.0, kStep = 1e-3, kDriftBound = 1e-6;

struct EnergyRun {
  double max_drift = 0, max_T = 0;
  VectorXd x_end;
};

template <class Rhs>
EnergyRun runEnergy(const Model& m, Rhs& rhs, VectorXd x, double h,
                    const std::function<double(const VectorXd&, const VectorXd&)>& extraEnergy) {
  const int n = m.nq;
  Rk4<VectorXd> rk(x);
  Data<double> d(m);
  auto energy = [&](const VectorXd& s) {
    const double T = kineticEnergy(m, d, s.head(n), s.tail(n));
    double E = T + potentialEnergy(m, d, s.head(n));
    if (extraEnergy) E += extraEnergy(s.head(n), s.tail(n));
    return std::make_pair(T, E);
  };
  const double E0 = energy(x).second;
  EnergyRun run;
  const int steps = int(std::lround(kHorizon / h));
  for (int k = 0; k < steps; ++k) {
    rk.step(rhs, k * h, x, h);
    const auto [T, E] = energy(x);
    run.max_T = std::max(run.max_T, T);
    run.max_drift = std::max(run.max_drift, std::abs(E - E0));
  }
  run.x_end = x;
  return run;
}

/// Runs at kStep and kStep/2, checks the drift bound and its convergence; returns the kStep run.
template <class Rhs>
EnergyRun checkEnergy(const Model& m, Rhs& rhs, const VectorXd& x, double bound = kDriftBound,
                      const std::function<double(const VectorXd&, const VectorXd&)>& extraEnergy = nullptr) {
  const EnergyRun run = runEnergy(m, rhs, x, kStep, extraEnergy);
  const EnergyRun fine = runEnergy(m, rhs, x, kStep / 2, extraEnergy);
  INFO("energy drift " << run.max_drift << " (h = " << kStep << "), " << fine.max_drift
                       << " (h/2), max T " << run.max_T);
  CHECK(run.max_T > 0);
  CHECK(run.max_drift <= bound * run.max_T);
  if (run.max_drift > 1e-10 * run.max_T) CHECK(fine.max_drift * 10 <= run.max_drift);  // above round-off
  return run;
}

auto passiveInput(const Model& m) {
  return [nu = m.nu()](const VectorXd&, const VectorXd&) { return VectorXd::Zero(nu).eval(); };
}
}  // namespace

TEST_CASE("free flight: energy, linear and angular momentum under RK4", "[energy][rk4]") {
  std::mt19937 rng(19);
  for (const auto& [name, m] : allModels()) {
    INFO(name);
    const int n = m.nq;
    VectorXd x(2 * n);
    x.head(n) = randomConfiguration(m, rng);
    x.tail(n) = randomVector(n, rng, 1.0);
    INFO("x0 = " << x.transpose());
    const ComState c0 = comState(m, x.head(n), x.tail(n));
    const Vector3d L0 = angularMomentumAboutCom(m, x.head(n), x.tail(n));

    FreeFlight ff(m);
    const EnergyRun run = checkEnergy(m, ff, x);

    // The COM follows the ballistic parabola c0 + v0 t + ½ g t².
    const VectorXd qe = run.x_end.head(n), qde = run.x_end.tail(n);
    const ComState ce = comState(m, qe, qde);
    const Vector3d c_exact = c0.c + c0.v * kHorizon + 0.5 * m.gravity * kHorizon * kHorizon;
    const Vector3d v_exact = c0.v + m.gravity * kHorizon;
    CHECK((ce.c - c_exact).norm() <= 1e-6);
    CHECK((ce.v - v_exact).norm() <= 1e-6);
    // Gravity exerts no moment about the COM: angular momentum about the COM is conserved.
    const Vector3d Le = angularMomentumAboutCom(m, qe, qde);
    CHECK((Le - L0).norm() <= 1e-6 * std::max(1.0, L0.norm()));

    if (!isVlip(m)) {
      // Without gravity: T alone is conserved; and the motion relative to the COM is the same
      // as with gravity (the only effect of uniform gravity in flight is on p_1: ½ g t²).
      const Model mz = withoutGravity(m);
      FreeFlight ffz(mz);
      const EnergyRun runz = checkEnergy(mz, ffz, x);
      VectorXd diff = run.x_end - runz.x_end;
      const Vector3d dp = 0.5 * m.gravity * kHorizon * kHorizon, dv = m.gravity * kHorizon;
      for (int k = 0; k < m.nc(); ++k) {
        const int axis = m.stance == StanceKind::Planar ? (k == 0 ? 0 : 2) : k;
        diff(m.p1[k]) -= dp(axis);
        diff(n + m.p1[k]) -= dv(axis);
      }
      INFO("difference (with − without gravity, p_1 parabola removed): " << diff.transpose());
      CHECK(maxAbs(diff) <= 1e-8);
    }
  }
}

TEST_CASE("pinned stance: passive energy conserved under RK4, the GRF does no work", "[energy][stance][rk4]") {
  std::mt19937 rng(20);
  for (int which = 0; which < 2; ++which) {
    const auto& [name, m] = allModels()[which];
    INFO(name);
    const int n = m.nq;
    VectorXd x(2 * n);
    x.head(n) = randomConfiguration(m, rng);
    x.tail(n) = randomStanceVelocity(m, rng, 1.0);
    INFO("x0 = " << x.transpose());
    auto passive = passiveInput(m);
    Pinned<decltype(passive)> rhs(m, passive);
    const EnergyRun run = checkEnergy(m, rhs, x, 1e-5);
    for (int k : m.p1) {
      CHECK(run.x_end(k) == x(k));  // p_1 did not move
      CHECK(run.x_end(n + k) == 0.0);
    }
  }
}

TEST_CASE("pinned VLIP: energy conserved under RK4, passive and with conservative inputs",
          "[energy][stance][rk4][vlip]") {
  const Model& m = allModels()[2].model;
  const int n = m.nq, th = m.coordinate("pendulum"), L = m.coordinate("leg"), ph = m.coordinate("heading");
  REQUIRE(m.actuators.at(0).name == "leg");
  REQUIRE(m.thrusters.at(0).name == "thruster_pitch");
  VectorXd x = VectorXd::Zero(2 * n);
  x(th) = 0.4;
  x(L) = 0.8;
  x(n + ph) = 2.0;
  x(n + th) = 0.5;
  // The mass's angular momentum about the vertical through the foot, m L² sin²θ φ̇.
  auto Lz = [&](const VectorXd& s) {
    return m.totalMass() * s(L) * s(L) * std::sin(s(th)) * std::sin(s(th)) * s(n + ph);
  };
  SECTION("u = 0") {
    // The massless leg is free, so the mass is a free particle: started with a heading rate, its
    // angular momentum about the vertical through the foot keeps it off that axis (θ = 0, π and
    // L = 0 are never reached) while it falls past the foot.
    auto passive = passiveInput(m);
    Pinned<decltype(passive)> rhs(m, passive);
    const EnergyRun run = checkEnergy(m, rhs, x);
    CHECK(Lz(run.x_end) == Approx(Lz(x)).epsilon(1e-6));
  }
  SECTION("leg spring and pendulum spring") {
    // u_L = −k (L − L0) and a pitch thrust u_p = −k_θ (θ − θ0) / L (the thrust acts along the
    // direction of increasing θ at the mass, lever arm L): generalized forces −∂V_s/∂q of
    // V_s = ½ k (L − L0)² + ½ k_θ (θ − θ0)², so T + V + V_s is conserved if B is right and the
    // GRF (at the fixed foot) does no work. k_θ > m g L keeps θ oscillating near θ0, off θ = 0.
    const double k = 1500.0, L0 = 0.8, kth = 100.0, th0 = 0.4;
    auto springs = [&, nu = m.nu()](const VectorXd& q, const VectorXd&) {
      VectorXd u = VectorXd::Zero(nu);
      u(0) = -k * (q(L) - L0);
      u(1) = -kth * (q(th) - th0) / q(L);
      return u;
    };
    auto springEnergy = [&](const VectorXd& q, const VectorXd&) {
      return 0.5 * k * (q(L) - L0) * (q(L) - L0) + 0.5 * kth * (q(th) - th0) * (q(th) - th0);
    };
    Pinned<decltype(springs)> rhs(m, springs);
    VectorXd xs = x;
    xs(L) = 0.7;
    const EnergyRun run = checkEnergy(m, rhs, xs, kDriftBound, springEnergy);
    // Leg force and pitch thrust have no moment about the vertical through the foot.
    CHECK(Lz(run.x_end) == Approx(Lz(xs)).epsilon(1e-6));
  }
}

// --------------------------------------------------------------------------------------------
TEST_CASE("RK4 has convergence order 4", "[rk4]") {
  // Harmonic oscillator x'' = −w² x, x(0) = 1, x'(0) = 0: x(t) = cos(wt). With rk4Step.
  const double w = 2.0, T = 2.0;
  auto osc = [w](double, const Eigen::Vector2d& x) { return Eigen::Vector2d(x(1), -w * w * x(0)); };
  auto errOsc = [&](int steps) {
    const double h = T / steps;
    Eigen::Vector2d x(1, 0);
    for (int k = 0; k < steps; ++k) x = rk4Step(osc, k * h, x, h);
    return (x - Eigen::Vector2d(std::cos(w * T), -w * std::sin(w * T))).norm();
  };
  // Time-varying x' = −2 t x, x(0) = 1: x(t) = exp(−t²) (exercises the stage times). With Rk4.
  auto decay = [](double t, const VectorXd& x, VectorXd& dx) { dx = -2.0 * t * x; };
  auto errDecay = [&](int steps) {
    const double h = T / steps;
    VectorXd x = VectorXd::Ones(1);
    Rk4<VectorXd> rk(x);
    for (int k = 0; k < steps; ++k) rk.step(decay, k * h, x, h);
    return std::abs(x(0) - std::exp(-T * T));
  };
  // And rk4Step on a dynamic-size state for x' = −x.
  auto lin = [](double, const VectorXd& x) { return VectorXd(-x); };
  auto errLin = [&](int steps) {
    const double h = T / steps;
    VectorXd x = VectorXd::Ones(2);
    for (int k = 0; k < steps; ++k) x = rk4Step(lin, k * h, x, h);
    return std::abs(x(0) - std::exp(-T));
  };
  for (int steps : {40, 80, 160, 320}) {
    INFO("steps " << steps);
    const double r1 = errOsc(steps) / errOsc(2 * steps);
    const double r2 = errDecay(steps) / errDecay(2 * steps);
    const double r3 = errLin(steps) / errLin(2 * steps);
    CHECK(r1 > 14.0);
    CHECK(r1 < 18.0);
    CHECK(r2 > 14.0);
    CHECK(r2 < 18.0);
    CHECK(r3 > 14.0);
    CHECK(r3 < 18.0);
  }
}
