// five_link_walk [OUT_DIR]: the RABBIT-like five-link biped walks 20 steps on its shipped HZD
// gait (models/five_link_gait.txt) under the IO-linearising controller; writes
// OUT_DIR/five_link_*.csv and, with gnuplot, joint, phase-portrait and stick-figure plots.
#include "walk_common.hpp"

int main(int argc, char** argv) {
  try {
    const primer::Model m = primer::fiveLinkBiped();
    const Eigen::Vector3d o = Eigen::Vector3d::Zero();
    const std::vector<walk_example::Chain> chains = {
        {{"left_tibia", {0, 0, -0.4}}, {"left_tibia", o}, {"left_femur", o}, {"right_tibia", o},
         {"right_tibia", {0, 0, -0.4}}},
        {{"torso", o}, {"torso", {0, 0, 0.63}}}};
    return walk_example::walk("five_link", m, primer::modelPath("five_link_gait.txt"), chains, 20,
                              argc > 1 ? argv[1] : "out");
  } catch (const std::exception& e) {
    std::cerr << "five_link_walk: " << e.what() << "\n";
    return 2;
  }
}
