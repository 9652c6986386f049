#pragma once
// Bezier polynomials for virtual constraints (FROST/Westervelt convention, stated precisely):
//   b(s) = Σ_{k=0..M} α_k C(M,k) s^k (1−s)^(M−k),   s ∈ [0, 1] the normalised phase,
// with the coefficients of output i in row i of an (n_out × (M+1)) matrix: column k is α_k.
// Identities (tested): b(0) = α_0, b(1) = α_M, b'(0) = M(α_1 − α_0), b'(1) = M(α_M − α_{M−1}).
#include <Eigen/Dense>

#include "primer/model/errors.hpp"

namespace primer {

namespace detail {
/// Binomial coefficients C(n, k) for n < 32 (exact in double), built at compile time.
struct BinomialTable {
  static constexpr int kSize = 32;
  double c[kSize][kSize] = {};
  constexpr BinomialTable() {
    for (int n = 0; n < kSize; ++n) {
      c[n][0] = 1;
      for (int k = 1; k <= n; ++k) c[n][k] = c[n - 1][k - 1] + (k < n ? c[n - 1][k] : 0.0);
    }
  }
};
inline constexpr BinomialTable kBinomials{};

/// Σ_k of the three Bernstein sums of bezier() for N outputs (coefficients column-major in a).
template <int N, class S, class DB, class DDB, class DDDB>
void bezierSums(const double* a, int M, const S* B0, const S* B1, const S* B2, double d1, double d2, DB& b,
                DDB& db, DDDB& ddb) {
  S acc0[N], acc1[N], acc2[N];
  for (int i = 0; i < N; ++i) acc0[i] = acc1[i] = acc2[i] = S(0);
  for (int k = 0; k <= M; ++k) {
    const double* c0 = a + k * N;
    for (int i = 0; i < N; ++i) acc0[i] += c0[i] * B0[k];
    if (k < M)
      for (int i = 0; i < N; ++i) acc1[i] += (c0[N + i] - c0[i]) * B1[k];
    if (k + 2 <= M)
      for (int i = 0; i < N; ++i) acc2[i] += (c0[2 * N + i] - 2 * c0[N + i] + c0[i]) * B2[k];
  }
  for (int i = 0; i < N; ++i) {
    b(i) = acc0[i];
    db(i) = d1 * acc1[i];
    ddb(i) = d2 * acc2[i];
  }
}
}  // namespace detail

/// Evaluates b(s), db/ds and d²b/ds² for every row of `alpha` (no allocation for Scalar=double
/// when b, db, ddb are preallocated with the right size).
template <class S, class DB, class DDB, class DDDB>
void bezier(const Eigen::MatrixXd& alpha, const S& s, const Eigen::MatrixBase<DB>& b_,
            const Eigen::MatrixBase<DDB>& db_, const Eigen::MatrixBase<DDDB>& ddb_) {
  auto& b = const_cast<Eigen::MatrixBase<DB>&>(b_);
  auto& db = const_cast<Eigen::MatrixBase<DDB>&>(db_);
  auto& ddb = const_cast<Eigen::MatrixBase<DDDB>&>(ddb_);
  const int M = int(alpha.cols()) - 1;
  const int n = int(alpha.rows());
  const double* a = alpha.data();  // column-major: alpha(i, k) = a[i + k n]
  constexpr int kMax = detail::BinomialTable::kSize;
  if (M >= kMax) throw InputError("bezier: degree above 31 is not supported");
  if (M < 2) {  // constant or linear
    for (int i = 0; i < n; ++i) {
      b(i) = M < 0 ? S(0) : M == 0 ? S(a[i]) : S(a[i] * (S(1) - s) + a[i + n] * s);
      db(i) = M == 1 ? S(a[i + n] - a[i]) : S(0);
      ddb(i) = S(0);
    }
    return;
  }
  // Bernstein bases of degrees M−2, M−1, M: degree M−2 directly (tabulated binomials, powers by
  // repeated multiplication), the next two by B_{k,j+1} = (1−s) B_{k,j} + s B_{k−1,j}. Then
  //   b   = Σ α_k B_{k,M},   b' = M Σ (α_{k+1} − α_k) B_{k,M−1},
  //   b'' = M (M−1) Σ (α_{k+2} − 2 α_{k+1} + α_k) B_{k,M−2}.
  const int L = M - 2;
  const S one_s = S(1) - s;
  S ps[kMax], pq[kMax], B2[kMax], B1[kMax], B0[kMax];  // B2: degree M−2, B1: M−1, B0: M
  ps[0] = S(1);
  pq[0] = S(1);
  for (int j = 1; j <= L; ++j) {
    ps[j] = ps[j - 1] * s;
    pq[j] = pq[j - 1] * one_s;
  }
  const double* C = detail::kBinomials.c[L];
  for (int k = 0; k <= L; ++k) B2[k] = C[k] * ps[k] * pq[L - k];
  B1[0] = one_s * B2[0];
  for (int k = 1; k <= L; ++k) B1[k] = one_s * B2[k] + s * B2[k - 1];
  B1[L + 1] = s * B2[L];
  B0[0] = one_s * B1[0];
  for (int k = 1; k <= L + 1; ++k) B0[k] = one_s * B1[k] + s * B1[k - 1];
  B0[M] = s * B1[L + 1];
  const double d1 = M, d2 = double(M) * (M - 1);
  // Column by column (contiguous coefficients) with a compile-time row count for the usual sizes.
  switch (n) {
    case 1: return detail::bezierSums<1>(a, M, B0, B1, B2, d1, d2, b, db, ddb);
    case 2: return detail::bezierSums<2>(a, M, B0, B1, B2, d1, d2, b, db, ddb);
    case 3: return detail::bezierSums<3>(a, M, B0, B1, B2, d1, d2, b, db, ddb);
    case 4: return detail::bezierSums<4>(a, M, B0, B1, B2, d1, d2, b, db, ddb);
    case 5: return detail::bezierSums<5>(a, M, B0, B1, B2, d1, d2, b, db, ddb);
    case 6: return detail::bezierSums<6>(a, M, B0, B1, B2, d1, d2, b, db, ddb);
    default: break;
  }
  for (int i = 0; i < n; ++i) {
    S v0 = a[i] * B0[0], v1 = (a[i + n] - a[i]) * B1[0], v2 = (a[i + 2 * n] - 2 * a[i + n] + a[i]) * B2[0];
    for (int k = 1; k <= M; ++k) v0 += a[i + k * n] * B0[k];
    for (int k = 1; k < M; ++k) v1 += (a[i + (k + 1) * n] - a[i + k * n]) * B1[k];
    for (int k = 1; k <= L; ++k) v2 += (a[i + (k + 2) * n] - 2 * a[i + (k + 1) * n] + a[i + k * n]) * B2[k];
    b(i) = v0;
    db(i) = d1 * v1;
    ddb(i) = d2 * v2;
  }
}

}  // namespace primer
