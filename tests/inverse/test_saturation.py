"""Saturation and the direct-optimal law (Meeker 1996, sections 9.2-9.4)."""

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from magsus.actuators.circuit import symmetric_radial_bearing
from magsus.actuators.stator import stator_flux_map
from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.bias import bias_residual
from magsus.inverse.capacity import load_capacity
from magsus.inverse.direct import solve_direct, trace_rays
from magsus.inverse.hard_saturation import trace_hard
from magsus.inverse.saturation import nsns_bias_law, saturation_onset
from magsus.inverse.saturation_slsqp import hard_slsqp, max_load_slsqp, saturation_onset_slsqp
from magsus.inverse.smooth_saturation import HorseshoePair, bh_linear, trace_smooth
from magsus.reference import meeker1996 as pub
from magsus.systems.radial_bearing.direct import bearing_setup
from tests.inverse.helpers import IO3, M3

ACT = symmetric_radial_bearing(8)
M8 = ACT.M()
V8 = ACT.V()
IO = pub.SEC_9_2_BIAS * (-1.0) ** np.arange(8)
FULL = stator_flux_map(V8, 1.0, 1.0)  # full back iron and journal (section 9.2)


@pytest.fixture(scope="module")
def onset():
    return saturation_onset(M8, IO, FULL.Vs, n_dir=72)


# ------------------------------------------------------------ onset of saturation, 9.2
def test_onset_two_methods_agree(onset):
    """Worst-direction first saturation, full back iron: continuation vs SLSQP within 1e-4.

    Section 9.2 prints 0.713; both independent methods give 0.73262 (see the next test for
    where 0.713 comes from).
    """
    dt = 2 * np.pi / 72
    th = np.arctan2(onset.worst_direction[1], onset.worst_direction[0])
    f_opt, th_opt = saturation_onset_slsqp(
        M8, IO, FULL.Vs, (th - dt, th + dt), starts=2, xatol=1e-6
    )
    assert abs(f_opt - onset.worst_force) < 1e-4
    assert abs(onset.worst_force - 0.7326) < 5e-5
    # the worst direction points at a pole (22.5 deg + multiples of 45 deg)
    assert abs(((np.degrees(th) - 22.5 + 22.5) % 45) - 22.5) < 1e-4
    # the saturating section is the pole leg in the force direction
    j = int(np.nanargmin(onset.force))
    assert FULL.labels[onset.section[j]].startswith("pole")


def test_printed_0713_is_eq_8_21_rule():
    """0.713 (section 9.2) = (b_sat / b_max at |f| = 1)^2, the eq. 8.21 rule of bias
    linearization applied to the direct law, whose flux is not homogeneous in f."""
    D = np.stack([np.cos(t := np.linspace(0, 2 * np.pi, 721)[:-1]), np.sin(t)], axis=1)
    p = trace_rays(M8, IO, D, [1.0])
    bmax = FULL.peak(p.currents[:, -1]).max()
    assert abs(1 / bmax**2 - pub.SEC_9_2_SATURATION_FORCE) < 5e-4


def test_bias_linearization_full_back_iron():
    """The standard NSNS law (eq. 9.5 generalized) reaches f = 1.0 with full back iron."""
    W = nsns_bias_law(np.deg2rad(22.5 + 45 * np.arange(8)), V8)
    assert bias_residual(W, M8) < 1e-12
    cap = load_capacity(FULL, W)
    assert abs(cap.f_max - pub.SEC_9_2_BIAS_LINEARIZATION_FORCE) < 1e-9
    # the optimal bias ratio is the zeta = 1/2 of eq. 9.5
    assert cap.zeta == pytest.approx(0.5, abs=1e-9)
    assert abs(cap.zeta * np.sqrt(cap.f_max) - 0.5) < 1e-6


# ---------------------------------------------------------------- hard saturation, 9.4
@pytest.fixture(scope="module")
def hard_paths():
    C = FULL.unique_rows()
    th = np.linspace(0, 2 * np.pi, 24, endpoint=False) + 0.013
    return C, [trace_hard(M8, IO, C, [np.cos(t), np.sin(t)], np.linspace(0, 1, 101)) for t in th]


