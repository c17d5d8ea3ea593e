"""Coil currents that steer a dipole seed: the shared frame and no skid (Meeker 1996, ch 10).

The seed of the Magnetic Stereotaxis System (MSS) is a point dipole of moment magnitude
``gamma`` (A m^2) that turns freely to align with the applied flux density ``b`` (its only
stable orientation is ``m = gamma b/|b|``, eq 4.10).  With ``B[p]`` the 3 x n matrix of flux
density per unit coil current (T/A) and ``D_j[p] = dB/dx_j`` (T/(A m), eq 4.7) the force on
the seed is ``f_j = m' D_j i`` (eq 4.8).

Everything here is pure linear algebra on ``B`` and ``D`` arrays (no field code), vectorized
over any leading batch dimensions.  The three skid modes live in three modules:

* this module -- what the modes share (input checks, the matrix ``G`` of eqs 10.9 and 10.23,
  the skid frame of eqs 10.18-10.21, the result :class:`SkidSolution` and its statuses) and
  no skid, :func:`no_skid_batch` / :func:`no_skid` -- eqs 10.5-10.16: ``G i = d[alpha]`` with
  ``alpha = max(alpha_opt, alpha_min)``; singular ``G`` is detected by SVD with a relative rank
  tolerance and handled by the rank-deficient route of eqs 10.15-10.16; :func:`skid_map`, the
  no-skid solution over a grid of rotated directions (Figures 10.3, 10.4);
* :mod:`magsus.inverse.limited_skid` -- eqs 10.17-10.24: the cheapest (``i'i``) seed
  orientation inside a skid cone, by a fine grid over ``(eps1, eps2)`` refined by a local
  optimizer;
* :mod:`magsus.inverse.unlimited_skid` -- eqs 10.1-10.4: the global minimum of ``iota'iota``
  subject to ``iota' M_j iota = f_j`` over its local minima, by vectorized Newton-Raphson from
  many starts, and an independent check over the seed orientation on the unit sphere.

Conventions (those that reproduce Tables 10.3-10.5): currents are amperes per newton of
force (the force direction ``f_d`` is normalised to 1 N); ``alpha`` is the field magnitude in
tesla per newton, ``b = -alpha f_hat``; in the no- and limited-skid cases the dipole is held
anti-parallel to (a slightly rotated) force direction.

The dipole formulas (eqs 4.7-4.16) are those of the dipole actuator, implemented once and
vectorized in :mod:`magsus.actuators.dipole` and re-exported here under the names this module
has always used: :func:`force_rows` (eq 10.7), :func:`dipole_M` (eq 4.15), :func:`seed_force`
(= ``dipole.aligned_force``, eq 4.12) and :func:`physical_current` (eq 4.13, corrected).

Length: the shared frame, the statuses and the no-skid solver with its two routes (full
rank, eqs 10.10-10.14; rank deficient, eqs 10.15-10.16) stay together: the limited and
unlimited modes (their own modules) build on all of them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magsus.actuators.dipole import aligned_force as seed_force  # noqa: F401 (re-exported)
from magsus.actuators.dipole import dipole_M, force_rows, physical_current  # noqa: F401 (re-exp.)
from magsus.errors import ConfigError
from magsus.results import Result, Serializable
from magsus.validate import positive, real_array

STATUS_OK = "ok"
STATUS_SINGULAR = "singular-realigned"
STATUS_NONE = "no-aligned-solution"
STATUS_UNHELD = "unheld"
STATUSES = (STATUS_OK, STATUS_SINGULAR, STATUS_NONE, STATUS_UNHELD)
"""The status strings of :class:`SkidSolution` and :class:`NoSkidBatch` (which holds them,
one per case)."""

_STATUS_MEANING = {
    STATUS_OK: "G (eq 10.9) is nonsingular, or the unlimited-skid minimum was found",
    STATUS_SINGULAR: "G is rank deficient but d[alpha] lies in its range with alpha >= 0: the "
    "minimum-norm currents of eq 10.16 are used",
    STATUS_NONE: "G is rank deficient and no alpha > 0 makes d[alpha] realizable: no properly "
    "aligned solution exists (currents NaN)",
    STATUS_UNHELD: "the currents give the force with the seed in the assumed orientation, but "
    "the field at the seed is below HOLD_FRACTION of its scale: nothing holds "
    "the seed in that orientation (give alpha_min > 0)",
}

HOLD_FRACTION = 1e-3
"""A solution holds the seed when its field per newton ``alpha`` (T/N) is at least this
fraction of the field scale ``sigma_max(B) |i|`` (the largest field the same current vector
could make at the seed, T/N), or at least a positive ``alpha_min`` the caller asked for; below
both the status is "unheld". Both sides scale alike with the units of the coils and of the
seed, so the verdict does not depend on them."""

DEFAULT_ALPHA_MIN = 0.1
"""alpha_min of a helmet file that gives none, T/N: the seed is held by at least 0.1 T per
newton of force (the dissertation uses 0, which leaves the seed unheld where alpha_opt <= 0;
the built-in mss.toml keeps 0 to reproduce its tables)."""

DEFAULT_RANK_RTOL = 1e-4
"""Relative rank tolerance for ``G`` (eq 10.9) after its force rows (N/A) and field rows (T/A)
are each scaled to unit norm, so that the decision depends neither on units nor on the seed
moment: singular values below ``DEFAULT_RANK_RTOL * sigma_max`` count as zero.  Exact symmetry
singularities (example 1.5) give ratios near 1e-17; example 1.6, whose direction is printed to
three digits only, lies within 6e-5 of the singular set; example 1.1, a genuine but expensive
solution, has 6.5e-3.  Within the tolerance a solution through ``G^-1`` would be dominated by
the rounding of the input."""


UNIFORM_TOL = 1e-10
"""|u'[f;0]| and |u'[0;f]| below this fraction of |[f;0]| and |[0;f]| (u a unit left null
vector of the row-scaled G) count as zero: the output d[alpha] is then realizable for every
alpha (symmetry singularity, example 1.5)."""


# ----------------------------------------------------------------------------------------
# input checks and small geometric helpers (dipole formulas: magsus.actuators.dipole)
# ----------------------------------------------------------------------------------------


def _check_BD(B: np.ndarray, D: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    B = np.asarray(B, dtype=float)
    D = np.asarray(D, dtype=float)
    if B.ndim < 2 or B.shape[-2] != 3:
        raise ConfigError(f"B must have shape (..., 3, ncoil), got {B.shape}")
    if D.shape[-3:] != (3, 3, B.shape[-1]):
        raise ConfigError(
            f"D must have shape {B.shape[:-2] + (3, 3, B.shape[-1])} "
            f"(D[..., j, :, :] = dB/dx_j), got {D.shape}"
        )
    if not (np.all(np.isfinite(B)) and np.all(np.isfinite(D))):
        raise ConfigError("B and D must be finite")
    return B, D


def unit_vectors(v: Any, name: str = "direction") -> np.ndarray:
    """Normalise vectors along the last axis; a clear error for zero or non-finite input."""
    v = np.asarray(v, dtype=float)
    if v.shape[-1:] != (3,):
        raise ConfigError(f"{name} must have 3 components, got shape {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ConfigError(f"{name} must be a finite, non-zero 3-vector")
    with np.errstate(over="ignore", under="ignore"):
        n = np.linalg.norm(v, axis=-1, keepdims=True)
    if not (np.all(np.isfinite(n)) and np.all(n > 0)):
        # components so large or small that |v| over/underflows: scale by the largest first
        big = np.max(np.abs(v), axis=-1, keepdims=True)
        if np.any(big == 0):
            raise ConfigError(f"{name} must be a finite, non-zero 3-vector")
        v = v / big
        n = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / n


def _check_gamma(gamma: float) -> float:
    return positive(gamma, "gamma (the seed moment)", "A m^2")


def g_matrix(B: np.ndarray, D: np.ndarray, gamma: float, fhat: np.ndarray) -> np.ndarray:
    """``G[p, f_hat] = [D[p, -gamma f_hat]; B[p]]`` of eqs 10.9 and 10.23, shape (..., 6, n).

    Rows 0-2 are N/A (force on the seed held at ``m = -gamma f_hat``), rows 3-5 T/A.
    """
    gamma = _check_gamma(gamma)
    F = force_rows(D, -gamma * np.asarray(fhat, dtype=float))
    B = real_array(B, "B", ndim=F.ndim)
    if B.shape[-2] != 3 or B.shape[-1] != F.shape[-1]:
        raise ConfigError(
            f"B must have shape (..., 3, n) with the n = {F.shape[-1]} coils of D (got {B.shape})",
            param="B",
        )
    return np.concatenate([F, B], axis=-2)


def g_det(G: np.ndarray) -> np.ndarray:
    """``det G`` for six coils (its zero set is the no-skid singular set; it changes sign
    across it).  With more than six coils G is 6 x n and rank deficiency needs all its 6 x 6
    minors to vanish, a set of codimension n - 5 that a 2-D map generically misses: NaN is
    returned and ``sigma_ratio`` measures how close a case is to singular."""
    G = np.asarray(G, float)
    if G.shape[-1] == G.shape[-2]:
        return np.linalg.det(G)
    return np.full(G.shape[:-2], np.nan)


def skid_frame(f_d: np.ndarray) -> np.ndarray:
    """The frame ``T`` of eq 10.18 (rows e1, f_d, e3 = e1 x f_d), shape (..., 3, 3).

    ``e1`` is the arbitrary unit vector perpendicular to ``f_d`` (eq 10.19); it is taken as
    the normalised cross product of ``f_d`` with the coordinate axis least parallel to it.
    """
    f = unit_vectors(f_d, "force direction")
    ax = np.argmin(np.abs(f), axis=-1)
    ref = np.zeros_like(f)
    np.put_along_axis(ref, ax[..., None], 1.0, axis=-1)
    e1 = np.cross(ref, f)
    e1 /= np.linalg.norm(e1, axis=-1, keepdims=True)
    e3 = np.cross(e1, f)
    return np.stack([e1, f, e3], axis=-2)


def skid_direction(f_d: np.ndarray, eps1: Any, eps2: Any) -> np.ndarray:
    """``f_hat_d(eps1, eps2)`` of eqs 10.20-10.21: ``f_d`` rotated by ``eps1`` about e1 and
    ``eps2`` about e3 (radians).  ``f_d`` is one 3-vector; eps arrays broadcast together;
    returns shape ``broadcast(eps1, eps2).shape + (3,)``."""
    T = skid_frame(f_d)
    e1, e2 = np.broadcast_arrays(np.asarray(eps1, float), np.asarray(eps2, float))
    comp = np.stack([-np.sin(e2), np.cos(e1) * np.cos(e2), np.sin(e1) * np.cos(e2)], axis=-1)
    return comp @ T


def angle_deg(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Angle between vectors along the last axis, degrees (robust near 0 and 180)."""
    u = np.asarray(u, float)
    v = np.asarray(v, float)
    c = np.linalg.norm(np.cross(u, v), axis=-1)
    d = np.sum(u * v, axis=-1)
    return np.degrees(np.arctan2(c, d))


