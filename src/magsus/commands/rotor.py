"""``magsus rotor``: a rotor on 1, 2 or 4 attractive magnetic bearings (Hebbale & Taylor).

Examples::

    magsus rotor --system single-magnet
    magsus rotor --system two-magnet --sweep 0:50000
    magsus rotor --system two-magnet --gains published
    magsus rotor --system four-magnet --speed 2500 --simulate 0.2 --basin 20 --json
    magsus rotor --system four-magnet --speed 2500 --unbalance 3.6e-4
"""

from __future__ import annotations

import argparse

import numpy as np

from magsus.config import read_toml, validate
from magsus.errors import ConfigError, InfeasibleError
from magsus.systems.rotor.checks import (
    _RPM_WHY,
    MAX_BASIN,
    MAX_RPM,
    MAX_SIMULATE,
    check_unbalance,
)
from magsus.systems.rotor.schema import RotorSystem, normalised_direction


def _sweep(text: str) -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected LO:HI in rpm, got {text!r}") from None
    if not (np.isfinite(lo) and np.isfinite(hi)):
        raise argparse.ArgumentTypeError(f"expected finite LO:HI in rpm, got {text!r}")
    if hi > MAX_RPM:
        raise argparse.ArgumentTypeError(
            f"the sweep's upper limit {hi:g} rpm is beyond any "
            f"rotor: at most {MAX_RPM:g} rpm ({_RPM_WHY})"
        )
    return lo, hi


def _direction(text: str) -> tuple[float, float]:
    try:
        a, b = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected V1,V2, got {text!r}") from None
    if not (np.isfinite(a) and np.isfinite(b)) or (a == 0 and b == 0):
        raise argparse.ArgumentTypeError(
            f"expected a finite, non-zero direction V1,V2, got {text!r}"
        )
    return normalised_direction((a, b))


FLAGS = {
    p: f"--{p}"
    for p in (
        "speed",
        "simulate",
        "basin",
        "workers",
        "unbalance",
        "gains",
        "sweep",
        "direction",
        "method",
    )
}
"""The parameters of :func:`magsus.systems.rotor.analyze` and their options."""


def check_options(args: argparse.Namespace) -> None:
    """ConfigError for any out-of-range option, before any computation starts (the ranges
    are the library's, :func:`magsus.systems.rotor.check_request`; the combinations of options
    are checked here)."""
    from magsus.systems.rotor.checks import check_request

    if args.workers is not None and args.basin is None:
        raise ConfigError(
            "--workers sets the processes of the --basin grid; it does nothing without --basin N"
        )
    check_request(args.speed, args.simulate, args.basin, args.workers, args.unbalance)
    if args.gains == "published":
        given = [
            o
            for o, v in (("--method", args.method), ("--direction", args.direction))
            if v is not None
        ]
        if given:
            raise ConfigError(
                f"{' and '.join(given)} choose{'s' if len(given) == 1 else ''} "
                "our pole-placement design (--gains placed); with --gains "
                "published the printed gains are used as they are: drop "
                f"{' and '.join(given)} or use --gains placed"
            )


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "rotor",
        help="rotor on attractive magnetic bearings: equilibria, Hopf and fold "
        "with speed, transients, basins (Hebbale & Taylor)",
        description="Rotor on 1, 2 or 4 attractive electromagnets with state feedback "
        "(Hebbale & Taylor). Speeds in rpm.",
    )
    p.add_argument(
        "--system",
        default="two-magnet",
        help="single-magnet, two-magnet, four-magnet or a TOML file (default two-magnet)",
    )
    p.add_argument(
        "--speed",
        type=float,
        default=0.0,
        metavar="RPM",
        help=f"spin speed for equilibria, transient and basin (default 0, at most {MAX_RPM:g})",
    )
    p.add_argument(
        "--sweep",
        type=_sweep,
        metavar="LO:HI",
        help="continue the central equilibrium over this speed range (rpm), "
        "locating folds and Hopf points",
    )
    p.add_argument(
        "--gains",
        choices=("placed", "published"),
        default="placed",
        help="our zero-speed pole placement (default) or the printed gains "
        "(with an audit of the poles they really give)",
    )
    p.add_argument(
        "--direction",
        type=_direction,
        metavar="V1,V2",
        help="input direction (dE_top, dE_bottom) of the y-axis design (default 3,1)",
    )
    p.add_argument(
        "--method",
        choices=("direction", "place", "lqr"),
        default=None,
        help="design method: rank-one along an input direction (default), "
        "python-control place, or LQR",
    )
    p.add_argument(
        "--simulate",
        type=float,
        metavar="T",
        help=f"simulate T seconds (at most {MAX_SIMULATE:g}) from a 10 um offset",
    )
    p.add_argument(
        "--basin",
        type=int,
        metavar="N",
        help=f"domain of convergence on an N x N grid of initial (x, y), "
        f"2 <= N <= {MAX_BASIN} (~12 ms per transient)",
    )
    p.add_argument(
        "--workers", type=int, help="processes for the basin (default and maximum: the CPUs)"
    )
    p.add_argument(
        "--unbalance",
        type=float,
        metavar="KGM",
        help="rotating unbalance m e (kg m, at most M D/2): steady orbit at --speed",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run, _flags=FLAGS)


