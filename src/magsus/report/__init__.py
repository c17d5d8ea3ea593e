"""The report: every built-in study as one HTML page, a results.json and PNG figures.

Studies are discovered in :mod:`magsus.studies`: every module there that defines
``report_section(figdir, progress)`` contributes one :class:`Section`. ``REPORT_ORDER``
(an int, default 100) in the module orders the sections.
"""

from magsus.report.build import build_report, discover_studies
from magsus.report.model import Comparison, Figure, Section, Table, tally

__all__ = ["Comparison", "Figure", "Section", "Table", "build_report", "discover_studies", "tally"]
