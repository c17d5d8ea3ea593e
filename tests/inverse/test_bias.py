"""Generalized bias linearization W (Meeker 1996 ch. 6, 8.1-8.3): Newton and analytic."""

import time

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from magsus.actuators.circuit import asymmetric_six_pole, radial_bearing, symmetric_radial_bearing
from magsus.actuators.quadratic import QuadraticActuator
from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.bias import (
    CurrentLaw,
    M_hat,
    bias_residual,
    change_frame,
    constraint_jacobian,
    constraints,
    find_isotropic_space,
    find_W,
    rescale_bias,
    solve_newton,
)
from magsus.inverse.bias_analytic import analytic_W, isotropic_decomposition, opposed_pole_P
from magsus.reference import meeker1996 as pub


def asym_reduced():
    """K'M_jK of the asymmetric bearing with the K of eq. 3.24 (N/A^2)."""
    return asymmetric_six_pole().actuator().reduce(pub.EQ_3_24_K).M


def test_section_8_3_newton_W_satisfies_eqs_8_6_8_7():
    """Section 8.3: a W from the Newton iteration (eqs. 6.19-6.24) with W'M_xW = M_hat_x
    (eq. 8.6) and W'M_yW = M_hat_y (eq. 8.7) to 1e-10."""
    M = asym_reduced()
    r = find_W(M, rng=0)
    assert r.W.shape == (5, 3)
    assert bias_residual(r.W, M) < 1e-10


def test_published_eq_8_8_W_checked_by_residual():
    """eq. 8.8 is a solution to its printed precision: residual 3.3e-6 with six printed
    digits (tolerance 2e-5: |M| ~ 24 N/A^2 times a rounding of 5e-7 in every entry)."""
    M = asym_reduced()
    res = bias_residual(pub.EQ_8_8_W, M)
    assert res < 2e-5
    # not a solution of the non-dimensional matrices (the factor 5.03 of eqs. 3.25-3.26)
    assert bias_residual(pub.EQ_8_8_W, M / 5.0265) > 0.1
    # eq. 8.9: the physical coil currents i = K W (to the printed 4 decimals)
    np.testing.assert_allclose(pub.EQ_3_24_K @ pub.EQ_8_8_W, pub.EQ_8_9, atol=5.1e-5)


def test_section_8_1_1_analytic_W_four_pole():
    """Section 8.1.1: A_x, A_y (eq. 6.31), B, D (eqs. 6.34-6.36) and the W with coil 1 failed,
    exact for q = 1.3, c = 1 (the printed W is a function of q and c)."""
    b = symmetric_radial_bearing(4, first_angle_deg=0.0)
    M = b.M()
    dec = isotropic_decomposition(M, pub.SEC_8_1_1_P)
    np.testing.assert_allclose(dec.A[0], pub.SEC_8_1_1_AX, atol=1e-12)
    np.testing.assert_allclose(dec.A[1], pub.SEC_8_1_1_AY, atol=1e-12)
    np.testing.assert_allclose(dec.B, pub.SEC_8_1_1_B, atol=1e-12)
    np.testing.assert_allclose(dec.D[0], pub.SEC_8_1_1_DX, atol=1e-12)
    np.testing.assert_allclose(dec.D[1], pub.SEC_8_1_1_DY, atol=1e-12)
    for q in (1.0, 1.3, -0.7):
        r = analytic_W(M, pub.SEC_8_1_1_P, q=[q], failed=[0])
        np.testing.assert_allclose(r.W, pub.sec_8_1_1_W(q, 1.0), atol=1e-12)
        assert r.residual < 1e-12
    # a dimensional c: M scales by c, W's control columns by 1/c
    c = 5.0265
    r = analytic_W(c * M, pub.SEC_8_1_1_P, q=[1.0], failed=[0])
    np.testing.assert_allclose(r.W, pub.sec_8_1_1_W(1.0, c), atol=1e-12)


def test_eight_pole_ready_made_P_and_failed_coils():
    """Section 8.1: P of eq. 8.1 is a common isotropic space of dimension n/2 + 1 = 5; up to
    n/2 - 1 = 3 failed coils are carried by zero-current rows (8.1.1)."""
    M = symmetric_radial_bearing(8).M()
    P = opposed_pole_P(8)
    assert P.shape == (8, 5)
    np.testing.assert_allclose(np.einsum("ai,jab,bk->jik", P, M, P), 0, atol=1e-12)
    for failed in ([], [0], [0, 1], [0, 1, 2], [0, 2, 5]):
        r = analytic_W(M, P, failed=failed)
        assert r.residual < 1e-10
        np.testing.assert_allclose(r.W[failed], 0, atol=1e-12)
    with pytest.raises(InfeasibleError, match="full row rank"):
        analytic_W(M, P, failed=[0, 1, 2, 3])
    P2 = opposed_pole_P(8, "pairs")
    np.testing.assert_allclose(np.einsum("ai,jab,bk->jik", P2, M, P2), 0, atol=1e-12)
    with pytest.raises(InfeasibleError, match="not a common totally isotropic"):
        analytic_W(M, np.eye(8)[:, :3])


