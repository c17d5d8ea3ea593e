"""The closed-loop part of a bearing's report section: Bode, Nyquist and sensitivity of the
loop, the dynamic stiffness and damping, the largest step load (nonlinear against linear) and
the recovery from every unique coil failure.

:func:`closed_loop_section` takes any SI radial bearing whose file has the closed-loop tables
(``[plant]``, ``[controller]``, optionally ``[amplifier]`` and ``[sensor]``) and returns a
:class:`~magsus.report.model.Section` (None for a bearing without them): the user-system
report (:mod:`magsus.report.system_bearing`) joins its figures and tables to the bearing's
part, and the study :mod:`magsus.studies.closed_loop` shows the built-in ``bearing-sym8-si``.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path
from typing import Any

import numpy as np

from magsus.report.model import Comparison, Figure, Section, Table

LOAD_FRACTIONS = (0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0)
"""Step loads of the nonlinear-versus-linear comparison, as fractions of the largest."""

STEP_WINDOW = 0.05
"""s: the window of a step-load run."""

SMALL_LOAD_TOLERANCE = 0.01
"""Relative agreement of the nonlinear and linear peak excursions at the smallest load."""


def has_closed_loop(bearing) -> bool:
    """True when the bearing's file has a ``[controller]`` or a ``[plant]`` table."""
    cfg = getattr(bearing, "config", None)
    return cfg is not None and (cfg.controller is not None or cfg.plant is not None)


def _name(bearing) -> str:
    """The file's ``name`` key, else the bearing's label."""
    cfg = getattr(bearing, "config", None)
    return str(getattr(cfg, "name", "") or bearing.name)


def _prefix(bearing) -> str:
    name = re.sub(r"[^A-Za-z0-9]+", "-", _name(bearing)).strip("-").lower()[:40] or "bearing"
    tag = hashlib.sha1(str(bearing.source).encode()).hexdigest()[:6]
    return f"closed-loop-{name}-{tag}"


def _fig_bode(loop, ana, path: Path) -> Figure:
    from magsus.dynamics.margins import channel_responses, db, frequency_grid
    from magsus.plotting import new_figure, save

    w = frequency_grid(loop, 100)
    L, S, _ = channel_responses(loop, w)
    f = w / (2 * np.pi)
    fig, (a1, a2) = new_figure(2, 1, size=(7.0, 5.6), sharex=True)
    a1.semilogx(f, db(L[:, 0]))
    a1.axhline(0.0, color="0.5", lw=0.8)
    a1.set_ylabel("|L| (dB)")
    a2.semilogx(f, np.degrees(np.unwrap(np.angle(L[:, 0]))))
    a2.axhline(-180.0, color="0.5", lw=0.8)
    a2.set_ylabel("phase of L (deg)")
    a2.set_xlabel("frequency (Hz)")
    if ana.phase_margin_hz:
        for ax in (a1, a2):
            ax.axvline(ana.phase_margin_hz, color="C3", ls=":", lw=0.8)
    name = save(fig, path)
    return Figure(
        name,
        "Bode plot of the loop L = C G_s P G_a broken at the amplifier input (axis x, the other "
        f"loops closed); gain crossover at {ana.phase_margin_hz or 0:.4g} Hz (dotted), phase "
        f"margin {ana.phase_margin_deg:.1f} deg, gain margins {ana.gain_margin_upper_db:.1f} dB "
        f"up and {ana.gain_margin_lower_db:.1f} dB down.",
    )


def _fig_nyquist(loop, ana, path: Path) -> Figure:
    from magsus.dynamics.margins import channel_responses, frequency_grid
    from magsus.plotting import new_figure, save

    w = frequency_grid(loop, 100)
    L = channel_responses(loop, w)[0][:, 0]
    fig, ax = new_figure(size=(5.8, 5.2))
    ax.plot(L.real, L.imag, "C0", label="L(jw), w > 0")
    ax.plot(L.real, -L.imag, "C0", ls="--", lw=0.8, label="w < 0")
    t = np.linspace(0, 2 * np.pi, 361)
    ax.plot(np.cos(t), np.sin(t), color="0.6", lw=0.8, label="unit circle")
    r = 1.0 / ana.sensitivity_peak
    ax.plot(-1 + r * np.cos(t), r * np.sin(t), "C3", lw=0.8, label="1 / max|S| about -1")
    ax.plot([-1], [0], "kx")
    lim = 3.0
    ax.set_xlim(-lim - 1, lim - 1)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.set_xlabel("Re L")
    ax.set_ylabel("Im L")
    ax.legend(fontsize=8, loc="upper right")
    name = save(fig, path)
    return Figure(
        name,
        "Nyquist plot of L (axis x), zoomed to -1: the open loop has one unstable pole per "
        "axis, so a stable closed loop needs one counter-clockwise encirclement of -1 (an "
        f"integrator closes the curve at infinity); the red circle of radius 1/max|S| = {r:.3f} "
        "about -1 touches it.",
    )


