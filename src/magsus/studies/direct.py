"""Study: power-optimal (direct) current laws (Meeker 1996, ch 7, ch 9, App A.3-A.4).

The analysis is :mod:`magsus.systems.radial_bearing.direct` (what ``magsus bearing
--direct-optimal`` prints); :func:`report_section` adds the published comparisons and the
figures (Figs 7.2, 9.4, 9.6-9.8, 9.11-9.13).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from magsus.inverse.direct import one_dof_exact, ray_directions, slew_gain, trace_rays
from magsus.inverse.lookup import build_table
from magsus.inverse.saturation import (
    nsns_bias_law,
    saturation_onset,
    saturation_onset_slsqp,
    trace_hard,
)
from magsus.inverse.smooth_saturation import HorseshoePair, bh_linear, trace_smooth
from magsus.reference import meeker1996 as pub
from magsus.systems.radial_bearing.direct import (
    POWER_FLUX_COLUMNS,
    RadialBearing,
    bearing_setup,
    limit_label,
    load_capacity_vs_bias,
    max_force_hard,
    peak_flux_at_unit_force,
    power_and_flux,
    power_flux_rows,
)

REPORT_ORDER = 35
REPORT_TITLE = "Power-optimal current laws (Meeker 1996, ch 7, 9)"


# Directions of the power / peak-flux table and figure (Figs 9.6, 9.7, 9.13).  A multiple of
# 16, so that the grid contains the eight pole directions (22.5 + 45 k deg of the App A
# bearing), where the worst peak flux lies, and the eight mid-pole directions: with 36
# directions (10 deg steps) the table showed 1.182 instead of b_max = 1.18402 for the direct
# law and 0.9995 instead of 1 for the bias linearization at |f| = 1.
POWER_FLUX_DIRECTIONS = 48


# ---------------------------------------------------------------------------------------------
# figures
# ---------------------------------------------------------------------------------------------

def figure_one_dof(figdir: Path) -> str:
    """Fig 7.2: i1 versus f for the bias levels of section 7.2, with eq. 1.9."""
    from magsus.plotting import new_figure, save

    fig, ax = new_figure()
    f = np.linspace(-1, 1, 401)
    for c in pub.SEC_7_2_BIAS_LEVELS:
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


def figure_coil_surface(figdir: Path, setup: RadialBearing, currents: np.ndarray,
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
    ax.plot(0.25, pub.SEC_9_2_SATURATION_FORCE, "k*", ms=9,
            label=f"Meeker (1996) sec 9.2: {pub.SEC_9_2_SATURATION_FORCE}")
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
        "worst direction - continuation", on.worst_force, pub.SEC_9_2_SATURATION_FORCE,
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
        pub.SEC_9_2_SATURATION_FORCE, "5e-4 abs (printed precision)",
        bool(abs(rule - pub.SEC_9_2_SATURATION_FORCE) < 5e-4), "",
        "reproduces the printed 0.713: see the notes"))
    comps.append(Comparison(
        "App A.3 reproduced: explicit Euler (ds = 0.02, 40 directions) onset, same flux map",
        eu_on, pub.SEC_9_2_SATURATION_FORCE, "not reproduced", False, "",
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
                            float(fr[j25]), pub.SEC_9_2_SATURATION_FORCE,
                            "5e-4 abs (printed precision)",
                            bool(abs(fr[j25] - pub.SEC_9_2_SATURATION_FORCE) < 5e-4)))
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
    i_o, b_pub, h_pub = pub.SEC_9_3_1_BIAS_CURRENT, pub.SEC_9_3_1_B0, pub.SEC_9_3_1_H0
    f_max = pub.SEC_9_3_1_F_MAX
    comps.append(Comparison("sec 9.3.1: bias current i_o (eq. 9.20)", hs.bias_current, i_o,
                            "0.5 %", bool(abs(hs.bias_current / i_o - 1) < 5e-3), "A"))
    comps.append(Comparison("sec 9.3.1: initial b1 = b2", b0, b_pub, "0.5 %",
                            bool(abs(b0 / b_pub - 1) < 5e-3), "T",
                            f"{it} Newton-Raphson steps from the linear estimate (text: about "
                            f"{pub.SEC_9_3_1_NEWTON_STEPS})"))
    comps.append(Comparison("sec 9.3.1: initial h1 = h2", h0, h_pub, "0.5 %",
                            bool(abs(h0 / h_pub - 1) < 5e-3), "A/m"))
    sp = trace_smooth(hs, np.linspace(0, f_max, 161))
    lp = trace_smooth(HorseshoePair(bh=bh_linear(5000.0)), np.linspace(0, f_max, 161))
    comps.append(Comparison("sec 9.3.1: smooth continuation reaches f_max", float(sp.f[-1])
                            if sp.status == "ok" else float("nan"), f_max, "exact",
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
               f"section 9.2 ({pub.SEC_9_2_SATURATION_FORCE}, c = 0.25, full back iron). The law "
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
