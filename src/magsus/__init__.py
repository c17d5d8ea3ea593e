"""magsus: analysis and design of magnetic suspension systems and active magnetic bearings.

The front door, in SI units throughout::

    import magsus
    system = magsus.load("sym8")          # a built-in name or a path to a TOML file
    result = magsus.analyze(system)       # the kind's standard analysis; options as keywords
    result.to_dict(); print(result.summary())
    magsus.report([system], out="my-report")   # HTML report: the figures of its kind

``magsus.builtin_systems()`` lists the built-in names; ``system.kind`` is one of
``"planar-array"``, ``"radial-bearing"``, ``"stereotaxis-helmet"``, ``"rotor"``
(:mod:`magsus.systems`). The engines are one import away: ``magsus.field_tensors``,
``magsus.field_map``, ``magsus.coil_coefficients`` (:mod:`magsus.fields`), ``magsus.Coil``
(:mod:`magsus.geometry`).

The package turns three classic documents into tested software:

* Groom & Britcher, NASA TP-3229 (1992): a permanent-magnet core levitated over a planar array
  of air-core electromagnets (:mod:`magsus.systems.planar_array`).
* Meeker, PhD dissertation, University of Virginia (1996): quadratic magnetic actuators, radial
  bearings and the Magnetic Stereotaxis System (:mod:`magsus.actuators`, :mod:`magsus.inverse`,
  :mod:`magsus.systems.radial_bearing`, :mod:`magsus.systems.stereotaxis`).
* Hebbale & Taylor: nonlinear dynamics of a conducting rotor on attractive magnetic bearings
  (:mod:`magsus.systems.rotor`).
"""

from importlib.metadata import PackageNotFoundError, version

from magsus.errors import ConfigError, InfeasibleError, MagsusError
from magsus.systems import KINDS, analyze, builtin_systems, load

try:
    __version__ = version("magsus")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.1.0"

_ENGINE = {
    "field_tensors": "magsus.fields",
    "field_map": "magsus.fields",
    "coil_coefficients": "magsus.fields",
    "Coil": "magsus.geometry",
    "CoilArray": "magsus.geometry",
    "planar_array": "magsus.geometry",
}
"""Engine names re-exported here, imported on first use (``import magsus`` stays light)."""


def __getattr__(name: str):
    import importlib

    if name in _ENGINE:
        return getattr(importlib.import_module(_ENGINE[name]), name)
    if name == "report":  # the report package, callable: magsus.report(systems, out=...)
        return importlib.import_module("magsus.report")
    raise AttributeError(f"module 'magsus' has no attribute {name!r}")


__all__ = [
    "__version__",
    "load",
    "analyze",
    "builtin_systems",
    "report",
    "KINDS",
    "MagsusError",
    "ConfigError",
    "InfeasibleError",
    *_ENGINE,
]
