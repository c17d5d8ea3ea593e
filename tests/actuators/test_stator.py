"""Stator flux map V_s (Meeker 1996, eqs. 8.10-8.16)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from magsus.actuators.stator import section_flux_matrix, stator_flux_map
from magsus.errors import ConfigError


def _V(n):
    # non-dimensional gap flux of a symmetric bearing with equal gaps: b = (I - 11'/n) i
    # (R and N of App. A at the centred rotor); D's circuit model gives the same (tested there)
    return np.eye(n) - np.ones((n, n)) / n


def test_sym8_uses_ds_circuit_V():
    from magsus.actuators.circuit import symmetric_radial_bearing

    V = symmetric_radial_bearing(8).V()
    assert np.allclose(V, _V(8), atol=1e-14)


@given(st.integers(3, 16), st.floats(0.2, 2.0), st.integers(0, 2**31 - 1))
def test_conservation_eq_8_11_and_min_norm(n, w, seed):
    """a_b b_b,j - a_p b_p,j - a_b b_b,j+1 = 0 (eq. 8.11) and the pinv solution has
    sum_j b_b,j = 0, i.e. Ampere's law (8.12) for equal section lengths."""
    rng = np.random.default_rng(seed)
    i = rng.standard_normal(n)
    sm = stator_flux_map(_V(n), back_iron_width=w, journal_width=w)
    b = sm.flux(i)
    bp, bb, bj = b[:n], b[n : 2 * n], b[2 * n :]
    for j in range(n - 1):
        assert w * bb[j] - bp[j] - w * bb[j + 1] == pytest.approx(0.0, abs=1e-12)
    assert bb.sum() == pytest.approx(0.0, abs=1e-12)
    # journal: same balance with the flux entering the rotor (equal widths: bj = -bb)
    assert np.allclose(bj, -bb, atol=1e-12)
    # eq. 8.10: pole = gap flux density
    assert np.allclose(bp, _V(n) @ i, atol=1e-14)


def test_pinv_equals_ampere_for_equal_lengths():
    A = section_flux_matrix(8, 0.5, method="pinv")
    B = section_flux_matrix(8, 0.5, method="ampere", section_length=1.0)
    assert np.allclose(A, B, atol=1e-13)
    # unequal lengths change the Ampere closure only by a circulating flux
    C = section_flux_matrix(8, 0.5, method="ampere", section_length=np.linspace(1, 2, 8))
    assert not np.allclose(A, C)


def test_half_width_back_iron_doubles_section_density():
    a = section_flux_matrix(8, 1.0)
    b = section_flux_matrix(8, 0.5)
    assert np.allclose(b, 2 * a)


def test_vectorized_flux_and_peak():
    sm = stator_flux_map(_V(8))
    I = np.random.default_rng(1).standard_normal((5, 7, 8))
    b = sm.flux(I)
    assert b.shape == (5, 7, 24)
    assert np.allclose(b[2, 3], sm.Vs @ I[2, 3])
    assert np.allclose(sm.peak(I), np.abs(b).max(axis=-1))
    assert (
        sm.labels[0] == "pole 1" and sm.labels[8] == "back iron 1" and sm.labels[16] == "journal 1"
    )


def test_unique_rows_drop_journal_duplicates():
    sm = stator_flux_map(_V(8))
    assert sm.unique_rows().shape[0] == 16


def test_bad_input():
    with pytest.raises(ConfigError):
        stator_flux_map(_V(8), back_iron_width=0.0)
    with pytest.raises(ConfigError):
        stator_flux_map(np.ones(3))
    with pytest.raises(ConfigError):
        section_flux_matrix(1)
    with pytest.raises(ConfigError):
        section_flux_matrix(8, method="magic")
    with pytest.raises(ConfigError):
        stator_flux_map(_V(8)).flux(np.ones(3))
