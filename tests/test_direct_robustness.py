"""Robustness of the direct-optimal current law (Meeker 1996, ch 7 and 9) against units,
scale and degenerate events: regression tests for bugs found by property testing.

* eq. 7.2 is unchanged by the scale of the weight Q, the force unit (M -> m M, f -> m f) and
  obeys the similarity i[c i_o, c^2 f] = c i[i_o, f] (eq. 7.17); the continuation of
  eq. 7.6 must give the same currents (1e-9 relative) for scales 1e-6..1e6, and the
  multipliers of eq. 7.5 must scale as lambda -> q lambda, lambda / m, lambda;
* the bias conditions of eq. 7.2 / Thm 5.2 are checked for every call, relative to the scale;
* two flux limits reaching b_sat at the same |f| (symmetry, section 9.4) are added together;
* a ray whose continuation stopped is reported, not dropped from the worst case (sec 9.2).
"""

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from magsus.actuators.circuit import symmetric_radial_bearing
from magsus.actuators.stator import stator_flux_map
from magsus.errors import InfeasibleError
from magsus.inverse.direct import solve_direct, trace_rays
from magsus.inverse.direct_problem import kkt_residual
from magsus.inverse.hard_saturation import HardPath, trace_hard
from magsus.inverse.saturation import saturation_onset
from magsus.inverse.saturation_slsqp import hard_slsqp
from magsus.systems.radial_bearing import direct as study

ACT = symmetric_radial_bearing(8)
M8 = ACT.M()
IO8 = 0.5 * (-1.0) ** np.arange(8)
FULL = stator_flux_map(ACT.V(), 1.0, 1.0)

# the random 3-coil actuator of tests/test_direct.py whose optimal branch along +x ends at
# |f| = 0.5023 (KKT matrix of eq. 7.6 singular); the +y ray reaches |f| = 2
M3 = np.array(
    [
        [
            [1.744791, 2.33517, 0.911603],
            [2.33517, 0.35612, 1.427645],
            [0.911603, 1.427645, 0.64862],
        ],
        [
            [0.346228, -2.914404, 1.732742],
            [-2.914404, 0.351465, 2.128134],
            [1.732742, 2.128134, 1.967205],
        ],
    ]
)
IO3 = np.array([0.2539141910155627, 0.17648655235337135, -0.9509890012189064])

exponents = st.floats(-6.0, 6.0)


def _force(th, r):
    return r * np.array([np.cos(th), np.sin(th)])


# ------------------------------------------------------------------ bug 1: units and scale
@settings(max_examples=25, deadline=None)
@given(th=st.floats(0, 2 * np.pi), r=st.floats(0.02, 0.6), a=exponents)
@example(th=0.588, r=0.36, a=5.0)  # the reported Q = 1e5 I ("Newton ... fails")
def test_weight_scale_invariance(th, r, a):
    """Q -> q Q (q = 10^a, 1e-6..1e6): same currents (1e-9 relative), lambda -> q lambda."""
    f = _force(th, r)
    i_ref, l_ref = solve_direct(M8, IO8, f)
    q = 10.0**a
    i, lam = solve_direct(M8, IO8, f, Q=q * np.eye(8))
    assert np.abs(i - i_ref).max() < 1e-9 * np.abs(i_ref).max()
    assert np.abs(lam / q - l_ref).max() < 1e-9 * max(1.0, np.abs(l_ref).max())


@settings(max_examples=25, deadline=None)
@given(th=st.floats(0, 2 * np.pi), r=st.floats(0.02, 0.6), a=exponents)
@example(th=0.588, r=0.36, a=-5.0)  # the reported M -> 1e-5 M ("KKT ... singular")
def test_force_unit_invariance(th, r, a):
    """M -> m M, f -> m f (m = 10^a): same currents (1e-9 relative), lambda -> lambda / m."""
    f = _force(th, r)
    i_ref, l_ref = solve_direct(M8, IO8, f)
    m = 10.0**a
    i, lam = solve_direct(m * M8, IO8, m * f)
    assert np.abs(i - i_ref).max() < 1e-9 * np.abs(i_ref).max()
    assert np.abs(lam * m - l_ref).max() < 1e-9 * max(1.0, np.abs(l_ref).max())


