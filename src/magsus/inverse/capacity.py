"""Load capacity of a bias linearization W of a radial bearing (Meeker 1996, eqs. 8.17-8.24).

For a unit force in direction Theta realised with bias ratio zeta (eqs. 8.17-8.18) the stator
flux densities are

    b_s[zeta, Theta, W] = V_s W [zeta; cos Theta / zeta; sin Theta / zeta]     (eq. 8.19)

Every section's density is a constant plus a cosine plus a sine in Theta, so its worst case
over Theta is exactly zeta |a_r| + sqrt(c_r^2 + d_r^2) / zeta with a = V_s W_b, c = V_s W_x,
d = V_s W_y -- the rule of the subroutine GetMaxB of the C listing findw.c (Appendix A.2.1),
no sampling of Theta. The peak b_max[zeta, W] (eq. 8.22) is a maximum of convex functions of
zeta; its minimum over zeta (eq. 8.23, done by a golden-section-like search in the routine
Rule) is found here exactly, among the stationary points of the single terms and the
crossings of pairs of terms. The load capacity is f_max = (b_sat / b_max)^2 (eq. 8.21).

Units: non-dimensional for the Appendix A bearing (b_sat = 1, f in units of a b_sat^2/mu0);
in SI pass ``b_sat`` in T and V_s in T/A, and f_max comes out in N.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.results import Serializable

__all__ = [
    "LoadCapacity",
    "flux_coefficients",
    "peak_flux",
    "optimal_bias_ratio",
    "rule_search",
    "load_capacity",
    "load_capacity_vs_direction",
    "normalize_bias",
    "as_flux_matrix",
]


def as_flux_matrix(stator) -> np.ndarray:
    """The V_s matrix of a :class:`magsus.actuators.stator.StatorFluxMap` or of an array."""
    Vs = getattr(stator, "Vs", stator)
    Vs = np.asarray(Vs, dtype=float)
    if Vs.ndim != 2:
        raise ConfigError(f"V_s must be a 2-d matrix; got shape {Vs.shape}")
    return Vs


def _check_W(W: np.ndarray, n: int) -> np.ndarray:
    W = np.asarray(W, dtype=float)
    if W.ndim < 2 or W.shape[-2:] != (n, 3):
        raise ConfigError(f"W must have shape (..., {n}, 3) (bias, x, y columns); got {W.shape}")
    if not np.all(np.isfinite(W)):
        raise ConfigError("W contains non-finite entries")
    return W


def flux_coefficients(stator, W: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Bias and control flux densities a = V_s W_b, c = V_s W_x, d = V_s W_y (eq. 8.19).

    Parameters
    ----------
    stator : StatorFluxMap or array (R, n)
    W : array (..., n, 3)

    Returns
    -------
    a, c, d : arrays (..., R)
    """
    Vs = as_flux_matrix(stator)
    W = _check_W(W, Vs.shape[1])
    B = np.einsum("ra,...ak->...kr", Vs, W)
    return B[..., 0, :], B[..., 1, :], B[..., 2, :]


def peak_flux(stator, W: np.ndarray, zeta: np.ndarray | float) -> np.ndarray:
    """Worst case over Theta of the peak stator flux density, b_max[zeta, W] (eq. 8.22).

    Exactly the rule of GetMaxB (App. A.2.1): max_r zeta |a_r| + |(c_r, d_r)| / zeta.

    Parameters
    ----------
    stator : StatorFluxMap or array (R, n)
    W : array (..., n, 3)
    zeta : float or array broadcastable against W's leading axes (trailing axis added)

    Returns
    -------
    ndarray
        b_max for each (W, zeta) (units of V_s times current).
    """
    a, c, d = flux_coefficients(stator, W)
    z = np.asarray(zeta, dtype=float)[..., None]
    if not np.all((z > 0) & np.isfinite(z)):
        raise ConfigError("the bias ratio zeta must be positive and finite")
    return np.max(z * np.abs(a) + np.hypot(c, d) / z, axis=-1)


