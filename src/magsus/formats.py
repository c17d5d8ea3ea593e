"""The file formats of every system kind, as data: every key with its type, unit, default and
meaning, read off the configuration models (types, defaults, requiredness) and the table
:data:`MEANINGS` below (unit and meaning). ``docs/formats.md`` is :func:`markdown` (a test
checks that the page is current and that every model field has a meaning here);
``magsus template KIND`` prints the starter files of ``magsus/data/templates``.

``python -m magsus.formats > docs/formats.md`` rewrites the page.
"""

from __future__ import annotations

import types
import typing
from importlib import resources
from typing import Any

from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from magsus.errors import ConfigError

# (model class name, field) -> (unit, meaning). "" unit: dimensionless or text.
MEANINGS: dict[tuple[str, str], tuple[str, str]] = {
    # ----------------------------------------------------------------- planar array
    ("LgmssSystem", "kind"): ("", 'the system kind, "planar-array"'),
    ("LgmssSystem", "name"): ("", "label used in results"),
    ("LgmssSystem", "description"): ("", "free text"),
    ("LgmssSystem", "source"): ("", "where the numbers come from"),
    ("LgmssSystem", "core"): ("", "the suspended core (TP-3229 Table A1)"),
    ("LgmssSystem", "coils"): ("", "the coil array (Tables A2(a)-A5(a))"),
    ("LgmssSystem", "published"): (
        "",
        "per-coil coefficients as printed (Tables A2-A5); used by --fields published",
    ),
    ("CoreConfig", "diameter"): ("m", "core diameter (informative)"),
    ("CoreConfig", "length"): ("m", "core length (informative)"),
    ("CoreConfig", "mass"): ("kg", "suspended-element mass m_c"),
    ("CoreConfig", "inertia"): ("kg m^2", "transverse moment of inertia I_c"),
    ("CoreConfig", "volume"): ("m^3", "core volume v"),
    ("CoreConfig", "magnetization"): ("A/m", "core magnetization M_x along its body x axis"),
    ("CoreConfig", "height"): ("m", "core centre above the top face of the coils, h"),
    ("CoreConfig", "bxz_equilibrium"): (
        "T/m",
        "B_xz the equilibrium must produce (default: eq 52, m_c g/(v M_x); 0.096 T/m for Table A1)",
    ),
    ("CoilsConfig", "count"): ("", "number of coils N (at least 5)"),
    ("CoilsConfig", "outer_radius"): ("m", "outer radius of each winding"),
    ("CoilsConfig", "inner_radius"): ("m", "inner radius of each winding"),
    ("CoilsConfig", "height"): ("m", "axial length of each winding"),
    ("CoilsConfig", "location_radius"): ("m", "array centre to each coil axis"),
    ("CoilsConfig", "current_density_max"): (
        "A/m^2",
        "maximum winding current density (the tables print A/cm^2)",
    ),
    ("CoilsConfig", "angles_deg"): (
        "deg",
        "azimuth of each coil from +x (default: equally spaced, coil n at 360 (n-1)/N)",
    ),
    ("CoilsConfig", "turns"): ("", "turns per coil: currents in A (without: ampere-turns)"),
    **{
        ("PublishedConfig", k): ("T, T/m or T/m^2", f"{k} of each coil at maximum current")
        for k in (
            "Bx",
            "By",
            "Bz",
            "Bxx",
            "Bxy",
            "Bxz",
            "Byy",
            "Byz",
            "Bzz",
            "Bxxx",
            "Bxyx",
            "Bxzx",
            "Bxyy",
            "Bxyz",
            "Bxzz",
        )
    },
    # ----------------------------------------------------------------- radial bearing
    ("ReluctanceActuatorModel", "kind"): ("", 'the system kind, "radial-bearing"'),
    ("ReluctanceActuatorModel", "name"): ("", "label used in results"),
    ("ReluctanceActuatorModel", "description"): ("", "free text"),
    ("ReluctanceActuatorModel", "source"): ("", "where the numbers come from"),
    ("ReluctanceActuatorModel", "units"): (
        "",
        '"SI", or "nondimensional" (App. A: mu0 = 1, currents in g_o b_sat/(mu0 N))',
    ),
    ("ReluctanceActuatorModel", "directions"): ("", 'rotor coordinates (default ["x", "y"])'),
    ("ReluctanceActuatorModel", "area"): ("m^2", "pole-face area of every pole (default)"),
    ("ReluctanceActuatorModel", "turns"): ("", "turns of every pole's coil (default)"),
    ("ReluctanceActuatorModel", "gap"): ("m", "nominal air gap of every pole (default)"),
    ("ReluctanceActuatorModel", "poles"): ("", "one [[poles]] table per pole"),
    ("ReluctanceActuatorModel", "operating_point"): (
        "",
        "bias, current law and b_sat of the operating point",
    ),
    ("PoleModel", "angle_deg"): ("deg", "pole direction from +x (a radial bearing)"),
    ("PoleModel", "gap_gradient"): (
        "m/m or m/rad",
        "dg/dx_q per rotor coordinate (any gap map, eq. 3.27)",
    ),
    ("PoleModel", "area"): ("m^2", "this pole's face area"),
    ("PoleModel", "turns"): ("", "turns of this pole's coil"),
    ("PoleModel", "gap"): ("m", "this pole's nominal gap"),
    ("OperatingPointModel", "bias_currents"): ("A", "bias current of every coil"),
    ("OperatingPointModel", "bias_flux"): (
        "T",
        "largest pole-face flux density of the bias (with bias_pattern)",
    ),
    ("OperatingPointModel", "bias_pattern"): (
        "",
        'N/S polarity per pole, repeated ("NSNS", "NNSS")',
    ),
    ("OperatingPointModel", "wiring"): (
        "A/N or A/A",
        '"bias-linearization" (u in N) or a matrix, one row per coil, one column per input',
    ),
    ("OperatingPointModel", "b_sat"): ("T", "saturation flux density of the iron"),
    ("OperatingPointModel", "coil_resistance"): ("ohm", "one value or one per coil (copper loss)"),
    ("ReluctanceActuatorModel", "plant"): (
        "",
        "the rigid mass of the closed loop (magsus bearing --closed-loop)",
    ),
    ("ReluctanceActuatorModel", "amplifier"): ("", "the current amplifiers of the closed loop"),
    ("ReluctanceActuatorModel", "sensor"): ("", "the displacement sensors of the closed loop"),
    ("ReluctanceActuatorModel", "controller"): ("", "the feedback law of the closed loop"),
    ("PlantModel", "mass"): ("kg", "rotor mass carried by this bearing (or a modal mass)"),
    ("PlantModel", "backup_clearance"): (
        "m",
        "radial clearance of the backup bearing (default: half the smallest gap)",
    ),
    ("PlantModel", "static_load"): (
        "N",
        "constant external force per direction, e.g. the weight [0, -m g] (default none)",
    ),
    ("AmplifierModel", "bandwidth_hz"): (
        "Hz",
        "bandwidth of the first-order current loop (absent: ideal)",
    ),
    ("AmplifierModel", "voltage"): (
        "V",
        "bus voltage: with the coil inductance it bounds di/dt (App. B; absent: no limit)",
    ),
    ("AmplifierModel", "current_limit"): ("A", "largest |current| per coil (absent: no limit)"),
    ("SensorModel", "bandwidth_hz"): ("Hz", "first-order sensor bandwidth (absent: ideal)"),
    ("SensorModel", "delay_s"): ("s", "measurement delay (a Pade approximant in the linear loop)"),
    ("SensorModel", "pade_order"): ("", "order of the Pade approximant of the delay"),
    ("SensorModel", "noise_rms"): ("m", "white measurement noise per sample (simulation)"),
    ("ControllerModel", "type"): ("", '"pid", "tune", "transfer-function" or "lqr"'),
    ("ControllerModel", "kp"): (
        "N/m or A/m",
        "proportional gain, u per metre (u in N with the bias linearization, A with a matrix)",
    ),
    ("ControllerModel", "ki"): ("N/(m s) or A/(m s)", "integral gain (pid, tune, lqr)"),
    ("ControllerModel", "kd"): ("N s/m or A s/m", "derivative gain (pid)"),
    ("ControllerModel", "derivative_filter_hz"): (
        "Hz",
        "corner of the derivative filter s w/(s + w) (absent: ideal derivative)",
    ),
    ("ControllerModel", "stiffness"): ("N/m", "target net stiffness K_i k_p - K_x (tune)"),
    ("ControllerModel", "damping"): ("N s/m", "target damping K_i k_d (tune)"),
    ("ControllerModel", "numerator"): (
        "u/m",
        "numerator coefficients, descending powers of s (transfer-function)",
    ),
    ("ControllerModel", "denominator"): (
        "",
        "denominator coefficients, descending powers of s (transfer-function)",
    ),
    ("ControllerModel", "lqr_position"): ("m", "Bryson weight: the displacement x_max (lqr)"),
    ("ControllerModel", "lqr_velocity"): ("m/s", "Bryson weight: the velocity v_max (lqr)"),
    ("ControllerModel", "lqr_control"): ("N or A", "Bryson weight: the control input u_max (lqr)"),
    ("ControllerModel", "sample_rate_hz"): ("Hz", "rate of the digital controller (simulation)"),
    ("ControllerModel", "detection_delay_s"): (
        "s",
        "coil failure to the switch to its fault-tolerant current law (simulation)",
    ),
    # ----------------------------------------------------------------- stereotaxis helmet
    ("MSSSystem", "kind"): ("", 'the system kind, "stereotaxis-helmet"'),
    ("MSSSystem", "name"): ("", "label used in results"),
    ("MSSSystem", "description"): ("", "free text"),
    ("MSSSystem", "seed_moment"): ("A m^2", "dipole moment of the seed magnet"),
    ("MSSSystem", "alpha_min"): ("T/N", "smallest holding field per newton of force"),
    ("MSSSystem", "default_skid_deg"): ("deg", "skid cone of --skid limited"),
    ("MSSSystem", "region"): ("", "the operating region (a box)"),
    ("MSSSystem", "pairs"): ("", "the six-coil form: a coil pair on each axis (Table 10.1)"),
    ("MSSSystem", "coil"): ("", "any helmet: one [[coil]] table per coil (six or more)"),
    ("Region", "x"): ("m", "[low, high] of the region along x"),
    ("Region", "y"): ("m", "[low, high] of the region along y"),
    ("Region", "z"): ("m", "[low, high] of the region along z"),
    ("Pairs", "x"): ("", "the coil pair on the x axis"),
    ("Pairs", "y"): ("", "the coil pair on the y axis"),
    ("Pairs", "z"): ("", "the coil pair on the z axis"),
    **{
        (c, k): v
        for c in ("CoilPair", "HelmetCoil")
        for k, v in {
            "inner_diameter": ("m", "inner diameter of the winding"),
            "outer_diameter": ("m", "outer diameter of the winding"),
            "thickness": ("m", "axial length of the winding"),
            "winding_density": ("turns/m^2", "turns per unit cross-section area"),
            "max_current": ("A", "current limit (per turn)"),
        }.items()
    },
    ("CoilPair", "face_gap"): ("m", "distance between the inner faces of the pair"),
    ("HelmetCoil", "name"): ("", "label of the coil"),
    ("HelmetCoil", "centre"): ("m", "centre of the winding"),
    ("HelmetCoil", "axis"): ("", "direction from the coil towards the operating region"),
    # ----------------------------------------------------------------- rotor
    ("RotorSystem", "kind"): ("", 'the system kind, "rotor"'),
    ("RotorSystem", "name"): ("", "label used in results"),
    ("RotorSystem", "source"): ("", "where the numbers come from"),
    ("RotorSystem", "layout"): ("", '"single-magnet", "two-magnet" or "four-magnet"'),
    ("RotorSystem", "gravity"): ("m/s^2", "acceleration of gravity"),
    ("RotorSystem", "voltages"): ("V", "bias voltages E0 of the magnets (top first)"),
    ("RotorSystem", "gap"): (
        "m",
        'nominal gap, or "balance" (the gap where the bias lifts the weight)',
    ),
    ("RotorSystem", "rotor"): ("", "the rotor"),
    ("RotorSystem", "magnet"): ("", "one electromagnet (all are identical)"),
    ("RotorSystem", "eddy"): ("", "eddy-current model settings (App. B)"),
    ("RotorSystem", "control"): ("", "state-feedback design"),
    ("RotorSpec", "mass"): ("kg", "rotor mass M"),
    ("RotorSpec", "diameter"): ("m", "rotor diameter D (eddy currents)"),
    ("RotorSpec", "path_length"): ("m", "flux path length in the rotor L2"),
    ("RotorSpec", "relative_permeability"): ("", "rotor relative permeability mu_r2"),
    ("RotorSpec", "conductivity"): ("S/m", "rotor conductivity sigma (eddy currents)"),
    ("MagnetSpec", "turns"): ("", "turns N"),
    ("MagnetSpec", "pole_area"): ("m^2", "pole-face area A"),
    ("MagnetSpec", "pole_width"): ("m", "axial width of a pole face W (eddy model)"),
    ("MagnetSpec", "pole_corner_near"): ("m", "arc length a of the near pole corner (eq B.1)"),
    ("MagnetSpec", "pole_corner_far"): ("m", "arc length b of the far pole corner (eq B.1)"),
    ("MagnetSpec", "pole_angle_deg"): ("deg", "pole angle theta from the magnet axis"),
    ("MagnetSpec", "core_path_length"): ("m", "flux path length in the magnet core L1"),
    ("MagnetSpec", "core_relative_permeability"): ("", "core relative permeability mu_r1"),
    ("MagnetSpec", "resistance"): ("ohm", "coil resistance R"),
    ("EddySpec", "harmonics"): ("", "Fourier harmonics of the pole field (eq B.1)"),
    ("ControlSpec", "poles"): ("1/s", "design poles as [re, im] (per axis for four magnets)"),
    ("ControlSpec", "input_direction_y"): ("", "direction (dE_top, dE_bottom) of the y design"),
    ("ControlSpec", "input_direction_x"): ("", "direction (dE_right, dE_left) of the x design"),
    ("ControlSpec", "published_gains"): (
        "V per state unit",
        "the printed gain matrix K (E = E0 + K X)",
    ),
}

