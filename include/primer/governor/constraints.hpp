#pragma once
// The constraint stack C_ineq(x, u, F) ≥ 0 (eq 4 (eq:c-ode)), evaluated on v = [q; q̇; u; F].
// Built-in constraints are linear in v but for the circular friction cone of a spatial contact;
// each has a name so logs and plots can say which one is active; users add their own with a
// gradient.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "primer/governor/constraint.hpp"
#include "primer/model/config.hpp"
#include "primer/model/model.hpp"

namespace primer {

class ConstraintStack {
 public:
  PRIMER_INLINE explicit ConstraintStack(const Model& m);

  /// q[coordinate] ≥ lower (e.g. the VLIP pendulum angle ≥ 5°).
  PRIMER_INLINE ConstraintStack& minCoordinate(const std::string& coordinate, double lower, std::string name = "");
  PRIMER_INLINE ConstraintStack& maxCoordinate(const std::string& coordinate, double upper, std::string name = "");
  /// Every finite joint range of the URDF.
  PRIMER_INLINE ConstraintStack& jointRanges();
  /// |u_act| ≤ scale · effort limit for every joint actuator (scale 1: the limits the plant
  /// saturates at, model/input_limits.hpp).
  PRIMER_INLINE ConstraintStack& actuatorLimits(double scale = 1.0);
  /// 0 ≤ T ≤ max (or |T| ≤ max when reversible) for every thruster.
  PRIMER_INLINE ConstraintStack& thrustLimits();
  /// The friction cone the physics imposes, ‖F_t‖ ≤ μ F_n: on a planar contact its two faces
  /// μF_n ± F_x ≥ 0 ("friction x +", "friction x -"), on a spatial one the circular cone
  /// μF_n − √(F_x² + F_y²) ≥ 0 ("friction cone"; gradient μ e_n at F_t = 0, a subgradient).
  PRIMER_INLINE ConstraintStack& frictionCone(double mu);
  /// The paper's per-axis friction constraints |F_x| ≤ μ F_n, |F_y| ≤ μ F_n (a pyramid, up to √2
  /// looser than the cone on a spatial contact): two faces per tangential direction.
  PRIMER_INLINE ConstraintStack& frictionPyramid(double mu);
  /// F_n ≥ f_min (keeps the stance foot on the ground).
  ConstraintStack& minNormalForce(double f_min) {
    return linear("normal force", {{layout_.F(layout_.nc - 1), 1.0}}, -f_min);
  }
  PRIMER_INLINE ConstraintStack& linear(const std::string& name, std::vector<std::pair<int, double>> terms,
                                        double offset);
  /// A user constraint c(v) ≥ 0 with its gradient ∂c/∂v.
  PRIMER_INLINE ConstraintStack& add(const std::string& name,
                                     std::function<double(const Eigen::VectorXd&, GradientRef)> f);

  /// The values the stack was built with: μ of frictionCone (1 without one) and every offset.
  PRIMER_INLINE ConstraintValues defaults() const;

  int size() const { return int(items_.size()); }
  const Constraint& operator[](int i) const { return items_[i]; }
  const ConstraintLayout& layout() const { return layout_; }
  PRIMER_INLINE int index(const std::string& name) const;

  /// c = C(v) with the run-time values `values` (μ, offsets); if grad is non-null, its rows are
  /// ∂c_i/∂v. No allocation for built-in constraints.
  PRIMER_INLINE void evaluate(const Eigen::VectorXd& v, const ConstraintValues& values, Eigen::VectorXd& c,
                              Eigen::MatrixXd* grad) const;
  /// C(v) with the values the stack was built with (defaults()).
  PRIMER_INLINE void evaluate(const Eigen::VectorXd& v, Eigen::VectorXd& c, Eigen::MatrixXd* grad) const;

  /// ∂c_i/∂v · dv at v with the run-time values: the change of constraint i along dv. grad:
  /// scratch of v's size (a custom constraint writes its gradient there). No allocation.
  double derivative(int i, const Eigen::VectorXd& v, const ConstraintValues& values, const Eigen::VectorXd& dv,
                    Eigen::RowVectorXd& grad) const {
    return derivativeWith(i, v, values.friction, dv, grad);
  }
  /// The same with the values the stack was built with.
  double derivative(int i, const Eigen::VectorXd& v, const Eigen::VectorXd& dv, Eigen::RowVectorXd& grad) const {
    return derivativeWith(i, v, mu_, dv, grad);
  }

