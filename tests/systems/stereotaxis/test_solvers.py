"""The stereotaxis inverse (Meeker 1996 ch. 10: no, limited and unlimited skid) on the MSS
and the eight-coil helmet, cross-checked by independent computations: a fine grid of seed
orientations, least squares on the rank-deficient systems, and the seed-moment scaling."""

import numpy as np
import pytest

from magsus.inverse import skid as st
from magsus.inverse.limited_skid import limited_skid
from magsus.systems import stereotaxis as mw


@pytest.fixture(scope="module")
def mss():
    return mw.load_mss("mss")


@pytest.fixture(scope="module")
def corners():
    return mw.load_mss("mss-corners")


def _polar_cone(f, emax_deg, nr=201, nth=721):
    """Fine polar grid of seed orientations f_hat(eps1, eps2) filling the skid cone."""
    r = np.radians(emax_deg) * np.sqrt(np.linspace(0.0, 1.0, nr))[:, None]
    th = np.linspace(0.0, 2 * np.pi, nth)[None, :]
    return st.skid_direction(f, (r * np.cos(th)).ravel(), (r * np.sin(th)).ravel())


@pytest.mark.parametrize("name", ["mss", "mss-corners"])
def test_limited_skid_not_worse_than_a_fine_cone_grid(name):
    """Eqs 10.17-10.24: the limited-skid optimum is at most the least i'i over an independent
    fine polar grid (201 x 721) of the cone (1e-9 rel) and within 1e-3 of it; its currents
    give the unit force on the seed held at the chosen orientation (1e-9) and the orientation
    lies in the cone.  (Observed: 3e-8 .. 4e-4 below the grid, force error 1e-14.)"""
    s = mw.load_mss(name)
    P, F = mw.random_cases(s, 2, seed=21)
    B, D = mw.dipole_matrices(s, P)
    g = s.seed_moment
    for k in range(2):
        sol = limited_skid(B[k], D[k], g, F[k], eps_max_deg=10.0, alpha_min=0.5)
        grid = st.no_skid_batch(
            B[k], D[k], g, F[k], fhat=_polar_cone(F[k], 10.0), alpha_min=0.5
        ).cost.min()
        assert sol.cost <= grid * (1 + 1e-9)
        assert sol.cost >= grid * (1 - 1e-3)
        assert sol.skid_angle_deg <= 10.0 + 1e-9
        fh = st.skid_direction(F[k], *np.radians(sol.eps_deg))
        assert np.linalg.norm(st.force_rows(D[k], -g * fh) @ sol.currents - F[k]) < 1e-9
        b = B[k] @ sol.currents  # alpha >= 0.5: the seed is held along b
        assert np.allclose(b, -sol.alpha * fh, atol=1e-9 * np.linalg.norm(b))
        assert np.linalg.norm(st.seed_force(B[k], D[k], g, sol.currents) - F[k]) < 1e-9


def test_rank_deficient_routes_against_least_squares(mss, corners):
    """Eqs 10.15-10.16 at symmetry points: where a solution is reported, G i = d[alpha]
    holds exactly (1e-12 rel); where none is, no alpha in [0, 200] T/N makes d[alpha]
    realizable (least-squares residual > 1e-6 rel on a 2001-point alpha grid)."""
    cases = [
        (corners, (0, 0, 0), (1, 0, 0)),
        (mss, (0, 0, 0), (1, 0, 0)),
        (mss, (0, 0, 0), (0.604, -0.509, 0.613)),
        (mss, (0, 0, -0.05), (1, 0, 0)),
        (mss, (0.04, 0, 0), (0.577, 0.577, 0.577)),
        (mss, (0.03, 0.03, 0), (1, 0, 0)),
    ]
    for s, p, f in cases:
        B, D = mw.dipole_matrices(s, np.array(p, float))
        f = st.unit_vectors(f)
        r = st.no_skid(B[0], D[0], s.seed_moment, f)
        G = st.g_matrix(B[0], D[0], s.seed_moment, f)
        scale = np.r_[np.full(3, 1 / np.linalg.norm(G[:3])), np.full(3, 1 / np.linalg.norm(G[3:]))]
        Gs = G * scale[:, None]

        def resid(alpha, f=f, scale=scale, Gs=Gs):
            d = np.r_[f, -alpha * f] * scale
            i = np.linalg.lstsq(Gs, d, rcond=None)[0]
            return np.linalg.norm(Gs @ i - d) / np.linalg.norm(d)

        assert r.rank < 6
        if r.status != st.STATUS_NONE:  # ok, singular-realigned or unheld
            d = np.r_[f, -r.alpha * f] * scale
            assert np.linalg.norm(Gs @ r.currents - d) <= 1e-12 * np.linalg.norm(d)
        else:
            assert min(resid(a) for a in np.linspace(0, 200, 2001)) > 1e-6


def test_zero_field_solution_reports_the_assumed_orientation(mss):
    """With alpha = 0 the field at the seed vanishes, and the orientation reported is the one
    assumed (``-f_hat``), not the round-off field normalised into a random direction.
    MSS, p = (2, -3, 1) cm, f = +x."""
    B, D = mw.dipole_matrices(mss, np.array([0.02, -0.03, 0.01]))
    f = np.array([1.0, 0.0, 0.0])
    r = st.no_skid(B[0], D[0], mss.seed_moment, f)
    assert r.status == st.STATUS_UNHELD and r.alpha == 0.0 and r.alpha_opt < 0
    assert np.linalg.norm(B[0] @ r.currents) < 1e-12 * np.linalg.norm(B[0]) * np.linalg.norm(
        r.currents
    )
    assert np.allclose(r.field_direction, -f, atol=1e-9)


def test_no_skid_small_seed_moment_mss_point():
    """The rank of G is decided on the row-scaled G, so a 100x smaller seed moment gives the
    same solution with 100x the currents at Table 10.2 point 3, not a different verdict
    (tests/inverse/test_skid.py checks the scaling on random B, D)."""
    from magsus.reference.meeker1996 import TABLE_10_2_DIRECTIONS, TABLE_10_2_POINTS_CM
    from magsus.systems.stereotaxis import load_mss, solve

    s0 = load_mss()
    s1 = s0.model_copy(update={"seed_moment": 1.6e-4})
    r0 = solve(TABLE_10_2_POINTS_CM[2], TABLE_10_2_DIRECTIONS[2], system=s0)
    r1 = solve(TABLE_10_2_POINTS_CM[2], TABLE_10_2_DIRECTIONS[2], system=s1)
    assert r0.status == r1.status == "unheld"  # Table 10.3 1.3: alpha = 0 (published 0)
    assert r0.alpha == r1.alpha == 0.0
    assert np.abs(r1.currents / 100.0 - r0.currents).max() < 1e-9 * np.abs(r0.currents).max()
