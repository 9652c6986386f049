#pragma once
// The full control tick: thruster window, IO-linearising law (Section 3's control law, unnumbered) with the
// primer ω (eq 6 (eq:output-dyn)), the
// input saturated at the model's limits, and the primer update (governor). One immutable
// PrimedController, one PrimedControllerData per thread.
#include <algorithm>
#include <functional>

#include "primer/filters/contact_relief.hpp"
#include "primer/governor/primer_update.hpp"
#include "primer/filters/thruster_window.hpp"
#include "primer/model/config.hpp"

namespace primer {

struct PrimedControllerData;

struct PrimedController {
  /// Replaces the primer update (step 3 of controlTick) by another governor, e.g. a comparator
  /// of the benchmarks (compare/scalar_reference_governor.hpp, compare/optim_filters.hpp). It is
  /// called after the IO-linearising control at the tick's state (d.ctrl is filled: θ, θ̇, y,
  /// ẏ, stance dynamics), with the free inputs d.u_free; it must update d.primer.sigma (the
  /// applied offset σ) and return Ok, Infeasible or a fault like primerUpdate does.
  using GovernorOverride = std::function<Status(const PrimedController& c, PrimedControllerData& d,
                                                const Eigen::Ref<const Eigen::VectorXd>& q,
                                                const Eigen::Ref<const Eigen::VectorXd>& dq, double dt)>;

  const Model* model;
  VirtualConstraints vc;
  ControllerGains gains;
  PrimerGovernor governor;
  ThrusterWindow window;
  bool primer_enabled = true;
  bool window_enabled = true;
  /// Empty (the default): the primer (primerUpdate) runs. The default path never touches it
  /// beyond this emptiness test, so it stays allocation-free.
  GovernorOverride governor_override = {};
  /// Thrusters that relieve the contact (contact_relief.hpp) against the governor's stack; empty:
  /// off.
  ContactRelief relief = {};
};

/// Throws InputError (or ModelError for the gait) naming what does not fit: the virtual
/// constraints against the model, the gains and index sets the controller relies on, the
/// governor's gains against the controller's (the governor's σ–ω map and the output transient
/// are built from them), its constraint stack against the model, the thruster window's inputs.
/// PrimedControllerData calls it, so the tick itself has nothing left to throw about.
PRIMER_INLINE void validate(const PrimedController& c);

struct PrimedControllerData {
  HzdData ctrl;       ///< controller workspace (outputs, decoupling matrix; ctrl.u the law's demand)
  HzdData thrust_ws;  ///< thruster-window scratch
  PrimerData primer;
  Eigen::VectorXd u_free, omega;
  Eigen::VectorXd u;  ///< the tick's command: ctrl.u saturated at the model's limits
  int saturated = 0;  ///< inputs the last good tick clamped
  long saturated_ticks = 0;  ///< good ticks with at least one input clamped, since construction
  WindowState window = WindowState::Off;  ///< what the thruster window did in the last tick
  ReliefState relief = ReliefState::Off;  ///< what the contact relief did in the last tick
  ReliefData relief_data;
  Status status = Status::Ok;
  long held_ticks = 0;  ///< ticks that returned Held (the governor or the window could not act)

  PRIMER_INLINE explicit PrimedControllerData(const PrimedController& c);

