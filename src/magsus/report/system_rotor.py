"""The report section of a user's rotor (the Hebbale & Taylor kind): the equilibrium branches
versus spin speed with their stability, the eigenvalue loci of the central equilibrium with
its Hopf point and fold, a transient from a small offset and, when asked, the basin of
attraction. A single-magnet system (no speed) gets its equilibria and their eigenvalues.
"""

from __future__ import annotations

import numpy as np

from magsus.report import interactive as ip
from magsus.report.systems import WIDTH, Context, attempt, figure, saved, table
from magsus.studies.parts import Part


def _y_index(model) -> int:
    return list(model.state_names).index("y")


def _branches(res, ctx: Context, part: Part):
    """Every equilibrium at the start of the sweep continued in speed; y (mm) with the
    stable and unstable stretches, folds and Hopf points."""
    from magsus.systems.rotor import dynamics as dy

    model = res.model
    lo, hi = ctx.options.sweep_rpm
    iy = _y_index(model)
    starts = dy.equilibria(model, lo)
    branches = [res.sweep] + [
        dy.continue_in_speed(model, e.state, hi, rpm0=lo, rpm_min=lo - 1.0) for e in starts[1:]
    ]
    fig, ax = figure((WIDTH, 4.8))
    traces, kinds = [], set()
    for k, br in enumerate(branches):
        keep = br.p >= lo - 1e-9
        p, y, st = br.p[keep], br.x[keep, iy] * 1e3, br.stable[keep]
        ys, yu = np.where(st, y, np.nan), np.where(~st, y, np.nan)
        ax.plot(p, ys, "-", color="C0", lw=1.8, label="stable" if k == 0 else None)
        ax.plot(p, yu, "--", color="C3", lw=1.3, label="unstable" if k == 0 else None)
        name = "central" if k == 0 else f"equilibrium {k + 1}"
        traces += [
            ip.line(p, ys, f"{name}, stable", "mm", line={"color": "#1f77b4"}),
            ip.line(p, yu, f"{name}, unstable", "mm", line={"color": "#d62728", "dash": "dash"}),
        ]
        for b in br.bifurcations:
            lab = None if b.kind in kinds else b.kind.replace("hopf", "Hopf")
            kinds.add(b.kind)
            ax.plot(b.p, b.x[iy] * 1e3, "ks" if b.kind == "fold" else "g*", ms=9, label=lab)
            traces.append(ip.markers([b.p], [b.x[iy] * 1e3], f"{b.kind} at {b.p:.0f} rpm"))
    cl = model.clearance * 1e3
    for s in (1, -1):
        ax.axhline(s * cl, color="k", ls=":", lw=0.9, label="pole faces" if s > 0 else None)
    ax.set_xlim(lo, hi)
    ax.set_xlabel("spin speed, rpm")
    ax.set_ylabel("equilibrium y, mm")
    ax.set_title("Equilibria versus speed")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.15), ncols=3)
    part.data["branches"] = [
        {
            "speed_rpm": br.p[::4],
            "y_m": br.x[::4, iy],
            "stable": br.stable[::4],
            "stop_reason": br.stop_reason,
            "bifurcations": [
                {"kind": b.kind, "speed_rpm": b.p, "y_m": b.x[iy]} for b in br.bifurcations
            ],
        }
        for br in branches
    ]
    twin = ip.spec(traces, ip.layout("Equilibria versus speed", "spin speed, rpm", "y, mm"))
    return saved(
        ctx,
        fig,
        "branches",
        f"Pseudo-arclength continuation in speed ({lo:g} to {hi:g} rpm) of every equilibrium "
        "at the start speed (vertical offset y; solid: stable, dashed: unstable); squares: "
        "folds, where two equilibria meet and vanish; stars: Hopf points, where a pair of "
        "eigenvalues crosses the imaginary axis; dotted: the pole faces.",
        twin,
    )


