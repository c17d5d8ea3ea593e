"""Saturation of the direct-optimal current law (Meeker 1996, sections 9.2-9.4): the onset.

* :func:`saturation_onset`: the force magnitude, per force direction, at which the
  *unsaturated* direct-optimal law (eq. 7.2) first drives some stator section (pole leg, back
  iron, journal: V_s of eq. 8.16) to the saturation flux density; exact event location on the
  continuation, then the worst direction by a bounded scalar minimization.
* :func:`nsns_bias_law`: the standard NSNS bias linearization of a symmetric bearing with an
  even number of poles, the baseline of section 9.2 (f_max = 1 with full back iron).

Hard saturation (section 9.4, eqs. 9.21-9.28: the flux limits as inequality constraints,
traced by an active-set predictor-corrector) is in :mod:`magsus.inverse.hard_saturation`; the
independent SLSQP cross-checks (the direct law for one force, the onset, hard limits, the
maximum load) in :mod:`magsus.inverse.saturation_slsqp`; smooth saturation with nonlinear B-H
curves (section 9.3) in :mod:`magsus.inverse.smooth_saturation`. The public names of the first
two are re-exported here for the importers that name this module.

Units: non-dimensional as in App A (b/b_sat, currents mu0 N i/(g_o b_sat), forces
mu0 f/(a b_sat^2)).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.direct import _newton, trace_rays
from magsus.inverse.direct_problem import _as_problem, _check_bias, _problem_scales, kkt_matrix
from magsus.inverse.hard_saturation import HardPath, trace_hard
from magsus.inverse.saturation_slsqp import (
    direct_slsqp,
    hard_slsqp,
    max_load_slsqp,
    saturation_onset_slsqp,
)
from magsus.results import Serializable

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
    :func:`magsus.inverse.direct_problem._problem_scales` with the flux relative to ``b_sat``
    (so its tolerances are unit-free).  A ray
    whose continuation stopped (KKT matrix singular, Newton failure) before reaching
    ``b_sat`` has no known onset: that raises :class:`InfeasibleError` naming the direction
    instead of silently leaving the ray out of the worst case (which would not be
    conservative).
    """
    k, n, _ = M.shape
    grid = np.arange(0.0, s_max + 0.5 * ds, ds)
    path = trace_rays(M, i_o, D, grid, Q)
    g = _peak(Vs, path.currents, b_sat)  # (m, p)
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
                f"b_sat = {b_sat:g} ({path.message[r]})"
            )
    if not has.any():
        return force, section, path
    idx = np.flatnonzero(has)
    q = np.argmax(hit[idx], axis=1)
    if np.any(q == 0):
        raise InfeasibleError(
            "the bias currents alone already saturate the stator (|V_s i_o| >= b_sat)"
        )
    # non-dimensional problem: i = c i~, lambda = (qw/mm) lambda~, f = mm c^2 f~
    mm, c, qw = _problem_scales(M, i_o, Q)
    fs = mm * c * c
    Mt, it_o, Qt, bt = M / mm, i_o / c, Q / qw, b_sat / c
    lo = grid[q - 1] / fs
    hi = grid[q] / fs
    glo = g[idx, q - 1] / b_sat  # event function relative to b_sat
    ghi = g[idx, q] / b_sat
    xlo = np.concatenate(
        [path.currents[idx, q - 1] / c, path.multipliers[idx, q - 1] * (mm / qw)], axis=1
    )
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
        xc, res, _, conv = _newton(
            Mt, it_o, Qt, xp, st[:, None] * Dd, n, 1e-13 * max(1.0, float(st.max())), 20
        )
        if not conv.all():
            bad = int(np.flatnonzero(~conv)[0])
            raise InfeasibleError(
                f"Newton failed while locating the saturation onset in the force direction "
                f"{_direction_label(Dd[bad])} near |f| = {st[bad] * fs:.6g}"
            )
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


def saturation_onset(
    M,
    i_o,
    Vs,
    n_dir: int = 72,
    Q=None,
    *,
    b_sat: float = 1.0,
    s_max: float = 2.0,
    ds: float = 0.02,
    refine: bool = True,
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
        Stator flux map (flux density per current), e.g.
        ``magsus.actuators.stator.stator_flux_map``.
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
        r = minimize_scalar(
            fs, bounds=(th[j] - dt, th[j] + dt), method="bounded", options={"xatol": 1e-9}
        )
        if r.fun < worst:
            worst, wdir = float(r.fun), np.array([np.cos(r.x), np.sin(r.x)])
        info["refine_evaluations"] = int(r.nfev)
    info["worst_angle_deg"] = float(np.degrees(np.arctan2(wdir[1], wdir[0])))
    return SaturationOnset(D, force, section, worst, wdir, "continuation", info)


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
