"""``magsus mss`` (Meeker 1996 section 10.2, the Magnetic Stereotaxis System): one seed
position and force direction (no, limited or unlimited skid) or the Table 10.3-10.5 cases, as
tables or JSON; bad options give exit status 2 and one message, and no result prints NaN."""

import json
import math

import numpy as np
import pytest

from magsus.cli import main
from magsus.reference import meeker1996 as ref
from magsus.systems.stereotaxis import load_mss
from tests.clihelp import has, run_bad

POINT = ["--point", "2.88", "2.09", "-2.89", "--direction", "0.736", "-0.624", "0.259"]
"""Table 10.2 case 2 (cm and a unit direction)."""


def run_cli(capsys, *argv):
    rc = main(["mss", *argv])
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_cli_json_no_skid(capsys):
    rc, out, _ = run_cli(
        capsys,
        "--point",
        "2.88",
        "2.09",
        "-2.89",
        "--direction",
        "0.736",
        "-0.624",
        "0.259",
        "--json",
    )
    assert rc == 0
    d = json.loads(out)
    assert d["status"] == "ok" and d["skid_angle_deg"] == 0.0
    assert np.allclose(d["currents"], ref.TABLE_10_3["1.2"][0], rtol=0.03)
    assert abs(d["alpha"] - 40.7) < 0.02 * 40.7
    assert set(d) >= {"currents", "alpha", "skid_angle_deg", "status", "reason"}


def test_cli_json_singular_and_modes(capsys):
    rc, out, _ = run_cli(
        capsys,
        "--point",
        "-3.30",
        "-4.23",
        "5.04",
        "--direction",
        "0.506",
        "-0.046",
        "0.860",
        "--json",
    )
    d = json.loads(out)
    assert rc == 0 and d["status"] == "no-aligned-solution"
    assert d["currents"] == [None] * 6 and abs(d["alpha"] + 4.18) < 0.1
    rc, out, _ = run_cli(
        capsys, "--point", "5", "5", "0", "--direction", "0.707", "0.707", "0", "--json"
    )
    assert json.loads(out)["status"] == "singular-realigned"
    rc, out, _ = run_cli(
        capsys,
        "--point",
        "-3.30",
        "-4.23",
        "5.04",
        "--direction",
        "0.506",
        "-0.046",
        "0.860",
        "--skid",
        "limited:20",
        "--json",
    )
    d = json.loads(out)
    assert d["status"] in ("ok", "unheld") and d["skid_angle_deg"] <= 20
    assert (d["status"] == "unheld") == (d["alpha"] == 0.0)
    rc, out, _ = run_cli(
        capsys,
        "--point",
        "1.5",
        "7.4",
        "-4.68",
        "--direction",
        "-0.936",
        "0.338",
        "-0.094",
        "--skid",
        "unlimited",
        "--json",
    )
    d = json.loads(out)
    assert d["status"] == "ok" and d["n_minima"] >= 2 and abs(d["alpha"] - 9.73) < 0.1


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--point", "30", "0", "0", "--direction", "1", "0", "0"], "outside the helmet"),
        (["--point", "1", "0", "0", "--direction", "0", "0", "0"], "non-zero"),
        (["--point", "1", "0", "0", "--direction", "1", "0", "0", "--skid", "sideways"], "skid"),
        (
            ["--point", "1", "0", "0", "--direction", "1", "0", "0", "--skid", "limited:120"],
            "(0, 90)",
        ),
        (["--point", "1", "0", "0"], "--direction"),
    ],
)
def test_cli_errors(capsys, argv, words):
    rc, _, err = run_cli(capsys, *argv)
    assert rc == 2 and words in err


def test_cli_table(capsys):
    rc, out, _ = run_cli(capsys, "--table", "--json")
    d = json.loads(out)
    assert rc == 0 and len(d["tables"]["10.5"]) == 6
    assert d["tables"]["10.3"][5]["status"] == "no-aligned-solution"
    assert all(r["cost"] <= 1.01 * r["cost_published"] for r in d["tables"]["10.4"])
    rc, out, _ = run_cli(capsys, "--table")
    assert rc == 0 and "Table 10.4" in out and "2290*" in out


def _strict_json(text: str):
    def bad(c):
        raise AssertionError(f"non-JSON constant {c} in output")

    return json.loads(text, parse_constant=bad)


