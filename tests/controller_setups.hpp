#pragma once
// Realistic controllers and states shared by the tests (test_no_malloc, test_zero_dynamics_table)
// and the benchmarks (bench/).
//
//   vlip        the paper's scenario controller, built by vlip_scenario::makeController
//               (include/primer/sim/vlip_scenario.hpp): LIP target gait, paper constraint stack.
//   three_link  the shipped HZD gaits (models/*_gait.txt, loadGait) with a constraint stack like
//   five_link   include/primer/sim/five_link_scenario.hpp's: friction cone, F_n >= 20 N, joint torque limits,
//               thrust limits, the touchdown impulse in the cone; the torso thruster in the window;
//               the prediction continues through
//               the impact with the zero dynamics' phase-velocity ratio. Gains: the gait file's
//               for the three-link, wn = 35 rad/s for the five-link (as the five-link scenario).
//
// States: `states_per_model` points of the step (phase s from 0.02 to 0.98) on the deformed
// manifold, with θ̇ from the target orbit, the outputs and their rates perturbed (a tracking
// error), σ alternating between 0 and a small deformation, and the ground alternating between good
// friction and the low-friction patch, so that the governor's repulsion and recovery paths run.
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "primer/hzd/gait.hpp"
#include "primer/hzd/vlip_gait.hpp"
#include "primer/hzd/closed_loop.hpp"
#include "primer/model/robots.hpp"
#include "primer/primer.hpp"
#include "primer/integrate/hybrid_simulator.hpp"
#include "primer/sim/vlip_scenario.hpp"

namespace primer_bench {

struct TickState {
  Eigen::VectorXd q, dq, sigma;
  double mu = 1;
};

struct Setup {
  std::string name;  ///< vlip, three_link, five_link
  std::unique_ptr<primer::Model> model;
  std::unique_ptr<primer::PrimedController> controller;
  primer::Relabeling relabeling;  ///< bipeds only
  double dtheta_plus = 0;         ///< θ̇⁺ of the target orbit
  double mu_good = 0.7, mu_patch = 0.25;
  double patch_start = 0.4;  ///< s, when the closed loop reaches the low-friction patch
  double control_dt = 1e-3;
  std::vector<TickState> states;

