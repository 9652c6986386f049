#pragma once
// Optimization-based per-tick filters: the "Optim" comparators of the benchmarks (bench-only code,
// NLopt; not part of the header-only library). All act on the manifold offset σ like the primer
// and use its prediction (predictConstraints / restriction dynamics) and constraint stack,
// so that they differ from it only in how σ is chosen.
//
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
#include <nlopt.hpp>

#include <limits>
#include <memory>
#include <vector>

#include "primer/governor/primed_controller.hpp"

namespace primer_bench {

struct OptimParams {
  int max_eval = 40;        ///< SLSQP evaluations per tick
  double xtol_abs = 1e-7;   ///< σ units
  int segments = 3;         ///< NMPC: pieces of the horizon
  double w_rate = 10.0;     ///< NMPC: weight of the changes between pieces
  double margin = 0.0;      ///< NMPC: c_ik ≥ margin
  double w_slack = 1e4;     ///< soft NMPC: weight of the slack t² (c_ik ≥ (m − t) ‖∂cmin_i/∂σ‖)
  /// QP: safety margin in σ units, cmin_i + g_i (σ − σ_prev) ≥ qp_margin ‖g_i‖; NaN: the
  /// primer's static margin δ (PrimerParams::delta)
  double qp_margin = std::numeric_limits<double>::quiet_NaN();
  bool qp_field_fallback = true;  ///< QP infeasible or a violation predicted: the navigation field's step (else max-min)
};

class OptimFilter {
 public:
  enum class Kind { Slsqp, Nmpc, Qp, NmpcSoft };

  OptimFilter(Kind kind, const primer::PrimedController& c, OptimParams p = {})
      : kind_(kind), p_(p), n_(c.vc.size()), K_(c.governor.params.horizon_points),
        nC_(c.governor.constraints.size()),
        pd_(*c.model, c.vc, c.governor, primer::PrimedControllerData::tablePhases(c)), ws_(*c.model, c.vc.size()),
        v_(c.governor.constraints.layout().size()), cv_(c.governor.constraints.size()) {
    const int nx = kind == Kind::Nmpc ? n_ * p_.segments : kind == Kind::NmpcSoft ? n_ * p_.segments + 1 : n_;
    opt_ = nlopt::opt(nlopt::LD_SLSQP, unsigned(nx));
    opt_.set_maxeval(p_.max_eval);
    opt_.set_xtol_abs(p_.xtol_abs);
    if (kind == Kind::NmpcSoft) {
      opt_.set_min_objective(&OptimFilter::nmpcObjective, this);
      opt_.add_inequality_constraint(&OptimFilter::ballConstraint, this, 1e-12);
      opt_.add_inequality_mconstraint(&OptimFilter::nmpcConstraints, this,
                                      std::vector<double>(std::size_t(K_ * nC_), 1e-6));
      gn_.resize(nC_);
    }
    if (kind == Kind::Qp) {  // the fallback's variables: σ and the worst margin t
      fb_ = nlopt::opt(nlopt::LD_SLSQP, unsigned(n_ + 1));
      fb_.set_maxeval(p_.max_eval);
      fb_.set_xtol_abs(p_.xtol_abs);
      fb_.set_min_objective(&OptimFilter::fbObjective, this);
      // Every constraint row is registered once (rows σ cannot influence are inactive), so a tick
      // does not rebuild the problem.
      opt_.set_min_objective(&OptimFilter::qpObjective, this);
      opt_.add_inequality_constraint(&OptimFilter::ballConstraint, this, 1e-12);
      opt_.add_inequality_mconstraint(&OptimFilter::qpMarginConstraints, this, std::vector<double>(std::size_t(nC_), 1e-9));
      fb_.add_inequality_constraint(&OptimFilter::ballConstraint, this, 1e-12);
      fb_.add_inequality_mconstraint(&OptimFilter::fbConstraints, this, std::vector<double>(std::size_t(nC_), 1e-9));
      xf_.assign(std::size_t(n_) + 1, 0.0);
      lbf_.assign(std::size_t(n_) + 1, 0.0);
      ubf_.assign(std::size_t(n_) + 1, 0.0);
      gn_.resize(nC_);
    }
    x_.assign(std::size_t(nx), 0.0);
    lb_.assign(std::size_t(nx), 0.0);
    ub_.assign(std::size_t(nx), 0.0);
    seg_start_.resize(std::size_t(p_.segments) + 1);
    for (int s = 0; s <= p_.segments; ++s) seg_start_[std::size_t(s)] = s * K_ / p_.segments;
    th_.resize(std::size_t(K_) + 1);
    thd_.resize(std::size_t(K_) + 1);
    C0_.setZero(K_, nC_);
    C1_.setZero(K_, nC_);
  }

