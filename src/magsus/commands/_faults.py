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

Input checks: the bearing must be in the non-dimensional form of App. A (units =
"nondimensional", gap = turns = 1, largest pole area 1; :func:`check_fault_form`), have at most
:data:`MAX_FAULT_POLES` poles and at most :data:`MAX_FAULT_MAPS` failure maps;
``--iron-width`` within :data:`IRON_WIDTH_RANGE`; ``--fault-workers`` at most the CPUs
available. Without a solution for the intact bearing there is no reference f_max and the
table is refused (never a stand-in reference).

JSON of the table: ``{"system", "max_failed", "reference_f_max", "fault_cases": [{"active",
"f_max", "relative_load_capacity", "W", "residual", ...}], "maps": [...], "infeasible",
"ring"}``; of one map: the same keys for one case under ``"fault_case"``.
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

__all__ = ["add_fault_arguments", "run_faults", "run_failed_map", "fault_handler",
           "BEARING_MODE", "fault_table", "failed_map_result"]


def add_fault_arguments(p: argparse.ArgumentParser) -> None:
    """Add --faults, --max-failed, --ring-free, --iron-width, --fault-starts."""
    g = p.add_argument_group("fault tolerance (Meeker 1996 ch. 8.4-8.5, App. A)")
    g.add_argument("--faults", action="store_true",
                   help="load-capacity-optimal W for every failure map with up to "
                   "--max-failed failed coils (or for the --failed map only)")
    g.add_argument("--max-failed", type=int, default=3, metavar="N",
                   help="largest number of failed coils in the catalogue (default 3)")
    g.add_argument("--ring-free", action="store_true",
                   help="restrict W to 1'W = 0: no flux in the decoupling ring (App. B.2)")
    g.add_argument("--iron-width", type=float, default=0.5, metavar="R",
                   help="back-iron and journal width relative to the pole legs "
                   "(default 0.5, App. A.1)")
    g.add_argument("--fault-starts", type=int, default=None, metavar="N",
                   help="SLSQP starts polished per failure map (default 100 random "
                   "Newton solutions + 20 analytic + inherited)")
    g.add_argument("--fault-workers", type=int, default=None, metavar="N",
                   help="worker processes (default: all CPUs)")


MAX_FAULT_POLES = 32
"""Largest bearing --faults takes: one failure map of a 32-pole bearing already takes ~40 s
(2 CPUs), 12 poles ~4 s, and the cost grows steeply with the pole count."""

MAX_FAULT_MAPS = 1000
"""Largest catalogue (failure maps with 0..--max-failed failed coils, before the symmetry
reduction): sym8 has 93 maps for --max-failed 3, a 16-pole bearing 697."""

IRON_WIDTH_RANGE = (0.01, 100.0)
"""Accepted --iron-width (back-iron and journal width / pole-leg width; App. A.1 uses 0.5)."""


def _iron_width(args: argparse.Namespace) -> float:
    """--iron-width, checked against :data:`IRON_WIDTH_RANGE` (None: the default 0.5)."""
    from magsus.errors import ConfigError

    w = getattr(args, "iron_width", 0.5)
    w = 0.5 if w is None else float(w)
    lo, hi = IRON_WIDTH_RANGE
    if not (np.isfinite(w) and lo <= w <= hi):
        raise ConfigError(f"--iron-width must be between {lo:g} and {hi:g} (back-iron and "
                          "journal width relative to the pole-leg width; App. A.1 uses 0.5); "
                          f"got {w:g}")
    return w


def _actuator(args: argparse.Namespace):
    """The bearing of --system (circuit, TOML model, source name)."""
    from magsus.actuators.circuit import load_actuator
    from magsus.studies.actuators import resolve_system

    system = str(getattr(args, "system", "sym8") or "sym8")
    act, model = load_actuator(resolve_system(system))
    return act, model, system


