#pragma once
// Virtual constraints (eq 3 (eq:vc)) and the input-output linearising controller (eq 6 (eq:output-dyn) and
// Section 3's control law).
//
//   y = h(q) = H q − r(s),   s = (θ − θ⁺) / (θ⁻ − θ⁺),   θ = cᵀ q   (eq 3 (eq:vc))
// H selects the output coordinates, r is a Bezier polynomial (bezier.hpp) in the normalised phase
// s, θ a monotone phase variable (by default the unactuated coordinate q_n, c = e_qn), θ⁺ and θ⁻
// its values at the start and the end of a step.
#include <limits>
#include <vector>

#include <Eigen/LU>

#include "primer/hzd/bezier.hpp"
#include "primer/model/condition_number.hpp"
#include "primer/model/config.hpp"
#include "primer/model/stance.hpp"

namespace primer {

struct VirtualConstraints {
  std::vector<int> outputs;  ///< coordinate indices of H q (one per output)
  Eigen::VectorXd phase;     ///< c with θ = cᵀ q (size nq); zero on p_1
  double theta_plus = 0;     ///< θ at the start of the step (s = 0)
  double theta_minus = 1;    ///< θ at the end of the step (s = 1)
  Eigen::MatrixXd bezier_coeffs;  ///< n_out × (M+1): row i is output i (the gait file's "alpha")

  int size() const { return int(outputs.size()); }
  /// Δθ = θ⁻ − θ⁺, the phase's span over a step (θ̇, a rate, is HzdData::dtheta).
  double phaseSpan() const { return theta_minus - theta_plus; }

  /// Throws ModelError naming the field if the constraints do not fit the model.
  PRIMER_INLINE void validate(const Model& m) const;
};

/// Gains and input split of the IO-linearising controller.
struct ControllerGains {
  Eigen::MatrixXd Kp, Kd;           ///< n_out × n_out, positive definite
  std::vector<int> control_inputs;  ///< indices into u that drive the outputs (n_out of them)
  double min_rcond = 1e-9;          ///< below this reciprocal condition number L_gL_fh is singular
};

/// The post-impact transition (Morris and Grizzle 2009): a cubic c(s) added to r(s) on
/// [begin, end] so that the state right after an impact lies on the (deformed) manifold; it
/// vanishes with its slope at s = end. The one part of HzdData that lasts from tick to tick.
struct OutputTransition {
  Eigen::MatrixXd coeffs;  ///< n_out × 4 coefficients in (s − begin)
  double begin = 0, end = -1;
  bool continued = false;  ///< the cubic on both sides of [begin, end] too: a smooth reference
                           ///< for the nodes of the transition's table (zero_dynamics_table.hpp)
  bool active(double s) const { return continued || s < end; }

  /// Starts at s0 with c = e and dc/ds = de_ds, c = c' = 0 at s0 + length (coeffs sized n_out × 4).
  template <class E, class DE>
  void start(double s0, double length, const Eigen::MatrixBase<E>& e, const Eigen::MatrixBase<DE>& de_ds) {
    const double L = length;
    for (Eigen::Index i = 0; i < e.size(); ++i) {
      coeffs(i, 0) = e(i);
      coeffs(i, 1) = de_ds(i);
      coeffs(i, 2) = (-3 * e(i) - 2 * de_ds(i) * L) / (L * L);
      coeffs(i, 3) = (2 * e(i) + de_ds(i) * L) / (L * L * L);
    }
    begin = s0;
    end = s0 + length;
  }

