"""Fault tolerance of a radial bearing (Meeker 1996 ch. 8.4-8.5, App. A.1, B.2): the
load-capacity-optimal W of every failure map with up to ``max_failed`` failed coils, or of one
map, with the relative load capacities and the decoupling-ring currents.

Input checks: the bearing must be in the non-dimensional form of App. A (units =
"nondimensional", gap = turns = 1, largest pole area 1; :func:`check_fault_bearing`), have at
most :data:`MAX_FAULT_POLES` poles and at most :data:`MAX_FAULT_MAPS` failure maps; the iron
width within :data:`IRON_WIDTH_RANGE`; ``workers`` at most the CPUs available. Without a
solution for the intact bearing there is no reference f_max and the table is refused (never a
stand-in reference).

Result dictionaries (the JSON of ``magsus bearing --faults``): the table ``{"system",
"max_failed", "reference_f_max", "fault_cases": [{"active", "f_max", "relative_load_capacity",
"W", "residual", ...}], "maps": [...], "infeasible", "ring"}``; one map: the same keys for one
case under ``"fault_case"``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from math import comb
from typing import Any

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.fault_catalogue import solve_catalogue
from magsus.inverse.faults import SearchOptions, map_string, optimize_W
from magsus.inverse.ring import catalogue_ring_current, ring_current
from magsus.parallel import default_workers
from magsus.systems.radial_bearing.model import RadialBearing
from magsus.systems.radial_bearing.units import UnitScales, in_unit_form

MAX_FAULT_POLES = 32
"""Largest bearing the fault search takes: one failure map of a 32-pole bearing already takes
~40 s (2 CPUs), 12 poles ~4 s, and the cost grows steeply with the pole count."""

MAX_FAULT_MAPS = 1000
"""Largest catalogue (failure maps with 0..max_failed failed coils, before the symmetry
reduction): sym8 has 93 maps for max_failed = 3, a 16-pole bearing 697."""

IRON_WIDTH_RANGE = (0.01, 100.0)
"""Accepted back-iron and journal width / pole-leg width (App. A.1 uses 0.5)."""


def check_iron_width(width: float | None) -> float:
    """``width`` (None: the App. A.1 value 0.5) checked against :data:`IRON_WIDTH_RANGE`."""
    w = 0.5 if width is None else float(width)
    lo, hi = IRON_WIDTH_RANGE
    if not (np.isfinite(w) and lo <= w <= hi):
        raise ConfigError(
            f"iron_width must be between {lo:g} and {hi:g} (back-iron and "
            "journal width relative to the pole-leg width; App. A.1 uses 0.5); "
            f"got {w:g}",
            param="iron_width",
        )
    return w


def check_workers(workers: int | None) -> int | None:
    """None (all CPUs) or a process count between 1 and the CPUs available (more processes
    than CPUs only compete for them; thousands exhaust the machine)."""
    if workers is not None and workers < 1:
        raise ConfigError(f"workers must be at least 1 (got {workers})", param="workers")
    ncpu = default_workers()
    if workers is not None and workers > ncpu:
        raise ConfigError(
            f"workers {workers}: this machine has {ncpu} CPU"
            f"{'s' if ncpu != 1 else ''} available to magsus; give at most "
            f"{ncpu}",
            param="workers",
        )
    return workers


def search_options(
    seed: int = 0, ring_free: bool = False, polish: int | None = None
) -> SearchOptions:
    """The :class:`~magsus.inverse.faults.SearchOptions` of a fault search: the seed, the
    ring-free restriction 1'W = 0 (App. B.2) and the SLSQP starts polished per map."""
    kw: dict[str, Any] = {"seed": int(seed or 0), "ring_free": bool(ring_free)}
    if polish is not None:
        if polish < 1:
            raise ConfigError("polish must be at least 1", param="polish")
        kw["polish"] = int(polish)
    return SearchOptions(**kw)


def _check_max_failed(n: int, max_failed: int | None) -> None:
    if max_failed is not None and not 0 <= max_failed < n:
        raise ConfigError(f"max_failed must be between 0 and {n - 1}", param="max_failed")


def check_fault_bearing(bearing: RadialBearing, max_failed: int | None = None) -> RadialBearing:
    """``bearing`` if the fault search can take it, else a ConfigError saying why.

    The fault search (ch. 8.4-8.5, App. A.1) works in the units of App. A: currents in
    g_o b_sat/(mu0 N), flux densities in b_sat (f_max = 1/b_max^2 is the load at which the
    stator saturates), forces in a b_sat^2/mu0; its random starts are of unit size and its
    tolerances absolute. Any other file would give a false verdict (e.g. "not linearizable").
    """
    n = bearing.n
    _check_max_failed(n, max_failed)
    radial = bearing.k == 2 and bool(bearing.angles_deg)
    if radial or not bearing.is_nondimensional:
        bearing.require_unit_form(
            "the fault search", keys=("gap", "turns", "area"), relative_area=True
        )
    if n > MAX_FAULT_POLES:
        raise ConfigError(
            f"the fault search supports bearings of at most {MAX_FAULT_POLES} "
            f"poles (this one has {n}): the search time grows steeply with the "
            "pole count",
            source=bearing.source,
        )
    if max_failed is not None:
        count = sum(comb(n, j) for j in range(max_failed + 1))
        if count > MAX_FAULT_MAPS:
            raise ConfigError(
                f"max_failed {max_failed} on a {n}-pole bearing: {count} "
                f"failure maps, at most {MAX_FAULT_MAPS} are supported; give a "
                "smaller max_failed (or one map)",
                source=bearing.source,
                param="max_failed",
            )
    if bearing.k != 2:
        raise ConfigError("fault analysis is for 2-direction radial bearings (x, y)")
    if not bearing.angles_deg:
        raise ConfigError("the bearing needs pole angles (angles_deg) for fault analysis")
    return bearing


