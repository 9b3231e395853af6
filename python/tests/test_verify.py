"""verify(): the mismatches `flightlin verify --hand` reports, from a path or
a dict in the hand-file form."""

from __future__ import annotations

import re

import pytest

import flightlin
from conftest import need

tomllib = need("tomllib")

# the command line's report: a head line per differing entry (its exact
# decision, the errata tag), then its exact formula and difference, then the
# random-point line with the conditions and one sample
HEAD = re.compile(
    r'^  \w+\[\w+\]\[\w+\] = (\w)\[(\d+)\]\[(\d+)\] \((\w+) row, (\w+) column\) = "(.*)": '
    r"[^\[]*?(?:  \[(.*)\])?$"
)
RANDOM = re.compile(r"^    random points: differ (.*) ; e\.g\. yours (\S+), exact (\S+)$")


def cli_mismatches(cli, hand):
    r = cli.run("verify", "--hand", hand)
    found = []
    for line in r.stdout.splitlines()[1:]:
        if (h := HEAD.match(line)):
            g = list(h.groups())
            found.append(g[:6] + [None, None, None] + g[6:])
        elif (m := RANDOM.match(line)):
            assert found, r.stdout
            found[-1][6:9] = m.groups()
    assert found and all(f[6] is not None for f in found), r.stdout
    return r.returncode, [tuple(f) for f in found]


def test_chapter_hand_file_equals_the_command_line(cli, repo):
    hand = repo / "hand" / "chapter_longitudinal.toml"
    found = flightlin.verify(hand)
    status, expected = cli_mismatches(cli, hand)
    assert status == 1 and len(found) == len(expected) == 4
    for m, (mat, row, col, rn, cn, text, conds, yours, exact, errata) in zip(found, expected):
        assert (m.matrix, m.row, m.col, m.row_name, m.col_name, m.text) == (mat, int(row), int(col), rn, cn, text)
        assert "; ".join(m.conditions) == conds
        # the command line prints 11 significant digits
        assert f"{m.hand:.10e}".replace("e+0", "e").replace("e-0", "e-") == yours
        assert f"{m.exact:.10e}".replace("e+0", "e").replace("e-0", "e-") == exact
        assert m.errata == (errata.split(", ") if errata else [])
    assert [m.errata for m in found] == [["E1"], ["E6"], ["E6"], ["E6"]]


def test_a_dict_is_the_file(repo):
    path = repo / "hand" / "chapter_lateral.toml"
    hand = tomllib.loads(path.read_text())
    by_path = flightlin.verify(path)
    by_dict = flightlin.verify(hand)
    assert by_path, "the chapter's lateral form has errata"
    key = lambda m: (m.matrix, m.row, m.col, m.text, m.hand, m.exact, tuple(m.conditions), tuple(m.errata))
    assert [key(m) for m in by_dict] == [key(m) for m in by_path]


def test_the_errata_table_corrects_the_longitudinal_form(repo):
    """With E1 and E6 corrected as docs/errata.md writes them, the printed
    longitudinal form is exact wherever verify tests it."""
    hand = tomllib.loads((repo / "hand" / "chapter_longitudinal.toml").read_text())
    hand["K"][1][2] = "-c1*CZ_q - m1*U0/Vref"  # E1
    for row, entry in enumerate(["m1 - c1*CX_udot", "-c1*CZ_udot", "-c1*Cm_udot"]):  # E6
        hand["M"][row][0] = entry
    assert flightlin.verify(hand) == []
    # and one wrong entry is found, alone
    hand["K"][2][1] = "-Cm_alpha + 0.01"
    (m,) = flightlin.verify(hand, samples=5)
    assert (m.matrix, m.row_name, m.col_name) == ("K", "M", "alpha")
    assert m.hand - m.exact == pytest.approx(0.01, rel=1e-9)


def test_bad_hands(tmp_path):
    with pytest.raises(flightlin.FileError):
        flightlin.verify(tmp_path / "missing.toml")
    with pytest.raises(flightlin.FileError, match="missing entry"):
        flightlin.verify({"form": "longitudinal", "K[1][2]": "-c1*CZ_q"})
    with pytest.raises(flightlin.InputError):
        flightlin.verify({"form": "longitudinal", "K": object()})
    with pytest.raises(flightlin.InputError):
        flightlin.verify(42)
