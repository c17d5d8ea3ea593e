"""The suspended core of a planar-array suspension (TP-3229 Table A1) and the B_xz its
equilibrium needs (eq 52), with the argument checks shared by the planar-array modules.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from magsus.errors import ConfigError
from magsus.reference.tp3229 import EQ_52_BXZ, TABLE_A1_CORE
from magsus.results import Serializable
from magsus.systems.planar_array.schema import LgmssSystem

BXZ_EQUILIBRIUM = EQ_52_BXZ
"""B_xz required to suspend the Table A1 core, T/m, as printed and used by TP-3229 (p. 10:
"found to be 0.096 T/m from using equation (52)"; eq 52 itself gives 0.09607 with
g = 9.81 m/s^2). It is used for that core only (and as the default of the coefficient-level
functions, which know no core); every other core gets eq 52 of its own parameters, see
:meth:`CoreParameters.equilibrium_bxz`. Defined in :mod:`magsus.reference.tp3229`
(``EQ_52_BXZ``), as is ``TABLE_A1_CORE``, the core it applies to (re-exported here)."""

G_TP3229 = 9.81
"""Acceleration due to gravity used by TP-3229 (symbol list: 1 g ~ 9.81 m/s^2), m/s^2."""

PAPER_CORE_RTOL = 1e-9
"""A core is taken to be Table A1's (for B_xz) when its m_c/(v M_x) equals Table A1's to
this relative tolerance (i.e. the same numbers, up to rounding of the arithmetic)."""


@dataclass(frozen=True)
class CoreParameters(Serializable):
    """Suspended element (Table A1), SI units; ``to_dict`` adds the derived ``moment``.

    Attributes
    ----------
    mass : float
        m_c, kg.
    inertia : float
        I_c, kg m^2.
    volume : float
        v, m^3.
    magnetization : float
        M_x, A/m.
    height : float
        h, core centre above the coils' top faces, m.
    """

    mass: float
    inertia: float
    volume: float
    magnetization: float
    height: float
    bxz_equilibrium: float | None = None

    _json_extra = ("moment",)

    @classmethod
    def from_system(cls, system: LgmssSystem) -> CoreParameters:
        c = system.core
        return cls(
            c.mass,
            c.inertia,
            c.volume,
            c.magnetization,
            c.height,
            getattr(c, "bxz_equilibrium", None),
        )

    @property
    def moment(self) -> float:
        """v M_x, A m^2."""
        return self.volume * self.magnetization

    def bxz_required(self, g: float = G_TP3229) -> float:
        """Eq 52: B_xz = m_c g / (v M_x), T/m (0.09607 for Table A1 with g = 9.81 m/s^2)."""
        return self.mass * g / self.moment

    @property
    def is_table_a1(self) -> bool:
        """True when m_c/(v M_x) is that of TP-3229 Table A1 (to ``PAPER_CORE_RTOL``)."""
        a1 = TABLE_A1_CORE
        ref = a1["mass"] / (a1["volume"] * a1["magnetization"])
        return abs(self.mass / self.moment / ref - 1.0) <= PAPER_CORE_RTOL

    def equilibrium_bxz(self, g: float = G_TP3229) -> EquilibriumBxz:
        """The B_xz the equilibrium currents must produce (eqs 51-52), and why.

        In order: ``bxz_equilibrium`` given in the system file (``core.bxz_equilibrium``);
        for the Table A1 core, the value TP-3229 printed and used, 0.096 T/m (p. 10), so
        that the built-in systems reproduce the published tables; otherwise eq 52,
        ``m_c g / (v M_x)`` with g = 9.81 m/s^2, which carries the weight exactly.
        """
        eq52 = self.bxz_required(g)
        if self.bxz_equilibrium is not None:
            return EquilibriumBxz.make(
                self.bxz_equilibrium,
                "system file",
                "core.bxz_equilibrium given in the system file",
                eq52,
            )
        if self.is_table_a1:
            return EquilibriumBxz.make(
                BXZ_EQUILIBRIUM,
                "TP-3229",
                f"the Table A1 core: the value TP-3229 printed and used (p. 10; eq 52 "
                f"gives {eq52:.5f} T/m with g = {g:g} m/s^2)",
                eq52,
            )
        return EquilibriumBxz.make(
            eq52, "eq 52", f"eq 52, m_c g/(v M_x) of this core with g = {g:g} m/s^2", eq52
        )


@dataclass(frozen=True)
class EquilibriumBxz(Serializable):
    """The B_xz required for suspension (eq 52) as used by an analysis, and its origin.

    Attributes
    ----------
    value : float
        B_xz, T/m.
    origin : str
        "eq 52", "TP-3229" (the printed 0.096 T/m for the Table A1 core), "system file"
        (``core.bxz_equilibrium``) or "argument" (passed to :func:`analyze`).
    reason : str
        One sentence for reports.
    eq52 : float
        m_c g / (v M_x) of the core with g = 9.81 m/s^2, T/m.
    weight_fraction : float
        Fraction of the weight the vertical force v M_x B_xz (eqs 15, 52) carries:
        ``value / eq52``.
    """

    value: float
    origin: str
    reason: str
    eq52: float
    weight_fraction: float

    @classmethod
    def make(cls, value: float, origin: str, reason: str, eq52: float) -> EquilibriumBxz:
        value = float(value)
        return cls(value, origin, reason, float(eq52), value / float(eq52))


def _finite_scalar(value, name: str, unit: str, positive: bool = False) -> float:
    """``value`` as a float, or a ConfigError naming the argument and its unit."""
    real = isinstance(value, numbers.Real) or (
        isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "fiu"
    )
    if not real or isinstance(value, (bool, np.bool_)):
        raise ConfigError(f"{name} must be a number, {unit} (got {value!r})")
    v = float(value)
    if not math.isfinite(v) or (positive and v <= 0):
        kind = "a positive finite" if positive else "a finite"
        raise ConfigError(f"{name} must be {kind} number, {unit} (got {value!r})")
    return v


def _check_bxz(bxz) -> float:
    return _finite_scalar(bxz, "bxz (B_xz required for suspension, eq 52)", "T/m", positive=True)


def resolve_bxz(core: CoreParameters, bxz: float | None = None) -> EquilibriumBxz:
    """The B_xz an analysis of ``core`` uses: ``bxz`` if given (T/m, origin "argument"),
    else :meth:`CoreParameters.equilibrium_bxz` (eq 52, or 0.096 T/m for Table A1).

    Raises
    ------
    ConfigError
        If ``bxz`` is given and is not a positive finite number.
    """
    if bxz is None:
        return core.equilibrium_bxz()
    v = _check_bxz(bxz)
    return EquilibriumBxz.make(v, "argument", "B_xz given to the analysis", core.bxz_required())
