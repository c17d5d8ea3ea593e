"""The rotor TOML model (the bearings of Hebbale & Taylor: one, two or four magnets): a bad
file is refused with exit status 2 and one message naming the file, the key and the physical
reason (never NaN or a traceback); values at the caps still load, and directions of extreme
scale are rescaled, not refused.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from magsus.errors import ConfigError
from magsus.systems.rotor.schema import (
    DIRECTION_SCALE,
    MAX_HARMONICS,
    MAX_POLE,
    load_rotor_system,
    normalised_direction,
)
from tests.clihelp import has, mutated, run_bad, run_bad_without_nan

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


EDITS = [
    # (regular expression, replacement, key, words in the message)
    (r"^voltages = \[7.5, 2.5\]", "voltages = [nan, 2.5]", "key 'voltages[0]'", "finite"),
    (r"^voltages = \[7.5, 2.5\]", "voltages = [7.5, inf]", "key 'voltages[1]'", "finite"),
    (r"^mass = 15.6", 'mass = "15.6"', "key 'rotor.mass'", "not text"),
    (r'^gap = "balance"', 'gap = "wide"', "key 'gap'", '"balance"'),
    (r'^gap = "balance"', "gap = nan", "key 'gap'", "finite"),
    (
        r"\[-100.0, 100.0\], \[-100.0, -100.0\]\]",
        "[100.0, 100.0], [100.0, -100.0]]",
        "key 'control.poles'",
        "left half plane",
    ),
    (
        r"^input_direction_y = \[3.0, 1.0\]",
        "input_direction_y = [nan, 1.0]",
        "key 'control.input_direction_y[0]'",
        "finite",
    ),
    (r"\[4570751.1, 11052.9,", "[nan, 11052.9,", "key 'control.published_gains[0][0]'", "finite"),
    (r"^harmonics = 25", "harmonics = true", "key 'eddy.harmonics'", "valid integer"),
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


@pytest.mark.parametrize("old, new, where, words", EDITS)
def test_bad_edit_of_the_builtin_rotor(tmp_path, capsys, old, new, where, words):
    """The built-in two-magnet file with one line changed (the regular expression ``old``,
    first match): non-finite or textual numbers, wrong enumerations and layouts, voltages of
    the wrong number or sign, poles in the right half plane or not in conjugate pairs,
    magnet shapes that do not fit, unknown keys."""
    f = mutated(tmp_path, "rotor-two-magnet", old, new)
    err = run_bad(capsys, ["rotor", "--system", f, "--json"])
    has(err, "careless.toml", where, words)


def test_rotor_overflowing_resistance(tmp_path, capsys):
    f = mutated(tmp_path, "rotor-two-magnet", "resistance = 3.0", "resistance = 1e-300")
    err = run_bad(capsys, ["rotor", "--system", f, "--json"])
    has(err, "key 'magnet.resistance'", "1e-300 ohm is outside any physical range")


def test_toml_direction_of_extreme_scale_is_rescaled(tmp_path):
    """control.input_direction_y = [1e-320, 1e-320] loads as the direction (1, 1); one of
    ordinary size (the printed 3:1) is kept as written."""
    f = mutated(
        tmp_path,
        "rotor-two-magnet",
        r"^input_direction_y = .*$",
        "input_direction_y = [1e-320, 1e-320]",
    )
    assert load_rotor_system(f).control.input_direction_y == (1.0, 1.0)
    assert load_rotor_system("two-magnet").control.input_direction_y == (3.0, 1.0)


@given(a=st.floats(-1e308, 1e308, allow_nan=False), b=st.floats(-1e308, 1e308, allow_nan=False))
@settings(max_examples=300, deadline=None)
def test_normalised_direction_keeps_the_direction(a, b):
    """Invariant: a finite non-zero direction stays parallel (same signs, same ratio), its
    largest component lands in the representable range, and ordinary ones are unchanged."""
    if a == 0 and b == 0:
        with pytest.raises(ValueError, match="zero vector"):
            normalised_direction((a, b))
        return
    u, v = normalised_direction((a, b))
    big = max(abs(u), abs(v))
    assert DIRECTION_SCALE[0] <= big <= DIRECTION_SCALE[1]
    s = max(abs(a), abs(b))
    for x, x0 in ((u, a), (v, b)):  # a component 1e-300 times smaller may underflow to 0
        assert np.sign(x) == np.sign(x0) or (x == 0 and abs(x0) / s < 1e-290)
    # parallel: the cross product of the unit-max forms vanishes (to rounding/underflow)
    assert abs(u / big * (b / s) - v / big * (a / s)) <= 1e-12
    if DIRECTION_SCALE[0] <= s <= DIRECTION_SCALE[1]:
        assert (u, v) == (a, b)
    else:
        assert big == 1.0


@pytest.mark.parametrize(
    "poles, words",
    [
        (
            "[[-1e300, 0.0], [-1e300, 0.0], [-100, 100], [-100, -100]]",
            "beyond any realisable bandwidth",
        ),
        ("[[-1e9, 0.0], [-1e9, 0.0], [-1e8, 1e8], [-1e8, -1e8]]", "at most 100000 1/s"),
        ("[[-1000.0, 0.0], [-1000.0, 0.0], [-1e-300, 100], [-1e-300, -100]]", "decays too slowly"),
    ],
)
def test_design_poles_in_a_physical_range(tmp_path, capsys, poles, words):
    """Design poles beyond any realisable bandwidth (|s| > 1e5 1/s) or decaying too slowly
    (real part -1e-300: a closed loop that is marginal in practice) are refused, naming
    control.poles."""
    f = mutated(tmp_path, "rotor-two-magnet", r"^poles = .*$", f"poles = {poles}")
    run_bad_without_nan(
        capsys, ["rotor", "--system", f, "--json"], "careless.toml", "key 'control.poles'", words
    )


def test_largest_pole_is_accepted(tmp_path):
    f = mutated(
        tmp_path,
        "rotor-two-magnet",
        r"^poles = .*$",
        f"poles = [[-{MAX_POLE}, 0.0], [-1000.0, 0.0], [-100, 100], [-100, -100]]",
    )
    assert load_rotor_system(f).control.poles[0] == (-MAX_POLE, 0.0)


@pytest.mark.parametrize(
    "name, old, new, words",
    [
        (
            "rotor-two-magnet",
            r"^published_gains = \[\[",
            "published_gains = [[1.0, 2.0, 3.0, 4.0], [",
            ("a two-magnet system has 2 gain rows", "shape (2 x 4)", "dE_top, dE_bottom", "got 3"),
        ),
        (
            "rotor-four-magnet",
            r"^published_gains = \[\[",
            "published_gains = [[1, 2, 3, 4, 5, 6, 7, 8], [",
            ("a four-magnet system has 4 gain rows", "shape (4 x 8)", "got 5"),
        ),
        (
            "rotor-single-magnet",
            r"^published_gains = .*$",
            "published_gains = [[261013.13, 1486.86, -92.44], [1, 2, 3]]",
            ("a single-magnet system has 1 gain row", "shape (1 x 3)", "got 2"),
        ),
    ],
)
def test_published_gain_rows_match_the_inputs(tmp_path, capsys, name, old, new, words):
    """control.published_gains needs one row per input (magnet voltage) and one column per
    state: a wrong shape is named with the expected one when --gains published uses it."""
    f = mutated(tmp_path, name, old, new)
    run_bad_without_nan(
        capsys,
        ["rotor", "--system", f, "--gains", "published", "--json"],
        "careless.toml",
        "control.published_gains",
        *words,
    )


@pytest.mark.parametrize("h", ["5000", str(MAX_HARMONICS + 1)])
def test_harmonics_cap(tmp_path, capsys, h):
    """harmonics = 5000 took 52 s for a plain run; the cap is 500 (~5 s)."""
    f = mutated(tmp_path, "rotor-two-magnet", r"^harmonics = 25", f"harmonics = {h}")
    run_bad_without_nan(
        capsys,
        ["rotor", "--system", f, "--json"],
        "careless.toml",
        "key 'eddy.harmonics'",
        "between 1 and 500",
        "run time",
    )


def test_harmonics_at_the_cap_load(tmp_path):
    f = mutated(tmp_path, "rotor-two-magnet", r"^harmonics = 25", f"harmonics = {MAX_HARMONICS}")
    assert load_rotor_system(f).eddy.harmonics == MAX_HARMONICS


@pytest.mark.parametrize(
    "old, new, words",
    [
        (r'^gap = "balance"', "gap = 0.1", ("key 'gap'", "0.1 m is outside 1 um .. 50 mm")),
        (r'^gap = "balance"', "gap = 10.0", ("key 'gap'", "10 m is outside")),
        (
            r"^pole_angle_deg = 15.0",
            "pole_angle_deg = 89.999",
            ("magnet.pole_angle_deg", "89.999 deg lies outside the pole faces", "5.73 .. 28.6 deg"),
        ),
        (r"^diameter = 0.15", "diameter = 15.0", ("rotor.diameter", "outside the pole faces")),
        (r"^voltages = .*$", "voltages = [7.5, -2.5]", ("voltages[1] = -2.5 V is negative",)),
        (
            r"^relative_permeability = 100.0",
            "relative_permeability = 1e-9",
            ("key 'rotor.relative_permeability'", "below 1"),
        ),
        (
            r"^core_relative_permeability = .*$",
            "core_relative_permeability = 0.5",
            ("key 'magnet.core_relative_permeability'", "below 1"),
        ),
        (r"^turns = 800", "turns = 1e300", ("magnet.turns = 1e+300", "alpha = mu0 N^2 A")),
    ],
)
def test_uncontrollable_causes_are_named_in_the_file(tmp_path, capsys, old, new, words):
    """A bearing that cannot be controlled is refused naming the key and the physical
    cause: a gap outside 1 um .. 50 mm, a pole angle outside the pole faces, a negative
    voltage, iron with a relative permeability below 1, turns whose alpha = mu0 N^2 A
    overflows."""
    f = mutated(tmp_path, "rotor-two-magnet", old, new)
    run_bad_without_nan(capsys, ["rotor", "--system", f, "--json"], "careless.toml", *words)


@pytest.mark.parametrize(
    "old, new, words",
    [
        (
            r"^mass = 15.6",
            "mass = 1e6",
            ("weight M g = 9.807e+06 N exceeds the largest net lift", "3509 N"),
        ),
        (r"^gravity = .*$", "gravity = 980.0", ("exceeds the largest net lift",)),
        (
            r"^resistance = 3.0",
            "resistance = 1e8",
            ("exceeds the largest net lift", "bias currents"),
        ),
        (r"^mass = 15.6", "mass = 1e-9", ("even at a 50 mm gap", "more than the weight")),
        (r"^voltages = .*$", "voltages = [7.5e4, 2.5]", ("even at a 50 mm gap",)),
        (r"^turns = 800", "turns = 1e12", ("even at a 50 mm gap",)),
    ],
)
def test_no_balance_says_weight_versus_force(tmp_path, capsys, old, new, words):
    """When no nominal gap balances the weight, the message gives the weight M g and the
    largest net lift (or, for a light rotor, the lift left at a 50 mm gap), with the file
    and the key."""
    f = mutated(tmp_path, "rotor-two-magnet", old, new)
    run_bad_without_nan(
        capsys,
        ["rotor", "--system", f, "--json"],
        "careless.toml",
        "no nominal gap balances the weight",
        "rotor.mass",
        *words,
    )


@pytest.mark.parametrize(
    "old, new, words",
    [
        (r"^mass = 8.91", "mass = 1e6", ("exceeds the largest force", "x0 = -0.2602 mm")),
        (r"^mass = 8.91", "mass = 1e-9", ("even at 50 mm", "x0 = 119.3 m")),
        (r'^gap = "balance"', "gap = 0.001", ("eq 16",)),
        (r"^turns = 800", "turns = 1e300", ("alpha",)),
    ],
)
def test_single_magnet_balance(tmp_path, capsys, old, new, words):
    """The balance gap x0 of the single magnet (eq 16): a weight beyond the largest force
    (x0 = -0.26 mm) or below the force left at 50 mm (x0 = 119 m) is refused with x0; a
    given gap is refused (eq 16 sets it); turns of 1e300 overflow alpha."""
    f = mutated(tmp_path, "rotor-single-magnet", old, new)
    run_bad_without_nan(capsys, ["rotor", "--system", f, "--json"], "careless.toml", *words)


def test_four_magnet_without_x_bias(tmp_path, capsys):
    f = mutated(
        tmp_path, "rotor-four-magnet", r"^voltages = .*$", "voltages = [7.5, 0.0, 2.5, 0.0]"
    )
    run_bad_without_nan(
        capsys,
        ["rotor", "--system", f, "--json"],
        "careless.toml",
        "not controllable",
        "no bias",
        "x axis",
    )


@pytest.mark.parametrize(
    "name, old, new, key",
    [
        (
            "rotor-two-magnet",
            r"^input_direction_y = .*$",
            "input_direction_y = [3.0, 1.0]\ninput_direction_x = [1.0, -1.0]",
            "control.input_direction_x",
        ),
        (
            "rotor-single-magnet",
            r"^poles = .*$",
            "poles = [[-1000.0, 0.0], [-100.0, 100.0], [-100.0, -100.0]]\n"
            "input_direction_x = [1.0, 1.0]",
            "control.input_direction_x",
        ),
        (
            "rotor-single-magnet",
            r"^poles = .*$",
            "poles = [[-1000.0, 0.0], [-100.0, 100.0], [-100.0, -100.0]]\n"
            "input_direction_y = [1.0, 1.0]",
            "control.input_direction_y",
        ),
    ],
)
def test_direction_keys_without_an_axis(tmp_path, capsys, name, old, new, key):
    """An input direction for an axis the layout does not control (x of the two-magnet
    bearing, x and y of the single magnet) is refused, not ignored."""
    f = mutated(tmp_path, name, old, new)
    run_bad_without_nan(
        capsys, ["rotor", "--system", f, "--json"], "careless.toml", key, "remove the key"
    )


def test_library_errors_carry_the_file(tmp_path):
    """The loader names the file and key of a bad value; a built-in given by its short name
    is named by its full name."""
    from magsus.config import read_toml
    from magsus.systems.rotor import load_rotor_system

    f = mutated(tmp_path, "rotor-two-magnet", r'^gap = "balance"', "gap = 0.1")
    with pytest.raises(ConfigError) as exc:
        load_rotor_system(f)
    assert exc.value.source == f and exc.value.key == "gap"
    _, source = read_toml("two-magnet")
    assert source == "built-in system 'rotor-two-magnet'"
    assert load_rotor_system("two-magnet").layout == "two-magnet"
