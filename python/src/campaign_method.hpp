#pragma once
// The campaign's methods by name, for run_case and run_case_dart: every one when the module links
// NLopt (the NMPCs and the QP filter), the governors' otherwise.
#include <string>

#include "bindings.hpp"
#ifdef PRIMER_PYTHON_WITH_NLOPT
#include "primer/sim/campaign_methods.hpp"
#endif
#include "primer/sim/campaign.hpp"

namespace primer::python {

/// The method called name; ValueError naming `function` and the methods there are.
inline campaign::Method method(const std::string& name, const char* function = "run_case") {
#ifdef PRIMER_PYTHON_WITH_NLOPT
  return campaign::methodNamed(name, function, campaign::allMethods());
#else
  return campaign::methodNamed(name, function, campaign::governorMethods());
#endif
}

}  // namespace primer::python
