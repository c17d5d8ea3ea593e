"""``magsus template KIND``: print a commented starter file that loads and runs as it is."""

from __future__ import annotations

import argparse

from magsus.formats import TEMPLATES


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "template",
        help="print a commented starter file of a system kind",
        description="Print a commented starter file (SI units) of one system "
        "kind; every key is described in docs/formats.md.",
    )
    p.add_argument("kind", choices=TEMPLATES, help="the system kind")
    p.set_defaults(func=run)


def run(args: argparse.Namespace, console) -> int:
    from magsus.formats import template

    print(template(args.kind), end="")
    return 0
