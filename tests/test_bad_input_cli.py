"""Bad input to every CLI command: exit status 2 and one clear message, never a traceback or
NaN (project rule: "Bad input gets a clear error, never NaN or a traceback").

Each case runs ``magsus.cli.main`` in-process and stops at validation, so the file stays fast;
no case starts a long computation.
"""

from __future__ import annotations

import json
import math
from importlib import resources

import pytest

from clihelp import builtin_text, run_bad, variant
from clihelp import has as _words
from magsus.cli import main

DATA = resources.files("magsus") / "data"


# ------------------------------------------------------------------ TOML files, every kind
LGMSS = [
    ("mass = 23.11", "mass = nan", "core.mass", "finite"),
    ("height = 0.9144 ", "height = inf ", "core.height", "finite"),
    ("mass = 23.11", 'mass = "23.11"', "core.mass", "not text"),
    ("mass = 23.11", "mass = true", "core.mass", "not true"),
    ("mass = 23.11", "mass = -1.0", "core.mass", "positive"),
    ("count = 5", "count = 100000", "coils.count", "at most 1000"),
    ("count = 5", "count = 3", "coils.count", "at least 5"),
]


@pytest.mark.parametrize("old, new, key, words", LGMSS)
def test_lgmss_bad_toml(tmp_path, capsys, old, new, key, words):
    f = variant(tmp_path, "lgmss-5coil", old, new)
    err = run_bad(capsys, ["lgmss", "--system", f, "--json"])
    _words(err, "bad-system.toml", f"key '{key}'", words)


def test_lgmss_overflowing_values_are_reported(tmp_path, capsys):
    """A magnetization of 1e300 A/m overflows the rank tests: infeasible, not an SVD crash."""
    f = variant(tmp_path, "lgmss-5coil", "magnetization = 9.54931e5", "magnetization = 9.54931e300")
    err = run_bad(capsys, ["lgmss", "--system", f])
    _words(err, "bad-system.toml", "overflow", "physical range")


def test_lgmss_missing_published_names_the_file(tmp_path, capsys):
    text = builtin_text("lgmss-5coil")
    p = tmp_path / "nopub.toml"
    p.write_text(text[: text.index("[published]")], encoding="utf-8")
    err = run_bad(capsys, ["lgmss", "--system", str(p), "--fields", "published"])
    _words(err, "nopub.toml", "key 'published'", "--fields geometry")


ROTOR = [
    ("voltages = [7.5, 2.5]", "voltages = [nan, 2.5]", "voltages[0]", "finite"),
    ("voltages = [7.5, 2.5]", "voltages = [7.5, inf]", "voltages[1]", "finite"),
    ("mass = 15.6", 'mass = "15.6"', "rotor.mass", "not text"),
    ('gap = "balance"', 'gap = "wide"', "gap", '"balance"'),
    ('gap = "balance"', "gap = nan", "gap", "finite"),
    (
        "[-100.0, 100.0], [-100.0, -100.0]]",
        "[100.0, 100.0], [100.0, -100.0]]",
        "control.poles",
        "left half plane",
    ),
    (
        "input_direction_y = [3.0, 1.0]",
        "input_direction_y = [nan, 1.0]",
        "control.input_direction_y[0]",
        "finite",
    ),
    ("[4570751.1, 11052.9,", "[nan, 11052.9,", "control.published_gains[0][0]", "finite"),
    ("harmonics = 25", "harmonics = true", "eddy.harmonics", "valid integer"),
]


@pytest.mark.parametrize("old, new, key, words", ROTOR)
def test_rotor_bad_toml(tmp_path, capsys, old, new, key, words):
    f = variant(tmp_path, "rotor-two-magnet", old, new)
    err = run_bad(capsys, ["rotor", "--system", f, "--json"])
    _words(err, "bad-system.toml", f"key '{key}'", words)


def test_rotor_overflowing_resistance(tmp_path, capsys):
    f = variant(tmp_path, "rotor-two-magnet", "resistance = 3.0", "resistance = 1e-300")
    err = run_bad(capsys, ["rotor", "--system", f, "--json"])
    _words(err, "key 'magnet.resistance'", "1e-300 ohm is outside any physical range")


BEARING = [
    ("turns = 1.0", "turns = -1.0", "key 'turns'", "positive"),
    ("turns = 1.0", "turns = 0.0", "key 'turns'", "positive"),
    ("angle_deg = 22.5", "angle_deg = nan", "key 'poles[0].angle_deg'", "finite"),
    ("angle_deg = 67.5", "angle_deg = 22.5", "poles 1 and 2", "same angle"),
    ("area = 1.0", 'area = "1"', "key 'area'", "not text"),
    ("gap = 1.0", "gap = 1e-300", "key 'gap'", "1e-300 m is outside any physical range"),
]


@pytest.mark.parametrize("old, new, where, words", BEARING)
def test_bearing_bad_toml(tmp_path, capsys, old, new, where, words):
    f = variant(tmp_path, "sym8", old, new)
    err = run_bad(capsys, ["bearing", "--system", f, "--json"])
    _words(err, "bad-system.toml", where, words)