def _loci(res, ctx: Context):
    """Eigenvalues of the central equilibrium from the start speed to its first fold (or
    the end of the sweep), coloured by speed, with the Hopf crossing and the fold marked."""
    br = res.sweep
    upto = int(np.argmax(br.p)) + 1
    ev = br.eigenvalues[:upto]
    rpm = np.repeat(br.p[:upto], ev.shape[1])
    re = np.sort(ev.real, axis=1)
    left = float(np.min(re[:, 1])) if ev.shape[1] > 1 else float(re.min())
    if float(re[:, 0].min()) > 5 * left:
        left = float(re[:, 0].min())
    xl = (1.15 * min(left, -1.0), max(0.15 * abs(left), 1.15 * float(ev.real.max())))
    n_off = int(np.sum(ev.real < xl[0]))
    fig, ax = figure((WIDTH, 4.8))
    sc = ax.scatter(ev.real.ravel(), ev.imag.ravel(), c=rpm, s=5, cmap="viridis")
    fig.colorbar(sc, ax=ax, label="spin speed, rpm")
    ax.axvline(0, color="k", lw=0.7)
    hopf = [b for b in br.bifurcations if b.kind == "hopf"]
    folds = [b for b in br.bifurcations if b.kind == "fold"]
    for k, b in enumerate(hopf):
        ax.plot(
            [0, 0],
            [b.frequency, -b.frequency],
            "r*",
            ms=12,
            mec="k",
            label=f"Hopf at {b.p:.0f} rpm" if k == 0 else None,
        )
    for k, b in enumerate(folds):
        ax.plot(
            0,
            0,
            "ks",
            ms=9,
            mfc="none",
            mew=1.5,
            label=f"fold at {b.p:.0f} rpm (real eigenvalue 0)" if k == 0 else None,
        )
    ax.set_xlim(*xl)
    ax.set_xlabel("Re lambda, 1/s")
    ax.set_ylabel("Im lambda, rad/s")
    ax.set_title("Eigenvalues of the central equilibrium")
    if hopf or folds:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.15), ncols=2)
    twin = ip.spec(
        [
            ip.markers(
                ev.real.ravel(),
                ev.imag.ravel(),
                "eigenvalues",
                marker={
                    "size": 4,
                    "color": rpm,
                    "colorscale": "Viridis",
                    "showscale": True,
                    "colorbar": {"title": {"text": "rpm"}},
                },
                text=[f"{r:.0f} rpm" for r in rpm],
                hovertemplate="%{x:.4g} + %{y:.4g}i (%{text})<extra></extra>",
            ),
            *[
                ip.markers(
                    [0, 0],
                    [b.frequency, -b.frequency],
                    f"Hopf at {b.p:.0f} rpm",
                    marker={"symbol": "star", "size": 14, "color": "red"},
                )
                for b in hopf
            ],
        ],
        {
            **ip.layout("Eigenvalue loci of the central equilibrium", "Re, 1/s", "Im, rad/s"),
            "xaxis": {"title": {"text": "Re, 1/s"}, "range": list(xl)},
        },
    )
    return saved(
        ctx,
        fig,
        "loci",
        "Eigenvalues of the central equilibrium (1/s and rad/s) along the continuation, "
        "coloured by speed, up to its first fold; stars: the pair on the imaginary axis at "
        "the Hopf point; square: the real eigenvalue through zero at the fold."
        + (
            f" {n_off} of {ev.size} eigenvalues (the fast current poles) lie left of the window."
            if n_off
            else ""
        ),
        twin,
    )


def _transient(res, ctx: Context):
    """The transient from a 10 um offset (y, and x for four magnets) at the chosen speed."""
    model, tr = res.model, res.transient
    names = list(model.state_names)
    eq = res.equilibria[0].state
    t = tr.t * 1e3
    fig, ax = figure()
    traces = []
    for axis_name, col in (("y", "C0"), ("x", "C2")):
        if axis_name not in names:
            continue
        j = names.index(axis_name)
        d = (tr.x[j] - eq[j]) * 1e6
        ax.plot(t, d, color=col, lw=1.4, label=f"{axis_name} - {axis_name}_eq")
        traces.append(ip.line(t, d, f"{axis_name} offset", "um"))
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel("time, ms")
    ax.set_ylabel("displacement from the equilibrium, um")
    ax.set_title(f"Transient at {res.speed_rpm:g} rpm: {tr.outcome}")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right")
    twin = ip.spec(
        traces, ip.layout(f"Transient at {res.speed_rpm:g} rpm", "time, ms", "offset, um")
    )
    return saved(
        ctx,
        fig,
        "transient",
        f"The full nonlinear model (eddy currents included) started 10 um off the central "
        f"equilibrium at {res.speed_rpm:g} rpm, currents and velocities at their equilibrium "
        f"values (stiff BDF integration): {tr.outcome}.",
        twin,
    )


def _edges(c: np.ndarray) -> np.ndarray:
    """Cell edges around the grid points ``c`` (equally spaced or not)."""
    c = np.asarray(c, float)
    d = np.diff(c) if c.size > 1 else np.array([1.0])
    return np.concatenate([[c[0] - d[0] / 2], (c[:-1] + c[1:]) / 2, [c[-1] + d[-1] / 2]])


