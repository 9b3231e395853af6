"""to_control(): python-control systems with the names and matrices of the
model, equal to those of the command line's Python export (`flightlin
linearize --format python`, a script that builds control.ss itself)."""

from __future__ import annotations

import numpy as np
import pytest

import flightlin
from conftest import assert_bits, need

control = need("control")

NAVION = "aircraft/navion.toml"


def names(ss, kind):
    return list(getattr(ss, kind + "_labels"))


def test_full_model_equals_the_python_export(cli):
    lin = flightlin.load(NAVION).linearize()
    ss = lin.to_control()
    assert isinstance(ss, control.StateSpace)
    exported = {}
    exec(cli.ok("linearize", NAVION, "--format", "python"), exported)
    for mine, theirs in [(ss, exported["full"]), (lin.longitudinal.to_control(), exported["lon"]), (lin.lateral.to_control(), exported["lat"])]:
        for k in ("state", "input", "output"):
            assert names(mine, k) == names(theirs, k), k
        for m in "ABCD":
            assert_bits(getattr(mine, m), getattr(theirs, m), m)
    assert names(ss, "state") == lin.states
    assert names(ss, "input") == lin.inputs == ["dT", "de", "da", "dr"]
    assert names(ss, "output") == lin.outputs
    assert ss.name == "full"


def test_twelve_state_and_chosen_outputs():
    ac = flightlin.load("aircraft/trainer.toml")
    ss = ac.linearize(60.0, 1000.0, outputs=["Va", "nz"]).to_control()
    assert names(ss, "output") == ["Va", "nz"]
    assert ss.C.shape == (2, 9)
    lin12 = ac.linearize(60.0, 1000.0, twelve_state=True)
    ss12 = lin12.to_control()
    assert names(ss12, "state")[-3:] == ["north", "east", "down"]
    assert_bits(ss12.A, lin12.A, "A")


def test_poles_and_a_step_response():
    lin = flightlin.default_aircraft().linearize()
    ss = lin.to_control()
    # the poles are the eigenvalues (to the eigen-solver's rounding)
    p = np.sort_complex(control.poles(ss))
    e = np.sort_complex(lin.eigenvalues)
    np.testing.assert_allclose(p, e, rtol=1e-9, atol=1e-12)
    # the steady pitch rate after an elevator step is the static gain of
    # q/de, zero (q/de = s theta/de)
    sub = ss[["q", "theta"], "de"]
    r = control.step_response(sub, T=np.linspace(0, 400, 4001))
    assert list(r.output_labels) == ["q", "theta"]
    assert abs(r.outputs[0, 0, -1]) < 1e-3 * np.max(np.abs(r.outputs[0, 0]))
    # theta settles where -A^-1 B says (the longitudinal form's static gain)
    lon = lin.longitudinal
    x = -np.linalg.solve(lon.A, lon.B[:, 1])
    assert r.outputs[1, 0, -1] == pytest.approx(x[lon.states.index("theta")], rel=1e-2)


def test_transfer_function_to_control():
    tf = flightlin.default_aircraft().tf("q", "de")
    g = tf.to_control()
    assert isinstance(g, control.TransferFunction)
    assert list(g.input_labels) == ["de"] and list(g.output_labels) == ["q"]
    assert_bits(np.asarray(g.num[0][0]), tf.num, "num")
    assert_bits(np.asarray(g.den[0][0]), tf.den, "den")
