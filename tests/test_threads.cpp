// Thread safety (docs/reliability.md): a Model, a gait and a PrimedController are immutable and
// shareable between threads; each thread owns its workspaces (Data, HzdData, PrimedControllerData,
// walkers). Two controllers run at once on two threads sharing one Model (and, in one case, one
// PrimedController) and must reproduce the single-threaded results bit for bit. Loading models
// and gaits concurrently (urdfdom, TinyXML and console_bridge underneath) is checked the same way.
// Run under ThreadSanitizer by tools/test.sh --tsan.
#include <catch2/catch.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "primer/hzd/gait.hpp"
#include "primer/hzd/vlip_gait.hpp"
#include "primer/hzd/closed_loop.hpp"
#include "primer/control/primed_controller.hpp"
#include "primer/hzd/transversality.hpp"
#include "primer/primer.hpp"
#include "primer/integrate/hybrid_simulator.hpp"
#include "primer/sim/vlip_walker.hpp"

using namespace primer;

namespace {

/// Everything one run produced, per control tick.
struct Trace {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> x, u, sigma;
  Status status = Status::Ok;
  int steps = 0;
  std::string error;  ///< an exception caught on the worker thread
};

bool sameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!(a(i) == b(i))) return false;
  return true;
}

/// Exact equality of two traces; on a mismatch, says where.
std::string traceDifference(const Trace& a, const Trace& b) {
  if (!a.error.empty() || !b.error.empty()) return "exception: " + a.error + b.error;
  if (a.status != b.status) return "status differs";
  if (a.steps != b.steps) return "step count differs";
  if (a.t.size() != b.t.size()) return "sample count differs";
  for (std::size_t k = 0; k < a.t.size(); ++k)
    if (!(a.t[k] == b.t[k]) || !sameBits(a.x[k], b.x[k]) || !sameBits(a.u[k], b.u[k]) ||
        !sameBits(a.sigma[k], b.sigma[k]))
      return "sample " + std::to_string(k) + " (t = " + std::to_string(a.t[k]) + ") differs";
  return "";
}

/// Runs f on two threads started together; returns their results.
template <class F>
std::pair<Trace, Trace> onTwoThreads(F fa, F fb) {
  Trace ra, rb;
  std::atomic<int> ready{0};
  auto wrap = [&ready](F& f, Trace& out) {
    ready.fetch_add(1);
    while (ready.load() < 2) std::this_thread::yield();  // start both at once
    try {
      out = f();
    } catch (const std::exception& e) {
      out.error = e.what();
    }
  };
  std::thread ta(wrap, std::ref(fa), std::ref(ra));
  std::thread tb(wrap, std::ref(fb), std::ref(rb));
  ta.join();
  tb.join();
  return {std::move(ra), std::move(rb)};
}

// ------------------------------------------------------------------------------------- VLIP
/// Shared, immutable: the VLIP model, its target gait and gains (include/primer/sim/vlip_scenario.hpp).
struct VlipShared {
  Model m = vlip();
  VlipGait gait = designVlipGait(m, VlipGaitSpec{});
  ControllerGains g = [] {
    ControllerGains g;
    g.Kp = 1600.0 * Eigen::MatrixXd::Identity(2, 2);
    g.Kd = 80.0 * Eigen::MatrixXd::Identity(2, 2);
    g.control_inputs = {0, 1};
    return g;
  }();

  /// A primed controller on the shared model: the paper's constraints with friction μ.
  std::unique_ptr<PrimedController> controller(double mu) const {
    ConstraintStack cs(m);
    cs.minCoordinate("pendulum", 5.0 * M_PI / 180, "pendulum angle").frictionCone(mu).minNormalForce(20.0);
    PrimerParams p;
    p.horizon = 0.12;
    p.horizon_points = 10;
    p.impact_velocity_ratio = 1.0;
    auto c = std::make_unique<PrimedController>(
        PrimedController{&m, gait.vc, g, PrimerGovernor(cs, g, p), ThrusterWindow{}, true, true});
    c->window.thrusters = {2};
    c->window.orbit = OrbitTable::build(m, gait.vc, g, gait.dtheta_plus, Eigen::VectorXd::Zero(m.nu()));
    return c;
  }
};

