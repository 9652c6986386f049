// The C++ side of python/tests/test_agreement.py: the library's own results for inputs the test
// sends on stdin, printed with 17 significant digits (lossless), one JSON object per input line.
//   python_reference dynamics MODEL   line: q dq u      -> M, H, B, G, T, V, qdd, F, status
//   python_reference tick             line: q dq        -> u, sigma, status (its number) after one tick (dt 1 ms) of
//                                     the five-link scenario's primed controller, ticks in sequence
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "primer/model/dynamics.hpp"
#include "primer/model/robots.hpp"
#include "primer/model/stance.hpp"
#include "primer/sim/five_link_scenario.hpp"

namespace {

void values(const char* name, const double* v, Eigen::Index n) {
  std::printf("\"%s\": [", name);
  for (Eigen::Index i = 0; i < n; ++i) std::printf("%s%.17g", i ? ", " : "", v[i]);
  std::printf("], ");
}
void print(const char* name, const Eigen::MatrixXd& a) {  // column-major, with its shape
  values(name, a.data(), a.size());
  std::printf("\"%s_shape\": [%ld, %ld], ", name, long(a.rows()), long(a.cols()));
}
void print(const char* name, const Eigen::VectorXd& v) { values(name, v.data(), v.size()); }

bool readLine(std::vector<double>& v) {
  std::string line;
  if (!std::getline(std::cin, line)) return false;
  std::istringstream in(line);
  v.clear();
  for (double x; in >> x;) v.push_back(x);
  return true;
}

primer::Model model(const std::string& name) {
  if (name == "five_link") return primer::fiveLinkBiped();
  if (name == "three_link") return primer::threeLinkBiped();
  if (name == "vlip") return primer::vlip();
  throw std::invalid_argument("unknown model '" + name + "' (five_link, three_link, vlip)");
}

int dynamics(const primer::Model& m) {
  primer::Data<double> d(m);
  const int n = m.nq, nu = m.nu();
  for (std::vector<double> v; readLine(v);) {
    if (int(v.size()) != 2 * n + nu) throw std::invalid_argument("a line needs q, dq and u");
    const Eigen::VectorXd q = Eigen::VectorXd::Map(v.data(), n), dq = Eigen::VectorXd::Map(v.data() + n, n),
                          u = Eigen::VectorXd::Map(v.data() + 2 * n, nu);
    std::printf("{");
    print("M", primer::massMatrix(m, d, q));
    print("H", primer::nonlinearEffects(m, d, q, dq));
    print("B", primer::inputMatrix(m, d, q));
    print("G", primer::gravityVector(m, d, q));
    std::printf("\"T\": %.17g, \"V\": %.17g, ", primer::kineticEnergy(m, d, q, dq), primer::potentialEnergy(m, d, q));
    const primer::Status st = primer::stanceAcceleration(m, d, q, dq, u);
    print("qdd", d.qdd);
    print("F", d.F);
    std::printf("\"status\": %d}\n", int(st));
  }
  return 0;
}

int tick() {
  namespace fs = primer::five_link_scenario;
  const primer::Model m = primer::fiveLinkBiped();
  const primer::Gait gait = primer::loadGait(primer::modelPath("five_link_gait.txt"), m);
  const primer::PrimedController c = fs::makeController(m, gait, fs::Config{});
  primer::PrimedControllerData d(c);
  for (std::vector<double> v; readLine(v);) {
    if (int(v.size()) != 2 * m.nq) throw std::invalid_argument("a line needs q and dq");
    const Eigen::VectorXd q = Eigen::VectorXd::Map(v.data(), m.nq), dq = Eigen::VectorXd::Map(v.data() + m.nq, m.nq);
    const primer::Status st = primer::controlTick(c, d, q, dq, 1e-3);
    std::printf("{");
    print("u", d.u);
    print("sigma", d.primer.sigma);
    std::printf("\"status\": %d}\n", int(st));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "dynamics" && argc == 3) return dynamics(model(argv[2]));
    if (mode == "tick" && argc == 2) return tick();
    std::cerr << "usage: python_reference dynamics MODEL | python_reference tick\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "python_reference: " << e.what() << "\n";
    return 2;
  }
}
