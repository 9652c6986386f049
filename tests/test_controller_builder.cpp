// The controller builder (control/controller_builder.hpp): the controller its options describe,
// the impact velocity ratio against the impact map's δ, names that do not fit, and a controller
// for a robot without a scenario that ticks.
#include <catch2/catch.hpp>

#include "primer/control/controller_builder.hpp"
#include "primer/hzd/impact_invariance.hpp"
#include "primer/model/robots.hpp"

using namespace primer;

TEST_CASE("The builder makes the controller its options name", "[builder]") {
  const Model m = fiveLinkBiped();
  const Gait g = loadGait(modelPath("five_link_gait.txt"), m);
  ControllerOptions o;
  o.mu = 0.55;
  o.torque_fraction = 0.8;
  o.max_coordinates = {{"left_knee", 0.9, ""}};
  o.wn = 30;
  const PrimedController c = buildController(m, g, o);
  const ConstraintStack& cs = c.governor.constraints;
  CHECK(cs.defaults().friction == 0.55);
  const ConstraintValues v = cs.defaults();
  CHECK(v.offset(cs.index("left_knee torque high")) == Approx(0.8 * 150));
  CHECK(v.offset(cs.index("torso_thruster thrust high")) == Approx(120));
  CHECK(v.offset(cs.index("left_knee <= max")) == Approx(0.9));
  // F_n ≥ 0.3 m g by default.
  bool normal = false;
  for (int i = 0; i < cs.size(); ++i)
    if (cs[i].name.find("normal") != std::string::npos) {
      normal = true;
      CHECK(std::abs(v.offset(i)) == Approx(0.3 * m.totalMass() * 9.81));
    }
  CHECK(normal);
  CHECK(c.gains.Kp(0, 0) == Approx(900));
  CHECK(c.gains.Kd(0, 0) == Approx(60));
  CHECK(c.window.thrusters == std::vector<int>{int(m.actuators.size())});
  CHECK_FALSE(c.window_enabled);  // off by default (docs/dart.md, "Ablation"); on when asked:
  ControllerOptions with_window;
  with_window.window = true;
  CHECK(buildController(m, g, with_window).window_enabled);
  CHECK(c.relief.thrusters.empty());
  // The parameter rule's horizon: 0.3 of the step time.
  CHECK(c.governor.params.horizon == Approx(0.3 * c.window.orbit.stepTime()));
  // θ̇⁺/θ̇⁻ from the orbit table (RK4 in θ) against δ of the impact map on the manifold.
  CHECK(c.governor.params.impact_velocity_ratio == Approx(manifoldImpact(m, g.vc, g.relabeling).delta).epsilon(1e-4));
  PrimedControllerData d(c);
  const Eigen::VectorXd x = stateOnManifold(m, g.vc, 0.5 * (g.vc.theta_plus + g.vc.theta_minus), g.dtheta_plus);
  CHECK(controlTick(c, d, x.head(m.nq), x.tail(m.nq), 1e-3) == Status::Ok);
}

TEST_CASE("The builder names the option that does not fit", "[builder]") {
  const Model m = fiveLinkBiped();
  const Gait g = loadGait(modelPath("five_link_gait.txt"), m);
  ControllerOptions o;
  o.window_thrusters = std::vector<std::string>{"jet"};
  CHECK_THROWS_WITH(buildController(m, g, o), Catch::Contains("window_thrusters: no thruster 'jet'") &&
                                                  Catch::Contains("torso_thruster"));
  o = {};
  o.relief_thrusters = {"jet"};
  CHECK_THROWS_WITH(buildController(m, g, o), Catch::Contains("relief_thrusters"));
  o = {};
  o.max_coordinates = {{"ankle", 1.0, ""}};
  CHECK_THROWS(buildController(m, g, o));
  o = {};
  o.wn = -1;
  CHECK_THROWS_WITH(buildController(m, g, o), Catch::Contains("wn"));
}

