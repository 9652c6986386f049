#pragma once
// A walk recorded for drawing: the robot as polylines through points of its links (a Figure), and
// every 1/fps seconds of the run a Frame in world coordinates (the stance, swing and body
// polylines, the stance foot, the GRF, the thrusts, μ, the patch flag and σ). The examples' gnuplot
// animation (examples/animation.hpp) and the HTML viewer (html_viewer.hpp) draw the same frames;
// the Python module records them from a finished walk.
//   viewer::Recorder rec(model, fiveLinkFigure());  rec.add(...) every tick;  rec.frames()
// Header-only in both link modes (docs/architecture.md).
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "primer/model/kinematics.hpp"
#include "primer/model/model.hpp"

namespace primer::viewer {

/// A point in a URDF link's frame; an empty link name is the stance contact point.
using Point = std::pair<std::string, Eigen::Vector3d>;
using Polyline = std::vector<Point>;

/// How to draw a robot: polylines through points of its links. In the controller's stance
/// coordinates the stance leg is always the same links (the gait relabels the coordinates at each
/// impact), so the colours follow the legs' roles, not their names.
struct Figure {
  std::vector<Polyline> stance, swing, body;
  bool spatial = false;  ///< 3D view (the VLIP), else the x-z plane
};

/// The shipped robots (the link frames of models/*.urdf).
inline Figure fiveLinkFigure() {
  const Eigen::Vector3d o = Eigen::Vector3d::Zero(), foot(0, 0, -0.4);
  return {{{{"left_tibia", foot}, {"left_tibia", o}, {"left_femur", o}}},
          {{{"left_femur", o}, {"right_tibia", o}, {"right_tibia", foot}}},
          {{{"torso", o}, {"torso", {0, 0, 0.63}}}}};
}
inline Figure threeLinkFigure() {
  const Eigen::Vector3d o = Eigen::Vector3d::Zero(), foot(0, 0, -1);
  return {{{{"left_leg", foot}, {"left_leg", o}}}, {{{"right_leg", o}, {"right_leg", foot}}},
          {{{"torso", o}, {"torso", {0, 0, 0.5}}}}};
}
/// The VLIP: its leg from the foot to the mass, the mass as a short bar along the pitch axis.
inline Figure vlipFigure() {
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  Figure f{{{{"foot", o}, {"body", o}}}, {}, {{{"body", {-0.06, 0, 0}}, {"body", {0.06, 0, 0}}}}};
  f.spatial = true;
  return f;
}

/// The Harpy-class biped (models/harpy.urdf): each leg from its hip through the femur, tibia and
/// tarsus to the foot's sole, its four-bar rod from the femur to the tarsus; the torso between the
/// hips up to its centre of mass, and out to each thruster.
inline Figure harpyFigure() {
  const Eigen::Vector3d o = Eigen::Vector3d::Zero(), sole(0, 0, -0.027);
  const auto leg = [&](const std::string& side, double y) {  // the rod's ends: the URDF's <loop> points
    return std::vector<Polyline>{{{side + "_hip", o}, {side + "_femur", o}, {side + "_tibia", o}, {side + "_tarsus", o},
                                  {side + "_foot", sole}},
                                 {{side + "_femur", {0.04513, y, -0.07817}}, {side + "_tarsus", {-0.03, 0, 0.05196}}}};
  };
  Figure f{leg("left", -0.035), leg("right", 0.035),
           {{{"left_hip", o}, {"torso", o}, {"right_hip", o}},
            {{"torso", o}, {"torso", {0, 0, 0.12}}},
            {{"left_thruster_link", o}, {"torso", {-0.028, 0, 0.16}}, {"right_thruster_link", o}}}};
  f.spatial = true;
  return f;
}

/// A figure for any robot: the five- or three-link one when the model has their links, else one
/// segment from each URDF link's origin to its parent link's, in the body's colour, and the stance
/// contact joined to its link's origin in the stance leg's (a generic tree does not say which
/// links are the swing leg).
inline Figure figureFor(const Model& m) {
  auto link = [&](int body) -> std::string {
    for (const primer::Frame& f : m.frames)
      if (f.body == body && f.name == m.bodies[std::size_t(body)].name) return f.name;
    return "";
  };
  auto has = [&](const char* name) {
    return std::any_of(m.frames.begin(), m.frames.end(), [&](const primer::Frame& f) { return f.name == name; });
  };
  if (has("left_tibia") && has("right_tibia") && has("left_femur") && has("torso")) return fiveLinkFigure();
  if (has("left_leg") && has("right_leg") && has("torso")) return threeLinkFigure();
  if (has("left_tarsus") && has("right_tarsus") && has("left_thruster_link") && has("torso")) return harpyFigure();
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  Figure fig;
  fig.spatial = m.stance != StanceKind::Planar;
  const std::string root = link(m.contact.body);
  if (!root.empty()) fig.stance.push_back({{"", o}, {root, o}});
  for (int b = 0; b < int(m.bodies.size()); ++b) {
    int p = m.bodies[std::size_t(b)].parent;
    while (p >= 0 && link(p).empty()) p = m.bodies[std::size_t(p)].parent;  // skip the virtual bodies
    const std::string child = link(b), parent = p >= 0 ? link(p) : "";
    if (!child.empty() && !parent.empty()) fig.body.push_back({{parent, o}, {child, o}});
  }
  return fig;
}

/// One frame, in world coordinates.
struct Frame {
  double t = 0, mu = 0;  ///< μ NaN: no friction model (no cone drawn)
  bool patch = false;    ///< μ under the stance foot differs from the good ground's
  std::vector<std::vector<Eigen::Vector3d>> stance, swing, body;
  Eigen::Vector3d foot = Eigen::Vector3d::Zero(), grf = Eigen::Vector3d::Zero();
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> thrusts;  ///< (point, force N)
  Eigen::VectorXd sigma;
};

/// Keeps a frame every 1/fps seconds of the run.
class Recorder {
 public:
  Recorder(const Model& m, Figure figure, double fps = 20) : m_(m), fig_(std::move(figure)), d_(m), dt_(1 / fps) {}

