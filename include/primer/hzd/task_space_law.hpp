#pragma once
// The input-output linearising law on nonlinear outputs (the template embedding's, or any whose
// Jacobian and J̇q̇ are known): with the pinned stance dynamics q̈ = q̈_0 + q̈_u u (loop closures
// held, stance.hpp) and outputs y = h(q) − y_d(φ) of the phase φ,
//   ÿ = A u + b,  A = J_y q̈_u,  b = J_y q̈_0 + J̇_y q̇,  J_y = J_h − y_d'(φ) J_φ,
// and u = A⁻¹ (−K_d ẏ − K_p y − b) makes ÿ + K_d ẏ + K_p y = 0 (Section 3's law with the
// decoupling matrix A of eq 6 (eq:output-dyn)). A must be square (as many outputs as inputs) and
// invertible: below min_rcond the law returns SingularDecoupling and leaves u alone.
#include <Eigen/LU>

#include "primer/hzd/template_embedding.hpp"
#include "primer/model/condition_number.hpp"
#include "primer/model/stance.hpp"
#include "primer/model/status.hpp"

namespace primer {

/// The desired outputs at the current phase: y_d(φ), dy_d/dφ and d²y_d/dφ² (size n).
struct OutputReference {
  Eigen::VectorXd yd, dyd, ddyd;
  explicit OutputReference(int n) : yd(Eigen::VectorXd::Zero(n)), dyd(Eigen::VectorXd::Zero(n)), ddyd(Eigen::VectorXd::Zero(n)) {}
};

/// The task-space law's workspace and its results at the last call.
struct TaskLawData {
  Data<double> model;      ///< the stance dynamics
  EmbeddingData outputs;   ///< h, J, J̇q̇ and the phase
  Eigen::VectorXd y, dy;   ///< y = h − y_d and ẏ
  Eigen::MatrixXd Jy, A;   ///< J_y (n × nq) and the decoupling matrix (n × nu)
  Eigen::PartialPivLU<Eigen::MatrixXd> A_lu;
  RcondWorkspace rcond_ws;
  double rcond = 0;        ///< A's reciprocal condition number (1-norm estimate)
  Eigen::VectorXd b, v;    ///< drift and the commanded ÿ

  PRIMER_INLINE TaskLawData(const Model& m, const TemplateEmbedding& e);
};

/// u of the law at (q, q̇) for reference `ref` with gains Kp, Kd (n × n). Statuses:
/// InvalidArgument (sizes; A not square), the stance dynamics' faults, SingularDecoupling; u is
/// written only on Ok. No allocation.
PRIMER_INLINE Status taskSpaceControl(const Model& m, const TemplateEmbedding& e, TaskLawData& w,
                                      const OutputReference& ref, const Eigen::MatrixXd& Kp, const Eigen::MatrixXd& Kd,
                                      const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> u,
                                      double min_rcond = 1e-9);

#if PRIMER_DEFINITIONS

PRIMER_INLINE TaskLawData::TaskLawData(const Model& m, const TemplateEmbedding& e)
    : model(m),
      outputs(m, e),
      y(e.size()),
      dy(e.size()),
      Jy(e.size(), m.nq),
      A(e.size(), m.nu()),
      A_lu(e.size()),
      rcond_ws(e.size()),
      b(e.size()),
      v(e.size()) {}

PRIMER_INLINE Status taskSpaceControl(const Model& m, const TemplateEmbedding& e, TaskLawData& w,
                                      const OutputReference& ref, const Eigen::MatrixXd& Kp, const Eigen::MatrixXd& Kd,
                                      const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> u,
                                      double min_rcond) {
  const int n = e.size();
  if (n != m.nu() || q.size() != m.nq || qd.size() != m.nq || u.size() != m.nu() || ref.yd.size() != n ||
      ref.dyd.size() != n || ref.ddyd.size() != n || Kp.rows() != n || Kp.cols() != n || Kd.rows() != n ||
      Kd.cols() != n)
    return Status::InvalidArgument;
  const Status st = stanceDynamics(m, w.model, q, qd);
  if (st != Status::Ok) return st;
  EmbeddingData& o = w.outputs;
  evaluateEmbedding(m, e, w.model, o, q, qd);
  // y = h − y_d(φ): J_y = J − y_d' J_φ, J̇_y q̇ = J̇q̇ − y_d' φ-bias − y_d'' φ̇².
  w.y = o.h - ref.yd;
  w.Jy = o.J;
  w.Jy.noalias() -= ref.dyd * o.Jphi;
  w.dy.noalias() = w.Jy * qd;
  w.b = o.bias - ref.dyd * o.phi_bias - ref.ddyd * (o.dphi * o.dphi);
  w.b.noalias() += w.Jy * w.model.qdd0;
  w.A.noalias() = w.Jy * w.model.qdd_u;
  w.A_lu.compute(w.A);
  w.rcond = rcondEstimate(w.A, w.A_lu, w.rcond_ws);
  if (!(w.rcond >= min_rcond)) return Status::SingularDecoupling;
  w.v.noalias() = -Kp * w.y;
  w.v.noalias() -= Kd * w.dy;
  w.v -= w.b;
  if (!w.v.allFinite()) return Status::NonFiniteInput;
  u = w.A_lu.solve(w.v);
  return Status::Ok;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
