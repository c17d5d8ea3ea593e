"""Actuator models: current-to-force relations f_j = i' M_j i (Meeker 1996, ch. 3-4).

* :mod:`.quadratic` - :class:`QuadraticActuator` (forces, Jacobian, reductions by K, frames).
* :mod:`.circuit` - reluctance (Maxwell-force) actuators from magnetic circuits, radial
  bearings, position dependence of M_j.
* :mod:`.dipole` - Lorentz-force actuators: a point dipole in coil fields, M_j = sym(B'D_j).
* :mod:`.stator` - the stator flux map V_s (poles, back iron, journal), Meeker eqs 8.10-8.16.
* :mod:`.electrical` - inductance, slew-rate bound (App. B.1), minimum bias (eq. 9.11).
"""

from magsus.actuators.circuit import (
    ReluctanceActuator,
    asymmetric_six_pole,
    radial_bearing,
    symmetric_radial_bearing,
    three_dof_actuator,
)
from magsus.actuators.quadratic import (
    QuadraticActuator,
    failed_coil_matrix,
    gram_schmidt_rows,
    series_matrix,
    symmetrize,
)

__all__ = [
    "QuadraticActuator",
    "ReluctanceActuator",
    "asymmetric_six_pole",
    "failed_coil_matrix",
    "gram_schmidt_rows",
    "radial_bearing",
    "series_matrix",
    "symmetric_radial_bearing",
    "symmetrize",
    "three_dof_actuator",
]
