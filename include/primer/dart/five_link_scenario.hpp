#pragma once
// The five-link primer scenario (sim/five_link_scenario.hpp) with DART as the plant: the same
// controller (makeController), gait, initial state, μ(t) and told μ, on a ground whose friction
// coefficient follows the scenario's μ(t) under the stance foot. The plant's departures of
// sim/plant.hpp (inertial error, sensor, push) are not applied in DART.
#include <vector>

#include "primer/dart/biped_walker.hpp"
#include "primer/sim/five_link_scenario.hpp"

namespace primer::dart_five_link {

struct Result {
  std::vector<DartSample> samples;
  std::vector<DartStep> steps;
  DartFall fall = DartFall::None;
  double fall_time = 0;
  double slide = 0;  ///< m, the stance foot's total slide
  int touchdowns = 0;
  std::string message;
};

inline Result run(const five_link_scenario::Config& cfg, const DartOptions& opt = {}, bool keep_samples = true) {
  const Model m = fiveLinkBiped();
  const Gait gait = loadGait(modelPath("five_link_gait.txt"), m);
  const PrimedController c = five_link_scenario::makeController(m, gait, cfg);
  DartBipedPlant plant(m, modelPath("five_link_biped.urdf"), gait.relabeling, opt);
  DartBipedWalker walker(c, plant, [&](double t, ConstraintValues& v) { v.friction = cfg.friction(t); });
  if (cfg.mu_told) walker.told = [&](double t, ConstraintValues& v) { v.friction = cfg.mu_told(t); };
  walker.control_dt = cfg.control_dt;
  walker.transition = cfg.transition;
  const Eigen::VectorXd x0 = stateOnManifold(m, gait.vc, gait.vc.theta_plus, cfg.dtheta0_scale * gait.dtheta_plus);
  Result r;
  r.fall = walker.run(x0.head(m.nq), x0.tail(m.nq), cfg.t_end, [&](const DartSample& s) {
    if (keep_samples) r.samples.push_back(s);
  });
  r.fall_time = walker.fallTime();
  r.steps = walker.steps();
  r.slide = walker.slide();
  r.touchdowns = walker.touchdowns();
  r.message = walker.message();
  return r;
}

}  // namespace primer::dart_five_link
