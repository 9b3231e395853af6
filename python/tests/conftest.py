"""Shared fixtures: the repository, the ``flightlin`` binary (the second path
every number is checked against) and helpers to run it.

The binary is ``$FLIGHTLIN_BIN`` when set (``.ci/run`` sets it to the one
``cargo test --release`` built), else ``target/release/flightlin`` of the
repository (or of ``$CARGO_TARGET_DIR``). Without one the tests that need
it fail, saying how to build it: they are not skipped.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]


def _binary() -> Path | None:
    env = os.environ.get("FLIGHTLIN_BIN")
    if env:
        return Path(env)
    candidates = [REPO / "target" / "release" / "flightlin"]
    if os.environ.get("CARGO_TARGET_DIR"):
        candidates.insert(0, Path(os.environ["CARGO_TARGET_DIR"]) / "release" / "flightlin")
    for c in candidates:
        if c.is_file():
            return c
    return None


@pytest.fixture(scope="session")
def repo() -> Path:
    return REPO


@pytest.fixture(scope="session")
def flightlin_bin() -> Path:
    b = _binary()
    if b is None or not b.is_file():
        pytest.fail(
            "the flightlin binary was not found: build it with `cargo build --release` "
            "or set FLIGHTLIN_BIN to its path"
        )
    return b


class Cli:
    """Runs the binary in the repository's root."""

    def __init__(self, binary: Path):
        self.binary = binary

    def run(self, *args: str) -> subprocess.CompletedProcess:
        return subprocess.run(
            [str(self.binary), *map(str, args)],
            cwd=REPO,
            capture_output=True,
            text=True,
            timeout=300,
        )

    def ok(self, *args: str) -> str:
        r = self.run(*args)
        assert r.returncode == 0, f"flightlin {' '.join(map(str, args))}: {r.stderr}"
        return r.stdout

    def json(self, *args: str):
        return json.loads(self.ok(*args, "--format", "json"))

    def error(self, *args: str) -> str:
        """The message of a failing command (what follows `flightlin: error: `)."""
        r = self.run(*args)
        assert r.returncode != 0, f"flightlin {' '.join(map(str, args))} succeeded"
        prefix = "flightlin: error: "
        assert r.stderr.startswith(prefix), r.stderr
        return r.stderr[len(prefix) :].rstrip("\n")


@pytest.fixture(scope="session")
def cli(flightlin_bin: Path) -> Cli:
    return Cli(flightlin_bin)


def bits(x) -> np.ndarray:
    """The IEEE bits of a float64 array (so that -0.0 differs from 0.0)."""
    return np.ascontiguousarray(np.asarray(x, dtype=np.float64)).view(np.uint64)


def assert_bits(actual, expected, what: str = "") -> None:
    """Equal bit for bit, shape included."""
    a = np.asarray(actual, dtype=np.float64)
    e = np.asarray(expected, dtype=np.float64)
    assert a.shape == e.shape, f"{what}: shape {a.shape} != {e.shape}"
    diff = bits(a) != bits(e)
    assert not diff.any(), f"{what}: differs at {np.argwhere(diff).tolist()[:5]}: {a[diff][:5]} vs {e[diff][:5]}"


def assert_complex_bits(actual, pairs, what: str = "") -> None:
    """A complex128 array equal bit for bit to the JSON's [[re, im], ...]."""
    a = np.asarray(actual)
    assert a.dtype == np.complex128, f"{what}: dtype {a.dtype}"
    e = np.asarray(pairs, dtype=np.float64).reshape(-1, 2)
    assert_bits(a.real, e[:, 0], what + " (re)")
    assert_bits(a.imag, e[:, 1], what + " (im)")


def need(module: str):
    """Import an optional module (python-control, matplotlib, pandas), or
    skip the test with the reason; with FLIGHTLIN_REQUIRE_OPTIONAL=1 (as
    .ci/run sets it, having installed them) a missing one fails instead."""
    try:
        return __import__(module)
    except ImportError as e:
        if os.environ.get("FLIGHTLIN_REQUIRE_OPTIONAL") == "1":
            pytest.fail(f"{module} is required here (FLIGHTLIN_REQUIRE_OPTIONAL=1) but cannot be imported: {e}")
        pytest.skip(f"{module} is not installed (pip install {module})", allow_module_level=True)
