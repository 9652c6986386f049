#pragma once
// The five-link primer scenario, shared by the five_link_primer example and its test
// (tests/test_five_link_primer.cpp). The RABBIT-like five-link biped (32 kg) with a reversible
// 120 N torso thruster walks its shipped HZD gait (models/five_link_gait.txt, designed for good
// ground: |F_t|/F_n <= 0.5) and at t = 1 s reaches a low-friction patch, μ 0.7 -> 0.3. Walker:
// sim/biped_walker.hpp (1 kHz zero-order-hold control, RK4 at the same step, rigid impacts, inputs
// saturated at the URDF limits, a lift-off or slip ends the walk). Unprimed: the same controller
// with primer_enabled = false and no contact relief.
//
// Constraints, true values on the actual state and GRF, the inputs as the controller demands them
// (the governor uses the same stack on its steady-state predictions):
//   friction cone |F_x| <= μ(t) F_n (both faces);
//   F_n >= 136 N: the paper's 20 N for the 4.7 kg VLIP scaled to the 32 kg robot (0.43 m g);
//   |u| <= 150 N m per joint (the URDF efforts) and |T| <= 120 N (the URDF thrust);
//   knee flexion <= 0.95 rad on both knees: a state constraint, the five-link counterpart of the
//   paper's "pendulum angle >= 5°" (the target's swing knee peaks at 1.03 rad mid-swing).
// Why the knee bound: the target exceeds μ = 0.3 only in the last ~5 % of each step, too little for
// a scenario the target visibly fails. And why the contact relief: deformations σ of this gait
// cannot bring the steady-state |F_x|/F_n at the end of the step below ~0.33 (~0.2 only by moving
// the impact much earlier), so the governor alone slips at the first impact on the patch; the
// torso thruster supplies the tangential force the ground cannot (filters/contact_relief.hpp).
// Post-impact transition: 0.35 in s (0.2 leaves large post-impact GRF spikes on this robot).
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "primer/control/controller_builder.hpp"
#include "primer/hzd/gait.hpp"
#include "primer/model/robots.hpp"
#include "primer/sim/biped_walker.hpp"
#include "primer/sim/plant.hpp"
#include "primer/integrate/hybrid_simulator.hpp"
#include "primer/sim/scenario_stats.hpp"

namespace primer::five_link_scenario {

struct Config {
  double t_end = 6.0;          ///< s
  double patch_start = 1.0;    ///< s, when the low-friction patch begins
  double patch_end = 1e9;      ///< s, when it ends (good ground again)
  double mu_good = 0.7, mu_patch = 0.3;
  double torque_limit = 150.0;     ///< N m, |u| bound of every joint (the URDF effort is 150)
  double min_normal_force = 136.0;  ///< N: the VLIP's 20 N for 4.7 kg scaled to 32 kg
  double max_knee = 0.95;      ///< rad, knee flexion bound of both knees (a state constraint)
  double wn = 35.0;            ///< output PD bandwidth, rad/s (Kp = wn², Kd = 2 wn)
  double control_dt = 1e-3;    ///< 1 kHz control, RK4 at the same step
  double transition = 0.35;    ///< post-impact transition length (phase s)
  bool primer = true;          ///< run the governor (false: the target gait, unprimed)
  bool window = false;         ///< thruster window (off, as every robot's default: docs/dart.md, "Ablation")
  bool relief = true;          ///< primed: the torso thruster relieves the contact (contact_relief.hpp)
  bool impact_friction = true; ///< primed: the touchdown impulse in the cone (governor/impact_friction.hpp)
  bool touchdown_bound = true; ///< primed: σ does not delay the touchdown (governor/touchdown_bound.hpp)
  bool step_bounds = true;     ///< primed: the knee bounds over the whole step (governor/step_bounds.hpp)
  double dtheta0_scale = 1.0;  ///< initial θ̇ as a multiple of the fixed point's θ̇⁺
  /// Optional: a kick, the velocity of one coordinate jumping by kick_velocity at kick_time (an
  /// impulse on that coordinate alone; the stance foot stays pinned); kick_time < 0: none.
  double kick_time = -1;
  std::string kick_coordinate = "right_knee";  ///< the swing knee (coordinates are relabelled at impact)
  double kick_velocity = 0;                    ///< rad/s
  /// How the plant differs from the controller (inertial error, sensor, a push; sim/plant.hpp).
  primer::PlantConfig plant;
  /// Optional: the μ the governor is told at time t (an estimate, the nominal value); empty: the
  /// true μ at once (`friction(t)`).
  std::function<double(double)> mu_told;
  primer::PrimerParams params = defaultParams();
  /// Optional: a fixed deformation σ(s) imposed every step instead of the governor's (used by
  /// the hybrid-invariance test; the governor is then off).
  std::function<void(double s, Eigen::VectorXd& sigma)> forced_sigma;
  /// Optional: another governor in place of the primer (PrimedController::governor_override),
  /// e.g. the benchmarks' comparators; it runs when `primer` is true. Empty: the primer.
  primer::PrimedController::GovernorOverride governor_override;

