"""The radial-bearing TOML model (the reluctance actuator of Meeker 1996 ch. 3): a bad file is
refused when it is loaded, with exit status 2 and one message naming the file, the key and the
reason; never a traceback, NaN, a hang, or a nonsense value accepted in silence. And the model
accepts exactly the layouts that make sense: distinct, named force directions and poles that
are separated on the circle.

Every CLI case runs ``magsus.cli.main`` in-process and stops at validation, so the file runs in
a few seconds.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.clihelp import has, run_bad, variant, written
from tests.systems.radial_bearing.helpers import HEAD, gradients, radial


def test_500_pole_bearing_refused_at_load(tmp_path, capsys):
    f = written(tmp_path, HEAD + radial([0.72 * k for k in range(500)]))
    err = run_bad(capsys, ["bearing", "--system", f, "--json"])
    has(err, "careless.toml", "key 'poles'", "500 poles", "at most 64 poles")


# ---------------------------------------------------------------- force matrices
FORCE = [
    # every gap_gradient row zero: the gaps do not depend on the rotor
    (HEAD + gradients([[0, 0]] * 4), ("gap_gradient is zero", "no current produces a force")),
    # gaps of one series loop change by opposite amounts: the forces cancel
    (
        HEAD + 'directions = ["x"]\n' + gradients([[1], [-1]]),
        ("are all zero", "cancel", "series flux loop"),
    ),
    # values each within its unit's physical range whose force scale still underflows
    (
        HEAD.replace("gap = 1.0", "gap = 1e3").replace("area = 1.0", "area = 1e-14")
        + radial([0, 90, 180, 270]),
        ("underflow", "gap 1000", "outside any physical range"),
    ),
    (
        HEAD.replace("area = 1.0", "area = 1e-14").replace("gap = 1.0", "gap = 100.0")
        + radial([0, 90, 180, 270]),
        ("underflow", "area 1e-14"),
    ),
    (
        'name = "x"\nunits = "SI"\narea = 1e-14\nturns = 1\ngap = 10.0\n'
        + radial([0, 90, 180, 270]),
        ("underflow", "N/A^2", "area 1e-14", "SI units"),
    ),
    # and beyond the ranges the value itself is named at load time
    (
        HEAD.replace("gap = 1.0", "gap = 1e300") + radial([0, 90, 180, 270]),
        ("key 'gap'", "1e+300 m is outside any physical range"),
    ),
    (
        HEAD.replace("turns = 1.0", "turns = 1e20") + radial([0, 90, 180, 270]),
        ("overflow", "turns 1e+20"),
    ),
    (
        HEAD + gradients([[1e300, 0], [0, 1e300], [-1e300, 0], [0, -1e300]]),
        ("key 'poles[0].gap_gradient'", "1e+300", "outside any physical range"),
    ),
    (HEAD + "directions = []\n" + gradients([[]] * 3), ("key 'directions'", "is empty")),
    (HEAD + gradients([[]] * 3), ("key 'poles[0].gap_gradient'", "is empty")),
]


@pytest.mark.parametrize("text, words", FORCE)
def test_force_matrices_zero_or_out_of_range(tmp_path, capsys, text, words):
    """Force matrices M_j (eq. 3.16) that vanish, cancel, underflow or overflow are named by
    their cause (the gradient, the series loop, the scale of a, g, N), in the file's terms;
    the message is never a bare shape complaint about K or M."""
    err = run_bad(capsys, ["bearing", "--system", written(tmp_path, text), "--json"])
    has(err, "careless.toml", *words)
    assert "must have shape" not in err


# ---------------------------------------------------------------- bad files
BAD_FILES = [
    # labels and angles
    (
        HEAD + 'directions = ["x", "x"]\n' + radial([0, 90, 180, 270]),
        ("key 'directions'", "'x' is named more than once"),
    ),
    (
        HEAD + 'directions = ["x", "x"]\n' + gradients([[1, 0], [0, 1], [-1, 0], [0, -1]]),
        ("key 'directions'", "'x' is named more than once"),
    ),
    (
        HEAD + 'directions = ["", " "]\n' + radial([0, 90, 180, 270]),
        ("key 'directions'", "direction 1 has an empty name"),
    ),
    (
        HEAD + 'directions = ["x", " "]\n' + gradients([[1, 0], [0, 1], [-1, 0], [0, -1]]),
        ("key 'directions'", "direction 2 has an empty name"),
    ),
    (
        HEAD + 'directions = ["y", "x"]\n' + radial([0, 90, 180, 270]),
        ("directions = ['y', 'x']", '["x", "y"] in this order', "eq. 3.16"),
    ),
    (
        HEAD + 'directions = ["x", "y", "z"]\n' + radial([0, 90, 180, 270]),
        ("directions x, y only",),
    ),
    (
        HEAD + radial([0, 90, 180, 1e300]),
        ("key 'poles[3].angle_deg'", "between -360 and 360", "1e+300"),
    ),
    (HEAD + radial([0, 90, 180, -361]), ("key 'poles[3].angle_deg'", "-361")),
    (HEAD + radial([0, 1e-8, 90, 180, 270]), ("poles 1 and 2 are at the same angle",)),
    (HEAD + radial([0, 90, 180, 359.9999999999]), ("poles 1 and 4 are at the same angle",)),
    # pole tables of the wrong shape or with missing, mixed or unknown keys
    (HEAD + radial([0, 180]), ("at least k + 1 = 3 poles",)),
    (HEAD + "poles = []\n", ("at least k + 1 = 3 poles",)),
    (HEAD, ("key 'poles': required key is missing",)),
    (HEAD + "[poles]\nangle_deg = 0\n", ("key 'poles'",)),
    (
        HEAD + "[[poles]]\nangle_deg = 0\ngap_gradient = [1, 0]\n" + radial([90, 180, 270]),
        ("give exactly one of angle_deg",),
    ),
    (HEAD + "[[poles]]\n" + radial([90, 180, 270]), ("give exactly one of angle_deg",)),
    (
        HEAD + "[[poles]]\nangle_deg = 0\narea = 0\n" + radial([90, 180, 270]),
        ("key 'poles[0].area'",),
    ),
    (
        HEAD + "[[poles]]\nangle_deg = 0\ngap = -1\n" + radial([90, 180, 270]),
        ("key 'poles[0].gap'",),
    ),
    (
        HEAD + "[[poles]]\nangle_deg = 0\ncolour = 'red'\n" + radial([90, 180, 270]),
        ("key 'poles[0].colour': unknown key",),
    ),
    (
        HEAD + "[[poles]]\ngap_gradient = [1, 0, 0]\n" + "[[poles]]\ngap_gradient = [0, 1]\n" * 3,
        ("needs 3 entries",),
    ),
    (
        HEAD + "[[poles]]\ngap_gradient = [[1], 0]\n" + "[[poles]]\ngap_gradient = [0, 1]\n" * 3,
        ("key 'poles[0].gap_gradient[0]'",),
    ),
    (
        HEAD + "[[poles]]\nangle_deg = 0\n" + "[[poles]]\ngap_gradient = [0, 1]\n" * 3,
        ("mix of angle_deg and gap_gradient",),
    ),
    # top-level values
    (
        HEAD.replace("nondimensional", "si") + radial([0, 90, 180, 270]),
        ("units must be 'SI' or 'nondimensional'",),
    ),
    (HEAD.replace("turns = 1.0", "turns = 1e300") + radial([0, 90, 180, 270]), ("overflow",)),
    (HEAD.replace('name = "x"', 'name = "\0"'), ("not valid TOML",)),
]


@pytest.mark.parametrize("text, words", BAD_FILES)
def test_bad_bearing_file_is_refused(tmp_path, capsys, text, words):
    """Duplicate, blank or misordered direction labels, poles at one angle or outside one turn,
    pole tables of the wrong shape, unknown keys, wrong enumerations, overflowing values: one
    message naming the file and what is wrong."""
    err = run_bad(capsys, ["bearing", "--system", written(tmp_path, text), "--json"])
    has(err, "careless.toml", *words)


BUILTIN_EDITS = [
    ("turns = 1.0", "turns = -1.0", "key 'turns'", "positive"),
    ("turns = 1.0", "turns = 0.0", "key 'turns'", "positive"),
    ("angle_deg = 22.5", "angle_deg = nan", "key 'poles[0].angle_deg'", "finite"),
    ("angle_deg = 67.5", "angle_deg = 22.5", "poles 1 and 2", "same angle"),
    ("area = 1.0", 'area = "1"', "key 'area'", "not text"),
    ("gap = 1.0", "gap = 1e-300", "key 'gap'", "1e-300 m is outside any physical range"),
]


@pytest.mark.parametrize("old, new, where, words", BUILTIN_EDITS)
def test_bad_edit_of_the_builtin_bearing(tmp_path, capsys, old, new, where, words):
    """One value of the built-in 8-pole bearing replaced by a negative, zero, non-finite,
    textual or out-of-range one, or a pole moved onto another."""
    f = variant(tmp_path, "sym8", old, new)
    err = run_bad(capsys, ["bearing", "--system", f, "--json"])
    has(err, "bad-system.toml", where, words)


# ---------------------------------------------------------------- properties
LABEL = st.text(alphabet="xyzabt_ \t", min_size=0, max_size=3)


@settings(max_examples=60, deadline=None)
@given(st.lists(LABEL, min_size=1, max_size=4))
def test_direction_labels_accepted_iff_distinct_and_named(labels):
    """The TOML model accepts a general actuator's direction labels exactly when every label
    is non-blank and (after stripping) distinct."""
    from pydantic import ValidationError

    from magsus.systems.radial_bearing.schema import ReluctanceActuatorModel

    k = len(labels)
    rows = np.vstack([np.eye(k), -np.eye(k)]).tolist()
    data = {
        "name": "p",
        "units": "nondimensional",
        "area": 1.0,
        "turns": 1.0,
        "gap": 1.0,
        "directions": labels,
        "poles": [{"gap_gradient": r} for r in rows],
    }
    stripped = [s.strip() for s in labels]
    ok = all(stripped) and len(set(stripped)) == k
    try:
        ReluctanceActuatorModel.model_validate(data)
        accepted = True
    except ValidationError:
        accepted = False
    assert accepted == ok, labels


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-360, 360, allow_nan=False), min_size=3, max_size=10), st.integers(-1, 1))
def test_pole_angles_accepted_iff_separated(angles, turns):
    """Radial-bearing poles are accepted exactly when no two are within 1e-6 deg of each other
    on the circle; a copy of a pole shifted by a whole turn is always refused."""
    from pydantic import ValidationError

    from magsus.systems.radial_bearing.schema import (
        MIN_POLE_SEPARATION_DEG,
        ReluctanceActuatorModel,
    )

    def check(ang):
        data = {
            "name": "p",
            "units": "nondimensional",
            "area": 1.0,
            "turns": 1.0,
            "gap": 1.0,
            "poles": [{"angle_deg": a} for a in ang],
        }
        try:
            ReluctanceActuatorModel.model_validate(data)
            return True
        except ValidationError as exc:
            assert "same angle" in str(exc)
            return False

    a = np.mod(np.array(angles), 360.0)
    d = np.abs(a[:, None] - a[None, :])
    d = np.minimum(d, 360.0 - d)[np.triu_indices(len(a), 1)]
    assert check(angles) == bool(np.all(d >= MIN_POLE_SEPARATION_DEG))
    shifted = angles[0] + 360.0 * turns
    if abs(shifted) <= 360.0:
        assert not check(angles + [shifted])
