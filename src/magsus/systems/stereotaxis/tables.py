"""Tables 10.3-10.5 of Meeker (1996): the six Table 10.2 cases solved in the three skid modes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from magsus.inverse import skid as st
from magsus.systems.stereotaxis.model import dipole_matrices
from magsus.systems.stereotaxis.schema import COIL_ORDER, MSSSystem, _builtin

# ----------------------------------------------------------------------------------------
# Tables 10.2-10.5 (published values as printed; see the notes for print errors)
# ----------------------------------------------------------------------------------------

TABLE_10_2_POINTS_CM = np.array([
    [1.50, 7.40, -4.68], [2.88, 2.09, -2.89], [-5.78, 0.28, -4.34],
    [4.15, -7.29, 6.79], [5.00, 5.00, 0.00], [-3.30, -4.23, 5.04]])
"""Table 10.2 test points, cm (as printed)."""

TABLE_10_2_DIRECTIONS = np.array([
    [-0.936, 0.338, -0.094], [0.736, -0.624, 0.259], [-0.101, -0.678, -0.727],
    [0.456, -0.234, -0.858], [0.707, 0.707, 0.00], [0.506, -0.046, 0.860]])
"""Table 10.2 desired force directions (as printed, normalised before use)."""

PUBLISHED = {
    "10.3": {  # no skid: currents A/N, alpha T/N (None: no solution printed)
        "currents": [[20161, 20165, 1389, 13041, 14300, 15803],
                     [-3847, 4082, 5616, -1675, -990, 639],
                     [-3735, -5304, -3057, -3112, -2348, -1571],
                     [6496, 6580, 5000, 2805, 2506, 4002],
                     [669, -16, 669, -16, -1359, -1359],
                     None],
        "alpha": [0.0, 40.7, 0.0, 0.0, 0.85, -4.18],
    },
    "10.4": {  # limited skid, 20 degrees
        "currents": [[1196, 855, 856, 191, -477, -1717],
                     [-431, 1068, 1721, 154, -778, -1671],
                     [-610, -2755, 971, 730, 441, 917],
                     [3052, 2709, 1533, -1073, 1994, 1698],
                     [669, -16, 669, -16, -1360, -1360],
                     [600, 1282, -574, -2089, 1214, 577]],
        "alpha": [0.0, 8.05, 0.94, 0.0, 0.85, 0.97],
        "skid_deg": [19.9, 19.9, 8.49, 18.04, 0.0, 8.94],
    },
    "10.5": {  # unlimited skid; row 3.2 +Z printed 2290, physics gives ~290 (print error)
        "currents": [[-1832, -273, 69, 1116, 1025, 226],
                     [135, -1442, 1334, -251, -226, 2290],
                     [362, -298, 1537, -277, -953, -784],
                     [-1132, 942, -1423, 993, 2210, -724],
                     [-31, -849, 31, 849, 0, 0],
                     [-459, 1439, 254, -297, 91, -1186]],
        "alpha": [9.73, 9.08, 8.69, 16.78, 8.09, 10.8],
        "skid_deg": [90.58, 103.68, 83.75, 57.81, 90.0, 118.02],
    },
}
"""Tables 10.3-10.5 as printed (Meeker 1996, pp. for section 10.2)."""


@dataclass(frozen=True)
class TableSet:
    """Our solutions for the six Table 10.2 cases in the three skid modes."""

    none: tuple[st.SkidSolution, ...]
    limited: tuple[st.SkidSolution, ...]
    unlimited: tuple[st.SkidSolution, ...]
    skid_deg: float

    def to_dict(self) -> dict[str, Any]:
        return {"none": [s.to_dict() for s in self.none],
                "limited": [s.to_dict() for s in self.limited],
                "unlimited": [s.to_dict() for s in self.unlimited],
                "skid_deg": self.skid_deg}


def tables(system: MSSSystem | None = None, skid_deg: float | None = None,
           n_starts: int = 200) -> TableSet:
    """Solve the six cases of Table 10.2 in all three modes (Tables 10.3, 10.4, 10.5)."""
    system = system or _builtin()
    skid_deg = system.default_skid_deg if skid_deg is None else skid_deg
    B, D = dipole_matrices(system, TABLE_10_2_POINTS_CM / 100.0)
    g = system.seed_moment
    F = TABLE_10_2_DIRECTIONS
    ns = tuple(st.no_skid(B[k], D[k], g, F[k], alpha_min=system.alpha_min) for k in range(6))
    ls = tuple(st.limited_skid(B[k], D[k], g, F[k], eps_max_deg=skid_deg,
                               alpha_min=system.alpha_min) for k in range(6))
    us = tuple(st.unlimited_skid(B[k], D[k], g, F[k], n_starts=n_starts) for k in range(6))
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
        rows["10.3"].append({
            "example": f"1.{k + 1}", "ours": s.currents, "published": pub,
            "alpha": s.alpha, "alpha_published": P["10.3"]["alpha"][k], "status": s.status,
            "max_rel_err": (None if pub is None else
                            float(np.max(np.abs(s.currents / np.array(pub, float) - 1))))})
    for k in range(6):
        s = T.limited[k]
        pub = np.array(P["10.4"]["currents"][k], float)
        cp = float(pub @ pub)
        fpub = st.seed_force(B[k], D[k], system.seed_moment, pub)
        rows["10.4"].append({
            "example": f"2.{k + 1}", "ours": s.currents, "published": pub,
            "alpha": s.alpha, "alpha_published": P["10.4"]["alpha"][k],
            "skid_deg": s.skid_angle_deg, "skid_published": P["10.4"]["skid_deg"][k],
            "eps_deg": s.eps_deg, "cost": s.cost, "cost_published": cp,
            "cheaper_by_pct": 100 * (1 - s.cost / cp), "status": s.status,
            "published_force_error": float(np.linalg.norm(
                fpub - st.unit_vectors(TABLE_10_2_DIRECTIONS[k])))})
    for k in range(6):
        s = T.unlimited[k]
        pub = np.array(P["10.5"]["currents"][k], float)
        c, sg = sign_matched(s.currents, pub)
        ang = s.skid_angle_deg if sg > 0 else 180 - s.skid_angle_deg
        rows["10.5"].append({
            "example": f"3.{k + 1}", "ours": c, "published": pub, "sign": sg,
            "alpha": s.alpha, "alpha_published": P["10.5"]["alpha"][k],
            "skid_deg": ang, "skid_published": P["10.5"]["skid_deg"][k],
            "n_minima": s.n_minima, "minima_costs": [m["cost"] for m in s.minima]})
    return {"coil_order": list(COIL_ORDER), "tables": rows,
            "notes": ["Table 10.5 row 3.2 prints +Z = 2290; the physics gives about 290 "
                      "(print error).",
                      "Unlimited-skid currents are defined up to the sign of the whole vector; "
                      "ours are shown with the published sign and the skid angle of that sign.",
                      "Table 10.4: the dissertation searched a coarse grid; ours is the "
                      "refined optimum over the whole 20-degree cone."]}
