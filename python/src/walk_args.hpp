#pragma once
// The arguments every walk from Python takes (walk, dart_walk): their checks, and the ground's
// friction μ(t) from a μ and (start, end, μ) patches.
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "bindings.hpp"
#include "primer/hzd/impact.hpp"

namespace primer::python {

using Patches = std::vector<std::tuple<double, double, double>>;

/// μ(t): mu outside the patches, a patch's μ inside [start, end).
struct Ground {
  double mu = 0.7;
  Patches patches;  ///< (start, end, μ)
  double operator()(double t) const {
    for (const auto& [a, b, m] : patches)
      if (t >= a && t < b) return m;
    return mu;
  }
};

/// The ground of a walk; ValueError (naming `function`) for a bad μ or patch.
inline Ground ground(const char* function, double mu, Patches patches) {
  const std::string f = function;
  auto bad = [](double v) { return !(v >= 0) || !std::isfinite(v); };
  if (bad(mu)) throw py::value_error(f + ": mu must be finite and >= 0");
  for (const auto& [a, b, m] : patches)
    if (bad(m) || !(b > a)) throw py::value_error(f + ": each patch is (start, end, mu) with end > start and mu >= 0");
  return {mu, std::move(patches)};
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
