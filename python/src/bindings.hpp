#pragma once
// Shared by the binding units (one per library layer): argument checks that name the function and
// the argument, so that a wrong shape or a NaN from Python is a ValueError, never a crash.
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "primer/model/model.hpp"

namespace primer::python {

namespace py = pybind11;
using VectorRef = Eigen::Ref<const Eigen::VectorXd>;

/// Throws ValueError unless v has n entries.
inline void checkSize(const VectorRef& v, Eigen::Index n, const char* function, const char* argument,
                      const char* size_name) {
  if (v.size() != n)
    throw py::value_error(std::string(function) + ": " + argument + " has " + std::to_string(v.size()) +
                          " entries, it needs " + std::to_string(n) + " (" + size_name + ")");
}
/// Throws ValueError unless v has n entries, all finite.
inline void checkVector(const VectorRef& v, Eigen::Index n, const char* function, const char* argument,
                        const char* size_name) {
  checkSize(v, n, function, argument, size_name);
  if (!v.allFinite()) throw py::value_error(std::string(function) + ": " + argument + " contains NaN or Inf");
}
inline void checkState(const Model& m, const VectorRef& q, const char* function) {
  checkVector(q, m.nq, function, "q", "model.nq");
}
inline void checkState(const Model& m, const VectorRef& q, const VectorRef& dq, const char* function) {
  checkVector(q, m.nq, function, "q", "model.nq");
  checkVector(dq, m.nq, function, "dq", "model.nq");
}

/// The inputs' names: the joint motors', then the thrusters' (the order of u).
inline std::vector<std::string> inputNames(const Model& m) {
  std::vector<std::string> n;
  for (const auto& a : m.actuators) n.push_back(a.name);
  for (const auto& t : m.thrusters) n.push_back(t.name);
  return n;
}

void bindModel(py::module_& m);
void bindHzd(py::module_& m);
void bindGovernor(py::module_& m);
void bindSim(py::module_& m);
void bindTemplate(py::module_& m);  // the full spatial biped through its template (docs/harpy.md)
void bindDesign(py::module_& m);  // with the design component only (PRIMER_PYTHON_WITH_DESIGN)
void bindDart(py::module_& m);    // with the DART component only (PRIMER_PYTHON_WITH_DART)

}  // namespace primer::python
