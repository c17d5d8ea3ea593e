"""The report section of a user's radial bearing: load capacity versus force direction (the
file's current law and the load-capacity-optimal W of the intact bearing and of each fault
case), bias flux per pole, stiffness and current gain, and the coil currents of the current
law over the force direction.

A bearing with a controller also gets the closed-loop part of
:func:`magsus.report.closed_loop.closed_loop_section` when that module exists (the hook is
:func:`closed_loop`).
"""

from __future__ import annotations

import numpy as np

from magsus.report import interactive as ip
from magsus.report.systems import WIDTH, Context, attempt, figure, saved, table
from magsus.studies.parts import Part

N_THETA = 721
"""Force directions of the polar curves (0.5 degree steps)."""

DASHES = ("-", "--", ":", "-.")
"""Line styles of the polar curves in turn (curves that coincide stay visible)."""


def _units(bearing) -> tuple[str, str]:
    """(force unit, current unit) of the bearing's numbers."""
    if bearing.is_nondimensional:
        return "a b_sat^2/mu0", "g_o b_sat/(mu0 N)"
    return "N", "A"


def _failed_label(active: str) -> str:
    failed = [str(j + 1) for j, c in enumerate(active) if c == "0"]
    if not failed:
        return "all coils on"
    return f"coil{'s' if len(failed) > 1 else ''} {', '.join(failed)} failed"


def fault_cases(bearing, ctx: Context) -> dict | None:
    """The load-capacity-optimal W of the intact bearing and of every failure map with up to
    ``max_failed`` failed coils (one per symmetry orbit), with their polar curves (force
    unit per direction), or None (with the reason raised) when the fault search cannot take
    the bearing."""
    from magsus.inverse.capacity import load_capacity_vs_direction
    from magsus.systems.radial_bearing import fault_table, search_options
    from magsus.systems.radial_bearing.units import in_unit_form

    tab = fault_table(
        bearing,
        max_failed=ctx.options.max_failed,
        options=search_options(polish=8),
        workers=ctx.options.workers,
    )
    unit, scales = in_unit_form(bearing, None, "the fault search")
    scale = scales.force_N if scales is not None else 1.0
    th = np.linspace(0.0, 2 * np.pi, N_THETA)
    curves = [
        load_capacity_vs_direction(unit.stator, np.asarray(c["W"]), th) * scale
        for c in tab["fault_cases"]
    ]
    return {"table": tab, "theta": th, "curves": curves, "scale": scale}


