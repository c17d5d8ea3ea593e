"""The planar-array TOML model (NASA TP-3229: the core of Table A1, the coils of Tables
A2(a)-A5(a), the printed [published] coefficients): a bad description gives one ConfigError
naming the file and the key (magsus.config.load_system), and exit status 2 from
``magsus lgmss`` with one message, never a traceback."""

from importlib import resources

import pytest

from magsus.cli import main
from magsus.config import load_system
from magsus.errors import ConfigError
from magsus.systems.planar_array.schema import LgmssSystem, load_lgmss
from tests.clihelp import builtin_text, has, mutated, run_bad, written
from tests.systems.planar_array.helpers import core_toml

BASE = (resources.files("magsus") / "data" / "lgmss-5coil.toml").read_text(encoding="utf-8")

CASES = [
    # (old text, new text, key, words in the message)
    ("mass = 23.11", 'mass = "heavy"', "core.mass", "valid number"),
    ("count = 5", 'count = "five"', "coils.count", "valid integer"),
    (
        "outer_radius = 0.386",
        "outer_radius = -0.386",
        "coils.outer_radius",
        "must be a positive number",
    ),
    (
        "inner_radius = 0.173",
        "inner_radius = -0.1",
        "coils.inner_radius",
        "must be a positive number",
    ),
    (
        "inner_radius = 0.173",
        "inner_radius = 0.386",
        "coils.inner_radius",
        "must be smaller than outer radius",
    ),
    (
        "inner_radius = 0.173",
        "inner_radius = 0.5",
        "coils.inner_radius",
        "must be smaller than outer radius",
    ),
    ("count = 5", "count = 4", "coils.count", "cannot suspend"),
    (
        "height = 0.9144           # m, h: core centre above the TOP face of the coils",
        "",
        "core.height",
        "required key is missing",
    ),
    ("Bx   = [  0.0216,   0.0067,", "Bx   = [  0.0067,", "published", "'Bx' has 4 values"),
    ("count = 5", "count = 5\ncolour = 3", "coils.colour", "unknown key"),
    (
        "count = 5",
        "count = 5\nangles_deg = [0, 72, 144]",
        "coils.angles_deg",
        "has 3 angles but count = 5",
    ),
    (
        "count = 5",
        "count = 5\nangles_deg = [0, 72, 144, 144, 288]",
        "coils.angles_deg",
        "same angle",
    ),
    ("volume = 2.4711e-3", "volume = 0.0", "core.volume", "must be a positive number"),
]


@pytest.mark.parametrize("old, new, key, words", CASES)
def test_bad_system_message(tmp_path, old, new, key, words):
    assert old in BASE
    p = tmp_path / "bad-system.toml"
    p.write_text(BASE.replace(old, new, 1))
    with pytest.raises(ConfigError) as exc:
        load_system(LgmssSystem, p)
    msg = str(exc.value)
    assert "bad-system.toml" in msg and f"key '{key}'" in msg and words in msg, msg
    assert exc.value.key == key


@pytest.mark.parametrize("old, new, key, words", CASES[:9])
def test_bad_system_cli_exit_2(tmp_path, capsys, old, new, key, words):
    p = tmp_path / "bad-system.toml"
    p.write_text(BASE.replace(old, new, 1))
    assert main(["lgmss", "--system", str(p)]) == 2
    err = capsys.readouterr().err
    assert "bad-system.toml" in err and key in err and words in err
    assert "Traceback" not in err


def test_unknown_builtin_and_missing_file(tmp_path, capsys):
    assert main(["lgmss", "--system", "lgmss-9coil"]) == 2
    assert "no such built-in system" in capsys.readouterr().err
    assert main(["lgmss", "--system", str(tmp_path / "nope.toml")]) == 2
    assert "file not found" in capsys.readouterr().err


def test_published_fields_need_published_table(tmp_path, capsys):
    text = BASE[: BASE.index("[published]")]
    p = tmp_path / "geo-only.toml"
    p.write_text(text)
    s = load_lgmss(p)  # valid without [published] ...
    assert s.published is None
    assert main(["lgmss", "--system", str(p), "--fields", "published"]) == 2  # not for this
    assert "[published]" in capsys.readouterr().err
    assert main(["lgmss", "--system", str(p)]) == 0  # the default is then the geometry


def test_builtins_load():
    for n in (5, 6, 7, 8):
        s = load_lgmss(f"lgmss-{n}coil")
        assert s.coils.count == n and s.coils.equally_spaced


