"""Equilibria of ``dx/dt = f(x, p)``, their pseudo-arclength continuation in a parameter,
fold and Hopf points, and the first Lyapunov coefficient.

Everything here is generic: ``f(x, p)`` takes a state of shape ``(n,)`` or ``(n, m)`` (m
states evaluated at once, "vectorised") and a scalar parameter; the Jacobian is analytic when
given, otherwise central differences in scaled variables. States of very different
magnitudes (metres and amperes) are handled through a ``scale`` vector: all Newton steps,
arclengths and finite-difference steps are taken in ``x / scale``.

References: Keller's pseudo-arclength method; Kuznetsov, *Elements of Applied Bifurcation
Theory* (3rd ed., 2004) eq (3.20) for the first Lyapunov coefficient,

    l1 = 1/(2 w) Re[ <p, C(q,q,qbar)> - 2 <p, B(q, A^-1 B(q,qbar))>
                     + <p, B(qbar, (2 i w - A)^-1 B(q,q))> ],

with ``A q = i w q``, ``A^T p = -i w p``, ``<p, q> = conj(p) . q = 1``. Negative l1: a
supercritical Hopf (stable cycle above the critical parameter); positive: subcritical.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from magsus.results import Result, Serializable

Field = Callable[[np.ndarray, float], np.ndarray]


def jacobian_fd(
    f: Field, x, p: float, scale=None, h: float = 1e-6, vectorized: bool = True
) -> np.ndarray:
    """Central-difference Jacobian ``df/dx`` at ``(x, p)``.

    The step in component j is ``h * scale[j]`` (default scale 1). With ``vectorized`` all
    2n perturbed states are evaluated in one call of ``f`` on an ``(n, 2n)`` array.
    """
    x = np.asarray(x, dtype=float)
    n = x.size
    sc = np.ones(n) if scale is None else np.asarray(scale, dtype=float)
    steps = h * sc
    d = np.diag(steps)
    if vectorized:
        xs = np.concatenate([x[:, None] + d, x[:, None] - d], axis=1)
        fx = np.asarray(f(xs, p))
        return (fx[:, :n] - fx[:, n:]) / (2 * steps[None, :])
    cols = [
        (np.asarray(f(x + d[:, j], p)) - np.asarray(f(x - d[:, j], p))) / (2 * steps[j])
        for j in range(n)
    ]
    return np.stack(cols, axis=1)


def param_derivative(f: Field, x, p: float, dp: float) -> np.ndarray:
    """Central difference ``df/dp`` with step ``dp``."""
    return (np.asarray(f(x, p + dp)) - np.asarray(f(x, p - dp))) / (2 * dp)


@dataclass(frozen=True)
class NewtonResult(Result):
    """Outcome of a Newton solve: ``x``, whether it converged and the iterations used.

    Attributes
    ----------
    x : numpy.ndarray
        Last iterate.
    converged : bool
        Whether the scaled Newton step fell below the tolerance.
    iterations : int
    residual : float
        ``|f(x, p)|`` at the last iterate.
    status : str
        One of :attr:`STATUSES`: "converged" (``converged``) or "not-converged".
    message : str
        The outcome, iterations and residual in a sentence.
    """

    STATUSES = {
        "converged": "the scaled Newton step fell below the tolerance",
        "not-converged": "no convergence (singular Jacobian, non-finite iterate or "
        "iteration limit)",
    }
    OK = frozenset({"converged"})

    x: np.ndarray
    converged: bool
    iterations: int
    residual: float

    @property
    def status(self) -> str:
        """The status from ``converged``: "converged" or "not-converged"."""
        return "converged" if self.converged else "not-converged"

    @property
    def message(self) -> str:
        """The outcome in a sentence."""
        what = "converged" if self.converged else "did not converge"
        return f"Newton {what} in {self.iterations} iterations (|f| = {self.residual:.3g})"


def solve_equilibrium(
    f: Field,
    x0,
    p: float,
    jac: Callable | None = None,
    scale=None,
    tol: float = 1e-10,
    maxiter: int = 40,
) -> NewtonResult:
    """Newton's method for ``f(x, p) = 0`` with convergence judged on the scaled step."""
    x = np.array(x0, dtype=float)
    sc = np.ones(x.size) if scale is None else np.asarray(scale, dtype=float)
    for it in range(1, maxiter + 1):
        fx = np.asarray(f(x, p))
        jm = jac(x, p) if jac is not None else jacobian_fd(f, x, p, sc)
        try:
            dx = np.linalg.solve(jm, -fx)
        except np.linalg.LinAlgError:
            return NewtonResult(x, False, it, float(np.linalg.norm(fx)))
        x = x + dx
        if not np.all(np.isfinite(x)):
            return NewtonResult(x, False, it, float("inf"))
        if np.max(np.abs(dx / sc)) < tol:
            return NewtonResult(x, True, it, float(np.linalg.norm(np.asarray(f(x, p)))))
    return NewtonResult(x, False, maxiter, float(np.linalg.norm(np.asarray(f(x, p)))))