  /// One governor tick (a PrimedController::governor_override): updates d.primer.sigma.
  primer::Status update(const primer::PrimedController& c, primer::PrimedControllerData& d, double dt) {
    c_ = &c;
    d_ = &d;
    dt_ = dt;
    ++ticks_;
    pd_.constraint_values = d.primer.constraint_values;  // the ground and bounds of this tick
    return kind_ == Kind::Slsqp ? slsqp() : kind_ == Kind::Qp ? qp() : kind_ == Kind::Nmpc ? nmpc() : nmpcSoft();
  }

  /// The filter as a governor override (shared: the std::function is copied around).
  static primer::PrimedController::GovernorOverride make(Kind kind, const primer::PrimedController& c,
                                                         OptimParams p = {}) {
    auto f = std::make_shared<OptimFilter>(kind, c, p);
    return [f](const primer::PrimedController& cc, primer::PrimedControllerData& d,
               const Eigen::Ref<const Eigen::VectorXd>&, const Eigen::Ref<const Eigen::VectorXd>&,
               double dt) { return f->update(cc, d, dt); };
  }

  long evaluations() const { return evaluations_; }
  long fallbacks() const { return fallbacks_; }  ///< Qp: ticks whose QP was infeasible; NmpcSoft: with slack
  long fieldSteps() const { return field_steps_; }  ///< Qp: ticks that took the navigation field's step
  long ticks() const { return ticks_; }

 private:
  // ---- SLSQP safety filter -----------------------------------------------------------------
  primer::Status slsqp() {
    using namespace primer;
    const PrimedController& c = *c_;
    const PrimerParams& P = c.governor.params;
    PrimerData& pd = d_->primer;
    const HzdData& ctrl = d_->ctrl;
    const Model& m = *c.model;
    // Nominal prediction and forward-difference sensitivities, as primerUpdate steps 1-2.
    const int K = primer::predictConstraints(m, c.vc, c.gains, c.governor, pd_, ctrl.theta, ctrl.dtheta, pd.sigma,
                                             d_->u_free, pd_.C0);
    if (K < 0) return pd.report.status = pd_.report.status;
    for (int i = 0; i < nC_; ++i) {
      int k = 0;
      pd_.cmin(i) = pd_.C0.col(i).head(K).minCoeff(&k);
      pd_.kmin[std::size_t(i)] = k;
    }
    if (finiteDifferenceSensitivities(m, c.vc, c.gains, c.governor, pd_, ctrl.theta, ctrl.dtheta, pd.sigma, d_->u_free,
                                      0, n_) < 0)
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

  static double qpObjective(unsigned n, const double* x, double* grad, void* data) {
    auto* self = static_cast<OptimFilter*>(data);
    double f = 0;
    for (unsigned j = 0; j < n; ++j) {
      const double e = x[j] - self->sigma_des_(j);
      f += e * e;
      if (grad) grad[j] = 2 * e;
    }
    return f;
  }

  /// fc_r = δ ‖g_i‖ − cmin_i − g_i (x − σ_prev) ≤ 0 for the rows i with an influence.
  static void qpConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
    auto* self = static_cast<OptimFilter*>(data);
    const double delta = self->c_->governor.params.delta;
    for (unsigned r = 0; r < m; ++r) {
      const int i = self->rows_[r];
      const double gn = self->pd_.dcds.row(i).norm();
      result[r] = delta * gn - self->linearised(i, x, grad ? grad + r * n : nullptr);
    }
  }

