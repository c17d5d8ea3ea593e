"""Bias linearization from a common totally isotropic space (Meeker 1996, section 6.4,
Theorem 6.2, and section 8.1).

If a space spanned by the columns of P is totally isotropic for every force matrix
(``P'M_jP = 0``), the anti-symmetric matrices

    A_j = -P (P'P)^-1 P' M_j + M_j P (P'P)^-T P'                                  (eq. 6.31)

make ``M_j + A_j = B'D_j`` with ``G = [M_1 + A_1 | ... | M_k + A_k] = U' Lambda V`` (eqs.
6.33-6.36, ``B = U`` truncated at the rank, ``D_j`` the partition of ``Lambda V``), and every
solution of ``G[q] i = [q; f]`` with ``G[q] = [B; q'D_1; ...; q'D_k]`` (eqs. 6.29-6.30)
realizes the force ``f`` at bias ``q``: the min-norm solution gives the W of eq. 6.12
(:func:`analytic_W`).  Rows ``e_c'`` added to ``G[q]`` force zero current in failed coils
(section 8.1.1).  :func:`opposed_pole_P` gives the ready-made isotropic spaces of a symmetric
bearing with an even number of poles (eqs. 8.1-8.2) and :func:`is_symmetric_bearing` says
whether a bearing is one.

The problem, :class:`~magsus.inverse.bias.BiasLinearization` and the Newton route are in
:mod:`magsus.inverse.bias` (with :func:`~magsus.inverse.bias.find_isotropic_space`, the
numerical search for P, eq. 6.37).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.bias import BiasLinearization, bias_residual, check_M
from magsus.results import Serializable
from magsus.validate import real_array


def antisymmetric_A(M: np.ndarray, P: np.ndarray) -> np.ndarray:
    """A_j = -P(P'P)^-1 P' M_j + M_j P (P'P)^-T P' (Theorem 6.2, eq. 6.31); shape (k, n, n).

    ``P (P'P)^-1 P'`` is the orthogonal projector onto the span of P, formed as ``P P^+`` so
    that a P with dependent columns gives the same A as a basis of its span."""
    M = np.asarray(M, dtype=float)
    P = np.asarray(P, dtype=float)
    Pi = P @ np.linalg.pinv(P)
    return -np.einsum("ab,jbc->jac", Pi, M) + np.einsum("jab,bc->jac", M, Pi)


@dataclass(frozen=True, eq=False)
class IsotropicDecomposition(Serializable):
    """M_j + A_j = B' D_j for a common totally isotropic space P (eqs. 6.28, 6.33-6.36).

    Attributes
    ----------
    P : ndarray (n, p)
    A : ndarray (k, n, n)  anti-symmetric matrices of eq. 6.31
    G : ndarray (n, k n)   [M_1 + A_1 | ... | M_k + A_k] (eq. 6.33)
    B : ndarray (r, n)     U of the SVD G = U' Lambda V (eq. 6.35)
    D : ndarray (k, r, n)  partition of Lambda V (eq. 6.36)
    """

    P: np.ndarray
    A: np.ndarray
    G: np.ndarray
    B: np.ndarray
    D: np.ndarray

    _json_exclude = ("G",)

    def G_of_q(self, q: np.ndarray, failed: Sequence[int] = ()) -> np.ndarray:
        """G[q] = [B; q'D_1; ...; q'D_k] (eq. 6.30) plus rows e_c' for failed coils (8.1.1)."""
        q = np.atleast_1d(np.asarray(q, dtype=float))
        if q.shape != (self.B.shape[0],):
            raise ConfigError(f"q must have {self.B.shape[0]} entries (rows of B)")
        rows = [self.B, np.einsum("r,jrn->jn", q, self.D)]
        n = self.B.shape[1]
        if len(failed):
            rows.append(np.eye(n)[list(failed)])
        return np.vstack(rows)


def isotropic_decomposition(
    M: np.ndarray, P: np.ndarray, rtol: float = 1e-10
) -> IsotropicDecomposition:
    """Decompose M_j + A_j = B'D_j from a common totally isotropic P (Theorem 6.2).

    Meeker (1996) section 6.4: the anti-symmetric A_j of eq. 6.31
    (:func:`antisymmetric_A`), ``G = [M_1 + A_1 | ... | M_k + A_k]`` (eq. 6.33), its SVD
    ``G = U' Lambda V`` (eq. 6.35) truncated at rank r, ``B = U`` and ``D_j`` the partition
    of ``Lambda V`` (eq. 6.36). SVD signs are fixed by making the first nonzero entry of
    each row of B positive.

    Parameters
    ----------
    M : array_like, shape (k, n, n)
        Symmetric force matrices, ``f_j = i' M_j i`` (eq. 1.13 / 3.15), as given (not
        symmetrized): N/A^2 in SI or non-dimensional in the Meeker App. A units (forces in
        a b_sat^2/mu0, currents in g_o b_sat/(mu0 N)).
    P : array_like, shape (n, p)
        Basis of a common totally isotropic space (``P'M_jP = 0``), e.g. from
        :func:`opposed_pole_P` or :func:`find_isotropic_space`; any scale, columns may be
        dependent (only the span enters A_j).
    rtol : float
        Relative cutoff of the singular values of G for the rank r (``s > rtol s_max``).
        The isotropy check uses its own fixed tolerance:
        ``max |P'M_jP| <= 1e-9 max|M| max(1, max|P|^2)``.

    Returns
    -------
    IsotropicDecomposition
        ``P``, ``A`` (k, n, n) and ``G`` (n, k n) in the units of M; ``B`` (r, n) orthonormal
        rows, dimensionless; ``D`` (k, r, n) in the units of M.

    Raises
    ------
    ConfigError
        P not of n rows, not finite or of rank 0.
    InfeasibleError
        P is not totally isotropic for every M_j (P'M_jP != 0).
    """
    M = check_M(M)
    P = real_array(P, "P", ndim=(1, 2))
    if P.ndim == 1:
        P = P[:, None]
    if P.shape[0] != M.shape[1]:
        raise ConfigError(f"P must have n = {M.shape[1]} rows; got shape {P.shape}")
    if not np.all(np.isfinite(P)) or np.linalg.matrix_rank(P) == 0:
        raise ConfigError(
            "P must be finite and span at least one direction (its columns are "
            "a basis of the isotropic space)"
        )
    scale = max(float(np.max(np.abs(M))), 1e-300)
    iso = np.einsum("ai,jab,bk->jik", P, M, P)
    bad = float(np.max(np.abs(iso))) / (scale * max(1.0, float(np.max(np.abs(P))) ** 2))
    if bad > 1e-9:
        raise InfeasibleError(
            f"P is not a common totally isotropic space: max |P'M_jP| "
            f"relative to M is {bad:.3g} (Theorem 6.2 needs P'M_jP = 0)"
        )
    A = antisymmetric_A(M, P)
    S = M + A
    k, n = M.shape[0], M.shape[1]
    G = np.concatenate(list(S), axis=1)  # n x kn (eq. 6.33)
    u, s, vt = np.linalg.svd(G, full_matrices=False)
    r = int(np.sum(s > rtol * s[0])) if s.size and s[0] > 0 else 0
    B = u[:, :r].T
    # sign convention: first nonzero entry of each row of B positive (SVD signs are free)
    for t in range(r):
        idx = np.flatnonzero(np.abs(B[t]) > 1e-12)
        if idx.size and B[t, idx[0]] < 0:
            B[t] *= -1
            vt[t] *= -1
    LV = s[:r, None] * vt[:r]  # r x kn
    D = np.stack([LV[:, j * n : (j + 1) * n] for j in range(k)])
    return IsotropicDecomposition(P, A, G, B, D)


def analytic_W(
    M: np.ndarray, P: np.ndarray, q: np.ndarray | None = None, failed: Sequence[int] = ()
) -> BiasLinearization:
    """W from a common totally isotropic space P (Theorem 6.2, eqs. 6.29-6.36, 8.1.1).

    With G[q] (eq. 6.30), optionally augmented by e_c' rows forcing zero current in failed
    coils c (0-based), the min-norm solution of G[q] i = [q; f; 0] is
    i = G[q]^+ [q; f; 0]. Scaling q by the bias current, W = G[q]^+ [[q, 0], [0, I], [0, 0]]
    gives i = W [i_o; f/i_o] (eq. 6.12) with i_o = 1 at the chosen q.

    Parameters
    ----------
    q : array_like, optional
        The free vector of eq. 6.29 (default: ones).  It carries units (B i = q i_o, so W
        scales with q): for force matrices far from unit size choose q ~ 1/sqrt(max|M_j|),
        otherwise the W found is exact in theory but loses digits (``converged`` says so).

    Raises
    ------
    InfeasibleError
        G[q] (with the failed-coil rows) does not have full row rank: too many failed
        coils for this P, or a bad q.
    """
    M = check_M(M)
    k, n = M.shape[0], M.shape[1]
    m = float(np.max(np.abs(M))) if M.size else 0.0
    if not (np.isfinite(m) and m > 0):
        raise ConfigError("the force matrices M_j must be finite and not all zero")
    dec = isotropic_decomposition(M, P)
    r = dec.B.shape[0]
    qv = np.ones(r) if q is None else np.atleast_1d(real_array(q, "q", ndim=(0, 1)))
    Gq = dec.G_of_q(qv, failed)
    rows = Gq.shape[0]
    # rank test on G[q] with each row scaled to unit norm: G[q] mixes the orthonormal B with
    # q'D_j of the size of M (and unit failed-coil rows), so an unscaled singular-value ratio
    # would depend on the units of M
    rn = np.linalg.norm(Gq, axis=1, keepdims=True)
    sv = np.linalg.svd(Gq / np.where(rn > 0, rn, 1.0), compute_uv=False)
    if rows > n or sv[-1] <= 1e-10 * sv[0]:
        raise InfeasibleError(
            f"G[q] of eq. 6.30 ({rows} x {n}, with {len(failed)} failed-coil rows) does not "
            f"have full row rank: this isotropic space (dimension {np.linalg.matrix_rank(P)})"
            f" cannot carry {len(failed)} failed coils, or q is singular"
        )
    rhs = np.zeros((rows, k + 1))
    rhs[:r, 0] = qv
    rhs[r : r + k, 1:] = np.eye(k)
    W = np.linalg.pinv(Gq) @ rhs
    res = bias_residual(W, M)
    return BiasLinearization(
        W,
        res,
        "analytic",
        0,
        bool(res < 1e-9),
        f"Theorem 6.2 with P of rank {np.linalg.matrix_rank(P)}, {len(failed)} failed coil(s)",
        extra={"decomposition": dec, "q": qv},
    )


def opposed_pole_P(n: int, scheme: str = "opposed") -> np.ndarray:
    """Ready-made common isotropic spaces of a symmetric bearing with even n (section 8.1).

    Parameters
    ----------
    scheme : {"opposed", "pairs"}
        "opposed": columns e_j - e_{j+n/2} (opposite currents in opposed coils, case 1) and
        the ones vector (case 3): an n/2 + 1 dimensional space (eq. 8.1).
        "pairs": columns (e_j + e_{j+n/2}) - (e_{j+1} + e_{j+1+n/2}) over consecutive pairs
        (case 2) and the ones vector (the last P of eq. 8.2 for n = 8 uses these).
    """
    if n < 4 or n % 2:
        raise ConfigError(
            f"ready-made isotropic spaces need an even pole count >= 4 (got {n}, section 8.1)"
        )
    h = n // 2
    cols = []
    if scheme == "opposed":
        for j in range(h):
            c = np.zeros(n)
            c[j], c[j + h] = 1.0, -1.0
            cols.append(c)
    elif scheme == "pairs":
        if h % 2:
            raise ConfigError("the 'pairs' scheme needs n divisible by 4")
        for j in range(0, h, 2):
            c = np.zeros(n)
            c[[j, j + h]] = 1.0
            c[[j + 1, j + 1 + h]] = -1.0
            cols.append(c)
    else:
        raise ConfigError(f"unknown isotropic-space scheme {scheme!r} (opposed, pairs)")
    cols.append(np.ones(n))
    return np.column_stack(cols)


def is_symmetric_bearing(
    angles_deg: Sequence[float] | None, area: np.ndarray, turns: np.ndarray, gap: np.ndarray
) -> bool:
    """True for equal poles at equally spaced angles (the bearings of section 8.1)."""
    if angles_deg is None:
        return False
    a = np.sort(np.mod(np.asarray(angles_deg, dtype=float), 360.0))
    n = a.size
    d = np.diff(np.concatenate([a, [a[0] + 360.0]]))
    same = np.allclose(area, area[0]) and np.allclose(turns, turns[0]) and np.allclose(gap, gap[0])
    return bool(
        same
        and np.allclose(d, 360.0 / n, atol=1e-9)
        and np.all(np.diff(np.mod(np.asarray(angles_deg), 360.0)) > 0)
    )