@settings(max_examples=25, deadline=None)
@given(th=st.floats(0, 2 * np.pi), r=st.floats(0.02, 0.6), a=exponents)
@example(th=0.588, r=0.36, a=-4.5229)  # the reported i_o -> 3e-5 i_o
def test_bias_similarity_eq_7_17(th, r, a):
    """i_o -> c i_o, f -> c^2 f (c = 10^a): i -> c i (eq. 7.17, 1e-9 relative), lambda
    unchanged (eq. 7.5 is homogeneous)."""
    f = _force(th, r)
    i_ref, l_ref = solve_direct(M8, IO8, f)
    c = 10.0**a
    i, lam = solve_direct(M8, c * IO8, c * c * f)
    assert np.abs(i / c - i_ref).max() < 1e-9 * np.abs(i_ref).max()
    assert np.abs(lam - l_ref).max() < 1e-9 * max(1.0, np.abs(l_ref).max())


@settings(max_examples=10, deadline=None)
@given(a=exponents, b=exponents, c=exponents)
def test_combined_scales_reach_the_same_path(a, b, c):
    """All three scales at once on a 6-ray path: every ray reaches |f| = 1 (times the force
    unit), the currents agree with the unscaled path to 1e-9 relative, and the reported
    residual of eq. 7.5 is small in the caller's units (1e-9 relative to the force)."""
    D = np.array(
        [[np.cos(t), np.sin(t)] for t in np.linspace(0, 2 * np.pi, 6, endpoint=False) + 0.1]
    )
    s = np.linspace(0, 1, 6)
    ref = trace_rays(M8, IO8, D, s)
    qs, ms, cs = 10.0**a, 10.0**b, 10.0**c
    p = trace_rays(ms * M8, cs * IO8, D, ms * cs**2 * s, Q=qs * np.eye(8))
    assert p.ok and ref.ok
    assert np.abs(p.currents / cs - ref.currents).max() < 1e-9 * np.abs(ref.currents).max()
    f = p.forces
    R = kkt_residual(ms * M8, cs * IO8, qs * np.eye(8), p.currents, p.multipliers, f)
    force_res = np.abs(R[..., 8:]).max()
    assert force_res < 1e-9 * ms * cs**2
    assert np.all(p.currents[:, 0] == cs * IO8)  # exactly the bias at f = 0


def test_reported_xfail_cases():
    """The three failing calls of the bug report now give the unscaled answer (1e-9)."""
    f = np.array([0.3, 0.2])
    i_ref, _ = solve_direct(M8, IO8, f)
    i1, _ = solve_direct(M8, IO8, f, Q=1e5 * np.eye(8))
    i2, _ = solve_direct(1e-5 * M8, IO8, 1e-5 * f)
    i3, _ = solve_direct(M8, 3e-5 * IO8, 9e-10 * f)
    assert np.abs(i1 - i_ref).max() < 1e-9
    assert np.abs(i2 - i_ref).max() < 1e-9
    assert np.abs(i3 / 3e-5 - i_ref).max() < 1e-9


@pytest.mark.parametrize("scale", [1e-6, 1.0, 1e6])
def test_singular_branch_end_scales_with_the_force_unit(scale):
    """The end of the optimal branch of the 3-coil actuator (|f| = 0.502304, KKT matrix of
    eq. 7.6 singular) is found at the same place in any force unit and reported in it."""
    p = trace_rays(scale * M3, IO3, [[1.0, 0.0], [0.0, 1.0]], scale * np.linspace(0, 2, 21))
    assert p.status == ("singular", "ok")
    assert f"{0.502304 * scale:.6g}" in p.message[0]


