"""Careless-user input to every command that magsus already handles well: exit status 2 and
one clear message naming what is wrong (and the file and key where there is one), never a
traceback or NaN (project rule: "Bad input gets a clear error, never NaN or a traceback").

These complement ``test_bad_input_cli.py`` / ``test_bad_input_config.py`` with mutations those
files do not try: wrong TOML shapes (array of tables for a table, nested lists, tuples of the
wrong length), duplicate keys, wrong-case enumerations, values in the wrong unit caught by a
geometric check, degenerate pole/coil layouts, and option values argparse or the commands
must reject (1e400, hex, extra separators, non-integers for counts).

Every case runs ``magsus.cli.main`` in-process and stops at validation (no long computation);
the whole file runs in a few seconds.
"""

from __future__ import annotations

import pytest

from clihelp import builtin_text, has, mutated, run_bad, written

# ------------------------------------------------------------------ lgmss TOML
LGMSS = [
    (r"^count = 5", "count = 5.0", "coils.count", "valid integer"),
    (r"^count = 5", "count = 5.5", "coils.count", "valid integer"),
    (r"^count = 5", "count = 6", "coils", "overlap"),  # 6 coils of this size at 0.7 m
    (r"^count = 5", "count = 5\nangles_deg = []", "coils.angles_deg", "one angle per coil"),
    (
        r"^count = 5",
        "count = 5\nangles_deg = [0, 72, 144, 216, 360]",
        "coils.angles_deg",
        "same angle",
    ),
    (
        r"^count = 5",
        "count = 5\nangles_deg = [0, 0, 144, 216, 288]",
        "coils.angles_deg",
        "same angle",
    ),
    (r"^count = 5", 'count = 5\nangles_deg = "0,72"', "coils.angles_deg", "not text"),
    (r"^Bxz  = .*$", "Bxz  = [0.1, 0.1, 0.1, 0.1]", "published", "one value per coil"),
    (
        r"^Bxz  = .*$",
        "Bxz  = [[0.1], [0.1], [0.1], [0.1], [0.1]]",
        "published.Bxz[0]",
        "valid number",
    ),
    (
        r"^Bxz  = .*$",
        "Bxz  = [0.1, 0.1, 0.1, 0.1, 0.1]\nBqq = [1, 2, 3, 4, 5]",
        "published.Bqq",
        "unknown key",
    ),
    (r'^name = "lgmss-5coil"', "name = 5", "name", "valid string"),
    (r'^name = "lgmss-5coil"', 'name = "x"\nversion = 2', "version", "unknown key"),
    (r"^\[core\]", "[[core]]", "core", "valid dictionary"),
    (
        r"^inner_radius = 0.173",
        "inner_radius = 0.5",
        "coils.inner_radius",
        "smaller than outer radius",
    ),
    (r"^height = 0.9144", "height = 0", "core.height", "positive"),
]


@pytest.mark.parametrize("old, new, key, words", LGMSS)
def test_lgmss_careless_toml(tmp_path, capsys, old, new, key, words):
    f = mutated(tmp_path, "lgmss-5coil", old, new)
    err = run_bad(capsys, ["lgmss", "--system", f, "--json"])
    has(err, "careless.toml", f"key '{key}'", words)


@pytest.mark.parametrize(
    "old, new, words",
    [
        (r'^name = "lgmss-5coil"', 'name = "   "', "name must not be empty"),
        (r"^mass = 23.11", "mass = 23.11\nmass = 2.0", "not valid TOML"),
        (r"^inertia = 0.6", "inertia = 1e-300", "outside any physical range"),
    ],
)
def test_lgmss_careless_toml_no_key(tmp_path, capsys, old, new, words):
    f = mutated(tmp_path, "lgmss-5coil", old, new)
    has(run_bad(capsys, ["lgmss", "--system", f, "--json"]), "careless.toml", words)


