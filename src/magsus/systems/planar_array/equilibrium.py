"""Equilibrium currents of a planar array (TP-3229 eqs 50-58): the controlled-field matrix at a
yaw angle, the minimum-2-norm and minimum-infinity-norm (LP) solutions of eq 54 and the
uncontrolled fields they leave.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.fields import FIELD_NAMES
from magsus.results import Result, Serializable
from magsus.systems.planar_array.coefficients import CoilCoefficients, rotation_z
from magsus.systems.planar_array.core import (
    BXZ_EQUILIBRIUM,
    _check_bxz,
    _finite_scalar,
)

CONTROLLED: tuple[str, ...] = ("By", "Bz", "Bxx", "Bxy", "Bxz")
"""The controlled fields and gradients, in the row order of eq 54."""


ILL_CONDITIONED = 100.0
"""Condition number above which a current solution is flagged ill-conditioned."""


# --------------------------------------------------------------------------------------
# body frame at yaw, controlled-field matrix (eqs 54, 57, 58)
# --------------------------------------------------------------------------------------
def body_frame(coeffs: CoilCoefficients, yaw) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-coil coefficients in suspended-element axes at yaw ``theta_z`` (eqs 12, 17, 58).

    ``B_bar = Tm B``, ``G_bar = Tm G Tm^T`` (eq 58 writes out the rows used), and the same
    for the second gradient, with ``Tm`` the rotation by ``-yaw`` about z.

    Parameters
    ----------
    yaw : float or ndarray (M,)
        theta_z, rad.

    Returns
    -------
    B (M, N, 3), G (M, N, 3, 3), T (M, N, 3, 3, 3)
        SI; M = 1 for a scalar yaw.
    """
    psi = np.atleast_1d(np.asarray(yaw, dtype=float))
    r = rotation_z(psi)  # columns: body axes in inertial coordinates
    B = np.einsum("mai,na->mni", r, coeffs.B)
    G = np.einsum("mai,nab,mbj->mnij", r, coeffs.G, r)
    T = np.einsum("mai,mbj,mck,nabc->mnijk", r, r, r, coeffs.T)
    return B, G, T


def control_matrix(coeffs: CoilCoefficients, yaw=0.0) -> np.ndarray:
    """K of eq 54 (rows By, Bz, Bxx, Bxy, Bxz per unit I/I_max); at yaw, eqs 57-58.

    Eq 57 (missing from the text) is eq 55 with the suspended-element-axis rows
    ``[KT] = [-sin(theta_z) K_x + cos(theta_z) K_y ; K_z]`` (eq 12 with T_m a rotation by
    -theta_z) and ``[KF]`` of eq 58::

        K_xx' = c^2 K_xx + 2 c s K_xy + s^2 K_yy
        K_xy' = -c s K_xx + (c^2 - s^2) K_xy + c s K_yy
        K_xz' = c K_xz + s K_yz

    with c = cos(theta_z), s = sin(theta_z). Vectorized over ``yaw`` (rad).

    Returns
    -------
    ndarray (5, N) for scalar yaw, (M, 5, N) for an array; T and T/m.
    """
    psi = np.atleast_1d(np.asarray(yaw, dtype=float))[:, None]
    c, s = np.cos(psi), np.sin(psi)
    kx, ky, kz = coeffs["Bx"], coeffs["By"], coeffs["Bz"]
    kxx, kxy, kxz, kyy, kyz = (coeffs[k] for k in ("Bxx", "Bxy", "Bxz", "Byy", "Byz"))
    k = np.stack(
        [
            -s * kx + c * ky,
            np.broadcast_to(kz, (psi.shape[0], kz.shape[0])),
            c * c * kxx + 2 * c * s * kxy + s * s * kyy,
            -c * s * kxx + (c * c - s * s) * kxy + c * s * kyy,
            c * kxz + s * kyz,
        ],
        axis=1,
    )
    return k[0] if np.ndim(yaw) == 0 else k


def required_fields(bxz: float = BXZ_EQUILIBRIUM) -> np.ndarray:
    """Right-hand side of eq 54: By = Bz = Bxx = Bxy = 0 (eq 51), Bxz = m_c g/(v M_x)
    (eq 52)."""
    return np.array([0.0, 0.0, 0.0, 0.0, bxz])


# --------------------------------------------------------------------------------------
# equilibrium currents
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class InfNormSolution(Result):
    """Minimum-infinity-norm equilibrium currents (linear program; TP-3229 p. 9 mentions
    but does not compute them).

    A program without solution raises :class:`~magsus.errors.InfeasibleError` in
    :func:`min_inf_norm_currents`, so every result is ``ok``.

    Attributes
    ----------
    currents : ndarray (N,)
        I/I_max.
    max_current : float
        Largest |I/I_max|.
    two_norm_max_current : float
        Largest |I/I_max| of the minimum-2-norm solution.
    reduction : float
        Fractional reduction of the largest current, ``1 - max/two_norm_max``.
    status : str
        One of ``STATUSES``: "optimal" (the linear program was solved) or "zero" (no field
        required, b = 0: all currents zero, no program solved).
    message : str
        The LP solver's message (e.g. "Optimization terminated successfully. (HiGHS Status
        7: Optimal)").

    JSON: the key ``"status"`` holds the solver's message, as ``magsus lgmss --json`` has
    always printed it; the protocol status is written as ``"outcome"`` (and the message
    also as ``"message"``).
    """

    STATUSES = {
        "optimal": "the linear program found the least-max currents",
        "zero": "no field is required (b = 0): all currents are zero",
    }
    OK = frozenset(STATUSES)

    currents: np.ndarray
    max_current: float
    two_norm_max_current: float
    reduction: float
    status: str
    message: str

    _json_rename = {"status": "outcome", "message": "status"}
    _json_extra = ("message",)