# ------------------------------------------------------------------ bug 2: the bias check
@settings(max_examples=20, deadline=None)
@given(a=exponents, b=exponents)
def test_zero_force_checks_the_bias(a, b):
    """i_o' M_j i_o != 0 is rejected even when every force is zero, at any scale of M and
    i_o; a valid bias at the same scales is accepted and returned exactly for f = 0."""
    m, c = 10.0**a, 10.0**b
    bad = np.zeros(8)
    bad[0] = 0.3 * c
    with pytest.raises(InfeasibleError, match="force"):
        solve_direct(m * M8, bad, [0.0, 0.0])
    with pytest.raises(InfeasibleError, match="force"):
        solve_direct(m * M8, bad, np.zeros((3, 2)))
    i, lam = solve_direct(m * M8, c * IO8, np.zeros((2, 2)))
    assert np.all(i == c * IO8) and np.all(lam == 0)


def test_rank_check_is_relative():
    """H[i_o] of rank < k (Theorem 5.2) is rejected at any scale (i_o = 1: H[i_o] = 0)."""
    for sc in (1e-6, 1.0, 1e6):
        with pytest.raises(InfeasibleError, match="rank"):
            solve_direct(M8, sc * np.ones(8), [0.0, 0.0])


# ------------------------------------------------------------------ bug 3: double events
def _symmetric_directions():
    t = np.deg2rad(22.5 * np.arange(16))
    return np.stack([np.cos(t), np.sin(t)], axis=1)


@pytest.mark.parametrize("bias", [0.001, 0.01, 0.25])
def test_hard_path_passes_symmetric_double_events(bias):
    """Section 9.4 on the 8-pole bearing: along every pole and inter-pole direction the
    hard-limit path reaches |f| = 1 with |b| <= 1 + 1e-9, residual < 1e-9, mu >= -1e-12, and
    picks up each limit once (no add/drop cycling); between two poles, where two flux limits
    symmetric about the ray reach b_sat at the same |f|, they are added in the same event."""
    setup = study.bearing_setup("sym8", bias, 1.0)
    for d in _symmetric_directions():
        hp = trace_hard(setup.M, setup.bias, setup.limits, d, np.linspace(0, 1, 11))
        assert hp.ok, hp.message
        assert np.nanmax(setup.stator.peak(hp.currents)) <= 1 + 1e-9
        assert np.nanmax(hp.residual) < 1e-9
        assert all(m >= -1e-12 for mu in hp.limit_multipliers for m in mu)
        assert all(e[1] == "add" for e in hp.events)
        rows = [e[2] for e in hp.events]
        assert len(rows) == len(set(rows))  # each limit picked up once
        if np.isclose(np.degrees(np.arctan2(d[1], d[0])) % 45.0, 0.0, atol=1e-9) or np.isclose(
            np.degrees(np.arctan2(d[1], d[0])) % 45.0, 45.0, atol=1e-9
        ):
            locs = [e[0] for e in hp.events]  # between two poles: the limits
            assert len(locs) == 2 * len(set(locs))  # come in pairs at the same |f|


def test_double_event_end_point_matches_slsqp():
    """The reported case (bias 0.001, 0 deg): the path passes the double event at
    |f| = 0.92388 and its end point at |f| = 1 is the SLSQP optimum of eq. 9.21 (cost 1e-8,
    currents 1e-5); the two symmetric limits carry equal multipliers (1e-9)."""
    setup = study.bearing_setup("sym8", 0.001, 1.0)
    hp = trace_hard(setup.M, setup.bias, setup.limits, [1.0, 0.0], np.linspace(0, 1, 11))
    assert hp.ok, hp.message
    assert len(hp.events) == 2 and hp.events[0][0] == hp.events[1][0]
    assert abs(hp.events[0][0] - 0.92388) < 1e-5
    x, cost, nfeas = hard_slsqp(setup.M, setup.bias, setup.limits, [1.0, 0.0], starts=4)
    ours = np.sum((hp.currents[-1] - setup.bias) ** 2)
    assert nfeas >= 1
    assert abs(cost - ours) < 1e-8
    assert np.abs(x - hp.currents[-1]).max() < 1e-5
    mu = hp.limit_multipliers[-1]
    assert len(mu) == 2 and abs(mu[0] - mu[1]) < 1e-9 and min(mu) > 0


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

    setup = study.bearing_setup("sym8", 0.25, 1.0)
    monkeypatch.setattr(study, "trace_hard", failed)
    with pytest.raises(InfeasibleError, match="active-set changes"):
        study.max_force_hard(setup, n_dir=4, refine=False)


