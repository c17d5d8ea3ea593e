"""Stability margins, the sensitivity peak and the ISO 14839-3 zone of a :class:`~magsus.
dynamics.loop.Loop`.

The loop is broken at the controller output (the amplifier input, where ISO 14839-3 adds its
excitation): ``L(s) = C(s) G_s(s) P(s) G_a(s)`` (m x m) and the input sensitivity
``S = (I + L)^-1``. Each channel j is judged loop-at-a-time with the other loops closed: its
loop transfer is ``L_j = 1 / S_jj - 1`` and its sensitivity ``S_jj`` (for a decoupled,
isotropic bearing every channel is the same SISO loop ``S = 1 / (1 + L)``).

* **gain margins**: at every phase crossover (``Im L_j = 0``, ``Re L_j < 0``, including
  ``w = 0`` when ``L_j(0)`` is finite) the gain factor ``1 / |L_j|`` that puts ``L_j`` on -1,
  in dB: ``GM = -20 log10 |L_j(j w_pc)|``. Positive: the gain may grow by GM; negative: it may
  only shrink by |GM| (the open-loop unstable bearing needs a least gain, seen at low
  frequency). The reported ``gain_margin_db`` is the crossing with the smallest |GM|;
  ``gain_margin_upper_db`` and ``gain_margin_lower_db`` are the smallest positive and the
  negative closest to zero;
* **phase margin**: at every gain crossover (``|L_j| = 1``) ``PM = 180 deg + arg L_j``
  (wrapped to (-180, 180]); the smallest is reported;
* **sensitivity peak** ``max_w |S_jj(j w)|`` (absolute, in dB and the frequency in Hz), and
  the MIMO peak ``max_w sigma_max(S(j w))``.

Every value comes from a dense logarithmic sweep (:data:`POINTS_PER_DECADE`) over a range set
by the loop's own frequencies, refined by a root finder (crossovers, ``brentq``) or a bounded
1-D maximization (the peak, ``minimize_scalar``) in log-frequency.

ISO 14839-3 (Mechanical vibration - vibration of rotating machinery equipped with active
magnetic bearings - Part 3: evaluation of stability margin) zones of the peak sensitivity
(:func:`iso14839_zone`): A below 3 (9.54 dB), B below 4 (12.04 dB), C below 5 (13.98 dB), D
from 5 on. A peak exactly on a limit belongs to the worse zone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from magsus.dynamics.loop import TWO_PI, Loop
from magsus.dynamics.stability import classify
from magsus.errors import ConfigError
from magsus.results import Result

ISO_ZONE_LIMITS = (3.0, 4.0, 5.0)
"""Upper limits (absolute, exclusive) of the peak sensitivity of zones A, B and C of ISO
14839-3; zone D is everything from 5 on."""

ISO_ZONES = ("A", "B", "C", "D")
"""The zone letters, best first (A: newly commissioned machines; B: unrestricted long-term
operation; C: limited operation; D: damage may occur)."""

POINTS_PER_DECADE = 200
"""Points per decade of the frequency sweep before refinement."""

SWEEP_DECADES = 2.0
"""Decades the sweep extends below the lowest and above the highest frequency of the loop."""


def iso14839_zone(peak: float) -> str:
    """The ISO 14839-3 zone of a peak sensitivity ``peak`` (absolute, not dB): "A" for
    ``peak < 3``, "B" for ``3 <= peak < 4``, "C" for ``4 <= peak < 5``, "D" otherwise."""
    p = float(peak)
    if not np.isfinite(p) and not p == np.inf:
        raise ConfigError(f"peak must be a number (got {peak!r})", param="peak")
    if p < 0:
        raise ConfigError(f"peak must be an absolute value >= 0 (got {p:g})", param="peak")
    for zone, limit in zip(ISO_ZONES, ISO_ZONE_LIMITS):
        if p < limit:
            return zone
    return ISO_ZONES[-1]


def db(x: float | np.ndarray) -> float | np.ndarray:
    """``20 log10 |x|``."""
    with np.errstate(divide="ignore"):
        return 20.0 * np.log10(np.abs(x))


def frequency_grid(
    loop: Loop, points_per_decade: int = POINTS_PER_DECADE, span: tuple[float, float] | None = None
) -> np.ndarray:
    """Logarithmic angular frequencies (rad/s) of the sweep: :data:`SWEEP_DECADES` beyond
    the loop's characteristic frequencies (or the given ``span``, rad/s)."""
    if span is None:
        w = loop.characteristic_frequencies()
        lo, hi = (float(w.min()), float(w.max())) if w.size else (1.0, 1.0)
        span = (lo * 10**-SWEEP_DECADES, hi * 10**SWEEP_DECADES)
    lo, hi = span
    if not (0 < lo < hi and np.isfinite(hi)):
        raise ConfigError(f"span must be 0 < low < high, rad/s (got {span})", param="span")
    n = max(2, int(np.ceil(points_per_decade * np.log10(hi / lo))) + 1)
    return np.logspace(np.log10(lo), np.log10(hi), n)


