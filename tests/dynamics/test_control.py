"""magsus.dynamics.control: the thin layer over python-control (rank tests, placement, LQR)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from magsus.dynamics import control as ctl
from magsus.errors import InfeasibleError


def _random_system(seed: int, n: int, m: int):
    rng = np.random.default_rng(seed)
    return rng.normal(size=(n, n)), rng.normal(size=(n, m))


@given(st.integers(0, 10_000), st.integers(2, 5), st.integers(1, 2))
def test_place_puts_the_poles_where_asked(seed, n, m):
    a, b = _random_system(seed, n, m)
    poles = -np.arange(1, n + 1, dtype=float)
    k = ctl.place(a, b, poles)
    assert k.shape == (m, n)
    ev = ctl.closed_loop_poles(a, b, k)  # A - B K
    assert ctl.pole_distance(ev, poles) < 1e-6 * max(1.0, np.abs(a).max() * n)


def test_place_complex_pairs_single_input():
    # double integrator: poles -2 +- 3j exactly
    a = np.array([[0.0, 1.0], [0.0, 0.0]])
    b = np.array([0.0, 1.0])
    k = ctl.place(a, b, [-2 + 3j, -2 - 3j])
    np.testing.assert_allclose(k, [[13.0, 4.0]], rtol=1e-12)  # s^2 + 4 s + 13


def test_uncontrollable_pair_is_reported_not_placed():
    a = np.diag([1.0, 2.0])
    b = np.array([1.0, 0.0])
    with pytest.raises(InfeasibleError, match="not controllable.*rank 1 of 2"):
        ctl.place(a, b, [-1.0, -2.0])


def test_lqr_is_stabilising_and_consistent():
    a, b = _random_system(3, 4, 2)
    k, ev = ctl.lqr(a, b, np.eye(4), np.eye(2))
    assert np.all(ev.real < 0)
    assert ctl.pole_distance(ctl.closed_loop_poles(a, b, k), ev) < 1e-8


def test_rank_test_does_not_depend_on_units():
    # the same system in metres and in micrometres: balanced rank is the same
    a = np.array([[0.0, 1.0], [4.0e3, 0.0]])
    b = np.array([[0.0], [1.0]])
    t = np.diag([1e6, 1.0])
    assert ctl.controllability_rank(a, b).rank == 2
    assert ctl.controllability_rank(t @ a @ np.linalg.inv(t), t @ b).rank == 2
    assert ctl.observability_rank(a, np.array([[1.0, 0.0]])).rank == 2
    assert ctl.observability_rank(a, np.array([[0.0, 0.0]])).rank == 0


def test_pole_distance_matches_best_pairing():
    assert ctl.pole_distance([1, 2, 3], [3, 1, 2]) == 0.0
    assert ctl.pole_distance([1j, -1j], [-1j, 1.5j]) == pytest.approx(0.5)


def test_rank_result_follows_the_result_protocol():
    """RankResult: "full-rank" (ok) or "rank-deficient"; the message gives the ranks."""
    a = np.array([[0.0, 1.0], [4.0e3, 0.0]])
    r = ctl.controllability_rank(a, np.array([[0.0], [1.0]]))
    assert r.ok and r.status == "full-rank" and r.status in r.STATUSES
    assert r.message.startswith("rank 2 of 2") and r.to_dict()["ok"] is True
    bad = ctl.observability_rank(a, np.array([[0.0, 0.0]]))
    assert not bad.ok and bad.status == "rank-deficient" and bad.status in bad.STATUSES
    assert bad.message.startswith("rank 0 of 2")
    assert bad.to_dict()["ok"] is False and bad.to_dict()["is_full"] is False
