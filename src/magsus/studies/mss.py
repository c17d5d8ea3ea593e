"""Report section: the Magnetic Stereotaxis System (Meeker 1996, ch 10).

Tables 10.3-10.5 (no, limited and unlimited skid) recomputed from the Table 10.1 coil
geometry with the coil field engine, beside the published values; figures in the style of
Figures 10.3 and 10.4 (current norm versus skid angles); direction maps at a point and
workspace slices of the current norm and worst coil current per newton for each skid mode,
with the singular set of the no-skid problem marked.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from magsus.inverse.skid_map import skid_map
from magsus.reference.meeker1996 import TABLE_10_2_DIRECTIONS, TABLE_10_2_POINTS_CM

REPORT_ORDER = 40
REPORT_TITLE = "Magnetic stereotaxis (Meeker 1996, ch 10)"

MODES = ("none", "limited", "unlimited")
MODE_LABEL = {"none": "no skid", "limited": "limited skid (20 deg)",
              "unlimited": "unlimited skid"}


def _comparisons(data: dict) -> list:
    """Tables 10.3-10.5: every published current, alpha, cost and skid angle."""
    return (_no_skid_comparisons(data) + _limited_skid_comparisons(data)
            + _unlimited_skid_comparisons(data))


def _no_skid_comparisons(data: dict) -> list:
    """Table 10.3: no-skid currents and alpha."""
    from magsus.report import Comparison

    out = []
    order = data["coil_order"]
    for r in data["tables"]["10.3"]:
        ex = r["example"]
        if r["published"] is not None:
            for j, c in enumerate(order):
                pub = float(r["published"][j])
                ours = float(r["ours"][j])
                ok = abs(ours / pub - 1) <= 0.03
                note = ""
                if ex == "1.1" and c == "-Y":
                    note = ("G nearly singular (sigma ratio 6.5e-3): rounding of the printed "
                            "point alone moves this current by up to 8 %; within 3 % of the "
                            "largest current of the row")
                out.append(Comparison(f"Table 10.3 ex {ex}, {c} current", ours, pub, "3 %",
                                      ok, "A/N", note))
        a, ap = float(r["alpha"]), float(r["alpha_published"])
        out.append(Comparison(
            f"Table 10.3 ex {ex}, alpha" + (" (eq 10.15, no aligned solution)"
                                             if ex == "1.6" else ""),
            a, ap, "max(0.1, 2 %)", abs(a - ap) <= max(0.1, 0.02 * abs(ap)), "T/N",
            "status " + r["status"]))
    return out


def _limited_skid_comparisons(data: dict) -> list:
    """Table 10.4: limited-skid cost i'i (ours at most the published + 1 %)."""
    from magsus.report import Comparison

    out = []
    for r in data["tables"]["10.4"]:
        ex = r["example"]
        out.append(Comparison(
            f"Table 10.4 ex {ex}, i'i (ours at most published + 1 %)", float(r["cost"]),
            float(r["cost_published"]), "<= +1 %", r["cost"] <= 1.01 * r["cost_published"],
            "(A/N)^2", f"ours {r['cheaper_by_pct']:.1f} % cheaper; skid {r['skid_deg']:.2f} deg"
            f" (published {r['skid_published']}); alpha {r['alpha']:.3g} T/N "
            f"(published {r['alpha_published']}); "
            + (f"the published currents, evaluated in our model on the seed aligned with their "
               f"field, give the 1 N force to within {r['published_force_error']:.3f} N"
               if r["alpha_published"] > 0 else
               "published alpha = 0: their field at the seed vanishes, so the seed "
               "orientation, hence the force, of the published currents cannot be checked")))
    return out


def _unlimited_skid_comparisons(data: dict) -> list:
    """Table 10.5: unlimited-skid currents (sign of the vector matched), alpha, skid angle."""
    from magsus.report import Comparison

    out = []
    order = data["coil_order"]
    for r in data["tables"]["10.5"]:
        ex = r["example"]
        pubv = np.array(r["published"], float)
        if ex == "3.2":
            pubv[5] = 290.0
        scale = np.max(np.abs(pubv))
        for j, c in enumerate(order):
            pub = float(pubv[j])
            ours = float(r["ours"][j])
            ok = abs(ours - pub) <= 0.02 * abs(pub) if pub != 0 else abs(ours) <= 0.02 * scale
            note = "printed 2290: print error, physics gives ~290" if (ex == "3.2" and j == 5) \
                else ""
            if not ok and abs(ours - pub) <= 0.02 * scale:
                note = "small entry: within 2 % of the largest current of the row"
            out.append(Comparison(f"Table 10.5 ex {ex}, {c} current (sign of vector matched)",
                                  ours, pub, "2 %", ok, "A/N", note))
        a, ap = float(r["alpha"]), float(r["alpha_published"])
        out.append(Comparison(f"Table 10.5 ex {ex}, alpha", a, ap, "1 %",
                              abs(a / ap - 1) <= 0.01, "T/N"))
        s_, sp = float(r["skid_deg"]), float(r["skid_published"])
        out.append(Comparison(f"Table 10.5 ex {ex}, skid angle", s_, sp, "0.5 deg",
                              abs(s_ - sp) <= 0.5, "deg",
                              f"{r['n_minima']} distinct local minima (up to sign)"))
    return out