def check_fault_form(act, model, source: str) -> None:
    """ConfigError unless the bearing is in the non-dimensional form --faults assumes.

    The fault search (Meeker 1996 ch. 8.4-8.5, App. A.1) works in the units of App. A:
    currents in g_o b_sat/(mu0 N), flux densities in b_sat (f_max = 1/b_max^2 is the load at
    which the stator saturates), forces in a b_sat^2/mu0; its random starts are of unit size
    and its tolerances absolute. That needs units = "nondimensional" with gap = turns = 1 on
    every pole and the pole areas relative to the largest one (largest area = 1). Any other
    file would give a false verdict (e.g. "not linearizable").
    """
    from magsus.errors import ConfigError

    need = ("--faults works in the non-dimensional form of App. A (currents in "
            "g_o b_sat/(mu0 N), flux in b_sat, forces in a b_sat^2/mu0): give the bearing with "
            'units = "nondimensional", gap = turns = 1 on every pole and the pole areas '
            "relative to the largest (largest area = 1)")
    if getattr(act, "mu0", 1.0) != 1.0:
        raise ConfigError(f"{need}; this file is in SI units", source=source)
    if getattr(act, "k", 2) != 2 or getattr(act, "angles_deg", None) is None:
        return  # fault_model names this case ("2-direction radial bearings")

    def key(j: int, name: str) -> str:
        return f"poles[{j}].{name}" if getattr(model.poles[j], name) is not None else name

    for name in ("gap", "turns"):
        v = np.asarray(getattr(act, name), dtype=float)
        bad = np.flatnonzero(np.abs(v - 1.0) > 1e-12)
        if bad.size:
            j = int(bad[0])
            raise ConfigError(f"{need}; pole {j + 1} has {name} = {v[j]:g}", source=source,
                              key=key(j, name))
    a = np.asarray(act.area, dtype=float)
    if abs(a.max() - 1.0) > 1e-12:
        j = int(np.argmax(a))
        raise ConfigError(f"{need}; the largest pole area is {a[j]:g} (pole {j + 1})",
                          source=source, key=key(j, "area"))


def _model(args: argparse.Namespace, max_failed: int | None = None):
    """The FaultModel of --system and --iron-width (checks: iron width, --max-failed against
    the pole count when given, the non-dimensional form)."""
    from magsus.errors import ConfigError
    from magsus.inverse.faults import fault_model

    w = _iron_width(args)
    act, model, system = _actuator(args)
    if max_failed is not None and not 0 <= max_failed < act.n:
        raise ConfigError(f"--max-failed must be between 0 and {act.n - 1}")
    check_fault_form(act, model, system)
    if act.n > MAX_FAULT_POLES:
        raise ConfigError(f"--faults supports bearings of at most {MAX_FAULT_POLES} poles "
                          f"(this one has {act.n}): the search time grows steeply with the "
                          "pole count", source=system)
    if max_failed is not None:
        from math import comb

        count = sum(comb(act.n, j) for j in range(max_failed + 1))
        if count > MAX_FAULT_MAPS:
            raise ConfigError(f"--max-failed {max_failed} on a {act.n}-pole bearing: {count} "
                              f"failure maps, at most {MAX_FAULT_MAPS} are supported; give a "
                              "smaller --max-failed (or one map with --failed)",
                              source=system)
    return fault_model(act, w, w, name=system)


def _options(args: argparse.Namespace):
    from magsus.inverse.faults import SearchOptions

    kw: dict[str, Any] = {"seed": int(getattr(args, "seed", 0) or 0),
                          "ring_free": bool(getattr(args, "ring_free", False))}
    n = getattr(args, "fault_starts", None)
    if n is not None:
        from magsus.errors import ConfigError

        if n < 1:
            raise ConfigError("--fault-starts must be at least 1")
        kw["polish"] = int(n)
    return SearchOptions(**kw)


def _workers(args: argparse.Namespace) -> int | None:
    """--fault-workers: None (all CPUs) or a process count between 1 and the CPUs available
    (more processes than CPUs only compete for them; thousands exhaust the machine)."""
    from magsus.errors import ConfigError
    from magsus.parallel import default_workers

    w = getattr(args, "fault_workers", None)
    if w is not None and w < 1:
        raise ConfigError(f"--fault-workers must be at least 1 (got {w})")
    ncpu = default_workers()
    if w is not None and w > ncpu:
        raise ConfigError(f"--fault-workers {w}: this machine has {ncpu} CPU"
                          f"{'s' if ncpu != 1 else ''} available to magsus; give at most "
                          f"{ncpu}")
    return w


