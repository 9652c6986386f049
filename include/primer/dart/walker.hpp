#pragma once
// A primed controller walking a robot in DART: the counterpart of sim/'s pinned-foot walkers with
// real contact, one loop for every DART plant (dart/biped_plant.hpp, dart/vlip_plant.hpp). Each
// control period the controller measures the plant's state in its stance coordinates and computes
// the input (ControlLoop, sim/control_loop.hpp: saturated at the model's limits, under an injected
// fault), which DART applies for the period's steps; a controller fault does not end the walk (the
// plant applies the last valid command), one that lasts to the end is a fall of kind fault. A
// touchdown is DART's: the swing foot's first contact past mid-step (phase s > arm_phase) moves
// the stance to that foot and starts the post-impact transition from the state DART's impact left;
// the next tick runs at once. Nothing pins the stance foot, so the walker measures what the
// pinned-foot walker can only count: how far and how fast the stance foot slides, whether it lifts
// off, |F_t|/F_n of DART's contact force against μ, and falls.
//
// What differs between plants is a handful of overloads next to each plant's walker
// (dart/biped_walker.hpp, dart/vlip_walker.hpp): checkPush, deliverPush, hasFallen,
// stanceFootClearance, frameForce and landingRatio.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "primer/control/primed_controller.hpp"
#include "primer/dart/ground.hpp"
#include "primer/model/errors.hpp"
#include "primer/sim/control_loop.hpp"
#include "primer/sim/plant.hpp"
#include "primer/sim/scenario_stats.hpp"

namespace primer {

/// Why a DART walk ended early.
enum class DartFall { None, Body, Slide, Fault, Diverged };

inline const char* toString(DartFall f) {
  switch (f) {
    case DartFall::None: return "none";
    case DartFall::Body: return "a body other than a foot reached the ground";
    case DartFall::Slide: return "the stance foot slid beyond the fall distance";
    case DartFall::Fault: return "controller fault";
    case DartFall::Diverged: return "DART's state is not finite";
  }
  return "?";
}

/// One control period in DART.
struct DartSample {
  double t = 0, s = 0, mu = 0;
  Eigen::VectorXd q, dq, sigma, u, u_demand;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< stance GRF, world, N (mean over the period)
  double ratio = 0;         ///< |F_t|/F_n of that force (+inf without normal force)
  double slip_speed = 0;    ///< m/s, the stance foot's, at the period's end
  double slip = 0;          ///< m, stance-foot slide accumulated since the run began
  double cmin = 0;          ///< the smallest true constraint value of the period (see run())
  bool saturated = false;   ///< the tick clamped an input
  bool lifted = false;      ///< the stance foot lifted off (DartWalker::lift_height) during the period
  int stance_leg = 0;       ///< the plant's stanceLeg()
};

/// A step in DART: from one touchdown to the next.
struct DartStep {
  double t_start = 0, t_end = 0;
  double slide = 0;      ///< m, the stance foot's path length while it was the stance foot
  double max_slip_speed = 0;
  double max_ratio = 0;  ///< of the stance force while F_n > 0
  long lifted_steps = 0;  ///< DART steps with the stance foot lifted off
  /// The rigid impact's |F_t|/F_n (hzd/impact.hpp, the controller's model) at the state DART had
  /// at the start of the control period in which this step's touchdown came (-1: the first
  /// step, or the VLIP, whose massless template leg lands without an impulse): above μ, the foot
  /// lands sliding, whatever the stance force does afterwards.
  double landing_ratio = -1;
};

template <class Plant>
class DartWalker {
 public:
  using World = ControlLoop::World;

  /// world(t, values): the truth at time t (μ under the foot, bounds), for the ground and the
  /// true constraint values, and what the governor is told unless `told` is set.
  DartWalker(const PrimedController& c, Plant& plant, World world = {})
      : c_(c), plant_(plant), loop_(c, std::move(world)), landing_(*c.model),
        v_(c.governor.constraints.layout().size()), values_(c.governor.constraints.size()) {
    c.vc.validate(*c.model);
    if (c.model->nq != plant.model().nq || c.model->nu() != plant.model().nu())
      throw ModelError("DartWalker: the plant's model has other coordinates or inputs than the controller's");
  }

