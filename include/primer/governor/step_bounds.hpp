#pragma once
// The step's configuration bounds (docs/primer.md, "The step's bounds"): a linear constraint on the
// configuration alone, held over the whole step on Γ_σ and not only over the horizon.
//
// On Γ_σ (eq 7 (eq:deformed-manifold)) the outputs are q_out = r(s) + σ and the remaining
// coordinate follows from the phase θ, so every coordinate is affine in σ with a slope that does
// not depend on s. A constraint c = a·q + offset on the configuration is then
//     c(s, σ) = w(s) + b σ + offset,
// and it holds over the whole step iff  min_s w(s) + b σ + offset ≥ 0,  one affine condition on σ.
// σ persists across the impact, so the condition also holds the next step's bound, which the
// horizon sees only a fraction of a step before it is reached. The post-impact transition and the
// output error are left to the horizon's prediction: this is the steady state's part.
#include <algorithm>
#include <limits>
#include <vector>

#include "primer/governor/constraints.hpp"
#include "primer/hzd/zero_dynamics.hpp"
#include "primer/model/config.hpp"

namespace primer {

/// One configuration constraint of the stack over the whole step: c = worst + offset + slope σ.
struct StepBound {
  int constraint = -1;       ///< its index in the stack (its offset is read at run time)
  double worst = 0;          ///< min over the step of a·q on the gait (σ = 0)
  Eigen::RowVectorXd slope;  ///< b = ∂c/∂σ, the same at every phase
};

/// The stack's linear constraints on q alone that σ moves; empty: off (the default).
struct StepBounds {
  std::vector<StepBound> bounds;
};

/// The step bounds of stack cs on gait vc: every linear constraint whose terms are all on q and
/// whose slope b is not zero (a bound σ cannot move, such as one on the phase variable alone, is
/// left to the horizon). The worst phase is found on `samples` phases of the step.
PRIMER_INLINE StepBounds stepBounds(const Model& m, const VirtualConstraints& vc, const ConstraintStack& cs,
                                    int samples = 2001);

/// c of bound b at σ under the run-time values (the stack's offsets).
template <class D1>
double stepBoundValue(const StepBound& b, const ConstraintValues& values, const Eigen::MatrixBase<D1>& sigma) {
  return b.worst + values.offset(b.constraint) + b.slope.dot(sigma);
}

#if PRIMER_DEFINITIONS

PRIMER_INLINE StepBounds stepBounds(const Model& m, const VirtualConstraints& vc, const ConstraintStack& cs,
                                    int samples) {
  vc.validate(m);
  const int n = vc.size(), nq = m.nq;
  HzdData ws(m, n);
  for (int k : m.p1) ws.zd.q(k) = 0.0;  // the stance foot's coordinates: not on Γ_σ
  Eigen::VectorXd sigma = Eigen::VectorXd::Zero(n);
  const auto aq = [&](const Constraint& k) {  // a·q at ws.zd.q
    double v = 0;
    for (const auto& [i, a] : k.terms) v += a * ws.zd.q(i);
    return v;
  };
  StepBounds out;
  for (int j = 0; j < cs.size(); ++j) {
    const Constraint& k = cs[j];
    if (k.kind != Constraint::Kind::Linear || k.terms.empty()) continue;
    if (!std::all_of(k.terms.begin(), k.terms.end(), [&](const auto& t) { return t.first < nq; })) continue;
    StepBound b;
    b.constraint = j;
    b.slope.resize(n);
    sigma.setZero();
    manifoldState(m, vc, ws, vc.theta_plus, 1.0, sigma);
    const double at0 = aq(k);
    for (int i = 0; i < n; ++i) {  // exact: c is affine in σ
      sigma.setZero();
      sigma(i) = 1.0;
      manifoldState(m, vc, ws, vc.theta_plus, 1.0, sigma);
      b.slope(i) = aq(k) - at0;
    }
    if (!(b.slope.norm() > 1e-12)) continue;
    sigma.setZero();
    b.worst = std::numeric_limits<double>::infinity();
    for (int p = 0; p < samples; ++p) {
      const double s = double(p) / std::max(1, samples - 1);
      manifoldState(m, vc, ws, vc.theta_plus + s * vc.phaseSpan(), 1.0, sigma);
      b.worst = std::min(b.worst, aq(k));
    }
    out.bounds.push_back(std::move(b));
  }
  return out;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