def test_overlapping_coils_are_refused():
    """Side-by-side windings closer than two outer radii cannot be built: an outer radius of
    0.6 m on the 0.7 m circle, or two coils 10 degrees apart, is refused naming the pair, and
    an angle beyond two turns is refused as such."""
    import copy
    import tomllib
    from importlib import resources

    from magsus.config import validate
    from magsus.errors import ConfigError

    data = tomllib.loads(
        (resources.files("magsus") / "data" / "lgmss-5coil.toml").read_text(encoding="utf-8")
    )
    d = copy.deepcopy(data)
    d["coils"]["outer_radius"] = 0.6
    with pytest.raises(ConfigError, match="coils 1 and 2 overlap: their axes are 0.8229 m"):
        validate(LgmssSystem, d, "x.toml")
    d = copy.deepcopy(data)
    d["coils"]["angles_deg"] = [0, 10, 144, 216, 288]
    with pytest.raises(ConfigError, match="coils 1 and 2 overlap"):
        validate(LgmssSystem, d, "x.toml")
    d = copy.deepcopy(data)
    d["coils"]["angles_deg"] = [0, 72, 144, 216, 1e300]
    with pytest.raises(ConfigError, match="within \\+-720"):
        validate(LgmssSystem, d, "x.toml")


# ------------------------------------------------------------------ through `magsus lgmss`
EDITS = [
    # (regular expression, replacement, key, words in the message)
    (r"^mass = 23.11", "mass = nan", "core.mass", "finite"),
    (r"^height = 0.9144 ", "height = inf ", "core.height", "finite"),
    (r"^mass = 23.11", 'mass = "23.11"', "core.mass", "not text"),
    (r"^mass = 23.11", "mass = true", "core.mass", "not true"),
    (r"^mass = 23.11", "mass = -1.0", "core.mass", "positive"),
    (r"^count = 5", "count = 100000", "coils.count", "at most 1000"),
    (r"^count = 5", "count = 3", "coils.count", "at least 5"),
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


@pytest.mark.parametrize("old, new, key, words", EDITS)
def test_bad_edit_of_the_builtin_array(tmp_path, capsys, old, new, key, words):
    """The built-in 5-coil file with one line changed (the regular expression ``old``, first
    match): non-finite, textual, boolean or non-positive numbers, counts out of range or not
    integers, overlapping or coincident coils, published tables of the wrong shape, unknown
    keys, a table given as an array of tables."""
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
def test_bad_edit_without_a_key(tmp_path, capsys, old, new, words):
    """A blank name, a key given twice (not TOML) or a subnormal inertia."""
    f = mutated(tmp_path, "lgmss-5coil", old, new)
    has(run_bad(capsys, ["lgmss", "--system", f, "--json"]), "careless.toml", words)


def test_overflowing_values_are_reported(tmp_path, capsys):
    """A magnetization of 1e300 A/m is named as outside the physical range (the rank tests
    would overflow; never an SVD error)."""
    f = mutated(tmp_path, "lgmss-5coil", "magnetization = 9.54931e5", "magnetization = 9.54931e300")
    err = run_bad(capsys, ["lgmss", "--system", f])
    has(err, "careless.toml", "overflow", "physical range")


def test_missing_published_table_names_the_file(tmp_path, capsys):
    text = builtin_text("lgmss-5coil")
    p = tmp_path / "nopub.toml"
    p.write_text(text[: text.index("[published]")], encoding="utf-8")
    err = run_bad(capsys, ["lgmss", "--system", str(p), "--fields", "published"])
    has(err, "nopub.toml", "key 'published'", "--fields geometry")


def test_core_inside_the_coils(tmp_path, capsys):
    f = mutated(tmp_path, "lgmss-5coil", "height = 0.9144", "height = 1e-6")
    has(run_bad(capsys, ["lgmss", "--system", f]), "into the coils")


def test_coils_at_one_point_are_refused(tmp_path, capsys):
    """All five coils on a circle of radius 1 um: the windings overlap (refused before any
    field is computed; the fields could not be set independently anyway)."""
    text = builtin_text("lgmss-5coil")
    text = text[: text.index("[published]")].replace(
        "location_radius = 0.7", "location_radius = 1e-6"
    )
    f = written(tmp_path, text)
    err = run_bad(capsys, ["lgmss", "--system", f, "--fields", "geometry", "--json"])
    has(err, "careless.toml", "key 'coils'", "overlap", "less than two outer radii")


@pytest.mark.parametrize("value", ["-0.096", "0", "nan", "inf", '"0.096"'])
def test_bad_bxz_in_the_file(tmp_path, value):
    """core.bxz_equilibrium (T/m, imposing B_xz instead of eq 52) must be a positive, finite
    number."""
    p = core_toml(5, tmp_path, {"bxz_equilibrium": f"bxz_equilibrium = {value}"})
    with pytest.raises(ConfigError) as exc:
        load_lgmss(p)
    assert "core.bxz_equilibrium" in str(exc.value)
