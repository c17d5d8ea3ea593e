"""Independent cross-checks of the stereotaxis solvers, the field engine, the look-up inverse
and the rotor continuation (second bug hunt).

Every test compares a result with a second, independent computation (brute-force grid,
scipy optimizer, magpylib loop quadrature, eigenvalue count, finite differences) and states
the tolerance it uses.  Tests marked ``xfail(strict=True)`` reproduce bugs (see ``reason``);
they XPASS, and must then be un-marked, once the bug is fixed.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs
from scipy.optimize import minimize

from magsus.constants import MU0
from magsus.dynamics import continuation as cont
from magsus.fields import field_tensors
from magsus.geometry import Coil
from magsus.inverse import skid as st
from magsus.inverse.limited_skid import limited_skid
from magsus.inverse.unlimited_skid import unlimited_skid, unlimited_skid_sphere
from magsus.systems import stereotaxis as mw

seeds = hs.integers(0, 2**31 - 1)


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


# ------------------------------------------------------------------------ stereotaxis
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


def test_unlimited_newton_equals_sphere_search_on_the_eight_coil_helmet(corners):
    """Eqs 10.1-10.4 on the 8-coil helmet (n > 6: minimum-norm pseudo-inverse in the sphere
    method): Newton's global minimum of C = i'i/|B i| equals the independent sphere search
    to 1e-8 rel (observed 1e-13), both currents give the unit force (1e-9) and are the same
    vector up to the sign of the whole (1e-5 rel)."""
    P, F = mw.random_cases(corners, 3, seed=11)
    B, D = mw.dipole_matrices(corners, P)
    g = corners.seed_moment
    for k in range(3):
        u = unlimited_skid(B[k], D[k], g, F[k], n_starts=100)
        s = unlimited_skid_sphere(B[k], D[k], g, F[k], n_grid=8000)
        assert u.cost / u.alpha == pytest.approx(s["C"], rel=1e-8)
        for i in (u.currents, s["currents"]):
            assert np.linalg.norm(st.seed_force(B[k], D[k], g, i) - F[k]) < 1e-9
        d = min(
            np.linalg.norm(u.currents - s["currents"]), np.linalg.norm(u.currents + s["currents"])
        )
        assert d <= 1e-5 * np.linalg.norm(u.currents)


@settings(max_examples=12)
@given(seed=seeds)
def test_no_skid_is_minimum_norm_for_more_than_six_coils(seed):
    """Eqs 10.8-10.14 with n = 7..10 coils: the no-skid currents minimise i'i over all
    currents and all alpha >= alpha_min that meet the 6 linear conditions (force on the seed
    held at -gamma f, field -alpha f): SLSQP on (i, alpha) from a random start agrees to
    1e-8 rel (observed 1e-14).  Random helmets of identical coils 30 cm from the centre."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(7, 11))
    dirs = rng.normal(size=(n, 3))
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    coils = [Coil(0.08, 0.11, 0.04, tuple(0.3 * d), tuple(-d), 1.0) for d in dirs]
    ft = field_tensors(coils, rng.uniform(-0.05, 0.05, 3), order=1)
    B = ft.B[:, 0, :].T  # (3, n) T/A
    D = np.transpose(ft.grad[:, 0], (2, 1, 0))  # D[j, k, c] = dB_k/dx_j
    g, amin = 0.016, float(rng.choice([0.0, 0.5, 5.0]))
    f = rng.normal(size=3)
    f /= np.linalg.norm(f)
    r = st.no_skid(B, D, g, f, alpha_min=amin)
    if r.status != st.STATUS_OK:  # generic helmets: essentially never
        return
    A = np.block([[st.force_rows(D, -g * f), np.zeros((3, 1))], [B, f[:, None]]])
    rhs = np.r_[f, np.zeros(3)]
    sc = np.linalg.norm(r.currents)  # work in order-one unknowns
    row = np.r_[np.ones(3), np.full(3, np.abs(B).max() * sc)]
    col = np.r_[np.full(n, sc), 1.0]
    cons = [
        {
            "type": "eq",
            "fun": lambda x: (A @ (col * x) - rhs) / row,
            "jac": lambda x: A * col / row[:, None],
        },
        {"type": "ineq", "fun": lambda x: x[n] - amin, "jac": lambda x: np.r_[np.zeros(n), 1.0]},
    ]
    res = minimize(
        lambda x: x[:n] @ x[:n],
        np.r_[rng.normal(size=n), max(amin, 1.0)],
        jac=lambda x: np.r_[2 * x[:n], 0.0],
        constraints=cons,
        method="SLSQP",
        options={"ftol": 1e-15, "maxiter": 1000},
    )
    assert res.success
    assert r.cost == pytest.approx(res.fun * sc**2, rel=1e-8)
    assert r.alpha == pytest.approx(res.x[n], rel=1e-6, abs=1e-6)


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


