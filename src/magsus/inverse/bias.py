"""Generalized bias linearization: W with W' M_j W = M_hat_j (Meeker 1996, ch. 6, 8.1-8.3).

A bias linearization maps one bias current i_o and k control currents to the n coil currents,
i = W [i_o; f_1/i_o; ...; f_k/i_o] (eq. 6.12), so that f_j = i_o i_cj exactly (eq. 6.4). W must
solve the generalized bias linearization problem (eq. 6.11)::

    W' M_j W = M_hat_j,  j = 1..k,  M_hat_j = (e_1 e_j+1' + e_j+1 e_1') / 2.

Two routes:

* :func:`solve_newton`: minimum-norm Newton-Raphson on the stacked columns of W (eqs. 6.19-6.24)
  for any k, falling back to minimizing J(W) = sum_j ||W'M_jW - M_hat_j||^2 (eq. 6.17) when
  H H' becomes singular.
* :func:`magsus.inverse.bias_analytic.analytic_W`: from a common totally isotropic space P
  (Theorem 6.2, eqs. 6.29-6.36), in :mod:`magsus.inverse.bias_analytic` with the ready-made P
  of a symmetric bearing (eq. 8.1).

This module holds the problem (M_hat_j, the residual, :class:`BiasLinearization`, the current
law of eq. 6.12 and its changes of frame and bias scale) and the Newton route, including the
numerical search for a common totally isotropic space (eq. 6.37). The public names of
:mod:`magsus.inverse.bias_analytic` are served here too, for the importers that name this
module (on first use, by the module ``__getattr__``: that module imports this one).

Units: W's first column is in amperes of coil current per ampere of bias current i_o (its
scale is free: W diag(s, 1/s, ..., 1/s) is also a solution), the others in A per (N/A).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.results import Result, Serializable
from magsus.validate import count, real_array

_ANALYTIC = (
    "antisymmetric_A",
    "IsotropicDecomposition",
    "isotropic_decomposition",
    "analytic_W",
    "opposed_pole_P",
    "is_symmetric_bearing",
)
"""Public names of :mod:`magsus.inverse.bias_analytic` that this module still serves."""

__all__ = [
    "M_hat",
    "bias_residual",
    "BiasLinearization",
    "CurrentLaw",
    "change_frame",
    "rescale_bias",
    "constraints",
    "constraint_jacobian",
    "solve_newton",
    "find_isotropic_space",
    "find_W",
    "Solver",
]
__all__ += [  # noqa: F822 (served by __getattr__ from magsus.inverse.bias_analytic)
    "antisymmetric_A",
    "IsotropicDecomposition",
    "isotropic_decomposition",
    "analytic_W",
    "opposed_pole_P",
    "is_symmetric_bearing",
]


def __getattr__(name: str) -> Any:
    """The names of :data:`_ANALYTIC`, looked up in :mod:`magsus.inverse.bias_analytic`
    (PEP 562): an import at the top would be circular, since that module imports this one."""
    if name in _ANALYTIC:
        return getattr(importlib.import_module("magsus.inverse.bias_analytic"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def M_hat(k: int) -> np.ndarray:
    """The target matrices M_hat_j of eq. 6.5: zero except entries (1, j+1), (j+1, 1) = 1/2.

    Returns shape (k, k+1, k+1).
    """
    out = np.zeros((k, k + 1, k + 1))
    for j in range(k):
        out[j, 0, j + 1] = out[j, j + 1, 0] = 0.5
    return out


def check_M(M) -> np.ndarray:
    """Force matrices as a finite (k, n, n) array, or a ConfigError naming ``M``."""
    M = real_array(M, "M", ndim=(2, 3))
    if M.ndim == 2:
        M = M[None]
    if M.shape[1] != M.shape[2]:
        raise ConfigError(f"M must have shape (k, n, n) (got {M.shape})", param="M")
    return M


def bias_residual(W: np.ndarray, M: np.ndarray) -> float:
    """max_j max |W' M_j W - M_hat_j| (the check of eqs. 6.11, 8.6-8.7)."""
    M = check_M(M)
    W = real_array(W, "W", shape=(M.shape[1], M.shape[0] + 1))
    R = np.einsum("ai,jab,bk->jik", W, M, W) - M_hat(M.shape[0])
    return float(np.max(np.abs(R)))


