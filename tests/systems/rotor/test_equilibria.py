"""Equilibria of the rotor closed loops (Hebbale & Taylor eqs 1-9, 21) and their continuation
in speed, checked by independent routes: residuals of the vector field, eigenvalue counts
along the branches, and the multi-start root search against the continued branches."""

from functools import cache

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from magsus.dynamics import continuation as cont


@cache
def _model(name):
    """The closed loop of a built-in rotor system with the gains of its design poles."""
    from magsus.systems.rotor import design as ds
    from magsus.systems.rotor import dynamics as dy
    from magsus.systems.rotor.models import Bearing
    from magsus.systems.rotor.schema import load_rotor_system

    system = load_rotor_system(name)
    plant = Bearing.from_system(system)
    des = dy.design_controller(
        plant,
        ds.poles_from_pairs(system.control.poles),
        direction_y=system.control.input_direction_y,
    )
    return plant.with_gains(des.gains)


@pytest.mark.parametrize("name", ["two-magnet", "four-magnet"])
def test_branches_bifurcations_and_eigenvalue_counts(name):
    """Continuation in speed from every equilibrium at rest: every branch point is an
    equilibrium (scaled residual < 1e-8, observed 1e-10); each Hopf point has a complex pair
    on the imaginary axis (|Re| < 1e-6 max|eig|, observed 3e-10) whose |Im| is the reported
    frequency (1e-6 rel); each fold has a singular scaled Jacobian (sigma_min/sigma_max
    < 1e-8, observed 1e-12); and, independently, the number of located events equals the
    number of times the count of unstable eigenvalues changes along the branch."""
    from magsus.systems.rotor import dynamics as dy

    model = _model(name)
    sc = model.state_scale
    for e in dy.equilibria(model, 0.0):
        br = dy.continue_in_speed(model, e.state, 50000.0)
        assert max(np.abs(model.rhs(x, p) / sc).max() for x, p in zip(br.x, br.p)) < 1e-8
        for b in br.bifurcations:
            J = model.jacobian(b.x, b.p)
            assert np.abs(model.rhs(b.x, b.p) / sc).max() < 1e-8
            ev = np.linalg.eigvals(J)
            if b.kind == "hopf":
                cx = ev[np.abs(ev.imag) > 1e-6]
                k = np.argmin(np.abs(cx.real))
                assert abs(cx[k].real) < 1e-6 * np.abs(ev).max()
                assert abs(cx[k].imag) == pytest.approx(b.frequency, rel=1e-6)
            else:
                sv = np.linalg.svd(J * sc[None, :] / sc[:, None], compute_uv=False)
                assert sv[-1] < 1e-8 * sv[0]
        n_unst = np.sum(br.eigenvalues.real > 0, axis=1)
        assert np.count_nonzero(np.diff(n_unst)) == len(br.bifurcations)


@pytest.mark.parametrize(
    "name, rpms", [("four-magnet", (2000.0, 3500.0)), ("two-magnet", (30000.0, 44000.0))]
)
def test_equilibria_at_speed_are_the_continued_branches(name, rpms):
    """Two independent routes to the equilibria at a speed: the multi-start root search of
    :func:`equilibria` and the branches continued from the equilibria at rest (each branch
    crossing of the speed, Newton-corrected) give the same set (1e-5 in scaled states):
    9 and 7 for four magnets at 2000 and 3500 rpm (two folds near 3370 rpm), 3 for two."""
    from magsus.systems.rotor import dynamics as dy

    model = _model(name)
    sc = model.state_scale
    brs = [dy.continue_in_speed(model, e.state, 50000.0) for e in dy.equilibria(model, 0.0)]
    for rpm in rpms:
        found = []
        for br in brs:
            for k in np.flatnonzero((br.p[:-1] - rpm) * (br.p[1:] - rpm) <= 0):
                r = cont.solve_equilibrium(lambda x, p: model.rhs(x, p), br.x[k], rpm, scale=sc)
                assert r.converged
                if all(np.max(np.abs((r.x - q) / sc)) > 1e-6 for q in found):
                    found.append(r.x)
        eqs = dy.equilibria(model, rpm)
        assert len(eqs) == len(found)
        for e in eqs:
            assert min(np.max(np.abs((e.state - q) / sc)) for q in found) < 1e-5


@settings(max_examples=10)
@given(st.floats(0.0, 40000.0))
def test_rotor_equilibria_are_zeros_of_the_vector_field(rpm):
    """Every equilibrium returned at any speed is a zero of the closed-loop right-hand side
    (eqs 1, 2, 5-9, 21): |dX/dt| < 1e-7 in every component (accelerations in m/s^2 against
    g = 9.81, current rates in A/s), and lies inside the clearance."""
    from magsus.systems.rotor import dynamics as dy

    two_magnet = _model("two-magnet")
    eqs = dy.equilibria(two_magnet, rpm)
    assert eqs
    for e in eqs:
        assert np.abs(two_magnet.rhs(e.state, rpm)).max() < 1e-7
        assert abs(e.state[1]) < two_magnet.clearance
