"""The ``magsus`` command line.

Subcommands live in :mod:`magsus.commands` (one module each) and are discovered at start-up.
Errors a user can fix (:class:`~magsus.errors.MagsusError`) are printed as one message and give
exit status 2; there is never a traceback for bad input.
"""

from __future__ import annotations

import os

# The studies solve many small dense systems; multi-threaded BLAS only adds overhead there
# (measured: ~100x slower 100x100 solves on a loaded 2-core machine). Users can override.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import importlib
import pkgutil
import re
import signal
import sys
import threading

from rich.console import Console

from magsus import __version__
from magsus.errors import ConfigError, MagsusError


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="magsus",
        description="Analysis of magnetic suspension systems and active magnetic bearings.",
    )
    parser.add_argument("--version", action="version", version=f"magsus {__version__}")
    sub = parser.add_subparsers(title="studies and commands", dest="command", metavar="COMMAND")
    from magsus import commands

    mods = sorted(m.name for m in pkgutil.iter_modules(commands.__path__))
    for name in mods:
        mod = importlib.import_module(f"{commands.__name__}.{name}")
        if hasattr(mod, "register"):
            mod.register(sub)
    return parser


def cli_message(exc: MagsusError, flags: dict[str, str]) -> str:
    """The error text with the Python parameters it names replaced by the command's options.

    Library errors name the parameters a Python caller passed (``ConfigError.param``, one name
    or a tuple, e.g. ``"iron_width"``); a command lists its option per parameter in ``flags``
    (the parser default ``_flags``), so the same error reads ``--iron-width must be ...``
    here. The first whole-word occurrence of each named parameter is replaced (the
    message names it before any prose that might use the same word).
    """
    params = getattr(exc, "param", None)
    if not (params and flags and isinstance(exc, ConfigError)):
        return str(exc)
    msg = exc.message
    for param in (params,) if isinstance(params, str) else params:
        if param in flags:
            msg = re.sub(rf"(?<![\w.-]){re.escape(param)}(?![\w])", flags[param], msg, count=1)
    return str(ConfigError(msg, exc.source, exc.key))


PIPE_WIDTH = 100_000
"""Console width when the output is not a terminal (tables and lines are never cut)."""


class Terminated(BaseException):
    """SIGTERM, raised in the main thread so that the clean-up of an interrupted run (temporary
    folders, worker processes) happens as for Ctrl-C."""


def _terminate(signum, frame) -> None:
    raise Terminated(signum)


def main(argv: list[str] | None = None) -> int:
    """Run the command line; the exit status: 0 done, 2 bad input or an infeasible request
    (one line on stderr, no traceback), 130 interrupted (Ctrl-C), 143 terminated (SIGTERM)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    # piped or redirected output is printed at full width: no table is cut to 80 columns
    console = Console() if sys.stdout.isatty() else Console(width=PIPE_WIDTH)
    err = Console(stderr=True) if sys.stderr.isatty() else Console(stderr=True, width=PIPE_WIDTH)
    previous = None
    if threading.current_thread() is threading.main_thread():
        previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        status = int(args.func(args, console) or 0)
        sys.stdout.flush()
        return status
    except MagsusError as exc:
        err.print(
            f"error: {cli_message(exc, getattr(args, '_flags', None) or {})}",
            style="bold red",
            highlight=False,
            markup=False,
            soft_wrap=True,
        )
        return 2
    except KeyboardInterrupt:
        err.print("interrupted")
        return 130
    except Terminated:
        err.print("terminated")
        return 143
    except BrokenPipeError:
        # the reader went away (e.g. | head): nothing more to say, and nothing to flush later
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except OSError as exc:
        where = f" ({exc.filename})" if getattr(exc, "filename", None) else ""
        what = exc.strerror or str(exc)
        err.print(
            f"error: {what}{where}", style="bold red", highlight=False, markup=False, soft_wrap=True
        )
        return 2
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
