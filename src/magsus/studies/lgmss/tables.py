"""The summary tables of the planar-array section: equilibrium currents (eq 54), the
minimum-infinity-norm currents, the B_x-null system (eqs 61, 63, 65) and the yaw sweep
(eqs 55-58)."""

from __future__ import annotations

import numpy as np

from magsus.studies.lgmss.published import CONFIGS, YAW_GRID, run_configuration
from magsus.systems import planar_array as su


def _fmt_vec(v) -> str:
    """A current vector as "[+0.1234, -0.5678, ...]"."""
    return "[" + ", ".join(f"{x:+.4f}" for x in v) + "]"


def equilibrium_table():
    """Eq 54: equilibrium currents (minimum 2-norm and minimum inf-norm) of every array."""
    from magsus.report.model import Table

    rows = []
    for n in CONFIGS:
        pub, geo = run_configuration(n, "published"), run_configuration(n, "geometry")
        rows.append(
            (
                f"{n} coils",
                _fmt_vec(pub.equilibrium.currents),
                _fmt_vec(geo.equilibrium.currents),
                _fmt_vec(pub.equilibrium.inf_norm.currents),
            )
        )
    return Table(
        "Equilibrium currents I/Imax (eq 54): printed tables, geometry, minimum inf-norm",
        (
            "configuration",
            "min 2-norm, printed tables",
            "min 2-norm, geometry",
            "min inf-norm (LP), printed tables",
        ),
        tuple(rows),
    )


def inf_norm_table():
    """TP-3229 p. 10 (mentioned, not computed): the minimum-infinity-norm currents."""
    from magsus.report.model import Table

    rows = []
    for n in CONFIGS:
        inf = run_configuration(n, "published").equilibrium.inf_norm
        infg = run_configuration(n, "geometry").equilibrium.inf_norm
        rows.append(
            (
                f"{n} coils",
                inf.two_norm_max_current,
                inf.max_current,
                100 * inf.reduction,
                infg.two_norm_max_current,
                infg.max_current,
                100 * infg.reduction,
            )
        )
    return Table(
        "Minimum-infinity-norm currents (linear program; TP-3229 mentions, does not compute)",
        (
            "configuration",
            "largest |I|/Imax, 2-norm (tables)",
            "largest, inf-norm (tables)",
            "lower by, %",
            "largest, 2-norm (geometry)",
            "largest, inf-norm (geometry)",
            "lower by, %",
        ),
        tuple(rows),
        note="With 5 coils the solution is unique; with 6-8 coils the LP lowers the largest "
        "current. The paper avoided this solution because it can jump with orientation "
        "(ref. 5).",
    )


def bx_null_table():
    """Eqs 61, 63, 65: rank, conditioning and verdict of the B_x-null system."""
    from magsus.report.model import Table

    rows = []
    for n in CONFIGS:
        for label in ("published", "geometry"):
            bx = run_configuration(n, label).bx_null
            rows.append(
                (
                    f"{n} coils",
                    label,
                    bx.rank,
                    bx.exact_rank,
                    float(bx.condition_number),
                    float(bx.tolerance),
                    bx.verdict,
                    None if bx.max_current is None else bx.max_current,
                )
            )
    return Table(
        "B_x-null system [K; K_x] I = [0 0 0 0 Bxz 0] (eqs 61, 63, 65)",
        (
            "configuration",
            "fields",
            "rank at data precision",
            "rank at machine precision",
            "condition number",
            "singular-value threshold",
            "verdict",
            "largest |I|/Imax of the solution",
        ),
        tuple(rows),
        note="For identical, equally spaced coils K_x and K_xz are both proportional to "
        "cos(phi_n): the extended system has rank 5 and B_x cannot be set independently "
        "of B_xz. The printed tables are full rank only at machine precision: their "
        "smallest singular value is below the possible rounding error of the tables "
        "(half a unit of the 4th decimal, Frobenius norm), so the paper's huge currents "
        "come from rounding. With 5 coils there are 6 conditions and 5 currents.",
    )


def yaw_sweeps(n: int) -> tuple[dict, dict]:
    """Eqs 55-58 for both coefficient sets: the yaw sweep and the modes followed along it."""
    sweeps, tracked = {}, {}
    for label in ("published", "geometry"):
        r = run_configuration(n, label)
        sweeps[label] = su.yaw_sweep(r.coefficients, r.core, YAW_GRID)
        tracked[label] = su.track_yaw_modes(r.coefficients, r.core, YAW_GRID)
    return sweeps, tracked


def yaw_rows(n: int, sweeps: dict, tracked: dict) -> list[tuple]:
    """Rows of the yaw-sweep table (eqs 55-58) for the n-coil array."""
    rows = []
    for label, ys in sweeps.items():
        tm = tracked[label]
        sp = tm.spread()
        j = int(np.argmax(sp))
        rows.append(
            (
                f"{n} coils",
                label,
                float(np.max(np.abs(ys.current_sum))),
                float(np.max(ys.sinusoid_residual / ys.amplitude)),
                100 * float(sp[j]),
                tm.labels[j],
                "none"
                if not any(tm.label_changes)
                else ", ".join(f"{lab}: {c}" for lab, c in zip(tm.labels, tm.label_changes) if c),
            )
        )
    return rows


def yaw_table(rows: list[tuple]):
    """Eqs 55-58: current sums, sinusoid fits and eigenvalue spreads over the yaw sweep."""
    from magsus.report.model import Table

    return Table(
        "Yaw sweep 0-360 deg (eqs 55-58), 1-degree steps",
        (
            "configuration",
            "fields",
            "max |sum I_n|",
            "max rms deviation from a sinusoid / amplitude",
            "max spread of |eigenvalue| along a mode, %",
            "mode with that spread",
            "yaw steps where a mode's own label changes",
        ),
        tuple(rows),
        note="Spread = (max - min) / mean of |eigenvalue| over yaw, for each mode followed by "
        "continuity (eigenvalue and eigenvector matched from step to step, not ranked "
        "by magnitude); modes named at yaw 0 by the eigenvector rule of TP-3229 "
        "pp. 10-11.",
    )
