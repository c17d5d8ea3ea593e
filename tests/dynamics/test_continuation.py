"""Generic equilibria / continuation / fold / Hopf / Lyapunov machinery on systems with known
answers."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from magsus.dynamics import continuation as c
from magsus.dynamics import simulate as sim


def fold_field(x, p):
    """x' = p - x^2, y' = -y: folds at p = 0 (branches x = +-sqrt(p))."""
    x = np.asarray(x, float)
    return np.stack([p - x[0] ** 2, -x[1]])


def hopf_field(sigma, a=None):
    """Hopf normal form in a linearly transformed frame with an extra stable direction:
    u' = p u - w v + sigma u r^2, v' = w u + p v + sigma v r^2, s' = -3 s with w = 2."""
    tm = np.array([[1.0, 0.3, 0.0], [0.2, 1.0, 0.1], [0.0, 0.4, 1.0]]) if a is None else a
    ti = np.linalg.inv(tm)

    def f(x, p):
        x = np.asarray(x, float)
        z = np.tensordot(ti, x, axes=(1, 0))
        u, v, s = z
        r2 = u * u + v * v
        dz = np.stack([p * u - 2 * v + sigma * u * r2, 2 * u + p * v + sigma * v * r2, -3 * s])
        return np.tensordot(tm, dz, axes=(1, 0))

    return f


@given(st.floats(-3, 3), st.floats(-3, 3), st.floats(-1, 1))
def test_jacobian_fd_vectorised_matches_loop(x0, x1, p):
    f = hopf_field(-1.0)
    x = np.array([x0, x1, 0.5])
    ja = c.jacobian_fd(f, x, p)
    jb = c.jacobian_fd(f, x, p, vectorized=False)
    np.testing.assert_allclose(ja, jb, rtol=1e-6, atol=1e-6)


def test_continuation_through_fold():
    br = c.continue_equilibria(
        fold_field,
        np.array([1.0, 0.0]),
        1.0,
        2.0,
        p_min=-1.0,
        direction=-1,
        ds=0.1,
        ds_max=0.2,
        p_tol=1e-8,
    )
    folds = [b for b in br.bifurcations if b.kind == "fold"]
    assert len(folds) == 1
    assert folds[0].p == pytest.approx(0.0, abs=1e-6)
    assert br.x[-1, 0] < 0  # came back on the other branch
    assert np.all(np.abs(br.p - br.x[:, 0] ** 2) < 1e-8)


ROT = np.array(
    [[np.cos(0.7), -np.sin(0.7), 0.0], [np.sin(0.7), np.cos(0.7), 0.0], [0.0, 0.0, 1.0]]
) @ np.array([[1.0, 0.0, 0.0], [0.0, 0.6, -0.8], [0.0, 0.8, 0.6]])


@pytest.mark.parametrize("sigma, kind", [(-1.0, "supercritical"), (0.5, "subcritical")])
def test_hopf_location_and_lyapunov(sigma, kind):
    """Orthogonal frame change: l1 is invariant and equals sigma / w."""
    f = hopf_field(sigma, a=ROT)
    br = c.continue_equilibria(f, np.zeros(3), -0.5, 0.5, ds=0.1, ds_max=0.2, p_tol=1e-9)
    hopf = [b for b in br.bifurcations if b.kind == "hopf"]
    assert len(hopf) == 1
    h = hopf[0]
    assert h.p == pytest.approx(0.0, abs=1e-7)
    assert h.frequency == pytest.approx(2.0, rel=1e-6)
    # Kuznetsov 3.20 with <q, q> = 1: x = 2 Re(z q), |x|^2 = 2 |z|^2, so the cubic
    # coefficient of z is 2 sigma and l1 = 2 sigma / w = sigma for w = 2
    assert h.lyapunov == pytest.approx(2 * sigma / 2.0, rel=1e-3)
    assert h.criticality == kind
    # a non-orthogonal frame changes the normalisation of l1 but never its sign
    hs = c.locate_hopf_in_p(hopf_field(sigma), np.zeros(3), -0.3, 0.2, p_tol=1e-10)
    assert hs.criticality == kind