@dataclass(frozen=True, eq=False)
class BiasLinearization(Result):
    """A bias-linearization matrix W and how it was found.

    Attributes
    ----------
    W : ndarray, shape (n, k+1)
        Linearizing currents (eq. 6.7); first column the bias vector (A per A of i_o), the
        others control vectors (A per N/A, or per non-dimensional unit).
    residual : float
        max |W' M_j W - M_hat_j| (eq. 6.11).
    method : str
        "newton", "newton+J-minimization" (eq. 6.17 fallback) or "analytic".
    iterations : int
        Newton iterations (or optimizer evaluations) used.
    converged : bool
        Whether the residual reached the requested tolerance.
    status : str
        One of :attr:`STATUSES`: "converged" (``converged`` True) or "not-converged".
    message : str
        What happened.
    """

    STATUSES = {
        "converged": "the residual max |W'M_jW - M_hat_j| reached the tolerance",
        "not-converged": "the residual stayed above the tolerance (W is not a bias "
        "linearization to that accuracy)",
    }
    OK = frozenset({"converged"})
    _json_exclude = ("extra",)

    W: np.ndarray
    residual: float
    method: str
    iterations: int = 0
    converged: bool = True
    message: str = ""
    extra: dict[str, Any] = field(default_factory=dict, compare=False)

    @property
    def status(self) -> str:
        """The status from ``converged``: "converged" or "not-converged"."""
        return "converged" if self.converged else "not-converged"

    @property
    def bias_vector(self) -> np.ndarray:
        """First column of W: coil currents per unit bias current (eq. 8.8)."""
        return self.W[:, 0].copy()

    def current_law(self) -> CurrentLaw:
        """The current law i = W [i_o; f/i_o] (eq. 6.12)."""
        return CurrentLaw(self.W)


@dataclass(frozen=True, eq=False)
class CurrentLaw(Serializable):
    """i = W [i_o; f_1/i_o; ...; f_k/i_o] (Meeker 1996 eq. 6.12), vectorized over forces.

    Parameters
    ----------
    W : ndarray, shape (n, k+1)
    """

    W: np.ndarray

    def __call__(self, f: np.ndarray, i_o: float = 1.0) -> np.ndarray:
        """Coil currents for forces ``f`` of shape (k,) or (m, k); returns (n,) or (m, n).

        ``i_o`` is the bias current (same unit as W's first column expects), nonzero.
        """
        if i_o == 0 or not np.isfinite(i_o):
            raise ConfigError("the bias current i_o must be finite and nonzero (eq. 6.12)")
        f = np.asarray(f, dtype=float)
        k = self.W.shape[1] - 1
        if f.shape[-1:] != (k,):
            raise ConfigError(f"forces must have last dimension k = {k}; got {f.shape}")
        return i_o * self.W[:, 0] + (f / i_o) @ self.W[:, 1:].T


def change_frame(W: np.ndarray, T: np.ndarray) -> np.ndarray:
    """W in the rotated force frame f_B = T f_A: W_B' = diag(1, T) W_A' (eqs. 6.13-6.14)."""
    W = np.asarray(W, dtype=float)
    k = W.shape[1] - 1
    D = np.eye(k + 1)
    D[1:, 1:] = np.asarray(T, dtype=float)
    return (D @ W.T).T


def rescale_bias(W: np.ndarray, s: float) -> np.ndarray:
    """W diag(s, 1/s, ..., 1/s): the same law with the bias current scaled by 1/s."""
    W = np.array(W, dtype=float, copy=True)
    W[:, 0] *= s
    W[:, 1:] /= s
    return W


