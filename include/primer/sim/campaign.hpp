#pragma once
// The robustness campaign's runs (docs/robustness.md): runCase runs one case of a family
// (campaign_family.hpp) with one method on the scenario of its robot (five_link_scenario.hpp,
// vlip_scenario.hpp) and returns what docs/robustness.md tabulates; toJson writes it as the
// campaign's line. The primer's parameters come from the parameter rule (parameter_rule.hpp) for
// every case. A method is a governor (empty factory: the primer) or none (unprimed); an oracle is
// a method run with exact knowledge (μ at once, the plant's parameters, exact state), used only to
// witness that a case can be won.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "primer/compare/scalar_reference_governor.hpp"
#include "primer/governor/parameter_rule.hpp"
#include "primer/sim/campaign_family.hpp"
#include "primer/sim/five_link_scenario.hpp"
#include "primer/sim/vlip_scenario.hpp"

namespace primer::campaign {

/// A governor for a built controller (PrimedController::governor_override; empty: the primer).
using GovernorFactory = std::function<PrimedController::GovernorOverride(const PrimedController&)>;

/// A method of the campaign.
struct Method {
  std::string name;
  bool primed = true;       ///< false: the target gait, unprimed (the factory is not used)
  GovernorFactory factory;  ///< empty: the primer
  bool oracle = false;      ///< exact knowledge: witnesses feasibility, not compared
  bool independent = true;  ///< false: reuses the primer's prediction (reported, not a comparator)
  bool friction_floor = true;  ///< plans with the case's friction floor (false: the optimisers,
                               ///< which the floor makes fall: docs/robustness.md)
  std::vector<std::string> toggled = {};  ///< mechanisms switched from their default (ablatableMechanisms())
  double rule_floor = -1;  ///< ≥ 0: the rule's friction floor measured with this method's mechanisms
                           ///< (an ablated method's), in place of the case's
};

/// The mechanisms beyond the paper's update law, and the paper's thruster window, that the
/// ablation switches one at a time (docs/dart.md, "Ablation"): the output transient in the
/// prediction, the contact relief by thrust, the touchdown's friction, the step's bounds, the
/// touchdown bound, the friction floor and the window.
inline const std::vector<std::string>& ablatableMechanisms() {
  static const std::vector<std::string> names = {"transient",   "relief",          "impact_friction", "step_bounds",
                                                 "touchdown_bound", "floor",        "window"};
  return names;
}

/// Whether mechanism `name` is on by default (the window is not: docs/dart.md, "Ablation").
inline bool onByDefault(const std::string& name) { return name != "window"; }

/// Method m with mechanism `name` switched from its default: off, named "m-name", or on, named
/// "m+name"; InputError naming the mechanisms there are.
inline Method ablated(Method m, const std::string& name) {
  const auto& all = ablatableMechanisms();
  if (std::find(all.begin(), all.end(), name) == all.end()) {
    std::string list;
    for (const auto& a : all) list += (list.empty() ? "" : ", ") + a;
    throw InputError("--ablate: no mechanism '" + name + "' (the mechanisms: " + list + ")");
  }
  m.name += (onByDefault(name) ? "-" : "+") + name;
  m.toggled.push_back(name);
  if (name == "floor") m.friction_floor = false;
  return m;
}

/// The methods that need no optimiser: the target gait unprimed, the primer, the scalar reference
/// governor and the oracle (sim/campaign_methods.hpp adds the NLopt-based filters).
inline std::vector<Method> governorMethods() {
  return {
      {"unprimed", false, {}, false, true},
      {"primed", true, {}, false, true},
      {"rg", true, [](const PrimedController&) { return compare::scalarReferenceGovernor(); }, false, true},
      {"oracle", true, {}, true, true},
  };
}

/// The method called name among `methods`; InputError naming `function` and the methods there are.
inline Method methodNamed(const std::string& name, const std::string& function, const std::vector<Method>& methods) {
  std::string names;
  for (const Method& m : methods) {
    if (m.name == name) return m;
    names += (names.empty() ? "" : ", ") + m.name;
  }
  throw InputError(function + ": no method '" + name + "' (the methods: " + names + ")");
}

/// What one method did on one case.
struct Outcome {
  double violation_fraction = 1, max_violation = 0, saturated_fraction = 0;
  long samples = 0;
  std::string fall = "none";  ///< none, lift-off, slip, transversality, divergence
  double fall_time = -1;
  std::string message;        ///< the run's stop, when it was not the end time
  int steps = 0;
  double tick_median_ns = 0, tick_p99_ns = 0;  ///< the governor's time per tick (0: unprimed)
  double wall_s = 0;
  std::string plant = "pinned";  ///< pinned (sim/) or dart (dart/campaign.hpp)
  std::string settings;          ///< the plant's settings (DART: describe(DartOptions))
  double slide_mm = -1;          ///< the stance foot's total slide (DART only; -1: pinned)
  double torque_mean = 0, thrust_mean = 0;  ///< mean |joint torque| (N m) and |thrust| (N) applied
  long held_ticks = 0;   ///< ticks the governor or the window could not act (Status::Held)
  long fault_ticks = 0;  ///< fault ticks the walk went on through, applying the last command
  /// DART, planar bipeds: the largest rigid-impact |F_t|/F_n of its landings (DartStep::landing_ratio; -1: none)
  double landing_ratio_max = -1;
};

/// The governor of a method wrapped with a timer that records each call (the primer's update
/// when inner is empty, as the control tick runs it).
inline PrimedController::GovernorOverride timedGovernor(PrimedController::GovernorOverride inner,
                                                        std::shared_ptr<std::vector<double>> ns) {
  return [inner, ns](const PrimedController& c, PrimedControllerData& d, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& dq, double dt) {
    const auto t0 = std::chrono::steady_clock::now();
    const Status st = inner ? inner(c, d, q, dq, dt)
                            : primerUpdate(*c.model, c.vc, c.gains, c.governor, d.primer, d.ctrl, d.u_free, dt);
    ns->push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count());
    return st;
  };
}