def _two_oscillators(spectator_re):
    def f(x, p):
        a = np.array(
            [
                [spectator_re, -3.0, 0, 0],
                [3.0, spectator_re, 0, 0],
                [0, 0, p - 1.0, -2.0],
                [0, 0, 2.0, p - 1.0],
            ]
        )
        return a @ x - x**3

    return f


def test_hopf_found_with_a_stable_spectator_pair():
    """Control for the test below: x3, x4 oscillator with Re = p - 1 crosses at p = 1
    (supercritical, l1 = -3/4 in the Guckenheimer-Holmes normalisation the code returns,
    w = 2 rad/s); the spectator pair is stable (Re = -1)."""
    br = c.continue_equilibria(_two_oscillators(-1.0), np.zeros(4), 0.0, 2.0, ds=0.05, ds_max=0.1)
    (h,) = br.bifurcations
    assert h.kind == "hopf" and h.p == pytest.approx(1.0, abs=1e-3)
    assert h.frequency == pytest.approx(2.0, rel=1e-6)
    assert h.lyapunov == pytest.approx(-0.75, rel=1e-3)


def test_hopf_found_with_an_unstable_spectator_pair():
    """With the spectator pair unstable (Re = +1) the crossing at p = 1 is a Hopf point of
    the branch all the same: the Hopf test function follows each complex pair, not the
    largest real part over the pairs (which stays positive here)."""
    br = c.continue_equilibria(_two_oscillators(1.0), np.zeros(4), 0.0, 2.0, ds=0.05, ds_max=0.1)
    assert [b.kind for b in br.bifurcations] == ["hopf"]
    assert br.bifurcations[0].p == pytest.approx(1.0, abs=1e-3)


def test_locate_hopf_in_p_and_cycle_prediction():
    f = hopf_field(-1.0, a=np.eye(3))
    h = c.locate_hopf_in_p(f, np.zeros(3), -0.3, 0.2, p_tol=1e-10)
    assert h.p == pytest.approx(0.0, abs=1e-9)
    p = 0.04
    amp = c.hopf_cycle_prediction(f, h, p, np.zeros(3))
    # exact cycle radius sqrt(p / 1) = 0.2
    assert amp[0] == pytest.approx(0.2, rel=1e-6)
    tr = sim.simulate(f, np.array([0.05, 0.0, 0.1]), 200.0, p, method="BDF", rtol=1e-8)
    assert sim.cycle_amplitude(tr.t, tr.x, 0, 150.0) == pytest.approx(0.2, rel=1e-3)


def test_simulate_events():
    f = lambda x, p: -np.asarray(x)  # noqa: E731 (a one-line function of the test)
    tr = sim.simulate(f, np.array([1.0, 1.0]), 50.0, target=np.zeros(2), converge_tol=1e-3)
    assert tr.outcome == "converged" and tr.t[-1] < 10
    g = lambda x, p: np.asarray(x)  # noqa: E731 (a one-line function of the test)
    tr = sim.simulate(g, np.array([1.0, 1.0]), 50.0, inside=lambda x: 10 - np.max(x))
    assert tr.outcome == "diverged" and tr.t[-1] == pytest.approx(np.log(10), rel=1e-3)


def test_integrator_failure_is_not_reported_as_divergence():
    """solve_ivp stopping (status < 0) is an integrator failure, not a divergence of the
    physics: dx/dt = x^2 from x = 1 blows up at t = 1, where the step size collapses."""
    tr = sim.simulate(lambda x, p: x**2, [1.0], 2.0, vectorized=False)
    assert tr.outcome.startswith("integrator failed (")
    assert sim.simulate(lambda x, p: -x, [1.0], 1.0, vectorized=False).outcome == "undecided"


