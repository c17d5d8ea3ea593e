"""Nonlinear time simulation of a bearing in closed loop: the exact quadratic force at the
actual gaps, amplifier bandwidth, current and voltage limits, sensor lag, delay and noise, a
digital controller, step loads and coil failures with a switch to the fault-tolerant law.

Model (SI, every axis at once):

* **force** ``f_j = i' M_j(x) i`` with ``M_j(x)`` of the magnetic circuit re-solved at the
  displaced rotor (Meeker 1996 eq. 3.14), in closed form: every pole gap is a permeance
  ``P_j = mu0 a_j / g_j(x)`` between the stator and the rotor (``g = g_o + G x``, eq. 3.16),
  the rotor's magnetic potential is ``psi = sum P_j N_j i_j / sum P_j`` (flux conservation,
  the last row of eq. 3.4), the pole fluxes ``phi_j = P_j (N_j i_j - psi)`` and the force
  ``f_q = -sum_j phi_j^2 G[j, q] / (2 mu0 a_j)`` (eqs. 3.12-3.14). This equals
  ``i' M_j(x) i`` of :meth:`~magsus.actuators.circuit.ReluctanceActuator.M` to round-off and
  costs O(n) per evaluation. ``force_model = "linearized"`` uses instead
  ``f = f(0, i_b) + K_x x + 2 i_b' M_j (i - i_b)`` (the linearization about the intact
  operating point), for comparisons;
* **mass** ``m x'' = f + f_static + f_step`` (velocity Verlet, ``substeps`` per control
  period);
* **amplifier** per coil: the first-order current loop ``di/dt = w_a (i_cmd - i)`` (exact over
  a substep), the command clipped to ``+-current_limit`` and the rate to
  ``(v_o - R_j i_j) / l_j`` below and ``(-v_o - R_j i_j) / l_j`` above: the coil circuit with
  the decoupling ring of Meeker App. B.2 (eqs. B.13, B.14; ``l_j = mu0 a_j N_j^2 / g_j``,
  ``R_j`` the file's coil resistance, zero without one);
* **sensor**: a transport delay (interpolated on the substep grid), the first-order lag
  (exact over a substep), white noise of ``noise_rms`` per sample (seeded generator);
* **controller**: the digital controller at ``sample_rate_hz``
  (:meth:`~magsus.dynamics.loop.Controller.discretize`: Tustin, backward difference for an
  ideal derivative) holding ``u`` over the period; ``i_cmd = i_b + W u``;
* **coil failure** at ``t_f``: the failed coils carry no current from then on (open
  circuit); the intact law keeps running on the others until ``t_f + detection_delay``,
  when the law switches to the fault-tolerant one of that failure map (:mod:`.fault_recovery`:
  bias and control columns of the load-capacity-optimal W, fed the force ``K_i u`` the intact
  law aimed at, so that the controller carries on unchanged).

Times (load step, failure, switch) are rounded to the control grid. The run starts at the
static equilibrium (the exact force balanced with the static load, controller states at their
steady state) and stops early when the rotor reaches the backup clearance (``touchdown``).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magsus.dynamics.controllers import DiscreteController
from magsus.dynamics.loop import TWO_PI, Loop
from magsus.errors import ConfigError, InfeasibleError
from magsus.results import Result
from magsus.systems.radial_bearing.closed_loop import (
    LoopSettings,
    build_loop,
    coil_inductance,
    loop_parts,
)
from magsus.systems.radial_bearing.model import RadialBearing
from magsus.systems.radial_bearing.operating_point import OperatingPoint

FORCE_MODELS = ("exact", "linearized")
"""The force models of :func:`simulate` (module docstring)."""

MAX_STEPS = 10_000_000
"""Largest number of control periods of one run."""

SETTLE_FRACTION = 0.2
"""The final fraction of a run over which recovery is judged."""

RECOVERY_BAND = 0.1
"""Recovered: over the last :data:`SETTLE_FRACTION` of the run the rotor stays within this
fraction of the backup clearance of where it was before the failure."""


def gap_flux_force(circuit: Any, x: np.ndarray, i: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(force (k,) N, pole-face flux density (n,) T) of the magnetic circuit at rotor position
    ``x`` (m) with coil currents ``i`` (A), in closed form (module docstring)."""
    a = np.asarray(circuit.area, float)
    G = np.asarray(circuit.gap_gradient, float)
    g = np.asarray(circuit.gap, float) + G @ np.asarray(x, float)
    if np.any(g <= 0):
        raise ConfigError("the displacement closes an air gap (g_j <= 0)", param="x")
    P = circuit.mu0 * a / g
    Ni = np.asarray(circuit.turns, float) * np.asarray(i, float)
    phi = P * (Ni - (P @ Ni) / P.sum())
    return -(phi * phi / (2.0 * circuit.mu0 * a)) @ G, phi / a


