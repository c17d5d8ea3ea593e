"""The radial-bearing file format: a reluctance actuator or radial bearing described in TOML
(Meeker 1996 ch. 3), validated with one clear error per file and key.

A file gives the defaults ``area`` (m^2), ``turns`` and ``gap`` (m), optional ``units``
(``"SI"`` or ``"nondimensional"``: the latter sets mu0 = 1 as in Appendix A) and
``directions``, and a list ``[[poles]]`` with an ``angle_deg`` each (radial bearing, eq. 3.16)
or a ``gap_gradient`` each (any gap map, eq. 3.27). :func:`load_actuator` reads a built-in name
or a file and builds the :class:`~magsus.actuators.circuit.ReluctanceActuator`.
"""

from __future__ import annotations

from typing import ClassVar, Literal

import numpy as np
from pydantic import field_validator, model_validator

from magsus.actuators.circuit import (
    ReluctanceActuator,
    force_scale_problem,
    radial_bearing,
)
from magsus.config import StrictModel, load_system, positive_or_absent
from magsus.constants import MU0
from magsus.errors import ConfigError
from magsus.systems.radial_bearing.loop_schema import (
    AmplifierModel,
    ControllerModel,
    PlantModel,
    SensorModel,
)

MAX_CURRENT = 1e5
"""Largest |current| of a coil, A."""

MAX_POLES = 64
"""Largest pole count of a TOML actuator (128 poles take seconds, 256 half a minute)."""

MAX_ANGLE_DEG = 360.0
"""Largest |angle_deg| of a pole (one turn either way)."""

MIN_POLE_SEPARATION_DEG = 1e-6
"""Poles closer than this (degrees) are at the same place."""

MAX_GAP_GRADIENT = 1e6
"""Largest |dg_j/dx_q| of a ``gap_gradient`` entry (m/m, or m/rad for a rotation)."""


class PoleModel(StrictModel):
    """One pole of a reluctance actuator in a TOML file (``[[poles]]``).

    Give ``angle_deg`` (radial bearing, eq. 3.16) or ``gap_gradient`` (dg/dx_q per rotor
    coordinate, eq. 3.27). ``area`` (m^2), ``turns`` and ``gap`` (m) default to the
    top-level values.
    """

    angle_deg: float | None = None
    gap_gradient: list[float] | None = None
    area: float | None = None
    turns: float | None = None
    gap: float | None = None

    _area = field_validator("area")(
        classmethod(lambda cls, v: positive_or_absent(v, "pole-face area"))
    )
    _gap = field_validator("gap")(
        classmethod(lambda cls, v: positive_or_absent(v, "nominal air gap"))
    )
    _turns = field_validator("turns")(
        classmethod(lambda cls, v: positive_or_absent(v, "number of turns"))
    )

    @field_validator("angle_deg")
    @classmethod
    def _angle(cls, v):
        if v is not None and not abs(v) <= MAX_ANGLE_DEG:
            raise ValueError(
                f"a pole angle must be between -{MAX_ANGLE_DEG:g} and "
                f"{MAX_ANGLE_DEG:g} degrees (got {v:g})"
            )
        return v

    @field_validator("gap_gradient")
    @classmethod
    def _gradient(cls, v):
        if v is not None:
            if not v:
                raise ValueError(
                    "gap_gradient is empty: give dg/dx_q for at least one rotor "
                    "coordinate (eq. 3.27)"
                )
            big = [g for g in v if not abs(g) <= MAX_GAP_GRADIENT]
            if big:
                raise ValueError(
                    f"|dg/dx| = {abs(big[0]):g} is outside any physical range "
                    f"(at most {MAX_GAP_GRADIENT:g}: a gap changes by about the "
                    "displacement, or by lever arm x rotation)"
                )
        return v

    @model_validator(mode="after")
    def _one_geometry(self):
        if (self.angle_deg is None) == (self.gap_gradient is None):
            raise ValueError(
                "give exactly one of angle_deg (radial bearing) or gap_gradient (general gap map)"
            )
        return self


B_SAT_RANGE = (0.05, 5.0)
"""Accepted saturation flux density, T (soft ferrites ~0.4 T, silicon iron ~1.6 T, cobalt iron
~2.4 T; the App. A form uses b_sat = 1 in its own unit)."""

MAX_BIAS_FLUX = 5.0
"""Largest bias flux density accepted, T."""


