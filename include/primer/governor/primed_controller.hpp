#pragma once
// The full control tick: thruster window, IO-linearising law (eq 7) with the primer ω (eq 6), and the
// primer update (governor). One immutable PrimedController, one PrimedControllerData per thread.
#include <functional>

#include "primer/governor/primer_governor.hpp"
#include "primer/governor/thruster_window.hpp"

namespace primer {

struct PrimedControllerData;

struct PrimedController {
  /// Replaces the primer update (step 3 of controlTick) by another governor, e.g. a comparator
  /// of the benchmarks (governor/scalar_reference_governor.hpp, bench/optim_filters.hpp). It is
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
};

struct PrimedControllerData {
  HzdData ctrl;       ///< controller workspace (outputs, decoupling matrix, u)
  HzdData thrust_ws;  ///< thruster-window scratch
  PrimerData primer;
  Eigen::VectorXd u_free, omega;
  Status status = Status::Ok;

  explicit PrimedControllerData(const PrimedController& c)
      : ctrl(*c.model, c.vc.size()), thrust_ws(*c.model, c.vc.size()), primer(*c.model, c.vc, c.governor, tablePhases(c)),
        u_free(Eigen::VectorXd::Zero(c.model->nu())), omega(Eigen::VectorXd::Zero(c.vc.size())) {}

  /// The zero-dynamics table's nodes: spaced along the window's target orbit when it has one
  /// (OrbitTable::tablePhases: dense where θ̇ is slow), else uniform in s.
  static std::vector<double> tablePhases(const PrimedController& c) {
    const int nodes = c.governor.params.table_nodes;
    if (nodes <= 0 || c.window.orbit.xi.size() < 2) return {};
    return c.window.orbit.tablePhases(nodes);
  }
};

/// One control tick at the measured stance state: writes the input into d.ctrl.u and advances the
/// primer by dt. Never allocates for the built-in constraints; failures come back as a Status
/// (the input is then the last valid one and the primer holds its value), and d.primer.report
/// holds the status and the phase θ where it happened (docs/reliability.md).
template <class D1, class D2>
Status controlTick(const PrimedController& c, PrimedControllerData& d, const Eigen::MatrixBase<D1>& q,
                   const Eigen::MatrixBase<D2>& dq, double dt) {
  const Model& m = *c.model;
  if (!detail::allFinite(q) || !detail::allFinite(dq) || !std::isfinite(dt)) return d.status = Status::NonFiniteInput;
  Status st = Status::Ok;
  const double th = c.vc.phase.dot(q);
  // A fault at the measured state (window, controller) is this tick's report, at this state's θ.
  auto fault = [&](Status s) {
    d.primer.report = PrimerReport{};
    d.primer.report.status = s;
    d.primer.report.phase_at_fault = th;
    return d.status = s;
  };
  if (c.window_enabled) {
    const double thd = c.vc.phase.dot(dq);
    st = windowThrust(m, c.vc, c.gains, c.window, d.thrust_ws, th, thd, d.primer.sigma, d.u_free);
    if (st != Status::Ok) return fault(st);
  }
  d.omega.noalias() = c.governor.deformation.omega_of_sigma * d.primer.sigma;  // eq 11 inverted
  st = ioLinearizingControl(m, c.vc, c.gains, d.ctrl, q, dq, d.omega, d.u_free);
  if (st != Status::Ok) return fault(st);
  if (!c.primer_enabled) return d.status = Status::Ok;
  return d.status = c.governor_override ? c.governor_override(c, d, q, dq, dt)
                                        : primerUpdate(m, c.vc, c.gains, c.governor, d.primer, d.ctrl, d.u_free, dt);
}

}  // namespace primer
