"""Fault-tolerance mode of ``magsus bearing`` (Meeker 1996 ch. 8.4-8.5, App. A.1, B.2).

Not a command of its own (leading underscore: the CLI does not register it). The
``magsus bearing`` command wires it in::

    from magsus.commands._faults import add_fault_arguments, run_faults, run_failed_map
    # or, with bearing.py's plug-in mechanism, a module bearing_faults.py containing
    # from magsus.commands._faults import BEARING_MODE

Usage (once wired)::

    magsus bearing --system sym8 --faults [--max-failed 3] [--json]
    magsus bearing --system sym8 --faults --failed 2,5 [--json]
    magsus bearing --system sym8 --faults --ring-free          # W with 1'W = 0 (App. B.2)

The work, its input checks and the JSON it prints are those of
:mod:`magsus.systems.radial_bearing.faults`; this module parses the options, calls it and
prints.
"""

from __future__ import annotations

import argparse
from typing import Any

__all__ = [
    "add_fault_arguments",
    "run_faults",
    "run_failed_map",
    "fault_handler",
    "BEARING_MODE",
    "fault_table",
    "failed_map_result",
]


def add_fault_arguments(p: argparse.ArgumentParser) -> None:
    """Add --faults, --max-failed, --ring-free, --iron-width, --fault-starts."""
    g = p.add_argument_group("fault tolerance (Meeker 1996 ch. 8.4-8.5, App. A)")
    g.add_argument(
        "--faults",
        action="store_true",
        help="load-capacity-optimal W for every failure map with up to "
        "--max-failed failed coils (or for the --failed map only)",
    )
    g.add_argument(
        "--max-failed",
        type=int,
        default=3,
        metavar="N",
        help="largest number of failed coils in the catalogue (default 3)",
    )
    g.add_argument(
        "--ring-free",
        action="store_true",
        help="restrict W to 1'W = 0: no flux in the decoupling ring (App. B.2)",
    )
    g.add_argument(
        "--iron-width",
        type=float,
        default=0.5,
        metavar="R",
        help="back-iron and journal width relative to the pole legs (default 0.5, App. A.1)",
    )
    g.add_argument(
        "--fault-starts",
        type=int,
        default=None,
        metavar="N",
        help="SLSQP starts polished per failure map (default 100 random "
        "Newton solutions + 20 analytic + inherited)",
    )
    g.add_argument(
        "--fault-workers",
        type=int,
        default=None,
        metavar="N",
        help="worker processes (default: all CPUs)",
    )


def _bearing(args: argparse.Namespace):
    """The bearing of --system with --iron-width (range-checked before the file is read)."""
    from magsus.systems.radial_bearing import RadialBearing, check_iron_width

    w = check_iron_width(getattr(args, "iron_width", 0.5))
    system = str(getattr(args, "system", "sym8") or "sym8")
    return RadialBearing.load(system, back_iron_width=w, journal_width=w)


def _options(args: argparse.Namespace):
    from magsus.systems.radial_bearing import search_options

    return search_options(
        getattr(args, "seed", 0),
        getattr(args, "ring_free", False),
        getattr(args, "fault_starts", None),
    )


def fault_table(args: argparse.Namespace, progress=None) -> dict[str, Any]:
    """The catalogue of --system up to --max-failed (JSON-ready)."""
    from magsus.systems.radial_bearing import check_workers
    from magsus.systems.radial_bearing import fault_table as table

    workers = check_workers(getattr(args, "fault_workers", None))
    k = getattr(args, "max_failed", 3)
    return table(
        _bearing(args),
        3 if k is None else int(k),
        _options(args),
        workers=workers,
        progress=progress,
        b_sat=getattr(args, "b_sat", None),
    )


def failed_map_result(args: argparse.Namespace) -> dict[str, Any]:
    """Optimal W for the one map given by --failed (1-based coils)."""
    from magsus.inverse.faults import parse_failed
    from magsus.systems.radial_bearing import check_fault_bearing, check_workers
    from magsus.systems.radial_bearing import failed_map_result as one_map
    from magsus.systems.radial_bearing.units import in_unit_form

    workers = check_workers(getattr(args, "fault_workers", None))
    bearing = _bearing(args)
    b_sat = getattr(args, "b_sat", None)
    check_fault_bearing(in_unit_form(bearing, b_sat, "the fault search")[0])
    active = parse_failed(getattr(args, "failed", "") or "", bearing.n)
    return one_map(bearing, active, _options(args), workers=workers, b_sat=b_sat)


def _pct(v: float | None) -> str:
    """A relative load capacity in %, or "-" when undefined (reference f_max = 0)."""
    return "-" if v is None else f"{v:.1f}"


