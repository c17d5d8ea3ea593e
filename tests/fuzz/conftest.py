"""The fuzz suite's counts, written to ``$MAGSUS_FUZZ_COUNTS`` (JSON) at the end of a run."""

import json
import os

import pytest

from tests.fuzz.mutations import EXAMPLES, RUNS


@pytest.fixture(scope="session", autouse=True)
def fuzz_counts():
    yield
    path = os.environ.get("MAGSUS_FUZZ_COUNTS")
    if path and RUNS:
        rows = [
            {"test": t, "class": c, "exit": rc, "inputs": n}
            for (t, c, rc), n in sorted(RUNS.items())
        ]
        with open(path, "w", encoding="utf-8") as f:
            json.dump({"examples_per_test": EXAMPLES, "runs": rows}, f, indent=1)
