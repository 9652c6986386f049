#pragma once
// The template embedding: the outputs of a full spatial biped that hold its template's coordinates
// (the 3D VLIP of models/vlip_thrusters.urdf: heading φ, pendulum angle θ, leg length L), read off
// the full robot's centre of mass c relative to its stance foot p,
//   c − p = L (sin θ cos φ, sin θ sin φ, cos θ),
// beside the torso's orientation (Z-Y-X angles: roll, pitch, yaw), points held in the world (the
// swing foot) and joints (the thrusters' pitch). φ is the phase, as on the template (vlip_gait.hpp);
// it is singular where the centre of mass is straight above the foot (the template's θ = 0), which
// the template's gait never reaches (it passes the foot at a lateral distance w).
// Each output h_i comes with its Jacobian and J̇q̇, so that ḧ = J q̈ + J̇q̇ for any q̈: the
// task-space law (task_space_law.hpp) puts the stance dynamics' q̈ = q̈_0 + q̈_u u there.
#include <string>
#include <utility>
#include <vector>

#include "primer/model/config.hpp"
#include "primer/model/kinematics.hpp"

namespace primer {

struct TemplateEmbedding {
  int torso = -1;                   ///< body whose orientation is held; -1: none
  bool torso_yaw = true;            ///< its yaw too (else roll and pitch only)
  Eigen::Matrix3d torso_in_body = Eigen::Matrix3d::Identity();  ///< the torso link's axes in that body
  std::vector<BodyPoint> points;    ///< points whose world position is held
  std::vector<int> joints;          ///< coordinates held
  std::vector<std::string> names;   ///< one per output row

  /// Rows: θ, L, then roll, pitch (and yaw) of the torso, then x, y, z of each point, then the
  /// joints.
  int size() const { return int(names.size()); }
  int torsoRows() const { return torso < 0 ? 0 : torso_yaw ? 3 : 2; }
};

/// What the embedding holds beside the template's θ and L.
struct EmbeddingOptions {
  std::string torso;      ///< the link whose orientation is held; empty: none
  bool torso_yaw = true;  ///< hold its yaw too
  std::vector<std::pair<std::string, Eigen::Vector3d>> points;  ///< (link, point in its frame)
  std::vector<std::string> joints;                              ///< joints by name
};

/// The embedding of a model's template; ModelError naming what is unknown.
PRIMER_INLINE TemplateEmbedding makeTemplateEmbedding(const Model& m, const EmbeddingOptions& o);

/// The embedding's values at one state (evaluateEmbedding), sized once.
struct EmbeddingData {
  double phi = 0, dphi = 0, phi_bias = 0;  ///< φ, φ̇ and the J̇q̇ of φ̈ = Jphi q̈ + phi_bias
  Eigen::Vector3d r = Eigen::Vector3d::Zero(), dr = Eigen::Vector3d::Zero();  ///< c − p and its rate
  Eigen::RowVectorXd Jphi;                 ///< ∂φ/∂q
  Eigen::VectorXd h, dh, bias;             ///< outputs, their rates and J̇q̇ (size n)
  Eigen::MatrixXd J;                       ///< ∂h/∂q (n × nq)
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jc, Jw;  ///< scratch: c − p's and the torso's Jacobians

