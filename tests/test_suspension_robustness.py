"""Robustness of the planar-array suspension (NASA TP-3229, Groom & Britcher 1992).

Regression tests of three bugs found by property testing:

* the equilibrium B_xz comes from the configured core (eq 52, B_xz = m_c g/(v M_x),
  g = 9.81 m/s^2), so the vertical force v M_x B_xz (eqs 15, 52) equals the weight m_c g to
  1e-6 relative for any core; only the Table A1 core keeps the paper's printed
  0.096 T/m (p. 10), and ``core.bxz_equilibrium`` or the ``bxz`` argument impose a value;
* the least-max currents (linear program, p. 9) satisfy K I = b to 1e-9 relative to max|b|
  whatever the units of K and b (K scaled by 1e-8..1e8, b likewise) and are homogeneous
  (max|I(c K, d b)| = d/c max|I(K, b)| to 1e-9 relative);
* bad arguments of equilibrium/analyze/yaw_sweep/bx_null give ConfigError naming the
  argument and unit, never a ZeroDivisionError, scipy ValueError or LinAlgError.
"""

import json
import math
from functools import cache
from importlib import resources

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from magsus.cli import main
from magsus.errors import ConfigError, InfeasibleError
from magsus.reference.tp3229 import TABLE_A1_CORE
from magsus.systems import planar_array as su
from magsus.systems.planar_array.schema import LgmssSystem, load_lgmss

G = su.G_TP3229  # 9.81 m/s^2, as TP-3229
seeds = st.integers(0, 2**31 - 1)


@cache
def _system(n: int) -> LgmssSystem:
    return load_lgmss(f"lgmss-{n}coil")


@cache
def _coeffs(n: int, fields: str):
    return su.coefficients(_system(n), fields)


def _with_core(n: int, **core) -> LgmssSystem:
    """Built-in n-coil system with core values replaced, validated like a TOML file."""
    d = _system(n).model_dump()
    d["core"].update(core)
    return LgmssSystem.model_validate(d)


def _force_torque(coeffs, currents, core, yaw=0.0):
    """Force (eq 15: v M_x dB/dx) and torque (eq 11: v M_x e_x x B) on the core from the
    per-coil tensors in suspended-element axes, independent of the eq 54 rows; N, N m."""
    b, g, _ = su.body_frame(coeffs, yaw)
    bb = currents @ b[0]
    gg = np.einsum("n,nij->ij", currents, g[0])
    return core.moment * gg @ np.array([1.0, 0.0, 0.0]), core.moment * np.cross([1.0, 0.0, 0.0], bb)


