"""Assemble the report atomically: build in a temporary folder, then move it into place."""

from __future__ import annotations

import html
import importlib
import pkgutil
import shutil
import time
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

from magsus import __version__
from magsus.report.model import Section, tally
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


def _fmt(v: Any) -> str:
    if v is None:
        return "&mdash;"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int | np.integer):
        return str(int(v))
    if isinstance(v, float | np.floating):
        v = float(v)
        if v == 0:
            return "0"
        if abs(v) < 1e-9:              # residuals and round-off: the order of magnitude
            return f"{v:.1e}"
        if abs(v) >= 1e5 or abs(v) < 1e-3:
            return f"{v:.4e}"
        return f"{v:.6g}"
    return html.escape(str(v))


_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1200px;margin:2em auto;
padding:0 1em;color:#222;line-height:1.45}
h1{border-bottom:2px solid #345}h2{border-bottom:1px solid #aaa;margin-top:2.2em}
table{border-collapse:collapse;margin:0.8em 0;font-size:0.9em}
td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}th{background:#eef}
td.q{text-align:left}td.ok{background:#e6f6e6}td.bad{background:#fbe3e3}
figure{display:inline-block;margin:0.6em;vertical-align:top;max-width:560px}
figure.wide{display:block;max-width:100%}
figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:0.85em;color:#444}
table.score td:first-child{text-align:left}
.note{font-size:0.9em;color:#444;background:#f7f7f2;border-left:3px solid #bb9;padding:0.3em 0.8em}
nav li{display:inline;margin-right:1.2em}
"""


def _tally_text(sec: Section) -> str:
    w, o, n = tally(sec)
    return (f"{w + o + n} comparisons with the seed: {w} within tolerance, {o} outside, "
            f"{n} not comparable (see each row's note).")


def _png_width(path: Path) -> int:
    """Pixel width from a PNG header (0 if unreadable)."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(24)
        return int.from_bytes(head[16:20], "big") if head[:8] == b"\x89PNG\r\n\x1a\n" else 0
    except OSError:
        return 0


def _section_html(idx: int, sec: Section, figdir: Path | None = None) -> str:
    out = [f'<h2 id="s{idx}">{html.escape(sec.title)}</h2>']
    if sec.summary:
        out.append(f"<p>{html.escape(sec.summary)}</p>")
    if sec.comparisons:
        out.append(f"<p><b>{html.escape(_tally_text(sec))}</b></p>")
    if sec.comparisons:
        out.append("<table><tr><th>quantity</th><th>ours</th><th>published</th>"
                   "<th>unit</th><th>tolerance</th><th>within</th><th>note</th></tr>")
        for c in sec.comparisons:
            cls = "" if c.ok is None else (' class="ok"' if c.ok else ' class="bad"')
            ok = "&mdash;" if c.ok is None else ("yes" if c.ok else "no")
            out.append(
                f'<tr><td class="q">{html.escape(c.quantity)}</td><td>{_fmt(c.ours)}</td>'
                f"<td>{_fmt(c.published)}</td><td>{html.escape(c.unit)}</td>"
                f"<td>{html.escape(c.tolerance)}</td><td{cls}>{ok}</td>"
                f'<td class="q">{html.escape(c.note)}</td></tr>')
        out.append("</table>")
    for t in sec.tables:
        out.append(f"<h3>{html.escape(t.title)}</h3><table><tr>"
                   + "".join(f"<th>{html.escape(str(h))}</th>" for h in t.header) + "</tr>")
        for row in t.rows:
            cells = "".join(
                (f'<td class="q">{_fmt(v)}</td>' if j == 0 else f"<td>{_fmt(v)}</td>")
                for j, v in enumerate(row))
            out.append(f"<tr>{cells}</tr>")
        out.append("</table>")
        if t.note:
            out.append(f'<p class="note">{html.escape(t.note)}</p>')
    for n in sec.notes:
        out.append(f'<p class="note">{html.escape(n)}</p>')
    for f in sec.figures:
        src = f"figures/{html.escape(f.filename)}"
        wide = figdir is not None and _png_width(figdir / f.filename) > 900
        cls = ' class="wide"' if wide else ""
        out.append(f'<figure{cls}><a href="{src}"><img src="{src}" alt=""></a>'
                   f"<figcaption>{html.escape(f.caption)}</figcaption></figure>")
    return "\n".join(out)


def _scoreboard(sections: list[Section]) -> str:
    rows = []
    tot = [0, 0, 0]
    for i, s in enumerate(sections):
        t = tally(s)
        tot = [a + b for a, b in zip(tot, t)]
        rows.append(f'<tr><td><a href="#s{i}">{html.escape(s.title)}</a></td>'
                    + "".join(f"<td>{x}</td>" for x in t) + "</tr>")
    rows.append("<tr><td><b>all</b></td>" + "".join(f"<td><b>{x}</b></td>" for x in tot)
                + "</tr>")
    return ('<table class="score"><tr><th>study</th><th>within tolerance</th>'
            "<th>outside tolerance</th><th>not comparable</th></tr>" + "".join(rows)
            + "</table><p class=\"note\">Outside tolerance: the published value is not "
            "reproduced, and the row's note says what was checked and why. Not comparable: "
            "no published value, or one that belongs to a model the seed does not give in full "
            "(e.g. printed gains that do not place the stated poles).</p>")


def render_html(sections: list[Section], elapsed: float, figdir: Path | None = None) -> str:
    nav = "".join(f'<li><a href="#s{i}">{html.escape(s.title)}</a></li>'
                  for i, s in enumerate(sections))
    body = "\n".join(_section_html(i, s, figdir) for i, s in enumerate(sections))
    return (f"<!doctype html><html><head><meta charset='utf-8'><title>magsus report</title>"
            f"<style>{_CSS}</style></head><body><h1>magsus report</h1>"
            f"<p>magsus {__version__}; {len(sections)} studies; built in {elapsed:.1f} s. "
            f"Every number is computed on this machine; published values are from the seeds "
            f"(NASA TP-3229; Meeker 1996; Hebbale &amp; Taylor).</p>"
            f"<nav><ul>{nav}</ul></nav>{_scoreboard(sections)}{body}</body></html>")


def build_report(out: Path, on_start: Callable[[str, int, int], None] | None = None,
                 progress: Callable[[str], None] | None = None) -> list[Section]:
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
                on_start(getattr(mod, "REPORT_TITLE", mod.__name__.rsplit(".", 1)[-1]), k,
                         len(mods))
            sections.append(mod.report_section(figdir, progress or (lambda msg: None)))
        elapsed = time.perf_counter() - t0
        (tmp / "index.html").write_text(render_html(sections, elapsed, figdir),
                                        encoding="utf-8")
        results = {"magsus_version": __version__,
                   "studies": {s.title: s.to_dict() for s in sections}}
        (tmp / "results.json").write_text(to_json(results, indent=1), encoding="utf-8")
        write_manifest(tmp)
        install(tmp, out)
        return sections
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
