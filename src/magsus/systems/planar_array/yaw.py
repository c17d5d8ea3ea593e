"""Equilibrium currents and eigenvalues versus yaw (TP-3229 eqs 55-58, Figures 3-6), and the
open-loop modes followed along the sweep by continuity.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from magsus.errors import ConfigError
from magsus.fields import FIELD_NAMES
from magsus.results import Serializable
from magsus.systems.planar_array.coefficients import CoilCoefficients, rotation_z
from magsus.systems.planar_array.core import CoreParameters, resolve_bxz
from magsus.systems.planar_array.equilibrium import (
    control_matrix,
    required_fields,
    solve_currents,
)
from magsus.systems.planar_array.linear import weighting_matrix
from magsus.systems.planar_array.modes import eigenmodes, plus_modes


# --------------------------------------------------------------------------------------
# yaw sweep (eqs 55-58, Figures 3-6)
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class YawSweep(Serializable):
    """Equilibrium currents (and optionally eigenvalues) versus yaw.

    JSON (``to_dict``): ``yaw_deg``, ``currents``, ``current_sum_max``,
    ``sinusoid_residual``, ``amplitude`` and ``eigenvalues`` (``{"real", "imag"}`` each).

    Attributes
    ----------
    yaw : ndarray (M,)
        theta_z, rad.
    currents : ndarray (M, N)
        I_o/I_max (eq 57 solved by direct / generalized inverse).
    eigenvalues : ndarray (M, 10) complex or None
        Eigenvalues of A at each yaw, sorted by descending |.|, rad/s.
    current_sum : ndarray (M,)
        sum_n I_n (zero, TP-3229 p. 11).
    sinusoid_residual : ndarray (N,)
        RMS of each coil's current minus its best fit ``a + b cos(theta_z) + c sin(theta_z)``.
    amplitude : ndarray (N,)
        sqrt(b^2 + c^2) of that fit.
    """

    yaw: np.ndarray
    currents: np.ndarray
    eigenvalues: np.ndarray | None
    current_sum: np.ndarray
    sinusoid_residual: np.ndarray
    amplitude: np.ndarray

    _json_exclude = ("yaw", "current_sum")
    _json_extra = ("yaw_deg", "current_sum_max")

    @property
    def yaw_deg(self) -> np.ndarray:
        """theta_z, degrees."""
        return np.degrees(self.yaw)

    @property
    def current_sum_max(self) -> float:
        """max |sum_n I_n| over the sweep (zero, TP-3229 p. 11)."""
        return float(np.max(np.abs(self.current_sum)))


def sinusoid_fit(yaw: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares fit ``a + b cos + c sin`` of each column of ``values`` over ``yaw``.

    Returns
    -------
    rms_residual (N,), amplitude (N,)
    """
    basis = np.stack([np.ones_like(yaw), np.cos(yaw), np.sin(yaw)], axis=1)
    coef, *_ = np.linalg.lstsq(basis, values, rcond=None)
    resid = values - basis @ coef
    return np.sqrt(np.mean(resid**2, axis=0)), np.hypot(coef[1], coef[2])


