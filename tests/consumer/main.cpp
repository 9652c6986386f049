// Consumer of an installed primer: loads a shipped model from the installed share directory and
// checks the mass matrix. Usage: consumer [EXPECTED_PREFIX]; with a prefix, also checks that the
// models come from under it (not from the source tree). Returns nonzero on any failure.
#include <iostream>
#include <string>

#include <primer/model/dynamics.hpp>
#include <primer/model/robots.hpp>

int main(int argc, char** argv) {
  try {
    const std::string dir = PRIMER_MODEL_DIR;
    std::cout << "PRIMER_MODEL_DIR = " << dir << "\n";
    if (argc > 1 && dir.rfind(argv[1], 0) != 0) {
      std::cerr << "FAIL: models are not taken from the install prefix " << argv[1] << "\n";
      return 1;
    }
    const primer::Model m = primer::fiveLinkBiped();
    primer::Data<double> d(m);
    Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(m.nq, -0.4, 0.6);
    primer::massMatrix(m, d, q);
    const double asym = (d.D - d.D.transpose()).cwiseAbs().maxCoeff();
    std::cout << m.source << ": nq = " << m.nq << ", mass " << m.totalMass()
              << " kg, max |D - D^T| = " << asym << "\n";
    if (m.nq != 7 || !(asym <= 1e-12 * d.D.cwiseAbs().maxCoeff()) || !(d.D.diagonal().minCoeff() > 0)) {
      std::cerr << "FAIL: unexpected model or mass matrix not symmetric\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "FAIL: " << e.what() << "\n";
    return 1;
  }
  std::cout << "consumer OK\n";
  return 0;
}
