#pragma once
// The Harpy-class robot's (model/robots.hpp, harpy()) pieces for walking through the template,
// one definition for the examples, tests, benchmarks and Python: its left/right relabelling, its
// embedding (template_embedding.hpp), the gait its documents walk and a first state on a gait.
#include <string>
#include <utility>
#include <vector>

#include "primer/hzd/impact.hpp"
#include "primer/hzd/template_gait.hpp"
#include "primer/model/robots.hpp"

namespace primer {

/// The contact point on each foot link of harpy.urdf (the foot sphere's lowest point).
inline Eigen::Vector3d harpySole() { return Eigen::Vector3d(0, 0, -0.027); }

/// Left and right swap (hip roll, hip pitch, knee, tarsus, thruster pitch); the hip rolls change
/// sign in the mirror; the swing foot is the right one.
inline Relabeling harpyRelabeling(const Model& m) {
  std::vector<std::pair<std::string, std::string>> swaps;
  for (const char* j : {"hip_roll", "hip_pitch", "knee", "tarsus", "thruster_pitch"})
    swaps.push_back({std::string("left_") + j, std::string("right_") + j});
  return Relabeling::make(m, swaps, {"left_hip_roll", "right_hip_roll"}, "right_foot", harpySole());
}

/// The torso (its yaw held or left to the thrusters' heading loop), the right foot and both
/// thrusters' pitch joints.
inline TemplateEmbedding harpyEmbedding(const Model& m, bool yaw_held = false) {
  return makeTemplateEmbedding(m, EmbeddingOptions{"torso", yaw_held, {{"right_foot", harpySole()}},
                                                   {"left_thruster_pitch", "right_thruster_pitch"}});
}

/// The gait docs/harpy.md walks: height 0.5 m, lateral distance 0.05 m, 0.25 m/s, 0.35 s steps,
/// Bezier degree 10, the thrusters carrying 30 % of the weight.
inline TemplateGait harpyGait(const Model& m, const Model& vlip) {
  TemplateGaitSpec spec;
  spec.vlip = {0.5, 0.05, 0.25, 0.35, 10};  // height, lateral, speed, step time, Bezier degree
  return designTemplateGait(vlip, m, spec);
}

/// The gait's first state (templateInitialState) from the closed configuration with both knees at 0.3 rad.
inline void harpyFirstState(const Model& m, const TemplateEmbedding& e, const TemplateGait& g, Eigen::VectorXd& q,
                            Eigen::VectorXd& qd) {
  Eigen::VectorXd guess = Eigen::Map<const Eigen::VectorXd>(m.closed_configuration.data(), m.nq);
  guess(m.coordinate("left_knee")) = guess(m.coordinate("right_knee")) = 0.3;
  templateInitialState(m, e, g, guess, q, qd);
}

/// What a walk of harpy() through its template starts from: the model, its relabelling and
/// embedding (the torso's yaw left to the thrusters), harpyGait and its first state. A controller
/// keeps references to its members: keep it where it was built.
struct HarpyTemplate {
  Model model = harpy();
  Relabeling relabeling = harpyRelabeling(model);
  TemplateEmbedding embedding = harpyEmbedding(model);
  TemplateGait gait = harpyGait(model, vlip());
  Eigen::VectorXd q, qd;
  HarpyTemplate() { harpyFirstState(model, embedding, gait, q, qd); }
};

}  // namespace primer