def batched_system_matrix(fields: dict[str, np.ndarray], core: CoreParameters) -> np.ndarray:
    """Eq 40 for arrays of field values (each entry shape (M,)), shape (M, 10, 10).

    Groom & Britcher (1992) eq 40, element (5, 3) by eq 53, exactly as
    :func:`system_matrix` (the same rows, W2 of :func:`weighting_matrix`, the kinematic
    rows of eqs 4 and 9) but vectorized over M equilibria (e.g. yaw angles, used by
    :func:`yaw_sweep`). Unlike :func:`system_matrix`, missing names are not taken as 0 and
    ``Bxxy``, ``Bxxz``, ``Bxzy`` do not fall back to their symmetric partners: every name
    below must be present (a missing one raises ``KeyError``).

    Parameters
    ----------
    fields : dict of str to array_like, each shape (M,)
        Field totals at the core's centre in suspended-element axes, name ``B`` + component
        + derivative directions: ``Bx`` (T); ``Bxx``, ``Bxy``, ``Bxz``, ``Byy``, ``Byz``,
        ``Bzz`` (T/m, ``Bij = dB_i/dx_j``); ``Bxxx``, ``Bxxy``, ``Bxxz``, ``Bxyx``, ``Bxyy``,
        ``Bxyz``, ``Bxzx``, ``Bxzy``, ``Bxzz`` (T/m^2, ``Bijk = d2B_x/dx_j dx_k``). Other
        keys (``By``, ``Bz``) are ignored: they do not enter A. ``M`` is read from ``Bx``.
    core : CoreParameters
        Core (Table A1): magnetic moment ``v M_x`` (A m^2), mass ``m_c`` (kg) and inertia
        ``I_c`` (kg m^2), for the weights W2.

    Returns
    -------
    numpy.ndarray, shape (M, 10, 10)
        A for the states of eq 30 (:data:`STATE_NAMES`); 1/s^2 on the acceleration rows
        (rad/s^2 per rad or per m; m/s^2 per rad or per m), 1 on the kinematic rows.
    """
    m = np.asarray(fields["Bx"]).shape[0]
    out = np.zeros((m, 10, 10))
    f = fields
    out[:, 0, 2] = -f["Bx"]
    out[:, 0, 7] = -f["Bxz"]
    out[:, 0, 8] = -f["Byz"]
    out[:, 0, 9] = -f["Bzz"]
    out[:, 1, 3] = -f["Bx"]
    out[:, 1, 7] = f["Bxy"]
    out[:, 1, 8] = f["Byy"]
    out[:, 1, 9] = f["Byz"]
    out[:, 4, 2] = -f["Bxz"]
    out[:, 4, 3] = 2 * f["Bxy"]
    out[:, 4, 7] = f["Bxxx"]
    out[:, 4, 8] = f["Bxxy"]
    out[:, 4, 9] = f["Bxxz"]
    out[:, 5, 2] = f["Byz"]
    out[:, 5, 3] = f["Byy"] - f["Bxx"]
    out[:, 5, 7] = f["Bxyx"]
    out[:, 5, 8] = f["Bxyy"]
    out[:, 5, 9] = f["Bxyz"]
    out[:, 6, 2] = f["Bxx"] - f["Bzz"]
    out[:, 6, 3] = f["Byz"]
    out[:, 6, 7] = f["Bxzx"]
    out[:, 6, 8] = f["Bxzy"]
    out[:, 6, 9] = f["Bxzz"]
    w = np.diag(weighting_matrix(core))
    out *= w[None, :, None]
    out[:, 2, 0] = out[:, 3, 1] = 1.0
    out[:, 7, 4] = out[:, 8, 5] = out[:, 9, 6] = 1.0
    return out


