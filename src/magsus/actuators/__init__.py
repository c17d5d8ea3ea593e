"""Actuator models: current-to-force relations f_j = i' M_j i (Meeker 1996, ch. 3-4).

* :mod:`.quadratic` - :class:`QuadraticActuator` (forces, Jacobian, reductions by K, frames).
* :mod:`.circuit` - reluctance (Maxwell-force) actuators from magnetic circuits, radial
  bearings from TOML, position dependence of M_j.
* :mod:`.dipole` - Lorentz-force actuators: a point dipole in coil fields, M_j = sym(B'D_j).
"""

from magsus.actuators.circuit import (ReluctanceActuator, asymmetric_six_pole, load_actuator, radial_bearing,
                      symmetric_radial_bearing, three_dof_actuator)
from magsus.actuators.quadratic import (QuadraticActuator, failed_coil_matrix, gram_schmidt_rows,
                        series_matrix, symmetrize)

__all__ = ["QuadraticActuator", "ReluctanceActuator", "asymmetric_six_pole",
           "failed_coil_matrix", "gram_schmidt_rows", "load_actuator", "radial_bearing",
           "series_matrix", "symmetric_radial_bearing", "symmetrize", "three_dof_actuator"]
