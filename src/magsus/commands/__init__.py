"""CLI subcommands.

Each module here defines ``register(subparsers)`` that adds one subcommand whose handler
is stored as ``func`` in the parser defaults: ``func(args, console) -> int`` (exit status).
Modules are discovered automatically; adding a study's command needs no edit elsewhere.
"""

from contextlib import contextmanager

from rich.table import Table as _RichTable


class Table(_RichTable):
    """A rich table whose cells wrap instead of being cut with an ellipsis: in a narrow
    terminal a 12 x 12 matrix or a long coil string stays complete (piped output is printed
    at full width, see :func:`magsus.cli.main`)."""

    def add_column(self, *args, **kw):
        kw.setdefault("overflow", "fold")
        super().add_column(*args, **kw)


@contextmanager
def progress_bar(console, label: str, *, enabled: bool = True):
    """A determinate progress bar with elapsed time and an estimate of the time left.

    Yields ``update(done, total)`` (the callback the library's long functions take). Until the
    first call the bar says "starting" instead of showing an unknown total; with ``enabled``
    False (e.g. ``--json``) nothing is drawn.
    """
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    if not enabled:
        yield lambda done, total: None
        return
    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("elapsed"),
        TimeElapsedColumn(),
        TextColumn("left"),
        TimeRemainingColumn(),
        console=console,
        transient=True,
    ) as prog:
        task = prog.add_task(f"{label} (starting)", total=None)

        def update(done: float, total: float) -> None:
            prog.update(task, completed=done, total=total, description=label)

        yield update
