// vlip_primer [OUT_DIR]: the paper's simulation. The 3D VLIP with thrusters walks (RK4, 1 kHz
// control) on a target gait that meets a low-friction patch; run unprimed and primed. Writes
// OUT/vlip_primer_{unprimed,primed}.csv and three plots equivalent to the paper's figures:
//   vlip_primer_states.png       pendulum angle (with the 5° bound), leg length, heading
//   vlip_primer_grf.png          friction ratios |F_x|/F_n, |F_y|/F_n against μ(t), and F_n
//   vlip_primer_constraints.png  every constraint value, primed (top) and unprimed (bottom)
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "vlip_scenario.hpp"
#include "walk_common.hpp"

namespace fs = std::filesystem;

namespace {

void writeCsv(const fs::path& file, const vlip_scenario::Result& r) {
  std::ofstream f(file);
  f << "t,theta,L,phi,dtheta,dL,dphi,theta_target,L_target,sigma_theta,sigma_L,u_leg,u_pitch,u_yaw,F_x,F_y,F_n,"
       "mu,x,y,z,recovering";
  for (const auto& n : r.constraint_names) f << ",c[" << n << "]";
  f << "\n";
  for (const auto& s : r.samples) {
    f << s.t << ',' << s.q(0) << ',' << s.q(1) << ',' << s.q(5) << ',' << s.dq(0) << ',' << s.dq(1) << ','
      << s.dq(5) << ',' << s.theta_target << ',' << s.L_target << ',' << s.sigma(0) << ',' << s.sigma(1);
    for (int i = 0; i < 3; ++i) f << ',' << s.u(i);
    for (int i = 0; i < 3; ++i) f << ',' << s.F(i);
    f << ',' << s.mu << ',' << s.mass_world.x() << ',' << s.mass_world.y() << ',' << s.mass_world.z() << ','
      << int(s.recovering);
    for (int i = 0; i < s.c.size(); ++i) f << ',' << s.c(i);
    f << "\n";
  }
}

void plot(const fs::path& out, const std::vector<std::string>& names) {
  const std::string P = (out / "vlip_primer_primed.csv").string(), U = (out / "vlip_primer_unprimed.csv").string();
  const fs::path script = out / "vlip_primer.gp";
  std::ofstream g(script);
  g << "set datafile separator ','\nset terminal pngcairo size 1200,900 noenhanced\nset key outside right\n"
    << "set grid\nP='" << P << "'\nU='" << U << "'\nd=180/pi\n";
  // States (paper Fig. 2).
  g << "set output '" << (out / "vlip_primer_states.png").string() << "'\nset multiplot layout 3,1\n"
    << "set ylabel 'pendulum angle [deg]'\nplot U u 1:($2*d) w l t 'unprimed', P u 1:($2*d) w l t 'primed', "
       "P u 1:($8*d) w l dt 2 t 'target r(phi)', 5 w l lw 2 lc 'red' t '5 deg bound'\n"
    << "set ylabel 'leg length [m]'\nplot U u 1:3 w l t 'unprimed', P u 1:3 w l t 'primed', P u 1:9 w l dt 2 t 'target'\n"
    << "set ylabel 'heading [rad]'\nset xlabel 't [s]'\nplot U u 1:4 w l t 'unprimed', P u 1:4 w l t 'primed'\n"
    << "unset multiplot\nunset xlabel\n";
  // GRF against the friction cone (paper Fig. 3).
  g << "set output '" << (out / "vlip_primer_grf.png").string() << "'\nset multiplot layout 3,1\n"
    << "set ylabel '|F_x|/F_n'\nset yrange [0:0.6]\nplot U u 1:(abs($15)/$17) w l t 'unprimed', P u 1:(abs($15)/$17) w l t 'primed', "
       "P u 1:18 w l lw 2 lc 'red' t 'mu(t)'\n"
    << "set ylabel '|F_y|/F_n'\nplot U u 1:(abs($16)/$17) w l t 'unprimed', P u 1:(abs($16)/$17) w l t 'primed', "
       "P u 1:18 w l lw 2 lc 'red' t 'mu(t)'\n"
    << "set autoscale y\nset ylabel 'F_n [N]'\nset xlabel 't [s]'\nplot U u 1:17 w l t 'unprimed', P u 1:17 w l t 'primed', "
       "20 w l lw 2 lc 'red' t '20 N'\nunset multiplot\nunset xlabel\n";
  // All constraints, primed (top) and unprimed (bottom) (paper Fig. 4), each divided by a scale.
  g << "set output '" << (out / "vlip_primer_constraints.png").string() << "'\nset multiplot layout 2,1\n";
  for (const char* which : {"P", "U"}) {
    g << "set title '" << (which[0] == 'P' ? "primed" : "unprimed") << "'\nset ylabel 'constraint / scale'\n"
      << "set yrange [-1:2]\nplot ";
    for (std::size_t i = 0; i < names.size(); ++i) {
      const double scale = names[i] == "pendulum angle" ? 5 * M_PI / 180 : names[i] == "normal force" ? 20.0 : 46.1;
      g << (i ? ", " : "") << which << " u 1:($" << 23 + i << "/" << scale << ") w l t '" << names[i] << "'";
    }
    g << ", 0 w l lw 2 lc 'black' t ''\n";
  }
  g << "unset multiplot\n";
  g.close();
  walk_example::runGnuplot(script, "the vlip_primer plots");
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path out = argc > 1 ? fs::path(argv[1]) : fs::path("out");
  fs::create_directories(out);
  const vlip_scenario::Config cfg;
  const auto unprimed = vlip_scenario::run(false, cfg);
  const auto primed = vlip_scenario::run(true, cfg);
  for (const auto* r : {&unprimed, &primed})
    if (r->summary.status != primer::Status::Ok) {
      std::cerr << "vlip_primer: simulation failed: " << r->summary.message << "\n";
      return 1;
    }
  writeCsv(out / "vlip_primer_unprimed.csv", unprimed);
  writeCsv(out / "vlip_primer_primed.csv", primed);
  plot(out, primed.constraint_names);
  std::printf("steps: unprimed %d, primed %d in %.1f s\n", unprimed.summary.steps, primed.summary.steps, cfg.t_end);
  std::printf("vlip_primer: unprimed_violation_fraction=%.4f primed_violation_fraction=%.4f primed_max_violation=%.4g "
              "primed_recovery_ms=%.0f samples=%ld\n",
              unprimed.summary.violationFraction(), primed.summary.violationFraction(), primed.summary.max_violation,
              1e3 * primed.summary.longest_episode, primed.summary.samples);
  return 0;
}
