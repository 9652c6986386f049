// The control tick does not allocate: controller and workspace are built outside, then
// controlTick runs repeatedly on realistic states (tests/controller_setups.hpp: every phase of the step,
// tracking errors, deformations, good and low-friction ground) for the VLIP and both bipeds with
// heap allocation forbidden. Two independent detectors:
//   - Eigen's EIGEN_RUNTIME_NO_MALLOC check (any Eigen heap allocation asserts; the assertion is
//     turned into an exception below so the test reports where it happened), and
//   - a replaced global operator new that counts allocations while the tick runs (std::vector
//     growth, std::function, std::string, ...).
// Asserts stay active in Release: NDEBUG is undefined before any include.
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC
#include <cstdlib>
#include <new>
#include <stdexcept>

namespace {
struct EigenAssertion : std::logic_error {
  using std::logic_error::logic_error;
};
}  // namespace
#define eigen_assert(x)                                                                     \
  do {                                                                                      \
    if (!(x)) throw EigenAssertion("Eigen assertion failed: " #x " (" __FILE__ ":" EIGEN_NM_STR(__LINE__) ")"); \
  } while (false)
#define EIGEN_NM_STR2(x) #x
#define EIGEN_NM_STR(x) EIGEN_NM_STR2(x)

#include <catch2/catch.hpp>

#include <atomic>
#include <limits>

#include "controller_setups.hpp"
#include "primer/control/template_controller.hpp"
#include "primer/hzd/harpy_template.hpp"
#include "primer/hzd/task_space_law.hpp"
#include "primer/hzd/thrust_map.hpp"
#include "primer/model/robots.hpp"
#include "primer/model/stance.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
// PRIMER_NO_MALLOC_TRAP=1: stop at the first counted allocation (run under gdb for its stack).
const bool g_trap = std::getenv("PRIMER_NO_MALLOC_TRAP") != nullptr;
void counted() {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (g_trap) __builtin_trap();
}
}  // namespace

// The replacements pair malloc with free by design; GCC's -Wmismatched-new-delete cannot see that
// operator new is replaced too.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) counted();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) counted();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// The nothrow forms too (Catch2 uses them): every form a delete below can receive must come from
// malloc, or AddressSanitizer reports an alloc-dealloc mismatch.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) counted();
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) counted();
  return std::malloc(n ? n : 1);
}
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace {

/// Forbids heap allocation (Eigen's check and the operator-new counter) for its lifetime.
struct NoMalloc {
  NoMalloc() {
    g_allocations = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    g_counting = true;
  }
  ~NoMalloc() {
    g_counting = false;
    Eigen::internal::set_is_malloc_allowed(true);
  }
};

/// With `touchdown`, each tick follows a touchdown off the manifold: the state's outputs moved
/// and a post-impact transition begun from it (beginTransition, also inside the guard).
void checkTicks(const std::string& name, int sensitivity_outputs = 0, int table_nodes = 0, bool touchdown = false) {
  using namespace primer;
  INFO(name);
  const primer_bench::Setup s = primer_bench::makeSetup(name, 24);
  s.c().governor.params.sensitivity_outputs = sensitivity_outputs;
  s.c().governor.params.table_nodes = table_nodes;
  PrimedControllerData d(s.c());
  const VirtualConstraints& vc = s.c().vc;
  Eigen::VectorXd q = s.states[0].q, dq = s.states[0].dq;
  const auto touch = [&](const primer_bench::TickState& t, std::size_t k) {  // no allocation
    q = t.q;
    dq = t.dq;
    if (!touchdown) return;
    for (int i = 0; i < vc.size(); ++i) {
      q(vc.outputs[std::size_t(i)]) += 0.01 * std::cos(1.0 + 2 * i + double(k));
      dq(vc.outputs[std::size_t(i)]) += 0.1 * std::sin(2.0 + 3 * i + double(k));
    }
    beginTransition(vc, d.ctrl, q, dq, d.primer.sigma, 0.2);
  };
  int ok = 0, infeasible = 0, tabulated = 0;
  // Warm-up outside the guard: nothing in the tick may rely on it, but a failure here is a
  // controller problem, not an allocation.
  for (std::size_t k = 0; k < s.states.size(); ++k) {
    touch(primer_bench::prepare(s, s.c(), d, k), k);
    const Status st = controlTick(s.c(), d, q, dq, s.control_dt);
    REQUIRE((st == Status::Ok || st == Status::Infeasible));
  }
  for (int rep = 0; rep < 3; ++rep)
    for (std::size_t k = 0; k < s.states.size(); ++k) {
      const auto& t = primer_bench::prepare(s, s.c(), d, k);
      Status st = Status::Ok;
      long allocations = 0;
      std::string eigen_error;
      {
        NoMalloc guard;
        try {
          touch(t, k);
          st = controlTick(s.c(), d, q, dq, s.control_dt);
          st = controlTick(s.c(), d, q, dq, s.control_dt);  // and with the updated σ
        } catch (const EigenAssertion& e) {
          eigen_error = e.what();
        }
        allocations = g_allocations;
      }
      INFO("state " << k << ", repetition " << rep);
      REQUIRE(eigen_error == "");
      REQUIRE(allocations == 0);
      ok += st == Status::Ok;
      infeasible += st == Status::Infeasible;
      tabulated += d.primer.report.tabulated;
    }
  CHECK(ok + infeasible == 3 * int(s.states.size()));
  CHECK(ok > 0);
  if (table_nodes > 0) CHECK(tabulated == ok + infeasible);  // the table served them, transitions too
}

}  // namespace

