"""The report section of a user's stereotaxis helmet (Meeker 1996 section 10.2): workspace maps
of the current per newton (norm and worst coil) over the plane through the middle of the
operating region, the singular set over the force directions at a chosen point, and the
current norm versus the skid angles there; the chosen point solved in the three skid modes
and the helmet statistics over its region.

No skid on the workspace and direction maps (eqs 10.5-10.16: the seed held along the force,
the reference cost); the skid-angle map turns the seed orientation inside and beyond the
file's skid cone (eq 10.23).
"""

from __future__ import annotations

import numpy as np

from magsus.report import interactive as ip
from magsus.report.systems import WIDTH, Context, figure, saved, table
from magsus.studies.parts import Part

DEFAULT_OFFSET = (0.35, 0.25, -0.3)
"""Default chosen point: the region centre moved by these fractions of its half widths (a
point in general position: on the symmetry planes of a helmet G is singular)."""

DEFAULT_DIRECTION = (0.736, -0.624, 0.259)
"""Default force direction at the chosen point (normalized; in general position)."""

MODE_LABEL = {"none": "no skid", "limited": "limited skid", "unlimited": "unlimited skid"}

SINGULAR_RATIO = 1e-3
"""sigma_min/sigma_max of the no-skid G below which a case counts as (nearly) singular."""


def default_point(helmet) -> np.ndarray:
    """The default chosen point, m (:data:`DEFAULT_OFFSET`)."""
    reg = np.array([helmet.region.x, helmet.region.y, helmet.region.z], float)
    centre, half = reg.mean(axis=1), 0.5 * (reg[:, 1] - reg[:, 0])
    return centre + np.asarray(DEFAULT_OFFSET) * half


def _centre_z(helmet) -> float:
    return 0.5 * (helmet.region.z[0] + helmet.region.z[1])


def _workspace(helmet, ws, what: str, point: np.ndarray, ctx: Context):
    """Median over 16 force directions of the current norm (``what="norm"``) or the worst
    coil current (``"worst"``) per newton, over the plane z = const of the region."""
    from matplotlib.colors import LogNorm

    u, v = ws.u_cm / 100, ws.v_cm / 100
    med = ws.median("none", what)
    med = np.where(np.isfinite(med), med, np.nan)
    U, V = np.meshgrid(u, v, indexing="ij")
    fig, ax = figure((WIDTH, 4.8))
    ax.set_facecolor("0.75")
    good = med[np.isfinite(med)]
    norm = (
        LogNorm(vmin=float(good.min()), vmax=float(np.percentile(good, 98))) if good.size else None
    )
    pc = ax.pcolormesh(U, V, med, norm=norm, cmap="magma", shading="auto")
    label = "|i| per newton" if what == "norm" else "worst coil current per newton"
    fig.colorbar(pc, ax=ax, label=f"median {label}, A/N")
    ax.plot(point[0], point[1], "w*", ms=12, mec="k", label="chosen point (its x, y)")
    ax.set_aspect("equal")
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    z = ws.value_cm / 100
    ax.set_title(("|i|" if what == "norm" else "Worst coil") + f" per newton, z = {z:.3g} m")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14))
    twin = ip.spec(
        [
            ip.heatmap(
                u, v, np.log10(med).T, f"log10 {label} (A/N)", "log10 A/N", colorscale="Magma"
            )
        ],
        {
            **ip.layout(f"Median {label}, z = {z:.3g} m", "x, m", "y, m"),
            "yaxis": {"title": {"text": "y, m"}, "scaleanchor": "x"},
        },
    )
    return saved(
        ctx,
        fig,
        f"workspace_{what}",
        f"Median over {len(ws.directions)} force directions in general position of the "
        f"{label} (A/N) with no skid, over the plane z = {z:.3g} m of the operating region "
        "(grey: most directions have no aligned solution, as on the symmetry planes of a "
        "helmet). The coil limit divided by the worst coil current is the largest force "
        "available.",
        twin,
    )


def _norm_map(fig, ax, X, Y, norm, det) -> None:
    """log10 of the current norm per newton (A/N) on a grey ground (no solution), with the
    singular set det G = 0 in cyan when det is defined (six coils)."""
    ax.set_facecolor("0.75")
    pc = ax.pcolormesh(X, Y, np.log10(norm), shading="auto", cmap="viridis")
    fig.colorbar(pc, ax=ax, label="log10 |i| per newton (A/N)")
    if np.all(np.isfinite(det)):
        ax.contour(X, Y, det, levels=[0.0], colors="c", linewidths=1.2)
        ax.plot([], [], "c-", label="singular set det G = 0")


