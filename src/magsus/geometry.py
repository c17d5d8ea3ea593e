"""Coil geometry: thick air-core solenoids and arrays of them (SI units throughout).

A :class:`Coil` is an air-core solenoid of rectangular winding cross-section with a uniform
azimuthal current density. Its field per ampere-turn is computed by :mod:`magsus.fields`.

Sense of the current
    Positive ampere-turns circulate right-handed about :attr:`Coil.axis`, so a coil carrying
    positive current has its magnetic dipole moment pointing along ``axis``.

The planar array of Groom & Britcher (1992), NASA TP-3229 (Tables A1-A5), is built by
:func:`planar_array`. The conventions below reproduce the per-coil coefficients of Tables
A2(b,c)-A5(b,c) (checked in ``tests/fields/test_coil_tables.py``): z up, the core centre at the
origin, coil n (1-based) centred on the circle of radius ``location_radius`` at azimuth
``2*pi*(n-1)/N`` counter-clockwise from +x (coil 1 on the +x axis), axes vertical, the coils'
TOP faces in the plane ``z = top_face_z`` (the study passes ``-h``, h = 0.9144 m of Table A1:
h is measured from the core centre to the top faces, not to the coil centres), and positive
current making each coil's dipole point DOWN (-z), i.e. ``axis = (0, 0, -1)``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass

import numpy as np

from magsus.errors import ConfigError
from magsus.results import Serializable

__all__ = ["Coil", "CoilArray", "planar_array"]


def _vec3(value, name: str) -> tuple[float, float, float]:
    try:
        arr = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a vector of 3 numbers (got {value!r})") from None
    if arr.shape != (3,):
        raise ConfigError(f"{name} must be a vector of 3 numbers (got {arr.size} values)")
    if not np.all(np.isfinite(arr)):
        raise ConfigError(f"{name} must be finite (got {tuple(arr.tolist())})")
    return (float(arr[0]), float(arr[1]), float(arr[2]))


def _positive(value, name: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name} must be a number (got {value!r})") from None
    if not math.isfinite(v) or v <= 0.0:
        raise ConfigError(f"{name} must be positive (got {value!r})")
    return v


@dataclass(frozen=True)
class Coil(Serializable):
    """A thick air-core solenoid with a uniform winding current density.

    Parameters
    ----------
    inner_radius, outer_radius : float
        Radii of the winding, m (``0 < inner_radius < outer_radius``).
    height : float
        Axial length of the winding, m.
    position : (3,) array-like
        Centre of the coil (midway between its two faces, on its axis), m.
    axis : (3,) array-like
        Direction of the coil axis; normalised on construction. Positive current
        circulates right-handed about it (dipole moment along ``axis``).
    ampere_turns_max : float
        Ampere-turns at maximum current, A. Fields are computed per ampere-turn; the
        per-coil coefficients of the paper are at this value.

    Raises
    ------
    ConfigError
        Non-positive radius or height, ``inner_radius >= outer_radius``, zero axis.
    """

    inner_radius: float
    outer_radius: float
    height: float
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    ampere_turns_max: float = 1.0

    def __post_init__(self) -> None:
        ri = _positive(self.inner_radius, "inner_radius")
        ro = _positive(self.outer_radius, "outer_radius")
        if ri >= ro:
            raise ConfigError(
                f"inner_radius ({ri:g} m) must be smaller than outer_radius ({ro:g} m)"
            )
        h = _positive(self.height, "height")
        pos = _vec3(self.position, "position")
        ax = np.asarray(_vec3(self.axis, "axis"))
        big = float(np.max(np.abs(ax)))
        if big == 0.0:
            raise ConfigError("axis must be a nonzero vector (got (0, 0, 0))")
        ax = ax / big  # scale first: 1e200 or 1e-320 components are fine
        ax = ax / float(np.linalg.norm(ax))
        try:
            at = float(self.ampere_turns_max)
        except (TypeError, ValueError):
            raise ConfigError(
                f"ampere_turns_max must be a number (got {self.ampere_turns_max!r})"
            ) from None
        if not math.isfinite(at):
            raise ConfigError(f"ampere_turns_max must be finite (got {at!r})")
        object.__setattr__(self, "inner_radius", ri)
        object.__setattr__(self, "outer_radius", ro)
        object.__setattr__(self, "height", h)
        object.__setattr__(self, "position", pos)
        object.__setattr__(self, "axis", (float(ax[0]), float(ax[1]), float(ax[2])))
        object.__setattr__(self, "ampere_turns_max", at)

    @classmethod
    def from_current_density(
        cls,
        inner_radius: float,
        outer_radius: float,
        height: float,
        current_density: float,
        position=(0.0, 0.0, 0.0),
        axis=(0.0, 0.0, 1.0),
    ) -> Coil:
        """Coil whose maximum ampere-turns follow from a winding current density.

        ``ampere_turns_max = J * (outer_radius - inner_radius) * height`` with J in A/m^2
        (NASA TP-3229 Tables A2(a)-A5(a) give J in A/cm^2: multiply by 1e4).
        """
        ri = _positive(inner_radius, "inner_radius")
        ro = _positive(outer_radius, "outer_radius")
        h = _positive(height, "height")
        try:
            j = float(current_density)
        except (TypeError, ValueError):
            raise ConfigError(
                f"current_density must be a number (got {current_density!r})"
            ) from None
        if not math.isfinite(j):
            raise ConfigError(f"current_density must be finite (got {current_density!r})")
        return cls(ri, ro, h, position, axis, j * max(ro - ri, 0.0) * h)

    @property
    def current_density_max(self) -> float:
        """Winding current density at maximum current, A/m^2."""
        return self.ampere_turns_max / ((self.outer_radius - self.inner_radius) * self.height)

    @property
    def bounding_radius(self) -> float:
        """Radius of the smallest sphere about :attr:`position` enclosing the winding, m."""
        return math.hypot(self.outer_radius, 0.5 * self.height)


@dataclass(frozen=True)
class CoilArray(Serializable):
    """An ordered, immutable collection of coils (coil n of the paper is ``coils[n-1]``)."""

    coils: tuple[Coil, ...]

    def __post_init__(self) -> None:
        coils = tuple(self.coils)
        if not coils:
            raise ConfigError("a coil array needs at least one coil")
        for i, c in enumerate(coils):
            if not isinstance(c, Coil):
                raise ConfigError(f"coil {i + 1} is not a Coil (got {type(c).__name__})")
        object.__setattr__(self, "coils", coils)

    def __len__(self) -> int:
        return len(self.coils)

    def __iter__(self) -> Iterator[Coil]:
        return iter(self.coils)

    def __getitem__(self, i):
        return self.coils[i]

    @property
    def ampere_turns_max(self) -> np.ndarray:
        """Maximum ampere-turns of each coil, A, shape (ncoil,)."""
        return np.array([c.ampere_turns_max for c in self.coils])


def as_coil_tuple(coils: Coil | CoilArray | Iterable[Coil]) -> tuple[Coil, ...]:
    """Normalise a coil, an array or an iterable of coils to a tuple of :class:`Coil`."""
    if isinstance(coils, Coil):
        return (coils,)
    if isinstance(coils, CoilArray):
        return coils.coils
    try:
        items = tuple(coils)
    except TypeError:
        raise ConfigError(
            f"coils must be a Coil, a CoilArray or a sequence of Coil objects "
            f"(got {type(coils).__name__})",
            param="coils",
        ) from None
    return CoilArray(items).coils


def planar_array(
    n: int,
    outer_radius: float,
    inner_radius: float,
    height: float,
    location_radius: float,
    current_density_max: float,
    top_face_z: float,
) -> CoilArray:
    """The planar array of N identical coils of NASA TP-3229 (Groom & Britcher 1992).

    Coil k = 1..n is centred at ``(R cos phi_k, R sin phi_k, top_face_z - height/2)`` with
    ``phi_k = 2*pi*(k-1)/n`` counter-clockwise from +x and ``R = location_radius``; its
    axis is ``(0, 0, -1)`` so that positive current makes its dipole point down. These are
    the conventions that reproduce Tables A2-A5 of the paper (see ``docs/fields.md``).

    Parameters
    ----------
    n : int
        Number of coils (>= 1).
    outer_radius, inner_radius, height : float
        Winding dimensions, m (Tables A2(a)-A5(a)).
    location_radius : float
        Array centre to each coil axis, m.
    current_density_max : float
        Maximum winding current density, A/m^2 (the tables print A/cm^2).
    top_face_z : float
        z of the coils' top faces, m; the study passes ``-h`` with h = 0.9144 m (Table A1).
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ConfigError(f"number of coils must be a positive integer (got {n!r})")
    rloc = float(location_radius)
    if not math.isfinite(rloc) or rloc < 0:
        raise ConfigError(f"location_radius must be non-negative (got {location_radius!r})")
    h = _positive(height, "height")
    ro = _positive(outer_radius, "outer_radius")
    gap = 2.0 * rloc * math.sin(math.pi / int(n)) if n > 1 else math.inf
    if gap < 2.0 * ro * (1 - 1e-9):
        raise ConfigError(
            f"the {n} coils overlap: neighbouring axes are {gap:.4g} m apart, less than two "
            f"outer radii ({2 * ro:.4g} m); increase location_radius or reduce outer_radius"
        )
    zc = float(top_face_z) - 0.5 * h
    coils = []
    for k in range(int(n)):
        phi = 2.0 * math.pi * k / int(n)
        coils.append(
            Coil.from_current_density(
                inner_radius,
                outer_radius,
                h,
                current_density_max,
                position=(rloc * math.cos(phi), rloc * math.sin(phi), zc),
                axis=(0.0, 0.0, -1.0),
            )
        )
    return CoilArray(tuple(coils))
