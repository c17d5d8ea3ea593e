"""W of a fault-tolerant radial bearing beyond the centred rotor and the search: the
correction for rotor position and the choice of the least ring current (Meeker 1996, section
8.6 and Appendix B.2).

* :func:`position_correction` -- the min-norm ``dW/dx_q`` that keeps ``W'M_j[x]W = M_hat_j``
  to first order in the rotor displacement (eqs. 8.28-8.29: ``dW'M_jW + W'M_j dW +
  W'(dM_j/dx_q)W = 0``, 12 linear conditions per direction, solved by the Moore-Penrose
  pseudo-inverse), and the current law ``i = (W + x dW/dx + y dW/dy)[i_o; f/i_o]`` of eq. 8.30
  (:class:`PositionCorrection`).
* :func:`minimize_ring_current` -- among the W with (nearly) the optimal load capacity of one
  failure map (eqs. 8.21-8.24), one with the least decoupling-ring current (eq. B.18): the
  epigraph constraints of the search with the peak flux held fixed, eq. 6.11, and SLSQP on
  the ring current.

Units: those of the model (non-dimensional for the Appendix A bearing).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from magsus.errors import ConfigError
from magsus.inverse.capacity import load_capacity, optimal_bias_ratio
from magsus.inverse.failure_maps import parse_active
from magsus.inverse.fault_equations import (
    _PAIRS,
    FaultModel,
    _F_all,
    _J_all,
    _J_batch,
    _newton_batch,
    _reduced,
    _scale_to_unit_zeta,
)
from magsus.inverse.faults import FaultSolution
from magsus.parallel import single_threaded_blas
from magsus.results import Serializable


# ============================================================ W versus rotor position
@dataclass(frozen=True)
class PositionCorrection(Serializable):
    """dW/dx, dW/dy at the centred rotor (Meeker 1996 section 8.6, eqs. 8.28-8.30).

    Attributes
    ----------
    W : ndarray (n, 3)
    dW : ndarray (2, n, 3)
        dW[q] = dW/dx_q (per unit displacement; per g_o in the non-dimensional bearing).
    residual : float
        max |linear conditions (8.28)-(8.29)| left by the min-norm solution.
    """

    W: np.ndarray
    dW: np.ndarray
    residual: float

    _json_exclude = ("dW",)
    _json_extra = ("dW_dx", "dW_dy")

    @property
    def dW_dx(self) -> np.ndarray:
        """dW/dx = ``dW[0]``."""
        return self.dW[0]

    @property
    def dW_dy(self) -> np.ndarray:
        """dW/dy = ``dW[1]``."""
        return self.dW[1]

    def current(self, f: np.ndarray, x: np.ndarray, i_o: float = 1.0) -> np.ndarray:
        """i = (W + x dW/dx + y dW/dy)[i_o; f/i_o] (eq. 8.30), vectorized.

        Parameters
        ----------
        f : array (..., 2)
            Forces.
        x : array (..., 2)
            Rotor displacements (x, y), broadcast against ``f``.
        """
        if i_o == 0 or not np.isfinite(i_o):
            raise ConfigError("the bias current i_o must be finite and nonzero (eq. 6.12)")
        f = np.asarray(f, dtype=float)
        x = np.asarray(x, dtype=float)
        Wx = self.W + np.einsum("...q,qak->...ak", x, self.dW)
        u = np.concatenate(
            [
                np.full(np.broadcast_shapes(f.shape, x.shape)[:-1] + (1,), i_o),
                np.broadcast_to(f, np.broadcast_shapes(f.shape, x.shape)) / i_o,
            ],
            axis=-1,
        )
        return np.einsum("...ak,...k->...a", Wx, u)


def position_correction(
    model: FaultModel, W: np.ndarray, active: Sequence[bool] | None = None
) -> PositionCorrection:
    """Min-norm dW/dx_q keeping W'M_j[x]W = M_hat_j to first order (eqs. 8.28-8.29).

    dW'M_jW + W'M_j dW + W'(dM_j/dx_q)W = 0 for j = x, y is 12 linear conditions on the
    entries of dW/dx_q (the rows of failed coils stay zero); the Moore-Penrose pseudo-inverse
    gives the smallest change (section 8.6). Uses D's dM_j/dx_q (eqs. 3.36-3.39).
    """
    if model.dM is None:
        raise ConfigError("the model has no position derivatives dM/dx")
    W = np.asarray(W, dtype=float)
    if W.shape != (model.n, 3):
        raise ConfigError(f"W must have shape ({model.n}, 3)")
    act = np.any(W != 0, axis=1) if active is None else np.asarray(active, dtype=bool)
    K = np.eye(model.n)[:, act]
    Ms = np.einsum("am,jab,bp->jmp", K, model.M, K)
    Wr = W[act]
    J = _J_batch(Wr[None], Ms)[0]  # dF/dw (12 x 3m)
    Jp = np.linalg.pinv(J)
    out = []
    res = 0.0
    for q in range(2):
        dMq = np.einsum("am,jab,bp->jmp", K, model.dM[q], K)
        rhs = np.einsum("ai,jab,bk->jik", Wr, dMq, Wr)[:, _PAIRS[:, 0], _PAIRS[:, 1]].ravel()
        dw = -Jp @ rhs
        res = max(res, float(np.max(np.abs(J @ dw + rhs))))
        out.append(K @ dw.reshape(3, -1).T)
    return PositionCorrection(W, np.array(out), res)


# ============================================================ ring-current choice
def minimize_ring_current(
    model: FaultModel, sol: FaultSolution, slack: float = 1e-6, maxiter: int = 200
) -> FaultSolution:
    """Among the W with (nearly) the optimal load capacity, one with the least ring current.

    Many W share the optimal f_max; the decoupling-ring current (App. B.2, eq. B.18) differs
    between them. With the peak flux held at b_max (1 + slack) (the epigraph constraints of
    the optimizer with beta fixed) and eq. 6.11, SLSQP minimises t1 + t2 with
    t1 >= |1'W_b|, t2 >= |(1'W_x, 1'W_y)| (the ring current at the saturation load for
    zeta = 1). Returns a new FaultSolution (its f_max is at least f_max / (1 + slack)^2).

    Meeker (1996) eq. 6.11 (bias linearization), eqs. 8.21-8.24 (load capacity) and App. B.2
    eq. B.18 (ring current). The SLSQP result is put back on eq. 6.11 by min-norm Newton and
    re-verified with :func:`magsus.inverse.capacity.load_capacity` and
    :func:`magsus.inverse.ring.ring_current`. ``sol`` itself is returned unchanged (no flag
    says so) when that Newton step fails, when f_max fell below ``f_max / (1 + slack)^2``,
    or when the worst-case ring current did not decrease.

    Units: those of the model (non-dimensional for the Meeker App. A bearing: currents in
    g_o b_sat/(mu0 N), flux density in b_sat, forces in a b_sat^2/mu0).

    Parameters
    ----------
    model : FaultModel
        Bearing (force matrices ``M`` (2, n, n) and stator flux map V_s of eq. 8.16).
    sol : FaultSolution
        Optimal solution of one failure map (e.g. from :func:`optimize_W`); its ``W`` (n, 3)
        and ``active`` map are the start.
    slack : float
        Relative increase of the peak flux allowed above the optimum, dimensionless: the peak
        flux is held at ``b_max (1 + slack)``, so f_max may drop by ``(1 + slack)^-2``.
    maxiter : int
        SLSQP iteration limit.

    Returns
    -------
    FaultSolution
        New W (normalized as findw.c prints it), its f_max, eq.-6.11 residual, optimal bias
        ratio and critical sections; ``best_origin`` gets the suffix "+ring"; ``seconds`` and
        ``local_optima`` are copied from ``sol``. Or ``sol`` itself (above).
    """
    from scipy.optimize import minimize

    from magsus.inverse.bias import bias_residual
    from magsus.inverse.ring import ring_current

    act = parse_active(sol.active, model.n)
    Ms, Vk, C, K = _reduced(model, act)
    W0, b0 = _scale_to_unit_zeta(sol.W[np.asarray(act)][None], Vk)
    W0 = W0[0]
    beta = float(b0[0]) * (1 + slack)
    m = W0.shape[0]
    R = Vk.shape[0]
    one = np.ones(m)

    def unpack(x):
        return x[: 3 * m].reshape(3, m).T, x[3 * m], x[3 * m + 1]

    def eq(x):
        W, _, _ = unpack(x)
        return _F_all(W[None], Ms, C)[0]

    def eq_jac(x):
        W, _, _ = unpack(x)
        J = _J_all(W[None], Ms, C)[0]
        return np.hstack([J, np.zeros((J.shape[0], 2))])

    def ineq(x):
        W, t1, t2 = unpack(x)
        a, c, d = Vk @ W[:, 0], Vk @ W[:, 1], Vk @ W[:, 2]
        e = c * c + d * d
        s = one @ W
        return np.concatenate(
            [
                beta - a,
                beta + a,
                (beta - a) ** 2 - e,
                (beta + a) ** 2 - e,
                [t1 - s[0], t1 + s[0], t2 * t2 - s[1] ** 2 - s[2] ** 2, t2],
            ]
        )

    def ineq_jac(x):
        W, t1, t2 = unpack(x)
        a, c, d = Vk @ W[:, 0], Vk @ W[:, 1], Vk @ W[:, 2]
        s = one @ W
        nv = 3 * m + 2
        J = np.zeros((4 * R + 4, nv))
        J[:R, :m] = -Vk
        J[R : 2 * R, :m] = Vk
        for blk, sgn in ((slice(2 * R, 3 * R), -1.0), (slice(3 * R, 4 * R), 1.0)):
            base = beta + sgn * a
            J[blk, :m] = 2 * sgn * base[:, None] * Vk
            J[blk, m : 2 * m] = -2 * c[:, None] * Vk
            J[blk, 2 * m : 3 * m] = -2 * d[:, None] * Vk
        r = 4 * R
        J[r, :m], J[r, 3 * m] = -one, 1.0
        J[r + 1, :m], J[r + 1, 3 * m] = one, 1.0
        J[r + 2, m : 2 * m], J[r + 2, 2 * m : 3 * m] = -2 * s[1] * one, -2 * s[2] * one
        J[r + 2, 3 * m + 1] = 2 * t2
        J[r + 3, 3 * m + 1] = 1.0
        return J

    s0 = one @ W0
    x0 = np.concatenate([W0.T.ravel(), [abs(s0[0]), np.hypot(s0[1], s0[2])]])
    grad = np.zeros(3 * m + 2)
    grad[3 * m :] = 1.0
    with single_threaded_blas(), np.errstate(all="ignore"):
        r = minimize(
            lambda x: x[3 * m] + x[3 * m + 1],
            x0,
            jac=lambda x: grad,
            method="SLSQP",
            options={"maxiter": maxiter, "ftol": 1e-12},
            constraints=[
                {"type": "eq", "fun": eq, "jac": eq_jac},
                {"type": "ineq", "fun": ineq, "jac": ineq_jac},
            ],
        )
    W, _, _ = unpack(r.x)
    Wn, ok = _newton_batch(W[None], Ms, iters=20, tol=1e-13, C=C)
    if not ok[0]:
        return sol
    Wfull = K @ Wn[0]
    lc = load_capacity(model.stator, Wfull)
    if lc.f_max < sol.f_max / (1 + slack) ** 2 * (1 - 1e-9) or ring_current(
        model.stator, lc.W_normalized
    ) > ring_current(model.stator, sol.W):
        return sol
    zeta_n, _ = optimal_bias_ratio(model.stator, lc.W_normalized)
    return FaultSolution(
        sol.active,
        lc.f_max,
        lc.W_normalized,
        bias_residual(lc.W_normalized, model.M),
        float(zeta_n),
        sol.local_optima,
        sol.polished,
        sol.best_origin + "+ring",
        sol.seconds,
        tuple(model.stator.labels[i] for i in lc.critical_sections),
    )
