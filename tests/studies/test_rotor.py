"""The rotor-dynamics report section (Hebbale & Taylor: single, two- and four-magnet
bearings)."""


def test_report_section(tmp_path):
    """The report section runs, compares with the published values and writes its
    figures."""
    from magsus.studies import rotor

    sec = rotor.report_section(tmp_path, lambda m: None)
    assert sec.title == rotor.REPORT_TITLE
    for f in sec.figures:
        assert (tmp_path / f.filename).stat().st_size > 1000
    judged = [c for c in sec.comparisons if c.ok is not None]
    assert len(judged) >= 12
    bad = [c.quantity for c in judged if not c.ok]
    assert not bad, bad
