"""Validated descriptions of the Hebbale & Taylor rotor-bearing systems (Tables 1-3).

The built-in systems are ``rotor-single-magnet``, ``rotor-two-magnet`` and
``rotor-four-magnet`` (``magsus/data/rotor-*.toml``). All values are SI; angles in degrees
are named ``*_deg``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from pydantic import Field, ValidationInfo, field_validator, model_validator

from magsus.config import StrictModel, load_system, positive_or_absent
from magsus.constants import G

Kind = Literal["single-magnet", "two-magnet", "four-magnet"]

N_MAGNETS = {"single-magnet": 1, "two-magnet": 2, "four-magnet": 4}
N_STATES = {"single-magnet": 3, "two-magnet": 4, "four-magnet": 8}
INPUT_NAMES = {
    "single-magnet": "dE",
    "two-magnet": "dE_top, dE_bottom",
    "four-magnet": "dE_top, dE_right, dE_bottom, dE_left",
}

GAP_RANGE = (1e-6, 0.05)
"""Admissible nominal gap Delta, m: the range in which
:func:`magsus.systems.rotor.models.balance_gap` searches the lift balance. The magnetic-circuit
model (App. A) holds for gaps small against the pole faces; a given ``gap`` outside this range
is most likely a unit slip (mm typed as m)."""

MAX_POLE = 1e5
"""Largest design pole magnitude, 1/s (16 kHz): beyond the bandwidth of any magnetic-bearing
amplifier and sensor (a few kHz), and pole placement loses accuracy beyond it (measured on
``rotor-two-magnet``: at 1e6 1/s the slow poles -100 +- 100j come out at -100 +- 96j; at 1e9
1/s the equilibrium solve with the resulting gains is singular)."""

MIN_POLE_RATE = 1e-3
"""Smallest admissible decay rate -Re(pole), 1/s (time constant 1000 s): slower poles give a
closed loop that is numerically marginal (e.g. -1e-300 1/s)."""

MAX_HARMONICS = 500
"""Largest number of Fourier harmonics of the pole field (eq B.1). Runtime grows about
linearly: a plain ``magsus rotor`` takes ~5 s with 500 and ~52 s with 5000 (25 converge to the
paper's numbers, ``docs/rotor.md``)."""

DIRECTION_SCALE = (1e-100, 1e100)
"""Largest |component| of an input direction outside this range is rescaled to 1: the scale of
a direction is immaterial (K = v k with k ~ 1/|v|), but 1e-320 or 1e300 under/overflow the
design."""


def normalised_direction(v) -> tuple[float, float]:
    """An input direction ``(v1, v2)`` with its scale made representable.

    The design ``K = v k`` (Hebbale & Taylor, "choosing an arbitrary vector") depends on the
    direction only, so a direction whose largest |component| lies outside
    :data:`DIRECTION_SCALE` is divided by that component first (then 1e-320, 1e-320 becomes
    1, 1). Directions of ordinary size are returned unchanged (the printed 3:1 stays (3, 1)).

    Raises
    ------
    ValueError
        For a non-finite or zero direction.
    """
    a, b = (float(x) for x in v)
    if not (math.isfinite(a) and math.isfinite(b)):
        raise ValueError("input direction must be two finite numbers")
    big = max(abs(a), abs(b))
    if big == 0:
        raise ValueError("input direction must not be the zero vector")
    lo, hi = DIRECTION_SCALE
    if not lo <= big <= hi:
        a, b = a / big, b / big
    return a, b


def _iron(v: float) -> float:
    """A relative permeability of the magnetic circuit (App. A, eq A.2) must be at least 1."""
    if v < 1.0:
        raise ValueError(
            f"relative permeability {v:g} is below 1 (a diamagnetic material): "
            "the magnetic circuit of an attractive bearing is iron, mu_r >= 1"
        )
    return v


class RotorSpec(StrictModel):
    """The suspended mass / rotor (Table 1 and 2).

    Attributes
    ----------
    mass : float
        M, kg.
    diameter : float, optional
        D, m (needed for eddy currents).
    path_length : float
        L2, flux path length in the rotor, m.
    relative_permeability : float
        mu_r2.
    conductivity : float, optional
        sigma, S/m (needed for eddy currents).
    """

    mass: float
    diameter: float | None = None
    path_length: float
    relative_permeability: float
    conductivity: float | None = None

    @field_validator("mass", "diameter", "path_length", "relative_permeability", "conductivity")
    @classmethod
    def _pos(cls, v, info: ValidationInfo):
        return positive_or_absent(v, info.field_name)

    @field_validator("relative_permeability")
    @classmethod
    def _iron(cls, v):
        return _iron(v)


class MagnetSpec(StrictModel):
    """One electromagnet (all magnets of a bearing are identical, Table 2).

    Attributes
    ----------
    turns : float
        N.
    pole_area : float
        A, pole face area, m^2.
    pole_width : float, optional
        W, axial width of a pole face, m (eddy model, App. B).
    pole_corner_near, pole_corner_far : float, optional
        a and b, arc lengths of the pole corners from the magnet axis, m (eq B.1).
    pole_angle_deg : float
        theta, pole angle from the magnet axis, degrees (gap change y cos(theta)).
    core_path_length : float
        L1, m.
    core_relative_permeability : float
        mu_r1.
    resistance : float
        R, ohm.
    """

    turns: float
    pole_area: float
    pole_width: float | None = None
    pole_corner_near: float | None = None
    pole_corner_far: float | None = None
    pole_angle_deg: float = 0.0
    core_path_length: float
    core_relative_permeability: float
    resistance: float

    @field_validator(
        "turns",
        "pole_area",
        "pole_width",
        "pole_corner_near",
        "pole_corner_far",
        "core_path_length",
        "core_relative_permeability",
        "resistance",
    )
    @classmethod
    def _pos(cls, v, info: ValidationInfo):
        return positive_or_absent(v, info.field_name)

    @field_validator("core_relative_permeability")
    @classmethod
    def _iron(cls, v):
        return _iron(v)

    @field_validator("pole_angle_deg")
    @classmethod
    def _angle(cls, v):
        if not (0.0 <= v < 90.0):
            raise ValueError("must be in [0, 90) degrees")
        return v

    @model_validator(mode="after")
    def _corners(self):
        a, b = self.pole_corner_near, self.pole_corner_far
        if (a is None) != (b is None):
            raise ValueError("give both pole_corner_near and pole_corner_far, or neither")
        if a is not None and b <= a:
            raise ValueError(f"pole_corner_far ({b}) must exceed pole_corner_near ({a})")
        return self


class EddySpec(StrictModel):
    """Appendix B settings: number of Fourier harmonics of the pole field (eq B.1)."""

    harmonics: int = 25

    @field_validator("harmonics")
    @classmethod
    def _h(cls, v):
        if not (1 <= v <= MAX_HARMONICS):
            raise ValueError(
                f"must be between 1 and {MAX_HARMONICS} (got {v}): the run time "
                f"grows with the harmonics (~5 s for {MAX_HARMONICS}, ~52 s for "
                "5000) and 25 already give the paper's forces"
            )
        return v


class ControlSpec(StrictModel):
    """Pole-placement targets and the published gain matrix.

    Attributes
    ----------
    poles : list of [re, im]
        Design poles, 1/s (per axis for the four-magnet bearing).
    input_direction_y, input_direction_x : list of float, optional
        Direction (dE_top, dE_bottom) resp. (dE_right, dE_left) that turns the two-input
        design into a single-input one ("the direct method of choosing an arbitrary vector").
    published_gains : list of rows
        The printed K (E = E0 + K X).
    """

    poles: list[tuple[float, float]]
    input_direction_y: tuple[float, float] | None = None
    input_direction_x: tuple[float, float] | None = None
    published_gains: list[list[float]] = Field(default_factory=list)

    @field_validator("poles")
    @classmethod
    def _poles(cls, v):
        for re, im in v:
            if not (math.isfinite(re) and math.isfinite(im)):
                raise ValueError("poles must be finite")
            if not re < 0:
                raise ValueError(
                    f"design pole {re:g}{im:+g}j is not in the left half plane: "
                    "state feedback must place every pole at a negative real "
                    "part (a stable closed loop)"
                )
            if math.hypot(re, im) > MAX_POLE:
                raise ValueError(
                    f"design pole {re:g}{im:+g}j 1/s is beyond any realisable "
                    f"bandwidth: |pole| must be at most {MAX_POLE:g} 1/s (16 kHz; "
                    "magnetic-bearing amplifiers and sensors reach a few kHz, and "
                    "pole placement loses accuracy beyond it)"
                )
            if -re < MIN_POLE_RATE:
                raise ValueError(
                    f"design pole {re:g}{im:+g}j 1/s decays too slowly: the real "
                    f"part must be at most -{MIN_POLE_RATE:g} 1/s (a time constant "
                    "of at most 1000 s); slower poles make a numerically marginal "
                    "closed loop"
                )
        conj = sorted((round(r, 9), round(i, 9)) for r, i in v)
        if conj != sorted((round(r, 9), round(-i, 9)) for r, i in v):
            raise ValueError("complex poles must come in conjugate pairs")
        return v

    @field_validator("input_direction_y", "input_direction_x")
    @classmethod
    def _dir(cls, v):
        return None if v is None else normalised_direction(v)


class RotorSystem(StrictModel):
    """A rotor-bearing system of Hebbale & Taylor (one, two or four magnets).

    ``kind = "rotor"`` with ``layout`` ("single-magnet", "two-magnet" or "four-magnet");
    files written before the kind key gave the layout as ``kind`` and are still read.
    """

    toml_kind: ClassVar[str | None] = "rotor-bearing system (magsus rotor)"

    name: str
    source: str = ""
    kind: Literal["rotor"] = "rotor"
    layout: Kind
    gravity: float = G  # m/s^2 (magsus.constants.G)
    voltages: list[float]
    gap: float | Literal["balance"] = "balance"
    rotor: RotorSpec
    magnet: MagnetSpec
    eddy: EddySpec = EddySpec()
    control: ControlSpec

    @model_validator(mode="before")
    @classmethod
    def _layout_given_as_kind(cls, data):
        """``kind = "two-magnet"`` (the older form) means ``layout = "two-magnet"``."""
        if (
            isinstance(data, dict)
            and isinstance(data.get("kind"), str)
            and data["kind"] in N_MAGNETS
        ):
            data = dict(data)
            layout = data.pop("kind")
            if data.get("layout", layout) != layout:
                raise ValueError(
                    f"kind = {layout!r} (the older way to give the layout) and "
                    f'layout = {data["layout"]!r} disagree: give kind = "rotor" '
                    "and one layout"
                )
            data["layout"], data["kind"] = layout, "rotor"
        return data

    @field_validator("gravity")
    @classmethod
    def _g(cls, v):
        return positive_or_absent(v, "gravity")

    @field_validator("gap", mode="before")
    @classmethod
    def _gap_text(cls, v):
        if isinstance(v, str) and v != "balance":
            raise ValueError(f'must be a nominal gap in m or "balance" (got {v!r})')
        return v

    @field_validator("gap")
    @classmethod
    def _gap(cls, v):
        if v != "balance":
            positive_or_absent(v, "gap")
            lo, hi = GAP_RANGE
            if not lo <= v <= hi:
                raise ValueError(
                    f"nominal gap {v:g} m is outside {lo * 1e6:g} um .. {hi * 1e3:g} mm: the "
                    "magnetic-circuit model (App. A) holds for gaps small against the pole "
                    'faces (the paper\'s is 1 mm; lengths are in m), or write "balance"'
                )
        return v

    @model_validator(mode="after")
    def _consistent(self):
        n = N_MAGNETS[self.layout]
        if len(self.voltages) != n:
            raise ValueError(
                f"voltages: a {self.layout} system needs {n} voltages, got {len(self.voltages)}"
            )
        if self.voltages[0] <= 0:
            raise ValueError(
                "voltages: the top magnet voltage must be positive to carry the weight"
            )
        for j, e in enumerate(self.voltages):
            if e < 0:
                raise ValueError(
                    f"voltages[{j}] = {e:g} V is negative: give bias voltages >= 0 (a negative "
                    "bias only reverses the coil connection, the force ~ I^2 attracts either "
                    "way; the sign conventions of the bias currents E0/R (eqs 17, 22) and of "
                    "the design's input directions take E0 >= 0)"
                )
        if self.layout == "single-magnet" and self.gap != "balance":
            raise ValueError(
                "gap: the single-magnet gap follows from the weight balance "
                '(eq 16); write gap = "balance" or leave it out'
            )
        _check_circuit(self)
        if self.layout == "single-magnet":
            _check_single_balance(self)
        c = self.control
        if self.layout != "four-magnet" and c.input_direction_x is not None:
            raise ValueError(
                f"control.input_direction_x: a {self.layout} system has no x-axis "
                "design (only the four-magnet bearing has right and left "
                "magnets); remove the key"
            )
        if self.layout == "single-magnet" and c.input_direction_y is not None:
            raise ValueError(
                "control.input_direction_y: the single magnet has one input, "
                "there is no direction to choose; remove the key"
            )
        n_states = N_STATES[self.layout]
        if len(self.control.poles) != (4 if self.layout != "single-magnet" else 3):
            raise ValueError(
                f"control.poles: need {4 if n > 1 else 3} poles for a "
                f"{self.layout} system (per axis)"
            )
        shape = f"shape ({n} x {n_states}): one row per input ({INPUT_NAMES[self.layout]})"
        for row in self.control.published_gains:
            if len(row) != n_states:
                raise ValueError(
                    f"control.published_gains: rows need {n_states} entries "
                    f"for a {self.layout} system, {shape}"
                )
        rows = len(self.control.published_gains)
        if rows and rows != n:
            raise ValueError(
                f"control.published_gains: a {self.layout} system has {n} gain "
                f"row{'s' if n > 1 else ''}, {shape}; got {rows}"
            )
        if n > 1:
            m = self.magnet
            if None in (self.rotor.diameter, self.rotor.conductivity):
                raise ValueError(
                    "rotor.diameter and rotor.conductivity are needed for the "
                    "eddy-current model of a bearing"
                )
            if None in (m.pole_width, m.pole_corner_near, m.pole_corner_far):
                raise ValueError(
                    "magnet.pole_width, pole_corner_near and pole_corner_far "
                    "are needed for the eddy-current model of a bearing"
                )
            if m.pole_corner_far >= math.pi * self.rotor.diameter / 4:
                raise ValueError(
                    "magnet.pole_corner_far must be less than a quarter of the "
                    "rotor circumference (pi D / 4)"
                )
            # the pole faces span the angles 2 a / D .. 2 b / D from the magnet axis (eq B.1,
            # phi = 2 x / D); the pole angle theta (gap change y cos theta) lies on them
            lo, hi = (
                math.degrees(2 * s / self.rotor.diameter)
                for s in (m.pole_corner_near, m.pole_corner_far)
            )
            if not lo <= m.pole_angle_deg <= hi:
                raise ValueError(
                    f"magnet.pole_angle_deg: {m.pole_angle_deg:g} deg lies outside the pole "
                    f"faces, which span {lo:.3g} .. {hi:.3g} deg from the magnet axis "
                    "(angle = 2 s / D for the arc lengths s = magnet.pole_corner_near .. "
                    f"pole_corner_far on a rotor of diameter D = {self.rotor.diameter:g} m, "
                    "rotor.diameter)"
                )
            if self.voltages[0] ** 2 <= self.voltages[2 if n == 4 else 1] ** 2:
                raise ValueError(
                    "voltages: the top magnet must be stronger than the bottom "
                    "one to carry the weight"
                )
        return self


def _check_circuit(s: RotorSystem) -> None:
    """The circuit constants ``alpha = mu0 N^2 A`` and ``beta = L1/mu_r1 + L2/mu_r2`` of App. A
    (eqs A.2-A.4) must be finite and positive (``turns = 1e300`` overflows ``N^2``)."""
    from magsus.systems.rotor import electromagnet as em

    m, r = s.magnet, s.rotor
    try:
        with np.errstate(all="ignore"):
            alpha, beta = (
                float(x)
                for x in em.circuit_constants(
                    float(m.turns),
                    m.pole_area,
                    m.core_path_length,
                    m.core_relative_permeability,
                    r.path_length,
                    r.relative_permeability,
                )
            )
    except (OverflowError, ZeroDivisionError):
        alpha = beta = math.inf
    if not (math.isfinite(alpha) and math.isfinite(beta) and alpha > 0 and beta > 0):
        raise ValueError(
            f"magnet: the circuit constant alpha = mu0 N^2 A (eq A.4) of "
            f"magnet.turns = {m.turns:g} and magnet.pole_area = {m.pole_area:g} "
            "m^2 is not a positive finite number (overflow or underflow): the "
            "values are outside any physical range (SI units)"
        )


def _check_single_balance(s: RotorSystem) -> None:
    """The single-magnet equilibrium gap of eq 16, ``x0 = (I0 sqrt(alpha/(M g)) - beta)/2``
    with ``I0 = E0/R``, must lie in :data:`GAP_RANGE`; otherwise say why (the weight against
    the force ``alpha I0^2 / (2 x + beta)^2`` of eq A.4 at the ends of the range)."""
    from magsus.systems.rotor import electromagnet as em

    m, r = s.magnet, s.rotor
    lo, hi = GAP_RANGE
    w = r.mass * s.gravity
    i0 = s.voltages[0] / m.resistance
    try:
        with np.errstate(all="ignore"):
            alpha, beta = em.circuit_constants(
                float(m.turns),
                m.pole_area,
                m.core_path_length,
                m.core_relative_permeability,
                r.path_length,
                r.relative_permeability,
            )
            x0 = float(em.equilibrium_gap(s.voltages[0], m.resistance, w, alpha, beta))
            f_lo, f_hi = (float(em.force(g, i0, alpha, beta)) for g in (lo, hi))
    except (OverflowError, ZeroDivisionError):
        x0 = f_lo = f_hi = math.inf
    keys = (
        "check rotor.mass, gravity, voltages, magnet.turns, magnet.resistance and the "
        "lengths (SI units: kg, m, V, ohm)"
    )
    if not (math.isfinite(x0) and math.isfinite(f_lo) and math.isfinite(f_hi)):
        raise ValueError(f"the weight balance of eq 16 is not finite (overflow): {keys}")
    if x0 < lo:
        raise ValueError(
            f"no gap balances the weight: M g = {w:.4g} N exceeds the largest "
            f"force the magnet gives at I0 = E0/R = {i0:.4g} A, {f_lo:.4g} N at a "
            f"{lo * 1e6:g} um gap (eq 16 gives x0 = {x0 * 1e3:.4g} mm); {keys}"
        )
    if x0 > hi:
        raise ValueError(
            f"no gap in {lo * 1e6:g} um .. {hi * 1e3:g} mm balances the weight: "
            f"the magnet pulls {f_hi:.4g} N even at {hi * 1e3:g} mm, more than "
            f"M g = {w:.4g} N (eq 16 gives x0 = {x0:.4g} m); {keys}"
        )


def load_rotor_system(name_or_path: str | Path) -> RotorSystem:
    """Load a built-in rotor system (``single-magnet``, ``two-magnet``, ``four-magnet`` or
    the full name ``rotor-...``) or a TOML file; raise ConfigError naming file and key."""
    return load_system(RotorSystem, name_or_path)
