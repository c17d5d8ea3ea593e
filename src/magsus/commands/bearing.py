"""``magsus bearing``: M matrices, realizability verdicts and a bias linearization W.

Usage::

    magsus bearing --system sym8 [--failed 2,5] [--json]
    magsus bearing --system asym6            # Table 3.1 bearing (built-in bearing-asym6)
    magsus bearing --system my_bearing.toml
    magsus bearing --system sym8-si --closed-loop [--simulate T] [--step-load N]
                   [--fail-coil K --at T]    # the bearing axis loop (modes in _closed_loop.py)

Later modes (e.g. ``--faults``, ``--direct-optimal``) plug in without editing this file: a
module ``magsus/commands/bearing_<name>.py`` (with no ``register`` of its own) defines
``BEARING_MODE = (add_arguments, handler)`` where ``add_arguments(parser)`` adds its options and
``handler(args, console) -> int | None`` returns an exit status when its options were given
(``None`` otherwise). ``run`` calls the handlers in order and the first one that returns an int
owns the invocation; the default mode (one failure map) runs last. Shared option helpers:
:func:`add_system_arguments`, :func:`add_output_arguments`, :func:`failed_list`.

Checks before dispatch: a mode's option given without its mode is refused even when given
with its default value (:func:`track_given`, :func:`check_mode_options`); ``--failed ""`` is
refused; ``--direct-optimal`` needs the non-dimensional form of App. A
(:func:`check_direct_system`). The plain mode prints the standard analysis of
:func:`magsus.systems.radial_bearing.analyze_bearing` (a W only when it satisfies eq. 6.11).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

import numpy as np

from magsus.commands._closed_loop import FLAGS as CLOSED_LOOP_FLAGS
from magsus.commands._closed_loop import mode_options as closed_loop_options

AddArgs = Callable[[argparse.ArgumentParser], None]
Handler = Callable[[argparse.Namespace, Any], "int | None"]

MODES: list[tuple[AddArgs, Handler]] = []
"""Extra modes registered by other modules: (add_arguments, handler)."""


# modes written for this command by the fault-tolerance and direct-optimal work (issues 4, 5):
# (module in magsus.commands, attribute holding (add_arguments, handler) or their two names)
KNOWN_MODES: tuple[tuple[str, Any], ...] = (
    ("_faults", "BEARING_MODE"),
    ("_direct", ("add_direct_arguments", "handle_direct")),
    ("_closed_loop", "BEARING_MODE"),
)


def discover_modes() -> list[tuple[AddArgs, Handler]]:
    """Collect the extra modes into MODES: :data:`KNOWN_MODES`, then ``BEARING_MODE`` of any
    module ``magsus.commands.bearing_*``."""
    import importlib
    import pkgutil

    from magsus import commands

    names = {m.name for m in pkgutil.iter_modules(commands.__path__)}
    found: list[tuple[AddArgs, Handler]] = []
    for mod_name, attr in KNOWN_MODES:
        if mod_name not in names:
            continue
        mod = importlib.import_module(f"{commands.__name__}.{mod_name}")
        if isinstance(attr, str):
            mode = getattr(mod, attr, None)
        else:
            parts = [getattr(mod, a, None) for a in attr]
            mode = tuple(parts) if all(parts) else None
        if mode is not None:
            found.append(mode)
    for name in sorted(n for n in names if n.startswith("bearing_")):
        mod = importlib.import_module(f"{commands.__name__}.{name}")
        mode = getattr(mod, "BEARING_MODE", None)
        if mode is not None:
            found.append(mode)
    for mode in found:
        if mode not in MODES:
            MODES.append(mode)
    return MODES


def register(sub: argparse._SubParsersAction) -> None:
    discover_modes()
    p = sub.add_parser(
        "bearing",
        help="reluctance bearings (Meeker 1996): force matrices, realizability, "
        "bias linearization; --faults: fault-tolerant W; --direct-optimal: power-optimal law; "
        "--closed-loop: margins, ISO 14839-3 zone, nonlinear simulation",
        description="Magnetic-circuit force matrices M_j, realizability verdicts "
        "(Prop 5.3, Theorems 5.1, 5.2, 6.1) and a bias-linearization W of a radial bearing "
        "or multi-dof reluctance actuator.",
    )
    add_system_arguments(p)
    add_output_arguments(p)
    for add_args, _ in MODES:
        add_args(p)
    track_given(p, {d for opts in MODE_OPTIONS.values() for d in opts} | {"failed"})
    p.set_defaults(
        func=run,
        _flags=FLAGS,
        _given_options=(),
        _mode_defaults={
            dest: p.get_default(dest) for opts in MODE_OPTIONS.values() for dest in opts
        },
    )


_TRACKED: dict[type, type] = {}


def _tracked_class(base: type) -> type:
    """A subclass of the argparse action class ``base`` that records its dest in
    ``namespace._given_options`` when the option appears on the command line."""
    if base not in _TRACKED:

        def __call__(self, parser, namespace, values, option_string=None):
            given = tuple(getattr(namespace, "_given_options", ()) or ())
            namespace._given_options = given + (self.dest,)
            base.__call__(self, parser, namespace, values, option_string)

        _TRACKED[base] = type(f"Given{base.__name__}", (base,), {"__call__": __call__})
    return _TRACKED[base]


def track_given(p: argparse.ArgumentParser, dests: set[str]) -> None:
    """Make the options with these dests record that they were given, so that an option given
    with its default value (``--iron-width 0.5`` without ``--faults``, ``--failed ""``) is
    still seen (:func:`check_mode_options`)."""
    for action in p._actions:
        if action.dest in dests and action.option_strings:
            action.__class__ = _tracked_class(type(action))


FLAGS = {
    "b_sat": "--b-sat",
    "bias_currents": "--bias-currents",
    "bias_flux": "--bias-flux",
    "bias_pattern": "--bias-pattern",
    "wiring": "--wiring",
    "coil_resistance": "--coil-resistance",
    "iron_width": "--iron-width",
    "max_failed": "--max-failed",
    "workers": "--fault-workers",
    "polish": "--fault-starts",
    "bias": "--bias",
    "bias_level": "--bias",
    "back_iron": "--back-iron",
    "saturation": "--saturation",
    "failed": "--failed",
    **CLOSED_LOOP_FLAGS,
}
"""The Python parameters of :mod:`magsus.systems.radial_bearing` and the options that set
them (for :func:`magsus.cli.cli_message`)."""

MODE_OPTIONS: dict[str, tuple[str, ...]] = {
    "faults": ("max_failed", "ring_free", "iron_width", "fault_starts", "fault_workers"),
    "direct_optimal": ("bias", "saturation", "back_iron", "directions"),
    "closed_loop": closed_loop_options(),
}
"""Options (argparse dests) that only mean something with their mode flag (the key)."""


def check_mode_options(args: argparse.Namespace) -> None:
    """ConfigError when two modes are asked for at once, or a mode's option is given without
    its mode (it would be silently ignored)."""
    from magsus.errors import ConfigError

    defaults = getattr(args, "_mode_defaults", {}) or {}
    explicit = set(getattr(args, "_given_options", ()) or ())
    on = [m for m in MODE_OPTIONS if getattr(args, m, False)]
    if len(on) > 1:
        raise ConfigError(
            f"choose one mode: {' and '.join('--' + m.replace('_', '-') for m in on)}"
            " cannot be combined"
        )
    for mode, dests in MODE_OPTIONS.items():
        if mode in on:
            continue
        given = [
            d
            for d in dests
            if d in explicit
            or (d in defaults and hasattr(args, d) and getattr(args, d) != defaults[d])
        ]
        if given:
            opts = ", ".join("--" + d.replace("_", "-") for d in given)
            raise ConfigError(
                f"{opts} only appl{'ies' if len(given) == 1 else 'y'} with "
                f"--{mode.replace('_', '-')}"
            )


def add_system_arguments(p: argparse.ArgumentParser) -> None:
    """--system and --failed (shared by every bearing mode)."""
    p.add_argument(
        "--system",
        default="sym8",
        metavar="NAME|FILE",
        help="built-in system (sym8, asym6, sym4, 3dof) or a TOML file (default: sym8)",
    )
    p.add_argument(
        "--failed",
        default="",
        metavar="LIST",
        help="failed coils, 1-based and comma separated, e.g. 1,3",
    )
    p.add_argument(
        "--seed",
        type=seed_value,
        default=0,
        help="seed of the random Newton starts, an integer >= 0 (default 0)",
    )
    g = p.add_argument_group("operating point (overrides [operating_point] of the file)")
    g.add_argument("--bias-currents", metavar="A,A,...", help="bias current of every coil, A")
    g.add_argument(
        "--bias-flux",
        type=float,
        metavar="T",
        help="largest pole-face flux density of the bias, T (with --bias-pattern)",
    )
    g.add_argument(
        "--bias-pattern",
        metavar="NSNS",
        help="bias polarity per pole, N/S letters repeated over the poles",
    )
    g.add_argument(
        "--wiring",
        metavar="W",
        help="bias-linearization (u in N) or a JSON matrix, one row per coil "
        "(A per A of control input)",
    )
    g.add_argument(
        "--coil-resistance",
        metavar="OHM[,OHM...]",
        help="coil resistance, ohm (one value or one per coil): copper loss",
    )
    p.add_argument(
        "--b-sat",
        type=float,
        default=None,
        metavar="T",
        help="saturation flux density, T (default: [operating_point] b_sat of the "
        "file); an SI bearing needs it for --faults and --direct-optimal, which "
        "work in the non-dimensional form of App. A and report SI values too",
    )


def seed_value(text: str) -> int:
    """argparse type of --seed: a non-negative integer (numpy's generators need one)."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {text!r}") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {text!r}")
    return v


def add_output_arguments(p: argparse.ArgumentParser) -> None:
    """--json (one JSON object on stdout)."""
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace, console) -> int:
    check_mode_options(args)
    check_failed_given(args)
    if getattr(args, "direct_optimal", False):
        check_direct_system(args)
    for _, handler in MODES:
        status = handler(args, console)
        if status is not None:
            return int(status)
    return run_single(args, console)


