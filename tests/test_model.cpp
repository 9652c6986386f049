// The shipped models: coordinates q = [joints in tree order from the stance link; p_1; q_n],
// inputs, masses, and the stance contact point sitting at p_1.
#include <catch2/catch.hpp>
#include <random>
#include <string>
#include <vector>

#include "primer/model/dynamics.hpp"
#include "primer/model/robots.hpp"
#include "primer/model/stance.hpp"

using namespace primer;

namespace {

struct Expected {
  std::string title;
  Model model;
  std::vector<std::string> coordinates;
  std::vector<std::string> actuators;
  std::vector<std::string> thrusters;
  StanceKind kind;
  double mass;
};

std::vector<Expected> shippedModels() {
  return {
      {"five-link biped (RABBIT)", fiveLinkBiped(),
       {"left_knee", "left_hip", "right_hip", "right_knee", "p1_x", "p1_z", "stance_pitch"},
       {"left_knee", "left_hip", "right_hip", "right_knee"},
       {"torso_thruster"},
       StanceKind::Planar,
       12.0 + 2 * 6.8 + 2 * 3.2},  // 32 kg
      // Grizzle-Abba-Plestan: two 5 kg legs, 15 kg hip, 10 kg torso = 35 kg.
      {"three-link biped", threeLinkBiped(),
       {"left_hip", "right_hip", "p1_x", "p1_z", "stance_pitch"},
       {"left_hip", "right_hip"},
       {"torso_thruster"},
       StanceKind::Planar,
       2 * 5.0 + 15.0 + 10.0},
      // Only the leg is a joint actuator: the pendulum angle (effort 0) and the heading are passive.
      {"VLIP with thrusters", vlip(),
       {"pendulum", "leg", "p1_x", "p1_y", "p1_z", "heading"},
       {"leg"},
       {"thruster_pitch", "thruster_yaw"},
       StanceKind::Spatial,
       4.7},
  };
}

}  // namespace

TEST_CASE("shipped models: coordinates, inputs and masses") {
  for (const Expected& e : shippedModels()) {
    const Model& m = e.model;
    INFO(e.title << " from " << m.source);
    CHECK(m.coordinate_names == e.coordinates);
    REQUIRE(m.nq == int(e.coordinates.size()));
    CHECK(m.stance == e.kind);
    const int nc = e.kind == StanceKind::Planar ? 2 : 3;
    REQUIRE(m.nc() == nc);
    // p_1 is the block just before q_n, and q_n is last.
    for (int k = 0; k < nc; ++k) CHECK(m.p1[k] == m.nq - 1 - nc + k);
    CHECK(m.qn == m.nq - 1);
    CHECK(m.shapeCoordinates().size() == std::size_t(m.nq - 1 - nc));

    REQUIRE(m.actuators.size() == e.actuators.size());
    for (std::size_t k = 0; k < e.actuators.size(); ++k) {
      CHECK(m.actuators[k].name == e.actuators[k]);
      CHECK(m.coordinate_names[m.actuators[k].q_index] == e.actuators[k]);
      CHECK(m.actuators[k].effort_limit > 0);
    }
    REQUIRE(m.thrusters.size() == e.thrusters.size());
    for (std::size_t k = 0; k < e.thrusters.size(); ++k) {
      CHECK(m.thrusters[k].name == e.thrusters[k]);
      CHECK(m.thrusters[k].max_thrust > 0);
      CHECK(m.thrusters[k].reversible);
      CHECK(m.thrusters[k].direction.norm() == Approx(1.0));
    }
    CHECK(m.nu() == int(e.actuators.size() + e.thrusters.size()));
    CHECK(m.totalMass() == Approx(e.mass).epsilon(1e-12));
  }
}

TEST_CASE("shipped models: the stance contact point is at p_1") {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (const Expected& e : shippedModels()) {
    const Model& m = e.model;
    INFO(e.title);
    Data<double> d(m);
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::VectorXd q(m.nq);
      for (int i = 0; i < m.nq; ++i) q(i) = u(rng);
      forwardKinematics(m, d, q);
      const Eigen::Vector3d c = pointPosition(d, m.contact);
      Eigen::Vector3d p1 = Eigen::Vector3d::Zero();
      if (m.stance == StanceKind::Planar) {
        p1.x() = q(m.p1[0]);
        p1.z() = q(m.p1[1]);
      } else {
        p1 = q(m.p1);
      }
      INFO("q = " << q.transpose());
      CHECK((c - p1).norm() < 1e-12);
      // The contact point does not move with any coordinate but p_1: its Jacobian is the selector.
      pointJacobian(m, d, m.contact, d.J);
      Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(3, m.nq);
      if (m.stance == StanceKind::Planar) {
        expected(0, m.p1[0]) = 1;
        expected(2, m.p1[1]) = 1;
      } else {
        for (int k = 0; k < 3; ++k) expected(k, m.p1[k]) = 1;
      }
      CHECK((d.J - expected).norm() < 1e-12);
    }
  }
}

TEST_CASE("shipped models: standing upright, the ground carries the weight") {
  // Bipeds at q = 0 stand straight on a vertical stance leg, an equilibrium with u = 0. (The VLIP
  // has no such pose: with θ = 0 its heading has no inertia, and its leg force is an input.)
  for (const Expected& e : shippedModels()) {
    const Model& m = e.model;
    if (m.stance != StanceKind::Planar) continue;
    INFO(e.title);
    Data<double> d(m);
    REQUIRE(stanceDynamics(m, d, Eigen::VectorXd::Zero(m.nq), Eigen::VectorXd::Zero(m.nq)) == Status::Ok);
    CHECK(d.F0(0) == Approx(0).margin(1e-9));
    CHECK(d.F0(1) == Approx(m.totalMass() * 9.81));
  }
}