namespace detail {
/// The centre of mass of the body carrying `link`, in that link's frame.
inline Eigen::Vector3d comInLink(const Model& m, const std::string& link) {
  const Frame& f = m.frame(link);
  return f.in_body.inverse().apply(m.bodies[std::size_t(f.body)].com);
}

inline const char* fallKind(Status s) {
  switch (s) {
    case Status::Ok: return "none";
    case Status::LiftOff: return "lift-off";
    case Status::Slip: return "slip";
    case Status::LostTransversality: return "transversality";
    default: return "divergence";
  }
}

template <class Summary>
Outcome outcomeOf(const Summary& sum, const std::vector<double>& ns, double wall_s) {
  Outcome o;
  o.violation_fraction = sum.violationFraction();
  o.max_violation = sum.max_violation;
  o.saturated_fraction = sum.saturatedFraction();
  o.torque_mean = sum.meanTorque();
  o.thrust_mean = sum.meanThrust();
  o.samples = sum.samples;
  o.held_ticks = sum.held_ticks;
  o.fault_ticks = sum.fault_ticks;
  o.fall = sum.gave_up ? "fault" : fallKind(sum.status);
  o.fall_time = sum.status == Status::Ok ? -1 : sum.fall_time;
  if (sum.status != Status::Ok) o.message = sum.message;
  o.steps = sum.steps;
  o.wall_s = wall_s;
  if (!ns.empty()) {
    std::vector<double> v = ns;
    std::sort(v.begin(), v.end());
    o.tick_median_ns = v[v.size() / 2];
    o.tick_p99_ns = v[std::min(v.size() - 1, std::size_t(0.99 * double(v.size())))];
  }
  return o;
}

/// The floor method m plans with on case k (0: none; the oracle is told the ground's μ).
inline double plannedFloor(const Case& k, const Method& m) {
  return m.friction_floor && !m.oracle ? (m.rule_floor >= 0 ? m.rule_floor : k.mu_floor) : 0.0;
}

inline bool isToggled(const Method& m, const char* name) {
  return std::find(m.toggled.begin(), m.toggled.end(), name) != m.toggled.end();
}

/// The switches of the mechanisms method m has toggled, on a scenario's Config (after its params).
template <class Config>
void applyAblation(const Method& method, Config& cfg) {
  if (isToggled(method, "window")) cfg.window = true;
  if (isToggled(method, "transient")) cfg.params.output_transient = false;
  if constexpr (std::is_same_v<Config, five_link_scenario::Config>) {
    if (isToggled(method, "relief")) cfg.relief = false;
    if (isToggled(method, "impact_friction")) cfg.impact_friction = false;
    if (isToggled(method, "step_bounds")) cfg.step_bounds = false;
    if (isToggled(method, "touchdown_bound")) cfg.touchdown_bound = false;
  }
}

/// The scenario Config parts a case sets, the same for both robots.
template <class Config>
void applyCase(const Case& k, const Method& method, const Model& m, Config& cfg) {
  cfg.t_end = k.t_end;
  cfg.mu_good = k.mu_good;
  cfg.mu_patch = k.mu_patch;
  cfg.patch_start = k.patch_start;
  cfg.patch_end = k.patch_end;
  cfg.plant.push = k.push;
  if (k.plant_fault.kind == Fault::Kind::ThrusterDead || k.plant_fault.kind == Fault::Kind::ActuatorHalf ||
      !method.oracle)  // the oracle measures the state exactly: the plant's own faults only
    cfg.plant.fault = k.plantFault(m);
  if (!method.oracle) {
    cfg.plant.inertia_error = k.inertia_error;
    cfg.plant.inertia_seed = k.inertia_seed;
    cfg.plant.sensor = k.sensor;
    Case told = k;
    told.mu_floor = plannedFloor(k, method);
    const bool floored = told.mu_floor > 0;
    if (k.mu_knowledge != MuKnowledge::Exact || k.mu_margin != 0 || floored)
      cfg.mu_told = [told, floored](double t) { return told.toldFriction(t, floored); };
  }
}
}  // namespace detail