/// The VLIP walking under controller c (shared, read only) for t_end s, with this thread's own
/// walker (controller data with its run-time μ, dynamics workspace) and simulator.
Trace walkVlip(const VlipShared& s, const PrimedController& c, double t_end, VlipWalker::World world = {}) {
  VlipWalker walker(c, std::move(world));
  walker.setControlPeriod(1e-3);
  HzdData ws(s.m, 2);
  manifoldState(s.m, s.gait.vc, ws, s.gait.vc.theta_plus, s.gait.dtheta_plus, Eigen::VectorXd::Zero(2));
  Eigen::VectorXd x0(2 * s.m.nq);
  x0 << ws.zd.q, ws.zd.dq;
  walker.control(0.0, x0);
  Trace tr;
  struct System {
    VlipWalker& w;
    Trace& tr;
    void flow(double t, const Eigen::VectorXd& x, Eigen::VectorXd& dx) { w.flow(t, x, dx); }
    double guard(double t, const Eigen::VectorXd& x) const { return w.guard(t, x); }
    void reset(double t, Eigen::VectorXd& x) { w.reset(t, x); }
    void afterStep(double t, const Eigen::VectorXd& x) {
      w.afterStep(t, x);
      tr.t.push_back(t);
      tr.x.push_back(x);
      tr.u.push_back(w.input());
      tr.sigma.push_back(w.data().primer.sigma);
    }
    Status status() const { return w.status(); }
    std::string message() const { return w.message(); }
  } sys{walker, tr};
  const SimResult r = simulate(sys, x0, 0.0, t_end, 1e-3);
  tr.status = r.status;
  tr.steps = walker.steps();
  return tr;
}

// ----------------------------------------------------------------------------------- bipeds
/// A planar biped walking its shipped gait (HzdClosedLoop, the model shared) from a start state
/// perturbed by `kick` on θ̇, for t_end s.
Trace walkBiped(const Model& m, const Gait& gait, double kick, double t_end) {
  HzdClosedLoop w(m, gait.vc, gait.gains, gait.relabeling);
  Trace tr;
  w.on_step = [&tr](double t, const Eigen::VectorXd& x, const HzdClosedLoop& b) {
    tr.t.push_back(t);
    tr.x.push_back(x);
    tr.u.push_back(b.input());
    tr.sigma.push_back(b.outputs());
  };
  const Eigen::VectorXd x0 = stateOnManifold(m, gait.vc, gait.vc.theta_plus, gait.dtheta_plus * (1 + kick));
  const SimResult r = simulate(w, x0, 0.0, t_end, 2e-3);
  tr.status = r.status;
  tr.steps = int(w.steps().size());
  return tr;
}

}  // namespace

TEST_CASE("Threads: two primed VLIP controllers on two threads sharing one Model match the single-threaded runs",
          "[threads][vlip]") {
  const VlipShared s;
  const auto good = s.controller(0.7), slippery = s.controller(0.3);  // 0.3: near, not past, the target's 0.28
  const double T = 0.5;  // one touchdown at 0.4 s
  const Trace ref_good = walkVlip(s, *good, T), ref_slip = walkVlip(s, *slippery, T);
  REQUIRE(ref_good.status == Status::Ok);
  REQUIRE(ref_slip.status == Status::Ok);
  REQUIRE(ref_good.steps >= 1);
  REQUIRE(ref_good.t.size() >= 490);
  // The two controllers really differ (the low friction deforms the gait more).
  REQUIRE_FALSE(traceDifference(ref_good, ref_slip).empty());

  SECTION("two controllers, one model") {
    std::function<Trace()> a = [&] { return walkVlip(s, *good, T); };
    std::function<Trace()> b = [&] { return walkVlip(s, *slippery, T); };
    const auto [ra, rb] = onTwoThreads(a, b);
    CHECK(traceDifference(ra, ref_good) == "");
    CHECK(traceDifference(rb, ref_slip) == "");
  }
  SECTION("one controller shared by both threads") {
    std::function<Trace()> a = [&] { return walkVlip(s, *good, T); };
    const auto [ra, rb] = onTwoThreads(a, a);
    CHECK(traceDifference(ra, ref_good) == "");
    CHECK(traceDifference(rb, ref_good) == "");
  }
}

