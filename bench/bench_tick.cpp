// The control tick and the closed loop, per model:
//   BM_Tick_<model>                 controlTick (thruster window + IO-linearising law + primer
//                                   update) on the setup's states (tests/controller_setups.hpp), cycling;
//   BM_TickRoundRobin_<model>       the same with one sensitivity column per tick
//                                   (PrimerParams::sensitivity_outputs = 1);
//   BM_TickReplay_<model>           controlTick on consecutive ticks of a recorded closed loop
//                                   (replayStates, tests/controller_setups.hpp), the governor's σ evolving as
//                                   in a run;
//   BM_TickTabulated_<model>        the same with the zero-dynamics table (table_nodes = 40), whose
//                                   cost depends on how θ and σ move between ticks (counters:
//                                   node evaluations per tick, fraction of ticks the table served);
//   BM_TickTabulatedRoundRobin_<model>  the table and one sensitivity column per tick;
//   BM_RestrictionDynamics_<model>  one evaluation of eqs 10, 11 (eq:rest-dyn, eq:beta1) with the
//                                   manifold's inputs and GRF
//                                   (the primer's inner loop: (1 + n_out) × horizon_points a tick);
//   BM_IOControl_<model>            the IO-linearising law alone (stance dynamics included);
//   BM_SimStep_<model>              one closed-loop RK4 step: 4 stance-dynamics flows, the guard
//                                   and one control tick (ClosedLoop, tests/controller_setups.hpp);
//   BM_ClosedLoop_<model>           3 s of closed-loop walking at 1 kHz control (RK4 at 1 ms):
//                                   counter sim_s_per_wall_s = simulated seconds per wall second;
//   BM_ClosedLoopTabulated_<model>  the same with the zero-dynamics table;
//   BM_Example_<model>              the shipped example's primed scenario end to end (vlip_primer,
//                                   five_link_primer), same counter;
//   BM_ExampleWalk_<model>          the walk example's simulation (three_link_walk,
//                                   five_link_walk), same counter.
#include <chrono>
#include <utility>

#include "bench_common.hpp"

#include "primer/sim/five_link_scenario.hpp"
#include "walk_common.hpp"

