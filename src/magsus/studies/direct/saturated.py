"""The direct law at and beyond saturation (Meeker 1996 sec 9.3-9.4, App A.4): hard flux
limits in every stator section, the power and peak flux of the laws (Figs 9.6, 9.7, 9.13),
the 2-horseshoe actuator with the B-H curve of eq. 9.14 (Fig 9.11) and the real-time
look-up table."""

from __future__ import annotations

import numpy as np

from magsus.inverse.direct import ray_directions
from magsus.inverse.lookup import build_table
from magsus.inverse.saturation import trace_hard
from magsus.inverse.smooth_saturation import HorseshoePair, bh_linear, trace_smooth
from magsus.reference import meeker1996 as pub
from magsus.studies.direct import figures
from magsus.studies.parts import Part
from magsus.systems.radial_bearing.direct import (
    POWER_FLUX_COLUMNS,
    limit_label,
    max_force_hard,
    power_and_flux,
    power_flux_rows,
)

HARD_GRID = (96, 41)
"""Directions (3.75 deg: the figure's active-set map) and forces of the hard-limit paths."""


def hard_paths(setup) -> list:
    """Sec 9.4: the direct law with hard limits |b| <= 1 along HARD_GRID rays to |f| = 1."""
    s_h = np.linspace(0, 1, HARD_GRID[1])
    return [
        trace_hard(setup.M, setup.bias, setup.limits, d, s_h) for d in ray_directions(HARD_GRID[0])
    ]


def hard_comparisons(setup, hps: list, pk: float, reach: float) -> list:
    """Sec 9.4: every force reached, every |b| <= 1, end points equal to SLSQP's."""
    from magsus.inverse.saturation import hard_slsqp
    from magsus.report.model import Comparison

    ok_all = all(h.ok for h in hps)
    dmax = 0.0
    for h in hps[::24]:
        x, cost, _ = hard_slsqp(setup.M, setup.bias, setup.limits, h.direction, starts=2)
        dmax = max(dmax, float(np.abs(x - h.currents[-1]).max()))
    return [
        Comparison(
            "sec 9.4: |f| reached in every direction with hard limits |b| <= 1 (96 directions)",
            reach,
            1.0,
            "exact",
            bool(ok_all and reach >= 1.0),
        ),
        Comparison(
            "sec 9.4: max |b| over all sections, directions and |f| <= 1",
            pk,
            1.0,
            "<= 1 + 1e-9",
            bool(pk <= 1 + 1e-9),
        ),
        Comparison(
            "sec 9.4: end points (|f| = 1) vs SLSQP with the inequality "
            "constraints, max current difference (4 directions)",
            dmax,
            0.0,
            "< 1e-4",
            bool(dmax < 1e-4),
        ),
    ]


def hard_peak_and_reach(setup, hps: list) -> tuple[float, float]:
    """Largest peak |b| over the hard-limit paths and the smallest |f| they reach."""
    pk = max(float(np.nanmax(setup.stator.peak(h.currents))) for h in hps)
    reach = min(float(h.s[np.flatnonzero(np.isfinite(h.currents[:, 0]))[-1]]) for h in hps)
    return pk, reach


def fig_hard(setup, hps: list, figdir):
    """Fig 9.12: coil 1's current with hard flux limits, the active-set map and events."""
    from magsus.report.model import Figure

    cur_h = np.stack([h.currents for h in hps])
    return Figure(
        figures.figure_coil_surface(
            figdir,
            setup,
            cur_h,
            ray_directions(HARD_GRID[0]),
            np.linspace(0, 1, HARD_GRID[1]),
            "direct_coil1_hard.png",
            "Coil 1, hard flux limits (Fig 9.12)",
            hard=True,
            events=[(h.direction, e) for h in hps for e in h.events],
        ),
        "Coil-1 current with hard flux limits |b| <= 1 in every stator section "
        "(Fig 9.12): continuous, with kinks where limits become active.",
    )


def hard_events_table(setup, mf: dict):
    """Sec 9.4: active-set events along three directions and the maximum load."""
    from magsus.report.model import Table

    ev_rows = []
    for ang in (0.0, 11.25, 22.5):
        t = np.deg2rad(ang)
        h = trace_hard(
            setup.M, setup.bias, setup.limits, [np.cos(t), np.sin(t)], np.linspace(0, 1, 11)
        )
        ev = "; ".join(f"{e[1]} {limit_label(setup, e[2])} at {e[0]:.4f}" for e in h.events)
        dang = np.abs((mf["angles_deg"] - ang + 180.0) % 360.0 - 180.0)
        jj = int(np.argmin(dang))
        ev_rows.append((ang, ev, f"{mf['force'][jj]:.5f}" if dang[jj] < 1e-9 else "not sampled"))
    return Table(
        "Hard saturation: active-set events (row of [C; -C] at |f|) and the "
        "maximum load with |b| <= 1",
        ("direction, deg", "events", "max |f| with |b| <= 1"),
        tuple(ev_rows),
        "The limits are the distinct rows of V_s (poles, back iron = journal "
        "for full width). Max load is where the KKT system becomes singular "
        f"(feasible set shrinks to a point); min over 32 directions "
        f"{mf['minimum']:.5f} (refined by a Brent search over the direction).",
    )


def hard_saturation(setup, figdir) -> Part:
    """Sec 9.4 and Fig 9.12: the direct law with hard flux limits."""
    hps = hard_paths(setup)
    pk, reach = hard_peak_and_reach(setup, hps)
    comps = hard_comparisons(setup, hps, pk, reach)
    fig = fig_hard(setup, hps, figdir)
    mf = max_force_hard(setup, n_dir=32)  # 11.25 deg grid: the three table rows
    return Part(
        comparisons=comps,
        tables=[hard_events_table(setup, mf)],
        figures=[fig],
        data={"hard_reach": reach, "hard_peak": pk, "max_force_hard": mf},
    )


