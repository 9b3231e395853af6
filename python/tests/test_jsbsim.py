"""JSBSim aircraft (.xml) through `flightlin.load(path, set=, jsbsim_root=)`:
the hand-written mini aircraft of tests/data/jsbsim (its root found from its
place, ROOT/aircraft/mini/mini.xml), trimmed and linearized, equal bit for
bit to the command line's `trim` and `linearize` of the same file; `set` as
`--set`, `jsbsim_root` as `--jsbsim-root`; the arguments' errors. And, when the jsbsim package is
installed, its 737 with its flaps held and from a copy outside the tree."""

from __future__ import annotations

import math
import os
import shutil
import subprocess
from pathlib import Path

import pytest

import flightlin
from conftest import REPO, assert_bits, assert_complex_bits

MINI = "tests/data/jsbsim/aircraft/mini/mini.xml"
TRAINER = "aircraft/trainer.toml"
JSBSIM_INPUTS = ["thrust-input-N", "fcs/elevator-cmd-norm", "fcs/aileron-cmd-norm", "fcs/rudder-cmd-norm"]
LEVEL = ["--speed", "60", "--altitude", "500"]


def check_trim(t, js):
    """A Trim equal to `flightlin trim --format json` (or the JSON's "trim")."""
    st = dict(js["state"])
    assert t.alpha == st.pop("alpha")
    assert t.beta == st.pop("beta")
    assert t.airspeed == st.pop("airspeed")
    assert t.state == st
    assert t.controls == js["controls"]
    assert t.iterations == js["iterations"]
    assert t.max_residual == js["max_residual"]
    assert t.residuals == js["residual"]
    assert t.controls_at_limit == js["controls_at_limit"]
    assert t.reference == js["reference"]
    assert t.condition == js["condition"]
    assert t.altitude == js["altitude"] and t.rho == js["rho"]


def check_linearization(lin, js):
    """A Linearization equal to `flightlin linearize --format json`."""
    assert lin.aircraft == js["aircraft"]
    for name in ["full", "longitudinal", "lateral"]:
        sys = getattr(lin, name)
        if name not in js:
            assert sys is None, name
            continue
        j = js[name]
        assert sys.states == j["states"] and sys.inputs == j["inputs"], name
        for k in "MKUAB":
            assert_bits(getattr(sys, k), j[k], f"{name}.{k}")
        assert_complex_bits(sys.eigenvalues, j["eigenvalues"], f"{name}.eigenvalues")
    assert lin.max_coupling == js["max_coupling"]
    check_trim(lin.trim, js["trim"])


def test_mini_loads_as_a_nonlinear_aircraft():
    ac = flightlin.load(MINI)
    assert ac.kind == "nonlinear" and ac.name == "mini"
    assert ac.source == MINI
    # a pathlib path and an absolute one too
    assert flightlin.load(REPO / MINI).name == "mini"


def test_trim_equals_the_command_line_with_jsbsim_input_names(cli):
    t = flightlin.load(MINI).trim(60.0, 500.0)
    js = cli.json("trim", MINI, *LEVEL)
    check_trim(t, js)
    # JSBSim's names, in the model's order (dT, de, da, dr)
    assert list(t.controls) == JSBSIM_INPUTS
    assert t.controls["thrust-input-N"] > 0
    assert -1 < t.controls["fcs/elevator-cmd-norm"] < 0
    assert t.max_residual < 1e-12
    # the text view, with the import's notes, is the command line's
    assert str(t) == cli.ok("trim", MINI, *LEVEL)
    assert "fcs/elevator-cmd-norm" in str(t) and "Note: thrust is an input" in str(t)


def test_linearize_equals_the_command_line(cli):
    ac = flightlin.load(MINI)
    lin = ac.linearize(60.0, 500.0)
    check_linearization(lin, cli.json("linearize", MINI, *LEVEL))
    # the trim's linearization is the aircraft's
    again = ac.trim(60.0, 500.0).linearize()
    for k in "MKUAB":
        assert_bits(getattr(again, k), getattr(lin, k), k)
    # the modes too (the mini has a short period)
    names = [m.name for m in ac.modes(60.0, 500.0)]
    assert "short period" in names
    assert [m["name"] for g in ("longitudinal", "lateral") for m in cli.json("modes", MINI, *LEVEL)[g]] == names


