#pragma once
// What the loader does with a URDF written for another tool (ROS, Gazebo, a floating-base
// simulator), so that nothing is changed or ignored silently: a floating or planar base joint is
// removed (primer adds the stance coordinates itself), <transmission> elements and joints whose
// range urdfdom defaults to [0, 0] are reported, urdfdom's console output is captured, and a
// planar model whose joints or thrusters leave the x-z plane is refused. What it reports goes into
// Model::warnings; what it refuses is a ModelError naming the element and what to do.
#include <cmath>
#include <cstdio>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "primer/model/config.hpp"
#include "primer/model/errors.hpp"
#include "primer/model/kinematics.hpp"
#include "primer/model/model.hpp"
#include "primer/model/urdf_xml.hpp"

namespace primer::detail {

/// Removes each floating or planar joint whose parent is a root link without inertia (a "world"
/// or "base" placeholder), and that link; refuses one anywhere else. Returns whether it removed any.
PRIMER_INLINE bool stripBaseJoints(const std::string& source, TiXmlElement* robot, std::vector<std::string>& warnings);

/// Warnings for what urdfdom reads differently from what the file may mean: <transmission>
/// elements (primer actuates a joint when its <limit effort> is > 0) and revolute or prismatic
/// joints without a range (urdfdom gives them [0, 0]).
PRIMER_INLINE void importWarnings(const TiXmlElement* robot, std::vector<std::string>& warnings);

/// urdfdom's model of the text, with what urdfdom logs (console_bridge) captured instead of
/// printed: returned in `log` (one line per message). urdfdom's console is global, so parses are
/// serialised.
PRIMER_INLINE urdf::ModelInterfaceSharedPtr parseUrdfCaptured(const std::string& xml, std::vector<std::string>& log);

/// A planar model's joints must turn about (revolute) or slide in (prismatic) the world's y normal
/// and its thrusters push in the x-z plane, at q = 0; otherwise its planar dynamics would be wrong.
PRIMER_INLINE void checkPlanar(const Model& m);

#if PRIMER_DEFINITIONS

PRIMER_INLINE bool stripBaseJoints(const std::string& source, TiXmlElement* robot, std::vector<std::string>& warnings) {
  std::set<std::string> children;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint"))
    if (const TiXmlElement* c = j->FirstChildElement("child"))
      if (const char* l = c->Attribute("link")) children.insert(l);
  bool removed = false;
  for (TiXmlElement* j = robot->FirstChildElement("joint"); j;) {
    TiXmlElement* next = j->NextSiblingElement("joint");
    const char* t = j->Attribute("type");
    const std::string type = t ? t : "";
    if (type == "floating" || type == "planar") {
      const std::string name = j->Attribute("name") ? j->Attribute("name") : "?";
      const TiXmlElement* p = j->FirstChildElement("parent");
      const std::string parent = p && p->Attribute("link") ? p->Attribute("link") : "";
      TiXmlElement* link = nullptr;
      for (TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link"))
        if (l->Attribute("name") && parent == l->Attribute("name")) link = l;
      const bool massless_root = link && !children.count(parent) && !link->FirstChildElement("inertial");
      int uses = 0;  // joints hanging from that link
      for (const TiXmlElement* k = robot->FirstChildElement("joint"); k; k = k->NextSiblingElement("joint"))
        if (const TiXmlElement* kp = k->FirstChildElement("parent"))
          uses += kp->Attribute("link") && parent == kp->Attribute("link");
      if (!massless_root || uses != 1)
        throw ModelError(source + ": joint '" + name + "' has type '" + type +
                         "': primer models the base itself (the stance coordinates p_1 and, planar, the stance "
                         "pitch), so a floating or planar joint is accepted only from a root link without "
                         "inertia, which is then removed; make this joint revolute, prismatic or fixed");
      warnings.push_back("joint '" + name + "' (" + type + ") from the base link '" + parent +
                         "' removed, with that link: primer adds the stance coordinates p_1 and, in a planar "
                         "model, the stance pitch itself");
      robot->RemoveChild(link);
      robot->RemoveChild(j);
      removed = true;
    }
    j = next;
  }
  return removed;
}

PRIMER_INLINE void importWarnings(const TiXmlElement* robot, std::vector<std::string>& warnings) {
  auto effortOf = [&](const std::string& joint) -> double {
    for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint"))
      if (j->Attribute("name") && joint == j->Attribute("name")) {
        const TiXmlElement* lim = j->FirstChildElement("limit");
        double e = 0;
        return lim && lim->Attribute("effort") && parseNumber(lim->Attribute("effort"), e) ? e : 0.0;
      }
    return -1;  // no such joint
  };
  for (const TiXmlElement* t = robot->FirstChildElement("transmission"); t; t = t->NextSiblingElement("transmission")) {
    const std::string name = t->Attribute("name") ? t->Attribute("name") : "?";
    for (const TiXmlElement* j = t->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
      const std::string joint = j->Attribute("name") ? j->Attribute("name") : "?";
      const double effort = effortOf(joint);
      if (effort > 0)
        warnings.push_back("transmission '" + name + "' ignored: joint '" + joint +
                           "' is actuated by its <limit effort>, as primer reads actuation");
      else
        warnings.push_back("transmission '" + name + "' ignored: joint '" + joint + "' is " +
                           (effort < 0 ? "not a joint of the model" : "not actuated (its <limit effort> is 0)") +
                           "; primer actuates a joint when its <limit effort> is > 0");
    }
  }
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* t = j->Attribute("type");
    const TiXmlElement* lim = j->FirstChildElement("limit");
    if (!t || !lim || (std::string(t) != "revolute" && std::string(t) != "prismatic")) continue;
    if (!lim->Attribute("lower") && !lim->Attribute("upper"))
      warnings.push_back("joint '" + std::string(j->Attribute("name")) + "' (" + t +
                         ") has no lower or upper limit, so its range is [0, 0] (urdfdom's default): give both, "
                         "or make it continuous");
  }
}

PRIMER_INLINE urdf::ModelInterfaceSharedPtr parseUrdfCaptured(const std::string& xml, std::vector<std::string>& log) {
  struct Capture : console_bridge::OutputHandler {
    std::vector<std::string>* lines;
    void log(const std::string& text, console_bridge::LogLevel, const char*, int) override { lines->push_back(text); }
  } capture;
  capture.lines = &log;
  static std::mutex console;
  const std::lock_guard<std::mutex> lock(console);
  console_bridge::useOutputHandler(&capture);
  struct Restore {
    ~Restore() { console_bridge::restorePreviousOutputHandler(); }
  } restore;
  return urdf::parseURDF(xml);
}

PRIMER_INLINE void checkPlanar(const Model& m) {
  if (m.stance != StanceKind::Planar) return;
  Data<double> d(m);
  forwardKinematics(m, d, Eigen::VectorXd::Zero(m.nq));
  auto fmt = [](const Eigen::Vector3d& v) {
    char b[96];
    std::snprintf(b, sizeof b, "(%.3g, %.3g, %.3g)", v.x(), v.y(), v.z());
    return std::string(b);
  };
  const std::string fix = ": load it as a spatial model (StanceKind::Spatial with a phase joint) or make it planar";
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    const Joint& j = m.bodies[i].joint;
    if (j.is_virtual) continue;
    const bool revolute = j.type == JointType::Revolute;
    const Eigen::Vector3d a = d.R[i] * (revolute ? m.bodies[i].S.head<3>() : m.bodies[i].S.tail<3>());
    const bool in_plane = revolute ? std::abs(a.x()) + std::abs(a.z()) < 1e-9 * a.norm() : std::abs(a.y()) < 1e-9 * a.norm();
    if (!in_plane)
      throw ModelError(m.source + ": joint '" + j.name + "' " + (revolute ? "turns about " : "slides along ") + fmt(a) +
                       " in the world at q = 0, but a planar model's joints " +
                       (revolute ? "turn about y" : "slide in the x-z plane") + fix);
  }
  for (const Thruster& t : m.thrusters) {
    const Eigen::Vector3d a = d.R[std::size_t(t.at.body)] * t.direction;
    if (std::abs(a.y()) > 1e-9) throw ModelError(m.source + ": thruster '" + t.name + "' pushes along " + fmt(a) +
                                                 " at q = 0, out of a planar model's x-z plane" + fix);
  }
}

#endif  // PRIMER_DEFINITIONS

}  // namespace primer::detail
