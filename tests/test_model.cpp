#include <catch2/catch.hpp>
#include <iostream>

#include "primer/primer.hpp"

using namespace primer;

TEST_CASE("smoke") {
  for (const Model& m : {fiveLinkBiped(), threeLinkBiped(), vlip()}) {
    std::cout << m.source << " nq=" << m.nq << " nu=" << m.nu() << "\n";
    for (auto& n : m.coordinate_names) std::cout << "  " << n;
    std::cout << "\n";
    Data<double> d(m);
    Eigen::VectorXd q = Eigen::VectorXd::Constant(m.nq, 0.3);
    massMatrix(m, d, q);
    std::cout << d.D << "\n";
    gravityVector(m, d, q);
    std::cout << d.G.transpose() << "\n";
    REQUIRE(stanceDynamics(m, d, q, Eigen::VectorXd::Zero(m.nq)) == Status::Ok);
    std::cout << "F0 " << d.F0.transpose() << " weight " << m.totalMass() * 9.81 << "\n";
  }
}
