"""Nonlinear verification of the bearing (issue 14, part 2): the closed-form force against the
re-solved circuit, the simulation against the linear closed loop for small loads and where
they part for large ones, the amplifier's current and slew limits, the static equilibrium,
seeded noise, the largest step load, the fault-tolerant law and the recovery of the built-in
SI 8-pole bearing from each of the 11 unique fault cases of App. A.

Tolerances: force 1e-12 relative; small-load peak excursion 1 % (the acceptance of the issue);
the recovery band is :data:`~magsus.systems.radial_bearing.simulation.RECOVERY_BAND`.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from magsus.errors import ConfigError, InfeasibleError
from magsus.reference import meeker1996 as pub
from magsus.systems.radial_bearing import RadialBearing
from magsus.systems.radial_bearing.fault_recovery import (
    fault_law,
    max_step_load,
    recovery_runs,
)
from magsus.systems.radial_bearing.operating_point import current_gain
from magsus.systems.radial_bearing.simulation import (
    RECOVERY_BAND,
    gap_flux_force,
    prepare,
    simulate,
)
from tests.clihelp import builtin_text, written

SI8 = "bearing-sym8-si"


@pytest.fixture(scope="module")
def setup():
    return prepare(SI8)


@pytest.fixture(scope="module")
def quiet():
    """The built-in without sensor noise."""
    return prepare(SI8, noise_rms=0.0)


def peak_deviation(sim, x0) -> float:
    return float(np.max(np.linalg.norm(sim.x - x0, axis=1)))


def linear_peak(setup, force, T) -> float:
    t = np.arange(0.0, T + 1e-12, 1e-5)
    return float(np.max(np.linalg.norm(setup.loop.step_response(force, t), axis=1)))


# ----------------------------------------------------------------- the force
@settings(max_examples=30)
@given(
    x=st.tuples(st.floats(-2e-4, 2e-4), st.floats(-2e-4, 2e-4)),
    i=st.lists(st.floats(-5.0, 5.0), min_size=8, max_size=8),
)
def test_closed_form_force_is_the_resolved_circuit(x, i):
    """f_q = -sum phi_j^2 G_jq / (2 mu0 a_j) equals i' M_q(x) i of the re-solved circuit."""
    b = RadialBearing.load(SI8)
    x, i = np.array(x), np.array(i)
    f, flux = gap_flux_force(b.circuit, x, i)
    ref = np.einsum("a,jab,b->j", i, b.circuit.M(x), i)
    scale = max(1e-12, float(np.max(np.abs(b.circuit.M(x)))) * float(i @ i))
    assert np.max(np.abs(f - ref)) <= 1e-12 * scale
    np.testing.assert_allclose(flux, b.circuit.V(x) @ i, rtol=1e-12, atol=1e-15)


def test_closed_form_force_of_an_uneven_bearing():
    b = RadialBearing.load("asym6")
    x, i = np.array([1e-4, -2e-4]), np.linspace(-1, 2, 6)
    f, _ = gap_flux_force(b.circuit, x, i)
    np.testing.assert_allclose(f, np.einsum("a,jab,b->j", i, b.circuit.M(x), i), rtol=1e-12)
    with pytest.raises(ConfigError, match="closes an air gap"):
        gap_flux_force(b.circuit, np.array([2e-3, 0.0]), i)


# ----------------------------------------------------------------- linear vs nonlinear
def test_the_run_starts_at_the_static_equilibrium(quiet):
    """PID: the rotor is centred, u holds the 49 N weight, nothing moves without a load."""
    assert np.allclose(quiet.x0, 0.0) and quiet.u0[1] == pytest.approx(49.05, rel=1e-9)
    sim = simulate(quiet, 0.02)
    assert sim.status == "levitated" and sim.max_excursion_m < 1e-12


def test_pd_equilibrium_under_a_static_load(tmp_path):
    """Without integral action the rotor sits where the exact force balances the load."""
    text = builtin_text(SI8).replace("ki = 1.5e7", "ki = 0.0")
    su = prepare(written(tmp_path, text, "pd.toml"), noise_rms=0.0)
    assert su.x0[1] < -1e-5  # sagged under the weight
    sim = simulate(su, 0.02)
    assert peak_deviation(sim, su.x0) < 1e-12


@pytest.mark.parametrize("load", [1.0, 5.0])
def test_small_steps_match_the_linear_closed_loop(quiet, load):
    """Within 1 % of the continuous linear closed loop (the built-in, with its weight)."""
    sim = simulate(quiet, 0.05, step_load=load)
    lin = linear_peak(quiet, sim.step_load_N, 0.05)
    assert abs(peak_deviation(sim, quiet.x0) / lin - 1) <= 0.01


