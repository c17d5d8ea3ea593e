"""Study: open-loop characteristics of the planar-array Large-Gap Magnetic Suspension System
(Groom & Britcher 1992, NASA TP-3229) for the 5-, 6-, 7- and 8-coil arrays.

For each configuration and each source of per-coil coefficients (the printed OPERA tables,
or the coil field engine from the geometry) it computes the equilibrium currents, the
minimum-infinity-norm alternative, the uncontrolled fields, the modes of the linearized
model, controllability/observability, the B_x-null problem and the yaw sweep, and sets the
numbers beside the published ones.

:func:`report_section` assembles the Section from the parts: ``published`` (the TP-3229
values arranged for the report, the cached analyses), ``comparisons``, ``coefficients``
(Tables A2-A5), ``tables`` and ``figures``. The computation itself (analysis, yaw sweep,
modes followed along it) is :mod:`magsus.systems.planar_array`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from magsus.studies.lgmss import comparisons as cmp
from magsus.studies.lgmss import figures as fig
from magsus.studies.lgmss import tables as tab
from magsus.studies.lgmss.coefficients import (
    coefficient_ratios,
    coefficient_summary_comparison,
    coefficient_table,
)
from magsus.studies.lgmss.published import CONFIGS, PUBLISHED, REPAIR_NOTES, run_configuration

__all__ = [
    "CONFIGS",
    "PUBLISHED",
    "REPORT_ORDER",
    "REPORT_TITLE",
    "report_section",
    "run_configuration",
]

REPORT_ORDER = 10
REPORT_TITLE = "Planar-array suspension (NASA TP-3229)"


def _configuration_data(n: int, sweeps: dict, tracked: dict) -> dict:
    """The results.json entry of the n-coil array: both analyses and the yaw summary."""
    return {
        "published": run_configuration(n, "published").to_dict(),
        "geometry": run_configuration(n, "geometry").to_dict(),
        "yaw": {
            k: {
                "current_sum_max": float(np.max(np.abs(v.current_sum))),
                "sinusoid_residual": v.sinusoid_residual.tolist(),
                "amplitude": v.amplitude.tolist(),
                "mode_spread": dict(zip(tracked[k].labels, tracked[k].spread().tolist())),
            }
            for k, v in sweeps.items()
        },
    }


def _summary(comps: list) -> str:
    """The section summary: what is computed, the tally and the main findings."""
    ok = sum(1 for c in comps if c.ok)
    above = 100 * (np.mean(coefficient_ratios()[0]) - 1)
    return (
        "A permanent-magnet core (Table A1) levitated 0.9144 m above planar arrays of 5-8 "
        "air-core electromagnets (Tables A2-A5). Equilibrium currents (eqs 50-54), "
        "uncontrolled fields (Tables 2, 5, 7, 9), the linearized model (eqs 40, 49), its "
        "modes (Tables 1, 3, 4, 6, 8, 10), controllability/observability, the B_x-null "
        "problem (eqs 61, 63, 65) and the yaw sweep (eqs 55-58) are computed from the printed "
        "coefficient tables and, independently, from the coil geometry with the magsus field "
        f"engine. {ok} of {len(comps)} comparisons are within tolerance. The field engine's "
        f"coefficients are on average {above:.1f} % above OPERA's, so its currents are about "
        "as much lower and its eigenvalues within 2 %. Every configuration is controllable "
        "from the coil currents and observable from the positions; the highest modes are the "
        "compass-needle modes caused by the uncontrolled B_x, and B_x cannot be controlled "
        "independently with these arrays (rank 5)."
    )


def _quiet(msg: str) -> None:
    """No progress output."""


def report_section(figdir: Path, progress=None):
    """The planar-array suspension section of ``magsus report``."""
    from magsus.report.model import Section

    say = progress or _quiet
    comps, figures, coef_tables, yaw_rows, yaw_modes, configs = [], [], [], [], {}, {}
    for n in CONFIGS:
        say(f"planar array: {n}-coil configuration")
        comps += (
            cmp.equilibrium_comparisons(n)
            + cmp.uncontrolled_comparisons(n)
            + cmp.bx_null_comparisons(n)
            + cmp.controllability_comparisons(n)
        )
        coef_tables.append(coefficient_table(n))
        say(f"planar array: {n}-coil yaw sweep")
        sweeps, tracked = tab.yaw_sweeps(n)
        yaw_rows += tab.yaw_rows(n, sweeps, tracked)
        yaw_modes[n] = tracked["published"]
        figures += [fig.yaw_currents(n, sweeps, figdir), fig.mode_shapes(n, figdir)]
        configs[CONFIGS[n]] = _configuration_data(n, sweeps, tracked)
    say("planar array: modes")
    comps += cmp.eigenvalue_comparisons() + cmp.eigenvector_comparisons()
    figures.append(fig.yaw_modes(yaw_modes, figdir))
    tables = [
        tab.equilibrium_table(),
        tab.inf_norm_table(),
        tab.bx_null_table(),
        tab.yaw_table(yaw_rows),
        *coef_tables,
    ]
    comps.append(coefficient_summary_comparison())
    data = {
        "configurations": configs,
        "coefficient_ratio_mean": float(np.mean(coefficient_ratios()[0])),
    }
    return Section(
        REPORT_TITLE,
        summary=_summary(comps),
        comparisons=tuple(comps),
        tables=tuple(tables),
        figures=tuple(figures),
        notes=REPAIR_NOTES,
        data=data,
    )
