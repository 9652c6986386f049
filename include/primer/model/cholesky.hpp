#pragma once
// Cholesky factorisation and solves for the small symmetric positive definite systems of the
// stance dynamics (the pinned block of D, 2-6 rows) and of the restriction dynamics (Bcᵀ Bc).
// Written out because at these sizes Eigen's blocked LLT spends most of its time on dispatch;
// templated on the matrix so that Eigen's AutoDiffScalar works as well as double.
#include <cmath>

#include <Eigen/Core>

namespace primer {
namespace detail {

/// A = L Lᵀ in place (L in the lower triangle; the strict upper triangle is not read), A given by
/// its lower triangle. False when A is not positive definite (a pivot ≤ 0 or NaN).
template <class Derived>
bool choleskyInPlace(Eigen::MatrixBase<Derived>& A) {
  using std::sqrt;
  using S = typename Derived::Scalar;
  const Eigen::Index n = A.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    S djj = A(j, j);
    for (Eigen::Index k = 0; k < j; ++k) djj -= A(j, k) * A(j, k);
    if (!(djj > 0)) return false;
    const S ljj = sqrt(djj);
    A(j, j) = ljj;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      S v = A(i, j);
      for (Eigen::Index k = 0; k < j; ++k) v -= A(i, k) * A(j, k);
      A(i, j) = v / ljj;
    }
  }
  return true;
}

/// Solves L Lᵀ X = B in place for every column of X, L from choleskyInPlace. The reciprocals of
/// L's diagonal are taken once (up to 16 rows), so the substitutions are chains of multiply-adds
/// rather than of divisions; a pivot so small that its reciprocal could overflow (and turn a zero
/// into a NaN) keeps the divisions.
template <class DL, class DX>
void choleskySolveInPlace(const Eigen::MatrixBase<DL>& L, Eigen::MatrixBase<DX>& X) {
  using S = typename DX::Scalar;
  constexpr Eigen::Index kStack = 16;
  const Eigen::Index n = L.rows();
  S inv_stack[kStack];
  bool stacked = n <= kStack;
  for (Eigen::Index i = 0; i < n && stacked; ++i) stacked = L(i, i) > 1e-150;
  if (stacked)
    for (Eigen::Index i = 0; i < n; ++i) inv_stack[i] = S(1) / L(i, i);
  const auto scaled = [&](const S& v, Eigen::Index i) { return stacked ? S(v * inv_stack[i]) : S(v / L(i, i)); };
  for (Eigen::Index c = 0; c < X.cols(); ++c) {
    for (Eigen::Index i = 0; i < n; ++i) {
      S v = X(i, c);
      for (Eigen::Index k = 0; k < i; ++k) v -= L(i, k) * X(k, c);
      X(i, c) = scaled(v, i);
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) {
      S v = X(i, c);
      for (Eigen::Index k = i + 1; k < n; ++k) v -= L(k, i) * X(k, c);
      X(i, c) = scaled(v, i);
    }
  }
}

}  // namespace detail
}  // namespace primer
