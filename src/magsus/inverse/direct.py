"""Direct (power-optimal) current laws by continuation of the Kuhn-Tucker conditions.

Meeker (1996), ch 7 and ch 9: the currents realizing a force ``f`` are the solution of

    min_i (i - i_o)' Q (i - i_o)   subject to   i' M_j i = f_j,  j = 1..k          (eq 7.2)

traced out of ``f = 0`` (where ``i = i_o``, ``lambda = 0``) along rays ``f = s d`` by
continuation of the Kuhn-Tucker conditions (eq 7.5),

    F(i, lambda; s) = [ 2 Q (i - i_o) + 2 H'[i] lambda ;  H[i] i - s d ] = 0,

whose derivative along the ray is the ODE of eq 7.6.  Instead of the dissertation's plain Euler
steps (App A.3) every step is a tangent predictor followed by Newton corrections back onto the
KKT manifold, with an adaptive step length.  A (near-)singular KKT matrix on a path is detected
(smallest singular value) and reported per ray instead of silently producing garbage.

Units: the functions are unit-agnostic; for the non-dimensional 8-pole bearing of App A the
currents are ``mu0 N i / (g_o b_sat)`` and the forces ``mu0 f / (a b_sat^2)`` (eqs A.1-A.3).
In SI, currents are in A, forces in N and ``M_j`` in N/A^2.

The optimization problem itself (input checks, scales, ray directions, the Kuhn-Tucker
conditions of eq 7.5 and their matrix, eq 7.6) is in :mod:`magsus.inverse.direct_problem`;
the choice of the bias ``i_o`` by its slew rate (section 9.1) in
:mod:`magsus.inverse.direct_bias`.  Their public names are re-exported here for the importers
that name this module.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.direct_bias import bias_direction_search, slew_gain, slew_matrix
from magsus.inverse.direct_problem import (
    _as_problem,
    _check_bias,
    _problem_scales,
    kkt_matrix,
    kkt_residual,
    ray_directions,
    reduced_curvature,
)
from magsus.results import Serializable

__all__ = [
    "DirectPath",
    "kkt_residual",
    "kkt_matrix",
    "reduced_curvature",
    "trace_rays",
    "euler_rays",
    "solve_direct",
    "one_dof_exact",
    "scaled_solution",
    "slew_matrix",
    "slew_gain",
    "bias_direction_search",
    "ray_directions",
]


# ---------------------------------------------------------------------------------------------
# continuation along rays
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class DirectPath(Serializable):
    """Direct-optimal currents along rays ``f = s d`` (Meeker 1996, eq 7.6, eq 7.8).

    Attributes
    ----------
    directions : (m, k) array
        Unit force directions ``d``.
    s : (p,) array
        Force magnitudes at which the solution is stored (starts at 0).
    currents : (m, p, n) array
        Optimal currents; NaN beyond the point where a ray stopped.
    multipliers : (m, p, k) array
        Lagrange multipliers lambda.
    residual : (m, p) array
        Max-abs KKT residual (eq 7.5) at each stored point.
    min_singular : (m, p) array
        Smallest singular value of the KKT matrix of eq 7.6 (near 0: singular).
    status : tuple of str
        Per ray, one of :attr:`STATUSES`: ``"ok"`` or ``"singular"`` (KKT matrix singular /
        Newton failed).
    message : tuple of str
        Per ray: a human-readable explanation (where and why a ray stopped).
    n_steps : int
        Accepted continuation steps (shared by all rays).
    ok : bool
        True when every ray reached the last requested force (in the JSON too).

    A batch of rays: ``status`` and ``message`` hold one entry per ray (not the single
    ``status``/``message`` of :class:`magsus.results.Result`); ``ok`` is the batch's verdict.
    """

    STATUSES = {
        "ok": "the ray reached the last requested force",
        "singular": "the KKT matrix of eq 7.6 became singular or the Newton "
        "correction failed: the ray stopped there",
    }
    _json_extra = ("ok",)

    directions: np.ndarray
    s: np.ndarray
    currents: np.ndarray
    multipliers: np.ndarray
    residual: np.ndarray
    min_singular: np.ndarray
    status: tuple[str, ...]
    message: tuple[str, ...]
    n_steps: int = 0
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """True when every ray reached the last requested force."""
        return all(st == "ok" for st in self.status)

    @property
    def forces(self) -> np.ndarray:
        """Commanded forces ``s d``, shape ``(m, p, k)``."""
        return self.s[None, :, None] * self.directions[:, None, :]


def _newton(M, i_o, Q, x, f, n, tol, max_iter):
    """Batched Newton correction of the KKT conditions at fixed forces ``f``.

    Returns (x, residual_norm, iterations_used, converged_mask)."""
    it_used = np.zeros(x.shape[0], dtype=int)
    res = np.abs(kkt_residual(M, i_o, Q, x[:, :n], x[:, n:], f)).max(axis=1)
    for _it in range(max_iter):
        todo = res > tol
        if not todo.any():
            break
        xi = x[todo]
        F = kkt_residual(M, i_o, Q, xi[:, :n], xi[:, n:], f[todo])
        J = kkt_matrix(M, Q, xi[:, :n], xi[:, n:])
        try:
            dx = np.linalg.solve(J, F[..., None])[..., 0]
        except np.linalg.LinAlgError:
            dx = np.stack([np.linalg.lstsq(Jp, Fp, rcond=None)[0] for Jp, Fp in zip(J, F)])
        x = x.copy()
        x[todo] = xi - dx
        it_used[todo] += 1
        res[todo] = np.abs(kkt_residual(M, i_o, Q, x[todo, :n], x[todo, n:], f[todo])).max(axis=1)
    conv = np.isfinite(res) & (res <= tol)
    return x, res, it_used, conv


def trace_rays(
    M,
    i_o,
    directions,
    s_out,
    Q=None,
    *,
    h0: float | None = None,
    h_max: float | None = None,
    h_min: float | None = None,
    tol: float = 1e-12,
    sing_tol: float = 1e-9,
    max_newton: int = 6,
) -> DirectPath:
    """Continue the KKT conditions of eq 7.2 along many force rays at once (eq 7.6, 7.8).

    Predictor: tangent of eq 7.6; corrector: Newton on eq 7.5 at the new force; step length
    adapted to the Newton convergence (halved on failure, grown after easy steps) and shared
    by all rays in the batch.  The output points ``s_out`` are hit exactly.

    The continuation runs on the non-dimensional problem of :func:`_problem_scales`
    (``M / max|M|``, ``i / |i_o|``, ``Q / lambda_max(Q)``, ``f / (max|M| |i_o|^2)``), so the
    step control, the Newton tolerance and the singularity test do not depend on the units
    or the scale of ``M``, ``i_o`` and ``Q``; the results are mapped back (eq 7.17 similarity
    for the currents, ``lambda = lambda~ lambda_max(Q) / max|M|``).

    Parameters
    ----------
    M : (k, n, n) array_like
        Force matrices ``M_j`` (eq 1.13); any units ``[force/current^2]``.
    i_o : (n,) array_like
        Bias vector (``i'_o M_j i_o = 0``, ``rank H[i_o] = k``).
    directions : (m, k) array_like
        Force directions (normalized here).
    s_out : (p,) array_like
        Increasing force magnitudes at which to store the solution; 0 is prepended if absent.
    Q : (n, n) array_like, optional
        Positive definite current weight (default identity: resistive power, eq 7.1).
    h0, h_max, h_min : float, optional
        Initial, largest and smallest step length in s (force units).  Defaults:
        ``s_end / 50``, ``s_end / 8`` and ``1e-10 max|M| |i_o|^2``.
    tol : float
        Newton tolerance on the max-abs residual of the non-dimensional KKT conditions
        (eq 7.5), times ``max(1, s~)``.
    sing_tol : float
        A ray stops as ``"singular"`` when the smallest singular value of the
        non-dimensional KKT matrix, relative to its largest, falls below this.

    Returns
    -------
    DirectPath
        ``residual`` is the max-abs residual of eq 7.5 in the caller's units;
        ``min_singular`` the smallest singular value of the non-dimensional KKT matrix.
    """
    M, i_o, Q = _as_problem(M, i_o, Q)
    _check_bias(M, i_o)
    k, n, _ = M.shape
    D = np.atleast_2d(np.asarray(directions, float))
    if D.shape[1] != k:
        raise ConfigError(f"directions must have k = {k} columns, got {D.shape[1]}")
    nrm = np.linalg.norm(D, axis=1)
    if np.any(nrm == 0) or not np.all(np.isfinite(nrm)):
        raise ConfigError("force directions must be finite and non-zero")
    D = D / nrm[:, None]
    s_out = np.asarray(s_out, float).reshape(-1)
    if s_out.size == 0 or np.any(~np.isfinite(s_out)) or np.any(s_out < 0):
        raise ConfigError("force magnitudes s_out must be finite and >= 0")
    if np.any(np.diff(s_out) <= 0):
        raise ConfigError("force magnitudes s_out must be strictly increasing")
    if s_out[0] != 0.0:
        s_out = np.concatenate([[0.0], s_out])
    for name, v in (("h0", h0), ("h_max", h_max), ("h_min", h_min)):
        if v is not None and not (np.isfinite(v) and v > 0):
            raise ConfigError(f"step length {name} must be a positive number (got {v})")
    mscale, cscale, qscale = _problem_scales(M, i_o, Q)
    fscale = mscale * cscale**2  # force unit of the scaled problem
    Mt, it_o, Qt = M / mscale, i_o / cscale, Q / qscale
    # magnitudes one ulp apart may coincide after the scaling: trace the distinct ones
    st_out, back = np.unique(s_out / fscale, return_inverse=True)
    X, _, SIG, status, message, steps = _trace_scaled(
        Mt,
        it_o,
        Qt,
        D,
        st_out,
        fscale,
        None if h0 is None else h0 / fscale,
        None if h_max is None else h_max / fscale,
        1e-10 if h_min is None else h_min / fscale,
        tol,
        sing_tol,
        max_newton,
    )
    X, SIG = X[:, back], SIG[:, back]
    cur = X[..., :n] * cscale
    lam = X[..., n:] * (qscale / mscale)
    cur[:, 0] = i_o  # exactly the bias at f = 0
    lam[:, 0] = 0.0
    F = s_out[None, :, None] * D[:, None, :]
    with np.errstate(invalid="ignore"):
        RES = np.abs(kkt_residual(M, i_o, Q, cur, lam, F)).max(axis=-1)
    info = {
        "scales": {"force_matrix": mscale, "current": cscale, "weight": qscale, "force": fscale}
    }
    return DirectPath(
        directions=D,
        s=s_out,
        currents=cur,
        multipliers=lam,
        residual=RES,
        min_singular=SIG,
        status=tuple(status),
        message=tuple(message),
        n_steps=steps,
        info=info,
    )


def _trace_scaled(M, i_o, Q, D, s_out, fscale, h0, h_max, h_min, tol, sing_tol, max_newton):
    """Predictor-corrector continuation of :func:`trace_rays` on the non-dimensional problem
    (``max|M| = |i_o| = lambda_max(Q) = 1``); ``fscale`` converts s to the caller's force
    units in the messages.  Returns (X, RES, SIG, status, message, steps)."""
    k, n, _ = M.shape
    m, p = D.shape[0], s_out.size
    s_end = float(s_out[-1])
    h_max = h_max or max(s_end / 8.0, 1e-12)
    h = h0 or min(h_max, max(s_end / 50.0, 1e-12), 0.05)

    def fmt(v):
        return f"{v * fscale:.6g}"

    X = np.zeros((m, p, n + k))
    X[:] = np.nan
    RES = np.full((m, p), np.nan)
    SIG = np.full((m, p), np.nan)
    x = np.concatenate([np.tile(i_o, (m, 1)), np.zeros((m, k))], axis=1)
    X[:, 0] = x
    RES[:, 0] = np.abs(kkt_residual(M, i_o, Q, x[:, :n], x[:, n:], 0 * D)).max(axis=1)
    sv0 = np.linalg.svd(kkt_matrix(M, Q, x[:, :n], x[:, n:]), compute_uv=False)
    SIG[:, 0] = sv0[:, -1]
    # sign of det(KKT matrix): it flips exactly when the path crosses a singular point (the
    # reduced Hessian of eq 7.2 loses definiteness or H[i] loses rank), even when a step jumps
    # over the singular point without landing near it
    det_sign0 = np.linalg.slogdet(kkt_matrix(M, Q, x[:, :n], x[:, n:]))[0]
    alive = np.ones(m, dtype=bool)
    status = ["ok"] * m
    message = ["reached s = " + fmt(s_end)] * m
    s = 0.0
    steps = 0
    q = 1
    while q < p and alive.any():
        target = s_out[q]
        step = min(h, target - s)
        idx = np.flatnonzero(alive)
        xa = x[idx]
        J = kkt_matrix(M, Q, xa[:, :n], xa[:, n:])
        rhs = np.concatenate([np.zeros((idx.size, n)), D[idx]], axis=1)
        try:
            tang = np.linalg.solve(J, rhs[..., None])[..., 0]
        except np.linalg.LinAlgError:
            tang = np.stack([np.linalg.lstsq(Jp, r, rcond=None)[0] for Jp, r in zip(J, rhs)])
        s_new = s + step
        xp = xa + step * tang
        ftol = tol * max(1.0, s_new)
        xc, res, its, conv = _newton(M, i_o, Q, xp, s_new * D[idx], n, ftol, max_newton)
        bad = ~conv | ~np.all(np.isfinite(xc), axis=1)
        if bad.any() or its.max(initial=0) > 4:
            if step > h_min:
                h = step * 0.5
                continue
            # step cannot be reduced further: the failing rays stop here
            sv = np.linalg.svd(J, compute_uv=False)
            for jj in np.flatnonzero(bad):
                r = idx[jj]
                alive[r] = False
                status[r] = "singular"
                message[r] = (
                    f"continuation stopped at |f| = {fmt(s)}: Newton correction "
                    f"fails with step {step * fscale:.2g} (KKT matrix smallest/"
                    f"largest singular value {sv[jj, -1] / sv[jj, 0]:.3g})"
                )
            keep = ~bad
            idx, xc, res = idx[keep], xc[keep], res[keep]
            if idx.size == 0:
                break
        x[idx] = xc
        s_prev, s = s, s_new
        steps += 1
        Jn = kkt_matrix(M, Q, xc[:, :n], xc[:, n:])
        flipped = np.linalg.slogdet(Jn)[0] != det_sign0[idx]
        for jj in np.flatnonzero(flipped):
            r = idx[jj]
            alive[r] = False
            status[r] = "singular"
            message[r] = (
                f"KKT matrix of eq 7.6 singular between |f| = {fmt(s_prev)} and "
                f"{fmt(s)} (its determinant changed sign): the second-order "
                f"condition is lost there and the optimal branch ends"
            )
        if flipped.any():
            keep = ~flipped
            idx, xc, res, Jn = idx[keep], xc[keep], res[keep], Jn[keep]
            if idx.size == 0:
                break
        sv = np.linalg.svd(Jn, compute_uv=False)
        rel = sv[:, -1] / sv[:, 0]
        sing = rel < sing_tol
        for jj in np.flatnonzero(sing):
            r = idx[jj]
            alive[r] = False
            status[r] = "singular"
            message[r] = (
                f"KKT matrix of eq 7.6 singular at |f| = {fmt(s)} (relative "
                f"smallest singular value {rel[jj]:.3g}); the optimal branch ends "
                "here"
            )
        if s >= target - 1e-15 * max(1.0, target):
            s = float(target)
            X[idx, q] = xc
            RES[idx, q] = res
            SIG[idx, q] = sv[:, -1]
            q += 1
        if its.max(initial=0) <= 2:
            h = min(h * 1.6, h_max)
    return X, RES, SIG, status, message, steps


def solve_direct(M, i_o, f, Q=None, **kw) -> tuple[np.ndarray, np.ndarray]:
    """Direct-optimal currents for given forces by continuation from f = 0 (eq 7.2, 7.6).

    Parameters
    ----------
    M : (k, n, n) array_like
    i_o : (n,) array_like
    f : (..., k) array_like
        Forces; each is reached along its own ray ``s f/|f|``.
    Q : (n, n) array_like, optional

    Returns
    -------
    currents : (..., n) array
    multipliers : (..., k) array

    Raises
    ------
    InfeasibleError
        If the KKT matrix becomes singular on the way to some force.
    """
    M, i_o, Q = _as_problem(M, i_o, Q)
    _check_bias(M, i_o)  # also when every force is zero (then i = i_o)
    k, n, _ = M.shape
    f = np.asarray(f, float)
    if f.ndim == 0 or f.shape[-1] != k:
        raise ConfigError(f"forces must have k = {k} components, got shape {f.shape}")
    if not np.all(np.isfinite(f)):
        raise ConfigError("forces contain non-finite entries")
    flat = f.reshape(-1, k)
    mag = np.linalg.norm(flat, axis=1)
    I = np.tile(i_o, (flat.shape[0], 1))
    L = np.zeros((flat.shape[0], k))
    nz = mag > 0
    if nz.any():
        # rays share the step schedule; every distinct magnitude is an output point
        order = np.argsort(mag[nz])
        dirs = flat[nz][order] / mag[nz][order, None]
        # trace all rays to the largest magnitude, storing every distinct magnitude
        mags = mag[nz][order]
        uniq = np.unique(mags)
        path = trace_rays(M, i_o, dirs, uniq, Q, **kw)
        if not path.ok:
            bad = [msg for st, msg in zip(path.status, path.message) if st != "ok"]
            raise InfeasibleError("direct-optimal continuation failed: " + bad[0])
        col = np.searchsorted(path.s, mags)
        rows = np.arange(dirs.shape[0])
        sel = np.flatnonzero(nz)[order]
        I[sel] = path.currents[rows, col]
        L[sel] = path.multipliers[rows, col]
    return I.reshape(f.shape[:-1] + (n,)), L.reshape(f.shape[:-1] + (k,))


# ---------------------------------------------------------------------------------------------
# 1-dof example (section 7.2) and similarity (section 7.2.1)
# ---------------------------------------------------------------------------------------------


def one_dof_exact(f, c: float) -> np.ndarray:
    """Closed-form solution of the 1-dof example of section 7.2 (eqs 7.9-7.13).

    From eq 7.12, ``i1 = c/(1+lambda)``, ``i2 = c/(1-lambda)``; lambda in (-1, 1) is the root of
    ``c^2/(1+lambda)^2 - c^2/(1-lambda)^2 = f`` (monotone decreasing), found by bisection.
    Independent of the continuation; used to test it.

    Parameters
    ----------
    f : array_like
        Forces (non-dimensional).
    c : float
        Bias magnitude (``i_o = c (1, 1)``), > 0.

    Returns
    -------
    (..., 2) array of currents (i1, i2).
    """
    if not c > 0:
        raise ConfigError("bias magnitude c must be > 0")
    f = np.asarray(f, float)
    lo = np.full(f.shape, -1.0)
    hi = np.full(f.shape, 1.0)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        g = c**2 / (1 + mid) ** 2 - c**2 / (1 - mid) ** 2 - f
        lo = np.where(g > 0, mid, lo)
        hi = np.where(g > 0, hi, mid)
    lam = 0.5 * (lo + hi)
    return np.stack([c / (1 + lam), c / (1 - lam)], axis=-1)


def scaled_solution(path: DirectPath, c: float) -> DirectPath:
    """Solution for the bias ``c i_o`` from the one for ``i_o`` (section 7.2.1, eq 7.17).

    ``i[c i_o, f] = c i[i_o, f / c^2]``: the rays are the same, the force magnitudes scale by
    ``c^2``, the currents by ``c`` (the multipliers are unchanged: eq 7.5 is homogeneous).
    Valid only for a linear B-H relation (f = i'M i).
    """
    if not c > 0:
        raise ConfigError("bias scale c must be > 0")
    return DirectPath(
        directions=path.directions,
        s=path.s * c**2,
        currents=path.currents * c,
        multipliers=path.multipliers,
        residual=path.residual * c**2,
        min_singular=path.min_singular,
        status=path.status,
        message=path.message,
        n_steps=path.n_steps,
        info={**path.info, "scaled_by": c},
    )


def euler_rays(M, i_o, directions, s_max: float = 1.0, ds: float = 0.02, Q=None) -> DirectPath:
    """Plain explicit Euler integration of eq. 7.6, as in the Mathematica program of App A.3.

    No Newton correction: the iterate drifts off the KKT manifold (the residual is reported).
    Kept to quantify the dissertation's integration error against :func:`trace_rays`.
    """
    M, i_o, Q = _as_problem(M, i_o, Q)
    _check_bias(M, i_o)
    k, n, _ = M.shape
    D = np.atleast_2d(np.asarray(directions, float))
    D = D / np.linalg.norm(D, axis=1)[:, None]
    m = D.shape[0]
    nst = int(round(s_max / ds))
    s = ds * np.arange(nst + 1)
    x = np.concatenate([np.tile(i_o, (m, 1)), np.zeros((m, k))], axis=1)
    X = np.empty((m, nst + 1, n + k))
    X[:, 0] = x
    rhs = np.concatenate([np.zeros((m, n)), D], axis=1)
    for q in range(nst):
        J = kkt_matrix(M, Q, x[:, :n], x[:, n:])
        x = x + ds * np.linalg.solve(J, rhs[..., None])[..., 0]
        X[:, q + 1] = x
    F = s[None, :, None] * D[:, None, :]
    res = np.abs(kkt_residual(M, i_o, Q, X[..., :n], X[..., n:], F)).max(axis=-1)
    return DirectPath(
        D,
        s,
        X[..., :n],
        X[..., n:],
        res,
        np.full(res.shape, np.nan),
        ("ok",) * m,
        ("explicit Euler, no correction",) * m,
        nst,
        {"method": "euler", "ds": ds},
    )
