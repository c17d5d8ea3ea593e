"""The report's output folder: built aside, swapped in atomically, nothing of the user's lost.

A report is written into a temporary folder ``.DIR.tmp-PID-XXXX`` beside ``DIR`` and becomes
``DIR`` in one step:

* **What a report owns.** Every report writes a manifest (:data:`MANIFEST`, JSON) listing the
  files it wrote. A new report replaces only those; every other file under ``DIR`` (a user's
  notes, a file dropped into ``DIR/figures/``) is carried over to the new report at the same
  place, by a hard link made before the swap (so at every moment it exists under ``DIR``).
  A folder written by a magsus that kept no manifest (its results.json names a magsus
  version, or its index.html is a magsus report) owns ``index.html``, ``results.json`` and
  ``figures/*.png``.
* **Atomic swap.** On Linux the new folder and ``DIR`` are exchanged by one ``renameat2``
  system call with ``RENAME_EXCHANGE``: an interruption at any moment leaves either the old or
  the new report complete at ``DIR``. Elsewhere (or on a file system without the call) ``DIR``
  is renamed aside to ``.DIR.old-PID`` and the new one renamed into place; a run that finds
  ``DIR`` missing but an ``.DIR.old-*`` of a dead run restores it first.
* **No leftovers.** Temporary and old folders of runs that are no longer alive are removed at
  the start of the next run (their PID is in their name).
"""

from __future__ import annotations

import ctypes
import errno
import json
import os
import re
import shutil
import tempfile
from collections.abc import Iterable
from pathlib import Path

from magsus.errors import ConfigError

MANIFEST = ".magsus-report.json"
"""The file, inside a report folder, that lists what the report wrote."""

LEGACY_FILES = ("index.html", "results.json")
"""What a report of a magsus without manifests wrote at the top level (plus figures/*.png)."""

_AT_FDCWD = -100
_RENAME_EXCHANGE = 2
_RENAME_NOREPLACE = 1


