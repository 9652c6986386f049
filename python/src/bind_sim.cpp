// primer.sim: the walkers and scenarios as whole runs returning the logged signals as arrays (one
// row per control tick), the plant's departures from the controller, and the robustness
// campaign's cases. Runs release the GIL, so Python threads can run several at once. write_viewer
// draws finished walks in the 3D HTML viewer (primer/viewer/html_viewer.hpp).
#include <exception>
#include <fstream>

#include "bindings.hpp"
#include "campaign_method.hpp"
#include "controller.hpp"
#include "walk_args.hpp"
#include "primer/viewer/html_viewer.hpp"
#include "primer/viewer/recording.hpp"

namespace primer::python {

namespace {

/// A walk's logged signals, one row per control tick.
struct Run {
  Eigen::VectorXd t, s, mu, recovering;
  Eigen::MatrixXd q, dq, sigma, u, u_demand, F, c;
  std::vector<std::string> coordinate_names, input_names, output_names, constraint_names;
};

/// What a walk ended with, and its violation statistics (scenario_stats.hpp).
struct RunSummary {
  int steps = 0, falls = 0;
  long samples = 0, violating = 0, held_ticks = 0, fault_ticks = 0;
  bool gave_up = false;
  double violation_fraction = 1, max_violation = 0, saturated_fraction = 0, longest_episode = 0;
  double fall_time = -1, max_abs_sigma = 0;
  Status status = Status::Ok;
  std::string message;
};

struct Walk {
  Run run;
  RunSummary summary;
  std::vector<StepRecord> steps;
};

/// Rows of equal length stacked into a matrix.
Eigen::MatrixXd stack(const std::vector<Eigen::VectorXd>& rows, Eigen::Index cols) {
  Eigen::MatrixXd M(Eigen::Index(rows.size()), cols);
  for (std::size_t i = 0; i < rows.size(); ++i) M.row(Eigen::Index(i)) = rows[i].transpose();
  return M;
}

/// Collects a run's rows.
struct Rows {
  std::vector<double> t, s, mu, recovering;
  std::vector<Eigen::VectorXd> q, dq, sigma, u, u_demand, F, c;
  void add(double tt, double ss, double m, bool rec, const Eigen::VectorXd& qq, const Eigen::VectorXd& dqq,
           const Eigen::VectorXd& sg, const Eigen::VectorXd& uu, const Eigen::VectorXd& ud, const Eigen::VectorXd& FF,
           const Eigen::VectorXd& cc) {
    t.push_back(tt);
    s.push_back(ss);
    mu.push_back(m);
    recovering.push_back(rec);
    q.push_back(qq);
    dq.push_back(dqq);
    sigma.push_back(sg);
    u.push_back(uu);
    u_demand.push_back(ud);
    F.push_back(FF);
    c.push_back(cc);
  }
  Run finish(const Model& m, std::vector<std::string> outputs, std::vector<std::string> constraints) const {
    const int n_out = int(outputs.size()), n_constraints = int(constraints.size());
    auto vec = [](const std::vector<double>& v) { return Eigen::VectorXd::Map(v.data(), Eigen::Index(v.size())).eval(); };
    Run r;
    r.t = vec(t);
    r.s = vec(s);
    r.mu = vec(mu);
    r.recovering = vec(recovering);
    r.q = stack(q, m.nq);
    r.dq = stack(dq, m.nq);
    r.sigma = stack(sigma, n_out);
    r.u = stack(u, m.nu());
    r.u_demand = stack(u_demand, m.nu());
    r.F = stack(F, m.nc());
    r.c = stack(c, n_constraints);
    r.coordinate_names = m.coordinate_names;
    r.input_names = inputNames(m);
    r.output_names = std::move(outputs);
    r.constraint_names = std::move(constraints);
    return r;
  }
};

/// The coordinate each output (and each σ component) drives.
std::vector<std::string> outputNames(const Model& m, const VirtualConstraints& vc) {
  std::vector<std::string> n;
  for (int k : vc.outputs) n.push_back(m.coordinate_names[std::size_t(k)]);
  return n;
}

template <class S>
RunSummary summaryOf(const S& s, int steps, double max_abs_sigma) {
  RunSummary r;
  r.steps = steps;
  r.falls = s.falls;
  r.samples = s.samples;
  r.held_ticks = s.held_ticks;
  r.fault_ticks = s.fault_ticks;
  r.gave_up = s.gave_up;
  r.violating = s.violating;
  r.violation_fraction = s.violationFraction();
  r.max_violation = s.max_violation;
  r.saturated_fraction = s.saturatedFraction();
  r.longest_episode = s.longest_episode;
  r.fall_time = s.fall_time;
  r.max_abs_sigma = max_abs_sigma;
  r.status = s.status;
  r.message = s.message;
  return r;
}

Walk fiveLink(const five_link_scenario::Config& cfg) {
  const five_link_scenario::Result res = five_link_scenario::run(cfg);
  Rows rows;
  for (const auto& x : res.samples)
    rows.add(x.t, x.s, x.mu, x.recovering, x.q, x.dq, x.sigma, x.u, x.u_demand, x.F, x.c);
  return {rows.finish(fiveLinkBiped(), res.output_names, res.constraint_names),
          summaryOf(res.summary, res.summary.steps, res.summary.max_abs_sigma), res.steps};
}

Walk vlipRun(const vlip_scenario::Config& cfg, bool primed) {
  const vlip_scenario::Result res = vlip_scenario::run(primed, cfg);
  const Model m = vlip();
  const VlipGait gait = designVlipGait(m, cfg.gait);
  Rows rows;
  double max_sigma = 0;
  for (const auto& x : res.samples) {
    const double s = (x.q(m.qn) - gait.vc.theta_plus) / gait.vc.phaseSpan();
    rows.add(x.t, s, x.mu, x.recovering, x.q, x.dq, x.sigma, x.u, x.u_demand, x.F, x.c);
    max_sigma = std::max(max_sigma, x.sigma.cwiseAbs().maxCoeff());
  }
  return {rows.finish(m, outputNames(m, gait.vc), res.constraint_names), summaryOf(res.summary, res.summary.steps, max_sigma), {}};
}

/// A planar biped under the user's controller (sim/biped_walker.hpp), from x0 to t_end.
Walk walkBiped(const Controller& ctl, const Relabeling& rl, const Eigen::VectorXd& x0, double t_end,
               const Ground& g, double control_dt, double transition) {
  const Model& m = *ctl.model;
  BipedWalker walker(ctl.c, rl, BipedWalker::friction(g));
  walker.setControlPeriod(control_dt);
  walker.setTransition(transition);
  const VirtualConstraints& vc = ctl.c.vc;
  Rows rows;
  struct Stats : scenario::ViolationStats {
    Status status = Status::Ok;
    std::string message;
  } stats;
  double max_sigma = 0;
  scenario::RecordedWalker<BipedWalker> sys{walker, [&](double t, const Eigen::VectorXd& x) {
    const Eigen::VectorXd& cv = walker.constraintValues();
    stats.add(t, cv.size() ? cv.minCoeff() : 0.0, control_dt, walker.saturated() > 0);
    const Eigen::VectorXd& sg = walker.data().primer.sigma;
    max_sigma = std::max(max_sigma, sg.size() ? sg.cwiseAbs().maxCoeff() : 0.0);
    rows.add(t, (vc.phase.dot(x.head(m.nq)) - vc.theta_plus) / vc.phaseSpan(), g(t),
             walker.data().primer.report.recovering, x.head(m.nq), x.tail(m.nq), sg, walker.input(), walker.demand(),
             walker.grf(), cv);
  }, {}, {}};
  scenario::finishSummary(stats, scenario::simulateWithEvents(sys, x0, t_end, control_dt, {}), walker);
  return {rows.finish(m, outputNames(m, vc), constraintNames(walker.constraintStack())),
          summaryOf(stats, int(walker.steps().size()), max_sigma), walker.steps()};
}

/// A finished walk's rows as the viewer's frames (recording.hpp). walk: a Walk (its run is read)
/// or a DartWalk, read by attribute (t, q, u, sigma, mu, and F or DART's force); a μ other than
/// the first row's is the patch.
viewer::Run viewerRun(const Model& m, const viewer::Figure& fig, const py::handle& walk, const std::string& name,
                      double fps) {
  const py::object r = py::hasattr(walk, "run") ? walk.attr("run") : py::reinterpret_borrow<py::object>(walk);
  const auto t = r.attr("t").cast<Eigen::VectorXd>(), mu = r.attr("mu").cast<Eigen::VectorXd>();
  const auto q = r.attr("q").cast<Eigen::MatrixXd>(), u = r.attr("u").cast<Eigen::MatrixXd>();
  const auto sigma = r.attr("sigma").cast<Eigen::MatrixXd>();
  const auto F = (py::hasattr(r, "F") ? r.attr("F") : r.attr("force")).cast<Eigen::MatrixXd>();
  const Eigen::Index n = t.size();
  if (q.rows() != n || u.rows() != n || sigma.rows() != n || F.rows() != n || mu.size() != n || q.cols() != m.nq ||
      u.cols() != m.nu() || F.cols() < 2)
    throw py::value_error("write_viewer: run '" + name + "' does not match the model (q, u, F: one row per t; " +
                          std::to_string(m.nq) + " coordinates, " + std::to_string(m.nu()) + " inputs)");
  viewer::Recorder rec(m, fig, fps);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d Fi = F.cols() == 3 ? Eigen::Vector2d(F(i, 0), F(i, 2)) : Eigen::Vector2d(F(i, 0), F(i, 1));
    rec.add(t(i), q.row(i).transpose(), Fi, u.row(i).transpose(), mu(i), mu(i) != mu(0), sigma.row(i).transpose());
  }
  viewer::Style st;
  st.title = name;
  st.weight = m.totalMass() * -m.gravity.z();
  for (const Thruster& th : m.thrusters) st.max_thrust = std::max(st.max_thrust, th.max_thrust);
  if (py::hasattr(r, "output_names")) st.sigma_names = r.attr("output_names").cast<std::vector<std::string>>();
  return rec.run(st);
}

template <class T>
py::object returnReleased(const std::function<T()>& f) {
  std::optional<T> r;
  std::exception_ptr failed;
  {
    py::gil_scoped_release release;
    try {
      r = f();
    } catch (...) {
      failed = std::current_exception();
    }
  }
  rethrowCallbackError();  // a Python callback's exception first: it is the cause
  if (failed) std::rethrow_exception(failed);
  return py::cast(std::move(*r));
}

}  // namespace

