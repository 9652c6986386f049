// vlip_primer [--help] [--animate] [OUT_DIR]: the paper's simulation. The 3D VLIP with thrusters walks (RK4,
// 1 kHz control, inputs saturated at the URDF limits) on a target gait that meets a low-friction
// patch; run unprimed and primed. Writes OUT/vlip_primer_{unprimed,primed}.csv (full precision;
// forces in the stance frame, whose y axis is mirrored at every touchdown) and three plots
// equivalent to the paper's figures:
//   vlip_primer_states.png       pendulum angle (with the 5° bound), leg length, heading
//   vlip_primer_grf.png          friction ratio ‖F_t‖/F_n (the circular cone) against μ(t), and F_n
//   vlip_primer_constraints.png  every constraint by kind, in its units with its bounds, unprimed
//                                and primed side by side
//   vlip_primer_{unprimed,primed}.gif   with --animate: the runs in a 3D view, animated
// and prints one summary line (docs/primer.md).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "animation.hpp"
#include "example_cli.hpp"
#include "panels.hpp"
#include "primer/integrate/csv_log.hpp"
#include "primer/sim/vlip_scenario.hpp"
#include "walk_common.hpp"

namespace fs = std::filesystem;

namespace {

// 1-based columns of the sample CSV, for the gnuplot script.
constexpr int kDemand = 15, kF = 18, kMu = 21;

std::vector<std::string> header(const primer::vlip_scenario::Result& r) {
  std::vector<std::string> h = {"t", "theta", "L", "phi", "dtheta", "dL", "dphi", "theta_target", "L_target",
                                "sigma_theta", "sigma_L", "u_leg", "u_pitch", "u_yaw", "u_leg_demand",
                                "u_pitch_demand", "u_yaw_demand", "F_x_stance_frame", "F_y_stance_frame",
                                "F_n", "mu", "x_world", "y_world", "z_world", "recovering"};
  for (const auto& n : r.constraint_names) h.push_back("c[" + n + "]");
  return h;
}

void writeCsv(const fs::path& file, const primer::vlip_scenario::Result& r) {
  primer::CsvLog log(file.string(), header(r));
  for (const auto& s : r.samples)
    log.row(s.t, s.q(0), s.q(1), s.q(5), s.dq(0), s.dq(1), s.dq(5), s.theta_target, s.L_target, s.sigma, s.u,
            s.u_demand, s.F, s.mu, s.mass_world, double(s.recovering), s.c);
  log.close();
}

void plot(const fs::path& out, const primer::vlip_scenario::Result& primed, const primer::vlip_scenario::Config& cfg,
          const primer::Model& m) {
  const std::string P = (out / "vlip_primer_primed.csv").string(), U = (out / "vlip_primer_unprimed.csv").string();
  const fs::path script = out / "vlip_primer.gp";
  std::ofstream g(script);
  const int fx = kF, fy = kF + 1, fn = kF + 2;
  g << "set datafile separator ','\nset terminal pngcairo size 1200,900 noenhanced\nset key outside right\n"
    << "set grid\nP='" << P << "'\nU='" << U << "'\nd=180/pi\n";
  // States (paper Fig. 2).
  g << "set output '" << (out / "vlip_primer_states.png").string() << "'\nset multiplot layout 3,1\n"
    << "set ylabel 'pendulum angle (deg)'\nplot U u 1:($2*d) w l t 'unprimed', P u 1:($2*d) w l t 'primed', "
       "P u 1:($8*d) w l dt 2 t 'target r(phi)', 5 w l lw 2 lc 'red' t '5 deg bound'\n"
    << "set ylabel 'leg length (m)'\nplot U u 1:3 w l t 'unprimed', P u 1:3 w l t 'primed', P u 1:9 w l dt 2 t 'target'\n"
    << "set ylabel 'heading (rad)'\nset xlabel 't (s)'\nplot U u 1:4 w l t 'unprimed', P u 1:4 w l t 'primed'\n"
    << "unset multiplot\nunset xlabel\n";
  // GRF against the circular friction cone (paper Fig. 3), and the pitch thrust against its limit.
  const double T = m.thrusters.front().max_thrust;
  g << "set output '" << (out / "vlip_primer_grf.png").string() << "'\nset multiplot layout 3,1\n"
    << "set ylabel '|F_t|/F_n'\nset yrange [0:0.6]\nplot U u 1:(sqrt($" << fx << "**2+$" << fy << "**2)/$" << fn
    << ") w l t 'unprimed', P u 1:(sqrt($" << fx << "**2+$" << fy << "**2)/$" << fn << ") w l t 'primed', P u 1:"
    << kMu << " w l lw 2 lc 'red' t 'mu(t)'\n"
    << "set autoscale y\nset ylabel 'F_n (N)'\nplot U u 1:" << fn << " w l t 'unprimed', P u 1:" << fn
    << " w l t 'primed', 20 w l lw 2 lc 'red' t '20 N'\n"
    << "set ylabel 'pitch thrust (N)'\nset xlabel 't (s)'\nplot P u 1:" << kDemand + 1
    << " w l t 'primed demand', P u 1:13 w l t 'primed applied', " << T << " w l lw 2 lc 'red' t 'limit', " << -T
    << " w l lw 2 lc 'red' t ''\nunset multiplot\nunset xlabel\n";
  g << "unset multiplot\n";
  g.close();
  walk_example::runGnuplot(script, "the vlip_primer plots");

  // Every constraint by kind (paper Fig. 4), in its units with its bounds, unprimed and primed
  // side by side.
  const std::vector<std::string> h = header(primed);
  auto col = [&](const std::string& name) { return "$" + std::to_string(panels::column(h, name)); };
  auto constant = [](double v) { return "1:(" + std::to_string(v) + ")"; };
  const std::string ft = "sqrt(" + col("F_x_stance_frame") + "**2+" + col("F_y_stance_frame") + "**2)";
  std::vector<panels::Panel> rows(5);
  rows[0] = {"tangential force (N)", {{"1:(" + ft + ")", "|F_t| (circular cone)"}},
             {{"1:(" + col("mu") + "*" + col("F_n") + ")", "mu F_n"}}};
  rows[1] = {"normal force (N)", {{"1:" + col("F_n").substr(1), "F_n"}}, {{constant(cfg.min_normal_force), "min F_n"}}};
  rows[2] = {"pendulum angle (deg)", {{"1:(" + col("theta") + "*180/pi)", "theta"}},
             {{constant(cfg.min_pendulum_deg), "min angle"}}};
  rows[3] = {"leg force demand (N)", {{"1:" + col("u_leg_demand").substr(1), "leg"}},
             {{constant(m.actuators.front().effort_limit), "+limit"}, {constant(-m.actuators.front().effort_limit), "-limit"}}};
  rows[4] = {"thrust demand (N)", {{"1:" + col("u_pitch_demand").substr(1), "pitch"}, {"1:" + col("u_yaw_demand").substr(1), "yaw"}},
             {{constant(T), "+limit"}, {constant(-T), "-limit"}}};
  panels::sideBySide(out / "vlip_primer_constraints.png", "VLIP onto mu 0.2 at t = 0.6 s: every constraint", U, P, rows,
                     cfg.t_end);
}

/// The run in a 3D view as an animated GIF (animation.hpp); forces and thrusts mirrored into the world.
void animate(const fs::path& gif, const primer::vlip_scenario::Result& r, const primer::vlip_scenario::Config& cfg,
             const char* name, double sigma_range) {
  const primer::Model m = primer::vlip();
  animation::Recorder rec(m, animation::vlipFigure());
  for (const auto& s : r.samples)
    rec.add(s.t, s.q, s.F, s.u, s.mu, s.mu != cfg.mu_good, s.sigma, &s.foot_world, s.parity < 0);
  animation::Style st;
  st.title = std::string("VLIP, ") + name;
  st.weight = m.totalMass() * -m.gravity.z();
  st.max_thrust = m.thrusters.front().max_thrust;
  st.sigma_range = sigma_range;
  st.sigma_names = {"theta", "L"};
  if (animation::writeGif(gif, rec, st)) std::printf("animation: %s\n", gif.string().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  bool animated = false;
  const fs::path out = example_cli::outputFolder(argc, argv, "vlip_primer",
                                                 "the paper's VLIP simulation onto a low-friction patch, unprimed and primed",
                                                 &animated);
  try {
    const primer::vlip_scenario::Config cfg;
    const auto unprimed = primer::vlip_scenario::run(false, cfg);
    const auto primed = primer::vlip_scenario::run(true, cfg);
    for (const auto* r : {&unprimed, &primed})
      if (primer::scenario::ViolationStats::failed(r->summary.status)) {
        std::cerr << "vlip_primer: simulation failed: " << r->summary.message << "\n";
        return 1;
      }
    writeCsv(out / "vlip_primer_unprimed.csv", unprimed);
    writeCsv(out / "vlip_primer_primed.csv", primed);
    plot(out, primed, cfg, primer::vlip());
    std::printf("steps: unprimed %d, primed %d in %.1f s\n", unprimed.summary.steps, primed.summary.steps, cfg.t_end);
    if (animated) {
      double range = 0.04;
      for (const auto* r : {&unprimed, &primed})
        for (const auto& s : r->samples) range = std::max(range, 1.25 * s.sigma.cwiseAbs().maxCoeff());
      animate(out / "vlip_primer_unprimed.gif", unprimed, cfg, "unprimed", range);
      animate(out / "vlip_primer_primed.gif", primed, cfg, "primed", range);
    }
    primer::scenario::printSummary("vlip_primer", unprimed.summary, primed.summary);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "vlip_primer: " << e.what() << "\n";
    return 2;
  }
}
