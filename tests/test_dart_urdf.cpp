// The DART plant's URDF loading (dart/ground.hpp, loadUrdf): nothing a user passes aborts the
// process. Geometry DART asserts on, missing meshes, relative paths and files that are missing or
// not XML are ModelErrors naming the file and the element; DART reads the text of primer's XML
// pass, so a URDF written for another tool gives DART the same robot as its canonical form.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "primer/dart/biped_plant.hpp"
#include "primer/hzd/gait.hpp"
#include "primer/model/robots.hpp"

using namespace primer;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

/// This run's folder for its files, removed at exit.
const fs::path& scratchRoot() {
  static const struct Root {
    fs::path path = fs::temp_directory_path() / ("primer_test_dart_urdf_" + std::to_string(getpid()));
    ~Root() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  } root;
  return root.path;
}

/// A fresh folder for one test's files.
fs::path scratch(const std::string& name) {
  const fs::path d = scratchRoot() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
  return file;
}

const std::string kInertia =
    "<inertial><mass value='1'/><inertia ixx='0.1' ixy='0' ixz='0' iyy='0.1' iyz='0' izz='0.1'/></inertial>";

/// thigh -- knee --> shin; `shin_extra`: more elements of the shin link.
std::string leg(const std::string& shin_extra) {
  return "<robot name='r'><link name='thigh'>" + kInertia + "</link><link name='shin'>" + kInertia + shin_extra +
         "</link><joint name='knee' type='revolute'><parent link='thigh'/><child link='shin'/><axis xyz='0 1 0'/>"
         "<limit lower='-1' upper='1' effort='10' velocity='1'/></joint></robot>";
}

std::string geometry(const std::string& element, const std::string& shape) {
  return "<" + element + "><geometry>" + shape + "</geometry></" + element + ">";
}

// An ASCII STL tetrahedron, which DART's mesh reader (assimp) reads.
const char* kStl =
    "solid t\n"
    "facet normal 0 0 -1\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0\nvertex 0 0.1 0\nendloop\nendfacet\n"
    "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 0 0 0.1\nvertex 0.1 0 0\nendloop\nendfacet\n"
    "facet normal -1 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0.1 0\nvertex 0 0 0.1\nendloop\nendfacet\n"
    "facet normal 1 1 1\nouter loop\nvertex 0.1 0 0\nvertex 0 0 0.1\nvertex 0 0.1 0\nendloop\nendfacet\n"
    "endsolid t\n";

/// The current folder, restored when it goes out of scope.
struct InFolder {
  fs::path saved = fs::current_path();
  explicit InFolder(const fs::path& d) { fs::current_path(d); }
  ~InFolder() { fs::current_path(saved); }
};

/// DART's mass matrices of two skeletons agree at random positions (same DOF names and order).
void sameDart(::dart::dynamics::Skeleton& a, ::dart::dynamics::Skeleton& b) {
  REQUIRE(a.getNumDofs() == b.getNumDofs());
  for (std::size_t i = 0; i < a.getNumDofs(); ++i) CHECK(a.getDof(i)->getName() == b.getDof(i)->getName());
  CHECK(a.getMass() == Approx(b.getMass()).epsilon(1e-14));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q(a.getNumDofs());
    for (Eigen::Index i = 0; i < q.size(); ++i) q(i) = u(rng);
    a.setPositions(q);
    b.setPositions(q);
    CHECK((a.getMassMatrix() - b.getMassMatrix()).norm() < 1e-12);
  }
}

}  // namespace

