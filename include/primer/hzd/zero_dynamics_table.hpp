#pragma once
// Tabulated restriction dynamics: what the primer's prediction needs from eqs 5, 10, 11 (eq:transversality,
// eq:rest-dyn, eq:beta1) on nodes
// along the phase s, each node linearised in the offset σ.
//
// At a point (θ, θ̇) of Γ_σ, with u_f the free inputs (those not in control_inputs), everything is
// affine in z = (θ̈, θ̇², 1, u_f) with coefficients that depend on q(θ, σ) only:
//   α θ̈ = −β_1 θ̇² − β_2 + b_fᵀ u_f                                (eq 10 (eq:rest-dyn), b_f = B* B_f)
//   u_c = S (θ̈ D ν + θ̇² (D ν' + C ν) + G − B_f u_f)_P              (S = (BcᵀBc)⁻¹ Bcᵀ, pinned rows P)
//   F   = (θ̈ D ν + θ̇² (D ν' + C ν) + G − B_f u_f − B_c u_c)_{p_1}
// A node at phase s_k holds these W numbers for the σ̄ it was computed at and their Jacobian ∂/∂σ
// (forward differences: n_out more evaluations). A query at (θ, σ) linearises the four nodes around
// θ to σ and interpolates them with the cubic Lagrange polynomial in s. Nodes are computed when
// first needed and again when σ has moved past the node's tolerance (∞-norm) from their σ̄, so in
// a closed loop a query costs a few hundred multiply-adds instead of a rigid-body evaluation.
// The error is O(h⁴) in the node spacing h and O(δσ²) in σ (tests/test_zero_dynamics_table.cpp
// measures both against restrictionDynamics). The σ tolerance adapts per node: at each
// recomputation the node compares the new values with what its old linearisation predicted,
// which measures its curvature in σ, and sets the tolerance at which that error reaches
// `accuracy` (relative to each coefficient's largest magnitude in the table), within
// [max_tolerance/64, max_tolerance]. Flat parts of a gait keep wide tolerances, curved ones
// (the VLIP's step ends) get narrow ones.
// The nodes may be spaced freely. Uniform in s suits gaits whose θ̇ varies little; where it varies
// a lot (the VLIP's azimuth φ is ten times slower at the ends of a step than at mid-stance, and the
// coefficients vary fastest there), OrbitTable::tablePhases puts nodes densely where θ̇ is slow.
#include <algorithm>
#include <limits>
#include <vector>

#include "primer/hzd/zero_dynamics.hpp"
#include "primer/model/config.hpp"

namespace primer {

class ZeroDynamicsTable {
 public:
  /// phases: node positions s_k (strictly increasing, at least 4; uniformPhases or
  /// OrbitTable::tablePhases); max_tolerance: the widest ∞-norm distance in σ at which a node is
  /// kept; accuracy: the relative linearisation error the per-node tolerances aim at. Sized once
  /// for the model and n_out outputs; no allocation afterwards.
  PRIMER_INLINE ZeroDynamicsTable(const Model& m, int n_out, std::vector<double> phases, double max_tolerance,
                                  double accuracy = 1e-3);

  /// count nodes uniform over the step s ∈ [0, 1], continued with the same spacing `extension`
  /// past either end (a step that ends late, or starts early, stays inside the table).
  PRIMER_INLINE static std::vector<double> uniformPhases(int count, double extension = 0.1);

  const std::vector<double>& phases() const { return s_; }
  int size() const { return W_; }                  ///< W, the coefficients per node
  int dynamicsSize() const { return 3 + nf_; }     ///< the leading α, β_1, β_2, b_f
  int freeInput(int f) const { return free_[std::size_t(f)]; }  ///< index in u of free input f
  long nodeEvaluations() const { return evaluations_; }  ///< restriction-dynamics evaluations so far
  double tolerance(int k) const { return tol_[std::size_t(k)]; }  ///< node k's σ tolerance

