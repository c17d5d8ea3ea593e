"""The report section of a user's planar array (the TP-3229 kind): the labelled open-loop
modes, the equilibrium currents (A) versus yaw, and the field and its gradient around the
core at the equilibrium currents.
"""

from __future__ import annotations

import math

import numpy as np

from magsus.report import interactive as ip
from magsus.report.systems import WIDTH, Context, figure, saved, table
from magsus.studies.parts import Part

N_MAP = 61
"""Grid points per axis of the field maps."""


def _modes(res, ctx: Context):
    """The '+' member of each open-loop eigenvalue pair as bars (real part: divergence rate,
    imaginary part: oscillation frequency), labelled by the mode's physical name."""
    from magsus.systems import planar_array as pa

    plus = pa.plus_modes(res.modes)
    labels = [m.label for m in plus]
    re = np.array([m.eigenvalue.real for m in plus])
    im = np.array([m.eigenvalue.imag for m in plus])
    y = np.arange(len(plus))
    fig, ax = figure((WIDTH, 0.9 + 0.62 * len(plus) + 1.0))
    ax.barh(y - 0.18, re, 0.34, color="C3", label="Re: divergence rate, 1/s")
    ax.barh(y + 0.18, im, 0.34, color="C0", label="Im: oscillation frequency, rad/s")
    top = max(float(np.max(np.abs(np.concatenate([re, im])))), 1e-12)
    for yi, r, i in zip(y, re, im):
        v, off = (r, -0.18) if abs(r) >= abs(i) else (i, 0.18)
        ax.text(v + 0.02 * top, yi + off, f"{v:.3g}", va="center", fontsize=9)
    ax.set_yticks(y, labels)
    ax.invert_yaxis()
    ax.set_xlim(0, 1.22 * top)
    ax.set_xlabel("Re (1/s) or Im (rad/s) of the eigenvalue")
    ax.set_title("Open-loop modes (one of each pair)")
    ax.legend(loc="lower right")
    ax.grid(axis="x", alpha=0.3)
    twin = ip.spec(
        [
            {
                "type": "bar",
                "orientation": "h",
                "y": labels,
                "x": re,
                "name": "Re, 1/s",
                "marker": {"color": ip.color("C3")},
            },
            {
                "type": "bar",
                "orientation": "h",
                "y": labels,
                "x": im,
                "name": "Im, rad/s",
                "marker": {"color": ip.color("C0")},
            },
        ],
        {
            **ip.layout("Open-loop modes", "1/s (real) or rad/s (imaginary)", ""),
            "barmode": "group",
            "yaxis": {"autorange": "reversed", "automargin": True},
        },
    )
    return saved(
        ctx,
        fig,
        "modes",
        "Open-loop modes of the suspended core at the equilibrium currents (eigenvalues of A, "
        "TP-3229 eq 40), the '+' member of each pair: a real part is a divergence (the core "
        "drifts off without control), an imaginary part an oscillation; named from the "
        "eigenvector.",
        twin,
    )


def _modes_table(res):
    from magsus.systems import planar_array as pa

    rows = []
    for m in pa.plus_modes(res.modes):
        lam = m.eigenvalue
        if abs(lam.real) >= abs(lam.imag):
            what, t = "divergence: doubling time", math.log(2) / abs(lam.real)
        else:
            what, t = "oscillation: period", 2 * math.pi / abs(lam.imag)
        rows.append((m.label, m.group, lam.real, lam.imag, what, t))
    return table(
        "Open-loop modes",
        ("mode", "degrees of freedom", "Re (1/s)", "Im (rad/s)", "kind", "time (s)"),
        rows,
    )


def _yaw(res, ctx: Context, part: Part):
    """Equilibrium currents (A, or A-turn without turns) versus the yaw of the core."""
    from magsus.systems.planar_array.yaw import yaw_sweep

    psi = np.linspace(0.0, 2 * np.pi, 181)
    ys = yaw_sweep(res.coefficients, res.core, psi, bxz=res.bxz.value, modes=False)
    cur = ys.currents * res.max_current
    deg = np.degrees(psi)
    unit = res.current_unit
    fig, ax = figure((WIDTH, 4.8))
    for c in range(cur.shape[1]):
        ax.plot(deg, cur[:, c], color=f"C{c % 10}", lw=1.4, label=f"coil {c + 1}")
    for s in (1, -1):
        ax.axhline(s * res.max_current, color="k", ls="--", lw=0.9)
    ax.text(2, res.max_current, "coil limit", va="bottom", fontsize=9)
    ax.set_xlim(0, 360)
    ax.set_xticks(range(0, 361, 60))
    ax.set_xlabel("yaw of the core theta_z, deg")
    ax.set_ylabel(f"equilibrium current, {unit}")
    ax.set_title("Equilibrium currents versus yaw")
    ax.grid(alpha=0.3)
    ax.legend(ncols=min(4, cur.shape[1]), loc="upper center", bbox_to_anchor=(0.5, -0.16))
    part.data["yaw_sweep"] = {
        "yaw_deg": deg[::6],
        "currents": cur[::6],
        "current_unit": unit,
        "sinusoid_residual": ys.sinusoid_residual * res.max_current,
    }
    twin = ip.spec(
        [ip.line(deg, cur[:, c], f"coil {c + 1}", unit) for c in range(cur.shape[1])],
        ip.layout(
            "Equilibrium currents versus yaw", "yaw theta_z, deg", f"equilibrium current, {unit}"
        ),
    )
    return saved(
        ctx,
        fig,
        "yaw_currents",
        f"Minimum-2-norm equilibrium currents ({unit}) that hold the core at every yaw "
        "orientation (TP-3229 eqs 55-58); dashed: the coil limit (current density limit "
        "times the winding area).",
        twin,
    )


