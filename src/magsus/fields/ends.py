"""End-face (magnetic charge disc) series beside a coil's winding.

end-face series (``method="ends"``; beside the winding)
Outside the winding a coil's B equals ``-mu0 grad`` of the potential of magnetic
charges on its two end faces (each current sheet is an axially magnetized cylinder,
Jackson sec. 5.9, magnetic surface charge ``n . M``), with the face charge density
``J (ro - max(s, ri))``, plus a uniform
``mu0 J (ro - ri)`` in the bore. Each face's potential is an exterior zonal series about
the face centre with coefficients in closed form (:func:`_disc_coefficients`),
differentiated like the exterior series. Used where ``ro / |x - face centre|`` <= 2/3
for both faces: beside long coils, where the direct quadrature loses digits to the
cancellation of the near windings' contributions.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from magsus.constants import MU0
from magsus.fields.base import coil_frame
from magsus.fields.exterior import _choose_nmax, _harmonic_local
from magsus.geometry import Coil

ENDS_MAX_RATIO = 2.0 / 3.0
"""End-face series used where ``outer_radius / |x - f|`` is at most this for both end-face
centres ``f`` (the same ratio as the exterior series' 1/1.5)."""


@lru_cache(maxsize=256)
def _disc_coefficients(ri: float, ro: float, height: float, nmax: int) -> np.ndarray:
    """Coefficients ``beta_n`` (n = 0..nmax, T per ampere-turn) of one end face's exterior
    series, lengths scaled by ``ro``.

    A sheet of surface current K = J da at radius a is an axially magnetized cylinder
    (M = K), whose H field is that of the charges +-M on its end discs (Jackson sec. 5.9); so
    outside the winding the coil's B is ``-mu0 grad(Phi_top - Phi_bottom)`` (plus
    ``mu0 J (ro - ri)`` along the axis in the bore between the faces), Phi being the
    potential of an end-face charge density ``sigma(s) = J (ro - max(s, ri))``, s <= ro.
    Its exterior zonal series about the face centre, ``Phi = sum Q_n r^-(n+1) P_n``, has
    ``Q_n = P_n(0)/2 int sigma s^(n+1) ds = J P_n(0) (ro^(n+3) - ri^(n+3)) / (2 (n+2) (n+3))``
    (even n only), hence ``beta_n = mu0 Q_n / ro^(n+2)``.
    """
    j = 1.0 / ((ro - ri) * height)
    n = np.arange(nmax + 1)
    p0 = np.zeros(nmax + 1)
    p0[0] = 1.0
    for k in range(2, nmax + 1, 2):
        p0[k] = -(k - 1) / k * p0[k - 2]
    return MU0 * 0.5 * j * p0 * ro * (1.0 - (ri / ro) ** (n + 3)) / ((n + 2) * (n + 3))


def _ends_ratio(coil: Coil, ul: np.ndarray) -> np.ndarray:
    """``outer_radius / distance`` to the nearer end-face centre (coil-frame points ul)."""
    hh = 0.5 * coil.height
    rho2 = ul[:, 0] ** 2 + ul[:, 1] ** 2
    d = np.sqrt(rho2 + (np.abs(ul[:, 2]) - hh) ** 2)
    with np.errstate(divide="ignore"):
        return coil.outer_radius / d


def _ends_tensors(coil: Coil, ul: np.ndarray, order: int):
    """Field and analytic derivatives from the two end-face charge series.

    See :func:`_disc_coefficients`; the derivatives of each face's series come from
    :func:`_harmonic_local` (recurrence of the Taylor coefficients of 1/r). Valid where
    both face centres are farther than ``outer_radius`` (used up to
    :data:`ENDS_MAX_RATIO`). Arguments: coil-frame coordinates ``ul`` (m). Returns
    ``(B, G, H, gerr, herr)`` in the global frame.
    """
    R = coil_frame(coil)
    ri, ro, hh = coil.inner_radius, coil.outer_radius, 0.5 * coil.height
    m = ul.shape[0]
    shift = np.array([0.0, 0.0, hh])
    u = np.concatenate(((ul - shift) / ro, (ul + shift) / ro), axis=0)
    rmin = float(np.sqrt(np.min(np.einsum("ij,ij->i", u, u))))
    nmax = _choose_nmax(rmin) + 1
    beta = _disc_coefficients(ri, ro, coil.height, nmax)
    acc, err = _harmonic_local(beta, u, order, parity=0)
    d = {k: v[:m] - v[m:] for k, v in acc.items()}  # top minus bottom
    e = {k: v[:m] + v[m:] for k, v in err.items()}
    idx = np.eye(3, dtype=int)
    Bl = np.stack([-d[tuple(idx[i])] for i in range(3)], axis=1)
    rho = np.hypot(ul[:, 0], ul[:, 1])
    bore = (rho < ri) & (np.abs(ul[:, 2]) < hh)
    Bl[:, 2] += np.where(bore, MU0 * (ro - ri) / ((ro - ri) * coil.height), 0.0)
    B = Bl @ R.T
    G = H = gerr = herr = None
    if order >= 1:
        Gl = np.empty((m, 3, 3))
        for i in range(3):
            for k in range(3):
                Gl[:, i, k] = -d[tuple(idx[i] + idx[k])] / ro
        G = np.einsum("ia,pab,jb->pij", R, Gl, R)
        gerr = np.maximum(e[2] / ro, 1e-14 * np.max(np.abs(G), axis=(1, 2)))
    if order >= 2:
        Hl = np.empty((m, 3, 3, 3))
        for i in range(3):
            for k in range(3):
                for l_ in range(3):
                    Hl[:, i, k, l_] = -d[tuple(idx[i] + idx[k] + idx[l_])] / (ro * ro)
        H = np.einsum("ia,jb,kc,pabc->pijk", R, R, R, Hl)
        herr = np.maximum(e[3] / (ro * ro), 1e-14 * np.max(np.abs(H), axis=(1, 2, 3)))
    return B, G, H, gerr, herr