  /// Starts a prediction at offset σ for this model, gait and gains. The table forgets its nodes
  /// when any of them differs from the last call (compared by address and a checksum of the gait).
  /// Returns false when σ is not finite (the caller takes the exact path, which reports it).
  template <class D>
  bool begin(const Model& m, const VirtualConstraints& vc, const ControllerGains& g, const Eigen::MatrixBase<D>& sigma) {
    if (!detail::allFinite(sigma) || !detail::phaseFinite(vc)) return false;
    const double key = checksum(vc, g);
    if (&m != m_ || &vc != vc_ || &g != g_ || !(key == key_)) {
      m_ = &m;
      vc_ = &vc;
      g_ = &g;
      key_ = key;
      std::fill(state_.begin(), state_.end(), kEmpty);
      std::fill(tol_.begin(), tol_.end(), max_tol_ / 16);
      scale_.setZero();
      ++version_;
      free_.clear();
      for (int k = 0; k < m.nu(); ++k)
        if (std::find(g.control_inputs.begin(), g.control_inputs.end(), k) == g.control_inputs.end()) free_.push_back(k);
    }
    if (!(sigma_ == sigma)) {  // a new offset: every node is checked and linearised again
      sigma_ = sigma;
      ++version_;
    }
    return true;
  }

  /// Where a query sits: its interval [s_i, s_i+1) and the cubic Lagrange weights of nodes
  /// i − 1 … i + 2, with their θ-derivatives.
  struct Stencil {
    int interval = 1;
    double c[4] = {}, dc[4] = {};
  };

  /// The W coefficients at θ on Γ_σ into coefficients(), the first `count` of them
  /// (dynamicsSize() for θ̈ alone, size() for the inputs and GRF too); its stencil into
  /// stencil(). False when θ lies outside the table or a node around it could not be evaluated
  /// (a fault there: the exact restrictionDynamics reports which).
  PRIMER_INLINE bool interpolate(double theta, int count);
  const Eigen::VectorXd& coefficients() const { return w_; }
  const Stencil& stencil() const { return stencil_; }

  /// The derivatives of the first `count` coefficients at a stencil of this σ (from interpolate):
  /// ∂w/∂θ into thetaDerivative() and ∂w/∂σ_j into sigmaDerivative().col(j) for the `columns`
  /// outputs from `first` on (cyclic). Exact derivatives of what interpolate computes (the nodes'
  /// σ-linearisation is affine in σ), so the prediction's tangent-linear sensitivities are those
  /// of the table.
  PRIMER_INLINE void differentiate(const Stencil& st, int count, int first, int columns);
  const Eigen::VectorXd& thetaDerivative() const { return dth_; }
  const Eigen::MatrixXd& sigmaDerivative() const { return dsig_; }

  /// θ̈ (eq 10 (eq:rest-dyn)) at θ̇ from coefficients w (coefficients() or evaluate()) and the free inputs of
  /// u_free; alpha gets α.
  template <class D>
  double ddtheta(const Eigen::VectorXd& w, double dtheta, const Eigen::MatrixBase<D>& u_free, double& alpha) const {
    double thrust = 0;
    for (int f = 0; f < nf_; ++f) thrust += w(3 + f) * u_free(free_[std::size_t(f)]);
    alpha = w(0);
    return (-w(1) * dtheta * dtheta - w(2) + thrust) / alpha;
  }

  /// The manifold's inputs (u_free with the control inputs filled in) and GRF at (θ̈, θ̇) from
  /// all size() coefficients w.
  template <class D>
  void inputsAndForces(const Eigen::VectorXd& w, const ControllerGains& g, double ddtheta, double dtheta,
                       const Eigen::MatrixBase<D>& u_free, Eigen::VectorXd& u, Eigen::VectorXd& F) const {
    const int rows = n_ + nc_;
    const double z[3] = {ddtheta, dtheta * dtheta, 1.0};
    u = u_free;
    for (int r = 0; r < rows; ++r) {
      double v = 0;
      for (int c = 0; c < 3; ++c) v += w(3 + nf_ + c * rows + r) * z[c];
      for (int f = 0; f < nf_; ++f) v += w(3 + nf_ + (3 + f) * rows + r) * u_free(free_[std::size_t(f)]);
      if (r < n_) u(g.control_inputs[std::size_t(r)]) = v;
      else F(r - n_) = v;
    }
  }

