"""Realizability of arbitrary forces by a quadratic actuator (Meeker 1996, ch. 5 and 6.2).

Each test returns a :class:`Verdict` (holds / reason / evidence), never a bare boolean:

* :func:`diagonal_test` - Prop. 5.3 for diagonal M_j as a linear-programming feasibility
  problem in the squared currents e = i^2 (eqs. 5.2-5.10).
* :func:`pencil_test` - Theorem 5.1 for k = 2: c_1 M_1 + c_2 M_2 indefinite for all (c_1, c_2),
  tested at the zero crossings of the eigenvalues (section 5.2.1), including the pencil whose
  determinant vanishes identically (the zero eigenvalues are factored out).
* :func:`bias_vector_test` - Theorem 5.2 (finite slew rate): a bias vector i_o with
  i_o'M_j i_o = 0 and rank H[i_o] = k, by the minimum-norm Newton iteration of eqs. 5.38-5.41
  from several random starts.
* :func:`isotropic_dimension_test` - Theorem 6.1, the necessary condition for bias
  linearization: every combination of the M_j has a maximal totally isotropic space of
  dimension w >= k + w_hat.

Length: one module for the four realizability tests of Meeker ch. 5-6 (Prop 5.3, Theorems
5.1, 5.2, 6.1) and the report that combines them; each test is one function, and splitting
them apart would separate a verdict from the tests it is combined with.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magsus.errors import ConfigError
from magsus.results import Result


@dataclass(frozen=True)
class Verdict(Result):
    """Outcome of one realizability condition.

    Attributes
    ----------
    condition : str
        Which result was tested ("Prop 5.3", "Theorem 5.1", "Theorem 5.2", "Theorem 6.1").
    holds : bool or None
        True: satisfied; False: violated; None: not applicable (e.g. M not diagonal).
    reason : str
        Why, in words a user can act on.
    exact : bool
        True when the verdict is a proof within round-off (LP certificate, inertia at all
        critical points, a bias vector found); False when it rests on a numerical search
        failing (Theorem 5.2 with no i_o found) or on sampling (k > 2).
    evidence : dict
        Numbers behind the verdict (critical s values, i_o, residuals ...).
    status : str
        One of :attr:`STATUSES`, from ``holds``: "holds" (True), "fails" (False) or
        "not-applicable" (None). ``ok`` is True for "holds" only.
    message : str
        ``reason``.
    """

    STATUSES = {
        "holds": "the condition is satisfied",
        "fails": "the condition is violated",
        "not-applicable": "the condition does not apply (e.g. the M_j are not "
        "diagonal for Prop 5.3)",
    }
    OK = frozenset({"holds"})
    _json_extra = ("status",)

    condition: str
    holds: bool | None
    reason: str
    exact: bool = True
    evidence: dict[str, Any] = field(default_factory=dict)

    def __bool__(self) -> bool:  # pragma: no cover - convenience only
        return bool(self.holds)

    @property
    def status(self) -> str:
        """The status from ``holds``: "holds", "fails" or "not-applicable"."""
        return {True: "holds", False: "fails"}.get(self.holds, "not-applicable")

    @property
    def message(self) -> str:
        """The ``reason`` (the protocol's name for it)."""
        return self.reason


def _as_M(M: Any) -> np.ndarray:
    M = np.asarray(getattr(M, "M", M), dtype=float)
    if M.ndim == 2:
        M = M[None]
    if M.ndim != 3 or M.shape[1] != M.shape[2]:
        raise ConfigError(f"M must have shape (k, n, n); got {M.shape}")
    return M


def inertia(S: np.ndarray, rtol: float = 1e-9, scale: float | None = None) -> tuple[int, int, int]:
    """(n_plus, n_minus, n_zero) of a symmetric matrix with a relative zero tolerance."""
    ev = np.linalg.eigvalsh(S)
    sc = scale if scale is not None else max(float(np.max(np.abs(ev))), 1e-300)
    tol = rtol * sc
    return int(np.sum(ev > tol)), int(np.sum(ev < -tol)), int(np.sum(np.abs(ev) <= tol))


def max_isotropic_dimension(S: np.ndarray, rtol: float = 1e-9, scale: float | None = None) -> int:
    """w = min(n+, n-) + n0: dimension of a maximal totally isotropic space (section 6.2)."""
    p, m, z = inertia(S, rtol, scale)
    return min(p, m) + z


# ------------------------------------------------------------ Prop 5.3 (LP)
def diagonal_test(M: Any, rtol: float = 1e-12) -> Verdict:
    """Prop. 5.3: all forces from diagonal M_j, as an LP in e = i.^2 >= 0 (eqs. 5.2-5.10).

    Every force f = K e (K = stacked diagonals, eq. 5.2) is realizable with e >= 0 iff
    rank K = k and a bias e_b > 0 (all components) with K e_b = 0 exists: the LP
    "find e >= 1 with K e = 0" is feasible. This is Prop. 5.3 without choosing the partition
    K = [K_1 | K_2] (eq. 5.4) in advance.

    Parameters
    ----------
    M : (k, n, n) or (n, n) array_like, or an object with an attribute ``M``
        Force matrices, ``f_j = i' M_j i`` (Meeker 1996 eq. 1.13 / 3.15): N/A^2 in SI or the
        non-dimensional App.-A units (force a b_sat^2/mu0 per (g_o b_sat/(mu0 N))^2); the
        test is invariant to the unit (tolerances are relative to ``max |M|``).
    rtol : float
        Off-diagonal entries <= ``rtol max |M|`` count as zero (default 1e-12); the rank of K
        uses the fixed tolerance 1e-10 max |M|.

    Returns
    -------
    Verdict
        ``condition`` "Prop 5.3"; ``holds`` None if some M_j is not diagonal, False if
        rank K < k or the LP is infeasible, True with ``evidence`` ``bias_squares`` (e_b,
        scaled so that min e_b >= 1: any positive multiple works, current^2 units of M) and
        ``bias_currents`` (sqrt(e_b), one sign choice per coil). Always ``exact``.

    Raises
    ------
    ConfigError
        ``M`` not of shape (k, n, n).
    """
    from scipy.optimize import linprog

    M = _as_M(M)
    k, n = M.shape[0], M.shape[1]
    scale = max(float(np.max(np.abs(M))), 1e-300)
    off = M - np.einsum("jaa->ja", M)[:, :, None] * np.eye(n)
    if np.max(np.abs(off)) > rtol * scale:
        return Verdict("Prop 5.3", None, "not applicable: the M_j are not diagonal", True)
    Kd = np.einsum("jaa->ja", M)
    rank = int(np.linalg.matrix_rank(Kd, tol=1e-10 * scale))
    if rank < k:
        return Verdict(
            "Prop 5.3",
            False,
            f"rank of the diagonals K is {rank} < k = {k}: forces outside the "
            "range of K cannot be made (Prop. 5.2)",
            True,
            {"rank": rank},
        )
    res = linprog(
        np.zeros(n), A_eq=Kd / scale, b_eq=np.zeros(k), bounds=[(1.0, None)] * n, method="highs"
    )
    if res.status == 0:
        e = res.x
        return Verdict(
            "Prop 5.3",
            True,
            "a strictly positive bias e_b = i_b^2 with K e_b = 0 exists (LP "
            "feasible), so every f = K e has e >= 0",
            True,
            {"bias_squares": e.tolist(), "bias_currents": np.sqrt(e).tolist()},
        )
    return Verdict(
        "Prop 5.3",
        False,
        "no strictly positive e_b with K e_b = 0 (LP infeasible): some force "
        "direction needs a negative squared current",
        True,
        {"lp_status": res.status},
    )


# --------------------------------------------------------- Theorem 5.1 (k=2)
def _pencil_critical_angles(
    M1: np.ndarray, M2: np.ndarray, rtol: float = 1e-9
) -> tuple[np.ndarray, int, np.ndarray]:
    """Angles theta in [0, pi) where an eigenvalue of cos M1 + sin M2 crosses zero.

    The generic number z of zero eigenvalues (the pencil's identically-zero part) is
    factored out (section 5.2.1): p(theta) = e_{n-z}(eig Q(theta)), the product-sum of the
    n - z nonzero eigenvalues, is a homogeneous polynomial of degree n - z in (cos, sin);
    its coefficients are fitted from samples and its real roots are the crossings.
    Returns (angles, z, coefficients in s = tan theta, highest power first).
    """
    n = M1.shape[0]
    scale = max(float(np.max(np.abs(M1))), float(np.max(np.abs(M2))), 1e-300)
    rng = np.random.default_rng(12345)
    th_r = rng.uniform(0, np.pi, 7)
    ranks = [
        np.linalg.matrix_rank(np.cos(t) * M1 + np.sin(t) * M2, tol=rtol * scale * n) for t in th_r
    ]
    r = max(ranks)
    z = n - r
    if r == 0:
        return np.array([]), z, np.zeros(1)
    # sample p(theta) = e_r(eigenvalues) at many angles, fit the r+1 coefficients of
    # sum_m a_m cos^(r-m) sin^m by least squares (well conditioned on the circle)
    ns = 4 * (r + 1)
    th = (np.arange(ns) + 0.5) * np.pi / ns
    vals = np.empty(ns)
    for t_i, t in enumerate(th):
        ev = np.linalg.eigvalsh(np.cos(t) * M1 + np.sin(t) * M2) / scale
        ev = ev[np.argsort(np.abs(ev))][z:]  # drop the z identically-zero ones
        vals[t_i] = np.prod(ev)
    m = np.arange(r + 1)
    Vd = np.cos(th)[:, None] ** (r - m) * np.sin(th)[:, None] ** m
    coef, *_ = np.linalg.lstsq(Vd, vals, rcond=None)
    cs = np.max(np.abs(coef)) or 1.0
    angles: list[float] = []
    a = coef / cs
    # roots with cos != 0: polynomial in s = tan(theta): sum_m a_m s^m
    poly = a[::-1]  # highest power first
    while poly.size > 1 and abs(poly[0]) < 1e-10:
        poly = poly[1:]
        if not any(np.isclose(x, np.pi / 2) for x in angles):
            angles.append(np.pi / 2)  # root at cos = 0 (s = infinity)
    if poly.size > 1:
        for s in np.roots(poly):
            if abs(s.imag) <= 1e-7 * max(1.0, abs(s)):
                angles.append(float(np.mod(np.arctan(s.real), np.pi)))
    return np.sort(np.array(angles)), z, coef


def pencil_test(M: Any, rtol: float = 1e-9) -> Verdict:
    """Theorem 5.1 for two directions: c_1 M_1 + c_2 M_2 indefinite for every (c_1, c_2).

    The inertia of Q(theta) = cos(theta) M_1 + sin(theta) M_2 changes only where an
    eigenvalue crosses zero (section 5.2.1, eq. 5.20); Q is checked at every crossing and
    at a point inside every interval between crossings. When det Q vanishes identically
    (the example of section 5.2.1) the generic zero eigenvalues are factored out first.
    Necessary for all forces (and, for n > 2, sufficient [AYT84]).

    For k != 2 it falls back to sampling 4000 random combinations plus the unit vectors
    (seed 7; ``exact`` False when no semidefinite one is found for k > 2; for k = 1 the
    samples are +-M_1 and the verdict is exact).

    Parameters
    ----------
    M : (k, n, n) or (n, n) array_like, or an object with an attribute ``M``
        Force matrices, ``f_j = i' M_j i`` (Meeker 1996 eq. 1.13 / 3.15): N/A^2 in SI or the
        non-dimensional App.-A units (force a b_sat^2/mu0 per (g_o b_sat/(mu0 N))^2); the
        test is invariant to the unit (tolerances are relative to ``max |M|``).
    rtol : float
        Relative zero tolerance of the eigenvalues: ``|lambda| <= rtol n max |M|`` counts as
        zero (also for the rank that finds identically-zero eigenvalues).

    Returns
    -------
    Verdict
        ``condition`` "Theorem 5.1"; ``holds`` False with ``evidence["c"]`` = (c1, c2) of a
        semidefinite combination, else True; ``evidence`` also holds the critical angles
        theta (rad, in [0, pi)) and the number of identically-zero eigenvalues.

    Raises
    ------
    ConfigError
        ``M`` not of shape (k, n, n).
    """
    M = _as_M(M)
    if M.shape[0] != 2:
        return _sampled_indefinite(M, rtol)
    M1, M2 = M
    n = M1.shape[0]
    scale = max(float(np.max(np.abs(M))), 1e-300)
    crit, z, coef = _pencil_critical_angles(M1, M2, rtol)
    pts = np.concatenate([crit, [0.0]])
    pts = np.sort(np.mod(pts, np.pi))
    ext = np.concatenate([pts, [pts[0] + np.pi]])
    mids = 0.5 * (ext[:-1] + ext[1:])
    test = np.concatenate([pts, mids])
    for t in test:
        Q = np.cos(t) * M1 + np.sin(t) * M2
        p, m_, _ = inertia(Q, rtol, scale * n)
        if p == 0 or m_ == 0:
            c = (float(np.cos(t)), float(np.sin(t)))
            kind = "positive" if m_ == 0 else "negative"
            return Verdict(
                "Theorem 5.1",
                False,
                f"the pencil c1*M1 + c2*M2 is {kind} semidefinite at (c1, c2) = "
                f"({c[0]:.4g}, {c[1]:.4g}): forces f with f'(c1, c2) "
                f"{'<' if m_ == 0 else '>'} 0 cannot be produced",
                True,
                {
                    "c": list(c),
                    "critical_angles_rad": crit.tolist(),
                    "generic_zero_eigenvalues": int(z),
                },
            )
    return Verdict(
        "Theorem 5.1",
        True,
        (
            "c1*M1 + c2*M2 is indefinite at every angle (no eigenvalue crosses zero)"
            if crit.size == 0
            else f"c1*M1 + c2*M2 is indefinite at the {crit.size} eigenvalue zero crossing"
            f"{'s' if crit.size > 1 else ''} and between them"
        )
        + (f" ({z} identically-zero eigenvalue(s) factored out, section 5.2.1)" if z else ""),
        True,
        {"critical_angles_rad": crit.tolist(), "generic_zero_eigenvalues": int(z)},
    )


def _sampled_indefinite(M: np.ndarray, rtol: float, samples: int = 4000) -> Verdict:
    """Theorem 5.1 necessary condition for k > 2 by sampling combinations (not a proof)."""
    k = M.shape[0]
    scale = max(float(np.max(np.abs(M))), 1e-300)
    rng = np.random.default_rng(7)
    C = rng.standard_normal((samples, k))
    C = np.vstack([np.eye(k), C / np.linalg.norm(C, axis=1, keepdims=True)])
    ev = np.linalg.eigvalsh(np.einsum("sj,jab->sab", C, M))
    tol = rtol * scale * M.shape[1]
    semidef = (ev[:, -1] <= tol) | (ev[:, 0] >= -tol)
    if np.any(semidef):
        c = C[np.argmax(semidef)]
        return Verdict(
            "Theorem 5.1",
            False,
            f"the combination sum c_j M_j with c = {np.round(c, 4).tolist()} is "
            "semidefinite: not every force can be produced",
            True,
            {"c": c.tolist()},
        )
    if k == 1:  # the only combinations are +-M_1, both among the samples: exact
        return Verdict(
            "Theorem 5.1",
            True,
            "M_1 is indefinite (k = 1: exact)",
            True,
            {"samples": int(C.shape[0])},
        )
    return Verdict(
        "Theorem 5.1",
        True,
        f"all {C.shape[0]} sampled combinations sum c_j M_j are indefinite "
        f"(k = {k} > 2: sampled, necessary condition only)",
        False,
        {"samples": int(C.shape[0])},
    )


# ------------------------------------------------------- Theorem 5.2 (Newton)
def newton_bias_vector(
    M: np.ndarray, i0: np.ndarray, tol: float = 1e-13, max_iter: int = 100
) -> tuple[np.ndarray, float, int]:
    """Modified Newton-Raphson for i_o (eqs. 5.38-5.41) from one start.

    F[i] = (i'M_1 i, ..., i'M_k i, i'i - 1); H_hat = [H; i'];
    delta i = -(1/2) H_hat' (H_hat H_hat')^-1 F (min-norm step, via least squares).
    Returns (i, max |F|, iterations).
    """
    M = _as_M(M)
    i = np.asarray(i0, dtype=float) / max(np.linalg.norm(i0), 1e-300)
    scale = max(float(np.max(np.abs(M))), 1e-300)
    Ms = M / scale
    F = np.append(np.einsum("a,jab,b->j", i, Ms, i), i @ i - 1.0)
    it = 0
    for it in range(1, max_iter + 1):
        if np.max(np.abs(F)) < tol:
            break
        Hh = np.vstack([np.einsum("a,jab->jb", i, Ms), i[None]])
        di = -0.5 * np.linalg.lstsq(Hh, F, rcond=None)[0]
        i = i + di
        F = np.append(np.einsum("a,jab,b->j", i, Ms, i), i @ i - 1.0)
        if not np.all(np.isfinite(F)):
            return i, np.inf, it
    return i, float(np.max(np.abs(F))), it


def bias_vector_test(
    M: Any, starts: int = 20, rng: np.random.Generator | int | None = 0, rank_rtol: float = 1e-6
) -> Verdict:
    """Theorem 5.2: all forces with finite slew rate iff a bias vector i_o exists.

    i_o'M_j i_o = 0 for all j and H[i_o] = [i_o'M_1; ...; i_o'M_k] of rank k. Searched by the
    Newton iteration of eqs. 5.38-5.41 from ``starts`` random unit vectors; a converged point
    counts only if sigma_min(H)/max|M| > ``rank_rtol``. Finding one proves the condition;
    finding none is strong numerical evidence against it (``exact`` False), and isotropic
    points found with a rank-deficient H are reported (the eq. 5.22 case: i = (0, 0, 1)).
    """
    M = _as_M(M)
    k, n = M.shape[0], M.shape[1]
    scale = max(float(np.max(np.abs(M))), 1e-300)
    gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng)
    deficient: list[tuple[np.ndarray, float]] = []
    for s in range(starts):
        i, res, it = newton_bias_vector(M, gen.standard_normal(n))
        if res > 1e-10:
            continue
        H = np.einsum("a,jab->jb", i, M)
        smin = float(np.linalg.svd(H, compute_uv=False)[-1]) if k <= n else 0.0
        if smin > rank_rtol * scale:
            i = i * np.sign(i[np.argmax(np.abs(i))])
            return Verdict(
                "Theorem 5.2",
                True,
                f"bias vector i_o found (start {s + 1}, {it} Newton steps): i_o'M_j i_o = 0 "
                f"to {res:.1e} and H[i_o] has rank {k} (sigma_min/|M| = {smin / scale:.3g})",
                True,
                {"i_o": i.tolist(), "sigma_min_H": smin, "residual": res, "start": s + 1},
            )
        deficient.append((i, smin))
    if deficient:
        i, smin = deficient[0]
        return Verdict(
            "Theorem 5.2",
            False,
            f"no bias vector with rank-{k} H[i_o] in {starts} Newton starts (eqs. 5.38-5.41); "
            f"the isotropic vectors found (e.g. i = {(np.round(i, 4) + 0.0).tolist()}) give "
            f"sigma_min(H) = {smin:.2g}: forces near zero need an infinite current slew "
            "rate",
            False,
            {"isotropic_rank_deficient": [d[0].tolist() for d in deficient[:3]], "starts": starts},
        )
    return Verdict(
        "Theorem 5.2",
        False,
        f"no common isotropic unit vector i_o (i_o'M_j i_o = 0 for all j) found in {starts} "
        "Newton starts (eqs. 5.38-5.41): the finite-slew-rate condition fails",
        False,
        {"starts": starts},
    )


