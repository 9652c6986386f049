// Tabulated zero dynamics (hzd/zero_dynamics_table.hpp) against the exact restriction dynamics
// (restrictionDynamics) and the tabulated primer prediction against the exact one: the affine
// decomposition is exact, the interpolation error falls as h⁴ and the σ-linearisation error as
// δσ², the governor's predicted minima and sensitivities agree, faults and points outside the
// table fall back to the exact path (which reports them), and a changed gait is not served stale.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "controller_setups.hpp"
#include "hzd_fixtures.hpp"
#include "random_states.hpp"

using namespace primer;

namespace {

const std::vector<std::string> kModels = {"vlip", "three_link", "five_link"};

/// Largest |a − b| relative to the scale of each component (its largest |value| over `ref`).
double relativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& ref) {
  double e = 0;
  for (Eigen::Index r = 0; r < ref.rows(); ++r) {
    const double scale = ref.row(r).cwiseAbs().maxCoeff() + 1e-9;
    e = std::max(e, (a.row(r) - ref.row(r)).cwiseAbs().maxCoeff() / scale);
  }
  return e;
}

/// The controller's table nodes: `nodes` uniform in time along the target orbit.
std::vector<double> phases(const primer_bench::Setup& s, int nodes) {
  return s.c().window.orbit.tablePhases(nodes);
}

/// Interpolated (table) and exact coefficients at `count` phases spread over the step, at σ.
void sampleTable(const primer_bench::Setup& s, int nodes, double tol, const Eigen::VectorXd& sigma_nodes,
                 const Eigen::VectorXd& sigma, Eigen::MatrixXd& table, Eigen::MatrixXd& exact, int count = 37) {
  const PrimedController& c = s.c();
  ZeroDynamicsTable t(s.m(), c.vc.size(), phases(s, nodes), tol);
  ZeroDynamicsTable ref(s.m(), c.vc.size(), phases(s, nodes), tol);
  table.resize(t.size(), count);
  exact.resize(t.size(), count);
  REQUIRE(ref.begin(s.m(), c.vc, c.gains, sigma));
  for (int k = 0; k < count; ++k) {
    const double sp = 0.013 + 0.97 * k / (count - 1);  // off the nodes
    const double th = c.vc.theta_plus + sp * c.vc.phaseSpan();
    // Nodes at sigma_nodes, then a query at sigma (within the tolerance: no recomputation).
    REQUIRE(t.begin(s.m(), c.vc, c.gains, sigma_nodes));
    REQUIRE(t.interpolate(th, t.size()));
    REQUIRE(t.begin(s.m(), c.vc, c.gains, sigma));
    REQUIRE(t.interpolate(th, t.size()));
    table.col(k) = t.coefficients();
    REQUIRE(ref.evaluate(s.m(), c.vc, c.gains, th, sigma, exact.col(k)) == Status::Ok);
  }
}

}  // namespace

TEST_CASE("Zero-dynamics table: its coefficients reproduce restrictionDynamics exactly", "[table]") {
  std::mt19937 rng(7);
  for (const std::string& name : kModels) {
    INFO(name);
    const primer_bench::Setup s = primer_bench::makeSetup(name, 16);
    const PrimedController& c = s.c();
    const Model& m = s.m();
    ZeroDynamicsTable t(m, c.vc.size(), ZeroDynamicsTable::uniformPhases(20), 0.02);
    HzdData ws(m, c.vc.size());
    ws.zd.q.setZero();
    Eigen::VectorXd w(t.size()), u(m.nu()), F(m.nc());
    std::uniform_real_distribution<double> U(-1, 1);
    for (const auto& st : s.states) {
      REQUIRE(t.begin(m, c.vc, c.gains, st.sigma));
      const double th = c.vc.phase.dot(st.q), thd = c.vc.phase.dot(st.dq);
      Eigen::VectorXd u_free = Eigen::VectorXd::Zero(m.nu());
      for (int k = 0; k < m.nu(); ++k) u_free(k) = 30.0 * U(rng);  // control entries are ignored
      ManifoldPoint p;
      REQUIRE(restrictionDynamics(m, c.vc, c.gains, ws, th, thd, st.sigma, u_free, p) == Status::Ok);
      REQUIRE(t.evaluate(m, c.vc, c.gains, th, st.sigma, w) == Status::Ok);
      double alpha = 0;
      const double ddth = t.ddtheta(w, thd, u_free, alpha);
      CHECK(alpha == Approx(p.alpha).epsilon(1e-12));
      CHECK(ddth == Approx(p.ddtheta).epsilon(1e-10).margin(1e-10));
      t.inputsAndForces(w, c.gains, p.ddtheta, thd, u_free, u, F);
      const double su = 1.0 + ws.u.cwiseAbs().maxCoeff(), sf = 1.0 + ws.zd.F.cwiseAbs().maxCoeff();
      CHECK((u - ws.u).cwiseAbs().maxCoeff() / su < 1e-10);
      CHECK((F - ws.zd.F).cwiseAbs().maxCoeff() / sf < 1e-10);
    }
  }
}

