"""Inverse math of the stereotaxis seed (Meeker 1996, ch 4 and ch 10) on synthetic B, D.

The B and D matrices here are random but physical: each coil's field gradient is a
symmetric, traceless 3x3 matrix (a source-free field).  Tolerances are stated per test.
"""

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as hs

from magsus.errors import ConfigError
from magsus.inverse import skid as st
from magsus.inverse.limited_skid import limited_skid
from magsus.inverse.skid_map import skid_map
from magsus.inverse.unlimited_skid import (
    unlimited_skid,
    unlimited_skid_batch,
    unlimited_skid_sphere,
)

GAMMA = 0.016  # A m^2, the MSS seed


def random_BD(seed, scale_b=5e-3, scale_d=5e-2):
    """Random B (3, 6) T/A and D (3, 3, 6) T/(A m) with symmetric traceless gradients."""
    rng = np.random.default_rng(seed)
    B = scale_b * rng.standard_normal((3, 6))
    S = rng.standard_normal((6, 3, 3))
    S = 0.5 * (S + np.swapaxes(S, 1, 2))
    S -= np.trace(S, axis1=1, axis2=2)[:, None, None] * np.eye(3) / 3
    D = scale_d * np.transpose(S, (1, 2, 0))  # D[j, k, c] = dB_k/dx_j, symmetric in j,k
    f = rng.standard_normal(3)
    return B, D, f / np.linalg.norm(f)


def aligned_force(B, D, i):
    """Force on a seed that has turned to align with b = B i (eqs 4.8, 4.10)."""
    return st.seed_force(B, D, GAMMA, i)


seeds = hs.integers(0, 2**31 - 1)


# ---------------------------------------------------------------------------------------
# no skid (eqs 10.5-10.16)
# ---------------------------------------------------------------------------------------


@settings(max_examples=60)
@given(seed=seeds, amin=hs.floats(0.05, 20.0))
def test_no_skid_force_and_orientation(seed, amin):
    """Property (eq 10.8): on an aligned seed the currents give exactly the unit force, and
    the stable orientation m || b is anti-parallel to f_d (no skid); tolerance 1e-9 rel."""
    B, D, f = random_BD(seed)
    r = st.no_skid(B, D, GAMMA, f, alpha_min=amin)
    if r.status == st.STATUS_NONE:  # a rank-deficient draw: nothing to check here
        return
    i = r.currents
    F = aligned_force(B, D, i)
    assert np.allclose(F, f, rtol=0, atol=1e-9), F
    b = B @ i
    assert np.allclose(b, -r.alpha * f, atol=1e-9 * np.linalg.norm(b))
    assert r.alpha >= amin - 1e-12
    assert np.allclose(r.field_direction, -f, atol=1e-9)
    assert r.skid_angle_deg == pytest.approx(0.0, abs=1e-9)


@settings(max_examples=30)
@given(seed=seeds)
@example(seed=442)
def test_alpha_opt_minimises_cost(seed):
    """Eq 10.13: alpha_opt minimises i'i along the line of solutions i = G^-1 d[alpha]."""
    B, D, f = random_BD(seed)
    r = st.no_skid_batch(B[None], D[None], GAMMA, f[None], alpha_min=0.0)
    # a draw with sigma_min/sigma_max below the rank tolerance (e.g. seed 442: 9e-5) takes the
    # rank-5 route, where alpha comes from eq 10.15 instead (test_rank5_alpha_from_eq_10_15)
    assume(int(r.rank[0]) == 6)
    ao = float(r.alpha_opt[0])
    G = st.g_matrix(B, D, GAMMA, f)

    def cost(a):
        i = np.linalg.solve(G, np.r_[f, -a * f])
        return i @ i

    c0 = cost(ao)
    for da in (1e-3, -1e-3, 0.5, -0.5):
        assert cost(ao + da) >= c0 * (1 - 1e-12)
    # eq 10.13 written with the SVD of G agrees with the normal-equation form used
    U, s, Vh = np.linalg.svd(G)
    a = np.r_[f, 0, 0, 0]
    c = np.r_[0, 0, 0, f]
    W = U @ np.diag(s**-2.0) @ U.T
    # round-off of the two forms grows like cond(G)^2 * eps
    tol = max(1e-9, 1e-15 * (s[0] / s[-1]) ** 2)
    assert ao == pytest.approx(-(a @ W @ (-c)) / (c @ W @ c), rel=tol)


