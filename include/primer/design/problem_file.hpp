#pragma once
// Gait design problems as YAML files (yaml-cpp), the input of the primer_design_gait command.
// kProblemSchema below is the format, with an example; docs/gait_design.md explains each field.
// Errors name the file, the line and the key; unknown keys are refused (they are typos).
#include <fstream>
#include <set>
#include <filesystem>
#include <string>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "primer/design/design_gait.hpp"
#include "primer/model/robots.hpp"

namespace primer {

inline constexpr const char* kProblemSchema = R"(# A gait design problem (YAML). Required: urdf, contact, swing, outputs, phase, relabel.
urdf: five_link_biped.urdf         # relative to this file, or the name of a shipped model
contact:                           # the stance foot: link and point in its frame
  link: left_tibia
  point: [0, 0, -0.4]
swing:                             # the swing foot (the stance foot after the next impact)
  link: right_tibia
  point: [0, 0, -0.4]
outputs: [left_knee, left_hip, right_hip, right_knee]   # one per coordinate but p_1 and q_n
phase: {stance_pitch: 1, left_knee: -0.5}   # theta = sum of coefficient x coordinate
control_inputs: [left_knee, left_hip, right_hip, right_knee]   # optional: the outputs' actuators
relabel:                           # at impact the legs trade names
  swap: [[left_hip, right_hip], [left_knee, right_knee]]
  negate: []                       # coordinates with q+ = -q- (relative leg angles, compass gaits)
gains: {kp: 400, kd: 40}           # optional (these values)
degree: 5                          # optional: Bezier degree M >= 3
bounds:                            # optional, each with the default shown
  friction: 0.5                    # |F_t|/F_n in stance and at impact
  normal_force: 0.3                # stance F_n >= this x m g
  torque: 0.9                      # |u| <= this x URDF effort
  joint_margin: 0.05               # rad from each end of a URDF range
  clearance: 0.02                  # swing-foot height (m) for s in clearance_window
  clearance_window: [0.15, 0.85]
  touchdown_speed: 0.05            # swing foot's downward speed at impact (m/s)
  liftoff_speed: 0.02              # old stance foot's upward speed after impact (m/s)
  eigenvalue: 0.8                  # zero-dynamics Poincare eigenvalue
  min_phase_rate: 0.45             # |dtheta/dt| along the step (rad/s)
  speed: [0.5, 1.0]                # m/s
  step_length: [0.3, 0.5]          # m
search: {rounds: 8, evaluations_per_round: 6000}   # optional
output: five_link_gait.txt         # optional: gait file name (default: <yaml name>_gait.txt)
)";

/// A problem file, read: the model to load and the problem to solve.
struct ProblemFile {
  std::string path;          ///< the YAML file
  std::string urdf;          ///< resolved URDF path
  StanceOptions stance;
  GaitProblem problem;
  DesignOptions search;
  std::string output;        ///< gait file name
};

namespace detail {

class YamlReader {
 public:
  explicit YamlReader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    const YAML::Mark mk = n.Mark();
    throw ModelError(path_ + (mk.line >= 0 ? ":" + std::to_string(mk.line + 1) : std::string()) + ": " + what);
  }
  /// A map's keys must be among `allowed`; returns the map.
  void keys(const YAML::Node& n, const std::string& where, const std::set<std::string>& allowed) const {
    if (!n.IsMap()) fail(n, where + ": expected a map of keys");
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, where + ": unknown key '" + k + "' (expected one of: " + list + ")");
      }
    }
  }
  YAML::Node need(const YAML::Node& n, const std::string& key, const std::string& where) const {
    if (!n[key]) fail(n, where + ": missing key '" + key + "'");
    return n[key];
  }
  double number(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + ": expected a number");
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) fail(n, what + ": must be finite");
      return v;
    } catch (const YAML::BadConversion&) {
      fail(n, what + ": '" + n.Scalar() + "' is not a number");
    }
  }
  int integer(const YAML::Node& n, const std::string& what) const {
    const double v = number(n, what);
    if (v != std::floor(v) || std::abs(v) > 1e9) fail(n, what + ": expected an integer");
    return int(v);
  }
  std::string text(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + ": expected a name");
    return n.Scalar();
  }
  std::vector<std::string> names(const YAML::Node& n, const std::string& what) const {
    if (!n.IsSequence()) fail(n, what + ": expected a list of names, like [a, b]");
    std::vector<std::string> v;
    for (const auto& e : n) v.push_back(text(e, what));
    return v;
  }
  Eigen::Vector3d vector3(const YAML::Node& n, const std::string& what) const {
    if (!n.IsSequence() || n.size() != 3) fail(n, what + ": expected three numbers, like [0, 0, -0.4]");
    return {number(n[0], what), number(n[1], what), number(n[2], what)};
  }
  Band band(const YAML::Node& n, const std::string& what) const {
    if (!n.IsSequence() || n.size() != 2) fail(n, what + ": expected [lo, hi]");
    const Band b{number(n[0], what), number(n[1], what)};
    if (!(b.lo <= b.hi)) fail(n, what + ": lo must not exceed hi");
    return b;
  }
  void foot(const YAML::Node& n, const std::string& what, std::string& link, Eigen::Vector3d& point) const {
    keys(n, what, {"link", "point"});
    link = text(need(n, "link", what), what + ".link");
    point = vector3(need(n, "point", what), what + ".point");
  }

 private:
  std::string path_;
};

}  // namespace detail

