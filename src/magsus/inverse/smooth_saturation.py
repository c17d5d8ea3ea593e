"""Smooth saturation of the direct-optimal current law (Meeker 1996, section 9.3).

The extended formulation of eqs. 9.12-9.20: the magnetic-circuit state and the nonlinear
B-H relations of the iron enter as unknowns and equality constraints beside the force
constraints, and the minimum-power currents are continued in the force by
:func:`trace_smooth`.  Two actuators are modelled: the 2-horseshoe example of section 9.3
(:class:`HorseshoePair`, SI units: A, T, A/m, N) and an n-pole radial bearing with iron in
every pole leg, back-iron and journal section
(:class:`~magsus.inverse.saturating_bearing.SaturatingBearing`, non-dimensional as in App A).
B-H curves: :func:`bh_silicon_iron` (the dissertation's silicon iron) and :func:`bh_linear`.

Hard flux limits (section 9.4) are in :mod:`magsus.inverse.hard_saturation` and the
saturation onset of the unsaturated law (section 9.2) in :mod:`magsus.inverse.saturation`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.results import Result

__all__ = [
    "bh_silicon_iron",
    "bh_linear",
    "HorseshoePair",
    "SmoothPath",
    "trace_smooth",
]


def bh_silicon_iron(h):
    """Approximate silicon-iron virgin curve of eq. 9.14, b [T] for h [A/m].

    ``b = -0.15 tanh(0.05 h) + 1.8 tanh(0.005 h) + mu0 h``.  Returns (b, db/dh, d2b/dh2).
    """
    from magsus.constants import MU0

    h = np.asarray(h, float)
    t1, t2 = np.tanh(0.05 * h), np.tanh(0.005 * h)
    s1, s2 = 1 - t1**2, 1 - t2**2
    b = -0.15 * t1 + 1.8 * t2 + MU0 * h
    db = -0.0075 * s1 + 0.009 * s2 + MU0
    d2b = 0.00075 * s1 * t1 - 0.00009 * s2 * t2
    return b, db, d2b


def bh_linear(mu_r: float):
    """A linear B-H relation ``b = mu_r mu0 h`` with the same (b, db/dh, d2b/dh2) interface."""
    from magsus.constants import MU0

    def bh(h):
        h = np.asarray(h, float)
        return mu_r * MU0 * h, np.full(h.shape, mu_r * MU0), np.zeros(h.shape)

    return bh


@dataclass(frozen=True)
class HorseshoePair:
    """The 2-horseshoe saturating actuator of section 9.3.1 (Figure 9.9), SI units.

    Variables ``y = (i1, i2, b1, b2, h1, h2)`` (A, T, A/m) with the constraints

        h_j l + b_j 2 g_o / mu0 - N i_j = 0            (eqs. 9.15-9.16)
        b_j - BH[h_j] = 0                              (eqs. 9.17-9.18)
        cos(theta) (2 a / mu0) (b1^2 - b2^2) - f = 0   (eq. 9.19)

    and the cost ``(i - i_o)'(i - i_o)`` (eq. 9.12), ``i_o = 0.25 (2 g_o b_sat/(mu0 N)) (1, 1)``
    (eq. 9.20).  Defaults are the values printed in section 9.3.1.
    """

    area: float = 1e-4  # m^2
    turns: float = 100.0
    gap: float = 0.4e-3  # m
    length: float = 0.10  # m, iron path length per horseshoe
    theta: float = np.pi / 8
    b_sat: float = 1.65  # T
    bias_fraction: float = 0.25
    bh: Any = bh_silicon_iron

    k = 1
    n_currents = 2

    def __post_init__(self):
        for name in ("area", "turns", "gap", "length", "b_sat", "bias_fraction"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ConfigError(f"HorseshoePair.{name} must be positive and finite (got {v!r})")

    @property
    def cost_weight(self) -> np.ndarray:
        """Diagonal of the cost weight on y: (i - i_o)'(i - i_o) / i_o^2 (scaled eq. 9.12)."""
        return np.array([1.0, 1.0, 0, 0, 0, 0]) / self.bias_current**2

    @property
    def y_target(self) -> np.ndarray:
        return np.array([self.bias_current] * 2 + [0.0] * 4)

    @property
    def scales(self) -> np.ndarray:
        """Typical sizes of (i, b, h): A, T, A/m (for conditioning measures)."""
        return self._scales

    def force_jacobian(self) -> np.ndarray:
        """d constraints / d f (scaled), shape (5, 1)."""
        return self.force_ds()[:, None]

    def initial_state(self) -> np.ndarray:
        """y at f = 0: i = i_o and (b, h) from :meth:`bias_state`."""
        b, h, _ = self.bias_state()
        io = self.bias_current
        return np.array([io, io, b, b, h, h])

    @property
    def bias_current(self) -> float:
        """i_o of eq. 9.20, A."""
        from magsus.constants import MU0

        return self.bias_fraction * 2 * self.gap * self.b_sat / (MU0 * self.turns)

    # scaled variables: i / I_ref, b / 1 T, h / H_ref; constraints scaled to O(1)
    @property
    def _scales(self):
        return np.array([self.bias_current] * 2 + [1.0, 1.0] + [1000.0, 1000.0])

    def constraints(self, y, f):
        """Constraint values (scaled), y in SI."""
        from magsus.constants import MU0

        f = float(np.asarray(f).reshape(-1)[0])
        i, b, h = y[0:2], y[2:4], y[4:6]
        Ni = self.turns * self.bias_current
        bh = self.bh(h)[0]
        c_circ = (h * self.length + b * 2 * self.gap / MU0 - self.turns * i) / Ni
        c_bh = b - bh
        c_f = (np.cos(self.theta) * 2 * self.area / MU0 * (b[0] ** 2 - b[1] ** 2) - f) / 100.0
        return np.concatenate([c_circ, c_bh, [c_f]])

    def jacobian(self, y):
        """d constraints / d y (scaled constraints per SI variable), shape (5, 6)."""
        from magsus.constants import MU0

        b, h = y[2:4], y[4:6]
        Ni = self.turns * self.bias_current
        db = self.bh(h)[1]
        J = np.zeros((5, 6))
        for j in range(2):
            J[j, j] = -self.turns / Ni
            J[j, 2 + j] = 2 * self.gap / MU0 / Ni
            J[j, 4 + j] = self.length / Ni
            J[2 + j, 2 + j] = 1.0
            J[2 + j, 4 + j] = -db[j]
        kf = np.cos(self.theta) * 2 * self.area / MU0 / 100.0
        J[4, 2] = 2 * kf * b[0]
        J[4, 3] = -2 * kf * b[1]
        return J

    def hessian_sum(self, y, nu):
        """sum_m nu_m d2 c_m / dy2, shape (6, 6)."""
        from magsus.constants import MU0

        d2 = self.bh(y[4:6])[2]
        Hs = np.zeros((6, 6))
        Hs[4, 4] = -nu[2] * d2[0]
        Hs[5, 5] = -nu[3] * d2[1]
        kf = np.cos(self.theta) * 2 * self.area / MU0 / 100.0
        Hs[2, 2] = 2 * kf * nu[4]
        Hs[3, 3] = -2 * kf * nu[4]
        return Hs

    def force_ds(self):
        """d constraints / d f (scaled)."""
        return np.array([0, 0, 0, 0, -1.0 / 100.0])

    def bias_state(self, tol: float = 1e-13, max_iter: int = 50):
        """Circuit state (b, h) at i = i_o, f = 0 by Newton-Raphson on eqs. 9.15-9.18.

        Started from the linear estimate ``b = b_sat/4``, ``h = b_sat/(4 * 5000 mu0)`` of
        section 9.3.1.  Returns ``(b, h, iterations)``.
        """
        from magsus.constants import MU0

        io = self.bias_current
        b = self.b_sat * self.bias_fraction
        h = b / (5000 * MU0)
        Ni = self.turns * io
        for it in range(max_iter):
            bv, dbv, _ = self.bh(np.array([h]))
            F = np.array([(h * self.length + b * 2 * self.gap / MU0 - Ni) / Ni, b - bv[0]])
            if np.abs(F).max() < tol:
                return float(b), float(h), it
            J = np.array([[2 * self.gap / MU0 / Ni, self.length / Ni], [1.0, -dbv[0]]])
            db_, dh_ = np.linalg.solve(J, F)
            b, h = b - db_, h - dh_
        raise InfeasibleError("Newton-Raphson on the 2-horseshoe circuit did not converge")


