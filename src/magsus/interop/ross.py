"""ROSS bearing elements from a magsus bearing and a controller (optional extra
``magsus[ross]``).

ROSS (``ross-rotordynamics``) models an active magnetic bearing as a
``ross.MagneticBearingElement`` built from one symmetric opposed pair of horseshoes per axis
(gap g0, bias i0, pole area ag, turns per horseshoe nw, pole half-angle alpha; Schweitzer &
Maslen p. 343) and a controller. magsus has the force matrices of any pole layout, so
:func:`to_ross` gives

* for that layout (eight poles at +-alpha about +x, +y, -x, -y, equal poles, each horseshoe
  biased N/S and driven differentially per axis): a ``MagneticBearingElement`` whose
  parameters reproduce our current gain exactly (ROSS's ``k_i = mu0 nw^2 ag i0 cos(alpha) /
  g0^2``). Its ``k_s = -mu0 nw^2 ag i0^2 cos(alpha) / g0^3`` differs from our position
  stiffness by the factor ``cos(alpha)``: in the shared-back-iron model the gap of a pole at
  alpha changes by ``x cos(alpha)`` (not x), and the poles of the other axis' horseshoes, at
  different gaps when the rotor moves, add ``sin^2(alpha)`` to the ``cos^2(alpha)`` of the own
  axis, so ``K_x = mu0 nw^2 ag i0^2 / g0^3 = -k_s / cos(alpha)`` (docs/interop.md);
* for any other bearing: a ``ross.BearingElement`` with frequency-dependent coefficients from
  the operating point and the controller ``C(s)`` (A per m, the same on every axis, the
  sensor and amplifier ideal): the force is ``F = K_x x + K_i u`` with ``u = -C(s) x``, so the
  bearing's dynamic stiffness (ROSS's sign, ``F = -(k + j w c) x``) is
  ``k(w) = Re(K_i C(jw)) - K_x`` and ``c(w) = Im(K_i C(jw)) / w``.
"""

from __future__ import annotations

import contextlib
import os
import sys
from typing import Any

import numpy as np

from magsus.constants import MU0
from magsus.errors import ConfigError

DEFAULT_FREQUENCIES = np.logspace(0, 4, 50)
"""Frequencies of the coefficients, rad/s (ROSS's default range)."""


