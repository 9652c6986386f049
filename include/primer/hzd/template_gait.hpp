#pragma once
// A walk of a spatial biped through its template: the references of the template embedding
// (template_embedding.hpp) over a step. The centre of mass follows the 3D VLIP's gait
// (vlip_gait.hpp: the linear inverted pendulum's θ(φ), L(φ)), mirrored onto the full robot's left
// stance (the VLIP's mass passes left of its foot, the full robot's centre of mass right of its
// left foot: φ = −φ_VLIP); the torso is held level, heading along x; the swing foot is carried from
// where it left the ground to the template's next foothold, lifted to `clearance` and crossing the
// ground at s = 1 moving down; the thrusters' pitch at spec.thruster_pitch (the speed loop,
// template_thrust.hpp, turns it). The references repeat every step in
// the mirrored stance coordinates the relabelling (impact.hpp) keeps.
#include <algorithm>
#include <cmath>

#include "primer/hzd/task_space_law.hpp"
#include "primer/hzd/template_embedding.hpp"
#include "primer/hzd/virtual_constraints.hpp"
#include "primer/hzd/vlip_gait.hpp"
#include "primer/model/loop_closure.hpp"

namespace primer {

struct TemplateGaitSpec {
  VlipGaitSpec vlip;            ///< the template's walk: height, lateral distance w, speed, step time
  double clearance = 0.04;      ///< the swing foot's height at mid-step, m
  double thruster_pitch = 0;    ///< the thrusters' pitch reference, rad (forward tilt)
  double thrust_share = 0.3;    ///< κ: the share of the weight the thrusters carry; the template
                                ///< walks in gravity (1 − κ) g, so the law needs thrust ≈ κ m g,
                                ///< which leaves fans that push one way room to correct both ways
};

struct TemplateGait {
  TemplateGaitSpec spec;
  VlipGait vlip;               ///< θ(s), L(s) in the VLIP's normalised phase
  Eigen::Vector3d foothold;    ///< the next stance foot from this one on the orbit: (step length, −2 w cosh(ωT/2), 0)
  double dphi_plus = 0;        ///< φ̇ at the start of a step (the full robot's sign)
  double lip_omega = 0;        ///< the LIP's rate √((1 − κ) g / z), 1/s
};

/// The template's gait for the full robot `full` (its gravity), from the VLIP model `vlip` (vlip()).
PRIMER_INLINE TemplateGait designTemplateGait(const Model& vlip, const Model& full, const TemplateGaitSpec& spec);

/// The normalised phase s of the full robot's heading φ.
inline double templatePhase(const TemplateGait& g, double phi) {
  return (-phi - g.vlip.vc.theta_plus) / g.vlip.vc.phaseSpan();
}

/// The template orbit's centre-of-mass velocity (world, the full robot's left stance) where its
/// heading is φ: the LIP's (v cosh ωt, −w ω sinh ωt, 0) at the time t its centre of mass is at
/// heading φ, tan φ = −(w ω / v) coth ωt. Outside the step's headings t is held at ±T/2.
PRIMER_INLINE Eigen::Vector3d templateVelocity(const TemplateGait& g, double phi);

/// The references of embedding e's rows (θ, L, torso, swing foot, thruster pitches: the order of
/// makeTemplateEmbedding with a torso, one point and the joints) at the phase ed holds, for a step
/// whose swing foot started at swing_start with the stance foot at stance_foot (world). The swing
/// foot goes to the orbit's foothold. No allocation.
PRIMER_INLINE void templateReference(const TemplateGait& g, const TemplateEmbedding& e, const EmbeddingData& ed,
                                     const Eigen::Vector3d& stance_foot, const Eigen::Vector3d& swing_start,
                                     OutputReference& ref, const OutputTransition* transition = nullptr);

/// The post-impact transition (Morris and Grizzle 2009, as beginTransition for the planar bipeds):
/// from the output error y, ẏ at a step's first state (phase ed.phi), the cubic c(s) added to the
/// reference that makes y = 0, ẏ = 0 there and vanishes with its slope `length` later in s.
/// No transition (end = −1) when the phase does not move.
PRIMER_INLINE void beginTemplateTransition(const TemplateGait& g, const EmbeddingData& ed, const Eigen::VectorXd& y,
                                           const Eigen::VectorXd& dy, double length, OutputTransition& t);

/// A state at the start of a step on the gait's manifold (y = 0, ẏ = 0, φ̇ = dphi_plus), the stance
/// foot at the origin, the loops closed, the torso's yaw 0 and still when the embedding leaves it
/// free: Newton's method from `guess` on the outputs, the loops, p_1 and φ. ModelError when it
/// does not converge.
PRIMER_INLINE void templateInitialState(const Model& m, const TemplateEmbedding& e, const TemplateGait& g,
                                        const Eigen::VectorXd& guess, Eigen::VectorXd& q, Eigen::VectorXd& qd);

#if PRIMER_DEFINITIONS

PRIMER_INLINE TemplateGait designTemplateGait(const Model& vlip, const Model& full, const TemplateGaitSpec& spec) {
  TemplateGait g;
  g.spec = spec;
  Model v = vlip;
  v.gravity = (1 - spec.thrust_share) * full.gravity;
  g.vlip = designVlipGait(v, spec.vlip);
  const double om = std::sqrt(-v.gravity.z() / spec.vlip.height);
  g.foothold = Eigen::Vector3d(g.vlip.step_length, -2 * spec.vlip.lateral * std::cosh(om * spec.vlip.duration / 2), 0);
  g.dphi_plus = -g.vlip.dtheta_plus;
  g.lip_omega = om;
  return g;
}

PRIMER_INLINE Eigen::Vector3d templateVelocity(const TemplateGait& g, double phi) {
  // On the LIP (x, y) = (v/ω sinh ωt, w cosh ωt) at the VLIP's heading −φ: coth ωt = v tan(−φ) / (w ω),
  // so tanh ωt = (w ω / v) cot(−φ).
  const VlipGaitSpec& sp = g.spec.vlip;
  const double om = g.lip_omega, half = std::tanh(om * sp.duration / 2);
  const double a = std::clamp(sp.lateral * om / sp.speed * std::cos(phi) / -std::sin(phi), -half, half);
  const double ot = std::atanh(a);
  return Eigen::Vector3d(sp.speed * std::cosh(ot), -sp.lateral * om * std::sinh(ot), 0);
}

PRIMER_INLINE void templateReference(const TemplateGait& g, const TemplateEmbedding& e, const EmbeddingData& ed,
                                     const Eigen::Vector3d& stance_foot, const Eigen::Vector3d& swing_start,
                                     OutputReference& ref, const OutputTransition* transition) {
  const double span = g.vlip.vc.phaseSpan(), s = templatePhase(g, ed.phi), ds = -1 / span;
  ref.yd.setZero();
  ref.dyd.setZero();
  ref.ddyd.setZero();
  // θ and L: the VLIP's Bezier polynomials in s (d/dφ = ds/dφ d/ds), continued along their end
  // tangents outside [0, 1] (a step that starts early or ends late; the polynomials themselves
  // leave the orbit fast there).
  const double sc = std::clamp(s, 0.0, 1.0);
  bezier(g.vlip.vc.bezier_coeffs, sc, ref.yd.head<2>(), ref.dyd.head<2>(), ref.ddyd.head<2>());
  if (sc != s) {
    ref.yd.head<2>() += ref.dyd.head<2>() * (s - sc);
    ref.ddyd.head<2>().setZero();
  }
  ref.dyd.head<2>() *= ds;
  ref.ddyd.head<2>() *= ds * ds;
  int row = 2 + e.torsoRows();
  if (!e.points.empty()) {
    // Across: b(s) = 10s³ − 15s⁴ + 6s⁵ on [0, 1] (held outside), at rest at both ends; up:
    // c s² (1 − s) with c = 27 h / 4 (apex h at s = 2/3), leaving the ground at rest (it was the
    // stance foot) and landing moving down.
    const Eigen::Vector3d target = stance_foot + g.foothold,
                          across = target - swing_start;
    const double x = std::clamp(s, 0.0, 1.0), inside = (s > 0 && s < 1) ? 1.0 : 0.0;
    const double b = x * x * x * (10 - 15 * x + 6 * x * x), db = inside * 30 * x * x * (1 - x) * (1 - x),
                 ddb = inside * 60 * x * (1 - x) * (1 - 2 * x);
    const double c = 27 * g.spec.clearance / 4;
    for (int k = 0; k < 2; ++k) {
      ref.yd(row + k) = swing_start(k) + across(k) * b;
      ref.dyd(row + k) = across(k) * db * ds;
      ref.ddyd(row + k) = across(k) * ddb * ds * ds;
    }
    const double up = std::max(s, 0.0);  // on the ground until the step starts
    ref.yd(row + 2) = swing_start.z() + across.z() * b + c * up * up * (1 - up);
    ref.dyd(row + 2) = (across.z() * db + c * (2 * up - 3 * up * up)) * ds;
    ref.ddyd(row + 2) = (across.z() * ddb + (s > 0 ? c * (2 - 6 * s) : 0.0)) * ds * ds;
    row += 3 * int(e.points.size());
  }
  for (std::size_t j = 0; j < e.joints.size(); ++j) ref.yd(row + int(j)) = g.spec.thruster_pitch;
  if (transition && transition->active(s) && transition->coeffs.rows() == ref.yd.size())
    transition->add(s, ref.yd, ref.dyd, ref.ddyd, ds);
}

PRIMER_INLINE void beginTemplateTransition(const TemplateGait& g, const EmbeddingData& ed, const Eigen::VectorXd& y,
                                           const Eigen::VectorXd& dy, double length, OutputTransition& t) {
  t.end = -1;
  const double sd = -ed.dphi / g.vlip.vc.phaseSpan();  // ds/dt
  if (!(length > 0) || !(std::abs(sd) > 1e-9) || t.coeffs.rows() != y.size() || t.coeffs.cols() != 4) return;
  t.start(templatePhase(g, ed.phi), length, y, dy / sd);  // the error and its slope in s
}

PRIMER_INLINE void templateInitialState(const Model& m, const TemplateEmbedding& held, const TemplateGait& g,
                                        const Eigen::VectorXd& guess, Eigen::VectorXd& q, Eigen::VectorXd& qd) {
  TemplateEmbedding e = held;  // a torso's yaw left free by the walk starts at 0
  if (e.torso >= 0 && !e.torso_yaw) {
    e.torso_yaw = true;
    e.names.insert(e.names.begin() + 4, "torso_yaw");
  }
  const int n = e.size(), nl = m.nl(), nq = m.nq;
  if (n + nl + 3 + 1 != nq)
    throw ModelError(m.source + ": templateInitialState needs as many outputs as the stance has degrees of freedom "
                                "less one (the phase)");
  const double phi0 = -g.vlip.vc.theta_plus;
  const Eigen::Vector3d foot = Eigen::Vector3d::Zero(), swing_start(-g.foothold.x(), g.foothold.y(), 0);
  Data<double> d(m);
  EmbeddingData ed(m, e);
  OutputReference ref(n);
  Eigen::MatrixXd A(nq, nq);
  Eigen::VectorXd r(nq);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nq);
  q = guess;
  auto system = [&](const Eigen::VectorXd& x) {
    evaluateEmbedding(m, e, d, ed, x, zero);
    templateReference(g, e, ed, foot, swing_start, ref);
    loopTerms(m, d, zero);
    A.topRows(n) = ed.J - ref.dyd * ed.Jphi;
    r.head(n) = ed.h - ref.yd;
    A.middleRows(n, nl) = d.loop.J;
    r.segment(n, nl) = d.loop.phi;
    A.middleRows(n + nl, 3).setZero();
    for (int k = 0; k < 3; ++k) {
      A(n + nl + k, m.p1[k]) = 1;
      r(n + nl + k) = x(m.p1[k]);
    }
    A.bottomRows(1) = ed.Jphi;
    r(nq - 1) = ed.phi - phi0;
  };
  for (int it = 0; it < 50; ++it) {
    system(q);
    if (r.cwiseAbs().maxCoeff() < 1e-12) break;
    q -= A.fullPivLu().solve(r);
  }
  system(q);
  if (!(r.cwiseAbs().maxCoeff() < 1e-10))
    throw ModelError(m.source + ": templateInitialState: Newton's method did not reach the gait's manifold "
                                "(residual " + std::to_string(r.cwiseAbs().maxCoeff()) + "); give a closer guess");
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nq);
  rhs(nq - 1) = g.dphi_plus;
  qd = A.fullPivLu().solve(rhs);
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
