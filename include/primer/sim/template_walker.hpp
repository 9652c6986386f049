#pragma once
// A spatial biped walking on its pinned foot through its template (control/template_controller.hpp):
// the controller's input held over each control period, the stance flow by RK4 with the loop
// closures projected after each step (projectOntoLoops), and a rigid impact with the mirrored
// relabelling (impact.hpp) when the swing foot reaches the ground after mid-step. The walk ends in a
// fall on a lift-off or a slip of the stance foot (its GRF against μ and the circular cone), an
// impact the ground cannot give (a pulling or sliding impulse), a law that gives up (its Status) or
// a state that leaves its finite range; the result says which and when. The plant is the
// controller's model, or that model with its inertias perturbed, its state seen through a sensor
// (noise, delay) (the pinned plant is the model's own check; DART judges the contact,
// dart/template_walker.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "primer/control/template_controller.hpp"
#include "primer/integrate/rk4.hpp"
#include "primer/sim/plant.hpp"

namespace primer {

struct TemplateWalkConfig {
  double t_end = 2.0;
  double control_dt = 1e-3;  ///< the law's period; also the RK4 step
  double mu = 0.7;           ///< the ground's friction coefficient
  TemplateControlOptions control;
  /// The plant: the model with perturbInertia(inertia_error, inertia_seed) (sim/plant.hpp), and the
  /// controller's measurement of its state.
  double inertia_error = 0;
  std::uint64_t inertia_seed = 1;
  SensorSpec sensor;
};

struct TemplateWalkResult {
  int steps = 0;
  double t = 0;                      ///< where the walk ended
  Status status = Status::Ok;        ///< Ok: t_end reached; else what ended it
  bool fell() const { return status != Status::Ok; }
  double max_output_error = 0;       ///< max |y| over the walk
  double max_friction_ratio = 0;     ///< max |F_t| / F_n of the stance GRF
  /// What the template sees of it: its GRF runs along the leg, so its friction ratio at the full
  /// robot's centre of mass c is |c − p|_xy / (c − p)_z; the max of that, and of the full robot's
  /// ratio less it at the same instant.
  double max_template_friction_ratio = 0, max_friction_ratio_gap = -std::numeric_limits<double>::infinity();
  double min_normal_force = std::numeric_limits<double>::infinity();
  double saturated_fraction = 0;     ///< share of control periods with an input at its limit
  std::vector<double> step_times;    ///< the impacts' times
};

/// The walker's workspace and its steps, one at a time (a Poincaré map takes them so).
class TemplateWalker {
 public:
  /// ModelError when the speed loop cannot run (no torso in the embedding, or a vectored
  /// thruster's pitch joint not among its rows); InputError for a bad inertia error or sensor.
  PRIMER_INLINE TemplateWalker(const Model& m, const TemplateEmbedding& e, const TemplateGait& g, const Relabeling& rl,
                               const TemplateWalkConfig& cfg);

  /// One step from (q, q̇) at a step's start at time t (the post-impact transition begun from its
  /// output error there) to the next impact, located inside its control period by bisection; q, q̇
  /// and t are then the relabelled post-impact state and its time, and res counts the step. Also
  /// stops at cfg.t_end (Ok) and at a fall (its Status; q, q̇ and t where it ended). res collects
  /// the walk's extremes across calls.
  PRIMER_INLINE Status step(Eigen::VectorXd& q, Eigen::VectorXd& qd, double& t, TemplateWalkResult& res);

 private:
  PRIMER_INLINE Status contact(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, TemplateWalkResult& res);

