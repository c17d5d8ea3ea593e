"""Electrical side of quadratic actuators: inductance and slew-rate bounds (Meeker 1996 App. B.1).

* :func:`inductance_matrix` - L = diag(N_j) R^-1 N (eq. 3.7), H.
* :func:`slew_rate_bound` - ||di/dt||_2 <= v_o / sigma_max(L) is always realizable (eq. B.4), A/s.
* :func:`slew_rate_realizable` - checks a requested di/dt against eq. B.4.
* :func:`minimum_bias_magnitude` - the smallest scale c of a unit bias direction i_o that keeps
  the worst-direction current slew at f = 0 within eq. B.4 (eqs. 9.6-9.11), A.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.results import Serializable


def inductance_matrix(actuator: Any, x: np.ndarray | None = None) -> np.ndarray:
    """Self and mutual inductances L = diag(N_j) R^-1 N (eq. 3.7), H.

    ``actuator`` is a :class:`magsus.actuators.circuit.ReluctanceActuator`; ``x`` a rotor
    displacement (m). For a non-dimensional actuator (mu0 = 1) L is in units of mu0 N^2 a/g_o.
    L is singular for a coil on every pole: i = (1, ..., 1) links no flux (App. B.2).
    """
    return actuator.inductance(x)


def slew_rate_bound(L: np.ndarray, v_o: float) -> float:
    """v_o / sigma_max(L): any ||di/dt||_2 below it is realizable (eq. B.4), A/s.

    Parameters
    ----------
    L : array_like (n, n)
        Inductance matrix, H.
    v_o : float
        Amplifier voltage limit |v_j| <= v_o, V.
    """
    if not v_o > 0:
        raise ConfigError(f"amplifier voltage v_o must be positive (got {v_o})")
    s = np.linalg.svd(np.asarray(L, dtype=float), compute_uv=False)
    if s[0] <= 0:
        raise ConfigError("the inductance matrix is zero")
    return float(v_o / s[0])


def slew_rate_realizable(di_dt: np.ndarray, L: np.ndarray, v_o: float) -> np.ndarray:
    """Whether requested slew rates satisfy the sufficient condition of eq. B.4.

    ``di_dt`` of shape (n,) or (m, n) in A/s; returns a bool (array).
    """
    d = np.asarray(di_dt, dtype=float)
    return np.linalg.norm(d, axis=-1) <= slew_rate_bound(L, v_o)


@dataclass(frozen=True)
class BiasMagnitude(Serializable):
    """Minimum bias magnitude (eq. 9.11) and the numbers behind it.

    Attributes
    ----------
    c : float
        Minimum magnitude of the bias vector, A (same unit as the currents of M).
    c_as_printed : float
        The value of eq. 9.11 as printed, which uses di/dt = H^+ df/dt (eq. 9.6). Since
        df/di = 2H (eq. 5.21, 7.6) the derivation gives di/dt = (1/2) H^+ df/dt, so the
        printed bound is twice ``c`` (conservative by a factor 2).
    sigma_min_H : float
        Smallest singular value of H[i_o] for the unit bias direction, N/A^2 * A.
    sigma_max_L : float
        Largest singular value of L, H.
    """

    c: float
    c_as_printed: float
    sigma_min_H: float
    sigma_max_L: float


def minimum_bias_magnitude(
    M: np.ndarray, i_o: np.ndarray, L: np.ndarray, v_o: float, dfdt_max: float
) -> BiasMagnitude:
    """Smallest bias scale c so that the worst-direction slew at f = 0 obeys eq. B.4 (eq. 9.11).

    At i = c u (u = i_o/|i_o|), df/dt = 2 c H[u] di/dt; the min-norm di/dt has
    ||di/dt|| <= |df/dt| / (2 c sigma_min(H[u])). Requiring this below v_o / sigma_max(L)
    (eq. B.4) gives c >= |df/dt|_max sigma_max(L) / (2 v_o sigma_min(H)).

    Parameters
    ----------
    M : array_like (k, n, n)
        Force matrices, N/A^2.
    i_o : array_like (n,)
        Bias direction (any scale), satisfying i_o'M_j i_o = 0 (Theorem 5.2).
    L : array_like (n, n)
        Inductance matrix, H.
    v_o : float
        Amplifier voltage, V.
    dfdt_max : float
        Largest force slew rate |df/dt| required, N/s.
    """
    M = np.asarray(M, dtype=float)
    u = np.asarray(i_o, dtype=float)
    nu = np.linalg.norm(u)
    if nu == 0:
        raise ConfigError("the bias direction i_o is zero")
    u = u / nu
    H = np.einsum("a,jab->jb", u, M)
    sH = float(np.linalg.svd(H, compute_uv=False)[-1])
    if sH <= 1e-12 * max(float(np.max(np.abs(M))), 1e-300):
        raise InfeasibleError(
            "H[i_o] is rank deficient: this bias direction cannot move the "
            "force away from zero with a finite slew rate (Theorem 5.2)"
        )
    sL = float(np.linalg.svd(np.asarray(L, dtype=float), compute_uv=False)[0])
    if not v_o > 0:
        raise ConfigError(f"amplifier voltage v_o must be positive (got {v_o})")
    printed = dfdt_max * sL / (v_o * sH)
    return BiasMagnitude(0.5 * printed, printed, sH, sL)
