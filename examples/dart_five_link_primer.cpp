// dart_five_link_primer [--help] [--animate[=gif|mp4|html]] [DART's flags (dart/options.hpp)] [--mu-floor MU]
// [--mu-preview] [--no-step-bounds] [OUT_DIR]: the five-link
// primer scenario (five_link_primer, sim/five_link_scenario.hpp) with DART as the plant
// (dart/five_link_scenario.hpp): real contact, so the stance foot slides when the ground cannot
// hold it. Unprimed and primed. Writes
//   OUT/dart_five_link_primer_{unprimed,primed}.csv  t, s, μ, stance leg, GRF, |F_t|/F_n, slip
//                                                    speed, accumulated slide, lift-off, σ, u
//   OUT/dart_five_link_primer_steps.csv              one row per step and method
//   OUT/dart_five_link_primer.png                    unprimed | primed: |F_t|/F_n of DART's contact
//                                                    force against μ(t), slide, slip speed, σ
//   OUT/dart_five_link_primer_{unprimed,primed}.gif  with --animate (.mp4 with --animate=mp4): the runs in DART, animated
//   OUT/dart_five_link_primer.html  with --animate=html: both runs side by side in a 3D viewer
// and prints one summary line. A controller fault (the tick refusing a state DART reached) ends a
// run like a fall and counts as one.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "animation.hpp"
#include "example_cli.hpp"
#include "panels.hpp"
#include "primer/dart/five_link_scenario.hpp"
#include "primer/integrate/csv_log.hpp"
#include "walk_common.hpp"

namespace fs = std::filesystem;
using primer::dart_five_link::Result;

namespace {

void writeCsv(const fs::path& file, const Result& r, const std::vector<std::string>& outputs,
              const std::vector<std::string>& inputs) {
  std::vector<std::string> h = {"t", "s", "mu", "stance_leg", "F_x", "F_y", "F_n", "friction_ratio",
                                "slip_speed", "slide_mm", "lifted"};
  for (const auto& n : outputs) h.push_back("sigma_" + n);
  for (const auto& n : inputs) h.push_back("u_" + n);
  primer::CsvLog log(file.string(), h);
  for (const auto& s : r.samples)
    log.row(s.t, s.s, s.mu, double(s.stance_leg), s.force, std::isfinite(s.ratio) ? s.ratio : -1.0, s.slip_speed,
            1000 * s.slip, double(s.lifted), s.sigma, s.u);
  log.close();
}

void writeSteps(const fs::path& file, const Result& unprimed, const Result& primed) {
  primer::CsvLog log(file.string(), {"primed", "step", "t_start", "t_end", "slide_mm", "max_slip_speed",
                                     "max_friction_ratio", "lifted_dart_steps"});
  for (const Result* r : {&unprimed, &primed})
    for (std::size_t i = 0; i < r->steps.size(); ++i) {
      const auto& s = r->steps[i];
      log.row(double(r == &primed), double(i), s.t_start, s.t_end, 1000 * s.slide, s.max_slip_speed, s.max_ratio,
              double(s.lifted_steps));
    }
  log.close();
}

/// Unprimed and primed side by side on the same scales (panels.hpp): the friction demand of
/// DART's contact force against μ(t), the accumulated slide, the slip speed and σ.
void plot(const fs::path& out, const std::string& solver, double t_end, const std::vector<std::string>& outputs) {
  const std::string P = (out / "dart_five_link_primer_primed.csv").string(),
                    U = (out / "dart_five_link_primer_unprimed.csv").string();
  panels::Panel sigma{"sigma (rad)", {}, {}};
  for (std::size_t k = 0; k < outputs.size(); ++k)
    sigma.curves.push_back({"1:" + std::to_string(12 + k), "sigma " + outputs[k]});
  panels::sideBySide(out / "dart_five_link_primer.png",
                     "five-link biped in DART (" + solver + "), mu 0.7 -> 0.3 at t = 1 s: contact and slip",
                     U, P,
                     {{"|F_t| / F_n of the DART contact (-)", {{"1:($8 >= 0 ? $8 : 1/0)", "|F_t| / F_n"}}, {{"1:3", "mu(t)"}}},
                      {"accumulated slide (mm)", {{"1:10", "slide"}}, {}},
                      {"slip speed (m/s)", {{"1:9", "slip speed"}}, {}},
                      sigma},
                     t_end);
}

/// A run in DART animated (animation.hpp): the state mapped to the stance coordinates,
/// DART's contact force.
animation::Run animate(const Result& r, const primer::five_link_scenario::Config& cfg, const char* name,
             const std::vector<std::string>& outputs) {
  const primer::Model m = primer::fiveLinkBiped();
  animation::Recorder rec(m, animation::fiveLinkFigure());
  for (const auto& s : r.samples)
    rec.add(s.t, s.q, Eigen::Vector2d(s.force.x(), s.force.z()), s.u, s.mu, s.mu != cfg.mu_good, s.sigma);
  animation::Style st;
  st.title = std::string("five-link in DART, ") + name;
  st.weight = m.totalMass() * -m.gravity.z();
  st.max_thrust = m.thrusters.front().max_thrust;
  st.sigma_range = 0.2;
  st.sigma_names = outputs;
  return rec.run(st);
}

}  // namespace