  Model plant_;  // the controller's model with cfg's inertia error
  TemplateWalkConfig cfg_;
  TemplateController c_;
  Data<double> d_;  // the plant's
  Sensor sensor_;
  Eigen::VectorXd x_, x0_, dx_;
  int ticks_ = 0, saturated_ = 0;
};

/// Walks from (q, q̇) (a step's start, e.g. templateInitialState) until t_end or a fall.
PRIMER_INLINE TemplateWalkResult walkTemplate(const Model& m, const TemplateEmbedding& e, const TemplateGait& g,
                                              const Relabeling& rl, const TemplateWalkConfig& cfg,
                                              Eigen::VectorXd q, Eigen::VectorXd qd);

#if PRIMER_DEFINITIONS

PRIMER_INLINE TemplateWalker::TemplateWalker(const Model& m, const TemplateEmbedding& e, const TemplateGait& g,
                                             const Relabeling& rl, const TemplateWalkConfig& cfg)
    : plant_([&] {
        Model p = m;  // before d_ (Data keeps the bodies' constant inertial terms)
        if (cfg.inertia_error > 0) perturbInertia(p, cfg.inertia_error, cfg.inertia_seed);
        return p;
      }()),
      cfg_(cfg),
      c_(m, e, g, rl, cfg.control),
      d_(plant_),
      sensor_(m.nq, cfg.sensor, cfg.control_dt),
      x_(2 * m.nq),
      x0_(2 * m.nq),
      dx_(2 * m.nq) {}

PRIMER_INLINE Status TemplateWalker::contact(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                             TemplateWalkResult& res) {
  if (stanceAcceleration(plant_, d_, q, qd, c_.input()) != Status::Ok) return Status::SingularMassMatrix;
  const double fn = d_.F(2), ratio = std::hypot(d_.F(0), d_.F(1)) / fn;
  res.min_normal_force = std::min(res.min_normal_force, fn);
  if (!(fn > 0)) return Status::LiftOff;
  res.max_friction_ratio = std::max(res.max_friction_ratio, ratio);
  const Eigen::Vector3d r = centerOfMass(plant_, d_) - pointPosition(d_, plant_.contact);
  const double templ = r.head<2>().norm() / r.z();
  res.max_template_friction_ratio = std::max(res.max_template_friction_ratio, templ);
  res.max_friction_ratio_gap = std::max(res.max_friction_ratio_gap, ratio - templ);
  return ratio > cfg_.mu ? Status::Slip : Status::Ok;
}

PRIMER_INLINE Status TemplateWalker::step(Eigen::VectorXd& q, Eigen::VectorXd& qd, double& t,
                                          TemplateWalkResult& res) {
  const int nq = plant_.nq;
  const auto flow = [&](double, const Eigen::VectorXd& xs) {
    dx_.head(nq) = xs.tail(nq);
    if (stanceAcceleration(plant_, d_, xs.head(nq), xs.tail(nq), c_.input()) == Status::Ok) dx_.tail(nq) = d_.qdd;
    else dx_.tail(nq).setConstant(std::numeric_limits<double>::quiet_NaN());  // ends the walk: Diverged
    return dx_;
  };
  const auto finish = [&](Status st) {
    res.status = st;
    res.t = t;
    return st;
  };
  // The step's start, from the state the impact map gave (the sensor's view starts at the step's
  // first control period).
  const Status begun = c_.beginStep(q, qd);
  if (begun != Status::Ok) return finish(begun);
  Status st = Status::Ok;
  while (t < cfg_.t_end - 1e-12) {
    x0_ << q, qd;
    const Eigen::VectorXd& seen = cfg_.sensor.exact() ? x0_ : sensor_.measure(x0_);
    if ((st = c_.tick(seen.head(nq), seen.tail(nq))) != Status::Ok) return finish(st);
    res.max_output_error = std::max(res.max_output_error, c_.outputError());
    saturated_ += c_.saturated();
    res.saturated_fraction = double(saturated_) / ++ticks_;
    const double dt = std::min(cfg_.control_dt, cfg_.t_end - t);  // the last period ends at t_end
    x_ = rk4Step(flow, t, x0_, dt);
    const auto state = [&](const Eigen::VectorXd& x) {
      q = x.head(nq);
      qd = x.tail(nq);
      if (!q.allFinite() || !qd.allFinite()) return Status::Diverged;
      projectOntoLoops(plant_, d_, q, qd);
      return contact(q, qd, res);
    };
    if ((st = state(x_)) != Status::Ok) {
      t += dt;
      return finish(st);
    }
    forwardKinematics(plant_, d_, q);
    if (!(pointPosition(d_, c_.relabeling().swing).z() <= 0 && c_.phase() > 0.5)) {
      t += dt;
      continue;
    }
    // Touchdown inside this period: bisect for the time the swing foot reaches the ground.
    double lo = 0, hi = dt;
    for (int it = 0; it < 40 && hi - lo > 1e-12; ++it) {
      const double mid = (lo + hi) / 2;
      x_ = rk4Step(flow, t, x0_, mid);
      q = x_.head(nq);
      forwardKinematics(plant_, d_, q);
      (pointPosition(d_, c_.relabeling().swing).z() > 0 ? lo : hi) = mid;
    }
    x_ = rk4Step(flow, t, x0_, hi);
    t += hi;
    if ((st = state(x_)) != Status::Ok) return finish(st);
    const ImpactResult imp = impactMap(plant_, d_, c_.relabeling(), q, qd);
    if (imp.status != Status::Ok) return finish(imp.status);
    if (!(imp.impulse(2) > 0) || std::hypot(imp.impulse(0), imp.impulse(1)) > cfg_.mu * imp.impulse(2))
      return finish(imp.impulse(2) > 0 ? Status::Slip : Status::LiftOff);
    Eigen::VectorXd qn, dqn;
    relabel(plant_, d_, c_.relabeling(), q, imp.dq_plus, qn, dqn);
    q = qn;
    qd = dqn;
    ++res.steps;
    res.step_times.push_back(t);
    sensor_.restart();
    return finish(Status::Ok);
  }
  return finish(Status::Ok);
}

PRIMER_INLINE TemplateWalkResult walkTemplate(const Model& m, const TemplateEmbedding& e, const TemplateGait& g,
                                              const Relabeling& rl, const TemplateWalkConfig& cfg,
                                              Eigen::VectorXd q, Eigen::VectorXd qd) {
  TemplateWalker walker(m, e, g, rl, cfg);
  TemplateWalkResult res;
  double t = 0;
  while (t < cfg.t_end - 1e-12 && walker.step(q, qd, t, res) == Status::Ok) {
  }
  return res;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
