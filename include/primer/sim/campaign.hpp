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
};

/// The methods that need no optimiser: the target gait unprimed, the primer, the scalar reference
/// governor and the oracle (sim/campaign_methods.hpp adds the NLopt-based filters).
inline std::vector<Method> governorMethods() {
  return {
      {"unprimed", false, {}, false, true},
      {"primed", true, {}, false, true},
      {"rg", true, [](const PrimedController&) { return scalarReferenceGovernor(); }, false, true},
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
  double slide_mm = -1;          ///< the stance foot's total slide (DART only; -1: pinned)
  double torque_mean = 0, thrust_mean = 0;  ///< mean |joint torque| (N m) and |thrust| (N) applied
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
  o.fall = fallKind(sum.status);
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
  return m.friction_floor && !m.oracle ? k.mu_floor : 0.0;
}

/// The scenario Config parts a case sets, the same for both robots.
template <class Config>
void applyCase(const Case& k, const Method& method, Config& cfg) {
  cfg.t_end = k.t_end;
  cfg.mu_good = k.mu_good;
  cfg.mu_patch = k.mu_patch;
  cfg.patch_start = k.patch_start;
  cfg.patch_end = k.patch_end;
  cfg.plant.push = k.push;
  if (!method.oracle) {
    cfg.plant.inertia_error = k.inertia_error;
    cfg.plant.inertia_seed = k.inertia_seed;
    cfg.plant.sensor = k.sensor;
    const bool floored = plannedFloor(k, method) > 0;
    if (k.mu_knowledge != MuKnowledge::Exact || k.mu_margin != 0 || floored)
      cfg.mu_told = [k, floored](double t) { return k.toldFriction(t, floored); };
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
  detail::applyCase(k, method, cfg);
  cfg.dtheta0_scale = k.dtheta0_scale;
  cfg.primer = method.primed;
  if (k.push.time >= 0) cfg.plant.push.point = detail::comInLink(m, k.push.link);
  cfg.params = ruleParams(m, gait.vc, fl::makeController(m, gait, cfg).gains, gait.dtheta_plus, cfg.params, k.rule);
  if (method.primed) {
    const PrimedController proto = fl::makeController(m, gait, cfg);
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
  namespace vs = vlip_scenario;
  const Model m = vlip();
  vs::Config cfg;
  detail::applyCase(k, method, cfg);
  cfg.gait.speed = k.speed;
  cfg.gait.lateral = k.lateral;
  if (k.push.time >= 0) cfg.plant.push.point = detail::comInLink(m, k.push.link);
  const VlipGait gait = designVlipGait(m, cfg.gait);
  cfg.params = ruleParams(m, gait.vc, vs::makeController(m, gait, cfg, true).gains, gait.dtheta_plus, cfg.params, k.rule);
  if (method.primed) {
    const PrimedController proto = vs::makeController(m, gait, cfg, true);
    cfg.governor_override = timedGovernor(method.factory ? method.factory(proto) : nullptr, ns);
  }
  const vs::Result r = vs::run(method.primed, cfg, false);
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

/// The least μ on which f.robot's primed walk runs the nominal case (nominalCase) with no
/// violating sample and no fall: bisection on [lo, f.mu_good], `iterations` runs.
inline double walkableFriction(const Family& f, double lo = 0.05, int iterations = 7) {
  const Method primed = methodNamed("primed", "walkableFriction", governorMethods());
  const auto walks = [&](double mu) {
    const Outcome o = runCase(nominalCase(f, mu), primed);
    return o.fall == "none" && o.violation_fraction == 0;
  };
  double hi = f.mu_good;
  if (!walks(hi)) return hi;
  for (int i = 0; i < iterations; ++i) {
    const double mid = 0.5 * (lo + hi);
    (walks(mid) ? hi : lo) = mid;
  }
  return hi;
}

/// The parameter rule's friction floor for family f (docs/primer.md, "The parameter rule"): where
/// the robot walks on the family's lowest patch μ (walkableFriction, returned in *walkable, is at
/// most that), the governor plans for that μ throughout, so that no drop of the ground finds it
/// deformed for more friction than the ground has; where it does not, a floor it cannot walk on
/// would only end its walks sooner, and there is none (0).
inline double ruleFrictionFloor(const Family& f, double* walkable = nullptr) {
  const double w = walkableFriction(f);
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
                "\"wall_s\":%.3f,\"plant\":\"%s\",\"slide_mm\":%.3f,\"torque_mean\":%.3f,\"thrust_mean\":%.3f,"
                "\"message\":\"%s\"}",
                toString(k.robot), k.index, m.name.c_str(), m.oracle ? "true" : "false",
                m.independent ? "true" : "false", k.mu_patch, k.patch_start, k.patch_end, k.speed, k.lateral,
                k.dtheta0_scale, k.inertia_error, k.sensor.noise_q, k.sensor.noise_dq, k.sensor.delay, k.push.time,
                k.push.impulse.norm(), k.push.impulse.x(), k.push.impulse.y(), k.push.impulse.z(),
                toString(k.mu_knowledge), k.estimate_lag, k.estimate_error, k.mu_margin,
                detail::plannedFloor(k, m),
                o.violation_fraction, o.max_violation,
                o.fall.c_str(), o.fall_time, o.steps, o.saturated_fraction, o.samples, o.tick_median_ns,
                o.tick_p99_ns, o.wall_s, o.plant.c_str(), o.slide_mm, o.torque_mean, o.thrust_mean,
                msg.substr(0, 400).c_str());
  return buf;
}

}  // namespace primer::campaign
