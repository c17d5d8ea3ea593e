"""Checks of a rotor analysis request and the physical reasons behind a refusal: the speed,
simulation, basin, worker and unbalance ranges (:func:`check_request`, :func:`check_unbalance`)
and why no gap balances the weight or why the design model is not controllable
(:func:`no_balance_reason`, :func:`uncontrollable_reason`; Hebbale & Taylor eqs 16, 22-27).
"""

from __future__ import annotations

import numpy as np

from magsus.errors import ConfigError
from magsus.systems.rotor.schema import RotorSystem

MAX_BASIN = 100
"""Largest basin grid: N x N = 10^4 transients. Measured ~12.7 s for N = 30 on two cores
(~12 ms per transient), so N = 100 takes an estimated ~2.5 min; the former cap 1000 meant
~3 h."""

MAX_RPM = 1e6
"""Largest speed, rpm (speed and the sweep's upper limit): at 1e6 rpm the surface of even a
1 cm rotor moves at 520 m/s (the 0.15 m rotor of the paper: 7.9 km/s), beyond the bursting
speed of steel; 1e300 rpm overflows Omega^2."""
_RPM_WHY = (
    "at 1e6 rpm the surface of even a 1 cm rotor moves at 520 m/s, beyond the bursting "
    "speed of steel"
)

MAX_SIMULATE = 10.0
"""Longest simulated time, s: the built-in closed loops settle within ~0.1 s (slowest design
pole -100 1/s) and the paper's transients last under 1.5 s; longer runs only repeat a steady state
or a limit cycle (and 1e300 s made the integrator fail, reported as "diverged")."""


def check_request(
    speed: float = 0.0,
    simulate: float | None = None,
    basin: int | None = None,
    workers: int | None = None,
    unbalance: float | None = None,
) -> None:
    """ConfigError for a request outside the physical and practical ranges, before any work:
    speed at most :data:`MAX_RPM`, simulated time at most :data:`MAX_SIMULATE`, basin grid
    at most :data:`MAX_BASIN`, workers at most the CPUs."""
    from magsus.parallel import default_workers

    if not np.isfinite(speed) or speed < 0:
        raise ConfigError(f"speed must be a non-negative number of rpm, got {speed}", param="speed")
    if speed > MAX_RPM:
        raise ConfigError(
            f"speed {speed:g} rpm is beyond any rotor: at most {MAX_RPM:g} rpm ({_RPM_WHY})",
            param="speed",
        )
    if simulate is not None and not (np.isfinite(simulate) and simulate > 0):
        raise ConfigError(
            f"simulate needs a positive, finite time in seconds, got {simulate}", param="simulate"
        )
    if simulate is not None and simulate > MAX_SIMULATE:
        raise ConfigError(
            f"simulate {simulate:g} s: at most {MAX_SIMULATE:g} s (the built-in "
            "designs settle within ~0.1 s and the paper's transients last under "
            "1.5 s; a longer run only repeats a steady state or a limit cycle)",
            param="simulate",
        )
    if basin is not None and not 2 <= basin <= MAX_BASIN:
        raise ConfigError(
            f"basin needs 2 <= N <= {MAX_BASIN} (N x N transients, ~12 ms each: "
            f"N = {MAX_BASIN} takes minutes, N = 1000 would take hours), got "
            f"{basin}",
            param="basin",
        )
    if workers is not None and workers < 1:
        raise ConfigError("workers needs a positive count", param="workers")
    if workers is not None and workers > default_workers():
        n = default_workers()
        raise ConfigError(
            f"workers {workers}: this machine has {n} CPU{'s' if n > 1 else ''}; give at most {n}",
            param="workers",
        )
    if unbalance is not None and not (np.isfinite(unbalance) and unbalance >= 0):
        raise ConfigError(
            f"unbalance needs a non-negative, finite m e in kg m, got {unbalance}",
            param="unbalance",
        )


def check_unbalance(system: RotorSystem, unbalance: float | None, source: str = "") -> None:
    """ConfigError when the unbalance m e (kg m) exceeds M D/2 of the rotor (its centre of
    mass would lie outside it)."""
    r = system.rotor
    if unbalance is not None and r.diameter is not None:
        top = r.mass * r.diameter / 2
        if unbalance > top:
            raise ConfigError(
                f"unbalance {unbalance:g} kg m is outside any physical range: the "
                f"unbalance m e of the {r.mass:g} kg rotor of diameter {r.diameter:g} m in "
                f"{source or system.name} is at most M D/2 = {top:.3g} kg m (its centre of "
                "mass lies inside the rotor)",
                param="unbalance",
            )


