// five_link_kicks [--help] [--animate[=gif|mp4|html]] [OUT_DIR]: the primed five-link biped (five_link_scenario.hpp, good
// ground, μ = 0.7) kicked in mid-swing: at each kick time t_k in [1.30, 1.50] s the swing knee's
// velocity jumps by v ∈ {1, 2, 3} rad/s toward flexion, toward the knee bound (0.95 rad). The
// same cases run with the governor's state-constraint prediction carrying the output transient
// (PrimerParams::output_transient, the default) and with the steady state alone. Writes
//   OUT/five_link_kicks.csv   t_kick, v, transient, the knee's smallest margin after the kick,
//                             the violation fraction, falls
//   OUT/five_link_kicks.png   the knee's smallest margin against t_kick, both predictions
//   OUT/five_link_kicks_{steady,transient}.gif   with --animate (.mp4 with --animate=mp4): the 3 rad/s kick at 1.40 s, animated
//   OUT/five_link_kicks.html  with --animate=html: the same two runs side by side in a 3D viewer
// and prints one final line: for each prediction, the cases that violate the knee bound, the
// summed depth of those violations, the deepest one and the falls.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "animation.hpp"
#include "example_cli.hpp"
#include "primer/sim/five_link_scenario.hpp"
#include "primer/integrate/csv_log.hpp"

namespace fs = std::filesystem;

namespace {

struct Tally {
  int cases = 0, violating = 0, falls = 0;
  double depth = 0, worst = 0;
};

/// One kicked run, recorded for its animation (animation.hpp).
animation::Run animate(const primer::five_link_scenario::Result& r, bool transient) {
  const primer::Model m = primer::fiveLinkBiped();
  animation::Recorder rec(m, animation::fiveLinkFigure());
  for (const auto& s : r.samples) rec.add(s.t, s.q, s.F, s.u, s.mu, false, s.sigma);
  animation::Style st;
  st.title = std::string("five-link kicked at 1.40 s, ") + (transient ? "transient" : "steady state");
  st.weight = m.totalMass() * -m.gravity.z();
  st.max_thrust = m.thrusters.front().max_thrust;
  st.sigma_range = 0.3;
  st.sigma_names = r.output_names;
  return rec.run(st);
}

}  // namespace

int main(int argc, char** argv) {
  std::string animated;  // the animation's extension (example_cli.hpp)
  const fs::path out = example_cli::outputFolder(
      argc, argv, "five_link_kicks", "the primed five-link biped kicked toward its knee bound, with and without the output transient",
      &animated);
  try {
    const fs::path csv = out / "five_link_kicks.csv";
    primer::CsvLog log(csv.string(), {"t_kick", "v", "transient", "knee_margin", "violation_fraction", "falls"});
    Tally tally[2];
    std::vector<std::pair<std::string, animation::Run>> animations;
    for (int transient = 0; transient < 2; ++transient)
      for (int k = 0; k <= 20; ++k)
        for (double v : {1.0, 2.0, 3.0}) {  // 4 rad/s slips the stance foot at once
          primer::five_link_scenario::Config cfg;
          cfg.mu_patch = cfg.mu_good;  // good ground: the knee bound is what the kick tests
          cfg.t_end = 1.7;
          cfg.kick_time = 1.30 + 0.01 * k;
          cfg.kick_velocity = v;
          cfg.params.output_transient = transient == 1;
          const primer::five_link_scenario::Result r = primer::five_link_scenario::run(cfg);
          if (!animated.empty() && k == 10 && v == 3.0)
            animations.emplace_back(transient ? "transient" : "steady", animate(r, transient == 1));
          const double c = primer::five_link_scenario::smallestConstraint(r, "knee", cfg.kick_time);
          Tally& t = tally[transient];
          ++t.cases;
          t.falls += r.summary.falls;
          if (c < 0) {
            ++t.violating;
            t.depth += c;
            t.worst = std::min(t.worst, c);
          }
          log.row(cfg.kick_time, v, double(transient), c, r.summary.violationFraction(), double(r.summary.falls));
        }
    log.close();
    std::cout << "wrote " << csv.string() << "\n" << std::flush;
    animation::writeRuns(out, "five_link_kicks", animated, animations);

    const fs::path png = out / "five_link_kicks.png";
    if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
      std::cerr << "warning: gnuplot not found, skipping " << png.string() << "\n";
    } else {
      const fs::path gp = out / "five_link_kicks.gp";
      std::ofstream g(gp);
      g << "set terminal pngcairo noenhanced size 1000,600\nset output '" << png.string() << "'\n"
        << "set datafile separator ','\nset grid\nset key outside right\n"
        << "set title 'five-link, primed: swing-knee kick of v rad/s at t_kick; smallest knee margin after it'\n"
        << "set xlabel 't_kick (s)'\nset ylabel 'knee bound margin (rad) (< 0: violated)'\nplot ";
      const char* colour[] = {"#1f77b4", "#ff7f0e", "#2ca02c"};
      for (int i = 0; i < 3; ++i)
        for (int transient = 0; transient < 2; ++transient)
          g << (i || transient ? ", " : "") << "'" << csv.string() << "' every ::1 u ($2==" << i + 1 << " && $3=="
            << transient << " ? $1 : 1/0):4 w p pt " << (transient ? 7 : 6) << " lc rgb '" << colour[i]
            << "' t 'v " << i + 1 << (transient ? ", transient'" : ", steady state'");
      g << ", 0 w l lw 2 lc 'black' notitle\n";
      g.close();
      if (std::system(("gnuplot '" + gp.string() + "'").c_str()) != 0)
        std::cerr << "warning: gnuplot failed, no " << png.string() << "\n";
      else
        std::cout << "wrote " << png.string() << "\n";
    }
    std::printf("five_link_kicks: cases=%d steady_violating=%d steady_depth=%.4f steady_worst=%.4f steady_falls=%d "
                "transient_violating=%d transient_depth=%.4f transient_worst=%.4f transient_falls=%d\n",
                tally[0].cases, tally[0].violating, tally[0].depth, tally[0].worst, tally[0].falls,
                tally[1].violating, tally[1].depth, tally[1].worst, tally[1].falls);
  } catch (const std::exception& e) {
    std::cerr << "five_link_kicks: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