def hopf_test(eigenvalues: np.ndarray, imag_tol: float = 1e-6) -> float:
    """Hopf test function: the product over the complex eigenvalue pairs (``Im > imag_tol``,
    one eigenvalue per pair) of ``Re(lambda) / |lambda|``; ``-inf`` if there are none.

    It changes sign wherever any pair crosses the imaginary axis, also while another pair is
    already unstable (the largest real part would stay positive and miss that crossing), and
    it is bounded by 1 in magnitude.  A pair that turns real makes it jump; :func:`_locate`
    rejects such a jump as not a crossing."""
    ev = np.asarray(eigenvalues)
    cx = ev[ev.imag > imag_tol]
    if not cx.size:
        return -np.inf
    return float(np.prod(cx.real / np.abs(cx)))


@dataclass(frozen=True)
class Bifurcation(Serializable):
    """A located fold or Hopf point.

    Attributes
    ----------
    kind : "fold" or "hopf"
    p : float
        Parameter value at the point.
    x : numpy.ndarray
        Equilibrium state.
    frequency : float
        Imaginary part of the critical pair, rad/s (Hopf only; 0 for a fold).
    lyapunov : float or None
        First Lyapunov coefficient (Hopf only; None if not computed).
    eigenvalues : numpy.ndarray
        Eigenvalues of the Jacobian at the point.
    """

    kind: str
    p: float
    x: np.ndarray
    frequency: float = 0.0
    lyapunov: float | None = None
    eigenvalues: np.ndarray = field(default_factory=lambda: np.zeros(0))

    _json_extra = ("criticality",)

    @property
    def criticality(self) -> str:
        if self.kind != "hopf" or self.lyapunov is None:
            return ""
        return "supercritical" if self.lyapunov < 0 else "subcritical"


