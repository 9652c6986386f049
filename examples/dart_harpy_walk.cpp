// dart_harpy_walk [--help] [DART's flags (dart/options.hpp)] [--family [--seed N] [--seconds S]
//   [--inertia-error E] [--sensor NOISE_Q,NOISE_DQ,DELAY]] [--animate[=gif|mp4|html]] [OUT_DIR]:
// the Harpy-class biped through the VLIP template in DART (dart/template_walker.hpp; docs/harpy.md,
// "In DART"): real Coulomb contact, the four-bar rods held by DART's constraints, the thrust as
// external forces. Prints the walks on good ground with each set of the thrusters' loops, onto
// low-friction patches, under other DART settings (the verdicts must not move with them), and one
// summary line; --family: the loops' paired ablation on the pinned family's random gaits, the
// controller's model's inertias perturbed by up to E and DART's state measured with that noise and delay.
// Writes (default OUT_DIR: out)
//   OUT/dart_harpy_walk_patch_{0.3,0.2}.csv  per control period: t, μ, phase, stance leg, DART's stance
//                                            force, |F_t|/F_n, slide, max |y|, u
//   OUT/dart_harpy_walk.png                  the two patch walks side by side (gnuplot)
//   OUT/dart_harpy_walk_patch_{0.3,0.2}.gif  with --animate (.mp4 with --animate=mp4): the walks in DART
//   OUT/dart_harpy_walk.html                 with --animate=html: both walks side by side in a 3D viewer
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <string>

#include "animation.hpp"
#include "panels.hpp"
#include "primer/dart/template_walker.hpp"
#include "primer/hzd/harpy_template.hpp"
#include "primer/model/robots.hpp"

using namespace primer;

