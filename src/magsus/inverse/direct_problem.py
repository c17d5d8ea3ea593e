"""The direct-optimal problem (Meeker 1996, ch 7) and its Kuhn-Tucker conditions.

The currents realizing a force ``f`` with the least weighted power solve

    min_i (i - i_o)' Q (i - i_o)   subject to   i' M_j i = f_j,  j = 1..k          (eq 7.2)

with the Kuhn-Tucker conditions (eq 7.5)

    F(i, lambda; f) = [ 2 Q (i - i_o) + 2 H'[i] lambda ;  H[i] i - f ] = 0,   H[i] = [i' M_j],

whose Jacobian in ``(i, lambda)`` is the left-hand matrix of eq 7.6,
``2 [[Q + sum_j lambda_j M_j, H'[i]], [H[i], 0]]``.  This module holds what every solver of
eq 7.2 shares: the input checks of ``(M, i_o, Q)`` and of the bias (``i_o' M_j i_o = 0`` and
rank ``H[i_o] = k``, Theorem 5.2), the scales of the non-dimensional problem, the force
directions of the rays, the residual and matrix above (vectorized over a leading batch axis)
and the second-order condition on the tangent space ``null(H[i])``.

The continuation along rays is in :mod:`magsus.inverse.direct`.
"""

from __future__ import annotations

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.validate import count

# ---------------------------------------------------------------------------------------------
# input checks
# ---------------------------------------------------------------------------------------------


def _as_problem(M, i_o, Q=None):
    """Validate and convert (M, i_o, Q) to float arrays ``(k,n,n)``, ``(n,)``, ``(n,n)``."""
    M = np.asarray(M, dtype=float)
    if M.ndim == 2:
        M = M[None]
    if M.ndim != 3 or M.shape[1] != M.shape[2]:
        raise ConfigError(f"M must be a stack of k square matrices, got shape {M.shape}")
    if not np.all(np.isfinite(M)):
        raise ConfigError("M contains non-finite entries")
    M = 0.5 * (M + np.swapaxes(M, 1, 2))
    k, n, _ = M.shape
    i_o = np.asarray(i_o, dtype=float).reshape(-1)
    if i_o.shape != (n,):
        raise ConfigError(f"bias vector i_o must have {n} entries, got {i_o.shape[0]}")
    if not np.all(np.isfinite(i_o)):
        raise ConfigError("bias vector i_o contains non-finite entries")
    if Q is None:
        Q = np.eye(n)
    Q = np.asarray(Q, dtype=float)
    if Q.shape != (n, n):
        raise ConfigError(f"weight Q must be {n}x{n}, got {Q.shape}")
    Q = 0.5 * (Q + Q.T)
    if np.linalg.eigvalsh(Q).min() <= 0:
        raise ConfigError("weight Q must be positive definite (eq 7.1)")
    return M, i_o, Q


def _check_bias(M, i_o, tol=1e-9):
    """Eq 7.2 / Thm 5.2 conditions on i_o: i_o' M_j i_o = 0 and rank H[i_o] = k.

    Both tests are relative, hence independent of the units: the force ``i_o' M_j i_o`` is
    compared with ``max|M| |i_o|^2`` (``tol``) and the singular values of ``H[i_o]`` with
    ``max|M| |i_o|`` (1e-10).
    """
    f0 = np.einsum("a,jab,b->j", i_o, M, i_o)
    m = float(np.abs(M).max())
    c = float(np.linalg.norm(i_o))
    if np.abs(f0).max() > tol * m * c * c:
        raise InfeasibleError(
            f"bias vector i_o produces a force {np.array2string(f0, precision=6)} != 0: "
            "i_o' M_j i_o = 0 is required (Meeker 1996, sec 5.4 / eq 7.2)"
        )
    H = np.einsum("a,jab->jb", i_o, M)
    sv = np.linalg.svd(H, compute_uv=False)
    if not sv.min() > 1e-10 * m * c:
        raise InfeasibleError(
            f"H[i_o] has rank < k = {M.shape[0]} (smallest singular value {sv.min():.3g}): "
            "no finite slew rate at f = 0 (Theorem 5.2); choose another i_o"
        )


def _problem_scales(M, i_o, Q):
    """Units of the non-dimensional problem used inside :func:`trace_rays`.

    Returns ``(m, c, q)``: ``m = max|M|`` [force/current^2], ``c = |i_o|`` [current] and
    ``q = lambda_max(Q)``.  With ``M = m M~``, ``i = c i~``, ``Q = q Q~`` and
    ``f = m c^2 f~`` eq 7.2 keeps its form, and eq 7.5 holds with ``lambda = (q/m) lambda~``
    (``2Q(i - i_o) + 2 sum lambda_j M_j i = q c [2Q~(i~ - i~_o) + 2 sum lambda~_j M~_j i~]``).
    Requires a valid bias (:func:`_check_bias`), so ``m, c > 0``.
    """
    return (float(np.abs(M).max()), float(np.linalg.norm(i_o)), float(np.linalg.eigvalsh(Q).max()))