def _tables(data: dict) -> list:
    """Tables 10.3-10.5, ours beside the published rows."""
    return [_table_10_3(data), _table_10_4(data), _table_10_5(data)]


def _table_10_3(data: dict):
    """Table 10.3: no-skid currents and alpha, ours and published."""
    from magsus.report import Table

    rows = []
    for r in data["tables"]["10.3"]:
        o = ["-" if not np.isfinite(x) else round(float(x)) for x in r["ours"]]
        p = r["published"] or ["-"] * 6
        rows.append((r["example"], "ours", *o, round(float(r["alpha"]), 3), r["status"]))
        rows.append(("", "published", *p, r["alpha_published"], ""))
    return Table("Table 10.3: no-skid currents, A/N",
                 ("#", "", *data["coil_order"], "alpha T/N", "status"), tuple(rows))


def _table_10_4(data: dict):
    """Table 10.4: limited-skid currents, alpha, skid angle and cost, ours and published."""
    from magsus.report import Table

    rows = []
    for r in data["tables"]["10.4"]:
        rows.append((r["example"], "ours", *[round(float(x)) for x in r["ours"]],
                     round(float(r["alpha"]), 3), round(float(r["skid_deg"]), 2),
                     f"{r['cost']:.4g}", r["status"]))
        rows.append(("", "published", *[int(x) for x in r["published"]], r["alpha_published"],
                     r["skid_published"], f"{r['cost_published']:.4g}",
                     f"ours {r['cheaper_by_pct']:.1f} % cheaper"))
    return Table("Table 10.4: limited-skid (20 deg) currents, A/N",
                 ("#", "", *data["coil_order"], "alpha T/N", "skid deg", "i'i", "note"),
                 tuple(rows),
                 note="Ours: grid of 0.5 deg over the whole cone refined by SLSQP from the "
                 "4 best separated grid minima; the dissertation searched a coarser grid.")


def _table_10_5(data: dict):
    """Table 10.5: unlimited-skid currents, alpha and skid angle, ours and published."""
    from magsus.report import Table

    rows = []
    for r in data["tables"]["10.5"]:
        rows.append((r["example"], "ours", *[round(float(x)) for x in r["ours"]],
                     round(float(r["alpha"]), 3), round(float(r["skid_deg"]), 2),
                     r["n_minima"]))
        rows.append(("", "published", *[int(x) for x in r["published"]], r["alpha_published"],
                     r["skid_published"], ""))
    return Table("Table 10.5: unlimited-skid currents, A/N (sign of the whole vector "
                 "matched to the published one)",
                 ("#", "", *data["coil_order"], "alpha T/N", "skid deg", "distinct minima"),
                 tuple(rows), note="Row 3.2 +Z is printed 2290; the physics gives ~290.")


def _skid_figure(m, title: str, path: Path, cone_deg: float | None = None,
                 best: tuple[float, float] | None = None, published_deg: float | None = None):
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
        ax.plot(cone_deg * np.cos(t), cone_deg * np.sin(t), "r--", lw=1,
                label=f"skid cone {cone_deg:g} deg")
    if published_deg:
        t = np.linspace(0, 2 * np.pi, 200)
        ax.plot(published_deg * np.cos(t), published_deg * np.sin(t), ":", color="orange",
                lw=1, label=f"published skid {published_deg:g} deg")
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
    fig.suptitle(f"Current norm per newton over force directions at ({pt}) cm "
                 "(white lines: no-skid singular set det G = 0; grey: no aligned solution)",
                 fontsize=9)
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
        fig.colorbar(pc, ax=row, label=("log10 median |i|" if what == "norm" else
                                        "log10 median max|i_k|") + " (A/N)")
    fig.suptitle(("Current norm" if what == "norm" else "Worst coil current") +
                 f" per newton, median over {len(slices[0].directions)} force directions "
                 "(cyan x: some direction has no-skid sigma_min/sigma_max < 1e-3)",
                 fontsize=9)
    return save(fig, path)


