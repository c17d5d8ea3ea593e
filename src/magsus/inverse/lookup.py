"""Real-time direct-optimal inverse: a look-up table of force -> currents (Meeker 1996, ch 7).

Section 7 asks of a realizable inverse: currents equal to the bias at zero force, continuous in
the force, and quick to evaluate ("an inverse computed off-line and stored in a look-up table
for real-time use").  The exact direct-optimal map (eq. 7.2, by continuation, optionally with
hard flux limits, eq. 9.21) is tabulated on a polar grid (force magnitude s, direction theta)
for k = 2, or a spherical grid (s, polar angle, azimuth) for k = 3, and evaluated by
multilinear interpolation:

* at s = 0 every grid node holds i_o exactly, so the table returns the exact bias currents at
  zero force for any direction;
* multilinear interpolation of node values is continuous (the angle is periodic, and the
  spherical poles hold one value for all azimuths);
* :meth:`ForceTable.check` measures the maximum current error against the exact continuation
  at random forces, reported with the table.

Two evaluation paths: :meth:`ForceTable.__call__` for a batch of forces (numpy, vectorized)
and :meth:`ForceTable.single` for one force (pure Python floats, no numpy overhead).

Units: those of the tabulated problem (non-dimensional for the App A bearing).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.direct import trace_rays
from magsus.inverse.direct_problem import _as_problem, _check_bias
from magsus.results import Serializable

__all__ = ["ForceTable", "build_table", "table_error"]


@dataclass(frozen=True)
class ForceTable(Serializable):
    """Tabulated force -> current map on a polar (k = 2) or spherical (k = 3) grid.

    Attributes
    ----------
    s : (ns,) array
        Uniform force magnitudes, s[0] = 0, s[-1] = s_max.
    angles : tuple of arrays
        k = 2: (theta,) uniform on [0, 2 pi) (periodic); k = 3: (polar on [0, pi] uniform,
        azimuth on [0, 2 pi) periodic).
    currents : array
        k = 2: (n_theta, ns, n); k = 3: (n_polar, n_azimuth, ns, n).
    bias : (n,) array
    error : dict
        Result of :meth:`check` when built by :func:`build_table` (max abs error, relative
        to the largest bias current, number of check points).
    """

    s: np.ndarray
    angles: tuple[np.ndarray, ...]
    currents: np.ndarray
    bias: np.ndarray
    error: dict[str, Any] = field(default_factory=dict)
    saturation: str = "none"

    # the JSON summarises the grid (sizes) instead of holding the tabulated currents
    _json_exclude = ("s", "angles", "currents")
    _json_extra = ("k", "s_max", "n_s", "n_angles")

    def __post_init__(self):
        k = len(self.angles) + 1
        n = self.bias.size
        object.__setattr__(self, "_k", k)
        object.__setattr__(self, "_n", n)
        object.__setattr__(self, "_smax", float(self.s[-1]))
        object.__setattr__(self, "_ns", int(self.s.size))
        if k == 2:
            nt = self.angles[0].size
            flat = np.ascontiguousarray(self.currents.reshape(nt * self.s.size, n))
            object.__setattr__(self, "_flat", flat)
            object.__setattr__(self, "_rows", [tuple(map(float, r)) for r in flat])
            object.__setattr__(self, "_nt", nt)
            T = self.currents
            T1 = np.roll(T, -1, axis=0)  # theta + 1 (periodic)
            A = T[:, :-1]
            dS = T[:, 1:] - T[:, :-1]
            dT = T1[:, :-1] - T[:, :-1]
            dST = T1[:, 1:] - T1[:, :-1] - dS
            coef = np.zeros((nt, self.s.size, 4, n))
            coef[:, :-1] = np.stack([A, dS, dT, dST], axis=2)
            coef[:, -1, 0] = T[:, -1]  # never indexed (i0 <= ns - 2)
            object.__setattr__(
                self, "_coef", np.ascontiguousarray(coef.reshape(nt * self.s.size, 4, n))
            )

    @property
    def k(self) -> int:
        return self._k

    @property
    def s_max(self) -> float:
        return self._smax

    @property
    def n_s(self) -> int:
        """Number of force magnitudes of the grid."""
        return int(self.s.size)

    @property
    def n_angles(self) -> list[int]:
        """Number of grid angles per angle axis (theta; or polar, azimuth)."""
        return [int(a.size) for a in self.angles]

    # -------------------------------------------------------------- batch path
    def __call__(self, f) -> np.ndarray:
        """Currents for forces ``f`` of shape (..., k) (vectorized).

        Raises ConfigError for forces outside the table (|f| > s_max) or non-finite input.
        """
        f = np.asarray(f, float)
        if f.shape[-1:] != (self.k,):
            raise ConfigError(f"forces must have {self.k} components; got shape {f.shape}")
        flat = f.reshape(-1, self.k)
        if self.k == 2:
            out = self._eval2(flat[:, 0], flat[:, 1])
        else:
            out = self._eval3(flat)
        return out.reshape(f.shape[:-1] + (self._n,))

    def _eval2(self, f1, f2, chunk: int = 1 << 15):
        s = np.hypot(f1, f2)
        if not np.all(s <= self._smax * (1 + 1e-12)):
            bad = s[~(s <= self._smax * (1 + 1e-12))]
            raise ConfigError(
                f"force magnitude {float(bad[0]):.6g} outside the table "
                f"(|f| <= {self._smax:.6g}) or not finite"
            )
        ns, nt, n = self._ns, self._nt, self._n
        out = np.empty((s.size, n))
        C = self._coef  # (nt*ns, 4, n)
        cs = (ns - 1) / self._smax
        ct = nt / (2 * np.pi)
        for a in range(0, s.size, chunk):
            b = min(a + chunk, s.size)
            us = s[a:b] * cs
            i0 = np.minimum(us.astype(np.intp), ns - 2)
            ws = us - i0
            ut = np.arctan2(f2[a:b], f1[a:b]) * ct
            ut += nt * (ut < 0)
            j0 = ut.astype(np.intp)
            wt = ut - j0
            j0 %= nt
            c = C[j0 * ns + i0]  # (m, 4, n): one contiguous gather
            o = out[a:b]
            np.multiply(c[:, 1], ws[:, None], out=o)
            o += c[:, 0]
            o += c[:, 2] * wt[:, None]
            o += c[:, 3] * (ws * wt)[:, None]
        return out

    def _eval3(self, f):
        s = np.linalg.norm(f, axis=1)
        if not np.all(s <= self._smax * (1 + 1e-12)):
            raise ConfigError(
                f"force magnitude outside the table (|f| <= {self._smax:.6g}) or not finite"
            )
        pol, azi = self.angles
        npol, naz = pol.size, azi.size
        ns = self._ns
        us = s * ((ns - 1) / self._smax)
        i0 = np.minimum(us.astype(np.intp), ns - 2)
        ws = (us - i0)[:, None]
        with np.errstate(invalid="ignore", divide="ignore"):
            ct = np.where(s > 0, f[:, 2] / np.where(s > 0, s, 1), 1.0)
        th = np.arccos(np.clip(ct, -1, 1))
        up = th * ((npol - 1) / np.pi)
        p0 = np.minimum(up.astype(np.intp), npol - 2)
        wp = (up - p0)[:, None]
        ua = np.arctan2(f[:, 1], f[:, 0]) * (naz / (2 * np.pi))
        ua = np.where(ua < 0, ua + naz, ua)
        a0 = ua.astype(np.intp)
        wa = (ua - a0)[:, None]
        a0 = np.where(a0 >= naz, a0 - naz, a0)
        a1 = np.where(a0 + 1 >= naz, 0, a0 + 1)
        T = self.currents
        out = 0.0
        for pp, wpp in ((p0, 1 - wp), (p0 + 1, wp)):
            for aa, waa in ((a0, 1 - wa), (a1, wa)):
                for ii, wii in ((i0, 1 - ws), (i0 + 1, ws)):
                    out = out + (wpp * waa * wii) * T[pp, aa, ii]
        return out

    # ------------------------------------------------------------- single path
    def single(self, f1: float, f2: float) -> list[float]:
        """Currents for one force (k = 2) in pure Python (the real-time single-call path).

        Same interpolation as the batch path; returns a list of n floats.
        """
        if self._k != 2:
            raise ConfigError("single() is the k = 2 fast path; use the batch call for k = 3")
        s = math.hypot(f1, f2)
        if not s <= self._smax * (1 + 1e-12):
            raise ConfigError(
                f"force magnitude {s:.6g} outside the table (|f| <= {self._smax:.6g}) or not finite"
            )
        ns, nt = self._ns, self._nt
        us = s * (ns - 1) / self._smax
        i0 = int(us)
        if i0 > ns - 2:
            i0 = ns - 2
        ws = us - i0
        ut = math.atan2(f2, f1) * nt / (2 * math.pi)
        if ut < 0:
            ut += nt
        j0 = int(ut)
        wt = ut - j0
        if j0 >= nt:
            j0 -= nt
        j1 = j0 + 1 if j0 + 1 < nt else 0
        R = self._rows
        a, a1, b, b1 = R[j0 * ns + i0], R[j0 * ns + i0 + 1], R[j1 * ns + i0], R[j1 * ns + i0 + 1]
        w00 = (1 - wt) * (1 - ws)
        w01 = (1 - wt) * ws
        w10 = wt * (1 - ws)
        w11 = wt * ws
        return [w00 * p + w01 * q + w10 * r + w11 * t for p, q, r, t in zip(a, a1, b, b1)]


def _grid_dirs(k, n_theta, n_polar):
    if k == 2:
        th = 2 * np.pi * np.arange(n_theta) / n_theta
        return (th,), np.stack([np.cos(th), np.sin(th)], axis=1)
    pol = np.linspace(0, np.pi, n_polar)
    azi = 2 * np.pi * np.arange(n_theta) / n_theta
    P, A = np.meshgrid(pol, azi, indexing="ij")
    D = np.stack([np.sin(P) * np.cos(A), np.sin(P) * np.sin(A), np.cos(P)], axis=-1)
    return (pol, azi), D.reshape(-1, 3)


def _exact(M, i_o, Q, D, s_grid, C=None, b_sat=1.0, smooth=None):
    """Exact currents (m, p, n) on rays D at magnitudes s_grid."""
    if smooth is not None:
        from magsus.inverse.smooth_saturation import trace_smooth

        out = []
        for d in D:
            sp = trace_smooth(smooth, s_grid, d, diagnostics=False)
            if not sp.ok:
                raise InfeasibleError("cannot tabulate the smooth-saturation law: " + sp.message)
            out.append(sp.currents)
        return np.stack(out)
    if C is None:
        path = trace_rays(M, i_o, D, s_grid, Q)
        if not path.ok:
            bad = [m for st, m in zip(path.status, path.message) if st != "ok"]
            raise InfeasibleError("cannot tabulate the direct-optimal law: " + bad[0])
        return path.currents
    from magsus.inverse.hard_saturation import trace_hard

    out = []
    for d in D:
        hp = trace_hard(M, i_o, C, d, s_grid, Q, b_sat=b_sat)
        if not hp.ok:
            raise InfeasibleError("cannot tabulate the saturating law: " + hp.message)
        out.append(hp.currents)
    return np.stack(out)


def build_table(
    M,
    i_o,
    s_max: float,
    Q=None,
    *,
    n_s: int = 101,
    n_theta: int = 360,
    n_polar: int = 61,
    C=None,
    b_sat: float = 1.0,
    n_check: int = 200,
    rng=0,
    smooth=None,
    symmetry=None,
) -> ForceTable:
    """Tabulate the direct-optimal inverse (eq. 7.2 or, with flux rows ``C``, eq. 9.21).

    Parameters
    ----------
    M : (k, n, n) array_like, k = 2 or 3
    i_o : (n,) array_like
    s_max : float
        Largest tabulated force magnitude.
    n_s, n_theta, n_polar : int
        Grid sizes (uniform in s; theta / azimuth periodic; polar angle incl. both poles).
    C : (r, n) array_like, optional
        Flux-density rows for hard saturation limits ``|C i| <= b_sat`` (section 9.4).
    smooth : SaturatingBearing, optional
        Tabulate the smooth-saturation law of this extended problem (section 9.3) instead.
    symmetry : (T, m), optional
        k = 2 only: rotating the force by 2 pi / m maps the optimal currents by the n x n
        matrix T, ``i[R f] = T i[f]`` (e.g. T = -(cyclic shift), m = n for an NSNS-biased
        symmetric bearing).  Verified here (``T i_o = i_o``, ``T' M_j T = sum_l R_jl M_l``,
        flux rows mapped onto flux rows); only the first of m sectors is then traced and
        the others are filled by T, so ``n_theta`` must be a multiple of m.
    n_check : int
        Random forces (uniform in the disc/ball) at which the table is compared with the exact
        continuation; the result goes into ``ForceTable.error``.

    Returns
    -------
    ForceTable
    """
    M, i_o, Q = _as_problem(M, i_o, Q)
    _check_bias(M, i_o)
    k = M.shape[0]
    if k not in (2, 3):
        raise ConfigError(
            f"look-up tables are implemented for k = 2 (polar) and k = 3 (spherical), not k = {k}"
        )
    if not (np.isfinite(s_max) and s_max > 0):
        raise ConfigError("s_max must be finite and > 0")
    if n_s < 2 or n_theta < 3 or (k == 3 and n_polar < 3):
        raise ConfigError("table grid too small (n_s >= 2, n_theta >= 3, n_polar >= 3)")
    s = np.linspace(0.0, s_max, n_s)
    angles, D = _grid_dirs(k, n_theta, n_polar)
    n = i_o.size
    if symmetry is not None:
        T, m = _check_symmetry(symmetry, M, i_o, Q, C, k, n_theta)
        per = n_theta // m
        first = _exact(M, i_o, Q, D[:per], s, C, b_sat, smooth)  # (per, ns, n)
        blocks = [first]
        for _ in range(m - 1):
            blocks.append(blocks[-1] @ T.T)
        cur = np.concatenate(blocks, axis=0)
    else:
        cur = _exact(M, i_o, Q, D, s, C, b_sat, smooth)  # (m, ns, n)
    if k == 2:
        cur = cur.reshape(n_theta, n_s, n)
    else:
        cur = cur.reshape(n_polar, n_theta, n_s, n)
    kind = "smooth" if smooth is not None else ("none" if C is None else "hard")
    table = ForceTable(s, angles, cur, i_o.copy(), saturation=kind)
    err = (
        table_error(table, M, i_o, Q, n_check=n_check, rng=rng, C=C, b_sat=b_sat, smooth=smooth)
        if n_check
        else {}
    )
    return ForceTable(s, angles, cur, i_o.copy(), err, kind)


def _check_symmetry(symmetry, M, i_o, Q, C, k, n_theta):
    """Validate a sector symmetry (T, m) for :func:`build_table`."""
    try:
        T, m = symmetry
        T = np.asarray(T, float)
        m = int(m)
    except (TypeError, ValueError):
        raise ConfigError("symmetry must be a pair (T, m)") from None
    n = i_o.size
    if k != 2:
        raise ConfigError("sector symmetry is implemented for k = 2 tables")
    if T.shape != (n, n) or m < 1 or n_theta % m:
        raise ConfigError(
            f"symmetry needs an {n}x{n} T and n_theta divisible by m (n_theta = {n_theta}, m = {m})"
        )
    a = 2 * np.pi / m
    R = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    scale = max(1.0, float(np.abs(M).max()))
    ok = (
        np.abs(T @ i_o - i_o).max() < 1e-12 * max(1.0, np.abs(i_o).max())
        and np.abs(np.einsum("ai,jab,bk->jik", T, M, T) - np.einsum("jl,lab->jab", R, M)).max()
        < 1e-10 * scale
        and np.abs(T.T @ Q @ T - Q).max() < 1e-12 * max(1.0, np.abs(Q).max())
    )
    if ok and C is not None:
        Cn = np.atleast_2d(np.asarray(C, float))
        CT = Cn @ T
        for row in CT:
            if not np.any(
                np.all(np.abs(Cn - row) < 1e-10, axis=1) | np.all(np.abs(Cn + row) < 1e-10, axis=1)
            ):
                ok = False
                break
    if not ok:
        raise ConfigError(
            "the given symmetry (T, m) is not a symmetry of this problem "
            "(needs T i_o = i_o, T'M_jT = rotated M, T'QT = Q, T maps the "
            "flux rows onto themselves)"
        )
    return T, m


def table_error(
    table: ForceTable,
    M,
    i_o,
    Q=None,
    *,
    n_check: int = 200,
    rng=0,
    C=None,
    b_sat: float = 1.0,
    smooth=None,
) -> dict[str, Any]:
    """Max current error of the table against the exact continuation at random forces.

    The check forces are uniform in the disc (ball) of radius ``s_max``; the exact currents
    come from fresh continuations along each check direction.  Returns a dict with
    ``max_abs_error``, ``relative_to_bias`` (divided by max |i_o|), ``n_points`` and the force
    of the worst point.

    The exact law is the direct-optimal inverse of Meeker (1996) eq. 7.2
    (:func:`magsus.inverse.direct.trace_rays`), with hard flux limits eq. 9.21
    (:func:`magsus.inverse.hard_saturation.trace_hard`) when ``C`` is given, or the smooth
    saturation law of section 9.3 (:func:`magsus.inverse.smooth_saturation.trace_smooth`)
    when ``smooth`` is given. Pass the same problem the table was built from
    (:func:`build_table`); this is not checked.

    Units: those of the tabulated problem (non-dimensional for the Meeker App. A bearing:
    currents in g_o b_sat/(mu0 N), flux density in b_sat, forces in a b_sat^2/mu0).

    Parameters
    ----------
    table : ForceTable
        The table under test (its ``s_max`` sets the radius of the check forces).
    M : (k, n, n) array_like
        Force matrices, ``f_j = i' M_j i`` (eq. 3.15), force per current^2.
    i_o : (n,) array_like
        Bias currents, current units (also the scale of ``relative_to_bias``).
    Q : (n, n) array_like, optional
        Cost weight of eq. 7.2 (default I).
    n_check : int
        Number of random check forces.
    rng : int or numpy.random.Generator
        Seed of the check forces (default 0: reproducible).
    C : (r, n) array_like, optional
        Flux-density rows of the hard limits ``|C i| <= b_sat`` (eq. 9.21), flux density per
        current.
    b_sat : float
        Saturation flux density (1 in App.-A units).
    smooth : HorseshoePair or SaturatingBearing, optional
        Extended smooth-saturation problem (section 9.3); takes precedence over ``C``.

    Returns
    -------
    dict
        ``max_abs_error`` (largest over the check forces of the largest per-coil
        ``|i_table - i_exact|``, current units), ``relative_to_bias`` (that over
        ``max |i_o|``; inf/NaN for a zero bias), ``n_points`` and ``worst_force`` (k-list,
        force units).

    Raises
    ------
    ConfigError
        Malformed ``M``, ``i_o`` or ``Q``.
    InfeasibleError
        A continuation of the exact law failed.
    """
    M, i_o, Q = _as_problem(M, i_o, Q)
    gen = np.random.default_rng(rng)
    k = M.shape[0]
    D = gen.normal(size=(n_check, k))
    D /= np.linalg.norm(D, axis=1)[:, None]
    r = table.s_max * gen.uniform(0, 1, n_check) ** (1.0 / k)
    r = np.sort(r)
    grid = np.unique(r)
    if smooth is not None or C is not None:  # one magnitude per direction: cheap rays
        exact = np.stack(
            [_exact(M, i_o, Q, D[j : j + 1], [r[j]], C, b_sat, smooth)[0] for j in range(n_check)]
        )
        ex = exact[:, -1]
        got = table(r[:, None] * D)
        e = np.abs(got - ex).max(axis=1)
        j = int(np.argmax(e))
        bias = float(np.abs(i_o).max())
        return {
            "max_abs_error": float(e.max()),
            "relative_to_bias": float(e.max() / bias),
            "n_points": int(n_check),
            "worst_force": (r[j] * D[j]).tolist(),
        }
    exact = _exact(M, i_o, Q, D, grid, C, b_sat)  # (m, p, n)
    col = np.searchsorted(grid, r) + (1 if grid[0] != 0 else 0)
    ex = exact[np.arange(n_check), col]
    got = table(r[:, None] * D)
    e = np.abs(got - ex).max(axis=1)
    j = int(np.argmax(e))
    bias = float(np.abs(i_o).max())
    return {
        "max_abs_error": float(e.max()),
        "relative_to_bias": float(e.max() / bias),
        "n_points": int(n_check),
        "worst_force": (r[j] * D[j]).tolist(),
    }
