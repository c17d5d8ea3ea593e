"""The linearized equations of motion of the suspended core (TP-3229 eqs 30-49): the system
matrix A of eq 40, the input matrix B of eq 49 and the position outputs.
"""

from __future__ import annotations

import numpy as np

from magsus.fields import FIELD_NAMES
from magsus.systems.planar_array.coefficients import CoilCoefficients
from magsus.systems.planar_array.core import CoreParameters
from magsus.systems.planar_array.equilibrium import body_frame

STATE_NAMES: tuple[str, ...] = (
    "Omega_y",
    "Omega_z",
    "theta_y",
    "theta_z",
    "V_x",
    "V_y",
    "V_z",
    "x",
    "y",
    "z",
)
"""State names of eq 30 (rad/s, rad/s, rad, rad, m/s, m/s, m/s, m, m, m)."""

POSITION_STATES: tuple[int, ...] = (2, 3, 7, 8, 9)
"""Indices of the position states theta_y, theta_z, x, y, z (eq 32)."""


# --------------------------------------------------------------------------------------
# linearized model (eqs 34-49)
# --------------------------------------------------------------------------------------
def weighting_matrix(core: CoreParameters) -> np.ndarray:
    """W2 of eqs 40 and 49 (missing from the text, derived): diagonal, ``v M_x / I_c`` on
    the two torque rows (eq 1 with eqs 18-19), ``v M_x / m_c`` on the three force rows
    (eq 6 with eqs 20-22; gravity enters through eq 53), 1 on the kinematic rows
    (eqs 4, 9).

    Returns
    -------
    ndarray (10, 10)
        1/(kg m^2) * A m^2 on torque rows, A m^2/kg on force rows.
    """
    w = np.ones(10)
    w[[0, 1]] = core.moment / core.inertia
    w[[4, 5, 6]] = core.moment / core.mass
    return np.diag(w)


def system_matrix(fields: dict[str, float], core: CoreParameters) -> np.ndarray:
    """The linearized system matrix A of eq 40 (with eq 53 for element (5, 3)).

    ``fields`` holds the fields and gradients at equilibrium (Tables 2, 5, 7, 9; missing
    names are taken as 0, which gives the reduced cases of Tables 1 and 3). Element (5, 3),
    ``m_c g/(v M_x) - 2 B_xz``, is ``-B_xz`` by eq 52 (eq 53).

    Returns
    -------
    ndarray (10, 10)
        1/s^2 on the acceleration rows (rad/s^2 per rad, per m; m/s^2 per rad, per m).
    """
    f = {k: float(fields.get(k, 0.0)) for k in set(FIELD_NAMES) | {"Bxxy", "Bxxz", "Bxzy"}}
    bxxy = fields.get("Bxxy", f["Bxyx"])
    bxxz = fields.get("Bxxz", f["Bxzx"])
    bxzy = fields.get("Bxzy", f["Bxyz"])
    m = np.zeros((10, 10))
    # torque rows (eqs 18, 19): T_y = vM(-theta_y Bx - Bz), T_z = vM(-theta_z Bx + By)
    m[0, 2] = -f["Bx"]
    m[0, 7:10] = [-f["Bxz"], -f["Byz"], -f["Bzz"]]
    m[1, 3] = -f["Bx"]
    m[1, 7:10] = [f["Bxy"], f["Byy"], f["Byz"]]
    # force rows (eqs 20-22 and 26)
    m[4, 2] = -f["Bxz"]  # eq 53
    m[4, 3] = 2.0 * f["Bxy"]
    m[4, 7:10] = [f["Bxxx"], bxxy, bxxz]
    m[5, 2] = f["Byz"]
    m[5, 3] = f["Byy"] - f["Bxx"]
    m[5, 7:10] = [f["Bxyx"], f["Bxyy"], f["Bxyz"]]
    m[6, 2] = f["Bxx"] - f["Bzz"]
    m[6, 3] = f["Byz"]
    m[6, 7:10] = [f["Bxzx"], bxzy, f["Bxzz"]]
    a = weighting_matrix(core) @ m
    # kinematics (eqs 4, 9)
    a[2, 0] = a[3, 1] = 1.0
    a[7, 4] = a[8, 5] = a[9, 6] = 1.0
    return a


def input_matrix(coeffs: CoilCoefficients, core: CoreParameters, yaw: float = 0.0) -> np.ndarray:
    """The input matrix B of eq 49 per unit I/I_max: rows ``-K_z, K_y, 0, 0, K_xx, K_xy,
    K_xz, 0, 0, 0`` weighted by W2.

    Returns
    -------
    ndarray (10, N)
        rad/s^2 and m/s^2 per unit I/I_max.
    """
    B, G, _ = body_frame(coeffs, float(yaw))
    m = np.zeros((10, coeffs.n_coils))
    m[0] = -B[0, :, 2]
    m[1] = B[0, :, 1]
    m[4] = G[0, :, 0, 0]
    m[5] = G[0, :, 0, 1]
    m[6] = G[0, :, 0, 2]
    return weighting_matrix(core) @ m


def output_matrix() -> np.ndarray:
    """C selecting the positions theta_y, theta_z, x, y, z (eq 32), shape (5, 10)."""
    c = np.zeros((5, 10))
    for r, j in enumerate(POSITION_STATES):
        c[r, j] = 1.0
    return c


def reduced_fields(fields: dict[str, float], keep: tuple[str, ...]) -> dict[str, float]:
    """Only B_xz and the names in ``keep`` (Table 1: none; Table 3: ("Bx",))."""
    out = {"Bxz": fields["Bxz"]}
    for k in keep:
        out[k] = fields[k]
    return out
