#pragma once
// Python functions called from inside a control tick or a walk (a custom constraint, the ground's
// μ(t)). The tick cannot throw, so a callback that raises returns NaN (the tick's NonFiniteInput
// fault) and its exception is kept; the binding that ran the tick or walk raises it once the C++
// call has returned.
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include <pybind11/numpy.h>

#include "bindings.hpp"
#include "primer/governor/constraints.hpp"

namespace primer::python {

/// The first exception a Python callback raised on this thread since the last rethrow.
inline std::exception_ptr& pendingCallbackError() {
  thread_local std::exception_ptr e;
  return e;
}
/// Raises the kept exception, if any (call with the GIL held, after the C++ call).
inline void rethrowCallbackError() {
  if (std::exception_ptr e = std::exchange(pendingCallbackError(), nullptr)) std::rethrow_exception(e);
}
/// Keeps the exception being handled, unless an earlier one is kept.
inline void keepCallbackError() {
  if (!pendingCallbackError()) pendingCallbackError() = std::current_exception();
}

/// f() (a C++ call that may run Python callbacks, with the GIL held); a callback's exception is
/// raised first, as the cause of whatever f threw.
template <class F>
auto afterCallbacks(F&& f) -> decltype(f()) {
  try {
    auto r = f();
    rethrowCallbackError();
    return r;
  } catch (...) {
    rethrowCallbackError();
    throw;
  }
}

/// A Python callable shared by the C++ copies of what holds it: copying needs no GIL, and the last
/// copy releases the callable with the GIL taken.
using SharedCallable = std::shared_ptr<py::object>;
inline SharedCallable shareCallable(py::object f) {
  return SharedCallable(new py::object(std::move(f)), [](py::object* o) {
    py::gil_scoped_acquire gil;
    delete o;
  });
}

/// ConstraintStack's function for a Python f(v) -> (value, gradient), v = [q; dq; u; F].
inline std::function<double(const Eigen::VectorXd&, GradientRef)> pythonConstraint(const std::string& name,
                                                                                   py::object f) {
  if (!PyCallable_Check(f.ptr())) throw py::value_error("custom constraint '" + name + "': function is not callable");
  return [name, fn = shareCallable(std::move(f))](const Eigen::VectorXd& v, GradientRef grad) -> double {
    py::gil_scoped_acquire gil;
    grad.setZero();
    if (pendingCallbackError()) return std::numeric_limits<double>::quiet_NaN();  // raised before: not again
    try {
      const py::object r = (*fn)(py::array_t<double>(v.size(), v.data()));
      const std::string returns = "custom constraint '" + name + "' must return (value, gradient), a float and " +
                                  std::to_string(v.size()) + " floats";
      if (!py::isinstance<py::tuple>(r) || py::len(r) != 2) throw py::value_error(returns);
      const auto t = r.cast<py::tuple>();
      double c;
      Eigen::VectorXd g;
      try {
        c = t[0].cast<double>();
        g = t[1].cast<Eigen::VectorXd>();
      } catch (const py::cast_error&) {
        throw py::value_error(returns);
      }
      if (g.size() != v.size())
        throw py::value_error("custom constraint '" + name + "': the gradient has " + std::to_string(g.size()) +
                              " entries, v has " + std::to_string(v.size()));
      grad = g.transpose();
      return c;
    } catch (...) {
      keepCallbackError();
      grad.setZero();
      return std::numeric_limits<double>::quiet_NaN();
    }
  };
}

}  // namespace primer::python
