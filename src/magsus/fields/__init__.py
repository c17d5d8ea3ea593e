"""Coil field engine: B, its gradient and its second gradient per ampere-turn (SI units).

For every coil of an array and every point this module returns

* ``B[c, p, i]``            field, T per ampere-turn (T/A),
* ``grad[c, p, i, j]``      ``dB_i/dx_j``, T/m per ampere-turn,
* ``hess[c, p, i, j, k]``   ``d2B_i/dx_j dx_k``, T/m^2 per ampere-turn.

``field_tensors(..., order=0|1|2)`` computes only up to the requested derivative (the
others are None). Four evaluation methods are combined automatically (``method="auto"``), per
coil and point, in this order of preference:

=========  ==========================================  ==============================
method     where ``method="auto"`` uses it                module
=========  ==========================================  ==============================
exterior   ``|x - centre| >= 1.5 L`` (outside the coil)   :mod:`magsus.fields.exterior`
axial      near the axis: bore, above and below           :mod:`magsus.fields.axial`
ends       beside long coils                              :mod:`magsus.fields.ends`
quadrature close to the winding (``"quadrature"``)      :mod:`magsus.fields.quadrature`
=========  ==========================================  ==============================

Each module's docstring states its series or rule, its range and its error estimate;
:mod:`magsus.fields.dispatch` chooses the method per coil and point. ``method="harmonic"``
is accepted as the former name of ``"exterior"``.

Accuracy (tested in ``tests/fields/test_engine.py``): the methods agree to 1e-12 (B) and 1e-9
(gradient, second gradient) relative where they overlap; two axial expansions about
different centres agree to 2e-12 (B, gradient) and 2e-11 (second gradient); on the axis B
matches the closed form of a thick solenoid to 1e-11; gradients and second gradients are
symmetric and traceless to 1e-9 (series: ~1e-15) outside the windings.

MU0 is the seeds' classical ``4 pi 1e-7`` H/m (magpylib's own ``mu_0`` is the CODATA value,
1.3e-10 lower; the magpylib kernels used here, an H-field and a unit-polarization B-field,
do not depend on it).

Reference: Groom & Britcher (1992), NASA TP-3229, appendix Tables A2-A5 (per-coil fields,
gradients and second gradients at the core, computed there with OPERA).
"""

from magsus.fields.base import FIELD_NAMES, FieldMap, FieldTensors, on_axis_field
from magsus.fields.dispatch import METHODS, coil_coefficients, field_map, field_tensors

__all__ = [
    "FieldTensors",
    "FieldMap",
    "field_tensors",
    "field_map",
    "coil_coefficients",
    "FIELD_NAMES",
    "METHODS",
    "on_axis_field",
]
