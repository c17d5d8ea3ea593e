"""Four magnets (Hebbale & Taylor section 4, Figs 9-12): the nine equilibria continued in
speed, the fate of the centre, transients, the domain of convergence at 2500 rpm and the
response to a rotating unbalance."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from magsus.reference import hebbale_taylor as pub
from magsus.studies.parts import Part
from magsus.studies.rotor.common import central_hopf, cmp, fold_speeds, loci_figure
from magsus.systems.rotor import design as ds
from magsus.systems.rotor import dynamics as dy
from magsus.systems.rotor.analysis import bearing_model
from magsus.systems.rotor.models import Bearing
from magsus.systems.rotor.schema import load_rotor_system

BASIN_X = (-0.9e-3, 0.9e-3)
"""Absolute x window of Fig. 12, m: beyond |x| = 0.93 mm a start is already inside the
10 %-of-Delta divergence margin of the basin runs (pole faces at 1.035 mm)."""
BASIN_HALF_Y = 2.0e-4
"""y offsets of Fig. 12: +-0.2 mm."""
BASIN_GRID = (31, 19)
"""Starts of Fig. 12 in x and y."""


@dataclass(frozen=True)
class FourMagnets:
    """The four-magnet bearing with our design and its nine equilibria at rest, each
    continued in speed to 30000 rpm."""

    system: Any
    model: Bearing
    equilibria: list
    branches: list

    @property
    def centre_hopf(self) -> list:
        """Hopf bifurcations of the centre before its fold."""
        return central_hopf(self.branches[0])

    @property
    def centre_folds(self) -> list[float]:
        """Fold speeds of the continued centre (rpm)."""
        return fold_speeds(self.branches[0])


def analyse() -> FourMagnets:
    """Our design, the equilibria at rest and their continuation in speed."""
    s4 = load_rotor_system("four-magnet")
    m4, _, _ = bearing_model(s4)
    eqs4 = dy.equilibria(m4, 0.0)
    branches = [dy.continue_in_speed(m4, e.state, 30000.0, ds_max=0.2) for e in eqs4]
    return FourMagnets(s4, m4, eqs4, branches)


def equilibrium_comparisons(t: FourMagnets) -> list:
    """Section 4: nine equilibria at rest, the eight outlying ones unstable."""
    eqs4 = t.equilibria
    return [
        cmp(
            "four magnets: number of equilibria at 0 rpm",
            len(eqs4),
            pub.FOUR_N_EQUILIBRIA,
            "exact",
            len(eqs4) == pub.FOUR_N_EQUILIBRIA,
        ),
        cmp(
            "four magnets: outlying equilibria unstable at 0 rpm",
            sum(not e.stable for e in eqs4[1:]),
            pub.FOUR_N_EQUILIBRIA - 1,
            "exact",
            all(not e.stable for e in eqs4[1:]),
        ),
    ]


def fig9_equilibria(t: FourMagnets, figdir):
    """Fig. 9: the paths of the nine equilibria continued in speed, coloured by speed."""
    from matplotlib.collections import LineCollection
    from matplotlib.colors import BoundaryNorm
    from matplotlib.lines import Line2D

    from magsus.plotting import new_figure, save
    from magsus.report import Figure

    fig, ax = new_figure(size=(6.4, 5.6))
    rpm_levels = [0, 500, 1000, 1500, 2000, 2500, 3000, 3500, 4000, 10000, 20000, 30000]
    rpm_norm = BoundaryNorm(rpm_levels, 256)
    lc = None
    for k, (e, bk) in enumerate(zip(t.equilibria, t.branches)):
        pts = np.column_stack([bk.x[:, 3], bk.x[:, 1]]) * 1e3
        if len(pts) > 1:
            lc = LineCollection(
                np.stack([pts[:-1], pts[1:]], axis=1), cmap="viridis", norm=rpm_norm, lw=2.2
            )
            lc.set_array(0.5 * (bk.p[:-1] + bk.p[1:]))
            ax.add_collection(lc)
        ax.plot(e.state[3] * 1e3, e.state[1] * 1e3, "ko" if e.stable else "kx", ms=6)
        ax.annotate(
            str(k + 1),
            (e.state[3] * 1e3, e.state[1] * 1e3),
            fontsize=8,
            xytext=(4, 4),
            textcoords="offset points",
        )
        for b in bk.bifurcations:
            ax.plot(
                b.x[3] * 1e3,
                b.x[1] * 1e3,
                "ks" if b.kind == "fold" else "g*",
                mfc="none" if b.kind == "fold" else None,
                ms=8,
            )
    if lc is not None:
        fig.colorbar(
            lc,
            ax=ax,
            label="spin speed (rpm; bands of 500 rpm up to 4000)",
            ticks=rpm_levels,
            shrink=0.85,
        )
    cl4 = t.model.clearance * 1e3
    for sgn in (-1, 1):
        ax.axhline(sgn * cl4, color="k", ls=":", lw=0.8)
        ax.axvline(sgn * cl4, color="k", ls=":", lw=0.8)
    ax.set_xlim(-1.08 * cl4, 1.08 * cl4)
    ax.set_ylim(-1.08 * cl4, 1.08 * cl4)
    ax.set_aspect("equal")
    ax.legend(
        handles=[
            Line2D([], [], marker="o", color="k", ls="", label="stable at 0 rpm"),
            Line2D([], [], marker="x", color="k", ls="", label="unstable at 0 rpm"),
            Line2D([], [], marker="s", mfc="none", color="k", ls="", label="fold (coalescence)"),
            Line2D([], [], marker="*", color="g", ls="", label="Hopf"),
            Line2D([], [], color="k", ls=":", label="pole faces"),
        ],
        fontsize=7,
        loc="lower left",
    )
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title("Fig. 9: the nine equilibria continued in speed")
    return Figure(
        save(fig, figdir / "rotor_fig9_four_equilibria.png"),
        "Fig. 9 analogue: paths of all nine equilibria (numbered at 0 rpm) "
        "continued from 0 to 30000 rpm, coloured by speed in bands (500 rpm "
        "up to 4000 rpm, where most points have folded); open squares: "
        "folds where two points coalesce; dotted: pole faces "
        "(+-Delta / cos theta).",
    )


def centre_comparison(t: FourMagnets):
    """Section 4: the Hopf point of the centre (published 9306 rpm, subcritical)."""
    hopf4, fold4 = t.centre_hopf, t.centre_folds
    return cmp(
        "four magnets: Hopf of the centre",
        round(hopf4[0].p, 1) if hopf4 else "none",
        pub.FOUR_HOPF_RPM,
        "none (not a reproduction)",
        None,
        "rpm",
        (
            f"{hopf4[0].criticality}"
            if hopf4
            else f"with our mirror-symmetric x design the centre coalesces with an "
            f"outlying point at {fold4[0]:.0f} rpm before any Hopf"
            if fold4
            else ""
        ),
    )


def folds_table(t: FourMagnets):
    """Section 4 (points 3 and 9 coalesce): the folds on every continued branch."""
    from magsus.report import Table

    coal = []
    for k, bk in enumerate(t.branches):
        for b in bk.bifurcations:
            if b.kind == "fold":
                coal.append((k + 1, round(b.p)))
    return Table(
        "Four magnets: folds (coalescences) on the continued branches",
        ("start point", "fold speed (rpm)"),
        tuple(coal),
        f"Published: points 3 and 9 coalesce near "
        f"{pub.FOUR_COALESCENCE_RPM:.0f} rpm; Hopf of the centre at "
        f"{pub.FOUR_HOPF_RPM:.0f} rpm ({pub.FOUR_HOPF_KIND}).",
    )


def fig10_loci(t: FourMagnets, figdir):
    """Fig. 10: eigenvalue loci of the centre up to its fold."""
    return loci_figure(
        t.branches[0],
        figdir / "rotor_fig10_four_loci.png",
        (-1600, 200),
        "Fig. 10: eigenvalues of the centre versus speed, four magnets",
        "Fig. 10 analogue: eigenvalue loci of the central equilibrium "
        "up to its fold (colour = speed).",
    )


def direction_table(t: FourMagnets):
    """Table 3 (x gains uncontrollable as printed): the x input direction decides the centre."""
    from magsus.report import Table

    s4 = t.system
    rows4 = []
    for label, dx in [
        ("mirror-symmetric modal [default]", None),
        ("(1, 0)", (1.0, 0.0)),
        ("(2, -1)", (2.0, -1.0)),
        ("(4, -1)", (4.0, -1.0)),
        ("(3, 1)", (3.0, 1.0)),
    ]:
        p4 = Bearing.from_system(s4)
        d4 = dy.design_controller(p4, ds.poles_from_pairs(s4.control.poles), direction_x=dx)
        mm = p4.with_gains(d4.gains)
        bb = dy.continue_in_speed(mm, mm.x_ref, 30000.0)
        hh = central_hopf(bb)
        ff = fold_speeds(bb)
        rows4.append(
            (
                label,
                round(hh[0].p) if hh else None,
                hh[0].criticality if hh else "none",
                round(ff[0]) if ff else None,
            )
        )
    return Table(
        "Four magnets: x-axis input direction versus the fate of the centre",
        ("x design", "Hopf (rpm)", "kind", "fold (rpm)"),
        tuple(rows4),
        "Only the x-axis design changes (the y axis is the two-magnet "
        "design). The printed Table-3 direction (1, 1) is uncontrollable.",
    )


def fig11_transients(t: FourMagnets, eq25, figdir):
    """Fig. 11: three transients at 2500 rpm (small offsets converge, a large one does not)."""
    from magsus.plotting import new_figure, save
    from magsus.report import Figure

    m4 = t.model
    fig, ax = new_figure(size=(6.4, 5.6))
    axz = ax.inset_axes([0.55, 0.1, 0.42, 0.42])
    zoom = 0.13  # mm, half width of the inset
    xe25, ye25 = eq25.state[3] * 1e3, eq25.state[1] * 1e3
    outcomes = []
    for off in ((2e-5, 2e-5), (5e-5, 4e-5), (1e-4, 1e-4)):
        tr = dy.transient(
            m4, eq25.state, 2500.0, off, 0.4, converge_tol=1e-2, stop_at_convergence=False
        )
        outcomes.append(tr.outcome)
        (ln,) = ax.plot(
            tr.x[3] * 1e3,
            tr.x[1] * 1e3,
            lw=0.8,
            label=f"start ({off[0] * 1e3:.2f}, {off[1] * 1e3:.2f}) mm offset: {tr.outcome}",
        )
        axz.plot(tr.x[3] * 1e3, tr.x[1] * 1e3, lw=0.8, color=ln.get_color())
    ax.plot(xe25, ye25, "k+", ms=10, label="equilibrium at 2500 rpm")
    axz.plot(xe25, ye25, "k+", ms=10)
    axz.set_xlim(xe25 - zoom, xe25 + zoom)
    axz.set_ylim(ye25 - zoom, ye25 + zoom)
    axz.set_aspect("equal")
    axz.tick_params(labelsize=6)
    axz.set_xlabel("x (mm)", fontsize=6, labelpad=1)
    axz.set_ylabel("y (mm)", fontsize=6, labelpad=1)
    axz.set_title(f"zoom +-{zoom:.2f} mm", fontsize=7)
    cl4 = m4.clearance * 1e3
    for sgn, lab in ((1, "pole faces (+-Delta / cos theta)"), (-1, None)):
        ax.axhline(sgn * cl4, color="k", ls=":", lw=0.8, label=lab)
        ax.axvline(sgn * cl4, color="k", ls=":", lw=0.8)
    ax.set_xlim(-1.08 * cl4, 1.08 * cl4)
    ax.set_ylim(-1.08 * cl4, 1.08 * cl4)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title("Fig. 11: transients at 2500 rpm")
    ax.legend(fontsize=7, loc="lower left")
    fig11 = Figure(
        save(fig, figdir / "rotor_fig11_transients.png"),
        "Fig. 11 analogue: three transients of the full nonlinear model at "
        "2500 rpm (BDF with the Jacobian), equal axis scales, inset: zoom on "
        "the equilibrium; a run counts as "
        "diverged when a gap closes to 2 % of Delta, i.e. at the pole face "
        "(dotted).",
    )
    return fig11, cmp(
        "four magnets, 2500 rpm: small offsets converge, large diverge",
        ", ".join(outcomes),
        "converge, converge, diverge",
        "same",
        tuple(outcomes) == pub.FOUR_TRANSIENT_OUTCOMES,
    )


def basin(t: FourMagnets, eq25):
    """Fig. 12's grid: outcome of each start of the window about ``eq25`` (2 workers)."""
    from magsus.dynamics.simulate import basin_grid

    bu = np.linspace(*BASIN_X, BASIN_GRID[0]) - eq25.state[3]
    bv = np.linspace(-BASIN_HALF_Y, BASIN_HALF_Y, BASIN_GRID[1])
    return basin_grid(
        dy._BasinTask(t.model.with_force_table(2500.0), eq25.state, 2500.0, 0.5), bu, bv, workers=2
    )