def _fig_sensitivity(loop, ana, path: Path) -> Figure:
    from magsus.dynamics.margins import ISO_ZONE_LIMITS, channel_responses, db, frequency_grid
    from magsus.plotting import new_figure, save

    w = frequency_grid(loop, 100)
    S = channel_responses(loop, w)[1][:, 0]
    f = w / (2 * np.pi)
    fig, ax = new_figure(size=(7.0, 4.2))
    ax.semilogx(f, db(S), label="|S| (axis x)")
    for zone, lim in zip("ABC", ISO_ZONE_LIMITS):
        ax.axhline(db(lim), color="0.5", ls=":", lw=0.8)
        ax.text(
            f[0], db(lim), f" zone {zone} below {lim:g} ({db(lim):.2f} dB)", fontsize=8, va="bottom"
        )
    ax.plot([ana.sensitivity_peak_hz], [ana.sensitivity_peak_db], "C3o")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("|S| (dB)")
    name = save(fig, path)
    return Figure(
        name,
        f"Sensitivity S = 1/(1 + L) with the ISO 14839-3 zone limits: peak "
        f"{ana.sensitivity_peak:.3f} ({ana.sensitivity_peak_db:.2f} dB) at "
        f"{ana.sensitivity_peak_hz:.4g} Hz, zone {ana.iso14839_zone}.",
    )


def _fig_dynamic(dyn: dict, path: Path) -> Figure:
    from magsus.plotting import new_figure, save

    f = np.asarray(dyn["frequency_hz"])
    if "kxx" in dyn:
        k, c = np.asarray(dyn["kxx"]), np.asarray(dyn["cxx"])
    else:  # another actuator: the first coordinate's own coefficients
        k, c = np.asarray(dyn["k"])[:, 0, 0], np.asarray(dyn["c"])[:, 0, 0]
    fig, (a1, a2) = new_figure(2, 1, size=(7.0, 5.2), sharex=True)
    a1.semilogx(f, k / 1e6)
    a1.set_ylabel("k_xx (MN/m)")
    a2.semilogx(f, c)
    a2.set_ylabel("c_xx (N s/m)")
    a2.set_xlabel("frequency (Hz)")
    name = save(fig, path)
    return Figure(
        name,
        "Dynamic stiffness and damping of the bearing, F = -(k + j w c) x with k + j w c = "
        "K_i G_a C G_s (jw) - K_x (ROSS's sign and the coefficients of its BearingElement).",
    )


def _step_comparison(bearing, limit, say) -> dict[str, Any]:
    """Peak deviation from the loaded equilibrium per step load: exact force, linearized
    force (same simulation) and the continuous linear closed loop (without sensor noise)."""
    from magsus.systems.radial_bearing.simulation import prepare, simulate

    setup = prepare(bearing, noise_rms=0.0)

    a = np.deg2rad(limit.direction_deg)
    d = np.array([np.cos(a), np.sin(a)])
    t = np.arange(0.0, STEP_WINDOW + 1e-12, 1e-5)
    unit = float(np.max(np.linalg.norm(setup.loop.step_response(d, t), axis=1)))
    rows = []
    for frac in LOAD_FRACTIONS:
        F = frac * limit.step_load_N
        say(f"step load {F:.3g} N")
        peaks = []
        for model in ("exact", "linearized"):
            sim = simulate(setup, STEP_WINDOW, step_load=F * d, force_model=model)
            peaks.append(float(np.max(np.linalg.norm(sim.x - setup.x0, axis=1))))
            if model == "exact":
                current, flux = sim.max_current_A, sim.max_flux_T
        rows.append(
            {
                "load_N": F,
                "exact_m": peaks[0],
                "linearized_m": peaks[1],
                "linear_m": F * unit,
                "max_current_A": current,
                "max_flux_T": flux,
            }
        )
    return {"direction_deg": limit.direction_deg, "rows": rows}