@dataclass(frozen=True)
class Branch(Result):
    """A branch of equilibria from pseudo-arclength continuation.

    Attributes
    ----------
    x : numpy.ndarray, shape (N, n)
    p : numpy.ndarray, shape (N,)
    eigenvalues : numpy.ndarray, shape (N, n), complex
    tangent_p : numpy.ndarray, shape (N,)
        Parameter component of the unit tangent (changes sign at folds).
    bifurcations : tuple of Bifurcation
    stop_reason : str
        Why the continuation stopped: "parameter bound", "left domain", "max_steps" or
        "step size underflow".
    status : str
        One of :attr:`STATUSES`, from ``stop_reason``: "parameter-bound", "left-domain",
        "max-steps" or "step-underflow"; ``ok`` is True for the first two (the branch was
        followed to the end of the range or of the domain asked for).
    message : str
        The stop reason in a sentence.
    """

    STATUSES = {
        "parameter-bound": "the branch reached the end of the parameter range",
        "left-domain": "the branch left the admissible domain (``inside`` false)",
        "max-steps": "the step limit was reached before the end of the range",
        "step-underflow": "the corrector failed down to the smallest step",
    }
    OK = frozenset({"parameter-bound", "left-domain"})
    _json_extra = ("stable",)
    _STOP = {
        "parameter bound": "parameter-bound",
        "left domain": "left-domain",
        "max_steps": "max-steps",
        "step size underflow": "step-underflow",
    }

    x: np.ndarray
    p: np.ndarray
    eigenvalues: np.ndarray
    tangent_p: np.ndarray
    bifurcations: tuple[Bifurcation, ...]
    stop_reason: str

    @property
    def stable(self) -> np.ndarray:
        return np.max(self.eigenvalues.real, axis=1) < 0

    @property
    def status(self) -> str:
        """The status from ``stop_reason`` (:attr:`STATUSES`)."""
        return self._STOP.get(self.stop_reason, self.stop_reason)

    @property
    def message(self) -> str:
        """Why the continuation stopped, and where."""
        what = self.STATUSES.get(self.status, self.stop_reason)
        return (
            f"{what} (stop reason: {self.stop_reason}; {len(self.p)} points, last "
            f"p = {float(self.p[-1]):.6g})"
            if len(self.p)
            else what
        )


class _Arclength:
    """Scaled pseudo-arclength machinery shared by continuation and event location."""

    def __init__(self, f, jac, scale, pscale, dp):
        self.f, self.jac, self.scale, self.pscale, self.dp = f, jac, scale, pscale, dp

    def jx(self, x, p):
        return self.jac(x, p) if self.jac is not None else jacobian_fd(self.f, x, p, self.scale)

    def extended_jac(self, x, p):
        """[df/dz_x, df/dz_p] in scaled variables z = (x/scale, p/pscale)."""
        jx = self.jx(x, p)
        fp = param_derivative(self.f, x, p, self.dp)
        return np.concatenate([jx * self.scale[None, :], (fp * self.pscale)[:, None]], axis=1), jx

    def tangent(self, x, p, t_prev):
        je, _ = self.extended_jac(x, p)
        m = np.vstack([je, t_prev[None, :]])
        rhs = np.zeros(len(t_prev))
        rhs[-1] = 1.0
        t = np.linalg.solve(m, rhs)
        return t / np.linalg.norm(t)

    def correct(self, z_pred, t, tol=1e-10, maxiter=15):
        z = z_pred.copy()
        n = len(z) - 1
        for it in range(1, maxiter + 1):
            x, p = z[:n] * self.scale, z[n] * self.pscale
            fx = np.asarray(self.f(x, p))
            je, _ = self.extended_jac(x, p)
            m = np.vstack([je, t[None, :]])
            r = np.concatenate([fx, [t @ (z - z_pred)]])
            try:
                dz = np.linalg.solve(m, -r)
            except np.linalg.LinAlgError:
                return z, False, it
            z = z + dz
            if not np.all(np.isfinite(z)):
                return z, False, it
            if np.max(np.abs(dz)) < tol:
                return z, True, it
        return z, False, maxiter