  /// The W coefficients at (θ, σ) evaluated exactly (one restriction-dynamics evaluation) into out:
  /// what a node stores, and the reference of the tests. Call begin() first (it sets the inputs).
  template <class D, class Out>
  Status evaluate(const Model& m, const VirtualConstraints& vc, const ControllerGains& g, double theta,
                  const Eigen::MatrixBase<D>& sigma, Out&& out) {
    manifoldState(m, vc, ws_, theta, 0.0, sigma);
    ManifoldPoint p;
    const Status st = detail::manifoldProjection(m, g, ws_, p);
    if (st != Status::Ok) return st;
    const Data<double>& d = ws_.model;
    const auto& pinned = d.pinned;
    const int np = int(pinned.size()), rows = n_ + nc_;
    // The affine pieces of the left side of eq 1 (eq:full-model): column c of z multiplies x_c (pinned rows)
    // and
    // its p_1 rows; θ̈ → D ν, θ̇² → D ν' + C ν, 1 → G, u_f → −B_f.
    const auto column = [&](int c, int r) {
      return c == 0 ? ws_.Dnu(r) : c == 1 ? ws_.bias(r) : c == 2 ? d.G(r) : -d.B(r, free_[std::size_t(c - 3)]);
    };
    out(0) = p.alpha;
    out(1) = p.beta1;
    out(2) = p.beta2;
    for (int f = 0; f < nf_; ++f) {
      double b = 0;
      for (int r = 0; r < np; ++r) b -= ws_.bstar(r) * column(3 + f, pinned[r]);
      out(3 + f) = b;
    }
    for (int c = 0; c < 3 + nf_; ++c) {
      for (int r = 0; r < np; ++r) x_(r) = column(c, pinned[r]);
      for (int k = 0; k < n_; ++k) {
        double v = 0;
        for (int r = 0; r < np; ++r) v += ws_.Bc(r, k) * x_(r);
        ws_.w_o(k) = v;
      }
      detail::choleskySolveInPlace(ws_.BtB, ws_.w_o);  // u_c column: S x_c
      const int base = 3 + nf_ + c * rows;
      for (int k = 0; k < n_; ++k) out(base + k) = ws_.w_o(k);
      for (int e = 0; e < nc_; ++e) {
        const int r = m.p1[std::size_t(e)];
        double v = column(c, r);
        for (int k = 0; k < n_; ++k) v -= d.B(r, g.control_inputs[std::size_t(k)]) * ws_.w_o(k);
        out(base + n_ + e) = v;
      }
    }
    return Status::Ok;
  }

 private:
  static constexpr double kFdStep = 1e-6;  ///< σ step of the nodes' Jacobians
  enum : char { kEmpty, kValid, kFailed };

  /// Node k valid near the current σ and linearised to it (once per σ: stamp_ holds the version).
  /// Inlined check: every prediction point asks for its four stencil nodes.
  EIGEN_ALWAYS_INLINE bool ready(int k) {
    return (state_[std::size_t(k)] == kValid && stamp_[std::size_t(k)] == version_) || prepare(k);
  }

  /// ready's slow path: re-evaluates node k when σ has moved past its tolerance, then linearises.
  PRIMER_INLINE bool prepare(int k);

  /// Evaluates node k at the current σ (value and Jacobian) and sets its tolerance.
  PRIMER_INLINE bool compute(int k);

