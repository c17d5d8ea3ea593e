"""The figures of the stereotaxis section: current norm versus skid angles (Figs 10.3, 10.4),
direction maps, workspace slices and helmet statistics.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from magsus.inverse.skid_map import skid_map
from magsus.reference.meeker1996 import TABLE_10_2_DIRECTIONS, TABLE_10_2_POINTS_CM
from magsus.studies.mss.comparisons import MODE_LABEL, MODES


def _skid_figure(
    m,
    title: str,
    path: Path,
    cone_deg: float | None = None,
    best: tuple[float, float] | None = None,
    published_deg: float | None = None,
):
    """Figures 10.3/10.4 style: log current norm over the skid angles, singular set marked."""
    from magsus.plotting import new_figure, save

    fig, ax = new_figure(size=(5.6, 4.6))
    ax.set_facecolor("0.75")
    norm = np.where(np.isfinite(m.norm), m.norm, np.nan)
    E1, E2 = np.meshgrid(m.eps1_deg, m.eps2_deg, indexing="ij")
    pc = ax.pcolormesh(E1, E2, np.log10(norm), shading="auto", cmap="viridis")
    fig.colorbar(pc, ax=ax, label="log10 |i|  (A/N)")
    ax.contour(E1, E2, m.det, levels=[0.0], colors="w", linewidths=1.0)
    ax.plot([], [], "w-", label="singular set (det G = 0)")
    ax.fill([], [], color="0.75", label="no aligned solution")
    if cone_deg:
        t = np.linspace(0, 2 * np.pi, 200)
        ax.plot(
            cone_deg * np.cos(t),
            cone_deg * np.sin(t),
            "r--",
            lw=1,
            label=f"skid cone {cone_deg:g} deg",
        )
    if published_deg:
        t = np.linspace(0, 2 * np.pi, 200)
        ax.plot(
            published_deg * np.cos(t),
            published_deg * np.sin(t),
            ":",
            color="orange",
            lw=1,
            label=f"published skid {published_deg:g} deg",
        )
    if best is not None:
        ax.plot(*best, "r*", ms=12, label="our optimum")
    ax.plot(0, 0, "k+", ms=10)
    ax.set_xlabel("eps1 (deg)")
    ax.set_ylabel("eps2 (deg)")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="lower left")
    ax.set_aspect("equal")
    return save(fig, path)


def _direction_figure(dm, path: Path):
    """Log current norm over the force directions at one point, one panel per skid mode."""
    from magsus.plotting import new_figure, save

    fig, axs = new_figure(1, 3, size=(12.5, 3.8))
    P, T = np.meshgrid(dm.phi_deg, dm.theta_deg)
    vals = [np.log10(np.where(np.isfinite(dm.norm[m]), dm.norm[m], np.nan)) for m in MODES]
    lo = np.nanmin([np.nanmin(v) for v in vals])
    hi = np.nanpercentile(vals[0], 95)
    for ax, m, v in zip(axs, MODES, vals):
        ax.set_facecolor("0.75")
        pc = ax.pcolormesh(P, T, v, shading="auto", cmap="viridis", vmin=lo, vmax=hi)
        ax.contour(P, T, dm.det, levels=[0.0], colors="w", linewidths=0.8)
        ax.set_title(f"{MODE_LABEL[m]}", fontsize=9)
        ax.set_xlabel("force azimuth phi (deg)")
        ax.invert_yaxis()
    axs[0].set_ylabel("force polar angle theta (deg)")
    fig.colorbar(pc, ax=axs, label="log10 |i|  (A/N)")
    pt = ", ".join(f"{v:g}" for v in dm.point_cm)
    fig.suptitle(
        f"Current norm per newton over force directions at ({pt}) cm "
        "(white lines: no-skid singular set det G = 0; grey: no aligned solution)",
        fontsize=9,
    )
    return save(fig, path)


def _slice_figure(slices, what: str, path: Path):
    """Median current norm or worst coil current over workspace planes, per skid mode."""
    from magsus.plotting import new_figure, save

    fig, axs = new_figure(len(slices), 3, size=(12.5, 3.6 * len(slices)), squeeze=False)
    allv = np.concatenate([np.log10(sl.median(m, what)).ravel() for sl in slices for m in MODES])
    allv = allv[np.isfinite(allv)]
    lo, hi = float(np.min(allv)), float(np.percentile(allv, 98))
    for row, sl in zip(axs, slices):
        names = [a for a in "xyz" if a != sl.plane]
        U, V = np.meshgrid(sl.u_cm, sl.v_cm, indexing="ij")
        sing = np.any(sl.sigma_ratio < 1e-3, axis=-1)
        for ax, m in zip(row, MODES):
            v = np.log10(sl.median(m, what))
            v = np.where(np.isfinite(v), v, np.nan)
            ax.set_facecolor("0.75")
            pc = ax.pcolormesh(U, V, v, shading="auto", cmap="magma", vmin=lo, vmax=hi)
            if m == "none" and np.any(sing):
                ax.plot(U[sing], V[sing], "cx", ms=4, label="a direction nearly singular")
                ax.legend(fontsize=6, loc="lower left")
            ax.set_title(f"{MODE_LABEL[m]}, {sl.plane} = {sl.value_cm:g} cm", fontsize=9)
            ax.set_xlabel(f"{names[0]} (cm)")
            ax.set_ylabel(f"{names[1]} (cm)")
            ax.set_aspect("equal")
        fig.colorbar(
            pc,
            ax=row,
            label=("log10 median |i|" if what == "norm" else "log10 median max|i_k|") + " (A/N)",
        )
    fig.suptitle(
        ("Current norm" if what == "norm" else "Worst coil current")
        + f" per newton, median over {len(slices[0].directions)} force directions "
        "(cyan x: some direction has no-skid sigma_min/sigma_max < 1e-3)",
        fontsize=9,
    )
    return save(fig, path)


def _helmet_table(stats) -> Any:
    """Ch 11 (more coils): six- against eight-coil helmets over random operating cases."""
    from magsus.report import Table

    rows = []
    for h in stats:
        rows.append(
            (
                h.name,
                h.n_coils,
                round(h.total_turns),
                f"{100 * h.no_aligned_fraction:.2f}",
                f"{100 * h.ill_conditioned_fraction:.2f}",
                f"{h.min_sigma_ratio:.2g}",
                *[round(x) for x in h.no_skid_norm_pct],
                round(h.no_skid_worst_pct[1]),
                *[round(x) for x in h.unlimited_norm_pct[:2]],
            )
        )
    return Table(
        f"Helmets compared over {stats[0].samples} random (point, direction) cases of the "
        "operating region (no skid) and the first "
        f"{stats[0].unlimited_samples} of them (unlimited skid); currents per newton, A/N",
        (
            "helmet",
            "coils",
            "turns",
            "no aligned solution %",
            "sigma ratio < 1e-3 %",
            "min sigma ratio",
            "no-skid |i| p50",
            "p90",
            "p99",
            "no-skid worst coil p90",
            "unlimited |i| p50",
            "p90",
        ),
        tuple(rows),
        note="mss-corners: eight coils with the MSS Z-coil winding on the cube diagonals, "
        "32 cm out (magsus/data/mss-corners.toml); an illustration of Meeker (1996) ch 11, not "
        "a seed design. More coils: the no-skid inverse is the minimum-norm solution of the "
        "6 x n system (eqs 10.8-10.16 with the pseudo-inverse).",
    )


def _helmet_figure(stats, path: Path):
    """Distribution of the current norm per newton for each helmet (no and unlimited skid)."""
    from magsus.plotting import new_figure, save

    fig, ax = new_figure(size=(7.0, 4.2))
    for h, c in zip(stats, ("C0", "C3")):
        for v, ls, what in (
            (h.no_skid_norms, "-", "no skid"),
            (h.unlimited_norms, "--", "unlimited skid"),
        ):
            v = np.sort(np.where(np.isfinite(v), v, np.inf))
            ax.plot(
                v,
                np.arange(1, v.size + 1) / v.size,
                ls,
                color=c,
                label=f"{h.name} ({h.n_coils} coils), {what}",
            )
    ax.set_xscale("log")
    ax.set_xlabel("current norm |i| per newton, A/N")
    ax.set_ylabel("fraction of cases")
    ax.set_title(
        "Current per newton over random operating points: six versus eight coils", fontsize=10
    )
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    return save(fig, path)


def _fig_10_3(system, figdir: Path):
    """Figure 10.3 style: no-skid current norm around the force direction of example 1.2."""
    from magsus.report import Figure
    from magsus.systems import stereotaxis as mw

    B, D = mw.dipole_matrices(system, TABLE_10_2_POINTS_CM / 100)
    F = TABLE_10_2_DIRECTIONS
    m3 = skid_map(B[1], D[1], system.seed_moment, F[1], extent_deg=45.0, n=121, rotate="force")
    return Figure(
        _skid_figure(
            m3,
            "No-skid current norm, force direction of example 1.2 rotated by (eps1, eps2)",
            figdir / "mss_fig10_3.png",
        ),
        "Style of Figure 10.3: 2-norm of the no-skid currents (A/N) for the force direction of "
        "example 1.2 rotated by eps1, eps2 (eq 10.20), with the singular set det G = 0 "
        "(white): the nominal direction (+) is regular but singular directions lie close by.",
    )


def _fig_10_4(system, data: dict, figdir: Path):
    """Figure 10.4 style: limited-skid current norm over the seed orientation, example 2.1."""
    from magsus.report import Figure
    from magsus.systems import stereotaxis as mw

    B, D = mw.dipole_matrices(system, TABLE_10_2_POINTS_CM / 100)
    F = TABLE_10_2_DIRECTIONS
    lim21 = data["tables"]["10.4"][0]
    m4 = skid_map(B[0], D[0], system.seed_moment, F[0], extent_deg=20.0, n=121, rotate="field")
    return Figure(
        _skid_figure(
            m4,
            "Limited skid: current norm vs dipole orientation, example 2.1",
            figdir / "mss_fig10_4.png",
            cone_deg=20.0,
            best=tuple(lim21["eps_deg"]),
            published_deg=19.9,
        ),
        "Style of Figure 10.4: 2-norm of the currents (A/N) for the force of example 2.1 with "
        "the seed held at orientation eps1, eps2 (eq 10.23). The no-skid orientation (+) lies "
        "next to a ridge of singularities; the optimum (star) is near the edge of the cone.",
    )


def _fig_directions(dm, figdir: Path):
    """Beyond ch 10: current norm over all force directions at example 1.2's point."""
    from magsus.report import Figure

    return Figure(
        _direction_figure(dm, figdir / "mss_directions.png"),
        "Current norm per newton over all force directions at the point of "
        "example 1.2, for each skid mode (limited: 2-degree grid over the cone; "
        "unlimited: Newton from 16 starts per direction; grey: no start "
        "converged).",
    )


