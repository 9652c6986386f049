// primer_instructions: the machine instructions of the primer tick and of the closed loop, which
// the host's load does not move (docs/benchmarks.md; tools/bench.sh --instructions runs it under
// callgrind, whose "Collected" line is the count):
//
//   valgrind --tool=callgrind --instr-atstart=no primer_instructions tick MODEL [PASSES]
//     BM_TickTabulated_<MODEL>'s replayed ticks (replayStates, tests/controller_setups.hpp: the zero-dynamics
//     table with 40 nodes, the governor's σ carried from tick to tick), once to fill the table,
//     then PASSES times (default 3) counted; prints the ticks counted and the node evaluations
//     per tick.
//   valgrind --tool=callgrind --instr-atstart=no primer_instructions closed-loop MODEL
//     BM_ClosedLoopTabulated_<MODEL>: 3 s of the bench's closed loop with the table, counted;
//     prints the simulated seconds.
//   valgrind --tool=callgrind --instr-atstart=no primer_instructions stance MODEL
//     stanceDynamics on 64 stance states, 10 passes counted (MODEL: five_link, its tick's states;
//     harpy and harpy_tree, bench/spatial_states.hpp: the Harpy-class biped with and without its
//     loop closures); prints the calls counted.
//   valgrind --tool=callgrind --instr-atstart=no primer_instructions template harpy
//     the Harpy-class biped's law through the VLIP template (docs/harpy.md): taskSpaceOutputs,
//     templateReference, templateThrust (the speed and heading loops: the thrusters' pitch
//     references and their sum as an input row) and taskSpaceInput, on the first
//     state of the walk and 63 nearby closed states, 10 passes counted; prints the calls counted.
//
// Run natively it prints the wall time as well (and callgrind's macros do nothing).
#include <chrono>
#include <cstdlib>
#include <iostream>

#include "controller_setups.hpp"
#include "primer/control/template_controller.hpp"
#include "primer/hzd/harpy_template.hpp"
#include "primer/model/robots.hpp"
#include "spatial_states.hpp"

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#else  // the count needs Debian's valgrind package (tools/bench.sh --instructions installs it)
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#define PRIMER_NO_CALLGRIND
#endif

