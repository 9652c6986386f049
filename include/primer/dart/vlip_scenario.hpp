#pragma once
// The paper's VLIP scenario (sim/vlip_scenario.hpp) with DART as the plant: the template's
// controller (vlip_scenario::makeController, the gait designVlipGait(m, cfg.gait)), its
// initial state on the gait's manifold at θ⁺, μ(t) and told μ, walking the two-legged VLIP of
// dart/vlip_plant.hpp, whose ground's friction follows cfg.friction(t). The plant's departures
// act in DART: the controller measures through cfg.plant.sensor, cfg.plant.push is an impulse
// DART delivers at the body over one step, and cfg.plant.inertia_error scales the body's mass by
// perturbInertia's factor for it (the template's only inertial parameter: its point mass has no
// centre-of-mass offset or rotational inertia to perturb).
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "primer/dart/vlip_walker.hpp"
#include "primer/sim/vlip_scenario.hpp"

namespace primer::dart_vlip {

using Result = DartWalkResult;

/// The scenario cfg in DART, primed or not, with DART's settings opt and the legs vo.
inline Result run(const vlip_scenario::Config& cfg, bool primed, const DartOptions& opt = {},
                  bool keep_samples = true, const DartVlipOptions& vo = {}) {
  const Model m = vlip();
  const VlipGait gait = designVlipGait(m, cfg.gait);
  const PrimedController c = vlip_scenario::makeController(m, gait, cfg, primed);
  DartVlipPlant plant(m, gait.vc, vo, opt);
  if (cfg.plant.inertia_error > 0) {
    Model perturbed = m;
    perturbInertia(perturbed, cfg.plant.inertia_error, cfg.plant.inertia_seed);
    plant.setBodyMass(perturbed.bodies[std::size_t(m.frame("body").body)].mass);
  }
  const int pendulum = c.governor.constraints.index("pendulum angle");
  const auto world = [&](std::function<double(double)> mu) {
    return [&, mu](double t, ConstraintValues& v) {
      v.friction = mu(t);
      if (cfg.pendulum_bound_deg) v.offset(pendulum) = -cfg.pendulum_bound_deg(t) * M_PI / 180;
    };
  };
  DartVlipWalker walker(c, plant, world([&](double t) { return cfg.friction(t); }));
  if (cfg.mu_told) walker.told = world(cfg.mu_told);
  const Eigen::VectorXd x0 = stateOnManifold(m, gait.vc, gait.vc.theta_plus, gait.dtheta_plus);
  return walkScenario(walker, cfg, x0, keep_samples);
}

}  // namespace primer::dart_vlip
