// five_link_primer [--help] [OUT_DIR]: the primer on the full five-link biped (five_link_scenario.hpp).
// The shipped HZD gait, designed for good friction, walks onto a low-friction patch (μ 0.7 →
// 0.3 at t = 1 s) under a knee-flexion bound, a minimum normal force, torque and thrust limits;
// run unprimed (the same controller, primer off) and primed. Writes
//   OUT/five_link_primer_{unprimed,primed}.csv        t, s, μ, q, q̇, σ, r(s), u, GRF, every
//                                                     constraint value c[name], recovering flag
//   OUT/five_link_primer_steps_{unprimed,primed}.csv  one row per impact
//   OUT/five_link_primer_joints.png       output joints primed vs unprimed, the deformation σ
//   OUT/five_link_primer_grf.png          |F_x|/F_n against μ(t), and F_n with its bound
//   OUT/five_link_primer_constraints.png  every constraint by kind, in its units with its bounds,
//                                         unprimed and primed side by side
//   OUT/five_link_primer_{unprimed,primed}.gif        with --animate: the runs, animated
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
#include "walk_common.hpp"

namespace fs = std::filesystem;
using primer::five_link_scenario::Result;

namespace {

/// Column layout of the sample CSV (1-based gnuplot column numbers are derived from it).
struct Columns {
  std::vector<std::string> header;
  int q0 = 0, sigma0 = 0, r0 = 0, F0 = 0, mu = 3;
};

Columns columns(const Result& r) {
  using primer::CsvLog;
  Columns c;
  auto& h = c.header;
  h = {"t", "s", "mu"};
  c.q0 = int(h.size()) + 1;
  for (const auto& n : r.coordinate_names) h.push_back("q_" + n);
  for (const auto& n : r.coordinate_names) h.push_back("dq_" + n);
  c.sigma0 = int(h.size()) + 1;
  for (const auto& n : r.output_names) h.push_back("sigma_" + n);
  c.r0 = int(h.size()) + 1;
  for (const auto& n : r.output_names) h.push_back("r_" + n);
  for (const auto& n : r.input_names) h.push_back("u_" + n);
  for (const auto& n : r.input_names) h.push_back("u_" + n + "_demand");
  c.F0 = int(h.size()) + 1;
  h.push_back("F_x");
  h.push_back("F_n");
  h.push_back("recovering");
  for (const auto& n : r.constraint_names) h.push_back("c[" + n + "]");
  return c;
}

void writeCsv(const fs::path& file, const Result& r) {
  primer::CsvLog log(file.string(), columns(r).header);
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

void plot(const fs::path& out, const Result& primed, const primer::five_link_scenario::Config& cfg, double max_thrust) {
  const Columns c = columns(primed);
  const std::string P = (out / "five_link_primer_primed.csv").string(),
                    U = (out / "five_link_primer_unprimed.csv").string();
  const fs::path script = out / "five_link_primer.gp";
  std::ofstream g(script);
  g << "set datafile separator ','\nset terminal pngcairo size 1200,1100 noenhanced\nset key outside right\n"
    << "set grid\nP='" << P << "'\nU='" << U << "'\n";
  // Output joints, primed vs unprimed, and the deformation σ.
  const int n = int(primed.output_names.size());
  g << "set output '" << (out / "five_link_primer_joints.png").string() << "'\nset multiplot layout " << n + 1
    << ",1\n";
  for (int i = 0; i < n; ++i) {
    const std::string& name = primed.output_names[i];
    int qi = 0;
    for (std::size_t k = 0; k < primed.coordinate_names.size(); ++k)
      if (primed.coordinate_names[k] == name) qi = int(k);
    g << "set ylabel '" << name << " (rad)'\nplot U u 1:" << c.q0 + qi << " w l t 'unprimed', P u 1:" << c.q0 + qi
      << " w l t 'primed', P u 1:($" << c.r0 + i << "+$" << c.sigma0 + i << ") w l dt 2 t 'primed reference r(s)+sigma'";
    if (name.find("knee") != std::string::npos) g << ", " << cfg.max_knee << " w l lw 2 lc 'red' t 'knee bound'";
    g << "\n";
  }
  g << "set ylabel 'sigma (rad)'\nset xlabel 't (s)'\nplot ";
  for (int i = 0; i < n; ++i)
    g << (i ? ", " : "") << "P u 1:" << c.sigma0 + i << " w l t 'sigma " << primed.output_names[i] << "'";
  g << "\nunset multiplot\nunset xlabel\n";
  // GRF against the friction cone, and the normal force.
  g << "set terminal pngcairo size 1200,800 noenhanced\nset output '" << (out / "five_link_primer_grf.png").string()
    << "'\nset multiplot layout 2,1\nset ylabel '|F_x|/F_n'\nset yrange [0:0.8]\nplot U u 1:(abs($" << c.F0
    << ")/$" << c.F0 + 1 << ") w l t 'unprimed', P u 1:(abs($" << c.F0 << ")/$" << c.F0 + 1
    << ") w l t 'primed', P u 1:" << c.mu << " w l lw 2 lc 'red' t 'mu(t)'\n"
    << "set autoscale y\nset ylabel 'F_n (N)'\nset xlabel 't (s)'\nplot U u 1:" << c.F0 + 1
    << " w l t 'unprimed', P u 1:" << c.F0 + 1 << " w l t 'primed', " << cfg.min_normal_force
    << " w l lw 2 lc 'red' t 'min normal force'\nunset multiplot\nunset xlabel\n";
  g.close();
  walk_example::runGnuplot(script, "the five_link_primer plots");

  // Every constraint by kind, in its units with its bounds, unprimed and primed side by side.
  const std::vector<std::string>& h = c.header;
  auto col = [&](const std::string& name) { return "$" + std::to_string(panels::column(h, name)); };
  auto constant = [](double v) { return "1:(" + std::to_string(v) + ")"; };
  std::vector<panels::Panel> rows(5);
  rows[0] = {"tangential force (N)", {{"1:(abs(" + col("F_x") + "))", "|F_x|"}},
             {{"1:(" + col("mu") + "*" + col("F_n") + ")", "mu F_n"}}};
  rows[1] = {"normal force (N)", {{"1:" + col("F_n").substr(1), "F_n"}}, {{constant(cfg.min_normal_force), "min F_n"}}};
  rows[2] = {"knee flexion (rad)",
             {{"1:" + col("q_left_knee").substr(1), "left_knee (stance)"}, {"1:" + col("q_right_knee").substr(1), "right_knee (swing)"}},
             {{constant(cfg.max_knee), "knee bound"}}};
  rows[3].ylabel = "joint torque demand (N m)";
  rows[4].ylabel = "thrust demand (N)";
  for (const auto& name : primed.input_names) {
    const bool thrust = name.find("thruster") != std::string::npos;
    rows[thrust ? 4 : 3].curves.push_back({"1:" + col("u_" + name + "_demand").substr(1), name});
  }
  rows[3].bounds = {{constant(cfg.torque_limit), "+limit"}, {constant(-cfg.torque_limit), "-limit"}};
  rows[4].bounds = {{constant(max_thrust), "+limit"}, {constant(-max_thrust), "-limit"}};
  panels::sideBySide(out / "five_link_primer_constraints.png", "five-link biped onto mu 0.3 at t = 1 s: every constraint",
                     U, P, rows, cfg.t_end);
}

}  // namespace

/// The run as an animated GIF (animation.hpp).
void animate(const fs::path& gif, const Result& r, const primer::five_link_scenario::Config& cfg, const char* name,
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
  if (animation::writeGif(gif, rec, st)) std::printf("animation: %s\n", gif.string().c_str());
}

int main(int argc, char** argv) {
  bool animated = false;
  const fs::path out = example_cli::outputFolder(argc, argv, "five_link_primer",
                                                 "RABBIT onto a low-friction patch, unprimed and primed", &animated);
  try {
    primer::five_link_scenario::Config cfg;
    cfg.primer = false;
    const Result unprimed = primer::five_link_scenario::run(cfg);
    cfg.primer = true;
    const Result primed = primer::five_link_scenario::run(cfg);
    for (const auto* r : {&unprimed, &primed})
      if (primer::scenario::ViolationStats::failed(r->summary.status)) {
        std::cerr << "five_link_primer: simulation failed: " << r->summary.message << "\n";
        return 1;
      }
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
    if (animated) {
      const double range = 1.25 * std::max({0.04, unprimed.summary.max_abs_sigma, primed.summary.max_abs_sigma});
      animate(out / "five_link_primer_unprimed.gif", unprimed, cfg, "unprimed", range);
      animate(out / "five_link_primer_primed.gif", primed, cfg, "primed", range);
    }
    primer::scenario::printSummary("five_link_primer", unprimed.summary, primed.summary);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "five_link_primer: " << e.what() << "\n";
    return 2;
  }
}
