"""Controllers of a bearing axis loop: ``u = C(s) e`` with ``e = -y_m`` the measured
displacement (m) and u the control inputs of the wiring (N for a bias linearization, A for a
wiring matrix).

``C(s) = sum_r G_r c_r(s) + K_d s`` (an ``m x k`` gain matrix times a scalar transfer function
per term, plus an optional ideal derivative), built by

* :func:`pid`: ``K_p + K_i / s + K_d s w_d / (s + w_d)``, ``w_d = 2 pi derivative_filter_hz``
  (the ideal ``K_d s`` without a filter);
* :func:`transfer_function`: ``num(s) / den(s)`` on every axis (one degree improper at most);
* :func:`tuned_pd`: the PD giving a target net stiffness and damping with an ideal amplifier
  and sensor, ``K_i K_p - K_x = k_t I``, ``K_i K_d = c_t I``;
* :func:`lqr_pd`: LQR state feedback of the rigid mass with Bryson's weights, implemented on
  the measured displacement as a PD (the velocity by a filtered derivative).

:meth:`Controller.discretize` gives the digital controller of a sampled simulation (Tustin's
rule for the proper part, a backward difference for an ideal derivative). The loop itself is
:class:`magsus.dynamics.loop.Loop`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magsus.dynamics.loop import ONE, TWO_PI, RigidMass, SisoTF, check_positive
from magsus.errors import ConfigError
from magsus.results import Serializable

CONTROLLER_TYPES = ("pid", "tune", "transfer-function", "lqr")
"""The controller types of a bearing file's ``[controller]`` table."""


