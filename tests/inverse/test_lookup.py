"""Real-time look-up inverse of the direct-optimal law (Meeker 1996, ch 7 requirements)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from magsus.actuators.circuit import symmetric_radial_bearing
from magsus.actuators.stator import stator_flux_map
from magsus.errors import ConfigError
from magsus.inverse.direct import one_dof_exact, trace_rays
from magsus.inverse.lookup import build_table, table_error

ACT = symmetric_radial_bearing(8)
M8 = ACT.M()
IO = 0.25 * (-1.0) ** np.arange(8)


@pytest.fixture(scope="module")
def table():
    return build_table(M8, IO, 1.0, n_s=101, n_theta=360, n_check=200)


def test_error_below_one_percent_of_bias(table):
    """Max current error < 1 % of the bias current against the exact continuation, at the
    build-time check points and at fresh random forces."""
    assert table.error["relative_to_bias"] < 0.01
    fresh = table_error(table, M8, IO, n_check=150, rng=11)
    assert fresh["relative_to_bias"] < 0.01
    assert fresh["max_abs_error"] > 0  # an interpolation, not a copy


def test_exact_bias_at_zero_force(table):
    assert np.array_equal(table(np.zeros((3, 2))), np.tile(IO, (3, 1)))
    assert table.single(0.0, 0.0) == list(IO)


def test_grid_nodes_exact(table):
    """At grid nodes the table returns the continuation's currents."""
    th = table.angles[0][[0, 17, 359]]
    d = np.stack([np.cos(th), np.sin(th)], axis=1)
    p = trace_rays(M8, IO, d, table.s)
    for r, _j in enumerate((0, 17, 359)):
        got = table(table.s[::10, None] * d[r])
        assert np.abs(got - p.currents[r, ::10]).max() < 1e-9


@given(f1=st.floats(-0.7, 0.7), f2=st.floats(-0.7, 0.7))
def test_single_equals_batch(table, f1, f2):
    assert np.allclose(table.single(f1, f2), table(np.array([f1, f2])), rtol=0, atol=1e-13)


@given(
    r=st.floats(0, 0.99),
    th=st.floats(-np.pi, np.pi),
    dth=st.floats(-1e-7, 1e-7),
    dr=st.floats(-1e-7, 1e-7),
)
def test_continuity(table, r, th, dth, dr):
    """Tiny force changes give tiny current changes everywhere, including across the angle
    wrap-around and at the origin (Lipschitz bound of the multilinear interpolant)."""
    a = table(np.array([r * np.cos(th), r * np.sin(th)]))
    r2 = max(r + dr, 0.0)
    b = table(np.array([r2 * np.cos(th + dth), r2 * np.sin(th + dth)]))
    df = np.hypot(r2 * np.cos(th + dth) - r * np.cos(th), r2 * np.sin(th + dth) - r * np.sin(th))
    slope_s = np.abs(np.diff(table.currents, axis=1)).max() / (table.s[1] - table.s[0])
    slope_t = np.abs(table.currents - np.roll(table.currents, 1, axis=0)).max() / (
        2 * np.pi / table.angles[0].size
    )
    bound = slope_s * df + slope_t * (abs(dth) + df / max(r, 1e-300)) * r
    assert np.abs(a - b).max() <= 2 * bound + 1e-14


def test_out_of_range(table):
    with pytest.raises(ConfigError, match="outside"):
        table(np.array([[1.2, 0.0]]))
    with pytest.raises(ConfigError, match="outside"):
        table.single(0.0, 1.01)
    with pytest.raises(ConfigError):
        table(np.array([[np.nan, 0.0]]))
    with pytest.raises(ConfigError):
        table(np.zeros((2, 3)))


def test_lookup_forces_within_the_stated_current_error():
    """Ch 7 look-up table: the force the table's currents actually produce,
    f_j = i' M_j i, differs from the commanded force by no more than the stated current
    error allows, |df_j| <= ||M_j|| |di| (2 |i| + |di|) with |di| <= sqrt(n) x the stated
    max abs error (2000 fresh random forces; observed <= 0.15 of that bound)."""
    M = M8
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


def test_three_dof_spherical_table():
    """k = 3 analogue: three decoupled opposed pairs; the exact map is the 1-dof closed form
    of section 7.2 per axis (eq. 7.12)."""
    c = 0.3
    M = np.zeros((3, 6, 6))
    for j in range(3):
        M[j, 2 * j, 2 * j], M[j, 2 * j + 1, 2 * j + 1] = 1.0, -1.0
    io = np.full(6, c)
    T = build_table(M, io, 1.0, n_s=41, n_theta=72, n_polar=37, n_check=60)
    assert T.error["relative_to_bias"] < 0.05
    assert np.array_equal(T(np.zeros(3)), io)
    gen = np.random.default_rng(2)
    F = gen.normal(size=(50, 3))
    F *= (gen.uniform(0, 1, 50) / np.linalg.norm(F, axis=1))[:, None]
    got = T(F)
    ex = np.concatenate([one_dof_exact(F[:, j], c) for j in range(3)], axis=1)
    assert np.abs(got - ex).max() < 0.05 * c
    # continuity at the sphere's poles: all azimuths hold the same currents there
    assert np.allclose(T.currents[0], T.currents[0, :1], atol=1e-12)
    assert np.allclose(T.currents[-1], T.currents[-1, :1], atol=1e-12)


def test_hard_table_respects_limits():
    """A table of the hard-saturation law (section 9.4) interpolates feasible currents: flux
    is linear in the currents, so |b| <= 1 holds exactly for every interpolated point."""
    sm = stator_flux_map(ACT.V(), 1.0, 1.0)
    T = build_table(M8, IO, 1.0, n_s=26, n_theta=48, C=sm.unique_rows(), n_check=24)
    gen = np.random.default_rng(4)
    F = gen.normal(size=(2000, 2))
    F *= (gen.uniform(0, 1, 2000) / np.linalg.norm(F, axis=1))[:, None]
    assert sm.peak(T(F)).max() <= 1 + 1e-9
    assert T.saturation == "hard" and np.isfinite(T.error["max_abs_error"])


def test_bad_build_input():
    with pytest.raises(ConfigError):
        build_table(M8, IO, -1.0)
    with pytest.raises(ConfigError):
        build_table(M8[:1], IO, 1.0)
    with pytest.raises(ConfigError):
        build_table(M8, IO, 1.0, n_s=1)


def test_sector_symmetry_exact():
    """Tracing one sector and rotating by T = -P (NSNS, one pole pitch) reproduces the full
    table of the hard-limit law exactly; a wrong T is refused."""
    from magsus.systems.radial_bearing.direct import bearing_setup, sector_symmetry

    st = bearing_setup()
    sym = sector_symmetry(st)
    full = build_table(M8, IO, 1.0, n_s=21, n_theta=48, C=st.limits, n_check=0)
    fast = build_table(M8, IO, 1.0, n_s=21, n_theta=48, C=st.limits, n_check=0, symmetry=sym)
    assert np.abs(full.currents - fast.currents).max() < 1e-12
    with pytest.raises(ConfigError, match="symmetry"):
        build_table(M8, IO, 1.0, n_s=5, n_theta=48, n_check=0, symmetry=(-sym[0], 8))
    with pytest.raises(ConfigError, match="divisible"):
        build_table(M8, IO, 1.0, n_s=5, n_theta=50, n_check=0, symmetry=sym)
