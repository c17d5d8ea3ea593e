"""Bad planar-array system descriptions give one clear ConfigError naming the file and the
key (magsus.config.load_system), and exit status 2 from ``magsus lgmss`` (issue 2, s. 1)."""

from importlib import resources

import pytest

from magsus.cli import main
from magsus.config import load_system
from magsus.errors import ConfigError
from magsus.systems.planar_array.schema import LgmssSystem, load_lgmss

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
    """Side-by-side windings closer than two outer radii cannot be built (found by fuzzing:
    an outer radius of 0.6 m, or 200 coils on the 0.7 m circle, was accepted)."""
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
