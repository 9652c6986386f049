#pragma once
// The input-output linearising law on nonlinear outputs (the template embedding's, or any whose
// Jacobian and J̇q̇ are known): with the pinned stance dynamics q̈ = q̈_0 + q̈_u u (loop closures
// held, stance.hpp) and outputs y = h(q) − y_d(φ) of the phase φ,
//   ÿ = A u + b,  A = J_y q̈_u,  b = J_y q̈_0 + J̇_y q̇,  J_y = J_h − y_d'(φ) J_φ,
// and any u with A u = v − b, v = −K_d ẏ − K_p y, makes ÿ + K_d ẏ + K_p y = 0 (Section 3's law
// with the decoupling matrix A of eq 6 (eq:output-dyn)). With fewer outputs than inputs the law
// takes the one nearest a nominal input u₀ in the inputs' own scale S (their limits),
//   u = u₀ + S Âᵀ (Â Âᵀ)⁻¹ (v − b − A u₀),  Â = A S,
// which for as many outputs as inputs is u = A⁻¹ (v − b) whatever u₀ (a task-space law without an
// optimiser: the spare inputs, such as a thrust shared by two fans, hold u₀ where the outputs
// leave them free). Rows the input itself must meet, E u = e (the thrusters' sum), join A's (with
// no drift). Below min_rcond (Â Âᵀ's) the law returns SingularDecoupling and leaves u alone.
#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "primer/hzd/template_embedding.hpp"
#include "primer/model/condition_number.hpp"
#include "primer/model/input_limits.hpp"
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
  Eigen::VectorXd scale;   ///< S: each input's limit (effort, thrust), nu
  Eigen::VectorXd u_nominal;  ///< u₀ (nu, zero unless set)
  Eigen::MatrixXd As, M;   ///< Â = [A; E] S ((n + k) × nu) and Â Âᵀ
  Eigen::PartialPivLU<Eigen::MatrixXd> M_lu;
  RcondWorkspace rcond_ws;
  double rcond = 0;        ///< Â Âᵀ's reciprocal condition number (1-norm estimate)
  Eigen::VectorXd b, v, r; ///< drift (n), then the right-hand side and the multipliers (n + k)
  Eigen::VectorXd du;      ///< Âᵀ r (nu)
  Eigen::MatrixXd input_rows;    ///< E: rows the input itself must meet, E u = e (k × nu)
  Eigen::VectorXd input_values;  ///< e (k)

  /// `input_rows`: how many rows of E u = e the law keeps beside the outputs (set E and e after).
  PRIMER_INLINE TaskLawData(const Model& m, const TemplateEmbedding& e, int input_rows = 0);
};

/// The law's first half: the stance dynamics and the outputs at (q, q̇) into w (w.outputs.phi is
/// then the phase a reference is read at). Statuses: InvalidArgument (sizes; more outputs than
/// inputs), the stance dynamics' faults.
PRIMER_INLINE Status taskSpaceOutputs(const Model& m, const TemplateEmbedding& e, TaskLawData& w,
                                      const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& qd);

/// The second half: u for reference `ref` at the state taskSpaceOutputs saw, with gains Kp, Kd
/// (n × n), nearest w.u_nominal. Statuses: InvalidArgument (sizes), SingularDecoupling (rcond
/// below min_rcond), NonFiniteInput; u is written only on Ok. No allocation.
PRIMER_INLINE Status taskSpaceInput(const TemplateEmbedding& e, TaskLawData& w, const OutputReference& ref,
                                    const Eigen::MatrixXd& Kp, const Eigen::MatrixXd& Kd,
                                    const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> u,
                                    double min_rcond = 1e-9);

/// Both halves, for a reference that is known before the phase is.
PRIMER_INLINE Status taskSpaceControl(const Model& m, const TemplateEmbedding& e, TaskLawData& w,
                                      const OutputReference& ref, const Eigen::MatrixXd& Kp, const Eigen::MatrixXd& Kd,
                                      const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> u,
                                      double min_rcond = 1e-9);

#if PRIMER_DEFINITIONS