def test_small_steps_match_without_a_static_load(tmp_path):
    su = prepare(SI8, noise_rms=0.0, static_load=[0.0, 0.0])
    sim = simulate(su, 0.05, step_load=2.0, step_direction_deg=30.0)
    lin = linear_peak(su, sim.step_load_N, 0.05)
    rel = peak_deviation(sim, su.x0) / lin - 1
    assert abs(rel) <= 0.005, rel
    both = simulate(su, 0.05, step_load=2.0, step_direction_deg=30.0, force_model="linearized")
    assert abs(peak_deviation(both, su.x0) / lin - 1) <= 0.005


def test_large_steps_part_from_the_linear_loop(quiet):
    """Near the largest step load the exact force pulls the rotor much further than the
    linear loop says (the negative stiffness grows as the gap closes)."""
    lim = max_step_load(quiet, duration=0.05)
    sim = simulate(quiet, 0.05, step_load=0.95 * lim.step_load_N)
    lin = linear_peak(quiet, sim.step_load_N, 0.05)
    assert peak_deviation(sim, quiet.x0) > 1.2 * lin
    lin_sim = simulate(quiet, 0.05, step_load=0.95 * lim.step_load_N, force_model="linearized")
    assert abs(peak_deviation(lin_sim, quiet.x0) / lin - 1) < 0.01


def test_the_largest_step_load_is_a_boundary(setup):
    lim = max_step_load(setup, duration=0.05, rtol=0.005)
    assert 0 < lim.step_load_N < lim.failed_at_N <= lim.step_load_N * 1.006
    assert lim.max_excursion_m < setup.clearance
    assert simulate(setup, 0.05, step_load=lim.step_load_N).status == "levitated"
    assert simulate(setup, 0.05, step_load=lim.failed_at_N).status == "touchdown"
    assert lim.direction_deg == pytest.approx(setup.op.load_capacity_direction_deg)


def test_touchdown_stops_the_run(setup):
    sim = simulate(setup, 0.05, step_load=2000.0)
    assert sim.status == "touchdown" and not sim.ok
    assert sim.touchdown_at_s is not None and sim.t[-1] == pytest.approx(sim.touchdown_at_s)
    assert sim.max_excursion_m >= setup.clearance


# ----------------------------------------------------------------- amplifier and sensor
def test_current_limit_holds(quiet):
    su = prepare(SI8, noise_rms=0.0, current_limit=2.3)
    sim = simulate(su, 0.03, step_load=150.0)
    assert sim.max_current_A <= 2.3 + 1e-12
    free = simulate(quiet, 0.03, step_load=150.0)
    assert free.max_current_A > 2.3


def max_rate(sim) -> float:
    """Largest |di_j/dt| of the working coils between control instants, A/s (the switched
    law's bias steps; a failed coil's current drops to zero at once, an open circuit)."""
    alive = [j for j in range(sim.i.shape[1]) if j + 1 not in sim.failed_coils]
    return float(np.max(np.abs(np.diff(sim.i[:, alive], axis=0)) / np.diff(sim.t)[:, None]))


def test_slew_limit_holds():
    """|di_j/dt| <= (v_o + R_j |i_j|) / l_j, l_j = mu0 a N^2 / g (App. B.2, eq. B.14),
    seen when the fault-tolerant law switches in a new bias."""
    slow = prepare(SI8, noise_rms=0.0, voltage=20.0)
    c = slow.bearing.circuit
    l = c.mu0 * c.area[0] * c.turns[0] ** 2 / c.gap[0]
    law = fault_law(slow, [1])
    sim = simulate(slow, 0.03, failure=law, fail_at=0.005)
    bound = (20.0 + 0.5 * np.abs(sim.i).max()) / l
    assert max_rate(sim) <= bound * (1 + 1e-9)
    fast = prepare(SI8, noise_rms=0.0)
    assert max_rate(simulate(fast, 0.03, failure=law, fail_at=0.005)) > 2 * bound


def test_noise_is_seeded(setup):
    a = simulate(setup, 0.01, seed=3)
    b = simulate(setup, 0.01, seed=3)
    c = simulate(setup, 0.01, seed=4)
    assert np.array_equal(a.x, b.x) and not np.array_equal(a.x, c.x)
    assert 0 < a.max_excursion_m < 5e-6  # 0.2 um sensor noise moves the rotor a little


