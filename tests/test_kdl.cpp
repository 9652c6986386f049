// primer's rigid-body dynamics against KDL (orocos-kdl), an independent implementation.
//
// The KDL tree is built by tests/kdl_from_urdf.hpp (shared with bench/) directly from the urdfdom
// model (no kdl_parser / ROS), re-rooted at
// the stance contact link by hand, in primer's stance coordinates (urdf_loader.hpp):
//   world (massless dummy root: KDL ignores the root's inertia) -> prismatic p1_x -> [p1_y] ->
//   prismatic p1_z -> [revolute stance_pitch about world y through the contact point, planar]
//   -> stance link -> ... every other URDF link, joints traversed backwards where the walk from the
//   stance link goes from a URDF child to its parent (rotation/translation -q about the same axis,
//   segment tip = inverse of the joint origin).
// KDL's joint order is mapped to primer's coordinate order by joint name. D, H and G are compared
// with KDL's tree recursive Newton-Euler (D column by column: D e_i = ID(q, 0, e_i) without gravity)
// and with ChainDynParam (JntToMass, JntToCoriolis, JntToGravity) along a chain through all moving
// joints, to 1e-9 relative to the entries' scale, on random states.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <urdf_parser/urdf_parser.h>

#include "kdl_from_urdf.hpp"
#include "primer/model/dynamics.hpp"
#include "primer/model/robots.hpp"
#include "random_states.hpp"

using namespace primer;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {

using namespace kdl_from_urdf;
using namespace primer::test;

// ---- comparisons --------------------------------------------------------------------------

struct Case {
  std::string name;
  Model model;
  std::string urdf;
  std::string contact_link;
  Vector3d contact_point;
  bool planar;
  std::string chain_tip;  ///< far end of a chain through every moving joint
};

std::vector<Case> cases() {
  return {
      {"five_link_biped", fiveLinkBiped(), modelPath("five_link_biped.urdf"), "left_tibia",
       Vector3d(0, 0, -0.4), true, "right_tibia"},
      {"three_link_biped", threeLinkBiped(), modelPath("three_link_biped.urdf"), "left_leg",
       Vector3d(0, 0, -1.0), true, "right_leg"},
      {"vlip", vlip(), modelPath("vlip_thrusters.urdf"), "foot", Vector3d::Zero(), false, "body"},
  };
}

}  // namespace

