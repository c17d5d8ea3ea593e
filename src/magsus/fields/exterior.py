"""Exterior zonal harmonic series of a thick coil (far field).

exterior series (``|x - centre| >= 1.5 L``; ``method="harmonic"`` forces it)
Outside the sphere enclosing a coil's winding, the field is that of the exterior zonal
harmonic (axisymmetric multipole) series ``B = -grad psi``,
``psi = L * sum_n beta_n |u|^-(n+1) P_n(cos theta)``, ``u = x/L`` in the coil frame,
``L`` = bounding radius of the winding. The coefficients ``beta_n`` are the exact
moments of the uniform-current-density winding: the on-axis field of a loop of radius
``a`` at height ``c``, ``mu0 I a^2 / (2 ((z-c)^2+a^2)^{3/2})``, expanded in ``1/z`` with
the Gegenbauer generating function (coefficients ``r0^m C_m^{3/2}(c/r0)``) and
integrated over the winding cross-section by a Gauss-Legendre rule that is exact for
these polynomials. Cartesian derivatives up to third order of
``|u|^-(n+1) P_n = (-1)^n/n! d^n/dz^n (1/|u|)`` follow from the standard recurrence of
the Taylor coefficients of ``1/r``,
``|k| r^2 a_k + (2|k|-1) sum_i x_i a_{k-e_i} + (|k|-1) sum_i a_{k-2e_i} = 0``.
Gradient and second gradient are therefore symmetric by construction and traceless to
rounding. Terms: odd n up to the first with ``n q^n < 1e-14``, ``q = L/|x - centre|``.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from magsus.constants import MU0
from magsus.fields.base import _gauss, coil_frame
from magsus.geometry import Coil

HARMONIC_MIN_RATIO = 1.5
"""Harmonic series used where |x - centre| >= this times the coil's bounding radius."""

HARMONIC_TOL = 1e-14
"""Relative truncation target of the harmonic series (sets the number of terms)."""

_NMAX_CAP = 181


@lru_cache(maxsize=256)
def _zonal_coefficients(ri: float, ro: float, height: float, nmax: int) -> np.ndarray:
    """Coefficients ``beta_n`` (n = 0..nmax, T) of the exterior series of a thick coil.

    Per ampere-turn, lengths scaled by ``L = hypot(ro, height/2)``. On the axis,
    ``B_z(zeta) = sum_m Mhat_m zeta^-(m+3)`` with
    ``Mhat_m = mu0 J L / 2 * int int a^2 Q_m(a, c) da dc`` over the scaled cross-section,
    ``Q_m = r0^m C_m^{3/2}(c/r0)`` (``m Q_m = (2m+1) c Q_{m-1} - (m+1) r0^2 Q_{m-2}``), and
    ``beta_{m+1} = Mhat_m / (m+2)``.
    """
    L = math.hypot(ro, 0.5 * height)
    deg = nmax + 2  # polynomial degree in a (and >= degree in c)
    nq = deg // 2 + 2  # Gauss-Legendre exact for degree 2 nq - 1
    x, w = _gauss(nq)
    a = (0.5 * (ro + ri) + 0.5 * (ro - ri) * x) / L
    wa = 0.5 * (ro - ri) * w / L
    c = (0.5 * height * x) / L
    wc = 0.5 * height * w / L
    A, C = np.meshgrid(a, c, indexing="ij")
    W = np.outer(wa, wc)
    r02 = A * A + C * C
    j_unit = 1.0 / ((ro - ri) * height)  # A/m^2 per ampere-turn
    pref = 0.5 * MU0 * j_unit * L  # Mhat_m = M_m L^-(m+3), weights scaled
    beta = np.zeros(nmax + 1)
    q_prev = np.ones_like(A)  # Q_0
    q = 3.0 * C  # Q_1
    for m in range(0, nmax):
        if m == 0:
            qm = q_prev
        elif m == 1:
            qm = q
        else:
            qm = ((2 * m + 1) * C * q - (m + 1) * r02 * q_prev) / m
            q_prev, q = q, qm
        mhat = pref * np.sum(W * A * A * qm)
        beta[m + 1] = mhat / (m + 2)
    return beta


def _choose_nmax(rmin_scaled: float) -> int:
    """Odd number of series terms giving ~HARMONIC_TOL truncation at |u| >= rmin_scaled."""
    q = 1.0 / max(rmin_scaled, 1.0 + 1e-9)
    # the truncation error of B, grad and hess after n terms is ~ (3..20) q^n for the
    # winding shapes tried (calibrated against 181-term sums; see docs/fields.md)
    n = 3
    while n < _NMAX_CAP and n * q**n > HARMONIC_TOL:
        n += 2
    return n


