#pragma once
// The controller of a spatial biped walking through its template (template_gait.hpp), one tick at a
// time, for any plant (the pinned-foot walker, sim/template_walker.hpp; DART,
// dart/template_walker.hpp): the task-space law (task_space_law.hpp) on the template's reference,
// the post-impact transition begun at each step's start, and, when an input is spare (the torso's
// yaw left free), the thrusters' speed and heading loops (template_thrust.hpp): their pitch
// references and the row that holds their thrusts' sum come from the split of κ m g ẑ, the force
// that pulls the centre of mass's velocity to the template orbit's and the moment that holds the
// torso's heading. The input is saturated at the model's limits.
#include <algorithm>
#include <vector>

#include "primer/hzd/impact.hpp"
#include "primer/hzd/task_space_law.hpp"
#include "primer/hzd/template_gait.hpp"
#include "primer/hzd/template_thrust.hpp"
#include "primer/model/input_limits.hpp"

namespace primer {

struct TemplateControlOptions {
  double omega = 20;         ///< the outputs' bandwidth: K_p = ω² I, K_d = 2 ω I (critically damped)
  double transition = 0.35;  ///< the post-impact transition's length in s (0: none)
  /// The thrusters' loops: k_v = speed_share ω, a quarter of the outputs' bandwidth, so that the
  /// thrusters' pitch (an output at ω) follows it; k_ψ = heading_share ω, half of k_v, so that the
  /// heading's differential pitch leaves the pitch outputs to the speed loop (docs/harpy.md);
  /// 0: no speed loop, no heading loop.
  double speed_share = 0.25;
  double heading_share = 0.125;
};

class TemplateController {
 public:
  /// m, e, g and rl must outlive the controller. ModelError when the speed loop cannot run (no
  /// torso in the embedding, or a vectored thruster's pitch joint not among its rows).
  PRIMER_INLINE TemplateController(const Model& m, const TemplateEmbedding& e, const TemplateGait& g,
                                   const Relabeling& rl, const TemplateControlOptions& o = {});

  /// A step's start at the stance state (q, q̇): where the swing foot leaves from, the stance
  /// foot, and the transition that cancels the output error there (against the reference without it).
  PRIMER_INLINE Status beginStep(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd);
  /// The input at (q, q̇): input() (saturated) and demand() (the law's). On a fault (a wrong size,
  /// a non-finite state or input, the law's Status) both keep their last values.
  PRIMER_INLINE Status tick(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd);

  const Eigen::VectorXd& input() const { return us_; }
  const Eigen::VectorXd& demand() const { return u_; }
  bool saturated() const { return saturated_; }
  /// The template's phase at the last tick (0 at the step's start, 1 at its touchdown).
  double phase() const { return templatePhase(g_, w_.outputs.phi); }
  /// max |y| at the last tick.
  double outputError() const { return w_.y.cwiseAbs().maxCoeff(); }
  const TaskLawData& law() const { return w_; }
  const Model& model() const { return m_; }
  const Relabeling& relabeling() const { return rl_; }