namespace {

struct Loops {
  const char* name;
  double speed, heading;  // TemplateControlOptions' shares; 0: off
};
const Loops kBoth{"speed + heading", 0.25, 0.125}, kSpeed{"speed only", 0.25, 0}, kNone{"no loops", 0, 0};

struct Robot {
  Model m = harpy(), v = vlip();
  Relabeling rl = harpyRelabeling(m);
  TemplateEmbedding e = harpyEmbedding(m);
};

DartTemplateWalkResult walk(const Robot& r, const TemplateGait& g, const Loops& l, DartTemplateWalkConfig cfg,
                            const DartOptions& o, const std::function<void(const DartTemplateSample&)>& each = {}) {
  cfg.control.speed_share = l.speed;
  cfg.control.heading_share = l.heading;
  Eigen::VectorXd q, qd;
  harpyFirstState(r.m, r.e, g, q, qd);
  DartSpatialPlant plant(r.m, modelPath("harpy.urdf"), r.rl, o);
  return walkTemplateDart(plant, r.e, g, r.rl, cfg, q, qd, each);
}

/// The CSV header of the samples.
std::vector<std::string> header(const Model& m) {
  std::vector<std::string> h = {"t", "mu", "phase", "stance_leg", "F_x", "F_y", "F_n", "friction_ratio", "slide_mm",
                                "output_error"};
  for (const auto& a : m.actuators) h.push_back("u_" + a.name);
  for (const auto& t : m.thrusters) h.push_back("u_" + t.name);
  return h;
}

/// Writes each sample as a CSV row (a ratio without normal force left empty).
std::function<void(const DartTemplateSample&)> csvWriter(std::ofstream& f, const Model& m) {
  const std::vector<std::string> h = header(m);
  for (std::size_t k = 0; k < h.size(); ++k) f << (k ? "," : "") << h[k];
  f << "\n";
  return [&f](const DartTemplateSample& s) {
    f << s.t << "," << s.mu << "," << s.phase << "," << s.stance_leg << "," << s.force.x() << "," << s.force.y() << ","
      << s.force.z() << ",";
    if (std::isfinite(s.ratio)) f << s.ratio;
    f << "," << 1000 * s.slide << "," << s.output_error;
    for (Eigen::Index k = 0; k < s.u.size(); ++k) f << "," << s.u(k);
    f << "\n";
  };
}

void plot(const std::filesystem::path& out, const Model& m, double t_end) {
  const std::vector<std::string> h = header(m);
  using panels::column;
  const auto c = [&](const std::string& name) { return std::to_string(column(h, name)); };
  panels::Panel ratio{"|F_t|/F_n", {{"1:" + c("friction_ratio"), "DART stance force"}}, {{"1:" + c("mu"), "mu"}}};
  panels::Panel slide{"slide (mm)", {{"1:" + c("slide_mm"), "stance feet, since the start"}}, {}};
  panels::Panel thrust{"thrust (N)", {}, {}};
  for (const auto& t : m.thrusters) {
    thrust.curves.push_back({"1:" + c("u_" + t.name), t.name});
    thrust.bounds = {{"1:(" + std::to_string(t.max_thrust) + ")", "max thrust"}};
  }
  panels::Panel error{"max |y| (rad or m)", {{"1:" + c("output_error"), "output error"}}, {}};
  panels::sideBySide(out / "dart_harpy_walk.png", "Harpy through the VLIP template in DART: a patch from 4 to 8 s",
                     (out / "dart_harpy_walk_patch_0.3.csv").string(), (out / "dart_harpy_walk_patch_0.2.csv").string(),
                     {ratio, slide, thrust, error}, t_end, "patch mu 0.3", "patch mu 0.2");
}

std::string ended(const DartTemplateWalkResult& w) {
  if (!w.fell()) return "no fall";
  char t[32];
  std::snprintf(t, sizeof t, "%.3f", w.t);
  return std::string("fell at t = ") + t + " s: " + toString(w.fall) +
         (w.fall == DartFall::Fault ? std::string(", ") + toString(w.fault) : std::string());
}

void print(const char* what, const DartTemplateWalkResult& w) {
  const std::size_t n = w.step_times.size();
  const double last = n > 1 ? w.step_times[n - 1] - w.step_times[n - 2] : 0;
  std::printf("%-40s steps %2d, %s; slide %.1f mm (one step's max %.2f mm), max friction ratio %.3f, last step %.3f s, "
              "max |y| %.3f, inputs at a limit in %.0f %% of periods, rods' length error %.1e m\n",
              what, w.steps, ended(w).c_str(), 1000 * w.slide, 1000 * w.max_step_slide, w.max_friction_ratio, last,
              w.max_output_error, 100 * w.saturated_fraction, w.max_rod_error);
}

/// The pinned family's random gaits (harpy_template_walk --family: the same ranges and draws) at
/// μ 0.6 in DART, with each set of loops: the falls by kind.
/// What the controller does not know (DartTemplateWalkConfig's inertia error and sensor).
struct Unknown {
  double inertia = 0;
  SensorSpec sensor;
};

void family(const Robot& r, unsigned seed, int count, double seconds, const Unknown& unknown, const DartOptions& o) {
  std::printf("family  seed %u, %d gaits: height [0.45, 0.52] m, lateral [0.03, 0.08] m, speed [0.1, 0.4] m/s, "
              "step time [0.28, 0.42] s, thrust share [0.25, 0.4]; mu 0.6, %g s in DART (%s); inertia error %g, "
              "sensor noise %g rad, %g rad/s, delay %g s\n",
              seed, count, seconds, describe(o).c_str(), unknown.inertia, unknown.sensor.noise_q,
              unknown.sensor.noise_dq, unknown.sensor.delay);
  for (const Loops& l : {kBoth, kSpeed, kNone}) {
    std::map<std::string, int> falls;
    int fell = 0;
    double slide = 0;
    std::mt19937 rng(seed);
    for (int k = 0; k < count; ++k) {
      auto pick = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
      TemplateGaitSpec spec;
      spec.vlip = {pick(0.45, 0.52), pick(0.03, 0.08), pick(0.1, 0.4), pick(0.28, 0.42), 10};
      spec.thrust_share = pick(0.25, 0.4);
      DartTemplateWalkConfig cfg;
      cfg.mu = 0.6;
      cfg.t_end = seconds;
      cfg.inertia_error = unknown.inertia;
      cfg.inertia_seed = 1000u * seed + unsigned(k);  // harpy_template_walk --family's
      cfg.sensor = unknown.sensor;
      cfg.sensor.seed = 1000u * seed + unsigned(k);
      const DartTemplateWalkResult w = walk(r, designTemplateGait(r.v, r.m, spec), l, cfg, o);
      if (w.fell()) {
        ++fell;
        ++falls[w.fall == DartFall::Fault ? std::string("fault: ") + toString(w.fault) : toString(w.fall)];
      } else {
        slide = std::max(slide, w.slide);
      }
    }
    std::printf("family  %-15s falls %2d of %d", l.name, fell, count);
    for (const auto& [kind, n] : falls) std::printf("; %s %d", kind.c_str(), n);
    std::printf("; the walks' largest slide %.1f mm\n", 1000 * slide);
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    DartOptions o;
    bool family_run = false;
    unsigned seed = 1;
    double seconds = 6;
    Unknown unknown;
    std::filesystem::path out = "out";
    std::string animated;  // the animation's extension (example_cli.hpp's --animate)
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i], value = i + 1 < argc ? argv[i + 1] : "";
      if (a == "--help" || a == "-h") {
        std::printf("dart_harpy_walk [DART's flags] [--family [--seed N] [--seconds S] [--inertia-error E] [--sensor Q,DQ,D]]\n"
                    "  [--animate[=gif|mp4|html]] [OUT_DIR]: Harpy through the VLIP "
                    "template in DART (docs/harpy.md); --family walks 40 random gaits at mu 0.6 for S s (6) with "
                    "each set of the thrusters' loops, the controller's inertias perturbed by up to E and DART's "
                    "state measured with that noise (rad, rad/s) and delay (s)\n%s", dartFlagsHelp());
        return 0;
      }
      if (a == "--family") {
        family_run = true;
      } else if (a == "--animate" || a == "--animate=gif" || a == "--animate=mp4" || a == "--animate=html") {
        animated = a == "--animate=mp4" ? ".mp4" : a == "--animate=html" ? ".html" : ".gif";
      } else if ((a == "--seed" || a == "--seconds" || a == "--inertia-error" || a == "--sensor") && i + 1 < argc) {
        if (!family_run) throw InputError(a + " goes after --family");
        double x[3] = {0, 0, 0};
        std::string rest = value;
        const int n = a == "--sensor" ? 3 : 1;
        for (int k = 0; k < n; ++k) {
          const std::size_t comma = rest.find(',');
          const std::string one = rest.substr(0, comma);
          char* end = nullptr;
          x[k] = std::strtod(one.c_str(), &end);
          if (one.empty() || *end || !std::isfinite(x[k]) || x[k] < 0 || (k + 1 < n) != (comma != std::string::npos))
            throw InputError(a + ": '" + value + "' is not " + (n == 3 ? "three numbers >= 0, a,b,c" : "a number >= 0"));
          rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
        }
        if (a == "--seed") seed = unsigned(x[0]);
        else if (a == "--seconds") seconds = x[0];
        else if (a == "--inertia-error") unknown.inertia = x[0];
        else unknown.sensor = SensorSpec{x[0], x[1], x[2], 1};
        ++i;
      } else if (i + 1 < argc && parseDartFlag(a, value, o)) {
        ++i;
      } else if (i + 1 == argc && !a.empty() && a[0] != '-') {
        out = a;
      } else {
        throw InputError("unknown or incomplete argument '" + a + "' (see --help)");
      }
    }
    if (!family_run) {  // before any work: a folder that cannot be written fails at once
      std::error_code ec;
      std::filesystem::create_directories(out, ec);
      std::ofstream probe(out / ".dart_harpy_walk_probe");
      if (ec || !probe) throw InputError("cannot write to the output folder '" + out.string() + "'");
      probe.close();
      std::filesystem::remove(out / ".dart_harpy_walk_probe", ec);
    }
    const Robot r;
    if (family_run) {
      family(r, seed, 40, seconds, unknown, o);
      return 0;
    }
    const TemplateGait g = harpyGait(r.m, r.v);
    DartTemplateWalkConfig good;
    good.t_end = 20;
    const DartTemplateWalkResult both = walk(r, g, kBoth, good, o);
    print("good ground (mu 0.7), 20 s, speed + heading", both);
    print("good ground (mu 0.7), 20 s, speed only", walk(r, g, kSpeed, good, o));
    print("good ground (mu 0.7), 20 s, no loops", walk(r, g, kNone, good, o));
    int patch_falls = 0;
    double patch_slide = 0;
    std::vector<std::pair<std::string, animation::Run>> runs;
    for (const double mu : {0.3, 0.2, 0.15, 0.1}) {
      DartTemplateWalkConfig cfg;
      cfg.t_end = 12;
      cfg.patch_mu = mu;
      cfg.patch_start = 4;
      cfg.patch_end = 8;
      std::ofstream csv;
      std::function<void(const DartTemplateSample&)> each;
      animation::Recorder rec(r.m, viewer::harpyFigure());
      const bool kept = mu == 0.3 || mu == 0.2;
      char name[64];
      std::snprintf(name, sizeof name, "patch_%.1f", mu);
      if (kept) {
        csv.open(out / (std::string("dart_harpy_walk_") + name + ".csv"));
        each = [&, write = csvWriter(csv, r.m)](const DartTemplateSample& smp) {
          write(smp);
          if (animated.empty()) return;
          const Eigen::Vector3d F(smp.force.x(), smp.parity * smp.force.y(), smp.force.z());  // the controller's frame
          rec.add(smp.t, smp.q, F, smp.u, smp.mu, smp.mu != cfg.mu, Eigen::VectorXd(), &smp.foot, smp.parity < 0);
        };
      }
      const DartTemplateWalkResult w = walk(r, g, kBoth, cfg, o, each);
      if (kept && !animated.empty()) {
        animation::Style st;
        char title[64];
        std::snprintf(title, sizeof title, "Harpy in DART, patch mu %.1f", mu);
        st.title = title;
        st.weight = r.m.totalMass() * -r.m.gravity.z();
        st.max_thrust = r.m.thrusters.front().max_thrust;
        runs.push_back({name, rec.run(st)});
      }
      char what[64];
      std::snprintf(what, sizeof what, "patch mu %.2f from 4 to 8 s, 12 s", mu);
      print(what, w);
      if (mu == 0.3) {
        patch_falls = w.fell();
        patch_slide = w.slide;
      }
    }
    plot(out, r.m, 12);
    if (!animated.empty()) animation::writeRuns(out, "dart_harpy_walk", animated, runs);
    // DART's incidental settings must not decide the verdict (docs/dart.md).
    for (int k = 0; k < 3; ++k) {
      DartOptions other = o;
      const char* what = k == 0 ? "FCL's detector" : k == 1 ? "DART's step 1e-4 s" : "DART's step 5e-4 s";
      if (k == 0) other.detector = other.detector == DartDetector::Dart ? DartDetector::Fcl : DartDetector::Dart;
      if (k == 1) other.time_step = 1e-4;
      if (k == 2) other.time_step = 5e-4;
      DartTemplateWalkConfig cfg;
      cfg.t_end = 6;
      print((std::string("good ground, 6 s, ") + what).c_str(), walk(r, g, kBoth, cfg, other));
    }
    std::printf("dart_harpy_walk: falls=%d steps=%d slide_mm=%.1f max_friction_ratio=%.3f patch_0.3_falls=%d "
                "patch_0.3_slide_mm=%.1f %s\n",
                int(both.fell()), both.steps, 1000 * both.slide, both.max_friction_ratio, patch_falls, 1000 * patch_slide,
                describe(o).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "dart_harpy_walk: " << e.what() << "\n";
    return 2;
  }
}