  const primer::Model& m() const { return *model; }
  primer::PrimedController& c() const { return *controller; }
};

/// x = [q; q̇] on Γ_σ at (θ, θ̇) with p_1 = 0.
inline Eigen::VectorXd manifoldPoint(const primer::Model& m, const primer::VirtualConstraints& vc, double theta,
                                     double dtheta, const Eigen::VectorXd& sigma) {
  primer::HzdData ws(m, vc.size());
  ws.zd.q.setZero();
  primer::manifoldState(m, vc, ws, theta, dtheta, sigma);
  Eigen::VectorXd x(2 * m.nq);
  x << ws.zd.q, ws.zd.dq;
  for (int k : m.p1) x(k) = 0.0;
  return x;
}

inline void makeStates(Setup& s, int count, double sigma_scale, double error_scale) {
  const auto& c = s.c();
  const primer::Model& m = s.m();
  const int n = c.vc.size();
  s.states.clear();
  for (int k = 0; k < count; ++k) {
    const double sp = 0.02 + 0.96 * k / std::max(1, count - 1);
    const double th = c.vc.theta_plus + sp * c.vc.phaseSpan();
    double thd, slope;
    c.window.orbit.at(th, thd, slope);
    Eigen::VectorXd sigma = Eigen::VectorXd::Zero(n);
    if (k % 2)
      for (int i = 0; i < n; ++i) sigma(i) = sigma_scale * std::sin(1.7 * k + i);
    const Eigen::VectorXd x = manifoldPoint(m, c.vc, th, thd, sigma);
    TickState t;
    t.q = x.head(m.nq);
    t.dq = x.tail(m.nq);
    for (int i = 0; i < n; ++i) {
      t.q(c.vc.outputs[i]) += error_scale * std::cos(2.3 * k + i);
      t.dq(c.vc.outputs[i]) += 10 * error_scale * std::sin(0.7 * k + 2 * i);
    }
    t.sigma = sigma;
    t.mu = (k / 2) % 2 ? s.mu_patch : s.mu_good;
    s.states.push_back(t);
  }
}

inline Setup vlipSetup(int states = 64) {
  Setup s;
  s.name = "vlip";
  primer::vlip_scenario::Config cfg;
  cfg.params.table_nodes = 0;  // the exact prediction, like the bipeds' (tabulated variants set it)
  s.model = std::make_unique<primer::Model>(primer::vlip());
  const primer::VlipGait gait = primer::designVlipGait(*s.model, cfg.gait);
  s.dtheta_plus = gait.dtheta_plus;
  s.mu_good = cfg.mu_good;
  s.mu_patch = cfg.mu_patch;
  s.patch_start = cfg.patch_start;
  s.control_dt = cfg.control_dt;
  s.controller = std::make_unique<primer::PrimedController>(primer::vlip_scenario::makeController(*s.model, gait, cfg, true));
  makeStates(s, states, 0.03, 0.005);
  return s;
}

/// Friction cone (μ set per state), F_n ≥ 20 N, |u_joint| ≤ 150 N m, thrust limits.
inline primer::ConstraintStack bipedConstraints(const primer::Model& m, double mu) {
  primer::ConstraintStack cs(m);
  cs.frictionCone(mu).minNormalForce(20.0);
  cs.actuatorLimits(150.0 / m.actuators.front().effort_limit);
  cs.thrustLimits();
  return cs;
}

inline Setup bipedSetup(bool five, int states = 64) {
  using namespace primer;
  Setup s;
  s.name = five ? "five_link" : "three_link";
  s.model = std::make_unique<Model>(five ? fiveLinkBiped() : threeLinkBiped());
  const Model& m = *s.model;
  const Gait gait = loadGait(modelPath(five ? "five_link_gait.txt" : "three_link_gait.txt"), m);
  const int n = gait.vc.size();
  ControllerGains g = gait.gains;
  if (five) {
    g.Kp = 35.0 * 35.0 * Eigen::MatrixXd::Identity(n, n);
    g.Kd = 2 * 35.0 * Eigen::MatrixXd::Identity(n, n);
  }
  PrimerParams pp;
  pp.horizon = 0.12;
  pp.horizon_points = 10;
  pp.impact_velocity_ratio = impactVelocityRatio(m, gait.vc, gait.gains, gait.dtheta_plus);
  s.mu_good = 0.7;
  s.mu_patch = 0.3;
  s.patch_start = 1.0;
  s.dtheta_plus = gait.dtheta_plus;
  s.relabeling = gait.relabeling;
  s.controller = std::make_unique<PrimedController>(
      PrimedController{&m, gait.vc, g, PrimerGovernor(bipedConstraints(m, s.mu_good), g, pp), ThrusterWindow{}, true, true});
  PrimedController& c = *s.controller;
  c.window.thrusters = {int(m.actuators.size())};  // the torso thruster
  c.governor.impact = {true, gait.relabeling.swing};
  c.governor.touchdown = touchdownBound(m, gait.vc, gait.relabeling.swing);
  c.window.orbit = OrbitTable::build(m, gait.vc, g, gait.dtheta_plus, Eigen::VectorXd::Zero(m.nu()));
  makeStates(s, states, 0.02, 0.003);
  return s;
}

inline Setup makeSetup(const std::string& name, int states = 64) {
  if (name == "vlip") return vlipSetup(states);
  return bipedSetup(name == "five_link", states);
}

/// Applies state k to the data (the ground's friction, σ); returns the state.
inline const TickState& prepare(const Setup& s, primer::PrimedController& c, primer::PrimedControllerData& d,
                                std::size_t k) {
  const TickState& t = s.states[k % s.states.size()];
  (void)c;
  d.primer.constraint_values.friction = t.mu;
  d.primer.sigma = t.sigma;
  d.primer.sigma_rate.setZero();
  return t;
}

/// The benchmarks' closed loop, a hybrid system for primer::simulate (what VlipWalker and the
/// bipeds' walker do, written out so that every model runs the same loop): stance flow with the
/// input held over each control period (zero-order hold at the RK4 step), one controlTick per
/// accepted step, the true constraints at the actual state, input and GRF; the step ends when the
/// phase reaches θ⁻ (VLIP: mirrored touchdown) or the swing foot touches the ground past
/// mid-step (bipeds: rigid impact and relabelling), then a 0.2 post-impact transition. The ground
/// turns to the low-friction patch at Setup::patch_start.
struct ClosedLoop {
  const Setup& s;
  primer::PrimedControllerData d;
  primer::Data<double> dyn, dg;
  primer::ConstraintValues truth;  ///< the ground's true μ and bounds
  Eigen::VectorXd u, F, v, values, qa, dqa, qb, dqb, r, dr, ddr;
  primer::Status st = primer::Status::Ok;
  long samples = 0, violating = 0, steps = 0;
  double output_sq = 0;  ///< Σ ‖y‖² over the samples (deviation from the target gait)

