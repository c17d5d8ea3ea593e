"""The stereotaxis-helmet file format (Meeker 1996, Table 10.1, and any helmet of six or more
coils): windings, coil pairs or a ``[[coil]]`` list, the operating region and the seed, with
the checks that coils do not intersect; :func:`load_mss` reads a built-in name or a TOML file.
"""

from __future__ import annotations

import math
from functools import lru_cache
from pathlib import Path
from typing import ClassVar, Literal

import numpy as np
from pydantic import field_validator, model_validator

from magsus.config import StrictModel, load_system
from magsus.errors import ConfigError
from magsus.inverse.skid import DEFAULT_ALPHA_MIN

COIL_ORDER = ("-X", "+X", "-Y", "+Y", "-Z", "+Z")
"""Column order of Tables 10.3-10.5."""

SEED_MOMENT_RANGE = (1e-9, 1e3)
"""Accepted seed dipole moments, A m^2: from a ~0.1 mm magnet to far beyond any implant (the
point-dipole model assumes a seed small against the coils)."""

ALPHA_MIN_MAX = 1e4
"""Largest accepted ``alpha_min``, T/N."""


class Winding(StrictModel):
    """A thick coil winding of uniform current density, SI units (Table 10.1's rows)."""

    inner_diameter: float
    outer_diameter: float
    thickness: float
    winding_density: float
    max_current: float

    @field_validator(
        "inner_diameter", "outer_diameter", "thickness", "winding_density", "max_current"
    )
    @classmethod
    def _positive(cls, v: float) -> float:
        if not np.isfinite(v) or v <= 0:
            raise ValueError("must be a positive number (SI units: m, turns/m^2, A)")
        return v

    @model_validator(mode="after")
    def _diameters(self) -> Winding:
        if self.inner_diameter >= self.outer_diameter:
            raise ValueError(
                f"inner_diameter ({self.inner_diameter} m) must be smaller than "
                f"outer_diameter ({self.outer_diameter} m)"
            )
        return self

    @property
    def turns(self) -> float:
        """Turns = winding density x winding cross-section."""
        return (
            self.winding_density
            * 0.5
            * (self.outer_diameter - self.inner_diameter)
            * self.thickness
        )


class CoilPair(Winding):
    """One pair of identical coils on a coordinate axis (a column of Table 10.1), SI units."""

    face_gap: float

    @field_validator("face_gap")
    @classmethod
    def _gap(cls, v: float) -> float:
        if not np.isfinite(v) or v <= 0:
            raise ValueError("must be a positive number (m)")
        return v

    @property
    def centre_distance(self) -> float:
        """Machine centre to each coil centre, m: half the inner-face gap plus half the
        coil thickness."""
        return 0.5 * self.face_gap + 0.5 * self.thickness


def _windings_intersect(pa: CoilPair, pb: CoilPair, n: int = 25) -> bool:
    """Do the windings of a pair on one axis and a pair on a perpendicular axis share space?

    Coil A (axis x) fills ``x in [g_a, g_a + t_a]``, ``r_a <= sqrt(y^2 + z^2) <= R_a``; coil B
    (axis y) ``y in [g_b, g_b + t_b]``, ``r_b <= sqrt(x^2 + z^2) <= R_b`` (g half the face
    gap, t the thickness, r, R the radii).  They meet where some ``z^2`` satisfies both radial
    bounds for some (x, y) in the two axial ranges, tested on an ``n x n`` grid (the bounds
    are monotonic in x and y, so the grid only blurs tangencies).  By symmetry this covers
    all eight coil pairs of the two axes."""
    ga, gb = 0.5 * pa.face_gap, 0.5 * pb.face_gap
    x = np.linspace(ga, ga + pa.thickness, n)[:, None]
    y = np.linspace(gb, gb + pb.thickness, n)[None, :]
    lo = np.maximum(
        np.maximum((0.5 * pa.inner_diameter) ** 2 - y**2, (0.5 * pb.inner_diameter) ** 2 - x**2),
        0.0,
    )
    hi = np.minimum((0.5 * pa.outer_diameter) ** 2 - y**2, (0.5 * pb.outer_diameter) ** 2 - x**2)
    return bool(np.any(hi >= lo))


