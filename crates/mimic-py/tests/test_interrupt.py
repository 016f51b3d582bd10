"""Ctrl-C on every long call: each runs in a subprocess that sends itself SIGINT while the
call works; the call must raise KeyboardInterrupt (never a panic) within a fraction of a
second, keep what it finished (a sweep's rows) and leave no temporary folder behind."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

CHILD = Path(__file__).with_name("ctrl_c_child.py")

# Generous against a busy machine: the calls look at the flag every few milliseconds.
STOPS_WITHIN_S = 1.0


def interrupted(call, delay_s, tmp_path):
    env = dict(os.environ, TMPDIR=str(tmp_path))
    p = subprocess.run([sys.executable, str(CHILD), call, str(delay_s)], capture_output=True,
                       text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "PanicException" not in p.stderr and "panicked" not in p.stderr, p.stderr
    said = json.loads(p.stdout.strip().splitlines()[-1])
    assert "finished" not in said, f"{call} finished before the interrupt: make it longer"
    assert said["stopped_after_s"] < STOPS_WITHIN_S, said
    assert list(tmp_path.iterdir()) == [], "a temporary folder was left behind"
    return said


@pytest.mark.parametrize("call", ["simulate", "observe_many", "run", "calibrate", "durations", "sweep_teacher"])
def test_a_long_call_stops_on_ctrl_c(call, tmp_path):
    interrupted(call, 1.0, tmp_path)


def test_an_interrupted_sweep_keeps_its_finished_rows(tmp_path):
    said = interrupted("sweep", 3.0, tmp_path)
    rows = said["rows"]
    assert rows, "no row finished in 3 s"
    assert len(rows) < 200_000
    assert {r["n"] for r in rows} <= {3, 13}
    assert all(r["wiring_correct"] in (True, False) for r in rows)
