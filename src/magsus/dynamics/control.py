"""A thin layer over python-control: controllability/observability ranks with a stated
tolerance, pole placement and LQR.

Ranks are computed from the singular values of the (scaled) controllability matrix; the
tolerance used is returned with the rank so a report can say what "full rank" meant.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from magsus.results import Result


@dataclass(frozen=True)
class RankResult(Result):
    """Numerical rank of a matrix and how it was decided.

    Attributes
    ----------
    rank : int
        Number of singular values above ``tol``.
    full : int
        The rank needed (number of states).
    tol : float
        Absolute threshold on the singular values.
    singular_values : numpy.ndarray
        All singular values, descending.
    status : str
        One of :attr:`STATUSES`: "full-rank" (``is_full``) or "rank-deficient".
    message : str
        The rank, the rank needed and the tolerance, in words.
    """

    STATUSES = {
        "full-rank": "the rank equals the number of states",
        "rank-deficient": "the rank is below the number of states",
    }
    OK = frozenset({"full-rank"})
    _json_extra = ("is_full",)

    rank: int
    full: int
    tol: float
    singular_values: np.ndarray

    @property
    def is_full(self) -> bool:
        return self.rank == self.full

    @property
    def status(self) -> str:
        """The status from ``is_full``: "full-rank" or "rank-deficient"."""
        return "full-rank" if self.is_full else "rank-deficient"

    @property
    def message(self) -> str:
        """The rank found and needed, and the singular-value threshold."""
        return (
            f"rank {self.rank} of {self.full} needed (singular values above "
            f"{self.tol:.3g} count as nonzero)"
        )


def numerical_rank(mat: np.ndarray, full: int, rtol: float | None = None) -> RankResult:
    """Rank of ``mat`` by SVD with relative tolerance ``rtol`` (default n * eps * 10).

    Raises
    ------
    magsus.errors.InfeasibleError
        When ``mat`` has non-finite entries (e.g. a controllability matrix that overflowed
        because the model's values are far outside a physical range): no rank exists then.
    """
    mat = np.asarray(mat, dtype=float)
    if not np.all(np.isfinite(mat)):
        from magsus.errors import InfeasibleError

        raise InfeasibleError(
            "rank test impossible: the matrix has non-finite entries "
            "(overflow; the system's values are outside any physical range)"
        )
    s = np.linalg.svd(mat, compute_uv=False)
    if rtol is None:
        rtol = max(mat.shape) * np.finfo(float).eps * 10
    tol = float(rtol * (s[0] if s.size else 0.0))
    return RankResult(int(np.sum(s > tol)), int(full), tol, s)


def _balance(a: np.ndarray) -> np.ndarray:
    """Diagonal state scaling that makes rank tests independent of units."""
    a = np.asarray(a, dtype=float)
    try:
        from scipy.linalg import matrix_balance

        _, t = matrix_balance(a, permute=False, separate=True)
        return np.asarray(t[0] if isinstance(t, tuple) else np.diag(t), dtype=float)
    except Exception:  # pragma: no cover
        return np.ones(a.shape[0])


def controllability_rank(a: np.ndarray, b: np.ndarray, rtol: float | None = None) -> RankResult:
    """Rank of the controllability matrix [B, AB, ..., A^(n-1)B] (``control.ctrb``).

    The state is first scaled by the balancing transformation of ``a`` so that mixed units
    (metres and radians, positions and rates) do not make the test depend on units.
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    with np.errstate(over="ignore", invalid="ignore"):  # overflow: numerical_rank says so
        d = _balance(a)
        ab = a * d[None, :] / d[:, None]
        bb = b / d[:, None]
        c = control.ctrb(ab, bb)
        c = c / np.linalg.norm(c, axis=0, keepdims=True).clip(min=np.finfo(float).tiny)
    return numerical_rank(c, a.shape[0], rtol if rtol is not None else 1e-9)


def observability_rank(a: np.ndarray, c: np.ndarray, rtol: float | None = None) -> RankResult:
    """Rank of the observability matrix (dual of :func:`controllability_rank`)."""
    return controllability_rank(np.asarray(a).T, np.asarray(c).T, rtol)


def _check_controllable(a: np.ndarray, b: np.ndarray) -> None:
    rk = controllability_rank(a, b)
    if not rk.is_full:
        from magsus.errors import InfeasibleError

        raise InfeasibleError(
            f"the pair (A, B) is not controllable (rank {rk.rank} of "
            f"{rk.full}); pole placement impossible"
        )


def place(a: np.ndarray, b: np.ndarray, poles) -> np.ndarray:
    """State-feedback gain ``K`` for ``u = -K x`` placing the eigenvalues of ``A - B K``.

    Single input: Ackermann's formula (``control.acker``; exact for repeated poles).
    Several inputs: python-control's ``place`` (Tits-Yang robust method; a pole may repeat
    at most rank(B) times).  The pair is first checked with :func:`controllability_rank`.

    Parameters
    ----------
    a : (n, n) array
    b : (n,) or (n, m) array
    poles : n complex numbers (conjugate pairs), 1/s

    Returns
    -------
    K : (m, n) ndarray

    Raises
    ------
    magsus.errors.InfeasibleError
        When (A, B) is not controllable.
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    b = b.reshape(-1, 1) if b.ndim == 1 else b
    _check_controllable(a, b)
    try:
        if b.shape[1] == 1:
            return np.asarray(control.acker(a, b, poles), dtype=float).reshape(1, -1)
        return np.asarray(control.place(a, b, poles), dtype=float)
    except ValueError as exc:  # python-control's own rank or multiplicity test
        from magsus.errors import InfeasibleError

        why = "" if b.shape[1] == 1 else ", or a pole repeats more often than B has inputs"
        raise InfeasibleError(
            f"pole placement failed ({exc}): the pair (A, B) is controllable only to "
            f"within round-off (badly scaled: a state or an input far from the others){why}"
        ) from None


def lqr(
    a: np.ndarray, b: np.ndarray, q: np.ndarray, r: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """LQR gain ``K`` (``u = -K x``) and the closed-loop poles for weights ``Q``, ``R``
    (``control.lqr``)."""
    k, _, ev = control.lqr(a, b, q, r)
    return np.asarray(k, dtype=float), np.asarray(ev)


def closed_loop_poles(
    a: np.ndarray, b: np.ndarray, k: np.ndarray, sign: float = -1.0
) -> np.ndarray:
    """Eigenvalues of ``A + sign B K`` (``sign = -1`` for ``u = -K x``), sorted by real
    part then imaginary part."""
    ev = np.linalg.eigvals(np.asarray(a) + sign * (np.asarray(b) @ np.asarray(k)))
    return ev[np.lexsort((ev.imag, ev.real))]


def pole_distance(actual, target) -> float:
    """Largest distance (1/s) between two pole sets under the best matching (all
    permutations up to 8 poles; sorted sets beyond)."""
    from itertools import permutations

    a = np.asarray(actual)
    t = np.asarray(target)
    if len(a) <= 8:
        return float(min(np.max(np.abs(a[list(p)] - t)) for p in permutations(range(len(a)))))
    return float(np.max(np.abs(np.sort_complex(a) - np.sort_complex(t))))
