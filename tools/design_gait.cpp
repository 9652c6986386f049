// design_gait: offline design of periodic, hybrid-invariant HZD walking gaits for the two planar
// bipeds shipped in models/, written as gait files (hzd/gait.hpp).
//
//   design_gait [three|five|all] [OUT_DIR]      (default: all, OUT_DIR = primer's models/)
//
// Decision variables: the pre-impact pose (θ⁻ and the outputs at s = 1, parametrised so that the
// swing foot is on the ground), the Bezier columns α_2 … α_{M−1}, and θ̇⁺. α_0, α_1 and θ⁺ follow
// from the impact map (makeImpactInvariant, hzd/poincare.hpp), so the zero dynamics are hybrid
// invariant by construction. Constraints (all evaluated on the zero-dynamics orbit, i.e.
// algebraically in (θ, θ̇), Section 4 of the paper):
//   periodicity   δ² (a ζ⁺ + b) = ζ⁺  with ζ = ½θ̇²     (fixed point of the restricted map)
//   stability     a δ² ≤ 0.8;  ½θ̇² ≥ ζ_min along the step (no stall)
//   GRF           F_N ≥ 0.3 m g, |F_T|/F_N ≤ 0.5 in stance; impulse normal > 0, ratio ≤ 0.5
//                 (margins below the required 0.6), old stance foot lifts off after impact
//   torques       |u| ≤ 0.9 × URDF effort;   joints inside their URDF ranges (margin 0.05 rad)
//   swing foot    above ground mid-step, moving down at impact
//   walking       speed and step length inside the robot's band.
// Cost: ∫|u|² dt per metre. Solved with NLopt's COBYLA (derivative-free, handles the equality).
#include <algorithm>
#include <cmath>
#include <functional>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <nlopt.hpp>

#include "primer/hzd/gait.hpp"
#include "primer/hzd/gait_report.hpp"
#include "primer/hzd/poincare.hpp"
#include "primer/hzd/transversality.hpp"
#include "primer/model/robots.hpp"

using namespace primer;

