#pragma once
// Optimization-based per-tick filters: the "Optim" comparators of the benchmarks (bench-only code,
// NLopt; not part of the header-only library). All act on the manifold offset σ like the primer
// and use its prediction (predictConstraints / restriction dynamics) and constraint stack,
// so that they differ from it only in how σ is chosen.
//
// One class, OptimFilter, with Kind selecting the filter; each filter's tick is in its own header,
// included at the end of this one: optim_filter_slsqp.hpp (Kind::Slsqp), optim_filter_qp.hpp
// (Kind::Qp) and optim_filter_nmpc.hpp (Kind::Nmpc, Kind::NmpcSoft), where each is described.
#include <nlopt.hpp>

#include <limits>
#include <memory>
#include <vector>

#include "primer/control/primed_controller.hpp"

namespace primer::compare {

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
  // Each filter's tick, in its own header: optim_filter_slsqp.hpp, optim_filter_qp.hpp and
  // optim_filter_nmpc.hpp (nmpc and nmpcSoft).
  primer::Status slsqp();
  primer::Status qp();
  primer::Status nmpc();
  primer::Status nmpcSoft();

  // ---- shared by the filters ----------------------------------------------------------------
  /// ‖σ − σ_des‖² (SLSQP's and the QP's objective).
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
    const double rate = primer::taperedRate(c.vc, c.governor.params, ctrl.outputs.theta);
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

  /// A row σ cannot influence: fc = −1 with zero gradient (returns false); true for the others.
  static bool inactive(const OptimFilter* self, int i, double& result, double* grad, unsigned n) {
    if (self->influences(i)) return true;
    result = -1.0;
    if (grad) std::fill(grad, grad + n, 0.0);
    return false;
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

  // ---- the SLSQP filter's rows (optim_filter_slsqp.hpp) ---------------------------------------
  /// fc_r = δ ‖g_i‖ − cmin_i − g_i (x − σ_prev) ≤ 0 for the rows i with an influence.
  static void qpConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data);

  // ---- the QP filter's (optim_filter_qp.hpp) --------------------------------------------------
  /// x satisfies the QP's rows (within 1e-6 σ units).
  bool qpFeasible(const double* x) const;

  /// The smallest linearised margin min_i (cmin_i + g_i (x − σ_prev)) / ‖g_i‖ (σ units).
  double worstMargin(const double* x) const;

  /// The QP has no solution in the ball (a margin already lost by more than the step can
  /// regain): maximise the worst linearised margin t instead, max t s.t. cmin_i + g_i (σ − σ_prev)
  /// ≥ t ‖g_i‖ in the same ball — the step that recovers fastest (t capped at the margin).
  void fallback();

  /// fc_i = margin ‖g_i‖ − cmin_i − g_i (x − σ_prev) ≤ 0 for the rows i with an influence (‖g_i‖ >
  /// 1e-9), −1 (inactive) for the others.
  static void qpMarginConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data);

  static double fbObjective(unsigned n, const double* x, double* grad, void*);

  /// fc_i = t ‖g_i‖ − cmin_i − g_i (σ − σ_prev) ≤ 0, x = (σ, t) (rows without influence inactive).
  static void fbConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data);

  // ---- the NMPCs' (optim_filter_nmpc.hpp) -----------------------------------------------------
  /// The NMPCs' box on σ's pieces: the first within `step` of σ_prev, all within max_offset; x_
  /// warm-started from the last solution (σ_prev on the first tick) and clamped into the box.
  void pieceBounds(double step);

  /// Prediction with σ piecewise constant (segment s on points [seg_start_s, seg_start_{s+1})),
  /// from point k0 on (th_/thd_ hold the path up to k0). Rows of C beyond a fault or the end of
  /// the step (without impact ratio) repeat the last valid row. Returns false on a fault at k0.
  bool predictSegments(const double* x, int k0, Eigen::MatrixXd& C);

  static double nmpcObjective(unsigned n, const double* x, double* grad, void* data);

  /// fc_{k nC + i} = margin − c_i(point k) ≤ 0, gradients by forward differences.
  static void nmpcConstraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data);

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

}  // namespace primer::compare

#include "primer/compare/optim_filter_nmpc.hpp"
#include "primer/compare/optim_filter_qp.hpp"
#include "primer/compare/optim_filter_slsqp.hpp"