def check_failed_given(args: argparse.Namespace) -> None:
    """ConfigError when --failed was given an empty or blank list (it would silently mean
    "no coil failed")."""
    from magsus.errors import ConfigError

    given = "failed" in (getattr(args, "_given_options", ()) or ())
    text = getattr(args, "failed", "")
    if given and not (text or "").replace(",", "").strip():
        raise ConfigError(
            f"--failed {text!r} names no coil: give the failed coils, 1-based and "
            "comma separated (e.g. --failed 1,3), or leave the option out"
        )


def check_direct_system(args: argparse.Namespace) -> None:
    """ConfigError unless --system is in the non-dimensional form --direct-optimal assumes
    (:meth:`magsus.systems.radial_bearing.RadialBearing.require_unit_form`), checked before
    the other options."""
    from magsus.systems.radial_bearing import RadialBearing
    from magsus.systems.radial_bearing.units import in_unit_form

    bearing = RadialBearing.load(getattr(args, "system", "sym8") or "sym8")
    nd, _ = in_unit_form(bearing, getattr(args, "b_sat", None), "the direct-optimal law")
    nd.require_unit_form("the direct-optimal law")


def failed_list(args: argparse.Namespace) -> list[int]:
    """The --failed coil numbers as ints (range-checked later against the system)."""
    from magsus.errors import ConfigError

    text = (args.failed or "").replace(" ", "")
    if not text:
        return []
    try:
        coils = [int(t) for t in text.split(",")]
    except ValueError:
        raise ConfigError(
            f"--failed expects comma-separated coil numbers, e.g. 1,3; got {args.failed!r}"
        ) from None
    dup = sorted({c for c in coils if coils.count(c) > 1})
    if dup:
        raise ConfigError(
            f"--failed lists coil {', '.join(map(str, dup))} more than once ({args.failed!r})"
        )
    return coils


