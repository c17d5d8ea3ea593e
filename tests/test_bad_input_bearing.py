"""Bad input to ``magsus bearing`` (plain, ``--faults``, ``--direct-optimal``) and to the
reluctance-actuator TOML model (Meeker 1996 ch. 3) found by the fuzz hunt of findings_H2.md:
each case exits with status 2 and one message naming the option or the file and key and the
reason, never a traceback, NaN, a hang, or a silently accepted nonsense value.

Every CLI case runs ``magsus.cli.main`` in-process and stops at validation; the library cases
solve at most one small failure map with a few starts. The whole file runs in a few seconds.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clihelp import has, run_bad, written
from magsus.cli import main

HEAD = 'name = "x"\nunits = "nondimensional"\narea = 1.0\nturns = 1.0\ngap = 1.0\n'
SYM8 = [22.5 + 45.0 * k for k in range(8)]


def radial(angles, extra: str = "") -> str:
    return "".join(f"[[poles]]\nangle_deg = {a}\n{extra}\n" for a in angles)


def gradients(rows) -> str:
    return "".join(f"[[poles]]\ngap_gradient = {list(r)}\n" for r in rows)


# ---------------------------------------------------------------- 1. worker processes
def test_fault_workers_above_cpu_count_refused_before_any_process(capsys):
    """--fault-workers 10000 used to start ~1900 processes and hang."""
    from magsus.parallel import default_workers

    err = run_bad(
        capsys, ["bearing", "--faults", "--fault-workers", "10000", "--max-failed", "0", "--json"]
    )
    has(err, "--fault-workers 10000", f"has {default_workers()} CPU", "at most")


def test_catalogue_never_starts_more_workers_than_tasks(monkeypatch):
    """solve_catalogue (Meeker 1996 App. A.1 catalogue) asks for at most as many worker
    processes as a level has polishing tasks, even when told to use 64 workers."""
    import concurrent.futures as cf

    import magsus.parallel as par
    from magsus.inverse.fault_catalogue import solve_catalogue
    from magsus.inverse.faults import SearchOptions
    from magsus.systems.radial_bearing import sym8_model

    asked: list[tuple[int, int]] = []

    class Inline(cf.Executor):
        def __init__(self, max_workers=None, **kw):
            self.max_workers = max_workers
            self.tasks = 0

        def submit(self, fn, *a, **kw):
            self.tasks += 1
            f = cf.Future()
            f.set_result(fn(*a, **kw))
            return f

        def shutdown(self, wait=True, **kw):
            asked.append((self.max_workers, self.tasks))

    monkeypatch.setattr(par, "ProcessPoolExecutor", Inline)
    opts = SearchOptions(newton_starts=40, polish=3, analytic_starts=0, polish_analytic=0)
    cat = solve_catalogue(sym8_model(), 0, opts, workers=64)
    assert cat.reference_f_max is not None and cat.reference_f_max > 0
    assert asked, "the polishing should have gone through a pool"
    for max_workers, tasks in asked:
        assert max_workers <= tasks <= 64, asked


# ---------------------------------------------------------------- 2. --iron-width range
@pytest.mark.parametrize("extra", [["--max-failed", "0"], ["--failed", "1"]])
@pytest.mark.parametrize("width", ["1e-300", "1e-160", "1e-100", "0.001", "1e6"])
def test_iron_width_outside_physical_range(capsys, width, extra):
    """1e-300 and 1e-160 raised OverflowError in faults._finish (1/b_max^2)."""
    err = run_bad(capsys, ["bearing", "--faults", "--iron-width", width, *extra, "--json"])
    has(err, "--iron-width must be between 0.01 and 100", "pole-leg width")


# ---------------------------------------------------------------- 3. pole count
def test_500_pole_bearing_refused_at_load(tmp_path, capsys):
    f = written(tmp_path, HEAD + radial([0.72 * k for k in range(500)]))
    err = run_bad(capsys, ["bearing", "--system", f, "--json"])
    has(err, "careless.toml", "key 'poles'", "500 poles", "at most 64 poles")


def test_faults_pole_count_and_catalogue_size_capped(tmp_path, capsys):
    f = written(tmp_path, HEAD + radial([9.0 * k for k in range(40)]))
    has(
        run_bad(capsys, ["bearing", "--system", f, "--faults", "--json"]),
        "careless.toml",
        "at most 32 poles",
        "has 40",
    )
    f = written(tmp_path, HEAD + radial([15.0 * k for k in range(24)]))
    has(
        run_bad(capsys, ["bearing", "--system", f, "--faults", "--max-failed", "3", "--json"]),
        "--max-failed 3",
        "2325 failure maps",
        "at most 1000",
    )


# ---------------------------------------------------------------- 4. misleading messages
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
    """Used to say "K must have shape (n = 4, m >= 1)", "M must have shape (k, n, n)",
    "no W found" or print "realizable" with a W residual of 1.9e286."""
    err = run_bad(capsys, ["bearing", "--system", written(tmp_path, text), "--json"])
    has(err, "careless.toml", *words)
    assert "must have shape" not in err


def test_judge_W_discards_a_W_that_misses_eq_6_11():
    """A W whose residual max|W'M_jW - M_hat_j| (eq. 6.11; M_hat entries 1/2) exceeds 1e-6
    is not printed as a bias linearization, and a far-from-unit force scale is named."""
    from magsus.systems.radial_bearing import W_RESIDUAL_TOL, judge_W

    M = (1e299 * np.eye(3)[None].repeat(2, 0)).tolist()
    d = {
        "M": M,
        "M_unit": "1 (non-dimensional)",
        "W": [[1.0, 0, 0]] * 3,
        "W_residual": 1.933e286,
        "W_method": "newton",
        "W_analytic": None,
        "W_analytic_residual": None,
        "notes": [],
    }
    out = judge_W(d)
    assert out["W"] is None and out["W_residual"] is None and out["W_method"] is None
    assert any("discarded" in n and "1.93e+286" in n for n in out["notes"])
    assert any("far from the unit scale" in n for n in out["notes"])
    assert d["W"] is not None  # the input is not modified
    ok = dict(d, M=np.eye(3)[None].repeat(2, 0).tolist(), W_residual=0.5 * W_RESIDUAL_TOL)
    kept = judge_W(ok)
    assert kept["W"] == ok["W"] and kept["notes"] == []
    nan = judge_W(dict(ok, W_residual=float("nan")))
    assert nan["W"] is None


def test_printed_W_always_satisfies_eq_6_11(tmp_path, capsys):
    """Far from unit scale (a = 1e-14) the Newton search of eqs. 6.19-6.24 (absolute
    tolerances) fails; whatever it finds, a W that is printed meets eq. 6.11 to 1e-6."""
    f = written(tmp_path, HEAD.replace("area = 1.0", "area = 1e-14") + radial([0, 90, 180, 270]))
    assert main(["bearing", "--system", f, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    for key, res in (("W", "W_residual"), ("W_analytic", "W_analytic_residual")):
        assert d[key] is None or d[res] <= 1e-6, (d[res], d["notes"])
    if d["W"] is None:
        assert any("far from the unit scale" in n for n in d["notes"]), d["notes"]


@pytest.mark.parametrize("mode", [["--faults", "--max-failed", "0"], ["--direct-optimal"]])
@pytest.mark.parametrize(
    "old, new, key, shown",
    [
        ("gap = 1.0", "gap = 1e-6", "key 'gap'", "gap = 1e-06"),
        ("turns = 1.0", "turns = 3.0", "key 'turns'", "turns = 3"),
    ],
)
def test_nondimensional_modes_refuse_other_scales(tmp_path, capsys, mode, old, new, key, shown):
    """gap = 1e-6 made --faults report the intact bearing "not linearizable" with an invented
    reference f_max = 1.0, and --direct-optimal "not symmetric enough": both modes work in the
    units of App. A only (currents g_o b_sat/(mu0 N), flux b_sat)."""
    f = written(tmp_path, HEAD.replace(old, new) + radial(SYM8))
    err = run_bad(capsys, ["bearing", "--system", f, *mode, "--json"])
    has(err, "careless.toml", key, "non-dimensional form of App. A", shown)


def test_faults_refuses_SI_files_and_unnormalized_areas(tmp_path, capsys):
    has(
        run_bad(
            capsys, ["bearing", "--system", "asym6", "--faults", "--max-failed", "0", "--json"]
        ),
        "asym6",
        "SI units",
        'units = "nondimensional"',
    )
    f = written(
        tmp_path, HEAD + radial(SYM8[:7]) + f"[[poles]]\nangle_deg = {SYM8[7]}\narea = 2.0\n"
    )
    has(
        run_bad(capsys, ["bearing", "--system", f, "--faults", "--max-failed", "0", "--json"]),
        "key 'poles[7].area'",
        "largest pole area is 2",
    )
    f = written(tmp_path, HEAD.replace("area = 1.0", "area = 0.5") + radial(SYM8))
    has(
        run_bad(capsys, ["bearing", "--system", f, "--direct-optimal", "--json"]),
        "key 'area'",
        "area = 0.5",
    )


def test_reference_f_max_is_never_invented():
    """Without the all-coils-on map there is no reference load capacity (App. A.1): the
    catalogue says None (it used to fall back to another map's f_max or to 1.0)."""
    from magsus.errors import InfeasibleError
    from magsus.inverse.fault_catalogue import solve_catalogue
    from magsus.inverse.faults import SearchOptions
    from magsus.systems.radial_bearing import sym8_model

    opts = SearchOptions(newton_starts=60, polish=3, analytic_starts=0, polish_analytic=0)
    cat = solve_catalogue(sym8_model(), 1, opts, workers=1, cases=["01111111"])
    assert [s.active for s in cat.unique] == ["01111111"]
    assert cat.reference_f_max is None
    with pytest.raises(InfeasibleError, match="no reference load capacity"):
        cat.relative(cat.unique[0])
    assert cat.to_dict()["unique"][0]["relative_load_capacity"] is None


def test_fault_table_without_reference_is_an_error(monkeypatch, capsys):
    """If the intact bearing cannot be linearized, --faults says so (exit 2) instead of
    printing relative load capacities against a made-up reference."""
    import magsus.inverse.fault_catalogue as F
    import magsus.systems.radial_bearing.faults as RF

    def no_reference(model, k, opts, **kw):
        return F.FaultCatalogue(
            (),
            (),
            ({"active": "1" * model.n, "reason": "Theorem 5.2 fails: test"},),
            None,
            0.0,
            opts,
        )

    monkeypatch.setattr(RF, "solve_catalogue", no_reference)
    err = run_bad(
        capsys, ["bearing", "--faults", "--max-failed", "0", "--fault-workers", "1", "--json"]
    )
    has(err, "intact bearing", "Theorem 5.2 fails: test", "no reference load capacity")


# ---------------------------------------------------------------- 5. silent acceptance
NONSENSE = [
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
        HEAD + radial([0, 90, 180, 1e300]),
        ("key 'poles[3].angle_deg'", "between -360 and 360", "1e+300"),
    ),
    (HEAD + radial([0, 90, 180, -361]), ("key 'poles[3].angle_deg'", "-361")),
    (HEAD + radial([0, 1e-8, 90, 180, 270]), ("poles 1 and 2 are at the same angle",)),
    (HEAD + radial([0, 90, 180, 359.9999999999]), ("poles 1 and 4 are at the same angle",)),
]


