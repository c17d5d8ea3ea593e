"""Equilibrium currents of the planar-array suspension (NASA TP-3229, Groom & Britcher 1992).

* the equilibrium B_xz comes from the configured core (eq 52, B_xz = m_c g/(v M_x),
  g = 9.81 m/s^2), so the vertical force v M_x B_xz (eqs 15, 52) equals the weight m_c g to
  1e-6 relative for any core; only the Table A1 core keeps the paper's printed
  0.096 T/m (p. 10), and ``core.bxz_equilibrium`` or the ``bxz`` argument impose a value;
* at any yaw the currents of eq 57 give, in suspended-element axes, By = Bz = Bxx = Bxy = 0
  and the wanted Bxz (eqs 51-52): no torque, no horizontal force, a vertical force v M Bxz
  (eqs 11, 15); they sum to zero; random layouts of N >= 5 coils do the same through the
  field engine, and equally spaced identical coils always leave the B_x-null system rank 5;
* the least-max currents (linear program, p. 9) satisfy K I = b to 1e-9 relative to max|b|
  whatever the units of K and b, are homogeneous in them and never exceed the minimum-2-norm
  currents;
* bad arguments of equilibrium/analyze/yaw_sweep/bx_null give ConfigError naming the
  argument and unit, never a ZeroDivisionError, scipy ValueError or LinAlgError.
"""

import json
import math
from functools import cache

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from magsus.errors import ConfigError, InfeasibleError
from magsus.reference.tp3229 import EQ_52_BXZ, TABLE_A1_CORE
from magsus.systems import planar_array as su
from magsus.systems.planar_array.schema import CoilsConfig, CoreConfig, LgmssSystem, load_lgmss
from tests.systems.planar_array.helpers import builtin, core_toml, with_core

G = su.G_TP3229  # 9.81 m/s^2, as TP-3229
seeds = st.integers(0, 2**31 - 1)
BXZ = EQ_52_BXZ  # the printed 0.096 T/m, the default B_xz of the planar-array functions


@cache
def _coeffs(n: int, fields: str):
    return su.coefficients(builtin(n), fields)


def _force_torque(coeffs, currents, core, yaw=0.0):
    """Force (eq 15: v M_x dB/dx) and torque (eq 11: v M_x e_x x B) on the core from the
    per-coil tensors in suspended-element axes, independent of the eq 54 rows; N, N m."""
    b, g, _ = su.body_frame(coeffs, yaw)
    bb = currents @ b[0]
    gg = np.einsum("n,nij->ij", currents, g[0])
    return core.moment * gg @ np.array([1.0, 0.0, 0.0]), core.moment * np.cross([1.0, 0.0, 0.0], bb)


# ------------------------------------------------------------------ B_xz of the core (eq 52)
@settings(max_examples=30, deadline=None)
@given(
    n=st.sampled_from([5, 6, 7, 8]),
    lm=st.floats(-1.0, 1.0),
    lv=st.floats(-1.0, 1.0),
    lmag=st.floats(-0.5, 0.5),
    yaw=st.floats(-math.pi, math.pi),
)
def test_equilibrium_carries_the_weight_of_any_core(n, lm, lv, lmag, yaw):
    """Any core (mass, volume, magnetization x 10^[-1, 1]): vertical force = m_c g to 1e-6
    relative, no horizontal force or torque (eqs 11, 15, 51, 52), also the yaw sweep."""
    a1 = TABLE_A1_CORE
    s = with_core(
        n,
        mass=a1["mass"] * 10**lm,
        volume=a1["volume"] * 10**lv,
        magnetization=a1["magnetization"] * 10**lmag,
    )
    core = su.CoreParameters.from_system(s)
    assume(not core.is_table_a1)
    res = su.analyze(s, coeffs=_coeffs(n, "published"))
    assert res.bxz.origin == "eq 52"
    assert res.bxz.value == pytest.approx(core.mass * G / core.moment, rel=1e-12)
    assert res.bxz.weight_fraction == pytest.approx(1.0, rel=1e-12)
    weight = core.mass * G
    force, torque = _force_torque(res.coefficients, res.equilibrium.currents, core)
    assert force[2] == pytest.approx(weight, rel=1e-6)
    assert np.abs(force[:2]).max() <= 1e-9 * weight
    assert np.abs(torque).max() <= 1e-9 * weight
    assert res.uncontrolled["Bxz"] == pytest.approx(res.bxz.value, rel=1e-12)
    # the yaw sweep uses the same core's B_xz (eq 57 at theta_z)
    ys = su.yaw_sweep(res.coefficients, core, np.array([yaw]), modes=False)
    fy, ty = _force_torque(res.coefficients, ys.currents[0], core, yaw)
    assert fy[2] == pytest.approx(weight, rel=1e-6)
    assert np.abs(ty).max() <= 1e-9 * weight