def _harmonic_local(beta: np.ndarray, u: np.ndarray, order: int, parity: int = 1):
    """Derivatives of ``psi/L = sum beta_n I_n(u)`` in the coil frame (scaled coordinates).

    Only the terms with ``n % 2 == parity`` are summed (a coil's exterior potential is odd
    in z, a planar charge distribution's even).

    Returns ``d[(alpha, beta, gamma)]`` arrays for 1 <= alpha+beta+gamma <= order+1 and the
    magnitude of the last series term of each order (error estimates).
    """
    nmax = beta.size - 1
    x, y, z = u[:, 0], u[:, 1], u[:, 2]
    r2 = x * x + y * y + z * z
    inv_r2 = 1.0 / r2
    top = order + 1  # highest derivative order needed
    ab = [(a_, b_) for s in range(top + 1) for a_ in range(s, -1, -1) for b_ in [s - a_]]
    targets = [(a_, b_, g) for (a_, b_) in ab for g in range(top + 1 - a_ - b_) if a_ + b_ + g >= 1]
    acc = {t: np.zeros_like(x) for t in targets}
    err = {s: np.zeros_like(x) for s in range(1, top + 1)}
    fact = [math.factorial(i) for i in range(8)]
    # levels: lev[g][(a,b)] = a_(a,b,g)(u), the Taylor coefficient of 1/|u|
    lev_m2: dict | None = None
    lev_m1: dict | None = None
    inv_r = np.sqrt(inv_r2)
    for g in range(0, nmax + top + 1):
        cur: dict = {}
        for a_, b_ in ab:
            k = a_ + b_ + g
            if k == 0:
                cur[(0, 0)] = inv_r
                continue
            s = np.zeros_like(x)
            if a_ >= 1:
                s += x * cur[(a_ - 1, b_)]
            if b_ >= 1:
                s += y * cur[(a_, b_ - 1)]
            if g >= 1:
                s += z * lev_m1[(a_, b_)]
            s *= 2 * k - 1
            if k >= 2:
                t = np.zeros_like(x)
                if a_ >= 2:
                    t += cur[(a_ - 2, b_)]
                if b_ >= 2:
                    t += cur[(a_, b_ - 2)]
                if g >= 2:
                    t += lev_m2[(a_, b_)]
                s += (k - 1) * t
            cur[(a_, b_)] = -s * inv_r2 / k
        # accumulate d^{(a,b,gt)} I_n = (-1)^n a! b! (gt+n)!/n! a_(a,b,gt+n), n = g - gt
        for a_, b_, gt in targets:
            n = g - gt
            if n < 0 or n > nmax or n % 2 != parity or beta[n] == 0.0:
                continue
            coef = (-1) ** n * beta[n] * fact[a_] * fact[b_] * math.perm(g, gt)
            contrib = coef * cur[(a_, b_)]
            acc[(a_, b_, gt)] += contrib
            if n >= nmax - 1:
                err[a_ + b_ + gt] = np.maximum(err[a_ + b_ + gt], np.abs(contrib))
        lev_m2, lev_m1 = lev_m1, cur
    return acc, err


def _harmonic_tensors_group(coils: list[Coil], pts_list: list[np.ndarray], order: int):
    """Exterior-series tensors (global frame) for coils of one winding shape.

    All coils of ``coils`` must share ``(inner_radius, outer_radius, height)``; their points
    are stacked so that the series recurrence runs once (vectorized over coils and points).
    Returns a list of ``(B, G, H, grad_err, hess_err)`` per coil.
    """
    c0 = coils[0]
    L = c0.bounding_radius
    frames = [coil_frame(c) for c in coils]
    us = [(p - np.asarray(c.position)) @ R / L for c, p, R in zip(coils, pts_list, frames)]
    u = np.concatenate(us, axis=0)
    rmin = float(np.sqrt(np.min(np.einsum("ij,ij->i", u, u))))
    nmax = _choose_nmax(rmin)
    beta = _zonal_coefficients(c0.inner_radius, c0.outer_radius, c0.height, nmax)
    acc, err = _harmonic_local(beta, u, order)
    idx = np.eye(3, dtype=int)
    n_all = u.shape[0]
    Bl = np.empty((n_all, 3))
    for i in range(3):
        Bl[:, i] = -acc[tuple(idx[i])]
    if order >= 1:
        Gl = np.empty((n_all, 3, 3))
        for i in range(3):
            for j in range(3):
                Gl[:, i, j] = -acc[tuple(idx[i] + idx[j])] / L
    if order >= 2:
        Hl = np.empty((n_all, 3, 3, 3))
        for i in range(3):
            for j in range(3):
                for k in range(3):
                    Hl[:, i, j, k] = -acc[tuple(idx[i] + idx[j] + idx[k])] / (L * L)
    out = []
    start = 0
    for R, ui in zip(frames, us):
        sl = slice(start, start + ui.shape[0])
        start += ui.shape[0]
        B = Bl[sl] @ R.T
        G = H = gerr = herr = None
        if order >= 1:
            G = np.einsum("ia,pab,jb->pij", R, Gl[sl], R)
            # truncation estimate (last term) with a rounding floor of 1e-14 relative
            gerr = np.maximum(err[2][sl] / L, 1e-14 * np.max(np.abs(G), axis=(1, 2)))
        if order >= 2:
            H = np.einsum("ia,jb,kc,pabc->pijk", R, R, R, Hl[sl])
            herr = np.maximum(err[3][sl] / (L * L), 1e-14 * np.max(np.abs(H), axis=(1, 2, 3)))
        out.append((B, G, H, gerr, herr))
    return out
