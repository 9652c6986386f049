#pragma once
// The primer update law: an optimization-free explicit reference governor (ERG; Nicotra and
// Garone) acting on the manifold offset σ (eq 11), as laid out in docs/primer.md.
//
//   σ̇ = σ̇_max · ρ(σ) / max(1, ‖ρ‖)   (no violation predicted)
//   σ̇ = σ̇_max · ρ / ‖ρ‖              (a violation is predicted: recover)
//
// - Prediction: the internal state (θ, θ̇) is propagated along the restriction dynamics (eq 9) on
//   Γ_σ (with the post-impact transition c(s) while the controller tracks it) over a short
//   horizon; the constraints are evaluated on those steady-state points (inputs and GRF are
//   algebraic there, as in Section 4 of the paper), and the state constraints also carry the
//   output error's closed-form decay e^{At} z̃ (output_transient.hpp), which replaces the ERG's
//   dynamic safety margin (docs/theory.md, "The output transient").
// - Navigation field ρ: attraction to the target σ_r = 0 (the undeformed gait) plus repulsion from
//   each predicted constraint boundary within the influence margin ζ, along its σ-gradient.
// - The "extra condition" for convergence to Γ_σ with time-varying σ is the rate bound σ̇_max: the
//   outputs follow σ through the stable filter K_p/(s² + K_d s + K_p), so the tracking error stays
//   below ‖K_d K_p⁻¹‖ σ̇_max (scalar gains: k_d/k_p · σ̇_max) once transients decay (tested).
// - Input-aware acceleration bound: through the same filter (eq 6, eq:output-dyn) the outputs' ÿ stay below
//   sup ‖σ̈‖ (its impulse response is positive with unit gain), so the input a moving σ adds to the
//   steady state is at most |(L_gL_fh)⁻¹| σ̈; σ̈ is bounded so that this fits in the margin the
//   steady-state inputs leave to the model's limits, σ̇ so that it can reverse within the
//   prediction horizon (a violation seen at its end is still met) and brake in time for the
//   impact taper.
#include <limits>

#include "primer/governor/constraints.hpp"
#include "primer/governor/deformation.hpp"
#include "primer/governor/output_transient.hpp"
#include "primer/hzd/zero_dynamics_table.hpp"
#include "primer/model/input_limits.hpp"

namespace primer {

struct PrimerParams {
  double horizon = 0.08;    ///< s, prediction of the internal state
  int horizon_points = 8;   ///< evaluation points over the horizon (horizon and points are read
                            ///< when PrimerData is built)
  double max_rate = 1.5;    ///< σ̇_max, output units per second (the "extra condition")
  double impact_velocity_ratio = std::numeric_limits<double>::quiet_NaN();  ///< θ̇⁺/θ̇⁻ of the
      ///< gait's phase reset; when set, the prediction continues into the next step
  double eta = 0.01;        ///< attraction smoothing radius (σ units)
  double zeta = 0.06;       ///< influence margin of the repulsion (σ units)
  double delta = 0.01;      ///< static safety margin (σ units)
  double fd_step = 1e-5;    ///< finite-difference step for ∂c/∂σ (exact prediction; on the table
                            ///< they are tangent-linear)
  double max_offset = 0.5;  ///< box bound on each |σ_i|
  double max_accel = std::numeric_limits<double>::infinity();  ///< bound on ‖σ̈‖: limits the
      ///< output accelerations (and so the inputs) a moving deformation demands
  bool output_transient = true;  ///< add the output error's decay e^{At} z̃ to the predicted state
      ///< constraints (output_transient.hpp)
  bool input_aware = true;  ///< also bound ‖σ̈‖ by the steady-state inputs' margin to the model's
      ///< limits (inputAccelBound), and brake σ̇ in time for the impact taper
  double impact_taper = 0.1;  ///< phase interval before the impact over which σ̇_max tapers to 0:
      ///< the deformed manifold is impact-invariant only if σ does not move through the impact
  int sensitivity_outputs = 0;  ///< outputs whose sensitivity columns ∂c/∂σ_j are re-differentiated
      ///< per tick, in turn (round-robin; the others keep their values from earlier ticks of the
      ///< same step); 0: all of them every tick (exact). 1 makes an exact tick 2 predictions instead
      ///< of 1 + n_out (docs/benchmarks.md); the first tick of a step and the tick after a fault
      ///< always differentiate all
  int table_nodes = 0;  ///< > 0: the prediction interpolates tabulated zero dynamics with this many
      ///< nodes over the step (zero_dynamics_table.hpp) instead of evaluating eqs 9-10 at every
      ///< point; 0: exact evaluation. Read when PrimerData is built. A tick the table cannot serve (θ
      ///< outside it, a fault near θ, α changing sign) falls back to the exact prediction
  double table_tolerance = 0.05;  ///< widest σ distance (∞-norm, output units) at which a table
      ///< node is kept before it is re-evaluated at the current σ
  double table_accuracy = 1e-3;   ///< relative error of a node's σ-linearisation that its own
      ///< tolerance aims at (measured at each re-evaluation; within table_tolerance / 64 … table_tolerance)
};

/// The prediction's time step: horizon_points points over the horizon.
inline double predictionStep(const PrimerParams& P) { return P.horizon / std::max(1, P.horizon_points - 1); }

/// Immutable governor description: constraints, parameters and the σ–ω map.
struct PrimerGovernor {
  ConstraintStack constraints;
  PrimerParams params;
  Deformation deformation;