def power_flux(setup, directions: int, figdir) -> Part:
    """Figs 9.6, 9.7, 9.13 and sec 9.2: power and peak flux of the laws versus |f|."""
    from magsus.report.model import Comparison, Figure, Table

    pf = power_and_flux(setup, np.linspace(0, 1, 21), directions, hard=True, smooth=True)
    fig = Figure(
        figures.figure_power_flux(figdir, pf),
        "Resistive power and peak stator flux versus |f| for the direct law, the "
        "direct law with hard limits, with the nonlinear B-H curve of eq. 9.14 "
        "in every section (extended formulation of section 9.3, 106 KKT "
        "unknowns; illustrative iron lengths) and NSNS bias linearization "
        "(zeta = 1/2); 8-pole bearing, full back iron.",
    )
    P = pf["power"]
    pf_rows = power_flux_rows(pf)
    table = Table(
        "Power i'i (mean over directions) and worst peak |b| (units of b_sat)",
        POWER_FLUX_COLUMNS,
        pf_rows,
        f"{directions} directions (7.5 deg steps, including the "
        "pole directions 22.5 + 45 k deg where the peak flux is worst). At "
        "f = 0 the direct law needs 1/4 of the bias-linearization power "
        "(bias 0.25 vs 0.5), as in section 9.2. At |f| = 1 the worst peak "
        f"|b| of the direct law is {pf_rows[-1][5]:.5f} (= b_max of the "
        "eq. 8.21 note) and that of the bias linearization "
        f"{pf_rows[-1][7]:.6f} (its load capacity is exactly 1).",
    )
    b_bias = float(pf["peak_flux"]["bias_linearization"]["max"][-1])
    ratio = float(P["direct"]["mean"][0] / P["bias_linearization"]["mean"][0])
    comps = [
        Comparison(
            "sec 9.2: worst peak |b| of NSNS bias linearization at |f| = 1 "
            f"(its f_max = 1; {directions} directions)",
            b_bias,
            1.0,
            "1e-9 abs",
            bool(abs(b_bias - 1.0) < 1e-9),
        ),
        Comparison(
            "sec 9.2: power at f = 0, direct / bias linearization",
            ratio,
            0.25,
            "1e-12",
            bool(abs(P["direct"]["mean"][0] / P["bias_linearization"]["mean"][0] - 0.25) < 1e-12),
        ),
    ]
    return Part(comparisons=comps, tables=[table], figures=[fig])


def horseshoe(figdir) -> Part:
    """Sec 9.3.1 and Fig 9.11: the 2-horseshoe actuator with the B-H curve of eq. 9.14."""
    from magsus.report.model import Comparison, Figure

    hs = HorseshoePair()
    b0, h0, it = hs.bias_state()
    i_o, b_pub, h_pub = pub.SEC_9_3_1_BIAS_CURRENT, pub.SEC_9_3_1_B0, pub.SEC_9_3_1_H0
    f_max = pub.SEC_9_3_1_F_MAX
    comps = [
        Comparison(
            "sec 9.3.1: bias current i_o (eq. 9.20)",
            hs.bias_current,
            i_o,
            "0.5 %",
            bool(abs(hs.bias_current / i_o - 1) < 5e-3),
            "A",
        ),
        Comparison(
            "sec 9.3.1: initial b1 = b2",
            b0,
            b_pub,
            "0.5 %",
            bool(abs(b0 / b_pub - 1) < 5e-3),
            "T",
            f"{it} Newton-Raphson steps from the linear estimate (text: about "
            f"{pub.SEC_9_3_1_NEWTON_STEPS})",
        ),
        Comparison(
            "sec 9.3.1: initial h1 = h2",
            h0,
            h_pub,
            "0.5 %",
            bool(abs(h0 / h_pub - 1) < 5e-3),
            "A/m",
        ),
    ]
    sp = trace_smooth(hs, np.linspace(0, f_max, 161))
    lp = trace_smooth(HorseshoePair(bh=bh_linear(5000.0)), np.linspace(0, f_max, 161))
    comps.append(
        Comparison(
            "sec 9.3.1: smooth continuation reaches f_max",
            float(sp.f[-1]) if sp.status == "ok" else float("nan"),
            f_max,
            "exact",
            sp.status == "ok",
            "N",
            f"i1 = {sp.currents[-1, 0]:.3f} A, b1 = {sp.y[-1, 2]:.4f} T at "
            "400 N; min reduced curvature "
            f"{np.nanmin(sp.min_curvature):.3g} > 0 (a minimum throughout)",
        )
    )
    fig = Figure(
        figures.figure_horseshoe(figdir, sp, lp),
        "2-horseshoe actuator with the silicon-iron curve of eq. 9.14 (solid) "
        "and a linear mu_r = 5000 iron (dashed) (Fig 9.11): the law stays "
        "smooth but bends sharply as b1 approaches saturation near 400 N.",
    )
    return Part(comparisons=comps, figures=[fig])


def lookup_table(setup) -> Part:
    """App A.4 made real-time: the tabulated inverse against the exact continuation."""
    from magsus.report.model import Comparison

    tab = build_table(setup.M, setup.bias, 1.0, n_s=101, n_theta=360, n_check=200)
    return Part(
        comparisons=[
            Comparison(
                "real-time table (101 x 360 polar grid): max current error / "
                "bias vs exact continuation (200 random forces)",
                tab.error["relative_to_bias"],
                0.0,
                "< 0.01",
                bool(tab.error["relative_to_bias"] < 0.01),
            )
        ],
        data={"table_error": tab.error},
    )