# ----------------------------------------------------------------------------------------
# results
# ----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SkidSolution(Result):
    """Currents for a unit force on the seed, and how they were found.

    Attributes
    ----------
    mode : str
        "none", "limited" or "unlimited" skid.
    currents : ndarray (n,)
        Coil currents per newton of force, A/N (NaN when ``status`` is no-aligned-solution).
    alpha : float
        Field magnitude at the seed per newton, T/N: ``b = -alpha f_hat`` (no/limited skid) or
        ``alpha = |b|`` (unlimited).  For no-aligned-solution, the (negative) alpha that eq
        10.15 gives where d[alpha] is realizable, else NaN (null in JSON: not meaningful).
    alpha_opt : float
        The unconstrained optimum of eq 10.13 (or eq 10.15 when G is rank deficient).
    status : str
        One of :attr:`STATUSES` ("ok", "singular-realigned", "no-aligned-solution",
        "unheld"; the module's :data:`STATUSES`); ``ok`` for "ok" and "singular-realigned".
    reason : str
        A sentence explaining the status (also ``message``).
    skid_angle_deg : float
        Angle between the stable dipole direction ``m`` and ``-f_d``, degrees.
    field_direction : ndarray (3,)
        Unit vector of ``b`` at the seed (NaN if no field).
    force_direction : ndarray (3,)
        The unit force direction ``f_d`` asked for.
    eps_deg : tuple or None
        ``(eps1, eps2)`` of eq 10.20, degrees (limited skid).
    cost : float
        ``i'i`` in (A/N)^2.
    rank : int
        Numerical rank of ``G`` (no/limited skid) at the chosen orientation.
    sigma_ratio : float
        ``sigma_min/sigma_max`` of ``G``.
    n_minima : int or None
        Unlimited skid: number of distinct local minima (up to the sign of the whole vector).
    minima : tuple
        Unlimited skid: the distinct local minima as dicts (cost, alpha, skid angle, currents).
    warnings : tuple of str
        Doubts about the input (e.g. a point outside the helmet's region).
    """

    STATUSES = _STATUS_MEANING
    OK = frozenset({STATUS_OK, STATUS_SINGULAR})

    mode: str
    currents: np.ndarray
    alpha: float
    alpha_opt: float
    status: str
    reason: str
    skid_angle_deg: float
    field_direction: np.ndarray
    force_direction: np.ndarray
    eps_deg: tuple[float, float] | None = None
    cost: float = float("nan")
    rank: int | None = None
    sigma_ratio: float | None = None
    n_minima: int | None = None
    minima: tuple[dict[str, Any], ...] = field(default=())
    warnings: tuple[str, ...] = ()

    @property
    def message(self) -> str:
        """The ``reason`` (the protocol's name for it)."""
        return self.reason

    def summary(self) -> str:
        """The currents and the verdict, a few lines."""
        lines = [
            f"skid {self.mode}: status {self.status}; currents "
            f"{np.array2string(self.currents, precision=5)} A/N",
            f"alpha {self.alpha:.4g} T/N, skid angle {self.skid_angle_deg:.3f} deg",
            self.reason,
        ]
        return "\n".join(lines + [f"warning: {w}" for w in self.warnings])


