"""The standard analysis of a rotor on attractive magnetic bearings (Hebbale & Taylor):
equilibria at a speed with our zero-speed pole placement or the published gains, and on
request a continuation in speed (folds, Hopf points), a transient, a basin of attraction and
an unbalance response (:func:`analyze`, what ``magsus rotor`` prints).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.results import Result, plain
from magsus.systems.rotor import design as ds
from magsus.systems.rotor import dynamics as dy
from magsus.systems.rotor.checks import (
    check_request,
    check_unbalance,
    no_balance_reason,
    uncontrollable_reason,
)
from magsus.systems.rotor.models import Bearing, SingleMagnet
from magsus.systems.rotor.schema import RotorSystem, load_rotor_system
from magsus.systems.rotor.transients import basin_of_attraction, forced_response, transient


def _num(v: float) -> str:
    """One real number for prose: integers from 100 up, 3 significant figures below, no
    round-off noise."""
    v = float(v)
    if abs(v) < 5e-3:
        return "0"
    return f"{v:.0f}" if abs(v) >= 100 else f"{v:.3g}"


def fmt_poles(poles) -> str:
    """Eigenvalues (1/s) as prose, conjugate pairs merged, sorted by real part:
    ``"-16442, -91.5 +- 21.7j, 216.8"``."""
    ev = np.asarray(poles, dtype=complex).ravel()
    ev = ev[np.lexsort((-ev.imag, ev.real))]
    out, used = [], np.zeros(ev.size, bool)
    for i, z in enumerate(ev):
        if used[i]:
            continue
        used[i] = True
        if abs(z.imag) < 1e-9 * max(1.0, abs(z)):
            out.append(_num(z.real))
            continue
        j = next(
            (
                j
                for j in range(ev.size)
                if not used[j] and abs(ev[j] - np.conj(z)) <= 1e-6 * max(1.0, abs(z))
            ),
            None,
        )
        if j is None:
            out.append(f"{_num(z.real)} {'+' if z.imag > 0 else '-'} {_num(abs(z.imag))}j")
        else:
            used[j] = True
            out.append(f"{_num(z.real)} +- {_num(abs(z.imag))}j")
    return ", ".join(out)


@dataclass(frozen=True)
class RotorAnalysis(Result):
    """Everything :func:`analyze` computed for one system (JSON via :meth:`to_dict`).

    Attributes
    ----------
    status : str
        One of ``STATUSES``: the stability of the central equilibrium (the first of
        ``equilibria``: the design point) at ``speed_rpm``, "stable" (``ok``), "unstable",
        "marginal", or "no-equilibrium".
    message : str
        That equilibrium's verdict and the number of equilibria, in one sentence.
    """

    STATUSES = {
        "stable": "the central equilibrium is asymptotically stable at this speed",
        "unstable": "the central equilibrium has an eigenvalue with positive real "
        "part at this speed",
        "marginal": "the central equilibrium has an eigenvalue on the imaginary "
        "axis and none to its right: the linearisation does not decide",
        "no-equilibrium": "no equilibrium inside the clearance at this speed",
    }
    OK = frozenset({"stable"})

    system: str
    gains_source: str
    gains: np.ndarray
    design_poles: np.ndarray
    closed_loop_poles: np.ndarray
    speed_rpm: float
    equilibria: tuple
    hopf: tuple = ()
    folds: tuple = ()
    audit: Any = None
    nominal_gap: float | None = None
    sweep: Any = None
    transient: Any = None
    basin: Any = None
    forced: Any = None
    notes: tuple[str, ...] = ()
    extra: dict = field(default_factory=dict)
    model: Any = field(default=None, repr=False, compare=False)

    _json_exclude = ("folds", "sweep", "transient", "extra", "model")

    def to_statespace(self, equilibrium: int = 0):
        """The closed loop linearized about an equilibrium (default the central one) as a
        ``control.StateSpace``: states as named by the model (m, m/s, A), inputs the magnet
        voltages on top of the feedback law (V), all states as outputs. Its poles are the
        eigenvalues of that equilibrium."""
        from magsus.interop.control import statespace

        a, b, states, inputs = linearization(self, equilibrium)
        return statespace(a, b, states=states, inputs=inputs, name=self.system)

    def summary(self) -> str:
        """A few lines for a person: gains, poles, equilibria and their stability."""
        lines = [
            f"{self.system}: gains {self.gains_source}, speed {self.speed_rpm:g} rpm"
            + (f", nominal gap {self.nominal_gap * 1e3:.4f} mm" if self.nominal_gap else ""),
            f"closed-loop poles (design model): {fmt_poles(self.closed_loop_poles)} 1/s",
        ]
        for k, e in enumerate(self.equilibria):
            lines.append(f"equilibrium {k + 1}: {e.message}")
        for h in self.hopf:
            lines.append(f"Hopf at {h.rpm:.1f} rpm ({h.kind})")
        lines += [f"fold at {f:.1f} rpm" for f in self.folds]
        lines += [f"note: {n}" for n in self.notes]
        return "\n".join(lines)

    _json_rename = {"forced": "forced_response"}
    _json_extra = ("status", "message")

    @property
    def status(self) -> str:
        return self.equilibria[0].status if self.equilibria else "no-equilibrium"

    @property
    def message(self) -> str:
        if not self.equilibria:
            return f"no equilibrium inside the clearance at {self.speed_rpm:g} rpm"
        n = len(self.equilibria)
        return (
            f"the central equilibrium at {self.speed_rpm:g} rpm is "
            f"{self.equilibria[0].message}; {n} equilibri{'um' if n == 1 else 'a'} inside "
            "the clearance"
        )

    def to_dict(self) -> dict:
        # not field-like: the optional parts are written only when computed, folds, sweep
        # and transient as their summaries, and the `extra` entries at the top level
        out = super().to_dict()
        for key in ("audit", "basin", "forced_response"):
            if out[key] is None:
                del out[key]
        out["folds"] = plain([{"speed_rpm": f} for f in self.folds])
        if self.sweep is not None:
            br = self.sweep
            out["sweep"] = plain(
                {
                    "speed_rpm": br.p,
                    "y": br.x[:, 1],
                    "stable": br.stable,
                    "stop_reason": br.stop_reason,
                }
            )
        if self.transient is not None:
            tr = self.transient
            out["transient"] = plain({"t": tr.t, "y": tr.x[1], "outcome": tr.outcome})
        out.update(plain(self.extra))
        return out


@dataclass(frozen=True)
class _SingleEq(dy.LinearStability):
    """An equilibrium of the single-magnet loop (no speed): state and eigenvalues."""

    state: np.ndarray
    eigenvalues: np.ndarray


SINGLE_STATE_SCALE = (1e-4, 0.1, 1.0)
"""Scales (m, m/s, A) of the single-magnet state for its difference Jacobian."""


def _single_jacobian(m: SingleMagnet, x: np.ndarray) -> np.ndarray:
    from magsus.dynamics.continuation import jacobian_fd

    return jacobian_fd(lambda s, p: m.rhs(s), x, 0.0, scale=list(SINGLE_STATE_SCALE))


def linearization(
    result: RotorAnalysis, equilibrium: int = 0
) -> tuple[np.ndarray, np.ndarray, list[str], list[str]]:
    """``(A, B, states, inputs)`` of the closed loop about equilibrium ``equilibrium`` of an
    analysis: A the difference Jacobian its eigenvalues come from, B = d(dX/dt)/dE the
    response to a change of the magnet voltages on top of the feedback law (V)."""
    m = result.model
    if m is None or not result.equilibria:
        raise ConfigError("the analysis has no equilibrium to linearize about", param="equilibrium")
    if not 0 <= equilibrium < len(result.equilibria):
        raise ConfigError(
            f"equilibrium must be between 0 and {len(result.equilibria) - 1}", param="equilibrium"
        )
    x = np.asarray(result.equilibria[equilibrium].state, dtype=float)
    h = 1e-6
    if isinstance(m, SingleMagnet):
        a = _single_jacobian(m, x)
        b = (
            (
                m.__class__(**{**m.__dict__, "e0": m.e0 + h}).rhs(x)
                - m.__class__(**{**m.__dict__, "e0": m.e0 - h}).rhs(x)
            )
            / (2 * h)
        )[:, None]
        return a, b, ["x (m)", "dx/dt (m/s)", "I (A)"], ["E (V)"]
    rpm = result.speed_rpm
    a = m.jacobian(x, rpm)
    e = m.voltages(x)
    cols = []
    for j in range(e.size):
        d = np.zeros(e.size)
        d[j] = h
        cols.append((m.rhs(x, rpm, e + d) - m.rhs(x, rpm, e - d)) / (2 * h))
    units = {"y": "m", "x": "m", "ydot": "m/s", "xdot": "m/s"}
    states = [f"{s} ({units.get(s, 'A')})" for s in m.state_names]
    return a, np.column_stack(cols), states, [f"E{j + 1} (V)" for j in range(e.size)]


def _single(system: RotorSystem, gains: str) -> RotorAnalysis:
    sm = SingleMagnet.from_system(system)
    a, b = sm.linear_model()
    poles = ds.poles_from_pairs(system.control.poles)
    if gains == "published":
        if not system.control.published_gains:
            raise ConfigError("this system has no published gains", source=system.name)
        k = np.asarray(system.control.published_gains, float)
    else:
        k = ds.place_single_input(a, b, poles)
    m = sm.with_gains(k[0])
    eqs = []
    for x in m.equilibria():
        ev = np.linalg.eigvals(_single_jacobian(m, x)).astype(complex)
        eqs.append(_SingleEq(x, ev[np.lexsort((ev.imag, ev.real))]))
    cond = m.stability_conditions()
    return RotorAnalysis(
        system.name,
        gains,
        k,
        poles,
        ds.closed_loop_poles(a, b, k),
        0.0,
        tuple(eqs),
        nominal_gap=sm.x0,
        extra={"stability_conditions_eq20": list(cond), "A": a, "B": b},
        model=m,
    )


def bearing_model(
    system: RotorSystem,
    gains: str = "placed",
    direction=None,
    method: str = "direction",
    harmonics: int | None = None,
) -> tuple[Bearing, Any, np.ndarray]:
    """The closed-loop bearing with our design (``"placed"``) or the printed gains
    (``"published"``, used as printed: E = E0 + K X in the state order of eq 9/24).
    Returns (model, design or audit, design poles)."""
    plant = Bearing.from_system(system, harmonics=harmonics)
    poles = ds.poles_from_pairs(system.control.poles)
    if gains == "published":
        if not system.control.published_gains:
            raise ConfigError("this system has no published gains", source=system.name)
        audit = dy.audit_published(plant, system)
        return plant.with_gains(dy.published_gains(system)), audit, poles
    dir_y = direction if direction is not None else (system.control.input_direction_y or (3.0, 1.0))
    des = dy.design_controller(
        plant, poles, method=method, direction_y=dir_y, direction_x=system.control.input_direction_x
    )
    return plant.with_gains(des.gains), des, poles


def analyze(
    system: str | RotorSystem,
    *,
    gains: str = "placed",
    speed: float = 0.0,
    sweep: tuple[float, float] | None = None,
    simulate: float | None = None,
    basin: int | None = None,
    basin_half_width: float | None = None,
    direction=None,
    method: str = "direction",
    workers: int | None = None,
    unbalance: float | None = None,
    progress: Callable[[str, float, float], None] | None = None,
) -> RotorAnalysis:
    """Run the rotor study for one system.

    Parameters
    ----------
    system : str or RotorSystem
        ``single-magnet``, ``two-magnet``, ``four-magnet`` or a TOML path.
    gains : "placed" or "published"
    speed : float
        Spin speed for equilibria, transient and basin, rpm.
    sweep : (float, float), optional
        Speed range (rpm) of the continuation of the central equilibrium.
    simulate : float, optional
        Length (s) of a transient from a 10 um offset in y (and x).
    basin : int, optional
        Grid size N of an N x N basin of initial (x, y) offsets.
    unbalance : float, optional
        Rotating unbalance m e (kg m): steady orbit at ``speed`` beside the linear
        prediction.
    direction : (float, float), optional
        Input direction (dE_top, dE_bottom) of the y-axis design.
    progress : callable, optional
        ``progress(stage, done, total)``.
    """
    sysm = system if isinstance(system, RotorSystem) else load_rotor_system(system)
    if gains not in ("placed", "published"):
        raise ConfigError(f"gains must be 'placed' or 'published', got {gains!r}", param="gains")
    check_request(speed, simulate, basin, workers, unbalance)
    check_unbalance(sysm, unbalance)
    if sweep is not None and not (
        len(sweep) == 2 and np.all(np.isfinite(sweep)) and 0 <= sweep[0] < sweep[1]
    ):
        raise ConfigError(
            f"sweep must be LO:HI with 0 <= LO < HI rpm (finite), got {sweep[0]}:{sweep[1]}"
            if len(sweep) == 2
            else f"sweep must be LO:HI in rpm, got {sweep}"
        )
    if direction is not None and not (
        len(direction) == 2
        and np.all(np.isfinite(direction))
        and np.any(np.asarray(direction, float) != 0)
    ):
        raise ConfigError(
            f"input direction must be two finite numbers, not both zero, got {direction}"
        )
    if sysm.layout == "single-magnet":
        if speed or sweep or simulate or basin or unbalance:
            raise ConfigError(
                "the single-magnet model has no speed, sweep, simulation or "
                "basin (no eddy currents); use two-magnet or four-magnet"
            )
        if direction is not None or method != "direction":
            raise ConfigError(
                "the single-magnet model has one input: direction and "
                "method apply to the two- and four-magnet designs only",
                param=("direction", "method"),
            )
        return _single(sysm, gains)
    try:
        model, des, poles = bearing_model(sysm, gains, direction, method)
    except InfeasibleError as exc:
        msg = str(exc)
        if "no nominal gap balances" in msg:
            msg = f"{msg}: {no_balance_reason(sysm)}"
        elif "not controllable" in msg:
            msg = f"{msg}: {uncontrollable_reason(sysm, direction, method)}"
        raise InfeasibleError(msg) from None
    notes = []
    if gains == "published":
        audit = des
        a, b = model.design_model()
        cl = ds.closed_loop_poles(a, b, model.gains)
        notes.append(
            f"published gains used as printed: the closed-loop poles of the design model "
            f"are {fmt_poles(cl)}, not the stated "
            f"{fmt_poles(poles)}; no reading (state order, sign) places "
            f"them (best distance {audit.readings[0].distance:.0f} 1/s; trace of A+BK "
            f"{audit.readings[0].trace:.0f} versus the design sum {audit.design_trace:.0f})."
        )
    else:
        audit = None
        cl = des.circuit_poles
    eqs = tuple(dy.equilibria(model, speed))
    hopf, folds, br = (), (), None
    if sweep is not None:
        lo, hi = sweep
        if not (0 <= lo < hi):
            raise ConfigError(f"sweep must be LO:HI with 0 <= LO < HI rpm, got {lo}:{hi}")
        start = dy.equilibria(model, lo)
        if not start:
            raise ConfigError(f"no equilibrium at {lo} rpm to start the sweep from")
        cb = (
            (lambda p: progress("sweep", min(max(p - lo, 0.0), hi - lo), hi - lo))
            if progress
            else None
        )
        br = dy.continue_in_speed(model, start[0].state, hi, rpm0=lo, rpm_min=lo - 1.0, progress=cb)
        hopf = tuple(dy.hopf_points(br))
        folds = tuple(b.p for b in br.bifurcations if b.kind == "fold")
    tr = None
    if simulate:
        if simulate <= 0:
            raise ConfigError("simulate needs a positive time in seconds", param="simulate")
        if not eqs:
            raise ConfigError(f"no equilibrium at {speed} rpm to simulate around")
        tr = transient(
            model, eqs[0].state, speed, (1e-5, 1e-5), simulate, stop_at_convergence=False
        )
    bas = None
    if basin:
        if basin < 2:
            raise ConfigError("basin needs N >= 2", param="basin")
        if not eqs:
            raise ConfigError(f"no equilibrium at {speed} rpm for a basin")
        hw = basin_half_width or 0.2 * model.clearance
        cb = (lambda k, n: progress("basin", k, n)) if progress else None
        bas = basin_of_attraction(
            model, eqs[0].state, speed, hw, basin, workers=workers, progress=cb
        )
    forced = None
    if unbalance is not None:
        if unbalance < 0 or speed <= 0:
            raise ConfigError(
                "unbalance needs a non-negative m e (kg m) and speed > 0",
                param=("unbalance", "speed"),
            )
        if not eqs:
            raise ConfigError(f"no equilibrium at {speed} rpm for a forced response")
        forced = forced_response(model, eqs[0].state, speed, unbalance)
    return RotorAnalysis(
        sysm.name,
        gains,
        model.gains,
        poles,
        cl,
        float(speed),
        eqs,
        hopf,
        folds,
        audit,
        model.gap,
        br,
        tr,
        bas,
        forced,
        tuple(notes),
        model=model,
    )