TEST_CASE("loadUrdf: geometry DART would abort on is a ModelError naming the file, the link and the element", "[dart]") {
  const fs::path d = scratch("geometry");
  struct Case {
    std::string shape, element, message;
  };
  const std::vector<Case> cases = {
      {"<sphere radius='0'/>", "collision", "link 'shin' <collision> <sphere radius='0'>: DART needs a radius > 0"},
      {"<sphere radius='-0.1'/>", "visual", "link 'shin' <visual> <sphere radius='-0.1'>: DART needs a radius > 0"},
      {"<box size='0.1 -0.1 0.1'/>", "collision", "<box size='0.1 -0.1 0.1'>: DART needs three sizes > 0"},
      {"<box size='0.1 nan 0.1'/>", "visual", "<box size='0.1 nan 0.1'>: DART needs three sizes > 0 and finite"},
      {"<cylinder radius='0.05' length='0'/>", "collision", "<cylinder length='0'>: DART needs a radius and a length > 0"},
      {"<cylinder radius='inf' length='1'/>", "visual", "<cylinder radius='inf'>"},
      {"<mesh filename='foot.stl' scale='1 0 1'/>", "visual", "<mesh scale='1 0 1'>: DART needs three scale factors > 0"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    INFO(c.shape);
    const fs::path file = write(d / ("bad" + std::to_string(k) + ".urdf"), leg(geometry(c.element, c.shape)));
    REQUIRE_THROWS_AS(loadUrdf(file.string()), ModelError);
    CHECK_THROWS_WITH(loadUrdf(file.string()), Contains(file.string()) && Contains(c.message) &&
                                                   Contains("or remove the <" + c.element + ">"));
  }
  // A named element is named; the same shapes with positive sizes load.
  const fs::path named = write(d / "named.urdf", leg("<collision name='toe'><geometry><sphere radius='0'/></geometry></collision>"));
  CHECK_THROWS_WITH(loadUrdf(named.string()), Contains("link 'shin' <collision name='toe'> <sphere radius='0'>"));
  const fs::path good = write(d / "good.urdf", leg(geometry("collision", "<sphere radius='0.02'/>") +
                                                   geometry("visual", "<box size='0.1 0.1 0.4'/>") +
                                                   geometry("visual", "<cylinder radius='0.05' length='0.4'/>")));
  CHECK(loadUrdf(good.string())->getNumDofs() == 7);  // DART's free root joint and the knee
}

TEST_CASE("loadUrdf: a mesh file that does not exist is named, resolved as DART resolves it", "[dart]") {
  const fs::path d = scratch("meshes");
  write(d / "robot" / "meshes" / "shin.stl", kStl);
  // Relative to the URDF's folder, absolute, and package:// from a folder above the URDF (ROS layout).
  const std::vector<std::pair<fs::path, std::string>> ok = {
      {d / "robot" / "relative.urdf", "meshes/shin.stl"},
      {d / "robot" / "urdf" / "absolute.urdf", (d / "robot" / "meshes" / "shin.stl").string()},
      {d / "robot" / "urdf" / "package.urdf", "package://robot/meshes/shin.stl"}};
  for (const auto& [file, name] : ok) {
    INFO(name);
    write(file, leg(geometry("visual", "<mesh filename='" + name + "'/>")));
    const auto skel = loadUrdf(file.string());
    REQUIRE(skel);
    CHECK(skel->getBodyNode("shin")->getNumShapeNodes() == 1);
  }
  const fs::path missing = write(d / "robot" / "missing.urdf", leg(geometry("collision", "<mesh filename='meshes/foot.stl'/>")));
  CHECK_THROWS_WITH(loadUrdf(missing.string()),
                    Contains(missing.string()) && Contains("link 'shin' <collision> <mesh filename='meshes/foot.stl'>") &&
                        Contains("the mesh file " + (d / "robot" / "meshes" / "foot.stl").string() + " does not exist"));
  const fs::path pkg = write(d / "robot" / "urdf" / "pkg.urdf", leg(geometry("visual", "<mesh filename='package://elsewhere/m.stl'/>")));
  CHECK_THROWS_WITH(loadUrdf(pkg.string()), Contains("<mesh filename='package://elsewhere/m.stl'>") &&
                                                Contains("no package 'elsewhere' found") && Contains("ROS_PACKAGE_PATH"));
  const fs::path pkg_missing =
      write(d / "robot" / "urdf" / "pkg2.urdf", leg(geometry("visual", "<mesh filename='package://robot/meshes/none.stl'/>")));
  CHECK_THROWS_WITH(loadUrdf(pkg_missing.string()),
                    Contains("the mesh file " + (d / "robot" / "meshes" / "none.stl").string() + " does not exist"));
  const fs::path http = write(d / "robot" / "http.urdf", leg(geometry("visual", "<mesh filename='http://example.org/m.stl'/>")));
  CHECK_THROWS_WITH(loadUrdf(http.string()), Contains("not http://"));
}

TEST_CASE("loadUrdf: a relative path is read from the current folder, a missing, unreadable or non-XML file is named",
          "[dart]") {
  const fs::path d = scratch("files");
  write(d / "leg.urdf", leg(""));
  {
    const InFolder here(d);
    const auto relative = loadUrdf("leg.urdf");  // DART itself cannot open a relative path
    REQUIRE(relative);
    const auto absolute = loadUrdf((d / "leg.urdf").string());
    sameDart(*relative, *absolute);
    CHECK_THROWS_WITH(loadUrdf("none.urdf"), Contains((d / "none.urdf").string()) && Contains("no such file"));
  }
  CHECK_THROWS_WITH(loadUrdf(d.string()), Contains("is a folder, not a URDF file"));
  const fs::path text = write(d / "notes.urdf", "these are not XML < notes\n");
  CHECK_THROWS_WITH(loadUrdf(text.string()), Contains(text.string()) && Contains("malformed XML"));
  const fs::path other = write(d / "other.urdf", "<sdf version='1.6'/>");
  CHECK_THROWS_WITH(loadUrdf(other.string()), Contains("root element is not <robot>"));
  const fs::path unreadable = write(d / "locked.urdf", leg(""));
  fs::permissions(unreadable, fs::perms::none);
  if (geteuid() != 0)  // root reads it anyway
    CHECK_THROWS_WITH(loadUrdf(unreadable.string()), Contains("cannot be read"));
  fs::permissions(unreadable, fs::perms::owner_all);
  // What primer's own checks refuse is refused before DART sees it.
  const fs::path heavy = write(d / "negative.urdf", "<robot name='r'><link name='a'><inertial><mass value='-1'/></inertial></link></robot>");
  CHECK_THROWS_WITH(loadUrdf(heavy.string()), Contains("link 'a': negative mass"));
}

TEST_CASE("loadUrdf: DART reads the URDF as primer does (undeclared world, inf limits, rounded right angles)", "[dart]") {
  const fs::path d = scratch("import");
  // The same leg twice: the canonical way, and as other tools write it.
  const std::string shin =
      "<inertial><origin xyz='0.05 0 -0.2'/><mass value='2'/><inertia ixx='0.2' ixy='0' ixz='0' iyy='0.15' iyz='0' "
      "izz='0.1'/></inertial>";
  const std::string canonical =
      "<robot name='r'><link name='thigh'>" + kInertia + "</link><link name='shin'>" + shin +
      "</link><joint name='knee' type='revolute'><parent link='thigh'/><child link='shin'/>"
      "<origin xyz='0 0 -0.4' rpy='3.141592653589793 0 0'/><axis xyz='0 1 0'/>"
      "<limit lower='-1' upper='1e308' effort='10' velocity='1e308'/></joint></robot>";
  const std::string imported =
      "<robot name='r'><link name='thigh'>" + kInertia + "</link><link name='shin'>" + shin +
      "</link><joint name='base' type='floating'><parent link='world'/><child link='thigh'/></joint>"
      "<joint name='knee' type='revolute'><parent link='thigh'/><child link='shin'/>"
      "<origin xyz='0 0 -0.4' rpy='3.1416 0 0'/><axis xyz='0 1 0'/>"
      "<limit lower='-1' upper='inf' effort='10' velocity='Infinity'/></joint></robot>";
  const auto a = loadUrdf(write(d / "canonical.urdf", canonical).string());
  const auto b = loadUrdf(write(d / "imported.urdf", imported).string());
  sameDart(*a, *b);
}

TEST_CASE("loadUrdf: the DART plant refuses a hostile copy of the five-link biped with a ModelError", "[dart]") {
  const fs::path d = scratch("plant");
  std::ifstream in(modelPath("five_link_biped.urdf"));
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = xml.find("</link>");
  REQUIRE(at != std::string::npos);
  xml.insert(at, geometry("collision", "<sphere radius='0'/>"));
  const fs::path file = write(d / "five_link_bad.urdf", xml);
  const Model m = fiveLinkBiped();
  const Gait g = loadGait(modelPath("five_link_gait.txt"), m);
  CHECK_THROWS_WITH(DartBipedPlant(m, file.string(), g.relabeling), Contains(file.string()) && Contains("<sphere radius='0'>"));
}

TEST_CASE("loadUrdf: the shipped models give the skeleton DART's own loader gives", "[dart]") {
  for (const char* file : {"five_link_biped.urdf", "three_link_biped.urdf", "vlip_thrusters.urdf", "compass_biped.urdf"}) {
    INFO(file);
    ::dart::utils::DartLoader::Options options;
    options.mDefaultInertia = ::dart::dynamics::Inertia(0, Eigen::Vector3d::Zero(), 1e-12 * Eigen::Matrix3d::Identity());
    const auto own = ::dart::utils::DartLoader(options).parseSkeleton(fs::absolute(modelPath(file)).string());
    REQUIRE(own);
    sameDart(*loadUrdf(modelPath(file)), *own);
  }
}