/// Reads a problem file (kProblemSchema). Throws ModelError naming the file, line and key.
inline ProblemFile parseProblemFile(const std::string& yaml, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ModelError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  try {  // a node of the wrong kind (a list where a name belongs, …) is a YAML::Exception too
    const detail::YamlReader r(path);
    r.keys(root, "problem", {"urdf", "contact", "swing", "outputs", "phase", "control_inputs", "relabel", "gains",
                             "degree", "bounds", "search", "output"});
    ProblemFile f;
    f.path = path;
    const std::string urdf = r.text(r.need(root, "urdf", "problem"), "urdf");
    namespace fs = std::filesystem;
    const std::string local = (fs::path(path).parent_path() / urdf).string();  // an absolute urdf stays itself
    f.urdf = fs::is_regular_file(local) ? local : modelPath(urdf);
    if (!fs::is_regular_file(f.urdf))
      r.fail(root["urdf"], "urdf: '" + urdf + "' is neither next to the problem file (" + local +
                               ") nor a shipped model (" + f.urdf + ")");
    r.foot(r.need(root, "contact", "problem"), "contact", f.stance.contact_link, f.stance.contact_point);
    GaitProblem& p = f.problem;
    r.foot(r.need(root, "swing", "problem"), "swing", p.swing_link, p.swing_point);
    p.outputs = r.names(r.need(root, "outputs", "problem"), "outputs");
    const YAML::Node ph = r.need(root, "phase", "problem");
    if (!ph.IsMap() || ph.size() == 0) r.fail(ph, "phase: expected a map {coordinate: coefficient, ...}");
    for (const auto& kv : ph) p.phase.push_back({kv.first.as<std::string>(), r.number(kv.second, "phase")});
    if (root["control_inputs"]) p.control_inputs = r.names(root["control_inputs"], "control_inputs");
    const YAML::Node rl = r.need(root, "relabel", "problem");
    r.keys(rl, "relabel", {"swap", "negate"});
    if (rl["swap"]) {
      if (!rl["swap"].IsSequence()) r.fail(rl["swap"], "relabel.swap: expected a list of pairs, like [[a, b]]");
      for (const auto& pair : rl["swap"]) {
        const auto v = r.names(pair, "relabel.swap");
        if (v.size() != 2) r.fail(pair, "relabel.swap: each entry is a pair [a, b]");
        p.swaps.push_back({v[0], v[1]});
      }
    }
    if (rl["negate"]) p.negated = r.names(rl["negate"], "relabel.negate");
    if (const YAML::Node g = root["gains"]) {
      r.keys(g, "gains", {"kp", "kd"});
      if (g["kp"]) p.kp = r.number(g["kp"], "gains.kp");
      if (g["kd"]) p.kd = r.number(g["kd"], "gains.kd");
    }
    if (root["degree"]) p.degree = r.integer(root["degree"], "degree");
    if (const YAML::Node b = root["bounds"]) {
      // Each key once: the numbers and the bands [lo, hi] of GaitBounds.
      using Numbers = std::pair<const char*, double GaitBounds::*>;
      using Bands = std::pair<const char*, Band GaitBounds::*>;
      static const Numbers numbers[] = {
          {"friction", &GaitBounds::friction},         {"normal_force", &GaitBounds::normal_force},
          {"torque", &GaitBounds::torque},             {"joint_margin", &GaitBounds::joint_margin},
          {"clearance", &GaitBounds::clearance},       {"touchdown_speed", &GaitBounds::touchdown_speed},
          {"liftoff_speed", &GaitBounds::liftoff_speed}, {"eigenvalue", &GaitBounds::eigenvalue},
          {"min_phase_rate", &GaitBounds::min_phase_rate}};
      static const Bands bands[] = {{"clearance_window", &GaitBounds::clearance_window},
                                    {"speed", &GaitBounds::speed},
                                    {"step_length", &GaitBounds::step_length}};
      std::set<std::string> allowed;
      for (const auto& n : numbers) allowed.insert(n.first);
      for (const auto& n : bands) allowed.insert(n.first);
      r.keys(b, "bounds", allowed);
      GaitBounds& gb = p.bounds;
      for (const auto& [k, v] : numbers)
        if (b[k]) gb.*v = r.number(b[k], std::string("bounds.") + k);
      for (const auto& [k, v] : bands)
        if (b[k]) gb.*v = r.band(b[k], std::string("bounds.") + k);
    }
    if (const YAML::Node s = root["search"]) {
      r.keys(s, "search", {"rounds", "evaluations_per_round"});
      if (s["rounds"]) f.search.rounds = r.integer(s["rounds"], "search.rounds");
      if (s["evaluations_per_round"])
        f.search.evaluations_per_round = r.integer(s["evaluations_per_round"], "search.evaluations_per_round");
      if (f.search.rounds < 1 || f.search.evaluations_per_round < 1)
        r.fail(s, "search: rounds and evaluations_per_round must be at least 1");
    }
    std::string stem = std::filesystem::path(path).filename().string();
    if (stem.size() > 5 && stem.substr(stem.size() - 5) == ".yaml") stem.resize(stem.size() - 5);
    f.output = root["output"] ? r.text(root["output"], "output") : stem + "_gait.txt";
    if (f.output.find('/') != std::string::npos)
      r.fail(root["output"], "output: a file name without folders (the folder is --out)");
    p.model_file = std::filesystem::path(f.urdf).filename().string();
    return f;
  } catch (const YAML::Exception& e) {
    throw ModelError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg +
                     " (the problem file's schema: primer_design_gait --help)");
  }
}

/// Reads a problem file from disk.
inline ProblemFile loadProblemFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": cannot open problem file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseProblemFile(ss.str(), path);
}

}  // namespace primer
