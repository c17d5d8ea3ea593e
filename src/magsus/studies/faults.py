"""Report section: fault-tolerant 8-pole bearing (Meeker 1996 ch. 8.4-8.6, App. A.1, B.2).

Everything shown is computed here: the load capacity of the two W printed in the
dissertation (App. A.2.5, App. B.2), the load-capacity-optimal W of the 11 unique failure maps
against the App. A.1 table, all 93 maps via symmetry, the maps with 4 failed coils against
Theorem 6.1, the ring-free W of App. B.2 and the decoupling ring, and the polar plots of load
capacity versus force direction with the active coils marked.

Length: one narrative (App. A.1 catalogue, the relative capacities, the ring current, W
versus position) over one catalogue solved once; its comparisons share that solution.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from magsus.reference import meeker1996 as pub

REPORT_ORDER = 30
REPORT_TITLE = "Fault tolerance (Meeker 1996, ch 8)"

# Published values (App. A.1, A.2.5, B.2) are in magsus.reference.meeker1996 (``pub``).


def report_options():
    """Search effort used by the report (the library defaults)."""
    from magsus.inverse.faults import SearchOptions

    return SearchOptions(seed=0)


#: Grid rings of the polar plots, a b_sat^2/mu0 (their values are in the legend title: radial
#: tick labels inside the panels sat on the curves).
RINGS = (0.25, 0.5, 0.75, 1.0)


def _polar_figure(model, catalogue, figdir: Path) -> str:
    """Load capacity versus force direction for the unique maps (App. A.1 polar plots).

    All panels share one radial scale, 0 to 1.1 x the largest load capacity of any case and
    direction, in a b_sat^2/mu0 (eq. A.3), so the panels compare by eye; the dashed circle is
    the case's f_max (its worst direction, eq. 8.23), the dotted one the intact f_max.
    """
    from magsus.inverse.faults import load_capacity_polar
    from magsus.plotting import new_figure, save

    curves = [load_capacity_polar(model, sol, 721) for sol in catalogue.unique]
    rmax = 1.1 * max(float(f.max()) for _, f in curves)
    ref = float(catalogue.reference_f_max)
    fig, axes = new_figure(3, 4, size=(13.0, 11.0), subplot_kw={"projection": "polar"})
    axes = np.ravel(axes)
    ang = np.deg2rad(np.asarray(model.angles_deg))
    circ = np.linspace(0, 2 * np.pi, 361)
    rings = [t for t in RINGS if t < rmax]
    for k, ax in enumerate(axes):
        if k >= len(catalogue.unique):
            ax.axis("off")
            continue
        sol = catalogue.unique[k]
        th, f = curves[k]
        ax.plot(th, f, lw=1.5, color="C0", label="load capacity |f|(direction)")
        ax.fill(th, f, alpha=0.15, color="C0")
        ax.plot(
            circ,
            np.full_like(circ, sol.f_max),
            ls="--",
            lw=1.0,
            color="C1",
            label="f_max of the case (worst direction)",
        )
        ax.plot(
            circ, np.full_like(circ, ref), ls=":", lw=0.9, color="0.4", label="f_max, all coils on"
        )
        on = np.array([c == "1" for c in sol.active])
        ax.plot(
            ang[on], np.full(on.sum(), 0.97 * rmax), "o", color="C3", ms=6, label="working coil"
        )
        ax.plot(
            ang[~on],
            np.full((~on).sum(), 0.97 * rmax),
            "x",
            color="k",
            ms=7,
            mew=2,
            label="failed coil",
        )
        ax.set_xticks(ang, [str(j + 1) for j in range(len(ang))], fontsize=8)
        for lab, a_on in zip(ax.get_xticklabels(), on):
            lab.set_color("C3" if a_on else "k")
        ax.set_rlim(0, rmax)
        ax.set_rticks(rings)
        ax.set_yticklabels([])  # ring values in the legend title: inside, they sat on curves
        ax.set_title(
            f"case {k + 1}: {sol.active}\nf_max = {sol.f_max:.4f} "
            f"({catalogue.relative(sol):.1f} %)",
            fontsize=9,
        )
    handles, labels = axes[1].get_legend_handles_labels()
    fig.legend(
        handles,
        labels,
        loc="outside lower center",
        ncols=5,
        fontsize=9,
        title="angular ticks: coil (pole) numbers, red = working; grid rings at |f| = "
        f"{', '.join(f'{t:g}' for t in rings)} a b_sat^2/mu0",
        title_fontsize=9,
    )
    fig.suptitle(
        "Load capacity |f| versus force direction, in a b_sat^2/mu0 (eq. A.3; same "
        "radial scale in every panel)\ncoil string: coils 1..8 from left, "
        "1 = working, 0 = failed; pole k at 22.5 + 45 (k - 1) deg",
        fontsize=11,
    )
    return save(fig, figdir / "faults_polar.png")


def _bar_figure(catalogue, figdir: Path) -> str:
    """Relative load capacity per case, App. A.1 against this search, with the gain
    (points) written above the cases where the search beats the dissertation."""
    from magsus.plotting import new_figure, save

    fig, ax = new_figure(size=(8.5, 4.2))
    x = np.arange(len(catalogue.unique))
    published = np.asarray(pub.APP_A_1_RELATIVE_LOAD_CAPACITY[: len(x)])
    ours = np.array([catalogue.relative(s) for s in catalogue.unique])
    ax.bar(x - 0.2, published, 0.4, label="Meeker (1996) App. A.1")
    ax.bar(x + 0.2, ours, 0.4, label="this search")
    for xi, (p_, o_) in enumerate(zip(published, ours)):
        if o_ - p_ >= 0.5:
            ax.annotate(
                f"+{o_ - p_:.1f}",
                (xi, max(p_, o_)),
                xytext=(0, 3),
                textcoords="offset points",
                ha="center",
                fontsize=8,
                color="C1",
            )
    ax.set_xticks(x, [f"{k + 1}\n{s.active}" for k, s in enumerate(catalogue.unique)], fontsize=7)
    ax.set_xlabel("failure case / coils on (coil 1 first; 1 = working, 0 = failed)")
    ax.set_ylabel("relative load capacity, % of all coils on")
    ax.set_ylim(0, 112)
    ax.legend(fontsize=8, loc="upper right")
    return save(fig, figdir / "faults_relative.png")


def search_options_text(opts) -> str:
    """The search effort of a :class:`~magsus.inverse.faults.SearchOptions` in words."""
    parts = [
        f"{opts.newton_starts} random Newton starts (eqs. 6.19-6.24)"
        + (" screened by load capacity" if opts.screen else ""),
        f"{opts.analytic_starts} members of the analytic families of section 8.1",
        f"{opts.polish} + {opts.polish_analytic} of them polished by SLSQP "
        f"(at most {opts.maxiter} iterations each)",
    ]
    if opts.use_inherited:
        parts.append(
            f"up to {opts.max_inherited} inherited starts from the maps with one more failed coil"
        )
    text = "Search per map: " + ", ".join(parts) + f"; random seed {opts.seed}"
    return text + ("; ring-free (1'W = 0)." if opts.ring_free else ".")


def short_outcome(reason: str) -> str:
    """A table-cell verdict for a map that cannot be linearized (the full text goes to the
    table note; never a sliced string).

    ``reason`` is the text after "cannot be linearized: " of the ``InfeasibleError`` of
    :func:`magsus.inverse.faults.optimize_W`.
    """
    import re

    m = re.match(r"(Theorem|Prop) ([\d.]+) fails", reason)
    if m:
        head = f"{'Thm' if m.group(1) == 'Theorem' else 'Prop'} {m.group(2)} fails"
        w = re.search(r"dimension w = (\d+) < k \+ w_hat = (\d+)", reason)
        if w:
            return f"{head}: w = {w.group(1)} < k + w_hat = {w.group(2)}"
        return f"{head} (see note)"
    if "unknowns for the 12" in reason:
        return "too few unknowns for eq. 6.11"
    if "active coil(s)" in reason:
        return "fewer than 3 active coils"
    return "not linearized (see note)"


def _fig_polar(model, catalogue, figdir: Path):
    """App. A.1 polar plots: load capacity versus force direction per unique failure map."""
    from magsus.report.model import Figure

    return Figure(
        _polar_figure(model, catalogue, figdir),
        "Load capacity |f| versus force direction (eq. 8.21 at the optimal bias), "
        "in a b_sat^2/mu0 (eq. A.3), for the 11 unique failure maps with the "
        "optimal W found here (cf. the polar plots of App. A.1). All panels share "
        "one radial scale (0 to 1.1 x the largest |f| of any case). Dashed circle: "
        "f_max of the case (its worst direction, eq. 8.23); dotted circle: f_max "
        "with all coils on. The angular ticks are the pole (coil) numbers, pole k "
        "at 22.5 + 45 (k - 1) deg; red dots: working coils, black crosses: failed "
        "coils. Coil string: coil 1 first, 1 = working, 0 = failed.",
    )


def _fig_relative(catalogue, figdir: Path):
    """App. A.1 table as bars: relative load capacity per case, published and ours."""
    from magsus.report.model import Figure

    return Figure(
        _bar_figure(catalogue, figdir),
        "Relative load capacity (% of all coils on), published (App. A.1) versus "
        "this search, per failure case; the numbers above the bars are the points "
        "by which the search beats the dissertation (0.5 or more).",
    )


@dataclass(frozen=True)
class _PrintedW:
    """Load capacity of the two W printed in the dissertation."""

    case11: Any
    """:func:`~magsus.inverse.capacity.load_capacity` of the App. A.2.5 W (case 11)."""
    case11_rule: float
    """The b of findw.c's own zeta search (Rule) for that W."""
    app_b: Any
    """Load capacity of the one-coil W of App. B.2."""