class OperatingPointModel(StrictModel):
    """``[operating_point]``: the bias and the current law of a bearing (Meeker 1996 eq. 6.12;
    Schweitzer & Maslen ch. 4).

    Give ``bias_currents`` (A, one per coil) or ``bias_flux`` (T, the largest pole-face flux
    density of the bias) with ``bias_pattern`` (``"NSNS"``, ``"NNSS"`` or one N/S letter per
    pole). ``wiring`` says how the control inputs u drive the coils, ``i = i_bias + W u``:
    ``"bias-linearization"`` (the generalized bias linearization for this bias: u in newtons,
    W in A/N) or a matrix of one row per coil and one column per input (A per A, e.g.
    differential driving of opposed horseshoes). ``b_sat`` (T) bounds the load capacity;
    ``coil_resistance`` (ohm, one value or one per coil) gives the copper loss.
    """

    bias_currents: list[float] | None = None
    bias_flux: float | None = None
    bias_pattern: str | None = None
    wiring: str | list[list[float]] = "bias-linearization"
    b_sat: float | None = None
    coil_resistance: float | list[float] | None = None

    @field_validator("bias_currents")
    @classmethod
    def _currents(cls, v):
        if v is not None:
            if not v:
                raise ValueError("bias_currents is empty: give one current per coil (A)")
            big = [c for c in v if not abs(c) <= MAX_CURRENT]
            if big:
                raise ValueError(
                    f"|{big[0]:g}| A is outside any physical range (at most "
                    f"{MAX_CURRENT:g} A per coil)"
                )
        return v

    @field_validator("bias_flux")
    @classmethod
    def _flux(cls, v):
        if v is not None and not 0 < v <= MAX_BIAS_FLUX:
            raise ValueError(f"must be between 0 and {MAX_BIAS_FLUX:g} T (got {v:g})")
        return v

    @field_validator("bias_pattern")
    @classmethod
    def _pattern(cls, v):
        if v is not None and (not v or set(v.upper()) - {"N", "S"}):
            raise ValueError(f"must be letters N and S, e.g. 'NSNS' (got {v!r})")
        return v

    @field_validator("wiring")
    @classmethod
    def _wiring(cls, v):
        if isinstance(v, str):
            if v != "bias-linearization":
                raise ValueError(
                    'must be "bias-linearization" or a matrix with one row per '
                    f"coil and one column per control input (got {v!r})"
                )
            return v
        if not v or not v[0] or any(len(r) != len(v[0]) for r in v):
            raise ValueError(
                "a wiring matrix needs one row per coil, every row with the same "
                "number of columns (one per control input)"
            )
        if any(not abs(x) <= 1e6 for r in v for x in r):
            raise ValueError(
                "wiring entries are amperes per ampere of control input: at most 1e6 in size"
            )
        return v

    @field_validator("b_sat")
    @classmethod
    def _bsat(cls, v):
        if v is not None and not B_SAT_RANGE[0] <= v <= B_SAT_RANGE[1]:
            raise ValueError(
                f"must be between {B_SAT_RANGE[0]:g} and {B_SAT_RANGE[1]:g} T "
                f"(silicon iron saturates near 1.6 T; got {v:g})"
            )
        return v

    @field_validator("coil_resistance")
    @classmethod
    def _resistance(cls, v):
        vals = v if isinstance(v, list) else ([] if v is None else [v])
        if any(not 0 < r <= 1e6 for r in vals):
            raise ValueError("coil resistances must be positive (ohm, at most 1e6)")
        return v

    @model_validator(mode="after")
    def _one_bias(self):
        if (self.bias_currents is None) == (self.bias_flux is None):
            raise ValueError(
                "give either bias_currents (A, one per coil) or bias_flux (T) with bias_pattern"
            )
        if self.bias_flux is not None and self.bias_pattern is None:
            raise ValueError(
                'bias_flux needs bias_pattern (e.g. "NSNS": the sign of the '
                "bias current of each pole)"
            )
        if self.bias_currents is not None and self.bias_pattern is not None:
            raise ValueError(
                "bias_pattern scales a pattern to bias_flux; with bias_currents leave it out"
            )
        return self


