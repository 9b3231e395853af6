"""Modes equal `flightlin modes --format json`, transfer functions `flightlin
tf --format json` (and its text view)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import flightlin
from conftest import assert_bits, assert_complex_bits

TRAINER = "aircraft/trainer.toml"
NAVION = "aircraft/navion.toml"


def check_modes(modes, js, groups):
    expected = [(g, m) for g in groups for m in js[g]]
    assert len(modes) == len(expected)
    for mode, (g, m) in zip(modes, expected):
        assert mode.group == g
        assert mode.name == m["name"]
        assert mode.eigenvalue == complex(*m["eigenvalue"])
        assert mode.wn == m["wn"] and mode.zeta == m["zeta"]
        assert mode.period == m["period"] and mode.t_half == m["t_half"]
        assert mode.normalized_on == m["normalized_on"]
        assert mode.shape == {k: tuple(v) for k, v in m["shape"].items()}


def test_navion_modes(cli):
    modes = flightlin.default_aircraft().modes()
    check_modes(modes, cli.json("modes"), ["longitudinal", "lateral"])
    names = [m.name for m in modes]
    assert names[:2] == ["short period", "phugoid"]
    assert {"dutch roll", "roll", "spiral"} <= set(names)
    # the short period's characteristics by hand from its eigenvalue
    sp = modes[0]
    assert sp.wn == pytest.approx(abs(sp.eigenvalue), rel=1e-15)
    assert sp.period == pytest.approx(2 * math.pi / sp.eigenvalue.imag, rel=1e-15)


def test_trainer_modes_at_a_trim(cli):
    modes = flightlin.load(TRAINER).modes(60.0, 1000.0)
    check_modes(modes, cli.json("modes", TRAINER, "--speed", "60", "--altitude", "1000"), ["longitudinal", "lateral"])


def test_trainer_twelve_state_modes(cli):
    modes = flightlin.load(TRAINER).modes(60.0, 1000.0, twelve_state=True)
    js = cli.json("modes", TRAINER, "--speed", "60", "--altitude", "1000", "--twelve-state")
    check_modes(modes, js, ["longitudinal", "lateral", "position"])
    assert "height" in [m.name for m in modes]


def check_tf(tf, js):
    assert tf.output == js["output"] and tf.input == js["input"]
    assert tf.output_unit == js["output_unit"] and tf.input_unit == js["input_unit"]
    assert_bits(tf.num, js["num"], "num")
    assert_bits(tf.den, js["den"], "den")
    assert_complex_bits(tf.zeros, js["zeros"], "zeros")
    assert_complex_bits(tf.poles, js["poles"], "poles")
    assert tf.gain == js["gain"]
    assert tf.relative_degree == js["relative_degree"]
    assert tf.static_gain == js["static_gain"]
    assert tf.states == js["states"] and tf.cancelled == js["cancelled"]


@pytest.mark.parametrize(
    "output,input,full",
    [("q", "de", False), ("q", "de", True), ("psi", "dr", False), ("nz", "elevator", False), ("beta", "da", False)],
)
def test_navion_tf(cli, output, input, full):
    tf = flightlin.load(NAVION).tf(output, input, full=full)
    extra = ["--full"] if full else []
    check_tf(tf, cli.json("tf", NAVION, "--output", output, "--input", input, *extra))
    assert str(tf) == cli.ok("tf", NAVION, "--output", output, "--input", input, *extra)


def test_tf_properties():
    ac = flightlin.default_aircraft()
    q = ac.tf("q", "de")
    assert len(q.poles) == 4  # the longitudinal order at a decoupled reference
    assert len(ac.tf("q", "de", full=True).poles) == 9
    # q/de = s theta/de: a zero at the origin, G(0) = 0
    assert 0 in q.zeros and q.static_gain == 0.0
    assert ac.tf("psi", "dr").static_gain is None  # a pole at the origin


def test_trainer_tf_is_that_of_its_linearization():
    ac = flightlin.load(TRAINER)
    tf = ac.tf("alpha", "de", speed=60.0, altitude=1000.0)
    lin = ac.linearize(60.0, 1000.0)
    same = lin.tf("alpha", "de")
    assert_bits(tf.num, same.num)
    assert_bits(tf.den, same.den)
    # its poles are eigenvalues of the longitudinal block of A
    ev = np.linalg.eigvals(lin.longitudinal.A)
    for p in tf.poles:
        assert np.min(np.abs(ev - p)) < 1e-9 * max(1.0, abs(p))
