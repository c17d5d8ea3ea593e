"""Four-magnet bearing (Hebbale & Taylor eqs 1-9, 25-28, Table 3, Figs 9-12)."""

import numpy as np
import pytest

from magsus.reference import hebbale_taylor as pub
from magsus.systems.rotor import design as d
from magsus.systems.rotor import dynamics as dy
from magsus.systems.rotor.models import Bearing
from magsus.systems.rotor.schema import load_rotor_system
from magsus.systems.rotor.transients import basin_of_attraction, transient


@pytest.fixture(scope="module")
def system():
    return load_rotor_system("four-magnet")


@pytest.fixture(scope="module")
def plant(system):
    return Bearing.from_system(system)


@pytest.fixture(scope="module")
def design(plant, system):
    return dy.design_controller(plant, d.poles_from_pairs(system.control.poles))


@pytest.fixture(scope="module")
def model(plant, design):
    return plant.with_gains(design.gains)


@pytest.fixture(scope="module")
def eqs0(model):
    return dy.equilibria(model, 0.0)


def test_per_axis_design(design, system):
    """Each axis placed at -1000, -1000, -100 +- 100j (eq 27); x by the mirror-symmetric
    modal design because no single direction reaches the common-mode current."""
    p = d.poles_from_pairs(system.control.poles)
    assert d.pole_distance(design.circuit_poles, np.concatenate([p, p])) < 1e-2
    assert design.directions["x"] == "mirror-symmetric modal"
    k = design.gains
    np.testing.assert_allclose(k[1, [2, 3]], -k[3, [2, 3]], rtol=1e-9)  # mirror symmetric
    np.testing.assert_allclose(k[1, [5, 7]], k[3, [7, 5]], rtol=1e-9)


def test_published_x_columns_uncontrollable(plant):
    """Table 3's identical x-columns drive the common-mode current only (rank 1 of 4 on the
    x axis); the differential direction (1, -1) cannot reach the common mode (rank 3)."""
    from magsus.dynamics.control import controllability_rank

    a, b = plant.design_model()
    st = dy.X_STATES
    bv = b[np.ix_(st, [1, 3])] @ np.array([1.0, 1.0])
    assert controllability_rank(a[np.ix_(st, st)], bv[:, None]).rank == 1
    bd = b[np.ix_(st, [1, 3])] @ np.array([1.0, -1.0])
    assert controllability_rank(a[np.ix_(st, st)], bd[:, None]).rank == 3
    with pytest.raises(Exception, match="not controllable"):
        d.place_direction(
            a[np.ix_(st, st)],
            b[np.ix_(st, [1, 3])],
            [-1000, -1000, -100 + 100j, -100 - 100j],
            (1, 1),
        )


def test_nine_equilibria_at_rest(eqs0, model):
    """3 x 3 = 9 equilibria inside the clearance at zero speed; the centre is stable, the
    eight outlying ones unstable."""
    assert len(eqs0) == pub.FOUR_N_EQUILIBRIA
    assert eqs0[0].stable and np.max(np.abs(eqs0[0].state[[1, 3]])) < 1e-12
    assert all(not e.stable for e in eqs0[1:])
    xs = sorted({round(e.state[3], 7) for e in eqs0})
    ys = sorted({round(e.state[1], 7) for e in eqs0})
    assert len(xs) == 3 and len(ys) == 3
    assert xs[0] == pytest.approx(-xs[2], rel=1e-6)  # mirror symmetric in x


def test_continuation_of_all_nine(model, eqs0):
    """All nine continued in speed; outlying branches are unstable until they fold, and the
    centre coalesces with an outlying point (a fold) - the coalescences of Fig. 9."""
    folds = []
    for k, e in enumerate(eqs0):
        br = dy.continue_in_speed(model, e.state, 30000.0, ds_max=0.2)
        fk = [b.p for b in br.bifurcations if b.kind == "fold"]
        folds.append(fk)
        if k:
            first = np.argmax(br.p) if fk else len(br.p)
            assert not np.any(br.stable[1 : first - 1])
    assert len(folds[0]) == 1
    centre_fold = folds[0][0]
    partners = [k for k in range(1, 9) if any(abs(f - centre_fold) < 1.0 for f in folds[k])]
    assert len(partners) == 1


def test_transient_at_2500_rpm(model):
    """Fig. 11: at 2500 rpm small offsets converge, larger ones diverge."""
    eq = dy.equilibria(model, pub.FOUR_TRANSIENT_RPM)[0]
    assert eq.stable
    small = transient(model, eq.state, 2500.0, (2e-5, 2e-5))
    large = transient(model, eq.state, 2500.0, (1e-4, 1e-4))
    assert small.outcome == "converged"
    assert large.outcome == "diverged"


def test_basin_grid_parallel_with_progress(model):
    eq = dy.equilibria(model, 2500.0)[0]
    seen = []
    res = basin_of_attraction(
        model, eq.state, 2500.0, 2e-4, n=3, workers=2, progress=lambda k, n: seen.append((k, n))
    )
    assert res.outcome.shape == (3, 3)
    assert res.outcome[1, 1] == "converged"
    assert res.outcome[0, 0] == "diverged" and res.outcome[2, 2] == "diverged"
    assert seen[-1] == (9, 9)