 private:
  template <class Offset>
  void evaluateWith(const Eigen::VectorXd& v, double mu, const Offset& offset, Eigen::VectorXd& c,
                    Eigen::MatrixXd* grad) const {
    if (grad) grad->setZero();
    for (int i = 0; i < size(); ++i) {
      const Constraint& k = items_[i];
      switch (k.kind) {
        case Constraint::Kind::Linear: {
          double s = offset(i);
          for (const auto& [j, a] : k.terms) {
            s += a * v(j);
            if (grad) (*grad)(i, j) = a;
          }
          c(i) = s;
          break;
        }
        case Constraint::Kind::Friction:
          c(i) = mu * v(k.normal) + k.sign * v(k.tangent);
          if (grad) {
            (*grad)(i, k.normal) = mu;
            (*grad)(i, k.tangent) = k.sign;
          }
          break;
        case Constraint::Kind::FrictionCircle: {  // forces: no overflow for std::hypot to guard against
          const double fx = v(k.tangent), fy = v(k.tangent + 1), ft = std::sqrt(fx * fx + fy * fy);
          c(i) = mu * v(k.normal) - ft;
          if (grad) {
            (*grad)(i, k.normal) = mu;
            if (ft > 0) {
              (*grad)(i, k.tangent) = -fx / ft;
              (*grad)(i, k.tangent + 1) = -fy / ft;
            }
          }
          break;
        }
        case Constraint::Kind::Custom:
          if (grad) c(i) = k.custom(v, grad->row(i));
          else {
            Eigen::RowVectorXd g(v.size());
            c(i) = k.custom(v, g);
          }
          break;
      }
    }
  }

  PRIMER_INLINE double derivativeWith(int i, const Eigen::VectorXd& v, double mu, const Eigen::VectorXd& dv,
                                      Eigen::RowVectorXd& grad) const;

  PRIMER_INLINE void setFriction(double mu);

