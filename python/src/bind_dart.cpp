// primer.dart_walk: a planar biped under the user's controller in DART, with real contact
// (include/primer/dart/biped_walker.hpp; docs/dart.md); primer.walk_template_dart: a spatial biped
// through its template in DART (dart/template_walker.hpp; docs/harpy.md). With the DART component only.
#include <exception>
#include <optional>

#include "campaign_method.hpp"
#include "controller.hpp"
#include "primer/dart/biped_walker.hpp"
#include "primer/dart/campaign.hpp"
#include "primer/dart/template_walker.hpp"
#include "walk_args.hpp"

namespace primer::python {
namespace {

/// A DART walk: one row per control period, the steps between touchdowns and how it ended.
struct DartWalk {
  Eigen::VectorXd t, s, mu, ratio, slip_speed, slip, saturated, lifted;
  Eigen::MatrixXd q, dq, sigma, u, force;
  std::vector<DartStep> steps;
  std::string fall = "none", message;
  double fall_time = -1, slide = 0;
  int touchdowns = 0;
  long held_ticks = 0, fault_ticks = 0;
};

DartWalk dartWalk(const Controller& ctl, const std::string& urdf, const Relabeling& rl, const Eigen::VectorXd& x0,
                  double t_end, const Ground& friction, const DartOptions& opt, double control_dt,
                  double transition) {
  const Model& m = *ctl.model;
  DartBipedPlant plant(m, urdf, rl, opt);
  DartBipedWalker walker(ctl.c, plant, [&](double t, ConstraintValues& v) { v.friction = friction(t); });
  walker.control_dt = control_dt;
  walker.transition = transition;
  std::vector<DartSample> samples;
  const DartFall fall =
      walker.run(x0.head(m.nq), x0.tail(m.nq), t_end, [&](const DartSample& s) { samples.push_back(s); });
  DartWalk w;
  const Eigen::Index n = Eigen::Index(samples.size());
  for (Eigen::VectorXd* v : {&w.t, &w.s, &w.mu, &w.ratio, &w.slip_speed, &w.slip, &w.saturated, &w.lifted})
    v->resize(n);
  const int no = ctl.c.vc.size();
  w.q.resize(n, m.nq);
  w.dq.resize(n, m.nq);
  w.sigma.resize(n, no);
  w.u.resize(n, m.nu());
  w.force.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const DartSample& s = samples[std::size_t(i)];
    w.t(i) = s.t;
    w.s(i) = s.s;
    w.mu(i) = s.mu;
    w.ratio(i) = s.ratio;
    w.slip_speed(i) = s.slip_speed;
    w.slip(i) = s.slip;
    w.saturated(i) = s.saturated;
    w.lifted(i) = s.lifted;
    w.q.row(i) = s.q.transpose();
    w.dq.row(i) = s.dq.transpose();
    w.sigma.row(i) = s.sigma.transpose();
    w.u.row(i) = s.u.transpose();
    w.force.row(i) = s.force.transpose();
  }
  w.steps = walker.steps();
  w.fall = fall == DartFall::None ? "none" : toString(fall);
  w.fall_time = fall == DartFall::None ? -1 : walker.fallTime();
  w.slide = walker.slide();
  w.touchdowns = walker.touchdowns();
  w.message = walker.message();
  w.held_ticks = walker.data().held_ticks;
  w.fault_ticks = walker.faultTicks();
  return w;
}

}  // namespace