def _basin_extent_text(bas, conv, gx, gy) -> str:
    """Fig. 12 caption: the extent of the converged starts and whether the window holds it."""
    rows_c = np.flatnonzero(conv.any(axis=1))
    cols_c = np.flatnonzero(conv.any(axis=0))
    if not rows_c.size:
        return "No start converged. "
    y_ext = (bas.v[rows_c[0]] * 1e3, bas.v[rows_c[-1]] * 1e3)
    x_ext = (gx[cols_c[0]], gx[cols_c[-1]])
    return (
        f"Converged starts span y offsets {y_ext[0]:+.2f} to {y_ext[1]:+.2f} mm "
        f"({y_ext[1] - y_ext[0]:.2f} mm) and x = {x_ext[0]:+.2f} to "
        f"{x_ext[1]:+.2f} mm ({x_ext[1] - x_ext[0]:.2f} mm); both extents lie "
        + (
            "inside the window"
            if 0 < cols_c[0]
            and cols_c[-1] < len(gx) - 1
            and 0 < rows_c[0]
            and rows_c[-1] < len(gy) - 1
            else "NOT inside the window (cut by it)"
        )
        + ". The starts are not the "
        "outlying equilibria themselves (their currents differ), so converged "
        "cells can cover their positions. "
    )


def fig12_basin(t: FourMagnets, eq25, bas, figdir):
    """Fig. 12: domain of convergence at 2500 rpm, with the equilibria in the window."""
    from matplotlib.colors import ListedColormap
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    from magsus.plotting import new_figure, save
    from magsus.report import Figure

    conv = bas.outcome == "converged"
    undec = ~conv & (bas.outcome != "diverged")
    gx = (eq25.state[3] + bas.u) * 1e3
    gy = (eq25.state[1] + bas.v) * 1e3
    fig, ax = new_figure(size=(7.2, 3.6))
    ax.pcolormesh(
        gx,
        gy,
        conv + 2.0 * undec,
        shading="nearest",
        vmin=0,
        vmax=2,
        cmap=ListedColormap(["#f4c7c3", "#2e7d32", "#bdbdbd"]),
    )
    hx_step, hy_step = np.diff(gx[:2])[0] / 2, np.diff(gy[:2])[0] / 2
    ax.set_xlim(gx[0] - hx_step, gx[-1] + hx_step)
    ax.set_ylim(gy[0] - hy_step, gy[-1] + hy_step)
    handles = [Patch(color="#2e7d32", label="converged"), Patch(color="#f4c7c3", label="diverged")]
    if np.any(undec):
        handles.append(Patch(color="#bdbdbd", label="undecided after 0.5 s"))
    for e in dy.equilibria(t.model, 2500.0):
        xe, ye = e.state[3] * 1e3, e.state[1] * 1e3
        if gx[0] <= xe <= gx[-1] and gy[0] <= ye <= gy[-1]:
            if e.stable:
                ax.plot(xe, ye, "o", mfc="w", mec="k", ms=7)
            else:
                ax.plot(xe, ye, "kx", ms=7, mew=2)
    handles += [
        Line2D([], [], marker="o", mfc="w", mec="k", ls="", label="stable equilibrium"),
        Line2D([], [], marker="x", color="k", mew=2, ls="", label="unstable equilibria"),
    ]
    ax.legend(handles=handles, fontsize=7, loc="upper left", framealpha=0.9)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title("Fig. 12: domain of convergence at 2500 rpm")
    return Figure(
        save(fig, figdir / "rotor_fig12_basin.png"),
        "Fig. 12 analogue: initial (x, y) displacements (velocities and "
        "currents at their equilibrium values) that converge (green) or "
        f"diverge (pink) at 2500 rpm, {BASIN_GRID[0]} x {BASIN_GRID[1]} grid "
        f"(x = {BASIN_X[0] * 1e3:+.2f} to {BASIN_X[1] * 1e3:+.2f} mm, y offsets "
        f"+-{BASIN_HALF_Y * 1e3:.2f} mm; axes = the sampled window) run in parallel. "
        + _basin_extent_text(bas, conv, gx, gy)
        + f"Converged fraction {np.mean(conv):.2f}.",
    )