TEST_CASE("Zero-dynamics table: interpolation error falls as h^4, linearisation error as dsigma^2", "[table]") {
  for (const std::string& name : kModels) {
    INFO(name);
    const primer_bench::Setup s = primer_bench::makeSetup(name, 2);
    const int n = s.c().vc.size();
    Eigen::VectorXd sig = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) sig(i) = 0.02 * std::cos(1.0 + i);
    Eigen::MatrixXd tab, ex;
    // Interpolation alone: nodes at the query's σ.
    double prev = 0;
    for (int nodes : {10, 20, 40}) {
      sampleTable(s, nodes, 1.0, sig, sig, tab, ex);
      const double e = relativeError(tab, ex);
      INFO(nodes << " nodes per step: error " << e);
      if (nodes == 40) CHECK(e < 1e-3);   // the scenarios' grid
      if (prev > 0) CHECK(e < prev / 8);  // fourth order: 16× per halving, allow 8×
      prev = e;
    }
    // Linearisation in σ on a fine grid (interpolation error negligible): nodes at σ̄, query at
    // σ̄ + δ d for δ and 2δ. The error of each coefficient grows as δ² (median over the
    // coefficients; a few that vanish at σ̄ by symmetry grow relative to themselves as δ).
    Eigen::VectorXd d(n);
    for (int i = 0; i < n; ++i) d(i) = std::sin(2.0 + 3 * i);
    d /= d.cwiseAbs().maxCoeff();
    Eigen::MatrixXd tab2, ex2;
    sampleTable(s, 160, 1.0, sig, sig + 0.01 * d, tab, ex);
    sampleTable(s, 160, 1.0, sig, sig + 0.02 * d, tab2, ex2);
    std::vector<double> ratios;
    double e1 = 0;
    for (Eigen::Index r = 0; r < tab.rows(); ++r) {
      const double scale = ex.row(r).cwiseAbs().maxCoeff() + 1e-9;
      const double a = (tab.row(r) - ex.row(r)).cwiseAbs().maxCoeff() / scale;
      const double b = (tab2.row(r) - ex2.row(r)).cwiseAbs().maxCoeff() / scale;
      e1 = std::max(e1, a);
      if (a > 1e-9) ratios.push_back(b / a);
    }
    REQUIRE(!ratios.empty());
    std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
    const double median = ratios[ratios.size() / 2];
    INFO("dsigma 0.01: largest error " << e1 << ", median error ratio for 2x dsigma " << median);
    CHECK(median > 3.0);
    CHECK(median < 5.0);
    CHECK(e1 < 5e-3);
  }
}

