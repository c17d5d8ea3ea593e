"""Direct quadrature near a coil's winding: magpylib current sheets and loops, Richardson
differences.

direct quadrature (everywhere else, i.e. close to the winding; ``method="quadrature"``)
Built on magpylib. A winding of uniform current density J is a continuum of thin
cylindrical current sheets (surface current ``K = J dr``); each sheet has exactly the
field of an axially magnetized cylinder (magpylib ``core.magnet_cylinder_axial_Bfield``,
Derby & Olbert 2010). Where the distance to the winding exceeds half the coil height the
sheets are replaced by magpylib circular loops (``core.current_circle_Hfield``) on a 2-D
rule, which is rounding-stable for short coils. The integrals use composite
Gauss-Legendre rules graded geometrically toward the point of the winding nearest to the
observer. Derivatives are central differences of this field, Richardson-extrapolated
over five step sizes (h, h/2, ..., h/16; h = 30 % of the distance to the winding, at most
5 % of the distance to the coil centre) with the difference of the last two
extrapolants plus a rounding term as an error estimate.
"""

from __future__ import annotations

import math

import numpy as np
from magpylib.core import current_circle_Hfield, magnet_cylinder_axial_Bfield

from magsus.constants import MU0
from magsus.fields.base import _gauss, coil_frame
from magsus.geometry import Coil

_DIRECT_NODES = 12


def _local_cyl(coil: Coil, pts: np.ndarray):
    R = coil_frame(coil)
    ul = (pts - np.asarray(coil.position)) @ R
    rho = np.hypot(ul[..., 0], ul[..., 1])
    return R, ul, rho


def _winding_distance(coil: Coil, rho: np.ndarray, z: np.ndarray):
    """Distance (meridian plane) from (rho, z) to the winding and the nearest radius."""
    ri, ro, hh = coil.inner_radius, coil.outer_radius, 0.5 * coil.height
    rc = np.clip(rho, ri, ro)
    zc = np.clip(z, -hh, hh)
    return np.hypot(rho - rc, z - zc), rc


def _graded_rule(lo: float, hi: float, xc: np.ndarray, delta: np.ndarray):
    """Per-point Gauss-Legendre nodes/weights on [lo, hi], graded toward ``xc``.

    On each side of ``xc`` the substitution ``s = d (e^t - 1)`` (s = |x - xc|, d = the
    observer's distance to the winding) spreads the nodes geometrically; the t-interval is
    cut into equal panels of length <= 1 with ``_DIRECT_NODES`` nodes each. Returns arrays of
    shape (m, q); empty sides get zero weights.
    """
    d = np.maximum(delta, 1e-9 * (hi - lo))
    lengths = np.stack((xc - lo, hi - xc), axis=1)  # (m, 2)
    T = np.log1p(lengths / d[:, None])  # (m, 2)
    npan = max(1, int(math.ceil(float(np.max(T)))))
    x, w = _gauss(_DIRECT_NODES)
    k = np.arange(npan)[:, None]
    tt = (k + 0.5 * (x[None, :] + 1.0))[None, None] * (T / npan)[:, :, None, None]
    wt = (0.5 * w)[None, None, None, :] * (T / npan)[:, :, None, None]
    sval = d[:, None, None, None] * np.expm1(tt)
    ds = d[:, None, None, None] * np.exp(tt) * wt
    sign = np.array([-1.0, 1.0])[None, :, None, None]
    r = xc[:, None, None, None] + sign * sval
    m = xc.shape[0]
    r, ds = r.reshape(m, -1), ds.reshape(m, -1)
    keep = np.any(ds > 0, axis=0)  # drop sides empty everywhere
    return r[:, keep], ds[:, keep]


def _radial_rule(coil: Coil, rc: np.ndarray, delta: np.ndarray):
    """Radial rule over [inner_radius, outer_radius] (see :func:`_graded_rule`)."""
    return _graded_rule(coil.inner_radius, coil.outer_radius, rc, delta)


def _direct_B_loops(coil: Coil, ul: np.ndarray, R: np.ndarray, rn, rw, zn, zw):
    """B (global frame, T/A-turn) at local coordinates ul (m, s, 3) from a graded (r, z) rule
    of magpylib circular loops (``core.current_circle_Hfield``, Ortner et al. 2023)."""
    ld = DIRECT_DTYPE
    rho = np.hypot(ul[..., 0], ul[..., 1])
    m, s = rho.shape
    qr, qz = rn.shape[1], zn.shape[1]
    shape = (m, s, qr, qz)
    a = np.broadcast_to(rn.astype(ld)[:, None, :, None], shape).ravel()
    rr = np.broadcast_to(rho[:, :, None, None], shape).ravel()
    zz = np.broadcast_to(
        ul[..., 2][:, :, None, None] - zn.astype(ld)[:, None, None, :], shape
    ).ravel()
    j_unit = 1.0 / ((coil.outer_radius - coil.inner_radius) * coil.height)
    ww = (
        np.broadcast_to((rw[:, :, None] * zw[:, None, :] * j_unit)[:, None], shape)
        .ravel()
        .astype(ld)
    )
    H = current_circle_Hfield(r0=a, r=rr, z=zz, i0=ww)
    Br = MU0 * H[0].reshape(shape).sum(axis=(2, 3))
    Bz = MU0 * H[2].reshape(shape).sum(axis=(2, 3))
    return _to_global(Br, Bz, ul, rho, R)


