#pragma once
// A spatial biped walking on its pinned foot through its template (template_gait.hpp): the
// task-space law (task_space_law.hpp) at every control period, its input held over the period and
// saturated at the model's limits, the stance flow by RK4 with the loop closures projected after
// each step (projectOntoLoops), and a rigid impact with the mirrored relabelling (impact.hpp) when
// the swing foot reaches the ground after mid-step. When an input is spare (the torso's yaw left
// free) the thrusters run the template's speed and heading loops (template_thrust.hpp): their
// pitch references and the row that holds their thrusts' sum come from the split of κ m g ẑ, the
// force that pulls the centre of mass's velocity to the template orbit's and the moment that
// holds the torso's heading. The walk ends in a fall on a lift-off or a slip
// of the stance foot (its GRF against μ and the circular cone), an impact the ground cannot give
// (a pulling or sliding impulse), a law that gives up (its Status) or a state that leaves its
// finite range; the result says which and when. The plant is the controller's model, or that model
// with its inertias perturbed, its state seen through a sensor (noise, delay) (the pinned plant is
// the model's own check; DART judges the contact).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "primer/hzd/impact.hpp"
#include "primer/hzd/task_space_law.hpp"
#include "primer/hzd/template_gait.hpp"
#include "primer/hzd/template_thrust.hpp"
#include "primer/integrate/rk4.hpp"
#include "primer/model/input_limits.hpp"
#include "primer/sim/plant.hpp"

namespace primer {

struct TemplateWalkConfig {
  double t_end = 2.0;
  double control_dt = 1e-3;  ///< the law's period; also the RK4 step
  double mu = 0.7;           ///< the ground's friction coefficient
  double omega = 20;         ///< the outputs' bandwidth: K_p = ω² I, K_d = 2 ω I (critically damped)
  double transition = 0.35;  ///< the post-impact transition's length in s (0: none)
  /// The thrusters' loops (template_thrust.hpp): k_v = speed_share ω, a quarter of the outputs'
  /// bandwidth, so that the thrusters' pitch (an output at ω) follows it; k_ψ = heading_share ω,
  /// half of k_v, so that the heading's differential pitch leaves the pitch outputs to the speed
  /// loop (docs/harpy.md); 0: no speed loop, no heading loop.
  double speed_share = 0.25;
  double heading_share = 0.125;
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
  PRIMER_INLINE Status control(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                               TemplateWalkResult& res);
  PRIMER_INLINE Status contact(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, TemplateWalkResult& res);

