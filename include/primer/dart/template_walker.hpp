#pragma once
// A spatial biped walking through its template in DART (dart/spatial_plant.hpp): the counterpart
// of the pinned-foot walker (sim/template_walker.hpp) with real contact. Each control period the
// controller (control/template_controller.hpp) measures DART's state in its stance coordinates and
// computes the input, which DART applies for the period's steps. A touchdown is DART's: the swing
// foot's first contact past mid-step (the template's phase > arm_phase) moves the stance to that
// foot and begins the next step (its transition from the state DART's impact left); the next tick
// runs at once. Nothing pins the stance foot: the walker measures how far it slides, |F_t|/F_n of
// DART's contact force against μ, and the falls: a body other than a foot on the ground, a stance
// foot sliding more than fall_slide in one step, a state that is not finite, and a controller that
// gives up (a fault is a fall, with its Status and time). The controller's model may have other
// inertias than DART's robot, and it may see DART's state through a noisy, late sensor.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "primer/control/template_controller.hpp"
#include "primer/dart/spatial_plant.hpp"
#include "primer/dart/walker.hpp"

namespace primer {

struct DartTemplateWalkConfig {
  double t_end = 6;
  double control_dt = 1e-3;  ///< s, a multiple of DART's step
  double mu = 0.7;           ///< the ground's friction coefficient
  /// A low-friction patch: μ is patch_mu from patch_start to patch_end (s; none by default).
  double patch_mu = 0.3, patch_start = HUGE_VAL, patch_end = HUGE_VAL;
  double friction(double t) const { return t >= patch_start && t < patch_end ? patch_mu : mu; }
  TemplateControlOptions control;
  /// What the controller does not know: its model's inertias perturbed (perturbInertia, sim/plant.hpp;
  /// DART's robot is the URDF's) and its measurement of DART's state (noise, delay).
  double inertia_error = 0;
  std::uint64_t inertia_seed = 1;
  SensorSpec sensor;
  double arm_phase = 0.5;    ///< a swing foot's contact counts as its touchdown past this phase
  double fall_slide = 0.05;  ///< m: a stance foot sliding this far within one step is a fall
};

struct DartTemplateWalkResult {
  int steps = 0;
  double t = 0;                   ///< where the walk ended
  DartFall fall = DartFall::None;
  Status fault = Status::Ok;      ///< the controller's Status when fall is Fault
  bool fell() const { return fall != DartFall::None; }
  double max_output_error = 0;    ///< max |y| over the walk
  double max_friction_ratio = 0;  ///< max |F_t|/F_n of DART's stance force while F_n > 0
  double slide = 0;               ///< m, the stance feet's horizontal path length over the walk
  double max_step_slide = 0;      ///< m, the largest of one step
  double max_rod_error = 0;       ///< m, the rods' largest length error against the loops' distances
  double saturated_fraction = 0;  ///< share of control periods with an input at its limit
  std::vector<double> step_times; ///< the touchdowns' times
};

/// One control period of a walk in DART, at its end.
struct DartTemplateSample {
  double t = 0, mu = 0, phase = 0;  ///< the template's phase at the period's tick
  int stance_leg = 0;               ///< DART's foot link 0 (the model's contact link) or 1
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< DART's stance contact force, world, N
  double ratio = 0;                 ///< its |F_t|/F_n (+inf without normal force)
  double slide = 0;                 ///< m, the stance feet's path since the walk began
  double output_error = 0;          ///< max |y| at the tick
  Eigen::VectorXd u;                ///< the input applied (saturated), the controller's frame
  Eigen::VectorXd q;                ///< DART's state measured in the controller's stance coordinates
  int parity = 1;                   ///< of the controller's frame (−1: the world mirrored y -> −y)
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();  ///< the stance foot's contact point, world
};

/// Walks `plant` from the controller's (q0, q̇0) (a step's start in the plant's present frame, the
/// loops closed) until cfg.t_end or a fall; `each` sees every control period.
inline DartTemplateWalkResult walkTemplateDart(DartSpatialPlant& plant, const TemplateEmbedding& e,
                                               const TemplateGait& g, const Relabeling& rl,
                                               const DartTemplateWalkConfig& cfg, const Eigen::VectorXd& q0,
                                               const Eigen::VectorXd& qd0,
                                               const std::function<void(const DartTemplateSample&)>& each = {}) {
  const Model& m = plant.model();
  const double h = plant.options().time_step;
  const int sub = int(std::lround(cfg.control_dt / h));
  if (sub < 1 || std::abs(sub * h - cfg.control_dt) > 1e-9 * cfg.control_dt)
    throw InputError("walkTemplateDart: control_dt " + std::to_string(cfg.control_dt) +
                     " s is not a multiple of DART's step " + std::to_string(h) + " s");
  Model believed = m;
  if (cfg.inertia_error > 0) perturbInertia(believed, cfg.inertia_error, cfg.inertia_seed);
  TemplateController c(believed, e, g, rl, cfg.control);
  Sensor sensor(m.nq, cfg.sensor, cfg.control_dt);
  DartTemplateWalkResult res;
  plant.setFriction(cfg.friction(0));
  plant.setState(q0, qd0);
  Eigen::VectorXd q(m.nq), qd(m.nq), x(2 * m.nq);
  plant.measure(q, qd);
  const double t0 = plant.time();
  const auto end = [&](DartFall f, Status st = Status::Ok) {
    res.fall = f;
    res.fault = st;
    res.t = plant.time() - t0;
    return res;
  };
  Status st = c.beginStep(q, qd);
  if (st != Status::Ok) return end(DartFall::Fault, st);
  Eigen::Vector3d foot = plant.footPoint();
  double step_slide = 0;
  int ticks = 0, saturated = 0;
  while (plant.time() - t0 < cfg.t_end - 1e-9) {
    plant.setFriction(cfg.friction(plant.time() - t0));
    plant.measure(q, qd);
    if (!q.allFinite() || !qd.allFinite()) return end(DartFall::Diverged);
    x << q, qd;
    const Eigen::VectorXd& seen = cfg.sensor.exact() ? x : sensor.measure(x);
    if ((st = c.tick(seen.head(m.nq), seen.tail(m.nq))) != Status::Ok) return end(DartFall::Fault, st);
    res.max_output_error = std::max(res.max_output_error, c.outputError());
    saturated += c.saturated();
    res.saturated_fraction = double(saturated) / ++ticks;
    plant.setInput(c.input());
    const double phase = c.phase();
    const auto sample = [&] {
      if (!each) return;
      DartTemplateSample smp;
      smp.t = plant.time() - t0;
      smp.mu = plant.friction();
      smp.phase = phase;
      smp.stance_leg = plant.parity() > 0 ? 0 : 1;
      const DartContact k = plant.contact(true);
      smp.force = k.force;
      smp.ratio = k.ratio();
      smp.slide = res.slide;
      smp.output_error = c.outputError();
      smp.u = c.input();
      Eigen::VectorXd dq;
      plant.measure(smp.q, dq);
      smp.parity = plant.parity();
      smp.foot = plant.footPoint();
      each(smp);
    };
    for (int k = 0; k < sub; ++k) {
      plant.step();
      if (!plant.skeleton()->getPositions().allFinite() || !plant.skeleton()->getVelocities().allFinite())
        return end(DartFall::Diverged);
      if (plant.bodyOnGround()) return end(DartFall::Body);
      const DartContact stance = plant.contact(true);
      if (stance.touching && stance.normal() > 0)
        res.max_friction_ratio = std::max(res.max_friction_ratio, stance.ratio());
      const Eigen::Vector3d now = plant.footPoint();
      step_slide += (now - foot).head<2>().norm();
      res.slide += (now - foot).head<2>().norm();
      foot = now;
      res.max_step_slide = std::max(res.max_step_slide, step_slide);
      res.max_rod_error = std::max(res.max_rod_error, plant.rodError());
      if (step_slide > cfg.fall_slide) return end(DartFall::Slide);
      if (plant.contact(false).touching && c.phase() > cfg.arm_phase) {
        sample();
        plant.switchStance();
        ++res.steps;
        res.step_times.push_back(plant.time() - t0);
        plant.measure(q, qd);
        if ((st = c.beginStep(q, qd)) != Status::Ok) return end(DartFall::Fault, st);
        sensor.restart();  // its past states are in the frame before the mirror
        foot = plant.footPoint();
        step_slide = 0;
        break;  // the next tick at once
      }
      if (k + 1 == sub) sample();
    }
  }
  return end(DartFall::None);
}

}  // namespace primer
