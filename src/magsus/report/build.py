"""Assemble the report: run the studies, write the page (:mod:`magsus.report.html`) and
results.json into a temporary folder, then swap it into place (:mod:`magsus.report.output`)."""

from __future__ import annotations

import importlib
import pkgutil
import shutil
import time
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

from magsus import __version__
from magsus.report.html import render_html
from magsus.report.model import Section
from magsus.report.output import install, new_build_folder, write_manifest
from magsus.results import to_json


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


def build_report(
    out: Path,
    on_start: Callable[[str, int, int], None] | None = None,
    progress: Callable[[str], None] | None = None,
) -> list[Section]:
    """Run every discovered study and write ``out/index.html``, ``results.json``, figures.

    The report is assembled in a temporary folder beside ``out`` and swapped into place only
    when complete (:mod:`magsus.report.output`): an interrupted run never leaves a
    half-written report, and files of the user's under ``out`` are kept.

    Parameters
    ----------
    out : Path
        Destination folder (replaced if it exists).
    on_start : callable, optional
        ``on_start(title, index, total)`` before each study.
    progress : callable, optional
        ``progress(message)`` passed to the studies for sub-steps.
    """
    import matplotlib

    matplotlib.use("Agg")
    out = Path(out).resolve()
    tmp = new_build_folder(out)
    try:
        figdir = tmp / "figures"
        figdir.mkdir()
        mods = discover_studies()
        t0 = time.perf_counter()
        sections: list[Section] = []
        for k, mod in enumerate(mods):
            if on_start:
                on_start(
                    getattr(mod, "REPORT_TITLE", mod.__name__.rsplit(".", 1)[-1]), k, len(mods)
                )
            sections.append(mod.report_section(figdir, progress or (lambda msg: None)))
        elapsed = time.perf_counter() - t0
        (tmp / "index.html").write_text(render_html(sections, elapsed, figdir), encoding="utf-8")
        results = {
            "magsus_version": __version__,
            "studies": {s.title: s.to_dict() for s in sections},
        }
        (tmp / "results.json").write_text(to_json(results, indent=1), encoding="utf-8")
        write_manifest(tmp)
        install(tmp, out)
        return sections
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
