"""The figures of the power-optimal section: Figs 7.2, 9.4, 9.6-9.8, 9.11-9.13 of Meeker
(1996) in the non-dimensional units of App A (each function draws one and returns its path).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from magsus.inverse.direct import trace_rays
from magsus.reference import meeker1996 as pub
from magsus.systems.radial_bearing.direct import RadialBearing

FORCE_UNIT = "a b_sat^2/mu0"
"""The non-dimensional force unit of App A (a the pole area)."""

CURRENT_UNIT = "g_o b_sat/(mu0 N)"
"""The non-dimensional current unit of App A (g_o the gap, N the turns)."""


def figure_one_dof(figdir: Path) -> str:
    """Fig 7.2: i1 versus f for the bias levels of section 7.2, with eq. 1.9."""
    from magsus.plotting import new_figure, save

    fig, ax = new_figure()
    f = np.linspace(-1, 1, 401)
    for c in pub.SEC_7_2_BIAS_LEVELS:
        p = trace_rays(np.diag([1.0, -1.0])[None], [c, c], [[1.0], [-1.0]], np.linspace(0, 1, 201))
        ff = np.concatenate([-p.s[::-1], p.s[1:]])
        ii = np.concatenate([p.currents[1, ::-1, 0], p.currents[0, 1:, 0]])
        ax.plot(ff, ii, label=f"c = {c}")
    ax.plot(f, np.sqrt(np.clip(f, 0, None)), "k--", lw=1, label="eq. 1.9 (power only)")
    ax.set_xlabel("force f (non-dimensional)")
    ax.set_ylabel("current i1, non-dimensional (f = i1^2 - i2^2)")
    ax.set_title("1-dof direct optimal law (Fig 7.2)")
    ax.legend(fontsize=8, title="bias level c (i_o = c, c)", title_fontsize=8)
    return save(fig, Path(figdir) / "direct_1dof.png")


def figure_coil_surface(
    figdir: Path,
    setup: RadialBearing,
    currents: np.ndarray,
    D: np.ndarray,
    s: np.ndarray,
    name: str,
    title: str,
    hard: bool = False,
    events=(),
) -> str:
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
    a3.plot_surface(
        X,
        Y,
        Z,
        cmap="viridis",
        vmin=lo,
        vmax=hi,
        linewidth=0.15,
        edgecolor="k",
        alpha=0.95,
        rcount=200,
        ccount=200,
    )
    a3.set_xlabel(f"f1 ({FORCE_UNIT})", fontsize=8)
    a3.set_ylabel(f"f2 ({FORCE_UNIT})", fontsize=8)
    a3.set_zlabel(f"i1 ({CURRENT_UNIT})", fontsize=8)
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
    fig.colorbar(cf, ax=a2, label=f"i1, {CURRENT_UNIT} (App A; bias i_o1 = {setup.bias[0]:g})")
    rmax = float(s.max())
    for ang in setup.angles:
        a2.plot([0, rmax * np.cos(ang)], [0, rmax * np.sin(ang)], ":", color="w", lw=0.8)
    a2.plot(rmax * np.cos(setup.angles[0]), rmax * np.sin(setup.angles[0]), "wo", ms=4)
    a2.annotate(
        "pole 1",
        (rmax * np.cos(setup.angles[0]), rmax * np.sin(setup.angles[0])),
        xytext=(4, 4),
        textcoords="offset points",
        fontsize=8,
    )
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [Line2D([], [], ls=":", color="0.4", label="pole directions")]
    if hard:
        act = np.where(B >= 1 - 1e-7, 1.0, 0.0)
        a2.contourf(X, Y, act, levels=[0.5, 1.5], colors="none", hatches=["////"])
        a2.contour(X, Y, act, levels=[0.5], colors="r", linewidths=0.8)
        handles.append(
            Patch(
                facecolor="none", edgecolor="r", hatch="////", label="a flux limit |b| = 1 active"
            )
        )
        for kind, mk in (("add", "o"), ("drop", "s")):
            pts = np.array([e[0] * np.asarray(d) for d, e in events if e[1] == kind])
            if pts.size:
                a2.plot(pts[:, 0], pts[:, 1], mk, ms=2.2, color="r", mfc="w", mew=0.6)
                handles.append(
                    Line2D(
                        [],
                        [],
                        ls="",
                        marker=mk,
                        ms=3,
                        color="r",
                        mfc="w",
                        label=f"limit {'picked up' if kind == 'add' else 'dropped'}"
                        " (located event)",
                    )
                )
    elif np.nanmax(B) >= 1:
        a2.contour(X, Y, B, levels=[1.0], colors="r", linewidths=1.0, linestyles="--")
        handles.append(Line2D([], [], ls="--", color="r", label="peak |b| = b_sat"))
    a2.legend(handles=handles, fontsize=7, loc="lower left", framealpha=0.85)
    a2.set_aspect("equal")
    a2.set_xticks([-1, 0, 1])
    a2.set_yticks([-1, 0, 1])
    a2.set_xlabel(f"f1, {FORCE_UNIT} (App A)")
    a2.set_ylabel(f"f2, {FORCE_UNIT}")
    a2.set_title("coil-1 current over the force plane", fontsize=10)
    return save(fig, Path(figdir) / name)


def figure_power_flux(figdir: Path, pf: dict) -> str:
    """Power (Figs 9.6, 9.7, 9.13) and peak flux versus |f| for the three laws."""
    from magsus.plotting import new_figure, save

    fig, (a1, a2) = new_figure(1, 2, size=(10, 4.2))
    s = pf["power"]["force"]
    style = {
        "direct": ("C0", "direct optimal (eq. 7.2)"),
        "bias_linearization": ("C3", "NSNS bias linearization, zeta = 1/2"),
        "direct_hard": ("C2", "direct optimal, hard limits (9.4)"),
        "direct_smooth": ("C1", "direct optimal, B-H curve eq. 9.14 (9.3)"),
    }
    for key, (col, lab) in style.items():
        if key not in pf["power"]:
            continue
        P, B = pf["power"][key], pf["peak_flux"][key]
        a1.fill_between(s, P["min"], P["max"], color=col, alpha=0.2)
        a1.plot(s, P["mean"], color=col, label=lab)
        a2.fill_between(s, B["min"], B["max"], color=col, alpha=0.2)
        a2.plot(s, B["max"], color=col, label=lab)
    a2.axhline(1.0, color="k", lw=0.8, ls="--", label="b_sat")
    a1.set_xlabel(f"|f|, {FORCE_UNIT} (App A)")
    a1.set_ylabel(
        f"resistive power i'i, R ({CURRENT_UNIT})^2\n(line: mean, band: min-max over directions)",
        fontsize=9,
    )
    a2.set_xlabel(f"|f|, {FORCE_UNIT} (App A)")
    a2.set_ylabel(
        "peak |b| in the stator, units of b_sat\n(line: worst direction, band: min-max)", fontsize=9
    )
    a1.legend(fontsize=8)
    a2.legend(fontsize=8, loc="upper left")
    a1.set_title("Power loss (Figs 9.6, 9.7, 9.13)")
    a2.set_title("Peak flux density, full back iron")
    return save(fig, Path(figdir) / "direct_power_flux.png")


def figure_capacity_vs_bias(
    figdir: Path, c: np.ndarray, f: np.ndarray, rule: np.ndarray | None = None
) -> str:
    """Fig 9.8: load capacity before saturation versus bias level."""
    from magsus.plotting import new_figure, save

    fig, ax = new_figure()
    ax.plot(c, f, "o-", ms=3, label="direct optimal, first saturation (scaling law 7.2.1)")
    if rule is not None:
        ax.plot(
            c,
            rule,
            "s--",
            ms=3,
            color="C7",
            label="(1 / b_max at |f| = 1)^2, eq. 8.21 rule (gives the printed 0.713)",
        )
    ax.axhline(1.0, color="C3", ls="--", label="bias linearization, full back iron")
    ax.axvline(0.25, color="k", lw=0.6, ls=":", label="design bias c = 0.25")
    ax.plot(
        0.25,
        pub.SEC_9_2_SATURATION_FORCE,
        "k*",
        ms=9,
        label=f"Meeker (1996) sec 9.2: {pub.SEC_9_2_SATURATION_FORCE}",
    )
    ax.set_xlabel(f"bias level c (i_o = c NSNS), {CURRENT_UNIT}")
    ax.set_ylabel(f"load capacity before saturation |f|, {FORCE_UNIT}")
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