PRIMER_INLINE TaskLawData::TaskLawData(const Model& m, const TemplateEmbedding& e, int k)
    : model(m),
      outputs(m, e),
      y(e.size()),
      dy(e.size()),
      Jy(e.size(), m.nq),
      A(e.size(), m.nu()),
      scale(m.nu()),
      u_nominal(Eigen::VectorXd::Zero(m.nu())),
      As(e.size() + k, m.nu()),
      M(e.size() + k, e.size() + k),
      M_lu(e.size() + k),
      rcond_ws(e.size() + k),
      b(e.size()),
      v(e.size() + k),
      r(e.size() + k),
      du(m.nu()),
      input_rows(Eigen::MatrixXd::Zero(k, m.nu())),
      input_values(Eigen::VectorXd::Zero(k)) {
  for (int k = 0; k < m.nu(); ++k) {
    const double s = std::max(std::abs(inputLower(m, k)), std::abs(inputUpper(m, k)));
    scale(k) = std::isfinite(s) && s > 0 ? s : 1.0;  // an unbounded input in its own units
  }
}

PRIMER_INLINE Status taskSpaceOutputs(const Model& m, const TemplateEmbedding& e, TaskLawData& w,
                                      const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& qd) {
  if (e.size() > m.nu() || w.y.size() != e.size() || q.size() != m.nq || qd.size() != m.nq)
    return Status::InvalidArgument;
  const Status st = stanceDynamics(m, w.model, q, qd);
  if (st != Status::Ok) return st;
  evaluateEmbedding(m, e, w.model, w.outputs, q, qd);
  return Status::Ok;
}

PRIMER_INLINE Status taskSpaceInput(const TemplateEmbedding& e, TaskLawData& w, const OutputReference& ref,
                                    const Eigen::MatrixXd& Kp, const Eigen::MatrixXd& Kd,
                                    const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> u,
                                    double min_rcond) {
  const int n = e.size();
  if (ref.yd.size() != n || ref.dyd.size() != n || ref.ddyd.size() != n || Kp.rows() != n || Kp.cols() != n ||
      Kd.rows() != n || Kd.cols() != n || u.size() != w.A.cols() || qd.size() != w.Jy.cols())
    return Status::InvalidArgument;
  if (!ref.yd.allFinite() || !ref.dyd.allFinite() || !ref.ddyd.allFinite()) return Status::NonFiniteInput;
  const EmbeddingData& o = w.outputs;
  // y = h − y_d(φ): J_y = J − y_d' J_φ, J̇_y q̇ = J̇q̇ − y_d' φ-bias − y_d'' φ̇².
  w.y = o.h - ref.yd;
  w.Jy = o.J;
  w.Jy.noalias() -= ref.dyd * o.Jphi;
  w.dy.noalias() = w.Jy * qd;
  w.b = o.bias - ref.dyd * o.phi_bias - ref.ddyd * (o.dphi * o.dphi);
  w.b.noalias() += w.Jy * w.model.qdd0;
  w.A.noalias() = w.Jy * w.model.qdd_u;
  const Eigen::Index k = w.input_rows.rows();
  w.As.topRows(n).noalias() = w.A * w.scale.asDiagonal();
  w.As.bottomRows(k).noalias() = w.input_rows * w.scale.asDiagonal();
  w.M.noalias() = w.As * w.As.transpose();
  w.M_lu.compute(w.M);
  w.rcond = rcondEstimate(w.M, w.M_lu, w.rcond_ws);
  if (!(w.rcond >= min_rcond)) return Status::SingularDecoupling;
  w.v.head(n).noalias() = -Kp * w.y;
  w.v.head(n).noalias() -= Kd * w.dy;
  w.v.head(n) -= w.b;
  w.v.head(n).noalias() -= w.A * w.u_nominal;
  w.v.tail(k) = w.input_values;
  w.v.tail(k).noalias() -= w.input_rows * w.u_nominal;
  if (!w.v.allFinite()) return Status::NonFiniteInput;
  w.r = w.M_lu.solve(w.v);
  w.du.noalias() = w.As.transpose() * w.r;
  u = w.u_nominal + w.scale.cwiseProduct(w.du);
  return Status::Ok;
}

PRIMER_INLINE Status taskSpaceControl(const Model& m, const TemplateEmbedding& e, TaskLawData& w,
                                      const OutputReference& ref, const Eigen::MatrixXd& Kp, const Eigen::MatrixXd& Kd,
                                      const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> u,
                                      double min_rcond) {
  const Status st = taskSpaceOutputs(m, e, w, q, qd);
  return st == Status::Ok ? taskSpaceInput(e, w, ref, Kp, Kd, qd, u, min_rcond) : st;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
