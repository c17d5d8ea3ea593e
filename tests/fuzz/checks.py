"""The promise every fuzzed run must keep: exit 0 with finite JSON on stdout, or exit 2 with
one error line on stderr; never a traceback, a warning or an over-long run."""

from __future__ import annotations

import json
import re
import signal

from tests.clihelp import run
from tests.fuzz.mutations import RUNS, TIME_LIMIT_S


class TimeLimit(Exception):  # noqa: N818 (not an OSError: the CLI must not catch it)
    pass


def _alarm(signum, frame):
    raise TimeLimit(f"a fuzzed run took longer than {TIME_LIMIT_S} s")


def _refuse(token: str):
    raise ValueError(f"non-finite number {token} in the JSON output")


def run_checked(capsys, argv: list[str], test: str, klass: str) -> int:
    """Run ``magsus argv`` in-process and check the promise; count it in ``RUNS``."""
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(TIME_LIMIT_S)
    try:
        rc, out, err = run(capsys, argv)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    RUNS[(test, klass, rc)] += 1
    assert "Traceback" not in out + err, (argv, err[-2000:])
    assert rc in (0, 2), (argv, rc, err[-2000:])
    if rc == 0:
        json.loads(out, parse_constant=_refuse)
    else:
        lines = [ln for ln in err.strip().splitlines() if ln.strip()]
        if lines and lines[0].startswith("usage:"):  # argparse: usage, then one error line
            lines = [ln for ln in lines if re.match(r"magsus( \S+)?: error: ", ln)]
        assert len(lines) == 1 and "error:" in lines[0], (argv, err[-2000:])
        assert out == "", (argv, out[-500:])
    return rc
