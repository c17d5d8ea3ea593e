"""The report finds its sections by itself (magsus.report.build.discover_studies) and opens
with the studies of the reference documents, in their order: NASA TP-3229 (the planar array),
Meeker (1996) by chapter (quadratic actuators ch. 3-6, fault tolerance ch. 8, power-optimal
laws ch. 7 and 9, stereotaxis ch. 10), then Hebbale & Taylor (the rotor). Sections that go
beyond the references come after them."""

import pytest

from magsus.report.build import discover_studies

ORDER = [
    ("lgmss", "NASA TP-3229"),
    ("actuators", "Meeker 1996"),
    ("faults", "Meeker 1996, ch 8"),
    ("direct", "Meeker 1996, ch 7, 9"),
    ("mss", "Meeker 1996, ch 10"),
    ("rotor", "Hebbale & Taylor"),
]
"""Each study module and the reference its section title must name."""


def test_report_discovers_the_six_studies_in_the_order_of_the_references():
    names = [m.__name__ for m in discover_studies()]
    assert names[: len(ORDER)] == [f"magsus.studies.{name}" for name, _ in ORDER], names


@pytest.mark.parametrize("name, reference", ORDER)
def test_each_section_title_names_its_reference(name, reference):
    """The title the report gives a section (REPORT_TITLE, which each study's tests check
    against the section it builds) cites the document the section reproduces."""
    (mod,) = [m for m in discover_studies() if m.__name__ == f"magsus.studies.{name}"]
    assert mod.REPORT_TITLE.endswith(f"({reference})"), mod.REPORT_TITLE