  /// 10 points and 40 table nodes as the parameter rule's (governor/parameter_rule.hpp); the
  /// horizon is hand-set, not the rule's (docs/primer.md, "The parameter rule", says why). The
  /// impact velocity ratio is set from the gait's zero dynamics by buildController.
  static primer::PrimerParams defaultParams() {
    primer::PrimerParams p;
    p.horizon = 0.12;
    p.horizon_points = 10;
    p.table_nodes = 40;
    return p;
  }
  double friction(double t) const { return t >= patch_start && t < patch_end ? mu_patch : mu_good; }
};

/// One logged control tick.
struct Sample {
  double t, s;
  Eigen::VectorXd q, dq, sigma, u, u_demand, F, c, r;  ///< u applied, u_demand the controller's; r: r(s)
  double mu;
  bool recovering;
};

struct Summary : scenario::ViolationStats {
  int steps = 0;
  long positive_normal = 0;      ///< samples with F_n > 0
  double max_abs_sigma = 0;
  double min_clearance = 1e9;    ///< m, lowest swing-foot height over mid-swing (0.2 <= s <= 0.8)
  primer::Status status = primer::Status::Ok;
  std::string message;
  double t_final = 0;
};

struct Result {
  Summary summary;
  std::vector<Sample> samples;
  std::vector<primer::StepRecord> steps;
  std::vector<std::string> constraint_names, coordinate_names, input_names, output_names;
};

/// The controller's options: friction cone (μ set at run time), F_n ≥ f_min, |u_joint| ≤ limit,
/// thrust limits, the knee bounds; output gains from cfg.wn; the torso thruster in the window and,
/// primed, relieving the contact. The governor is on when cfg.primer and no forced σ.
inline primer::ControllerOptions controllerOptions(const primer::Model& m, const Config& cfg) {
  primer::ControllerOptions o;
  o.mu = cfg.mu_good;
  o.min_normal_force = cfg.min_normal_force;
  o.torque_fraction = cfg.torque_limit / m.actuators.front().effort_limit;
  if (cfg.max_knee < 1e8)
    o.max_coordinates = {{"left_knee", cfg.max_knee, "left_knee flexion"}, {"right_knee", cfg.max_knee, "right_knee flexion"}};
  o.wn = cfg.wn;
  o.primer = cfg.primer && !cfg.forced_sigma;
  o.params = cfg.params;
  o.window = cfg.window;
  o.impact_friction = cfg.impact_friction;
  o.touchdown_bound = cfg.touchdown_bound;
  o.step_bounds = cfg.step_bounds;
  if (cfg.relief) o.relief_thrusters = {m.thrusters.front().name};
  return o;
}

/// The scenario's constraint stack (controllerOptions' constraints).
inline primer::ConstraintStack constraints(const primer::Model& m, const Config& cfg) {
  return primer::controllerConstraints(m, controllerOptions(m, cfg));
}

/// The smallest value from time t on of the constraints whose name contains `part` (e.g. "knee").
inline double smallestConstraint(const Result& r, const std::string& part, double t) {
  double c = 1e9;
  for (const auto& s : r.samples)
    if (s.t >= t)
      for (std::size_t i = 0; i < r.constraint_names.size(); ++i)
        if (r.constraint_names[i].find(part) != std::string::npos) c = std::min(c, s.c(Eigen::Index(i)));
  return c;
}

/// The scenario's controller for model m (which must outlive it) and its gait (buildController
/// with controllerOptions), with cfg.governor_override (if any).
inline primer::PrimedController makeController(const primer::Model& m, const primer::Gait& gait, const Config& cfg) {
  PrimedController c = buildController(m, gait, controllerOptions(m, cfg));
  c.governor_override = cfg.governor_override;
  return c;
}

inline Result run(const Config& cfg = {}, bool keep_samples = true) {
  const Model m = fiveLinkBiped();
  const Gait gait = loadGait(modelPath("five_link_gait.txt"), m);
  const int n = gait.vc.size();
  PrimedController c = makeController(m, gait, cfg);
  Model plant = m;
  perturbInertia(plant, cfg.plant.inertia_error, cfg.plant.inertia_seed);
  BipedWalker walker(c, gait.relabeling, BipedWalker::friction([&](double t) { return cfg.friction(t); }), &plant);
  if (cfg.mu_told) walker.setToldWorld(BipedWalker::friction(cfg.mu_told));
  walker.setControlPeriod(cfg.control_dt);
  walker.setSensor(cfg.plant.sensor);
  walker.setFault(cfg.plant.fault);
  walker.setTransition(cfg.transition);

  Eigen::VectorXd x0 = stateOnManifold(m, gait.vc, gait.vc.theta_plus, cfg.dtheta0_scale * gait.dtheta_plus);
  Result res;
  for (int i = 0; i < walker.constraintStack().size(); ++i) res.constraint_names.push_back(walker.constraintStack()[i].name);
  res.coordinate_names = m.coordinate_names;
  for (const auto& a : m.actuators) res.input_names.push_back(a.name);
  for (const auto& t : m.thrusters) res.input_names.push_back(t.name);
  for (int k : gait.vc.outputs) res.output_names.push_back(m.coordinate_names[k]);
  Summary& sum = res.summary;
  Eigen::VectorXd r(n), dr(n), ddr(n);
  Data<double> dk(m);
  scenario::RecordedWalker<BipedWalker> sys{walker, [&](double t, const Eigen::VectorXd& x) {
    const Eigen::VectorXd& cv = walker.constraintValues();
    sum.add(t, cv.minCoeff(), cfg.control_dt, walker.saturated() > 0);
    sum.input(walker.input(), int(m.actuators.size()));
    if (walker.grf()(m.nc() - 1) > 0) ++sum.positive_normal;
    sum.max_abs_sigma = std::max(sum.max_abs_sigma, walker.data().primer.sigma.cwiseAbs().maxCoeff());
    const double s = (gait.vc.phase.dot(x.head(m.nq)) - gait.vc.theta_plus) / gait.vc.phaseSpan();
    if (s >= 0.2 && s <= 0.8) {
      forwardKinematics(m, dk, x.head(m.nq));
      sum.min_clearance = std::min(sum.min_clearance, pointPosition(dk, gait.relabeling.swing).z());
    }
    if (!keep_samples) return;
    bezier(gait.vc.bezier_coeffs, s, r, dr, ddr);
    res.samples.push_back({t, s, x.head(m.nq), x.tail(m.nq), walker.data().primer.sigma, walker.input(),
                           walker.demand(), walker.grf(), cv, r, cfg.friction(t), walker.data().primer.report.recovering});
  }, {}, {}};
  if (cfg.forced_sigma) {  // an imposed deformation (governor off): σ(s) before each control update
    sys.before_control = [&](double, const Eigen::VectorXd& x) {
      cfg.forced_sigma((gait.vc.phase.dot(x.head(m.nq)) - gait.vc.theta_plus) / gait.vc.phaseSpan(),
                       walker.data().primer.sigma);
    };
    sys.before_reset = [&] { cfg.forced_sigma(0.0, walker.data().primer.sigma); };  // the new step's σ(0)
  }
  std::vector<scenario::StateEvent> events;
  if (cfg.kick_time >= 0)
    events.push_back({cfg.kick_time, [&](Eigen::VectorXd& x) { x(m.nq + m.coordinate(cfg.kick_coordinate)) += cfg.kick_velocity; }});
  const SimResult sr = scenario::simulateScenario(sys, x0, cfg, plant, std::move(events));
  scenario::finishSummary(sum, sr, walker);
  sum.t_final = sr.t;
  sum.steps = int(walker.steps().size());
  res.steps = walker.steps();
  return res;
}

}  // namespace primer::five_link_scenario
