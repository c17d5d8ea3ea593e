"""Inverse problems of quadratic actuators: currents for wanted forces (Meeker 1996, ch. 5-8).

* :mod:`.realizability` - Prop 5.3, Theorems 5.1, 5.2 and 6.1 as verdicts with reasons.
* :mod:`.bias` - generalized bias linearization W (numerical Newton) and the current law
  i = W [i_o; f/i_o]; :mod:`.bias_analytic` - the analytic W of Theorem 6.2.
"""

from magsus.inverse.bias import (
    BiasLinearization,
    CurrentLaw,
    M_hat,
    bias_residual,
    find_W,
    solve_newton,
)
from magsus.inverse.bias_analytic import analytic_W, opposed_pole_P
from magsus.inverse.realizability import (
    RealizabilityReport,
    Verdict,
    assess,
    bias_vector_test,
    diagonal_test,
    isotropic_dimension_test,
    pencil_test,
)

__all__ = [
    "BiasLinearization",
    "CurrentLaw",
    "M_hat",
    "RealizabilityReport",
    "Verdict",
    "analytic_W",
    "assess",
    "bias_residual",
    "bias_vector_test",
    "diagonal_test",
    "find_W",
    "isotropic_dimension_test",
    "opposed_pole_P",
    "pencil_test",
    "solve_newton",
]