def _outside_windings(coils, pts: np.ndarray) -> np.ndarray:
    """True for the points clear of every winding (a margin of 3 % of its outer radius)."""
    ok = np.ones(len(pts), bool)
    for c in coils:
        a = np.asarray(c.axis, float)
        d = pts - np.asarray(c.position, float)
        u = d @ a
        rho = np.linalg.norm(d - np.outer(u, a), axis=1)
        m = 0.03 * c.outer_radius
        ok &= ~(
            (np.abs(u) <= c.height / 2 + m)
            & (rho >= c.inner_radius - m)
            & (rho <= c.outer_radius + m)
        )
    return ok


def _field_on(system, res, pts):
    """(B (p, 3) T, gradient (p, 3, 3) T/m) at the points, NaN inside the windings."""
    from magsus.fields import field_map
    from magsus.systems.planar_array.coefficients import coil_array

    arr = coil_array(system)
    ok = _outside_windings(arr.coils, pts)
    B = np.full((len(pts), 3), np.nan)
    G = np.full((len(pts), 3, 3), np.nan)
    fm = field_map(arr, pts[ok], res.equilibrium_currents * res.ampere_turns_max)
    B[ok], G[ok] = fm.B, fm.grad
    return B, G, arr


def _core_box(system) -> tuple[float, float]:
    """Half length and half diameter of the core, m."""
    return 0.5 * system.core.length, 0.5 * system.core.diameter


def _field_map(system, res, ctx: Context, part: Part):
    """|B| and the field lines in the vertical plane through the core (y = 0)."""
    from matplotlib.colors import LogNorm
    from matplotlib.patches import Rectangle

    c, h = system.coils, system.core.height
    xr = 1.15 * (c.location_radius + c.outer_radius)
    x = np.linspace(-xr, xr, N_MAP)
    z = np.linspace(-1.15 * (h + c.height), 0.6 * h, N_MAP)
    X, Z = np.meshgrid(x, z)
    pts = np.column_stack([X.ravel(), np.zeros(X.size), Z.ravel()])
    B, _, arr = _field_on(system, res, pts)
    Bx, Bz = B[:, 0].reshape(X.shape), B[:, 2].reshape(X.shape)
    mag = np.linalg.norm(B, axis=1).reshape(X.shape)
    fig, ax = figure((WIDTH, 4.6))
    good = mag[np.isfinite(mag) & (mag > 0)]
    norm = LogNorm(vmin=float(np.percentile(good, 2)), vmax=float(np.percentile(good, 99.5)))
    pc = ax.pcolormesh(X, Z, np.ma.masked_invalid(mag), norm=norm, cmap="viridis", shading="auto")
    fig.colorbar(pc, ax=ax, label="|B|, T")
    ax.streamplot(
        x,
        z,
        np.ma.masked_invalid(Bx),
        np.ma.masked_invalid(Bz),
        color="w",
        linewidth=0.6,
        density=1.1,
        arrowsize=0.7,
    )
    for coil in arr.coils:  # the windings' cuts by the plane y = 0
        px, py, pz = coil.position
        if abs(py) >= coil.outer_radius:
            continue
        a = math.sqrt(coil.outer_radius**2 - py**2)
        b = math.sqrt(max(coil.inner_radius**2 - py**2, 0.0))
        spans = [(px - a, px - b), (px + b, px + a)] if b > 0 else [(px - a, px + a)]
        for x0, x1 in spans:
            ax.add_patch(
                Rectangle(
                    (x0, pz - coil.height / 2),
                    x1 - x0,
                    coil.height,
                    facecolor="0.55",
                    edgecolor="k",
                    lw=0.6,
                )
            )
    hl, hd = _core_box(system)
    ax.add_patch(Rectangle((-hl, -hd), 2 * hl, 2 * hd, facecolor="C1", edgecolor="k", lw=0.8))
    ax.set_aspect("equal")
    ax.set_xlim(x[0], x[-1])
    ax.set_ylim(z[0], z[-1])
    ax.set_xlabel("x, m")
    ax.set_ylabel("z, m")
    ax.set_title("Coil field at equilibrium, y = 0")
    B0, G0, _ = _field_on(system, res, np.zeros((1, 3)))
    part.data["field_at_core"] = {"B_T": B0[0], "gradient_T_per_m": G0[0]}
    twin = ip.map_spec(
        ip.heatmap(x, z, np.log10(mag), "log10 |B| (T)", "(log10 T)", colorscale="Viridis"),
        "log10 |B| in the plane y = 0",
        "x, m",
        "z, m",
    )
    return saved(
        ctx,
        fig,
        "field_map",
        "Magnitude of the coils' field (colour, log scale) and its field lines in the "
        "vertical plane through the core axis, at the minimum-2-norm equilibrium currents; "
        "grey: windings cut by the plane; orange: the core (its own field not included).",
        twin,
    )


