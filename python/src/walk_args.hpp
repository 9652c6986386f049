#pragma once
// The arguments every walk from Python takes (walk, dart_walk): their checks, and the ground's
// friction μ(t) from a μ and (start, end, μ) patches or from a Python function of t.
#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "bindings.hpp"
#include "callbacks.hpp"
#include "primer/hzd/impact.hpp"

namespace primer::python {

using Patches = std::vector<std::tuple<double, double, double>>;

/// μ(t): a Python function of t, or mu outside the patches and a patch's μ inside [start, end).
struct Ground {
  double mu = 0.7;
  Patches patches;          ///< (start, end, μ)
  SharedCallable schedule;  ///< μ(t) from Python; null: mu and patches
  double operator()(double t) const {
    if (schedule) return called(t);
    for (const auto& [a, b, m] : patches)
      if (t >= a && t < b) return m;
    return mu;
  }

 private:
  double called(double t) const {  // NaN (the tick's NonFiniteInput) once the function has raised
    py::gil_scoped_acquire gil;
    if (pendingCallbackError()) return std::numeric_limits<double>::quiet_NaN();
    try {
      const double m = (*schedule)(t).cast<double>();
      if (!(m >= 0) || !std::isfinite(m))
        throw py::value_error("mu(t) returned " + std::to_string(m) + " at t = " + std::to_string(t) +
                              "; it must be finite and >= 0");
      return m;
    } catch (...) {
      keepCallbackError();
      return std::numeric_limits<double>::quiet_NaN();
    }
  }
};

/// The ground of a walk: mu is a number, with patches, or a function mu(t) (then no patches);
/// ValueError (naming `function`) for a bad μ or patch.
inline Ground ground(const char* function, const py::object& mu, Patches patches) {
  const std::string f = function;
  auto bad = [](double v) { return !(v >= 0) || !std::isfinite(v); };
  if (PyCallable_Check(mu.ptr())) {
    if (!patches.empty()) throw py::value_error(f + ": mu is a function of t, so patches must be empty");
    return {0, {}, shareCallable(mu)};
  }
  double m0;
  try {
    m0 = mu.cast<double>();
  } catch (const py::cast_error&) {
    throw py::value_error(f + ": mu must be a number or a function mu(t)");
  }
  if (bad(m0)) throw py::value_error(f + ": mu must be finite and >= 0");
  for (const auto& [a, b, m] : patches)
    if (bad(m) || !(b > a)) throw py::value_error(f + ": each patch is (start, end, mu) with end > start and mu >= 0");
  return {m0, std::move(patches), nullptr};
}

/// ValueError (naming `function`) unless the walk's model is planar and x0, t_end, control_dt,
/// transition and the relabelling fit it.
inline void checkWalk(const char* function, const Model& m, const Relabeling& rl, const VectorRef& x0, double t_end,
                      double control_dt, double transition) {
  const std::string f = function;
  if (m.stance != StanceKind::Planar) throw py::value_error(f + ": planar bipeds only (the VLIP: VlipScenario)");
  checkVector(x0, 2 * m.nq, function, "x0", "2 model.nq");
  if (!(t_end > 0) || !std::isfinite(t_end)) throw py::value_error(f + ": t_end must be positive");
  if (!(control_dt > 0) || !(control_dt < t_end)) throw py::value_error(f + ": need 0 < control_dt < t_end");
  if (!(transition >= 0 && transition < 1)) throw py::value_error(f + ": transition must be in [0, 1)");
  if (int(rl.perm.size()) != m.nq) throw py::value_error(f + ": the relabelling is for another model");
}

}  // namespace primer::python
