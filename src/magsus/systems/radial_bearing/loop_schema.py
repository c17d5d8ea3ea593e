"""The closed-loop tables of a radial-bearing file: ``[plant]``, ``[amplifier]``, ``[sensor]``
and ``[controller]`` (all optional; :mod:`.closed_loop` and :mod:`.simulation` read them).

The controller reads the measured displacement (m) and commands the control inputs u of the
operating point's wiring, so its gains are in units of u per metre: N/m with the bias
linearization (u in newtons), A/m with a wiring matrix (u in amperes). Types:

* ``"pid"``: ``kp`` (u/m), ``ki`` (u/(m s)), ``kd`` (u s/m), ``derivative_filter_hz``;
* ``"tune"``: the PD that gives a target net ``stiffness`` (N/m) and ``damping`` (N s/m)
  with an ideal amplifier and sensor (``ki`` and ``derivative_filter_hz`` optional);
* ``"transfer-function"``: ``numerator`` and ``denominator`` coefficients (descending powers
  of s, u/m);
* ``"lqr"``: LQR state feedback of the rigid mass with Bryson's weights ``lqr_position``
  (m), ``lqr_velocity`` (m/s), ``lqr_control`` (u), implemented as a PD on the measured
  displacement (``ki`` and ``derivative_filter_hz`` optional).

``sample_rate_hz`` is the rate of the digital controller in the time simulation and
``detection_delay_s`` the time from a coil failure to the switch to its fault-tolerant law.
"""

from __future__ import annotations

from typing import Literal

from pydantic import field_validator, model_validator

from magsus.config import StrictModel, positive_or_absent

MAX_GAIN = 1e12
"""Largest |gain| of a controller key (u/m, u/(m s), u s/m): beyond it no bearing is meant."""

MIN_GAIN = 1e-9
"""Smallest nonzero gain or Bryson size accepted (a subnormal gain only breaks the numerics)."""

MAX_FREQUENCY_HZ = 1e7
"""Largest bandwidth or rate accepted, Hz."""


def _frequency(v: float | None) -> float | None:
    if v is not None and not 0 < v <= MAX_FREQUENCY_HZ:
        raise ValueError(f"must be a positive frequency up to {MAX_FREQUENCY_HZ:g} Hz (got {v:g})")
    return v


class PlantModel(StrictModel):
    """``[plant]``: the rigid mass the bearing carries, ``m x'' = K_x x + K_i u + f``."""

    mass: float
    backup_clearance: float | None = None
    static_load: list[float] | None = None

    _mass = field_validator("mass")(classmethod(lambda cls, v: positive_or_absent(v, "mass")))
    _clear = field_validator("backup_clearance")(
        classmethod(lambda cls, v: positive_or_absent(v, "backup_clearance"))
    )

    @field_validator("static_load")
    @classmethod
    def _load(cls, v):
        if v is not None and not v:
            raise ValueError("static_load is empty: give one force per direction (N)")
        return v


class AmplifierModel(StrictModel):
    """``[amplifier]``: a first-order current loop per coil with bus-voltage and current
    limits (absent keys: ideal)."""

    bandwidth_hz: float | None = None
    voltage: float | None = None
    current_limit: float | None = None

    _bw = field_validator("bandwidth_hz")(classmethod(lambda cls, v: _frequency(v)))
    _v = field_validator("voltage")(classmethod(lambda cls, v: positive_or_absent(v, "voltage")))
    _i = field_validator("current_limit")(
        classmethod(lambda cls, v: positive_or_absent(v, "current_limit"))
    )


class SensorModel(StrictModel):
    """``[sensor]``: a first-order displacement sensor, a delay (Pade in the linear
    analysis) and white measurement noise (in the simulation)."""

    bandwidth_hz: float | None = None
    delay_s: float = 0.0
    pade_order: int = 2
    noise_rms: float = 0.0

    _bw = field_validator("bandwidth_hz")(classmethod(lambda cls, v: _frequency(v)))

    @field_validator("delay_s", "noise_rms")
    @classmethod
    def _non_negative(cls, v):
        if not v >= 0:
            raise ValueError(f"must be zero or positive (got {v:g})")
        return v

    @field_validator("pade_order")
    @classmethod
    def _order(cls, v):
        if not 1 <= v <= 10:
            raise ValueError(f"must be between 1 and 10 (got {v})")
        return v