MSS = [
    ("seed_moment = 0.016", "seed_moment = nan", "key 'seed_moment'", "finite"),
    ("x = [-0.10, 0.10]", "x = [-0.10, inf]", "key 'region.x[1]'", "finite"),
    (
        "winding_density = 2.072e6    #",
        "winding_density = 2.072e300    #",
        "key 'pairs.x.winding_density'",
        "turns/m^2 is outside any physical range",
    ),
]


@pytest.mark.parametrize("old, new, where, words", MSS)
def test_mss_bad_toml(tmp_path, capsys, old, new, where, words):
    f = variant(tmp_path, "mss", old, new)
    err = run_bad(
        capsys,
        ["mss", "--system", f, "--point", "0", "0", "0", "--direction", "1", "0", "0", "--json"],
    )
    _words(err, "bad-system.toml", where, words)


@pytest.mark.parametrize(
    "command, system, kind",
    [
        (["lgmss"], "rotor-two-magnet", "planar-array suspension"),
        (["rotor"], "lgmss-5coil", "rotor-bearing system"),
        (["bearing"], "mss", "reluctance actuator"),
        (
            ["mss", "--point", "0", "0", "0", "--direction", "1", "0", "0"],
            "sym8",
            "stereotaxis system",
        ),
    ],
)
def test_file_of_another_kind(capsys, command, system, kind):
    err = run_bad(capsys, [*command, "--system", system])
    _words(err, system, f"not a {kind}", "another magsus command")


@pytest.mark.parametrize("command", [["lgmss"], ["rotor"], ["bearing"], ["mss", "--table"]])
def test_nonexistent_file(tmp_path, capsys, command):
    err = run_bad(capsys, [*command, "--system", str(tmp_path / "missing.toml")])
    _words(err, "missing.toml", "file not found")


@pytest.mark.parametrize(
    "content, words",
    [
        (b"", "description is empty"),
        (b"name = 'x'\n[core\n", "not valid TOML"),
        (b"\xff\xfe\x00", "not a UTF-8 text file"),
    ],
)
def test_unreadable_or_empty_files(tmp_path, capsys, content, words):
    p = tmp_path / "odd.toml"
    p.write_bytes(content)
    for command in (["lgmss"], ["rotor"], ["bearing"], ["mss", "--table"]):
        _words(run_bad(capsys, [*command, "--system", str(p)]), "odd.toml", words)


@pytest.mark.parametrize("command", [["lgmss"], ["rotor"], ["bearing"]])
def test_empty_system_name(capsys, command):
    _words(run_bad(capsys, [*command, "--system", ""]), "no system given")


def test_directory_as_system(tmp_path, capsys):
    _words(run_bad(capsys, ["rotor", "--system", str(tmp_path)]), "cannot read file")


# ------------------------------------------------------------------------- options
@pytest.mark.parametrize(
    "argv, words",
    [
        (["--speed", "nan"], "--speed"),
        (["--speed", "-1"], "non-negative"),
        (["--sweep", "5:1"], "0 <= LO < HI"),
        (["--sweep", "abc"], "LO:HI"),
        (["--sweep", "0:inf"], "finite LO:HI"),
        (["--simulate", "-1"], "--simulate"),
        (["--simulate", "0"], "--simulate"),
        (["--simulate", "nan"], "--simulate"),
        (["--simulate", "inf"], "--simulate"),
        (["--basin", "0"], "--basin"),
        (["--basin", "1000000000"], "N <= 100 ("),
        (["--workers", "0"], "--workers"),
        (["--unbalance", "nan", "--speed", "100"], "--unbalance"),
        (["--unbalance", "inf", "--speed", "100"], "--unbalance"),
        (["--unbalance", "1e-4"], "--speed > 0"),
        (["--direction", "nan,1"], "finite, non-zero"),
        (["--direction", "0,0"], "finite, non-zero"),
        (["--system", "single-magnet", "--speed", "100"], "single-magnet"),
        (["--system", "single-magnet", "--method", "lqr"], "--method"),
    ],
)
def test_rotor_bad_options(capsys, argv, words):
    _words(run_bad(capsys, ["rotor", *argv, "--json"]), words)


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--failed", "1,1"], "more than once"),
        (["--failed", "1,,2"], "comma-separated"),
        (["--failed", "abc"], "comma-separated"),
        (["--failed", "9"], "1..8"),
        (["--failed", "0"], "1..8"),
        (["--seed", "-1"], "integer >= 0"),
        (["--faults", "--max-failed", "99"], "between 0 and 7"),
        (["--faults", "--system", "asym6", "--max-failed", "99"], "between 0 and 5"),
        (["--faults", "--fault-workers", "-1"], "--fault-workers"),
        (["--faults", "--fault-starts", "0"], "--fault-starts"),
        (["--faults", "--iron-width", "nan"], "--iron-width"),
        (["--faults", "--failed", "1,1"], "twice"),
        (["--direct-optimal", "--bias", "0"], "--bias"),
        (["--direct-optimal", "--bias", "-1"], "--bias"),
        (["--direct-optimal", "--bias", "nan"], "--bias"),
        (["--direct-optimal", "--bias", "1e300"], "already saturate"),
        (["--direct-optimal", "--back-iron", "0"], "back-iron"),
        (["--direct-optimal", "--directions", "100000000"], "--directions"),
        (["--direct-optimal", "--directions", "3"], "--directions"),
        (["--direct-optimal", "--failed", "2"], "--failed"),
        (["--bias", "0"], "--bias only applies with --direct-optimal"),
        (["--max-failed", "99"], "--max-failed only applies with --faults"),
        (["--faults", "--directions", "8"], "--directions only applies with --direct-optimal"),
        (["--faults", "--direct-optimal"], "cannot be combined"),
    ],
)
def test_bearing_bad_options(capsys, argv, words):
    _words(run_bad(capsys, ["bearing", *argv, "--json"]), words)


