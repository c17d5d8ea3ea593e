"""``magsus bearing --direct-optimal`` mode (src/magsus/commands/_direct.py)."""

import argparse
import json

import numpy as np
import pytest
from rich.console import Console

from magsus.commands._direct import add_direct_arguments, handle_direct, run_direct
from magsus.errors import ConfigError


def _args(*argv):
    p = argparse.ArgumentParser()
    p.add_argument("--system", default="sym8")
    p.add_argument("--failed", default="")
    p.add_argument("--json", action="store_true")
    add_direct_arguments(p)
    return p.parse_args(list(argv))


def _json(capsys, *argv):
    assert run_direct(_args(*argv), Console()) == 0
    return json.loads(capsys.readouterr().out)


def test_json_hard(capsys):
    d = _json(capsys, "--direct-optimal", "--json", "--directions", "16")
    for key in (
        "bias_vector",
        "saturation_force",
        "max_force",
        "power",
        "peak_flux",
        "table_error",
    ):
        assert key in d
    assert np.allclose(d["bias_vector"], 0.25 * (-1.0) ** np.arange(8))
    assert abs(d["saturation_force"]["minimum"] - 0.7326) < 1e-4
    assert len(d["saturation_force"]["force"]) == 16
    assert d["max_force"]["minimum"] >= 1.0  # hard limits: full load everywhere
    assert d["table_error"]["relative_to_bias"] < 0.01  # 201 x 720 grid (8-fold symmetry)
    assert max(d["peak_flux"]["direct_hard"]["max"]) <= 1 + 1e-9
    assert d["power"]["direct"]["mean"][0] == pytest.approx(0.5)


def test_json_none_and_bias(capsys):
    d = _json(
        capsys,
        "--direct-optimal",
        "--json",
        "--saturation",
        "none",
        "--bias",
        "0.5",
        "--directions",
        "8",
    )
    assert d["saturation"] == "none"
    assert "direct_hard" not in d["power"]
    assert d["max_force"]["minimum"] == d["saturation_force"]["minimum"]
    assert d["notes"] == []  # the printed 0.713 concerns c = 0.25 only


def test_tables(capsys):
    assert (
        run_direct(
            _args("--direct-optimal", "--directions", "8", "--saturation", "none"),
            Console(width=200),
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "Direct-optimal current law" in out and "0.713" in out  # the sec 9.2 note


def test_handler_only_with_flag():
    assert handle_direct(_args(), Console()) is None


def test_json_smooth(capsys):
    d = _json(capsys, "--direct-optimal", "--json", "--saturation", "smooth", "--directions", "4")
    assert d["saturation"] == "smooth"
    assert d["max_force"]["minimum"] == 1.0
    # flux is redistributed: the peak stays below b_sat (linear law: 1.03 at |f| = 1, 0 deg)
    assert max(d["peak_flux"]["direct_smooth"]["max"]) < 1.0
    assert max(d["peak_flux"]["direct"]["max"]) > 1.0
    assert np.isfinite(d["table_error"]["max_abs_error"])


def test_errors():
    with pytest.raises(ConfigError, match="bias"):
        run_direct(_args("--direct-optimal", "--bias", "-1"), Console())
    with pytest.raises(ConfigError, match="failed"):
        run_direct(_args("--direct-optimal", "--failed", "2"), Console())
    with pytest.raises(ConfigError, match="non-dimensional"):
        run_direct(_args("--direct-optimal", "--system", "asym6"), Console())
