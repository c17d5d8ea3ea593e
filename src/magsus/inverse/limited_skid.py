"""Limited skid: the cheapest seed orientation inside a skid cone (Meeker 1996, eqs 10.17-10.24).

The seed is held at ``m = -gamma f_hat(eps1, eps2)`` (eq 10.22), ``f_hat`` the wanted force
direction ``f_d`` rotated by ``eps1`` about ``e1`` and ``eps2`` about ``e3`` of the frame of
eq 10.18 (eqs 10.20-10.21, :func:`magsus.inverse.skid.skid_direction`).  For every orientation
the currents solve the no-skid system of eq 10.23, ``G[p, f_hat] i = [f_d; -alpha f_hat]``
with ``alpha = max(alpha_opt, alpha_min)`` (the vectorized solver
:func:`magsus.inverse.skid.no_skid_batch`); :func:`limited_skid` minimises ``i'i`` over the
skid limit by a fine grid refined by SLSQP: the true cone ``arccos(cos eps1 cos eps2) <=
eps_max`` by default, or the disc ``eps1^2 + eps2^2 <= eps_max^2`` of eq 10.24 (inside the
cone) to reproduce the dissertation.

The shared frame, the result :class:`~magsus.inverse.skid.SkidSolution` and the map of ``i'i``
over a grid of skid angles (:func:`~magsus.inverse.skid_map.skid_map`, Figures 10.3-10.4) are in
:mod:`magsus.inverse.skid`.
"""

from __future__ import annotations

import numpy as np

from magsus.errors import ConfigError
from magsus.inverse.skid import (
    DEFAULT_RANK_RTOL,
    NoSkidBatch,
    SkidSolution,
    _check_BD,
    _reason,
    _solution,
    no_skid_batch,
    skid_direction,
    unit_vectors,
)

CONES = ("true", "disc")
"""Shapes of the skid limit: "true", the cone ``arccos(cos eps1 cos eps2) <= eps_max`` (the
angle between the seed and the force, the one reported); "disc", eq 10.24's
``eps1^2 + eps2^2 <= eps_max^2`` (inside the cone, touching it on the axes), to reproduce the
dissertation."""


def _inside(e1, e2, emax: float, cone: str):
    if cone == "disc":
        return e1**2 + e2**2 <= emax**2 * (1 + 1e-12)
    return np.cos(e1) * np.cos(e2) >= np.cos(emax) * (1 - 1e-15)


def _onto_cone(x: np.ndarray, emax: float, cone: str) -> np.ndarray:
    """``x`` pulled back along its ray onto the limit when it lies beyond it."""
    if _inside(x[0], x[1], emax, cone):
        return x
    if cone == "disc":
        return x * emax / np.hypot(*x)
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _inside(mid * x[0], mid * x[1], emax, cone) else (lo, mid)
    return lo * x


def _constraint(emax: float, cone: str) -> dict:
    if cone == "disc":
        return {
            "type": "ineq",
            "fun": lambda x: emax**2 - x[0] ** 2 - x[1] ** 2,
            "jac": lambda x: np.array([-2 * x[0], -2 * x[1]]),
        }
    c = np.cos(emax)
    return {
        "type": "ineq",
        "fun": lambda x: np.cos(x[0]) * np.cos(x[1]) - c,
        "jac": lambda x: np.array([-np.sin(x[0]) * np.cos(x[1]), -np.cos(x[0]) * np.sin(x[1])]),
    }