def run_single(args: argparse.Namespace, console) -> int:
    """One system and failure map: print tables or one JSON object."""
    from magsus.results import to_json
    from magsus.systems.radial_bearing import analyze_bearing

    res = analyze_bearing(args.system, failed_list(args), seed=args.seed, **operating_options(args))
    d = res.to_dict()
    if args.json:
        print(to_json(d))
        return 0
    print_analysis(d, console)
    if res.operating_point is not None:
        print_operating_point(res.operating_point, console)
    return 0


def operating_options(args: argparse.Namespace) -> dict[str, Any]:
    """The operating-point options given (they override the file's [operating_point])."""
    import json

    from magsus.errors import ConfigError

    out: dict[str, Any] = {}
    for dest in ("bias_currents", "coil_resistance"):
        text = getattr(args, dest, None)
        if text is not None:
            try:
                vals = [float(v) for v in text.split(",")]
            except ValueError:
                raise ConfigError(
                    f"{dest} expects comma-separated numbers, got {text!r}", param=dest
                ) from None
            out[dest] = vals if dest == "bias_currents" or len(vals) > 1 else vals[0]
    for dest in ("bias_flux", "bias_pattern", "b_sat"):
        if getattr(args, dest, None) is not None:
            out[dest] = getattr(args, dest)
    w = getattr(args, "wiring", None)
    if w is not None:
        try:
            out["wiring"] = w if w == "bias-linearization" else json.loads(w)
        except ValueError:
            raise ConfigError(
                "wiring is bias-linearization or a matrix written as JSON, e.g. "
                f"[[1,0],[-1,0],...] (got {w!r})",
                param="wiring",
            ) from None
    if out and set(out) == {"b_sat"}:
        return {}  # b_sat alone serves the other modes too
    return out


