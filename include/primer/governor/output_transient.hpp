#pragma once
// The output error's transient, predicted in closed form. Under the IO-linearising law (eq 6 (eq:output-dyn),
// eq:output-dyn) with v = −K_p (y − σ) − K_d ẏ, the output error z̃ = (y − σ, ẏ) obeys
//   ż̃ = A z̃,   A = [[0, I], [−K_p, −K_d]],
// exactly while σ is held, so z̃(t) = e^{At} z̃(0). A state constraint c(q, q̇) then follows its
// steady-state value on Γ_σ plus ∂c/∂(q, q̇)_out · z̃(t) to first order: the governor adds that term
// to its prediction (transient_prediction.hpp), so that a transient heading for a state bound is seen
// before it gets there. Input and GRF constraints are left to the steady state (docs/theory.md,
// "The output transient").
#include <algorithm>
#include <cmath>
#include <vector>

#include "primer/governor/constraints.hpp"
#include "primer/model/config.hpp"

namespace primer {

/// A = [[0, I], [−K_p, −K_d]], the output-error dynamics of the IO-linearised closed loop.
PRIMER_INLINE Eigen::MatrixXd errorDynamicsMatrix(const Eigen::MatrixXd& Kp, const Eigen::MatrixXd& Kd);

/// Whether every eigenvalue of the square matrix A has a negative real part: the Routh–Hurwitz
/// test on its characteristic polynomial det(λI − A), whose coefficients come from the
/// Faddeev–LeVerrier recursion. For the small A of the output-error dynamics (2 n_out ≤ ~12);
/// λ is scaled by a bound on the roots' modulus first so that the coefficients stay near 1.
PRIMER_INLINE bool isHurwitz(const Eigen::MatrixXd& A);

/// e^{X} by scaling and squaring of the Taylor series (‖X / 2^s‖_∞ ≤ 1/4, 16 terms: rounding
/// error only).
PRIMER_INLINE Eigen::MatrixXd matrixExponential(const Eigen::MatrixXd& X);

/// The transition matrices Φ_k = e^{A t_k} at the prediction's points t_k = k h, k < points.
struct OutputTransient {
  std::vector<Eigen::MatrixXd> phi;

  OutputTransient() = default;
  PRIMER_INLINE OutputTransient(const Eigen::MatrixXd& Kp, const Eigen::MatrixXd& Kd, double h, int points);
};

/// The gradient of constraint row `grad` (∂c/∂v) in z̃ = (y − σ, ẏ) into gz: its ∂c/∂q and ∂c/∂q̇
/// on the output coordinates. False for a constraint on u or F (left to the steady state) or one
/// that no output moves.
template <class Row>
bool stateConstraintGradient(const ConstraintLayout& L, const std::vector<int>& outputs, const Row& grad,
                             Eigen::VectorXd& gz) {
  if (grad.segment(L.u(0), L.nu + L.nc).squaredNorm() > 0) return false;
  const int n = int(outputs.size());
  for (int j = 0; j < n; ++j) {
    gz(j) = grad(L.q(outputs[std::size_t(j)]));
    gz(n + j) = grad(L.dq(outputs[std::size_t(j)]));
  }
  return gz.squaredNorm() > 0;
}

#if PRIMER_DEFINITIONS

PRIMER_INLINE Eigen::MatrixXd errorDynamicsMatrix(const Eigen::MatrixXd& Kp, const Eigen::MatrixXd& Kd) {
  const Eigen::Index n = Kp.rows();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  A.bottomLeftCorner(n, n) = -Kp;
  A.bottomRightCorner(n, n) = -Kd;
  return A;
}

PRIMER_INLINE bool isHurwitz(const Eigen::MatrixXd& A) {
  const Eigen::Index N = A.rows();
  if (N == 0 || A.cols() != N || !A.allFinite()) return false;
  // p(λ) = Σ_k a_k λ^{N−k}, a_0 = 1.
  Eigen::VectorXd a = Eigen::VectorXd::Zero(N + 1);
  a(0) = 1;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(N, N), AM(N, N);
  for (Eigen::Index k = 1; k <= N; ++k) {
    M.diagonal().array() += a(k - 1);
    AM.noalias() = A * M;
    a(k) = -AM.trace() / double(k);
    M = AM;
  }
  double scale = 0;  // Fujiwara's bound on the roots' modulus
  for (Eigen::Index k = 1; k <= N; ++k) scale = std::max(scale, std::pow(std::abs(a(k)), 1.0 / double(k)));
  if (!(scale > 0)) return false;  // every root is 0
  for (Eigen::Index k = 1; k <= N; ++k) a(k) /= std::pow(scale, double(k));
  // Routh array, two rows at a time: stable iff its first column stays positive.
  const Eigen::Index w = N / 2 + 1;
  Eigen::VectorXd r0 = Eigen::VectorXd::Zero(w + 1), r1 = Eigen::VectorXd::Zero(w + 1), r2(w + 1);
  for (Eigen::Index k = 0; k <= N; ++k) (k % 2 == 0 ? r0 : r1)(k / 2) = a(k);
  for (Eigen::Index row = 1; row <= N; ++row) {
    if (!(r1(0) > 1e-12 * r0.cwiseAbs().maxCoeff())) return false;
    r2.setZero();
    for (Eigen::Index j = 0; j < w; ++j) r2(j) = r0(j + 1) - r0(0) / r1(0) * r1(j + 1);
    r0 = r1;
    r1 = r2;
  }
  return true;
}

PRIMER_INLINE Eigen::MatrixXd matrixExponential(const Eigen::MatrixXd& X) {
  int squarings = 0;
  double norm = X.lpNorm<Eigen::Infinity>();
  while (norm > 0.25) {
    norm /= 2;
    ++squarings;
  }
  const Eigen::MatrixXd Xs = X / std::ldexp(1.0, squarings);
  Eigen::MatrixXd E = Eigen::MatrixXd::Identity(X.rows(), X.cols()), term = E;
  for (int k = 1; k <= 16; ++k) {
    term = (term * Xs) / double(k);
    E += term;
  }
  for (int k = 0; k < squarings; ++k) E = E * E;
  return E;
}

PRIMER_INLINE OutputTransient::OutputTransient(const Eigen::MatrixXd& Kp, const Eigen::MatrixXd& Kd, double h,
                                               int points) {
  const Eigen::MatrixXd step = matrixExponential(h * errorDynamicsMatrix(Kp, Kd));
  phi.assign(std::size_t(std::max(1, points)), Eigen::MatrixXd::Identity(step.rows(), step.cols()));
  for (std::size_t k = 1; k < phi.size(); ++k) phi[k] = step * phi[k - 1];
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