# --------------------------------------------------------------- Newton (6.3)
def constraints(w: np.ndarray, M: np.ndarray, target: np.ndarray | None = None) -> np.ndarray:
    """F[w] of eqs. 6.20-6.21: W_a' M_j W_b - M_hat_j[a, b] for j and a <= b.

    ``w`` is the stacked columns of W (length (k+1) n). The k (k+1)(k+2)/2 entries are the
    rows of the H matrix of eq. 6.19 (whose printed form is corrupted; App. A.2.4's
    matset.dat decodes it: rows (0,0,x), (0,0,y), (1,1,x), (1,1,y), (2,2,x), (2,2,y),
    (1,2,x), (1,2,y), (0,2,x), (0,1,y), (0,2,y), (0,1,x) for k = 2, i.e. every column pair
    a <= b for both M_x and M_y). ``target`` (m, c, c) replaces M_hat (e.g. eq. 6.37).
    """
    T = M_hat(M.shape[0]) if target is None else target
    c, n = T.shape[1], M.shape[1]
    W = w.reshape(c, n).T
    Q = np.einsum("ai,jab,bk->jik", W, M, W) - T
    a, b = np.triu_indices(c)
    return Q[:, a, b].ravel()


def constraint_jacobian(
    w: np.ndarray, M: np.ndarray, target: np.ndarray | None = None
) -> np.ndarray:
    """dF/dw of :func:`constraints` (the 2H[w] of eq. 6.22), shape (m, c n)."""
    m = M.shape[0]
    c = m + 1 if target is None else target.shape[1]
    n = M.shape[1]
    W = w.reshape(c, n).T
    MW = np.einsum("jab,bc->jca", M, W)  # MW[j, c] = (M_j W_c)'  (row vectors)
    a, b = np.triu_indices(c)
    npair = a.size
    J = np.zeros((m, npair, c, n))
    p = np.arange(npair)
    # d(W_a' M W_b)/dW_a = W_b' M, d/dW_b = W_a' M (both when a == b: 2 W_a' M)
    J[:, p, a, :] += MW[:, b, :]
    J[:, p, b, :] += MW[:, a, :]
    return J.reshape(m * npair, c * n)


def solve_newton(
    M: np.ndarray,
    W0: np.ndarray | None = None,
    rng: np.random.Generator | int | None = None,
    tol: float = 1e-12,
    max_iter: int = 200,
    step: float = 1.0,
    cond_limit: float = 1e12,
    fallback: bool = True,
    target: np.ndarray | None = None,
) -> BiasLinearization:
    """One run of the minimum-norm Newton-Raphson for W (eqs. 6.19-6.24), any k.

    Parameters
    ----------
    M : array_like, shape (k, n, n)
        Symmetric force matrices (use a reduced set K'M_jK for failed coils, eq. 8.5).
    W0 : array_like, shape (n, k+1), optional
        Starting point; default: standard normal entries from ``rng``.
    tol : float
        Target for max |W'M_jW - M_hat_j| relative to 1 (M_hat entries are 1/2).
    step : float
        Step size Delta of eq. 6.24 (1 usually converges).
    cond_limit : float
        When cond(H H') exceeds this, H H' is judged singular and the search continues by
        minimizing J(W) of eq. 6.17 (Levenberg-Marquardt on the entries of W'M_jW - M_hat_j).

    Returns
    -------
    BiasLinearization
        ``converged`` False (never an exception) when the run does not reach ``tol``.
    """
    M = check_M(M)
    k, n = M.shape[0], M.shape[1]
    if target is None and n < k + 1:
        raise ConfigError(
            f"{n} currents cannot bias-linearize {k} directions: W needs "
            f"n >= k + 1 = {k + 1} (eq. 6.11)"
        )
    T = M_hat(k) if target is None else np.asarray(target, dtype=float)
    ncol = T.shape[1]
    gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    W = gen.standard_normal((n, ncol)) if W0 is None else np.asarray(W0, dtype=float)
    # scale the start so that W'MW is of order one
    sc = np.sqrt(max(np.max(np.abs(M)), 1e-300))
    if W0 is None:
        W = W / sc
    w = W.T.ravel().copy()
    it = 0
    singular = False
    F = constraints(w, M, T)
    hist: list[float] = []
    for it in range(1, max_iter + 1):
        if np.max(np.abs(F)) < tol:
            break
        J = constraint_jacobian(w, M, T)
        try:
            s = np.linalg.svd(J, compute_uv=False)
        except np.linalg.LinAlgError:
            singular = True
            break
        if not np.isfinite(s[0]):
            break
        # H H' (eq. 6.23) effectively singular: flag it; the pseudo-inverse step below
        # is still the minimum-norm step on the numerically nonsingular part
        singular = bool(s[-1] <= s[0] / np.sqrt(cond_limit))
        dw = -np.linalg.lstsq(J, F, rcond=1e-12)[0]  # min-norm step (eq. 6.23)
        # step Delta <= 1 of eq. 6.24, halved while it does not reduce |F|
        nF = np.linalg.norm(F)
        t = step
        ok = False
        for _ in range(12):
            w_try = w + t * dw
            F_try = constraints(w_try, M, T)
            if np.all(np.isfinite(F_try)) and np.linalg.norm(F_try) < nF:
                ok = True
                break
            t *= 0.5
        if not ok:
            break  # stalled
        w, F = w_try, F_try
        hist.append(np.linalg.norm(F))
        if np.max(np.abs(w)) > 1e12:
            break
        if len(hist) > 25 and hist[-1] > 0.5 * hist[-26]:
            break  # slow (linear) crawl: give up
    res = float(np.max(np.abs(F))) if np.all(np.isfinite(F)) else np.inf
    method = "newton"
    msg = "converged" if res < tol else "did not converge"
    if res >= tol and fallback:
        w, res, nfev = _minimize_J(w, M, tol, T)
        it += nfev
        method = "newton+J-minimization"
        msg = (
            ("H H' became singular; " if singular else "Newton stalled; ")
            + "finished by minimizing J(W) of eq. 6.17"
            + ("" if res < tol else " without reaching the tolerance")
        )
    Wout = w.reshape(ncol, n).T.copy()
    return BiasLinearization(Wout, res, method, it, bool(res < tol), msg)


