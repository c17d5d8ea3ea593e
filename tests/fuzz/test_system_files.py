"""Fuzzed system files (issue 17): every built-in file mutated as data and as text, run by the
command of its kind. Exit 0 with finite JSON, or exit 2 with one line; never a traceback."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings

import magsus
from magsus.systems import detect_kind
from tests.clihelp import builtin_text
from tests.fuzz.checks import run_checked
from tests.fuzz.mutations import (
    DATA_OPS,
    EXAMPLES,
    TEXT_OPS,
    mutated_document,
    mutated_text,
    to_toml,
)

COMMAND = {
    "planar-array": ["lgmss"],
    "radial-bearing": ["bearing"],
    "stereotaxis-helmet": ["mss", "--point", "1", "1", "1", "--direction", "1", "0", "0"],
    "rotor": ["rotor"],
}
FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)


def _command(name: str, path: str) -> list[str]:
    kind = detect_kind(tomllib.loads(builtin_text(name)), name)
    return [*COMMAND[kind], "--system", path, "--json"]


def test_every_kind_has_a_command():
    assert set(COMMAND) == set(magsus.KINDS)


def test_reliability_page_reports_every_class():
    """docs/reliability.md shows the counts of every mutation class the suite draws (run
    the suite with MAGSUS_FUZZ_COUNTS and python -m tests.fuzz.counts after a change)."""
    page = (Path(__file__).resolve().parents[2] / "docs" / "reliability.md").read_text()
    for op in DATA_OPS:
        assert f"| file-data | {op} |" in page, op
    for op in TEXT_OPS:
        assert f"| file-text | {op} |" in page, op


def test_writer_round_trips_every_builtin():
    for name in magsus.builtin_systems():
        doc = tomllib.loads(builtin_text(name))
        assert tomllib.loads(to_toml(doc)) == doc


@pytest.mark.parametrize("name", magsus.builtin_systems())
def test_mutated_data(name, tmp_path, capsys):
    doc = tomllib.loads(builtin_text(name))
    path = tmp_path / "fuzzed.toml"

    @FUZZ
    @given(mutated_document(doc))
    def check(case):
        op, new = case
        path.write_text(to_toml(new), encoding="utf-8")
        run_checked(capsys, _command(name, str(path)), "file-data", op)

    check()


@pytest.mark.parametrize("name", magsus.builtin_systems())
def test_mutated_text(name, tmp_path, capsys):
    path = tmp_path / "fuzzed.toml"

    @FUZZ
    @given(mutated_text(builtin_text(name)))
    def check(case):
        op, data = case
        path.write_bytes(data)
        run_checked(capsys, _command(name, str(path)), "file-text", op)

    check()