  PRIMER_INLINE EmbeddingData(const Model& m, const TemplateEmbedding& e);
};

/// Outputs, Jacobian and J̇q̇ at (q, q̇) into ed; fills d's kinematics, velocities and bias
/// accelerations. No allocation.
PRIMER_INLINE void evaluateEmbedding(const Model& m, const TemplateEmbedding& e, Data<double>& d, EmbeddingData& ed,
                                     const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& qd);

#if PRIMER_DEFINITIONS

PRIMER_INLINE TemplateEmbedding makeTemplateEmbedding(const Model& m, const EmbeddingOptions& o) {
  if (m.stance != StanceKind::Spatial)
    throw ModelError(m.source + ": the template embedding is for spatial bipeds (StanceKind::Spatial)");
  TemplateEmbedding e;
  e.names = {"template_theta", "template_length"};
  if (!o.torso.empty()) {
    const Frame& f = m.frame(o.torso);
    e.torso = f.body;
    e.torso_in_body = f.in_body.R;
    e.torso_yaw = o.torso_yaw;
    for (const char* a : {"_roll", "_pitch", "_yaw"})
      if (o.torso_yaw || std::string(a) != "_yaw") e.names.push_back(o.torso + a);
  }
  for (const auto& [link, p] : o.points) {
    e.points.push_back(m.point(link, p));
    for (const char* a : {"_x", "_y", "_z"}) e.names.push_back(link + a);
  }
  for (const std::string& j : o.joints) {
    e.joints.push_back(m.coordinate(j));
    e.names.push_back(j);
  }
  return e;
}

PRIMER_INLINE EmbeddingData::EmbeddingData(const Model& m, const TemplateEmbedding& e)
    : Jphi(m.nq), h(e.size()), dh(e.size()), bias(e.size()), J(e.size(), m.nq), Jc(3, m.nq), Jw(3, m.nq) {}

PRIMER_INLINE void evaluateEmbedding(const Model& m, const TemplateEmbedding& e, Data<double>& d, EmbeddingData& ed,
                                     const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& qd) {
  forwardKinematics(m, d, q);
  biasAccelerations(m, d, qd);
  // r = c − p, its rate and its J̇q̇.
  comJacobian(m, d, ed.Jc);
  pointJacobian(m, d, m.contact, ed.Jw);  // Jw as scratch: the foot's Jacobian
  ed.Jc -= ed.Jw;
  ed.r = centerOfMass(m, d) - pointPosition(d, m.contact);
  ed.dr = ed.Jc * qd;
  const Eigen::Vector3d &r = ed.r, &dr = ed.dr;
  const Eigen::Vector3d br = comBias(m, d) - pointBias(d, m.contact);
  // Spherical coordinates of r: φ = atan2(y, x), θ = atan2(ρ, z), L = |r|, ρ = hypot(x, y); each
  // second derivative is (gradient) r̈ + (the part quadratic in ṙ), the latter added to the bias.
  const double x = r.x(), y = r.y(), z = r.z(), rho2 = x * x + y * y, rho = std::sqrt(rho2), L2 = rho2 + z * z,
               L = std::sqrt(L2);
  const double drho = (x * dr.x() + y * dr.y()) / rho, dL = r.dot(dr) / L;
  const Eigen::RowVector3d gphi(-y / rho2, x / rho2, 0), gL = r.transpose() / L,
      gth(x * z / (rho * L2), y * z / (rho * L2), -rho / L2);
  ed.phi = std::atan2(y, x);
  ed.dphi = gphi * dr;
  ed.Jphi.noalias() = gphi * ed.Jc;
  ed.phi_bias = gphi * br - 2 * ed.dphi * drho / rho;
  const double dth = gth * dr;
  const double rho_quad = (dr.x() * dr.x() + dr.y() * dr.y() - drho * drho) / rho;  // ρ̈'s part in ṙ
  ed.h(0) = std::atan2(rho, z);
  ed.J.row(0).noalias() = gth * ed.Jc;
  ed.bias(0) = gth * br + z * rho_quad / L2 - 2 * dth * dL / L;
  ed.h(1) = L;
  ed.J.row(1).noalias() = gL * ed.Jc;
  ed.bias(1) = gL * br + (dr.squaredNorm() - dL * dL) / L;
  int row = 2;
  if (e.torso >= 0) {
    // R = Rz(ψ) Ry(ϑ) Rx(ϕ); ω = E η̇ with E = [Rz Ry e_x, Rz e_y, e_z] for η = (ϕ, ϑ, ψ), so
    // η̈ = E⁻¹ (ω̇ − Ė η̇) and ω̇ = J_ω q̈ + (ω̇ at q̈ = 0).
    const Eigen::Vector3d eta = zyxAngles(d.R[std::size_t(e.torso)] * e.torso_in_body);
    const double ct = std::cos(eta(1)), st = std::sin(eta(1)), cs = std::cos(eta(2)), ss = std::sin(eta(2));
    const Eigen::Matrix3d Einv = zyxRateMatrix(eta).inverse();
    angularJacobian(m, d, e.torso, ed.Jw);
    const Eigen::Vector3d w = ed.Jw * qd, eta_d = Einv * w;
    const Eigen::Vector3d dw = d.R[std::size_t(e.torso)] * d.a[std::size_t(e.torso)].head<3>();
    const double dps = eta_d(2), dth_ = eta_d(1), dph = eta_d(0);
    const Eigen::Vector3d Edot_eta = Eigen::Vector3d(-ss * ct * dps - cs * st * dth_, cs * ct * dps - ss * st * dth_,
                                                     -ct * dth_) * dph +
                                     Eigen::Vector3d(-cs * dps, -ss * dps, 0) * dth_;
    const int k = e.torsoRows();
    const Eigen::Vector3d bias = Einv * (dw - Edot_eta);
    ed.h.segment(row, k) = eta.head(k);
    ed.J.middleRows(row, k).noalias() = Einv.topRows(k) * ed.Jw;
    ed.bias.segment(row, k) = bias.head(k);
    row += k;
  }
  for (const BodyPoint& pt : e.points) {
    pointJacobian(m, d, pt, ed.Jw);
    ed.h.segment<3>(row) = pointPosition(d, pt);
    ed.J.middleRows<3>(row) = ed.Jw;
    ed.bias.segment<3>(row) = pointBias(d, pt);
    row += 3;
  }
  for (int j : e.joints) {
    ed.h(row) = q(j);
    ed.J.row(row).setZero();
    ed.J(row, j) = 1;
    ed.bias(row) = 0;
    ++row;
  }
  ed.dh.noalias() = ed.J * qd;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