TEST_CASE("Zero-dynamics table: on a post-impact transition's manifold the interpolation error falls as h^4 too",
          "[table]") {
  // The transition's table holds r(s) + c(s) + σ with the cubic c continued past both ends of
  // [begin, end], so its nodes on either side of begin interpolate a polynomial reference: over
  // the transition, queries from begin on converge as on Γ_σ.
  for (const std::string& name : kModels) {
    INFO(name);
    const primer_bench::Setup s = primer_bench::makeSetup(name, 2);
    const PrimedController& c = s.c();
    const Model& m = s.m();
    const int n = c.vc.size();
    Eigen::VectorXd sig = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) sig(i) = 0.02 * std::cos(1.0 + i);
    OutputTransition tr;  // c(0) = e, c'(0) = ė, c = c' = 0 at L (beginTransition's cubic)
    tr.coeffs.resize(n, 4);
    const double L = 0.3;
    for (int i = 0; i < n; ++i) {
      const double e = 0.02 * std::cos(2.0 + i), de = 0.2 * std::sin(3.0 + i);
      tr.coeffs.row(i) << e, de, (-3 * e - 2 * de * L) / (L * L), (2 * e + de * L) / (L * L * L);
    }
    tr.begin = 0.047;  // between nodes
    tr.end = tr.begin + L;
    // The scenarios' grid (at least 4 nodes per Bezier degree), a half and a quarter of it.
    const int grid = std::max(40, 4 * int(c.vc.bezier_coeffs.cols() - 1));
    double prev = 0;
    for (int nodes : {grid / 4, grid / 2, grid}) {
      ZeroDynamicsTable t(m, n, phases(s, nodes), 1.0), ref(m, n, phases(s, nodes), 1.0);
      REQUIRE(t.begin(m, c.vc, c.gains, sig, &tr));
      REQUIRE(ref.begin(m, c.vc, c.gains, sig, &tr));
      const int count = 31;
      Eigen::MatrixXd tab(t.size(), count), ex(t.size(), count);
      for (int k = 0; k < count; ++k) {
        const double th = c.vc.theta_plus + (tr.begin + (L - 1e-3) * k / (count - 1)) * c.vc.phaseSpan();
        REQUIRE(t.interpolate(th, t.size()));
        tab.col(k) = t.coefficients();
        REQUIRE(ref.evaluate(m, c.vc, c.gains, th, sig, ex.col(k)) == Status::Ok);
      }
      const double e = relativeError(tab, ex);
      INFO(nodes << " nodes per step: error " << e);
      if (nodes == grid) CHECK(e < 1e-3);
      if (prev > 0) CHECK(e < prev / 8);  // fourth order, as on Γ_σ
      prev = e;
    }
  }
}