def _analyze(system: RotorSystem, source: str, args, method: str, progress):
    """:func:`magsus.systems.rotor.analyze`, with model failures re-raised as one ConfigError
    naming the file (the library explains the physical reason)."""
    from magsus.systems.rotor.analysis import analyze

    try:
        return analyze(
            system,
            gains=args.gains,
            speed=args.speed,
            sweep=args.sweep,
            simulate=args.simulate,
            basin=args.basin,
            direction=args.direction,
            method=method,
            workers=args.workers,
            unbalance=args.unbalance,
            progress=progress,
        )
    except InfeasibleError as exc:
        raise ConfigError(str(exc), source=source) from None
    except ConfigError as exc:
        if exc.source == system.name and exc.source != source:
            raise ConfigError(exc.message, source=source, key=exc.key) from None
        raise


def _fmt_c(z) -> str:
    z = complex(z)
    return f"{z.real:.1f}" if abs(z.imag) < 1e-9 else f"{z.real:.1f}{z.imag:+.1f}j"


def run(args: argparse.Namespace, console) -> int:
    from rich.progress import (
        BarColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    from magsus.commands import Table
    from magsus.results import to_json

    check_options(args)
    data, source = read_toml(args.system)
    system = validate(RotorSystem, data, source)
    check_unbalance(system, args.unbalance, source)
    method = args.method or "direction"
    long_work = bool(args.sweep or args.basin or args.simulate or args.unbalance)
    if long_work and not args.json:
        with Progress(
            TextColumn("{task.description}"),
            BarColumn(),
            TextColumn("{task.percentage:>3.0f}%"),
            TimeElapsedColumn(),
            TextColumn("left"),
            TimeRemainingColumn(),
            console=console,
            transient=True,
        ) as prog:
            tasks: dict[str, int] = {}

            def progress(stage: str, done: float, total: float) -> None:
                if stage not in tasks:
                    tasks[stage] = prog.add_task(stage, total=total)
                prog.update(tasks[stage], completed=done, total=total)

            res = _analyze(system, source, args, method, progress)
    else:
        res = _analyze(system, source, args, method, None)
    if args.json:
        console.print_json(to_json(res))
        return 0
    console.print(
        f"[bold]{res.system}[/bold], gains: {res.gains_source}, "
        f"speed {res.speed_rpm:g} rpm"
        + (f", nominal gap {res.nominal_gap * 1e3:.4f} mm" if res.nominal_gap else "")
    )
    t = Table(title="gain matrix K (E = E0 + K X)")
    for j in range(res.gains.shape[1]):
        t.add_column(f"X{j + 1}", justify="right")
    for row in res.gains:
        t.add_row(*(f"{v:.6g}" for v in row))
    console.print(t)
    console.print("design poles:    " + ", ".join(_fmt_c(z) for z in res.design_poles))
    console.print(
        "closed loop (design model): " + ", ".join(_fmt_c(z) for z in res.closed_loop_poles)
    )
    for n in res.notes:
        console.print(f"[yellow]note:[/yellow] {n}")
    t = Table(title=f"equilibria at {res.speed_rpm:g} rpm")
    t.add_column("#")
    t.add_column("state")
    t.add_column("stable")
    t.add_column("eigenvalues (1/s)")
    for k, e in enumerate(res.equilibria):
        t.add_row(
            str(k + 1),
            np.array2string(np.asarray(e.state), precision=4),
            {"stable": "yes", "unstable": "no"}.get(e.status, e.status),
            ", ".join(_fmt_c(z) for z in e.eigenvalues),
        )
    console.print(t)
    if args.sweep:
        for h in res.hopf:
            where = (
                "central equilibrium"
                if h.after_fold == 0
                else f"branch after {h.after_fold} fold(s)"
            )
            console.print(
                f"Hopf at {h.rpm:.3f} rpm ({where}), frequency {h.frequency:.2f} "
                f"rad/s, first Lyapunov coefficient {h.lyapunov:.4g}: {h.kind}"
            )
        for f in res.folds:
            console.print(f"fold at {f:.3f} rpm")
        if not res.hopf and not res.folds:
            console.print("no fold or Hopf point in the sweep")
    if res.transient is not None:
        tr = res.transient
        console.print(
            f"transient over {tr.t[-1]:.3g} s: {tr.outcome}, final y = {tr.x[1, -1]:.4e} m"
        )
    if res.forced is not None:
        fr = res.forced
        console.print(
            f"unbalance {fr.unbalance:.3g} kg m ({fr.force:.3g} N): orbit "
            f"amplitude y {fr.amplitude_y:.4e} m (linear {fr.linear_amplitude_y:.4e}"
            f" m), x {fr.amplitude_x:.4e} m, {fr.outcome}"
        )
    if res.basin is not None:
        console.print(
            f"basin: {res.basin.converged_fraction * 100:.1f} % of the "
            f"{res.basin.outcome.size} initial offsets converge"
        )
    return 0
