"""Reluctance actuators (Meeker 1996 ch. 3, App. A): V, M_j, dM_j/dx against the printed values.

Tolerances: half a unit in the last printed digit (TOL6 = 5.1e-7 for six decimals, TOL3 =
5.1e-4 for three), unless stated.
"""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from magsus.actuators.circuit import (
    ReluctanceActuator,
    asymmetric_six_pole,
    radial_bearing,
    symmetric_radial_bearing,
    three_dof_actuator,
)
from magsus.actuators.quadratic import gram_schmidt_rows
from magsus.constants import MU0
from magsus.errors import ConfigError
from magsus.reference import meeker1996 as pub
from magsus.systems.radial_bearing.schema import load_actuator


def test_eq_3_21_V_of_asymmetric_six_pole():
    """eq. 3.21: b = (mu0 N/(9 g_o)) [..] i, integers exact to round-off."""
    a = asymmetric_six_pole()
    np.testing.assert_allclose(a.V() * 9 * 1e-3 / (MU0 * 200), pub.EQ_3_21, atol=1e-10)


def test_eq_3_22_23_upsilon_sign():
    """eqs. 3.22-3.23 are printed with the opposite sign to eq. 3.17 (Upsilon = -a cos/(2mu0));
    the physics (eq. 3.17) is used: Upsilon_x = -(a/(2mu0)) * printed diag, to 4 decimals."""
    a = asymmetric_six_pole()
    U = a.upsilon() * 2 * MU0 / 1e-4
    np.testing.assert_allclose(U[0], -pub.EQ_3_22_DIAG, atol=5.1e-5)
    np.testing.assert_allclose(U[1], -pub.EQ_3_23_DIAG, atol=5.1e-5)


def test_eqs_3_25_26_reduced_force_matrices():
    """eqs. 3.25-3.26 with the K of eq. 3.24, to the printed 3 decimals.

    The printed matrices are K'M K in N/A^2 for a = 1 cm^2, g_o = 1 mm, N = 200: the printed
    prefactor a mu0 N^2/g_o^2 (= 5.0265 N/A^2) counts the units twice (print damage)."""
    a = asymmetric_six_pole()
    red = a.actuator().reduce(pub.EQ_3_24_K)
    # one unit in the third decimal: entry (1,1) is 4.762907, printed 4.762 (truncated, not
    # rounded); every other entry is within half a unit (checked below)
    tol = 1.0e-3
    np.testing.assert_allclose(red.M[0], pub.EQ_3_25, atol=tol)
    np.testing.assert_allclose(red.M[1], pub.EQ_3_26, atol=tol)
    off = np.abs(red.M[0] - pub.EQ_3_25) > pub.TOL3 + 5e-5
    assert list(zip(*np.nonzero(off))) == [(0, 0)]
    np.testing.assert_allclose(red.M[1], pub.EQ_3_26, atol=pub.TOL3 + 5e-5)
    pref = 1e-4 * MU0 * 200**2 / 1e-3**2
    assert pref == pytest.approx(5.0265, abs=1e-4)
    # the same K from Gram-Schmidt of the winding matrix (eq. 3.24)
    K = gram_schmidt_rows(a.winding_matrix()[:-1])
    np.testing.assert_allclose(a.actuator().reduce(K).M[0], pub.EQ_3_25, atol=tol)


def test_eq_3_29_and_3_33_35_three_dof():
    """eq. 3.29 (V) and eqs. 3.33-3.35 (M_x, M_y, M_beta) of the 3-dof actuator, exact.

    eq. 3.28 lost a row in print (checked here: R has the full 6 rows); eq. 3.35 lost row 4,
    restored by symmetry."""
    d = three_dof_actuator()
    R = d.reluctance_matrix()
    assert R.shape == (6, 6) and np.linalg.matrix_rank(R) == 6
    np.testing.assert_allclose(d.V() * 6, pub.EQ_3_29, atol=1e-12)
    M = d.M()
    np.testing.assert_allclose(M[0], -pub.EQ_3_33 / 12, atol=1e-12)
    np.testing.assert_allclose(M[1], -pub.EQ_3_34 / 12, atol=1e-12)
    np.testing.assert_allclose(
        M[2][pub.EQ_3_35_ROW_INDEX], -pub.EQ_3_35_PRINTED_ROWS / 12, atol=1e-12
    )
    np.testing.assert_allclose(M[2][3], -np.array([0, 1, -1, 0, 1, -1]) / 12, atol=1e-12)


