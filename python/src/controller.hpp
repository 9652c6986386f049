#pragma once
// The Python Controller: a primed controller, its workspace, and the model they point to kept alive
// (shared by the governor's bindings and the walkers').
#include <memory>
#include <string>
#include <vector>

#include "primer/control/primed_controller.hpp"

namespace primer::python {

/// The constraints' names, in the stack's order.
inline std::vector<std::string> constraintNames(const ConstraintStack& s) {
  std::vector<std::string> n;
  for (int i = 0; i < s.size(); ++i) n.push_back(s[i].name);
  return n;
}

/// A primed controller and its workspace, with the model they point to kept alive.
struct Controller {
  std::shared_ptr<Model> model;
  PrimedController c;
  std::unique_ptr<PrimedControllerData> d;

  Controller(std::shared_ptr<Model> mm, PrimedController cc) : model(std::move(mm)), c(std::move(cc)) {
    c.model = model.get();
    d = std::make_unique<PrimedControllerData>(c);  // validates: InputError/ModelError name the part
  }
};

}  // namespace primer::python