  /// Adds c(s), c'(s) ds and c''(s) ds² to r, dr, ddr (ds: d s / d(the reference's variable)).
  template <class R, class DR, class DDR>
  void add(double s, Eigen::MatrixBase<R>& r, Eigen::MatrixBase<DR>& dr, Eigen::MatrixBase<DDR>& ddr,
           double ds = 1) const {
    const double x = continued ? s - begin : std::max(0.0, s - begin);
    const auto& c = coeffs;
    r += c.col(0) + x * (c.col(1) + x * (c.col(2) + x * c.col(3)));
    dr += (c.col(1) + x * (2 * c.col(2) + 3 * x * c.col(3))) * ds;
    ddr += (2 * c.col(2) + 6 * x * c.col(3)) * (ds * ds);
  }
};

/// The phase and the outputs at one state (evaluateOutputs; restrictionDynamics fills the phase
/// and the reference at its manifold point).
struct OutputData {
  double theta = 0, dtheta = 0, s = 0;  ///< θ, its rate θ̇ and the normalised phase s
  Eigen::VectorXd r, dr, ddr;           ///< r(s), dr/ds, d²r/ds² (the transition included)
  Eigen::VectorXd y, dy;                ///< y and ẏ
  Eigen::MatrixXd Jy;                   ///< ∂h/∂q (n_out × nq)
  OutputTransition transition;          ///< the post-impact transition, from beginTransition

  PRIMER_INLINE OutputData(int n_out, int nq);
};

/// The decoupling of the IO-linearising law (ioLinearizingControl).
struct IoLawData {
  Eigen::MatrixXd LgLfh;  ///< decoupling matrix (n_out × n_out)
  Eigen::PartialPivLU<Eigen::MatrixXd> LgLfh_lu;
  RcondWorkspace rcond;   ///< scratch of rcondEstimate (n_out)
  Eigen::VectorXd Lf2h, v;  ///< drift and the commanded ÿ

  PRIMER_INLINE explicit IoLawData(int n_out);
};

/// The zero dynamics on the manifold (manifoldPoint, restrictionDynamics).
struct ZeroDynamicsData {
  Eigen::VectorXd q, dq, ddq, nu, dnu;  ///< manifold configuration, q̇ = ν θ̇, q̈ = ν θ̈ + ν' θ̇²
  Eigen::VectorXd Dnu, bias;            ///< D ν and D ν' + C(q, ν) ν (nq)
  Eigen::MatrixXd Bc;                   ///< control-input columns on the pinned rows
  Eigen::MatrixXd BtB;                  ///< BcᵀBc, then its Cholesky factor
  Eigen::VectorXd bstar;                ///< B* of eqs 5, 10, 11 (eq:transversality, eq:rest-dyn,
                                        ///< eq:beta1) over the pinned rows
  Eigen::VectorXd F;                    ///< GRF on the manifold

  PRIMER_INLINE ZeroDynamicsData(const Model& m, int n_out);
};

/// Workspace of the HZD algorithms, sized once (no allocation in the control tick): one part per
/// algorithm, the input they compute, and their shared scratch.
struct HzdData {
  Data<double> model;    ///< the stance dynamics at the current state
  OutputData outputs;    ///< phase, reference and outputs
  IoLawData io;          ///< the IO-linearising law's decoupling
  ZeroDynamicsData zd;   ///< the zero dynamics on the manifold
  Eigen::VectorXd u;     ///< the input the last law computed (size nu)
  Eigen::VectorXd tmp_q, tmp_o, w_o;  ///< scratch (nq, n_out, n_out)

