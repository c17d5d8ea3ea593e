"""Stability verdicts with a margin: stable, unstable or marginal from eigenvalues.

An eigenvalue ``lambda`` computed in floating point carries an error of order
``eps ||A||``, and one found at a located bifurcation (a Hopf speed, a fold) sits on the
imaginary axis up to the location tolerance. Its real part alone cannot decide; the verdict
here asks for a margin relative to the eigenvalue's own magnitude::

    lambda is on the axis (marginal)  when  |Re lambda| <= rtol |lambda| + atol
    atol = 1000 eps max_j |lambda_j|   (the round-off floor, for eigenvalues near zero)

with ``rtol = MARGINAL_RTOL = 1e-6`` by default: an oscillation whose amplitude changes by
a factor e in no fewer than 1e6 / (2 pi) ~ 160,000 cycles is reported as marginal, not as
stable or unstable. The system is

* ``"unstable"`` when some eigenvalue has ``Re lambda`` above its margin,
* ``"marginal"`` when none does but some lies within it (the linearisation does not decide:
  the nonlinear terms do, e.g. the first Lyapunov coefficient at a Hopf point),
* ``"stable"`` when every eigenvalue has ``Re lambda`` below minus its margin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from magsus.validate import positive, real_array

MARGINAL_RTOL = 1e-6
"""Default relative margin ``|Re lambda| / |lambda|`` of a marginal eigenvalue."""

STATUSES = {
    "stable": "every eigenvalue has a negative real part beyond the margin: asymptotically stable",
    "unstable": "at least one eigenvalue has a positive real part beyond the margin",
    "marginal": "no eigenvalue has a positive real part beyond the margin, but at least one "
    "lies on the imaginary axis within it: the linearisation does not decide",
}


@dataclass(frozen=True)
class Verdict:
    """The outcome of :func:`classify`.

    Attributes
    ----------
    status : str
        ``"stable"``, ``"unstable"`` or ``"marginal"`` (:data:`STATUSES`).
    n_unstable : int
        Eigenvalues with ``Re lambda`` above their margin.
    n_marginal : int
        Eigenvalues within their margin of the imaginary axis.
    largest_real : float
        ``max Re lambda``, 1/s (NaN for no eigenvalues).
    rtol : float
        The relative margin used.
    """

    status: str
    n_unstable: int
    n_marginal: int
    largest_real: float
    rtol: float


def margins(eigenvalues, rtol: float = MARGINAL_RTOL) -> np.ndarray:
    """``rtol |lambda| + 1000 eps max_j |lambda_j|`` per eigenvalue (module docstring), 1/s."""
    lam = np.asarray(eigenvalues, dtype=complex)
    size = np.abs(lam)
    floor = 1e3 * np.finfo(float).eps * (float(np.max(size)) if lam.size else 0.0)
    return rtol * size + floor


def classify(eigenvalues, rtol: float = MARGINAL_RTOL) -> Verdict:
    """Stable, unstable or marginal, with a margin relative to each eigenvalue's magnitude.

    Parameters
    ----------
    eigenvalues : array_like of complex
        Eigenvalues of the linearisation, 1/s (any shape; flattened). None at all (a system
        without states) is stable.
    rtol : float
        Relative margin (default :data:`MARGINAL_RTOL`); 0 keeps only the round-off floor.

    Returns
    -------
    Verdict
    """
    rtol = positive(rtol, "rtol", allow_zero=True)
    lam = np.ravel(np.asarray(eigenvalues, dtype=complex))
    real_array(np.concatenate([lam.real, lam.imag]), "eigenvalues", nonempty=False)
    if lam.size == 0:
        return Verdict("stable", 0, 0, float("nan"), rtol)
    tol = margins(lam, rtol)
    n_unstable = int(np.sum(lam.real > tol))
    n_marginal = int(np.sum(np.abs(lam.real) <= tol))
    if n_unstable:
        status = "unstable"
    elif n_marginal:
        status = "marginal"
    else:
        status = "stable"
    return Verdict(status, n_unstable, n_marginal, float(np.max(lam.real)), rtol)


def describe(v: Verdict) -> str:
    """One sentence for a :class:`Verdict` (the ``message`` of a result)."""
    top = f"largest real part {v.largest_real:.4g} 1/s"
    if v.status == "stable":
        return f"stable: every eigenvalue has a negative real part ({top})"
    if v.status == "unstable":
        return f"unstable: {v.n_unstable} eigenvalue(s) with positive real part ({top})"
    return (
        f"marginal: {v.n_marginal} eigenvalue(s) on the imaginary axis within "
        f"|Re| <= {v.rtol:g} |lambda| ({top}); the linearisation does not decide"
    )