def test_helmet_statistics_reproducible(corners):
    """Same seed -> identical statistics (every array and percentile); another seed ->
    different samples."""
    a = mw.helmet_statistics(corners, samples=200, unlimited_samples=10, seed=4).to_dict()
    b = mw.helmet_statistics(corners, samples=200, unlimited_samples=10, seed=4).to_dict()
    c = mw.helmet_statistics(corners, samples=200, unlimited_samples=10, seed=5)
    assert a.keys() == b.keys()
    for k in a:
        assert np.array_equal(np.asarray(a[k]), np.asarray(b[k])), k
    assert not np.array_equal(c.no_skid_norms, np.asarray(a["no_skid_norms"]))


def test_zero_field_solution_reports_the_assumed_orientation(mss):
    """Regression: with alpha = 0 the field at the seed vanishes and the orientation is the
    one assumed (``-fh``); the round-off field used to be normalised into a random direction.
    MSS, p = (2, -3, 1) cm, f = +x."""
    B, D = mw.dipole_matrices(mss, np.array([0.02, -0.03, 0.01]))
    f = np.array([1.0, 0.0, 0.0])
    r = st.no_skid(B[0], D[0], mss.seed_moment, f)
    assert r.status == st.STATUS_UNHELD and r.alpha == 0.0 and r.alpha_opt < 0
    assert np.linalg.norm(B[0] @ r.currents) < 1e-12 * np.linalg.norm(B[0]) * np.linalg.norm(
        r.currents
    )
    assert np.allclose(r.field_direction, -f, atol=1e-9)