void bindSim(py::module_& m) {
  py::class_<Run>(m, "Run", "A walk's logged signals, one row per control tick (arrays).")
      .def_readonly("t", &Run::t)
      .def_readonly("s", &Run::s, "normalised phase")
      .def_readonly("mu", &Run::mu, "true friction coefficient under the stance foot")
      .def_readonly("recovering", &Run::recovering, "1 where the governor predicted a violation")
      .def_readonly("q", &Run::q)
      .def_readonly("dq", &Run::dq)
      .def_readonly("sigma", &Run::sigma)
      .def_readonly("u", &Run::u, "inputs applied (saturated)")
      .def_readonly("u_demand", &Run::u_demand, "inputs the controller demanded")
      .def_readonly("F", &Run::F, "ground reaction force, world [x, z] or [x, y, z]")
      .def_readonly("c", &Run::c, "true constraint values (negative: violated)")
      .def_readonly("coordinate_names", &Run::coordinate_names)
      .def_readonly("input_names", &Run::input_names)
      .def_readonly("output_names", &Run::output_names, "the coordinate of each output (and of each sigma column)")
      .def_readonly("constraint_names", &Run::constraint_names);
  py::class_<RunSummary>(m, "RunSummary")
      .def_readonly("steps", &RunSummary::steps)
      .def_readonly("falls", &RunSummary::falls, "1 when the walk ended early: a lift-off, a slip or a fault")
      .def_readonly("samples", &RunSummary::samples)
      .def_readonly("held_ticks", &RunSummary::held_ticks,
                    "control ticks that returned Held (the governor or the thruster window could not act)")
      .def_readonly("fault_ticks", &RunSummary::fault_ticks,
                    "control ticks that faulted; the plant went on applying the last valid command")
      .def_readonly("gave_up", &RunSummary::gave_up,
                    "the walk ended in a controller fault that lasted to its end (a fall, kind 'fault')")
      .def_readonly("violating", &RunSummary::violating)
      .def_readonly("violation_fraction", &RunSummary::violation_fraction)
      .def_readonly("max_violation", &RunSummary::max_violation)
      .def_readonly("saturated_fraction", &RunSummary::saturated_fraction)
      .def_readonly("longest_episode", &RunSummary::longest_episode)
      .def_readonly("fall_time", &RunSummary::fall_time)
      .def_readonly("max_abs_sigma", &RunSummary::max_abs_sigma)
      .def_readonly("status", &RunSummary::status)
      .def_readonly("message", &RunSummary::message);
  py::class_<StepRecord>(m, "StepRecord", "One impact of a biped walk.")
      .def_readonly("index", &StepRecord::index)
      .def_readonly("t_start", &StepRecord::t_start)
      .def_readonly("t_impact", &StepRecord::t_impact)
      .def_readonly("period", &StepRecord::period)
      .def_readonly("s_minus", &StepRecord::s_minus)
      .def_readonly("x_minus", &StepRecord::x_minus)
      .def_readonly("x_plus", &StepRecord::x_plus)
      .def_readonly("impulse", &StepRecord::impulse)
      .def_readonly("friction_ratio", &StepRecord::friction_ratio)
      .def_readonly("step_length", &StepRecord::step_length)
      .def_readonly("liftoff_velocity", &StepRecord::liftoff_velocity)
      .def_readonly("status", &StepRecord::status);
  py::class_<Walk>(m, "Walk")
      .def_readonly("run", &Walk::run)
      .def_readonly("summary", &Walk::summary)
      .def_readonly("steps", &Walk::steps);

  py::class_<SensorSpec>(m, "SensorSpec", "Gaussian noise on the measured q and dq, and a measurement delay.")
      .def(py::init<>())
      .def_readwrite("noise_q", &SensorSpec::noise_q)
      .def_readwrite("noise_dq", &SensorSpec::noise_dq)
      .def_readwrite("delay", &SensorSpec::delay, "s")
      .def_readwrite("seed", &SensorSpec::seed);
  py::class_<Push>(m, "Push", "A force impulse on a link at one instant.")
      .def(py::init<>())
      .def_readwrite("time", &Push::time, "s; < 0: no push")
      .def_readwrite("link", &Push::link)
      .def_readwrite("point", &Push::point, "in the link's frame")
      .def_readwrite("impulse", &Push::impulse, "N s, world frame");
  py::class_<Fault> fault(m, "Fault", "A fault injected while it walks (include/primer/sim/fault.hpp).");
  py::enum_<Fault::Kind>(fault, "Kind")
      .value("NONE", Fault::Kind::None)
      .value("SENSOR_LOST", Fault::Kind::SensorLost)
      .value("SENSOR_FROZEN", Fault::Kind::SensorFrozen)
      .value("THRUSTER_DEAD", Fault::Kind::ThrusterDead)
      .value("ACTUATOR_HALF", Fault::Kind::ActuatorHalf);
  fault.def(py::init<>())
      .def_readwrite("kind", &Fault::kind)
      .def_readwrite("time", &Fault::time, "s, the onset")
      .def_readwrite("duration", &Fault::duration, "s (inf: to the end)")
      .def_readwrite("input", &Fault::input, "the input index (thruster_dead, actuator_half)");
  py::class_<PlantConfig>(m, "PlantConfig", "How the plant differs from the controller's model.")
      .def(py::init<>())
      .def_readwrite("inertia_error", &PlantConfig::inertia_error)
      .def_readwrite("inertia_seed", &PlantConfig::inertia_seed)
      .def_readwrite("sensor", &PlantConfig::sensor)
      .def_readwrite("push", &PlantConfig::push)
      .def_readwrite("fault", &PlantConfig::fault);

  using FiveCfg = five_link_scenario::Config;
  py::class_<FiveCfg>(m, "FiveLinkScenario",
                      "The five-link biped walks onto a low-friction patch (include/primer/sim/five_link_scenario.hpp).")
      .def(py::init<>())
      .def_readwrite("t_end", &FiveCfg::t_end)
      .def_readwrite("patch_start", &FiveCfg::patch_start)
      .def_readwrite("patch_end", &FiveCfg::patch_end)
      .def_readwrite("mu_good", &FiveCfg::mu_good)
      .def_readwrite("mu_patch", &FiveCfg::mu_patch)
      .def_readwrite("torque_limit", &FiveCfg::torque_limit)
      .def_readwrite("min_normal_force", &FiveCfg::min_normal_force)
      .def_readwrite("max_knee", &FiveCfg::max_knee)
      .def_readwrite("wn", &FiveCfg::wn)
      .def_readwrite("control_dt", &FiveCfg::control_dt)
      .def_readwrite("transition", &FiveCfg::transition)
      .def_readwrite("primer", &FiveCfg::primer)
      .def_readwrite("window", &FiveCfg::window)
      .def_readwrite("relief", &FiveCfg::relief)
      .def_readwrite("step_bounds", &FiveCfg::step_bounds)
      .def_readwrite("dtheta0_scale", &FiveCfg::dtheta0_scale)
      .def_readwrite("plant", &FiveCfg::plant)
      .def_readwrite("params", &FiveCfg::params)
      .def("run", [](const FiveCfg& c) { return returnReleased<Walk>([&] { return fiveLink(c); }); },
           "Runs the scenario (unprimed when primer is False): a Walk.");

  using VlipCfg = vlip_scenario::Config;
  py::class_<VlipCfg>(m, "VlipScenario",
                      "The paper's simulation: the VLIP walks onto a low-friction patch (include/primer/sim/vlip_scenario.hpp).")
      .def(py::init<>())
      .def_readwrite("t_end", &VlipCfg::t_end)
      .def_readwrite("patch_start", &VlipCfg::patch_start)
      .def_readwrite("patch_end", &VlipCfg::patch_end)
      .def_readwrite("mu_good", &VlipCfg::mu_good)
      .def_readwrite("mu_patch", &VlipCfg::mu_patch)
      .def_readwrite("min_pendulum_deg", &VlipCfg::min_pendulum_deg)
      .def_readwrite("min_normal_force", &VlipCfg::min_normal_force)
      .def_readwrite("wn", &VlipCfg::wn)
      .def_readwrite("control_dt", &VlipCfg::control_dt)
      .def_readwrite("transition", &VlipCfg::transition)
      .def_readwrite("window", &VlipCfg::window)
      .def_readwrite("gait", &VlipCfg::gait)
      .def_readwrite("plant", &VlipCfg::plant)
      .def_readwrite("params", &VlipCfg::params)
      .def("run", [](const VlipCfg& c, bool primed) { return returnReleased<Walk>([&] { return vlipRun(c, primed); }); },
           py::arg("primed"), "Runs the scenario unprimed or primed: a Walk.");

  m.def("walk",
        [](const Controller& ctl, const Relabeling& rl, const Eigen::VectorXd& x0, double t_end, const py::object& mu,
           Patches patches, double control_dt, double transition) {
          checkWalk("walk", *ctl.model, rl, x0, t_end, control_dt, transition);
          const Ground g = ground("walk", mu, std::move(patches));
          return returnReleased<Walk>([&] { return walkBiped(ctl, rl, x0, t_end, g, control_dt, transition); });
        },
        py::arg("controller"), py::arg("relabeling"), py::arg("x0"), py::arg("t_end"), py::arg("mu") = py::float_(0.7),
        py::arg("patches") = Patches{}, py::arg("control_dt") = 1e-3,
        py::arg("transition") = 0.35,
        "Walks a planar biped under the controller from x0 = [q; dq] (pinned stance foot, rigid impacts, inputs "
        "saturated; a lift-off or slip ends the walk). patches: (start, end, mu) intervals of other friction; or mu "
        "a function mu(t). An exception raised by mu(t) or a custom constraint ends in the caller, after the walk.");

  m.def("write_viewer",
        [](const std::string& path, const Model& model, const py::list& runs, const std::string& title,
           const py::object& figure, double fps) {
          if (model.stance != StanceKind::Planar)
            throw py::value_error("write_viewer: planar bipeds only (a spatial walk does not log where its stance "
                                  "foot is in the world)");
          if (runs.empty()) throw py::value_error("write_viewer: no runs");
          if (!(fps > 0)) throw py::value_error("write_viewer: fps must be > 0");
          viewer::Figure fig = viewer::figureFor(model);
          if (!figure.is_none()) {
            const py::dict d = figure.cast<py::dict>();
            for (auto [key, lines] : {std::pair{"stance", &fig.stance}, {"swing", &fig.swing}, {"body", &fig.body}})
              *lines = d.contains(key) ? d[key].cast<std::vector<viewer::Polyline>>() : std::vector<viewer::Polyline>{};
          }
          std::vector<viewer::Run> all;
          for (const py::handle item : runs) {
            const py::tuple nw = item.cast<py::tuple>();
            if (nw.size() != 2) throw py::value_error("write_viewer: runs are (name, walk) pairs");
            all.push_back(viewerRun(model, fig, nw[1], nw[0].cast<std::string>(), fps));
          }
          const std::string js = viewer::threeJsPath();
          if (!std::ifstream(js))
            throw std::runtime_error("write_viewer: three.js not found at " + js +
                                     " (install the Debian package libjs-three, or set PRIMER_THREE_JS)");
          if (!viewer::writeHtml(path, all, title.empty() ? path : title, js))
            throw std::runtime_error("write_viewer: cannot write " + path);
        },
        py::arg("path"), py::arg("model"), py::arg("runs"), py::arg("title") = "", py::arg("figure") = py::none(),
        py::arg("fps") = 20.0,
        "Writes finished walks of a planar biped as one self-contained HTML file, a 3D viewer with the runs side by "
        "side (three.js from Debian's libjs-three inlined; docs/python.md). runs: (name, walk) pairs, each walk a "
        "Walk (primer.walk, FiveLinkScenario.run) or a DartWalk; a mu other than the walk's first is the patch. "
        "figure: {'stance': [[(link, (x, y, z)), ...], ...], 'swing': ..., 'body': ...}, points in URDF link "
        "frames ('' is the stance contact); default: the shipped five- and three-link figures, else the link tree.");

  using campaign::Case;
  using campaign::Family;
  py::enum_<campaign::Robot>(m, "Robot").value("FiveLink", campaign::Robot::FiveLink).value("Vlip", campaign::Robot::Vlip);
  py::enum_<campaign::MuKnowledge>(m, "MuKnowledge")
      .value("Exact", campaign::MuKnowledge::Exact)
      .value("Nominal", campaign::MuKnowledge::Nominal)
      .value("Estimate", campaign::MuKnowledge::Estimate);
  py::class_<Family>(m, "Family", "The robustness campaign's family of cases (include/primer/sim/campaign_family.hpp).")
      .def(py::init([](campaign::Robot r, int cases, std::uint64_t seed) {
             Family f = Family::defaults(r);
             if (cases < 1) throw py::value_error("Family: cases must be >= 1");
             f.cases = cases;
             f.seed = seed;
             return f;
           }),
           py::arg("robot"), py::arg("cases") = 20, py::arg("seed") = 1)
      .def_readonly("robot", &Family::robot)
      .def_readwrite("cases", &Family::cases)
      .def_readwrite("seed", &Family::seed)
      .def_readwrite("t_end", &Family::t_end)
      .def_readwrite("mu_knowledge", &Family::mu_knowledge)
      .def_readwrite("mu_margin", &Family::mu_margin)
      .def_readwrite("mu_floor", &Family::mu_floor,
                     "the least friction the ground may have: the governor plans with no more (0: none; "
                     "rule_friction_floor gives the rule's)")
      .def("case", [](const Family& f, int i) {
        if (i < 0 || i >= f.cases) throw py::index_error("Family.case: index out of range");
        return campaign::drawCase(f, i);
      }, py::arg("index"));
  py::class_<Case>(m, "Case", "One value of a family.")
      .def_readonly("robot", &Case::robot)
      .def_readonly("index", &Case::index)
      .def_readonly("t_end", &Case::t_end)
      .def_readonly("mu_good", &Case::mu_good)
      .def_readonly("mu_patch", &Case::mu_patch)
      .def_readonly("patch_start", &Case::patch_start)
      .def_readonly("patch_end", &Case::patch_end)
      .def_readonly("speed", &Case::speed)
      .def_readonly("lateral", &Case::lateral)
      .def_readonly("dtheta0_scale", &Case::dtheta0_scale)
      .def_readonly("inertia_error", &Case::inertia_error)
      .def_readonly("sensor", &Case::sensor)
      .def_readonly("push", &Case::push)
      .def_readonly("mu_knowledge", &Case::mu_knowledge)
      .def_readonly("estimate_lag", &Case::estimate_lag)
      .def_readonly("estimate_error", &Case::estimate_error)
      .def_readonly("mu_floor", &Case::mu_floor)
      .def_readonly("fault_kind", &Case::fault_kind,
                    "the fault while walking: none, sensor_lost, sensor_frozen, thruster_dead, actuator_half or mu_jump")
      .def_readonly("plant_fault", &Case::plant_fault, "the plant's fault (its input picked per model)");
  py::class_<campaign::Outcome>(m, "Outcome", "What one method did on one case.")
      .def_readonly("violation_fraction", &campaign::Outcome::violation_fraction)
      .def_readonly("max_violation", &campaign::Outcome::max_violation)
      .def_readonly("saturated_fraction", &campaign::Outcome::saturated_fraction)
      .def_readonly("samples", &campaign::Outcome::samples)
      .def_readonly("fall", &campaign::Outcome::fall)
      .def_readonly("fall_time", &campaign::Outcome::fall_time)
      .def_readonly("steps", &campaign::Outcome::steps)
      .def_readonly("tick_median_ns", &campaign::Outcome::tick_median_ns)
      .def_readonly("message", &campaign::Outcome::message)
      .def_readonly("plant", &campaign::Outcome::plant, "'pinned' or 'dart'")
      .def_readonly("slide_mm", &campaign::Outcome::slide_mm, "the stance foot's total slide in DART (-1 on the pinned plant)")
      .def_readonly("torque_mean", &campaign::Outcome::torque_mean, "mean |joint torque| applied (N m)")
      .def_readonly("thrust_mean", &campaign::Outcome::thrust_mean, "mean |thrust| applied (N)")
      .def_readonly("held_ticks", &campaign::Outcome::held_ticks, "ticks the governor or the window could not act")
      .def_readonly("landing_ratio_max", &campaign::Outcome::landing_ratio_max,
                    "DART, planar bipeds: the largest rigid-impact |F_t|/F_n of the landings (-1: none)")
      .def_readonly("fault_ticks", &campaign::Outcome::fault_ticks,
                    "DART: fault ticks the walk went on through, applying the last valid command")
      .def_readonly("settings", &campaign::Outcome::settings, "the plant's settings (DART's)");
  m.def("rule_friction_floor",
        [](const Family& f) {
          double walkable = 0;
          const py::object floor = returnReleased<double>([&] { return campaign::ruleFrictionFloor(f, &walkable); });
          return py::make_tuple(floor, walkable);
        },
        py::arg("family"),
        "The parameter rule's friction floor for the family and the walkable mu it rests on: (floor, walkable). "
        "Set Family.mu_floor to the floor to run cases under the rule.");
  m.def("run_case",
        [](const Case& k, const std::string& name) {
          const campaign::Method me = method(name);
          return returnReleased<campaign::Outcome>([&] { return campaign::runCase(k, me); });
        },
        py::arg("case"), py::arg("method"),
        "Runs a case with one method, as primer_campaign does: unprimed, primed, rg (the scalar reference "
        "governor), nmpc, nmpc_soft, qp (with NLopt: primer.has_nlopt) or oracle.");
  m.def("to_json", [](const Case& k, const std::string& name, const campaign::Outcome& o) {
    return campaign::toJson(k, method(name), o);
  }, py::arg("case"), py::arg("method"), py::arg("outcome"), "The primer_campaign tool's JSON line for an outcome.");
}

}  // namespace primer::python
