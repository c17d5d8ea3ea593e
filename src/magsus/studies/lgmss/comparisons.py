"""The comparisons of the planar-array section with TP-3229: equilibrium currents,
uncontrolled fields, the B_x-null problem, controllability and the open-loop modes."""

from __future__ import annotations

import numpy as np

from magsus.studies.lgmss.coefficients import field_unit
from magsus.studies.lgmss.published import PUBLISHED, match_mode, modes_of, run_configuration
from magsus.systems import planar_array as su


def equilibrium_comparisons(n: int) -> list:
    """Eqs 59, 60, 62, 64: the equilibrium currents of the n-coil array (printed tables)."""
    from magsus.report.model import Comparison

    pub = run_configuration(n, "published")
    eqn, want = PUBLISHED["currents"][n]
    return [
        Comparison(
            f"{n} coils, {eqn}: coil {c + 1} equilibrium current",
            float(ours),
            w,
            "0.0002 abs",
            bool(abs(ours - w) <= 2e-4),
            "I/Imax",
        )
        for c, (ours, w) in enumerate(zip(pub.equilibrium.currents, want))
    ]


def uncontrolled_comparisons(n: int) -> list:
    """Tables 2, 5, 7, 9: the uncontrolled fields at the equilibrium (printed tables)."""
    from magsus.report.model import Comparison

    pub = run_configuration(n, "published")
    tab, vals = PUBLISHED["uncontrolled"][n]
    return [
        Comparison(
            f"{n} coils, {tab}: uncontrolled {k}",
            pub.uncontrolled[k],
            w,
            "1e-4 abs",
            bool(abs(pub.uncontrolled[k] - w) <= 1e-4),
            field_unit(k),
            "sign restored" if k in ("Bx", "Bxzz") else "",
        )
        for k, w in vals.items()
    ]


def bx_null_comparisons(n: int) -> list:
    """Eqs 61, 63, 65: the paper-style solution of the B_x-null problem (printed tables)."""
    from magsus.report.model import Comparison

    if n not in PUBLISHED["bx_null"]:
        return []
    bxp = run_configuration(n, "published").bx_null
    eqb, wb = PUBLISHED["bx_null"][n]
    wmax = max(abs(v) for v in wb)
    dev = float(np.max(np.abs(bxp.currents - np.array(wb))) / wmax)
    return [
        Comparison(
            f"{n} coils, {eqb}: largest B_x-null current (paper-style solution)",
            bxp.max_current,
            wmax,
            "1 %",
            bool(abs(bxp.max_current - wmax) <= 0.01 * wmax),
            "I/Imax",
            f"ill-conditioned (condition number {bxp.condition_number:.0f}); exceeds "
            f"the coil limit by a factor of {bxp.max_current:.0f}",
        ),
        Comparison(
            f"{n} coils, {eqb}: all B_x-null currents, max deviation",
            100 * dev,
            0.0,
            "1 % of the largest",
            bool(dev <= 0.01),
            "%",
        ),
    ]


def controllability_comparisons(n: int) -> list:
    """TP-3229 p. 11: controllable from the currents, observable from the positions."""
    from magsus.report.model import Comparison

    out = []
    for label in ("published", "geometry"):
        r = run_configuration(n, label)
        out.append(
            Comparison(
                f"{n} coils ({label} fields): controllable from currents / observable from "
                "positions",
                f"{r.controllable} / {r.observable}",
                "True / True",
                "rank 10",
                bool(r.controllable and r.observable),
                "",
                f"ranks {r.controllability.rank}/{r.observability.rank}, singular-value "
                f"threshold {r.controllability.tol:.1e}/{r.observability.tol:.1e} "
                "(relative 1e-9, balanced states)",
            )
        )
    return out


def _repair_note(table: str, mag: float, kind: str) -> str:
    """The print repair of a published eigenvalue (Tables 3 and 4), else ""."""
    if table == "table3" and kind == "imag":
        return "repaired from '1.474i'"
    return "repaired from '5.05i'" if (table == "table4" and mag == 5.025) else ""


def eigenvalue_comparisons() -> list:
    """Tables 1, 3, 4, 6, 8, 10: open-loop eigenvalues, printed tables and geometry."""
    from magsus.report.model import Comparison

    out = []
    for table, (n, case, modes) in PUBLISHED["modes"].items():
        tname = "Table " + table[5:]
        for label, mag, kind in modes:
            for fields, tol in (("published", 1e-3), ("geometry", 2e-2)):
                m = match_mode(modes_of(run_configuration(n, fields), case), label, kind)
                ours = None if m is None else float(abs(m.eigenvalue))
                out.append(
                    Comparison(
                        f"{n} coils, {tname} ({fields} fields): {label} eigenvalue"
                        + (" (imaginary)" if kind == "imag" else " (real)"),
                        ours if ours is not None else "missing",
                        mag,
                        f"{100 * tol:g} %",
                        bool(ours is not None and abs(ours - mag) <= tol * mag),
                        "rad/s",
                        _repair_note(table, mag, kind),
                    )
                )
    return out


def eigenvector_comparisons() -> list:
    """Tables 1, 3, 4, 6, 8, 10: eigenvectors (printed tables; garbled entries skipped)."""
    from magsus.report.model import Comparison

    out = []
    for table, vecs in PUBLISHED["eigenvectors"].items():
        n, case, modes = PUBLISHED["modes"][table]
        res = run_configuration(n, "published")
        for (label, _, kind), printed in zip(modes, vecs):
            m = match_mode(modes_of(res, case), label, kind)
            worst = float(
                max(
                    abs(complex(v) - complex(printed.get(st, 0.0)))
                    for st, v in zip(su.STATE_NAMES, m.vector)
                    if printed.get(st, 0) is not None
                )
            )
            out.append(
                Comparison(
                    f"{n} coils, Table {table[5:]}: {label} eigenvector, largest deviation of "
                    "the 10 components",
                    worst,
                    0.0,
                    "0.002 abs",
                    bool(worst <= 2e-3),
                    "",
                    "normalized to largest component 1; garbled entries skipped"
                    if any(v is None for v in printed.values())
                    else "normalized to largest component 1",
                )
            )
    return out
