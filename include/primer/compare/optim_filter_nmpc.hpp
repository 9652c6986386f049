#pragma once
// Short-horizon NMPC (Kind::Nmpc). σ piecewise constant on `segments` pieces of the governor's
// horizon; the prediction with that time-varying σ; every horizon point's constraint values as
// inequality constraints (c_ik ≥ 0, steady state at each point as for the primer);
//     min Σ_s ‖σ_s‖² + w_rate Σ_s ‖σ_s − σ_{s−1}‖²   (σ_0 = σ_prev),  |σ_1 − σ_prev| ≤ σ̇_max dt;
// constraint gradients by forward differences of the prediction (re-predicted from the start of the
// perturbed segment), SLSQP warm-started from the previous solution, at most max_eval evaluations.
// The first segment is applied.
//
// Soft NMPC with the primer's rate shaping (Kind::NmpcSoft): the same NMPC, but the first piece in
// the primer's ball ‖σ_1 − σ_prev‖ ≤ r dt (r = σ̇_max tapered, the full σ̇_max when a violation
// is predicted, as the QP filter), every point's constraints with a margin in σ units and a slack
// t ≥ 0 that keeps the problem feasible,  c_ik ≥ (qp_margin − t) ‖∂cmin_i/∂σ‖  (the scales
// ‖∂cmin_i/∂σ‖ from the primer's prediction at the start of the tick, rows σ cannot influence
// inactive), and w_slack t² in the objective; then max_accel and the box. A tick whose solution
// relaxes the margin by more than 1 % (t > 0.01 m) returns Infeasible, as the primer does on a
// conflict (counted by fallbacks()). With hard constraints instead of the slack an infeasible
// tick would apply SLSQP's last iterate (docs/benchmarks.md: violations, and non-finite inputs at
// larger margins). It is an optimiser in every tick: nothing of the primer's field step.
//
// Part of compare/optim_filters.hpp, which declares the class and includes this header at its end
// (include that one).
#include "primer/compare/optim_filters.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <vector>

