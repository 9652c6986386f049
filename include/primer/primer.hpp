#pragma once
// Umbrella header: everything primer offers.
#include "primer/model/dynamics.hpp"
#include "primer/model/robots.hpp"
#include "primer/model/stance.hpp"
#include "primer/model/urdf_loader.hpp"
#include "primer/sim/rk4.hpp"
#include "primer/hzd/bezier.hpp"
#include "primer/hzd/impact.hpp"
#include "primer/hzd/virtual_constraints.hpp"
#include "primer/hzd/zero_dynamics.hpp"
