"""Workspace maps of a helmet: current norm and worst coil current per newton over force
directions at a point (:func:`direction_map`) and over slices of the operating region
(:func:`workspace_slice`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from magsus.errors import ConfigError
from magsus.inverse import skid as st
from magsus.inverse.unlimited_skid import sphere_points, unlimited_skid_batch
from magsus.results import Serializable
from magsus.systems.stereotaxis.model import check_point, dipole_matrices
from magsus.systems.stereotaxis.schema import MSSSystem, _builtin

# ----------------------------------------------------------------------------------------
# workspace maps
# ----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class DirectionMap(Serializable):
    """Current norm and worst coil current per newton over force directions at one point.

    ``theta_deg`` (polar angle from +z) x ``phi_deg`` (azimuth) grid; per mode arrays of shape
    (ntheta, nphi), +inf where no aligned solution; ``singular`` marks no-skid directions
    whose G is rank deficient (sigma_min/sigma_max < rank_rtol); ``sigma_ratio`` of G;
    ``det`` of the no-skid G (its zero set is the singular set of directions; not in
    ``to_dict``).
    """

    point_cm: np.ndarray
    theta_deg: np.ndarray
    phi_deg: np.ndarray
    norm: dict[str, np.ndarray]
    worst: dict[str, np.ndarray]
    singular: np.ndarray
    sigma_ratio: np.ndarray
    det: np.ndarray

    _json_exclude = ("det",)


def _limited_grid_batch(
    B: np.ndarray,
    D: np.ndarray,
    g: float,
    F: np.ndarray,
    skid_deg: float,
    step_deg: float,
    alpha_min: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Limited-skid minimum over a grid of the (true) skid cone (no local refinement) for many
    cases: returns (norm, worst) per case, A/N.  Used for maps; an upper bound on the
    refined optimum of :func:`magsus.inverse.limited_skid.limited_skid`."""
    m = int(np.ceil(skid_deg / step_deg))
    e = np.radians(np.arange(-m, m + 1) * step_deg)
    E1, E2 = np.meshgrid(e, e, indexing="ij")
    ins = np.cos(E1) * np.cos(E2) >= np.cos(np.radians(skid_deg)) * (1 - 1e-15)  # true cone
    e1, e2 = E1[ins], E2[ins]
    K = len(F)
    norm = np.empty(K)
    worst = np.empty(K)
    for k in range(K):
        fh = st.skid_direction(F[k], e1, e2)
        r = st.no_skid_batch(B[k], D[k], g, F[k], fhat=fh, alpha_min=alpha_min)
        c = r.cost
        j = int(np.argmin(c))
        norm[k] = np.sqrt(c[j])
        worst[k] = r.worst[j]
    return norm, worst


def _all_modes(
    B: np.ndarray,
    D: np.ndarray,
    F: np.ndarray,
    system: MSSSystem,
    skid_deg: float,
    limited_step_deg: float,
    n_starts: int,
    modes: tuple[str, ...],
) -> tuple[dict, dict, np.ndarray, np.ndarray]:
    g = system.seed_moment
    norm, worst = {}, {}
    r = st.no_skid_batch(B, D, g, F, alpha_min=system.alpha_min)
    norm["none"] = np.sqrt(r.cost)
    worst["none"] = r.worst
    if "limited" in modes:
        norm["limited"], worst["limited"] = _limited_grid_batch(
            B, D, g, F, skid_deg, limited_step_deg, system.alpha_min
        )
    if "unlimited" in modes:
        u = unlimited_skid_batch(B, D, g, F, n_starts=n_starts)
        c = u["currents"]
        ok = np.all(np.isfinite(c), axis=1)
        norm["unlimited"] = np.where(ok, np.sqrt(u["cost"]), np.inf)
        worst["unlimited"] = np.where(ok, np.max(np.abs(np.nan_to_num(c)), axis=1), np.inf)
    return norm, worst, r.rank < 6, r.sigma_ratio