def _toml(n: int, tmp_path, core_lines: dict[str, str], name: str = "custom"):
    """The built-in n-coil TOML with [core] lines replaced (or added), written to a file."""
    text = (resources.files("magsus") / "data" / f"lgmss-{n}coil.toml").read_text()
    lines = text.splitlines()
    core_at = next(i for i, s in enumerate(lines) if s.startswith("[core]"))
    for key, line in core_lines.items():
        hits = [i for i, s in enumerate(lines) if s.split("=")[0].strip() == key]
        if hits:
            lines[hits[0]] = line
        else:
            lines.insert(core_at + 1, line)
    text = "\n".join(lines) + "\n"
    text = text.replace(f'name = "lgmss-{n}coil"', f'name = "{name}"')
    p = tmp_path / f"{name}.toml"
    p.write_text(text)
    return p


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
    s = _with_core(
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
    """The reproducer of the bug: 6 coils, geometry fields, twice the Table A1 mass. The
    currents fed to the field engine as ampere-turns lift 2 m_c g (1e-6 relative)."""
    from magsus.fields import field_map

    s = _with_core(6, mass=2 * 23.11)
    core = su.CoreParameters.from_system(s)
    res = su.analyze(s, "geometry")
    fm = field_map(
        su.coil_array(s), np.zeros((1, 3)), res.equilibrium.currents * s.coils.ampere_turns_max
    )
    fz = core.moment * fm.grad[0][0, 2]
    assert fz == pytest.approx(2 * 23.11 * G, rel=1e-6)
    # currents are linear in B_xz: twice eq 52 of Table A1, relative to the paper's 0.096
    base = su.analyze(_system(6), "geometry")
    ratio = res.equilibrium.currents / base.equilibrium.currents
    np.testing.assert_allclose(
        ratio, 2 * su.CoreParameters.from_system(_system(6)).bxz_required() / 0.096, rtol=1e-9
    )


@pytest.mark.parametrize("n", [5, 6, 7, 8])
def test_built_in_systems_keep_the_printed_bxz(n):
    """TP-3229 p. 10: B_xz = 0.096 T/m for the Table A1 core; eq 52 gives 0.09607, which
    rounds to it (half a unit of the 3rd decimal); the report says so and what fraction
    of the weight the printed value carries (0.096/0.09607 = 0.99923)."""
    res = su.analyze(_system(n), "published")
    assert res.bxz.origin == "TP-3229" and res.bxz.value == 0.096
    assert res.bxz.eq52 == pytest.approx(0.096, abs=5e-4)
    assert res.bxz.weight_fraction == pytest.approx(0.096 / res.bxz.eq52, rel=1e-12)
    assert "0.096" in json.dumps(res.to_dict()["bxz_equilibrium"])
    assert res.equilibrium.bxz == 0.096


def test_same_mass_to_moment_ratio_is_table_a1():
    """Only m_c/(v M_x) enters eq 52: a core twice as heavy and twice as large is Table A1's
    for B_xz; a core 1e-6 heavier is not."""
    assert su.CoreParameters.from_system(
        _with_core(5, mass=2 * 23.11, volume=2 * 2.4711e-3)
    ).is_table_a1
    assert not su.CoreParameters.from_system(_with_core(5, mass=23.11 * (1 + 1e-6))).is_table_a1


def test_bxz_given_in_the_file_or_argument(tmp_path):
    p = _toml(5, tmp_path, {"bxz_equilibrium": "bxz_equilibrium = 0.1"})
    s = load_lgmss(p)
    res = su.analyze(s, "published")
    assert res.bxz.origin == "system file" and res.bxz.value == 0.1
    assert res.uncontrolled["Bxz"] == pytest.approx(0.1, rel=1e-12)
    assert res.bxz.weight_fraction == pytest.approx(0.1 / res.bxz.eq52, rel=1e-12)
    arg = su.analyze(_system(5), "published", bxz=0.05)
    assert arg.bxz.origin == "argument"
    assert arg.uncontrolled["Bxz"] == pytest.approx(0.05, rel=1e-12)


@pytest.mark.parametrize("value", ["-0.096", "0", "nan", "inf", '"0.096"'])
def test_bad_bxz_in_the_file(tmp_path, value):
    p = _toml(5, tmp_path, {"bxz_equilibrium": f"bxz_equilibrium = {value}"})
    with pytest.raises(ConfigError) as exc:
        load_lgmss(p)
    assert "core.bxz_equilibrium" in str(exc.value)


def test_cli_json_heavier_core_from_toml(tmp_path, capsys):
    """A TOML core of another mass and volume: the CLI's equilibrium sets B_xz by eq 52
    and reports where it came from."""
    p = _toml(6, tmp_path, {"mass": "mass = 40.0", "volume": "volume = 3.0e-3"})
    assert main(["lgmss", "--system", str(p), "--fields", "geometry", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    eq52 = 40.0 * G / (3.0e-3 * 9.54931e5)
    assert d["bxz_equilibrium"]["origin"] == "eq 52"
    assert d["bxz_equilibrium"]["value"] == pytest.approx(eq52, rel=1e-12)
    assert d["uncontrolled"]["Bxz"] == pytest.approx(eq52, rel=1e-9)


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


def test_min_inf_norm_small_coefficients_reproducer():
    """K ~ 1e-6 (T per A rather than per I_max): formerly 4e-4 infeasible and below the
    optimum; now feasible to 1e-9 and equal to 1e6 x the optimum with K ~ 1 (1e-9)."""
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
    core = su.CoreParameters.from_system(_system(5))
    with pytest.raises(ConfigError):
        su.equilibrium(co, bxz=bxz, yaw=yaw)
    with pytest.raises(ConfigError):
        su.analyze(_system(5), coeffs=co, bxz=bxz)
    with pytest.raises(ConfigError):
        su.bx_null(co, bxz)
    with pytest.raises(ConfigError):
        su.yaw_sweep(co, core, np.array([0.0, yaw]), bxz=bxz, modes=False)


@pytest.mark.parametrize("yaw", [math.nan, np.array([0.0, math.inf]), "x", np.zeros((2, 2))])
def test_yaw_sweep_bad_yaw(yaw):
    core = su.CoreParameters.from_system(_system(5))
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


def test_table_geometry_check_of_the_builtins():
    """The printed TP-3229 tables belong to their geometry: every name within 5 % of its
    field's scale (Tables A2-A5 against the field engine; 1.7-4.6 % today)."""
    from magsus.systems.planar_array import table_geometry_check

    for n in (5, 6, 7, 8):
        c = table_geometry_check(load_lgmss(f"lgmss-{n}coil"))
        assert c["consistent"] and c["difference"] < 0.05, (n, c)
