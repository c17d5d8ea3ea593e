"""Zero-speed controller design for the rotor models through :mod:`magsus.dynamics.control`
(Hebbale & Taylor eqs 12-20, 23-24, 27): pole placement (single input; multi-input by a chosen input
direction or by python-control's ``place``), LQR, and the audit of the published gains.

Sign convention: the paper's voltages are ``E = E0 + K X``; magsus.dynamics.control (like
python-control) returns ``Kc`` for ``u = -Kc x``, so ``K = -Kc``.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import product

import numpy as np

from magsus.dynamics import control as ctl
from magsus.errors import InfeasibleError
from magsus.results import Result, Serializable


def poles_from_pairs(pairs) -> np.ndarray:
    """Complex poles from ``[re, im]`` pairs (the TOML layout), 1/s."""
    return np.array([complex(re, im) for re, im in pairs])


def place_single_input(a, b, poles) -> np.ndarray:
    """Gain row ``K`` (E = E0 + K x) placing the eigenvalues of ``A + B K`` at ``poles`` for a
    single-input system (Ackermann, :func:`magsus.dynamics.control.place`)."""
    return -ctl.place(a, np.asarray(b, float).reshape(-1, 1), poles)


def place_direction(a, b, poles, direction) -> np.ndarray:
    """Multi-input placement by "choosing an arbitrary vector and reducing the system to a
    single-input one" (paper, and Kailath 1980): ``u = v w`` with the fixed direction ``v``,
    ``w = k x`` by Ackermann, so ``K = v k`` (rank one). Different ``v`` give different gain
    matrices with the same closed-loop poles at the design point."""
    v = np.asarray(direction, float).reshape(-1, 1)
    k = place_single_input(a, np.asarray(b, float) @ v, poles)
    return v @ k


def place_multi(a, b, poles) -> np.ndarray:
    """Multi-input placement (E = E0 + K x) by python-control's ``place`` (Tits-Yang robust
    method; repeated poles up to rank B), :func:`magsus.dynamics.control.place`."""
    return -ctl.place(a, b, poles)


def lqr_gain(a, b, q, r) -> tuple[np.ndarray, np.ndarray]:
    """LQR gain ``K`` (E = E0 + K x) and closed-loop poles for weights ``Q``, ``R``
    (:func:`magsus.dynamics.control.lqr`)."""
    k, ev = ctl.lqr(a, b, q, r)
    return -k, ev


def closed_loop_poles(a, b, k) -> np.ndarray:
    """Eigenvalues of ``A + B K`` (the paper's sign), sorted by real then imaginary part."""
    return ctl.closed_loop_poles(a, b, k, sign=1.0)


pole_distance = ctl.pole_distance


@dataclass(frozen=True)
class GainReading(Serializable):
    """Closed-loop poles one reading of a printed gain matrix gives."""

    reading: str
    poles: np.ndarray
    distance: float
    trace: float


@dataclass(frozen=True)
class GainAudit(Result):
    """Audit of a published gain matrix against its stated design poles.

    Attributes
    ----------
    design_poles : numpy.ndarray
    readings : tuple of GainReading
        Every reading tried (state orders and signs), best first.
    places_design_poles : bool
        Whether any reading puts the poles within ``tolerance`` of the design.
    tolerance : float
        Largest pole distance that counts as placing the design poles, 1/s.
    design_trace : float
        Sum of the design poles; equals trace(A + B K) for any gain that places them.
    status : str
        One of ``STATUSES``: "places-design-poles" (``ok``) or "misses-design-poles" (from
        ``places_design_poles``).
    message : str
        The best reading and its pole distance, in one sentence.
    """

    STATUSES = {
        "places-design-poles": "a reading of the gains puts the closed-loop poles within the "
        "tolerance of the design poles",
        "misses-design-poles": "no reading (state order, feedback sign) places the design poles",
    }
    OK = frozenset({"places-design-poles"})

    design_poles: np.ndarray
    readings: tuple[GainReading, ...]
    places_design_poles: bool
    tolerance: float
    design_trace: float

    _json_extra = ("status", "message")

    @property
    def status(self) -> str:
        return "places-design-poles" if self.places_design_poles else "misses-design-poles"

    @property
    def message(self) -> str:
        if not self.readings:
            return "no reading of the gains was tried"
        best = self.readings[0]
        verb = "places" if self.places_design_poles else "misses"
        return (
            f"the best reading ({best.reading}) {verb} the design poles: largest pole "
            f"distance {best.distance:.4g} 1/s (tolerance {self.tolerance:g} 1/s); "
            f"trace of A + B K {best.trace:.5g} against the design sum "
            f"{self.design_trace:.5g}"
        )


def audit_gains(a, b, k_published, design_poles, swaps=(), tolerance: float = 5.0) -> GainAudit:
    """Closed-loop poles the printed gains really give, under the printed state order and
    the alternatives in ``swaps`` (list of ``(name, permutation)`` of the state order) and
    both signs of the feedback.

    The trace argument: any K placing the design poles has ``trace(A + B K)`` equal to their
    sum; readings whose trace is far from it cannot place them.

    Used for the printed gain matrices of Hebbale & Taylor Table 2 (two magnets) and Table 3
    (four magnets), designed on the zero-speed linearisation of eq 23
    (:func:`magsus.systems.rotor.dynamics.audit_published`).

    Parameters
    ----------
    a : (n, n) array_like
        Open-loop state matrix of eq 23 for the SI states (m/s, m, A; entries in the
        matching rate units).
    b : (n, m) array_like
        Input matrix for the voltage inputs dE, V: the inverse inductances, 1/H = A/(V s),
        in the current rows, zero elsewhere.
    k_published : (m, n) array_like
        Printed gains for ``E = E0 + K X``, columns in the printed state order: V s/m, V/m,
        V/A for velocity, displacement and current columns.
    design_poles : (n,) array_like of complex
        Poles the gains are stated to place, 1/s.
    swaps : sequence of (str, sequence of int)
        Alternative readings ``(name, perm)``: printed column ``j`` multiplies state
        ``perm[j]``. The printed order ("as printed", the identity) is always tried first.
    tolerance : float
        Largest pole distance (:func:`magsus.dynamics.control.pole_distance`, the largest distance
        under the best matching), 1/s, for ``places_design_poles``.

    Returns
    -------
    GainAudit
        One :class:`GainReading` per (order, sign), sorted by pole distance (1/s); each with
        the closed-loop poles of ``A + B K`` (1/s) and ``trace(A + B K)`` (1/s).
        ``design_trace`` is the sum of the real parts of ``design_poles``.
    """
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    k = np.asarray(k_published, float)
    n = a.shape[0]
    orders = [("as printed", list(range(n)))] + list(swaps)
    out = []
    for (name, perm), sign in product(orders, (1.0, -1.0)):
        kk = np.zeros_like(k)
        kk[:, perm] = k  # printed column j multiplies state perm[j]
        kk = sign * kk
        ev = closed_loop_poles(a, b, kk)
        label = f"{name}, E = E0 {'+' if sign > 0 else '-'} K X"
        out.append(
            GainReading(label, ev, pole_distance(ev, design_poles), float(np.trace(a + b @ kk)))
        )
    out.sort(key=lambda r: r.distance)
    return GainAudit(
        np.asarray(design_poles),
        tuple(out),
        out[0].distance <= tolerance,
        tolerance,
        float(np.sum(np.asarray(design_poles).real)),
    )


def place_opposed_pair(a, b, poles) -> np.ndarray:
    """Mirror-symmetric placement for an axis driven by two opposed magnets with equal bias
    (the x axis of the four-magnet bearing), states ``(vdot, v, dI+, dI-)``.

    With equal bias currents the common-mode current ``c = dI+ + dI-`` is decoupled from the
    motion at the design point, so no single input direction places all four poles
    ((1, 1) cannot move the rotor; (1, -1) cannot reach ``c``). The design is modal instead:
    the differential subsystem ``(vdot, v, d = dI+ - dI-)`` gets input ``u_d`` and the poles
    other than the most negative real one (Ackermann); ``c`` gets ``u_c`` and that real pole.
    Then ``u+ = (u_c + u_d)/2``, ``u- = (u_c - u_d)/2``. The result is mirror symmetric, so the
    outlying equilibria come out symmetric.

    Coordinates: ``z = T x`` with ``(d, c) = (dI+ - dI-, dI+ + dI-)``. The code takes the
    decoupling for granted: the entries of ``T A T^-1`` and ``T B S`` coupling ``c`` with
    the differential subsystem are dropped, not checked, so the closed-loop poles equal
    ``poles`` only as far as the decoupling holds (equal biases, Hebbale & Taylor eq 23 at
    zero speed); check them with :func:`closed_loop_poles`.

    Parameters
    ----------
    a : (4, 4) array_like
        Open-loop matrix of the axis for the states ``(vdot, v, dI+, dI-)`` in m/s, m, A, A.
    b : (4, 2) array_like
        Input matrix of the two opposed magnets' voltages (V): 1/inductance, 1/H, in the
        current rows.
    poles : (4,) array_like of complex
        Closed-loop poles, 1/s, with at least one real one (imaginary part below 1e-12);
        the most negative real pole goes to the common mode, the other three (a complex
        pair given with both members) to the differential subsystem.

    Returns
    -------
    numpy.ndarray, shape (2, 4)
        Gains ``K`` (rows: the + and - magnets) for ``E = E0 + K x``: V s/m, V/m, V/A, V/A.

    Raises
    ------
    InfeasibleError
        No real pole in ``poles``; the differential subsystem uncontrollable (Ackermann).
    """
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    poles = np.asarray(poles, complex)
    real = np.where(np.abs(poles.imag) < 1e-12)[0]
    if real.size == 0:
        raise InfeasibleError(
            "the opposed-pair design needs one real pole for the common-mode current"
        )
    kc = real[np.argmin(poles[real].real)]
    pd = np.delete(poles, kc)
    t = np.eye(4)
    t[2:, 2:] = [[1.0, -1.0], [1.0, 1.0]]
    s = np.array([[0.5, 0.5], [-0.5, 0.5]])  # (u+, u-) = s (u_d, u_c)
    az = t @ a @ np.linalg.inv(t)
    bz = t @ b @ s
    kd = place_single_input(az[:3, :3], bz[:3, 0], pd)
    kcm = (poles[kc].real - az[3, 3]) / bz[3, 1]  # pole of c: az33 + bz31 kcm
    kz = np.zeros((2, 4))
    kz[0, :3] = kd
    kz[1, 3] = kcm
    return s @ kz @ t
