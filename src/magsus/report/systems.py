"""Report sections for the user's own systems (``magsus report --system FILE``): one section
per system, with the figures an engineer of its kind looks at first.

:func:`system_section` dispatches on :func:`magsus.systems.kind_of` to one module per kind
(:mod:`.system_bearing`, :mod:`.system_array`, :mod:`.system_helmet`, :mod:`.system_rotor`),
each a short list of calls, one function per figure or table, over :func:`magsus.analyze`
and the system packages. The section's title names the system, its kind and its file; its
data (its entry in results.json) holds the analysis result's ``to_dict()`` and the numbers
behind every figure.

Figures are made for a page that may be 400 px wide: one axes per figure, :data:`WIDTH`
inches wide at the report's 110 dpi, fonts of :data:`FONT` points, SI units on every axis,
short titles (the details are in the captions). With ``interactive`` each main figure also
carries its plotly twin (:mod:`magsus.report.interactive`).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from magsus.errors import ConfigError, MagsusError
from magsus.report.model import Figure, Section, Table
from magsus.studies.parts import Part

WIDTH = 5.6
"""Figure width, inches: 616 px at the report's 110 dpi, below the page's wide-figure limit (no
scroll box); a phone shows it at about 0.6 of that, where 12-point labels stay 11 px tall."""

FIGURE_SIZE = (WIDTH, 4.3)
"""Default figure size, inches."""

FONT = {
    "font.size": 12,
    "axes.titlesize": 12,
    "axes.labelsize": 12,
    "xtick.labelsize": 11,
    "ytick.labelsize": 11,
    "legend.fontsize": 10,
    "legend.title_fontsize": 10,
    "figure.titlesize": 12,
}
"""Matplotlib font sizes (points) of the user-system figures."""

KIND_LABEL = {
    "radial-bearing": "radial bearing",
    "planar-array": "planar array",
    "stereotaxis-helmet": "stereotaxis helmet",
    "rotor": "rotor",
}


@dataclass(frozen=True)
class SystemOptions:
    """What the user-system sections compute beyond each kind's defaults.

    Attributes
    ----------
    interactive : bool
        Give the main figures plotly twins.
    point_m : (3,) tuple of float, optional
        Helmets: the seed position of the point maps, m (default: a point in general
        position inside the operating region, :func:`magsus.report.system_helmet.default_point`).
    direction : (3,) tuple of float, optional
        Helmets: the force direction at that point (normalized; default a generic one).
    speed_rpm : float
        Rotors: spin speed of the equilibria, the transient and the basin, rpm.
    sweep_rpm : (float, float)
        Rotors: speed range of the continuation, rpm.
    basin : int, optional
        Rotors: an N x N basin of attraction (N >= 2) when given (minutes for large N).
    max_failed : int
        Radial bearings: failed coils of the fault-tolerance cases (0: intact only).
    workers : int, optional
        Processes for the fault search and the basin (default: the CPUs available).
    """

    interactive: bool = False
    point_m: tuple[float, float, float] | None = None
    direction: tuple[float, float, float] | None = None
    speed_rpm: float = 0.0
    sweep_rpm: tuple[float, float] = (0.0, 50000.0)
    basin: int | None = None
    max_failed: int = 1
    workers: int | None = None

    def __post_init__(self) -> None:
        for name in ("point_m", "direction"):
            v = getattr(self, name)
            if v is not None:
                a = np.asarray(v, dtype=float).reshape(-1)
                if a.shape != (3,) or not np.all(np.isfinite(a)):
                    raise ConfigError(f"{name} must be three finite numbers", param=name)
                if name == "direction" and not np.linalg.norm(a) > 0:
                    raise ConfigError("direction must not be zero", param=name)
                object.__setattr__(self, name, tuple(float(x) for x in a))
        if not (np.isfinite(self.speed_rpm) and self.speed_rpm >= 0):
            raise ConfigError(
                f"speed_rpm must be a finite speed >= 0 rpm (got {self.speed_rpm})",
                param="speed_rpm",
            )
        lo, hi = (float(x) for x in self.sweep_rpm)
        if not (np.isfinite(lo) and np.isfinite(hi) and 0 <= lo < hi):
            raise ConfigError(
                f"sweep_rpm must be (LO, HI) with 0 <= LO < HI rpm (got {self.sweep_rpm})",
                param="sweep_rpm",
            )
        object.__setattr__(self, "sweep_rpm", (lo, hi))
        if self.basin is not None and self.basin < 2:
            raise ConfigError(f"basin must be at least 2 (got {self.basin})", param="basin")
        if self.max_failed < 0:
            raise ConfigError("max_failed must be at least 0", param="max_failed")


@dataclass(frozen=True)
class Context:
    """Where a section's figures go and how they are named: ``figdir/{stem}_{what}.png``."""

    figdir: Path
    stem: str
    options: SystemOptions

    def path(self, what: str) -> Path:
        return self.figdir / f"{self.stem}_{what}.png"