POINT = ["--point", "2.88", "2.09", "-2.89", "--direction", "0.736", "-0.624", "0.259"]


@pytest.mark.parametrize(
    "argv, words",
    [
        ([*POINT, "--skid", "limited:-5"], "(0, 90)"),
        ([*POINT, "--skid", "limited:200"], "(0, 90)"),
        ([*POINT, "--skid", "limited:nan"], "(0, 90)"),
        ([*POINT, "--skid", "limited:"], "limited:ANGLE"),
        ([*POINT, "--skid", "limitedX"], "limited:ANGLE"),
        ([*POINT, "--skid", "limited:abc"], "number of degrees"),
        (["--point", "nan", "0", "0", "--direction", "1", "0", "0"], "finite"),
        (["--point", "0", "0", "0", "--direction", "0", "0", "0"], "non-zero"),
        (["--point", "0", "0", "0", "--direction", "inf", "0", "0"], "finite"),
        (["--point", "0", "0"], "expected 3 arguments"),
    ],
)
def test_mss_bad_options(capsys, argv, words):
    _words(run_bad(capsys, ["mss", *argv, "--json"]), words)


def test_mss_huge_direction_components_are_normalised(capsys):
    """(1e300, 1e300, 0) is a valid direction: its norm overflows, the unit vector does not."""
    assert (
        main(["mss", "--point", "0", "0", "0", "--direction", "1e300", "1e300", "0", "--json"]) == 0
    )
    d = json.loads(capsys.readouterr().out)
    assert d["direction"] == pytest.approx([math.sqrt(0.5), math.sqrt(0.5), 0.0], abs=1e-12)


def _strict_json(text: str):
    def bad(c):
        raise AssertionError(f"non-JSON constant {c} in output")

    return json.loads(text, parse_constant=bad)


def test_mss_no_solution_prints_no_nan(tmp_path, capsys):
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


@pytest.mark.parametrize(
    "target, words",
    [
        ("/proc/magsus-x", "cannot write in /proc"),
        (".", "refusing"),
        ("", "refusing"),
        ("FILE", "not a folder"),
        ("NONEMPTY", "not empty"),
        ("SITE", "holds no earlier report"),
    ],
)
def test_report_bad_out(tmp_path, capsys, monkeypatch, target, words):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "FILE").write_text("x")
    (tmp_path / "NONEMPTY").mkdir()
    (tmp_path / "NONEMPTY" / "notes.txt").write_text("keep me")
    # a web site of one's own with an index.html is not an earlier report (found by fuzzing:
    # it used to be replaced as a whole, deleting the user's files)
    site = tmp_path / "SITE"
    (site / "photos").mkdir(parents=True)
    (site / "index.html").write_text("<html></html>")
    (site / "precious.txt").write_text("keep me too")
    _words(run_bad(capsys, ["report", "--out", target]), words)
    assert (tmp_path / "NONEMPTY" / "notes.txt").read_text() == "keep me"
    assert (site / "precious.txt").read_text() == "keep me too" and (site / "photos").is_dir()


def test_table_refuses_point_and_skid(capsys):
    """--table runs the fixed Table 10.2 cases; a --point or --skid with it was ignored."""
    for extra in (["--point", "1", "2", "3"], ["--skid", "unlimited"]):
        _words(run_bad(capsys, ["mss", "--table", *extra]), "takes no --point")


def test_system_file_that_is_a_pipe(tmp_path, capsys):
    """A named pipe used to block the read forever."""
    import os

    fifo = tmp_path / "sys.toml"
    os.mkfifo(fifo)
    _words(run_bad(capsys, ["lgmss", "--system", str(fifo)]), "not a regular file")


def test_core_inside_the_coils(tmp_path, capsys):
    f = variant(tmp_path, "lgmss-5coil", "height = 0.9144", "height = 1e-6")
    _words(run_bad(capsys, ["lgmss", "--system", f]), "into the coils")
