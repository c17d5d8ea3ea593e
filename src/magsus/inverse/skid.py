"""Coil currents that steer a dipole seed: no, limited and unlimited skid (Meeker 1996, ch 10).

The seed of the Magnetic Stereotaxis System (MSS) is a point dipole of moment magnitude
``gamma`` (A m^2) that turns freely to align with the applied flux density ``b`` (its only
stable orientation is ``m = gamma b/|b|``, eq 4.10).  With ``B[p]`` the 3 x n matrix of flux
density per unit coil current (T/A) and ``D_j[p] = dB/dx_j`` (T/(A m), eq 4.7) the force on
the seed is ``f_j = m' D_j i`` (eq 4.8).

Everything here is pure linear algebra on ``B`` and ``D`` arrays (no field code), vectorized
over any leading batch dimensions:

* :func:`no_skid_batch` / :func:`no_skid` -- eqs 10.5-10.16: ``G i = d[alpha]`` with
  ``alpha = max(alpha_opt, alpha_min)``; singular ``G`` is detected by SVD with a relative rank
  tolerance and handled by the rank-deficient route of eqs 10.15-10.16.
* :func:`limited_skid` -- eqs 10.17-10.24: the cheapest (``i'i``) seed orientation inside a
  skid cone, by a fine grid over ``(eps1, eps2)`` refined by a local optimizer.
* :func:`unlimited_skid` -- eqs 10.1-10.4: the global minimum of ``iota'iota`` subject to
  ``iota' M_j iota = f_j`` over its local minima, by vectorized Newton-Raphson from many starts.
* :func:`unlimited_skid_sphere` -- an independent check of the unlimited case: the same optimum
  written as a minimization over the seed orientation on the unit sphere (closed form in
  ``alpha``; derived below), evaluated on a dense grid.

Conventions (those that reproduce Tables 10.3-10.5): currents are amperes per newton of
force (the force direction ``f_d`` is normalised to 1 N); ``alpha`` is the field magnitude in
tesla per newton, ``b = -alpha f_hat``; in the no- and limited-skid cases the dipole is held
anti-parallel to (a slightly rotated) force direction.

The dipole formulas (eqs 4.7-4.16) are those of the dipole actuator, implemented once and
vectorized in :mod:`magsus.actuators.dipole` and re-exported here under the names this module
has always used: :func:`force_rows` (eq 10.7), :func:`dipole_M` (eq 4.15), :func:`seed_force`
(= ``dipole.aligned_force``, eq 4.12) and :func:`physical_current` (eq 4.13, corrected).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magsus.actuators.dipole import aligned_force as seed_force  # noqa: F401 (re-exported)
from magsus.actuators.dipole import dipole_M, force_rows, physical_current
from magsus.errors import ConfigError
from magsus.results import Result, Serializable

STATUS_OK = "ok"
STATUS_SINGULAR = "singular-realigned"
STATUS_NONE = "no-aligned-solution"
STATUSES = (STATUS_OK, STATUS_SINGULAR, STATUS_NONE)
"""The status strings of :class:`SkidSolution` and :class:`NoSkidBatch` (which holds them,
one per case)."""

_STATUS_MEANING = {
    STATUS_OK: "G (eq 10.9) is nonsingular, or the unlimited-skid minimum was found",
    STATUS_SINGULAR: "G is rank deficient but d[alpha] lies in its range with alpha >= 0: the "
                     "minimum-norm currents of eq 10.16 are used",
    STATUS_NONE: "G is rank deficient and no alpha > 0 makes d[alpha] realizable: no properly "
                 "aligned solution exists (currents NaN)",
}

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
        raise ConfigError(f"D must have shape {B.shape[:-2] + (3, 3, B.shape[-1])} "
                          f"(D[..., j, :, :] = dB/dx_j), got {D.shape}")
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
    gamma = float(gamma)
    if not np.isfinite(gamma) or gamma <= 0:
        raise ConfigError(f"seed moment gamma must be positive (A m^2), got {gamma}")
    return gamma


def g_matrix(B: np.ndarray, D: np.ndarray, gamma: float, fhat: np.ndarray) -> np.ndarray:
    """``G[p, f_hat] = [D[p, -gamma f_hat]; B[p]]`` of eqs 10.9 and 10.23, shape (..., 6, n).

    Rows 0-2 are N/A (force on the seed held at ``m = -gamma f_hat``), rows 3-5 T/A.
    """
    return np.concatenate([force_rows(D, -gamma * fhat), B], axis=-2)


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
        ``alpha = |b|`` (unlimited).  For no-aligned-solution, the (negative or undefined)
        alpha that eq 10.15 gives.
    alpha_opt : float
        The unconstrained optimum of eq 10.13 (or eq 10.15 when G is rank deficient).
    status : str
        One of :attr:`STATUSES` ("ok", "singular-realigned", "no-aligned-solution"; the
        module's :data:`STATUSES`); ``ok`` is True unless "no-aligned-solution".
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

    @property
    def message(self) -> str:
        """The ``reason`` (the protocol's name for it)."""
        return self.reason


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
        c = np.sum(self.currents ** 2, axis=-1)
        return np.where(self.status == STATUS_NONE, np.inf, c)

    @property
    def worst(self) -> np.ndarray:
        """Largest coil current magnitude, A/N (+inf where there is no aligned solution)."""
        w = np.max(np.abs(self.currents), axis=-1)
        return np.where(self.status == STATUS_NONE, np.inf, w)


# ----------------------------------------------------------------------------------------
# no skid (eqs 10.5-10.16)
# ----------------------------------------------------------------------------------------

def no_skid_batch(B: np.ndarray, D: np.ndarray, gamma: float, f_d: np.ndarray,
                  fhat: np.ndarray | None = None, alpha_min: float = 0.0,
                  rank_rtol: float = DEFAULT_RANK_RTOL) -> NoSkidBatch:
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
        raise ConfigError(f"the no-skid system G i = d has 6 equations (force and field "
                          f"direction) and needs at least 6 coils, got {n}")
    if not (np.isfinite(alpha_min) and alpha_min >= 0):
        raise ConfigError(f"alpha_min must be >= 0 (T/N), got {alpha_min}")
    if not (0 < rank_rtol < 1):
        raise ConfigError(f"rank_rtol must be in (0, 1), got {rank_rtol}")
    f = unit_vectors(f_d, "force direction")
    fh = f if fhat is None else unit_vectors(fhat, "field direction")
    try:
        S = np.broadcast_shapes(B.shape[:-2], D.shape[:-3], f.shape[:-1], fh.shape[:-1])
    except ValueError:
        raise ConfigError(f"batch shapes of B {B.shape}, D {D.shape}, f_d {f.shape} and "
                          f"fhat {fh.shape} do not broadcast") from None
    f = np.broadcast_to(f, S + (3,))
    fh = np.broadcast_to(fh, S + (3,))
    G = np.concatenate([np.broadcast_to(force_rows(D, -gamma * fh), S + (3, n)),
                        np.broadcast_to(B, S + (3, n))], axis=-2).reshape(-1, 6, n)
    f2 = f.reshape(-1, 3)
    fh2 = fh.reshape(-1, 3)
    N = G.shape[0]
    zeros = np.zeros((N, 3))
    a = np.concatenate([f2, zeros], axis=1)        # d = a - alpha c
    c = np.concatenate([zeros, fh2], axis=1)
    # Equilibrate the two row blocks (force rows N/A, field rows T/A) so that the rank
    # decision and sigma_ratio do not depend on units or on the seed moment (gamma -> c gamma
    # is the same problem with i -> i/c); scaling rows of G i = d changes no solution.
    with np.errstate(divide="ignore", invalid="ignore"):
        w = 1.0 / np.stack([np.linalg.norm(G[:, :3], axis=(1, 2)),
                            np.linalg.norm(G[:, 3:], axis=(1, 2))], axis=1)
    w = np.where(np.isfinite(w), w, 1.0)           # an all-zero block: rank deficient anyway
    rw = np.repeat(w, 3, axis=1)                   # (N, 6) row weights
    G = G * rw[:, :, None]
    a = a * rw
    c = c * rw

    sv = np.linalg.svd(G, compute_uv=False)
    ratio = sv[:, -1] / sv[:, 0]
    rank = np.sum(sv > rank_rtol * sv[:, :1], axis=1)
    full = rank == 6

    cur = np.full((N, n), np.nan)
    alpha = np.full(N, np.nan)
    aopt = np.full(N, np.nan)
    status = np.zeros(N, dtype=np.int8)           # index into STATUSES until the return

    if np.all(full):
        cur, alpha, aopt = _full_rank(G, a, c, alpha_min)
    else:
        if np.any(full):
            cur[full], alpha[full], aopt[full] = _full_rank(G[full], a[full], c[full],
                                                            alpha_min)
        d = ~full
        cur[d], alpha[d], aopt[d], status[d] = _rank_deficient(
            G[d], a[d], c[d], rank[d], alpha_min, rank_rtol)
    return NoSkidBatch(currents=cur.reshape(S + (n,)), alpha=alpha.reshape(S),
                       alpha_opt=aopt.reshape(S),
                       status=np.array(STATUSES)[status.reshape(S)],
                       rank=rank.reshape(S), sigma_ratio=ratio.reshape(S))


def _min_norm_solve(G: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """``G^+ rhs`` for a batch of full-row-rank G (K, 6, n), rhs (K, 6, m): ``G^-1 rhs`` for
    square G, ``G' (G G')^-1 rhs`` (the minimum-norm solution) for n > 6."""
    if G.shape[-1] == G.shape[-2]:
        return np.linalg.solve(G, rhs)
    return np.einsum("kji,kjm->kim", G, np.linalg.solve(G @ np.swapaxes(G, -1, -2), rhs))


def _full_rank(G: np.ndarray, a: np.ndarray, c: np.ndarray, alpha_min: float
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


def _rank_deficient(G: np.ndarray, a: np.ndarray, c: np.ndarray, rank: np.ndarray,
                    alpha_min: float, rtol: float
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
    w = np.einsum("kji,kj->ki", U, a)              # U'a
    z = np.einsum("kji,kj->ki", U, c)              # U'c
    with np.errstate(divide="ignore"):
        inv_s = np.where(null, 0.0, 1.0 / s)
    ia = np.einsum("kji,kj->ki", Vh, inv_s * w)    # V diag(1/s) U'a
    ic = np.einsum("kji,kj->ki", Vh, inv_s * z)
    pa, pc = np.where(null, w, 0.0), np.where(null, z, 0.0)
    npa, npc = np.linalg.norm(pa, axis=1), np.linalg.norm(pc, axis=1)
    na, nc = np.linalg.norm(a, axis=1), np.linalg.norm(c, axis=1)   # relative tests below
    # "d[alpha] orthogonal to the null space for every alpha" only at round-off level (exact
    # symmetry singularities give ~1e-13); otherwise alpha is fixed by eq 10.15, which makes
    # G i = d[alpha] hold exactly for the minimum-norm currents of eq 10.16
    a_in = npa <= UNIFORM_TOL * na                 # [f; 0] realizable by itself
    c_in = npc <= UNIFORM_TOL * nc                 # [0; f_hat] realizable by itself
    uniform = a_in & c_in
    only_a = c_in & ~a_in                          # no alpha makes d[alpha] realizable
    zero = a_in & ~c_in                            # only alpha = 0: the field must vanish
    cur = np.full((K, n), np.nan)
    alpha = np.full(K, np.nan)
    aopt = np.full(K, np.nan)
    status = np.full(K, 2, dtype=np.int8)
    with np.errstate(all="ignore"):
        # uniform: choose alpha by eq 10.13 on the rank-deficient pseudo-inverse
        ao_u = np.sum(ia * ic, axis=1) / np.sum(ic * ic, axis=1)
        # round-off of an alpha_opt that is zero by symmetry (the natural scale of alpha is
        # |ia|/|ic|): snapped to 0 so that its sign does not decide anything
        ao_u = np.where(np.abs(ao_u) <= 1e-12 * np.linalg.norm(ia, axis=1)
                        / np.linalg.norm(ic, axis=1), 0.0, ao_u)
        al_u = np.maximum(ao_u, alpha_min)
        # otherwise eq 10.15 (least squares over the null space if the rank is below 5)
        al_15 = np.sum(pa * pc, axis=1) / np.sum(pc * pc, axis=1)
        resid = np.linalg.norm(pa - al_15[:, None] * pc, axis=1)
    al_15 = np.where(zero, 0.0, al_15)
    fixed = ~uniform & ~only_a
    good = fixed & (resid <= rtol * na) & ((al_15 > 0) | zero) & (al_15 >= alpha_min)
    cur[uniform] = ia[uniform] - al_u[uniform, None] * ic[uniform]
    alpha[uniform], aopt[uniform], status[uniform] = al_u[uniform], ao_u[uniform], 1
    alpha[fixed], aopt[fixed] = al_15[fixed], al_15[fixed]
    cur[good] = ia[good] - al_15[good, None] * ic[good]
    status[good] = 1
    return cur, alpha, aopt, status


def _reason(status: str, alpha: float, rank: int, mode: str) -> str:
    if status == STATUS_OK:
        return ("G is nonsingular; alpha = max(alpha_opt, alpha_min) (eqs 10.10-10.14)"
                if mode == "none" else "")
    if status == STATUS_SINGULAR:
        if alpha > 0:
            return (f"G has rank {rank}; d[alpha] lies in its range with alpha = {alpha:.4g} "
                    "T/N > 0 and the minimum-norm currents of eq 10.16 are used")
        return (f"G has rank {rank}; d[alpha] lies in its range for every alpha (a symmetry "
                "singularity) and alpha = max(alpha_opt, alpha_min) = 0 T/N: the field at the "
                "seed vanishes; the minimum-norm currents of eq 10.16 are used")
    if np.isnan(alpha):
        return (f"G has rank {rank} and d[alpha] is outside its range for every alpha: "
                "no properly aligned solution exists at this point and direction")
    return (f"G has rank {rank}; the only alpha that makes d[alpha] realizable (eq 10.15) is "
            f"{alpha:.4g} T/N, not positive: the only realizable alignment of b with f has the "
            "wrong orientation, so no properly aligned solution exists")


def _solution(mode: str, batch: NoSkidBatch, k: int, B: np.ndarray, f: np.ndarray,
              fh: np.ndarray, eps: tuple[float, float] | None, reason: str | None = None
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
        mode=mode, currents=cur.copy(), alpha=al, alpha_opt=float(batch.alpha_opt.flat[k]),
        status=st, reason=reason if reason is not None else _reason(st, al, rank, mode),
        skid_angle_deg=skid, field_direction=bdir, force_direction=f.copy(), eps_deg=eps,
        cost=float(np.sum(cur ** 2)) if not none else float("inf"), rank=rank,
        sigma_ratio=float(batch.sigma_ratio.flat[k]))


def no_skid(B: np.ndarray, D: np.ndarray, gamma: float, f_d: np.ndarray,
            alpha_min: float = 0.0, rank_rtol: float = DEFAULT_RANK_RTOL) -> SkidSolution:
    """No-skid currents at one point and direction (eqs 10.8-10.16); see :func:`no_skid_batch`.

    ``B`` is (3, n) T/A, ``D`` (3, 3, n) T/(A m), ``gamma`` A m^2, ``f_d`` a 3-vector.
    """
    f = unit_vectors(f_d, "force direction")
    batch = no_skid_batch(B[None], D[None], gamma, f[None], alpha_min=alpha_min,
                          rank_rtol=rank_rtol)
    return _solution("none", batch, 0, np.asarray(B, float), f, f, (0.0, 0.0))


# ----------------------------------------------------------------------------------------
# limited skid (eqs 10.17-10.24)
# ----------------------------------------------------------------------------------------

@dataclass(frozen=True)
class SkidMap(Serializable):
    """``i'i`` and the worst coil current over a grid of skid angles (Figures 10.3, 10.4)."""

    eps1_deg: np.ndarray     # (m,)
    eps2_deg: np.ndarray     # (m,)
    norm: np.ndarray         # (m, m) 2-norm of currents, A/N (inf where no aligned solution)
    worst: np.ndarray        # (m, m) max |i_k|, A/N
    status: np.ndarray       # (m, m) status string (:data:`STATUSES`)
    sigma_ratio: np.ndarray  # (m, m)
    det: np.ndarray          # (m, m) det G (eq 10.9, SI rows): its zero set is the singular
    #                          set (six coils; NaN for more, see :func:`g_det`)


def skid_map(B: np.ndarray, D: np.ndarray, gamma: float, f_d: np.ndarray, extent_deg: float,
             n: int = 81, rotate: str = "field", alpha_min: float = 0.0,
             rank_rtol: float = DEFAULT_RANK_RTOL) -> SkidMap:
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
    return SkidMap(np.degrees(e), np.degrees(e), np.sqrt(r.cost), r.worst, r.status,
                   r.sigma_ratio, g_det(G))


def limited_skid(B: np.ndarray, D: np.ndarray, gamma: float, f_d: np.ndarray,
                 eps_max_deg: float = 20.0, alpha_min: float = 0.0,
                 grid_step_deg: float | None = None, refine: bool = True,
                 rank_rtol: float = DEFAULT_RANK_RTOL) -> SkidSolution:
    """Most economical seed orientation within a skid cone (eqs 10.17-10.24).

    The seed is held at ``m = -gamma f_hat(eps1, eps2)`` (eq 10.22) and for every orientation
    the currents solve eq 10.23 with ``alpha = max(alpha_opt, alpha_min)``.  The cost ``i'i``
    is evaluated on a square grid of step ``grid_step_deg`` masked to the cone
    ``eps1^2 + eps2^2 <= eps_max^2`` (eq 10.24); the best few grid minima are then refined by
    SLSQP with that constraint and the cheapest result is returned.

    Parameters
    ----------
    B, D, gamma, f_d : as in :func:`no_skid`.
    eps_max_deg : float
        Largest allowed skid angle, degrees (0 < eps_max < 90).
    grid_step_deg : float, optional
        Grid spacing in degrees (default 0.5, or a quarter of ``eps_max`` for a cone narrower
        than 2 degrees).
    refine : bool
        Refine by a local optimizer (SLSQP); otherwise return the best grid point.
    """
    B, D = _check_BD(B, D)
    f = unit_vectors(f_d, "force direction")
    if not (0 < eps_max_deg < 90):
        raise ConfigError(f"skid half-angle must be in (0, 90) degrees, got {eps_max_deg}")
    if grid_step_deg is None:
        grid_step_deg = min(0.5, 0.25 * eps_max_deg)
    if not (0 < grid_step_deg <= eps_max_deg):
        raise ConfigError(f"grid step must be in (0, eps_max = {eps_max_deg:g}] degrees, got "
                          f"{grid_step_deg}")
    emax = np.radians(eps_max_deg)
    m = int(np.ceil(eps_max_deg / grid_step_deg))
    g = np.radians(np.arange(-m, m + 1) * grid_step_deg)
    E1, E2 = np.meshgrid(g, g, indexing="ij")
    inside = E1 ** 2 + E2 ** 2 <= emax ** 2 * (1 + 1e-12)
    e1, e2 = E1[inside], E2[inside]
    fh = skid_direction(f, e1, e2)
    r = no_skid_batch(B, D, gamma, f, fhat=fh, alpha_min=alpha_min, rank_rtol=rank_rtol)
    cost = r.cost
    if not np.any(np.isfinite(cost)):
        return _solution("limited", r, 0, B, f, fh[0], (0.0, 0.0),
                         reason="no orientation in the skid cone gives an aligned solution")
    best = (float(e1[np.argmin(cost)]), float(e2[np.argmin(cost)]))

    def solve1(x: np.ndarray) -> NoSkidBatch:
        fh1 = skid_direction(f, x[0], x[1])
        return no_skid_batch(B[None], D[None], gamma, f[None], fhat=fh1[None],
                             alpha_min=alpha_min, rank_rtol=rank_rtol)

    def obj(x: np.ndarray) -> float:
        c = float(solve1(x).cost[0])
        return c if np.isfinite(c) else 1e300

    cands = [np.array(best)]
    if refine:
        from scipy.optimize import minimize

        order = np.argsort(cost)
        starts: list[np.ndarray] = []
        sep = np.radians(2.0)
        for k in order[:2000]:
            x = np.array([e1[k], e2[k]])
            if all(np.hypot(*(x - s)) > sep for s in starts):
                starts.append(x)
            if len(starts) >= 4:
                break
        cons = ({"type": "ineq", "fun": lambda x: emax ** 2 - x[0] ** 2 - x[1] ** 2,
                 "jac": lambda x: np.array([-2 * x[0], -2 * x[1]])},)
        scale = cost.min()
        for x0 in starts:
            with np.errstate(all="ignore"):
                res = minimize(lambda x: obj(x) / scale, x0, method="SLSQP", constraints=cons,
                               bounds=[(-emax, emax)] * 2,
                               options={"ftol": 1e-12, "maxiter": 200, "eps": 1e-7})
            x = np.asarray(res.x, float)
            if not np.all(np.isfinite(x)):
                continue
            r2 = np.hypot(*x)
            if r2 > emax:                                  # pull back onto the cone
                x = x * emax / r2
            cands.append(x)
    costs = [obj(x) for x in cands]
    xb = cands[int(np.argmin(costs))]
    rb = solve1(xb)
    fhb = skid_direction(f, xb[0], xb[1])
    st = str(rb.status[0])
    reason = ("cheapest orientation in the skid cone "
              f"(eps1, eps2) = ({np.degrees(xb[0]):.3f}, {np.degrees(xb[1]):.3f}) deg; "
              + (_reason(st, float(rb.alpha[0]), int(rb.rank[0]), "limited")
                 or "G nonsingular there"))
    return _solution("limited", rb, 0, B, f, fhb,
                     (float(np.degrees(xb[0])), float(np.degrees(xb[1]))), reason=reason)


# ----------------------------------------------------------------------------------------
# unlimited skid (eqs 10.1-10.4)
# ----------------------------------------------------------------------------------------

def _kkt_residual(M: np.ndarray, f: np.ndarray, X: np.ndarray):
    """Residual of eqs 10.4 for rows ``X = [iota; lambda]`` with per-row ``M`` (K, 3, n, n)
    and ``f`` (K, 3).  Returns the residual (K, n+3), ``sum lambda_j M_j`` and rows
    ``M_j iota`` (K, 3, n)."""
    n = M.shape[-1]
    io, lam = X[:, :n], X[:, n:]
    L = np.einsum("kj,kjab->kab", lam, M)
    r1 = io + np.einsum("kab,kb->ka", L, io)
    Mi = np.einsum("kjab,kb->kja", M, io)
    r2 = np.einsum("ka,kja->kj", io, Mi) - f
    return np.concatenate([r1, r2], axis=1), L, Mi


def newton_kkt(M: np.ndarray, f: np.ndarray, X0: np.ndarray, iters: int = 60,
               tol: float = 1e-12) -> tuple[np.ndarray, np.ndarray]:
    """Damped Newton-Raphson on the optimality conditions eqs 10.4, many problems at once.

    Unknowns per row ``x = [iota (n); lambda (3)]``; residual
    ``[iota + sum_j lambda_j M_j iota ; iota' M_j iota - f_j]`` (9 equations in 9 unknowns for
    six coils), Jacobian ``[[I + sum lambda_j M_j, M_j iota], [2 iota' M_j, 0]]``.  Each step
    is halved until the residual norm decreases (up to 10 times).

    Parameters
    ----------
    M : (K, 3, n, n) per-row ``M_j`` (scaled to order one by the caller)
    f : (K, 3) force per row
    X0 : (K, n+3) starts

    Returns
    -------
    X : (K, n+3) final iterates; rn : (K,) residual norms (inf if the iteration blew up)
    """
    n = M.shape[-1]
    X = X0.copy()
    r, L, Mi = _kkt_residual(M, f, X)
    rn = np.linalg.norm(r, axis=1)
    eye = np.eye(n)
    for _ in range(iters):
        act = np.flatnonzero(np.isfinite(rn) & (rn > tol))
        if act.size == 0:
            break
        K = act.size
        J = np.zeros((K, n + 3, n + 3))
        J[:, :n, :n] = eye + L[act]
        J[:, :n, n:] = np.swapaxes(Mi[act], 1, 2)
        J[:, n:, :n] = 2 * Mi[act]
        with np.errstate(all="ignore"):
            cond_ok = np.abs(np.linalg.det(J)) > 1e-300
            dx = np.zeros((K, n + 3))
            if np.any(cond_ok):
                dx[cond_ok] = np.linalg.solve(J[cond_ok], -r[act][cond_ok][..., None])[..., 0]
        Xa, ra = X[act], rn[act]
        step = np.ones(K)
        newX, newr = Xa.copy(), ra.copy()
        todo = np.ones(K, dtype=bool)
        for _ls in range(10):
            Xt = Xa[todo] + step[todo, None] * dx[todo]
            rt = np.linalg.norm(_kkt_residual(M[act][todo], f[act][todo], Xt)[0], axis=1)
            good = np.isfinite(rt) & (rt < ra[todo])
            idx = np.flatnonzero(todo)
            newX[idx[good]], newr[idx[good]] = Xt[good], rt[good]
            todo[idx[good]] = False
            step[todo] *= 0.5
            if not np.any(todo):
                break
        newr[todo] = np.inf                     # no descent: give this start up
        X[act], rn[act] = newX, newr
        r, L, Mi = _kkt_residual(M, f, X)
        rn = np.where(np.isfinite(rn), np.linalg.norm(r, axis=1), np.inf)
    return X, rn


def is_local_min(M: np.ndarray, X: np.ndarray, rtol: float = 1e-9) -> np.ndarray:
    """Second-order sufficient condition for the rows of :func:`newton_kkt`.

    The Hessian of the Lagrangian of eq 10.3, ``2 (I + sum lambda_j M_j)``, must be positive
    definite on the tangent space ``{v : iota' M_j v = 0, j = 1..3}`` of the constraints.
    ``M`` (K, 3, n, n), ``X`` (K, n+3); returns bool (K,).
    """
    n = M.shape[-1]
    io, lam = X[:, :n], X[:, n:]
    A = np.einsum("kjab,kb->kja", M, io)
    _, s, Vh = np.linalg.svd(A)
    ok_rank = s[:, -1] > 1e-10 * s[:, 0]
    Z = np.swapaxes(Vh[:, 3:, :], 1, 2)                  # (K, n, n-3)
    H = np.eye(n) + np.einsum("kj,kjab->kab", lam, M)
    ev = np.linalg.eigvalsh(np.einsum("kai,kab,kbj->kij", Z, H, Z))
    return ok_rank & (ev[:, 0] > rtol * np.maximum(1.0, np.abs(ev).max(axis=1)))


def _newton_starts(Ms: np.ndarray, f: np.ndarray, n_starts: int,
                   rng: np.random.Generator) -> np.ndarray:
    """Random starts for eqs 10.4: iota scaled so that its force along f_d has size one,
    lambda from least squares of the stationarity condition."""
    K = Ms.shape[0]
    n = Ms.shape[-1]
    Z = rng.standard_normal((K, n_starts, n))
    q = np.einsum("ksa,kjab,ksb->ksj", Z, Ms, Z)
    q = np.einsum("ksj,kj->ks", q, f)
    Z = Z / np.sqrt(np.abs(q))[..., None]
    A = np.einsum("kjab,ksb->ksaj", Ms, Z)               # columns M_j iota
    AtA = np.einsum("ksaj,ksai->ksji", A, A)
    Atz = np.einsum("ksaj,ksa->ksj", A, Z)
    lam = -np.linalg.solve(AtA + 1e-12 * np.eye(3), Atz[..., None])[..., 0]
    return np.concatenate([Z, lam], axis=-1)


def _distinct_minima(X: np.ndarray, cost: np.ndarray, n: int, rtol: float = 1e-4) -> list[int]:
    """Indices of rows of X that are distinct local minima up to the sign of iota (two rows
    are the same minimum if ``min |iota1 -+ iota2| <= rtol |iota1|``; the tolerance also
    merges points of the nearly flat valleys that symmetric points such as example 3.5
    have)."""
    keep: list[int] = []
    reps: list[np.ndarray] = []
    for k in np.argsort(cost):
        io = X[k, :n]
        tol = rtol * np.linalg.norm(io)
        if all(min(np.linalg.norm(io - r), np.linalg.norm(io + r)) > tol for r in reps):
            reps.append(io)
            keep.append(int(k))
    return keep


def _orient(i: np.ndarray, B: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Of the two equivalent current vectors +-i (same force, eq 4.12), the one whose stable
    dipole orientation ``m || B i`` is within 90 degrees of ``-f_d``."""
    s = np.sign(np.einsum("...k,...k->...", np.einsum("...kc,...c->...k", B, i), -f))
    s = np.where(s == 0, 1.0, s)
    return i * s[..., None]


def unlimited_skid(B: np.ndarray, D: np.ndarray, gamma: float, f_d: np.ndarray,
                   n_starts: int = 200, seed: int = 0) -> SkidSolution:
    """Cheapest currents with the seed orientation free (unlimited skid), eqs 10.1-10.4.

    Minimises ``J = iota'iota`` subject to ``iota' M_j iota = f_j`` (eq 10.2; ``M_j`` of eq
    4.15), equivalent to minimising ``C = i'i/|B i|`` (eq 10.1) in physical currents.  The
    Lagrange conditions (eq 10.4, 9 equations in 9 unknowns) are solved by damped
    Newton-Raphson (:func:`newton_kkt`) from ``n_starts`` random starts in one vectorized
    iteration; converged points are kept if they satisfy the second-order condition for a
    minimum (:func:`is_local_min`) and merged up to the sign of the whole vector (``-iota``
    gives the same force).  The global minimum is returned as physical currents
    ``i = iota |B iota|/gamma`` (eq 4.13 as corrected in :func:`physical_current`), with
    ``alpha = |B i|`` (T/N) and the skid angle between ``m || b`` and ``-f_d``.  Of the two
    signs the one with skid angle <= 90 degrees is returned (the other sign gives the same
    force with the seed turned over, skid angle 180 - that); ``n_minima`` counts the
    distinct local minima found and ``minima`` lists them.
    """
    B, D = _check_BD(B, D)
    gamma = _check_gamma(gamma)
    if B.ndim != 2:
        raise ConfigError("unlimited_skid takes one point: B (3, n), D (3, 3, n)")
    if isinstance(n_starts, bool) or not isinstance(n_starts, int | np.integer) or n_starts < 1:
        raise ConfigError(f"n_starts must be a positive integer, got {n_starts!r}")
    f = unit_vectors(f_d, "force direction")
    n = B.shape[-1]
    M = dipole_M(B, D)
    s = float(np.max(np.abs(M)))
    Ms = np.broadcast_to(M / s, (n_starts,) + M.shape)  # iota = iota_s/sqrt(s)
    fs = np.broadcast_to(f, (n_starts, 3))
    X0 = _newton_starts(Ms[:1], f[None], n_starts, np.random.default_rng(seed))[0]
    X, rn = newton_kkt(Ms, fs, X0)
    ok = (rn < 1e-10)
    ok[ok] = is_local_min(Ms[ok], X[ok])
    if not np.any(ok):
        from magsus.errors import InfeasibleError
        raise InfeasibleError("Newton-Raphson on eqs 10.4 found no local minimum from "
                              f"{n_starts} starts; increase n_starts")
    Xo = X[ok]
    J = np.sum(Xo[:, :n] ** 2, axis=1)
    keep = _distinct_minima(Xo, J, n)
    out = []
    for k in keep:
        iota = Xo[k, :n] / np.sqrt(s)
        i = _orient(physical_current(iota, B, gamma), B, f)
        b = B @ i
        out.append({"cost": float(i @ i), "J": float(iota @ iota),
                    "alpha": float(np.linalg.norm(b)),
                    "skid_angle_deg": float(angle_deg(b, -f)), "currents": i.tolist()})
    i = np.array(out[0]["currents"])
    b = B @ i
    return SkidSolution(
        mode="unlimited", currents=i, alpha=out[0]["alpha"], alpha_opt=out[0]["alpha"],
        status=STATUS_OK,
        reason=(f"global minimum of iota'iota (eq 10.2) over {len(out)} distinct local minima "
                f"found by Newton-Raphson from {n_starts} starts (eqs 10.4)"),
        skid_angle_deg=out[0]["skid_angle_deg"], field_direction=b / np.linalg.norm(b),
        force_direction=f, cost=out[0]["cost"], n_minima=len(out), minima=tuple(out))


def unlimited_skid_batch(B: np.ndarray, D: np.ndarray, gamma: float, f_d: np.ndarray,
                         n_starts: int = 12, seed: int = 0) -> dict[str, np.ndarray]:
    """Unlimited-skid global minima for many (point, direction) cases at once (workspace
    maps): Newton on eqs 10.4 from ``n_starts`` starts per case, all cases in one batch.

    ``B`` (K, 3, n), ``D`` (K, 3, 3, n), ``f_d`` (K, 3).  Returns a dict of arrays:
    ``currents`` (K, n) A/N (NaN where no start converged to a minimum), ``alpha`` (K,) T/N,
    ``skid_angle_deg`` (K,), ``cost`` (K,) i'i.  With few starts the result is the best
    minimum found, an upper bound on the global one.
    """
    B, D = _check_BD(B, D)
    gamma = _check_gamma(gamma)
    K, n = B.shape[0], B.shape[-1]
    f = np.broadcast_to(unit_vectors(f_d, "force direction"), (K, 3))
    M = dipole_M(B, D)
    s = np.max(np.abs(M), axis=(1, 2, 3))
    Ms = M / s[:, None, None, None]
    X0 = _newton_starts(Ms, f, n_starts, np.random.default_rng(seed)).reshape(-1, n + 3)
    Mrep = np.repeat(Ms, n_starts, axis=0)
    frep = np.repeat(f, n_starts, axis=0)
    X, rn = newton_kkt(Mrep, frep, X0, iters=60)
    ok = rn < 1e-9
    ok[ok] = is_local_min(Mrep[ok], X[ok])
    J = np.where(ok, np.sum(X[:, :n] ** 2, axis=1), np.inf).reshape(K, n_starts)
    best = np.argmin(J, axis=1)
    Xb = X.reshape(K, n_starts, n + 3)[np.arange(K), best, :n] / np.sqrt(s)[:, None]
    found = np.isfinite(J[np.arange(K), best])
    i = _orient(physical_current(Xb, B, gamma), B, f)
    i[~found] = np.nan
    b = np.einsum("kac,kc->ka", B, i)
    return {"currents": i, "alpha": np.linalg.norm(b, axis=1),
            "skid_angle_deg": angle_deg(b, -f), "cost": np.sum(i ** 2, axis=1)}


def sphere_points(n: int) -> np.ndarray:
    """``n`` nearly uniform unit vectors (Fibonacci sphere), shape (n, 3)."""
    k = np.arange(n) + 0.5
    z = 1 - 2 * k / n
    phi = np.pi * (3 - np.sqrt(5)) * k
    r = np.sqrt(1 - z ** 2)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def unlimited_cost_on_sphere(B: np.ndarray, D: np.ndarray, gamma: float, f_d: np.ndarray,
                             n_dir: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unlimited-skid cost as a function of the seed orientation ``n`` (unit, ``m = gamma n``).

    For a fixed orientation with ``b = a n`` (a > 0) the force condition
    ``D[p, gamma n] i = f_d`` and ``B i = a n`` are linear: ``i = p + a q`` with
    ``p = G^+ [f_d; 0]``, ``q = G^+ [0; n]`` (G of eq 10.9 with ``f_hat = -n``; ``G^+`` the
    inverse for six coils, the minimum-norm pseudo-inverse for more).  Eq 10.1,
    ``C = i'i / a = |p|^2/a + 2 p.q + a |q|^2``, is least at ``a = |p|/|q|`` where
    ``C = 2(|p||q| + p.q)``; minimising that over ``n`` is the unlimited-skid problem.

    Returns ``C`` ((A/N)^2 per T/N), ``a`` (T/N) and currents (A/N) for each ``n``
    (``C = inf`` where G is singular).
    """
    B, D = _check_BD(B, D)
    f = unit_vectors(f_d, "force direction")
    nd = unit_vectors(n_dir, "orientation")
    K = len(nd)
    G = g_matrix(np.broadcast_to(B, (K,) + B.shape), np.broadcast_to(D, (K,) + D.shape),
                 gamma, -nd)
    rhs = np.zeros((K, 6, 2))
    rhs[:, :3, 0] = f
    rhs[:, 3:, 1] = nd
    with np.errstate(all="ignore"):
        try:
            X = _min_norm_solve(G, rhs)
        except np.linalg.LinAlgError:
            X = np.einsum("kab,kbc->kac", np.linalg.pinv(G), rhs)
        p, q = X[..., 0], X[..., 1]
        pn, qn = np.linalg.norm(p, axis=1), np.linalg.norm(q, axis=1)
        C = 2 * (pn * qn + np.sum(p * q, axis=1))
        a = pn / qn
        cur = p + a[:, None] * q
    C = np.where(np.isfinite(C), C, np.inf)
    return C, a, cur


def unlimited_skid_sphere(B: np.ndarray, D: np.ndarray, gamma: float, f_d: np.ndarray,
                          n_grid: int = 20000) -> dict[str, Any]:
    """Independent check of :func:`unlimited_skid`: grid minimum of
    :func:`unlimited_cost_on_sphere` polished by Nelder-Mead over two angles.  Returns a dict
    with ``currents`` (A/N), ``alpha`` (T/N), ``cost`` (i'i), ``skid_angle_deg``."""
    from scipy.optimize import minimize

    f = unit_vectors(f_d, "force direction")
    pts = sphere_points(n_grid)
    C, _, _ = unlimited_cost_on_sphere(B, D, gamma, f, pts)
    n0 = pts[int(np.argmin(C))]

    def to_n(t):
        return np.array([np.sin(t[0]) * np.cos(t[1]), np.sin(t[0]) * np.sin(t[1]), np.cos(t[0])])

    t0 = np.array([np.arccos(np.clip(n0[2], -1, 1)), np.arctan2(n0[1], n0[0])])
    res = minimize(lambda t: unlimited_cost_on_sphere(B, D, gamma, f, to_n(t)[None])[0][0], t0,
                   method="Nelder-Mead", options={"xatol": 1e-10, "fatol": 1e-14,
                                                  "maxiter": 4000})
    nb = to_n(res.x)
    _, a, cur = unlimited_cost_on_sphere(B, D, gamma, f, nb[None])
    i = cur[0]
    return {"currents": i, "alpha": float(a[0]), "cost": float(i @ i),
            "C": float(res.fun), "skid_angle_deg": float(angle_deg(nb, -f))}