def direction_map(
    point_cm: Any,
    system: MSSSystem | None = None,
    ntheta: int = 19,
    nphi: int = 36,
    skid_deg: float = 20.0,
    limited_step_deg: float = 2.0,
    n_starts: int = 8,
    modes: tuple[str, ...] = ("none", "limited", "unlimited"),
) -> DirectionMap:
    """Current norm and worst coil current per newton over all force directions at a point.

    Limited skid is minimised over a ``limited_step_deg`` grid of the cone and unlimited skid
    by Newton from ``n_starts`` starts per direction (upper bounds on the refined optima).

    Meeker (1996) section 10.2: no skid eqs 10.5-10.16
    (:func:`magsus.inverse.skid.no_skid_batch`), limited skid eqs 10.17-10.24 (the
    no-skid solution for every field direction ``f_hat_d(eps1, eps2)`` of eqs 10.20-10.21 on
    the grid of the cone, the smallest ``i'i`` kept), unlimited skid eqs 10.1-10.4
    (:func:`magsus.inverse.unlimited_skid.unlimited_skid_batch`). Force of 1 N along each
    direction; fields and gradients per coil ampere from :func:`dipole_matrices`.

    Parameters
    ----------
    point_cm : (3,) array_like
        Seed position, cm (as in Table 10.2); must lie inside the helmet (ConfigError).
    system : MSSSystem, optional
        Helmet and seed (default the built-in ``mss`` of Table 10.1); its ``seed_moment``
        (A m^2) and ``alpha_min`` (T/N) are used.
    ntheta, nphi : int
        Grid of force directions: polar angle from +z on ``[0, 180]`` deg inclusive
        (``ntheta`` values), azimuth on ``[0, 360)`` deg (``nphi`` values).
    skid_deg : float
        Half-angle of the limited-skid cone, deg (the system's ``default_skid_deg`` is not
        used here).
    limited_step_deg : float
        Grid step of ``(eps1, eps2)`` over the cone, deg.
    n_starts : int
        Newton starts per direction for unlimited skid (seed 0).
    modes : tuple of str
        Subset of ``("none", "limited", "unlimited")``; "none" is always computed.

    Returns
    -------
    DirectionMap
        ``theta_deg`` (ntheta,), ``phi_deg`` (nphi,), deg; per mode ``norm`` (Euclidean norm
        of the coil currents) and ``worst`` (largest ``|i_c|``), A/N, shape (ntheta, nphi),
        +inf where there is no aligned solution; ``singular`` (no-skid G of eq 10.9 of rank
        < 6), ``sigma_ratio`` (sigma_min/sigma_max of G) and ``det`` (det G for six coils,
        NaN for more; N^3 T^3/A^6, only its sign and zero set matter).

    Raises
    ------
    ConfigError
        Point outside the helmet, or coil fields that overflow.
    """
    system = system or _builtin()
    p = np.asarray(point_cm, float) / 100
    check_point(system, p)
    th = np.linspace(0, 180, ntheta)
    ph = np.linspace(0, 360, nphi, endpoint=False)
    T, P = np.meshgrid(np.radians(th), np.radians(ph), indexing="ij")
    F = np.stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)], -1).reshape(-1, 3)
    B, D = dipole_matrices(system, p)
    K = len(F)
    Bk = np.broadcast_to(B[0], (K,) + B.shape[1:]).copy()
    Dk = np.broadcast_to(D[0], (K,) + D.shape[1:]).copy()
    norm, worst, sing, ratio = _all_modes(
        Bk, Dk, F, system, skid_deg, limited_step_deg, n_starts, modes
    )
    sh = (ntheta, nphi)
    det = st.g_det(st.g_matrix(Bk, Dk, system.seed_moment, F))
    return DirectionMap(
        np.asarray(point_cm, float),
        th,
        ph,
        {k: v.reshape(sh) for k, v in norm.items()},
        {k: v.reshape(sh) for k, v in worst.items()},
        sing.reshape(sh),
        ratio.reshape(sh),
        det.reshape(sh),
    )


@dataclass(frozen=True)
class WorkspaceSlice(Serializable):
    """Maps over a plane of the operating region for a set of force directions.

    ``u_cm``, ``v_cm``: grid axes (the two in-plane coordinates); per mode arrays
    (nu, nv, ndir) of the current norm and worst coil current per newton (+inf where no
    aligned solution); ``sigma_ratio`` (nu, nv, ndir) of the no-skid G and ``singular``
    its rank-deficient set; ``directions`` (ndir, 3).
    """

    plane: str
    value_cm: float
    u_cm: np.ndarray
    v_cm: np.ndarray
    directions: np.ndarray
    norm: dict[str, np.ndarray]
    worst: dict[str, np.ndarray]
    singular: np.ndarray
    sigma_ratio: np.ndarray

    def median(self, mode: str, what: str = "norm") -> np.ndarray:
        """Median over the force directions (inf counts as large), shape (nu, nv)."""
        return np.median(getattr(self, what)[mode], axis=-1)