def _bias_currents(system: RotorSystem) -> tuple[float, float]:
    """Bias currents E0/R of the top and bottom magnets, A (eqs 17, 22)."""
    v, r = system.voltages, system.magnet.resistance
    return v[0] / r, v[1 if system.layout == "two-magnet" else 2] / r


def no_balance_reason(system: RotorSystem) -> str:
    """Why no nominal gap balances the weight: the weight M g against the net lift
    (top minus bottom magnet, App. B force of the bias currents E0/R) at the two ends of the
    gap range searched by :func:`magsus.systems.rotor.models.balance_gap` (eqs 22, 25)."""
    from dataclasses import replace

    from magsus.systems.rotor.models import Bearing
    from magsus.systems.rotor.schema import GAP_RANGE

    if system.layout == "single-magnet":
        return (
            "the single-magnet balance (eq 16) has no positive gap: check rotor.mass, "
            "gravity, voltages and the magnet values (SI units)"
        )
    w = system.rotor.mass * system.gravity
    i_top, i_bot = _bias_currents(system)
    lifts = []
    with np.errstate(all="ignore"):
        model = Bearing.from_system(system, gap=1e-3)
        for g in GAP_RANGE:
            fa, _ = replace(model, gap=g).magnet_forces(
                np.array([g, g]), np.array([i_top, i_bot]), 0.0
            )
            lifts.append(float(fa[0] - fa[1]))
    lo, hi = GAP_RANGE
    cur = f"bias currents E0/R = {i_top:.3g} A (top), {i_bot:.3g} A (bottom)"
    keys = (
        "check rotor.mass, gravity, voltages, magnet.turns, magnet.resistance and the "
        "lengths (SI units: kg, m, V, ohm)"
    )
    if not all(np.isfinite(lifts)):
        return f"the magnet forces are not finite (overflow) for these values; {keys}"
    if lifts[0] < w:
        return (
            f"the weight M g = {w:.4g} N exceeds the largest net lift the magnets can "
            f"give, {lifts[0]:.4g} N (top minus bottom magnet at a {lo * 1e6:g} um gap, "
            f"{cur}); {keys}"
        )
    if lifts[1] > w:
        return (
            f"the magnets lift {lifts[1]:.4g} N even at a {hi * 1e3:g} mm gap, more than "
            f"the weight M g = {w:.4g} N ({cur}): the rotor would need a gap beyond the "
            f"model's range; {keys}"
        )
    return f"the lift balance has no root between {lo * 1e6:g} um and {hi * 1e3:g} mm; {keys}"


def uncontrollable_reason(system: RotorSystem, direction, method: str) -> str:
    """Why the zero-speed design model (App. A linearisation, eq 23) is not controllable
    for this system and input direction."""
    if system.layout == "single-magnet":
        return (
            f"the linearisation of eq 13 loses rank for these values (voltages "
            f"{list(system.voltages)} V): check them"
        )
    v = direction if direction is not None else (system.control.input_direction_y or (3.0, 1.0))
    i_top, i_bot = _bias_currents(system)
    if method == "direction":
        # with dI = (v1, v2) w the combination z = v2 I_top - v1 I_bot gets no input; its
        # back-emf term is ~ (v2 I_top + v1 I_bot) ydot, so z is decoupled when that vanishes
        c = v[1] * i_top + v[0] * i_bot
        if abs(c) <= 1e-6 * np.hypot(*v) * np.hypot(i_top, i_bot):
            return (
                f"the input direction ({v[0]:g}, {v[1]:g}) is proportional to "
                f"(I_top, -I_bottom) = ({i_top:.4g}, {-i_bot:.4g}) A: the current "
                "combination the input cannot reach then has no back-emf coupling to the "
                "motion, so no gain moves its pole; choose another direction "
                "(direction= in Python, --direction on the command line, or "
                "control.input_direction_y in the file)"
            )
    e = system.voltages
    if system.layout == "four-magnet" and e[1] == 0 and e[3] == 0:
        return (
            "the right and left magnets have no bias (voltages[1] = voltages[3] = 0): "
            "the force ~ I^2 has no first-order change with the current about I = 0, so "
            "the x axis cannot be controlled (eq 27); give them a bias voltage"
        )
    return (
        f"the zero-speed linearisation (eq 23) loses rank for these values (voltages "
        f"{list(system.voltages)} V, gap {system.gap}, pole angle "
        f"{system.magnet.pole_angle_deg:g} deg, method {method}): check them"
    )