def _printed_w(model) -> _PrintedW:
    """App. A.2.5 and App. B.2: the load capacity of the printed W (eqs. 8.17-8.24)."""
    from magsus.inverse.capacity import load_capacity, rule_search

    lc_s = load_capacity(model.stator, pub.APP_A_2_5_W)
    _, br = rule_search(model.stator, pub.APP_A_2_5_W)
    return _PrintedW(lc_s, br, load_capacity(model.stator, pub.APP_B_2_W))


def _printed_w_comparisons(printed: _PrintedW) -> list:
    """App. A.2.5 and App. B.2: f_max of the printed W against the printed f_max."""
    from magsus.report.model import Comparison

    lc_s, br, lc_b = printed.case11, printed.case11_rule, printed.app_b
    return [
        Comparison(
            "f_max of the printed W of case 11 (App. A.2.5, eqs. 8.17-8.24)",
            round(lc_s.f_max, 6),
            pub.APP_A_2_5_F_MAX,
            "1e-4 abs",
            abs(lc_s.f_max - pub.APP_A_2_5_F_MAX) <= 1e-4,
            note=f"exact min over zeta; findw.c's own zeta search (Rule) gives {1 / br**2:.6f}",
        ),
        Comparison(
            "f_max of the printed one-coil W of App. B.2",
            round(lc_b.f_max, 6),
            pub.APP_B_2_F_MAX,
            "1e-4 abs",
            abs(lc_b.f_max - pub.APP_B_2_F_MAX) <= 1e-4,
            note="half-width back iron and journal (App. A.1)",
        ),
    ]


