// The Python module primer._primer (re-exported by the package primer): the C++ library's models,
// HZD controller, primer and walkers with NumPy arrays in and out. One binding unit per layer.
#include "bindings.hpp"

#include "primer/model/errors.hpp"
#include "primer/model/status.hpp"

PYBIND11_MODULE(_primer, m) {
  namespace py = pybind11;
  using primer::Status;
  m.doc() = "primer: thruster-assisted legged robots, hybrid zero dynamics and the primer reference governor";

  // primer's errors: a bad file or model is primer.ModelError, a bad argument ValueError, any
  // other primer error RuntimeError, each with primer's message.
  static py::exception<primer::ModelError> model_error(m, "ModelError", PyExc_Exception);
  model_error.attr("__module__") = "primer";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const primer::ModelError& e) {
      model_error(e.what());
    } catch (const primer::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const primer::Error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });

  py::enum_<Status>(m, "Status", "What a control tick, a dynamics call or a walk ended with.")
      .value("Ok", Status::Ok)
      .value("NonFiniteInput", Status::NonFiniteInput)
      .value("SingularMassMatrix", Status::SingularMassMatrix)
      .value("SingularDecoupling", Status::SingularDecoupling)
      .value("LostTransversality", Status::LostTransversality)
      .value("Infeasible", Status::Infeasible)
      .value("Unreachable", Status::Unreachable)
      .value("Held", Status::Held)
      .value("InvalidArgument", Status::InvalidArgument)
      .value("LiftOff", Status::LiftOff)
      .value("Slip", Status::Slip)
      .value("Diverged", Status::Diverged);
  m.def("is_fault", &primer::isFault, py::arg("status"),
        "True for a fault (the tick kept its last u and sigma); Ok, Infeasible, Unreachable and Held are not faults.");

  primer::python::bindModel(m);
  primer::python::bindHzd(m);
  primer::python::bindGovernor(m);
  primer::python::bindSim(m);
  primer::python::bindTemplate(m);
#ifdef PRIMER_PYTHON_WITH_DESIGN
  primer::python::bindDesign(m);
  m.attr("has_design") = true;
#else
  m.attr("has_design") = false;
#endif
#ifdef PRIMER_PYTHON_WITH_NLOPT  // run_case's NMPCs and QP filter
  m.attr("has_nlopt") = true;
#else
  m.attr("has_nlopt") = false;
#endif
#ifdef PRIMER_PYTHON_WITH_DART
  primer::python::bindDart(m);
  m.attr("has_dart") = true;
#else
  m.attr("has_dart") = false;
#endif
}
