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
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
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
            "i_o' M_j i_o = 0 is required (Meeker 1996, sec 5.4 / eq 7.2)")
    H = np.einsum("a,jab->jb", i_o, M)
    sv = np.linalg.svd(H, compute_uv=False)
    if not sv.min() > 1e-10 * m * c:
        raise InfeasibleError(
            f"H[i_o] has rank < k = {M.shape[0]} (smallest singular value {sv.min():.3g}): "
            "no finite slew rate at f = 0 (Theorem 5.2); choose another i_o")


def _problem_scales(M, i_o, Q):
    """Units of the non-dimensional problem used inside :func:`trace_rays`.

    Returns ``(m, c, q)``: ``m = max|M|`` [force/current^2], ``c = |i_o|`` [current] and
    ``q = lambda_max(Q)``.  With ``M = m M~``, ``i = c i~``, ``Q = q Q~`` and
    ``f = m c^2 f~`` eq 7.2 keeps its form, and eq 7.5 holds with ``lambda = (q/m) lambda~``
    (``2Q(i - i_o) + 2 sum lambda_j M_j i = q c [2Q~(i~ - i~_o) + 2 sum lambda~_j M~_j i~]``).
    Requires a valid bias (:func:`_check_bias`), so ``m, c > 0``.
    """
    return (float(np.abs(M).max()), float(np.linalg.norm(i_o)),
            float(np.linalg.eigvalsh(Q).max()))


def ray_directions(n_dir: int, k: int = 2, n_polar: int | None = None) -> np.ndarray:
    """Unit force directions: ``n_dir`` angles on the circle (k = 2) or a polar x azimuth
    grid on the sphere (k = 3; ``n_polar`` polar angles).  Returns ``(m, k)``."""
    if k == 1:
        return np.array([[1.0], [-1.0]])
    if k == 2:
        th = 2 * np.pi * np.arange(n_dir) / n_dir
        return np.stack([np.cos(th), np.sin(th)], axis=1)
    if k == 3:
        n_polar = n_polar or max(3, n_dir // 2)
        th = np.linspace(0, np.pi, n_polar)
        ph = 2 * np.pi * np.arange(n_dir) / n_dir
        T, P = np.meshgrid(th, ph, indexing="ij")
        return np.stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)],
                        axis=-1).reshape(-1, 3)
    raise ConfigError(f"ray_directions supports k = 1, 2, 3, not {k}")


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

    STATUSES = {"ok": "the ray reached the last requested force",
                "singular": "the KKT matrix of eq 7.6 became singular or the Newton "
                            "correction failed: the ray stopped there"}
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
    for it in range(max_iter):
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


def trace_rays(M, i_o, directions, s_out, Q=None, *, h0: float | None = None,
               h_max: float | None = None, h_min: float | None = None, tol: float = 1e-12,
               sing_tol: float = 1e-9, max_newton: int = 6) -> DirectPath:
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
    fscale = mscale * cscale**2                   # force unit of the scaled problem
    Mt, it_o, Qt = M / mscale, i_o / cscale, Q / qscale
    # magnitudes one ulp apart may coincide after the scaling: trace the distinct ones
    st_out, back = np.unique(s_out / fscale, return_inverse=True)
    X, _, SIG, status, message, steps = _trace_scaled(
        Mt, it_o, Qt, D, st_out, fscale,
        None if h0 is None else h0 / fscale, None if h_max is None else h_max / fscale,
        1e-10 if h_min is None else h_min / fscale, tol, sing_tol, max_newton)
    X, SIG = X[:, back], SIG[:, back]
    cur = X[..., :n] * cscale
    lam = X[..., n:] * (qscale / mscale)
    cur[:, 0] = i_o                               # exactly the bias at f = 0
    lam[:, 0] = 0.0
    F = s_out[None, :, None] * D[:, None, :]
    with np.errstate(invalid="ignore"):
        RES = np.abs(kkt_residual(M, i_o, Q, cur, lam, F)).max(axis=-1)
    info = {"scales": {"force_matrix": mscale, "current": cscale, "weight": qscale,
                       "force": fscale}}
    return DirectPath(directions=D, s=s_out, currents=cur, multipliers=lam,
                      residual=RES, min_singular=SIG, status=tuple(status),
                      message=tuple(message), n_steps=steps, info=info)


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
                message[r] = (f"continuation stopped at |f| = {fmt(s)}: Newton correction "
                              f"fails with step {step * fscale:.2g} (KKT matrix smallest/"
                              f"largest singular value {sv[jj, -1] / sv[jj, 0]:.3g})")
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
            message[r] = (f"KKT matrix of eq 7.6 singular between |f| = {fmt(s_prev)} and "
                          f"{fmt(s)} (its determinant changed sign): the second-order "
                          f"condition is lost there and the optimal branch ends")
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
            message[r] = (f"KKT matrix of eq 7.6 singular at |f| = {fmt(s)} (relative "
                          f"smallest singular value {rel[jj]:.3g}); the optimal branch ends "
                          "here")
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
    _check_bias(M, i_o)              # also when every force is zero (then i = i_o)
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
    return DirectPath(directions=path.directions, s=path.s * c**2, currents=path.currents * c,
                      multipliers=path.multipliers, residual=path.residual * c**2,
                      min_singular=path.min_singular, status=path.status,
                      message=path.message, n_steps=path.n_steps,
                      info={**path.info, "scaled_by": c})