class ReluctanceActuatorModel(StrictModel):
    """A reluctance actuator / radial bearing described in TOML (Meeker 1996 ch. 3).

    Keys: ``name``, ``description``, ``source``, ``units`` ("SI" or "nondimensional": the
    latter sets mu0 = 1 as in Appendix A), ``directions`` (default ["x", "y"]), defaults
    ``area`` (m^2), ``turns``, ``gap`` (m), and a list ``[[poles]]``; optional tables
    ``[operating_point]`` and, for the closed loop, ``[plant]``, ``[amplifier]``, ``[sensor]``,
    ``[controller]`` (:mod:`.loop_schema`).

    Checks beyond the types: at most :data:`MAX_POLES` poles; pole angles within
    +-:data:`MAX_ANGLE_DEG` and at least :data:`MIN_POLE_SEPARATION_DEG` apart; direction
    labels non-blank and distinct, and exactly ["x", "y"] (in this order, eq. 3.16) for a
    radial bearing; |gap_gradient| entries at most :data:`MAX_GAP_GRADIENT`.
    :func:`load_actuator` adds the checks on the built force matrices
    (:func:`force_scale_problem`).
    """

    toml_kind: ClassVar[str | None] = "reluctance actuator / bearing (magsus bearing)"

    kind: Literal["radial-bearing"] = "radial-bearing"
    name: str = ""
    description: str = ""
    source: str = ""
    units: str = "SI"
    directions: list[str] | None = None
    area: float | None = None
    turns: float | None = None
    gap: float | None = None
    poles: list[PoleModel]
    operating_point: OperatingPointModel | None = None
    plant: PlantModel | None = None
    amplifier: AmplifierModel | None = None
    sensor: SensorModel | None = None
    controller: ControllerModel | None = None

    @field_validator("units")
    @classmethod
    def _units(cls, v):
        if v not in ("SI", "nondimensional"):
            raise ValueError("units must be 'SI' or 'nondimensional'")
        return v

    _area = field_validator("area")(
        classmethod(lambda cls, v: positive_or_absent(v, "pole-face area"))
    )
    _gap = field_validator("gap")(
        classmethod(lambda cls, v: positive_or_absent(v, "nominal air gap"))
    )
    _turns = field_validator("turns")(
        classmethod(lambda cls, v: positive_or_absent(v, "number of turns"))
    )

    @field_validator("directions")
    @classmethod
    def _directions(cls, v):
        if v is None:
            return v
        if not v:
            raise ValueError(
                'directions is empty: name at least one rotor coordinate, e.g. ["x", "y"]'
            )
        blank = [j + 1 for j, d in enumerate(v) if not d.strip()]
        if blank:
            raise ValueError(
                f"direction {blank[0]} has an empty name: every rotor coordinate "
                "needs a label (x, y, beta, ...)"
            )
        dup = sorted({d for d in v if v.count(d) > 1})
        if dup:
            raise ValueError(
                f"direction {dup[0]!r} is named more than once: each direction is "
                "one rotor coordinate and needs its own label"
            )
        return v

    @field_validator("poles")
    @classmethod
    def _pole_count(cls, v):
        if len(v) > MAX_POLES:
            raise ValueError(
                f"{len(v)} poles: at most {MAX_POLES} poles are supported (the "
                "analysis time grows steeply with the pole count)"
            )
        return v

    @model_validator(mode="after")
    def _consistent(self):
        radial = [p.angle_deg is not None for p in self.poles]
        if any(radial) and not all(radial):
            raise ValueError("mix of angle_deg and gap_gradient poles: use one form")
        if radial and all(radial):
            ang = np.mod(np.array([float(p.angle_deg) for p in self.poles]), 360.0)
            d = np.abs(ang[:, None] - ang[None, :])
            d = np.minimum(d, 360.0 - d)
            d[np.diag_indices_from(d)] = np.inf
            i, j = divmod(int(np.argmin(d)), d.shape[1])
            if d[i, j] < MIN_POLE_SEPARATION_DEG:
                i, j = min(i, j), max(i, j)
                raise ValueError(
                    f"poles {i + 1} and {j + 1} are at the same angle "
                    f"({self.poles[i].angle_deg:g} and {self.poles[j].angle_deg:g} deg, "
                    f"{d[i, j]:.3g} deg apart): two poles cannot share a place"
                )
            if (
                self.directions
                and len(self.directions) == 2
                and list(self.directions) != ["x", "y"]
            ):
                raise ValueError(
                    f"directions = {list(self.directions)!r}: a radial bearing "
                    '(angle_deg poles) has the directions ["x", "y"] in this '
                    "order (gaps g_j = g_o - x cos Theta_j - y sin Theta_j, "
                    "eq. 3.16)"
                )
        k = (
            len(self.directions)
            if self.directions
            else (2 if all(radial) else len(self.poles[0].gap_gradient or []))
        )
        if not all(radial):
            for j, p in enumerate(self.poles):
                if len(p.gap_gradient or []) != k:
                    raise ValueError(
                        f"pole {j + 1}: gap_gradient needs {k} entries (one per direction)"
                    )
        if all(radial) and self.directions and len(self.directions) != 2:
            raise ValueError("a radial bearing (angle_deg poles) has directions x, y only")
        if len(self.poles) < k + 1:
            raise ValueError(
                f"{len(self.poles)} poles cannot produce all forces in {k} "
                f"directions: at least k + 1 = {k + 1} poles are needed "
                "(Meeker 1996, Corollary 5.1)"
            )
        for j, p in enumerate(self.poles):
            for key in ("area", "turns", "gap"):
                if getattr(p, key) is None and getattr(self, key) is None:
                    raise ValueError(
                        f"pole {j + 1}: no {key} (give it per pole or at the top level)"
                    )
        op = self.operating_point
        n = len(self.poles)
        if op is not None:
            if op.bias_currents is not None and len(op.bias_currents) != n:
                raise ValueError(
                    f"operating_point.bias_currents has {len(op.bias_currents)} "
                    f"values for {n} coils: give one per coil"
                )
            if op.bias_pattern is not None and n % len(op.bias_pattern):
                raise ValueError(
                    f"operating_point.bias_pattern {op.bias_pattern!r} does not "
                    f"repeat evenly over {n} poles: give one letter per pole or "
                    "a pattern whose length divides the pole count"
                )
            if not isinstance(op.wiring, str) and len(op.wiring) != n:
                raise ValueError(
                    f"operating_point.wiring has {len(op.wiring)} rows for {n} "
                    "coils: give one row per coil"
                )
            if isinstance(op.coil_resistance, list) and len(op.coil_resistance) != n:
                raise ValueError(
                    f"operating_point.coil_resistance has "
                    f"{len(op.coil_resistance)} values for {n} coils"
                )
        if self.plant is not None and self.plant.static_load is not None:
            if len(self.plant.static_load) != k:
                raise ValueError(
                    f"plant.static_load has {len(self.plant.static_load)} values for {k} "
                    "directions: give one force per direction (N)"
                )
        return self

    def build(self) -> ReluctanceActuator:
        """The :class:`ReluctanceActuator` described."""

        def val(p, key):
            own = getattr(p, key)
            return float(own if own is not None else getattr(self, key))

        area = np.array([val(p, "area") for p in self.poles])
        turns = np.array([val(p, "turns") for p in self.poles])
        gap = np.array([val(p, "gap") for p in self.poles])
        mu0 = 1.0 if self.units == "nondimensional" else MU0
        if self.poles[0].angle_deg is not None:
            ang = [float(p.angle_deg) for p in self.poles]
            return radial_bearing(ang, area, turns, gap, mu0=mu0, name=self.name)
        G = np.array([p.gap_gradient for p in self.poles], dtype=float)
        dirs = tuple(self.directions) if self.directions else ()
        return ReluctanceActuator(area, turns, gap, G, dirs, mu0, self.name)


