"""System-level workflows for the rotor bearings: zero-speed design, equilibria at a speed,
continuation in speed with folds and Hopf points (Hebbale & Taylor procedure (a)-(d),
eqs 23-28), and the check of the limit cycle born at a Hopf point.

Simulations of the full nonlinear model started off an equilibrium (transients, the domain of
convergence, the forced response to an unbalance) are in :mod:`magsus.systems.rotor.transients`;
its public names (and the picklable basin task) are re-exported here for the importers that
name this module.

Speeds are in rev/min throughout (the paper's unit); frequencies in rad/s.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from magsus.dynamics import continuation as cont
from magsus.dynamics import stability
from magsus.dynamics.control import controllability_rank
from magsus.errors import InfeasibleError
from magsus.results import Result, Serializable
from magsus.systems.rotor import design as ds
from magsus.systems.rotor.models import Bearing
from magsus.systems.rotor.schema import RotorSystem
from magsus.systems.rotor.transients import (
    ForcedResponse,
    _BasinTask,
    basin_of_attraction,
    forced_response,
    transient,
    unbalance_force,
)

__all__ = [
    "Y_STATES",
    "X_STATES",
    "Design",
    "design_controller",
    "published_gains",
    "audit_published",
    "LinearStability",
    "Equilibrium",
    "equilibria",
    "inside_clearance",
    "continue_in_speed",
    "HopfPoint",
    "hopf_points",
    "speed_sweep",
    "LimitCycleCheck",
    "check_limit_cycle",
    # re-exported from magsus.systems.rotor.transients
    "transient",
    "_BasinTask",
    "basin_of_attraction",
    "ForcedResponse",
    "unbalance_force",
    "forced_response",
]

Y_STATES = [0, 1, 4, 6]  # (ydot, y, I1, I3) inside the four-magnet state (eq 9)
X_STATES = [2, 3, 5, 7]  # (xdot, x, I2, I4)


@dataclass(frozen=True)
class Design(Serializable):
    """A zero-speed controller design.

    Attributes
    ----------
    gains : numpy.ndarray
        K, (n_magnets, n_states), E = E0 + K (X - X_ref).
    method : str
    directions : dict
        Input directions used per axis.
    design_poles : numpy.ndarray
        Requested poles (per axis for four magnets).
    circuit_poles : numpy.ndarray
        Closed-loop poles of the App.-A design model (equal to the design poles).
    field_poles : numpy.ndarray
        Closed-loop poles of the App.-B (eddy) model at zero speed (the paper: "very near").
    controllable : bool
    """

    gains: np.ndarray
    method: str
    directions: dict
    design_poles: np.ndarray
    circuit_poles: np.ndarray
    field_poles: np.ndarray
    controllable: bool


def design_controller(
    model: Bearing,
    poles,
    *,
    method: str = "direction",
    direction_y=(3.0, 1.0),
    direction_x=None,
    lqr_weights: tuple | None = None,
    design_force: str = "circuit",
) -> Design:
    """Zero-speed state feedback from the App.-A linearisation (Hebbale & Taylor eq 23).

    The design model is ``dZ/dt = A Z + B dE`` of eq 23 (:meth:`Bearing.design_model`:
    central-difference Jacobian about the centred zero-speed state, ``B`` the inverse coil
    inductances); the gains are for the paper's law ``E = E0 + K (X - X_ref)`` (eqs 6-7), so
    the closed loop is ``A + B K`` (see :mod:`magsus.systems.rotor.design` for the sign convention).

    ``method`` is ``"direction"`` (rank-one gains ``v k`` along a chosen input direction per
    axis, the paper's method; Table 2's rows are in ratio 3:1, our default), ``"place"``
    (python-control's multi-input ``place``) or ``"lqr"``. For four magnets each axis is
    designed separately (the system decouples at zero speed) and ``poles`` are per axis;
    with ``direction_x=None`` the x axis gets
    :func:`~magsus.systems.rotor.design.place_opposed_pair`.
    ``design_force="field"`` designs on the App.-B linearisation instead (a sensitivity
    check; the paper uses App. A).

    Parameters
    ----------
    model : Bearing
        Two- or four-magnet bearing; its own ``gains`` do not enter (open-loop design model).
    poles : array_like of complex, shape (4,)
        Closed-loop poles of one axis, 1/s (the paper: -1000, -1000, -100 +- 100j). For four
        magnets the same poles are placed on the y axis ``(ydot, y, I1, I3)`` and on the x axis
        ``(xdot, x, I2, I4)``. Not used by ``method="lqr"`` (only stored in the result).
    method : {"direction", "place", "lqr"}
        Design method (above).
    direction_y : array_like, shape (2,), or None
        Input direction ``v = (dE1, dE3)`` of the y-axis magnets, dimensionless ratio (only
        for ``method="direction"``); None uses the opposed-pair modal design on y too.
    direction_x : array_like, shape (2,), or None
        Input direction ``(dE2, dE4)`` of the x axis (four magnets, ``method="direction"``);
        None (default) uses :func:`~magsus.systems.rotor.design.place_opposed_pair`.
    lqr_weights : (Q, R), optional
        For ``method="lqr"``: ``Q`` (4, 4) and ``R`` (2, 2) applied as given to the unscaled
        axis states (m/s, m, A, A) and voltages (V); the same pair is used on both axes.
        Default ``Q = diag(1 / state_scale**2)`` (scale 0.1 m/s, 1e-4 m, 1 A, 1 A) and
        ``R = 1e-2 I``. (Only the default uses :attr:`Bearing.state_scale`.)
    design_force : {"circuit", "field"}
        Force model of the linearisation: App. A (default, the paper) or App. B.

    Returns
    -------
    Design
        ``gains`` K, shape (n_magnets, n_states), in the state order of eq 9 (four magnets:
        ydot, y, xdot, x, I1, I2, I3, I4) or (ydot, y, I1, I3) (two magnets); units V s/m
        (velocity columns), V/m (displacement columns), V/A (current columns). Couplings
        between the axes are zero. ``circuit_poles`` (1/s) are the eigenvalues of
        ``A + B K`` for the whole state (check them: the opposed-pair design assumes the
        common mode decoupled, and LQR does not use ``poles``); ``field_poles`` (1/s) those
        of the full App.-B model at zero speed (central differences); ``controllable`` is the
        rank test of ``(A, B)`` (:func:`magsus.dynamics.control.controllability_rank`).

    Raises
    ------
    InfeasibleError
        Unknown ``method``; an uncontrollable axis (from :func:`magsus.dynamics.control.place`); no
        real pole for the opposed-pair design.
    """
    a, b = model.design_model(design_force)
    poles = np.asarray(poles, dtype=complex)
    rk = controllability_rank(a, b)
    if model.layout == "two-magnet":
        blocks = [(list(range(4)), [0, 1], direction_y, "y")]
    else:
        blocks = [(Y_STATES, [0, 2], direction_y, "y"), (X_STATES, [1, 3], direction_x, "x")]
    k = np.zeros((model.n_magnets, model.n_states))
    dirs = {}
    for st, mags, vdir, name in blocks:
        ab = a[np.ix_(st, st)]
        bb = b[np.ix_(st, mags)]
        if method == "direction" and vdir is None:
            kb = ds.place_opposed_pair(ab, bb, poles)
            dirs[name] = "mirror-symmetric modal"
        elif method == "direction":
            kb = ds.place_direction(ab, bb, poles, vdir)
            dirs[name] = list(map(float, vdir))
        elif method == "place":
            kb = ds.place_multi(ab, bb, poles)
        elif method == "lqr":
            sc = model.state_scale[st]
            q, r = lqr_weights or (np.diag(1 / sc**2), np.eye(2) * 1e-2)
            kb, _ = ds.lqr_gain(ab, bb, q, r)
        else:
            raise InfeasibleError(f"unknown design method {method!r}")
        k[np.ix_(mags, st)] = kb
    cl = ds.closed_loop_poles(a, b, k)
    fm = model.with_gains(k)
    fp = np.linalg.eigvals(fm.jacobian(fm.x_ref, 0.0))
    fp = fp[np.lexsort((fp.imag, fp.real))]
    return Design(k, method, dirs, poles, cl, fp, rk.is_full)


def published_gains(system: RotorSystem) -> np.ndarray:
    """The printed gain matrix of Table 2 or 3 as an array (state order of eq 9 / eq 24)."""
    return np.asarray(system.control.published_gains, dtype=float)


def audit_published(model: Bearing, system: RotorSystem) -> ds.GainAudit:
    """Closed-loop poles the published gains give in the App.-A design model, under the
    printed state order and with y and ydot exchanged, for both feedback signs."""
    a, b = model.design_model()
    kp = published_gains(system)
    if model.layout == "two-magnet":
        swap = [1, 0, 2, 3]
        poles = ds.poles_from_pairs(system.control.poles)
    else:
        swap = [1, 0, 3, 2, 4, 5, 6, 7]
        p1 = ds.poles_from_pairs(system.control.poles)
        poles = np.concatenate([p1, p1])
    return ds.audit_gains(a, b, kp, poles, swaps=[("y and ydot exchanged", swap)])


class LinearStability(Result):
    """``ok`` / ``status`` / ``message`` of an equilibrium from the eigenvalues of its
    linearisation (a mixin for dataclasses with an ``eigenvalues`` field, 1/s), with the
    margin of :func:`magsus.dynamics.stability.classify`: an eigenvalue with
    ``|Re lambda| <= 1e-6 |lambda|`` (plus a round-off floor) is on the imaginary axis.

    Attributes
    ----------
    stable : bool
        Every eigenvalue has a negative real part beyond the margin.
    n_unstable : int
        Eigenvalues with a positive real part beyond the margin.
    status : str
        One of ``STATUSES``: "stable" (``ok``), "unstable" or "marginal" (at a Hopf speed,
        say: the linearisation does not decide).
    message : str
        The largest real part (and the unstable or marginal count), in one sentence.
    """

    STATUSES = stability.STATUSES
    OK = frozenset({"stable"})

    _json_extra = ("stable", "n_unstable", "status", "message")

    @property
    def verdict(self) -> stability.Verdict:
        return stability.classify(self.eigenvalues)

    @property
    def stable(self) -> bool:
        return self.verdict.status == "stable"

    @property
    def n_unstable(self) -> int:
        return self.verdict.n_unstable

    @property
    def status(self) -> str:
        return self.verdict.status

    @property
    def message(self) -> str:
        return stability.describe(self.verdict)


@dataclass(frozen=True)
class Equilibrium(LinearStability):
    """One equilibrium: state, eigenvalues of the linearisation and stability
    (:class:`LinearStability`: ``stable``, ``n_unstable``, ``ok``/``status``/``message``)."""

    state: np.ndarray
    eigenvalues: np.ndarray
    rpm: float


def _equilibria_positions_1d(model: Bearing, rpm: float, n_grid: int = 8001) -> list[float]:
    lim = 0.995 * model.clearance
    ys = np.linspace(-lim, lim, n_grid)
    r = np.stack([np.zeros_like(ys), ys])
    fy = model.static_residual(r, rpm)[1]
    out = []
    res = lambda y: float(model.static_residual(np.array([0.0, y]), rpm)[1])  # noqa: E731 (a one-line residual)
    for j in np.nonzero(np.sign(fy[:-1]) != np.sign(fy[1:]))[0]:
        out.append(brentq(res, ys[j], ys[j + 1], xtol=1e-15))
    if fy[0] == 0.0 or fy[-1] == 0.0:  # exact zeros on the grid ends
        out += [ys[k] for k in (0, -1) if fy[k] == 0.0]
    # the centred point is an equilibrium at rest by construction (eqs 22, 25); make sure a
    # root pair closer than the grid spacing cannot hide it
    if rpm == 0.0 and all(abs(y) > 1e-9 for y in out) and abs(res(0.0)) < 1e-6:
        out.append(0.0)
    return out


def _equilibria_positions_2d(model: Bearing, rpm: float, n_grid: int = 13) -> list[np.ndarray]:
    from scipy.optimize import root

    lim = 0.97 * model.clearance
    g = np.linspace(-lim, lim, n_grid)
    found: list[np.ndarray] = []
    seeds = [(0.0, 0.0)] + [(xs, ys) for xs in g for ys in g]
    for xs, ys in seeds:
        if abs(xs) + abs(ys) > 1.3 * lim:
            continue
        sol = root(
            lambda r: np.array(model.static_residual(r, rpm)) / 100.0,
            np.array([xs, ys]),
            method="hybr",
            options={"xtol": 1e-13},
        )
        if not sol.success:
            continue
        r = sol.x
        if not bool(np.all(model.gaps(r) > 0.005 * model.gap)):
            continue
        if np.max(np.abs(np.array(model.static_residual(r, rpm)))) > 1e-6:
            continue
        if all(np.max(np.abs(r - q)) > 1e-8 for q in found):
            found.append(r)
    found.sort(key=lambda r: (np.hypot(*r), r[1], r[0]))
    return found


def equilibria(model: Bearing, rpm: float = 0.0) -> list[Equilibrium]:
    """All equilibria inside the clearance at speed ``rpm`` (eq 26), central one first.

    At rest the currents follow linearly from the feedback law, so equilibria are zeros of
    the net static force over the displacement: a sign-change scan plus Brent for two
    magnets, multi-start Powell-hybrid (``scipy.optimize.root``) over a grid for four.
    """
    if model.layout == "two-magnet":
        pos = [np.array([0.0, y]) for y in _equilibria_positions_1d(model, rpm)]
        pos.sort(key=lambda r: abs(r[1]))
    else:
        pos = _equilibria_positions_2d(model, rpm)
    out = []
    for r in pos:
        x = model.state_at_rest(r)
        res = cont.solve_equilibrium(lambda s, p: model.rhs(s, p), x, rpm, scale=model.state_scale)
        x = res.x if res.converged else x
        ev = np.linalg.eigvals(model.jacobian(x, rpm)).astype(complex)  # one JSON form
        out.append(Equilibrium(x, ev[np.lexsort((ev.imag, ev.real))], float(rpm)))
    return out


def inside_clearance(model: Bearing) -> Callable[[np.ndarray], bool]:
    """Predicate: all gaps open (with 1% margin) and finite state."""

    def ok(x):
        if not np.all(np.isfinite(x)):
            return False
        r = np.array([0.0, x[1]]) if model.layout == "two-magnet" else np.array([x[3], x[1]])
        g = model.gaps(r)
        return bool(np.all(g > 0.01 * model.gap) and np.all(g < 1.99 * model.gap))

    return ok


def continue_in_speed(
    model: Bearing,
    start: np.ndarray,
    rpm_max: float = 50000.0,
    *,
    rpm0: float = 0.0,
    rpm_min: float = -1.0,
    ds_: float = 0.05,
    ds_max: float = 0.3,
    p_tol: float = 1e-3,
    progress: Callable | None = None,
) -> cont.Branch:
    """Pseudo-arclength continuation of one equilibrium in speed (rpm) through folds, with
    folds and Hopf points located (Brent on the test functions) and Hopf points classified
    by the first Lyapunov coefficient."""
    return cont.continue_equilibria(
        lambda x, p: model.rhs(x, p),
        start,
        rpm0,
        rpm_max,
        p_min=rpm_min,
        scale=model.state_scale,
        pscale=1e4,
        ds=ds_,
        ds_max=ds_max,
        inside=inside_clearance(model),
        p_tol=p_tol,
        progress=progress,
    )


@dataclass(frozen=True)
class HopfPoint(Serializable):
    """A Hopf point on the branch continued from the central equilibrium; ``after_fold``
    counts the folds passed before it (0: the central equilibrium itself). JSON:
    ``rpm`` as ``speed_rpm``, ``lyapunov`` as ``lyapunov_coefficient``, with ``kind``."""

    rpm: float
    frequency: float
    lyapunov: float
    state: np.ndarray
    after_fold: int = 0

    _json_rename = {"rpm": "speed_rpm", "lyapunov": "lyapunov_coefficient"}
    _json_extra = ("kind",)

    @property
    def kind(self) -> str:
        return "supercritical" if self.lyapunov < 0 else "subcritical"


def hopf_points(branch: cont.Branch) -> list[HopfPoint]:
    """Hopf points of a continued branch, in order, with the number of folds before each."""
    out, folds = [], 0
    for b in branch.bifurcations:
        if b.kind == "fold":
            folds += 1
        elif b.lyapunov is not None:
            out.append(HopfPoint(b.p, b.frequency, float(b.lyapunov), b.x, folds))
    return out


def speed_sweep(
    model: Bearing, rpm_max: float = 50000.0, p_tol: float = 1e-3, progress: Callable | None = None
) -> tuple[cont.Branch, list[HopfPoint], list[float]]:
    """Continue the central equilibrium from zero speed to ``rpm_max`` (or back after a
    fold); return the branch, the Hopf points of the central equilibrium (before the first
    fold) and the fold speeds."""
    br = continue_in_speed(model, model.x_ref, rpm_max, p_tol=p_tol, progress=progress)
    hopf = [h for h in hopf_points(br) if h.after_fold == 0]
    folds = [b.p for b in br.bifurcations if b.kind == "fold"]
    return br, hopf, folds


@dataclass(frozen=True)
class LimitCycleCheck(Result):
    """Simulated limit cycle beside the normal-form prediction near a Hopf point.

    Attributes
    ----------
    rpm : float
        Speed of the simulation.
    predicted : float
        Normal-form amplitude of y (m); NaN if no cycle is predicted at this speed.
    from_inside, from_outside : float
        Final amplitudes of y (m) of runs started below and above the prediction
        (default 0.6 and 1.3 times); for a stable cycle both approach it.
    t_end : float
        Simulated time, s.
    status : str
        One of ``STATUSES``: "stable-cycle" (``ok``, ``stable_cycle``), "no-cycle-predicted"
        or "off-prediction".
    message : str
        The amplitudes against the prediction, in one sentence.
    """

    STATUSES = {
        "stable-cycle": "both runs settle within 25 % of the predicted amplitude: "
        "a stable limit cycle as the normal form predicts",
        "no-cycle-predicted": "the normal form predicts no cycle at this speed "
        "(predicted amplitude NaN)",
        "off-prediction": "a cycle is predicted but at least one run ends more than "
        "25 % away from its amplitude",
    }
    OK = frozenset({"stable-cycle"})

    rpm: float
    predicted: float
    from_inside: float
    from_outside: float
    t_end: float

    _json_extra = ("stable_cycle", "status", "message")

    @property
    def stable_cycle(self) -> bool:
        """Both runs end between their starts, near the prediction (within 25 %)."""
        p = self.predicted
        return bool(
            np.isfinite(p)
            and abs(self.from_inside / p - 1) < 0.25
            and abs(self.from_outside / p - 1) < 0.25
        )

    @property
    def status(self) -> str:
        if self.stable_cycle:
            return "stable-cycle"
        return "off-prediction" if np.isfinite(self.predicted) else "no-cycle-predicted"

    @property
    def message(self) -> str:
        runs = (
            f"runs from inside and outside end at y amplitudes {self.from_inside:.3g} m "
            f"and {self.from_outside:.3g} m after {self.t_end:g} s at {self.rpm:.6g} rpm"
        )
        if not np.isfinite(self.predicted):
            return f"no limit cycle predicted at this speed; {runs}"
        return f"{runs}, against the predicted {self.predicted:.3g} m" + (
            "" if self.stable_cycle else " (not within 25 %)"
        )


def check_limit_cycle(
    model: Bearing, hopf: HopfPoint, d_rpm: float = 300.0, t_end: float = 1.5, factors=(0.6, 1.3)
) -> LimitCycleCheck:
    """Simulate the full nonlinear model (BDF with the Jacobian) just above a Hopf point
    and compare the y amplitude with the normal-form prediction (paper Fig. 7).

    The prediction is :func:`magsus.dynamics.continuation.hopf_cycle_prediction`: the Hopf
    normal form ``dz/dt = (mu + i w) z + w l1 z |z|^2`` with the first Lyapunov coefficient
    ``l1`` of Kuznetsov (2004) eq (3.20), giving ``|z| = sqrt(-mu / (w l1))`` and the cycle
    ``x ~ x_eq + Re(c e^{i w t})``. Two runs start on that predicted cycle scaled by each of
    ``factors`` (``x0 = x_eq + factor Re(c)``); each run's amplitude is half the
    peak-to-peak excursion of y over its last 20 % of time (:func:`cycle_amplitude`). If no
    cycle is predicted at this speed (NaN), the runs start from y offsets of
    ``factor * 1e-5`` m instead (other states at ``x_eq``).

    Parameters
    ----------
    model : Bearing
    hopf : HopfPoint
        Hopf point (speed rpm, frequency rad/s, ``l1``, state) from :func:`hopf_points`.
    d_rpm : float
        Speed above the Hopf point at which to simulate, rev/min (may be negative).
    t_end : float
        Simulated time of each run, s.
    factors : (2,) sequence of float
        Scale factors of the two initial conditions on the predicted cycle, dimensionless
        (default 0.6 from inside, 1.3 from outside).

    Returns
    -------
    LimitCycleCheck
        Speed (rpm), predicted and simulated y amplitudes (m), ``t_end`` (s). A run that stops
        early on the gap event (gap below 2 % of Delta) still gives its amplitude over the
        last 20 % of its (shorter) time.
    """
    from magsus.dynamics import simulate as sim

    rpm = hopf.rpm + d_rpm
    f = lambda x, p: model.rhs(x, p)  # noqa: E731 (a one-line residual)
    x_eq = cont.solve_equilibrium(f, hopf.state, rpm, scale=model.state_scale).x
    bif = cont.Bifurcation("hopf", hopf.rpm, hopf.state, hopf.frequency, hopf.lyapunov)
    cvec = cont.hopf_cycle_prediction(f, bif, rpm, x_eq, model.state_scale, complex_vector=True)
    pred = float(np.abs(cvec[1]))
    if not np.isfinite(pred):
        cvec = np.zeros_like(cvec)
        cvec[1] = 1e-5
    amps = []
    for fac in factors:
        x0 = x_eq + fac * cvec.real  # on the predicted cycle, scaled
        tr = sim.simulate(
            f,
            x0,
            t_end,
            rpm,
            jac=lambda x, p: model.jacobian(x, p),
            method="BDF",
            scale=model.state_scale,
            rtol=1e-6,
            inside=model.gap_margin,
        )
        amps.append(sim.cycle_amplitude(tr.t, tr.x, 1, 0.8 * tr.t[-1]))
    return LimitCycleCheck(float(rpm), float(pred), amps[0], amps[1], t_end)
