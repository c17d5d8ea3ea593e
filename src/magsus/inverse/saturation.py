"""Saturation and the direct-optimal current law (Meeker 1996, sections 9.2-9.4).

* :func:`saturation_onset`: the force magnitude, per force direction, at which the
  *unsaturated* direct-optimal law (eq. 7.2) first drives some stator section (pole leg, back
  iron, journal: V_s of eq. 8.16) to the saturation flux density; exact event location on the
  continuation, then the worst direction by a bounded scalar minimization.
* :func:`saturation_onset_slsqp`: the same number by an independent route (scipy SLSQP at each
  force, multi-start, Brent root in the magnitude, Brent minimum over the direction).
* :func:`trace_hard`: hard saturation (section 9.4, eqs. 9.21-9.28): the flux limits
  ``|V_s i| <= b_sat`` as inequality constraints, traced by an active-set predictor-corrector
  that picks up a constraint when it is reached and drops it when its multiplier changes sign,
  both located exactly (regula falsi on the event function).
* :func:`nsns_bias_law`: the standard NSNS bias linearization of a symmetric bearing with an
  even number of poles, the baseline of section 9.2 (f_max = 1 with full back iron).

Smooth saturation with nonlinear B-H curves (section 9.3) is in
:mod:`magsus.inverse.smooth_saturation`.

Units: non-dimensional as in App A (b/b_sat, currents mu0 N i/(g_o b_sat), forces
mu0 f/(a b_sat^2)).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.direct import (_as_problem, _check_bias, _newton, _problem_scales, kkt_matrix,
                     trace_rays)
from magsus.results import Result, Serializable

__all__ = [
    "SaturationOnset",
    "saturation_onset",
    "saturation_onset_slsqp",
    "direct_slsqp",
    "HardPath",
    "trace_hard",
    "hard_slsqp",
    "nsns_bias_law",
    "max_load_slsqp",
]


# ---------------------------------------------------------------------------------------------
# onset of saturation for the unsaturated law
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class SaturationOnset(Serializable):
    """First force magnitude at which ``max |V_s i| = b_sat`` along each direction.

    Attributes
    ----------
    directions : (m, k) array
    force : (m,) array
        First saturating |f| per direction (non-dimensional), NaN if none below ``s_max``.
    section : (m,) int array
        Row of V_s that saturates first.
    worst_force : float
        Minimum over all directions (refined between the sampled ones).
    worst_direction : (k,) array
    method : str
    """

    directions: np.ndarray
    force: np.ndarray
    section: np.ndarray
    worst_force: float
    worst_direction: np.ndarray
    method: str = "continuation"
    info: dict[str, Any] = field(default_factory=dict)


def _peak(Vs, i, b_sat):
    return np.abs(np.einsum("rb,...b->...r", Vs, i)).max(axis=-1) - b_sat


def _direction_label(d) -> str:
    d = np.asarray(d, float)
    if d.size == 2:
        return f"{np.degrees(np.arctan2(d[1], d[0])):.6g} deg"
    return "(" + ", ".join(f"{v:.4g}" for v in d) + ")"


def _onset_on_rays(M, i_o, Q, Vs, D, b_sat, s_max, ds):
    """Exact first crossing of ``max|V_s i| = b_sat`` on rays D (regula falsi on s).

    The refinement runs on the non-dimensional problem of
    :func:`magsus.inverse.direct._problem_scales` with the flux relative to ``b_sat`` (so its
    tolerances are unit-free).  A ray
    whose continuation stopped (KKT matrix singular, Newton failure) before reaching
    ``b_sat`` has no known onset: that raises :class:`InfeasibleError` naming the direction
    instead of silently leaving the ray out of the worst case (which would not be
    conservative).
    """
    k, n, _ = M.shape
    grid = np.arange(0.0, s_max + 0.5 * ds, ds)
    path = trace_rays(M, i_o, D, grid, Q)
    g = _peak(Vs, path.currents, b_sat)                      # (m, p)
    m = D.shape[0]
    force = np.full(m, np.nan)
    section = np.full(m, -1)
    hit = np.nan_to_num(g, nan=-1.0) >= 0
    has = hit.any(axis=1)
    for r in range(m):
        if path.status[r] != "ok" and not has[r]:
            raise InfeasibleError(
                f"saturation onset unknown in the force direction {_direction_label(D[r])}: "
                f"the direct-optimal continuation stopped before any section reached "
                f"b_sat = {b_sat:g} ({path.message[r]})")
    if not has.any():
        return force, section, path
    idx = np.flatnonzero(has)
    q = np.argmax(hit[idx], axis=1)
    if np.any(q == 0):
        raise InfeasibleError("the bias currents alone already saturate the stator "
                              "(|V_s i_o| >= b_sat)")
    # non-dimensional problem: i = c i~, lambda = (qw/mm) lambda~, f = mm c^2 f~
    mm, c, qw = _problem_scales(M, i_o, Q)
    fs = mm * c * c
    Mt, it_o, Qt, bt = M / mm, i_o / c, Q / qw, b_sat / c
    lo = grid[q - 1] / fs
    hi = grid[q] / fs
    glo = g[idx, q - 1] / b_sat                 # event function relative to b_sat
    ghi = g[idx, q] / b_sat
    xlo = np.concatenate([path.currents[idx, q - 1] / c,
                          path.multipliers[idx, q - 1] * (mm / qw)], axis=1)
    Dd = D[idx]
    side = np.zeros(idx.size)
    for _ in range(80):
        w = ghi / (ghi - glo)
        w = np.clip(w, 0.02, 0.98)
        st = hi - w * (hi - lo)
        # predictor from the lower end, then Newton at s = st
        J = kkt_matrix(Mt, Qt, xlo[:, :n], xlo[:, n:])
        rhs = np.concatenate([np.zeros((idx.size, n)), Dd], axis=1)
        tang = np.linalg.solve(J, rhs[..., None])[..., 0]
        xp = xlo + (st - lo)[:, None] * tang
        xc, res, _, conv = _newton(Mt, it_o, Qt, xp, st[:, None] * Dd, n,
                                   1e-13 * max(1.0, float(st.max())), 20)
        if not conv.all():
            bad = int(np.flatnonzero(~conv)[0])
            raise InfeasibleError(
                f"Newton failed while locating the saturation onset in the force direction "
                f"{_direction_label(Dd[bad])} near |f| = {st[bad] * fs:.6g}")
        gt = _peak(Vs, xc[:, :n], bt) / bt
        up = gt >= 0
        # Illinois modification of regula falsi
        hi = np.where(up, st, hi)
        ghi = np.where(up, gt, np.where(side == -1, 0.5 * ghi, ghi))
        lo = np.where(up, lo, st)
        glo = np.where(up, np.where(side == 1, 0.5 * glo, glo), gt)
        xlo = np.where(up[:, None], xlo, xc)
        side = np.where(up, 1, -1)
        if np.all((hi - lo) < 1e-13 * np.maximum(1.0, hi)) or np.all(np.abs(gt) < 1e-14):
            break
    force[idx] = 0.5 * (lo + hi) * fs
    rows = np.abs(np.einsum("rb,mb->mr", Vs, xlo[:, :n])).argmax(axis=1)
    section[idx] = rows
    return force, section, path


def saturation_onset(M, i_o, Vs, n_dir: int = 72, Q=None, *, b_sat: float = 1.0,
                     s_max: float = 2.0, ds: float = 0.02, refine: bool = True
                     ) -> SaturationOnset:
    """Force at which the unsaturated direct-optimal law first saturates the stator.

    Meeker (1996) section 9.2: the direct-optimal currents of eq. 7.2 (no flux limits) are
    continued along ``n_dir`` directions; on each the first ``|f|`` with
    ``max |V_s i| = b_sat`` (eq. 8.16, 8.20) is located to ~1e-13 by regula falsi on the
    corrected KKT solution.  With ``refine`` the worst direction is then found by a bounded
    Brent minimization between the neighbours of the worst sampled direction (k = 2 only).

    Parameters
    ----------
    M : (k, n, n) array_like
    i_o : (n,) array_like
    Vs : (r, n) array_like
        Stator flux map (flux density per current), e.g. ``magsus.actuators.stator.stator_flux_map``.
    n_dir : int
        Sampled directions (k = 2: evenly on the circle).
    b_sat : float
        Saturation flux density (1 non-dimensional).
    s_max, ds : float
        Search range and coarse grid of the force magnitude.

    Returns
    -------
    SaturationOnset
    """
    M, i_o, Q = _as_problem(M, i_o, Q)
    _check_bias(M, i_o)
    Vs = np.asarray(Vs, float)
    k = M.shape[0]
    if k != 2:
        raise ConfigError("saturation_onset samples force directions on a circle: k = 2 only")
    th = 2 * np.pi * np.arange(n_dir) / n_dir
    D = np.stack([np.cos(th), np.sin(th)], axis=1)
    force, section, _ = _onset_on_rays(M, i_o, Q, Vs, D, b_sat, s_max, ds)
    if np.all(np.isnan(force)):
        raise InfeasibleError(f"no saturation below |f| = {s_max} in any direction")
    j = int(np.nanargmin(force))
    worst, wdir = float(force[j]), D[j]
    info: dict[str, Any] = {"sampled_worst": worst}
    if refine:
        from scipy.optimize import minimize_scalar

        def fs(t):
            d = np.array([[np.cos(t), np.sin(t)]])
            v = _onset_on_rays(M, i_o, Q, Vs, d, b_sat, s_max, ds)[0][0]
            return np.inf if np.isnan(v) else float(v)

        dt = 2 * np.pi / n_dir
        r = minimize_scalar(fs, bounds=(th[j] - dt, th[j] + dt), method="bounded",
                            options={"xatol": 1e-9})
        if r.fun < worst:
            worst, wdir = float(r.fun), np.array([np.cos(r.x), np.sin(r.x)])
        info["refine_evaluations"] = int(r.nfev)
    info["worst_angle_deg"] = float(np.degrees(np.arctan2(wdir[1], wdir[0])))
    return SaturationOnset(D, force, section, worst, wdir, "continuation", info)


def direct_slsqp(M, i_o, f, Q=None, *, starts: int = 4, rng=0, C=None, b_sat: float = 1.0,
                 ftol: float = 1e-15, maxiter: int = 500):
    """Direct-optimal currents for ONE force by scipy SLSQP (independent of the continuation).

    Minimizes eq. 7.2 (optionally with ``|C i| <= b_sat``, eq. 9.21) from ``starts`` starting
    points (``i_o`` and random perturbations of it) and returns the lowest-cost feasible
    result.

    Units: any consistent set; the bearing studies use the non-dimensional units of Meeker
    App. A (currents in g_o b_sat/(mu0 N), flux density in b_sat, forces in a b_sat^2/mu0, so
    ``M_j`` and ``C`` are non-dimensional and ``b_sat = 1``).

    Parameters
    ----------
    M : (k, n, n) or (n, n) array_like
        Force matrices, ``f_j = i' M_j i`` (eq. 1.13 / 3.15), force per current^2; symmetrized.
    i_o : (n,) array_like
        Bias currents, the minimum of the cost at f = 0 (eq. 7.2), current units.
    f : (k,) array_like
        Required force, force units.
    Q : (n, n) array_like, optional
        Positive-definite cost weight of eq. 7.2, ``J = (i - i_o)' Q (i - i_o)`` (default I).
    starts : int
        Number of SLSQP starts: ``i_o`` first, then ``i_o`` plus normal perturbations of
        standard deviation ``0.5 max(|i_o|, sqrt(|f|))``.
    rng : int or numpy.random.Generator
        Seed of the perturbations (default 0: reproducible).
    C : (r, n) array_like, optional
        Flux-density map (e.g. ``V_s`` of eq. 8.16), flux density per current; adds the
        inequalities ``-b_sat <= C i <= b_sat`` of eq. 9.21.
    b_sat : float
        Saturation flux density, flux-density units (1 in App.-A units).
    ftol, maxiter : float, int
        SLSQP options.

    Returns
    -------
    (currents (n,), cost, n_feasible_starts)
        Best feasible currents (current units), their cost ``J`` (current^2, weighted by Q)
        and how many starts ended feasible (force residual and flux violation < 1e-9). The
        currents are a local optimum: the starts do not guarantee the global one.

    Raises
    ------
    ConfigError
        Malformed ``M``, ``i_o`` or ``Q`` (non-square, wrong size, non-finite, Q not positive
        definite).
    InfeasibleError
        No start ended feasible.
    """
    from scipy.optimize import minimize

    M, i_o, Q = _as_problem(M, i_o, Q)
    f = np.asarray(f, float)
    gen = np.random.default_rng(rng)
    cons = [{"type": "eq",
             "fun": lambda x: np.einsum("a,jab,b->j", x, M, x) - f,
             "jac": lambda x: 2 * np.einsum("jab,b->ja", M, x)}]
    if C is not None:
        C = np.asarray(C, float)
        cons.append({"type": "ineq", "fun": lambda x: b_sat - np.abs(C @ x),
                     "jac": lambda x: -np.sign(C @ x)[:, None] * C})
        cons[-1] = {"type": "ineq",
                    "fun": lambda x: np.concatenate([b_sat - C @ x, b_sat + C @ x]),
                    "jac": lambda x: np.vstack([-C, C])}

    def J(x):
        d = x - i_o
        return d @ Q @ d

    def dJ(x):
        return 2 * Q @ (x - i_o)

    best = None
    nfeas = 0
    scale = max(float(np.linalg.norm(i_o)), float(np.sqrt(np.linalg.norm(f) + 1e-300)))
    for st in range(starts):
        x0 = i_o.copy() if st == 0 else i_o + gen.normal(0, 0.5 * scale, i_o.size)
        r = minimize(J, x0, jac=dJ, constraints=cons, method="SLSQP",
                     options={"ftol": ftol, "maxiter": maxiter})
        viol = np.abs(cons[0]["fun"](r.x)).max()
        if C is not None:
            viol = max(viol, -min(0.0, cons[1]["fun"](r.x).min()))
        if viol < 1e-9:
            nfeas += 1
            if best is None or J(r.x) < best[1]:
                best = (r.x, J(r.x))
    if best is None:
        raise InfeasibleError(f"SLSQP found no feasible currents for f = {f.tolist()}")
    return best[0], float(best[1]), nfeas


def saturation_onset_slsqp(M, i_o, Vs, theta_bracket, Q=None, *, b_sat: float = 1.0,
                           s_bracket=(0.05, 2.0), starts: int = 3, xatol: float = 1e-7
                           ) -> tuple[float, float]:
    """Worst-direction saturation onset by an optimizer independent of the continuation.

    For a direction angle theta the onset ``s*(theta)`` is the root of
    ``max|V_s i_opt(s d)| - b_sat`` (Brent), with ``i_opt`` from multi-start SLSQP
    (:func:`direct_slsqp`); the worst direction minimizes ``s*`` over ``theta_bracket``
    (bounded Brent).  k = 2 only.  Independent check of :func:`saturation_onset` (Meeker 1996
    section 9.2; eqs. 7.2, 8.16).

    Units: any consistent set; the bearing studies use the non-dimensional units of Meeker
    App. A (currents in g_o b_sat/(mu0 N), flux density in b_sat, forces in a b_sat^2/mu0, so
    ``M_j`` and ``C`` are non-dimensional and ``b_sat = 1``).

    Parameters
    ----------
    M : (2, n, n) array_like
        Force matrices, ``f_j = i' M_j i``, force per current^2.
    i_o : (n,) array_like
        Bias currents, current units.
    Vs : (r, n) array_like
        Stator flux map of eq. 8.16 (flux density in each stator section per current), e.g.
        ``magsus.actuators.stator.stator_flux_map``.
    theta_bracket : (2,) sequence of float
        Interval of the force direction angle ``theta`` (``d = (cos, sin)``), rad, searched
        for the worst direction.
    Q : (n, n) array_like, optional
        Cost weight of eq. 7.2 (default I).
    b_sat : float
        Saturation flux density (1 in App.-A units).
    s_bracket : (2,) sequence of float
        Bracket of the force magnitude, force units, for Brent's root; the peak flux must
        cross ``b_sat`` inside it for every theta tried.
    starts : int
        SLSQP starts per force (:func:`direct_slsqp`, seed 0).
    xatol : float
        Absolute tolerance on theta, rad.

    Returns
    -------
    (worst force, worst angle in rad)
        Smallest onset magnitude over the bracket (force units) and its direction angle.

    Raises
    ------
    ConfigError
        Malformed ``M``, ``i_o`` or ``Q``.
    InfeasibleError
        SLSQP found no feasible currents for some force.
    ValueError
        From ``scipy.optimize.brentq`` when ``s_bracket`` does not bracket the onset (not
        converted to a magsus error).
    """
    from scipy.optimize import brentq, minimize_scalar

    M, i_o, Q = _as_problem(M, i_o, Q)
    Vs = np.asarray(Vs, float)

    def g(s, t):
        x, _, _ = direct_slsqp(M, i_o, s * np.array([np.cos(t), np.sin(t)]), Q, starts=starts)
        return float(np.abs(Vs @ x).max() - b_sat)

    def onset(t):
        return brentq(g, *s_bracket, args=(t,), xtol=1e-12, rtol=1e-12)

    r = minimize_scalar(onset, bounds=tuple(theta_bracket), method="bounded",
                        options={"xatol": xatol})
    return float(r.fun), float(r.x)


# ---------------------------------------------------------------------------------------------
# the standard NSNS bias linearization (baseline)
# ---------------------------------------------------------------------------------------------

def nsns_bias_law(angles_rad, V) -> np.ndarray:
    """Standard NSNS bias linearization W of a symmetric bearing with an even number of poles.

    Gap flux densities ``b_j = s_j (i_o + (f_x cos theta_j + f_y sin theta_j) / (n_h i_o))``
    with alternating signs ``s_j = (-1)^j`` and ``n_h = n/2`` give ``f = i'M i`` exactly
    (the odd harmonic sums vanish for n >= 6 equally spaced poles; for the 8-pole bearing of
    App A ``n_h = 4``, and ``i_o = 1/2`` saturates first at |f| = 1, eq. 9.5).  The currents
    are the minimum-norm solution of ``V i = b`` (``V`` of eq. 3.9), so ``i = W [i_o; f/i_o]``
    (eq. 6.12) with ``W = V^+ [s, s cos theta / n_h, s sin theta / n_h]``.

    Parameters
    ----------
    angles_rad : (n,) array_like
        Pole angles.
    V : (n, n) array_like
        Gap flux density per current.

    Returns
    -------
    (n, 3) array
    """
    th = np.asarray(angles_rad, float)
    n = th.size
    if n % 2 or n < 6:
        raise ConfigError("the NSNS law needs an even number of poles, at least 6")
    sgn = (-1.0) ** np.arange(n)
    B = np.stack([sgn, sgn * np.cos(th) / (n / 2), sgn * np.sin(th) / (n / 2)], axis=1)
    return np.linalg.pinv(np.asarray(V, float)) @ B


# ---------------------------------------------------------------------------------------------
# hard saturation: active-set predictor-corrector (section 9.4)
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class HardPath(Result):
    """Direct-optimal currents with hard flux limits along one ray (eqs. 9.21-9.28).

    Attributes
    ----------
    direction : (k,) array
    s : (p,) array
        Output force magnitudes.
    currents : (p, n) array
    multipliers : (p, k) array
        Force-constraint multipliers lambda.
    active : tuple of tuple of int
        Active constraint rows (indices into ``[C; -C]``) at each output point.
    limit_multipliers : tuple of tuple of float
        Their multipliers mu (>= 0 at a KKT point of eq. 9.21), same order.
    residual : (p,) array
        Max-abs KKT residual (eq. 9.23) at each output point.
    peak_flux : (p,) array
        ``max |C i|`` at each output point.
    events : tuple of (s, 'add'|'drop', row)
        Constraint pick-ups and drops, located exactly.
    status : str
        One of :attr:`STATUSES`: "ok" (every requested force reached), "singular" (the KKT
        system became singular: the end of the feasible region) or "failed" (too many
        active-set changes).
    message : str
        Where and why the path ended.
    s_reached : float
        Last force magnitude on the path (the end of the feasible region when ``status`` is
        "singular").
    """

    STATUSES = {"ok": "every requested force magnitude was reached",
                "singular": "the KKT system of eq. 9.23 became singular (Newton fails): the "
                            "end of the feasible region along the ray",
                "failed": "more active-set changes than allowed"}
    OK = frozenset({"ok"})

    direction: np.ndarray
    s: np.ndarray
    currents: np.ndarray
    multipliers: np.ndarray
    active: tuple[tuple[int, ...], ...]
    limit_multipliers: tuple[tuple[float, ...], ...]
    residual: np.ndarray
    peak_flux: np.ndarray
    events: tuple[tuple[float, str, int], ...]
    status: str = "ok"
    message: str = ""
    n_steps: int = 0
    s_reached: float = 0.0


def _hard_F(M, i_o, Q, Ca, b_sat, x, f, n, k):
    i, lam, mu = x[:n], x[n:n + k], x[n + k:]
    Mi = M @ i
    r1 = 2 * Q @ (i - i_o) + 2 * lam @ Mi + Ca.T @ mu
    r2 = Mi @ i - f
    r3 = Ca @ i - b_sat
    return np.concatenate([r1, r2, r3])


def _hard_J(M, Q, Ca, x, n, k):
    i, lam = x[:n], x[n:n + k]
    na = Ca.shape[0]
    H = M @ i
    J = np.zeros((n + k + na, n + k + na))
    J[:n, :n] = 2 * (Q + np.tensordot(lam, M, 1))
    J[:n, n:n + k] = 2 * H.T
    J[n:n + k, :n] = 2 * H
    J[:n, n + k:] = Ca.T
    J[n + k:, :n] = Ca
    return J


def _hard_solve(M, i_o, Q, Ca, b_sat, x, f, n, k, tol, max_iter=12):
    for it in range(max_iter + 1):
        F = _hard_F(M, i_o, Q, Ca, b_sat, x, f, n, k)
        r = np.abs(F).max()
        if r <= tol:
            return x, r, it, True
        if it == max_iter or not np.isfinite(r):
            break
        J = _hard_J(M, Q, Ca, x, n, k)
        try:
            x = x - np.linalg.solve(J, F)
        except np.linalg.LinAlgError:
            return x, r, it, False
    return x, r, max_iter, False


def _event_active_set(M, Q, Call, act, x, d, n, k, b_sat, ev_tol, max_enum=10):
    """Active set just beyond an event of the hard-limit path (eqs. 9.23, 9.27).

    At the event point ``x`` (KKT point of eq. 9.23 for the active rows ``act``) the
    ambiguous rows ``U`` are the inactive ones at ``b_sat`` (within ``ev_tol``) and the
    active ones with multiplier ``mu`` ~ 0.  Several may be ambiguous at once (two limits
    symmetric about the force ray reach ``b_sat`` at the same ``|f|``), so each subset
    ``S`` of ``U`` is tried: with the rows ``firm + S`` active the tangent of eq. 9.27 must
    give ``d mu/ds >= 0`` on ``S`` and ``d(C_r i)/ds <= 0`` on ``U \\ S`` (first-order
    complementarity beyond the event).  The subset with the largest smallest margin wins.

    Returns
    -------
    (new_act, x_new, added, dropped, consistent)
        ``x_new`` is ``x`` re-ordered for ``new_act`` (``mu = 0`` for added rows);
        ``consistent`` is False when no subset passes (then every row at ``b_sat`` is added
        and, if there is none, the most negative multiplier is dropped).
    """
    i = x[:n]
    mu = dict(zip(act, x[n + k:]))
    g = Call @ i - b_sat
    tol_g = ev_tol * max(1.0, b_sat)
    tol_mu = ev_tol * max(1.0, max((abs(v) for v in mu.values()), default=0.0))
    near_add = [r for r in range(Call.shape[0]) if r not in mu and g[r] > -tol_g]
    near_drop = [r for r in act if mu[r] < tol_mu]
    firm = [r for r in act if r not in near_drop]
    U = near_drop + near_add

    def assemble(rows):
        return np.concatenate([x[:n + k], [mu.get(r, 0.0) for r in rows]])

    best = None
    if len(U) <= max_enum:
        for mask in range(2 ** len(U)):
            S = [U[j] for j in range(len(U)) if mask >> j & 1]
            out = [r for r in U if r not in S]
            rows = firm + S
            J = _hard_J(M, Q, Call[rows], x, n, k)
            if np.linalg.cond(J) > 1e12:
                continue
            t = np.linalg.solve(J, np.concatenate([np.zeros(n), d, np.zeros(len(rows))]))
            dmu = t[n + k + len(firm):]
            dg = Call[out] @ t[:n] if out else np.zeros(0)
            marg = np.concatenate([dmu, -dg])
            score = float(marg.min()) if marg.size else np.inf
            eps = 1e-9 * max(1.0, float(np.abs(t).max()))
            if score >= -eps and (best is None or score > best[0]):
                best = (score, rows)
    if best is not None:
        rows = best[1]
        consistent = True
    else:
        consistent = False
        if near_add:
            rows = list(act) + near_add
        else:
            jdrop = int(np.argmin(x[n + k:]))
            rows = list(act[:jdrop]) + list(act[jdrop + 1:])
    added = [r for r in rows if r not in mu]
    dropped = [r for r in act if r not in rows]
    return rows, assemble(rows), added, dropped, consistent


def trace_hard(M, i_o, C, direction, s_out, Q=None, *, b_sat: float = 1.0,
               h0: float = 0.02, h_max: float = 0.05, h_min: float = 1e-9,
               tol: float = 1e-12, max_events: int = 200) -> HardPath:
    """Direct-optimal currents with hard flux limits, active-set continuation (section 9.4).

    Solves eq. 9.21, ``min (i-i_o)'Q(i-i_o)`` s.t. ``i'M_j i = s d_j`` and
    ``-b_sat <= C i <= b_sat``, along ``f = s d``.  With the active rows ``C_a`` of ``[C; -C]``
    the KKT conditions are eq. 9.23,

        2Q(i-i_o) + 2 sum lambda_j M_j i + C_a' mu = 0,  i'M_j i = f_j,  C_a i = b_sat,

    with ``mu >= 0``.  (Eq. 9.25 as printed has ``2 lambda_j`` inside the Hessian block; the
    correct derivative of eq. 9.23 is ``2 (Q + sum lambda_j M_j)``, used here; the C listing of
    App A.4 also checks only a subset of constraints after each step.)  Each step: tangent
    predictor (eq. 9.27), Newton corrector (eq. 9.28) to ``tol``; if an inactive constraint is
    violated or an active multiplier became negative, the event is located exactly by regula
    falsi on the magnitude; every limit reaching ``b_sat`` and every multiplier reaching 0
    there (several at once when limits are symmetric about the ray) is decided together from
    the tangent (:func:`_event_active_set`), and the KKT point is re-solved at the event.

    Parameters
    ----------
    M : (k, n, n) array_like
    i_o : (n,) array_like
        Bias vector; must satisfy ``|C i_o| < b_sat``.
    C : (r, n) array_like
        Flux-density rows (e.g. the unique rows of V_s); duplicate rows (equal up to sign) must
        be removed beforehand (they make the KKT matrix singular).
    direction : (k,) array_like
    s_out : (p,) array_like
        Increasing output magnitudes (0 prepended if absent).

    Returns
    -------
    HardPath
    """
    M, i_o, Q = _as_problem(M, i_o, Q)
    _check_bias(M, i_o)
    k, n, _ = M.shape
    C = np.atleast_2d(np.asarray(C, float))
    if C.shape[1] != n:
        raise ConfigError(f"flux rows C must have {n} columns, got {C.shape[1]}")
    if np.abs(C @ i_o).max() >= b_sat:
        raise InfeasibleError("the bias currents alone reach b_sat: no feasible start")
    Call = np.vstack([C, -C])
    d = np.asarray(direction, float).reshape(-1)
    if d.size != k or not np.linalg.norm(d) > 0:
        raise ConfigError(f"direction must be a non-zero {k}-vector")
    d = d / np.linalg.norm(d)
    s_out = np.asarray(s_out, float).reshape(-1)
    if (s_out.size == 0 or not np.all(np.isfinite(s_out)) or np.any(np.diff(s_out) <= 0)
            or np.any(s_out < 0)):
        raise ConfigError("s_out must be finite, increasing and >= 0")
    if s_out[0] != 0:
        s_out = np.concatenate([[0.0], s_out])
    p = s_out.size
    act: list[int] = []
    x = np.concatenate([i_o, np.zeros(k)])
    s = 0.0
    h = h0
    out_x = np.full((p, n + k), np.nan)
    out_res = np.full(p, np.nan)
    out_act: list[tuple[int, ...]] = [()] * p
    out_mu: list[tuple[float, ...]] = [()] * p
    out_x[0] = x
    out_res[0] = 0.0
    events: list[tuple[float, str, int]] = []
    status, message = "ok", f"reached s = {s_out[-1]:.6g}"
    steps = 0
    q = 1

    def solve_at(sig, x_from, s_from, Ca):
        J = _hard_J(M, Q, Ca, x_from, n, k)
        rhs = np.concatenate([np.zeros(n), d, np.zeros(Ca.shape[0])])
        tang = np.linalg.solve(J, rhs)
        xp = x_from + (sig - s_from) * tang
        return _hard_solve(M, i_o, Q, Ca, b_sat, xp, sig * d, n, k,
                           tol * max(1.0, sig))

    def event_fn(xx, Ca_idx):
        inact = np.setdiff1d(np.arange(Call.shape[0]), Ca_idx)
        g_add = Call[inact] @ xx[:n] - b_sat if inact.size else np.array([-np.inf])
        g_drop = -xx[n + k:] if len(Ca_idx) else np.array([-np.inf])
        return max(g_add.max(), g_drop.max()), inact, g_add, g_drop

    while q < p:
        if len(events) > max_events:
            status, message = "failed", f"more than {max_events} active-set changes at s = {s:.6g}"
            break
        Ca = Call[act]
        target = s_out[q]
        step = min(h, target - s)
        try:
            xn, r, its, conv = solve_at(s + step, x, s, Ca)
        except np.linalg.LinAlgError:
            conv, its = False, 99
        if not conv or its > 5:
            if step > h_min:
                h = 0.5 * step
                continue
            status = "singular"
            message = (f"KKT system of eq. 9.23 singular at |f| = {s:.6g} with "
                       f"{len(act)} active flux limits (Newton fails at step {step:.2g})")
            break
        e, inact, g_add, g_drop = event_fn(xn, act)
        if e > 10 * tol:
            # locate the earliest event in (s, s + step] by Illinois regula falsi
            lo, hi, elo, ehi = s, s + step, min(event_fn(x, act)[0], -1e-300), e
            xhi = xn
            side = 0
            for _ in range(100):
                w = np.clip(ehi / (ehi - elo), 0.02, 0.98)
                sig = hi - w * (hi - lo)
                try:
                    xs, r, _, cv = solve_at(sig, x, s, Ca)
                except np.linalg.LinAlgError:   # singular tangent: keep the bracket found
                    cv = False
                if not cv:
                    break
                es = event_fn(xs, act)[0]
                if es > 0:
                    hi, ehi, xhi = sig, es, xs
                    if side == -1:
                        elo *= 0.5
                    side = 1
                else:
                    lo, elo = sig, es
                    x, s = xs, sig
                    if side == 1:
                        ehi *= 0.5
                    side = -1
                if hi - lo < 1e-14 * max(1.0, hi) or abs(es) < tol:
                    break
            # apply the event at the upper end hi (the first point where it is active):
            # every row reaching b_sat there and every multiplier reaching 0 is decided
            # together, from the tangent (two symmetric limits can arrive at once)
            s_ok, x_ok, act_ok = s, x, act      # last feasible point (lower bracket end)
            n_events = len(events)
            try:
                act, x, added, dropped, _ = _event_active_set(M, Q, Call, act, xhi, d, n, k,
                                                              b_sat, 100 * tol)
                events.extend((float(hi), "drop", int(r)) for r in dropped)
                events.extend((float(hi), "add", int(r)) for r in added)
                s = float(hi)
                # re-solve at the event location with the new active set
                xs, r, _, cv = _hard_solve(M, i_o, Q, Call[act], b_sat, x, s * d, n, k,
                                           tol * max(1.0, s), 20)
            except np.linalg.LinAlgError:
                cv = False
            if not cv:
                # back to the last point where every flux limit held (hi lies past an event:
                # reporting it would overstate the reachable force); approach the event with
                # smaller steps, and end the path there once the steps are exhausted
                ev_at, act_try = float(hi), act
                s, x, act = s_ok, x_ok, act_ok
                del events[n_events:]
                if ev_at - s > 10 * h_min:
                    h = 0.25 * (ev_at - s)
                    continue
                status = "singular"
                message = (f"no KKT point after the active-set change at |f| = {ev_at:.6g} "
                           f"(active rows {act_try}); the path ends at |f| = {s:.6g}")
                break
            x = xs
            steps += 1
            continue
        x, s = xn, s + step
        steps += 1
        if its <= 2:
            h = min(1.6 * h, h_max)
        if s >= target - 1e-14 * max(1.0, target):
            s = float(target)
            out_x[q] = x[:n + k]
            out_res[q] = np.abs(_hard_F(M, i_o, Q, Call[act], b_sat, x, s * d, n, k)).max()
            out_act[q] = tuple(act)
            out_mu[q] = tuple(float(v) for v in x[n + k:])
            q += 1
    cur = out_x[:, :n]
    peak = np.abs(cur @ C.T).max(axis=1)
    return HardPath(direction=d, s=s_out, currents=cur, multipliers=out_x[:, n:],
                    active=tuple(out_act), limit_multipliers=tuple(out_mu), residual=out_res,
                    peak_flux=peak,
                    events=tuple(events), status=status, message=message, n_steps=steps,
                    s_reached=float(s))


def hard_slsqp(M, i_o, C, f, Q=None, *, b_sat: float = 1.0, starts: int = 6, rng=0):
    """Currents for one force with hard flux limits by multi-start SLSQP (eq. 9.21).

    Independent check of :func:`trace_hard`.  Returns ``(currents, cost, n_feasible)``."""
    return direct_slsqp(M, i_o, f, Q, starts=starts, rng=rng, C=C, b_sat=b_sat)


def max_load_slsqp(M, C, direction, *, b_sat: float = 1.0, starts: int = 8, rng=0):
    """Largest force magnitude along ``direction`` with ``|C i| <= b_sat`` (any currents).

    ``max s`` s.t. ``i'M_j i = s d_j``, ``-b_sat <= C i <= b_sat``, by multi-start SLSQP: the
    load capacity with hard flux limits, independent of the continuation of
    :func:`trace_hard` (whose path ends there).  Returns ``(s_max, currents)``.

    Meeker (1996) section 9.4: the end of the hard-saturation path of eq. 9.21 (the bias and
    the cost do not enter: any currents that produce ``s d`` are admitted).

    Units: any consistent set; the bearing studies use the non-dimensional units of Meeker
    App. A (currents in g_o b_sat/(mu0 N), flux density in b_sat, forces in a b_sat^2/mu0, so
    ``M_j`` and ``C`` are non-dimensional and ``b_sat = 1``).

    Parameters
    ----------
    M : (k, n, n) array_like
        Force matrices, ``f_j = i' M_j i``, force per current^2 (used as given: not
        symmetrized or validated here).
    C : (r, n) array_like
        Flux-density map (e.g. ``V_s`` of eq. 8.16), flux density per current.
    direction : (k,) array_like
        Force direction, normalized here (must be non-zero).
    b_sat : float
        Saturation flux density (1 in App.-A units).
    starts : int
        SLSQP starts, currents uniform in ``[-0.5, 0.5] b_sat`` (current units: the scaling
        assumes App.-A units, where ``|C i| ~ |i|``).
    rng : int or numpy.random.Generator
        Seed of the starts (default 0).

    Returns
    -------
    (s_max, currents)
        Largest feasible magnitude ``s`` (force units) over the starts and its currents (n,);
        a local optimum of the starts, not a certified global maximum.

    Raises
    ------
    InfeasibleError
        No start ended feasible (residuals < 1e-9).
    ConfigError
        A zero or non-finite direction.
    """
    from scipy.optimize import minimize

    M = np.asarray(M, float)
    C = np.atleast_2d(np.asarray(C, float))
    d = np.asarray(direction, float)
    if d.shape != (M.shape[0],) or not (np.all(np.isfinite(d)) and np.any(d != 0)):
        raise ConfigError(f"direction must be {M.shape[0]} finite numbers, not all zero "
                          f"(got {direction!r})")
    d = d / np.linalg.norm(d)
    n = M.shape[1]
    gen = np.random.default_rng(rng)
    cons = [{"type": "eq", "fun": lambda z: np.einsum("a,jab,b->j", z[:n], M, z[:n]) - z[n] * d,
             "jac": lambda z: np.hstack([2 * np.einsum("jab,b->ja", M, z[:n]), -d[:, None]])},
            {"type": "ineq", "fun": lambda z: np.concatenate([b_sat - C @ z[:n],
                                                              b_sat + C @ z[:n]]),
             "jac": lambda z: np.hstack([np.vstack([-C, C]), np.zeros((2 * C.shape[0], 1))])}]
    best = None
    for _ in range(starts):
        x0 = gen.uniform(-0.5, 0.5, n) * b_sat
        z0 = np.concatenate([x0, [float(np.einsum("a,jab,b->j", x0, M, x0) @ d)]])
        r = minimize(lambda z: -z[n], z0, jac=lambda z: -np.eye(n + 1)[n], constraints=cons,
                     method="SLSQP", options={"ftol": 1e-14, "maxiter": 1000})
        feas = (np.abs(cons[0]["fun"](r.x)).max() < 1e-9
                and cons[1]["fun"](r.x).min() > -1e-9)
        if feas and (best is None or r.x[n] > best[0]):
            best = (float(r.x[n]), r.x[:n])
    if best is None:
        raise InfeasibleError("SLSQP found no feasible point for the maximum-load problem")
    return best
