// libFuzzer target: URDF text -> primer::loadModelFromString -> dynamics (tools/fuzz.sh).
//
// Each input is loaded twice: with a fixed StanceOptions (the five-link biped's: planar stance on
// left_tibia) and with options taken from the input itself (stance link and phase joint among the
// input's name="..." values, planar or spatial, a contact point). A bad input must end in a
// primer::Error whose message names the source ("fuzz.urdf"); anything else (another exception, a
// crash, a sanitizer report, a leak) is a bug. A model that loads is exercised: Data sized from
// it, stance dynamics, energies and the input matrix at configurations derived from the input;
// Status::Ok must come with finite results.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <console_bridge/console.h>

#include "primer/model/dynamics.hpp"
#include "primer/model/stance.hpp"
#include "primer/model/urdf_loader.hpp"

namespace {

const char* const kSource = "fuzz.urdf";

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_urdf: %s: %s\n", what, detail.c_str());
  std::abort();
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

/// All values of name="..." / name='...' attributes, in order (candidates for link/joint names).
std::vector<std::string> names(const std::string& xml) {
  std::vector<std::string> out;
  for (std::size_t k = xml.find("name="); k != std::string::npos; k = xml.find("name=", k + 5)) {
    const std::size_t q = k + 5;
    if (q >= xml.size() || (xml[q] != '"' && xml[q] != '\'')) continue;
    const std::size_t e = xml.find(xml[q], q + 1);
    if (e == std::string::npos) break;
    out.push_back(xml.substr(q + 1, e - q - 1));
  }
  return out;
}

void exercise(const primer::Model& m, std::uint64_t h) {
  primer::Data<double> d(m);
  Eigen::VectorXd q(m.nq), qd(m.nq);
  for (int i = 0; i < m.nq; ++i) {
    q(i) = double(int((h >> ((3 * i) % 60)) & 15) - 7) * 0.25;
    qd(i) = double(int((h >> ((5 * i + 7) % 60)) & 7) - 3) * 0.5;
  }
  for (int k : m.p1) qd(k) = 0.0;
  const primer::Status st = primer::stanceDynamics(m, d, q, qd);
  if (st == primer::Status::Ok &&
      !(d.qdd0.allFinite() && d.qdd_u.allFinite() && d.F0.allFinite() && d.Lambda.allFinite()))
    fail("stanceDynamics returned Ok with non-finite results", m.source);
  const double T = primer::kineticEnergy(m, d, q, qd);
  if (st == primer::Status::Ok && !std::isfinite(T)) fail("non-finite kinetic energy of a valid state", m.source);
  primer::inputMatrix(m, d, q);
  primer::gravityVector(m, d, q);
  if (m.totalMass() > 0) primer::potentialEnergy(m, d, q);
  for (const auto& t : m.thrusters) (void)primer::pointPosition(d, t.at);
  (void)m.shapeCoordinates();
}

void load(const std::string& xml, const primer::StanceOptions& o, std::uint64_t h) {
  try {
    const primer::Model m = primer::loadModelFromString(xml, o, kSource);
    exercise(m, h);
  } catch (const primer::Error& e) {
    if (std::string(e.what()).find(kSource) == std::string::npos)
      fail("primer::Error without the source name", e.what());
  }
  // Any other exception escapes and aborts the run: libFuzzer reports it as a crash.
}

struct Quiet {
  Quiet() { console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE); }
} quiet;  // urdfdom logs every rejection on stderr; the messages are checked through primer::Error

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  const std::uint64_t h = fnv1a(xml);

  primer::StanceOptions fixed;  // the five-link biped's stance
  fixed.contact_link = "left_tibia";
  fixed.contact_point = Eigen::Vector3d(0, 0, -0.4);
  load(xml, fixed, h);

  const std::vector<std::string> n = names(xml);
  if (n.empty()) return 0;
  primer::StanceOptions o;
  o.contact_link = n[h % n.size()];
  o.kind = (h >> 20) & 1 ? primer::StanceKind::Spatial : primer::StanceKind::Planar;
  if ((h >> 21) & 1) o.phase_joint = n[(h >> 24) % n.size()];
  o.contact_point = Eigen::Vector3d(double((h >> 32) & 3) * 0.1, 0, -double((h >> 34) & 7) * 0.1);
  load(xml, o, h);
  return 0;
}
