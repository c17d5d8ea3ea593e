"""``magsus report``: run every built-in study and write the HTML report."""

from __future__ import annotations

import argparse
import os
import shutil
import tempfile
from pathlib import Path

from rich.progress import BarColumn, Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

from magsus.errors import ConfigError

REPORT_FILES = ("index.html", "results.json")
"""A folder holding one of these, and nothing but :data:`REPORT_ENTRIES`, is taken to be an
earlier report (safe to replace as a whole)."""

REPORT_ENTRIES = REPORT_FILES + ("figures",)
"""Everything ``magsus report`` writes into its folder."""


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("report", help="run every built-in study; write index.html, "
                       "results.json and figures")
    p.add_argument("--out", type=Path, default=Path("magsus-report"),
                   help="output folder, replaced if it holds an earlier report "
                   "(default: ./magsus-report)")
    p.set_defaults(func=run)


def check_out(out: Path) -> Path:
    """The resolved output folder, or a ConfigError saying why it cannot be written.

    Checked before any study runs (the studies take minutes): the destination must be a
    folder that is absent, empty or an earlier report (it is replaced as a whole), must not
    be the current folder or one of its parents, and its parent must be writable.
    """
    if str(out).strip() == "":
        raise ConfigError("--out must name a folder (got an empty path)")
    try:
        res = out.expanduser().resolve()
    except (OSError, RuntimeError) as exc:
        raise ConfigError(f"--out {out}: not a usable path ({exc})") from None
    cwd = Path.cwd().resolve()
    if res == cwd or res in cwd.parents or res == Path(res.anchor):
        raise ConfigError(f"--out {out}: refusing to replace the current folder or one of "
                          "its parents; give a new folder such as magsus-report")
    if res.exists():
        if not res.is_dir():
            raise ConfigError(f"--out {out}: exists and is not a folder")
        try:
            entries = [p.name for p in res.iterdir()]
        except OSError as exc:
            raise ConfigError(f"--out {out}: cannot read the folder "
                              f"({exc.strerror or exc})") from None
        if entries and not any(name in entries for name in REPORT_FILES):
            raise ConfigError(f"--out {out}: the folder is not empty and holds no earlier "
                              "report (no index.html or results.json); it would be replaced "
                              "as a whole, so give a new or empty folder")
        foreign = sorted(name for name in entries if name not in REPORT_ENTRIES)
        if foreign:
            shown = ", ".join(foreign[:5]) + (f" and {len(foreign) - 5} more"
                                              if len(foreign) > 5 else "")
            raise ConfigError(f"--out {out}: the folder holds files that are not part of a "
                              f"magsus report ({shown}); it would be replaced as a whole, so "
                              "they would be lost: give a new or empty folder")
    parent = res.parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        probe = tempfile.mkdtemp(prefix=f".{res.name}.probe-", dir=parent)
    except OSError as exc:
        raise ConfigError(f"--out {out}: cannot create the report folder in {parent} "
                          f"({exc.strerror or exc})") from None
    shutil.rmtree(probe, ignore_errors=True)
    if not os.access(parent, os.W_OK | os.X_OK):  # pragma: no cover - mkdtemp caught it
        raise ConfigError(f"--out {out}: {parent} is not writable")
    return res


def run(args: argparse.Namespace, console) -> int:
    from magsus.report import build_report

    out = check_out(args.out)
    with Progress(SpinnerColumn(), TextColumn("{task.description}"), BarColumn(),
                  TextColumn("{task.completed}/{task.total}"), TimeElapsedColumn(),
                  console=console, transient=False) as prog:
        task = prog.add_task("studies", total=None)

        def on_start(title: str, k: int, n: int) -> None:
            prog.update(task, total=n, completed=k, description=f"study: {title}")

        def progress(msg: str) -> None:
            prog.update(task, description=msg)

        sections = build_report(out, on_start=on_start, progress=progress)
        prog.update(task, completed=len(sections), description="done")
    console.print(f"report written: {out / 'index.html'} ({len(sections)} sections)")
    return 0