def _min_over_zeta(A: np.ndarray, C: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exact min over zeta > 0 of g(zeta) = max_r (A_r zeta + C_r / zeta), A, C >= 0.

    g is convex; its minimiser is a stationary point sqrt(C_r/A_r) of one term or a crossing
    of two terms, zeta^2 = (C_s - C_r) / (A_r - A_s). All candidates are evaluated.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        single = np.sqrt(C / A)
        dA = A[..., :, None] - A[..., None, :]
        dC = C[..., None, :] - C[..., :, None]
        cross = np.sqrt(dC / dA)
    cand = np.concatenate([single, cross.reshape(*cross.shape[:-2], -1)], axis=-1)
    cand = np.where(np.isfinite(cand) & (cand > 0), cand, np.nan)
    g = np.max(A[..., None, :] * cand[..., :, None] + C[..., None, :] / cand[..., :, None], axis=-1)
    g = np.where(np.isnan(g), np.inf, g)
    k = np.argmin(g, axis=-1)
    zeta = np.take_along_axis(cand, k[..., None], axis=-1)[..., 0]
    return zeta, np.take_along_axis(g, k[..., None], axis=-1)[..., 0]


def optimal_bias_ratio(stator, W: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The bias ratio zeta minimising b_max[zeta, W] and that minimum (eq. 8.23), exactly.

    Returns
    -------
    zeta, b_max : arrays of W's leading shape (floats for one W)

    Raises
    ------
    InfeasibleError
        If W has no bias flux (every a_r = 0) or no control flux (every c_r = d_r = 0):
        then b_max has no minimum at a finite positive zeta.
    """
    a, c, d = flux_coefficients(stator, W)
    A, C = np.abs(a), np.hypot(c, d)
    scale = max(float(np.max(A, initial=0.0)), float(np.max(C, initial=0.0)), 1e-300)
    if np.any(np.max(A, axis=-1) <= 1e-14 * scale):
        raise InfeasibleError(
            "W produces no bias flux (V_s W_b = 0): no bias ratio zeta "
            "minimises the peak flux (eq. 8.23)"
        )
    if np.any(np.max(C, axis=-1) <= 1e-14 * scale):
        raise InfeasibleError("W produces no control flux (V_s W_x = V_s W_y = 0)")
    zeta, g = _min_over_zeta(A, C)
    if np.ndim(zeta) == 0:
        return float(zeta), float(g)
    return zeta, g


def rule_search(stator, W: np.ndarray, iterations: int = 40) -> tuple[float, float]:
    """The bias-ratio search of the C routine Rule (findw.c, App. A.2.1), for comparison.

    Initial estimate H = mean over Theta of ((W_x cos + W_y sin)^2 / W_b^2)^(1/4), bracket
    [0.5H, 1.5H], then ``iterations`` interval reductions keeping 30 % from each side.
    Returns (zeta, b_max). :func:`optimal_bias_ratio` is the exact replacement.
    """
    Vs = as_flux_matrix(stator)
    W = _check_W(W, Vs.shape[1])
    if W.ndim != 2:
        raise ConfigError("rule_search takes one W")
    c1, c2, c3, c4 = (W[:, 0] @ W[:, 0], W[:, 1] @ W[:, 1], W[:, 2] @ W[:, 2], W[:, 1] @ W[:, 2])
    t = np.arange(0.0, 2 * np.pi, np.pi / 300.0)
    H = float(
        np.mean(
            np.sqrt(
                np.sqrt(
                    (2 * np.cos(t) * np.sin(t) * c4 + np.cos(t) ** 2 * c2 + np.sin(t) ** 2 * c3)
                    / c1
                )
            )
        )
    )
    k = [0.5 * H, 0.8 * H, 1.2 * H, 1.5 * H]
    q = [float(peak_flux(Vs, W, z)) for z in k]
    for _ in range(iterations):
        low = int(np.argmin(q))
        if low < 2:
            k[3], q[3] = k[2], q[2]
        else:
            k[0], q[0] = k[1], q[1]
        k[1] = k[0] + 0.3 * (k[3] - k[0]) / 2.0
        k[2] = k[3] - 0.3 * (k[3] - k[0]) / 2.0
        q[1] = float(peak_flux(Vs, W, k[1]))
        q[2] = float(peak_flux(Vs, W, k[2]))
    return k[1], q[1]


def normalize_bias(
    W: np.ndarray, zeta: float | np.ndarray, f_max: float | np.ndarray = 1.0
) -> np.ndarray:
    """W diag(s, 1/s, 1/s) with s = zeta sqrt(f_max): the normalization of findw.c.

    The scale freedom of eq. 6.11 (W'M_jW is unchanged). With ``zeta`` the optimal bias
    ratio of W for a unit force and ``f_max`` its load capacity, the result is the
    convention of the C listing's output (App. A.2.1: "scaled so that the best i_o is 1 and
    saturation occurs at f = f_max"; App. A.1: "the value of i_o should be 1"): its optimal
    bias ratio is 1/sqrt(f_max), so the optimal bias current at the saturation load f_max is
    i_o = 1. Both printed W of the dissertation (case 11 of App. A.2.5, case 2 of App. B.2)
    are in this form. ``f_max = 1`` gives W with optimal bias ratio 1 for a unit force.
    """
    W = np.asarray(W, dtype=float)
    s = (np.asarray(zeta, dtype=float) * np.sqrt(np.asarray(f_max, dtype=float)))[..., None]
    return np.concatenate([W[..., :1] * s[..., None], W[..., 1:] / s[..., None]], axis=-1)


@dataclass(frozen=True)
class LoadCapacity(Serializable):
    """Load capacity of one bias linearization (eqs. 8.21-8.23).

    Attributes
    ----------
    f_max : float
        (b_sat / b_max)^2 for the worst force direction (non-dimensional, or N in SI).
    b_max : float
        min over zeta of max over Theta of the peak stator flux for a unit force.
    zeta : float
        The optimal bias ratio (the bias level of a unit force).
    critical_sections : tuple of int
        Rows of V_s reaching b_max at the optimum (within 1e-9 relative).
    W_normalized : ndarray (n, 3)
        W diag(s, 1/s, 1/s), s = zeta sqrt(f_max) (:func:`normalize_bias`): the optimal
        bias current at the saturation load is i_o = 1, as printed by findw.c.
    """

    f_max: float
    b_max: float
    zeta: float
    critical_sections: tuple[int, ...]
    W_normalized: np.ndarray


def load_capacity(stator, W: np.ndarray, b_sat: float = 1.0) -> LoadCapacity:
    """Load capacity f_max = (b_sat / min_zeta max_Theta |b_s|_inf)^2 of one W (eq. 8.23).

    Parameters
    ----------
    stator : StatorFluxMap or array (R, n)
    W : array (n, 3)
        Bias linearization (columns: bias, x control, y control; eq. 6.12).
    b_sat : float
        Saturation flux density (1 in the non-dimensional form of eq. A.1; T in SI).
    """
    if not (np.isfinite(b_sat) and b_sat > 0):
        raise ConfigError(f"b_sat must be a positive, finite flux density, got {b_sat}")
    Vs = as_flux_matrix(stator)
    W = _check_W(W, Vs.shape[1])
    if W.ndim != 2:
        raise ConfigError("load_capacity takes one W; use optimal_bias_ratio for stacks")
    zeta, b = optimal_bias_ratio(Vs, W)
    a, c, d = flux_coefficients(Vs, W)
    per = zeta * np.abs(a) + np.hypot(c, d) / zeta
    crit = tuple(int(r) for r in np.flatnonzero(per >= b * (1 - 1e-9)))
    f = float((b_sat / b) ** 2)
    return LoadCapacity(f, float(b), float(zeta), crit, normalize_bias(W, zeta, f))


def load_capacity_vs_direction(
    stator, W: np.ndarray, theta: np.ndarray, zeta: float | None = None, b_sat: float = 1.0
) -> np.ndarray:
    """Load capacity for each force direction Theta at a fixed bias ratio (eq. 8.21).

    f_max[zeta, Theta, W] = (b_sat / |V_s W [zeta; cos/zeta; sin/zeta]|_inf)^2: the polar
    curves of Appendix A.1. ``zeta`` defaults to the optimal ratio of eq. 8.23, so the
    minimum over Theta of the curve is f_max of :func:`load_capacity`.

    Parameters
    ----------
    theta : array (T,)
        Force directions in rad from the x axis.

    Returns
    -------
    ndarray (T,)
    """
    Vs = as_flux_matrix(stator)
    W = _check_W(W, Vs.shape[1])
    if zeta is None:
        zeta, _ = optimal_bias_ratio(Vs, W)
    if not (np.isfinite(zeta) and zeta > 0):
        raise ConfigError("the bias ratio zeta must be positive and finite")
    theta = np.asarray(theta, dtype=float)
    a, c, d = flux_coefficients(Vs, W)
    b = zeta * a + (np.cos(theta)[..., None] * c + np.sin(theta)[..., None] * d) / zeta
    return (b_sat / np.max(np.abs(b), axis=-1)) ** 2
