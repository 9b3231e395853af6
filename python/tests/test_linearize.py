"""Linearizations equal the command line's, bit for bit: M, K, U, A, B and the
eigenvalues against `flightlin linearize --format json`, C and D against
`--format csv` (the JSON serializer and the CSV exporter are a second path
through other code than the bindings' numpy arrays)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import flightlin
from conftest import assert_bits, assert_complex_bits

TRAINER = "aircraft/trainer.toml"
NAVION = "aircraft/navion.toml"


def check_system(sys, js, what):
    assert sys.states == js["states"], what
    assert sys.inputs == js["inputs"], what
    for k in "MKUAB":
        assert_bits(getattr(sys, k), js[k], f"{what}.{k}")
    assert_complex_bits(sys.eigenvalues, js["eigenvalues"], f"{what}.eigenvalues")


def check_decoupled(lin, js, what):
    """full, and longitudinal/lateral exactly when the JSON has them."""
    check_system(lin.full, js["full"], what + " full")
    check_system(lin, js["full"], what + " (the Linearization's own attributes)")
    if "longitudinal" in js:
        assert lin.decouples
        check_system(lin.longitudinal, js["longitudinal"], what + " longitudinal")
        check_system(lin.lateral, js["lateral"], what + " lateral")
    else:
        assert not lin.decouples
        assert lin.longitudinal is None and lin.lateral is None and lin.chapter is None


def parse_export_csv(text):
    """{(model, matrix): (rows, columns, array)} of `--format csv`."""
    out = {}
    for block in text.strip().split("\n\n"):
        lines = block.strip().splitlines()
        head = lines[0].split(",")
        model, matrix = head[0].split(":")
        rows, values = [], []
        for line in lines[1:]:
            cells = line.split(",")
            rows.append(cells[0])
            values.append([float(c) for c in cells[1:]])
        out[(model, matrix)] = (rows, head[1:], np.array(values, dtype=np.float64).reshape(len(rows), len(head) - 1))
    return out


def test_default_aircraft_equals_the_command_line(cli):
    ac = flightlin.default_aircraft()
    assert ac.name == "Ryan Navion" and ac.kind == "derivative"
    assert ac.source == NAVION
    lin = ac.linearize()
    js = cli.json("linearize")
    assert lin.aircraft == js["aircraft"]
    check_decoupled(lin, js, "navion")
    check_system(lin.chapter["longitudinal"], js["chapter"]["longitudinal"], "chapter longitudinal")
    check_system(lin.chapter["lateral"], js["chapter"]["lateral"], "chapter lateral")
    assert lin.trim is None and lin.model == "9-state"
    # the text view is the command line's report (without its banner)
    text = cli.ok("linearize", NAVION)
    assert str(lin) == text


def test_navion_file_c_and_d_equal_the_csv_export(cli):
    lin = flightlin.load(NAVION).linearize()
    csv = parse_export_csv(cli.ok("linearize", NAVION, "--format", "csv"))
    rows, cols, c = csv[("full", "C")]
    assert lin.outputs == rows == ["Va", "alpha", "beta", "gamma", "hdot", "nz", "ny", "U", "V", "W", "p", "q", "r", "phi", "theta", "psi"]
    assert lin.states == cols
    assert_bits(lin.C, c, "C")
    rows, cols, d = csv[("full", "D")]
    assert lin.inputs == cols == ["dT", "de", "da", "dr"]
    assert_bits(lin.D, d, "D")
    # the exporter's A, B (its own linearization call) are the report's
    assert_bits(lin.A, csv[("full", "A")][2], "A")
    assert_bits(lin.B, csv[("full", "B")][2], "B")
    # the decoupled models of the export: states as outputs
    for name, sys in [("lon", lin.longitudinal), ("lat", lin.lateral)]:
        for m in "ABCD":
            r, c_, v = csv[(name, m)]
            assert_bits(getattr(sys, m), v, f"{name}.{m}")
        assert sys.outputs == sys.states == csv[(name, "C")][0]


def test_chosen_outputs_equal_the_csv_export(cli):
    ac = flightlin.load(NAVION)
    lin = ac.linearize(outputs=["Va", "alpha", "nz", "q"])
    csv = parse_export_csv(cli.ok("linearize", NAVION, "--format", "csv", "--outputs", "Va,alpha,nz,q"))
    assert lin.outputs == csv[("full", "C")][0] == ["Va", "alpha", "nz", "q"]
    assert_bits(lin.C, csv[("full", "C")][2], "C")
    assert_bits(lin.D, csv[("full", "D")][2], "D")
    # aliases as on the command line
    assert ac.linearize(outputs=["airspeed", "climb_rate"]).outputs == ["Va", "hdot"]
    # the full model does not depend on the outputs
    assert_bits(lin.A, ac.linearize().A, "A")


# (keyword arguments, the same condition as options)
CONDITIONS = [
    ({}, []),
    ({"turn_rate": 0.1}, ["--turn-rate", "0.1"]),
    ({"bank": 0.3}, ["--bank", "0.3"]),
    ({"load_factor": 1.4}, ["--load-factor", "1.4"]),
    ({"turn_rate": 0.1, "zero_sideslip": True}, ["--turn-rate", "0.1", "--zero-sideslip"]),
    ({"pull_up": 1.5}, ["--pull-up", "1.5"]),
    ({"sideslip": 0.05}, ["--sideslip", "0.05"]),
    ({"gamma": 0.05}, ["--gamma", "0.05"]),
]


@pytest.mark.parametrize("kw,opts", CONDITIONS, ids=[" ".join(o) or "level" for _, o in CONDITIONS])
def test_trainer_equals_the_command_line(cli, kw, opts):
    ac = flightlin.load(TRAINER)
    assert ac.kind == "nonlinear" and ac.name == "trainer"
    lin = ac.linearize(60.0, 1000.0, **kw)
    js = cli.json("linearize", TRAINER, "--speed", "60", "--altitude", "1000", *opts)
    assert lin.aircraft == js["aircraft"]
    check_decoupled(lin, js, "trainer " + " ".join(opts))
    assert lin.max_coupling == js["max_coupling"]
    # the trim it was taken at is the JSON's
    t = lin.trim
    jt = js["trim"]
    for k, v in jt["state"].items():
        if k in ("alpha", "beta"):
            assert getattr(t, k) == v
        elif k == "airspeed":
            assert t.airspeed == v
        else:
            assert t.state[k] == v, k
    assert t.controls == jt["controls"]
    assert t.iterations == jt["iterations"]
    assert t.condition == jt["condition"]


def test_level_trainer_decouples_and_a_turn_does_not(cli):
    ac = flightlin.load(TRAINER)
    assert ac.linearize(60.0, 1000.0).decouples
    turn = ac.linearize(60.0, 1000.0, turn_rate=0.1)
    assert not turn.decouples
    assert turn.max_coupling > 1e-12


def test_twelve_state_equals_the_command_line(cli):
    lin = flightlin.load(TRAINER).linearize(60.0, 1000.0, twelve_state=True)
    js = cli.json("linearize", TRAINER, "--speed", "60", "--altitude", "1000", "--twelve-state")
    check_system(lin, js["full"], "12-state")
    assert lin.model == "12-state"
    assert lin.states[-3:] == ["north", "east", "down"]
    assert lin.outputs == lin.states
    assert_bits(lin.C, np.eye(12), "C")
    assert_bits(lin.D, np.zeros((12, 4)), "D")
    assert lin.rows[-3:] == ["nav_north", "nav_east", "nav_down"]


def test_trainer_chapter_forms_are_those_of_its_derivative_aircraft(cli, tmp_path):
    """The printed forms at a trim are those of the derivative aircraft there,
    which `flightlin derivatives --out` writes losslessly."""
    lin = flightlin.load(TRAINER).linearize(60.0, 1000.0)
    d = tmp_path / "d.toml"
    cli.ok("derivatives", TRAINER, "--speed", "60", "--altitude", "1000", "--out", d)
    js = cli.json("linearize", d)
    # equal as numbers: the file leaves out the derivatives that are zero,
    # so one that is -0.0 at the trim reads back as 0.0 (and the printed
    # forms' entries built from it change the sign of their zero)
    for form in ("longitudinal", "lateral"):
        sys, j = lin.chapter[form], js["chapter"][form]
        assert sys.states == j["states"] and sys.inputs == j["inputs"]
        for k in "MKUAB":
            m = getattr(sys, k)
            assert m.shape == np.shape(j[k]) and (m == np.array(j[k])).all(), f"{form}.{k}"
        e = np.array(j["eigenvalues"])
        assert (sys.eigenvalues == e[:, 0] + 1j * e[:, 1]).all(), form
    # and (not a tautology) the printed forms differ from the exact ones at
    # this trim, where W0 != 0 (erratum E1, K[Z][q])
    assert lin.chapter["longitudinal"].K[1, 2] != lin.longitudinal.K[1, 2]


def test_trainer_c_and_d(cli, tmp_path):
    """C, D of the nonlinear model at the trim: state outputs read their state,
    Va and alpha by hand, and all of them as the derivative aircraft at the
    trim (a different aerodynamic model with the same first derivatives)
    gives them, to rounding."""
    lin = flightlin.load(TRAINER).linearize(60.0, 1000.0)
    C, D = lin.C, lin.D
    out = lin.outputs
    s = lin.trim.state
    U, V, W = s["U"], s["V"], s["W"]
    va = math.sqrt(U * U + V * V + W * W)
    for i, name in enumerate(lin.states):
        row = out.index(name)
        assert_bits(C[row], np.eye(9)[i], name)
        assert_bits(D[row], np.zeros(4), name)
    # Va = |v|: dVa/d(U, V, W) = (U, V, W)/Va
    np.testing.assert_allclose(C[out.index("Va"), :3], [U / va, V / va, W / va], rtol=1e-15, atol=0)
    # alpha = atan2(W, U): d/dU = -W/(U^2+W^2), d/dW = U/(U^2+W^2)
    q = U * U + W * W
    np.testing.assert_allclose(C[out.index("alpha"), [0, 2]], [-W / q, U / q], rtol=1e-14, atol=0)
    # against the derivative aircraft of the trim, through the CSV export
    d = tmp_path / "d.toml"
    cli.ok("derivatives", TRAINER, "--speed", "60", "--altitude", "1000", "--out", d)
    csv = parse_export_csv(cli.ok("linearize", d, "--format", "csv"))
    np.testing.assert_allclose(C, csv[("full", "C")][2], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(D, csv[("full", "D")][2], rtol=1e-9, atol=1e-12)


def test_trim_linearize_is_the_aircraft_linearize():
    ac = flightlin.load(TRAINER)
    t = ac.trim(60.0, 1000.0, turn_rate=0.1)
    a = t.linearize()
    b = ac.linearize(60.0, 1000.0, turn_rate=0.1)
    for k in "MKUABCD":
        assert_bits(getattr(a, k), getattr(b, k), k)
    a12 = t.linearize(twelve_state=True)
    b12 = ac.linearize(60.0, 1000.0, turn_rate=0.1, twelve_state=True)
    assert_bits(a12.A, b12.A, "A 12")
    assert t.linearize(outputs=["nz"]).outputs == ["nz"]


def test_matrices_are_fresh_float64_copies():
    lin = flightlin.default_aircraft().linearize()
    a = lin.A
    assert a.dtype == np.float64 and a.shape == (9, 9)
    assert lin.eigenvalues.dtype == np.complex128
    a[0, 0] = 1234.0
    assert lin.A[0, 0] != 1234.0
