"""The counts table of ``docs/reliability.md`` from a ``$MAGSUS_FUZZ_COUNTS`` file::

python -m tests.fuzz.counts fuzz-counts.json
"""

from __future__ import annotations

import collections
import json
import sys


def table(counts: dict) -> str:
    """Markdown: one row per (test, class) with the inputs that exited 0 and 2."""
    rows: dict = collections.defaultdict(lambda: collections.Counter())
    for r in counts["runs"]:
        rows[(r["test"], r["class"])][r["exit"]] += r["inputs"]
    out = [
        "| inputs | class | tried | exit 0 (finite JSON) | exit 2 (one line) |",
        "| --- | --- | ---: | ---: | ---: |",
    ]
    total = collections.Counter()
    for (test, klass), c in sorted(rows.items()):
        out.append(f"| {test} | {klass} | {sum(c.values())} | {c[0]} | {c[2]} |")
        total.update(c)
    out.append(f"| **all** | | **{sum(total.values())}** | **{total[0]}** | **{total[2]}** |")
    return "\n".join(out)


if __name__ == "__main__":
    with open(sys.argv[1], encoding="utf-8") as f:
        print(table(json.load(f)))
