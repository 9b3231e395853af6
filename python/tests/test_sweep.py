"""Aircraft.sweep(): the columns of `flightlin sweep`'s CSV, the same values
(a 10 x 10 grid with failed points), with the GIL released, stopped by
Ctrl-C with KeyboardInterrupt."""

from __future__ import annotations

import csv
import io
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import flightlin
from conftest import REPO, assert_bits, need

TRAINER = "aircraft/trainer.toml"


def cli_sweep(cli, speed, altitude, *extra):
    text = cli.ok("sweep", TRAINER, "--speed", speed, "--altitude", altitude, *extra)
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], rows[1:]


def check_equal(result, header, rows):
    assert list(result) == header
    n = len(rows)
    for j, name in enumerate(header):
        col = result[name]
        assert isinstance(col, np.ndarray) and col.shape == (n,), name
        cells = [r[j] for r in rows]
        if name in ("status", "reason"):
            # (the CSV quotes the reason, with its double quotes made single)
            assert [s.replace('"', "'") for s in col] == cells, name
        elif name == "iterations":
            assert col.dtype == np.int64
            assert col.tolist() == [int(c) if c else -1 for c in cells]
        else:
            assert col.dtype == np.float64, name
            assert_bits(col, [float(c) if c else np.nan for c in cells], name)


@pytest.mark.parametrize("cold", [False, True])
def test_ten_by_ten_equals_the_cli_csv(cli, cold):
    ac = flightlin.load(TRAINER)
    result = ac.sweep((10.0, 90.0, 10), (0.0, 4000.0, 10), cold=cold)
    header, rows = cli_sweep(cli, "10:90:10", "0:4000:10", *(["--cold"] if cold else []))
    assert len(rows) == 100
    check_equal(result, header, rows)
    status = result["status"]
    # below the minimum speed the trim fails, and the sweep goes on
    assert 0 < (status == "failed").sum() < 100
    failed = status == "failed"
    assert np.isnan(result["alpha"][failed]).all() and (result["iterations"][failed] == -1).all()
    assert all(r for r in result["reason"][failed]) and not any(result["reason"][~failed])


def test_ranges_and_single_values(cli):
    ac = flightlin.load(TRAINER)
    r = ac.sweep(60, [0, 3000, 4])
    header, rows = cli_sweep(cli, "60", "0:3000:4")
    check_equal(r, header, rows)
    assert r["altitude"].tolist() == [0.0, 1000.0, 2000.0, 3000.0]


def test_bad_ranges_are_input_errors_with_the_cli_message(cli):
    ac = flightlin.load(TRAINER)
    for speed, alt, s_opt, a_opt in [
        ((90.0, 30.0, 5), (0.0, 1000.0, 2), "90.0:30.0:5", "0.0:1000.0:2"),  # inverted
        ((0.0, 60.0, 5), (0.0, 1000.0, 2), "0.0:60.0:5", "0.0:1000.0:2"),  # not positive
        ((30.0, 60.0, 0), (0.0, 1000.0, 2), "30.0:60.0:0", "0.0:1000.0:2"),  # empty
        ((30.0, 60.0, 5), (0.0, 30000.0, 2), "30.0:60.0:5", "0.0:30000.0:2"),  # above the ISA
    ]:
        with pytest.raises(flightlin.InputError) as e:
            ac.sweep(speed, alt)
        assert str(e.value) == cli.error("sweep", TRAINER, "--speed", s_opt, "--altitude", a_opt)
    for bad in [(30.0, 60.0), "30:60:5", (30.0, 60.0, 2.5), (30.0, 60.0, -1), None]:
        with pytest.raises(flightlin.InputError):
            ac.sweep(bad, (0.0, 1000.0, 2))


def test_to_pandas():
    need("pandas")
    r = flightlin.load(TRAINER).sweep((40.0, 60.0, 3), (0.0, 1000.0, 2))
    df = flightlin.to_pandas(r)
    assert list(df.columns) == list(r) and len(df) == 6
    assert (df["speed"].to_numpy() == r["speed"]).all()
    with pytest.raises(flightlin.InputError):
        flightlin.to_pandas([1, 2, 3])


def test_the_gil_is_released():
    """Another Python thread runs while a sweep computes."""
    ac = flightlin.load(TRAINER)
    ticks = 0
    done = threading.Event()

    def count():
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    try:
        t0 = time.perf_counter()
        before = ticks
        # 60,000 failing points: about 0.25 s on an idle 2-core machine (the
        # call must last long enough for the other thread to tick)
        ac.sweep((1.0, 5.0, 120), (0.0, 20000.0, 500), cold=True)
        elapsed = time.perf_counter() - t0
        during = ticks - before
    finally:
        done.set()
        t.join()
    assert elapsed > 0.05
    # a thread blocked by the GIL for the whole call would tick once or
    # twice; released, it ticks about once a millisecond (here: at least
    # one tick per 10 ms, for a loaded machine)
    assert during >= max(5, elapsed / 0.01), (during, elapsed)


INTERRUPTED = textwrap.dedent(
    """
    import sys, time
    import flightlin
    ac = flightlin.load("aircraft/trainer.toml")
    print("start", flush=True)
    try:
        # 2 million points that fail (below the minimum speed): a minute and more
        ac.sweep((1.0, 5.0, 2000), (0.0, 20000.0, 1000), cold=True)
    except KeyboardInterrupt as e:
        c = e.__cause__
        print("KeyboardInterrupt", type(c).__name__, isinstance(c, flightlin.Error), str(c), flush=True)
        sys.exit(3)
    print("finished", flush=True)
    """
)


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to a child process is POSIX")
def test_ctrl_c_stops_a_sweep_within_a_second():
    p = subprocess.Popen(
        [sys.executable, "-c", INTERRUPTED],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert p.stdout.readline().strip() == "start"
        time.sleep(1.0)  # well into the sweep
        assert p.poll() is None, "the sweep ended on its own"
        t0 = time.perf_counter()
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=10)
        elapsed = time.perf_counter() - t0
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert p.returncode == 3, (out, err)
    assert elapsed < 1.0, f"the sweep took {elapsed:.2f} s to stop"
    words = out.split()
    assert words[:3] == ["KeyboardInterrupt", "Interrupted", "True"], out
    msg = out.split("True ", 1)[1]
    assert msg.startswith("interrupted (SIGINT): the sweep stopped after ")
    done, total = msg.split("after ")[1].split(" points")[0].split(" of ")
    assert 0 < int(done) < int(total) == 2_000_000
