"""Load capacity of a bias linearization (Meeker 1996, eqs. 8.17-8.24, GetMaxB/Rule of
App. A.2.1), checked on the two W printed in the dissertation."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.bias import bias_residual, change_frame, find_W
from magsus.inverse.capacity import (
    flux_coefficients,
    load_capacity,
    load_capacity_vs_direction,
    normalize_bias,
    optimal_bias_ratio,
    peak_flux,
    rule_search,
)
from magsus.reference import meeker1996 as pub
from magsus.systems.radial_bearing import sym8_model


@pytest.fixture(scope="module")
def model():
    return sym8_model(pub.APP_A_1_BACK_IRON_WIDTH, pub.APP_A_1_JOURNAL_WIDTH)


def test_sample_run_case11_f_max(model):
    """App. A.2.5: the printed W of case 11 gives f_max = 0.290706 (tolerance 1e-4; the W is
    printed to 6 decimals, which alone moves f_max by ~1e-5)."""
    W = pub.APP_A_2_5_W
    assert bias_residual(W, model.M) < 2e-6  # a solution to the printed precision
    lc = load_capacity(model.stator, W)
    assert lc.f_max == pytest.approx(pub.APP_A_2_5_F_MAX, abs=1e-4)


def test_appendix_b_case2_f_max(model):
    """App. B.2: the W of the one-pole failure case gives f_max = 0.554178 (tolerance 1e-4)
    with the half-width back iron.

    The text says this W "has no component along {1, ..., 1}": true of its bias column only
    (sum 0 to the printed digits); its control columns sum to 0.1219 and -0.2943, and no
    change of those along (1..1) is possible without breaking eq. 6.11 (coils 1 and 5 off).
    So the ring carries no bias flux but some control flux.
    """
    W = pub.APP_B_2_W
    assert bias_residual(W, model.M) < 2e-6
    assert W[:, 0].sum() == pytest.approx(0.0, abs=1e-6)
    assert W[:, 1].sum() == pytest.approx(0.12192, abs=1e-5)
    assert W[:, 2].sum() == pytest.approx(-0.294344, abs=1e-5)
    lc = load_capacity(model.stator, W)
    assert lc.f_max == pytest.approx(pub.APP_B_2_F_MAX, abs=1e-4)


def test_full_width_back_iron_gives_other_value(model):
    """The published numbers need the half-width back iron: full width changes f_max."""
    full = sym8_model(1.0, 1.0)
    assert load_capacity(full.stator, pub.APP_A_2_5_W).f_max > 0.3


@pytest.mark.parametrize("W", [pub.APP_A_2_5_W, pub.APP_B_2_W])
def test_published_W_are_normalized_like_findw(model, W):
    """findw.c prints W so that i_o = 1 is optimal at f = f_max: zeta* = 1/sqrt(f_max)."""
    lc = load_capacity(model.stator, W)
    assert lc.zeta * np.sqrt(lc.f_max) == pytest.approx(1.0, abs=2e-3)
    assert np.allclose(lc.W_normalized, W, atol=5e-3)


@pytest.mark.parametrize("W", [pub.APP_A_2_5_W, pub.APP_B_2_W])
def test_exact_zeta_beats_rule_and_grid(model, W):
    """The exact minimum over zeta is no worse than the C routine Rule's search and a dense
    grid, and agrees with both to 1e-6."""
    z, b = optimal_bias_ratio(model.stator, W)
    zr, br = rule_search(model.stator, W)
    grid = np.linspace(0.3 * z, 3 * z, 20001)
    bg = peak_flux(model.stator, np.broadcast_to(W, (grid.size, 8, 3)), grid)
    assert b <= br + 1e-12 and b <= bg.min() + 1e-12
    # Rule's 40 reductions of the bracket by 0.85 leave it ~0.15 % wide: b within 1e-4
    assert br == pytest.approx(b, rel=1e-4)
    assert bg.min() == pytest.approx(b, rel=5e-6)  # grid step 1.4e-4 zeta at a kink


def test_rule_search_reproduces_printed_digits(model):
    """With findw.c's own zeta search the printed W of case 11 gives the printed
    f_max = 0.290706 to 5e-6 (the exact optimum over zeta is 0.290717: Rule stops short)."""
    _, br = rule_search(model.stator, pub.APP_A_2_5_W)
    assert 1 / br**2 == pytest.approx(pub.APP_A_2_5_F_MAX, abs=5e-6)
    lc = load_capacity(model.stator, pub.APP_A_2_5_W)
    assert lc.f_max >= 1 / br**2


@pytest.mark.parametrize("W", [pub.APP_A_2_5_W, pub.APP_B_2_W])
def test_getmaxb_is_exact_over_theta(model, W):
    """GetMaxB's closed form equals the maximum over densely sampled Theta (eq. 8.22)."""
    zeta = 1.3
    th = np.linspace(0, 2 * np.pi, 200001)
    a, c, d = flux_coefficients(model.stator, W)
    b = zeta * a[None] + (np.cos(th)[:, None] * c + np.sin(th)[:, None] * d) / zeta
    assert np.abs(b).max() == pytest.approx(float(peak_flux(model.stator, W, zeta)), rel=1e-9)


def test_polar_curve_minimum_is_f_max(model):
    W = pub.APP_A_2_5_W
    lc = load_capacity(model.stator, W)
    th = np.linspace(0, 2 * np.pi, 20001)
    f = load_capacity_vs_direction(model.stator, W, th)
    assert f.min() == pytest.approx(lc.f_max, rel=1e-6)
    assert f.min() >= lc.f_max * (1 - 1e-12)


