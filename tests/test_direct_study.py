"""Study-level pieces of the direct-optimal section (src/magsus/studies/direct/)."""

import numpy as np
import pytest

from magsus.errors import ConfigError
from magsus.inverse.saturation import saturation_onset
from magsus.inverse.saturation_slsqp import max_load_slsqp
from magsus.systems.radial_bearing.direct import (
    bearing_setup,
    bias_law_currents,
    limit_label,
    load_capacity_vs_bias,
    max_force_hard,
)


@pytest.fixture(scope="module")
def setup():
    return bearing_setup("sym8", 0.25, 1.0)


def test_bias_law_realizes_forces(setup):
    """NSNS bias linearization currents produce the commanded forces (eq. 6.12)."""
    F = np.random.default_rng(0).uniform(-1, 1, (30, 2))
    I = bias_law_currents(setup, F)
    assert np.abs(np.einsum("pa,jab,pb->pj", I, setup.M, I) - F).max() < 1e-12


def test_capacity_vs_bias_scaling_law(setup):
    """Fig 9.8 via the similarity of section 7.2.1 equals direct onsets at other biases."""
    cs = np.array([0.15, 0.25, 0.4])
    f = load_capacity_vs_bias(setup, cs, n_dir=24)
    for c, v in zip(cs, f):
        s2 = bearing_setup("sym8", float(c), 1.0)
        on = saturation_onset(s2.M, s2.bias, s2.stator.Vs, n_dir=24, refine=False)
        assert abs(v - np.nanmin(on.force)) < 2e-3


def test_max_force_hard_matches_slsqp(setup):
    """End of the hard-limit path = maximum load with |b| <= 1 (independent SLSQP)."""
    mf = max_force_hard(setup, n_dir=16)
    for j in (0, 1):  # 0 deg and 22.5 deg
        th = np.deg2rad(mf["angles_deg"][j])
        smax, x = max_load_slsqp(setup.M, setup.limits, [np.cos(th), np.sin(th)], starts=6)
        assert abs(smax - mf["force"][j]) < 1e-4
    assert mf["minimum"] > 1.0


def test_limit_labels(setup):
    assert limit_label(setup, 0) == "+pole 1"
    assert limit_label(setup, setup.limits.shape[0]) == "-pole 1"


def test_setup_errors():
    with pytest.raises(ConfigError):
        bearing_setup("sym8", 0.25, 1.0, scheme="NSSN")
    with pytest.raises(ConfigError):
        bearing_setup("sym8", 0.25, -1.0)