TEST_CASE("Threads: one shared PrimedController, the ground's μ changing differently on each thread",
          "[threads][vlip][friction]") {
  // μ is a run-time value held in each thread's PrimedControllerData (ConstraintValues), never in
  // the shared description: each thread's run equals its single-threaded run bit for bit.
  const VlipShared s;
  const auto c = s.controller(0.7);
  const auto ground = [](double mu0, double t_switch, double mu1) {
    return [=](double t, ConstraintValues& v) { v.friction = t < t_switch ? mu0 : mu1; };
  };
  const double T = 0.5;
  const Trace ref_a = walkVlip(s, *c, T, ground(0.7, 0.15, 0.3)), ref_b = walkVlip(s, *c, T, ground(0.5, 0.3, 0.35));
  REQUIRE(ref_a.status == Status::Ok);
  REQUIRE(ref_b.status == Status::Ok);
  REQUIRE_FALSE(traceDifference(ref_a, ref_b).empty());
  // Each ground deforms the gait differently from the constant μ = 0.7 of the shared description.
  REQUIRE_FALSE(traceDifference(ref_a, walkVlip(s, *c, T)).empty());
  std::function<Trace()> a = [&] { return walkVlip(s, *c, T, ground(0.7, 0.15, 0.3)); };
  std::function<Trace()> b = [&] { return walkVlip(s, *c, T, ground(0.5, 0.3, 0.35)); };
  const auto [ra, rb] = onTwoThreads(a, b);
  CHECK(traceDifference(ra, ref_a) == "");
  CHECK(traceDifference(rb, ref_b) == "");
}

TEST_CASE("Threads: controlTick on two threads with one shared PrimedController, own data", "[threads][tick]") {
  // The bare control tick on a fixed sequence of states (no simulator): the most direct check that
  // the controller's reads of the shared description never race with anything.
  const VlipShared s;
  const auto c = s.controller(0.4);
  std::vector<Eigen::VectorXd> states;
  HzdData ws(s.m, 2);
  for (int k = 0; k < 200; ++k) {
    const double sk = 0.002 + 0.995 * k / 199.0;
    manifoldState(s.m, s.gait.vc, ws, s.gait.vc.theta_plus + sk * s.gait.vc.phaseSpan(), s.gait.dtheta_plus,
                  Eigen::VectorXd::Zero(2));
    Eigen::VectorXd x(2 * s.m.nq);
    x << ws.zd.q, ws.zd.dq;
    states.push_back(x);
  }
  std::function<Trace()> run = [&] {
    PrimedControllerData d(*c);
    Trace tr;
    for (std::size_t k = 0; k < states.size(); ++k) {
      const Status st = controlTick(*c, d, states[k].head(s.m.nq), states[k].tail(s.m.nq), 1e-3);
      if (st != Status::Ok && st != Status::Infeasible) tr.status = st;
      tr.t.push_back(double(k));
      tr.x.push_back(states[k]);
      tr.u.push_back(d.ctrl.u);
      tr.sigma.push_back(d.primer.sigma);
    }
    return tr;
  };
  const Trace ref = run();
  REQUIRE(ref.status == Status::Ok);
  const auto [ra, rb] = onTwoThreads(run, run);
  CHECK(traceDifference(ra, ref) == "");
  CHECK(traceDifference(rb, ref) == "");
}

