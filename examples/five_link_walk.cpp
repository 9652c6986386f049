// five_link_walk [--help] [OUT_DIR]: the RABBIT-like five-link biped walks 20 steps on its shipped HZD
// gait (models/five_link_gait.txt) under the IO-linearising controller; writes
// OUT_DIR/five_link_*.csv and, with gnuplot, joint, phase-portrait and stick-figure plots.
#include "example_cli.hpp"
#include "walk_common.hpp"

int main(int argc, char** argv) {
  const std::filesystem::path out =
      example_cli::outputFolder(argc, argv, "five_link_walk", "the five-link biped walks 20 steps on its shipped HZD gait");
  try {
    const primer::Model m = primer::fiveLinkBiped();
    const Eigen::Vector3d o = Eigen::Vector3d::Zero();
    const std::vector<walk_example::Chain> chains = {
        {{"left_tibia", {0, 0, -0.4}}, {"left_tibia", o}, {"left_femur", o}, {"right_tibia", o},
         {"right_tibia", {0, 0, -0.4}}},
        {{"torso", o}, {"torso", {0, 0, 0.63}}}};
    return walk_example::walk("five_link", m, primer::modelPath("five_link_gait.txt"), chains, 20,
                              out);
  } catch (const std::exception& e) {
    std::cerr << "five_link_walk: " << e.what() << "\n";
    return 2;
  }
}
