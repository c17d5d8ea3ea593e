"""``magsus bearing --closed-loop``: the bearing axis loop, its margins and the nonlinear
simulation (step loads, coil failures).

Not a sub-command of its own (the leading underscore keeps it out of auto-registration): the
``bearing`` command adds these options and calls :func:`closed_loop_handler` (its
``KNOWN_MODES``). Usage::

    magsus bearing --system sym8-si --closed-loop [--json]
    magsus bearing --system F --closed-loop --simulate 0.1 --step-load 100
    magsus bearing --system F --closed-loop --simulate 0.1 --fail-coil 1 --at 0.02
    magsus bearing --system F --closed-loop --max-step-load
    magsus bearing --system F --closed-loop --fault-cases

Every key of the file's ``[plant]``, ``[amplifier]``, ``[sensor]`` and ``[controller]`` has an
option (``--mass``, ``--amp-bandwidth``, ``--kp``, ...; :data:`OPTION_PARAMS`).

JSON (``--json``): ``closed_loop`` (``poles`` as [re, im] in 1/s, ``stable``,
``gain_margin_db``, ``phase_margin_deg``, ``sensitivity_peak``, ``sensitivity_peak_db``,
``sensitivity_peak_hz``, ``iso14839_zone`` and the rest of
:class:`~magsus.systems.radial_bearing.closed_loop.BearingClosedLoop`); with ``--simulate``
(or a step load or failure) ``simulation`` (``max_excursion_m``, ``max_current_A``,
``recovered``, ...); with ``--fail-coil`` also ``fault_law``; ``max_step_load`` and
``fault_cases`` with their options.
"""

from __future__ import annotations

import argparse
from typing import Any

OPTION_PARAMS: dict[str, tuple[str, str, Any, str]] = {
    # dest: (flag, keyword of loop_settings, type, help)
    "mass": ("--mass", "mass", float, "kg, rotor mass carried by the bearing"),
    "backup_clearance": ("--backup-clearance", "backup_clearance", float, "m"),
    "static_load": ("--static-load", "static_load", str, "N per direction, e.g. 0,-49"),
    "amp_bandwidth": ("--amp-bandwidth", "amplifier_bandwidth_hz", float, "Hz"),
    "amp_voltage": ("--amp-voltage", "voltage", float, "V, bus voltage (slew limit)"),
    "current_limit": ("--current-limit", "current_limit", float, "A per coil"),
    "sensor_bandwidth": ("--sensor-bandwidth", "sensor_bandwidth_hz", float, "Hz"),
    "sensor_delay": ("--sensor-delay", "sensor_delay_s", float, "s"),
    "pade_order": ("--pade-order", "pade_order", int, "order of the delay's Pade approximant"),
    "noise": ("--noise", "noise_rms", float, "m rms sensor noise per sample (simulation)"),
    "controller": ("--controller", "controller_type", str, "pid, tune, transfer-function, lqr"),
    "kp": ("--kp", "kp", float, "u/m (N/m with the bias linearization, A/m with a matrix)"),
    "ki": ("--ki", "ki", float, "u/(m s)"),
    "kd": ("--kd", "kd", float, "u s/m"),
    "derivative_filter": ("--derivative-filter", "derivative_filter_hz", float, "Hz"),
    "stiffness": ("--stiffness", "stiffness", float, "N/m, target net stiffness (tune)"),
    "damping": ("--damping", "damping", float, "N s/m, target damping (tune)"),
    "numerator": ("--numerator", "numerator", str, "coefficients c,c,... (transfer-function)"),
    "denominator": ("--denominator", "denominator", str, "coefficients (transfer-function)"),
    "lqr_position": ("--lqr-position", "lqr_position", float, "m, Bryson x_max (lqr)"),
    "lqr_velocity": ("--lqr-velocity", "lqr_velocity", float, "m/s, Bryson v_max (lqr)"),
    "lqr_control": ("--lqr-control", "lqr_control", float, "N or A, Bryson u_max (lqr)"),
    "control_rate": ("--control-rate", "sample_rate_hz", float, "Hz, digital controller"),
    "detection_delay": ("--detection-delay", "detection_delay_s", float, "s, failure to switch"),
}
"""argparse dest -> (option, keyword of ``loop_settings``, type, help)."""

RUN_OPTIONS = (
    "simulate",
    "step_load",
    "step_direction",
    "fail_coil",
    "at",
    "max_step_load",
    "fault_cases",
)
"""The simulation options of the mode."""

