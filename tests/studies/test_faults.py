"""The fault-tolerance report section (Meeker 1996, ch. 8.4-8.6, App. A.1, App. B.2)."""

import json


def test_report_section(sym8_fault_catalogue, tmp_path):
    """The report section: every checked comparison holds, figures are written, JSON works."""
    from magsus.report.html import render_html
    from magsus.results import to_json
    from magsus.studies import faults as study

    sec = study.build_section(tmp_path, catalogue=sym8_fault_catalogue)
    assert sec.title == study.REPORT_TITLE
    assert all(c.ok is not False for c in sec.comparisons), [
        c.quantity for c in sec.comparisons if c.ok is False
    ]
    assert sum(c.ok is True for c in sec.comparisons) >= 15
    for f in sec.figures:
        assert (tmp_path / f.filename).stat().st_size > 10_000
    assert "Fault tolerance" in render_html([sec], 1.0)
    json.loads(to_json(sec.to_dict()))
