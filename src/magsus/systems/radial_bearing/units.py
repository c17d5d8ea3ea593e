"""The non-dimensional form of Appendix A for an SI bearing, and the way back to SI.

Meeker's fault search and direct-optimal law (ch. 7-9, App. A) work with mu0 = 1, unit gaps and
turns and pole areas relative to the largest: currents in units of ``g_o b_sat / (mu0 N)``,
forces in ``a b_sat^2 / mu0`` (a the largest pole area), flux densities in ``b_sat`` and
displacements in ``g_o``. :func:`unit_form` builds that bearing from an SI one and returns the
scales; ``value_SI = value * scale``:

* current: ``I = g_o b_sat / (mu0 N)``, A;
* force: ``F = a b_sat^2 / mu0``, N;
* flux density: ``b_sat``, T; length: ``g_o``, m;
* force matrices: ``M_SI = (F / I^2) M`` (eq. 3.14 in both units), tested in
  ``tests/systems/radial_bearing/test_operating_point.py``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from magsus.actuators.circuit import radial_bearing
from magsus.constants import MU0
from magsus.errors import ConfigError
from magsus.results import Serializable
from magsus.systems.radial_bearing.model import RadialBearing


@dataclass(frozen=True)
class UnitScales(Serializable):
    """SI values of the non-dimensional units of App. A (value_SI = value * scale)."""

    current_A: float
    force_N: float
    flux_T: float
    length_m: float

    @property
    def M_N_per_A2(self) -> float:
        """Scale of the force matrices, N/A^2 (``F / I^2``)."""
        return self.force_N / self.current_A**2

    _json_extra = ("M_N_per_A2",)


def unit_form(bearing: RadialBearing, b_sat: float) -> tuple[RadialBearing, UnitScales]:
    """The App. A form of an SI radial bearing and the scales back to SI.

    Raises
    ------
    ConfigError
        The bearing is already non-dimensional, has no pole angles, or its poles differ in gap
        or turns (the App. A form has one g_o and one N; areas may differ), or ``b_sat`` is not
        a positive flux density.
    """
    if bearing.is_nondimensional:
        raise ConfigError("the bearing is already in the non-dimensional form of App. A")
    if not bearing.angles_deg:
        raise ConfigError(
            "the non-dimensional form of App. A is for radial bearings (pole angles)",
            source=bearing.source,
        )
    if not (b_sat is not None and np.isfinite(b_sat) and b_sat > 0):
        raise ConfigError(
            f"b_sat must be a positive flux density, T (got {b_sat}): the "
            "non-dimensional form measures flux in b_sat",
            param="b_sat",
        )
    c = bearing.circuit
    for key, unit in (("gap", "m"), ("turns", "")):
        v = np.asarray(getattr(c, key), dtype=float)
        if np.max(np.abs(v / v[0] - 1)) > 1e-12:
            j = int(np.argmax(np.abs(v / v[0] - 1)))
            raise ConfigError(
                f"the non-dimensional form of App. A needs one {key} for every "
                f"pole; pole {j + 1} has {v[j]:g} {unit}, pole 1 {v[0]:g} {unit}".replace(
                    "  ", " "
                ),
                source=bearing.source,
                key=bearing.config_key(j, key),
            )
    area = np.asarray(c.area, dtype=float)
    g0, turns, amax = float(c.gap[0]), float(c.turns[0]), float(area.max())
    nd = radial_bearing(list(bearing.angles_deg), area / amax, 1.0, 1.0, mu0=1.0, name=c.name)
    scales = UnitScales(g0 * b_sat / (MU0 * turns), amax * b_sat**2 / MU0, float(b_sat), g0)
    return dataclasses.replace(bearing, circuit=nd, config=None, bias=None, bias_level=None), scales


def b_sat_of(bearing: RadialBearing, b_sat: float | None = None) -> float | None:
    """``b_sat`` (T) if given, else the file's ``[operating_point] b_sat``, else None."""
    if b_sat is not None:
        return float(b_sat)
    cfg = bearing.config.operating_point if bearing.config is not None else None
    return None if cfg is None or cfg.b_sat is None else float(cfg.b_sat)


def in_unit_form(
    bearing: RadialBearing, b_sat: float | None = None, what: str = "this analysis"
) -> tuple[RadialBearing, UnitScales | None]:
    """The bearing in the non-dimensional form of App. A and the scales back to SI (None for
    a bearing that is non-dimensional already). An SI bearing needs ``b_sat`` (argument or
    ``[operating_point] b_sat``): flux is measured in it."""
    if bearing.is_nondimensional:
        return bearing, None
    b = b_sat_of(bearing, b_sat)
    if b is None:
        raise ConfigError(
            f"b_sat (T) is needed: {what} works in the non-dimensional form of "
            "App. A, with flux in units of the saturation flux density, and this "
            "file is in SI units; give b_sat (in [operating_point] or as an "
            'argument), or write the bearing with units = "nondimensional"',
            source=bearing.source,
            param="b_sat",
        )
    return unit_form(bearing, b)