@pytest.mark.parametrize("text, words", NONSENSE)
def test_nonsense_labels_and_angles_refused(tmp_path, capsys, text, words):
    err = run_bad(capsys, ["bearing", "--system", written(tmp_path, text), "--json"])
    has(err, "careless.toml", *words)


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--iron-width", "0.5"], "--iron-width only applies with --faults"),
        (["--max-failed", "3"], "--max-failed only applies with --faults"),
        (["--bias", "0.25"], "--bias only applies with --direct-optimal"),
        (["--directions", "72"], "--directions only applies with --direct-optimal"),
        (["--faults", "--back-iron", "1.0"], "--back-iron only applies with --direct-optimal"),
        (["--failed", ""], "--failed '' names no coil"),
        (["--failed", " , "], "names no coil"),
        (["--faults", "--failed", ""], "--failed '' names no coil"),
        (["--direct-optimal", "--failed", ""], "--failed '' names no coil"),
    ],
)
def test_options_given_with_their_default_are_not_ignored(capsys, argv, words):
    """An option given with its default value without its mode (or an empty --failed) was
    silently ignored, while --ring-free alone was refused."""
    has(run_bad(capsys, ["bearing", *argv, "--json"]), words)


def test_defaults_still_work_without_the_options(capsys):
    """Tracking given options changes nothing when they are left out."""
    from magsus.cli import build_parser

    a = build_parser().parse_args(["bearing"])
    assert a.iron_width == 0.5 and a.failed == "" and a.max_failed == 3
    assert main(["bearing", "--system", "sym4", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["failed"] == [] and d["W"] is not None and d["W_residual"] <= 1e-6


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