def _winding_points(c: HelmetCoil, nr: int = 6, nz: int = 6, nphi: int = 96) -> np.ndarray:
    """Points filling the winding of a helmet coil (its cross-section on an nr x nz grid,
    swept over nphi angles), m, shape (nr nz nphi, 3)."""
    ax = np.asarray(c.axis, float)
    u = np.cross(ax, [1.0, 0.0, 0.0] if abs(ax[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(ax, u)
    r = np.linspace(0.5 * c.inner_diameter, 0.5 * c.outer_diameter, nr)
    z = np.linspace(-0.5 * c.thickness, 0.5 * c.thickness, nz)
    phi = np.linspace(0.0, 2 * np.pi, nphi, endpoint=False)
    R, Z, F = np.meshgrid(r, z, phi, indexing="ij")
    pts = (
        np.asarray(c.centre)[None]
        + Z.reshape(-1, 1) * ax
        + (R * np.cos(F)).reshape(-1, 1) * u
        + (R * np.sin(F)).reshape(-1, 1) * v
    )
    return pts


def _inside_winding(c: HelmetCoil, pts: np.ndarray) -> np.ndarray:
    d = pts - np.asarray(c.centre)
    z = d @ np.asarray(c.axis, float)
    rho = np.linalg.norm(d - z[:, None] * np.asarray(c.axis, float)[None], axis=1)
    return (
        (np.abs(z) <= 0.5 * c.thickness)
        & (rho >= 0.5 * c.inner_diameter)
        & (rho <= 0.5 * c.outer_diameter)
    )


def _coils_overlap(a: HelmetCoil, b: HelmetCoil) -> bool:
    """Do two helmet windings share space?  Points filling each winding (the cross-section
    on a 6 x 6 grid, 96 angles) are tested against the other winding, so overlaps thinner
    than about a sixth of the winding's build or thickness can pass.  Windings whose bounding
    spheres are apart are skipped."""
    ca, cb = np.asarray(a.centre), np.asarray(b.centre)
    ra = np.hypot(0.5 * a.outer_diameter, 0.5 * a.thickness)
    rb = np.hypot(0.5 * b.outer_diameter, 0.5 * b.thickness)
    if np.linalg.norm(ca - cb) > ra + rb:
        return False
    return bool(
        np.any(_inside_winding(b, _winding_points(a)))
        or np.any(_inside_winding(a, _winding_points(b)))
    )


class Pairs(StrictModel):
    x: CoilPair
    y: CoilPair
    z: CoilPair


class HelmetCoil(Winding):
    """One coil of a general helmet (``[[coil]]`` in the TOML), SI units.

    ``centre`` is the centre of the winding (m) and ``axis`` points from the coil towards the
    operating region; a positive current makes the coil's field on its axis point along
    ``axis`` (the convention of the six-coil tables: from the coil towards the centre).
    """

    name: str
    centre: tuple[float, float, float]
    axis: tuple[float, float, float]

    @field_validator("name")
    @classmethod
    def _named(cls, v: str) -> str:
        if not v.strip():
            raise ValueError("must be a non-empty coil name")
        return v.strip()

    @field_validator("axis")
    @classmethod
    def _unit(cls, v: tuple[float, float, float]) -> tuple[float, float, float]:
        n = math.hypot(*v)  # no overflow for 1e308 components (it scales first)
        if not (n > 0 and math.isfinite(n)):
            raise ValueError("must be a non-zero direction (it is normalised)")
        return tuple(float(x) / n for x in v)

    def inner_face_distance(self, points: np.ndarray) -> np.ndarray:
        """Signed distance of points (..., 3), m, beyond the coil's inner face along its
        axis: positive on the operating-region side of the face."""
        return (np.asarray(points, float) - np.asarray(self.centre)) @ np.asarray(
            self.axis
        ) - 0.5 * self.thickness


class Region(StrictModel):
    """Operating region (box), m."""

    x: tuple[float, float]
    y: tuple[float, float]
    z: tuple[float, float]

    @field_validator("x", "y", "z")
    @classmethod
    def _ordered(cls, v: tuple[float, float]) -> tuple[float, float]:
        if not (np.isfinite(v[0]) and np.isfinite(v[1]) and v[0] < v[1]):
            raise ValueError("must be [low, high] with low < high (m)")
        return v


class MSSSystem(StrictModel):
    """Stereotaxis helmet and seed.

    Either ``[pairs]``: the six-coil MSS, three pairs of coils on the axes (the form of
    Table 10.1, ``magsus/data/mss.toml``), or ``[[coil]]``: any helmet of six or more coils,
    each with its centre and inward axis (e.g. ``magsus/data/mss-corners.toml``).
    """

    toml_kind: ClassVar[str | None] = "stereotaxis system (magsus mss)"

    kind: Literal["stereotaxis-helmet"] = "stereotaxis-helmet"
    name: str
    description: str = ""
    seed_moment: float
    alpha_min: float = DEFAULT_ALPHA_MIN
    default_skid_deg: float = 20.0
    region: Region
    pairs: Pairs | None = None
    coil: tuple[HelmetCoil, ...] | None = None

    @field_validator("seed_moment")
    @classmethod
    def _gamma(cls, v: float) -> float:
        if not (np.isfinite(v) and SEED_MOMENT_RANGE[0] <= v <= SEED_MOMENT_RANGE[1]):
            raise ValueError(
                f"seed dipole moment must be between {SEED_MOMENT_RANGE[0]:g} and "
                f"{SEED_MOMENT_RANGE[1]:g} A m^2 (the MSS seed, a 3 mm magnet, "
                f"has 0.016 A m^2), got {v:g}"
            )
        return v

    @field_validator("alpha_min")
    @classmethod
    def _amin(cls, v: float) -> float:
        if not (np.isfinite(v) and 0 <= v <= ALPHA_MIN_MAX):
            raise ValueError(
                f"must be between 0 and {ALPHA_MIN_MAX:g} T/N (field per newton "
                "of force; the published optima are 0-41 T/N)"
            )
        return v

    @field_validator("default_skid_deg")
    @classmethod
    def _skid(cls, v: float) -> float:
        if not (0 < v < 90):
            raise ValueError("must be in (0, 90) degrees")
        return v

    @model_validator(mode="after")
    def _inside(self) -> MSSSystem:
        if (self.pairs is None) == (self.coil is None):
            raise ValueError(
                "give the coils either as [pairs] (x, y, z: the six-coil form of "
                "Table 10.1) or as a list of [[coil]] tables, not "
                + ("both" if self.pairs is not None else "neither")
            )
        if self.pairs is not None:
            for ax in "xyz":
                lo, hi = getattr(self.region, ax)
                half = 0.5 * getattr(self.pairs, ax).face_gap
                if max(abs(lo), abs(hi)) >= half:
                    raise ValueError(
                        f"region.{ax} = [{lo}, {hi}] m reaches the inner face of "
                        f"the {ax.upper()} coils at +-{half:g} m"
                    )
            for a, b in (("x", "y"), ("x", "z"), ("y", "z")):
                if _windings_intersect(getattr(self.pairs, a), getattr(self.pairs, b)):
                    raise ValueError(
                        f"the {a.upper()} and {b.upper()} coils intersect: with "
                        "these diameters, thicknesses and face gaps their "
                        "windings share space (Table 10.1: the pairs clear each "
                        "other)"
                    )
            return self
        if len(self.coil) < 6:
            raise ValueError(
                f"{len(self.coil)} [[coil]] tables: a stereotaxis helmet needs at "
                "least 6 coils (no-skid control sets 3 force and 3 field "
                "components, eq 10.8)"
            )
        names = [c.name for c in self.coil]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"coil names must be unique; repeated: {', '.join(dup)}")
        corners = np.array(
            [[x, y, z] for x in self.region.x for y in self.region.y for z in self.region.z]
        )
        for c in self.coil:
            d = c.inner_face_distance(corners).min()
            if d <= 0:
                raise ValueError(
                    f"coil '{c.name}': the operating region reaches its inner "
                    f"face ({-d:.4g} m past it): the axis must point from the "
                    "coil towards the region and the region must lie inside "
                    "the helmet"
                )
        for i, a in enumerate(self.coil):
            for b in self.coil[i + 1 :]:
                if _coils_overlap(a, b):
                    raise ValueError(
                        f"coils '{a.name}' and '{b.name}' intersect: their windings share space"
                    )
        return self

    @property
    def coil_names(self) -> tuple[str, ...]:
        """Coil names in current-vector order (the table order -X, +X, -Y, +Y, -Z, +Z for the
        six-coil pairs form)."""
        if self.coil is None:
            return COIL_ORDER
        return tuple(c.name for c in self.coil)

    @property
    def n_coils(self) -> int:
        return len(self.coil_names)

    def coils(self):
        """The coils as :class:`magsus.geometry.Coil`, in :attr:`coil_names` order.

        Each coil's axis points from the coil towards the operating region (for the pairs
        form: the machine centre), so positive current makes its field at the centre point
        from the coil towards the centre (the convention of Tables 10.3-10.5)."""
        from magsus.geometry import Coil

        if self.coil is not None:
            return tuple(
                Coil(
                    0.5 * c.inner_diameter,
                    0.5 * c.outer_diameter,
                    c.thickness,
                    tuple(c.centre),
                    tuple(c.axis),
                    c.turns * c.max_current,
                )
                for c in self.coil
            )
        out = []
        for k, ax in enumerate("xyz"):
            pr: CoilPair = getattr(self.pairs, ax)
            for sgn in (-1.0, 1.0):
                pos = np.zeros(3)
                pos[k] = sgn * pr.centre_distance
                axis = np.zeros(3)
                axis[k] = -sgn
                out.append(
                    Coil(
                        0.5 * pr.inner_diameter,
                        0.5 * pr.outer_diameter,
                        pr.thickness,
                        tuple(pos),
                        tuple(axis),
                        pr.turns * pr.max_current,
                    )
                )
        return tuple(out)

    @property
    def turns(self) -> np.ndarray:
        """Turns of each coil in :attr:`coil_names` order."""
        if self.coil is not None:
            return np.array([c.turns for c in self.coil])
        return np.repeat([getattr(self.pairs, ax).turns for ax in "xyz"], 2)

    def to_magpylib(self, currents=None, loops=(8, 8)):
        """The helmet's coils as a ``magpylib.Collection`` of current loops
        (:func:`magsus.interop.magpylib.to_magpylib`; 8 x 8 loops per winding, within 1e-6 of
        the field engine away from the windings).

        Parameters
        ----------
        currents : sequence of float, optional
            Current of each coil, A (per turn; :attr:`coil_names` order); default 1 A each.
        """
        from magsus.interop.magpylib import to_magpylib

        cur = np.ones(len(self.turns)) if currents is None else np.asarray(currents, float)
        if cur.shape != self.turns.shape:
            raise ConfigError(
                f"currents must be {self.turns.size} values, one per coil (A)", param="currents"
            )
        return to_magpylib(self.coils(), cur * self.turns, loops=loops, names=list(self.coil_names))

    @property
    def max_current(self) -> np.ndarray:
        """Per-turn current limit of each coil, A."""
        if self.coil is not None:
            return np.array([c.max_current for c in self.coil])
        return np.repeat([getattr(self.pairs, ax).max_current for ax in "xyz"], 2)


def load_mss(name_or_path: str | Path = "mss") -> MSSSystem:
    """Load the built-in ``mss`` system or an MSS TOML file (one ConfigError on bad input)."""
    return load_system(MSSSystem, name_or_path)


@lru_cache(maxsize=4)
def _builtin() -> MSSSystem:
    return load_mss("mss")
