"""Extra property tests: invariances of the inverse problems and field engine under changes
of units, scale and frame that must not change the answer.

Each test states the exact invariance it checks and its tolerance. Tests marked
``xfail(strict=True)`` reproduce bugs found by property testing (see their ``reason``); they
start to pass (and then fail as XPASS, to be un-marked) when the bug is fixed.
"""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from magsus.actuators.circuit import symmetric_radial_bearing
from magsus.actuators.quadratic import QuadraticActuator
from magsus.errors import InfeasibleError
from magsus.inverse import skid as sk
from magsus.inverse.bias import change_frame, find_W
from magsus.inverse.capacity import load_capacity
from magsus.inverse.direct import solve_direct
from magsus.inverse.realizability import pencil_test

seeds = st.integers(0, 2**31 - 1)
M8 = symmetric_radial_bearing(8).M()
IO8 = 0.5 * (-1.0) ** np.arange(8)


def _sym(rng, k, n):
    A = rng.standard_normal((k, n, n))
    return 0.5 * (A + np.swapaxes(A, 1, 2))


def _rot(phi):
    return np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])


# ------------------------------------------------------------------ quadratic actuators
@given(seeds, st.integers(1, 3), st.integers(2, 6), st.integers(1, 6))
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


@given(seeds, st.integers(1, 4), st.integers(2, 6))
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


# ------------------------------------------------------------------ Theorem 5.1 verdict
@given(seeds, st.integers(2, 5))
def test_pencil_verdict_invariant_under_congruence_frame_and_scale(seed, n):
    """Theorem 5.1 is a statement about inertias: the verdict cannot change under a
    congruence M_j -> T'M_jT (T invertible, Sylvester), a rotation of the force frame
    (c1, c2 mixed orthonormally) or a positive scale. Cases within 1e-3 (relative) of the
    semidefinite boundary are skipped, since there rounding decides."""
    rng = np.random.default_rng(seed)
    M = _sym(rng, 2, n)
    th = np.linspace(0, np.pi, 4001)
    ev = np.linalg.eigvalsh(np.cos(th)[:, None, None] * M[0] + np.sin(th)[:, None, None] * M[1])
    margin = np.min(np.minimum(ev[:, -1], -ev[:, 0])) / np.abs(M).max()
    assume(abs(margin) > 1e-3)
    T = rng.standard_normal((n, n))
    assume(abs(np.linalg.det(T)) > 1e-2)
    R = _rot(rng.uniform(0, 2 * np.pi))
    M2 = np.einsum("jl,ai,lab,bk->jik", R, T, M, T) * 10.0 ** rng.uniform(-6, 6)
    assert pencil_test(M).holds == pencil_test(M2).holds == (margin > 0)


# ------------------------------------------------------------------ load capacity
@settings(max_examples=15)
@given(st.floats(0.0, 2 * np.pi), st.booleans(), st.floats(0.1, 10.0))
def test_load_capacity_invariant_under_force_frame_and_bias_scale(phi, reflect, s):
    """Eq. 8.22 takes the worst case over all directions Theta, so f_max of W is unchanged by
    rotating or reflecting the force frame (eqs. 6.13-6.14) and by the scale freedom
    W diag(s, 1/s, 1/s); 1e-9 relative."""
    from magsus.systems.radial_bearing import sym8_model

    mdl = sym8_model()
    W = find_W(mdl.M, rng=3).W
    T = _rot(phi) @ (np.diag([1.0, -1.0]) if reflect else np.eye(2))
    W2 = change_frame(W, T)
    W2[:, 0] *= s
    W2[:, 1:] /= s
    f1 = load_capacity(mdl.stator, W).f_max
    f2 = load_capacity(mdl.stator, W2).f_max
    assert f2 == pytest.approx(f1, rel=1e-9)