def _fig_steps(cmp: dict, clearance: float, x0: np.ndarray, path: Path) -> Figure:
    from magsus.plotting import new_figure, save

    rows = cmp["rows"]
    F = [r["load_N"] for r in rows]
    fig, ax = new_figure(size=(6.6, 4.4))
    ax.plot(F, [1e6 * r["linear_m"] for r in rows], "k--", label="linear closed loop")
    ax.plot(F, [1e6 * r["linearized_m"] for r in rows], "C1s-", ms=4, label="linearized force")
    ax.plot(F, [1e6 * r["exact_m"] for r in rows], "C0o-", ms=4, label="exact force")
    room = 1e6 * (clearance - float(np.linalg.norm(x0)))
    ax.axhline(room, color="C3", ls=":", label="backup clearance (from the equilibrium)")
    ax.set_xlabel("step load (N)")
    ax.set_ylabel("peak excursion from the equilibrium (um)")
    ax.legend(fontsize=8)
    name = save(fig, path)
    return Figure(
        name,
        f"Peak excursion after a step load towards {cmp['direction_deg']:.0f} deg (no sensor "
        "noise): the exact "
        "quadratic force at the actual gaps, the force linearized about the operating point "
        "(same simulation: amplifier, sensor, digital controller, limits) and the continuous "
        "linear closed loop. They part where the gaps change noticeably and the currents and "
        "flux grow.",
    )


def _fig_faults(runs, path: Path) -> Figure:
    from magsus.plotting import new_figure, save

    fig, ax = new_figure(size=(7.4, 4.6))
    tf = ts = None
    clearance = None
    for row, sim in runs:
        if not row.failed:
            continue
        ax.plot(
            1e3 * sim.t,
            1e6 * np.linalg.norm(sim.x, axis=1),
            lw=0.9,
            label=f"{row.case}: {row.active}",
        )
        tf, ts, clearance = sim.fail_at_s, sim.switch_at_s, sim.backup_clearance_m
    if tf is not None:
        ax.axvline(1e3 * tf, color="0.4", ls=":", lw=0.8)
        ax.axvline(1e3 * ts, color="0.4", ls="--", lw=0.8)
        ax.axhline(1e6 * clearance, color="C3", ls=":")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("|x| (um)")
    ax.legend(fontsize=7, ncol=2, title="case: coils on", title_fontsize=7)
    name = save(fig, path)
    return Figure(
        name,
        "Rotor excursion after each unique coil failure (dotted: the failure; dashed: the "
        "switch to the fault-tolerant W after the detection delay; red: backup clearance).",
    )


DETECTION_DELAYS_S = (0.5e-3, 1e-3, 2e-3, 3e-3, 4e-3, 5e-3)
"""Detection delays tried on the worst fault case, s."""


def _delay_table(bearing, runs, setup) -> tuple[Table, list[dict]]:
    """The worst fault case (largest peak excursion) with other detection delays."""
    from magsus.systems.radial_bearing.fault_recovery import fault_laws
    from magsus.systems.radial_bearing.simulation import prepare, simulate

    row, sim = max(((r, s) for r, s in runs if r.failed), key=lambda t: t[0].max_excursion_m)
    law = next(w for w in fault_laws(setup) if w.active == row.active)
    out = []
    for d in DETECTION_DELAYS_S:
        su = prepare(bearing, detection_delay_s=d)
        s = simulate(su, sim.duration_s, failure=law, fail_at=sim.fail_at_s)
        out.append(
            {"detection_delay_s": d, "status": s.status, "max_excursion_m": s.max_excursion_m}
        )
    table = Table(
        f"The worst fault case ({row.case}: coils on {row.active}) with other detection delays",
        ("detection delay ms", "status", "peak excursion um"),
        tuple(
            (f"{1e3 * r['detection_delay_s']:g}", r["status"], f"{1e6 * r['max_excursion_m']:.1f}")
            for r in out
        ),
        note="the rotor runs on the intact law, one to three coils short, until the switch",
    )
    return table, out