def _to_global(Br, Bz, ul, rho, R):
    with np.errstate(invalid="ignore", divide="ignore"):
        cx = np.where(rho > 0, ul[..., 0] / rho, 0.0)
        cy = np.where(rho > 0, ul[..., 1] / rho, 0.0)
    Bl = np.stack((Br * cx, Br * cy, Bz), axis=-1).astype(float)
    return Bl @ R.T


def _direct_B(coil: Coil, ul: np.ndarray, R: np.ndarray, nodes: np.ndarray, weights: np.ndarray):
    """B (global frame, T/A-turn) at local coordinates ul (m, s, 3) from a radial rule (m, q)
    of magpylib axially magnetized cylinders (current sheets)."""
    ld = DIRECT_DTYPE
    rho = np.hypot(ul[..., 0], ul[..., 1])
    hh = 0.5 * coil.height
    a = nodes.astype(ld)[:, None, :]  # (m, 1, q)
    shape = np.broadcast_shapes(rho[..., None].shape, a.shape)
    aa = np.broadcast_to(a, shape).ravel()
    out = magnet_cylinder_axial_Bfield(
        z0=ld(hh) / aa,
        r=np.broadcast_to(rho[..., None], shape).ravel() / aa,
        z=np.broadcast_to(ul[..., 2][..., None], shape).ravel() / aa,
    )
    br = out[0].reshape(shape)
    bz = out[2].reshape(shape)
    # a sheet of surface current K = J dr has the B of a cylinder of polarization mu0*K:
    # B = mu0 * K * B_unit (B_unit: magpylib's field for unit polarization)
    j_unit = 1.0 / ((coil.outer_radius - coil.inner_radius) * coil.height)
    wq = (MU0 * j_unit * weights[:, None, :]).astype(ld)
    Br = np.sum(br * wq, axis=-1)
    Bz = np.sum(bz * wq, axis=-1)
    return _to_global(Br, Bz, ul, rho, R)


def _stencil(order: int):
    """Unit offsets: centre, +-e_j, and (for order 2) the four (+-e_j +-e_k), j<k."""
    offs = [np.zeros(3)]
    eye = np.eye(3)
    for j in range(3):
        offs += [eye[j], -eye[j]]
    if order >= 2:
        for j in range(3):
            for k in range(j + 1, 3):
                for sj in (1, -1):
                    for sk in (1, -1):
                        offs.append(sj * eye[j] + sk * eye[k])
    return np.array(offs)


def _fd_from_values(vals: np.ndarray, h: np.ndarray, order: int):
    """Central-difference gradient and Hessian from stencil values (m, s, 3)."""
    m = vals.shape[0]
    c = vals[:, 0]
    G = np.empty((m, 3, 3))
    H = np.zeros((m, 3, 3, 3))
    hh = h[:, None]
    for j in range(3):
        p, q = vals[:, 1 + 2 * j], vals[:, 2 + 2 * j]
        G[:, :, j] = (p - q) / (2 * hh)
        if order >= 2:
            H[:, :, j, j] = (p - 2 * c + q) / (hh * hh)
    if order >= 2:
        idx = 7
        for j in range(3):
            for k in range(j + 1, 3):
                pp, pm, mp, mm = (vals[:, idx + t] for t in range(4))
                idx += 4
                d = (pp - pm - mp + mm) / (4 * hh * hh)
                H[:, :, j, k] = d
                H[:, :, k, j] = d
    return G, H


FD_STEP = 0.3
"""Largest finite-difference step of the direct method, as a fraction of the distance from
the point to the winding (steps h, h/2, ..., h/2^(FD_LEVELS-1) are Richardson-extrapolated;
the diagonal stencil points stay at <= 0.43 of that distance, outside the winding)."""

FD_LEVELS = 5
"""Number of step sizes h, h/2, ... in the Richardson extrapolation."""

DIRECT_KERNEL = "auto"
"""Near-field kernel: "loops" (2-D graded rule of magpylib circular loops, rounding-stable),
"sheets" (1-D rule of magpylib axially magnetized cylinders; fast, but its axial component
loses digits to cancellation for short coils seen from far) or "auto": loops where the
distance to the winding exceeds half the coil height, sheets elsewhere."""

DIRECT_DTYPE = np.float64
"""Floating type of the direct method's stencil coordinates and kernel evaluations.
``np.longdouble`` works too but was found not to help: the noise floor (~1e-16 relative) is
set by the fixed tolerance of magpylib's elliptic-integral iterations."""

FD_NOISE = 5e-15
"""Relative rounding noise assumed for B in the direct method's error estimate."""

FD_STEP_FAR = 0.05
"""Cap of the finite-difference step as a fraction of the distance to the coil centre."""


