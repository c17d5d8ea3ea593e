"""Presentation of the planar-array report section (review H4, findings on the per-coil
coefficient tables and the yaw-mode figure): units, "-" where no entry qualifies, round-off
shown as 0, and modes followed along the yaw sweep by continuity (NASA TP-3229, eqs 40,
55-58; modes named as on pp. 10-11)."""

import numpy as np
import pytest

from magsus.studies import lgmss
from magsus.studies.lgmss import coefficients
from magsus.systems import planar_array as su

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
