"""The bias-linearization problem of one coil-failure map of a radial bearing (Meeker 1996,
sections 6.3 and 8.1-8.5): what the fault search needs of a bearing and the equations it solves.

* :class:`FaultModel` -- the force matrices ``M_x, M_y`` (eq. 3.14), the stator flux map V_s
  (eq. 8.16), the pole angles, ``dM_j/dx_q`` (eqs. 3.36-3.39) and the verified symmetry group.
* The reduced problem of a map (:func:`_reduced`): with ``K`` the columns of the active coils,
  ``K'M_jK`` (eq. 8.5), the unique rows of ``V_s K`` and the linear conditions ``C W = 0``
  (the gauge of currents that make neither force nor flux, and ``1'W = 0`` for a ring-free W,
  eq. B.16).
* The 12 conditions of eq. 6.11, ``W'M_jW = M_hat_j`` (entries ``a <= b``), their Jacobian in
  the stacked columns of W, and the min-norm Newton-Raphson iteration of eqs. 6.22-6.24 on
  many W at once (:func:`_newton_batch`).
* The exact minimum over the bias ratio zeta of the worst-case peak flux (eq. 8.23,
  :func:`magsus.inverse.capacity._min_over_zeta`) for many W, and the W rescaled to the optimal
  zeta.

The search that uses them is in :mod:`magsus.inverse.faults`; the catalogue in
:mod:`magsus.inverse.fault_catalogue`; W versus rotor position and the ring-current choice in
:mod:`magsus.inverse.fault_position`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np

from magsus.actuators.stator import StatorFluxMap
from magsus.inverse.capacity import _min_over_zeta
from magsus.inverse.failure_maps import SymmetryOp

_PAIRS = np.array([(a, b) for a in range(3) for b in range(a, 3)])
_MHAT = np.zeros((2, 3, 3))
_MHAT[0, 0, 1] = _MHAT[0, 1, 0] = 0.5
_MHAT[1, 0, 2] = _MHAT[1, 2, 0] = 0.5


# ============================================================================ model
class FaultModel(Protocol):
    """What the fault search needs of a radial bearing (2 force directions, pole angles).

    :class:`magsus.systems.radial_bearing.RadialBearing` is the model every command and report
    passes; any object with these attributes works.

    Attributes
    ----------
    M : ndarray (2, n, n)
        Force matrices M_x, M_y at the centred rotor (the reluctance model, eq. 3.14).
    stator : StatorFluxMap
        V_s of eq. 8.16 over all n coil currents.
    angles_deg : tuple of float
        Pole angles from the x axis.
    dM : ndarray (2, 2, n, n)
        dM[q, j] = dM_j/dx_q (eqs. 3.36-3.39), for section 8.6.
    symmetry : tuple of SymmetryOp
        The verified symmetry group (identity first).
    n : int
        Number of coils (= poles).
    name : str
    """

    M: np.ndarray
    stator: StatorFluxMap
    angles_deg: tuple[float, ...]
    dM: np.ndarray
    symmetry: tuple[SymmetryOp, ...]
    n: int
    name: str


# ---------------------------------------------------------------- problem pieces
def _reduced(model: FaultModel, active: Sequence[bool], ring_free: bool = False):
    """K'M_jK (eq. 8.5), unique rows of V_s K, linear conditions C W = 0, and K.

    C has orthonormal rows: the currents of the active coils that make neither force nor
    flux (the (1..1) vector when every coil works: removed as a gauge), and with
    ``ring_free`` the (1..1) vector of the active coils (no flux in the decoupling ring of
    App. B.2, eq. B.16).
    """
    act = np.asarray(active, dtype=bool)
    K = np.eye(model.n)[:, act]
    Ms = np.einsum("am,jab,bp->jmp", K, model.M, K)
    Vk = model.stator.reduced(K).unique_rows()
    stack = np.vstack([Ms.reshape(-1, K.shape[1]), Vk])
    _, s, vt = np.linalg.svd(stack)
    r = int(np.sum(s > 1e-10 * s[0]))
    rows = [vt[r:]]
    if ring_free:
        rows.append(np.ones((1, K.shape[1])))
    C = np.vstack(rows)
    if C.shape[0]:
        u, sc, vc = np.linalg.svd(C, full_matrices=False)
        C = vc[sc > 1e-10 * sc[0]]
    return Ms, Vk, C, K


def _project(W: np.ndarray, C: np.ndarray) -> np.ndarray:
    """Remove the components along the (orthonormal) rows of C from W (..., m, 3)."""
    if C.shape[0] == 0:
        return W
    return W - np.einsum("ga,gb,...bk->...ak", C, C, W)


def _F_batch(W: np.ndarray, Ms: np.ndarray) -> np.ndarray:
    """Residuals of eq. 6.11, entries a <= b: W (S, m, 3) -> (S, 12)."""
    Q = np.einsum("sai,jab,sbk->sjik", W, Ms, W) - _MHAT
    return Q[:, :, _PAIRS[:, 0], _PAIRS[:, 1]].reshape(W.shape[0], -1)


def _J_batch(W: np.ndarray, Ms: np.ndarray) -> np.ndarray:
    """dF/dw, w = stacked columns of W (column-major): (S, 12, 3m)."""
    S, m, _ = W.shape
    MW = np.einsum("jab,sbc->sjca", Ms, W)  # (S, 2, 3, m): (M_j W_c)'
    J = np.zeros((S, 2, len(_PAIRS), 3, m))
    p = np.arange(len(_PAIRS))
    a, b = _PAIRS[:, 0], _PAIRS[:, 1]
    J[:, :, p, a, :] += MW[:, :, b, :]
    J[:, :, p, b, :] += MW[:, :, a, :]
    return J.reshape(S, 2 * len(_PAIRS), 3 * m)


def _lin_rows(C: np.ndarray, m: int) -> np.ndarray:
    """Jacobian of the linear conditions C W = 0 (all 3 columns) in stacked-column w."""
    g = C.shape[0]
    J = np.zeros((g, 3, 3 * m))
    for c in range(3):
        J[:, c, c * m : (c + 1) * m] = C
    return J.reshape(3 * g, 3 * m)


def _F_all(W: np.ndarray, Ms: np.ndarray, C: np.ndarray) -> np.ndarray:
    F = _F_batch(W, Ms)
    if C.shape[0]:
        F = np.concatenate([F, np.einsum("ga,sak->sgk", C, W).reshape(W.shape[0], -1)], axis=1)
    return F


def _J_all(W: np.ndarray, Ms: np.ndarray, C: np.ndarray) -> np.ndarray:
    J = _J_batch(W, Ms)
    if C.shape[0]:
        L = _lin_rows(C, W.shape[1])
        J = np.concatenate([J, np.broadcast_to(L, (W.shape[0],) + L.shape)], axis=1)
    return J


def _newton_batch(
    W: np.ndarray, Ms: np.ndarray, iters: int = 30, tol: float = 1e-12, C: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Min-norm Newton-Raphson (eqs. 6.22-6.24, step 1) on many W at once.

    ``C`` (g, m) adds the linear conditions C W = 0 (gauge, ring-free W). Returns the
    iterates and a mask of those with max |F| < tol.
    """
    W = np.array(W, dtype=float)
    S, m, _ = W.shape
    C = np.zeros((0, m)) if C is None else C
    ok = np.zeros(S, dtype=bool)
    live = np.ones(S, dtype=bool)
    for _ in range(iters):
        idx = np.flatnonzero(live & ~ok)
        if idx.size == 0:
            break
        Wi = W[idx]
        F = _F_all(Wi, Ms, C)
        res = np.max(np.abs(F), axis=1)
        conv = res < tol
        ok[idx[conv]] = True
        go = ~conv & np.isfinite(res) & (res < 1e6)
        live[idx[~go & ~conv]] = False
        if not np.any(go):
            continue
        J = _J_all(Wi[go], Ms, C)
        with np.errstate(all="ignore"):
            try:  # min-norm step J'(JJ')^-1 F (eq. 6.23)
                y = np.linalg.solve(np.einsum("sik,sjk->sij", J, J), F[go][..., None])
                dw = -np.einsum("sik,si->sk", J, y[..., 0])
                if not np.all(np.isfinite(dw)):
                    raise np.linalg.LinAlgError
            except np.linalg.LinAlgError:
                try:
                    dw = -np.einsum("sij,sj->si", np.linalg.pinv(J, rcond=1e-13), F[go])
                except np.linalg.LinAlgError:  # pragma: no cover
                    live[idx[go]] = False
                    continue
        W[idx[go]] += dw.reshape(-1, 3, m).transpose(0, 2, 1)
    F = _F_all(W, Ms, C)
    with np.errstate(invalid="ignore"):
        ok = np.all(np.isfinite(F), axis=1) & (np.max(np.abs(F), axis=1) < tol)
    return W, ok


def _bmax_batch(W: np.ndarray, Vk: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exact min over zeta of the worst-case peak flux (eq. 8.23) for W (S, m, 3)."""
    B = np.einsum("ra,sak->skr", Vk, W)
    A, C = np.abs(B[:, 0]), np.hypot(B[:, 1], B[:, 2])
    with np.errstate(all="ignore"):
        return _min_over_zeta(A, C)


def _scale_to_unit_zeta(W: np.ndarray, Vk: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """W diag(zeta, 1/zeta, 1/zeta) at the optimal zeta, and b_max."""
    z, b = _bmax_batch(W, Vk)
    z = np.where(np.isfinite(z) & (z > 0), z, 1.0)
    W = W.copy()
    W[:, :, 0] *= z[:, None]
    W[:, :, 1:] /= z[:, None, None]
    return W, b
