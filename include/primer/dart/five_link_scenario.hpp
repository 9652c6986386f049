#pragma once
// The five-link primer scenario (sim/five_link_scenario.hpp) with DART as the plant: the same
// controller (makeController), gait, initial state, μ(t) and told μ, on a ground whose friction
// coefficient follows the scenario's μ(t) under the stance foot (and cfg.forced_sigma, if set,
// imposes σ(s) before each tick with the governor off). The plant's departures (cfg.plant) act in
// DART: its bodies take the perturbed inertias, the controller measures through the sensor, and
// the push is an impulse DART delivers over one step.
#include <vector>

#include "primer/dart/biped_walker.hpp"
#include "primer/sim/five_link_scenario.hpp"

namespace primer::dart_five_link {

using Result = DartWalkResult;

inline Result run(const five_link_scenario::Config& cfg, const DartOptions& opt = {}, bool keep_samples = true) {
  const Model m = fiveLinkBiped();
  const Gait gait = loadGait(modelPath("five_link_gait.txt"), m);
  const PrimedController c = five_link_scenario::makeController(m, gait, cfg);
  DartBipedPlant plant(m, modelPath("five_link_biped.urdf"), gait.relabeling, opt);
  if (cfg.plant.inertia_error > 0) {
    Model perturbed = m;
    perturbInertia(perturbed, cfg.plant.inertia_error, cfg.plant.inertia_seed);
    plant.setInertias(perturbed);
  }
  DartBipedWalker walker(c, plant, [&](double t, ConstraintValues& v) { v.friction = cfg.friction(t); });
  if (cfg.mu_told) walker.told = [&](double t, ConstraintValues& v) { v.friction = cfg.mu_told(t); };
  if (cfg.forced_sigma) walker.before_tick = [&](double s, PrimedControllerData& d) { cfg.forced_sigma(s, d.primer.sigma); };
  const Eigen::VectorXd x0 = stateOnManifold(m, gait.vc, gait.vc.theta_plus, cfg.dtheta0_scale * gait.dtheta_plus);
  return walkScenario(walker, cfg, x0, keep_samples);
}

}  // namespace primer::dart_five_link
