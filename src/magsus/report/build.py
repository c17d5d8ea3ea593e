"""Assemble the report: run the user's systems (:mod:`magsus.report.systems`) and the
studies, write the page (:mod:`magsus.report.html`) and results.json into a temporary folder,
then swap it into place (:mod:`magsus.report.output`)."""

from __future__ import annotations

import importlib
import pkgutil
import shutil
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any

from magsus import __version__
from magsus.report.html import render_html
from magsus.report.interactive import write_plotly
from magsus.report.model import Section
from magsus.report.output import install, new_build_folder, write_manifest
from magsus.results import to_json

if TYPE_CHECKING:
    from magsus.report.systems import SystemOptions


def discover_studies() -> list[ModuleType]:
    """Study modules of :mod:`magsus.studies` that define ``report_section``, in order."""
    from magsus import studies

    mods = []
    for info in pkgutil.iter_modules(studies.__path__):
        mod = importlib.import_module(f"{studies.__name__}.{info.name}")
        if hasattr(mod, "report_section"):
            mods.append(mod)
    mods.sort(key=lambda m: (getattr(m, "REPORT_ORDER", 100), m.__name__))
    return mods


def _load_systems(systems: Sequence[Any]) -> list[tuple[Any, str]]:
    """(system, source) of every entry: a built-in name or a file path (loaded here, so that
    a bad file stops the report before any work), a ``(system, source)`` pair, or a system
    loaded already."""
    from magsus.systems import load

    out = []
    for item in systems:
        if isinstance(item, str | Path):
            out.append((load(item), str(item)))
        elif isinstance(item, tuple) and len(item) == 2 and isinstance(item[1], str | Path):
            out.append((item[0], str(item[1])))
        else:
            out.append((item, "given from Python"))
    return out


def _unique(titles: list[str]) -> list[str]:
    """The titles with " (2)", " (3)" ... added to repeats (results.json keys)."""
    seen: dict[str, int] = {}
    out = []
    for t in titles:
        seen[t] = seen.get(t, 0) + 1
        out.append(t if seen[t] == 1 else f"{t} ({seen[t]})")
    return out


def build_report(
    out: Path,
    on_start: Callable[[str, int, int], None] | None = None,
    progress: Callable[[str], None] | None = None,
    *,
    systems: Sequence[Any] = (),
    builtin: bool = True,
    interactive: bool = False,
    options: SystemOptions | None = None,
) -> list[Section]:
    """Run the user systems and the discovered studies; write ``out/index.html``,
    ``results.json`` and the figures.

    The report is assembled in a temporary folder beside ``out`` and swapped into place only
    when complete (:mod:`magsus.report.output`): an interrupted run never leaves a
    half-written report, and files of the user's under ``out`` are kept.

    Parameters
    ----------
    out : Path
        Destination folder (replaced if it exists).
    on_start : callable, optional
        ``on_start(title, index, total)`` before each system and study.
    progress : callable, optional
        ``progress(message)`` passed to the studies for sub-steps.
    systems : sequence of str, Path, loaded systems or (system, source) pairs
        The user's systems (files or built-in names, :func:`magsus.load`): one section each
        (:func:`magsus.report.systems.system_section`), first in the page; in results.json
        under ``"systems"``.
    builtin : bool
        Also run the built-in studies (results.json ``"studies"``).
    interactive : bool
        Draw the main figures of the user systems as plotly figures too (plotly.js written
        into ``out``; the page works offline).
    options : SystemOptions, optional
        What the system sections compute (point, speeds, basin, ...); its ``interactive``
        is set from ``interactive``.
    """
    import dataclasses

    import matplotlib

    from magsus.report.systems import SystemOptions, name_of, system_section

    matplotlib.use("Agg")
    out = Path(out).resolve()
    loaded = _load_systems(systems)
    options = dataclasses.replace(options or SystemOptions(), interactive=bool(interactive))
    tmp = new_build_folder(out)
    try:
        figdir = tmp / "figures"
        figdir.mkdir()
        mods = discover_studies() if builtin else []
        total = len(loaded) + len(mods)
        t0 = time.perf_counter()
        user: list[Section] = []
        for k, (system, source) in enumerate(loaded):
            if on_start:
                on_start(f"{name_of(system, source)} ({source})", k, total)
            user.append(system_section(system, source, figdir, options, index=k))
        studies: list[Section] = []
        for k, mod in enumerate(mods):
            if on_start:
                on_start(
                    getattr(mod, "REPORT_TITLE", mod.__name__.rsplit(".", 1)[-1]),
                    len(loaded) + k,
                    total,
                )
            studies.append(mod.report_section(figdir, progress or (lambda msg: None)))
        elapsed = time.perf_counter() - t0
        titles = _unique([s.title for s in user + studies])
        sections = [dataclasses.replace(s, title=t) for s, t in zip(user + studies, titles)]
        if interactive:
            write_plotly(tmp)
        page = render_html(
            sections,
            elapsed,
            figdir,
            intro=_intro(len(user), len(studies)),
            interactive=interactive,
        )
        (tmp / "index.html").write_text(page, encoding="utf-8")
        results = {
            "magsus_version": __version__,
            "systems": {s.title: s.to_dict() for s in sections[: len(user)]},
            "studies": {s.title: s.to_dict() for s in sections[len(user) :]},
        }
        (tmp / "results.json").write_text(to_json(results, indent=1), encoding="utf-8")
        write_manifest(tmp)
        install(tmp, out)
        return sections
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _intro(n_user: int, n_studies: int) -> str:
    """The page's first paragraph: what the sections are."""
    parts = []
    if n_user:
        parts.append(
            f"{n_user} system{'s' if n_user != 1 else ''} of yours, computed from the file "
            "named in each section's title (SI units)."
        )
    if n_studies:
        parts.append(
            "Every number of the built-in studies is computed on this machine; published "
            "values are from the references (NASA TP-3229; Meeker 1996; Hebbale &amp; Taylor)."
        )
    return " ".join(parts)
