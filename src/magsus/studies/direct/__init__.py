"""Study: power-optimal (direct) current laws (Meeker 1996, ch 7, ch 9, App A.3-A.4).

The analysis is :mod:`magsus.systems.radial_bearing.direct` (what ``magsus bearing
--direct-optimal`` prints); :func:`report_section` adds the published comparisons and the
figures (Figs 7.2, 9.4, 9.6-9.8, 9.11-9.13), part by part: ``unsaturated`` (ch 7, sec
9.1-9.2, Fig 9.8), ``saturated`` (sec 9.3-9.4, the power and flux of the laws, the look-up
table); ``figures`` draws them.
"""

from __future__ import annotations

import json
from pathlib import Path

from magsus.reference import meeker1996 as pub
from magsus.studies.direct import saturated, unsaturated
from magsus.studies.parts import Part
from magsus.systems.radial_bearing.direct import bearing_setup

REPORT_ORDER = 35
REPORT_TITLE = "Power-optimal current laws (Meeker 1996, ch 7, 9)"


# Directions of the power / peak-flux table and figure (Figs 9.6, 9.7, 9.13).  A multiple of
# 16, so that the grid contains the eight pole directions (22.5 + 45 k deg of the App A
# bearing), where the worst peak flux lies, and the eight mid-pole directions: with 36
# directions (10 deg steps) the table showed 1.182 instead of b_max = 1.18402 for the direct
# law and 0.9995 instead of 1 for the bias linearization at |f| = 1.
POWER_FLUX_DIRECTIONS = 48

NOTES = (
    "Eq. 9.25 as printed has 2 lambda_j inside the Hessian block; the derivative "
    "of eq. 9.23 is 2 (Q + sum lambda_j M_j), used here. Eq. 9.6 omits the factor "
    "1/2 of d(i'M i) = 2 i'M di; slew gains here include it (eq. 9.11 as printed is "
    "2x conservative, see magsus.actuators.electrical).",
    "The continuation replaces the Euler steps of App A.3/A.4 by a tangent "
    "predictor and Newton corrector with adaptive steps; constraint pick-ups and "
    "drops are located exactly (regula falsi) rather than detected after a step.",
)


def _benchmark_notes() -> list[str]:
    """The last run of benchmarks/bench_direct.py, if its results file exists."""
    bench = Path(__file__).resolve().parents[4] / "benchmarks" / "results" / "direct.json"
    if not bench.exists():
        return []
    try:
        b = json.loads(bench.read_text())
        return [
            f"Benchmark (benchmarks/bench_direct.py, last run): "
            f"{b['batch_evals_per_s']:.3g} evaluations/s in batch, "
            f"{b['single_call_us']:.2f} us per single call, "
            f"{b['speedup_single_vs_slsqp']:.0f}x faster than SLSQP per force "
            f"({b['scipy_slsqp_per_force_ms']:.2f} ms)."
        ]
    except (ValueError, KeyError):
        return []


def _summary(comps: list, o: unsaturated.Onset) -> str:
    """The section summary: what is computed, the tally and the one result not reproduced."""
    from magsus.report.model import tally

    n_ok, n_bad, _ = tally(comps)
    return (
        "Direct-optimal (minimum-power) current laws: KKT continuation of eq. 7.2 "
        "(1-dof example and the App A 8-pole bearing), saturation onset and hard flux "
        "limits in every stator section (section 9.4), smooth saturation with a "
        "nonlinear B-H curve (2-horseshoe example, section 9.3.1), and a real-time "
        f"look-up inverse. {n_ok} of {len(comps)} comparisons are within tolerance, "
        f"{n_bad} are not. Not reproduced: the first-saturation force printed in "
        f"section 9.2 ({pub.SEC_9_2_SATURATION_FORCE}, c = 0.25, full back iron). The "
        f"law followed exactly first saturates at |f| = {o.continuation.worst_force:.4f} "
        f"(independent SLSQP search {o.slsqp:.4f}; the App A.3 Euler program "
        f"{o.euler:.4f}). The printed value is instead the eq. 8.21 rule "
        f"(b_sat / b_max at |f| = 1)^2 = {o.rule:.4f} (b_max = "
        f"{o.peak_at_unit_force:.5f}). That rule is exact for bias linearization but not "
        "for the direct law: its bias is fixed, so its flux grows faster than sqrt(f) "
        "and the rule under-estimates the onset (see the notes)."
    )


def _quiet(msg: str) -> None:
    """No progress output."""


def report_section(figdir: Path, progress=None):
    """The "Power-optimal current laws" report section."""
    from magsus.report.model import Section

    say = progress or _quiet
    figdir = Path(figdir)
    setup = bearing_setup("sym8", 0.25, 1.0)
    say("direct: 1-dof example")
    out = unsaturated.one_dof(figdir)
    say("direct: 8-pole continuation")
    out.add(unsaturated.eight_pole(setup, figdir))
    say("direct: saturation onset (continuation and SLSQP)")
    on = unsaturated.onset(setup)
    out.add(
        Part(
            comparisons=unsaturated.onset_comparisons(setup, on),
            notes=[unsaturated.onset_note(on)],
            data={
                "saturation_onset": on.continuation.worst_force,
                "saturation_onset_slsqp": on.slsqp,
                "eq_8_21_rule": on.rule,
            },
        )
    )
    say("direct: hard saturation")
    out.add(saturated.hard_saturation(setup, figdir))
    say("direct: power and flux")
    out.add(saturated.power_flux(setup, POWER_FLUX_DIRECTIONS, figdir))
    say("direct: NSNS vs NNSS")
    out.tables.append(unsaturated.bias_choice_table(setup, on))
    say("direct: load capacity vs bias")
    out.add(unsaturated.capacity_vs_bias(setup, on, figdir))
    say("direct: 2-horseshoe smooth saturation")
    out.add(saturated.horseshoe(figdir))
    say("direct: look-up table")
    out.add(saturated.lookup_table(setup))
    out.notes += [*_benchmark_notes(), *NOTES]
    return Section(
        REPORT_TITLE,
        _summary(out.comparisons, on),
        tuple(out.comparisons),
        tuple(out.tables),
        tuple(out.figures),
        tuple(out.notes),
        out.data,
    )