def channel_responses(loop: Loop, w: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Loop-at-a-time ``L_j`` and ``S_jj`` per channel, shape (n_w, m), and the MIMO
    ``sigma_max(S)`` (n_w,), at the angular frequencies ``w`` (rad/s)."""
    s = 1j * np.atleast_1d(np.asarray(w, dtype=float))
    L = loop.loop_response(s)
    eye = np.eye(L.shape[1])
    S = np.linalg.inv(eye[None] + L)
    Sjj = np.diagonal(S, axis1=1, axis2=2)
    with np.errstate(divide="ignore", invalid="ignore"):
        Lj = 1.0 / Sjj - 1.0
    smax = np.linalg.svd(S, compute_uv=False)[:, 0]
    return Lj, Sjj, smax


@dataclass(frozen=True, eq=False)
class LoopAnalysis(Result):
    """Closed-loop poles, margins, sensitivity peak and ISO zone of a loop (module
    docstring).

    Attributes
    ----------
    poles : ndarray (n, 2)
        Closed-loop poles as [re, im], 1/s.
    gain_margin_db : float
        The phase-crossover gain margin of smallest magnitude, dB (inf: none).
    gain_margin_hz : float or None
        Where it is, Hz (0 for the low-frequency limit).
    gain_margin_upper_db, gain_margin_lower_db : float
        Smallest positive margin (gain increase), dB (inf: none), and the negative one
        closest to zero (gain decrease), dB (-inf: none).
    phase_margin_deg : float
        Smallest phase margin over the gain crossovers, deg (inf: no crossover).
    phase_margin_hz : float or None
        Its gain crossover, Hz.
    sensitivity_peak : float
        ``max |S_jj|`` (absolute).
    sensitivity_peak_db : float
        The same in dB.
    sensitivity_peak_hz : float
        Where it is, Hz (0: the low-frequency limit).
    sensitivity_peak_mimo : float
        ``max sigma_max(S)`` (absolute; equals ``sensitivity_peak`` for decoupled axes).
    iso14839_zone : str
        A, B, C or D (:func:`iso14839_zone` of ``sensitivity_peak``).
    channel : int
        The channel (0-based control input) of the sensitivity peak.
    sweep_hz : (float, float)
        The frequency range swept, Hz.
    """

    STATUSES = {
        "stable": "every closed-loop pole has a negative real part",
        "unstable": "a closed-loop pole has a positive real part",
        "marginal": "no closed-loop pole has a positive real part, but one lies on the "
        "imaginary axis within |Re| <= 1e-6 |p| (magsus.dynamics.stability)",
    }
    OK = frozenset({"stable"})
    _json_extra = ("stable",)

    status: str
    message: str
    poles: np.ndarray
    gain_margin_db: float
    gain_margin_hz: float | None
    gain_margin_upper_db: float
    gain_margin_lower_db: float
    phase_margin_deg: float
    phase_margin_hz: float | None
    sensitivity_peak: float
    sensitivity_peak_db: float
    sensitivity_peak_hz: float
    sensitivity_peak_mimo: float
    iso14839_zone: str
    channel: int
    sweep_hz: tuple[float, float]

    @property
    def stable(self) -> bool:
        """True when every closed-loop pole is in the open left half-plane."""
        return self.status == "stable"

    @property
    def complex_poles(self) -> np.ndarray:
        """The poles as complex numbers, 1/s."""
        return self.poles[:, 0] + 1j * self.poles[:, 1]


def _refine_root(f, a: float, b: float) -> float:
    """The root of ``f(log w)`` between log-frequencies a and b (sign change)."""
    from scipy.optimize import brentq

    return float(np.exp(brentq(f, a, b, xtol=1e-13, rtol=1e-13, maxiter=200)))


def _channel_value(loop: Loop, w: float, j: int) -> tuple[complex, complex]:
    Lj, Sjj, _ = channel_responses(loop, np.array([w]))
    return complex(Lj[0, j]), complex(Sjj[0, j])


def _crossings(loop: Loop, w: np.ndarray, Lj: np.ndarray, j: int):
    """(phase crossovers [(w, L)], gain crossovers [(w, L)]) of channel j."""
    lw = np.log(w)
    phase, gain = [], []
    im, mag = Lj[:, j].imag, np.log(np.abs(Lj[:, j]))
    for idx in np.flatnonzero(np.sign(im[:-1]) * np.sign(im[1:]) < 0):
        if not (Lj[idx, j].real < 0 or Lj[idx + 1, j].real < 0):
            continue
        wc = _refine_root(
            lambda t: _channel_value(loop, np.exp(t), j)[0].imag, lw[idx], lw[idx + 1]
        )
        L = _channel_value(loop, wc, j)[0]
        if L.real < 0:
            phase.append((wc, L))
    for idx in np.flatnonzero(np.sign(mag[:-1]) * np.sign(mag[1:]) < 0):
        wc = _refine_root(
            lambda t: np.log(abs(_channel_value(loop, np.exp(t), j)[0])), lw[idx], lw[idx + 1]
        )
        gain.append((wc, _channel_value(loop, wc, j)[0]))
    return phase, gain


def _dc_crossing(loop: Loop, j: int):
    """(0, L_j(0)) when the loop is finite, real and negative at w = 0, else None."""
    with np.errstate(all="ignore"):
        try:
            Lj, _, _ = channel_responses(loop, np.array([0.0]))
        except np.linalg.LinAlgError:
            return None
    L = complex(Lj[0, j])
    if np.isfinite(L) and L.real < 0 and abs(L.imag) <= 1e-9 * abs(L):
        return (0.0, L)
    return None


def _peak(loop: Loop, w: np.ndarray, Sjj: np.ndarray, j: int) -> tuple[float, float]:
    """(peak |S_jj|, w of the peak): grid maximum refined by a bounded maximization over
    the neighbouring grid points in log-frequency (the three largest local maxima), or the
    value at w = 0 when that is larger (a loop finite at DC whose |S| falls from there)."""
    from scipy.optimize import minimize_scalar

    a = np.abs(Sjj[:, j])
    inner = np.flatnonzero((a[1:-1] >= a[:-2]) & (a[1:-1] >= a[2:])) + 1
    cand = list(inner[np.argsort(a[inner])[::-1][:3]]) + [int(np.argmax(a))]
    best = (float(a.max()), float(w[int(np.argmax(a))]))
    with np.errstate(all="ignore"):  # the low-frequency limit, when finite (e.g. a PD loop)
        try:
            s0 = abs(complex(channel_responses(loop, np.array([0.0]))[1][0, j]))
        except np.linalg.LinAlgError:
            s0 = np.nan
    if np.isfinite(s0) and s0 >= best[0]:
        best = (s0, 0.0)
    lw = np.log(w)
    for i in set(cand):
        lo, hi = lw[max(i - 1, 0)], lw[min(i + 1, len(w) - 1)]
        if hi <= lo:
            continue
        r = minimize_scalar(
            lambda t: -abs(_channel_value(loop, np.exp(t), j)[1]),
            bounds=(lo, hi),
            method="bounded",
            options={"xatol": 1e-10},
        )
        if -r.fun > best[0]:
            best = (float(-r.fun), float(np.exp(r.x)))
    return best


def analyze_loop(
    loop: Loop,
    points_per_decade: int = POINTS_PER_DECADE,
    span: tuple[float, float] | None = None,
) -> LoopAnalysis:
    """Poles, margins, sensitivity peak and ISO zone of ``loop`` (module docstring).

    Parameters
    ----------
    loop : Loop
    points_per_decade : int
        Density of the sweep before refinement.
    span : (float, float), optional
        Angular frequencies of the sweep, rad/s (default: :func:`frequency_grid`).
    """
    poles = loop.poles()
    verdict = classify(poles)
    w = frequency_grid(loop, points_per_decade, span)
    Lj, Sjj, smax = channel_responses(loop, w)
    m = Lj.shape[1]
    gms: list[tuple[float, float]] = []
    pms: list[tuple[float, float]] = []
    peaks: list[tuple[float, float, int]] = []
    for j in range(m):
        phase, gain = _crossings(loop, w, Lj, j)
        dc = _dc_crossing(loop, j)
        if dc is not None:
            phase.insert(0, dc)
        gms += [(float(-db(L)), wc) for wc, L in phase]
        for wc, L in gain:
            pm = (np.degrees(np.angle(L)) + 180.0) % 360.0
            pms.append((pm - 360.0 if pm > 180.0 else pm, wc))
        pk, wpk = _peak(loop, w, Sjj, j)
        peaks.append((pk, wpk, j))
    gm, gm_w = min(gms, key=lambda t: abs(t[0])) if gms else (np.inf, None)
    upper = min((g for g, _ in gms if g > 0), default=np.inf)
    lower = max((g for g, _ in gms if g < 0), default=-np.inf)
    pm, pm_w = min(pms) if pms else (np.inf, None)
    pk, wpk, ch = max(peaks)
    imax = int(np.argmax(smax))
    mimo = max(float(smax[imax]), pk)
    zone = iso14839_zone(pk)
    status = verdict.status
    worst = float(np.max(poles.real)) if poles.size else -np.inf
    message = (
        f"closed loop {status} (largest pole real part {worst:.4g} 1/s); sensitivity peak "
        f"{pk:.3f} ({float(db(pk)):.2f} dB) at {wpk / TWO_PI:.4g} Hz: ISO 14839-3 zone {zone}"
    )
    return LoopAnalysis(
        status,
        message,
        np.column_stack([poles.real, poles.imag]),
        float(gm),
        None if gm_w is None else float(gm_w / TWO_PI),
        float(upper),
        float(lower),
        float(pm),
        None if pm_w is None else float(pm_w / TWO_PI),
        float(pk),
        float(db(pk)),
        float(wpk / TWO_PI),
        mimo,
        zone,
        int(ch),
        (float(w[0] / TWO_PI), float(w[-1] / TWO_PI)),
    )
