"""Two magnets (Hebbale & Taylor section 3, Table 2, Figs 4-7): the audit of the printed
gains, our design, the equilibria, the Hopf point and fold, the limit cycle and the
sensitivity of the Hopf speed to the choices the paper leaves open."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from magsus.reference import hebbale_taylor as pub
from magsus.studies.parts import Part
from magsus.studies.rotor.common import central_hopf, cmp, fold_speeds, loci_figure
from magsus.systems.rotor import dynamics as dy
from magsus.systems.rotor.analysis import bearing_model, fmt_poles
from magsus.systems.rotor.models import Bearing, magnetic_pressure_check


@dataclass(frozen=True)
class TwoMagnets:
    """The two-magnet bearing with our zero-speed design, the audit of the printed gains,
    the equilibria at rest and the centre continued in speed to 50000 rpm."""

    system: Any
    plant: Bearing
    model: Bearing
    design: dy.Design
    audit: Any
    equilibria: list
    branch: Any

    @property
    def outer(self) -> list[float]:
        """y of the two outlying equilibria at rest, ascending (m)."""
        return sorted(e.state[1] for e in self.equilibria[1:])

    @property
    def hopf(self):
        """The Hopf bifurcation of the centre before its fold, or None."""
        h = central_hopf(self.branch)
        return h[0] if h else None

    @property
    def folds(self) -> list[float]:
        """Fold speeds of the continued centre (rpm)."""
        return fold_speeds(self.branch)


def analyse(system, plant: Bearing) -> TwoMagnets:
    """Our design (zero-speed pole placement), the gain audit, equilibria, continuation."""
    m2, des2, _ = bearing_model(system)
    audit = dy.audit_published(plant, system)
    eqs2 = dy.equilibria(m2, 0.0)
    return TwoMagnets(
        system, plant, m2, des2, audit, eqs2, dy.continue_in_speed(m2, m2.x_ref, 50000.0)
    )


def audit_comparison(t: TwoMagnets):
    """Table 2: the printed gains do not place the stated poles (best reading)."""
    best = t.audit.readings[0]
    return cmp(
        "two magnets: published Table 2 gains, closed-loop pole distance from "
        "-1000,-1000,-100+-100j (best reading)",
        round(best.distance, 1),
        0.0,
        "none (not a reproduction)",
        None,
        "1/s",
        f"best reading '{best.reading}', poles "
        f"{fmt_poles(best.poles)}; trace {best.trace:.0f} vs "
        f"{t.audit.design_trace:.0f}: the printed gains cannot place them",
    )


def audit_table(t: TwoMagnets):
    """Table 2 audited: closed-loop poles of every reading of the printed gains."""
    from magsus.report import Table

    return Table(
        "Gain audit: closed-loop poles of the published two-magnet gains",
        ("reading", "poles (1/s)", "distance (1/s)", "trace (1/s)"),
        tuple(
            (r.reading, fmt_poles(r.poles), round(float(r.distance), 1), round(float(r.trace), 1))
            for r in t.audit.readings
        ),
        "Design model: App.-A linearisation at the centred zero-speed "
        "equilibrium (eq 23). Any gain placing the stated poles has trace "
        f"{t.audit.design_trace:.0f} 1/s (the sum of the poles).",
    )


def gains_table(t: TwoMagnets):
    """Table 2 replaced: our rank-one two-magnet gains."""
    from magsus.report import Table

    return Table(
        "Our two-magnet gains (E = E0 + K X, X = (ydot, y, dI1, dI3))",
        ("magnet", "ydot (V s/m)", "y (V/m)", "dI1 (V/A)", "dI3 (V/A)"),
        tuple((name, *map(float, row)) for name, row in zip(("top", "bottom"), t.design.gains)),
        "Rank one along the input direction (3, 1), the ratio of the rows of "
        "Table 2; poles exactly at the design values in the App.-A model; "
        "App.-B model at 0 rpm: "
        f"{fmt_poles(t.design.field_poles)} 1/s.",
    )


def equilibrium_comparisons(t: TwoMagnets) -> list:
    """Eq A.3 and section 3: the flux density at the centre and the three equilibria."""
    bmax = magnetic_pressure_check(t.model)
    outer = t.outer
    n_eq = len(t.equilibria)
    return [
        cmp(
            "two magnets: largest pole flux density at the centred point (eq A.3)",
            bmax,
            "< 1.5",
            "below saturation",
            bmax < 1.5,
            "T",
            "the paper keeps B well below 1.5-2.0 T",
        ),
        cmp(
            "two magnets: number of equilibria at 0 rpm",
            n_eq,
            pub.TWO_N_EQUILIBRIA,
            "exact",
            n_eq == pub.TWO_N_EQUILIBRIA,
        ),
        cmp(
            "two magnets: upper outlying equilibrium y",
            float(f"{outer[-1] * 1e3:.4g}"),
            round(pub.TWO_OUTER_EQUILIBRIA[0] * 1e3, 6),
            "none (not a reproduction)",
            None,
            "mm",
            "depends on the controller; the published gains are not recoverable",
        ),
        cmp(
            "two magnets: lower outlying equilibrium y",
            float(f"{outer[0] * 1e3:.4g}"),
            round(pub.TWO_OUTER_EQUILIBRIA[1] * 1e3, 6),
            "none (not a reproduction)",
            None,
            "mm",
            "as above",
        ),
    ]


def bifurcation_comparisons(t: TwoMagnets) -> list:
    """Section 3 and Fig. 5: the Hopf speed and kind of the centre and its fold."""
    h2, fold2 = t.hopf, t.folds
    out = []
    if h2 is not None:
        out.append(
            cmp(
                "two magnets: Hopf speed (located to 1e-3 rpm)",
                round(h2.p, 1),
                pub.TWO_HOPF_RPM,
                "none (not a reproduction)",
                None,
                "rpm",
                "our controller; the published gains do not place the stated "
                "poles, so their Hopf speed belongs to a controller we cannot "
                "recover (issue 7)",
            )
        )
        out.append(
            cmp(
                f"two magnets: Hopf criticality (first Lyapunov coefficient {h2.lyapunov:.3g})",
                h2.criticality,
                pub.TWO_HOPF_KIND,
                "same kind",
                h2.criticality == pub.TWO_HOPF_KIND,
            )
        )
    if fold2:
        out.append(
            cmp(
                "two magnets: fold (centre and lower points coalesce)",
                fold2[0],
                pub.TWO_FOLD_RPM,
                "8 %",
                abs(fold2[0] / pub.TWO_FOLD_RPM - 1) < 0.08,
                "rpm",
                "after the Hopf, as published" if h2 and fold2[0] > h2.p else "",
            )
        )
    return out


def _zero_current_point(m2, ys):
    """y where both steady currents vanish (rank-one gain), or None if not in ``ys``."""
    from scipy.optimize import brentq

    def cur_top(y):
        """Steady current of the top magnet at displacement y (A)."""
        return float(m2.steady_currents(np.array([0.0, y]))[0])

    return brentq(cur_top, ys[0], ys[-1]) if cur_top(ys[0]) * cur_top(ys[-1]) < 0 else None


def fig4_static_force(t: TwoMagnets, figdir):
    """Fig. 4: net static force minus weight with our feedback, at four speeds."""
    from magsus.plotting import new_figure, save
    from magsus.report import Figure

    m2, outer = t.model, t.outer
    fig, ax = new_figure()
    ys = np.linspace(-0.98, 0.98, 400) * m2.clearance
    rr = np.stack([np.zeros_like(ys), ys])
    for r_ in (0.0, 20000.0, 40000.0, 46000.0):
        ax.plot(ys * 1e3, m2.static_residual(rr, r_)[1], label=f"{r_:.0f} rpm")
    # rank-one gain: both steady currents I = I0 + v (k . X) vanish at one displacement,
    # where the force is minus the weight at every speed
    y_zero = _zero_current_point(m2, ys)
    i_up = m2.steady_currents(np.array([0.0, outer[-1]]))
    if y_zero is not None:
        i_zero = m2.steady_currents(np.array([0.0, y_zero]))
        f_zero = float(m2.static_residual(np.array([0.0, y_zero]), 0.0)[1])
        neg = m2.steady_currents(rr)[0] < 0
        ax.fill_between(
            ys * 1e3,
            -600,
            600,
            where=neg,
            color="0.88",
            zorder=0,
            label="coil currents\nreversed (I < 0)",
        )
        ax.plot(
            y_zero * 1e3, f_zero, "kD", ms=6, label=f"I1 = I3 = 0: force = -weight = {f_zero:.1f} N"
        )
    ax.axhline(0, color="k", lw=0.6)
    for sgn in (-1, 1):
        ax.axvline(sgn * m2.clearance * 1e3, color="k", ls=":", lw=0.8)
    ax.set_xlim(-1.05 * m2.clearance * 1e3, 1.05 * m2.clearance * 1e3)
    ax.set_ylim(-600, 600)
    ax.set_xlabel("shaft displacement y (mm)")
    ax.set_ylabel("net magnetic force - weight (N)")
    ax.set_title("Fig. 4: net force with feedback, two magnets")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    zero_txt = (
        ""
        if y_zero is None
        else f" Every curve passes through {f_zero:.1f} N at y = {y_zero * 1e3:.4f} mm "
        "(diamond): with the rank-one gain along (3, 1) both steady currents "
        "vanish there together (residual "
        f"{max(abs(i_zero[0]), abs(i_zero[1])):.0e} A), so the force is just minus "
        "the weight, whatever the speed. Above it (grey) the currents are "
        "negative; the force stays attractive (F ~ I^2). The upper outlying "
        f"equilibrium (+{outer[-1] * 1e3:.3f} mm, I1 = {i_up[0]:.2f} A, I3 = "
        f"{i_up[1]:.2f} A) lies {'inside' if i_up[0] < 0 else 'outside'} this "
        "reversed-current region. Where the curves meet depends on the input "
        "direction."
    )
    return Figure(
        save(fig, figdir / "rotor_fig4_two_force.png"),
        "Fig. 4 analogue: static net force minus weight with our feedback, at "
        "four speeds; dotted: pole faces (y = +-Delta / cos theta). Three "
        "zeros (equilibria) at 0 rpm; with speed the centre drifts down and "
        "meets the lower one (fold)." + zero_txt,
    )


def fig5_equilibria(t: TwoMagnets, figdir):
    """Fig. 5: equilibria versus speed (centre through its fold, upper outlying point)."""
    from magsus.plotting import new_figure, save
    from magsus.report import Figure

    m2, br2 = t.model, t.branch
    fig, ax = new_figure()
    st = br2.stable
    ax.plot(br2.p, br2.x[:, 1] * 1e3, "k-", lw=0.8)
    ax.plot(br2.p[st], br2.x[st, 1] * 1e3, "b.", ms=3, label="stable")
    ax.plot(br2.p[~st], br2.x[~st, 1] * 1e3, "r.", ms=3, label="unstable")
    kinds = set()
    for b in br2.bifurcations:
        lab = None if b.kind in kinds else ("fold" if b.kind == "fold" else "Hopf")
        kinds.add(b.kind)
        ax.plot(b.p, b.x[1] * 1e3, "ks" if b.kind == "fold" else "g*", ms=8, label=lab)
    up_end = None
    for e in t.equilibria[1:2]:
        bo = dy.continue_in_speed(m2, e.state, 50000.0)
        keep = bo.p >= 0
        ax.plot(
            bo.p[keep],
            bo.x[keep, 1] * 1e3,
            "r--",
            lw=0.8,
            label="upper outlying\nequilibrium (unstable)",
        )
        up_end = (float(bo.p[keep][-1]), float(bo.x[keep, 1][-1]))
    for sgn, lab in ((1, "pole faces\n(+-Delta / cos theta)"), (-1, None)):
        ax.axhline(sgn * m2.clearance * 1e3, color="k", ls=":", lw=0.8, label=lab)
    ax.set_xlim(left=0)
    ax.set_xlabel("spin speed (rpm)")
    ax.set_ylabel("equilibrium y (mm)")
    ax.set_title("Fig. 5: equilibria versus speed, two magnets")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return Figure(
        save(fig, figdir / "rotor_fig5_two_equilibria.png"),
        "Fig. 5 analogue: pseudo-arclength continuation of the centre through "
        "the fold (square) into the lower branch; star: Hopf point; dashed: "
        "the upper outlying equilibrium, which climbs towards the top pole "
        "face"
        + (
            f" (y = {up_end[1] * 1e3:.3f} mm at {up_end[0]:.0f} rpm, "
            f"pole face at {m2.clearance * 1e3:.3f} mm)"
            if up_end
            else ""
        )
        + "; speeds clipped at 0 rpm.",
    )


def fig6_loci(t: TwoMagnets, figdir):
    """Fig. 6: eigenvalue loci of the centre from 0 rpm to the fold (Hopf crossing inset)."""
    br2, h2 = t.branch, t.hopf
    upto2 = int(np.argmax(br2.p)) + 1
    ev2 = br2.eigenvalues[:upto2]
    xl2 = (-1500.0, max(200.0, 1.15 * float(ev2.real.max())))
    n_off = int(np.sum(ev2.real < xl2[0]))
    return loci_figure(
        br2,
        figdir / "rotor_fig6_two_loci.png",
        xl2,
        "Fig. 6: eigenvalues of the centre versus speed",
        "Fig. 6 analogue: eigenvalue loci of the central equilibrium "
        "from 0 rpm to the fold (colour = speed); inset: the critical "
        "pair crossing Re = 0 at the Hopf point. "
        f"{n_off} of {ev2.size} plotted eigenvalues (the fast current "
        f"pole, down to {ev2.real.min():.0f} 1/s) lie left of the "
        "window; none lie right of it.",
        inset=(h2.frequency if h2 is not None else None),
    )


def limit_cycle(t: TwoMagnets):
    """Fig. 7: the simulated cycle 300 rpm above the Hopf point against the normal form,
    and the checks at +100, +300 and +1000 rpm (sorted by speed)."""
    h2 = t.hopf
    hp = dy.HopfPoint(h2.p, h2.frequency, float(h2.lyapunov), h2.x)
    chk = dy.check_limit_cycle(t.model, hp)
    comp = cmp(
        "two magnets: simulated limit cycle amplitude at Hopf + 300 rpm (from inside / outside)",
        f"{chk.from_inside:.3e} / {chk.from_outside:.3e}",
        f"{chk.predicted:.3e} (normal form)",
        "25 %",
        chk.stable_cycle,
        "m",
        "stable limit cycle: both runs settle on the predicted amplitude",
    )
    checks = [chk] + [dy.check_limit_cycle(t.model, hp, d_rpm=d_) for d_ in (100.0, 1000.0)]
    checks.sort(key=lambda c: c.rpm)
    return comp, checks


def fig7_limit_cycle(t: TwoMagnets, checks: list, figdir):
    """Fig. 7: limit-cycle amplitude above the Hopf point, normal form and simulation."""
    from magsus.dynamics.continuation import hopf_cycle_prediction, solve_equilibrium
    from magsus.plotting import new_figure, save
    from magsus.report import Figure

    m2, h2 = t.model, t.hopf
    dr = np.geomspace(1.0, 1500.0, 40)
    amp = []
    xg = h2.x
    for d_ in dr:
        xg = solve_equilibrium(m2.rhs, xg, h2.p + d_, scale=m2.state_scale).x
        amp.append(hopf_cycle_prediction(m2.rhs, h2, h2.p + d_, xg, m2.state_scale)[1])
    fig, ax = new_figure()
    ax.plot(
        np.r_[h2.p, h2.p + dr],
        np.r_[0.0, amp] * 1e3,
        "b-",
        label="normal form (first Lyapunov coefficient)",
    )
    for j, c in enumerate(checks):
        ax.plot(
            [c.rpm, c.rpm],
            [c.from_inside * 1e3, c.from_outside * 1e3],
            "ro-",
            ms=4,
            label="simulation (ends of runs from inside / outside)" if j == 0 else None,
        )
    ax.plot(h2.p, 0.0, "g*", ms=10, label=f"Hopf {h2.p:.0f} rpm")
    ax.set_xlabel("spin speed (rpm)")
    ax.set_ylabel("limit cycle amplitude of y (mm)")
    ax.set_title("Fig. 7: limit cycle above the Hopf point, two magnets")
    ax.legend(fontsize=8)
    sim_txt = "; ".join(
        f"+{c.rpm - h2.p:.0f} rpm: predicted {c.predicted * 1e3:.4f} mm, runs end at "
        f"{c.from_inside * 1e3:.4f} mm ({100 * (c.from_inside / c.predicted - 1):+.0f} %)"
        f" and {c.from_outside * 1e3:.4f} mm "
        f"({100 * (c.from_outside / c.predicted - 1):+.0f} %): "
        + ("both within 25 %" if c.stable_cycle else "NOT both within 25 %")
        for c in checks
    )
    return Figure(
        save(fig, figdir / "rotor_fig7_limit_cycle.png"),
        "Fig. 7 analogue: predicted amplitude from the first Lyapunov "
        "coefficient (from the Hopf point, amplitude 0) and the simulated "
        "stable cycle (BDF with the Jacobian, 1.5 s, runs started at 0.6 "
        "and 1.3 times the prediction): " + sim_txt + ". Close to the "
        "Hopf point the cycle attracts slowly (1.5 s may not be enough "
        "to settle); far from it the normal form stops holding.",
    )


SENSITIVITY_CHOICES = [
    ("direction (3, 1) [default]", {}),
    ("direction (1, 0)", {"direction": (1.0, 0.0)}),
    ("direction (2, 1)", {"direction": (2.0, 1.0)}),
    ("direction (4, 1)", {"direction": (4.0, 1.0)}),
    ("direction (1, 1)", {"direction": (1.0, 1.0)}),
    ("direction (1, -1)", {"direction": (1.0, -1.0)}),
    ("python-control place (MIMO)", {"method": "place"}),
    ("LQR (Q = diag(1/scale^2), R = 0.01 I)", {"method": "lqr"}),
    ("10 harmonics", {"harmonics": 10}),
    ("50 harmonics", {"harmonics": 50}),
    ("100 harmonics", {"harmonics": 100}),
    ("200 harmonics (converged)", {"harmonics": 200}),
]
"""The open choices of the sensitivity table: (label, keywords of ``bearing_model``)."""


def sensitivity_rows(system) -> list[tuple]:
    """Delta, Hopf (speed, kind) and fold of the centre for each of SENSITIVITY_CHOICES."""
    rows = []
    for label, kw in SENSITIVITY_CHOICES:
        try:
            mm, _, _ = bearing_model(
                system,
                "placed",
                kw.get("direction"),
                kw.get("method", "direction"),
                kw.get("harmonics"),
            )
            bb = dy.continue_in_speed(mm, mm.x_ref, 60000.0)
            hh = central_hopf(bb)
            ff = fold_speeds(bb)
            rows.append(
                (
                    label,
                    f"{mm.gap * 1e3:.4f}",
                    round(hh[0].p) if hh else None,
                    hh[0].criticality if hh else "none",
                    round(ff[0]) if ff else None,
                )
            )
        except Exception as exc:  # noqa: BLE001 - a row per choice, failures reported
            rows.append((label, None, None, f"failed: {exc}", None))
    return rows


def converged_row(rows: list[tuple]):
    """The sensitivity row of the converged series (200 harmonics), or None."""
    return {r[0]: r for r in rows}.get("200 harmonics (converged)")


def sensitivity_table(t: TwoMagnets, rows: list[tuple]):
    """Section 3 ('many gain matrices give the same poles'): Hopf and fold per choice."""
    from magsus.report import Table

    h2 = t.hopf
    dir_hopf = [r[2] for r in rows if r[0].startswith("direction") and r[2] is not None]
    ratio_txt = (
        f"a factor of {max(dir_hopf) / min(dir_hopf):.1f} ({max(dir_hopf)}/{min(dir_hopf)} rpm)"
        if len(dir_hopf) >= 2
        else "an undetermined factor (fewer than two directions have a Hopf point)"
    )
    conv_row = converged_row(rows)
    conv_txt = (
        ""
        if conv_row is None or conv_row[2] is None or h2 is None
        else f" With the converged series (200 harmonics) Delta becomes {conv_row[1]} mm "
        f"and the Hopf speed {conv_row[2]} rpm ({100 * (conv_row[2] / h2.p - 1):+.1f}"
        " % from 25 harmonics)"
        + (f", the fold {conv_row[4]} rpm" if conv_row[4] else "")
        + ": the truncation does not explain "
        f"the gap to {pub.TWO_HOPF_RPM:.0f} rpm."
    )
    return Table(
        "Two magnets: sensitivity of the Hopf and fold speeds to the open choices",
        ("choice", "Delta (mm)", "Hopf (rpm)", "kind", "fold (rpm)"),
        tuple(rows),
        f"Published: Hopf {pub.TWO_HOPF_RPM:.0f} rpm "
        f"({pub.TWO_HOPF_KIND}), fold {pub.TWO_FOLD_RPM:.0f} "
        "rpm. The input direction (the 'many gain matrices give the same "
        f"poles' freedom) moves the Hopf speed by {ratio_txt} while every "
        "design places the same poles." + conv_txt,
    )


def part(system, plant: Bearing, figdir, progress) -> tuple[Part, TwoMagnets, list[tuple]]:
    """The two-magnet part of the section, the analysis and the sensitivity rows."""
    t = analyse(system, plant)
    h2 = t.hopf
    out = Part(
        comparisons=[audit_comparison(t), *equilibrium_comparisons(t), *bifurcation_comparisons(t)],
        tables=[audit_table(t), gains_table(t)],
    )
    out.data["two_magnet"] = {
        "hopf_rpm": h2.p if h2 else None,
        "fold_rpm": t.folds,
        "lyapunov": h2.lyapunov if h2 else None,
        "gains": t.design.gains,
    }
    out.figures += [fig4_static_force(t, figdir), fig5_equilibria(t, figdir), fig6_loci(t, figdir)]
    if h2 is not None:
        progress("rotor: two-magnet limit cycle")
        comp, checks = limit_cycle(t)
        out.comparisons.append(comp)
        out.figures.append(fig7_limit_cycle(t, checks, figdir))
        out.data["two_magnet_limit_cycle"] = [c.to_dict() for c in checks]
    progress("rotor: sensitivity")
    rows = sensitivity_rows(system)
    out.tables.append(sensitivity_table(t, rows))
    out.data["two_magnet_sensitivity"] = [list(r) for r in rows]
    return out, t, rows