def test_current_law_eq_6_12_vectorized():
    """i = W [i_o; f/i_o] reproduces many forces at once (eq. 6.12)."""
    M = asym_reduced()
    act = QuadraticActuator(M)
    law = CurrentLaw(find_W(M, rng=1).W)
    F = np.random.default_rng(0).standard_normal((50, 2)) * 3.0
    for i_o in (0.5, 2.0):
        I = law(F, i_o)
        assert I.shape == (50, 5)
        np.testing.assert_allclose(act.force(I), F, rtol=1e-9, atol=1e-9 * np.abs(F).max())
    with pytest.raises(ConfigError, match="nonzero"):
        law(F, 0.0)


def test_frame_change_and_rescaling_keep_solutions():
    """eqs. 6.13-6.14: W_B = W_A diag(1, T') linearizes the rotated M's; W diag(s,1/s,1/s)."""
    M = symmetric_radial_bearing(8).M()
    W = analytic_W(M, opposed_pole_P(8)).W
    th = 0.4
    T = np.array([[np.cos(th), np.sin(th)], [-np.sin(th), np.cos(th)]])
    MB = np.einsum("jl,lab->jab", T, M)
    assert bias_residual(change_frame(W, T), MB) < 1e-12
    assert bias_residual(rescale_bias(W, 3.0), M) < 1e-12


def test_jacobian_of_constraints():
    """dF/dw (the 2H of eq. 6.22) by central differences."""
    rng = np.random.default_rng(4)
    A = rng.standard_normal((3, 5, 5))
    M = A + np.swapaxes(A, 1, 2)
    w = rng.standard_normal(4 * 5)
    J = constraint_jacobian(w, M)
    assert J.shape == (3 * 10, 20)  # k(k^2 + 3k + 2)/2 = 30 constraints for k = 3
    h = 1e-6
    fd = np.column_stack(
        [(constraints(w + h * e, M) - constraints(w - h * e, M)) / (2 * h) for e in np.eye(20)]
    )
    np.testing.assert_allclose(J, fd, atol=1e-6)


def test_M_hat():
    Mh = M_hat(2)
    assert Mh.shape == (2, 3, 3)
    assert Mh[0, 0, 1] == Mh[0, 1, 0] == 0.5 and Mh[1, 0, 2] == 0.5
    assert np.count_nonzero(Mh) == 4


def test_fallback_J_minimization_runs():
    """When the Newton step stalls, eq. 6.17 is minimized instead (method reported)."""
    M = symmetric_radial_bearing(4, first_angle_deg=0.0).M()
    r = solve_newton(M, rng=0, max_iter=1, fallback=True)
    assert r.method == "newton+J-minimization"
    assert "eq. 6.17" in r.message


def test_no_W_raises_infeasible():
    with pytest.raises(InfeasibleError, match="no bias-linearization W"):
        find_W(np.stack([np.eye(3), np.diag([1, -1, 1.0])]), starts=3)
    with pytest.raises(ConfigError, match="n >= k"):
        solve_newton(np.zeros((2, 2, 2)))


def _angles(n):
    """n pole angles: equally spaced, each moved by up to 30 % of the spacing, rotated."""
    sp = 360.0 / n
    return st.tuples(st.floats(0, 360), st.lists(st.floats(-0.3, 0.3), min_size=n, max_size=n)).map(
        lambda t: [t[0] + sp * (j + d) for j, d in enumerate(t[1])]
    )


@given(
    st.integers(5, 8).flatmap(
        lambda n: st.tuples(
            _angles(n),
            st.lists(st.floats(0.5, 2.0), min_size=n, max_size=n),
            st.lists(st.floats(0.5, 3.0), min_size=n, max_size=n),
            st.integers(0, 1000),
        )
    )
)
def test_random_layouts_W_and_forces(layout):
    """Random pole layouts: a returned W solves W'M_jW = M_hat_j, and the current law
    reproduces random forces to 1e-9 relative."""
    ang, area, turns, seed = layout
    b = radial_bearing(ang, area, turns, 1.0, mu0=1.0)
    act = b.actuator()
    red, K = act.without_common_null_space()
    try:
        r = find_W(red.M, starts=10, rng=seed, use_fallback=False)
    except InfeasibleError:
        return  # not every layout can be linearized (Theorem 6.1)
    W = K @ r.W
    assert bias_residual(W, act.M) < 1e-9
    F = np.random.default_rng(seed).standard_normal((20, 2))
    I = CurrentLaw(W)(F, 1.0)
    err = np.abs(act.force(I) - F).max()
    assert err <= 1e-9 * max(1.0, np.abs(F).max())


@given(st.integers(0, 10_000), st.integers(1, 3), st.integers(4, 7))
def test_random_symmetric_sets(seed, k, n):
    """Random symmetric M sets: W from Newton satisfies W'M_jW = M_hat_j when returned."""
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((k, n, n))
    M = A + np.swapaxes(A, 1, 2)
    if k * (k + 1) * (k + 2) // 2 > (k + 1) * n:
        return
    try:
        r = find_W(M, starts=5, rng=seed, use_fallback=False)
    except InfeasibleError:
        return
    assert bias_residual(r.W, M) < 1e-10
    f = rng.standard_normal(k)
    i = CurrentLaw(r.W)(f, 0.7)
    np.testing.assert_allclose(QuadraticActuator(M).force(i), f, rtol=1e-9, atol=1e-9)


