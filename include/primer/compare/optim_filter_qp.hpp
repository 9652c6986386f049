#pragma once
// QP safety filter on the primer's prediction and rate shaping (Kind::Qp): differs from the
// primer (governor/primer_update.hpp) only in how σ is chosen. Per tick, with the filter's own
// PrimerData (the controller's table phases):
//   1-2. predictTick: the tabulated prediction with tangent-linear sensitivities when
//        PrimerParams::table_nodes > 0 (exact with finite differences otherwise), every column;
//   4.   σ̇_max = taperedRate (0 through the impact);
//   the QP  min ‖σ − σ_des‖²  s.t.  cmin_i + g_i (σ − σ_prev) ≥ m ‖g_i‖  (rows with g_i ≠ 0),
//                                   ‖σ − σ_prev‖₂ ≤ r dt,  |σ_j| ≤ max_offset,
//   r = σ̇_max (the primer's ‖σ̇‖ bound), σ_des = σ_prev moved toward 0 by r dt, m = qp_margin
//   (default δ; tuned between δ and ζ). When a violation is predicted (some cmin_i < 0), or the
//   QP has no solution in the ball (a row inside m by more than the step can regain), it takes
//   the primer's own step 4 on the navigation field (navigationField: recovery at the
//   full rate σ̇_max ρ/‖ρ‖, else σ̇_max ρ / max(1, ‖ρ‖)); qp_field_fallback = false instead
//   maximises the worst linearised margin in the ball (max t s.t. cmin_i + g_i Δσ ≥ t ‖g_i‖),
//   which lets σ wander (σ_L in the VLIP, the knee in the five-link) and does not reach the
//   primer's outcome. Then max_accel (limitAcceleration) and the box, as the primer.
//   fieldSteps() counts the ticks that took the field's step: with the tuned margin they are most
//   of them (docs/benchmarks.md), so its outcome is largely the primer's.
//
// Part of compare/optim_filters.hpp, which declares the class and includes this header at its end
// (include that one).
#include "primer/compare/optim_filters.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

namespace primer::compare {

inline primer::Status OptimFilter::qp() {
  const PrimedController& c = *c_;
  const PrimerParams& P = c.governor.params;
  PrimerData& pd = d_->primer;
  const int shaped = shapeTick();
  if (shaped < 0) return pd.report.status;
  const bool violated = shaped == 1;
  const double dist = pd.sigma.norm();
  sigma_des_ = dist <= radius_ ? Eigen::VectorXd::Zero(n_) : Eigen::VectorXd(pd.sigma * (1.0 - radius_ / dist));
  bool feasible = true;
  if (radius_ > 0) {
    for (int j = 0; j < n_; ++j) {
      lb_[std::size_t(j)] = std::max(pd.sigma(j) - radius_, -P.max_offset);
      ub_[std::size_t(j)] = std::min(pd.sigma(j) + radius_, P.max_offset);
      x_[std::size_t(j)] = std::clamp(pd.sigma(j), lb_[std::size_t(j)], ub_[std::size_t(j)]);
    }
    if (!violated) {
      opt_.set_lower_bounds(lb_);
      opt_.set_upper_bounds(ub_);
      solve();
      intoBall(x_);
      feasible = qpFeasible(x_.data());
    }
    if ((violated || !feasible) && p_.qp_field_fallback) {
      ++field_steps_;  // pd_.rho from shapeTick
      const double rn = pd_.rho.norm();
      const double r = violated ? (rn > 1e-12 ? radius_ / rn : 0.0) : radius_ / std::max(1.0, rn);
      for (int j = 0; j < n_; ++j) x_[std::size_t(j)] = std::clamp(sigma_prev_(j) + r * pd_.rho(j), -P.max_offset, P.max_offset);
    } else if (violated || !feasible) {
      fallback();
    }
  } else {
    for (int j = 0; j < n_; ++j) x_[std::size_t(j)] = pd.sigma(j);  // the taper holds σ through the impact
  }
  applyStep(violated);
  fallbacks_ += !feasible;
  return pd.report.status = feasible ? Status::Ok : Status::Infeasible;  // Infeasible: the QP had no solution
}

inline bool OptimFilter::qpFeasible(const double* x) const {
  for (int i : rows_) {
    if (linearised(i, x) < margin_ * gn_(i) - 1e-6 * gn_(i)) return false;
  }
  return true;
}

inline double OptimFilter::worstMargin(const double* x) const {
  double w = std::numeric_limits<double>::infinity();
  for (int i : rows_) {
    w = std::min(w, linearised(i, x) / gn_(i));
  }
  return w;
}

inline void OptimFilter::fallback() {
  const primer::PrimerParams& P = c_->governor.params;
  for (int j = 0; j < n_; ++j) {
    lbf_[std::size_t(j)] = lb_[std::size_t(j)];
    ubf_[std::size_t(j)] = ub_[std::size_t(j)];
    xf_[std::size_t(j)] = std::clamp(sigma_prev_(j), lb_[std::size_t(j)], ub_[std::size_t(j)]);
  }
  lbf_[std::size_t(n_)] = -2 * P.max_offset - 1.0;
  ubf_[std::size_t(n_)] = margin_;
  xf_[std::size_t(n_)] = std::clamp(worstMargin(xf_.data()), lbf_[std::size_t(n_)], ubf_[std::size_t(n_)]);
  fb_.set_lower_bounds(lbf_);
  fb_.set_upper_bounds(ubf_);
  // Keep the better of the QP's iterate (σ_prev when the QP did not run) and the fallback's.
  const double w_qp = worstMargin(x_.data());
  double f = 0;
  try {
    fb_.optimize(xf_, f);
  } catch (const std::exception&) {
    // xf_ holds the last iterate (checked below)
  }
  bool ok = true;
  for (int j = 0; j < n_; ++j) ok = ok && std::isfinite(xf_[std::size_t(j)]);
  if (!ok) return;
  intoBall(xf_);
  if (worstMargin(xf_.data()) > w_qp)
    for (int j = 0; j < n_; ++j) x_[std::size_t(j)] = xf_[std::size_t(j)];
}

inline void OptimFilter::qpMarginConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* self = static_cast<OptimFilter*>(data);
  for (unsigned r = 0; r < m; ++r) {
    const int i = int(r);
    if (!inactive(self, i, result[r], grad ? grad + r * n : nullptr, n)) continue;
    result[r] = self->margin_ * self->gn_(i) - self->linearised(i, x, grad ? grad + r * n : nullptr);
  }
}

inline double OptimFilter::fbObjective(unsigned n, const double* x, double* grad, void*) {
  if (grad) {
    std::fill(grad, grad + n, 0.0);
    grad[n - 1] = -1.0;
  }
  return -x[n - 1];
}

inline void OptimFilter::fbConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* self = static_cast<OptimFilter*>(data);
  const int nn = self->n_;
  for (unsigned r = 0; r < m; ++r) {
    const int i = int(r);
    if (!inactive(self, i, result[r], grad ? grad + r * n : nullptr, n)) continue;
    const double lin = self->linearised(i, x, grad ? grad + r * n : nullptr);
    if (grad) grad[r * n + unsigned(nn)] = self->gn_(i);
    result[r] = x[nn] * self->gn_(i) - lin;
  }
}

}  // namespace primer::compare
