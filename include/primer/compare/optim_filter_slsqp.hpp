#pragma once
// SLSQP safety filter (Kind::Slsqp). Per tick the nominal prediction and its finite-difference
// sensitivities as the primer's exact path (always exact, even where the primer tabulates): each
// constraint's predicted minimum cmin_i over the horizon and ∂cmin_i/∂σ, then the QP
//     min ‖σ − σ_des‖²   s.t.  cmin_i + (∂cmin_i/∂σ)(σ − σ_prev) ≥ δ ‖∂cmin_i/∂σ‖,
//                              ‖σ − σ_prev‖_∞ ≤ σ̇_max dt,  |σ_j| ≤ max_offset,
// with σ_des = σ_prev moved toward the target 0 by σ̇_max dt (what an unconstrained governor would
// apply) and δ the primer's static safety margin (σ units). Solved by NLopt's SLSQP with exact
// gradients, warm-started at σ_prev.
//
// It reacts only at δ, with the ∞-norm rate box, no impact taper and no handling of an
// infeasible QP (SLSQP's last iterate, often a box corner, is applied); how often that violates
// in the scenarios is in docs/benchmarks.md.
//
// Part of compare/optim_filters.hpp, which declares the class and includes this header at its end
// (include that one).
#include "primer/compare/optim_filters.hpp"

#include <algorithm>
#include <cmath>

namespace primer::compare {

inline primer::Status OptimFilter::slsqp() {
  const PrimedController& c = *c_;
  const PrimerParams& P = c.governor.params;
  PrimerData& pd = d_->primer;
  const HzdData& ctrl = d_->ctrl;
  const Model& m = *c.model;
  // Nominal prediction and forward-difference sensitivities, as primerUpdate steps 1-2.
  const int K = primer::predictConstraints(m, c.vc, c.gains, c.governor, pd_, ctrl.outputs.theta, ctrl.outputs.dtheta,
                                           pd.sigma, d_->u_free, pd_.C0);
  if (K < 0) return pd.report.status = pd_.report.status;
  for (int i = 0; i < nC_; ++i) {
    int k = 0;
    pd_.cmin(i) = pd_.C0.col(i).head(K).minCoeff(&k);
    pd_.kmin[std::size_t(i)] = k;
  }
  if (finiteDifferenceSensitivities(m, c.vc, c.gains, c.governor, pd_, ctrl.outputs.theta, ctrl.outputs.dtheta,
                                    pd.sigma, d_->u_free, 0, n_) < 0)
    return pd.report.status = pd_.report.status;
  // The QP.
  const double step = P.max_rate * dt_;
  const double dist = pd.sigma.norm();
  sigma_prev_ = pd.sigma;
  sigma_des_ = dist <= step ? Eigen::VectorXd::Zero(n_) : Eigen::VectorXd(pd.sigma * (1.0 - step / dist));
  rows_.clear();
  for (int i = 0; i < nC_; ++i)
    if (pd_.dcds.row(i).norm() > 1e-9) rows_.push_back(i);
  for (int j = 0; j < n_; ++j) {
    lb_[std::size_t(j)] = std::max(pd.sigma(j) - step, -P.max_offset);
    ub_[std::size_t(j)] = std::min(pd.sigma(j) + step, P.max_offset);
    x_[std::size_t(j)] = std::clamp(pd.sigma(j), lb_[std::size_t(j)], ub_[std::size_t(j)]);
  }
  opt_.set_lower_bounds(lb_);
  opt_.set_upper_bounds(ub_);
  opt_.set_min_objective(&OptimFilter::qpObjective, this);
  opt_.remove_inequality_constraints();
  if (!rows_.empty())
    opt_.add_inequality_mconstraint(&OptimFilter::qpConstraints, this, std::vector<double>(rows_.size(), 1e-9));
  solve();
  bool violated = false;
  for (int i : rows_) violated = violated || pd_.cmin(i) < 0;
  for (int j = 0; j < n_; ++j) pd.sigma(j) = x_[std::size_t(j)];
  pd.sigma_rate = (pd.sigma - sigma_prev_) / dt_;
  pd.report = PrimerReport{};
  pd.report.recovering = violated;
  return Status::Ok;
}

inline void OptimFilter::qpConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* self = static_cast<OptimFilter*>(data);
  const double delta = self->c_->governor.params.delta;
  for (unsigned r = 0; r < m; ++r) {
    const int i = self->rows_[r];
    const double gn = self->pd_.dcds.row(i).norm();
    result[r] = delta * gn - self->linearised(i, x, grad ? grad + r * n : nullptr);
  }
}

}  // namespace primer::compare
