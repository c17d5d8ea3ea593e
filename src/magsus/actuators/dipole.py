"""Lorentz-force (dipole) actuators: a point dipole in coil fields (Meeker 1996, ch. 4).

At the seed position p the coils give b = B[p] i (eq. 4.5; B is 3 x n, T/A) and field
derivatives db/dx_j = D_j[p] i (eqs. 4.6-4.7; D_j is 3 x n, T/(m A)). A dipole m (A m^2)
feels the force f_j = m' D_j i (eqs. 4.1, 4.4, 4.8) and the torque t = m x b (eq. 4.2). A
freely rotating seed aligns with b (eq. 4.10), m = gamma B i / |B i| (eq. 4.11), so
f_j = gamma i'B'D_j i / |B i| (eq. 4.12). With iota defined by i = iota |B iota| / gamma (the
corrected eq. 4.13; the printed form is garbled) the force is the quadratic form
f_j = iota' M_j iota with M_j = (D_j'B + B'D_j)/2 (eqs. 4.14-4.16).

The relation is already in the decomposed form of eq. 6.29: M_j + A_j = B'D_j with the
anti-symmetric A_j = (B'D_j - D_j'B)/2, so G[q] = [B; q'D_1; q'D_2; q'D_3] (eq. 6.30).

Everything here works on plain arrays; :meth:`DipoleActuator.from_field_engine` adapts the
coil field engine (:func:`magsus.fields.field_tensors`, per ampere-turn).

The formulas are implemented once, as vectorized module functions over any leading batch
dimensions (many seed positions, current vectors or orientations at once):
:func:`seed_field` (eq. 4.5), :func:`force_rows` (eqs. 4.9, 10.7), :func:`force_on` (eq. 4.8),
:func:`aligned_moment` (eq. 4.11), :func:`aligned_force` (eq. 4.12), :func:`dipole_M`
(eq. 4.15), :func:`physical_current` (eq. 4.13, corrected) and :func:`transformed_current`
(its inverse).  :class:`DipoleActuator` (one seed position) and the stereotaxis inverse
(:mod:`magsus.inverse.skid`, batches of positions) both call them.

Array conventions: ``B`` (..., 3, n) in T/A; ``D`` (..., 3, 3, n) with
``D[..., j, k, c] = d b_k / d x_j`` for unit current in coil c, T/(m A); currents (..., n), A;
moments (..., 3), A m^2.  Leading dimensions broadcast.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from magsus.actuators.quadratic import QuadraticActuator, _readonly, symmetrize
from magsus.errors import ConfigError
from magsus.results import Serializable
from magsus.validate import positive, real_array

# --------------------------------------------------------------------------------------
# vectorized formulas (the one implementation used by DipoleActuator and the stereotaxis
# inverse)
# --------------------------------------------------------------------------------------


def seed_field(B: np.ndarray, i: np.ndarray) -> np.ndarray:
    """Flux density at the seed, ``b = B i`` (Meeker 1996 eq. 4.5), T.

    Parameters
    ----------
    B : array (..., 3, n)
        Field per unit coil current, T/A.
    i : array (..., n)
        Coil currents, A.

    Returns
    -------
    array (..., 3), T
    """
    B = real_array(B, "B", ndim=tuple(range(2, 8)))
    i = real_array(i, "i", ndim=tuple(range(1, 7)))
    if B.shape[-2] != 3 or i.shape[-1] != B.shape[-1]:
        raise ConfigError(
            f"B must have shape (..., 3, n) and i (..., n) (got {B.shape} and {i.shape})",
            param=("B", "i"),
        )
    return np.einsum("...kc,...c->...k", B, i)


def force_rows(D: np.ndarray, m: np.ndarray) -> np.ndarray:
    """Force per unit coil current on a fixed dipole, rows ``m' D_j`` (eqs. 4.9, 10.7).

    Parameters
    ----------
    D : array (..., 3, 3, n)
        ``D[..., j, k, c] = d b_k / d x_j`` per unit current in coil c, T/(m A).
    m : array (..., 3)
        Dipole moment, A m^2.

    Returns
    -------
    array (..., 3, n)
        ``F[..., j, c]``, N/A: ``f = F i`` is the force on the dipole (eq. 4.9).
    """
    m = real_array(m, "m", ndim=tuple(range(1, 7)))
    D = real_array(D, "D", ndim=tuple(range(3, 9)))
    if m.shape[-1] != 3 or D.shape[-3:-1] != (3, 3):
        raise ConfigError(
            f"m must have shape (..., 3) and D (..., 3, 3, n) (got {m.shape} and {D.shape})",
            param=("m", "D"),
        )
    return np.einsum("...k,...jkc->...jc", m, D)


def force_on(D: np.ndarray, m: np.ndarray, i: np.ndarray) -> np.ndarray:
    """Force on a dipole ``m`` (A m^2) for currents ``i`` (A): ``f_j = m' D_j i`` (eqs. 4.4,
    4.8), N, shape (..., 3)."""
    return np.einsum("...jc,...c->...j", force_rows(D, m), np.asarray(i, dtype=float))


def aligned_moment(B: np.ndarray, i: np.ndarray, gamma: float) -> np.ndarray:
    """Stable seed orientation ``m = gamma B i / |B i|`` (eqs. 4.10-4.11), A m^2.

    Raises ConfigError where the field vanishes (the orientation is then undefined).
    """
    gamma = positive(gamma, "gamma", "A m^2")
    b = seed_field(B, i)
    nb = np.linalg.norm(b, axis=-1, keepdims=True)
    if np.any(nb == 0):
        raise ConfigError("zero field at the seed: its orientation is undefined")
    return gamma * b / nb


def aligned_force(B: np.ndarray, D: np.ndarray, gamma: float, i: np.ndarray) -> np.ndarray:
    """Force on a seed turned to align with its field (eq. 4.12), N, shape (..., 3):
    ``f_j = gamma i'B'D_j i / |B i|``.

    Parameters
    ----------
    B : (..., 3, n) T/A ; D : (..., 3, 3, n) T/(m A) ; gamma : |m|, A m^2 ; i : (..., n) A.
    """
    return force_on(D, aligned_moment(B, i, gamma), i)


def dipole_M(B: np.ndarray, D: np.ndarray) -> np.ndarray:
    """``M_j = (D_j'B + B'D_j)/2`` (eq. 4.15), shape (..., 3, n, n), T^2/m per A^2.

    With these the force on an aligned seed in the transformed currents iota of eq. 4.13 is
    the quadratic form ``f_j = iota' M_j iota`` (eq. 4.16).
    """
    B = real_array(B, "B", ndim=tuple(range(2, 8)))
    D = real_array(D, "D", ndim=tuple(range(3, 9)))
    BtD = np.einsum("...kc,...jkd->...jcd", B, D)
    return symmetrize(BtD)


def physical_current(iota: np.ndarray, B: np.ndarray, gamma: float) -> np.ndarray:
    """Coil currents from the quadratic variables, ``i = iota |B iota| / gamma`` (A).

    Eq. 4.13 is printed garbled ("i = (i/gamma) sqrt(i'B'Bi)"); the substitution that turns
    eq. 4.12 into eq. 4.14 is ``iota = i sqrt(gamma/|B i|)``, whose inverse is this formula.
    ``iota`` (..., n) in A (A m^2/T)^(1/2) (the scaling of eq. 4.14); ``B`` (..., 3, n) T/A;
    ``gamma`` A m^2.  Returns (..., n), A.
    """
    iota = real_array(iota, "iota", ndim=tuple(range(1, 7)))
    gamma = positive(gamma, "gamma", "A m^2")
    return iota * np.linalg.norm(seed_field(B, iota), axis=-1, keepdims=True) / gamma


def transformed_current(i: np.ndarray, B: np.ndarray, gamma: float) -> np.ndarray:
    """``iota = i sqrt(gamma / |B i|)``: the inverse of :func:`physical_current`."""
    i = real_array(i, "i", ndim=tuple(range(1, 7)))
    gamma = positive(gamma, "gamma", "A m^2")
    return i * np.sqrt(gamma / np.linalg.norm(seed_field(B, i), axis=-1, keepdims=True))


@dataclass(frozen=True, eq=False)
class DipoleActuator(Serializable):
    """A point dipole of moment ``moment`` at one position in the field of n coils.

    Parameters
    ----------
    B : array_like, shape (3, n)
        Field per unit coil current at the seed, T/A (eq. 4.5).
    D : array_like, shape (3, 3, n)
        ``D[j] = dB/dx_j`` (eq. 4.7), T/(m A).
    moment : float
        |m| = gamma, A m^2.
    dD : array_like, shape (3, 3, 3, n), optional
        ``dD[j, q] = d D_j / d x_q`` (second field derivatives), T/(m^2 A), for the position
        dependence of M_j.
    """

    B: np.ndarray
    D: np.ndarray
    moment: float = 1.0
    dD: np.ndarray | None = None

    _json_exclude = ("dD",)
    _json_extra = ("M",)

    def __post_init__(self) -> None:
        B = np.asarray(self.B, dtype=float)
        D = np.asarray(self.D, dtype=float)
        if B.ndim != 2 or B.shape[0] != 3:
            raise ConfigError(f"B must have shape (3, n); got {B.shape}")
        n = B.shape[1]
        if D.shape != (3, 3, n):
            raise ConfigError(f"D must have shape (3, 3, n = {n}); got {D.shape}")
        if not self.moment > 0:
            raise ConfigError(f"dipole moment must be positive (got {self.moment})")
        object.__setattr__(self, "B", _readonly(B))
        object.__setattr__(self, "D", _readonly(D))
        if self.dD is not None:
            dD = np.asarray(self.dD, dtype=float)
            if dD.shape != (3, 3, 3, n):
                raise ConfigError(f"dD must have shape (3, 3, 3, {n}); got {dD.shape}")
            object.__setattr__(self, "dD", _readonly(dD))

    @property
    def n(self) -> int:
        """Number of coils."""
        return int(self.B.shape[1])

    # ----------------------------------------------------------- constructors
    @classmethod
    def from_tensors(
        cls, B: np.ndarray, grad: np.ndarray, moment: float = 1.0, hess: np.ndarray | None = None
    ) -> DipoleActuator:
        """From per-coil tensors at one point: ``B`` (n, 3), ``grad`` (n, 3, 3) with
        ``grad[c, i, j] = dB_i/dx_j`` and optionally ``hess`` (n, 3, 3, 3)."""
        B = np.asarray(B, dtype=float)
        grad = np.asarray(grad, dtype=float)
        Bm = B.T  # (3, n)
        D = np.transpose(grad, (2, 1, 0))  # D[j, i, c] = dB_i/dx_j of coil c
        dD = None
        if hess is not None:
            h = np.asarray(hess, dtype=float)  # h[c, i, j, q]
            dD = np.transpose(h, (2, 3, 1, 0))  # dD[j, q, i, c]
        return cls(Bm, D, moment, dD)

    @classmethod
    def from_field_engine(
        cls, coils: Any, point: Iterable[float], moment: float, turns: Iterable[float] | None = None
    ) -> DipoleActuator:
        """Adaptor from :func:`magsus.fields.field_tensors` (fields per ampere-turn).

        Parameters
        ----------
        coils : Coil, CoilArray or iterable of Coil
        point : (3,) seed position, m
        moment : dipole moment, A m^2
        turns : per-coil turns, optional: with it the currents are per-turn amperes
            (B per ampere = B per ampere-turn * turns); without it the currents are
            ampere-turns.
        """
        from magsus.fields import field_tensors

        ft = field_tensors(coils, np.asarray(point, dtype=float).reshape(1, 3))
        B, grad, hess = ft.B[:, 0], ft.grad[:, 0], ft.hess[:, 0]
        if turns is not None:
            t = np.asarray(list(turns), dtype=float)
            B, grad, hess = B * t[:, None], grad * t[:, None, None], hess * t[:, None, None, None]
        return cls.from_tensors(B, grad, moment, hess)

    # --------------------------------------------------------------- physics
    def field(self, i: np.ndarray) -> np.ndarray:
        """b = B i (eq. 4.5), T; i of shape (..., n)."""
        return seed_field(self.B, i)

    def force_on(self, m: np.ndarray, i: np.ndarray) -> np.ndarray:
        """Force on a dipole m (A m^2) for currents i: f_j = m' D_j i (eqs. 4.4, 4.8), N."""
        return force_on(self.D, m, i)

    def torque_on(self, m: np.ndarray, i: np.ndarray) -> np.ndarray:
        """Torque t = m x b (eq. 4.2), N m."""
        return np.cross(np.asarray(m, dtype=float), self.field(i))

    def aligned_moment(self, i: np.ndarray) -> np.ndarray:
        """m = gamma B i / |B i| (eq. 4.11), A m^2; the seed's stable orientation."""
        return aligned_moment(self.B, i, self.moment)

    def aligned_force(self, i: np.ndarray) -> np.ndarray:
        """f_j = gamma i'B'D_j i / |B i| on an aligned seed (eq. 4.12), N."""
        return aligned_force(self.B, self.D, self.moment, i)

    @property
    def M(self) -> np.ndarray:
        """M_j = (D_j'B + B'D_j)/2 (eq. 4.15), shape (3, n, n), T^2/(m) per A^2 units."""
        return dipole_M(self.B, self.D)

    def quadratic(self) -> QuadraticActuator:
        """f_j = iota' M_j iota in the transformed currents iota (eq. 4.16)."""
        return QuadraticActuator(
            self.M, ("fx", "fy", "fz"), tuple(f"coil {c + 1}" for c in range(self.n)), "T^2/m"
        )

    def physical_current(self, iota: np.ndarray) -> np.ndarray:
        """i = iota |B iota| / gamma: coil currents from the quadratic variables (eq. 4.13)."""
        return physical_current(iota, self.B, self.moment)

    def transformed_current(self, i: np.ndarray) -> np.ndarray:
        """iota = i sqrt(gamma / |B i|): the inverse of :meth:`physical_current`."""
        return transformed_current(i, self.B, self.moment)

    def G_of_q(self, q: np.ndarray) -> np.ndarray:
        """G[q] = [B; q'D_1; q'D_2; q'D_3] (eqs. 6.29-6.30 with M_j + A_j = B'D_j).

        G[q] iota = [q; f] with q the field (per the scaling of iota) at the seed.
        """
        q = np.asarray(q, dtype=float)
        return np.vstack([self.B, np.einsum("i,jib->jb", q, self.D)])

    def dM(self) -> np.ndarray:
        """dM_j/dx_q = sym(D_q'D_j + B' dD_j/dx_q), shape (3_q, 3_j, n, n) (needs ``dD``)."""
        if self.dD is None:
            raise ConfigError("second field derivatives (dD / hess) were not given")
        t1 = np.einsum("qia,jib->qjab", self.D, self.D)
        t2 = np.einsum("ia,jqib->qjab", self.B, self.dD)
        return symmetrize(t1 + t2)