def generic_directions(n: int = 16) -> np.ndarray:
    """``n`` well-spread unit force directions in general position (a Fibonacci sphere turned
    by a fixed rotation), so that none lies in a symmetry plane of the helmet: on those
    planes in-plane directions are exactly singular (example 1.5) and would dominate maps."""
    from scipy.spatial.transform import Rotation

    R = Rotation.from_euler("xyz", [0.31, 0.53, 0.71]).as_matrix()
    return sphere_points(n) @ R.T


def workspace_slice(
    plane: str = "z",
    value_cm: float = 0.0,
    n: int = 11,
    directions: np.ndarray | None = None,
    system: MSSSystem | None = None,
    skid_deg: float = 20.0,
    limited_step_deg: float = 2.0,
    n_starts: int = 8,
    modes: tuple[str, ...] = ("none", "limited", "unlimited"),
) -> WorkspaceSlice:
    """Current norm and worst coil current per newton on an ``n x n`` grid of a plane of the
    operating region (``plane`` "x", "y" or "z" = ``value_cm``) for each force direction
    (default: 16 generic directions, :func:`generic_directions`).

    Same solvers as :func:`direction_map` (Meeker (1996) section 10.2: no skid eqs
    10.5-10.16, limited skid on a grid of the cone eqs 10.17-10.24, unlimited skid eqs
    10.1-10.4), for a 1 N force along each direction at every grid point.

    Parameters
    ----------
    plane : {"x", "y", "z"}
        Coordinate held fixed.
    value_cm : float
        Its value, cm.
    n : int
        Grid points per in-plane axis; the two other coordinates span the system's operating
        ``region`` (``[lo, hi]`` per axis, m in the TOML) uniformly, ends included.
    directions : (ndir, 3) array_like, optional
        Force directions (normalised here); default ``generic_directions(16)``.
    system : MSSSystem, optional
        Helmet and seed (default the built-in ``mss``).
    skid_deg : float
        Limited-skid half-angle, deg.
    limited_step_deg : float
        Grid step over the skid cone, deg.
    n_starts : int
        Newton starts per case for unlimited skid.
    modes : tuple of str
        Subset of ``("none", "limited", "unlimited")``; "none" is always computed.

    Returns
    -------
    WorkspaceSlice
        ``u_cm``, ``v_cm`` (n,) cm: the in-plane axes in increasing coordinate order (for
        plane "y": x then z); per mode ``norm`` and ``worst`` (A/N) of shape (n, n, ndir),
        +inf where there is no aligned solution; ``singular`` and ``sigma_ratio`` of the
        no-skid G (n, n, ndir); ``directions`` (ndir, 3) unit vectors.

    Raises
    ------
    ConfigError
        Bad ``plane`` or directions; a grid corner outside the helmet. Only the first and
        last grid points (two opposite corners) are checked, which covers the box-shaped
        pairs helmet but not every ``[[coil]]`` helmet.
    """
    system = system or _builtin()
    if plane not in ("x", "y", "z"):
        raise ConfigError(f"plane must be x, y or z (got {plane!r})")
    if directions is None:
        directions = generic_directions(16)
    F0 = st.unit_vectors(directions, "force direction")
    k = "xyz".index(plane)
    others = [a for a in range(3) if a != k]
    reg = [system.region.x, system.region.y, system.region.z]
    u = np.linspace(*reg[others[0]], n) * 100
    v = np.linspace(*reg[others[1]], n) * 100
    U, V = np.meshgrid(u, v, indexing="ij")
    P = np.zeros((n, n, 3))
    P[..., k] = value_cm
    P[..., others[0]] = U
    P[..., others[1]] = V
    P = P.reshape(-1, 3) / 100
    # the helmet interior is an intersection of half-spaces (convex): the four corners of
    # the square decide for every point of it
    for q in P.reshape(n, n, 3)[[0, 0, -1, -1], [0, -1, 0, -1]]:
        check_point(system, q)
    B, D = dipole_matrices(system, P)
    nd = len(F0)
    Bk = np.repeat(B, nd, axis=0)
    Dk = np.repeat(D, nd, axis=0)
    F = np.tile(F0, (len(P), 1))
    norm, worst, sing, ratio = _all_modes(
        Bk, Dk, F, system, skid_deg, limited_step_deg, n_starts, modes
    )
    sh = (n, n, nd)
    return WorkspaceSlice(
        plane,
        float(value_cm),
        u,
        v,
        F0,
        {m: a.reshape(sh) for m, a in norm.items()},
        {m: a.reshape(sh) for m, a in worst.items()},
        sing.reshape(sh),
        ratio.reshape(sh),
    )
