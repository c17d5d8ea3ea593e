"""Snapshot of every number magsus prints, to check that a refactor changes none of them.

``python benchmarks/behaviour_snapshot.py save DIR`` runs ``magsus report`` and the ``--json``
form of every command shown in the README and stores the JSON in DIR;
``python benchmarks/behaviour_snapshot.py compare OLD NEW`` compares two snapshots number by
number (timings and paths excepted) and prints every difference. Exit status 1 when any number
differs by more than ``--rtol`` (default 1e-9 relative, 1e-12 absolute) or a key is
missing; keys only the new snapshot has (new outputs) are listed, not counted.
``save --only a,b`` saves some of the snapshots; ``compare --common`` compares those.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import subprocess
import sys

COMMANDS = {
    "lgmss-5coil": ["lgmss", "--system", "lgmss-5coil"],
    "lgmss-8coil-geometry": ["lgmss", "--system", "lgmss-8coil", "--fields", "geometry"],
    "bearing-sym8": ["bearing", "--system", "sym8"],
    "bearing-sym8-failed": ["bearing", "--system", "sym8", "--failed", "2,5"],
    "bearing-asym6": ["bearing", "--system", "bearing-asym6"],
    "bearing-sym4": ["bearing", "--system", "bearing-sym4"],
    "bearing-3dof": ["bearing", "--system", "bearing-3dof"],
    "bearing-faults": ["bearing", "--system", "sym8", "--faults", "--max-failed", "3"],
    "bearing-direct": [
        "bearing",
        "--system",
        "sym8",
        "--direct-optimal",
        "--bias",
        "0.25",
        "--saturation",
        "hard",
    ],
    "mss-point": [
        "mss",
        "--point",
        "2.88",
        "2.09",
        "-2.89",
        "--direction",
        "0.736",
        "-0.624",
        "0.259",
        "--skid",
        "limited:20",
    ],
    "mss-table": ["mss", "--table"],
    "mss-corners": [
        "mss",
        "--system",
        "mss-corners",
        "--point",
        "5",
        "5",
        "0",
        "--direction",
        "0.707",
        "0.707",
        "0",
    ],
    "rotor-single": ["rotor", "--system", "single-magnet"],
    "rotor-sweep": ["rotor", "--system", "two-magnet", "--sweep", "0:50000"],
    "rotor-published": ["rotor", "--system", "two-magnet", "--gains", "published"],
    "rotor-four": [
        "rotor",
        "--system",
        "four-magnet",
        "--speed",
        "2500",
        "--simulate",
        "0.2",
        "--basin",
        "20",
    ],
}
IGNORED_KEYS = {
    "elapsed_s",
    "seconds",
    "time_s",
    "wall_s",
    "generated",
    "timings",
    "file",
    "path",
    "out",
    "duration_s",
    "runtime_s",
}


def save(folder: pathlib.Path, only: list[str] | None = None) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, MPLBACKEND="Agg", OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    for name, args in COMMANDS.items():
        if only is not None and name not in only:
            continue
        out = subprocess.run(
            ["magsus", *args, "--json"], capture_output=True, text=True, env=env, check=True
        )
        (folder / f"{name}.json").write_text(out.stdout)
        print(f"saved {name}", flush=True)
    if only is not None and "report" not in only:
        return
    report = folder / "report"
    subprocess.run(
        ["magsus", "report", "--out", str(report)], env=env, check=True, capture_output=True
    )
    (folder / "report.json").write_text((report / "results.json").read_text())
    print("saved report", flush=True)


added: list[str] = []
"""Keys only the new snapshot has (new outputs; reported, not counted as differences)."""


def _walk(a, b, where, out, rtol, atol):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k in IGNORED_KEYS:
                continue
            if k not in b:
                out.append(f"{where}/{k}: missing in the new snapshot")
                continue
            if k not in a:
                added.append(f"{where}/{k}")
                continue
            _walk(a[k], b[k], f"{where}/{k}", out, rtol, atol)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            out.append(f"{where}: length {len(a)} -> {len(b)}")
            return
        for i, (x, y) in enumerate(zip(a, b)):
            _walk(x, y, f"{where}[{i}]", out, rtol, atol)
    elif (
        isinstance(a, (int, float))
        and isinstance(b, (int, float))
        and not (isinstance(a, bool) or isinstance(b, bool))
    ):
        if math.isnan(a) and math.isnan(b):
            return
        if not math.isclose(a, b, rel_tol=rtol, abs_tol=atol):
            out.append(f"{where}: {a!r} -> {b!r}")
    elif a != b:
        out.append(f"{where}: {a!r} -> {b!r}"[:300])


def compare(
    old: pathlib.Path, new: pathlib.Path, rtol: float, atol: float, only_common: bool = False
) -> int:
    diffs: list[str] = []
    names = sorted(p.name for p in old.glob("*.json") if (new / p.name).exists() or not only_common)
    numbers = 0
    for name in names:
        a = json.loads((old / name).read_text())
        b = json.loads((new / name).read_text()) if (new / name).exists() else None
        if b is None:
            diffs.append(f"{name}: missing in new snapshot")
            continue
        numbers += _count(a)
        _walk(a, b, name, diffs, rtol, atol)
    for d in diffs:
        print(d)
    kinds = sorted({a.split("/")[-1] for a in added})
    print(
        f"{len(names)} snapshots, {numbers} numbers compared, {len(diffs)} differences; "
        f"{len(added)} keys only in the new snapshot ({', '.join(kinds[:12])}"
        f"{' ...' if len(kinds) > 12 else ''})"
    )
    return 1 if diffs else 0


def _count(x) -> int:
    if isinstance(x, dict):
        return sum(_count(v) for k, v in x.items() if k not in IGNORED_KEYS)
    if isinstance(x, list):
        return sum(_count(v) for v in x)
    return int(isinstance(x, (int, float)) and not isinstance(x, bool))


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__)
    sub = p.add_subparsers(dest="verb", required=True)
    s = sub.add_parser("save")
    s.add_argument("folder", type=pathlib.Path)
    s.add_argument(
        "--only",
        help="comma-separated snapshot names (default: all, and the "
        f"report): {', '.join(COMMANDS)}, report",
    )
    c = sub.add_parser("compare")
    c.add_argument("old", type=pathlib.Path)
    c.add_argument("new", type=pathlib.Path)
    c.add_argument("--rtol", type=float, default=1e-9)
    c.add_argument("--atol", type=float, default=1e-12)
    c.add_argument(
        "--common", action="store_true", help="compare only the snapshots both folders hold"
    )
    a = p.parse_args()
    if a.verb == "save":
        save(a.folder, a.only.split(",") if a.only else None)
        return 0
    return compare(a.old, a.new, a.rtol, a.atol, a.common)


if __name__ == "__main__":
    sys.exit(main())
