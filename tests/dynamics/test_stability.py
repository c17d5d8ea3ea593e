"""Stability verdicts with a margin (magsus.dynamics.stability, issue 17)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from magsus.dynamics.stability import MARGINAL_RTOL, classify, describe, margins
from magsus.errors import ConfigError


def damped_pair(sigma, omega):
    """Eigenvalues of x'' - 2 sigma x' + (sigma^2 + omega^2) x = 0, 1/s."""
    A = np.array([[0.0, 1.0], [-(sigma**2 + omega**2), 2 * sigma]])
    return np.linalg.eigvals(A)


@pytest.mark.parametrize(
    ("sigma", "status"),
    [
        (-1.0, "stable"),
        (1.0, "unstable"),
        (0.0, "marginal"),
        (-1e-5, "marginal"),
        (1e-5, "marginal"),
        (-1e-3, "stable"),
        (1e-3, "unstable"),
    ],
)
def test_pair_at_100_rad_per_s(sigma, status):
    """A pair at |lambda| ~ 100 1/s is marginal for |sigma| <= 1e-4 1/s (1e-6 of 100)."""
    v = classify(damped_pair(sigma, 100.0))
    assert v.status == status
    assert v.largest_real == pytest.approx(sigma, abs=1e-9)
    assert describe(v).startswith(status)


def test_the_threshold_is_relative_to_each_eigenvalue():
    """-5e-5 1/s is marginal next to a pair at 100 rad/s, stable as a real eigenvalue of
    size 5e-5 itself (relative margin 1)."""
    assert classify([-5e-5 + 100j, -5e-5 - 100j]).status == "marginal"
    assert classify([-5e-5]).status == "stable"
    assert classify([-5e-5 + 100j, -5e-5 - 100j], rtol=1e-7).status == "stable"


def test_zero_eigenvalue_and_empty():
    assert classify([0.0, -1.0]).status == "marginal"
    assert classify([]).status == "stable"
    assert classify([1e-14, -1.0]).status == "marginal"  # round-off floor 1000 eps max|lambda|


def test_unstable_wins_over_marginal_and_counts():
    v = classify([0.0, 2.0, 3.0 + 1j, 3.0 - 1j, -4.0])
    assert (v.status, v.n_unstable, v.n_marginal) == ("unstable", 3, 1)


def test_bad_input():
    with pytest.raises(ConfigError, match="eigenvalues must be finite"):
        classify([np.nan, -1.0])
    with pytest.raises(ConfigError, match="rtol"):
        classify([-1.0], rtol=-1.0)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(
    st.lists(
        st.complex_numbers(max_magnitude=1e6, allow_nan=False, allow_infinity=False),
        min_size=1,
        max_size=8,
    ),
    st.floats(1e-6, 1e6),
)
def test_verdict_does_not_depend_on_the_time_unit(lams, c):
    """Scaling every eigenvalue by c > 0 (seconds to milliseconds, say) keeps the verdict,
    unless an eigenvalue sits on its margin to within round-off."""
    lam = np.asarray(lams, dtype=complex)
    tol = margins(lam)
    near = np.abs(np.abs(lam.real) - tol) <= 1e-9 * np.maximum(np.abs(lam), 1e-300)
    if np.any(near):
        return
    assert classify(lam).status == classify(c * lam).status


def test_default_margin_is_stated():
    assert MARGINAL_RTOL == 1e-6
