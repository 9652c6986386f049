#pragma once
// Umbrella header: everything primer offers, layer by layer.

// Models and dynamics.
#include "primer/model/dynamics.hpp"
#include "primer/model/input_limits.hpp"
#include "primer/model/robots.hpp"
#include "primer/model/stance.hpp"
#include "primer/model/urdf_loader.hpp"

// Hybrid zero dynamics.
#include "primer/hzd/bezier.hpp"
#include "primer/hzd/gait.hpp"
#include "primer/hzd/impact.hpp"
#include "primer/hzd/poincare.hpp"
#include "primer/hzd/transversality.hpp"
#include "primer/hzd/virtual_constraints.hpp"
#include "primer/hzd/vlip_gait.hpp"
#include "primer/hzd/walking_biped.hpp"
#include "primer/hzd/zero_dynamics.hpp"
#include "primer/hzd/zero_dynamics_table.hpp"

// The primer.
#include "primer/governor/constraints.hpp"
#include "primer/governor/deformation.hpp"
#include "primer/governor/primed_controller.hpp"
#include "primer/governor/primer_governor.hpp"
#include "primer/governor/thruster_window.hpp"

// Simulation.
#include "primer/sim/biped_walker.hpp"
#include "primer/sim/contact.hpp"
#include "primer/sim/csv_log.hpp"
#include "primer/sim/hybrid_simulator.hpp"
#include "primer/sim/rk4.hpp"
#include "primer/sim/vlip_walker.hpp"
