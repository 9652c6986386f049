#pragma once
// Builds a Model from a URDF file (urdfdom), re-rooted at the stance contact link.
//
// Conventions (docs/models.md):
//  - Supported joints: revolute, continuous, prismatic, fixed (fixed joints are merged).
//  - A revolute/prismatic/continuous joint is actuated when its <limit effort> is > 0.
//  - Thrusters are declared as <thruster name=".." link=".." max_thrust=".." [reversible="true"]>
//    with an <origin xyz rpy> in the link frame and an <axis xyz> giving the thrust direction.
//  - Planar stance: p_1 = [x, z], q_n = pitch of the stance link about world y ("stance_pitch").
//    Spatial stance: p_1 = [x, y, z], q_n = the URDF joint named by phase_joint.
//  - Coordinates are ordered q = [other joints in tree order from the stance link; p_1; q_n] (eq 8).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <locale>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "primer/model/model.hpp"

namespace primer {

struct StanceOptions {
  std::string contact_link;                                ///< link touching the ground
  Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();  ///< in that link's frame
  StanceKind kind = StanceKind::Planar;
  std::string phase_joint;  ///< spatial stance only: the unactuated phase coordinate q_n
  Eigen::Vector3d gravity{0, 0, -9.81};
};

namespace detail {

inline Transform toTransform(const urdf::Pose& pose) {
  Transform T;
  const Eigen::Quaterniond qt(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  T.R = qt.normalized().toRotationMatrix();
  T.p = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

inline Transform translation(const Eigen::Vector3d& p) {
  Transform T;
  T.p = p;
  return T;
}

/// Checks a link's inertia is physical: mass >= 0, rotational inertia symmetric positive
/// semi-definite with principal moments obeying the triangle inequality. Point masses and massless
/// links (zero inertia) are valid.
inline void checkInertia(const std::string& source, const std::string& link, double mass,
                         const Eigen::Matrix3d& I) {
  const std::string where = source + ": link '" + link + "': ";
  if (!std::isfinite(mass) || !I.allFinite()) throw ModelError(where + "non-finite inertial");
  if (mass < 0) throw ModelError(where + "negative mass " + std::to_string(mass));
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  const double tol = 1e-9 * std::max(1.0, ev.cwiseAbs().maxCoeff());
  if (ev.minCoeff() < -tol)
    throw ModelError(where + "inertia is not positive semi-definite (eigenvalue " +
                     std::to_string(ev.minCoeff()) + ")");
  if (ev(0) + ev(1) < ev(2) - tol)
    throw ModelError(where + "inertia violates the triangle inequality (principal moments " +
                     std::to_string(ev(0)) + ", " + std::to_string(ev(1)) + ", " +
                     std::to_string(ev(2)) + ")");
  if (mass == 0 && ev.maxCoeff() > tol)
    throw ModelError(where + "rotational inertia without mass");
}

/// The number syntax urdfdom accepts (urdf::strToDouble: classic locale, the whole text), finite.
/// Checking it here means urdfdom never rejects a number primer accepted, so every rejection can
/// name the element.
inline bool parseNumber(const std::string& text, double& v) {
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  in >> v;
  return !in.fail() && in.eof() && std::isfinite(v);
}

inline double attrDouble(const std::string& source, const TiXmlElement* e, const char* name,
                         const std::string& what, bool required, double fallback) {
  const char* a = e->Attribute(name);
  if (!a) {
    if (required) throw ModelError(source + ": " + what + ": missing attribute '" + name + "'");
    return fallback;
  }
  double v = 0;
  if (!parseNumber(a, v))
    throw ModelError(source + ": " + what + ": attribute '" + name + "' is not a number: '" + a +
                     "'");
  return v;
}

inline Eigen::Vector3d attrVector(const std::string& source, const TiXmlElement* e,
                                  const char* name, const std::string& what,
                                  const Eigen::Vector3d& fallback) {
  const char* a = e ? e->Attribute(name) : nullptr;
  if (!a) return fallback;
  // urdfdom's rule (urdf::Vector3::init): pieces separated by single spaces, empty pieces skipped,
  // each a whole number; tabs and newlines are not separators.
  const std::string text(a);
  std::vector<double> xyz;
  for (std::size_t b = 0; b <= text.size();) {
    const std::size_t e2 = std::min(text.find(' ', b), text.size());
    const std::string piece = text.substr(b, e2 - b);
    b = e2 + 1;
    if (piece.empty()) continue;
    double v = 0;
    if (!parseNumber(piece, v))
      throw ModelError(source + ": " + what + ": attribute '" + name +
                       "' needs three numbers separated by spaces, got '" + a + "'");
    xyz.push_back(v);
  }
  if (xyz.size() != 3)
    throw ModelError(source + ": " + what + ": attribute '" + name + "' needs three numbers, got " +
                     std::to_string(xyz.size()) + " in '" + a + "'");
  return Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
}

inline Transform originOf(const std::string& source, const TiXmlElement* e,
                          const std::string& what) {
  const TiXmlElement* o = e->FirstChildElement("origin");
  Transform T;
  T.p = attrVector(source, o, "xyz", what + " origin", Eigen::Vector3d::Zero());
  const Eigen::Vector3d rpy = attrVector(source, o, "rpy", what + " origin", Eigen::Vector3d::Zero());
  T.R = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
  return T;
}

/// After a TinyXML parse error: finds the element left open or closed by the wrong tag, so the
/// message can name it ("link 'shin' opened at line 5 is not closed ..."). Empty if none found.
inline std::string xmlErrorContext(const std::string& xml) {
  struct Open {
    std::string label;
    std::string name;
    int line;
  };
  std::vector<Open> stack;
  int line = 1;
  std::size_t i = 0;
  auto skipTo = [&](const char* end) {
    const std::size_t k = xml.find(end, i);
    const std::size_t stop = k == std::string::npos ? xml.size() : k + std::string(end).size();
    line += int(std::count(xml.begin() + std::ptrdiff_t(i), xml.begin() + std::ptrdiff_t(stop), '\n'));
    i = stop;
  };
  while (i < xml.size()) {
    if (xml[i] != '<') {
      line += xml[i] == '\n';
      ++i;
    } else if (xml.compare(i, 4, "<!--") == 0) {
      skipTo("-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      skipTo("]]>");
    } else if (i + 1 < xml.size() && (xml[i + 1] == '?' || xml[i + 1] == '!')) {
      skipTo(">");
    } else {
      const int start = line;
      std::size_t j = i + 1;
      char quote = 0;
      for (; j < xml.size() && (quote || xml[j] != '>'); ++j) {
        line += xml[j] == '\n';
        if (quote && xml[j] == quote) quote = 0;
        else if (!quote && (xml[j] == '"' || xml[j] == '\'')) quote = xml[j];
      }
      if (j >= xml.size()) return "tag opened at line " + std::to_string(start) + " is not terminated";
      const std::string tag = xml.substr(i + 1, j - i - 1);
      i = j + 1;
      const bool closing = !tag.empty() && tag[0] == '/';
      const bool empty = !tag.empty() && tag.back() == '/';
      const std::size_t b = closing ? 1 : 0;
      const std::size_t e = tag.find_first_of(" \t\r\n/", b);
      const std::string name = tag.substr(b, e == std::string::npos ? std::string::npos : e - b);
      std::string label = name;
      for (const char* key : {" name=\"", " name='", "\tname=\"", "\nname=\""}) {
        const std::size_t k = tag.find(key);
        if (k == std::string::npos) continue;
        const std::size_t v = k + std::string(key).size();
        label += " '" + tag.substr(v, tag.find_first_of("\"'", v) - v) + "'";
        break;
      }
      if (closing) {
        if (stack.empty())
          return "closing tag </" + name + "> at line " + std::to_string(start) + " has no opening tag";
        if (stack.back().name != name)
          return stack.back().label + " opened at line " + std::to_string(stack.back().line) +
                 " is not closed (found </" + name + "> at line " + std::to_string(start) + ")";
        stack.pop_back();
      } else if (!empty) {
        stack.push_back({label, name, start});
      }
    }
  }
  if (!stack.empty())
    return stack.back().label + " opened at line " + std::to_string(stack.back().line) + " is not closed";
  return "";
}

/// Checks on the raw XML that urdfdom would otherwise only log, so that every rejection names the
/// file and element. Returns the thruster declarations.
inline std::vector<std::pair<std::string, const TiXmlElement*>> precheck(
    const std::string& source, const TiXmlElement* robot) {
  std::set<std::string> links;
  for (const TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const char* n = l->Attribute("name");
    if (!n) throw ModelError(source + ": a <link> has no name");
    if (!links.insert(n).second) throw ModelError(source + ": duplicate link '" + std::string(n) + "'");
  }
  if (links.empty()) throw ModelError(source + ": <robot> has no <link>");
  if (!robot->Attribute("name")) throw ModelError(source + ": <robot> has no name attribute");
  if (const char* v = robot->Attribute("version")) {
    // urdfdom reads "major.minor" (two integers) and supports 1.0 only.
    const std::string text(v);
    const std::size_t dot = text.find('.');
    int major = -1, minor = -1;
    auto integer = [](const std::string& t, int& out) {
      std::istringstream in(t);
      in.imbue(std::locale::classic());
      in >> out;
      return !t.empty() && !in.fail() && in.eof();
    };
    const bool ok = dot != std::string::npos && text.find('.', dot + 1) == std::string::npos &&
                    integer(text.substr(0, dot), major) && integer(text.substr(dot + 1), minor) &&
                    major == 1 && minor == 0;
    if (!ok) throw ModelError(source + ": <robot> version '" + text + "' is not supported (urdfdom reads 1.0)");
  }
  std::set<std::string> materials;
  for (const TiXmlElement* mt = robot->FirstChildElement("material"); mt; mt = mt->NextSiblingElement("material"))
    if (const char* n = mt->Attribute("name"))
      if (!materials.insert(n).second) throw ModelError(source + ": duplicate material '" + std::string(n) + "'");
  std::set<std::string> joint_names;
  std::map<std::string, std::string> parent_joint;  // child link -> joint
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* n = j->Attribute("name");
    const char* t = j->Attribute("type");
    const std::string what = "joint '" + std::string(n ? n : "?") + "'";
    if (!n) throw ModelError(source + ": a <joint> has no name");
    if (!joint_names.insert(n).second) throw ModelError(source + ": duplicate joint '" + std::string(n) + "'");
    if (!t) throw ModelError(source + ": " + what + " has no type");
    const std::string type = t;
    if (type != "revolute" && type != "continuous" && type != "prismatic" && type != "fixed")
      throw ModelError(source + ": " + what + " has unsupported type '" + type +
                       "' (supported: revolute, continuous, prismatic, fixed)");
    for (const char* role : {"parent", "child"}) {
      const TiXmlElement* e = j->FirstChildElement(role);
      const char* l = e ? e->Attribute("link") : nullptr;
      if (!l) throw ModelError(source + ": " + what + " has no <" + role + " link=...>");
      if (!links.count(l))
        throw ModelError(source + ": " + what + " names unknown " + role + " link '" + l + "'");
    }
    const std::string child = j->FirstChildElement("child")->Attribute("link");
    if (child == j->FirstChildElement("parent")->Attribute("link"))
      throw ModelError(source + ": " + what + " connects link '" + child + "' to itself");
    if (parent_joint.count(child))
      throw ModelError(source + ": link '" + child + "' is the child of two joints, '" +
                       parent_joint[child] + "' and '" + n + "' (the links must form a tree)");
    parent_joint[child] = n;
    const TiXmlElement* lim = j->FirstChildElement("limit");
    if ((type == "revolute" || type == "prismatic") && !lim)
      throw ModelError(source + ": " + what + " (" + type + ") needs a <limit>");
    if (lim) {  // urdfdom reads a <limit> on any joint type
      const double effort = attrDouble(source, lim, "effort", what + " limit", true, 0);
      if (effort < 0) throw ModelError(source + ": " + what + ": negative effort limit");
      attrDouble(source, lim, "velocity", what + " limit", true, 0);
      const double lo = attrDouble(source, lim, "lower", what + " limit", false, 0);
      const double hi = attrDouble(source, lim, "upper", what + " limit", false, 0);
      if (lo > hi) throw ModelError(source + ": " + what + ": lower limit above upper limit");
    }
    // The other joint elements urdfdom parses (and rejects the model over).
    if (const TiXmlElement* sc = j->FirstChildElement("safety_controller")) {
      attrDouble(source, sc, "k_velocity", what + " safety_controller", true, 0);
      for (const char* a : {"soft_lower_limit", "soft_upper_limit", "k_position"})
        attrDouble(source, sc, a, what + " safety_controller", false, 0);
    }
    if (const TiXmlElement* ca = j->FirstChildElement("calibration"))
      for (const char* a : {"rising", "falling"}) attrDouble(source, ca, a, what + " calibration", false, 0);
    if (const TiXmlElement* mi = j->FirstChildElement("mimic")) {
      if (!mi->Attribute("joint")) throw ModelError(source + ": " + what + " mimic: missing attribute 'joint'");
      for (const char* a : {"multiplier", "offset"}) attrDouble(source, mi, a, what + " mimic", false, 0);
    }
    if (const TiXmlElement* dy = j->FirstChildElement("dynamics")) {
      if (!dy->Attribute("damping") && !dy->Attribute("friction"))
        throw ModelError(source + ": " + what + " dynamics: needs 'damping' or 'friction'");
      for (const char* a : {"damping", "friction"}) attrDouble(source, dy, a, what + " dynamics", false, 0);
    }
    const TiXmlElement* ax = j->FirstChildElement("axis");
    const Eigen::Vector3d a = attrVector(source, ax, "xyz", what + " axis", Eigen::Vector3d::UnitX());
    if (type != "fixed" && a.norm() < 1e-12) throw ModelError(source + ": " + what + " has a zero axis");
    originOf(source, j, what);
  }
  std::vector<std::string> roots;
  for (const std::string& l : links)
    if (!parent_joint.count(l)) roots.push_back(l);
  if (roots.empty()) throw ModelError(source + ": no root link: the joints form a loop");
  if (roots.size() > 1)
    throw ModelError(source + ": links '" + roots[0] + "' and '" + roots[1] +
                     "' are not connected (both are the child of no joint; the links must form a tree)");
  // One root, every link with one parent, and still not a tree: some links form a loop that does
  // not reach the root. urdfdom 3.0 accepts such a file and leaks the loop (its links hold each
  // other by shared_ptr), so it is rejected here, naming a link on the loop.
  {
    std::map<std::string, std::string> parent_link;  // child link -> parent link
    for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint"))
      parent_link[j->FirstChildElement("child")->Attribute("link")] = j->FirstChildElement("parent")->Attribute("link");
    std::map<std::string, int> state;  // 1: on the path being walked, 2: reaches the root
    for (const std::string& l : links) {
      std::vector<std::string> path;
      std::string at = l;
      while (state[at] == 0) {  // walk up until the root or a link known to reach it
        state[at] = 1;
        path.push_back(at);
        const auto it = parent_link.find(at);
        if (it == parent_link.end()) break;  // the root
        at = it->second;
        if (state[at] == 1)
          throw ModelError(source + ": link '" + at + "' is on a loop of joints (joint '" + parent_joint[at] +
                           "'; the links must form a tree)");
      }
      for (const std::string& p : path) state[p] = 2;
    }
  }
  for (const TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const std::string what = "link '" + std::string(l->Attribute("name")) + "'";
    const TiXmlElement* in = l->FirstChildElement("inertial");
    if (!in) continue;
    const TiXmlElement* mass = in->FirstChildElement("mass");
    if (!mass) throw ModelError(source + ": " + what + ": <inertial> without <mass>");
    const double m = attrDouble(source, mass, "value", what + " mass", true, 0);
    const TiXmlElement* I = in->FirstChildElement("inertia");
    Eigen::Matrix3d Im = Eigen::Matrix3d::Zero();
    if (I) {
      const char* names[6] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
      double v[6];
      for (int k = 0; k < 6; ++k) v[k] = attrDouble(source, I, names[k], what + " inertia", true, 0);
      Im << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
    }
    checkInertia(source, l->Attribute("name"), m, Im);
    originOf(source, in, what + " inertial");
  }
  std::vector<std::pair<std::string, const TiXmlElement*>> thrusters;
  for (const TiXmlElement* t = robot->FirstChildElement("thruster"); t; t = t->NextSiblingElement("thruster")) {
    const char* n = t->Attribute("name");
    if (!n) throw ModelError(source + ": a <thruster> has no name");
    const char* l = t->Attribute("link");
    const std::string what = "thruster '" + std::string(n) + "'";
    if (!l) throw ModelError(source + ": " + what + " has no link attribute");
    if (!links.count(l)) throw ModelError(source + ": " + what + " names unknown link '" + l + "'");
    thrusters.emplace_back(n, t);
  }
  return thrusters;
}

/// Every number of a built model is finite. Each URDF attribute is checked on input, but
/// combinations can still overflow (masses of links merged through fixed joints, chained origins
/// of ~1e308), and a NaN model would make every algorithm return NaN.
inline void checkFinite(const Model& m) {
  for (const Body& b : m.bodies) {
    const Joint& j = b.joint;
    const bool ok = std::isfinite(b.mass) && b.com.allFinite() && b.inertia_com.allFinite() &&
                    spatialInertia(b).allFinite() && b.S.allFinite() && j.axis.allFinite() &&
                    j.pre.R.allFinite() && j.pre.p.allFinite() && j.post.R.allFinite() && j.post.p.allFinite();
    if (!ok)
      throw ModelError(m.source + ": link '" + b.name + "' (joint '" + j.name +
                       "'): its combined inertia or placement is not finite (numbers too large)");
  }
  for (const Frame& f : m.frames)
    if (!f.in_body.R.allFinite() || !f.in_body.p.allFinite())
      throw ModelError(m.source + ": link '" + f.name + "': its placement is not finite (numbers too large)");
  for (const Thruster& t : m.thrusters)
    if (!t.at.point.allFinite() || !t.direction.allFinite() || !std::isfinite(t.max_thrust))
      throw ModelError(m.source + ": thruster '" + t.name + "': placement or direction is not finite");
}

}  // namespace detail

/// Builds a stance Model from URDF text. `source` names the file in error messages.
inline Model loadModelFromString(const std::string& xml, const StanceOptions& opt,
                                 const std::string& source = "<string>") {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) {
    const std::string context = detail::xmlErrorContext(xml);
    throw ModelError(source + ": malformed XML at line " + std::to_string(doc.ErrorRow()) + ": " +
                     doc.ErrorDesc() + (context.empty() ? "" : " (" + context + ")"));
  }
  const TiXmlElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Value()) != "robot")
    throw ModelError(source + ": root element is not <robot>");
  const auto thruster_xml = detail::precheck(source, robot);

  urdf::ModelInterfaceSharedPtr urdf;
  try {
    urdf = urdf::parseURDF(xml);
  } catch (const std::exception& e) {  // urdfdom throws from some of its number and tree parsers
    throw ModelError(source + ": urdfdom rejected the model: " + e.what());
  }
  if (!urdf) throw ModelError(source + ": urdfdom rejected the model (it logs the cause on stderr)");
  if (!urdf->getLink(opt.contact_link))
    throw ModelError(source + ": unknown stance contact link '" + opt.contact_link + "'");
  if (!opt.contact_point.allFinite())
    throw ModelError(source + ": stance contact point is not finite");
  if (!opt.gravity.allFinite()) throw ModelError(source + ": gravity vector is not finite");

  Model m;
  m.source = source;
  m.stance = opt.kind;
  m.gravity = opt.gravity;

  // Virtual root chain that places the stance contact point at p_1.
  const bool planar = opt.kind == StanceKind::Planar;
  const std::vector<std::pair<std::string, Eigen::Vector3d>> p1_axes =
      planar ? std::vector<std::pair<std::string, Eigen::Vector3d>>{{"p1_x", Eigen::Vector3d::UnitX()},
                                                                    {"p1_z", Eigen::Vector3d::UnitZ()}}
             : std::vector<std::pair<std::string, Eigen::Vector3d>>{{"p1_x", Eigen::Vector3d::UnitX()},
                                                                    {"p1_y", Eigen::Vector3d::UnitY()},
                                                                    {"p1_z", Eigen::Vector3d::UnitZ()}};
  for (std::size_t k = 0; k < p1_axes.size(); ++k) {
    Body b;
    b.name = p1_axes[k].first;
    b.parent = int(m.bodies.size()) - 1;
    b.joint.name = p1_axes[k].first;
    b.joint.type = JointType::Prismatic;
    b.joint.axis = p1_axes[k].second;
    b.joint.is_virtual = true;
    m.bodies.push_back(b);
  }
  // The stance link's own body: planar gets the pitch joint, spatial reuses the last p_1 joint.
  Body stance;
  stance.name = opt.contact_link;
  if (planar) {
    stance.parent = int(m.bodies.size()) - 1;
    stance.joint.name = "stance_pitch";
    stance.joint.type = JointType::Revolute;
    stance.joint.axis = Eigen::Vector3d::UnitY();
    stance.joint.is_virtual = true;
    stance.joint.post = detail::translation(-opt.contact_point);
    m.bodies.push_back(stance);
  } else {
    Body& last = m.bodies.back();  // p1_z carries the stance link
    last.name = opt.contact_link;
    last.joint.post = detail::translation(-opt.contact_point);
  }
  m.frames.push_back({opt.contact_link, int(m.bodies.size()) - 1, Transform{}});

  // Breadth-first walk of the URDF joint graph from the stance link.
  std::vector<urdf::JointSharedPtr> joints;
  for (const auto& kv : urdf->joints_) joints.push_back(kv.second);
  // Keep the document order of joints (urdfdom stores them in a map).
  std::vector<std::string> doc_order;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint"))
    doc_order.push_back(j->Attribute("name"));
  std::sort(joints.begin(), joints.end(), [&](const auto& a, const auto& b) {
    return std::find(doc_order.begin(), doc_order.end(), a->name) <
           std::find(doc_order.begin(), doc_order.end(), b->name);
  });

  auto addInertia = [&](int body, const Transform& link_in_body, const urdf::Link& link) {
    if (!link.inertial) return;
    const urdf::Inertial& in = *link.inertial;
    const Transform Tc = link_in_body * detail::toTransform(in.origin);
    Eigen::Matrix3d Il;
    Il << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    Body& b = m.bodies[body];
    const double m1 = b.mass, m2 = in.mass, mt = m1 + m2;
    if (mt <= 0) return;
    const Eigen::Vector3d c2 = Tc.p;
    const Eigen::Vector3d c = (m1 * b.com + m2 * c2) / mt;
    auto shift = [](double mass, const Eigen::Vector3d& d) {
      return mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    };
    b.inertia_com = b.inertia_com + shift(m1, b.com - c) + Tc.R * Il * Tc.R.transpose() + shift(m2, c2 - c);
    b.com = c;
    b.mass = mt;
  };
  addInertia(int(m.bodies.size()) - 1, Transform{}, *urdf->getLink(opt.contact_link));

  std::vector<std::string> queue{opt.contact_link};
  std::set<std::string> visited{opt.contact_link};
  struct Pending {
    int body;
    double lo, hi, effort;
  };
  std::vector<Pending> pending;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::string a = queue[head];
    const Frame fa = m.frame(a);
    for (const auto& j : joints) {
      const bool fwd = j->parent_link_name == a;
      const bool rev = j->child_link_name == a;
      if (!fwd && !rev) continue;
      const std::string bname = fwd ? j->child_link_name : j->parent_link_name;
      if (visited.count(bname)) continue;  // the edge we came through (urdfdom rejects loops)
      visited.insert(bname);
      queue.push_back(bname);
      const Transform T = detail::toTransform(j->parent_to_joint_origin_transform);
      if (j->type == urdf::Joint::FIXED) {
        m.frames.push_back({bname, fa.body, fa.in_body * (fwd ? T : T.inverse())});
        addInertia(fa.body, m.frames.back().in_body, *urdf->getLink(bname));
        continue;
      }
      Body b;
      b.name = bname;
      b.parent = fa.body;
      b.joint.name = j->name;
      b.joint.type = j->type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
      Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
      axis.stableNormalize();  // plain normalize() overflows to a zero axis for entries ~1e200
      b.joint.reversed = rev;
      if (fwd) {
        b.joint.pre = fa.in_body * T;
        b.joint.axis = axis;
      } else {
        b.joint.pre = fa.in_body;
        b.joint.axis = -axis;
        b.joint.post = T.inverse();
      }
      m.bodies.push_back(b);
      m.frames.push_back({bname, int(m.bodies.size()) - 1, Transform{}});
      addInertia(int(m.bodies.size()) - 1, Transform{}, *urdf->getLink(bname));
      const bool limited = j->type != urdf::Joint::CONTINUOUS && j->limits;
      pending.push_back({int(m.bodies.size()) - 1,
                         limited ? j->limits->lower : -std::numeric_limits<double>::infinity(),
                         limited ? j->limits->upper : std::numeric_limits<double>::infinity(),
                         j->limits ? j->limits->effort : 0.0});
    }
  }
  if (visited.size() != urdf->links_.size()) {
    std::string loose;
    for (const auto& kv : urdf->links_)
      if (!visited.count(kv.first)) loose = kv.first;
    throw ModelError(source + ": link '" + loose + "' is not connected to the stance link '" +
                     opt.contact_link + "'");
  }

  // Coordinate indices: [joints (tree order) except the phase joint; p_1; q_n].
  int phase_body = -1;
  if (planar) {
    phase_body = int(p1_axes.size());
    if (!opt.phase_joint.empty() && opt.phase_joint != "stance_pitch")
      throw ModelError(source + ": planar stance uses stance_pitch as q_n; phase_joint '" +
                       opt.phase_joint + "' is not supported");
  } else {
    for (std::size_t i = 0; i < m.bodies.size(); ++i)
      if (!m.bodies[i].joint.is_virtual && m.bodies[i].joint.name == opt.phase_joint) phase_body = int(i);
    if (phase_body < 0)
      throw ModelError(source + ": phase joint '" + opt.phase_joint + "' is not a moving joint");
  }
  int next = 0;
  for (std::size_t i = 0; i < m.bodies.size(); ++i)
    if (!m.bodies[i].joint.is_virtual && int(i) != phase_body) m.bodies[i].joint.q_index = next++;
  for (std::size_t k = 0; k < p1_axes.size(); ++k) {
    m.bodies[k].joint.q_index = next;
    m.p1.push_back(next++);
  }
  m.bodies[phase_body].joint.q_index = next;
  m.qn = next++;
  m.nq = next;
  m.coordinate_names.assign(m.nq, "");
  m.lower.assign(m.nq, -std::numeric_limits<double>::infinity());
  m.upper.assign(m.nq, std::numeric_limits<double>::infinity());
  for (const Body& b : m.bodies) m.coordinate_names[b.joint.q_index] = b.joint.name;
  for (const Pending& p : pending) {
    const Joint& j = m.bodies[p.body].joint;
    // A reversed joint keeps its URDF value, so its range is unchanged.
    m.lower[j.q_index] = p.lo;
    m.upper[j.q_index] = p.hi;
    if (p.effort > 0) m.actuators.push_back({j.name, j.q_index, p.effort});
  }
  std::sort(m.actuators.begin(), m.actuators.end(),
            [](const Actuator& a, const Actuator& b) { return a.q_index < b.q_index; });

  // Motion subspaces in body frames.
  for (Body& b : m.bodies) {
    Eigen::Matrix<double, 6, 1> s0 = Eigen::Matrix<double, 6, 1>::Zero();
    if (b.joint.type == JointType::Revolute) s0.head<3>() = b.joint.axis;
    else s0.tail<3>() = b.joint.axis;
    // Twist of the post-motion frame, re-expressed in the body frame (post maps body -> post-motion).
    const Transform inv = b.joint.post.inverse();
    b.S.head<3>() = inv.R * s0.head<3>();
    b.S.tail<3>() = inv.R * s0.tail<3>() + inv.p.cross(inv.R * s0.head<3>());
  }

  // Thrusters.
  for (const auto& [name, e] : thruster_xml) {
    const std::string what = "thruster '" + name + "'";
    const Transform To = detail::originOf(source, e, what);
    const Eigen::Vector3d axis =
        detail::attrVector(source, e->FirstChildElement("axis"), "xyz", what + " axis", Eigen::Vector3d::UnitX());
    if (axis.norm() < 1e-12) throw ModelError(source + ": " + what + " has a zero axis");
    Thruster t;
    t.name = name;
    t.at = m.point(e->Attribute("link"), To.p);
    t.direction = m.frame(e->Attribute("link")).in_body.R * To.R * axis.stableNormalized();
    t.max_thrust = detail::attrDouble(source, e, "max_thrust", what, true, 0);
    if (t.max_thrust < 0) throw ModelError(source + ": " + what + ": negative max_thrust");
    const char* rv = e->Attribute("reversible");
    t.reversible = rv && std::string(rv) == "true";
    m.thrusters.push_back(t);
  }
  m.contact = {m.frame(opt.contact_link).body, Eigen::Vector3d::Zero()};
  m.contact.point = opt.contact_point;
  detail::checkFinite(m);
  return m;
}

/// Builds a stance Model from a URDF file.
inline Model loadModel(const std::string& path, const StanceOptions& opt) {
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return loadModelFromString(ss.str(), opt, path);
}

}  // namespace primer
