"""The command line: help, version, and bad input giving one message and exit status 2."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from magsus import __version__
from magsus.cli import main
from tests.clihelp import has, run_bad


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert __version__ in capsys.readouterr().out


def test_help_lists_report(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    assert "report" in out


def test_module_entry_point_runs():
    import magsus

    env = dict(os.environ, PYTHONPATH=str(Path(magsus.__file__).parents[1]))
    r = subprocess.run(
        [sys.executable, "-m", "magsus", "--version"], capture_output=True, text=True, env=env
    )
    assert r.returncode == 0 and "magsus" in r.stdout


def test_unknown_subcommand_and_extra_argument(capsys):
    has(run_bad(capsys, ["lgmss", "extra"]), "unrecognized arguments")
    has(run_bad(capsys, ["levitate"]), "invalid choice")
    has(run_bad(capsys, ["lgmss", "--fields", "Geometry"]), "invalid choice")
