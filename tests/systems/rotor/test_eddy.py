"""Eddy-current lift and drag (Hebbale & Taylor, Appendix B)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from magsus.constants import MU0
from magsus.reference import hebbale_taylor as pub
from magsus.systems.rotor import eddy
from magsus.systems.rotor.models import Bearing, balance_gap
from magsus.systems.rotor.schema import load_rotor_system

D, A, B, W = 0.15, 0.0075, 0.0375, 0.008333


def model(n=25):
    return eddy.EddyModel(D, A, B, W, 100.0, 1e7, n)


def test_fourier_series_of_pole_field():
    """Eq B.1: the series converges to +B0 on (a, b), -B0 on (-b, -a) and 0 elsewhere."""
    k, bi = eddy.harmonic_amplitudes(4000, D, A, B)
    x = np.array([0.02, -0.02, 0.0035, 0.1, 0.0225])
    val = np.sin(np.outer(x, k)) @ bi
    np.testing.assert_allclose(val, [1, -1, 0, 0, 1], atol=0.02)


def test_travelling_wave_solution_satisfies_interface_conditions():
    """B.13/B.14 as derived: the region solutions built from them satisfy B_y(0) = B_i,
    continuity of B_y and H_x at y = Delta, div B = 0 and the diffusion equation."""
    k, bi, g, v, mur, sig = 40.0, 1.0, 1e-3, 60.0, 100.0, 1e7
    bx, by = eddy.interface_fields(np.array([k]), np.array([bi]), g, v, mur, sig)
    q = k * np.sqrt(1 + 1j * eddy.slip(k, v, mur, sig))
    r = MU0 * q / (mur * MU0 * k)
    gam = np.cosh(k * g) + r * np.sinh(k * g)
    cc = -bi * (np.sinh(k * g) + r * np.cosh(k * g)) / gam  # sinh coefficient in the gap
    by_gap = bi * np.cosh(k * g) + cc * np.sinh(k * g)
    bx_gap = 1j * (bi * np.sinh(k * g) + cc * np.cosh(k * g))
    assert by_gap == pytest.approx(by[0], rel=1e-12)
    assert bx_gap == pytest.approx(bx[0], rel=1e-12)
    # rotor side: B_y = C3 exp(-q (y - g)), B_x = (j/k) dB_y/dy; H_x continuity
    c3 = by[0]
    bx_rotor = 1j / k * (-q) * c3
    assert bx_gap / MU0 == pytest.approx(bx_rotor / (mur * MU0), rel=1e-12)
    # diffusion equation in the moving rotor: q^2 = k^2 + j mu sigma V k
    assert q**2 == pytest.approx(k**2 + 1j * mur * MU0 * sig * v * k, rel=1e-12)


def test_weighted_products_closed_form():
    """The neighbouring-harmonic closed form equals direct quadrature over one period."""
    rng = np.random.default_rng(1)
    u = rng.normal(size=7) + 1j * rng.normal(size=7)
    v = rng.normal(size=7) + 1j * rng.normal(size=7)
    p = np.pi * D
    x = np.linspace(0, p, 4097)[:-1]
    ph = np.exp(1j * np.outer(x, 2 * np.arange(1, 8) / D))
    f, g = np.imag(ph @ u), np.imag(ph @ v)
    ic, is_ = eddy.weighted_products(u, v, p)
    assert ic == pytest.approx(np.mean(f * g * np.cos(2 * x / D)) * p, rel=1e-10)
    assert is_ == pytest.approx(np.mean(f * g * np.sin(2 * x / D)) * p, rel=1e-10)


def test_flat_forces_b7_b8_equal_stress_average():
    """B.7 and B.8 (derived) equal the period-averaged Maxwell tractions."""
    m = model(10)
    for v in (0.0, 30.0, 150.0):
        bx, by = eddy.interface_fields(m._k, m._bi, 1e-3, v, 100.0, 1e7)
        tx = -0.5 * np.sum(np.real(bx * np.conj(by))) / MU0
        ty = -0.25 * np.sum(np.abs(by) ** 2 - np.abs(bx) ** 2) / MU0
        fx, fy = m.flat_forces_per_area(1e-3, v)
        assert fx == pytest.approx(tx, rel=1e-10, abs=1e-12)
        assert fy == pytest.approx(ty, rel=1e-10)


def test_no_drag_at_rest_and_drag_opposes_motion():
    m = model()
    ca, cp = m.force_coefficients(1e-3, 0.0)
    assert abs(cp) < 1e-9 * ca
    _, cp = m.force_coefficients(1e-3, 50.0)
    assert cp < 0


@given(st.floats(0.3e-3, 2e-3), st.floats(0.0, 400.0), st.floats(1.0, 60.0))
def test_lift_falls_with_speed(gap, v, dv):
    """Loss of lift: the attraction decreases monotonically with surface speed."""
    m = model(12)
    a1, _ = m.force_coefficients(gap, v)
    a2, _ = m.force_coefficients(gap, v + dv)
    assert a2 < a1


def test_vectorised_over_speeds():
    m = model()
    v = np.linspace(0, 200, 7)
    ca, cp = m.force_coefficients(1e-3, v)
    assert ca.shape == (7,)
    for j in range(7):
        assert ca[j] == pytest.approx(m.force_coefficients(1e-3, v[j])[0], rel=1e-13)


@pytest.fixture(scope="module")
def bearing():
    return Bearing.from_system(load_rotor_system("two-magnet"))


def test_loss_of_lift_at_12500_rpm(bearing):
    """Conclusion: lift loss about 30 % at 12500 rpm (tolerance +- 3 points), 25 harmonics,
    at the nominal gap."""
    v = eddy.surface_speed(12500, D)
    ca0 = bearing.eddy.force_coefficients(bearing.gap, 0.0)[0]
    ca = bearing.eddy.force_coefficients(bearing.gap, v)[0]
    assert 1 - ca / ca0 == pytest.approx(pub.LIFT_LOSS_12500, abs=0.03)


def test_harmonic_convergence():
    """App. B: about 3 % change in lift from 10 to 25 and from 25 to 50 terms (we accept
    2-5 %), much less beyond 50 and for the drag."""
    v = eddy.surface_speed(5000, D)
    lift = {n: model(n).force_coefficients(1e-3, v) for n in (10, 25, 50, 100)}
    step = lambda a, b, j: abs(lift[b][j] / lift[a][j] - 1)  # noqa: E731 (a one-line function of the test)
    assert 0.02 < step(10, 25, 0) < 0.05 and 0.02 < step(25, 50, 0) < 0.05
    assert step(50, 100, 0) < 0.012
    assert step(10, 25, 1) < step(10, 25, 0) and step(25, 50, 1) < step(25, 50, 0)


def test_nominal_gap_from_lift_balance(bearing):
    """Delta (never printed) from the zero-speed App.-B balance: 1.000 mm within 0.5 %;
    App. A with cos(theta) gives 1.064 mm (docs/rotor.md)."""
    assert bearing.gap == pytest.approx(pub.DELTA_BALANCE, rel=5e-3)
    four = Bearing.from_system(load_rotor_system("four-magnet"))
    assert four.gap == pytest.approx(bearing.gap, rel=1e-12)
    circ = balance_gap(bearing.with_force_model("circuit"))
    assert circ == pytest.approx(pub.DELTA_CIRCUIT, rel=1e-3)
    fx, fy = bearing.static_residual(np.zeros(2), 0.0)
    assert abs(fy) < 1e-8


@given(st.floats(0.05e-3, 2.5e-3), st.floats(0.0, 500.0))
def test_fast_force_path_equals_reference(gap, v):
    m = model(9)
    a = m.force_coefficients(gap, v)
    b = m.force_coefficients_reference(gap, v)
    assert a[0] == pytest.approx(b[0], rel=1e-10, abs=1e-9)
    assert a[1] == pytest.approx(b[1], rel=1e-10, abs=1e-9)


def test_eddy_forces_even_and_odd_in_speed():
    """App. B: reversing the surface speed conjugates the slip, so the attraction is even
    and the tangential force odd in speed (1e-12 rel), zero drag at rest; the fast path
    equals the reference path at negative speeds too (1e-12 rel)."""
    m = eddy.EddyModel(0.05, 0.005, 0.02, 0.02, 500.0, 5e6, 25)
    v = np.array([0.0, 1e-3, 0.1, 1.0, 10.0, 100.0, 1e3, 1e4])
    for gap in (5e-4, 1e-3):
        ca, cp = m.force_coefficients(gap, v)
        cam, cpm = m.force_coefficients(gap, -v)
        car, cpr = m.force_coefficients_reference(gap, -v)
        assert np.allclose(cam, ca, rtol=1e-12, atol=0)
        assert np.allclose(cpm, -cp, rtol=1e-12, atol=0)
        assert cp[0] == 0.0 and np.all(cp[1:] < 0)
        assert np.allclose(car, cam, rtol=1e-12, atol=0)
        assert np.allclose(cpr, cpm, rtol=1e-12, atol=1e-12 * np.abs(cpm).max())
