"""The planar-array report section (magsus report): numbers beside the published values,
figures written, and the study's view of the published values equal to the single
transcription in magsus.reference.tp3229."""

import numpy as np
import pytest

from magsus.reference.tp3229 import (
    BX_NULL_CURRENTS,
    BX_NULL_SOURCE,
    EIGENVECTOR_UNREADABLE,
    EQUILIBRIUM_CURRENTS,
    EQUILIBRIUM_CURRENTS_SOURCE,
    MODES,
    UNCONTROLLED,
    UNCONTROLLED_SOURCE,
)
from magsus.studies import lgmss


def test_published_view_matches_reference():
    """lgmss.PUBLISHED (what the report compares against) is the reference rearranged: every
    configuration and table, the same numbers and sources, the garbled eigenvector entries
    marked None (not compared)."""
    assert set(lgmss.PUBLISHED["currents"]) == set(EQUILIBRIUM_CURRENTS)
    for n, (src, cur) in lgmss.PUBLISHED["currents"].items():
        assert cur == EQUILIBRIUM_CURRENTS[n] and src == EQUILIBRIUM_CURRENTS_SOURCE[n]
    assert set(lgmss.PUBLISHED["bx_null"]) == set(BX_NULL_CURRENTS)
    for n, (src, cur) in lgmss.PUBLISHED["bx_null"].items():
        assert cur == BX_NULL_CURRENTS[n] and src == BX_NULL_SOURCE[n]
    assert set(lgmss.PUBLISHED["uncontrolled"]) == set(UNCONTROLLED)
    for n, (src, vals) in lgmss.PUBLISHED["uncontrolled"].items():
        assert src == UNCONTROLLED_SOURCE[n]
        for k, v in vals.items():
            assert UNCONTROLLED[n][k] == v
    assert set(lgmss.PUBLISHED["modes"]) == set(MODES) == set(lgmss.PUBLISHED["eigenvectors"])
    for table, (_, _, modes) in lgmss.PUBLISHED["modes"].items():
        ref = MODES[table]
        assert len(modes) == len(ref)
        for (label, mag, kind), (lam, rlabel, _) in zip(modes, ref):
            assert label == rlabel and mag == pytest.approx(abs(lam), abs=1e-12)
            assert (kind == "imag") == (abs(lam.imag) > 0)
    for table, vecs in lgmss.PUBLISHED["eigenvectors"].items():
        for k, (printed, (_, _, ref)) in enumerate(zip(vecs, MODES[table])):
            assert {s: v for s, v in printed.items() if v is not None} == ref
            assert {s for s, v in printed.items() if v is None} == EIGENVECTOR_UNREADABLE.get(
                (table, k), set()
            )


@pytest.fixture(scope="module")
def section(tmp_path_factory):
    figdir = tmp_path_factory.mktemp("figs")
    return lgmss.report_section(figdir, None), figdir


def test_section_comparisons_all_within_tolerance(section):
    sec, _ = section
    assert sec.title == lgmss.REPORT_TITLE and lgmss.REPORT_ORDER == 10
    bad = [c for c in sec.comparisons if c.ok is not True]
    assert not bad, bad
    # every published current, eigenvalue and B_x-null result appears
    qs = " ".join(c.quantity for c in sec.comparisons)
    for ref in (
        "eq 59",
        "eq 60",
        "eq 62",
        "eq 64",
        "eq 61",
        "eq 63",
        "eq 65",
        "Table 1",
        "Table 3",
        "Table 4",
        "Table 6",
        "Table 8",
        "Table 10",
        "Table 2",
        "Table 9",
    ):
        assert ref in qs
    assert len(sec.comparisons) > 100


def test_section_figures_and_tables(section):
    sec, figdir = section
    assert len(sec.figures) == 9  # modes + yaw for 4 configurations, modes vs yaw
    for f in sec.figures:
        assert (figdir / f.filename).stat().st_size > 5000
    titles = " ".join(t.title for t in sec.tables)
    assert "geometry (field engine) vs OPERA" in titles and "B_x-null" in titles
    assert "above OPERA" in sec.summary
    ratio = sec.data["coefficient_ratio_mean"]
    assert 1.0 < ratio < 1.03  # ours ~1-2 % above OPERA's
    assert np.isfinite(ratio)
