// five_link_walk [--help] [--animate[=gif|mp4|html]] [OUT_DIR]: the RABBIT-like five-link biped walks 20 steps on its shipped HZD
// gait (models/five_link_gait.txt) under the IO-linearising controller; writes
// OUT_DIR/five_link_*.csv and, with gnuplot, joint, phase-portrait and stick-figure plots.
#include "example_cli.hpp"
#include "walk_common.hpp"

int main(int argc, char** argv) {
  std::string animate;  // the animation's extension (example_cli.hpp)
  const std::filesystem::path out =
      example_cli::outputFolder(argc, argv, "five_link_walk", "the five-link biped walks 20 steps on its shipped HZD gait", &animate);
  try {
    const primer::Model m = primer::fiveLinkBiped();
    return walk_example::walk("five_link", m, primer::modelPath("five_link_gait.txt"), animation::fiveLinkFigure(), 20,
                              out, animate);
  } catch (const std::exception& e) {
    std::cerr << "five_link_walk: " << e.what() << "\n";
    return 2;
  }
}