# ------------------------------------------------------------------ direct-optimal law
@settings(max_examples=20)
@given(
    th=st.floats(0, 2 * np.pi),
    r=st.floats(0.05, 0.6),
    q=st.floats(-3, 3),
    a=st.floats(-3, 3),
    c=st.floats(-1.5, 1.5),
)
def test_direct_optimal_invariances(th, r, q, a, c):
    """Eq. 7.2 on the 8-pole bearing of App. A: the minimizer is unchanged by a positive
    scale of the weight Q (10^q), unchanged by a change of force unit (M -> 10^a M,
    f -> 10^a f), and obeys the similarity i[s i_o, s^2 f] = s i[i_o, f] of eq. 7.17
    (s = 10^c); 1e-9 relative to the largest current. Scales within 1e3 both ways."""
    f = r * np.array([np.cos(th), np.sin(th)])
    i_ref, _ = solve_direct(M8, IO8, f)
    sc = np.abs(i_ref).max()
    iq, _ = solve_direct(M8, IO8, f, Q=10.0**q * np.eye(8))
    ia, _ = solve_direct(10.0**a * M8, IO8, 10.0**a * f)
    s = 10.0**c
    ic, _ = solve_direct(M8, s * IO8, s * s * f)
    assert np.abs(iq - i_ref).max() < 1e-9 * sc
    assert np.abs(ia - i_ref).max() < 1e-9 * sc
    assert np.abs(ic / s - i_ref).max() < 1e-9 * sc


def test_direct_optimal_zero_force_checks_the_bias():
    """Regression: with every force zero the bias vector was returned unchecked."""
    io = np.zeros(8)
    io[0] = 0.3  # not a bias vector: i_o'M_j i_o != 0
    with pytest.raises(InfeasibleError):
        solve_direct(M8, io, [0.0, 0.0])


def test_direct_optimal_large_weight_scale():
    """Regression: the continuation's tolerances ignored the size of Q."""
    f = np.array([0.3, 0.2])
    i_ref, _ = solve_direct(M8, IO8, f)
    i, _ = solve_direct(M8, IO8, f, Q=1e5 * np.eye(8))
    assert np.abs(i - i_ref).max() < 1e-9


def test_direct_optimal_small_force_unit():
    """Regression: the KKT singularity test depended on the force unit."""
    f = np.array([0.3, 0.2])
    i_ref, _ = solve_direct(M8, IO8, f)
    i, _ = solve_direct(1e-5 * M8, IO8, 1e-5 * f)
    assert np.abs(i - i_ref).max() < 1e-9


# ------------------------------------------------------------------ hard flux limits
def test_hard_limits_path_passes_a_double_event():
    """Regression: two symmetric flux limits reached together made the active set cycle."""
    from magsus.inverse.hard_saturation import trace_hard
    from magsus.systems.radial_bearing.direct import bearing_setup

    setup = bearing_setup("sym8", 0.001, 1.0)
    hp = trace_hard(setup.M, setup.bias, setup.limits, [1.0, 0.0], np.linspace(0, 1, 11))
    assert hp.ok, hp.message


# ------------------------------------------------------------------ stereotaxis
def _random_BD(rng):
    B = 5e-3 * rng.standard_normal((3, 6))
    S = rng.standard_normal((6, 3, 3))
    S = 0.5 * (S + np.swapaxes(S, 1, 2))
    S -= np.trace(S, axis1=1, axis2=2)[:, None, None] * np.eye(3) / 3
    D = 5e-2 * np.transpose(S, (1, 2, 0))
    f = rng.standard_normal(3)
    return B, D, f / np.linalg.norm(f)


