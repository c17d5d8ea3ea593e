"""Rotor on attractive magnetic bearings (Hebbale & Taylor): the report section "Rotor
dynamics".

:func:`magsus.systems.rotor.analyze` runs one system (single, two or four magnets) with either
our zero-speed pole placement or the published gains (what ``magsus rotor`` prints).
:func:`report_section` reproduces the paper's numbers and figures beside the published ones,
part by part: ``single_magnet`` (eq 16, Table 1, Fig. 2), ``eddy_currents`` (App. B, Figs
B.2-B.3), ``two_magnets`` (Table 2, Figs 4-7, the sensitivity table) and ``four_magnets``
(Figs 9-12); ``common`` holds what they share.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from magsus.reference import hebbale_taylor as pub
from magsus.studies.parts import Part
from magsus.studies.rotor import eddy_currents, four_magnets, single_magnet, two_magnets
from magsus.systems.rotor.models import Bearing
from magsus.systems.rotor.schema import load_rotor_system

REPORT_ORDER = 50
REPORT_TITLE = "Rotor dynamics (Hebbale & Taylor)"

MODELLING_NOTE = (
    "Modelling choices left open by the text (pinned in tests, see docs/rotor.md):"
    " gap of each magnet Delta - cos(theta) (e . r); App.-B force with B0 from "
    "eq A.3 at the magnet's gap, Maxwell stress wrapped on the shaft; Delta from "
    "the zero-speed App.-B balance; controller designed on the App.-A "
    "linearisation at zero speed (as the paper); two-magnet input direction "
    "(3, 1) (the ratio of Table 2's rows); four-magnet x axis mirror-symmetric "
    "modal placement (no single direction places all four poles)."
)


def _not_reproduced(two: two_magnets.TwoMagnets, four: four_magnets.FourMagnets) -> list[str]:
    """The published results not reproduced (two-magnet Hopf and outlying points, the
    four-magnet Hopf), each with the reason, computed."""
    h2, best, outer = two.hopf, two.audit.readings[0], two.outer
    hopf4, fold4 = four.centre_hopf, four.centre_folds
    miss = []
    if h2 is not None:
        miss.append(
            f"the two-magnet Hopf speed, {h2.p:.0f} rpm against the published "
            f"{pub.TWO_HOPF_RPM:.0f} rpm ({100 * (h2.p / pub.TWO_HOPF_RPM - 1):+.0f} "
            "%), because the printed Table-2 "
            f"gains do not place the stated poles (best reading: distance "
            f"{best.distance:.0f} 1/s, trace {best.trace:.0f} against "
            f"{two.audit.design_trace:.0f} 1/s), so the published controller cannot "
            "be recovered and ours is a different one with the same poles"
        )
    else:
        miss.append(
            f"the two-magnet Hopf speed (published {pub.TWO_HOPF_RPM:.0f} rpm): our "
            "design has none before the fold"
        )
    miss.append(
        f"the two-magnet outlying equilibria, +{outer[-1] * 1e3:.2f} / "
        f"{outer[0] * 1e3:.2f} mm against +{pub.TWO_OUTER_EQUILIBRIA[0] * 1e3:.2f} / "
        f"{pub.TWO_OUTER_EQUILIBRIA[1] * 1e3:.2f} mm, which depend on that "
        "controller"
    )
    if hopf4:
        miss.append(
            f"the four-magnet Hopf of the centre, {hopf4[0].p:.0f} rpm "
            f"({hopf4[0].criticality}) against {pub.FOUR_HOPF_RPM:.0f} rpm "
            f"({pub.FOUR_HOPF_KIND})"
        )
    else:
        miss.append(
            "the four-magnet Hopf of the centre: with our mirror-symmetric x design "
            "the centre has no Hopf point; it folds (coalesces with an outlying "
            f"point) at {fold4[0]:.0f} rpm"
            if fold4
            else "the four-magnet Hopf of the centre: none found below 30000 rpm"
        )
        miss[-1] += (
            f" against the published {pub.FOUR_HOPF_KIND} Hopf at "
            f"{pub.FOUR_HOPF_RPM:.0f} rpm and a coalescence of points 3 and 9 near "
            f"{pub.FOUR_COALESCENCE_RPM:.0f} rpm (the x-axis design decides, see the "
            "table; Table 3's x gains are uncontrollable as printed)"
        )
    return miss


def _summary(comps: list, miss: list[str], truncation_25: float, conv_row) -> str:
    """The section summary: the model, the tally, what is not reproduced and why."""
    from magsus.report.model import tally

    n_ok, n_bad, n_na = tally(comps)
    return (
        "A conducting, permeable rotor on 1, 2 and 4 attractive electromagnets with "
        "voltage-mode state feedback: magnetic-circuit electromagnet (App. A), eddy-current "
        "lift and drag from the travelling-wave field solution (App. B), zero-speed pole "
        "placement, equilibria continued in speed through folds, Hopf points with their first "
        "Lyapunov coefficient, transients and the domain of convergence. "
        f"{n_ok} comparisons within tolerance, {n_bad} outside, {n_na} not comparable "
        "(no published value or not a reproduction). Not reproduced: " + "; ".join(miss) + ". "
        f"All App.-B numbers use the paper's 25 harmonics, which carry a "
        f"{100 * truncation_25:+.1f} % truncation error in the lift"
        + (
            f" (converged series: Delta {conv_row[1]} mm, Hopf {conv_row[2]} rpm)"
            if conv_row is not None and conv_row[2] is not None
            else ""
        )
        + "."
    )


def report_section(figdir: Path, progress) -> Any:
    """The "Rotor dynamics" section: numbers beside the published ones and Figs 2, 4-7,
    9-12, B.2-B.3 (runtime measured and printed in the section notes; 20-35 s with
    2 workers)."""
    from magsus.report import Section

    t_start = time.perf_counter()
    progress("rotor: single magnet")
    single = single_magnet.part(figdir)
    progress("rotor: eddy currents")
    s2 = load_rotor_system("two-magnet")
    plant2 = Bearing.from_system(s2)
    eddy, conv = eddy_currents.part(plant2, figdir)
    progress("rotor: two magnets")
    two, t2, rows2 = two_magnets.part(s2, plant2, figdir, progress)
    progress("rotor: four magnets")
    four, t4 = four_magnets.part(figdir, progress)
    out = Part.join(single, eddy, two, four)
    summary = _summary(
        out.comparisons,
        _not_reproduced(t2, t4),
        conv.truncation[25],
        two_magnets.converged_row(rows2),
    )
    out.data["runtime_s"] = time.perf_counter() - t_start
    notes = (
        MODELLING_NOTE,
        f"Runtime of this section in this build: {out.data['runtime_s']:.1f} s.",
    )
    return Section(
        REPORT_TITLE,
        summary,
        tuple(out.comparisons),
        tuple(out.tables),
        tuple(out.figures),
        notes,
        out.data,
    )
