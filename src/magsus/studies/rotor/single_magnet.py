"""The single magnet (Hebbale & Taylor section 2): equilibrium, Table 1 gains and Fig. 2."""

from __future__ import annotations

import numpy as np

from magsus.reference import hebbale_taylor as pub
from magsus.studies.parts import Part
from magsus.studies.rotor.common import cmp
from magsus.systems.rotor import design as ds
from magsus.systems.rotor.models import SingleMagnet
from magsus.systems.rotor.schema import load_rotor_system


def comparisons(sm, system) -> list:
    """Eq 16 and Table 1: the design gap, the gains by pole placement and the saddle."""
    a1, b1 = sm.linear_model()
    p1 = ds.poles_from_pairs(system.control.poles)
    k1 = ds.place_single_input(a1, b1, p1)[0]
    kp1 = np.array(system.control.published_gains[0])
    out = [
        cmp(
            "single magnet: equilibrium gap x0 (eq 16)",
            sm.x0,
            pub.SINGLE_X0,
            "0.1 %",
            abs(sm.x0 / pub.SINGLE_X0 - 1) < 1e-3,
            "m",
        )
    ]
    for j, (name, unit) in enumerate([("C1", "V/m"), ("C2", "V s/m"), ("C3", "V/A")]):
        out.append(
            cmp(
                f"single magnet: gain {name} by pole placement (Table 1)",
                float(k1[j]),
                float(kp1[j]),
                "0.05 %",
                abs(k1[j] / kp1[j] - 1) < 5e-4,
                unit,
            )
        )
    dist = ds.pole_distance(ds.closed_loop_poles(a1, b1, kp1[None, :]), p1)
    out.append(
        cmp(
            "single magnet: published K places -1000, -100+-100j (distance)",
            dist,
            0.0,
            "0.5 1/s",
            dist < 0.5,
            "1/s",
        )
    )
    eq2 = sm.with_gains(kp1).equilibria()[1]
    out.append(
        cmp(
            "single magnet: second equilibrium gap (saddle, negative current)",
            float(eq2[0]),
            None,
            "",
            None,
            "m",
            f"current {eq2[2]:.3f} A; one unstable real eigenvalue",
        )
    )
    return out


def fig2_static_force(sm, system, figdir):
    """Fig. 2: static force minus weight with the feedback law at rest, for four C1."""
    from magsus.plotting import new_figure, save
    from magsus.report import Figure

    kp1 = np.array(system.control.published_gains[0])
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
    return Figure(
        save(fig, figdir / "rotor_fig2_single_force.png"),
        "Fig. 2 analogue: static force minus weight with the feedback law at "
        "rest; zeros are the design point (1 mm) and the second, unstable "
        "equilibrium, which moves closer as C1 grows.",
    )


def part(figdir) -> Part:
    """The single-magnet part of the section."""
    s1 = load_rotor_system("single-magnet")
    sm = SingleMagnet.from_system(s1)
    return Part(comparisons=comparisons(sm, s1), figures=[fig2_static_force(sm, s1, figdir)])