FLAGS = {
    **{param: flag for flag, param, _, _ in OPTION_PARAMS.values()},
    "duration": "--simulate",
    "step_load": "--step-load",
    "step_direction_deg": "--step-direction",
    "fail_coil": "--fail-coil",
    "fail_at": "--at",
}
"""Python parameters of the closed loop and simulation and their options."""

DEFAULT_DURATION = 0.1
"""s: the run of a --step-load or --fail-coil without --simulate."""


def add_closed_loop_arguments(p: argparse.ArgumentParser) -> None:
    """Add --closed-loop, the table overrides and the simulation options."""
    g = p.add_argument_group(
        "closed loop (issue 14): margins, sensitivity, ISO 14839-3 zone, nonlinear simulation"
    )
    g.add_argument(
        "--closed-loop",
        action="store_true",
        help="the bearing axis loop of the file's [plant] [amplifier] [sensor] [controller]",
    )
    for dest, (flag, _, typ, hlp) in OPTION_PARAMS.items():
        g.add_argument(flag, dest=dest, type=typ, default=None, help=hlp)
    g.add_argument("--simulate", type=float, default=None, metavar="T", help="run T seconds")
    g.add_argument("--step-load", type=float, default=None, metavar="N", help="step force, N")
    g.add_argument(
        "--step-direction",
        type=float,
        default=None,
        metavar="DEG",
        help="of the step load, deg from x (default: the weakest load-capacity direction)",
    )
    g.add_argument("--fail-coil", default=None, metavar="K[,K]", help="coils that fail")
    g.add_argument(
        "--at", type=float, default=None, metavar="T", help="failure time, s (default T/4)"
    )
    g.add_argument(
        "--max-step-load",
        action="store_true",
        help="the largest step load that keeps the rotor off the backup clearance",
    )
    g.add_argument(
        "--fault-cases",
        action="store_true",
        help="fail every unique failure map (up to 3 coils) and simulate the recovery",
    )


def mode_options() -> tuple[str, ...]:
    """Dests that only mean something with --closed-loop."""
    return tuple(OPTION_PARAMS) + RUN_OPTIONS


def _numbers(text: str | None, param: str) -> list[float] | None:
    from magsus.errors import ConfigError

    if text is None:
        return None
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ConfigError(
            f"{param} expects comma-separated numbers (got {text!r})", param=param
        ) from None


def overrides(args: argparse.Namespace) -> dict[str, Any]:
    """The keywords of ``loop_settings`` given on the command line."""
    out: dict[str, Any] = {}
    for dest, (_, param, _, _) in OPTION_PARAMS.items():
        v = getattr(args, dest, None)
        if v is None:
            continue
        if param in ("static_load", "numerator", "denominator"):
            v = _numbers(v, param)
        out[param] = v
    return out


def _failed(text: str | None) -> list[int] | None:
    from magsus.errors import ConfigError

    if text is None:
        return None
    try:
        coils = [int(t) for t in text.split(",") if t.strip()]
    except ValueError:
        raise ConfigError(
            f"fail_coil expects coil numbers, e.g. 1 or 1,2 (got {text!r})", param="fail_coil"
        ) from None
    if not coils:
        raise ConfigError("fail_coil names no coil", param="fail_coil")
    return coils