def _helmet_table(stats) -> Any:
    """Ch 11 (more coils): six- against eight-coil helmets over random operating cases."""
    from magsus.report import Table

    rows = []
    for h in stats:
        rows.append((h.name, h.n_coils, round(h.total_turns), f"{100 * h.no_aligned_fraction:.2f}",
                     f"{100 * h.ill_conditioned_fraction:.2f}", f"{h.min_sigma_ratio:.2g}",
                     *[round(x) for x in h.no_skid_norm_pct], round(h.no_skid_worst_pct[1]),
                     *[round(x) for x in h.unlimited_norm_pct[:2]]))
    return Table(
        f"Helmets compared over {stats[0].samples} random (point, direction) cases of the "
        "operating region (no skid) and the first "
        f"{stats[0].unlimited_samples} of them (unlimited skid); currents per newton, A/N",
        ("helmet", "coils", "turns", "no aligned solution %", "sigma ratio < 1e-3 %",
         "min sigma ratio", "no-skid |i| p50", "p90", "p99", "no-skid worst coil p90",
         "unlimited |i| p50", "p90"), tuple(rows),
        note="mss-corners: eight coils with the MSS Z-coil winding on the cube diagonals, "
        "32 cm out (magsus/data/mss-corners.toml); an illustration of Meeker (1996) ch 11, not "
        "a seed design. More coils: the no-skid inverse is the minimum-norm solution of the "
        "6 x n system (eqs 10.8-10.16 with the pseudo-inverse).")


