"""The radial-bearing model: one object for every bearing analysis, command and report.

A :class:`RadialBearing` is a reluctance actuator (Meeker 1996 ch. 3: pole areas, turns, gaps,
pole angles; :class:`~magsus.actuators.circuit.ReluctanceActuator`) with the stator around it
(back-iron and journal widths, :mod:`magsus.actuators.stator`, eqs 8.10-8.16) and, where an
analysis needs one, a bias (operating) current vector. Everything the analyses use is derived
from these once: the force matrices M_j (eq. 3.14) and their position derivatives (eqs
3.36-3.39), the gap-flux map V (eq. 3.9), the stator flux map V_s (eq. 8.16), the inductance
(eq. 3.7) and the verified symmetry group of the pole layout (used by the fault catalogue).

The fault engine (:mod:`magsus.inverse.faults`) takes a RadialBearing as its model; the
direct-optimal analysis takes one with a bias (:meth:`RadialBearing.with_bias`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from magsus.actuators.circuit import ReluctanceActuator, symmetric_radial_bearing
from magsus.actuators.stator import StatorFluxMap, stator_flux_map
from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.failure_maps import SymmetryOp, symmetry_group
from magsus.results import Serializable
from magsus.systems.radial_bearing.schema import ReluctanceActuatorModel, load_actuator

BIAS_SCHEMES = ("NSNS", "NNSS")
"""Bias patterns of :meth:`RadialBearing.with_bias` (Meeker 1996 section 9.1)."""


@dataclass(frozen=True, eq=False)
class RadialBearing(Serializable):
    """A radial bearing (or multi-dof reluctance actuator) and its stator.

    Parameters
    ----------
    circuit : ReluctanceActuator
        The magnetic circuit (eq. 3.9): pole areas (m^2), turns, gaps (m), pole angles.
    name : str
        Label used in results (the built-in name or file the user gave).
    source : str
        Where the description came from (for error messages).
    config : ReluctanceActuatorModel, optional
        The validated file, when the bearing was loaded from one (its keys name errors).
    back_iron_width, journal_width : float
        Back-iron and journal section widths relative to the pole-leg width (App. A.1: 0.5).
    bias : ndarray (n,), optional
        Bias currents i_o (A, or the non-dimensional unit of App. A), from
        :meth:`with_bias`.
    bias_level : float, optional
        The level c of ``bias = c * pattern``.
    """

    circuit: ReluctanceActuator
    name: str = ""
    source: str = ""
    config: ReluctanceActuatorModel | None = None
    back_iron_width: float = 0.5
    journal_width: float | None = 0.5
    bias: np.ndarray | None = None
    bias_level: float | None = None

    _json_exclude = (
        "circuit",
        "source",
        "config",
        "back_iron_width",
        "journal_width",
        "bias",
        "bias_level",
    )
    _json_extra = ("n", "angles_deg", "M")

    # ------------------------------------------------------------------ construction
    @classmethod
    def load(
        cls,
        name_or_path: str | Path,
        *,
        back_iron_width: float = 0.5,
        journal_width: float | None = 0.5,
    ) -> RadialBearing:
        """A bearing from a built-in name (``bearing-sym8`` or ``sym8``, ...) or a TOML file.

        Raises
        ------
        ConfigError
            Naming the file and the key that is wrong.
        """
        circuit, config = load_actuator(str(name_or_path))
        return cls(
            circuit,
            str(name_or_path),
            str(name_or_path),
            config,
            float(back_iron_width),
            journal_width,
        )

    def with_iron(
        self, back_iron_width: float, journal_width: float | None = None
    ) -> RadialBearing:
        """The same bearing with other back-iron and journal widths (relative to the legs;
        ``journal_width`` defaults to ``back_iron_width``)."""
        w = float(back_iron_width)
        if not (np.isfinite(w) and w > 0):
            raise ConfigError(f"back_iron_width must be a positive number (got {w:g})")
        return dataclasses.replace(
            self, back_iron_width=w, journal_width=w if journal_width is None else journal_width
        )

    def with_bias(self, level: float, scheme: str = "NSNS") -> RadialBearing:
        """The same bearing biased by ``i_o = level * pattern`` (Meeker 1996 section 9.1).

        ``scheme`` "NSNS" alternates the pole polarities ({1, -1, 1, -1, ...}); "NNSS" pairs
        them ({1, 1, -1, -1, ...}).

        Raises
        ------
        ConfigError
            ``level`` not positive, or the scheme unknown, or the bearing not a radial
            bearing with an even number of poles >= 6.
        InfeasibleError
            The bias makes a force (the layout is not symmetric enough for the scheme), or
            saturates the stator on its own (flux in units of b_sat, App. A).
        """
        if not (np.isfinite(level) and level > 0):
            raise ConfigError(
                f"bias_level must be a positive number (got {level})", param="bias_level"
            )
        if self.k != 2 or self.circuit.angles_deg is None:
            raise ConfigError(
                f"{self.name}: a bias pattern needs a radial bearing "
                "(2 force directions, pole angles)"
            )
        n = self.n
        if n % 2 or n < 6:
            raise ConfigError(
                f"{self.name}: NSNS/NNSS biasing needs an even number of poles >= 6 (got {n})"
            )
        j = np.arange(n)
        if scheme.upper() == "NSNS":
            pattern = (-1.0) ** j
        elif scheme.upper() == "NNSS":
            pattern = np.where((j // 2) % 2 == 0, 1.0, -1.0)
        else:
            raise ConfigError(f"bias scheme must be NSNS or NNSS (got {scheme!r})", param="scheme")
        io = level * pattern
        with np.errstate(over="ignore", invalid="ignore"):  # a huge bias: reported below
            f0 = np.abs(np.einsum("a,jab,b->j", io, self.M, io)).max()
            scale = np.float64(max(1.0, level)) ** 2
        if f0 > 1e-9 * scale:
            raise InfeasibleError(
                f"{self.name}: the {scheme} bias produces a force "
                f"({f0:.3g}); the bearing is not symmetric enough for this "
                "bias scheme"
            )
        with np.errstate(over="ignore", invalid="ignore"):
            b0 = float(np.max(np.abs(self.stator.Vs @ io)))
        if not b0 < 1.0:  # flux in units of b_sat (App A): no force is left before saturation
            raise InfeasibleError(
                f"the bias currents alone already saturate the stator (|V_s i_o| = {b0:.3g} "
                f">= b_sat = 1 with bias {level:g} and back-iron width "
                f"{self.back_iron_width:g}): choose a smaller bias or a wider back iron"
            )
        return dataclasses.replace(self, bias=io, bias_level=float(level))

    # ------------------------------------------------------------------ derived values
    @property
    def kind(self) -> str:
        """The system kind, ``"radial-bearing"``."""
        return "radial-bearing"

    @property
    def n(self) -> int:
        """Number of coils (= poles)."""
        return int(self.circuit.n)

    @property
    def k(self) -> int:
        """Number of force directions."""
        return int(self.circuit.k)

    @property
    def angles_deg(self) -> tuple[float, ...]:
        """Pole angles from the x axis, degrees (empty for a general gap map)."""
        a = self.circuit.angles_deg
        return () if a is None else tuple(float(x) for x in a)

    @property
    def angles(self) -> np.ndarray:
        """Pole angles, rad."""
        return np.deg2rad(np.asarray(self.angles_deg, dtype=float))

    @property
    def is_nondimensional(self) -> bool:
        """True for the non-dimensional form of Appendix A (mu0 = 1)."""
        return self.circuit.mu0 == 1.0

    @cached_property
    def M(self) -> np.ndarray:
        """Force matrices M_j at the centred rotor, shape (k, n, n) (eq. 3.14)."""
        return np.asarray(self.circuit.M(), dtype=float)

    @cached_property
    def V(self) -> np.ndarray:
        """Gap flux density per current, b = V i, shape (n, n) (eq. 3.9)."""
        return np.asarray(self.circuit.V(), dtype=float)

    @cached_property
    def dM(self) -> np.ndarray:
        """dM[q, j] = dM_j/dx_q at the centred rotor (eqs. 3.36-3.39)."""
        return np.asarray(self.circuit.dM(), dtype=float)

    @cached_property
    def inductance(self) -> np.ndarray:
        """Inductance matrix L (eq. 3.7), H (non-dimensional for mu0 = 1)."""
        return np.asarray(self.circuit.inductance(), dtype=float)

    @cached_property
    def stator(self) -> StatorFluxMap:
        """V_s of eq. 8.16: flux density in every pole leg, back-iron and journal section."""
        area = np.asarray(self.circuit.area, dtype=float)
        return stator_flux_map(
            self.V, self.back_iron_width, self.journal_width, pole_width=area / area.max()
        )

    @property
    def limits(self) -> np.ndarray:
        """Distinct flux rows of V_s (rows equal up to sign removed), for hard flux limits."""
        return self.stator.unique_rows()

    @cached_property
    def symmetry(self) -> tuple[SymmetryOp, ...]:
        """Rotations and reflections that leave M_j and |V_s| invariant (identity first),
        found by testing them (:func:`magsus.inverse.failure_maps.symmetry_group`)."""
        if not self.angles_deg:
            return ()
        return symmetry_group(self.M, self.stator.Vs, self.angles_deg)

    def to_dict(self) -> dict:
        """Name, pole count and angles, M_j, the iron widths and the symmetry labels."""
        # a model summary, not its fields: the iron widths as the stator holds them (floats)
        # and the symmetry operations by label
        out = super().to_dict()
        out["back_iron_width"] = self.stator.back_iron_width
        out["journal_width"] = self.stator.journal_width
        out["symmetry"] = [s.label for s in self.symmetry]
        return out

    # ------------------------------------------------------------------ checks
    def config_key(self, pole: int, key: str) -> str:
        """The TOML key holding ``key`` (area, turns, gap) of pole ``pole`` (0-based): the
        pole's own ``poles[j].key`` or the top-level default."""
        if self.config is not None and getattr(self.config.poles[pole], key) is not None:
            return f"poles[{pole}].{key}"
        return key

    def require_unit_form(
        self,
        what: str,
        keys: tuple[str, ...] = ("area", "turns", "gap"),
        relative_area: bool = False,
    ) -> None:
        """ConfigError unless the bearing is in the non-dimensional form of App. A.

        The fault search and the direct-optimal law work in the units of App. A: currents in
        g_o b_sat/(mu0 N), flux densities in b_sat, forces in a b_sat^2/mu0. That needs
        ``units = "nondimensional"`` and the given ``keys`` equal to 1 on every pole (with
        ``relative_area``, the pole areas relative to the largest one instead).

        Parameters
        ----------
        what : str
            The analysis, for the message (e.g. "the fault search").
        """
        area_rule = (
            "the pole areas relative to the largest (largest area = 1)" if relative_area else ""
        )
        unit_keys = [k for k in keys if not (relative_area and k == "area")]
        need = (
            f"{what} works in the non-dimensional form of App. A (currents in "
            "g_o b_sat/(mu0 N), flux in b_sat, forces in a b_sat^2/mu0): give the bearing "
            f'with units = "nondimensional", {" = ".join(unit_keys)} = 1 on every pole'
            + (f" and {area_rule}" if area_rule else "")
        )
        if not self.is_nondimensional:
            raise ConfigError(f"{need}; this file is in SI units", source=self.source)
        for key in unit_keys:
            v = np.asarray(getattr(self.circuit, key), dtype=float)
            bad = np.flatnonzero(np.abs(v - 1.0) > 1e-12)
            if bad.size:
                j = int(bad[0])
                raise ConfigError(
                    f"{need}; pole {j + 1} has {key} = {v[j]:g}",
                    source=self.source,
                    key=self.config_key(j, key),
                )
        if relative_area:
            a = np.asarray(self.circuit.area, dtype=float)
            if abs(a.max() - 1.0) > 1e-12:
                j = int(np.argmax(a))
                raise ConfigError(
                    f"{need}; the largest pole area is {a[j]:g} (pole {j + 1})",
                    source=self.source,
                    key=self.config_key(j, "area"),
                )


def load_bearing(
    name_or_path: str | Path, *, back_iron_width: float = 0.5, journal_width: float | None = 0.5
) -> RadialBearing:
    """:meth:`RadialBearing.load`: a built-in name or a TOML file."""
    return RadialBearing.load(
        name_or_path, back_iron_width=back_iron_width, journal_width=journal_width
    )


def sym8_model(back_iron_width: float = 0.5, journal_width: float | None = 0.5) -> RadialBearing:
    """The non-dimensional symmetric 8-pole bearing of Appendix A (pole 1 at 22.5 deg)."""
    return RadialBearing(
        symmetric_radial_bearing(8),
        "symmetric 8-pole (App. A, non-dimensional)",
        back_iron_width=back_iron_width,
        journal_width=journal_width,
    )