def test_doubling_the_mass_doubles_the_lift_geometry_fields():
    """6 coils, geometry fields, twice the Table A1 mass: the currents lift 2 m_c g, both
    through the per-coil tensors in body axes (eqs 15, 52) and fed to the field engine as
    ampere-turns (1e-6 relative; not the paper's 0.096 T/m, which carries one m_c g)."""
    from magsus.fields import field_map

    s = with_core(6, mass=2 * 23.11)
    core = su.CoreParameters.from_system(s)
    res = su.analyze(s, "geometry")
    _, g, _ = su.body_frame(res.coefficients, 0.0)
    fz_body = core.moment * np.einsum("n,nij->ij", res.equilibrium.currents, g[0])[2, 0]
    assert fz_body == pytest.approx(core.mass * G, rel=1e-6)
    fm = field_map(
        su.coil_array(s), np.zeros((1, 3)), res.equilibrium.currents * s.coils.ampere_turns_max
    )
    fz = core.moment * fm.grad[0][0, 2]
    assert fz == pytest.approx(2 * 23.11 * G, rel=1e-6)
    # currents are linear in B_xz: twice eq 52 of Table A1, relative to the paper's 0.096
    base = su.analyze(builtin(6), "geometry")
    ratio = res.equilibrium.currents / base.equilibrium.currents
    np.testing.assert_allclose(
        ratio, 2 * su.CoreParameters.from_system(builtin(6)).bxz_required() / 0.096, rtol=1e-9
    )


@pytest.mark.parametrize("n", [5, 6, 7, 8])
def test_built_in_systems_keep_the_printed_bxz(n):
    """TP-3229 p. 10: B_xz = 0.096 T/m for the Table A1 core; eq 52 gives 0.09607, which
    rounds to it (half a unit of the 3rd decimal); the report says so and what fraction
    of the weight the printed value carries (0.096/0.09607 = 0.99923)."""
    res = su.analyze(builtin(n), "published")
    assert res.bxz.origin == "TP-3229" and res.bxz.value == 0.096
    assert res.bxz.eq52 == pytest.approx(0.096, abs=5e-4)
    assert res.bxz.weight_fraction == pytest.approx(0.096 / res.bxz.eq52, rel=1e-12)
    assert "0.096" in json.dumps(res.to_dict()["bxz_equilibrium"])
    assert res.equilibrium.bxz == 0.096


def test_same_mass_to_moment_ratio_is_table_a1():
    """Only m_c/(v M_x) enters eq 52: a core twice as heavy and twice as large is Table A1's
    for B_xz; a core 1e-6 heavier is not."""
    assert su.CoreParameters.from_system(
        with_core(5, mass=2 * 23.11, volume=2 * 2.4711e-3)
    ).is_table_a1
    assert not su.CoreParameters.from_system(with_core(5, mass=23.11 * (1 + 1e-6))).is_table_a1


def test_bxz_given_in_the_file_or_argument(tmp_path):
    p = core_toml(5, tmp_path, {"bxz_equilibrium": "bxz_equilibrium = 0.1"})
    s = load_lgmss(p)
    res = su.analyze(s, "published")
    assert res.bxz.origin == "system file" and res.bxz.value == 0.1
    assert res.uncontrolled["Bxz"] == pytest.approx(0.1, rel=1e-12)
    assert res.bxz.weight_fraction == pytest.approx(0.1 / res.bxz.eq52, rel=1e-12)
    arg = su.analyze(builtin(5), "published", bxz=0.05)
    assert arg.bxz.origin == "argument"
    assert arg.uncontrolled["Bxz"] == pytest.approx(0.05, rel=1e-12)


# ------------------------------------------------------------------ least-max currents (LP)
@settings(max_examples=60, deadline=None)
@given(seeds, st.integers(5, 10), st.floats(-8, 8), st.floats(-8, 8))
def test_min_inf_norm_feasible_and_homogeneous_in_units(seed, n, lk, lb):
    """K I = b to 1e-9 relative for K and b in any units (x 10^[-8, 8]); max|I| is
    homogeneous, max|I(c K, d b)| = (d/c) max|I(K, b)| (1e-9 relative), and no larger than
    the minimum-2-norm solution's."""
    rng = np.random.default_rng(seed)
    K = rng.standard_normal((5, n))
    b = rng.standard_normal(5)
    c, d = 10.0**lk, 10.0**lb
    I0, _ = su.min_inf_norm_currents(K, b)
    I, _ = su.min_inf_norm_currents(c * K, d * b)
    assert np.abs(c * K @ I - d * b).max() <= 1e-9 * np.abs(d * b).max()
    assert np.abs(I).max() == pytest.approx(d / c * np.abs(I0).max(), rel=1e-9)
    assert np.abs(I).max() <= np.abs(su.solve_currents(c * K, d * b)).max() * (1 + 1e-9)