def _polar(bearing, op, faults, ctx: Context, part: Part):
    """Load capacity versus force direction: the file's law and the optimal W per case."""
    from magsus.systems.radial_bearing.operating_point import capacity_by_direction

    fu, _ = _units(bearing)
    th = np.linspace(0.0, 2 * np.pi, N_THETA)
    curves = []
    if op is not None and op.load_capacity_N is not None:
        cap, _ = capacity_by_direction(bearing, op, th)
        curves.append((th, cap, f"file's law (bias {np.abs(op.bias_flux_T).max():.3g} T)", "k"))
    if faults is not None:
        for k, (c, f) in enumerate(zip(faults["table"]["fault_cases"], faults["curves"])):
            lab = f"optimal W, {_failed_label(c['active'])}"
            curves.append((faults["theta"], f, lab, f"C{k}"))
    if not curves:
        return None
    fig, ax = figure((WIDTH, 6.2), subplot_kw={"projection": "polar"})
    rmax = 1.12 * max(float(np.max(f)) for _, f, _, _ in curves)
    for k, (t, f, lab, col) in enumerate(curves):  # dashes: equal curves stay visible
        ax.plot(t, f, color=col, lw=1.8 if col == "k" else 1.4, ls=DASHES[k % 4], label=lab)
    ang = np.radians(bearing.angles_deg)
    step = max(1, len(ang) // 12)
    ax.set_xticks(ang[::step], [str(j + 1) for j in range(0, len(ang), step)])
    ax.set_rlim(0, rmax)
    ticks = [t for t in _nice_ticks(rmax) if t < rmax]
    ax.set_rticks(ticks)
    ax.set_yticklabels([])  # ring values in the legend title: labels would sit on the curves
    ax.grid(alpha=0.5)
    ax.set_title(f"Load capacity by force direction, {fu}", pad=14)
    ax.legend(
        loc="upper center",
        bbox_to_anchor=(0.5, -0.06),
        ncols=2 if len(curves) > 3 else 1,
        title=f"rings at {', '.join(f'{t:g}' for t in ticks)} {fu}; ticks: pole numbers",
        title_fontsize=9,
    )
    deg = np.degrees(th)
    twin = ip.spec(
        [
            {
                "type": "scatterpolar",
                "r": f,
                "theta": np.degrees(t),
                "mode": "lines",
                "name": lab,
                "line": {"dash": ("solid", "dash", "dot", "dashdot")[k % 4], "color": ip.color(c)},
                "hovertemplate": f"%{{theta:.1f}} deg: %{{r:.4g}} {fu}<extra></extra>",
            }
            for k, (t, f, lab, c) in enumerate(curves)
        ],
        {
            "title": {"text": f"Load capacity versus force direction, {fu}"},
            "polar": {
                "angularaxis": {"direction": "counterclockwise", "rotation": 0},
                "radialaxis": {"title": {"text": fu}},
            },
            "height": 520,
        },
    )
    part.data["capacity_by_direction"] = {
        "direction_deg": deg[::10],
        "unit": fu,
        **{lab: f[::10] for _, f, lab, _ in curves},
    }
    return saved(
        ctx,
        fig,
        "capacity_polar",
        "Load capacity versus force direction (the largest force along each direction before "
        "a pole leg, the back iron or the journal reaches b_sat): the file's bias and current "
        "law (black) and the load-capacity-optimal bias linearization W of the intact bearing "
        "and of each fault case (Meeker 1996 eqs 8.21-8.23; one case per symmetry orbit). "
        "Angular ticks: pole numbers at the pole angles.",
        twin,
    )


def _nice_ticks(rmax: float) -> list[float]:
    """Three or four round ring values below ``rmax``."""
    raw = rmax / 4
    mag = 10 ** np.floor(np.log10(raw))
    step = min((m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw), default=raw)
    return [float(step * k) for k in range(1, 5)]


def _bias_flux(bearing, op, ctx: Context):
    """Bias flux density at every pole face (T), with b_sat."""
    n = bearing.n
    b = np.asarray(op.bias_flux_T)
    fig, ax = figure()
    x = np.arange(1, n + 1)
    ax.bar(x, b, color=np.where(b >= 0, "C3", "C0"), width=0.7)
    if op.b_sat_T is not None:
        for s in (1, -1):
            ax.axhline(s * op.b_sat_T, color="k", ls="--", lw=0.9)
        ax.text(n + 0.4, op.b_sat_T, "b_sat", va="bottom", ha="right", fontsize=9)
    ax.axhline(0, color="k", lw=0.6)
    step = max(1, n // 12)
    ax.set_xticks(x[::step])
    ax.set_xlabel("pole number")
    ax.set_ylabel("bias flux density, T")
    ft = "T" if not bearing.is_nondimensional else "b_sat"
    ax.set_title(f"Bias flux per pole (red N, blue S), {ft}")
    twin = ip.spec(
        [
            {
                "type": "bar",
                "x": x,
                "y": b,
                "marker": {"color": [ip.color("C3" if v >= 0 else "C0") for v in b]},
                "name": "bias flux",
                "hovertemplate": "pole %{x}: %{y:.4g} T<extra></extra>",
            }
        ],
        ip.layout("Bias flux per pole", "pole number", "bias flux density, T"),
    )
    return saved(
        ctx,
        fig,
        "bias_flux",
        "Pole-face flux density of the bias currents alone (b = V i_b, Meeker 1996 eq 3.9), "
        "per pole; dashed: the saturation flux density b_sat of the file.",
        twin,
    )


def _coil_currents(bearing, op, ctx: Context):
    """The coil currents of the current law over the force direction at |f| = the load
    capacity."""
    fu, cu = _units(bearing)
    F = float(op.load_capacity_N)
    th = np.linspace(0.0, 2 * np.pi, 361)
    d = np.column_stack((np.cos(th), np.sin(th)))
    aim = (
        np.eye(bearing.k)
        if op.wiring == "bias-linearization"
        else np.linalg.pinv(op.current_gain_N_per_A)
    )
    cur = op.bias_currents_A[None, :] + (op.W @ (aim @ (F * d).T)).T  # (361, n)
    deg = np.degrees(th)
    fig, ax = figure((WIDTH, 4.8))
    from matplotlib import colormaps

    cmap = colormaps["tab20" if bearing.n <= 20 else "turbo"]
    for j in range(bearing.n):
        col = cmap(j) if bearing.n <= 20 else cmap(j / (bearing.n - 1))
        ax.plot(deg, cur[:, j], color=col, lw=1.3, label=f"coil {j + 1}")
    ax.set_xlim(0, 360)
    ax.set_xticks(range(0, 361, 60))
    ax.set_xlabel("force direction, deg from x")
    ax.set_ylabel(f"coil current, {cu}")
    ax.set_title(f"Coil currents at |f| = {F:.4g} {fu}")
    ax.grid(alpha=0.3)
    ax.legend(ncols=min(6, bearing.n), loc="upper center", bbox_to_anchor=(0.5, -0.16), fontsize=8)
    twin = ip.spec(
        [ip.line(deg, cur[:, j], f"coil {j + 1}", cu) for j in range(bearing.n)],
        ip.layout(
            f"Coil currents at |f| = {F:.4g} {fu}",
            "force direction, deg from x",
            f"coil current, {cu}",
        ),
    )
    return saved(
        ctx,
        fig,
        "coil_currents",
        f"The file's current law i = i_b + W u ({op.wiring}) driven to the load capacity "
        f"{F:.4g} {fu} in every direction: each coil's current over the force direction.",
        twin,
    )


def _gains_table(bearing, op):
    """Position stiffness, current gain and the operating point's other numbers."""
    fu, cu = _units(bearing)
    dirs = list(op.directions) or [f"q{j + 1}" for j in range(bearing.k)]
    kx, ki = op.position_stiffness_N_per_m, op.current_gain_N_per_A
    rows = [
        (f"position stiffness dF_{a}/d{b}", kx[i, j], f"{fu}/m")
        for i, a in enumerate(dirs)
        for j, b in enumerate(dirs)
    ]
    rows += [
        (f"current gain dF_{a}/du_{j + 1}", ki[i, j], f"{fu}/{op.input_unit}")
        for i, a in enumerate(dirs)
        for j in range(ki.shape[1])
    ]
    f0 = np.asarray(op.force_N, float)
    if np.any(np.abs(f0) > 1e-9 * max(1.0, op.load_capacity_N or 0.0)):  # else: none, no rows
        rows += [(f"force at the centre, bias alone, F_{a}", f0[i], fu) for i, a in enumerate(dirs)]
    rows.append(("peak bias flux density", float(np.abs(op.bias_flux_T).max()), "T"))
    if op.load_capacity_N is not None:
        rows.append(("load capacity (weakest direction)", op.load_capacity_N, fu))
    if op.load_capacity_direction_deg is not None:
        rows.append(("weakest force direction", op.load_capacity_direction_deg, "deg"))
    if op.copper_loss_W is not None:
        rows.append(("bias copper loss", op.copper_loss_W, "W"))
    return table(
        "Stiffness and current gain at the operating point",
        ("quantity", "value", "unit"),
        rows,
        "Position stiffness with the currents held (positive: the destabilizing pull towards "
        f"the poles); current gain of the control inputs u ({op.input_unit}) of the "
        f"'{op.wiring}' wiring.",
    )


def _bias_table(bearing, op):
    fu, cu = _units(bearing)
    ang = bearing.angles_deg or (None,) * bearing.n
    return table(
        "Bias per pole",
        ("pole", "angle (deg)", f"bias current ({cu})", "bias flux density (T)"),
        ((j + 1, ang[j], op.bias_currents_A[j], op.bias_flux_T[j]) for j in range(bearing.n)),
    )


def _fault_table(bearing, faults):
    fu, _ = _units(bearing)
    tab = faults["table"]
    return table(
        f"Fault tolerance: load-capacity-optimal W with up to {tab['max_failed']} failed coil(s)",
        ("case", "coils on (1 = working)", f"load capacity ({fu})", "% of intact", "residual"),
        (
            (
                _failed_label(c["active"]),
                c["active"],
                c["f_max"] * faults["scale"],
                c["relative_load_capacity"],
                c["residual"],
            )
            for c in tab["fault_cases"]
        ),
        "One failure map per symmetry orbit of the bearing (Meeker 1996 ch 8.4-8.5); the "
        "capacity of the optimal W is the load at which the first stator section saturates, "
        "at the best bias ratio.",
    )


def closed_loop(bearing, ctx: Context, part: Part) -> None:
    """The hook for the closed loop of a bearing with a controller: the comparisons, figures,
    tables, notes and data of :func:`magsus.report.closed_loop.closed_loop_section` (when
    that module exists and the file has ``[plant]`` or ``[controller]``) join this part."""
    try:
        from magsus.report.closed_loop import closed_loop_section
    except ModuleNotFoundError as exc:
        if exc.name == "magsus.report.closed_loop":
            return  # the closed loop is not built yet
        raise
    sec = attempt(part, "closed loop", lambda: closed_loop_section(bearing, ctx.figdir))
    if sec is None:  # no [plant] or [controller] in the file
        return
    part.comparisons += list(sec.comparisons)
    part.figures += list(sec.figures)
    part.tables += list(sec.tables)
    part.notes += ([f"closed loop: {sec.summary}"] if sec.summary else []) + list(sec.notes)
    part.data["closed_loop"] = sec.data


def bearing_part(bearing, ctx: Context) -> tuple[Part, str]:
    """Figures, tables and numbers of a radial bearing; and the section summary."""
    import magsus

    part = Part()
    result = magsus.analyze(bearing)
    part.data["analysis"] = result.to_dict()
    op = result.operating_point
    faults = None
    if bearing.k == 2 and bearing.angles_deg:
        faults = attempt(part, "fault tolerance", lambda: fault_cases(bearing, ctx))
    if op is None:
        part.notes.append(
            "no operating point: give [operating_point] (bias_flux or bias_currents, b_sat) in "
            "the file for the stiffness, the current gain, the bias flux and the load capacity"
        )
    polar = attempt(
        part, "load capacity polar plot", lambda: _polar(bearing, op, faults, ctx, part)
    )
    if polar is not None:
        part.figures.append(polar)
    if op is not None:
        part.figures.append(_bias_flux(bearing, op, ctx))
        if op.load_capacity_N is not None and bearing.k == 2:
            part.figures.append(_coil_currents(bearing, op, ctx))
        part.tables += [_gains_table(bearing, op), _bias_table(bearing, op)]
        part.notes += list(op.notes)
    if faults is not None:
        part.tables.append(_fault_table(bearing, faults))
        tab = faults["table"]
        part.data["fault_tolerance"] = {
            "max_failed": tab["max_failed"],
            "reference_load_capacity": tab["reference_f_max"] * faults["scale"],
            "cases": [
                {
                    "active": c["active"],
                    "load_capacity": c["f_max"] * faults["scale"],
                    "relative_load_capacity": c["relative_load_capacity"],
                    "residual": c["residual"],
                }
                for c in tab["fault_cases"]
            ],
            "unit": _units(bearing)[0],
        }
    closed_loop(bearing, ctx, part)
    part.notes += list(result.to_dict().get("notes", []))
    return part, _summary(bearing, result)


def _summary(bearing, result) -> str:
    fu, _ = _units(bearing)
    op = result.operating_point
    text = (
        f"{bearing.n} poles, force directions {', '.join(result.directions)}, {result.units}; "
        f"all forces realizable: {'yes' if result.realizable['verdict'] else 'no'}."
    )
    if op is not None and op.load_capacity_N is not None:
        text += (
            f" Load capacity of the file's law {op.load_capacity_N:.4g} {fu} at b_sat "
            f"{op.b_sat_T:g} T; position stiffness {op.position_stiffness_N_per_m[0, 0]:.4g} "
            f"{fu}/m, current gain {op.current_gain_N_per_A[0, 0]:.4g} {fu}/{op.input_unit}."
        )
    return text
