#pragma once
// The Christoffel symbols of the mass matrix and the Coriolis matrix built from them, by
// forward-mode AutoDiff of D (model/dynamics.hpp). For analysis and tests; the control path
// does not need them.
#include <vector>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "primer/model/config.hpp"
#include "primer/model/dynamics.hpp"

namespace primer {

/// Christoffel symbols of the first kind, Γ[k](i, j) = ½(∂D_kj/∂q_i + ∂D_ki/∂q_j − ∂D_ij/∂q_k),
/// so that (C(q, qd) qd)_k = qdᵀ Γ[k] qd (eq 11 (eq:beta1)'s Q_k). Uses forward-mode AutoDiff of D.
PRIMER_INLINE std::vector<Eigen::MatrixXd> christoffelSymbols(const Model& m, const Eigen::VectorXd& q);

/// Coriolis matrix C(q, qd) with C_kj = Σ_i Γ[k](i, j) qd_i, so that Ḋ − 2C is skew-symmetric.
PRIMER_INLINE Eigen::MatrixXd coriolisMatrix(const Model& m, const Eigen::VectorXd& q,
                                             const Eigen::VectorXd& qd);

#if PRIMER_DEFINITIONS

PRIMER_INLINE std::vector<Eigen::MatrixXd> christoffelSymbols(const Model& m, const Eigen::VectorXd& q) {
  using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;
  Data<AD> d(m);
  VecX<AD> qa(m.nq);
  for (int i = 0; i < m.nq; ++i) qa(i) = AD(q(i), m.nq, i);
  massMatrix(m, d, qa);
  std::vector<Eigen::MatrixXd> dD(m.nq, Eigen::MatrixXd::Zero(m.nq, m.nq));  // dD[i] = ∂D/∂q_i
  for (int r = 0; r < m.nq; ++r)
    for (int c = 0; c < m.nq; ++c)
      for (int i = 0; i < m.nq; ++i)
        dD[i](r, c) = d.D(r, c).derivatives().size() ? d.D(r, c).derivatives()(i) : 0.0;
  std::vector<Eigen::MatrixXd> G(m.nq, Eigen::MatrixXd::Zero(m.nq, m.nq));
  for (int k = 0; k < m.nq; ++k)
    for (int i = 0; i < m.nq; ++i)
      for (int j = 0; j < m.nq; ++j) G[k](i, j) = 0.5 * (dD[i](k, j) + dD[j](k, i) - dD[k](i, j));
  return G;
}

PRIMER_INLINE Eigen::MatrixXd coriolisMatrix(const Model& m, const Eigen::VectorXd& q,
                                             const Eigen::VectorXd& qd) {
  const auto G = christoffelSymbols(m, q);
  Eigen::MatrixXd C(m.nq, m.nq);
  for (int k = 0; k < m.nq; ++k) C.row(k) = qd.transpose() * G[k];
  return C;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