@settings(max_examples=30, deadline=None)
@given(seeds, st.integers(5, 10), st.lists(st.floats(-4, 4), min_size=5, max_size=5))
def test_min_inf_norm_invariant_under_row_units(seed, n, lrows):
    """Each field row in its own unit (T, mT, T/m ...): D K I = D b has the same least-max
    currents (max|I| to 1e-9 relative) and they solve K I = b (1e-9 relative)."""
    rng = np.random.default_rng(seed)
    K = rng.standard_normal((5, n))
    b = rng.standard_normal(5)
    D = 10.0 ** np.array(lrows)
    I0, _ = su.min_inf_norm_currents(K, b)
    I, _ = su.min_inf_norm_currents(D[:, None] * K, D * b)
    assert np.abs(K @ I - b).max() <= 1e-9 * np.abs(b).max()
    assert np.abs(I).max() == pytest.approx(np.abs(I0).max(), rel=1e-9)


@given(seeds, st.integers(5, 10), st.floats(-3, 3))
def test_min_inf_norm_feasible_and_homogeneous_in_b(seed, n, lb):
    """The linear program for the least-max currents: K I = b (1e-9 relative), max |I| no
    larger than the minimum-2-norm solution's, and homogeneous in b (I(c b) = c I(b) in
    max-norm, 1e-7 relative)."""
    rng = np.random.default_rng(seed)
    K = rng.standard_normal((5, n))
    b = rng.standard_normal(5)
    I, _ = su.min_inf_norm_currents(K, b)
    assert np.abs(K @ I - b).max() < 1e-9 * np.abs(b).max()
    assert np.abs(I).max() <= np.abs(su.solve_currents(K, b)).max() * (1 + 1e-9)
    c = 10.0**lb
    Ic, _ = su.min_inf_norm_currents(K, c * b)
    assert np.abs(Ic).max() == pytest.approx(c * np.abs(I).max(), rel=1e-7)


def test_min_inf_norm_small_coefficients():
    """K ~ 1e-6 (T per A rather than per I_max), below the solver's absolute feasibility
    tolerance: the currents still meet K I = b to 1e-9 relative and are 1e6 x the optimum
    with K ~ 1 (1e-9)."""
    rng = np.random.default_rng(195)
    K = 1e-6 * rng.standard_normal((5, 8))
    b = 10 * rng.standard_normal(5)
    I, _ = su.min_inf_norm_currents(K, b)
    assert np.abs(K @ I - b).max() < 1e-9 * np.abs(b).max()
    I1, _ = su.min_inf_norm_currents(K * 1e6, b)
    assert np.abs(I).max() == pytest.approx(1e6 * np.abs(I1).max(), rel=1e-9)


def test_min_inf_norm_checks_the_solver_answer(monkeypatch):
    """A solver answer that misses K I = b is not returned: InfeasibleError says why."""
    import scipy.optimize

    real = scipy.optimize.linprog

    def sloppy(*args, **kwargs):
        res = real(*args, **kwargs)
        res.x = res.x * (1 + 1e-5)
        return res

    monkeypatch.setattr(scipy.optimize, "linprog", sloppy)
    rng = np.random.default_rng(3)
    with pytest.raises(InfeasibleError, match="misses K I = b"):
        su.min_inf_norm_currents(rng.standard_normal((5, 7)), rng.standard_normal(5))