def lyapunov_coefficient(
    f: Field, x, p: float, jac: np.ndarray | None = None, scale=None, h: float = 1e-2
) -> tuple[float, float]:
    """First Lyapunov coefficient ``l1`` and frequency ``w`` (rad/s) at a Hopf point
    (Kuznetsov eq 3.20; see module notes). Derivatives of ``f`` are taken by central finite
    differences in the scaled state ``x / scale`` (second and third directional derivatives,
    trilinear forms by polarisation) with step ``h`` in scaled units (the two-magnet value is
    constant to 1e-5 relative for h in [1e-3, 3e-2]); ``l1`` is returned for the scaled
    system, so only its sign (criticality) and the amplitude prediction are
    scale-independent physics."""
    x = np.asarray(x, dtype=float)
    n = x.size
    sc = np.ones(n) if scale is None else np.asarray(scale, dtype=float)

    def g(z):  # scaled field, vectorised over columns
        return np.asarray(f(x[:, None] + sc[:, None] * z, p)) / sc[:, None]

    a = (jac if jac is not None else jacobian_fd(f, x, p, sc)) * sc[None, :] / sc[:, None]
    ev, vr = np.linalg.eig(a)
    k = int(np.argmax(np.where(ev.imag > 0, -np.abs(ev.real), -np.inf)))
    w = float(ev[k].imag)
    q = vr[:, k] / np.linalg.norm(vr[:, k])
    evl, vl = np.linalg.eig(a.T)
    kl = int(np.argmin(np.abs(evl - np.conj(ev[k]))))
    pv = vl[:, kl]
    pv = pv / np.conj(np.conj(pv) @ q)  # <p, q> = conj(p).q = 1

    def bil(u, v):  # symmetric bilinear form B(u, v) for real u, v
        cols = np.stack([h * (u + v), h * (u - v), -h * (u - v), -h * (u + v)], axis=1)
        y = g(cols)
        return (y[:, 0] - y[:, 1] - y[:, 2] + y[:, 3]) / (4 * h * h)

    def cub(u):  # cubic form C(u, u, u) for real u
        cols = np.stack([2 * h * u, h * u, -h * u, -2 * h * u], axis=1)
        y = g(cols)
        return (y[:, 0] - 2 * y[:, 1] + 2 * y[:, 2] - y[:, 3]) / (2 * h**3)

    def bc(u, v):  # complex bilinear
        ur, ui, vr_, vi = u.real, u.imag, v.real, v.imag
        return (bil(ur, vr_) - bil(ui, vi)) + 1j * (bil(ur, vi) + bil(ui, vr_))

    ar, ai = q.real, q.imag
    caab = (cub(ar + ai) - cub(ar - ai) - 2 * cub(ai)) / 6
    cabb = (cub(ar + ai) + cub(ar - ai) - 2 * cub(ar)) / 6
    c_qqqb = cub(ar) + cabb + 1j * (caab + cub(ai))
    b_qqb = bc(q, np.conj(q))
    b_qq = bc(q, q)
    s1 = np.linalg.solve(a, b_qqb)
    s2 = np.linalg.solve(2j * w * np.eye(n) - a, b_qq)
    val = np.conj(pv) @ c_qqqb - 2 * np.conj(pv) @ bc(q, s1) + np.conj(pv) @ bc(np.conj(q), s2)
    return float(val.real / (2 * w)), w


