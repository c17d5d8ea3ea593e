"""The operating point of a radial bearing in SI: bias, current law, stiffness, current gain and
load capacity, the first numbers a bearing designer asks for.

With bias currents ``i_b`` (A) and a current law ``i = i_b + W u`` the forces of the reluctance
model are ``f_j(x, u) = i' M_j(x) i`` (Meeker 1996 eq. 3.14). At the centred rotor:

* **position stiffness** ``K_x[j, q] = df_j/dx_q = i_b' (dM_j/dx_q) i_b`` with the currents held
  (eqs. 3.36-3.39); N/m. Schweitzer & Maslen's sign: a positive ``K_x`` is the destabilizing
  pull towards the poles (the rotor is statically unstable without control);
* **current gain** ``K_i[j, m] = df_j/du_m = 2 i_b' M_j W[:, m]``; N/A for a wiring matrix in
  A per A (e.g. differential driving of opposed horseshoes), N/N for the bias linearization;
* **bias flux** ``b = V i_b`` per pole face (eq. 3.9), T;
* **load capacity**: along every force direction d the law is driven until the first stator
  section (pole leg, back iron or journal, eq. 8.16) reaches ``b_sat``; the capacity is the
  smallest such force over all directions (the min-max of eqs. 8.21-8.24 for this law), with
  the coil currents there.

``wiring = "bias-linearization"`` solves for the control columns ``W_c`` of the generalized bias
linearization that belongs to the given bias (Meeker ch. 6, eq. 6.11 with the bias column
fixed): ``2 i_b' M_j W_c = e_j'`` and ``W_c' M_j W_c = 0``, the minimum-norm solution by
Newton's method, so that ``f = u`` exactly (u in newtons). A wiring matrix is used as given;
the force then follows ``K_i u`` to first order, and the capacity is taken along the
direction the linearized law aims at (the exact force direction error is reported).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.results import Result
from magsus.systems.radial_bearing.model import RadialBearing

N_DIRECTIONS = 720
"""Force directions of the load-capacity search in the plane (0.5 degree steps), refined."""

STIFFNESS_ANISOTROPY = 0.01
"""Relative spread of the stiffness eigenvalues above which the text says the stiffness is
uneven (direction dependent)."""


@dataclass(frozen=True)
class OperatingPoint(Result):
    """The SI operating point of :func:`operating_point` (JSON keys as named here).

    Attributes
    ----------
    status : str
        ``"ok"``; ``"saturated"`` (the bias alone reaches b_sat: no load capacity);
        ``"no-b-sat"`` (no b_sat given: no load capacity).
    bias_currents_A : ndarray (n,)
    bias_flux_T : ndarray (n,)
        Pole-face flux density of the bias, T.
    force_N : ndarray (k,)
        Force at the centre with the bias alone, N.
    position_stiffness_N_per_m : ndarray (k, k)
    current_gain_N_per_A : ndarray (k, m)
    wiring : str
        ``"bias-linearization"`` or ``"matrix"``.
    W : ndarray (n, m)
        Coil currents per unit control input (A/N or A/A).
    input_unit : str
        ``"N"`` or ``"A"``.
    b_sat_T : float or None
    load_capacity_N : float or None
    load_capacity_direction_deg : float or None
        Force direction of the capacity (the weakest), degrees from x (k = 2).
    coil_current_at_capacity_A : ndarray (n,) or None
    force_direction_error_deg : float or None
        Matrix wiring: largest angle between the force and the direction the law aims at,
        along the capacity search.
    copper_loss_W : float or None
        Bias copper loss sum R_j i_bj^2, W.
    directions : tuple of str
    units : str
        "SI" or "nondimensional" (App. A: currents in g_o b_sat/(mu0 N), forces in a
        b_sat^2/mu0; the _A, _N, _T keys are then in those units).
    """

    STATUSES: ClassVar[dict[str, str]] = {
        "ok": "every number computed",
        "saturated": "the bias alone reaches b_sat in some stator section",
        "no-b-sat": "no b_sat given: the load capacity is not computed",
    }
    OK: ClassVar[frozenset[str]] = frozenset({"ok", "no-b-sat"})

    status: str
    message: str
    bias_currents_A: np.ndarray
    bias_flux_T: np.ndarray
    force_N: np.ndarray
    position_stiffness_N_per_m: np.ndarray
    current_gain_N_per_A: np.ndarray
    wiring: str
    W: np.ndarray
    input_unit: str
    b_sat_T: float | None
    load_capacity_N: float | None
    load_capacity_direction_deg: float | None
    coil_current_at_capacity_A: np.ndarray | None
    force_direction_error_deg: float | None
    copper_loss_W: float | None
    directions: tuple[str, ...]
    units: str
    notes: tuple[str, ...] = ()

    def summary(self) -> str:
        """The designer's numbers with units, a few lines."""
        si = self.units == "SI"
        n, f, t, m = ("A", "N", "T", "N/m") if si else ("(App. A units)",) * 4
        kx = self.position_stiffness_N_per_m
        lines = [
            f"bias currents {np.array2string(self.bias_currents_A, precision=4)} {n}; "
            f"peak bias flux {np.abs(self.bias_flux_T).max():.4g} {t}",
            f"position stiffness (dF/dx, + = destabilizing pull) "
            f"{np.array2string(kx, precision=5)} {m}",
            f"current gain dF/du {np.array2string(self.current_gain_N_per_A, precision=5)}"
            f" {'N/' + self.input_unit if si else ''}".rstrip(),
        ]
        if self.load_capacity_N is not None:
            where = (
                ""
                if self.load_capacity_direction_deg is None
                else f" (weakest towards {self.load_capacity_direction_deg:.1f} deg)"
            )
            lines.append(
                f"load capacity {self.load_capacity_N:.5g} {f} at b_sat {self.b_sat_T:g} {t}{where}"
            )
        else:
            lines.append(self.message)
        if self.copper_loss_W is not None:
            lines.append(f"bias copper loss {self.copper_loss_W:.4g} W")
        lines += [f"note: {s}" for s in self.notes]
        return "\n".join(lines)

    def to_statespace(self, mass: float):
        """The rigid mass of the bearing axis ``m x'' = K_x x + K_i u`` as a
        ``control.StateSpace``: states the displacements (m) and velocities (m/s) of each
        direction, inputs the control inputs u (N or A), outputs the displacements.

        Parameters
        ----------
        mass : float
            kg: the rotor mass carried by this bearing (or a modal mass).
        """
        from magsus.interop.control import statespace

        if not (np.isfinite(mass) and mass > 0):
            raise ConfigError(f"mass must be a positive mass, kg (got {mass})", param="mass")
        k = self.position_stiffness_N_per_m.shape[0]
        m_in = self.current_gain_N_per_A.shape[1]
        a = np.zeros((2 * k, 2 * k))
        a[:k, k:] = np.eye(k)
        a[k:, :k] = self.position_stiffness_N_per_m / mass
        b = np.zeros((2 * k, m_in))
        b[k:, :] = self.current_gain_N_per_A / mass
        c = np.hstack([np.eye(k), np.zeros((k, k))])
        dirs = list(self.directions) or [f"q{j + 1}" for j in range(k)]
        return statespace(
            a,
            b,
            c,
            states=[f"{d} (m)" for d in dirs] + [f"d{d}/dt (m/s)" for d in dirs],
            inputs=[f"u{j + 1} ({self.input_unit})" for j in range(m_in)],
            outputs=[f"{d} (m)" for d in dirs],
            name="bearing axis",
        )


