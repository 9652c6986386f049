// primer.governor: the constraint stack, the primer's parameters, and the primed controller with its
// control tick. A Controller owns the immutable PrimedController and one PrimedControllerData; the
// tick reads float64 arrays in place and its outputs (u, sigma) are read-only views of the data.
#include "bindings.hpp"
#include "callbacks.hpp"
#include "controller.hpp"

#include <memory>
#include <optional>

#include "primer/control/controller_builder.hpp"
#include "primer/governor/parameter_rule.hpp"
#include "primer/control/primed_controller.hpp"

namespace primer::python {

namespace {

ThrusterWindow window(const Model& mm, const VirtualConstraints& vc, const ControllerGains& g, double dtheta_plus,
                      std::vector<int> thrusters, double s_begin, double s_end, double gain) {
  vc.validate(mm);
  if (!(s_begin >= 0 && s_end > s_begin && s_end <= 1))
    throw py::value_error("ThrusterWindow: need 0 <= s_begin < s_end <= 1");
  if (!(gain > 0) || !std::isfinite(gain)) throw py::value_error("ThrusterWindow: gain must be positive");
  if (!(dtheta_plus != 0) || !std::isfinite(dtheta_plus))
    throw py::value_error("ThrusterWindow: dtheta_plus must be finite and non-zero");
  ThrusterWindow w;
  w.s_begin = s_begin;
  w.s_end = s_end;
  w.gain = gain;
  w.thrusters = std::move(thrusters);
  w.orbit = OrbitTable::build(mm, vc, g, dtheta_plus, Eigen::VectorXd::Zero(mm.nu()));
  checkWindow(mm, w, mm.nu());
  return w;
}

}  // namespace

void bindGovernor(py::module_& m) {
  py::class_<ConstraintStack>(m, "ConstraintStack",
                              "Constraints c(q, dq, u, F) >= 0 the primer keeps on the deformed gait. Builder "
                              "methods return the stack, so they chain.")
      .def(py::init<const Model&>(), py::arg("model"), py::keep_alive<1, 2>())
      .def("friction_cone", &ConstraintStack::frictionCone, py::arg("mu"), py::return_value_policy::reference_internal,
           "|F_t| <= mu F_n: both faces (planar) or the circular cone (spatial); mu is a run-time value.")
      .def("friction_pyramid", &ConstraintStack::frictionPyramid, py::arg("mu"),
           py::return_value_policy::reference_internal)
      .def("min_normal_force", &ConstraintStack::minNormalForce, py::arg("f_min"),
           py::return_value_policy::reference_internal)
      .def("actuator_limits", &ConstraintStack::actuatorLimits, py::arg("scale") = 1.0,
           py::return_value_policy::reference_internal, "|u_joint| <= scale x the URDF effort")
      .def("thrust_limits", &ConstraintStack::thrustLimits, py::return_value_policy::reference_internal)
      .def("joint_ranges", &ConstraintStack::jointRanges, py::return_value_policy::reference_internal)
      .def("min_coordinate", &ConstraintStack::minCoordinate, py::arg("coordinate"), py::arg("lower"),
           py::arg("name") = "", py::return_value_policy::reference_internal)
      .def("max_coordinate", &ConstraintStack::maxCoordinate, py::arg("coordinate"), py::arg("upper"),
           py::arg("name") = "", py::return_value_policy::reference_internal)
      .def("add",
           [](ConstraintStack& s, const std::string& name, py::object function) -> ConstraintStack& {
             if (name.empty()) throw py::value_error("ConstraintStack.add: the constraint needs a name");
             return s.add(name, pythonConstraint(name, std::move(function)));
           },
           py::arg("name"), py::arg("function"), py::return_value_policy::reference_internal,
           "A constraint of your own: function(v) returns (c, dc/dv) for v = [q; dq; u; F] (c >= 0 kept). An "
           "exception it raises inside a tick or walk makes that tick a fault and is raised once the call returns.")
      .def("__len__", &ConstraintStack::size)
      .def_property_readonly("names", &constraintNames)
      .def("index", &ConstraintStack::index, py::arg("name"))
      .def("evaluate",
           [](const ConstraintStack& s, const VectorRef& q, const VectorRef& dq, const VectorRef& u, const VectorRef& F,
              std::optional<double> mu) {
             const ConstraintLayout& L = s.layout();
             checkVector(q, L.nq, "ConstraintStack.evaluate", "q", "model.nq");
             checkVector(dq, L.nq, "ConstraintStack.evaluate", "dq", "model.nq");
             checkVector(u, L.nu, "ConstraintStack.evaluate", "u", "model.nu");
             checkVector(F, L.nc, "ConstraintStack.evaluate", "F", "model.nc");
             Eigen::VectorXd v(L.size()), c(s.size());
             v << q, dq, u, F;
             ConstraintValues values = s.defaults();
             if (mu) {
               if (!(*mu >= 0) || !std::isfinite(*mu)) throw py::value_error("ConstraintStack.evaluate: mu must be >= 0");
               values.friction = *mu;
             }
             s.evaluate(v, values, c, nullptr);
             return c;
           },
           py::arg("q"), py::arg("dq"), py::arg("u"), py::arg("F"), py::arg("mu") = py::none(),
           "Every constraint's value at a state, input and GRF (negative: violated).");

  py::class_<PrimerParams>(m, "PrimerParams", "The primer's parameters (docs/primer.md; parameter_rule() derives them).")
      .def(py::init<>())
      .def_readwrite("horizon", &PrimerParams::horizon, "s")
      .def_readwrite("horizon_points", &PrimerParams::horizon_points)
      .def_readwrite("max_rate", &PrimerParams::max_rate)
      .def_readwrite("impact_velocity_ratio", &PrimerParams::impact_velocity_ratio)
      .def_readwrite("eta", &PrimerParams::eta)
      .def_readwrite("zeta", &PrimerParams::zeta)
      .def_readwrite("delta", &PrimerParams::delta)
      .def_readwrite("fd_step", &PrimerParams::fd_step)
      .def_readwrite("max_offset", &PrimerParams::max_offset)
      .def_readwrite("max_accel", &PrimerParams::max_accel)
      .def_readwrite("output_transient", &PrimerParams::output_transient)
      .def_readwrite("input_aware", &PrimerParams::input_aware)
      .def_readwrite("impact_taper", &PrimerParams::impact_taper)
      .def_readwrite("sensitivity_outputs", &PrimerParams::sensitivity_outputs)
      .def_readwrite("table_nodes", &PrimerParams::table_nodes)
      .def_readwrite("table_tolerance", &PrimerParams::table_tolerance);
  m.def("parameter_rule",
        [](const Model& mm, const VirtualConstraints& vc, const ControllerGains& g, double dtheta_plus,
           const PrimerParams& base) { return ruleParams(mm, vc, g, dtheta_plus, base); },
        py::arg("model"), py::arg("vc"), py::arg("gains"), py::arg("dtheta_plus"),
        py::arg("base") = PrimerParams{},
        "The parameter rule (docs/primer.md): horizon, points and table nodes from the gait's step time and degree.");

  py::class_<ThrusterWindow>(m, "ThrusterWindow",
                             "Thrusters that drive (theta, dtheta) to the target orbit over a phase window.")
      .def(py::init(&window), py::arg("model"), py::arg("vc"), py::arg("gains"), py::arg("dtheta_plus"),
           py::arg("thrusters"), py::arg("s_begin") = ThrusterWindow::default_begin, py::arg("s_end") = ThrusterWindow::default_end,
           py::arg("gain") = ThrusterWindow::default_gain)
      .def_readonly("s_begin", &ThrusterWindow::s_begin)
      .def_readonly("s_end", &ThrusterWindow::s_end)
      .def_readonly("gain", &ThrusterWindow::gain)
      .def_readonly("thrusters", &ThrusterWindow::thrusters);

  py::class_<PrimerReport>(m, "PrimerReport", "What the governor saw in the last tick.")
      .def_readonly("status", &PrimerReport::status)
      .def_readonly("recovering", &PrimerReport::recovering)
      .def_readonly("violations", &PrimerReport::violations)
      .def_readonly("unreachable", &PrimerReport::unreachable)
      .def_readonly("critical", &PrimerReport::critical)
      .def_readonly("margin", &PrimerReport::margin)
      .def_readonly("phase_at_fault", &PrimerReport::phase_at_fault)
      .def_readonly("tabulated", &PrimerReport::tabulated)
      .def_readonly("impact_ahead", &PrimerReport::impact_ahead)
      .def_readonly("impact_friction", &PrimerReport::impact_friction)
      .def_readonly("touchdown_bound", &PrimerReport::touchdown_bound, "sigma was projected back so as not to delay the touchdown");

  py::class_<CoordinateBound>(m, "CoordinateBound", "A bound on one coordinate, by name.")
      .def(py::init([](std::string c, double v, std::string n) { return CoordinateBound{std::move(c), v, std::move(n)}; }),
           py::arg("coordinate"), py::arg("value"), py::arg("name") = "")
      .def_readwrite("coordinate", &CoordinateBound::coordinate)
      .def_readwrite("value", &CoordinateBound::value)
      .def_readwrite("name", &CoordinateBound::name);
  py::class_<ControllerOptions>(m, "ControllerOptions",
                                "What a primed controller keeps and how it acts, by name (docs/primer.md, "
                                "\"The controller builder\").")
      .def(py::init<>())
      .def_readwrite("mu", &ControllerOptions::mu, "friction cone's mu; <= 0: no cone")
      .def_readwrite("min_normal_force", &ControllerOptions::min_normal_force, "N; NaN: 0.3 m g; <= 0: none")
      .def_readwrite("torque_fraction", &ControllerOptions::torque_fraction, "|u| <= this x URDF effort")
      .def_readwrite("thrust_limits", &ControllerOptions::thrust_limits)
      .def_readwrite("max_coordinates", &ControllerOptions::max_coordinates)
      .def_readwrite("min_coordinates", &ControllerOptions::min_coordinates)
      .def_readwrite("wn", &ControllerOptions::wn, "output bandwidth rad/s (Kp = wn^2, Kd = 2 wn); 0: the gait's gains")
      .def_readwrite("primer", &ControllerOptions::primer)
      .def_readwrite("params", &ControllerOptions::params, "None: the parameter rule for the gait")
      .def_readwrite("window", &ControllerOptions::window)
      .def_readwrite("window_thrusters", &ControllerOptions::window_thrusters, "None: every thruster")
      .def_readwrite("window_begin", &ControllerOptions::window_begin)
      .def_readwrite("window_end", &ControllerOptions::window_end)
      .def_readwrite("window_gain", &ControllerOptions::window_gain)
      .def_readwrite("relief_thrusters", &ControllerOptions::relief_thrusters, "thruster names; empty: no relief")
      .def_readwrite("impact_friction", &ControllerOptions::impact_friction,
                     "also keep the touchdown impulse in the friction cone (planar bipeds)")
      .def_readwrite("touchdown_bound", &ControllerOptions::touchdown_bound,
                     "sigma does not delay the touchdown past theta- (planar bipeds)")
      .def_readwrite("step_bounds", &ControllerOptions::step_bounds,
                     "keep the configuration bounds over the whole step, not only the horizon (step_bounds.hpp)")
      .def("add_constraint",
           [](ControllerOptions& o, const std::string& name, py::object function) {
             if (name.empty()) throw py::value_error("ControllerOptions.add_constraint: the constraint needs a name");
             o.custom_constraints.push_back({name, pythonConstraint(name, std::move(function))});
           },
           py::arg("name"), py::arg("function"),
           "Adds a constraint of your own (after the named ones): function(v) returns (c, dc/dv) for v = [q; dq; u; "
           "F], c >= 0 kept; as ConstraintStack.add.")
      .def_property_readonly("custom_constraints",
                             [](const ControllerOptions& o) {
                               std::vector<std::string> n;
                               for (const auto& k : o.custom_constraints) n.push_back(k.name);
                               return n;
                             },
                             "the names of the constraints added with add_constraint");

  py::class_<Controller>(m, "Controller",
                         "The primed HZD controller: thruster window, IO-linearising law with the primer's omega, "
                         "inputs saturated at the URDF limits, primer update. One per thread.")
      .def(py::init([](std::shared_ptr<Model> mm, const VirtualConstraints& vc, const ControllerGains& g,
                       const ConstraintStack& cs, const PrimerParams& p, bool primer,
                       std::optional<ThrusterWindow> w, std::vector<int> relief, std::optional<Relabeling> impact,
                       std::optional<Relabeling> touchdown, bool step_bounds) {
             if (!mm) throw py::value_error("Controller: model is None");
             PrimedController c{mm.get(), vc, g, PrimerGovernor(cs, g, p), w ? *w : ThrusterWindow{}, primer,
                                w.has_value()};
             c.relief.thrusters = std::move(relief);
             if (impact) c.governor.impact = {true, impact->swing};
             if (touchdown) c.governor.touchdown = touchdownBound(*mm, vc, touchdown->swing);
             if (step_bounds) c.governor.step_bounds = stepBounds(*mm, vc, c.governor.constraints);
             return afterCallbacks([&] { return std::make_unique<Controller>(std::move(mm), std::move(c)); });
           }),
           py::arg("model"), py::arg("vc"), py::arg("gains"), py::arg("constraints"), py::arg("params") = PrimerParams{},
           py::arg("primer") = true, py::arg("window") = py::none(), py::arg("relief_thrusters") = std::vector<int>{},
           py::arg("impact_friction") = py::none(), py::arg("touchdown_bound") = py::none(),
           py::arg("step_bounds") = false,
           "impact_friction: the gait's Relabeling, to keep the touchdown impulse at its swing foot in the friction "
           "cone (None: off). touchdown_bound: the gait's Relabeling, so that sigma does not delay that foot's "
           "touchdown past theta- (None: off). step_bounds: keep the constraints' configuration bounds over the "
           "whole step (governor/step_bounds.hpp). Raises ValueError or ModelError naming the part that does not fit the model.")
      .def(py::init([](std::shared_ptr<Model> mm, const Gait& g, const ControllerOptions& o) {
             if (!mm) throw py::value_error("Controller: model is None");
             PrimedController c = buildController(*mm, g, o);
             return afterCallbacks([&] { return std::make_unique<Controller>(std::move(mm), std::move(c)); });
           }),
           py::arg("model"), py::arg("gait"), py::arg("options") = ControllerOptions{},
           "The controller the options name (buildController): constraints, gains, the parameter rule, the "
           "thruster window and the contact relief by thruster name, the orbit table from the gait.")
      .def("tick",
           [](Controller& self, const VectorRef& q, const VectorRef& dq, double dt) {
             checkSize(q, self.model->nq, "Controller.tick", "q", "model.nq");  // a shape is a programming error,
             checkSize(dq, self.model->nq, "Controller.tick", "dq", "model.nq");  // a NaN a sensor's: a status
             const Status st = controlTick(self.c, *self.d, q, dq, dt);
             rethrowCallbackError();
             return st;
           },
           py::arg("q"), py::arg("dq"), py::arg("dt"),
           "One control tick at the measured stance state: returns a Status; u and sigma are updated (on a fault "
           "they keep their last valid values). A NaN or Inf in dq or dt is the status NonFiniteInput, as in C++.")
      .def_property_readonly("u", [](const Controller& s) -> Eigen::Ref<const Eigen::VectorXd> { return s.d->u; },
                             py::return_value_policy::reference_internal, "the command, saturated (read-only view)")
      .def_property_readonly("u_demand",
                             [](const Controller& s) -> Eigen::Ref<const Eigen::VectorXd> { return s.d->ctrl.u; },
                             py::return_value_policy::reference_internal, "the law's demand before saturation")
      .def_property_readonly("sigma",
                             [](const Controller& s) -> Eigen::Ref<const Eigen::VectorXd> { return s.d->primer.sigma; },
                             py::return_value_policy::reference_internal, "the primer's offset sigma (read-only view)")
      .def_property_readonly("status", [](const Controller& s) { return s.d->status; })
      .def_property_readonly("report", [](const Controller& s) { return s.d->primer.report; })
      .def_property_readonly("saturated", [](const Controller& s) { return s.d->saturated; })
      .def_property_readonly("model", [](const Controller& s) { return s.model; })
      .def_property_readonly("constraint_names",
                             [](const Controller& s) { return constraintNames(s.c.governor.constraints); })
      .def_property("friction", [](const Controller& s) { return s.d->primer.constraint_values.friction; },
                    [](Controller& s, double mu) { s.d->primer.constraint_values.friction = mu; },
                    "the mu the governor is told (a run-time value; a NaN or negative one makes the next tick a fault)")
      .def_property("offsets",
                    [](const Controller& s) { return Eigen::VectorXd(s.d->primer.constraint_values.offset); },
                    [](Controller& s, const VectorRef& v) {
                      checkSize(v, s.d->primer.constraint_values.offset.size(), "Controller.offsets", "offsets",
                                "one per constraint");
                      s.d->primer.constraint_values.offset = v;
                    },
                    "each constraint's offset, a run-time value of the linear ones (max_coordinate: the upper "
                    "bound; min_coordinate: minus the lower bound); a NaN makes the next tick a fault")
      .def("set_sigma", [](Controller& s, const VectorRef& sigma) {
        checkVector(sigma, s.c.vc.size(), "Controller.set_sigma", "sigma", "vc.size");
        s.d->primer.sigma = sigma;
      }, py::arg("sigma"), "Imposes the offset sigma (with primer=False it stays as set).");
}

}  // namespace primer::python
