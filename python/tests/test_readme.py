"""The README's Python example runs as written (in the repository's root,
matplotlib's Agg backend). Without matplotlib only its plotting part, from
`import matplotlib` on, is left out, and the test says so; with
FLIGHTLIN_REQUIRE_OPTIONAL=1 (.ci/run) a missing matplotlib fails it."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys

import pytest

import flightlin
from conftest import REPO, need

need("control")

CHECK = """
import json as _json
import matplotlib.pyplot as _plt
_fig = _plt.gcf()
_fig.savefig({out!r})
print("FIGURE " + _json.dumps([[len(l.get_xdata()) for l in ax.get_lines()] for ax in _fig.axes]))
"""


def readme_example() -> str:
    text = (REPO / "README.md").read_text()
    section = text.split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"^```python\n(.*?)^```$", section, flags=re.S | re.M)
    assert len(blocks) == 1, "the README's Python section has one python block"
    return blocks[0]


def run(code: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, "-c", code], cwd=REPO, env=env, capture_output=True, text=True, timeout=300)


def test_readme_example_runs(tmp_path):
    code = readme_example()
    try:
        import matplotlib  # noqa: F401

        plotting = True
    except ImportError:
        if os.environ.get("FLIGHTLIN_REQUIRE_OPTIONAL") == "1":
            pytest.fail("matplotlib is required here (FLIGHTLIN_REQUIRE_OPTIONAL=1)")
        plotting = False
    if plotting:
        out = tmp_path / "readme.png"
        r = run(code + CHECK.format(out=str(out)))
    else:
        head = code.split("\nimport matplotlib", 1)[0]
        assert head != code, "the plotting part starts with `import matplotlib`"
        print("matplotlib is not installed: the README example ran without its plotting part")
        r = run(head)
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    # what it prints first is the trim's alpha and elevator
    t = flightlin.load(REPO / "aircraft" / "trainer.toml").trim(60.0, 1000.0)
    assert lines[0] == f"{t.alpha!r} {t.controls['de']!r}"
    if plotting:
        fig = json.loads(lines[-1].removeprefix("FIGURE "))
        # two panels: two step responses of equal length, and the nine poles
        assert len(fig) == 2
        assert len(fig[0]) == 2 and fig[0][0] == fig[0][1] > 10
        assert fig[1] == [9]
        assert out.stat().st_size > 1000
