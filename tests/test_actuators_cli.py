"""``magsus bearing``: tables, JSON keys, failed coils and clear errors."""

import json

import numpy as np
import pytest

from magsus.cli import main


def run_json(capsys, *argv):
    assert main(["bearing", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_keys_sym8(capsys):
    d = run_json(capsys, "--system", "sym8")
    for key in ("M", "realizable", "bias_vector", "W", "W_residual", "inductance"):
        assert key in d
    assert np.array(d["M"]).shape == (2, 8, 8)
    assert d["realizable"]["verdict"] is True and d["realizable"]["reason"]
    assert d["W_residual"] < 1e-10
    assert d["W_analytic_residual"] < 1e-10
    M = np.array(d["M"])
    i_o = np.array(d["bias_vector"])
    np.testing.assert_allclose(np.einsum("a,jab,b->j", i_o, M, i_o), 0, atol=1e-10)


def test_failed_coils_and_asym6(capsys):
    d = run_json(capsys, "--system", "sym8", "--failed", "2,5")
    W = np.array(d["W"])
    np.testing.assert_allclose(W[[1, 4]], 0, atol=1e-14)
    assert d["W_residual"] < 1e-9
    d = run_json(capsys, "--system", "asym6")
    assert d["units"] == "SI" and d["W_residual"] < 1e-10
    assert np.array(d["inductance"]).shape == (6, 6)


def test_tables_print(capsys):
    assert main(["bearing", "--system", "sym4"]) == 0
    out = capsys.readouterr().out
    assert "Theorem 5.2" in out and "W residual" in out


def test_unrealizable_failure_map_names_condition(capsys):
    assert main(["bearing", "--system", "sym8", "--failed", "1,2,3,4,5,6"]) == 2
    err = capsys.readouterr().err
    assert "cannot produce all forces" in err and "Theorem 5.1 fails" in err


@pytest.mark.parametrize(
    "argv, msg",
    [
        (["--failed", "1,x"], "comma-separated"),
        (["--failed", "9"], "1..8"),
        (["--system", "nonesuch"], "no such built-in system"),
    ],
)
def test_bad_input_messages(capsys, argv, msg):
    assert main(["bearing", *argv]) == 2
    assert msg in capsys.readouterr().err


def test_bad_toml_file(tmp_path, capsys):
    f = tmp_path / "b.toml"
    f.write_text(
        'units = "SI"\narea = 1e-4\nturns = 100\ngap = 0\n'
        + "".join(f"[[poles]]\nangle_deg = {a}\n" for a in (0, 120, 240))
    )
    assert main(["bearing", "--system", str(f)]) == 2
    err = capsys.readouterr().err
    assert "gap" in err and "positive" in err


def test_extra_modes_plug_in(monkeypatch, capsys):
    """Later issues add modes (--faults, --direct-optimal) through MODES / BEARING_MODE."""
    from magsus.commands import bearing

    def add(p):
        p.add_argument("--fake-mode", action="store_true")

    def handler(args, console):
        if not args.fake_mode:
            return None
        print("fake mode ran", args.system)
        return 0

    monkeypatch.setattr(bearing, "MODES", [(add, handler)])
    assert main(["bearing", "--system", "sym4", "--fake-mode"]) == 0
    assert "fake mode ran sym4" in capsys.readouterr().out
    d = run_json(capsys, "--system", "sym4")  # default mode still runs
    assert d["system"] == "sym4"
