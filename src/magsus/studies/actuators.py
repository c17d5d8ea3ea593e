"""Study: quadratic actuators (Meeker 1996, ch. 3, 5, 6, 8.1-8.3, App. A, App. B.1).

:func:`analyze_bearing` wires the stages for one reluctance actuator (M matrices, failed coils,
realizability verdicts, a bias-linearization W, inductance); the ``magsus bearing`` command and
the report call it. :func:`report_section` reproduces the worked examples of the dissertation
beside the published values.

Length: the worked examples of Meeker ch. 3, 5, 6 and 8 (eqs 3.20-3.35, 8.8, App. A) are
one short comparison each; one module keeps the chapter's examples in the order of the text.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from magsus.actuators.quadratic import QuadraticActuator, row_space
from magsus.inverse.bias import analytic_W, bias_residual, find_W
from magsus.inverse.realizability import RealizabilityReport, assess
from magsus.reference import meeker1996 as pub

REPORT_ORDER = 20
REPORT_TITLE = "Quadratic actuators (Meeker 1996)"


# ======================================================================= report
# Published values the report compares against: magsus.reference.meeker1996 (with their
# print repairs). NOTES below are the repairs the report states.

NOTES = (
    "Eqs. 3.25-3.26 are printed with the prefactor a mu0 N^2/g_o^2, but the printed numbers "
    "are already K'M_jK in N/A^2 for a = 1 cm^2, g_o = 1 mm, N = 200 (the prefactor, "
    "5.0265 N/A^2, counts the units twice). Entry (1,1) of eq. 3.25 is 4.762907, printed "
    "4.762 (truncated).",
    "Eqs. 3.22-3.23 are printed with the opposite sign to eq. 3.17; eq. 3.17 is used.",
    "Eq. 3.28 lost its fifth row and eq. 3.35 its fourth row in print (restored by the "
    "circuit and by symmetry).",
    "Appendix A: pole 1 is at 22.5 degrees (brg.dat), not 67.5 as the printed g_j formula "
    "says; M_x entry (5,4) is 0.115485 (printed 0.0115485), (5,6) and (3,8) have their signs "
    "flipped in print, and several printed columns are garbled; the intact entries agree to "
    "the printed 6 digits.",
    "The printed H of eq. 6.19 is corrupted; matset.dat (App. A.2.4) decodes it as every "
    "column pair a <= b of W for each M_j, which is what the Newton iteration uses.",
    "Eq. 9.11 as printed omits the factor 1/2 of df/di = 2H; magsus.actuators.electrical "
    "reports both.",
)


def _cmp(quantity, ours, published, tol, note="", unit=""):
    """A comparison (Comparison keywords) judged within ``tol`` absolute when both numeric."""
    ok = None
    if isinstance(ours, float | int) and isinstance(published, float | int):
        ok = bool(abs(ours - published) <= tol)
    return {
        "quantity": quantity,
        "ours": ours,
        "published": published,
        "tolerance": f"{tol:g} abs",
        "ok": ok,
        "note": note,
        "unit": unit,
    }


def worked_examples() -> dict[str, Any]:
    """Compute every worked example of ch. 3, 5, 6, 8.1-8.3 and App. A (no printing)."""
    from magsus.actuators.circuit import (
        asymmetric_six_pole,
        symmetric_radial_bearing,
        three_dof_actuator,
    )
    from magsus.constants import MU0
    from magsus.inverse.realizability import bias_vector_test, pencil_test

    a6 = asymmetric_six_pole()
    V = a6.V() * 9 * 1e-3 / (MU0 * 200)
    red = a6.actuator().reduce(pub.EQ_3_24_K)
    W83 = find_W(red.M, rng=0)
    d3 = three_dof_actuator()
    b8 = symmetric_radial_bearing(8)
    M8, dM8 = b8.M(), b8.dM()
    b4 = symmetric_radial_bearing(4, first_angle_deg=0.0)
    P4 = np.array([[1, 0, 1], [0, 1, 1], [-1, 0, 1], [0, -1, 1.0]])
    W4 = analytic_W(b4.M(), P4, q=[1.0], failed=[0])
    M1 = np.array([[0, 1, 0], [1, 0, 0], [0, 0, 0.0]])
    M2 = np.array([[0, 0, 1], [0, 0, 0], [1, 0, 0.0]])
    A = np.diag([1.0, -1.0, 0.0])
    B = np.array([[0, 1, 0], [1, 0, 0], [0, 0, 0.0]])
    return {
        "V321": V,
        "red": red.M,
        "W83": W83,
        "M3dof": d3.M(),
        "M8": M8,
        "dM8": dM8,
        "W4": W4,
        "t51_521": pencil_test([M1, M2]),
        "t51_522": pencil_test([A, B]),
        "t52_522": bias_vector_test([A, B]),
        "res88": bias_residual(pub.EQ_8_8_W, red.M),
    }


def all_comparisons() -> list[dict[str, Any]]:
    """Every comparison of the section, as Comparison keyword dicts, in section order."""
    ex = worked_examples()
    return _circuit_comparisons(ex) + _appendix_a_comparisons(ex) + _bias_comparisons(ex)


def _circuit_comparisons(ex: dict) -> list[dict[str, Any]]:
    """Eqs 3.21, 3.25-3.26, 3.33, 3.35: V and the reduced M_j of the ch 3 examples."""
    c = []
    c.append(
        _cmp(
            "eq 3.21: V of the asymmetric 6-pole bearing, entry (3,3), units mu0 N/(9 g_o)",
            float(ex["V321"][2, 2]),
            float(pub.EQ_3_21[2, 2]),
            1e-9,
        )
    )
    c.append(
        _cmp("eq 3.21: V entry (4,4)", float(ex["V321"][3, 3]), float(pub.EQ_3_21[3, 3]), 1e-9)
    )
    c.append(
        _cmp(
            "eq 3.25: K'M_xK entry (2,2)",
            float(ex["red"][0, 1, 1]),
            float(pub.EQ_3_25[1, 1]),
            pub.TOL3,
            unit="N/A^2",
            note="printed numbers are N/A^2 (prefactor counted twice)",
        )
    )
    c.append(
        _cmp(
            "eq 3.25: K'M_xK entry (1,1)",
            float(ex["red"][0, 0, 0]),
            float(pub.EQ_3_25[0, 0]),
            1e-3,
            unit="N/A^2",
            note="printed value truncated (4.762907)",
        )
    )
    c.append(
        _cmp(
            "eq 3.26: K'M_yK entry (2,2)",
            float(ex["red"][1, 1, 1]),
            float(pub.EQ_3_26[1, 1]),
            pub.TOL3,
            unit="N/A^2",
        )
    )
    c.append(
        _cmp(
            "eq 3.26: K'M_yK entry (5,5)",
            float(ex["red"][1, 4, 4]),
            float(pub.EQ_3_26[4, 4]),
            pub.TOL3,
            unit="N/A^2",
        )
    )
    c.append(
        _cmp(
            "eq 3.33: M_x(1,1) in mu0 a N^2/(12 g_o^2)", float(12 * ex["M3dof"][0, 0, 0]), 4.0, 1e-9
        )
    )
    c.append(
        _cmp(
            "eq 3.35: M_beta(2,2) in mu0 d a N^2/(12 g_o^2)",
            float(12 * ex["M3dof"][2, 1, 1]),
            4.0,
            1e-9,
        )
    )
    c.append(
        _cmp(
            "eq 3.35: M_beta row 4 (lost in print), entry (4,2)",
            float(12 * ex["M3dof"][2, 3, 1]),
            -1.0,
            1e-9,
            note="restored by symmetry",
        )
    )
    return c


def _appendix_a_comparisons(ex: dict) -> list[dict[str, Any]]:
    """App A: M_x, M_y and their derivatives of the symmetric 8-pole bearing (repairs noted)."""
    c = []
    c.append(
        _cmp(
            "App A: M_x(1,1)", float(ex["M8"][0, 0, 0]), float(pub.APP_A_MX_TOPLEFT[0, 0]), pub.TOL6
        )
    )
    # Two misprinted entries are compared with their repaired values; the notes say what
    # the text prints (tests/actuators/test_circuit.py pins the misprints themselves).
    c.append(
        _cmp(
            "App A: M_x(5,4) (repaired)",
            float(ex["M8"][0, 4, 3]),
            pub.APP_A_MX_REPAIRS[(4, 3)],
            pub.TOL6,
            note="printed 0.0115485, a print error: the physics and the symmetric "
            "entry (4,5) give 0.115485",
        )
    )
    c.append(
        _cmp(
            "App A: M_x(5,6) (repaired)",
            float(ex["M8"][0, 4, 5]),
            pub.APP_A_MX_REPAIRS[(4, 5)],
            pub.TOL6,
            note="printed -0.0816602, sign flipped in print; the symmetric "
            "entry (6,5) is printed +0.0816602",
        )
    )
    c.append(
        _cmp(
            "App A: M_y(2,3)",
            float(ex["M8"][1, 1, 2]),
            float(pub.APP_A_MY_COLS_1_7[1, 2]),
            pub.TOL6,
        )
    )
    c.append(
        _cmp(
            "App A: dM_x/dx (1,8)",
            float(ex["dM8"][0, 0, 0, 7]),
            float(pub.APP_A_DMX_DX[0, 7]),
            pub.TOL6,
        )
    )
    c.append(
        _cmp(
            "App A: dM_x/dy (1,2)",
            float(ex["dM8"][1, 0, 0, 1]),
            float(pub.APP_A_DMX_DY[0, 1]),
            pub.TOL6,
        )
    )
    c.append(
        _cmp(
            "App A: dM_y/dx (7,8)",
            float(ex["dM8"][0, 1, 6, 7]),
            float(pub.APP_A_DMY_DX_ROWS_7_8[0, 7]),
            pub.TOL6,
        )
    )
    c.append(
        _cmp(
            "App A: dM_y/dy (1,4)",
            float(ex["dM8"][1, 1, 0, 3]),
            float(pub.APP_A_DMY_DY[0, 3]),
            5.1e-9,
        )
    )
    return c


def _bias_comparisons(ex: dict) -> list[dict[str, Any]]:
    """Sections 8.1.1 and 8.3 (a W and its residuals) and Theorems 5.1-5.2 (5.2.1, eq 5.22)."""
    c = []
    w4 = ex["W4"].W
    c.append(
        _cmp(
            "8.1.1: W (coil 1 failed) entry (3,2) = -2/(cq), q = c = 1",
            float(w4[2, 1]),
            -2.0,
            1e-12,
        )
    )
    c.append(_cmp("8.1.1: W entry (2,1) = -q", float(w4[1, 0]), -1.0, 1e-12))
    c.append(
        _cmp(
            "8.3: residual max|W'M_jW - M_hat_j| of our Newton W (eqs 8.6-8.7)",
            float(ex["W83"].residual),
            0.0,
            1e-10,
        )
    )
    c.append(
        _cmp(
            "8.3: residual of the published W of eq 8.8",
            float(ex["res88"]),
            0.0,
            2e-5,
            note="limited by the 6 printed digits",
        )
    )
    c.append(
        _cmp(
            "8.3/eq 8.9: coil 1 bias coefficient (K W)_11",
            float((pub.EQ_3_24_K @ pub.EQ_8_8_W)[0, 0]),
            float(pub.EQ_8_9[0, 0]),
            5.1e-5,
        )
    )
    c.append(
        {
            "quantity": "5.2.1: Theorem 5.1 for the always-singular pencil",
            "ours": "holds" if ex["t51_521"].holds else "fails",
            "published": "holds (s^2 + 1 = 0: no zero crossings)",
            "tolerance": "verdict",
            "ok": bool(ex["t51_521"].holds),
            "note": _plain_reason(ex["t51_521"].reason),
            "unit": "",
        }
    )
    c.append(
        {
            "quantity": "5.3, eq 5.22: Theorem 5.1 / Theorem 5.2",
            "ours": f"{'holds' if ex['t51_522'].holds else 'fails'} / "
            f"{'holds' if ex['t52_522'].holds else 'fails'}",
            "published": "all forces / not with finite slew rate",
            "tolerance": "verdict",
            "ok": bool(ex["t51_522"].holds and ex["t52_522"].holds is False),
            "note": _plain_reason(ex["t52_522"].reason),
            "unit": "",
        }
    )
    return c


def _failed_adjacent(act, nf: int) -> np.ndarray:
    """M_j of ``act`` with coils 1..nf failed and the common null space removed (eq. 3.24)."""
    red, _ = act.without_coils(list(range(nf)))
    K2 = row_space(red.M.reshape(-1, red.n), 1e-10)
    return red.reduce(K2).M


def _plain_reason(text: str) -> str:
    """A verdict reason with the degenerate "at all 0 eigenvalue zero crossings" in words."""
    text = text.replace(
        "is indefinite at all 0 eigenvalue zero crossings and between them",
        "is indefinite at every angle (no eigenvalue crosses zero)",
    )
    import re

    text = text.replace("at all 1 eigenvalue zero crossings", "at its one eigenvalue zero crossing")
    # rounded vectors print a negative zero ("[0.0, -0.0, 1.0]"): show it as 0.0
    return re.sub(r"(?<![\d.])-0\.0(?![\d])", "0.0", text)


def short_verdict(rep: RealizabilityReport) -> str:
    """A one-line verdict for a table cell: the first failing condition with its numbers.

    The full reasons (``Verdict.reason``) are long; tables show this summary and put the
    full text in their note (never a sliced string).
    """
    by = {v.condition: v for v in rep.verdicts}
    failed = [v for v in rep.verdicts if v.holds is False]
    if not failed:
        return "all forces, finite slew rate, W possible"
    v = failed[0]
    ev = v.evidence or {}
    if v.condition == "Prop 5.3":
        return f"Prop 5.3 fails: rank of the diagonals {ev.get('rank')} < k = 2"
    if v.condition == "Theorem 5.1":
        c = ev.get("c", (float("nan"), float("nan")))
        return (
            f"Thm 5.1 fails: pencil semidefinite at theta = "
            f"{np.degrees(np.arctan2(c[1], c[0])):.1f} deg"
        )
    if v.condition == "Theorem 5.2":
        return "Thm 5.2 fails: no bias vector i_o (slew rate unbounded)"
    if v.condition == "Theorem 6.1":
        pre = (
            "all forces, finite slew rate; no W: "
            if by.get("Theorem 5.2") is not None and by["Theorem 5.2"].holds
            else "no W: "
        )
        return f"{pre}Thm 6.1 fails: w = {ev.get('w')} < k + w_hat = {2 + int(ev.get('w_hat', 0))}"
    return f"{v.condition} fails"


def tables() -> list[dict[str, Any]]:
    """The tables of the section, as Table keyword dicts."""
    ex = worked_examples()
    return [_table_8_3(ex), _table_failed_adjacent(ex)]


def _table_8_3(ex: dict) -> dict[str, Any]:
    """Section 8.3: our Newton W of the asymmetric bearing beside the W of eq 8.8."""
    W = ex["W83"].W
    rows = tuple(
        (j + 1, *[round(float(v), 6) for v in W[j]], *[float(v) for v in pub.EQ_8_8_W[j]])
        for j in range(5)
    )
    t1 = {
        "title": "Section 8.3: a W of the asymmetric bearing (ours, Newton) beside eq 8.8",
        "header": ("row", "ours bias", "ours x", "ours y", "eq 8.8 bias", "eq 8.8 x", "eq 8.8 y"),
        "rows": rows,
        "note": "W is not unique (eq 6.11 has a manifold of solutions); both satisfy "
        "eqs 8.6-8.7: residuals "
        f"{ex['W83'].residual:.2e} (ours) and {ex['res88']:.2e} (eq 8.8).",
    }
    return t1


def _table_failed_adjacent(ex: dict) -> dict[str, Any]:
    """Ch 5-6 on App A's bearing: realizability with 0-7 adjacent coils failed."""
    act = QuadraticActuator(ex["M8"])
    rows2 = []
    reasons = []
    yn = {True: "yes", False: "no", None: "n/a"}
    for nf in range(0, 8):
        active = "".join("0" if j < nf else "1" for j in range(8))
        rep = assess(_failed_adjacent(act, nf))
        flags = {v.condition: v.holds for v in rep.verdicts}
        rows2.append(
            (
                active,
                yn[flags["Theorem 5.1"]],
                yn[flags["Theorem 5.2"]],
                yn[flags["Theorem 6.1"]],
                short_verdict(rep),
            )
        )
        shown = [v for v in rep.verdicts if v.holds is False] or [
            v for v in rep.verdicts if v.condition == "Theorem 5.1"
        ]
        reasons.append(
            f"{active}: " + "; ".join(f"{v.condition}: {_plain_reason(v.reason)}" for v in shown)
        )
    t2 = {
        "title": "Symmetric 8-pole bearing with adjacent coils failed: realizability",
        "header": ("coils on", "Thm 5.1", "Thm 5.2", "Thm 6.1", "verdict"),
        "rows": tuple(rows2),
        "note": (
            "Coil string: coil 1 first, 1 = working, 0 = failed. Thm 5.1 (all forces), "
            "Thm 5.2 (finite slew rate) and Thm 6.1 (necessary for a bias "
            "linearization W); w is the largest totally isotropic dimension of a "
            "combination of the M_j and w_hat the common null space. Full reasons "
            "(every failing condition, else Theorem 5.1): " + " | ".join(reasons)
        ),
    }
    return t2