def _basin(res, ctx: Context):
    """Outcome of each initial offset of the basin grid."""
    from matplotlib.colors import ListedColormap

    bas, model = res.basin, res.model
    code = {"converged": 0, "diverged": 1}
    grid = np.vectorize(lambda s: code.get(s, 2))(bas.outcome).astype(float)
    u, v = bas.u * 1e6, bas.v * 1e6
    cmap = ListedColormap(["#4c9a5b", "#c4453c", "#bbbbbb"])
    fig, ax = figure((WIDTH, 4.8))
    if model.layout == "two-magnet":  # x is not a state: one column says everything
        ax.pcolormesh([0, 1], _edges(v), grid[:, :1], cmap=cmap, vmin=0, vmax=2)
        ax.set_xticks([])
        ax.set_xlabel("(two magnets: the offset is vertical only)")
    else:
        ax.pcolormesh(_edges(u), _edges(v), grid, cmap=cmap, vmin=0, vmax=2)
        ax.set_aspect("equal")
        ax.set_xlabel("initial x offset, um")
    for lab, c in zip(("converged", "diverged", "undecided"), cmap.colors):
        ax.fill([], [], color=c, label=lab)
    ax.set_ylabel("initial y offset, um")
    ax.set_title(f"Basin at {res.speed_rpm:g} rpm: {100 * bas.converged_fraction:.1f} % converge")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.15), ncols=3)
    return saved(
        ctx,
        fig,
        "basin",
        f"Outcome of the nonlinear model started from each offset of a {len(bas.v)} x "
        f"{len(bas.u)} grid around the central equilibrium at {res.speed_rpm:g} rpm "
        "(converged: back within 5 um; diverged: a gap closed to 10 %).",
    )


def _equilibria_table(res):
    names = list(getattr(res.model, "state_names", ("x", "xdot", "I")))  # single: gap x
    iy = names.index("y") if "y" in names else 0
    rows = [
        (
            k + 1,
            e.state[iy] * 1e3,
            e.status,
            float(np.max(e.eigenvalues.real)),
        )
        for k, e in enumerate(res.equilibria)
    ]
    what = "y" if "y" in names else "gap x"
    return table(
        f"Equilibria at {res.speed_rpm:g} rpm",
        ("equilibrium", f"{what} (mm)", "stability", "largest Re lambda (1/s)"),
        rows,
    )


def _bifurcation_table(res):
    rows = [("Hopf", h.rpm, h.frequency, h.kind) for h in res.hopf]
    rows += [("fold", f, None, "") for f in res.folds]
    return table(
        "Bifurcations of the central equilibrium",
        ("kind", "speed (rpm)", "frequency (rad/s)", "criticality"),
        rows,
        "Hopf: supercritical (a small stable limit cycle is born) or subcritical (an unstable "
        "cycle shrinks onto the equilibrium), from the first Lyapunov coefficient.",
    )


def _poles(res, ctx: Context):
    """Single magnet: the eigenvalues of every equilibrium."""
    fig, ax = figure()
    for k, e in enumerate(res.equilibria):
        ax.plot(
            e.eigenvalues.real,
            e.eigenvalues.imag,
            "o^sv"[k % 4],
            ms=8,
            label=f"equilibrium {k + 1} (gap {e.state[0] * 1e3:.3g} mm): {e.status}",
        )
    ax.axvline(0, color="k", lw=0.7)
    ax.set_xlabel("Re lambda, 1/s")
    ax.set_ylabel("Im lambda, rad/s")
    ax.set_title("Closed-loop eigenvalues of the equilibria")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.15))
    return saved(
        ctx, fig, "poles", "Eigenvalues of the closed loop linearized about each equilibrium."
    )


def rotor_part(system, ctx: Context) -> tuple[Part, str]:
    """Figures, tables and numbers of a rotor; and the section summary."""
    import magsus

    part = Part()
    opts = ctx.options
    if system.layout == "single-magnet":
        res = magsus.analyze(system)
        part.data["analysis"] = res.to_dict()
        part.figures.append(_poles(res, ctx))
        part.tables.append(_equilibria_table(res))
        part.notes.append(
            "a single magnet has no spin speed (no eddy currents): the speed sweep, the loci "
            "and the transients are for the two- and four-magnet layouts"
        )
        return part, f"single magnet: {len(res.equilibria)} equilibria; {res.message}."
    res = magsus.analyze(
        system,
        speed=opts.speed_rpm,
        sweep=opts.sweep_rpm,
        simulate=0.2,
        basin=opts.basin,
        workers=opts.workers,
    )
    part.data["analysis"] = res.to_dict()
    for what, make in (
        ("equilibria versus speed", lambda: _branches(res, ctx, part)),
        ("eigenvalue loci", lambda: _loci(res, ctx)),
        ("transient", lambda: _transient(res, ctx)),
    ):
        f = attempt(part, what, make)
        if f is not None:
            part.figures.append(f)
    if res.basin is not None:
        part.figures.append(_basin(res, ctx))
    part.tables += [_equilibria_table(res), _bifurcation_table(res)]
    part.notes += list(res.notes)
    hopf = ", ".join(f"{h.rpm:.0f} rpm ({h.kind})" for h in res.hopf) or "none"
    folds = ", ".join(f"{f:.0f} rpm" for f in res.folds) or "none"
    summary = (
        f"{system.layout}, {system.rotor.mass:g} kg rotor, nominal gap "
        f"{res.nominal_gap * 1e3:.4g} mm; {res.message}. Over {opts.sweep_rpm[0]:g}-"
        f"{opts.sweep_rpm[1]:g} rpm: Hopf {hopf}; fold {folds}."
    )
    return part, summary