def _catalogue_comparisons(cat) -> list:
    """App. A.1: f_max with all coils on, the 11 unique cases and the 93 maps solved."""
    from magsus.report.model import Comparison

    comps = [
        Comparison(
            "f_max, all coils on (App. A.1.1)",
            round(cat.reference_f_max, 6),
            pub.APP_A_1_F_MAX_CASE1,
            "1e-4 abs",
            abs(cat.reference_f_max - pub.APP_A_1_F_MAX_CASE1) <= 1e-4,
        )
    ]
    for k, sol in enumerate(cat.unique):
        rel = cat.relative(sol)
        pubv = pub.APP_A_1_RELATIVE_LOAD_CAPACITY[k]
        comps.append(
            Comparison(
                f"relative load capacity, case {k + 1} ({sol.active})",
                round(rel, 1),
                pubv,
                ">= published - 0.5 points",
                rel >= pubv - 0.5,
                "%",
                note=(
                    f"beats the dissertation by {rel - pubv:.1f} points"
                    if rel - pubv >= 0.5
                    else ""
                ),
            )
        )
    maps_ok = sum(
        1
        for m in cat.maps
        if m["linearizable"]
        and m["residual"] < 1e-9
        and m["force_error"] < 1e-9
        and m["failed_rows_zero"]
    )
    comps.append(
        Comparison(
            "failure maps with 0-3 failed coils solved via symmetry",
            maps_ok,
            93,
            "all, residual and force error < 1e-9",
            maps_ok == 93,
        )
    )
    return comps