RANGES: dict[str, tuple[float, float]] = {
    "m": (1e-7, 1e3),
    "m^2": (1e-14, 1e2),
    "m^3": (1e-18, 1e3),
    "kg": (1e-9, 1e6),
    "kg m^2": (1e-18, 1e6),
    "A/m": (1e-3, 1e8),
    "A/m^2": (1.0, 1e11),
    "T": (1e-9, 10.0),
    "T/m": (1e-9, 1e4),
    "A": (1e-9, 1e6),
    "ohm": (1e-9, 1e9),
    "S/m": (1e-3, 1e9),
    "m/s^2": (1e-3, 1e3),
    "V": (1e-9, 1e5),
    "turns/m^2": (1.0, 1e10),
    "Hz": (1e-6, 1e9),
    "s": (1e-12, 1e4),
    "N": (1e-12, 1e9),
    "N/m": (1e-6, 1e13),
    "N s/m": (1e-9, 1e10),
    "m/s": (1e-9, 1e4),
    "T, T/m or T/m^2": (1e-12, 1e6),
}
"""Physical range of the magnitude of a nonzero value, per unit (the unit column of
:data:`MEANINGS`): a subnormal or near-overflow number, or one far outside any machine, is
refused at load time with the key and the unit. Zero is left to the key's own check (a
length that must be positive says so), and so are the keys with their own range (the seed
moment, alpha_min, the design poles, b_sat, the bias flux)."""


