"""Single magnet suspension (Hebbale & Taylor eqs 10-20, App. A, Table 1)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from magsus.dynamics.continuation import jacobian_fd
from magsus.reference import hebbale_taylor as pub
from magsus.systems.rotor import design as d
from magsus.systems.rotor import electromagnet as em
from magsus.systems.rotor.models import SingleMagnet
from magsus.systems.rotor.schema import load_rotor_system


@pytest.fixture(scope="module")
def sm():
    return SingleMagnet.from_system(load_rotor_system("single-magnet"))


@given(st.floats(1e-4, 5e-3), st.floats(0.1, 5.0))
def test_circuit_relations(gap, cur):
    """A.1-A.5 are one circuit: lambda = L I, phi = B A, F = I^2/2 |dL/dgap| / 2 gaps."""
    alpha, beta = em.circuit_constants(800, 2.5e-4, 0.28, 1e4, 0.05, 100.0)
    lam = em.flux_linkage(gap, cur, alpha, beta)
    assert lam == pytest.approx(em.inductance(gap, alpha, beta) * cur, rel=1e-12)
    assert em.flux(gap, cur, 800, 2.5e-4, beta) == pytest.approx(
        em.flux_density(gap, cur, 800, beta) * 2.5e-4, rel=1e-12
    )
    assert lam == pytest.approx(800 * em.flux(gap, cur, 800, 2.5e-4, beta), rel=1e-12)
    h = 1e-9
    dl = (em.inductance(gap + h, alpha, beta) - em.inductance(gap - h, alpha, beta)) / (2 * h)
    assert em.force(gap, cur, alpha, beta) == pytest.approx(-0.5 * cur**2 * dl, rel=1e-6)


@given(
    st.floats(1e-4, 3e-3),
    st.floats(-2.0, 2.0),
    st.floats(0.2, 3.0),
    st.floats(-5, 5),
    st.floats(-20, 20),
)
def test_voltage_equation_eq21(gap, gdot, cur, idot_guess, volt):
    """dI/dt from eq 21 satisfies E = I R + d(L I)/dt with the motion-induced term."""
    alpha, beta = em.circuit_constants(800, 2.5e-4, 0.28, 1e4, 0.05, 100.0)
    idot = em.current_rate(volt, cur, gap, gdot, 3.0, alpha, beta)
    dl = -2 * alpha / (2 * gap + beta) ** 2
    lhs = cur * 3.0 + em.inductance(gap, alpha, beta) * idot + cur * dl * gdot
    assert lhs == pytest.approx(volt, abs=1e-9 * (1 + abs(volt)))


def test_equilibrium_gap_eq16(sm):
    """x0 = 1.000 mm within 0.1 % (line 172)."""
    assert sm.x0 == pytest.approx(pub.SINGLE_X0, rel=1e-3)
    assert em.force(sm.x0, sm.i0, sm.alpha, sm.beta) == pytest.approx(sm.weight, rel=1e-12)


def test_eq13_matches_jacobian(sm):
    """The derived eq 13 equals the central-difference Jacobian of the nonlinear model."""
    a, b = sm.linear_model()
    jac = jacobian_fd(lambda x, p: sm.rhs(x), sm.x_ref, 0.0, scale=[1e-4, 0.1, 1.0])
    np.testing.assert_allclose(jac, a, rtol=1e-6, atol=1e-6)
    eps = 1e-3
    up = sm.with_gains((0, 0, 0))
    s = sm.x_ref
    db = (
        SingleMagnet(up.mass, up.gravity, up.e0 + eps, up.resistance, up.alpha, up.beta).rhs(s)[2]
        - up.rhs(s)[2]
    ) / eps
    assert db == pytest.approx(b[2, 0], rel=1e-9)


def test_pole_placement_reproduces_table1(sm):
    """Our placement gives the published K within 0.05 % (Table 1)."""
    a, b = sm.linear_model()
    k = d.place_single_input(a, b, pub.TABLE_1_POLES)[0]
    np.testing.assert_allclose(k, pub.TABLE_1_GAINS, rtol=5e-4)


def test_published_gains_place_poles(sm):
    """The published K puts the poles within 0.5 1/s of -1000, -100 +- 100j."""
    a, b = sm.linear_model()
    ev = d.closed_loop_poles(a, b, np.array([pub.TABLE_1_GAINS]))
    assert d.pole_distance(ev, np.array(pub.TABLE_1_POLES)) < 0.5


def test_second_equilibrium_is_saddle(sm):
    """The second equilibrium (smaller gap, negative current) exists and is unstable with a
    one-dimensional unstable manifold (saddle in 2-D, stable third direction, Fig. 3)."""
    m = sm.with_gains(pub.TABLE_1_GAINS)
    eqs = m.equilibria()
    assert len(eqs) == 2
    x2 = eqs[1]
    assert 0 < x2[0] < m.x0 and x2[2] < 0
    np.testing.assert_allclose(m.rhs(x2), 0, atol=1e-8)
    ev = np.linalg.eigvals(jacobian_fd(lambda x, p: m.rhs(x), x2, 0.0, scale=[1e-4, 0.1, 1.0]))
    assert np.sum(ev.real > 0) == 1 and np.all(np.abs(ev.imag) < 1e-6)
    ev1 = np.linalg.eigvals(jacobian_fd(lambda x, p: m.rhs(x), eqs[0], 0.0, scale=[1e-4, 0.1, 1.0]))
    assert np.all(ev1.real < 0)


def test_eq20_agrees_with_eigenvalues(sm):
    """Eq 20's three conditions hold exactly where all eigenvalues of eq 19 are stable, on a
    grid of gains around the design."""
    a, b = sm.linear_model()
    c1s = np.linspace(-2e5, 6e5, 17)
    c2s = np.linspace(-500, 3000, 15)
    c3s = np.array([-200.0, -92.44, 0.0, 2.0, 4.0])
    agree = 0
    for c1 in c1s:
        for c2 in c2s:
            for c3 in c3s:
                ev = np.linalg.eigvals(a + b @ np.array([[c1, c2, c3]]))
                stable = bool(np.all(ev.real < -1e-9))
                cond = all(sm.stability_conditions((c1, c2, c3)))
                if abs(np.max(ev.real)) > 1e-6:  # skip points on the boundary
                    assert cond == stable, (c1, c2, c3)
                    agree += 1
    assert agree > 1000
