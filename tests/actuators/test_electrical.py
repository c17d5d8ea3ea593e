"""Electrical side (Meeker 1996 eq. 3.7, App. B.1 eq. B.4, eq. 9.11)."""

import numpy as np
import pytest

from magsus.actuators.circuit import asymmetric_six_pole, symmetric_radial_bearing
from magsus.actuators.electrical import (
    inductance_matrix,
    minimum_bias_magnitude,
    slew_rate_bound,
    slew_rate_realizable,
)
from magsus.constants import MU0
from magsus.errors import ConfigError, InfeasibleError


def test_inductance_eq_3_7_and_flux_linkage():
    """L = diag(N) R^-1 N: symmetric for equal-turn poles, singular along (1..1) (App B.2),
    and the stored energy i'Li/2 equals the gap energy sum g a b^2/(2 mu0) (eq. 3.11)."""
    b = symmetric_radial_bearing(8)
    L = inductance_matrix(b)
    np.testing.assert_allclose(L, np.eye(8) - 1 / 8, atol=1e-12)
    np.testing.assert_allclose(L @ np.ones(8), 0, atol=1e-12)
    a = asymmetric_six_pole()
    L = inductance_matrix(a)
    np.testing.assert_allclose(L, L.T, rtol=1e-10, atol=1e-18)
    i = np.random.default_rng(0).standard_normal(6)
    bgap = a.V() @ i
    E_gap = np.sum(a.gap * a.area * bgap**2 / (2 * MU0))
    assert 0.5 * i @ L @ i == pytest.approx(E_gap, rel=1e-10)


def test_slew_rate_bound_eq_B4():
    """||di/dt|| <= v_o / sigma_max(L) gives |L di/dt|_inf <= v_o (eq. B.4)."""
    L = inductance_matrix(asymmetric_six_pole())
    v_o = 48.0
    r = slew_rate_bound(L, v_o)
    rng = np.random.default_rng(1)
    d = rng.standard_normal((200, 6))
    d *= r / np.linalg.norm(d, axis=1, keepdims=True)
    assert np.all(np.abs(d @ L.T) <= v_o * (1 + 1e-12))
    assert np.all(slew_rate_realizable(0.999 * d, L, v_o))
    assert not slew_rate_realizable(1.01 * d[0], L, v_o)
    with pytest.raises(ConfigError, match="positive"):
        slew_rate_bound(L, 0.0)


def test_minimum_bias_magnitude_eq_9_11():
    """At i = c i_o the worst-direction slew |di/dt| = |df/dt|/(2 c sigma_min(H)) equals the
    bound of eq. B.4 for the returned c; the printed eq. 9.11 (no factor 1/2) is twice c."""
    b = symmetric_radial_bearing(8)
    M = b.M()
    L = b.inductance()
    u = np.array([1, -1, 1, -1, 1, -1, 1, -1.0]) / np.sqrt(8)  # NSNS bias (ch. 9)
    res = minimum_bias_magnitude(M, u, L, v_o=10.0, dfdt_max=3.0)
    assert res.c_as_printed == pytest.approx(2 * res.c)
    H = 2 * res.c * np.einsum("a,jab->jb", u, M)  # df/di at c u
    worst = np.linalg.svd(np.linalg.pinv(H), compute_uv=False)[0] * 3.0
    assert worst == pytest.approx(slew_rate_bound(L, 10.0), rel=1e-10)
    with pytest.raises(InfeasibleError, match="rank deficient"):
        minimum_bias_magnitude(M, np.ones(8), L, 10.0, 1.0)