void bindDart(py::module_& m) {
  py::enum_<DartSolver>(m, "DartSolver", "DART's LCP solver for the contacts (docs/dart.md says why PGS is the default).")
      .value("Pgs", DartSolver::Pgs)
      .value("Dantzig", DartSolver::Dantzig);
  py::enum_<DartDetector>(m, "DartDetector",
                          "DART's collision detector (docs/dart.md says why DART's own, analytic, is the default).")
      .value("Dart", DartDetector::Dart)
      .value("Fcl", DartDetector::Fcl);
  py::class_<DartOptions>(m, "DartOptions",
                          "DART's step, solver, collision detector, ground box and point-foot sphere "
                          "(include/primer/dart/options.hpp).")
      .def(py::init<>())
      .def_readwrite("time_step", &DartOptions::time_step, "s; the control period must be a multiple of it")
      .def_readwrite("foot_radius", &DartOptions::foot_radius, "m")
      .def_readwrite("solver", &DartOptions::solver)
      .def_readwrite("detector", &DartOptions::detector)
      .def_readwrite("ground_length", &DartOptions::ground_length, "m, the ground box's length along x")
      .def_readwrite("ground_x", &DartOptions::ground_x, "m, x of the ground box's centre")
      .def("__repr__", [](const DartOptions& o) { return "DartOptions(" + describe(o) + ")"; });
  py::class_<DartStep>(m, "DartStep", "One step in DART, from a touchdown to the next.")
      .def_readonly("t_start", &DartStep::t_start)
      .def_readonly("t_end", &DartStep::t_end)
      .def_readonly("slide", &DartStep::slide, "m, the stance foot's path while it was the stance foot")
      .def_readonly("max_slip_speed", &DartStep::max_slip_speed, "m/s")
      .def_readonly("max_ratio", &DartStep::max_ratio, "largest |F_t|/F_n of DART's contact force")
      .def_readonly("lifted_steps", &DartStep::lifted_steps, "DART steps with the stance foot lifted off");
  py::class_<DartWalk>(m, "DartWalk", "A walk in DART: arrays with one row per control period, and its outcome.")
      .def_readonly("t", &DartWalk::t)
      .def_readonly("s", &DartWalk::s)
      .def_readonly("mu", &DartWalk::mu)
      .def_readonly("q", &DartWalk::q)
      .def_readonly("dq", &DartWalk::dq)
      .def_readonly("sigma", &DartWalk::sigma)
      .def_readonly("u", &DartWalk::u)
      .def_readonly("force", &DartWalk::force, "stance GRF, world [x, y, z], N (mean over the period)")
      .def_readonly("ratio", &DartWalk::ratio, "|F_t|/F_n of that force")
      .def_readonly("slip_speed", &DartWalk::slip_speed, "m/s, the stance foot's")
      .def_readonly("slip", &DartWalk::slip, "m, the stance foot's slide since the start")
      .def_readonly("saturated", &DartWalk::saturated)
      .def_readonly("lifted", &DartWalk::lifted)
      .def_readonly("steps", &DartWalk::steps)
      .def_readonly("fall", &DartWalk::fall, "'none', or why the walk ended early")
      .def_readonly("fall_time", &DartWalk::fall_time)
      .def_readonly("slide", &DartWalk::slide, "m, the stance foot's total slide")
      .def_readonly("touchdowns", &DartWalk::touchdowns)
      .def_readonly("held_ticks", &DartWalk::held_ticks,
                    "control ticks that returned Held (the governor or the thruster window could not act)")
      .def_readonly("fault_ticks", &DartWalk::fault_ticks,
                    "control ticks that faulted; the walk went on with the last valid command")
      .def_readonly("message", &DartWalk::message);
  m.def(
      "dart_walk",
      [](const Controller& ctl, const Relabeling& rl, const Eigen::VectorXd& x0, double t_end, const py::object& mu,
         Patches patches, std::optional<std::string> urdf, const DartOptions& opt, double control_dt,
         double transition) {
        const Model& mm = *ctl.model;
        checkWalk("dart_walk", mm, rl, x0, t_end, control_dt, transition);
        const Ground g = ground("dart_walk", mu, std::move(patches));
        const std::string file = urdf ? *urdf : mm.source;
        std::optional<DartWalk> w;
        std::exception_ptr failed;
        {
          py::gil_scoped_release release;
          try {
            w = dartWalk(ctl, file, rl, x0, t_end, g, opt, control_dt, transition);
          } catch (...) {
            failed = std::current_exception();
          }
        }
        rethrowCallbackError();  // a Python callback's exception first: it is the cause
        if (failed) std::rethrow_exception(failed);
        return std::move(*w);
      },
      py::arg("controller"), py::arg("relabeling"), py::arg("x0"), py::arg("t_end"), py::arg("mu") = py::float_(0.7),
      py::arg("patches") = Patches{}, py::arg("urdf") = py::none(),
      py::arg("options") = DartOptions{}, py::arg("control_dt") = 1e-3, py::arg("transition") = 0.35,
      "Walks a planar biped under the controller in DART from x0 = [q; dq] (stance coordinates): the model's URDF "
      "(or urdf) with a planar base, point feet on a ground whose friction is mu, or a patch's (start, end, mu) "
      "while it lasts, or a function mu(t); touchdowns are DART's contacts. Measures the stance foot's slide, |F_t|/F_n and falls.");
  m.def(
      "run_case_dart",
      [](const campaign::Case& k, const std::string& name, const DartOptions& opt) {
        const campaign::Method me = method(name, "run_case_dart");
        std::optional<campaign::Outcome> o;
        {
          py::gil_scoped_release release;
          o = campaign::runCaseDart(k, me, opt);
        }
        return std::move(*o);
      },
      py::arg("case"), py::arg("method"), py::arg("options") = DartOptions{},
      "Runs a campaign case in DART with one method (as run_case), as primer_campaign --plant dart "
      "does: falls and the stance foot's slide are DART's (the VLIP on two light legs, dart/vlip_plant.hpp).");

  py::class_<DartTemplateWalkConfig>(m, "DartTemplateWalkConfig",
                                     "A walk through the template in DART (include/primer/dart/template_walker.hpp).")
      .def(py::init<>())
      .def_readwrite("t_end", &DartTemplateWalkConfig::t_end)
      .def_readwrite("control_dt", &DartTemplateWalkConfig::control_dt, "s, a multiple of DART's step")
      .def_readwrite("mu", &DartTemplateWalkConfig::mu)
      .def_readwrite("patch_mu", &DartTemplateWalkConfig::patch_mu)
      .def_readwrite("patch_start", &DartTemplateWalkConfig::patch_start, "s (inf: no patch)")
      .def_readwrite("patch_end", &DartTemplateWalkConfig::patch_end, "s")
      .def_property(
          "speed_share", [](const DartTemplateWalkConfig& c) { return c.control.speed_share; },
          [](DartTemplateWalkConfig& c, double v) { c.control.speed_share = v; },
          "the thrusters' speed loop's rate as a share of omega (0: no speed loop)")
      .def_property(
          "heading_share", [](const DartTemplateWalkConfig& c) { return c.control.heading_share; },
          [](DartTemplateWalkConfig& c, double v) { c.control.heading_share = v; },
          "the thrusters' heading loop's rate as a share of omega (0: no heading loop)")
      .def_readwrite("inertia_error", &DartTemplateWalkConfig::inertia_error,
                     "the controller's model's inertias perturbed by up to this fraction (DART's robot is the URDF's)")
      .def_readwrite("inertia_seed", &DartTemplateWalkConfig::inertia_seed)
      .def_readwrite("sensor", &DartTemplateWalkConfig::sensor, "the controller's measurement of DART's state")
      .def_readwrite("fall_slide", &DartTemplateWalkConfig::fall_slide, "m: a stance foot sliding this far in one step is a fall");
  py::class_<DartTemplateWalkResult>(m, "DartTemplateWalkResult",
                                     "How a walk through the template in DART ended: fall 'none' at t_end, else its kind.")
      .def_readonly("steps", &DartTemplateWalkResult::steps)
      .def_readonly("t", &DartTemplateWalkResult::t)
      .def_property_readonly("fell", &DartTemplateWalkResult::fell)
      .def_property_readonly("fall", [](const DartTemplateWalkResult& r) { return std::string(toString(r.fall)); })
      .def_property_readonly("fault", [](const DartTemplateWalkResult& r) { return std::string(toString(r.fault)); })
      .def_readonly("max_output_error", &DartTemplateWalkResult::max_output_error)
      .def_readonly("max_friction_ratio", &DartTemplateWalkResult::max_friction_ratio)
      .def_readonly("slide", &DartTemplateWalkResult::slide, "m, the stance feet's horizontal path over the walk")
      .def_readonly("max_step_slide", &DartTemplateWalkResult::max_step_slide)
      .def_readonly("max_rod_error", &DartTemplateWalkResult::max_rod_error)
      .def_readonly("saturated_fraction", &DartTemplateWalkResult::saturated_fraction)
      .def_readonly("step_times", &DartTemplateWalkResult::step_times)
      .def("__repr__", [](const DartTemplateWalkResult& r) {
        return "DartTemplateWalkResult(steps=" + std::to_string(r.steps) + ", t=" + std::to_string(r.t) + ", fall='" +
               toString(r.fall) + (r.fall == DartFall::Fault ? std::string(": ") + toString(r.fault) : "") + "')";
      });
  m.def(
      "walk_template_dart",
      [](const Model& model, const std::string& urdf, const TemplateEmbedding& e, const TemplateGait& g,
         const Relabeling& rl, const DartTemplateWalkConfig& cfg, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
         const DartOptions& opt) {
        checkVector(q, model.nq, "walk_template_dart", "q", "model.nq");
        checkVector(qd, model.nq, "walk_template_dart", "qd", "model.nq");
        py::gil_scoped_release release;
        DartSpatialPlant plant(model, urdf, rl, opt);
        return walkTemplateDart(plant, e, g, rl, cfg, q, qd);
      },
      py::arg("model"), py::arg("urdf"), py::arg("embedding"), py::arg("gait"), py::arg("relabeling"),
      py::arg("config"), py::arg("q"), py::arg("qd"), py::arg("options") = DartOptions{},
      "Walks a point-foot spatial biped (its stance model and URDF) through its template in DART from (q, qd), a "
      "step's start: real contact, its loops as DART's rods, its thrust as external forces (dart/spatial_plant.hpp).");
}

}  // namespace primer::python
