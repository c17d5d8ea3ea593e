"""The report's HTML page: readable on a phone and on a wide screen, working offline.

Layout: the page opens with the scoreboard (its counts link to the rows they count) and the
list of sections; each section shows its summary, its tally and its figures first, then its
comparisons (rows outside tolerance open, the others collapsed in ``<details>`` whose summary
line carries their count), then its tables (long ones collapsed) and notes. Every table sits in
a horizontal scroll container, so a wide table never widens the page; a wide figure is shown
inside one at a readable size and links to the full-size image. A small inline script opens
the collapsed block a link points into. No external resource is loaded.
"""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any

import numpy as np

from magsus import __version__
from magsus.report.interactive import INIT_SCRIPT, PLOTLY_FILE, plot_html
from magsus.report.model import Comparison, Section, tally

LONG_TABLE = 12
"""Tables with more rows than this are collapsed (their title stays visible)."""

WIDE_FIGURE_PX = 900
"""Figures wider than this (pixels) are shown in a scroll box at a readable size."""

CSS = """
*{box-sizing:border-box}
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1200px;
margin:1.5em auto;padding:0 0.8em;color:#222;line-height:1.45;overflow-wrap:anywhere}
h1{border-bottom:2px solid #345;font-size:1.6em}h2{border-bottom:1px solid #aaa;margin-top:2em}
.scroll{overflow-x:auto;max-width:100%;-webkit-overflow-scrolling:touch}
table{border-collapse:collapse;margin:0.6em 0;font-size:0.9em}
td,th{border:1px solid #ccc;padding:3px 8px;text-align:right;overflow-wrap:normal}
th{background:#eef}td.q{text-align:left;min-width:12em;overflow-wrap:anywhere}
td.ok{background:#e6f6e6}td.bad{background:#fbe3e3}
table.score td:first-child{text-align:left}
details{margin:0.5em 0}summary{cursor:pointer;font-weight:600}
.figs{display:flex;flex-wrap:wrap;gap:0.8em}
figure{margin:0.4em 0;flex:1 1 420px;max-width:560px}
figure img{width:100%;height:auto;border:1px solid #ddd}
figure.wide{flex-basis:100%;max-width:100%}
figure.wide .scroll img{width:100%;min-width:760px}
figure.interactive{flex-basis:100%;max-width:100%}
.iplot{width:100%}
figcaption{font-size:0.85em;color:#444}
.note{font-size:0.9em;color:#444;background:#f7f7f2;border-left:3px solid #bb9;padding:0.3em 0.8em}
nav ul{padding-left:1.2em}
@media (max-width:600px){body{margin:0.8em auto}td,th{padding:2px 5px}}
"""

SCRIPT = """
function openTarget(){var id=decodeURIComponent(location.hash.slice(1));if(!id)return;
var el=document.getElementById(id);while(el){if(el.tagName==='DETAILS')el.open=true;
el=el.parentElement;}var t=document.getElementById(id);if(t)t.scrollIntoView();}
window.addEventListener('hashchange',openTarget);window.addEventListener('load',openTarget);
"""


def fmt(v: Any) -> str:
    """One cell: numbers to 6 significant digits (residuals as an order of magnitude)."""
    if v is None:
        return "&mdash;"
    if isinstance(v, bool | np.bool_):
        return "yes" if v else "no"
    if isinstance(v, int | np.integer):
        return str(int(v))
    if isinstance(v, float | np.floating):
        v = float(v)
        if v == 0:
            return "0"
        if abs(v) < 1e-9:  # residuals and round-off: the order of magnitude
            return f"{v:.1e}"
        if abs(v) >= 1e5 or abs(v) < 1e-3:
            return f"{v:.4e}"
        return f"{v:.6g}"
    return html.escape(str(v))


def tally_text(sec: Section) -> str:
    w, o, n = tally(sec)
    return (
        f"{w + o + n} comparisons with the reference: {w} within tolerance, {o} outside, "
        f"{n} not comparable (see each row's note)."
    )