@dataclass(frozen=True, eq=False)
class CurrentLaw:
    """``i = bias + W u`` (A, A per unit of u)."""

    bias: np.ndarray
    W: np.ndarray


@dataclass(frozen=True, eq=False)
class SimulationSetup:
    """Everything a run needs, prepared once (:func:`prepare`): the bearing, its operating
    point and closed-loop settings, the linear loop, the digital controller and the static
    equilibrium."""

    bearing: RadialBearing
    op: OperatingPoint
    settings: LoopSettings
    loop: Loop
    digital: DiscreteController
    law: CurrentLaw
    x0: np.ndarray
    u0: np.ndarray
    z0: np.ndarray
    resistance: np.ndarray

    @property
    def clearance(self) -> float:
        """Backup clearance, m."""
        return self.settings.backup_clearance_m

    @property
    def control_rate_hz(self) -> float:
        return float(self.settings.controller["sample_rate_hz"])


def _has_integrator(A: np.ndarray) -> bool:
    return bool(A.size and np.min(np.abs(np.linalg.eigvals(A) - 1.0)) < 1e-9)


def _newton(F, y: np.ndarray, step: float, tol: float) -> np.ndarray:
    """``F(y) = 0`` by Newton's method with a forward-difference Jacobian (least squares)."""
    for _ in range(20):
        r = F(y)
        if np.max(np.abs(r)) <= tol:
            break
        J = np.column_stack([(F(y + step * e) - r) / step for e in np.eye(y.size)])
        y = y - np.linalg.lstsq(J, r, rcond=None)[0]
    return y


def _equilibrium(bearing, op, digital, law, f_static):
    """(x0, u0, z0): the static equilibrium under ``f_static`` with the exact force (with an
    integrator: x = 0 and u balancing the load; without: u = -C(1) x of the digital
    controller's DC gain)."""
    Ad, Bd, Cd, Dd = digital.A, digital.B, digital.C, digital.D
    nz = Ad.shape[0]
    Kx, Ki = op.position_stiffness_N_per_m, op.current_gain_N_per_A
    k, m = Ki.shape
    tol = 1e-12 * max(1.0, float(np.max(np.abs(f_static))))

    def force(x, u):
        return gap_flux_force(bearing.circuit, x, law.bias + law.W @ u)[0] + f_static

    if _has_integrator(Ad):
        from scipy.linalg import null_space

        x = np.zeros(k)
        u0 = -np.linalg.pinv(Ki) @ force(x, np.zeros(m))
        u = _newton(lambda u: force(x, u), u0, 1e-6, tol)
        N = null_space(Ad - np.eye(nz), rcond=1e-9)  # the integrator states (e = 0)
        return x, u, N @ np.linalg.lstsq(Cd @ N, u, rcond=None)[0]
    Cdc = Dd + (Cd @ np.linalg.solve(np.eye(nz) - Ad, Bd) if nz else 0.0)
    x0 = np.linalg.solve(Kx - Ki @ Cdc, -f_static) if np.any(f_static) else np.zeros(k)
    x = _newton(lambda x: force(x, -Cdc @ x), x0, 1e-9, tol)
    z = np.linalg.solve(np.eye(nz) - Ad, Bd @ -x) if nz else np.zeros(0)
    return x, -Cdc @ x, z


