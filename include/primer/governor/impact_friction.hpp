#pragma once
// The touchdown's friction constraint (docs/primer.md, "The touchdown's friction"): the rigid
// impact's impulse on the new stance foot inside the friction cone. The stance constraints of
// eq 4 (eq:c-ode) hold between impacts only; an impulse outside the cone makes the foot land
// sliding, however well the stance force is kept afterwards.
//
// At the pre-impact state on Γ_σ, q⁻ = q(θ_td, σ) and q̇⁻ = ν(θ_td, σ) θ̇⁻ (σ̇ is zero there: the
// rate tapers to zero before the impact; θ_td is where the swing foot reaches the ground, near θ⁻),
// the impulse F_imp (hzd/impact.hpp) is linear in q̇⁻, and
//     c_I = (μ F_n − ‖F_t‖) / ‖F_imp‖ ≥ 0
// is (μ − r)/√(1 + r²) with r = |F_t|/F_n when F_n > 0, and negative when F_n ≤ 0. On Γ_σ it
// depends on σ alone. The controller reaches the impact with the output error's decay added
// (output_transient.hpp), as the state constraints are predicted, so the prediction adds it too.
#include <cmath>

#include "primer/governor/touchdown_bound.hpp"
#include "primer/hzd/impact.hpp"
#include "primer/hzd/zero_dynamics.hpp"

namespace primer {

/// Whether the governor keeps the touchdown impulse in the friction cone, and the foot it lands on.
struct ImpactFriction {
  bool enabled = false;
  BodyPoint swing;  ///< the swing foot's contact point (Relabeling::swing)
};

namespace detail {
/// The phase at which the swing foot reaches the stance foot's height on Γ_σ near θ⁻ (Newton on
/// the height, ∂z/∂θ = J_z ν, from `start`, or from θ⁻ when start is not in the step's last third):
/// the plant's touchdown, which σ moves away from the gait's θ⁻. θ⁻ itself when Newton leaves
/// the last third of the step or does not converge.
template <class D1>
double touchdownPhase(const Model& m, const VirtualConstraints& vc, const ImpactFriction& imp, HzdData& ws,
                      const Eigen::MatrixBase<D1>& sigma, double start) {
  const double span = vc.phaseSpan();
  const auto near = [&](double th) {
    const double ds = (th - vc.theta_minus) / span;
    return std::isfinite(th) && ds >= -0.3 && ds <= 0.1;
  };
  double th = near(start) ? start : vc.theta_minus;
  for (int it = 0; it < 8; ++it) {
    const double z = swingHeight(m, vc, imp.swing, ws, th, sigma);
    if (std::abs(z) < 1e-9) return th;
    pointJacobian(m, ws.model, imp.swing, ws.model.J);
    const double next = th - z / ws.model.J.row(2).dot(ws.zd.nu);
    if (!near(next)) break;
    th = next;
  }
  return vc.theta_minus;
}
}  // namespace detail

/// c_I at μ into c, for the pre-impact state the controller reaches: on Γ_σ at the touchdown
/// (detail::touchdownPhase) with phase rate θ̇⁻, plus the output error e = (e_y, e_ẏ) predicted for
/// the impact (output_transient.hpp): q_out = r + σ + e_y, q̇_out = r' ṡ + e_ẏ. theta_td: in, where
/// the search for the touchdown starts (NaN: at θ⁻); out, the touchdown. `ws` is
/// restriction-dynamics scratch (its q and dq are overwritten); sigma_e is scratch of σ's size.
template <class D1, class D2>
Status impactFrictionMargin(const Model& m, const VirtualConstraints& vc, const ImpactFriction& imp,
                            HzdData& ws, ImpactImpulseData& w, const Eigen::MatrixBase<D1>& sigma,
                            const Eigen::MatrixBase<D2>& e, double dtheta, double mu, Eigen::VectorXd& sigma_e,
                            double& theta_td, double& c) {
  const int n = vc.size();
  sigma_e = sigma + e.head(n);
  theta_td = detail::touchdownPhase(m, vc, imp, ws, sigma_e, theta_td);
  manifoldState(m, vc, ws, theta_td, dtheta, sigma_e);
  const double cn = vc.phase(m.qn);
  for (int i = 0; i < n; ++i) {  // the velocity error at constant θ̇
    const int k = vc.outputs[i];
    ws.zd.dq(k) += e(n + i);
    ws.zd.dq(m.qn) -= vc.phase(k) * e(n + i) / cn;
  }
  const Status st = impactImpulse(m, ws.model, imp.swing, ws.zd.q, ws.zd.dq, w);
  if (st != Status::Ok) return st;
  const int nc = m.nc();
  const double fn = w.impulse(nc - 1), ft = w.impulse.head(nc - 1).norm(), norm = std::hypot(fn, ft);
  if (!(norm > 0)) return Status::SingularMassMatrix;  // no impulse: the foot does not strike
  c = (mu * fn - ft) / norm;
  return Status::Ok;
}

}  // namespace primer