TEST_CASE("KDL agrees with primer: kinematics, D, H, G and inverse dynamics", "[kdl]") {
  std::mt19937 rng(424242);
  for (const Case& c : cases()) {
    INFO(c.name);
    const Model& m = c.model;
    const int n = m.nq;
    const urdf::ModelInterfaceSharedPtr u = urdf::parseURDFFile(c.urdf);
    REQUIRE(u);
    const StanceTree st = buildStanceTree(*u, c.contact_link, c.contact_point, c.planar);
    const KDL::Tree& tree = st.tree;
    REQUIRE(int(tree.getNrOfJoints()) == n);
    const std::vector<int> tmap = kdlToPrimer(m, tree);

    const KDL::Vector grav = toKdl(m.gravity);
    KDL::TreeIdSolver_RNE id(tree, grav);
    KDL::TreeIdSolver_RNE id0(tree, KDL::Vector::Zero());
    KDL::TreeFkSolverPos_recursive fk(tree);

    const KDL::Chain chain = lumpedChain(tree, c.chain_tip);
    REQUIRE(int(chain.getNrOfJoints()) == n);
    const std::vector<int> cmap = chainToPrimer(m, chain);
    KDL::ChainDynParam dyn(chain, grav);

    // Same total mass on both sides (nothing dropped at the root, nothing lost by lumping).
    double kdl_mass = 0, chain_mass = 0;
    for (const auto& [name, el] : tree.getSegments())
      if (name != "world") kdl_mass += GetTreeElementSegment(el).getInertia().getMass();
    for (const auto& s : chain.segments) chain_mass += s.getInertia().getMass();
    CHECK(kdl_mass == Approx(m.totalMass()).epsilon(1e-12));
    CHECK(chain_mass == Approx(m.totalMass()).epsilon(1e-12));

    Data<double> d(m);
    const KDL::WrenchMap no_wrench;
    const KDL::JntArray zero(static_cast<unsigned int>(n));
    for (int s = 0; s < 200; ++s) {
      const VectorXd q = randomConfiguration(m, rng);
      const VectorXd qd = randomVector(n, rng, 2.0);
      const VectorXd qdd = randomVector(n, rng, 5.0);
      INFO("q = " << q.transpose() << "\nqd = " << qd.transpose());
      const KDL::JntArray kq = toKdl(q, tmap), kqd = toKdl(qd, tmap), kqdd = toKdl(qdd, tmap);
      KDL::JntArray tau(static_cast<unsigned int>(n));

      // Kinematics: every URDF link's world pose.
      forwardKinematics(m, d, q);
      for (const std::string& link : st.links) {
        KDL::Frame F;
        REQUIRE(fk.JntToCart(kq, F, link) >= 0);
        const Frame& fr = m.frame(link);
        const Eigen::Matrix3d R = d.R[fr.body] * fr.in_body.R;
        const Vector3d p = d.R[fr.body] * fr.in_body.p + d.p[fr.body];
        Eigen::Matrix3d Rk;
        for (int r = 0; r < 3; ++r)
          for (int k = 0; k < 3; ++k) Rk(r, k) = F.M(r, k);
        INFO("link " << link);
        REQUIRE(maxAbs(R - Rk) <= 1e-12);
        REQUIRE((p - Vector3d(F.p.x(), F.p.y(), F.p.z())).norm() <= 1e-12);
      }

      // D: tree RNE with unit accelerations, no velocity, no gravity; and ChainDynParam.
      const MatrixXd D = massMatrix(m, d, q);
      MatrixXd Dk(n, n);
      for (int i = 0; i < n; ++i) {
        KDL::JntArray e(static_cast<unsigned int>(n));
        for (int k = 0; k < n; ++k)
          if (tmap[k] == i) e(static_cast<unsigned int>(k)) = 1.0;
        REQUIRE(id0.CartToJnt(kq, zero, e, no_wrench, tau) >= 0);
        Dk.col(i) = fromKdl(tau, tmap, n);
      }
      INFO("D primer\n" << D << "\nD KDL tree\n" << Dk);
      REQUIRE(maxAbs(D - Dk) <= 1e-9 * scaleOf(D));
      KDL::JntSpaceInertiaMatrix Mk(static_cast<unsigned int>(n));
      REQUIRE(dyn.JntToMass(toKdl(q, cmap), Mk) >= 0);
      REQUIRE(maxAbs(D - fromKdl(Mk, cmap, n)) <= 1e-9 * scaleOf(D));

      // G: tree RNE at rest with gravity; JntToGravity.
      const VectorXd G = gravityVector(m, d, q);
      REQUIRE(id.CartToJnt(kq, zero, zero, no_wrench, tau) >= 0);
      REQUIRE(maxAbs(G - fromKdl(tau, tmap, n)) <= 1e-9 * scaleOf(G));
      KDL::JntArray gk(static_cast<unsigned int>(n)), ck(static_cast<unsigned int>(n));
      REQUIRE(dyn.JntToGravity(toKdl(q, cmap), gk) >= 0);
      REQUIRE(maxAbs(G - fromKdl(gk, cmap, n)) <= 1e-9 * scaleOf(G));

      // H = C q̇ + G: tree RNE with q̇ and gravity; JntToCoriolis + JntToGravity.
      const VectorXd H = nonlinearEffects(m, d, q, qd);
      REQUIRE(id.CartToJnt(kq, kqd, zero, no_wrench, tau) >= 0);
      INFO("H primer " << H.transpose() << "\nH KDL    " << fromKdl(tau, tmap, n).transpose());
      REQUIRE(maxAbs(H - fromKdl(tau, tmap, n)) <= 1e-9 * scaleOf(H));
      REQUIRE(dyn.JntToCoriolis(toKdl(q, cmap), toKdl(qd, cmap), ck) >= 0);
      const VectorXd Hc = fromKdl(ck, cmap, n) + fromKdl(gk, cmap, n);
      REQUIRE(maxAbs(H - Hc) <= 1e-9 * scaleOf(H));

      // Full inverse dynamics with accelerations.
      const VectorXd t = rnea(m, d, q, qd, qdd);
      REQUIRE(id.CartToJnt(kq, kqd, kqdd, no_wrench, tau) >= 0);
      REQUIRE(maxAbs(t - fromKdl(tau, tmap, n)) <= 1e-9 * scaleOf(t));
    }
  }
}