@dataclass(frozen=True)
class SmoothPath(Result):
    """Direct-optimal currents with a nonlinear B-H curve along ``f = s d`` (section 9.3).

    Attributes
    ----------
    f : (p,) array
        Force magnitudes s (N for the 2-horseshoe example, non-dimensional for a bearing).
    direction : (k,) array
    y : (p, n_y) array
        Extended unknowns: currents first, then the circuit state (b, h or MMF).
    multipliers : (p, n_c) array
    residual : (p,) array
        Max-abs scaled KKT residual.
    min_curvature : (p,) array
        Smallest reduced-Hessian eigenvalue in scaled variables (> 0: strict local minimum).
    slope : (p, n_y) array
        dy/ds from the KKT tangent (eq. 9.13 differentiated).
    min_singular : (p,) array
        Relative smallest singular value of the (scaled) KKT matrix (0: singular).
    status : str
        One of :attr:`STATUSES`: "ok" (every requested force reached) or "singular" (Newton
        fails: the KKT system of eq. 9.13 is singular).
    message : str
        Where and why the path ended.
    """

    STATUSES = {
        "ok": "every requested force magnitude was reached",
        "singular": "Newton fails: the KKT system of eq. 9.13 is singular",
    }
    OK = frozenset({"ok"})

    f: np.ndarray
    y: np.ndarray
    multipliers: np.ndarray
    residual: np.ndarray
    min_curvature: np.ndarray
    slope: np.ndarray
    min_singular: np.ndarray
    n_currents: int = 2
    direction: np.ndarray = field(default_factory=lambda: np.ones(1))
    status: str = "ok"
    message: str = ""
    n_steps: int = 0

    @property
    def currents(self) -> np.ndarray:
        return self.y[:, : self.n_currents]