def _directions(helmet, point: np.ndarray, fdir: np.ndarray, ctx: Context, part: Part):
    """log10 current norm over all force directions at the chosen point, with the singular
    set (det G = 0 for six coils; sigma ratio below the threshold otherwise)."""
    from magsus.systems.stereotaxis import direction_map

    dm = direction_map(100 * point, helmet, ntheta=37, nphi=72, modes=("none",))
    P, T = np.meshgrid(dm.phi_deg, dm.theta_deg)
    norm = np.where(np.isfinite(dm.norm["none"]), dm.norm["none"], np.nan)
    fig, ax = figure((WIDTH, 4.6))
    _norm_map(fig, ax, P, T, norm, dm.det)
    sing = dm.sigma_ratio < SINGULAR_RATIO
    if np.any(sing):
        ax.plot(P[sing], T[sing], "c.", ms=3, label=f"sigma ratio < {SINGULAR_RATIO:g}")
    th = float(np.degrees(np.arccos(np.clip(fdir[2], -1, 1))))
    ph = float(np.degrees(np.arctan2(fdir[1], fdir[0])) % 360)
    ax.plot(ph, th, "r*", ms=12, mec="k", label="chosen direction")
    ax.set_xlim(0, 360)
    ax.set_xticks(range(0, 361, 60))
    ax.invert_yaxis()
    ax.set_xlabel("force azimuth phi, deg")
    ax.set_ylabel("force polar angle theta, deg")
    ax.set_title("No skid: |i| per newton by direction")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=2)
    part.data["direction_map"] = {
        "point_m": point,
        "singular_fraction": float(np.mean(sing)),
        "no_aligned_fraction": float(np.mean(~np.isfinite(dm.norm["none"]))),
        "median_A_per_N": float(np.median(dm.norm["none"])),
    }
    twin = ip.spec(
        [ip.heatmap(dm.phi_deg, dm.theta_deg, np.log10(norm), "log10 |i| (A/N)", "log10 A/N")],
        {
            **ip.layout(
                "No-skid current norm over force directions",
                "azimuth phi, deg",
                "polar angle theta, deg",
            ),
            "yaxis": {"title": {"text": "polar angle theta, deg"}, "autorange": "reversed"},
        },
    )
    return saved(
        ctx,
        fig,
        "directions",
        f"The singular set at the chosen point ({', '.join(f'{c:.3g}' for c in point)}) m: "
        "no-skid current norm per newton (log10 A/N) "
        "over every force direction (polar angle from +z, azimuth from +x); cyan: the "
        "directions where G (eq 10.9) is singular and the seed cannot be pulled with its "
        "field along the force (grey: no aligned solution); red star: the chosen direction.",
        twin,
    )


def _skid(helmet, point: np.ndarray, fdir: np.ndarray, limited, ctx: Context):
    """Current norm versus the seed orientation (skid angles eps1, eps2) at the chosen point
    and direction (Figure 10.4 style), with the skid cone and the limited-skid optimum."""
    from magsus.inverse.skid_map import skid_map
    from magsus.systems.stereotaxis import dipole_matrices

    cone = float(helmet.default_skid_deg)
    ext = max(30.0, 1.5 * cone)
    B, D = dipole_matrices(helmet, point[None, :])
    m = skid_map(B[0], D[0], helmet.seed_moment, fdir, ext, n=121, alpha_min=helmet.alpha_min)
    norm = np.where(np.isfinite(m.norm), m.norm, np.nan)
    E1, E2 = np.meshgrid(m.eps1_deg, m.eps2_deg, indexing="ij")
    fig, ax = figure((WIDTH, 5.0))
    _norm_map(fig, ax, E1, E2, norm, m.det)
    t = np.linspace(0, 2 * np.pi, 200)
    ax.plot(cone * np.cos(t), cone * np.sin(t), "r--", lw=1, label=f"skid cone {cone:g} deg")
    if limited is not None and limited.eps_deg is not None and limited.ok:
        ax.plot(*limited.eps_deg, "r*", ms=12, mec="k", label="limited-skid optimum")
    ax.plot(0, 0, "k+", ms=10, label="no skid")
    ax.set_aspect("equal")
    ax.set_xlabel("skid angle eps1, deg")
    ax.set_ylabel("skid angle eps2, deg")
    ax.set_title("|i| per newton by seed orientation")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncols=2)
    twin = ip.map_spec(
        ip.heatmap(m.eps1_deg, m.eps2_deg, np.log10(norm).T, "log10 |i| (A/N)", "log10 A/N"),
        "Current norm versus skid angles",
        "eps1, deg",
        "eps2, deg",
    )
    return saved(
        ctx,
        fig,
        "skid_angles",
        "Current norm per newton (log10 A/N) at the chosen point and force direction with the "
        "seed held at the orientation (eps1, eps2) away from the force (eq 10.23; cf. "
        "Figure 10.4); dashed: the file's skid cone; star: the cheapest orientation inside "
        "it; cyan: the singular set.",
        twin,
    )