def test_newton_is_fast_enough_to_use():
    """Not a benchmark (see benchmarks/bench_actuators.py): one W in well under a second."""
    M = asym_reduced()
    t = time.perf_counter()
    solve_newton(M, rng=2)
    assert time.perf_counter() - t < 5.0


def test_numerical_isotropic_space_then_analytic_family():
    """Section 6.4 / eq. 6.37: a numerically found common isotropic P of the asymmetric
    bearing (no P by inspection) yields the family G[q] and a W solving eq. 6.11 for any
    admissible q."""
    M = asymmetric_six_pole().actuator().M
    P = find_isotropic_space(M, 3, rng=0)
    np.testing.assert_allclose(P.T @ P, np.eye(3), atol=1e-12)
    assert np.max(np.abs(np.einsum("ai,jab,bk->jik", P, M, P))) < 1e-11
    for q in ([1.0, 0.5], [-0.3, 2.0]):
        dec = isotropic_decomposition(M, P)
        qq = np.resize(np.asarray(q), dec.B.shape[0])
        r = analytic_W(M, P, q=qq)
        assert r.residual < 1e-10 * np.abs(M).max()
    with pytest.raises(InfeasibleError, match="no 4-dimensional"):
        find_isotropic_space(M, 4, starts=3)


def test_three_dof_actuator_W_k_equals_3():
    """The Newton iteration for k = 3 (eq. 6.11 with 30 constraints): the 3-dof actuator of
    eq. 3.27 (common null space removed) has a W; its law reproduces x, y and torque."""
    from magsus.actuators.circuit import three_dof_actuator

    act = three_dof_actuator().actuator()
    red, K = act.without_common_null_space()
    r = find_W(red.M, starts=40, rng=0)
    W = K @ r.W
    assert W.shape == (6, 4) and bias_residual(W, act.M) < 1e-10
    F = np.random.default_rng(2).standard_normal((10, 3))
    np.testing.assert_allclose(act.force(CurrentLaw(W)(F, 1.5)), F, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("scale", [1e-12, 1e-6, 1.0, 1e6, 1e10])
def test_analytic_W_any_units(scale):
    """Theorem 6.2 for M_j in any units: the rank test of G[q] is done on unit rows (so a
    force unit of 1e10 gives no false 'no full row rank'), and with q ~ 1/sqrt(max|M|) the W
    is exact (W'M_jW = M_hat_j to 1e-9, eq. 6.11).  (Not the same member of the family as
    for unit M: the symmetric bearing's decomposition has repeated singular values, so the
    basis B that q refers to is only fixed up to a rotation.)"""
    M = symmetric_radial_bearing(8).M()
    P = opposed_pole_P(8)
    ref = analytic_W(M, P)
    r = analytic_W(scale * M, P, q=ref.extra["q"] / np.sqrt(scale))
    assert r.converged and r.residual < 1e-9
    assert analytic_W(scale * M, P).residual < 1e-2  # default q: no false refusal


def test_analytic_W_P_with_dependent_columns_and_bad_P():
    """A P with a repeated column spans the same isotropic space: the same W; a zero or
    non-finite P is a configuration error, not a LinAlgError."""
    M = symmetric_radial_bearing(8).M()
    P = opposed_pole_P(8)
    r = analytic_W(M, np.hstack([P, P[:, :1]]))
    assert r.converged and r.residual < 1e-12
    for bad in (np.zeros_like(P), np.full_like(P, np.nan)):
        with pytest.raises(ConfigError, match="P must be finite"):
            analytic_W(M, bad)


def test_find_W_with_a_start_tries_random_starts_after_it():
    """A W0 that does not converge is the first start only: the random starts follow it."""
    M = symmetric_radial_bearing(8).M()
    bad = np.zeros((8, 3))  # W = 0: the Newton step is undefined there
    r = find_W(M, starts=5, W0=bad, use_fallback=False)
    assert r.converged and r.residual < 1e-12 and "start 1 of" not in r.message


def test_bias_linearization_follows_the_result_protocol():
    """BiasLinearization: ``ok``/``status`` follow ``converged``, ``message`` says what
    happened; a run stopped after one Newton step is "not-converged" and not ok."""
    M = symmetric_radial_bearing(8).M()
    r = solve_newton(M, rng=0)
    assert r.converged and r.ok and r.status == "converged" and r.status in r.STATUSES
    assert r.message == "converged" and r.to_dict()["ok"] is True
    bad = solve_newton(M, rng=0, max_iter=1, fallback=False)
    assert bad.residual > 1e-6
    assert not bad.converged and not bad.ok and bad.status == "not-converged"
    assert bad.status in bad.STATUSES and bad.message == "did not converge"
    d = bad.to_dict()
    assert d["ok"] is False and d["converged"] is False and "extra" not in d