def prepare(
    bearing: RadialBearing | str,
    *,
    operating: dict[str, Any] | None = None,
    **overrides: Any,
) -> SimulationSetup:
    """The :class:`SimulationSetup` of an SI bearing with its closed-loop tables (keywords
    of :func:`~magsus.systems.radial_bearing.closed_loop.loop_settings` override them)."""
    bearing, settings, op, plant = loop_parts(bearing, operating, overrides)
    loop = build_loop(plant, settings)
    digital = loop.controller.discretize(1.0 / settings.controller["sample_rate_hz"])
    law = CurrentLaw(np.asarray(op.bias_currents_A, float), np.asarray(op.W, float))
    f_static = np.asarray(settings.static_load_N, float)
    x0, u0, z0 = _equilibrium(bearing, op, digital, law, f_static)
    if np.linalg.norm(x0) >= settings.backup_clearance_m:
        raise InfeasibleError(
            f"the static load {list(settings.static_load_N)} N already pushes the rotor to "
            f"{np.linalg.norm(x0):.3g} m, beyond the backup clearance"
        )
    i0 = law.bias + law.W @ u0
    Imax = settings.amplifier["current_limit"]
    if Imax is not None and np.max(np.abs(i0)) > Imax:
        raise InfeasibleError(
            f"the static load {list(settings.static_load_N)} N needs coil currents up to "
            f"{np.max(np.abs(i0)):.3g} A, above the current limit {Imax:g} A"
        )
    b0 = float(np.max(np.abs(gap_flux_force(bearing.circuit, x0, i0)[1])))
    if op.b_sat_T is not None and b0 > op.b_sat_T:
        raise InfeasibleError(
            f"the static load {list(settings.static_load_N)} N drives a pole face to "
            f"{b0:.3g} T, above b_sat = {op.b_sat_T:g} T: the bearing cannot carry it"
        )
    cfg = bearing.config.operating_point if bearing.config is not None else None
    R = cfg.coil_resistance if cfg is not None and cfg.coil_resistance is not None else 0.0
    R = np.broadcast_to(np.asarray(R, float), (bearing.n,)).copy()
    return SimulationSetup(bearing, op, settings, loop, digital, law, x0, u0, z0, R)


@dataclass(frozen=True, eq=False)
class BearingSimulation(Result):
    """One nonlinear run (:func:`simulate`). The time series (``t`` s, ``x`` m, ``i`` A,
    ``u`` N or A, at the control instants) are not in the JSON.

    Attributes
    ----------
    max_excursion_m : float
        Largest |x| (m) over the run (every substep).
    max_excursion_at_s : float
    max_current_A : float
        Largest |i_j| at the control instants, A.
    max_flux_T : float
        Largest pole-face |b| at the control instants, T (beyond b_sat the linear-iron
        force of the model overstates the force).
    touchdown_at_s : float or None
        When the rotor reached the backup clearance.
    final_excursion_m : float
        Largest |x - x_before| over the last :data:`SETTLE_FRACTION` of the run, m.
    recovered : bool or None
        After a coil failure: no touchdown and ``final_excursion_m`` within
        :data:`RECOVERY_BAND` of the backup clearance (None without a failure).
    """

    STATUSES = {
        "levitated": "the rotor stayed inside the backup clearance",
        "recovered": "after the coil failure the rotor stayed levitated and came back",
        "not-recovered": "after the coil failure the rotor stayed levitated but did not settle",
        "touchdown": "the rotor reached the backup clearance",
    }
    OK = frozenset({"levitated", "recovered"})

    status: str
    message: str
    duration_s: float
    control_rate_hz: float
    substeps: int
    force_model: str
    step_load_N: np.ndarray
    step_at_s: float
    failed_coils: tuple[int, ...]
    fail_at_s: float | None
    switch_at_s: float | None
    backup_clearance_m: float
    max_excursion_m: float
    max_excursion_at_s: float
    max_current_A: float
    max_flux_T: float
    b_sat_T: float | None
    touchdown_at_s: float | None
    final_excursion_m: float
    recovered: bool | None
    seconds: float
    t: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    i: np.ndarray = field(repr=False)
    u: np.ndarray = field(repr=False)

    _json_exclude = ("t", "x", "i", "u")


