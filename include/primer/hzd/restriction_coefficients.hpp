#pragma once
// The restriction dynamics at one point of Γ_σ as W numbers: with u_f the free inputs (those
// not in control_inputs), everything is affine in z = (θ̈, θ̇², 1, u_f) with coefficients that
// depend on q(θ, σ) only:
//   α θ̈ = −β_1 θ̇² − β_2 + b_fᵀ u_f                       (eq 10 (eq:rest-dyn), b_f = B* B_f)
//   u_c = S (θ̈ D ν + θ̇² (D ν' + C ν) + G − B_f u_f)_P     (S = (BcᵀBc)⁻¹ Bcᵀ, pinned rows P)
//   F   = (θ̈ D ν + θ̇² (D ν' + C ν) + G − B_f u_f − B_c u_c)_{p_1}
// ZeroDynamicsTable (zero_dynamics_table.hpp) stores them on nodes along the phase.
#include <algorithm>
#include <vector>

#include "primer/hzd/zero_dynamics.hpp"
#include "primer/model/config.hpp"

namespace primer {

class RestrictionCoefficients {
 public:
  /// Sized once for the model and n_out outputs; no allocation afterwards. Throws InputError
  /// when there are more outputs than inputs.
  PRIMER_INLINE RestrictionCoefficients(const Model& m, int n_out);

  int size() const { return W_; }               ///< W, the coefficients of a point
  int dynamicsSize() const { return 3 + nf_; }  ///< the leading α, β_1, β_2, b_f
  int freeInput(int f) const { return free_[std::size_t(f)]; }  ///< index in u of free input f

  /// The free inputs: those of the model that g does not use to drive the outputs.
  PRIMER_INLINE void setFreeInputs(const Model& m, const ControllerGains& g);

  /// θ̈ (eq 10 (eq:rest-dyn)) at θ̇ from coefficients w (evaluate(), or a table's interpolation)
  /// and the free inputs of u_free; alpha gets α.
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
  /// what a node stores, and the reference of the tests. Call setFreeInputs first.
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
    // The affine pieces of the left side of eq 1 (eq:full-model): column c of z multiplies x_c
    // (pinned rows) and its p_1 rows;
    // θ̈ → D ν, θ̇² → D ν' + C ν, 1 → G, u_f → −B_f.
    const auto column = [&](int c, int r) {
      return c == 0 ? ws_.zd.Dnu(r) : c == 1 ? ws_.zd.bias(r) : c == 2 ? d.G(r) : -d.B(r, free_[std::size_t(c - 3)]);
    };
    out(0) = p.alpha;
    out(1) = p.beta1;
    out(2) = p.beta2;
    for (int f = 0; f < nf_; ++f) {
      double b = 0;
      for (int r = 0; r < np; ++r) b -= ws_.zd.bstar(r) * column(3 + f, pinned[r]);
      out(3 + f) = b;
    }
    for (int c = 0; c < 3 + nf_; ++c) {
      for (int r = 0; r < np; ++r) x_(r) = column(c, pinned[r]);
      for (int k = 0; k < n_; ++k) {
        double v = 0;
        for (int r = 0; r < np; ++r) v += ws_.zd.Bc(r, k) * x_(r);
        ws_.w_o(k) = v;
      }
      detail::choleskySolveInPlace(ws_.zd.BtB, ws_.w_o);  // u_c column: S x_c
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

 protected:
  HzdData ws_;
  int n_, nf_, nc_, W_;  ///< outputs, free inputs, contact forces, coefficients
  std::vector<int> free_;
  Eigen::VectorXd x_;
};

#if PRIMER_DEFINITIONS

PRIMER_INLINE RestrictionCoefficients::RestrictionCoefficients(const Model& m, int n_out)
    : ws_(m, n_out), n_(n_out), nf_(m.nu() - n_out), nc_(m.nc()), W_(3 + nf_ + (3 + nf_) * (n_ + nc_)),
      x_(m.nq - m.nc()) {
  if (nf_ < 0) throw InputError("RestrictionCoefficients: more outputs than inputs");
  free_.reserve(std::size_t(m.nu()));
}

PRIMER_INLINE void RestrictionCoefficients::setFreeInputs(const Model& m, const ControllerGains& g) {
  free_.clear();
  for (int k = 0; k < m.nu(); ++k)
    if (std::find(g.control_inputs.begin(), g.control_inputs.end(), k) == g.control_inputs.end()) free_.push_back(k);
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
