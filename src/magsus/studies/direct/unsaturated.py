"""The direct law without flux limits (Meeker 1996 ch 7, sec 9.1-9.2, App A.3): the 1-dof
example, the 8-pole continuation, the saturation onset and what the printed 0.713 is, the
choice of i_o and the load capacity versus bias (Fig 9.8)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from magsus.inverse.direct import one_dof_exact, ray_directions, slew_gain, trace_rays
from magsus.inverse.saturation import nsns_bias_law, saturation_onset, saturation_onset_slsqp
from magsus.reference import meeker1996 as pub
from magsus.studies.direct import figures
from magsus.studies.parts import Part
from magsus.systems.radial_bearing.direct import (
    bearing_setup,
    load_capacity_vs_bias,
    peak_flux_at_unit_force,
)


def one_dof(figdir) -> Part:
    """Sec 7.2 and Fig 7.2: the 1-dof law against eq. 1.9 and the closed form of eq. 7.12."""
    from magsus.report.model import Comparison, Figure

    p1 = trace_rays(
        np.diag([1.0, -1.0])[None], [0.05, 0.05], [[1.0], [-1.0]], np.linspace(0, 1, 101)
    )
    dev_pos = np.abs(p1.currents[0, 25:, 0] - np.sqrt(p1.s[25:])).max()
    exact_err = np.abs(p1.currents[0] - one_dof_exact(p1.s, 0.05)).max()
    return Part(
        comparisons=[
            Comparison(
                "sec 7.2, c = 0.05: max |i1 - sqrt(f)| for f >= 0.25 (eq. 1.9)",
                float(dev_pos),
                0.0,
                "< 2e-3",
                bool(dev_pos < 2e-3),
                "",
                "the solution converges to eq. 1.9 as c -> 0",
            ),
            Comparison(
                "sec 7.2: continuation vs closed form of eq. 7.12, c = 0.05",
                float(exact_err),
                0.0,
                "< 1e-10",
                bool(exact_err < 1e-10),
            ),
        ],
        figures=[
            Figure(
                figures.figure_one_dof(figdir),
                "1-dof direct-optimal law for the "
                "bias levels of Fig 7.2; dashed: the power-only solution of eq. 1.9.",
            )
        ],
    )


def eight_pole(setup, figdir) -> Part:
    """Sec 9.2 and Fig 9.4: the 8-pole continuation (KKT residual) and coil 1's current."""
    from magsus.report.model import Comparison, Figure

    D = ray_directions(72)
    s = np.linspace(0, 1, 51)
    p8 = trace_rays(setup.M, setup.bias, D, s)
    return Part(
        comparisons=[
            Comparison(
                "8-pole continuation (72 rays x 51 forces): max KKT residual (eq. 7.5)",
                float(np.nanmax(p8.residual)),
                0.0,
                "< 1e-8",
                bool(np.nanmax(p8.residual) < 1e-8),
            )
        ],
        figures=[
            Figure(
                figures.figure_coil_surface(
                    figdir,
                    setup,
                    p8.currents,
                    D,
                    s,
                    "direct_coil1.png",
                    "Coil 1, direct optimal, c = 0.25 (Fig 9.4)",
                ),
                "Coil-1 current of the direct-optimal law over (f1, f2), i_o = 0.25 "
                "NSNS, |f| <= 1 (Fig 9.4): coil 1 pulls only for forces towards it.",
            )
        ],
    )


@dataclass(frozen=True)
class Onset:
    """Sec 9.2: the first saturation of the direct law (c = 0.25, full back iron), found
    four ways."""

    continuation: Any
    """:func:`~magsus.inverse.saturation.saturation_onset` (72 directions, refined)."""
    slsqp: float
    """The same by multi-start SLSQP near the worst direction."""
    slsqp_direction: float
    """Its worst direction, rad."""
    euler: float
    """App A.3's own program (explicit Euler, ds = 0.02, 40 directions)."""
    euler_residual: float
    """Largest KKT residual of the Euler iterate at |f| <= 1."""
    peak_at_unit_force: float
    """b_max: the worst peak flux at |f| = 1 (720 directions)."""

    @property
    def direction(self) -> float:
        """Worst direction of the continuation, rad."""
        d = self.continuation.worst_direction
        return np.arctan2(d[1], d[0])

    @property
    def rule(self) -> float:
        """The eq. 8.21 rule (b_sat / b_max)^2, which gives the printed 0.713."""
        return 1.0 / self.peak_at_unit_force**2


