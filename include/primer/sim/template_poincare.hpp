#pragma once
// The Poincaré map of a walk through the template (template_walker.hpp) on the post-impact
// section: from one step's first state to the next one's, in z = [q; q̇] without the stance foot's
// coordinates p_1 (they only translate the robot; ṗ_1 = 0 on the pinned foot). Its
// finite-difference Jacobian, a fixed point by Newton's method and the Jacobian's eigenvalues
// (eigenvaluesOf, poincare.hpp) say whether the walk's orbit is stable. The gait's geometry is
// fixed in the world, so the stance yaw stays in z (a turned robot is another state). The map is
// the plant's (cfg's inertia error) with the controller seeing the state exactly.
#include <limits>
#include <vector>

#include "primer/hzd/poincare.hpp"
#include "primer/sim/template_walker.hpp"

namespace primer {

class TemplatePoincare {
 public:
  PRIMER_INLINE TemplatePoincare(const Model& m, const TemplateEmbedding& e, const TemplateGait& g,
                                 const Relabeling& rl, const TemplateWalkConfig& cfg);

  int size() const { return 2 * int(free_.size()); }
  PRIMER_INLINE Eigen::VectorXd fromState(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  /// The state of z with the stance foot at the origin, the loops closed (projectOntoLoops).
  PRIMER_INLINE void toState(const Eigen::VectorXd& z, Eigen::VectorXd& q, Eigen::VectorXd& qd);

  /// One step from z to the next post-impact z (and the step's duration); the fall's Status when
  /// the step does not end in an impact.
  PRIMER_INLINE Status map(const Eigen::VectorXd& z, Eigen::VectorXd& z_next, double* period = nullptr);
  /// Central differences of the map at z.
  PRIMER_INLINE Status jacobian(const Eigen::VectorXd& z, Eigen::MatrixXd& J, double eps = 1e-6);
  /// Newton's method on P(z) − z = 0 from z (mapFixedPoint); residual: |P(z) − z| at the end.
  PRIMER_INLINE Status fixedPoint(Eigen::VectorXd& z, int iterations = 6, double tol = 1e-10);
  double residual = 0;

 private:
  const Model& m_;
  const TemplateEmbedding& e_;
  const TemplateGait& g_;
  const Relabeling& rl_;
  TemplateWalkConfig cfg_;
  std::vector<int> free_;  // the coordinates other than p_1
  Data<double> d_;
};

/// A walk's periodic orbit: its fixed point z, |P(z) − z|, the step's duration there, the map's
/// Jacobian and its eigenvalues; status Ok, or the fall or Newton's failure that stopped it.
struct TemplateOrbit {
  Status status = Status::Ok;
  Eigen::VectorXd z;
  double residual = 0, step_time = 0;
  Eigen::MatrixXd jacobian;
  Eigen::VectorXcd eigenvalues;
};

/// The orbit the walk from (q, q̇) (a step's start) settles on: `steps` steps walked, then Newton's
/// method (`iterations`) on the Poincaré map from there.
PRIMER_INLINE TemplateOrbit templateOrbit(const Model& m, const TemplateEmbedding& e, const TemplateGait& g,
                                          const Relabeling& rl, const TemplateWalkConfig& cfg, Eigen::VectorXd q,
                                          Eigen::VectorXd qd, int steps = 12, int iterations = 6);

#if PRIMER_DEFINITIONS

PRIMER_INLINE TemplateOrbit templateOrbit(const Model& m, const TemplateEmbedding& e, const TemplateGait& g,
                                          const Relabeling& rl, const TemplateWalkConfig& cfg, Eigen::VectorXd q,
                                          Eigen::VectorXd qd, int steps, int iterations) {
  TemplateOrbit o;
  TemplateWalkConfig c = cfg;
  c.t_end = std::numeric_limits<double>::infinity();
  c.sensor = SensorSpec{};
  TemplateWalker walker(m, e, g, rl, c);
  TemplateWalkResult res;
  double t = 0;
  for (int k = 0; k < steps && o.status == Status::Ok; ++k) o.status = walker.step(q, qd, t, res);
  TemplatePoincare P(m, e, g, rl, c);
  o.z = P.fromState(q, qd);
  if (o.status != Status::Ok) return o;
  o.status = P.fixedPoint(o.z, iterations);
  o.residual = P.residual;
  Eigen::VectorXd next;
  if (o.status == Status::Ok) o.status = P.map(o.z, next, &o.step_time);
  if (o.status == Status::Ok) o.status = P.jacobian(o.z, o.jacobian);
  if (o.status == Status::Ok) o.eigenvalues = eigenvaluesOf(o.jacobian);
  return o;
}

PRIMER_INLINE TemplatePoincare::TemplatePoincare(const Model& m, const TemplateEmbedding& e, const TemplateGait& g,
                                                 const Relabeling& rl, const TemplateWalkConfig& cfg)
    : m_(m), e_(e), g_(g), rl_(rl), cfg_(cfg), d_(m) {
  cfg_.t_end = std::numeric_limits<double>::infinity();
  cfg_.sensor = SensorSpec{};  // a map of the state: the controller sees it exactly
  for (int i = 0; i < m.nq; ++i)
    if (i != m.p1[0] && i != m.p1[1] && i != m.p1[2]) free_.push_back(i);
}

PRIMER_INLINE Eigen::VectorXd TemplatePoincare::fromState(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
  const int n = int(free_.size());
  Eigen::VectorXd z(2 * n);
  for (int k = 0; k < n; ++k) {
    z(k) = q(free_[std::size_t(k)]);
    z(n + k) = qd(free_[std::size_t(k)]);
  }
  return z;
}

PRIMER_INLINE void TemplatePoincare::toState(const Eigen::VectorXd& z, Eigen::VectorXd& q, Eigen::VectorXd& qd) {
  const int n = int(free_.size());
  q = Eigen::VectorXd::Zero(m_.nq);
  qd = Eigen::VectorXd::Zero(m_.nq);
  for (int k = 0; k < n; ++k) {
    q(free_[std::size_t(k)]) = z(k);
    qd(free_[std::size_t(k)]) = z(n + k);
  }
  projectOntoLoops(m_, d_, q, qd);
}

PRIMER_INLINE Status TemplatePoincare::map(const Eigen::VectorXd& z, Eigen::VectorXd& z_next, double* period) {
  Eigen::VectorXd q, qd;
  toState(z, q, qd);
  TemplateWalker walker(m_, e_, g_, rl_, cfg_);
  TemplateWalkResult res;
  double t = 0;
  const Status st = walker.step(q, qd, t, res);
  if (st != Status::Ok) return st;
  if (res.steps != 1) return Status::Diverged;
  z_next = fromState(q, qd);
  if (period) *period = t;
  return Status::Ok;
}

PRIMER_INLINE Status TemplatePoincare::jacobian(const Eigen::VectorXd& z, Eigen::MatrixXd& J, double eps) {
  return mapJacobian([&](const Eigen::VectorXd& a, Eigen::VectorXd& out) { return map(a, out); }, z, J, eps);
}

PRIMER_INLINE Status TemplatePoincare::fixedPoint(Eigen::VectorXd& z, int iterations, double tol) {
  return mapFixedPoint([&](const Eigen::VectorXd& a, Eigen::VectorXd& out) { return map(a, out); },
                       [&](const Eigen::VectorXd& a, Eigen::MatrixXd& J) { return jacobian(a, J); }, z, iterations,
                       tol, residual);
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
