"""Tables 10.3-10.5 of Meeker (1996): the six Table 10.2 cases solved in the three skid modes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from magsus.inverse import skid as st
from magsus.inverse.limited_skid import limited_skid
from magsus.inverse.unlimited_skid import unlimited_skid
from magsus.reference.meeker1996 import (
    TABLE_10_2_DIRECTIONS,
    TABLE_10_2_POINTS_CM,
    TABLE_10_3,
    TABLE_10_4,
    TABLE_10_5,
)
from magsus.results import Serializable
from magsus.systems.stereotaxis.model import dipole_matrices
from magsus.systems.stereotaxis.schema import COIL_ORDER, MSSSystem, _builtin

# ----------------------------------------------------------------------------------------
# Tables 10.2-10.5: published values as printed, from magsus.reference.meeker1996 (the
# print error of Table 10.5 row 3.2 is in its notes and in ``TABLE_10_5_REPAIRED`` there)
# ----------------------------------------------------------------------------------------


def _by_column(table: dict) -> dict:
    """A Table 10.3-10.5 of magsus.reference (example -> row) as columns."""
    rows = list(table.values())
    out = {
        "currents": [None if r[0] is None else list(r[0]) for r in rows],
        "alpha": [r[1] for r in rows],
    }
    if len(rows[0]) > 2:
        out["skid_deg"] = [r[2] for r in rows]
    return out


PUBLISHED = {
    "10.3": _by_column(TABLE_10_3),
    "10.4": _by_column(TABLE_10_4),
    "10.5": _by_column(TABLE_10_5),
}
"""Tables 10.3-10.5 as printed (Meeker 1996, section 10.2), by column: ``currents`` (A/N per
example; None: no solution printed), ``alpha`` (T/N) and, for 10.4-10.5, ``skid_deg``. Row
3.2 of 10.5 keeps the printed +Z = 2290 (physics: about 290)."""


@dataclass(frozen=True)
class TableSet(Serializable):
    """Our solutions for the six Table 10.2 cases in the three skid modes."""

    none: tuple[st.SkidSolution, ...]
    limited: tuple[st.SkidSolution, ...]
    unlimited: tuple[st.SkidSolution, ...]
    skid_deg: float


def tables(
    system: MSSSystem | None = None, skid_deg: float | None = None, n_starts: int = 200
) -> TableSet:
    """Solve the six cases of Table 10.2 in all three modes (Tables 10.3, 10.4, 10.5)."""
    system = system or _builtin()
    skid_deg = system.default_skid_deg if skid_deg is None else skid_deg
    B, D = dipole_matrices(system, TABLE_10_2_POINTS_CM / 100.0)
    g = system.seed_moment
    F = TABLE_10_2_DIRECTIONS
    ns = tuple(st.no_skid(B[k], D[k], g, F[k], alpha_min=system.alpha_min) for k in range(6))
    # Table 10.4: the skid limit of the dissertation, the disc of eq 10.24
    ls = tuple(
        limited_skid(
            B[k], D[k], g, F[k], eps_max_deg=skid_deg, alpha_min=system.alpha_min, cone="disc"
        )
        for k in range(6)
    )
    us = tuple(unlimited_skid(B[k], D[k], g, F[k], n_starts=n_starts) for k in range(6))
    return TableSet(ns, ls, us, skid_deg)


def sign_matched(ours: np.ndarray, published: np.ndarray) -> tuple[np.ndarray, float]:
    """``(s * ours, s)`` with the sign s of the whole vector that best matches ``published``
    (the unlimited-skid currents are defined up to sign: -i gives the same force)."""
    s = 1.0 if float(np.dot(ours, published)) >= 0 else -1.0
    return s * np.asarray(ours), s


def table_data(system: MSSSystem) -> dict:
    """Tables 10.3-10.5: ours and the published values, with the comparison measures."""
    T = tables(system)
    P = PUBLISHED
    B, D = dipole_matrices(system, TABLE_10_2_POINTS_CM / 100)
    rows: dict[str, list] = {"10.3": [], "10.4": [], "10.5": []}
    for k in range(6):
        s = T.none[k]
        pub = P["10.3"]["currents"][k]
        rows["10.3"].append(
            {
                "example": f"1.{k + 1}",
                "ours": s.currents,
                "published": pub,
                "alpha": s.alpha,
                "alpha_published": P["10.3"]["alpha"][k],
                "status": s.status,
                "max_rel_err": (
                    None
                    if pub is None
                    else float(np.max(np.abs(s.currents / np.array(pub, float) - 1)))
                ),
            }
        )
    for k in range(6):
        s = T.limited[k]
        pub = np.array(P["10.4"]["currents"][k], float)
        cp = float(pub @ pub)
        fpub = st.seed_force(B[k], D[k], system.seed_moment, pub)
        rows["10.4"].append(
            {
                "example": f"2.{k + 1}",
                "ours": s.currents,
                "published": pub,
                "alpha": s.alpha,
                "alpha_published": P["10.4"]["alpha"][k],
                "skid_deg": s.skid_angle_deg,
                "skid_published": P["10.4"]["skid_deg"][k],
                "eps_deg": s.eps_deg,
                "cost": s.cost,
                "cost_published": cp,
                "cheaper_by_pct": 100 * (1 - s.cost / cp),
                "status": s.status,
                "published_force_error": float(
                    np.linalg.norm(fpub - st.unit_vectors(TABLE_10_2_DIRECTIONS[k]))
                ),
            }
        )
    for k in range(6):
        s = T.unlimited[k]
        pub = np.array(P["10.5"]["currents"][k], float)
        c, sg = sign_matched(s.currents, pub)
        ang = s.skid_angle_deg if sg > 0 else 180 - s.skid_angle_deg
        rows["10.5"].append(
            {
                "example": f"3.{k + 1}",
                "ours": c,
                "published": pub,
                "sign": sg,
                "alpha": s.alpha,
                "alpha_published": P["10.5"]["alpha"][k],
                "skid_deg": ang,
                "skid_published": P["10.5"]["skid_deg"][k],
                "n_minima": s.n_minima,
                "minima_costs": [m["cost"] for m in s.minima],
            }
        )
    return {
        "coil_order": list(COIL_ORDER),
        "tables": rows,
        "notes": [
            "Table 10.5 row 3.2 prints +Z = 2290; the physics gives about 290 (print error).",
            "Unlimited-skid currents are defined up to the sign of the whole vector; "
            "ours are shown with the published sign and the skid angle of that sign.",
            "Table 10.4: the dissertation searched a coarse grid; ours is the "
            "refined optimum over the whole 20-degree cone.",
        ],
    }
