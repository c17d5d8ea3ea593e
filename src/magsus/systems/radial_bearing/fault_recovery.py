"""Coil failures in closed loop and the largest step load: the fault-tolerant current law of a
failure map in SI, the recovery of every unique fault case, and the step-load search.

**Fault-tolerant law.** :func:`magsus.inverse.faults.optimize_W` gives the
load-capacity-optimal W of a failure map in the non-dimensional form of Meeker's App. A
(:func:`~magsus.systems.radial_bearing.units.in_unit_form`: currents in
``I = g_o b_sat / (mu0 N)``, forces in ``F = a b_sat^2 / mu0``), normalized as findw.c prints
it. With columns ``(w_0, w_x, w_y)`` the currents ``i = w_0 z + (w_x f_x + w_y f_y) / z``
produce the force ``(f_x, f_y)`` exactly at the centred rotor for every bias ratio ``z > 0``
(eq. 6.11). In SI::

    i_b = I z w_0 (A),   W_c = I / (F z) (w_x, w_y) (A/N),   f = u (N)

with ``z`` chosen so that the largest pole-face bias flux of the law equals the intact
operating point's (``max |V w_0| z b_sat = max |b_bias|``). The failed coils' rows of W are
zero.

**Recovery.** :func:`recovery_table` fails each unique failure map of the catalogue (up to
``max_failed`` coils, one representative per symmetry orbit: the 11 cases of App. A for the
symmetric 8-pole bearing, case 1 the intact bearing) at ``fail_at`` and simulates the switch
to its law after the detection delay (:mod:`.simulation`): peak excursion, peak current, peak
flux, recovered or not, and the linear closed loop of the post-fault law (its stiffness
``K_x = i_b' dM_j/dx i_b`` changes with the bias, the current gain stays ``K_i``).

**Largest step load.** :func:`max_step_load` bisects the step of external force (along a
direction) that the rotor survives for a window without reaching the backup clearance.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from magsus.dynamics.loop import RigidMass
from magsus.dynamics.margins import analyze_loop
from magsus.errors import ConfigError, InfeasibleError
from magsus.results import Serializable
from magsus.systems.radial_bearing.closed_loop import build_loop
from magsus.systems.radial_bearing.model import RadialBearing
from magsus.systems.radial_bearing.operating_point import current_gain, position_stiffness
from magsus.systems.radial_bearing.simulation import SimulationSetup, simulate

FAST_SEARCH = {
    "newton_starts": 40,
    "analytic_starts": 10,
    "polish": 10,
    "polish_analytic": 5,
    "seed": 0,
}
"""SearchOptions of the fault search for a closed loop (a good W, found in about a second per
map, rather than the report's exhaustive optimum)."""


@dataclass(frozen=True, eq=False)
class FaultLaw(Serializable):
    """The fault-tolerant current law of one failure map in SI (module docstring).

    Attributes
    ----------
    failed : tuple of int
        Failed coils, 1-based.
    active : str
        The failure map ("1" active).
    bias : ndarray (n,)
        Bias currents, A.
    W : ndarray (n, k)
        Control columns, A/N (``i = bias + W f``).
    f_max : float
        Load capacity in the units of App. A; ``load_capacity_N`` in N.
    bias_ratio : float
        The ``z`` of the module docstring.
    stiffness_N_per_m : ndarray (k, k)
        ``K_x`` of the law at the centred rotor.
    """

    failed: tuple[int, ...]
    active: str
    bias: np.ndarray
    W: np.ndarray
    f_max: float
    load_capacity_N: float
    bias_ratio: float
    stiffness_N_per_m: np.ndarray


def _unit_form(bearing: RadialBearing, b_sat: float | None):
    from magsus.systems.radial_bearing.faults import check_fault_bearing
    from magsus.systems.radial_bearing.units import in_unit_form

    nd, scales = in_unit_form(bearing, b_sat, "the fault-tolerant law")
    check_fault_bearing(nd)
    if scales is None:
        raise ConfigError("the fault-tolerant law of a closed loop needs an SI bearing")
    return nd, scales


def law_from_W(
    bearing: RadialBearing, Wn: np.ndarray, active: str, f_max: float, setup
) -> FaultLaw:
    """The SI :class:`FaultLaw` of a normalized App. A W (n, 3) of the map ``active``."""
    nd, sc = _unit_form(bearing, setup.op.b_sat_T)
    w0 = np.asarray(Wn, float)[:, 0]
    target = float(np.max(np.abs(setup.op.bias_flux_T))) / sc.flux_T
    z = target / float(np.max(np.abs(nd.V @ w0)))
    bias = sc.current_A * z * w0
    W = sc.current_A / (sc.force_N * z) * np.asarray(Wn, float)[:, 1:]
    failed = tuple(j + 1 for j, c in enumerate(active) if c == "0")
    return FaultLaw(
        failed,
        active,
        bias,
        W,
        float(f_max),
        float(f_max * sc.force_N),
        float(z),
        position_stiffness(bearing, bias),
    )


def fault_law(setup: SimulationSetup, failed, options: dict | None = None) -> FaultLaw:
    """The fault-tolerant law of the map with coils ``failed`` (1-based) of the setup's
    bearing (:func:`magsus.inverse.faults.optimize_W`, :data:`FAST_SEARCH` by default).

    Raises
    ------
    ConfigError
        A coil number out of range, or the bearing outside the fault search's range.
    InfeasibleError
        The map cannot be bias-linearized (e.g. too many coils failed).
    """
    from magsus.inverse.faults import SearchOptions, optimize_W

    bearing = setup.bearing
    coils = sorted({int(c) for c in np.atleast_1d(failed)})
    if not coils or not all(1 <= c <= bearing.n for c in coils):
        raise ConfigError(
            f"fail_coil must name coils 1 to {bearing.n} (got {list(np.atleast_1d(failed))})",
            param="fail_coil",
        )
    nd, _ = _unit_form(bearing, setup.op.b_sat_T)
    active = "".join("0" if j + 1 in coils else "1" for j in range(bearing.n))
    sol = optimize_W(nd, active, SearchOptions(**(options or FAST_SEARCH)), workers=1)
    return law_from_W(bearing, sol.W, active, sol.f_max, setup)


@lru_cache(maxsize=8)
def _catalogue(bearing: RadialBearing, b_sat: float, max_failed: int, options: tuple):
    from magsus.inverse.faults import SearchOptions, solve_catalogue

    nd, _ = _unit_form(bearing, b_sat)
    return solve_catalogue(nd, max_failed, SearchOptions(**dict(options)), workers=1)


def fault_laws(
    setup: SimulationSetup, max_failed: int = 3, options: dict | None = None
) -> list[FaultLaw]:
    """The laws of every unique failure map with up to ``max_failed`` failed coils (the
    catalogue's representatives, case 1 intact), in the order of App. A."""
    cat = _catalogue(
        setup.bearing,
        float(setup.op.b_sat_T),
        int(max_failed),
        tuple(sorted((options or FAST_SEARCH).items())),
    )
    return [law_from_W(setup.bearing, s.W, s.active, s.f_max, setup) for s in cat.unique]


@dataclass(frozen=True)
class RecoveryCase(Serializable):
    """One row of :func:`recovery_table`."""

    case: int
    active: str
    failed: tuple[int, ...]
    load_capacity_N: float
    linear_stable: bool
    sensitivity_peak: float
    iso14839_zone: str
    status: str
    recovered: bool | None
    max_excursion_m: float
    max_current_A: float
    max_flux_T: float
    final_excursion_m: float
    why: str


def post_fault_loop(setup: SimulationSetup, law: FaultLaw):
    """The linear closed loop after the switch: the law's ``K_x`` and current gain
    ``2 i_b' M_j W K_i`` (= ``K_i`` of the intact law) with the same controller."""
    Ki = current_gain(setup.bearing.M, law.bias, law.W @ setup.op.current_gain_N_per_A)
    plant = RigidMass(setup.settings.plant["mass"], law.stiffness_N_per_m, Ki)
    return build_loop(plant, setup.settings, setup.loop.controller)


def _why(sim, row_stable: bool, law: FaultLaw, static: float, b_sat) -> str:
    if sim.status == "recovered":
        notes = []
        if b_sat is not None and sim.max_flux_T > b_sat:
            notes.append(f"peak flux {sim.max_flux_T:.2f} T > b_sat (linear-iron force)")
        return "; ".join(notes)
    reasons = []
    if not row_stable:
        reasons.append("the post-fault linear loop is unstable")
    if static > law.load_capacity_N:
        reasons.append(
            f"the static load {static:.3g} N exceeds the fault law's load capacity "
            f"{law.load_capacity_N:.3g} N"
        )
    if sim.status == "touchdown":
        reasons.append(f"touchdown at {sim.touchdown_at_s:.4g} s")
    elif not reasons:
        reasons.append("still moving at the end of the run")
    return "; ".join(reasons)


def recovery_runs(
    setup: SimulationSetup,
    *,
    max_failed: int = 3,
    fail_at: float = 0.01,
    duration: float = 0.08,
    options: dict | None = None,
    seed: int = 0,
) -> list[tuple[RecoveryCase, Any]]:
    """Fail every unique failure map (module docstring) at ``fail_at`` (s) and simulate
    ``duration`` (s): per map its :class:`RecoveryCase` and the
    :class:`~magsus.systems.radial_bearing.simulation.BearingSimulation` (case 1, the intact
    bearing, is run without a failure)."""
    if not 0 < fail_at < duration:
        raise ConfigError(
            "fail_at must lie inside the run (0 < fail_at < duration)", param="fail_at"
        )
    out = []
    static = float(np.linalg.norm(setup.settings.static_load_N))
    for c, law in enumerate(fault_laws(setup, max_failed, options), 1):
        ana = analyze_loop(post_fault_loop(setup, law), 80)
        failure = law if law.failed else None
        sim = simulate(
            setup, duration, failure=failure, fail_at=fail_at if failure else None, seed=seed
        )
        row = RecoveryCase(
            c,
            law.active,
            law.failed,
            law.load_capacity_N,
            ana.stable,
            ana.sensitivity_peak,
            ana.iso14839_zone,
            sim.status,
            sim.recovered,
            sim.max_excursion_m,
            sim.max_current_A,
            sim.max_flux_T,
            sim.final_excursion_m,
            _why(sim, ana.stable, law, static, setup.op.b_sat_T) if failure else "",
        )
        out.append((row, sim))
    return out


def recovery_table(setup: SimulationSetup, **kw: Any) -> list[RecoveryCase]:
    """The rows of :func:`recovery_runs` (same keywords)."""
    return [row for row, _ in recovery_runs(setup, **kw)]


@dataclass(frozen=True)
class StepLoadLimit(Serializable):
    """The largest step load the rotor survives (:func:`max_step_load`)."""

    step_load_N: float
    direction_deg: float
    duration_s: float
    max_excursion_m: float
    backup_clearance_m: float
    failed_at_N: float
    runs: int


def max_step_load(
    setup: SimulationSetup,
    *,
    direction_deg: float | None = None,
    duration: float = 0.05,
    rtol: float = 0.01,
    force_model: str = "exact",
    seed: int = 0,
) -> StepLoadLimit:
    """The largest step of external force (N, along ``direction_deg``; default the operating
    point's weakest direction) applied at t = 0 to the loaded rotor that keeps it off the
    backup clearance for ``duration`` (s), by bisection to ``rtol``.

    Raises
    ------
    InfeasibleError
        No step up to 1e7 N makes the rotor touch down (no limit found).
    """
    op = setup.op
    ang = direction_deg
    if ang is None:
        ang = op.load_capacity_direction_deg if op.load_capacity_direction_deg is not None else 0.0
    Kx = op.position_stiffness_N_per_m
    kp = np.asarray(setup.loop.controller.gains.get("kp", Kx * 2), float)
    net = float(np.max(np.abs(np.linalg.eigvals(op.current_gain_N_per_A @ kp - Kx))))
    runs = 0

    def survives(F: float) -> tuple[bool, Any]:
        nonlocal runs
        runs += 1
        sim = simulate(
            setup, duration, step_load=F, step_direction_deg=ang, force_model=force_model, seed=seed
        )
        return sim.status != "touchdown", sim

    lo, lo_sim = 0.0, None
    hi = max(net * setup.clearance, 1.0)
    ok, sim = survives(hi)
    while ok:
        lo, lo_sim = hi, sim
        hi *= 2.0
        if hi > 1e7:
            raise InfeasibleError("no step load up to 1e7 N reaches the backup clearance")
        ok, sim = survives(hi)
    while hi - lo > rtol * hi:
        mid = 0.5 * (lo + hi)
        ok, sim = survives(mid)
        if ok:
            lo, lo_sim = mid, sim
        else:
            hi = mid
    if lo_sim is None:
        lo_sim = simulate(
            setup,
            duration,
            step_load=lo,
            step_direction_deg=ang,
            force_model=force_model,
            seed=seed,
        )
    return StepLoadLimit(
        float(lo),
        float(ang),
        float(duration),
        lo_sim.max_excursion_m,
        setup.clearance,
        float(hi),
        runs,
    )
