// Gait files (hzd/gait.hpp): the shipped gaits load, save/load round-trips, and every kind of bad
// file is rejected with a ModelError naming the file and the field.
#include <catch2/catch.hpp>

#include <cstdio>

#include "primer/hzd/gait.hpp"
#include "primer/model/robots.hpp"

using namespace primer;

namespace {
std::string data(const std::string& f) { return std::string(PRIMER_TEST_DATA) + "/" + f; }

std::string errorOf(const std::string& file, const Model& m) {
  try {
    loadGait(data(file), m);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("Shipped gait files load into consistent structures", "[gait]") {
  const Model m3 = threeLinkBiped(), m5 = fiveLinkBiped();
  const Gait g3 = loadGait(modelPath("three_link_gait.txt"), m3);
  const Gait g5 = loadGait(modelPath("five_link_gait.txt"), m5);
  CHECK(g3.vc.outputs == std::vector<int>{m3.coordinate("left_hip"), m3.coordinate("right_hip")});
  CHECK(g5.vc.outputs.size() == 4);
  CHECK(g5.vc.bezier_coeffs.cols() == 6);  // degree 5 for the five-link
  CHECK(g3.vc.bezier_coeffs.cols() >= 5);  // degree 4 or 5 for the three-link
  for (const Gait* g : {&g3, &g5}) {
    CHECK(g->dtheta_plus > 0);
    CHECK(g->vc.theta_minus > g->vc.theta_plus);
    CHECK(g->gains.Kp.rows() == g->vc.size());
    CHECK(g->gains.control_inputs.size() == std::size_t(g->vc.size()));
    CHECK(g->info.count("speed") == 1);
  }
  CHECK(g5.vc.phase(m5.qn) == 1.0);
  CHECK(g5.vc.phase(m5.coordinate("left_knee")) == -0.5);
  CHECK(g5.relabeling.swing.body == m5.frame("right_tibia").body);
  CHECK(g5.relabeling.perm[m5.coordinate("left_knee")] == m5.coordinate("right_knee"));
  // A gait is tied to its model.
  CHECK_THROWS_AS(loadGait(modelPath("three_link_gait.txt"), m5), ModelError);
}

TEST_CASE("Gait save/load round-trips exactly", "[gait]") {
  const Model m = fiveLinkBiped();
  Gait g = loadGait(modelPath("five_link_gait.txt"), m);
  g.gains.Kp(0, 1) = g.gains.Kp(1, 0) = 3.0;  // a full (non-diagonal) gain matrix
  const std::string path = "test_gait_roundtrip.txt";
  saveGait(path, g, m, "round trip\nsecond comment line");
  const Gait h = loadGait(path, m);
  std::remove(path.c_str());
  CHECK(h.vc.outputs == g.vc.outputs);
  CHECK((h.vc.phase - g.vc.phase).norm() == 0);
  CHECK((h.vc.bezier_coeffs - g.vc.bezier_coeffs).norm() == 0);
  CHECK(h.vc.theta_plus == g.vc.theta_plus);
  CHECK(h.vc.theta_minus == g.vc.theta_minus);
  CHECK((h.gains.Kp - g.gains.Kp).norm() == 0);
  CHECK((h.gains.Kd - g.gains.Kd).norm() == 0);
  CHECK(h.gains.control_inputs == g.gains.control_inputs);
  CHECK(h.relabeling.perm == g.relabeling.perm);
  CHECK(h.dtheta_plus == g.dtheta_plus);
  CHECK(h.info == g.info);
}

TEST_CASE("The well-formed test gait loads", "[gait]") {
  const Model m = threeLinkBiped();
  const Gait g = loadGait(data("gait_good.txt"), m);
  CHECK(g.vc.bezier_coeffs.cols() == 5);
  CHECK(g.vc.bezier_coeffs(0, 4) == 0.1);
  CHECK(g.gains.Kp(1, 1) == 400);
  CHECK(g.gains.Kd(0, 0) == 40);
  CHECK(g.info.at("speed") == 0.8);
}

TEST_CASE("Bad gait files name the file and the field", "[gait][errors]") {
  const Model m = threeLinkBiped();
  struct Case {
    const char* file;
    const char* field;
    const char* detail;
  };
  const Case cases[] = {
      {"gait_missing_field.txt", "theta_minus", "missing"},
      {"gait_wrong_count.txt", "alpha right_hip", "expected 5 numbers, got 4"},
      {"gait_not_a_number.txt", "theta_plus", "not a finite number"},
      {"gait_unknown_coordinate.txt", "outputs", "unknown coordinate 'right_elbow'"},
      {"gait_unknown_field.txt", "damping", "unknown field"},
      {"gait_duplicate_field.txt", "kp", "given twice"},
      {"gait_wrong_model.txt", "model", "five_link_biped.urdf"},
      {"gait_unknown_input.txt", "control_inputs", "unknown input 'right_knee'"},
      {"gait_bad_swap.txt", "swap", "two coordinate names"},
      {"gait_bad_gain.txt", "kp", "positive definite"},
      {"gait_phase_pairs.txt", "phase", "pairs"},
      {"gait_no_colon.txt", "", "expected 'key: value'"},
      {"gait_does_not_exist.txt", "", "cannot open"},
  };
  for (const Case& c : cases) {
    INFO(c.file);
    const std::string msg = errorOf(c.file, m);
    INFO(msg);
    REQUIRE_FALSE(msg.empty());
    CHECK(msg.find(c.file) != std::string::npos);
    if (*c.field) CHECK(msg.find(std::string("'") + c.field + "'") != std::string::npos);
    CHECK(msg.find(c.detail) != std::string::npos);
  }
}