@given(seeds, hs.floats(-0.5, 0.5))
def test_no_skid_seed_moment_scaling(seed, lc):
    """Eqs. 10.8-10.14 with gamma -> c gamma: i -> i / c and alpha -> alpha / c exactly (the
    same problem in other units). Where both runs find a regular solution the currents agree
    to 1e-9 relative and the force on the aligned seed is the requested 1 N (1e-9)."""
    B, D, f = random_BD(seed)
    c = 10.0**lc
    r1 = st.no_skid(B, D, 0.016, f)
    r2 = st.no_skid(B, D, 0.016 * c, f)
    assume(r1.status == r2.status == "ok")
    assert np.abs(r2.currents * c - r1.currents).max() < 1e-9 * np.abs(r1.currents).max()
    if r1.alpha > 1e-9:
        F = st.seed_force(B, D, 0.016, r1.currents)
        assert np.abs(F - f).max() < 1e-9


def test_alpha_min_is_imposed():
    """Eq 10.14: alpha = max(alpha_opt, alpha_min)."""
    for seed in range(40):
        B, D, f = random_BD(seed)
        r = st.no_skid(B, D, GAMMA, f, alpha_min=0.0)
        if r.alpha_opt < 0:
            assert r.alpha == 0.0
            r2 = st.no_skid(B, D, GAMMA, f, alpha_min=2.0)
            assert r2.alpha == 2.0
            return
    pytest.fail("no draw with negative alpha_opt")


def test_batch_matches_single_and_shapes():
    Bs, Ds, Fs = zip(*(random_BD(s) for s in range(12)))
    Bs, Ds, Fs = (
        np.array(Bs).reshape(3, 4, 3, 6),
        np.array(Ds).reshape(3, 4, 3, 3, 6),
        np.array(Fs).reshape(3, 4, 3),
    )
    r = st.no_skid_batch(Bs, Ds, GAMMA, Fs)
    assert r.currents.shape == (3, 4, 6) and r.alpha.shape == (3, 4)
    one = st.no_skid(Bs[1, 2], Ds[1, 2], GAMMA, Fs[1, 2])
    assert np.allclose(one.currents, r.currents[1, 2], rtol=1e-12)


def rank5_case(seed, alpha_target=None):
    """An exactly rank-5 G built from a random one: G' = G - u u'G, so u'G' = 0.

    With u orthogonal to a = [f;0] and c = [0;f] the output d[alpha] = a - alpha c is
    realizable for every alpha (the situation of example 1.5, a symmetry singularity);
    with u = a + c/alpha_target (normalised) eq 10.15 gives alpha = alpha_target.
    Returns B', D' realising G' (force rows through a rank-1 D) and f."""
    B, D, f = random_BD(seed)
    G = st.g_matrix(B, D, GAMMA, f)
    a, c = np.r_[f, 0, 0, 0], np.r_[0, 0, 0, f]
    if alpha_target is None:
        u = np.random.default_rng(seed + 1).standard_normal(6)
        u -= (u @ a) * a + (u @ c) * c
    else:
        u = a + c / alpha_target  # u'a = 1, u'c = 1/alpha -> alpha = u'a/u'c
    u /= np.linalg.norm(u)
    Gp = G - np.outer(u, u @ G)
    m = -GAMMA * f
    Dp = np.einsum("k,jc->jkc", m / (m @ m), Gp[:3])
    Bp = Gp[3:].copy()
    assert np.allclose(st.g_matrix(Bp, Dp, GAMMA, f), Gp, atol=1e-15)
    return Bp, Dp, f


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_uniform_rank5_route(seed):
    """Eqs 10.15-10.16, d[alpha] orthogonal to the null space for all alpha (example 1.5):
    detected by the SVD rank test; alpha by eq 10.13 on the rank-5 pseudo-inverse; the
    minimum-norm currents of eq 10.16 produce the force exactly (1e-9)."""
    B, D, f = rank5_case(seed)
    G = st.g_matrix(B, D, GAMMA, f)
    s = np.linalg.svd(G, compute_uv=False)
    assert s[-1] / s[0] < 1e-13
    r = st.no_skid(B, D, GAMMA, f, alpha_min=0.01)
    assert r.status == st.STATUS_SINGULAR and r.rank == 5
    i = r.currents
    assert np.allclose(G @ i, np.r_[f, -r.alpha * f], atol=1e-9 * np.linalg.norm(G @ i))
    v = np.linalg.svd(G)[2][-1]
    assert abs(v @ i) < 1e-9 * np.linalg.norm(i)  # minimum norm: no null component
    # alpha minimises i'i over the pseudo-inverse solutions (eq 10.13 restricted)
    P = np.linalg.pinv(G, rcond=1e-10)
    cost = lambda al: np.sum((P @ np.r_[f, -al * f]) ** 2)  # noqa: E731 (a one-line function of the test)
    ao = r.alpha_opt
    assert cost(ao) <= min(cost(ao + 1e-3), cost(ao - 1e-3))
    assert r.alpha == max(ao, 0.01)