def test_max_force_hard_small_bias():
    """With bias 0.001 (the failing CLI case) the maximum load with hard limits is found on
    8 directions and is at least the full load 1.0 of section 9.4."""
    setup = study.bearing_setup("sym8", 0.001, 1.0)
    mf = study.max_force_hard(setup, n_dir=8, refine=False)
    assert np.all(np.isfinite(mf["force"]))
    assert mf["minimum"] >= 1.0


# ------------------------------------------------------------------ bug 4: stopped rays
def test_onset_reports_a_stopped_ray():
    """Section 9.2 onset: the +x ray of the 3-coil actuator stops at |f| = 0.5023 before any
    section (V_s = 1e-3 I) saturates; that is an InfeasibleError naming the direction (0 deg)
    and the continuation's reason, not 'no saturation'."""
    with pytest.raises(InfeasibleError, match=r"0 deg.*stopped.*0\.502") as ei:
        saturation_onset(M3, IO3, 1e-3 * np.eye(3), n_dir=8, refine=False)
    assert "no saturation" not in str(ei.value)


def test_onset_kept_when_ray_saturates_before_stopping():
    """With V_s = I every ray saturates before its branch ends (or reaches s_max): the onset
    is reported and each one is a point where max |V_s i| = 1 (1e-9)."""
    on = saturation_onset(M3, IO3, np.eye(3), n_dir=8, refine=False)
    j = int(np.nanargmin(on.force))
    i, _ = solve_direct(M3, IO3, on.force[j] * on.directions[j])
    assert abs(np.abs(i).max() - 1.0) < 1e-9


@settings(max_examples=5, deadline=None)
@given(a=st.floats(-4.0, 4.0), b=st.floats(-4.0, 4.0), e=st.floats(-4.0, 4.0))
@example(a=0.0, b=4.0, e=0.0)  # flux ~1e-8: an absolute stopping test failed here
def test_onset_scale_invariance(a, b, e):
    """Onset of saturation (sec 9.2) in other units: M -> m M scales the onset force by m;
    i_o -> c i_o with V_s -> V_s / c (the same flux) scales it by c^2 (eq. 7.17); a flux
    unit (V_s -> k V_s, b_sat -> k b_sat) changes nothing; 1e-9 relative.  (The search range
    s_max, ds is given in the same force unit.)"""
    m, c, kb = 10.0**a, 10.0**b, 10.0**e
    u = m * c * c  # force unit
    ref = saturation_onset(M8, IO8 / 2, FULL.Vs, n_dir=8, refine=False)
    sc = saturation_onset(
        m * M8,
        c * IO8 / 2,
        kb * FULL.Vs / c,
        n_dir=8,
        refine=False,
        b_sat=kb,
        s_max=2.0 * u,
        ds=0.02 * u,
    )
    assert np.allclose(sc.force, u * ref.force, rtol=1e-9, atol=0)


def test_half_back_iron_hard_limits_reach_the_true_maximum():
    """Half-width back iron and journal (found by review: a LinAlgError traceback from the
    event search, and paths that stepped past the maximum load and reported the point beyond
    it): every ray ends at the load capacity that SLSQP finds independently, symmetric
    directions agree, and the CLI runs."""
    from magsus.cli import main
    from magsus.inverse.saturation_slsqp import max_load_slsqp
    from magsus.systems.radial_bearing.direct import bearing_setup, max_force_hard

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


def test_max_load_slsqp_refuses_a_zero_direction():
    from magsus.errors import ConfigError
    from magsus.inverse.saturation_slsqp import max_load_slsqp
    from magsus.systems.radial_bearing.direct import bearing_setup

    st = bearing_setup("sym8", 0.25, 1.0)
    with pytest.raises(ConfigError, match="not all zero"):
        max_load_slsqp(st.M, st.limits, [0.0, 0.0])
