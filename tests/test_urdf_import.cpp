// Importing URDFs written for other tools (model/urdf_import.hpp): what the loader removes,
// ignores or is told by urdfdom comes back in Model::warnings; what would give wrong dynamics is a
// ModelError that names the element and says what to do. Nothing is silent.
#include <catch2/catch.hpp>
#include <cstdio>
#include <string>
#include <unistd.h>

#include "primer/model/robots.hpp"

using namespace primer;
using Catch::Matchers::Contains;

namespace {

StanceOptions on(const std::string& link, StanceKind kind = StanceKind::Planar, const std::string& phase = "") {
  StanceOptions o;
  o.contact_link = link;
  o.kind = kind;
  o.phase_joint = phase;
  return o;
}

const std::string kInertia = "<inertial><mass value='1'/><inertia ixx='0.1' ixy='0' ixz='0' iyy='0.1' iyz='0' izz='0.1'/></inertial>";

/// thigh -- knee --> shin, with the knee's extra elements; `extra`: more elements of the robot.
std::string leg(const std::string& knee, const std::string& extra = "") {
  return "<robot name='r'><link name='thigh'>" + kInertia + "</link><link name='shin'>" + kInertia +
         "</link><joint name='knee' type='revolute'><parent link='thigh'/><child link='shin'/>" + knee + "</joint>" +
         extra + "</robot>";
}
const std::string kKnee = "<axis xyz='0 1 0'/><limit lower='-1' upper='1' effort='10' velocity='1'/>";

bool anyContains(const std::vector<std::string>& ws, const std::string& part) {
  for (const std::string& w : ws)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

/// What f writes to stderr (file descriptor 2) while it runs.
template <class F>
std::string stderrOf(F f) {
  std::fflush(stderr);
  const int saved = dup(2);
  std::FILE* tmp = std::tmpfile();
  dup2(fileno(tmp), 2);
  f();
  std::fflush(stderr);
  dup2(saved, 2);
  close(saved);
  std::rewind(tmp);
  std::string out;
  for (int c; (c = std::fgetc(tmp)) != EOF;) out += char(c);
  std::fclose(tmp);
  return out;
}

}  // namespace

TEST_CASE("Import: the shipped models load without a warning", "[import]") {
  CHECK(fiveLinkBiped().warnings.empty());
  CHECK(threeLinkBiped().warnings.empty());
  CHECK(vlip().warnings.empty());
}

TEST_CASE("Import: a floating or planar base joint is removed with its massless link, elsewhere refused", "[import]") {
  for (const char* type : {"floating", "planar"}) {
    INFO(type);
    const std::string base = "<link name='world'/><joint name='base_joint' type='" + std::string(type) +
                             "'><parent link='world'/><child link='thigh'/></joint>";
    const Model with = loadModelFromString(leg(kKnee, base), on("shin"), "base.urdf");
    const Model without = loadModelFromString(leg(kKnee), on("shin"), "plain.urdf");
    CHECK(with.nq == without.nq);
    CHECK(with.coordinate_names == without.coordinate_names);
    CHECK(with.totalMass() == without.totalMass());
    REQUIRE(with.warnings.size() == 1);
    CHECK_THAT(with.warnings[0], Contains("joint 'base_joint' (" + std::string(type) + ") from the base link 'world' removed"));
    CHECK(without.warnings.empty());
  }
  // From a link with mass, or from a base that carries more than this joint: nothing to remove.
  const std::string massive = "<link name='hip'>" + kInertia +
                              "</link><joint name='free' type='floating'><parent link='hip'/><child link='thigh'/></joint>";
  CHECK_THROWS_WITH(loadModelFromString(leg(kKnee, massive), on("shin"), "massive.urdf"),
                    Contains("massive.urdf") && Contains("joint 'free' has type 'floating'") &&
                        Contains("make this joint revolute, prismatic or fixed"));
  const std::string shared = "<link name='world'/><link name='box'>" + kInertia +
                             "</link><joint name='free' type='floating'><parent link='world'/><child link='thigh'/></joint>"
                             "<joint name='glue' type='fixed'><parent link='world'/><child link='box'/></joint>";
  CHECK_THROWS_WITH(loadModelFromString(leg(kKnee, shared), on("shin"), "shared.urdf"), Contains("joint 'free'"));
}

TEST_CASE("Import: transmissions and a model without inputs are reported", "[import]") {
  const std::string tr = "<transmission name='t_knee'><type>SimpleTransmission</type><joint name='knee'/></transmission>"
                         "<transmission name='t_ghost'><joint name='elbow'/></transmission>";
  const Model actuated = loadModelFromString(leg(kKnee, tr), on("shin"), "tr.urdf");
  CHECK(actuated.nu() == 1);
  CHECK(anyContains(actuated.warnings, "transmission 't_knee' ignored: joint 'knee' is actuated by its <limit effort>"));
  CHECK(anyContains(actuated.warnings, "transmission 't_ghost' ignored: joint 'elbow' is not a joint of the model"));
  const std::string passive = "<axis xyz='0 1 0'/><limit lower='-1' upper='1' effort='0' velocity='1'/>";
  const Model unactuated = loadModelFromString(leg(passive, tr), on("shin"), "tr0.urdf");
  CHECK(unactuated.nu() == 0);
  CHECK(anyContains(unactuated.warnings, "joint 'knee' is not actuated (its <limit effort> is 0)"));
  CHECK(anyContains(unactuated.warnings, "no input: no joint has a <limit effort> > 0 and there is no <thruster>"));
}

TEST_CASE("Import: urdfdom's console output comes back as warnings, not on stderr", "[import]") {
  const std::string bad_visual = "<link name='cap'><visual><geometry><box size='1 1'/></geometry></visual></link>"
                                 "<joint name='fix' type='fixed'><parent link='shin'/><child link='cap'/></joint>";
  Model m;
  const std::string err = stderrOf([&] { m = loadModelFromString(leg(kKnee, bad_visual), on("shin"), "visual.urdf"); });
  CHECK(err.empty());
  CHECK(anyContains(m.warnings, "urdfdom: Parser found 2 elements but 3 expected"));
  CHECK(anyContains(m.warnings, "urdfdom: Could not parse visual element for Link [cap]"));
}

TEST_CASE("Import: joint ranges urdfdom would default", "[import]") {
  CHECK_THROWS_WITH(loadModelFromString(leg("<axis xyz='0 1 0'/><limit lower='-1' effort='1' velocity='1'/>"), on("shin"), "l.urdf"),
                    Contains("l.urdf") && Contains("joint 'knee' limit gives only lower") && Contains("give both"));
  CHECK_THROWS_WITH(loadModelFromString(leg("<axis xyz='0 1 0'/><limit upper='1' effort='1' velocity='1'/>"), on("shin"), "u.urdf"),
                    Contains("joint 'knee' limit gives only upper"));
  const Model none = loadModelFromString(leg("<axis xyz='0 1 0'/><limit effort='1' velocity='1'/>"), on("shin"), "n.urdf");
  CHECK(anyContains(none.warnings, "joint 'knee' (revolute) has no lower or upper limit, so its range is [0, 0]"));
}

TEST_CASE("Import: a planar model whose joints or thrusters leave the x-z plane is refused", "[import]") {
  const std::string roll = "<axis xyz='1 0 0'/><limit lower='-1' upper='1' effort='10' velocity='1'/>";
  CHECK_THROWS_WITH(loadModelFromString(leg(roll), on("shin"), "roll.urdf"),
                    Contains("roll.urdf") && Contains("joint 'knee' turns about (-1, -0, -0)") &&
                        Contains("StanceKind::Spatial"));
  // The same joint turned into the plane by its origin is planar, standing on the thigh: the axis
  // is in the shin's frame, which the origin turns by 90 degrees about z.
  CHECK_NOTHROW(loadModelFromString(leg("<origin rpy='0 0 1.5707963267948966'/>" + roll), on("thigh"), "turned.urdf"));
  CHECK_THROWS(loadModelFromString(leg(roll), on("thigh"), "unturned.urdf"));
  // Spatially it loads (the knee is the phase coordinate, unactuated).
  const std::string passive_roll = "<axis xyz='1 0 0'/><limit lower='-1' upper='1' effort='0' velocity='1'/>";
  CHECK_NOTHROW(loadModelFromString(leg(passive_roll), on("shin", StanceKind::Spatial, "knee"), "roll3d.urdf"));
  const std::string slide = "<axis xyz='0 1 0'/><limit lower='-1' upper='1' effort='10' velocity='1'/>";
  std::string prismatic = leg(slide);
  prismatic.replace(prismatic.find("type='revolute'"), 15, "type='prismatic'");
  CHECK_THROWS_WITH(loadModelFromString(prismatic, on("shin"), "slide.urdf"), Contains("joint 'knee' slides along"));
  const std::string jet = "<thruster name='jet' link='thigh' max_thrust='5'><axis xyz='0 1 0'/></thruster>";
  CHECK_THROWS_WITH(loadModelFromString(leg(kKnee, jet), on("shin"), "jet.urdf"),
                    Contains("thruster 'jet' pushes along") && Contains("out of a planar model's x-z plane"));
}

TEST_CASE("Import: an actuated phase joint is refused", "[import]") {
  CHECK_THROWS_WITH(loadModelFromString(leg(kKnee), on("shin", StanceKind::Spatial, "knee"), "phase.urdf"),
                    Contains("phase.urdf") && Contains("phase joint 'knee' is actuated") &&
                        Contains("set its effort to 0 or choose another phase_joint"));
}