def _default_substeps(setup: SimulationSetup, h: float) -> int:
    """Substeps per control period: a substep no longer than the amplifier's time constant
    (1 to 8; the current update is exact within a substep, the substeps only sample the
    force the mass integrates: 1 to 12 substeps change the built-in's step response by
    0.04 %)."""
    bw = setup.settings.amplifier["bandwidth_hz"]
    need = 1 if bw is None else int(np.ceil(h * TWO_PI * bw - 1e-9))
    return int(min(8, max(1, need)))


def simulate(
    setup: SimulationSetup,
    duration: float,
    *,
    step_load: float | np.ndarray = 0.0,
    step_direction_deg: float | None = None,
    step_at: float = 0.0,
    failure: Any = None,
    fail_at: float | None = None,
    force_model: str = "exact",
    substeps: int | None = None,
    seed: int = 0,
) -> BearingSimulation:
    """Run the bearing for ``duration`` seconds (module docstring).

    Parameters
    ----------
    setup : SimulationSetup
        From :func:`prepare`.
    duration : float
        s.
    step_load : float or array (k,)
        A step of the external force at ``step_at`` (s): N along ``step_direction_deg``
        (degrees from x; default: the operating point's weakest load-capacity direction,
        else x), or a force vector (N).
    failure : FaultLaw, optional
        The coil failure and its fault-tolerant law (:func:`.fault_recovery.fault_law`).
    fail_at : float, optional
        When the coils fail, s (the law switches ``detection_delay_s`` later).
    force_model : str
        "exact" or "linearized" (:data:`FORCE_MODELS`).
    substeps : int, optional
        Integration substeps per control period (default :func:`_default_substeps`).
    seed : int
        Of the sensor noise generator.
    """
    t_wall = time.perf_counter()
    h = 1.0 / setup.control_rate_hz
    T = float(duration)
    if not (np.isfinite(T) and T > 0):
        raise ConfigError(f"duration must be a positive time, s (got {duration})", param="duration")
    n_steps = int(round(T / h))
    if not 1 <= n_steps <= MAX_STEPS:
        raise ConfigError(
            f"duration {T:g} s at {setup.control_rate_hz:g} Hz is {n_steps} control periods "
            f"(1 to {MAX_STEPS:g})",
            param="duration",
        )
    if force_model not in FORCE_MODELS:
        raise ConfigError(f"force_model must be one of {FORCE_MODELS}", param="force_model")
    nsub = _default_substeps(setup, h) if substeps is None else int(substeps)
    if not 1 <= nsub <= 100:
        raise ConfigError("substeps must be between 1 and 100", param="substeps")
    bearing, op, st = setup.bearing, setup.op, setup.settings
    k, n = bearing.k, bearing.n
    F_step = _step_vector(step_load, step_direction_deg, op, k)
    law0 = setup.law
    fail_step = switch_step = None
    alive = np.ones(n)
    law1 = law0
    failed: tuple[int, ...] = ()
    if failure is not None:
        if fail_at is None or not 0 <= fail_at < T:
            raise ConfigError(
                f"fail_at must be a time within the run, 0 to {T:g} s (got {fail_at})",
                param="fail_at",
            )
        failed = tuple(failure.failed)
        alive[[c - 1 for c in failed]] = 0.0
        fail_step = int(round(fail_at / h))
        switch_step = fail_step + int(np.ceil(st.controller["detection_delay_s"] / h - 1e-9))
        law1 = CurrentLaw(failure.bias, failure.W @ op.current_gain_N_per_A)
    out = _integrate(
        setup,
        n_steps,
        nsub,
        F_step,
        int(round(step_at / h)),
        law0,
        law1,
        fail_step,
        switch_step,
        alive,
        force_model,
        seed,
    )
    t, X, I, U, xmax, xmax_t, bmax, touch = out
    clear = setup.clearance
    tail = X[int((1.0 - SETTLE_FRACTION) * len(X)) :]
    final = float(np.max(np.linalg.norm(tail - setup.x0, axis=1))) if tail.size else np.inf
    recovered = None
    if failure is not None:
        recovered = bool(touch is None and final <= RECOVERY_BAND * clear)
    if touch is not None:
        status = "touchdown"
        msg = f"the rotor reached the backup clearance {clear:g} m at {touch:.4g} s"
    elif failure is not None:
        status = "recovered" if recovered else "not-recovered"
        msg = (
            f"coil(s) {list(failed)} failed at {fail_step * h:.4g} s, law switched at "
            f"{switch_step * h:.4g} s: peak excursion {xmax:.3g} m, final "
            f"{final:.3g} m ({'recovered' if recovered else 'not recovered'})"
        )
    else:
        status = "levitated"
        msg = f"levitated: peak excursion {xmax:.3g} m of the clearance {clear:g} m"
    return BearingSimulation(
        status,
        msg,
        T,
        setup.control_rate_hz,
        nsub,
        force_model,
        F_step,
        float(round(step_at / h) * h),
        failed,
        None if fail_step is None else fail_step * h,
        None if switch_step is None else switch_step * h,
        clear,
        xmax,
        xmax_t,
        float(np.max(np.abs(I))),
        bmax,
        op.b_sat_T,
        touch,
        final,
        recovered,
        time.perf_counter() - t_wall,
        t,
        X,
        I,
        U,
    )


