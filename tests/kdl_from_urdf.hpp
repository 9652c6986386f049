#pragma once
// urdfdom -> KDL, shared by tests/test_kdl.cpp and the benchmarks (bench/): primer's stance model
// rebuilt as a KDL tree directly from the urdfdom model (no kdl_parser / ROS), re-rooted at the
// stance contact link by hand, in primer's stance coordinates (model/urdf_loader.hpp):
//   world (massless dummy root: KDL ignores the root's inertia) -> prismatic p1_x -> [p1_y] ->
//   prismatic p1_z -> [revolute stance_pitch about world y through the contact point, planar]
//   -> stance link -> ... every other URDF link, joints traversed backwards where the walk from the
//   stance link goes from a URDF child to its parent (rotation/translation -q about the same axis,
//   segment tip = inverse of the joint origin).
// KDL's joint order is mapped to primer's coordinate order by joint name (kdlToPrimer for the tree,
// chainToPrimer for a chain); toKdl/fromKdl convert vectors and matrices with those maps.
// Failures throw std::runtime_error.
#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <kdl/chain.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <kdl/tree.hpp>
#include <urdf_parser/urdf_parser.h>

#include "primer/model/model.hpp"

namespace kdl_from_urdf {

inline KDL::Vector toKdl(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }
inline KDL::Vector toKdl(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }

inline KDL::Frame toKdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    toKdl(p.position));
}

/// A link's inertia in its own frame (the KDL segment's tip frame).
inline KDL::RigidBodyInertia inertiaOf(const urdf::ModelInterface& u, const std::string& link) {
  const urdf::LinkConstSharedPtr l = u.getLink(link);
  if (!l || !l->inertial) return KDL::RigidBodyInertia::Zero();
  const urdf::Inertial& in = *l->inertial;
  const KDL::RotationalInertia Ic(in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz);  // about the COM
  // Inertia in the <inertial> frame (COM at its origin), re-expressed in the link frame.
  return toKdl(in.origin) * KDL::RigidBodyInertia(in.mass, KDL::Vector::Zero(), Ic);
}

struct StanceTree {
  KDL::Tree tree{"world"};
  std::vector<std::string> links;  ///< URDF links in the order they were added
};

/// The stance tree, built from the URDF alone (see the file comment).
inline StanceTree buildStanceTree(const urdf::ModelInterface& u, const std::string& contact_link,
                           const Eigen::Vector3d& contact_point, bool planar) {
  StanceTree st;
  KDL::Tree& tree = st.tree;
  auto add = [&](const KDL::Segment& s, const std::string& hook) {
    if (!tree.addSegment(s, hook)) throw std::runtime_error("KDL rejected segment " + s.getName());
  };
  add(KDL::Segment("p1_x_link", KDL::Joint("p1_x", KDL::Joint::TransX)), "world");
  std::string hook = "p1_x_link";
  if (!planar) {
    add(KDL::Segment("p1_y_link", KDL::Joint("p1_y", KDL::Joint::TransY)), hook);
    hook = "p1_y_link";
  }
  // The stance link: its contact point sits at the origin of the last virtual joint.
  const KDL::Frame to_link(-toKdl(contact_point));
  if (planar) {
    add(KDL::Segment("p1_z_link", KDL::Joint("p1_z", KDL::Joint::TransZ)), hook);
    add(KDL::Segment(contact_link, KDL::Joint("stance_pitch", KDL::Joint::RotY), to_link,
                     inertiaOf(u, contact_link)),
        "p1_z_link");
  } else {
    add(KDL::Segment(contact_link, KDL::Joint("p1_z", KDL::Joint::TransZ), to_link,
                     inertiaOf(u, contact_link)),
        hook);
  }
  st.links.push_back(contact_link);

  // Depth-first walk of the URDF joint graph from the stance link.
  std::function<void(const std::string&, const std::string&)> expand = [&](const std::string& link,
                                                                            const std::string& via) {
    for (const auto& [jname, j] : u.joints_) {
      if (jname == via) continue;
      const bool fwd = j->parent_link_name == link, rev = j->child_link_name == link;
      if (!fwd && !rev) continue;
      const std::string next = fwd ? j->child_link_name : j->parent_link_name;
      const KDL::Frame T = toKdl(j->parent_to_joint_origin_transform);  // parent link -> child link at 0
      KDL::Vector a = toKdl(j->axis);
      a.Normalize();
      const bool fixed = j->type == urdf::Joint::FIXED;
      const KDL::Joint::JointType type =
          j->type == urdf::Joint::PRISMATIC ? KDL::Joint::TransAxis : KDL::Joint::RotAxis;
      KDL::Segment seg;
      if (fwd) {
        // As kdl_parser does: the joint at the child's origin, axis in parent coordinates.
        const KDL::Joint kj = fixed ? KDL::Joint(jname, KDL::Joint::Fixed) : KDL::Joint(jname, T.p, T.M * a, type);
        seg = KDL::Segment(next, kj, T, inertiaOf(u, next));
      } else {
        // Backwards: the URDF parent is reached from the child through M(a, q)^-1 = M(-a, q)
        // about the child's origin, then the inverse of the joint origin.
        const KDL::Joint kj = fixed ? KDL::Joint(jname, KDL::Joint::Fixed)
                                    : KDL::Joint(jname, KDL::Vector::Zero(), -a, type);
        seg = KDL::Segment(next, kj, T.Inverse(), inertiaOf(u, next));
      }
      add(seg, link);
      st.links.push_back(next);
      expand(next, jname);
    }
  };
  expand(contact_link, "");
  return st;
}