# ------------------------------------------------------------------------ field engine
def _loop_field(coil, pts, nsub=8, nq=6):
    """Independent B per ampere-turn: composite Gauss-Legendre sum of circular loops over
    the winding cross-section with magpylib's vectorised loop kernel (current_circle_Hfield),
    in the coil's local cylinder coordinates; magsus's MU0 (4 pi 1e-7)."""
    from magpylib.core import current_circle_Hfield

    def rule(lo, hi):
        x, w = np.polynomial.legendre.leggauss(nq)
        e = np.linspace(lo, hi, nsub + 1)
        return (
            np.concatenate([0.5 * (a + b) + 0.5 * (b - a) * x for a, b in zip(e, e[1:])]),
            np.concatenate([0.5 * (b - a) * w for a, b in zip(e, e[1:])]),
        )

    ri, ro, h = coil.inner_radius, coil.outer_radius, coil.height
    rr, wr = rule(ri, ro)
    zz, wz = rule(-h / 2, h / 2)
    R0, Z0 = (a.ravel() for a in np.meshgrid(rr, zz, indexing="ij"))
    W = np.outer(wr, wz).ravel() / ((ro - ri) * h)
    ax = np.asarray(coil.axis)
    e1 = np.cross(ax, [1.0, 0, 0] if abs(ax[0]) < 0.9 else [0, 1.0, 0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(ax, e1)
    d = np.asarray(pts) - np.asarray(coil.position)
    u1, u2, u3 = d @ e1, d @ e2, d @ ax
    rho = np.hypot(u1, u2)
    m, L = len(d), R0.size
    H = current_circle_Hfield(
        np.tile(R0, m), np.repeat(rho, L), np.repeat(u3, L) - np.tile(Z0, m), np.tile(W, m)
    ).reshape(3, m, L)
    Hr, Hz = H[0].sum(axis=1), H[2].sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        c, s = np.where(rho > 0, u1 / rho, 0.0), np.where(rho > 0, u2 / rho, 0.0)
    return MU0 * (Hr[:, None] * (c[:, None] * e1 + s[:, None] * e2) + Hz[:, None] * ax)


def test_auto_engine_matches_independent_loop_sum_near_and_far():
    """field_tensors(method="auto") vs an independent magpylib loop quadrature (48 x 48
    loops) on an oblique MSS-size coil: on the axis, in the bore, 6 mm from the inner, outer
    and face surfaces, at a winding corner, and far away.  B to 1e-9 rel (observed 2e-16
    far, <= 2e-10 next to the winding: the loop sum's own quadrature limit), the gradient
    against central differences of the loop sum (h = 20 um) to 1e-5 of its norm (observed
    <= 5e-7)."""
    coil = Coil(0.1605, 0.2055, 0.0372, (0.01, -0.02, 0.25), (0.1, 0.2, -1.0), 1.0)
    ax = np.asarray(coil.axis)
    e1 = np.cross(ax, [1.0, 0, 0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(ax, e1)

    def at(rho, z, phi=0.3):
        return np.asarray(coil.position) + z * ax + rho * (np.cos(phi) * e1 + np.sin(phi) * e2)

    P = np.array(
        [
            at(0, 0.12),
            at(0.12, 0.01),
            at(0.1545, 0.0),
            at(0.2115, 0.0),
            at(0.18, 0.0246),
            at(0.212, 0.026),
            at(0.3, 0.2),
            at(2.0, 1.5),
        ]
    )
    ft = field_tensors(coil, P, method="auto")
    Bref = _loop_field(coil, P)
    eb = np.linalg.norm(ft.B[0] - Bref, axis=1) / np.linalg.norm(Bref, axis=1)
    assert eb.max() < 1e-9
    h = 2e-5
    G = np.stack(
        [
            (_loop_field(coil, P + h * e) - _loop_field(coil, P - h * e)) / (2 * h)
            for e in np.eye(3)
        ],
        axis=-1,
    )
    eg = np.linalg.norm(ft.grad[0] - G, axis=(1, 2)) / np.linalg.norm(G, axis=(1, 2))
    assert eg.max() < 1e-5


def test_methods_agree_across_the_switching_shell_and_hessian_is_the_gradient_slope():
    """Around |x - c| = 1.5 x bounding radius (harmonic <-> axial/direct switch of "auto")
    and inside the helmet: auto equals the forced direct quadrature (B 1e-12 rel, gradient
    1e-12 and second gradient 1e-10 of their largest norm; observed 6e-15 / 4e-14 / 4e-12);
    the second gradient equals central differences of the gradient (1e-6, observed 8e-8)."""
    coil = Coil(0.1605, 0.2055, 0.0372, (0.0, 0.0, 0.25), (0.0, 0.0, -1.0), 1.0)
    rng = np.random.default_rng(2)
    c = np.asarray(coil.position)
    rb = np.hypot(coil.outer_radius, coil.height / 2)
    d = rng.normal(size=(16, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    P = np.vstack(
        [
            c + d * (1.5 * rb * (1 + rng.uniform(-0.02, 0.02, 16)))[:, None],
            c + rng.uniform(-0.12, 0.12, (16, 3)) * [1, 1, 0.5],
        ]
    )
    a = field_tensors(coil, P, method="auto")
    b = field_tensors(coil, P, method="quadrature")
    assert np.max(np.linalg.norm(a.B[0] - b.B[0], axis=1) / np.linalg.norm(b.B[0], axis=1)) < 1e-12
    assert np.abs(a.grad - b.grad).max() < 1e-12 * np.linalg.norm(b.grad[0], axis=(1, 2)).max()
    hn = np.linalg.norm(b.hess[0].reshape(len(P), -1), axis=1)
    assert np.abs(a.hess - b.hess).max() < 1e-10 * hn.max()
    h = 1e-5
    H = np.stack(
        [
            (
                field_tensors(coil, P + h * e, order=1).grad[0]
                - field_tensors(coil, P - h * e, order=1).grad[0]
            )
            / (2 * h)
            for e in np.eye(3)
        ],
        axis=-1,
    )
    hd = np.linalg.norm((H - a.hess[0]).reshape(len(P), -1), axis=1)
    assert np.max(hd / hn) < 1e-6


# ------------------------------------------------------------------------ fault catalogue
@settings(max_examples=10)
@given(seed=seeds)
def test_load_capacity_equals_brute_force_over_direction_and_bias_ratio(seed):
    """Eqs 8.19-8.23 for random feasible W of random failure maps of the 8-pole bearing:
    the exact f_max = (1/min_zeta max_Theta max_r |b_r|)^2 equals a brute-force evaluation
    (3601 directions, bounded Brent over log zeta) to 1e-5 rel and is never above it by more
    than 1e-12 (the sampled max over Theta can only underestimate the peak); observed
    1e-8 .. 3e-7 below.  The optimal bias ratio agrees to 1e-3."""
    from scipy.optimize import minimize_scalar

    from magsus.inverse.bias import solve_newton
    from magsus.inverse.capacity import load_capacity
    from magsus.systems.radial_bearing import sym8_model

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


# ------------------------------------------------------------------------ look-up inverse
def test_lookup_forces_within_the_stated_current_error():
    """Ch 7 look-up table: the force the table's currents actually produce,
    f_j = i' M_j i, differs from the commanded force by no more than the stated current
    error allows, |df_j| <= ||M_j|| |di| (2 |i| + |di|) with |di| <= sqrt(n) x the stated
    max abs error (2000 fresh random forces; observed <= 0.15 of that bound)."""
    from magsus.actuators.circuit import symmetric_radial_bearing
    from magsus.inverse.lookup import build_table

    M = symmetric_radial_bearing(8).M()
    io = 0.25 * (-1.0) ** np.arange(8)
    tab = build_table(M, io, 1.0, n_s=41, n_theta=120, n_check=100)
    rng = np.random.default_rng(3)
    f = rng.normal(size=(2000, 2))
    f *= (rng.uniform(0, 1, 2000) ** 0.5 / np.linalg.norm(f, axis=1))[:, None]
    i = tab(f)
    F = np.einsum("na,jab,nb->nj", i, M, i)
    di = np.sqrt(8) * tab.error["max_abs_error"]
    bound = (
        np.linalg.norm(M, 2, axis=(1, 2))[None, :]
        * di
        * (2 * np.linalg.norm(i, axis=1)[:, None] + di)
    )
    assert np.all(np.abs(F - f) <= bound)
    assert np.abs(F - f).max() > 0  # an interpolation, not exact


# ------------------------------------------------------------------------ rotor / continuation
def _model(name):
    from magsus.systems.rotor import design as ds
    from magsus.systems.rotor import dynamics as dy
    from magsus.systems.rotor.models import Bearing
    from magsus.systems.rotor.schema import load_rotor_system

    system = load_rotor_system(name)
    plant = Bearing.from_system(system)
    des = dy.design_controller(
        plant,
        ds.poles_from_pairs(system.control.poles),
        direction_y=system.control.input_direction_y,
    )
    return plant.with_gains(des.gains)


@pytest.mark.parametrize("name", ["two-magnet", "four-magnet"])
def test_branches_bifurcations_and_eigenvalue_counts(name):
    """Continuation in speed from every equilibrium at rest: every branch point is an
    equilibrium (scaled residual < 1e-8, observed 1e-10); each Hopf point has a complex pair
    on the imaginary axis (|Re| < 1e-6 max|eig|, observed 3e-10) whose |Im| is the reported
    frequency (1e-6 rel); each fold has a singular scaled Jacobian (sigma_min/sigma_max
    < 1e-8, observed 1e-12); and, independently, the number of located events equals the
    number of times the count of unstable eigenvalues changes along the branch."""
    from magsus.systems.rotor import dynamics as dy

    model = _model(name)
    sc = model.state_scale
    for e in dy.equilibria(model, 0.0):
        br = dy.continue_in_speed(model, e.state, 50000.0)
        assert max(np.abs(model.rhs(x, p) / sc).max() for x, p in zip(br.x, br.p)) < 1e-8
        for b in br.bifurcations:
            J = model.jacobian(b.x, b.p)
            assert np.abs(model.rhs(b.x, b.p) / sc).max() < 1e-8
            ev = np.linalg.eigvals(J)
            if b.kind == "hopf":
                cx = ev[np.abs(ev.imag) > 1e-6]
                k = np.argmin(np.abs(cx.real))
                assert abs(cx[k].real) < 1e-6 * np.abs(ev).max()
                assert abs(cx[k].imag) == pytest.approx(b.frequency, rel=1e-6)
            else:
                sv = np.linalg.svd(J * sc[None, :] / sc[:, None], compute_uv=False)
                assert sv[-1] < 1e-8 * sv[0]
        n_unst = np.sum(br.eigenvalues.real > 0, axis=1)
        assert np.count_nonzero(np.diff(n_unst)) == len(br.bifurcations)


@pytest.mark.parametrize(
    "name, rpms", [("four-magnet", (2000.0, 3500.0)), ("two-magnet", (30000.0, 44000.0))]
)
def test_equilibria_at_speed_are_the_continued_branches(name, rpms):
    """Two independent routes to the equilibria at a speed: the multi-start root search of
    :func:`equilibria` and the branches continued from the equilibria at rest (each branch
    crossing of the speed, Newton-corrected) give the same set (1e-5 in scaled states):
    9 and 7 for four magnets at 2000 and 3500 rpm (two folds near 3370 rpm), 3 for two."""
    from magsus.systems.rotor import dynamics as dy

    model = _model(name)
    sc = model.state_scale
    brs = [dy.continue_in_speed(model, e.state, 50000.0) for e in dy.equilibria(model, 0.0)]
    for rpm in rpms:
        found = []
        for br in brs:
            for k in np.flatnonzero((br.p[:-1] - rpm) * (br.p[1:] - rpm) <= 0):
                r = cont.solve_equilibrium(lambda x, p: model.rhs(x, p), br.x[k], rpm, scale=sc)
                assert r.converged
                if all(np.max(np.abs((r.x - q) / sc)) > 1e-6 for q in found):
                    found.append(r.x)
        eqs = dy.equilibria(model, rpm)
        assert len(eqs) == len(found)
        for e in eqs:
            assert min(np.max(np.abs((e.state - q) / sc)) for q in found) < 1e-5


def _two_oscillators(spectator_re):
    def f(x, p):
        a = np.array(
            [
                [spectator_re, -3.0, 0, 0],
                [3.0, spectator_re, 0, 0],
                [0, 0, p - 1.0, -2.0],
                [0, 0, 2.0, p - 1.0],
            ]
        )
        return a @ x - x**3

    return f


def test_hopf_found_with_a_stable_spectator_pair():
    """Control for the test below: x3, x4 oscillator with Re = p - 1 crosses at p = 1
    (supercritical, l1 = -3/4 in the Guckenheimer-Holmes normalisation the code returns,
    w = 2 rad/s); the spectator pair is stable (Re = -1)."""
    br = cont.continue_equilibria(
        _two_oscillators(-1.0), np.zeros(4), 0.0, 2.0, ds=0.05, ds_max=0.1
    )
    (h,) = br.bifurcations
    assert h.kind == "hopf" and h.p == pytest.approx(1.0, abs=1e-3)
    assert h.frequency == pytest.approx(2.0, rel=1e-6)
    assert h.lyapunov == pytest.approx(-0.75, rel=1e-3)


def test_hopf_found_with_an_unstable_spectator_pair():
    """Regression: with the spectator pair unstable (Re = +1) the crossing at p = 1 is a Hopf
    point of the branch all the same (the test function was the largest real part over the
    pairs, which stayed positive)."""
    br = cont.continue_equilibria(_two_oscillators(1.0), np.zeros(4), 0.0, 2.0, ds=0.05, ds_max=0.1)
    assert [b.kind for b in br.bifurcations] == ["hopf"]
    assert br.bifurcations[0].p == pytest.approx(1.0, abs=1e-3)


def test_eddy_forces_even_and_odd_in_speed():
    """App. B: reversing the surface speed conjugates the slip, so the attraction is even
    and the tangential force odd in speed (1e-12 rel), zero drag at rest; the fast path
    equals the reference path at negative speeds too (1e-12 rel)."""
    from magsus.systems.rotor.eddy import EddyModel

    m = EddyModel(0.05, 0.005, 0.02, 0.02, 500.0, 5e6, 25)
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