def pencil_cases() -> list[tuple[str, str, np.ndarray]]:
    """The three pencils of the report figure: (title, unit of M, M (2, n, n)).

    The asymmetric 6-pole bearing of Table 3.1 after the null-space reduction of eq. 3.24
    (eqs. 3.25-3.26, N/A^2), and the App. A 8-pole bearing with coils 1-4 and 1-5 failed
    (non-dimensional, a mu0 N^2/g_o^2 with mu0 = 1): Theorem 5.1 holds for the first two and
    fails for the third.
    """

    ex = worked_examples()
    act = QuadraticActuator(ex["M8"])
    nondim = r"$a\mu_0 N^2/g_o^2$, $\mu_0 = 1$"
    return [
        ("asymmetric 6-pole (eqs. 3.25-3.26)", r"N/A$^2$", np.asarray(ex["red"])),
        ("8-pole, coils on 00001111", nondim, _failed_adjacent(act, 4)),
        ("8-pole, coils on 00000111", nondim, _failed_adjacent(act, 5)),
    ]


def semidefinite_intervals(M: np.ndarray) -> list[tuple[float, float]]:
    """Angle intervals (deg, in [0, 180)) where cos(theta) M_1 + sin(theta) M_2 is
    semidefinite (Theorem 5.1 fails there).

    The inertia changes only at the eigenvalue zero crossings (section 5.2.1, eq. 5.20), so
    each interval between adjacent crossings of
    :func:`magsus.inverse.realizability.pencil_test` is classified at its midpoint; an
    interval wrapping through 0/180 deg is returned as two pieces.
    """
    from magsus.inverse.realizability import inertia, pencil_test

    crit = np.sort(np.mod(np.degrees(pencil_test(list(M)).evidence["critical_angles_rad"]), 180.0))
    if crit.size == 0:
        crit = np.array([0.0])
    ext = np.concatenate([crit, [crit[0] + 180.0]])
    scale = max(float(np.max(np.abs(M))), 1e-300) * M.shape[1]
    out = []
    for lo, hi in zip(ext[:-1], ext[1:]):
        t = np.deg2rad(0.5 * (lo + hi))
        p, m, _ = inertia(np.cos(t) * M[0] + np.sin(t) * M[1], 1e-9, scale)
        if p == 0 or m == 0:
            if hi <= 180.0:
                out.append((float(lo), float(hi)))
            else:
                out += [(float(lo), 180.0), (0.0, float(hi - 180.0))]
    return out