def yaw_sweep(
    coeffs: CoilCoefficients,
    core: CoreParameters,
    yaw,
    bxz: float | None = None,
    modes: bool = True,
) -> YawSweep:
    """Equilibrium currents versus yaw (eq 57 solved at every theta_z; Figures 3-6) and,
    if ``modes``, the eigenvalues of A (eq 40) at each yaw. Vectorized over ``yaw`` (rad).

    ``bxz`` (T/m) defaults to that of ``core`` (:func:`resolve_bxz`). Away from zero yaw
    the second-gradient components missing from the printed tables enter A; for published
    coefficients they come from :func:`complete_tensor`.

    Raises
    ------
    ConfigError
        If a yaw is not finite or ``bxz`` is not a positive finite number.
    """
    bxz = resolve_bxz(core, bxz).value
    try:
        psi = np.atleast_1d(np.asarray(yaw, dtype=float))
    except (TypeError, ValueError):
        raise ConfigError(f"yaw (theta_z) must be numbers, rad (got {yaw!r})") from None
    if psi.ndim != 1 or not np.all(np.isfinite(psi)):
        raise ConfigError(
            "yaw (theta_z) must be a finite number or 1-D array of finite numbers, rad"
        )
    k = control_matrix(coeffs, psi)
    cur = solve_currents(k, required_fields(bxz))
    eig = None
    if modes:
        r = rotation_z(psi)
        # totals in inertial axes, then one rotation to suspended-element axes per yaw
        b = np.einsum("ma,mai->mi", cur @ coeffs.B, r)
        g = np.einsum("mab,mai,mbj->mij", np.einsum("mn,nab->mab", cur, coeffs.G), r, r)
        t = np.einsum("mn,nabc->mabc", cur, coeffs.T)
        t = np.einsum("mabc,mai->mibc", t, r)
        t = np.einsum("mibc,mbj->mijc", t, r)
        t = np.einsum("mijc,mck->mijk", t, r)
        f = {}
        for name in FIELD_NAMES:
            idx = FIELD_NAMES[name]
            f[name] = (b, g, t)[len(idx) - 1][(slice(None),) + idx]
        f["Bxxy"] = t[:, 0, 0, 1]
        f["Bxxz"] = t[:, 0, 0, 2]
        f["Bxzy"] = t[:, 0, 2, 1]
        a = batched_system_matrix(f, core)
        lam = np.linalg.eigvals(a)
        order = np.argsort(-np.round(np.abs(lam), 9) - 1e-12 * lam.real, axis=1)
        eig = np.take_along_axis(lam, order, axis=1).astype(complex)
    resid, amp = sinusoid_fit(psi, cur)
    return YawSweep(psi, cur, eig, cur.sum(axis=1), resid, amp)


# --------------------------------------------------------------------------------------
# open-loop modes followed along the yaw sweep
# --------------------------------------------------------------------------------------
def yaw_system_matrices(
    coeffs: CoilCoefficients, core: CoreParameters, psi: np.ndarray, bxz: float | None = None
) -> np.ndarray:
    """A (eq 40) at each yaw theta_z (rad), shape (M, 10, 10), built as :func:`yaw_sweep`
    builds it (equilibrium currents of eq 57, field totals rotated to suspended-element
    axes); its eigenvalues are ``yaw_sweep``'s."""
    psi = np.atleast_1d(np.asarray(psi, dtype=float))
    bxz = resolve_bxz(core, bxz).value
    cur = solve_currents(control_matrix(coeffs, psi), required_fields(bxz))
    r = rotation_z(psi)
    b = np.einsum("ma,mai->mi", cur @ coeffs.B, r)
    g = np.einsum("mab,mai,mbj->mij", np.einsum("mn,nab->mab", cur, coeffs.G), r, r)
    t = np.einsum("mn,nabc->mabc", cur, coeffs.T)
    t = np.einsum("mabc,mai,mbj,mck->mijk", t, r, r, r)
    index = {
        "Bx": (0,),
        "By": (1,),
        "Bz": (2,),
        "Bxx": (0, 0),
        "Bxy": (0, 1),
        "Bxz": (0, 2),
        "Byy": (1, 1),
        "Byz": (1, 2),
        "Bzz": (2, 2),
        "Bxxx": (0, 0, 0),
        "Bxyx": (0, 1, 0),
        "Bxzx": (0, 2, 0),
        "Bxyy": (0, 1, 1),
        "Bxyz": (0, 1, 2),
        "Bxzz": (0, 2, 2),
        "Bxxy": (0, 0, 1),
        "Bxxz": (0, 0, 2),
        "Bxzy": (0, 2, 1),
    }
    f = {name: (b, g, t)[len(ix) - 1][(slice(None),) + ix] for name, ix in index.items()}
    return batched_system_matrix(f, core)