@given(st.floats(0.2, 5.0))
def test_scale_freedom_leaves_f_max(s):
    """W diag(s, 1/s, 1/s) solves eq. 6.11 too and has the same f_max (section 8.4)."""
    from magsus.inverse.bias import solve_newton

    m = sym8_model()
    K = np.eye(8)[:, [1, 3, 4, 6, 7]]
    Mr = np.einsum("am,jab,bp->jmp", K, m.M, K)
    W = K @ solve_newton(Mr, W0=pub.APP_A_2_5_W[[1, 3, 4, 6, 7]]).W  # exact solution
    Ws = normalize_bias(W, s)
    assert bias_residual(W, m.M) < 1e-11 and bias_residual(Ws, m.M) < 1e-10
    assert load_capacity(m.stator, Ws).f_max == pytest.approx(
        load_capacity(m.stator, W).f_max, rel=1e-10
    )


@settings(max_examples=15)
@given(st.floats(0.0, 2 * np.pi), st.booleans(), st.floats(0.1, 10.0))
def test_load_capacity_invariant_under_force_frame_and_bias_scale(phi, reflect, s):
    """Eq. 8.22 takes the worst case over all directions Theta, so f_max of W is unchanged by
    rotating or reflecting the force frame (eqs. 6.13-6.14) and by the scale freedom
    W diag(s, 1/s, 1/s); 1e-9 relative."""
    mdl = sym8_model()
    W = find_W(mdl.M, rng=3).W
    rot = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
    T = rot @ (np.diag([1.0, -1.0]) if reflect else np.eye(2))
    W2 = change_frame(W, T)
    W2[:, 0] *= s
    W2[:, 1:] /= s
    f1 = load_capacity(mdl.stator, W).f_max
    f2 = load_capacity(mdl.stator, W2).f_max
    assert f2 == pytest.approx(f1, rel=1e-9)


@given(st.integers(0, 2**31 - 1))
def test_min_over_zeta_random(seed):
    """For random W the exact optimum is below b_max at any sampled zeta."""
    m = sym8_model()
    W = np.random.default_rng(seed).standard_normal((8, 3))
    z, b = optimal_bias_ratio(m.stator, W)
    zs = np.geomspace(z / 10, z * 10, 801)
    bz = peak_flux(m.stator, np.broadcast_to(W, (zs.size, 8, 3)), zs)
    assert b <= bz.min() * (1 + 1e-12)
    assert float(peak_flux(m.stator, W, z)) == pytest.approx(b, rel=1e-12)


@settings(max_examples=10)
@given(seed=st.integers(0, 2**31 - 1))
def test_load_capacity_equals_brute_force_over_direction_and_bias_ratio(seed):
    """Eqs 8.19-8.23 for random feasible W of random failure maps of the 8-pole bearing:
    the exact f_max = (1/min_zeta max_Theta max_r |b_r|)^2 equals a brute-force evaluation
    (3601 directions, bounded Brent over log zeta) to 1e-5 rel and is never above it by more
    than 1e-12 (the sampled max over Theta can only underestimate the peak); observed
    1e-8 .. 3e-7 below.  The optimal bias ratio agrees to 1e-3."""
    from scipy.optimize import minimize_scalar

    from magsus.inverse.bias import solve_newton

    mdl = sym8_model()
    rng = np.random.default_rng(seed)
    act = rng.random(8) > 0.3
    act[:3] = True
    K = np.eye(8)[:, act]
    r = solve_newton(np.einsum("am,jab,bp->jmp", K, mdl.M, K), rng=rng)
    if not r.converged:
        return
    W = K @ r.W
    Vs = np.asarray(mdl.stator.Vs)
    a, c, d = Vs @ W[:, 0], Vs @ W[:, 1], Vs @ W[:, 2]
    th = np.linspace(0, 2 * np.pi, 3601)[:, None]
    ctd = np.cos(th) * c + np.sin(th) * d

    def peak(lz):
        return np.max(np.abs(np.exp(lz) * a + ctd / np.exp(lz)))

    res = minimize_scalar(
        peak, bounds=(np.log(1e-3), np.log(1e3)), method="bounded", options={"xatol": 1e-10}
    )
    brute = 1.0 / res.fun**2
    lc = load_capacity(mdl.stator, W)
    assert lc.f_max <= brute * (1 + 1e-12)
    assert lc.f_max == pytest.approx(brute, rel=1e-5)
    assert lc.zeta == pytest.approx(np.exp(res.x), rel=1e-3)


def test_stack_of_W(model):
    Ws = np.stack([pub.APP_A_2_5_W, pub.APP_B_2_W])
    z, b = optimal_bias_ratio(model.stator, Ws)
    assert z.shape == (2,)
    assert 1 / b[1] ** 2 == pytest.approx(pub.APP_B_2_F_MAX, abs=1e-4)


def test_bad_input(model):
    W = pub.APP_A_2_5_W.copy()
    W[:, 0] = 0
    with pytest.raises(InfeasibleError):
        load_capacity(model.stator, W)
    with pytest.raises(ConfigError):
        load_capacity(model.stator, np.ones((7, 3)))
    with pytest.raises(ConfigError):
        peak_flux(model.stator, pub.APP_A_2_5_W, -1.0)
    with pytest.raises(ConfigError):
        load_capacity(model.stator, pub.APP_A_2_5_W, b_sat=0)


def test_nan_limits_are_refused():
    """b_sat = nan and zeta = nan are refused as not positive and finite (a '<= 0' check
    alone lets NaN through to f_max = nan)."""
    m = sym8_model()
    W = np.ones((8, 3))
    with pytest.raises(ConfigError, match="b_sat must be a positive, finite"):
        load_capacity(m.stator, W, b_sat=float("nan"))
    with pytest.raises(ConfigError, match="zeta must be positive and finite"):
        peak_flux(m.stator, W, float("nan"))