@pytest.mark.parametrize("target, status", [(-0.5, st.STATUS_NONE), (2.0, st.STATUS_SINGULAR)])
def test_rank5_alpha_from_eq_10_15(target, status):
    """Eq 10.15: alpha = u'[f;0]/u'[0;f].  Negative: reported as no aligned solution with
    that alpha (currents NaN, never a meaningless number); positive: solved by eq 10.16."""
    B, D, f = rank5_case(4, alpha_target=target)
    r = st.no_skid(B, D, GAMMA, f)
    assert r.status == status
    assert r.alpha == pytest.approx(target, rel=1e-8)
    if status == st.STATUS_NONE:
        assert np.all(np.isnan(r.currents))
        assert "no properly aligned solution" in r.reason
    else:
        G = st.g_matrix(B, D, GAMMA, f)
        assert np.allclose(G @ r.currents, np.r_[f, -target * f], atol=1e-9 * target)


# ---------------------------------------------------------------------------------------
# limited skid (eqs 10.17-10.24)
# ---------------------------------------------------------------------------------------


@settings(max_examples=40)
@given(seed=seeds, e1=hs.floats(-0.5, 0.5), e2=hs.floats(-0.5, 0.5))
def test_skid_frame_and_direction(seed, e1, e2):
    """Eqs 10.18-10.21: T is orthonormal with second row f_d; f_hat is a unit vector at
    angle arccos(cos e1 cos e2) from f_d."""
    _, _, f = random_BD(seed)
    T = st.skid_frame(f)
    assert np.allclose(T @ T.T, np.eye(3), atol=1e-12)
    assert np.allclose(T[1], f)
    assert np.linalg.det(T) == pytest.approx(1.0, abs=1e-12) or np.linalg.det(T) == pytest.approx(
        -1.0, abs=1e-12
    )
    fh = st.skid_direction(f, e1, e2)
    assert np.linalg.norm(fh) == pytest.approx(1.0, abs=1e-12)
    assert fh @ f == pytest.approx(np.cos(e1) * np.cos(e2), abs=1e-12)


@settings(max_examples=15)
@given(seed=seeds, amin=hs.floats(0.05, 5.0))
def test_limited_skid_constraints(seed, amin):
    """Property: the limited-skid currents give the unit force on the aligned seed (1e-9),
    the seed's stable orientation is the promised f_hat inside the cone (the true angle
    arccos(cos eps1 cos eps2), which is the angle reported), and it costs no more than the
    no-skid solution (the cone contains eps = 0); with cone="disc" the eq 10.24 disc holds,
    and the disc (inside the cone) never gives a cheaper solution than the cone."""
    B, D, f = random_BD(seed)
    r = limited_skid(B, D, GAMMA, f, eps_max_deg=15.0, alpha_min=amin, grid_step_deg=1.0)
    assert r.status != st.STATUS_NONE
    e1, e2 = np.radians(r.eps_deg)
    true = np.degrees(np.arccos(np.cos(e1) * np.cos(e2)))
    assert true <= 15.0 + 1e-9 and abs(r.skid_angle_deg - true) < 1e-6
    rd = limited_skid(
        B, D, GAMMA, f, eps_max_deg=15.0, alpha_min=amin, grid_step_deg=1.0, cone="disc"
    )
    d1, d2 = np.radians(rd.eps_deg)
    assert d1**2 + d2**2 <= np.radians(15.0) ** 2 * (1 + 1e-9)
    assert r.cost <= rd.cost * (1 + 1e-6)
    fh = st.skid_direction(f, e1, e2)
    i = r.currents
    assert np.allclose(aligned_force(B, D, i), f, atol=1e-9)
    b = B @ i
    assert np.allclose(b / np.linalg.norm(b), -fh, atol=1e-9)
    assert r.skid_angle_deg <= 15.0 + 1e-9
    ns = st.no_skid(B, D, GAMMA, f, alpha_min=amin)
    if ns.status != st.STATUS_NONE:
        assert r.cost <= ns.cost * (1 + 1e-9)


