// primer's full spatial biped through its template (docs/harpy.md): the embedding, the template's
// gait on the full robot, its first state, the relabelling of a spatial biped, the walk on the
// pinned foot and its orbit's Poincaré map.
#include "bindings.hpp"

#include "primer/sim/template_poincare.hpp"
#include "primer/hzd/harpy_template.hpp"
#include "primer/sim/template_walker.hpp"

namespace primer::python {

void bindTemplate(py::module_& m) {
  py::class_<TemplateEmbedding>(m, "TemplateEmbedding",
                                "Outputs of a full spatial biped that hold its VLIP template's theta and L, the torso's "
                                "angles, points and joints (hzd/template_embedding.hpp).")
      .def_readonly("names", &TemplateEmbedding::names)
      .def_readonly("torso_yaw", &TemplateEmbedding::torso_yaw)
      .def("__len__", &TemplateEmbedding::size);
  m.def(
      "template_embedding",
      [](const Model& model, const std::string& torso, bool torso_yaw,
         const std::vector<std::pair<std::string, Eigen::Vector3d>>& points, const std::vector<std::string>& joints) {
        return makeTemplateEmbedding(model, EmbeddingOptions{torso, torso_yaw, points, joints});
      },
      py::arg("model"), py::arg("torso"), py::arg("torso_yaw") = true,
      py::arg("points") = std::vector<std::pair<std::string, Eigen::Vector3d>>{},
      py::arg("joints") = std::vector<std::string>{},
      "The embedding: points as (link, xyz in the link's frame); ModelError naming an unknown link or joint.");

  py::class_<TemplateGaitSpec>(m, "TemplateGaitSpec", "The template's walk on the full robot (hzd/template_gait.hpp).")
      .def(py::init<>())
      .def_readwrite("vlip", &TemplateGaitSpec::vlip, "the VLIP's LIP walk (VlipGaitSpec)")
      .def_readwrite("clearance", &TemplateGaitSpec::clearance, "the swing foot's height at mid-step, m")
      .def_readwrite("thruster_pitch", &TemplateGaitSpec::thruster_pitch, "the thrusters' pitch reference, rad")
      .def_readwrite("thrust_share", &TemplateGaitSpec::thrust_share, "kappa: the weight's share the thrusters carry");
  py::class_<TemplateGait>(m, "TemplateGait")
      .def_readonly("spec", &TemplateGait::spec)
      .def_readonly("vlip", &TemplateGait::vlip)
      .def_property_readonly("foothold", [](const TemplateGait& g) { return Eigen::Vector3d(g.foothold); })
      .def_readonly("dphi_plus", &TemplateGait::dphi_plus);
  m.def("design_template_gait", &designTemplateGait, py::arg("vlip"), py::arg("full"),
        py::arg("spec") = TemplateGaitSpec{}, "The template's gait for the full robot, from the VLIP model vlip().");
  m.def(
      "template_initial_state",
      [](const Model& model, const TemplateEmbedding& e, const TemplateGait& g, const Eigen::VectorXd& guess) {
        checkVector(guess, model.nq, "template_initial_state", "guess", "model.nq");
        Eigen::VectorXd q, qd;
        templateInitialState(model, e, g, guess, q, qd);
        return py::make_tuple(q, qd);
      },
      py::arg("model"), py::arg("embedding"), py::arg("gait"), py::arg("guess"),
      "(q, qd) at a step's start on the gait's manifold, by Newton's method from guess.");

  m.def("make_relabeling", &Relabeling::make, py::arg("model"), py::arg("swaps"), py::arg("negated"),
        py::arg("swing_link"), py::arg("swing_point"),
        "The relabelling from joint-name pairs that swap, joints that change sign and the swing foot's point "
        "(for a spatial biped the world is mirrored y -> -y; ModelError when it is not an involution).");

  m.def("harpy_relabeling", &harpyRelabeling, py::arg("model"),
        "Harpy's left/right relabelling (hzd/harpy_template.hpp): legs and thrusters swap, hip rolls change sign.");
  m.def("harpy_embedding", &harpyEmbedding, py::arg("model"), py::arg("yaw_held") = false,
        "Harpy's embedding: the template's coordinates, the torso (its yaw held or left to the thrusters), the "
        "right foot and the thrusters' pitch joints.");
  m.def(
      "harpy_first_state",
      [](const Model& model, const TemplateEmbedding& e, const TemplateGait& g) {
        Eigen::VectorXd q, qd;
        harpyFirstState(model, e, g, q, qd);
        return py::make_tuple(q, qd);
      },
      py::arg("model"), py::arg("embedding"), py::arg("gait"), "(q, qd) at the gait's first step's start for Harpy.");

  py::class_<TemplateWalkConfig>(m, "TemplateWalkConfig")
      .def(py::init<>())
      .def_readwrite("t_end", &TemplateWalkConfig::t_end)
      .def_readwrite("control_dt", &TemplateWalkConfig::control_dt)
      .def_readwrite("mu", &TemplateWalkConfig::mu)
      // The controller's options (TemplateControlOptions), flat on the config.
      .def_property(
          "omega", [](const TemplateWalkConfig& c) { return c.control.omega; },
          [](TemplateWalkConfig& c, double v) { c.control.omega = v; }, "the outputs' bandwidth, rad/s")
      .def_property(
          "transition", [](const TemplateWalkConfig& c) { return c.control.transition; },
          [](TemplateWalkConfig& c, double v) { c.control.transition = v; }, "the post-impact transition's length in s")
      .def_property(
          "speed_share", [](const TemplateWalkConfig& c) { return c.control.speed_share; },
          [](TemplateWalkConfig& c, double v) { c.control.speed_share = v; },
          "the thrusters' speed loop's rate as a share of omega (0: no speed loop)")
      .def_property(
          "heading_share", [](const TemplateWalkConfig& c) { return c.control.heading_share; },
          [](TemplateWalkConfig& c, double v) { c.control.heading_share = v; },
          "the thrusters' heading loop's rate as a share of omega (0: no heading loop)")
      .def_readwrite("inertia_error", &TemplateWalkConfig::inertia_error,
                     "the plant's masses, centres of mass and inertias scaled by up to this fraction (perturbInertia)")
      .def_readwrite("inertia_seed", &TemplateWalkConfig::inertia_seed)
      .def_readwrite("sensor", &TemplateWalkConfig::sensor, "the controller's measurement of the state (SensorSpec)");
  py::class_<TemplateWalkResult>(m, "TemplateWalkResult",
                                 "How a walk through the template ended: status Ok at t_end, else the kind of fall.")
      .def_readonly("steps", &TemplateWalkResult::steps)
      .def_readonly("t", &TemplateWalkResult::t)
      .def_readonly("status", &TemplateWalkResult::status)
      .def_property_readonly("fell", &TemplateWalkResult::fell)
      .def_property_readonly("ended", [](const TemplateWalkResult& r) { return std::string(toString(r.status)); })
      .def_readonly("max_output_error", &TemplateWalkResult::max_output_error)
      .def_readonly("max_friction_ratio", &TemplateWalkResult::max_friction_ratio)
      .def_readonly("max_template_friction_ratio", &TemplateWalkResult::max_template_friction_ratio,
                    "the template's friction ratio (its GRF along the leg) at the robot's centre of mass, max")
      .def_readonly("max_friction_ratio_gap", &TemplateWalkResult::max_friction_ratio_gap,
                    "the full robot's friction ratio less the template's at the same instant, max")
      .def_readonly("min_normal_force", &TemplateWalkResult::min_normal_force)
      .def_readonly("saturated_fraction", &TemplateWalkResult::saturated_fraction)
      .def_readonly("step_times", &TemplateWalkResult::step_times)
      .def("__repr__", [](const TemplateWalkResult& r) {
        return "TemplateWalkResult(steps=" + std::to_string(r.steps) + ", t=" + std::to_string(r.t) + ", ended='" +
               (r.fell() ? toString(r.status) : "t_end") + "')";
      });
  m.def(
      "walk_template",
      [](const Model& model, const TemplateEmbedding& e, const TemplateGait& g, const Relabeling& rl,
         const TemplateWalkConfig& cfg, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
        checkVector(q, model.nq, "walk_template", "q", "model.nq");
        checkVector(qd, model.nq, "walk_template", "qd", "model.nq");
        if (int(rl.perm.size()) != model.nq) throw py::value_error("walk_template: the relabelling is for another model");
        py::gil_scoped_release release;
        return walkTemplate(model, e, g, rl, cfg, q, qd);
      },
      py::arg("model"), py::arg("embedding"), py::arg("gait"), py::arg("relabeling"), py::arg("config"), py::arg("q"),
      py::arg("qd"), "Walks the pinned-foot plant through the template from (q, qd) (sim/template_walker.hpp).");
  m.def(
      "template_poincare",
      [](const Model& model, const TemplateEmbedding& e, const TemplateGait& g, const Relabeling& rl,
         const TemplateWalkConfig& cfg, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, int steps) {
        checkVector(q, model.nq, "template_poincare", "q", "model.nq");
        checkVector(qd, model.nq, "template_poincare", "qd", "model.nq");
        if (int(rl.perm.size()) != model.nq)
          throw py::value_error("template_poincare: the relabelling is for another model");
        if (steps < 0) throw py::value_error("template_poincare: steps must be >= 0");
        TemplateOrbit o;
        {
          py::gil_scoped_release release;
          o = templateOrbit(model, e, g, rl, cfg, q, qd, steps);
        }
        if (o.status != Status::Ok)
          throw std::runtime_error(std::string("template_poincare: ") + toString(o.status) + " (residual " +
                                   std::to_string(o.residual) + ")");
        py::dict out;
        out["fixed_point"] = o.z;
        out["residual"] = o.residual;
        out["step_time"] = o.step_time;
        out["jacobian"] = o.jacobian;
        out["eigenvalues"] = o.eigenvalues;
        return out;
      },
      py::arg("model"), py::arg("embedding"), py::arg("gait"), py::arg("relabeling"), py::arg("config"), py::arg("q"),
      py::arg("qd"), py::arg("steps") = 12,
      "The walk's Poincaré map (sim/template_poincare.hpp) after `steps` steps from (q, qd): its fixed point "
      "(z = [q; qd] without the stance foot's coordinates), residual, step time, Jacobian and eigenvalues. "
      "RuntimeError naming the status when the walk falls or Newton's method does not converge.");
}

}  // namespace primer::python