@dataclass(frozen=True)
class TrackedYawModes(Serializable):
    """The five '+' eigenvalues of A versus yaw, followed by continuity.

    Attributes
    ----------
    yaw : ndarray (M,)
        theta_z, rad.
    eigenvalues : ndarray (M, 5) complex
        rad/s; column j is one mode followed from yaw 0 (not a rank by magnitude).
    labels : tuple of str
        :func:`~magsus.systems.planar_array.modes.label_mode` name of each column at yaw 0.
    label_changes : tuple of int
        Number of yaw steps at which the column's own label differs from ``labels[j]``.
    """

    yaw: np.ndarray
    eigenvalues: np.ndarray
    labels: tuple[str, ...]
    label_changes: tuple[int, ...]

    _json_exclude = ("yaw", "eigenvalues")
    _json_extra = ("yaw_deg", "eigenvalue_real", "eigenvalue_imag")

    @property
    def yaw_deg(self) -> np.ndarray:
        """theta_z, degrees."""
        return np.degrees(self.yaw)

    @property
    def eigenvalue_real(self) -> np.ndarray:
        """Real parts of ``eigenvalues``, rad/s."""
        return self.eigenvalues.real

    @property
    def eigenvalue_imag(self) -> np.ndarray:
        """Imaginary parts of ``eigenvalues``, rad/s."""
        return self.eigenvalues.imag

    def spread(self) -> np.ndarray:
        """(max - min) / mean of |eigenvalue| along each tracked mode."""
        mag = np.abs(self.eigenvalues)
        return (mag.max(0) - mag.min(0)) / mag.mean(0)

    def to_dict(self) -> dict:
        # spread is a method (tm.spread()), not an attribute: add its value by hand
        out = super().to_dict()
        out["spread"] = self.spread().tolist()
        return out


def track_yaw_modes(
    coeffs: CoilCoefficients, core: CoreParameters, psi: np.ndarray
) -> TrackedYawModes:
    """Follow the open-loop modes along the yaw sweep by continuity (eqs 40, 55-58).

    At each yaw the '+' member of every eigenvalue pair of A is matched to the previous
    yaw's modes by an assignment (Hungarian) minimizing ``|d lambda| / |lambda| + 1 -
    |<v_prev, v>|`` (unit eigenvectors), so nearly equal magnitudes (7 coils: rocking
    2.139i and translational divergence 2.116) cannot swap as a sort by |lambda| can.
    Each mode is named at yaw 0 by :func:`~magsus.systems.planar_array.modes.label_mode`.
    """
    from scipy.optimize import linear_sum_assignment

    psi = np.atleast_1d(np.asarray(psi, dtype=float))
    A = yaw_system_matrices(coeffs, core, psi)
    lam_all, vec_all, lab_all = [], [], []
    for a in A:
        plus = plus_modes(eigenmodes(a, core))
        lam_all.append(np.array([m.eigenvalue for m in plus]))
        v = np.array([m.vector / np.linalg.norm(m.vector) for m in plus])
        vec_all.append(v)
        lab_all.append([m.label for m in plus])
    n = lam_all[0].size
    if any(x.size != n for x in lam_all):
        raise ValueError("the number of eigenvalue pairs changes along the yaw sweep")
    order = [np.arange(n)]
    for m in range(1, psi.size):
        prev = order[-1]
        lp, vp = lam_all[m - 1][prev], vec_all[m - 1][prev]
        cost = (
            np.abs(lp[:, None] - lam_all[m][None, :]) / np.abs(lp)[:, None]
            + 1.0
            - np.abs(np.conj(vp) @ vec_all[m].T)
        )
        rows, cols = linear_sum_assignment(cost)
        order.append(cols[np.argsort(rows)])
    lam = np.array([lam_all[m][o] for m, o in enumerate(order)])
    labels = tuple(lab_all[0])
    changes = tuple(
        int(sum(lab_all[m][order[m][j]] != labels[j] for m in range(psi.size))) for j in range(n)
    )
    return TrackedYawModes(psi, lam, labels, changes)