def _case_dict(sol, ref: float, stator) -> dict[str, Any]:
    from magsus.inverse.ring import ring_current

    return {"active": sol.active, "f_max": sol.f_max,
            "relative_load_capacity": (100.0 * sol.f_max / ref if ref is not None and ref > 0
                                       else None),
            "W": np.asarray(sol.W).tolist(), "residual": sol.residual, "zeta": sol.zeta,
            "n_local_optima": sol.n_local_optima, "best_origin": sol.best_origin,
            "critical_sections": list(sol.critical_sections),
            "ring_current": ring_current(stator, sol.W)}


def fault_table(args: argparse.Namespace, progress=None) -> dict[str, Any]:
    """Solve the catalogue; the JSON-ready result (``fault_cases`` per unique map)."""
    from magsus.errors import InfeasibleError
    from magsus.inverse.faults import solve_catalogue
    from magsus.inverse.ring import catalogue_ring_current

    workers = _workers(args)
    k = getattr(args, "max_failed", 3)
    k = 3 if k is None else int(k)
    model = _model(args, max_failed=k)
    cat = solve_catalogue(model, k, _options(args), workers=workers, progress=progress)
    if cat.reference_f_max is None:
        why = next((b["reason"] for b in cat.infeasible if "0" not in b["active"]),
                   "no start of the search reached a bias linearization")
        raise InfeasibleError(f"{model.name}: the intact bearing (all {model.n} coils on) "
                              f"cannot be bias-linearized ({why}), so there is no reference "
                              "load capacity for the relative load capacities")
    pairs = [(m["active"], np.array(m["W"])) for m in cat.maps if m["linearizable"]]
    i_all, where_all = catalogue_ring_current(model.stator, pairs)
    i_no1, where_no1 = catalogue_ring_current(model.stator, pairs, exclude_failed=(1,))
    return {
        "system": model.name, "n_coils": model.n, "max_failed": k,
        "back_iron_width": model.stator.back_iron_width,
        "ring_free": bool(getattr(args, "ring_free", False)),
        "reference_f_max": cat.reference_f_max, "seconds": cat.seconds,
        "symmetry": [op.label for op in model.symmetry],
        "fault_cases": [_case_dict(s, cat.reference_f_max, model.stator) for s in cat.unique],
        "maps": [{k2: v for k2, v in m.items() if k2 != "W"} for m in cat.maps],
        "infeasible": list(cat.infeasible),
        "ring": {"i_max": i_all, "i_max_map": where_all,
                 "i_max_without_one_coil": i_no1, "i_max_without_one_coil_map": where_no1},
    }


def failed_map_result(args: argparse.Namespace) -> dict[str, Any]:
    """Optimal W for the one map given by --failed (1-based coils)."""
    from magsus.inverse.faults import map_string, optimize_W, parse_failed

    from magsus.errors import InfeasibleError

    workers = _workers(args)
    model = _model(args)
    active = parse_failed(getattr(args, "failed", "") or "", model.n)
    opts = _options(args)
    sol = optimize_W(model, active, opts, workers=workers)
    if not all(active):
        try:
            ref = optimize_W(model, (True,) * model.n, opts, workers=workers).f_max
        except InfeasibleError as exc:
            raise InfeasibleError(f"{model.name}: no reference load capacity for the relative "
                                  f"load capacity: {exc}") from None
    else:
        ref = sol.f_max
    return {"system": model.name, "failed": [j + 1 for j, a in enumerate(active) if not a],
            "active": map_string(active), "reference_f_max": ref,
            "fault_case": _case_dict(sol, ref, model.stator)}


def _pct(v: float | None) -> str:
    """A relative load capacity in %, or "-" when undefined (reference f_max = 0)."""
    return "-" if v is None else f"{v:.1f}"


