#pragma once
// Shared by three_link_walk and five_link_walk: walks a planar biped on its shipped gait for
// a number of steps from a slightly perturbed state, writes CSV logs and (with gnuplot) plots.
//   OUT/<name>_walk.csv    t, s, q, q̇, u, GRF, y at every 5th integration step
//   OUT/<name>_steps.csv   one row per impact: period, step length, impulse, friction ratio
//   OUT/<name>_stick.csv   segment end points of the robot at 10 instants of one step
//   OUT/<name>_joints.png, <name>_phase.png, <name>_stick.png
//   OUT/<name>_walk.gif    with animate ".gif" (".mp4": .mp4; ".html": a 3D viewer): the walk, animated (animation.hpp)
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "animation.hpp"
#include "primer/hzd/gait.hpp"
#include "primer/hzd/poincare.hpp"
#include "primer/model/robots.hpp"
#include "primer/integrate/csv_log.hpp"

namespace walk_example {

inline void runGnuplot(const std::filesystem::path& script, const std::string& what) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    std::cerr << "warning: gnuplot not found, skipping " << what << "\n";
    return;
  }
  if (std::system(("gnuplot '" + script.string() + "'").c_str()) != 0)
    std::cerr << "warning: gnuplot failed on " << script << "\n";
}

/// The walk's start: on the manifold at θ⁺ with 5 % extra speed and a small torso/hip error.
inline Eigen::VectorXd startState(const primer::Model& m, const primer::Gait& g) {
  Eigen::VectorXd x0 = primer::stateOnManifold(m, g.vc, g.vc.theta_plus, 1.05 * g.dtheta_plus);
  x0(g.vc.outputs[0]) += 0.01;
  return x0;
}

/// `steps` steps of the walker from the start (RK4 at 1 ms): what the examples log and
/// primer_bench times (ExampleWalk).
inline primer::SimResult walkSteps(primer::HzdClosedLoop& sys, const primer::Model& m, const primer::Gait& g,
                                   int steps) {
  primer::SimOptions opt;
  opt.max_events = steps;
  return primer::simulate(sys, startState(m, g), 0.0, 100.0, 1e-3, opt);
}

