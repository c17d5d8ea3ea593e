"""Fault-tolerant radial bearings: load-capacity-optimal W for every coil-failure map.

Meeker (1996) sections 8.1-8.2, 8.4-8.5 and Appendix A.1-A.2. For a radial bearing with force
matrices M_x, M_y (D's :mod:`magsus.actuators.circuit`) and stator flux map V_s
(:mod:`magsus.actuators.stator`), a failure map (which coils are still active) is bias-linearized by a
W with zero rows for the failed coils and W'M_jW = M_hat_j (eq. 8.5), chosen to maximise the
load capacity f_max = 1 / b_max^2 (eqs. 8.21-8.24, :mod:`magsus.inverse.capacity`).

Optimizer (what replaces the reduced-gradient search of findw.c, section 8.5):

* The bias-ratio freedom W diag(s, 1/s, 1/s) is absorbed into W (zeta = 1), and the min-max is
  put in epigraph form: minimise beta over (W, beta) subject to the 12 equalities of eq. 6.11
  and, for every stator section r, beta >= |a_r| and (beta -+ a_r)^2 >= c_r^2 + d_r^2
  (a = V_s W_b, c = V_s W_x, d = V_s W_y: the exact worst case over Theta of GetMaxB, in a
  smooth form). Solved by SLSQP with analytic Jacobians; a final min-norm Newton step puts
  W back on eq. 6.11 to round-off.
* Starts: (i) feasible W of the min-norm Newton-Raphson (eqs. 6.19-6.24) from random seeds, run
  for thousands of seeds at once and screened by their exact f_max; (ii) the analytic
  families of section 8.1 (Theorem 6.2 with the isotropic spaces of eqs. 8.1-8.2, failed-coil
  rows of 8.1.1, random q and random null-space components); (iii) the optimal W of every
  failure map with one more failed coil (a W that does not use a coil is feasible when that
  coil works), so that f_max can only grow when coils are repaired. The inherited starts,
  the best screened Newton and analytic starts and a random sample of further Newton
  starts are polished, in parallel through :func:`magsus.parallel.map_tasks`. The number of
  distinct local optima seen (f_max values to 1e-4) is reported with every solution.
* The catalogue enumerates every map with 0..k failed coils, reduces it by the bearing's
  dihedral symmetry (found by testing M_j and V_s, not assumed; the maps and the group are in
  :mod:`magsus.inverse.failure_maps`, re-exported here), solves each unique map once
  and maps the solution to the rest: W' = P_sigma W diag(1, T') for the coil permutation
  P_sigma and force-frame rotation/reflection T (eqs. 6.13-6.14).

Units: those of the model (non-dimensional for the Appendix A bearing: currents in
g_o b_sat/(mu0 N), forces in a b_sat^2/mu0, flux density in b_sat).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.parallel import single_threaded_blas
from magsus.results import Serializable
from magsus.actuators.stator import StatorFluxMap
from magsus.inverse.capacity import (_min_over_zeta, load_capacity, load_capacity_vs_direction,
                       optimal_bias_ratio)
from magsus.inverse.failure_maps import (SymmetryOp, UniqueMap, canonical_map, enumerate_failure_maps,
                           map_string, parse_active, parse_failed, symmetry_group,
                           unique_failure_maps)

__all__ = [
    "FaultModel", "SymmetryOp", "symmetry_group",
    "map_string", "parse_active", "parse_failed", "enumerate_failure_maps", "canonical_map",
    "UniqueMap", "unique_failure_maps", "SearchOptions", "FaultSolution", "optimize_W",
    "map_solution", "force_error", "FaultCatalogue", "solve_catalogue",
    "PositionCorrection", "position_correction", "load_capacity_polar",
    "minimize_ring_current", "unique_orbit_ops",
]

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


# ======================================================================== optimizer
@dataclass(frozen=True)
class SearchOptions(Serializable):
    """Effort of :func:`optimize_W`.

    Attributes
    ----------
    newton_starts : int
        Random seeds run through the (batched) min-norm Newton iteration and screened.
    analytic_starts : int
        Members of the analytic families (section 8.1) screened (0: none).
    polish : int
        Newton starts polished by the epigraph SLSQP (a quarter the best screened ones,
        the rest a random sample of the feasible pool).
    polish_analytic : int
        Best screened analytic starts polished.
    use_inherited : bool
        Polish the solutions of maps with one more failed coil (catalogue only).
    max_inherited : int
        At most this many inherited starts (best f_max first).
    screen : bool
        False: polish the first ``polish`` feasible random starts only (no screening, no
        analytic starts: the plain multi-start of the benchmark).
    ring_free : bool
        Add 1'W = 0 (no flux in the decoupling ring of App. B.2; the case-2 W of App. B).
    seed : int
    maxiter : int
        SLSQP iteration limit per start.
    """

    newton_starts: int = 150
    analytic_starts: int = 30
    polish: int = 100
    polish_analytic: int = 20
    use_inherited: bool = True
    max_inherited: int = 4
    screen: bool = True
    ring_free: bool = False
    seed: int = 0
    maxiter: int = 80

    def __post_init__(self) -> None:
        for name in ("newton_starts", "analytic_starts", "polish", "polish_analytic",
                     "max_inherited"):
            v = getattr(self, name)
            if int(v) != v or v < 0:
                raise ConfigError(f"SearchOptions.{name} must be a non-negative integer; "
                                  f"got {v!r}")
        if self.maxiter < 1:
            raise ConfigError("SearchOptions.maxiter must be at least 1")
        if self.newton_starts == 0 and self.analytic_starts == 0:
            raise ConfigError("SearchOptions needs Newton or analytic starts")


@dataclass(frozen=True)
class FaultSolution(Serializable):
    """Best bias linearization found for one failure map.

    Attributes
    ----------
    active : str
        Failure map ("1" = active coil).
    f_max : float
        Load capacity (eq. 8.23), non-dimensional for the App. A bearing.
    W : ndarray (n, 3)
        Full-size W (zero rows for failed coils) normalized as findw.c prints it
        (:func:`magsus.inverse.capacity.normalize_bias`: i_o = 1 optimal at f = f_max).
    residual : float
        max |W'M_jW - M_hat_j| (eq. 6.11).
    zeta : float
        Optimal bias ratio of ``W`` for a unit force (1/sqrt(f_max) by the normalization).
    local_optima : tuple of float
        Distinct f_max values (rounded to 1e-4) of all polished starts, best first.
    polished : int
        Number of polished starts.
    best_origin : str
        "newton" (random sample), "newton-screened", "analytic" or "inherited": where
        the best start came from.
    seconds : float
        Wall time of the search.
    critical_sections : tuple of str
        Stator sections at b_max.
    """

    active: str
    f_max: float
    W: np.ndarray
    residual: float
    zeta: float
    local_optima: tuple[float, ...] = ()
    polished: int = 0
    best_origin: str = ""
    seconds: float = 0.0
    critical_sections: tuple[str, ...] = ()

    _json_extra = ("n_local_optima",)

    @property
    def n_local_optima(self) -> int:
        return len(self.local_optima)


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
    MW = np.einsum("jab,sbc->sjca", Ms, W)                   # (S, 2, 3, m): (M_j W_c)'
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
        J[:, c, c * m:(c + 1) * m] = C
    return J.reshape(3 * g, 3 * m)


def _F_all(W: np.ndarray, Ms: np.ndarray, C: np.ndarray) -> np.ndarray:
    F = _F_batch(W, Ms)
    if C.shape[0]:
        F = np.concatenate([F, np.einsum("ga,sak->sgk", C, W).reshape(W.shape[0], -1)],
                           axis=1)
    return F


def _J_all(W: np.ndarray, Ms: np.ndarray, C: np.ndarray) -> np.ndarray:
    J = _J_batch(W, Ms)
    if C.shape[0]:
        L = _lin_rows(C, W.shape[1])
        J = np.concatenate([J, np.broadcast_to(L, (W.shape[0],) + L.shape)], axis=1)
    return J


def _newton_batch(W: np.ndarray, Ms: np.ndarray, iters: int = 30, tol: float = 1e-12,
                  C: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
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
            try:   # min-norm step J'(JJ')^-1 F (eq. 6.23)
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


def _analytic_family(model: FaultModel, active: Sequence[bool], count: int,
                     rng: np.random.Generator) -> np.ndarray:
    """Members of the analytic families of section 8.1 for this map, shape (S, m, 3).

    D's Theorem 6.2 decomposition (:func:`magsus.inverse.bias.isotropic_decomposition`) for
    the isotropic spaces of eqs. 8.1-8.2 (:func:`~magsus.inverse.bias.opposed_pole_P`), the
    failed-coil rows of section 8.1.1, random q, plus random components in the null space of
    G[q] (every solution of the linear system (6.29) linearizes the bearing).
    """
    if count <= 0 or model.n % 2:
        return np.zeros((0, int(np.sum(active)), 3))
    from magsus.inverse.bias import isotropic_decomposition, opposed_pole_P

    failed = [j for j, a in enumerate(active) if not a]
    act = np.asarray(active, dtype=bool)
    decs = []
    for scheme in ("opposed", "pairs"):
        try:
            P = opposed_pole_P(model.n, scheme)
            decs.append(isotropic_decomposition(model.M, P))
        except (ConfigError, InfeasibleError):
            continue
    out = []
    if not decs:
        return np.zeros((0, int(act.sum()), 3))
    for t in range(4 * count):
        if len(out) >= count:
            break
        dec = decs[t % len(decs)]
        r = dec.B.shape[0]
        q = rng.standard_normal(r)
        G = dec.G_of_q(q, failed)
        rows = G.shape[0]
        if rows > model.n:
            continue
        u, s, vt = np.linalg.svd(G)
        if s[-1] <= 1e-8 * s[0]:
            continue
        rhs = np.zeros((rows, 3))
        rhs[:r, 0] = q
        rhs[r:r + 2, 1:] = np.eye(2)
        W = np.linalg.pinv(G) @ rhs
        N = vt[rows:].T
        if N.shape[1]:
            W = W + N @ (rng.standard_normal((N.shape[1], 3)) * rng.uniform(0, 1.5))
        out.append(W[act])
    if not out:
        return np.zeros((0, int(act.sum()), 3))
    return np.array(out)


# --------------------------------------------------------------------- polishing
def _polish_one(Ms: np.ndarray, Vk: np.ndarray, C: np.ndarray, W0: np.ndarray,
                maxiter: int) -> tuple[np.ndarray, float]:
    """Epigraph SLSQP from one feasible start; returns (W, b_max exact) or (W0, inf)."""
    from scipy.optimize import minimize

    m = W0.shape[0]
    R = Vk.shape[0]
    nv = 3 * m + 1

    def unpack(x):
        return x[:3 * m].reshape(3, m).T, x[-1]

    def eq(x):
        W, _ = unpack(x)
        return _F_all(W[None], Ms, C)[0]

    def eq_jac(x):
        W, _ = unpack(x)
        J = _J_all(W[None], Ms, C)[0]
        return np.hstack([J, np.zeros((J.shape[0], 1))])

    def ineq(x):
        W, beta = unpack(x)
        a, c, d = Vk @ W[:, 0], Vk @ W[:, 1], Vk @ W[:, 2]
        e = c * c + d * d
        return np.concatenate([beta - a, beta + a, (beta - a) ** 2 - e, (beta + a) ** 2 - e])

    def ineq_jac(x):
        W, beta = unpack(x)
        a, c, d = Vk @ W[:, 0], Vk @ W[:, 1], Vk @ W[:, 2]
        J = np.zeros((4 * R, nv))
        J[:R, :m] = -Vk
        J[R:2 * R, :m] = Vk
        J[:2 * R, -1] = 1.0
        for blk, sgn in ((slice(2 * R, 3 * R), -1.0), (slice(3 * R, 4 * R), 1.0)):
            base = beta + sgn * a
            J[blk, :m] = 2 * sgn * base[:, None] * Vk
            J[blk, m:2 * m] = -2 * c[:, None] * Vk
            J[blk, 2 * m:3 * m] = -2 * d[:, None] * Vk
            J[blk, -1] = 2 * base
        return J

    grad = np.zeros(nv)
    grad[-1] = 1.0
    Ws, b0 = _scale_to_unit_zeta(W0[None], Vk)
    x0 = np.concatenate([Ws[0].T.ravel(), [float(b0[0]) * (1 + 1e-9)]])
    try:
        with np.errstate(all="ignore"):
            r = minimize(lambda x: x[-1], x0, jac=lambda x: grad, method="SLSQP",
                         constraints=[{"type": "eq", "fun": eq, "jac": eq_jac},
                                      {"type": "ineq", "fun": ineq, "jac": ineq_jac}],
                         options={"maxiter": maxiter, "ftol": 1e-12})
        x = r.x
    except (ValueError, np.linalg.LinAlgError):  # pragma: no cover
        x = x0
    W, _ = unpack(x)
    W, ok = _newton_batch(W[None], Ms, iters=20, tol=1e-13, C=C)
    if not ok[0]:
        # SLSQP left the manifold: fall back to the (feasible) start
        W, ok = _newton_batch(Ws, Ms, iters=20, tol=1e-13, C=C)
        if not ok[0]:
            return W0, np.inf
    _, b = _bmax_batch(W, Vk)
    return W[0], float(b[0])


def _polish_chunk(payload: tuple) -> list[tuple[np.ndarray, float]]:
    """Worker entry point (module level, picklable): polish a list of starts."""
    Ms, Vk, C, starts, maxiter = payload
    with single_threaded_blas():
        return [_polish_one(Ms, Vk, C, W0, maxiter) for W0 in starts]


def _screen(W: np.ndarray, Vk: np.ndarray, count: int) -> np.ndarray:
    """Indices of the ``count`` starts of lowest b_max."""
    if W.shape[0] == 0 or count <= 0:
        return np.zeros(0, dtype=int)
    _, b = _bmax_batch(W, Vk)
    b = np.where(np.isfinite(b), b, np.inf)
    order = np.argsort(b)
    return order[:count][np.isfinite(b[order[:count]])]


def _start_pool(model: FaultModel, active: Sequence[bool], opts: SearchOptions,
                inherited: Sequence[np.ndarray] = ()) -> tuple[list[np.ndarray], list[str], Any]:
    """Feasible starts (reduced W, m x 3) for one map, most promising first.

    Order: inherited solutions (maps with one more failed coil), the best screened Newton
    starts (ascending b_max), the best screened analytic-family starts, then a random
    sample of the remaining Newton starts (the f_max of a start predicts its basin only
    weakly, so most of the polishing goes to a random sample). With ``screen=False`` only
    random Newton starts, in random order (the plain multi-start).
    """
    Ms, Vk, C, K = _reduced(model, active, opts.ring_free)
    m = K.shape[1]
    rng = np.random.default_rng(opts.seed)
    starts: list[np.ndarray] = []
    origin: list[str] = []
    if opts.use_inherited:
        for Wf in inherited:
            Wr = _project(np.asarray(Wf, dtype=float)[np.asarray(active, dtype=bool)], C)
            Wr, ok = _newton_batch(Wr[None], Ms, iters=30, tol=1e-12, C=C)
            if ok[0]:
                starts.append(Wr[0])
                origin.append("inherited")
    rest: list[np.ndarray] = []
    if opts.newton_starts > 0:
        W0 = rng.uniform(-1, 1, (opts.newton_starts, m, 3))
        Wn, ok = _newton_batch(_project(W0, C), Ms, C=C)
        Wn = Wn[ok]
        if opts.screen:
            best = _screen(Wn, Vk, max(1, opts.polish // 4))
            others = np.setdiff1d(np.arange(Wn.shape[0]), best)
            pick = rng.permutation(others)[:max(0, opts.polish - best.size)]
            starts += [Wn[i] for i in best]
            origin += ["newton-screened"] * len(best)
            rest = [Wn[i] for i in pick]
        else:
            rest = [Wn[i] for i in range(min(opts.polish, Wn.shape[0]))]
    if opts.screen and opts.analytic_starts > 0 and opts.polish_analytic > 0:
        Wa = _analytic_family(model, active, opts.analytic_starts, rng)
        if Wa.shape[0]:
            Wa, ok = _newton_batch(_project(Wa, C), Ms, iters=30 if C.shape[0] else 5,
                                   tol=1e-12, C=C)
            Wa = Wa[ok]
            sel = _screen(Wa, Vk, opts.polish_analytic)
            starts += [Wa[i] for i in sel]
            origin += ["analytic"] * len(sel)
    starts += rest
    origin += ["newton"] * len(rest)
    return starts, origin, (Ms, Vk, C, K)


def _finish(model: FaultModel, active: Sequence[bool], K: np.ndarray,
            results: list[tuple[np.ndarray, float]], origin: list[str],
            seconds: float) -> FaultSolution:
    finite = [(W, b, o) for (W, b), o in zip(results, origin) if np.isfinite(b)]
    s = map_string(active)
    if not finite:
        raise InfeasibleError(f"failure map {s}: no start of the search reached a "
                              "bias linearization (eq. 6.11)")
    W, b, o = min(finite, key=lambda t: t[1])
    Wfull = K @ W
    lc = load_capacity(model.stator, Wfull)
    from magsus.inverse.bias import bias_residual

    res = bias_residual(lc.W_normalized, model.M)
    fvals = sorted({round(1.0 / bb ** 2, 4) for _, bb, _ in finite}, reverse=True)
    labels = tuple(model.stator.labels[r] for r in lc.critical_sections)
    zeta_n, _ = optimal_bias_ratio(model.stator, lc.W_normalized)
    return FaultSolution(s, lc.f_max, lc.W_normalized, res, float(zeta_n), tuple(fvals),
                         len(results), o, seconds, labels)


def _linearizable_reason(model: FaultModel, active: Sequence[bool]) -> str | None:
    """Why a map cannot be bias-linearized, or None.

    Counting (3 m unknowns for 12 conditions), then D's realizability verdicts for K'M_jK
    (Theorems 5.1, 5.2 and the necessary condition of Theorem 6.1).
    """
    m = int(np.sum(active))
    if m < 3:
        return (f"only {m} active coil(s): a W for 2 force directions needs at least "
                "k + 1 = 3 currents (eq. 6.11)")
    Ms, _, C, _ = _reduced(model, active)
    eff = m - C.shape[0]
    if 3 * eff < 12:
        return (f"{eff} effective currents give 3 x {eff} = {3 * eff} unknowns for the 12 "
                "conditions of eq. 6.11")
    from magsus.inverse.realizability import assess

    rep = assess(Ms)
    for v in rep.verdicts:
        if v.holds is False:
            return f"{v.condition} fails: {v.reason}"
    return None


def optimize_W(model: FaultModel, active: Sequence[bool] | str, options: SearchOptions | None
               = None, *, inherited: Sequence[np.ndarray] = (), workers: int | None = 1,
               executor: Executor | None = None) -> FaultSolution:
    """Load-capacity-optimal W for one failure map (eqs. 8.5, 8.24).

    Parameters
    ----------
    model : FaultModel
    active : sequence of bool or str
        Active coils ("01111111" or flags).
    options : SearchOptions
    inherited : sequence of (n, 3) arrays
        Extra feasible starts (full-size W that use only active coils).
    workers, executor
        Parallel polishing through :func:`magsus.parallel.map_tasks`.

    Raises
    ------
    InfeasibleError
        The map cannot be bias-linearized (with the failing condition).
    """
    with single_threaded_blas():
        return _optimize_W(model, active, options, inherited, workers, executor)


def _optimize_W(model, active, options, inherited, workers, executor) -> FaultSolution:
    from magsus.parallel import map_tasks

    opts = options or SearchOptions()
    act = parse_active(active, model.n) if isinstance(active, str) else tuple(map(bool, active))
    if len(act) != model.n:
        raise ConfigError(f"failure map must have {model.n} entries")
    reason = _linearizable_reason(model, act)
    if reason:
        raise InfeasibleError(f"failure map {map_string(act)} cannot be linearized: {reason}")
    t0 = time.perf_counter()
    starts, origin, (Ms, Vk, C, K) = _start_pool(model, act, opts, inherited)
    if not starts:
        raise InfeasibleError(
            f"failure map {map_string(act)} cannot be linearized: the min-norm Newton "
            f"iteration (eqs. 6.19-6.24) converged from none of {opts.newton_starts} random "
            "starts and no analytic family of section 8.1 applies (rank of G[q] too small)")
    nchunk = max(1, min(len(starts), 2 * (workers or 1)))
    chunks = [starts[i::nchunk] for i in range(nchunk)]
    orig_chunks = [origin[i::nchunk] for i in range(nchunk)]
    out = map_tasks(_polish_chunk, [(Ms, Vk, C, c, opts.maxiter) for c in chunks],
                    workers=workers, executor=executor)
    results = [r for rs in out for r in rs]
    origin = [o for oc in orig_chunks for o in oc]
    return _finish(model, act, K, results, origin, time.perf_counter() - t0)


# ------------------------------------------------------------------- symmetry map
def map_solution(sol: FaultSolution, op: SymmetryOp) -> np.ndarray:
    """W of the image map op(active) from the solution of ``active`` (eqs. 6.13-6.14)."""
    return op.apply_W(sol.W)


def force_error(model: FaultModel, W: np.ndarray, n_dir: int = 16,
                magnitude: float | None = None) -> float:
    """Max relative error of the forces the current law i = W[i_o; f/i_o] produces.

    Forces of the given magnitude (default 1) in ``n_dir`` directions with i_o = 1 (eq. 6.12);
    the force of the currents is i'M_ji (eq. 3.15).
    """
    th = 2 * np.pi * np.arange(n_dir) / n_dir
    mag = 1.0 if magnitude is None else magnitude
    f = mag * np.column_stack([np.cos(th), np.sin(th)])
    i = W[:, 0][None] + f @ W[:, 1:].T
    got = np.einsum("sa,jab,sb->sj", i, model.M, i)
    return float(np.max(np.abs(got - f)) / mag)


# ======================================================================= catalogue
@dataclass(frozen=True)
class FaultCatalogue(Serializable):
    """Every failure map with 0..max_failed failed coils, solved via symmetry.

    Attributes
    ----------
    unique : tuple of FaultSolution
        One solution per unique map (App. A.1 order).
    maps : tuple of dict
        Every map: active, representative, symmetry op, f_max, residual, force error,
        ``linearizable`` and ``reason`` for maps that cannot be linearized.
    infeasible : tuple of dict
        Unique maps that cannot be linearized, with the failing condition.
    reference_f_max : float or None
        f_max of the all-coils-active map (denominator of the relative load capacity); None
        when that map was not solved (then no relative load capacity exists).
    seconds : float
    """

    unique: tuple[FaultSolution, ...]
    maps: tuple[dict, ...]
    infeasible: tuple[dict, ...]
    reference_f_max: float | None
    seconds: float
    options: SearchOptions

    def relative(self, sol: FaultSolution) -> float:
        """Relative load capacity in percent of the all-active case (App. A.1).

        Raises
        ------
        InfeasibleError
            The all-coils-active map was not solved: there is no reference.
        """
        if self.reference_f_max is None:
            raise InfeasibleError("the all-coils-active map was not bias-linearized: no "
                                  "reference load capacity, so no relative load capacity")
        return 100.0 * sol.f_max / self.reference_f_max

    def solution(self, active: str) -> FaultSolution:
        for s in self.unique:
            if s.active == active:
                return s
        raise KeyError(active)

    def to_dict(self) -> dict[str, Any]:
        """The fields as JSON values; each unique solution with its relative load capacity
        (which needs the catalogue's reference, so it is not a field of the solution)."""
        out = super().to_dict()
        ok = self.reference_f_max is not None
        out["unique"] = [dict(s.to_dict(), relative_load_capacity=self.relative(s) if ok
                              else None) for s in self.unique]
        return out


def solve_catalogue(model: FaultModel, max_failed: int = 3,
                    options: SearchOptions | None = None, *, workers: int | None = None,
                    executor: Executor | None = None,
                    progress: Callable[[int, int], None] | None = None,
                    cases: Sequence[str] | None = None) -> FaultCatalogue:
    """Solve every unique failure map once (most failures first) and map to all maps.

    Maps with more failures are solved first so that their W seed the maps they are
    contained in (``SearchOptions.use_inherited``). ``progress(done, total)`` counts unique
    maps. ``cases`` restricts the search to some unique maps (strings).
    """
    with single_threaded_blas():
        return _solve_catalogue(model, max_failed, options, workers, executor, progress, cases)


def _solve_catalogue(model, max_failed, options, workers, executor, progress, cases
                     ) -> FaultCatalogue:
    from magsus.parallel import default_workers, map_tasks

    opts = options or SearchOptions()
    t0 = time.perf_counter()
    group = model.symmetry or symmetry_group(model.M, model.stator.Vs, model.angles_deg)
    uniq = unique_failure_maps(model.n, max_failed, group)
    if cases is not None:
        want = set(cases)
        uniq = [u for u in uniq if u.string in want]
    if workers is not None and (isinstance(workers, bool) or int(workers) != workers
                                or workers < 1):
        raise ConfigError(f"workers must be a positive integer, got {workers!r}")
    nw = int(workers or default_workers())
    # no pool of our own: map_tasks starts one per level with at most as many processes as
    # that level has tasks (never more workers than tasks), or uses the caller's executor
    ex = executor
    solved: dict[tuple[bool, ...], FaultSolution] = {}
    infeasible: list[dict] = []
    done = 0
    levels = sorted({u.n_failed for u in uniq}, reverse=True)
    for lev in levels:
        batch = [u for u in uniq if u.n_failed == lev]
        jobs = []
        for u in batch:
            reason = _linearizable_reason(model, u.active)
            if reason:
                infeasible.append({"active": u.string, "reason": reason})
                continue
            inh = []
            if opts.use_inherited:
                # one image of every solved map with exactly one more failed coil whose
                # active coils are active here, best f_max first
                cand = []
                for rep, sol in solved.items():
                    if sum(not a for a in rep) != u.n_failed + 1:
                        continue
                    for img, op in unique_orbit_ops(rep, group):
                        if all(a or not b for a, b in zip(u.active, img)):
                            cand.append((sol.f_max, op.apply_W(sol.W)))
                            break
                cand.sort(key=lambda t: -t[0])
                inh = [W for _, W in cand[:opts.max_inherited]]
            t1 = time.perf_counter()
            st, org, (Ms, Vk, C, K) = _start_pool(model, u.active, opts, inh)
            if not st:
                infeasible.append({
                    "active": u.string,
                    "reason": "the min-norm Newton iteration (eqs. 6.19-6.24) converged "
                              f"from none of {opts.newton_starts} random starts and no "
                              "analytic family of section 8.1 applies"})
                continue
            jobs.append((u, st, org, Ms, Vk, C, K, time.perf_counter() - t1))
        tasks, owners = [], []
        for jn, (u, st, org, Ms, Vk, C, K, _) in enumerate(jobs):
            nchunk = max(1, min(len(st), nw))
            for c in range(nchunk):
                tasks.append((Ms, Vk, C, st[c::nchunk], opts.maxiter))
                owners.append((jn, c, nchunk))
        t1 = time.perf_counter()
        outs = map_tasks(_polish_chunk, tasks, workers=nw, executor=ex) if tasks else []
        share = (time.perf_counter() - t1) / max(1, len(jobs))
        for jn, (u, st, org, Ms, Vk, C, K, tscreen) in enumerate(jobs):
            res, orig = [], []
            for (j2, c, nchunk), out in zip(owners, outs):
                if j2 == jn:
                    res += out
                    orig += org[c::nchunk]
            try:
                sol = _finish(model, u.active, K, res, orig, tscreen + share)
            except InfeasibleError as exc:
                infeasible.append({"active": u.string, "reason": str(exc)})
                continue
            solved[u.active] = sol
        done += len(batch)
        if progress:
            progress(done, len(uniq))
    unique = tuple(solved[u.active] for u in uniq if u.active in solved)
    ref_key = tuple([True] * model.n)
    # the reference is the intact bearing's own f_max, never a stand-in: None when the
    # all-coils-on map was not solved (not linearizable, or left out by ``cases``)
    ref = float(solved[ref_key].f_max) if ref_key in solved else None
    bad = {d["active"]: d["reason"] for d in infeasible}
    maps = []
    for u in uniq:
        sol = solved.get(u.active)
        for img, op in u.orbit:
            if sol is None:
                maps.append({"active": map_string(img), "representative": u.string,
                             "symmetry": op.label, "linearizable": False,
                             "reason": bad.get(u.string, "")})
                continue
            W = op.apply_W(sol.W)
            from magsus.inverse.bias import bias_residual

            maps.append({"active": map_string(img), "representative": u.string,
                         "symmetry": op.label, "linearizable": True,
                         "f_max": float(load_capacity(model.stator, W).f_max),
                         "residual": bias_residual(W, model.M),
                         "force_error": force_error(model, W),
                         "failed_rows_zero": bool(np.all(W[~np.asarray(img)] == 0.0)),
                         "W": W.tolist()})
    return FaultCatalogue(unique, tuple(maps), tuple(infeasible), ref,
                          time.perf_counter() - t0, opts)


def unique_orbit_ops(rep: tuple[bool, ...], group: Sequence[SymmetryOp]
                     ) -> list[tuple[tuple[bool, ...], SymmetryOp]]:
    """Distinct images of a map under the group, with one op each."""
    seen: dict[tuple[bool, ...], SymmetryOp] = {}
    for op in group:
        img = op.apply_map(rep)
        seen.setdefault(img, op)
    return list(seen.items())


def load_capacity_polar(model: FaultModel, sol: FaultSolution, n_theta: int = 361
                        ) -> tuple[np.ndarray, np.ndarray]:
    """Load capacity versus force direction (eq. 8.21 at the optimal bias): App. A.1 plots."""
    th = np.linspace(0, 2 * np.pi, n_theta)
    return th, load_capacity_vs_direction(model.stator, sol.W, th)


# ============================================================ W versus rotor position
@dataclass(frozen=True)
class PositionCorrection(Serializable):
    """dW/dx, dW/dy at the centred rotor (Meeker 1996 section 8.6, eqs. 8.28-8.30).

    Attributes
    ----------
    W : ndarray (n, 3)
    dW : ndarray (2, n, 3)
        dW[q] = dW/dx_q (per unit displacement; per g_o in the non-dimensional bearing).
    residual : float
        max |linear conditions (8.28)-(8.29)| left by the min-norm solution.
    """

    W: np.ndarray
    dW: np.ndarray
    residual: float

    _json_exclude = ("dW",)
    _json_extra = ("dW_dx", "dW_dy")

    @property
    def dW_dx(self) -> np.ndarray:
        """dW/dx = ``dW[0]``."""
        return self.dW[0]

    @property
    def dW_dy(self) -> np.ndarray:
        """dW/dy = ``dW[1]``."""
        return self.dW[1]

    def current(self, f: np.ndarray, x: np.ndarray, i_o: float = 1.0) -> np.ndarray:
        """i = (W + x dW/dx + y dW/dy)[i_o; f/i_o] (eq. 8.30), vectorized.

        Parameters
        ----------
        f : array (..., 2)
            Forces.
        x : array (..., 2)
            Rotor displacements (x, y), broadcast against ``f``.
        """
        if i_o == 0 or not np.isfinite(i_o):
            raise ConfigError("the bias current i_o must be finite and nonzero (eq. 6.12)")
        f = np.asarray(f, dtype=float)
        x = np.asarray(x, dtype=float)
        Wx = self.W + np.einsum("...q,qak->...ak", x, self.dW)
        u = np.concatenate([np.full(np.broadcast_shapes(f.shape, x.shape)[:-1] + (1,), i_o),
                            np.broadcast_to(f, np.broadcast_shapes(f.shape, x.shape)) / i_o],
                           axis=-1)
        return np.einsum("...ak,...k->...a", Wx, u)


def position_correction(model: FaultModel, W: np.ndarray, active: Sequence[bool] | None = None
                        ) -> PositionCorrection:
    """Min-norm dW/dx_q keeping W'M_j[x]W = M_hat_j to first order (eqs. 8.28-8.29).

    dW'M_jW + W'M_j dW + W'(dM_j/dx_q)W = 0 for j = x, y is 12 linear conditions on the
    entries of dW/dx_q (the rows of failed coils stay zero); the Moore-Penrose pseudo-inverse
    gives the smallest change (section 8.6). Uses D's dM_j/dx_q (eqs. 3.36-3.39).
    """
    if model.dM is None:
        raise ConfigError("the model has no position derivatives dM/dx")
    W = np.asarray(W, dtype=float)
    if W.shape != (model.n, 3):
        raise ConfigError(f"W must have shape ({model.n}, 3)")
    act = (np.any(W != 0, axis=1) if active is None else np.asarray(active, dtype=bool))
    K = np.eye(model.n)[:, act]
    Ms = np.einsum("am,jab,bp->jmp", K, model.M, K)
    Wr = W[act]
    J = _J_batch(Wr[None], Ms)[0]                         # dF/dw (12 x 3m)
    Jp = np.linalg.pinv(J)
    out = []
    res = 0.0
    for q in range(2):
        dMq = np.einsum("am,jab,bp->jmp", K, model.dM[q], K)
        rhs = np.einsum("ai,jab,bk->jik", Wr, dMq, Wr)[:, _PAIRS[:, 0], _PAIRS[:, 1]].ravel()
        dw = -Jp @ rhs
        res = max(res, float(np.max(np.abs(J @ dw + rhs))))
        out.append(K @ dw.reshape(3, -1).T)
    return PositionCorrection(W, np.array(out), res)


# ============================================================ ring-current choice
def minimize_ring_current(model: FaultModel, sol: FaultSolution, slack: float = 1e-6,
                          maxiter: int = 200) -> FaultSolution:
    """Among the W with (nearly) the optimal load capacity, one with the least ring current.

    Many W share the optimal f_max; the decoupling-ring current (App. B.2, eq. B.18) differs
    between them. With the peak flux held at b_max (1 + slack) (the epigraph constraints of
    the optimizer with beta fixed) and eq. 6.11, SLSQP minimises t1 + t2 with
    t1 >= |1'W_b|, t2 >= |(1'W_x, 1'W_y)| (the ring current at the saturation load for
    zeta = 1). Returns a new FaultSolution (its f_max is at least f_max / (1 + slack)^2).

    Meeker (1996) eq. 6.11 (bias linearization), eqs. 8.21-8.24 (load capacity) and App. B.2
    eq. B.18 (ring current). The SLSQP result is put back on eq. 6.11 by min-norm Newton and
    re-verified with :func:`magsus.inverse.capacity.load_capacity` and
    :func:`magsus.inverse.ring.ring_current`. ``sol`` itself is returned unchanged (no flag
    says so) when that Newton step fails, when f_max fell below ``f_max / (1 + slack)^2``,
    or when the worst-case ring current did not decrease.

    Units: those of the model (non-dimensional for the Meeker App. A bearing: currents in
    g_o b_sat/(mu0 N), flux density in b_sat, forces in a b_sat^2/mu0).

    Parameters
    ----------
    model : FaultModel
        Bearing (force matrices ``M`` (2, n, n) and stator flux map V_s of eq. 8.16).
    sol : FaultSolution
        Optimal solution of one failure map (e.g. from :func:`optimize_W`); its ``W`` (n, 3)
        and ``active`` map are the start.
    slack : float
        Relative increase of the peak flux allowed above the optimum, dimensionless: the peak
        flux is held at ``b_max (1 + slack)``, so f_max may drop by ``(1 + slack)^-2``.
    maxiter : int
        SLSQP iteration limit.

    Returns
    -------
    FaultSolution
        New W (normalized as findw.c prints it), its f_max, eq.-6.11 residual, optimal bias
        ratio and critical sections; ``best_origin`` gets the suffix "+ring"; ``seconds`` and
        ``local_optima`` are copied from ``sol``. Or ``sol`` itself (above).
    """
    from scipy.optimize import minimize

    from magsus.inverse.bias import bias_residual
    from magsus.inverse.ring import ring_current

    act = parse_active(sol.active, model.n)
    Ms, Vk, C, K = _reduced(model, act)
    W0, b0 = _scale_to_unit_zeta(sol.W[np.asarray(act)][None], Vk)
    W0 = W0[0]
    beta = float(b0[0]) * (1 + slack)
    m = W0.shape[0]
    R = Vk.shape[0]
    one = np.ones(m)

    def unpack(x):
        return x[:3 * m].reshape(3, m).T, x[3 * m], x[3 * m + 1]

    def eq(x):
        W, _, _ = unpack(x)
        return _F_all(W[None], Ms, C)[0]

    def eq_jac(x):
        W, _, _ = unpack(x)
        J = _J_all(W[None], Ms, C)[0]
        return np.hstack([J, np.zeros((J.shape[0], 2))])

    def ineq(x):
        W, t1, t2 = unpack(x)
        a, c, d = Vk @ W[:, 0], Vk @ W[:, 1], Vk @ W[:, 2]
        e = c * c + d * d
        s = one @ W
        return np.concatenate([beta - a, beta + a, (beta - a) ** 2 - e, (beta + a) ** 2 - e,
                               [t1 - s[0], t1 + s[0], t2 * t2 - s[1] ** 2 - s[2] ** 2, t2]])

    def ineq_jac(x):
        W, t1, t2 = unpack(x)
        a, c, d = Vk @ W[:, 0], Vk @ W[:, 1], Vk @ W[:, 2]
        s = one @ W
        nv = 3 * m + 2
        J = np.zeros((4 * R + 4, nv))
        J[:R, :m] = -Vk
        J[R:2 * R, :m] = Vk
        for blk, sgn in ((slice(2 * R, 3 * R), -1.0), (slice(3 * R, 4 * R), 1.0)):
            base = beta + sgn * a
            J[blk, :m] = 2 * sgn * base[:, None] * Vk
            J[blk, m:2 * m] = -2 * c[:, None] * Vk
            J[blk, 2 * m:3 * m] = -2 * d[:, None] * Vk
        r = 4 * R
        J[r, :m], J[r, 3 * m] = -one, 1.0
        J[r + 1, :m], J[r + 1, 3 * m] = one, 1.0
        J[r + 2, m:2 * m], J[r + 2, 2 * m:3 * m] = -2 * s[1] * one, -2 * s[2] * one
        J[r + 2, 3 * m + 1] = 2 * t2
        J[r + 3, 3 * m + 1] = 1.0
        return J

    s0 = one @ W0
    x0 = np.concatenate([W0.T.ravel(), [abs(s0[0]), np.hypot(s0[1], s0[2])]])
    grad = np.zeros(3 * m + 2)
    grad[3 * m:] = 1.0
    with single_threaded_blas(), np.errstate(all="ignore"):
        r = minimize(lambda x: x[3 * m] + x[3 * m + 1], x0, jac=lambda x: grad,
                     method="SLSQP", options={"maxiter": maxiter, "ftol": 1e-12},
                     constraints=[{"type": "eq", "fun": eq, "jac": eq_jac},
                                  {"type": "ineq", "fun": ineq, "jac": ineq_jac}])
    W, _, _ = unpack(r.x)
    Wn, ok = _newton_batch(W[None], Ms, iters=20, tol=1e-13, C=C)
    if not ok[0]:
        return sol
    Wfull = K @ Wn[0]
    lc = load_capacity(model.stator, Wfull)
    if lc.f_max < sol.f_max / (1 + slack) ** 2 * (1 - 1e-9) or \
            ring_current(model.stator, lc.W_normalized) > ring_current(model.stator, sol.W):
        return sol
    zeta_n, _ = optimal_bias_ratio(model.stator, lc.W_normalized)
    return FaultSolution(sol.active, lc.f_max, lc.W_normalized,
                         bias_residual(lc.W_normalized, model.M), float(zeta_n),
                         sol.local_optima, sol.polished, sol.best_origin + "+ring",
                         sol.seconds,
                         tuple(model.stator.labels[i] for i in lc.critical_sections))