def forced_response(t: FourMagnets, eq25):
    """Beyond the paper: the orbit at 2500 rpm under a 25 N rotating unbalance."""
    om25 = 2500.0 * 2 * np.pi / 60
    fr = dy.forced_response(t.model, eq25.state, 2500.0, 25.0 / om25**2, revolutions=40)
    return fr, cmp(
        "four magnets, 2500 rpm: orbit under a 25 N rotating unbalance (y)",
        float(f"{fr.amplitude_y * 1e3:.4g}"),
        None,
        "",
        None,
        "mm",
        f"linearisation {fr.linear_amplitude_y * 1e3:.4g} mm; x amplitude "
        f"{fr.amplitude_x * 1e3:.4g} mm; {fr.outcome}",
    )


def part(figdir, progress) -> tuple[Part, FourMagnets]:
    """The four-magnet part of the section and the analysis."""
    t = analyse()
    out = Part(
        comparisons=[*equilibrium_comparisons(t), centre_comparison(t)],
        tables=[folds_table(t), direction_table(t)],
        figures=[fig9_equilibria(t, figdir), fig10_loci(t, figdir)],
    )
    progress("rotor: four-magnet transients and basin")
    eq25 = dy.equilibria(t.model, 2500.0)[0]
    fig11, comp11 = fig11_transients(t, eq25, figdir)
    bas = basin(t, eq25)
    fig12 = fig12_basin(t, eq25, bas, figdir)
    fr, comp_fr = forced_response(t, eq25)
    out.comparisons += [comp11, comp_fr]
    out.figures += [fig11, fig12]
    out.data["four_magnet"] = {
        "n_equilibria": len(t.equilibria),
        "centre_fold_rpm": t.centre_folds,
        "hopf_rpm": [b.p for b in t.centre_hopf],
        "basin_converged_fraction": bas.converged_fraction,
        "basin": bas.to_dict(),
        "forced_response": fr.to_dict(),
    }
    return out, t