def test_lgmss_coils_at_one_point_are_refused(tmp_path, capsys):
    """All five coils on a circle of radius 1 um: the windings overlap (refused before any
    field is computed; the fields could not be set independently anyway)."""
    text = builtin_text("lgmss-5coil")
    text = text[: text.index("[published]")].replace(
        "location_radius = 0.7", "location_radius = 1e-6"
    )
    f = written(tmp_path, text)
    err = run_bad(capsys, ["lgmss", "--system", f, "--fields", "geometry", "--json"])
    has(err, "careless.toml", "key 'coils'", "overlap", "less than two outer radii")


# ------------------------------------------------------------------ bearing TOML
HEAD = 'name = "x"\nunits = "nondimensional"\narea = 1.0\nturns = 1.0\ngap = 1.0\n'


def radial(angles, extra: str = "") -> str:
    return "".join(f"[[poles]]\nangle_deg = {a}\n{extra}\n" for a in angles)


BEARING = [
    (HEAD + radial([0, 180]), "at least k + 1 = 3 poles"),
    (HEAD + "poles = []\n", "at least k + 1 = 3 poles"),
    (HEAD, "key 'poles': required key is missing"),
    (HEAD + "[poles]\nangle_deg = 0\n", "key 'poles'"),
    (
        HEAD + "[[poles]]\nangle_deg = 0\ngap_gradient = [1, 0]\n" + radial([90, 180, 270]),
        "give exactly one of angle_deg",
    ),
    (HEAD + "[[poles]]\n" + radial([90, 180, 270]), "give exactly one of angle_deg"),
    (HEAD + "[[poles]]\nangle_deg = 0\narea = 0\n" + radial([90, 180, 270]), "key 'poles[0].area'"),
    (HEAD + "[[poles]]\nangle_deg = 0\ngap = -1\n" + radial([90, 180, 270]), "key 'poles[0].gap'"),
    (
        HEAD + "[[poles]]\nangle_deg = 0\ncolour = 'red'\n" + radial([90, 180, 270]),
        "key 'poles[0].colour': unknown key",
    ),
    (
        HEAD.replace("nondimensional", "si") + radial([0, 90, 180, 270]),
        "units must be 'SI' or 'nondimensional'",
    ),
    (HEAD.replace("turns = 1.0", "turns = 1e300") + radial([0, 90, 180, 270]), "overflow"),
    (
        HEAD + "[[poles]]\ngap_gradient = [1, 0, 0]\n" + "[[poles]]\ngap_gradient = [0, 1]\n" * 3,
        "needs 3 entries",
    ),
    (
        HEAD + "[[poles]]\ngap_gradient = [[1], 0]\n" + "[[poles]]\ngap_gradient = [0, 1]\n" * 3,
        "key 'poles[0].gap_gradient[0]'",
    ),
    (
        HEAD + "[[poles]]\nangle_deg = 0\n" + "[[poles]]\ngap_gradient = [0, 1]\n" * 3,
        "mix of angle_deg and gap_gradient",
    ),
    (HEAD + 'directions = ["x", "y", "z"]\n' + radial([0, 90, 180, 270]), "directions x, y only"),
    (HEAD.replace('name = "x"', 'name = "\0"'), "not valid TOML"),
]


@pytest.mark.parametrize("text, words", BEARING)
def test_bearing_careless_toml(tmp_path, capsys, text, words):
    err = run_bad(capsys, ["bearing", "--system", written(tmp_path, text), "--json"])
    has(err, "careless.toml", words)


def test_bearing_poles_on_one_line_cannot_make_all_forces(tmp_path, capsys):
    """Poles at 0 and 180 degrees (and 1e-4 degree further on): no finite slew rate."""
    f = written(tmp_path, HEAD + radial([0, 180, 0.0001, 180.0001]))
    has(run_bad(capsys, ["bearing", "--system", f, "--json"]), "Theorem 5.2 fails")