namespace {

using namespace primer_bench;

[[noreturn]] void fail(const std::string& what) {
  std::cerr << "primer_instructions: " << what << "\n";
  std::exit(1);
}

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void tick(const Setup& s, int passes) {
  const std::vector<TickState>& states = replayStates(s);  // recorded with the setup's controller
  primer::PrimedController c = s.c();
  c.governor.params.table_nodes = 40;  // as BM_TickTabulated
  primer::PrimedControllerData d(c);
  const auto run = [&] {
    for (const TickState& t : states) {
      const primer::Status st = replayTick(s, c, d, t);
      if (st != primer::Status::Ok && st != primer::Status::Infeasible)
        fail(s.name + ": control tick failed: " + primer::toString(st));
    }
  };
  run();  // fills the table: the count is of a running controller, not of its first step
  const long evaluations0 = d.primer.table.nodeEvaluations();
  const auto t0 = std::chrono::steady_clock::now();
  CALLGRIND_START_INSTRUMENTATION;
  for (int p = 0; p < passes; ++p) run();
  CALLGRIND_STOP_INSTRUMENTATION;
  const double wall = since(t0);
  const long ticks = long(states.size()) * passes;
  std::cout << s.name << " ticks " << ticks << " node_evaluations_per_tick "
            << double(d.primer.table.nodeEvaluations() - evaluations0) / double(ticks) << " ns_per_tick "
            << 1e9 * wall / double(ticks) << "\n";
}

void closedLoop(Setup& s) {
  s.c().governor.params.table_nodes = 40;  // as BM_ClosedLoopTabulated
  ClosedLoop loop(s);
  const auto t0 = std::chrono::steady_clock::now();
  CALLGRIND_START_INSTRUMENTATION;
  const primer::SimResult r = runClosedLoop(loop, 3.0);
  CALLGRIND_STOP_INSTRUMENTATION;
  const double wall = since(t0);
  if (r.status != primer::Status::Ok) fail(s.name + ": closed loop stopped: " + r.message);
  std::cout << s.name << " simulated_s " << r.t << " steps " << loop.steps << " sim_s_per_wall_s " << r.t / wall
            << "\n";
}

void stance(const std::string& name) {
  std::vector<SpatialState> states;
  const primer::Model* m = nullptr;
  primer::Model five;
  if (name == "five_link") {
    const Setup s = makeSetup(name);
    five = s.m();
    m = &five;
    for (const TickState& t : replayStates(s))
      if (states.size() < 64) states.emplace_back(t.q, t.dq);
  } else {
    m = &spatialModel(name);
    states = spatialStates();
  }
  primer::Data<double> d(*m);
  const auto t0 = std::chrono::steady_clock::now();
  CALLGRIND_START_INSTRUMENTATION;
  for (int p = 0; p < 10; ++p)
    for (const SpatialState& x : states)
      if (primer::stanceDynamics(*m, d, x.first, x.second) != primer::Status::Ok) fail(name + ": stance dynamics failed");
  CALLGRIND_STOP_INSTRUMENTATION;
  const double wall = since(t0);
  const long calls = 10 * long(states.size());
  std::cout << name << " calls " << calls << " ns_per_call " << 1e9 * wall / double(calls) << "\n";
}

void templateLaw() {
  using namespace primer;
  const HarpyTemplate h;  // harpy_template_walk's gait
  const Model& m = h.model;
  const Eigen::VectorXd &q0 = h.q, &qd0 = h.qd;
  std::vector<SpatialState> states;
  Data<double> d(m);
  for (int k = 0; k < 64; ++k) {  // deterministic nearby states, the loops closed
    Eigen::VectorXd q = q0, qd = qd0;
    for (int i = 0; i < m.nq; ++i) {
      q(i) += 0.01 * std::sin(1.7 * k + 0.9 * i);
      qd(i) += 0.1 * std::cos(1.3 * k + 0.7 * i);
    }
    for (int i : m.p1) q(i) = qd(i) = 0;
    q = closeLoops(m, q);
    projectOntoLoops(m, d, q, qd);
    states.emplace_back(q, qd);
  }
  TemplateController c(m, h.embedding, h.gait, h.relabeling);  // the tick of both walkers, pinned and DART
  if (c.beginStep(q0, qd0) != Status::Ok) fail("template controller: no step start");
  const auto t0 = std::chrono::steady_clock::now();
  CALLGRIND_START_INSTRUMENTATION;
  for (int p = 0; p < 10; ++p)
    for (const SpatialState& x : states) {
      const Status st = c.tick(x.first, x.second);
      if (st != Status::Ok) fail(std::string("template law failed: ") + toString(st));
    }
  CALLGRIND_STOP_INSTRUMENTATION;
  const double wall = since(t0);
  const long calls = 10 * long(states.size());
  std::cout << "harpy_template calls " << calls << " ns_per_call " << 1e9 * wall / double(calls) << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::string usage = "usage: primer_instructions tick MODEL [PASSES] | closed-loop MODEL "
                            "(MODEL: vlip, three_link, five_link) | stance MODEL (five_link, harpy, harpy_tree) | "
                            "template harpy";
  if (argc < 3) fail(usage);
  const std::string what = argv[1], name = argv[2];
  if (what == "stance" && argc == 3 && (name == "five_link" || name == "harpy" || name == "harpy_tree")) {
    stance(name);
    return 0;
  }
  if (what == "template" && argc == 3 && name == "harpy") {
    templateLaw();
    return 0;
  }
  if (name != "vlip" && name != "three_link" && name != "five_link") fail("unknown model '" + name + "'; " + usage);
  int passes = 3;
  if (what == "tick" && argc == 4) passes = std::atoi(argv[3]);
  if (!((what == "tick" && argc <= 4 && passes > 0) || (what == "closed-loop" && argc == 3))) fail(usage);
#ifdef PRIMER_NO_CALLGRIND
  std::cerr << "primer_instructions: built without valgrind/callgrind.h; callgrind collects nothing\n";
#endif
  Setup s = makeSetup(name);
  if (what == "tick") tick(s, passes);
  else closedLoop(s);
  return 0;
}
