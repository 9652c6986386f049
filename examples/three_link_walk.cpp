// three_link_walk [--help] [--animate[=gif|mp4|html]] [OUT_DIR]: the Grizzle-Abba-Plestan three-link biped walks 20 steps on its
// shipped HZD gait (models/three_link_gait.txt) under the IO-linearising controller; writes
// OUT_DIR/three_link_*.csv and, with gnuplot, joint, phase-portrait and stick-figure plots.
#include "example_cli.hpp"
#include "walk_common.hpp"

int main(int argc, char** argv) {
  std::string animate;  // the animation's extension (example_cli.hpp)
  const std::filesystem::path out =
      example_cli::outputFolder(argc, argv, "three_link_walk", "the three-link biped walks 20 steps on its shipped HZD gait", &animate);
  try {
    const primer::Model m = primer::threeLinkBiped();
    return walk_example::walk("three_link", m, primer::modelPath("three_link_gait.txt"), animation::threeLinkFigure(), 20,
                              out, animate);
  } catch (const std::exception& e) {
    std::cerr << "three_link_walk: " << e.what() << "\n";
    return 2;
  }
}
