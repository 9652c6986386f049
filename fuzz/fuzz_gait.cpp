// libFuzzer target: gait text -> primer::parseGait (hzd/gait.hpp, the from-string entry point of
// loadGait) -> controller and zero dynamics on the parsed gait (tools/fuzz.sh).
//
// The model is chosen from the input's `model:` field (five-link, VLIP, else three-link), so
// the fuzzer gets past the model check. A bad input must end in a primer::Error whose message
// names the source ("fuzz_gait.txt"); anything else is a bug. A gait that loads is exercised: the
// IO-linearising controller on the manifold, the restriction dynamics and a transversality scan;
// Status::Ok must come with finite results.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "primer/hzd/gait.hpp"
#include "primer/hzd/transversality.hpp"
#include "primer/hzd/closed_loop.hpp"
#include "primer/model/robots.hpp"

namespace {

const char* const kSource = "fuzz_gait.txt";

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_gait: %s: %s\n", what, detail.c_str());
  std::abort();
}

const primer::Model& modelFor(const std::string& text) {
  static const primer::Model three = primer::threeLinkBiped(), five = primer::fiveLinkBiped(), v = primer::vlip();
  const std::size_t k = text.find("model:");
  const std::string field = k == std::string::npos ? "" : text.substr(k, text.find('\n', k) - k);
  if (field.find("five") != std::string::npos) return five;
  if (field.find("vlip") != std::string::npos) return v;
  return three;
}

void exercise(const primer::Model& m, const primer::Gait& g) {
  const int n = g.vc.size();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n), uf = Eigen::VectorXd::Zero(m.nu());
  primer::HzdData ws(m, n);
  for (double s : {0.0, 0.5, 1.0}) {
    const double th = g.vc.theta_plus + s * g.vc.phaseSpan();
    const Eigen::VectorXd x = primer::stateOnManifold(m, g.vc, th, g.dtheta_plus);
    const primer::Status st = primer::ioLinearizingControl(m, g.vc, g.gains, ws, x.head(m.nq), x.tail(m.nq), zero, uf);
    if (st == primer::Status::Ok && !(ws.u.allFinite() && ws.outputs.y.allFinite()))
      fail("ioLinearizingControl returned Ok with non-finite results", "");
    primer::ManifoldPoint p;
    const primer::Status rs = primer::restrictionDynamics(m, g.vc, g.gains, ws, th, g.dtheta_plus, zero, uf, p);
    if (rs == primer::Status::Ok && !(std::isfinite(p.ddtheta) && ws.u.allFinite() && ws.zd.F.allFinite()))
      fail("restrictionDynamics returned Ok with non-finite results", "");
  }
  const primer::TransversalityReport r = primer::transversalityAlongGait(m, g.vc, g.gains, 8);
  if (r.status == primer::Status::Ok && !(std::isfinite(r.min_abs_alpha) && std::isfinite(r.min_rcond)))
    fail("transversality report Ok with non-finite margins", "");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const primer::Model& m = modelFor(text);
  try {
    const primer::Gait g = primer::parseGait(text, m, kSource);
    exercise(m, g);
  } catch (const primer::Error& e) {
    if (std::string(e.what()).find(kSource) == std::string::npos)
      fail("primer::Error without the source name", e.what());
  }
  return 0;
}
