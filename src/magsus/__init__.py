"""magsus: analysis and design of magnetic suspension systems and active magnetic bearings.

The package turns three classic documents into tested software:

* Groom & Britcher, NASA TP-3229 (1992): a permanent-magnet core levitated over a planar
  array of air-core electromagnets (:mod:`magsus.systems.planar_array`, :mod:`magsus.studies.lgmss`).
* Meeker, PhD dissertation, University of Virginia (1996): quadratic magnetic actuators
  (:mod:`magsus.actuators`, :mod:`magsus.inverse`).
* Hebbale & Taylor: nonlinear dynamics of a conducting rotor on attractive magnetic
  bearings (:mod:`magsus.systems.rotor`).

All quantities are SI unless a function says otherwise.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("magsus")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.1.0"

__all__ = ["__version__"]
