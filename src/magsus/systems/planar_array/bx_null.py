"""The B_x-null problem of TP-3229 (eqs 61, 63, 65): currents that also null B_x at the core,
with the rank and conditioning of the printed system.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from magsus.dynamics.control import (
    numerical_rank,
)
from magsus.results import Result
from magsus.systems.planar_array.coefficients import CoilCoefficients
from magsus.systems.planar_array.core import BXZ_EQUILIBRIUM, _check_bxz
from magsus.systems.planar_array.equilibrium import (
    ILL_CONDITIONED,
    control_matrix,
    required_fields,
)


# --------------------------------------------------------------------------------------
# controllability, observability, B_x null
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class BxNull(Result):
    """Currents that would also null B_x (eqs 61, 63, 65) and whether that is possible.

    ``ok`` when B_x can be set independently of B_xz (``status``
    "independently-controllable"); for identical, equally spaced coils it cannot
    ("not-independently-controllable", the paper's finding).

    Attributes
    ----------
    rank : int
        Numerical rank of the extended matrix [K; K_x] (6 x N) at the data precision.
    rows : int
        6.
    condition_number : float
        sigma_max / sigma_min of [K; K_x].
    tolerance : float
        Absolute singular-value threshold used for ``rank``: the norm of the possible
        error of the coefficients (rounding of the printed tables, or the field engine's
        accuracy).
    exact_rank : int
        Rank at machine precision (what a solver sees).
    independently_controllable : bool
        ``rank == 6``: B_x can be set independently of B_xz.
    currents : ndarray or None
        The paper-style solution (direct / generalized inverse of the extended system)
        when it exists at machine precision, I/I_max.
    max_current : float or None
        Largest |I/I_max| of that solution: the factor by which it exceeds the coil limit.
    ill_conditioned : bool
        condition number > ILL_CONDITIONED or rank-deficient at the data precision.
    residual : float or None
        max |[K; K_x] I - [b; 0]|, T, T/m.
    singular_values : ndarray
    status : str
        One of ``STATUSES`` (from ``independently_controllable``).
    message : str
        The rank found and what it means, in one sentence.
    """

    STATUSES = {
        "independently-controllable": "[K; K_x] has full row rank at the data precision: "
        "B_x can be set independently of B_xz",
        "not-independently-controllable": "[K; K_x] is rank deficient at the data precision: "
        "B_x cannot be set independently of B_xz",
    }
    OK = frozenset({"independently-controllable"})

    rank: int
    rows: int
    condition_number: float
    tolerance: float
    exact_rank: int
    independently_controllable: bool
    currents: np.ndarray | None
    max_current: float | None
    ill_conditioned: bool
    residual: float | None
    singular_values: np.ndarray

    _json_extra = ("verdict", "exceeds_limit_by", "status", "message")

    @property
    def verdict(self) -> str:
        if self.independently_controllable:
            return "independently controllable"
        return "not independently controllable"

    @property
    def exceeds_limit_by(self) -> float | None:
        """Factor by which the paper-style solution exceeds the coil limit (``max_current``)."""
        return self.max_current

    @property
    def status(self) -> str:
        return (
            "independently-controllable"
            if self.independently_controllable
            else "not-independently-controllable"
        )

    @property
    def message(self) -> str:
        head = (
            f"[K; K_x] has rank {self.rank} of {self.rows} at the data precision "
            f"(singular values below {self.tolerance:.2e} count as zero)"
        )
        if self.independently_controllable:
            return (
                f"{head}: B_x can be set independently of B_xz (condition number "
                f"{self.condition_number:.4g})"
            )
        sol = (
            ""
            if self.currents is None
            else f"; the solution of the printed system (rank {self.exact_rank} at machine "
            f"precision) needs {self.max_current:.4g} I_max"
        )
        return f"{head}: B_x cannot be set independently of B_xz{sol}"


def bx_null(coeffs: CoilCoefficients, bxz: float = BXZ_EQUILIBRIUM) -> BxNull:
    """K_x and B_x = 0 added to eq 54 (TP-3229 pp. 12-13, eqs 61, 63, 65).

    For identical, equally spaced coils K_x and K_xz are both proportional to cos(phi_n),
    so [K; K_x] has rank 5: B_x cannot be set independently of B_xz. The rank is taken at
    the precision of the coefficients (singular values below the Frobenius norm of their
    possible error count as zero); the printed tables are full rank only at machine
    precision, which is where the paper's huge currents come from.
    """
    k = np.vstack([control_matrix(coeffs, 0.0), coeffs["Bx"][None, :]])
    b = np.append(required_fields(_check_bxz(bxz)), 0.0)
    s = np.linalg.svd(k, compute_uv=False)
    tol = float(coeffs.precision * math.sqrt(k.size))
    rows = k.shape[0]
    rank = int(np.sum(s > tol))
    exact = numerical_rank(k, rows)
    cond = float(s[0] / s[-1]) if s[-1] > 0 else math.inf
    currents = resid = maxc = None
    if exact.rank == rows:
        currents = np.linalg.solve(k, b) if k.shape[0] == k.shape[1] else np.linalg.pinv(k) @ b
        resid = float(np.max(np.abs(k @ currents - b)))
        maxc = float(np.max(np.abs(currents)))
    return BxNull(
        rank,
        rows,
        cond,
        tol,
        exact.rank,
        rank == rows,
        currents,
        maxc,
        bool(cond > ILL_CONDITIONED or rank < rows),
        resid,
        s,
    )