def _renameat2(src: Path, dst: Path, flags: int) -> bool:
    """``renameat2(src, dst, flags)``; False where the call does not exist or the file system
    does not support the flag (the caller falls back), OSError for real failures."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):  # pragma: no cover - not glibc
        return False
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    if fn(_AT_FDCWD, os.fsencode(src), _AT_FDCWD, os.fsencode(dst), flags) == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP):  # pragma: no cover - old kernel
        return False
    raise OSError(err, os.strerror(err), str(dst))


def owned_files(folder: Path) -> set[str] | None:
    """The files (paths relative to ``folder``) an earlier report in ``folder`` wrote, or
    None when ``folder`` holds no report (neither a manifest nor the files of an old one)."""
    man = folder / MANIFEST
    if man.is_file():
        try:
            files = json.loads(man.read_text(encoding="utf-8"))["files"]
            return {str(f) for f in files} | {MANIFEST}
        except (OSError, ValueError, KeyError, TypeError):
            pass  # a damaged manifest: fall back to what every report writes
    if not _legacy_report(folder):
        return None
    figs = folder / "figures"
    pngs = {f"figures/{p.name}" for p in figs.glob("*.png")} if figs.is_dir() else set()
    return set(LEGACY_FILES) | pngs | {MANIFEST}


def _legacy_report(folder: Path) -> bool:
    """True when ``folder`` holds a report of a magsus that wrote no manifest: its
    results.json names a magsus version, or its index.html is titled "magsus report" (an
    index.html of the user's own site is not taken for one)."""
    try:
        res = json.loads((folder / "results.json").read_text(encoding="utf-8"))
        if isinstance(res, dict) and "magsus_version" in res:
            return True
    except (OSError, ValueError):
        pass
    try:
        head = (folder / "index.html").read_text(encoding="utf-8", errors="replace")[:4096]
    except OSError:
        return False
    return "<title>magsus report</title>" in head


def user_files(folder: Path) -> list[str]:
    """Files under ``folder`` that no report wrote (relative paths; symbolic links count as
    files and are not followed)."""
    owned = owned_files(folder) or set()
    out = []
    for root, dirs, files in os.walk(folder):
        rel = Path(root).relative_to(folder)
        for name in files + [d for d in dirs if (Path(root) / d).is_symlink()]:
            r = (rel / name).as_posix()
            if r not in owned:
                out.append(r)
    return sorted(out)


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # pragma: no cover - someone else's process
        return True
    return True


_LEFTOVER = re.compile(r"^\.(?P<name>.+)\.(?P<kind>tmp|old|probe)-(?P<pid>\d+)(-.*)?$")


def clean_leftovers(out: Path) -> list[Path]:
    """Remove temporary and old folders of dead runs beside ``out``; restore ``out`` from an
    old folder when a run died between the two renames of the fallback swap. Returns the
    folders removed."""
    removed = []
    parent = out.parent
    if not parent.is_dir():
        return removed
    for p in sorted(parent.iterdir()):
        m = _LEFTOVER.match(p.name)
        if not m or m["name"] != out.name or not p.is_dir() or _pid_alive(int(m["pid"])):
            continue
        if m["kind"] == "old" and not out.exists():
            p.rename(out)  # the fallback swap was interrupted: the old report returns
            continue
        shutil.rmtree(p, ignore_errors=True)
        removed.append(p)
    return removed


def check_destination(out: Path, what: str = "out") -> Path:
    """The resolved destination, or a ConfigError saying why a report cannot go there.

    Checked before any work starts: ``out`` must be absent, an empty folder or an earlier
    report (whose user files are kept), not the current folder or one of its parents, and
    both its parent and (if it exists) the folder itself must be writable (a probe folder is
    created and removed).
    """
    if str(out).strip() == "":
        raise ConfigError(f"{what} must name a folder (got an empty path)", param=what)
    try:
        res = Path(out).expanduser().resolve()
        exists = res.exists()
    except (OSError, RuntimeError) as exc:
        raise ConfigError(
            f"{what} {_short(out)}: not a usable path ({getattr(exc, 'strerror', None) or exc})",
            param=what,
        ) from None
    cwd = Path.cwd().resolve()
    if res == cwd or res in cwd.parents or res == Path(res.anchor):
        raise ConfigError(
            f"{what} {out}: refusing to replace the current folder or one of "
            "its parents; give a new folder such as magsus-report",
            param=what,
        )
    if exists:
        if not res.is_dir():
            raise ConfigError(f"{what} {out}: exists and is not a folder", param=what)
        try:
            entries = [p.name for p in res.iterdir()]
        except OSError as exc:
            raise ConfigError(
                f"{what} {out}: cannot read the folder ({exc.strerror or exc})", param=what
            ) from None
        if entries and owned_files(res) is None:
            raise ConfigError(
                f"{what} {out}: the folder is not empty and holds no earlier "
                "report (no index.html, results.json or report manifest); give "
                "a new or empty folder",
                param=what,
            )
    for where in [res.parent] + ([res] if exists else []):
        try:
            where.mkdir(parents=True, exist_ok=True)
            probe = tempfile.mkdtemp(prefix=f".{res.name}.probe-{os.getpid()}-", dir=where)
            os.rmdir(probe)
        except OSError as exc:
            raise ConfigError(
                f"{what} {_short(out)}: cannot write in {_short(where)} ({exc.strerror or exc})",
                param=what,
            ) from None
    return res


def _short(p) -> str:
    s = str(p)
    return s if len(s) <= 120 else f"{s[:60]}...{s[-60:]}"


def new_build_folder(out: Path) -> Path:
    """A fresh temporary folder beside ``out`` for building a report (after removing the
    leftovers of dead runs)."""
    clean_leftovers(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    return Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-{os.getpid()}-", dir=out.parent))


def write_manifest(folder: Path, extra: Iterable[str] = ()) -> None:
    """Record every file now in ``folder`` (the report's own) in its manifest."""
    files = sorted(
        {(Path(r).relative_to(folder) / f).as_posix() for r, _, fs in os.walk(folder) for f in fs}
        | set(extra)
    )
    (folder / MANIFEST).write_text(json.dumps({"files": files}, indent=1), encoding="utf-8")


def _carry_over(old: Path, new: Path) -> None:
    """Link (or copy) the user's files of ``old`` into ``new`` at the same places."""
    for rel in user_files(old):
        src, dst = old / rel, new / rel
        if dst.exists() or dst.is_symlink():
            raise ConfigError(
                f"{dst.relative_to(new)} in {old} is a file of yours, and this "
                "report writes a file of the same name: move yours and run again"
            )
        dst.parent.mkdir(parents=True, exist_ok=True)
        if src.is_symlink():
            os.symlink(os.readlink(src), dst)
            continue
        try:
            os.link(src, dst)
        except OSError:
            shutil.copy2(src, dst)


def install(tmp: Path, out: Path) -> None:
    """Make the finished report in ``tmp`` the folder ``out`` in one step (see the module
    docstring); the old report, if any, is removed afterwards, the user's files kept."""
    os.chmod(tmp, 0o755)
    if out.exists():
        _carry_over(out, tmp)
        if _renameat2(tmp, out, _RENAME_EXCHANGE):
            shutil.rmtree(tmp, ignore_errors=True)  # tmp now holds the old report
            return
        old = out.with_name(f".{out.name}.old-{os.getpid()}")
        out.rename(old)
        tmp.rename(out)
        shutil.rmtree(old, ignore_errors=True)
        return
    if not _renameat2(tmp, out, _RENAME_NOREPLACE):
        tmp.rename(out)
