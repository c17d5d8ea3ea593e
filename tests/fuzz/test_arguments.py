"""Fuzzed command lines (issue 17): each command's own options with malformed, extreme,
repeated and missing values. Exit 0 with finite JSON, or exit 2 with one line."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings

from tests.fuzz.checks import run_checked
from tests.fuzz.mutations import EXAMPLES, command_line, commands

PARSERS = commands()


@pytest.mark.parametrize("name", sorted(PARSERS))
def test_fuzzed_arguments(name, capsys):
    @settings(
        max_examples=4 * EXAMPLES,
        deadline=None,
        suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
    )
    @given(command_line(name, PARSERS[name]))
    def check(case):
        kind, argv = case
        run_checked(capsys, argv, f"args-{name}", kind)

    check()