  const Model& m_;
  Model plant_;  // m with cfg's inertia error
  const TemplateEmbedding& e_;
  const TemplateGait& g_;
  const Relabeling& rl_;
  TemplateWalkConfig cfg_;
  bool spare_;
  TaskLawData w_;
  ThrustMap map_;
  std::vector<int> pitch_rows_;  // the embedding's row of each vectored thruster's pitch
  ThrustSplit split_;
  Eigen::Vector3d thrust_force_ = Eigen::Vector3d::Zero(), swing_start_, foot_;
  double thrust_moment_ = 0;
  OutputReference ref_;
  OutputTransition tr_;
  Eigen::MatrixXd Kp_, Kd_;
  Data<double> d_;  // the plant's
  Sensor sensor_;
  Eigen::VectorXd u_, us_, x_, x0_, dx_;
  int ticks_ = 0, saturated_ = 0;
};

/// Walks from (q, q̇) (a step's start, e.g. templateInitialState) until t_end or a fall.
PRIMER_INLINE TemplateWalkResult walkTemplate(const Model& m, const TemplateEmbedding& e, const TemplateGait& g,
                                              const Relabeling& rl, const TemplateWalkConfig& cfg,
                                              Eigen::VectorXd q, Eigen::VectorXd qd);

#if PRIMER_DEFINITIONS

PRIMER_INLINE TemplateWalker::TemplateWalker(const Model& m, const TemplateEmbedding& e, const TemplateGait& g,
                                             const Relabeling& rl, const TemplateWalkConfig& cfg)
    : m_(m),
      plant_([&] {
        Model p = m;  // before d_ (Data keeps the bodies' constant inertial terms)
        if (cfg.inertia_error > 0) perturbInertia(p, cfg.inertia_error, cfg.inertia_seed);
        return p;
      }()),
      e_(e),
      g_(g),
      rl_(rl),
      cfg_(cfg),
      spare_(e.size() < m.nu()),
      w_(m, e, spare_ ? 1 : 0),
      ref_(e.size()),
      Kp_(cfg.omega * cfg.omega * Eigen::MatrixXd::Identity(e.size(), e.size())),
      Kd_(2 * cfg.omega * Eigen::MatrixXd::Identity(e.size(), e.size())),
      d_(plant_),
      sensor_(m.nq, cfg.sensor, cfg.control_dt),
      u_(m.nu()),
      us_(m.nu()),
      x_(2 * m.nq),
      x0_(2 * m.nq),
      dx_(2 * m.nq) {
  // The thrusters carry the weight the template leaves them, κ m g in all, shared equally (the
  // nominal input; the motors idle at u₀). With a spare input their sum is a row of the law, set
  // with their pitch references by the speed loop.
  const double weight = g.spec.thrust_share * m.totalMass() * -m.gravity.z();
  for (std::size_t k = 0; k < m.thrusters.size(); ++k) {
    const int i = int(m.actuators.size() + k);
    w_.u_nominal(i) = weight / double(m.thrusters.size());
    if (spare_) w_.input_rows(0, i) = 1;
  }
  if (spare_) {
    if (e.torso < 0) throw ModelError(m.source + ": walkTemplate's speed loop needs the torso in the embedding");
    map_ = makeThrustMap(m, m.bodies[std::size_t(e.torso)].name);
    const int first = 2 + e.torsoRows() + 3 * int(e.points.size());
    for (const VectoredThruster& v : map_.thrusters) {
      const auto it = std::find(e.joints.begin(), e.joints.end(), v.joint);
      if (it == e.joints.end())
        throw ModelError(m.source + ": walkTemplate's speed loop turns thruster '" +
                         m.thrusters[std::size_t(v.thruster)].name +
                         "', whose pitch joint the embedding must hold (EmbeddingOptions::joints)");
      pitch_rows_.push_back(first + int(it - e.joints.begin()));
    }
  }
  split_ = ThrustSplit(int(map_.thrusters.size()));
  tr_.coeffs = Eigen::MatrixXd::Zero(e.size(), 4);
  u_.setZero();
  us_.setZero();
}

PRIMER_INLINE Status TemplateWalker::control(const Eigen::Ref<const Eigen::VectorXd>& q,
                                             const Eigen::Ref<const Eigen::VectorXd>& qd, TemplateWalkResult& res) {
  Status st = taskSpaceOutputs(m_, e_, w_, q, qd);
  if (st != Status::Ok) return st;
  templateReference(g_, e_, w_.outputs, foot_, swing_start_, ref_, &tr_);
  if (spare_) {
    st = templateThrust(m_, g_, map_, w_.model, w_.outputs, cfg_.speed_share * cfg_.omega,
                        cfg_.heading_share * cfg_.omega, thrust_force_, thrust_moment_, split_);
    if (st != Status::Ok) return st;
    for (std::size_t k = 0; k < pitch_rows_.size(); ++k) {
      ref_.yd(pitch_rows_[k]) = split_.angle(int(k));
      ref_.dyd(pitch_rows_[k]) = ref_.ddyd(pitch_rows_[k]) = 0;
    }
    w_.input_values(0) = split_.thrust.sum();
  }
  st = taskSpaceInput(e_, w_, ref_, Kp_, Kd_, qd, u_);
  if (st != Status::Ok) return st;
  res.max_output_error = std::max(res.max_output_error, w_.y.cwiseAbs().maxCoeff());
  bool sat = false;
  for (int k = 0; k < m_.nu(); ++k) {
    us_(k) = std::clamp(u_(k), inputLower(m_, k), inputUpper(m_, k));
    sat = sat || us_(k) != u_(k);
  }
  ++ticks_;
  saturated_ += sat;
  res.saturated_fraction = double(saturated_) / ticks_;
  return Status::Ok;
}

PRIMER_INLINE Status TemplateWalker::contact(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                             TemplateWalkResult& res) {
  if (stanceAcceleration(plant_, d_, q, qd, us_) != Status::Ok) return Status::SingularMassMatrix;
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
    if (stanceAcceleration(plant_, d_, xs.head(nq), xs.tail(nq), us_) == Status::Ok) dx_.tail(nq) = d_.qdd;
    else dx_.tail(nq).setConstant(std::numeric_limits<double>::quiet_NaN());  // ends the walk: Diverged
    return dx_;
  };
  const auto finish = [&](Status st) {
    res.status = st;
    res.t = t;
    return st;
  };
  // The step's start: where the swing foot leaves from, and the transition that cancels the
  // output error there (against the reference without it), from the state the impact map gave
  // (the sensor's view starts at the step's first control period).
  forwardKinematics(plant_, d_, q);
  swing_start_ = pointPosition(d_, rl_.swing);
  foot_ = pointPosition(d_, plant_.contact);
  tr_.end = -1;
  Status st = taskSpaceOutputs(m_, e_, w_, q, qd);
  if (st != Status::Ok) return finish(st);
  templateReference(g_, e_, w_.outputs, foot_, swing_start_, ref_);
  w_.y = w_.outputs.h - ref_.yd;
  w_.dy = w_.outputs.dh - ref_.dyd * w_.outputs.dphi;
  beginTemplateTransition(g_, w_.outputs, w_.y, w_.dy, cfg_.transition, tr_);
  while (t < cfg_.t_end - 1e-12) {
    x0_ << q, qd;
    const Eigen::VectorXd& seen = cfg_.sensor.exact() ? x0_ : sensor_.measure(x0_);
    if ((st = control(seen.head(nq), seen.tail(nq), res)) != Status::Ok) return finish(st);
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
    if (!(pointPosition(d_, rl_.swing).z() <= 0 && templatePhase(g_, w_.outputs.phi) > 0.5)) {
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
      (pointPosition(d_, rl_.swing).z() > 0 ? lo : hi) = mid;
    }
    x_ = rk4Step(flow, t, x0_, hi);
    t += hi;
    if ((st = state(x_)) != Status::Ok) return finish(st);
    const ImpactResult imp = impactMap(plant_, d_, rl_, q, qd);
    if (imp.status != Status::Ok) return finish(imp.status);
    if (!(imp.impulse(2) > 0) || std::hypot(imp.impulse(0), imp.impulse(1)) > cfg_.mu * imp.impulse(2))
      return finish(imp.impulse(2) > 0 ? Status::Slip : Status::LiftOff);
    Eigen::VectorXd qn, dqn;
    relabel(plant_, d_, rl_, q, imp.dq_plus, qn, dqn);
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
