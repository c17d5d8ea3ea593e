"""The pieces of a report section, assembled part by part.

A study's ``report_section`` calls one function per figure, table or block of comparisons;
the larger studies group those calls in parts (one per system or chapter), each returning a
:class:`Part`, and join the parts in section order.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class Part:
    """Comparisons, tables, figures and notes (each in section order) and results.json
    entries of one part of a section."""

    comparisons: list = field(default_factory=list)
    tables: list = field(default_factory=list)
    figures: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    data: dict = field(default_factory=dict)

    def add(self, other: Part) -> Part:
        """Append ``other`` after this part (in place); returns this part."""
        self.comparisons += other.comparisons
        self.tables += other.tables
        self.figures += other.figures
        self.notes += other.notes
        self.data.update(other.data)
        return self

    @classmethod
    def join(cls, *parts: Part) -> Part:
        """The parts one after the other."""
        out = cls()
        for p in parts:
            out.add(p)
        return out
