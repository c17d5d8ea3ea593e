"""The electromagnet as a magnetic circuit (Hebbale & Taylor, Appendix A) and its voltage
equation (eqs 2 and 21).

The circuit is a horseshoe core (path L1, mu_r1) closed by the rotor (path L2, mu_r2) through
two air gaps of length ``gap`` each; fringing and leakage are neglected and B is uniform over
the pole area A. With ``alpha = mu0 N^2 A`` (eq 15) and ``beta = L1/mu_r1 + L2/mu_r2``
(nomenclature), the reluctance is ``(2 gap + beta) / (mu0 A)``.

All functions broadcast over numpy arrays; SI units (m, A, V, ohm, H, T, Wb, N).
"""

from __future__ import annotations

import numpy as np

from magsus.constants import MU0


def circuit_constants(
    turns: float,
    area: float,
    core_path: float,
    core_mur: float,
    rotor_path: float,
    rotor_mur: float,
) -> tuple[float, float]:
    """System constants ``alpha = mu0 N^2 A`` (H m, eq 15) and
    ``beta = L1/mu_r1 + L2/mu_r2`` (m, nomenclature)."""
    return MU0 * turns**2 * area, core_path / core_mur + rotor_path / rotor_mur


def force(gap, current, alpha: float, beta: float):
    """Attractive force of one magnet, N (App. A eq A.1):
    ``F = alpha I^2 / (2 gap + beta)^2``."""
    return alpha * np.asarray(current) ** 2 / (2 * np.asarray(gap) + beta) ** 2


def flux(gap, current, turns: float, area: float, beta: float):
    """Total flux, Wb (eq A.2): ``phi = mu0 N I A / (2 gap + beta)``."""
    return MU0 * turns * np.asarray(current) * area / (2 * np.asarray(gap) + beta)


def flux_density(gap, current, turns: float, beta: float):
    """Gap flux density, T (eq A.3): ``B = mu0 N I / (2 gap + beta)``."""
    return MU0 * turns * np.asarray(current) / (2 * np.asarray(gap) + beta)


def flux_linkage(gap, current, alpha: float, beta: float):
    """Flux linkage, Wb-turn (eq A.4): ``lambda = alpha I / (2 gap + beta)``."""
    return alpha * np.asarray(current) / (2 * np.asarray(gap) + beta)


def inductance(gap, alpha: float, beta: float):
    """Inductance, H (eq A.5): ``L = alpha / (2 gap + beta)``."""
    return alpha / (2 * np.asarray(gap) + beta)


def current_rate(voltage, current, gap, gap_rate, resistance: float, alpha: float, beta: float):
    """dI/dt from the voltage balance ``E = I R + d(lambda)/dt`` (eqs 2, 21), A/s.

    With ``lambda = L(gap) I`` and ``dL/dgap = -2 alpha / (2 gap + beta)^2``::

        dI/dt = (2 gap + beta)/alpha (E - R I) + 2 I gap_rate / (2 gap + beta)

    For a magnet whose gap is ``Delta - y cos(theta)`` the gap rate is
    ``-ydot cos(theta)`` and this is eq 21 exactly (the printed "2 y I cos(theta)" is
    ``2 ydot I cos(theta)``: the dot was lost in extraction). The motion-induced term is the
    back emf ``I dL/dt``.
    """
    h = 2 * np.asarray(gap) + beta
    return (
        h / alpha * (np.asarray(voltage) - resistance * np.asarray(current))
        + 2 * np.asarray(current) * np.asarray(gap_rate) / h
    )


def equilibrium_gap(
    voltage: float, resistance: float, weight: float, alpha: float, beta: float
) -> float:
    """Gap at which the magnet at current ``E0/R`` carries ``weight`` (eq 16), m:
    ``x0 = (E0/R sqrt(alpha / (M g)) - beta) / 2``."""
    return 0.5 * (voltage / resistance * np.sqrt(alpha / weight) - beta)