namespace {

struct Problem {
  std::string name, file;
  Model model;
  Gait gait;  // template: outputs, phase, gains, relabelling
  int M = 5;
  int n_pose = 0;  // pose parameters before the Bezier columns
  double speed_lo = 0.5, speed_hi = 1.0, step_lo = 0.3, step_hi = 0.5;
  double clear_lo = 0.0, clear_hi = 0.9, min_clearance = 0.02;
  // Pre-impact outputs α_M and θ⁻ from the pose parameters.
  std::function<void(const double*, VirtualConstraints&)> pose;
  std::vector<double> x0, lb, ub;
};

constexpr int kZdSteps = 200;

/// Everything the optimiser looks at, for parameter vector x.
struct Eval {
  VirtualConstraints vc;
  double dtheta_plus = 0;
  ZeroDynamicsMap zd;
  GaitReport rep;
  ManifoldImpact imp;
  double cost = 1e6;
  std::vector<double> c;  // inequality constraints c ≤ 0
  double periodicity = 0; // equality = 0
  bool ok = false;
};

void unpack(const Problem& P, const double* x, VirtualConstraints& vc, double& dtheta_plus) {
  vc = P.gait.vc;
  const int n = vc.size();
  vc.bezier_coeffs = Eigen::MatrixXd::Zero(n, P.M + 1);
  P.pose(x, vc);
  int k = P.n_pose;
  for (int col = 2; col <= P.M - 1; ++col)
    for (int i = 0; i < n; ++i) vc.bezier_coeffs(i, col) = x[k++];
  dtheta_plus = x[k];
}

Eval evaluate(const Problem& P, const double* x) {
  Eval e;
  unpack(P, x, e.vc, e.dtheta_plus);
  const Model& m = P.model;
  const double mg = m.totalMass() * 9.81;
  const int nc = 13;
  e.c.assign(nc, 1.0);
  if (makeImpactInvariant(m, e.vc, P.gait.relabeling) != Status::Ok) return e;
  e.imp = manifoldImpact(m, e.vc, P.gait.relabeling);
  e.zd = zeroDynamicsMap(m, e.vc, P.gait.gains, P.gait.relabeling, kZdSteps);
  if (e.zd.status != Status::Ok || e.imp.status != Status::Ok) return e;
  const double zp = 0.5 * e.dtheta_plus * e.dtheta_plus;
  const double d2 = e.zd.delta * e.zd.delta;
  e.periodicity = d2 * (e.zd.a * zp + e.zd.b) - zp;
  e.rep = gaitReport(m, e.vc, P.gait.gains, P.gait.relabeling, e.zd, e.dtheta_plus, 60, P.clear_lo, P.clear_hi);
  if (e.rep.status != Status::Ok) return e;
  const GaitReport& r = e.rep;
  int i = 0;
  e.c[i++] = e.zd.eigenvalue() - 0.8;
  e.c[i++] = 0.1 - r.min_zeta;
  e.c[i++] = (0.3 * mg - r.min_normal_force) / mg;
  e.c[i++] = r.max_friction_ratio - 0.5;
  e.c[i++] = r.impact_friction_ratio - 0.5;
  e.c[i++] = -r.impact_normal;
  e.c[i++] = 0.02 - r.liftoff_velocity;
  e.c[i++] = r.max_torque_ratio - 0.9;
  e.c[i++] = 0.05 - r.joint_limit_margin;
  e.c[i++] = (P.min_clearance - r.min_swing_height) * 10;
  e.c[i++] = e.imp.swing_vz * e.dtheta_plus / e.zd.delta + 0.05;  // swing foot moving down at impact
  e.c[i++] = std::max(P.speed_lo - r.speed, r.speed - P.speed_hi);
  e.c[i++] = std::max(P.step_lo - r.step_length, r.step_length - P.step_hi);
  for (double& v : e.c)
    if (!std::isfinite(v)) v = 1.0;
  e.cost = std::isfinite(r.effort) ? r.effort / 1000.0 : 1e6;
  e.ok = true;
  return e;
}

struct Cache {
  const Problem* P;
  std::vector<double> x;
  Eval e;
  long evals = 0;
  const Eval& at(const double* xp, unsigned n) {
    if (x.size() != n || !std::equal(x.begin(), x.end(), xp)) {
      x.assign(xp, xp + n);
      e = evaluate(*P, xp);
      ++evals;
    }
    return e;
  }
};

double objective(unsigned n, const double* x, double*, void* data) {
  return static_cast<Cache*>(data)->at(x, n).cost;
}
void inequalities(unsigned m, double* result, unsigned n, const double* x, double*, void* data) {
  const Eval& e = static_cast<Cache*>(data)->at(x, n);
  for (unsigned i = 0; i < m; ++i) result[i] = e.c[i];
}
double equality(unsigned n, const double* x, double*, void* data) {
  const Eval& e = static_cast<Cache*>(data)->at(x, n);
  return e.ok ? e.periodicity : 1.0;
}

double maxViolation(const Eval& e) {
  double v = std::abs(e.periodicity);
  for (double c : e.c) v = std::max(v, c);
  return v;
}

/// Initial interior columns: straight between α_1 and α_{M−1} after the impact construction,
/// plus a swing-knee bump for clearance.
void seedInterior(Problem& P, const std::vector<double>& knee_bump) {
  VirtualConstraints vc;
  double dtp;
  unpack(P, P.x0.data(), vc, dtp);
  makeImpactInvariant(P.model, vc, P.gait.relabeling);
  int k = P.n_pose;
  for (int col = 2; col <= P.M - 1; ++col) {
    const double t = double(col - 1) / (P.M - 2);
    for (int i = 0; i < vc.size(); ++i) {
      double v = (1 - t) * vc.bezier_coeffs(i, 1) + t * vc.bezier_coeffs(i, P.M - 1);
      if (col < P.M - 1) v += knee_bump[i];
      P.x0[k++] = v;
    }
  }
}

Problem threeLink() {
  Problem P;
  P.name = "three";
  P.file = "three_link_gait.txt";
  P.model = threeLinkBiped();
  const Model& m = P.model;
  P.M = 5;
  Gait& g = P.gait;
  g.model_file = "three_link_biped.urdf";
  g.vc.outputs = {m.coordinate("left_hip"), m.coordinate("right_hip")};
  g.vc.phase = Eigen::VectorXd::Zero(m.nq);
  g.vc.phase(m.qn) = 1.0;
  g.gains.Kp = 400 * Eigen::MatrixXd::Identity(2, 2);
  g.gains.Kd = 40 * Eigen::MatrixXd::Identity(2, 2);
  g.gains.control_inputs = {0, 1};
  g.swaps = {{"left_hip", "right_hip"}};
  g.swing_link = "right_leg";
  g.swing_point = Eigen::Vector3d(0, 0, -1.0);
  g.relabeling = Relabeling::make(m, g.swaps, g.swing_link, g.swing_point);
  // Pose: θ⁻ = q_n⁻ and the torso pitch φ_T = q_n − left_hip at impact; the swing leg mirrors
  // the stance leg (pitch −θ⁻) so that the foot is on the ground: right_hip = left_hip − 2θ⁻.
  P.n_pose = 2;
  P.pose = [](const double* x, VirtualConstraints& vc) {
    const double th = x[0], torso = x[1];
    vc.theta_minus = th;
    const int M = int(vc.bezier_coeffs.cols()) - 1;
    vc.bezier_coeffs(0, M) = th - torso;
    vc.bezier_coeffs(1, M) = th - torso - 2 * th;
  };
  // 3-link legs are rigid: the swing foot necessarily passes through ground level near
  // mid-stance (ignored, as in Grizzle-Abba-Plestan 2001); require clearance in the second half.
  P.clear_lo = 0.55;
  P.clear_hi = 0.85;
  P.min_clearance = 0.01;
  P.speed_lo = 0.7;
  P.speed_hi = 1.2;
  P.step_lo = 0.4;
  P.step_hi = 0.6;
  // x = [θ⁻, φ_T, α_2 (2), α_3 (2), α_4 (2), θ̇⁺]
  const int n = P.n_pose + 2 * (P.M - 2) + 1;
  P.x0.assign(n, 0.0);
  P.x0[0] = 0.25;
  P.x0[1] = 0.15;
  // α_{M−1}: the last columns' slope gives q̇_out at impact; start from α_M.
  VirtualConstraints vc = g.vc;
  vc.bezier_coeffs = Eigen::MatrixXd::Zero(2, P.M + 1);
  P.pose(P.x0.data(), vc);
  const double dth = 0.5;  // approx Δθ
  P.x0[P.n_pose + 2 * (P.M - 3)] = vc.bezier_coeffs(0, P.M) - dth / P.M * 1.0;
  P.x0[P.n_pose + 2 * (P.M - 3) + 1] = vc.bezier_coeffs(1, P.M) - dth / P.M * (-0.5);
  P.x0[n - 1] = 1.2;
  seedInterior(P, {0.0, 0.0});
  P.lb.assign(n, -3.0);
  P.ub.assign(n, 3.0);
  P.lb[0] = 0.12; P.ub[0] = 0.4;
  P.lb[1] = -0.3; P.ub[1] = 0.5;
  P.lb[n - 1] = 0.2; P.ub[n - 1] = 4.0;
  return P;
}

Problem fiveLink() {
  Problem P;
  P.name = "five";
  P.file = "five_link_gait.txt";
  P.model = fiveLinkBiped();
  const Model& m = P.model;
  P.M = 5;
  Gait& g = P.gait;
  g.model_file = "five_link_biped.urdf";
  g.vc.outputs = {m.coordinate("left_knee"), m.coordinate("left_hip"), m.coordinate("right_hip"),
                  m.coordinate("right_knee")};
  // Phase: angle of the virtual stance leg (foot to hip), θ = q_n − ½ left_knee (equal femur
  // and tibia lengths); it increases monotonically through a step.
  g.vc.phase = Eigen::VectorXd::Zero(m.nq);
  g.vc.phase(m.qn) = 1.0;
  g.vc.phase(m.coordinate("left_knee")) = -0.5;
  g.gains.Kp = 400 * Eigen::MatrixXd::Identity(4, 4);
  g.gains.Kd = 40 * Eigen::MatrixXd::Identity(4, 4);
  g.gains.control_inputs = {0, 1, 2, 3};
  g.swaps = {{"left_hip", "right_hip"}, {"left_knee", "right_knee"}};
  g.swing_link = "right_tibia";
  g.swing_point = Eigen::Vector3d(0, 0, -0.4);
  g.relabeling = Relabeling::make(m, g.swaps, g.swing_link, g.swing_point);
  // Pose at impact: θ⁻, stance knee k_s, swing knee k_w, torso pitch φ_T. The swing leg's
  // virtual-leg angle ψ follows from foot height 0: 2L cos ψ cos(k_w/2) = 2L cos θ⁻ cos(k_s/2).
  P.n_pose = 4;
  P.pose = [](const double* x, VirtualConstraints& vc) {
    const double th = x[0], ks = x[1], kw = x[2], torso = x[3];
    vc.theta_minus = th;
    const double ratio = std::min(1.0, std::cos(th) * std::cos(0.5 * ks) / std::cos(0.5 * kw));
    const double psi = -std::acos(ratio);
    const double stance_femur = th - 0.5 * ks, swing_femur = psi - 0.5 * kw;
    const int M = int(vc.bezier_coeffs.cols()) - 1;
    vc.bezier_coeffs(0, M) = ks;
    vc.bezier_coeffs(1, M) = stance_femur - torso;
    vc.bezier_coeffs(2, M) = swing_femur - torso;
    vc.bezier_coeffs(3, M) = kw;
  };
  P.clear_lo = 0.15;
  P.clear_hi = 0.85;
  P.min_clearance = 0.03;
  P.speed_lo = 0.65;
  P.speed_hi = 1.0;
  P.step_lo = 0.35;
  P.step_hi = 0.5;
  const int n = P.n_pose + 4 * (P.M - 2) + 1;
  P.x0.assign(n, 0.0);
  P.x0[0] = 0.22;
  P.x0[1] = 0.25;
  P.x0[2] = 0.25;
  P.x0[3] = 0.05;
  VirtualConstraints vc = g.vc;
  vc.bezier_coeffs = Eigen::MatrixXd::Zero(4, P.M + 1);
  P.pose(P.x0.data(), vc);
  const double dth = 0.44;
  // Slopes at impact (d q_out / dθ): stance knee 0, stance hip 1, swing hip −0.5, swing knee 0.
  const double slope[4] = {0.0, 1.0, -0.5, 0.0};
  for (int i = 0; i < 4; ++i) P.x0[P.n_pose + 4 * (P.M - 3) + i] = vc.bezier_coeffs(i, P.M) - dth / P.M * slope[i];
  P.x0[n - 1] = 1.5;
  seedInterior(P, {0.0, 0.0, 0.0, 0.7});
  P.lb.assign(n, -3.0);
  P.ub.assign(n, 3.0);
  P.lb[0] = 0.1; P.ub[0] = 0.4;
  P.lb[1] = 0.02; P.ub[1] = 1.0;
  P.lb[2] = 0.02; P.ub[2] = 1.0;
  P.lb[3] = -0.3; P.ub[3] = 0.4;
  P.lb[n - 1] = 0.2; P.ub[n - 1] = 5.0;
  return P;
}

void printEval(const Eval& e) {
  const GaitReport& r = e.rep;
  std::printf("  theta+ %.4f theta- %.4f dtheta+ %.4f  eig %.4f  periodicity %.2e  viol %.3e\n",
              e.vc.theta_plus, e.vc.theta_minus, e.dtheta_plus, e.zd.eigenvalue(), e.periodicity,
              maxViolation(e));
  std::printf("  speed %.3f m/s  step %.3f m  period %.3f s  effort %.1f\n", r.speed, r.step_length,
              r.period, r.effort);
  std::printf("  friction %.3f (impact %.3f)  Fmin %.1f N  impulse_n %.2f  torque %.1f N m (%.2f of limit)\n",
              r.max_friction_ratio, r.impact_friction_ratio, r.min_normal_force, r.impact_normal,
              r.max_abs_torque, r.max_torque_ratio);
  std::printf("  clearance %.4f  liftoff %.3f  joint margin %.3f  min zeta %.3f  |alpha|min %.3f\n",
              r.min_swing_height, r.liftoff_velocity, r.joint_limit_margin, r.min_zeta, r.min_abs_alpha);
  std::printf("  c:");
  for (double c : e.c) std::printf(" %.3f", c);
  std::printf("\n");
}

bool design(Problem& P, const std::string& out_dir) {
  std::printf("== %s-link biped (%s)\n", P.name.c_str(), P.model.source.c_str());
  Cache cache{&P, {}, {}, 0};
  std::vector<double> x = P.x0;
  std::printf(" initial guess:\n");
  printEval(evaluate(P, x.data()));
  const unsigned n = unsigned(x.size());
  double best_viol = 1e9;
  for (int round = 0; round < 4; ++round) {
    nlopt::opt opt(nlopt::LN_COBYLA, n);
    opt.set_lower_bounds(P.lb);
    opt.set_upper_bounds(P.ub);
    opt.set_min_objective(objective, &cache);
    const unsigned nc = unsigned(evaluate(P, x.data()).c.size());
    opt.add_inequality_mconstraint(inequalities, &cache, std::vector<double>(nc, 1e-6));
    opt.add_equality_constraint(equality, &cache, 1e-9);
    opt.set_maxeval(6000);
    opt.set_xtol_rel(1e-7);
    std::vector<double> step(n, 0.02);
    step[n - 1] = 0.05;
    opt.set_initial_step(step);
    double f = 0;
    try {
      opt.optimize(x, f);
    } catch (const std::exception& ex) {
      std::printf(" round %d: nlopt stopped: %s\n", round, ex.what());
    }
    const Eval e = evaluate(P, x.data());
    best_viol = maxViolation(e);
    std::printf(" round %d (%ld evaluations): cost %.3f\n", round, cache.evals, e.cost);
    printEval(e);
    if (best_viol < 1e-6 && round >= 1) break;
  }
  Eval e = evaluate(P, x.data());
  if (maxViolation(e) > 1e-5) {
    std::printf(" %s-link: no feasible gait found (max violation %.3e)\n", P.name.c_str(), maxViolation(e));
    return false;
  }
  // Exact fixed point of the final gait (removes the equality tolerance).
  Gait g = P.gait;
  g.vc = e.vc;
  const ZeroDynamicsMap zd = zeroDynamicsMap(P.model, g.vc, g.gains, g.relabeling, 1000);
  g.dtheta_plus = zd.fixedPoint();
  const GaitReport r = gaitReport(P.model, g.vc, g.gains, g.relabeling, zd, g.dtheta_plus, 400, P.clear_lo, P.clear_hi);
  const TransversalityReport tr = transversalityAlongGait(P.model, g.vc, g.gains, 400);
  g.info["speed"] = r.speed;
  g.info["step_length"] = r.step_length;
  g.info["period"] = r.period;
  g.info["max_friction_ratio"] = r.max_friction_ratio;
  g.info["impact_friction_ratio"] = r.impact_friction_ratio;
  g.info["min_normal_force"] = r.min_normal_force;
  g.info["max_torque"] = r.max_abs_torque;
  g.info["zero_dynamics_eigenvalue"] = zd.eigenvalue();
  g.info["min_swing_clearance"] = r.min_swing_height;
  g.info["min_abs_alpha"] = tr.min_abs_alpha;
  g.info["min_rcond_decoupling"] = tr.min_rcond;
  const std::string path = out_dir + "/" + P.file;
  saveGait(path, g, P.model,
           "HZD walking gait for " + g.model_file + ", written by tools/design_gait (COBYLA).\n"
           "Format: include/primer/hzd/gait.hpp and docs/theory.md (Gait files).\n"
           "Feasibility margins used in the design: |F_T|/F_N <= 0.5 in stance and at impact,\n"
           "|u| <= 0.9 effort, F_N >= 0.3 m g. The `info` lines are design results, not inputs.");
  std::printf(" wrote %s: speed %.3f m/s, step %.3f m, friction %.3f / impact %.3f, torque %.1f N m, eig %.4f\n",
              path.c_str(), r.speed, r.step_length, r.max_friction_ratio, r.impact_friction_ratio,
              r.max_abs_torque, zd.eigenvalue());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string which = argc > 1 ? argv[1] : "all";
  const std::string out = argc > 2 ? argv[2] : PRIMER_MODEL_DIR;
  try {
    bool ok = true;
    if (which == "three" || which == "all") {
      Problem P = threeLink();
      ok = design(P, out) && ok;
    }
    if (which == "five" || which == "all") {
      Problem P = fiveLink();
      ok = design(P, out) && ok;
    }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "design_gait: " << e.what() << "\n";
    return 2;
  }
}
