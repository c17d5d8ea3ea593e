"""The report: the user's systems and every built-in study as one HTML page, a results.json
and PNG figures.

``magsus.report(systems, out=...)`` (this module is callable: :func:`report`) writes the report
of the user's own systems, one section each (:mod:`magsus.report.systems`); ``magsus report``
is its command line. Studies are discovered in :mod:`magsus.studies`: every module there that
defines ``report_section(figdir, progress)`` contributes one :class:`Section`.
``REPORT_ORDER`` (an int, default 100) in the module orders the sections.
"""

from __future__ import annotations

import sys
import types
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from magsus.report.build import build_report, discover_studies
from magsus.report.model import Comparison, Figure, Section, Table, tally


def report(
    systems: Sequence[Any] | str | Path = (),
    out: str | Path = "magsus-report",
    *,
    builtin: bool | None = None,
    interactive: bool = False,
    **options: Any,
) -> Path:
    """Write the HTML report of ``systems`` (and of the built-in studies) into ``out``.

    Parameters
    ----------
    systems : sequence of str, Path or loaded systems, or one of them
        TOML files of any kind or built-in names (:func:`magsus.load`), or systems loaded
        already: one section each, with the figures an engineer of its kind looks at first.
    out : str or Path
        The report folder: ``index.html``, ``results.json``, ``figures/*.png`` (an earlier
        report there is replaced in one step, other files in it are kept).
    builtin : bool, optional
        Add the built-in studies (about five minutes); default: only when ``systems`` is
        empty.
    interactive : bool
        Also draw the main figures as plotly figures (zoom, hover values; plotly.js is
        written into ``out``, the page works offline).
    **options :
        Fields of :class:`~magsus.report.systems.SystemOptions`: ``point_m`` and
        ``direction`` (helmets, m), ``speed_rpm``, ``sweep_rpm``, ``basin`` (rotors),
        ``max_failed`` (bearings), ``workers``.

    Returns
    -------
    Path
        The report's ``index.html``.

    Examples
    --------
    >>> import magsus                                                  # doctest: +SKIP
    >>> magsus.report(["my-bearing.toml", "my-rotor.toml"], out="my-report")  # doctest: +SKIP
    """
    from magsus.report.output import check_destination
    from magsus.report.systems import SystemOptions

    if isinstance(systems, str | Path) or not isinstance(systems, Sequence):
        systems = [systems]
    opts = SystemOptions(**options)
    dest = check_destination(Path(out))
    build_report(
        dest,
        systems=list(systems),
        builtin=not systems if builtin is None else bool(builtin),
        interactive=interactive,
        options=opts,
    )
    return dest / "index.html"


class _CallableModule(types.ModuleType):
    """``magsus.report`` is this package and, called, :func:`report` (the front door)."""

    def __call__(self, *args: Any, **kwargs: Any) -> Path:
        return report(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule

__all__ = [
    "Comparison",
    "Figure",
    "Section",
    "Table",
    "build_report",
    "discover_studies",
    "report",
    "tally",
]