  PRIMER_INLINE static double checksum(const VirtualConstraints& vc, const ControllerGains& g);

  HzdData ws_;
  int n_, nf_, nc_;
  std::vector<double> s_;  ///< node phases
  int nodes_ = 0, W_ = 0;
  double max_tol_, accuracy_;
  Eigen::MatrixXd val_, lin_, jac_, at_;  ///< node values, linearised to σ, ∂/∂σ (n columns a node), σ̄
  Eigen::VectorXd w_, dth_, tmp_, pred_, sigma_, sig_fd_, x_;
  Eigen::MatrixXd dsig_;     ///< ∂w/∂σ (differentiate)
  Stencil stencil_;          ///< of the last interpolate
  Eigen::VectorXd scale_;    ///< largest |value| of each coefficient over the nodes computed
  std::vector<double> tol_;  ///< σ tolerance of each node
  std::vector<int> free_;
  std::vector<char> state_;
  std::vector<long> stamp_;  ///< version_ of each node's linearisation
  std::vector<double> den_;  ///< Lagrange denominators, 4 per interval
  long version_ = 0, evaluations_ = 0;  ///< version_: counts the distinct σ of begin()
  const Model* m_ = nullptr;
  const VirtualConstraints* vc_ = nullptr;
  const ControllerGains* g_ = nullptr;
  double key_ = std::numeric_limits<double>::quiet_NaN();
};

#if PRIMER_DEFINITIONS

PRIMER_INLINE ZeroDynamicsTable::ZeroDynamicsTable(const Model& m, int n_out, std::vector<double> phases,
                                                   double max_tolerance, double accuracy)
    : ws_(m, n_out), n_(n_out), nf_(m.nu() - n_out), nc_(m.nc()), s_(std::move(phases)),
      max_tol_(max_tolerance), accuracy_(accuracy) {
  if (nf_ < 0) throw InputError("ZeroDynamicsTable: more outputs than inputs");
  if (!(max_tolerance > 0 && std::isfinite(max_tolerance)))
    throw InputError("ZeroDynamicsTable: the tolerance must be finite and > 0");
  if (!(accuracy > 0 && std::isfinite(accuracy)))
    throw InputError("ZeroDynamicsTable: the accuracy must be finite and > 0");
  if (s_.size() < 4) throw InputError("ZeroDynamicsTable: need at least 4 nodes");
  for (std::size_t k = 0; k < s_.size(); ++k)
    if (!std::isfinite(s_[k]) || (k > 0 && !(s_[k] > s_[k - 1])))
      throw InputError("ZeroDynamicsTable: node phases must be finite and strictly increasing");
  nodes_ = int(s_.size());
  W_ = 3 + nf_ + (3 + nf_) * (n_ + nc_);
  val_.resize(W_, nodes_);
  lin_.resize(W_, nodes_);
  jac_.resize(W_, n_ * nodes_);
  at_.resize(n_, nodes_);
  w_.resize(W_);
  dth_.resize(W_);
  dsig_.resize(W_, n_);
  tmp_.resize(W_);
  pred_.resize(W_);
  scale_ = Eigen::VectorXd::Zero(W_);
  tol_.assign(std::size_t(nodes_), max_tol_ / 16);
  sigma_.setConstant(n_, std::numeric_limits<double>::quiet_NaN());
  sig_fd_.resize(n_);
  x_.resize(m.nq - m.nc());
  free_.reserve(std::size_t(m.nu()));
  state_.assign(std::size_t(nodes_), kEmpty);
  stamp_.assign(std::size_t(nodes_), -1);
  // Cubic Lagrange on nodes i − 1 … i + 2 for the interval [s_i, s_i+1): 1/Π_b≠a (s_a − s_b).
  den_.assign(std::size_t(4 * nodes_), 0.0);
  for (int i = 1; i + 2 < nodes_; ++i)
    for (int a = 0; a < 4; ++a) {
      double v = 1;
      for (int b = 0; b < 4; ++b)
        if (b != a) v *= s_[std::size_t(i - 1 + a)] - s_[std::size_t(i - 1 + b)];
      den_[std::size_t(4 * i + a)] = 1 / v;
    }
}

PRIMER_INLINE std::vector<double> ZeroDynamicsTable::uniformPhases(int count, double extension) {
  const double h = 1.0 / std::max(count - 1, 3);
  const int extra = int(std::ceil(extension / h - 1e-9));
  std::vector<double> s;
  for (int k = -extra; k <= std::max(count - 1, 3) + extra; ++k) s.push_back(k * h);
  return s;
}

PRIMER_INLINE bool ZeroDynamicsTable::interpolate(double theta, int count) {
  const double x = (theta - vc_->theta_plus) / vc_->phaseSpan();
  if (!(x >= s_[1] && x < s_[std::size_t(nodes_ - 2)])) return false;
  const int i = int(std::upper_bound(s_.begin(), s_.end(), x) - s_.begin()) - 1;
  const double* p = &s_[std::size_t(i - 1)];
  const double d[4] = {x - p[0], x - p[1], x - p[2], x - p[3]};
  const double* den = &den_[std::size_t(4 * i)];
  const double dx = 1 / vc_->phaseSpan();
  Stencil& st = stencil_;
  st.interval = i;
  st.c[0] = d[1] * d[2] * d[3] * den[0];
  st.c[1] = d[0] * d[2] * d[3] * den[1];
  st.c[2] = d[0] * d[1] * d[3] * den[2];
  st.c[3] = d[0] * d[1] * d[2] * den[3];
  st.dc[0] = (d[2] * d[3] + d[1] * d[3] + d[1] * d[2]) * den[0] * dx;  // product rule
  st.dc[1] = (d[2] * d[3] + d[0] * d[3] + d[0] * d[2]) * den[1] * dx;
  st.dc[2] = (d[1] * d[3] + d[0] * d[3] + d[0] * d[1]) * den[2] * dx;
  st.dc[3] = (d[1] * d[2] + d[0] * d[2] + d[0] * d[1]) * den[3] * dx;
  for (int a = 0; a < 4; ++a)
    if (!ready(i - 1 + a)) return false;
  const double* c = st.c;
  // Contiguous node columns, the node loop outside.
  w_.head(count) = c[0] * lin_.col(i - 1).head(count) + c[1] * lin_.col(i).head(count) +
                   c[2] * lin_.col(i + 1).head(count) + c[3] * lin_.col(i + 2).head(count);
  return true;
}

PRIMER_INLINE void ZeroDynamicsTable::differentiate(const Stencil& st, int count, int first, int columns) {
  const int i = st.interval;
  const double* c = st.dc;
  dth_.head(count) = c[0] * lin_.col(i - 1).head(count) + c[1] * lin_.col(i).head(count) +
                     c[2] * lin_.col(i + 1).head(count) + c[3] * lin_.col(i + 2).head(count);
  c = st.c;
  if (count == W_ && columns == n_) {  // a node's n Jacobian columns are contiguous: one pass
    dsig_ = c[0] * jac_.middleCols((i - 1) * n_, n_) + c[1] * jac_.middleCols(i * n_, n_) +
            c[2] * jac_.middleCols((i + 1) * n_, n_) + c[3] * jac_.middleCols((i + 2) * n_, n_);
    return;
  }
  for (int r = 0; r < columns; ++r) {
    const int j = (first + r) % n_;
    dsig_.col(j).head(count) = c[0] * jac_.col((i - 1) * n_ + j).head(count) +
                               c[1] * jac_.col(i * n_ + j).head(count) +
                               c[2] * jac_.col((i + 1) * n_ + j).head(count) +
                               c[3] * jac_.col((i + 2) * n_ + j).head(count);
  }
}

PRIMER_INLINE bool ZeroDynamicsTable::prepare(int k) {
  char& s = state_[std::size_t(k)];
  // Failed nodes are retried (the fault may have been at another σ); a failure sends the
  // caller to the exact path, which reports it.
  if (s != kValid || (sigma_ - at_.col(k)).cwiseAbs().maxCoeff() > tol_[std::size_t(k)])
    if (!compute(k)) return false;
  lin_.col(k) = val_.col(k);
  for (int j = 0; j < n_; ++j) lin_.col(k) += (sigma_(j) - at_(j, k)) * jac_.col(k * n_ + j);
  stamp_[std::size_t(k)] = version_;
  return true;
}

PRIMER_INLINE bool ZeroDynamicsTable::compute(int k) {
  const std::size_t K = std::size_t(k);
  const bool refresh = state_[K] == kValid;
  double travel = 0;
  if (refresh) {  // what the old linearisation predicts here, to measure the curvature
    pred_ = val_.col(k);
    for (int j = 0; j < n_; ++j) pred_ += (sigma_(j) - at_(j, k)) * jac_.col(k * n_ + j);
    travel = (sigma_ - at_.col(k)).cwiseAbs().maxCoeff();
  }
  state_[K] = kFailed;
  const double theta = vc_->theta_plus + s_[K] * vc_->phaseSpan();
  ++evaluations_;
  if (evaluate(*m_, *vc_, *g_, theta, sigma_, val_.col(k)) != Status::Ok || !val_.col(k).allFinite()) return false;
  for (int j = 0; j < n_; ++j) {
    sig_fd_ = sigma_;
    sig_fd_(j) += kFdStep;
    ++evaluations_;
    if (evaluate(*m_, *vc_, *g_, theta, sig_fd_, tmp_) != Status::Ok || !tmp_.allFinite()) return false;
    jac_.col(k * n_ + j) = (tmp_ - val_.col(k)) / kFdStep;
  }
  at_.col(k) = sigma_;
  state_[K] = kValid;
  scale_ = scale_.cwiseMax(val_.col(k).cwiseAbs());
  if (refresh && travel > 0) {
    // Error ≈ c δ²: the tolerance at which it reaches `accuracy`.
    const double floor = 1e-6 * scale_.maxCoeff() + 1e-300;
    double e = 0;
    for (int r = 0; r < W_; ++r) e = std::max(e, std::abs(val_(r, k) - pred_(r)) / std::max(scale_(r), floor));
    tol_[K] = std::clamp(travel * std::sqrt(accuracy_ / std::max(e, 1e-300)), max_tol_ / 64, max_tol_);
  } else {  // a new node starts from its neighbours' tolerance, or narrow until it has measured
    double t = -1;
    if (k > 0 && state_[K - 1] == kValid) t = tol_[K - 1];
    if (k + 1 < nodes_ && state_[K + 1] == kValid) t = t < 0 ? tol_[K + 1] : std::min(t, tol_[K + 1]);
    tol_[K] = t < 0 ? max_tol_ / 16 : t;
  }
  return true;
}

PRIMER_INLINE double ZeroDynamicsTable::checksum(const VirtualConstraints& vc, const ControllerGains& g) {
  double s = vc.theta_plus + 3.0 * vc.theta_minus;
  for (Eigen::Index c = 0; c < vc.bezier_coeffs.cols(); ++c)
    for (Eigen::Index r = 0; r < vc.bezier_coeffs.rows(); ++r) s += vc.bezier_coeffs(r, c) * double(1 + r + 7 * c);
  for (Eigen::Index i = 0; i < vc.phase.size(); ++i) s += vc.phase(i) * double(13 + i);
  for (std::size_t i = 0; i < g.control_inputs.size(); ++i) s += double(g.control_inputs[i]) * double(17 + i);
  for (std::size_t i = 0; i < vc.outputs.size(); ++i) s += double(vc.outputs[i]) * double(29 + i);
  return s;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
