#pragma once
// The campaign's methods by name, for run_case and run_case_dart (the NMPCs stay in the
// primer_campaign tool: their build is not part of the module).
#include <string>

#include "bindings.hpp"
#include "primer/compare/scalar_reference_governor.hpp"
#include "primer/sim/campaign.hpp"

namespace primer::python {

inline campaign::Method method(const std::string& name, const char* function = "run_case") {
  using campaign::Method;
  if (name == "unprimed") return {"unprimed", false, {}, false, true};
  if (name == "primed") return {"primed", true, {}, false, true};
  if (name == "rg")
    return {"rg", true, [](const PrimedController&) { return scalarReferenceGovernor(); }, false, true};
  if (name == "oracle") return {"oracle", true, {}, true, true};
  throw py::value_error(std::string(function) + ": method '" + name +
                        "' is not unprimed, primed, rg or oracle (the NMPCs run in the primer_campaign tool)");
}

}  // namespace primer::python
