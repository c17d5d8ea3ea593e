"""Stator flux map of a radial magnetic bearing (Meeker 1996, section 8.4, eqs. 8.10-8.16).

Given the matrix V that maps coil currents to the gap (= pole leg) flux densities of an
n-pole radial bearing, :func:`stator_flux_map` builds

    V_s = [ I ; V_b^+ V_p ; V_j^+ V_p ] V                                   (eq. 8.16)

whose rows are the flux densities in every pole leg, every back-iron section and every
journal (rotor) section. The back-iron (and journal) densities follow from the n-1
independent flux-conservation conditions at the pole roots (eq. 8.11) closed by the
Moore-Penrose pseudo-inverse (eq. 8.14), which for sections of equal length is the same as
Ampere's loop law around the back iron (eq. 8.12); :func:`section_flux_matrix` offers both.

Section numbering: back-iron / journal section j (0-based) runs from pole j-1 to pole j, so
that eq. 8.11 reads a_b,j b_b,j - a_p,j b_p,j - a_b,j+1 b_b,j+1 = 0. Widths are relative to the
pole-leg width (the stack length is common, so relative width = relative area); Appendix A
uses one half for both back iron and journal.

Units: flux densities carry the unit of V times the unit of the current (T per A in SI,
non-dimensional b/b_sat per non-dimensional current for the Appendix A bearing).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from magsus.errors import ConfigError
from magsus.results import Serializable

__all__ = ["StatorFluxMap", "section_flux_matrix", "stator_flux_map"]


def _widths(value: float | Sequence[float], n: int, name: str) -> np.ndarray:
    w = (
        np.broadcast_to(np.asarray(value, dtype=float), (n,)).copy()
        if np.ndim(value) == 0
        else np.asarray(value, dtype=float)
    )
    if w.shape != (n,):
        raise ConfigError(f"{name} must be a number or {n} numbers; got shape {w.shape}")
    if not np.all(np.isfinite(w)) or np.any(w <= 0):
        raise ConfigError(f"{name} must be positive (relative to the pole-leg width); got {w}")
    return w


def section_flux_matrix(
    n: int,
    section_width: float | Sequence[float] = 0.5,
    pole_width: float | Sequence[float] = 1.0,
    *,
    method: str = "pinv",
    section_length: float | Sequence[float] = 1.0,
) -> np.ndarray:
    """Map from pole flux densities to ring-section flux densities, b_b = V_b^+ V_p b_p.

    Meeker (1996) eqs. 8.11-8.14. Rows are the n ring sections (back iron, or journal with
    the sign reversed), columns the n poles.

    Parameters
    ----------
    n : int
        Number of poles (>= 2).
    section_width : float or sequence of n floats
        Width of each back-iron (or journal) section relative to the pole-leg width.
    pole_width : float or sequence of n floats
        Pole-leg widths (relative; 1 for the reference leg).
    method : {"pinv", "ampere"}
        "pinv": minimum-norm solution of the n-1 conservation conditions (eq. 8.14);
        "ampere": close them with Ampere's law sum_j b_b,j l_j = 0 (eq. 8.12).
    section_length : float or sequence of n floats
        Section lengths l_j for ``method="ampere"`` (any unit, only ratios matter).

    Returns
    -------
    ndarray, shape (n, n)
        Non-dimensional transfer (flux density per pole flux density).
    """
    if int(n) != n or n < 2:
        raise ConfigError(f"a radial bearing needs at least 2 poles; got n = {n}")
    n = int(n)
    ab = _widths(section_width, n, "section_width")
    ap = _widths(pole_width, n, "pole_width")
    Vb = np.zeros((n - 1, n))
    Vp = np.zeros((n - 1, n))
    for j in range(n - 1):  # node at pole j: section j in, pole j down, j+1 out
        Vb[j, j] = ab[j]
        Vb[j, j + 1] = -ab[j + 1]
        Vp[j, j] = ap[j]
    if method == "pinv":
        return np.linalg.pinv(Vb) @ Vp  # eq. 8.14
    if method == "ampere":
        lengths = _widths(section_length, n, "section_length")
        A = np.vstack([Vb, lengths])  # eqs. 8.11 + 8.12
        rhs = np.vstack([Vp, np.zeros((1, n))])
        return np.linalg.solve(A, rhs)
    raise ConfigError(f"method must be 'pinv' or 'ampere'; got {method!r}")


@dataclass(frozen=True)
class StatorFluxMap(Serializable):
    """Flux densities in every pole leg, back-iron and journal section (eq. 8.16).

    Attributes
    ----------
    Vs : ndarray, shape (3 n_poles, n_currents)
        Rows: pole legs (eq. 8.10), back-iron sections, journal sections.
    labels : tuple of str
        "pole j", "back iron j", "journal j" (1-based j) for each row of ``Vs``.
    back_iron_width, journal_width : float
        Section widths relative to the leg width.
    """

    Vs: np.ndarray
    labels: tuple[str, ...]
    back_iron_width: float | tuple[float, ...]
    journal_width: float | tuple[float, ...]

    @property
    def n_sections(self) -> int:
        """Number of stator sections (rows of V_s)."""
        return int(self.Vs.shape[0])

    def flux(self, i: np.ndarray) -> np.ndarray:
        """Flux densities b_s = V_s i (eq. 8.15) for currents of shape (..., n_currents)."""
        i = np.asarray(i, dtype=float)
        if i.shape[-1:] != (self.Vs.shape[1],):
            raise ConfigError(
                f"current vectors must have last dimension {self.Vs.shape[1]}; got shape {i.shape}"
            )
        return np.einsum("sa,...a->...s", self.Vs, i)

    def peak(self, i: np.ndarray) -> np.ndarray:
        """Largest |b| over all stator sections (eq. 8.20) for currents (..., n_currents)."""
        return np.max(np.abs(self.flux(i)), axis=-1)

    def reduced(self, K: np.ndarray) -> StatorFluxMap:
        """The same map in reduced currents i = K iota (failed coils, eq. 3.18)."""
        K = np.asarray(K, dtype=float)
        return StatorFluxMap(self.Vs @ K, self.labels, self.back_iron_width, self.journal_width)

    def unique_rows(self, rtol: float = 1e-12) -> np.ndarray:
        """Rows of V_s with rows equal up to sign removed (journal = -back iron for equal
        widths); the peak |b| is unchanged."""
        scale = max(float(np.max(np.abs(self.Vs))), 1e-300)
        keep: list[np.ndarray] = []
        for r in self.Vs:
            if np.max(np.abs(r)) <= rtol * scale:
                continue
            if any(
                np.max(np.abs(r - k)) <= rtol * scale or np.max(np.abs(r + k)) <= rtol * scale
                for k in keep
            ):
                continue
            keep.append(r)
        return np.array(keep)


def stator_flux_map(
    V: np.ndarray,
    back_iron_width: float | Sequence[float] = 0.5,
    journal_width: float | Sequence[float] | None = 0.5,
    *,
    pole_width: float | Sequence[float] = 1.0,
    method: str = "pinv",
) -> StatorFluxMap:
    """Build V_s of eq. 8.16 from the gap-flux map V of a radial bearing.

    Meeker (1996) eqs. 8.10-8.16: pole flux = gap flux (equal areas, eq. 8.10), back iron
    b_b = V_b^+ V_p b_p (eq. 8.14), journal likewise with the flux entering the rotor.

    Parameters
    ----------
    V : array_like, shape (n_poles, n_currents)
        Gap flux density per unit current (T/A, or non-dimensional per eq. A.1-A.2).
    back_iron_width : float or sequence
        Back-iron section widths relative to the leg width (Appendix A: 0.5).
    journal_width : float or sequence or None
        Journal section widths relative to the leg width (Appendix A: 0.5); None omits
        the journal rows.
    pole_width : float or sequence
        Pole-leg widths relative to the reference leg (1).
    method : {"pinv", "ampere"}
        How the conservation conditions are closed (see :func:`section_flux_matrix`).
    """
    V = np.asarray(V, dtype=float)
    if V.ndim != 2 or V.shape[0] < 2 or not np.all(np.isfinite(V)):
        raise ConfigError(
            f"V must be a finite (n_poles >= 2, n_currents) matrix; got shape {V.shape}"
        )
    n = V.shape[0]
    blocks = [np.eye(n)]
    labels = [f"pole {j + 1}" for j in range(n)]
    blocks.append(section_flux_matrix(n, back_iron_width, pole_width, method=method))
    labels += [f"back iron {j + 1}" for j in range(n)]
    if journal_width is not None:
        # Flux leaves the stator into the rotor: the journal carries it the other way round.
        blocks.append(-section_flux_matrix(n, journal_width, pole_width, method=method))
        labels += [f"journal {j + 1}" for j in range(n)]
    Vs = np.vstack(blocks) @ V
    Vs.setflags(write=False)

    def _t(w):
        return float(w) if np.ndim(w) == 0 else tuple(float(x) for x in w)

    return StatorFluxMap(
        Vs, tuple(labels), _t(back_iron_width), None if journal_width is None else _t(journal_width)
    )
