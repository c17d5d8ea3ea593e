"""Study: power-optimal (direct) current laws (Meeker 1996, ch 7, ch 9, App A.3-A.4).

:func:`direct_analysis` wires the stages for one non-dimensional radial bearing (App A form):
M_j and V from :mod:`magsus.actuators.circuit`, the stator flux map V_s from
:mod:`magsus.actuators.stator`, the direct-optimal law by KKT continuation (:mod:`magsus.inverse.direct`),
saturation onset and hard flux limits (:mod:`magsus.inverse.saturation`) and the look-up table
(:mod:`magsus.inverse.lookup`).  The ``magsus bearing --direct-optimal`` mode and the report
section call it.  :func:`report_section` adds the published comparisons and the figures
(Figs 7.2, 9.4, 9.6-9.8, 9.11-9.13).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.direct import one_dof_exact, ray_directions, slew_gain, trace_rays
from magsus.inverse.lookup import build_table
from magsus.inverse.saturation import (nsns_bias_law, saturation_onset, saturation_onset_slsqp,
                                  trace_hard)
from magsus.inverse.smooth_saturation import HorseshoePair, bh_linear, trace_smooth

REPORT_ORDER = 35
REPORT_TITLE = "Power-optimal current laws (Meeker 1996, ch 7, 9)"

PRINTED_SATURATION_FORCE = 0.713      # section 9.2, full back iron, c = 0.25

# Directions of the power / peak-flux table and figure (Figs 9.6, 9.7, 9.13).  A multiple of
# 16, so that the grid contains the eight pole directions (22.5 + 45 k deg of the App A
# bearing), where the worst peak flux lies, and the eight mid-pole directions: with 36
# directions (10 deg steps) the table showed 1.182 instead of b_max = 1.18402 for the direct
# law and 0.9995 instead of 1 for the bias linearization at |f| = 1.
POWER_FLUX_DIRECTIONS = 48


# ---------------------------------------------------------------------------------------------
# set-up
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class BearingSetup:
    """A non-dimensional radial bearing ready for the direct-optimal law.

    Attributes
    ----------
    name : str
    M : (2, n, n) array      force matrices (eq. 3.14, App A)
    V : (n, n) array         gap flux density per current (eq. 3.9)
    angles : (n,) array      pole angles, rad
    bias : (n,) array        i_o = c * NSNS (section 9.2)
    stator : StatorFluxMap   V_s of eq. 8.16 with the given back-iron / journal width
    """

    name: str
    M: np.ndarray
    V: np.ndarray
    angles: np.ndarray
    bias: np.ndarray
    stator: Any
    bias_level: float
    back_iron: float

    @property
    def limits(self) -> np.ndarray:
        """Distinct flux rows of V_s (rows equal up to sign removed) for the hard limits."""
        return self.stator.unique_rows()


def bearing_setup(system: str = "sym8", bias: float = 0.25, back_iron: float = 1.0,
                  scheme: str = "NSNS") -> BearingSetup:
    """Load a non-dimensional radial bearing and build i_o and V_s (sections 9.1-9.2).

    Parameters
    ----------
    system : str
        Built-in name or TOML file (must be in the non-dimensional App A form, mu0 = 1).
    bias : float
        Bias level c of ``i_o = c {1, -1, 1, -1, ...}`` (NSNS) or ``c {1, 1, -1, -1, ...}``
        (NNSS), non-dimensional current.
    back_iron : float
        Back-iron and journal width relative to the leg width (1 = "full back iron").
    """
    from magsus.actuators.circuit import load_actuator
    from magsus.actuators.stator import stator_flux_map
    from magsus.studies.actuators import resolve_system

    if not (np.isfinite(bias) and bias > 0):
        raise ConfigError(f"--bias must be a positive number (got {bias})")
    if not (np.isfinite(back_iron) and back_iron > 0):
        raise ConfigError(f"back-iron width must be positive (got {back_iron})")
    circuit, _ = load_actuator(resolve_system(system))
    if circuit.mu0 != 1.0:
        raise ConfigError(f"{system}: the direct-optimal mode works in the non-dimensional "
                          "form of App A (b_sat = 1); give the system with units = "
                          "\"nondimensional\"")
    if circuit.k != 2 or circuit.angles_deg is None:
        raise ConfigError(f"{system}: the direct-optimal mode needs a radial bearing "
                          "(2 force directions, pole angles)")
    n = circuit.n
    if n % 2 or n < 6:
        raise ConfigError(f"{system}: NSNS/NNSS biasing needs an even number of poles >= 6 "
                          f"(got {n})")
    j = np.arange(n)
    if scheme.upper() == "NSNS":
        pattern = (-1.0) ** j
    elif scheme.upper() == "NNSS":
        pattern = np.where((j // 2) % 2 == 0, 1.0, -1.0)
    else:
        raise ConfigError(f"bias scheme must be NSNS or NNSS (got {scheme!r})")
    M = circuit.M()
    io = bias * pattern
    with np.errstate(over="ignore", invalid="ignore"):  # a huge bias: reported below
        f0 = np.abs(np.einsum("a,jab,b->j", io, M, io)).max()
        scale = np.float64(max(1.0, bias)) ** 2
    if f0 > 1e-9 * scale:
        raise InfeasibleError(f"{system}: the {scheme} bias produces a force ({f0:.3g}); "
                              "the bearing is not symmetric enough for this bias scheme")
    V = circuit.V()
    st = stator_flux_map(V, back_iron, back_iron)
    with np.errstate(over="ignore", invalid="ignore"):
        b0 = float(np.max(np.abs(st.Vs @ io)))
    if not b0 < 1.0:  # flux in units of b_sat (App A): no force is left before saturation
        raise InfeasibleError(f"the bias currents alone already saturate the stator "
                              f"(|V_s i_o| = {b0:.3g} >= b_sat = 1 with bias {bias:g} and "
                              f"back-iron width {back_iron:g}): choose a smaller --bias or "
                              "a wider back iron")
    return BearingSetup(system, M, V, np.deg2rad(np.asarray(circuit.angles_deg)), io, st,
                        float(bias), float(back_iron))


# ---------------------------------------------------------------------------------------------
# analyses
# ---------------------------------------------------------------------------------------------

def sector_symmetry(setup: BearingSetup):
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


def limit_label(setup: BearingSetup, row: int) -> str:
    """Name of row ``row`` of ``[C; -C]`` (C = distinct rows of V_s), e.g. "+pole 1"."""
    C = setup.limits
    r, sign = row % C.shape[0], 1.0 if row < C.shape[0] else -1.0
    Vs = setup.stator.Vs
    for lab, v in zip(setup.stator.labels, Vs):
        for sg in (1.0, -1.0):
            if np.allclose(sg * v, C[r], atol=1e-12):
                return ("+" if sign * sg > 0 else "-") + lab
    return f"row {row}"


def bias_law_currents(setup: BearingSetup, F: np.ndarray, zeta: float = 0.5) -> np.ndarray:
    """Currents of the standard NSNS bias linearization ``i = W [zeta; f/zeta]`` (eq. 6.12),
    zeta = 1/2 being the load-optimal level with full back iron (eq. 9.5)."""
    W = nsns_bias_law(setup.angles, setup.V)
    F = np.asarray(F, float)
    u = np.concatenate([np.full(F.shape[:-1] + (1,), zeta), F / zeta], axis=-1)
    return u @ W.T


def power_and_flux(setup: BearingSetup, s: np.ndarray, n_dir: int = 72,
                   hard: bool = False, smooth: bool = False) -> dict[str, Any]:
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
        raise InfeasibleError("direct-optimal continuation failed: " + next(
            m for st, m in zip(p.status, p.message) if st != "ok"))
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
        from magsus.inverse.smooth_saturation import SaturatingBearing

        Pb = SaturatingBearing(setup.angles, setup.bias, setup.back_iron, setup.back_iron)
        Y = []
        for d in D:
            sp = trace_smooth(Pb, s, d, diagnostics=False)
            if not sp.ok:
                raise InfeasibleError("smooth-saturation continuation failed: " + sp.message)
            Y.append(sp.y)
        Y = np.stack(Y)
        nn = setup.bias.size
        laws["direct_smooth"] = Y[..., :nn]
        own_flux["direct_smooth"] = np.abs(Y[..., nn:4 * nn]).max(axis=-1)
    power, flux = {"force": s}, {"force": s}
    for name, I in laws.items():
        P = np.sum(I**2, axis=-1)
        B = own_flux[name] if name in own_flux else setup.stator.peak(I)
        power[name] = {"min": P.min(0), "mean": P.mean(0), "max": P.max(0)}
        flux[name] = {"min": B.min(0), "mean": B.mean(0), "max": B.max(0)}
    return {"power": power, "peak_flux": flux, "currents": laws, "directions": D}


def directions_with_poles(setup: BearingSetup, n_dir: int, max_factor: int = 4) -> int:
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


def peak_flux_at_unit_force(setup: BearingSetup, n_dir: int = 720) -> float:
    """Worst peak stator flux ``b_max`` (units of b_sat) of the unsaturated direct law at
    |f| = 1 over ``n_dir`` directions (section 9.2; the b_max of the eq. 8.21 rule)."""
    p = trace_rays(setup.M, setup.bias, ray_directions(n_dir), [1.0])
    if not p.ok:
        raise InfeasibleError("direct-optimal continuation failed before |f| = 1")
    return float(setup.stator.peak(p.currents[:, -1]).max())


POWER_FLUX_COLUMNS = ("|f|", "power direct", "power direct+hard", "power direct+B-H",
                      "power bias lin.", "peak b direct", "peak b direct+B-H",
                      "peak b bias lin.")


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
        rows.append((float(s[j]),
                     get(P, "direct", "mean", j), get(P, "direct_hard", "mean", j),
                     get(P, "direct_smooth", "mean", j),
                     get(P, "bias_linearization", "mean", j),
                     get(B, "direct", "max", j), get(B, "direct_smooth", "max", j),
                     get(B, "bias_linearization", "max", j)))
    return tuple(rows)


def max_force_hard(setup: BearingSetup, n_dir: int = 72, s_search: float = 2.0,
                   refine: bool = True) -> dict[str, Any]:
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
        if hp.status != "singular":     # only a singular end marks the largest feasible |f|
            ang_d = float(np.degrees(np.arctan2(d[1], d[0])))
            raise InfeasibleError(f"hard-limit continuation failed in direction "
                                  f"{ang_d:.6g} deg ({hp.status}): {hp.message}")
        return hp.s_reached

    out = np.array([reach(d) for d in D])
    ang = np.degrees(np.arctan2(D[:, 1], D[:, 0]))
    j = int(np.argmin(out))
    worst, wang = float(out[j]), float(ang[j])
    if refine and np.isfinite(worst):
        from scipy.optimize import minimize_scalar

        t0, dt = np.deg2rad(ang[j]), 2 * np.pi / n_dir
        r = minimize_scalar(lambda t: reach([np.cos(t), np.sin(t)]),
                            bounds=(t0 - dt, t0 + dt), method="bounded",
                            options={"xatol": 1e-7})
        if r.fun < worst:
            worst, wang = float(r.fun), float(np.degrees(r.x))
    return {"angles_deg": ang, "force": out, "minimum": worst, "worst_angle_deg": wang}


def load_capacity_vs_bias(setup: BearingSetup, c_values, n_dir: int = 72,
                          with_rule: bool = False):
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
    peak = setup.stator.peak(p.currents)                   # (m, p)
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
    for q, c in enumerate(c_values):            # flux at |f| = 1 for level c: c * peak(1/c^2)
        pk = np.array([np.interp(1.0 / c**2, s, peak[r]) for r in range(D.shape[0])])
        rule[q] = 1.0 / (c * pk.max()) ** 2
    return out, rule


@dataclass(frozen=True)
class DirectAnalysis:
    """What ``magsus bearing --direct-optimal`` reports (see :func:`direct_analysis`)."""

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

    def to_dict(self) -> dict[str, Any]:
        return {"system": self.system, "units": "non-dimensional (App A)",
                "bias_vector": self.bias_vector, "saturation": self.saturation,
                "back_iron_width": self.back_iron,
                "saturation_force": self.saturation_force, "max_force": self.max_force,
                "power": self.power, "peak_flux": self.peak_flux,
                "table_error": self.table_error, "slew_gain": self.slew_gain,
                "notes": list(self.notes)}


def direct_analysis(system: str = "sym8", bias: float = 0.25, saturation: str = "hard",
                    back_iron: float = 1.0, n_dir: int = 72, s_max: float = 1.0,
                    n_samples: int = 11, table_check: int = 100,
                    progress=None) -> DirectAnalysis:
    """Direct-optimal current law of a radial bearing, with the numbers a designer needs.

    Parameters
    ----------
    system : str
        Non-dimensional radial bearing (default the built-in ``sym8`` of App A).
    bias : float
        Bias level c (i_o = c NSNS), default 0.25 as in sections 9.2 and 9.4.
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
        raise ConfigError(f"--saturation must be hard, smooth or none (got {saturation!r})")
    if not (s_max > 0 and np.isfinite(s_max)):
        raise ConfigError("s_max must be positive")
    say = progress or (lambda msg: None)
    setup = bearing_setup(system, bias, back_iron)
    say("direct law: saturation onset")
    on = saturation_onset(setup.M, setup.bias, setup.stator.Vs, n_dir=n_dir)
    sat = {"angles_deg": np.degrees(np.arctan2(on.directions[:, 1], on.directions[:, 0])),
           "force": on.force, "minimum": on.worst_force,
           "worst_angle_deg": on.info["worst_angle_deg"],
           "section": [setup.stator.labels[r] if r >= 0 else None for r in on.section]}
    hard = saturation == "hard"
    if saturation == "smooth":
        return _smooth_analysis(setup, on, sat, n_dir, s_max, n_samples, table_check, say)
    if hard:
        say("direct law: maximum load with hard flux limits")
        mf = max_force_hard(setup, n_dir)
        mf["definition"] = "largest |f| with |b| <= 1 in every section (hard limits)"
    else:
        mf = {"angles_deg": sat["angles_deg"], "force": on.force, "minimum": on.worst_force,
              "worst_angle_deg": sat["worst_angle_deg"],
              "definition": "first |f| at which the unsaturated law reaches b_sat"}
    say("direct law: power and peak flux")
    s = np.linspace(0, s_max, n_samples)
    n_pf = directions_with_poles(setup, n_dir)
    pf = power_and_flux(setup, s, n_pf, hard=hard)
    say("direct law: look-up table")
    sym = sector_symmetry(setup)
    n_th = 720 if hard and sym is not None else (144 if hard else 360)
    t = build_table(setup.M, setup.bias, s_max, n_s=201 if hard else 101, n_theta=n_th,
                    C=setup.limits if hard else None, n_check=table_check, symmetry=sym)
    err = dict(t.error, n_s=int(t.s.size), n_theta=int(t.angles[0].size), s_max=s_max)
    # the number of directions actually sampled (n_dir rounded up to put the poles on the
    # grid, see directions_with_poles)
    pf["power"]["n_directions"] = pf["peak_flux"]["n_directions"] = n_pf
    return DirectAnalysis(system, setup.bias, saturation, back_iron, sat, mf,
                          pf["power"], pf["peak_flux"], err, _gains(setup),
                          _printed_note(setup, on))