@dataclass(frozen=True, eq=False)
class Controller(Serializable):
    """``u = C(s) e`` with ``e = -y_m`` (the measured displacement, m), ``C(s)`` of shape
    ``(m, k)``: ``C(s) = sum_r G_r c_r(s) + K_d s`` (module docstring).

    Attributes
    ----------
    kind : str
        One of :data:`CONTROLLER_TYPES`.
    terms : tuple of (ndarray (m, k), SisoTF)
        The gain matrices and their scalar transfer functions.
    derivative : ndarray (m, k)
        The gain of an ideal derivative ``K_d s`` (zero without one), u s/m.
    gains : dict
        The gains as designed (``kp``, ``ki``, ``kd`` matrices in u/m, u/(m s), u s/m,
        ``derivative_filter_hz``; or the transfer-function coefficients), for reports.
    """

    kind: str
    terms: tuple[tuple[np.ndarray, SisoTF], ...]
    derivative: np.ndarray
    gains: dict[str, Any] = field(default_factory=dict)

    _json_exclude = ("terms", "derivative")

    @property
    def shape(self) -> tuple[int, int]:
        """(m, k): control inputs by measured coordinates."""
        return tuple(self.derivative.shape)  # type: ignore[return-value]

    def response(self, s: np.ndarray) -> np.ndarray:
        """``C(s)`` at the frequencies ``s``, shape (n_s, m, k)."""
        s = np.atleast_1d(np.asarray(s, dtype=complex))
        out = s[:, None, None] * self.derivative[None].astype(complex)
        for G, c in self.terms:
            out = out + c(s)[:, None, None] * G[None]
        return out

    def element(self, a: int, b: int) -> tuple[np.ndarray, np.ndarray]:
        """Numerator and denominator of the scalar ``C[a, b](s)`` (one fraction)."""
        num, den = np.zeros(1), np.ones(1)
        for G, c in self.terms:
            if G[a, b]:
                num = np.polyadd(np.polymul(num, c.den), G[a, b] * np.polymul(c.num, den))
                den = np.polymul(den, c.den)
        if self.derivative[a, b]:
            num = np.polyadd(num, self.derivative[a, b] * np.polymul([1.0, 0.0], den))
        return num, den

    @property
    def proper(self) -> bool:
        """True without an ideal derivative."""
        return not np.any(self.derivative)

    def realize(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(A, B, C, D)`` of the proper part (the terms), input e (k), output u (m)."""
        m, k = self.shape
        blocks_A, blocks_B, blocks_C, D = [], [], [], np.zeros((m, k))
        for G, c in self.terms:
            a, b, cc, d = c.realize()
            D = D + G * d[0, 0]
            if c.order:
                blocks_A.append(np.kron(np.eye(k), a))
                blocks_B.append(np.kron(np.eye(k), b))
                blocks_C.append(G @ np.kron(np.eye(k), cc))
        n = sum(a.shape[0] for a in blocks_A)
        A = np.zeros((n, n))
        j = 0
        for a in blocks_A:
            A[j : j + a.shape[0], j : j + a.shape[0]] = a
            j += a.shape[0]
        B = np.vstack(blocks_B) if blocks_B else np.zeros((0, k))
        C = np.hstack(blocks_C) if blocks_C else np.zeros((m, 0))
        return A, B, C, D

    def discretize(self, period_s: float) -> DiscreteController:
        """The digital controller at the sampling period ``period_s`` (s): Tustin's rule
        (bilinear, ``s = 2/h (z - 1)/(z + 1)``) for the proper part, the backward
        difference ``K_d (e_k - e_{k-1}) / h`` for an ideal derivative."""
        from scipy.signal import cont2discrete

        h = check_positive(period_s, "period_s", "s", allow_none=False)
        A, B, C, D = self.realize()
        if A.shape[0]:
            Ad, Bd, Cd, Dd, _ = cont2discrete((A, B, C, D), h, method="bilinear")
        else:
            Ad, Bd, Cd, Dd = A, B, C, D
        return DiscreteController(
            np.asarray(Ad), np.asarray(Bd), np.asarray(Cd), np.asarray(Dd), self.derivative / h
        )


@dataclass(frozen=True, eq=False)
class DiscreteController:
    """``z+ = A z + B e``, ``u = C z + D e + K (e - e_prev)`` (e = -y_m at each sample)."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    difference: np.ndarray


def _gain(value: Any, param: str, m: int, k: int) -> np.ndarray:
    """A scalar (times the identity) or an (m, k) matrix, finite."""
    g = np.asarray(value, dtype=float)
    if g.ndim == 0:
        if m != k:
            raise ConfigError(
                f"a scalar {param} needs as many control inputs as coordinates "
                f"(got {m} inputs, {k} coordinates): give a {m} x {k} matrix",
                param=param,
            )
        g = float(g) * np.eye(k)
    if g.shape != (m, k) or not np.all(np.isfinite(g)):
        raise ConfigError(f"{param} must be finite, a scalar or {m} x {k}", param=param)
    return g


def _derivative_term(kd: np.ndarray, filter_hz: float | None) -> tuple[list, np.ndarray]:
    """The filtered derivative ``K_d s w_d / (s + w_d)`` as a term, or the ideal one."""
    if not np.any(kd):
        return [], np.zeros_like(kd)
    wd_hz = check_positive(filter_hz, "derivative_filter_hz", "Hz")
    if wd_hz is None:
        return [], kd
    wd = TWO_PI * wd_hz
    return [(kd, SisoTF(np.array([wd, 0.0]), np.array([1.0, wd])))], np.zeros_like(kd)


def pid(
    kp: Any,
    ki: Any = 0.0,
    kd: Any = 0.0,
    derivative_filter_hz: float | None = None,
    *,
    shape: tuple[int, int] = (1, 1),
    kind: str = "pid",
) -> Controller:
    """``C(s) = K_p + K_i / s + K_d s w_d / (s + w_d)`` (``w_d = 2 pi derivative_filter_hz``;
    an ideal derivative ``K_d s`` without a filter).

    Parameters
    ----------
    kp, ki, kd : float or array (m, k)
        u/m, u/(m s), u s/m (u in N for a bias linearization, A for a wiring matrix); a
        scalar acts on every axis alike.
    derivative_filter_hz : float, optional
        Hz.
    shape : (m, k)
        Control inputs and coordinates.
    """
    m, k = shape
    Kp, Ki, Kd = _gain(kp, "kp", m, k), _gain(ki, "ki", m, k), _gain(kd, "kd", m, k)
    terms: list = [(Kp, ONE)]
    if np.any(Ki):
        terms.append((Ki, SisoTF(np.ones(1), np.array([1.0, 0.0]))))
    dterms, ideal = _derivative_term(Kd, derivative_filter_hz)
    gains = {
        "kp": Kp,
        "ki": Ki,
        "kd": Kd,
        "derivative_filter_hz": None
        if derivative_filter_hz is None
        else float(derivative_filter_hz),
    }
    return Controller(kind, tuple(terms + dterms), ideal, gains)


def transfer_function(
    numerator: Sequence[float], denominator: Sequence[float], *, shape: tuple[int, int] = (1, 1)
) -> Controller:
    """``C(s) = num(s) / den(s)`` on every axis (coefficients in descending powers of s,
    u/m). A numerator one degree above the denominator is split into ``K_d s`` plus a proper
    part."""
    m, k = shape
    if m != k:
        raise ConfigError(
            f"a transfer-function controller acts on every axis alike: it needs as many "
            f"control inputs as coordinates (got {m} and {k})",
            param="numerator",
        )
    num = np.asarray(numerator, dtype=float)
    den = np.asarray(denominator, dtype=float)
    for arr, name in ((num, "numerator"), (den, "denominator")):
        if arr.ndim != 1 or arr.size == 0 or not np.all(np.isfinite(arr)):
            raise ConfigError(f"{name} must be a list of finite coefficients", param=name)
    den_t = np.trim_zeros(den, "f")
    num_t = np.trim_zeros(num, "f")
    if den_t.size == 0:
        raise ConfigError("denominator must not be zero", param="denominator")
    if num_t.size == 0:
        raise ConfigError("numerator must not be zero", param="numerator")
    excess = num_t.size - den_t.size
    if excess > 1:
        raise ConfigError(
            f"the controller is improper by {excess} degrees: at most one (an ideal "
            "derivative) is accepted",
            param="numerator",
        )
    ideal = np.zeros((k, k))
    rest = num_t
    if excess == 1:
        q, r = np.polydiv(num_t, den_t)  # num/den = q[0] s + q[1] + r/den
        ideal = q[0] * np.eye(k)
        rest = np.polyadd(q[1] * den_t, r)
    gains = {"numerator": num.tolist(), "denominator": den.tolist()}
    return Controller("transfer-function", ((np.eye(k), SisoTF(rest, den_t)),), ideal, gains)


def tuned_pd(
    plant: RigidMass,
    stiffness: float,
    damping: float,
    *,
    ki: Any = 0.0,
    derivative_filter_hz: float | None = None,
) -> Controller:
    """The PD (PID with ``ki``) that gives the rigid mass a target dynamic stiffness and
    damping with an ideal amplifier and sensor: ``K_i K_p - K_x = k_t I`` and
    ``K_i K_d = c_t I``, i.e. ``K_p = K_i^+ (k_t I + K_x)``, ``K_d = K_i^+ c_t``.

    Parameters
    ----------
    stiffness : float
        N/m, the net closed-loop stiffness ``k_t`` (> 0).
    damping : float
        N s/m, ``c_t`` (> 0).
    """
    kt = check_positive(stiffness, "stiffness", "N/m", allow_none=False)
    ct = check_positive(damping, "damping", "N s/m", allow_none=False)
    pinv = np.linalg.pinv(plant.gain)
    Kp = pinv @ (kt * np.eye(plant.k) + plant.stiffness)
    Kd = pinv @ (ct * np.eye(plant.k))
    c = pid(Kp, ki, Kd, derivative_filter_hz, shape=(plant.m, plant.k), kind="tune")
    return Controller(c.kind, c.terms, c.derivative, dict(c.gains, stiffness=kt, damping=ct))


def lqr_pd(
    plant: RigidMass,
    position: float,
    velocity: float,
    control: float,
    *,
    ki: Any = 0.0,
    derivative_filter_hz: float | None = None,
) -> Controller:
    """LQR state feedback ``u = -K (x, dx/dt)`` of the rigid mass with Bryson's weights
    ``Q = diag(I / x_max^2, I / v_max^2)``, ``R = I / u_max^2`` (minimizing
    ``int x'Q x + u'R u dt``), implemented on the measured displacement as
    ``K_p = K[:, :k]`` and ``K_d = K[:, k:]`` (a filtered derivative with
    ``derivative_filter_hz``).

    Parameters
    ----------
    position, velocity, control : float
        x_max (m), v_max (m/s), u_max (N or A): the sizes Bryson's rule weighs against.
    """
    from magsus.dynamics.control import lqr

    x0 = check_positive(position, "lqr_position", "m", allow_none=False)
    v0 = check_positive(velocity, "lqr_velocity", "m/s", allow_none=False)
    u0 = check_positive(control, "lqr_control", "unit of u", allow_none=False)
    A, B = plant.matrices()
    k = plant.k
    Q = np.diag(np.r_[np.full(k, 1.0 / x0**2), np.full(k, 1.0 / v0**2)])
    R = np.eye(plant.m) / u0**2
    K, _ = lqr(A, B, Q, R)
    c = pid(K[:, :k], ki, K[:, k:], derivative_filter_hz, shape=(plant.m, k), kind="lqr")
    gains = dict(c.gains, lqr_position=x0, lqr_velocity=v0, lqr_control=u0, K=K)
    return Controller(c.kind, c.terms, c.derivative, gains)
