"""Fault-tolerant radial bearings: the load-capacity-optimal W of one coil-failure map.

Meeker (1996) sections 8.1-8.2, 8.5 and Appendix A.2. For a radial bearing with force
matrices M_x, M_y (D's :mod:`magsus.actuators.circuit`) and stator flux map V_s
(:mod:`magsus.actuators.stator`), a failure map (which coils are still active) is
bias-linearized by a W with zero rows for the failed coils and W'M_jW = M_hat_j (eq. 8.5),
chosen to maximise the load capacity f_max = 1 / b_max^2 (eqs. 8.21-8.24,
:mod:`magsus.inverse.capacity`). The equations of one map (the reduced problem, eq. 6.11 and
its min-norm Newton iteration) are in :mod:`magsus.inverse.fault_equations`.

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

The catalogue of every map with 0..k failed coils, solved once per symmetry orbit, is in
:mod:`magsus.inverse.fault_catalogue`; W versus rotor position (section 8.6) and the choice of
the least ring current (App. B.2) in :mod:`magsus.inverse.fault_position`. The failure maps and
the symmetry group (:mod:`magsus.inverse.failure_maps`) are re-exported here, and so are, for
the importers that still name this module, the public names of the catalogue and position
modules (served on first use by the module ``__getattr__``, because those modules import this
one).

Units: those of the model (non-dimensional for the Appendix A bearing: currents in
g_o b_sat/(mu0 N), forces in a b_sat^2/mu0, flux density in b_sat).
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import Any

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.capacity import load_capacity, optimal_bias_ratio
from magsus.inverse.failure_maps import (
    SymmetryOp,
    UniqueMap,
    canonical_map,
    enumerate_failure_maps,
    map_string,
    parse_active,
    parse_failed,
    symmetry_group,
    unique_failure_maps,
)
from magsus.inverse.fault_equations import (
    FaultModel,
    _bmax_batch,
    _F_all,
    _J_all,
    _newton_batch,
    _project,
    _reduced,
    _scale_to_unit_zeta,
)
from magsus.parallel import single_threaded_blas
from magsus.results import Serializable

_MOVED = {
    "map_solution": "fault_catalogue",
    "force_error": "fault_catalogue",
    "FaultCatalogue": "fault_catalogue",
    "solve_catalogue": "fault_catalogue",
    "unique_orbit_ops": "fault_catalogue",
    "load_capacity_polar": "fault_catalogue",
    "PositionCorrection": "fault_position",
    "position_correction": "fault_position",
    "minimize_ring_current": "fault_position",
}
"""Public names of :mod:`magsus.inverse.fault_catalogue` and
:mod:`magsus.inverse.fault_position` that this module still serves (see :func:`__getattr__`)."""

__all__ = [
    "FaultModel",
    "SymmetryOp",
    "symmetry_group",
    "map_string",
    "parse_active",
    "parse_failed",
    "enumerate_failure_maps",
    "canonical_map",
    "UniqueMap",
    "unique_failure_maps",
    "SearchOptions",
    "FaultSolution",
    "optimize_W",
]
__all__ += [  # noqa: F822 (served by __getattr__ from the modules named in _MOVED)
    "map_solution",
    "force_error",
    "FaultCatalogue",
    "solve_catalogue",
    "PositionCorrection",
    "position_correction",
    "load_capacity_polar",
    "minimize_ring_current",
    "unique_orbit_ops",
]


def __getattr__(name: str) -> Any:
    """The names of :data:`_MOVED`, looked up in the module they moved to (PEP 562): an
    import at the top would be circular, since those modules import this one."""
    if name in _MOVED:
        return getattr(importlib.import_module(f"magsus.inverse.{_MOVED[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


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
        for name in (
            "newton_starts",
            "analytic_starts",
            "polish",
            "polish_analytic",
            "max_inherited",
        ):
            v = getattr(self, name)
            if int(v) != v or v < 0:
                raise ConfigError(f"SearchOptions.{name} must be a non-negative integer; got {v!r}")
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


def _analytic_family(
    model: FaultModel, active: Sequence[bool], count: int, rng: np.random.Generator
) -> np.ndarray:
    """Members of the analytic families of section 8.1 for this map, shape (S, m, 3).

    D's Theorem 6.2 decomposition
    (:func:`magsus.inverse.bias_analytic.isotropic_decomposition`) for the isotropic spaces of
    eqs. 8.1-8.2 (:func:`~magsus.inverse.bias_analytic.opposed_pole_P`), the failed-coil rows
    of section 8.1.1, random q, plus random components in the null space of G[q] (every
    solution of the linear system (6.29) linearizes the bearing).
    """
    if count <= 0 or model.n % 2:
        return np.zeros((0, int(np.sum(active)), 3))
    from magsus.inverse.bias_analytic import isotropic_decomposition, opposed_pole_P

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
        rhs[r : r + 2, 1:] = np.eye(2)
        W = np.linalg.pinv(G) @ rhs
        N = vt[rows:].T
        if N.shape[1]:
            W = W + N @ (rng.standard_normal((N.shape[1], 3)) * rng.uniform(0, 1.5))
        out.append(W[act])
    if not out:
        return np.zeros((0, int(act.sum()), 3))
    return np.array(out)


# --------------------------------------------------------------------- polishing
def _polish_one(
    Ms: np.ndarray, Vk: np.ndarray, C: np.ndarray, W0: np.ndarray, maxiter: int
) -> tuple[np.ndarray, float]:
    """Epigraph SLSQP from one feasible start; returns (W, b_max exact) or (W0, inf)."""
    from scipy.optimize import minimize

    m = W0.shape[0]
    R = Vk.shape[0]
    nv = 3 * m + 1

    def unpack(x):
        return x[: 3 * m].reshape(3, m).T, x[-1]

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
        J[R : 2 * R, :m] = Vk
        J[: 2 * R, -1] = 1.0
        for blk, sgn in ((slice(2 * R, 3 * R), -1.0), (slice(3 * R, 4 * R), 1.0)):
            base = beta + sgn * a
            J[blk, :m] = 2 * sgn * base[:, None] * Vk
            J[blk, m : 2 * m] = -2 * c[:, None] * Vk
            J[blk, 2 * m : 3 * m] = -2 * d[:, None] * Vk
            J[blk, -1] = 2 * base
        return J

    grad = np.zeros(nv)
    grad[-1] = 1.0
    Ws, b0 = _scale_to_unit_zeta(W0[None], Vk)
    x0 = np.concatenate([Ws[0].T.ravel(), [float(b0[0]) * (1 + 1e-9)]])
    try:
        with np.errstate(all="ignore"):
            r = minimize(
                lambda x: x[-1],
                x0,
                jac=lambda x: grad,
                method="SLSQP",
                constraints=[
                    {"type": "eq", "fun": eq, "jac": eq_jac},
                    {"type": "ineq", "fun": ineq, "jac": ineq_jac},
                ],
                options={"maxiter": maxiter, "ftol": 1e-12},
            )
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


def _start_pool(
    model: FaultModel,
    active: Sequence[bool],
    opts: SearchOptions,
    inherited: Sequence[np.ndarray] = (),
) -> tuple[list[np.ndarray], list[str], Any]:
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
            pick = rng.permutation(others)[: max(0, opts.polish - best.size)]
            starts += [Wn[i] for i in best]
            origin += ["newton-screened"] * len(best)
            rest = [Wn[i] for i in pick]
        else:
            rest = [Wn[i] for i in range(min(opts.polish, Wn.shape[0]))]
    if opts.screen and opts.analytic_starts > 0 and opts.polish_analytic > 0:
        Wa = _analytic_family(model, active, opts.analytic_starts, rng)
        if Wa.shape[0]:
            Wa, ok = _newton_batch(
                _project(Wa, C), Ms, iters=30 if C.shape[0] else 5, tol=1e-12, C=C
            )
            Wa = Wa[ok]
            sel = _screen(Wa, Vk, opts.polish_analytic)
            starts += [Wa[i] for i in sel]
            origin += ["analytic"] * len(sel)
    starts += rest
    origin += ["newton"] * len(rest)
    return starts, origin, (Ms, Vk, C, K)


def _finish(
    model: FaultModel,
    active: Sequence[bool],
    K: np.ndarray,
    results: list[tuple[np.ndarray, float]],
    origin: list[str],
    seconds: float,
) -> FaultSolution:
    finite = [(W, b, o) for (W, b), o in zip(results, origin) if np.isfinite(b)]
    s = map_string(active)
    if not finite:
        raise InfeasibleError(
            f"failure map {s}: no start of the search reached a bias linearization (eq. 6.11)"
        )
    W, b, o = min(finite, key=lambda t: t[1])
    Wfull = K @ W
    lc = load_capacity(model.stator, Wfull)
    from magsus.inverse.bias import bias_residual

    res = bias_residual(lc.W_normalized, model.M)
    fvals = sorted({round(1.0 / bb**2, 4) for _, bb, _ in finite}, reverse=True)
    labels = tuple(model.stator.labels[r] for r in lc.critical_sections)
    zeta_n, _ = optimal_bias_ratio(model.stator, lc.W_normalized)
    return FaultSolution(
        s,
        lc.f_max,
        lc.W_normalized,
        res,
        float(zeta_n),
        tuple(fvals),
        len(results),
        o,
        seconds,
        labels,
    )


def _linearizable_reason(model: FaultModel, active: Sequence[bool]) -> str | None:
    """Why a map cannot be bias-linearized, or None.

    Counting (3 m unknowns for 12 conditions), then D's realizability verdicts for K'M_jK
    (Theorems 5.1, 5.2 and the necessary condition of Theorem 6.1).
    """
    m = int(np.sum(active))
    if m < 3:
        return (
            f"only {m} active coil(s): a W for 2 force directions needs at least "
            "k + 1 = 3 currents (eq. 6.11)"
        )
    Ms, _, C, _ = _reduced(model, active)
    eff = m - C.shape[0]
    if 3 * eff < 12:
        return (
            f"{eff} effective currents give 3 x {eff} = {3 * eff} unknowns for the 12 "
            "conditions of eq. 6.11"
        )
    from magsus.inverse.realizability import assess

    rep = assess(Ms)
    for v in rep.verdicts:
        if v.holds is False:
            return f"{v.condition} fails: {v.reason}"
    return None


def optimize_W(
    model: FaultModel,
    active: Sequence[bool] | str,
    options: SearchOptions | None = None,
    *,
    inherited: Sequence[np.ndarray] = (),
    workers: int | None = 1,
    executor: Executor | None = None,
) -> FaultSolution:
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
            "starts and no analytic family of section 8.1 applies (rank of G[q] too small)"
        )
    nchunk = max(1, min(len(starts), 2 * (workers or 1)))
    chunks = [starts[i::nchunk] for i in range(nchunk)]
    orig_chunks = [origin[i::nchunk] for i in range(nchunk)]
    out = map_tasks(
        _polish_chunk,
        [(Ms, Vk, C, c, opts.maxiter) for c in chunks],
        workers=workers,
        executor=executor,
    )
    results = [r for rs in out for r in rs]
    origin = [o for oc in orig_chunks for o in oc]
    return _finish(model, act, K, results, origin, time.perf_counter() - t0)