def figure_force_map(figdir: Path) -> str | None:
    """Eigenvalues of cos(theta) M_1 + sin(theta) M_2 versus theta (Theorem 5.1).

    Three pencils whose eigenvalues depend on theta (:func:`pencil_cases`); the zero
    crossings found by :func:`magsus.inverse.realizability.pencil_test` (section 5.2.1,
    eq. 5.20) are marked, and where the test finds the pencil semidefinite the angle is
    marked and shaded. theta in [0, 180) deg covers every direction (the pencil at
    theta + 180 deg is the negative).
    """
    from magsus.inverse.realizability import pencil_test
    from magsus.plotting import new_figure, save

    th = np.linspace(0.0, np.pi, 721)
    fig, axs = new_figure(1, 3, size=(12.5, 4.0))
    for ax, (title, unit, M) in zip(axs, pencil_cases()):
        Q = np.cos(th)[:, None, None] * M[0] + np.sin(th)[:, None, None] * M[1]
        ev = np.linalg.eigvalsh(Q)
        for j in range(ev.shape[1]):
            ax.plot(np.degrees(th), ev[:, j], lw=1.2, color=f"C{j}", label=f"eigenvalue {j + 1}")
        ax.axhline(0, color="k", lw=0.6)
        v = pencil_test(list(M))
        crit = np.asarray(v.evidence["critical_angles_rad"], float)
        ax.plot(
            np.degrees(crit),
            np.zeros_like(crit),
            "o",
            mfc="none",
            mec="k",
            ms=7,
            mew=1.4,
            label="zero crossing",
        )
        for j, (lo, hi) in enumerate(semidefinite_intervals(M)):
            ax.axvspan(lo, hi, color="C3", alpha=0.12, label="semidefinite" if j == 0 else None)
        if v.holds:
            verdict = "Thm 5.1 holds: indefinite at every theta"
        else:
            c = v.evidence["c"]
            t_s = float(np.degrees(np.arctan2(c[1], c[0])) % 180.0)
            ax.plot(
                [t_s],
                [0.0],
                "*",
                color="C3",
                ms=13,
                zorder=5,
                label=f"pencil_test: semidefinite at {t_s:.1f} deg",
            )
            verdict = "Thm 5.1 fails: semidefinite"
        ax.set_title(f"{title}\n{verdict}", fontsize=9)
        ax.set_xlabel(r"$\theta$, deg   ($c = (\cos\theta, \sin\theta)$)")
        ax.set_xlim(0, 180)
        ax.set_xticks(np.arange(0, 181, 30))
        ax.set_ylabel(
            r"eigenvalues of $\cos\theta\,M_1 + \sin\theta\,M_2$" + f"\n({unit})", fontsize=8
        )
        ax.legend(fontsize=7, loc="best")
        ax.tick_params(labelsize=8)
    return save(fig, Path(figdir) / "actuators_pencil.png")