def test_bearing_identical_gap_gradients(tmp_path, capsys):
    f = written(tmp_path, HEAD + "[[poles]]\ngap_gradient = [1, 0]\n" * 4)
    has(run_bad(capsys, ["bearing", "--system", f, "--json"]), "Prop 5.3 fails")


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--failed", "-1"], "1..8"),
        (["--failed", "99999999999999999999999"], "1..8"),
        (["--failed", "1.5"], "comma-separated"),
        (["--failed", "1e400"], "comma-separated"),
        (["--failed", "1,2,3,4,5,6,7,8"], "every coil has failed"),
        (["--failed", "1,2,3,4,5,6,7"], "Prop 5.3 fails"),
        (["--system", "3dof", "--failed", "7"], "1..6"),
        (["--system", "sym4", "--failed", "1,2"], "Theorem 5.1 fails"),
        (["--seed", "1e400"], "integer >= 0"),
        (["--seed", "nan"], "integer >= 0"),
        (["--faults", "--fault-starts", "1e9"], "--fault-starts"),
        (["--faults", "--iron-width", "1e400"], "--iron-width"),
        (["--faults", "--iron-width", "-0.5"], "--iron-width"),
        (["--faults", "--max-failed", "-1"], "between 0 and 7"),
        (["--faults", "--system", "3dof"], "2-direction radial bearings"),
        (["--direct-optimal", "--directions", "4.5"], "--directions"),
        (["--direct-optimal", "--directions", "-4"], "between 4 and 3600"),
        (["--direct-optimal", "--back-iron", "nan"], "--back-iron must be a positive number"),
        (["--direct-optimal", "--system", "asym6"], 'units = "nondimensional"'),
        (["--direct-optimal", "--system", "3dof"], "needs a radial bearing"),
        (["--saturation", "smooth"], "only applies with --direct-optimal"),
        (["--ring-free"], "only applies with --faults"),
        (["--fault-starts", "3"], "only applies with --faults"),
    ],
)
def test_bearing_careless_options(capsys, argv, words):
    has(run_bad(capsys, ["bearing", *argv, "--json"]), words)


def test_bearing_odd_pole_count_direct_optimal(tmp_path, capsys):
    f = written(tmp_path, HEAD + radial([0, 72, 144, 216, 288]))
    err = run_bad(capsys, ["bearing", "--system", f, "--direct-optimal", "--json"])
    has(err, "careless.toml", "even number of poles")


# ------------------------------------------------------------------ mss TOML and options
MSS = [
    (r"^x = \[-0.10, 0.10\]", "x = [0.10, -0.10]", "key 'region.x'", "low < high"),
    (r"^x = \[-0.10, 0.10\]", "x = [0.1, 0.1]", "key 'region.x'", "low < high"),
    (r"^x = \[-0.10, 0.10\]", "x = [0.1]", "key 'region.x[1]'", "missing"),
    (r"^x = \[-0.10, 0.10\]", "x = [-0.1, 0, 0.1]", "key 'region.x'", "at most 2 items"),
    # a region typed in cm where m are expected reaches through the coils
    (r"^x = \[-0.10, 0.10\]", "x = [-10, 10]", "region.x", "reaches the inner face"),
    (r"^\[pairs.z\][\s\S]*", "", "key 'pairs.z'", "required key is missing"),
    (r"^\[pairs.z\]", "[pairs.w]\nthickness = 1\n\n[pairs.z]", "key 'pairs.w'", "unknown key"),
    (r"^default_skid_deg = 20.0", "default_skid_deg = 0", "key 'default_skid_deg'", "(0, 90)"),
    (r'^name = "mss"\n', "", "key 'name'", "required key is missing"),
    (r'^name = "mss"', 'name = "mss"\nunits = "cm"', "key 'units'", "unknown key"),
    (
        r"^inner_diameter = 0.2800",
        "inner_diameter = 0.3720",
        "pairs.x",
        "must be smaller than outer_diameter",
    ),
    (r"^thickness = 0.0701", "thickness = 0", "pairs.x.thickness", "positive"),
]