  /// The zero-dynamics table's nodes: spaced along the window's target orbit when it has one
  /// (OrbitTable::tablePhases: dense where θ̇ is slow), else uniform in s.
  PRIMER_INLINE static std::vector<double> tablePhases(const PrimedController& c);
};

/// One control tick at the measured stance state: writes the command into d.u (the law's demand
/// d.ctrl.u saturated at the model's limits, d.saturated entries clamped) and advances the primer by
/// dt. Never throws, never aborts and never allocates for the built-in constraints: a state of the
/// wrong size or dt <= 0 returns InvalidArgument, a NaN/Inf NonFiniteInput, a numerical failure of
/// the law at this state its Status. On a fault (isFault) d.u and d.primer.sigma keep their last
/// valid values; on Infeasible and Unreachable d.u is this tick's, finite and inside the limits,
/// and σ has moved along the navigation field. Where the law can act but the governor's prediction
/// or the thruster window meets a manifold that is not regular (detail::holdable: lost
/// transversality ahead, a singular decoupling or mass matrix, as a touchdown that DART's sliding
/// impact left going backwards does), the tick does not give up: σ is held, the window gives no
/// thrust, d.u is the law's demand at the held σ, and it returns Held (docs/dart.md, "The held
/// tick"). d.primer.report holds the status, or Held's cause, and the phase θ where it happened
/// (docs/reliability.md). q and dq bind without a copy when they are contiguous (a VectorXd, a
/// segment of one, a Map); any other expression is copied, which allocates.
PRIMER_INLINE Status controlTick(const PrimedController& c, PrimedControllerData& d,
                                const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
                                double dt);

namespace detail {
/// The faults of the governor's prediction or the window that the tick holds through (Held): the
/// manifold at this state is not a regular one (α or the decoupling matrix vanishing, the stance
/// mass matrix singular), which a touchdown far off the gait leaves for a while. A NaN or a bad
/// argument is not held: the tick keeps its last valid command.
inline bool holdable(Status s) {
  return s == Status::LostTransversality || s == Status::SingularDecoupling || s == Status::SingularMassMatrix;
}
}  // namespace detail

#if PRIMER_DEFINITIONS

PRIMER_INLINE void validate(const PrimedController& c) {
  if (!c.model) throw InputError("PrimedController: no model");
  const Model& m = *c.model;
  c.vc.validate(m);
  detail::checkControllerShape(m, c.vc, c.gains, c.vc.size(), m.nu());
  if (!detail::gainsFinite(c.gains)) throw InputError(m.source + ": PrimedController: the gains are not finite");
  const Deformation& d = c.governor.deformation;
  if (d.Kp.rows() != c.gains.Kp.rows() || d.Kp.cols() != c.gains.Kp.cols() || d.Kd.rows() != c.gains.Kd.rows() ||
      d.Kd.cols() != c.gains.Kd.cols() || d.Kp != c.gains.Kp || d.Kd != c.gains.Kd)
    throw InputError(m.source + ": PrimedController: the governor was built with other gains than the controller's "
                     "(build it as PrimerGovernor(stack, gains) with the same ControllerGains)");
  const ConstraintLayout& L = c.governor.constraints.layout();
  if (L.nq != m.nq || L.nu != m.nu() || L.nc != m.nc())
    throw InputError(m.source + ": PrimedController: the constraint stack was built for another model");
  checkWindow(m, c.window, m.nu());
  const int na = int(m.actuators.size());
  for (int k : c.relief.thrusters)
    if (k < na || k >= m.nu())
      throw InputError(m.source + ": contact relief: input " + std::to_string(k) + " is not a thruster");
  const auto checkSwing = [&](bool on, const BodyPoint& p, const char* what) {
    if (on && (p.body < 0 || p.body >= int(m.bodies.size()) || !p.point.allFinite()))
      throw InputError(m.source + ": PrimerGovernor::" + what + ": the swing foot is not a point of this model's bodies "
                       "(take it from the gait's Relabeling)");
  };
  checkSwing(c.governor.impact.enabled, c.governor.impact.swing, "impact");
  checkSwing(c.governor.touchdown.enabled, c.governor.touchdown.swing, "touchdown");
  if (c.governor.touchdown.enabled && !std::isfinite(c.governor.touchdown.height))
    throw InputError(m.source + ": PrimerGovernor::touchdown: the bound's height is not finite (build it with touchdownBound)");
}

PRIMER_INLINE PrimedControllerData::PrimedControllerData(const PrimedController& c)
    : ctrl((validate(c), *c.model), c.vc.size()), thrust_ws(*c.model, c.vc.size()),
      primer(*c.model, c.vc, c.governor, tablePhases(c)), u_free(Eigen::VectorXd::Zero(c.model->nu())),
      omega(Eigen::VectorXd::Zero(c.vc.size())), u(Eigen::VectorXd::Zero(c.model->nu())),
      relief_data(*c.model, c.vc.size(), c.governor.constraints.size()) {}

PRIMER_INLINE std::vector<double> PrimedControllerData::tablePhases(const PrimedController& c) {
  const int nodes = c.governor.params.table_nodes;
  if (nodes <= 0 || c.window.orbit.xi.size() < 2) return {};
  return c.window.orbit.tablePhases(nodes);
}

PRIMER_INLINE Status controlTick(const PrimedController& c, PrimedControllerData& d,
                                const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
                                double dt) {
  const Model& m = *c.model;
  // A fault at the measured state (arguments, window, controller) is this tick's report.
  auto fault = [&](Status s, double th) {
    d.primer.report = PrimerReport{};
    d.primer.report.status = s;
    d.primer.report.phase_at_fault = th;
    return d.status = s;
  };
  if (q.size() != m.nq || dq.size() != m.nq) return fault(Status::InvalidArgument, 0.0);
  if (!detail::allFinite(q) || !detail::allFinite(dq) || !std::isfinite(dt)) return fault(Status::NonFiniteInput, 0.0);
  const double th = c.vc.phase.dot(q);
  if (!(dt > 0)) return fault(Status::InvalidArgument, th);
  const Status values = d.primer.constraint_values.check(c.governor.constraints.size());
  if (values != Status::Ok) return fault(values, th);
  try {  // validate() at construction leaves nothing to throw; a controller changed since is reported
    Status st = Status::Ok, held = Status::Ok;  // held: why the window or the governor could not act
    if (c.window_enabled) {
      const double thd = c.vc.phase.dot(dq);
      detail::copyTransition(d.ctrl, d.thrust_ws);
      st = windowThrust(m, c.vc, c.gains, c.window, d.thrust_ws, th, thd, d.primer.sigma, d.u_free, &d.window);
      if (st != Status::Ok && !detail::holdable(st)) return fault(st, th);
      if (st != Status::Ok) {
        held = st;
        for (int k : c.window.thrusters) d.u_free(k) = 0.0;
      }
    }
    for (int k : c.relief.thrusters)  // the relief starts from the window's thrust, or none
      if (std::find(c.window.thrusters.begin(), c.window.thrusters.end(), k) == c.window.thrusters.end() ||
          !c.window_enabled)
        d.u_free(k) = 0.0;
    d.omega.noalias() = c.governor.deformation.omega_of_sigma * d.primer.sigma;  // eq 7 (eq:deformed-manifold) inverted
    st = ioLinearizingControl(m, c.vc, c.gains, d.ctrl, q, dq, d.omega, d.u_free);
    if (st != Status::Ok) return fault(st, th);
    d.relief = contactRelief(m, c.gains, c.governor.constraints, d.primer.constraint_values, c.relief, d.ctrl,
                             d.relief_data, d.u_free, q, dq);
    if (c.primer_enabled) {
      st = c.governor_override ? c.governor_override(c, d, q, dq, dt)
                               : primerUpdate(m, c.vc, c.gains, c.governor, d.primer, d.ctrl, d.u_free, dt);
      if (isFault(st) && !detail::holdable(st)) return d.status = st;
      if (isFault(st)) held = st;  // σ is still the last tick's; its report says where
    }
    d.u = d.ctrl.u;
    d.saturated = saturate(m, d.u);
    d.saturated_ticks += d.saturated > 0;
    if (held != Status::Ok) {
      if (held != d.primer.report.status) {  // the window's (the governor's report is its own)
        d.primer.report.status = held;
        d.primer.report.phase_at_fault = th;
      }
      ++d.held_ticks;
      return d.status = Status::Held;
    }
    return d.status = st;
  } catch (const std::exception&) {
    return fault(Status::InvalidArgument, th);
  }
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
