"""Currents per newton of a stereotaxis helmet at one point (Meeker 1996, section 10.2):
the dipole matrices ``B[p]`` and ``D_j[p]`` (eqs 4.5-4.7) from the coil field engine and the
no-skid, limited-skid and unlimited-skid solutions of :mod:`magsus.inverse.skid`.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from magsus.errors import ConfigError
from magsus.inverse import skid as st
from magsus.inverse.limited_skid import limited_skid
from magsus.inverse.unlimited_skid import unlimited_skid
from magsus.systems.stereotaxis.schema import ALPHA_MIN_MAX, MSSSystem, _builtin
from magsus.validate import real_array


def dipole_matrices(system: MSSSystem, points_m: Any) -> tuple[np.ndarray, np.ndarray]:
    """``B[p]`` and ``D_j[p]`` (eqs 4.5-4.7) at points, per (per-turn) ampere.

    Parameters
    ----------
    system : MSSSystem
    points_m : array (npts, 3) or (3,)
        Seed positions, m.

    Returns
    -------
    B : (npts, 3, n) T/A, columns in :attr:`MSSSystem.coil_names` order.
    D : (npts, 3, 3, n) T/(A m), ``D[p, j, k, c] = d b_k/d x_j`` for unit current in coil c.
    """
    from magsus.fields import field_tensors

    p = np.atleast_2d(real_array(points_m, "points_m", ndim=(1, 2)))
    if p.shape[-1] != 3:
        raise ConfigError(
            f"points_m must have 3 coordinates (got shape {p.shape})", param="points_m"
        )
    # only B and its gradient are needed: order=1 skips the second gradient (about half the
    # engine time inside the helmet)
    ft = field_tensors(system.coils(), p, order=1)
    N = system.turns
    B = np.einsum("cpi,c->pic", ft.B, N)
    D = np.einsum("cpij,c->pjic", ft.grad, N)
    with np.errstate(over="ignore", invalid="ignore"):
        scale = float(max(np.max(np.abs(B)), np.max(np.abs(D))))
        ok = np.isfinite(scale * scale)
    if not ok:  # the solvers form products of B and D: they would overflow to nan
        raise ConfigError(
            f"the coil fields per ampere overflow (max |B|, |dB/dx| = "
            f"{scale:.3g} T/A, T/(A m)): the coil values (winding_density, "
            "diameters, thickness) are outside any physical range (SI units)",
            source=system.name,
        )
    return B, D


def check_point(system: MSSSystem, point_m: np.ndarray) -> None:
    """ConfigError unless the point lies inside the helmet (between all inner coil faces)."""
    if system.coil is not None:
        for c in system.coil:
            d = float(c.inner_face_distance(point_m))
            if d <= 0:
                raise ConfigError(
                    f"point ({', '.join(f'{v * 100:g}' for v in point_m)}) cm is "
                    f"outside the helmet: {-d * 100:.3g} cm beyond the inner "
                    f"face of coil '{c.name}'"
                )
        return
    for k, ax in enumerate("xyz"):
        half = 0.5 * getattr(system.pairs, ax).face_gap
        if abs(point_m[k]) >= half:
            raise ConfigError(
                f"point {ax} = {point_m[k] * 100:g} cm is outside the helmet "
                f"(inner coil faces at +-{half * 100:g} cm)"
            )


def point_warnings(system: MSSSystem, point_m: np.ndarray) -> tuple[str, ...]:
    """Doubts about a point inside the helmet (m): outside the operating region declared in
    the file, or so close to the centre that it looks like metres given as centimetres."""
    r = system.region
    lo = np.array([r.x[0], r.y[0], r.z[0]])
    hi = np.array([r.x[1], r.y[1], r.z[1]])
    box = ", ".join(f"{a} {100 * l:g} to {100 * h:g}" for a, l, h in zip("xyz", lo, hi))
    out = []
    cm = ", ".join(f"{100 * v:g}" for v in point_m)
    if np.any(point_m < lo) or np.any(point_m > hi):
        out.append(
            f"the point ({cm}) cm is outside the operating region of {system.name} ({box} cm)"
        )
    size = float(np.max(hi - lo))
    reach = float(np.max(np.abs(point_m)))
    if 0 < reach < 0.02 * size:
        as_m = ", ".join(f"{1e4 * v:g}" for v in point_m)
        out.append(
            f"the point ({cm}) cm lies within {100 * reach:.3g} cm of the centre of a "
            f"region {100 * size:g} cm across: points are in centimetres here; if you "
            f"meant metres, give ({as_m}) cm"
        )
    return tuple(out)


def parse_skid(spec: str) -> tuple[str, float | None]:
    """``"none"``, ``"limited:20"`` (half-angle, degrees) or ``"unlimited"``."""
    s = str(spec).strip().lower()
    if s in ("none", "no", "0"):
        return "none", None
    if s == "unlimited":
        return "unlimited", None
    if s.startswith("limited"):
        _, colon, a = s.partition(":")
        if s != "limited" and not (colon and a):
            raise ConfigError(f"skid '{spec}': write limited:ANGLE (degrees), e.g. limited:20")
        try:
            ang = float(a) if a else 20.0
        except ValueError:
            raise ConfigError(
                f"skid '{spec}': the limited-skid angle must be a number of "
                "degrees, e.g. limited:20"
            ) from None
        if not (0 < ang < 90):
            raise ConfigError(f"skid '{spec}': the limited-skid angle must be in (0, 90) deg")
        return "limited", ang
    raise ConfigError(f"skid must be none, limited:ANGLE or unlimited (got '{spec}')")


def solve(
    point_cm: Any,
    direction: Any,
    skid: str = "none",
    system: MSSSystem | None = None,
    n_starts: int = 200,
    rank_rtol: float = st.DEFAULT_RANK_RTOL,
    alpha_min: float | None = None,
    cone: str = "true",
) -> st.SkidSolution:
    """Currents per newton for one seed position (cm, as in the text) and force direction.

    ``skid`` is "none" (eqs 10.5-10.16), "limited:ANGLE" (eqs 10.17-10.24; ``cone`` "true"
    limits the angle between seed and force, "disc" the eq 10.24 disc) or "unlimited"
    (eqs 10.1-10.4). ``alpha_min`` (T/N, default the helmet's) is the smallest field per
    newton that holds the seed. The result's ``warnings`` name a point outside the helmet's
    operating region or one that looks like metres given as centimetres.
    """
    system = system or _builtin()
    p = np.asarray(point_cm, dtype=float).reshape(-1)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ConfigError("point must be 3 finite numbers (cm)")
    pm = p / 100.0
    check_point(system, pm)
    f = st.unit_vectors(direction, "force direction")
    mode, ang = parse_skid(skid)
    amin = system.alpha_min if alpha_min is None else float(alpha_min)
    if not (np.isfinite(amin) and 0 <= amin <= ALPHA_MIN_MAX):
        raise ConfigError(
            f"alpha_min must be a field per newton between 0 and {ALPHA_MIN_MAX:g} T/N "
            f"(got {alpha_min})",
            param="alpha_min",
        )
    B, D = dipole_matrices(system, pm)
    B, D = B[0], D[0]
    g = system.seed_moment
    if mode == "none":
        sol = st.no_skid(B, D, g, f, alpha_min=amin, rank_rtol=rank_rtol)
    elif mode == "limited":
        sol = limited_skid(
            B, D, g, f, eps_max_deg=ang, alpha_min=amin, rank_rtol=rank_rtol, cone=cone
        )
    else:
        sol = unlimited_skid(B, D, g, f, n_starts=n_starts)
    return replace(sol, warnings=point_warnings(system, pm))