def test_limited_refinement_not_worse_than_grid():
    B, D, f = random_BD(11)
    coarse = limited_skid(B, D, GAMMA, f, 20.0, grid_step_deg=2.0, refine=False)
    fine = limited_skid(B, D, GAMMA, f, 20.0, grid_step_deg=2.0, refine=True)
    assert fine.cost <= coarse.cost * (1 + 1e-12)


# ---------------------------------------------------------------------------------------
# unlimited skid (eqs 10.1-10.4)
# ---------------------------------------------------------------------------------------


@settings(max_examples=15)
@given(seed=seeds)
def test_unlimited_skid_force_and_optimality(seed):
    """Property: Newton's global minimum of eq 10.2 gives the unit force on the aligned seed
    (eq 4.12, 1e-9 rel), satisfies eq 10.4, and is no costlier than the independent
    orientation-sphere formulation (1e-6 rel; the sphere grid can only be >= the optimum)."""
    B, D, f = random_BD(seed)
    r = unlimited_skid(B, D, GAMMA, f, n_starts=150, seed=1)
    i = r.currents
    assert np.allclose(aligned_force(B, D, i), f, atol=1e-9)
    assert r.n_minima >= 1 and len(r.minima) == r.n_minima
    assert r.skid_angle_deg <= 90.0 + 1e-9
    assert np.allclose(r.field_direction, B @ i / np.linalg.norm(B @ i))
    costs = [m["J"] for m in r.minima]
    assert costs == sorted(costs)
    sph = unlimited_skid_sphere(B, D, GAMMA, f, n_grid=4000)
    J_newton = GAMMA * (i @ i) / r.alpha  # iota'iota = gamma i'i / |B i| (eq 10.1)
    J_sphere = GAMMA * sph["C"]
    assert J_newton <= J_sphere * (1 + 1e-6)


def test_unlimited_transform_eq_4_13():
    """Eq 4.13 (corrected): with iota = i sqrt(gamma/|B i|), iota'M_j iota equals the
    aligned-seed force of eq 4.12 and i = iota |B iota| / gamma."""
    B, D, _ = random_BD(5)
    rng = np.random.default_rng(0)
    i = rng.standard_normal(6) * 100
    iota = i * np.sqrt(GAMMA / np.linalg.norm(B @ i))
    M = st.dipole_M(B, D)
    assert np.allclose(np.einsum("a,jab,b->j", iota, M, iota), aligned_force(B, D, i), rtol=1e-12)
    assert np.allclose(st.physical_current(iota, B, GAMMA), i, rtol=1e-12)


def test_unlimited_batch_matches_single():
    cases = [random_BD(s) for s in (21, 22, 23)]
    B = np.array([c[0] for c in cases])
    D = np.array([c[1] for c in cases])
    F = np.array([c[2] for c in cases])
    bat = unlimited_skid_batch(B, D, GAMMA, F, n_starts=60)
    for k in range(3):
        one = unlimited_skid(B[k], D[k], GAMMA, F[k], n_starts=150)
        assert bat["cost"][k] >= one.cost * (1 - 1e-8)  # best of fewer starts
        assert np.allclose(aligned_force(B[k], D[k], bat["currents"][k]), F[k], atol=1e-9)


# ---------------------------------------------------------------------------------------
# bad input
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kw, words",
    [
        ({"f_d": np.zeros(3)}, "non-zero"),
        ({"f_d": np.array([1.0, np.nan, 0])}, "finite"),
        ({"gamma": -1.0}, "positive"),
        ({"alpha_min": -1.0}, "alpha_min"),
        ({"rank_rtol": 2.0}, "rank_rtol"),
    ],
)
def test_bad_input_no_skid(kw, words):
    B, D, f = random_BD(0)
    args = {"B": B, "D": D, "gamma": GAMMA, "f_d": f} | kw
    with pytest.raises(ConfigError, match=words):
        st.no_skid(**args)


def test_bad_shapes_and_skid_angle():
    B, D, f = random_BD(0)
    with pytest.raises(ConfigError, match="D must have shape"):
        st.no_skid(B, D[:2], GAMMA, f)
    with pytest.raises(ConfigError, match="6 coils"):
        st.no_skid(B[:, :5], D[..., :5], GAMMA, f)
    with pytest.raises(ConfigError, match="half-angle"):
        limited_skid(B, D, GAMMA, f, eps_max_deg=95.0)
    with pytest.raises(ConfigError, match="n_starts"):
        unlimited_skid(B, D, GAMMA, f, n_starts=0)