  explicit ClosedLoop(const Setup& setup)
      : s(setup), d(setup.c()), dyn(setup.m()), dg(setup.m()), truth(setup.c().governor.constraints.defaults()),
        u(Eigen::VectorXd::Zero(setup.m().nu())), F(Eigen::VectorXd::Zero(setup.m().nc())),
        v(setup.c().governor.constraints.layout().size()), values(setup.c().governor.constraints.size()),
        qa(setup.m().nq), dqa(setup.m().nq), qb(setup.m().nq),
        dqb(setup.m().nq), r(setup.c().vc.size()), dr(setup.c().vc.size()), ddr(setup.c().vc.size()) {}

  /// Initial state on the target orbit at the start of a step.
  Eigen::VectorXd initialState() const {
    return manifoldPoint(s.m(), s.c().vc, s.c().vc.theta_plus, s.dtheta_plus,
                         Eigen::VectorXd::Zero(s.c().vc.size()));
  }
  void flow(double, const Eigen::VectorXd& x, Eigen::VectorXd& dx) {
    const int nq = s.m().nq;
    const primer::Status fs = primer::stanceAcceleration(s.m(), dyn, x.head(nq), x.tail(nq), u);
    if (fs != primer::Status::Ok) st = fs;
    dx.head(nq) = x.tail(nq);
    dx.tail(nq) = dyn.qdd;
  }
  double guard(double, const Eigen::VectorXd& x) {
    const primer::Model& m = s.m();
    const auto& vc = s.c().vc;
    const double sp = (vc.phase.dot(x.head(m.nq)) - vc.theta_plus) / vc.phaseSpan();
    if (m.stance == primer::StanceKind::Spatial) return 1.0 - sp;
    if (!(sp > 0.5)) return 1.0;
    primer::forwardKinematics(m, dg, x.head(m.nq));
    primer::forwardVelocities(m, dg, x.tail(m.nq));
    if (!(primer::pointVelocity(dg, s.relabeling.swing).z() < 0)) return 1.0;
    return primer::pointPosition(dg, s.relabeling.swing).z();
  }
  void reset(double t, Eigen::VectorXd& x) {
    const primer::Model& m = s.m();
    const int nq = m.nq;
    qa = x.head(nq);
    dqa = x.tail(nq);
    if (m.stance == primer::StanceKind::Spatial) {
      primer::vlipMirroredTouchdown(m, dyn, qa, dqa, qb, dqb);
    } else {
      const primer::ImpactResult imp = primer::impactMap(m, dyn, s.relabeling, qa, dqa);
      if (imp.status != primer::Status::Ok) {
        st = imp.status;
        return;
      }
      primer::relabel(m, dyn, s.relabeling, qa, imp.dq_plus, qb, dqb);
    }
    x << qb, dqb;
    ++steps;
    primer::beginTransition(s.c().vc, d.ctrl, qb, dqb, d.primer.sigma, 0.2);
    control(t, x);
  }
  void afterStep(double t, const Eigen::VectorXd& x) {
    control(t, x);
    ++samples;
    violating += values.minCoeff() < -1e-6;
    const auto& vc = s.c().vc;  // deviation from the undeformed target r(s) (no transition)
    primer::bezier(vc.bezier_coeffs, (vc.phase.dot(x.head(s.m().nq)) - vc.theta_plus) / vc.phaseSpan(), r, dr, ddr);
    for (int i = 0; i < vc.size(); ++i) output_sq += std::pow(x(vc.outputs[i]) - r(i), 2);
  }
  /// One control tick at (t, x): friction of the ground, controlTick, true constraint values.
  void control(double t, const Eigen::VectorXd& x) {
    const int nq = s.m().nq;
    const double mu = t >= s.patch_start ? s.mu_patch : s.mu_good;
    d.primer.constraint_values.friction = mu;
    truth.friction = mu;
    const primer::Status ts = primer::controlTick(s.c(), d, x.head(nq), x.tail(nq), s.control_dt);
    if (primer::isFault(ts)) {
      st = ts;
      return;
    }
    u = d.u;  // saturated at the model's limits; the input constraints count the demand
    F = d.ctrl.model.F0;
    F.noalias() += d.ctrl.model.Lambda * u;
    v << x.head(nq), x.tail(nq), d.ctrl.u, F;
    s.c().governor.constraints.evaluate(v, truth, values, nullptr);
  }
  primer::Status status() const { return st; }
  double violationFraction() const { return samples ? double(violating) / samples : 1.0; }
  double rmsOutputDeviation() const { return samples ? std::sqrt(output_sq / samples) : 0.0; }
};

/// Runs the closed loop from the start of a step for t_end seconds.
inline primer::SimResult runClosedLoop(ClosedLoop& loop, double t_end) {
  const Eigen::VectorXd x0 = loop.initialState();
  loop.control(0.0, x0);
  return primer::simulate(loop, x0, 0.0, t_end, loop.s.control_dt);
}

/// Consecutive control ticks of the bench's closed loop (ClosedLoop above, with the setup's
/// controller: the exact primer) from the start of a step through the low-friction patch: what a
/// controller sees tick after tick. Recorded once per model. (The replay's controller does not get
/// the loop's post-impact transitions, so its tracking errors after an impact are larger; the
/// primer's work is the same.)
inline const std::vector<TickState>& replayStates(const Setup& s) {
  static std::map<std::string, std::vector<TickState>> cache;
  auto it = cache.find(s.name);
  if (it != cache.end()) return it->second;
  struct Recorder {
    ClosedLoop& loop;
    std::vector<TickState>& out;
    void flow(double t, const Eigen::VectorXd& x, Eigen::VectorXd& dx) { loop.flow(t, x, dx); }
    double guard(double t, const Eigen::VectorXd& x) { return loop.guard(t, x); }
    void reset(double t, Eigen::VectorXd& x) { loop.reset(t, x); }
    void afterStep(double t, const Eigen::VectorXd& x) {
      loop.afterStep(t, x);
      const int nq = loop.s.m().nq;
      out.push_back(TickState{x.head(nq), x.tail(nq), loop.d.primer.sigma,
                              t >= loop.s.patch_start ? loop.s.mu_patch : loop.s.mu_good});
    }
    primer::Status status() const { return loop.status(); }
  };
  std::vector<TickState> states;
  ClosedLoop loop(s);
  Recorder rec{loop, states};
  const Eigen::VectorXd x0 = loop.initialState();
  loop.control(0.0, x0);
  primer::simulate(rec, x0, 0.0, s.patch_start + 1.0, s.control_dt);
  return cache.emplace(s.name, std::move(states)).first->second;
}

/// One replayed tick: the ground's friction of state t, then controlTick at its (q, q̇).
inline primer::Status replayTick(const Setup& s, primer::PrimedController& c, primer::PrimedControllerData& d,
                                 const TickState& t) {
  d.primer.constraint_values.friction = t.mu;
  return primer::controlTick(c, d, t.q, t.dq, s.control_dt);
}

}  // namespace primer_bench
