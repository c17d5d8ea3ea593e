"""Quadratic actuators: forces f_j = i' M_j i with symmetric M_j (Meeker 1996, eq. 1.13, 3.15).

A :class:`QuadraticActuator` holds k symmetric n x n matrices. It evaluates forces and their
Jacobian for any number of current vectors at once, reduces the current space by a wiring
matrix K (failed or missing coils, coils wired in series, removal of the common null space;
eqs. 3.18-3.19) and changes the force frame (eqs. 6.13-6.14).

Units: whatever the matrices carry. Reluctance actuators built in SI give M_j in N/A^2 (or
N m/A^2 for a torque direction); the non-dimensional bearing of Appendix A gives
non-dimensional M_j.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from magsus.errors import ConfigError
from magsus.results import Serializable


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float, copy=True)
    a.setflags(write=False)
    return a


def symmetrize(M: np.ndarray) -> np.ndarray:
    """Symmetric part (M + M')/2 over the last two axes (Meeker 1996 eq. 4.15)."""
    M = np.asarray(M, dtype=float)
    return 0.5 * (M + np.swapaxes(M, -1, -2))


@dataclass(frozen=True, eq=False)
class QuadraticActuator(Serializable):
    """k force (or torque) directions f_j = i' M_j i over n currents.

    Parameters
    ----------
    M : array_like, shape (k, n, n)
        Symmetric force matrices (N/A^2 in SI; non-dimensional for the Appendix A bearing).
        Matrices that are not symmetric to 1e-9 (relative) are rejected with ConfigError:
        pass ``symmetrize(M)`` explicitly if only the quadratic form matters (eq. 4.15).
    directions : sequence of str, optional
        Names of the k directions (default "f1".."fk").
    currents : sequence of str, optional
        Names of the n independent currents (default "i1".."in").
    unit : str
        Unit of M (for display), default "N/A^2".

    Notes
    -----
    Meeker (1996) eqs. 1.13, 3.15: f_j = i' M_j i; eq. 5.21: df/di = 2H(i), H = [i'M_1; ...].
    """

    M: np.ndarray
    directions: tuple[str, ...] = ()
    currents: tuple[str, ...] = ()
    unit: str = "N/A^2"

    def __post_init__(self) -> None:
        M = np.asarray(self.M, dtype=float)
        if M.ndim == 2:
            M = M[None]
        if M.ndim != 3 or M.shape[1] != M.shape[2] or M.shape[0] < 1 or M.shape[1] < 1:
            raise ConfigError(f"M must have shape (k, n, n); got {M.shape}")
        if not np.all(np.isfinite(M)):
            raise ConfigError("M contains non-finite entries")
        scale = max(float(np.max(np.abs(M))), 1e-300)
        asym = float(np.max(np.abs(M - np.swapaxes(M, 1, 2))))
        if asym > 1e-9 * scale:
            raise ConfigError(
                f"M_j must be symmetric (max |M - M'| = {asym:.3g}); use "
                "symmetrize() if only the quadratic form matters"
            )
        object.__setattr__(self, "M", _readonly(symmetrize(M)))
        k, n = M.shape[0], M.shape[1]
        dirs = tuple(self.directions) or tuple(f"f{j + 1}" for j in range(k))
        curs = tuple(self.currents) or tuple(f"i{j + 1}" for j in range(n))
        if len(dirs) != k:
            raise ConfigError(f"{len(dirs)} direction names for k = {k} matrices")
        if len(curs) != n:
            raise ConfigError(f"{len(curs)} current names for n = {n} currents")
        object.__setattr__(self, "directions", dirs)
        object.__setattr__(self, "currents", curs)

    # ------------------------------------------------------------------ sizes
    @property
    def k(self) -> int:
        """Number of force directions."""
        return int(self.M.shape[0])

    @property
    def n(self) -> int:
        """Number of independent currents."""
        return int(self.M.shape[1])

    @property
    def scale(self) -> float:
        """Largest |entry| of the M_j (a size for relative tolerances)."""
        return float(np.max(np.abs(self.M))) or 1.0

    # --------------------------------------------------------------- evaluate
    def force(self, i: np.ndarray) -> np.ndarray:
        """Forces f_j = i' M_j i (eq. 3.15) for currents of shape (..., n); returns (..., k)."""
        i = self._check_currents(i)
        return np.einsum("...a,jab,...b->...j", i, self.M, i)

    def H(self, i: np.ndarray) -> np.ndarray:
        """H(i) = [i'M_1; ...; i'M_k] (eq. 5.21), shape (..., k, n)."""
        i = self._check_currents(i)
        return np.einsum("...a,jab->...jb", i, self.M)

    def jacobian(self, i: np.ndarray) -> np.ndarray:
        """df/di = 2 H(i) (eq. 5.21), shape (..., k, n)."""
        return 2.0 * self.H(i)

    def _check_currents(self, i: np.ndarray) -> np.ndarray:
        i = np.asarray(i, dtype=float)
        if i.shape[-1:] != (self.n,):
            raise ConfigError(
                f"current vectors must have last dimension n = {self.n}; got shape {i.shape}"
            )
        return i

    # ------------------------------------------------------------- reductions
    def reduce(self, K: np.ndarray, currents: Sequence[str] | None = None) -> QuadraticActuator:
        """Actuator in reduced currents iota with i = K iota: M_j -> K' M_j K (eqs. 3.18-3.19).

        Parameters
        ----------
        K : array_like, shape (n, m)
            Wiring matrix (identity with failed coils' columns removed, series couplings,
            or an orthonormal basis of the complement of the common null space).
        currents : sequence of str, optional
            Names of the m reduced currents.
        """
        K = np.asarray(K, dtype=float)
        if K.ndim != 2 or K.shape[0] != self.n or K.shape[1] < 1:
            raise ConfigError(f"K must have shape (n = {self.n}, m >= 1); got {K.shape}")
        Mr = np.einsum("am,jab,bp->jmp", K, self.M, K)
        return QuadraticActuator(
            Mr, self.directions, tuple(currents) if currents else (), self.unit
        )

    def without_coils(self, failed: Sequence[int]) -> tuple[QuadraticActuator, np.ndarray]:
        """Reduce by failed (zero-current) coils, 0-based indices (eq. 3.18).

        Returns the reduced actuator and its K (so that i = K iota).
        """
        K = failed_coil_matrix(self.n, failed)
        names = tuple(c for j, c in enumerate(self.currents) if j not in set(failed))
        return self.reduce(K, names), K

    def common_null_space(self, rtol: float = 1e-10) -> np.ndarray:
        """Orthonormal basis (n x w_hat) of the null space common to all M_j (section 6.2)."""
        stacked = self.M.reshape(self.k * self.n, self.n)
        return null_space(stacked, rtol)

    def without_common_null_space(
        self, rtol: float = 1e-10
    ) -> tuple[QuadraticActuator, np.ndarray]:
        """Reduce by an orthonormal K spanning the complement of the common null space.

        For a reluctance actuator with a coil on every pole this removes the one current
        vector that makes no gap flux (section 3, "a K with n-1 columns whose columns span
        the row space of N"). Returns the reduced actuator and K.
        """
        stacked = self.M.reshape(self.k * self.n, self.n)
        K = row_space(stacked, rtol)
        return self.reduce(K), K

    def in_frame(self, T: np.ndarray, directions: Sequence[str] | None = None) -> QuadraticActuator:
        """Forces in frame B, f_B = T f_A (eq. 6.13): M_B,j = sum_l T[j, l] M_A,l.

        Parameters
        ----------
        T : array_like, shape (k, k)
            Orthonormal transformation ^B T^A.
        """
        T = np.asarray(T, dtype=float)
        if T.shape != (self.k, self.k):
            raise ConfigError(f"T must be {self.k} x {self.k}; got {T.shape}")
        if not np.allclose(T @ T.T, np.eye(self.k), atol=1e-9):
            raise ConfigError("the frame change T must be orthonormal (eq. 6.13)")
        return QuadraticActuator(
            np.einsum("jl,lab->jab", T, self.M),
            tuple(directions) if directions else (),
            self.currents,
            self.unit,
        )


# ------------------------------------------------------------------- helpers
def null_space(A: np.ndarray, rtol: float = 1e-10) -> np.ndarray:
    """Orthonormal basis of the null space of A (columns), rank by SVD with relative rtol."""
    A = np.atleast_2d(np.asarray(A, dtype=float))
    _, s, vt = np.linalg.svd(A)
    tol = rtol * (s[0] if s.size else 0.0)
    r = int(np.sum(s > tol)) if s.size and s[0] > 0 else 0
    return vt[r:].T.copy()


def row_space(A: np.ndarray, rtol: float = 1e-10) -> np.ndarray:
    """Orthonormal basis of the row space of A (columns of an n x r matrix)."""
    A = np.atleast_2d(np.asarray(A, dtype=float))
    _, s, vt = np.linalg.svd(A)
    tol = rtol * (s[0] if s.size else 0.0)
    r = int(np.sum(s > tol)) if s.size and s[0] > 0 else 0
    return vt[:r].T.copy()


def gram_schmidt_rows(A: np.ndarray, rtol: float = 1e-10) -> np.ndarray:
    """Classical Gram-Schmidt of the rows of A, dropping dependent rows (Meeker eq. 3.24).

    Returns an n x r matrix whose columns are the orthonormalized rows, in order and with the
    sign of each original row (this reproduces the K printed in eq. 3.24 from the rows of
    the winding matrix N of eq. 3.20).
    """
    A = np.atleast_2d(np.asarray(A, dtype=float))
    cols: list[np.ndarray] = []
    scale = max(float(np.max(np.abs(A))), 1e-300)
    for row in A:
        v = row.copy()
        for q in cols:
            v -= (q @ v) * q
        nv = np.linalg.norm(v)
        if nv > rtol * scale * np.sqrt(A.shape[1]):
            cols.append(v / nv)
    if not cols:
        raise ConfigError("Gram-Schmidt: all rows are zero")
    return np.column_stack(cols)


def failed_coil_matrix(n: int, failed: Sequence[int]) -> np.ndarray:
    """K = identity with the columns of failed coils removed (eq. 3.18); 0-based indices."""
    failed = sorted(set(int(f) for f in failed))
    bad = [f for f in failed if f < 0 or f >= n]
    if bad:
        raise ConfigError(
            f"failed coil numbers out of range 1..{n}: {', '.join(str(b + 1) for b in bad)}"
        )
    keep = [j for j in range(n) if j not in failed]
    if not keep:
        raise ConfigError("every coil has failed: no current is left")
    return np.eye(n)[:, keep]


def series_matrix(n: int, groups: Sequence[Sequence[tuple[int, float]]]) -> np.ndarray:
    """K for coils wired in series (section 3): each group is one independent current.

    Parameters
    ----------
    n : int
        Number of coils.
    groups : sequence of sequences of (coil, sign)
        Group g drives coil c with current sign * iota_g (0-based coils); e.g. coils 1 and 2
        in reverse series: ``[[(0, 1), (1, -1)], [(2, 1)], ...]``. Coils in no group carry no
        current.
    """
    K = np.zeros((n, len(groups)))
    seen: set[int] = set()
    for g, members in enumerate(groups):
        for c, s in members:
            if not 0 <= c < n:
                raise ConfigError(f"series group {g + 1}: coil {c + 1} out of range 1..{n}")
            if c in seen:
                raise ConfigError(f"coil {c + 1} appears in more than one series group")
            seen.add(c)
            K[c, g] = s
    return K
