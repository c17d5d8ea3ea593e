"""Decoupling ring of a radial bearing with independently wound poles (Meeker 1996, App. B.2).

Every coil circuit also winds N_p turns around a slotted, gapped ring. The ring adds the
self-inductance l_p to the (1..1) current vector only (eq. B.12), cancelling the negative
mutual inductances of the bearing so that the coil circuits decouple (eq. B.13). The ring
flux density is (N_p mu0 / g_p) 1'i (eq. B.16), non-dimensionally (N_p/N)(g_o/g_p) 1'i
(eq. B.17); it must not saturate at the worst-case fault current

    i_max = max over failure maps, max over Theta of 1'W[i_o; f cos/i_o; f sin/i_o]  (B.18)

at the saturation load f = f_max with the optimal bias. Given the ring gap g_p, eqs. B.15 and
B.20 give N_p = N g_p / (g_o i_max) (B.21) and a_p = a i_max^2 g_o / (n g_p) (B.22).

Units: non-dimensional currents (eq. A.2); the design returns ratios N_p/N, a_p/a, g_p/g_o
and l_p in units of a mu0 N^2 / g_o.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from magsus.errors import ConfigError
from magsus.inverse.capacity import load_capacity
from magsus.results import Serializable

__all__ = [
    "ring_current",
    "RingDesign",
    "ring_design",
    "decoupled_inductance",
    "catalogue_ring_current",
]


def ring_current(stator, W: np.ndarray) -> float:
    """Worst-case ring current 1'i over force directions at the saturation load (eq. B.18).

    With the optimal bias ratio zeta of W (eq. 8.23) and f = f_max, i = sqrt(f_max) W
    [zeta; cos/zeta; sin/zeta], so max_Theta |1'i| = sqrt(f_max) (zeta |1'W_b| +
    |(1'W_x, 1'W_y)| / zeta) -- independent of the scale freedom of W. Non-dimensional
    current (eq. A.2).
    """
    W = np.asarray(W, dtype=float)
    lc = load_capacity(stator, W)
    s = W.sum(axis=0)
    return float(np.sqrt(lc.f_max) * (lc.zeta * abs(s[0]) + np.hypot(s[1], s[2]) / lc.zeta))


@dataclass(frozen=True)
class RingDesign(Serializable):
    """Ring dimensions for a chosen ring gap (eqs. B.12, B.15, B.20-B.22).

    Attributes
    ----------
    i_max : float
        Worst-case non-dimensional ring current 1'i (eq. B.18).
    gap_ratio : float
        g_p / g_o (chosen).
    turns_ratio : float
        N_p / N (eq. B.21).
    area_ratio : float
        a_p / a (eq. B.22).
    l_p : float
        Ring self-inductance per circuit in units of a mu0 N^2 / g_o: 1/n (eq. B.12).
    """

    i_max: float
    gap_ratio: float
    turns_ratio: float
    area_ratio: float
    l_p: float
    n: int

    def ring_flux(self, i_sum: float | np.ndarray) -> np.ndarray:
        """Non-dimensional ring flux density (N_p/N)(g_o/g_p) 1'i (eq. B.17)."""
        return self.turns_ratio / self.gap_ratio * np.asarray(i_sum, dtype=float)


def ring_design(i_max: float, gap_ratio: float, n: int) -> RingDesign:
    """N_p, a_p for a ring gap g_p (eqs. B.21-B.22); l_p of eq. B.12.

    Parameters
    ----------
    i_max : float
        Worst-case ring current (non-dimensional, eq. B.18), > 0.
    gap_ratio : float
        g_p / g_o, > 0.
    n : int
        Number of coil circuits.
    """
    if not (np.isfinite(i_max) and i_max > 0):
        raise ConfigError(
            "i_max must be positive: a ring-free W (1'W = 0) needs no ring flux capacity (App. B.2)"
        )
    if not (np.isfinite(gap_ratio) and gap_ratio > 0):
        raise ConfigError("the ring gap ratio g_p/g_o must be positive")
    if n < 2:
        raise ConfigError("the ring needs at least 2 coil circuits")
    Np = gap_ratio / i_max  # eq. B.21
    ap = i_max**2 / (n * gap_ratio)  # eq. B.22
    return RingDesign(float(i_max), float(gap_ratio), float(Np), float(ap), 1.0 / n, int(n))


def decoupled_inductance(L: np.ndarray, l_p: float) -> np.ndarray:
    """Bearing inductance plus the ring's l_p 11' (eqs. B.11-B.13): diagonal when decoupled."""
    L = np.asarray(L, dtype=float)
    return L + l_p * np.ones_like(L)


def catalogue_ring_current(
    stator, maps: Iterable[tuple[str, np.ndarray]], exclude_failed: Iterable[int] = ()
) -> tuple[float, str]:
    """max over failure maps of :func:`ring_current` (eq. B.18) and the map reaching it.

    ``maps`` yields (active string, W); maps whose number of failed coils is in
    ``exclude_failed`` are skipped (App. B.2 also quotes i_max without the one-coil case).
    """
    skip = set(exclude_failed)
    best, where = 0.0, ""
    for act, W in maps:
        if act.count("0") in skip:
            continue
        i = ring_current(stator, W)
        if i > best and i > 1e-12:  # round-off of a zero ring current names no map
            best, where = i, act
    return best, where