def continue_equilibria(
    f: Field,
    x0,
    p0: float,
    p_max: float,
    *,
    p_min: float | None = None,
    direction: float = 1.0,
    jac: Callable | None = None,
    scale=None,
    pscale: float = 1.0,
    ds: float = 0.05,
    ds_min: float = 1e-5,
    ds_max: float = 0.5,
    max_steps: int = 2000,
    inside: Callable[[np.ndarray], bool] | None = None,
    locate: bool = True,
    p_tol: float = 1e-3,
    lyapunov: bool = True,
    progress: Callable | None = None,
) -> Branch:
    """Pseudo-arclength continuation of equilibria of ``f(x, p) = 0`` from ``(x0, p0)``.

    Steps are taken in the scaled unknowns ``(x/scale, p/pscale)`` with a tangent predictor
    and a Newton corrector on the hyperplane orthogonal to the tangent, so folds are passed.
    Folds (sign change of the tangent's p component) and Hopf points (sign change of
    :func:`hopf_test`) are located by bisection/Brent on the arclength between the bracketing
    points, each trial corrected back onto the branch, to ``p_tol`` in the parameter.

    Parameters
    ----------
    direction : float
        Initial direction of p (+1 or -1).
    inside : callable, optional
        ``inside(x)`` False stops the continuation (e.g. a gap closes).
    p_min : float, optional
        Lower bound of p (default: none); the continuation stops outside
        ``[p_min, p_max]``.
    """
    x0 = np.asarray(x0, dtype=float)
    n = x0.size
    sc = np.ones(n) if scale is None else np.asarray(scale, dtype=float)
    dp = 1e-6 * pscale
    arc = _Arclength(f, jac, sc, pscale, dp)
    res = solve_equilibrium(f, x0, p0, jac, sc)
    if not res.converged:
        raise RuntimeError("the starting point is not an equilibrium (Newton failed)")
    z = np.concatenate([res.x / sc, [p0 / pscale]])
    t0 = np.zeros(n + 1)
    t0[-1] = np.sign(direction) or 1.0
    t = arc.tangent(res.x, p0, t0)
    if t[-1] * direction < 0:
        t = -t
    pts_x, pts_p, pts_ev, pts_tp = [res.x], [p0], [np.linalg.eigvals(arc.jx(res.x, p0))], [t[-1]]
    events: list[Bifurcation] = []
    lo = -np.inf if p_min is None else p_min
    reason = "max_steps"
    h = ds
    for _ in range(max_steps):
        znew, ok, its = arc.correct(z + h * t, t)
        if not ok:
            h *= 0.5
            if h < ds_min:
                reason = "step size underflow"
                break
            continue
        xn, pn = znew[:n] * sc, znew[n] * pscale
        tn = arc.tangent(xn, pn, t)
        evn = np.linalg.eigvals(arc.jx(xn, pn))
        if inside is not None and not inside(xn):
            reason = "left domain"
            break
        # events between the last point and this one (kept only inside [p_min, p_max])
        if locate:
            if np.sign(tn[-1]) != np.sign(pts_tp[-1]) and pts_tp[-1] != 0:
                ev = _locate(arc, z, t, h, "fold", p_tol)
                if ev is not None and lo <= ev.p <= p_max:
                    events.append(ev)
            h0, h1 = hopf_test(pts_ev[-1]), hopf_test(evn)
            if np.isfinite(h0) and np.isfinite(h1) and np.sign(h0) != np.sign(h1):
                ev = _locate(arc, z, t, h, "hopf", p_tol)
                if ev is not None and lo <= ev.p <= p_max:
                    if lyapunov:
                        l1, w = lyapunov_coefficient(f, ev.x, ev.p, scale=sc)
                        ev = Bifurcation("hopf", ev.p, ev.x, w, l1, ev.eigenvalues)
                    events.append(ev)
        pts_x.append(xn)
        pts_p.append(pn)
        pts_ev.append(evn)
        pts_tp.append(tn[-1])
        if progress:
            progress(pn)
        z, t = znew, tn
        if pn > p_max or pn < lo:
            reason = "parameter bound"
            break
        h = min(ds_max, h * 1.5) if its <= 3 else max(ds_min, h * 0.7)
    return Branch(
        np.array(pts_x), np.array(pts_p), np.array(pts_ev), np.array(pts_tp), tuple(events), reason
    )


def _locate(arc: _Arclength, z, t, h, kind: str, p_tol: float) -> Bifurcation | None:
    """Locate a fold or Hopf point between ``z`` and the corrected point at arclength h."""
    n = len(z) - 1

    def point(sig):
        zs, ok, _ = arc.correct(z + sig * t, t)
        return zs

    def test(sig):
        zs = point(sig)
        x, p = zs[:n] * arc.scale, zs[n] * arc.pscale
        if kind == "fold":
            return arc.tangent(x, p, t)[-1]
        return hopf_test(np.linalg.eigvals(arc.jx(x, p)))

    a, b = 0.0, h
    fa, fb = test(a), test(b)
    if not (np.isfinite(fa) and np.isfinite(fb)) or np.sign(fa) == np.sign(fb):
        return None
    # tolerance in arclength equivalent to p_tol in p (conservative)
    xtol = max(1e-14, 0.1 * p_tol / arc.pscale)
    sig = brentq(test, a, b, xtol=xtol, rtol=1e-14, maxiter=200)
    zs = point(sig)
    x, p = zs[:n] * arc.scale, zs[n] * arc.pscale
    ev = np.linalg.eigvals(arc.jx(x, p))
    if kind == "hopf":
        cx = ev[np.abs(ev.imag) > 1e-6]
        if cx.size == 0 or np.min(np.abs(cx.real)) > 1e-3 * np.max(np.abs(ev)):
            return None  # a discontinuity of the test function, not a crossing
        w = float(np.abs(cx[np.argmin(np.abs(cx.real))].imag))
        return Bifurcation("hopf", float(p), x, w, None, ev)
    return Bifurcation("fold", float(p), x, 0.0, None, ev)