@dataclass(frozen=True)
class NoSkidBatch(Serializable):
    """Vectorized no-skid (or fixed-orientation limited-skid) solutions, eqs 10.8-10.16.

    All arrays share the batch shape ``S`` of the inputs.

    Attributes
    ----------
    currents : (*S, n) A/N (NaN where no aligned solution)
    alpha : (*S,) T/N, the alpha used
    alpha_opt : (*S,) T/N, eq 10.13 (or 10.15 on the rank-deficient route)
    status : (*S,) str, one of :data:`STATUSES` per case
    rank : (*S,) int numerical rank of G
    sigma_ratio : (*S,) sigma_min/sigma_max of G
    """

    currents: np.ndarray
    alpha: np.ndarray
    alpha_opt: np.ndarray
    status: np.ndarray
    rank: np.ndarray
    sigma_ratio: np.ndarray

    @property
    def cost(self) -> np.ndarray:
        """``i'i`` ((A/N)^2), +inf where there is no aligned solution."""
        c = np.sum(self.currents**2, axis=-1)
        return np.where(self.status == STATUS_NONE, np.inf, c)

    @property
    def worst(self) -> np.ndarray:
        """Largest coil current magnitude, A/N (+inf where there is no aligned solution)."""
        w = np.max(np.abs(self.currents), axis=-1)
        return np.where(self.status == STATUS_NONE, np.inf, w)