namespace {

/// The tabulated and the finely integrated governor's tick against the exact one on the benchmark
/// states of a model: the largest differences of the predicted minima and sensitivities.
struct TickAgreement {
  int ticks = 0, tabulated = 0, transition_points = 0;
  double table_c = 0, table_g = 0, euler_c = 0, euler_g = 0;
};

/// With `transition`, each tick follows a touchdown: the state is moved off the manifold by an
/// output error and rate and a 0.2 post-impact transition begun from it, so the prediction runs
/// on r(s) + c(s) + σ until the transition ends (or the step does).
TickAgreement tickAgreement(const std::string& name, bool transition) {
  primer_bench::Setup s = primer_bench::makeSetup(name, 32);
  PrimedController exact = s.c(), tab = s.c(), fine = s.c();
  // At least 4 nodes per Bezier degree (the interpolated inputs depend on r''), as the scenarios.
  tab.governor.params.table_nodes = std::max(40, 4 * int(tab.vc.bezier_coeffs.cols() - 1));
  fine.governor.params.horizon_points = 37;  // a quarter of the time step
  PrimedControllerData de(exact), dt(tab), df(fine);
  const VirtualConstraints& vc = exact.vc;
  TickAgreement a;
  for (std::size_t k = 0; k < s.states.size(); ++k) {
    const auto& st = primer_bench::prepare(s, exact, de, k);
    primer_bench::prepare(s, tab, dt, k);
    primer_bench::prepare(s, fine, df, k);
    Eigen::VectorXd q = st.q, dq = st.dq;
    if (transition) {
      for (int i = 0; i < vc.size(); ++i) {
        q(vc.outputs[std::size_t(i)]) += 0.01 * std::cos(1.0 + 2 * i + double(k));
        dq(vc.outputs[std::size_t(i)]) += 0.1 * std::sin(2.0 + 3 * i + double(k));
      }
      for (PrimedControllerData* d : {&de, &dt, &df}) beginTransition(vc, d->ctrl, q, dq, d->primer.sigma, 0.2);
    }
    for (TabulatedPoint& p : dt.primer.path) p.transition = false;
    const Status e = controlTick(exact, de, q, dq, s.control_dt);
    REQUIRE(controlTick(tab, dt, q, dq, s.control_dt) == e);
    const Status f = controlTick(fine, df, q, dq, s.control_dt);  // may decide otherwise
    if (e != Status::Ok && e != Status::Infeasible) continue;
    REQUIRE((f == Status::Ok || f == Status::Infeasible));
    ++a.ticks;
    a.tabulated += dt.primer.report.tabulated;
    for (int p = 0; p < tab.governor.params.horizon_points; ++p) a.transition_points += dt.primer.path[std::size_t(p)].transition;
    CHECK_FALSE(de.primer.report.tabulated);
    CHECK(dt.primer.sigma.allFinite());
    // Scales: the constraint values in their own units, the sensitivities per output.
    const double cs = de.primer.cmin.cwiseAbs().maxCoeff() + 1.0, gs = de.primer.dcds.cwiseAbs().maxCoeff() + 1.0;
    a.table_c = std::max(a.table_c, (dt.primer.cmin - de.primer.cmin).cwiseAbs().maxCoeff() / cs);
    a.euler_c = std::max(a.euler_c, (df.primer.cmin - de.primer.cmin).cwiseAbs().maxCoeff() / cs);
    a.table_g = std::max(a.table_g, (dt.primer.dcds - de.primer.dcds).cwiseAbs().maxCoeff() / gs);
    a.euler_g = std::max(a.euler_g, (df.primer.dcds - de.primer.dcds).cwiseAbs().maxCoeff() / gs);
  }
  INFO("minima: table " << a.table_c << ", Euler " << a.euler_c << "; sensitivities: table " << a.table_g
                        << ", Euler " << a.euler_g);
  CHECK(a.ticks == int(s.states.size()));
  CHECK(a.tabulated == a.ticks);
  CHECK(a.table_c < 0.2 * a.euler_c);
  CHECK(a.table_g < a.euler_g);
  return a;
}

}  // namespace

TEST_CASE("Tabulated primer: the table moves the prediction less than refining its time step does",
          "[table][primer]") {
  // The exact prediction is itself a semi-implicit Euler integration of eq 10 (eq:rest-dyn) with horizon_points
  // points; its discretisation error (against 37 points over the same horizon) is the yardstick
  // for the table's error (against the exact prediction), on the benchmark states: σ jumping
  // between 0 and a deformation, tracking errors, good and low-friction ground.
  for (const std::string& name : kModels) {
    INFO(name);
    CHECK(tickAgreement(name, false).transition_points == 0);
  }
}

TEST_CASE("Tabulated primer: during a post-impact transition its own table predicts as closely",
          "[table][primer]") {
  // The same yardstick after a touchdown off the manifold: the controller tracks r(s) + c(s) + σ,
  // the exact prediction runs on that manifold, the tabulated one on the transition's table
  // (nodes on the cubic continued) until the transition ends and on Γ_σ's after it.
  for (const std::string& name : kModels) {
    INFO(name);
    const TickAgreement a = tickAgreement(name, true);
    CHECK(a.transition_points > a.ticks);  // most ticks' predictions start on the transition
  }
}

