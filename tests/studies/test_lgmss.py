"""The planar-array report section (magsus report; NASA TP-3229): numbers beside the published
values, figures written, the study's view of the published values equal to the single
transcription in magsus.reference.tp3229, and the presentation of its tables and figures:
units, "-" where no entry qualifies, round-off shown as 0, and modes followed along the yaw
sweep by continuity (eqs 40, 55-58; modes named as on pp. 10-11)."""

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
from magsus.studies.lgmss import coefficients
from magsus.systems import planar_array as su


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
    assert sec.title == lgmss.REPORT_TITLE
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


# ------------------------------------------------------------------ presentation
PSI = np.radians(np.arange(0.0, 360.0, 5.0))


@pytest.mark.parametrize("n", [5, 8])
def test_coefficient_rows_units_empty_classes_and_roundoff(n):
    pub = lgmss.run_configuration(n, "published")
    geo = lgmss.run_configuration(n, "geometry")
    rows, ratios, ok = coefficients.coefficient_comparison(pub.coefficients, geo.coefficients)
    assert ok
    assert len(rows[0]) == len(coefficients.COEFFICIENT_HEADER)
    units = {r[0]: r[1] for r in rows}
    assert units["Bx"] == "T" and units["Bxz"] == "T/m" and units["Bxzz"] == "T/m^2"
    for r in rows:
        name, p = r[0], pub.coefficients[r[0]]
        big = np.abs(p) >= coefficients.COEF_BIG
        # a class with no entry gives None ("-"), never a fake 0
        assert (r[5] is None) == (not big.any()), name
        assert (r[6] is None) == big.all(), name
        # no round-off noise such as 2.5e-18 for structural zeros
        for v in (r[2], r[3], r[6]):
            assert v is None or v == 0.0 or abs(v) >= coefficients.ROUNDOFF, (name, v)
    # the ratio list holds only entries with |v| >= 0.005 (8-coil Bzz 0.886 is excluded)
    from magsus.systems.planar_array.schema import FIELD_NAMES

    nbig = sum(
        int(np.sum(np.abs(pub.coefficients[k]) >= coefficients.COEF_BIG)) for k in FIELD_NAMES
    )
    assert len(ratios) == nbig
    assert min(ratios) > 0.99 and max(ratios) < 1.05


def test_8coil_bzz_has_no_relative_class():
    pub = lgmss.run_configuration(8, "published")
    geo = lgmss.run_configuration(8, "geometry")
    rows, _, _ = coefficients.coefficient_comparison(pub.coefficients, geo.coefficients)
    bzz = next(r for r in rows if r[0] == "Bzz")
    assert bzz[5] is None  # all |Bzz| = 0.001 < 0.005
    assert bzz[4] == pytest.approx(0.886, abs=1e-3)  # excluded from the ratio range


@pytest.mark.parametrize("n,fields", [(5, "published"), (7, "published"), (7, "geometry")])
def test_tracked_modes_are_the_yaw_sweep_eigenvalues(n, fields):
    res = lgmss.run_configuration(n, fields)
    ys = su.yaw_sweep(res.coefficients, res.core, PSI)
    tm = su.track_yaw_modes(res.coefficients, res.core, PSI)
    assert tm.eigenvalues.shape == (PSI.size, 5)
    # same spectrum as yaw_sweep at every yaw ('+' members of the five pairs)
    for m in range(PSI.size):
        ref = np.sort_complex(np.round(ys.eigenvalues[m], 8))
        both = np.concatenate([tm.eigenvalues[m], -tm.eigenvalues[m]])
        assert np.allclose(np.sort_complex(np.round(both, 8)), ref, atol=1e-6)
    # at yaw 0 the names and magnitudes are those of the zero-yaw modes (Tables 4-10)
    plus = {m.label: abs(m.eigenvalue) for m in su.plus_modes(res.modes)}
    for j, lab in enumerate(tm.labels):
        assert abs(tm.eigenvalues[0, j]) == pytest.approx(plus[lab], rel=1e-9)
    assert len(set(tm.labels)) == 5
    # a followed mode keeps its own label and kind (real / imaginary) all the way round
    assert not any(tm.label_changes)
    kinds = np.abs(tm.eigenvalues.imag) > np.abs(tm.eigenvalues.real)
    assert np.all(kinds == kinds[0])


def test_tracking_is_not_by_rank():
    # 7 coils: rocking (2.139i) and translational divergence (2.116) are 1 % apart in
    # magnitude; each tracked column stays purely imaginary or purely real
    res = lgmss.run_configuration(7, "published")
    tm = su.track_yaw_modes(res.coefficients, res.core, PSI)
    j_rock = tm.labels.index("rocking")
    j_div = tm.labels.index("translational divergence (y)")
    assert np.all(np.abs(tm.eigenvalues[:, j_rock].real) < 1e-9)
    assert np.all(np.abs(tm.eigenvalues[:, j_div].imag) < 1e-9)
    assert np.all(tm.spread() < 0.02)  # "do not change significantly" with yaw
