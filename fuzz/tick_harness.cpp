// The control tick's fuzz harness (tick_harness.hpp): builds each shipped model's controllers once,
// turns the fuzz bytes into a sequence of ticks (states, dt, run-time values) and checks the tick's
// contract after each (docs/reliability.md, "Fuzzing the control tick").
#include "tick_harness.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

#include "primer/control/controller_builder.hpp"
#include "primer/hzd/gait.hpp"
#include "primer/hzd/vlip_gait.hpp"
#include "primer/hzd/zero_dynamics.hpp"
#include "primer/model/input_limits.hpp"
#include "primer/model/robots.hpp"
#include "primer/sim/five_link_scenario.hpp"
#include "primer/sim/vlip_scenario.hpp"

namespace primer_fuzz {

namespace {

using primer::Status;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// The fuzz bytes, read front to back; past the end every byte reads as 0.
class Bytes {
 public:
  Bytes(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  bool done() const { return k_ >= n_; }
  unsigned byte() { return k_ < n_ ? d_[k_++] : 0u; }
  /// In [-1, 1).
  double unit() { return (double(byte()) - 128.0) / 128.0; }
  /// Any bit pattern (little-endian).
  double raw() {
    std::uint64_t b = 0;
    for (int i = 0; i < 8; ++i) b |= std::uint64_t(byte()) << (8 * i);
    double x;
    std::memcpy(&x, &b, sizeof x);
    return x;
  }

 private:
  const std::uint8_t* d_;
  std::size_t n_, k_ = 0;
};

/// Values a state coordinate, a rate or a run-time value should survive.
double special(unsigned b) {
  static const double v[16] = {kNaN,   -kNaN, kInf, -kInf, 1e300, -1e300, std::numeric_limits<double>::max(),
                               -std::numeric_limits<double>::max(), 1e-310, -0.0, 0.0, 1e8, -1e8, 1e15,
                               1000 * M_PI, 2 * M_PI};
  return v[b % 16];
}

/// A controller of the model, built once.
struct Variant {
  const char* name;
  primer::PrimedController c;
};

/// One shipped model with three controllers: 0 its scenario's (or the builder's defaults), 1 the
/// same with the thruster window on, the exact prediction and round-robin sensitivities (and the
/// contact relief on the bipeds), 2 unprimed.
struct Setup {
  TickModel which;
  primer::Model m;
  std::vector<Variant> variants;

  explicit Setup(TickModel w) : which(w), m(load(w)) {
    using namespace primer;
    if (w == TickModel::FiveLink) {
      const Gait gait = loadGait(modelPath("five_link_gait.txt"), m);
      five_link_scenario::Config cfg;
      variants.push_back({"scenario", five_link_scenario::makeController(m, gait, cfg)});
      five_link_scenario::Config win = cfg;
      win.window = true;
      win.params.table_nodes = 0;
      win.params.sensitivity_outputs = 2;
      variants.push_back({"window, exact prediction", five_link_scenario::makeController(m, gait, win)});
      five_link_scenario::Config off = cfg;
      off.primer = false;
      variants.push_back({"unprimed", five_link_scenario::makeController(m, gait, off)});
    } else if (w == TickModel::ThreeLink) {
      const Gait gait = loadGait(modelPath("three_link_gait.txt"), m);
      ControllerOptions o;  // the builder's defaults
      variants.push_back({"builder defaults", buildController(m, gait, o)});
      ControllerOptions win = o;
      win.mu = 0.7;
      win.window = true;
      win.relief_thrusters = {m.thrusters.front().name};
      PrimerParams pp = ruleParams(m, gait.vc, gait.gains, gait.dtheta_plus);
      pp.table_nodes = 0;
      pp.sensitivity_outputs = 1;
      win.params = pp;
      variants.push_back({"window, relief, exact prediction", buildController(m, gait, win)});
      ControllerOptions off = o;
      off.primer = false;
      variants.push_back({"unprimed", buildController(m, gait, off)});
    } else {
      vlip_scenario::Config cfg;
      const VlipGait gait = designVlipGait(m, cfg.gait);
      variants.push_back({"scenario", vlip_scenario::makeController(m, gait, cfg, true)});
      vlip_scenario::Config win = cfg;
      win.window = true;
      win.params.table_nodes = 0;
      win.params.sensitivity_outputs = 1;
      variants.push_back({"window, exact prediction", vlip_scenario::makeController(m, gait, win, true)});
      variants.push_back({"unprimed", vlip_scenario::makeController(m, gait, cfg, false)});
    }
  }
  Setup(const Setup&) = delete;  // the controllers point at m
  Setup& operator=(const Setup&) = delete;

