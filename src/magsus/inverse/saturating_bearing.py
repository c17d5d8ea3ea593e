"""A radial bearing whose every stator section saturates smoothly (Meeker 1996 section 9.3,
the extended formulation of eq 9.14): poles, back iron and journal with a B-H curve, the
currents and flux densities solved together for a wanted force.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.smooth_saturation import bh_silicon_iron


@dataclass(frozen=True)
class SaturatingBearing:
    """Radial bearing with a nonlinear B-H curve in every stator and rotor section (sec 9.3).

    The extended formulation of eq. 9.12 for an n-pole bearing in the non-dimensional form of
    App A (b in b_sat, currents in g_o b_sat/(mu0 N), forces in a b_sat^2/mu0).  Unknowns
    ``y = (i, b_p, b_b, b_r, m_p, m_b, m_r)``: currents, flux densities of the pole legs, back
    iron and journal (rotor) sections, and their magnetic potential drops ``m = mu0 h l /
    (g_o b_sat)``.  Section numbering and signs follow :mod:`magsus.actuators.stator`
    (back-iron section j runs from pole j-1 to pole j).  Constraints:

    * flux conservation at the n stator nodes (eq. 8.11) and n-1 rotor nodes;
    * Ampere's law around the n-1 independent pole-pair loops
      ``b_p,j + m_p,j + m_r,j+1 - b_p,j+1 - m_p,j+1 - m_b,j+1 = i_j - i_j+1``
      and around the back-iron and journal rings ``sum m_b = 0``, ``sum m_r = 0`` (eq. 8.12);
    * ``b = BH[h] / b_sat`` in every section (eqs. 9.17-9.18), h from m and the section length;
    * forces ``f_x = sum cos(theta_j) b_p,j^2 / 2``, ``f_y`` likewise (eq. 3.14 per pole).

    For an n = 8 bearing this is 56 unknowns and 50 constraints: the 106-variable KKT system
    mentioned in section 9.3.  With a very permeable linear iron it reduces to the linear model
    (V of eq. 3.9 and V_s of eq. 8.16).

    Parameters
    ----------
    angles : (n,) array_like
        Pole angles, rad.
    bias : (n,) array_like
        Bias currents i_o (non-dimensional).
    back_iron, journal : float
        Section widths relative to the pole leg (1 = full).
    lengths : (3,) floats
        Iron path lengths of a pole leg, a back-iron section and a journal section in units of
        the nominal gap g_o.  Default (75, 60, 40): 250 g_o per pole-pair loop, the iron length
        per gap pair of the 2-horseshoe example (l = 10 cm, g_o = 0.4 mm); illustrative.
    b_sat : float
        Flux density used for the non-dimensionalization, T (1.65 as in section 9.3.1).
    bh : callable
        SI virgin curve h [A/m] -> (b, db/dh, d2b/dh2) (default eq. 9.14).
    """

    angles: np.ndarray
    bias: np.ndarray
    back_iron: float = 1.0
    journal: float = 1.0
    lengths: tuple[float, float, float] = (75.0, 60.0, 40.0)
    b_sat: float = 1.65
    bh: Any = bh_silicon_iron
    k = 2

    def __post_init__(self):
        th = np.asarray(self.angles, float).reshape(-1)
        io = np.asarray(self.bias, float).reshape(-1)
        if th.size != io.size or th.size < 3:
            raise ConfigError("angles and bias must have one entry per pole (n >= 3)")
        if not (
            self.back_iron > 0
            and self.journal > 0
            and self.b_sat > 0
            and all(v > 0 for v in self.lengths)
        ):
            raise ConfigError("widths, lengths and b_sat must be positive")
        object.__setattr__(self, "angles", th)
        object.__setattr__(self, "bias", io)

    @property
    def n(self) -> int:
        return int(self.angles.size)

    @property
    def n_currents(self) -> int:
        return self.n

    @property
    def cost_weight(self) -> np.ndarray:
        """Q = I on the currents, 0 on the circuit state (eq. 9.12)."""
        w = np.zeros(7 * self.n)
        w[: self.n] = 1.0
        return w

    @property
    def y_target(self) -> np.ndarray:
        t = np.zeros(7 * self.n)
        t[: self.n] = self.bias
        return t

    @property
    def scales(self) -> np.ndarray:
        n = self.n
        return np.concatenate([np.ones(4 * n), np.full(3 * n, 0.01)])

    def _L(self):
        n = self.n
        return np.repeat(np.asarray(self.lengths, float), n)

    def _bh(self, m):
        """Non-dimensional b(m) with derivatives for the 3n sections."""
        from magsus.constants import MU0

        L = self._L()
        hs = self.b_sat / (MU0 * L)  # A/m per unit m
        b, db, d2b = self.bh(m * hs)
        return b / self.b_sat, db * hs / self.b_sat, d2b * hs**2 / self.b_sat

    def _split(self, y):
        n = self.n
        return (
            y[:n],
            y[n : 2 * n],
            y[2 * n : 3 * n],
            y[3 * n : 4 * n],
            y[4 * n : 5 * n],
            y[5 * n : 6 * n],
            y[6 * n : 7 * n],
        )

    def _linear_rows(self):
        """Constant matrix of the node, loop and ring equations acting on y (3n x 7n)."""
        n = self.n
        wb, wr = self.back_iron, self.journal
        A = np.zeros((3 * n, 7 * n))
        I_, BP, BB, BR, MP, MB, MR = (slice(q * n, (q + 1) * n) for q in range(7))
        r = 0
        for j in range(n):  # stator nodes (eq. 8.11)
            jn = (j + 1) % n
            A[r, BB.start + j] += wb
            A[r, BB.start + jn] -= wb
            A[r, BP.start + j] -= 1.0
            r += 1
        for j in range(n - 1):  # rotor nodes
            A[r, BR.start + j] += wr
            A[r, BR.start + j + 1] -= wr
            A[r, BP.start + j] += 1.0
            r += 1
        for j in range(n - 1):  # pole-pair loops (Ampere)
            A[r, BP.start + j] += 1.0
            A[r, MP.start + j] += 1.0
            A[r, MR.start + j + 1] += 1.0
            A[r, BP.start + j + 1] -= 1.0
            A[r, MP.start + j + 1] -= 1.0
            A[r, MB.start + j + 1] -= 1.0
            A[r, I_.start + j] -= 1.0
            A[r, I_.start + j + 1] += 1.0
            r += 1
        A[r, MB] = 1.0  # back-iron ring (eq. 8.12)
        A[r + 1, MR] = 1.0  # journal ring
        return A

    def constraints(self, y, f):
        """Scaled constraint values: 3n circuit rows, 3n B-H rows, k force rows."""
        n = self.n
        f = np.asarray(f, float).reshape(-1)
        A = self.__dict__.get("_A")
        if A is None:
            A = self._linear_rows()
            object.__setattr__(self, "_A", A)
        i, bp, bb, br, mp, mb, mr = self._split(y)
        b = y[n : 4 * n]
        m = y[4 * n :]
        bhv = self._bh(m)[0]
        fx = 0.5 * np.sum(np.cos(self.angles) * bp**2) - f[0]
        fy = 0.5 * np.sum(np.sin(self.angles) * bp**2) - f[1]
        return np.concatenate([A @ y, b - bhv, [fx, fy]])

    def jacobian(self, y):
        n = self.n
        A = self.__dict__.get("_A")
        if A is None:
            A = self._linear_rows()
            object.__setattr__(self, "_A", A)
        J = np.zeros((6 * n + 2, 7 * n))
        J[: 3 * n] = A
        db = self._bh(y[4 * n :])[1]
        J[3 * n : 6 * n, n : 4 * n] = np.eye(3 * n)
        J[3 * n : 6 * n, 4 * n :] = -np.diag(db)
        bp = y[n : 2 * n]
        J[6 * n, n : 2 * n] = np.cos(self.angles) * bp
        J[6 * n + 1, n : 2 * n] = np.sin(self.angles) * bp
        return J

    def hessian_sum(self, y, nu):
        n = self.n
        Hs = np.zeros((7 * n, 7 * n))
        d2 = self._bh(y[4 * n :])[2]
        idx = np.arange(4 * n, 7 * n)
        Hs[idx, idx] = -nu[3 * n : 6 * n] * d2
        jdx = np.arange(n, 2 * n)
        Hs[jdx, jdx] = nu[6 * n] * np.cos(self.angles) + nu[6 * n + 1] * np.sin(self.angles)
        return Hs

    def force_jacobian(self) -> np.ndarray:
        n = self.n
        Jf = np.zeros((6 * n + 2, 2))
        Jf[6 * n, 0] = Jf[6 * n + 1, 1] = -1.0
        return Jf

    def circuit_state(self, i, y_guess=None, tol: float = 1e-13, max_iter: int = 60):
        """Solve the circuit (node, loop, ring and B-H rows) for given currents by Newton.

        Returns the full y (currents, b, m).
        """
        n = self.n
        i = np.asarray(i, float)
        if y_guess is None:
            from magsus.actuators.stator import section_flux_matrix

            bp = i - i.mean()
            bb = section_flux_matrix(n, self.back_iron) @ bp
            br = -section_flux_matrix(n, self.journal) @ bp
            b = np.concatenate([bp, bb, br])
            m = b * self._L() / 5000.0
            y = np.concatenate([i, b, m])
        else:
            y = np.array(y_guess, float)
            y[:n] = i
        for _ in range(max_iter):
            c = self.constraints(y, np.zeros(2))[: 6 * n]
            if np.abs(c).max() < tol:
                return y
            J = self.jacobian(y)[: 6 * n, n:]
            y[n:] -= np.linalg.solve(J, c)
        raise InfeasibleError(
            "Newton-Raphson on the saturating bearing circuit did not "
            "converge (currents too large for the B-H curve?)"
        )

    def initial_state(self) -> np.ndarray:
        """y at f = 0: i = i_o and the circuit state by Newton-Raphson (section 9.3)."""
        y = self.circuit_state(self.bias)
        f0 = self.constraints(y, np.zeros(2))[6 * self.n :]
        if np.abs(f0).max() > 1e-9:
            raise InfeasibleError(
                f"the bias currents produce a force {f0.tolist()} with the "
                "nonlinear iron; i_o must give zero force"
            )
        return y

    def flux(self, y) -> np.ndarray:
        """Flux densities (b_p, b_b, b_r) in units of b_sat, shape (..., 3n)."""
        return np.asarray(y)[..., self.n : 4 * self.n]