def _printed_note(setup, on) -> tuple[str, ...]:
    """The section 9.2 comparison, for the case the dissertation printed."""
    if not (setup.name == "sym8" and setup.bias_level == 0.25 and setup.back_iron == 1.0):
        return ()
    return (f"section 9.2 prints {PRINTED_SATURATION_FORCE} for this case; the first |f| "
            f"reaching b_sat is {on.worst_force:.6f} (the printed value is the eq. 8.21 rule "
            "(b_sat / b_max at |f| = 1)^2, see docs/direct.md)",)


def _gains(setup):
    nsns = setup.bias / np.linalg.norm(setup.bias)
    n = nsns.size
    nnss = np.where((np.arange(n) // 2) % 2 == 0, 1.0, -1.0) / np.sqrt(n)
    return {"NSNS": slew_gain(setup.M, nsns), "NNSS": slew_gain(setup.M, nnss)}


def _smooth_analysis(setup, on, sat, n_dir, s_max, n_samples, table_check, say):
    """direct_analysis for --saturation smooth (extended formulation, section 9.3)."""
    from magsus.inverse.lookup import ForceTable, table_error
    from magsus.inverse.smooth_saturation import SaturatingBearing

    P = SaturatingBearing(setup.angles, setup.bias, setup.back_iron, setup.back_iron)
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
    Y = np.stack(Y)                                        # (m, p, 7n)
    n = setup.bias.size
    I = Y[..., :n]
    B = np.abs(Y[..., n:4 * n]).max(axis=-1)
    if not all(r >= s_max for r in reached):
        raise InfeasibleError("smooth-saturation continuation stopped before |f| = "
                              f"{s_max} in some direction (min {min(reached):.4g})")
    mf = {"angles_deg": sat["angles_deg"], "force": np.array(reached),
          "minimum": float(min(reached)),
          "definition": f"|f| reached by the smooth-saturation continuation (searched up to "
                        f"{s_max})"}
    idx = np.linspace(0, n_s - 1, min(n_samples, n_s)).round().astype(int)
    F = s[None, :, None] * D[:, None, :]
    lin = trace_rays(setup.M, setup.bias, D, s).currents
    bl = bias_law_currents(setup, F)
    power, flux = {"force": s[idx]}, {"force": s[idx]}
    for name, cur, pk in (("direct_smooth", I, B),
                          ("direct", lin, setup.stator.peak(lin)),
                          ("bias_linearization", bl, setup.stator.peak(bl))):
        P2 = np.sum(cur**2, axis=-1)[:, idx]
        pk = pk[:, idx]
        power[name] = {"min": P2.min(0), "mean": P2.mean(0), "max": P2.max(0)}
        flux[name] = {"min": pk.min(0), "mean": pk.mean(0), "max": pk.max(0)}
    say("direct law: smooth-saturation look-up table")
    table = ForceTable(s, (2 * np.pi * np.arange(n_dir) / n_dir,), I, setup.bias.copy(),
                       saturation="smooth")
    err = table_error(table, setup.M, setup.bias, n_check=max(1, table_check // 10),
                      smooth=P)
    err = dict(err, n_s=n_s, n_theta=n_dir, s_max=s_max)
    notes = ("smooth saturation: silicon-iron B-H curve of eq. 9.14 in every pole, back-iron "
             "and journal section (b_sat = 1.65 T, iron lengths 75/60/40 g_o, illustrative); "
             "peak_flux is the nonlinear model's own flux in units of b_sat",
             ) + _printed_note(setup, on)
    return DirectAnalysis(setup.name, setup.bias, "smooth", setup.back_iron, sat, mf, power,
                          flux, err, _gains(setup), notes)


# ---------------------------------------------------------------------------------------------
# figures
# ---------------------------------------------------------------------------------------------

def figure_one_dof(figdir: Path) -> str:
    """Fig 7.2: i1 versus f for the bias levels of section 7.2, with eq. 1.9."""
    from magsus.plotting import new_figure, save

    fig, ax = new_figure()
    f = np.linspace(-1, 1, 401)
    for c in (0.5, 0.375, 0.25, 0.125, 0.05):
        p = trace_rays(np.diag([1.0, -1.0])[None], [c, c], [[1.0], [-1.0]],
                       np.linspace(0, 1, 201))
        ff = np.concatenate([-p.s[::-1], p.s[1:]])
        ii = np.concatenate([p.currents[1, ::-1, 0], p.currents[0, 1:, 0]])
        ax.plot(ff, ii, label=f"c = {c}")
    ax.plot(f, np.sqrt(np.clip(f, 0, None)), "k--", lw=1, label="eq. 1.9 (power only)")
    ax.set_xlabel("force f (non-dimensional)")
    ax.set_ylabel("current i1, non-dimensional (f = i1^2 - i2^2)")
    ax.set_title("1-dof direct optimal law (Fig 7.2)")
    ax.legend(fontsize=8, title="bias level c (i_o = c, c)", title_fontsize=8)
    return save(fig, Path(figdir) / "direct_1dof.png")


def figure_coil_surface(figdir: Path, setup: BearingSetup, currents: np.ndarray,
                        D: np.ndarray, s: np.ndarray, name: str, title: str,
                        hard: bool = False, events=()) -> str:
    """Coil-1 current over (f1, f2) on a polar grid (Figs 9.4, 9.12): a 3-D surface and a
    filled contour map with a colour bar (non-dimensional units of App A, b_sat = 1).

    On the map the pole directions are drawn dotted. Unsaturated law: the dashed line is
    where the peak stator flux reaches b_sat; with ``hard`` limits the hatched region is where
    a flux limit |b| = 1 is active (the kinks of the surface are on its boundary), and
    ``events`` ``[(direction, (s, "add" | "drop", row)), ...]`` of
    :func:`magsus.inverse.saturation.trace_hard` are marked where they were located.
    """
    from magsus.plotting import new_figure, save

    fig, (a3, a2) = new_figure(1, 2, size=(11.0, 5.2), width_ratios=(1.15, 1.0))
    a3.remove()
    a3 = fig.add_subplot(1, 2, 1, projection="3d")
    X = s[None, :] * D[:, :1]
    Y = s[None, :] * D[:, 1:]
    Z = currents[..., 0]
    B = setup.stator.peak(currents)
    X, Y, Z, B = (np.vstack([A, A[:1]]) for A in (X, Y, Z, B))
    lo, hi = float(np.nanmin(Z)), float(np.nanmax(Z))
    a3.plot_surface(X, Y, Z, cmap="viridis", vmin=lo, vmax=hi, linewidth=0.15,
                    edgecolor="k", alpha=0.95, rcount=200, ccount=200)
    a3.set_xlabel("f1")
    a3.set_ylabel("f2")
    a3.set_zlabel("i1")
    a3.set_xticks([-1, 0, 1])
    a3.set_yticks([-1, 0, 1])
    a3.tick_params(labelsize=8)
    a3.view_init(elev=28, azim=-60)
    a3.set_box_aspect(None, zoom=0.9)
    a3.set_title(title, fontsize=10)
    from matplotlib.ticker import MaxNLocator

    levels = MaxNLocator(20).tick_values(lo, hi)
    cf = a2.contourf(X, Y, Z, levels=levels, cmap="viridis", extend="both")
    a2.contour(X, Y, Z, levels=levels[::2], colors="k", linewidths=0.3)
    fig.colorbar(cf, ax=a2, label="i1, non-dimensional current (App A; bias i_o1 = "
                 f"{setup.bias[0]:g})")
    rmax = float(s.max())
    for ang in setup.angles:
        a2.plot([0, rmax * np.cos(ang)], [0, rmax * np.sin(ang)], ":", color="w", lw=0.8)
    a2.plot(rmax * np.cos(setup.angles[0]), rmax * np.sin(setup.angles[0]), "wo", ms=4)
    a2.annotate("pole 1", (rmax * np.cos(setup.angles[0]), rmax * np.sin(setup.angles[0])),
                xytext=(4, 4), textcoords="offset points", fontsize=8)
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [Line2D([], [], ls=":", color="0.4", label="pole directions")]
    if hard:
        act = np.where(B >= 1 - 1e-7, 1.0, 0.0)
        a2.contourf(X, Y, act, levels=[0.5, 1.5], colors="none", hatches=["////"])
        a2.contour(X, Y, act, levels=[0.5], colors="r", linewidths=0.8)
        handles.append(Patch(facecolor="none", edgecolor="r", hatch="////",
                             label="a flux limit |b| = 1 active"))
        for kind, mk in (("add", "o"), ("drop", "s")):
            pts = np.array([e[0] * np.asarray(d) for d, e in events if e[1] == kind])
            if pts.size:
                a2.plot(pts[:, 0], pts[:, 1], mk, ms=2.2, color="r", mfc="w", mew=0.6)
                handles.append(Line2D([], [], ls="", marker=mk, ms=3, color="r", mfc="w",
                                      label=f"limit {'picked up' if kind == 'add' else 'dropped'}"
                                      " (located event)"))
    elif np.nanmax(B) >= 1:
        a2.contour(X, Y, B, levels=[1.0], colors="r", linewidths=1.0, linestyles="--")
        handles.append(Line2D([], [], ls="--", color="r", label="peak |b| = b_sat"))
    a2.legend(handles=handles, fontsize=7, loc="lower left", framealpha=0.85)
    a2.set_aspect("equal")
    a2.set_xticks([-1, 0, 1])
    a2.set_yticks([-1, 0, 1])
    a2.set_xlabel("f1, non-dimensional force (App A)")
    a2.set_ylabel("f2")
    a2.set_title("coil-1 current over the force plane", fontsize=10)
    return save(fig, Path(figdir) / name)


def figure_power_flux(figdir: Path, pf: dict) -> str:
    """Power (Figs 9.6, 9.7, 9.13) and peak flux versus |f| for the three laws."""
    from magsus.plotting import new_figure, save

    fig, (a1, a2) = new_figure(1, 2, size=(10, 4.2))
    s = pf["power"]["force"]
    style = {"direct": ("C0", "direct optimal (eq. 7.2)"),
             "bias_linearization": ("C3", "NSNS bias linearization, zeta = 1/2"),
             "direct_hard": ("C2", "direct optimal, hard limits (9.4)"),
             "direct_smooth": ("C1", "direct optimal, B-H curve eq. 9.14 (9.3)")}
    for key, (col, lab) in style.items():
        if key not in pf["power"]:
            continue
        P, B = pf["power"][key], pf["peak_flux"][key]
        a1.fill_between(s, P["min"], P["max"], color=col, alpha=0.2)
        a1.plot(s, P["mean"], color=col, label=lab)
        a2.fill_between(s, B["min"], B["max"], color=col, alpha=0.2)
        a2.plot(s, B["max"], color=col, label=lab)
    a2.axhline(1.0, color="k", lw=0.8, ls="--", label="b_sat")
    a1.set_xlabel("|f|, non-dimensional force (App A)")
    a1.set_ylabel("resistive power i'i (line: mean, band: min-max over directions)",
                  fontsize=9)
    a2.set_xlabel("|f|, non-dimensional force (App A)")
    a2.set_ylabel("peak |b| in the stator, units of b_sat\n(line: worst direction, band: "
                  "min-max)", fontsize=9)
    a1.legend(fontsize=8)
    a2.legend(fontsize=8, loc="upper left")
    a1.set_title("Power loss (Figs 9.6, 9.7, 9.13)")
    a2.set_title("Peak flux density, full back iron")
    return save(fig, Path(figdir) / "direct_power_flux.png")


def figure_capacity_vs_bias(figdir: Path, c: np.ndarray, f: np.ndarray,
                            rule: np.ndarray | None = None) -> str:
    """Fig 9.8: load capacity before saturation versus bias level."""
    from magsus.plotting import new_figure, save

    fig, ax = new_figure()
    ax.plot(c, f, "o-", ms=3, label="direct optimal, first saturation (scaling law 7.2.1)")
    if rule is not None:
        ax.plot(c, rule, "s--", ms=3, color="C7",
                label="(1 / b_max at |f| = 1)^2, eq. 8.21 rule (gives the printed 0.713)")
    ax.axhline(1.0, color="C3", ls="--", label="bias linearization, full back iron")
    ax.axvline(0.25, color="k", lw=0.6, ls=":", label="design bias c = 0.25")
    ax.plot(0.25, PRINTED_SATURATION_FORCE, "k*", ms=9,
            label=f"Meeker (1996) sec 9.2: {PRINTED_SATURATION_FORCE}")
    ax.set_xlabel("bias level c (i_o = c NSNS)")
    ax.set_ylabel("load capacity before saturation |f|")
    ax.set_title("Load capacity versus bias level (Fig 9.8)")
    ax.legend(fontsize=8, loc="lower center")
    return save(fig, Path(figdir) / "direct_capacity_vs_bias.png")


def figure_horseshoe(figdir: Path, sat, lin) -> str:
    """Fig 9.11: 2-horseshoe force-to-current with the B-H curve of eq. 9.14."""
    from magsus.plotting import new_figure, save

    fig, (a1, a2) = new_figure(1, 2, size=(10, 4.2))
    a1.plot(sat.f, sat.currents[:, 0], "C0-", label="i1, B-H curve eq. 9.14")
    a1.plot(sat.f, sat.currents[:, 1], "C1-", label="i2, B-H curve eq. 9.14")
    a1.plot(lin.f, lin.currents[:, 0], "C0--", label="i1, mu_r = 5000")
    a1.plot(lin.f, lin.currents[:, 1], "C1--", label="i2, mu_r = 5000")
    a1.set_xlabel("force f, N")
    a1.set_ylabel("current, A")
    a1.set_title("2-horseshoe direct optimal law (Fig 9.11)")
    a1.legend(fontsize=8)
    a2.plot(sat.f, sat.y[:, 2], "C0-", label="b1")
    a2.plot(sat.f, sat.y[:, 3], "C1-", label="b2")
    a2.axhline(1.65, color="k", lw=0.8, ls="--", label="b_sat = 1.65 T")
    a2.set_xlabel("force f, N")
    a2.set_ylabel("flux density, T")
    a2.legend(fontsize=8)
    return save(fig, Path(figdir) / "direct_horseshoe.png")


# ---------------------------------------------------------------------------------------------
# report section
# ---------------------------------------------------------------------------------------------

def report_section(figdir: Path, progress=None):
    """The "Power-optimal current laws" report section."""
    from magsus.report.model import Comparison, Figure, Section, Table

    say = progress or (lambda msg: None)
    figdir = Path(figdir)
    setup = bearing_setup("sym8", 0.25, 1.0)
    comps, tables, figs, notes = [], [], [], []

    # 1-dof example, section 7.2
    say("direct: 1-dof example")
    p1 = trace_rays(np.diag([1.0, -1.0])[None], [0.05, 0.05], [[1.0], [-1.0]],
                    np.linspace(0, 1, 101))
    dev_pos = np.abs(p1.currents[0, 25:, 0] - np.sqrt(p1.s[25:])).max()
    exact_err = np.abs(p1.currents[0] - one_dof_exact(p1.s, 0.05)).max()
    comps.append(Comparison("sec 7.2, c = 0.05: max |i1 - sqrt(f)| for f >= 0.25 (eq. 1.9)",
                            float(dev_pos), 0.0, "< 2e-3", bool(dev_pos < 2e-3), "",
                            "the solution converges to eq. 1.9 as c -> 0"))
    comps.append(Comparison("sec 7.2: continuation vs closed form of eq. 7.12, c = 0.05",
                            float(exact_err), 0.0, "< 1e-10", bool(exact_err < 1e-10)))
    figs.append(Figure(figure_one_dof(figdir), "1-dof direct-optimal law for the bias levels "
                       "of Fig 7.2; dashed: the power-only solution of eq. 1.9."))

    # 8-pole direct law, section 9.2
    say("direct: 8-pole continuation")
    D = ray_directions(72)
    s = np.linspace(0, 1, 51)
    p8 = trace_rays(setup.M, setup.bias, D, s)
    comps.append(Comparison("8-pole continuation (72 rays x 51 forces): max KKT residual "
                            "(eq. 7.5)", float(np.nanmax(p8.residual)), 0.0, "< 1e-8",
                            bool(np.nanmax(p8.residual) < 1e-8)))
    figs.append(Figure(figure_coil_surface(figdir, setup, p8.currents, D, s,
                                           "direct_coil1.png",
                                           "Coil 1, direct optimal, c = 0.25 (Fig 9.4)"),
                       "Coil-1 current of the direct-optimal law over (f1, f2), i_o = 0.25 "
                       "NSNS, |f| <= 1 (Fig 9.4): coil 1 pulls only for forces towards it."))

    say("direct: saturation onset (continuation and SLSQP)")
    on = saturation_onset(setup.M, setup.bias, setup.stator.Vs, n_dir=72)
    th = np.arctan2(on.worst_direction[1], on.worst_direction[0])
    f_sq, th_sq = saturation_onset_slsqp(setup.M, setup.bias, setup.stator.Vs,
                                         (th - np.pi / 36, th + np.pi / 36), starts=2,
                                         xatol=1e-6)
    # App A.3 itself: explicit Euler, ds = 0.02, 40 angles, no correction
    from magsus.inverse.direct import euler_rays

    eu = euler_rays(setup.M, setup.bias, ray_directions(40), 1.2, 0.02)
    pe = setup.stator.peak(eu.currents)
    eu_on = []
    for r in range(pe.shape[0]):
        j = int(np.argmax(pe[r] >= 1))
        eu_on.append(eu.s[j - 1] + (1 - pe[r, j - 1]) * 0.02 / (pe[r, j] - pe[r, j - 1]))
    eu_on = float(min(eu_on))
    eu_res = float(eu.residual[:, :51].max())
    pk1 = peak_flux_at_unit_force(setup, 720)
    rule = 1.0 / pk1**2
    comps.append(Comparison(
        "sec 9.2: first |f| at which the direct law (c = 0.25, full back iron) saturates, "
        "worst direction - continuation", on.worst_force, PRINTED_SATURATION_FORCE,
        "not reproduced", False, "",
        f"worst direction {np.degrees(th):.4f} deg (towards a pole); the pole leg saturates. "
        "See the notes for what the printed 0.713 is."))
    comps.append(Comparison(
        "same, independent method: multi-start SLSQP at each force + Brent root + Brent "
        "minimum over the direction", f_sq, float(on.worst_force), "1e-4 abs",
        bool(abs(f_sq - on.worst_force) < 1e-4), "",
        f"worst direction {np.degrees(th_sq):.4f} deg"))
    comps.append(Comparison(
        "sec 9.2: (b_sat / b_max at |f| = 1)^2 for the direct law (eq. 8.21 rule)", rule,
        PRINTED_SATURATION_FORCE, "5e-4 abs (printed precision)",
        bool(abs(rule - PRINTED_SATURATION_FORCE) < 5e-4), "",
        "reproduces the printed 0.713: see the notes"))
    comps.append(Comparison(
        "App A.3 reproduced: explicit Euler (ds = 0.02, 40 directions) onset, same flux map",
        eu_on, PRINTED_SATURATION_FORCE, "not reproduced", False, "",
        f"KKT residual of the uncorrected Euler iterate reaches {eu_res:.2g} by |f| = 1: "
        "integration error alone does not give 0.713"))
    W = nsns_bias_law(setup.angles, setup.V)
    from magsus.inverse.capacity import load_capacity

    cap = load_capacity(setup.stator, W)
    comps.append(Comparison("sec 9.2: load capacity of NSNS bias linearization, full back "
                            "iron (eqs. 8.17-8.23)", cap.f_max, 1.0, "1e-9 abs",
                            bool(abs(cap.f_max - 1.0) < 1e-9)))
    notes.append(
        f"Saturation onset, section 9.2. The dissertation prints f = 0.713 for the force at "
        f"which the unsaturated direct-optimal law (c = 0.25, full back iron) first reaches "
        f"b_sat. Following the law exactly (KKT continuation with Newton correction, event "
        f"located to 1e-13) the first saturation in the worst direction (towards a pole) is "
        f"at |f| = {on.worst_force:.6f}; an independent SLSQP-based search gives "
        f"{f_sq:.6f}. The App A.3 program itself (explicit Euler, ds = 0.02, 40 directions, "
        f"no correction; KKT residual up to {eu_res:.2g} at |f| <= 1) gives {eu_on:.4f}. "
        f"The printed number is instead reproduced by (b_sat / b_max)^2 with b_max = "
        f"{pk1:.5f} the worst peak flux at |f| = 1: {rule:.4f}. That is the load-capacity "
        f"rule of eq. 8.21, exact for bias linearization (where the optimal bias re-scales "
        f"with the load, so flux grows as sqrt(f)) but not for the direct law, whose bias i_o "
        f"is fixed: its flux grows faster than sqrt(f), so the extrapolation from |f| = 1 "
        f"under-estimates the onset. We believe this explains 0.713.")

    # hard saturation, section 9.4
    say("direct: hard saturation")
    s_h = np.linspace(0, 1, 41)
    Dh = ray_directions(96)                       # 3.75 deg: the figure's active-set map
    hps = [trace_hard(setup.M, setup.bias, setup.limits, d, s_h) for d in Dh]
    ok_all = all(h.ok for h in hps)
    pk = max(float(np.nanmax(setup.stator.peak(h.currents))) for h in hps)
    reach = min(float(h.s[np.flatnonzero(np.isfinite(h.currents[:, 0]))[-1]]) for h in hps)
    comps.append(Comparison("sec 9.4: |f| reached in every direction with hard limits "
                            "|b| <= 1 (96 directions)", reach, 1.0, "exact",
                            bool(ok_all and reach >= 1.0)))
    comps.append(Comparison("sec 9.4: max |b| over all sections, directions and |f| <= 1",
                            pk, 1.0, "<= 1 + 1e-9", bool(pk <= 1 + 1e-9)))
    from magsus.inverse.saturation import hard_slsqp

    dmax = 0.0
    for h in hps[::24]:
        x, cost, _ = hard_slsqp(setup.M, setup.bias, setup.limits, h.direction, starts=2)
        dmax = max(dmax, float(np.abs(x - h.currents[-1]).max()))
    comps.append(Comparison("sec 9.4: end points (|f| = 1) vs SLSQP with the inequality "
                            "constraints, max current difference (4 directions)", dmax, 0.0,
                            "< 1e-4", bool(dmax < 1e-4)))
    cur_h = np.stack([h.currents for h in hps])
    figs.append(Figure(figure_coil_surface(figdir, setup, cur_h, Dh, s_h, "direct_coil1_hard.png",
                                           "Coil 1, hard flux limits (Fig 9.12)", hard=True,
                                           events=[(h.direction, e) for h in hps
                                                   for e in h.events]),
                       "Coil-1 current with hard flux limits |b| <= 1 in every stator section "
                       "(Fig 9.12): continuous, with kinks where limits become active."))
    mf = max_force_hard(setup, n_dir=32)          # 11.25 deg grid: the three rows below
    ev_rows = []
    for ang in (0.0, 11.25, 22.5):
        t = np.deg2rad(ang)
        h = trace_hard(setup.M, setup.bias, setup.limits, [np.cos(t), np.sin(t)],
                       np.linspace(0, 1, 11))
        ev = "; ".join(f"{e[1]} {limit_label(setup, e[2])} at {e[0]:.4f}"
                       for e in h.events)
        dang = np.abs((mf["angles_deg"] - ang + 180.0) % 360.0 - 180.0)
        jj = int(np.argmin(dang))
        ev_rows.append((ang, ev, f"{mf['force'][jj]:.5f}" if dang[jj] < 1e-9 else
                        "not sampled"))
    tables.append(Table("Hard saturation: active-set events (row of [C; -C] at |f|) and the "
                        "maximum load with |b| <= 1",
                        ("direction, deg", "events", "max |f| with |b| <= 1"),
                        tuple(ev_rows),
                        "The limits are the distinct rows of V_s (poles, back iron = journal "
                        "for full width). Max load is where the KKT system becomes singular "
                        f"(feasible set shrinks to a point); min over 32 directions "
                        f"{mf['minimum']:.5f} (refined by a Brent search over the direction)."))

    # power and flux, Figs 9.6, 9.7, 9.13
    say("direct: power and flux")
    pf = power_and_flux(setup, np.linspace(0, 1, 21), POWER_FLUX_DIRECTIONS, hard=True,
                        smooth=True)
    figs.append(Figure(figure_power_flux(figdir, pf),
                       "Resistive power and peak stator flux versus |f| for the direct law, the "
                       "direct law with hard limits, with the nonlinear B-H curve of eq. 9.14 "
                       "in every section (extended formulation of section 9.3, 106 KKT "
                       "unknowns; illustrative iron lengths) and NSNS bias linearization "
                       "(zeta = 1/2); 8-pole bearing, full back iron."))
    P = pf["power"]
    pf_rows = power_flux_rows(pf)
    tables.append(Table("Power i'i (mean over directions) and worst peak |b| (units of b_sat)",
                        POWER_FLUX_COLUMNS, pf_rows,
                        f"{POWER_FLUX_DIRECTIONS} directions (7.5 deg steps, including the "
                        "pole directions 22.5 + 45 k deg where the peak flux is worst). At "
                        "f = 0 the direct law needs 1/4 of the bias-linearization power "
                        "(bias 0.25 vs 0.5), as in section 9.2. At |f| = 1 the worst peak "
                        f"|b| of the direct law is {pf_rows[-1][5]:.5f} (= b_max of the "
                        "eq. 8.21 note) and that of the bias linearization "
                        f"{pf_rows[-1][7]:.6f} (its load capacity is exactly 1)."))
    b_bias = float(pf["peak_flux"]["bias_linearization"]["max"][-1])
    comps.append(Comparison("sec 9.2: worst peak |b| of NSNS bias linearization at |f| = 1 "
                            f"(its f_max = 1; {POWER_FLUX_DIRECTIONS} directions)", b_bias,
                            1.0, "1e-9 abs", bool(abs(b_bias - 1.0) < 1e-9)))
    comps.append(Comparison("sec 9.2: power at f = 0, direct / bias linearization",
                            float(P["direct"]["mean"][0] / P["bias_linearization"]["mean"][0]),
                            0.25, "1e-12", bool(abs(P["direct"]["mean"][0]
                                                    / P["bias_linearization"]["mean"][0]
                                                    - 0.25) < 1e-12)))

    # choice of i_o, NSNS vs NNSS (9.1)
    say("direct: NSNS vs NNSS")
    nn = bearing_setup("sym8", 0.25, 1.0, "NNSS")
    on_nn = saturation_onset(nn.M, nn.bias, nn.stator.Vs, n_dir=72, refine=False)
    Dp = ray_directions(720)     # 0.5 deg: the poles (NSNS worst) and the NNSS worst case
    pn = trace_rays(nn.M, nn.bias, Dp, [1.0])
    ps = trace_rays(setup.M, setup.bias, Dp, [1.0])
    rows = [("NSNS", slew_gain(setup.M, setup.bias / np.linalg.norm(setup.bias)),
             float(np.mean(np.sum(ps.currents[:, -1] ** 2, axis=1))),
             float(setup.stator.peak(ps.currents[:, -1]).max()), on.worst_force),
            ("NNSS", slew_gain(nn.M, nn.bias / np.linalg.norm(nn.bias)),
             float(np.mean(np.sum(pn.currents[:, -1] ** 2, axis=1))),
             float(nn.stator.peak(pn.currents[:, -1]).max()), on_nn.worst_force)]
    tables.append(Table("Choice of i_o (section 9.1): worst slew |di/df| at f = 0 (eq. 9.7, unit "
                        "i_o), mean power and worst peak |b| at |f| = 1, first saturation",
                        ("scheme", "slew gain", "power at |f|=1", "peak b at |f|=1",
                         "first saturation"), tuple(rows),
                        f"{Dp.shape[0]} directions (0.5 deg steps, poles included). Both "
                        "schemes are optima of eq. 9.9 (a search over all unit i_o finds no "
                        "smaller slew gain); NSNS is chosen on power and peak flux, as in "
                        "section 9.2."))

    # Fig 9.8, scaling law
    say("direct: load capacity vs bias")
    cs = np.array([0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.6, 0.7, 0.8])
    fc, fr = load_capacity_vs_bias(setup, cs, 80, with_rule=True)    # 4.5 deg: hits poles
    j25 = int(np.argmin(np.abs(cs - 0.25)))
    comps.append(Comparison("sec 7.2.1 scaling law: onset at c = 0.25 from the unit-bias "
                            "solve (80 directions) vs the continuation at c = 0.25",
                            float(fc[j25]), float(on.worst_force), "1e-3 abs",
                            bool(abs(fc[j25] - on.worst_force) < 1e-3), "",
                            "linear interpolation of the peak flux between stored points"))
    comps.append(Comparison("Fig 9.8 curve, eq. 8.21 rule at c = 0.25 (scaling law)",
                            float(fr[j25]), PRINTED_SATURATION_FORCE,
                            "5e-4 abs (printed precision)",
                            bool(abs(fr[j25] - PRINTED_SATURATION_FORCE) < 5e-4)))
    figs.append(Figure(figure_capacity_vs_bias(figdir, cs, fc, fr),
                       "Load capacity before saturation of the direct law versus bias level "
                       "(Fig 9.8), all levels from one continuation by the similarity "
                       "i[c i_o, f] = c i[i_o, f/c^2] (section 7.2.1). Grey dashed: the eq. "
                       "8.21 extrapolation from |f| = 1, which reproduces the printed 0.713 "
                       "(star); red dashed: the load capacity 1 of bias linearization with "
                       "full back iron; dotted: the design bias c = 0.25."))
    tables.append(Table("Load capacity before saturation versus bias level (Fig 9.8)",
                        ("c", "first saturation |f|", "eq. 8.21 rule from |f| = 1"),
                        tuple((float(c), float(v), float(r)) for c, v, r in zip(cs, fc, fr))))

    # smooth saturation, 2-horseshoe (9.3.1)
    say("direct: 2-horseshoe smooth saturation")
    hs = HorseshoePair()
    b0, h0, it = hs.bias_state()
    comps.append(Comparison("sec 9.3.1: bias current i_o (eq. 9.20)", hs.bias_current, 2.62,
                            "0.5 %", bool(abs(hs.bias_current / 2.62 - 1) < 5e-3), "A"))
    comps.append(Comparison("sec 9.3.1: initial b1 = b2", b0, 0.403, "0.5 %",
                            bool(abs(b0 / 0.403 - 1) < 5e-3), "T",
                            f"{it} Newton-Raphson steps from the linear estimate (text: about 3)"))
    comps.append(Comparison("sec 9.3.1: initial h1 = h2", h0, 63.36, "0.5 %",
                            bool(abs(h0 / 63.36 - 1) < 5e-3), "A/m"))
    sp = trace_smooth(hs, np.linspace(0, 400, 161))
    lp = trace_smooth(HorseshoePair(bh=bh_linear(5000.0)), np.linspace(0, 400, 161))
    comps.append(Comparison("sec 9.3.1: smooth continuation reaches f_max", float(sp.f[-1])
                            if sp.status == "ok" else float("nan"), 400.0, "exact",
                            sp.status == "ok", "N",
                            f"i1 = {sp.currents[-1, 0]:.3f} A, b1 = {sp.y[-1, 2]:.4f} T at "
                            "400 N; min reduced curvature "
                            f"{np.nanmin(sp.min_curvature):.3g} > 0 (a minimum throughout)"))
    figs.append(Figure(figure_horseshoe(figdir, sp, lp),
                       "2-horseshoe actuator with the silicon-iron curve of eq. 9.14 (solid) "
                       "and a linear mu_r = 5000 iron (dashed) (Fig 9.11): the law stays "
                       "smooth but bends sharply as b1 approaches saturation near 400 N."))

    # look-up table
    say("direct: look-up table")
    tab = build_table(setup.M, setup.bias, 1.0, n_s=101, n_theta=360, n_check=200)
    comps.append(Comparison("real-time table (101 x 360 polar grid): max current error / "
                            "bias vs exact continuation (200 random forces)",
                            tab.error["relative_to_bias"], 0.0, "< 0.01",
                            bool(tab.error["relative_to_bias"] < 0.01)))
    import json

    bench = Path(__file__).resolve().parents[3] / "benchmarks" / "results" / "direct.json"
    if bench.exists():
        try:
            b = json.loads(bench.read_text())
            notes.append(f"Benchmark (benchmarks/bench_direct.py, last run): "
                         f"{b['batch_evals_per_s']:.3g} evaluations/s in batch, "
                         f"{b['single_call_us']:.2f} us per single call, "
                         f"{b['speedup_single_vs_slsqp']:.0f}x faster than SLSQP per force "
                         f"({b['scipy_slsqp_per_force_ms']:.2f} ms).")
        except (ValueError, KeyError):
            pass
    notes.append("Eq. 9.25 as printed has 2 lambda_j inside the Hessian block; the derivative "
                 "of eq. 9.23 is 2 (Q + sum lambda_j M_j), used here. Eq. 9.6 omits the factor "
                 "1/2 of d(i'M i) = 2 i'M di; slew gains here include it (eq. 9.11 as printed is "
                 "2x conservative, see magsus.actuators.electrical).")
    notes.append("The continuation replaces the Euler steps of App A.3/A.4 by a tangent "
                 "predictor and Newton corrector with adaptive steps; constraint pick-ups and "
                 "drops are located exactly (regula falsi) rather than detected after a step.")
    from magsus.report.model import tally

    n_ok, n_bad, _ = tally(comps)
    summary = ("Direct-optimal (minimum-power) current laws: KKT continuation of eq. 7.2 "
               "(1-dof example and the App A 8-pole bearing), saturation onset and hard flux "
               "limits in every stator section (section 9.4), smooth saturation with a "
               "nonlinear B-H curve (2-horseshoe example, section 9.3.1), and a real-time "
               f"look-up inverse. {n_ok} of {len(comps)} comparisons are within tolerance, "
               f"{n_bad} are not. Not reproduced: the first-saturation force printed in "
               f"section 9.2 ({PRINTED_SATURATION_FORCE}, c = 0.25, full back iron). The law "
               f"followed exactly first saturates at |f| = {on.worst_force:.4f} (independent "
               f"SLSQP search {f_sq:.4f}; the App A.3 Euler program {eu_on:.4f}). The printed "
               f"value is instead the eq. 8.21 rule (b_sat / b_max at |f| = 1)^2 = {rule:.4f} "
               f"(b_max = {pk1:.5f}). That rule is exact for bias linearization but not for "
               "the direct law: its bias is fixed, so its flux grows faster than sqrt(f) and "
               "the rule under-estimates the onset (see the notes).")
    data = {"saturation_onset": on.worst_force, "saturation_onset_slsqp": f_sq,
            "eq_8_21_rule": rule, "hard_reach": reach, "hard_peak": pk,
            "capacity_vs_bias": {"c": cs, "f": fc}, "table_error": tab.error,
            "max_force_hard": mf}
    return Section(REPORT_TITLE, summary, tuple(comps), tuple(tables), tuple(figs),
                   tuple(notes), data)