def test_no_solution_prints_no_nan(capsys):
    """An infeasible point is reported with its reason; text and JSON carry no NaN.  At the
    machine centre (on every mirror plane) G has rank 5 and d[alpha] is outside its range for
    every alpha in a general direction: no alpha exists at all."""
    argv = ["mss", "--point", "0", "0", "0", "--direction", "0.3", "0.5", "0.8"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "no-aligned-solution" in out and "nan" not in out.lower().split()
    assert "alpha = - T/N" in " ".join(out.split())
    assert main([*argv, "--json"]) == 0
    d = _strict_json(capsys.readouterr().out)
    assert d["status"] == "no-aligned-solution" and d["alpha"] is None and d["reason"]


def test_huge_direction_components_are_normalised(capsys):
    """(1e300, 1e300, 0) is a valid direction: its norm overflows, the unit vector does not."""
    assert (
        main(["mss", "--point", "0", "0", "0", "--direction", "1e300", "1e300", "0", "--json"]) == 0
    )
    d = json.loads(capsys.readouterr().out)
    assert d["direction"] == pytest.approx([math.sqrt(0.5), math.sqrt(0.5), 0.0], abs=1e-12)


# ------------------------------------------------------------------ bad options
@pytest.mark.parametrize(
    "argv, words",
    [
        ([*POINT, "--skid", "limited:-5"], "(0, 90)"),
        ([*POINT, "--skid", "limited:200"], "(0, 90)"),
        ([*POINT, "--skid", "limited:nan"], "(0, 90)"),
        ([*POINT, "--skid", "limited:inf"], "(0, 90)"),
        ([*POINT, "--skid", "limited:"], "limited:ANGLE"),
        ([*POINT, "--skid", "limitedX"], "limited:ANGLE"),
        ([*POINT, "--skid", "limited:abc"], "number of degrees"),
        ([*POINT, "--skid", "limited:20:30"], "number of degrees"),
        ([*POINT, "--skid", "limited:0x10"], "number of degrees"),
        ([*POINT, "--skid", ""], "skid must be none, limited:ANGLE or unlimited"),
        ([*POINT, "--skid", "free"], "skid must be none"),
        (["--point", "nan", "0", "0", "--direction", "1", "0", "0"], "finite"),
        (["--point", "1e400", "0", "0", "--direction", "1", "0", "0"], "finite"),
        (["--point", "0", "0", "0", "--direction", "0", "0", "0"], "non-zero"),
        (["--point", "0", "0", "0", "--direction", "inf", "0", "0"], "finite"),
        (["--point", "0", "0", "0", "--direction", "1e400", "0", "0"], "finite"),
        (["--point", "22.9", "0", "0", "--direction", "1", "0", "0"], "outside the helmet"),
        (["--point", "0", "0", "-14.7", "--direction", "1", "0", "0"], "outside the helmet"),
        (["--point", "a", "b", "c", "--direction", "1", "0", "0"], "invalid float"),
        (["--point", "0", "0"], "expected 3 arguments"),
        (["--point", "0", "0", "0"], "give --point X Y Z and --direction"),
        (["--direction", "1", "0", "0"], "give --point X Y Z and --direction"),
        ([], "give --point X Y Z and --direction"),
    ],
)
def test_bad_options(capsys, argv, words):
    has(run_bad(capsys, ["mss", *argv, "--json"]), words)


def test_table_refuses_point_and_skid(capsys):
    """--table runs the fixed Table 10.2 cases: a --point or --skid with it is refused, not
    ignored."""
    for extra in (["--point", "1", "2", "3"], ["--skid", "unlimited"]):
        has(run_bad(capsys, ["mss", "--table", *extra]), "takes no --point")


# ------------------------------------------------------------------ helmets of other sizes
def test_cli_general_helmet(capsys):
    assert (
        main(
            [
                "mss",
                "--system",
                "mss-corners",
                "--point",
                "5",
                "5",
                "0",
                "--direction",
                "0.707",
                "0.707",
                "0",
                "--json",
            ]
        )
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert out["coil_order"] == list(load_mss("mss-corners").coil_names)
    assert len(out["currents"]) == 8 and out["status"] == "singular-realigned"  # as 1.5
    assert (
        main(
            [
                "mss",
                "--system",
                "mss-corners",
                "--point",
                "-3.3",
                "-4.23",
                "5.04",
                "--direction",
                "0.506",
                "-0.046",
                "0.860",
            ]
        )
        == 0
    )  # example 1.6
    text = capsys.readouterr().out
    assert "+++" in text and "status: unheld" in text and "nothing holds the seed" in text


def test_cli_table_needs_the_six_coil_mss(capsys):
    assert main(["mss", "--system", "mss-corners", "--table"]) == 2
    err = capsys.readouterr().err
    assert "Tables 10.3-10.5" in err and "8 coils" in err
