"""Reluctance (Maxwell-force) actuators from magnetic circuits (Meeker 1996, ch. 3).

An n-pole actuator is described by the pole-face areas a_j, turns N_j and air gaps
g_j[x] = g_j,o + sum_q G[j, q] x_q, a linear gap-versus-displacement map (eq. 3.16 for radial
bearings, G[j] = (-cos Theta_j, -sin Theta_j); eq. 3.27 for the 3-dof actuator). Iron has no
reluctance, there is no leakage or fringing, and every pole may carry a coil. From Ampere's
loop law and flux conservation (eqs. 3.1-3.5)::

    R phi = N i,  V = A^-1 R^-1 N (b = V i, eq. 3.9),  L = diag(N_j) R^-1 N (eq. 3.7)
    Upsilon_q = diag(a_j G[j, q] / (2 mu0))  (dUpsilon/dx_q, eqs. 3.12-3.17)
    M_q = -V' Upsilon_q V  (eq. 3.14)

Position dependence: :meth:`ReluctanceActuator.M` re-solves the circuit at the displaced rotor
(exact within the model); :meth:`ReluctanceActuator.dM` gives the first-order Taylor term
dM_j/dx_q (eqs. 3.36-3.39).

Units (SI): areas m^2, gaps and displacements m (or rad for rotations, gaps in m/rad), mu0 in
H/m, V in T/A, L in H, M_j in N/A^2 (N m/A^2 for a rotation). With ``mu0 = 1`` and unit
areas, gaps and turns the same formulas give the non-dimensional bearing of Appendix A
(eqs. A.1-A.4), see :func:`nondimensional_radial_bearing`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from magsus.actuators.quadratic import QuadraticActuator, _readonly
from magsus.constants import MU0
from magsus.errors import ConfigError
from magsus.results import Serializable


@dataclass(frozen=True, eq=False)
class ReluctanceActuator(Serializable):
    """A magnetic-circuit actuator with one air gap per pole.

    Parameters
    ----------
    area : array_like, shape (n,)
        Pole-face areas a_j, m^2.
    turns : array_like, shape (n,)
        Turns N_j of the coil on each pole (0 for a pole without a coil).
    gap : array_like, shape (n,)
        Nominal (centred) gaps g_j,o, m.
    gap_gradient : array_like, shape (n, k)
        dg_j/dx_q of the linear gap map g[x] = g_o + G x (eq. 3.16, 3.27).
    directions : sequence of str
        Names of the k rotor coordinates (x, y, beta, ...).
    mu0 : float
        Permeability of the gaps, H/m (1 for the non-dimensional form of Appendix A).
    name : str
        Label.
    """

    area: np.ndarray
    turns: np.ndarray
    gap: np.ndarray
    gap_gradient: np.ndarray
    directions: tuple[str, ...] = ()
    mu0: float = MU0
    name: str = ""
    angles_deg: tuple[float, ...] | None = None

    def __post_init__(self) -> None:
        a = np.atleast_1d(np.asarray(self.area, dtype=float))
        t = np.atleast_1d(np.asarray(self.turns, dtype=float))
        g = np.atleast_1d(np.asarray(self.gap, dtype=float))
        G = np.asarray(self.gap_gradient, dtype=float)
        n = a.size
        if G.ndim == 1:
            G = G[:, None]
        if t.size != n or g.size != n or G.shape[0] != n:
            raise ConfigError(
                "area, turns, gap and gap_gradient must all have one entry "
                f"per pole (got {a.size}, {t.size}, {g.size}, {G.shape[0]})"
            )
        k = G.shape[1]
        for arr, what in ((a, "pole-face area"), (g, "nominal gap")):
            bad = np.flatnonzero(~(arr > 0) | ~np.isfinite(arr))
            if bad.size:
                raise ConfigError(
                    f"{what} of pole {bad[0] + 1} must be positive and finite (got {arr[bad[0]]!r})"
                )
        if not np.all(np.isfinite(t)) or not np.all(np.isfinite(G)):
            raise ConfigError("turns and gap_gradient must be finite")
        if n < k + 1:
            raise ConfigError(
                f"{n} poles cannot produce all forces in {k} directions: a "
                f"Maxwell-force actuator needs at least k + 1 = {k + 1} poles "
                "(Meeker 1996, Corollary 5.1)"
            )
        if not self.mu0 > 0:
            raise ConfigError("mu0 must be positive")
        dirs = tuple(self.directions) or tuple(f"x{q + 1}" for q in range(k))
        if len(dirs) != k:
            raise ConfigError(f"{len(dirs)} direction names for {k} gap-gradient columns")
        object.__setattr__(self, "area", _readonly(a))
        object.__setattr__(self, "turns", _readonly(t))
        object.__setattr__(self, "gap", _readonly(g))
        object.__setattr__(self, "gap_gradient", _readonly(G))
        object.__setattr__(self, "directions", dirs)

    # ------------------------------------------------------------------ sizes
    @property
    def n(self) -> int:
        """Number of poles (and coils)."""
        return int(self.area.size)

    @property
    def k(self) -> int:
        """Number of rotor coordinates / force directions."""
        return int(self.gap_gradient.shape[1])

    # --------------------------------------------------------------- circuit
    def gaps(self, x: np.ndarray | None = None) -> np.ndarray:
        """Gap lengths g[x] = g_o + G x (eq. 3.16), m; x of shape (k,) or (..., k)."""
        if x is None:
            return self.gap.copy()
        x = np.asarray(x, dtype=float)
        g = self.gap + x @ self.gap_gradient.T
        if np.any(g <= 0):
            raise ConfigError("the displacement closes an air gap (g_j <= 0)")
        return g

    def reluctance_matrix(self, x: np.ndarray | None = None) -> np.ndarray:
        """R of eq. 3.4 (rows R_j, -R_j+1; last row ones), reluctances g/(mu0 a) in 1/H."""
        return _loop_matrix(self.gaps(x) / (self.mu0 * self.area))

    def winding_matrix(self) -> np.ndarray:
        """N of eq. 3.4 (rows N_j, -N_j+1; last row zero), turns."""
        Nm = _loop_matrix(self.turns)
        Nm[-1] = 0.0
        return Nm

    def flux_matrix(self, x: np.ndarray | None = None) -> np.ndarray:
        """R^-1 N: gap fluxes per ampere (eq. 3.6), Wb/A."""
        return np.linalg.solve(self.reluctance_matrix(x), self.winding_matrix())

    def V(self, x: np.ndarray | None = None) -> np.ndarray:
        """V = A^-1 R^-1 N: gap flux densities per ampere (eq. 3.9), T/A."""
        return self.flux_matrix(x) / self.area[:, None]

    def inductance(self, x: np.ndarray | None = None) -> np.ndarray:
        """Self and mutual inductances L = diag(N_j) R^-1 N (eq. 3.7), H."""
        return self.turns[:, None] * self.flux_matrix(x)

    def upsilon(self) -> np.ndarray:
        """Upsilon_q = d Upsilon / d x_q = diag(a_j G[j, q] / (2 mu0)) (eqs. 3.12, 3.17).

        Returns the diagonals, shape (k, n), in m^3/H per unit displacement.
        """
        return (self.area[:, None] * self.gap_gradient / (2 * self.mu0)).T

    def M(self, x: np.ndarray | None = None) -> np.ndarray:
        """Force matrices M_q = -V' Upsilon_q V (eq. 3.14) at rotor position x (exact).

        Parameters
        ----------
        x : array_like, shape (k,), optional
            Rotor displacement (m, rad); the circuit is re-solved at the displaced rotor.

        Returns
        -------
        ndarray, shape (k, n, n)
            N/A^2 (N m/A^2 for rotations).
        """
        V = self.V(x)
        U = self.upsilon()
        return -np.einsum("aj,qa,ab->qjb", V, U, V)

    def dM(self, x: np.ndarray | None = None) -> np.ndarray:
        """First-order position derivatives dM_j/dx_q (eqs. 3.36-3.39).

        With V = A^-1 R^-1 N, dV/dx_q = -A^-1 R^-1 (dR/dx_q) A V (eqs. 3.37-3.38, where the
        printed eq. 3.38 drops the area factors that cancel only for equal areas) and
        Upsilon_j constant for a linear gap map,
        dM_j/dx_q = -(dV'/dx_q Upsilon_j V + V' Upsilon_j dV/dx_q) (eq. 3.39).

        Returns
        -------
        ndarray, shape (k_q, k_j, n, n)
            ``dM[q, j]`` = dM_j / dx_q, N/A^2 per m (or per rad).
        """
        R = self.reluctance_matrix(x)
        V = self.V(x)
        U = self.upsilon()
        dRdx = self.reluctance_derivatives()  # (k, n, n)
        AV = self.area[:, None] * V
        # dV/dx_q = -A^-1 R^-1 dR_q (A V)
        rhs = np.einsum("qab,bc->qac", dRdx, AV)  # (k, n, n)
        sol = np.linalg.solve(R[None], rhs)
        dV = -sol / self.area[None, :, None]
        T = np.einsum("qba,jb,bc->qjac", dV, U, V)  # dV_q' Upsilon_j V, per (q, j)
        return -(T + np.swapaxes(T, 2, 3))

    def reluctance_derivatives(self) -> np.ndarray:
        """dR/dx_q of the loop matrix of eq. 3.4 (constant for a linear gap map), 1/(H m)."""
        dr = self.gap_gradient / (self.mu0 * self.area[:, None])  # (n, k)
        out = np.stack([_loop_matrix(dr[:, q]) for q in range(self.k)])
        out[:, -1, :] = 0.0
        return out

    def M_taylor(self, x: np.ndarray) -> np.ndarray:
        """M_j(x) ~ M_j(0) + sum_q x_q dM_j/dx_q (eq. 3.36), shape (k, n, n)."""
        x = np.asarray(x, dtype=float)
        return self.M() + np.einsum("q,qjab->jab", x, self.dM())

    def actuator(self, x: np.ndarray | None = None, unit: str | None = None) -> QuadraticActuator:
        """The :class:`QuadraticActuator` of this circuit at rotor position x."""
        u = unit or ("1 (non-dimensional)" if self.mu0 == 1.0 else "N/A^2")
        return QuadraticActuator(
            self.M(x), self.directions, tuple(f"coil {j + 1}" for j in range(self.n)), u
        )


def _loop_matrix(d: np.ndarray) -> np.ndarray:
    """Rows d_j, -d_j+1 for j < n and a last row of ones (the pattern of eq. 3.4)."""
    d = np.asarray(d, dtype=float)
    n = d.size
    A = np.zeros((n, n))
    j = np.arange(n - 1)
    A[j, j] = d[:-1]
    A[j, j + 1] = -d[1:]
    A[-1] = 1.0
    return A


def radial_bearing(
    angles_deg: Sequence[float],
    area: Sequence[float] | float,
    turns: Sequence[float] | float,
    gap: Sequence[float] | float,
    mu0: float = MU0,
    name: str = "",
) -> ReluctanceActuator:
    """Radial bearing with poles at angles Theta_j (deg from X): g_j = g_o - x cos - y sin.

    Meeker (1996) eqs. 3.16-3.17. Scalars for area (m^2), turns and gap (m) apply to all poles.
    """
    th = np.deg2rad(np.asarray(angles_deg, dtype=float))
    n = th.size

    def full(v):
        v = np.asarray(v, dtype=float)
        return np.full(n, float(v)) if v.ndim == 0 else v

    G = np.column_stack([-np.cos(th), -np.sin(th)])
    return ReluctanceActuator(
        full(area),
        full(turns),
        full(gap),
        G,
        ("x", "y"),
        mu0,
        name,
        tuple(float(a) for a in np.asarray(angles_deg, dtype=float)),
    )


def symmetric_radial_bearing(
    n: int,
    first_angle_deg: float | None = None,
    nondimensional: bool = True,
    area: float = 1.0,
    turns: float = 1.0,
    gap: float = 1.0,
    mu0: float = MU0,
) -> ReluctanceActuator:
    """Symmetric n-pole radial bearing, pole j at first + 360 (j-1)/n degrees.

    With ``nondimensional`` (default) a = g_o = N = mu0 = 1 (Appendix A, eqs. A.1-A.4):
    currents in units g_o b_sat/(mu0 N), forces in a b_sat^2/mu0, displacements in g_o.
    The default first angle is 180/n degrees (22.5 degrees for 8 poles, as in brg.dat of
    App. A.2.3; the printed g_j formula of App. A puts pole 1 at 67.5 degrees, which does not
    reproduce the printed M matrices).
    """
    if n < 3:
        raise ConfigError(
            f"{n} poles cannot produce all forces in 2 directions: a radial "
            "bearing needs at least k + 1 = 3 poles (Meeker 1996, Corollary 5.1)"
        )
    first = 180.0 / n if first_angle_deg is None else first_angle_deg
    ang = first + 360.0 * np.arange(n) / n
    if nondimensional:
        return radial_bearing(ang, 1.0, 1.0, 1.0, mu0=1.0, name=f"symmetric {n}-pole")
    return radial_bearing(ang, area, turns, gap, mu0=mu0, name=f"symmetric {n}-pole")


def nondimensional_radial_bearing(angles_deg: Sequence[float]) -> ReluctanceActuator:
    """Radial bearing with unit area, gap and turns and mu0 = 1 (Appendix A, eqs. A.1-A.4)."""
    return radial_bearing(angles_deg, 1.0, 1.0, 1.0, mu0=1.0, name="non-dimensional")


def asymmetric_six_pole(
    area: float = 1e-4, gap: float = 1e-3, turns: float = 200.0, mu0: float = MU0
) -> ReluctanceActuator:
    """The asymmetric 6-pole bearing of Table 3.1 (Meeker 1996 section 3.1), SI units.

    a = 1 cm^2, g_o = 1 mm, N = 200 by default.
    """
    ang = [0.0, 70.0, 125.0, 160.0, 240.0, 310.0]
    return radial_bearing(
        ang,
        area * np.array([1, 2, 2, 1, 1, 2.0]),
        turns * np.array([1, 2, 3, 2, 1, 2.0]),
        gap,
        mu0=mu0,
        name="asymmetric 6-pole (Table 3.1)",
    )


def three_dof_actuator(
    area: float = 1.0, gap: float = 1.0, turns: float = 1.0, d: float = 1.0, mu0: float = 1.0
) -> ReluctanceActuator:
    """The 3-dof (x, y, beta) actuator of eq. 3.27 (Meeker 1996 section 3.2).

    Gaps: g1 = g_o - x, g2 = g_o - y - d beta, g3 = g_o - y + d beta, g4 = g_o + x,
    g5 = g_o + y - d beta, g6 = g_o + y + d beta. Defaults are non-dimensional (unit a, g_o,
    N, d, mu0); pass SI values for a dimensional device.
    """
    G = np.array(
        [[-1, 0, 0], [0, -1, -d], [0, -1, d], [1, 0, 0], [0, 1, -d], [0, 1, d]], dtype=float
    )
    return ReluctanceActuator(
        np.full(6, area),
        np.full(6, turns),
        np.full(6, gap),
        G,
        ("x", "y", "beta"),
        mu0,
        "3-dof actuator (eq. 3.27)",
    )


FORCE_SCALE_RANGE = (1e-15, 1e15)
"""Range of the force scale a mu0 N^2 |dg/dx| / (2 g^2) of the strongest pole (N/A^2 in SI,
units of a b_sat^2/mu0 per unit current squared non-dimensionally) outside which a file cannot
describe a physical actuator: far outside it the force matrices under- or overflow."""


def pole_force_scale(act: ReluctanceActuator) -> np.ndarray:
    """log10 of a_j mu0 N_j^2 max_q |G[j, q]| / (2 g_j^2) per pole (-inf without a gradient).

    The force per ampere squared one pole makes alone (Meeker 1996 eqs. 3.12-3.14 with
    b = mu0 N i / g for a single gap): N/A^2 in SI, or the units of Appendix A. Computed from
    logarithms, so extreme inputs neither under- nor overflow.
    """
    G = np.max(np.abs(act.gap_gradient), axis=1)
    with np.errstate(divide="ignore"):
        return (
            np.log10(act.area)
            + np.log10(G)
            + np.log10(act.mu0)
            + 2 * np.log10(act.turns)
            - 2 * np.log10(act.gap)
            - np.log10(2.0)
        )


def force_scale_problem(act: ReluctanceActuator, M: np.ndarray | None = None) -> str | None:
    """Why the force matrices of ``act`` cannot describe a working actuator, or None.

    * every gap_gradient row is zero: the gaps do not depend on the rotor, M_j = 0 (eq. 3.14);
    * the force scale of the strongest pole (:func:`pole_force_scale`) is outside
      :data:`FORCE_SCALE_RANGE`: area, turns, gap or gap_gradient out of any physical range
      (the matrices under- or overflow);
    * every M_j vanishes relative to that scale: the forces of the poles cancel (e.g. two
      poles of one series loop whose gaps change by opposite amounts).
    """
    if not np.any(act.gap_gradient):
        return (
            "every pole's gap_gradient is zero: no gap depends on the rotor position, so "
            "no current produces a force (M_j = 0, eqs. 3.14, 3.17)"
        )
    ls = pole_force_scale(act)
    j = int(np.argmax(ls))
    lo, hi = FORCE_SCALE_RANGE
    si = act.mu0 != 1.0
    unit = "N/A^2" if si else "in the units of App. A"
    what = (
        f"pole {j + 1}: area {act.area[j]:g}, turns {act.turns[j]:g}, gap "
        f"{act.gap[j]:g}, |gap_gradient| {np.max(np.abs(act.gap_gradient[j])):g}"
    )
    if not np.log10(lo) <= ls[j] <= np.log10(hi):
        flow = "underflow" if ls[j] < np.log10(lo) else "overflow"
        return (
            f"the force matrices M_j (eq. 3.14) would be of order 1e{ls[j]:+.0f} {unit} "
            f"(a mu0 N^2 |dg/dx| / (2 g^2) of the strongest pole, {what}): outside any "
            f"physical range ({lo:g} to {hi:g}); the computation would {flow}"
            + (" (SI units: m^2, turns, m)" if si else "")
        )
    if M is None:
        with np.errstate(all="ignore"):
            M = act.M()
    if not np.max(np.abs(M)) > 1e-10 * 10.0 ** ls[j]:
        return (
            "the force matrices M_j (eq. 3.14) are all zero: no current produces a force "
            "(the gap_gradient rows cancel: e.g. the poles of one series flux loop whose "
            "gaps change by opposite amounts)"
        )
    return None
