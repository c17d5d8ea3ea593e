"""The direct-optimal current law on a radial bearing (magsus.systems.radial_bearing.direct;
Meeker 1996 ch. 7 and 9): the bias-linearization comparison, the capacity against the bias,
and the maximum load with hard flux limits against an independent SLSQP."""

import numpy as np
import pytest

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.hard_saturation import HardPath
from magsus.inverse.saturation import saturation_onset
from magsus.inverse.saturation_slsqp import max_load_slsqp
from magsus.systems.radial_bearing import direct as study_direct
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
    # along a pole the load is least: (1 + sqrt 2)/2 (docs/direct.md), above the 1.0 of 9.4
    assert mf["minimum"] > 1.0
    assert mf["minimum"] == pytest.approx((1 + np.sqrt(2)) / 2, rel=1e-6)


def test_limit_labels(setup):
    assert limit_label(setup, 0) == "+pole 1"
    assert limit_label(setup, setup.limits.shape[0]) == "-pole 1"


def test_setup_errors():
    with pytest.raises(ConfigError):
        bearing_setup("sym8", 0.25, 1.0, scheme="NSSN")
    with pytest.raises(ConfigError):
        bearing_setup("sym8", 0.25, -1.0)


def test_max_force_hard_refuses_a_failed_path(monkeypatch):
    """A 'failed' hard-limit path (cycling active sets) is not a maximum load: max_force_hard
    raises InfeasibleError with the path's message instead of reporting s_reached."""

    def failed(M, i_o, C, direction, s_out, *a, **kw):
        return HardPath(
            direction=np.asarray(direction, float),
            s=np.array([0.0]),
            currents=np.zeros((1, 8)),
            multipliers=np.zeros((1, 2)),
            active=((),),
            limit_multipliers=((),),
            residual=np.zeros(1),
            peak_flux=np.zeros(1),
            events=(),
            status="failed",
            message="more than 200 active-set changes at s = 0.5",
            s_reached=0.5,
        )

    setup = study_direct.bearing_setup("sym8", 0.25, 1.0)
    monkeypatch.setattr(study_direct, "trace_hard", failed)
    with pytest.raises(InfeasibleError, match="active-set changes"):
        study_direct.max_force_hard(setup, n_dir=4, refine=False)


def test_max_force_hard_small_bias():
    """With a bias of 0.001 (nearly no bias flux) the maximum load with hard limits is found
    on 8 directions between the poles: at least the full load 1.0 of section 9.4, and there
    sqrt(2) cos 22.5 deg = 1.306563, as with the bias 0.25 and as SLSQP finds (1e-6)."""
    setup = bearing_setup("sym8", 0.001, 1.0)
    mf = max_force_hard(setup, n_dir=8, refine=False)
    assert np.all(np.isfinite(mf["force"]))
    assert mf["minimum"] >= 1.0
    np.testing.assert_allclose(mf["force"], np.sqrt(2) * np.cos(np.pi / 8), rtol=1e-6)
    smax, _ = max_load_slsqp(setup.M, setup.limits, [1.0, 0.0], starts=6)
    assert smax == pytest.approx(np.sqrt(2) * np.cos(np.pi / 8), rel=1e-6)


def test_half_back_iron_hard_limits_reach_the_true_maximum():
    """Half-width back iron and journal, where the back-iron limits are reached first: every
    ray ends at the load capacity that SLSQP finds independently (the event search neither
    fails nor steps past the maximum load), directions related by the bearing's symmetry
    agree, and the CLI runs."""
    from magsus.cli import main

    st = bearing_setup("sym8", 0.25, 0.5)
    mf = max_force_hard(st, 16)
    f = np.asarray(mf["force"])
    np.testing.assert_allclose(f[0::2], f[0], rtol=1e-6)  # 0, 45, 90, ... deg
    np.testing.assert_allclose(f[1::2], f[1], rtol=1e-6)  # 22.5, 67.5, ... deg
    for k in (0, 1):
        a = np.radians(mf["angles_deg"][k])
        smax, _ = max_load_slsqp(st.M, st.limits, [np.cos(a), np.sin(a)], starts=12)
        assert f[k] == pytest.approx(smax, rel=1e-6)
    assert (
        main(
            [
                "bearing",
                "--system",
                "sym8",
                "--direct-optimal",
                "--back-iron",
                "0.5",
                "--directions",
                "8",
                "--json",
            ]
        )
        == 0
    )