def out_of_range(model: str, key: str, value: Any) -> str | None:
    """Why ``value`` of ``key`` (a field of model class ``model``) is outside the physical
    range of its unit (looking into lists), or None."""
    unit = MEANINGS.get((model, key), ("", ""))[0]
    rng = RANGES.get(unit)
    if rng is None:
        return None
    lo, hi = rng
    for v in _numbers(value):
        if v != 0 and not lo <= abs(v) <= hi:
            return (
                f"{v:g} {unit} is outside any physical range (magnitude between {lo:g} "
                f"and {hi:g} {unit}, or 0)"
            )
    return None


def _numbers(value: Any):
    if isinstance(value, bool):
        return
    if isinstance(value, int | float):
        yield float(value)
    elif isinstance(value, list | tuple):
        for v in value:
            yield from _numbers(v)


KIND_MODELS = {
    "planar-array": ("magsus.systems.planar_array.schema", "LgmssSystem", "magsus lgmss"),
    "radial-bearing": (
        "magsus.systems.radial_bearing.schema",
        "ReluctanceActuatorModel",
        "magsus bearing",
    ),
    "stereotaxis-helmet": ("magsus.systems.stereotaxis.schema", "MSSSystem", "magsus mss"),
    "rotor": ("magsus.systems.rotor.schema", "RotorSystem", "magsus rotor"),
}
"""Each kind's top-level model and its command."""