  static primer::Model load(TickModel w) {
    return w == TickModel::FiveLink ? primer::fiveLinkBiped()
                                    : w == TickModel::ThreeLink ? primer::threeLinkBiped() : primer::vlip();
  }
};

const Setup& setup(TickModel w) {
  // Built on first use only: a fuzz target builds its own model's controllers, nothing else.
  static std::unique_ptr<Setup> s[3];
  const int k = int(w);
  if (!s[k]) s[k] = std::make_unique<Setup>(w);
  return *s[k];
}

bool sameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * std::size_t(a.size())) == 0;
}

std::string text(const Eigen::VectorXd& x) {
  std::ostringstream o;
  for (Eigen::Index i = 0; i < x.size(); ++i) o << (i ? " " : "") << x(i);
  return o.str();
}

bool knownStatus(Status s) {
  switch (s) {
    case Status::Ok:
    case Status::NonFiniteInput:
    case Status::SingularMassMatrix:
    case Status::SingularDecoupling:
    case Status::LostTransversality:
    case Status::Infeasible:
    case Status::Unreachable:
    case Status::Held:
    case Status::InvalidArgument:
    case Status::LiftOff:
    case Status::Slip:
    case Status::Diverged:
      return true;
  }
  return false;
}

/// How a state vector departs from its on-manifold base (mode % 8); consumes the mode's bytes.
void perturb(Bytes& in, unsigned mode, Eigen::VectorXd& x) {
  const int n = int(x.size());
  switch (mode % 8) {
    case 0: break;  // on the manifold
    case 1: for (int i = 0; i < n; ++i) x(i) += 0.05 * in.unit(); break;  // a tracking error
    case 2: for (int i = 0; i < n; ++i) x(i) += 0.5 * in.unit(); break;   // a large one
    case 3: for (int i = 0; i < n; ++i) x(i) = 10.0 * in.unit(); break;   // far off, anything
    case 4:  // NaN, Inf, huge, subnormal in some coordinates
      for (int i = 0; i < n; ++i) {
        const unsigned b = in.byte();
        if (b >= 192) x(i) = special(b);
      }
      break;
    case 5: for (int i = 0; i < n; ++i) x(i) = in.raw(); break;  // any bit pattern
    case 6: {  // huge but finite
      const double scale = std::ldexp(1.0, int(in.byte() % 64) * 16);
      for (int i = 0; i < n; ++i) x(i) += scale * in.unit();
      break;
    }
    case 7: {  // one coordinate
      const int i = int(in.byte() % unsigned(n));
      const unsigned b = in.byte();
      x(i) = b < 16 ? special(b) : b < 32 ? in.raw() : x(i) + (double(b) - 144.0) / 16.0;
      break;
    }
  }
}

double timeStep(Bytes& in) {
  const unsigned b = in.byte();
  switch (b % 16) {
    case 0: case 1: case 2: case 3: return 1e-3;  // the 1 kHz loop
    case 4: return 2e-3;
    case 5: return 5e-4;
    case 6: return 0.0;
    case 7: return -1e-3;
    case 8: return kNaN;
    case 9: return kInf;
    case 10: return 1e-12;
    case 11: return std::numeric_limits<double>::denorm_min();
    case 12: return 1.0;
    case 13: return 1e300;
    case 14: return -0.0;
    default: return in.raw();
  }
}

double friction(Bytes& in, double now) {
  const unsigned b = in.byte();
  switch (b % 16) {
    case 0: return 0.7;
    case 1: return 0.3;
    case 2: return 0.2;
    case 3: return 0.0;
    case 4: return 1e-9;
    case 5: return 50.0;
    case 6: return 1e12;
    case 7: return kNaN;
    case 8: return kInf;
    case 9: return -0.1;
    case 10: return -0.0;
    case 11: return in.raw();
    case 12: return double(in.byte()) / 100.0;
    default: return now;
  }
}

/// Changes one run-time offset of the stack (a bound), or all of them.
void offsetChange(Bytes& in, const primer::ConstraintValues& defaults, primer::ConstraintValues& v) {
  const unsigned b = in.byte();
  const int n = int(defaults.offset.size());
  if (n == 0) return;
  const int i = int(in.byte() % unsigned(n));
  if (v.offset.size() != n && b % 8 != 4 && b % 8 != 5) v.offset = defaults.offset;  // after a resize
  switch (b % 8) {
    case 0: v.offset = defaults.offset; break;
    case 1: v.offset(i) = defaults.offset(i) + std::ldexp(in.unit(), int(in.byte() % 16)); break;
    case 2: v.offset(i) = special(in.byte()); break;
    case 3: v.offset(i) = in.raw(); break;
    case 4: v.offset.resize(n - 1); break;  // not one per constraint: InvalidArgument
    case 5: v.offset.resize(n + 1); v.offset.head(n) = defaults.offset; v.offset(n) = 0; break;
    case 6: v.offset(i) = -defaults.offset(i); break;
    default: v.offset(i) = 0.0; break;
  }
}

double transitionLength(Bytes& in) {
  const unsigned b = in.byte();
  switch (b % 8) {
    case 0: return 0.2;
    case 1: return 0.35;
    case 2: return 0.0;
    case 3: return -1.0;
    case 4: return 1e-3;
    case 5: return 5.0;
    case 6: return kNaN;
    default: return 0.05 + double(in.byte()) / 255.0;
  }
}

}  // namespace

