"""Interactive twins of the report's figures: plotly figures (zoom, pan, hover values) drawn by
plotly.js in the same page, working offline.

A figure function that has an interactive twin puts a plotly figure specification on its
:class:`~magsus.report.model.Figure` (``interactive``: ``{"data": [...], "layout": {...}}``,
plain JSON values, built with the helpers below); ``magsus report --interactive`` writes
plotly.js once into the report folder (:data:`PLOTLY_FILE`, taken from the installed plotly
package, never from a CDN) and the page draws every specification with it
(:func:`plot_html`, :data:`INIT_SCRIPT`). Without ``--interactive`` the specifications are
not used and the page loads no script but its own.

The specifications are plain dictionaries (no plotly import while the figures are made); the
tests validate them against plotly's schema (``plotly.graph_objects.Figure(spec)``).
"""

from __future__ import annotations

import html
import json
import math
from pathlib import Path
from typing import Any

from magsus.results import plain

PLOTLY_FILE = "plotly.min.js"
"""plotly.js in the report folder (written only for an interactive report)."""

HEIGHT_PX = 420
"""Height of an interactive plot, px (its width follows the page)."""

INIT_SCRIPT = """
function magsusPlots(){if(typeof Plotly==='undefined')return;
document.querySelectorAll('div.iplot').forEach(function(div){
var spec=JSON.parse(document.getElementById(div.id+'-spec').textContent);
Plotly.newPlot(div,spec.data,spec.layout,{responsive:true,displaylogo:false,
modeBarButtonsToRemove:['toImage']});});}
window.addEventListener('load',magsusPlots);
"""
"""Draws every ``div.iplot`` of the page from the JSON specification beside it."""


def write_plotly(folder: Path) -> str:
    """Write plotly.js of the installed plotly package into ``folder``; its file name."""
    from plotly.offline import get_plotlyjs

    (Path(folder) / PLOTLY_FILE).write_text(get_plotlyjs(), encoding="utf-8")
    return PLOTLY_FILE


def _finite(obj: Any) -> Any:
    """JSON values with NaN and +-inf as null (plotly draws a gap)."""
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_finite(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def color(c: str) -> str:
    """A matplotlib colour ("C3", "k", "0.5") as the "#rrggbb" plotly takes."""
    from matplotlib.colors import to_hex

    return to_hex(c)


def spec(data: list[dict], layout: dict) -> dict:
    """A plotly figure specification of plain JSON values (numpy arrays become lists,
    non-finite numbers null)."""
    base = {
        "margin": {"l": 60, "r": 20, "t": 50, "b": 55},
        "height": HEIGHT_PX,
        "hovermode": "closest",
        "legend": {"orientation": "h", "y": -0.25},
    }
    return _finite(plain({"data": data, "layout": {**base, **layout}}))


def axis(title: str, **kw: Any) -> dict:
    """An axis with its title (name and unit)."""
    return {"title": {"text": title}, **kw}


def layout(title: str, x: str, y: str, **kw: Any) -> dict:
    """Layout with a title and the two axis titles (each with its unit)."""
    return {"title": {"text": title}, "xaxis": axis(x), "yaxis": axis(y), **kw}


def map_spec(trace: dict, title: str, x: str, y: str) -> dict:
    """A figure of one heatmap ``trace`` on equal-scaled axes (a map of a plane)."""
    return spec([trace], {**layout(title, x, y), "yaxis": {**axis(y), "scaleanchor": "x"}})


def line(x, y, name: str, unit: str = "", **kw: Any) -> dict:
    """A line trace whose hover text gives the value with its ``unit``."""
    tr = {"type": "scatter", "mode": "lines", "x": x, "y": y, "name": name}
    if unit:
        tr["hovertemplate"] = f"%{{x:.4g}}, %{{y:.4g}} {unit}<extra>{html.escape(name)}</extra>"
    tr.update(kw)
    return tr


def markers(x, y, name: str, **kw: Any) -> dict:
    """A marker trace."""
    return {"type": "scatter", "mode": "markers", "x": x, "y": y, "name": name, **kw}


def heatmap(x, y, z, title: str, unit: str, **kw: Any) -> dict:
    """A heat map ``z[j][i]`` over ``x[i]``, ``y[j]`` with a colour bar titled ``title``."""
    return {
        "type": "heatmap",
        "x": x,
        "y": y,
        "z": z,
        "colorbar": {"title": {"text": title}},
        "hovertemplate": f"%{{x:.4g}}, %{{y:.4g}}: %{{z:.4g}} {unit}<extra></extra>",
        **kw,
    }


def plot_html(div_id: str, figure_spec: dict) -> str:
    """The page's markup of one interactive plot: an empty ``div.iplot`` and its
    specification as a JSON script element (drawn by :data:`INIT_SCRIPT`)."""
    text = json.dumps(figure_spec, separators=(",", ":")).replace("</", "<\\/")
    return (
        f'<div class="iplot" id="{div_id}" style="min-height:{HEIGHT_PX}px"></div>'
        f'<script type="application/json" id="{div_id}-spec">{text}</script>'
    )
