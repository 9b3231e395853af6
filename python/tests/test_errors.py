"""Each error class from a bad input, carrying the command line's message for
the same input (the message after `flightlin: error: `) and its fields."""

from __future__ import annotations

import math

import pytest

import flightlin

TRAINER = "aircraft/trainer.toml"
NAVION = "aircraft/navion.toml"


def navion_with(tmp_path, name, old, new):
    text = (flightlin_repo() / NAVION).read_text()
    assert old in text
    p = tmp_path / name
    p.write_text(text.replace(old, new, 1))
    return p


def flightlin_repo():
    from conftest import REPO

    return REPO


def test_the_hierarchy():
    classes = [
        flightlin.FileError,
        flightlin.InvalidParameterError,
        flightlin.InputError,
        flightlin.OutOfRangeError,
        flightlin.TrimNotConvergedError,
        flightlin.SingularMassError,
        flightlin.EulerSingularityError,
        flightlin.MismatchError,
        flightlin.Interrupted,
    ]
    for c in classes:
        assert issubclass(c, flightlin.Error) and issubclass(c, Exception)
    assert issubclass(flightlin.InputError, flightlin.InvalidParameterError)
    assert issubclass(flightlin.InputError, ValueError)
    assert issubclass(flightlin.OutOfRangeError, ValueError)
    # Interrupted is not a KeyboardInterrupt: `except Exception` never
    # swallows a Ctrl-C
    assert not issubclass(flightlin.Interrupted, KeyboardInterrupt)


def test_file_error_missing_file(cli, tmp_path):
    missing = tmp_path / "missing.toml"
    with pytest.raises(flightlin.FileError) as e:
        flightlin.load(missing)
    assert str(e.value) == cli.error("linearize", missing)
    assert e.value.path == str(missing)
    assert "cannot read the file" in e.value.reason


def test_file_error_misspelled_key(cli, tmp_path):
    bad = navion_with(tmp_path, "typo.toml", "CX_alpha = 0.08", "CX_alpa = 0.08")
    with pytest.raises(flightlin.FileError) as e:
        flightlin.load(bad)
    assert str(e.value) == cli.error("linearize", bad)
    assert "CX_alpha" in str(e.value)  # did you mean


def test_invalid_parameter_modes_of_a_reference_that_does_not_decouple(cli, tmp_path):
    banked = navion_with(tmp_path, "banked.toml", "q = 0.0 ", "phi = 0.3\nq = 0.0 ")
    ac = flightlin.load(banked)
    with pytest.raises(flightlin.InvalidParameterError) as e:
        ac.modes()
    assert type(e.value) is flightlin.InvalidParameterError
    assert str(e.value) == cli.error("modes", banked)
    assert e.value.field == "reference"
    # the linearization itself is fine: it just does not decouple
    assert not ac.linearize().decouples


@pytest.mark.parametrize(
    "kw,opts",
    [
        ({"turn_rate": 0.1, "bank": 0.2}, ["--turn-rate", "0.1", "--bank", "0.2"]),
        ({"gamma": 0.1, "bank": 0.2}, ["--gamma", "0.1", "--bank", "0.2"]),
    ],
)
def test_input_error_exclusive_conditions(cli, kw, opts):
    ac = flightlin.load(TRAINER)
    with pytest.raises(flightlin.InputError) as e:
        ac.linearize(60.0, 1000.0, **kw)
    assert str(e.value) == cli.error("linearize", TRAINER, "--speed", "60", "--altitude", "1000", *opts)
    with pytest.raises(flightlin.InputError):
        ac.trim(60.0, 1000.0, **kw)


def test_input_error_conditions_and_aircraft_kinds(cli):
    with pytest.raises(flightlin.InputError) as e:
        flightlin.default_aircraft().linearize(speed=50.0)
    assert str(e.value) == cli.error("linearize", NAVION, "--speed", "50")
    with pytest.raises(flightlin.InputError) as e:
        flightlin.default_aircraft().modes(speed=50.0)
    assert str(e.value) == cli.error("modes", NAVION, "--speed", "50")
    with pytest.raises(flightlin.InputError) as e:
        flightlin.load(TRAINER).linearize()
    assert str(e.value) == cli.error("linearize", TRAINER)
    assert e.value.field == "--speed"
    with pytest.raises(flightlin.InputError):
        flightlin.default_aircraft().trim(50.0, 0.0)
    with pytest.raises(flightlin.InputError):
        flightlin.default_aircraft().sweep((30, 60, 3), (0, 1000, 2))
    with pytest.raises(flightlin.InputError):
        flightlin.load(TRAINER).linearize(60.0, 0.0, twelve_state=True, outputs=["Va"])