def test_section_8_1_1_four_pole_M():
    """Section 8.1.1: M_x, M_y of the symmetric 4-pole bearing in units of c (exact)."""
    b = symmetric_radial_bearing(4, first_angle_deg=0.0)
    np.testing.assert_allclose(b.M()[0], pub.SEC_8_1_1_MX, atol=1e-12)
    np.testing.assert_allclose(b.M()[1], pub.SEC_8_1_1_MY, atol=1e-12)


def test_appendix_A_M_matrices():
    """App. A: non-dimensional 8-pole M_x, M_y at printed precision (6 digits).

    Repairs of the print: pole 1 at 22.5 deg (not 67.5 as the printed g_j formula says);
    M_x columns 1-2 garbled (the top-left 2x2 and columns 3-8 are compared, which cover all
    entries by symmetry); (5,4) is 0.115485 (printed 0.0115485); (5,6) is +0.0816602 and
    (3,8) is -0.0338248 (printed with the wrong sign). M_y: column 5 has a duplicated entry
    (removed), column 8 entries 3-5 are garbled (covered by row 8 of the other columns)."""
    b = symmetric_radial_bearing(8)
    Mx, My = b.M()
    cols = pub.APP_A_MX_COLS_3_8_PRINTED.copy()
    bad = np.abs(Mx[:, 2:] - cols) > pub.TOL6
    assert {(int(i), int(j) + 2) for i, j in zip(*np.nonzero(bad))} == set(pub.APP_A_MX_REPAIRS)
    for (i, j), v in pub.APP_A_MX_REPAIRS.items():
        cols[i, j - 2] = v
    np.testing.assert_allclose(Mx[:, 2:], cols, atol=pub.TOL6)
    np.testing.assert_allclose(Mx[:2, :2], pub.APP_A_MX_TOPLEFT, atol=pub.TOL6)
    np.testing.assert_allclose(My[:, :7], pub.APP_A_MY_COLS_1_7, atol=pub.TOL6)
    assert My[7, 7] == pytest.approx(pub.APP_A_MY_88, abs=pub.TOL6)
    # the printed g_j formula (pole 1 at 67.5 deg) does not reproduce the matrices
    wrong = symmetric_radial_bearing(8, first_angle_deg=67.5).M()[0]
    assert np.max(np.abs(wrong[:2, :2] - pub.APP_A_MX_TOPLEFT)) > 0.1


def test_appendix_A_position_derivatives():
    """App. A: dM_x/dx, dM_x/dy, dM_y/dx, dM_y/dy (eq. 3.39) to 6 printed digits.

    dM_y/dx rows 1-6 are damaged by the extraction; rows 7-8 are compared, and the whole
    matrix equals dM_x/dy (reciprocity of the energy method, f = -dE/dx)."""
    d = symmetric_radial_bearing(8).dM()
    np.testing.assert_allclose(d[0, 0], pub.APP_A_DMX_DX, atol=pub.TOL6)
    np.testing.assert_allclose(d[1, 0], pub.APP_A_DMX_DY, atol=pub.TOL6)
    np.testing.assert_allclose(d[0, 1][6:], pub.APP_A_DMY_DX_ROWS_7_8, atol=pub.TOL6)
    np.testing.assert_allclose(d[0, 1], d[1, 0], atol=1e-12)
    np.testing.assert_allclose(d[1, 1], pub.APP_A_DMY_DY, atol=pub.TOL6)


def _angles(n):
    """n pole angles: equally spaced, each moved by up to 30 % of the spacing, rotated."""
    sp = 360.0 / n
    return st.tuples(st.floats(0, 360), st.lists(st.floats(-0.3, 0.3), min_size=n, max_size=n)).map(
        lambda t: [t[0] + sp * (j + d) for j, d in enumerate(t[1])]
    )


layouts = st.integers(3, 9).flatmap(
    lambda n: st.tuples(
        _angles(n),
        st.lists(st.floats(0.3, 3.0), min_size=n, max_size=n),
        st.lists(st.floats(0.5, 4.0), min_size=n, max_size=n),
        st.lists(st.floats(0.5, 2.0), min_size=n, max_size=n),
        st.integers(0, 1000),
    )
)