# ---------------------------------------------------------------------------------------------
# choice of i_o (section 9.1)
# ---------------------------------------------------------------------------------------------

def slew_matrix(M, i_o, Q=None) -> np.ndarray:
    """Current rate per force rate at f = 0, ``di/df`` (Meeker 1996, eq 9.6).

    At f = 0, lambda = 0 and eq 7.6 gives ``di/df = (1/2) Q^-1 H' (H Q^-1 H')^-1`` with
    ``H = H[i_o] = [i'_o M_j]``.  Note: the printed eq 9.6 omits the factor 1/2 that comes from
    ``d(i'M_j i) = 2 i'M_j di``; it is included here (checked against the continuation).

    Returns
    -------
    (n, k) array
    """
    M, i_o, Q = _as_problem(M, i_o, Q)
    H = np.einsum("b,jab->ja", i_o, M)
    Qi = np.linalg.inv(Q)
    return 0.5 * Qi @ H.T @ np.linalg.inv(H @ Qi @ H.T)


def slew_gain(M, i_o, Q=None) -> float:
    """Worst-direction current slew per unit force slew at f = 0 (eq 9.7):
    ``sigma_max[di/df]``; for Q = I this is ``1 / (2 sigma_min[H[i_o]])`` (eq 9.9)."""
    return float(np.linalg.svd(slew_matrix(M, i_o, Q), compute_uv=False).max())


def bias_direction_search(M, starts: int = 20, rng=0, tol: float = 1e-10):
    """Bias direction with the smallest worst-case slew at f = 0, Q = I (eqs. 9.8-9.9).

    Maximizes ``sigma_min(H[u])`` over unit vectors u with ``u' M_j u = 0`` (eq. 9.9) by
    SLSQP in epigraph form (maximize t s.t. all principal minors of ``H H' - t I`` >= 0, which
    is smooth where the singular values coalesce), from ``starts`` random starts.

    Returns
    -------
    (u, sigma_min, slew_gain): best unit direction, its sigma_min(H) and 1/(2 sigma_min).
    """
    from itertools import combinations

    from scipy.optimize import minimize

    M, _, _ = _as_problem(M, np.zeros(np.shape(M)[-1]))
    k, n, _ = M.shape
    if k > 4:
        raise ConfigError("bias_direction_search supports k <= 4")
    gen = np.random.default_rng(rng)
    subsets = [c for r in range(1, k + 1) for c in combinations(range(k), r)]

    def minors(z):
        u, t = z[:n], z[n]
        H = np.einsum("a,jab->jb", u, M)
        G = H @ H.T - t * np.eye(k)
        return np.array([np.linalg.det(G[np.ix_(c, c)]) for c in subsets])

    cons = [{"type": "eq", "fun": lambda z: np.concatenate(
                [np.einsum("a,jab,b->j", z[:n], M, z[:n]), [z[:n] @ z[:n] - 1]])},
            {"type": "ineq", "fun": minors}]
    best = None
    for _ in range(starts):
        u0 = gen.normal(size=n)
        u0 /= np.linalg.norm(u0)
        r = minimize(lambda z: -z[n], np.concatenate([u0, [0.0]]), constraints=cons,
                     method="SLSQP", options={"ftol": 1e-14, "maxiter": 1000})
        u = r.x[:n] / np.linalg.norm(r.x[:n])
        if np.abs(np.einsum("a,jab,b->j", u, M, u)).max() > 1e-8:
            continue
        sv = float(np.linalg.svd(np.einsum("a,jab->jb", u, M), compute_uv=False)[-1])
        if best is None or sv > best[1]:
            best = (u, sv)
    if best is None or best[1] <= tol:
        raise InfeasibleError("no bias direction with i_o'M_j i_o = 0 and rank H = k found "
                              "(Theorem 5.2)")
    return best[0], best[1], 0.5 / best[1]


def euler_rays(M, i_o, directions, s_max: float = 1.0, ds: float = 0.02, Q=None
               ) -> DirectPath:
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
    return DirectPath(D, s, X[..., :n], X[..., n:], res, np.full(res.shape, np.nan),
                      ("ok",) * m, ("explicit Euler, no correction",) * m, nst,
                      {"method": "euler", "ds": ds})
