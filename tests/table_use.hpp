#pragma once
// A governor hook (PrimedController::governor_override) that runs the primer's own primerUpdate
// and counts what its zero-dynamics tables did: for the scenario tests of the table.
#include "primer/control/primed_controller.hpp"

namespace primer::test {

struct TableUse {
  long ticks = 0, tabulated = 0, evaluations = 0;  ///< evaluations: both tables' rigid-body evaluations
  long transition = 0, tabulated_transition = 0;   ///< ticks during a post-impact transition

  /// The hook; it refers to this counter, which must outlive the run.
  PrimedController::GovernorOverride hook() {
    return [this](const PrimedController& c, PrimedControllerData& d, const Eigen::Ref<const Eigen::VectorXd>&,
                  const Eigen::Ref<const Eigen::VectorXd>&, double dt) {
      const auto count = [&] { return d.primer.table.nodeEvaluations() + d.primer.transition_table.nodeEvaluations(); };
      const long e0 = count();
      const Status st = primerUpdate(*c.model, c.vc, c.gains, c.governor, d.primer, d.ctrl, d.u_free, dt);
      ++ticks;
      tabulated += d.primer.report.tabulated;
      if (d.ctrl.outputs.transition.active(d.ctrl.outputs.s)) {
        ++transition;
        tabulated_transition += d.primer.report.tabulated;
      }
      evaluations += count() - e0;
      return st;
    };
  }
  double evaluationsPerTick() const { return ticks ? double(evaluations) / double(ticks) : 0.0; }
};

}  // namespace primer::test