  // ---- QP safety filter on the primer's prediction and rate shaping -----------------------
  /// What the QP and the soft NMPC take from the primer's pipeline, into pd_: steps 1-2 as
  /// primerUpdate (predictTick: the table when enabled, every sensitivity column each tick), the
  /// navigation field pd_.rho and the report's margin (navigationField), the scales
  /// gn_i = ‖∂cmin_i/∂σ‖ with the rows σ influences (rows_), and the step radius_ = r dt, r the
  /// tapered σ̇_max: a Euclidean ball like the primer's ‖σ̇‖ bound.
  /// Returns −1 on a fault (the report copied to the controller's), else whether a violation is
  /// predicted.
  int shapeTick() {
    using namespace primer;
    const PrimedController& c = *c_;
    PrimerData& pd = d_->primer;
    const HzdData& ctrl = d_->ctrl;
    pd_.report = PrimerReport{};
    pd_.sigma = pd.sigma;
    pd_.sigma_rate = pd.sigma_rate;
    sigma_prev_ = pd.sigma;
    if (primer::predictTick(*c.model, c.vc, c.gains, c.governor, pd_, ctrl, d_->u_free, true, n_) < 0) {
      pd.report = pd_.report;
      return -1;
    }
    margin_ = std::isfinite(p_.qp_margin) ? p_.qp_margin : c.governor.params.delta;
    // The field (for the QP's fallback step), the report's margin and whether a violation is
    // predicted, as the primer's step 3.
    const bool violated = primer::navigationField(c.governor, pd_);
    rows_.clear();
    for (int i = 0; i < nC_; ++i) {
      gn_(i) = pd_.dcds.row(i).norm();
      if (influences(i)) rows_.push_back(i);
    }
    const double rate = primer::taperedRate(c.vc, c.governor.params, ctrl.theta);
    radius_ = rate * dt_;
    return violated ? 1 : 0;
  }

  /// The step to x_'s first n entries through max_accel and the box, as the primer's step 6,
  /// into the controller's σ, σ̇ and report.
  void applyStep(bool violated) {
    const primer::PrimerParams& P = c_->governor.params;
    primer::PrimerData& pd = d_->primer;
    for (int j = 0; j < n_; ++j) pd_.tmp_n(j) = (x_[std::size_t(j)] - sigma_prev_(j)) / dt_;
    primer::limitAcceleration(P.max_accel, pd_, pd_.tmp_n, dt_);
    pd.sigma = (sigma_prev_ + dt_ * pd_.tmp_n).cwiseMax(-P.max_offset).cwiseMin(P.max_offset);
    pd.sigma_rate = pd_.tmp_n;
    pd.report = pd_.report;
    pd.report.recovering = violated;
  }

