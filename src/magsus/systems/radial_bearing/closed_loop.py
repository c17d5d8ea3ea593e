"""The closed loop of a bearing axis: rigid mass, amplifier, sensor and controller at the SI
operating point (``magsus bearing --closed-loop``).

The plant is the rigid mass of the operating point (:mod:`.operating_point`),
``m x'' = K_x x + K_i u`` (``K_x = dF/dx``, positive = destabilizing; ``K_i = dF/du``: the
identity in N/N for the bias linearization), every axis at once, so that a coupled layout is
one MIMO loop. Amplifier, sensor and controller come from the file's ``[amplifier]``,
``[sensor]`` and ``[controller]`` tables (:mod:`.loop_schema`), each key overridable by the
keyword of the same name (:func:`loop_settings`). The engine (:mod:`magsus.dynamics.loop`,
:mod:`magsus.dynamics.margins`) gives the closed-loop poles, the margins, the sensitivity peak
and the ISO 14839-3 zone; the dynamic stiffness and damping seen by the rotor,

    F = -(k(w) + j w c(w)) x,   k + j w c = K_i G_a(jw) C(jw) G_s(jw) - K_x,

are the coefficients a rotordynamics code wants, computed by the ROSS export's own
:func:`magsus.interop.ross.bearing_coefficients` (ROSS's sign; at 0 Hz ``k = K_i C(0) - K_x``).

Slew rate (Meeker 1996 App. B): with a decoupling ring (App. B.2) every coil's circuit is
``l_j di_j/dt + R_j i_j = v_j`` with ``l_j = mu0 a_j N_j^2 / g_j`` (eq. B.13), so a bus voltage
``v_o`` bounds ``|di_j/dt| <= (v_o - R_j |i_j|) / l_j`` (eq. B.14, necessary and sufficient);
without the ring eq. B.4 gives the sufficient ``||di/dt||_2 <= v_o / sigma_max(L)``. Both are
reported; the simulation (:mod:`.simulation`) uses the first.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace
from typing import Any

import numpy as np
from pydantic import ValidationError

from magsus.dynamics.controllers import Controller
from magsus.dynamics.loop import TWO_PI, Loop, RigidMass, lag, sensor
from magsus.dynamics.margins import LoopAnalysis, analyze_loop
from magsus.errors import ConfigError
from magsus.results import Result, Serializable
from magsus.systems.radial_bearing.loop_schema import (
    AmplifierModel,
    ControllerModel,
    PlantModel,
    SensorModel,
)
from magsus.systems.radial_bearing.model import RadialBearing
from magsus.systems.radial_bearing.operating_point import OperatingPoint, operating_point

TABLE_PARAMS: dict[str, dict[str, str]] = {
    "plant": {"mass": "mass", "backup_clearance": "backup_clearance", "static_load": "static_load"},
    "amplifier": {
        "bandwidth_hz": "amplifier_bandwidth_hz",
        "voltage": "voltage",
        "current_limit": "current_limit",
    },
    "sensor": {
        "bandwidth_hz": "sensor_bandwidth_hz",
        "delay_s": "sensor_delay_s",
        "pade_order": "pade_order",
        "noise_rms": "noise_rms",
    },
    "controller": {
        "type": "controller_type",
        **{
            k: k
            for k in (
                "kp",
                "ki",
                "kd",
                "derivative_filter_hz",
                "stiffness",
                "damping",
                "numerator",
                "denominator",
                "lqr_position",
                "lqr_velocity",
                "lqr_control",
                "sample_rate_hz",
                "detection_delay_s",
            )
        },
    },
}
"""Per table: file key -> the keyword of :func:`loop_settings` that overrides it."""

PARAMS = tuple(p for table in TABLE_PARAMS.values() for p in table.values())
"""Every keyword of :func:`loop_settings`."""

MODELS = {
    "plant": PlantModel,
    "amplifier": AmplifierModel,
    "sensor": SensorModel,
    "controller": ControllerModel,
}

DYNAMIC_STIFFNESS_HZ = np.logspace(0, np.log10(5000.0), 41)
"""Frequencies of the dynamic stiffness and damping table, Hz (1 Hz to 5 kHz)."""


@dataclass(frozen=True)
class LoopSettings(Serializable):
    """The closed-loop description after the file's tables and the keywords are merged and
    checked: the validated ``[plant]``, ``[amplifier]``, ``[sensor]`` and ``[controller]``
    (their keys as in the file) and the resolved backup clearance (m)."""

    plant: dict[str, Any]
    amplifier: dict[str, Any]
    sensor: dict[str, Any]
    controller: dict[str, Any]
    backup_clearance_m: float
    static_load_N: tuple[float, ...]


def _validated(table: str, data: dict[str, Any], changed: set[str], source: str) -> dict:
    """``data`` validated as the model of ``table``; an error names the keyword when the
    value came from one, else the file key."""
    try:
        return MODELS[table].model_validate(data).model_dump()
    except ValidationError as exc:
        err = exc.errors(include_url=False)[0]
        loc = [p for p in err.get("loc", ()) if isinstance(p, str)]
        key = loc[0] if loc else None
        msg = str(err.get("msg", "invalid value")).removeprefix("Value error, ")
        if err.get("type") == "missing":
            msg = "required key is missing"
        elif err.get("type") == "finite_number":
            msg = "must be a finite number"
        params = TABLE_PARAMS[table]
        if key is not None and params.get(key) in changed:
            param = params[key]
            text = msg if msg.startswith(param) else f"{param}: {msg}"
            raise ConfigError(text, param=param) from None
        if key is None:  # a check across keys: name the keywords that were changed, if any
            given = tuple(params[k] for k in params if params[k] in changed)
            if given:
                raise ConfigError(f"{', '.join(given)}: {msg}", param=given) from None
        raise ConfigError(
            msg, source=source, key=f"{table}.{key}" if key else table, param=None
        ) from None


def loop_settings(bearing: RadialBearing, **overrides: Any) -> LoopSettings:
    """The closed-loop tables of ``bearing``'s file with ``overrides`` (keywords named in
    :data:`TABLE_PARAMS`, None = not given) merged in and checked.

    Raises
    ------
    ConfigError
        An unknown keyword; no mass (``[plant]`` or ``mass``); no controller; a value out of
        range (naming the keyword, or the file and key).
    """
    unknown = sorted(set(overrides) - set(PARAMS))
    if unknown:
        raise ConfigError(f"unknown closed-loop setting(s): {', '.join(unknown)}")
    given = {k: v for k, v in overrides.items() if v is not None}
    cfg = bearing.config
    source = bearing.source
    out: dict[str, dict] = {}
    for table, params in TABLE_PARAMS.items():
        model = getattr(cfg, table, None) if cfg is not None else None
        data = model.model_dump(exclude_unset=True) if model is not None else {}
        if table == "controller" and "controller_type" in given:
            if data.get("type") != given["controller_type"]:  # another type: its own keys
                data = {
                    k: v for k, v in data.items() if k in ("sample_rate_hz", "detection_delay_s")
                }
        changed = set()
        for key, param in params.items():
            if param in given:
                data[key] = given[param]
                changed.add(param)
        if table == "plant" and "mass" not in data:
            raise ConfigError(
                "the closed loop needs the rotor mass: give [plant] mass (kg) in the file or mass",
                source=source,
                key="plant.mass",
                param="mass",
            )
        if table == "controller" and "type" not in data:
            raise ConfigError(
                'the closed loop needs a controller: give a [controller] table (type = "pid", '
                '"tune", "transfer-function" or "lqr" and its gains) in the file, or '
                "controller_type with its gains",
                source=source,
                key="controller",
                param="controller_type",
            )
        out[table] = _validated(table, data, changed, source)
    gap = float(np.min(bearing.circuit.gap))
    clearance = out["plant"]["backup_clearance"]
    clearance = 0.5 * gap if clearance is None else float(clearance)
    if not clearance < gap:
        raise ConfigError(
            f"backup_clearance {clearance:g} m must be below the smallest air gap {gap:g} m "
            "(the backup bearing keeps the rotor off the poles)",
            param="backup_clearance",
        )
    load = out["plant"]["static_load"]
    load = tuple([0.0] * bearing.k) if load is None else tuple(float(v) for v in load)
    if len(load) != bearing.k:
        raise ConfigError(
            f"static_load needs {bearing.k} forces, one per direction (got {len(load)})",
            param="static_load",
        )
    return LoopSettings(
        out["plant"], out["amplifier"], out["sensor"], out["controller"], clearance, load
    )


def design_controller(plant: RigidMass, c: dict[str, Any]) -> Controller:
    """The :class:`~magsus.dynamics.loop.Controller` of a validated ``[controller]`` table
    for ``plant`` (``tune`` and ``lqr`` design against the rigid mass)."""
    from magsus.dynamics import controllers as loop

    shape = (plant.m, plant.k)
    kind, ki, fd = c["type"], c.get("ki") or 0.0, c.get("derivative_filter_hz")
    if kind == "pid":
        return loop.pid(c["kp"], ki, c.get("kd") or 0.0, fd, shape=shape)
    if kind == "tune":
        return loop.tuned_pd(plant, c["stiffness"], c["damping"], ki=ki, derivative_filter_hz=fd)
    if kind == "lqr":
        return loop.lqr_pd(
            plant,
            c["lqr_position"],
            c["lqr_velocity"],
            c["lqr_control"],
            ki=ki,
            derivative_filter_hz=fd,
        )
    return loop.transfer_function(c["numerator"], c["denominator"], shape=shape)


def build_loop(
    plant: RigidMass, settings: LoopSettings, controller: Controller | None = None
) -> Loop:
    """The :class:`~magsus.dynamics.loop.Loop` of a plant with the settings' amplifier,
    sensor and controller (or the given ``controller``)."""
    a, s = settings.amplifier, settings.sensor
    ctl = controller if controller is not None else design_controller(plant, settings.controller)
    return Loop(
        plant,
        ctl,
        lag(a["bandwidth_hz"], "amplifier_bandwidth_hz"),
        sensor(s["bandwidth_hz"], s["delay_s"], s["pade_order"]),
    )


def coil_inductance(bearing: RadialBearing) -> np.ndarray:
    """``l_j = mu0 a_j N_j^2 / g_j`` (H): each coil's inductance with the decoupling ring of
    App. B.2 (eq. B.13)."""
    c = bearing.circuit
    return c.mu0 * np.asarray(c.area) * np.asarray(c.turns) ** 2 / np.asarray(c.gap)


def slew_rates(bearing: RadialBearing, voltage: float | None) -> dict[str, Any]:
    """The slew-rate bounds of App. B at bus voltage ``voltage`` (V): per coil with the ring
    (eq. B.14, A/s) and the 2-norm bound of eq. B.4 without it (A/s)."""
    from magsus.actuators.electrical import slew_rate_bound

    if voltage is None:
        return {"per_coil_A_per_s": None, "eq_B4_A_per_s": None}
    return {
        "per_coil_A_per_s": (voltage / coil_inductance(bearing)).tolist(),
        "eq_B4_A_per_s": slew_rate_bound(bearing.inductance, voltage),
    }


@dataclass(frozen=True, eq=False)
class BearingClosedLoop(Result):
    """The closed loop of a bearing (module docstring). JSON (``to_dict``): the keys of
    :class:`~magsus.dynamics.margins.LoopAnalysis` at the top (``poles`` as [re, im] 1/s,
    ``stable``, ``gain_margin_db``, ``phase_margin_deg``, ``sensitivity_peak``,
    ``sensitivity_peak_db``, ``sensitivity_peak_hz``, ``iso14839_zone``, ...), then
    ``system``, ``settings``, ``controller`` (type and gains), ``stiffness_N_per_m`` (K_x),
    ``current_gain`` (K_i), ``input_unit``, ``dynamic_stiffness`` (Hz, N/m, N s/m),
    ``slew_rate`` and ``notes``."""

    STATUSES = LoopAnalysis.STATUSES
    OK = LoopAnalysis.OK

    system: str
    settings: LoopSettings
    controller: Controller
    analysis: LoopAnalysis
    stiffness_N_per_m: np.ndarray
    current_gain: np.ndarray
    input_unit: str
    dynamic_stiffness: dict[str, Any]
    slew_rate: dict[str, Any]
    loop: Loop = field(repr=False)
    op: OperatingPoint | None = field(default=None, repr=False)
    notes: tuple[str, ...] = ()

    _json_exclude = ("analysis", "loop", "op")

    @property
    def status(self) -> str:  # type: ignore[override]
        return self.analysis.status

    @property
    def message(self) -> str:  # type: ignore[override]
        return self.analysis.message

    def to_dict(self) -> dict[str, Any]:
        """The analysis' keys first (the JSON of ``--closed-loop``), then the fields."""
        return {**self.analysis.to_dict(), **super().to_dict()}

    def summary(self) -> str:
        """A few lines for a person."""
        a = self.analysis
        c = self.controller.gains

        def g(key):
            v = c.get(key)
            return "-" if v is None else f"{np.asarray(v).flat[0]:.4g}"

        u = self.input_unit
        lines = [
            f"{self.system}: closed loop {a.status}, mass {self.settings.plant['mass']:g} kg, "
            f"controller {self.controller.kind}",
        ]
        if "kp" in c:
            fd = c.get("derivative_filter_hz")
            lines.append(
                f"kp {g('kp')} {u}/m, ki {g('ki')} {u}/(m s), kd {g('kd')} {u} s/m, "
                + (f"derivative filter {fd:g} Hz" if fd else "ideal derivative")
            )
        lines += [
            f"gain margin {a.gain_margin_db:.2f} dB (upper {a.gain_margin_upper_db:.2f}, "
            f"lower {a.gain_margin_lower_db:.2f} dB); phase margin {a.phase_margin_deg:.1f} deg"
            + (f" at {a.phase_margin_hz:.4g} Hz" if a.phase_margin_hz else ""),
            f"sensitivity peak {a.sensitivity_peak:.3f} ({a.sensitivity_peak_db:.2f} dB) at "
            f"{a.sensitivity_peak_hz:.4g} Hz: ISO 14839-3 zone {a.iso14839_zone}",
        ]
        lines += [f"note: {n}" for n in self.notes]
        return "\n".join(lines)


