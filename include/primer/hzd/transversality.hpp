#pragma once
// Transversality (eq 5 (eq:transversality)) and the rank of the decoupling matrix L_g L_f h along a gait.
//
// Eq 5, α = B* D ν with ν = [r'; 1] the manifold tangent (null(∂h/∂q), general phase in
// zero_dynamics.hpp), must not vanish on the manifold for eq 10 (eq:rest-dyn) to be solvable; L_g L_f h must
// stay invertible (relative degree {2, …, 2}) for the IO-linearising controller. Both depend
// only on the configuration, so sampling the phase s ∈ [0, 1] on the (possibly shifted, σ)
// manifold reports both margins.
#include <cmath>
#include <limits>

#include "primer/hzd/zero_dynamics.hpp"
#include "primer/model/config.hpp"

namespace primer {

struct TransversalityReport {
  Status status = Status::Ok;  ///< first failure seen (LostTransversality, SingularDecoupling, ...)
  double min_abs_alpha = std::numeric_limits<double>::infinity();
  double s_min_alpha = 0;      ///< phase s where |α| is smallest
  double min_rcond = std::numeric_limits<double>::infinity();
  double s_min_rcond = 0;      ///< phase s where rcond(L_g L_f h) is smallest
  bool alpha_changes_sign = false;  ///< α crossed zero between two samples
  int samples = 0;
};

/// Samples s = k / samples, k = 0..samples, on Γ_σ (σ empty: the undeformed manifold).
PRIMER_INLINE TransversalityReport transversalityAlongGait(const Model& m, const VirtualConstraints& vc,
                                                           const ControllerGains& g, int samples = 200,
                                                           const Eigen::VectorXd& sigma = Eigen::VectorXd());

#if PRIMER_DEFINITIONS

PRIMER_INLINE TransversalityReport transversalityAlongGait(const Model& m, const VirtualConstraints& vc,
                                                           const ControllerGains& g, int samples,
                                                           const Eigen::VectorXd& sigma) {
  TransversalityReport rep;
  rep.samples = samples + 1;
  HzdData ws(m, vc.size());
  ws.zd.q.setZero();
  const Eigen::VectorXd sg = sigma.size() ? sigma : Eigen::VectorXd::Zero(vc.size());
  const Eigen::VectorXd uf = Eigen::VectorXd::Zero(m.nu()), om = Eigen::VectorXd::Zero(vc.size());
  double prev_alpha = 0;
  for (int k = 0; k <= samples; ++k) {
    const double s = double(k) / samples;
    const double th = vc.theta_plus + s * vc.phaseSpan();
    ManifoldPoint p;
    Status st = restrictionDynamics(m, vc, g, ws, th, 1.0, sg, uf, p);
    if (st != Status::Ok && st != Status::LostTransversality && st != Status::SingularDecoupling) {
      rep.status = st;
      return rep;
    }
    if (st != Status::Ok && rep.status == Status::Ok) rep.status = st;
    if (std::abs(p.alpha) < rep.min_abs_alpha) {
      rep.min_abs_alpha = std::abs(p.alpha);
      rep.s_min_alpha = s;
    }
    if (k > 0 && p.alpha * prev_alpha < 0) rep.alpha_changes_sign = true;
    prev_alpha = p.alpha;
    // The decoupling matrix depends on q only; evaluate it at the manifold configuration.
    const Eigen::VectorXd q = ws.zd.q, dq = ws.zd.dq;
    st = ioLinearizingControl(m, vc, g, ws, q, dq, om, uf);
    const double rc = ws.io.LgLfh_lu.rcond();
    if (st != Status::Ok && rep.status == Status::Ok) rep.status = st;
    if (rc < rep.min_rcond) {
      rep.min_rcond = rc;
      rep.s_min_rcond = s;
    }
  }
  if (rep.alpha_changes_sign && rep.status == Status::Ok) rep.status = Status::LostTransversality;
  return rep;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