def _helmet_figure(stats, path: Path):
    """Distribution of the current norm per newton for each helmet (no and unlimited skid)."""
    from magsus.plotting import new_figure, save

    fig, ax = new_figure(size=(7.0, 4.2))
    for h, c in zip(stats, ("C0", "C3")):
        for v, ls, what in ((h.no_skid_norms, "-", "no skid"),
                            (h.unlimited_norms, "--", "unlimited skid")):
            v = np.sort(np.where(np.isfinite(v), v, np.inf))
            ax.plot(v, np.arange(1, v.size + 1) / v.size, ls, color=c,
                    label=f"{h.name} ({h.n_coils} coils), {what}")
    ax.set_xscale("log")
    ax.set_xlabel("current norm |i| per newton, A/N")
    ax.set_ylabel("fraction of cases")
    ax.set_title("Current per newton over random operating points: six versus eight coils",
                 fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    return save(fig, path)


def _fig_10_3(system, figdir: Path):
    """Figure 10.3 style: no-skid current norm around the force direction of example 1.2."""
    from magsus.report import Figure
    from magsus.systems import stereotaxis as mw

    B, D = mw.dipole_matrices(system, TABLE_10_2_POINTS_CM / 100)
    F = TABLE_10_2_DIRECTIONS
    m3 = skid_map(B[1], D[1], system.seed_moment, F[1], extent_deg=45.0, n=121,
                     rotate="force")
    return Figure(_skid_figure(
        m3, "No-skid current norm, force direction of example 1.2 rotated by (eps1, eps2)",
        figdir / "mss_fig10_3.png"),
        "Style of Figure 10.3: 2-norm of the no-skid currents (A/N) for the force direction of "
        "example 1.2 rotated by eps1, eps2 (eq 10.20), with the singular set det G = 0 "
        "(white): the nominal direction (+) is regular but singular directions lie close by.")


def _fig_10_4(system, data: dict, figdir: Path):
    """Figure 10.4 style: limited-skid current norm over the seed orientation, example 2.1."""
    from magsus.report import Figure
    from magsus.systems import stereotaxis as mw

    B, D = mw.dipole_matrices(system, TABLE_10_2_POINTS_CM / 100)
    F = TABLE_10_2_DIRECTIONS
    lim21 = data["tables"]["10.4"][0]
    m4 = skid_map(B[0], D[0], system.seed_moment, F[0], extent_deg=20.0, n=121,
                     rotate="field")
    return Figure(_skid_figure(
        m4, "Limited skid: current norm vs dipole orientation, example 2.1",
        figdir / "mss_fig10_4.png", cone_deg=20.0, best=tuple(lim21["eps_deg"]),
        published_deg=19.9),
        "Style of Figure 10.4: 2-norm of the currents (A/N) for the force of example 2.1 with "
        "the seed held at orientation eps1, eps2 (eq 10.23). The no-skid orientation (+) lies "
        "next to a ridge of singularities; the optimum (star) is near the edge of the cone.")


def _fig_directions(dm, figdir: Path):
    """Beyond ch 10: current norm over all force directions at example 1.2's point."""
    from magsus.report import Figure

    return Figure(_direction_figure(dm, figdir / "mss_directions.png"),
                  "Current norm per newton over all force directions at the point of "
                  "example 1.2, for each skid mode (limited: 2-degree grid over the cone; "
                  "unlimited: Newton from 16 starts per direction; grey: no start "
                  "converged).")


def _figs_workspace(slices, figdir: Path) -> list:
    """Beyond ch 10: current norm and worst coil current per newton over two workspace
    planes (z = 0, y = 0), per skid mode."""
    from magsus.report import Figure

    return [Figure(_slice_figure(slices, "norm", figdir / "mss_workspace_norm.png"),
                   "Median over 16 force directions in general position of the current "
                   "norm per newton on the planes z = 0 and y = 0 of the operating region, "
                   "per skid mode; cyan x: points where one of the directions is (nearly) "
                   "singular for the no-skid problem (sigma ratio < 1e-3); grey: more than "
                   "half of the directions have no aligned solution (on the coordinate "
                   "axes, where two mirror planes of the helmet meet, G is singular for "
                   "every direction)."),
            Figure(_slice_figure(slices, "worst", figdir / "mss_workspace_worst.png"),
                   "As above for the worst (largest) coil current per newton; the 100 A "
                   "limit divided by this is the largest force available.")]


def _fig_helmets(helmets, figdir: Path):
    """Ch 11 (more coils): current per newton over random cases, six against eight coils."""
    from magsus.report import Figure

    return Figure(_helmet_figure(helmets, figdir / "mss_helmets.png"),
                  "Distribution of the current norm per newton over 4000 random seed "
                  "positions and force directions of the operating region (no skid) and "
                  "400 of them (unlimited skid), for the six-coil MSS and an eight-coil "
                  "helmet on the cube diagonals. The eight coils sit farther out, so the "
                  "median case costs more, but the singular and ill-conditioned cases "
                  "that make the long tail of the six-coil helmet become much rarer "
                  "(Meeker 1996, ch 11; the curves of the six-coil helmet stop below 1 "
                  "where no aligned solution exists).")


def _direction_stats(dm) -> dict[str, Any]:
    """Per skid mode: median, finite fraction and largest finite current norm of the
    direction map."""
    out: dict[str, Any] = {}
    for m in MODES:
        v = dm.norm[m]
        out[m] = {"median": float(np.median(v)),
                  "finite_fraction": float(np.mean(np.isfinite(v))),
                  "max_finite": float(np.max(v[np.isfinite(v)]))}
    return out


def _summary(comps: list) -> str:
    """The section summary: what is computed, the conventions and the tally."""
    from magsus.report.model import tally

    n_fail = tally(comps)[1]
    return (
        "Coil currents per newton that pull the MSS seed (0.016 A m^2) with no skid "
        "(eqs 10.5-10.16), limited skid (eqs 10.17-10.24) and unlimited skid (eqs 10.1-10.4), "
        "recomputed from the Table 10.1 geometry with the coil field engine. Conventions: coil "
        "order -X +X -Y +Y -Z +Z; positive current makes the field at the centre point from the "
        "coil towards the centre; coil faces 45.69/29.38 cm apart are the inner faces; "
        "currents per turn; alpha in T/N with b = -alpha f_d; physical current "
        "i = iota |B iota|/gamma (eq 4.13 corrected). "
        f"{len(comps) - n_fail} of {len(comps)} comparisons within tolerance.")


NOTES = (
    "Example 1.1 is nearly singular (sigma_min/sigma_max = 6.5e-3 on the row-scaled G): "
    "its -Y current is 4.4 % "
    "above the printed value (3 % asked); rounding of the printed test point alone moves "
    "it by up to 8 %.",
    "Example 1.6: the printed direction lies within 6e-5 (relative singular value) of the "
    "singular set; with the rank tolerance 1e-4 it is treated as rank 5 and eq 10.15 gives "
    "alpha = -4.16 T/N: no properly aligned solution, as in the text.",
    "Table 10.4: our search over the whole 20-degree cone finds cheaper orientations than "
    "the published ones, notably 2.2 (29 %) and 2.4 (25 %).",
    "Table 10.5: four small entries (3.3 -X and +Y, 3.4 +Y, 3.6 -Z) differ by 2.0-2.9 %; all "
    "are within 2 % of the largest current of their row. Row 3.2 +Z printed 2290 is a "
    "print error for ~290 (the printed vector does not produce the force).",
    "Other readings of Table 10.1 were tried and each fits worse than the printed one "
    "(largest Table 10.3 / 10.5 current error): face gap between coil centres (1054 % / "
    "89 %) or outer faces (677 % / 198 %); one filament loop at the mean radius (36 % / "
    "6.2 %), a current sheet (20 % / 8.7 %) or a flat disc (32 % / 15 %) instead of the "
    "thick winding; turns rounded to whole layers of a 207.2 turns/cm^2 winding (2.4-3.6 % "
    "/ 2.3-6.2 %). A free least-squares fit of three global parameters (X/Y coils 2.3 mm "
    "closer, 1.7 % fewer X/Y and 0.8 % fewer Z turns) would bring every entry within "
    "tolerance and the 1.5 alpha to 0.855, which points to a slightly different field model "
    "in the original, but no reading of the table gives it, so it is not adopted.",
    "Unlimited skid: currents are defined up to the sign of the whole vector (-i gives the "
    "same force with the seed turned over, skid angle 180 deg minus); we return the sign "
    "with skid <= 90 deg and compare with the published sign.",
)
"""The repairs and readings of ch 10 the section states."""


def _helmet_note(helmets) -> str:
    """Ch 11 (more coils remove the symmetry singularities): six against eight coils."""
    return (
        f"Beyond the text (ch 11: more coils would remove the symmetry singularities): over "
        f"the same {helmets[0].samples} random cases the six-coil MSS has no aligned no-skid "
        f"solution in {100 * helmets[0].no_aligned_fraction:.1f} % and is ill-conditioned "
        f"(sigma ratio < 1e-3) in {100 * helmets[0].ill_conditioned_fraction:.1f} %; the "
        f"eight-coil corner helmet in {100 * helmets[1].no_aligned_fraction:.1f} % and "
        f"{100 * helmets[1].ill_conditioned_fraction:.1f} %. Its 99th-percentile no-skid "
        f"current is {helmets[0].no_skid_norm_pct[2] / helmets[1].no_skid_norm_pct[2]:.1f}x "
        f"lower, its median {helmets[1].no_skid_norm_pct[0] / helmets[0].no_skid_norm_pct[0]:.1f}x "
        "higher (coils 32 cm out against 16.6-26.4 cm). Symmetric helmets keep symmetry "
        "singularities: example 1.5's plane is a mirror plane of both, where G is rank 5 and "
        "eqs 10.15-10.16 realign.")


def _quiet(msg: str) -> None:
    """No progress output."""


def report_section(figdir: Path, progress: Callable[[str], None] | None = None):
    """The Magnetic stereotaxis section of ``magsus report``."""
    from magsus.inverse import skid as st
    from magsus.report import Section
    from magsus.systems import stereotaxis as mw

    say = progress or _quiet
    figdir = Path(figdir)
    system = mw.load_mss()
    say("MSS: Tables 10.3-10.5")
    data = mw.table_data(system)
    comps = _comparisons(data)
    tables = _tables(data)
    say("MSS: skid-angle maps (Figures 10.3, 10.4)")
    figs = [_fig_10_3(system, figdir), _fig_10_4(system, data, figdir)]
    say("MSS: direction maps")
    dm = mw.direction_map(TABLE_10_2_POINTS_CM[1], system, ntheta=31, nphi=60,
                          n_starts=16)
    figs.append(_fig_directions(dm, figdir))
    say("MSS: workspace slices")
    slices = [mw.workspace_slice("z", 0.0, n=9, system=system, n_starts=6),
              mw.workspace_slice("y", 0.0, n=9, system=system, n_starts=6)]
    figs += _figs_workspace(slices, figdir)
    say("MSS: six- and eight-coil helmets over the operating region")
    helmets = [mw.helmet_statistics(mw.load_mss(name), samples=4000, unlimited_samples=400)
               for name in ("mss", "mss-corners")]
    tables.append(_helmet_table(helmets))
    figs.append(_fig_helmets(helmets, figdir))
    return Section(
        title=REPORT_TITLE, summary=_summary(comps), comparisons=tuple(comps),
        tables=tuple(tables), figures=tuple(figs), notes=(*NOTES, _helmet_note(helmets)),
        data={"tables": data["tables"], "direction_map_stats": _direction_stats(dm),
              "helmets": [{k: v for k, v in h.to_dict().items()
                           if k not in ("no_skid_norms", "unlimited_norms")} for h in helmets],
              "rank_rtol": st.DEFAULT_RANK_RTOL})
