#pragma once
// The paper's simulation scenario (Section 5), shared by the vlip_primer example and its test:
// the 3D VLIP with thrusters walks a LIP target gait designed for good ground (μ = 0.7); at
// t = 0.6 s, in mid-stance, the ground under the foot turns to a low-friction patch (μ = 0.2).
// The target passes the foot closer than the 5° pendulum-angle bound at every mid-stance and
// leans past atan μ at the end of each step on the patch, so unprimed it violates the pendulum
// bound and then slips (a fall: the walker stops); primed, the governor deforms it. Inputs are
// saturated at the URDF limits (400 N leg, 40 N thrusters) and counted as constraints, and the
// friction cone is the circular one. Why the gait walks at 0.7 m/s and the thruster window is off
// here: docs/primer.md, "The VLIP under real limits".
#include <functional>
#include <string>
#include <vector>

#include "primer/hzd/vlip_gait.hpp"
#include "primer/model/robots.hpp"
#include "primer/integrate/hybrid_simulator.hpp"
#include "primer/sim/plant.hpp"
#include "primer/sim/vlip_walker.hpp"
#include "primer/sim/scenario_stats.hpp"

namespace primer::vlip_scenario {

struct Config {
  double t_end = 3.0;          ///< s
  double patch_start = 0.6;    ///< s, when the low-friction patch begins (mid-stance of step 2)
  double patch_end = 1e9;      ///< s, when it ends
  double mu_good = 0.7, mu_patch = 0.2;
  double min_pendulum_deg = 5.0, min_normal_force = 20.0;
  double wn = 40.0;            ///< output PD bandwidth, rad/s (Kp = wn², Kd = 2 wn)
  double control_dt = 1e-3;    ///< 1 kHz control, RK4 at the same step
  double transition = 0.2;     ///< post-touchdown transition length in s (0: none)
  bool window = false;         ///< thruster window (off: docs/primer.md, "The VLIP under real limits")
  primer::VlipGaitSpec gait = targetGait();  ///< LIP target: z = 0.8 m, w = 0.06 m, 0.7 m/s, 0.4 s steps
  primer::PrimerParams params = defaultParams();