def print_operating_point(op, console) -> None:
    """The operating point with its units (:meth:`OperatingPoint.summary`)."""
    from rich.markup import escape

    console.print("[bold]operating point[/bold]")
    console.print(escape(op.summary()))


def _matrix_table(title: str, A: np.ndarray, rows: list[str], cols: list[str]):
    from magsus.commands import Table

    t = Table(title=title, show_lines=False)
    t.add_column("")
    for c in cols:
        t.add_column(c, justify="right")
    A = np.asarray(A, dtype=float)
    tiny = 1e-12 * (float(np.max(np.abs(A))) if A.size else 1.0)
    for r, row in zip(rows, A):
        t.add_row(r, *[("0" if abs(v) <= tiny else f"{v:.4g}") for v in row])
    return t


def print_analysis(d: dict, console) -> None:
    """Rich tables of a :meth:`BearingAnalysis.to_dict` result."""
    n = d["n_coils"]
    coils = [f"{j + 1}" for j in range(n)]
    console.print(
        f"[bold]{d['system']}[/bold]: {n} coils, directions "
        f"{', '.join(d['directions'])}, units {d['units']}"
        + (f", failed coils {d['failed']}" if d["failed"] else "")
    )
    for name, M in zip(d["directions"], d["M"]):
        console.print(
            _matrix_table(f"M_{name} ({d['M_unit']}, eq. 3.14)", np.array(M), coils, coils)
        )
    from rich.markup import escape

    from magsus.commands import Table

    t = Table(title="Realizability (Meeker 1996 ch. 5-6)")
    t.add_column("condition")
    t.add_column("holds")
    t.add_column("reason")
    for v in d["realizable"]["conditions"]:
        h = {True: "yes", False: "NO", None: "n/a"}[v["holds"]]
        t.add_row(v["condition"], h + ("" if v["exact"] else " (numerical)"), escape(v["reason"]))
    console.print(t)
    console.print(f"all forces realizable: {'yes' if d['realizable']['verdict'] else 'no'}")
    if d["bias_vector"] is not None:
        console.print(
            "bias vector i_o (Theorem 5.2): " + ", ".join(f"{v:.5g}" for v in d["bias_vector"])
        )
    if d["W"] is not None:
        cols = ["bias"] + [f"ctrl {x}" for x in d["directions"]]
        console.print(
            _matrix_table(f"W ({d['W_method']}, eq. 6.11)", np.array(d["W"]), coils, cols)
        )
        console.print(f"W residual max|W'M_jW - M_hat_j| = {d['W_residual']:.3e}")
    if d["W_analytic"] is not None:
        cols = ["bias"] + [f"ctrl {x}" for x in d["directions"]]
        console.print(
            _matrix_table(
                "W analytic (Theorem 6.2, P of eq. 8.1)", np.array(d["W_analytic"]), coils, cols
            )
        )
        console.print(f"analytic W residual = {d['W_analytic_residual']:.3e}")
    console.print(
        _matrix_table(
            f"inductance L ({d['inductance_unit']}, eq. 3.7)",
            np.array(d["inductance"]),
            coils,
            coils,
        )
    )
    for note in d["notes"]:
        console.print(f"note: {escape(note)}")