def limited_skid(
    B: np.ndarray,
    D: np.ndarray,
    gamma: float,
    f_d: np.ndarray,
    eps_max_deg: float = 20.0,
    alpha_min: float = 0.0,
    grid_step_deg: float | None = None,
    refine: bool = True,
    rank_rtol: float = DEFAULT_RANK_RTOL,
    cone: str = "true",
) -> SkidSolution:
    """Most economical seed orientation within a skid cone (eqs 10.17-10.24).

    The seed is held at ``m = -gamma f_hat(eps1, eps2)`` (eq 10.22) and for every orientation
    the currents solve eq 10.23 with ``alpha = max(alpha_opt, alpha_min)``.  The cost ``i'i``
    is evaluated on a square grid of step ``grid_step_deg`` masked to the skid limit (``cone``
    "true": the angle between the seed and the force, ``arccos(cos eps1 cos eps2)``, at most
    ``eps_max``; "disc": eq 10.24, ``eps1^2 + eps2^2 <= eps_max^2``); the best few grid minima
    are then refined by SLSQP with that constraint and the cheapest result is returned. Its
    ``skid_angle_deg`` is the angle the limit constrains.

    Parameters
    ----------
    B, D, gamma, f_d : as in :func:`no_skid`.
    eps_max_deg : float
        Largest allowed skid angle, degrees (0 < eps_max < 90).
    grid_step_deg : float, optional
        Grid spacing in degrees (default 0.5, or a quarter of ``eps_max`` for a cone narrower
        than 2 degrees).
    refine : bool
        Refine by a local optimizer (SLSQP); otherwise return the best grid point.
    cone : {"true", "disc"}
        The shape of the limit (:data:`CONES`).
    """
    B, D = _check_BD(B, D)
    f = unit_vectors(f_d, "force direction")
    if cone not in CONES:
        raise ConfigError(f"cone must be 'true' or 'disc', got {cone!r}", param="cone")
    if not (0 < eps_max_deg < 90):
        raise ConfigError(f"skid half-angle must be in (0, 90) degrees, got {eps_max_deg}")
    if grid_step_deg is None:
        grid_step_deg = min(0.5, 0.25 * eps_max_deg)
    if not (0 < grid_step_deg <= eps_max_deg):
        raise ConfigError(
            f"grid step must be in (0, eps_max = {eps_max_deg:g}] degrees, got {grid_step_deg}"
        )
    emax = np.radians(eps_max_deg)
    m = int(np.ceil(eps_max_deg / grid_step_deg))
    g = np.radians(np.arange(-m, m + 1) * grid_step_deg)
    E1, E2 = np.meshgrid(g, g, indexing="ij")
    inside = _inside(E1, E2, emax, cone)
    e1, e2 = E1[inside], E2[inside]
    fh = skid_direction(f, e1, e2)
    r = no_skid_batch(B, D, gamma, f, fhat=fh, alpha_min=alpha_min, rank_rtol=rank_rtol)
    cost = r.cost
    if not np.any(np.isfinite(cost)):
        return _solution(
            "limited",
            r,
            0,
            B,
            f,
            fh[0],
            (0.0, 0.0),
            reason="no orientation in the skid cone gives an aligned solution",
        )
    best = (float(e1[np.argmin(cost)]), float(e2[np.argmin(cost)]))

    def solve1(x: np.ndarray) -> NoSkidBatch:
        fh1 = skid_direction(f, x[0], x[1])
        return no_skid_batch(
            B[None],
            D[None],
            gamma,
            f[None],
            fhat=fh1[None],
            alpha_min=alpha_min,
            rank_rtol=rank_rtol,
        )

    def obj(x: np.ndarray) -> float:
        c = float(solve1(x).cost[0])
        return c if np.isfinite(c) else 1e300

    cands = [np.array(best)]
    if refine:
        from scipy.optimize import minimize

        order = np.argsort(cost)
        starts: list[np.ndarray] = []
        sep = np.radians(2.0)
        for k in order[:2000]:
            x = np.array([e1[k], e2[k]])
            if all(np.hypot(*(x - s)) > sep for s in starts):
                starts.append(x)
            if len(starts) >= 4:
                break
        cons = (_constraint(emax, cone),)
        scale = cost.min()
        for x0 in starts:
            with np.errstate(all="ignore"):
                res = minimize(
                    lambda x: obj(x) / scale,
                    x0,
                    method="SLSQP",
                    constraints=cons,
                    bounds=[(-emax, emax)] * 2,
                    options={"ftol": 1e-12, "maxiter": 200, "eps": 1e-7},
                )
            x = np.asarray(res.x, float)
            if not np.all(np.isfinite(x)):
                continue
            cands.append(_onto_cone(x, emax, cone))
    costs = [obj(x) for x in cands]
    xb = cands[int(np.argmin(costs))]
    rb = solve1(xb)
    fhb = skid_direction(f, xb[0], xb[1])
    st = str(rb.status[0])
    reason = (
        "cheapest orientation in the skid cone "
        f"(eps1, eps2) = ({np.degrees(xb[0]):.3f}, {np.degrees(xb[1]):.3f}) deg; "
        + (_reason(st, float(rb.alpha[0]), int(rb.rank[0]), "limited") or "G nonsingular there")
    )
    return _solution(
        "limited",
        rb,
        0,
        B,
        f,
        fhb,
        (float(np.degrees(xb[0])), float(np.degrees(xb[1]))),
        reason=reason,
    )
