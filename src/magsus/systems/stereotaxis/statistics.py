"""Helmet statistics (beyond the text; Meeker 1996 ch 11 on helmets with more coils): how often a
helmet is singular or ill-conditioned for no-skid control, and the distribution of current per
newton, over random (point, direction) samples of its operating region.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from magsus.errors import ConfigError
from magsus.inverse import skid as st
from magsus.inverse.unlimited_skid import unlimited_skid_batch
from magsus.results import Serializable
from magsus.systems.stereotaxis.model import dipole_matrices
from magsus.systems.stereotaxis.schema import MSSSystem, _builtin

# ----------------------------------------------------------------------------------------
# helmet statistics (beyond the text: Meeker 1996 ch 11 on helmets with more coils)
# ----------------------------------------------------------------------------------------

#: sigma_min/sigma_max of G below which a no-skid case counts as ill-conditioned
ILL_CONDITIONED_RATIO = 1e-3


@dataclass(frozen=True)
class HelmetStats(Serializable):
    """No-skid and unlimited-skid behaviour of a helmet over random operating points.

    ``samples`` (point, direction) pairs uniform in the operating region and on the sphere;
    unlimited skid on the first ``unlimited_samples`` of them.  Norms are ``|i|`` per newton
    (A/N); percentiles ``(50, 90, 99)``.
    """

    name: str
    n_coils: int
    total_turns: float
    samples: int
    no_aligned_fraction: float
    ill_conditioned_fraction: float
    min_sigma_ratio: float
    no_skid_norm_pct: tuple[float, float, float]
    no_skid_worst_pct: tuple[float, float, float]
    unlimited_samples: int
    unlimited_norm_pct: tuple[float, float, float]
    no_skid_norms: np.ndarray
    unlimited_norms: np.ndarray


def random_cases(system: MSSSystem, n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """``n`` seed positions uniform in the operating region (m) and force directions uniform
    on the sphere, reproducible from ``seed``."""
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ConfigError(f"the number of samples must be a positive integer, got {n!r}")
    rng = np.random.default_rng(seed)
    r = system.region
    lo = np.array([r.x[0], r.y[0], r.z[0]])
    hi = np.array([r.x[1], r.y[1], r.z[1]])
    P = lo + (hi - lo) * rng.random((n, 3))
    F = rng.normal(size=(n, 3))
    return P, F / np.linalg.norm(F, axis=1, keepdims=True)


def helmet_statistics(
    system: MSSSystem | None = None,
    samples: int = 4000,
    unlimited_samples: int = 500,
    n_starts: int = 8,
    seed: int = 0,
) -> HelmetStats:
    """How well a helmet steers the seed over its whole operating region.

    No-skid currents (eqs 10.8-10.16; the minimum-norm solution for more than six coils) for
    ``samples`` random (point, direction) pairs (:func:`random_cases`): the fraction with no
    properly aligned solution, the fraction with ``sigma_min/sigma_max`` of G below
    :data:`ILL_CONDITIONED_RATIO`, and percentiles of ``|i|`` and of the worst coil current
    per newton; unlimited-skid ``|i|`` (eqs 10.1-10.4, Newton from ``n_starts`` starts) on the
    first ``unlimited_samples``.  Meeker (1996) ch 11 expects more coils to remove the
    symmetry singularities of the six-coil MSS; this measures it.
    """
    system = system or _builtin()
    if isinstance(samples, bool) or not isinstance(samples, int | np.integer) or samples < 1:
        raise ConfigError(f"the number of samples must be a positive integer, got {samples!r}")
    if (
        isinstance(unlimited_samples, bool)
        or not isinstance(unlimited_samples, int | np.integer)
        or not 0 <= unlimited_samples <= samples
    ):
        raise ConfigError(
            f"unlimited_samples must be an integer in [0, samples], got {unlimited_samples!r}"
        )
    P, F = random_cases(system, samples, seed)
    B, D = dipole_matrices(system, P)
    r = st.no_skid_batch(B, D, system.seed_moment, F, alpha_min=system.alpha_min)
    norm = np.sqrt(r.cost)
    ok = r.status != st.STATUS_NONE
    pct = (50, 90, 99)

    def _pct(v: np.ndarray) -> tuple[float, float, float]:
        v = v[np.isfinite(v)]
        return tuple(float(x) for x in np.percentile(v, pct)) if v.size else (np.inf,) * 3

    if unlimited_samples:
        u = unlimited_skid_batch(
            B[:unlimited_samples],
            D[:unlimited_samples],
            system.seed_moment,
            F[:unlimited_samples],
            n_starts=n_starts,
            seed=seed,
        )
        un = np.where(np.isfinite(u["cost"]), np.sqrt(u["cost"]), np.inf)
    else:
        un = np.zeros(0)
    return HelmetStats(
        name=system.name,
        n_coils=system.n_coils,
        total_turns=float(system.turns.sum()),
        samples=int(samples),
        no_aligned_fraction=float(np.mean(~ok)),
        ill_conditioned_fraction=float(np.mean(r.sigma_ratio < ILL_CONDITIONED_RATIO)),
        min_sigma_ratio=float(r.sigma_ratio.min()),
        no_skid_norm_pct=_pct(norm),
        no_skid_worst_pct=_pct(r.worst),
        unlimited_samples=int(unlimited_samples),
        unlimited_norm_pct=_pct(un),
        no_skid_norms=norm,
        unlimited_norms=un,
    )
