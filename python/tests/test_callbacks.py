"""Python functions inside the control tick and the walks: a custom constraint acts as the
built-in constraint it equals, μ(t) as a function walks as the same patch given as an interval,
and an exception raised inside either reaches the caller without breaking the controller."""
import numpy as np
import pytest

import primer


def options():
    """The five-link scenario's controller options but for the knees' bounds."""
    o = primer.ControllerOptions()
    o.mu, o.min_normal_force, o.wn = 0.7, 136.0, 35.0
    o.params = primer.FiveLinkScenario().params
    o.relief_thrusters = ["torso_thruster"]
    return o


def knee_bound(m, name, upper):
    """q_knee <= upper as a Python function returning (c, dc/dv)."""
    i = m.coordinate(name)

    def c(v):
        g = np.zeros(v.size)
        g[i] = -1.0
        return upper - v[i], g
    return c


def test_a_custom_constraint_walks_as_the_built_in_one(five_link):
    """The knees' flexion bound written in Python gives the walk of the built-in linear bound,
    onto the low-friction patch, where the primer acts."""
    m, gait, x0 = five_link
    builtin, custom = options(), options()
    for o in (builtin, custom):  # the step bounds take linear constraints only: the horizon's part is compared
        o.step_bounds = False
    builtin.max_coordinates = [primer.CoordinateBound(k, 0.95, k + " flexion") for k in ("left_knee", "right_knee")]
    for k in ("left_knee", "right_knee"):
        custom.add_constraint(k + " flexion", knee_bound(m, k, 0.95))
    assert custom.custom_constraints == ["left_knee flexion", "right_knee flexion"]
    a, b = primer.Controller(m, gait, builtin), primer.Controller(m, gait, custom)
    assert a.constraint_names == b.constraint_names
    wa = primer.walk(a, gait.relabeling, x0, 3.0, patches=[(1.0, 1e9, 0.3)])
    wb = primer.walk(b, gait.relabeling, x0, 3.0, patches=[(1.0, 1e9, 0.3)])
    assert wa.summary.falls == wb.summary.falls == 0 and wa.summary.samples == wb.summary.samples
    assert wa.summary.steps == wb.summary.steps >= 5
    assert np.abs(wa.run.sigma).max() > 0.02
    np.testing.assert_allclose(wb.run.sigma, wa.run.sigma, atol=1e-9)
    np.testing.assert_allclose(wb.run.c, wa.run.c, atol=1e-7)


def test_a_stack_built_in_python_takes_a_custom_constraint(five_link):
    m, gait, _ = five_link
    s = primer.ConstraintStack(m).friction_cone(0.5).add("knee", knee_bound(m, "left_knee", 0.9))
    assert s.names[-1] == "knee" and len(s) == 3
    q, dq, u, F = np.zeros(m.nq), np.zeros(m.nq), np.zeros(m.nu), np.array([10.0, 100.0])
    q[m.coordinate("left_knee")] = 0.5
    c = s.evaluate(q, dq, u, F)
    assert c[-1] == pytest.approx(0.4)
    assert c[0] + c[1] == pytest.approx(2 * 0.5 * 100.0)  # the cone's two faces, μ F_n ± F_t


def test_mu_as_a_function_walks_as_the_patch(five_link):
    m, gait, x0 = five_link
    c1, c2 = primer.Controller(m, gait, options()), primer.Controller(m, gait, options())
    told = []

    def mu(t):
        told.append(t)
        return 0.3 if t >= 1.0 else 0.7
    by_patch = primer.walk(c1, gait.relabeling, x0, 2.0, mu=0.7, patches=[(1.0, 1e9, 0.3)])
    by_function = primer.walk(c2, gait.relabeling, x0, 2.0, mu=mu)
    assert len(told) >= by_function.summary.samples
    np.testing.assert_array_equal(by_function.run.mu, by_patch.run.mu)
    np.testing.assert_array_equal(by_function.run.sigma, by_patch.run.sigma)
    with pytest.raises(ValueError, match="patches must be empty"):
        primer.walk(c2, gait.relabeling, x0, 1.0, mu=mu, patches=[(1.0, 2.0, 0.3)])
    with pytest.raises(ValueError, match="a number or a function"):
        primer.walk(c2, gait.relabeling, x0, 1.0, mu="ice")


@pytest.mark.skipif(not primer.has_dart, reason="built without DART")
def test_mu_as_a_function_walks_as_the_patch_in_dart(five_link):
    m, gait, x0 = five_link
    c1, c2 = primer.Controller(m, gait, options()), primer.Controller(m, gait, options())
    a = primer.dart_walk(c1, gait.relabeling, x0, 1.5, mu=0.7, patches=[(1.0, 1e9, 0.3)])
    b = primer.dart_walk(c2, gait.relabeling, x0, 1.5, mu=lambda t: 0.3 if t >= 1.0 else 0.7)
    np.testing.assert_array_equal(b.mu, a.mu)
    np.testing.assert_array_equal(b.q, a.q)


def test_an_exception_inside_the_tick_reaches_the_caller(five_link):
    """A constraint function that raises: the tick is a fault (u and sigma keep their values) and
    the exception is raised from tick(); the next good tick works again."""
    m, gait, x0 = five_link
    fail = {"now": False}

    def flaky(v):
        if fail["now"]:
            raise ZeroDivisionError("sensor gone")
        return 1.0, np.zeros(v.size)
    o = options()
    o.add_constraint("flaky", flaky)
    c = primer.Controller(m, gait, o)
    q, dq = x0[: m.nq], x0[m.nq:]
    assert c.tick(q, dq, 1e-3) == primer.Status.Ok
    u, sigma = c.u.copy(), c.sigma.copy()
    fail["now"] = True
    with pytest.raises(ZeroDivisionError, match="sensor gone"):
        c.tick(q, dq, 1e-3)
    assert c.status == primer.Status.NonFiniteInput
    np.testing.assert_array_equal(c.u, u)
    np.testing.assert_array_equal(c.sigma, sigma)
    fail["now"] = False
    assert c.tick(q, dq, 1e-3) == primer.Status.Ok
    # Raised inside a walk (the GIL released): the walk returns, then raises.
    fail["now"] = True
    with pytest.raises(ZeroDivisionError):
        primer.walk(c, gait.relabeling, x0, 0.5)


def test_bad_callbacks_raise_value_errors(five_link):
    m, gait, x0 = five_link
    q, dq = x0[: m.nq], x0[m.nq:]
    for bad, match in [(lambda v: 1.0, r"must return \(value, gradient\)"),
                       (lambda v: (1.0, np.zeros(3)), "the gradient has 3 entries"),
                       (lambda v: ("a", np.zeros(v.size)), r"must return \(value, gradient\)")]:
        o = options()
        o.add_constraint("bad", bad)
        with pytest.raises(ValueError, match=match):
            primer.Controller(m, gait, o).tick(q, dq, 1e-3)
    with pytest.raises(ValueError, match="not callable"):
        options().add_constraint("x", 3.0)
    with pytest.raises(ValueError, match="needs a name"):
        primer.ConstraintStack(m).add("", knee_bound(m, "left_knee", 1.0))
    c = primer.Controller(m, gait, options())
    with pytest.raises(ValueError, match=r"mu\(t\) returned -1"):
        primer.walk(c, gait.relabeling, x0, 0.5, mu=lambda t: -1.0)
    with pytest.raises(KeyError):
        primer.walk(c, gait.relabeling, x0, 0.5, mu=lambda t: {}["x"])