TEST_CASE("The detectors work: an Eigen allocation and an operator new are caught", "[no_malloc]") {
  std::string eigen_error;
  long allocations = 0;
  {
    NoMalloc guard;
    try {
      Eigen::VectorXd v(100);
      v.setZero();
    } catch (const EigenAssertion& e) {
      eigen_error = e.what();
    }
  }
  {
    NoMalloc guard;
    int* volatile p = new int(3);
    delete p;
    allocations = g_allocations;
  }
  CHECK(!eigen_error.empty());
  CHECK(allocations == 1);
}

TEST_CASE("controlTick does not allocate: VLIP", "[no_malloc]") { checkTicks("vlip"); }
TEST_CASE("controlTick does not allocate: three-link biped", "[no_malloc]") { checkTicks("three_link"); }
TEST_CASE("controlTick does not allocate: five-link biped", "[no_malloc]") { checkTicks("five_link"); }
TEST_CASE("controlTick does not allocate: five-link biped, round-robin sensitivities", "[no_malloc]") {
  checkTicks("five_link", 1);
}
// The zero-dynamics table: σ jumps between the states, so nodes are created and re-evaluated
// inside the guarded ticks (and the table's failures fall back to the exact path).
TEST_CASE("controlTick does not allocate: VLIP, tabulated zero dynamics", "[no_malloc]") { checkTicks("vlip", 0, 40); }
TEST_CASE("controlTick does not allocate: five-link biped, tabulated zero dynamics", "[no_malloc]") {
  checkTicks("five_link", 0, 40);
}
// After touchdowns: a new post-impact transition every tick, so the transition's table forgets
// and re-makes its nodes inside the guard.
TEST_CASE("controlTick does not allocate: VLIP, tabulated, after touchdowns", "[no_malloc]") {
  checkTicks("vlip", 0, 64, true);
}
TEST_CASE("controlTick does not allocate: five-link biped, tabulated, after touchdowns", "[no_malloc]") {
  checkTicks("five_link", 0, 40, true);
}

TEST_CASE("The stance dynamics with loop closures do not allocate: Harpy", "[no_malloc]") {
  using namespace primer;
  const Model m = harpy();
  Data<double> d(m);
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(m.closed_configuration.data(), m.nq);
  const Eigen::VectorXd qd = Eigen::VectorXd::LinSpaced(m.nq, -0.5, 0.5), u = Eigen::VectorXd::Ones(m.nu());
  Status a = Status::Ok, b = Status::Ok;
  long allocations = 0;
  {
    NoMalloc guard;
    a = stanceDynamics(m, d, q, qd);
    b = stanceAcceleration(m, d, q, qd, u);
    allocations = g_allocations;
  }
  CHECK(a == Status::Ok);
  CHECK(b == Status::Ok);
  CHECK(allocations == 0);
}

TEST_CASE("The template embedding, the task-space law and the thrust map do not allocate: Harpy", "[no_malloc]") {
  using namespace primer;
  const Model m = harpy();
  const TemplateEmbedding e = makeTemplateEmbedding(
      m, EmbeddingOptions{"torso", true, {{"right_foot", Eigen::Vector3d(0, 0, -0.027)}},
                          {"left_thruster_pitch", "right_thruster_pitch"}});
  const ThrustMap map = makeThrustMap(m, "torso");
  TaskLawData w(m, e);
  ThrustSplit split(2);
  OutputReference ref(e.size());
  const Eigen::MatrixXd Kp = 400 * Eigen::MatrixXd::Identity(e.size(), e.size()), Kd = 40 * Kp / 400;
  Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(m.closed_configuration.data(), m.nq);
  q(m.coordinate("left_thruster_pitch")) = q(m.coordinate("right_thruster_pitch")) = 0.4;
  const Eigen::VectorXd qd = Eigen::VectorXd::LinSpaced(m.nq, -0.5, 0.5);
  Eigen::VectorXd u(m.nu());
  const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d F(10, 3, 20);
  Status a = Status::Ok, b = Status::Ok;
  long allocations = 0;
  {
    NoMalloc guard;
    a = taskSpaceControl(m, e, w, ref, Kp, Kd, q, qd, u);
    b = splitThrust(m, map, R, F, split);
    allocations = g_allocations;
  }
  CHECK(a == Status::Ok);
  CHECK(b == Status::Ok);
  CHECK(allocations == 0);
}

TEST_CASE("The template controller's tick does not allocate: Harpy, the thrusters' loops on", "[no_malloc]") {
  using namespace primer;
  const HarpyTemplate h;
  const Eigen::VectorXd &q = h.q, &qd = h.qd;
  TemplateController c(h.model, h.embedding, h.gait, h.relabeling);
  Status a = Status::Ok, b = Status::Ok, bad = Status::Ok;
  Eigen::VectorXd nan = qd;
  nan(0) = std::numeric_limits<double>::quiet_NaN();
  long allocations = 0;
  {
    NoMalloc guard;
    a = c.beginStep(q, qd);
    b = c.tick(q, qd);
    bad = c.tick(q, nan);
    allocations = g_allocations;
  }
  CHECK(a == Status::Ok);
  CHECK(b == Status::Ok);
  CHECK(bad != Status::Ok);
  CHECK(c.input().allFinite());  // a fault keeps the last valid input
  CHECK(allocations == 0);
}