CONTROLLER_KEYS = {
    "pid": ({"kp"}, {"ki", "kd", "derivative_filter_hz"}),
    "tune": ({"stiffness", "damping"}, {"ki", "derivative_filter_hz"}),
    "transfer-function": ({"numerator", "denominator"}, set()),
    "lqr": ({"lqr_position", "lqr_velocity", "lqr_control"}, {"ki", "derivative_filter_hz"}),
}
"""Per controller type: (required keys, optional keys); ``sample_rate_hz`` and
``detection_delay_s`` belong to every type."""

GAIN_KEYS = (
    "kp",
    "ki",
    "kd",
    "stiffness",
    "damping",
    "lqr_position",
    "lqr_velocity",
    "lqr_control",
)


class ControllerModel(StrictModel):
    """``[controller]``: the feedback law (module docstring)."""

    type: Literal["pid", "tune", "transfer-function", "lqr"]
    kp: float | None = None
    ki: float | None = None
    kd: float | None = None
    derivative_filter_hz: float | None = None
    stiffness: float | None = None
    damping: float | None = None
    numerator: list[float] | None = None
    denominator: list[float] | None = None
    lqr_position: float | None = None
    lqr_velocity: float | None = None
    lqr_control: float | None = None
    sample_rate_hz: float = 10_000.0
    detection_delay_s: float = 1e-3

    _fd = field_validator("derivative_filter_hz", "sample_rate_hz")(
        classmethod(lambda cls, v: _frequency(v))
    )

    @field_validator(*GAIN_KEYS)
    @classmethod
    def _gain(cls, v, info):
        if v is None:
            return v
        if info.field_name in ("ki", "kd"):
            if not (v == 0 or MIN_GAIN <= v <= MAX_GAIN):
                raise ValueError(f"must be 0 or between {MIN_GAIN:g} and {MAX_GAIN:g} (got {v:g})")
        elif not 0 < v:
            raise ValueError(f"must be positive (got {v:g})")
        elif not MIN_GAIN <= v <= MAX_GAIN:
            raise ValueError(f"must be between {MIN_GAIN:g} and {MAX_GAIN:g} (got {v:g})")
        return v

    @field_validator("numerator", "denominator")
    @classmethod
    def _coefficients(cls, v):
        if v is not None:
            if not v or not any(v):
                raise ValueError("give at least one nonzero coefficient (descending powers of s)")
            if any(not abs(c) <= 1e30 for c in v):
                raise ValueError("coefficients must be at most 1e30 in size")
        return v

    @field_validator("detection_delay_s")
    @classmethod
    def _delay(cls, v):
        if not 0 <= v <= 10:
            raise ValueError(f"must be between 0 and 10 s (got {v:g})")
        return v

    @model_validator(mode="after")
    def _keys_of_type(self):
        need, may = CONTROLLER_KEYS[self.type]
        given = {k for k in set().union(*[a | b for a, b in CONTROLLER_KEYS.values()])}
        given = {k for k in given if getattr(self, k) is not None}
        missing = sorted(need - given)
        if missing:
            raise ValueError(
                f'type = "{self.type}" needs {", ".join(missing)} (with type "{self.type}": '
                f"{', '.join(sorted(need))} required, {', '.join(sorted(may)) or 'nothing'} "
                "optional)"
            )
        extra = sorted(given - need - may)
        if extra:
            raise ValueError(
                f"{', '.join(extra)} do{'es' if len(extra) == 1 else ''} not belong to type = "
                f'"{self.type}" (it takes {", ".join(sorted(need | may))})'
            )
        return self
