"""Power-optimal (direct) current laws of a radial bearing (Meeker 1996, ch 7, ch 9, App
A.3-A.4): the direct-optimal law by KKT continuation (:mod:`magsus.inverse.direct`),
saturation onset and hard flux limits (:mod:`magsus.inverse.saturation`), smooth B-H
saturation (:mod:`magsus.inverse.smooth_saturation`), power and peak flux against the NSNS bias
linearization, and the real-time look-up table (:mod:`magsus.inverse.lookup`).

:func:`direct_analysis` is what ``magsus bearing --direct-optimal`` prints; the report's study
(:mod:`magsus.studies.direct`) adds the published comparisons and figures.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.direct import trace_rays
from magsus.inverse.direct_bias import slew_gain
from magsus.inverse.direct_problem import ray_directions
from magsus.inverse.hard_saturation import trace_hard
from magsus.inverse.lookup import build_table
from magsus.inverse.saturation import nsns_bias_law, saturation_onset
from magsus.inverse.smooth_saturation import trace_smooth
from magsus.reference.meeker1996 import SEC_9_2_SATURATION_FORCE
from magsus.results import Serializable, plain
from magsus.systems.radial_bearing.model import RadialBearing
from magsus.systems.radial_bearing.units import UnitScales, in_unit_form

#: The first-saturation force printed in section 9.2 (full back iron, c = 0.25), 0.713:
#: :data:`magsus.reference.meeker1996.SEC_9_2_SATURATION_FORCE`.
PRINTED_SATURATION_FORCE = SEC_9_2_SATURATION_FORCE


def bearing_setup(
    system: str | RadialBearing = "sym8",
    bias: float = 0.25,
    back_iron: float = 1.0,
    scheme: str = "NSNS",
) -> RadialBearing:
    """A non-dimensional radial bearing with the bias i_o and stator of the direct-optimal law
    (sections 9.1-9.2).

    Parameters
    ----------
    system : str or RadialBearing
        Built-in name, TOML file or bearing, in the non-dimensional App A form (mu0 = 1,
        area = turns = gap = 1 on every pole).
    bias : float
        Bias level c of ``i_o = c {1, -1, 1, -1, ...}`` (NSNS) or ``c {1, 1, -1, -1, ...}``
        (NNSS), non-dimensional current.
    back_iron : float
        Back-iron and journal width relative to the leg width (1 = "full back iron").
    """
    if not (np.isfinite(bias) and bias > 0):
        raise ConfigError(f"bias must be a positive number (got {bias})", param="bias")
    if not (np.isfinite(back_iron) and back_iron > 0):
        raise ConfigError(
            f"back_iron must be a positive number (got {back_iron})", param="back_iron"
        )
    bearing = system if isinstance(system, RadialBearing) else RadialBearing.load(system)
    bearing.require_unit_form("the direct-optimal law")
    return bearing.with_iron(back_iron, back_iron).with_bias(bias, scheme)


# ---------------------------------------------------------------------------------------------
# analyses
# ---------------------------------------------------------------------------------------------


def sector_symmetry(setup: RadialBearing):
    """Rotation symmetry of an NSNS-biased symmetric bearing: ``i[R f] = -P i[f]`` for a
    rotation by one pole pitch (P the cyclic shift of the coils), as ``(T, n)`` for
    :func:`magsus.inverse.lookup.build_table`, or None when the bearing is not symmetric."""
    n = setup.bias.size
    T = -np.roll(np.eye(n), 1, axis=0)
    d = np.diff(np.unwrap(setup.angles))
    if not np.allclose(d, 2 * np.pi / n, atol=1e-12):
        return None
    if np.abs(T @ setup.bias - setup.bias).max() > 1e-12:
        return None
    return T, n


def limit_label(setup: RadialBearing, row: int) -> str:
    """Name of row ``row`` of ``[C; -C]`` (C = distinct rows of V_s), e.g. "+pole 1"."""
    C = setup.limits
    r, sign = row % C.shape[0], 1.0 if row < C.shape[0] else -1.0
    Vs = setup.stator.Vs
    for lab, v in zip(setup.stator.labels, Vs):
        for sg in (1.0, -1.0):
            if np.allclose(sg * v, C[r], atol=1e-12):
                return ("+" if sign * sg > 0 else "-") + lab
    return f"row {row}"


def bias_law_currents(setup: RadialBearing, F: np.ndarray, zeta: float = 0.5) -> np.ndarray:
    """Currents of the standard NSNS bias linearization ``i = W [zeta; f/zeta]`` (eq. 6.12),
    zeta = 1/2 being the load-optimal level with full back iron (eq. 9.5)."""
    W = nsns_bias_law(setup.angles, setup.V)
    F = np.asarray(F, float)
    u = np.concatenate([np.full(F.shape[:-1] + (1,), zeta), F / zeta], axis=-1)
    return u @ W.T


def power_and_flux(
    setup: RadialBearing, s: np.ndarray, n_dir: int = 72, hard: bool = False, smooth: bool = False
) -> dict[str, Any]:
    """Resistive power i'i and peak stator flux versus |f| (Figs 9.6, 9.7, 9.13).

    For each force magnitude the minimum, mean and maximum over ``n_dir`` directions are
    returned for the direct-optimal law, the NSNS bias linearization (zeta = 1/2) and, with
    ``hard``, the direct law with hard flux limits; with ``smooth``, the extended formulation
    with the B-H curve of eq. 9.14 (its own flux, in units of b_sat).
    """
    D = ray_directions(n_dir)
    F = s[None, :, None] * D[:, None, :]
    laws = {}
    p = trace_rays(setup.M, setup.bias, D, s)
    if not p.ok:
        raise InfeasibleError(
            "direct-optimal continuation failed: "
            + next(m for st, m in zip(p.status, p.message) if st != "ok")
        )
    laws["direct"] = p.currents
    laws["bias_linearization"] = bias_law_currents(setup, F)
    if hard:
        C = setup.limits
        cur = []
        for d in D:
            hp = trace_hard(setup.M, setup.bias, C, d, s)
            if not hp.ok:
                raise InfeasibleError("hard-saturation continuation failed: " + hp.message)
            cur.append(hp.currents)
        laws["direct_hard"] = np.stack(cur)
    own_flux = {}
    if smooth:
        from magsus.inverse.saturating_bearing import SaturatingBearing

        Pb = SaturatingBearing(
            setup.angles, setup.bias, setup.back_iron_width, setup.back_iron_width
        )
        Y = []
        for d in D:
            sp = trace_smooth(Pb, s, d, diagnostics=False)
            if not sp.ok:
                raise InfeasibleError("smooth-saturation continuation failed: " + sp.message)
            Y.append(sp.y)
        Y = np.stack(Y)
        nn = setup.bias.size
        laws["direct_smooth"] = Y[..., :nn]
        own_flux["direct_smooth"] = np.abs(Y[..., nn : 4 * nn]).max(axis=-1)
    power, flux = {"force": s}, {"force": s}
    for name, I in laws.items():
        P = np.sum(I**2, axis=-1)
        B = own_flux[name] if name in own_flux else setup.stator.peak(I)
        power[name] = {"min": P.min(0), "mean": P.mean(0), "max": P.max(0)}
        flux[name] = {"min": B.min(0), "mean": B.mean(0), "max": B.max(0)}
    return {"power": power, "peak_flux": flux, "currents": laws, "directions": D}


def directions_with_poles(setup: RadialBearing, n_dir: int, max_factor: int = 4) -> int:
    """Smallest number of equally spaced directions ``m >= n_dir`` (at most
    ``max_factor * n_dir``) whose grid ``2 pi k / m`` contains every pole direction and every
    mid-pole direction of the bearing, or ``n_dir`` if there is none (irregular poles).

    The worst peak flux lies towards a pole (section 9.2), so a grid that misses the poles
    under-states it (sym8: 72 directions give 1.182 instead of 1.18402 at |f| = 1)."""
    ang = np.asarray(setup.angles, float)
    mid = ang + np.pi / ang.size
    targets = np.concatenate([ang, mid]) / (2 * np.pi)
    for m in range(int(n_dir), int(max_factor * n_dir) + 1):
        x = targets * m
        if np.all(np.abs(x - np.round(x)) < 1e-9):
            return m
    return int(n_dir)


def peak_flux_at_unit_force(setup: RadialBearing, n_dir: int = 720) -> float:
    """Worst peak stator flux ``b_max`` (units of b_sat) of the unsaturated direct law at
    |f| = 1 over ``n_dir`` directions (section 9.2; the b_max of the eq. 8.21 rule)."""
    p = trace_rays(setup.M, setup.bias, ray_directions(n_dir), [1.0])
    if not p.ok:
        raise InfeasibleError("direct-optimal continuation failed before |f| = 1")
    return float(setup.stator.peak(p.currents[:, -1]).max())


POWER_FLUX_COLUMNS = (
    "|f|",
    "power direct",
    "power direct+hard",
    "power direct+B-H",
    "power bias lin.",
    "peak b direct",
    "peak b direct+B-H",
    "peak b bias lin.",
)


def power_flux_rows(pf: dict, forces=(0.0, 0.25, 0.5, 0.75, 1.0)) -> tuple[tuple, ...]:
    """Rows of the report table "Power i'i ... and worst peak |b|" from
    :func:`power_and_flux` output (columns :data:`POWER_FLUX_COLUMNS`): mean power over the
    directions and worst peak |b| (units of b_sat) at the sampled forces nearest to
    ``forces``; None for a law that was not computed."""
    P, B = pf["power"], pf["peak_flux"]
    s = np.asarray(P["force"])

    def get(tab, law, stat, j):
        return float(tab[law][stat][j]) if law in tab else None

    rows = []
    for f in forces:
        j = int(np.argmin(np.abs(s - f)))
        rows.append(
            (
                float(s[j]),
                get(P, "direct", "mean", j),
                get(P, "direct_hard", "mean", j),
                get(P, "direct_smooth", "mean", j),
                get(P, "bias_linearization", "mean", j),
                get(B, "direct", "max", j),
                get(B, "direct_smooth", "max", j),
                get(B, "bias_linearization", "max", j),
            )
        )
    return tuple(rows)


def max_force_hard(
    setup: RadialBearing, n_dir: int = 72, s_search: float = 2.0, refine: bool = True
) -> dict[str, Any]:
    """Largest |f| per direction with every |b| <= 1 (the hard-limit path ends where the
    KKT system of eq. 9.23 becomes singular: the feasible set shrinks to a point).

    With ``refine`` the worst direction is located by a bounded Brent search between the
    neighbours of the worst sampled direction.

    Raises
    ------
    InfeasibleError
        If the continuation fails in some direction (status "failed", e.g. cycling active
        sets): its end is then not the maximum load and is not reported as one.
    """
    D = ray_directions(n_dir)
    C = setup.limits

    def reach(d):
        hp = trace_hard(setup.M, setup.bias, C, d, [s_search], h_max=0.1)
        if hp.ok:
            return float("inf")
        if hp.status != "singular":  # only a singular end marks the largest feasible |f|
            ang_d = float(np.degrees(np.arctan2(d[1], d[0])))
            raise InfeasibleError(
                f"hard-limit continuation failed in direction "
                f"{ang_d:.6g} deg ({hp.status}): {hp.message}"
            )
        return hp.s_reached

    out = np.array([reach(d) for d in D])
    ang = np.degrees(np.arctan2(D[:, 1], D[:, 0]))
    j = int(np.argmin(out))
    worst, wang = float(out[j]), float(ang[j])
    if refine and np.isfinite(worst):
        from scipy.optimize import minimize_scalar

        t0, dt = np.deg2rad(ang[j]), 2 * np.pi / n_dir
        r = minimize_scalar(
            lambda t: reach([np.cos(t), np.sin(t)]),
            bounds=(t0 - dt, t0 + dt),
            method="bounded",
            options={"xatol": 1e-7},
        )
        if r.fun < worst:
            worst, wang = float(r.fun), float(np.degrees(r.x))
    return {"angles_deg": ang, "force": out, "minimum": worst, "worst_angle_deg": wang}


def load_capacity_vs_bias(setup: RadialBearing, c_values, n_dir: int = 72, with_rule: bool = False):
    """First-saturation force of the unsaturated direct law versus bias level c (Fig 9.8).

    One continuation for the unit bias ``i_o / c_setup`` gives every level by the similarity
    of section 7.2.1: ``i[c i_o, f] = c i[i_o, f / c^2]``, so the flux is ``c`` times the
    reference flux at ``f / c^2``; the onset for level c is ``c^2 s*`` with ``s*`` the first
    reference force where ``peak = 1 / c``.  With ``with_rule`` also returns the eq. 8.21
    extrapolation ``(1 / b_max(|f| = 1))^2`` per level (the rule behind the printed 0.713).
    """
    c_values = np.asarray(c_values, float)
    unit = setup.bias / setup.bias_level
    D = ray_directions(n_dir)
    s_end = 2.0 / c_values.min() ** 2
    s = np.concatenate([np.linspace(0, 4, 401)[:-1], np.geomspace(4, s_end, 400)])
    p = trace_rays(setup.M, unit, D, s)
    if not p.ok:
        raise InfeasibleError("reference continuation failed for the bias sweep")
    peak = setup.stator.peak(p.currents)  # (m, p)
    out = np.full(c_values.size, np.nan)
    for q, c in enumerate(c_values):
        hit = peak >= 1.0 / c
        if hit[:, 0].any():
            out[q] = 0.0
            continue
        first = []
        for r in range(D.shape[0]):
            if not hit[r].any():
                continue
            j = int(np.argmax(hit[r]))
            a, b = peak[r, j - 1], peak[r, j]
            first.append(s[j - 1] + (1 / c - a) * (s[j] - s[j - 1]) / (b - a))
        out[q] = c**2 * min(first) if first else np.nan
    if not with_rule:
        return out
    rule = np.empty(c_values.size)
    for q, c in enumerate(c_values):  # flux at |f| = 1 for level c: c * peak(1/c^2)
        pk = np.array([np.interp(1.0 / c**2, s, peak[r]) for r in range(D.shape[0])])
        rule[q] = 1.0 / (c * pk.max()) ** 2
    return out, rule


@dataclass(frozen=True)
class DirectAnalysis(Serializable):
    """What ``magsus bearing --direct-optimal`` reports (see :func:`direct_analysis`).

    JSON (``to_dict``): the fields, ``back_iron`` as ``back_iron_width``, with ``units``.
    """

    system: str
    bias_vector: np.ndarray
    saturation: str
    back_iron: float
    saturation_force: dict[str, Any]
    max_force: dict[str, Any]
    power: dict[str, Any]
    peak_flux: dict[str, Any]
    table_error: dict[str, Any]
    slew_gain: dict[str, float]
    notes: tuple[str, ...] = field(default_factory=tuple)
    scales: UnitScales | None = None

    _json_rename = {"back_iron": "back_iron_width"}
    _json_exclude = ("scales",)
    _json_extra = ("units",)

    @property
    def units(self) -> str:
        """The direct-optimal law works in the non-dimensional form of App A (an SI bearing
        is converted, and its SI values are under ``si``)."""
        return "non-dimensional (App A)"

    @property
    def si(self) -> dict[str, Any] | None:
        """The SI values of an SI bearing: bias currents (A), first saturating force and
        largest force (N, worst direction), power i'i (A^2) and peak flux (T) versus force,
        with the scales used (None for a non-dimensional bearing)."""
        sc = self.scales
        if sc is None:
            return None
        F, current, b = sc.force_N, sc.current_A, sc.flux_T
        return {
            "scales": sc.to_dict(),
            "bias_currents_A": self.bias_vector * current,
            "saturation_force_N": self.saturation_force["minimum"] * F,
            "max_force_N": self.max_force["minimum"] * F,
            "force_N": np.asarray(self.power["force"]) * F,
            "power_A2": {
                k: {s: np.asarray(v[s]) * current**2 for s in ("min", "mean", "max")}
                for k, v in self.power.items()
                if isinstance(v, dict)
            },
            "peak_flux_T": {
                k: {s: np.asarray(v[s]) * b for s in ("min", "mean", "max")}
                for k, v in self.peak_flux.items()
                if isinstance(v, dict)
            },
        }

    def to_dict(self) -> dict[str, Any]:
        out = super().to_dict()
        if self.scales is not None:  # SI bearings only: the non-dimensional JSON stays
            out["si"] = plain(self.si)
        return out


def direct_analysis(
    system: str | RadialBearing = "sym8",
    bias: float = 0.25,
    saturation: str = "hard",
    back_iron: float = 1.0,
    n_dir: int = 72,
    s_max: float = 1.0,
    n_samples: int = 11,
    table_check: int = 100,
    progress=None,
    b_sat: float | None = None,
) -> DirectAnalysis:
    """Direct-optimal current law of a radial bearing, with the numbers a designer needs.

    Parameters
    ----------
    system : str or RadialBearing
        A radial bearing (default the built-in ``sym8`` of App A). An SI bearing (equal gaps
        and turns) is converted to the non-dimensional form (:mod:`.units`) with ``b_sat``,
        and the result carries its SI values too (``si``).
    bias : float
        Bias level c (i_o = c NSNS) in units of g_o b_sat/(mu0 N), default 0.25 as in
        sections 9.2 and 9.4.
    b_sat : float, optional
        Saturation flux density of an SI bearing, T (default: its file's
        ``[operating_point] b_sat``).
    saturation : {"hard", "none", "smooth"}
        "hard": flux limits |V_s i| <= 1 (section 9.4); "none": the unsaturated law of eq. 7.2;
        "smooth": the extended formulation of section 9.3 with the silicon-iron B-H curve of
        eq. 9.14 in every section (:class:`magsus.inverse.smooth_saturation.SaturatingBearing`,
        illustrative iron lengths; flux in units of b_sat = 1.65 T).
    back_iron : float
        Back-iron and journal width relative to the legs (1 = full back iron).
    n_dir : int
        Force directions sampled (for the power and peak flux rounded up by
        :func:`directions_with_poles` so that the pole directions are sampled; the number
        used is ``power["n_directions"]``).
    s_max : float
        Largest force magnitude of the power / flux samples and of the look-up table.
    """
    if saturation not in ("hard", "none", "smooth"):
        raise ConfigError(
            f"saturation must be hard, smooth or none (got {saturation!r})", param="saturation"
        )
    if not (s_max > 0 and np.isfinite(s_max)):
        raise ConfigError("s_max must be positive")
    say = progress or (lambda msg: None)
    bearing = system if isinstance(system, RadialBearing) else RadialBearing.load(system)
    nd, scales = in_unit_form(bearing, b_sat, "the direct-optimal law")
    setup = bearing_setup(nd, bias, back_iron)
    system = bearing.name
    say("direct law: saturation onset")
    on = saturation_onset(setup.M, setup.bias, setup.stator.Vs, n_dir=n_dir)
    sat = {
        "angles_deg": np.degrees(np.arctan2(on.directions[:, 1], on.directions[:, 0])),
        "force": on.force,
        "minimum": on.worst_force,
        "worst_angle_deg": on.info["worst_angle_deg"],
        "section": [setup.stator.labels[r] if r >= 0 else None for r in on.section],
    }
    hard = saturation == "hard"
    if saturation == "smooth":
        return _smooth_analysis(setup, on, sat, n_dir, s_max, n_samples, table_check, say, scales)
    if hard:
        say("direct law: maximum load with hard flux limits")
        mf = max_force_hard(setup, n_dir)
        mf["definition"] = "largest |f| with |b| <= 1 in every section (hard limits)"
    else:
        mf = {
            "angles_deg": sat["angles_deg"],
            "force": on.force,
            "minimum": on.worst_force,
            "worst_angle_deg": sat["worst_angle_deg"],
            "definition": "first |f| at which the unsaturated law reaches b_sat",
        }
    say("direct law: power and peak flux")
    s = np.linspace(0, s_max, n_samples)
    n_pf = directions_with_poles(setup, n_dir)
    pf = power_and_flux(setup, s, n_pf, hard=hard)
    say("direct law: look-up table")
    sym = sector_symmetry(setup)
    n_th = 720 if hard and sym is not None else (144 if hard else 360)
    t = build_table(
        setup.M,
        setup.bias,
        s_max,
        n_s=201 if hard else 101,
        n_theta=n_th,
        C=setup.limits if hard else None,
        n_check=table_check,
        symmetry=sym,
    )
    err = dict(t.error, n_s=int(t.s.size), n_theta=int(t.angles[0].size), s_max=s_max)
    # the number of directions actually sampled (n_dir rounded up to put the poles on the
    # grid, see directions_with_poles)
    pf["power"]["n_directions"] = pf["peak_flux"]["n_directions"] = n_pf
    return DirectAnalysis(
        system,
        setup.bias,
        saturation,
        back_iron,
        sat,
        mf,
        pf["power"],
        pf["peak_flux"],
        err,
        _gains(setup),
        _printed_note(setup, on),
        scales,
    )


def _printed_note(setup, on) -> tuple[str, ...]:
    """The section 9.2 comparison, for the case the dissertation printed."""
    if not (
        setup.name in ("sym8", "bearing-sym8")
        and setup.bias_level == 0.25
        and setup.back_iron_width == 1.0
    ):
        return ()
    return (
        f"section 9.2 prints {PRINTED_SATURATION_FORCE} for this case; the first |f| "
        f"reaching b_sat is {on.worst_force:.6f} (the printed value is the eq. 8.21 rule "
        "(b_sat / b_max at |f| = 1)^2, see docs/direct.md)",
    )


def _gains(setup):
    nsns = setup.bias / np.linalg.norm(setup.bias)
    n = nsns.size
    nnss = np.where((np.arange(n) // 2) % 2 == 0, 1.0, -1.0) / np.sqrt(n)
    return {"NSNS": slew_gain(setup.M, nsns), "NNSS": slew_gain(setup.M, nnss)}


def _smooth_analysis(setup, on, sat, n_dir, s_max, n_samples, table_check, say, scales=None):
    """direct_analysis for --saturation smooth (extended formulation, section 9.3)."""
    from magsus.inverse.lookup import ForceTable, table_error
    from magsus.inverse.saturating_bearing import SaturatingBearing

    P = SaturatingBearing(setup.angles, setup.bias, setup.back_iron_width, setup.back_iron_width)
    say("direct law: smooth saturation (extended formulation)")
    n_s = 26
    s = np.linspace(0, s_max, n_s)
    D = ray_directions(n_dir)
    Y, reached = [], []
    for d in D:
        sp = trace_smooth(P, s, d, diagnostics=False)
        Y.append(sp.y)
        last = np.flatnonzero(np.isfinite(sp.y[:, 0]))[-1]
        reached.append(float(sp.f[last]))
    Y = np.stack(Y)  # (m, p, 7n)
    n = setup.bias.size
    I = Y[..., :n]
    B = np.abs(Y[..., n : 4 * n]).max(axis=-1)
    if not all(r >= s_max for r in reached):
        raise InfeasibleError(
            "smooth-saturation continuation stopped before |f| = "
            f"{s_max} in some direction (min {min(reached):.4g})"
        )
    mf = {
        "angles_deg": sat["angles_deg"],
        "force": np.array(reached),
        "minimum": float(min(reached)),
        "definition": f"|f| reached by the smooth-saturation continuation (searched up to {s_max})",
    }
    idx = np.linspace(0, n_s - 1, min(n_samples, n_s)).round().astype(int)
    F = s[None, :, None] * D[:, None, :]
    lin = trace_rays(setup.M, setup.bias, D, s).currents
    bl = bias_law_currents(setup, F)
    power, flux = {"force": s[idx]}, {"force": s[idx]}
    for name, cur, pk in (
        ("direct_smooth", I, B),
        ("direct", lin, setup.stator.peak(lin)),
        ("bias_linearization", bl, setup.stator.peak(bl)),
    ):
        P2 = np.sum(cur**2, axis=-1)[:, idx]
        pk = pk[:, idx]
        power[name] = {"min": P2.min(0), "mean": P2.mean(0), "max": P2.max(0)}
        flux[name] = {"min": pk.min(0), "mean": pk.mean(0), "max": pk.max(0)}
    say("direct law: smooth-saturation look-up table")
    table = ForceTable(
        s, (2 * np.pi * np.arange(n_dir) / n_dir,), I, setup.bias.copy(), saturation="smooth"
    )
    err = table_error(table, setup.M, setup.bias, n_check=max(1, table_check // 10), smooth=P)
    err = dict(err, n_s=n_s, n_theta=n_dir, s_max=s_max)
    notes = (
        "smooth saturation: silicon-iron B-H curve of eq. 9.14 in every pole, back-iron "
        "and journal section (b_sat = 1.65 T, iron lengths 75/60/40 g_o, illustrative); "
        "peak_flux is the nonlinear model's own flux in units of b_sat",
    ) + _printed_note(setup, on)
    return DirectAnalysis(
        setup.name,
        setup.bias,
        "smooth",
        setup.back_iron_width,
        sat,
        mf,
        power,
        flux,
        err,
        _gains(setup),
        notes,
        scales,
    )
