// five_link_primer [--help] [--animate[=gif|mp4|html]] [OUT_DIR]: the primer on the full five-link biped (five_link_scenario.hpp).
// The shipped HZD gait, designed for good friction, walks onto a low-friction patch (μ 0.7 →
// 0.3 at t = 1 s) under a knee-flexion bound, a minimum normal force, torque and thrust limits;
// run unprimed (the same controller, primer off) and primed. Writes
//   OUT/five_link_primer_{unprimed,primed}.csv        t, s, μ, q, q̇, σ, r(s), u, GRF, every
//                                                     constraint value c[name], recovering flag
//   OUT/five_link_primer_steps_{unprimed,primed}.csv  one row per impact
//   OUT/five_link_primer_joints.png       output joints against r(s) + σ, and the deformation σ
//   OUT/five_link_primer_grf.png          |F_x|/F_n against μ(t)
//   OUT/five_link_primer_constraints.png  every constraint by kind, in its units with its bounds
//                                         (each figure: unprimed and primed side by side, same scales)
//   OUT/five_link_primer_{unprimed,primed}.gif        with --animate (.mp4 with --animate=mp4): the runs, animated
//   OUT/five_link_primer.html                     with --animate=html: both runs side by side in a 3D viewer
// and prints one final line with the violation statistics.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "animation.hpp"
#include "example_cli.hpp"
#include "panels.hpp"
#include "primer/sim/five_link_scenario.hpp"
#include "primer/integrate/csv_log.hpp"

namespace fs = std::filesystem;
using primer::five_link_scenario::Result;

namespace {

/// The sample CSV's header.
std::vector<std::string> header(const Result& r) {
  std::vector<std::string> h = {"t", "s", "mu"};
  for (const auto& n : r.coordinate_names) h.push_back("q_" + n);
  for (const auto& n : r.coordinate_names) h.push_back("dq_" + n);
  for (const auto& n : r.output_names) h.push_back("sigma_" + n);
  for (const auto& n : r.output_names) h.push_back("r_" + n);
  for (const auto& n : r.input_names) h.push_back("u_" + n);
  for (const auto& n : r.input_names) h.push_back("u_" + n + "_demand");
  h.push_back("F_x");
  h.push_back("F_n");
  h.push_back("recovering");
  for (const auto& n : r.constraint_names) h.push_back("c[" + n + "]");
  return h;
}

void writeCsv(const fs::path& file, const Result& r) {
  primer::CsvLog log(file.string(), header(r));
  for (const auto& s : r.samples)
    log.row(s.t, s.s, s.mu, s.q, s.dq, s.sigma, s.r, s.u, s.u_demand, s.F, double(s.recovering), s.c);
  log.close();
}

void writeSteps(const fs::path& file, const Result& r) {
  primer::CsvLog log(file.string(), {"step", "t_impact", "period", "step_length", "speed", "s_minus", "impulse_x",
                                     "impulse_z", "impact_friction_ratio"});
  for (const auto& s : r.steps)
    log.row(double(s.index), s.t_impact, s.period, s.step_length, s.step_length / s.period, s.s_minus, s.impulse,
            s.friction_ratio);
  log.close();
}

/// The figures, unprimed and primed side by side on the same scales (panels.hpp).
void plot(const fs::path& out, const Result& primed, const primer::five_link_scenario::Config& cfg, double max_thrust) {
  const std::string P = (out / "five_link_primer_primed.csv").string(),
                    U = (out / "five_link_primer_unprimed.csv").string();
  const std::vector<std::string> h = header(primed);
  auto col = [&](const std::string& name) { return "$" + std::to_string(panels::column(h, name)); };
  auto plain = [&](const std::string& name) { return "1:" + col(name).substr(1); };
  auto constant = [](double v) { return "1:(" + std::to_string(v) + ")"; };

  // Output joints against the reference r(s) + σ the controller tracks, and σ.
  std::vector<panels::Panel> joints;
  for (const auto& name : primed.output_names) {
    panels::Panel p{name + " (rad)", {{plain("q_" + name), name}, {"1:(" + col("r_" + name) + "+" + col("sigma_" + name) + ")",
                                                                   "reference r(s) + sigma"}}, {}};
    if (name.find("knee") != std::string::npos) p.bounds.push_back({constant(cfg.max_knee), "knee bound"});
    joints.push_back(p);
  }
  panels::Panel sigma{"sigma (rad)", {}, {}};
  for (const auto& name : primed.output_names) sigma.curves.push_back({plain("sigma_" + name), "sigma " + name});
  joints.push_back(sigma);
  panels::sideBySide(out / "five_link_primer_joints.png", "five-link biped: output joints and the deformation sigma",
                     U, P, joints, cfg.t_end);

  // The friction the ground is asked for, against μ(t).
  panels::sideBySide(out / "five_link_primer_grf.png", "five-link biped: friction demand against the mu of the ground", U, P,
                     {{"|F_x| / F_n (-)", {{"1:(abs(" + col("F_x") + ")/" + col("F_n") + ")", "|F_x| / F_n"}},
                       {{plain("mu"), "mu(t)"}}}},
                     cfg.t_end);

  // Every constraint by kind, in its units with its bounds.
  std::vector<panels::Panel> rows(5);
  rows[0] = {"tangential force (N)", {{"1:(abs(" + col("F_x") + "))", "|F_x|"}},
             {{"1:(" + col("mu") + "*" + col("F_n") + ")", "mu F_n"}}};
  rows[1] = {"normal force (N)", {{plain("F_n"), "F_n"}}, {{constant(cfg.min_normal_force), "min F_n"}}};
  rows[2] = {"knee flexion (rad)",
             {{plain("q_left_knee"), "left_knee (stance)"}, {plain("q_right_knee"), "right_knee (swing)"}},
             {{constant(cfg.max_knee), "knee bound"}}};
  rows[3].ylabel = "joint torque demand (N m)";
  rows[4].ylabel = "thrust demand (N)";
  for (const auto& name : primed.input_names) {
    const bool thrust = name.find("thruster") != std::string::npos;
    rows[thrust ? 4 : 3].curves.push_back({plain("u_" + name + "_demand"), name});
  }
  rows[3].bounds = {{constant(cfg.torque_limit), "+limit"}, {constant(-cfg.torque_limit), "-limit"}};
  rows[4].bounds = {{constant(max_thrust), "+limit"}, {constant(-max_thrust), "-limit"}};
  panels::sideBySide(out / "five_link_primer_constraints.png", "five-link biped onto mu 0.3 at t = 1 s: every constraint",
                     U, P, rows, cfg.t_end);
}

/// The run, recorded for its animation (animation.hpp).
animation::Run animate(const Result& r, const primer::five_link_scenario::Config& cfg, const char* name,
             double sigma_range) {
  const primer::Model m = primer::fiveLinkBiped();
  animation::Recorder rec(m, animation::fiveLinkFigure());
  for (const auto& s : r.samples) rec.add(s.t, s.q, s.F, s.u, s.mu, s.mu != cfg.mu_good, s.sigma);
  animation::Style st;
  st.title = std::string("five-link, ") + name;
  st.weight = m.totalMass() * -m.gravity.z();
  st.max_thrust = m.thrusters.front().max_thrust;
  st.sigma_range = sigma_range;
  st.sigma_names = r.output_names;
  return rec.run(st);
}

}  // namespace