@contextmanager
def readable() -> Iterator[None]:
    """Matplotlib settings of the user-system figures (:data:`FONT`)."""
    import matplotlib

    with matplotlib.rc_context(FONT):
        yield


def figure(size: tuple[float, float] = FIGURE_SIZE, **kw):
    """A new figure and axes with a constrained layout (:func:`magsus.plotting.new_figure`)."""
    from magsus.plotting import new_figure

    return new_figure(size=size, **kw)


def saved(ctx: Context, fig, what: str, caption: str, twin: dict | None = None) -> Figure:
    """Save ``fig`` as ``{stem}_{what}.png``; the report's Figure (with its plotly twin when
    the report is interactive)."""
    from magsus.plotting import save

    name = save(fig, ctx.path(what))
    return Figure(name, caption, twin if ctx.options.interactive else None)


def slug(text: str) -> str:
    """File-name safe form of a system name."""
    s = re.sub(r"[^A-Za-z0-9]+", "-", text).strip("-").lower()
    return s[:40] or "system"


def attempt(part: Part, what: str, fn: Callable[[], Any]) -> Any:
    """``fn()``, or None with a note on ``part`` saying why ``what`` is not shown (a
    :class:`~magsus.errors.MagsusError` of the library: the system does not allow it)."""
    try:
        return fn()
    except MagsusError as exc:
        part.notes.append(f"{what}: not shown ({exc})")
        return None


def name_of(system: Any, source: str) -> str:
    """The system's name: the file's ``name`` key, else the file's stem."""
    config = getattr(system, "config", None)  # a RadialBearing keeps its file model there
    name = getattr(config, "name", None) or getattr(system, "name", "")
    if not name or name == Path(source).name:
        name = Path(source).stem
    return str(name)


def title_of(system: Any, kind: str, source: str) -> str:
    """The section title: the system's name, its kind and its file."""
    return f"{name_of(system, source)} ({KIND_LABEL[kind]}, {source})"


def system_section(
    system: Any, source: str, figdir: Path, options: SystemOptions | None = None, index: int = 0
) -> Section:
    """The report section of one user system.

    Parameters
    ----------
    system :
        A loaded system (:func:`magsus.load`).
    source : str
        Where it came from, as the user named it (file path or built-in name); shown in the
        title and in results.json.
    figdir : Path
        The report's figure folder.
    options : SystemOptions, optional
    index : int
        Position of the system in the report (keeps figure file names unique).
    """
    from magsus.systems import kind_of

    options = options or SystemOptions()
    kind = kind_of(system)
    name = name_of(system, source)
    ctx = Context(Path(figdir), f"system{index + 1}_{slug(name)}", options)
    if kind == "radial-bearing":
        from magsus.report.system_bearing import bearing_part as make
    elif kind == "planar-array":
        from magsus.report.system_array import array_part as make
    elif kind == "stereotaxis-helmet":
        from magsus.report.system_helmet import helmet_part as make
    else:
        from magsus.report.system_rotor import rotor_part as make
    with readable():
        part, summary = make(system, ctx)
    data = {"kind": kind, "name": name, "file": source, **part.data}
    resolved = Path(source)
    if resolved.suffix == ".toml" and resolved.is_file():
        data["path"] = str(resolved.resolve())
    return Section(
        title=title_of(system, kind, source),
        summary=summary,
        comparisons=tuple(part.comparisons),
        tables=tuple(part.tables),
        figures=tuple(part.figures),
        notes=tuple(part.notes),
        data=data,
    )


def table(title: str, header: tuple[str, ...], rows, note: str = "") -> Table:
    """A :class:`~magsus.report.model.Table` from any iterable of rows."""
    return Table(title, tuple(header), tuple(tuple(r) for r in rows), note)