def _print_table(d: dict[str, Any], console) -> None:
    from magsus.commands import Table

    t = Table(
        title=f"Fault tolerance of {d['system']} (Meeker 1996, App. A.1): "
        f"load-capacity-optimal W, up to {d['max_failed']} failed coils"
    )
    si = "scales" in d
    cols = (
        ["case", "coils on", "f_max", "relative %"]
        + (["load capacity N"] if si else [])
        + ["local optima", "residual", "ring 1'i"]
    )
    for c in cols:
        t.add_column(c, justify="right" if c != "coils on" else "left")
    # every unique map keeps its number (the App. A.1 order), solved or not
    solved = {c["active"]: c for c in d["fault_cases"]}
    for k, act in enumerate(dict.fromkeys(m["representative"] for m in d["maps"]), 1):
        c = solved.get(act)
        if c is None:
            t.add_row(str(k), act, "no W", *["-"] * (len(cols) - 3))
            continue
        t.add_row(
            str(k),
            c["active"],
            f"{c['f_max']:.6f}",
            _pct(c["relative_load_capacity"]),
            *([f"{c['load_capacity_N']:.5g}"] if si else []),
            str(c["n_local_optima"]),
            f"{c['residual']:.1e}",
            f"{c['ring_current']:.3f}",
        )
    console.print(t)
    if si:
        s = d["scales"]
        console.print(
            f"SI bearing solved in the non-dimensional form of App. A: force unit "
            f"a b_sat^2/mu0 = {s['force_N']:.5g} N, current unit g_o b_sat/(mu0 N) = "
            f"{s['current_A']:.5g} A, b_sat = {s['flux_T']:g} T"
        )
    nmaps = sum(1 for m in d["maps"] if m["linearizable"])
    worst = max((m["force_error"] for m in d["maps"] if m["linearizable"]), default=0.0)
    console.print(
        f"{len(d['maps'])} failure maps, {nmaps} linearized via symmetry "
        f"({len(d['symmetry'])} symmetry operations); worst force error "
        f"{worst:.1e}; {d['seconds']:.1f} s"
    )
    for bad in d["infeasible"]:
        console.print(f"cannot linearize {bad['active']}: {bad['reason']}")
    r = d["ring"]
    where = r["i_max_map"] or "zero in every map"
    console.print(
        f"decoupling ring (App. B.2): worst ring current 1'i = {r['i_max']:.3f} "
        f"({where}), without one-coil failures "
        f"{r['i_max_without_one_coil']:.3f}"
    )


def run_faults(args: argparse.Namespace, console) -> int:
    """Print the fault table (rich, with a progress bar) or, with --json, one JSON object."""
    from magsus.commands import progress_bar
    from magsus.results import to_json

    if getattr(args, "failed", ""):
        return run_failed_map(args, console)
    if getattr(args, "json", False):
        print(to_json(fault_table(args)))
        return 0
    with progress_bar(console, "unique failure maps") as progress:
        d = fault_table(args, progress)
    _print_table(d, console)
    return 0


def run_failed_map(args: argparse.Namespace, console) -> int:
    """One failure map (--failed 2,5): optimal W, f_max, relative capacity; --json or text."""
    from magsus.results import to_json

    d = failed_map_result(args)
    if getattr(args, "json", False):
        print(to_json(d))
        return 0
    from magsus.commands import Table

    c = d["fault_case"]
    console.print(
        f"[bold]{d['system']}[/bold], coils on {c['active']} (failed "
        f"{d['failed']}): f_max = {c['f_max']:.6f} "
        f"({_pct(c['relative_load_capacity'])} % of all coils on), "
        f"{c['n_local_optima']} local optima seen"
    )
    t = Table(title="load-capacity-optimal W (i_o = 1 optimal at f = f_max)")
    for col in ("coil", "bias", "ctrl x", "ctrl y"):
        t.add_column(col, justify="right")
    for j, row in enumerate(c["W"], 1):
        t.add_row(str(j), *[f"{v:.6f}" for v in row])
    console.print(t)
    console.print(
        f"residual max|W'M_jW - M_hat_j| = {c['residual']:.2e}; ring current "
        f"{c['ring_current']:.3f}; saturating: {', '.join(c['critical_sections'])}"
    )
    return 0


def fault_handler(args: argparse.Namespace, console) -> int | None:
    """Handler for bearing.py's plug-in mechanism: owns the invocation when --faults."""
    if not getattr(args, "faults", False):
        return None
    return run_faults(args, console)


BEARING_MODE = (add_fault_arguments, fault_handler)
