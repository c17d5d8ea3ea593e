"""One executor interface for independent pieces of long work.

Sweeps, multi-start searches and simulations over many initial conditions call
:func:`map_tasks`. It takes any ``concurrent.futures.Executor`` (a Dask
``distributed.Client.get_executor()`` works too), or builds a process pool with
``workers`` processes; ``workers=1`` runs serially in-process (deterministic, easy to debug).
Results come back in input order; ``progress(done, total)`` is called as pieces finish.

Interruption: workers of a pool made here ignore Ctrl-C (the parent handles it) and die with
the parent; when the parent is interrupted (KeyboardInterrupt, or the SIGTERM the CLI turns
into an exception) the pool is stopped at once (:func:`stop_workers`), so no worker outlives
the run and none prints a traceback.
"""

from __future__ import annotations

import ctypes
import os
import signal
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from numbers import Integral
from typing import Any, TypeVar

from threadpoolctl import threadpool_limits

T = TypeVar("T")
R = TypeVar("R")


def default_workers() -> int:
    """Number of worker processes to use by default (the CPUs available to this process)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - non-Linux
        return max(1, os.cpu_count() or 1)


def single_threaded_blas():
    """Context manager running BLAS single-threaded (restored afterwards).

    Searches that do many tiny dense operations, possibly in several processes at once, only
    oversubscribe the cores with BLAS threads (``threadpoolctl.threadpool_limits``).
    """
    return threadpool_limits(limits=1, user_api="blas")


def _worker_init() -> None:
    """Start-up of a worker process: Ctrl-C is the parent's to handle (the terminal sends it
    to the whole process group; a worker that took it would print a traceback), SIGTERM ends
    the worker at once, and on Linux the worker dies with its parent (PR_SET_PDEATHSIG), so
    no worker outlives a killed run."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG = 1
        if os.getppid() == 1:  # the parent died before prctl took effect
            os._exit(1)
    except (OSError, AttributeError):  # pragma: no cover - not Linux
        pass


def stop_workers(executor: ProcessPoolExecutor) -> None:
    """Stop a process pool now: queued tasks are cancelled and running workers terminated
    (``shutdown`` alone waits for the running tasks, which can take minutes)."""
    procs = list(getattr(executor, "_processes", {}).values())
    executor.shutdown(wait=False, cancel_futures=True)
    for p in procs:
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join(timeout=0.5)
        if p.is_alive():
            p.kill()


def new_pool(workers: int) -> ProcessPoolExecutor:
    """A process pool of ``workers`` processes whose workers leave interrupts to the parent
    and die with it (:func:`_worker_init`)."""
    return ProcessPoolExecutor(max_workers=workers, initializer=_worker_init)


def map_tasks(
    fn: Callable[[T], R],
    items: Iterable[T],
    *,
    workers: int | None = None,
    executor: Executor | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> list[R]:
    """Apply ``fn`` to every item, in parallel where asked, keeping input order.

    Parameters
    ----------
    fn : callable
        A picklable (module-level) function of one argument.
    items : iterable
        The independent pieces of work.
    workers : int, optional
        Process count when no executor is given; default :func:`default_workers`;
        1 means serial; never more processes than items are started.
    executor : concurrent.futures.Executor, optional
        Use this executor instead of creating one.
    progress : callable, optional
        ``progress(done, total)`` after each finished piece.
    """
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, Integral) or workers < 1
    ):
        from magsus.errors import ConfigError

        raise ConfigError(f"workers must be a positive integer, got {workers!r}")
    seq: Sequence[Any] = list(items)
    n = len(seq)
    if executor is None and (workers or default_workers()) == 1 or n <= 1:
        out = []
        for k, it in enumerate(seq):
            out.append(fn(it))
            if progress:
                progress(k + 1, n)
        return out
    own = executor is None
    ex = executor or new_pool(min(workers or default_workers(), n))
    try:
        futs = {ex.submit(fn, it): k for k, it in enumerate(seq)}
        results: list[Any] = [None] * n
        done = 0
        for fut in as_completed(futs):
            results[futs[fut]] = fut.result()
            done += 1
            if progress:
                progress(done, n)
    except BaseException:
        if own:
            stop_workers(ex)
        else:
            for f in futs:
                f.cancel()
        raise
    if own:
        ex.shutdown()
    return results