  double arm_phase = 0.5;     ///< touchdowns count for s > arm_phase
  double lift_height = 1e-3;  ///< m: a stance foot without contact this high above the ground has lifted off
  double fall_slide = 0.05;   ///< m: a stance foot sliding this far within one step is a fall
  double transition = 0.2;    ///< post-impact transition length in s (0: none)
  double control_dt = 1e-3;   ///< s, a multiple of the plant's time step
  /// What the governor is told at time t in place of the World's truth.
  World told;
  /// Called before each control tick with the phase s of the true state (e.g. to impose a
  /// deformation σ while the governor is off).
  std::function<void(double s, PrimedControllerData&)> before_tick;
  /// A push delivered by DART at push.time (the plant's deliverPush); push.time < 0: none.
  Push push;

  /// The controller measures the plant's state through this sensor (after control_dt is set).
  void setSensor(const SensorSpec& s) {
    loop_.dt = control_dt;
    loop_.setSensor(s);
  }
  /// A fault injected between the plant and the controller (sim/fault.hpp).
  void setFault(const Fault& f) { loop_.setFault(f); }

  /// Walks from (q0, q̇0) (stance coordinates in the plant's present frame) until t_end or a
  /// fall; `each` sees every period. The true constraint values of a period (DartSample::cmin):
  /// the controller's stack on the state at the period's start, the demanded input and DART's
  /// stance force over the period in the controller's frame of that state, against the World's
  /// true values.
  DartFall run(const Eigen::VectorXd& q0, const Eigen::VectorXd& dq0, double t_end,
               const std::function<void(const DartSample&)>& each = {}) {
    const double h = plant_.options().time_step;
    const int sub = int(std::lround(control_dt / h));
    if (sub < 1 || std::abs(sub * h - control_dt) > 1e-9 * control_dt)
      throw InputError("DartWalker: control_dt must be a multiple of DartOptions::time_step");
    if (push.time >= 0) checkPush(plant_, push);
    loop_.dt = control_dt;
    loop_.told = told;
    plant_.setState(q0, dq0);
    const double t0 = plant_.time();
    steps_.assign(1, DartStep{});
    slide_ = 0;
    const int nq = c_.model->nq;
    Eigen::VectorXd x(2 * nq), q, dq;  // q, dq: the true state
    DartSample smp;
    bool pushed = false;
    std::string why;
    while (plant_.time() - t0 < t_end - 1e-12) {
      const double t = plant_.time() - t0;
      plant_.state(q, dq);
      x << q, dq;  // the true state at the period's start
      if (!x.allFinite()) return end(DartFall::Diverged, t, "");
      const int parity = plant_.parity();  // the controller's frame at the period's start
      if (before_tick) before_tick(phaseOf(q), loop_.data());
      loop_.tick(t, x);  // on a fault the last valid command
      plant_.setFriction(loop_.truth().friction);
      plant_.setInput(loop_.input());
      if (!pushed && push.time >= 0 && t + 1e-12 >= push.time) {
        deliverPush(plant_, push);
        pushed = true;
      }
      smp.saturated = loop_.saturated() > 0;
      smp.force.setZero();
      smp.lifted = false;
      int taken = 0;  // DART steps of this period (fewer when a touchdown ends it)
      while (taken < sub) {
        plant_.step();
        ++taken;
        const DartContact& sc = plant_.stanceContact();
        DartStep& step = steps_.back();
        smp.force += sc.force;
        if (sc.touching) {
          step.slide += sc.slipSpeed() * h;
          slide_ += sc.slipSpeed() * h;
          step.max_slip_speed = std::max(step.max_slip_speed, sc.slipSpeed());
          if (sc.normal() > 0) step.max_ratio = std::max(step.max_ratio, sc.ratio());
        } else if (stanceFootClearance(plant_) > lift_height) {
          ++step.lifted_steps;
          smp.lifted = true;
        }
        if (hasFallen(plant_, why)) return end(DartFall::Body, plant_.time() - t0, why);
        if (step.slide > fall_slide) return end(DartFall::Slide, plant_.time() - t0, "");
        if (plant_.swingContact().touching && phase() > arm_phase) {
          touchdown(plant_.time() - t0);
          steps_.back().landing_ratio = landingRatio(plant_, *c_.model, landing_, x.head(nq), x.tail(nq));
          break;  // the next tick at once: the held input was computed for the old stance leg
        }
      }
      smp.force /= taken;
      v_.head(2 * nq + c_.model->nu()) << x, loop_.demand();
      frameForce(plant_, parity, smp.force, v_.tail(c_.model->nc()));
      c_.governor.constraints.evaluate(v_, loop_.truth(), values_, nullptr);
      smp.cmin = values_.minCoeff();
      if (each) {
        plant_.state(smp.q, smp.dq);
        smp.t = plant_.time() - t0;
        smp.s = phaseOf(smp.q);
        smp.mu = loop_.truth().friction;
        smp.sigma = loop_.data().primer.sigma;
        smp.u = loop_.input();
        smp.u_demand = loop_.demand();
        smp.ratio = DartContact{true, smp.force, Eigen::Vector3d::Zero()}.ratio();
        smp.slip_speed = plant_.stanceContact().slipSpeed();
        smp.slip = slide_;
        smp.stance_leg = plant_.stanceLeg();
        each(smp);
      }
    }
    if (loop_.faulting())
      return end(DartFall::Fault, loop_.faults().since,
                 std::string("control tick: ") + toString(loop_.faults().status) + " until the end");
    return end(DartFall::None, plant_.time() - t0, "");
  }