def data() -> dict[str, Any]:
    """The results.json entry: the W of section 8.3, residuals and App A's M_j."""
    ex = worked_examples()
    return {
        "W_8_3_ours": ex["W83"].W.tolist(),
        "W_8_3_residual": ex["W83"].residual,
        "W_8_8_published_residual": ex["res88"],
        "M_appendix_A": ex["M8"].tolist(),
    }


def _fig_pencils(figdir: Path):
    """Theorem 5.1 (section 5.2.1, eq 5.20): the pencil eigenvalues of three bearings."""
    from magsus.report.model import Figure

    iv = semidefinite_intervals(pencil_cases()[2][2])
    iv_text = " and ".join(f"{a:.1f}-{b:.1f} deg" for a, b in iv) or "no sampled angle"
    return Figure(
        figure_force_map(figdir),
        "Theorem 5.1 pencil test: eigenvalues of cos(theta) M_1 + sin(theta) M_2 "
        "versus theta (0-180 deg covers every direction; at theta + 180 deg the "
        "pencil is the negative). Circles: eigenvalue zero crossings (section "
        "5.2.1). Left: the asymmetric 6-pole bearing of Table 3.1 after the "
        "reduction of eq. 3.24 (eqs. 3.25-3.26, N/A^2): indefinite at every angle. "
        "Middle and right: the App. A 8-pole bearing (non-dimensional units "
        "a mu0 N^2/g_o^2) with coils 1-4 failed (00001111; coil 1 first, "
        "1 = working): still indefinite everywhere, so all forces can be made "
        "(Theorem 6.1 fails, so there is no bias linearization); with coils 1-5 "
        "failed (00000111) the pencil is semidefinite for theta in "
        f"{iv_text} (shaded, between two zero crossings; star: the angle "
        "pencil_test reports), so forces f with f'c of one sign there cannot "
        "be produced (the rotation-invariant intact bearing "
        "and the examples of eq. 5.22 and section 5.2.1 give theta-independent "
        "eigenvalues and are not drawn).",
    )


def _summary(comps) -> str:
    """The section summary: what is reproduced and the tally."""
    from magsus.report.model import tally

    return (
        "Magnetic-circuit force matrices M_j (ch. 3, App. A), "
        "realizability tests (ch. 5) and generalized bias linearization "
        "(ch. 6, 8.1-8.3) reproduced from the dissertation's worked "
        "examples. Printed matrices with print damage are compared on "
        "their intact entries; each repair is stated in the notes. "
        "Comparisons: {} within tolerance, {} outside, {} not "
        "comparable.".format(*tally(comps))
    )


def report_section(figdir: Path, progress=None):
    """The "Quadratic actuators" report section: worked examples, published vs computed."""
    from magsus.report.model import Comparison, Section, Table

    if progress:
        progress("quadratic actuators: worked examples")
    comps = tuple(Comparison(**c) for c in all_comparisons())
    tabs = tuple(Table(**t) for t in tables())
    return Section(
        REPORT_TITLE,
        summary=_summary(comps),
        comparisons=comps,
        tables=tabs,
        figures=(_fig_pencils(figdir),),
        notes=NOTES,
        data=data(),
    )