TEST_CASE("Tabulated primer: the tangent-linear sensitivities are the derivatives of the tabulated prediction",
          "[table][primer]") {
  // Central differences of the whole tabulated prediction's minima (rows kmin) in σ, on a table
  // whose nodes stay put (tolerances far above the step), against tabulatedSensitivities.
  for (const std::string& name : kModels) {
    INFO(name);
    primer_bench::Setup s = primer_bench::makeSetup(name, 32);
    PrimedController c = s.c();
    c.governor.params.table_nodes = 40;
    c.governor.params.table_tolerance = 1.0;
    c.governor.params.output_transient = false;  // the steady-state prediction's tangents (its transient: test_limits)
    // The benchmark constraints are on u and F; one on the velocities covers ∂q̇ as well.
    const ConstraintLayout& L = c.governor.constraints.layout();
    c.governor.constraints.linear("velocity", {{L.dq(c.vc.outputs[0]), 1.0}, {L.dq(c.model->qn), 1.0}}, 100.0);
    PrimedControllerData d(c);
    const Model& m = *c.model;
    const int n = c.vc.size(), nC = c.governor.constraints.size();
    const double eps = 1e-6;
    double worst = 0;
    int checked = 0;
    for (std::size_t k = 0; k < s.states.size(); ++k) {
      const auto& st = primer_bench::prepare(s, c, d, k);
      PrimerData& pd = d.primer;
      REQUIRE(ioLinearizingControl(m, c.vc, c.gains, d.ctrl, st.q, st.dq,
                                   c.governor.deformation.omega_of_sigma * pd.sigma, d.u_free) == Status::Ok);
      REQUIRE(pd.table.begin(m, c.vc, c.gains, pd.sigma));
      if (predictMinima(m, c.vc, c.gains, c.governor, pd, d.ctrl, d.u_free, true, true, n) != 0) continue;
      const Eigen::MatrixXd tangent = pd.dcds;
      const Eigen::VectorXd sigma = pd.sigma;
      const std::vector<int> kmin = pd.kmin;
      Eigen::MatrixXd fd(nC, n), Cp = pd.C0, Cm = pd.C0;
      for (int j = 0; j < n; ++j) {
        Eigen::VectorXd sp = sigma, sm = sigma;
        sp(j) += eps;
        sm(j) -= eps;
        REQUIRE(pd.table.begin(m, c.vc, c.gains, sp));
        REQUIRE(detail::predictTabulated(m, c.vc, c.gains, c.governor, pd, d.ctrl.outputs.theta, d.ctrl.outputs.dtheta,
                                         sp, d.u_free, Cp) > 0);
        REQUIRE(pd.table.begin(m, c.vc, c.gains, sm));
        REQUIRE(detail::predictTabulated(m, c.vc, c.gains, c.governor, pd, d.ctrl.outputs.theta, d.ctrl.outputs.dtheta,
                                         sm, d.u_free, Cm) > 0);
        for (int i = 0; i < nC; ++i) fd(i, j) = (Cp(kmin[std::size_t(i)], i) - Cm(kmin[std::size_t(i)], i)) / (2 * eps);
      }
      for (int i = 0; i < nC; ++i) {
        const double scale = fd.row(i).cwiseAbs().maxCoeff() + tangent.row(i).cwiseAbs().maxCoeff() + 1e-3;
        worst = std::max(worst, (tangent.row(i) - fd.row(i)).cwiseAbs().maxCoeff() / scale);
      }
      ++checked;
    }
    INFO("states checked " << checked << ", largest relative difference " << worst);
    CHECK(checked >= int(s.states.size()) / 2);
    CHECK(worst < 1e-6);
  }
}