def _minimize_J(
    w: np.ndarray, M: np.ndarray, tol: float, T: np.ndarray | None = None
) -> tuple[np.ndarray, float, int]:
    """Minimize J(W) = sum_j ||W'M_jW - M_hat_j||_F^2 (eq. 6.17; Frobenius norm)."""
    from scipy.optimize import least_squares

    sol = least_squares(
        lambda v: constraints(v, M, T),
        w,
        jac=lambda v: constraint_jacobian(v, M, T),
        method="trf",
        xtol=1e-15,
        ftol=1e-15,
        gtol=1e-15,
        max_nfev=300,
    )
    F = constraints(sol.x, M, T)
    return sol.x, float(np.max(np.abs(F))), int(sol.nfev)


def find_isotropic_space(
    M: np.ndarray,
    dim: int,
    starts: int = 20,
    rng: np.random.Generator | int | None = 0,
    tol: float = 1e-12,
) -> np.ndarray:
    """An orthonormal basis P (n x dim) of a common totally isotropic space (eq. 6.37).

    Solves P'M_jP = 0 (all j) and P'P = I by the same minimum-norm Newton iteration as W
    (section 6.4), from ``starts`` random starts. Use it with :func:`analytic_W` when no P
    is known by inspection.

    Parameters
    ----------
    M : array_like, shape (k, n, n)
        Symmetric force matrices, ``f_j = i' M_j i`` (eq. 1.13 / 3.15), as given (not
        symmetrized): N/A^2 in SI or non-dimensional in the Meeker App. A units (forces in
        a b_sat^2/mu0, currents in g_o b_sat/(mu0 N)).
        Scaled by ``max |M|`` internally, so the result does not depend on the unit.
    dim : int
        Dimension p of the space, 1 <= p < n (Theorem 6.2 needs p >= 1; a bias
        linearization needs at least k, Theorem 6.1).
    starts : int
        Random starts (standard normal entries over sqrt(n)); plain Newton, no eq. 6.17
        fallback.
    rng : int, numpy.random.Generator or None
        Seed or generator of the starts (default 0: reproducible).
    tol : float
        Convergence on ``max |P'(M_j / max|M|)P|`` and ``max |P'P - I|``, dimensionless.

    Returns
    -------
    numpy.ndarray, shape (n, dim)
        Orthonormal basis (QR of the first converged Newton solution), dimensionless.

    Raises
    ------
    ConfigError
        ``dim`` outside 1..n-1.
    InfeasibleError
        No start converged (no such space of this dimension, or the search failed).
    """
    M = check_M(M)
    k, n = M.shape[0], M.shape[1]
    dim = count(dim, "dim")
    starts = count(starts, "starts")
    if not 1 <= dim < n:
        raise ConfigError(
            f"isotropic-space dimension must be in 1..{n - 1} (got {dim})", param="dim"
        )
    sc = max(float(np.max(np.abs(M))), 1e-300)
    S = np.concatenate([M / sc, np.eye(n)[None]])
    T = np.concatenate([np.zeros((k, dim, dim)), np.eye(dim)[None]])
    gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    best = np.inf
    for _ in range(starts):
        r = solve_newton(
            S, W0=gen.standard_normal((n, dim)) / np.sqrt(n), tol=tol, fallback=False, target=T
        )
        if r.converged:
            P, _ = np.linalg.qr(r.W)
            return P
        best = min(best, r.residual)
    raise InfeasibleError(
        f"no {dim}-dimensional common totally isotropic space found from "
        f"{starts} starts (eq. 6.37); best residual {best:.3g}"
    )


