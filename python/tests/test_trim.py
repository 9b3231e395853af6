"""Trims equal `flightlin trim --format json` (and the text view the text)."""

from __future__ import annotations

import pytest

import flightlin

TRAINER = "aircraft/trainer.toml"

CASES = [
    ({}, []),
    ({"turn_rate": 0.1}, ["--turn-rate", "0.1"]),
    ({"bank": 0.5, "zero_sideslip": True}, ["--bank", "0.5", "--zero-sideslip"]),
    ({"pull_up": 2.0}, ["--pull-up", "2"]),
    ({"sideslip": -0.1}, ["--sideslip", "-0.1"]),
    ({"gamma": -0.05}, ["--gamma", "-0.05"]),
]


@pytest.mark.parametrize("kw,opts", CASES, ids=[" ".join(o) or "level" for _, o in CASES])
def test_trim_equals_the_command_line(cli, kw, opts):
    t = flightlin.load(TRAINER).trim(60.0, 1000.0, **kw)
    args = ["trim", TRAINER, "--speed", "60", "--altitude", "1000", *opts]
    js = cli.json(*args)
    st = dict(js["state"])
    assert t.alpha == st.pop("alpha")
    assert t.beta == st.pop("beta")
    assert t.airspeed == st.pop("airspeed")
    assert t.state == st
    assert list(t.state) == ["U", "V", "W", "p", "q", "r", "phi", "theta", "psi"]
    assert t.controls == js["controls"]
    assert list(t.controls) == ["dT", "de", "da", "dr"]
    assert t.residuals == js["residual"]
    assert t.iterations == js["iterations"]
    assert t.max_residual == js["max_residual"]
    assert t.controls_at_limit == js["controls_at_limit"]
    assert t.steady == js["steady"]
    assert t.reference == js["reference"]
    assert t.one_sided == js["one_sided"]
    assert t.altitude == js["altitude"] and t.rho == js["rho"]
    assert t.condition == js["condition"]
    # the text view is the command line's
    assert str(t) == cli.ok(*args)


def test_a_pull_up_is_not_steady():
    t = flightlin.load(TRAINER).trim(60.0, 1000.0, pull_up=2.0)
    assert not t.steady
    assert t.state["q"] > 0


def test_trim_converges_below_the_tolerance():
    t = flightlin.load(TRAINER).trim(60.0, 1000.0)
    assert max(abs(v) for v in t.residuals.values()) == t.max_residual < 1e-12
    assert 0 < t.controls["dT"] < 1