/// The five-link scenario's Config for case k and method m (both plants use it); the governor's
/// calls are timed into ns.
inline five_link_scenario::Config fiveLinkConfig(const Case& k, const Method& method,
                                                 const std::shared_ptr<std::vector<double>>& ns) {
  namespace fl = five_link_scenario;
  const Model m = fiveLinkBiped();
  const Gait gait = loadGait(modelPath("five_link_gait.txt"), m);
  fl::Config cfg;
  detail::applyCase(k, method, m, cfg);
  cfg.dtheta0_scale = k.dtheta0_scale;
  cfg.primer = method.primed;
  if (k.push.time >= 0) cfg.plant.push.point = detail::comInLink(m, k.push.link);
  cfg.params = ruleParams(m, gait.vc, fl::makeController(m, gait, cfg).gains, gait.dtheta_plus, cfg.params, k.rule);
  detail::applyAblation(method, cfg);
  if (method.primed) {
    const PrimedController proto = fl::makeController(m, gait, cfg);
    cfg.governor_override = timedGovernor(method.factory ? method.factory(proto) : nullptr, ns);
  }
  return cfg;
}

/// The VLIP scenario's Config for case k and method m (both plants use it); the governor's calls
/// are timed into ns.
inline vlip_scenario::Config vlipConfig(const Case& k, const Method& method,
                                        const std::shared_ptr<std::vector<double>>& ns) {
  namespace vs = vlip_scenario;
  const Model m = vlip();
  vs::Config cfg;
  detail::applyCase(k, method, m, cfg);
  cfg.gait.speed = k.speed;
  cfg.gait.lateral = k.lateral;
  if (k.push.time >= 0) cfg.plant.push.point = detail::comInLink(m, k.push.link);
  const VlipGait gait = designVlipGait(m, cfg.gait);
  cfg.params = ruleParams(m, gait.vc, vs::makeController(m, gait, cfg, true).gains, gait.dtheta_plus, cfg.params, k.rule);
  detail::applyAblation(method, cfg);
  if (method.primed) {
    const PrimedController proto = vs::makeController(m, gait, cfg, true);
    cfg.governor_override = timedGovernor(method.factory ? method.factory(proto) : nullptr, ns);
  }
  return cfg;
}

/// Runs case k with method m. An oracle's controller uses the plant's exact parameters (the
/// perturbation is left out of both, which is the same), the true μ at once and the exact state.
inline Outcome runCase(const Case& k, const Method& method) {
  auto ns = std::make_shared<std::vector<double>>();
  ns->reserve(std::size_t(k.t_end * 1000) + 16);
  const auto t0 = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  if (k.robot == Robot::FiveLink) {
    const five_link_scenario::Result r = five_link_scenario::run(fiveLinkConfig(k, method, ns), false);
    return detail::outcomeOf(r.summary, *ns, wall());
  }
  const vlip_scenario::Result r = vlip_scenario::run(method.primed, vlipConfig(k, method, ns), false);
  return detail::outcomeOf(r.summary, *ns, wall());
}

/// The nominal case of family f on ground of friction mu throughout: the family's length and
/// middle gait, exact plant and state, no push, μ told exactly.
inline Case nominalCase(const Family& f, double mu) {
  Case k;
  k.robot = f.robot;
  k.t_end = f.t_end;
  k.mu_good = f.mu_good;
  k.mu_patch = mu;
  k.patch_start = 0;
  k.patch_end = 1e9;
  k.speed = 0.5 * (f.speed.lo + f.speed.hi);
  k.lateral = 0.5 * (f.lateral.lo + f.lateral.hi);
  k.rule = f.rule;
  return k;
}

/// A plant's run of a case (runCase: the pinned plant; runCaseDart: DART).
using CaseRunner = std::function<Outcome(const Case&, const Method&)>;

