"""``magsus report``: run every built-in study and write the HTML report."""

from __future__ import annotations

import argparse
from pathlib import Path

from rich.progress import BarColumn, Progress, SpinnerColumn, TextColumn, TimeElapsedColumn


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "report", help="run every built-in study; write index.html, results.json and figures"
    )
    p.add_argument(
        "--out",
        type=Path,
        default=Path("magsus-report"),
        help="output folder (default: ./magsus-report); an earlier report there "
        "is replaced in one step, any other file in it is kept",
    )
    p.set_defaults(func=run, _flags={"out": "--out"})


def run(args: argparse.Namespace, console) -> int:
    from magsus.report import build_report
    from magsus.report.output import check_destination

    out = check_destination(args.out)
    with Progress(
        SpinnerColumn(),
        TextColumn("{task.description}"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total}"),
        TimeElapsedColumn(),
        console=console,
        transient=False,
    ) as prog:
        task = prog.add_task("studies", total=None)

        def on_start(title: str, k: int, n: int) -> None:
            prog.update(task, total=n, completed=k, description=f"study: {title}")

        def progress(msg: str) -> None:
            prog.update(task, description=msg)

        sections = build_report(out, on_start=on_start, progress=progress)
        prog.update(task, completed=len(sections), description="done")
    console.print(f"report written: {out / 'index.html'} ({len(sections)} sections)")
    return 0
