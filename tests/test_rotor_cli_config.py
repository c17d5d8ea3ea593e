"""`magsus rotor` command, rotor TOML validation and the report section."""

import json

import numpy as np
import pytest

from magsus.cli import main
from magsus.errors import ConfigError
from magsus.systems.rotor.schema import load_rotor_system

TWO = """
name = "t"
kind = "two-magnet"
voltages = [7.5, 2.5]
[rotor]
mass = 15.6
diameter = 0.15
path_length = 0.05
relative_permeability = 100.0
conductivity = 1.0e7
[magnet]
turns = 800
pole_area = 0.00025
pole_width = 0.008333
pole_corner_near = 0.0075
pole_corner_far = 0.0375
pole_angle_deg = 15.0
core_path_length = 0.28
core_relative_permeability = 10000.0
resistance = 3.0
[control]
poles = [[-1000.0, 0.0], [-1000.0, 0.0], [-100.0, 100.0], [-100.0, -100.0]]
"""


def test_builtin_systems_load():
    for name in ("single-magnet", "two-magnet", "four-magnet"):
        s = load_rotor_system(name)
        assert s.layout == name and s.kind == "rotor"


@pytest.mark.parametrize(
    "old, new, key, words",
    [
        ("mass = 15.6", "mass = -1.0", "rotor.mass", "positive"),
        ("voltages = [7.5, 2.5]", "voltages = [7.5]", "", "needs 2 voltages"),
        ("voltages = [7.5, 2.5]", "voltages = [2.5, 7.5]", "", "stronger"),
        ("pole_corner_far = 0.0375", "pole_corner_far = 0.005", "magnet", "must exceed"),
        ("pole_angle_deg = 15.0", "pole_angle_deg = 95.0", "magnet.pole_angle_deg", "90"),
        ("[-100.0, -100.0]]", "[-100.0, -90.0]]", "control.poles", "conjugate"),
        ("resistance = 3.0", "resistance = 3.0\ncolour = 1", "magnet.colour", "unknown key"),
    ],
)
def test_config_errors_name_key(tmp_path, old, new, key, words):
    p = tmp_path / "bad.toml"
    assert old in TWO
    p.write_text(TWO.replace(old, new))
    with pytest.raises(ConfigError) as exc:
        load_rotor_system(p)
    msg = str(exc.value)
    assert "bad.toml" in msg and words in msg
    if key:
        assert f"'{key}'" in msg


def test_toml_file_runs(tmp_path):
    p = tmp_path / "mine.toml"
    p.write_text(TWO)
    from magsus.systems.rotor import analyze

    res = analyze(str(p))
    assert len(res.equilibria) == 3


def test_cli_single_magnet_json(capsys):
    assert main(["rotor", "--system", "single-magnet", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) >= {"equilibria", "hopf", "folds", "gains"}
    np.testing.assert_allclose(out["gains"][0], [261013.13, 1486.86, -92.44], rtol=5e-4)
    assert len(out["equilibria"]) == 2


def test_cli_two_magnet_sweep_json(capsys):
    assert main(["rotor", "--system", "two-magnet", "--sweep", "0:50000", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["equilibria"]) == 3
    assert len(out["hopf"]) == 1 and out["hopf"][0]["kind"] == "supercritical"
    assert {"speed_rpm", "frequency", "lyapunov_coefficient", "kind"} <= set(out["hopf"][0])
    assert len(out["folds"]) == 1 and out["folds"][0]["speed_rpm"] > out["hopf"][0]["speed_rpm"]


def test_cli_published_gain_audit(capsys):
    """`--gains published` reports the poles the printed gains really give and says they
    differ from the design poles."""
    assert main(["rotor", "--system", "two-magnet", "--gains", "published"]) == 0
    out = capsys.readouterr().out
    assert "published gains used as printed" in out and "not the stated" in out


def test_cli_bad_input(capsys):
    assert main(["rotor", "--system", "single-magnet", "--sweep", "0:100"]) == 2
    assert main(["rotor", "--system", "two-magnet", "--sweep", "100:10"]) == 2
    assert main(["rotor", "--system", "two-magnet", "--basin", "1"]) == 2
    assert main(["rotor", "--system", "no-such-rotor"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "error:" in err


def test_report_section(tmp_path):
    """The report section runs, compares with the published values and writes its
    figures."""
    from magsus.studies import rotor

    sec = rotor.report_section(tmp_path, lambda m: None)
    assert sec.title == rotor.REPORT_TITLE and rotor.REPORT_ORDER == 50
    for f in sec.figures:
        assert (tmp_path / f.filename).stat().st_size > 1000
    judged = [c for c in sec.comparisons if c.ok is not None]
    assert len(judged) >= 12
    bad = [c.quantity for c in judged if not c.ok]
    assert not bad, bad


def test_pole_formatting_for_the_report():
    """Poles print as prose (conjugate pairs once, with +-), not as numpy arrays."""
    from magsus.systems.rotor.analysis import fmt_poles

    assert fmt_poles([-16442, -91.5 - 21.7j, -91.5 + 21.7j, 216.8]) == "-16442, -91.5 +- 21.7j, 217"


def test_rotor_analysis_result_protocol():
    """ok when the central equilibrium is stable (our single-magnet design); the printed
    two-magnet gains leave it unstable (not ok)."""
    from magsus.systems.rotor import analyze

    res = analyze("single-magnet")
    assert res.ok and res.status == "stable" and res.status in res.STATUSES
    assert "central equilibrium at 0 rpm is stable" in res.message
    d = res.to_dict()
    assert d["ok"] is True and d["status"] == "stable"
    assert "audit" not in d and "sweep" not in d and d["stability_conditions_eq20"]
    pub = analyze("two-magnet", gains="published")
    assert not pub.ok and pub.status == "unstable"
    assert "is unstable" in pub.message
    assert pub.to_dict()["audit"]["status"] == "misses-design-poles"