int main(int argc, char** argv) {
  // This example's own options first; the rest is the shared command line (example_cli.hpp).
  primer::DartOptions opt;
  std::string animated;  // the animation's extension (example_cli.hpp)
  double mu_floor = 0;   // the governor plans with at most this μ (0: what the ground has)
  bool preview = false, step_bounds = true;
  std::vector<char*> rest = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool dart_flag = a == "--solver" || a == "--detector" || a == "--time-step" || a == "--ground-length" ||
                           a == "--ground-x";
    if ((dart_flag || a == "--mu-floor") && i + 1 >= argc) {
      std::cerr << "dart_five_link_primer: " << a << " needs a value (try --help)\n";
      return 2;
    }
    if (dart_flag) {
      try {
        primer::parseDartFlag(a, argv[++i], opt);
      } catch (const std::exception& e) {
        std::cerr << "dart_five_link_primer: " << e.what() << "\n";
        return 2;
      }
    } else if (a == "--mu-floor") {
      char* end = nullptr;
      mu_floor = std::strtod(argv[++i], &end);
      if (*end || !(mu_floor > 0)) {
        std::cerr << "dart_five_link_primer: --mu-floor must be a positive friction coefficient\n";
        return 2;
      }
    } else if (a == "--mu-preview") {
      preview = true;
    } else if (a == "--no-step-bounds") {
      step_bounds = false;
    } else {
      rest.push_back(argv[i]);
    }
  }
  const std::string help =
      std::string("RABBIT onto a low-friction patch in DART, unprimed and primed\n") + primer::dartFlagsHelp() +
      "  --mu-floor MU         the governor plans with at most MU (the least friction the ground may have;\n"
      "                        default: the ground's own mu, told at once)\n"
      "  --mu-preview          the governor is told the patch's mu one step time ahead, at the start of the\n"
      "                        step whose touchdown lands on it (a robot that sees the ground ahead)\n"
      "  --no-step-bounds      primed without the step's configuration bounds (docs/dart.md)";
  const fs::path out =
      example_cli::outputFolder(int(rest.size()), rest.data(), "dart_five_link_primer", help.c_str(), &animated);
  try {
    primer::five_link_scenario::Config cfg;
    cfg.step_bounds = step_bounds;
    if (mu_floor > 0) cfg.mu_told = [ground = cfg, mu_floor](double t) { return std::min(ground.friction(t), mu_floor); };
    if (preview) {  // μ one undeformed step time ahead: the step whose touchdown lands on the patch knows it
      const primer::Model m = primer::fiveLinkBiped();
      const primer::Gait gait = primer::loadGait(primer::modelPath("five_link_gait.txt"), m);
      const double ahead = primer::five_link_scenario::makeController(m, gait, cfg).window.orbit.stepTime();
      cfg.mu_told = [ground = cfg, ahead, told = cfg.mu_told](double t) {
        return std::min(told ? told(t) : ground.friction(t), ground.friction(t + ahead));
      };
    }
    cfg.primer = cfg.relief = false;
    const Result unprimed = primer::dart_five_link::run(cfg, opt);
    cfg.primer = cfg.relief = true;
    const Result primed = primer::dart_five_link::run(cfg, opt);
    const primer::Model m = primer::fiveLinkBiped();
    const primer::Gait gait = primer::loadGait(primer::modelPath("five_link_gait.txt"), m);
    std::vector<std::string> outputs, inputs;
    for (int k : gait.vc.outputs) outputs.push_back(m.coordinate_names[k]);
    for (const auto& a : m.actuators) inputs.push_back(a.name);
    for (const auto& t : m.thrusters) inputs.push_back(t.name);
    writeCsv(out / "dart_five_link_primer_unprimed.csv", unprimed, outputs, inputs);
    writeCsv(out / "dart_five_link_primer_primed.csv", primed, outputs, inputs);
    writeSteps(out / "dart_five_link_primer_steps.csv", unprimed, primed);
    plot(out, primer::toString(opt.solver), cfg.t_end, outputs);
    if (!animated.empty()) {
      cfg.primer = false;
      animation::writeRuns(out, "dart_five_link_primer", animated,
                           {{"unprimed", animate(unprimed, cfg, "unprimed", outputs)},
                            {"primed", animate(primed, cfg, "primed", outputs)}});
    }
    for (const Result* r : {&unprimed, &primed})
      std::printf("%s: %d touchdowns, slide %.1f mm, %s%s\n", r == &primed ? "primed" : "unprimed", r->touchdowns,
                  1000 * r->slide, r->fall == primer::DartFall::None ? "no fall" : "fell at t = ",
                  r->fall == primer::DartFall::None ? "" : (std::to_string(r->fall_time) + " s: " + r->message).c_str());
    // The slide of the steps that begin with a touchdown on the patch: the first, and the most of
    // any later one (docs/dart.md, "The five-link scenario in DART": the two ways it is judged).
    double first = -1, later = 0;
    for (const auto& s : primed.steps)
      if (s.t_start > 0 && s.t_start >= cfg.patch_start && s.t_start < cfg.patch_end) {
        if (first < 0) first = s.slide;
        else later = std::max(later, s.slide);
      }
    std::printf("dart_five_link_primer: unprimed_slip_mm=%.1f primed_slip_mm=%.1f unprimed_falls=%d primed_falls=%d "
                "steps=%d primed_first_touchdown_mm=%.2f primed_later_touchdowns_max_mm=%.2f mu_told=%s %s\n",
                1000 * unprimed.slide, 1000 * primed.slide, int(unprimed.fall != primer::DartFall::None),
                int(primed.fall != primer::DartFall::None), primed.touchdowns, 1000 * std::max(0.0, first),
                1000 * later, preview ? "preview" : mu_floor > 0 ? "floor" : "at_once", primer::describe(opt).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "dart_five_link_primer: " << e.what() << "\n";
    return 2;
  }
}