def dynamic_coefficients(loop: Loop, frequencies_hz: np.ndarray = DYNAMIC_STIFFNESS_HZ) -> dict:
    """Dynamic stiffness ``k`` (N/m) and damping ``c`` (N s/m) versus frequency (Hz) in
    ROSS's sign (module docstring): ``kxx, kxy, ...`` for a radial bearing (through
    :func:`magsus.interop.ross.bearing_coefficients`), else ``k``/``c`` matrices per
    frequency."""
    f = np.asarray(frequencies_hz, dtype=float)
    w = TWO_PI * f
    plant = loop.plant
    if plant.k == 2:
        from magsus.interop.ross import bearing_coefficients

        op = SimpleNamespace(
            position_stiffness_N_per_m=plant.stiffness, current_gain_N_per_A=plant.gain
        )
        co = bearing_coefficients(op, loop.feedback_response, w)
        return {"frequency_hz": f, **co}
    K = loop.dynamic_stiffness(1j * w)
    return {"frequency_hz": f, "k": K.real, "c": K.imag / w[:, None, None]}


def loop_parts(
    bearing: RadialBearing | str, operating: dict[str, Any] | None, overrides: dict[str, Any]
) -> tuple[RadialBearing, LoopSettings, OperatingPoint, RigidMass]:
    """The SI bearing, its loop settings (file tables merged with ``overrides``), its
    operating point and the rigid mass ``m x'' = K_x x + K_i u`` they give; ConfigError for
    a bearing in the non-dimensional form of App. A."""
    if not isinstance(bearing, RadialBearing):
        bearing = RadialBearing.load(bearing)
    if bearing.is_nondimensional:
        raise ConfigError(
            "the closed loop needs an SI bearing (mass in kg, currents in A, forces in N); "
            'this file is in the non-dimensional form of App. A (units = "nondimensional")',
            source=bearing.source,
            key="units",
        )
    settings = loop_settings(bearing, **overrides)
    op = operating_point(bearing, **(operating or {}))
    plant = RigidMass(
        settings.plant["mass"], op.position_stiffness_N_per_m, op.current_gain_N_per_A
    )
    return bearing, settings, op, plant


