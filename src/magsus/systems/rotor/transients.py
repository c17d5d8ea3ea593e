"""Simulations of the full nonlinear rotor-bearing model started at or near an equilibrium
(Hebbale & Taylor, Figs 11-12 and the periodic excitation at 2500 rpm).

* :func:`transient` -- the closed-loop equations of motion (eqs 1, 2, 5-9, 21:
  :meth:`Bearing.rhs`, stiff, with the Jacobian of :meth:`Bearing.jacobian`) from the
  equilibrium displaced by ``(dx, dy)``, until the state converges back, a gap closes or the
  time runs out;
* :func:`basin_of_attraction` -- the domain of convergence of an equilibrium over a grid of
  initial offsets (Figs 11-12), one transient per grid point in parallel;
* :func:`forced_response` -- the orbit under a rotating unbalance
  ``m e Omega^2 (cos Omega t, -sin Omega t)`` (:func:`unbalance_force`) beside the linear
  prediction ``|[(j Omega I - A)^-1 b]_y| F`` (:class:`ForcedResponse`).

Equilibria, continuation in speed and Hopf points are in :mod:`magsus.systems.rotor.dynamics`.
Speeds are in rev/min (the paper's unit), times in s, states in SI.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from magsus.errors import InfeasibleError
from magsus.results import Result
from magsus.systems.rotor.models import Bearing


def transient(
    model: Bearing,
    x_eq: np.ndarray,
    rpm: float,
    offset,
    t_end: float = 0.5,
    converge_tol: float = 1e-3,
    stop_at_convergence: bool = True,
    t_eval=None,
    method: str = "BDF",
    rtol: float = 1e-5,
    gap_margin: float = 0.02,
):
    """Transient of the full nonlinear model from the equilibrium ``x_eq`` displaced by
    ``offset = (dx, dy)`` with currents and velocities at their equilibrium values (the
    paper's Fig. 11 experiment, domain of convergence at 2500 rpm), integrated by
    :func:`magsus.dynamics.simulate.simulate` with the Jacobian of :meth:`Bearing.jacobian`.

    Stops when the state is within ``converge_tol`` (scaled by the state scale) of ``x_eq``
    (unless ``stop_at_convergence`` is False; then the final state is judged) or a gap
    closes to ``gap_margin`` Delta ("diverged", default 2 %).

    Parameters
    ----------
    model : Bearing
    x_eq : (n_states,) array_like
        Equilibrium state at ``rpm`` (SI: m/s, m, A; order of :attr:`Bearing.state_names`),
        the starting point before the offset and the convergence target.
    rpm : float
        Rotor speed, rev/min (constant).
    offset : (2,) sequence of float
        Initial displacement ``(dx, dy)`` from ``x_eq``, m; ``dx`` is ignored for two magnets.
    t_end : float
        Longest simulated time, s.
    converge_tol : float
        Convergence threshold on ``max |x - x_eq| / state_scale``, dimensionless (scale
        0.1 m/s, 1e-4 m, 1 A: the default 1e-3 is 0.1 um, 1 mA, 0.1 mm/s).
    stop_at_convergence : bool
        Stop at the first entry into the tolerance (default) or integrate to ``t_end`` and
        judge only the final state (to record a whole trajectory).
    t_eval : array_like, optional
        Output times, s (passed to ``solve_ivp``; default the integrator's steps).
    method : str
        ``solve_ivp`` method (default "BDF").
    rtol : float
        Relative tolerance; the absolute tolerance is ``1e-8 * state_scale``.
    gap_margin : float
        Divergence threshold: smallest gap / nominal gap Delta, dimensionless.

    Returns
    -------
    magsus.dynamics.simulate.Transient
        ``t`` (N,) s, ``x`` (n_states, N) and ``outcome``: "converged", "diverged",
        "undecided" (neither by ``t_end``) or "integrator failed (...)".
    """
    from dataclasses import replace as _replace

    from magsus.dynamics import simulate as sim

    x0 = np.array(x_eq, dtype=float)
    dx, dy_ = offset
    x0[1] += dy_
    if model.layout == "four-magnet":
        x0[3] += dx
    tr = sim.simulate(
        lambda x, p: model.rhs(x, p),
        x0,
        t_end,
        rpm,
        jac=lambda x, p: model.jacobian(x, p),
        method=method,
        target=x_eq if stop_at_convergence else None,
        scale=model.state_scale,
        converge_tol=converge_tol,
        inside=lambda x: model.gap_margin(x, gap_margin),
        rtol=rtol,
        t_eval=t_eval,
    )
    if not stop_at_convergence and tr.outcome == "undecided":
        err = np.max(np.abs(tr.x[:, -1] - x_eq) / model.state_scale)
        if err < converge_tol:
            tr = _replace(tr, outcome="converged")
    return tr


@dataclass(frozen=True)
class _BasinTask:
    """Picklable task for :func:`basin_of_attraction` (one initial offset -> outcome)."""

    model: Bearing
    x_eq: np.ndarray
    rpm: float
    t_end: float

    def __call__(self, offset: tuple[float, float]) -> str:
        return transient(
            self.model,
            self.x_eq,
            self.rpm,
            offset,
            self.t_end,
            converge_tol=5e-2,
            method="LSODA",
            rtol=1e-4,
            gap_margin=0.1,
        ).outcome


def basin_of_attraction(
    model: Bearing,
    x_eq: np.ndarray,
    rpm: float,
    half_width: float,
    n: int = 21,
    t_end: float = 0.5,
    workers: int | None = None,
    executor=None,
    progress: Callable | None = None,
):
    """Domain of convergence of ``x_eq`` over an ``n x n`` grid of initial (x, y) offsets in
    ``[-half_width, half_width]^2`` (Figs 11-12), through
    :func:`magsus.parallel.map_tasks`. Runs that neither converge nor diverge within
    ``t_end`` are "undecided". Each run uses LSODA (stiff switching, with the Jacobian) at
    rtol 1e-4, counts as converged within 5e-2 of the state scale (5 um, 5 mA, 5 mm/s; well
    inside the linear region: the classification of a 10 x 10 test grid is identical to
    1e-2) and as
    diverged once a gap closes to 10 % of Delta (beyond every outlying equilibrium): enough
    to decide, and several times faster than the transients' settings. The eddy-current
    force coefficients at this one speed are tabulated over the gap
    (:meth:`Bearing.with_force_table`, relative error ~1e-8)."""
    from magsus.dynamics import simulate as sim

    u = np.linspace(-half_width, half_width, n)
    fast = model.with_force_table(rpm) if model.force_model == "field" else model
    return sim.basin_grid(
        _BasinTask(fast, np.asarray(x_eq, float), float(rpm), t_end),
        u,
        u,
        workers=workers,
        executor=executor,
        progress=progress,
    )


@dataclass(frozen=True)
class ForcedResponse(Result):
    """Steady orbit under a rotating unbalance.

    Attributes
    ----------
    rpm, unbalance : float
        Speed (rpm) and unbalance ``m e`` (kg m); force amplitude ``m e Omega^2`` (N).
    amplitude_y, amplitude_x : float
        Half peak-to-peak displacement over the last ``n_last`` revolutions, m.
    linear_amplitude_y : float
        Amplitude of y predicted by the linearisation ``|[(j Omega - A)^-1 b]_y| F``.
    outcome : str
        "steady" (ran to the end), "diverged" (a gap closed) or "integrator failed
        (...)".
    status : str
        One of ``STATUSES`` (from ``outcome``): "steady" (``ok``), "diverged" or
        "integrator-failed".
    message : str
        The outcome and the amplitudes, in one sentence.
    t, x : numpy.ndarray
        Times (s) and states of the run (not in ``to_dict``).
    """

    STATUSES = {
        "steady": "the run reached its end with all gaps open (not a test of periodicity)",
        "diverged": "a gap closed (below 2 % of the nominal gap) during the run",
        "integrator-failed": "the integrator stopped with an error",
    }
    OK = frozenset({"steady"})

    rpm: float
    unbalance: float
    force: float
    amplitude_y: float
    amplitude_x: float
    linear_amplitude_y: float
    outcome: str
    t: np.ndarray
    x: np.ndarray

    _json_exclude = ("t", "x")
    _json_extra = ("status", "message")

    @property
    def status(self) -> str:
        if self.outcome in ("steady", "diverged"):
            return self.outcome
        return "integrator-failed"

    @property
    def message(self) -> str:
        amp = (
            f"y amplitude {self.amplitude_y:.4g} m (linear prediction "
            f"{self.linear_amplitude_y:.4g} m), x amplitude {self.amplitude_x:.4g} m"
        )
        what = {"steady": "steady orbit", "diverged": "diverged (a gap closed)"}.get(
            self.outcome, self.outcome
        )
        return (
            f"{what} under an unbalance of {self.unbalance:.4g} kg m ({self.force:.4g} N) "
            f"at {self.rpm:.6g} rpm: {amp}"
        )


def unbalance_force(t, rpm: float, unbalance: float) -> tuple:
    """Rotating-unbalance force (Fx, Fy), N, of ``m e`` (kg m) on a rotor spinning clockwise
    at ``rpm``: ``m e Omega^2 (cos(Omega t), -sin(Omega t))``."""
    om = rpm * 2 * np.pi / 60
    f = unbalance * om**2
    return f * np.cos(om * t), -f * np.sin(om * t)


def forced_response(
    model: Bearing,
    x_eq: np.ndarray,
    rpm: float,
    unbalance: float,
    revolutions: int = 60,
    n_last: int = 10,
) -> ForcedResponse:
    """Orbit of the full nonlinear model under a rotating unbalance (issue 7 option; the
    paper's 25 N periodic excitation at 2500 rpm), started at the equilibrium, with the
    linear prediction beside it. BDF with the Jacobian of the autonomous part.

    The force is :func:`unbalance_force`, ``m e Omega^2 (cos Omega t, -sin Omega t)`` N, with
    ``Omega = 2 pi rpm / 60`` rad/s, added to the rotor accelerations (two magnets: only the
    y component). So ``unbalance`` is ``m e`` in kg m, not a force: the paper's 25 N at
    2500 rpm (Omega = 261.8 rad/s) is ``unbalance = 25 / Omega**2 = 3.65e-4`` kg m. The
    linear prediction is ``|[(j Omega I - A)^-1 b]_y| F`` with ``A`` the Jacobian at ``x_eq``.
    ``rtol`` 1e-6, ``atol`` ``1e-8 * state_scale``, at least 40 steps per revolution.

    Parameters
    ----------
    model : Bearing
    x_eq : (n_states,) array_like
        Equilibrium at ``rpm`` (SI: m/s, m, A), the initial state.
    rpm : float
        Rotor speed, rev/min, > 0 (also the excitation frequency).
    unbalance : float
        Unbalance ``m e``, kg m, >= 0.
    revolutions : int
        Simulated time in revolutions (``t_end = revolutions * 60 / rpm`` s).
    n_last : int
        Revolutions at the end of the run over which the amplitudes are measured.

    Returns
    -------
    ForcedResponse
        ``force = m e Omega^2`` N; ``amplitude_y``, ``amplitude_x`` (m, x is 0 for two
        magnets): half peak-to-peak over the last ``n_last`` revolutions of the run (of the
        shortened run if a gap closed, so read them with ``outcome``); ``linear_amplitude_y``
        m; ``outcome`` "steady" (ran to the end; not a test of periodicity), "diverged" (gap
        event: smallest gap below 2 % of Delta) or "integrator failed (...)"; ``t`` s and
        ``x`` (n_states, N).

    Raises
    ------
    InfeasibleError
        ``rpm <= 0`` or ``unbalance < 0``.
    """
    from scipy.integrate import solve_ivp

    if rpm <= 0 or unbalance < 0:
        raise InfeasibleError("forced response needs a positive speed and a non-negative unbalance")
    om = rpm * 2 * np.pi / 60
    t_end = revolutions * 2 * np.pi / om
    jx = 0 if model.layout == "two-magnet" else 2  # index of xdot in the state (four magnets)

    def rhs(t, x):
        dx = model.rhs(x, rpm)
        fx, fy = unbalance_force(t, rpm, unbalance)
        dx[0] = dx[0] + fy / model.mass
        if model.layout == "four-magnet":
            dx[jx] = dx[jx] + fx / model.mass
        return dx

    def gap_event(t, x):
        return model.gap_margin(x)

    gap_event.terminal = True
    sol = solve_ivp(
        rhs,
        (0.0, t_end),
        np.asarray(x_eq, float),
        method="BDF",
        jac=lambda t, x: model.jacobian(x, rpm),
        rtol=1e-6,
        atol=1e-8 * model.state_scale,
        max_step=2 * np.pi / om / 40,
        events=gap_event,
    )
    sel = sol.t >= sol.t[-1] - n_last * 2 * np.pi / om
    ay = float(0.5 * np.ptp(sol.y[1, sel]))
    ax = float(0.5 * np.ptp(sol.y[3, sel])) if model.layout == "four-magnet" else 0.0
    a = model.jacobian(x_eq, rpm)
    b = np.zeros(model.n_states, dtype=complex)
    b[0] = 1.0 / model.mass
    if model.layout == "four-magnet":
        b[jx] = -1j / model.mass  # phasors of (f cos, -f sin) are (-j f, f) up to phase
    resp = np.linalg.solve(1j * om * np.eye(model.n_states) - a, b)
    f = unbalance * om**2
    out = (
        "diverged"
        if sol.status == 1
        else f"integrator failed ({sol.message})"
        if sol.status < 0
        else "steady"
    )
    return ForcedResponse(
        float(rpm), float(unbalance), float(f), ay, ax, float(abs(resp[1]) * f), out, sol.t, sol.y
    )