inline int walk(const std::string& name, const primer::Model& m, const std::string& gait_file,
                const animation::Figure& figure, int steps, const std::filesystem::path& out,
                const std::string& animate) {
  using namespace primer;
  std::filesystem::create_directories(out);
  const Gait g = loadGait(gait_file, m);
  HzdClosedLoop sys(m, g.vc, g.gains, g.relabeling);

  std::vector<std::string> qn;
  for (const auto& c : m.coordinate_names) qn.push_back(c);
  std::vector<std::string> un, yn;
  for (const auto& a : m.actuators) un.push_back("u_" + a.name);
  for (const auto& t : m.thrusters) un.push_back("u_" + t.name);
  for (int k : g.vc.outputs) yn.push_back("y_" + m.coordinate_names[k]);
  CsvLog log((out / (name + "_walk.csv")).string(),
             concatNames({{"t", "s"}, CsvLog::names("q_", qn), CsvLog::names("dq_", qn), un,
                          {"F_x", "F_z"}, yn}));
  long tick = 0;
  // Stick figure: 10 snapshots of step `stick_step`.
  const int stick_step = std::min(10, steps - 1);
  std::vector<std::pair<double, Eigen::VectorXd>> snapshots;
  animation::Recorder rec(m, figure);
  sys.on_step = [&](double t, const Eigen::VectorXd& x, const HzdClosedLoop& w) {
    if (tick++ % 5 == 0) log.row(t, w.phase(), x, w.input(), w.grf(), w.outputs());
    if (int(w.steps().size()) == stick_step) snapshots.emplace_back(t, x);
    if (!animate.empty()) rec.add(t, x.head(m.nq), w.grf(), w.input(), NAN, false, Eigen::VectorXd());
  };
  const SimResult r = walkSteps(sys, m, g, steps);
  if (r.status != Status::Ok) {
    std::cerr << name << ": simulation failed: " << r.message << "\n";
    return 1;
  }

  CsvLog sl((out / (name + "_steps.csv")).string(),
            {"step", "t_impact", "period", "step_length", "impulse_x", "impulse_z", "friction_ratio", "s_minus"});
  double dist = 0;
  for (const auto& s : sys.steps()) {
    sl.row(double(s.index), s.t_impact, s.period, s.step_length, s.impulse, s.friction_ratio, s.s_minus);
    dist += s.step_length;
  }
  sl.close();
  log.close();
  // Stick figure: the legs (one polyline, foot to foot) and the body at 10 evenly spaced
  // snapshots of one step.
  std::vector<animation::Polyline> chains;
  for (std::size_t i = 0; i < figure.stance.size(); ++i) {
    chains.push_back(figure.stance[i]);
    if (i < figure.swing.size()) chains.back().insert(chains.back().end(), figure.swing[i].begin(), figure.swing[i].end());
  }
  chains.insert(chains.end(), figure.body.begin(), figure.body.end());
  {
    std::ofstream st(out / (name + "_stick.csv"));
    st << "snapshot,chain,x,z\n";
    Data<double> d(m);
    const int n = int(snapshots.size());
    for (int k = 0; k < 10 && n > 0; ++k) {
      const Eigen::VectorXd& x = snapshots[std::size_t(k * (n - 1) / 9)].second;
      forwardKinematics(m, d, x.head(m.nq));
      for (std::size_t c = 0; c < chains.size(); ++c) {
        for (const auto& [link, p] : chains[c]) {
          const Eigen::Vector3d w = pointPosition(d, m.point(link, p));
          st << k << "," << c << "," << w.x() + 0.5 * k << "," << w.z() << "\n";
        }
        st << "\n";  // gnuplot: break the polyline
      }
    }
    st.close();
    if (!st) throw Error((out / (name + "_stick.csv")).string() + ": write failed");
  }
  const auto& last = sys.steps().back();
  const double T = sys.steps().back().t_impact - sys.steps().front().t_impact;
  std::cout << name << ": " << sys.steps().size() << " steps in " << r.t << " s, " << dist << " m ("
            << (dist - sys.steps().front().step_length) / T << " m/s after the first step)\n"
            << "  last step: period " << last.period << " s, length " << last.step_length
            << " m, impact friction ratio " << last.friction_ratio << "\n"
            << "  stance: max |F_t|/F_n " << sys.stats().max_friction_ratio << ", min F_n "
            << sys.stats().min_normal_force << " N, max |u| " << sys.stats().max_abs_torque
            << " N m, max |y| " << sys.stats().max_output_error << " rad\n";

  // Plots.
  const auto walk_csv = (out / (name + "_walk.csv")).string();
  const auto gp = out / (name + ".gp");
  std::ofstream s(gp);
  s << "set datafile separator ','\nset key autotitle columnhead\nset grid\n"
    << "set terminal pngcairo noenhanced size 1100,700\n";
  s << "set output '" << (out / (name + "_joints.png")).string() << "'\n"
    << "set title '" << name << ": joint angles over " << steps << " steps'\nset xlabel 't (s)'\n"
    << "set ylabel 'rad'\nplot ";
  const std::vector<int> shape = m.shapeCoordinates();
  for (std::size_t i = 0; i < shape.size(); ++i)
    s << (i ? ", " : "") << "'" << walk_csv << "' using 1:" << 3 + shape[i] << " with lines";
  s << ", '" << walk_csv << "' using 1:" << 3 + m.qn << " with lines\n";
  s << "set output '" << (out / (name + "_phase.png")).string() << "'\n"
    << "set title '" << name << ": phase portrait of q_n (stance pitch)'\nset xlabel 'q_n (rad)'\n"
    << "set ylabel 'dq_n/dt (rad/s)'\nplot '" << walk_csv << "' using " << 3 + m.qn << ":"
    << 3 + m.nq + m.qn << " with lines title 'q_n'\n";
  s << "set output '" << (out / (name + "_stick.png")).string() << "'\n"
    << "set terminal pngcairo noenhanced size 1400,500\nset size ratio -1\n"
    << "set title '" << name << ": one step, 10 snapshots (shifted 0.5 m apart)'\n"
    << "set xlabel 'x (m)'\nset ylabel 'z (m)'\nunset key\n"
    << "plot '" << (out / (name + "_stick.csv")).string()
    << "' using 3:4 with linespoints lw 2 pt 7 ps 0.6, 0 with lines lc rgb 'black'\n";
  s.close();
  runGnuplot(gp, name + " plots");
  if (!animate.empty()) {
    animation::Style st;
    st.title = name + " walk, HZD gait";
    st.weight = m.totalMass() * -m.gravity.z();
    std::cout.flush();  // writeRuns prints with printf
    animation::writeRuns(out, name + "_walk", animate, {{"", rec.run(st)}});
  }
  return 0;
}

}  // namespace walk_example
