#pragma once
// The reciprocal condition number of a square matrix from its LU factors, without allocation: the
// control tick refuses a decoupling matrix L_gL_fh that is singular or ill-conditioned.
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "primer/model/config.hpp"

namespace primer {

/// Scratch of rcondEstimate for n × n matrices.
struct RcondWorkspace {
  Eigen::VectorXd v, t, t2, sign, old_sign;
  PRIMER_INLINE explicit RcondWorkspace(Eigen::Index n);
};

/// Reciprocal 1-norm condition number estimate of A from its LU: the algorithm of Eigen's
/// PartialPivLU::rcond() (Higham's estimator, Eigen/src/Core/ConditionEstimator.h; same result up
/// to the summation order of ‖A‖₁), with the vectors preallocated in ws: Eigen's allocates.
/// For 2 x 2 it is exact, |det A| / (‖A‖₁ ‖A‖_∞) (A⁻¹ = adj(A) / det A and ‖adj A‖₁ = ‖A‖_∞),
/// at most the estimate (which bounds ‖A⁻¹‖₁ from below) and cheaper than its solves.
PRIMER_INLINE double rcondEstimate(const Eigen::MatrixXd& A, const Eigen::PartialPivLU<Eigen::MatrixXd>& lu,
                                   RcondWorkspace& ws);

#if PRIMER_DEFINITIONS

PRIMER_INLINE RcondWorkspace::RcondWorkspace(Eigen::Index n) : v(n), t(n), t2(n), sign(n), old_sign(n) {}

PRIMER_INLINE double rcondEstimate(const Eigen::MatrixXd& A, const Eigen::PartialPivLU<Eigen::MatrixXd>& lu,
                                   RcondWorkspace& ws) {
  const Eigen::Index n = A.rows();
  if (n == 0) return std::numeric_limits<double>::infinity();
  double matrix_norm = 0;  // ‖A‖₁, as PartialPivLU computes it
  for (Eigen::Index c = 0; c < n; ++c) {
    double col = 0;
    for (Eigen::Index r = 0; r < n; ++r) col += std::abs(A(r, c));
    matrix_norm = c == 0 ? col : std::max(matrix_norm, col);
  }
  if (matrix_norm == 0) return 0;
  // An exact zero pivot: singular. Eigen's estimator does not see it (its solves' inf and NaN
  // fall through its comparisons and it can return a positive estimate); this returns 0.
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(std::abs(lu.matrixLU()(i, i)) > 0) || !std::isfinite(lu.matrixLU()(i, i))) return 0;
  if (n == 1) return 1;
  if (n == 2) {
    const double inf_norm = std::max(std::abs(A(0, 0)) + std::abs(A(0, 1)), std::abs(A(1, 0)) + std::abs(A(1, 1)));
    return std::abs(A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0)) / (matrix_norm * inf_norm);
  }
  Eigen::VectorXd &v = ws.v, &t = ws.t, &t2 = ws.t2, &sign = ws.sign, &old_sign = ws.old_sign;
  const auto solveT = [&](const Eigen::VectorXd& rhs) {  // v = A^-T rhs (A^T = U^T L^T P)
    t2 = rhs;
    lu.matrixLU().triangularView<Eigen::Upper>().transpose().solveInPlace(t2);
    lu.matrixLU().triangularView<Eigen::UnitLower>().transpose().solveInPlace(t2);
    v.noalias() = lu.permutationP().transpose() * t2;
  };
  t.setConstant(1.0 / double(n));
  v = lu.solve(t);
  double lower_bound = v.lpNorm<1>(), old_lower_bound = lower_bound;
  Eigen::Index v_max_abs_index = -1, old_v_max_abs_index = -1;
  for (int k = 0; k < 4; ++k) {
    for (Eigen::Index i = 0; i < n; ++i) sign(i) = v(i) < 0 ? -1.0 : 1.0;
    if (k > 0 && sign == old_sign) break;
    solveT(sign);
    v.cwiseAbs().maxCoeff(&v_max_abs_index);
    if (v_max_abs_index == old_v_max_abs_index) break;
    t.setZero();
    t(v_max_abs_index) = 1.0;
    v = lu.solve(t);
    lower_bound = v.lpNorm<1>();
    if (lower_bound <= old_lower_bound) break;
    old_sign = sign;
    old_v_max_abs_index = v_max_abs_index;
    old_lower_bound = lower_bound;
  }
  double alternating_sign = 1;
  for (Eigen::Index i = 0; i < n; ++i) {
    t(i) = alternating_sign * (1.0 + double(i) / double(n - 1));
    alternating_sign = -alternating_sign;
  }
  v = lu.solve(t);
  const double alternate_lower_bound = (2 * v.lpNorm<1>()) / (3 * double(n));
  const double inverse_norm = std::max(lower_bound, alternate_lower_bound);
  if (!std::isfinite(inverse_norm)) return 0;
  return inverse_norm == 0 ? 0 : (1 / inverse_norm) / matrix_norm;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
