"""Hostile inputs raise the right exception with primer's message, and never crash the interpreter."""
import math

import numpy as np
import pytest

import primer


@pytest.fixture(scope="module")
def five():
    m = primer.five_link_biped()
    return m, primer.load_gait(primer.model_path("five_link_gait.txt"), m)


def controller(m, gait, **kw):
    cs = primer.ConstraintStack(m).friction_cone(0.7).min_normal_force(100.0).actuator_limits()
    return primer.Controller(m, gait.vc, gait.gains, cs, **kw)


@pytest.mark.parametrize("call", [
    lambda m: primer.mass_matrix(m, np.zeros(3)),
    lambda m: primer.mass_matrix(m, np.zeros(m.nq + 1)),
    lambda m: primer.nonlinear_effects(m, np.zeros(m.nq), np.zeros(2)),
    lambda m: primer.stance_acceleration(m, np.zeros(m.nq), np.zeros(m.nq), np.zeros(m.nu + 1)),
    lambda m: primer.mass_matrix(m, np.full(m.nq, np.nan)),
    lambda m: primer.input_matrix(m, np.full(m.nq, np.inf)),
    lambda m: primer.stance_acceleration(m, np.zeros(m.nq), np.zeros(m.nq), np.full(m.nu, np.nan)),
    lambda m: primer.saturate(m, np.zeros(1)),
    lambda m: primer.point_position(m, np.zeros(2), "torso"),
])
def test_bad_arrays_are_value_errors(five, call):
    with pytest.raises(ValueError, match="entries|NaN or Inf"):
        call(five[0])


def test_wrong_types_are_type_errors(five):
    m = five[0]
    for bad in ["abc", None, [["x"]], np.zeros((2, 3, 4))]:
        with pytest.raises(TypeError):
            primer.mass_matrix(m, bad)
    with pytest.raises(TypeError):
        primer.mass_matrix(None, np.zeros(m.nq))


def test_lists_and_integer_arrays_are_accepted(five):
    m = five[0]
    np.testing.assert_array_equal(primer.mass_matrix(m, [0] * m.nq), primer.mass_matrix(m, np.zeros(m.nq)))
    np.testing.assert_array_equal(primer.mass_matrix(m, np.zeros(m.nq, dtype=np.int32)),
                                  primer.mass_matrix(m, np.zeros(m.nq)))


def test_bad_files_are_model_errors(tmp_path):
    with pytest.raises(primer.ModelError, match="nonexistent.urdf"):
        primer.load_model(str(tmp_path / "nonexistent.urdf"), "foot")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='r'><link name='a'></robot>")
    with pytest.raises(primer.ModelError, match="bad.urdf.*malformed XML"):
        primer.load_model(str(bad), "a")
    with pytest.raises(primer.ModelError, match="<robot>"):
        primer.load_model_from_string("<notarobot/>", "a")
    with pytest.raises(primer.ModelError, match="unknown stance contact link 'missing'"):
        primer.load_model(primer.model_path("five_link_biped.urdf"), "missing")
    with pytest.raises(primer.ModelError):
        primer.load_model_from_string("\x00\xff garbage", "a")
    assert issubclass(primer.ModelError, Exception) and not issubclass(primer.ModelError, ValueError)


def test_loader_warnings_reach_python():
    """What the loader removed or ignored comes back with the model (model/urdf_import.hpp)."""
    inertia = "<inertial><mass value='1'/><inertia ixx='0.1' ixy='0' ixz='0' iyy='0.1' iyz='0' izz='0.1'/></inertial>"
    xml = (f"<robot name='r'><link name='world'/><link name='thigh'>{inertia}</link><link name='shin'>{inertia}</link>"
           "<joint name='base' type='floating'><parent link='world'/><child link='thigh'/></joint>"
           "<joint name='knee' type='revolute'><parent link='thigh'/><child link='shin'/><axis xyz='0 1 0'/>"
           "<limit lower='-1' upper='1' effort='10' velocity='1'/></joint>"
           "<transmission name='t'><joint name='knee'/></transmission></robot>")
    m = primer.load_model_from_string(xml, "shin", source="mine.urdf")
    assert len(m.warnings) == 2
    assert "joint 'base' (floating) from the base link 'world' removed" in m.warnings[0]
    assert "transmission 't' ignored" in m.warnings[1]
    assert primer.five_link_biped().warnings == []
    with pytest.raises(primer.ModelError, match="joint 'knee' turns about"):
        primer.load_model_from_string(xml.replace("0 1 0", "1 0 0"), "shin")


def test_bad_gaits_are_model_errors(five, tmp_path):
    m = five[0]
    with pytest.raises(primer.ModelError, match="cannot open gait file"):
        primer.load_gait(str(tmp_path / "none.txt"), m)
    with pytest.raises(primer.ModelError, match="expected 'key: value'"):
        primer.parse_gait("this is not a gait", m)
    with pytest.raises(primer.ModelError):  # the five-link's gait on the three-link biped
        primer.load_gait(primer.model_path("five_link_gait.txt"), primer.three_link_biped())


