"""Rotor on attractive magnetic bearings (Hebbale & Taylor): the study behind
``magsus rotor`` and the report section "Rotor dynamics".

:func:`magsus.systems.rotor.analyze` runs one system (single, two or four magnets) with either our zero-speed pole
placement or the published gains: equilibria at a speed, an optional continuation in speed
with folds and Hopf points, an optional transient and an optional basin grid.
:func:`report_section` reproduces the paper's numbers and figures beside the published ones.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np

from magsus.reference import hebbale_taylor as pub
from magsus.systems.rotor import design as ds
from magsus.systems.rotor import dynamics as dy
from magsus.systems.rotor.eddy import EddyModel, surface_speed
from magsus.systems.rotor.models import Bearing, SingleMagnet, balance_gap, magnetic_pressure_check
from magsus.systems.rotor.analysis import bearing_model, fmt_poles
from magsus.systems.rotor.schema import load_rotor_system

REPORT_ORDER = 50
REPORT_TITLE = "Rotor dynamics (Hebbale & Taylor)"


# ============================================================================ report
def _central_hopf(branch) -> list:
    """Hopf bifurcations of a branch before its first fold (the continued equilibrium
    itself, not the branch it turns into)."""
    out = []
    for b in branch.bifurcations:
        if b.kind == "fold":
            break
        if b.kind == "hopf":
            out.append(b)
    return out


def _cmp(q, ours, pub, tol, ok, unit="", note=""):
    from magsus.report import Comparison

    return Comparison(q, ours, pub, tol, ok, unit, note)


def _loci_figure(branch, path, xlim, title: str, caption: str, inset: float | None = None):
    """Eigenvalue loci of a continued branch up to its first fold, coloured by speed;
    ``inset`` (rad/s): zoom on the imaginary axis around this frequency (a Hopf crossing)."""
    from magsus.plotting import new_figure, save
    from magsus.report import Figure

    fig, ax = new_figure()
    upto = int(np.argmax(branch.p)) + 1          # the branch up to the fold
    ev = branch.eigenvalues[:upto]
    col = np.repeat(branch.p[:upto], ev.shape[1])
    sc = ax.scatter(ev.real.ravel(), ev.imag.ravel(), c=col, s=4, cmap="viridis")
    ax.axvline(0, color="k", lw=0.6)
    if inset is not None:
        axi = ax.inset_axes([0.05, 0.52, 0.34, 0.36])
        axi.scatter(ev.real.ravel(), ev.imag.ravel(), c=col, s=4, cmap="viridis",
                    vmin=col.min(), vmax=col.max())
        axi.axvline(0, color="k", lw=0.6)
        axi.set_xlim(-40, 40)
        axi.set_ylim(0.6 * inset, 1.4 * inset)
        axi.tick_params(labelsize=6)
        axi.set_title("Hopf crossing", fontsize=7)
    ax.set_xlim(*xlim)
    ax.set_xlabel("Re (1/s)")
    ax.set_ylabel("Im (1/s)")
    ax.set_title(title)
    fig.colorbar(sc, ax=ax, label="rpm")
    return Figure(save(fig, path), caption)


def report_section(figdir: Path, progress) -> Any:  # noqa: C901 - one linear narrative
    """The "Rotor dynamics" section: numbers beside the published ones and Figs 2, 4-7,
    9-12, B.2-B.3 (runtime measured and printed in the section notes; 20-35 s with
    2 workers)."""
    from magsus.plotting import new_figure, save
    from magsus.report import Figure, Section, Table

    t_start = time.perf_counter()
    comps, tables, figs, notes = [], [], [], []
    data: dict[str, Any] = {}

    # ---------------------------------------------------------------- single magnet
    progress("rotor: single magnet")
    s1 = load_rotor_system("single-magnet")
    sm = SingleMagnet.from_system(s1)
    a1, b1 = sm.linear_model()
    p1 = ds.poles_from_pairs(s1.control.poles)
    k1 = ds.place_single_input(a1, b1, p1)[0]
    kp1 = np.array(s1.control.published_gains[0])
    comps.append(_cmp("single magnet: equilibrium gap x0 (eq 16)", sm.x0, pub.SINGLE_X0,
                      "0.1 %", abs(sm.x0 / pub.SINGLE_X0 - 1) < 1e-3, "m"))
    for j, (name, unit) in enumerate([("C1", "V/m"), ("C2", "V s/m"), ("C3", "V/A")]):
        comps.append(_cmp(f"single magnet: gain {name} by pole placement (Table 1)",
                          float(k1[j]), float(kp1[j]), "0.05 %",
                          abs(k1[j] / kp1[j] - 1) < 5e-4, unit))
    dist = ds.pole_distance(ds.closed_loop_poles(a1, b1, kp1[None, :]), p1)
    comps.append(_cmp("single magnet: published K places -1000, -100+-100j (distance)",
                      dist, 0.0, "0.5 1/s", dist < 0.5, "1/s"))
    m1 = sm.with_gains(kp1)
    eq2 = m1.equilibria()[1]
    comps.append(_cmp("single magnet: second equilibrium gap (saddle, negative current)",
                      float(eq2[0]), None, "", None, "m",
                      f"current {eq2[2]:.3f} A; one unstable real eigenvalue"))
    fig, ax = new_figure()
    xs = np.linspace(0.05e-3, 2.2e-3, 400)
    for fac in (0.5, 1.0, 2.0, 4.0):
        c1, _, c3 = kp1 * np.array([fac, 1, 1])
        cur = sm.i0 + c1 * (xs - sm.x0) / (sm.resistance - c3)
        force = sm.alpha * cur**2 / (2 * xs + sm.beta) ** 2
        ax.plot(xs * 1e3, force - sm.weight, label=f"C1 = {fac:g} x Table 1")
    ax.axhline(0, color="k", lw=0.6)
    ax.set_ylim(-300, 300)
    ax.set_xlabel("gap x (mm)")
    ax.set_ylabel("static magnetic force - weight (N)")
    ax.set_title("Fig. 2: effect of C1 on the static force (single magnet)")
    ax.legend(fontsize=8)
    figs.append(Figure(save(fig, figdir / "rotor_fig2_single_force.png"),
                       "Fig. 2 analogue: static force minus weight with the feedback law at "
                       "rest; zeros are the design point (1 mm) and the second, unstable "
                       "equilibrium, which moves closer as C1 grows."))

    # ---------------------------------------------------------------- eddy currents
    progress("rotor: eddy currents")
    s2 = load_rotor_system("two-magnet")
    plant2 = Bearing.from_system(s2)
    ed = plant2.eddy
    v125 = surface_speed(12500, plant2.diameter)
    loss = 1 - ed.force_coefficients(plant2.gap, v125)[0] / ed.force_coefficients(
        plant2.gap, 0.0)[0]
    comps.append(_cmp("App. B: loss of lift at 12500 rpm (25 harmonics)", float(loss),
                      pub.LIFT_LOSS_12500, "+-0.03", abs(loss - pub.LIFT_LOSS_12500) <= 0.03))
    # convergence of the Fourier series (App. B: 10, 25, 50, 100, 500 terms; 25 used)
    v5 = surface_speed(5000, plant2.diameter)
    n_conv = (10, 25, 50, 100, 200)
    n_ref = 1000                                   # converged: 200 -> 1000 changes < 0.01 %
    harm, harm0, harm_loss = {}, {}, {}
    for n in (*n_conv, n_ref):
        e = EddyModel(ed.diameter, ed.pole_near, ed.pole_far, ed.width, ed.mu_r, ed.sigma, n)
        harm[n] = e.force_coefficients(plant2.gap, v5)
        harm0[n] = float(e.force_coefficients(plant2.gap, 0.0)[0])
        harm_loss[n] = 1 - float(e.force_coefficients(plant2.gap, v125)[0]) / harm0[n]
    pct = lambda x: round(100 * float(x), 2)  # noqa: E731
    trunc = {n: harm0[n] / harm0[n_ref] - 1 for n in n_conv}
    for a_, b_ in ((10, 25), (25, 50)):
        ch = abs(harm[b_][0] / harm[a_][0] - 1)
        comps.append(_cmp(f"App. B: lift change {a_} -> {b_} harmonics (5000 rpm)", pct(ch),
                          100 * pub.HARMONIC_STEP_CHANGE, "2-5 %", 0.02 < ch < 0.05, "%",
                          "the paper reports the same slow convergence; 25 harmonics is "
                          "not the converged series (table below)"))
    for a_, b_ in ((50, 100), (100, 200)):
        ch = abs(harm[b_][0] / harm[a_][0] - 1)
        comps.append(_cmp(f"App. B: lift change {a_} -> {b_} harmonics (5000 rpm)", pct(ch),
                          "very little (>= 50 terms)", "< 1.2 %", ch < 0.012, "%"))
    comps.append(_cmp("App. B: truncation error of the lift at rest with the paper's 25 "
                      "harmonics (against 1000)", pct(trunc[25]), None, "", None, "%",
                      "the paper's choice, kept as the default so that its numbers are "
                      "reproduced as computed; Delta, Hopf and fold for 50-200 harmonics "
                      "are in the sensitivity table"))
    tables.append(Table(
        "App. B: convergence of the Fourier series (top magnet, gap Delta = "
        f"{plant2.gap * 1e3:.4f} mm, force coefficients per B0^2)",
        ("harmonics", "lift at rest (N/T^2)", "error (%)", "lift 5000 rpm (N/T^2)",
         "error (%)", "drag 5000 rpm (N/T^2)", "error (%)", "lift loss 12500 rpm (%)"),
        tuple((n, round(harm0[n], 2), pct(trunc[n]), round(float(harm[n][0]), 2),
               pct(harm[n][0] / harm[n_ref][0] - 1), round(float(-harm[n][1]), 3),
               pct(harm[n][1] / harm[n_ref][1] - 1), pct(harm_loss[n]))
              for n in n_conv),
        f"Errors against {n_ref} harmonics (converged). The series converges only once "
        "k Delta = 2 n Delta / D is large (n >~ D / (2 Delta) = "
        f"{plant2.diameter / (2 * plant2.gap):.0f}). The paper used 25 terms 'in all the "
        "calculations' (App. B), so 25 stays the default: every App.-B number here "
        f"carries a lift truncation error of {pct(trunc[25]):+.1f} % at rest. The lift "
        "loss at 12500 rpm, the quantity the paper publishes, changes by "
        f"{100 * (harm_loss[n_ref] - harm_loss[25]):+.2f} points when converged."))
    data["eddy_convergence"] = {"harmonics": list(n_conv), "reference_harmonics": n_ref,
                                "lift_rest": [harm0[n] for n in n_conv],
                                "lift_rest_converged": harm0[n_ref],
                                "truncation_error": [trunc[n] for n in n_conv],
                                "lift_loss_12500": [harm_loss[n] for n in n_conv]}
    comps.append(_cmp("nominal gap Delta from zero-speed App.-B lift balance", plant2.gap,
                      pub.DELTA_BALANCE, "0.5 %", abs(plant2.gap / pub.DELTA_BALANCE - 1) < 5e-3,
                      "m",
                      "never printed; App. A alone (with cos theta) gives "
                      f"{balance_gap(plant2.with_force_model('circuit')) * 1e3:.4f} mm"))
    rpm = np.linspace(0, 50000, 201)
    v = surface_speed(rpm, plant2.diameter)
    from magsus.systems.rotor.electromagnet import flux_density

    b0 = float(flux_density(plant2.gap, plant2.i0[0], plant2.turns, plant2.beta))
    fig_l, ax_l = new_figure()
    fig_d, ax_d = new_figure()
    zero_lift = {}
    for n in (10, 25, 50, 200):
        e = EddyModel(ed.diameter, ed.pole_near, ed.pole_far, ed.width, ed.mu_r, ed.sigma, n)
        ca, cp = e.force_coefficients(plant2.gap, v)
        ls = "-" if n == 25 else ("--" if n == 200 else ":")
        lab = f"{n} harmonics" + (" (paper, default)" if n == 25 else
                                  " (converged)" if n == 200 else "")
        ax_l.plot(rpm, ca * b0**2, ls, label=lab)
        ax_d.plot(rpm, -cp * b0**2, ls, label=lab)
        neg = np.flatnonzero(ca < 0)
        zero_lift[n] = float(rpm[neg[0]]) if neg.size else None
    f25_0 = float(ed.force_coefficients(plant2.gap, 0.0)[0]) * b0**2
    ax_l.plot(12500, (1 - pub.LIFT_LOSS_12500) * f25_0, "k*", ms=10,
              label=f"published: {100 * pub.LIFT_LOSS_12500:.0f} % loss at 12500 rpm")
    ax_l.axhline(0, color="k", lw=0.6)
    for axx, nm in ((ax_l, "lift (attraction) force (N)"), (ax_d, "drag force (N)")):
        axx.set_xlabel("spin speed (rpm)")
        axx.set_ylabel(nm)
        axx.legend(fontsize=8)
    ax_l.set_title("Fig. B.2: lift of the top magnet versus speed")
    ax_d.set_title("Fig. B.3: drag of the top magnet versus speed")
    zl = ", ".join(f"{n}: {z:.0f} rpm" if z is not None else f"{n}: none below 50000 rpm"
                   for n, z in zero_lift.items())
    figs.append(Figure(save(fig_l, figdir / "rotor_figB2_lift.png"),
                       f"Fig. B.2: lift of one magnet at the bias current I = "
                       f"{plant2.i0[0]:.2f} A and gap Delta versus spin speed (App. B, "
                       "wrapped Maxwell stress), for 10, 25 (the paper's choice), 50 and 200 "
                       "(converged) harmonics; star: the published 30 % loss at 12500 rpm "
                       "relative to our 25-harmonic lift at rest. At high speed the force "
                       "turns repulsive (lift < 0; first speed on the 250-rpm grid: "
                       f"{zl}): the eddy currents' repulsion outgrows the attraction of the "
                       "permeable rotor."))
    figs.append(Figure(save(fig_d, figdir / "rotor_figB3_drag.png"),
                       "Fig. B.3: eddy-current drag of the same magnet (10, 25, 50 and 200 "
                       "harmonics; the drag converges faster than the lift)."))

    # ---------------------------------------------------------------- two magnets
    progress("rotor: two magnets")
    m2, des2, poles2 = bearing_model(s2)
    audit2 = dy.audit_published(plant2, s2)
    best = audit2.readings[0]
    comps.append(_cmp("two magnets: published Table 2 gains, closed-loop pole distance from "
                      "-1000,-1000,-100+-100j (best reading)", round(best.distance, 1), 0.0,
                      "none (not a reproduction)", None, "1/s",
                      f"best reading '{best.reading}', poles "
                      f"{fmt_poles(best.poles)}; trace {best.trace:.0f} vs "
                      f"{audit2.design_trace:.0f}: the printed gains cannot place them"))
    tables.append(Table("Gain audit: closed-loop poles of the published two-magnet gains",
                        ("reading", "poles (1/s)", "distance (1/s)", "trace (1/s)"),
                        tuple((r.reading, fmt_poles(r.poles), round(float(r.distance), 1),
                               round(float(r.trace), 1)) for r in audit2.readings),
                        "Design model: App.-A linearisation at the centred zero-speed "
                        "equilibrium (eq 23). Any gain placing the stated poles has trace "
                        f"{audit2.design_trace:.0f} 1/s (the sum of the poles)."))
    tables.append(Table("Our two-magnet gains (E = E0 + K X, X = (ydot, y, dI1, dI3))",
                        ("magnet", "ydot (V s/m)", "y (V/m)", "dI1 (V/A)", "dI3 (V/A)"),
                        tuple((name, *map(float, row)) for name, row in
                              zip(("top", "bottom"), des2.gains)),
                        "Rank one along the input direction (3, 1), the ratio of the rows of "
                        "Table 2; poles exactly at the design values in the App.-A model; "
                        "App.-B model at 0 rpm: "
                        f"{fmt_poles(des2.field_poles)} 1/s."))
    bmax = magnetic_pressure_check(m2)
    comps.append(_cmp("two magnets: largest pole flux density at the centred point (eq A.3)",
                      bmax, "< 1.5", "below saturation", bmax < 1.5, "T",
                      "the paper keeps B well below 1.5-2.0 T"))
    eqs2 = dy.equilibria(m2, 0.0)
    outer = sorted(e.state[1] for e in eqs2[1:])
    comps.append(_cmp("two magnets: number of equilibria at 0 rpm", len(eqs2),
                      pub.TWO_N_EQUILIBRIA, "exact", len(eqs2) == pub.TWO_N_EQUILIBRIA))
    comps.append(_cmp("two magnets: upper outlying equilibrium y",
                      float(f"{outer[-1] * 1e3:.4g}"),
                      round(pub.TWO_OUTER_EQUILIBRIA[0] * 1e3, 6), "none (not a reproduction)",
                      None, "mm", "depends on the controller; the published gains are not "
                      "recoverable"))
    comps.append(_cmp("two magnets: lower outlying equilibrium y",
                      float(f"{outer[0] * 1e3:.4g}"),
                      round(pub.TWO_OUTER_EQUILIBRIA[1] * 1e3, 6), "none (not a reproduction)",
                      None, "mm", "as above"))
    br2 = dy.continue_in_speed(m2, m2.x_ref, 50000.0)
    hopf2 = _central_hopf(br2)
    fold2 = [b.p for b in br2.bifurcations if b.kind == "fold"]
    h2 = hopf2[0] if hopf2 else None
    if h2 is not None:
        comps.append(_cmp("two magnets: Hopf speed (located to 1e-3 rpm)", round(h2.p, 1),
                          pub.TWO_HOPF_RPM, "none (not a reproduction)", None, "rpm",
                          "our controller; the published gains do not place the stated "
                          "poles, so their Hopf speed belongs to a controller we cannot "
                          "recover (issue 7)"))
        comps.append(_cmp("two magnets: Hopf criticality (first Lyapunov coefficient "
                          f"{h2.lyapunov:.3g})", h2.criticality, pub.TWO_HOPF_KIND, "same kind",
                          h2.criticality == pub.TWO_HOPF_KIND))
    if fold2:
        comps.append(_cmp("two magnets: fold (centre and lower points coalesce)", fold2[0],
                          pub.TWO_FOLD_RPM, "8 %", abs(fold2[0] / pub.TWO_FOLD_RPM - 1) < 0.08,
                          "rpm",
                          "after the Hopf, as published" if h2 and fold2[0] > h2.p else ""))
    data["two_magnet"] = {"hopf_rpm": h2.p if h2 else None, "fold_rpm": fold2,
                          "lyapunov": h2.lyapunov if h2 else None, "gains": des2.gains}
    # Fig. 4: net static force with feedback
    fig, ax = new_figure()
    ys = np.linspace(-0.98, 0.98, 400) * m2.clearance
    rr = np.stack([np.zeros_like(ys), ys])
    for r_ in (0.0, 20000.0, 40000.0, 46000.0):
        ax.plot(ys * 1e3, m2.static_residual(rr, r_)[1], label=f"{r_:.0f} rpm")
    # rank-one gain: both steady currents I = I0 + v (k . X) vanish at one displacement,
    # where the force is minus the weight at every speed
    from scipy.optimize import brentq

    cur_top = lambda y: float(m2.steady_currents(np.array([0.0, y]))[0])  # noqa: E731
    y_zero = brentq(cur_top, ys[0], ys[-1]) if cur_top(ys[0]) * cur_top(ys[-1]) < 0 else None
    i_up = m2.steady_currents(np.array([0.0, outer[-1]]))
    if y_zero is not None:
        i_zero = m2.steady_currents(np.array([0.0, y_zero]))
        f_zero = float(m2.static_residual(np.array([0.0, y_zero]), 0.0)[1])
        neg = m2.steady_currents(rr)[0] < 0
        ax.fill_between(ys * 1e3, -600, 600, where=neg, color="0.88", zorder=0,
                        label="coil currents\nreversed (I < 0)")
        ax.plot(y_zero * 1e3, f_zero, "kD", ms=6,
                label=f"I1 = I3 = 0: force = -weight = {f_zero:.1f} N")
    ax.axhline(0, color="k", lw=0.6)
    for sgn in (-1, 1):
        ax.axvline(sgn * m2.clearance * 1e3, color="k", ls=":", lw=0.8)
    ax.set_xlim(-1.05 * m2.clearance * 1e3, 1.05 * m2.clearance * 1e3)
    ax.set_ylim(-600, 600)
    ax.set_xlabel("shaft displacement y (mm)")
    ax.set_ylabel("net magnetic force - weight (N)")
    ax.set_title("Fig. 4: net force with feedback, two magnets")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    zero_txt = ("" if y_zero is None else
                f" Every curve passes through {f_zero:.1f} N at y = {y_zero * 1e3:.4f} mm "
                "(diamond): with the rank-one gain along (3, 1) both steady currents "
                "vanish there together (residual "
                f"{max(abs(i_zero[0]), abs(i_zero[1])):.0e} A), so the force is just minus "
                "the weight, whatever the speed. Above it (grey) the currents are "
                "negative; the force stays attractive (F ~ I^2). The upper outlying "
                f"equilibrium (+{outer[-1] * 1e3:.3f} mm, I1 = {i_up[0]:.2f} A, I3 = "
                f"{i_up[1]:.2f} A) lies {'inside' if i_up[0] < 0 else 'outside'} this "
                "reversed-current region. Where the curves meet depends on the input "
                "direction.")
    figs.append(Figure(save(fig, figdir / "rotor_fig4_two_force.png"),
                       "Fig. 4 analogue: static net force minus weight with our feedback, at "
                       "four speeds; dotted: pole faces (y = +-Delta / cos theta). Three "
                       "zeros (equilibria) at 0 rpm; with speed the centre drifts down and "
                       "meets the lower one (fold)." + zero_txt))
    # Fig. 5 and 6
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
    for e in eqs2[1:2]:
        bo = dy.continue_in_speed(m2, e.state, 50000.0)
        keep = bo.p >= 0
        ax.plot(bo.p[keep], bo.x[keep, 1] * 1e3, "r--", lw=0.8,
                label="upper outlying\nequilibrium (unstable)")
        up_end = (float(bo.p[keep][-1]), float(bo.x[keep, 1][-1]))
    for sgn, lab in ((1, "pole faces\n(+-Delta / cos theta)"), (-1, None)):
        ax.axhline(sgn * m2.clearance * 1e3, color="k", ls=":", lw=0.8, label=lab)
    ax.set_xlim(left=0)
    ax.set_xlabel("spin speed (rpm)")
    ax.set_ylabel("equilibrium y (mm)")
    ax.set_title("Fig. 5: equilibria versus speed, two magnets")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    figs.append(Figure(save(fig, figdir / "rotor_fig5_two_equilibria.png"),
                       "Fig. 5 analogue: pseudo-arclength continuation of the centre through "
                       "the fold (square) into the lower branch; star: Hopf point; dashed: "
                       "the upper outlying equilibrium, which climbs towards the top pole "
                       "face" + (f" (y = {up_end[1] * 1e3:.3f} mm at {up_end[0]:.0f} rpm, "
                                 f"pole face at {m2.clearance * 1e3:.3f} mm)"
                                 if up_end else "") + "; speeds clipped at 0 rpm."))
    upto2 = int(np.argmax(br2.p)) + 1
    ev2 = br2.eigenvalues[:upto2]
    xl2 = (-1500.0, max(200.0, 1.15 * float(ev2.real.max())))
    n_off = int(np.sum(ev2.real < xl2[0]))
    figs.append(_loci_figure(br2, figdir / "rotor_fig6_two_loci.png", xl2,
                             "Fig. 6: eigenvalues of the centre versus speed",
                             "Fig. 6 analogue: eigenvalue loci of the central equilibrium "
                             "from 0 rpm to the fold (colour = speed); inset: the critical "
                             "pair crossing Re = 0 at the Hopf point. "
                             f"{n_off} of {ev2.size} plotted eigenvalues (the fast current "
                             f"pole, down to {ev2.real.min():.0f} 1/s) lie left of the "
                             "window; none lie right of it.",
                             inset=((h2.frequency if h2 is not None else None))))
    # Fig. 7: limit cycle amplitude
    if h2 is not None:
        progress("rotor: two-magnet limit cycle")
        hp = dy.HopfPoint(h2.p, h2.frequency, float(h2.lyapunov), h2.x)
        chk = dy.check_limit_cycle(m2, hp)
        comps.append(_cmp("two magnets: simulated limit cycle amplitude at Hopf + 300 rpm "
                          "(from inside / outside)",
                          f"{chk.from_inside:.3e} / {chk.from_outside:.3e}",
                          f"{chk.predicted:.3e} (normal form)", "25 %", chk.stable_cycle, "m",
                          "stable limit cycle: both runs settle on the predicted amplitude"))
        checks = [chk] + [dy.check_limit_cycle(m2, hp, d_rpm=d_) for d_ in (100.0, 1000.0)]
        checks.sort(key=lambda c: c.rpm)
        from magsus.dynamics.continuation import hopf_cycle_prediction, solve_equilibrium

        f2 = lambda x, p: m2.rhs(x, p)  # noqa: E731
        dr = np.geomspace(1.0, 1500.0, 40)
        amp = []
        xg = h2.x
        for d_ in dr:
            xg = solve_equilibrium(f2, xg, h2.p + d_, scale=m2.state_scale).x
            amp.append(hopf_cycle_prediction(f2, h2, h2.p + d_, xg, m2.state_scale)[1])
        fig, ax = new_figure()
        ax.plot(np.r_[h2.p, h2.p + dr], np.r_[0.0, amp] * 1e3, "b-",
                label="normal form (first Lyapunov coefficient)")
        for j, c in enumerate(checks):
            ax.plot([c.rpm, c.rpm], [c.from_inside * 1e3, c.from_outside * 1e3], "ro-",
                    ms=4, label="simulation (ends of runs from inside / outside)"
                    if j == 0 else None)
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
            for c in checks)
        figs.append(Figure(save(fig, figdir / "rotor_fig7_limit_cycle.png"),
                           "Fig. 7 analogue: predicted amplitude from the first Lyapunov "
                           "coefficient (from the Hopf point, amplitude 0) and the simulated "
                           "stable cycle (BDF with the Jacobian, 1.5 s, runs started at 0.6 "
                           "and 1.3 times the prediction): " + sim_txt + ". Close to the "
                           "Hopf point the cycle attracts slowly (1.5 s may not be enough "
                           "to settle); far from it the normal form stops holding."))
        data["two_magnet_limit_cycle"] = [c.to_dict() for c in checks]
    # sensitivity to the open choices
    progress("rotor: sensitivity")
    rows = []
    for label, kw in [("direction (3, 1) [default]", {}),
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
                      ("200 harmonics (converged)", {"harmonics": 200})]:
        try:
            mm, _, _ = bearing_model(s2, "placed", kw.get("direction"),
                                     kw.get("method", "direction"), kw.get("harmonics"))
            bb = dy.continue_in_speed(mm, mm.x_ref, 60000.0)
            hh = _central_hopf(bb)
            ff = [b.p for b in bb.bifurcations if b.kind == "fold"]
            rows.append((label, f"{mm.gap * 1e3:.4f}", round(hh[0].p) if hh else None,
                         hh[0].criticality if hh else "none", round(ff[0]) if ff else None))
        except Exception as exc:  # noqa: BLE001 - a row per choice, failures reported
            rows.append((label, None, None, f"failed: {exc}", None))
    dir_hopf = [r[2] for r in rows if r[0].startswith("direction") and r[2] is not None]
    ratio_txt = (f"a factor of {max(dir_hopf) / min(dir_hopf):.1f} ({max(dir_hopf)}/"
                 f"{min(dir_hopf)} rpm)" if len(dir_hopf) >= 2 else
                 "an undetermined factor (fewer than two directions have a Hopf point)")
    by_label = {r[0]: r for r in rows}
    conv_row = by_label.get("200 harmonics (converged)")
    conv_txt = ("" if conv_row is None or conv_row[2] is None or h2 is None else
                f" With the converged series (200 harmonics) Delta becomes {conv_row[1]} mm "
                f"and the Hopf speed {conv_row[2]} rpm ({100 * (conv_row[2] / h2.p - 1):+.1f}"
                " % from 25 harmonics)" + (f", the fold {conv_row[4]} rpm" if conv_row[4]
                                           else "") + ": the truncation does not explain "
                f"the gap to {pub.TWO_HOPF_RPM:.0f} rpm.")
    tables.append(Table("Two magnets: sensitivity of the Hopf and fold speeds to the open "
                        "choices", ("choice", "Delta (mm)", "Hopf (rpm)", "kind", "fold (rpm)"),
                        tuple(rows), f"Published: Hopf {pub.TWO_HOPF_RPM:.0f} rpm "
                        f"({pub.TWO_HOPF_KIND}), fold {pub.TWO_FOLD_RPM:.0f} "
                        "rpm. The input direction (the 'many gain matrices give the same "
                        f"poles' freedom) moves the Hopf speed by {ratio_txt} while every "
                        "design places the same poles." + conv_txt))
    data["two_magnet_sensitivity"] = [list(r) for r in rows]

    # ---------------------------------------------------------------- four magnets
    progress("rotor: four magnets")
    s4 = load_rotor_system("four-magnet")
    m4, des4, _ = bearing_model(s4)
    eqs4 = dy.equilibria(m4, 0.0)
    comps.append(_cmp("four magnets: number of equilibria at 0 rpm", len(eqs4),
                      pub.FOUR_N_EQUILIBRIA, "exact", len(eqs4) == pub.FOUR_N_EQUILIBRIA))
    comps.append(_cmp("four magnets: outlying equilibria unstable at 0 rpm",
                      sum(not e.stable for e in eqs4[1:]), pub.FOUR_N_EQUILIBRIA - 1, "exact",
                      all(not e.stable for e in eqs4[1:])))
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D

    fig, ax = new_figure(size=(6.4, 5.6))
    branches4 = []
    from matplotlib.colors import BoundaryNorm

    rpm_levels = [0, 500, 1000, 1500, 2000, 2500, 3000, 3500, 4000, 10000, 20000, 30000]
    rpm_norm = BoundaryNorm(rpm_levels, 256)
    lc = None
    for k, e in enumerate(eqs4):
        bk = dy.continue_in_speed(m4, e.state, 30000.0, ds_max=0.2)
        branches4.append(bk)
        pts = np.column_stack([bk.x[:, 3], bk.x[:, 1]]) * 1e3
        if len(pts) > 1:
            lc = LineCollection(np.stack([pts[:-1], pts[1:]], axis=1), cmap="viridis",
                                norm=rpm_norm, lw=2.2)
            lc.set_array(0.5 * (bk.p[:-1] + bk.p[1:]))
            ax.add_collection(lc)
        ax.plot(e.state[3] * 1e3, e.state[1] * 1e3, "ko" if e.stable else "kx", ms=6)
        ax.annotate(str(k + 1), (e.state[3] * 1e3, e.state[1] * 1e3), fontsize=8,
                    xytext=(4, 4), textcoords="offset points")
        for b in bk.bifurcations:
            ax.plot(b.x[3] * 1e3, b.x[1] * 1e3, "ks" if b.kind == "fold" else "g*",
                    mfc="none" if b.kind == "fold" else None, ms=8)
    if lc is not None:
        fig.colorbar(lc, ax=ax, label="spin speed (rpm; bands of 500 rpm up to 4000)",
                     ticks=rpm_levels, shrink=0.85)
    cl4 = m4.clearance * 1e3
    for sgn in (-1, 1):
        ax.axhline(sgn * cl4, color="k", ls=":", lw=0.8)
        ax.axvline(sgn * cl4, color="k", ls=":", lw=0.8)
    ax.set_xlim(-1.08 * cl4, 1.08 * cl4)
    ax.set_ylim(-1.08 * cl4, 1.08 * cl4)
    ax.set_aspect("equal")
    ax.legend(handles=[Line2D([], [], marker="o", color="k", ls="", label="stable at 0 rpm"),
                       Line2D([], [], marker="x", color="k", ls="", label="unstable at 0 rpm"),
                       Line2D([], [], marker="s", mfc="none", color="k", ls="",
                              label="fold (coalescence)"),
                       Line2D([], [], marker="*", color="g", ls="", label="Hopf"),
                       Line2D([], [], color="k", ls=":", label="pole faces")],
              fontsize=7, loc="lower left")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title("Fig. 9: the nine equilibria continued in speed")
    figs.append(Figure(save(fig, figdir / "rotor_fig9_four_equilibria.png"),
                       "Fig. 9 analogue: paths of all nine equilibria (numbered at 0 rpm) "
                       "continued from 0 to 30000 rpm, coloured by speed in bands (500 rpm "
                       "up to 4000 rpm, where most points have folded); open squares: "
                       "folds where two points coalesce; dotted: pole faces "
                       "(+-Delta / cos theta)."))
    bc = branches4[0]
    hopf4 = _central_hopf(bc)
    fold4 = [b.p for b in bc.bifurcations if b.kind == "fold"]
    comps.append(_cmp("four magnets: Hopf of the centre",
                      round(hopf4[0].p, 1) if hopf4 else "none", pub.FOUR_HOPF_RPM,
                      "none (not a reproduction)", None, "rpm",
                      (f"{hopf4[0].criticality}" if hopf4 else
                       f"with our mirror-symmetric x design the centre coalesces with an "
                       f"outlying point at {fold4[0]:.0f} rpm before any Hopf"
                       if fold4 else "")))
    coal = []
    for k, bk in enumerate(branches4):
        for b in bk.bifurcations:
            if b.kind == "fold":
                coal.append((k + 1, round(b.p)))
    tables.append(Table("Four magnets: folds (coalescences) on the continued branches",
                        ("start point", "fold speed (rpm)"), tuple(coal),
                        f"Published: points 3 and 9 coalesce near "
                        f"{pub.FOUR_COALESCENCE_RPM:.0f} rpm; Hopf of the centre at "
                        f"{pub.FOUR_HOPF_RPM:.0f} rpm ({pub.FOUR_HOPF_KIND})."))
    figs.append(_loci_figure(bc, figdir / "rotor_fig10_four_loci.png", (-1600, 200),
                             "Fig. 10: eigenvalues of the centre versus speed, four magnets",
                             "Fig. 10 analogue: eigenvalue loci of the central equilibrium "
                             "up to its fold (colour = speed)."))
    rows4 = []
    for label, dx in [("mirror-symmetric modal [default]", None), ("(1, 0)", (1.0, 0.0)),
                      ("(2, -1)", (2.0, -1.0)), ("(4, -1)", (4.0, -1.0)),
                      ("(3, 1)", (3.0, 1.0))]:
        p4 = Bearing.from_system(s4)
        d4 = dy.design_controller(p4, ds.poles_from_pairs(s4.control.poles), direction_x=dx)
        mm = p4.with_gains(d4.gains)
        bb = dy.continue_in_speed(mm, mm.x_ref, 30000.0)
        hh = _central_hopf(bb)
        ff = [b.p for b in bb.bifurcations if b.kind == "fold"]
        rows4.append((label, round(hh[0].p) if hh else None,
                      hh[0].criticality if hh else "none", round(ff[0]) if ff else None))
    tables.append(Table("Four magnets: x-axis input direction versus the fate of the centre",
                        ("x design", "Hopf (rpm)", "kind", "fold (rpm)"), tuple(rows4),
                        "Only the x-axis design changes (the y axis is the two-magnet "
                        "design). The printed Table-3 direction (1, 1) is uncontrollable."))
    # Fig. 11 transients and Fig. 12 basin at 2500 rpm
    progress("rotor: four-magnet transients and basin")
    eq25 = dy.equilibria(m4, 2500.0)[0]
    fig, ax = new_figure(size=(6.4, 5.6))
    axz = ax.inset_axes([0.55, 0.1, 0.42, 0.42])
    zoom = 0.13                                         # mm, half width of the inset
    xe25, ye25 = eq25.state[3] * 1e3, eq25.state[1] * 1e3
    outcomes = []
    for off in ((2e-5, 2e-5), (5e-5, 4e-5), (1e-4, 1e-4)):
        tr = dy.transient(m4, eq25.state, 2500.0, off, 0.4, converge_tol=1e-2,
                          stop_at_convergence=False)
        outcomes.append(tr.outcome)
        ln, = ax.plot(tr.x[3] * 1e3, tr.x[1] * 1e3, lw=0.8,
                      label=f"start ({off[0] * 1e3:.2f}, {off[1] * 1e3:.2f}) mm offset: "
                            f"{tr.outcome}")
        axz.plot(tr.x[3] * 1e3, tr.x[1] * 1e3, lw=0.8, color=ln.get_color())
    ax.plot(xe25, ye25, "k+", ms=10, label="equilibrium at 2500 rpm")
    axz.plot(xe25, ye25, "k+", ms=10)
    axz.set_xlim(xe25 - zoom, xe25 + zoom)
    axz.set_ylim(ye25 - zoom, ye25 + zoom)
    axz.set_aspect("equal")
    axz.tick_params(labelsize=6)
    axz.set_title(f"zoom +-{zoom:.2f} mm", fontsize=7)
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
    figs.append(Figure(save(fig, figdir / "rotor_fig11_transients.png"),
                       "Fig. 11 analogue: three transients of the full nonlinear model at "
                       "2500 rpm (BDF with the Jacobian), equal axis scales, inset: zoom on "
                       "the equilibrium; a run counts as "
                       "diverged when a gap closes to 2 % of Delta, i.e. at the pole face "
                       "(dotted)."))
    comps.append(_cmp("four magnets, 2500 rpm: small offsets converge, large diverge",
                      ", ".join(outcomes), "converge, converge, diverge", "same",
                      tuple(outcomes) == pub.FOUR_TRANSIENT_OUTCOMES))
    # Fig. 12: a rectangular window, wide in x (almost pole face to pole face), narrow in y
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    from magsus.dynamics.simulate import basin_grid

    # absolute x window, m: beyond |x| = 0.93 mm a start is already inside the 10 %-of-Delta
    # divergence margin of the basin runs (pole faces at 1.035 mm)
    bx_lo, bx_hi = -0.9e-3, 0.9e-3
    hy = 2.0e-4                                     # y offsets +-0.2 mm
    bu = np.linspace(bx_lo, bx_hi, 31) - eq25.state[3]
    bv = np.linspace(-hy, hy, 19)
    bas = basin_grid(dy._BasinTask(m4.with_force_table(2500.0), eq25.state, 2500.0, 0.5),
                     bu, bv, workers=2)
    conv = (bas.outcome == "converged")
    undec = ~conv & (bas.outcome != "diverged")
    gx = (eq25.state[3] + bas.u) * 1e3
    gy = (eq25.state[1] + bas.v) * 1e3
    fig, ax = new_figure(size=(7.2, 3.6))
    ax.pcolormesh(gx, gy, conv + 2.0 * undec, shading="nearest", vmin=0, vmax=2,
                  cmap=ListedColormap(["#f4c7c3", "#2e7d32", "#bdbdbd"]))
    hx_step, hy_step = np.diff(gx[:2])[0] / 2, np.diff(gy[:2])[0] / 2
    ax.set_xlim(gx[0] - hx_step, gx[-1] + hx_step)
    ax.set_ylim(gy[0] - hy_step, gy[-1] + hy_step)
    handles = [Patch(color="#2e7d32", label="converged"),
               Patch(color="#f4c7c3", label="diverged")]
    if np.any(undec):
        handles.append(Patch(color="#bdbdbd", label="undecided after 0.5 s"))
    for e in dy.equilibria(m4, 2500.0):
        xe, ye = e.state[3] * 1e3, e.state[1] * 1e3
        if gx[0] <= xe <= gx[-1] and gy[0] <= ye <= gy[-1]:
            if e.stable:
                ax.plot(xe, ye, "o", mfc="w", mec="k", ms=7)
            else:
                ax.plot(xe, ye, "kx", ms=7, mew=2)
    handles += [Line2D([], [], marker="o", mfc="w", mec="k", ls="",
                       label="stable equilibrium"),
                Line2D([], [], marker="x", color="k", mew=2, ls="",
                       label="unstable equilibria")]
    ax.legend(handles=handles, fontsize=7, loc="upper left", framealpha=0.9)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title("Fig. 12: domain of convergence at 2500 rpm")
    rows_c = np.flatnonzero(conv.any(axis=1))
    cols_c = np.flatnonzero(conv.any(axis=0))
    if rows_c.size:
        y_ext = (bas.v[rows_c[0]] * 1e3, bas.v[rows_c[-1]] * 1e3)
        x_ext = (gx[cols_c[0]], gx[cols_c[-1]])
        ext_txt = (f"Converged starts span y offsets {y_ext[0]:+.2f} to {y_ext[1]:+.2f} mm "
                   f"({y_ext[1] - y_ext[0]:.2f} mm) and x = {x_ext[0]:+.2f} to "
                   f"{x_ext[1]:+.2f} mm ({x_ext[1] - x_ext[0]:.2f} mm); both extents lie "
                   + ("inside the window" if 0 < cols_c[0] and cols_c[-1] < len(gx) - 1
                      and 0 < rows_c[0] and rows_c[-1] < len(gy) - 1 else
                      "NOT inside the window (cut by it)") + ". The starts are not the "
                   "outlying equilibria themselves (their currents differ), so converged "
                   "cells can cover their positions. ")
    else:
        ext_txt = "No start converged. "
    figs.append(Figure(save(fig, figdir / "rotor_fig12_basin.png"),
                       "Fig. 12 analogue: initial (x, y) displacements (velocities and "
                       "currents at their equilibrium values) that converge (green) or "
                       f"diverge (pink) at 2500 rpm, {len(bu)} x {len(bv)} grid "
                       f"(x = {bx_lo * 1e3:+.2f} to {bx_hi * 1e3:+.2f} mm, y offsets "
                       f"+-{hy * 1e3:.2f} mm; axes = the sampled window) run in parallel. "
                       + ext_txt + f"Converged fraction {np.mean(conv):.2f}."))
    om25 = 2500.0 * 2 * np.pi / 60
    fr = dy.forced_response(m4, eq25.state, 2500.0, 25.0 / om25**2, revolutions=40)
    comps.append(_cmp("four magnets, 2500 rpm: orbit under a 25 N rotating unbalance (y)",
                      float(f"{fr.amplitude_y * 1e3:.4g}"), None, "", None, "mm",
                      f"linearisation {fr.linear_amplitude_y * 1e3:.4g} mm; x amplitude "
                      f"{fr.amplitude_x * 1e3:.4g} mm; {fr.outcome}"))
    data["four_magnet"] = {"n_equilibria": len(eqs4), "centre_fold_rpm": fold4,
                           "hopf_rpm": [b.p for b in hopf4],
                           "basin_converged_fraction": bas.converged_fraction,
                           "basin": bas.to_dict(),
                           "forced_response": fr.to_dict()}
    notes.append("Modelling choices left open by the text (pinned in tests, see docs/rotor.md):"
                 " gap of each magnet Delta - cos(theta) (e . r); App.-B force with B0 from "
                 "eq A.3 at the magnet's gap, Maxwell stress wrapped on the shaft; Delta from "
                 "the zero-speed App.-B balance; controller designed on the App.-A "
                 "linearisation at zero speed (as the paper); two-magnet input direction "
                 "(3, 1) (the ratio of Table 2's rows); four-magnet x axis mirror-symmetric "
                 "modal placement (no single direction places all four poles).")
    # the summary: a tally and, computed, what is not reproduced and why
    from magsus.report.model import tally

    n_ok, n_bad, n_na = tally(comps)
    miss = []
    if h2 is not None:
        miss.append(f"the two-magnet Hopf speed, {h2.p:.0f} rpm against the published "
                    f"{pub.TWO_HOPF_RPM:.0f} rpm ({100 * (h2.p / pub.TWO_HOPF_RPM - 1):+.0f} "
                    "%), because the printed Table-2 "
                    f"gains do not place the stated poles (best reading: distance "
                    f"{best.distance:.0f} 1/s, trace {best.trace:.0f} against "
                    f"{audit2.design_trace:.0f} 1/s), so the published controller cannot be "
                    "recovered and ours is a different one with the same poles")
    else:
        miss.append(f"the two-magnet Hopf speed (published {pub.TWO_HOPF_RPM:.0f} rpm): our "
                    "design has none before the fold")
    miss.append(f"the two-magnet outlying equilibria, +{outer[-1] * 1e3:.2f} / "
                f"{outer[0] * 1e3:.2f} mm against +{pub.TWO_OUTER_EQUILIBRIA[0] * 1e3:.2f} / "
                f"{pub.TWO_OUTER_EQUILIBRIA[1] * 1e3:.2f} mm, which depend on that "
                "controller")
    if hopf4:
        miss.append(f"the four-magnet Hopf of the centre, {hopf4[0].p:.0f} rpm "
                    f"({hopf4[0].criticality}) against {pub.FOUR_HOPF_RPM:.0f} rpm "
                    f"({pub.FOUR_HOPF_KIND})")
    else:
        miss.append("the four-magnet Hopf of the centre: with our mirror-symmetric x design "
                    "the centre has no Hopf point; it folds (coalesces with an outlying "
                    f"point) at {fold4[0]:.0f} rpm" if fold4 else
                    "the four-magnet Hopf of the centre: none found below 30000 rpm")
        miss[-1] += (f" against the published {pub.FOUR_HOPF_KIND} Hopf at "
                     f"{pub.FOUR_HOPF_RPM:.0f} rpm and a coalescence of points 3 and 9 near "
                     f"{pub.FOUR_COALESCENCE_RPM:.0f} rpm (the x-axis design decides, see the "
                     "table; Table 3's x gains are uncontrollable as printed)")
    summary = (
        "A conducting, permeable rotor on 1, 2 and 4 attractive electromagnets with "
        "voltage-mode state feedback: magnetic-circuit electromagnet (App. A), eddy-current "
        "lift and drag from the travelling-wave field solution (App. B), zero-speed pole "
        "placement, equilibria continued in speed through folds, Hopf points with their first "
        "Lyapunov coefficient, transients and the domain of convergence. "
        f"{n_ok} comparisons within tolerance, {n_bad} outside, {n_na} not comparable "
        "(no published value or not a reproduction). Not reproduced: "
        + "; ".join(miss) + ". "
        f"All App.-B numbers use the paper's 25 harmonics, which carry a "
        f"{100 * trunc[25]:+.1f} % truncation error in the lift"
        + (f" (converged series: Delta {conv_row[1]} mm, Hopf {conv_row[2]} rpm)"
           if conv_row is not None and conv_row[2] is not None else "") + ".")
    data["runtime_s"] = time.perf_counter() - t_start
    notes.append(f"Runtime of this section in this build: {data['runtime_s']:.1f} s.")
    return Section(REPORT_TITLE, summary, tuple(comps), tuple(tables), tuple(figs),
                   tuple(notes), data)