def _euler_onset(setup) -> tuple[float, float]:
    """App A.3 itself (explicit Euler, ds = 0.02, 40 angles, no correction): the first
    saturation over the directions and the KKT residual at |f| <= 1."""
    from magsus.inverse.direct import euler_rays

    eu = euler_rays(setup.M, setup.bias, ray_directions(40), 1.2, 0.02)
    pe = setup.stator.peak(eu.currents)
    eu_on = []
    for r in range(pe.shape[0]):
        j = int(np.argmax(pe[r] >= 1))
        eu_on.append(eu.s[j - 1] + (1 - pe[r, j - 1]) * 0.02 / (pe[r, j] - pe[r, j - 1]))
    return float(min(eu_on)), float(eu.residual[:, :51].max())


def onset(setup) -> Onset:
    """Sec 9.2: the saturation onset by continuation, SLSQP and App A.3, and b_max."""
    on = saturation_onset(setup.M, setup.bias, setup.stator.Vs, n_dir=72)
    th = np.arctan2(on.worst_direction[1], on.worst_direction[0])
    f_sq, th_sq = saturation_onset_slsqp(
        setup.M,
        setup.bias,
        setup.stator.Vs,
        (th - np.pi / 36, th + np.pi / 36),
        starts=2,
        xatol=1e-6,
    )
    eu_on, eu_res = _euler_onset(setup)
    return Onset(on, f_sq, th_sq, eu_on, eu_res, peak_flux_at_unit_force(setup, 720))


def onset_comparisons(setup, o: Onset) -> list:
    """Sec 9.2: the printed 0.713 against the onset found four ways, and the load capacity
    1 of NSNS bias linearization (eqs. 8.17-8.23)."""
    from magsus.inverse.capacity import load_capacity
    from magsus.report.model import Comparison

    worst = o.continuation.worst_force
    cap = load_capacity(setup.stator, nsns_bias_law(setup.angles, setup.V))
    return [
        Comparison(
            "sec 9.2: first |f| at which the direct law (c = 0.25, full back iron) saturates, "
            "worst direction - continuation",
            worst,
            pub.SEC_9_2_SATURATION_FORCE,
            "not reproduced",
            False,
            "",
            f"worst direction {np.degrees(o.direction):.4f} deg (towards a pole); the pole "
            "leg saturates. See the notes for what the printed 0.713 is.",
        ),
        Comparison(
            "same, independent method: multi-start SLSQP at each force + Brent root + Brent "
            "minimum over the direction",
            o.slsqp,
            float(worst),
            "1e-4 abs",
            bool(abs(o.slsqp - worst) < 1e-4),
            "",
            f"worst direction {np.degrees(o.slsqp_direction):.4f} deg",
        ),
        Comparison(
            "sec 9.2: (b_sat / b_max at |f| = 1)^2 for the direct law (eq. 8.21 rule)",
            o.rule,
            pub.SEC_9_2_SATURATION_FORCE,
            "5e-4 abs (printed precision)",
            bool(abs(o.rule - pub.SEC_9_2_SATURATION_FORCE) < 5e-4),
            "",
            "reproduces the printed 0.713: see the notes",
        ),
        Comparison(
            "App A.3 reproduced: explicit Euler (ds = 0.02, 40 directions) onset, same flux map",
            o.euler,
            pub.SEC_9_2_SATURATION_FORCE,
            "not reproduced",
            False,
            "",
            f"KKT residual of the uncorrected Euler iterate reaches {o.euler_residual:.2g} by "
            "|f| = 1: integration error alone does not give 0.713",
        ),
        Comparison(
            "sec 9.2: load capacity of NSNS bias linearization, full back iron (eqs. 8.17-8.23)",
            cap.f_max,
            1.0,
            "1e-9 abs",
            bool(abs(cap.f_max - 1.0) < 1e-9),
        ),
    ]


def onset_note(o: Onset) -> str:
    """Sec 9.2: why the printed 0.713 is the eq. 8.21 rule and not the onset."""
    return (
        f"Saturation onset, section 9.2. The dissertation prints f = 0.713 for the force at "
        f"which the unsaturated direct-optimal law (c = 0.25, full back iron) first reaches "
        f"b_sat. Following the law exactly (KKT continuation with Newton correction, event "
        f"located to 1e-13) the first saturation in the worst direction (towards a pole) is "
        f"at |f| = {o.continuation.worst_force:.6f}; an independent SLSQP-based search gives "
        f"{o.slsqp:.6f}. The App A.3 program itself (explicit Euler, ds = 0.02, 40 directions, "
        f"no correction; KKT residual up to {o.euler_residual:.2g} at |f| <= 1) gives "
        f"{o.euler:.4f}. "
        f"The printed number is instead reproduced by (b_sat / b_max)^2 with b_max = "
        f"{o.peak_at_unit_force:.5f} the worst peak flux at |f| = 1: {o.rule:.4f}. That is "
        f"the load-capacity "
        f"rule of eq. 8.21, exact for bias linearization (where the optimal bias re-scales "
        f"with the load, so flux grows as sqrt(f)) but not for the direct law, whose bias i_o "
        f"is fixed: its flux grows faster than sqrt(f), so the extrapolation from |f| = 1 "
        f"under-estimates the onset. We believe this explains 0.713."
    )


