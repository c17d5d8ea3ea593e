"""Rotor models with 1, 2 and 4 magnets (Hebbale & Taylor eqs 1-9, 10-17, 21-27).

State vectors (eq 9 and eq 11):

* single magnet: ``(x, xdot, I)`` with ``x`` the gap (m) under the magnet, positive down;
* two magnets:  ``(ydot, y, I1, I3)`` (eq 21, 24), ``y`` the upward rotor displacement;
* four magnets: ``(ydot, y, xdot, x, I1, I2, I3, I4)`` (eq 9), magnets top, right, bottom,
  left; ``x`` to the right.

Voltages are ``E = E0 + K (X - X_ref)`` (eqs 6-7, 10, 24, 27) with ``X_ref`` the centred
zero-speed equilibrium (currents ``I0 = E0 / R``, eqs 17, 22). The vector fields are
vectorised: a state of shape ``(n,)`` or ``(n, m)`` (m states at once) and a speed broadcast
against the trailing axis.

Modelling choices (pinned in tests, sensitivity in ``docs/rotor.md``):

* gap of magnet k is ``Delta - cos(theta) (e_k . r)`` with ``e_k`` its axis and ``r`` the rotor
  displacement (the paper's "change in gap length is y cos(theta)");
* the ``"circuit"`` force (App. A) resolved on the magnet axis is
  ``cos(theta) alpha I^2 / (2 g + beta)^2`` (the derivative of the co-energy
  ``L(g) I^2 / 2`` along the axis, consistent with the back-emf term of eq 21);
* the ``"field"`` force (App. B, default for the bearings) takes ``B0`` from eq A.3 at the
  magnet's gap and wraps the Maxwell stress on the shaft (no separate cos(theta));
* drag acts along the surface motion of a clockwise-spinning rotor: the top magnet drags in
  -x, the right magnet in +y (paper, "Equations of motion"); the two-magnet model keeps only
  the vertical components (x constrained).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.systems.rotor import electromagnet as em
from magsus.systems.rotor.eddy import EddyModel, surface_speed
from magsus.systems.rotor.schema import RotorSystem

ForceModel = Literal["field", "circuit"]


# ----------------------------------------------------------------------------- single magnet
@dataclass(frozen=True)
class SingleMagnet:
    """Single magnet suspension (Table 1, eqs 10-20): a mass hanging under one magnet.

    Parameters are SI: mass kg, gravity m/s^2, E0 V, R ohm, alpha H m, beta m.
    ``gains`` is ``(C1, C2, C3)`` of eq 10 (V/m, V s/m, V/A).
    """

    mass: float
    gravity: float
    e0: float
    resistance: float
    alpha: float
    beta: float
    gains: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @classmethod
    def from_system(cls, system: RotorSystem, gains=None) -> SingleMagnet:
        if system.layout != "single-magnet":
            raise ConfigError(
                f"expected a single-magnet system, got {system.layout}", source=system.name
            )
        m, r = system.magnet, system.rotor
        alpha, beta = em.circuit_constants(
            m.turns,
            m.pole_area,
            m.core_path_length,
            m.core_relative_permeability,
            r.path_length,
            r.relative_permeability,
        )
        g = tuple(float(v) for v in (gains if gains is not None else (0.0, 0.0, 0.0)))
        return cls(r.mass, system.gravity, system.voltages[0], m.resistance, alpha, beta, g)

    def with_gains(self, gains) -> SingleMagnet:
        return replace(self, gains=tuple(float(v) for v in np.ravel(gains)))

    @property
    def weight(self) -> float:
        return self.mass * self.gravity

    @property
    def i0(self) -> float:
        """Equilibrium current E0/R, A (eq 17)."""
        return self.e0 / self.resistance

    @property
    def x0(self) -> float:
        """Equilibrium gap, m (eq 16)."""
        return float(
            em.equilibrium_gap(self.e0, self.resistance, self.weight, self.alpha, self.beta)
        )

    @property
    def x_ref(self) -> np.ndarray:
        return np.array([self.x0, 0.0, self.i0])

    def rhs(self, state, t=0.0):
        """Closed-loop vector field d/dt (x, xdot, I) (eqs 1-2 with A.1, A.5, 10)."""
        s = np.asarray(state, dtype=float)
        x, v, i = s[0], s[1], s[2]
        c1, c2, c3 = self.gains
        e = self.e0 + c1 * (x - self.x0) + c2 * v + c3 * (i - self.i0)
        acc = self.gravity - em.force(x, i, self.alpha, self.beta) / self.mass
        di = em.current_rate(e, i, x, v, self.resistance, self.alpha, self.beta)
        return np.stack([v, acc, di])

    def linear_model(self) -> tuple[np.ndarray, np.ndarray]:
        """Open-loop ``A`` and ``B`` about ``(x0, 0, I0)`` (eq 13).

        Derivation (the printed matrix is garbled; "M_g" is M*g): with
        ``h = 2 x0 + beta = I0 sqrt(alpha / (M g))`` (eq 16),
        ``d(xddot)/dx = 4 F/(M h) = (4 g R / E0) sqrt(M g / alpha)``,
        ``d(xddot)/dI = -2 F/(M I0) = -2 g R / E0``,
        ``d(Idot)/dxdot = 2 I0 / h = 2 sqrt(M g / alpha)``,
        ``d(Idot)/dI = -R h / alpha = -(E0/alpha) sqrt(alpha/(M g))`` and
        ``B = h / alpha = (E0 / (alpha R)) sqrt(alpha / (M g))``; ``d(Idot)/dx = 0`` because
        ``E0 = R I0`` at the equilibrium.
        """
        g, r, e0, al = self.gravity, self.resistance, self.e0, self.alpha
        sq = np.sqrt(self.weight / al)
        a = np.array(
            [
                [0.0, 1.0, 0.0],
                [4 * g * r / e0 * sq, 0.0, -2 * g * r / e0],
                [0.0, 2 * sq, -e0 / al / sq],
            ]
        )
        b = np.array([[0.0], [0.0], [e0 / (al * r) / sq]])
        return a, b

    def stability_conditions(self, gains=None) -> tuple[bool, bool, bool]:
        """The three conditions of eq 20 (the printed overlined Mg/alpha is
        sqrt(Mg/alpha)), from the Routh-Hurwitz test of the cubic of eq 19:

        ``C3 < R``;
        ``C1 > 2 R sqrt(Mg/alpha) (1 - C3/R)``;
        ``C1 < 2 R sqrt(Mg/alpha) (1 - C3/R) + (E0/alpha) sqrt(alpha/(Mg)) (1 - C3/R) C2``.
        """
        c1, c2, c3 = self.gains if gains is None else gains
        r = self.resistance
        sq = np.sqrt(self.weight / self.alpha)
        lo = 2 * r * sq * (1 - c3 / r)
        hi = lo + self.e0 / self.alpha / sq * (1 - c3 / r) * c2
        return bool(c3 < r), bool(c1 > lo), bool(c1 < hi)

    def equilibria(self) -> list[np.ndarray]:
        """Both equilibria of the closed loop: the design point and the second one at a
        smaller gap with a negative current (the "applied voltage driven negative but force
        still attractive" point). Closed form: at rest ``I - I0 = C1 u / (R - C3)`` and
        ``I = +- sqrt(Mg/alpha) (2 x + beta)``."""
        c1, _, c3 = self.gains
        r = self.resistance
        sq = np.sqrt(self.weight / self.alpha)
        out = [self.x_ref.copy()]
        if c3 != r:
            c = c1 / (r - c3)
            if c + 2 * sq != 0:
                u = -2 * self.i0 / (c + 2 * sq)
                x = self.x0 + u
                if x > 0:
                    out.append(np.array([x, 0.0, self.i0 + c * u]))
        return out


# ----------------------------------------------------------------------------- bearings
_AXES = {
    "two-magnet": np.array([[0.0, 1.0], [0.0, -1.0]]),
    "four-magnet": np.array([[0.0, 1.0], [1.0, 0.0], [0.0, -1.0], [-1.0, 0.0]]),
}


@dataclass(frozen=True)
class Bearing:
    """Two- or four-magnet rotor bearing with voltage-mode state feedback.

    Attributes
    ----------
    kind : str
        ``"two-magnet"`` or ``"four-magnet"``.
    mass, gravity : float
        kg, m/s^2.
    gap : float
        Nominal gap Delta, m.
    e0 : numpy.ndarray
        Steady voltages E0 per magnet, V.
    resistance, alpha, beta, turns, cos_theta : float
        Circuit constants (ohm, H m, m, -, -).
    eddy : EddyModel
        Appendix-B force model (``force_model="field"``).
    diameter : float
        Rotor diameter, m (surface speed).
    gains : numpy.ndarray
        K, shape (n_magnets, n_states), E = E0 + K (X - X_ref).
    force_model : "field" or "circuit"
        Appendix B (eddy currents) or Appendix A (no speed dependence).
    """

    layout: str
    mass: float
    gravity: float
    gap: float
    e0: np.ndarray
    resistance: float
    alpha: float
    beta: float
    turns: float
    cos_theta: float
    eddy: EddyModel
    diameter: float
    gains: np.ndarray
    force_model: ForceModel = "field"
    force_table: tuple | None = field(default=None, repr=False, compare=False)
    axes: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "axes", _AXES[self.layout])
        object.__setattr__(self, "e0", np.asarray(self.e0, dtype=float))
        object.__setattr__(
            self,
            "gains",
            np.asarray(self.gains, dtype=float).reshape(self.n_magnets, self.n_states),
        )

    # -- construction
    @classmethod
    def from_system(
        cls,
        system: RotorSystem,
        gains=None,
        force_model: ForceModel = "field",
        harmonics: int | None = None,
        gap: float | None = None,
    ) -> Bearing:
        """Build the model; the nominal gap defaults to the system's ``gap`` or, for
        ``"balance"``, the zero-speed lift balance of :func:`balance_gap`."""
        if system.layout not in _AXES:
            raise ConfigError(
                f"expected a two- or four-magnet system, got {system.layout}", source=system.name
            )
        m, r = system.magnet, system.rotor
        alpha, beta = em.circuit_constants(
            m.turns,
            m.pole_area,
            m.core_path_length,
            m.core_relative_permeability,
            r.path_length,
            r.relative_permeability,
        )
        eddy = EddyModel(
            r.diameter,
            m.pole_corner_near,
            m.pole_corner_far,
            m.pole_width,
            r.relative_permeability,
            r.conductivity,
            harmonics or system.eddy.harmonics,
        )
        n_mag = len(system.voltages)
        n_states = 4 if n_mag == 2 else 8
        k = np.zeros((n_mag, n_states)) if gains is None else np.asarray(gains, float)
        model = cls(
            system.layout,
            r.mass,
            system.gravity,
            1e-3,
            np.array(system.voltages),
            m.resistance,
            alpha,
            beta,
            m.turns,
            float(np.cos(np.radians(m.pole_angle_deg))),
            eddy,
            r.diameter,
            k,
            force_model,
        )
        if gap is None:
            gap = balance_gap(model) if system.gap == "balance" else float(system.gap)
        return replace(model, gap=float(gap))

    def with_gains(self, gains) -> Bearing:
        return replace(self, gains=np.asarray(gains, dtype=float))

    def with_force_model(self, force_model: ForceModel) -> Bearing:
        return replace(self, force_model=force_model)

    # -- layout
    @property
    def n_magnets(self) -> int:
        return len(self.e0)

    @property
    def n_dof(self) -> int:
        return 1 if self.layout == "two-magnet" else 2

    @property
    def n_states(self) -> int:
        return 2 * self.n_dof + self.n_magnets

    @property
    def i0(self) -> np.ndarray:
        """Steady currents E0/R, A (eqs 17, 22)."""
        return self.e0 / self.resistance

    @property
    def x_ref(self) -> np.ndarray:
        """Centred zero-speed equilibrium state."""
        ref = self.__dict__.get("_xref")
        if ref is None:
            ref = np.concatenate([np.zeros(2 * self.n_dof), self.i0])
            ref.setflags(write=False)
            object.__setattr__(self, "_xref", ref)
        return ref

    @property
    def state_names(self) -> tuple[str, ...]:
        if self.layout == "two-magnet":
            return ("ydot", "y", "I1", "I3")
        return ("ydot", "y", "xdot", "x", "I1", "I2", "I3", "I4")

    @property
    def state_scale(self) -> np.ndarray:
        """Characteristic magnitudes of the states (for scaled finite differences and
        continuation): 0.1 m/s, 1e-4 m, 1 A."""
        mech = [0.1, 1e-4] * self.n_dof
        return np.array(mech + [1.0] * self.n_magnets)

    @property
    def clearance(self) -> float:
        """Largest displacement along a magnet axis before a gap closes, m."""
        return self.gap / self.cos_theta

    def _split(self, s):
        """Displacement r (2, ...), velocity rdot (2, ...), currents (n_mag, ...)."""
        if self.layout == "two-magnet":
            z = np.zeros_like(s[0])
            r = np.stack([z, s[1]])
            rd = np.stack([z, s[0]])
        else:
            r = s[[3, 1]]
            rd = s[[2, 0]]
        return r, rd, s[2 * self.n_dof :]

    def gap_margin(self, state, margin: float = 0.02) -> float:
        """Smallest gap over the nominal gap, minus ``margin`` (positive while every gap is
        open by more than ``margin`` Delta): the divergence event of the simulations."""
        r, _, _ = self._split(np.asarray(state, dtype=float))
        return float(np.min(self.gaps(r)) / self.gap - margin)

    # -- physics
    def gaps(self, r):
        """Gap of every magnet, m, for rotor displacement ``r = (x, y)`` (axis 0)."""
        return self.gap - self.cos_theta * (self.axes @ r)

    def magnet_forces(self, gaps, currents, rpm):
        """Force components (along the axis, along the surface motion) of every magnet on
        the rotor, N (App. A or App. B, see module notes)."""
        if self.force_model == "circuit":
            fa = self.cos_theta * em.force(gaps, currents, self.alpha, self.beta)
            return fa, np.zeros_like(fa)
        b0 = em.flux_density(gaps, currents, self.turns, self.beta)
        tab = self.force_table
        if tab is not None and np.ndim(rpm) == 0 and float(rpm) == tab[0]:
            g = np.asarray(gaps, dtype=float)
            b2 = b0 * b0
            return np.interp(g, tab[1], tab[2]) * b2, np.interp(g, tab[1], tab[3]) * b2
        v = surface_speed(rpm, self.diameter)
        return self.eddy.forces(gaps, b0, v)

    def with_force_table(self, rpm: float, n: int = 4001) -> Bearing:
        """A copy whose App.-B force coefficients at the fixed speed ``rpm`` come from a table
        over gaps 0 .. 2 Delta (``n`` points, linear interpolation; relative error ~1e-8 for
        the default). Other speeds still use the full series. Used for basin grids, where
        thousands of runs share one speed."""
        g = np.linspace(0.0, 2.0 * self.gap, n)
        ca, cp = self.eddy.force_coefficients(g, surface_speed(rpm, self.diameter))
        return replace(self, force_table=(float(rpm), g, ca, cp))

    def net_force(self, r, currents, rpm):
        """Total magnetic force on the rotor (Fx, Fy), N (eq 1)."""
        g = self.gaps(r)
        fa, fp = self.magnet_forces(g, currents, rpm)
        ax = self.axes
        # surface motion of a clockwise rotor at magnet k: e_p = (a_y, -a_x)
        fy = ax[:, 1] @ fa - ax[:, 0] @ fp
        if self.layout == "two-magnet":
            return np.zeros_like(fy), fy  # x constrained: drag coupling neglected (paper)
        fx = ax[:, 0] @ fa + ax[:, 1] @ fp
        return fx, fy

    def voltages(self, state):
        """E = E0 + K (X - X_ref), V (eqs 6-7)."""
        s = np.asarray(state, dtype=float)
        if s.ndim == 1:
            return self.e0 + self.gains @ (s - self.x_ref)
        return self.e0[:, None] + self.gains @ (s - self.x_ref[:, None])

    def rhs(self, state, rpm=0.0, voltages=None):
        """Closed-loop vector field dX/dt (eqs 1, 2, 5-9, 21). ``voltages`` overrides the
        feedback law (open loop, for the design linearisation)."""
        s = np.asarray(state, dtype=float)
        r, rd, cur = self._split(s)
        g = self.gaps(r)
        gdot = -self.cos_theta * (self.axes @ rd)
        e = self.voltages(s) if voltages is None else np.asarray(voltages, dtype=float)
        di = em.current_rate(e, cur, g, gdot, self.resistance, self.alpha, self.beta)
        fx, fy = self.net_force(r, cur, rpm)
        out = np.empty(np.broadcast_shapes(s.shape, di.shape[:0] + s.shape))
        out[0] = fy / self.mass - self.gravity
        out[1] = s[0]
        if self.layout == "four-magnet":
            out[2] = fx / self.mass
            out[3] = s[2]
        out[2 * self.n_dof :] = di
        return out

    def jacobian(self, state, rpm=0.0):
        """Central-difference Jacobian of :meth:`rhs` in the state (the paper's "central
        difference scheme in each state variable"), one vectorised evaluation."""
        from magsus.dynamics.continuation import jacobian_fd

        return jacobian_fd(
            lambda x, p: self.rhs(x, p), np.asarray(state, float), rpm, scale=self.state_scale
        )

    def design_model(self, force_model: ForceModel = "circuit") -> tuple[np.ndarray, np.ndarray]:
        """Zero-speed open-loop ``A`` (n x n) and ``B`` (n x n_magnets) of eq 23 about the
        centred state, with the magnetic-circuit force (App. A) as the paper designs its
        controller, or with the App.-B force (``force_model="field"``) for comparison."""
        from magsus.dynamics.continuation import jacobian_fd

        circ = replace(self, force_model=force_model)
        x = self.x_ref
        a = jacobian_fd(
            lambda s, p: circ.rhs(
                s, 0.0, voltages=self.e0.reshape((-1,) + (1,) * (np.ndim(s) - 1))
            ),
            x,
            0.0,
            scale=self.state_scale,
        )
        b = np.zeros((self.n_states, self.n_magnets))
        h = circ.inductance()
        b[2 * self.n_dof :, :] = np.diag(1.0 / h)
        return a, b

    def inductance(self) -> np.ndarray:
        """Inductances of the coils at the nominal gap, H (eq A.5)."""
        return em.inductance(np.full(self.n_magnets, self.gap), self.alpha, self.beta)

    # -- equilibria
    def steady_currents(self, r):
        """Currents at rest for displacement r (velocities zero): solves
        ``R I = E0 + K_r r + K_I (I - I0)``, linear in I."""
        r = np.asarray(r, dtype=float)
        nd = self.n_dof
        kk = self.gains
        ki = kk[:, 2 * nd :]
        if self.layout == "two-magnet":
            kr = kk[:, [1]]
            pos = r[1:2]
        else:
            kr = kk[:, [1, 3]]
            pos = np.stack([r[1], r[0]])
        rhs = (
            self.e0.reshape((-1,) + (1,) * (r.ndim - 1))
            - np.tensordot(ki, self.i0, axes=(1, 0)).reshape((-1,) + (1,) * (r.ndim - 1))
            + np.tensordot(kr, pos, axes=(1, 0))
        )
        mat = self.resistance * np.eye(self.n_magnets) - ki
        sol = np.linalg.solve(mat, rhs.reshape(self.n_magnets, -1))
        return sol.reshape(rhs.shape)

    def state_at_rest(self, r) -> np.ndarray:
        """Full state at rest at displacement ``r = (x, y)``."""
        r = np.asarray(r, dtype=float)
        cur = self.steady_currents(r)
        if self.layout == "two-magnet":
            return np.concatenate([[0.0, r[1]], cur])
        return np.concatenate([[0.0, r[1], 0.0, r[0]], cur])

    def static_residual(self, r, rpm):
        """Net force minus weight at rest at displacement r, N (zero at equilibria)."""
        cur = self.steady_currents(r)
        fx, fy = self.net_force(np.asarray(r, float), cur, rpm)
        return fx, fy - self.mass * self.gravity


def balance_gap(model: Bearing, rpm: float = 0.0) -> float:
    """Nominal gap Delta (m) at which the zero-speed forces of the steady currents
    ``E0/R`` carry the weight with the rotor centred (eqs 22, 25).

    The paper never prints Delta; with the Appendix-B force (25 harmonics) it is 1.000 mm,
    with the Appendix-A circuit force (times cos(theta)) 1.064 mm.
    """
    from scipy.optimize import brentq

    top, bot = 0, (1 if model.layout == "two-magnet" else 2)
    i0 = model.i0

    def resid(delta):
        mm = replace(model, gap=delta)
        g = np.array([delta, delta])
        fa, _ = mm.magnet_forces(g, np.array([i0[top], i0[bot]]), rpm)
        return fa[0] - fa[1] - model.mass * model.gravity

    lo, hi = 1e-6, 0.05
    with np.errstate(all="ignore"):
        r_lo, r_hi = float(resid(lo)), float(resid(hi))
        if not (np.isfinite(r_lo) and np.isfinite(r_hi)):
            raise InfeasibleError(
                "the lift balance that sets the nominal gap is not finite (overflow) between "
                f"{lo * 1e3:g} and {hi * 1e3:g} mm: the mass, voltages, resistance or magnet "
                "values are outside any physical range (SI units)"
            )
        if r_lo * r_hi > 0:
            raise InfeasibleError("no nominal gap balances the weight with the given voltages")
        try:
            return float(brentq(resid, lo, hi, xtol=1e-13, rtol=1e-12))
        except ValueError as exc:  # brentq met a non-finite force inside the bracket
            raise InfeasibleError(
                f"the lift balance that sets the nominal gap failed ({exc})"
            ) from None


def magnetic_pressure_check(model: Bearing) -> float:
    """Largest pole flux density at the centred equilibrium, T (eq A.3; the paper keeps it
    well below saturation, 1.5-2 T)."""
    return float(np.max(np.abs(em.flux_density(model.gap, model.i0, model.turns, model.beta))))


__all__ = ["SingleMagnet", "Bearing", "balance_gap", "magnetic_pressure_check"]
