"""The stereotaxis-helmet TOML model (the MSS of Meeker 1996 Table 10.1, or [[coil]] helmets):
a bad file gives one ConfigError naming the file, the key and the reason, and exit status 2
from ``magsus mss``; a region written in the wrong unit is caught by the geometry."""

import re

import pytest

from magsus.config import load_system
from magsus.errors import ConfigError
from magsus.systems import stereotaxis as mw
from tests.clihelp import has, mutated, run_bad


@pytest.mark.parametrize(
    "edit, key, words",
    [
        (("inner_diameter = 0.2800", "inner_diameter = 0.4000", 1), "pairs.x", "smaller than"),
        (("seed_moment = 0.016", "seed_moment = -0.016", 1), "seed_moment", "between 1e-09 and"),
        (("seed_moment = 0.016", "seed_moment = 1e300", 1), "seed_moment", "0.016 A m^2"),
        (("alpha_min = 0.0", "alpha_min = 1e300", 1), "alpha_min", "between 0 and"),
        (("outer_diameter = 0.4110", "outer_diameter = 0.5000", 1), None, "Z coils intersect"),
        (("face_gap = 0.2938", "face_gap = 0.2000", 1), None, "inner face"),
        (("max_current = 100.0", "max_current = 0.0", 1), "pairs.x.max_current", "positive"),
        (("alpha_min = 0.0", "alpha_min = 0.0\nbogus = 1", 1), "bogus", "unknown key"),
    ],
)
def test_bad_system_files(tmp_path, edit, key, words):
    from importlib import resources

    text = (resources.files("magsus") / "data" / "mss.toml").read_text()
    old, new, count = edit
    assert old in text
    p = tmp_path / "bad.toml"
    p.write_text(text.replace(old, new, count))
    with pytest.raises(ConfigError) as exc:
        load_system(mw.MSSSystem, p)
    msg = str(exc.value)
    assert words in msg and "bad.toml" in msg
    if key:
        assert key in msg


EDITS = [
    (r"^seed_moment = 0.016", "seed_moment = nan", "key 'seed_moment'", "finite"),
    (re.escape("x = [-0.10, 0.10]"), "x = [-0.10, inf]", "key 'region.x[1]'", "finite"),
    (
        r"^winding_density = 2.072e6    #",
        "winding_density = 2.072e300    #",
        "key 'pairs.x.winding_density'",
        "turns/m^2 is outside any physical range",
    ),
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


@pytest.mark.parametrize("old, new, where, words", EDITS)
def test_bad_edit_of_the_builtin_mss(tmp_path, capsys, old, new, where, words):
    """The built-in MSS file with one line changed (the regular expression ``old``, first
    match): non-finite or out-of-range numbers, regions with bounds reversed, missing or in
    the wrong unit, missing or unknown tables and keys, coils that cannot be wound."""
    f = mutated(tmp_path, "mss", old, new)
    err = run_bad(
        capsys,
        ["mss", "--system", f, "--point", "0", "0", "0", "--direction", "1", "0", "0", "--json"],
    )
    has(err, "careless.toml", where, words)