TEST_CASE("Zero-dynamics table: per-node tolerances keep the sigma-linearisation error near the accuracy",
          "[table]") {
  // σ walks away from where the nodes were made in steps smaller than any tolerance, as a
  // governor moves it; every node recomputes when σ passes its own tolerance and learns its
  // curvature. After the first recomputations the error stays near `accuracy` on every model,
  // including the VLIP, whose coefficients are strongly curved in σ near the ends of a step.
  const double accuracy = 1e-3;
  for (const std::string& name : kModels) {
    INFO(name);
    const primer_bench::Setup s = primer_bench::makeSetup(name, 2);
    const PrimedController& c = s.c();
    const int n = c.vc.size();
    // A fine grid: the interpolation error is negligible, what remains is the linearisation.
    ZeroDynamicsTable t(s.m(), n, phases(s, 160), 0.05, accuracy), ref(s.m(), n, phases(s, 160), 0.05, accuracy);
    Eigen::VectorXd d(n), sigma = Eigen::VectorXd::Zero(n), w(t.size());
    for (int i = 0; i < n; ++i) d(i) = std::sin(2.0 + 3 * i);
    d /= d.cwiseAbs().maxCoeff();
    const int count = 23;
    Eigen::MatrixXd tab(t.size(), count), ex(t.size(), count);
    double late = 0;
    long evaluations_before = 0;
    for (int step = 0; step <= 100; ++step) {
      sigma = 0.001 * step * d;  // 0.1 in total, twice the widest tolerance
      REQUIRE(t.begin(s.m(), c.vc, c.gains, sigma));
      REQUIRE(ref.begin(s.m(), c.vc, c.gains, sigma));
      for (int k = 0; k < count; ++k) {
        const double th = c.vc.theta_plus + (0.011 + 0.97 * k / (count - 1)) * c.vc.phaseSpan();
        REQUIRE(t.interpolate(th, t.size()));
        tab.col(k) = t.coefficients();
        REQUIRE(ref.evaluate(s.m(), c.vc, c.gains, th, sigma, ex.col(k)) == Status::Ok);
      }
      if (step == 0) evaluations_before = t.nodeEvaluations();
      if (step >= 50) late = std::max(late, relativeError(tab, ex));
    }
    INFO("largest error over the second half of the walk: " << late);
    CHECK(late < 5 * accuracy);
    CHECK(t.nodeEvaluations() > evaluations_before);  // nodes were recomputed on the way
    double tmin = 1, tmax = 0;
    for (int k = 0; k < int(t.phases().size()); ++k) {
      tmin = std::min(tmin, t.tolerance(k));
      tmax = std::max(tmax, t.tolerance(k));
    }
    CHECK(tmin >= 0.05 / 64);
    CHECK(tmax <= 0.05);
  }
}

TEST_CASE("Tabulated primer: a node is not recomputed while sigma stays within its tolerance", "[table][primer]") {
  primer_bench::Setup s = primer_bench::makeSetup("five_link", 2);
  PrimedController c = s.c();
  c.governor.params.table_nodes = 40;
  PrimedControllerData d(c);
  const auto& st = primer_bench::prepare(s, c, d, 0);
  const Eigen::VectorXd sigma0 = d.primer.sigma;
  const auto tickAt = [&](const Eigen::VectorXd& sigma) {
    d.primer.sigma = sigma;
    REQUIRE(ioLinearizingControl(*c.model, c.vc, c.gains, d.ctrl, st.q, st.dq, Eigen::VectorXd::Zero(c.vc.size()),
                                 d.u_free) == Status::Ok);
    const Status r = primerUpdate(*c.model, c.vc, c.gains, c.governor, d.primer, d.ctrl, d.u_free, 1e-3);
    REQUIRE((r == Status::Ok || r == Status::Infeasible));
    REQUIRE(d.primer.report.tabulated);
    return d.primer.table.nodeEvaluations();
  };
  const long first = tickAt(sigma0);
  CHECK(first > 0);
  CHECK(first % (1 + c.vc.size()) == 0);  // a node is 1 + n_out evaluations
  CHECK(tickAt(sigma0) == first);         // same σ: nothing new
  double tmin = 1;
  for (int k = 0; k < int(d.primer.table.phases().size()); ++k) tmin = std::min(tmin, d.primer.table.tolerance(k));
  Eigen::VectorXd near = sigma0;
  near(0) += 0.5 * tmin;
  CHECK(tickAt(near) == first);  // within every node's tolerance
  near(0) += c.governor.params.table_tolerance;
  CHECK(tickAt(near) > first);  // past the widest: recomputed
}