def test_cross_check_with_dipole_actuator():
    """The dipole formulas used here are the single vectorized implementation of
    magsus.actuators.dipole (eqs 4.8, 4.11-4.16).  Cross-checked (1e-12 rel) against
    elementary loop forms written out in this test, against the physics identity
    aligned force (eq 4.12) = iota' M_j iota (eq 4.16) under the corrected eq 4.13, and
    batched over several seed positions against the one-position DipoleActuator."""
    from magsus.actuators import dipole as dip

    assert st.dipole_M is dip.dipole_M and st.seed_force is dip.aligned_force
    assert st.force_rows is dip.force_rows and st.physical_current is dip.physical_current
    cases = [random_BD(s) for s in (9, 10, 11, 12)]
    B = np.array([c[0] for c in cases])  # (4, 3, 6)
    D = np.array([c[1] for c in cases])  # (4, 3, 3, 6)
    rng = np.random.default_rng(1)
    i = rng.standard_normal((4, 6)) * 100
    # elementary loop forms
    M_loop = np.zeros((4, 3, 6, 6))
    F_loop = np.zeros((4, 3))
    for p in range(4):
        b = sum(B[p, :, c] * i[p, c] for c in range(6))
        m = GAMMA * b / np.sqrt(b @ b)
        for j in range(3):
            for a in range(6):
                F_loop[p, j] += i[p, a] * sum(m[k] * D[p, j, k, a] for k in range(3))
                for c in range(6):
                    M_loop[p, j, a, c] = 0.5 * sum(
                        D[p, j, k, a] * B[p, k, c] + B[p, k, a] * D[p, j, k, c] for k in range(3)
                    )
    assert np.allclose(st.dipole_M(B, D), M_loop, rtol=1e-12, atol=0)
    assert np.allclose(st.seed_force(B, D, GAMMA, i), F_loop, rtol=1e-12, atol=0)
    # eq 4.12 = eq 4.16 with the corrected eq 4.13
    iota = dip.transformed_current(i, B, GAMMA)
    assert np.allclose(st.physical_current(iota, B, GAMMA), i, rtol=1e-12)
    assert np.allclose(np.einsum("pa,pjab,pb->pj", iota, M_loop, iota), F_loop, rtol=1e-12)
    # batch over positions == the one-position actuator, position by position
    for p in range(4):
        act = dip.DipoleActuator(B[p], D[p], GAMMA)
        assert np.allclose(act.M, st.dipole_M(B, D)[p], rtol=1e-14, atol=0)
        assert np.allclose(act.aligned_force(i[p]), F_loop[p], rtol=1e-12, atol=0)
        assert np.allclose(act.physical_current(iota[p]), i[p], rtol=1e-12)


def test_mixed_batch_rank_routes():
    """A batch mixing regular, uniform rank-5 and eq-10.15 rank-5 cases gives, element by
    element, the same answers as one-at-a-time solves (vectorized rank-deficient route)."""
    cases = [random_BD(30), rank5_case(1), rank5_case(4, -0.5), rank5_case(4, 2.0), random_BD(31)]
    B = np.array([c[0] for c in cases])
    D = np.array([c[1] for c in cases])
    F = np.array([c[2] for c in cases])
    bat = st.no_skid_batch(B, D, GAMMA, F, alpha_min=0.01)
    assert list(bat.status) == [
        st.STATUS_OK,
        st.STATUS_SINGULAR,
        st.STATUS_NONE,
        st.STATUS_SINGULAR,
        st.STATUS_OK,
    ]
    for k in range(5):
        one = st.no_skid(B[k], D[k], GAMMA, F[k], alpha_min=0.01)
        assert bat.status[k] == one.status
        assert np.allclose(bat.currents[k], one.currents, rtol=1e-10, equal_nan=True)
        assert bat.alpha[k] == pytest.approx(one.alpha, rel=1e-10)