  PrimerGovernor(ConstraintStack c, const ControllerGains& g, PrimerParams p = {})
      : constraints(std::move(c)), params(p), deformation(checkedGains(g).Kp, g.Kd) {
    const Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(errorDynamicsMatrix(g.Kp, g.Kd), false).eigenvalues();
    if (!(eig.real().maxCoeff() < 0))
      throw InputError("PrimerGovernor: the output-error dynamics are not stable for these gains "
                       "(A = [[0, I], [-Kp, -Kd]] has an eigenvalue with real part >= 0)");
  }

 private:
  static const ControllerGains& checkedGains(const ControllerGains& g) {
    if (g.Kp.rows() != g.Kp.cols() || g.Kd.rows() != g.Kp.rows() || g.Kd.cols() != g.Kp.rows())
      throw InputError("PrimerGovernor: Kp and Kd must be square and of the same size");
    if (!g.Kp.allFinite() || !g.Kd.allFinite()) throw InputError("PrimerGovernor: gains are not finite");
    return g;
  }
};

/// What the governor decided in one tick, for logs and plots.
struct PrimerReport {
  Status status = Status::Ok;
  bool recovering = false;  ///< a steady-state violation was predicted
  int violations = 0;       ///< constraints whose predicted minimum is below zero
  int unreachable = -1;     ///< a violated constraint σ cannot move (Status::Unreachable), or −1
  int critical = -1;        ///< constraint with the smallest normalised margin
  double margin = std::numeric_limits<double>::infinity();  ///< its margin in σ units
  double accel_bound = std::numeric_limits<double>::infinity();  ///< the ‖σ̈‖ bound of this tick
  double phase_at_fault = 0;  ///< θ where a fault was found: the prediction point, or for lost
                              ///< transversality the θ at which α crosses zero
  bool tabulated = false;     ///< the prediction used the zero-dynamics table (table_nodes > 0)
};

/// One point of the tabulated prediction: the internal state and where it sits in the table.
struct TabulatedPoint {
  double theta = 0, dtheta = 0, ddtheta = 0;
  ZeroDynamicsTable::Stencil stencil;
};

/// Workspace of the governor (one per controller/thread).
struct PrimerData {
  HzdData hzd;                 ///< restriction-dynamics scratch
  Eigen::VectorXd sigma;       ///< applied offset σ (state of the governor)
  Eigen::VectorXd sigma_rate;  ///< σ̇ of the last tick
  Eigen::VectorXd v, c, cmin;  ///< constraint argument, values, horizon minima
  Eigen::MatrixXd C0, C1;      ///< constraint values along the nominal / perturbed prediction
  Eigen::MatrixXd T;           ///< the output transient's share of C0 (state constraints)
  std::vector<int> kmin;       ///< horizon index of each constraint's minimum
  Eigen::VectorXd v0;          ///< v at the current internal state
  Eigen::MatrixXd dcds;        ///< ∂c_i/∂σ at those points (rows)
  Eigen::MatrixXd grad_v;      ///< ∂c/∂v at the current point
  Eigen::VectorXd c0, sig_tmp, rho, z, gz, phiz, tmp_n, unit, gain_col;
  // Tabulated prediction (table_nodes > 0): each point's state, stencil, coefficients, v and
  // tangents (rows 3j … 3j + 2: ∂θ, ∂θ̇, ∂θ̈ by σ_j), for the tangent-linear sensitivities.
  std::vector<TabulatedPoint> path;
  Eigen::MatrixXd path_w, path_v, path_tangent;
  Eigen::VectorXd tan_a, tan_b, dv;  ///< ∂θ/∂σ, ∂θ̇/∂σ at the current point; ∂v/∂σ_j
  Eigen::RowVectorXd grad_row;       ///< a custom constraint's gradient
  PrimerReport report;
  bool dcds_valid = false;  ///< dcds holds every column from this step (sensitivity_outputs > 0)
  int next_output = 0;      ///< the round-robin's next column
  int step_rows = 0;        ///< prediction points before the next impact (the transient ends there)
  double last_theta = 0;    ///< θ of the last tick (a step boundary invalidates dcds)
  std::vector<char> rows_needed;  ///< horizon points whose perturbed constraints the sensitivities use
  ZeroDynamicsTable table;        ///< tabulated zero dynamics (used when table_nodes > 0)
  OutputTransient transient;      ///< e^{A t_k} at the prediction's points

