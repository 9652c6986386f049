#pragma once
// Bezier polynomials for virtual constraints (FROST/Westervelt convention, stated precisely):
//   b(s) = Σ_{k=0..M} α_k C(M,k) s^k (1−s)^(M−k),   s ∈ [0, 1] the normalised phase,
// with the coefficients of output i in row i of an (n_out × (M+1)) matrix: column k is α_k.
// Identities (tested): b(0) = α_0, b(1) = α_M, b'(0) = M(α_1 − α_0), b'(1) = M(α_M − α_{M−1}).
#include <Eigen/Dense>

#include "primer/model/errors.hpp"

namespace primer {

/// Evaluates b(s), db/ds and d²b/ds² for every row of `alpha` (no allocation for Scalar=double
/// when b, db, ddb are preallocated with the right size).
template <class S, class DB, class DDB, class DDDB>
void bezier(const Eigen::MatrixXd& alpha, const S& s, const Eigen::MatrixBase<DB>& b_,
            const Eigen::MatrixBase<DDB>& db_, const Eigen::MatrixBase<DDDB>& ddb_) {
  auto& b = const_cast<Eigen::MatrixBase<DB>&>(b_);
  auto& db = const_cast<Eigen::MatrixBase<DDB>&>(db_);
  auto& ddb = const_cast<Eigen::MatrixBase<DDDB>&>(ddb_);
  const int M = int(alpha.cols()) - 1;
  b.setZero();
  db.setZero();
  ddb.setZero();
  // Bernstein basis B_{k,M}(s) and its derivatives by direct expansion; M is small (≤ 10).
  for (int k = 0; k <= M; ++k) {
    double binom = 1;
    for (int j = 1; j <= k; ++j) binom = binom * (M - k + j) / j;
    S pk(1), pm(1), pk1(0), pm1(0), pk2(0), pm2(0);  // s^k, (1-s)^(M-k) and lower powers
    using std::pow;
    const S one_s = S(1) - s;
    pk = k > 0 ? S(pow(s, k)) : S(1);
    pk1 = k > 0 ? S(k * (k > 1 ? S(pow(s, k - 1)) : S(1))) : S(0);
    pk2 = k > 1 ? S(k * (k - 1) * (k > 2 ? S(pow(s, k - 2)) : S(1))) : S(0);
    const int l = M - k;
    pm = l > 0 ? S(pow(one_s, l)) : S(1);
    pm1 = l > 0 ? S(-l * (l > 1 ? S(pow(one_s, l - 1)) : S(1))) : S(0);
    pm2 = l > 1 ? S(l * (l - 1) * (l > 2 ? S(pow(one_s, l - 2)) : S(1))) : S(0);
    const S B = binom * pk * pm;
    const S dB = binom * (pk1 * pm + pk * pm1);
    const S ddB = binom * (pk2 * pm + S(2) * pk1 * pm1 + pk * pm2);
    for (int i = 0; i < alpha.rows(); ++i) {
      b(i) += alpha(i, k) * B;
      db(i) += alpha(i, k) * dB;
      ddb(i) += alpha(i, k) * ddB;
    }
  }
}

}  // namespace primer
