"""The standard analysis of a stereotaxis helmet (Meeker 1996 section 10.2), in SI.

With a ``point`` (m) and a force ``direction``, :func:`analyze` gives the coil currents per
newton that pull the seed there (:class:`~magsus.inverse.skid.SkidSolution`, in the skid mode
asked for); without, the helmet statistics over its operating region
(:class:`~magsus.systems.stereotaxis.statistics.HelmetStats`: singular and ill-conditioned
fractions, current per newton quantiles).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from magsus.errors import ConfigError
from magsus.systems.stereotaxis.model import solve
from magsus.systems.stereotaxis.schema import MSSSystem
from magsus.systems.stereotaxis.statistics import helmet_statistics


def analyze(
    system: MSSSystem,
    point: Any = None,
    direction: Any = None,
    skid: str = "none",
    samples: int = 4000,
    seed: int = 0,
    **options: Any,
):
    """Currents per newton at ``point`` (m) along ``direction`` (normalized to 1 N) in skid
    mode ``skid`` ("none", "limited:ANGLE" in degrees, "unlimited"); or, without a point, the
    statistics of ``samples`` random (point, direction) pairs of the helmet's region."""
    if point is None and direction is None:
        options.setdefault("unlimited_samples", min(500, samples))
        return helmet_statistics(system, samples=samples, seed=seed, **options)
    if point is None or direction is None:
        raise ConfigError(
            "give both point (m) and direction, or neither (the statistics over the region)",
            param=("point", "direction"),
        )
    p = np.asarray(point, dtype=float).reshape(-1)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ConfigError("point must be 3 finite coordinates, m", param="point")
    return solve(100.0 * p, direction, skid, system=system, **options)