def _figs_workspace(slices, figdir: Path) -> list:
    """Beyond ch 10: current norm and worst coil current per newton over two workspace
    planes (z = 0, y = 0), per skid mode."""
    from magsus.report import Figure

    return [
        Figure(
            _slice_figure(slices, "norm", figdir / "mss_workspace_norm.png"),
            "Median over 16 force directions in general position of the current "
            "norm per newton on the planes z = 0 and y = 0 of the operating region, "
            "per skid mode; cyan x: points where one of the directions is (nearly) "
            "singular for the no-skid problem (sigma ratio < 1e-3); grey: more than "
            "half of the directions have no aligned solution (on the coordinate "
            "axes, where two mirror planes of the helmet meet, G is singular for "
            "every direction).",
        ),
        Figure(
            _slice_figure(slices, "worst", figdir / "mss_workspace_worst.png"),
            "As above for the worst (largest) coil current per newton; the 100 A "
            "limit divided by this is the largest force available.",
        ),
    ]


def _fig_helmets(helmets, figdir: Path):
    """Ch 11 (more coils): current per newton over random cases, six against eight coils."""
    from magsus.report import Figure

    return Figure(
        _helmet_figure(helmets, figdir / "mss_helmets.png"),
        "Distribution of the current norm per newton over 4000 random seed "
        "positions and force directions of the operating region (no skid) and "
        "400 of them (unlimited skid), for the six-coil MSS and an eight-coil "
        "helmet on the cube diagonals. The eight coils sit farther out, so the "
        "median case costs more, but the singular and ill-conditioned cases "
        "that make the long tail of the six-coil helmet become much rarer "
        "(Meeker 1996, ch 11; the curves of the six-coil helmet stop below 1 "
        "where no aligned solution exists).",
    )
