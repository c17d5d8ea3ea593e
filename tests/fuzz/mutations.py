"""Hypothesis strategies for the fuzz suite: mutated system files and command lines.

A system file is mutated as data (its parsed TOML: delete a key, give the wrong type, an
extreme or rescaled number, nest a value, add an unknown key, empty or repeat a list) or as
text (truncate it, nest brackets 500 deep, break its encoding, repeat a line), then written
back with :func:`to_toml`. A command line is built from the command's own argparse options
(so new options are fuzzed without editing this file), with values of every class: valid
looking, extreme, malformed, repeated, missing.

``RUNS`` counts what was tried per class and how it ended (exit 0 or 2); the suite writes it
to ``$MAGSUS_FUZZ_COUNTS`` when that is set (the numbers of ``docs/reliability.md``).
"""

from __future__ import annotations

import argparse
import collections
import copy
import json
import math
import os
from typing import Any

from hypothesis import strategies as st

from magsus.cli import build_parser

EXAMPLES = int(os.environ.get("MAGSUS_FUZZ_EXAMPLES", "150"))
"""Examples per test (the CI run); ``MAGSUS_FUZZ_EXAMPLES=2000`` for the long local run."""

TIME_LIMIT_S = 30
"""One command on one fuzzed input must finish within this (else the test fails: a slow
path the fuzz found, or an expensive option to list in ``EXPENSIVE``)."""

RUNS: collections.Counter = collections.Counter()
"""(test class, mutation class, exit code) -> inputs tried."""

EXTREME = [
    0,
    -1,
    0.0,
    -0.0,
    -1.5,
    5e-324,
    1e-300,
    1e-30,
    1e30,
    1e308,
    -1e308,
    math.inf,
    -math.inf,
    math.nan,
    2**62,
    -(2**62),
    10**30,
]
WRONG_TYPES = ["text", "", True, False, [], [1, 2], ["a"], {}, {"x": 1}, 1, 2.5]
DATA_OPS = ["delete", "type", "extreme", "scale", "nest", "unknown", "empty", "repeat"]
"""The classes of data mutation (:func:`mutated_document`)."""
TEXT_OPS = ["truncate", "deep-array", "deep-table", "encoding", "repeat-line", "binary"]
"""The classes of text mutation (:func:`mutated_text`)."""
UNKNOWN_KEYS = ["colour", "unit", "turn", "gapp", "Area", "x", "kind2"]


# ------------------------------------------------------------------------------------------
# TOML writing (everything as inline values: valid TOML for any nesting)
# ------------------------------------------------------------------------------------------


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def _key(k: str) -> str:
    return k if k and all(c.isalnum() or c in "-_" for c in k) else json.dumps(k)


def to_toml(data: dict[str, Any]) -> str:
    """``data`` as TOML text, one ``key = value`` line per top-level key."""
    return "".join(f"{_key(k)} = {_value(v)}\n" for k, v in data.items())


# ------------------------------------------------------------------------------------------
# data mutations
# ------------------------------------------------------------------------------------------


def paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    """Every key path in a parsed TOML document (tables, arrays and leaves)."""
    out = []
    items = (
        node.items()
        if isinstance(node, dict)
        else enumerate(node)
        if isinstance(node, list)
        else ()
    )
    for k, v in items:
        out.append(prefix + (k,))
        out.extend(paths(v, prefix + (k,)))
    return out


def _parent(doc: Any, path: tuple) -> Any:
    for k in path[:-1]:
        doc = doc[k]
    return doc


def _nest(v: Any, depth: int) -> Any:
    for _ in range(depth):
        v = [v]
    return v


@st.composite
def mutated_document(draw, doc: dict[str, Any]) -> tuple[str, dict[str, Any]]:
    """(mutation class, the mutated copy of ``doc``)."""
    doc = copy.deepcopy(doc)
    where = draw(st.sampled_from(paths(doc)))
    parent, key = _parent(doc, where), where[-1]
    old = parent[key]
    op = draw(st.sampled_from(DATA_OPS))
    if op == "delete":
        del parent[key]
    elif op == "type":
        parent[key] = draw(st.sampled_from(WRONG_TYPES))
    elif op == "extreme":
        parent[key] = draw(st.sampled_from(EXTREME))
    elif op == "scale":
        if isinstance(old, bool) or not isinstance(old, int | float):
            op = "extreme"
            parent[key] = draw(st.sampled_from(EXTREME))
        else:
            parent[key] = old * draw(st.sampled_from([-1, 1e-12, 1e-6, 1e-3, 10, 1e3, 1e6, 1e12]))
    elif op == "nest":
        parent[key] = _nest(old, draw(st.sampled_from([1, 2, 60, 600])))
    elif op == "unknown":
        target = old if isinstance(old, dict) else parent if isinstance(parent, dict) else doc
        target[draw(st.sampled_from(UNKNOWN_KEYS))] = draw(st.sampled_from(WRONG_TYPES))
    elif op == "empty":
        parent[key] = [] if isinstance(old, list) else {} if isinstance(old, dict) else ""
    else:  # repeat a list entry (a coil, a pole, a pair) or make a scalar a list
        parent[key] = old + old[-1:] if isinstance(old, list) and old else [old, old]
    return op, doc


# ------------------------------------------------------------------------------------------
# text mutations
# ------------------------------------------------------------------------------------------


