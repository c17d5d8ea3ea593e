"""``magsus mss``: coil currents that steer the Magnetic Stereotaxis System seed
(Meeker 1996, ch 10).

Examples::

    magsus mss --point 2.88 2.09 -2.89 --direction 0.736 -0.624 0.259
    magsus mss --point 2.88 2.09 -2.89 --direction 0.736 -0.624 0.259 --skid limited:20 --json
    magsus mss --table            # Tables 10.3-10.5 beside the published values
    magsus mss --system mss-corners --point 2.88 2.09 -2.89 --direction 0.736 -0.624 0.259
"""

from __future__ import annotations

import argparse

import numpy as np


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "mss",
        help="Magnetic Stereotaxis System: currents per newton for a seed force "
        "with no, limited or unlimited skid (Meeker 1996, ch 10)",
        description="Coil currents (A per newton; MSS coil order -X +X -Y +Y -Z +Z, or the "
        "[[coil]] order of a general helmet) that pull the seed in a direction, with the seed "
        "held anti-parallel to the force (no skid), within a cone (limited:ANGLE degrees) or "
        "free (unlimited).",
    )
    p.add_argument(
        "--point",
        nargs=3,
        type=float,
        metavar=("X", "Y", "Z"),
        help="seed position, cm (as in the text)",
    )
    p.add_argument(
        "--direction",
        nargs=3,
        type=float,
        metavar=("FX", "FY", "FZ"),
        help="force direction (normalised to 1 N)",
    )
    p.add_argument(
        "--skid", default="none", help="none | limited:ANGLE | unlimited (default: none)"
    )
    p.add_argument(
        "--cone",
        choices=("true", "disc"),
        default="true",
        help="limited skid: limit the angle between the seed and the force (true, "
        "default) or eps1^2 + eps2^2 as eq 10.24 does (disc)",
    )
    p.add_argument(
        "--alpha-min",
        type=float,
        default=None,
        metavar="T/N",
        help="smallest field at the seed per newton of force, which holds the seed "
        "in its orientation (default: the helmet file's alpha_min)",
    )
    p.add_argument(
        "--system",
        default="mss",
        help="built-in system name (mss, mss-corners) or TOML file (default: mss)",
    )
    p.add_argument(
        "--table",
        action="store_true",
        help="reproduce Tables 10.3-10.5 beside the published values",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(
        func=run, _flags={"alpha_min": "--alpha-min", "cone": "--cone", "point": "--point"}
    )


def run(args: argparse.Namespace, console) -> int:
    from magsus.errors import ConfigError
    from magsus.results import to_json
    from magsus.systems import stereotaxis as mw

    system = mw.load_mss(args.system)
    if args.table and (args.point is not None or args.direction is not None or args.skid != "none"):
        raise ConfigError(
            "--table reproduces the fixed cases of Table 10.2 in all three skid "
            "modes: it takes no --point, --direction or --skid"
        )
    if args.table:
        if system.pairs is None:
            raise ConfigError(
                f"--table reproduces Meeker's Tables 10.3-10.5, which belong to the "
                f"six-coil MSS ([pairs] form, e.g. --system mss); '{args.system}' "
                f"is a [[coil]] helmet of {system.n_coils} coils"
            )
        data = mw.table_data(system)
        if args.json:
            print(to_json(data))
        else:
            print_tables(data, console)
        return 0
    if args.point is None or args.direction is None:
        raise ConfigError("give --point X Y Z and --direction FX FY FZ (or --table)")
    try:
        sol = mw.solve(
            args.point,
            args.direction,
            args.skid,
            system=system,
            alpha_min=args.alpha_min,
            cone=args.cone,
        )
    except ConfigError as exc:  # name the file the user gave rather than the system name
        if exc.source != system.name:
            raise
        raise ConfigError(exc.message, source=str(args.system), key=exc.key) from None
    out = {
        "point_cm": list(args.point),
        "direction": sol.force_direction.tolist(),
        "skid": args.skid,
        "coil_order": list(system.coil_names),
        "currents": [None if not np.isfinite(c) else float(c) for c in sol.currents],
        "alpha": sol.alpha,
        "skid_angle_deg": sol.skid_angle_deg,
        "status": sol.status,
        "reason": sol.reason,
        "worst_current_per_newton": (float(np.max(np.abs(sol.currents))) if sol.ok else None),
        "max_force_N": (
            float(np.min(system.max_current / np.abs(sol.currents))) if sol.ok else None
        ),
        "eps_deg": None if sol.eps_deg is None else list(sol.eps_deg),
        "n_minima": sol.n_minima,
        "ok": sol.ok,
        "alpha_min": system.alpha_min if args.alpha_min is None else args.alpha_min,
        "cone": args.cone if sol.mode == "limited" else None,
        "warnings": list(sol.warnings),
    }
    if args.json:
        print(to_json(out))
        return 0
    from magsus.commands import Table

    fd = ", ".join(f"{v:.4f}" for v in sol.force_direction)
    pt = ", ".join(f"{v:g}" for v in args.point)
    t = Table(title=f"MSS seed at ({pt}) cm, force along ({fd}), skid {args.skid}")
    for c in system.coil_names:
        t.add_column(c, justify="right")
    t.add_row(*[("-" if not np.isfinite(c) else f"{c:.1f}") for c in sol.currents])
    console.print(t)
    console.print(
        f"currents in A per newton; alpha = {_num(sol.alpha, '.4g')} T/N; "
        f"skid angle = {_num(sol.skid_angle_deg, '.3f')} deg; status: {sol.status}"
    )
    for w in sol.warnings:
        console.print(f"[yellow]warning:[/yellow] {w}", highlight=False)
    console.print(f"reason: {sol.reason}", highlight=False)
    if sol.ok:
        lim = np.unique(system.max_current)
        what = f"the {lim[0]:g} A limit" if lim.size == 1 else "the coil current limits"
        console.print(f"largest force within {what}: {out['max_force_N']:.4g} N")
    return 0


def _num(v, spec: str) -> str:
    """``v`` formatted with ``spec``, or "-" when undefined (None or nan: no solution)."""
    if v is None or not np.isfinite(v):
        return "-"
    return format(float(v), spec)


def _fmt(v) -> str:
    if v is None or not np.isfinite(v):
        return "-"
    v = float(np.round(v))
    return f"{v + 0.0:.0f}" if v != 0 else "0"


def print_tables(data: dict, console) -> None:
    from magsus.commands import Table

    order = data["coil_order"]
    for key, title in (
        ("10.3", "Table 10.3: no skid (A/N)"),
        ("10.4", "Table 10.4: limited skid, 20 deg (A/N)"),
        ("10.5", "Table 10.5: unlimited skid (A/N)"),
    ):
        t = Table(title=title)
        t.add_column("#")
        t.add_column("")
        for c in order:
            t.add_column(c, justify="right")
        t.add_column("alpha T/N", justify="right")
        if key != "10.3":
            t.add_column("skid deg", justify="right")
        notes = []
        for r in data["tables"][key]:
            ours = [_fmt(float(x)) for x in r["ours"]]
            pub = (
                [_fmt(float(x)) for x in r["published"]]
                if r["published"] is not None
                else ["-"] * 6
            )
            if key == "10.5" and r["example"] == "3.2":
                pub[5] += "*"
            extra_o = [f"{r['alpha']:.3g}"]
            extra_p = [f"{r['alpha_published']:.3g}"]
            if key != "10.3":
                extra_o.append(f"{r['skid_deg']:.2f}")
                extra_p.append(f"{r['skid_published']:.2f}")
            if key == "10.3":
                notes.append(f"{r['example']}: {r['status']}")
            elif key == "10.4":
                notes.append(
                    f"{r['example']}: i'i {r['cost']:.4g} vs published "
                    f"{r['cost_published']:.4g} ({r['cheaper_by_pct']:.1f}% cheaper), "
                    f"{r['status']}"
                )
            else:
                notes.append(f"{r['example']}: {r['n_minima']} distinct local minima (up to sign)")
            t.add_row(r["example"], "ours", *ours, *extra_o)
            t.add_row("", "paper", *pub, *extra_p, end_section=True)
        console.print(t)
        for n in notes:
            console.print("  " + n, highlight=False)
    console.print("* print error, see notes")
    for n in data["notes"]:
        console.print(f"note: {n}", highlight=False)