# ----------------------------------------------------------------------------------------
# no skid (eqs 10.5-10.16)
# ----------------------------------------------------------------------------------------


def no_skid_batch(
    B: np.ndarray,
    D: np.ndarray,
    gamma: float,
    f_d: np.ndarray,
    fhat: np.ndarray | None = None,
    alpha_min: float = 0.0,
    rank_rtol: float = DEFAULT_RANK_RTOL,
) -> NoSkidBatch:
    """No-skid currents ``i = G^-1 d[alpha]`` for many (point, direction) pairs at once.

    Solves eq 10.8 (or eq 10.23 when a rotated field direction ``fhat`` is given) with
    ``d[alpha] = [f_d; -alpha f_hat]`` and ``alpha = max(alpha_opt, alpha_min)``, eqs 10.13-10.14:
    ``alpha_opt`` minimises ``i'i`` (eq 10.11).  ``G`` (eq 10.9) is tested for rank by its
    singular values with relative tolerance ``rank_rtol``; where it is rank deficient the
    route of eqs 10.15-10.16 is taken: ``d[alpha]`` must be orthogonal to the left null space
    ``u`` of ``G``, which fixes ``alpha = u'[f_d;0] / u'[0;f_hat]``; if that alpha is positive
    (and at least ``alpha_min``) the minimum-norm current ``W' Lambda^-1 U d[alpha]``
    (eq 10.16) is returned with status "singular-realigned", otherwise status
    "no-aligned-solution" (currents NaN, alpha the value found).  When ``d[alpha]`` is
    orthogonal to ``u`` for every alpha (symmetry singularities, example 1.5), alpha is chosen
    by eq 10.13 on the rank-deficient pseudo-inverse.

    Parameters
    ----------
    B : array (..., 3, n)
        Flux density per unit current, T/A.
    D : array (..., 3, 3, n)
        ``D[..., j, :, :] = dB/dx_j``, T/(A m).
    gamma : float
        Seed moment, A m^2.
    f_d : array (..., 3)
        Force direction (normalised here to a 1 N force).  The batch shapes of ``B``, ``D``,
        ``f_d`` and ``fhat`` broadcast together to ``S`` (e.g. one point, ``B`` (3, 6), with
        100,000 directions ``f_d`` (100000, 3)).
    fhat : array (..., 3), optional
        Direction that ``-m`` and ``-b`` are held along (default ``f_d``: no skid).
    alpha_min : float
        Smallest acceptable alpha, T/N (the text uses 0).
    rank_rtol : float
        Relative singular-value tolerance for the rank of G (see :data:`DEFAULT_RANK_RTOL`).

    Returns
    -------
    NoSkidBatch
    """
    B, D = _check_BD(B, D)
    gamma = _check_gamma(gamma)
    n = B.shape[-1]
    if n < 6:
        raise ConfigError(
            f"the no-skid system G i = d has 6 equations (force and field "
            f"direction) and needs at least 6 coils, got {n}"
        )
    if not (np.isfinite(alpha_min) and alpha_min >= 0):
        raise ConfigError(f"alpha_min must be >= 0 (T/N), got {alpha_min}")
    if not (0 < rank_rtol < 1):
        raise ConfigError(f"rank_rtol must be in (0, 1), got {rank_rtol}")
    f = unit_vectors(f_d, "force direction")
    fh = f if fhat is None else unit_vectors(fhat, "field direction")
    try:
        S = np.broadcast_shapes(B.shape[:-2], D.shape[:-3], f.shape[:-1], fh.shape[:-1])
    except ValueError:
        raise ConfigError(
            f"batch shapes of B {B.shape}, D {D.shape}, f_d {f.shape} and "
            f"fhat {fh.shape} do not broadcast"
        ) from None
    f = np.broadcast_to(f, S + (3,))
    fh = np.broadcast_to(fh, S + (3,))
    G = np.concatenate(
        [np.broadcast_to(force_rows(D, -gamma * fh), S + (3, n)), np.broadcast_to(B, S + (3, n))],
        axis=-2,
    ).reshape(-1, 6, n)
    f2 = f.reshape(-1, 3)
    fh2 = fh.reshape(-1, 3)
    N = G.shape[0]
    zeros = np.zeros((N, 3))
    a = np.concatenate([f2, zeros], axis=1)  # d = a - alpha c
    c = np.concatenate([zeros, fh2], axis=1)
    # Equilibrate the two row blocks (force rows N/A, field rows T/A) so that the rank
    # decision and sigma_ratio do not depend on units or on the seed moment (gamma -> c gamma
    # is the same problem with i -> i/c); scaling rows of G i = d changes no solution.
    with np.errstate(divide="ignore", invalid="ignore"):
        w = 1.0 / np.stack(
            [np.linalg.norm(G[:, :3], axis=(1, 2)), np.linalg.norm(G[:, 3:], axis=(1, 2))], axis=1
        )
    w = np.where(np.isfinite(w), w, 1.0)  # an all-zero block: rank deficient anyway
    rw = np.repeat(w, 3, axis=1)  # (N, 6) row weights
    G = G * rw[:, :, None]
    a = a * rw
    c = c * rw

    # the rank decision also equilibrates the columns: scaling one coil's turns (its column of
    # G) changes no physics, so it must change no verdict
    cn = np.linalg.norm(G, axis=1, keepdims=True)
    sv = np.linalg.svd(G / np.where(cn > 0, cn, 1.0), compute_uv=False)
    ratio = sv[:, -1] / sv[:, 0]
    rank = np.sum(sv > rank_rtol * sv[:, :1], axis=1)
    full = rank == 6

    cur = np.full((N, n), np.nan)
    alpha = np.full(N, np.nan)
    aopt = np.full(N, np.nan)
    status = np.zeros(N, dtype=np.int8)  # index into STATUSES until the return

    if np.all(full):
        cur, alpha, aopt = _full_rank(G, a, c, alpha_min)
    else:
        if np.any(full):
            cur[full], alpha[full], aopt[full] = _full_rank(G[full], a[full], c[full], alpha_min)
        d = ~full
        cur[d], alpha[d], aopt[d], status[d] = _rank_deficient(
            G[d], a[d], c[d], rank[d], alpha_min, rank_rtol
        )
    held = _held(B, cur, alpha, S) | ((alpha_min > 0) & (alpha >= alpha_min))
    status = np.where((status != 2) & ~held.reshape(-1), 3, status)
    return NoSkidBatch(
        currents=cur.reshape(S + (n,)),
        alpha=alpha.reshape(S),
        alpha_opt=aopt.reshape(S),
        status=np.array(STATUSES)[status.reshape(S)],
        rank=rank.reshape(S),
        sigma_ratio=ratio.reshape(S),
    )