const char* tickModelName(TickModel m) {
  switch (m) {
    case TickModel::FiveLink: return "five_link";
    case TickModel::ThreeLink: return "three_link";
    case TickModel::Vlip: return "vlip";
  }
  return "?";
}

std::string runTickInput(TickModel model, const std::uint8_t* data, std::size_t size) {
  using namespace primer;
  const Setup& s = setup(model);
  const Model& m = s.m;
  Bytes in(data, size);
  const Variant& var = s.variants[in.byte() % s.variants.size()];
  const PrimedController& c = var.c;
  PrimedControllerData d(c);  // a fresh workspace per input
  const ConstraintValues defaults = c.governor.constraints.defaults();
  const double max_offset = c.governor.params.max_offset;
  const int n = c.vc.size();
  HzdData ws(m, n);  // the harness's own scratch for the states' bases
  const bool trace = std::getenv("PRIMER_TICK_TRACE") != nullptr;  // one line per tick on stderr
  Eigen::VectorXd q(m.nq), dq(m.nq), sigma_base(n), u_before(m.nu()), sigma_before(n);

  for (int tick = 0; tick < kMaxTicks && !in.done(); ++tick) {
    const unsigned flags = in.byte();
    // Run-time values the caller may change between ticks.
    if (flags & 1u) d.primer.constraint_values.friction = friction(in, d.primer.constraint_values.friction);
    if (flags & 2u) offsetChange(in, defaults, d.primer.constraint_values);
    if (flags & 8u) {  // σ set by the caller, as the tests' replays do, inside the box
      for (int i = 0; i < n; ++i) d.primer.sigma(i) = max_offset * in.unit();
      d.primer.sigma_rate.setZero();
    }
    // The state: a point of the (deformed) manifold at phase s with a multiple of the orbit's θ̇,
    // then departures from it.
    const double sp = -0.25 + 1.5 * double(in.byte()) / 255.0;
    const double th = c.vc.theta_plus + sp * c.vc.phaseSpan();
    double thd = 0, slope = 0;
    c.window.orbit.at(th, thd, slope);
    static const double scales[16] = {1, 1, 1, 1, 0.5, 1.5, 0, -1, 2, 0.9, 1.1, 1e-3, 10, 0.99, 1.01, 1e-9};
    thd *= scales[in.byte() % 16];
    sigma_base = (flags & 16u) && d.primer.sigma.allFinite() ? d.primer.sigma : Eigen::VectorXd::Zero(n);
    ws.zd.q.setZero();
    manifoldState(m, c.vc, ws, th, thd, sigma_base);
    q = ws.zd.q;
    dq = ws.zd.dq;
    for (int k : m.p1) q(k) = dq(k) = 0.0;
    const unsigned modes = in.byte();
    perturb(in, modes & 7u, q);
    perturb(in, modes >> 3, dq);
    const double dt = timeStep(in);
    // A post-impact transition started at this state, as a walker does after a touchdown.
    if ((flags & 4u) && q.allFinite() && dq.allFinite())
      beginTransition(c.vc, d.ctrl, q, dq, d.primer.sigma, transitionLength(in));

    u_before = d.u;
    sigma_before = d.primer.sigma;
    const int saturated_before = d.saturated;
    const long saturated_ticks_before = d.saturated_ticks, held_before = d.held_ticks;
    const Status values = d.primer.constraint_values.check(c.governor.constraints.size());

    const Status st = controlTick(c, d, q, dq, dt);
    if (trace)
      std::fprintf(stderr, "tick %d: s %.3f status %s, mu %g, dt %g, u [%s], sigma [%s]\n", tick, sp, toString(st),
                   d.primer.constraint_values.friction, dt, text(d.u).c_str(), text(d.primer.sigma).c_str());

    std::ostringstream why;  // details for the message
    why.precision(17);
    const auto fail = [&](const char* what) {
      std::ostringstream o;
      o << tickModelName(model) << " (" << var.name << "), tick " << tick << ": " << what << " [status "
        << int(st) << (knownStatus(st) ? std::string(" ") + toString(st) : std::string()) << ", dt " << dt
        << ", mu " << d.primer.constraint_values.friction << "]" << why.str();
      return o.str();
    };
    if (!knownStatus(st)) return fail("the tick returned a value outside enum Status");
    if (d.status != st) return fail("d.status is not the returned status");
    // The arguments' faults come first, with their documented status.
    const bool finite = q.allFinite() && dq.allFinite() && std::isfinite(dt);
    if (!finite && st != Status::NonFiniteInput) return fail("a NaN/Inf in q, dq or dt did not return NonFiniteInput");
    if (finite && !(dt > 0) && st != Status::InvalidArgument) return fail("dt <= 0 did not return InvalidArgument");
    if (finite && dt > 0 && values != Status::Ok && st != values)
      return fail("bad run-time values (mu, offsets) did not return ConstraintValues::check's status");
    if (isFault(st)) {  // the last valid command and σ are kept
      if (!sameBits(d.u, u_before)) return fail("a fault changed d.u");
      if (!sameBits(d.primer.sigma, sigma_before)) return fail("a fault changed sigma");
      if (d.saturated != saturated_before || d.saturated_ticks != saturated_ticks_before)
        return fail("a fault changed the saturation counters");
      if (d.held_ticks != held_before) return fail("a fault counted a held tick");
      continue;
    }
    // Ok, Infeasible, Unreachable, Held: this tick's command, finite and inside the URDF limits.
    if (d.u.size() != m.nu()) return fail("d.u has the wrong size");
    for (int k = 0; k < m.nu(); ++k)
      if (!std::isfinite(d.u(k)) || d.u(k) < inputLower(m, k) || d.u(k) > inputUpper(m, k)) {
        why << " u(" << k << ") = " << d.u(k) << " outside [" << inputLower(m, k) << ", " << inputUpper(m, k) << "]";
        return fail("a non-fault status with u not finite or outside the input limits");
      }
    if (d.primer.sigma.size() != n || !d.primer.sigma.allFinite()) return fail("a non-fault status with sigma not finite");
    if (d.primer.sigma.cwiseAbs().maxCoeff() > max_offset) {  // PrimerParams::max_offset boxes σ
      why << " |sigma| = " << d.primer.sigma.cwiseAbs().maxCoeff();
      return fail("sigma outside the box +-max_offset");
    }
    if (d.saturated < 0 || d.saturated > m.nu() || d.saturated_ticks != saturated_ticks_before + (d.saturated > 0))
      return fail("the saturation counters do not count this tick");
    if (d.held_ticks != held_before + (st == Status::Held)) return fail("held_ticks does not count the held ticks");
    if (st == Status::Held && !sameBits(d.primer.sigma, sigma_before)) {
      why << " cause " << toString(d.primer.report.status);
      return fail("Held moved sigma (the tick documents sigma as held)");
    }
  }
  return {};
}

}  // namespace primer_fuzz