def case_dict(sol, ref: float | None, stator) -> dict[str, Any]:
    """One solved failure map as JSON: f_max, relative load capacity (% of the intact
    bearing's), W, residual, bias ratio, local optima, critical sections, ring current."""
    return {
        "active": sol.active,
        "f_max": sol.f_max,
        "relative_load_capacity": (
            100.0 * sol.f_max / ref if ref is not None and ref > 0 else None
        ),
        "W": np.asarray(sol.W).tolist(),
        "residual": sol.residual,
        "zeta": sol.zeta,
        "n_local_optima": sol.n_local_optima,
        "best_origin": sol.best_origin,
        "critical_sections": list(sol.critical_sections),
        "ring_current": ring_current(stator, sol.W),
    }


def fault_table(
    bearing: RadialBearing,
    max_failed: int = 3,
    options: SearchOptions | None = None,
    *,
    workers: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    b_sat: float | None = None,
) -> dict[str, Any]:
    """Solve the failure-map catalogue of ``bearing``; the JSON-ready table.

    An SI bearing (equal gaps and turns) is solved in the non-dimensional form of App. A
    (:mod:`.units`, flux in units of ``b_sat``, T: the argument or the file's
    ``[operating_point] b_sat``) and every case gains ``load_capacity_N``.

    Raises
    ------
    ConfigError
        The bearing or ``max_failed`` out of the search's range (:func:`check_fault_bearing`).
    InfeasibleError
        The intact bearing cannot be bias-linearized: no reference load capacity.
    """
    workers = check_workers(workers)
    k = 3 if max_failed is None else int(max_failed)
    _check_max_failed(bearing.n, k)
    bearing, scales = in_unit_form(bearing, b_sat, "the fault search")
    model = check_fault_bearing(bearing, k)
    options = options or search_options()
    cat = solve_catalogue(model, k, options, workers=workers, progress=progress)
    if cat.reference_f_max is None:
        why = next(
            (b["reason"] for b in cat.infeasible if "0" not in b["active"]),
            "no start of the search reached a bias linearization",
        )
        raise InfeasibleError(
            f"{model.name}: the intact bearing (all {model.n} coils on) "
            f"cannot be bias-linearized ({why}), so there is no reference "
            "load capacity for the relative load capacities"
        )
    pairs = [(m["active"], np.array(m["W"])) for m in cat.maps if m["linearizable"]]
    i_all, where_all = catalogue_ring_current(model.stator, pairs)
    i_no1, where_no1 = catalogue_ring_current(model.stator, pairs, exclude_failed=(1,))
    out = {
        "system": model.name,
        "n_coils": model.n,
        "max_failed": k,
        "back_iron_width": model.stator.back_iron_width,
        "ring_free": bool(options.ring_free),
        "reference_f_max": cat.reference_f_max,
        "seconds": cat.seconds,
        "symmetry": [op.label for op in model.symmetry],
        "fault_cases": [case_dict(s, cat.reference_f_max, model.stator) for s in cat.unique],
        "maps": [{k2: v for k2, v in m.items() if k2 != "W"} for m in cat.maps],
        "infeasible": list(cat.infeasible),
        "ring": {
            "i_max": i_all,
            "i_max_map": where_all,
            "i_max_without_one_coil": i_no1,
            "i_max_without_one_coil_map": where_no1,
        },
    }
    return _with_si(out, scales)


def _with_si(out: dict[str, Any], scales: UnitScales | None) -> dict[str, Any]:
    """Add the SI values of an SI bearing to a fault result (the non-dimensional ones stay):
    ``load_capacity_N = f_max * a b_sat^2 / mu0`` per case, the scales, the ring current in A."""
    if scales is None:
        return out
    out = dict(
        out,
        units="SI (solved in the non-dimensional form of App. A)",
        scales=scales.to_dict(),
        reference_load_capacity_N=out["reference_f_max"] * scales.force_N,
    )
    for key in ("fault_cases", "fault_case"):
        if key in out:
            cases = out[key] if isinstance(out[key], list) else [out[key]]
            for c in cases:
                c["load_capacity_N"] = c["f_max"] * scales.force_N
                c["ring_current_A"] = c["ring_current"] * scales.current_A
    return out


def failed_map_result(
    bearing: RadialBearing,
    active: Sequence[bool],
    options: SearchOptions | None = None,
    *,
    workers: int | None = None,
    b_sat: float | None = None,
) -> dict[str, Any]:
    """Optimal W for one failure map (``active[j]`` False for a failed coil), with its load
    capacity relative to the intact bearing's (SI bearings as in :func:`fault_table`)."""
    workers = check_workers(workers)
    bearing, scales = in_unit_form(bearing, b_sat, "the fault search")
    model = check_fault_bearing(bearing)
    options = options or search_options()
    sol = optimize_W(model, active, options, workers=workers)
    if not all(active):
        try:
            ref = optimize_W(model, (True,) * model.n, options, workers=workers).f_max
        except InfeasibleError as exc:
            raise InfeasibleError(
                f"{model.name}: no reference load capacity for the relative load capacity: {exc}"
            ) from None
    else:
        ref = sol.f_max
    return _with_si(
        {
            "system": model.name,
            "failed": [j + 1 for j, a in enumerate(active) if not a],
            "active": map_string(active),
            "reference_f_max": ref,
            "fault_case": case_dict(sol, ref, model.stator),
        },
        scales,
    )
