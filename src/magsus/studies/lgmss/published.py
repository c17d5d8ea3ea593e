"""The published values of NASA TP-3229 arranged for the report, and the analyses of the
built-in arrays they are set beside (cached: every part of the section reads the same ones).
"""

from __future__ import annotations

from functools import cache

import numpy as np

from magsus.reference import tp3229
from magsus.systems import planar_array as su
from magsus.systems.planar_array.schema import load_lgmss

CONFIGS = {5: "lgmss-5coil", 6: "lgmss-6coil", 7: "lgmss-7coil", 8: "lgmss-8coil"}
YAW_GRID = np.radians(np.arange(0.0, 360.0, 1.0))
"""theta_z of the yaw sweeps of the report, rad (0-359 deg in 1-degree steps)."""


# Published results of TP-3229, arranged for the report: a view of the single transcription
# in magsus.reference.tp3229 (no values of its own). "uncontrolled" shows the legible rows
# whose signs were restored; eigenvector entries the print garbled are None (not compared).
_REPORTED_FIELDS = ("Bx", "Bxxx", "Bxyy", "Bxzz")


def _published_view() -> dict:
    """TP-3229's currents, B_x-null currents, uncontrolled fields and modes, by table."""
    modes, vectors = {}, {}
    for table, rows in tp3229.MODES.items():
        n, case = tp3229.MODE_TABLE_CASE[table]
        modes[table] = (
            n,
            case,
            [(label, abs(lam), "imag" if lam.imag else "real") for lam, label, _ in rows],
        )
        vectors[table] = [
            {**vec, **dict.fromkeys(tp3229.EIGENVECTOR_UNREADABLE.get((table, k), ()))}
            for k, (_, _, vec) in enumerate(rows)
        ]
    return {
        "currents": {
            n: (tp3229.EQUILIBRIUM_CURRENTS_SOURCE[n], cur)
            for n, cur in tp3229.EQUILIBRIUM_CURRENTS.items()
        },
        "bx_null": {
            n: (tp3229.BX_NULL_SOURCE[n], cur) for n, cur in tp3229.BX_NULL_CURRENTS.items()
        },
        "uncontrolled": {
            n: (tp3229.UNCONTROLLED_SOURCE[n], {k: vals[k] for k in _REPORTED_FIELDS})
            for n, vals in tp3229.UNCONTROLLED.items()
        },
        "modes": modes,
        "eigenvectors": vectors,
    }


PUBLISHED = _published_view()

REPAIR_NOTES = (
    "Reading the text: the extraction dropped the minus signs of coils 2..N in Tables "
    "A2-A5 (an entry printed without its leading '0', e.g. '0269', is -0.0269); Bz and Bzz "
    "are printed once with down-arrows (same for all coils); A2(b) coil 2 Bxz must be "
    "-0.0152; the A4(b) rows of coils 3 and 4 are merged (coil 4 restored from coil 5 by "
    "mirror symmetry); A5(b) coils 2 and 4 Bxx '0003' are +0.0003 and coil 8 Bxz '´0174' is "
    "-0.0174. Every table is checked for exact mirror symmetry (y -> -y) and against the "
    "rotation of coil 1's tensors (within 5e-4). Each repair is commented in "
    "magsus/data/lgmss-*.toml.",
    "Table 3's '1.474i' is 4.474i and Table 4's '5.05i' is 5.025i, as their own "
    "eigenvectors show (theta_y = Omega_y/lambda = -0.223i; z = V_z/lambda = -0.199i).",
    "The equilibrium uses Bxz = 0.096 T/m exactly (TP-3229 p. 10; eq 52 with g = 9.81 gives "
    "0.0961) and element (5,3) of eq 40 is -Bxz (eq 53).",
    "W1/W2 and eq 57 are missing from the text. Derived: W2 = diag(vM/Ic, vM/Ic, 1, 1, "
    "vM/mc, vM/mc, vM/mc, 1, 1, 1) (torque rows scaled by vM/Ic, force rows by vM/mc); eq 57 "
    "is eq 54 written in suspended-element axes at yaw theta_z, rows "
    "[-sin K_x + cos K_y; K_z] and the [KF] rows of eq 58.",
    "Away from zero yaw the linearized model needs four second-gradient components the "
    "tables do not print (B_(yy)y, B_(yy)z, B_(yz)z, B_(zz)z); for the printed tables they "
    "are completed from the two traces, coil 1 rotated to each azimuth, and B_(yy)z = "
    "-B_xz/R of an axisymmetric coil (exact for the geometry fields, where the completion "
    "reproduces the engine's full tensors to 1e-7 T/m^2).",
)


@cache
def run_configuration(n: int, fields: str) -> su.SuspensionAnalysis:
    """The full analysis of the n-coil built-in system with the given coefficients."""
    return su.analyze(load_lgmss(CONFIGS[n]), fields)


def match_mode(modes, label: str, kind: str):
    """The '+' member of the pair with this label and kind ('real' or 'imag')."""
    cands = [
        m
        for m in su.plus_modes(modes)
        if m.label == label
        and ((abs(m.eigenvalue.imag) > abs(m.eigenvalue.real)) == (kind == "imag"))
    ]
    return cands[0] if cands else None


def modes_of(res: su.SuspensionAnalysis, case: str):
    """The modes of ``res`` for a table's case: "full", "bxz_only" or "bxz_bx"."""
    return {"full": res.modes, "bxz_only": res.modes_bxz_only, "bxz_bx": res.modes_bxz_bx}[case]