def model_of(kind: str) -> type[BaseModel]:
    """The top-level configuration model of ``kind``."""
    import importlib

    mod, cls, _ = KIND_MODELS[kind]
    return getattr(importlib.import_module(mod), cls)


def _inner(tp: Any) -> type[BaseModel] | None:
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return tp
    for a in typing.get_args(tp):
        found = _inner(a)
        if found is not None:
            return found
    return None


def _type_name(tp: Any) -> str:
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _type_name(typing.get_args(tp)[0])
    if origin in (typing.Union, types.UnionType):
        parts = [_type_name(a) for a in typing.get_args(tp) if a is not type(None)]
        return " or ".join(dict.fromkeys(parts))
    if origin is typing.Literal:
        return " or ".join(repr(a) for a in typing.get_args(tp)).replace("'", '"')
    if origin in (list, tuple):
        args = [a for a in typing.get_args(tp) if a is not Ellipsis]
        return f"list of {_type_name(args[0])}" if args else "list"
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return "table"
    return {float: "number", int: "integer", str: "text", bool: "true/false"}.get(
        tp, getattr(tp, "__name__", str(tp))
    )


def rows(model: type[BaseModel], table: str = "") -> list[dict[str, str]]:
    """One row per key of ``model`` and of its sub-tables (depth first)."""
    out, subs = [], []
    for name, f in model.model_fields.items():
        unit, meaning = MEANINGS.get((model.__name__, name), ("", ""))
        default = f.default
        if f.is_required():
            dflt = "required"
        elif default is None or default is PydanticUndefined:
            dflt = "optional"
        else:
            dflt = (
                repr(default).replace("'", '"')
                if not isinstance(default, BaseModel)
                else "see below"
            )
        sub = _inner(f.annotation)
        out.append(
            {
                "table": table,
                "key": name,
                "model": model.__name__,
                "type": _type_name(f.annotation),
                "unit": unit,
                "default": dflt,
                "meaning": meaning,
            }
        )
        if sub is not None:
            prefix = f"{table}.{name}" if table else name
            subs.append((sub, prefix))
    for sub, prefix in subs:
        out += rows(sub, prefix)
    return out


