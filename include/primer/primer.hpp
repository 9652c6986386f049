#pragma once
// Umbrella header: everything primer offers, layer by layer. It is the slowest way in: a program
// that includes only the headers it uses compiles in a fraction of the time (README, "Build").

// The robot: models, kinematics, dynamics, limits.
#include "primer/model/christoffel.hpp"
#include "primer/model/dynamics.hpp"
#include "primer/model/input_limits.hpp"
#include "primer/model/robots.hpp"
#include "primer/model/stance.hpp"
#include "primer/model/urdf_loader.hpp"

// Integrators and logs.
#include "primer/integrate/csv_log.hpp"
#include "primer/integrate/hybrid_simulator.hpp"
#include "primer/integrate/rk4.hpp"

// Hybrid zero dynamics.
#include "primer/hzd/bezier.hpp"
#include "primer/hzd/biped_step.hpp"
#include "primer/hzd/closed_loop.hpp"
#include "primer/hzd/gait.hpp"
#include "primer/hzd/gait_report.hpp"
#include "primer/hzd/impact.hpp"
#include "primer/hzd/impact_invariance.hpp"
#include "primer/hzd/orbit_table.hpp"
#include "primer/hzd/poincare.hpp"
#include "primer/hzd/relabel_check.hpp"
#include "primer/hzd/task_space_law.hpp"
#include "primer/hzd/template_gait.hpp"
#include "primer/hzd/harpy_template.hpp"
#include "primer/hzd/thrust_map.hpp"
#include "primer/hzd/template_thrust.hpp"
#include "primer/hzd/template_embedding.hpp"
#include "primer/hzd/transversality.hpp"
#include "primer/hzd/virtual_constraints.hpp"
#include "primer/hzd/vlip_gait.hpp"
#include "primer/hzd/zero_dynamics.hpp"
#include "primer/hzd/zero_dynamics_map.hpp"
#include "primer/hzd/zero_dynamics_table.hpp"

// The primer: the σ update (governor/), the tick's filters on u (filters/), the control tick and
// its builder (control/).
#include "primer/governor/constraints.hpp"
#include "primer/governor/deformation.hpp"
#include "primer/governor/primer_update.hpp"
#include "primer/filters/contact_relief.hpp"
#include "primer/filters/thruster_window.hpp"
#include "primer/control/controller_builder.hpp"
#include "primer/control/primed_controller.hpp"
#include "primer/control/template_controller.hpp"

// Comparators (compare/optim_filters.hpp needs NLopt and is not included here).
#include "primer/compare/scalar_reference_governor.hpp"

// Walkers and scenarios.
#include "primer/sim/biped_walker.hpp"
#include "primer/sim/contact.hpp"
#include "primer/sim/five_link_scenario.hpp"
#include "primer/sim/template_walker.hpp"
#include "primer/sim/template_poincare.hpp"
#include "primer/sim/vlip_scenario.hpp"
#include "primer/sim/vlip_walker.hpp"