# ------------------------------------------------------- Theorem 6.1 (k=2)
def isotropic_dimension_test(M: Any, rtol: float = 1e-9) -> Verdict:
    """Theorem 6.1: every combination of the M_j needs w >= k + w_hat.

    w = min(n+, n-) + n0 is the maximal totally isotropic dimension of the combination and
    w_hat the dimension of the null space common to all M_j. For k = 2 the inertia changes
    only at the eigenvalue zero crossings, so the crossings and one point between each pair
    are tested (section 6.2.1); for k > 2 combinations are sampled (necessary check only).

    For k != 2 (including k = 1) 2000 random unit combinations plus the unit vectors are
    sampled (seed 11); a violation found is exact, a pass then has ``exact`` False.

    Parameters
    ----------
    M : (k, n, n) or (n, n) array_like, or an object with an attribute ``M``
        Force matrices, ``f_j = i' M_j i`` (Meeker 1996 eq. 1.13 / 3.15): N/A^2 in SI or the
        non-dimensional App.-A units (force a b_sat^2/mu0 per (g_o b_sat/(mu0 N))^2); the
        test is invariant to the unit (tolerances are relative to ``max |M|``).
    rtol : float
        Relative zero tolerance, ``rtol n max |M|``, of the eigenvalues (inertia) and of the
        rank of the stacked M_j (common null space).

    Returns
    -------
    Verdict
        ``condition`` "Theorem 6.1"; ``holds`` False with ``evidence`` ``w``, ``w_hat`` and
        the combination ``c`` where ``w < k + w_hat``; else True with ``w_min`` and ``w_hat``.

    Raises
    ------
    ConfigError
        ``M`` not of shape (k, n, n).
    """
    M = _as_M(M)
    k, n = M.shape[0], M.shape[1]
    scale = max(float(np.max(np.abs(M))), 1e-300)
    stacked = M.reshape(k * n, n)
    w_hat = n - int(np.linalg.matrix_rank(stacked, tol=rtol * scale * n))
    need = k + w_hat
    if k == 2:
        crit, _, _ = _pencil_critical_angles(M[0], M[1], rtol)
        pts = np.sort(np.mod(np.concatenate([crit, [0.0]]), np.pi))
        ext = np.concatenate([pts, [pts[0] + np.pi]])
        C_th = np.concatenate([pts, 0.5 * (ext[:-1] + ext[1:])])
        C = np.column_stack([np.cos(C_th), np.sin(C_th)])
        exact = True
    else:
        rng = np.random.default_rng(11)
        C = rng.standard_normal((2000, k))
        C = np.vstack([np.eye(k), C / np.linalg.norm(C, axis=1, keepdims=True)])
        exact = False
    worst = None
    for c in C:
        w = max_isotropic_dimension(np.einsum("j,jab->ab", c, M), rtol, scale * n)
        if worst is None or w < worst[0]:
            worst = (w, c)
        if w < need:
            return Verdict(
                "Theorem 6.1",
                False,
                f"the combination with c = {np.round(c, 4).tolist()} has a "
                f"maximal totally isotropic space of dimension w = {w} < k + "
                f"w_hat = {need}: no bias linearization W exists",
                True,
                {"w": w, "w_hat": w_hat, "c": c.tolist()},
            )
    return Verdict(
        "Theorem 6.1",
        True,
        f"every tested combination has w >= k + w_hat = {need} (smallest w = "
        f"{worst[0] if worst else 'n/a'}; common null space dimension {w_hat})",
        exact,
        {"w_min": worst[0] if worst else None, "w_hat": w_hat},
    )


