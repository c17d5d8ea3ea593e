"""Bad input to the public Python functions: a ConfigError naming the parameter, never a raw
numpy/scipy/TypeError traceback and never a NaN passed on (issue 17).

Each case calls a public function the way a user might get wrong (None, NaN, complex, wrong
shape, zero count) and checks the error type and that the message names what is wrong.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import magsus
from magsus.actuators.circuit import symmetric_radial_bearing
from magsus.actuators.dipole import aligned_force, aligned_moment, dipole_M, force_rows, seed_field
from magsus.errors import ConfigError
from magsus.fields import field_map
from magsus.geometry import Coil, as_coil_tuple, planar_array
from magsus.inverse.bias import bias_residual, find_isotropic_space, find_W, solve_newton
from magsus.inverse.bias_analytic import analytic_W, opposed_pole_P
from magsus.inverse.direct_problem import ray_directions
from magsus.inverse.skid import g_matrix
from magsus.systems.stereotaxis.model import dipole_matrices
from magsus.validate import count, positive, real_array

M2 = np.stack([np.diag([1.0, -1.0, 0.0]), np.diag([0.0, 1.0, -1.0])])  # k = 2, n = 3
NAN3 = np.full((2, 3, 3), np.nan)

CASES = {
    # name: (call, words the message must contain)
    "find_W NaN M": (lambda: find_W(NAN3), "M must be finite"),
    "find_W 1-D M": (lambda: find_W(np.ones(4)), "M must have 2 or 3"),
    "find_W non-square M": (lambda: find_W(np.ones((2, 3, 4))), "shape (k, n, n)"),
    "find_W zero starts": (lambda: find_W(M2, starts=0), "starts must be at least 1"),
    "find_W float starts": (lambda: find_W(M2, starts=2.5), "starts must be an integer"),
    "solve_newton complex M": (lambda: solve_newton(M2 * 1j), "M must be real"),
    "isotropic dim 0": (lambda: find_isotropic_space(M2, 0), "dim must be at least 1"),
    "isotropic dim n": (lambda: find_isotropic_space(M2, 3), "dimension must be in 1..2"),
    "bias_residual W shape": (lambda: bias_residual(np.ones((3, 2)), M2), "W must have shape"),
    "analytic_W NaN P": (lambda: analytic_W(M2, np.full((3, 1), np.nan)), "P must be finite"),
    "analytic_W NaN q": (
        lambda: analytic_W(symmetric_radial_bearing(8).M(), opposed_pole_P(8), q=[np.nan] * 4),
        "q must be finite",
    ),
    "seed_field shapes": (lambda: seed_field(np.ones((3, 4)), np.ones(5)), "shape (..., 3, n)"),
    "seed_field None": (lambda: seed_field(None, np.ones(5)), "B is required"),
    "force_rows shapes": (lambda: force_rows(np.ones((3, 2, 4)), np.ones(3)), "shape (..., 3)"),
    "dipole_M strings": (lambda: dipole_M("B", np.ones((3, 3, 2))), "B must be an array"),
    "aligned_moment gamma<0": (
        lambda: aligned_moment(np.ones((3, 2)), np.ones(2), -1.0),
        "gamma must be a positive",
    ),
    "g_matrix NaN gamma": (
        lambda: g_matrix(np.zeros((3, 6)), np.zeros((3, 3, 6)), np.nan, np.array([0, 0, 1.0])),
        "gamma",
    ),
    "g_matrix coil counts": (
        lambda: g_matrix(np.zeros((3, 5)), np.zeros((3, 3, 6)), 1.0, np.array([0, 0, 1.0])),
        "n = 6 coils of D",
    ),
    "ray_directions zero": (lambda: ray_directions(0), "n_dir must be at least 1"),
    "ray_directions float": (lambda: ray_directions(2.5), "n_dir must be an integer"),
    "ray_directions k=4": (lambda: ray_directions(8, k=4), "k = 1, 2, 3"),
    "as_coil_tuple None": (lambda: as_coil_tuple(None), "coils must be a Coil"),
    "field_map None coils": (lambda: field_map(None, [0, 0, 0]), "coils must be a Coil"),
    "field_map complex points": (
        lambda: field_map(Coil(0.01, 0.02, 0.01), [1j, 0, 0]),
        "points must be numbers",
    ),
    "planar_array overlap": (
        lambda: planar_array(8, 0.386, 0.173, 0.493, 0.7, 1.5e7, -0.9),
        "overlap",
    ),
    "dipole_matrices no points": (
        lambda: dipole_matrices(magsus.load("mss"), np.zeros((0, 3))),
        "points_m is empty",
    ),
    "aligned_force NaN currents": (
        lambda: aligned_force(np.ones((3, 2)), np.ones((3, 3, 2)), 1.0, [np.nan, 1.0]),
        "i must be finite",
    ),
    "aligned_moment zero gamma": (
        lambda: aligned_moment(np.ones((3, 2)), np.ones(2), 0.0),
        "gamma must be a positive",
    ),
    "bias_residual NaN W": (lambda: bias_residual(np.full((3, 3), np.nan), M2), "W must be"),
    "load None": (lambda: magsus.load(None), "named by a string or a path"),
    "load number": (lambda: magsus.load(42), "named by a string or a path"),
    "analyze int": (lambda: magsus.analyze(3), "not a magsus system"),
}


@pytest.mark.parametrize("name", list(CASES))
def test_bad_input_is_a_config_error_naming_the_problem(name):
    call, words = CASES[name]
    with pytest.raises(ConfigError) as exc:
        call()
    assert words in str(exc.value), str(exc.value)


def test_the_errors_name_the_python_parameter():
    """``param`` is what the CLI turns into its option name (cli_message)."""
    with pytest.raises(ConfigError) as exc:
        find_W(M2, starts=0)
    assert exc.value.param == "starts"
    with pytest.raises(ConfigError) as exc:
        find_W(NAN3)
    assert exc.value.param == "M"


def test_good_input_still_works():
    """The checks accept what the functions always accepted: lists, ints, 2-D M."""
    r = find_W([[[1, 0, 0], [0, -1, 0], [0, 0, 0]]], starts=3)
    assert r.converged and bias_residual(r.W, np.diag([1.0, -1.0, 0.0])) < 1e-10
    assert ray_directions(np.int64(4)).shape == (4, 2)
    assert seed_field(np.ones((2, 3, 4)), np.ones((2, 4))).shape == (2, 3)


# ------------------------------------------------------------------------------------------
# the validators themselves, on arbitrary input
# ------------------------------------------------------------------------------------------

junk = st.one_of(
    st.none(),
    st.text(max_size=5),
    st.booleans(),
    st.complex_numbers(allow_nan=True),
    st.floats(allow_nan=True, allow_infinity=True),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=4),
    st.dictionaries(st.text(max_size=2), st.integers(), max_size=2),
)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(junk)
def test_real_array_returns_finite_floats_or_raises_config_error(value):
    try:
        arr = real_array(value, "x")
    except ConfigError as exc:
        assert exc.param == "x" and "x " in str(exc)
    else:
        assert arr.dtype == float and arr.size > 0 and np.all(np.isfinite(arr))


@settings(max_examples=200, deadline=None, derandomize=True)
@given(junk)
def test_positive_and_count_accept_only_what_they_promise(value):
    try:
        v = positive(value, "x", "m")
    except ConfigError as exc:
        assert "x must be" in str(exc)
    else:
        assert isinstance(v, float) and np.isfinite(v) and v > 0
    try:
        c = count(value, "n", minimum=1)
    except ConfigError as exc:
        assert "n must be" in str(exc)
    else:
        assert isinstance(c, int) and c >= 1
