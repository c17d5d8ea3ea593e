"""``magsus lgmss``: open-loop analysis of a planar-array magnetic suspension (NASA TP-3229).

Prints the equilibrium currents (eqs 54, 59-64), the minimum-infinity-norm alternative, the
uncontrolled fields (Tables 2, 5, 7, 9), the open-loop modes (Tables 4, 6, 8, 10), the
controllability/observability ranks and the B_x-null problem (eqs 61, 63, 65); ``--json``
prints all of it as one JSON object.
"""

from __future__ import annotations

import argparse


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "lgmss",
        help="planar-array suspension of a permanent-magnet core (NASA TP-3229): "
        "equilibrium currents, modes, controllability, B_x null",
        description="Open-loop analysis of a Large-Gap Magnetic Suspension System: a "
        "permanent-magnet core over a planar array of N air-core coils "
        "(Groom & Britcher 1992, NASA TP-3229).",
    )
    p.add_argument(
        "--system",
        default="lgmss-5coil",
        help="built-in system (lgmss-5coil, lgmss-6coil, lgmss-7coil, "
        "lgmss-8coil) or a TOML file (default: lgmss-5coil)",
    )
    p.add_argument(
        "--fields",
        choices=("published", "geometry"),
        default=None,
        help="per-coil coefficients: as printed in the paper (published, the "
        "default when the file has a [published] table) or "
        "computed from the coil geometry (geometry)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def _fmt_complex(z: complex) -> str:
    if abs(z.imag) < 1e-12:
        return f"{z.real:+.4f}"
    if abs(z.real) < 1e-12:
        return f"{z.imag:+.4f}i"
    return f"{z.real:+.4f}{z.imag:+.4f}i"


def run(args: argparse.Namespace, console) -> int:
    from rich.markup import escape

    from magsus.commands import Table
    from magsus.errors import ConfigError
    from magsus.results import to_json
    from magsus.systems.planar_array import (
        FIELD_NAMES,
        STATE_NAMES,
        analyze,
        coil_limit_verdict,
        table_geometry_check,
    )
    from magsus.systems.planar_array.schema import load_lgmss

    system = load_lgmss(args.system)
    if args.fields is None:
        args.fields = "published" if system.published is not None else "geometry"
    if args.fields == "published" and system.published is None:
        raise ConfigError(
            "this system has no [published] coefficient table; use --fields geometry",
            source=str(args.system),
            key="published",
        )
    try:
        res = analyze(system, args.fields)
    except ConfigError as exc:  # name the file the user gave rather than the system name
        if exc.source != system.name:
            raise
        raise ConfigError(exc.message, source=str(args.system), key=exc.key) from None
    limit = coil_limit_verdict(res)
    check = table_geometry_check(system) if args.fields == "published" else None
    if args.json:
        d = res.to_dict()
        d["coil_limit"] = limit
        d["published_table_check"] = check
        print(to_json(d))  # plain stdout: one JSON object, no rich wrapping
        return 0

    console.print(f"[bold]{escape(system.name)}[/bold]: {escape(system.description)}")
    console.print(
        f"coefficients: {res.fields_source}; {res.n_coils} coils; "
        f"I_max = {res.ampere_turns_max:.6g} ampere-turns; "
        f"source: {escape(system.source)}"
    )
    if check is not None:
        msg = (
            f"the [published] table and the coil geometry agree within "
            f"{100 * check['difference']:.1f} % of each field's scale (worst "
            f"{check['worst_field']}, coil {check['worst_coil']})"
        )
        if not check["consistent"]:
            msg = (
                f"warning: the [published] table does not describe this coil "
                f"geometry: {check['worst_field']} of coil {check['worst_coil']} differs by "
                f"{100 * check['difference']:.0f} % of that field's scale (the tables of "
                f"TP-3229 agree within 2-5 %); the results below use the printed table, "
                f"not these coils (--fields geometry computes them)"
            )
        console.print(escape(msg), style=None if check["consistent"] else "bold red")

    t = Table(title="Equilibrium currents I/I_max (eqs 54, 59-64)")
    t.add_column("coil", justify="right")
    t.add_column("min 2-norm", justify="right")
    t.add_column("min inf-norm (LP)", justify="right")
    t.add_column("B_x null (eqs 61-65)", justify="right")
    bxn = res.bx_null
    for n in range(res.n_coils):
        t.add_row(
            str(n + 1),
            f"{res.equilibrium.currents[n]:+.4f}",
            f"{res.equilibrium.inf_norm.currents[n]:+.4f}",
            "-" if bxn.currents is None else f"{bxn.currents[n]:+.4f}",
        )
    console.print(t)
    console.print(f"2-norm solution: {res.equilibrium.method}")
    inf = res.equilibrium.inf_norm
    console.print(
        f"largest current: {inf.two_norm_max_current:.4f} (2-norm) vs "
        f"{inf.max_current:.4f} (inf-norm): {100 * inf.reduction:.1f} % lower"
    )
    console.print(
        ("" if limit["feasible"] else "[bold red]")
        + escape(limit["verdict"])
        + ("" if limit["feasible"] else "[/bold red]")
    )
    bz = res.bxz
    console.print(
        f"B_xz required for suspension (eq 52): {bz.value:.5g} T/m ({bz.origin}: "
        f"{escape(bz.reason)}); the vertical force carries {bz.weight_fraction:.5f} "
        "of the weight"
    )
    console.print(
        f"B_x null: rank {bxn.rank}/{bxn.rows} at the data precision (singular "
        f"values < {bxn.tolerance:.2e} count as 0), machine-precision rank "
        f"{bxn.exact_rank}, condition number {bxn.condition_number:.4g}: "
        f"[bold]{bxn.verdict}[/bold]"
        + (
            ""
            if bxn.currents is None
            else f"; the solution of the printed system is ill-conditioned and exceeds "
            f"the coil limit by a factor of {bxn.max_current:.1f}"
        )
    )

    u = Table(title="Uncontrolled fields and gradients at equilibrium (Tables 2, 5, 7, 9)")
    u.add_column("field")
    u.add_column("value", justify="right")
    u.add_column("unit")
    for k in FIELD_NAMES:
        unit = "T" if len(k) == 2 else ("T/m" if len(k) == 3 else "T/m^2")
        u.add_row(k, f"{res.uncontrolled[k]:+.5f}", unit)
    console.print(u)

    plus = [
        md
        for md in res.modes
        if md.eigenvalue.real > 0 or (md.eigenvalue.real == 0 and md.eigenvalue.imag > 0)
    ]
    lt = Table(title="Open-loop modes of eq 40 (Tables 4, 6, 8, 10)")
    lt.add_column("mode", justify="right")
    lt.add_column("eigenvalues, rad/s", justify="right")
    lt.add_column("label")
    for k, md in enumerate(plus):
        lt.add_row(str(k + 1), "+/-" + _fmt_complex(md.eigenvalue).lstrip("+"), md.label)
    console.print(lt)
    m = Table(title="Eigenvectors ('+' member of each pair, largest component 1)")
    m.add_column("state")
    for k, md in enumerate(plus):
        m.add_column(f"mode {k + 1}", justify="right")
    for j, st in enumerate(STATE_NAMES):
        m.add_row(st, *[_fmt_complex(md.vector[j]) for md in plus])
    console.print(m)
    rt = Table(title="Reduced cases: only Bxz (Table 1); Bxz and Bx (Table 3)")
    rt.add_column("case")
    rt.add_column("eigenvalues, rad/s", justify="right")
    rt.add_column("label")
    for case, modes in (("Bxz only", res.modes_bxz_only), ("Bxz and Bx", res.modes_bxz_bx)):
        for md in modes:
            z = md.eigenvalue
            if abs(z) > 1e-9 and (z.real > 0 or (z.real == 0 and z.imag > 0)):
                rt.add_row(case, "+/-" + _fmt_complex(z).lstrip("+"), md.label)
    console.print(rt)
    nzero = len(res.modes) - 2 * len(plus)
    if nzero:
        console.print(f"({nzero} zero eigenvalues: neutral states)")
    c, o = res.controllability, res.observability
    console.print(
        f"controllable from currents: {res.controllable} (rank {c.rank}/{c.full}, "
        f"tol {c.tol:.2e}); observable from positions: {res.observable} "
        f"(rank {o.rank}/{o.full}, tol {o.tol:.2e})"
    )
    return 0