def _margins_table(res) -> Table:
    a = res.analysis
    return Table(
        "Closed loop: margins and sensitivity",
        ("quantity", "value"),
        (
            ("stable", "yes" if a.stable else "NO"),
            ("largest pole real part (1/s)", f"{float(np.max(a.poles[:, 0])):.4g}"),
            ("gain margin, smallest (dB)", f"{a.gain_margin_db:.2f}"),
            (
                "gain margin up / down (dB)",
                f"{a.gain_margin_upper_db:.2f} / {a.gain_margin_lower_db:.2f}",
            ),
            (
                "phase margin (deg) at (Hz)",
                f"{a.phase_margin_deg:.1f} at {a.phase_margin_hz:.4g}"
                if a.phase_margin_hz
                else f"{a.phase_margin_deg}",
            ),
            (
                "sensitivity peak (abs, dB, Hz)",
                f"{a.sensitivity_peak:.3f}, {a.sensitivity_peak_db:.2f}, "
                f"{a.sensitivity_peak_hz:.4g}",
            ),
            ("ISO 14839-3 zone", a.iso14839_zone),
        ),
    )


def _step_table(cmp: dict, limit) -> Table:
    rows = tuple(
        (
            f"{r['load_N']:.4g}",
            f"{1e6 * r['exact_m']:.3f}",
            f"{1e6 * r['linearized_m']:.3f}",
            f"{1e6 * r['linear_m']:.3f}",
            f"{100 * (r['exact_m'] / r['linear_m'] - 1):+.2f}",
            f"{r['max_current_A']:.3g}",
            f"{r['max_flux_T']:.3g}",
        )
        for r in cmp["rows"]
    )
    return Table(
        f"Step loads towards {limit.direction_deg:.0f} deg: peak excursion from the equilibrium "
        f"(largest step that stays off the backup clearance: {limit.step_load_N:.4g} N)",
        (
            "load N",
            "exact um",
            "linearized um",
            "linear um",
            "exact vs linear %",
            "peak A",
            "peak T",
        ),
        rows,
    )


def _fault_table(rows, setup) -> Table:
    out = tuple(
        (
            r.case,
            r.active,
            ", ".join(map(str, r.failed)) or "-",
            f"{r.load_capacity_N:.4g}",
            "yes" if r.linear_stable else "NO",
            f"{r.sensitivity_peak:.3f} ({r.iso14839_zone})",
            r.status,
            f"{1e6 * r.max_excursion_m:.2f}",
            f"{r.max_current_A:.3g}",
            f"{r.max_flux_T:.3g}",
            r.why or "-",
        )
        for r in rows
    )
    c = setup.settings.controller
    return Table(
        "Coil failures: the law switches to the fault-tolerant W of the failure map after "
        f"{1e3 * c['detection_delay_s']:g} ms (unique maps of App. A, case 1 intact)",
        (
            "case",
            "coils on",
            "failed",
            "capacity N",
            "post-fault loop stable",
            "max|S| (zone)",
            "status",
            "peak um",
            "peak A",
            "peak T",
            "why",
        ),
        out,
    )