  PRIMER_INLINE HzdData(const Model& m, int n_out);
};

namespace detail {
/// Adds the post-impact transition c(s) and its s-derivatives to ws.outputs' r, dr and ddr at its s
/// while it is active: the reference the controller tracks is r + c.
PRIMER_INLINE void addTransition(HzdData& ws);

/// Copies the post-impact transition of `from` into `to` (no allocation: both sized for n_out).
PRIMER_INLINE void copyTransition(const HzdData& from, HzdData& to);
}  // namespace detail

/// Outputs y, ẏ and ∂h/∂q for state (q, dq) into ws (eq 3 (eq:vc)).
template <class D1, class D2>
void evaluateOutputs(const VirtualConstraints& vc, HzdData& ws, const Eigen::MatrixBase<D1>& q,
                     const Eigen::MatrixBase<D2>& dq) {
  const double Dth = vc.phaseSpan();
  ws.outputs.theta = vc.phase.dot(q);
  ws.outputs.dtheta = vc.phase.dot(dq);
  ws.outputs.s = (ws.outputs.theta - vc.theta_plus) / Dth;
  bezier(vc.bezier_coeffs, ws.outputs.s, ws.outputs.r, ws.outputs.dr, ws.outputs.ddr);
  detail::addTransition(ws);
  const int n = vc.size();
  ws.outputs.Jy.noalias() = -(ws.outputs.dr / Dth) * vc.phase.transpose();
  for (int i = 0; i < n; ++i) {
    ws.outputs.Jy(i, vc.outputs[i]) += 1.0;
    ws.outputs.y(i) = q(vc.outputs[i]) - ws.outputs.r(i);
  }
  // lazyProduct here and below: a few rows, where Eigen's GEMV kernel costs more to dispatch than to run.
  ws.outputs.dy.noalias() = ws.outputs.Jy.lazyProduct(dq);
}

/// Starts a post-impact transition at state (q, dq): the output reference becomes
/// r(s) + c(s) with c(s_0) and c'(s_0) chosen so that y = σ and ẏ = 0 right now, and c = c' = 0
/// at s_0 + length. Allocation-free; call it once after each impact.
template <class D1, class D2, class D3>
void beginTransition(const VirtualConstraints& vc, HzdData& ws, const Eigen::MatrixBase<D1>& q,
                     const Eigen::MatrixBase<D2>& dq, const Eigen::MatrixBase<D3>& sigma, double length) {
  ws.outputs.transition.end = -1;
  evaluateOutputs(vc, ws, q, dq);
  const double sd = ws.outputs.dtheta / vc.phaseSpan();  // ds/dt
  if (!(length > 0) || !(std::abs(sd) > 1e-9)) return;
  // The error and its s-derivative.
  ws.outputs.transition.start(ws.outputs.s, length, ws.outputs.y - sigma, ws.outputs.dy / sd);
}

/// The IO-linearising controller (Section 3's control law) with the primer ω entering as in
/// eq 6 (eq:output-dyn):
///   u_c = (L_g L_f h)^{-1} (−L_f² h − K_p y − K_d (ẏ + ω)).
/// (The paper prints −L_gL_fh(...); the inverse is meant.) Inputs of u not in control_inputs
/// (thrusters in their window) are taken from u_free and treated as known. Result in ws.u.
/// Returns SingularDecoupling when L_g L_f h is singular or ill-conditioned, NonFiniteInput for a
/// NaN/Inf in the state, ω, u_free, the gains, the model or the gait; never NaN. On failure ws.u
/// keeps its previous value. Throws InputError when sizes or indices do not fit the model.
namespace detail {
/// Sizes and indices the controller relies on (a mismatch would read or write out of bounds):
/// throws InputError naming the mismatch. O(n_out) integer checks, no allocation on success.
PRIMER_INLINE void checkControllerShape(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                                        Eigen::Index omega_size, Eigen::Index u_free_size);

/// Gains and outputs are finite (a NaN gain or gait coefficient must not read as a singularity).
PRIMER_INLINE bool gainsFinite(const ControllerGains& g);
/// θ± and the phase vector are finite (an infinite θ⁻ would freeze s at 0 without any NaN).
PRIMER_INLINE bool phaseFinite(const VirtualConstraints& vc);
}  // namespace detail

template <class D1, class D2, class D3, class D4>
Status ioLinearizingControl(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                            HzdData& ws, const Eigen::MatrixBase<D1>& q,
                            const Eigen::MatrixBase<D2>& dq, const Eigen::MatrixBase<D3>& omega,
                            const Eigen::MatrixBase<D4>& u_free) {
  detail::checkControllerShape(m, vc, g, omega.size(), u_free.size());
  if (!detail::allFinite(omega) || !detail::allFinite(u_free) || !detail::gainsFinite(g) ||
      !detail::phaseFinite(vc))
    return Status::NonFiniteInput;
  const Status st = stanceDynamics(m, ws.model, q, dq);
  if (st != Status::Ok) return st;
  evaluateOutputs(vc, ws, q, dq);
  // Finite state and model but non-finite outputs: a gait parameter (α, phase, θ±) is not finite.
  if (!ws.outputs.y.allFinite() || !ws.outputs.dy.allFinite() || !ws.outputs.ddr.allFinite())
    return Status::NonFiniteInput;
  const Data<double>& d = ws.model;
  // q̈ = qdd0 + qdd_u u: split into the control columns and the known (free) inputs. ws.u is
  // written only on success, so after a failure it still holds the last valid input.
  ws.tmp_q = d.qdd0;
  for (int k = 0; k < m.nu(); ++k) {
    bool control = false;
    for (int c : g.control_inputs) control = control || c == k;
    if (!control && u_free(k) != 0.0) ws.tmp_q.noalias() += d.qdd_u.col(k) * u_free(k);
  }
  const double Dth = vc.phaseSpan();
  ws.io.Lf2h.noalias() = ws.outputs.Jy.lazyProduct(ws.tmp_q);
  ws.io.Lf2h -= ws.outputs.ddr * (ws.outputs.dtheta * ws.outputs.dtheta / (Dth * Dth));  // (d/dt ∂h/∂q) q̇
  const int n = vc.size();
  for (int j = 0; j < n; ++j)
    ws.io.LgLfh.col(j).noalias() = ws.outputs.Jy.lazyProduct(d.qdd_u.col(g.control_inputs[j]));
  ws.io.v.noalias() = -g.Kp.lazyProduct(ws.outputs.y);
  ws.tmp_o = ws.outputs.dy + omega;
  ws.io.v.noalias() -= g.Kd.lazyProduct(ws.tmp_o);
  ws.io.LgLfh_lu.compute(ws.io.LgLfh);
  if (!(rcondEstimate(ws.io.LgLfh, ws.io.LgLfh_lu, ws.io.rcond) > g.min_rcond)) return Status::SingularDecoupling;
  ws.tmp_o = ws.io.v - ws.io.Lf2h;
  ws.w_o = ws.io.LgLfh_lu.solve(ws.tmp_o);
  if (!ws.w_o.allFinite()) return Status::SingularDecoupling;
  ws.u = u_free;
  for (int j = 0; j < n; ++j) ws.u(g.control_inputs[j]) = ws.w_o(j);
  return Status::Ok;
}

#if PRIMER_DEFINITIONS

PRIMER_INLINE void VirtualConstraints::validate(const Model& m) const {
  const std::string w = m.source + ": virtual constraints: ";
  if (outputs.empty()) throw ModelError(w + "no outputs");
  if (int(outputs.size()) != m.nq - m.nc() - 1)
    throw ModelError(w + "need one output per coordinate other than p_1 and q_n (" +
                     std::to_string(m.nq - m.nc() - 1) + "), got " + std::to_string(outputs.size()));
  for (int o : outputs) {
    if (o < 0 || o >= m.nq) throw ModelError(w + "output index out of range");
    if (o == m.qn) throw ModelError(w + "q_n cannot be an output");
    for (int k : m.p1)
      if (o == k) throw ModelError(w + "p_1 cannot be an output");
  }
  if (phase.size() != m.nq) throw ModelError(w + "phase vector must have size nq");
  if (!phase.allFinite()) throw ModelError(w + "phase vector is not finite");
  for (int k : m.p1)
    if (phase(k) != 0) throw ModelError(w + "phase must not depend on p_1");
  if (phase(m.qn) == 0) throw ModelError(w + "phase must depend on q_n");
  if (!std::isfinite(theta_plus) || !std::isfinite(theta_minus) || theta_plus == theta_minus)
    throw ModelError(w + "theta_plus and theta_minus must be finite and distinct");
  if (bezier_coeffs.rows() != int(outputs.size()) || bezier_coeffs.cols() < 2)
    throw ModelError(w + "the Bezier coefficients (alpha) must be n_out x (M+1) with M >= 1");
  if (!bezier_coeffs.allFinite()) throw ModelError(w + "the Bezier coefficients (alpha) are not finite");
}

PRIMER_INLINE OutputData::OutputData(int n_out, int nq)
    : r(n_out), dr(n_out), ddr(n_out), y(n_out), dy(n_out), Jy(n_out, nq),
      transition{Eigen::MatrixXd::Zero(n_out, 4)} {}

PRIMER_INLINE IoLawData::IoLawData(int n_out)
    : LgLfh(n_out, n_out), LgLfh_lu(n_out), rcond(n_out), Lf2h(n_out), v(n_out) {}

PRIMER_INLINE ZeroDynamicsData::ZeroDynamicsData(const Model& m, int n_out)
    : q(Eigen::VectorXd::Zero(m.nq)), dq(m.nq), ddq(m.nq), nu(m.nq), dnu(m.nq), Dnu(m.nq), bias(m.nq),
      Bc(m.nq - m.nc(), n_out), BtB(n_out, n_out), bstar(m.nq - m.nc()), F(m.nc()) {}

PRIMER_INLINE HzdData::HzdData(const Model& m, int n_out)
    : model(m), outputs(n_out, m.nq), io(n_out), zd(m, n_out), u(Eigen::VectorXd::Zero(m.nu())),
      tmp_q(m.nq), tmp_o(n_out), w_o(n_out) {}

namespace detail {
PRIMER_INLINE void addTransition(HzdData& ws) {
  const OutputTransition& t = ws.outputs.transition;
  if (t.active(ws.outputs.s)) t.add(ws.outputs.s, ws.outputs.r, ws.outputs.dr, ws.outputs.ddr);
}

PRIMER_INLINE void copyTransition(const HzdData& from, HzdData& to) { to.outputs.transition = from.outputs.transition; }

PRIMER_INLINE void checkControllerShape(const Model& m, const VirtualConstraints& vc, const ControllerGains& g,
                                        Eigen::Index omega_size, Eigen::Index u_free_size) {
  const int n = vc.size();
  const char* what = nullptr;
  if (vc.phase.size() != m.nq) what = "phase vector size differs from nq";
  else if (vc.bezier_coeffs.rows() != n || vc.bezier_coeffs.cols() < 1) what = "alpha must have one row per output";
  else if (int(g.control_inputs.size()) != n) what = "need one control input per output";
  else if (g.Kp.rows() != n || g.Kp.cols() != n || g.Kd.rows() != n || g.Kd.cols() != n)
    what = "Kp and Kd must be n_out x n_out";
  else if (omega_size != n) what = "omega must have one entry per output";
  else if (u_free_size != m.nu()) what = "u_free must have nu entries";
  for (int i = 0; !what && i < n; ++i) {
    if (vc.outputs[i] < 0 || vc.outputs[i] >= m.nq) what = "output coordinate index out of range";
    else if (g.control_inputs[i] < 0 || g.control_inputs[i] >= m.nu()) what = "control input index out of range";
  }
  if (what) throw InputError(m.source + ": controller: " + what);
}

PRIMER_INLINE bool gainsFinite(const ControllerGains& g) { return g.Kp.allFinite() && g.Kd.allFinite(); }

PRIMER_INLINE bool phaseFinite(const VirtualConstraints& vc) {
  return std::isfinite(vc.theta_plus) && std::isfinite(vc.theta_minus) && vc.phase.allFinite();
}
}  // namespace detail

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
