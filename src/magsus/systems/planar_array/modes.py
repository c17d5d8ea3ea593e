"""Open-loop modes of the suspended core (TP-3229 Tables 1, 3, 4, 6, 8, 10): eigenvalues,
normalized eigenvectors and their physical labels.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from magsus.results import Serializable
from magsus.systems.planar_array.core import CoreParameters
from magsus.systems.planar_array.linear import STATE_NAMES


# --------------------------------------------------------------------------------------
# modes
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Mode(Serializable):
    """One eigenvalue of A and its eigenvector (Tables 1, 3, 4, 6, 8, 10).

    JSON (``to_dict``): ``eigenvalue_real``, ``eigenvalue_imag``, ``label``, ``group`` and
    the eigenvector by state name (:attr:`eigenvector`, :attr:`eigenvector_real`,
    :attr:`eigenvector_imag`).

    Attributes
    ----------
    eigenvalue : complex
        rad/s.
    vector : ndarray (10,) complex
        Eigenvector scaled so that its largest component is exactly 1 (the paper's
        normalization).
    label : str
        Physical name from the eigenvector (see :func:`label_mode`).
    group : str
        "pitch-x", "yaw-y", "z" or "none": the coupled degrees of freedom that carry
        most of the mode's kinetic energy.
    """

    eigenvalue: complex
    vector: np.ndarray
    label: str
    group: str

    @property
    def is_real(self) -> bool:
        return bool(np.allclose(self.vector.imag, 0.0, atol=1e-12))

    _json_exclude = ("eigenvalue", "vector")
    _json_extra = (
        "eigenvalue_real",
        "eigenvalue_imag",
        "eigenvector",
        "eigenvector_real",
        "eigenvector_imag",
    )

    @property
    def eigenvalue_real(self) -> float:
        """Real part of the eigenvalue, rad/s."""
        return float(self.eigenvalue.real)

    @property
    def eigenvalue_imag(self) -> float:
        """Imaginary part of the eigenvalue, rad/s."""
        return float(self.eigenvalue.imag)

    @property
    def eigenvector(self) -> dict[str, float | dict[str, float]]:
        """State name -> component: a float when real (|imag| < 1e-12), else
        ``{"real", "imag"}``."""
        return {
            s: float(v.real)
            if abs(v.imag) < 1e-12
            else {"real": float(v.real), "imag": float(v.imag)}
            for s, v in zip(STATE_NAMES, self.vector)
        }

    @property
    def eigenvector_real(self) -> dict[str, float]:
        """State name -> real part of the component."""
        return {s: float(v.real) for s, v in zip(STATE_NAMES, self.vector)}

    @property
    def eigenvector_imag(self) -> dict[str, float]:
        """State name -> imaginary part of the component."""
        return {s: float(v.imag) for s, v in zip(STATE_NAMES, self.vector)}


def normalize_vector(v: np.ndarray) -> np.ndarray:
    """Scale an eigenvector so that its largest-magnitude component is exactly 1, and
    clean rounding noise below 1e-13 (the normalization of Tables 1-10)."""
    v = np.asarray(v, dtype=complex)
    k = int(np.argmax(np.abs(v)))
    w = v / v[k]
    w.real[np.abs(w.real) < 1e-13] = 0.0
    w.imag[np.abs(w.imag) < 1e-13] = 0.0
    w[k] = 1.0
    return w


def label_mode(
    eigenvalue: complex,
    vector: np.ndarray,
    a: np.ndarray,
    core: CoreParameters,
    zero_tol: float | None = None,
) -> tuple[str, str]:
    """Name a mode from its eigenvector, as TP-3229 does (pp. 10-11).

    The kinetic energies ``I_c |Omega|^2`` and ``m_c |V|^2`` of the eigenvector decide
    which coupled degrees of freedom move: pitch with x, yaw with y, or z. Then

    * pitch-x, real: *compass-needle (pitch)* if the B_x term (-B_x theta_y) dominates
      the pitch torque, else *tumbling* (the -B_xz x term, Table 1);
    * pitch-x, imaginary: *rocking*;
    * yaw-y, real: *compass-needle (yaw)* if yaw carries more energy, else
      *translational divergence (y)*; imaginary: yaw / lateral oscillation;
    * z: *vertical oscillation* (imaginary) or *vertical divergence* (real).

    Returns
    -------
    (label, group)
    """
    lam = complex(eigenvalue)
    v = np.asarray(vector, dtype=complex)
    if zero_tol is None:
        zero_tol = 1e-7 * max(1.0, float(np.linalg.norm(a)))
    if abs(lam) < zero_tol:
        return "neutral (zero eigenvalue)", "none"
    e = {
        "pitch": core.inertia * abs(v[0]) ** 2,
        "yaw": core.inertia * abs(v[1]) ** 2,
        "x": core.mass * abs(v[4]) ** 2,
        "y": core.mass * abs(v[5]) ** 2,
        "z": core.mass * abs(v[6]) ** 2,
    }
    groups = {"pitch-x": e["pitch"] + e["x"], "yaw-y": e["yaw"] + e["y"], "z": e["z"]}
    group = max(groups, key=groups.get)
    oscill = abs(lam.imag) > 1e3 * abs(lam.real)
    real = abs(lam.real) > 1e3 * abs(lam.imag)
    kind = (
        ""
        if (oscill or real)
        else (" (growing oscillation)" if lam.real > 0 else " (damped oscillation)")
    )
    if group == "pitch-x":
        if oscill:
            return "rocking" + kind, group
        terms = np.abs(a[0] * v)  # pitch-torque terms; column 2 is -B_x theta_y
        name = "compass-needle (pitch)" if int(np.argmax(terms)) == 2 else "tumbling"
    elif group == "yaw-y":
        if e["yaw"] >= e["y"]:
            name = "yaw oscillation" if oscill else "compass-needle (yaw)"
        else:
            name = "lateral oscillation (y)" if oscill else "translational divergence (y)"
    else:
        name = "vertical oscillation (z)" if oscill else "vertical divergence (z)"
    return name + kind, group


def eigenmodes(a: np.ndarray, core: CoreParameters) -> tuple[Mode, ...]:
    """Eigenvalues and eigenvectors of A (eq 34), labelled; sorted by descending
    |eigenvalue|, then by real part (the +root before the -root of each pair)."""
    lam, vec = np.linalg.eig(a)
    lam = np.where(np.abs(lam.imag) < 1e-9 * np.maximum(1.0, np.abs(lam)), lam.real + 0j, lam)
    lam = np.where(np.abs(lam.real) < 1e-9 * np.maximum(1.0, np.abs(lam)), 1j * lam.imag, lam)
    order = sorted(
        range(len(lam)), key=lambda k: (-round(abs(lam[k]), 9), -lam[k].real, -lam[k].imag)
    )
    modes = []
    for k in order:
        w = normalize_vector(vec[:, k])
        label, group = label_mode(lam[k], w, a, core)
        modes.append(Mode(complex(lam[k]), w, label, group))
    return tuple(modes)


def plus_modes(modes) -> list[Mode]:
    """The '+' member of each eigenvalue pair +-lambda of ``modes`` (A of eq 40 has its
    eigenvalues in pairs): the one with positive real part, or, for a purely imaginary
    pair, positive imaginary part (|.| <= 1e-12 rad/s counts as zero)."""
    return [
        m
        for m in modes
        if m.eigenvalue.real > 1e-12
        or (abs(m.eigenvalue.real) <= 1e-12 and m.eigenvalue.imag > 1e-12)
    ]