/// The least μ on which f.robot's primed walk runs the nominal case (nominalCase) on the plant of
/// `run` without a fall (the pinned plant stops at the first friction demand above μ or normal
/// force below zero, DART when the robot is down or its foot slides off; a state bound the walk
/// breaks says nothing about the ground): bisection on [lo, f.mu_good], `iterations` runs.
inline double walkableFriction(const Family& f, double lo = 0.05, int iterations = 7, CaseRunner run = runCase,
                               const Method& primed = methodNamed("primed", "walkableFriction", governorMethods())) {
  const auto walks = [&](double mu) { return run(nominalCase(f, mu), primed).fall == "none"; };
  double hi = f.mu_good;
  if (!walks(hi)) return hi;
  for (int i = 0; i < iterations; ++i) {
    const double mid = 0.5 * (lo + hi);
    (walks(mid) ? hi : lo) = mid;
  }
  return hi;
}

/// The parameter rule's friction floor for family f (docs/primer.md, "The parameter rule"), on the
/// plant of `run` (the campaign's: DART decides in DART) with the mechanisms of `primed` (an
/// ablated method has its own, docs/dart.md "Ablation"): where the robot walks on the family's
/// lowest patch μ (walkableFriction, returned in *walkable, is at
/// most that), the governor plans for that μ throughout, so that no drop of the ground finds it
/// deformed for more friction than the ground has; where it does not, a floor it cannot walk on
/// would only end its walks sooner, and there is none (0).
inline double ruleFrictionFloor(const Family& f, double* walkable = nullptr, CaseRunner run = runCase,
                                const Method& primed = methodNamed("primed", "ruleFrictionFloor", governorMethods())) {
  const double w = walkableFriction(f, 0.05, 7, std::move(run), primed);
  if (walkable) *walkable = w;
  return w <= f.mu_patch.lo ? f.mu_patch.lo : 0.0;
}

/// One JSON object (a line of the campaign's output) for case k run by method m.
inline std::string toJson(const Case& k, const Method& m, const Outcome& o) {
  std::string msg;
  for (char ch : o.message) {
    if (ch == '"' || ch == '\\') msg += '\\';
    msg += (ch == '\n' || ch == '\t') ? ' ' : ch;
  }
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "{\"model\":\"%s\",\"case\":%d,\"method\":\"%s\",\"oracle\":%s,\"independent\":%s,"
                "\"mu_patch\":%.4f,\"patch_start\":%.4f,\"patch_end\":%.4f,\"speed\":%.4f,\"lateral\":%.4f,"
                "\"dtheta0_scale\":%.4f,\"inertia_error\":%.3f,\"noise_q\":%.3g,\"noise_dq\":%.3g,\"delay\":%.3g,"
                "\"push_time\":%.4f,\"push_impulse\":%.4f,\"push_x\":%.4f,\"push_y\":%.4f,\"push_z\":%.4f,"
                "\"mu_knowledge\":\"%s\",\"estimate_lag\":%.4f,\"estimate_error\":%.4f,\"mu_margin\":%.3f,\"mu_floor\":%.3f,"
                "\"violation_fraction\":%.6f,\"max_violation\":%.6g,\"fall\":\"%s\",\"fall_time\":%.4f,\"steps\":%d,"
                "\"saturated_fraction\":%.6f,\"samples\":%ld,\"tick_median_ns\":%.0f,\"tick_p99_ns\":%.0f,"
                "\"wall_s\":%.3f,\"plant\":\"%s\",\"settings\":\"%s\",\"slide_mm\":%.3f,\"torque_mean\":%.3f,\"thrust_mean\":%.3f,"
                "\"held_ticks\":%ld,\"fault_ticks\":%ld,\"fault\":\"%s\",\"fault_time\":%.4f,\"landing_ratio_max\":%.4f,"
                "\"message\":\"%s\"}",
                toString(k.robot), k.index, m.name.c_str(), m.oracle ? "true" : "false",
                m.independent ? "true" : "false", k.mu_patch, k.patch_start, k.patch_end, k.speed, k.lateral,
                k.dtheta0_scale, k.inertia_error, k.sensor.noise_q, k.sensor.noise_dq, k.sensor.delay, k.push.time,
                k.push.impulse.norm(), k.push.impulse.x(), k.push.impulse.y(), k.push.impulse.z(),
                toString(k.mu_knowledge), k.estimate_lag, k.estimate_error, k.mu_margin,
                detail::plannedFloor(k, m),
                o.violation_fraction, o.max_violation,
                o.fall.c_str(), o.fall_time, o.steps, o.saturated_fraction, o.samples, o.tick_median_ns,
                o.tick_p99_ns, o.wall_s, o.plant.c_str(), o.settings.c_str(), o.slide_mm, o.torque_mean, o.thrust_mean,
                o.held_ticks, o.fault_ticks, k.fault_kind.c_str(),
                k.fault_kind == "mu_jump" ? k.mu_jump_time : k.plant_fault.time, o.landing_ratio_max,
                msg.substr(0, 400).c_str());
  return buf;
}

}  // namespace primer::campaign