def test_hard_reaches_full_load_everywhere(hard_paths):
    """Section 9.4: |f| = 1.0 in every direction with |b| <= 1 + 1e-9 in every section."""
    C, paths = hard_paths
    for hp in paths:
        assert hp.ok, hp.message
        assert hp.s[-1] == pub.SEC_9_4_HARD_SATURATION_FORCE
        assert np.nanmax(FULL.peak(hp.currents)) <= 1 + 1e-9
        assert np.nanmax(hp.residual) < 1e-9
        f = np.einsum("pa,jab,pb->pj", hp.currents, M8, hp.currents)
        assert np.abs(f - hp.s[:, None] * hp.direction).max() < 1e-9
        assert all(m >= -1e-12 for mu in hp.limit_multipliers for m in mu)
        assert any(e[1] == "add" for e in hp.events)


def test_hard_end_points_match_slsqp(hard_paths):
    """End points agree with SLSQP run with the inequality constraints (eq. 9.21)."""
    C, paths = hard_paths
    for hp in paths[::3]:
        x, cost, nfeas = hard_slsqp(M8, IO, C, hp.direction * hp.s[-1], starts=4)
        ours = np.sum((hp.currents[-1] - IO) ** 2)
        assert nfeas >= 1
        assert cost >= ours - 1e-8
        assert abs(cost - ours) < 1e-7
        assert np.abs(x - hp.currents[-1]).max() < 1e-4


