#pragma once
// Finiteness checks of scalars and Eigen expressions, for double and Eigen's AutoDiffScalar.
#include <cmath>

#include <Eigen/Core>

namespace Eigen {
template <typename DerivativeType>
class AutoDiffScalar;
}  // namespace Eigen

namespace primer {

namespace detail {
inline bool isFinite(double x) { return std::isfinite(x); }
template <class T>
bool isFinite(const Eigen::AutoDiffScalar<T>& x) {
  return std::isfinite(x.value());
}
template <class Derived>
bool allFinite(const Eigen::MatrixBase<Derived>& x) {
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (!isFinite(x(i))) return false;
  return true;
}
}  // namespace detail

}  // namespace primer
