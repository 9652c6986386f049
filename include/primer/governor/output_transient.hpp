#pragma once
// The output error's transient, predicted in closed form. Under the IO-linearising law (eq 6,
// eq:output-dyn) with v = −K_p (y − σ) − K_d ẏ, the output error z̃ = (y − σ, ẏ) obeys
//   ż̃ = A z̃,   A = [[0, I], [−K_p, −K_d]],
// exactly while σ is held, so z̃(t) = e^{At} z̃(0). A state constraint c(q, q̇) then follows its
// steady-state value on Γ_σ plus ∂c/∂(q, q̇)_out · z̃(t) to first order: the governor adds that term
// to its prediction (primer_governor.hpp), so that a transient heading for a state bound is seen
// before it gets there. Input and GRF constraints are left to the steady state (docs/theory.md,
// "The output transient").
#include <algorithm>
#include <cmath>
#include <vector>

#include "primer/governor/constraints.hpp"

namespace primer {

/// A = [[0, I], [−K_p, −K_d]], the output-error dynamics of the IO-linearised closed loop.
inline Eigen::MatrixXd errorDynamicsMatrix(const Eigen::MatrixXd& Kp, const Eigen::MatrixXd& Kd) {
  const Eigen::Index n = Kp.rows();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  A.bottomLeftCorner(n, n) = -Kp;
  A.bottomRightCorner(n, n) = -Kd;
  return A;
}

/// e^{X} by scaling and squaring of the Taylor series (‖X / 2^s‖_∞ ≤ 1/4, 16 terms: rounding
/// error only).
inline Eigen::MatrixXd matrixExponential(const Eigen::MatrixXd& X) {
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

/// The transition matrices Φ_k = e^{A t_k} at the prediction's points t_k = k h, k < points.
struct OutputTransient {
  std::vector<Eigen::MatrixXd> phi;

  OutputTransient() = default;
  OutputTransient(const Eigen::MatrixXd& Kp, const Eigen::MatrixXd& Kd, double h, int points) {
    const Eigen::MatrixXd step = matrixExponential(h * errorDynamicsMatrix(Kp, Kd));
    phi.assign(std::size_t(std::max(1, points)), Eigen::MatrixXd::Identity(step.rows(), step.cols()));
    for (std::size_t k = 1; k < phi.size(); ++k) phi[k] = step * phi[k - 1];
  }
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

}  // namespace primer