namespace primer::compare {

inline primer::Status OptimFilter::nmpc() {
  const PrimedController& c = *c_;
  const PrimerParams& P = c.governor.params;
  PrimerData& pd = d_->primer;
  sigma_prev_ = pd.sigma;
  pieceBounds(P.max_rate * dt_);
  opt_.set_lower_bounds(lb_);
  opt_.set_upper_bounds(ub_);
  opt_.set_min_objective(&OptimFilter::nmpcObjective, this);
  opt_.remove_inequality_constraints();
  opt_.add_inequality_mconstraint(&OptimFilter::nmpcConstraints, this,
                                  std::vector<double>(std::size_t(K_ * nC_), 1e-6));
  solve();
  for (int j = 0; j < n_; ++j) pd.sigma(j) = x_[std::size_t(j)];
  pd.sigma_rate = (pd.sigma - sigma_prev_) / dt_;
  pd.report = PrimerReport{};
  pd.report.recovering = last_min_ < p_.margin;
  return Status::Ok;
}

inline primer::Status OptimFilter::nmpcSoft() {
  const PrimerParams& P = c_->governor.params;
  PrimerData& pd = d_->primer;
  const int shaped = shapeTick();  // the scales ‖∂cmin_i/∂σ‖ and the ball
  if (shaped < 0) return pd.report.status;
  pieceBounds(radius_);
  const std::size_t t = std::size_t(p_.segments * n_);  // the slack
  lb_[t] = 0;
  ub_[t] = 10 * P.max_offset;
  x_[t] = 0;
  if (radius_ > 0) {
    opt_.set_lower_bounds(lb_);
    opt_.set_upper_bounds(ub_);
    solve();
    intoBall(x_);
  } else {
    for (int j = 0; j < n_; ++j) x_[std::size_t(j)] = pd.sigma(j);  // the taper holds σ through the impact
  }
  applyStep(shaped == 1);
  const bool softened = radius_ > 0 && x_[t] > 0.01 * margin_;  // the margin relaxed by more than 1 %
  fallbacks_ += softened;
  return pd.report.status = softened ? Status::Infeasible : Status::Ok;
}

inline void OptimFilter::pieceBounds(double step) {
  const primer::PrimerParams& P = c_->governor.params;
  const Eigen::VectorXd& sigma = d_->primer.sigma;
  for (int s = 0; s < p_.segments; ++s)
    for (int j = 0; j < n_; ++j) {
      const std::size_t k = std::size_t(s * n_ + j);
      lb_[k] = s == 0 ? std::max(sigma(j) - step, -P.max_offset) : -P.max_offset;
      ub_[k] = s == 0 ? std::min(sigma(j) + step, P.max_offset) : P.max_offset;
      if (!warm_) x_[k] = sigma(j);
      x_[k] = std::clamp(x_[k], lb_[k], ub_[k]);
    }
  warm_ = true;
}

inline bool OptimFilter::predictSegments(const double* x, int k0, Eigen::MatrixXd& C) {
  const PrimedController& c = *c_;
  const PrimerParams& P = c.governor.params;
  const Model& m = *c.model;
  const double h = primer::predictionStep(P);
  const double dir = c.vc.phaseSpan() > 0 ? 1.0 : -1.0;
  double th = th_[std::size_t(k0)], thd = thd_[std::size_t(k0)];
  int s = 0;
  while (s + 1 < p_.segments && seg_start_[std::size_t(s + 1)] <= k0) ++s;
  ManifoldPoint mp;
  for (int k = k0; k < K_; ++k) {
    if (s + 1 < p_.segments && k >= seg_start_[std::size_t(s + 1)]) ++s;
    ++evaluations_;
    const Eigen::Map<const Eigen::VectorXd> sig(x + s * n_, n_);
    const Status st = restrictionDynamics(m, c.vc, c.gains, ws_, th, thd, sig, d_->u_free, mp);
    if (st != Status::Ok) {
      if (k == 0) return false;
      for (int r = k; r < K_; ++r) C.row(r) = C.row(k - 1);
      return true;
    }
    primer::packManifold(m, ws_, v_);
    c.governor.constraints.evaluate(v_, d_->primer.constraint_values, cv_, nullptr);
    C.row(k) = cv_.transpose();
    th_[std::size_t(k)] = th;
    thd_[std::size_t(k)] = thd;
    thd += mp.ddtheta * h;
    th += thd * h;
    if (dir * (th - c.vc.theta_minus) > 0) {
      if (!std::isfinite(P.impact_velocity_ratio)) {
        for (int r = k + 1; r < K_; ++r) C.row(r) = C.row(k);
        return true;
      }
      th = c.vc.theta_plus + (th - c.vc.theta_minus);
      thd *= P.impact_velocity_ratio;
    }
  }
  return true;
}

inline double OptimFilter::nmpcObjective(unsigned n, const double* x, double* grad, void* data) {
  auto* self = static_cast<OptimFilter*>(data);
  const int nn = self->n_;
  const bool soft = self->kind_ == Kind::NmpcSoft;
  const unsigned ns = soft ? n - 1 : n;  // σ's pieces, then (soft) the slack t
  double f = 0;
  for (unsigned k = 0; k < ns; ++k) {
    f += x[k] * x[k];
    if (grad) grad[k] = 2 * x[k];
  }
  if (soft) {
    f += self->p_.w_slack * x[ns] * x[ns];
    if (grad) grad[ns] = 2 * self->p_.w_slack * x[ns];
  }
  for (int s = 0; s < self->p_.segments; ++s)
    for (int j = 0; j < nn; ++j) {
      const double prev = s == 0 ? self->sigma_prev_(j) : x[(s - 1) * nn + j];
      const double e = x[s * nn + j] - prev;
      f += self->p_.w_rate * e * e;
      if (grad) {
        grad[s * nn + j] += 2 * self->p_.w_rate * e;
        if (s > 0) grad[(s - 1) * nn + j] -= 2 * self->p_.w_rate * e;
      }
    }
  return f;
}

inline void OptimFilter::nmpcConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto* self = static_cast<OptimFilter*>(data);
  const auto& ctrl = self->d_->ctrl;
  self->th_[0] = ctrl.outputs.theta;
  self->thd_[0] = ctrl.outputs.dtheta;
  if (!self->predictSegments(x, 0, self->C0_)) {
    for (unsigned r = 0; r < m; ++r) result[r] = 1.0;
    if (grad) std::fill(grad, grad + std::size_t(m) * n, 0.0);
    self->last_min_ = -1;
    return;
  }
  const int K = self->K_, nC = self->nC_;
  self->last_min_ = self->C0_.minCoeff();
  const bool soft = self->kind_ == Kind::NmpcSoft;
  // Soft: the margin in σ units less the slack, (m − t) ‖∂cmin_i/∂σ‖, and rows σ cannot influence
  // inactive, as the QP's.
  const auto inert = [&](int i) { return soft && !self->influences(i); };
  const auto margin = [&](int i) { return soft ? self->margin_ * self->gn_(i) : self->p_.margin; };
  for (int k = 0; k < K; ++k)
    for (int i = 0; i < nC; ++i)
      result[k * nC + i] = inert(i) ? -1.0 : margin(i) - self->C0_(k, i) - (soft ? x[n - 1] * self->gn_(i) : 0.0);
  if (!grad) return;
  const double eps = self->c_->governor.params.fd_step;
  self->xp_.assign(x, x + n);
  // The path up to a segment's start does not depend on it: keep the nominal th_/thd_ there.
  std::vector<double> th0 = self->th_, thd0 = self->thd_;
  const unsigned ns = soft ? n - 1 : n;  // the slack's gradient is analytic (below)
  for (unsigned v = 0; v < ns; ++v) {
    const int s = int(v) / self->n_, k0 = self->seg_start_[std::size_t(s)];
    self->th_ = th0;
    self->thd_ = thd0;
    self->xp_[v] += eps;
    self->C1_.topRows(k0) = self->C0_.topRows(k0);
    if (!self->predictSegments(self->xp_.data(), k0, self->C1_)) self->C1_ = self->C0_;
    self->xp_[v] -= eps;
    for (int k = 0; k < K; ++k)
      for (int i = 0; i < nC; ++i) grad[std::size_t(k * nC + i) * n + v] = -(self->C1_(k, i) - self->C0_(k, i)) / eps;
  }
  self->th_ = th0;
  self->thd_ = thd0;
  for (int i = 0; i < nC && soft; ++i)
    for (int k = 0; k < K; ++k) {
      double* g = grad + std::size_t(k * nC + i) * n;
      if (inert(i)) std::fill(g, g + n, 0.0);
      else g[n - 1] = -self->gn_(i);
    }
}

}  // namespace primer::compare
