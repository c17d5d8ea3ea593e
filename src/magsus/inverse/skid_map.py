"""The no-skid solution over a grid of rotated directions (Meeker 1996, Figures 10.3, 10.4):
the current norm and the worst coil current as the force direction (Figure 10.3) or the seed
orientation (Figure 10.4) turns by ``(eps1, eps2)`` of eqs 10.20-10.21.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from magsus.errors import ConfigError
from magsus.inverse.skid import (
    DEFAULT_RANK_RTOL,
    _check_BD,
    _check_gamma,
    g_det,
    g_matrix,
    no_skid_batch,
    skid_direction,
    unit_vectors,
)
from magsus.results import Serializable


@dataclass(frozen=True)
class SkidMap(Serializable):
    """``i'i`` and the worst coil current over a grid of skid angles (Figures 10.3, 10.4)."""

    eps1_deg: np.ndarray  # (m,)
    eps2_deg: np.ndarray  # (m,)
    norm: np.ndarray  # (m, m) 2-norm of currents, A/N (inf where no aligned solution)
    worst: np.ndarray  # (m, m) max |i_k|, A/N
    status: np.ndarray  # (m, m) status string (:data:`STATUSES`)
    sigma_ratio: np.ndarray  # (m, m)
    det: np.ndarray  # (m, m) det G (eq 10.9, SI rows): its zero set is the singular
    #                          set (six coils; NaN for more, see :func:`g_det`)


def skid_map(
    B: np.ndarray,
    D: np.ndarray,
    gamma: float,
    f_d: np.ndarray,
    extent_deg: float,
    n: int = 81,
    rotate: str = "field",
    alpha_min: float = 0.0,
    rank_rtol: float = DEFAULT_RANK_RTOL,
) -> SkidMap:
    """Current norm on a square grid of ``(eps1, eps2)`` in ``[-extent, extent]`` degrees.

    ``rotate="field"``: force fixed, seed orientation rotated (eq 10.23; Figure 10.4).
    ``rotate="force"``: the no-skid force direction itself rotated (Figure 10.3).
    """
    B, D = _check_BD(B, D)
    f = unit_vectors(f_d, "force direction")
    e = np.radians(np.linspace(-extent_deg, extent_deg, n))
    E1, E2 = np.meshgrid(e, e, indexing="ij")
    fh = skid_direction(f, E1, E2)
    if rotate == "field":
        r = no_skid_batch(B, D, gamma, f, fhat=fh, alpha_min=alpha_min, rank_rtol=rank_rtol)
    elif rotate == "force":
        r = no_skid_batch(B, D, gamma, fh, alpha_min=alpha_min, rank_rtol=rank_rtol)
    else:
        raise ConfigError(f"rotate must be 'field' or 'force', got {rotate!r}")
    G = g_matrix(np.broadcast_to(B, (n, n) + B.shape), D, _check_gamma(gamma), fh)
    # (the seed is held along -fh in both cases)
    return SkidMap(
        np.degrees(e), np.degrees(e), np.sqrt(r.cost), r.worst, r.status, r.sigma_ratio, g_det(G)
    )