def test_input_error_names():
    ac = flightlin.default_aircraft()
    with pytest.raises(flightlin.InputError, match="did you mean `alpha`"):
        ac.linearize(outputs=["alpah"])
    with pytest.raises(flightlin.InputError, match="no output `bogus`"):
        ac.tf("bogus", "de")
    with pytest.raises(flightlin.InputError):
        ac.tf("q", "flaps")


def test_out_of_range(cli):
    ac = flightlin.load(TRAINER)
    for kw, opts in [
        ({"speed": -5.0}, ["--speed", "-5"]),
        ({"speed": 60.0, "altitude": 30000.0}, ["--speed", "60", "--altitude", "30000"]),
        ({"speed": 60.0, "bank": math.pi / 2}, ["--speed", "60", "--bank", repr(math.pi / 2)]),
    ]:
        with pytest.raises(flightlin.OutOfRangeError) as e:
            ac.linearize(**kw)
        assert str(e.value) == cli.error("linearize", TRAINER, *opts)
    with pytest.raises(flightlin.OutOfRangeError) as e:
        ac.trim(10.0, 0.0)  # more thrust than there is
    assert str(e.value) == cli.error("trim", TRAINER, "--speed", "10")
    assert e.value.field == "dT" and e.value.value > 1


def test_trim_not_converged(cli):
    with pytest.raises(flightlin.TrimNotConvergedError) as e:
        flightlin.load(TRAINER).trim(60.0, 0.0, sideslip=1.4)
    assert str(e.value) == cli.error("trim", TRAINER, "--speed", "60", "--sideslip", "1.4")
    assert e.value.iterations > 0 and e.value.residual > 1e-9
    assert e.value.worst_equation


def test_singular_mass(cli, tmp_path):
    # CZ_alphadot = 2 m V^2 / (qbar S c): m - qbar S c CZ_alphadot / (2 V^2),
    # the W' pivot of M, vanishes (the added mass cancels the mass)
    m, rho, v, s, c = 1247.3790175, 1.225055451320627, 53.6448, 17.09415936, 1.73736
    cz = 2.0 * m * v * v / (0.5 * rho * v * v * s * c)
    bad = navion_with(tmp_path, "singular.toml", "CZ_alphadot = 0.0", f"CZ_alphadot = {cz!r}")
    ac = flightlin.load(bad)
    with pytest.raises(flightlin.SingularMassError) as e:
        ac.linearize()
    # the command line names the file first
    assert str(e.value) == cli.error("linearize", bad)
    assert "alpha-dot" in e.value.condition and e.value.cond > 1e14


def test_euler_singularity(cli, tmp_path):
    # a trainer with thrust to climb vertically and no lift at zero alpha:
    # a climb at gamma within 1e-9 rad of 90 deg has theta there too
    text = (flightlin_repo() / TRAINER).read_text()
    for old, new in [("Tmax = 2500.0", "Tmax = 1.0e6"), ("const = 0.25", "const = 0.0"), ("const = 0.04", "const = 0.0")]:
        assert old in text
        text = text.replace(old, new, 1)
    rocket = tmp_path / "rocket.toml"
    rocket.write_text(text)
    gamma = math.pi / 2 - 1e-9
    with pytest.raises(flightlin.EulerSingularityError) as e:
        flightlin.load(rocket).trim(60.0, 0.0, gamma=gamma)
    assert str(e.value) == cli.error("trim", rocket, "--speed", "60", "--gamma", repr(gamma))
    assert abs(e.value.cos_theta) < 1e-8
    assert e.value.theta == pytest.approx(math.pi / 2, abs=1e-7)


def test_mismatch(cli, repo):
    hand = repo / "hand" / "chapter_longitudinal.toml"
    with pytest.raises(flightlin.MismatchError) as e:
        flightlin.verify(hand, raise_on_mismatch=True)
    r = cli.run("verify", "--hand", hand)
    assert r.returncode == 1
    # the report is the command line's (its standard output)
    assert e.value.report == r.stdout
    assert str(e.value).startswith("hand linearization differs from the exact one:\n")