def find_W(
    M: np.ndarray,
    starts: int = 20,
    rng: np.random.Generator | int | None = 0,
    tol: float = 1e-12,
    use_fallback: bool = True,
    **kw: Any,
) -> BiasLinearization:
    """Newton W (eqs. 6.19-6.24) from several random starts; the first converged one.

    Plain Newton runs from every start first; only if none converges are (up to three) runs
    finished by minimizing eq. 6.17 (``use_fallback``).

    Solves the generalized bias linearization problem of Meeker (1996) eq. 6.11,
    ``W' M_j W = M_hat_j`` (eq. 6.5), by :func:`solve_newton`.

    Parameters
    ----------
    M : array_like, shape (k, n, n), n >= k + 1
        Symmetric force matrices, ``f_j = i' M_j i`` (eq. 1.13 / 3.15), as given (not
        symmetrized): N/A^2 in SI or non-dimensional in the Meeker App. A units (forces in
        a b_sat^2/mu0, currents in g_o b_sat/(mu0 N)).
    starts : int
        Number of random starts (standard normal entries over ``sqrt(max |M|)``).
    rng : int, numpy.random.Generator or None
        Seed or generator of the starts (default 0: reproducible).
    tol : float
        Convergence on ``max |W'M_jW - M_hat_j|`` (the M_hat entries are 1/2), dimensionless.
    use_fallback : bool
        Allow the eq.-6.17 minimization after all plain Newton runs failed.
    **kw
        Passed to :func:`solve_newton` (``max_iter``, ``step``, ``cond_limit``, ``target``);
        a ``W0`` given here is the first start, the others are random.

    Returns
    -------
    BiasLinearization
        ``W`` (n, k+1): first column per ampere of bias current i_o (dimensionless in SI,
        A/A), the others A^2/N (A per N/A of control current ``f_j/i_o``) in SI, or App.-A
        units; scale free up to ``W diag(s, 1/s, ..., 1/s)``. ``message`` names the start.

    Raises
    ------
    ConfigError
        ``n < k + 1`` (from :func:`solve_newton`).
    InfeasibleError
        No start converged (with the best residual found).
    """
    M = check_M(M)
    starts = count(starts, "starts")
    gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    W0 = kw.pop("W0", None)
    best: BiasLinearization | None = None
    # plain Newton from every start first; the slower eq. 6.17 fallback only if none converge
    for fallback in (False, True) if use_fallback else (False,):
        for s in range(starts if not fallback else min(starts, 3)):
            r = solve_newton(M, W0 if s == 0 else None, rng=gen, tol=tol, fallback=fallback, **kw)
            if r.converged:
                return BiasLinearization(
                    r.W,
                    r.residual,
                    r.method,
                    r.iterations,
                    True,
                    f"{r.message} (start {s + 1} of {starts})",
                )
            if best is None or r.residual < best.residual:
                best = r
    raise InfeasibleError(
        f"no bias-linearization W found from {starts} random starts of the Newton iteration "
        f"(eqs. 6.19-6.24); best residual max|W'M_jW - M_hat_j| = "
        f"{best.residual if best else float('nan'):.3g}"
    )


Solver = Callable[..., BiasLinearization]