def _richardson(seq: list[np.ndarray]):
    """Richardson (Neville) tableau for central differences at h, h/2, h/4, ...

    The error series of a central difference is in even powers of h, so
    ``T[i][k] = (4^k T[i][k-1] - T[i-1][k-1]) / (4^k - 1)``. Returns the last diagonal entry
    and ``|T[n-1][n-1] - T[n-1][n-2]|`` as its (conservative) error estimate.
    """
    prev = list(seq)
    last_two = (prev[-1], prev[-1])
    for k in range(1, len(seq)):
        cur = [(4**k * prev[i] - prev[i - 1]) / (4**k - 1) for i in range(1, len(prev))]
        last_two = (prev[-1], cur[-1])
        prev = cur
    return prev[-1], np.abs(last_two[1] - last_two[0])


def _direct_tensors(coil: Coil, pts: np.ndarray, order: int):
    """Direct (magpylib) field and Richardson derivatives; chooses the kernel per point."""
    if DIRECT_KERNEL in ("loops", "sheets"):
        return _direct_tensors_kernel(coil, pts, order, DIRECT_KERNEL)
    _, ul, rho = _local_cyl(coil, pts)
    delta, _ = _winding_distance(coil, rho, ul[:, 2])
    use_loops = delta > 0.5 * coil.height
    out = _empty_result(pts.shape[0], order)
    for sel, kern in ((use_loops, "loops"), (~use_loops, "sheets")):
        if np.any(sel):
            res = _direct_tensors_kernel(coil, pts[sel], order, kern)
            for o, r in zip(out, res):
                if o is not None:
                    o[sel] = r
    return tuple(out)


def _empty_result(m: int, order: int) -> list:
    """Uninitialised ``[B, G, H, gerr, herr]`` for m points (None above ``order``)."""
    return [
        np.empty((m, 3)),
        np.empty((m, 3, 3)) if order >= 1 else None,
        np.empty((m, 3, 3, 3)) if order >= 2 else None,
        np.empty(m) if order >= 1 else None,
        np.empty(m) if order >= 2 else None,
    ]


def _direct_tensors_kernel(coil: Coil, pts: np.ndarray, order: int, kernel: str):
    m = pts.shape[0]
    chunk = 32 if kernel == "loops" else 512
    B, G, H, gerr, herr = _empty_result(m, order)
    offs = _stencil(order) if order >= 1 else np.zeros((1, 3))
    levels = FD_LEVELS if order >= 1 else 1
    for s0 in range(0, m, chunk):
        p = pts[s0 : s0 + chunk]
        Rm, ul, rho = _local_cyl(coil, p)
        ld = DIRECT_DTYPE
        uc = ul.astype(ld)
        offs_local = offs.astype(ld) @ Rm.astype(ld)
        delta, rc = _winding_distance(coil, rho, ul[:, 2])
        scale = np.maximum(delta, 1e-6 * coil.outer_radius)
        nodes, weights = _radial_rule(coil, rc, delta)
        if kernel == "loops":
            hh = 0.5 * coil.height
            zn, zw = _graded_rule(-hh, hh, np.clip(ul[:, 2], -hh, hh), delta)
        # the step is a fraction of the distance to the winding (near field: limits the
        # rounding amplification) but at most FD_STEP_FAR of the distance to the coil
        # centre (far field: limits the truncation of the Richardson sequence)
        rc_dist = np.linalg.norm(p - np.asarray(coil.position), axis=1)
        h0 = np.minimum(FD_STEP * scale, FD_STEP_FAR * np.maximum(rc_dist, scale))
        Gs, Hs = [], []
        for lvl in range(levels):
            h = h0 / (2**lvl)
            # stencil built in the coil frame in DIRECT_DTYPE, so that the offsets (not the
            # absolute coordinates) carry the full precision into magpylib's kernels
            sp = uc[:, None, :] + (h.astype(ld)[:, None, None] * offs_local[None])
            if kernel == "loops":
                vals = _direct_B_loops(coil, sp, Rm, nodes, weights, zn, zw)
            else:
                vals = _direct_B(coil, sp, Rm, nodes, weights)
            if lvl == 0:
                B[s0 : s0 + chunk] = vals[:, 0]
            if order < 1:
                break
            g_, h_ = _fd_from_values(vals, h, order)
            Gs.append(g_)
            Hs.append(h_)
        if order < 1:
            continue
        # error estimate: Richardson tableau difference plus rounding of the stencil values
        # (relative noise FD_NOISE of B divided by the smallest step, and its square)
        bmax = np.max(np.abs(vals), axis=(1, 2))
        g, ge = _richardson(Gs)
        G[s0 : s0 + chunk] = g
        gerr[s0 : s0 + chunk] = np.max(ge, axis=(1, 2)) + FD_NOISE * bmax / h
        if order >= 2:
            hs_, he = _richardson(Hs)
            H[s0 : s0 + chunk] = hs_
            herr[s0 : s0 + chunk] = np.max(he, axis=(1, 2, 3)) + 4 * FD_NOISE * bmax / h**2
    return B, G, H, gerr, herr
