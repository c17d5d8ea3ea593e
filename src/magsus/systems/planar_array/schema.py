"""Validated description of a planar-array magnetic suspension (NASA TP-3229 systems).

A system is a permanent-magnet core (Groom & Britcher 1992, Table A1) suspended at height
``h`` above N identical air-core electromagnets whose axes are vertical and whose centres lie
on a circle (Tables A2(a)-A5(a)), optionally with the per-coil field coefficients the paper
printed (Tables A2(b,c)-A5(b,c)). The four arrays of the paper ship as built-in systems
``lgmss-5coil`` ... ``lgmss-8coil`` (``magsus/data/lgmss-*.toml``); any N >= 5 and any layout
(explicit ``coils.angles_deg``) can be given in a TOML file of the same shape.

Load with ``magsus.config.load_system(LgmssSystem, name_or_path)`` (or :func:`load_lgmss`):
every problem becomes one :class:`~magsus.errors.ConfigError` naming the file and the key.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, ClassVar, Literal

from pydantic import Strict, ValidationInfo, create_model, field_validator, model_validator

from magsus.config import StrictModel, load_system
from magsus.fields import FIELD_NAMES

MIN_COILS = 5
"""Five currents are needed to set By, Bz, Bxx, Bxy and Bxz independently (eq 54): the
five suspended degrees of freedom (pitch, yaw, x, y, z)."""

MAX_COILS = 1000
"""Largest array accepted: every analysis builds dense N x N work and the geometry mode one
field evaluation per coil; a larger count is taken to be a typing error."""

Num = Annotated[float, Strict()]  # a TOML number (int or float); strings are rejected
Int = Annotated[int, Strict()]


def _positive(cls, v: float) -> float:
    if not math.isfinite(v) or v <= 0:
        raise ValueError(f"must be a positive number (got {v!r})")
    return v


class CoreConfig(StrictModel):
    """Suspended element and permanent-magnet core (Table A1), SI units.

    Attributes
    ----------
    diameter, length : float
        Core dimensions, m (informative only).
    mass : float
        Suspended-element mass m_c, kg.
    inertia : float
        Transverse moment of inertia I_c, kg m^2.
    volume : float
        Core volume v, m^3.
    magnetization : float
        Core magnetization M_x along the body x axis, A/m.
    height : float
        Suspension height h: core centre above the TOP face of the coils, m.
    bxz_equilibrium : float, optional
        B_xz the equilibrium currents must produce, T/m. Default (key absent): eq 52,
        ``m_c g / (v M_x)`` of this core with g = 9.81 m/s^2 -- except for the Table A1
        core, for which the value TP-3229 printed and used (0.096 T/m, p. 10) is taken
        (see :meth:`magsus.systems.planar_array.CoreParameters.equilibrium_bxz`). Give it only to
        impose a value; a value other than eq 52 does not carry the weight exactly (the
        analysis reports the fraction carried).
    """

    diameter: Num
    length: Num
    mass: Num
    inertia: Num
    volume: Num
    magnetization: Num
    height: Num
    bxz_equilibrium: Num | None = None

    _pos = field_validator(
        "diameter", "length", "mass", "inertia", "volume", "magnetization", "height"
    )(_positive)

    @field_validator("bxz_equilibrium")
    @classmethod
    def _bxz(cls, v: float | None) -> float | None:
        if v is not None and (not math.isfinite(v) or v <= 0):
            raise ValueError(
                f"must be a positive number of T/m (got {v!r}); omit it to use eq 52, m_c g/(v M_x)"
            )
        return v

    @model_validator(mode="after")
    def _above(self) -> CoreConfig:
        if self.height <= 0.5 * self.diameter:
            raise ValueError(
                f"height = {self.height:g} m puts the core (diameter "
                f"{self.diameter:g} m, axis horizontal) into the coils: the core "
                "centre must be more than half its diameter above their top faces"
            )
        return self

    @property
    def moment(self) -> float:
        """v * M_x, A m^2 (the factor of eqs 18-22)."""
        return self.volume * self.magnetization


class CoilsConfig(StrictModel):
    """The electromagnet array (Tables A2(a)-A5(a)), SI units.

    Attributes
    ----------
    count : int
        Number of coils N (>= 5).
    outer_radius, inner_radius, height : float
        Winding dimensions of every coil, m (``inner_radius < outer_radius``).
    location_radius : float
        Array centre to each coil axis, m.
    current_density_max : float
        Maximum winding current density, A/m^2 (the tables print A/cm^2).
    angles_deg : list of float, optional
        Azimuth of each coil centre, degrees counter-clockwise from +x. Default: equally
        spaced, coil n at 360*(n-1)/N.
    turns : float, optional
        Turns of each coil: with it, currents are reported in amperes (ampere-turns / turns);
        without (TP-3229 gives none), in ampere-turns.
    """

    count: Int
    outer_radius: Num
    inner_radius: Num
    height: Num
    location_radius: Num
    current_density_max: Num
    angles_deg: list[Num] | None = None
    turns: Num | None = None

    _pos = field_validator(
        "outer_radius", "inner_radius", "height", "location_radius", "current_density_max"
    )(_positive)

    @field_validator("turns")
    @classmethod
    def _turns(cls, v):
        if v is not None and not 1 <= v <= 1e7:
            raise ValueError(f"must be between 1 and 1e7 turns (got {v:g})")
        return v

    @field_validator("count")
    @classmethod
    def _count(cls, v: int) -> int:
        if v < MIN_COILS:
            raise ValueError(
                f"{v} coils cannot suspend the core: at least {MIN_COILS} independent currents "
                "are needed to control its 5 degrees of freedom (By, Bz, Bxx, Bxy, Bxz of "
                "TP-3229 eq 54)"
            )
        if v > MAX_COILS:
            raise ValueError(f"{v} coils: at most {MAX_COILS} coils are supported")
        return v

    @field_validator("inner_radius")
    @classmethod
    def _inner(cls, v: float, info: ValidationInfo) -> float:
        ro = info.data.get("outer_radius")
        if ro is not None and v >= ro:
            raise ValueError(f"inner radius ({v:g} m) must be smaller than outer radius ({ro:g} m)")
        return v

    @field_validator("angles_deg")
    @classmethod
    def _angles(cls, v: list[float] | None, info: ValidationInfo) -> list[float] | None:
        if v is None:
            return v
        n = info.data.get("count")
        if n is not None and len(v) != n:
            raise ValueError(f"has {len(v)} angles but count = {n}: give one angle per coil")
        if not all(math.isfinite(a) and abs(a) <= 720.0 for a in v):
            raise ValueError("angles must be finite numbers of degrees within +-720")
        wrapped = sorted(a % 360.0 for a in v)
        gaps = [b - a for a, b in zip(wrapped, wrapped[1:])] + [wrapped[0] + 360 - wrapped[-1]]
        if min(gaps) < 1e-9:
            raise ValueError("two coils are at the same angle")
        return v

    @model_validator(mode="after")
    def _apart(self) -> CoilsConfig:
        """Side-by-side windings in one plane must not overlap: neighbouring coil axes at
        least two outer radii apart (the TP-3229 arrays keep 6.5-7.5 % clearance)."""
        th = self.angles_rad()
        r = self.location_radius
        worst = None
        for i in range(len(th)):
            for j in range(i + 1, len(th)):
                d = 2.0 * r * abs(math.sin(0.5 * (th[i] - th[j])))
                if worst is None or d < worst[0]:
                    worst = (d, i, j)
        if worst is not None and worst[0] < 2.0 * self.outer_radius * (1 - 1e-9):
            d, i, j = worst
            raise ValueError(
                f"coils {i + 1} and {j + 1} overlap: their axes are {d:.4g} m "
                f"apart, less than two outer radii ({2 * self.outer_radius:.4g} "
                "m); increase location_radius or reduce outer_radius"
            )
        return self

    def angles_rad(self) -> tuple[float, ...]:
        """Coil azimuths, rad (explicit ``angles_deg`` or equally spaced)."""
        if self.angles_deg is not None:
            return tuple(math.radians(a) for a in self.angles_deg)
        return tuple(2.0 * math.pi * k / self.count for k in range(self.count))

    @property
    def equally_spaced(self) -> bool:
        """True when the coils sit at 360*(n-1)/N degrees."""
        if self.angles_deg is None:
            return True
        return all(
            abs(((a - 360.0 * k / self.count) + 180.0) % 360.0 - 180.0) < 1e-9
            for k, a in enumerate(self.angles_deg)
        )

    @property
    def ampere_turns_max(self) -> float:
        """I_max in ampere-turns: J_max * (outer - inner radius) * height, A."""
        return self.current_density_max * (self.outer_radius - self.inner_radius) * self.height


PublishedConfig = create_model(
    "PublishedConfig",
    __base__=StrictModel,
    __module__=__name__,
    **{name: (list[Num], ...) for name in FIELD_NAMES},
)
PublishedConfig.__doc__ = """Per-coil coefficients at maximum current as printed (Tables
    A2(b,c)-A5(b,c)).

    One list per field name, one value per coil (coil 1 first); T, T/m, T/m^2.
    """


class LgmssSystem(StrictModel):
    """A planar-array suspension system: core, coils and (optionally) published coefficients.

    ``published`` is required for ``--fields published`` and optional otherwise.
    """

    toml_kind: ClassVar[str | None] = "planar-array suspension (magsus lgmss)"

    kind: Literal["planar-array"] = "planar-array"
    name: str
    description: str = ""
    source: str = ""
    core: CoreConfig
    coils: CoilsConfig
    published: PublishedConfig | None = None

    @field_validator("published")
    @classmethod
    def _lengths(cls, v: PublishedConfig | None, info: ValidationInfo):
        coils = info.data.get("coils")
        if v is None or coils is None:
            return v
        for name in FIELD_NAMES:
            vals = getattr(v, name)
            if len(vals) != coils.count:
                raise ValueError(
                    f"'{name}' has {len(vals)} values but coils.count = {coils.count}: "
                    "give one value per coil"
                )
            if not all(math.isfinite(x) for x in vals):
                raise ValueError(f"'{name}' holds a value that is not finite")
        return v

    def to_magpylib(self, currents=None, loops=(8, 8)):
        """The coil array as a ``magpylib.Collection`` of current loops
        (:func:`magsus.interop.magpylib.to_magpylib`; 8 x 8 loops per winding, within 1e-6 of
        the field engine away from the windings).

        Parameters
        ----------
        currents : sequence of float, optional
            Current of each coil in A when ``coils.turns`` is given, else in ampere-turns;
            default 1 (A or A-turn) in every coil.
        """
        from magsus.interop.magpylib import to_magpylib
        from magsus.systems.planar_array.coefficients import coil_array

        n = self.coils.count
        cur = [1.0] * n if currents is None else list(currents)
        if len(cur) != n:
            raise ValueError(f"currents must be {n} values, one per coil")
        turns = self.coils.turns or 1.0
        return to_magpylib(list(coil_array(self)), [c * turns for c in cur], loops=loops)

    @model_validator(mode="after")
    def _name(self) -> LgmssSystem:
        if not self.name:
            raise ValueError("name must not be empty")
        return self


def load_lgmss(name_or_path: str | Path) -> LgmssSystem:
    """Load a built-in planar-array system (``lgmss-5coil`` ...) or a TOML file.

    Raises
    ------
    magsus.errors.ConfigError
        Naming the file and the offending key.
    """
    return load_system(LgmssSystem, name_or_path)


__all__ = [
    "FIELD_NAMES",
    "MIN_COILS",
    "MAX_COILS",
    "CoreConfig",
    "CoilsConfig",
    "PublishedConfig",
    "LgmssSystem",
    "load_lgmss",
]