@given(seeds, st.floats(-0.5, 0.5))
def test_no_skid_seed_moment_scaling(seed, lc):
    """Eqs. 10.8-10.14 with gamma -> c gamma: i -> i / c and alpha -> alpha / c exactly (the
    same problem in other units). Where both runs find a regular solution the currents agree
    to 1e-9 relative and the force on the aligned seed is the requested 1 N (1e-9)."""
    rng = np.random.default_rng(seed)
    B, D, f = _random_BD(rng)
    c = 10.0**lc
    r1 = sk.no_skid(B, D, 0.016, f)
    r2 = sk.no_skid(B, D, 0.016 * c, f)
    assume(r1.status == r2.status == "ok")
    assert np.abs(r2.currents * c - r1.currents).max() < 1e-9 * np.abs(r1.currents).max()
    if r1.alpha > 1e-9:
        F = sk.seed_force(B, D, 0.016, r1.currents)
        assert np.abs(F - f).max() < 1e-9


def test_no_skid_small_seed_moment_mss_point():
    """Regression (found by the property test above): the rank of G is decided on the
    row-scaled G, so a 100x smaller seed moment gives the same solution, 100x the currents
    (Table 10.2 point 3 was 'no-aligned-solution' at 1.6e-4 A m^2 before)."""
    from magsus.reference.meeker1996 import TABLE_10_2_DIRECTIONS, TABLE_10_2_POINTS_CM
    from magsus.systems.stereotaxis import load_mss, solve

    s0 = load_mss()
    s1 = s0.model_copy(update={"seed_moment": 1.6e-4})
    r0 = solve(TABLE_10_2_POINTS_CM[2], TABLE_10_2_DIRECTIONS[2], system=s0)
    r1 = solve(TABLE_10_2_POINTS_CM[2], TABLE_10_2_DIRECTIONS[2], system=s1)
    assert r0.status == r1.status == "unheld"  # Table 10.3 1.3: alpha = 0 (published 0)
    assert r0.alpha == r1.alpha == 0.0
    assert np.abs(r1.currents / 100.0 - r0.currents).max() < 1e-9 * np.abs(r0.currents).max()


# ------------------------------------------------------------------ LGMSS currents
@given(seeds, st.integers(5, 10), st.floats(-3, 3))
def test_min_inf_norm_currents_feasible_and_homogeneous(seed, n, lb):
    """The linear program for the least-max currents: K I = b (1e-9 relative), max |I| no
    larger than the minimum-2-norm solution's, and homogeneous in b (I(c b) = c I(b) in
    max-norm, 1e-7 relative)."""
    from magsus.systems.planar_array import min_inf_norm_currents, solve_currents

    rng = np.random.default_rng(seed)
    K = rng.standard_normal((5, n))
    b = rng.standard_normal(5)
    I, _ = min_inf_norm_currents(K, b)
    assert np.abs(K @ I - b).max() < 1e-9 * np.abs(b).max()
    assert np.abs(I).max() <= np.abs(solve_currents(K, b)).max() * (1 + 1e-9)
    c = 10.0**lb
    Ic, _ = min_inf_norm_currents(K, c * b)
    assert np.abs(Ic).max() == pytest.approx(c * np.abs(I).max(), rel=1e-7)


def test_min_inf_norm_currents_small_coefficients():
    """Regression: K ~ 1e-6 (T per A rather than per I_max) used to pass HiGHS' absolute
    feasibility tolerance with K I != b by 4e-4 relative."""
    from magsus.systems.planar_array import min_inf_norm_currents

    rng = np.random.default_rng(195)
    K = 1e-6 * rng.standard_normal((5, 8))
    b = 10 * rng.standard_normal(5)
    I, _ = min_inf_norm_currents(K, b)
    assert np.abs(K @ I - b).max() < 1e-9 * np.abs(b).max()


def test_lgmss_equilibrium_carries_the_weight_of_the_configured_core():
    """Regression: the equilibrium used the paper's B_xz = 0.096 T/m for any core; eq. 52 of
    the configured core now sets it, so the vertical force carries the core's weight."""
    from magsus.systems.planar_array import CoreParameters, analyze, body_frame
    from magsus.systems.planar_array.schema import load_lgmss

    s = load_lgmss("lgmss-6coil")
    s2 = s.model_copy(update={"core": s.core.model_copy(update={"mass": 2 * s.core.mass})})
    res = analyze(s2, "geometry")
    core = CoreParameters.from_system(s2)
    _, g, _ = body_frame(res.coefficients, 0.0)
    fz = core.moment * np.einsum("n,nij->ij", res.equilibrium.currents, g[0])[2, 0]
    assert fz == pytest.approx(core.mass * 9.81, rel=1e-3)


# ------------------------------------------------------------------ field engine
@settings(max_examples=12)
@given(seeds, st.floats(-3, 3))
def test_field_tensors_scale_and_translation(seed, ls):
    """Biot-Savart per ampere-turn: scaling every length by s gives B/s, grad/s^2,
    hess/s^3; translating coil and point together changes nothing. 1e-7 relative to each
    tensor's largest entry (the engine's stated accuracy is 1e-9 for gradients)."""
    from magsus.fields import field_tensors
    from magsus.geometry import Coil

    rng = np.random.default_rng(seed)
    ri = rng.uniform(0.02, 0.5)
    ro = ri + rng.uniform(0.01, 0.5)
    h = rng.uniform(0.01, 1.0)
    ax = rng.standard_normal(3)
    pos = rng.uniform(-1, 1, 3)
    L = np.hypot(ro, h / 2)
    d = rng.standard_normal(3)
    p = pos + d / np.linalg.norm(d) * L * rng.uniform(0.3, 3.0)
    rel = p - pos
    u = rel @ (ax / np.linalg.norm(ax))
    rho = np.linalg.norm(rel - u * ax / np.linalg.norm(ax))
    assume(not (ri * 0.98 <= rho <= ro * 1.02 and abs(u) <= 0.51 * h))  # outside winding
    s = 10.0**ls
    t = rng.uniform(-5, 5, 3)
    a = field_tensors(Coil(ri, ro, h, tuple(pos), tuple(ax)), p)
    b = field_tensors(Coil(s * ri, s * ro, s * h, tuple(s * pos), tuple(ax)), s * p)
    c = field_tensors(Coil(ri, ro, h, tuple(pos + t), tuple(ax)), p + t)
    for x, y, z, pw in (
        (a.B, b.B, c.B, 1),
        (a.grad, b.grad, c.grad, 2),
        (a.hess, b.hess, c.hess, 3),
    ):
        sc = np.abs(x).max()
        assert np.abs(y * s**pw - x).max() <= 1e-7 * sc
        assert np.abs(z - x).max() <= 1e-7 * sc


# ------------------------------------------------------------------ rotor equilibria
@pytest.fixture(scope="module")
def two_magnet():
    from magsus.systems.rotor import design as d
    from magsus.systems.rotor import dynamics as dy
    from magsus.systems.rotor.models import Bearing
    from magsus.systems.rotor.schema import load_rotor_system

    s = load_rotor_system("two-magnet")
    p = Bearing.from_system(s)
    g = dy.design_controller(
        p, d.poles_from_pairs(s.control.poles), direction_y=s.control.input_direction_y
    ).gains
    return p.with_gains(g)


@settings(max_examples=10)
@given(st.floats(0.0, 40000.0))
def test_rotor_equilibria_are_zeros_of_the_vector_field(two_magnet, rpm):
    """Every equilibrium returned at any speed is a zero of the closed-loop right-hand side
    (eqs 1, 2, 5-9, 21): |dX/dt| < 1e-7 in every component (accelerations in m/s^2 against
    g = 9.81, current rates in A/s), and lies inside the clearance."""
    from magsus.systems.rotor import dynamics as dy

    eqs = dy.equilibria(two_magnet, rpm)
    assert eqs
    for e in eqs:
        assert np.abs(two_magnet.rhs(e.state, rpm)).max() < 1e-7
        assert abs(e.state[1]) < two_magnet.clearance