def ray_directions(n_dir: int, k: int = 2, n_polar: int | None = None) -> np.ndarray:
    """Unit force directions: ``n_dir`` angles on the circle (k = 2) or a polar x azimuth
    grid on the sphere (k = 3; ``n_polar`` polar angles).  Returns ``(m, k)``."""
    if k == 1:
        return np.array([[1.0], [-1.0]])
    n_dir = count(n_dir, "n_dir")
    if n_polar is not None:
        n_polar = count(n_polar, "n_polar", minimum=2)
    if k == 2:
        th = 2 * np.pi * np.arange(n_dir) / n_dir
        return np.stack([np.cos(th), np.sin(th)], axis=1)
    if k == 3:
        n_polar = n_polar or max(3, n_dir // 2)
        th = np.linspace(0, np.pi, n_polar)
        ph = 2 * np.pi * np.arange(n_dir) / n_dir
        T, P = np.meshgrid(th, ph, indexing="ij")
        return np.stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)], axis=-1).reshape(
            -1, 3
        )
    raise ConfigError(f"ray_directions supports k = 1, 2, 3, not {k}", param="k")


# ---------------------------------------------------------------------------------------------
# Kuhn-Tucker conditions, vectorized over a leading batch axis
# ---------------------------------------------------------------------------------------------


def kkt_residual(M, i_o, Q, i, lam, f) -> np.ndarray:
    """Kuhn-Tucker conditions of eq 7.2 (Meeker 1996, eq 7.5).

    Parameters
    ----------
    M : (k, n, n) array
    i_o : (n,) array
    Q : (n, n) array
    i : (..., n) array
        Currents.
    lam : (..., k) array
        Lagrange multipliers.
    f : (..., k) array
        Commanded forces.

    Returns
    -------
    (..., n + k) array
        ``[2 Q (i - i_o) + 2 sum_j lambda_j M_j i ; i' M_j i - f_j]``.
    """
    Mi = np.einsum("jab,...b->...ja", M, i)
    r1 = 2.0 * np.einsum("ab,...b->...a", Q, i - i_o) + 2.0 * np.einsum("...j,...ja->...a", lam, Mi)
    r2 = np.einsum("...a,...ja->...j", i, Mi) - f
    return np.concatenate([r1, r2], axis=-1)


def kkt_matrix(M, Q, i, lam) -> np.ndarray:
    """Left-hand matrix of eq 7.6, the Jacobian of :func:`kkt_residual` w.r.t. (i, lambda).

    ``2 [[Q + sum_j lambda_j M_j, H'[i]], [H[i], 0]]`` with ``H[i] = [i' M_j]``.
    Shape ``(..., n + k, n + k)``.
    """
    k, n, _ = M.shape
    batch = np.shape(i)[:-1]
    J = np.zeros(batch + (n + k, n + k))
    J[..., :n, :n] = 2.0 * (Q + np.einsum("...j,jab->...ab", lam, M))
    H = np.einsum("...b,jab->...ja", i, M)
    J[..., n:, :n] = 2.0 * H
    J[..., :n, n:] = 2.0 * np.swapaxes(H, -1, -2)
    return J


def reduced_curvature(M, Q, i, lam) -> np.ndarray:
    """Smallest eigenvalue of the Lagrangian Hessian ``Q + sum lambda_j M_j`` on the tangent
    space ``null(H[i])`` (second-order sufficient condition for a constrained minimum).

    Positive means the KKT point is a strict local minimum of eq 7.2.  Vectorized over the
    leading axes of ``i`` and ``lam``.
    """
    i = np.asarray(i, float)
    lam = np.asarray(lam, float)
    flat_i = i.reshape(-1, i.shape[-1])
    flat_l = lam.reshape(-1, lam.shape[-1])
    out = np.empty(flat_i.shape[0])
    for p in range(flat_i.shape[0]):
        H = np.einsum("b,jab->ja", flat_i[p], M)
        _, sv, vt = np.linalg.svd(H)
        rank = int(np.sum(sv > 1e-12 * max(1.0, sv.max())))
        Z = vt[rank:].T
        L = Q + np.einsum("j,jab->ab", flat_l[p], M)
        out[p] = np.linalg.eigvalsh(Z.T @ L @ Z).min() if Z.shape[1] else np.inf
    return out.reshape(i.shape[:-1])
