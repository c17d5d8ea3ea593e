"""Reports of the four test systems of ``tests/report/systems`` (a bearing, a planar array, a
helmet and a rotor written for these tests, not built-ins), built once per test session."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

SYSTEMS = Path(__file__).parent / "systems"
FILES = {
    "radial-bearing": SYSTEMS / "bearing.toml",
    "planar-array": SYSTEMS / "array.toml",
    "stereotaxis-helmet": SYSTEMS / "helmet.toml",
    "rotor": SYSTEMS / "rotor.toml",
}
"""The test systems by kind."""


def _build(out: Path, files, interactive: bool) -> float:
    from magsus.report import build_report
    from magsus.report.systems import SystemOptions

    t0 = time.perf_counter()
    build_report(
        out,
        systems=[str(f) for f in files],
        builtin=False,
        interactive=interactive,
        options=SystemOptions(workers=1),
    )
    return time.perf_counter() - t0


@pytest.fixture(scope="session")
def user_report(tmp_path_factory) -> tuple[Path, float]:
    """The static report of all four test systems: (folder, seconds it took)."""
    out = tmp_path_factory.mktemp("user-report") / "report"
    return out, _build(out, FILES.values(), interactive=False)


@pytest.fixture(scope="session")
def interactive_report(tmp_path_factory) -> Path:
    """The interactive report (plotly) of all four test systems."""
    out = tmp_path_factory.mktemp("interactive-report") / "report"
    _build(out, FILES.values(), interactive=True)
    return out
