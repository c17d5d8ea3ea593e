"""Feedback loops of a rigid mass on a magnetic actuator: blocks, plant, the closed loop.

The loop of one bearing (or any linearized magnetic actuator with ``k`` displacement
coordinates and ``m`` control inputs)::

    u_cmd = -C(s) y_m,   u = G_a(s) u_cmd,   m x'' = K_x x + K_i u,   y_m = G_s(s) x

* **plant** :class:`RigidMass`: ``m x'' = K_x x + K_i u`` (x in m, u in the unit of the
  wiring: N for a bias linearization, A for a wiring matrix); ``K_x = dF/dx`` (N/m, positive
  = destabilizing pull, the sign of :mod:`magsus.systems.radial_bearing.operating_point`) and
  ``K_i = dF/du``. Its transfer matrix is ``P(s) = (m s^2 I - K_x)^-1 K_i``;
* **amplifier** ``G_a(s) = w_a / (s + w_a)`` on every input channel (a first-order current
  loop, :func:`lag`; ideal when no bandwidth is given);
* **sensor** ``G_s(s) = w_s / (s + w_s) * Pade_n(e^{-s tau})`` on every axis (:func:`sensor`);
* **controller** :class:`~magsus.dynamics.controllers.Controller` (an ``m x k`` transfer
  matrix, :mod:`magsus.dynamics.controllers`: PID, transfer function, tuned PD, LQR).

:class:`Loop` assembles the closed loop in state space (its eigenvalues are the closed-loop
poles; an ideal derivative acts on ``d y_m / dt``, which is a function of the states because
the chain ``G_s P G_a`` has relative degree >= 2) and gives the frequency responses: the loop
transfer matrix broken at the controller output (the amplifier input, where ISO 14839-3
injects its excitation) ``L(s) = C(s) G_s(s) P(s) G_a(s)``, and the feedback the rotor feels,
``F = K_x x - K_i G_a C G_s x``, i.e. the dynamic stiffness ``K_i G_a C G_s (jw) - K_x``.
Margins, sensitivity and the ISO zone are in :mod:`magsus.dynamics.margins`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from magsus.errors import ConfigError
from magsus.results import Serializable

if TYPE_CHECKING:  # the controllers import this module
    from magsus.dynamics.controllers import Controller

TWO_PI = 2.0 * np.pi


def check_positive(
    value: float | None, param: str, unit: str, allow_none: bool = True
) -> float | None:
    """``value`` as a float, checked finite and positive (None passes when allowed)."""
    if value is None and allow_none:
        return None
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ConfigError(
            f"{param} must be a number, {unit} (got {value!r})", param=param
        ) from None
    if not (np.isfinite(v) and v > 0):
        raise ConfigError(f"{param} must be a positive number, {unit} (got {v:g})", param=param)
    return v


# ============================================================================ SISO blocks
@dataclass(frozen=True, eq=False)
class SisoTF(Serializable):
    """A scalar transfer function ``num(s) / den(s)`` (coefficients in descending powers).

    The denominator is made monic and leading zeros are removed.
    """

    num: np.ndarray
    den: np.ndarray

    def __post_init__(self) -> None:
        num = np.trim_zeros(np.atleast_1d(np.asarray(self.num, dtype=float)), "f")
        den = np.trim_zeros(np.atleast_1d(np.asarray(self.den, dtype=float)), "f")
        if den.size == 0:
            raise ConfigError("a transfer function needs a nonzero denominator", param="den")
        num = num if num.size else np.zeros(1)
        object.__setattr__(self, "num", num / den[0])
        object.__setattr__(self, "den", den / den[0])

    @property
    def order(self) -> int:
        """Degree of the denominator (the number of states of a realization)."""
        return int(self.den.size - 1)

    @property
    def relative_degree(self) -> int:
        """deg(den) - deg(num): 0 biproper, > 0 strictly proper, < 0 improper."""
        return int(self.den.size - self.num.size)

    def __call__(self, s: np.ndarray | complex) -> np.ndarray:
        """The value at the complex frequencies ``s`` (rad/s)."""
        s = np.asarray(s, dtype=complex)
        return np.polyval(self.num, s) / np.polyval(self.den, s)

    def __mul__(self, other: SisoTF) -> SisoTF:
        return SisoTF(np.polymul(self.num, other.num), np.polymul(self.den, other.den))

    def realize(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """A state-space realization ``(A, B, C, D)`` (controllable canonical form)."""
        if self.relative_degree < 0:
            raise ConfigError("an improper transfer function has no state-space realization")
        n = self.order
        if n == 0:
            return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), self.num.reshape(1, 1)
        num = np.concatenate([np.zeros(n + 1 - self.num.size), self.num])
        d = num[0]
        rest = num[1:] - d * self.den[1:]  # strictly proper remainder, degree < n
        A = np.zeros((n, n))
        A[0, :] = -self.den[1:]
        A[1:, :-1] = np.eye(n - 1)
        B = np.zeros((n, 1))
        B[0, 0] = 1.0
        C = rest.reshape(1, n)
        return A, B, C, np.array([[d]])


ONE = SisoTF(np.ones(1), np.ones(1))
"""The ideal block, 1."""


def lag(bandwidth_hz: float | None, param: str = "bandwidth_hz") -> SisoTF:
    """First-order lag ``w / (s + w)``, ``w = 2 pi f`` (f in Hz); ideal (1) for None."""
    f = check_positive(bandwidth_hz, param, "Hz")
    if f is None:
        return ONE
    w = TWO_PI * f
    return SisoTF(np.array([w]), np.array([1.0, w]))


MAX_PADE_ORDER = 10
"""Highest Pade order of a sensor delay (higher orders are ill-conditioned)."""

MIN_DELAY_S, MAX_DELAY_S = 1e-12, 1e4
"""Range of a nonzero delay, s (the range of the unit s in :data:`magsus.formats.RANGES`):
the Pade poles of a shorter delay, at about 1/tau, overflow a monic denominator."""


def pade(delay_s: float, order: int = 2) -> SisoTF:
    """The Pade approximant of ``exp(-s tau)`` of the given order (``control.pade``); 1 for
    no delay."""
    import control

    if delay_s is None or delay_s == 0:
        return ONE
    tau = check_positive(delay_s, "delay_s", "s", allow_none=False)
    if not MIN_DELAY_S <= tau <= MAX_DELAY_S:
        raise ConfigError(
            f"delay_s must be 0 or between {MIN_DELAY_S:g} and {MAX_DELAY_S:g} s (got {tau:g})",
            param="delay_s",
        )
    if int(order) != order or not 1 <= order <= MAX_PADE_ORDER:
        raise ConfigError(
            f"pade_order must be an integer between 1 and {MAX_PADE_ORDER} (got {order!r})",
            param="pade_order",
        )
    num, den = control.pade(tau, int(order))
    return SisoTF(np.asarray(num, float), np.asarray(den, float))


def sensor(bandwidth_hz: float | None = None, delay_s: float = 0.0, pade_order: int = 2) -> SisoTF:
    """``G_s(s) = w_s / (s + w_s) * Pade(e^{-s tau})`` of a displacement sensor."""
    return lag(bandwidth_hz) * pade(delay_s, pade_order)


# ============================================================================ the plant
@dataclass(frozen=True, eq=False)
class RigidMass(Serializable):
    """The rigid mass of a bearing axis, ``m x'' = K_x x + K_i u`` (module docstring).

    Parameters
    ----------
    mass : float
        kg (the rotor mass carried by the bearing, or a modal mass).
    stiffness : array (k, k)
        ``K_x = dF/dx``, N/m (positive: destabilizing).
    gain : array (k, m)
        ``K_i = dF/du``, N per unit of u.
    """

    mass: float
    stiffness: np.ndarray
    gain: np.ndarray

    def __post_init__(self) -> None:
        m = check_positive(self.mass, "mass", "kg", allow_none=False)
        Kx = np.atleast_2d(np.asarray(self.stiffness, dtype=float))
        Ki = np.atleast_2d(np.asarray(self.gain, dtype=float))
        k = Kx.shape[0]
        if Kx.shape != (k, k) or Ki.shape[0] != k:
            raise ConfigError(
                f"stiffness must be k x k and gain k x m (got {Kx.shape} and {Ki.shape})",
                param="stiffness",
            )
        if not (np.all(np.isfinite(Kx)) and np.all(np.isfinite(Ki))):
            raise ConfigError("stiffness and gain must be finite", param="stiffness")
        object.__setattr__(self, "mass", m)
        object.__setattr__(self, "stiffness", Kx)
        object.__setattr__(self, "gain", Ki)

    @property
    def k(self) -> int:
        """Displacement coordinates."""
        return int(self.stiffness.shape[0])

    @property
    def m(self) -> int:
        """Control inputs."""
        return int(self.gain.shape[1])

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """``(A, B)`` of the states ``(x, dx/dt)``: ``A = [[0, I], [K_x/m, 0]]``,
        ``B = [[0], [K_i/m]]``."""
        k = self.k
        A = np.zeros((2 * k, 2 * k))
        A[:k, k:] = np.eye(k)
        A[k:, :k] = self.stiffness / self.mass
        B = np.zeros((2 * k, self.m))
        B[k:] = self.gain / self.mass
        return A, B

    def response(self, s: np.ndarray) -> np.ndarray:
        """``P(s) = (m s^2 I - K_x)^-1 K_i`` at the frequencies ``s``, shape (n_s, k, m)."""
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        lhs = self.mass * s[:, None, None] ** 2 * np.eye(self.k) - self.stiffness[None]
        return np.linalg.solve(lhs, np.broadcast_to(self.gain, (s.size, self.k, self.m)))

    @property
    def open_loop_poles(self) -> np.ndarray:
        """Eigenvalues of ``A`` (``+-sqrt(lambda(K_x)/m)``), 1/s."""
        return np.linalg.eigvals(self.matrices()[0])


# ============================================================================ the loop
def _channels(tf: SisoTF, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The same SISO block on ``n`` channels, as one realization."""
    a, b, c, d = tf.realize()
    e = np.eye(n)
    return np.kron(e, a), np.kron(e, b), np.kron(e, c), np.kron(e, d)


