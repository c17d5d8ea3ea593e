"""Magnetic Stereotaxis System (Meeker 1996, section 10.2): Tables 10.3-10.5 reproduced with
the coil field engine and the Table 10.1 geometry, plus the built-in system, properties on
the real helmet and the direction maps.

Deviations from the acceptance tolerances found with the printed Table 10.1 geometry are
tested at the tolerance they actually meet, with the reason, and listed in docs/mss.md:
* example 1.1 (G nearly singular, sigma_min/sigma_max = 6.5e-3 of the row-scaled G): -Y is
  4.4 % above the printed 1389 (the other five within 3 %); rounding of the printed point
  (+-0.005 cm) alone moves our -Y current by up to 8 %;
* Table 10.5: four small entries (3.3 -X and +Y, 3.4 +Y, 3.6 -Z) differ by 2.0-2.9 %; every
  entry is within 2 % of the largest current of its row; 3.6 -Z moves by 2.9 % under the
  rounding of the printed inputs.
No alternative reading of Table 10.1 (gap definition, filament / sheet / disc coil models,
turns rounded to whole layers) fits all examples; each is tested to be worse than the printed
reading (section "readings of Table 10.1" below).
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from magsus.errors import ConfigError
from magsus.inverse import skid as st
from magsus.inverse.limited_skid import limited_skid
from magsus.inverse.unlimited_skid import unlimited_skid, unlimited_skid_sphere
from magsus.reference import meeker1996 as ref
from magsus.systems import stereotaxis as mw


@pytest.fixture(scope="module")
def system():
    return mw.load_mss()


@pytest.fixture(scope="module")
def tabset(system):
    return mw.tables(system, n_starts=120)


@pytest.fixture(scope="module")
def BD(system):
    return mw.dipole_matrices(system, np.array(ref.TABLE_10_2_POINTS_CM) / 100)


# ---------------------------------------------------------------------------------------
# system description (Table 10.1)
# ---------------------------------------------------------------------------------------


def test_builtin_system_table_10_1(system):
    """Table 10.1: X, Y coils 28.00/37.20 cm diameters, 7.01 cm thick, inner faces 45.69 cm
    apart; Z coils 32.10/41.10, 3.72, 29.38; 207.2 turns/cm^2; 100 A; seed 0.016 A m^2."""
    assert system.seed_moment == 0.016
    assert system.pairs.x == system.pairs.y
    coils = system.coils()
    assert len(coils) == 6
    # centre of the -X coil at -(45.69/2 + 7.01/2) cm, axis pointing to the centre (+x)
    assert coils[0].position[0] == pytest.approx(-(0.4569 + 0.0701) / 2)
    assert coils[0].axis == (1.0, 0.0, 0.0) and coils[1].axis == (-1.0, 0.0, 0.0)
    assert coils[5].position[2] == pytest.approx((0.2938 + 0.0372) / 2)
    # turns = 207.2 /cm^2 x cross-section
    assert system.turns[0] == pytest.approx(207.2 * (37.20 - 28.00) / 2 * 7.01)
    assert system.turns[4] == pytest.approx(207.2 * (41.10 - 32.10) / 2 * 3.72)


def test_positive_current_points_to_centre(system):
    """Convention: positive current in any coil makes the field at the centre point from
    that coil towards the centre."""
    B, _ = mw.dipole_matrices(system, np.zeros(3))
    outward = np.array([[-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 1, 0], [0, 0, -1], [0, 0, 1]])
    for c in range(6):
        assert B[0, :, c] @ (-outward[c]) > 0.99 * np.linalg.norm(B[0, :, c])


def test_published_view_matches_reference():
    """mw.PUBLISHED (the tables by column, used by the CLI/report) holds the reference
    Tables 10.3-10.5 as printed (row 3.2 of 10.5 keeps +Z = 2290). The reference itself is
    checked against the seed text in tests/project/test_reference.py."""
    P = mw.PUBLISHED
    assert set(P) == {"10.3", "10.4", "10.5"}
    for k, key in enumerate(ref.TABLE_10_3):
        cur, a = ref.TABLE_10_3[key]
        assert P["10.3"]["currents"][k] == (None if cur is None else list(cur))
        assert P["10.3"]["alpha"][k] == a
    for tab, name in ((ref.TABLE_10_4, "10.4"), (ref.TABLE_10_5, "10.5")):
        for k, key in enumerate(tab):
            cur, a, sk = tab[key]
            assert P[name]["currents"][k] == list(cur)
            assert P[name]["alpha"][k] == a and P[name]["skid_deg"][k] == sk
    assert P["10.5"]["currents"][1][5] == 2290


# ---------------------------------------------------------------------------------------
# Table 10.3 (no skid, eqs 10.5-10.16)
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("k", [1, 2, 3, 4])
def test_table_10_3_regular(tabset, k):
    """Table 10.3 examples 1.2-1.5: every current within 3 %, alpha within max(0.1, 2 %);
    1.5 (seed and force on the x = y symmetry plane) by the rank-5 route of eqs 10.15-10.16."""
    cur, a = ref.TABLE_10_3[f"1.{k + 1}"]
    s = tabset.none[k]
    assert np.allclose(s.currents, cur, rtol=0.03, atol=0.5)
    assert abs(s.alpha - a) <= max(0.1, 0.02 * abs(a))
    if k == 4:
        assert s.status == st.STATUS_SINGULAR and s.rank == 5
        assert s.sigma_ratio < 1e-12  # exact symmetry singularity
    elif a == 0.0:  # 1.3, 1.4: alpha = 0, the seed is unheld
        assert s.status == st.STATUS_UNHELD and s.alpha == 0.0 and not s.ok
    else:
        assert s.status == st.STATUS_OK


def test_table_10_3_example_1_1(tabset):
    """Example 1.1 ('enormously high currents'; G nearly singular): five currents within
    3 % and -Y within 5 % (4.4 %: the 3 % acceptance is NOT met for this entry with the
    printed geometry and inputs); all within 3 % of the largest current; alpha = 0."""
    cur, a = ref.TABLE_10_3["1.1"]
    s = tabset.none[0]
    rel = np.abs(s.currents / np.array(cur) - 1)
    assert np.all(np.delete(rel, 2) < 0.03)
    assert rel[2] < 0.05
    assert np.max(np.abs(s.currents - cur)) < 0.03 * np.max(np.abs(cur))
    assert s.alpha == a == 0.0 and s.alpha_opt < 0
    assert 1e-4 < s.sigma_ratio < 1e-2


def test_table_10_3_rounding_sensitivity_1_1(system):
    """Why 1.1 cannot be held to 3 %: moving the printed point by its rounding (0.005 cm)
    changes our -Y current by more than 3 %."""
    p0 = np.array(ref.TABLE_10_2_POINTS_CM[0]) / 100
    pts = np.array([p0 + d * 5e-5 for d in np.vstack([np.zeros(3), np.eye(3), -np.eye(3)])])
    B, D = mw.dipole_matrices(system, pts)
    r = st.no_skid_batch(B, D, system.seed_moment, ref.TABLE_10_2_DIRECTIONS[0])
    iy = r.currents[:, 2]
    assert (iy.max() - iy.min()) / iy[0] > 0.03


def test_table_10_3_example_1_6(tabset):
    """Example 1.6: G singular (to the precision of the printed direction) and eq 10.15
    gives a negative alpha: reported as no aligned solution, alpha within 0.1 of -4.18."""
    s = tabset.none[5]
    assert s.status == st.STATUS_NONE
    assert abs(s.alpha - (-4.18)) <= 0.1
    assert np.all(np.isnan(s.currents))
    assert "no properly aligned solution" in s.reason
    # alpha_opt of eq 10.13 converges to eq 10.15 as G becomes singular: with a rank
    # tolerance below sigma_min/sigma_max the regular route gives alpha_opt ~ the same value
    B, D = mw.dipole_matrices(mw.load_mss(), np.array(ref.TABLE_10_2_POINTS_CM[5]) / 100)
    r = st.no_skid(B[0], D[0], 0.016, ref.TABLE_10_2_DIRECTIONS[5], rank_rtol=1e-9)
    assert r.status == st.STATUS_UNHELD and r.sigma_ratio < 1e-4  # alpha = 0: unheld
    assert r.alpha_opt == pytest.approx(s.alpha, abs=1e-3)
    assert r.alpha == 0.0 and np.max(np.abs(r.currents)) > 1e5  # the meaningless number


# ---------------------------------------------------------------------------------------
# Table 10.4 (limited skid, 20 degrees, eqs 10.17-10.24)
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("k", range(6))
def test_table_10_4(tabset, BD, k):
    """Table 10.4: our solution is at least as cheap (i'i) as the published one within 1 %,
    produces the unit force on the aligned seed (1e-9) and respects the 20-degree cone
    (eq 10.24) with the seed stably along -f_hat."""
    cur, a, sk = ref.TABLE_10_4[f"2.{k + 1}"]
    s = tabset.limited[k]
    B, D = BD[0][k], BD[1][k]
    f = st.unit_vectors(ref.TABLE_10_2_DIRECTIONS[k])
    assert s.cost <= 1.01 * float(np.sum(np.square(cur)))
    assert np.allclose(
        st.seed_force(B, D, 0.016, s.currents)
        if s.alpha > 0
        else st.force_rows(D, -0.016 * st.skid_direction(f, *np.radians(s.eps_deg))) @ s.currents,
        f,
        atol=1e-9,
    )
    e1, e2 = np.radians(s.eps_deg)
    assert e1**2 + e2**2 <= np.radians(20.0) ** 2 * (1 + 1e-9)
    fh = st.skid_direction(f, e1, e2)
    assert np.allclose(B @ s.currents, -s.alpha * fh, atol=1e-9)
    assert s.skid_angle_deg <= 20.0 + 1e-9


def test_table_10_4_example_2_5_is_no_skid(tabset):
    """Example 2.5 'remains unchanged': the limited-skid optimum is the no-skid solution 1.5
    (skid angle ~0, same currents within 0.1 %)."""
    s = tabset.limited[4]
    assert s.skid_angle_deg < 0.05
    assert np.allclose(s.currents, tabset.none[4].currents, rtol=1e-3, atol=0.5)


# ---------------------------------------------------------------------------------------
# Table 10.5 (unlimited skid, eqs 10.1-10.4)
# ---------------------------------------------------------------------------------------


def test_table_10_5_row_3_2_print_error(BD):
    """Table 10.5 row 3.2 prints +Z = 2290; the physics gives ~290: the printed vector does
    not produce the unit force on the aligned seed, the repaired one does (to 3 %)."""
    B, D = BD[0][1], BD[1][1]
    f = st.unit_vectors(ref.TABLE_10_2_DIRECTIONS[1])
    printed = np.array(ref.TABLE_10_5["3.2"][0], float)
    repaired = np.array(ref.TABLE_10_5_REPAIRED["3.2"][0], float)
    assert np.linalg.norm(st.seed_force(B, D, 0.016, printed) - f) > 0.5
    assert np.linalg.norm(st.seed_force(B, D, 0.016, repaired) - f) < 0.03


@pytest.mark.parametrize("k", range(6))
def test_table_10_5(tabset, BD, k):
    """Table 10.5: currents up to the sign of the whole vector within 2 % of the largest
    current of the row and each within 3 % (2 % for all but the four small entries listed
    in the module docstring); alpha within 1 %; skid angle of the published sign within
    0.5 degree; at least two distinct local minima found (row 3.2 +Z repaired to 290)."""
    cur, a, sk = ref.TABLE_10_5_REPAIRED[f"3.{k + 1}"]
    cur = np.array(cur, float)
    s = tabset.unlimited[k]
    c, sgn = mw.sign_matched(s.currents, cur)
    scale = np.max(np.abs(cur))
    assert np.max(np.abs(c - cur)) <= 0.02 * scale
    strict = {2: (0, 3), 3: (3,), 5: (4,)}.get(k, ())
    for j in range(6):
        if cur[j] == 0:
            assert abs(c[j]) <= 0.02 * scale
        else:
            tol = 0.03 if j in strict else 0.02
            assert abs(c[j] / cur[j] - 1) <= tol, (j, c[j], cur[j])
    assert abs(s.alpha / a - 1) <= 0.01
    ang = s.skid_angle_deg if sgn > 0 else 180.0 - s.skid_angle_deg
    assert abs(ang - sk) <= 0.5
    assert s.n_minima >= 2
    # force on the aligned seed: exact
    B, D = BD[0][k], BD[1][k]
    assert np.allclose(
        st.seed_force(B, D, 0.016, s.currents),
        st.unit_vectors(ref.TABLE_10_2_DIRECTIONS[k]),
        atol=1e-9,
    )


def test_unlimited_newton_agrees_with_sphere(BD):
    """Independent check: the orientation-sphere form of the unlimited problem gives the
    same optimum as Newton on eqs 10.4 (example 3.1; cost 1e-6 rel, currents 1e-3 rel)."""
    B, D = BD[0][0], BD[1][0]
    f = ref.TABLE_10_2_DIRECTIONS[0]
    s = unlimited_skid(B, D, 0.016, f, n_starts=120)
    sph = unlimited_skid_sphere(B, D, 0.016, f, n_grid=6000)
    c, _ = mw.sign_matched(sph["currents"], s.currents)
    assert sph["cost"] / sph["alpha"] == pytest.approx(s.cost / s.alpha, rel=1e-6)
    assert np.allclose(c, s.currents, rtol=1e-3, atol=0.5)


# ---------------------------------------------------------------------------------------
# properties on the real MSS (hypothesis)
# ---------------------------------------------------------------------------------------

points_cm = hs.tuples(hs.floats(-10, 10), hs.floats(-10, 10), hs.floats(-14, 6))
dirs = hs.tuples(hs.floats(-1, 1), hs.floats(-1, 1), hs.floats(-1, 1)).filter(
    lambda v: np.linalg.norm(v) > 0.1
)


@settings(max_examples=25)
@given(p=points_cm, f=dirs)
def test_property_no_skid_mss(system, p, f):
    """Anywhere in the operating region: no-skid currents (alpha_min = 0.5 T/N) give the
    unit force on the aligned seed to 1e-9 relative and the seed stably anti-parallel to f."""
    B, D = mw.dipole_matrices(system, np.array(p) / 100)
    B, D = B[0], D[0]
    fu = st.unit_vectors(f)
    r = st.no_skid(B, D, system.seed_moment, fu, alpha_min=0.5)
    if r.status == st.STATUS_NONE:
        assert not np.isfinite(r.cost) and r.rank < 6
        return
    F = st.seed_force(B, D, system.seed_moment, r.currents)
    assert np.linalg.norm(F - fu) <= 1e-9
    assert np.allclose(r.field_direction, -fu, atol=1e-9)


@settings(max_examples=8)
@given(p=points_cm, f=dirs)
def test_property_unlimited_mss(system, p, f):
    """Unlimited skid anywhere in the region: unit force on the aligned seed (1e-9) and no
    costlier (C = i'i/|Bi|) than the best limited-skid (10 degrees) solution with the
    alpha of that solution (the free orientation can only help)."""
    B, D = mw.dipole_matrices(system, np.array(p) / 100)
    B, D = B[0], D[0]
    fu = st.unit_vectors(f)
    u = unlimited_skid(B, D, system.seed_moment, fu, n_starts=80)
    assert np.linalg.norm(st.seed_force(B, D, system.seed_moment, u.currents) - fu) <= 1e-9
    lim = limited_skid(B, D, system.seed_moment, fu, 10.0, alpha_min=0.5, grid_step_deg=1.0)
    if lim.ok:
        assert u.cost / u.alpha <= lim.cost / lim.alpha * (1 + 1e-6)


# ---------------------------------------------------------------------------------------
# direction maps and workspace slices (section 10.2.1)
# ---------------------------------------------------------------------------------------


def test_direction_map_marks_singular_set(system):
    """Every point has singular no-skid directions (section 10.2.1): on a direction map the
    no-skid norm spans orders of magnitude and some directions are (near) singular; the
    limited- and unlimited-skid maps are finite and no costlier in median."""
    m = mw.direction_map((2.88, 2.09, -2.89), system, ntheta=7, nphi=12, n_starts=6)
    ns = m.norm["none"]
    assert np.nanmax(np.where(np.isfinite(ns), ns, np.nan)) / np.nanmin(ns) > 10
    assert np.all(np.isfinite(m.norm["unlimited"]))
    assert np.median(m.norm["limited"]) <= np.median(ns)
    assert m.singular.shape == ns.shape and m.sigma_ratio.min() < 0.01


@pytest.mark.parametrize("p_cm", [(0, 5, 0), (7, 0, 0), (0, 0, -5)])
def test_axes_are_singular_for_every_direction(system, p_cm):
    """On a coordinate axis (two mirror planes of the helmet meet) the no-skid G is singular
    for every force direction (relative singular value at round-off)."""
    B, D = mw.dipole_matrices(system, np.array(p_cm) / 100)
    r = st.no_skid_batch(B[0], D[0], system.seed_moment, mw.generic_directions(16))
    assert np.all(r.sigma_ratio < 1e-12) and np.all(r.rank == 5)


def test_workspace_slice_small(system):
    sl = mw.workspace_slice(
        "z",
        -3.0,
        n=3,
        system=system,
        modes=("none", "unlimited"),
        directions=mw.generic_directions(4),
        n_starts=6,
    )
    assert sl.norm["none"].shape == (3, 3, 4) and sl.worst["unlimited"].shape == (3, 3, 4)
    ok = np.isfinite(sl.norm["none"])
    assert np.all(sl.worst["none"][ok] <= sl.norm["none"][ok] + 1e-9)
    assert np.all(np.isfinite(sl.norm["unlimited"]))
    with pytest.raises(ConfigError, match="plane"):
        mw.workspace_slice("w", 0.0, system=system)


# ---------------------------------------------------------------------------------------
# readings of Table 10.1 (why the remaining misses stay: docs/mss.md, "Readings tried")
# ---------------------------------------------------------------------------------------


def _loop_sum_BD(system, model, points_m, n=12, h=2e-4):
    """B (npts, 3, 6) T/A and D (npts, 3, 3, 6) T/(A m) of the six coils written as sums of
    circular filaments (elliptic-integral loop field; D by 4th-order central differences),
    independent of magsus.fields.  ``model``: "thick" (uniform density over the winding
    cross-section, Gauss-Legendre n x n), "filament" (one loop at the mean radius, mid-plane),
    "sheet" (a current sheet at the mean radius over the coil thickness), "disc" (a flat
    annulus at the mid-plane)."""
    from scipy.special import ellipe, ellipk

    from magsus.constants import MU0

    x, w = np.polynomial.legendre.leggauss(n)

    def filaments(c):
        ri, ro, t = c.inner_radius, c.outer_radius, c.height
        rm = 0.5 * (ri + ro)
        if model == "thick":
            R, Z = np.meshgrid(rm + 0.5 * (ro - ri) * x, 0.5 * t * x, indexing="ij")
            return R.ravel(), Z.ravel(), np.outer(w, w).ravel() / 4
        if model == "filament":
            return np.array([rm]), np.array([0.0]), np.array([1.0])
        if model == "sheet":
            return np.full(n, rm), 0.5 * t * x, w / 2
        return rm + 0.5 * (ro - ri) * x, np.zeros(n), w / 2  # disc

    def field(c, pts):
        ax = np.array(c.axis)
        d = pts - np.array(c.position)
        z = d @ ax
        rv = d - z[:, None] * ax
        rho = np.linalg.norm(rv, axis=1)
        Br, Bz = 0.0, 0.0
        for a, z0, wk in zip(*filaments(c)):
            zz = z - z0
            den = (a + rho) ** 2 + zz**2
            m = 4 * a * rho / den
            K, E = ellipk(m), ellipe(m)
            q = (a - rho) ** 2 + zz**2
            k0 = MU0 / (2 * np.pi) / np.sqrt(den)
            Bz = Bz + wk * k0 * (K + (a * a - rho**2 - zz**2) / q * E)
            Br = Br + wk * k0 * zz / rho * (-K + (a * a + rho**2 + zz**2) / q * E)
        return Br[:, None] * rv / rho[:, None] + Bz[:, None] * ax

    coils = system.coils()
    N = system.turns
    pts = np.atleast_2d(points_m)

    def allB(p):
        return np.stack([field(c, p) for c in coils], -1) * N

    B = allB(pts)
    D = np.zeros((len(pts), 3, 3, 6))
    for j in range(3):
        e = np.zeros(3)
        e[j] = h
        D[:, j] = (
            8 * (allB(pts + e) - allB(pts - e)) - (allB(pts + 2 * e) - allB(pts - 2 * e))
        ) / (12 * h)
    return B, D


def _table_misses(B, D, n_starts=40):
    """Largest relative current error: Table 10.3 example 1.1, examples 1.2-1.5, and
    Table 10.5 (non-zero entries, sign of the whole vector matched, 3.2 repaired)."""
    e11 = e3 = e5 = 0.0
    for k in range(5):
        s = st.no_skid(B[k], D[k], 0.016, ref.TABLE_10_2_DIRECTIONS[k])
        rel = np.max(np.abs(s.currents / np.array(ref.TABLE_10_3[f"1.{k + 1}"][0]) - 1))
        if k == 0:
            e11 = rel
        else:
            e3 = max(e3, rel)
    for k in range(6):
        pub = np.array(ref.TABLE_10_5_REPAIRED[f"3.{k + 1}"][0], float)
        u = unlimited_skid(B[k], D[k], 0.016, ref.TABLE_10_2_DIRECTIONS[k], n_starts=n_starts)
        c, _ = mw.sign_matched(u.currents, pub)
        nz = pub != 0
        e5 = max(e5, float(np.max(np.abs(c[nz] / pub[nz] - 1))))
    return e11, e3, e5


def test_independent_loop_sum_reproduces_engine(system, BD):
    """The thick-winding filament sum (independent of magsus.fields) gives the engine's B to
    1e-12 and D to 1e-8 relative at the Table 10.2 points."""
    B, D = _loop_sum_BD(system, "thick", np.array(ref.TABLE_10_2_POINTS_CM) / 100)
    assert np.max(np.abs(B - BD[0])) <= 1e-12 * np.max(np.abs(BD[0]))
    assert np.max(np.abs(D - BD[1])) <= 1e-8 * np.max(np.abs(BD[1]))


@pytest.fixture(scope="module")
def printed_misses(BD):
    return _table_misses(*BD)


def test_printed_reading_misses(printed_misses):
    """The misses with the printed Table 10.1 reading (docs/mss.md): 1.1 4.4 %, 1.2-1.5
    within 1.6 %, Table 10.5 within 2.92 % (3.6 -Z)."""
    e11, e3, e5 = printed_misses
    assert 0.03 < e11 < 0.045 and e3 < 0.016 and 0.02 < e5 < 0.0295


def _scaled(BD, nxy, nz, system):
    s = np.repeat(np.array([nxy, nxy, nz]) / system.turns[[0, 2, 4]], 2)
    return BD[0] * s, BD[1] * s


def _moved(system, dxy, dz):
    """Dipole matrices with the X/Y (Z) coil centres moved by dxy (dz) m along their axes."""
    from dataclasses import replace

    from magsus.fields import field_tensors

    coils = []
    for c, d in zip(system.coils(), (dxy, dxy, dxy, dxy, dz, dz)):
        pos = np.array(c.position)
        coils.append(replace(c, position=tuple(pos + d * np.sign(pos))))
    try:
        ft = field_tensors(coils, np.array(ref.TABLE_10_2_POINTS_CM) / 100, order=1)
    except TypeError:  # a field engine without the order keyword
        ft = field_tensors(coils, np.array(ref.TABLE_10_2_POINTS_CM) / 100)
    N = system.turns
    return np.einsum("cpi,c->pic", ft.B, N), np.einsum("cpij,c->pjic", ft.grad, N)


PITCH_SQUARE = 1 / np.sqrt(207.2e4)  # m, square packing
PITCH_HEX = np.sqrt(2 / (np.sqrt(3) * 207.2e4))  # m, hexagonal (axial pitch)


def _layers(rule, pack):
    f = {"floor": np.floor, "round": np.round, "ceil": np.ceil}[rule]
    pz = PITCH_SQUARE if pack == "square" else PITCH_HEX
    pr = pz if pack == "square" else pz * np.sqrt(3) / 2
    return f(0.046 / pr) * f(0.0701 / pz), f(0.045 / pr) * f(0.0372 / pz)


@pytest.mark.parametrize(
    "reading",
    [
        "gap between coil centres",
        "gap between outer faces",
        "filament at mean radius",
        "current sheet",
        "flat disc",
        *[f"whole layers {p} {r}" for p in ("square", "hex") for r in ("floor", "round", "ceil")],
    ],
)
def test_no_alternative_reading_fits_all(system, BD, printed_misses, reading):
    """Each alternative reading of Table 10.1 (gap definition, coil model, turns rounded to
    whole layers of a 207.2 turns/cm^2 winding) misses at least one acceptance tolerance
    (3 % Table 10.3, 2 % Table 10.5) by more than the printed reading does: no reading makes
    all examples fit."""
    t = system.pairs
    if reading == "gap between coil centres":
        B, D = _moved(system, -t.x.thickness / 2, -t.z.thickness / 2)
    elif reading == "gap between outer faces":
        B, D = _moved(system, -t.x.thickness, -t.z.thickness)
    elif reading.startswith("whole layers"):
        _, _, pack, rule = reading.split()
        B, D = _scaled(BD, *_layers(rule, pack), system)
    else:
        model = {
            "filament at mean radius": "filament",
            "current sheet": "sheet",
            "flat disc": "disc",
        }[reading]
        B, D = _loop_sum_BD(system, model, np.array(ref.TABLE_10_2_POINTS_CM) / 100)
    e11, e3, e5 = _table_misses(B, D)
    worst = max(e11 / 0.03, e3 / 0.03, e5 / 0.02)
    assert worst > 1.0
    assert worst > max(printed_misses[0] / 0.03, printed_misses[1] / 0.03, printed_misses[2] / 0.02)


def test_least_squares_diagnostic_is_not_a_reading(system, BD):
    """Diagnostic, not adopted: X/Y coils 0.68 mm closer and 0.60 % fewer Z turns (a
    least-squares fit, no reading of Table 10.1 gives it) bring 1.1-1.5 within 2 % and
    Table 10.5 within 1 % except 3.6 -Z (rounding-sensitive, still 3.3 % off) and move the
    1.5 alpha from 0.926 to 0.854 (published 0.85)."""
    B, D = _moved(system, -0.68e-3, 0.0)
    B, D = _scaled((B, D), system.turns[0], system.turns[4] * (1 - 0.006), system)
    e11, e3, e5 = _table_misses(B, D)
    assert e11 < 0.02 and e3 < 0.01 and 0.03 < e5 < 0.035
    assert st.no_skid(B[4], D[4], 0.016, ref.TABLE_10_2_DIRECTIONS[4]).alpha == pytest.approx(
        0.85, abs=0.01
    )


def test_table_10_5_rounding_sensitivity_3_6(system):
    """Why 3.6 -Z (88 vs 91) is not held to 2 %: moving the printed point by its rounding
    (0.005 cm) or the printed direction by its rounding (0.0005) along one coordinate changes
    our -Z current by more than 2 %."""
    p0 = np.array(ref.TABLE_10_2_POINTS_CM[5]) / 100
    f0 = np.array(ref.TABLE_10_2_DIRECTIONS[5])
    E = np.vstack([np.eye(3), -np.eye(3)])
    pts = np.vstack([p0, p0 + 5e-5 * E, np.repeat(p0[None], 6, 0)])
    dirs = np.vstack([f0, np.repeat(f0[None], 6, 0), f0 + 5e-4 * E])
    B, D = mw.dipole_matrices(system, pts)
    pub = np.array(ref.TABLE_10_5["3.6"][0], float)
    iz = [
        mw.sign_matched(unlimited_skid(B[j], D[j], 0.016, dirs[j], n_starts=40).currents, pub)[0][4]
        for j in range(13)
    ]
    assert (max(iz) - min(iz)) / iz[0] > 0.02
