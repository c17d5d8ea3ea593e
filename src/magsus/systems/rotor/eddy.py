"""Eddy-current lift and drag of one magnet over the spinning, conducting, permeable rotor
(Hebbale & Taylor, Appendix B).

Model
-----
The rotor surface is unwrapped into the plane: ``x`` runs along the circumference (period
``pi D``, origin on the magnet axis, positive in the direction of surface motion), ``y`` runs
from the pole faces (``y = 0``) across the air gap into the rotor (``y >= Delta``). The pole
field at ``y = 0`` is the two-pole square wave of eq B.1 (amplitude ``B0`` over the pole
faces ``a < |x| < b``, opposite signs under the two poles)::

    B(x) = sum_i B_i sin(k_i x),  k_i = 2 i / D,
    B_i  = 2 B0 / (pi i) [cos(2 a i / D) - cos(2 b i / D)]

(the printed B.1 has the bracket the other way round; the sign is immaterial for forces).

Travelling-wave solution (derivation of B.5, B.7, B.8, B.13, B.14)
-------------------------------------------------------------------
For a conductor moving at surface speed ``V`` in +x past a static field, eq B.3 reduces to
``laplacian(B) = mu sigma V dB/dx``. With ``B ~ e^{j k x}`` this gives
``d^2 B / dy^2 = q^2 B``, ``q = k sqrt(1 + j s)``, ``s = mu sigma V / k`` (eq B.9; eq B.5 as
printed divides by k^2, which is dimensionally wrong: ``mu sigma V`` is 1/m). In the gap
``B_y = B_i cosh(k y) + C sinh(k y)`` (``B_y(0) = B_i``), in the rotor
``B_y = C3 exp(-q (y - Delta))`` (no growth), and ``div B = 0`` gives ``B_x = (j/k) dB_y/dy``.
Continuity of ``B_y`` and of ``H_x`` at ``y = Delta`` yield, with
``r = mu0 q / (mu k)`` and ``gamma = cosh(k Delta) + r sinh(k Delta)`` (eq B.10)::

    B_y(Delta) =  B_i / gamma            (eq B.14 without the spurious q/k factor)
    B_x(Delta) = -j r B_i / gamma        (eq B.13; the j is the 90-degree shift sin -> cos)

Maxwell stress on the rotor (normal ``-e_y``, eq B.6) gives the tractions
``T_x = -B_x B_y / mu0`` and ``T_y = -(B_y^2 - B_x^2) / (2 mu0)``. Averaged over a period, a
single harmonic gives (``|gamma|^2 = n1^2 + n2^2``)::

    F_x = -(1/(4 mu0)) (mu0/mu) B_i^2/|gamma|^2 s / Re sqrt(1 + j s)            (eq B.7)
    F_y = -(1/(4 mu0)) B_i^2/|gamma|^2 [1 - (mu0/mu)^2 sqrt(1 + s^2)]            (eq B.8)

using ``Im sqrt(1+js) = s / (2 Re sqrt(1+js))`` and ``|sqrt(1+js)|^2 = sqrt(1+s^2)``.

Wrapping (eqs B.11-B.12)
------------------------
The tractions are wrapped back on the shaft: a surface point at arc length ``x`` sits at
angle ``phi = 2 x / D`` from the magnet axis. The force on the rotor per unit axial width
along the magnet axis (attraction, towards the magnet) and along the surface motion are::

    F_a = (1/mu0) int B_x B_y sin(phi) dx + (1/(2 mu0)) int (B_y^2 - B_x^2) cos(phi) dx
    F_p = -(1/mu0) int B_x B_y cos(phi) dx + (1/(2 mu0)) int (B_y^2 - B_x^2) sin(phi) dx

over one period (``F_a`` is minus the printed B.12, whose y points into the rotor; the sign of
the second term of the printed B.11 depends on the orientation of ``phi`` and is fixed here by
the geometry ``e_r = cos(phi) e_a + sin(phi) e_p``). Because ``cos(phi) = cos(k_1 x)`` only
neighbouring harmonics couple, and the integrals are evaluated in closed form
(:func:`weighted_products`), exactly for the truncated series.

``B0`` is the pole flux density of the magnetic circuit (eq A.3) at the magnet's gap; the
forces scale with ``B0^2``, so :func:`force_coefficients` returns forces per ``B0^2`` and
per unit width (N / (T^2 m)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from magsus.constants import MU0


def surface_speed(rpm, diameter: float):
    """Surface speed ``V = Omega D / 2`` (m/s) for a spin speed in rev/min."""
    return np.asarray(rpm, dtype=float) * (2 * np.pi / 60.0) * diameter / 2


def harmonic_amplitudes(
    n: int, diameter: float, a: float, b: float
) -> tuple[np.ndarray, np.ndarray]:
    """Wave numbers ``k_i = 2 i / D`` (1/m) and amplitudes ``B_i / B0`` of the two-pole field,
    i = 1..n (eq B.1)."""
    i = np.arange(1, n + 1, dtype=float)
    k = 2 * i / diameter
    bi = 2 / (np.pi * i) * (np.cos(2 * a * i / diameter) - np.cos(2 * b * i / diameter))
    return k, bi


def slip(k, speed, mu_r: float, sigma: float):
    """Non-dimensional velocity ``s = mu sigma V / k`` (eq B.9)."""
    return MU0 * mu_r * sigma * np.asarray(speed) / np.asarray(k)


def interface_fields(k, bi, gap, speed, mu_r: float, sigma: float):
    """Complex amplitudes of ``B_x`` and ``B_y`` at the rotor surface ``y = Delta`` per unit
    applied amplitude sum (eqs B.10, B.13, B.14 as derived in the module notes).

    Broadcasting: ``k`` and ``bi`` have the harmonic axis last; ``gap`` and ``speed`` are
    given with a trailing axis of length 1 (or broadcast to it).

    Returns
    -------
    bx, by : complex arrays
        ``B_x(Delta) = Im(sum bx_i e^{j k_i x})`` and likewise ``B_y``.
    """
    s = slip(k, speed, mu_r, sigma)
    r = np.sqrt(1 + 1j * s) / mu_r
    kd = np.clip(k * gap, -700.0, 700.0)  # beyond this the field at the rotor is ~0
    gamma = np.cosh(kd) + r * np.sinh(kd)
    by = bi / gamma
    return -1j * r * by, by


def weighted_products(u, v, period: float):
    """Closed-form ``int_0^P f g cos(k1 x) dx`` and ``int_0^P f g sin(k1 x) dx`` for
    ``f = Im sum u_i e^{j i k1 x}``, ``g = Im sum v_i e^{j i k1 x}`` (i = 1..n, harmonic axis
    last, ``P = 2 pi / k1``).

    Only neighbouring harmonics survive: ``I_c = P/4 sum_{|i-m|=1} Re(u_i conj(v_m))`` and
    ``I_s = P/4 [sum_i Im(u_i conj(v_{i+1})) - Im(u_{i+1} conj(v_i))]``.
    """
    a = u[..., :-1] * np.conj(v[..., 1:])
    b = u[..., 1:] * np.conj(v[..., :-1])
    ic = period / 4 * np.sum(a.real + b.real, axis=-1)
    is_ = period / 4 * np.sum(a.imag - b.imag, axis=-1)
    return ic, is_


@dataclass(frozen=True)
class EddyModel:
    """Appendix-B force model of one magnet over the rotor.

    Parameters
    ----------
    diameter : float
        D, m.
    pole_near, pole_far : float
        a, b, m (arc lengths of the pole corners from the magnet axis).
    width : float
        W, axial pole width, m.
    mu_r : float
        Relative permeability of the rotor, mu_r2.
    sigma : float
        Conductivity of the rotor, S/m.
    harmonics : int
        Number of Fourier terms (25 in the paper: "25 terms were used in all the
        calculations", App. B). The series is not converged there: at a 1 mm gap on the
        0.15 m rotor the lift at rest is 168.6 / 174.1 / 180.0 / 181.5 / 181.7 N/T^2 for
        10 / 25 / 50 / 100 / 200 terms, so 25 terms is 4.2 % low; convergence needs
        ``k Delta = 2 n Delta / D`` large, n >~ D / (2 Delta). The default stays the paper's
        25 so that its numbers are reproduced as computed (report table "App. B:
        convergence of the Fourier series").
    """

    diameter: float
    pole_near: float
    pole_far: float
    width: float
    mu_r: float
    sigma: float
    harmonics: int = 25

    def __post_init__(self):
        k, bi = harmonic_amplitudes(self.harmonics, self.diameter, self.pole_near, self.pole_far)
        object.__setattr__(self, "_k", k)
        object.__setattr__(self, "_bi", bi)

    @property
    def period(self) -> float:
        """Unwrapped period ``pi D``, m."""
        return np.pi * self.diameter

    def force_coefficients(self, gap, speed):
        """Forces on the rotor per ``B0^2`` (N/T^2): attraction along the magnet axis
        ``c_a`` and the component along the surface motion ``c_p`` (drag is negative), for
        gaps ``gap`` (m) and surface speeds ``speed`` (m/s), broadcast together
        (eqs B.11-B.14 times the width W).

        Implementation of :func:`weighted_products` specialised to ``B_x = -j r B_y``: with
        ``Y_i = B_y,i conj(B_y,i+1)`` the three products needed are ``Y``,
        ``r_i conj(r_i+1) Y`` and ``-j r_i Y``, ``-j r_i+1 conj(Y)`` (tested against the general
        form).
        """
        if self.harmonics == 1:
            raise ValueError("the wrapped force needs at least 2 harmonics")
        g = np.asarray(gap, dtype=float)[..., None]
        k, bi = self._k, self._bi
        r, r0, r1, rr = self._speed_terms(speed)
        e = np.exp(np.clip(k * g, -700.0, 700.0))
        ei = 1.0 / e
        by = bi / (0.5 * (e + ei) + r * (0.5 * (e - ei)))
        y = by[..., :-1] * np.conj(by[..., 1:])
        q = y * rr  # Pyy - Pxx
        a = -1j * r0 * y  # bx_i conj(by_i+1)
        b = -1j * r1 * np.conj(y)  # bx_i+1 conj(by_i)
        c = self.width * self.period / (4 * MU0)
        ca = c * np.sum(a.imag - b.imag + q.real, axis=-1)
        cp = c * np.sum(q.imag - a.real - b.real, axis=-1)
        return ca, cp

    def _speed_terms(self, speed):
        """``r = mu0 q/(mu k)`` per harmonic and its neighbour products; cached for the last
        scalar speed (a simulation at fixed speed evaluates the same speed repeatedly)."""
        scalar = np.ndim(speed) == 0
        if scalar:
            cache = self.__dict__.get("_cache")
            if cache is not None and cache[0] == float(speed):
                return cache[1]
        v = np.asarray(speed, dtype=float)[..., None]
        r = np.sqrt(1 + 1j * slip(self._k, v, self.mu_r, self.sigma)) / self.mu_r
        r0, r1 = r[..., :-1], r[..., 1:]
        terms = (r, r0, r1, 1 - r0 * np.conj(r1))
        if scalar:
            object.__setattr__(self, "_cache", (float(speed), terms))
        return terms

    def force_coefficients_reference(self, gap, speed):
        """Same as :meth:`force_coefficients` through the general :func:`interface_fields`
        and :func:`weighted_products` (kept as the readable reference)."""
        g = np.asarray(gap, dtype=float)[..., None]
        v = np.asarray(speed, dtype=float)[..., None]
        bx, by = interface_fields(self._k, self._bi, g, v, self.mu_r, self.sigma)
        p = self.period
        xy_c, xy_s = weighted_products(bx, by, p)
        yy_c, yy_s = weighted_products(by, by, p)
        xx_c, xx_s = weighted_products(bx, bx, p)
        ca = xy_s / MU0 + (yy_c - xx_c) / (2 * MU0)
        cp = -xy_c / MU0 + (yy_s - xx_s) / (2 * MU0)
        return self.width * ca, self.width * cp

    def forces(self, gap, b0, speed):
        """Attraction ``F_a`` and tangential force ``F_p`` (N) on the rotor for pole flux
        density ``b0`` (T) at gap ``gap`` (m) and surface speed ``speed`` (m/s)."""
        ca, cp = self.force_coefficients(gap, speed)
        b2 = np.asarray(b0, dtype=float) ** 2
        return ca * b2, cp * b2

    def flat_forces_per_area(self, gap, speed):
        """Period-averaged tractions of the unwrapped problem per ``B0^2`` (Pa/T^2), summed
        over harmonics: drag ``F_x`` (eq B.7) and normal ``F_y`` (eq B.8, negative =
        attraction). Returned for comparison with the wrapped model."""
        g = np.asarray(gap, dtype=float)[..., None]
        v = np.asarray(speed, dtype=float)[..., None]
        k, bi = self._k, self._bi
        s = slip(k, v, self.mu_r, self.sigma)
        sq = np.sqrt(1 + 1j * s)
        gamma = np.cosh(k * g) + sq / self.mu_r * np.sinh(k * g)
        g2 = np.abs(gamma) ** 2
        fx = -1 / (4 * MU0) / self.mu_r * np.sum(bi**2 / g2 * s / sq.real, axis=-1)
        fy = -1 / (4 * MU0) * np.sum(bi**2 / g2 * (1 - np.sqrt(1 + s**2) / self.mu_r**2), axis=-1)
        return fx, fy