def _catalogue_table(model, cat):
    """App. A.1: the unique failure maps, published relative load capacity against ours."""
    from magsus.inverse.ring import ring_current
    from magsus.report.model import Table

    rows = []
    for k, sol in enumerate(cat.unique):
        rel = cat.relative(sol)
        pubv = pub.APP_A_1_RELATIVE_LOAD_CAPACITY[k]
        rows.append(
            (
                k + 1,
                sol.active,
                pubv,
                round(rel, 1),
                round(rel - pubv, 1) + 0.0,
                round(sol.f_max, 6),
                sol.n_local_optima,
                sol.best_origin,
                f"{sol.residual:.1e}",
                round(ring_current(model.stator, sol.W), 3),
                ", ".join(sol.critical_sections[:3]),
            )
        )
    return Table(
        "Unique failure maps of the 8-pole bearing (App. A.1) - published versus ours",
        (
            "case",
            "coils on",
            "published %",
            "ours %",
            "difference",
            "ours f_max",
            "local optima seen",
            "best start",
            "residual",
            "ring current 1'i",
            "saturating sections",
        ),
        tuple(rows),
        note="Coil string: coil 1 first, 1 = working, 0 = failed. Relative load "
        "capacity in % of case 1. " + search_options_text(cat.options),
    )


def _four_failures(model, cat) -> tuple[list, list]:
    """Beyond App. A.1: each unique map with 4 failed coils, linearized or the failing
    condition (Theorem 6.1); rows and the full reasons."""
    from magsus.errors import InfeasibleError
    from magsus.inverse.faults import SearchOptions, optimize_W, unique_failure_maps

    four, four_reasons = [], []
    for u in unique_failure_maps(8, 4, model.symmetry):
        if u.n_failed != 4:
            continue
        try:
            s = optimize_W(
                model,
                u.active,
                SearchOptions(newton_starts=300, polish=12, analytic_starts=100, polish_analytic=4),
            )
            four.append(
                (
                    u.string,
                    len(u.orbit),
                    f"{s.f_max:.4f}",
                    f"{100 * s.f_max / cat.reference_f_max:.1f}",
                    "linearized",
                )
            )
        except InfeasibleError as exc:
            msg = str(exc).split(": ", 1)[-1]
            four.append((u.string, len(u.orbit), "-", "-", short_outcome(msg)))
            four_reasons.append(f"{u.string}: {msg}")
    return four, four_reasons


def _four_failures_table(four: list, four_reasons: list):
    """Beyond App. A.1: the maps with 4 failed coils against Theorem 6.1."""
    from magsus.report.model import Table

    return Table(
        "Maps with 4 failed coils (not in the dissertation)",
        ("coils on", "maps", "f_max", "relative %", "outcome / failing condition"),
        tuple(four),
        note=(
            "Coil string: coil 1 first, 1 = working, 0 = failed; maps = size of the "
            "symmetry orbit. Full reasons: " + "; ".join(four_reasons)
            if four_reasons
            else ""
        ),
    )


def _ring_free_comparison(rf):
    """App. B.2: a ring-free W for one failed coil at least as good as the printed one."""
    from magsus.report.model import Comparison

    return Comparison(
        "ring-free W for one failed coil (App. B.2), f_max",
        round(rf.f_max, 6),
        pub.APP_B_2_F_MAX,
        ">= published",
        rf.f_max >= pub.APP_B_2_F_MAX - 1e-6,
        note="ours has 1'W = 0 in all three columns; the printed W only in its bias column",
    )


@dataclass(frozen=True)
class _RingCurrents:
    """Eq. B.18 over the catalogue: the worst ring current with and without the one-coil
    maps (and where), and the least ring current per case among W of the same f_max."""

    worst: float
    worst_map: str
    worst_without_one_coil: float
    worst_without_one_coil_map: str
    least_per_case: dict