def bias_choice_table(setup, o: Onset):
    """Sec 9.1: NSNS against NNSS (slew gain, eq. 9.7; power, peak flux, first saturation)."""
    from magsus.report.model import Table

    nn = bearing_setup("sym8", 0.25, 1.0, "NNSS")
    on_nn = saturation_onset(nn.M, nn.bias, nn.stator.Vs, n_dir=72, refine=False)
    Dp = ray_directions(720)  # 0.5 deg: the poles (NSNS worst) and the NNSS worst case
    pn = trace_rays(nn.M, nn.bias, Dp, [1.0])
    ps = trace_rays(setup.M, setup.bias, Dp, [1.0])
    rows = [
        (
            "NSNS",
            slew_gain(setup.M, setup.bias / np.linalg.norm(setup.bias)),
            float(np.mean(np.sum(ps.currents[:, -1] ** 2, axis=1))),
            float(setup.stator.peak(ps.currents[:, -1]).max()),
            o.continuation.worst_force,
        ),
        (
            "NNSS",
            slew_gain(nn.M, nn.bias / np.linalg.norm(nn.bias)),
            float(np.mean(np.sum(pn.currents[:, -1] ** 2, axis=1))),
            float(nn.stator.peak(pn.currents[:, -1]).max()),
            on_nn.worst_force,
        ),
    ]
    return Table(
        "Choice of i_o (section 9.1): worst slew |di/df| at f = 0 (eq. 9.7, unit "
        "i_o), mean power and worst peak |b| at |f| = 1, first saturation",
        ("scheme", "slew gain", "power at |f|=1", "peak b at |f|=1", "first saturation"),
        tuple(rows),
        f"{Dp.shape[0]} directions (0.5 deg steps, poles included). Both "
        "schemes are optima of eq. 9.9 (a search over all unit i_o finds no "
        "smaller slew gain); NSNS is chosen on power and peak flux, as in "
        "section 9.2.",
    )


def capacity_vs_bias(setup, o: Onset, figdir) -> Part:
    """Fig 9.8 and sec 7.2.1: load capacity before saturation versus bias (scaling law)."""
    from magsus.report.model import Comparison, Figure, Table

    cs = np.array([0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.6, 0.7, 0.8])
    fc, fr = load_capacity_vs_bias(setup, cs, 80, with_rule=True)  # 4.5 deg: hits poles
    j25 = int(np.argmin(np.abs(cs - 0.25)))
    worst = o.continuation.worst_force
    comps = [
        Comparison(
            "sec 7.2.1 scaling law: onset at c = 0.25 from the unit-bias "
            "solve (80 directions) vs the continuation at c = 0.25",
            float(fc[j25]),
            float(worst),
            "1e-3 abs",
            bool(abs(fc[j25] - worst) < 1e-3),
            "",
            "linear interpolation of the peak flux between stored points",
        ),
        Comparison(
            "Fig 9.8 curve, eq. 8.21 rule at c = 0.25 (scaling law)",
            float(fr[j25]),
            pub.SEC_9_2_SATURATION_FORCE,
            "5e-4 abs (printed precision)",
            bool(abs(fr[j25] - pub.SEC_9_2_SATURATION_FORCE) < 5e-4),
        ),
    ]
    fig = Figure(
        figures.figure_capacity_vs_bias(figdir, cs, fc, fr),
        "Load capacity before saturation of the direct law versus bias level "
        "(Fig 9.8), all levels from one continuation by the similarity "
        "i[c i_o, f] = c i[i_o, f/c^2] (section 7.2.1). Grey dashed: the eq. "
        "8.21 extrapolation from |f| = 1, which reproduces the printed 0.713 "
        "(star); red dashed: the load capacity 1 of bias linearization with "
        "full back iron; dotted: the design bias c = 0.25.",
    )
    table = Table(
        "Load capacity before saturation versus bias level (Fig 9.8)",
        ("c", "first saturation |f|", "eq. 8.21 rule from |f| = 1"),
        tuple((float(c), float(v), float(r)) for c, v, r in zip(cs, fc, fr)),
    )
    return Part(
        comparisons=comps,
        tables=[table],
        figures=[fig],
        data={"capacity_vs_bias": {"c": cs, "f": fc}},
    )