def run_closed_loop(args: argparse.Namespace, console) -> int:
    """The closed loop and, when asked, the simulation; tables or one JSON object."""
    from magsus.commands.bearing import operating_options
    from magsus.errors import ConfigError
    from magsus.results import to_json
    from magsus.systems.radial_bearing import RadialBearing
    from magsus.systems.radial_bearing.closed_loop import closed_loop

    if (getattr(args, "failed", "") or "").strip():
        raise ConfigError(
            "--failed is not used with --closed-loop: a coil failure in the simulation is "
            "--fail-coil K --at T"
        )
    bearing = RadialBearing.load(getattr(args, "system", "sym8") or "sym8")
    opts = operating_options(args)
    b_sat = getattr(args, "b_sat", None)
    operating = dict(opts, **({"b_sat": b_sat} if b_sat is not None else {}))
    kw = overrides(args)
    res = closed_loop(bearing, operating=operating, **kw)
    out: dict[str, Any] = {"system": res.system, "closed_loop": res.to_dict()}
    failed = _failed(getattr(args, "fail_coil", None))
    if getattr(args, "at", None) is not None and failed is None:
        raise ConfigError(
            "fail_at (the failure time) needs fail_coil", param=("fail_at", "fail_coil")
        )
    duration = getattr(args, "simulate", None)
    want_sim = duration is not None or args.step_load is not None or failed is not None
    setup = None
    if want_sim or args.max_step_load or args.fault_cases:
        from magsus.systems.radial_bearing.simulation import prepare

        setup = prepare(bearing, operating=operating, **kw)
    if want_sim:
        from magsus.systems.radial_bearing.fault_recovery import fault_law
        from magsus.systems.radial_bearing.simulation import simulate

        T = DEFAULT_DURATION if duration is None else duration
        law = None
        at = getattr(args, "at", None)
        if failed is not None:
            law = fault_law(setup, failed)
            out["fault_law"] = law.to_dict()
            at = 0.25 * T if at is None else at
        sim = simulate(
            setup,
            T,
            step_load=args.step_load or 0.0,
            step_direction_deg=args.step_direction,
            failure=law,
            fail_at=at,
            seed=getattr(args, "seed", 0),
        )
        out["simulation"] = sim.to_dict()
    elif args.step_direction is not None and not args.max_step_load:
        raise ConfigError(
            "step_direction_deg needs step_load (or the step-load search)",
            param="step_direction_deg",
        )
    if args.max_step_load:
        from magsus.systems.radial_bearing.fault_recovery import max_step_load

        out["max_step_load"] = max_step_load(
            setup, direction_deg=args.step_direction, seed=getattr(args, "seed", 0)
        ).to_dict()
    if args.fault_cases:
        from magsus.systems.radial_bearing.fault_recovery import recovery_table

        out["fault_cases"] = [
            r.to_dict() for r in recovery_table(setup, seed=getattr(args, "seed", 0))
        ]
    if getattr(args, "json", False):
        print(to_json(out))
        return 0
    _print(res, out, console)
    return 0


def _print(res, out: dict[str, Any], console) -> None:
    from rich.markup import escape

    from magsus.commands import Table

    console.print(escape(res.summary()))
    t = Table(title="closed-loop poles (1/s)")
    for c in ("re", "im", "f (Hz)", "damping ratio"):
        t.add_column(c, justify="right")
    import numpy as np

    for re, im in out["closed_loop"]["poles"]:
        if im < 0:
            continue
        r = abs(complex(re, im))
        t.add_row(
            f"{re:.5g}", f"{im:.5g}", f"{r / (2 * np.pi):.4g}", f"{-re / r:.3f}" if r else "-"
        )
    console.print(t)
    dyn = out["closed_loop"]["dynamic_stiffness"]
    t = Table(title="dynamic stiffness and damping (ROSS sign, F = -(k + j w c) x)")
    keys = [k for k in ("kxx", "kxy", "cxx", "cxy") if k in dyn]
    t.add_column("f (Hz)", justify="right")
    for k in keys:
        t.add_column(k + (" (N/m)" if k[0] == "k" else " (N s/m)"), justify="right")
    for j in range(0, len(dyn["frequency_hz"]), 5):
        t.add_row(f"{dyn['frequency_hz'][j]:.4g}", *[f"{dyn[k][j]:.4g}" for k in keys])
    if keys:
        console.print(t)
    if "simulation" in out:
        s = out["simulation"]
        console.print(
            f"simulation ({s['duration_s']:g} s at {s['control_rate_hz']:g} Hz, "
            f"{s['force_model']} force): {escape(s['message'])}; peak current "
            f"{s['max_current_A']:.3g} A, peak flux {s['max_flux_T']:.3g} T"
        )
    if "max_step_load" in out:
        m = out["max_step_load"]
        console.print(
            f"largest step load {m['step_load_N']:.4g} N towards {m['direction_deg']:.1f} deg "
            f"(peak {m['max_excursion_m']:.3g} m of the clearance {m['backup_clearance_m']:g} m)"
        )
    if "fault_cases" in out:
        t = Table(title="coil failures: switch to the fault-tolerant W after the detection delay")
        for c in ("case", "coils on", "capacity N", "status", "peak m", "peak A", "peak T", "why"):
            t.add_column(c)
        for r in out["fault_cases"]:
            t.add_row(
                str(r["case"]),
                r["active"],
                f"{r['load_capacity_N']:.4g}",
                r["status"],
                f"{r['max_excursion_m']:.3g}",
                f"{r['max_current_A']:.3g}",
                f"{r['max_flux_T']:.3g}",
                escape(r["why"]),
            )
        console.print(t)


def closed_loop_handler(args: argparse.Namespace, console) -> int | None:
    """Handler for bearing.py's modes: owns the invocation when --closed-loop is given."""
    if not getattr(args, "closed_loop", False):
        return None
    return run_closed_loop(args, console)


BEARING_MODE = (add_closed_loop_arguments, closed_loop_handler)