int main(int argc, char** argv) {
  std::string animated;  // the animation's extension (example_cli.hpp)
  const fs::path out = example_cli::outputFolder(argc, argv, "five_link_primer",
                                                 "RABBIT onto a low-friction patch, unprimed and primed", &animated);
  try {
    primer::five_link_scenario::Config cfg;
    cfg.primer = false;
    const Result unprimed = primer::five_link_scenario::run(cfg);
    cfg.primer = true;
    const Result primed = primer::five_link_scenario::run(cfg);
    writeCsv(out / "five_link_primer_unprimed.csv", unprimed);
    writeCsv(out / "five_link_primer_primed.csv", primed);
    writeSteps(out / "five_link_primer_steps_unprimed.csv", unprimed);
    writeSteps(out / "five_link_primer_steps_primed.csv", primed);
    const primer::Model m = primer::fiveLinkBiped();
    plot(out, primed, cfg, m.thrusters.front().max_thrust);
    for (const auto* r : {&unprimed, &primed}) {
      double max_u = 0, max_T = 0, min_Fn = 1e9;
      for (const auto& s : r->samples) {
        max_u = std::max(max_u, s.u.head(4).cwiseAbs().maxCoeff());
        max_T = std::max(max_T, std::abs(s.u(4)));
        min_Fn = std::min(min_Fn, s.F(1));
      }
      std::printf("%s: %d steps in %.1f s, max |u_joint| %.1f N m, max |thrust| %.1f N, min F_n %.1f N, "
                  "max |sigma| %.3f rad, mid-swing clearance >= %.3f m\n",
                  r == &primed ? "primed" : "unprimed", r->summary.steps, r->summary.t_final, max_u, max_T, min_Fn,
                  r->summary.max_abs_sigma, r->summary.min_clearance);
    }
    if (!animated.empty()) {
      const double range = 1.25 * std::max({0.04, unprimed.summary.max_abs_sigma, primed.summary.max_abs_sigma});
      animation::writeRuns(out, "five_link_primer", animated,
                           {{"unprimed", animate(unprimed, cfg, "unprimed", range)},
                            {"primed", animate(primed, cfg, "primed", range)}});
    }
    primer::scenario::printSummary("five_link_primer", unprimed.summary, primed.summary);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "five_link_primer: " << e.what() << "\n";
    return 2;
  }
}
