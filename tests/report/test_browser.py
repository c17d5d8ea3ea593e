"""The report in a real browser: headless Chromium (the Debian package ``chromium``, driven by
playwright; ``.ci/run`` installs it in CI) opens a report of user systems at 1400 px and at
400 px. The page has no horizontal overflow outside its scroll containers, every image
loads, every internal link has a target, the console shows no error, nothing is fetched from
outside the report folder, and the interactive page draws all its plots. The screenshots stay
in the report folder (``DIR/screenshots/``).

Skipped where no Chromium binary is installed (CI installs one, so there it runs).
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from .browser import WIDTHS, check_page, chromium, launch

pytestmark = pytest.mark.slow

SCREENSHOTS = os.environ.get("MAGSUS_SCREENSHOTS")
"""A folder to copy the reports and their screenshots into (for looking at them by hand)."""


@pytest.fixture(scope="module")
def browser():
    if chromium() is None:
        if os.environ.get("CI"):
            pytest.fail("no Chromium in CI: .ci/run installs the Debian package chromium")
        pytest.skip("no Chromium binary (apt-get install chromium)")
    sync_api = pytest.importorskip("playwright.sync_api")
    with sync_api.sync_playwright() as pw:
        b = launch(pw)
        yield b
        b.close()


def _keep(folder: Path, name: str) -> None:
    if SCREENSHOTS:
        dest = Path(SCREENSHOTS) / name
        shutil.rmtree(dest, ignore_errors=True)
        shutil.copytree(folder, dest)


def _assert_clean(found: dict, width: int) -> None:
    assert found["client_width"] == width
    assert found["scroll_width"] <= width, found
    assert found["overflow"] == [], found["overflow"]
    assert found["broken_images"] == [], found["broken_images"]
    assert found["missing_targets"] == [], found["missing_targets"]
    assert found["console_errors"] == [], found["console_errors"]
    assert found["outside_requests"] == [], found["outside_requests"]
    for shot in found["screenshots"]:
        assert Path(shot).stat().st_size > 10_000


@pytest.mark.parametrize("name", list(WIDTHS))
def test_static_report_in_chromium(browser, user_report, name):
    folder, _ = user_report
    found = check_page(browser, folder, name, WIDTHS[name])
    _assert_clean(found, WIDTHS[name])
    assert found["images"] >= 14 and found["plots"] == 0
    _keep(folder, "static")


@pytest.mark.parametrize("name", list(WIDTHS))
def test_interactive_report_draws_its_plots(browser, interactive_report, name):
    found = check_page(browser, interactive_report, f"{name}-interactive", WIDTHS[name])
    _assert_clean(found, WIDTHS[name])
    assert found["plots"] >= 14 and found["plots_drawn"] == found["plots"]
    _keep(interactive_report, "interactive")
