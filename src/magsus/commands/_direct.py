"""``magsus bearing --direct-optimal``: the power-optimal current law (Meeker 1996, ch 7, 9).

Not a sub-command of its own (the leading underscore keeps it out of auto-registration): the
``bearing`` command adds these options and calls :func:`run_direct`.  Usage::

    magsus bearing --system sym8 --direct-optimal [--bias 0.25] [--saturation hard|smooth|none]
                   [--back-iron 1.0] [--directions 72] [--json]

Wiring into ``magsus.commands.bearing`` (owned by another module)::

    from magsus.commands._direct import add_direct_arguments, handle_direct
    MODES.append((add_direct_arguments, handle_direct))
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

MAX_DIRECTIONS = 3600
"""Largest --directions (0.1 degree spacing): the ray tracing stores every direction's
continuation path, so far more directions only exhaust memory."""


def add_direct_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--direct-optimal``, ``--bias``, ``--saturation`` (and grid options)."""
    g = parser.add_argument_group("direct-optimal current law (Meeker 1996 ch 7, 9)")
    g.add_argument(
        "--direct-optimal",
        action="store_true",
        help="power-optimal currents by KKT continuation (eq. 7.2) instead of bias linearization",
    )
    g.add_argument(
        "--bias",
        type=float,
        default=0.25,
        metavar="C",
        help="bias level c of i_o = c NSNS, non-dimensional (default 0.25)",
    )
    g.add_argument(
        "--saturation",
        choices=("hard", "smooth", "none"),
        default="hard",
        help="saturation model: hard |b| <= b_sat in every stator section "
        "(sec 9.4, default), smooth (silicon-iron B-H curve of eq. 9.14 in every "
        "section, extended formulation of sec 9.3), none (eq. 7.2 alone)",
    )
    g.add_argument(
        "--back-iron",
        type=float,
        default=1.0,
        metavar="W",
        help="back-iron and journal width relative to the legs (default 1 = full)",
    )
    g.add_argument(
        "--directions",
        type=int,
        default=72,
        metavar="N",
        help="force directions sampled (default 72)",
    )


def handle_direct(args: argparse.Namespace, console) -> int | None:
    """Mode handler for ``bearing``'s MODES list: run only when --direct-optimal is given."""
    if not getattr(args, "direct_optimal", False):
        return None
    return run_direct(args, console)


def _summary_rows(d: dict[str, Any]) -> list[tuple[str, str]]:
    sat = d["saturation_force"]
    mf = d["max_force"]
    te = d["table_error"]
    return [
        ("bias vector i_o", ", ".join(f"{v:.4g}" for v in d["bias_vector"])),
        (
            "first |f| at b_sat (unsaturated law), worst direction",
            f"{sat['minimum']:.6f} at {sat['worst_angle_deg']:.3f} deg",
        ),
        (
            f"max |f| ({mf['definition']})",
            f"{mf['minimum']:.6f} (worst direction"
            + (f" {mf['worst_angle_deg']:.3f} deg)" if "worst_angle_deg" in mf else ")"),
        ),
        (
            "look-up table error",
            f"{te['max_abs_error']:.3g} "
            f"({100 * te['relative_to_bias']:.3g} % of the bias), {te['n_points']} points",
        ),
        (
            "slew gain |di/df| at f = 0 (unit i_o)",
            ", ".join(f"{k} {v:.5g}" for k, v in d["slew_gain"].items()),
        ),
    ] + _si_rows(d.get("si"))


def _si_rows(si: dict[str, Any] | None) -> list[tuple[str, str]]:
    """The SI values of an SI bearing (none for a non-dimensional one)."""
    if not si:
        return []
    s = si["scales"]
    return [
        ("SI: bias currents, A", ", ".join(f"{v:.4g}" for v in si["bias_currents_A"])),
        ("SI: first force at b_sat, N", f"{si['saturation_force_N']:.5g}"),
        ("SI: largest force, N", f"{si['max_force_N']:.5g}"),
        (
            "SI: units (force, current, b_sat)",
            f"{s['force_N']:.5g} N, {s['current_A']:.5g} A, {s['flux_T']:g} T",
        ),
    ]


def run_direct(args: argparse.Namespace, console) -> int:
    """Run the direct-optimal analysis; print tables or one JSON object (``--json``).

    JSON keys: ``bias_vector``, ``saturation_force`` (per direction and ``minimum``),
    ``max_force`` (per direction and ``minimum``), ``power`` and ``peak_flux`` (samples versus
    |f|: min/mean/max over directions per law), ``table_error``, ``slew_gain``.
    """
    from magsus.errors import ConfigError
    from magsus.results import to_json
    from magsus.systems.radial_bearing import direct_analysis

    failed = (getattr(args, "failed", "") or "").strip()
    if failed:
        raise ConfigError(
            "--failed is not supported with --direct-optimal (the direct law "
            "is computed for all coils active)"
        )
    n_dir = int(getattr(args, "directions", 72))
    if not 4 <= n_dir <= MAX_DIRECTIONS:
        raise ConfigError(f"--directions must be between 4 and {MAX_DIRECTIONS} (got {n_dir})")
    from magsus.commands import progress_bar

    stages = 4 if args.saturation == "hard" else 3  # the say() stages of direct_analysis
    with progress_bar(
        console, "direct-optimal law (stages)", enabled=not getattr(args, "json", False)
    ) as update:
        done = [0]

        def stage(msg: str) -> None:  # a stage starts: the previous ones are done
            update(min(done[0], stages), stages)
            done[0] += 1

        res = direct_analysis(
            getattr(args, "system", "sym8"),
            float(args.bias),
            args.saturation,
            float(getattr(args, "back_iron", 1.0)),
            n_dir,
            b_sat=getattr(args, "b_sat", None),
            progress=stage,
        )
    d = res.to_dict()
    if getattr(args, "json", False):
        print(to_json(d))
        return 0
    from magsus.commands import Table

    t = Table(
        title=f"Direct-optimal current law: {d['system']} "
        f"(saturation {d['saturation']}, back iron {d['back_iron_width']:g})"
    )
    t.add_column("quantity")
    t.add_column("value")
    for a, b in _summary_rows(d):
        t.add_row(a, b)
    console.print(t)
    for note in d["notes"]:
        console.print(f"note: {note}", highlight=False)
    p, b = d["power"], d["peak_flux"]
    t2 = Table(title="Power i'i (mean over directions) and worst peak |b| versus |f|")
    t2.add_column("|f|", justify="right")
    laws = [k for k in ("direct", "direct_hard", "direct_smooth", "bias_linearization") if k in p]
    for k in laws:
        t2.add_column(f"power {k}", justify="right")
    for k in laws:
        t2.add_column(f"peak b {k}", justify="right")
    for j, f in enumerate(np.asarray(p["force"])):
        t2.add_row(
            f"{f:.3g}",
            *[f"{p[k]['mean'][j]:.4g}" for k in laws],
            *[f"{b[k]['max'][j]:.4g}" for k in laws],
        )
    console.print(t2)
    return 0