def _gradient_map(system, res, ctx: Context):
    """B_xz = dB_x/dz, the gradient that lifts the core, in the horizontal plane of the core."""
    from matplotlib.colors import TwoSlopeNorm
    from matplotlib.patches import Circle, Rectangle

    c = system.coils
    xr = 1.1 * (c.location_radius + c.outer_radius)
    x = np.linspace(-xr, xr, N_MAP)
    X, Y = np.meshgrid(x, x)
    pts = np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)])
    _, G, arr = _field_on(system, res, pts)
    bxz = G[:, 0, 2].reshape(X.shape)
    need = res.bxz.value
    fig, ax = figure((WIDTH, 4.8))
    lim = float(np.nanpercentile(np.abs(bxz), 99))
    pc = ax.pcolormesh(X, Y, bxz, cmap="RdBu_r", norm=TwoSlopeNorm(0.0, -lim, lim), shading="auto")
    fig.colorbar(pc, ax=ax, label="B_xz = dB_x/dz, T/m")
    cs = ax.contour(X, Y, bxz, levels=[need], colors="k", linewidths=1.0)
    ax.clabel(cs, fmt=lambda v: f"{v:.3g} T/m (needed)", fontsize=8)
    for coil in arr.coils:
        for r in (coil.inner_radius, coil.outer_radius):
            ax.add_patch(Circle(coil.position[:2], r, fill=False, edgecolor="0.3", lw=0.7, ls="--"))
    hl, hd = _core_box(system)
    ax.add_patch(Rectangle((-hl, -hd), 2 * hl, 2 * hd, fill=False, edgecolor="C1", lw=1.5))
    ax.set_aspect("equal")
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    ax.set_title("Lifting gradient B_xz, z = 0")
    twin = ip.map_spec(
        ip.heatmap(x, x, bxz, "B_xz, T/m", "T/m", colorscale="RdBu", zmid=0),
        "B_xz at the core's height",
        "x, m",
        "y, m",
    )
    return saved(
        ctx,
        fig,
        "gradient_map",
        "The field gradient B_xz = dB_x/dz (T/m) that lifts the core (its force is "
        f"m_core B_xz, TP-3229 eq 52), in the horizontal plane of the core centre; black: "
        f"the {need:.3g} T/m that carries the core's weight; dashed: the windings below; "
        "orange: the core.",
        twin,
    )


def _currents_table(system, res):
    from magsus.systems.planar_array.analysis import coil_limit_verdict

    unit = res.current_unit
    ang = np.degrees(system.coils.angles_rad())
    bx = res.bx_null_currents
    rows = [
        (
            k + 1,
            ang[k],
            res.equilibrium_currents_SI[k],
            res.equilibrium_currents_inf_norm_SI[k],
            None if bx is None else bx[k] * res.max_current,
        )
        for k in range(res.n_coils)
    ]
    return table(
        f"Equilibrium currents at zero yaw ({unit}; coil limit {res.max_current:.4g} {unit})",
        (
            "coil",
            "azimuth (deg)",
            f"min 2-norm ({unit})",
            f"least-max ({unit})",
            f"B_x null ({unit})",
        ),
        rows,
        coil_limit_verdict(res)["verdict"],
    )


def array_part(system, ctx: Context) -> tuple[Part, str]:
    """Figures, tables and numbers of a planar array; and the section summary."""
    import magsus

    part = Part()
    res = magsus.analyze(system)
    part.data["analysis"] = res.to_dict()
    part.figures += [
        _modes(res, ctx),
        _yaw(res, ctx, part),
        _field_map(system, res, ctx, part),
        _gradient_map(system, res, ctx),
    ]
    part.tables += [_currents_table(system, res), _modes_table(res)]
    unstable = sum(1 for m in res.modes if m.eigenvalue.real > 1e-9)
    summary = (
        f"{res.n_coils} coils ({res.fields_source} coefficients), core of "
        f"{system.core.mass:g} kg at {system.core.height:g} m; equilibrium currents up to "
        f"{np.abs(res.equilibrium_currents_SI).max():.4g} {res.current_unit} (limit "
        f"{res.max_current:.4g}); {unstable} unstable open-loop eigenvalues; controllable: "
        f"{'yes' if res.controllable else 'no'}."
    )
    return part, summary