  static primer::VlipGaitSpec targetGait() {
    primer::VlipGaitSpec g;
    g.speed = 0.7;  // the deformations the bounds need fit in 40 N of pitch thrust (docs/primer.md)
    return g;
  }
  /// The parameter rule's values for the target gait (governor/parameter_rule.hpp): 0.3 of the
  /// 0.4 s step, 10 points, 4 table nodes per Bezier degree (tabulated zero dynamics,
  /// docs/primer.md).
  static primer::PrimerParams defaultParams() {
    primer::PrimerParams p;
    p.horizon = 0.12;
    p.horizon_points = 10;
    p.impact_velocity_ratio = 1.0;  // the mirrored touchdown keeps φ̇
    p.table_nodes = 64;
    return p;
  }
  double friction(double t) const { return t >= patch_start && t < patch_end ? mu_patch : mu_good; }
  /// Optional change of the pendulum-angle bound over time (degrees), e.g. a stricter requirement
  /// for a while; empty: constant min_pendulum_deg.
  std::function<double(double)> pendulum_bound_deg;
  /// How the plant differs from the controller (inertial error, sensor, a push; sim/plant.hpp).
  primer::PlantConfig plant;
  /// Optional: the μ the governor is told at time t (an estimate, the nominal value); empty: the
  /// true μ at once (`friction(t)`).
  std::function<double(double)> mu_told;
  /// Optional: another governor in place of the primer (PrimedController::governor_override),
  /// e.g. the benchmarks' comparators; it runs when `primed` is true. Empty: the primer.
  primer::PrimedController::GovernorOverride governor_override;
};

/// One logged control tick.
struct Sample {
  double t;
  Eigen::VectorXd q, dq, sigma, u, u_demand, F, c;
  Eigen::Vector3d mass_world, foot_world;  ///< the mass and the stance foot in the world
  double parity;                           ///< VlipWalker::parity(): the stance frame's y mirrored when −1
  double mu, theta_target, L_target;  ///< undeformed reference r(φ)
  bool recovering;
  primer::PrimerReport report;  ///< the governor's tick
};

struct Summary : scenario::ViolationStats {
  int steps = 0;
  primer::Status status = primer::Status::Ok;
  std::string message;
};

struct Result {
  Summary summary;
  std::vector<Sample> samples;
  std::vector<std::string> constraint_names;
};

/// The constraint stack of the paper, pendulum angle ≥ 5°, friction, F_n ≥ 20 N, with the friction
/// cone the physics imposes (circular; the paper writes it per axis, a pyramid up to √2 looser)
/// and the inputs the robot has: the leg force and both thrusters within their URDF limits.
inline primer::ConstraintStack paperConstraints(const primer::Model& m, const Config& cfg) {
  primer::ConstraintStack cs(m);
  cs.minCoordinate("pendulum", cfg.min_pendulum_deg * M_PI / 180, "pendulum angle")
      .frictionCone(cfg.mu_good)
      .minNormalForce(cfg.min_normal_force)
      .actuatorLimits()
      .thrustLimits();
  return cs;
}

/// The scenario's controller for model m (which must outlive it) and its target gait: output PD
/// gains from cfg.wn, the leg force driving L and the pitch thruster driving θ, the paper's
/// constraint stack, the yaw thruster in the window, cfg.governor_override (if any).
inline primer::PrimedController makeController(const primer::Model& m, const primer::VlipGait& gait,
                                               const Config& cfg, bool primed) {
  ControllerGains g;
  g.Kp = cfg.wn * cfg.wn * Eigen::MatrixXd::Identity(2, 2);
  g.Kd = 2 * cfg.wn * Eigen::MatrixXd::Identity(2, 2);
  g.control_inputs = {0, 1};  // leg force drives L, the pitch thruster drives θ
  PrimedController c{&m, gait.vc, g, PrimerGovernor(paperConstraints(m, cfg), g, cfg.params), ThrusterWindow{}, primed, cfg.window};
  c.window.thrusters = {2};  // the yaw thruster restores the orbit's φ̇ in the window
  c.window.orbit = OrbitTable::build(m, gait.vc, g, gait.dtheta_plus, Eigen::VectorXd::Zero(m.nu()));
  c.governor_override = cfg.governor_override;
  return c;
}

inline Result run(bool primed, const Config& cfg = {}, bool keep_samples = true) {
  const Model m = vlip();
  const VlipGait gait = designVlipGait(m, cfg.gait);
  PrimedController c = makeController(m, gait, cfg, primed);
  const int pendulum = c.governor.constraints.index("pendulum angle");
  auto world = [&](std::function<double(double)> mu) {
    return [&, mu](double t, ConstraintValues& v) {
      v.friction = mu(t);
      if (cfg.pendulum_bound_deg) v.offset(pendulum) = -cfg.pendulum_bound_deg(t) * M_PI / 180;
    };
  };
  Model plant = m;
  perturbInertia(plant, cfg.plant.inertia_error, cfg.plant.inertia_seed);
  VlipWalker walker(c, world([&](double t) { return cfg.friction(t); }), &plant);
  if (cfg.mu_told) walker.setToldWorld(world(cfg.mu_told));
  walker.setControlPeriod(cfg.control_dt);
  walker.setSensor(cfg.plant.sensor);
  walker.setFault(cfg.plant.fault);
  walker.setTransition(cfg.transition);

  HzdData ws(m, 2);
  manifoldState(m, gait.vc, ws, gait.vc.theta_plus, gait.dtheta_plus, Eigen::VectorXd::Zero(2));
  Eigen::VectorXd x0(2 * m.nq);
  x0 << ws.zd.q, ws.zd.dq;
  walker.control(0.0, x0);

  Result res;
  for (int i = 0; i < walker.constraintStack().size(); ++i) res.constraint_names.push_back(walker.constraintStack()[i].name);
  Summary& sum = res.summary;
  Eigen::VectorXd r(2), dr(2), ddr(2);
  scenario::RecordedWalker<VlipWalker> sys{walker, [&](double t, const Eigen::VectorXd& x) {
    sum.add(t, walker.constraintValues().minCoeff(), cfg.control_dt, walker.saturated() > 0);
    sum.input(walker.input(), int(m.actuators.size()));
    if (!keep_samples) return;
    const double s = (x(m.qn) - gait.vc.theta_plus) / gait.vc.phaseSpan();
    bezier(gait.vc.bezier_coeffs, s, r, dr, ddr);
    const Eigen::VectorXd& v = walker.constraintArgument();
    res.samples.push_back({t, x.head(m.nq), x.tail(m.nq), walker.data().primer.sigma, walker.input(),
                           walker.demand(), v.tail(m.nc()), walker.constraintValues(), walker.massWorld(x), walker.footWorld(),
                           walker.parity(), cfg.friction(t), r(0),
                           r(1), walker.data().primer.report.recovering, walker.data().primer.report});
  }, {}, {}};
  const SimResult sr = scenario::simulateScenario(sys, x0, cfg, plant);
  scenario::finishSummary(sum, sr, walker);
  sum.steps = walker.steps();
  return res;
}

}  // namespace primer::vlip_scenario
