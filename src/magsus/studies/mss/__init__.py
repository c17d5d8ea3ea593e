"""Report section: the Magnetic Stereotaxis System (Meeker 1996, ch 10).

Tables 10.3-10.5 (no, limited and unlimited skid) recomputed from the Table 10.1 coil
geometry with the coil field engine, beside the published values (:mod:`.comparisons`);
figures in the style of Figures 10.3 and 10.4 (current norm versus skid angles), direction
maps at a point and workspace slices of the current norm and worst coil current per newton
for each skid mode, with the singular set of the no-skid problem marked (:mod:`.figures`).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from magsus.reference.meeker1996 import TABLE_10_2_POINTS_CM
from magsus.studies.mss.comparisons import MODES, _comparisons, _tables
from magsus.studies.mss.figures import (
    _fig_10_3,
    _fig_10_4,
    _fig_directions,
    _fig_helmets,
    _figs_workspace,
    _helmet_table,
)

REPORT_ORDER = 40
REPORT_TITLE = "Magnetic stereotaxis (Meeker 1996, ch 10)"


def _direction_stats(dm) -> dict[str, Any]:
    """Per skid mode: median, finite fraction and largest finite current norm of the
    direction map."""
    out: dict[str, Any] = {}
    for m in MODES:
        v = dm.norm[m]
        out[m] = {
            "median": float(np.median(v)),
            "finite_fraction": float(np.mean(np.isfinite(v))),
            "max_finite": float(np.max(v[np.isfinite(v)])),
        }
    return out


def _summary(comps: list) -> str:
    """The section summary: what is computed, the conventions and the tally."""
    from magsus.report.model import tally

    n_fail = tally(comps)[1]
    return (
        "Coil currents per newton that pull the MSS seed (0.016 A m^2) with no skid "
        "(eqs 10.5-10.16), limited skid (eqs 10.17-10.24) and unlimited skid (eqs 10.1-10.4), "
        "recomputed from the Table 10.1 geometry with the coil field engine. Conventions: coil "
        "order -X +X -Y +Y -Z +Z; positive current makes the field at the centre point from the "
        "coil towards the centre; coil faces 45.69/29.38 cm apart are the inner faces; "
        "currents per turn; alpha in T/N with b = -alpha f_d; physical current "
        "i = iota |B iota|/gamma (eq 4.13 corrected). "
        f"{len(comps) - n_fail} of {len(comps)} comparisons within tolerance."
    )


NOTES = (
    "Example 1.1 is nearly singular (sigma_min/sigma_max = 6.5e-3 on the row-scaled G): "
    "its -Y current is 4.4 % "
    "above the printed value (3 % asked); rounding of the printed test point alone moves "
    "it by up to 8 %.",
    "Example 1.6: the printed direction lies within 6e-5 (relative singular value) of the "
    "singular set; with the rank tolerance 1e-4 it is treated as rank 5 and eq 10.15 gives "
    "alpha = -4.16 T/N: no properly aligned solution, as in the text.",
    "Table 10.4: our search over the whole 20-degree cone finds cheaper orientations than "
    "the published ones, notably 2.2 (29 %) and 2.4 (25 %).",
    "Table 10.5: four small entries (3.3 -X and +Y, 3.4 +Y, 3.6 -Z) differ by 2.0-2.9 %; all "
    "are within 2 % of the largest current of their row. Row 3.2 +Z printed 2290 is a "
    "print error for ~290 (the printed vector does not produce the force).",
    "Other readings of Table 10.1 were tried and each fits worse than the printed one "
    "(largest Table 10.3 / 10.5 current error): face gap between coil centres (1054 % / "
    "89 %) or outer faces (677 % / 198 %); one filament loop at the mean radius (36 % / "
    "6.2 %), a current sheet (20 % / 8.7 %) or a flat disc (32 % / 15 %) instead of the "
    "thick winding; turns rounded to whole layers of a 207.2 turns/cm^2 winding (2.4-3.6 % "
    "/ 2.3-6.2 %). A free least-squares fit of three global parameters (X/Y coils 2.3 mm "
    "closer, 1.7 % fewer X/Y and 0.8 % fewer Z turns) would bring every entry within "
    "tolerance and the 1.5 alpha to 0.855, which points to a slightly different field model "
    "in the original, but no reading of the table gives it, so it is not adopted.",
    "Unlimited skid: currents are defined up to the sign of the whole vector (-i gives the "
    "same force with the seed turned over, skid angle 180 deg minus); we return the sign "
    "with skid <= 90 deg and compare with the published sign.",
)
"""The repairs and readings of ch 10 the section states."""


def _helmet_note(helmets) -> str:
    """Ch 11 (more coils remove the symmetry singularities): six against eight coils."""
    return (
        f"Beyond the text (ch 11: more coils would remove the symmetry singularities): over "
        f"the same {helmets[0].samples} random cases the six-coil MSS has no aligned no-skid "
        f"solution in {100 * helmets[0].no_aligned_fraction:.1f} % and is ill-conditioned "
        f"(sigma ratio < 1e-3) in {100 * helmets[0].ill_conditioned_fraction:.1f} %; the "
        f"eight-coil corner helmet in {100 * helmets[1].no_aligned_fraction:.1f} % and "
        f"{100 * helmets[1].ill_conditioned_fraction:.1f} %. Its 99th-percentile no-skid "
        f"current is {helmets[0].no_skid_norm_pct[2] / helmets[1].no_skid_norm_pct[2]:.1f}x "
        f"lower, its median {helmets[1].no_skid_norm_pct[0] / helmets[0].no_skid_norm_pct[0]:.1f}x "
        "higher (coils 32 cm out against 16.6-26.4 cm). Symmetric helmets keep symmetry "
        "singularities: example 1.5's plane is a mirror plane of both, where G is rank 5 and "
        "eqs 10.15-10.16 realign."
    )


def _quiet(msg: str) -> None:
    """No progress output."""


def report_section(figdir: Path, progress: Callable[[str], None] | None = None):
    """The Magnetic stereotaxis section of ``magsus report``."""
    from magsus.inverse import skid as st
    from magsus.report import Section
    from magsus.systems import stereotaxis as mw

    say = progress or _quiet
    figdir = Path(figdir)
    system = mw.load_mss()
    say("MSS: Tables 10.3-10.5")
    data = mw.table_data(system)
    comps = _comparisons(data)
    tables = _tables(data)
    say("MSS: skid-angle maps (Figures 10.3, 10.4)")
    figs = [_fig_10_3(system, figdir), _fig_10_4(system, data, figdir)]
    say("MSS: direction maps")
    dm = mw.direction_map(TABLE_10_2_POINTS_CM[1], system, ntheta=31, nphi=60, n_starts=16)
    figs.append(_fig_directions(dm, figdir))
    say("MSS: workspace slices")
    slices = [
        mw.workspace_slice("z", 0.0, n=9, system=system, n_starts=6),
        mw.workspace_slice("y", 0.0, n=9, system=system, n_starts=6),
    ]
    figs += _figs_workspace(slices, figdir)
    say("MSS: six- and eight-coil helmets over the operating region")
    helmets = [
        mw.helmet_statistics(mw.load_mss(name), samples=4000, unlimited_samples=400)
        for name in ("mss", "mss-corners")
    ]
    tables.append(_helmet_table(helmets))
    figs.append(_fig_helmets(helmets, figdir))
    return Section(
        title=REPORT_TITLE,
        summary=_summary(comps),
        comparisons=tuple(comps),
        tables=tuple(tables),
        figures=tuple(figs),
        notes=(*NOTES, _helmet_note(helmets)),
        data={
            "tables": data["tables"],
            "direction_map_stats": _direction_stats(dm),
            "helmets": [
                {
                    k: v
                    for k, v in h.to_dict().items()
                    if k not in ("no_skid_norms", "unlimited_norms")
                }
                for h in helmets
            ],
            "rank_rtol": st.DEFAULT_RANK_RTOL,
        },
    )