@dataclass(frozen=True, eq=False)
class Loop(Serializable):
    """The closed loop of :class:`RigidMass`, :class:`Controller`, amplifier and sensor
    (module docstring)."""

    plant: RigidMass
    controller: Controller
    amplifier: SisoTF = ONE
    sensor: SisoTF = ONE

    _json_exclude = ("amplifier", "sensor")

    def __post_init__(self) -> None:
        if self.controller.shape != (self.plant.m, self.plant.k):
            raise ConfigError(
                f"the controller maps {self.controller.shape[1]} displacements to "
                f"{self.controller.shape[0]} inputs; the plant has {self.plant.k} "
                f"coordinates and {self.plant.m} inputs",
                param="controller",
            )
        for blk, name in ((self.amplifier, "amplifier"), (self.sensor, "sensor")):
            if blk.relative_degree < 0:
                raise ConfigError(f"the {name} must be a proper transfer function", param=name)

    # --------------------------------------------------------------- state space
    def closed_loop_matrix(self) -> np.ndarray:
        """The state matrix of the closed loop; states (x, dx/dt, sensor, controller,
        amplifier)."""
        return self.closed_loop_matrices()[0]

    def closed_loop_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(A, B_f, C_x)`` of the closed loop: ``X' = A X + B_f f`` with an external force
        ``f`` (N, k) on the mass, ``x = C_x X`` the displacement (m)."""
        P, Ctl = self.plant, self.controller
        k, m = P.k, P.m
        Ap, Bp = P.matrices()
        As, Bs, Cs, Ds = _channels(self.sensor, k)
        Ac, Bc, Cc, Dc = Ctl.realize()
        Aa, Ba, Ca, Da = _channels(self.amplifier, m)
        n_p, n_s, n_c, n_a = 2 * k, As.shape[0], Ac.shape[0], Aa.shape[0]
        N = n_p + n_s + n_c + n_a
        ip, is_, ic, ia = 0, n_p, n_p + n_s, n_p + n_s + n_c
        sel_x = np.zeros((k, N))
        sel_x[:, :k] = np.eye(k)
        sel_v = np.zeros((k, N))
        sel_v[:, k:n_p] = np.eye(k)

        def sel(start, size):
            out = np.zeros((size, N))
            out[:, start : start + size] = np.eye(size)
            return out

        Zs, Zc, Za = sel(is_, n_s), sel(ic, n_c), sel(ia, n_a)
        Y = Cs @ Zs + Ds @ sel_x  # measured displacement
        dY = Cs @ (As @ Zs + Bs @ sel_x) + Ds @ sel_v  # its time derivative
        E = -Y
        U_cmd = Cc @ Zc + Dc @ E - Ctl.derivative @ dY
        U = Ca @ Za + Da @ U_cmd
        A = np.zeros((N, N))
        A[ip : ip + n_p] = Ap @ sel(ip, n_p) + Bp @ U
        if n_s:
            A[is_ : is_ + n_s] = As @ Zs + Bs @ sel_x
        if n_c:
            A[ic : ic + n_c] = Ac @ Zc + Bc @ E
        if n_a:
            A[ia : ia + n_a] = Aa @ Za + Ba @ U_cmd
        Bf = np.zeros((N, k))
        Bf[k:n_p] = np.eye(k) / P.mass
        return A, Bf, sel_x

    def step_response(self, force: Sequence[float], t: np.ndarray) -> np.ndarray:
        """Displacement (m, shape (n_t, k)) after a step of the external force ``force``
        (N, k) at ``t = 0`` from rest, at the equally spaced times ``t`` (s, from 0): the
        exact discretization ``X+ = e^{A h} X + int_0^h e^{A r} dr B_f f``."""
        from scipy.linalg import expm

        t = np.asarray(t, dtype=float)
        f = np.asarray(force, dtype=float).reshape(-1)
        A, Bf, Cx = self.closed_loop_matrices()
        n = A.shape[0]
        h = float(t[1] - t[0]) if t.size > 1 else 0.0
        aug = np.zeros((n + 1, n + 1))
        aug[:n, :n] = A
        aug[:n, n] = Bf @ f
        E = expm(aug * h)
        Phi, gam = E[:n, :n], E[:n, n]
        X = np.zeros(n)
        out = np.zeros((t.size, Cx.shape[0]))
        for j in range(1, t.size):
            X = Phi @ X + gam
            out[j] = Cx @ X
        return out

    def poles(self) -> np.ndarray:
        """Closed-loop poles (eigenvalues of :meth:`closed_loop_matrix`), sorted by real
        then imaginary part, 1/s."""
        ev = np.linalg.eigvals(self.closed_loop_matrix())
        return ev[np.lexsort((ev.imag, ev.real))]

    # --------------------------------------------------------------- frequency domain
    def feedback_response(self, s: np.ndarray) -> np.ndarray:
        """``G_a(s) C(s) G_s(s)``: control input per metre of displacement, (n_s, m, k)."""
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        scalar = self.amplifier(s) * self.sensor(s)
        return scalar[:, None, None] * self.controller.response(s)

    def loop_response(self, s: np.ndarray) -> np.ndarray:
        """``L(s) = C(s) G_s(s) P(s) G_a(s)``, broken at the controller output, (n_s, m, m)."""
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        return self.feedback_response(s) @ self.plant.response(s)

    def dynamic_stiffness(self, s: np.ndarray) -> np.ndarray:
        """``K_i G_a C G_s (s) - K_x`` (N/m, complex, (n_s, k, k)): the force per metre the
        rotor feels, ``F = -(k + j w c) x`` with ``k = Re``, ``c = Im / w``."""
        return self.plant.gain[None] @ self.feedback_response(s) - self.plant.stiffness[None]

    def characteristic_frequencies(self) -> np.ndarray:
        """rad/s: the plant's open-loop poles, the poles and zeros of every block and of each
        diagonal element of the controller (to place the frequency sweep)."""
        out = [np.abs(self.plant.open_loop_poles)]
        for tf in (self.amplifier, self.sensor, *(c for _, c in self.controller.terms)):
            out += [np.abs(np.roots(tf.den)), np.abs(np.roots(tf.num))]
        for j in range(min(self.controller.shape)):
            num, den = self.controller.element(j, j)
            if np.any(num):
                out += [np.abs(np.roots(np.trim_zeros(num, "f"))), np.abs(np.roots(den))]
        w = np.concatenate([np.atleast_1d(x) for x in out])
        return w[np.isfinite(w) & (w > 0)]
