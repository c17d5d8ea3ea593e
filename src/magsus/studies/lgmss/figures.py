"""The figures of the planar-array section: mode shapes (TP-3229 Figure 2), currents versus
yaw (Figures 3-6) and the open-loop eigenvalues versus yaw."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from magsus.studies.lgmss.published import run_configuration
from magsus.systems import planar_array as su


def mode_shapes(n: int, figdir: Path):
    """TP-3229 Figure 2 style: the core displaced by each open-loop mode (printed tables)."""
    from magsus.plotting import new_figure, save
    from magsus.report.model import Figure

    res = run_configuration(n, "published")
    plus = su.plus_modes(res.modes)
    fig, axes = new_figure(1, len(plus), size=(3.0 * len(plus), 3.2))
    axes = np.atleast_1d(axes)
    half_l, half_d = 0.3048 / 2, 0.1016 / 2
    for ax, m in zip(axes, plus):
        pos = m.vector[list(su.POSITION_STATES)]  # theta_y, theta_z, x, y, z
        k = int(np.argmax(np.abs(pos)))
        p = (pos * np.conj(pos[k]) / abs(pos[k])).real  # remove the phase
        ang_scale = math.radians(20.0) / max(abs(p[0]), abs(p[1]), 1e-12)
        lin_scale = 0.12 / max(np.max(np.abs(p[2:])), 1e-12)
        scale = min(ang_scale, lin_scale)
        th_y, th_z, x, y, z = p * scale
        side = m.group in ("pitch-x", "z")
        ax.set_aspect("equal")
        # equilibrium core (grey) and displaced core (colour)
        box = np.array(
            [
                [-half_l, -half_d],
                [half_l, -half_d],
                [half_l, half_d],
                [-half_l, half_d],
                [-half_l, -half_d],
            ]
        )
        ax.plot(box[:, 0], box[:, 1], color="0.7", lw=1)
        if side:  # x-z view; pitch theta_y about +y turns +x toward -z
            c, s = math.cos(th_y), math.sin(th_y)
            pts = np.array([[c * u + s * w, -s * u + c * w] for u, w in box]) + [x, z]
            ax.set_xlabel("x")
            ax.set_ylabel("z")
        else:  # x-y view; yaw theta_z about +z
            c, s = math.cos(th_z), math.sin(th_z)
            pts = np.array([[c * u - s * w, s * u + c * w] for u, w in box]) + [x, y]
            ax.set_xlabel("x")
            ax.set_ylabel("y")
        ax.fill(pts[:, 0], pts[:, 1], alpha=0.35, color="C0")
        ax.plot(pts[:, 0], pts[:, 1], color="C0")
        ax.annotate(
            "",
            xy=(pts[1] + pts[2]) / 2,
            xytext=(pts[0] + pts[3]) / 2,
            arrowprops=dict(arrowstyle="->", color="C3"),
        )
        ax.set_xlim(-0.35, 0.35)
        ax.set_ylim(-0.25, 0.25)
        lam = m.eigenvalue
        lam_s = (
            f"±{abs(lam.imag):.3f}i" if abs(lam.imag) > abs(lam.real) else f"±{abs(lam.real):.3f}"
        )
        extra = ""
        if m.group == "pitch-x" and abs(pos[0]) > 1e-12:  # x / theta_y of the mode
            extra = f", x/theta_y = {abs(pos[2] / pos[0]):.3f} m/rad"
        ax.set_title(f"{m.label}\n{lam_s} rad/s{extra}", fontsize=8)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle(
        f"{res.n_coils}-coil configuration: open-loop mode shapes, amplitude "
        "arbitrary (grey: equilibrium; arrow: magnetization, +x)",
        fontsize=10,
    )
    return Figure(
        save(fig, figdir / f"lgmss_{n}coil_modes.png"),
        f"{n}-coil configuration: open-loop mode shapes (cf. TP-3229 Figure 2), "
        "from the eigenvectors of eq 40 with the printed tables.",
    )


def yaw_currents(n: int, sweeps: dict, figdir: Path):
    """TP-3229 Figures 3-6: equilibrium currents versus yaw (eq 57), both coefficient sets."""
    from magsus.plotting import new_figure, save
    from magsus.report.model import Figure

    fig, ax = new_figure(size=(6.4, 4.4))
    for fields, ys in sweeps.items():
        deg = np.degrees(ys.yaw)
        for c in range(ys.currents.shape[1]):
            ax.plot(
                deg,
                ys.currents[:, c],
                ls="-" if fields == "published" else "--",
                color=f"C{c}",
                lw=1.2 if fields == "published" else 0.9,
                label=f"coil {c + 1}" if fields == "published" else None,
            )
    ax.set_xlabel("yaw angle theta_z, deg")
    ax.set_ylabel("I / I_max")
    ax.set_xlim(0, 360)
    ax.set_xticks(range(0, 361, 45))
    ax.grid(alpha=0.3)
    ax.legend(
        fontsize=7,
        ncol=n,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.14),
        handlelength=1.2,
        columnspacing=0.8,
    )
    ax.set_title(
        f"{n}-coil configuration: equilibrium currents versus yaw\n"
        "(solid: printed tables, dashed: geometry)",
        fontsize=9,
    )
    return Figure(
        save(fig, figdir / f"lgmss_{n}coil_yaw.png"),
        f"{n}-coil configuration: equilibrium currents versus yaw (eq 57; cf. "
        f"TP-3229 Figure {n - 2}). They sum to zero and are sinusoidal.",
    )


_MODE_COLOURS = {
    "compass-needle (pitch)": "C0",
    "compass-needle (yaw)": "C1",
    "vertical oscillation (z)": "C2",
    "rocking": "C3",
    "translational divergence (y)": "C4",
}


def yaw_modes(tracked: dict, figdir: Path):
    """TP-3229 p. 11 ("modes do not change significantly with yaw"): |eigenvalue| vs yaw."""
    from matplotlib.lines import Line2D

    from magsus.plotting import new_figure, save
    from magsus.report.model import Figure

    fig, axes = new_figure(1, len(tracked), size=(3.2 * len(tracked), 3.9), sharey=True)
    seen = {}
    for ax, (n, tm) in zip(np.atleast_1d(axes), tracked.items()):
        deg = np.degrees(tm.yaw)
        for j, label in enumerate(tm.labels):
            lam = tm.eigenvalues[:, j]
            col = _MODE_COLOURS.get(label, f"C{5 + j}")
            imag = np.abs(lam.imag) > np.abs(lam.real)
            mag = np.abs(lam)
            ax.plot(deg, np.where(~imag, mag, np.nan), color=col, lw=1.3, ls="-")
            ax.plot(deg, np.where(imag, mag, np.nan), color=col, lw=1.3, ls="--")
            seen.setdefault(label, col)
        ax.set_title(f"{n} coils", fontsize=9)
        ax.set_xlabel("yaw theta_z, deg")
        ax.set_xticks(range(0, 361, 90))
        ax.set_xlim(0, 360)
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[0].set_ylabel("|eigenvalue|, rad/s")
    handles = [Line2D([], [], color=c, lw=1.5, label=lab) for lab, c in seen.items()]
    handles += [
        Line2D([], [], color="k", ls="-", label="real (divergence)"),
        Line2D([], [], color="k", ls="--", label="imaginary (oscillation)"),
    ]
    fig.legend(handles=handles, loc="outside lower center", ncol=4, fontsize=8)
    fig.suptitle(
        "Open-loop eigenvalues versus yaw (printed tables), modes followed by "
        "continuity and named at yaw 0",
        fontsize=10,
    )
    return Figure(
        save(fig, figdir / "lgmss_yaw_modes.png"),
        "Magnitudes of the five eigenvalue pairs versus yaw, printed tables, each "
        "mode followed by continuity (solid: real, a divergence; dashed: imaginary, "
        "an oscillation): 'the open-loop modes do not change significantly as a "
        "function of yaw orientation'.",
    )