def test_simulation_started_outside_its_region_is_diverged():
    """A run that starts outside the admissible region is "diverged" at once (the region's
    event function only sees crossings, so the start is checked on its own)."""
    tr = sim.simulate(lambda x, p: -x, [2.0], 1.0, inside=lambda x: 1.0 - x[0], vectorized=False)
    assert tr.outcome == "diverged" and tr.t.size == 1


def _disc_field(x, p):
    """x' = x (|x|^2 - 1): the origin attracts exactly the open unit disc."""
    x = np.asarray(x, float)
    return x * (x[0] ** 2 + x[1] ** 2 - 1)


def _decide(ic):
    return sim.simulate(
        _disc_field,
        np.array(ic),
        50.0,
        target=np.zeros(2),
        inside=lambda x: 3 - np.hypot(*x),
        method="BDF",
    ).outcome


def test_basin_grid_unit_disc():
    """Domain of convergence of x' = x (|x|^2 - 1): the unit disc."""
    u = np.linspace(-1.4, 1.4, 8)
    calls = []
    res = sim.basin_grid(_decide, u, u, workers=1, progress=lambda k, n: calls.append(k))
    inside = np.hypot(*np.meshgrid(u, u)) < 1
    assert np.array_equal(res.outcome == "converged", inside)
    assert calls[-1] == 64


def test_newton_branch_and_transient_follow_the_result_protocol():
    """NewtonResult ("converged"/"not-converged"), Branch (from stop_reason) and Transient
    (from outcome): ``ok``, ``status`` in STATUSES and ``message``, success and failure."""
    n = c.solve_equilibrium(fold_field, [2.0, 1.0], 1.0)
    assert n.ok and n.status == "converged" and n.status in n.STATUSES
    assert n.message.startswith("Newton converged") and n.to_dict()["ok"] is True
    n = c.solve_equilibrium(fold_field, [2.0, 1.0], -1.0)  # p < 0: no equilibrium
    assert not n.ok and n.status == "not-converged" and not n.converged
    assert n.message.startswith("Newton did not converge in 40 iterations")
    br = c.continue_equilibria(
        fold_field, np.array([1.0, 0.0]), 1.0, 2.0, p_min=-1.0, direction=-1, ds=0.1, ds_max=0.2
    )
    assert br.ok and br.stop_reason == "parameter bound" and br.status == "parameter-bound"
    assert br.status in br.STATUSES and "parameter range" in br.message
    assert br.to_dict()["stop_reason"] == "parameter bound" and br.to_dict()["ok"] is True
    br = c.continue_equilibria(
        fold_field,
        np.array([1.0, 0.0]),
        1.0,
        2.0,
        p_min=-1.0,
        direction=-1,
        ds=0.1,
        ds_max=0.2,
        max_steps=3,
    )
    assert not br.ok and br.status == "max-steps" and "step limit" in br.message
    f = lambda x, p: -np.asarray(x)  # noqa: E731 (a one-line function of the test)
    tr = sim.simulate(f, np.array([1.0, 1.0]), 50.0, target=np.zeros(2), converge_tol=1e-3)
    assert tr.ok and tr.status == "converged" and tr.status in tr.STATUSES
    assert tr.message.startswith("the state reached the target") and tr.to_dict()["ok"]
    g = lambda x, p: np.asarray(x)  # noqa: E731 (a one-line function of the test)
    tr = sim.simulate(g, np.array([1.0, 1.0]), 50.0, inside=lambda x: 10 - np.max(x))
    assert not tr.ok and tr.status == "diverged" and tr.outcome == "diverged"
    assert "left the admissible region" in tr.message
    tr = sim.simulate(g, np.array([1.0, 1.0]), 1.0)
    assert not tr.ok and tr.status == "undecided" and tr.status in tr.STATUSES