  const std::vector<DartStep>& steps() const { return steps_; }
  /// Touchdowns (the number of steps walked).
  int touchdowns() const { return int(steps_.size()) - 1; }
  /// m, the stance foot's total slide over the run.
  double slide() const { return slide_; }
  DartFall fall() const { return fall_; }
  double fallTime() const { return fall_time_; }
  const std::string& message() const { return message_; }
  const PrimedControllerData& data() const { return loop_.data(); }
  const PrimedController& controller() const { return c_; }
  /// The controller's fault ticks over the walk (the plant applied the last valid command).
  long faultTicks() const { return loop_.faults().ticks; }

 private:
  double phaseOf(const Eigen::VectorXd& q) const { return (c_.vc.phase.dot(q) - c_.vc.theta_plus) / c_.vc.phaseSpan(); }
  double phase() const {
    plant_.state(q_, dq_);
    return phaseOf(q_);
  }
  void touchdown(double t) {
    plant_.swapLegs();
    loop_.restart();
    steps_.back().t_end = t;
    steps_.push_back(DartStep{});
    steps_.back().t_start = t;
    if (transition > 0) {
      plant_.state(q_, dq_);
      beginTransition(c_.vc, loop_.data().ctrl, q_, dq_, loop_.data().primer.sigma, transition);
    }
  }
  DartFall end(DartFall f, double t, const std::string& why) {
    fall_ = f;
    steps_.back().t_end = t;
    if (f != DartFall::None) {
      fall_time_ = t;
      message_ = std::string(toString(f)) + (why.empty() ? "" : ": " + why);
    }
    return f;
  }

  const PrimedController& c_;
  Plant& plant_;
  ControlLoop loop_;
  Data<double> landing_;  ///< the landing's rigid impact (DartStep::landing_ratio)
  Eigen::VectorXd v_, values_;
  mutable Eigen::VectorXd q_, dq_;
  std::vector<DartStep> steps_;
  double slide_ = 0;
  DartFall fall_ = DartFall::None;
  double fall_time_ = std::numeric_limits<double>::quiet_NaN();
  std::string message_ = "ok";
};

/// A scenario's walk in DART (dart/five_link_scenario.hpp, dart/vlip_scenario.hpp).
struct DartWalkResult {
  std::vector<DartSample> samples;
  std::vector<DartStep> steps;
  scenario::ViolationStats stats;  ///< true constraints per control period (DART's contact force)
  DartFall fall = DartFall::None;
  double fall_time = 0;
  double slide = 0;  ///< m, the stance foot's total slide
  int touchdowns = 0;
  std::string message;
};

/// The walker set from a scenario's Config (its control period, transition, sensor, fault and
/// push) walking from x0 = (q0, q̇0) for cfg.t_end; the samples are kept if keep_samples.
template <class Plant, class Config>
DartWalkResult walkScenario(DartWalker<Plant>& walker, const Config& cfg, const Eigen::VectorXd& x0, bool keep_samples) {
  walker.control_dt = cfg.control_dt;
  walker.transition = cfg.transition;
  walker.setSensor(cfg.plant.sensor);
  walker.setFault(cfg.plant.fault);
  walker.push = cfg.plant.push;
  const Model& m = *walker.controller().model;
  DartWalkResult r;
  r.fall = walker.run(x0.head(m.nq), x0.tail(m.nq), cfg.t_end, [&](const DartSample& s) {
    r.stats.add(s.t, s.cmin, cfg.control_dt, s.saturated);
    r.stats.input(s.u, int(m.actuators.size()));
    if (keep_samples) r.samples.push_back(s);
  });
  r.stats.finish();
  r.stats.held_ticks = walker.data().held_ticks;
  r.stats.fault_ticks = walker.faultTicks();
  r.fall_time = walker.fallTime();
  r.steps = walker.steps();
  r.slide = walker.slide();
  r.touchdowns = walker.touchdowns();
  r.message = walker.message();
  return r;
}

}  // namespace primer
