"""Eddy currents (Hebbale & Taylor App. B): the loss of lift with speed, the convergence of
the Fourier series, the nominal gap and Figs B.2-B.3."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from magsus.reference import hebbale_taylor as pub
from magsus.studies.parts import Part
from magsus.studies.rotor.common import cmp
from magsus.systems.rotor.eddy import EddyModel, surface_speed
from magsus.systems.rotor.models import balance_gap

N_CONV = (10, 25, 50, 100, 200)
"""Numbers of harmonics of the convergence table (App. B: 10, 25, 50, 100, 500 terms)."""
N_REF = 1000
"""The converged series: 200 -> 1000 harmonics changes the lift by < 0.01 %."""


def _pct(x) -> float:
    """A fraction in per cent, to 2 decimals."""
    return round(100 * float(x), 2)


def _with_harmonics(ed: EddyModel, n: int) -> EddyModel:
    """The eddy model ``ed`` with ``n`` harmonics."""
    return EddyModel(ed.diameter, ed.pole_near, ed.pole_far, ed.width, ed.mu_r, ed.sigma, n)


@dataclass(frozen=True)
class Convergence:
    """Force coefficients of the top magnet (per B0^2) for N_CONV and N_REF harmonics."""

    at_5000: dict
    """harmonics -> (lift, drag) coefficients at 5000 rpm."""
    lift_rest: dict
    """harmonics -> lift coefficient at rest."""
    loss_12500: dict
    """harmonics -> loss of lift at 12500 rpm against rest (fraction)."""

    @property
    def truncation(self) -> dict:
        """harmonics (N_CONV) -> error of the lift at rest against N_REF harmonics."""
        return {n: self.lift_rest[n] / self.lift_rest[N_REF] - 1 for n in N_CONV}


def convergence(plant) -> Convergence:
    """App. B: the force coefficients of the top magnet of ``plant`` for each series length."""
    v5 = surface_speed(5000, plant.diameter)
    v125 = surface_speed(12500, plant.diameter)
    harm, harm0, harm_loss = {}, {}, {}
    for n in (*N_CONV, N_REF):
        e = _with_harmonics(plant.eddy, n)
        harm[n] = e.force_coefficients(plant.gap, v5)
        harm0[n] = float(e.force_coefficients(plant.gap, 0.0)[0])
        harm_loss[n] = 1 - float(e.force_coefficients(plant.gap, v125)[0]) / harm0[n]
    return Convergence(harm, harm0, harm_loss)


def comparisons(plant, conv: Convergence) -> list:
    """App. B: lift loss at 12500 rpm, the slow convergence of the series and Delta."""
    ed = plant.eddy
    v125 = surface_speed(12500, plant.diameter)
    loss = 1 - ed.force_coefficients(plant.gap, v125)[0] / ed.force_coefficients(plant.gap, 0.0)[0]
    harm = conv.at_5000
    out = [
        cmp(
            "App. B: loss of lift at 12500 rpm (25 harmonics)",
            float(loss),
            pub.LIFT_LOSS_12500,
            "+-0.03",
            abs(loss - pub.LIFT_LOSS_12500) <= 0.03,
        )
    ]
    for a_, b_ in ((10, 25), (25, 50)):
        ch = abs(harm[b_][0] / harm[a_][0] - 1)
        out.append(
            cmp(
                f"App. B: lift change {a_} -> {b_} harmonics (5000 rpm)",
                _pct(ch),
                100 * pub.HARMONIC_STEP_CHANGE,
                "2-5 %",
                0.02 < ch < 0.05,
                "%",
                "the paper reports the same slow convergence; 25 harmonics is "
                "not the converged series (table below)",
            )
        )
    for a_, b_ in ((50, 100), (100, 200)):
        ch = abs(harm[b_][0] / harm[a_][0] - 1)
        out.append(
            cmp(
                f"App. B: lift change {a_} -> {b_} harmonics (5000 rpm)",
                _pct(ch),
                "very little (>= 50 terms)",
                "< 1.2 %",
                ch < 0.012,
                "%",
            )
        )
    out.append(
        cmp(
            "App. B: truncation error of the lift at rest with the paper's 25 "
            "harmonics (against 1000)",
            _pct(conv.truncation[25]),
            None,
            "",
            None,
            "%",
            "the paper's choice, kept as the default so that its numbers are "
            "reproduced as computed; Delta, Hopf and fold for 50-200 harmonics "
            "are in the sensitivity table",
        )
    )
    out.append(
        cmp(
            "nominal gap Delta from zero-speed App.-B lift balance",
            plant.gap,
            pub.DELTA_BALANCE,
            "0.5 %",
            abs(plant.gap / pub.DELTA_BALANCE - 1) < 5e-3,
            "m",
            "never printed; App. A alone (with cos theta) gives "
            f"{balance_gap(plant.with_force_model('circuit')) * 1e3:.4f} mm",
        )
    )
    return out


def convergence_table(plant, conv: Convergence):
    """App. B: convergence of the Fourier series (lift, drag and lift loss per length)."""
    from magsus.report import Table

    harm, harm0, trunc = conv.at_5000, conv.lift_rest, conv.truncation
    return Table(
        "App. B: convergence of the Fourier series (top magnet, gap Delta = "
        f"{plant.gap * 1e3:.4f} mm, force coefficients per B0^2)",
        (
            "harmonics",
            "lift at rest (N/T^2)",
            "error (%)",
            "lift 5000 rpm (N/T^2)",
            "error (%)",
            "drag 5000 rpm (N/T^2)",
            "error (%)",
            "lift loss 12500 rpm (%)",
        ),
        tuple(
            (
                n,
                round(harm0[n], 2),
                _pct(trunc[n]),
                round(float(harm[n][0]), 2),
                _pct(harm[n][0] / harm[N_REF][0] - 1),
                round(float(-harm[n][1]), 3),
                _pct(harm[n][1] / harm[N_REF][1] - 1),
                _pct(conv.loss_12500[n]),
            )
            for n in N_CONV
        ),
        f"Errors against {N_REF} harmonics (converged). The series converges only once "
        "k Delta = 2 n Delta / D is large (n >~ D / (2 Delta) = "
        f"{plant.diameter / (2 * plant.gap):.0f}). The paper used 25 terms 'in all the "
        "calculations' (App. B), so 25 stays the default: every App.-B number here "
        f"carries a lift truncation error of {_pct(trunc[25]):+.1f} % at rest. The lift "
        "loss at 12500 rpm, the quantity the paper publishes, changes by "
        f"{100 * (conv.loss_12500[N_REF] - conv.loss_12500[25]):+.2f} points when converged.",
    )


def convergence_data(conv: Convergence) -> dict:
    """The results.json entry of the convergence table."""
    return {
        "harmonics": list(N_CONV),
        "reference_harmonics": N_REF,
        "lift_rest": [conv.lift_rest[n] for n in N_CONV],
        "lift_rest_converged": conv.lift_rest[N_REF],
        "truncation_error": [conv.truncation[n] for n in N_CONV],
        "lift_loss_12500": [conv.loss_12500[n] for n in N_CONV],
    }


def figs_b2_b3(plant, figdir) -> list:
    """Figs. B.2 and B.3: lift and drag of the top magnet versus speed (10-200 harmonics)."""
    from magsus.plotting import new_figure, save
    from magsus.report import Figure
    from magsus.systems.rotor.electromagnet import flux_density

    ed = plant.eddy
    rpm = np.linspace(0, 50000, 201)
    v = surface_speed(rpm, plant.diameter)
    b0 = float(flux_density(plant.gap, plant.i0[0], plant.turns, plant.beta))
    fig_l, ax_l = new_figure()
    fig_d, ax_d = new_figure()
    zero_lift = {}
    for n in (10, 25, 50, 200):
        ca, cp = _with_harmonics(ed, n).force_coefficients(plant.gap, v)
        ls = "-" if n == 25 else ("--" if n == 200 else ":")
        lab = f"{n} harmonics" + (
            " (paper, default)" if n == 25 else " (converged)" if n == 200 else ""
        )
        ax_l.plot(rpm, ca * b0**2, ls, label=lab)
        ax_d.plot(rpm, -cp * b0**2, ls, label=lab)
        neg = np.flatnonzero(ca < 0)
        zero_lift[n] = float(rpm[neg[0]]) if neg.size else None
    f25_0 = float(ed.force_coefficients(plant.gap, 0.0)[0]) * b0**2
    ax_l.plot(
        12500,
        (1 - pub.LIFT_LOSS_12500) * f25_0,
        "k*",
        ms=10,
        label=f"published: {100 * pub.LIFT_LOSS_12500:.0f} % loss at 12500 rpm",
    )
    ax_l.axhline(0, color="k", lw=0.6)
    for axx, nm in ((ax_l, "lift (attraction) force (N)"), (ax_d, "drag force (N)")):
        axx.set_xlabel("spin speed (rpm)")
        axx.set_ylabel(nm)
        axx.legend(fontsize=8)
    ax_l.set_title("Fig. B.2: lift of the top magnet versus speed")
    ax_d.set_title("Fig. B.3: drag of the top magnet versus speed")
    zl = ", ".join(
        f"{n}: {z:.0f} rpm" if z is not None else f"{n}: none below 50000 rpm"
        for n, z in zero_lift.items()
    )
    return [
        Figure(
            save(fig_l, figdir / "rotor_figB2_lift.png"),
            f"Fig. B.2: lift of one magnet at the bias current I = "
            f"{plant.i0[0]:.2f} A and gap Delta versus spin speed (App. B, "
            "wrapped Maxwell stress), for 10, 25 (the paper's choice), 50 and 200 "
            "(converged) harmonics; star: the published 30 % loss at 12500 rpm "
            "relative to our 25-harmonic lift at rest. At high speed the force "
            "turns repulsive (lift < 0; first speed on the 250-rpm grid: "
            f"{zl}): the eddy currents' repulsion outgrows the attraction of the "
            "permeable rotor.",
        ),
        Figure(
            save(fig_d, figdir / "rotor_figB3_drag.png"),
            "Fig. B.3: eddy-current drag of the same magnet (10, 25, 50 and 200 "
            "harmonics; the drag converges faster than the lift).",
        ),
    ]


def part(plant, figdir) -> tuple[Part, Convergence]:
    """The eddy-current part of the section and the convergence of the series."""
    conv = convergence(plant)
    return Part(
        comparisons=comparisons(plant, conv),
        tables=[convergence_table(plant, conv)],
        figures=figs_b2_b3(plant, figdir),
        data={"eddy_convergence": convergence_data(conv)},
    ), conv
