"""Currents per newton of a stereotaxis helmet at one point (Meeker 1996, section 10.2):
the dipole matrices ``B[p]`` and ``D_j[p]`` (eqs 4.5-4.7) from the coil field engine and the
no-skid, limited-skid and unlimited-skid solutions of :mod:`magsus.inverse.skid`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from magsus.errors import ConfigError
from magsus.inverse import skid as st
from magsus.inverse.limited_skid import limited_skid
from magsus.inverse.unlimited_skid import unlimited_skid
from magsus.systems.stereotaxis.schema import MSSSystem, _builtin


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

    p = np.atleast_2d(np.asarray(points_m, dtype=float))
    if p.shape[-1] != 3 or not np.all(np.isfinite(p)):
        raise ConfigError(f"points must be finite with 3 coordinates, got shape {p.shape}")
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
        raise ConfigError(f"the coil fields per ampere overflow (max |B|, |dB/dx| = "
                          f"{scale:.3g} T/A, T/(A m)): the coil values (winding_density, "
                          "diameters, thickness) are outside any physical range (SI units)",
                          source=system.name)
    return B, D


def check_point(system: MSSSystem, point_m: np.ndarray) -> None:
    """ConfigError unless the point lies inside the helmet (between all inner coil faces)."""
    if system.coil is not None:
        for c in system.coil:
            d = float(c.inner_face_distance(point_m))
            if d <= 0:
                raise ConfigError(f"point ({', '.join(f'{v * 100:g}' for v in point_m)}) cm is "
                                  f"outside the helmet: {-d * 100:.3g} cm beyond the inner "
                                  f"face of coil '{c.name}'")
        return
    for k, ax in enumerate("xyz"):
        half = 0.5 * getattr(system.pairs, ax).face_gap
        if abs(point_m[k]) >= half:
            raise ConfigError(f"point {ax} = {point_m[k] * 100:g} cm is outside the helmet "
                              f"(inner coil faces at +-{half * 100:g} cm)")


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
            raise ConfigError(f"skid '{spec}': the limited-skid angle must be a number of "
                              "degrees, e.g. limited:20") from None
        if not (0 < ang < 90):
            raise ConfigError(f"skid '{spec}': the limited-skid angle must be in (0, 90) deg")
        return "limited", ang
    raise ConfigError(f"skid must be none, limited:ANGLE or unlimited (got '{spec}')")


def solve(point_cm: Any, direction: Any, skid: str = "none",
          system: MSSSystem | None = None, n_starts: int = 200,
          rank_rtol: float = st.DEFAULT_RANK_RTOL) -> st.SkidSolution:
    """Currents per newton for one seed position (cm, as in the text) and force direction.

    ``skid`` is "none" (eqs 10.5-10.16), "limited:ANGLE" (eqs 10.17-10.24) or "unlimited"
    (eqs 10.1-10.4).
    """
    system = system or _builtin()
    p = np.asarray(point_cm, dtype=float).reshape(-1)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ConfigError("point must be 3 finite numbers (cm)")
    pm = p / 100.0
    check_point(system, pm)
    f = st.unit_vectors(direction, "force direction")
    mode, ang = parse_skid(skid)
    B, D = dipole_matrices(system, pm)
    B, D = B[0], D[0]
    g = system.seed_moment
    if mode == "none":
        return st.no_skid(B, D, g, f, alpha_min=system.alpha_min, rank_rtol=rank_rtol)
    if mode == "limited":
        return limited_skid(B, D, g, f, eps_max_deg=ang, alpha_min=system.alpha_min,
                            rank_rtol=rank_rtol)
    return unlimited_skid(B, D, g, f, n_starts=n_starts)