def _ring_currents(model, cat, say) -> _RingCurrents:
    """App. B.2, eq. B.18: ring currents of the catalogue's W and the least possible."""
    from magsus.inverse.faults import minimize_ring_current
    from magsus.inverse.ring import catalogue_ring_current, ring_current

    pairs = [(m["active"], np.array(m["W"])) for m in cat.maps if m["linearizable"]]
    i_all, w_all = catalogue_ring_current(model.stator, pairs)
    i_no1, w_no1 = catalogue_ring_current(model.stator, pairs, exclude_failed=(1,))
    say("least ring current among the optimal W")
    i_min = {}
    for sol in cat.unique:
        if sol.active.count("0") >= 1:
            i_min[sol.active] = ring_current(model.stator, minimize_ring_current(model, sol).W)
    return _RingCurrents(i_all, w_all, i_no1, w_no1, i_min)


def _ring_comparisons(rc: _RingCurrents) -> list:
    """App. B.2, eq. B.18: the worst ring current 7.7 (one-coil map) and the 4.4 without."""
    from magsus.report.model import Comparison

    i_min_no1 = max(v for k, v in rc.least_per_case.items() if k.count("0") >= 2)
    one_coil = rc.worst_map.count("0") == 1
    return [
        Comparison(
            "worst ring current 1'i over the catalogue (eq. B.18)",
            round(rc.worst, 2),
            pub.APP_B_2_RING_I_MAX_ALL,
            "0.05 abs, one-coil map",
            abs(rc.worst - pub.APP_B_2_RING_I_MAX_ALL) <= 0.05 and one_coil,
            note=f"reached at map {rc.worst_map} (one failed coil, as App. B.2 says)",
        ),
        Comparison(
            "worst ring current without the one-coil maps (eq. B.18)",
            round(rc.worst_without_one_coil, 2),
            pub.APP_B_2_RING_I_MAX_WITHOUT_ONE_COIL,
            "not comparable",
            None,
            note=f"at map {rc.worst_without_one_coil_map}; the ring current "
            "depends on which W is "
            "taken and our W differ where we beat the dissertation "
            "(cases 3-6); its W are not printed. Minimising the "
            "ring current over W with the same f_max (1e-6) gives "
            f"{i_min_no1:.2f}",
        ),
    ]


def _ring_table(ring):
    """App. B.2, eqs. B.12-B.22: the decoupling ring for the worst ring current."""
    from magsus.report.model import Table

    return Table(
        "Decoupling ring (App. B.2, eqs. B.12-B.22) for g_p = g_o and the worst case",
        ("i_max", "N_p/N", "a_p/a", "l_p (a mu0 N^2/g_o)"),
        ((round(ring.i_max, 3), round(ring.turns_ratio, 4), round(ring.area_ratio, 3), ring.l_p),),
    )


def _summary(comps: list, cat) -> str:
    """The section summary: the method, the tally and the cases beaten."""
    from magsus.report.model import tally

    beaten = [
        (k + 1, cat.relative(s) - pub.APP_A_1_RELATIVE_LOAD_CAPACITY[k])
        for k, s in enumerate(cat.unique)
        if cat.relative(s) - pub.APP_A_1_RELATIVE_LOAD_CAPACITY[k] >= 0.5
    ]
    beaten_text = ", ".join(f"case {k} by {d:.1f} points" for k, d in beaten) if beaten else "none"
    n_ok, n_bad, n_na = tally(comps)
    n_checked = n_ok + n_bad
    return (
        "Load capacity of a bias linearization W is evaluated exactly as findw.c's GetMaxB "
        "(worst force direction in closed form) with an exact minimum over the bias ratio; "
        "the printed W of App. A.2.5 and App. B.2 reproduce their f_max. The optimal W per "
        "failure map comes from an epigraph SLSQP (maximise t with every |b| <= 1/t) started "
        "from random Newton solutions, the analytic families of section 8.1 and the "
        "solutions of maps with one more failed coil. The 11 unique maps cover all 93 maps "
        f"with 0-3 failures by the 16 symmetries. Comparisons: {n_ok} within tolerance, "
        f"{n_checked - n_ok} outside, {n_na} not comparable. The search beats the "
        f"dissertation (by 0.5 points or more) in {beaten_text}; the other cases match it "
        "to within 0.5 points."
    )