def test_min_inf_norm_infeasible_and_bad_input():
    rng = np.random.default_rng(0)
    K = rng.standard_normal((5, 6))
    Kz = K.copy()
    Kz[2] = 0.0
    with pytest.raises(InfeasibleError, match="row"):
        su.min_inf_norm_currents(Kz, np.ones(5))
    # a zero row with a zero requirement is vacuous
    I, _ = su.min_inf_norm_currents(Kz, np.array([1.0, 1.0, 0.0, 1.0, 1.0]))
    assert np.abs(Kz @ I - [1, 1, 0, 1, 1]).max() < 1e-12
    # rank 4: row 5 = row 1, inconsistent b
    Kr = K.copy()
    Kr[4] = Kr[0]
    with pytest.raises(InfeasibleError):
        su.min_inf_norm_currents(Kr, np.array([1.0, 0.0, 0.0, 0.0, 2.0]))
    I, _ = su.min_inf_norm_currents(K, np.zeros(5))
    assert not np.any(I)
    for bad_k, bad_b in ((K * np.nan, np.ones(5)), (K, np.ones(4)), (K[0], np.ones(5))):
        with pytest.raises(ConfigError):
            su.min_inf_norm_currents(bad_k, bad_b)


# ------------------------------------------------------------------ bad arguments
BAD_BXZ = [0.0, -0.096, math.nan, math.inf, -math.inf, "0.096", None, True, [0.096]]
BAD_YAW = [math.nan, math.inf, -math.inf, "0", None, [0.0, 1.0]]


@pytest.mark.parametrize("bxz", BAD_BXZ)
def test_equilibrium_bad_bxz(bxz):
    with pytest.raises(ConfigError, match=r"bxz.*T/m"):
        su.equilibrium(_coeffs(6, "published"), bxz=bxz)


@pytest.mark.parametrize("yaw", BAD_YAW)
def test_equilibrium_bad_yaw(yaw):
    with pytest.raises(ConfigError, match=r"yaw.*rad"):
        su.equilibrium(_coeffs(6, "published"), yaw=yaw)


@settings(max_examples=40, deadline=None)
@given(
    st.one_of(st.floats(max_value=0.0), st.just(math.nan), st.just(math.inf)),
    st.one_of(
        st.floats(allow_nan=False, allow_infinity=False, min_value=-10, max_value=10),
        st.just(math.nan),
        st.just(-math.inf),
    ),
)
def test_bad_arguments_always_config_error(bxz, yaw):
    """Never a traceback: every non-positive or non-finite B_xz, with any yaw, gives one
    ConfigError (from equilibrium, analyze, bx_null and yaw_sweep)."""
    co = _coeffs(5, "published")
    core = su.CoreParameters.from_system(builtin(5))
    with pytest.raises(ConfigError):
        su.equilibrium(co, bxz=bxz, yaw=yaw)
    with pytest.raises(ConfigError):
        su.analyze(builtin(5), coeffs=co, bxz=bxz)
    with pytest.raises(ConfigError):
        su.bx_null(co, bxz)
    with pytest.raises(ConfigError):
        su.yaw_sweep(co, core, np.array([0.0, yaw]), bxz=bxz, modes=False)


@pytest.mark.parametrize("yaw", [math.nan, np.array([0.0, math.inf]), "x", np.zeros((2, 2))])
def test_yaw_sweep_bad_yaw(yaw):
    core = su.CoreParameters.from_system(builtin(5))
    with pytest.raises(ConfigError, match="yaw"):
        su.yaw_sweep(_coeffs(5, "published"), core, yaw, modes=False)


def test_good_arguments_still_accepted():
    """numpy scalars and ints are numbers; the default is the paper's 0.096 T/m."""
    co = _coeffs(5, "published")
    a = su.equilibrium(co, bxz=np.float64(0.096), yaw=np.int64(0))
    b = su.equilibrium(co, bxz=0.096, yaw=0.0)
    c = su.equilibrium(co)
    np.testing.assert_array_equal(a.currents, b.currents)
    np.testing.assert_array_equal(c.currents, b.currents)


# ------------------------------------------------------------------ yaw and random layouts
@settings(max_examples=40)
@given(
    n=st.sampled_from([5, 6, 7, 8]),
    fields=st.sampled_from(["published", "geometry"]),
    yaw_deg=st.floats(0.0, 360.0, allow_nan=False),
)
def test_random_yaw_equilibrium(n, fields, yaw_deg):
    """Eq 57 at a random yaw: no torque (eq 11), only the vertical force v M B_xz (eq 15),
    currents summing to zero, and least-max currents feasible and no larger than the
    minimum-2-norm ones."""
    co, core = _coeffs(n, fields), su.CoreParameters.from_system(builtin(n))
    psi = math.radians(yaw_deg)
    eq = su.equilibrium(co, yaw=psi)
    # body-frame totals by rotating the full tensors (independent of the eq 58 rows)
    b, g, _ = su.body_frame(co, psi)
    bb = eq.currents @ b[0]
    gg = np.einsum("n,nij->ij", eq.currents, g[0])
    torque = core.moment * np.cross([1.0, 0.0, 0.0], bb)  # eq 11
    force = core.moment * gg @ np.array([1.0, 0.0, 0.0])  # eq 15
    np.testing.assert_allclose(torque, 0.0, atol=1e-10)
    np.testing.assert_allclose(force, [0.0, 0.0, core.moment * BXZ], atol=1e-9)
    assert abs(eq.currents.sum()) < 1e-12
    assert eq.inf_norm.max_current <= eq.inf_norm.two_norm_max_current + 1e-9
    # the inf-norm solution is feasible too
    np.testing.assert_allclose(
        su.control_matrix(co, psi) @ eq.inf_norm.currents, su.required_fields(), atol=1e-9
    )