def locate_hopf_in_p(
    f: Field, x_guess, p_lo: float, p_hi: float, *, jac=None, scale=None, p_tol: float = 1e-3
) -> Bifurcation:
    """Hopf point on a branch parameterised by p (no fold in ``[p_lo, p_hi]``): Brent's
    method on :func:`hopf_test` of the Newton-corrected equilibrium, to ``p_tol``."""
    sc = None if scale is None else np.asarray(scale, dtype=float)
    state = {"x": np.asarray(x_guess, dtype=float)}

    def eq(p):
        r = solve_equilibrium(f, state["x"], p, jac, sc)
        if not r.converged:
            raise RuntimeError(f"equilibrium lost at p = {p}")
        state["x"] = r.x
        return r.x

    def test(p):
        x = eq(p)
        jm = jac(x, p) if jac is not None else jacobian_fd(f, x, p, sc)
        return hopf_test(np.linalg.eigvals(jm))

    if np.sign(test(p_lo)) == np.sign(test(p_hi)):
        raise RuntimeError("no Hopf sign change in the bracket")
    pc = brentq(test, p_lo, p_hi, xtol=p_tol, rtol=1e-15)
    x = eq(pc)
    jm = jac(x, pc) if jac is not None else jacobian_fd(f, x, pc, sc)
    l1, w = lyapunov_coefficient(f, x, pc, jac=jm, scale=sc)
    return Bifurcation("hopf", float(pc), x, w, l1, np.linalg.eigvals(jm))


def hopf_cycle_prediction(
    f: Field, hopf: Bifurcation, p: float, x_eq, scale=None, complex_vector: bool = False
) -> np.ndarray:
    """Predicted amplitude (per state component, same units as x) of the small limit cycle
    at parameter ``p`` near a Hopf point, from the normal form
    ``dz/dt = (mu(p) + i w) z + w l1 z |z|^2``: ``|z| = sqrt(-mu(p) / (w l1))`` and
    ``x - x_eq ~ 2 Re(z q)`` (``q`` the critical eigenvector, unit norm in scaled variables,
    ``l1`` from :func:`lyapunov_coefficient` in the same scaling). ``mu(p)`` is the real part
    of the critical pair at the equilibrium ``x_eq`` at ``p``. NaN where no cycle exists on
    that side. With ``complex_vector`` the complex ``c`` of the predicted cycle
    ``x(t) ~ x_eq + Re(c e^{i w t})`` is returned instead (``|c|`` is the amplitude)."""
    x_eq = np.asarray(x_eq, dtype=float)
    n = x_eq.size
    sc = np.ones(n) if scale is None else np.asarray(scale, dtype=float)
    a = jacobian_fd(f, x_eq, p, sc) * sc[None, :] / sc[:, None]
    ev, vr = np.linalg.eig(a)
    k = int(np.argmin(np.where(ev.imag > 1e-9, np.abs(ev.real), np.inf)))
    q = vr[:, k] / np.linalg.norm(vr[:, k])
    mu = float(ev[k].real)
    z2 = -mu / (hopf.frequency * hopf.lyapunov)
    if z2 < 0:
        return np.full(n, np.nan + (1j * np.nan if complex_vector else 0))
    c = 2 * np.sqrt(z2) * q * sc
    return c if complex_vector else np.abs(c)