def test_substeps_hardly_matter(quiet):
    peaks = [
        peak_deviation(simulate(quiet, 0.03, step_load=50.0, substeps=n), quiet.x0)
        for n in (1, 2, 6)
    ]
    assert max(peaks) / min(peaks) - 1 < 1e-3


# ----------------------------------------------------------------- faults
def test_fault_law_linearizes_without_the_failed_coils(setup):
    law = fault_law(setup, [1, 2])
    assert law.failed == (1, 2) and law.active == "00111111"
    assert np.all(law.bias[:2] == 0) and np.all(law.W[:2] == 0)
    M = setup.bearing.M
    np.testing.assert_allclose(current_gain(M, law.bias, law.W), np.eye(2), atol=1e-9)
    np.testing.assert_allclose(np.einsum("a,jab,b->j", law.bias, M, law.bias), 0, atol=1e-9)
    peak = np.max(np.abs(setup.bearing.V @ law.bias))
    assert peak == pytest.approx(np.max(np.abs(setup.op.bias_flux_T)), rel=1e-9)
    assert 0 < law.load_capacity_N < setup.op.load_capacity_N


def test_a_single_failure_recovers_and_the_switch_happens(setup):
    law = fault_law(setup, [3])
    sim = simulate(setup, 0.05, failure=law, fail_at=0.01)
    assert sim.status == "recovered" and sim.recovered
    assert sim.switch_at_s == pytest.approx(0.011)  # 1 ms detection delay
    assert np.all(sim.i[sim.t > 0.0105][:, 2] == 0.0)


def test_no_switch_means_no_recovery(setup):
    """With a detection delay longer than the run the intact law keeps running on seven
    coils: the rotor does not come back (the failure is not a harmless event)."""
    su = prepare(SI8, detection_delay_s=1.0)
    law = fault_law(su, [1, 2, 3])
    sim = simulate(su, 0.06, failure=law, fail_at=0.01)
    assert sim.status in ("touchdown", "not-recovered") and not sim.recovered


def test_every_unique_fault_case_recovers(setup):
    """The built-in with its PID and 1 ms detection delay: all 11 unique maps of App. A
    (case 1 intact, cases 2-11 with one to three coils failed) end levitated and settled."""
    runs = recovery_runs(setup)
    rows = [r for r, _ in runs]
    assert [r.active for r in rows] == list(pub.APP_A_1_CASES)  # the 11 maps of App. A.1
    assert rows[0].status == "levitated" and rows[0].recovered is None
    for r, sim in runs[1:]:
        assert r.status == "recovered" and r.recovered, (r.case, r.why)
        assert r.linear_stable and r.iso14839_zone == "A"
        assert r.max_excursion_m < setup.clearance
        assert r.final_excursion_m <= RECOVERY_BAND * setup.clearance
        assert sim.fail_at_s == pytest.approx(0.01) and sim.switch_at_s == pytest.approx(0.011)
    worst = max(rows[1:], key=lambda r: r.max_excursion_m)
    assert worst.active == "00011111"  # three neighbouring coils: the weakest case of App. A


# ----------------------------------------------------------------- bad input
@pytest.mark.parametrize(
    "kw, param",
    [
        ({"duration": -1.0}, "duration"),
        ({"duration": 0.01, "force_model": "quadratic"}, "force_model"),
        ({"duration": 0.01, "substeps": 0}, "substeps"),
        ({"duration": 0.01, "step_load": np.array([1.0, 2.0, 3.0])}, "step_load"),
        ({"duration": 0.01, "step_load": float("inf")}, "step_load"),
    ],
)
def test_bad_run_arguments(setup, kw, param):
    with pytest.raises(ConfigError) as exc:
        simulate(setup, **kw)
    assert exc.value.param == param


def test_bad_failures(setup):
    with pytest.raises(ConfigError) as exc:
        fault_law(setup, [9])
    assert exc.value.param == "fail_coil"
    law = fault_law(setup, [1])
    with pytest.raises(ConfigError) as exc:
        simulate(setup, 0.02, failure=law, fail_at=0.5)
    assert exc.value.param == "fail_at"
    with pytest.raises(InfeasibleError):
        fault_law(setup, [1, 2, 3, 4, 5, 6])


def test_non_si_and_overloaded_bearings_are_refused(tmp_path):
    with pytest.raises(ConfigError, match="SI bearing"):
        prepare("sym8")
    text = re.sub(r"static_load = \[.*\]", "static_load = [0.0, -2000.0]", builtin_text(SI8))
    with pytest.raises((InfeasibleError, ConfigError)):
        prepare(written(tmp_path, text, "heavy.toml"))
