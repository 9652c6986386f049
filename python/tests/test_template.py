"""The Harpy-class biped through the VLIP template from Python (docs/harpy.md): the embedding, the
template's gait and its first state, the spatial relabelling, and a walk that reports how it ended."""
import math

import numpy as np
import pytest

import primer

SOLE = [0.0, 0.0, -0.027]


def harpy_walk(torso_yaw=False):
    m = primer.harpy()
    e = primer.template_embedding(m, "torso", torso_yaw, [("right_foot", SOLE)],
                                  ["left_thruster_pitch", "right_thruster_pitch"])
    spec = primer.TemplateGaitSpec()
    spec.vlip.height, spec.vlip.lateral, spec.vlip.speed, spec.vlip.duration, spec.vlip.degree = 0.5, 0.05, 0.25, 0.35, 10
    g = primer.design_template_gait(primer.vlip(), m, spec)
    guess = np.array(m.closed_configuration)
    for j in ("left_knee", "right_knee"):
        guess[m.coordinate(j)] = 0.3
    q, qd = primer.template_initial_state(m, e, g, guess)
    joints = ("hip_roll", "hip_pitch", "knee", "tarsus", "thruster_pitch")
    rl = primer.make_relabeling(m, [("left_" + j, "right_" + j) for j in joints], ["left_hip_roll", "right_hip_roll"],
                                "right_foot", SOLE)
    return m, e, g, rl, q, qd


def test_embedding_rows_and_first_state():
    m, e, g, rl, q, qd = harpy_walk()
    assert len(e) == m.nu - 1  # the torso's yaw left free: one spare input
    assert e.names[:4] == ["template_theta", "template_length", "torso_roll", "torso_pitch"]
    # The orbit's foothold: the LIP's step length ahead, 2 w cosh(omega T / 2) to the right.
    om = math.sqrt(0.7 * 9.81 / 0.5)
    assert g.foothold[0] == pytest.approx(2 * 0.25 / om * math.sinh(om * 0.35 / 2))
    assert g.foothold[1] == pytest.approx(-2 * 0.05 * math.cosh(om * 0.35 / 2))
    assert np.all(np.isfinite(q)) and np.all(np.isfinite(qd))
    assert q[m.coordinate("p1_z")] == pytest.approx(0, abs=1e-12)


def test_walk_with_the_speed_loop_reaches_its_end():
    m, e, g, rl, q, qd = harpy_walk()
    cfg = primer.TemplateWalkConfig()
    cfg.mu, cfg.t_end = 0.5, 2.0
    r = primer.walk_template(m, e, g, rl, cfg, q, qd)
    assert not r.fell, r.ended
    assert r.steps >= 5 and len(r.step_times) == r.steps
    assert r.max_friction_ratio < cfg.mu
    assert 0 < r.max_template_friction_ratio < r.max_friction_ratio
    # A plant with inertia error seen through a noisy, late sensor: another walk, still standing.
    cfg.inertia_error, cfg.inertia_seed = 0.1, 3
    sensor = primer.SensorSpec()
    sensor.noise_q, sensor.noise_dq, sensor.delay = 1e-3, 1e-2, 1e-3
    cfg.sensor = sensor
    off = primer.walk_template(m, e, g, rl, cfg, q, qd)
    assert not off.fell, off.ended
    assert abs(off.step_times[2] - r.step_times[2]) > 1e-4


def test_walk_reports_how_it_ended():
    m, e, g, rl, q, qd = harpy_walk()
    cfg = primer.TemplateWalkConfig()
    cfg.speed_share = cfg.heading_share = 0  # without the thrusters' loops the walk slips in its first steps
    r = primer.walk_template(m, e, g, rl, cfg, q, qd)
    assert r.fell and r.status == primer.Status.Slip
    assert "slip" in r.ended and r.t < cfg.t_end
    assert r.max_friction_ratio >= cfg.mu
    assert len(r.step_times) == r.steps
    bad = q.copy()
    bad[3] = float("nan")
    with pytest.raises(ValueError, match="NaN"):  # a state with a NaN is a bad argument in Python
        primer.walk_template(m, e, g, rl, cfg, bad, qd)


def test_bad_arguments_name_the_problem():
    m, e, g, rl, q, qd = harpy_walk()
    with pytest.raises(primer.ModelError, match="torsoo"):
        primer.template_embedding(m, "torsoo")
    with pytest.raises(ValueError, match="q"):
        primer.walk_template(m, e, g, rl, primer.TemplateWalkConfig(), q[:-1], qd)


def test_poincare_map_of_the_walk_is_stable():
    m, e, g, rl, q, qd = harpy_walk()
    p = primer.template_poincare(m, e, g, rl, primer.TemplateWalkConfig(), q, qd)
    assert p["residual"] < 1e-9
    assert p["jacobian"].shape == (len(p["fixed_point"]),) * 2 == (2 * (m.nq - 3),) * 2
    assert 0.25 < p["step_time"] < 0.4
    assert np.max(np.abs(p["eigenvalues"])) < 1
    # The eigenvalues are the Jacobian's (numpy's own solver).
    assert np.allclose(np.sort(np.abs(np.linalg.eigvals(p["jacobian"]))), np.sort(np.abs(p["eigenvalues"])), atol=1e-8)


def test_harpy_helpers_are_the_hand_built_setup():
    m, e, g, rl, q, qd = harpy_walk()
    e2 = primer.harpy_embedding(m)
    assert e2.names == e.names
    q2, qd2 = primer.harpy_first_state(m, e2, g)
    np.testing.assert_allclose(q2, q, atol=1e-12)
    np.testing.assert_allclose(qd2, qd, atol=1e-12)
    rl2 = primer.harpy_relabeling(m)
    assert list(rl2.perm) == list(rl.perm) and list(rl2.sign) == list(rl.sign)


@pytest.mark.skipif(not primer.has_dart, reason="built without the DART component")
def test_harpy_walks_in_dart_and_falls_without_the_thrusters_loops():
    m, e, g, rl, q, qd = harpy_walk()
    cfg = primer.DartTemplateWalkConfig()
    cfg.t_end = 2.0
    urdf = primer.model_path("harpy.urdf")
    r = primer.walk_template_dart(m, urdf, e, g, rl, cfg, q, qd)
    assert not r.fell and r.fall == "none", r
    assert r.steps >= 5 and r.slide < 5e-3
    cfg.speed_share = cfg.heading_share = 0
    off = primer.walk_template_dart(m, urdf, e, g, rl, cfg, q, qd)
    assert off.fell and off.t < 2.0, off
    with pytest.raises(ValueError, match="walk_template_dart"):
        primer.walk_template_dart(m, urdf, e, g, rl, cfg, q[:-1], qd)