@contextlib.contextmanager
def _quiet():
    """Silence file descriptors 1 and 2 (a dependency of ROSS prints from C at import)."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 1)
        os.dup2(null, 2)
        yield
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, null):
            os.close(fd)


def import_ross():
    """``import ross`` with its start-up chatter (REFPROP notices of a dependency) silenced;
    a ConfigError naming the extra when it is not installed."""
    try:
        with _quiet():
            import ross
    except ImportError as exc:
        raise ConfigError(f"ROSS is not installed ({exc}): pip install 'magsus[ross]'") from None
    return ross


def _operating_point(result: Any):
    op = getattr(result, "operating_point", result)
    if op is None or not hasattr(op, "position_stiffness_N_per_m"):
        raise ConfigError(
            "to_ross needs a bearing analysis with an operating point (the "
            "[operating_point] table or its keywords)",
            param="result",
        )
    if op.units != "SI":
        raise ConfigError("to_ross needs an SI bearing (ROSS works in SI units)", param="result")
    if op.position_stiffness_N_per_m.shape != (2, 2):
        raise ConfigError("to_ross needs a radial bearing (directions x and y)", param="result")
    return op


def ross_parameters(bearing, op) -> dict[str, float] | None:
    """``g0, i0, ag, nw, alpha`` when the bearing is ROSS's magnet (module docstring) with a
    differential wiring, else None."""
    c = bearing.circuit
    ang = np.sort(np.mod(np.asarray(bearing.angles_deg, float), 360.0))
    if bearing.n != 8 or op.wiring != "matrix" or op.W.shape[1] != 2:
        return None
    alpha = float(np.mod(ang[0], 90.0))
    alpha = min(alpha, 90.0 - alpha)
    want = np.sort(
        np.mod(
            np.r_[[a + alpha for a in (0, 90, 180, 270)], [a - alpha for a in (0, 90, 180, 270)]],
            360.0,
        )
    )
    equal = all(
        np.ptp(np.asarray(getattr(c, k), float)) <= 1e-12 * np.max(getattr(c, k))
        for k in ("area", "gap", "turns")
    )
    i0 = np.abs(op.bias_currents_A)
    if not (
        alpha > 0 and np.allclose(ang, want, atol=1e-9) and equal and np.ptp(i0) <= 1e-12 * i0.max()
    ):
        return None
    p = {
        "g0": float(c.gap[0]),
        "i0": float(i0[0]),
        "ag": float(c.area[0]),
        "nw": 2.0 * float(c.turns[0]),
        "alpha": float(np.deg2rad(alpha)),
    }
    ki = MU0 * p["nw"] ** 2 * p["ag"] * p["i0"] * np.cos(p["alpha"]) / p["g0"] ** 2
    gain = op.current_gain_N_per_A
    if not np.allclose(gain, ki * np.eye(2), rtol=1e-9, atol=1e-9 * ki):
        return None  # not driven differentially per axis
    return p


def bearing_coefficients(op, controller, frequencies) -> dict[str, np.ndarray]:
    """``kxx, kxy, kyx, kyy`` (N/m) and ``cxx, cxy, cyx, cyy`` (N s/m) at ``frequencies``
    (rad/s) of the operating point ``op`` under ``u = -C(s) x`` (module docstring).
    ``controller(s)`` gives one value per frequency (the same on every axis) or a matrix
    ``(n_w, m, 2)`` per frequency (e.g. amplifier, controller and sensor together:
    :meth:`magsus.dynamics.loop.Loop.feedback_response`)."""
    w = np.asarray(frequencies, dtype=float)
    if w.ndim != 1 or not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise ConfigError(
            "frequencies must be positive angular frequencies, rad/s", param="frequencies"
        )
    Kx, Ki = op.position_stiffness_N_per_m, op.current_gain_N_per_A
    if Ki.shape[1] != 2:
        raise ConfigError(
            "a bearing element needs one control input per axis (a wiring with "
            "two columns, or the bias linearization)",
            param="result",
        )
    C = np.asarray(controller(1j * w), dtype=complex)
    if C.ndim == 3:  # a matrix C(jw) per frequency, (n_w, m, 2): u = -C x
        G = np.einsum("jm,wmk->wjk", Ki, C)
    else:  # the same C(jw) on every axis
        G = Ki[None, :, :] * C.reshape(-1)[:, None, None]  # K_i C(jw), (n_w,2,2)
    k = G.real - Kx[None]
    c = G.imag / w[:, None, None]
    out = {}
    for a, i in (("x", 0), ("y", 1)):
        for b, j in (("x", 0), ("y", 1)):
            out[f"k{a}{b}"] = k[:, i, j]
            out[f"c{a}{b}"] = c[:, i, j]
    return out


def to_ross(result: Any, n: int, controller: Any, *, frequencies=None, **element: Any):
    """A ROSS bearing element at node ``n`` for a magsus bearing with an operating point.

    Parameters
    ----------
    result : BearingAnalysis or OperatingPoint
        An SI radial bearing with its operating point (:func:`magsus.analyze`).
    n : int
        The ROSS shaft node of the bearing.
    controller : control.TransferFunction
        ``C(s)``, A per m (or N per m with the bias-linearization wiring), the same on both
        axes; the sensor and the amplifier are taken as ideal.
    frequencies : array, optional
        rad/s (default :data:`DEFAULT_FREQUENCIES`).
    **element
        Passed to the ROSS element (``tag``, ``scale_factor``, ...).
    """
    ross = import_ross()
    op = _operating_point(result)
    w = DEFAULT_FREQUENCIES if frequencies is None else np.asarray(frequencies, float)
    circuit = getattr(result, "circuit", None)
    params = None
    if circuit is not None:
        from magsus.systems.radial_bearing.model import RadialBearing

        params = ross_parameters(RadialBearing(circuit), op)
    if params is not None:
        return ross.MagneticBearingElement(
            n=n,
            frequency=list(w),
            controller_transfer_function=controller,
            sensors_axis_rotation=0.0,
            **params,
            **element,
        )
    co = bearing_coefficients(op, controller, w)
    return ross.BearingElement(n=n, frequency=w, **co, **element)
