"""Exports to the tools engineers already use: magpylib sources and python-control models."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from magsus.fields import field_map
from magsus.fields.quadrature import _local_cyl, _winding_distance
from magsus.geometry import Coil
from magsus.interop.magpylib import to_magpylib


def _far_from_windings(coils, pts):
    """Points farther from every winding than its larger cross-section side (the stated
    range)."""
    ok = np.ones(len(pts), bool)
    for c in coils:
        _, ul, rho = _local_cyl(c, pts)
        d, _ = _winding_distance(c, rho, ul[:, 2])
        ok &= d > max(c.outer_radius - c.inner_radius, c.height)
    return pts[ok]


@given(st.integers(0, 2**32 - 1))
def test_magpylib_loops_reproduce_the_field_engine(seed):
    """8 x 8 loops per winding: B within 1e-6 of the largest |B| (the docstring's tolerance)
    at 100 random points, for random coils, axes and ampere-turns."""
    rng = np.random.default_rng(seed)
    coils = []
    for _ in range(3):
        ri = rng.uniform(0.02, 0.1)
        coils.append(
            Coil(
                ri,
                ri * rng.uniform(1.2, 2.5),
                rng.uniform(0.02, 0.2),
                position=rng.normal(size=3) * 0.15,
                axis=rng.normal(size=3),
            )
        )
    at = rng.uniform(-2000, 2000, size=3)
    pts = _far_from_windings(coils, rng.uniform(-0.6, 0.6, size=(100, 3)))
    assert len(pts) >= 50
    Bm = to_magpylib(coils, at).getB(pts)
    Be = field_map(coils, pts, at).B
    assert np.abs(Bm - Be).max() <= 1e-6 * np.abs(Be).max()


def test_magpylib_collection_structure_and_checks():
    coils = [Coil(0.1, 0.2, 0.1), Coil(0.1, 0.2, 0.1, position=(1, 0, 0), axis=(0, 1, 0))]
    col = to_magpylib(coils, names=["a", "b"], loops=(3, 2))
    assert [c.style.label for c in col.children] == ["a", "b"]
    assert all(len(c.children) == 6 for c in col.children)
    total = sum(loop.current for c in col.children for loop in c.children)
    assert total == pytest.approx(2.0)  # 1 A-turn per coil by default
    with pytest.raises(Exception, match="ampere_turns must be 2 finite numbers"):
        to_magpylib(coils, [1.0])
    with pytest.raises(Exception, match="loops must be two positive integers"):
        to_magpylib(coils, loops=(0, 3))


def test_helmet_to_magpylib_matches_the_dipole_matrices():
    """system.to_magpylib(currents) of the MSS: B at 100 random points of its operating region
    equals B[p] i of the field engine (eq 4.5) within the stated 1e-6."""
    import magsus
    from magsus.systems.stereotaxis.model import dipole_matrices

    helmet = magsus.load("mss")
    rng = np.random.default_rng(3)
    r = helmet.region
    lo, hi = np.array([r.x[0], r.y[0], r.z[0]]), np.array([r.x[1], r.y[1], r.z[1]])
    pts = lo + (hi - lo) * rng.random((100, 3))
    cur = rng.uniform(-5, 5, 6)
    Bm = helmet.to_magpylib(cur).getB(pts)
    B, _ = dipole_matrices(helmet, pts)
    Be = np.einsum("pij,j->pi", B, cur)
    assert np.abs(Bm - Be).max() <= 1e-6 * np.abs(Be).max()
    with pytest.raises(Exception, match="6 values, one per coil"):
        helmet.to_magpylib([1.0])


def test_planar_array_to_magpylib_matches_the_field_engine():
    import magsus
    from magsus.systems.planar_array.coefficients import coil_array

    array = magsus.load("lgmss-5coil")
    rng = np.random.default_rng(4)
    pts = rng.uniform(-0.3, 0.3, size=(100, 3))  # around the core (origin)
    cur = rng.uniform(-1e5, 1e5, 5)  # ampere-turns (no turns given)
    Bm = array.to_magpylib(cur).getB(pts)
    Be = field_map(list(coil_array(array)), pts, cur).B
    assert np.abs(Bm - Be).max() <= 1e-6 * np.abs(Be).max()