def _step_vector(step_load, direction_deg, op, k) -> np.ndarray:
    F = np.asarray(step_load, dtype=float)
    if F.ndim == 0:
        if not np.isfinite(F):
            raise ConfigError("step_load must be finite, N", param="step_load")
        if k != 2:
            out = np.zeros(k)
            out[0] = float(F)
            return out
        ang = direction_deg
        if ang is None:
            ang = (
                op.load_capacity_direction_deg
                if op.load_capacity_direction_deg is not None
                else 0.0
            )
        a = np.deg2rad(float(ang))
        return float(F) * np.array([np.cos(a), np.sin(a)])
    if F.shape != (k,) or not np.all(np.isfinite(F)):
        raise ConfigError(f"step_load must be a number or {k} forces, N", param="step_load")
    return F


def _integrate(
    setup, n_steps, nsub, F_step, step_k, law0, law1, fail_k, switch_k, alive, force_model, seed
):
    """The time loop (module docstring); returns (t, x, i, u, peak |x|, its time, peak |b|,
    touchdown time or None).

    Written for speed (about 30 small numpy operations per substep): leapfrog for the mass
    (the half-step velocity is kept; the positions are those of velocity Verlet), the 1/m
    folded into the force coefficients, the sensor delay applied at the control instants to
    the lagged signal (a delay and an LTI lag commute), the amplifier rate limit by
    in-place minimum/maximum.
    """
    bearing, op, st, dig = setup.bearing, setup.op, setup.settings, setup.digital
    circ = bearing.circuit
    h = 1.0 / setup.control_rate_hz
    dt = h / nsub
    k, n = bearing.k, bearing.n
    inv_m = 1.0 / float(st.plant["mass"])
    a = np.asarray(circ.area, float)
    G = np.ascontiguousarray(circ.gap_gradient, float)
    g0 = np.asarray(circ.gap, float)
    turns = np.asarray(circ.turns, float)
    cP = circ.mu0 * a
    Gf_m = -G / (2.0 * circ.mu0 * a)[:, None] * inv_m  # acceleration per phi^2
    ones = np.ones(n)
    inv_a = 1.0 / a
    linear = force_model == "linearized"
    if linear:
        ib = law0.bias
        f0_m = np.einsum("a,jab,b->j", ib, bearing.M, ib) * inv_m
        Kx_m = op.position_stiffness_N_per_m * inv_m
        Ji_m = 2.0 * np.einsum("a,jab->jb", ib, bearing.M) * inv_m
    amp, sen = st.amplifier, st.sensor
    ea = np.exp(-TWO_PI * amp["bandwidth_hz"] * dt) if amp["bandwidth_hz"] else 0.0
    es = np.exp(-TWO_PI * sen["bandwidth_hz"] * dt) if sen["bandwidth_hz"] else 0.0
    V, Imax = amp["voltage"], amp["current_limit"]
    inv_l = dt / coil_inductance(bearing)  # A per (V substep)
    Vl = None if V is None else V * inv_l
    Rl = setup.resistance * inv_l
    resistive = bool(np.any(Rl))
    delay = float(sen["delay_s"]) / dt  # in substeps
    d_int, d_frac = int(np.floor(delay)), delay - np.floor(delay)
    nhist = n_steps * nsub + 1
    rng = np.random.default_rng(seed)
    noise = rng.normal(0.0, sen["noise_rms"], (n_steps, k)) if sen["noise_rms"] > 0 else None
    Ad, Bd, Cd, Dd, Kdiff = dig.A, dig.B, dig.C, dig.D, dig.difference
    has_diff = bool(np.any(Kdiff))
    f_static_m = np.asarray(st.static_load_N, float) * inv_m
    clear2 = setup.clearance**2
    # state
    x = setup.x0.astype(float).copy()
    z = setup.z0.astype(float).copy()
    u = setup.u0.astype(float).copy()
    i = law0.bias + law0.W @ u
    if Imax is not None:
        i = np.clip(i, -Imax, Imax)
    s = x.copy()
    hist = np.empty((nhist if delay > 0 else 1, k))
    hist[0] = s
    e_prev = -x.copy()

    def accel(x, i):
        if linear:
            return f0_m + Kx_m @ x + Ji_m @ (i - ib), None
        P = cP / (g0 + G @ x)
        Ni = turns * i
        phi = P * (Ni - (P @ Ni) / (P @ ones))
        return (phi * phi) @ Gf_m, phi

    acc, phi = accel(x, i)
    ext_m = f_static_m
    v = 0.5 * dt * (acc + ext_m)  # leapfrog: the velocity half a substep ahead
    T_out = np.arange(n_steps + 1) * h
    X = np.empty((n_steps + 1, k))
    Iout = np.empty((n_steps + 1, n))
    Uout = np.empty((n_steps + 1, u.size))
    X[0], Iout[0], Uout[0] = x, i, u
    bmax = float(np.max(np.abs(phi * inv_a))) if phi is not None else 0.0
    xmax2, xmax_t, touch = float(x @ x), 0.0, None
    law = law0
    failed_now = False
    last = n_steps
    j = 0  # substep counter
    for step in range(n_steps):
        # ---- sample, control, command (held over the period)
        if step == step_k:
            ext_m = f_static_m + F_step * inv_m
        if fail_k is not None and step == fail_k:
            failed_now = True
            i = i * alive
        if switch_k is not None and step == switch_k:
            law = law1
        if delay > 0:
            back = j - delay
            if back <= 0:
                y = hist[0]
            else:
                jb = j - d_int
                y = (1.0 - d_frac) * hist[jb] + d_frac * hist[jb - 1] if d_frac else hist[jb]
        else:
            y = s
        e = -y if noise is None else -(y + noise[step])
        u = Cd @ z + Dd @ e
        if has_diff:
            u = u + Kdiff @ (e - e_prev)
            e_prev = e
        z = Ad @ z + Bd @ e
        i_cmd = law.bias + law.W @ u
        if Imax is not None:
            np.clip(i_cmd, -Imax, Imax, out=i_cmd)
        if failed_now:
            i_cmd *= alive
        for _ in range(nsub):
            x = x + dt * v
            i_new = (i - i_cmd) * ea + i_cmd
            if Vl is not None:
                d = i_new - i
                if resistive:
                    Ri = Rl * i
                    np.minimum(d, Vl - Ri, out=d)
                    np.maximum(d, -Vl - Ri, out=d)
                else:
                    np.minimum(d, Vl, out=d)
                    np.maximum(d, -Vl, out=d)
                i = i + d
            else:
                i = i_new
            if failed_now:
                i *= alive
            acc, phi = accel(x, i)
            v = v + dt * (acc + ext_m)
            s = (s - x) * es + x
            j += 1
            if delay > 0:
                hist[j] = s
            r2 = float(x @ x)
            if r2 > xmax2:
                xmax2, xmax_t = r2, (step + 1) * h
        X[step + 1], Iout[step + 1], Uout[step + 1] = x, i, u
        if phi is not None:
            bm = float(np.max(np.abs(phi * inv_a)))
            if bm > bmax:
                bmax = bm
        if xmax2 >= clear2 or not np.isfinite(xmax2):
            touch, last = (step + 1) * h, step + 1
            break
    sl = slice(0, last + 1)
    return (T_out[sl], X[sl], Iout[sl], Uout[sl], float(np.sqrt(xmax2)), xmax_t, bmax, touch)