namespace primer_bench {
namespace {

using namespace primer;

void tick(benchmark::State& st, Setup& s) { tickLoop(st, s, s.c()); }

/// The tick with one sensitivity column per tick (PrimerParams::sensitivity_outputs = 1).
void tickRoundRobin(benchmark::State& st, Setup& s) {
  PrimedController c = s.c();
  c.governor.params.sensitivity_outputs = 1;
  tickLoop(st, s, c);
}

/// Sets the setup's controller parameters for a scope (the closed loop reads them every tick).
struct ScopedParams {
  Setup& s;
  PrimerParams saved;
  ScopedParams(Setup& setup, int table_nodes, int sensitivity_outputs = 0)
      : s(setup), saved(setup.c().governor.params) {
    s.c().governor.params.table_nodes = table_nodes;
    s.c().governor.params.sensitivity_outputs = sensitivity_outputs;
  }
  ~ScopedParams() { s.c().governor.params = saved; }
};

/// controlTick of the setup's controller with these parameters on the replay, in order; the
/// governor's own σ carries over from tick to tick (and from the end of the replay to its start).
void replay(benchmark::State& st, Setup& s, int table_nodes, int sensitivity_outputs) {
  const std::vector<TickState>& states = replayStates(s);
  PrimedController c = s.c();
  c.governor.params.table_nodes = table_nodes;
  c.governor.params.sensitivity_outputs = sensitivity_outputs;
  PrimedControllerData d(c);
  std::size_t k = 0;
  long ticks = 0, tabulated = 0;
  const long evaluations0 = d.primer.table.nodeEvaluations();
  for (auto _ : st) {
    const Status r = replayTick(s, c, d, states[k]);
    benchmark::DoNotOptimize(d.ctrl.u.data());
    if (r != Status::Ok && r != Status::Infeasible) {
      st.SkipWithError(toString(r));
      break;
    }
    ++ticks;
    tabulated += d.primer.report.tabulated;
    if (++k == states.size()) k = 0;
  }
  st.counters["node_evaluations_per_tick"] =
      ticks ? double(d.primer.table.nodeEvaluations() - evaluations0) / double(ticks) : 0.0;
  st.counters["tabulated_fraction"] = ticks ? double(tabulated) / double(ticks) : 0.0;
}

void restrictionDynamicsBench(benchmark::State& st, Setup& s) {
  const PrimedController& c = s.c();
  HzdData ws(s.m(), c.vc.size());
  ManifoldPoint mp;
  const Eigen::VectorXd u_free = Eigen::VectorXd::Zero(s.m().nu());
  std::size_t k = 0;
  for (auto _ : st) {
    const TickState& t = s.states[k];
    const double th = c.vc.phase.dot(t.q), thd = c.vc.phase.dot(t.dq);
    benchmark::DoNotOptimize(restrictionDynamics(s.m(), c.vc, c.gains, ws, th, thd, t.sigma, u_free, mp));
    benchmark::DoNotOptimize(ws.zd.F.data());
    if (++k == s.states.size()) k = 0;
  }
}

void ioControl(benchmark::State& st, Setup& s) {
  const PrimedController& c = s.c();
  HzdData ws(s.m(), c.vc.size());
  const Eigen::VectorXd u_free = Eigen::VectorXd::Zero(s.m().nu());
  const Eigen::VectorXd omega = Eigen::VectorXd::Zero(c.vc.size());
  std::size_t k = 0;
  for (auto _ : st) {
    const TickState& t = s.states[k];
    benchmark::DoNotOptimize(ioLinearizingControl(s.m(), c.vc, c.gains, ws, t.q, t.dq, omega, u_free));
    benchmark::DoNotOptimize(ws.u.data());
    if (++k == s.states.size()) k = 0;
  }
}

void simStep(benchmark::State& st, Setup& s) {
  ClosedLoop loop(s);
  Rk4<Eigen::VectorXd> rk(Eigen::VectorXd::Zero(2 * s.m().nq));
  Eigen::VectorXd x(2 * s.m().nq);
  auto flow = [&loop](double t, const Eigen::VectorXd& xx, Eigen::VectorXd& dx) { loop.flow(t, xx, dx); };
  std::size_t k = 0;
  for (auto _ : st) {
    const TickState& t = prepare(s, s.c(), loop.d, k);
    x << t.q, t.dq;
    rk.step(flow, 0.0, x, s.control_dt);
    benchmark::DoNotOptimize(loop.guard(s.control_dt, x));
    loop.control(0.0, x);
    benchmark::DoNotOptimize(loop.u.data());
    if (++k == s.states.size()) k = 0;
  }
}

void closedLoop(benchmark::State& st, Setup& s, int table_nodes) {
  const ScopedParams params(s, table_nodes);
  const double t_end = 3.0;
  double wall = 0, simulated = 0;
  ClosedLoop* last = nullptr;
  std::unique_ptr<ClosedLoop> loop;
  for (auto _ : st) {
    loop = std::make_unique<ClosedLoop>(s);
    const auto t0 = std::chrono::steady_clock::now();
    const SimResult r = runClosedLoop(*loop, t_end);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    simulated += r.t;
    if (r.status != Status::Ok) st.SkipWithError(r.message.c_str());
    last = loop.get();
  }
  st.counters["sim_s_per_wall_s"] = wall > 0 ? simulated / wall : 0.0;
  if (last) {
    st.counters["steps"] = double(last->steps);
    st.counters["violation_fraction"] = last->violationFraction();
    st.counters["rms_output_deviation"] = last->rmsOutputDeviation();
  }
}

/// One shipped example scenario end to end per iteration; run() returns its summary and the
/// simulated time.
template <class Run>
void example(benchmark::State& st, Run run) {
  double wall = 0, simulated = 0, violation_fraction = 0;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto [sum, t_sim] = run();
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    simulated += t_sim;
    violation_fraction = sum.violationFraction();
    if (sum.status != Status::Ok) st.SkipWithError(sum.message.c_str());
  }
  st.counters["sim_s_per_wall_s"] = wall > 0 ? simulated / wall : 0.0;
  st.counters["violation_fraction"] = violation_fraction;
}

void exampleVlip(benchmark::State& st, Setup&) {
  example(st, [] {
    const vlip_scenario::Config cfg;
    return std::make_pair(vlip_scenario::run(true, cfg, false).summary, cfg.t_end);
  });
}

void exampleFiveLink(benchmark::State& st, Setup&) {
  example(st, [] {
    const five_link_scenario::Summary sum = five_link_scenario::run({}, false).summary;
    return std::make_pair(sum, sum.t_final);
  });
}

/// A walk example's simulation (three_link_walk, five_link_walk: the IO-linearising controller
/// alone, 20 steps) without its logs and plots.
void exampleWalk(benchmark::State& st, const std::string& name) {
  const Model m = name == "three_link" ? threeLinkBiped() : fiveLinkBiped();
  const Gait g = loadGait(modelPath(name + "_gait.txt"), m);
  double wall = 0, simulated = 0, steps = 0;
  for (auto _ : st) {
    HzdClosedLoop sys(m, g.vc, g.gains, g.relabeling);
    const auto t0 = std::chrono::steady_clock::now();
    const SimResult r = walk_example::walkSteps(sys, m, g, 20);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    simulated += r.t;
    steps = double(sys.steps().size());
    if (r.status != Status::Ok) st.SkipWithError(r.message.c_str());
  }
  st.counters["sim_s_per_wall_s"] = wall > 0 ? simulated / wall : 0.0;
  st.counters["steps"] = steps;
}

}  // namespace

void registerTicks() {
  for (const std::string& name : modelNames()) {
    add("Tick", name, tick);
    add("TickRoundRobin", name, tickRoundRobin);
    add("RestrictionDynamics", name, restrictionDynamicsBench);
    add("IOControl", name, ioControl);
    add("SimStep", name, simStep);
    add("TickReplay", name, [](benchmark::State& st, Setup& s) { replay(st, s, 0, 0); });
    add("TickTabulated", name, [](benchmark::State& st, Setup& s) { replay(st, s, 40, 0); });
    add("TickTabulatedRoundRobin", name, [](benchmark::State& st, Setup& s) { replay(st, s, 40, 1); });
    add("ClosedLoop", name, [](benchmark::State& st, Setup& s) { closedLoop(st, s, 0); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
    add("ClosedLoopTabulated", name, [](benchmark::State& st, Setup& s) { closedLoop(st, s, 40); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  add("Example", "vlip", exampleVlip)->Unit(benchmark::kMillisecond)->Iterations(1);
  add("Example", "five_link", exampleFiveLink)->Unit(benchmark::kMillisecond)->Iterations(1);
  for (const std::string name : {"three_link", "five_link"})
    add("ExampleWalk", name, [name](benchmark::State& st, Setup&) { exampleWalk(st, name); })
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
}

}  // namespace primer_bench