@given(layouts)
def test_exact_and_taylor_position_dependence_agree(layout):
    """eq. 3.36: M(x) = M(0) + sum x_q dM/dx_q + O(|x|^2) on random pole layouts."""
    ang, area, turns, gap, seed = layout
    b = radial_bearing(ang, area, turns, gap, mu0=1.0)
    u = np.random.default_rng(seed).standard_normal(2)
    u /= np.linalg.norm(u)
    scale = min(gap) * 1e-3
    errs = []
    for h in (scale, scale / 2):
        errs.append(np.max(np.abs(b.M(h * u) - b.M_taylor(h * u))))
    first = np.max(np.abs(b.M(scale * u) - b.M()))
    # the Taylor term captures the first-order change: the remainder is much smaller than it
    assert errs[0] <= 0.05 * first + 1e-13
    # and is second order: halving the step divides it by about 4
    if errs[0] > 1e-11 * np.max(np.abs(b.M())):
        assert 3.0 < errs[0] / max(errs[1], 1e-300) < 5.0


@given(layouts)
def test_flux_conservation_and_force_by_energy(layout):
    """Random layouts: sum of gap fluxes is zero (eq. 3.3) and f = -dE/dx (eq. 3.13)."""
    ang, area, turns, gap, seed = layout
    b = radial_bearing(ang, area, turns, gap, mu0=1.0)
    i = np.random.default_rng(seed).standard_normal(b.n)
    phi = b.flux_matrix() @ i
    assert abs(phi.sum()) <= 1e-10 * max(1.0, np.abs(phi).max())

    def energy(x):
        bb = b.V(x) @ i
        return np.sum(b.gaps(x) * b.area * bb**2 / 2.0)  # eq. 3.11 with mu0 = 1

    # eq. 3.13 holds at constant flux linkage; with the circuit re-solved at constant current
    # the co-energy gives +dE/dx. f_j = i'M_j i:
    f = b.actuator().force(i)
    h = 1e-6 * min(gap)
    for q in range(2):
        e = np.zeros(2)
        e[q] = h
        dE = (energy(e) - energy(-e)) / (2 * h)
        assert f[q] == pytest.approx(dE, rel=1e-5, abs=1e-8 * max(1, np.abs(f).max()))


def test_load_builtins_and_toml_errors(tmp_path):
    for name in ("sym8", "bearing-asym6", "bearing-sym4", "bearing-3dof"):
        a, _ = load_actuator(name)
        assert a.n >= a.k + 1
    a, _ = load_actuator("bearing-asym6")
    np.testing.assert_allclose(a.M(), asymmetric_six_pole().M(), rtol=1e-12)
    bad = tmp_path / "b.toml"
    bad.write_text(
        'units = "SI"\ngap = 1e-3\nturns = 10\narea = 1e-4\n'
        "[[poles]]\nangle_deg = 0\n[[poles]]\nangle_deg = 180\n"
    )
    with pytest.raises(ConfigError, match=r"2 poles cannot produce all forces.*k \+ 1 = 3"):
        load_actuator(str(bad))
    bad.write_text(
        'units = "SI"\ngap = 1e-3\nturns = 10\narea = 1e-4\n'
        + "".join(f"[[poles]]\nangle_deg = {a}\n" for a in (0, 120))
        + "[[poles]]\nangle_deg = 240\narea = 0\n"
    )
    with pytest.raises(ConfigError, match=r"poles\[2\]\.area.*area must be positive"):
        load_actuator(str(bad))
    bad.write_text(
        'units = "SI"\ngap = 0.0\nturns = 10\narea = 1e-4\n'
        + "".join(f"[[poles]]\nangle_deg = {a}\n" for a in (0, 120, 240))
    )
    with pytest.raises(ConfigError, match="gap.*air gap must be positive"):
        load_actuator(str(bad))
    with pytest.raises(ConfigError, match="k \\+ 1"):
        ReluctanceActuator(np.ones(2), np.ones(2), np.ones(2), np.ones((2, 2)))
    with pytest.raises(ConfigError, match="nominal gap of pole 2"):
        ReluctanceActuator(np.ones(3), np.ones(3), [1, 0, 1], np.ones((3, 2)))