# ------------------------------------------------------------------------------- bias
def pattern_signs(pattern: str, n: int) -> np.ndarray:
    """+1 (N) / -1 (S) per pole from a pattern repeated over ``n`` poles ("NSNS", "NNSS")."""
    p = pattern.strip().upper()
    if not p or set(p) - {"N", "S"} or n % len(p):
        raise ConfigError(
            f"bias_pattern {pattern!r} must be N/S letters whose count divides the {n} poles",
            param="bias_pattern",
        )
    return np.array([1.0 if c == "N" else -1.0 for c in p * (n // len(p))])


def bias_for_flux(bearing: RadialBearing, flux: float, pattern: str) -> np.ndarray:
    """Bias currents ``c * signs`` scaled so that the largest pole-face flux density of the
    bias is ``flux`` (T; eq. 3.9, b = V i)."""
    signs = pattern_signs(pattern, bearing.n)
    peak = float(np.max(np.abs(bearing.V @ signs)))
    if not peak > 0:
        raise InfeasibleError(f"the bias pattern {pattern} makes no flux in this bearing")
    return signs * (float(flux) / peak)


# ------------------------------------------------------------------ derivatives
def position_stiffness(bearing: RadialBearing, currents: np.ndarray) -> np.ndarray:
    """``K[j, q] = i' dM_j/dx_q i``: df_j/dx_q with the currents held (N/m)."""
    i = np.asarray(currents, dtype=float)
    return np.einsum("a,qjab,b->jq", i, bearing.dM, i)


def current_gain(M: np.ndarray, bias: np.ndarray, W: np.ndarray) -> np.ndarray:
    """``K_i[j, m] = 2 i_b' M_j W[:, m]`` (df/du at u = 0)."""
    return 2.0 * np.einsum("a,jab,bm->jm", bias, M, W)


def bias_linearization_columns(
    M: np.ndarray, bias: np.ndarray, tol: float = 1e-12, max_iter: int = 50
) -> np.ndarray:
    """The control columns ``W_c`` (n, k) of the bias linearization with bias ``i_b``.

    Solves ``2 i_b' M_j W_c = e_j'`` and ``W_c' M_j W_c = 0`` (j = 1..k; Meeker eq. 6.11 with
    the bias column fixed, zeta = 1) by Newton's method with minimum-norm steps from the
    minimum-norm solution of the linear part, so that ``f(i_b + W_c f) = f_0 + f``.

    Raises
    ------
    InfeasibleError
        When the bias gives no independent force directions (``2 M_j i_b`` rank-deficient)
        or Newton's method does not converge (no bias linearization with this bias).
    """
    M = np.asarray(M, dtype=float)
    k, n, _ = M.shape
    G = 2.0 * np.einsum("jab,b->ja", M, bias)  # rows 2 i_b' M_j
    if np.linalg.matrix_rank(G, tol=1e-10 * max(np.abs(G).max(), 1e-300)) < k:
        raise InfeasibleError(
            "the bias currents give no force in some direction: no current "
            "law of the form i_b + W u can control every axis (rank of "
            "2 M_j i_b below the number of directions)"
        )
    W = np.linalg.pinv(G) @ np.eye(k)  # (n, k)
    pairs = [(p, q) for p in range(k) for q in range(p, k)]
    w0 = float(np.abs(W).max())  # the natural size of W, A/N
    quad = np.abs(M).max() * w0 * w0  # and of W'M W, 1/N
    for _ in range(max_iter):
        lin = (G @ W - np.eye(k)).ravel()
        qr = np.array([W[:, p] @ M[j] @ W[:, q] for j in range(k) for p, q in pairs])
        if np.max(np.abs(lin)) <= tol and np.max(np.abs(qr)) <= tol * quad:
            return W
        if not np.abs(W).max() < 1e6 * w0:
            break
        r = np.concatenate([lin, qr / quad])
        J = np.zeros((r.size, n * k))  # unknowns: W column-major, W[:, c] block c
        for j in range(k):
            for c in range(k):
                J[j * k + c, c * n : (c + 1) * n] = G[j]
        row = k * k
        for j in range(k):
            for p, q in pairs:
                J[row, p * n : (p + 1) * n] += M[j] @ W[:, q] / quad
                J[row, q * n : (q + 1) * n] += M[j] @ W[:, p] / quad
                row += 1
        step = np.linalg.lstsq(J, -r, rcond=None)[0]
        W = W + step.reshape(k, n).T
    raise InfeasibleError(
        "no bias linearization with these bias currents: Newton's method on "
        "W' M_j W = M_hat_j (eq. 6.11, bias column fixed) did not converge"
    )


# ---------------------------------------------------------------------- capacity
def _directions(k: int, n_dir: int) -> np.ndarray:
    if k == 1:
        return np.array([[1.0], [-1.0]])
    if k == 2:
        t = 2 * np.pi * np.arange(n_dir) / n_dir
        return np.column_stack((np.cos(t), np.sin(t)))
    m = max(200, n_dir)  # Fibonacci points on the sphere
    z = 1 - 2 * (np.arange(m) + 0.5) / m
    phi = np.pi * (3 - np.sqrt(5)) * np.arange(m)
    d = np.column_stack((np.sqrt(1 - z * z) * np.cos(phi), np.sqrt(1 - z * z) * np.sin(phi), z))
    return d if k == 3 else np.linalg.qr(np.random.default_rng(0).normal(size=(k, k)))[0][:, :k]


def _ray_limit(a: np.ndarray, c: np.ndarray, b_sat: float) -> np.ndarray:
    """Largest s >= 0 with |a_r + s c_r| <= b_sat for every section r; per ray (rows of c)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        lim = np.where(c > 0, (b_sat - a) / c, np.where(c < 0, (b_sat + a) / -c, np.inf))
    return lim.min(axis=-1)


def _along(M, bias, W, aim, Vs, b_sat, dirs):
    """Along each force direction (rows of ``dirs``): the force at which the first stator
    section reaches ``b_sat`` (its component along the direction), the coil currents there and
    the angle (deg) between the force and the direction."""
    a = Vs @ bias
    step = (W @ (aim @ dirs.T)).T  # coil currents per unit s, (p, n)
    s = _ray_limit(a, step @ Vs.T, b_sat)
    i = bias + s[:, None] * step
    F = np.einsum("pa,jab,pb->pj", i, M, i) - np.einsum("a,jab,b->j", bias, M, bias)
    cap = np.einsum("pj,pj->p", F, dirs)
    cosang = np.clip(cap / np.maximum(np.linalg.norm(F, axis=1), 1e-300), -1, 1)
    return cap, i, np.degrees(np.arccos(cosang))


def _capacity(bearing, bias, W, aim, Vs, b_sat, n_dir):
    """(capacity, worst direction index or angle, currents there, direction error deg)."""
    M = bearing.M
    k = M.shape[0]
    D = _directions(k, n_dir)

    def along(dirs):
        return _along(M, bias, W, aim, Vs, b_sat, dirs)

    cap, cur, err = along(D)
    j = int(np.argmin(cap))
    best = (float(cap[j]), D[j], cur[j], float(err.max()))
    if k == 2:
        from scipy.optimize import minimize_scalar

        t0, dt = np.arctan2(D[j, 1], D[j, 0]), 2 * np.pi / n_dir

        def f(t):
            return float(along(np.array([[np.cos(t), np.sin(t)]]))[0][0])

        r = minimize_scalar(f, bounds=(t0 - dt, t0 + dt), method="bounded", options={"xatol": 1e-9})
        if r.fun < best[0]:
            d = np.array([[np.cos(r.x), np.sin(r.x)]])
            c2, i2, _ = along(d)
            best = (float(c2[0]), d[0], i2[0], best[3])
    return best


def capacity_by_direction(
    bearing: RadialBearing, point: OperatingPoint, theta: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The load capacity of the operating point's current law per force direction (the
    curve whose minimum is ``point.load_capacity_N``).

    Parameters
    ----------
    bearing : RadialBearing
        The bearing of ``point`` (two force directions, x and y).
    point : OperatingPoint
        With ``b_sat_T`` given.
    theta : ndarray (p,)
        Force directions, rad from the x axis.

    Returns
    -------
    capacity : ndarray (p,)
        Force (N; App. A units for a non-dimensional bearing) along each direction at which
        the first stator section reaches ``b_sat``.
    currents : ndarray (p, n)
        Coil currents there, A.
    """
    if bearing.k != 2 or point.b_sat_T is None:
        raise ConfigError(
            "capacity_by_direction needs a two-direction bearing and an operating point with b_sat",
            param="point",
        )
    theta = np.atleast_1d(np.asarray(theta, dtype=float))
    dirs = np.column_stack((np.cos(theta), np.sin(theta)))
    aim = (
        np.eye(bearing.k)
        if point.wiring == "bias-linearization"
        else np.linalg.pinv(point.current_gain_N_per_A)
    )
    Vs = bearing.stator.Vs if bearing.angles_deg else bearing.V
    cap, cur, _ = _along(
        bearing.M, point.bias_currents_A, point.W, aim, Vs, float(point.b_sat_T), dirs
    )
    return cap, cur


# ------------------------------------------------------------------- the analysis
def operating_point(
    bearing: RadialBearing,
    *,
    bias_currents: Sequence[float] | None = None,
    bias_flux: float | None = None,
    bias_pattern: str | None = None,
    wiring: str | Sequence[Sequence[float]] | None = None,
    b_sat: float | None = None,
    coil_resistance: float | Sequence[float] | None = None,
    n_directions: int = N_DIRECTIONS,
) -> OperatingPoint:
    """The operating point of ``bearing`` (module docstring); arguments override the file's
    ``[operating_point]`` table.

    Parameters
    ----------
    bias_currents : sequence of float, optional
        A per coil; or ``bias_flux`` (T) with ``bias_pattern`` ("NSNS", "NNSS", ...).
    wiring : "bias-linearization" or (n, m) array, optional
        How the control inputs drive the coils (default: the file's, else the bias
        linearization).
    b_sat : float, optional
        Saturation flux density, T (1 for the non-dimensional App. A form).
    coil_resistance : float or sequence, optional
        Ohm, for the copper loss.
    """
    cfg = bearing.config.operating_point if bearing.config is not None else None
    if bias_currents is None and bias_flux is None and cfg is not None:
        bias_currents, bias_flux, bias_pattern = (
            cfg.bias_currents,
            cfg.bias_flux,
            cfg.bias_pattern,
        )
    if wiring is None:
        wiring = cfg.wiring if cfg is not None else "bias-linearization"
    if b_sat is None:
        b_sat = (
            cfg.b_sat
            if cfg is not None and cfg.b_sat is not None
            else (1.0 if bearing.is_nondimensional else None)
        )
    if coil_resistance is None and cfg is not None:
        coil_resistance = cfg.coil_resistance
    n = bearing.n
    if bias_currents is not None:
        bias = np.asarray(bias_currents, dtype=float)
        if bias.shape != (n,) or not np.all(np.isfinite(bias)):
            raise ConfigError(
                f"bias_currents must be {n} finite currents, one per coil (A)",
                param="bias_currents",
            )
    elif bias_flux is not None:
        if not (np.isfinite(bias_flux) and bias_flux > 0):
            raise ConfigError(
                f"bias_flux must be a positive flux density, T (got {bias_flux})", param="bias_flux"
            )
        bias = bias_for_flux(bearing, bias_flux, bias_pattern or "NSNS")
    else:
        raise ConfigError(
            "an operating point needs bias_currents (A) or bias_flux (T) with "
            "bias_pattern: give them in [operating_point] or as arguments",
            source=bearing.source,
            key="operating_point",
        )
    M = bearing.M
    f0 = np.einsum("a,jab,b->j", bias, M, bias)
    if isinstance(wiring, str):
        if wiring != "bias-linearization":
            raise ConfigError(
                f"wiring must be 'bias-linearization' or a matrix (got {wiring!r})", param="wiring"
            )
        W = bias_linearization_columns(M, bias)
        kind, unit, aim = "bias-linearization", "N", np.eye(bearing.k)
    else:
        W = np.asarray(wiring, dtype=float)
        if W.ndim != 2 or W.shape[0] != n or not np.all(np.isfinite(W)):
            raise ConfigError(
                f"a wiring matrix needs {n} rows (one per coil) of finite numbers", param="wiring"
            )
        kind, unit = "matrix", "A"
        aim = np.linalg.pinv(current_gain(M, bias, W))  # u per unit force, (m, k)
    Ki = current_gain(M, bias, W)
    Kx = position_stiffness(bearing, bias)
    bflux = bearing.V @ bias
    loss = None
    if coil_resistance is not None:
        R = np.broadcast_to(np.asarray(coil_resistance, dtype=float), (n,))
        loss = float(np.sum(R * bias**2))
    notes = list(_notes(Kx, f0, bearing))
    status, message = "ok", "operating point computed"
    cap = angle = at = err = None
    if b_sat is None:
        status, message = "no-b-sat", "no b_sat given: the load capacity is not computed"
    else:
        Vs = bearing.stator.Vs if bearing.angles_deg else bearing.V
        peak0 = float(np.max(np.abs(Vs @ bias)))
        if not peak0 < b_sat:
            status = "saturated"
            message = (
                f"the bias alone drives a stator section to {peak0:.4g} T >= b_sat = "
                f"{b_sat:g} T: no force is left before saturation"
            )
        else:
            cap, d, at, err = _capacity(bearing, bias, W, aim, Vs, float(b_sat), n_directions)
            angle = float(np.degrees(np.arctan2(d[1], d[0]))) if bearing.k == 2 else None
            message = (
                f"load capacity {cap:.6g} {'N' if not bearing.is_nondimensional else ''}".rstrip()
                + (f" towards {angle:.2f} deg" if angle is not None else "")
            )
    return OperatingPoint(
        status,
        message,
        bias,
        bflux,
        f0,
        Kx,
        Ki,
        kind,
        W,
        unit,
        None if b_sat is None else float(b_sat),
        cap,
        angle,
        at,
        err if kind == "matrix" else None,
        loss,
        tuple(bearing.circuit.directions or ()),
        "nondimensional" if bearing.is_nondimensional else "SI",
        tuple(notes),
    )


def _notes(Kx: np.ndarray, f0: np.ndarray, bearing: RadialBearing) -> list[str]:
    out = []
    sym = 0.5 * (Kx + Kx.T)
    ev = np.linalg.eigvalsh(sym)
    if ev.size > 1 and np.max(np.abs(ev)) > 0:
        spread = (ev.max() - ev.min()) / np.max(np.abs(ev))
        if spread > STIFFNESS_ANISOTROPY:
            out.append(
                f"the position stiffness is uneven: its eigenvalues are "
                f"{', '.join(f'{v:.4g}' for v in ev)} (spread {100 * spread:.1f} %): "
                "the pull depends on the direction of the displacement with this bias "
                "pattern"
            )
    scale = np.abs(bearing.M).max() * 1e-9
    if np.any(np.abs(f0) > scale * max(1.0, np.abs(f0).max())):
        out.append("the bias currents alone make a force at the centre (force_N)")
    return out
