"""Tests of magsus.geometry: coil validation, current density, the planar array of TP-3229."""

import math

import numpy as np
import pytest

from magsus.errors import ConfigError
from magsus.geometry import Coil, CoilArray, as_coil_tuple, planar_array


def test_coil_normalises_axis_and_stores_floats():
    c = Coil(0.1, 0.2, 0.3, position=(1, 2, 3), axis=(0, 0, 5), ampere_turns_max=7)
    assert c.axis == (0.0, 0.0, 1.0)
    assert c.position == (1.0, 2.0, 3.0)
    assert c.bounding_radius == pytest.approx(math.hypot(0.2, 0.15))
    assert c.to_dict()["ampere_turns_max"] == 7.0


def test_from_current_density_gives_ampere_turns():
    # Table A2(a): J = 1535.87 A/cm^2 over a (0.386-0.173) x 0.493 m winding
    c = Coil.from_current_density(0.173, 0.386, 0.493, 1535.87e4)
    assert c.ampere_turns_max == pytest.approx(1535.87e4 * 0.213 * 0.493, rel=1e-12)
    assert c.current_density_max == pytest.approx(1535.87e4, rel=1e-12)


@pytest.mark.parametrize(
    "args, fragment",
    [
        ((-0.1, 0.2, 0.3), "inner_radius must be positive"),
        ((0.1, -0.2, 0.3), "outer_radius must be positive"),
        ((0.0, 0.2, 0.3), "inner_radius must be positive"),
        ((0.2, 0.2, 0.3), "inner_radius (0.2 m) must be smaller than outer_radius (0.2 m)"),
        ((0.3, 0.2, 0.3), "must be smaller than outer_radius"),
        ((0.1, 0.2, 0.0), "height must be positive"),
        ((0.1, 0.2, -1.0), "height must be positive"),
    ],
)
def test_bad_dimensions_raise_clear_messages(args, fragment):
    with pytest.raises(ConfigError) as exc:
        Coil(*args)
    assert fragment in str(exc.value)


def test_zero_axis_is_rejected():
    with pytest.raises(ConfigError) as exc:
        Coil(0.1, 0.2, 0.3, axis=(0, 0, 0))
    assert "axis must be a nonzero vector" in str(exc.value)


@pytest.mark.parametrize(
    "kw, fragment",
    [
        ({"position": (1, 2)}, "position must be a vector of 3 numbers"),
        ({"axis": (0, float("nan"), 1)}, "axis must be finite"),
        ({"ampere_turns_max": "lots"}, "ampere_turns_max must be a number"),
    ],
)
def test_bad_vectors_and_values(kw, fragment):
    with pytest.raises(ConfigError) as exc:
        Coil(0.1, 0.2, 0.3, **kw)
    assert fragment in str(exc.value)


def test_bad_current_density():
    with pytest.raises(ConfigError) as exc:
        Coil.from_current_density(0.1, 0.2, 0.3, "x")
    assert "current_density must be a number" in str(exc.value)


def test_coil_array_checks_members():
    with pytest.raises(ConfigError) as exc:
        CoilArray(())
    assert "at least one coil" in str(exc.value)
    with pytest.raises(ConfigError) as exc:
        CoilArray((Coil(0.1, 0.2, 0.3), "coil"))
    assert "coil 2 is not a Coil" in str(exc.value)
    arr = CoilArray((Coil(0.1, 0.2, 0.3, ampere_turns_max=2.0),))
    assert len(arr) == 1 and arr[0].ampere_turns_max == 2.0
    assert as_coil_tuple(arr) == arr.coils
    assert as_coil_tuple(arr[0]) == arr.coils
    np.testing.assert_array_equal(arr.ampere_turns_max, [2.0])


@pytest.mark.parametrize("n", [5, 6, 7, 8])
def test_planar_array_conventions(n):
    """NASA TP-3229 layout: coil k at 2 pi (k-1)/N from +x, top faces at z = -h, dipoles down."""
    h, height = 0.9144, 0.493
    rloc = 1.07 * 0.386 / math.sin(math.pi / n)  # 7 % clearance between neighbours
    arr = planar_array(n, 0.386, 0.173, height, rloc, 1535.87e4, -h)
    assert len(arr) == n
    for k, c in enumerate(arr, start=1):
        phi = 2 * math.pi * (k - 1) / n
        x, y, z = c.position
        assert x == pytest.approx(rloc * math.cos(phi), abs=1e-15)
        assert y == pytest.approx(rloc * math.sin(phi), abs=1e-15)
        assert z + 0.5 * height == pytest.approx(-h)  # top face at -h
        assert c.axis == (0.0, 0.0, -1.0)  # positive current: dipole down
        assert c.ampere_turns_max == pytest.approx(1535.87e4 * 0.213 * height)


def test_planar_array_rejects_bad_count():
    with pytest.raises(ConfigError) as exc:
        planar_array(0, 0.386, 0.173, 0.493, 0.7, 1.5e7, -0.9)
    assert "number of coils must be a positive integer" in str(exc.value)
    with pytest.raises(ConfigError, match="overlap"):
        planar_array(8, 0.386, 0.173, 0.493, 0.7, 1.5e7, -0.9)
    with pytest.raises(ConfigError) as exc:
        planar_array(5, 0.173, 0.386, 0.493, 0.7, 1.5e7, -0.9)
    assert "must be smaller than outer_radius" in str(exc.value)


def test_coil_axis_of_extreme_magnitude():
    """An axis given with huge or subnormal components is a direction like any other: it is
    normalised without its norm overflowing or underflowing to 0."""
    from magsus.geometry import Coil

    assert np.allclose(Coil(0.1, 0.2, 0.1, axis=(1e200, 1e200, 0)).axis, (2**-0.5, 2**-0.5, 0))
    assert np.allclose(Coil(0.1, 0.2, 0.1, axis=(1e-320, 0, 0)).axis, (1, 0, 0))
