"""The front door of the field engine: choose a method per coil and point and evaluate.

:func:`field_tensors` returns B, gradient and second gradient per ampere-turn,
:func:`coil_coefficients` the TP-3229 Table A2-A5 coefficients of each coil at its maximum
current, :func:`field_map` the superposed field of an array with given currents. The methods
and their ranges are in :mod:`magsus.fields`.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from magsus.errors import ConfigError
from magsus.fields.axial import (
    AXIAL_MAX_RATIO,
    AXIAL_TERMS_MAX,
    _axial_plan,
    _axial_tensors,
)
from magsus.fields.base import FIELD_NAMES, FieldMap, FieldTensors, _as_points
from magsus.fields.ends import ENDS_MAX_RATIO, _ends_ratio, _ends_tensors
from magsus.fields.exterior import HARMONIC_MIN_RATIO, _harmonic_tensors_group
from magsus.fields.quadrature import (
    _direct_tensors,
    _empty_result,
    _local_cyl,
    _winding_distance,
)
from magsus.geometry import Coil, CoilArray, as_coil_tuple

METHODS = ("auto", "exterior", "axial", "ends", "quadrature")
"""Accepted values of the ``method`` argument (see :mod:`magsus.fields`)."""

METHOD_ALIASES = {"harmonic": "exterior", "direct": "quadrature"}
"""Former names of two methods, still accepted."""


def _check_order(order) -> int:
    if (
        isinstance(order, bool)
        or not isinstance(order, (int, np.integer))
        or int(order) not in (0, 1, 2)
    ):
        raise ConfigError(
            "order must be 0 (B only), 1 (B and gradient) or 2 (B, gradient and "
            f"second gradient) (got {order!r})"
        )
    return int(order)


def _evaluate(coils, points, order: int, method: str) -> FieldTensors:
    method = METHOD_ALIASES.get(method, method) if isinstance(method, str) else method
    if method not in METHODS:
        raise ConfigError(
            f"method must be 'auto', 'exterior', 'axial', 'ends' or 'quadrature' (got {method!r})"
        )
    order = _check_order(order)
    cs = as_coil_tuple(coils)
    pts = _as_points(points)
    nc, npts = len(cs), pts.shape[0]
    out = _empty_result(nc * npts, order)
    out = [None if o is None else o.reshape((nc, npts) + o.shape[1:]) for o in out]
    meth = np.empty((nc, npts), dtype="<U10")

    def store(ic, sel, res, name):
        for o, r in zip(out, res):
            if o is not None:
                o[ic, sel] = r
        meth[ic, sel] = name

    exterior = np.zeros((nc, npts), dtype=bool)
    groups: dict[tuple[float, float, float], list[int]] = {}
    for ic, coil in enumerate(cs):
        dist = np.linalg.norm(pts - np.asarray(coil.position), axis=1) / coil.bounding_radius
        if method == "exterior":
            if np.any(dist <= 1.0 + 1e-9):
                raise ConfigError(
                    "exterior method needs points outside the sphere enclosing "
                    f"coil {ic + 1}'s winding (radius {coil.bounding_radius:g} m)"
                )
            far = np.ones(npts, dtype=bool)
        elif method in ("quadrature", "axial", "ends"):
            far = np.zeros(npts, dtype=bool)
        else:
            far = dist >= HARMONIC_MIN_RATIO
        exterior[ic] = far
        if np.any(far):
            key = (coil.inner_radius, coil.outer_radius, coil.height)
            groups.setdefault(key, []).append(ic)
        near = np.flatnonzero(~far)
        if method in ("auto", "axial") and near.size:
            _, ul, rho = _local_cyl(coil, pts[near])
            shape, kidx, q, nt = _axial_plan(coil, ul, rho, order)
            ok = (q <= AXIAL_MAX_RATIO) & (nt <= AXIAL_TERMS_MAX)
            if method == "axial" and not np.all(ok):
                bad = int(np.argmin(ok))
                raise ConfigError(
                    f"axial method: {int(np.sum(~ok))} point(s) too close to the winding of "
                    f"coil {ic + 1} (e.g. {tuple(np.round(pts[near[bad]], 6).tolist())} m, "
                    f"best convergence ratio {q[bad]:.3g} > {AXIAL_MAX_RATIO}); use "
                    "method='auto'"
                )
            if np.any(ok):
                res = _axial_tensors(coil, ul[ok], shape, kidx[ok], nt[ok], order)
                store(ic, near[ok], res, "axial")
                near = near[~ok]
        if method in ("auto", "ends") and near.size:
            _, ul, _ = _local_cyl(coil, pts[near])
            qe = _ends_ratio(coil, ul)
            ok = qe <= ENDS_MAX_RATIO
            if method == "ends" and not np.all(ok):
                bad = int(np.argmin(ok))
                raise ConfigError(
                    f"ends method: {int(np.sum(~ok))} point(s) too close to an end face of "
                    f"coil {ic + 1} (e.g. {tuple(np.round(pts[near[bad]], 6).tolist())} m, "
                    f"outer radius / distance to the face centre {qe[bad]:.3g} > "
                    f"{ENDS_MAX_RATIO:.3g}); use method='auto'"
                )
            if np.any(ok):
                store(ic, near[ok], _ends_tensors(coil, ul[ok], order), "ends")
                near = near[~ok]
        if near.size:
            _, ul, rho = _local_cyl(coil, pts[near])
            delta, _ = _winding_distance(coil, rho, ul[:, 2])
            inside = delta <= 1e-12 * coil.bounding_radius
            if np.any(inside):
                first = pts[near][np.argmax(inside)]
                raise ConfigError(
                    f"{int(np.sum(inside))} point(s) lie inside or on the winding of coil "
                    f"{ic + 1} (e.g. {tuple(np.round(first, 6).tolist())} m); the source-free "
                    "field and its derivatives are defined outside the windings only"
                )
            store(ic, near, _direct_tensors(coil, pts[near], order), "quadrature")
    for members in groups.values():
        res = _harmonic_tensors_group(
            [cs[i] for i in members], [pts[exterior[i]] for i in members], order
        )
        for ic, r in zip(members, res):
            store(ic, exterior[ic], r, "exterior")
    B, G, H, gerr, herr = out
    return FieldTensors(B, G, H, gerr, herr, meth != "quadrature", meth, order)


def field_tensors(
    coils: Coil | CoilArray | Iterable[Coil], points, *, method: str = "auto", order: int = 2
) -> FieldTensors:
    """Field, gradient and second gradient of each coil per ampere-turn at points.

    Parameters
    ----------
    coils : Coil, CoilArray or iterable of Coil
    points : array-like, shape (3,) or (npts, 3)
        Observation points, m, outside the windings (a point inside or on a winding raises
        ConfigError: there the field is not source-free and its derivatives jump).
    method : {"auto", "exterior", "axial", "ends", "quadrature"}
        See :mod:`magsus.fields`. "auto" uses, per coil and point, the exterior harmonic
        series where ``|x - centre| >= 1.5 x`` the coil's bounding radius, else the axial
        (interior zonal) series about the best centre on the coil axis where its
        convergence ratio is <= ``AXIAL_MAX_RATIO``, else the end-face series where it
        converges, else the magpylib quadrature with Richardson differences. The other
        values force one method ("exterior": points outside the enclosing sphere only;
        "axial", "ends": points where that series converges only; otherwise ConfigError).
        "harmonic" and "direct" are accepted as the former names of "exterior" and
        "quadrature".
    order : {0, 1, 2}
        Highest derivative wanted: 0 = B only, 1 = B and gradient, 2 (default) = also the
        second gradient. Lower orders are cheaper; the tensors not computed are None.

    Returns
    -------
    FieldTensors
        ``B`` (ncoil, npts, 3) T/A, ``grad`` (ncoil, npts, 3, 3) T/(m A) with
        ``grad[..., i, j] = dB_i/dx_j`` (None if order < 1), ``hess`` (ncoil, npts, 3, 3, 3)
        T/(m^2 A) with ``hess[..., i, j, k] = d2B_i/dx_j dx_k`` (None if order < 2).
    """
    return _evaluate(coils, points, order=order, method=method)


def coil_coefficients(
    array: Coil | CoilArray | Iterable[Coil], point=(0.0, 0.0, 0.0), *, method: str = "auto"
) -> dict[str, np.ndarray]:
    """Per-coil field coefficients at maximum current at one point (NASA TP-3229 Tables A2-A5).

    Returns a dict mapping each name of :data:`FIELD_NAMES` ("Bx", ..., "Bxzz") to an array
    of shape (ncoil,): field (T), gradient ``B_ij = dB_i/dx_j`` (T/m) and second gradient
    ``B_(ij)k = d2B_i/dx_j dx_k`` (T/m^2) of each coil alone at its ``ampere_turns_max``.
    """
    cs = as_coil_tuple(array)
    p = _as_points(point)
    if p.shape[0] != 1:
        raise ConfigError(f"point must be a single point of 3 coordinates (got shape {p.shape})")
    ft = _evaluate(cs, p, order=2, method=method)
    at = np.array([c.ampere_turns_max for c in cs])
    out = {}
    for name, idx in FIELD_NAMES.items():
        if len(idx) == 1:
            v = ft.B[:, 0, idx[0]]
        elif len(idx) == 2:
            v = ft.grad[:, 0, idx[0], idx[1]]
        else:
            v = ft.hess[:, 0, idx[0], idx[1], idx[2]]
        out[name] = v * at
    return out


def field_map(
    coils: Coil | CoilArray | Iterable[Coil], points, currents=None, *, method: str = "auto"
) -> FieldMap:
    """Total field and gradient of several coils at many points (e.g. 10,000).

    Parameters
    ----------
    coils : Coil, CoilArray or iterable of Coil
    points : array-like, shape (npts, 3)
        m.
    currents : array-like, shape (ncoil,), optional
        Ampere-turns of each coil, A; default: every coil at its ``ampere_turns_max``.

    Returns
    -------
    FieldMap
        ``B = sum_c I_c B_c`` (T) and ``grad = sum_c I_c grad_c`` (T/m) by superposition.
    """
    cs = as_coil_tuple(coils)
    if currents is None:
        cur = np.array([c.ampere_turns_max for c in cs])
    else:
        cur = np.asarray(currents, dtype=float).reshape(-1)
        if cur.shape != (len(cs),):
            raise ConfigError(f"currents must have one value per coil ({len(cs)}), got {cur.size}")
        if not np.all(np.isfinite(cur)):
            raise ConfigError("currents must be finite")
    pts = _as_points(points)
    ft = _evaluate(cs, pts, order=1, method=method)
    B = np.einsum("c,cpi->pi", cur, ft.B)
    G = np.einsum("c,cpij->pij", cur, ft.grad)
    return FieldMap(pts, cur, B, G)