def solve_currents(k: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Eq 54 solved for I/I_max: direct inverse when K is square (5 coils), otherwise the
    minimum-2-norm solution of the generalized inverse (ref. 4), ``I = K^T (K K^T)^-1 b``
    (K has full row rank). Vectorized over leading axes of ``k``.

    Raises
    ------
    InfeasibleError
        If K is (numerically) rank deficient, i.e. the fields cannot be set.
    """
    k = np.asarray(k, dtype=float)
    kk = k @ np.swapaxes(k, -1, -2)
    if np.any(np.linalg.cond(kk) > 1e20) or not np.all(np.isfinite(kk)):
        raise InfeasibleError(
            "the controlled-field matrix K of eq 54 is singular: these "
            "coils cannot set By, Bz, Bxx, Bxy and Bxz independently"
        )
    rhs = np.broadcast_to(b, k.shape[:-1])[..., None]
    if k.shape[-1] == k.shape[-2]:
        return np.linalg.solve(k, rhs)[..., 0]
    y = np.linalg.solve(kk, rhs)
    return (np.swapaxes(k, -1, -2) @ y)[..., 0]


LP_RTOL = 1e-9
"""Largest accepted residual of the least-max currents, relative to
``max(max|b|, max_i sum_j |K_ij I_j|)`` (the rounding scale of K I)."""


def min_inf_norm_currents(
    k: np.ndarray, b: np.ndarray, rtol: float = LP_RTOL
) -> tuple[np.ndarray, str]:
    """Currents of least maximum magnitude with ``K I = b``: the linear program
    ``min t  s.t.  K I = b, -t <= I_n <= t`` (scipy HiGHS; TP-3229 p. 9 mentions the
    minimum-infinity-norm solution without computing it).

    HiGHS works to absolute tolerances (1e-7), so the program is solved in scaled form:
    each row of K and b divided by the row's largest |K_ij| (any units of the field rows),
    and the currents by the largest entry of the least-squares solution of the scaled system
    (any unit of current); the result is mapped back and its residual checked. The answer
    is therefore homogeneous: ``I(c K, b) = I(K, b)/c``, ``I(K, c b) = c I(K, b)``.

    Parameters
    ----------
    k : ndarray (M, N)
        Field per unit current (T, T/m per unit I/I_max, or per A).
    b : ndarray (M,)
        Required fields, same units as K times current.
    rtol : float
        Accepted residual ``max|K I - b|`` relative to ``max(max|b|, max_i sum_j |K_ij I_j|)``.

    Returns
    -------
    currents : ndarray (N,)
        In the unit of current of K.
    message : str
        The LP solver's message (the :attr:`InfNormSolution.message`), or "b = 0: all
        currents zero" when no field is required.

    Raises
    ------
    ConfigError
        If K or b is not finite or their shapes disagree.
    InfeasibleError
        If the program has no solution, or the solver's answer does not satisfy K I = b to
        ``rtol``.
    """
    from scipy.optimize import linprog

    k = np.asarray(k, dtype=float)
    b = np.asarray(b, dtype=float)
    if k.ndim != 2 or b.shape != (k.shape[0],):
        raise ConfigError(
            f"K must be a matrix (M, N) and b a vector (M,); got shapes {k.shape} and {b.shape}"
        )
    if not (np.all(np.isfinite(k)) and np.all(np.isfinite(b))):
        raise ConfigError("K and b of the least-max current problem must be finite")
    m, n = k.shape
    row = np.max(np.abs(k), axis=1) if n else np.zeros(m)
    dead = row == 0.0
    if np.any(dead & (b != 0.0)):
        bad = ", ".join(str(i + 1) for i in np.flatnonzero(dead & (b != 0.0)))
        raise InfeasibleError(
            f"minimum-infinity-norm currents: row(s) {bad} of K are zero "
            "but the required field is not: no currents can produce it"
        )
    live = ~dead
    ks = k[live] / row[live, None]
    bs = b[live] / row[live]
    if not np.any(bs):
        return np.zeros(n), "b = 0: all currents zero"
    scale = float(np.max(np.abs(np.linalg.lstsq(ks, bs, rcond=None)[0])))
    if not (math.isfinite(scale) and scale > 0.0):
        raise InfeasibleError("minimum-infinity-norm currents: K I = b has no solution")
    ml = ks.shape[0]
    c = np.zeros(n + 1)
    c[-1] = 1.0
    a_eq = np.hstack([ks, np.zeros((ml, 1))])
    eye = np.eye(n)
    a_ub = np.vstack([np.hstack([eye, -np.ones((n, 1))]), np.hstack([-eye, -np.ones((n, 1))])])
    res = linprog(
        c,
        A_ub=a_ub,
        b_ub=np.zeros(2 * n),
        A_eq=a_eq,
        b_eq=bs / scale,
        bounds=[(None, None)] * n + [(0, None)],
        method="highs",
    )
    if not res.success:
        raise InfeasibleError(f"minimum-infinity-norm currents: {res.message}")
    cur = np.asarray(res.x[:n]) * scale
    resid = float(np.max(np.abs(k @ cur - b)))
    ref = max(float(np.max(np.abs(b))), float(np.max(np.abs(k) @ np.abs(cur))))
    if not resid <= rtol * ref:
        raise InfeasibleError(
            f"minimum-infinity-norm currents: the LP solution misses K I = b by "
            f"{resid / ref:.2e} (relative; accepted {rtol:.0e}): K is too ill-conditioned "
            f"for the solver"
        )
    return cur, str(res.message)


@dataclass(frozen=True)
class Equilibrium(Serializable):
    """Equilibrium suspension currents (eqs 50-54).

    Attributes
    ----------
    currents : ndarray (N,)
        I_o/I_max (eqs 59, 60, 62, 64).
    method : str
        "direct inverse" (N = 5) or "minimum 2-norm (generalized inverse)".
    residual : float
        max |K I - b|, T/m.
    condition_number : float
        Of K.
    inf_norm : InfNormSolution
        The minimum-infinity-norm alternative.
    """

    currents: np.ndarray
    method: str
    residual: float
    condition_number: float
    inf_norm: InfNormSolution
    bxz: float | None = None


def equilibrium(
    coeffs: CoilCoefficients, bxz: float = BXZ_EQUILIBRIUM, yaw: float = 0.0
) -> Equilibrium:
    """Equilibrium currents at yaw ``theta_z`` (eqs 54, 57): By = Bz = Bxx = Bxy = 0 and
    B_xz = ``bxz`` (T/m) in suspended-element axes.

    Parameters
    ----------
    bxz : float
        B_xz required for suspension, T/m (> 0; eq 52 of the core, see
        :meth:`CoreParameters.equilibrium_bxz`; default the paper's 0.096 T/m).
    yaw : float
        theta_z, rad (finite).

    Returns
    -------
    Equilibrium
        Minimum-2-norm currents (direct inverse for 5 coils) and the minimum-inf-norm
        alternative.

    Raises
    ------
    ConfigError
        If ``bxz`` is not a positive finite number or ``yaw`` is not finite.
    InfeasibleError
        If the coils cannot set the five fields (singular K).
    """
    bxz = _check_bxz(bxz)
    yaw = _finite_scalar(yaw, "yaw (theta_z)", "rad")
    k = control_matrix(coeffs, yaw)
    b = required_fields(bxz)
    cur = solve_currents(k, b)
    inf_cur, lp_message = min_inf_norm_currents(k, b)
    two_max = float(np.max(np.abs(cur)))
    inf_max = float(np.max(np.abs(inf_cur)))
    red = 1.0 - inf_max / two_max if two_max > 0.0 else 0.0
    inf = InfNormSolution(
        inf_cur,
        inf_max,
        two_max,
        0.0 if abs(red) < 1e-9 else red,
        status="optimal" if np.any(b) else "zero",
        message=lp_message,
    )
    n = coeffs.n_coils
    method = "direct inverse" if n == 5 else "minimum 2-norm (generalized inverse)"
    return Equilibrium(
        cur, method, float(np.max(np.abs(k @ cur - b))), float(np.linalg.cond(k)), inf, bxz
    )


def uncontrolled_fields(
    coeffs: CoilCoefficients, currents: np.ndarray, yaw: float = 0.0
) -> dict[str, float]:
    """Total fields and gradients at the core for currents I/I_max (Tables 2, 5, 7, 9),
    in suspended-element axes at yaw ``theta_z``.

    Returns
    -------
    dict
        The 15 field names plus B_(xx)y, B_(xx)z, B_(xz)y (equal to Bxyx, Bxzx, Bxyz) ->
        value in T, T/m, T/m^2.
    """
    B, G, T = body_frame(coeffs, float(yaw))
    i = np.asarray(currents, dtype=float)
    b = np.einsum("n,ni->i", i, B[0])
    g = np.einsum("n,nij->ij", i, G[0])
    t = np.einsum("n,nijk->ijk", i, T[0])
    out = {}
    for k in FIELD_NAMES:
        idx = FIELD_NAMES[k]
        out[k] = float((b, g, t)[len(idx) - 1][idx])
    out["Bxxy"] = float(t[0, 0, 1])
    out["Bxxz"] = float(t[0, 0, 2])
    out["Bxzy"] = float(t[0, 2, 1])
    return out