@pytest.mark.parametrize("old, new, where, words", MSS)
def test_mss_careless_toml(tmp_path, capsys, old, new, where, words):
    f = mutated(tmp_path, "mss", old, new)
    err = run_bad(
        capsys,
        ["mss", "--system", f, "--point", "0", "0", "0", "--direction", "1", "0", "0", "--json"],
    )
    has(err, "careless.toml", where, words)


POINT = ["--point", "2.88", "2.09", "-2.89", "--direction", "0.736", "-0.624", "0.259"]


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--point", "1e400", "0", "0", "--direction", "1", "0", "0"], "finite"),
        (["--point", "0", "0", "0", "--direction", "1e400", "0", "0"], "finite"),
        (["--point", "22.9", "0", "0", "--direction", "1", "0", "0"], "outside the helmet"),
        (["--point", "0", "0", "-14.7", "--direction", "1", "0", "0"], "outside the helmet"),
        (["--point", "a", "b", "c", "--direction", "1", "0", "0"], "invalid float"),
        ([*POINT, "--skid", ""], "skid must be none, limited:ANGLE or unlimited"),
        ([*POINT, "--skid", "limited:20:30"], "number of degrees"),
        ([*POINT, "--skid", "limited:inf"], "(0, 90)"),
        ([*POINT, "--skid", "limited:0x10"], "number of degrees"),
        ([*POINT, "--skid", "free"], "skid must be none"),
        (["--point", "0", "0", "0"], "give --point X Y Z and --direction"),
        (["--direction", "1", "0", "0"], "give --point X Y Z and --direction"),
        ([], "give --point X Y Z and --direction"),
        ([*POINT, "--system", ""], "no system given"),
    ],
)
def test_mss_careless_options(capsys, argv, words):
    has(run_bad(capsys, ["mss", *argv, "--json"]), words)


def test_mss_directory_as_system(tmp_path, capsys):
    has(run_bad(capsys, ["mss", *POINT, "--system", str(tmp_path)]), "cannot read file")


# ------------------------------------------------------------------ rotor TOML and options
ROTOR = [
    (r'^gap = "balance"', 'gap = "Balance"', "key 'gap'", '"balance"'),
    (r'^layout = "two-magnet"', 'layout = "three-magnet"', "key 'layout'", "'two-magnet'"),
    (r'^layout = "two-magnet"', 'layout = "four-magnet"', "voltages", "needs 4 voltages"),
    (r'^kind = "rotor"', 'kind = "rotors"', "key 'kind'", "'rotor'"),
    (
        r"^voltages = \[7.5, 2.5\]",
        "voltages = [7.5, 7.5]",
        "voltages",
        "top magnet must be stronger",
    ),
    (r"^voltages = \[7.5, 2.5\]", "voltages = [7.5, 2.5, 1]", "voltages", "needs 2 voltages"),
    (r"^voltages = \[7.5, 2.5\]", "voltages = [-7.5, 2.5]", "voltages", "must be positive"),
    (r"^gravity = 9.80665", "gravity = -9.8", "key 'gravity'", "positive"),
    (r"^pole_corner_far = 0.0375", "pole_corner_far = 0.0075", "key 'magnet'", "must exceed"),
    (
        r"^pole_corner_far = 0.0375",
        "pole_corner_far = 0.2",
        "pole_corner_far",
        "quarter of the rotor circumference",
    ),
    (r"^pole_angle_deg = 15.0", "pole_angle_deg = 90", "key 'magnet.pole_angle_deg'", "[0, 90)"),
    (r"^pole_angle_deg = 15.0", "pole_angle_deg = -15", "key 'magnet.pole_angle_deg'", "[0, 90)"),
    (
        r"^poles = .*$",
        "poles = [[-1000.0, 0.0], [-100.0, 100.0], [-100.0, -100.0]]",
        "control.poles",
        "need 4 poles",
    ),
    (
        r"^poles = .*$",
        "poles = [[-1000.0, 0.0, 1], [-1000.0, 0.0], [-100.0, 100.0], [-100.0, -100.0]]",
        "key 'control.poles[0]'",
        "at most 2 items",
    ),
    (
        r"^poles = .*$",
        "poles = [[-1000.0, 0.0], [-1000.0, 0.0], [-100.0, 100.0], [-100.0, -50.0]]",
        "control.poles",
        "conjugate pairs",
    ),
    (
        r"^input_direction_y = \[3.0, 1.0\]",
        "input_direction_y = [0.0, 0.0]",
        "key 'control.input_direction_y'",
        "zero vector",
    ),
    (
        r"^published_gains = \[\[4570751.1, 11052.9, -565.5, -2200.5\],",
        "published_gains = [[4570751.1, 11052.9, -565.5],",
        "control.published_gains",
        "rows need 4 entries",
    ),
    (r"^harmonics = 25", "harmonics = 0", "key 'eddy.harmonics'", "between 1 and 500 "),
    (r"^\[eddy\]", "[eddy]\nmethod = 'fast'", "key 'eddy.method'", "unknown key"),
]