# properties the mini aircraft reads: held, they change the trim exactly as
# --set does
SETS = [
    {"aero/cl-squared": 0.1},
    {"metrics/cbarw-ft": 6.0},
    {"aero/cl-squared": 0.1, "metrics/cbarw-ft": 6},
]


@pytest.mark.parametrize("held", SETS, ids=[" ".join(f"{k}={v}" for k, v in s.items()) for s in SETS])
def test_set_holds_properties_as_the_command_line(cli, held):
    opts = [a for k, v in held.items() for a in ("--set", f"{k}={v!r}")]
    ac = flightlin.load(MINI, set=held)
    t = ac.trim(60.0, 500.0)
    check_trim(t, cli.json("trim", MINI, *LEVEL, *opts))
    assert str(t) == cli.ok("trim", MINI, *LEVEL, *opts)
    check_linearization(ac.linearize(60.0, 500.0), cli.json("linearize", MINI, *LEVEL, *opts))
    # and it is not the trim without them
    plain = flightlin.load(MINI).trim(60.0, 500.0)
    assert t.controls != plain.controls


def test_set_positional_and_an_int_value(cli):
    t = flightlin.load(MINI, {"metrics/cbarw-ft": 6}).trim(60.0, 500.0)
    check_trim(t, cli.json("trim", MINI, *LEVEL, "--set", "metrics/cbarw-ft=6"))
    # an empty dict holds nothing
    check_trim(flightlin.load(MINI, set={}).trim(60.0, 500.0), cli.json("trim", MINI, *LEVEL))


def test_set_of_a_property_the_aircraft_does_not_have_names_it(cli):
    for name in ["fcs/no-such", "fcs/flap-cmd-norm"]:
        with pytest.raises(flightlin.Error) as e:
            flightlin.load(MINI, set={name: 1.0})
        assert name in str(e.value)
        assert str(e.value) == cli.error("trim", MINI, *LEVEL, "--set", f"{name}=1")
        assert isinstance(e.value, flightlin.InvalidParameterError)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_set_values_must_be_finite(value):
    with pytest.raises(flightlin.InputError) as e:
        flightlin.load(MINI, set={"aero/cl-squared": value})
    assert e.value.field == "set"
    assert "aero/cl-squared" in str(e.value) and "finite" in str(e.value)


def test_set_names_must_not_be_empty_and_types_are_checked():
    with pytest.raises(flightlin.InputError) as e:
        flightlin.load(MINI, set={"  ": 1.0})
    assert e.value.field == "set"
    with pytest.raises(TypeError):
        flightlin.load(MINI, set={"aero/cl-squared": "0.1"})
    with pytest.raises(TypeError):
        flightlin.load(MINI, set={1: 0.1})
    with pytest.raises(TypeError):
        flightlin.load(MINI, set=[("aero/cl-squared", 0.1)])


@pytest.mark.parametrize("path", [TRAINER, "aircraft/navion.toml", "aircraft/navion.json"])
def test_set_and_jsbsim_root_are_refused_for_other_files(path, tmp_path):
    for kw, arg in [({"set": {"aero/cl-squared": 0.1}}, "set"), ({"jsbsim_root": tmp_path}, "jsbsim_root")]:
        with pytest.raises(flightlin.InputError) as e:
            flightlin.load(path, **kw)
        assert e.value.field == arg
        assert arg in str(e.value) and path in str(e.value)
        assert isinstance(e.value, ValueError)
    # None is not given
    assert flightlin.load(path, set=None, jsbsim_root=None).source == path