TEST_CASE("Threads: two biped walkers on two threads sharing one Model and gait match the single-threaded runs",
          "[threads][walk]") {
  const Model m3 = threeLinkBiped(), m5 = fiveLinkBiped();
  const Gait g3 = loadGait(modelPath("three_link_gait.txt"), m3), g5 = loadGait(modelPath("five_link_gait.txt"), m5);
  const double T = 1.2;  // two steps of the three-link gait
  const Trace r3a = walkBiped(m3, g3, 0.0, T), r3b = walkBiped(m3, g3, 0.05, T), r5 = walkBiped(m5, g5, 0.02, T);
  REQUIRE(r3a.status == Status::Ok);
  REQUIRE(r3b.status == Status::Ok);
  REQUIRE(r5.status == Status::Ok);
  REQUIRE(r3a.steps >= 2);
  SECTION("the same model on both threads") {
    std::function<Trace()> a = [&] { return walkBiped(m3, g3, 0.0, T); };
    std::function<Trace()> b = [&] { return walkBiped(m3, g3, 0.05, T); };
    const auto [ra, rb] = onTwoThreads(a, b);
    CHECK(traceDifference(ra, r3a) == "");
    CHECK(traceDifference(rb, r3b) == "");
  }
  SECTION("different models at once") {
    std::function<Trace()> a = [&] { return walkBiped(m3, g3, 0.0, T); };
    std::function<Trace()> b = [&] { return walkBiped(m5, g5, 0.02, T); };
    const auto [ra, rb] = onTwoThreads(a, b);
    CHECK(traceDifference(ra, r3a) == "");
    CHECK(traceDifference(rb, r5) == "");
  }
}

TEST_CASE("Threads: concurrent URDF and gait loads (urdfdom, TinyXML, console_bridge) give identical models",
          "[threads][load]") {
  // One Trace entry per load: D at a fixed configuration, flattened, plus the gait's coefficients.
  // A bad <box size> in a visual passes primer's checks (primer ignores geometry); urdfdom 3.0 logs
  // it through console_bridge and drops the visual, so both threads log at once. A bad joint
  // <dynamics> is rejected by primer's own checks, naming the joint.
  const std::string bad_geometry =
      "<robot name='r'><link name='shin'><visual><geometry><box size='1 x 1'/></geometry></visual></link></robot>";
  const std::string bad_dynamics =
      "<robot name='r'><link name='a'/><link name='shin'/><joint name='knee' type='revolute'><parent link='a'/>"
      "<child link='shin'/><limit effort='1' velocity='1'/><dynamics damping='q'/></joint></robot>";
  std::function<Trace()> load = [&] {
    Trace tr;
    for (int k = 0; k < 6; ++k) {
      const Model m = k % 3 == 0 ? fiveLinkBiped() : k % 3 == 1 ? threeLinkBiped() : vlip();
      Data<double> d(m);
      Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(m.nq, 0.1, 0.7);
      const Eigen::MatrixXd& D = massMatrix(m, d, q);
      tr.x.push_back(Eigen::Map<const Eigen::VectorXd>(D.data(), D.size()));
      if (m.stance == StanceKind::Planar) {
        const Gait g = loadGait(modelPath(m.nq == 7 ? "five_link_gait.txt" : "three_link_gait.txt"), m);
        tr.u.push_back(Eigen::Map<const Eigen::VectorXd>(g.vc.bezier_coeffs.data(), g.vc.bezier_coeffs.size()));
      } else {
        tr.u.push_back(Eigen::VectorXd());
      }
      StanceOptions o;
      o.contact_link = "shin";
      const double nq = loadModelFromString(bad_geometry, o, "bad_geometry.urdf").nq;
      bool rejected = false;
      try {
        loadModelFromString(bad_dynamics, o, "bad_dynamics.urdf");
      } catch (const ModelError& e) {
        rejected = std::string(e.what()).find("joint 'knee' dynamics") != std::string::npos;
      }
      tr.sigma.push_back(Eigen::Vector2d(nq, rejected ? 1.0 : 0.0));
      tr.t.push_back(double(k));
    }
    return tr;
  };
  const Trace ref = load();
  REQUIRE(ref.sigma[0](0) == 3);    // the bad visual is ignored: link shin on p_1 and its pitch
  REQUIRE(ref.sigma[0](1) == 1.0);  // the bad dynamics are rejected, naming the joint
  const auto [ra, rb] = onTwoThreads(load, load);
  CHECK(traceDifference(ra, ref) == "");
  CHECK(traceDifference(rb, ref) == "");
}