  const Model* model_;
  ConstraintLayout layout_;
  std::vector<Constraint> items_;
  double mu_ = 1.0;
};

#if PRIMER_DEFINITIONS

PRIMER_INLINE ConstraintStack::ConstraintStack(const Model& m) : model_(&m) {
  layout_.nq = m.nq;
  layout_.nu = m.nu();
  layout_.nc = m.nc();
}

PRIMER_INLINE ConstraintStack& ConstraintStack::minCoordinate(const std::string& coordinate, double lower,
                                                              std::string name) {
  const int i = model_->coordinate(coordinate);
  return linear(name.empty() ? coordinate + " >= min" : name, {{layout_.q(i), 1.0}}, -lower);
}

PRIMER_INLINE ConstraintStack& ConstraintStack::maxCoordinate(const std::string& coordinate, double upper,
                                                              std::string name) {
  const int i = model_->coordinate(coordinate);
  return linear(name.empty() ? coordinate + " <= max" : name, {{layout_.q(i), -1.0}}, upper);
}

PRIMER_INLINE ConstraintStack& ConstraintStack::jointRanges() {
  for (int i = 0; i < model_->nq; ++i) {
    const std::string& n = model_->coordinate_names[i];
    if (std::isfinite(model_->lower[i])) minCoordinate(n, model_->lower[i], n + " range low");
    if (std::isfinite(model_->upper[i])) maxCoordinate(n, model_->upper[i], n + " range high");
  }
  return *this;
}

PRIMER_INLINE ConstraintStack& ConstraintStack::actuatorLimits(double scale) {
  for (std::size_t k = 0; k < model_->actuators.size(); ++k) {
    const auto& a = model_->actuators[k];
    const double lim = scale * a.effort_limit;
    linear(a.name + " torque high", {{layout_.u(int(k)), -1.0}}, lim);
    linear(a.name + " torque low", {{layout_.u(int(k)), 1.0}}, lim);
  }
  return *this;
}

PRIMER_INLINE ConstraintStack& ConstraintStack::thrustLimits() {
  const int na = int(model_->actuators.size());
  for (std::size_t k = 0; k < model_->thrusters.size(); ++k) {
    const auto& t = model_->thrusters[k];
    const int iu = layout_.u(na + int(k));
    linear(t.name + " thrust high", {{iu, -1.0}}, t.max_thrust);
    linear(t.name + " thrust low", {{iu, 1.0}}, t.reversible ? t.max_thrust : 0.0);
  }
  return *this;
}

PRIMER_INLINE ConstraintStack& ConstraintStack::frictionCone(double mu) {
  setFriction(mu);
  if (layout_.nc < 3) return frictionPyramid(mu);
  Constraint c;
  c.name = "friction cone";
  c.kind = Constraint::Kind::FrictionCircle;
  c.normal = layout_.F(layout_.nc - 1);
  c.tangent = layout_.F(0);
  items_.push_back(c);
  return *this;
}

PRIMER_INLINE ConstraintStack& ConstraintStack::frictionPyramid(double mu) {
  setFriction(mu);
  const int nc = layout_.nc, n = layout_.F(nc - 1);
  const char* axes[2] = {"x", "y"};
  for (int t = 0; t + 1 < nc; ++t)
    for (double sgn : {1.0, -1.0}) {
      Constraint c;
      c.name = std::string("friction ") + axes[t] + (sgn > 0 ? " +" : " -");
      c.kind = Constraint::Kind::Friction;
      c.normal = n;
      c.tangent = layout_.F(t);
      c.sign = sgn;
      items_.push_back(c);
    }
  return *this;
}

PRIMER_INLINE ConstraintStack& ConstraintStack::linear(const std::string& name,
                                                       std::vector<std::pair<int, double>> terms, double offset) {
  if (!std::isfinite(offset)) throw InputError("constraint '" + name + "': bound is not finite");
  for (const auto& [j, a] : terms) {
    if (j < 0 || j >= layout_.size()) throw InputError("constraint '" + name + "': index out of range");
    if (!std::isfinite(a)) throw InputError("constraint '" + name + "': coefficient is not finite");
  }
  Constraint c;
  c.name = name;
  c.terms = std::move(terms);
  c.offset = offset;
  items_.push_back(std::move(c));
  return *this;
}

PRIMER_INLINE ConstraintStack& ConstraintStack::add(const std::string& name,
                                                    std::function<double(const Eigen::VectorXd&, GradientRef)> f) {
  if (!f) throw InputError("constraint '" + name + "': no function");
  Constraint c;
  c.name = name;
  c.kind = Constraint::Kind::Custom;
  c.custom = std::move(f);
  items_.push_back(std::move(c));
  return *this;
}

PRIMER_INLINE ConstraintValues ConstraintStack::defaults() const {
  ConstraintValues v;
  v.friction = mu_;
  v.offset.resize(size());
  for (int i = 0; i < size(); ++i) v.offset(i) = items_[std::size_t(i)].offset;
  return v;
}

PRIMER_INLINE int ConstraintStack::index(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (items_[i].name == name) return i;
  throw Error("no constraint named '" + name + "'");
}

PRIMER_INLINE void ConstraintStack::evaluate(const Eigen::VectorXd& v, const ConstraintValues& values,
                                             Eigen::VectorXd& c, Eigen::MatrixXd* grad) const {
  evaluateWith(v, values.friction, [&values](int i) { return values.offset(i); }, c, grad);
}

PRIMER_INLINE void ConstraintStack::evaluate(const Eigen::VectorXd& v, Eigen::VectorXd& c,
                                             Eigen::MatrixXd* grad) const {
  evaluateWith(v, mu_, [this](int i) { return items_[std::size_t(i)].offset; }, c, grad);
}

PRIMER_INLINE double ConstraintStack::derivativeWith(int i, const Eigen::VectorXd& v, double mu,
                                                     const Eigen::VectorXd& dv, Eigen::RowVectorXd& grad) const {
  const Constraint& k = items_[std::size_t(i)];
  switch (k.kind) {
    case Constraint::Kind::Linear: {
      double s = 0;
      for (const auto& [j, a] : k.terms) s += a * dv(j);
      return s;
    }
    case Constraint::Kind::Friction:
      return mu * dv(k.normal) + k.sign * dv(k.tangent);
    case Constraint::Kind::FrictionCircle: {
      const double fx = v(k.tangent), fy = v(k.tangent + 1), ft = std::sqrt(fx * fx + fy * fy);
      return mu * dv(k.normal) - (ft > 0 ? (fx * dv(k.tangent) + fy * dv(k.tangent + 1)) / ft : 0.0);
    }
    case Constraint::Kind::Custom:
      grad.setZero();
      k.custom(v, grad);
      return grad.dot(dv.transpose());
  }
  return 0;
}

PRIMER_INLINE void ConstraintStack::setFriction(double mu) {
  if (!(std::isfinite(mu) && mu >= 0))
    throw InputError("friction coefficient must be finite and >= 0, got " + std::to_string(mu));
  mu_ = mu;
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer
