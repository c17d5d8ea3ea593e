"""Direct-optimal current law by KKT continuation (Meeker 1996, ch 7, sections 9.1-9.2)."""

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize

from magsus.actuators.circuit import symmetric_radial_bearing
from magsus.actuators.electrical import minimum_bias_magnitude
from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.direct import one_dof_exact, scaled_solution, solve_direct, trace_rays
from magsus.inverse.direct_bias import bias_direction_search, slew_gain, slew_matrix
from magsus.inverse.direct_problem import kkt_residual, ray_directions, reduced_curvature
from magsus.reference import meeker1996 as pub
from tests.inverse.helpers import IO3, M3

M8 = symmetric_radial_bearing(8).M()
NSNS = (-1.0) ** np.arange(8)
NNSS = np.array([1, 1, -1, -1, 1, 1, -1, -1.0])
IO = pub.SEC_9_2_BIAS * NSNS
ONE_DOF = np.diag([1.0, -1.0])[None]
IO8 = 0.5 * NSNS


@pytest.fixture(scope="module")
def path8():
    return trace_rays(M8, IO, ray_directions(40), np.linspace(0, 1, 51))


# ------------------------------------------------------------------ 1-dof example, sec 7.2
def test_one_dof_matches_closed_form():
    """Continuation of eq. 7.15 equals the closed-form root of eq. 7.12 to 1e-10."""
    for c in pub.SEC_7_2_BIAS_LEVELS:
        p = trace_rays(ONE_DOF, [c, c], [[1.0], [-1.0]], np.linspace(0, 1, 41))
        assert p.ok
        for r, sgn in enumerate((1, -1)):
            ex = one_dof_exact(sgn * p.s, c)
            assert np.abs(p.currents[r] - ex).max() < 1e-10


def test_one_dof_converges_to_eq_1_9():
    """Sec 7.2 / eq. 1.9: as c -> 0, i1 -> sqrt(f) for f >= 0 and 0 for f < 0 (at c = 0.05).

    The deviation is largest at f = 0 where i1 = c; it must stay below c + 1e-12 everywhere and
    shrink with c; at c = 0.05 it is below 0.002 for f >= 0.25, and for f <= -0.25 the pulling
    coil carries less than 0.6 c (i1 = c / (1 + lambda) with lambda -> 1).
    """
    f = np.linspace(-1, 1, 201)
    errs = []
    for c in pub.SEC_7_2_BIAS_LEVELS:
        i1, _ = solve_direct(ONE_DOF, [c, c], f[:, None])
        i1 = i1[:, 0]
        target = np.sqrt(np.clip(f, 0, None))
        errs.append(np.abs(i1 - target).max())
        if c == 0.05:
            assert np.abs(i1 - target).max() <= c + 1e-12
            assert np.abs(i1 - target)[f >= 0.25].max() < 2e-3
            assert np.all((i1[f <= -0.25] > 0) & (i1[f <= -0.25] < 0.6 * c))
            assert abs(i1[100] - c) < 1e-14  # f = 0: the bias
    assert all(a > b for a, b in zip(errs, errs[1:]))  # decreasing with c


# ------------------------------------------------------------- 8-pole bearing, sec 9.2
def test_kkt_satisfied_everywhere(path8):
    """Every stored point of the 40-ray continuation satisfies eq. 7.5 to 1e-8 and is a strict
    local minimum (positive reduced Hessian)."""
    assert path8.ok
    f = path8.forces
    R = kkt_residual(M8, IO, np.eye(8), path8.currents, path8.multipliers, f)
    assert np.abs(R).max() < 1e-8
    assert np.nanmax(path8.residual) < 1e-8
    assert (
        reduced_curvature(M8, np.eye(8), path8.currents[:, ::5], path8.multipliers[:, ::5]).min()
        > 0
    )


@pytest.mark.filterwarnings("ignore:delta_grad == 0.0")
def test_no_optimizer_finds_lower_cost():
    """At 20 random forces, SLSQP and trust-constr from 4 starts each find no lower cost."""
    from scipy.optimize import NonlinearConstraint

    gen = np.random.default_rng(3)
    F = gen.uniform(-1, 1, (20, 2))
    F *= (gen.uniform(0.05, 1.0, 20) / np.linalg.norm(F, axis=1))[:, None]
    I, L = solve_direct(M8, IO, F)
    compared = 0
    for f, i, lam in zip(F, I, L):
        cost = np.sum((i - IO) ** 2)
        con = NonlinearConstraint(
            lambda x: np.einsum("a,jab,b->j", x, M8, x),
            f,
            f,
            jac=lambda x: 2 * np.einsum("jab,b->ja", M8, x),
        )
        for st_ in range(4):
            x0 = IO if st_ == 0 else IO + gen.normal(0, 0.5, 8)
            for meth in ("SLSQP", "trust-constr"):
                opts = (
                    {"ftol": 1e-12, "maxiter": 500}
                    if meth == "SLSQP"
                    else {"gtol": 1e-10, "xtol": 1e-12, "maxiter": 2000}
                )
                r = minimize(
                    lambda x: np.sum((x - IO) ** 2),
                    x0,
                    method=meth,
                    jac=lambda x: 2 * (x - IO),
                    constraints=[con],
                    options=opts,
                )
                viol = np.abs(np.einsum("a,jab,b->j", r.x, M8, r.x) - f).max()
                if viol < 1e-6:
                    # a constraint violation viol can lower the cost by about |lambda| viol
                    slack = 1e-9 + 10 * viol * max(1.0, np.abs(lam).max())
                    assert r.fun >= cost - slack, (f, meth, r.fun, cost)
                    compared += 1
    assert compared >= 40  # at least two feasible independent runs per force


def test_forces_reproduced(path8):
    got = np.einsum("mpa,jab,mpb->mpj", path8.currents, M8, path8.currents)
    assert np.abs(got - path8.forces).max() < 1e-10


def test_bias_at_zero_force(path8):
    assert np.all(path8.currents[:, 0] == IO)
    assert np.all(path8.multipliers[:, 0] == 0)


# ------------------------------------------------------------- scaling law, sec 7.2.1
@given(c=st.floats(0.05, 3.0), th=st.floats(0, 2 * np.pi))
def test_scaling_law_property(c, th):
    """i[c i_o, f] = c i[i_o, f / c^2] (eq. 7.17) for random c and directions."""
    d = [[np.cos(th), np.sin(th)]]
    s = np.linspace(0, 1.0, 6)
    ref = trace_rays(M8, NSNS, d, s / c**2)
    direct = trace_rays(M8, c * NSNS, d, s)
    sc = scaled_solution(ref, c)
    assert np.allclose(sc.s, direct.s, rtol=1e-12, atol=1e-15)
    assert np.abs(sc.currents - direct.currents).max() < 1e-9 * max(1.0, c)


# ------------------------------------------------------------- choice of i_o, sec 9.1
def test_slew_matrix_matches_continuation():
    """di/df at f = 0 (eq. 9.6 with the factor 1/2 of eq. 7.6) equals the continuation slope."""
    h = 1e-6
    for d in ([1.0, 0.0], [0.3, -0.7]):
        d = np.asarray(d) / np.linalg.norm(d)
        p = trace_rays(M8, IO, [d], [h, 2 * h])
        slope = (-3 * p.currents[0, 0] + 4 * p.currents[0, 1] - p.currents[0, 2]) / (2 * h)
        assert np.abs(slope - slew_matrix(M8, IO) @ d).max() < 1e-6


def test_nsns_nnss_slew_and_search():
    """Eq. 9.9: NSNS and NNSS give the same worst slew; the search finds nothing better."""
    gn = slew_gain(M8, NSNS / np.sqrt(8))
    gs = slew_gain(M8, NNSS / np.sqrt(8))
    assert abs(gn - np.sqrt(2)) < 1e-12 and abs(gs - np.sqrt(2)) < 1e-12
    u, smin, g = bias_direction_search(M8, starts=6)
    assert g >= gn - 1e-6
    assert np.abs(np.einsum("a,jab,b->j", u, M8, u)).max() < 1e-8


def test_bias_magnitude_consistent_with_electrical():
    """c of eq. 9.11 (helper D, with the factor 1/2) equals dfdt sigma_max(L) gain / v_o."""
    act = symmetric_radial_bearing(8)
    L = act.inductance()
    bm = minimum_bias_magnitude(M8, NSNS, L, 10.0, 3.0)
    assert (
        abs(
            bm.c
            - 3.0 * np.linalg.svd(L, compute_uv=False)[0] * slew_gain(M8, NSNS / np.sqrt(8)) / 10.0
        )
        < 1e-12
    )


# ------------------------------------------------------------------ failure reporting
def test_singular_kkt_reported():
    """A random 3-coil actuator whose optimal branch ends (KKT matrix of eq. 7.6 singular)."""
    M, io = M3, IO3
    p = trace_rays(M, io, [[1.0, 0.0], [0.0, 1.0]], np.linspace(0, 2, 21))
    assert p.status == ("singular", "ok")
    assert "0.502" in p.message[0] and "singular" in p.message[0]
    assert np.isnan(p.currents[0, -1]).all() and np.isfinite(p.currents[1]).all()
    with pytest.raises(InfeasibleError, match="continuation"):
        solve_direct(M, io, [[2.0, 0.0]])


def test_bad_input():
    with pytest.raises(InfeasibleError, match="force"):
        trace_rays(M8, np.ones(8) + np.eye(8)[0], [[1, 0]], [1.0])
    with pytest.raises(InfeasibleError, match="rank"):
        trace_rays(M8, np.ones(8), [[1, 0]], [1.0])
    with pytest.raises(ConfigError):
        trace_rays(M8, IO, [[1, 0, 0]], [1.0])
    with pytest.raises(ConfigError):
        trace_rays(M8, IO, [[1, 0]], [1.0, 0.5])
    with pytest.raises(ConfigError):
        trace_rays(M8, IO[:5], [[1, 0]], [1.0])
    with pytest.raises(ConfigError):
        trace_rays(M8, IO, [[0, 0]], [1.0])


# ------------------------------------------------------------ random actuators, weights
@given(seed=st.integers(0, 10_000))
@example(seed=129)  # a ray whose path jumped over a singular point before det-sign monitoring
def test_random_actuator_points_are_kkt_minima(seed):
    """Property: on random 4-coil, 2-force actuators every stored continuation point satisfies
    eq. 7.5 to 1e-8 and the second-order condition, or the ray is reported singular and
    stops (NaN afterwards)."""
    from magsus.inverse.realizability import newton_bias_vector

    gen = np.random.default_rng(seed)
    A = gen.normal(size=(2, 4, 4))
    M = A + np.swapaxes(A, 1, 2)
    io, res, _ = newton_bias_vector(M, gen.normal(size=4))
    H = np.einsum("a,jab->jb", io, M)
    if res > 1e-12 or np.linalg.svd(H, compute_uv=False)[-1] < 1e-2:
        return  # no usable bias vector for this draw
    p = trace_rays(M, io, ray_directions(6), np.linspace(0, 1, 11))
    for r in range(6):
        good = np.isfinite(p.currents[r, :, 0])
        if p.status[r] == "ok":
            assert good.all()
        else:
            assert "singular" in p.message[r] or "Newton" in p.message[r]
        R = kkt_residual(
            M, io, np.eye(4), p.currents[r, good], p.multipliers[r, good], p.forces[r, good]
        )
        assert np.abs(R).max() < 1e-8
        if p.status[r] == "ok":
            assert (
                reduced_curvature(M, np.eye(4), p.currents[r, good], p.multipliers[r, good]).min()
                > 0
            )


def test_weighted_cost_matches_slsqp():
    """A non-identity weight Q (eq. 7.1) is honoured: the continuation matches SLSQP."""
    Q = np.diag(np.linspace(0.5, 2.0, 8))
    f = np.array([0.4, -0.3])
    i, _ = solve_direct(M8, IO, f[None], Q)
    from magsus.inverse.saturation_slsqp import direct_slsqp

    x, cost, _ = direct_slsqp(M8, IO, f, Q, starts=3)
    d = i[0] - IO
    assert abs(cost - d @ Q @ d) < 1e-8
    assert np.abs(x - i[0]).max() < 1e-5


# ------------------------------------------------------------ units and scales (eq. 7.17)
exponents = st.floats(-6.0, 6.0)


def _force(th, r):
    return r * np.array([np.cos(th), np.sin(th)])


@settings(max_examples=25, deadline=None)
@given(th=st.floats(0, 2 * np.pi), r=st.floats(0.02, 0.6), a=exponents)
@example(th=0.588, r=0.36, a=5.0)  # Q = 1e5 I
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
@example(th=0.588, r=0.36, a=-5.0)  # M -> 1e-5 M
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
@example(th=0.588, r=0.36, a=-4.5229)  # i_o -> 3e-5 i_o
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


def test_extreme_scales_give_the_unscaled_currents():
    """A weight Q = 1e5 I, a force unit of 1e-5 (M and f scaled together) and a bias 3e-5 i_o
    (f scaled by its square, eq. 7.17) give the unscaled currents to 1e-9: the continuation's
    tolerances and its KKT singularity test are relative to the problem's own scales."""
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


@settings(max_examples=20, deadline=None)
@given(a=exponents, b=exponents)
@example(a=0.0, b=0.0)  # M and i_o as they are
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