def closed_loop_section(
    bearing,
    figdir: Path,
    *,
    title: str | None = None,
    fault_cases: bool = True,
    progress=None,
) -> Section | None:
    """The closed-loop section of ``bearing`` (module docstring), or None when its file has
    no ``[plant]`` or ``[controller]``; figures are written to ``figdir``.

    Raises
    ------
    MagsusError
        The closed loop cannot be built (e.g. no mass, no operating point, not SI).
    """
    from magsus.systems.radial_bearing.closed_loop import closed_loop
    from magsus.systems.radial_bearing.fault_recovery import max_step_load, recovery_runs
    from magsus.systems.radial_bearing.simulation import prepare

    if not has_closed_loop(bearing):
        return None
    say = progress or (lambda msg: None)
    figdir = Path(figdir)
    pre = _prefix(bearing)
    say("closed loop: margins and sensitivity")
    res = closed_loop(bearing)
    loop, ana = res.loop, res.analysis
    figures = [
        _fig_bode(loop, ana, figdir / f"{pre}-bode.png"),
        _fig_nyquist(loop, ana, figdir / f"{pre}-nyquist.png"),
        _fig_sensitivity(loop, ana, figdir / f"{pre}-sensitivity.png"),
        _fig_dynamic(res.dynamic_stiffness, figdir / f"{pre}-dynamic-stiffness.png"),
    ]
    tables = [_margins_table(res)]
    comparisons: list[Comparison] = []
    notes = [
        "Linear loop: the rigid mass m x'' = K_x x + K_i u of the operating point, a first-order "
        "current amplifier, a first-order sensor with a Pade delay, the controller of the file; "
        "margins loop-at-a-time at the amplifier input (ISO 14839-3's injection point).",
        "Simulation: the exact force i'M_j(x)i at the actual gaps (closed-form magnetic circuit), "
        "the amplifier lag with current and voltage (slew) limits of App. B.2, sensor lag, delay "
        "and noise, the digital controller at its sample rate; iron is linear, so a peak flux "
        "above b_sat means the model overstates the force there.",
    ]
    data: dict[str, Any] = {"closed_loop": res.to_dict()}
    setup = prepare(bearing)
    data["static_equilibrium_m"] = setup.x0.tolist()
    if bearing.k == 2:
        say("closed loop: largest step load")
        limit = max_step_load(setup, duration=STEP_WINDOW)
        data["max_step_load"] = limit.to_dict()
        cmp = _step_comparison(bearing, limit, say)
        data["step_loads"] = cmp
        figures.append(_fig_steps(cmp, setup.clearance, setup.x0, figdir / f"{pre}-steps.png"))
        tables.append(_step_table(cmp, limit))
        small = cmp["rows"][0]
        rel = small["exact_m"] / small["linear_m"] - 1
        comparisons.append(
            Comparison(
                f"peak excursion after a {small['load_N']:.3g} N step: nonlinear simulation vs "
                "the linear closed loop",
                small["exact_m"],
                small["linear_m"],
                f"{100 * SMALL_LOAD_TOLERANCE:g} %",
                bool(abs(rel) <= SMALL_LOAD_TOLERANCE),
                "m",
                "no sensor noise; the linear closed loop is continuous, the simulation "
                "samples the controller",
            )
        )
    if fault_cases and bearing.k == 2 and bearing.angles_deg:
        say("closed loop: coil failures")
        from magsus.errors import MagsusError

        try:
            runs = recovery_runs(setup)
        except MagsusError as exc:
            notes.append(f"coil failures: not simulated ({exc})")
            runs = []
        if runs:
            rows = [r for r, _ in runs]
            data["fault_cases"] = [r.to_dict() for r in rows]
            tables.append(_fault_table(rows, setup))
            figures.append(_fig_faults(runs, figdir / f"{pre}-faults.png"))
            say("closed loop: detection delays")
            delay_table, delays = _delay_table(bearing, runs, setup)
            tables.append(delay_table)
            data["detection_delays_worst_case"] = delays
            failed = [r for r in rows if r.failed]
            n_ok = sum(bool(r.recovered) for r in failed)
            comparisons.append(
                Comparison(
                    "unique fault cases (1 to 3 coils failed) from which the rotor recovers",
                    n_ok,
                    len(failed),
                    "all",
                    n_ok == len(failed),
                    "",
                    "; ".join(f"case {r.case}: {r.why}" for r in failed if not r.recovered),
                )
            )
    a = ana
    summary = (
        f"{_name(bearing)}: closed loop {a.status}, phase margin {a.phase_margin_deg:.1f} deg, "
        f"gain margins {a.gain_margin_upper_db:.1f} dB up / {a.gain_margin_lower_db:.1f} dB "
        f"down, sensitivity peak {a.sensitivity_peak:.2f} ({a.sensitivity_peak_db:.1f} dB) at "
        f"{a.sensitivity_peak_hz:.3g} Hz: ISO 14839-3 zone {a.iso14839_zone}."
    )
    if "max_step_load" in data:
        summary += f" Largest step load {data['max_step_load']['step_load_N']:.4g} N."
    if "fault_cases" in data:
        failed = [r for r in data["fault_cases"] if r["failed"]]
        summary += (
            f" Recovers from {sum(bool(r['recovered']) for r in failed)} of {len(failed)} "
            "unique coil failures."
        )
    return Section(
        title or f"Closed loop: {_name(bearing)}",
        summary,
        tuple(comparisons),
        tuple(tables),
        tuple(figures),
        tuple(notes),
        data,
    )