def test_model_error_names_a_coordinate(five):
    with pytest.raises(primer.ModelError, match="no coordinate named 'elbow'"):
        five[0].coordinate("elbow")
    with pytest.raises(primer.ModelError, match="elbow"):
        primer.ConstraintStack(five[0]).max_coordinate("elbow", 1.0)


def test_controller_construction_errors(five):
    m, gait = five
    g = primer.ControllerGains()
    g.Kp, g.Kd, g.control_inputs = -np.eye(4), np.eye(4), gait.gains.control_inputs
    cs = primer.ConstraintStack(m).friction_cone(0.7)
    with pytest.raises(ValueError, match="not stable"):
        primer.Controller(m, gait.vc, g, cs)
    g.Kp = np.eye(3)
    with pytest.raises(ValueError):
        primer.Controller(m, gait.vc, g, cs)
    other = primer.ConstraintStack(primer.three_link_biped()).friction_cone(0.7)
    with pytest.raises(ValueError, match="another model"):
        primer.Controller(m, gait.vc, gait.gains, other)
    with pytest.raises(ValueError, match="not a thruster"):
        controller(m, gait, relief_thrusters=[0])
    with pytest.raises(ValueError, match="s_begin"):
        primer.ThrusterWindow(m, gait.vc, gait.gains, gait.dtheta_plus, [4], 0.5, 0.2)
    p = primer.PrimerParams()
    p.horizon = -1
    with pytest.raises(ValueError):
        controller(m, gait, params=p)


def test_tick_faults_are_statuses_and_keep_the_command(five):
    """As in C++: a sensor's NaN, a bad dt or a bad μ is a Status; u and σ keep their last values."""
    m, gait = five
    c = controller(m, gait)
    x = primer.state_on_manifold(m, gait.vc, gait.vc.theta_plus + 0.3 * gait.vc.phase_span(), gait.dtheta_plus)
    q, dq = x[: m.nq], x[m.nq:]
    assert not primer.is_fault(c.tick(q, dq, 1e-3))
    u, sigma = c.u.copy(), c.sigma.copy()
    bad_q = q.copy()
    bad_q[2] = np.nan
    for args, status in [((bad_q, dq, 1e-3), primer.Status.NonFiniteInput),
                         ((q, dq, math.inf), primer.Status.NonFiniteInput),
                         ((q, dq, 0.0), primer.Status.InvalidArgument),
                         ((q, dq, -1e-3), primer.Status.InvalidArgument)]:
        assert c.tick(*args) == status
        assert primer.is_fault(c.status)
        np.testing.assert_array_equal(c.u, u)
        np.testing.assert_array_equal(c.sigma, sigma)
    c.friction = float("nan")
    assert c.tick(q, dq, 1e-3) == primer.Status.NonFiniteInput
    c.friction = -0.1
    assert c.tick(q, dq, 1e-3) == primer.Status.InvalidArgument
    np.testing.assert_array_equal(c.u, u)
    c.friction = 0.7
    assert not primer.is_fault(c.tick(q, dq, 1e-3))
    offsets = c.offsets
    bad = offsets.copy()
    bad[0] = np.inf
    c.offsets = bad
    assert c.tick(q, dq, 1e-3) == primer.Status.NonFiniteInput
    c.offsets = offsets
    assert not primer.is_fault(c.tick(q, dq, 1e-3))
    with pytest.raises(ValueError, match="offsets"):
        c.offsets = np.zeros(1)
    with pytest.raises(ValueError, match="q has 3 entries"):
        c.tick(np.zeros(3), dq, 1e-3)
    with pytest.raises(ValueError, match="dq has"):
        c.tick(q, np.zeros(m.nq + 2), 1e-3)
    with pytest.raises(ValueError, match="sigma"):
        c.set_sigma(np.zeros(1))


def test_walk_and_campaign_arguments(five):
    m, gait = five
    c = controller(m, gait)
    x0 = primer.state_on_manifold(m, gait.vc, gait.vc.theta_plus, gait.dtheta_plus)
    rl = gait.relabeling
    with pytest.raises(ValueError, match="x0"):
        primer.walk(c, rl, x0[:3], 1.0)
    with pytest.raises(ValueError, match="t_end"):
        primer.walk(c, rl, x0, -1.0)
    with pytest.raises(ValueError, match="patch"):
        primer.walk(c, rl, x0, 1.0, patches=[(1.0, 0.5, 0.3)])
    with pytest.raises(ValueError, match="mu"):
        primer.walk(c, rl, x0, 1.0, mu=float("nan"))
    f = primer.Family(primer.Robot.FiveLink, cases=3)
    with pytest.raises(IndexError):
        f.case(3)
    with pytest.raises(ValueError, match="run_case: no method 'mpc' .*primed"):
        primer.run_case(f.case(0), "mpc")
    with pytest.raises(ValueError):
        primer.Family(primer.Robot.Vlip, cases=0)
