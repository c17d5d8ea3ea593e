"""Shared pieces of the coil field engine: the result types, the TP-3229 field names, the coil
frame, Gauss-Legendre nodes and the closed-form on-axis field of a thick solenoid.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from magsus.constants import MU0
from magsus.errors import ConfigError
from magsus.geometry import Coil
from magsus.results import Serializable

#: The 15 per-coil field names of NASA TP-3229 Tables A2-A5 and their tensor indices.
#: ``B_ij = dB_i/dx_j``; ``B_(ij)k = d2B_i/dx_j dx_k`` (Bxyx = d2Bx/dy dx, ...).
FIELD_NAMES: dict[str, tuple[int, ...]] = {
    "Bx": (0,),
    "By": (1,),
    "Bz": (2,),
    "Bxx": (0, 0),
    "Bxy": (0, 1),
    "Bxz": (0, 2),
    "Byy": (1, 1),
    "Byz": (1, 2),
    "Bzz": (2, 2),
    "Bxxx": (0, 0, 0),
    "Bxyx": (0, 1, 0),
    "Bxzx": (0, 2, 0),
    "Bxyy": (0, 1, 1),
    "Bxyz": (0, 1, 2),
    "Bxzz": (0, 2, 2),
}


@dataclass(frozen=True)
class FieldTensors(Serializable):
    """Per-coil field, gradient and second gradient per ampere-turn at a set of points.

    Attributes
    ----------
    B : ndarray, shape (ncoil, npts, 3)
        Field, T per ampere-turn.
    grad : ndarray, shape (ncoil, npts, 3, 3), or None
        ``grad[..., i, j] = dB_i/dx_j``, T/m per ampere-turn (None if ``order`` < 1).
    hess : ndarray, shape (ncoil, npts, 3, 3, 3), or None
        ``hess[..., i, j, k] = d2B_i/dx_j dx_k``, T/m^2 per ampere-turn (None if
        ``order`` < 2).
    grad_error, hess_error : ndarray, shape (ncoil, npts), or None
        Estimated absolute error of the largest entry (same units as grad/hess): the last
        series term kept (exterior and axial series, with a 1e-14 relative rounding floor)
        or the Richardson error estimate (direct); None like grad/hess.
    harmonic : ndarray of bool, shape (ncoil, npts)
        True where a zonal harmonic series was used (exterior or axial), False for the
        direct magpylib quadrature with Richardson differences.
    method : ndarray of str, shape (ncoil, npts)
        The method used per coil and point: "exterior", "axial", "ends" or "quadrature".
    order : int
        Highest derivative order computed (0, 1 or 2).
    """

    B: np.ndarray
    grad: np.ndarray | None
    hess: np.ndarray | None
    grad_error: np.ndarray | None
    hess_error: np.ndarray | None
    harmonic: np.ndarray
    method: np.ndarray | None = None
    order: int = 2


@dataclass(frozen=True)
class FieldMap(Serializable):
    """Total field and gradient of an array at many points for given coil currents.

    Attributes
    ----------
    points : ndarray, shape (npts, 3)
        Evaluation points, m.
    currents : ndarray, shape (ncoil,)
        Ampere-turns of each coil, A.
    B : ndarray, shape (npts, 3)
        Total field, T.
    grad : ndarray, shape (npts, 3, 3)
        Total gradient ``dB_i/dx_j``, T/m.
    """

    points: np.ndarray
    currents: np.ndarray
    B: np.ndarray
    grad: np.ndarray


def _as_points(points) -> np.ndarray:
    try:
        p = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise ConfigError(
            f"points must be numbers, shape (3,) or (n, 3) (got {points!r})"
        ) from None
    if p.ndim == 1:
        p = p.reshape(1, -1)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ConfigError(f"points must have shape (3,) or (n, 3) (got shape {p.shape})")
    if not np.all(np.isfinite(p)):
        raise ConfigError("points must be finite")
    return p


def coil_frame(coil: Coil) -> np.ndarray:
    """Rotation matrix whose columns are the coil's local x, y, z (= axis) unit vectors."""
    e3 = np.asarray(coil.axis, dtype=float)
    trial = np.array([1.0, 0.0, 0.0]) if abs(e3[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = trial - np.dot(trial, e3) * e3
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(e3, e1)
    return np.column_stack((e1, e2, e3))


@lru_cache(maxsize=64)
def _gauss(n: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(n)
    return x, w


def on_axis_field(coil: Coil, s) -> np.ndarray:
    """Closed-form axial field of a thick solenoid on its own axis, T per ampere-turn.

    ``B_z(s) = mu0 J/2 [ (s+L/2) ln((Ro + sqrt(Ro^2+(s+L/2)^2)) / (Ri + sqrt(Ri^2+(s+L/2)^2)))
    - (s-L/2) ln((Ro + sqrt(Ro^2+(s-L/2)^2)) / (Ri + sqrt(Ri^2+(s-L/2)^2))) ]``
    with ``J = 1/((Ro-Ri) L)`` per ampere-turn and ``s`` the signed distance from the coil
    centre along its axis, m (standard result, e.g. Montgomery, *Solenoid magnet design*).
    """
    s = np.asarray(s, dtype=float)
    ri, ro, length = coil.inner_radius, coil.outer_radius, coil.height
    j = 1.0 / ((ro - ri) * length)

    def term(t):
        return t * np.log((ro + np.hypot(ro, t)) / (ri + np.hypot(ri, t)))

    return 0.5 * MU0 * j * (term(s + 0.5 * length) - term(s - 0.5 * length))


def _on_axis_complex(ri: float, ro: float, height: float, w: np.ndarray) -> np.ndarray:
    """The closed form of :func:`on_axis_field` continued to complex ``w`` (per ampere-turn).

    Analytic in the disk ``|w| < inner_radius`` (the branch points ``w = -+L/2 +- iR`` lie
    outside it), which is all the interior series needs.
    """
    j = 1.0 / ((ro - ri) * height)

    def term(t):
        return t * (np.log(ro + np.sqrt(ro * ro + t * t)) - np.log(ri + np.sqrt(ri * ri + t * t)))

    return 0.5 * MU0 * j * (term(w + 0.5 * height) - term(w - 0.5 * height))