@st.composite
def mutated_text(draw, text: str) -> tuple[str, bytes]:
    """(mutation class, file bytes): the TOML text broken as a file can be."""
    op = draw(st.sampled_from(TEXT_OPS))
    data = text.encode()
    if op == "truncate":
        return op, data[: draw(st.integers(0, max(0, len(data) - 1)))]
    if op == "deep-array":
        n = draw(st.sampled_from([100, 500, 5000]))
        return op, data + b"\ndeep = " + b"[" * n + b"1" + b"]" * n + b"\n"
    if op == "deep-table":
        n = draw(st.sampled_from([100, 500, 5000]))
        return op, data + b"\ndeep = " + b"{a = " * n + b"1" + b"}" * n + b"\n"
    if op == "encoding":
        pos = draw(st.integers(0, len(data)))
        junk = draw(st.sampled_from([b"\xff\xfe", b"\xef\xbb\xbf", b"\x00", b"\xc3\x28"]))
        return op, data[:pos] + junk + data[pos:]
    if op == "repeat-line":
        lines = text.splitlines(keepends=True)
        k = draw(st.integers(0, len(lines) - 1))
        return op, "".join(lines[: k + 1] + lines[k:]).encode()
    return op, draw(st.binary(min_size=1, max_size=200))


# ------------------------------------------------------------------------------------------
# command lines
# ------------------------------------------------------------------------------------------

EXPENSIVE = {
    # option: cheap values; the fuzz gives these or malformed ones, never expensive valid ones
    "--faults": None,  # a whole fault search (10 s): not fuzzed, its options still are
    "--direct-optimal": None,  # the power-optimal continuation (15 s)
    "--table": None,  # the MSS tables (1.3 s): covered by the study tests
    "--basin": ["2", "3"],
    "--workers": ["1"],
    "--fault-workers": ["1"],
    "--simulate": ["0.01", "0.05"],
    "--sweep": ["0:100", "1000:1200"],
    "--out": None,  # writes a whole report
    "--max-step-load": None,  # a bisection over nonlinear simulations
    "--fault-cases": None,  # the recovery of every fault case (8 s)
}
"""Options whose valid values cost seconds to minutes."""

SKIP_COMMANDS = {"report"}
"""Commands not fuzzed here (the report has its own tests of bad --out and signals)."""

MALFORMED = [
    "",
    "-1",
    "0",
    "nan",
    "inf",
    "-inf",
    "1e400",
    "0x10",
    "1,,2",
    "abc",
    "1:2:3",
    "--json",
    "5e-324",
    "1e308",
    " ",
    "1 2",
    "\u00e9",
    "-0",
]
PLAUSIBLE = [
    "1",
    "2",
    "0.5",
    "3,1",
    "1,2,3",
    "0:100",
    "10",
    "0.001",
    "sym8",
    "sym8-si",
    "two-magnet",
    "published",
    "limited:20",
    "unlimited",
    "none",
    "1e-3",
]


def commands() -> dict[str, argparse.ArgumentParser]:
    """The fuzzed subcommands and their parsers."""
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return {n: p for n, p in sub.choices.items() if n not in SKIP_COMMANDS}


def _options(p: argparse.ArgumentParser) -> list[argparse.Action]:
    return [a for a in p._actions if a.option_strings and a.dest != "help"]


@st.composite
def option_value(draw, action: argparse.Action, plausible: bool = False) -> list[str]:
    """``[flag, values...]``: values from the malformed, plausible (or cheap) and enumerated
    pools; with ``plausible`` never malformed and never a missing or extra value."""
    flag = action.option_strings[0]
    cheap = EXPENSIVE.get(flag, PLAUSIBLE)
    if action.nargs == 0:
        return [flag]
    n = action.nargs if isinstance(action.nargs, int) else 1
    pools = (
        ([] if plausible else [MALFORMED])
        + ([cheap] if cheap else [])
        + ([list(action.choices)] if action.choices else [])
    ) or [MALFORMED]
    vals = [draw(st.sampled_from(draw(st.sampled_from(pools)))) for _ in range(n)]
    if not plausible and draw(st.integers(0, 9)) == 0:  # a missing or an extra value
        vals = vals[:-1] if draw(st.booleans()) else vals + ["1"]
    return [flag, *vals]


BASE = {
    "mss": [["--point", "1", "1", "1", "--direction", "1", "0", "0"]],
    "bearing": [["--system", "sym8-si"], ["--system", "sym8-si", "--closed-loop"]],
}
"""Arguments that get a command past its first check or into a mode (one of them, or none,
per example)."""


@st.composite
def command_line(draw, name: str, parser: argparse.ArgumentParser) -> tuple[str, list[str]]:
    """(argument class, argv) for one subcommand, always with ``--json``."""
    opts = [
        a
        for a in _options(parser)
        if EXPENSIVE.get(a.option_strings[0], True) is not None and "--json" not in a.option_strings
    ]
    chosen = draw(st.lists(st.sampled_from(opts), max_size=4)) if opts else []
    argv = [name] + draw(st.sampled_from([[], *BASE.get(name, [])]))
    plausible = draw(st.booleans())
    for a in chosen:
        argv += draw(option_value(a, plausible))
    kind = ("plausible-options" if plausible else "options") if chosen else "bare"
    extra = draw(st.sampled_from([None, None, None, "--no-such-option", "positional", "repeat"]))
    if extra == "repeat" and chosen:
        argv += draw(option_value(chosen[0]))
        kind = "repeated"
    elif extra == "--no-such-option":
        argv.append(extra)
        kind = "unknown-option"
    elif extra == "positional":
        argv.append("stray")
        kind = "stray-argument"
    return kind, argv + ["--json"]
