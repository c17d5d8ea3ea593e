"""Numbers of the direct-optimal report section that depend on the direction sampling: the
power / peak-flux table must sample the pole directions (22.5 + 45 k deg of the App A 8-pole
bearing), where the worst peak flux lies; a grid that misses them understates it.

Meeker (1996) section 9.2: with full back iron the NSNS bias linearization (zeta = 1/2,
eq. 9.5) has load capacity exactly 1 (eqs. 8.17-8.23), so its worst peak |b| at |f| = 1 is
b_sat = 1; the direct law's worst peak flux at |f| = 1 is the b_max of the eq. 8.21 rule
that reproduces the printed 0.713 (b_max = 1.18402, (1 / b_max)^2 = 0.7133).
"""

import numpy as np
import pytest

from magsus.inverse.direct_problem import ray_directions
from magsus.studies.direct import POWER_FLUX_DIRECTIONS
from magsus.systems.radial_bearing import direct as study


@pytest.fixture(scope="module")
def setup():
    return study.bearing_setup("sym8", 0.25, 1.0)


@pytest.fixture(scope="module")
def table_rows(setup):
    # the report's force grid and direction set; the hard / B-H laws are not needed here
    pf = study.power_and_flux(setup, np.linspace(0, 1, 21), POWER_FLUX_DIRECTIONS)
    return study.power_flux_rows(pf)


def test_direction_set_contains_pole_and_mid_pole_directions(setup):
    ang = np.degrees(np.arctan2(*ray_directions(POWER_FLUX_DIRECTIONS).T[::-1])) % 360
    poles = np.degrees(setup.angles) % 360
    for a in np.concatenate([poles, (poles + 22.5) % 360]):
        assert np.min(np.abs((ang - a + 180) % 360 - 180)) < 1e-9, a


def test_bias_linearization_peak_flux_at_unit_force_is_one(table_rows):
    # sec 9.2 / eq. 8.21: f_max = 1 exactly, so the worst peak |b| at |f| = 1 is b_sat = 1
    f, b_bias = table_rows[-1][0], table_rows[-1][7]
    assert f == 1.0
    assert abs(b_bias - 1.0) < 1e-9  # exact but for rounding


def test_direct_law_peak_flux_equals_the_notes_b_max(setup, table_rows):
    # the note's b_max comes from 720 directions; the table's 48 directions include its
    # worst direction (a pole), so both are the same number (not 1.182 of a 10-deg grid)
    b_note = study.peak_flux_at_unit_force(setup, 720)
    assert table_rows[-1][5] == pytest.approx(b_note, abs=1e-9)
    assert b_note == pytest.approx(1.18402, abs=5e-6)  # value quoted in docs/direct.md
    assert (1.0 / b_note) ** 2 == pytest.approx(0.713, abs=5e-4)  # sec 9.2 printed value


def test_rows_mark_laws_not_computed(table_rows):
    # power_and_flux without hard / smooth: those columns are None ("-" in the report)
    for row in table_rows:
        assert len(row) == len(study.POWER_FLUX_COLUMNS)
        assert row[2] is None and row[3] is None and row[6] is None
        assert all(np.isfinite(v) for k, v in enumerate(row) if k not in (2, 3, 6))


def test_power_at_zero_force_ratio(table_rows):
    # sec 9.2: at f = 0 the direct law (bias 0.25) needs 1/4 of the bias-linearization
    # power (zeta = 1/2)
    f0, p_direct, p_bias = table_rows[0][0], table_rows[0][1], table_rows[0][4]
    assert f0 == 0.0 and p_direct / p_bias == pytest.approx(0.25, abs=1e-12)


def test_directions_with_poles(setup):
    # sym8: poles at 22.5 + 45 k deg, mid-poles at 45 k deg -> multiples of 16
    assert [study.directions_with_poles(setup, n) for n in (16, 36, 72, 144)] == [16, 48, 80, 144]


def test_cli_analysis_samples_the_poles(setup):
    # `magsus bearing --direct-optimal` (default 72 directions): the worst peak flux at
    # |f| = 1 is b_max (not the 1.182 of a grid that misses the poles), bias law exactly 1
    res = study.direct_analysis(
        "sym8", 0.25, "none", n_dir=72, s_max=1.0, n_samples=3, table_check=5
    )
    b = res.peak_flux
    assert b["n_directions"] == 80
    assert b["direct"]["max"][-1] == pytest.approx(study.peak_flux_at_unit_force(setup), abs=1e-9)
    assert abs(b["bias_linearization"]["max"][-1] - 1.0) < 1e-9