def undocumented() -> list[str]:
    """Model fields of any kind without a meaning in :data:`MEANINGS`."""
    return [
        f"{kind}: {r['model']}.{r['key']}"
        for kind in KIND_MODELS
        for r in rows(model_of(kind))
        if not r["meaning"]
    ]


def markdown() -> str:
    """The text of docs/formats.md."""
    out = [
        "# File formats",
        "",
        'Every system is a TOML file of one kind, declared by `kind = "..."` at the top '
        "(a file without it is read when its keys say which kind it is). Units are SI "
        "unless the key says otherwise. `magsus template KIND` prints a commented starter "
        "that runs as it is. An unknown key is an error that names the closest known key "
        "of its table; every problem of a file is listed.",
        "",
        "This page is generated from the configuration models (`python -m magsus.formats "
        "> docs/formats.md`); a test fails when it is out of date.",
        "",
    ]
    for kind, (_, _, command) in KIND_MODELS.items():
        out += [
            f"## {kind} (`{command}`, `magsus template {kind}`)",
            "",
            "| table | key | type | unit | default | meaning |",
            "| --- | --- | --- | --- | --- | --- |",
        ]
        for r in rows(model_of(kind)):
            table = f"[{r['table']}]" if r["table"] else "(top level)"
            out.append(
                f"| {table} | `{r['key']}` | {r['type']} | {r['unit']} | "
                f"{r['default']} | {r['meaning']} |"
            )
        out.append("")
    return "\n".join(out)


TEMPLATES = ("planar-array", "radial-bearing", "stereotaxis-helmet", "rotor")
"""Kinds with a starter file (``magsus/data/templates/KIND.toml``)."""


def template(kind: str) -> str:
    """The commented starter file of ``kind``."""
    if kind not in TEMPLATES:
        raise ConfigError(f"no template for {kind!r}: one of {', '.join(TEMPLATES)}", param="kind")
    return (resources.files("magsus") / "data" / "templates" / f"{kind}.toml").read_text(
        encoding="utf-8"
    )


if __name__ == "__main__":  # pragma: no cover
    print(markdown(), end="")