  /// The state q in stance coordinates (p_1: the stance foot's world position), the GRF F (world
  /// [x, z] or [x, y, z]), the applied inputs u, μ under the foot and σ. foot_world: where the
  /// stance foot is in the world when q does not say it (the VLIP's stance frame); mirror_y: the
  /// stance frame's y axis points against the world's (the VLIP's mirrored steps).
  void add(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& F, const Eigen::VectorXd& u, double mu,
           bool patch, const Eigen::VectorXd& sigma, const Eigen::Vector3d* foot_world = nullptr,
           bool mirror_y = false) {
    if (!frames_.empty() && t < next_) return;
    next_ = t + dt_ - 1e-9;
    forwardKinematics(m_, d_, q);
    const Eigen::Vector3d flip(1, mirror_y ? -1 : 1, 1);
    const Eigen::Vector3d offset =
        foot_world ? Eigen::Vector3d(*foot_world - flip.cwiseProduct(pointPosition(d_, m_.contact)))
                   : Eigen::Vector3d::Zero();
    auto world = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return offset + flip.cwiseProduct(p); };
    auto lines = [&](const std::vector<Polyline>& ps) {
      std::vector<std::vector<Eigen::Vector3d>> out;
      for (const Polyline& pl : ps) {
        out.emplace_back();
        for (const auto& [link, p] : pl)
          out.back().push_back(world(pointPosition(d_, link.empty() ? m_.contact : m_.point(link, p))));
      }
      return out;
    };
    Frame f;
    f.t = t;
    f.mu = mu;
    f.patch = patch;
    f.stance = lines(fig_.stance);
    f.swing = lines(fig_.swing);
    f.body = lines(fig_.body);
    f.foot = world(pointPosition(d_, m_.contact));
    f.grf = F.size() == 2 ? Eigen::Vector3d(F(0), 0, F(1)) : flip.cwiseProduct(Eigen::Vector3d(F.head<3>()));
    const int na = int(m_.actuators.size());
    for (std::size_t k = 0; k < m_.thrusters.size(); ++k) {
      const Thruster& th = m_.thrusters[k];
      const Eigen::Vector3d dir = d_.R[std::size_t(th.at.body)] * th.direction;
      f.thrusts.emplace_back(world(pointPosition(d_, th.at)), flip.cwiseProduct(dir * u(na + int(k))));
    }
    f.sigma = sigma;
    frames_.push_back(std::move(f));
  }
  const std::vector<Frame>& frames() const { return frames_; }
  bool spatial() const { return fig_.spatial; }
  /// The frames so far, for a writer (they outlive the recorder and its model).
  struct Run run(struct Style style) const;

 private:
  const Model& m_;
  Figure fig_;
  Data<double> d_;
  double dt_, next_ = 0;
  std::vector<Frame> frames_;
};

/// How a run is drawn: its title and the arrows' scales.
struct Style {
  std::string title;
  double weight = 1;        ///< N: the GRF arrow is 0.5 m long at the robot's weight
  double max_thrust = 1;    ///< N: a thrust arrow is 0.3 m long at the largest thrust
  double sigma_range = 0.2; ///< the σ bars' axis (output units)
  std::vector<std::string> sigma_names;
};

/// A recorded run as the writers draw it.
struct Run {
  std::vector<Frame> frames;
  bool spatial = false;  ///< 3D (the VLIP), else a planar robot in the x-z plane
  Style style;
};

inline Run Recorder::run(Style style) const { return {frames_, fig_.spatial, std::move(style)}; }

/// The x intervals of ground the feet stood on while μ was the patch's (one per contiguous run;
/// the last one open ahead, 1e9, when the run ends on the patch).
inline std::vector<std::pair<double, double>> patchIntervals(const std::vector<Frame>& fs) {
  std::vector<std::pair<double, double>> out;
  bool in = false;
  for (const Frame& f : fs) {
    if (f.patch && !in) out.push_back({f.foot.x() - 0.1, f.foot.x() + 0.1});
    if (f.patch) out.back().second = std::max(out.back().second, f.foot.x() + 0.3);
    in = f.patch;
  }
  if (in) out.back().second = 1e9;  // still on the patch at the end: it goes on ahead
  return out;
}

}  // namespace primer::viewer