def _point_table(helmet, sols: dict):
    names = list(helmet.coil_names)
    rows = []
    for mode, s in sols.items():
        cur = np.asarray(s.currents, float)
        rows.append(
            (
                MODE_LABEL[mode],
                s.status,
                float(np.sqrt(s.cost)) if np.isfinite(s.cost) else None,
                s.skid_angle_deg,
                *[float(c) for c in cur],
            )
        )
    return table(
        "Currents per newton at the chosen point, three skid modes",
        ("skid", "status", "|i| (A/N)", "skid angle (deg)", *[f"{n} (A/N)" for n in names]),
        rows,
        "no skid: the seed held along the force (eqs 10.5-10.16); limited: the cheapest "
        "orientation inside the file's skid cone (eqs 10.17-10.24); unlimited: the seed free "
        "to turn (eqs 10.1-10.4).",
    )


def _stats_table(stats):
    pct = ("p50", "p90", "p99")
    rows = [
        ("random (point, direction) cases", stats.samples, ""),
        ("no aligned no-skid solution", 100 * stats.no_aligned_fraction, "%"),
        (
            f"ill-conditioned (sigma ratio < {SINGULAR_RATIO:g})",
            100 * stats.ill_conditioned_fraction,
            "%",
        ),
        ("smallest sigma ratio", stats.min_sigma_ratio, ""),
        *[(f"no-skid |i| {p}", v, "A/N") for p, v in zip(pct, stats.no_skid_norm_pct)],
        *[(f"no-skid worst coil {p}", v, "A/N") for p, v in zip(pct, stats.no_skid_worst_pct)],
        *[(f"unlimited-skid |i| {p}", v, "A/N") for p, v in zip(pct, stats.unlimited_norm_pct)],
    ]
    return table("Helmet statistics over the operating region", ("quantity", "value", "unit"), rows)


def helmet_part(helmet, ctx: Context) -> tuple[Part, str]:
    """Figures, tables and numbers of a stereotaxis helmet; and the section summary."""
    import magsus
    from magsus.systems.stereotaxis import workspace_slice

    part = Part()
    opts = ctx.options
    point = np.asarray(opts.point_m if opts.point_m is not None else default_point(helmet))
    fdir = np.asarray(opts.direction if opts.direction is not None else DEFAULT_DIRECTION, float)
    fdir = fdir / np.linalg.norm(fdir)
    sols = {
        mode: magsus.analyze(helmet, point=point, direction=fdir, skid=spec)
        for mode, spec in (
            ("none", "none"),
            ("limited", f"limited:{helmet.default_skid_deg:g}"),
            ("unlimited", "unlimited"),
        )
    }
    stats = magsus.analyze(helmet, samples=2000)
    ws = workspace_slice("z", 100 * _centre_z(helmet), n=13, system=helmet, modes=("none",))
    part.figures += [
        _workspace(helmet, ws, "norm", point, ctx),
        _workspace(helmet, ws, "worst", point, ctx),
        _directions(helmet, point, fdir, ctx, part),
        _skid(helmet, point, fdir, sols["limited"], ctx),
    ]
    part.tables += [_point_table(helmet, sols), _stats_table(stats)]
    part.data.update(
        {
            "chosen_point_m": point,
            "chosen_direction": fdir,
            "point": {mode: s.to_dict() for mode, s in sols.items()},
            "statistics": {
                k: v
                for k, v in stats.to_dict().items()
                if k not in ("no_skid_norms", "unlimited_norms")
            },
            "workspace": {
                "plane_z_m": ws.value_cm / 100,
                "x_m": ws.u_cm / 100,
                "y_m": ws.v_cm / 100,
                "median_norm_A_per_N": ws.median("none", "norm"),
                "median_worst_A_per_N": ws.median("none", "worst"),
            },
        }
    )
    for s in sols.values():
        part.notes += [w for w in s.warnings if w not in part.notes]
    summary = (
        f"{helmet.n_coils} coils, seed moment {helmet.seed_moment:g} A m^2; over "
        f"{stats.samples} random cases of the region the median no-skid current is "
        f"{stats.no_skid_norm_pct[0]:.4g} A/N and {100 * stats.no_aligned_fraction:.2f} % have "
        "no aligned solution. At the chosen point: "
        + "; ".join(
            f"{MODE_LABEL[m]} {np.sqrt(s.cost):.4g} A/N"
            if np.isfinite(s.cost)
            else f"{MODE_LABEL[m]}: {s.status}"
            for m, s in sols.items()
        )
        + "."
    )
    return part, summary