def test_broadcast_one_point_many_directions():
    """B (3, 6) with f_d (N, 3): the same as explicitly repeated B."""
    B, D, _ = random_BD(12)
    F = np.random.default_rng(2).standard_normal((50, 3))
    r1 = st.no_skid_batch(B, D, GAMMA, F)
    r2 = st.no_skid_batch(np.repeat(B[None], 50, 0), np.repeat(D[None], 50, 0), GAMMA, F)
    assert np.allclose(r1.currents, r2.currents, equal_nan=True)
    with pytest.raises(ConfigError, match="broadcast"):
        st.no_skid_batch(np.repeat(B[None], 4, 0), np.repeat(D[None], 4, 0), GAMMA, F)


def test_skid_map_centre_is_no_skid():
    """Figures 10.3/10.4 maps: at eps = 0 both maps give the no-skid norm; det G changes sign
    across the singular set."""
    B, D, f = random_BD(13)
    ns = st.no_skid(B, D, GAMMA, f)
    for rot in ("force", "field"):
        m = skid_map(B, D, GAMMA, f, extent_deg=30, n=21, rotate=rot)
        assert m.norm.shape == (21, 21) and m.det.shape == (21, 21)
        assert m.norm[10, 10] == pytest.approx(np.sqrt(ns.cost), rel=1e-9)
    with pytest.raises(ConfigError, match="rotate"):
        skid_map(B, D, GAMMA, f, 10, rotate="sideways")


@pytest.mark.parametrize(
    "p, d",
    [
        ((0, 0, 0), (0, 0, 1)),
        ((0, 0, 0), (1, 0, 1)),
        ((0, 0, 5), (1, 1, 0)),
        ((3, 3, 0), (0, 0, 1)),
        ((0, 4, 0), (1, 0, 0)),
        ((0, 4, 0), (1, 0, 1)),
    ],
)
def test_symmetry_zero_alpha_is_exactly_zero(p, d):
    """On mirror planes of the helmet where the only realizable alignment is b = 0 (eq 10.15
    gives alpha = 0 by symmetry), round-off must not decide the status: alpha is exactly 0
    and the currents produce the force on the seed at m = -gamma f, but nothing holds the
    seed there: the status says "unheld", not ok or singular-realigned with a skid angle of
    0. With a positive alpha_min the seed is held. (The sign of a round-off alpha, -9e-16 or
    +3e-16, must not turn the verdict into 'no aligned solution' or an accepted one.)"""
    from magsus.systems import stereotaxis as mw

    s = mw.solve(p, d)
    f = st.unit_vectors(d)
    assert s.status == st.STATUS_UNHELD and s.alpha == 0.0 and not s.ok, (s.status, s.alpha)
    B, D = mw.dipole_matrices(mw.load_mss(), np.array(p) / 100)
    assert np.allclose(st.force_rows(D[0], -0.016 * f) @ s.currents, f, atol=1e-9)
    assert "nothing holds the seed" in s.reason and "alpha_min > 0" in s.reason
    # asking for a holding field: held where an alignment with b != 0 is realizable, else
    # an honest no-aligned-solution that names alpha_min (eq 10.15 allows only alpha = 0)
    held = st.no_skid(B[0], D[0], 0.016, f, alpha_min=0.5)
    assert held.status != st.STATUS_UNHELD
    if held.ok:
        assert held.alpha >= 0.5
    else:
        assert held.status == st.STATUS_NONE and "below alpha_min" in held.reason


def test_skid_solution_follows_the_result_protocol():
    """SkidSolution: status one of STATUSES, ok unless "no-aligned-solution", message =
    reason; NoSkidBatch holds the status strings themselves (also in its JSON)."""
    cases = [random_BD(30), rank5_case(4, 2.0), rank5_case(4, -0.5)]
    want = [(st.STATUS_OK, True), (st.STATUS_SINGULAR, True), (st.STATUS_NONE, False)]
    for (B, D, f), (status, ok) in zip(cases, want):
        s = st.no_skid(B, D, GAMMA, f, alpha_min=0.01)
        assert s.status == status and s.status in s.STATUSES and s.ok is ok
        assert s.message == s.reason and s.message
        d = s.to_dict()
        assert d["status"] == status and d["reason"] == s.reason and d["ok"] is ok
    bat = st.no_skid_batch(
        np.array([c[0] for c in cases]),
        np.array([c[1] for c in cases]),
        GAMMA,
        np.array([c[2] for c in cases]),
        alpha_min=0.01,
    )
    assert bat.status.dtype.kind == "U"
    assert bat.to_dict()["status"] == [w[0] for w in want]
    assert np.isinf(bat.cost[2]) and np.isfinite(bat.cost[:2]).all()