_REALIZABILITY = ("Prop 5.3", "Theorem 5.1", "Theorem 5.2")


@dataclass(frozen=True)
class RealizabilityReport(Result):
    """All verdicts for one actuator.

    ``realizable`` (every force with a finite current slew rate) combines Prop 5.3,
    Theorem 5.1 and Theorem 5.2; Theorem 6.1 is the separate necessary condition for a bias
    linearization (``linearizable_possible``).

    Attributes
    ----------
    verdicts : tuple of Verdict
    status : str
        One of :attr:`STATUSES`: "realizable" (``realizable`` True) or "not-realizable".
    message : str
        :meth:`reason`.
    """

    STATUSES = {
        "realizable": "every force is realizable with a finite current slew rate "
        "(Prop 5.3, Theorems 5.1 and 5.2 hold where they apply)",
        "not-realizable": "a realizability condition fails",
    }
    OK = frozenset({"realizable"})
    _json_rename = {"verdicts": "conditions"}
    _json_extra = ("verdict", "bias_linearization_possible", "status")

    verdicts: tuple[Verdict, ...]

    @property
    def realizable(self) -> bool:
        """All applicable realizability conditions hold (Prop 5.3, Theorems 5.1, 5.2)."""
        return all(v.holds is not False for v in self.verdicts if v.condition in _REALIZABILITY)

    @property
    def verdict(self) -> bool:
        """``realizable`` (the JSON key "verdict")."""
        return self.realizable

    @property
    def status(self) -> str:
        """The status from ``realizable``: "realizable" or "not-realizable"."""
        return "realizable" if self.realizable else "not-realizable"

    @property
    def message(self) -> str:
        """:meth:`reason`."""
        return self.reason()

    @property
    def bias_linearization_possible(self) -> bool:
        """``linearizable_possible`` (the JSON key "bias_linearization_possible")."""
        return self.linearizable_possible

    @property
    def linearizable_possible(self) -> bool:
        """Theorem 6.1 (necessary for a bias linearization W) holds."""
        return (
            all(v.holds is not False for v in self.verdicts if v.condition not in _REALIZABILITY)
            and self.realizable
        )

    @property
    def first_failure(self) -> Verdict | None:
        """The first violated realizability condition (None if all hold)."""
        return next(
            (v for v in self.verdicts if v.holds is False and v.condition in _REALIZABILITY), None
        )

    def reason(self) -> str:
        f = self.first_failure
        if f is None:
            return "all forces realizable with finite slew rate: " + "; ".join(
                f"{v.condition}: {v.reason}"
                for v in self.verdicts
                if v.holds and v.condition in _REALIZABILITY
            )
        return f"{f.condition} fails: {f.reason}"

    def to_dict(self) -> dict[str, Any]:
        """The fields as JSON values, with "reason" (:meth:`reason` is a method, not a field)."""
        out = super().to_dict()
        out["reason"] = self.reason()
        return out


def assess(M: Any, starts: int = 20, rng: int | None = 0) -> RealizabilityReport:
    """Run Prop 5.3 (if diagonal), Theorem 5.1, Theorem 5.2 and Theorem 6.1."""
    Mm = _as_M(M)
    vs = [
        diagonal_test(Mm),
        pencil_test(Mm),
        bias_vector_test(Mm, starts, rng),
        isotropic_dimension_test(Mm),
    ]
    return RealizabilityReport(tuple(vs))
