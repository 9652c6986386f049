"""Shared fixtures: the shipped models, the five-link biped with its gait, seeded random states,
and the C++ reference program."""
import json
import os
import subprocess

import numpy as np
import pytest

import primer


@pytest.fixture(scope="session")
def models():
    return {"five_link": primer.five_link_biped(), "three_link": primer.three_link_biped(), "vlip": primer.vlip()}


@pytest.fixture(scope="module")
def five_link():
    """The five-link biped, its shipped gait and the gait's state at theta+."""
    m = primer.five_link_biped()
    gait = primer.load_gait(primer.model_path("five_link_gait.txt"), m)
    x0 = primer.state_on_manifold(m, gait.vc, gait.vc.theta_plus, gait.dtheta_plus)
    return m, gait, x0


def random_state(model, rng):
    """A random stance state away from the joint-range ends, and a random input within the limits."""
    lo = np.where(np.isfinite(model.lower), model.lower, -1.0)
    hi = np.where(np.isfinite(model.upper), model.upper, 1.0)
    q = lo + (hi - lo) * rng.uniform(0.2, 0.8, model.nq)
    q[model.p1] = 0.0
    dq = rng.normal(0.0, 1.0, model.nq)
    dq[model.p1] = 0.0
    u = model.input_lower + (model.input_upper - model.input_lower) * rng.uniform(0.0, 1.0, model.nu)
    return q, dq, u


def cxx_reference(args, lines):
    """Runs python_reference with one input line per state; returns one dict per line."""
    exe = os.environ.get("PRIMER_PYTHON_REFERENCE")
    if not exe:
        pytest.skip("PRIMER_PYTHON_REFERENCE is not set (ctest sets it)")
    text = "\n".join(" ".join(repr(float(x)) for x in line) for line in lines) + "\n"
    out = subprocess.run([exe] + args, input=text, capture_output=True, text=True, check=True).stdout
    rows = []
    for line in out.splitlines():
        d = json.loads(line)
        for k in list(d):
            if k + "_shape" in d:
                d[k] = np.array(d[k]).reshape(d.pop(k + "_shape"), order="F")
        rows.append(d)
    return rows