TEST_CASE("Tabulated primer: outside the table and at faults the exact path answers", "[table][primer][faults]") {
  SECTION("a phase outside the table") {
    primer_bench::Setup s = primer_bench::makeSetup("three_link", 2);
    PrimedController exact = s.c(), tab = s.c();
    tab.governor.params.table_nodes = 40;
    PrimedControllerData de(exact), dt(tab);
    primer_bench::prepare(s, exact, de, 0);
    primer_bench::prepare(s, tab, dt, 0);
    // s = 1.4: beyond the table's s ≤ 1.25.
    const Eigen::VectorXd x = primer_bench::manifoldPoint(s.m(), exact.vc, exact.vc.theta_plus + 1.4 * exact.vc.phaseSpan(),
                                                          s.dtheta_plus, de.primer.sigma);
    const int nq = s.m().nq;
    const Status a = controlTick(exact, de, x.head(nq), x.tail(nq), 1e-3);
    const Status b = controlTick(tab, dt, x.head(nq), x.tail(nq), 1e-3);
    CHECK(a == b);
    CHECK_FALSE(dt.primer.report.tabulated);
    CHECK(dt.primer.cmin == de.primer.cmin);  // the same exact computation
    CHECK(dt.primer.sigma == de.primer.sigma);
  }
  SECTION("a vanishing alpha is reported where it happens, as without the table") {
    const Model m = threeLinkBiped();
    const Gait gait = loadGait(modelPath("three_link_gait.txt"), m);
    const ControllerGains& g = gait.gains;
    const test::ScaledPhase sp = test::scaledPhase(m, gait.vc, g, 0.3);
    ConstraintStack cs(m);
    cs.minNormalForce(0.0).frictionCone(1.0);
    PrimerParams pt;
    pt.table_nodes = 40;
    const PrimerGovernor exact(cs, g), tab(cs, g, pt);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(2), uf = Eigen::VectorXd::Zero(m.nu());
    for (double side : {-1.0, 1.0}) {
      const double th = sp.theta0 + side * 0.01 * std::abs(sp.vc.phaseSpan());
      HzdData ctrl(m, 2);
      ctrl.zd.q.setZero();
      manifoldState(m, sp.vc, ctrl, th, -side * 0.5, zero);
      const Eigen::VectorXd q = ctrl.zd.q, dq = ctrl.zd.dq;
      evaluateOutputs(sp.vc, ctrl, q, dq);
      PrimerData pe(m, sp.vc, exact), ptab(m, sp.vc, tab);
      const Status a = primerUpdate(m, sp.vc, g, exact, pe, ctrl, uf, 1e-3);
      const Status b = primerUpdate(m, sp.vc, g, tab, ptab, ctrl, uf, 1e-3);
      INFO("side " << side);
      CHECK(a == Status::LostTransversality);
      CHECK(b == a);
      CHECK_FALSE(ptab.report.tabulated);
      CHECK(ptab.report.phase_at_fault == pe.report.phase_at_fault);
    }
  }
}

TEST_CASE("Tabulated primer: a gait changed in place is not served from the old table", "[table][primer]") {
  primer_bench::Setup s = primer_bench::makeSetup("five_link", 4);
  PrimedController exact = s.c(), tab = s.c();
  tab.governor.params.table_nodes = 40;
  PrimedControllerData de(exact), dt(tab);
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {  // the same VirtualConstraints object, one coefficient changed
      exact.vc.bezier_coeffs(1, 2) += 0.05;
      tab.vc.bezier_coeffs(1, 2) += 0.05;
    }
    const auto& st = primer_bench::prepare(s, exact, de, 1);
    primer_bench::prepare(s, tab, dt, 1);
    REQUIRE(controlTick(exact, de, st.q, st.dq, 1e-3) == controlTick(tab, dt, st.q, st.dq, 1e-3));
    REQUIRE(dt.primer.report.tabulated);
    INFO("pass " << pass);
    CHECK((dt.primer.cmin - de.primer.cmin).cwiseAbs().maxCoeff() < 1e-4 * (1 + de.primer.cmin.cwiseAbs().maxCoeff()));
  }
}
