#pragma once
// Thrust that relieves the stance contact. A pinned foot hides that the ground can only push
// inside the friction cone; where a gait needs more tangential force than μ F_n allows (a
// low-friction patch near the end of a step), a thruster can supply the difference.
//
// At the measured state the stance dynamics are affine in the inputs (F = F0 + Λ u) and the
// IO-linearising law (Section 3's control law, unnumbered) compensates a free input T through
// the control inputs,
//   ∂u_c/∂T = −(L_gL_fh)⁻¹ (∂h/∂q) ∂q̈/∂T,
// so every constraint of the stack is affine in T to first order: c_i(T) = c_i + g_i (T − T₀).
// The relief keeps each constraint T influences at or above its margin (friction: a fraction of
// μ F_n, others 0) with the smallest change from the thrust T₀ the window asked for: an interval
// intersection per thruster, in closed form (no optimiser), within the thrust limits.
#include <algorithm>
#include <limits>
#include <vector>

#include "primer/governor/constraints.hpp"
#include "primer/hzd/virtual_constraints.hpp"
#include "primer/model/config.hpp"
#include "primer/model/input_limits.hpp"

namespace primer {

struct ContactRelief {
  std::vector<int> thrusters;  ///< inputs (thrusters) that may relieve the contact; empty: off
  double friction_margin = 0.1;  ///< friction is kept within (1 − margin) μ F_n: the change of the
      ///< demand over a control period and the linearisation error stay inside the cone
};

/// What the relief did in a tick.
enum class ReliefState {
  Off,         ///< no thrust needed beyond the window's (or no relief thrusters)
  Acting,      ///< the thrust moved to keep the constraints it influences at their margins
  Infeasible,  ///< no thrust within the limits satisfies them all: the compromise was applied
};

/// Scratch of contactRelief, sized once for a model, n_out outputs and a stack of nC constraints.
struct ReliefData {
  Eigen::VectorXd v, c, dv, du_c, tmp_o;
  Eigen::RowVectorXd grad;
  PRIMER_INLINE ReliefData(const Model& m, int n_out, int nC);
};

/// After ioLinearizingControl at the measured state (q, dq; ctrl holds its stance dynamics,
/// outputs and decoupling matrix): moves the relief thrusters' entries of u_free and updates
/// ctrl.u to the law's exact answer for them (the law is affine in u_free at a fixed state).
/// No allocation.
template <class D1, class D2>
ReliefState contactRelief(const Model& m, const ControllerGains& g, const ConstraintStack& cs,
                          const ConstraintValues& values, const ContactRelief& relief, HzdData& ctrl, ReliefData& rd,
                          Eigen::VectorXd& u_free,
                          const Eigen::MatrixBase<D1>& q, const Eigen::MatrixBase<D2>& dq) {
  if (relief.thrusters.empty()) return ReliefState::Off;
  const ConstraintLayout& L = cs.layout();
  const Data<double>& d = ctrl.model;
  const int n = int(g.control_inputs.size()), nC = cs.size();
  ReliefState state = ReliefState::Off;
  rd.v.head(m.nq) = q;
  rd.v.segment(m.nq, m.nq) = dq;
  for (int k : relief.thrusters) {
    // v and c at the current input; ∂v/∂T (q, q̇ do not move within the tick).
    rd.v.segment(L.u(0), m.nu()) = ctrl.u;
    rd.v.segment(L.F(0), m.nc()) = d.F0;
    rd.v.segment(L.F(0), m.nc()).noalias() += d.Lambda * ctrl.u;
    rd.tmp_o.noalias() = ctrl.outputs.Jy.lazyProduct(d.qdd_u.col(k));
    rd.du_c = ctrl.io.LgLfh_lu.solve(rd.tmp_o);
    rd.du_c *= -1.0;
    rd.dv.setZero();
    rd.dv(L.u(k)) = 1.0;
    for (int j = 0; j < n; ++j) rd.dv(L.u(g.control_inputs[std::size_t(j)])) = rd.du_c(j);
    rd.dv.segment(L.F(0), m.nc()).noalias() = d.Lambda * rd.dv.segment(L.u(0), m.nu());
    cs.evaluate(rd.v, values, rd.c, nullptr);
    const double T0 = u_free(k);
    double lo = inputLower(m, k), hi = inputUpper(m, k);
    bool active = false;
    for (int i = 0; i < nC; ++i) {
      double ci = rd.c(i), gi = cs.derivative(i, rd.v, values, rd.dv, rd.grad);
      const Constraint& k = cs[i];
      if (k.kind == Constraint::Kind::Friction || k.kind == Constraint::Kind::FrictionCircle) {
        // The cone narrowed by the margin: c − ε μ F_n ≥ 0, with F_n moving with T too.
        ci -= relief.friction_margin * values.friction * rd.v(k.normal);
        gi -= relief.friction_margin * values.friction * rd.dv(k.normal);
      }
      if (!(std::abs(gi) > 1e-12)) continue;
      const double T = T0 - ci / gi;  // where it reaches zero
      if (ci < 0) active = true;
      if (gi > 0) lo = std::max(lo, T);
      else hi = std::min(hi, T);
    }
    if (!active) continue;
    double T = T0;
    if (lo <= hi) {
      T = std::clamp(T0, lo, hi);
      state = std::max(state, ReliefState::Acting);
    } else {
      T = std::clamp(0.5 * (lo + hi), inputLower(m, k), inputUpper(m, k));
      state = ReliefState::Infeasible;
    }
    if (!std::isfinite(T)) continue;
    const double dT = T - T0;
    u_free(k) = T;
    ctrl.u(k) = T;
    for (int j = 0; j < n; ++j) ctrl.u(g.control_inputs[std::size_t(j)]) += rd.du_c(j) * dT;
  }
  return state;
}

#if PRIMER_DEFINITIONS

PRIMER_INLINE ReliefData::ReliefData(const Model& m, int n_out, int nC)
    : v(2 * m.nq + m.nu() + m.nc()), c(nC), dv(2 * m.nq + m.nu() + m.nc()), du_c(n_out), tmp_o(n_out),
      grad(2 * m.nq + m.nu() + m.nc()) {}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