  /// table_phases: node phases of the zero-dynamics table (used when params.table_nodes > 0);
  /// empty: table_nodes nodes uniform in s (PrimedControllerData passes OrbitTable::tablePhases
  /// of the thruster window's target orbit when it has one).
  PrimerData(const Model& m, const VirtualConstraints& vc, const PrimerGovernor& gov,
             std::vector<double> table_phases = {})
      : hzd(m, vc.size()), sigma(Eigen::VectorXd::Zero(vc.size())), sigma_rate(Eigen::VectorXd::Zero(vc.size())),
        v(Eigen::VectorXd::Zero(gov.constraints.layout().size())), c(gov.constraints.size()),
        cmin(gov.constraints.size()),
        C0(std::max(1, gov.params.horizon_points), gov.constraints.size()),
        C1(std::max(1, gov.params.horizon_points), gov.constraints.size()),
        T(std::max(1, gov.params.horizon_points), gov.constraints.size()), kmin(gov.constraints.size()),
        v0(gov.constraints.layout().size()),
        dcds(gov.constraints.size(), vc.size()),
        grad_v(gov.constraints.size(), gov.constraints.layout().size()), c0(gov.constraints.size()),
        sig_tmp(vc.size()), rho(vc.size()), z(2 * vc.size()), gz(2 * vc.size()), phiz(2 * vc.size()),
        tmp_n(vc.size()), unit(vc.size()), gain_col(vc.size()), tan_a(vc.size()), tan_b(vc.size()),
        dv(gov.constraints.layout().size()), grad_row(gov.constraints.layout().size()),
        rows_needed(std::size_t(std::max(1, gov.params.horizon_points)), 0),
        table(m, vc.size(),
              table_phases.empty() ? ZeroDynamicsTable::uniformPhases(gov.params.table_nodes) : std::move(table_phases),
              gov.params.table_tolerance, gov.params.table_accuracy),
        transient(gov.deformation.Kp, gov.deformation.Kd,
                  predictionStep(gov.params), gov.params.horizon_points) {
    const int points = std::max(1, gov.params.horizon_points);
    path.resize(std::size_t(points));
    path_w.resize(table.size(), points);
    path_v.resize(v.size(), points);
    path_tangent.resize(3 * vc.size(), points);
  }
};

namespace detail {
/// Fills v = [q; q̇; u; F] from the restriction-dynamics workspace.
inline void packManifold(const Model& m, const HzdData& ws, Eigen::VectorXd& v) {
  v.segment(0, m.nq) = ws.q;
  v.segment(m.nq, m.nq) = ws.dq;
  v.segment(2 * m.nq, m.nu()) = ws.u;
  v.segment(2 * m.nq + m.nu(), m.nc()) = ws.F;
}
}  // namespace detail

/// Steady-state constraint values on Γ_σ at (θ, θ̇) into pd.c (v packed into pd.v).
template <class D1, class D2>
Status steadyStateConstraints(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                              const PrimerGovernor& gov, PrimerData& pd, double theta, double dtheta,
                              const Eigen::MatrixBase<D1>& sigma, const Eigen::MatrixBase<D2>& u_free,
                              ManifoldPoint& mp) {
  const Status st = restrictionDynamics(m, vc, g, pd.hzd, theta, dtheta, sigma, u_free, mp);
  if (st != Status::Ok) return st;
  detail::packManifold(m, pd.hzd, pd.v);
  gov.constraints.evaluate(pd.v, pd.c, nullptr);
  return Status::Ok;
}

namespace detail {
/// The θ in the bracket (a, b) where α (eq 5) crosses zero on Γ_σ, given α(a) = fa and α(b) = fb
/// of opposite signs: Illinois regula falsi on α(θ), which depends on the configuration only.
/// Fault path only (a few restriction-dynamics evaluations, no allocation).
template <class D1, class D2>
double alphaZero(const Model& m, const VirtualConstraints& vc, const ControllerGains& g, HzdData& ws,
                 double a, double fa, double b, double fb, const Eigen::MatrixBase<D1>& sigma,
                 const Eigen::MatrixBase<D2>& u_free) {
  ManifoldPoint p;
  double c = 0.5 * (a + b);
  int side = 0;
  for (int it = 0; it < 80; ++it) {
    c = (a * fb - b * fa) / (fb - fa);
    if (!(c > std::min(a, b) && c < std::max(a, b))) c = 0.5 * (a + b);
    const Status st = restrictionDynamics(m, vc, g, ws, c, 0.0, sigma, u_free, p);
    if (st != Status::Ok || std::abs(b - a) <= 1e-13 * (1.0 + std::abs(c))) return c;  // α ≈ 0 or converged
    if ((p.alpha > 0) == (fa > 0)) {
      a = c;
      fa = p.alpha;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = c;
      fb = p.alpha;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  return c;
}

/// After a prediction step: when θ passed θ⁻, continues into the next step (θ from θ⁺ on, θ̇
/// scaled by the impact's velocity ratio). Returns kSameStep, kNextStep, or kEnd when the ratio
/// is not known (the prediction ends with the step).
enum StepChange { kSameStep, kNextStep, kEnd };
inline StepChange nextStep(const VirtualConstraints& vc, const PrimerParams& P, double dir, double& th, double& thd) {
  if (!(dir * (th - vc.theta_minus) > 0)) return kSameStep;
  if (!std::isfinite(P.impact_velocity_ratio)) return kEnd;
  th = vc.theta_plus + (th - vc.theta_minus);
  thd *= P.impact_velocity_ratio;
  return kNextStep;
}

/// Propagates (θ, θ̇) along eq 9 on Γ_σ from the measured internal state and stores every
/// horizon point's constraint values as a row of C. Returns the number of points, or −1 on a
/// fault (status and phase in the report). Stops after max_points points (< 0: the horizon).
/// v_first, if given, receives v = [q; q̇; u; F] of the first point (the current steady state).
template <class D1, class D2>
int predictConstraints(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                       const PrimerGovernor& gov, PrimerData& pd, double th, double thd,
                       const Eigen::MatrixBase<D1>& sigma, const Eigen::MatrixBase<D2>& u_free,
                       Eigen::MatrixXd& C, int max_points = -1, Eigen::VectorXd* v_first = nullptr) {
  const PrimerParams& P = gov.params;
  const int points = max_points < 0 ? P.horizon_points : std::min(max_points, P.horizon_points);
  const double h = predictionStep(P);
  const double dir = vc.dtheta() > 0 ? 1.0 : -1.0;
  // The post-impact transition in pd.hzd (predictTick) belongs to this step only.
  struct RestoreTransition {
    HzdData& ws;
    double end;
    ~RestoreTransition() { ws.transition_end = end; }
  } restore{pd.hzd, pd.hzd.transition_end};
  ManifoldPoint mp;
  double prev_alpha = 0, prev_th = th;  // prev_alpha = 0: no previous point on this step
  int k = 0;
  for (; k < points; ++k) {
    const Status st = steadyStateConstraints(m, vc, g, gov, pd, th, thd, sigma, u_free, mp);
    if (st != Status::Ok) {
      pd.report.status = st;
      pd.report.phase_at_fault = th;
      return -1;
    }
    // α changed sign since the previous point: the prediction stepped over a zero of α (loss of
    // transversality, eq 5), where eq 9 is singular. Report it at the θ where α crosses zero,
    // instead of predicting through the singularity.
    if (prev_alpha * mp.alpha < 0) {
      pd.report.status = Status::LostTransversality;
      pd.report.phase_at_fault = alphaZero(m, vc, g, pd.hzd, prev_th, prev_alpha, th, mp.alpha, sigma, u_free);
      return -1;
    }
    // A custom constraint, friction coefficient or bound that evaluates to NaN/Inf.
    if (!pd.c.allFinite()) {
      pd.report.status = Status::NonFiniteInput;
      pd.report.phase_at_fault = th;
      return -1;
    }
    prev_alpha = mp.alpha;
    prev_th = th;
    C.row(k) = pd.c.transpose();
    if (k == 0 && v_first) *v_first = pd.v;
    thd += mp.ddtheta * h;  // semi-implicit Euler along eq 9
    th += thd * h;
    const StepChange step = nextStep(vc, P, dir, th, thd);
    if (step == kEnd) return k + 1;
    if (step == kNextStep) {
      if (pd.step_rows > k + 1) pd.step_rows = k + 1;
      prev_alpha = 0;  // a new step: α of the old one is not comparable
      pd.hzd.transition_end = -1;
    }
  }
  return k;
}

/// predictConstraints on the zero-dynamics table (PrimerParams::table_nodes > 0): the same points
/// and rules, the coefficients of eqs 9-10 and of the inputs and GRF interpolated instead of
/// evaluated (zero_dynamics_table.hpp). Along the way it propagates the path's tangents for the
/// `columns` outputs from `first` on (cyclic), a_j = ∂θ/∂σ_j and b_j = ∂θ̇/∂σ_j, zero at the
/// measured state, by differentiating its own recursion (eq 9 differentiated; docs/theory.md):
///   ∂θ̈ = (−θ̈ ∂α − θ̇² ∂β_1 − ∂β_2 + ∂b_fᵀ u_f − 2 β_1 θ̇ b_j) / α,  ∂w = ∂w/∂σ_j + a_j ∂w/∂θ,
///   b_j ← b_j + h ∂θ̈,  a_j ← a_j + h b_j  (b_j scales with θ̇ at a phase reset),
/// and keeps each point's coefficients, v and stencil for tabulatedSensitivities. Returns the
/// number of points, −1 on a fault, or kTableMiss when the table cannot serve the prediction
/// (θ outside it, a fault near θ, α changing sign or vanishing): the caller then predicts
/// exactly, which reports any fault.
constexpr int kTableMiss = -2;
template <class D1, class D2>
int predictTabulated(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                     const PrimerGovernor& gov, PrimerData& pd, double th, double thd,
                     const Eigen::MatrixBase<D1>& sigma, const Eigen::MatrixBase<D2>& u_free, Eigen::MatrixXd& C,
                     int first = 0, int columns = 0) {
  const PrimerParams& P = gov.params;
  const double h = predictionStep(P);
  const double dir = vc.dtheta() > 0 ? 1.0 : -1.0;
  ZeroDynamicsTable& T = pd.table;
  const int n = vc.size(), nf = T.dynamicsSize() - 3;
  const Eigen::VectorXd& w = T.coefficients();
  const Eigen::VectorXd& wt = T.thetaDerivative();
  const Eigen::MatrixXd& ws = T.sigmaDerivative();
  pd.tan_a.setZero();
  pd.tan_b.setZero();
  double alpha0 = 0;
  int k = 0;
  for (; k < P.horizon_points; ++k) {
    if (!T.interpolate(th, T.size())) return kTableMiss;
    double alpha = 0;
    const double ddth = T.ddtheta(w, thd, u_free, alpha);  // eq 9
    if (k == 0) alpha0 = alpha;
    if (!(alpha * alpha0 > 0) || !(std::abs(alpha) > 1e-9) || !std::isfinite(ddth)) return kTableMiss;
    manifoldState(m, vc, pd.hzd, th, thd, sigma);  // q, q̇ = ν θ̇ on Γ_σ
    T.inputsAndForces(w, g, ddth, thd, u_free, pd.hzd.u, pd.hzd.F);
    packManifold(m, pd.hzd, pd.v);
    gov.constraints.evaluate(pd.v, pd.c, nullptr);
    if (!pd.c.allFinite()) {  // a custom constraint, friction coefficient or bound
      pd.report.status = Status::NonFiniteInput;
      pd.report.phase_at_fault = th;
      return -1;
    }
    C.row(k) = pd.c.transpose();
    TabulatedPoint& pt = pd.path[std::size_t(k)];
    pt.theta = th;
    pt.dtheta = thd;
    pt.ddtheta = ddth;
    pt.stencil = T.stencil();
    pd.path_w.col(k) = w;
    pd.path_v.col(k) = pd.v;
    if (columns > 0) T.differentiate(pt.stencil, T.dynamicsSize(), first, columns);
    for (int r = 0; r < columns; ++r) {
      const int j = (first + r) % n;
      const double a = pd.tan_a(j), b = pd.tan_b(j);
      double thrust = 0;
      for (int f = 0; f < nf; ++f) thrust += (ws(3 + f, j) + a * wt(3 + f)) * u_free(T.freeInput(f));
      const double dddth = (-ddth * (ws(0, j) + a * wt(0)) - thd * thd * (ws(1, j) + a * wt(1)) -
                            (ws(2, j) + a * wt(2)) + thrust - 2 * w(1) * thd * b) / alpha;
      pd.path_tangent(3 * j, k) = a;
      pd.path_tangent(3 * j + 1, k) = b;
      pd.path_tangent(3 * j + 2, k) = dddth;
      pd.tan_b(j) = b + h * dddth;
      pd.tan_a(j) = a + h * pd.tan_b(j);
    }
    thd += ddth * h;  // semi-implicit Euler along eq 9
    th += thd * h;
    const StepChange step = nextStep(vc, P, dir, th, thd);
    if (step == kEnd) return k + 1;
    if (step == kNextStep) {
      pd.tan_b *= P.impact_velocity_ratio;
      if (pd.step_rows > k + 1) pd.step_rows = k + 1;
    }
  }
  return k;
}

/// The sensitivities ∂c_i/∂σ_j of the tabulated prediction's minima, tangent-linear: at each point
/// where a minimum lies (pd.rows_needed), ∂c = ∂c/∂v · ∂v with the path tangents of
/// predictTabulated (same `first`, `columns`),
///   ∂q = ν a_j + ∂q/∂σ_j,  ∂q̇ = ν' θ̇ a_j + ν b_j (Γ_σ, eq 11),  ∂u, ∂F from the affine
///   coefficients of eq 1's pinned and p_1 rows (zero_dynamics_table.hpp),
/// ∂w = ∂w/∂σ_j + a_j ∂w/∂θ. This replaces the n_out perturbed predictions of the exact path.
template <class D1, class D2>
void tabulatedSensitivities(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                            const PrimerGovernor& gov, PrimerData& pd, int K, const Eigen::MatrixBase<D1>& sigma,
                            const Eigen::MatrixBase<D2>& u_free, int first, int columns) {
  ZeroDynamicsTable& T = pd.table;
  const int n = vc.size(), nq = m.nq, nu = m.nu(), nf = T.dynamicsSize() - 3, rows = n + m.nc(),
            nC = gov.constraints.size(), base = T.dynamicsSize();
  const Eigen::VectorXd& wt = T.thetaDerivative();
  const Eigen::MatrixXd& ws = T.sigmaDerivative();
  const double cn = vc.phase(m.qn);
  for (int k = 0; k < K; ++k) {
    if (!pd.rows_needed[std::size_t(k)]) continue;
    const TabulatedPoint& pt = pd.path[std::size_t(k)];
    const auto w = pd.path_w.col(k);
    pd.v = pd.path_v.col(k);
    T.differentiate(pt.stencil, T.size(), first, columns);
    manifoldState(m, vc, pd.hzd, pt.theta, pt.dtheta, sigma);  // and ν, ν'
    const double thd = pt.dtheta, z[3] = {pt.ddtheta, thd * thd, 1.0};
    for (int r = 0; r < columns; ++r) {
      const int j = (first + r) % n;
      const double a = pd.path_tangent(3 * j, k), b = pd.path_tangent(3 * j + 1, k),
                   dddth = pd.path_tangent(3 * j + 2, k);
      const auto dw = [&](int e) { return ws(e, j) + a * wt(e); };
      // ∂v = [∂q; ∂q̇; ∂u; ∂F] (p_1 and the free inputs do not move with σ).
      pd.dv.setZero();
      for (int i = 0; i < n; ++i) {
        const int q = vc.outputs[std::size_t(i)];
        pd.dv(q) = pd.hzd.nu(q) * a + (i == j ? 1.0 : 0.0);
        pd.dv(nq + q) = pd.hzd.dnu(q) * thd * a + pd.hzd.nu(q) * b;
      }
      pd.dv(m.qn) = pd.hzd.nu(m.qn) * a - vc.phase(vc.outputs[std::size_t(j)]) / cn;
      pd.dv(nq + m.qn) = pd.hzd.dnu(m.qn) * thd * a + pd.hzd.nu(m.qn) * b;
      const double dz[2] = {dddth, 2 * thd * b};
      for (int e = 0; e < rows; ++e) {
        double v = w(base + e) * dz[0] + w(base + rows + e) * dz[1];
        for (int c = 0; c < 3; ++c) v += dw(base + c * rows + e) * z[c];
        for (int f = 0; f < nf; ++f) v += dw(base + (3 + f) * rows + e) * u_free(T.freeInput(f));
        if (e < n) pd.dv(2 * nq + g.control_inputs[std::size_t(e)]) = v;
        else pd.dv(2 * nq + nu + e - n) = v;
      }
      for (int i = 0; i < nC; ++i)
        if (pd.kmin[std::size_t(i)] == k) pd.dcds(i, j) = gov.constraints.derivative(i, pd.v, pd.dv, pd.grad_row);
    }
  }
}
}  // namespace detail

namespace detail {
/// The output transient's share of the prediction (PrimerParams::output_transient): for each
/// state constraint i and point 0 < k before the next impact, T(k, i) = g_iᵀ Φ_k z̃ with z̃ =
/// (y − σ, ẏ) measured now and g_i its gradient in z̃ at the current steady state
/// (output_transient.hpp). Point 0 keeps the steady state: with its transient it would be the
/// measured state itself, which no σ changes. After the impact the post-impact transition takes
/// the error over.
inline void predictTransient(const VirtualConstraints& vc, const PrimerGovernor& gov, PrimerData& pd,
                             const HzdData& ctrl, int rows) {
  pd.T.setZero();
  if (!gov.params.output_transient) return;
  const int n = vc.size();
  for (int j = 0; j < n; ++j) {
    pd.z(j) = ctrl.y(j) - pd.sigma(j);
    pd.z(n + j) = ctrl.dy(j);
  }
  gov.constraints.evaluate(pd.v0, pd.c, &pd.grad_v);
  for (int i = 0; i < gov.constraints.size(); ++i) {
    if (!stateConstraintGradient(gov.constraints.layout(), vc.outputs, pd.grad_v.row(i), pd.gz)) continue;
    for (int k = 1; k < rows; ++k) {
      pd.phiz.noalias() = pd.transient.phi[std::size_t(k)] * pd.z;
      pd.T(k, i) = pd.gz.dot(pd.phiz);
    }
  }
}

/// The transient's share of ∂c_i/∂σ at each minimum: z̃ moves by −σ, so ∂T/∂σ_j = −(Φ_kᵀ g_i)_j
/// (the first n entries; after predictTransient, which left pd.grad_v at the current point).
inline void transientSensitivities(const VirtualConstraints& vc, const PrimerGovernor& gov, PrimerData& pd,
                                  int rows) {
  if (!gov.params.output_transient) return;
  const int n = vc.size();
  for (int i = 0; i < gov.constraints.size(); ++i) {
    const int k = pd.kmin[std::size_t(i)];
    if (k == 0 || k >= rows || !stateConstraintGradient(gov.constraints.layout(), vc.outputs, pd.grad_v.row(i), pd.gz))
      continue;
    pd.phiz.noalias() = pd.transient.phi[std::size_t(k)].transpose() * pd.gz;
    pd.dcds.row(i) -= pd.phiz.head(n).transpose();
  }
}

/// Steps 1-2 of primerUpdate: the nominal prediction on Γ_σ (each constraint's minimum over the
/// horizon, pd.cmin, and where it occurs, pd.kmin; pd.c0 and pd.v0 at the current point), then
/// the sensitivities ∂c_i/∂σ of those minima, pd.dcds: σ moves the steady state *and* the internal
/// state's path along eq 9. Only the points up to the latest minimum are used. Exact path: finite
/// differences of the whole prediction (stopped there); tabulated: tangent-linear
/// (tabulatedSensitivities). `columns` outputs are differentiated (all, or in turn from
/// pd.next_output). Returns 0, −1 on a fault (in the report) or, with `tabulated`, kTableMiss
/// when the table cannot serve the tick.
template <class D1>
int predictMinima(const Model& m, const VirtualConstraints& vc, const ControllerGains& g, const PrimerGovernor& gov,
                  PrimerData& pd, const HzdData& ctrl, const Eigen::MatrixBase<D1>& u_free, bool tabulated,
                  bool all_columns, int columns) {
  const PrimerParams& P = gov.params;
  const int nC = gov.constraints.size(), n = vc.size();
  const int first = all_columns ? 0 : pd.next_output;
  pd.step_rows = P.horizon_points;
  const int K = tabulated
                    ? predictTabulated(m, vc, g, gov, pd, ctrl.theta, ctrl.dtheta, pd.sigma, u_free, pd.C0, first, columns)
                    : predictConstraints(m, vc, g, gov, pd, ctrl.theta, ctrl.dtheta, pd.sigma, u_free, pd.C0, -1, &pd.v0);
  if (K < 0) return K;
  if (tabulated) pd.v0 = pd.path_v.col(0);
  pd.c0 = pd.C0.row(0).transpose();
  const int transient_rows = std::min(K, pd.step_rows);  // before the sensitivities' predictions
  predictTransient(vc, gov, pd, ctrl, transient_rows);
  std::fill(pd.rows_needed.begin(), pd.rows_needed.end(), 0);
  int needed = 1;
  for (int i = 0; i < nC; ++i) {
    int kmin = 0;
    pd.cmin(i) = (pd.C0.col(i).head(K) + pd.T.col(i).head(K)).minCoeff(&kmin);
    pd.kmin[std::size_t(i)] = kmin;
    pd.rows_needed[std::size_t(kmin)] = 1;
    needed = std::max(needed, kmin + 1);
  }
  if (tabulated) {
    tabulatedSensitivities(m, vc, g, gov, pd, K, pd.sigma, u_free, first, columns);
    transientSensitivities(vc, gov, pd, transient_rows);
    return 0;
  }
  for (int r = 0; r < columns; ++r) {
    const int j = (first + r) % n;
    pd.sig_tmp = pd.sigma;
    pd.sig_tmp(j) += P.fd_step;
    const int Kj = predictConstraints(m, vc, g, gov, pd, ctrl.theta, ctrl.dtheta, pd.sig_tmp, u_free, pd.C1, needed);
    if (Kj < 0) return Kj;
    for (int i = 0; i < nC; ++i) {
      const int k = std::min(pd.kmin[std::size_t(i)], Kj - 1);
      pd.dcds(i, j) = (pd.C1(k, i) - pd.C0(k, i)) / P.fd_step;
    }
  }
  transientSensitivities(vc, gov, pd, transient_rows);
  return 0;
}
}  // namespace detail

namespace detail {
/// Steps 1-2 of a tick: predictMinima on the zero-dynamics table when it is enabled
/// (PrimerParams::table_nodes > 0) and can serve the tick, else (also during a post-impact
/// transition) on the exact prediction from the start. Sets pd.report.tabulated; returns 0 or −1
/// on a fault (in the report).
template <class D1>
int predictTick(const Model& m, const VirtualConstraints& vc, const ControllerGains& g, const PrimerGovernor& gov,
                PrimerData& pd, const HzdData& ctrl, const Eigen::MatrixBase<D1>& u_free, bool all_columns,
                int columns) {
  // The controller tracks r(s) + c(s) + σ during a post-impact transition: so does the prediction.
  // The table holds Γ_σ only, so those ticks are predicted exactly.
  copyTransition(ctrl, pd.hzd);
  const bool transition = ctrl.s < ctrl.transition_end;
  if (!transition) pd.hzd.transition_end = -1;  // over: not to be applied again past an impact
  int pr = kTableMiss;
  if (gov.params.table_nodes > 0 && !transition && pd.table.begin(m, vc, g, pd.sigma))
    pr = predictMinima(m, vc, g, gov, pd, ctrl, u_free, true, all_columns, columns);
  pd.report.tabulated = pr != kTableMiss;
  if (!pd.report.tabulated) pr = predictMinima(m, vc, g, gov, pd, ctrl, u_free, false, all_columns, columns);
  return pr;
}

/// Step 3 of a tick: the navigation field pd.rho at pd.sigma, attraction to σ_r = 0 plus
/// repulsion from each predicted boundary within the influence margin ζ (after predictTick).
/// Sets pd.report.margin, .critical, .violations and .unreachable (a predicted violation of a
/// constraint σ cannot influence); returns whether a violation is predicted (cmin_i < 0).
inline bool navigationField(const PrimerGovernor& gov, PrimerData& pd) {
  const PrimerParams& P = gov.params;
  PrimerReport& rep = pd.report;
  pd.rho = -pd.sigma / std::max(pd.sigma.norm(), P.eta);
  bool violated = false;
  for (int i = 0; i < gov.constraints.size(); ++i) {
    const double gn = pd.dcds.row(i).norm();
    if (pd.cmin(i) < 0) {
      violated = true;
      ++rep.violations;
    }
    if (!(gn > 1e-9)) {  // σ cannot influence this constraint
      if (pd.cmin(i) < 0 && rep.unreachable < 0) rep.unreachable = i;
      continue;
    }
    const double ct = pd.cmin(i) / gn;  // distance to the boundary in σ units
    if (ct < rep.margin) {
      rep.margin = ct;
      rep.critical = i;
    }
    if (ct < P.zeta) pd.rho += ((P.zeta - ct) / (P.zeta - P.delta)) * (pd.dcds.row(i).transpose() / gn);
  }
  return violated;
}

/// σ̇_max at phase θ, tapered linearly to 0 over the last impact_taper of the phase s: the
/// deformed manifold is impact-invariant only if σ does not move through the impact.
inline double taperedRate(const VirtualConstraints& vc, const PrimerParams& P, double theta) {
  const double s_now = (theta - vc.theta_plus) / vc.dtheta();
  return P.impact_taper > 0 ? P.max_rate * std::clamp((1.0 - s_now) / P.impact_taper, 0.0, 1.0) : P.max_rate;
}

/// The largest ‖σ̈‖ whose input demand fits the model's limits: output accelerations stay below
/// ‖σ̈‖ (the outputs follow σ through K_p/(s² + K_d s + K_p)), control input j then moves by at most
/// Σ_i |M_ji| ‖σ̈‖ from its steady-state value u_j (pd.v0), M = (L_gL_fh)⁻¹ at the measured state,
/// and its margin to the nearer limit is min(u_max − u_j, u_j − u_min). 0 when a steady-state
/// input is at or beyond its limit; ∞ without control inputs.
inline double inputAccelBound(const Model& m, const ControllerGains& g, PrimerData& pd, const HzdData& ctrl,
                              const ConstraintLayout& L) {
  const int n = int(g.control_inputs.size());
  double bound = std::numeric_limits<double>::infinity();
  pd.gain_col.setZero();  // Σ_i |M_ji| for each control input j
  for (int i = 0; i < n; ++i) {
    pd.unit.setZero();
    pd.unit(i) = 1.0;
    pd.tmp_n = ctrl.LgLfh_lu.solve(pd.unit);  // column i of M
    pd.gain_col += pd.tmp_n.cwiseAbs();
  }
  for (int j = 0; j < n; ++j) {
    const int k = g.control_inputs[std::size_t(j)];
    const double u = pd.v0(L.u(k)), margin = std::min(inputUpper(m, k) - u, u - inputLower(m, k));
    if (!(margin > 0)) return 0.0;
    if (pd.gain_col(j) > 0) bound = std::min(bound, margin / pd.gain_col(j));
  }
  return bound;
}

/// The rate from which σ̇ can still brake to zero at acceleration `accel` before the impact
/// (‖σ̇‖ ≤ √(2 accel τ), τ the time to θ⁻ at the current θ̇): with the taper, σ stops moving by
/// the impact also when its acceleration is bounded. ∞ when θ̇ does not advance the phase.
inline double brakingRate(const VirtualConstraints& vc, double theta, double dtheta, double accel) {
  const double ds = dtheta / vc.dtheta();  // ṡ
  if (!(ds > 0) || !std::isfinite(accel)) return std::numeric_limits<double>::infinity();
  const double tau = std::max(0.0, 1.0 - (theta - vc.theta_plus) / vc.dtheta()) / ds;
  return std::sqrt(2.0 * accel * tau);
}

/// The new rate σ̇ may differ from the last tick's pd.sigma_rate by at most accel·dt (in place;
/// pd.sig_tmp as scratch).
inline void limitAcceleration(double accel, PrimerData& pd, Eigen::VectorXd& rate, double dt) {
  pd.sig_tmp = rate - pd.sigma_rate;
  const double jump = pd.sig_tmp.norm(), allowed = accel * dt;
  if (jump > allowed) rate = pd.sigma_rate + (allowed / jump) * pd.sig_tmp;
}
}  // namespace detail

/// One governor tick of length dt at the measured state. `ctrl` is the controller workspace of
/// this tick (after ioLinearizingControl at the same state), used for the internal state, the
/// output error and the transient. Updates pd.sigma and pd.report; returns the status.
template <class D1>
Status primerUpdate(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                    const PrimerGovernor& gov, PrimerData& pd, const HzdData& ctrl,
                    const Eigen::MatrixBase<D1>& u_free, double dt) {
  const PrimerParams& P = gov.params;
  const int nC = gov.constraints.size(), n = vc.size();
  PrimerReport& rep = pd.report;
  rep = PrimerReport{};
  // Columns kept from earlier ticks are only valid within the same step and after a good tick.
  const double dir = vc.dtheta() > 0 ? 1.0 : -1.0;
  if (dir * (ctrl.theta - pd.last_theta) < 0) pd.dcds_valid = false;
  pd.last_theta = ctrl.theta;
  const bool all_columns = P.sensitivity_outputs <= 0 || P.sensitivity_outputs >= n || !pd.dcds_valid;
  pd.dcds_valid = false;  // until this tick completes
  if (!std::isfinite(dt) || !(dt > 0)) {
    rep.status = std::isfinite(dt) ? Status::InvalidArgument : Status::NonFiniteInput;
    rep.phase_at_fault = ctrl.theta;
    return rep.status;
  }
  // 1-2. Predicted minima and their sensitivities, on the table when it is enabled; a tick it
  //      cannot serve is predicted exactly from the start.
  const int columns = all_columns ? n : P.sensitivity_outputs;
  if (detail::predictTick(m, vc, g, gov, pd, ctrl, u_free, all_columns, columns) < 0) return rep.status;
  if (!all_columns) pd.next_output = (pd.next_output + columns) % n;
  // 3. Navigation field: attraction to σ_r = 0 plus repulsion from near boundaries.
  const double dist = pd.sigma.norm();
  const bool violated = detail::navigationField(gov, pd);
  bool conflict = false;
  if (violated)
    for (int i = 0; i < nC; ++i)
      if (pd.cmin(i) < 0 && pd.dcds.row(i).dot(pd.rho) <= 0) conflict = true;
  // 4. Update σ (explicit Euler at the control rate), the rate tapering to zero at the impact and
  //    its change bounded by the inputs' margin.
  const double rn = pd.rho.norm();
  rep.accel_bound = P.input_aware ? std::min(P.max_accel, detail::inputAccelBound(m, g, pd, ctrl, gov.constraints.layout()))
                                  : P.max_accel;
  double rate = detail::taperedRate(vc, P, ctrl.theta);
  if (P.input_aware)  // a rate it can reverse within the horizon, and stop from before the impact
    rate = std::min({rate, 0.5 * rep.accel_bound * P.horizon,
                     detail::brakingRate(vc, ctrl.theta, ctrl.dtheta, rep.accel_bound)});
  rep.recovering = violated;
  const bool stalled = violated && !(rn > 1e-12);  // the field vanishes at a predicted violation
  if (violated && !stalled) pd.tmp_n = (rate / rn) * pd.rho;
  else if (violated) pd.tmp_n.setZero();
  else pd.tmp_n = (rate / std::max(1.0, rn)) * pd.rho;
  detail::limitAcceleration(rep.accel_bound, pd, pd.tmp_n, dt);
  if (!violated && rep.margin > P.zeta && dist <= rate * dt) {
    pd.sigma.setZero();  // attraction alone acts and reaches the target within this tick
    pd.sigma_rate.setZero();
  } else {
    pd.sigma += dt * pd.tmp_n;
    pd.sigma_rate = pd.tmp_n;
  }
  pd.sigma = pd.sigma.cwiseMax(-P.max_offset).cwiseMin(P.max_offset);
  rep.status = rep.unreachable >= 0 ? Status::Unreachable : conflict || stalled ? Status::Infeasible : Status::Ok;
  pd.dcds_valid = true;
  return rep.status;
}

}  // namespace primer
