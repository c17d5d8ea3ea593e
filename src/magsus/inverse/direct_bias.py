"""The choice of the bias currents of a direct-optimal law by its slew rate (Meeker 1996,
section 9.1).

At ``f = 0`` (``i = i_o``, ``lambda = 0``) eq 7.6 gives the current rate per force rate
``di/df = (1/2) Q^-1 H' (H Q^-1 H')^-1`` with ``H = H[i_o] = [i_o' M_j]`` (eq 9.6, with the
factor 1/2 the printed equation omits); its largest singular value is the worst-direction
slew gain (eq 9.7), ``1 / (2 sigma_min[H[i_o]])`` for ``Q = I`` (eq 9.9).  The bias direction
that minimises it over unit vectors with ``u' M_j u = 0`` (eqs 9.8-9.9) is found by
multi-start SLSQP.
"""

from __future__ import annotations

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.direct_problem import _as_problem

# ---------------------------------------------------------------------------------------------
# choice of i_o (section 9.1)
# ---------------------------------------------------------------------------------------------


def slew_matrix(M, i_o, Q=None) -> np.ndarray:
    """Current rate per force rate at f = 0, ``di/df`` (Meeker 1996, eq 9.6).

    At f = 0, lambda = 0 and eq 7.6 gives ``di/df = (1/2) Q^-1 H' (H Q^-1 H')^-1`` with
    ``H = H[i_o] = [i'_o M_j]``.  Note: the printed eq 9.6 omits the factor 1/2 that comes from
    ``d(i'M_j i) = 2 i'M_j di``; it is included here (checked against the continuation).

    Returns
    -------
    (n, k) array
    """
    M, i_o, Q = _as_problem(M, i_o, Q)
    H = np.einsum("b,jab->ja", i_o, M)
    Qi = np.linalg.inv(Q)
    return 0.5 * Qi @ H.T @ np.linalg.inv(H @ Qi @ H.T)


def slew_gain(M, i_o, Q=None) -> float:
    """Worst-direction current slew per unit force slew at f = 0 (eq 9.7):
    ``sigma_max[di/df]``; for Q = I this is ``1 / (2 sigma_min[H[i_o]])`` (eq 9.9)."""
    return float(np.linalg.svd(slew_matrix(M, i_o, Q), compute_uv=False).max())


def bias_direction_search(M, starts: int = 20, rng=0, tol: float = 1e-10):
    """Bias direction with the smallest worst-case slew at f = 0, Q = I (eqs. 9.8-9.9).

    Maximizes ``sigma_min(H[u])`` over unit vectors u with ``u' M_j u = 0`` (eq. 9.9) by
    SLSQP in epigraph form (maximize t s.t. all principal minors of ``H H' - t I`` >= 0, which
    is smooth where the singular values coalesce), from ``starts`` random starts.

    Returns
    -------
    (u, sigma_min, slew_gain): best unit direction, its sigma_min(H) and 1/(2 sigma_min).
    """
    from itertools import combinations

    from scipy.optimize import minimize

    M, _, _ = _as_problem(M, np.zeros(np.shape(M)[-1]))
    k, n, _ = M.shape
    if k > 4:
        raise ConfigError("bias_direction_search supports k <= 4")
    gen = np.random.default_rng(rng)
    subsets = [c for r in range(1, k + 1) for c in combinations(range(k), r)]

    def minors(z):
        u, t = z[:n], z[n]
        H = np.einsum("a,jab->jb", u, M)
        G = H @ H.T - t * np.eye(k)
        return np.array([np.linalg.det(G[np.ix_(c, c)]) for c in subsets])

    cons = [
        {
            "type": "eq",
            "fun": lambda z: np.concatenate(
                [np.einsum("a,jab,b->j", z[:n], M, z[:n]), [z[:n] @ z[:n] - 1]]
            ),
        },
        {"type": "ineq", "fun": minors},
    ]
    best = None
    for _ in range(starts):
        u0 = gen.normal(size=n)
        u0 /= np.linalg.norm(u0)
        r = minimize(
            lambda z: -z[n],
            np.concatenate([u0, [0.0]]),
            constraints=cons,
            method="SLSQP",
            options={"ftol": 1e-14, "maxiter": 1000},
        )
        u = r.x[:n] / np.linalg.norm(r.x[:n])
        if np.abs(np.einsum("a,jab,b->j", u, M, u)).max() > 1e-8:
            continue
        sv = float(np.linalg.svd(np.einsum("a,jab->jb", u, M), compute_uv=False)[-1])
        if best is None or sv > best[1]:
            best = (u, sv)
    if best is None or best[1] <= tol:
        raise InfeasibleError(
            "no bias direction with i_o'M_j i_o = 0 and rank H = k found (Theorem 5.2)"
        )
    return best[0], best[1], 0.5 / best[1]
