"""Per-coil field coefficients at the core (TP-3229 Tables A2-A5): as printed, completed to full
tensors (reference_tensor, complete_tensor), or computed from the coil geometry by the field
engine; and the check that a printed table describes the coils of its file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import permutations

import numpy as np

from magsus.errors import ConfigError, MagsusError
from magsus.fields import FIELD_NAMES
from magsus.results import Serializable
from magsus.systems.planar_array.schema import LgmssSystem

PRINTED_HALF_UNIT = 5e-5
"""Half a unit of the last printed digit of Tables A2-A5 (4 decimals), T, T/m, T/m^2."""

GEOMETRY_RTOL = 1e-6
"""Relative accuracy assumed for coefficients computed from geometry (the field engine
gives at least 6 significant digits)."""


def _sym3(t: dict[tuple[int, int, int], float]) -> np.ndarray:
    out = np.zeros((3, 3, 3))
    for idx, v in t.items():
        for p in set(permutations(idx)):
            out[p] = v
    return out


def rotation_z(angle) -> np.ndarray:
    """Rotation matrices about z by ``angle`` (rad), shape ``angle.shape + (3, 3)``."""
    a = np.asarray(angle, dtype=float)
    c, s = np.cos(a), np.sin(a)
    r = np.zeros(a.shape + (3, 3))
    r[..., 0, 0] = c
    r[..., 0, 1] = -s
    r[..., 1, 0] = s
    r[..., 1, 1] = c
    r[..., 2, 2] = 1.0
    return r


@dataclass(frozen=True)
class CoilCoefficients(Serializable):
    """Field, gradient and second gradient of each coil alone at maximum current, at the
    core centre (Tables A2(b,c)-A5(b,c)).

    ``to_dict()`` holds the fields (full tensors); :attr:`per_coil` is the table form
    (per coil, the 15 tabulated names), written as ``coil_coefficients`` by
    :class:`~magsus.systems.planar_array.analysis.SuspensionAnalysis`.

    Attributes
    ----------
    B : ndarray (N, 3)
        Field, T.
    G : ndarray (N, 3, 3)
        Gradient, ``G[n, i, j] = dB_i/dx_j``, T/m.
    T : ndarray (N, 3, 3, 3)
        Second gradient, ``T[n, i, j, k] = d2B_i/dx_j dx_k`` (fully symmetric), T/m^2.
    source : str
        "published" (the printed tables) or "geometry" (the coil field engine).
    angles : ndarray (N,)
        Coil azimuths, rad.
    completed : bool
        True if the four second-gradient components absent from the tables
        (B_(yy)y, B_(yy)z, B_(yz)z, B_(zz)z) were completed by :func:`complete_tensor`
        (only needed away from zero yaw).
    precision : float
        Absolute uncertainty of the entries, T (tables: half a unit of the 4th decimal).
    """

    B: np.ndarray
    G: np.ndarray
    T: np.ndarray
    source: str
    angles: np.ndarray
    completed: bool = False
    precision: float = 0.0

    @property
    def n_coils(self) -> int:
        return int(self.B.shape[0])

    def __getitem__(self, name: str) -> np.ndarray:
        """Per-coil values of one of the 15 field names (e.g. ``"Bxz"``), shape (N,)."""
        idx = FIELD_NAMES[name]
        arr = (self.B, self.G, self.T)[len(idx) - 1]
        return arr[(slice(None),) + idx]

    def table(self) -> dict[str, np.ndarray]:
        """The 15 names -> per-coil arrays."""
        return {k: self[k] for k in FIELD_NAMES}

    @property
    def per_coil(self) -> list[dict[str, float]]:
        """Per coil, field name -> value (SI): the 15 tabulated names of Tables A2-A5."""
        return [{k: float(self[k][n]) for k in FIELD_NAMES} for n in range(self.n_coils)]


def reference_tensor(six: dict[str, float], bxz: float, location_radius: float) -> np.ndarray:
    """Full second-gradient tensor of the reference coil (on the +x axis) in its own frame.

    Its four printed mirror-even components (B_(xx)x, B_(xz)x, B_(xy)y, B_(xz)z) are kept;
    the mirror-odd ones vanish; B_(yy)z = -B_xz / R holds exactly for an axisymmetric coil
    at distance R from the core (from B_y = B_rho y/rho with B_rho = -B_x on the line
    joining them), and the z trace gives B_(zz)z = -B_(xz)x - B_(yy)z.

    Returns
    -------
    ndarray (3, 3, 3)
        ``T[i, j, k] = d2B_i/dx_j dx_k``, T/m^2.
    """
    tyyz = -bxz / location_radius
    return _sym3(
        {
            (0, 0, 0): six["Bxxx"],
            (0, 0, 2): six["Bxzx"],
            (0, 1, 1): six["Bxyy"],
            (0, 2, 2): six["Bxzz"],
            (1, 1, 2): tyyz,
            (2, 2, 2): -six["Bxzx"] - tyyz,
        }
    )


def complete_tensor(known: dict[str, float], angle: float, reference: np.ndarray) -> np.ndarray:
    """Full symmetric second-gradient tensor of one coil from its 6 printed components.

    The tables print B_(xx)x, B_(xy)x, B_(xz)x, B_(xy)y, B_(xy)z, B_(xz)z; of the four
    others, B_(yy)y and B_(zz)z are taken from the reference coil's tensor
    (:func:`reference_tensor`) rotated to this coil's azimuth (identical coils), and the two
    traces give B_(yz)z = -B_(xy)x - B_(yy)y and B_(yy)z = -B_(xz)x - B_(zz)z. The six
    printed values are kept exactly, so at zero yaw nothing changes; the completion only
    matters for the modes away from zero yaw.

    Parameters
    ----------
    known : dict
        The six printed components of this coil, T/m^2.
    angle : float
        Coil azimuth, rad.
    reference : ndarray (3, 3, 3)
        Reference coil tensor at azimuth 0, T/m^2.
    """
    r = rotation_z(angle)
    rot = np.einsum("ai,bj,ck,ijk->abc", r, r, r, reference)
    tyyy = float(rot[1, 1, 1])
    tzzz = float(rot[2, 2, 2])
    t = {
        (0, 0, 0): known["Bxxx"],
        (0, 0, 1): known["Bxyx"],
        (0, 0, 2): known["Bxzx"],
        (0, 1, 1): known["Bxyy"],
        (0, 1, 2): known["Bxyz"],
        (0, 2, 2): known["Bxzz"],
        (1, 1, 1): tyyy,
        (2, 2, 2): tzzz,
        (1, 2, 2): -known["Bxyx"] - tyyy,
        (1, 1, 2): -known["Bxzx"] - tzzz,
    }
    return _sym3(t)


def _tensors_from_table(
    tab: dict[str, np.ndarray], angles: np.ndarray, location_radius: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    n = len(angles)
    B = np.stack([tab["Bx"], tab["By"], tab["Bz"]], axis=1)
    G = np.zeros((n, 3, 3))
    for k, (i, j) in (
        ("Bxx", (0, 0)),
        ("Bxy", (0, 1)),
        ("Bxz", (0, 2)),
        ("Byy", (1, 1)),
        ("Byz", (1, 2)),
        ("Bzz", (2, 2)),
    ):
        G[:, i, j] = tab[k]
        G[:, j, i] = tab[k]
    # reference coil for the completion: coil 1, rotated back to azimuth 0 (exact when
    # coil 1 sits at azimuth 0, as in every built-in system; approximate otherwise, since
    # its unprinted components are unknown)
    r0 = rotation_z(-angles[0])
    g0 = r0 @ G[0] @ r0.T
    t1 = _sym3(
        {
            (0, 0, 0): tab["Bxxx"][0],
            (0, 0, 1): tab["Bxyx"][0],
            (0, 0, 2): tab["Bxzx"][0],
            (0, 1, 1): tab["Bxyy"][0],
            (0, 1, 2): tab["Bxyz"][0],
            (0, 2, 2): tab["Bxzz"][0],
        }
    )
    t1 = np.einsum("ai,bj,ck,ijk->abc", r0, r0, r0, t1)
    six = {"Bxxx": t1[0, 0, 0], "Bxzx": t1[0, 0, 2], "Bxyy": t1[0, 1, 1], "Bxzz": t1[0, 2, 2]}
    ref = reference_tensor(six, float(g0[0, 2]), location_radius)
    T = np.stack(
        [
            complete_tensor(
                {k: float(tab[k][m]) for k in tuple(FIELD_NAMES)[9:]}, float(angles[m]), ref
            )
            for m in range(n)
        ]
    )
    return B, G, T


def published_coefficients(system: LgmssSystem) -> CoilCoefficients:
    """Per-coil coefficients as printed (Tables A2(b,c)-A5(b,c)), from the system file.

    Raises
    ------
    ConfigError
        When the system file has no ``[published]`` table.
    """
    if system.published is None:
        raise ConfigError(
            "this system has no [published] coefficient table; use --fields geometry",
            source=system.name,
            key="published",
        )
    tab = {k: np.asarray(getattr(system.published, k), dtype=float) for k in FIELD_NAMES}
    angles = np.asarray(system.coils.angles_rad())
    B, G, T = _tensors_from_table(tab, angles, system.coils.location_radius)
    return CoilCoefficients(
        B, G, T, "published", angles, completed=True, precision=PRINTED_HALF_UNIT
    )


def coil_array(system: LgmssSystem):
    """The :class:`magsus.geometry.CoilArray` of a system (coil top faces at z = -h)."""
    from magsus.geometry import Coil, CoilArray, planar_array

    c = system.coils
    h = system.core.height
    if c.equally_spaced:
        return planar_array(
            c.count,
            c.outer_radius,
            c.inner_radius,
            c.height,
            c.location_radius,
            c.current_density_max,
            -h,
        )
    zc = -h - 0.5 * c.height
    return CoilArray(
        tuple(
            Coil.from_current_density(
                c.inner_radius,
                c.outer_radius,
                c.height,
                c.current_density_max,
                position=(c.location_radius * math.cos(a), c.location_radius * math.sin(a), zc),
                axis=(0.0, 0.0, -1.0),
            )
            for a in c.angles_rad()
        )
    )


def geometry_coefficients(system: LgmssSystem) -> CoilCoefficients:
    """Per-coil coefficients computed from the coil geometry by the magsus field engine, at
    maximum current (the engine's :func:`magsus.fields.field_tensors` gives the full
    second-gradient tensors; the 15 tabulated names equal
    :func:`magsus.fields.coil_coefficients`, checked in the tests). Without
    ``field_tensors`` the 15 names of ``coil_coefficients`` are completed like the printed
    tables."""
    try:
        from magsus import fields as engine
    except ImportError as exc:  # pragma: no cover - the engine ships with the package
        raise MagsusError(f"the coil field engine is not available ({exc})") from None
    arr = coil_array(system)
    angles = np.asarray(system.coils.angles_rad())
    if hasattr(engine, "field_tensors"):
        ft = engine.field_tensors(arr, np.zeros((1, 3)))
        at = np.array([c.ampere_turns_max for c in arr])
        B = ft.B[:, 0] * at[:, None]
        G = ft.grad[:, 0] * at[:, None, None]
        G = 0.5 * (G + np.swapaxes(G, 1, 2))
        T = ft.hess[:, 0] * at[:, None, None, None]
        completed = False
    else:  # pragma: no cover - older engine
        tab = engine.coil_coefficients(arr, (0.0, 0.0, 0.0))
        B, G, T = _tensors_from_table(tab, angles, system.coils.location_radius)
        completed = True
    scale = float(np.max(np.abs(np.concatenate([B.ravel(), G.ravel()]))))
    return CoilCoefficients(
        B, G, T, "geometry", angles, completed=completed, precision=GEOMETRY_RTOL * scale
    )


#: largest accepted difference of a printed coefficient from the geometry's, as a fraction of
#: that field's largest value over the coils (the TP-3229 tables agree to about 2 %)
TABLE_GEOMETRY_TOL = 0.10


def table_geometry_check(system: LgmssSystem, tol: float = TABLE_GEOMETRY_TOL) -> dict:
    """Does the ``[published]`` table belong to the file's coil geometry?

    Each of the 15 printed names is compared coil by coil with the field engine
    (:func:`geometry_coefficients`) relative to that name's largest magnitude over the coils
    (at least a tenth of the largest entry of the same derivative order); the worst name is
    returned.  A user who edits the geometry of a built-in file and keeps
    its printed table would otherwise get the paper's results for coils that are not there.

    Returns
    -------
    dict with ``consistent`` (bool), ``worst_field``, ``worst_coil`` (1-based),
    ``difference`` (fraction of the field's scale) and ``tolerance``.
    """
    pub = published_coefficients(system)
    geo = geometry_coefficients(system)
    order_scale = {
        n: float(
            np.max(
                np.abs(np.concatenate([geo[k] for k in FIELD_NAMES if len(FIELD_NAMES[k]) == n]))
            )
        )
        for n in (1, 2, 3)
    }
    worst = (0.0, next(iter(FIELD_NAMES)), 0)
    for k in FIELD_NAMES:
        g, p = geo[k], pub[k]
        # a name that is small for every coil (printed as -0.001) is judged against a tenth
        # of the largest entry of its derivative order, not against its own rounding
        scale = max(float(np.max(np.abs(g))), 0.1 * order_scale[len(FIELD_NAMES[k])])
        if scale == 0.0:
            continue
        d = np.abs(p - g) / scale
        n = int(np.argmax(d))
        if d[n] > worst[0]:
            worst = (float(d[n]), k, n)
    return {
        "consistent": bool(worst[0] <= tol),
        "worst_field": worst[1],
        "worst_coil": worst[2] + 1,
        "difference": worst[0],
        "tolerance": tol,
    }


def coefficients(system: LgmssSystem, fields: str = "published") -> CoilCoefficients:
    """Coefficients of ``system`` from the printed tables or from geometry."""
    if fields == "published":
        return published_coefficients(system)
    if fields == "geometry":
        return geometry_coefficients(system)
    raise ConfigError(f"unknown field source {fields!r} (use 'published' or 'geometry')")
