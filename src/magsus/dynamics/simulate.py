"""Transients of ``dx/dt = f(x, p)`` with a stiff integrator, limit-cycle amplitudes and
domains of convergence over grids of initial conditions.

Integration uses ``scipy.integrate.solve_ivp`` (Radau by default) with the Jacobian and a
vectorised right-hand side; terminal events stop a run when it has converged to the target
equilibrium or left the admissible region.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from magsus.parallel import map_tasks
from magsus.results import Result, Serializable


@dataclass(frozen=True)
class Transient(Result):
    """One simulated transient.

    Attributes
    ----------
    t : numpy.ndarray, shape (N,)
        Times, s.
    x : numpy.ndarray, shape (n, N)
        States.
    outcome : str
        ``"converged"``, ``"diverged"`` (left the region), ``"undecided"`` (ran to the end)
        or ``"integrator failed (...)"`` (solve_ivp stopped; its message in brackets).
    nfev : int
    status : str
        One of :attr:`STATUSES`: the ``outcome``, with "integrator-failed" for
        "integrator failed (...)"; ``ok`` is True for "converged".
    message : str
        The outcome in a sentence.
    """

    STATUSES = {
        "converged": "the state reached the target equilibrium",
        "diverged": "the state left the admissible region",
        "undecided": "the run reached its end time without either event",
        "integrator-failed": "solve_ivp stopped (not a statement about the physics)",
    }
    OK = frozenset({"converged"})

    t: np.ndarray
    x: np.ndarray
    outcome: str
    nfev: int

    @property
    def status(self) -> str:
        """The status from ``outcome`` (:attr:`STATUSES`)."""
        if self.outcome.startswith("integrator failed"):
            return "integrator-failed"
        return self.outcome

    @property
    def message(self) -> str:
        """What the run ended in, in a sentence."""
        end = f"{float(self.t[-1]):.6g}" if np.size(self.t) else "0"
        if self.status == "integrator-failed":
            return f"the integrator stopped at t = {end}: {self.outcome}"
        what = self.STATUSES.get(self.status, self.outcome)
        return f"{what} (t = {end}, {self.nfev} evaluations)"


def simulate(
    f: Callable,
    x0,
    t_end: float,
    p: float = 0.0,
    *,
    jac: Callable | None = None,
    method: str = "Radau",
    target=None,
    scale=None,
    converge_tol: float = 1e-3,
    inside: Callable[[np.ndarray], float] | None = None,
    rtol: float = 1e-6,
    atol=None,
    max_step: float = np.inf,
    t_eval=None,
    vectorized: bool = True,
) -> Transient:
    """Integrate ``dx/dt = f(x, p)`` from ``x0`` over ``[0, t_end]``.

    A thin wrapper of ``scipy.integrate.solve_ivp`` with two optional terminal events
    (convergence to ``target``, leaving the region ``inside``). Units are those of the
    caller's model; times are in s for the rotor models (:mod:`magsus.systems.rotor.dynamics`).

    Parameters
    ----------
    f : callable
        Autonomous vector field ``f(x, p) -> dx/dt``, shape (n,); with ``vectorized`` it must
        also accept ``x`` of shape (n, k) and return (n, k) (solve_ivp's convention).
    x0 : (n,) array_like
        Initial state.
    t_end : float
        End time (the run starts at t = 0).
    p : float
        Parameter passed unchanged to ``f`` and ``jac`` (the rotor speed in rev/min for the
        rotor models).
    jac : callable, optional
        ``jac(x, p) -> (n, n)`` Jacobian of ``f`` (used by the implicit methods).
    method : str
        ``solve_ivp`` method ("Radau" default, "BDF", "LSODA", ...).
    target : array, optional
        Equilibrium; the run stops as "converged" when ``max |x - target| / scale`` falls
        below ``converge_tol`` (checked as a terminal event, crossing downward). If ``x0`` is
        already within the tolerance nothing is integrated: ``t = [0]``, ``nfev = 0``.
    scale : (n,) array_like, optional
        Characteristic magnitude of each state component (default 1), units of x: scales the
        convergence test and the default ``atol``.
    converge_tol : float
        Convergence threshold on the scaled error, dimensionless (only with ``target``).
    inside : callable, optional
        ``inside(x)`` > 0 inside the admissible region; crossing zero stops the run as
        "diverged". Returns a float (an event function, not a bool). A start with
        ``inside(x0) <= 0`` is not detected (only a downward crossing is).
    rtol : float
        Relative tolerance of solve_ivp.
    atol : float or array, optional
        Absolute tolerance (default ``1e-8 * scale``).
    max_step : float
        Largest step, same time unit as ``t_end`` (default unbounded).
    t_eval : array_like, optional
        Times at which to store the solution (default: the integrator's own steps).
    vectorized : bool
        Whether ``f`` accepts a batch of states (see ``f``); passed to solve_ivp.

    Returns
    -------
    Transient
        ``t`` (N,), ``x`` (n, N), ``outcome`` ("converged", "diverged", "undecided" if
        ``t_end`` was reached without an event, "integrator failed (<message>)") and ``nfev``.
    """
    x0 = np.asarray(x0, dtype=float)
    sc = np.ones(x0.size) if scale is None else np.asarray(scale, dtype=float)
    events = []
    if target is not None:
        tgt = np.asarray(target, dtype=float)
        if np.max(np.abs(x0 - tgt) / sc) < converge_tol:
            return Transient(np.array([0.0]), x0[:, None], "converged", 0)

        def conv(t, x):
            return np.max(np.abs(x - tgt) / sc) - converge_tol

        conv.terminal = True
        conv.direction = -1
        events.append(conv)
    if inside is not None:
        if not inside(x0) > 0:  # the event only sees a downward crossing
            return Transient(np.array([0.0]), x0[:, None], "diverged", 0)

        def out(t, x):
            return inside(x)

        out.terminal = True
        out.direction = -1
        events.append(out)
    sol = solve_ivp(
        lambda t, x: f(x, p),
        (0.0, t_end),
        x0,
        method=method,
        jac=(lambda t, x: jac(x, p)) if jac is not None else None,
        vectorized=vectorized,
        rtol=rtol,
        atol=(1e-8 * sc) if atol is None else atol,
        max_step=max_step,
        events=events or None,
        t_eval=t_eval,
    )
    outcome = "undecided"
    if sol.status == 1:
        k = 0
        if target is not None and sol.t_events[0].size:
            outcome = "converged"
        else:
            k = 1 if target is not None else 0
            if sol.t_events[k].size:
                outcome = "diverged"
    elif sol.status < 0:  # the integrator stopped: not a statement about the physics
        outcome = f"integrator failed ({sol.message})"
    return Transient(sol.t, sol.y, outcome, int(sol.nfev))


def cycle_amplitude(t: np.ndarray, x: np.ndarray, component: int, t_from: float) -> float:
    """Half the peak-to-peak excursion of one state component after ``t_from`` (for a
    limit cycle reached after the transient has died out)."""
    sel = t >= t_from
    v = x[component, sel]
    return float(0.5 * (v.max() - v.min())) if v.size else float("nan")


@dataclass(frozen=True)
class BasinGrid(Serializable):
    """Domain of convergence over a 2-D grid of initial conditions.

    Attributes
    ----------
    u, v : numpy.ndarray
        Grid coordinates (the two varied state components), shape (nu,), (nv,).
    outcome : numpy.ndarray of str, shape (nv, nu)
    """

    u: np.ndarray
    v: np.ndarray
    outcome: np.ndarray

    _json_extra = ("converged_fraction",)

    @property
    def converged_fraction(self) -> float:
        return float(np.mean(self.outcome == "converged"))


def basin_grid(
    task: Callable[[tuple[float, float]], str],
    u: Sequence[float],
    v: Sequence[float],
    *,
    workers: int | None = None,
    executor=None,
    progress: Callable[[int, int], None] | None = None,
) -> BasinGrid:
    """Run ``task((u_i, v_j)) -> outcome`` over the grid through
    :func:`magsus.parallel.map_tasks` (``task`` must be picklable for a process pool)."""
    u = np.asarray(u, dtype=float)
    v = np.asarray(v, dtype=float)
    items = [(float(a), float(b)) for b in v for a in u]
    res = map_tasks(task, items, workers=workers, executor=executor, progress=progress)
    return BasinGrid(u, v, np.array(res, dtype=object).reshape(len(v), len(u)).astype(str))
