"""Tables A2-A5: the per-coil coefficients from the geometry (the field engine) against the
printed OPERA values."""

from __future__ import annotations

import numpy as np

from magsus.studies.lgmss.published import CONFIGS, run_configuration
from magsus.systems import planar_array as su
from magsus.systems.planar_array.schema import FIELD_NAMES

COEF_BIG = 0.005  # |v| >= COEF_BIG: compared relatively (5 %), else absolutely (1.5e-3)
ROUNDOFF = 1e-12  # |value| or |deviation| below this (T, T/m, T/m^2) is round-off: 0


def field_unit(name: str) -> str:
    """SI unit of a per-coil coefficient of Tables A2-A5 (at maximum current): B_i in T,
    B_ij in T/m, B_(ij)k in T/m^2."""
    return {2: "T", 3: "T/m", 4: "T/m^2"}[len(name)]


def _snap(v: float) -> float:
    """Round-off (|v| < ROUNDOFF, e.g. 2.5e-18 for a structural zero) shown as 0."""
    return 0.0 if abs(v) < ROUNDOFF else float(v)


def coefficient_comparison(pub: su.CoilCoefficients, geo: su.CoilCoefficients):
    """Per field name: unit, coil-1 values, ratio and worst deviation over all coils.

    Tolerance (issue 2): 5 % for entries of magnitude >= 0.005, 1.5e-3 absolute below.
    A worst deviation is None where no entry falls in its class (e.g. no |v| >= 0.005);
    round-off (below ``ROUNDOFF``, structural zeros) is shown as 0. Returns rows and the
    list of ratios ours/OPERA of every entry >= 0.005 (only those enter the ratio range;
    ratios of smaller entries, e.g. 8-coil Bzz 0.886, are not meaningful at 4 decimals).
    """
    rows, ratios, all_ok = [], [], True
    for k in FIELD_NAMES:
        p, g = pub[k], geo[k]
        big = np.abs(p) >= COEF_BIG
        rel = np.abs(g[big] / p[big] - 1.0) if np.any(big) else None
        small = np.abs(g[~big] - p[~big]) if np.any(~big) else None
        same_sign = bool(np.all(np.sign(g[big]) == np.sign(p[big])))
        ok = bool(
            (rel is None or np.max(rel) <= 0.05)
            and (small is None or np.max(small) <= 1.5e-3)
            and same_sign
        )
        all_ok &= ok
        ratios.extend((g[big] / p[big]).tolist())
        rows.append(
            (
                k,
                field_unit(k),
                _snap(p[0]),
                _snap(g[0]),
                float(g[0] / p[0]) if p[0] != 0 else None,
                None if rel is None else 100.0 * float(np.max(rel)),
                None if small is None else _snap(float(np.max(small))),
                ok,
            )
        )
    return rows, ratios, all_ok


COEFFICIENT_HEADER = (
    "field",
    "unit (per coil at I_max)",
    "coil 1 OPERA",
    "coil 1 ours",
    "ratio ours/OPERA",
    "worst |rel dev| over coils (|v|>=0.005), %",
    "worst |abs dev| (|v|<0.005)",
    "within 5 % / 1.5e-3, same sign",
)


def _small_range(small: list[tuple[float, str]]) -> str:
    """ "lo (where) to hi (where)" of the ratios of the small entries."""
    if not small:
        return "(none)"
    lo, hi = min(small), max(small)
    return f"{lo[0]:.3f} ({lo[1]}) to {hi[0]:.3f} ({hi[1]})"


def coefficient_ratios() -> tuple[np.ndarray, list[tuple[float, str]], bool]:
    """Tables A2-A5 over all arrays: ratios ours/OPERA (|v| >= COEF_BIG), the coil-1 ratios
    of the smaller entries with where they are, and whether every entry is in tolerance."""
    ratios, small, ok_all = [], [], True
    for n in CONFIGS:
        rows, r, ok = coefficient_comparison(
            run_configuration(n, "published").coefficients,
            run_configuration(n, "geometry").coefficients,
        )
        ratios.extend(r)
        ok_all &= ok
        small.extend(
            (row[4], f"{n}-coil {row[0]}")
            for row in rows
            if row[4] is not None and abs(row[2]) < COEF_BIG
        )
    return np.array(ratios), small, ok_all


def coefficient_summary_comparison():
    """Tables A2-A5: every per-coil coefficient from the geometry against OPERA's."""
    from magsus.report.model import Comparison

    ratios, small, ok = coefficient_ratios()
    above = 100 * (np.mean(ratios) - 1)
    return Comparison(
        "All per-coil coefficients of Tables A2-A5 from geometry: within 5 % (|v| >= 0.005) "
        "or 1.5e-3, same sign",
        str(ok),
        "True",
        "5 % / 1.5e-3",
        ok,
        "",
        f"ours are on average {above:+.1f} % relative to OPERA (ratio range "
        f"{ratios.min():.3f}-{ratios.max():.3f} over the {ratios.size} entries "
        "with |v| >= 0.005; smaller entries are compared absolutely and excluded: their "
        "coil-1 ratios range " + _small_range(small) + ")",
    )


def coefficient_table(n: int):
    """Tables A2-A5: per-coil coefficients of the n-coil array, geometry against OPERA."""
    from magsus.report.model import Table

    rows, _, _ = coefficient_comparison(
        run_configuration(n, "published").coefficients,
        run_configuration(n, "geometry").coefficients,
    )
    small_ratios = [f"{r[0]} {r[4]:.3f}" for r in rows if r[4] is not None and abs(r[2]) < COEF_BIG]
    return Table(
        f"{n} coils: per-coil coefficients, geometry (field engine) vs OPERA (Tables A2-A5)",
        COEFFICIENT_HEADER,
        tuple(rows),
        note="Values per coil at maximum current (T, T/m, T/m^2). Entries with |v| >= "
        "0.005 are compared relatively (5 %) and only their ratios enter the ratio "
        "range of the summary comparison; smaller entries are compared absolutely "
        "(1.5e-3), since 4 printed decimals make their ratios meaningless"
        + (f" (coil 1 here: {', '.join(small_ratios)})" if small_ratios else "")
        + ". '-': no entry in that class; deviations below 1e-12 (structural "
        "zeros, round-off) are shown as 0.",
    )