def test_constraint_pick_up_and_drop():
    """A flux limit that becomes active and later inactive again is dropped exactly: pole 7 at
    10 deg rises from 0.25 to 0.284 and falls back; limit it at 0.27."""
    th = np.deg2rad(10.0)
    d = np.array([np.cos(th), np.sin(th)])
    C = FULL.Vs[6:7]
    s = np.linspace(0, 2, 41)
    hp = trace_hard(M8, IO, C, d, s, b_sat=0.27)
    assert hp.ok
    kinds = [e[1] for e in hp.events]
    assert kinds == ["add", "drop"]
    s_add, s_drop = hp.events[0][0], hp.events[1][0]
    assert 0 < s_add < s_drop < 2
    free = trace_rays(M8, IO, [d], s)
    before = s < s_add
    after = s > s_drop + 1e-9
    assert np.abs(hp.currents[before] - free.currents[0][before]).max() < 1e-9
    assert np.abs(hp.currents[after] - free.currents[0][after]).max() < 1e-9
    mid = np.flatnonzero((s > s_add) & (s < s_drop))
    assert np.abs(C @ hp.currents[mid].T).max() <= 0.27 + 1e-12
    assert np.abs(C @ hp.currents[mid].T - 0.27).max() < 1e-10  # held at the limit
    q = mid[len(mid) // 2]
    x, cost, _ = hard_slsqp(M8, IO, C, s[q] * d, b_sat=0.27, starts=3)
    assert abs(cost - np.sum((hp.currents[q] - IO) ** 2)) < 1e-8


def test_hard_bad_input():
    C = FULL.unique_rows()
    with pytest.raises(InfeasibleError, match="bias"):
        trace_hard(M8, IO, C, [1, 0], [0.5], b_sat=0.2)
    with pytest.raises(ConfigError):
        trace_hard(M8, IO, C[:, :5], [1, 0], [0.5])
    with pytest.raises(ConfigError):
        trace_hard(M8, IO, C, [0, 0], [0.5])


# --------------------------------------------------------------- smooth saturation, 9.3
@pytest.fixture(scope="module")
def horseshoe():
    return HorseshoePair()


def test_horseshoe_initial_state(horseshoe):
    """Section 9.3.1: i_o = 2.62 A, b1 = b2 = 0.403 T, h1 = h2 = 63.36 A/m within 0.5 %,
    in about 3 Newton-Raphson steps from the linear estimate."""
    assert abs(horseshoe.bias_current - pub.SEC_9_3_1_BIAS_CURRENT) / 2.62 < 5e-3
    b, h, it = horseshoe.bias_state(tol=1e-6)
    assert abs(b - pub.SEC_9_3_1_B0) / pub.SEC_9_3_1_B0 < 5e-3
    assert abs(h - pub.SEC_9_3_1_H0) / pub.SEC_9_3_1_H0 < 5e-3
    assert it <= pub.SEC_9_3_1_NEWTON_STEPS + 1


def test_horseshoe_continues_smoothly_to_400N(horseshoe):
    """The smooth-saturation map reaches 400 N as a KKT minimum with a non-singular KKT matrix
    and a finite tangent everywhere; the currents are differentiable: centred differences
    converge to the KKT tangent at second order (error / ~3.4 when the grid is halved,
    checked on a fine grid across the sharp bend between 390 and 400 N)."""
    errs = []
    for n in (81, 161):  # fine grid over the sharp bend just below 400 N
        fine = np.linspace(390.0, pub.SEC_9_3_1_F_MAX, n)
        f = np.concatenate([np.linspace(0, 390.0, 14)[:-1], fine])
        p = trace_smooth(horseshoe, f)
        assert p.status == "ok", p.message
        assert np.nanmax(p.residual) < 1e-10
        assert p.min_curvature.min() > 0
        assert p.min_singular.min() > 1e-10
        assert np.all(np.isfinite(p.slope))
        assert np.all(np.diff(p.currents[:, 0]) > 0)
        c, sl = p.currents[13:], p.slope[13:, :2]
        fd = (c[2:] - c[:-2]) / (fine[2:] - fine[:-2])[:, None]
        errs.append(np.abs(fd - sl[1:-1]).max())
    assert errs[1] < 0.4 * errs[0]
    # it saturates near 400 N: b1 close to b_sat
    assert 1.6 < p.y[-1, 2] < 1.7
    f1 = np.linspace(0, pub.SEC_9_3_1_F_MAX, 81)
    p1 = trace_smooth(horseshoe, f1)
    lin = trace_smooth(HorseshoePair(bh=bh_linear(5000.0)), f1)
    assert lin.status == "ok"
    # at low force both models agree within 3 %, at 400 N saturation needs more current
    assert abs(p1.currents[4, 0] / lin.currents[4, 0] - 1) < 0.03
    assert p1.currents[-1, 0] > lin.currents[-1, 0]


def test_horseshoe_forces_and_circuit(horseshoe):
    p = trace_smooth(horseshoe, np.linspace(0, 400, 21))
    for y, f in zip(p.y, p.f):
        c = horseshoe.constraints(y, f)
        assert np.abs(c).max() < 1e-10


# ------------------------------------------------- smooth saturation, 8-pole bearing, 9.3
TH8 = np.deg2rad(22.5 + 45 * np.arange(8))


def test_saturating_bearing_linear_limit():
    """With very permeable linear iron the extended circuit reduces to V_s of eq. 8.16 and the
    smooth-saturation law to the direct law of eq. 7.2 (error O(1/mu_r))."""
    from magsus.inverse.saturating_bearing import SaturatingBearing

    P = SaturatingBearing(TH8, IO, bh=bh_linear(1e7))
    i = np.random.default_rng(0).normal(size=8) * 0.3
    y = P.circuit_state(i)
    assert np.abs(P.flux(y) - FULL.Vs @ i).max() < 1e-4
    d = [np.cos(0.3), np.sin(0.3)]
    sp = trace_smooth(P, np.linspace(0, 1, 11), d)
    ref = trace_rays(M8, IO, [d], np.linspace(0, 1, 11))
    assert sp.ok
    assert np.abs(sp.currents - ref.currents[0]).max() < 1e-4


def test_saturating_bearing_silicon_iron():
    """Section 9.3 for the 8-pole bearing (106-variable KKT system): the law reaches |f| = 1
    smoothly, as a minimum, while the flux is redistributed below b_sat."""
    from magsus.inverse.saturating_bearing import SaturatingBearing

    P = SaturatingBearing(TH8, IO)
    y0 = P.initial_state()
    assert y0.size + P.constraints(y0, [0, 0]).size == 106
    for ang in (0.0, 22.5):
        d = [np.cos(np.deg2rad(ang)), np.sin(np.deg2rad(ang))]
        sp = trace_smooth(P, np.linspace(0, 1, 21), d)
        assert sp.ok, sp.message
        assert np.nanmax(sp.residual) < 1e-10
        assert sp.min_curvature.min() > 0
        c = np.array([P.constraints(y, s * np.asarray(d)) for y, s in zip(sp.y, sp.f)])
        assert np.abs(c).max() < 1e-10
        assert np.abs(P.flux(sp.y[-1])).max() < 1.0
        lin = trace_rays(M8, IO, [d], [1.0])
        assert FULL.peak(lin.currents[0, -1]) > 1.0


def test_hard_and_smooth_paths_follow_the_result_protocol():
    """HardPath and SmoothPath: ``ok``, ``status`` (one of STATUSES) and ``message``; a ray
    pushed beyond the end of the feasible region ends "singular", not ok, saying where."""
    C = FULL.unique_rows()
    hp = trace_hard(M8, IO, C, [1, 0], np.linspace(0, 1, 11))
    assert hp.ok and hp.status == "ok" and hp.status in hp.STATUSES
    assert hp.message == "reached s = 1" and hp.to_dict()["ok"] is True
    far = trace_hard(M8, IO, C, [1, 0], np.linspace(0, 3, 31))
    assert not far.ok and far.status == "singular" and far.status in far.STATUSES
    assert 1 < far.s_reached < 3
    assert f"singular at |f| = {far.s_reached:.6g}" in far.message
    assert far.to_dict()["ok"] is False and far.to_dict()["status"] == "singular"
    sp = trace_smooth(HorseshoePair(), np.linspace(0, 400, 5), diagnostics=False)
    assert sp.ok and sp.status == "ok" and sp.status in sp.STATUSES
    assert sp.message == "reached |f| = 400" and sp.to_dict()["ok"] is True
    # far beyond what the saturating horseshoes can pull: the KKT system becomes singular
    sp = trace_smooth(HorseshoePair(), np.linspace(0, 3e5, 4), diagnostics=False)
    assert not sp.ok and sp.status == "singular" and sp.status in sp.STATUSES
    assert sp.message.startswith("Newton fails at |f| = ") and sp.to_dict()["ok"] is False


# ------------------------------------------- double events and stopped rays (9.2, 9.4)
def _symmetric_directions():
    t = np.deg2rad(22.5 * np.arange(16))
    return np.stack([np.cos(t), np.sin(t)], axis=1)


@pytest.mark.parametrize("bias", [0.001, 0.01, 0.25])
def test_hard_path_passes_symmetric_double_events(bias):
    """Section 9.4 on the 8-pole bearing: along every pole and inter-pole direction the
    hard-limit path reaches |f| = 1 with |b| <= 1 + 1e-9, residual < 1e-9, mu >= -1e-12, and
    picks up each limit once (no add/drop cycling); between two poles, where two flux limits
    symmetric about the ray reach b_sat at the same |f|, they are added in the same event."""
    setup = bearing_setup("sym8", bias, 1.0)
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
    """Bias 0.001 along 0 deg (between two poles): two flux limits symmetric about the ray
    reach b_sat together at |f| = 0.92388 = cos 22.5 deg; the path passes that double event
    and its end point at |f| = 1 is the SLSQP optimum of eq. 9.21 (cost 1e-8, currents
    1e-5); the two symmetric limits carry equal multipliers (1e-9)."""
    setup = bearing_setup("sym8", 0.001, 1.0)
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
@example(a=0.0, b=4.0, e=0.0)  # flux ~1e-8: the stopping test must be relative
def test_onset_scale_invariance(a, b, e):
    """Onset of saturation (sec 9.2) in other units: M -> m M scales the onset force by m;
    i_o -> c i_o with V_s -> V_s / c (the same flux) scales it by c^2 (eq. 7.17); a flux
    unit (V_s -> k V_s, b_sat -> k b_sat) changes nothing; 1e-9 relative.  (The search range
    s_max, ds is given in the same force unit.)"""
    m, c, kb = 10.0**a, 10.0**b, 10.0**e
    u = m * c * c  # force unit
    ref = saturation_onset(M8, IO, FULL.Vs, n_dir=8, refine=False)
    sc = saturation_onset(
        m * M8,
        c * IO,
        kb * FULL.Vs / c,
        n_dir=8,
        refine=False,
        b_sat=kb,
        s_max=2.0 * u,
        ds=0.02 * u,
    )
    assert np.allclose(sc.force, u * ref.force, rtol=1e-9, atol=0)


def test_max_load_slsqp_refuses_a_zero_direction():
    st = bearing_setup("sym8", 0.25, 1.0)
    with pytest.raises(ConfigError, match="not all zero"):
        max_load_slsqp(st.M, st.limits, [0.0, 0.0])