TEST_CASE("A robot without thrusters gets a controller without a window", "[builder]") {
  StanceOptions so;
  so.contact_link = "left_leg";
  so.contact_point = Eigen::Vector3d(0, 0, -1.0);
  const Model m = loadModel(modelPath("compass_biped.urdf"), so);
  Gait g;
  g.vc.outputs = {m.coordinate("hip")};
  g.vc.phase = Eigen::VectorXd::Zero(m.nq);
  g.vc.phase(m.qn) = 1;
  g.vc.theta_plus = -0.12;
  g.vc.theta_minus = 0.12;
  g.vc.bezier_coeffs = Eigen::RowVectorXd::LinSpaced(6, 0.24, -0.24);
  g.gains.Kp = Eigen::MatrixXd::Constant(1, 1, 400);
  g.gains.Kd = Eigen::MatrixXd::Constant(1, 1, 40);
  g.gains.control_inputs = {0};
  g.dtheta_plus = 1.0;
  g.relabeling = Relabeling::make(m, {}, {"hip"}, "right_leg", Eigen::Vector3d(0, 0, -1.0));
  const PrimedController c = buildController(m, g);
  CHECK_FALSE(c.window_enabled);
  CHECK(c.window.thrusters.empty());
  PrimedControllerData d(c);
  const Eigen::VectorXd x = stateOnManifold(m, g.vc, 0.0, 1.0);
  CHECK(controlTick(c, d, x.head(m.nq), x.tail(m.nq), 1e-3) == Status::Ok);
}

TEST_CASE("A custom constraint acts as the built-in one it equals", "[builder]") {
  // q_knee <= b written twice: as the built-in linear bound and as a user's function with its
  // gradient. b is below the gait's largest knee angle, so the primer must move σ.
  const Model m = fiveLinkBiped();
  const Gait g = loadGait(modelPath("five_link_gait.txt"), m);
  const int knee = m.coordinate("left_knee");
  double highest = -1e9;
  for (int k = 0; k <= 100; ++k) {
    const double th = g.vc.theta_plus + k / 100.0 * g.vc.phaseSpan();
    highest = std::max(highest, stateOnManifold(m, g.vc, th, g.dtheta_plus)(knee));
  }
  const double b = highest - 0.02;
  ControllerOptions builtin;
  builtin.max_coordinates = {{"left_knee", b, "knee"}};
  ControllerOptions custom;
  custom.custom_constraints = {{"knee", [knee, b](const Eigen::VectorXd& v, GradientRef grad) {
                                  grad.setZero();
                                  grad(knee) = -1;
                                  return b - v(knee);
                                }}};
  const PrimedController cb = buildController(m, g, builtin), cc = buildController(m, g, custom);
  REQUIRE(cc.governor.constraints.size() == cb.governor.constraints.size());
  CHECK(cc.governor.constraints[cc.governor.constraints.size() - 1].kind == Constraint::Kind::Custom);
  PrimedControllerData db(cb), dc(cc);
  const Eigen::VectorXd x = stateOnManifold(m, g.vc, g.vc.theta_plus + 0.1 * g.vc.phaseSpan(), g.dtheta_plus);
  for (int k = 0; k < 20; ++k) {
    REQUIRE(controlTick(cb, db, x.head(m.nq), x.tail(m.nq), 1e-3) == Status::Ok);
    REQUIRE(controlTick(cc, dc, x.head(m.nq), x.tail(m.nq), 1e-3) == Status::Ok);
  }
  CHECK(db.primer.sigma.norm() > 1e-3);
  CHECK((dc.primer.sigma - db.primer.sigma).norm() <= 1e-9 * db.primer.sigma.norm());
  CHECK((dc.u - db.u).norm() <= 1e-9 * db.u.norm());

  // A function that fails (NaN) is a fault: u and σ keep their last values.
  ControllerOptions failing;
  failing.custom_constraints = {{"broken", [](const Eigen::VectorXd&, GradientRef grad) {
                                   grad.setZero();
                                   return std::numeric_limits<double>::quiet_NaN();
                                 }}};
  const PrimedController cf = buildController(m, g, failing);
  PrimedControllerData df(cf);
  const Eigen::VectorXd u0 = df.u, s0 = df.primer.sigma;
  CHECK(controlTick(cf, df, x.head(m.nq), x.tail(m.nq), 1e-3) == Status::NonFiniteInput);
  CHECK(df.u == u0);
  CHECK(df.primer.sigma == s0);
  failing.custom_constraints = {{"empty", {}}};
  CHECK_THROWS_WITH(buildController(m, g, failing), Catch::Contains("custom_constraints"));
}