  primer::Status qp() {
    using namespace primer;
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

  /// σ can influence constraint i: ‖∂cmin_i/∂σ‖ = gn_(i) > 1e-9 (after shapeTick).
  bool influences(int i) const { return gn_(i) > 1e-9; }

  /// cmin_i + g_i (x − σ_prev): constraint i's predicted minimum linearised at σ = x (the first
  /// n_ entries of x); with grad, the gradient of −lin, −g_i, into grad[0, n_).
  double linearised(int i, const double* x, double* grad = nullptr) const {
    double lin = pd_.cmin(i);
    for (int j = 0; j < n_; ++j) {
      lin += pd_.dcds(i, j) * (x[j] - sigma_prev_(j));
      if (grad) grad[j] = -pd_.dcds(i, j);
    }
    return lin;
  }

  /// x satisfies the QP's rows (within 1e-6 σ units).
  bool qpFeasible(const double* x) const {
    for (int i : rows_) {
      if (linearised(i, x) < margin_ * gn_(i) - 1e-6 * gn_(i)) return false;
    }
    return true;
  }

  /// The smallest linearised margin min_i (cmin_i + g_i (x − σ_prev)) / ‖g_i‖ (σ units).
  double worstMargin(const double* x) const {
    double w = std::numeric_limits<double>::infinity();
    for (int i : rows_) {
      w = std::min(w, linearised(i, x) / gn_(i));
    }
    return w;
  }

  /// The QP has no solution in the ball (a margin already lost by more than the step can
  /// regain): maximise the worst linearised margin t instead, max t s.t. cmin_i + g_i (σ − σ_prev)
  /// ≥ t ‖g_i‖ in the same ball — the step that recovers fastest (t capped at the margin).
  void fallback() {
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

  /// Scales x − σ_prev (the first n_ entries) back onto the ball ‖x − σ_prev‖ ≤ r where SLSQP left
  /// it outside within its tolerance (or at a corner of the box, when it gave up).
  void intoBall(std::vector<double>& x) const {
    double d2 = 0;
    for (int j = 0; j < n_; ++j) d2 += (x[std::size_t(j)] - sigma_prev_(j)) * (x[std::size_t(j)] - sigma_prev_(j));
    if (d2 <= radius_ * radius_) return;
    const double f = radius_ / std::sqrt(d2);
    for (int j = 0; j < n_; ++j) x[std::size_t(j)] = sigma_prev_(j) + f * (x[std::size_t(j)] - sigma_prev_(j));
  }

  /// ‖x − σ_prev‖² − r² ≤ 0 (the first n_ entries of x).
  static double ballConstraint(unsigned n, const double* x, double* grad, void* data) {
    auto* self = static_cast<OptimFilter*>(data);
    double d2 = 0;
    for (int j = 0; j < self->n_; ++j) {
      const double e = x[j] - self->sigma_prev_(j);
      d2 += e * e;
      if (grad) grad[j] = 2 * e;
    }
    if (grad)
      for (unsigned j = unsigned(self->n_); j < n; ++j) grad[j] = 0;
    return d2 - self->radius_ * self->radius_;
  }

  /// fc_i = margin ‖g_i‖ − cmin_i − g_i (x − σ_prev) ≤ 0 for the rows i with an influence (‖g_i‖ >
  /// 1e-9), −1 (inactive) for the others.
  static void qpMarginConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
    auto* self = static_cast<OptimFilter*>(data);
    for (unsigned r = 0; r < m; ++r) {
      const int i = int(r);
      if (!inactive(self, i, result[r], grad ? grad + r * n : nullptr, n)) continue;
      result[r] = self->margin_ * self->gn_(i) - self->linearised(i, x, grad ? grad + r * n : nullptr);
    }
  }

  static double fbObjective(unsigned n, const double* x, double* grad, void*) {
    if (grad) {
      std::fill(grad, grad + n, 0.0);
      grad[n - 1] = -1.0;
    }
    return -x[n - 1];
  }

  /// A row σ cannot influence: fc = −1 with zero gradient (returns false); true for the others.
  static bool inactive(const OptimFilter* self, int i, double& result, double* grad, unsigned n) {
    if (self->influences(i)) return true;
    result = -1.0;
    if (grad) std::fill(grad, grad + n, 0.0);
    return false;
  }

  /// fc_i = t ‖g_i‖ − cmin_i − g_i (σ − σ_prev) ≤ 0, x = (σ, t) (rows without influence inactive).
  static void fbConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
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

  // ---- NMPC --------------------------------------------------------------------------------
  primer::Status nmpc() {
    using namespace primer;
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

  // ---- Soft NMPC with the primer's rate shaping ---------------------------------------------
  primer::Status nmpcSoft() {
    using namespace primer;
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

  /// The NMPCs' box on σ's pieces: the first within `step` of σ_prev, all within max_offset; x_
  /// warm-started from the last solution (σ_prev on the first tick) and clamped into the box.
  void pieceBounds(double step) {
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

  /// Prediction with σ piecewise constant (segment s on points [seg_start_s, seg_start_{s+1})),
  /// from point k0 on (th_/thd_ hold the path up to k0). Rows of C beyond a fault or the end of
  /// the step (without impact ratio) repeat the last valid row. Returns false on a fault at k0.
  bool predictSegments(const double* x, int k0, Eigen::MatrixXd& C) {
    using namespace primer;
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

  static double nmpcObjective(unsigned n, const double* x, double* grad, void* data) {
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

  /// fc_{k nC + i} = margin − c_i(point k) ≤ 0, gradients by forward differences.
  static void nmpcConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
    auto* self = static_cast<OptimFilter*>(data);
    const auto& ctrl = self->d_->ctrl;
    self->th_[0] = ctrl.theta;
    self->thd_[0] = ctrl.dtheta;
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

  void solve() {
    double f = 0;
    try {
      opt_.optimize(x_, f);
    } catch (const nlopt::roundoff_limited&) {
      // x_ holds the last iterate: keep it (checked below)
    } catch (const std::exception&) {
      // failure: x_ holds the last iterate
    }
    for (std::size_t k = 0; k < x_.size(); ++k)
      x_[k] = std::isfinite(x_[k]) ? std::clamp(x_[k], lb_[k], ub_[k]) : std::clamp(0.0, lb_[k], ub_[k]);
  }

  Kind kind_;
  OptimParams p_;
  int n_, K_, nC_;
  primer::PrimerData pd_;
  primer::HzdData ws_;
  Eigen::VectorXd v_, cv_, sigma_prev_, sigma_des_;
  Eigen::MatrixXd C0_, C1_;
  std::vector<int> rows_, seg_start_;
  std::vector<double> x_, xp_, lb_, ub_, th_, thd_;
  nlopt::opt opt_, fb_;
  std::vector<double> xf_, lbf_, ubf_;
  Eigen::VectorXd gn_;
  double margin_ = 0, radius_ = 0;
  long fallbacks_ = 0, field_steps_ = 0, ticks_ = 0;
  bool warm_ = false;
  double last_min_ = 0;
  long evaluations_ = 0;
  const primer::PrimedController* c_ = nullptr;
  primer::PrimedControllerData* d_ = nullptr;
  double dt_ = 1e-3;
};

}  // namespace primer_bench
