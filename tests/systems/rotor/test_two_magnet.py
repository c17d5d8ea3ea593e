"""Two-magnet vertical bearing (Hebbale & Taylor eqs 21-24, Table 2, Figs 4-7)."""

import numpy as np
import pytest

from magsus.dynamics import continuation as cont
from magsus.reference import hebbale_taylor as pub
from magsus.systems.rotor import design as d
from magsus.systems.rotor import dynamics as dy
from magsus.systems.rotor.models import Bearing
from magsus.systems.rotor.schema import load_rotor_system


@pytest.fixture(scope="module")
def system():
    return load_rotor_system("two-magnet")


@pytest.fixture(scope="module")
def plant(system):
    return Bearing.from_system(system)


@pytest.fixture(scope="module")
def design(plant, system):
    return dy.design_controller(
        plant,
        d.poles_from_pairs(system.control.poles),
        direction_y=system.control.input_direction_y,
    )


@pytest.fixture(scope="module")
def model(plant, design):
    return plant.with_gains(design.gains)


@pytest.fixture(scope="module")
def sweep(model):
    return dy.speed_sweep(model, 50000.0)


def test_pinned_modelling_choices(system, plant):
    """The choices the text leaves open (docs/rotor.md shows the sensitivity)."""
    assert system.control.input_direction_y == (3.0, 1.0)  # Table 2 rows are 3:1
    assert plant.force_model == "field" and plant.eddy.harmonics == 25
    assert plant.cos_theta == pytest.approx(np.cos(np.radians(15.0)))
    assert system.gap == "balance"


def test_design_places_poles(design, system):
    """Our gains place -1000, -1000, -100 +- 100j in the App.-A design model (eq 23)."""
    target = d.poles_from_pairs(system.control.poles)
    assert d.pole_distance(design.circuit_poles, target) < 1e-2
    assert design.controllable
    # rank one along the chosen input direction (the paper's "arbitrary vector")
    assert np.linalg.matrix_rank(design.gains, tol=1e-6 * np.abs(design.gains).max()) == 1
    np.testing.assert_allclose(design.gains[0] / design.gains[1], 3.0, rtol=1e-9)


def test_field_model_poles_near_design(design):
    """At zero speed the App.-B model's slow pair is near -100 +- 100j (paper: "very near";
    the double pole at -1000 splits, as a double root does under perturbation)."""
    slow = design.field_poles[np.abs(design.field_poles.imag) > 1]
    assert np.max(np.abs(np.abs(slow) - abs(-100 + 100j))) < 5.0


def test_input_direction_changes_gains_not_poles(plant, system):
    p = d.poles_from_pairs(system.control.poles)
    d1 = dy.design_controller(plant, p, direction_y=(3.0, 1.0))
    d2 = dy.design_controller(plant, p, direction_y=(1.0, 0.0))
    assert d.pole_distance(d2.circuit_poles, p) < 1e-2
    assert np.max(np.abs(d1.gains - d2.gains)) > 100.0


def test_published_gain_audit(plant, system):
    """Table 2's gains do not place the stated poles in the stated model under any reading
    (docs/rotor.md): the closed-loop trace is far from the design sum -2200."""
    audit = dy.audit_published(plant, system)
    assert not audit.places_design_poles
    assert all(r.distance > 100.0 for r in audit.readings)
    assert audit.design_trace == pytest.approx(-2200.0)
    assert all(abs(r.trace - audit.design_trace) > 1000.0 for r in audit.readings)


def test_three_equilibria(model):
    """Three equilibria at zero speed (Fig. 4): centre stable, outer ones unstable."""
    eqs = dy.equilibria(model, 0.0)
    assert len(eqs) == 3
    assert abs(eqs[0].state[1]) < 1e-9 and eqs[0].stable
    ys = sorted(e.state[1] for e in eqs[1:])
    assert ys[0] < 0 < ys[1]
    assert all(not e.stable for e in eqs[1:])
    for e in eqs:
        np.testing.assert_allclose(model.rhs(e.state, 0.0), 0.0, atol=1e-6)


def test_hopf_located_and_supercritical(model, sweep):
    """One Hopf point on the central branch, located to 1 rpm, supercritical (published:
    supercritical at 40406 rpm; our controller differs, see the audit)."""
    _, hopf, _ = sweep
    assert len(hopf) == 1
    h = hopf[0]
    assert h.kind == pub.TWO_HOPF_KIND
    f = lambda x, p: model.rhs(x, p)  # noqa: E731 (a one-line function of the test)
    test = []
    for p in (h.rpm - 1.0, h.rpm + 1.0):
        x = cont.solve_equilibrium(f, h.state, p, scale=model.state_scale).x
        test.append(cont.hopf_test(np.linalg.eigvals(model.jacobian(x, p))))
    assert test[0] < 0 < test[1]
    # our value with the pinned choices (docs/rotor.md: 22267 rpm; 0.5 %)
    assert h.rpm == pytest.approx(22267.0, rel=5e-3)