def test_jsbsim_root_finds_the_includes_as_the_command_line(cli, tmp_path):
    """The mini aircraft outside a JSBSim tree, its flight control and
    engine files in a root's systems/ and engine/: found with jsbsim_root
    (as --jsbsim-root), a FileError naming the include without."""
    src = REPO / "tests/data/jsbsim/aircraft/mini"
    root = tmp_path / "root"
    (root / "systems").mkdir(parents=True)
    (root / "engine").mkdir()
    shutil.copy(src / "Systems/fcs.xml", root / "systems/fcs.xml")
    for f in ["jet.xml", "direct.xml"]:
        shutil.copy(src / "Engines" / f, root / "engine" / f)
    plane = tmp_path / "elsewhere" / "mini.xml"
    plane.parent.mkdir()
    shutil.copy(src / "mini.xml", plane)

    with pytest.raises(flightlin.FileError) as e:
        flightlin.load(plane)
    assert "not found" in str(e.value) and "jet" in str(e.value)
    assert str(e.value) == cli.error("trim", plane, *LEVEL)

    for r in [root, str(root)]:
        t = flightlin.load(plane, jsbsim_root=r).trim(60.0, 500.0)
        check_trim(t, cli.json("trim", plane, *LEVEL, "--jsbsim-root", root))
    # the same aircraft as in its own tree
    assert t.controls == flightlin.load(MINI).trim(60.0, 500.0).controls
    # both arguments together
    t = flightlin.load(plane, set={"aero/cl-squared": 0.1}, jsbsim_root=root).trim(60.0, 500.0)
    check_trim(
        t, cli.json("trim", plane, *LEVEL, "--jsbsim-root", root, "--set", "aero/cl-squared=0.1")
    )


def test_a_broken_file_is_a_file_error_as_the_command_line(cli, tmp_path):
    d = tmp_path / "aircraft" / "bad"
    shutil.copytree(REPO / "tests/data/jsbsim/aircraft/mini", d)
    bad = d / "bad.xml"
    (d / "mini.xml").rename(bad)
    bad.write_text(bad.read_text().replace("</metrics>", "<metrics>"))
    with pytest.raises(flightlin.FileError) as e:
        flightlin.load(bad)
    assert "malformed XML" in str(e.value)
    assert e.value.path == str(bad)
    assert str(e.value) == cli.error("trim", bad, *LEVEL)


def jsbsim_root():
    """The root of the jsbsim package's aircraft (importable here, or by the
    `python3` on PATH), or skip: the package is not a dependency of these
    tests (.ci/run's JSBSim step installs it in its own environment)."""
    try:
        import jsbsim  # noqa: PLC0415

        return Path(jsbsim.get_default_root_dir())
    except ImportError:
        pass
    exe = shutil.which("python3")
    if exe:
        r = subprocess.run(
            [exe, "-c", "import jsbsim; print(jsbsim.get_default_root_dir())"],
            capture_output=True,
            text=True,
            timeout=60,
        )
        if r.returncode == 0 and (Path(r.stdout.strip()) / "aircraft/737/737.xml").is_file():
            return Path(r.stdout.strip())
    if os.environ.get("FLIGHTLIN_REQUIRE_OPTIONAL") == "1":
        pytest.fail("the jsbsim package is required here (FLIGHTLIN_REQUIRE_OPTIONAL=1) but is not installed")
    pytest.skip("the jsbsim package (pip install jsbsim) is not installed")


def test_the_737_of_the_jsbsim_package_with_flaps_and_a_root(cli, tmp_path):
    root = jsbsim_root()
    b737 = root / "aircraft/737/737.xml"
    cond = ["--speed", "120", "--altitude", "3000"]
    trims = []
    for flap in [0.0, 0.5]:
        t = flightlin.load(b737, set={"fcs/flap-cmd-norm": flap}).trim(120.0, 3000.0)
        check_trim(t, cli.json("trim", b737, *cond, "--set", f"fcs/flap-cmd-norm={flap}"))
        trims.append(t)
    assert list(trims[0].controls) == JSBSIM_INPUTS
    # the flaps change the trim (less elevator, more thrust)
    assert trims[1].controls["fcs/elevator-cmd-norm"] > trims[0].controls["fcs/elevator-cmd-norm"]
    assert trims[1].controls["thrust-input-N"] > trims[0].controls["thrust-input-N"]
    # a copy outside the tree finds its engines with jsbsim_root only
    copy = tmp_path / "737"
    shutil.copytree(b737.parent, copy)
    with pytest.raises(flightlin.FileError) as e:
        flightlin.load(copy / "737.xml")
    assert "CFM56" in str(e.value)
    t = flightlin.load(copy / "737.xml", jsbsim_root=root).trim(120.0, 3000.0)
    check_trim(t, cli.json("trim", copy / "737.xml", *cond, "--jsbsim-root", root))
