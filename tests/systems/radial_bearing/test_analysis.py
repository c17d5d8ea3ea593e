"""The standard analysis of a radial bearing (``magsus bearing``): the realizability verdicts
of Meeker (1996) ch. 5 name the condition that fails, and a bias linearization W is printed
only when it meets eq. 6.11."""

from __future__ import annotations

import json

import numpy as np

from magsus.cli import main
from tests.clihelp import has, run_bad, written
from tests.systems.radial_bearing.helpers import HEAD, radial


def test_judge_W_discards_a_W_that_misses_eq_6_11():
    """A W whose residual max|W'M_jW - M_hat_j| (eq. 6.11; M_hat entries 1/2) exceeds 1e-6
    is not printed as a bias linearization, and a far-from-unit force scale is named; the
    input is left as it was."""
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
    assert d["W"] == [[1.0, 0, 0]] * 3 and d["W_residual"] == 1.933e286 and d["notes"] == []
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


def test_poles_on_one_line_cannot_make_all_forces(tmp_path, capsys):
    """Poles at 0 and 180 degrees (and 1e-4 degree further on): no bias vector gives every
    force with a finite current slew rate (Theorem 5.2 fails), and the command says so."""
    f = written(tmp_path, HEAD + radial([0, 180, 0.0001, 180.0001]))
    has(run_bad(capsys, ["bearing", "--system", f, "--json"]), "Theorem 5.2 fails")


def test_identical_gap_gradients_fail_prop_5_3(tmp_path, capsys):
    """Four poles with the same gap gradient [1, 0] pull along x only: the diagonal test of
    Prop 5.3 fails, and the command names it."""
    f = written(tmp_path, HEAD + "[[poles]]\ngap_gradient = [1, 0]\n" * 4)
    has(run_bad(capsys, ["bearing", "--system", f, "--json"]), "Prop 5.3 fails")