def _print_table(d: dict[str, Any], console) -> None:
    from rich.table import Table

    t = Table(title=f"Fault tolerance of {d['system']} (Meeker 1996, App. A.1): "
              f"load-capacity-optimal W, up to {d['max_failed']} failed coils")
    for c in ("case", "coils on", "f_max", "relative %", "local optima", "residual",
              "ring 1'i"):
        t.add_column(c, justify="right" if c != "coils on" else "left")
    # every unique map keeps its number (the App. A.1 order), solved or not
    solved = {c["active"]: c for c in d["fault_cases"]}
    for k, act in enumerate(dict.fromkeys(m["representative"] for m in d["maps"]), 1):
        c = solved.get(act)
        if c is None:
            t.add_row(str(k), act, "no W", "-", "-", "-", "-")
            continue
        t.add_row(str(k), c["active"], f"{c['f_max']:.6f}",
                  _pct(c["relative_load_capacity"]), str(c["n_local_optima"]),
                  f"{c['residual']:.1e}", f"{c['ring_current']:.3f}")
    console.print(t)
    nmaps = sum(1 for m in d["maps"] if m["linearizable"])
    worst = max((m["force_error"] for m in d["maps"] if m["linearizable"]), default=0.0)
    console.print(f"{len(d['maps'])} failure maps, {nmaps} linearized via symmetry "
                  f"({len(d['symmetry'])} symmetry operations); worst force error "
                  f"{worst:.1e}; {d['seconds']:.1f} s")
    for bad in d["infeasible"]:
        console.print(f"cannot linearize {bad['active']}: {bad['reason']}")
    r = d["ring"]
    where = r["i_max_map"] or "zero in every map"
    console.print(f"decoupling ring (App. B.2): worst ring current 1'i = {r['i_max']:.3f} "
                  f"({where}), without one-coil failures "
                  f"{r['i_max_without_one_coil']:.3f}")


def run_faults(args: argparse.Namespace, console) -> int:
    """Print the fault table (rich, with a progress bar) or, with --json, one JSON object."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from magsus.report.build import to_json

    if getattr(args, "failed", ""):
        return run_failed_map(args, console)
    if getattr(args, "json", False):
        print(to_json(fault_table(args)))
        return 0
    with Progress(TextColumn("unique failure maps"), BarColumn(),
                  TextColumn("{task.completed}/{task.total}"), TimeElapsedColumn(),
                  console=console, transient=True) as prog:
        task = prog.add_task("faults", total=None)

        def progress(done: int, total: int) -> None:
            prog.update(task, completed=done, total=total)

        d = fault_table(args, progress)
    _print_table(d, console)
    return 0


def run_failed_map(args: argparse.Namespace, console) -> int:
    """One failure map (--failed 2,5): optimal W, f_max, relative capacity; --json or text."""
    from magsus.report.build import to_json

    d = failed_map_result(args)
    if getattr(args, "json", False):
        print(to_json(d))
        return 0
    from rich.table import Table

    c = d["fault_case"]
    console.print(f"[bold]{d['system']}[/bold], coils on {c['active']} (failed "
                  f"{d['failed']}): f_max = {c['f_max']:.6f} "
                  f"({_pct(c['relative_load_capacity'])} % of all coils on), "
                  f"{c['n_local_optima']} local optima seen")
    t = Table(title="load-capacity-optimal W (i_o = 1 optimal at f = f_max)")
    for col in ("coil", "bias", "ctrl x", "ctrl y"):
        t.add_column(col, justify="right")
    for j, row in enumerate(c["W"], 1):
        t.add_row(str(j), *[f"{v:.6f}" for v in row])
    console.print(t)
    console.print(f"residual max|W'M_jW - M_hat_j| = {c['residual']:.2e}; ring current "
                  f"{c['ring_current']:.3f}; saturating: {', '.join(c['critical_sections'])}")
    return 0


def fault_handler(args: argparse.Namespace, console) -> int | None:
    """Handler for bearing.py's plug-in mechanism: owns the invocation when --faults."""
    if not getattr(args, "faults", False):
        return None
    return run_faults(args, console)


BEARING_MODE = (add_fault_arguments, fault_handler)