def _layout(angles_deg, ro=0.386, ri=0.173, height=0.493, radius=0.7, equal=False):
    """A random layout; the location radius is raised where needed so that neighbouring
    windings do not overlap (CoilsConfig refuses coils closer than two outer radii)."""
    n = len(angles_deg)
    th = np.radians(np.asarray(angles_deg, dtype=float))
    gap = min(abs(np.sin(0.5 * (a - b))) for i, a in enumerate(th) for b in th[i + 1 :])
    radius = max(radius, 1.001 * ro / gap)
    coils = CoilsConfig(
        count=n,
        outer_radius=ro,
        inner_radius=ri,
        height=height,
        location_radius=radius,
        current_density_max=1.53587e7,
        angles_deg=None if equal else list(angles_deg),
    )
    core = CoreConfig(
        diameter=0.1016,
        length=0.3048,
        mass=23.11,
        inertia=0.6,
        volume=2.4711e-3,
        magnetization=9.54931e5,
        height=0.9144,
    )
    return LgmssSystem(name="random", core=core, coils=coils)


@st.composite
def layouts(draw):
    n = draw(st.integers(5, 8))
    base = np.linspace(0.0, 360.0, n, endpoint=False)
    jitter = draw(st.lists(st.floats(-15.0, 15.0), min_size=n, max_size=n))
    return [float(a + j) for a, j in zip(base, jitter)]


@settings(max_examples=12)
@given(angles=layouts())
def test_random_layout_currents_produce_required_field(angles):
    """Random layouts of N >= 5 coils (geometry fields): the equilibrium currents, fed to
    the field engine as ampere-turns, produce the required field at the core, and the
    open-loop spectrum comes in +/- pairs."""
    from magsus.fields import field_map

    s = _layout(angles)
    res = su.analyze(s, "geometry")
    arr = su.coil_array(s)
    fm = field_map(arr, np.zeros((1, 3)), res.equilibrium.currents * s.coils.ampere_turns_max)
    b, g = fm.B[0], fm.grad[0]
    np.testing.assert_allclose([b[1], b[2], g[0, 0], g[0, 1]], 0.0, atol=1e-9)
    assert g[0, 2] == pytest.approx(BXZ, rel=1e-7)
    lam = np.array([m.eigenvalue for m in res.modes])
    np.testing.assert_allclose(np.sort_complex(lam), np.sort_complex(-lam), atol=1e-8)


@settings(max_examples=10)
@given(
    n=st.integers(6, 9),
    ro=st.floats(0.25, 0.45),
    ratio=st.floats(0.2, 0.8),
    height=st.floats(0.3, 0.6),
    radius=st.floats(0.6, 1.0),
)
def test_equally_spaced_bx_null_always_rank_deficient(n, ro, ratio, height, radius):
    """Equally spaced identical coils: K_x and K_xz are proportional, so the B_x-null system
    is rank 5 whatever the coil size, circle radius or height."""
    s = _layout(
        [360.0 * k / n for k in range(n)],
        ro=ro,
        ri=ro * ratio,
        height=height,
        radius=radius,
        equal=True,
    )
    bx = su.bx_null(su.geometry_coefficients(s))
    assert bx.rank == 5 and not bx.independently_controllable


@settings(max_examples=25)
@given(n=st.sampled_from([5, 6, 7, 8]), yaw_deg=st.floats(0.0, 360.0))
def test_yaw_sweep_matches_single_solves(n, yaw_deg):
    """The vectorized yaw sweep gives the currents of one eq 57 solve at that yaw."""
    co, core = _coeffs(n, "published"), su.CoreParameters.from_system(builtin(n))
    psi = math.radians(yaw_deg)
    ys = su.yaw_sweep(co, core, np.array([psi]), modes=False)
    np.testing.assert_allclose(ys.currents[0], su.equilibrium(co, yaw=psi).currents, atol=1e-12)