def png_width(path: Path) -> int:
    """Pixel width from a PNG header (0 if unreadable)."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(24)
        return int.from_bytes(head[16:20], "big") if head[:8] == b"\x89PNG\r\n\x1a\n" else 0
    except OSError:
        return 0


def _table(header, rows, cell_class=None) -> str:
    out = [
        '<div class="scroll"><table><tr>'
        + "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
        + "</tr>"
    ]
    out += rows
    out.append("</table></div>")
    return "".join(out)


def _comparison_row(c: Comparison, anchor: str) -> str:
    cls = "" if c.ok is None else (' class="ok"' if c.ok else ' class="bad"')
    ok = "&mdash;" if c.ok is None else ("yes" if c.ok else "no")
    return (
        f'<tr id="{anchor}"><td class="q">{html.escape(c.quantity)}</td>'
        f"<td>{fmt(c.ours)}</td><td>{fmt(c.published)}</td><td>{html.escape(c.unit)}</td>"
        f"<td>{html.escape(c.tolerance)}</td><td{cls}>{ok}</td>"
        f'<td class="q">{html.escape(c.note)}</td></tr>'
    )


COMPARISON_HEADER = ("quantity", "ours", "published", "unit", "tolerance", "within", "note")
GROUPS = (
    ("outside", False, "outside tolerance"),
    ("within", True, "within tolerance"),
    ("na", None, "not comparable"),
)
"""Comparison groups: anchor suffix, ``ok`` value, label."""


def comparisons_html(idx: int, comps: tuple[Comparison, ...]) -> str:
    """The comparisons of section ``idx`` in three groups; rows outside tolerance shown open,
    the other groups collapsed; each group and row has an anchor (``s{idx}-outside``...)."""
    out = []
    for key, ok, label in GROUPS:
        rows = [
            _comparison_row(c, f"s{idx}-{key}-{j}")
            for j, c in enumerate(c for c in comps if (None if c.ok is None else bool(c.ok)) is ok)
        ]
        if not rows:
            continue
        table = _table(COMPARISON_HEADER, rows)
        summary = f"{len(rows)} {label}"
        if ok is False:
            out.append(f'<div id="s{idx}-{key}"><h3>{summary}</h3>{table}</div>')
        else:
            out.append(f'<details id="s{idx}-{key}"><summary>{summary}</summary>{table}</details>')
    return "\n".join(out)


def _free_table(idx: int, k: int, t) -> str:
    rows = [
        "<tr>"
        + "".join(
            (f'<td class="q">{fmt(v)}</td>' if j == 0 else f"<td>{fmt(v)}</td>")
            for j, v in enumerate(row)
        )
        + "</tr>"
        for row in t.rows
    ]
    body = _table(t.header, rows)
    note = f'<p class="note">{html.escape(t.note)}</p>' if t.note else ""
    title = html.escape(t.title)
    if len(t.rows) > LONG_TABLE:
        return (
            f'<details id="s{idx}-t{k}"><summary>{title} ({len(t.rows)} rows)</summary>'
            f"{body}{note}</details>"
        )
    return f'<h3 id="s{idx}-t{k}">{title}</h3>{body}{note}'


def _figures(idx: int, sec: Section, figdir: Path | None, interactive: bool = False) -> str:
    if not sec.figures:
        return ""
    out = ['<div class="figs">']
    for k, f in enumerate(sec.figures):
        src = f"figures/{html.escape(f.filename)}"
        wide = figdir is not None and png_width(figdir / f.filename) > WIDE_FIGURE_PX
        img = f'<img src="{src}" alt="{html.escape(f.caption[:120])}" loading="lazy">'
        if interactive and f.interactive:
            out.append(
                f'<figure class="interactive">{plot_html(f"s{idx}-p{k}", f.interactive)}'
                f"<noscript>{img}</noscript><figcaption>{html.escape(f.caption)} "
                f'(<a href="{src}">static image</a>)</figcaption></figure>'
            )
        elif wide:
            out.append(
                f'<figure class="wide"><div class="scroll"><a href="{src}">{img}</a>'
                f"</div><figcaption>{html.escape(f.caption)} "
                f'(<a href="{src}">full size</a>)</figcaption></figure>'
            )
        else:
            out.append(
                f'<figure><a href="{src}">{img}</a>'
                f"<figcaption>{html.escape(f.caption)}</figcaption></figure>"
            )
    out.append("</div>")
    return "".join(out)


def section_html(
    idx: int, sec: Section, figdir: Path | None = None, interactive: bool = False
) -> str:
    """One section: title, summary, tally, figures (drawn by plotly where ``interactive``
    and the figure has a twin), comparisons, tables, notes."""
    out = [f'<section id="s{idx}"><h2>{html.escape(sec.title)}</h2>']
    if sec.summary:
        out.append(f"<p>{html.escape(sec.summary)}</p>")
    if sec.comparisons:
        out.append(f"<p><b>{html.escape(tally_text(sec))}</b></p>")
    out.append(_figures(idx, sec, figdir, interactive))
    if sec.comparisons:
        out.append(comparisons_html(idx, sec.comparisons))
    out += [_free_table(idx, k, t) for k, t in enumerate(sec.tables)]
    out += [f'<p class="note">{html.escape(n)}</p>' for n in sec.notes]
    out.append("</section>")
    return "\n".join(out)


def scoreboard(sections: list[Section]) -> str:
    """Per section with comparisons: counts within / outside tolerance / not comparable,
    each linking to the rows it counts ("" when no section compares with a reference)."""
    if not any(s.comparisons for s in sections):
        return ""
    rows = []
    tot = [0, 0, 0]
    for i, s in enumerate(sections):
        if not s.comparisons:
            continue
        t = tally(s)
        tot = [a + b for a, b in zip(tot, t)]
        cells = "".join(
            f'<td><a href="#s{i}-{key}">{x}</a></td>' if x else f"<td>{x}</td>"
            for x, (key, _, _) in zip((t[1], t[0], t[2]), GROUPS)
        )
        rows.append(f'<tr><td><a href="#s{i}">{html.escape(s.title)}</a></td>{cells}</tr>')
    rows.append(
        "<tr><td><b>all</b></td>"
        + "".join(f"<td><b>{x}</b></td>" for x in (tot[1], tot[0], tot[2]))
        + "</tr>"
    )
    return (
        '<div class="scroll"><table class="score"><tr><th>section</th>'
        "<th>outside tolerance</th><th>within tolerance</th><th>not comparable</th></tr>"
        + "".join(rows)
        + '</table></div><p class="note">Outside tolerance: the published '
        "value is not reproduced, and the row's note says what was checked and why. Not "
        "comparable: no published value, or one that belongs to a model the reference does "
        "not give in full (e.g. printed gains that do not place the stated poles).</p>"
    )


def render_html(
    sections: list[Section],
    elapsed: float,
    figdir: Path | None = None,
    intro: str = "",
    interactive: bool = False,
) -> str:
    """The whole page; ``interactive``: figures with a plotly twin are drawn by plotly.js
    (:data:`~magsus.report.interactive.PLOTLY_FILE` beside the page, no CDN)."""
    nav = "".join(
        f'<li><a href="#s{i}">{html.escape(s.title)}</a></li>' for i, s in enumerate(sections)
    )
    body = "\n".join(section_html(i, s, figdir, interactive) for i, s in enumerate(sections))
    intro = intro or (
        "Every number is computed on this machine; published values are from "
        "the references (NASA TP-3229; Meeker 1996; Hebbale &amp; Taylor)."
    )
    scripts = f"<script>{SCRIPT}</script>"
    if interactive:
        scripts += f'<script src="{PLOTLY_FILE}"></script><script>{INIT_SCRIPT}</script>'
    return (
        "<!doctype html><html lang='en'><head><meta charset='utf-8'>"
        "<meta name='viewport' content='width=device-width, initial-scale=1'>"
        f"<title>magsus report</title><style>{CSS}</style>"
        f"{scripts}</head><body><h1>magsus report</h1>"
        f"<p>magsus {__version__}; {len(sections)} sections; built in {elapsed:.1f} s. "
        f"{intro}</p>{scoreboard(sections)}<nav><ul>{nav}</ul></nav>{body}</body></html>"
    )
