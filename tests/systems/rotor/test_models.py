"""Invariants of the bearing models (eqs 1-9, 21) on random states."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from magsus.systems.rotor import electromagnet as em
from magsus.systems.rotor.models import Bearing
from magsus.systems.rotor.schema import load_rotor_system

FOUR = Bearing.from_system(load_rotor_system("four-magnet"))
TWO = Bearing.from_system(load_rotor_system("two-magnet"))
pos = st.floats(-5e-4, 5e-4)
cur = st.floats(0.1, 3.0)


@given(pos, pos, cur, cur, cur, cur)
def test_mirror_symmetry_at_rest(x, y, i1, i2, i3, i4):
    """At zero speed, mirroring x (and swapping the right/left currents) mirrors F_x and
    keeps F_y."""
    r = np.array([x, y])
    fx, fy = FOUR.net_force(r, np.array([i1, i2, i3, i4]), 0.0)
    gx, gy = FOUR.net_force(np.array([-x, y]), np.array([i1, i4, i3, i2]), 0.0)
    assert gx == pytest.approx(-fx, rel=1e-9, abs=1e-9)
    assert gy == pytest.approx(fy, rel=1e-9, abs=1e-9)


@given(pos, cur, cur)
def test_circuit_force_is_coenergy_gradient(y, i1, i3):
    """App.-A force along y equals d/dy of the co-energy sum L_k(g_k) I_k^2 / 2 (the same
    circuit that gives the motion-induced term of eq 21)."""
    m = TWO.with_force_model("circuit")
    cur_ = np.array([i1, i3])

    def coenergy(yy):
        g = m.gaps(np.array([0.0, yy]))
        return 0.5 * np.sum(em.inductance(g, m.alpha, m.beta) * cur_**2)

    h = 1e-9
    dwdy = (coenergy(y + h) - coenergy(y - h)) / (2 * h)
    assert m.net_force(np.array([0.0, y]), cur_, 0.0)[1] == pytest.approx(dwdy, rel=1e-5, abs=1e-4)


@given(st.floats(1000, 40000))
def test_drag_pushes_centred_rotor_to_minus_x(rpm):
    """Clockwise spin: the top magnet (the strongest) drags the rotor towards -x; the two
    horizontal magnets' drags cancel when centred."""
    fx, _ = FOUR.net_force(np.zeros(2), FOUR.i0, rpm)
    assert fx < 0
    fx2, _ = FOUR.net_force(np.zeros(2), np.array([0.0, 1.0, 0.0, 1.0]), rpm)
    assert fx2 == pytest.approx(0.0, abs=1e-9)


def test_vectorised_rhs_matches_columns():
    rng = np.random.default_rng(3)
    xs = FOUR.x_ref[:, None] + rng.normal(size=(8, 5)) * FOUR.state_scale[:, None] * 0.5
    batch = FOUR.rhs(xs, 5000.0)
    for j in range(5):
        np.testing.assert_allclose(batch[:, j], FOUR.rhs(xs[:, j], 5000.0), rtol=1e-12)


def test_centred_equilibrium_at_rest():
    """E0 (Table 2) and Delta balance the weight with the rotor centred (eqs 22, 25)."""
    np.testing.assert_allclose(TWO.rhs(TWO.x_ref, 0.0), 0.0, atol=1e-9)
    np.testing.assert_allclose(FOUR.rhs(FOUR.x_ref, 0.0), 0.0, atol=1e-9)


def test_forced_response_small_unbalance_is_linear():
    """A small rotating unbalance (5 N at 2500 rpm) gives the orbit the linearisation
    predicts (within 2 %)."""
    from magsus.systems.rotor import dynamics as dy
    from magsus.systems.rotor.analysis import bearing_model
    from magsus.systems.rotor.transients import forced_response

    m, _, _ = bearing_model(load_rotor_system("two-magnet"))
    eq = dy.equilibria(m, 2500.0)[0]
    om = 2500 * 2 * np.pi / 60
    r = forced_response(m, eq.state, 2500.0, 5.0 / om**2, revolutions=30)
    assert r.outcome == "steady"
    assert r.amplitude_y == pytest.approx(r.linear_amplitude_y, rel=0.02)


@given(pos, pos, st.floats(0.0, 40000.0))
def test_force_table_matches_series(x, y, rpm):
    """The fixed-speed force table reproduces the App.-B series for every magnet (relative
    1e-6)."""
    tab = FOUR.with_force_table(rpm)
    g = FOUR.gaps(np.array([x, y]))
    a = FOUR.magnet_forces(g, FOUR.i0, rpm)
    b = tab.magnet_forces(g, FOUR.i0, rpm)
    np.testing.assert_allclose(b[0], a[0], rtol=1e-6)
    np.testing.assert_allclose(b[1], a[1], rtol=1e-6, atol=1e-9 * np.abs(a[0]).max())


def test_forced_response_result_protocol():
    """A small unbalance gives a steady orbit (ok); one of 2000 N closes a gap (not ok)."""
    from magsus.systems.rotor import dynamics as dy
    from magsus.systems.rotor.analysis import bearing_model
    from magsus.systems.rotor.transients import forced_response

    m, _, _ = bearing_model(load_rotor_system("two-magnet"))
    eq = dy.equilibria(m, 2500.0)[0]
    om = 2500 * 2 * np.pi / 60
    r = forced_response(m, eq.state, 2500.0, 5.0 / om**2, revolutions=5)
    assert r.ok and r.status == "steady" == r.outcome and r.status in r.STATUSES
    assert r.message.startswith("steady orbit")
    d = r.to_dict()
    assert d["ok"] is True and d["outcome"] == "steady" and "t" not in d and "x" not in d
    bad = forced_response(m, eq.state, 2500.0, 2000.0 / om**2, revolutions=5)
    assert not bad.ok and bad.status == "diverged" == bad.outcome
    assert "a gap closed" in bad.message
