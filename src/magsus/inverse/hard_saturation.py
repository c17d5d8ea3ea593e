"""Hard saturation of the direct-optimal current law: the flux limits as inequality
constraints, traced by an active-set predictor-corrector (Meeker 1996, section 9.4).

The direct-optimal currents minimise ``J = (i - i_o)' Q (i - i_o)`` (eq. 7.2) subject to the
force ``i'M_j i = f_j`` and the hard flux limits ``-b_sat <= C i <= b_sat`` (eq. 9.21, ``C``
flux-density rows such as the unique rows of the stator flux map V_s of eq. 8.16).  On a ray
``f = s d`` the KKT conditions with the active rows ``C_a`` of ``[C; -C]`` (eq. 9.23),

    2 Q (i - i_o) + 2 sum_j lambda_j M_j i + C_a' mu = 0,   i'M_j i = s d_j,   C_a i = b_sat,

with ``mu >= 0``, are continued in ``s`` by :func:`trace_hard`: a tangent predictor (eq. 9.27)
and Newton corrector (eq. 9.28) on the active set, which picks up a constraint when it is
reached and drops it when its multiplier ``mu`` reaches zero, both located exactly (regula
falsi on the magnitude); several changes at once (limits symmetric about the ray) are decided
together from the tangent.  The result is a :class:`HardPath`.  The path ends where the KKT
system becomes singular: the end of the feasible region along the ray (the load capacity with
hard limits).

Multi-start SLSQP cross-checks of the same problem are in :mod:`magsus.inverse.saturation_slsqp`.

Units: non-dimensional as in App A (b/b_sat, currents mu0 N i/(g_o b_sat), forces
mu0 f/(a b_sat^2)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.direct_problem import _as_problem, _check_bias
from magsus.results import Result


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

    STATUSES = {
        "ok": "every requested force magnitude was reached",
        "singular": "the KKT system of eq. 9.23 became singular (Newton fails): the "
        "end of the feasible region along the ray",
        "failed": "more active-set changes than allowed",
    }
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
    i, lam, mu = x[:n], x[n : n + k], x[n + k :]
    Mi = M @ i
    r1 = 2 * Q @ (i - i_o) + 2 * lam @ Mi + Ca.T @ mu
    r2 = Mi @ i - f
    r3 = Ca @ i - b_sat
    return np.concatenate([r1, r2, r3])


def _hard_J(M, Q, Ca, x, n, k):
    i, lam = x[:n], x[n : n + k]
    na = Ca.shape[0]
    H = M @ i
    J = np.zeros((n + k + na, n + k + na))
    J[:n, :n] = 2 * (Q + np.tensordot(lam, M, 1))
    J[:n, n : n + k] = 2 * H.T
    J[n : n + k, :n] = 2 * H
    J[:n, n + k :] = Ca.T
    J[n + k :, :n] = Ca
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
    mu = dict(zip(act, x[n + k :]))
    g = Call @ i - b_sat
    tol_g = ev_tol * max(1.0, b_sat)
    tol_mu = ev_tol * max(1.0, max((abs(v) for v in mu.values()), default=0.0))
    near_add = [r for r in range(Call.shape[0]) if r not in mu and g[r] > -tol_g]
    near_drop = [r for r in act if mu[r] < tol_mu]
    firm = [r for r in act if r not in near_drop]
    U = near_drop + near_add

    def assemble(rows):
        return np.concatenate([x[: n + k], [mu.get(r, 0.0) for r in rows]])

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
            dmu = t[n + k + len(firm) :]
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
            jdrop = int(np.argmin(x[n + k :]))
            rows = list(act[:jdrop]) + list(act[jdrop + 1 :])
    added = [r for r in rows if r not in mu]
    dropped = [r for r in act if r not in rows]
    return rows, assemble(rows), added, dropped, consistent


def trace_hard(  # noqa: C901 - one predictor-corrector loop with active-set events
    M,
    i_o,
    C,
    direction,
    s_out,
    Q=None,
    *,
    b_sat: float = 1.0,
    h0: float = 0.02,
    h_max: float = 0.05,
    h_min: float = 1e-9,
    tol: float = 1e-12,
    max_events: int = 200,
) -> HardPath:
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
    if (
        s_out.size == 0
        or not np.all(np.isfinite(s_out))
        or np.any(np.diff(s_out) <= 0)
        or np.any(s_out < 0)
    ):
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
        return _hard_solve(M, i_o, Q, Ca, b_sat, xp, sig * d, n, k, tol * max(1.0, sig))

    def event_fn(xx, Ca_idx):
        inact = np.setdiff1d(np.arange(Call.shape[0]), Ca_idx)
        g_add = Call[inact] @ xx[:n] - b_sat if inact.size else np.array([-np.inf])
        g_drop = -xx[n + k :] if len(Ca_idx) else np.array([-np.inf])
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
            message = (
                f"KKT system of eq. 9.23 singular at |f| = {s:.6g} with "
                f"{len(act)} active flux limits (Newton fails at step {step:.2g})"
            )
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
                except np.linalg.LinAlgError:  # singular tangent: keep the bracket found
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
            s_ok, x_ok, act_ok = s, x, act  # last feasible point (lower bracket end)
            n_events = len(events)
            try:
                act, x, added, dropped, _ = _event_active_set(
                    M, Q, Call, act, xhi, d, n, k, b_sat, 100 * tol
                )
                events.extend((float(hi), "drop", int(r)) for r in dropped)
                events.extend((float(hi), "add", int(r)) for r in added)
                s = float(hi)
                # re-solve at the event location with the new active set
                xs, r, _, cv = _hard_solve(
                    M, i_o, Q, Call[act], b_sat, x, s * d, n, k, tol * max(1.0, s), 20
                )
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
                message = (
                    f"no KKT point after the active-set change at |f| = {ev_at:.6g} "
                    f"(active rows {act_try}); the path ends at |f| = {s:.6g}"
                )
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
            out_x[q] = x[: n + k]
            out_res[q] = np.abs(_hard_F(M, i_o, Q, Call[act], b_sat, x, s * d, n, k)).max()
            out_act[q] = tuple(act)
            out_mu[q] = tuple(float(v) for v in x[n + k :])
            q += 1
    cur = out_x[:, :n]
    peak = np.abs(cur @ C.T).max(axis=1)
    return HardPath(
        direction=d,
        s=s_out,
        currents=cur,
        multipliers=out_x[:, n:],
        active=tuple(out_act),
        limit_multipliers=tuple(out_mu),
        residual=out_res,
        peak_flux=peak,
        events=tuple(events),
        status=status,
        message=message,
        n_steps=steps,
        s_reached=float(s),
    )