 private:
  const Model& m_;
  const TemplateEmbedding& e_;
  const TemplateGait& g_;
  const Relabeling& rl_;
  TemplateControlOptions o_;
  bool spare_;
  TaskLawData w_;
  ThrustMap map_;
  std::vector<int> pitch_rows_;  // the embedding's row of each vectored thruster's pitch
  ThrustSplit split_;
  Eigen::Vector3d thrust_force_ = Eigen::Vector3d::Zero(), swing_start_ = Eigen::Vector3d::Zero(),
                  foot_ = Eigen::Vector3d::Zero();
  double thrust_moment_ = 0;
  OutputReference ref_;
  OutputTransition tr_;
  Eigen::MatrixXd Kp_, Kd_;
  Eigen::VectorXd u_, us_, u_last_;
  bool saturated_ = false;
};

#if PRIMER_DEFINITIONS

PRIMER_INLINE TemplateController::TemplateController(const Model& m, const TemplateEmbedding& e, const TemplateGait& g,
                                                     const Relabeling& rl, const TemplateControlOptions& o)
    : m_(m),
      e_(e),
      g_(g),
      rl_(rl),
      o_(o),
      spare_(e.size() < m.nu()),
      w_(m, e, spare_ ? 1 : 0),
      ref_(e.size()),
      Kp_(o.omega * o.omega * Eigen::MatrixXd::Identity(e.size(), e.size())),
      Kd_(2 * o.omega * Eigen::MatrixXd::Identity(e.size(), e.size())),
      u_(Eigen::VectorXd::Zero(m.nu())),
      us_(Eigen::VectorXd::Zero(m.nu())),
      u_last_(Eigen::VectorXd::Zero(m.nu())) {
  // The thrusters carry the weight the template leaves them, κ m g in all, shared equally (the
  // nominal input; the motors idle at u₀). With a spare input their sum is a row of the law, set
  // with their pitch references by the speed loop.
  const double weight = g.spec.thrust_share * m.totalMass() * -m.gravity.z();
  for (std::size_t k = 0; k < m.thrusters.size(); ++k) {
    const int i = int(m.actuators.size() + k);
    w_.u_nominal(i) = weight / double(m.thrusters.size());
    if (spare_) w_.input_rows(0, i) = 1;
  }
  if (spare_) {
    if (e.torso < 0) throw ModelError(m.source + ": the template's speed loop needs the torso in the embedding");
    map_ = makeThrustMap(m, m.bodies[std::size_t(e.torso)].name);
    const int first = 2 + e.torsoRows() + 3 * int(e.points.size());
    for (const VectoredThruster& v : map_.thrusters) {
      const auto it = std::find(e.joints.begin(), e.joints.end(), v.joint);
      if (it == e.joints.end())
        throw ModelError(m.source + ": the template's speed loop turns thruster '" +
                         m.thrusters[std::size_t(v.thruster)].name +
                         "', whose pitch joint the embedding must hold (EmbeddingOptions::joints)");
      pitch_rows_.push_back(first + int(it - e.joints.begin()));
    }
  }
  split_ = ThrustSplit(int(map_.thrusters.size()));
  tr_.coeffs = Eigen::MatrixXd::Zero(e.size(), 4);
}

PRIMER_INLINE Status TemplateController::beginStep(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                   const Eigen::Ref<const Eigen::VectorXd>& qd) {
  if (q.size() != m_.nq || qd.size() != m_.nq) return Status::InvalidArgument;
  if (!q.allFinite() || !qd.allFinite()) return Status::NonFiniteInput;
  forwardKinematics(m_, w_.model, q);
  swing_start_ = pointPosition(w_.model, rl_.swing);
  foot_ = pointPosition(w_.model, m_.contact);
  tr_.end = -1;
  const Status st = taskSpaceOutputs(m_, e_, w_, q, qd);
  if (st != Status::Ok) return st;
  templateReference(g_, e_, w_.outputs, foot_, swing_start_, ref_);
  w_.y = w_.outputs.h - ref_.yd;
  w_.dy = w_.outputs.dh - ref_.dyd * w_.outputs.dphi;
  beginTemplateTransition(g_, w_.outputs, w_.y, w_.dy, o_.transition, tr_);
  return Status::Ok;
}

PRIMER_INLINE Status TemplateController::tick(const Eigen::Ref<const Eigen::VectorXd>& q,
                                              const Eigen::Ref<const Eigen::VectorXd>& qd) {
  if (q.size() != m_.nq || qd.size() != m_.nq) return Status::InvalidArgument;
  if (!q.allFinite() || !qd.allFinite()) return Status::NonFiniteInput;
  Status st = taskSpaceOutputs(m_, e_, w_, q, qd);
  if (st != Status::Ok) return st;
  templateReference(g_, e_, w_.outputs, foot_, swing_start_, ref_, &tr_);
  if (spare_) {
    st = templateThrust(m_, g_, map_, w_.model, w_.outputs, o_.speed_share * o_.omega, o_.heading_share * o_.omega,
                        thrust_force_, thrust_moment_, split_);
    if (st != Status::Ok) return st;
    for (std::size_t k = 0; k < pitch_rows_.size(); ++k) {
      ref_.yd(pitch_rows_[k]) = split_.angle(int(k));
      ref_.dyd(pitch_rows_[k]) = ref_.ddyd(pitch_rows_[k]) = 0;
    }
    w_.input_values(0) = split_.thrust.sum();
  }
  u_last_ = u_;
  st = taskSpaceInput(e_, w_, ref_, Kp_, Kd_, qd, u_);
  if (st == Status::Ok && !u_.allFinite()) st = Status::NonFiniteInput;
  if (st != Status::Ok) {
    u_ = u_last_;
    return st;
  }
  saturated_ = false;
  for (int k = 0; k < m_.nu(); ++k) {
    us_(k) = std::clamp(u_(k), inputLower(m_, k), inputUpper(m_, k));
    saturated_ = saturated_ || us_(k) != u_(k);
  }
  return Status::Ok;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
