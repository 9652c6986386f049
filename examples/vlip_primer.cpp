// vlip_primer [--help] [--animate[=gif|mp4|html]] [OUT_DIR]: the paper's simulation. The 3D VLIP with thrusters walks (RK4,
// 1 kHz control, inputs saturated at the URDF limits) on a target gait that meets a low-friction
// patch; run unprimed and primed. Writes OUT/vlip_primer_{unprimed,primed}.csv (full precision;
// forces in the stance frame, whose y axis is mirrored at every touchdown) and three plots
// equivalent to the paper's figures:
//   vlip_primer_states.png       pendulum angle (with the 5° bound), leg length, heading
//   vlip_primer_grf.png          friction ratio ‖F_t‖/F_n (the circular cone) against μ(t), pitch thrust
//   vlip_primer_constraints.png  every constraint by kind, in its units with its bounds
//                                (each figure: unprimed and primed side by side, same scales)
//   vlip_primer_{unprimed,primed}.gif   with --animate (.mp4 with --animate=mp4): the runs in a 3D view, animated
//   vlip_primer.html                    with --animate=html: both runs side by side in a 3D viewer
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

namespace fs = std::filesystem;

namespace {

/// The sample CSV's header.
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

/// The paper's figures, unprimed and primed side by side on the same scales (panels.hpp).
void plot(const fs::path& out, const primer::vlip_scenario::Result& primed, const primer::vlip_scenario::Config& cfg,
          const primer::Model& m) {
  const std::string P = (out / "vlip_primer_primed.csv").string(), U = (out / "vlip_primer_unprimed.csv").string();
  const double T = m.thrusters.front().max_thrust;
  const std::vector<std::string> h = header(primed);
  auto col = [&](const std::string& name) { return "$" + std::to_string(panels::column(h, name)); };
  auto plain = [&](const std::string& name) { return "1:" + col(name).substr(1); };
  auto constant = [](double v) { return "1:(" + std::to_string(v) + ")"; };
  const std::string ft = "sqrt(" + col("F_x_stance_frame") + "**2+" + col("F_y_stance_frame") + "**2)";

  // States (paper Fig. 2) against the target r(phi).
  panels::sideBySide(out / "vlip_primer_states.png", "VLIP: states against the target gait", U, P,
                     {{"pendulum angle (deg)",
                       {{"1:(" + col("theta") + "*180/pi)", "theta"}, {"1:(" + col("theta_target") + "*180/pi)", "target r(phi)"}},
                       {{constant(cfg.min_pendulum_deg), "min angle"}}},
                      {"leg length (m)", {{plain("L"), "L"}, {plain("L_target"), "target"}}, {}},
                      {"heading (rad)", {{plain("phi"), "phi"}}, {}}},
                     cfg.t_end);
  // GRF against the circular friction cone (paper Fig. 3), and the pitch thrust against its limit.
  panels::sideBySide(out / "vlip_primer_grf.png", "VLIP: friction demand against mu, and the pitch thrust", U, P,
                     {{"|F_t| / F_n (-)", {{"1:(" + ft + "/" + col("F_n") + ")", "|F_t| / F_n (circular cone)"}},
                       {{plain("mu"), "mu(t)"}}},
                      {"pitch thrust (N)", {{plain("u_pitch_demand"), "demand"}, {plain("u_pitch"), "applied"}},
                       {{constant(T), "+limit"}, {constant(-T), "-limit"}}}},
                     cfg.t_end);

  // Every constraint by kind (paper Fig. 4), in its units with its bounds, unprimed and primed
  // side by side.
  std::vector<panels::Panel> rows(5);
  rows[0] = {"tangential force (N)", {{"1:(" + ft + ")", "|F_t| (circular cone)"}},
             {{"1:(" + col("mu") + "*" + col("F_n") + ")", "mu F_n"}}};
  rows[1] = {"normal force (N)", {{plain("F_n"), "F_n"}}, {{constant(cfg.min_normal_force), "min F_n"}}};
  rows[2] = {"pendulum angle (deg)", {{"1:(" + col("theta") + "*180/pi)", "theta"}},
             {{constant(cfg.min_pendulum_deg), "min angle"}}};
  rows[3] = {"leg force demand (N)", {{plain("u_leg_demand"), "leg"}},
             {{constant(m.actuators.front().effort_limit), "+limit"}, {constant(-m.actuators.front().effort_limit), "-limit"}}};
  rows[4] = {"thrust demand (N)", {{plain("u_pitch_demand"), "pitch"}, {plain("u_yaw_demand"), "yaw"}},
             {{constant(T), "+limit"}, {constant(-T), "-limit"}}};
  panels::sideBySide(out / "vlip_primer_constraints.png", "VLIP onto mu 0.2 at t = 0.6 s: every constraint", U, P, rows,
                     cfg.t_end);
}

/// The run in a 3D view, animated (animation.hpp); forces and thrusts mirrored into the world.
animation::Run animate(const primer::vlip_scenario::Result& r, const primer::vlip_scenario::Config& cfg,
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
  return rec.run(st);
}

}  // namespace

int main(int argc, char** argv) {
  std::string animated;  // the animation's extension (example_cli.hpp)
  const fs::path out = example_cli::outputFolder(argc, argv, "vlip_primer",
                                                 "the paper's VLIP simulation onto a low-friction patch, unprimed and primed",
                                                 &animated);
  try {
    const primer::vlip_scenario::Config cfg;
    const auto unprimed = primer::vlip_scenario::run(false, cfg);
    const auto primed = primer::vlip_scenario::run(true, cfg);
    writeCsv(out / "vlip_primer_unprimed.csv", unprimed);
    writeCsv(out / "vlip_primer_primed.csv", primed);
    plot(out, primed, cfg, primer::vlip());
    std::printf("steps: unprimed %d, primed %d in %.1f s\n", unprimed.summary.steps, primed.summary.steps, cfg.t_end);
    if (!animated.empty()) {
      double range = 0.04;
      for (const auto* r : {&unprimed, &primed})
        for (const auto& s : r->samples) range = std::max(range, 1.25 * s.sigma.cwiseAbs().maxCoeff());
      animation::writeRuns(out, "vlip_primer", animated,
                           {{"unprimed", animate(unprimed, cfg, "unprimed", range)},
                            {"primed", animate(primed, cfg, "primed", range)}});
    }
    primer::scenario::printSummary("vlip_primer", unprimed.summary, primed.summary);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "vlip_primer: " << e.what() << "\n";
    return 2;
  }
}