def closed_loop(
    bearing: RadialBearing | str,
    *,
    operating: dict[str, Any] | None = None,
    points_per_decade: int = 200,
    **overrides: Any,
) -> BearingClosedLoop:
    """The closed loop of ``bearing`` at its operating point (module docstring).

    Parameters
    ----------
    bearing : RadialBearing or str
        An SI bearing with an ``[operating_point]`` (or ``operating`` keywords) and the
        closed-loop tables (or their keywords).
    operating : dict, optional
        Keywords of :func:`~magsus.systems.radial_bearing.operating_point.operating_point`.
    **overrides
        The keywords of :func:`loop_settings` (``mass``, ``kp``, ``amplifier_bandwidth_hz``...).

    Raises
    ------
    ConfigError
        A non-dimensional bearing, no operating point, or a bad setting.
    """
    bearing, settings, op, plant = loop_parts(bearing, operating, overrides)
    loop = build_loop(plant, settings)
    analysis = analyze_loop(loop, points_per_decade)
    notes = []
    if not loop.controller.proper:
        notes.append("ideal derivative (no derivative_filter_hz): an improper controller")
    name = (bearing.config.name if bearing.config is not None else "") or bearing.name
    return BearingClosedLoop(
        name,
        settings,
        loop.controller,
        analysis,
        plant.stiffness,
        plant.gain,
        op.input_unit,
        dynamic_coefficients(loop),
        slew_rates(bearing, settings.amplifier["voltage"]),
        loop,
        op,
        tuple(notes),
    )
