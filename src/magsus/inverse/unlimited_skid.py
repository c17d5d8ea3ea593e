"""Unlimited skid: the cheapest currents with the seed orientation free (Meeker 1996,
eqs 10.1-10.4).

The seed turns freely to ``m = gamma b/|b|`` (eq 4.10), so the force ``f_j = iota' M_j iota``
(eq 4.12, ``M_j`` of eq 4.15, :func:`magsus.actuators.dipole.dipole_M`) is quadratic in the
scaled currents ``iota``.  The unlimited-skid currents minimise ``J = iota'iota`` subject to
``iota' M_j iota = f_j`` (eq 10.2, equivalent to minimising ``C = i'i/|B i|`` of eq 10.1):

* :func:`newton_kkt` -- damped Newton-Raphson on the Lagrange conditions (eqs 10.4), many
  problems at once; :func:`is_local_min` the second-order sufficient condition;
* :func:`unlimited_skid` -- the global minimum at one point over the distinct local minima
  found from many random starts; :func:`unlimited_skid_batch` the best minimum for many
  (point, direction) cases at once (workspace maps);
* :func:`unlimited_cost_on_sphere` / :func:`unlimited_skid_sphere` -- an independent check:
  the same optimum as a minimization over the seed orientation on the unit sphere (closed form
  in ``alpha``, derived in :func:`unlimited_cost_on_sphere`), evaluated on a dense grid.

Currents are returned as physical amperes per newton, ``i = iota |B iota|/gamma`` (eq 4.13
as corrected in :func:`magsus.actuators.dipole.physical_current`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from magsus.actuators.dipole import dipole_M, physical_current
from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.skid import (
    STATUS_OK,
    SkidSolution,
    _check_BD,
    _check_gamma,
    _min_norm_solve,
    angle_deg,
    g_matrix,
    unit_vectors,
)


def _kkt_residual(M: np.ndarray, f: np.ndarray, X: np.ndarray):
    """Residual of eqs 10.4 for rows ``X = [iota; lambda]`` with per-row ``M`` (K, 3, n, n)
    and ``f`` (K, 3).  Returns the residual (K, n+3), ``sum lambda_j M_j`` and rows
    ``M_j iota`` (K, 3, n)."""
    n = M.shape[-1]
    io, lam = X[:, :n], X[:, n:]
    L = np.einsum("kj,kjab->kab", lam, M)
    r1 = io + np.einsum("kab,kb->ka", L, io)
    Mi = np.einsum("kjab,kb->kja", M, io)
    r2 = np.einsum("ka,kja->kj", io, Mi) - f
    return np.concatenate([r1, r2], axis=1), L, Mi


def newton_kkt(
    M: np.ndarray, f: np.ndarray, X0: np.ndarray, iters: int = 60, tol: float = 1e-12
) -> tuple[np.ndarray, np.ndarray]:
    """Damped Newton-Raphson on the optimality conditions eqs 10.4, many problems at once.

    Unknowns per row ``x = [iota (n); lambda (3)]``; residual
    ``[iota + sum_j lambda_j M_j iota ; iota' M_j iota - f_j]`` (9 equations in 9 unknowns for
    six coils), Jacobian ``[[I + sum lambda_j M_j, M_j iota], [2 iota' M_j, 0]]``.  Each step
    is halved until the residual norm decreases (up to 10 times).

    Parameters
    ----------
    M : (K, 3, n, n) per-row ``M_j`` (scaled to order one by the caller)
    f : (K, 3) force per row
    X0 : (K, n+3) starts

    Returns
    -------
    X : (K, n+3) final iterates; rn : (K,) residual norms (inf if the iteration blew up)
    """
    n = M.shape[-1]
    X = X0.copy()
    r, L, Mi = _kkt_residual(M, f, X)
    rn = np.linalg.norm(r, axis=1)
    eye = np.eye(n)
    for _ in range(iters):
        act = np.flatnonzero(np.isfinite(rn) & (rn > tol))
        if act.size == 0:
            break
        K = act.size
        J = np.zeros((K, n + 3, n + 3))
        J[:, :n, :n] = eye + L[act]
        J[:, :n, n:] = np.swapaxes(Mi[act], 1, 2)
        J[:, n:, :n] = 2 * Mi[act]
        with np.errstate(all="ignore"):
            cond_ok = np.abs(np.linalg.det(J)) > 1e-300
            dx = np.zeros((K, n + 3))
            if np.any(cond_ok):
                dx[cond_ok] = np.linalg.solve(J[cond_ok], -r[act][cond_ok][..., None])[..., 0]
        Xa, ra = X[act], rn[act]
        step = np.ones(K)
        newX, newr = Xa.copy(), ra.copy()
        todo = np.ones(K, dtype=bool)
        for _ls in range(10):
            Xt = Xa[todo] + step[todo, None] * dx[todo]
            rt = np.linalg.norm(_kkt_residual(M[act][todo], f[act][todo], Xt)[0], axis=1)
            good = np.isfinite(rt) & (rt < ra[todo])
            idx = np.flatnonzero(todo)
            newX[idx[good]], newr[idx[good]] = Xt[good], rt[good]
            todo[idx[good]] = False
            step[todo] *= 0.5
            if not np.any(todo):
                break
        newr[todo] = np.inf  # no descent: give this start up
        X[act], rn[act] = newX, newr
        r, L, Mi = _kkt_residual(M, f, X)
        rn = np.where(np.isfinite(rn), np.linalg.norm(r, axis=1), np.inf)
    return X, rn


def is_local_min(M: np.ndarray, X: np.ndarray, rtol: float = 1e-9) -> np.ndarray:
    """Second-order sufficient condition for the rows of :func:`newton_kkt`.

    The Hessian of the Lagrangian of eq 10.3, ``2 (I + sum lambda_j M_j)``, must be positive
    definite on the tangent space ``{v : iota' M_j v = 0, j = 1..3}`` of the constraints.
    ``M`` (K, 3, n, n), ``X`` (K, n+3); returns bool (K,).
    """
    n = M.shape[-1]
    io, lam = X[:, :n], X[:, n:]
    A = np.einsum("kjab,kb->kja", M, io)
    _, s, Vh = np.linalg.svd(A)
    ok_rank = s[:, -1] > 1e-10 * s[:, 0]
    Z = np.swapaxes(Vh[:, 3:, :], 1, 2)  # (K, n, n-3)
    H = np.eye(n) + np.einsum("kj,kjab->kab", lam, M)
    ev = np.linalg.eigvalsh(np.einsum("kai,kab,kbj->kij", Z, H, Z))
    return ok_rank & (ev[:, 0] > rtol * np.maximum(1.0, np.abs(ev).max(axis=1)))


def _newton_starts(
    Ms: np.ndarray, f: np.ndarray, n_starts: int, rng: np.random.Generator
) -> np.ndarray:
    """Random starts for eqs 10.4: iota scaled so that its force along f_d has size one,
    lambda from least squares of the stationarity condition."""
    K = Ms.shape[0]
    n = Ms.shape[-1]
    Z = rng.standard_normal((K, n_starts, n))
    q = np.einsum("ksa,kjab,ksb->ksj", Z, Ms, Z)
    q = np.einsum("ksj,kj->ks", q, f)
    Z = Z / np.sqrt(np.abs(q))[..., None]
    A = np.einsum("kjab,ksb->ksaj", Ms, Z)  # columns M_j iota
    AtA = np.einsum("ksaj,ksai->ksji", A, A)
    Atz = np.einsum("ksaj,ksa->ksj", A, Z)
    lam = -np.linalg.solve(AtA + 1e-12 * np.eye(3), Atz[..., None])[..., 0]
    return np.concatenate([Z, lam], axis=-1)


def _distinct_minima(X: np.ndarray, cost: np.ndarray, n: int, rtol: float = 1e-4) -> list[int]:
    """Indices of rows of X that are distinct local minima up to the sign of iota (two rows
    are the same minimum if ``min |iota1 -+ iota2| <= rtol |iota1|``; the tolerance also
    merges points of the nearly flat valleys that symmetric points such as example 3.5
    have)."""
    keep: list[int] = []
    reps: list[np.ndarray] = []
    for k in np.argsort(cost):
        io = X[k, :n]
        tol = rtol * np.linalg.norm(io)
        if all(min(np.linalg.norm(io - r), np.linalg.norm(io + r)) > tol for r in reps):
            reps.append(io)
            keep.append(int(k))
    return keep


def _orient(i: np.ndarray, B: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Of the two equivalent current vectors +-i (same force, eq 4.12), the one whose stable
    dipole orientation ``m || B i`` is within 90 degrees of ``-f_d``."""
    s = np.sign(np.einsum("...k,...k->...", np.einsum("...kc,...c->...k", B, i), -f))
    s = np.where(s == 0, 1.0, s)
    return i * s[..., None]


def unlimited_skid(
    B: np.ndarray, D: np.ndarray, gamma: float, f_d: np.ndarray, n_starts: int = 200, seed: int = 0
) -> SkidSolution:
    """Cheapest currents with the seed orientation free (unlimited skid), eqs 10.1-10.4.

    Minimises ``J = iota'iota`` subject to ``iota' M_j iota = f_j`` (eq 10.2; ``M_j`` of eq
    4.15), equivalent to minimising ``C = i'i/|B i|`` (eq 10.1) in physical currents.  The
    Lagrange conditions (eq 10.4, 9 equations in 9 unknowns) are solved by damped
    Newton-Raphson (:func:`newton_kkt`) from ``n_starts`` random starts in one vectorized
    iteration; converged points are kept if they satisfy the second-order condition for a
    minimum (:func:`is_local_min`) and merged up to the sign of the whole vector (``-iota``
    gives the same force).  The global minimum is returned as physical currents
    ``i = iota |B iota|/gamma`` (eq 4.13 as corrected in :func:`physical_current`), with
    ``alpha = |B i|`` (T/N) and the skid angle between ``m || b`` and ``-f_d``.  Of the two
    signs the one with skid angle <= 90 degrees is returned (the other sign gives the same
    force with the seed turned over, skid angle 180 - that); ``n_minima`` counts the
    distinct local minima found and ``minima`` lists them.
    """
    B, D = _check_BD(B, D)
    gamma = _check_gamma(gamma)
    if B.ndim != 2:
        raise ConfigError("unlimited_skid takes one point: B (3, n), D (3, 3, n)")
    if isinstance(n_starts, bool) or not isinstance(n_starts, int | np.integer) or n_starts < 1:
        raise ConfigError(f"n_starts must be a positive integer, got {n_starts!r}")
    f = unit_vectors(f_d, "force direction")
    n = B.shape[-1]
    M = dipole_M(B, D)
    s = float(np.max(np.abs(M)))
    Ms = np.broadcast_to(M / s, (n_starts,) + M.shape)  # iota = iota_s/sqrt(s)
    fs = np.broadcast_to(f, (n_starts, 3))
    X0 = _newton_starts(Ms[:1], f[None], n_starts, np.random.default_rng(seed))[0]
    X, rn = newton_kkt(Ms, fs, X0)
    ok = rn < 1e-10
    ok[ok] = is_local_min(Ms[ok], X[ok])
    if not np.any(ok):
        raise InfeasibleError(
            "Newton-Raphson on eqs 10.4 found no local minimum from "
            f"{n_starts} starts; increase n_starts"
        )
    Xo = X[ok]
    J = np.sum(Xo[:, :n] ** 2, axis=1)
    keep = _distinct_minima(Xo, J, n)
    out = []
    for k in keep:
        iota = Xo[k, :n] / np.sqrt(s)
        i = _orient(physical_current(iota, B, gamma), B, f)
        b = B @ i
        out.append(
            {
                "cost": float(i @ i),
                "J": float(iota @ iota),
                "alpha": float(np.linalg.norm(b)),
                "skid_angle_deg": float(angle_deg(b, -f)),
                "currents": i.tolist(),
            }
        )
    i = np.array(out[0]["currents"])
    b = B @ i
    return SkidSolution(
        mode="unlimited",
        currents=i,
        alpha=out[0]["alpha"],
        alpha_opt=out[0]["alpha"],
        status=STATUS_OK,
        reason=(
            f"global minimum of iota'iota (eq 10.2) over {len(out)} distinct local minima "
            f"found by Newton-Raphson from {n_starts} starts (eqs 10.4)"
        ),
        skid_angle_deg=out[0]["skid_angle_deg"],
        field_direction=b / np.linalg.norm(b),
        force_direction=f,
        cost=out[0]["cost"],
        n_minima=len(out),
        minima=tuple(out),
    )


def unlimited_skid_batch(
    B: np.ndarray, D: np.ndarray, gamma: float, f_d: np.ndarray, n_starts: int = 12, seed: int = 0
) -> dict[str, np.ndarray]:
    """Unlimited-skid global minima for many (point, direction) cases at once (workspace
    maps): Newton on eqs 10.4 from ``n_starts`` starts per case, all cases in one batch.

    ``B`` (K, 3, n), ``D`` (K, 3, 3, n), ``f_d`` (K, 3).  Returns a dict of arrays:
    ``currents`` (K, n) A/N (NaN where no start converged to a minimum), ``alpha`` (K,) T/N,
    ``skid_angle_deg`` (K,), ``cost`` (K,) i'i.  With few starts the result is the best
    minimum found, an upper bound on the global one.
    """
    B, D = _check_BD(B, D)
    gamma = _check_gamma(gamma)
    K, n = B.shape[0], B.shape[-1]
    f = np.broadcast_to(unit_vectors(f_d, "force direction"), (K, 3))
    M = dipole_M(B, D)
    s = np.max(np.abs(M), axis=(1, 2, 3))
    Ms = M / s[:, None, None, None]
    X0 = _newton_starts(Ms, f, n_starts, np.random.default_rng(seed)).reshape(-1, n + 3)
    Mrep = np.repeat(Ms, n_starts, axis=0)
    frep = np.repeat(f, n_starts, axis=0)
    X, rn = newton_kkt(Mrep, frep, X0, iters=60)
    ok = rn < 1e-9
    ok[ok] = is_local_min(Mrep[ok], X[ok])
    J = np.where(ok, np.sum(X[:, :n] ** 2, axis=1), np.inf).reshape(K, n_starts)
    best = np.argmin(J, axis=1)
    Xb = X.reshape(K, n_starts, n + 3)[np.arange(K), best, :n] / np.sqrt(s)[:, None]
    found = np.isfinite(J[np.arange(K), best])
    i = _orient(physical_current(Xb, B, gamma), B, f)
    i[~found] = np.nan
    b = np.einsum("kac,kc->ka", B, i)
    return {
        "currents": i,
        "alpha": np.linalg.norm(b, axis=1),
        "skid_angle_deg": angle_deg(b, -f),
        "cost": np.sum(i**2, axis=1),
    }


def sphere_points(n: int) -> np.ndarray:
    """``n`` nearly uniform unit vectors (Fibonacci sphere), shape (n, 3)."""
    k = np.arange(n) + 0.5
    z = 1 - 2 * k / n
    phi = np.pi * (3 - np.sqrt(5)) * k
    r = np.sqrt(1 - z**2)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def unlimited_cost_on_sphere(
    B: np.ndarray, D: np.ndarray, gamma: float, f_d: np.ndarray, n_dir: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unlimited-skid cost as a function of the seed orientation ``n`` (unit, ``m = gamma n``).

    For a fixed orientation with ``b = a n`` (a > 0) the force condition
    ``D[p, gamma n] i = f_d`` and ``B i = a n`` are linear: ``i = p + a q`` with
    ``p = G^+ [f_d; 0]``, ``q = G^+ [0; n]`` (G of eq 10.9 with ``f_hat = -n``; ``G^+`` the
    inverse for six coils, the minimum-norm pseudo-inverse for more).  Eq 10.1,
    ``C = i'i / a = |p|^2/a + 2 p.q + a |q|^2``, is least at ``a = |p|/|q|`` where
    ``C = 2(|p||q| + p.q)``; minimising that over ``n`` is the unlimited-skid problem.

    Returns ``C`` ((A/N)^2 per T/N), ``a`` (T/N) and currents (A/N) for each ``n``
    (``C = inf`` where G is singular).
    """
    B, D = _check_BD(B, D)
    f = unit_vectors(f_d, "force direction")
    nd = unit_vectors(n_dir, "orientation")
    K = len(nd)
    G = g_matrix(np.broadcast_to(B, (K,) + B.shape), np.broadcast_to(D, (K,) + D.shape), gamma, -nd)
    rhs = np.zeros((K, 6, 2))
    rhs[:, :3, 0] = f
    rhs[:, 3:, 1] = nd
    with np.errstate(all="ignore"):
        try:
            X = _min_norm_solve(G, rhs)
        except np.linalg.LinAlgError:
            X = np.einsum("kab,kbc->kac", np.linalg.pinv(G), rhs)
        p, q = X[..., 0], X[..., 1]
        pn, qn = np.linalg.norm(p, axis=1), np.linalg.norm(q, axis=1)
        C = 2 * (pn * qn + np.sum(p * q, axis=1))
        a = pn / qn
        cur = p + a[:, None] * q
    C = np.where(np.isfinite(C), C, np.inf)
    return C, a, cur


def unlimited_skid_sphere(
    B: np.ndarray, D: np.ndarray, gamma: float, f_d: np.ndarray, n_grid: int = 20000
) -> dict[str, Any]:
    """Independent check of :func:`unlimited_skid`: grid minimum of
    :func:`unlimited_cost_on_sphere` polished by Nelder-Mead over two angles.  Returns a dict
    with ``currents`` (A/N), ``alpha`` (T/N), ``cost`` (i'i), ``skid_angle_deg``."""
    from scipy.optimize import minimize

    f = unit_vectors(f_d, "force direction")
    pts = sphere_points(n_grid)
    C, _, _ = unlimited_cost_on_sphere(B, D, gamma, f, pts)
    n0 = pts[int(np.argmin(C))]

    def to_n(t):
        return np.array([np.sin(t[0]) * np.cos(t[1]), np.sin(t[0]) * np.sin(t[1]), np.cos(t[0])])

    t0 = np.array([np.arccos(np.clip(n0[2], -1, 1)), np.arctan2(n0[1], n0[0])])
    res = minimize(
        lambda t: unlimited_cost_on_sphere(B, D, gamma, f, to_n(t)[None])[0][0],
        t0,
        method="Nelder-Mead",
        options={"xatol": 1e-10, "fatol": 1e-14, "maxiter": 4000},
    )
    nb = to_n(res.x)
    _, a, cur = unlimited_cost_on_sphere(B, D, gamma, f, nb[None])
    i = cur[0]
    return {
        "currents": i,
        "alpha": float(a[0]),
        "cost": float(i @ i),
        "C": float(res.fun),
        "skid_angle_deg": float(angle_deg(nb, -f)),
    }
