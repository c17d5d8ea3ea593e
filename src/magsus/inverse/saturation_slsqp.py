"""Independent cross-checks of the direct-optimal law and its saturation by scipy SLSQP
(Meeker 1996, sections 7.1 and 9.2-9.4).

None of these use the continuation of :mod:`magsus.inverse.direct`; they solve the same
optimization problems directly, from several starts:

* :func:`direct_slsqp` -- the direct-optimal currents for one force: minimise
  ``J = (i - i_o)' Q (i - i_o)`` (eq. 7.2) subject to ``i'M_j i = f_j``, optionally with the
  hard flux limits ``|C i| <= b_sat`` (eq. 9.21);
* :func:`saturation_onset_slsqp` -- the worst-direction saturation onset (section 9.2): the
  root in the magnitude of ``max |V_s i_opt(s d)| - b_sat`` (eq. 8.16), minimised over the
  direction;
* :func:`hard_slsqp` -- the currents for one force with hard flux limits (section 9.4,
  a check of :func:`magsus.inverse.hard_saturation.trace_hard`);
* :func:`max_load_slsqp` -- the largest force along a direction with ``|C i| <= b_sat`` and
  any currents: the end of the hard-saturation path.

Units: any consistent set; the bearing studies use the non-dimensional units of Meeker
App. A (currents in g_o b_sat/(mu0 N), flux density in b_sat, forces in a b_sat^2/mu0).
"""

from __future__ import annotations

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.direct_problem import _as_problem


def direct_slsqp(
    M,
    i_o,
    f,
    Q=None,
    *,
    starts: int = 4,
    rng=0,
    C=None,
    b_sat: float = 1.0,
    ftol: float = 1e-15,
    maxiter: int = 500,
):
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
    cons = [
        {
            "type": "eq",
            "fun": lambda x: np.einsum("a,jab,b->j", x, M, x) - f,
            "jac": lambda x: 2 * np.einsum("jab,b->ja", M, x),
        }
    ]
    if C is not None:
        C = np.asarray(C, float)
        cons.append(
            {
                "type": "ineq",
                "fun": lambda x: b_sat - np.abs(C @ x),
                "jac": lambda x: -np.sign(C @ x)[:, None] * C,
            }
        )
        cons[-1] = {
            "type": "ineq",
            "fun": lambda x: np.concatenate([b_sat - C @ x, b_sat + C @ x]),
            "jac": lambda x: np.vstack([-C, C]),
        }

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
        r = minimize(
            J,
            x0,
            jac=dJ,
            constraints=cons,
            method="SLSQP",
            options={"ftol": ftol, "maxiter": maxiter},
        )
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


def saturation_onset_slsqp(
    M,
    i_o,
    Vs,
    theta_bracket,
    Q=None,
    *,
    b_sat: float = 1.0,
    s_bracket=(0.05, 2.0),
    starts: int = 3,
    xatol: float = 1e-7,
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

    r = minimize_scalar(
        onset, bounds=tuple(theta_bracket), method="bounded", options={"xatol": xatol}
    )
    return float(r.fun), float(r.x)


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
        raise ConfigError(
            f"direction must be {M.shape[0]} finite numbers, not all zero (got {direction!r})"
        )
    d = d / np.linalg.norm(d)
    n = M.shape[1]
    gen = np.random.default_rng(rng)
    cons = [
        {
            "type": "eq",
            "fun": lambda z: np.einsum("a,jab,b->j", z[:n], M, z[:n]) - z[n] * d,
            "jac": lambda z: np.hstack([2 * np.einsum("jab,b->ja", M, z[:n]), -d[:, None]]),
        },
        {
            "type": "ineq",
            "fun": lambda z: np.concatenate([b_sat - C @ z[:n], b_sat + C @ z[:n]]),
            "jac": lambda z: np.hstack([np.vstack([-C, C]), np.zeros((2 * C.shape[0], 1))]),
        },
    ]
    best = None
    for _ in range(starts):
        x0 = gen.uniform(-0.5, 0.5, n) * b_sat
        z0 = np.concatenate([x0, [float(np.einsum("a,jab,b->j", x0, M, x0) @ d)]])
        r = minimize(
            lambda z: -z[n],
            z0,
            jac=lambda z: -np.eye(n + 1)[n],
            constraints=cons,
            method="SLSQP",
            options={"ftol": 1e-14, "maxiter": 1000},
        )
        feas = np.abs(cons[0]["fun"](r.x)).max() < 1e-9 and cons[1]["fun"](r.x).min() > -1e-9
        if feas and (best is None or r.x[n] > best[0]):
            best = (float(r.x[n]), r.x[:n])
    if best is None:
        raise InfeasibleError("SLSQP found no feasible point for the maximum-load problem")
    return best
