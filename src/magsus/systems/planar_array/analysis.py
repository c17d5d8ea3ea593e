"""The standard analysis of one planar-array configuration at zero yaw (everything TP-3229
computes for it) and the coil-limit verdict of its equilibrium.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from magsus.dynamics.control import (
    RankResult,
    controllability_rank,
    observability_rank,
)
from magsus.errors import ConfigError
from magsus.results import Serializable
from magsus.systems.planar_array.bx_null import BxNull, bx_null
from magsus.systems.planar_array.coefficients import CoilCoefficients, coefficients
from magsus.systems.planar_array.core import (
    CoreParameters,
    EquilibriumBxz,
    resolve_bxz,
)
from magsus.systems.planar_array.equilibrium import (
    Equilibrium,
    equilibrium,
    uncontrolled_fields,
)
from magsus.systems.planar_array.linear import (
    STATE_NAMES,
    input_matrix,
    output_matrix,
    reduced_fields,
    system_matrix,
)
from magsus.systems.planar_array.modes import Mode, eigenmodes
from magsus.systems.planar_array.schema import LgmssSystem


# --------------------------------------------------------------------------------------
# whole analysis of one configuration
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SuspensionAnalysis(Serializable):
    """Everything TP-3229 computes for one configuration.

    ``bxz`` records the B_xz required for suspension that was used (eq 52 of the core, or
    the paper's 0.096 T/m for the Table A1 core, or a given value) and why.

    JSON (``to_dict``, what ``magsus lgmss --json`` prints): the fields, with
    ``fields_source`` as ``fields``, ``a``/``b`` as ``a_matrix``/``b_matrix`` and ``bxz`` as
    ``bxz_equilibrium``; the equilibrium flattened (``equilibrium_currents``,
    ``equilibrium_method``, ``equilibrium_currents_inf_norm``, ``inf_norm``), the
    coefficients per coil (``coil_coefficients``), ``bx_null_currents``, ``controllable``,
    ``observable`` and ``state_names``.
    """

    system: str
    fields_source: str
    n_coils: int
    coefficients: CoilCoefficients
    equilibrium: Equilibrium
    uncontrolled: dict[str, float]
    a: np.ndarray
    b: np.ndarray
    modes: tuple[Mode, ...]
    modes_bxz_only: tuple[Mode, ...]
    modes_bxz_bx: tuple[Mode, ...]
    controllability: RankResult
    observability: RankResult
    bx_null: BxNull
    ampere_turns_max: float
    core: CoreParameters = field(repr=False, default=None)
    bxz: EquilibriumBxz | None = None
    turns: float | None = None

    _json_exclude = ("coefficients", "equilibrium", "core")
    _json_rename = {
        "fields_source": "fields",
        "a": "a_matrix",
        "b": "b_matrix",
        "bxz": "bxz_equilibrium",
    }
    _json_extra = (
        "equilibrium_currents",
        "equilibrium_method",
        "equilibrium_currents_inf_norm",
        "inf_norm",
        "controllable",
        "observable",
        "bx_null_currents",
        "coil_coefficients",
        "state_names",
        "current_unit",
        "equilibrium_currents_SI",
        "equilibrium_currents_inf_norm_SI",
        "force_torque_per_unit_current",
    )

    @property
    def controllable(self) -> bool:
        return self.controllability.is_full

    @property
    def observable(self) -> bool:
        return self.observability.is_full

    @property
    def equilibrium_currents(self) -> np.ndarray:
        """Minimum-2-norm equilibrium currents I/I_max (``equilibrium.currents``)."""
        return self.equilibrium.currents

    @property
    def equilibrium_method(self) -> str:
        return self.equilibrium.method

    @property
    def equilibrium_currents_inf_norm(self) -> np.ndarray:
        """Minimum-infinity-norm equilibrium currents I/I_max."""
        return self.equilibrium.inf_norm.currents

    @property
    def inf_norm(self):
        """The minimum-infinity-norm solution (``equilibrium.inf_norm``)."""
        return self.equilibrium.inf_norm

    @property
    def bx_null_currents(self) -> np.ndarray | None:
        return self.bx_null.currents

    @property
    def coil_coefficients(self) -> list[dict[str, float]]:
        """Per coil, the 15 tabulated field names -> value (SI)."""
        return self.coefficients.per_coil

    @property
    def state_names(self) -> list[str]:
        return list(STATE_NAMES)

    @property
    def current_unit(self) -> str:
        """ "A" when the file gives the coils' turns, else "A-turn" (TP-3229 gives none)."""
        return "A" if self.turns else "A-turn"

    @property
    def max_current(self) -> float:
        """I_max in :attr:`current_unit`: ampere-turns at maximum current density, divided
        by the turns when known."""
        return self.ampere_turns_max / (self.turns or 1.0)

    @property
    def equilibrium_currents_SI(self) -> np.ndarray:
        """Minimum-2-norm equilibrium currents in :attr:`current_unit`."""
        return self.equilibrium.currents * self.max_current

    @property
    def equilibrium_currents_inf_norm_SI(self) -> np.ndarray:
        """Minimum-infinity-norm equilibrium currents in :attr:`current_unit`."""
        return self.equilibrium.inf_norm.currents * self.max_current

    @property
    def force_torque_per_unit_current(self) -> dict[str, np.ndarray]:
        """Force (N) and torque (N m) on the core per unit current of each coil alone
        (:attr:`current_unit`), at the suspension point: ``F = m grad(B_x)``
        (``Fx = m Bxx, Fy = m Bxy, Fz = m Bxz``) and ``T = m x B`` (``Ty = -m Bz,
        Tz = m By``) with the core moment ``m = v M_x`` along x (TP-3229 eqs 15-19)."""
        m = self.core.moment if self.core is not None else float("nan")
        c, s = self.coefficients, m / self.max_current
        return {
            "Fx_N": s * c["Bxx"],
            "Fy_N": s * c["Bxy"],
            "Fz_N": s * c["Bxz"],
            "Ty_Nm": -s * c["Bz"],
            "Tz_Nm": s * c["By"],
        }

    def to_statespace(self):
        """The linearized model of eqs 40 and 49 as a ``control.StateSpace``: the 10 states of
        eq 30, one input per coil in :attr:`current_unit` (the B matrix divided by I_max),
        the five positions theta_y, theta_z, x, y, z as outputs. Its poles are the
        eigenvalues of :attr:`modes`."""
        from magsus.interop.control import statespace

        return statespace(
            self.a,
            self.b / self.max_current,
            output_matrix(),
            states=list(STATE_NAMES),
            inputs=[f"I{n + 1} ({self.current_unit})" for n in range(self.n_coils)],
            outputs=[STATE_NAMES[j] for j in (2, 3, 7, 8, 9)],
            name=self.system,
        )

    def summary(self) -> str:
        """A few lines for a person: equilibrium currents, modes, controllability."""
        unit = self.current_unit
        eq = self.equilibrium_currents_SI
        inf = self.equilibrium_currents_inf_norm_SI
        unstable = [m for m in self.modes if m.eigenvalue.real > 1e-9]
        return "\n".join(
            [
                f"{self.system}: {self.n_coils} coils ({self.fields_source} coefficients), I_max = "
                f"{self.max_current:.6g} {unit}",
                f"equilibrium currents (min 2-norm, {unit}): {np.array2string(eq, precision=5)}",
                f"least-max equilibrium currents ({unit}): {np.array2string(inf, precision=5)}",
                f"open-loop modes: {len(unstable)} unstable, largest growth rate "
                f"{max((m.eigenvalue.real for m in self.modes), default=0.0):.4g} 1/s",
                f"controllable from the coil currents: {self.controllable}; observable from the "
                f"positions: {self.observable}",
            ]
        )


def analyze(
    system: LgmssSystem,
    fields: str = "published",
    coeffs: CoilCoefficients | None = None,
    bxz: float | None = None,
) -> SuspensionAnalysis:
    """Equilibrium, uncontrolled fields, A and B, modes (full and reduced), ranks and the
    B_x-null problem of one configuration at zero yaw.

    Parameters
    ----------
    bxz : float, optional
        B_xz required for suspension, T/m. Default: that of the system's core
        (:func:`resolve_bxz`: ``core.bxz_equilibrium`` if the file gives it, 0.096 T/m for
        the TP-3229 Table A1 core, eq 52 ``m_c g/(v M_x)`` otherwise), so the equilibrium
        carries the configured core's weight.
    """
    core = CoreParameters.from_system(system)
    choice = resolve_bxz(core, bxz)
    bxz = choice.value
    co = coeffs if coeffs is not None else coefficients(system, fields)
    eq = equilibrium(co, bxz)
    unc = uncontrolled_fields(co, eq.currents)
    a = system_matrix(unc, core)
    b = input_matrix(co, core)
    with np.errstate(over="ignore", invalid="ignore"):
        # the rank tests form A^(n-1) B (n = 10 states): it must not overflow either
        scale = np.float64(np.linalg.norm(a)) ** (a.shape[0] - 1) * np.linalg.norm(b)
    if not (np.all(np.isfinite(a)) and np.all(np.isfinite(b)) and np.isfinite(scale)):
        raise ConfigError(
            "the linearized equations of motion (eq 40) overflow to "
            "non-finite values: core and coil values are outside any physical "
            "range (SI units: kg, kg m^2, m^3, A/m, m, A/m^2)",
            source=system.name,
        )
    modes = eigenmodes(a, core)
    m1 = eigenmodes(system_matrix(reduced_fields(unc, ()), core), core)
    m3 = eigenmodes(system_matrix(reduced_fields(unc, ("Bx",)), core), core)
    ctrb = controllability_rank(a, b)
    obsv = observability_rank(a, output_matrix())
    return SuspensionAnalysis(
        system.name,
        co.source,
        co.n_coils,
        co,
        eq,
        unc,
        a,
        b,
        modes,
        m1,
        m3,
        ctrb,
        obsv,
        bx_null(co, bxz),
        system.coils.ampere_turns_max,
        core,
        choice,
        system.coils.turns,
    )


def coil_limit_verdict(res) -> dict:
    """Can the coils carry the equilibrium?  The least-max (LP) currents are the smallest
    peak any solution of eq 54 needs, in units of I_max: above 1 no current set suspends the
    core within the coil limit."""
    peak = float(res.equilibrium.inf_norm.max_current)
    ok = peak <= 1.0
    verdict = (
        f"within the coil limit: the least-max equilibrium needs {peak:.4f} I_max"
        if ok
        else f"infeasible: even the least-max equilibrium currents need {peak:.4g} I_max, "
        f"{peak:.3g} times the coil limit (no current set of eq 54 suspends the core "
        "within it)"
    )
    return {"feasible": ok, "least_max_current": peak, "verdict": verdict}
