"""QuadraticActuator: forces, Jacobian, reductions by K (eqs. 3.18-3.19), frame change (6.13)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from magsus.actuators.quadratic import (
    QuadraticActuator,
    failed_coil_matrix,
    gram_schmidt_rows,
    series_matrix,
)
from magsus.errors import ConfigError


def random_actuator(seed, k=2, n=5):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((k, n, n))
    return QuadraticActuator(A + np.swapaxes(A, 1, 2))


@given(st.integers(0, 10_000), st.integers(1, 3), st.integers(2, 7))
def test_force_and_jacobian_vectorized(seed, k, n):
    """f_j = i'M_j i (eq. 3.15) over many currents; df/di = 2H (eq. 5.21) by differences."""
    act = random_actuator(seed, k, n)
    rng = np.random.default_rng(seed + 1)
    I = rng.standard_normal((7, n))
    F = act.force(I)
    assert F.shape == (7, k)
    for m in range(7):
        np.testing.assert_allclose(F[m], [I[m] @ M @ I[m] for M in act.M], rtol=1e-12, atol=1e-12)
    J = act.jacobian(I)
    h = 1e-6
    for c in range(n):
        e = np.zeros(n)
        e[c] = h
        fd = (act.force(I + e) - act.force(I - e)) / (2 * h)
        np.testing.assert_allclose(J[:, :, c], fd, rtol=1e-6, atol=1e-7)


def _sym(rng, k, n):
    A = rng.standard_normal((k, n, n))
    return 0.5 * (A + np.swapaxes(A, 1, 2))


@given(st.integers(0, 2**31 - 1), st.integers(1, 3), st.integers(2, 6), st.integers(1, 6))
def test_reduction_by_wiring_matrix_is_substitution(seed, k, n, m):
    """Eqs. 3.18-3.19: the actuator reduced by any K gives f(iota) = f_full(K iota), 1e-12
    relative."""
    rng = np.random.default_rng(seed)
    act = QuadraticActuator(_sym(rng, k, n))
    K = rng.standard_normal((n, m))
    iota = rng.standard_normal((5, m))
    full = act.force(iota @ K.T)
    red = act.reduce(K).force(iota)
    assert np.allclose(red, full, rtol=1e-12, atol=1e-12 * np.abs(full).max())


def test_failed_coil_reduction_eq_3_19():
    """K = identity without failed columns: f = iota'(K'MK)iota (eq. 3.19)."""
    act = random_actuator(3, 2, 6)
    red, K = act.without_coils([1, 4])
    assert K.shape == (6, 4) and red.n == 4
    iota = np.array([0.3, -1.2, 0.7, 2.0])
    np.testing.assert_allclose(red.force(iota), act.force(K @ iota), rtol=1e-13)
    assert red.currents == ("i1", "i3", "i4", "i6")


def test_series_wiring_matrix():
    """Coils 1 and 2 in reverse series (i2 = -i1), the K printed after eq. 3.19."""
    K = series_matrix(4, [[(0, 1.0), (1, -1.0)], [(2, 1.0)], [(3, 1.0)]])
    np.testing.assert_array_equal(K[:, 0], [1, -1, 0, 0])
    with pytest.raises(ConfigError, match="more than one series group"):
        series_matrix(3, [[(0, 1)], [(0, -1)]])


def test_frame_change_eq_6_13():
    """f_B = T f_A with M_B,j = sum_l T_jl M_A,l."""
    act = random_actuator(5)
    th = 0.7
    T = np.array([[np.cos(th), np.sin(th)], [-np.sin(th), np.cos(th)]])
    actB = act.in_frame(T)
    i = np.random.default_rng(0).standard_normal(5)
    np.testing.assert_allclose(actB.force(i), T @ act.force(i), rtol=1e-12)
    with pytest.raises(ConfigError, match="orthonormal"):
        act.in_frame(2 * T)


@given(st.integers(0, 2**31 - 1), st.integers(1, 4), st.integers(2, 6))
def test_frame_change_rotates_forces(seed, k, n):
    """Eq. 6.13: with any orthonormal T, the forces in frame B are T times those in A
    (1e-12 relative)."""
    rng = np.random.default_rng(seed)
    act = QuadraticActuator(_sym(rng, k, n))
    T, _ = np.linalg.qr(rng.standard_normal((k, k)))
    i = rng.standard_normal((4, n))
    fa = act.force(i)
    fb = act.in_frame(T).force(i)
    assert np.allclose(fb, fa @ T.T, rtol=1e-12, atol=1e-12 * np.abs(fa).max())


def test_common_null_space_removed():
    """A K spanning the complement of the common null space keeps every force (section 3)."""
    act = random_actuator(9, 2, 4)
    Q, _ = np.linalg.qr(np.random.default_rng(2).standard_normal((5, 5)))
    big = QuadraticActuator(np.stack([Q @ np.pad(M, ((0, 1), (0, 1))) @ Q.T for M in act.M]))
    Z = big.common_null_space()
    assert Z.shape == (5, 1)
    np.testing.assert_allclose(abs(Z[:, 0] @ Q[:, 4]), 1.0, atol=1e-10)
    red, K = big.without_common_null_space()
    assert red.n == 4
    i = np.random.default_rng(1).standard_normal(red.n)
    np.testing.assert_allclose(red.force(i), big.force(K @ i), rtol=1e-12)


def test_gram_schmidt_reproduces_eq_3_24():
    """K of eq. 3.24 is the Gram-Schmidt of the rows of N (eq. 3.20); printed to 6 digits."""
    from magsus.reference.meeker1996 import EQ_3_24_K, TOL6

    N = np.array(
        [
            [1, -2, 0, 0, 0, 0],
            [0, 2, -3, 0, 0, 0],
            [0, 0, 3, -2, 0, 0],
            [0, 0, 0, 2, -1, 0],
            [0, 0, 0, 0, 1, -2],
        ],
        float,
    )
    np.testing.assert_allclose(gram_schmidt_rows(N), EQ_3_24_K, atol=TOL6)


def test_bad_inputs_are_clear():
    with pytest.raises(ConfigError, match="symmetric"):
        QuadraticActuator(np.array([[[0, 1], [0, 0.0]]]))
    with pytest.raises(ConfigError, match="shape"):
        QuadraticActuator(np.zeros((2, 3, 4)))
    with pytest.raises(ConfigError, match="out of range"):
        failed_coil_matrix(4, [4])
    with pytest.raises(ConfigError, match="every coil"):
        failed_coil_matrix(2, [0, 1])
    act = random_actuator(1)
    with pytest.raises(ConfigError, match="last dimension"):
        act.force(np.ones(3))