def test_hopf_speed_is_marginal_not_stable(model, sweep):
    """At the located Hopf speed the central equilibrium is 'marginal' (|Re| of the crossing
    pair within 1e-6 |lambda|), not 'stable' on a real part of -7e-7 1/s (issue 17); 1 % of
    the speed either side, the verdict is stable below and unstable above."""
    h = sweep[1][0]
    at = dy.equilibria(model, h.rpm)[0]
    assert at.status == "marginal" and not at.stable and not at.ok
    assert at.to_dict()["stable"] is False and at.to_dict()["status"] == "marginal"
    pair = at.eigenvalues[np.argmin(np.abs(at.eigenvalues.real))]
    assert abs(pair.real) <= 1e-6 * abs(pair)
    assert abs(abs(pair.imag) - h.frequency) < 1e-3 * h.frequency
    assert dy.equilibria(model, 0.99 * h.rpm)[0].status == "stable"
    assert dy.equilibria(model, 1.01 * h.rpm)[0].status == "unstable"


def test_fold_after_hopf_near_published(sweep):
    """Centre and lower equilibria coalesce within 8 % of 47000 rpm, after the Hopf."""
    br, hopf, folds = sweep
    assert len(folds) == 1
    assert folds[0] == pytest.approx(pub.TWO_FOLD_RPM, rel=0.08)
    assert folds[0] > hopf[0].rpm
    # after the fold the branch returns as the lower equilibrium
    assert br.x[-1, 1] < br.x[np.argmax(br.p), 1]


@pytest.fixture(scope="module")
def limit_cycle(model, sweep):
    _, hopf, _ = sweep
    return dy.check_limit_cycle(model, hopf[0])


def test_stable_limit_cycle_simulated(limit_cycle):
    """Just above the Hopf, runs started inside and outside the predicted cycle both settle
    on it (supercritical, Fig. 7)."""
    chk = limit_cycle
    assert chk.stable_cycle, chk


def test_lyapunov_coefficient_step_independent(model, sweep):
    _, hopf, _ = sweep
    h = hopf[0]
    vals = [
        cont.lyapunov_coefficient(
            lambda x, p: model.rhs(x, p), h.state, h.rpm, scale=model.state_scale, h=s
        )[0]
        for s in (3e-3, 3e-2)
    ]
    assert vals[0] == pytest.approx(vals[1], rel=1e-3)
    assert h.lyapunov == pytest.approx(vals[1], rel=1e-3)


# ------------------------------------------------------------------ result protocol
def test_gain_audit_result_protocol(plant, system, design):
    """The printed gains miss the design poles (not ok); our own gains, audited the same
    way, place them (ok)."""
    audit = dy.audit_published(plant, system)
    assert not audit.ok and audit.status == "misses-design-poles"
    assert audit.status in audit.STATUSES
    assert "misses the design poles" in audit.message
    assert audit.to_dict()["ok"] is False
    a, b = plant.design_model()
    ours = d.audit_gains(a, b, design.gains, d.poles_from_pairs(system.control.poles))
    assert ours.ok and ours.status == "places-design-poles" and ours.places_design_poles
    assert "as printed" in ours.message and "places the design poles" in ours.message


def test_equilibrium_result_protocol(model):
    """Centre stable (ok), outer equilibria unstable; an eigenvalue on the imaginary axis
    is "marginal"."""
    eqs = dy.equilibria(model, 0.0)
    c = eqs[0]
    assert c.ok and c.status == "stable" and c.status in c.STATUSES
    assert c.message.startswith("stable")
    d0 = c.to_dict()
    assert d0["ok"] is True and d0["stable"] is True and d0["n_unstable"] == 0
    for e in eqs[1:]:
        assert not e.ok and e.status == "unstable" and e.n_unstable >= 1
        assert f"{e.n_unstable} eigenvalue(s) with positive real part" in e.message
    m = dy.Equilibrium(c.state, np.array([-1.0 + 0j, 2j, -2j]), 0.0)
    assert not m.ok and not m.stable and m.status == "marginal" and m.n_unstable == 0


def test_limit_cycle_check_result_protocol(limit_cycle):
    """ok for the simulated supercritical cycle; "no-cycle-predicted" and "off-prediction"
    otherwise."""
    chk = limit_cycle
    assert chk.ok and chk.status == "stable-cycle" and chk.status in chk.STATUSES
    assert "against the predicted" in chk.message
    assert chk.to_dict()["stable_cycle"] is True
    none = dy.LimitCycleCheck(chk.rpm, float("nan"), 1e-6, 1e-6, 1.0)
    assert not none.ok and none.status == "no-cycle-predicted"
    assert "no limit cycle predicted" in none.message
    off = dy.LimitCycleCheck(chk.rpm, chk.predicted, 2 * chk.predicted, chk.predicted, 1.0)
    assert not off.ok and off.status == "off-prediction" and "not within 25 %" in off.message
