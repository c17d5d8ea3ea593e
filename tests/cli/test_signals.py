"""Signals stop a run cleanly: SIGINT (Ctrl-C) and SIGTERM to the magsus process during the work
of worker processes end the process and every worker within 1 s, with exit status 130 / 143,
one line on stderr and no traceback."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.skipif(
    not Path("/proc/self/stat").exists(), reason="counts processes through /proc (Linux)"
)


def _session(sid: int) -> list[int]:
    """PIDs of the live processes of session ``sid``."""
    out = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            stat = (d / "stat").read_text()
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2 :].split()
        if int(fields[3]) == sid and fields[0] != "Z":
            out.append(int(d.name))
    return out


def _children(pid: int) -> list[int]:
    out = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                stat = (d / "stat").read_text()
            except OSError:
                continue
            if int(stat[stat.rindex(")") + 2 :].split()[1]) == pid:
                out.append(int(d.name))
    return out


@pytest.mark.slow
@pytest.mark.parametrize("sig, status", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
@pytest.mark.parametrize(
    "argv",
    [
        ["bearing", "--system", "sym8", "--faults", "--max-failed", "2", "--fault-workers", "2"],
        ["rotor", "--system", "four-magnet", "--speed", "2500", "--basin", "40", "--workers", "2"],
    ],
    ids=["faults", "basin"],
)
def test_signal_stops_every_process_within_a_second(argv, sig, status):
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen(
        [sys.executable, "-m", "magsus", *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + 60
        while len(_children(proc.pid)) < 2 and proc.poll() is None:
            assert time.monotonic() < deadline, "the workers never started"
            time.sleep(0.05)
        assert proc.poll() is None, "the run ended before it could be interrupted"
        time.sleep(0.5)  # let the workers take up tasks
        t0 = time.monotonic()
        os.kill(proc.pid, sig)
        proc.wait(timeout=10)
        while _session(proc.pid) and time.monotonic() - t0 < 5:
            time.sleep(0.02)
        elapsed = time.monotonic() - t0
        left = _session(proc.pid)
        err = proc.stderr.read()
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    assert proc.returncode == status, err
    assert left == [], f"processes still running: {left}"
    assert elapsed < 1.0, f"took {elapsed:.2f} s"
    assert "Traceback" not in err and err.strip() in ("interrupted", "terminated"), err