@pytest.mark.parametrize("old, new, where, words", ROTOR)
def test_rotor_careless_toml(tmp_path, capsys, old, new, where, words):
    f = mutated(tmp_path, "rotor-two-magnet", old, new)
    err = run_bad(capsys, ["rotor", "--system", f, "--json"])
    has(err, "careless.toml", where, words)


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--speed", "1e400"], "--speed"),
        (["--speed", "inf"], "--speed"),
        (["--sweep", ":"], "LO:HI"),
        (["--sweep", "1:2:3"], "LO:HI"),
        (["--sweep", "0:nan"], "finite LO:HI"),
        (["--direction", "1,1,1"], "V1,V2"),
        (["--direction", "1"], "V1,V2"),
        (["--direction", "inf,1"], "finite, non-zero"),
        (["--basin", "1"], "2 <= N <= 100 ("),
        (["--basin", "-3"], "2 <= N <= 100 ("),
        (["--workers", "-2"], "--workers"),
        (["--system", "single-magnet", "--sweep", "0:100"], "single-magnet"),
        (["--system", "single-magnet", "--direction", "1,0"], "single-magnet"),
        (["--system", "single-magnet", "--simulate", "0.01"], "single-magnet"),
        (["--system", "rotor-two-magnet.toml"], "file not found"),
    ],
)
def test_rotor_careless_options(capsys, argv, words):
    has(run_bad(capsys, ["rotor", *argv, "--json"]), words)


# ------------------------------------------------------------------ files and names
@pytest.mark.parametrize("command", [["lgmss"], ["bearing"], ["rotor"], ["mss", "--table"]])
def test_dev_null_is_not_a_description(capsys, command):
    """A device is not a system file (a pipe or device could block the read)."""
    has(run_bad(capsys, [*command, "--system", "/dev/null"]), "/dev/null", "not a regular file")


@pytest.mark.parametrize("command", [["lgmss"], ["bearing"], ["rotor"], ["mss", "--table"]])
def test_file_without_toml_suffix_is_read(tmp_path, capsys, command):
    """An existing file without the .toml suffix is read as TOML (not looked up as a name)."""
    p = tmp_path / "mysystem"
    p.write_text('name = "x"\n', encoding="utf-8")
    has(run_bad(capsys, [*command, "--system", str(p)]), "mysystem", "required key is missing")


@pytest.mark.parametrize("name", ["LGMSS-5COIL", "lgmss_5coil", "5coil"])
def test_misspelt_builtin_name_lists_the_builtins(capsys, name):
    has(run_bad(capsys, ["lgmss", "--system", name]), "no such built-in system", "lgmss-5coil")


def test_unknown_subcommand_and_extra_argument(capsys):
    has(run_bad(capsys, ["lgmss", "extra"]), "unrecognized arguments")
    has(run_bad(capsys, ["levitate"]), "invalid choice")
    has(run_bad(capsys, ["lgmss", "--fields", "Geometry"]), "invalid choice")