def _notes(printed: _PrintedW, rf, pc) -> tuple[str, ...]:
    """Units, what the printed case-11 f_max is, App. B.2's ring flux, eq. B.18 and the
    position correction of case 11 (eqs. 8.28-8.30)."""
    return (
        "f_max is in units of a b_sat^2/mu0 (eq. A.3); W is normalized as findw.c prints it, "
        "so the optimal bias current at the saturation load f_max is i_o = 1.",
        "The printed case-11 f_max 0.290706 is what findw.c's Rule search gives; the exact "
        f"minimum over zeta for the same W is {printed.case11.f_max:.6f}.",
        "App. B.2 says its one-coil W has no (1..1) component: only its bias column sums to "
        "zero; its control columns sum to 0.122 and -0.294, so the ring carries control flux. "
        f"The ring-free W found here has 1'W = 0 in every column and f_max = {rf.f_max:.4f}.",
        "The ring current (eq. B.18) is max over Theta of 1'i at the saturation load with "
        "the optimal bias. The worst case 7.7 on a one-coil map is reproduced; without "
        "those maps the worst of our W is in a case where our W differs from (beats) the "
        "dissertation's, so the published 4.4 is not comparable.",
        f"Position correction (eqs. 8.28-8.30) for case 11: |dW/dx| = "
        f"{np.linalg.norm(pc.dW[0]):.3f}, |dW/dy| = {np.linalg.norm(pc.dW[1]):.3f} "
        f"(min-norm, residual {pc.residual:.1e}).",
    )


def _quiet(msg: str) -> None:
    """No progress output."""


def report_section(figdir: Path, progress=None):
    """The "Fault tolerance" report section (about 10-30 s on 2 cores)."""
    return build_section(figdir, progress)


def build_section(figdir: Path, progress=None, catalogue=None):
    """The section; ``catalogue`` (a :class:`~magsus.inverse.faults.FaultCatalogue` of the
    App. A bearing for 0-3 failures) may be passed in to avoid solving it again."""
    from magsus.inverse.faults import (
        SearchOptions,
        optimize_W,
        position_correction,
        solve_catalogue,
    )
    from magsus.inverse.ring import ring_design
    from magsus.report.model import Section
    from magsus.systems.radial_bearing import sym8_model

    say = progress or _quiet
    figdir = Path(figdir)
    model = sym8_model(0.5, 0.5)
    printed = _printed_w(model)
    comps = _printed_w_comparisons(printed)
    say("fault catalogue: 93 failure maps, 11 unique")
    cat = catalogue if catalogue is not None else solve_catalogue(model, 3, report_options())
    comps += _catalogue_comparisons(cat)
    tables = [_catalogue_table(model, cat)]
    say("fault maps with 4 failed coils vs Theorem 6.1")
    four, four_reasons = _four_failures(model, cat)
    tables.append(_four_failures_table(four, four_reasons))
    say("ring-free W (App. B.2)")
    rf = optimize_W(model, "01111111", SearchOptions(ring_free=True, seed=0))
    comps.append(_ring_free_comparison(rf))
    rc = _ring_currents(model, cat, say)
    comps += _ring_comparisons(rc)
    ring = ring_design(max(rc.worst, 1e-9), 1.0, 8)
    tables.append(_ring_table(ring))
    pc = position_correction(model, cat.solution("01011011").W)
    say("fault figures")
    figs = (_fig_polar(model, cat, figdir), _fig_relative(cat, figdir))
    data = {
        "catalogue": {
            "unique": [
                dict(s.to_dict(), relative_load_capacity=cat.relative(s)) for s in cat.unique
            ],
            "reference_f_max": cat.reference_f_max,
            "seconds": cat.seconds,
        },
        "ring_free_case2": rf.to_dict(),
        "ring": ring.to_dict(),
        "ring_current_all": rc.worst,
        "ring_current_without_one_coil": rc.worst_without_one_coil,
        "least_ring_current_per_case": rc.least_per_case,
        "four_failures": [list(r) for r in four],
        "published_W_f_max": {"case11": printed.case11.f_max, "appB": printed.app_b.f_max},
    }
    return Section(
        REPORT_TITLE,
        _summary(comps, cat),
        tuple(comps),
        tuple(tables),
        figs,
        _notes(printed, rf, pc),
        data,
    )