/// For each KDL joint index, the primer coordinate index (by joint name).
inline std::vector<int> kdlToPrimer(const primer::Model& m, const KDL::Tree& tree) {
  std::vector<int> map(tree.getNrOfJoints(), -1);
  for (const auto& [name, el] : tree.getSegments()) {
    const KDL::Joint& j = GetTreeElementSegment(el).getJoint();
    if (j.getType() == KDL::Joint::Fixed) continue;
    map.at(GetTreeElementQNr(el)) = m.coordinate(j.getName());
  }
  for (int k : map)
    if (k < 0) throw std::runtime_error("KDL tree: a joint has no primer coordinate");
  return map;
}

inline std::vector<int> chainToPrimer(const primer::Model& m, const KDL::Chain& chain) {
  std::vector<int> map;
  for (const auto& s : chain.segments)
    if (s.getJoint().getType() != KDL::Joint::Fixed) map.push_back(m.coordinate(s.getJoint().getName()));
  return map;
}

/// A chain from the world to `tip` through every moving joint. Subtrees hanging off the path by
/// fixed joints only (e.g. the three-link biped's hip mass) are lumped into the path segment they
/// hang from, with KDL's own inertia transformations.
inline KDL::Chain lumpedChain(const KDL::Tree& tree, const std::string& tip) {
  KDL::Chain path;
  if (!tree.getChain("world", tip, path)) throw std::runtime_error("KDL tree: no chain from world to " + tip);
  std::vector<std::string> on_path{"world"};
  for (const auto& s : path.segments) on_path.push_back(s.getName());
  const auto& segs = tree.getSegments();
  // Inertia of the fixed-only subtree below `el`, in the frame of el's tip.
  std::function<KDL::RigidBodyInertia(const KDL::TreeElement&)> fixedSubtree =
      [&](const KDL::TreeElement& el) {
        KDL::RigidBodyInertia I = KDL::RigidBodyInertia::Zero();
        for (const auto& c : GetTreeElementChildren(el)) {
          const KDL::Segment& cs = GetTreeElementSegment(c->second);
          if (std::find(on_path.begin(), on_path.end(), cs.getName()) != on_path.end()) continue;
          if (cs.getJoint().getType() != KDL::Joint::Fixed)  // the chain must hold all moving joints
            throw std::runtime_error("KDL chain to " + tip + " misses the moving joint of " + cs.getName());
          I = I + cs.pose(0) * (cs.getInertia() + fixedSubtree(c->second));
        }
        return I;
      };
  KDL::Chain chain;
  for (const auto& s : path.segments) {
    const KDL::RigidBodyInertia extra = fixedSubtree(segs.at(s.getName()));
    chain.addSegment(KDL::Segment(s.getName(), s.getJoint(), s.getFrameToTip(), s.getInertia() + extra));
  }
  return chain;
}


inline KDL::JntArray toKdl(const Eigen::VectorXd& v, const std::vector<int>& map) {
  KDL::JntArray a(static_cast<unsigned int>(map.size()));
  for (std::size_t k = 0; k < map.size(); ++k) a(static_cast<unsigned int>(k)) = v(map[k]);
  return a;
}

inline Eigen::VectorXd fromKdl(const KDL::JntArray& a, const std::vector<int>& map, int nq) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(nq);
  for (std::size_t k = 0; k < map.size(); ++k) v(map[k]) = a(static_cast<unsigned int>(k));
  return v;
}

inline Eigen::MatrixXd fromKdl(const KDL::JntSpaceInertiaMatrix& M, const std::vector<int>& map, int nq) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(nq, nq);
  for (std::size_t r = 0; r < map.size(); ++r)
    for (std::size_t c = 0; c < map.size(); ++c)
      D(map[r], map[c]) = M(static_cast<unsigned int>(r), static_cast<unsigned int>(c));
  return D;
}

}  // namespace kdl_from_urdf
