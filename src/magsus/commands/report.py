"""``magsus report``: the HTML report of the user's systems (``--system FILE``, one section
each) and of the built-in studies."""

from __future__ import annotations

import argparse
from pathlib import Path

from rich.progress import BarColumn, Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

DESCRIPTION = """\
Write DIR/index.html, DIR/results.json and DIR/figures/*.png.

Without --system: every built-in study (the reproductions of the references, about five
minutes). With --system FILE (repeatable; a TOML file of any kind, or a built-in name): one
section per system with the figures of its kind (bearing: load capacity, bias flux, stiffness,
coil currents; planar array: modes, currents versus yaw, field maps; helmet: workspace maps,
singular set, skid angles; rotor: equilibria versus speed, eigenvalue loci, a transient, the
basin with --basin), and the built-in studies only when --builtin is given as well."""


def _sweep(text: str) -> tuple[float, float]:
    lo, sep, hi = text.partition(":")
    if not sep:
        raise argparse.ArgumentTypeError(f"expected LO:HI in rpm, got {text!r}")
    return float(lo), float(hi)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "report",
        help="the HTML report of your systems (--system FILE) or of every built-in study",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "--out",
        type=Path,
        default=Path("magsus-report"),
        metavar="DIR",
        help="output folder (default: ./magsus-report); an earlier report there "
        "is replaced in one step, any other file in it is kept",
    )
    p.add_argument(
        "--system",
        action="append",
        default=[],
        metavar="FILE",
        help="a system of yours (TOML file of any kind, or a built-in name); repeat for more",
    )
    p.add_argument(
        "--builtin",
        action="store_true",
        help="with --system: add the built-in studies after your systems (without --system "
        "they are the report)",
    )
    p.add_argument(
        "--interactive",
        action="store_true",
        help="also draw the main figures of your systems as zoomable plotly figures with "
        "hover values (plotly.js written into DIR: works offline)",
    )
    p.add_argument(
        "--point",
        nargs=3,
        type=float,
        metavar=("X", "Y", "Z"),
        help="helmets: the seed position of the point maps, m (default: a point in general "
        "position inside the operating region)",
    )
    p.add_argument(
        "--direction",
        nargs=3,
        type=float,
        metavar=("FX", "FY", "FZ"),
        help="helmets: the force direction at that point (default: 0.736 -0.624 0.259)",
    )
    p.add_argument(
        "--speed", type=float, default=0.0, help="rotors: spin speed of the transient, rpm"
    )
    p.add_argument(
        "--sweep",
        type=_sweep,
        default=(0.0, 50000.0),
        metavar="LO:HI",
        help="rotors: speed range of the equilibrium branches, rpm (default 0:50000)",
    )
    p.add_argument(
        "--basin",
        type=int,
        metavar="N",
        help="rotors: an N x N basin of attraction at --speed (N^2 simulations)",
    )
    p.add_argument(
        "--max-failed",
        type=int,
        default=1,
        metavar="K",
        help="radial bearings: fault cases with up to K failed coils (default 1)",
    )
    p.set_defaults(
        func=run,
        _flags={
            "out": "--out",
            "point_m": "--point",
            "direction": "--direction",
            "speed_rpm": "--speed",
            "sweep_rpm": "--sweep",
            "basin": "--basin",
            "max_failed": "--max-failed",
            "system": "--system",
        },
    )


def run(args: argparse.Namespace, console) -> int:
    from magsus.report import build_report
    from magsus.report.output import check_destination
    from magsus.report.systems import SystemOptions
    from magsus.systems import load

    options = SystemOptions(
        point_m=tuple(args.point) if args.point else None,
        direction=tuple(args.direction) if args.direction else None,
        speed_rpm=args.speed,
        sweep_rpm=args.sweep,
        basin=args.basin,
        max_failed=args.max_failed,
    )
    out = check_destination(args.out)
    systems = [(load(f), f) for f in args.system]  # a bad file stops here, before any work
    with Progress(
        SpinnerColumn(),
        TextColumn("{task.description}"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total}"),
        TimeElapsedColumn(),
        console=console,
        transient=False,
    ) as prog:
        task = prog.add_task("report", total=None)

        def on_start(title: str, k: int, n: int) -> None:
            prog.update(task, total=n, completed=k, description=title)

        def progress(msg: str) -> None:
            prog.update(task, description=msg)

        sections = build_report(
            out,
            on_start=on_start,
            progress=progress,
            systems=systems,
            builtin=args.builtin or not args.system,
            interactive=args.interactive,
            options=options,
        )
        prog.update(task, completed=len(sections), description="done")
    console.print(f"report written: {out / 'index.html'} ({len(sections)} sections)")
    return 0
