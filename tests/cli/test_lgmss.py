"""``magsus lgmss`` (the planar-array suspension of NASA TP-3229): readable tables, --json
with the keys of the analysis, and verdicts on the coil limit and on a printed table that no
longer matches its coils."""

import json
import re

import numpy as np
import pytest

from magsus.cli import main
from magsus.systems.planar_array import G_TP3229
from tests.systems.planar_array.helpers import core_toml

KEYS = (
    "equilibrium_currents",
    "equilibrium_currents_inf_norm",
    "uncontrolled",
    "modes",
    "controllable",
    "observable",
    "bx_null_currents",
    "coil_coefficients",
)


@pytest.mark.parametrize(
    "system, fields",
    [("lgmss-5coil", "published"), ("lgmss-6coil", "geometry"), ("lgmss-8coil", "published")],
)
def test_json(capsys, system, fields):
    assert main(["lgmss", "--system", system, "--fields", fields, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    for k in KEYS:
        assert k in d, k
    n = int(system.split("-")[1][0])
    assert len(d["equilibrium_currents"]) == n and len(d["coil_coefficients"]) == n
    assert d["controllable"] is True and d["observable"] is True
    assert d["fields"] == fields
    for m in d["modes"]:
        assert {"eigenvalue_real", "eigenvalue_imag", "label", "eigenvector"} <= set(m)
        assert len(m["eigenvector"]) == 10
    assert d["uncontrolled"]["Bxz"] == pytest.approx(0.096)
    if fields == "geometry" or n == 5:
        assert d["bx_null_currents"] is None
        assert d["bx_null"]["verdict"] == "not independently controllable"
    else:
        assert len(d["bx_null_currents"]) == n


def test_json_matches_eq_59(capsys):
    assert main(["lgmss", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["equilibrium_currents"] == pytest.approx(
        [-0.7751, -0.2398, 0.6274, 0.6274, -0.2398], abs=2e-4
    )  # eq 59


def test_tables(capsys):
    assert main(["lgmss", "--system", "lgmss-6coil"]) == 0
    out = " ".join(capsys.readouterr().out.split())  # rich wraps at the terminal width
    for words in (
        "Equilibrium currents",
        "Uncontrolled fields",
        "Open-loop modes",
        "compass-needle",
        "not independently controllable",
        "controllable",
    ):
        assert words in out


def test_bad_fields_choice(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["lgmss", "--fields", "opera"])
    assert exc.value.code == 2


def test_custom_nine_coil_layout_from_toml(tmp_path, capsys):
    # any N and layout: a 9-coil array with explicit, unequal angles, geometry fields only
    from importlib import resources

    base = (resources.files("magsus") / "data" / "lgmss-8coil.toml").read_text()
    text = base[: base.index("[published]")].replace(
        "count = 8", "count = 9\nangles_deg = [0, 38, 80, 122, 160, 200, 238, 280, 322]"
    )
    text = text.replace('name = "lgmss-8coil"', 'name = "nine"')
    # nine coils of the 8-coil array's size need a wider circle (38 deg apart: 1.04 m)
    text = re.sub(r"(?m)^location_radius = [0-9.]+", "location_radius = 1.10", text)
    p = tmp_path / "nine.toml"
    p.write_text(text)
    assert main(["lgmss", "--system", str(p), "--fields", "geometry", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert len(d["equilibrium_currents"]) == 9
    assert d["controllable"] and d["observable"]
    assert d["uncontrolled"]["Bxz"] == pytest.approx(0.096)
    assert abs(d["uncontrolled"]["By"]) < 1e-12 and abs(d["uncontrolled"]["Bxy"]) < 1e-12
    # the least-max currents (LP, p. 9): never above the minimum-2-norm ones, and a vertex of
    # the LP: at least n - 5 + 1 = 5 of the 9 currents at the largest magnitude (1e-9)
    inf = np.abs(d["equilibrium_currents_inf_norm"])
    assert len(inf) == 9 and inf.max() <= np.abs(d["equilibrium_currents"]).max() * (1 + 1e-9)
    assert np.sum(inf >= inf.max() * (1 - 1e-9)) >= 5
    assert d["inf_norm"]["max_current"] == pytest.approx(inf.max(), rel=1e-12)


def test_coil_limit_verdict(tmp_path, capsys):
    """The equilibrium is judged against the coil limit: the built-in 6-coil array needs
    0.597 I_max at most (least-max LP); a core 2.5 m above the coils needs far more than the
    coils can carry, and that is said as infeasible, not printed as a normal result."""
    from importlib import resources

    assert main(["lgmss", "--system", "lgmss-6coil", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["coil_limit"]["feasible"] is True
    assert d["coil_limit"]["least_max_current"] == pytest.approx(0.597, abs=1e-3)
    text = (resources.files("magsus") / "data" / "lgmss-6coil.toml").read_text()
    lines = []
    for line in text.splitlines():
        if line.startswith("height") and "core centre" in line:
            line = "height = 2.5"
        lines.append(line)
    assert "height = 2.5" in lines  # the core height was replaced
    f = tmp_path / "far.toml"
    f.write_text("\n".join(lines) + "\n")
    assert main(["lgmss", "--system", str(f), "--fields", "geometry", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["coil_limit"]["feasible"] is False and d["coil_limit"]["least_max_current"] > 1
    assert main(["lgmss", "--system", str(f), "--fields", "geometry"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "infeasible: even the least-max equilibrium currents need" in out


def test_published_table_checked_against_the_geometry(tmp_path, capsys):
    """--fields published uses the printed coefficients; if the file's coil geometry was
    edited and the table kept, the table no longer describes the coils, and the command says
    so instead of printing the paper's results for coils that are not there."""
    from importlib import resources

    assert main(["lgmss", "--system", "lgmss-8coil", "--json"]) == 0
    c = json.loads(capsys.readouterr().out)["published_table_check"]
    assert c["consistent"] and c["difference"] < 0.05  # TP-3229 Table A5: ~4.6 %
    text = (resources.files("magsus") / "data" / "lgmss-8coil.toml").read_text()
    text = re.sub(r"(?m)^location_radius = [0-9.]+", "location_radius = 1.2", text)
    f = tmp_path / "moved.toml"
    f.write_text(text)
    assert main(["lgmss", "--system", str(f), "--json"]) == 0
    c = json.loads(capsys.readouterr().out)["published_table_check"]
    assert not c["consistent"] and c["difference"] > 1.0
    assert main(["lgmss", "--system", str(f)]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "warning: the [published] table does not describe this coil geometry" in out
    assert main(["lgmss", "--system", str(f), "--fields", "geometry", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["published_table_check"] is None


def test_cli_json_heavier_core_from_toml(tmp_path, capsys):
    """A TOML core of another mass and volume: the CLI's equilibrium sets B_xz by eq 52
    and reports where it came from."""
    p = core_toml(6, tmp_path, {"mass": "mass = 40.0", "volume": "volume = 3.0e-3"})
    assert main(["lgmss", "--system", str(p), "--fields", "geometry", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    eq52 = 40.0 * G_TP3229 / (3.0e-3 * 9.54931e5)
    assert d["bxz_equilibrium"]["origin"] == "eq 52"
    assert d["bxz_equilibrium"]["value"] == pytest.approx(eq52, rel=1e-12)
    assert d["uncontrolled"]["Bxz"] == pytest.approx(eq52, rel=1e-9)