def load_actuator(name_or_path: str) -> tuple[ReluctanceActuator, ReluctanceActuatorModel]:
    """Load a built-in system (e.g. ``sym8``, ``asym6``, ``sym4``, ``act3dof``) or a TOML file.

    After building the circuit, the force matrices M_j (eq. 3.14) must be finite, the force
    scale of the strongest pole inside :data:`FORCE_SCALE_RANGE` and the M_j not all zero
    (:func:`force_scale_problem`).

    Raises
    ------
    ConfigError
        Naming the file and the offending key (or, for the force matrices, what is wrong).
    """
    model = load_system(ReluctanceActuatorModel, name_or_path)
    try:
        act = model.build()
    except ConfigError as exc:
        raise ConfigError(exc.message, source=str(name_or_path), key=exc.key) from None
    with np.errstate(all="ignore"):
        M = act.M()
        finite = bool(np.all(np.isfinite(M)))
    if not finite:
        raise ConfigError(
            "the force matrices M_j (eq. 3.14) overflow to non-finite values: "
            "area, turns and gap are outside any physical range (SI units: "
            "m^2, turns, m)",
            source=str(name_or_path),
        )
    problem = force_scale_problem(act, M)
    if problem:
        raise ConfigError(problem, source=str(name_or_path))
    return act, model