def _ext_F(P, y, nu, f):
    g = 2 * P.cost_weight * (y - P.y_target)
    return np.concatenate([g + P.jacobian(y).T @ nu, P.constraints(y, f)])


def _ext_J(P, y, nu):
    ny = y.size
    J = P.jacobian(y)
    nc = J.shape[0]
    K = np.zeros((ny + nc, ny + nc))
    K[:ny, :ny] = 2 * np.diag(P.cost_weight) + P.hessian_sum(y, nu)
    K[:ny, ny:] = J.T
    K[ny:, :ny] = J
    return K


def trace_smooth(
    P,
    f_out,
    direction=None,
    *,
    h0: float | None = None,
    h_max: float | None = None,
    h_min: float = 1e-10,
    tol: float = 1e-12,
    diagnostics: bool = True,
) -> SmoothPath:
    """Continue the KKT conditions of the extended problem of eq. 9.12 from f = 0 (eq. 9.13).

    Unknowns are the currents, the circuit state and one multiplier per constraint (eq. 9.13);
    the initial point is ``i = i_o`` with the circuit state solved by Newton-Raphson
    (``P.initial_state()``) and all multipliers 0.  Tangent predictor plus Newton corrector
    with adaptive steps, as in :func:`magsus.inverse.direct.trace_rays`.

    Parameters
    ----------
    P : HorseshoePair or SaturatingBearing
        An extended problem: ``constraints(y, f)``, ``jacobian(y)``, ``hessian_sum(y, nu)``,
        ``force_jacobian()`` (dc/df), ``cost_weight``, ``y_target``, ``scales``,
        ``n_currents``, ``k``, ``initial_state()``.
    f_out : (p,) array_like
        Increasing force magnitudes at which to store the solution; 0 prepended if absent.
    direction : (k,) array_like, optional
        Force direction (default ``[1]`` for k = 1).
    diagnostics : bool
        Compute the reduced curvature, tangent and KKT conditioning at the output points
        (NaN otherwise; two SVDs per point).
    """
    f_out = np.asarray(f_out, float).reshape(-1)
    if (
        f_out.size == 0
        or not np.all(np.isfinite(f_out))
        or np.any(np.diff(f_out) <= 0)
        or np.any(f_out < 0)
    ):
        raise ConfigError("f_out must be finite, increasing and >= 0")
    if f_out[0] != 0:
        f_out = np.concatenate([[0.0], f_out])
    d = np.ones(P.k) if direction is None else np.asarray(direction, float).reshape(-1)
    if d.size != P.k or not np.linalg.norm(d) > 0:
        raise ConfigError(f"direction must be a non-zero {P.k}-vector")
    d = d / np.linalg.norm(d)
    y0 = P.initial_state()
    ny = y0.size
    nc = P.constraints(y0, np.zeros(P.k)).size
    z = np.concatenate([y0, np.zeros(nc)])
    p = f_out.size
    Z = np.full((p, ny + nc), np.nan)
    RES = np.full(p, np.nan)
    CUR = np.full(p, np.nan)
    SLO = np.full((p, ny), np.nan)
    SIG = np.full(p, np.nan)
    rhs = np.concatenate([np.zeros(ny), -P.force_jacobian() @ d])
    S = np.concatenate([P.scales, np.ones(nc)])
    h_max = h_max or f_out[-1] / 20
    h = h0 or f_out[-1] / 80

    def resid(zz, s):
        return _ext_F(P, zz[:ny], zz[ny:], s * d)

    def curv(zz):
        K = _ext_J(P, zz[:ny], zz[ny:])
        J = P.jacobian(zz[:ny]) * P.scales[None, :]
        _, _, vt = np.linalg.svd(J)
        Zs = vt[J.shape[0] :].T
        A = P.scales[:, None] * K[:ny, :ny] * P.scales[None, :]
        return float(np.linalg.eigvalsh(Zs.T @ A @ Zs).min()) if Zs.shape[1] else np.inf

    def tangent(zz):
        K = _ext_J(P, zz[:ny], zz[ny:])
        sv = np.linalg.svd(K * S[None, :], compute_uv=False)
        return np.linalg.solve(K, rhs)[:ny], sv[-1] / sv[0]

    Z[0], RES[0] = z, np.abs(resid(z, 0.0)).max()
    if diagnostics:
        CUR[0] = curv(z)
        SLO[0], SIG[0] = tangent(z)
    s, q, steps = 0.0, 1, 0
    status, message = "ok", f"reached |f| = {f_out[-1]:.6g}"
    while q < p:
        step = min(h, f_out[q] - s)
        try:
            zt = z + step * np.linalg.solve(_ext_J(P, z[:ny], z[ny:]), rhs)
            ok = False
            for it in range(8):
                F = resid(zt, s + step)
                if np.abs(F).max() < tol:
                    ok = True
                    break
                zt = zt - np.linalg.solve(_ext_J(P, zt[:ny], zt[ny:]), F)
        except np.linalg.LinAlgError:
            ok, it = False, 99
        if not ok or it > 4 or not np.all(np.isfinite(zt)):
            if step > h_min:
                h = 0.5 * step
                continue
            status = "singular"
            message = f"Newton fails at |f| = {s:.6g} (KKT system of eq. 9.13 singular)"
            break
        z, s = zt, s + step
        steps += 1
        if it <= 2:
            h = min(1.6 * h, h_max)
        if s >= f_out[q] - 1e-12 * max(1.0, f_out[q]):
            s = float(f_out[q])
            Z[q], RES[q] = z, np.abs(resid(z, s)).max()
            if diagnostics:
                CUR[q] = curv(z)
                SLO[q], SIG[q] = tangent(z)
            q += 1
    return SmoothPath(
        f=f_out,
        y=Z[:, :ny],
        multipliers=Z[:, ny:],
        residual=RES,
        min_curvature=CUR,
        slope=SLO,
        min_singular=SIG,
        n_currents=P.n_currents,
        direction=d,
        status=status,
        message=message,
        n_steps=steps,
    )
