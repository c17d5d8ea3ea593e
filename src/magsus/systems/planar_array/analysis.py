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
class SuspensionAnalysis:
    """Everything TP-3229 computes for one configuration.

    ``bxz`` records the B_xz required for suspension that was used (eq 52 of the core, or
    the paper's 0.096 T/m for the Table A1 core, or a given value) and why.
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

    @property
    def controllable(self) -> bool:
        return self.controllability.is_full

    @property
    def observable(self) -> bool:
        return self.observability.is_full

    def to_dict(self) -> dict:
        return {
            "system": self.system, "fields": self.fields_source, "n_coils": self.n_coils,
            "ampere_turns_max": self.ampere_turns_max,
            "bxz_equilibrium": None if self.bxz is None else self.bxz.to_dict(),
            "equilibrium_currents": self.equilibrium.currents.tolist(),
            "equilibrium_method": self.equilibrium.method,
            "equilibrium_currents_inf_norm": self.equilibrium.inf_norm.currents.tolist(),
            "inf_norm": self.equilibrium.inf_norm.to_dict(),
            "uncontrolled": dict(self.uncontrolled),
            "modes": [m.to_dict() for m in self.modes],
            "modes_bxz_only": [m.to_dict() for m in self.modes_bxz_only],
            "modes_bxz_bx": [m.to_dict() for m in self.modes_bxz_bx],
            "controllable": self.controllable, "observable": self.observable,
            "controllability": self.controllability.to_dict(),
            "observability": self.observability.to_dict(),
            "bx_null_currents": (None if self.bx_null.currents is None
                                 else self.bx_null.currents.tolist()),
            "bx_null": self.bx_null.to_dict(),
            "coil_coefficients": self.coefficients.to_dict(),
            "state_names": list(STATE_NAMES),
            "a_matrix": self.a.tolist(), "b_matrix": self.b.tolist(),
        }




def analyze(system: LgmssSystem, fields: str = "published",
            coeffs: CoilCoefficients | None = None,
            bxz: float | None = None) -> SuspensionAnalysis:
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
        raise ConfigError("the linearized equations of motion (eq 40) overflow to "
                          "non-finite values: core and coil values are outside any physical "
                          "range (SI units: kg, kg m^2, m^3, A/m, m, A/m^2)",
                          source=system.name)
    modes = eigenmodes(a, core)
    m1 = eigenmodes(system_matrix(reduced_fields(unc, ()), core), core)
    m3 = eigenmodes(system_matrix(reduced_fields(unc, ("Bx",)), core), core)
    ctrb = controllability_rank(a, b)
    obsv = observability_rank(a, output_matrix())
    return SuspensionAnalysis(system.name, co.source, co.n_coils, co, eq, unc, a, b, modes,
                              m1, m3, ctrb, obsv, bx_null(co, bxz),
                              system.coils.ampere_turns_max, core, choice)


def coil_limit_verdict(res) -> dict:
    """Can the coils carry the equilibrium?  The least-max (LP) currents are the smallest
    peak any solution of eq 54 needs, in units of I_max: above 1 no current set suspends the
    core within the coil limit."""
    peak = float(res.equilibrium.inf_norm.max_current)
    ok = peak <= 1.0
    verdict = (f"within the coil limit: the least-max equilibrium needs {peak:.4f} I_max"
               if ok else
               f"infeasible: even the least-max equilibrium currents need {peak:.4g} I_max, "
               f"{peak:.3g} times the coil limit (no current set of eq 54 suspends the core "
               "within it)")
    return {"feasible": ok, "least_max_current": peak, "verdict": verdict}
