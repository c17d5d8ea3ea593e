"""Plain data a study hands to the report."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from magsus.results import Serializable


@dataclass(frozen=True)
class Comparison(Serializable):
    """One computed number beside its published value.

    Parameters
    ----------
    quantity : str
        What it is, with the seed reference (e.g. "eq 59, coil 1 current I/Imax").
    ours : float or str
        The computed value.
    published : float or str or None
        The value printed in the seed (None where the seed gives none).
    tolerance : str
        The acceptance tolerance in words ("0.0002 abs", "0.1 %").
    ok : bool or None
        Whether ``ours`` is within the tolerance of ``published`` (None: not applicable).
    unit : str
        SI unit of both values.
    note : str
        Anything a reader should know (repairs of the printed value, why it differs).
    """

    quantity: str
    ours: float | str
    published: float | str | None = None
    tolerance: str = ""
    ok: bool | None = None
    unit: str = ""
    note: str = ""


@dataclass(frozen=True)
class Table(Serializable):
    """A free-form table (header row plus rows of cells)."""

    title: str
    header: tuple[str, ...]
    rows: tuple[tuple[Any, ...], ...]
    note: str = ""


@dataclass(frozen=True)
class Figure(Serializable):
    """A PNG written by the study into the report's figure folder.

    ``interactive``: optionally the same figure as a plotly specification (plain JSON,
    :mod:`magsus.report.interactive`), drawn in the page of ``magsus report --interactive``;
    not written to results.json.
    """

    filename: str
    caption: str
    interactive: dict[str, Any] | None = field(default=None, compare=False, repr=False)

    _json_exclude = ("interactive",)


@dataclass(frozen=True)
class Section(Serializable):
    """One study's part of the report (``to_dict`` is its entry in ``results.json``)."""

    title: str
    summary: str = ""
    comparisons: tuple[Comparison, ...] = ()
    tables: tuple[Table, ...] = ()
    figures: tuple[Figure, ...] = ()
    notes: tuple[str, ...] = ()
    data: dict[str, Any] = field(default_factory=dict)


def tally(sec_or_comparisons) -> tuple[int, int, int]:
    """(within tolerance, outside tolerance, not comparable) over a section's comparisons
    (a :class:`Section` or any iterable of :class:`Comparison`).  "Not comparable": no
    published value, or one that belongs to a model the seed does not give in full (the
    comparison's note says why).  numpy booleans count like Python ones."""
    comps = getattr(sec_or_comparisons, "comparisons", sec_or_comparisons)
    oks = [None if c.ok is None else bool(c.ok) for c in comps]
    return (oks.count(True), oks.count(False), oks.count(None))