def _held(B: np.ndarray, cur: np.ndarray, alpha: np.ndarray, S: tuple) -> np.ndarray:
    """Whether each solution's field per newton holds the seed (:data:`HOLD_FRACTION`)."""
    n = cur.shape[-1]
    Bs = np.broadcast_to(B, S + (3, n)).reshape(-1, 3, n)
    smax = np.linalg.norm(Bs, ord=2, axis=(1, 2))
    with np.errstate(invalid="ignore"):
        scale = smax * np.linalg.norm(cur, axis=1)
        return ~(alpha < HOLD_FRACTION * scale) | ~np.isfinite(scale)


def _min_norm_solve(G: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """``G^+ rhs`` for a batch of full-row-rank G (K, 6, n), rhs (K, 6, m): ``G^-1 rhs`` for
    square G, ``G' (G G')^-1 rhs`` (the minimum-norm solution) for n > 6."""
    if G.shape[-1] == G.shape[-2]:
        return np.linalg.solve(G, rhs)
    return np.einsum("kji,kjm->kim", G, np.linalg.solve(G @ np.swapaxes(G, -1, -2), rhs))


def _full_rank(
    G: np.ndarray, a: np.ndarray, c: np.ndarray, alpha_min: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eqs 10.10-10.14 for a batch of full-rank G (K, 6, n): ``i = G^+ d[alpha]`` with
    ``d = a - alpha c`` and ``alpha = max(alpha_opt, alpha_min)``.

    Six coils: ``G^+ = G^-1`` (batched 6x6 solves).  More coils: the minimum-norm solution
    ``G' (G G')^-1 d``, so that ``i'i`` is minimised over the currents as well as over alpha
    (eq 10.11 with the pseudo-inverse; for n > 6 the no-skid constraints leave an
    (n - 6)-dimensional family of currents).  Returns currents (K, n), alpha, alpha_opt.
    """
    X = _min_norm_solve(G, np.stack([a, c], axis=-1))
    ia, ic = X[..., 0], X[..., 1]
    ao = np.sum(ia * ic, axis=1) / np.sum(ic * ic, axis=1)
    al = np.maximum(ao, alpha_min)
    return ia - al[:, None] * ic, al, ao


def _rank_deficient(
    G: np.ndarray, a: np.ndarray, c: np.ndarray, rank: np.ndarray, alpha_min: float, rtol: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Eqs 10.15-10.16 for a batch of rank-deficient G (K, 6, n) of numerical ``rank``.

    With ``G = U diag(s) V'``, the left null space is spanned by the columns of U beyond the
    rank (the vector "u" of the text for rank 5) and the minimum-norm solution of eq 10.16 is
    ``V diag(1/s, 0) U' d``.  Returns currents (K, n), alpha, alpha_opt and status (K,) as
    indices into :data:`STATUSES`.
    """
    K, n = G.shape[0], G.shape[-1]
    U, s, Vh = np.linalg.svd(G, full_matrices=False)
    j = np.arange(6)
    null = j[None, :] >= rank[:, None]
    w = np.einsum("kji,kj->ki", U, a)  # U'a
    z = np.einsum("kji,kj->ki", U, c)  # U'c
    with np.errstate(divide="ignore"):
        inv_s = np.where(null, 0.0, 1.0 / s)
    ia = np.einsum("kji,kj->ki", Vh, inv_s * w)  # V diag(1/s) U'a
    ic = np.einsum("kji,kj->ki", Vh, inv_s * z)
    pa, pc = np.where(null, w, 0.0), np.where(null, z, 0.0)
    npa, npc = np.linalg.norm(pa, axis=1), np.linalg.norm(pc, axis=1)
    na, nc = np.linalg.norm(a, axis=1), np.linalg.norm(c, axis=1)  # relative tests below
    # "d[alpha] orthogonal to the null space for every alpha" only at round-off level (exact
    # symmetry singularities give ~1e-13); otherwise alpha is fixed by eq 10.15, which makes
    # G i = d[alpha] hold exactly for the minimum-norm currents of eq 10.16
    a_in = npa <= UNIFORM_TOL * na  # [f; 0] realizable by itself
    c_in = npc <= UNIFORM_TOL * nc  # [0; f_hat] realizable by itself
    uniform = a_in & c_in
    only_a = c_in & ~a_in  # no alpha makes d[alpha] realizable
    zero = a_in & ~c_in  # only alpha = 0: the field must vanish
    cur = np.full((K, n), np.nan)
    alpha = np.full(K, np.nan)
    aopt = np.full(K, np.nan)
    status = np.full(K, 2, dtype=np.int8)
    with np.errstate(all="ignore"):
        # uniform: choose alpha by eq 10.13 on the rank-deficient pseudo-inverse
        ao_u = np.sum(ia * ic, axis=1) / np.sum(ic * ic, axis=1)
        # round-off of an alpha_opt that is zero by symmetry (the natural scale of alpha is
        # |ia|/|ic|): snapped to 0 so that its sign does not decide anything
        ao_u = np.where(
            np.abs(ao_u) <= 1e-12 * np.linalg.norm(ia, axis=1) / np.linalg.norm(ic, axis=1),
            0.0,
            ao_u,
        )
        al_u = np.maximum(ao_u, alpha_min)
        # otherwise eq 10.15 (least squares over the null space if the rank is below 5)
        al_15 = np.sum(pa * pc, axis=1) / np.sum(pc * pc, axis=1)
        resid = np.linalg.norm(pa - al_15[:, None] * pc, axis=1)
    al_15 = np.where(zero, 0.0, al_15)
    fixed = ~uniform & ~only_a
    realizable = fixed & (resid <= rtol * na)
    good = realizable & ((al_15 > 0) | zero) & (al_15 >= alpha_min)
    cur[uniform] = ia[uniform] - al_u[uniform, None] * ic[uniform]
    alpha[uniform], aopt[uniform], status[uniform] = al_u[uniform], ao_u[uniform], 1
    # alpha means something only where eq 10.15 makes d[alpha] realizable
    alpha[realizable], aopt[realizable] = al_15[realizable], al_15[realizable]
    cur[good] = ia[good] - al_15[good, None] * ic[good]
    status[good] = 1
    return cur, alpha, aopt, status


def _reason(status: str, alpha: float, rank: int, mode: str) -> str:
    if status == STATUS_OK:
        return (
            "G is nonsingular; alpha = max(alpha_opt, alpha_min) (eqs 10.10-10.14)"
            if mode == "none"
            else ""
        )
    if status == STATUS_SINGULAR:
        if alpha > 0:
            return (
                f"G has rank {rank}; d[alpha] lies in its range with alpha = {alpha:.4g} "
                "T/N > 0 and the minimum-norm currents of eq 10.16 are used"
            )
        return (
            f"G has rank {rank}; d[alpha] lies in its range for every alpha (a symmetry "
            "singularity) and alpha = max(alpha_opt, alpha_min) = 0 T/N: the field at the "
            "seed vanishes; the minimum-norm currents of eq 10.16 are used"
        )
    if status == STATUS_UNHELD:
        return (
            f"the field at the seed is {alpha:.3g} T/N, below {HOLD_FRACTION:g} of the "
            "field the same currents could make there: nothing holds the seed in the "
            "assumed orientation (alpha = max(alpha_opt, alpha_min) with alpha_min = "
            "0); give alpha_min > 0 (T/N) to hold it"
        )
    if np.isnan(alpha):
        return (
            f"G has rank {rank} and d[alpha] is outside its range for every alpha (the "
            "residual test of eq 10.15 fails): no properly aligned solution exists at "
            "this point and direction"
        )
    return (
        f"G has rank {rank}; the only alpha that makes d[alpha] realizable (eq 10.15) is "
        f"{alpha:.4g} T/N, below alpha_min or not positive: the only realizable alignment "
        "of b with f has the wrong orientation or too weak a field, so no properly "
        "aligned solution exists"
    )


def _solution(
    mode: str,
    batch: NoSkidBatch,
    k: int,
    B: np.ndarray,
    f: np.ndarray,
    fh: np.ndarray,
    eps: tuple[float, float] | None,
    reason: str | None = None,
) -> SkidSolution:
    st = str(batch.status.flat[k])
    cur = batch.currents.reshape(-1, batch.currents.shape[-1])[k]
    al = float(batch.alpha.flat[k])
    none = st == STATUS_NONE
    b = B @ cur if not none else np.full(3, np.nan)
    nb = np.linalg.norm(b)
    # alpha = 0: the field vanishes (|b| is round-off, ~1e-15 T/N, whose direction means
    # nothing); the seed orientation is the one assumed, -f_hat
    bdir = b / nb if (not none and al > 0 and nb > 0) else -fh
    skid = float(angle_deg(fh, f)) if not none else float("nan")
    rank = int(batch.rank.flat[k])
    return SkidSolution(
        mode=mode,
        currents=cur.copy(),
        alpha=al,
        alpha_opt=float(batch.alpha_opt.flat[k]),
        status=st,
        reason=reason if reason is not None else _reason(st, al, rank, mode),
        skid_angle_deg=skid,
        field_direction=bdir,
        force_direction=f.copy(),
        eps_deg=eps,
        cost=float(np.sum(cur**2)) if not none else float("inf"),
        rank=rank,
        sigma_ratio=float(batch.sigma_ratio.flat[k]),
    )


def no_skid(
    B: np.ndarray,
    D: np.ndarray,
    gamma: float,
    f_d: np.ndarray,
    alpha_min: float = 0.0,
    rank_rtol: float = DEFAULT_RANK_RTOL,
) -> SkidSolution:
    """No-skid currents at one point and direction (eqs 10.8-10.16); see :func:`no_skid_batch`.

    ``B`` is (3, n) T/A, ``D`` (3, 3, n) T/(A m), ``gamma`` A m^2, ``f_d`` a 3-vector.
    """
    f = unit_vectors(f_d, "force direction")
    batch = no_skid_batch(
        B[None], D[None], gamma, f[None], alpha_min=alpha_min, rank_rtol=rank_rtol
    )
    return _solution("none", batch, 0, np.asarray(B, float), f, f, (0.0, 0.0))
