"""The closed-loop report section (issue 14): the study of the built-in SI 8-pole bearing
(``magsus.studies.closed_loop``, after the reference studies) and
:func:`magsus.report.closed_loop.closed_loop_section` for any bearing with a controller."""

from __future__ import annotations

import time

from magsus.report.build import discover_studies
from magsus.report.closed_loop import closed_loop_section
from magsus.systems.radial_bearing import RadialBearing
from tests.clihelp import builtin_text, written


def test_the_study_section_shows_the_loop_the_steps_and_every_fault_case(tmp_path):
    from magsus.studies import closed_loop

    t0 = time.perf_counter()
    sec = closed_loop.report_section(tmp_path, lambda msg: None)
    seconds = time.perf_counter() - t0
    assert sec.title == closed_loop.REPORT_TITLE
    assert seconds < 120  # about 10 s alone on 2 cores; the budget of the section is 30 s
    names = [f.filename for f in sec.figures]
    for what in ("bode", "nyquist", "sensitivity", "dynamic-stiffness", "steps", "faults"):
        assert any(n.endswith(f"-{what}.png") for n in names), (what, names)
    for f in sec.figures:
        assert (tmp_path / f.filename).stat().st_size > 1000
    assert sec.comparisons and all(c.ok for c in sec.comparisons), sec.comparisons
    faults = next(t for t in sec.tables if t.title.startswith("Coil failures"))
    assert len(faults.rows) == 11
    assert [r[6] for r in faults.rows] == ["levitated"] + ["recovered"] * 10
    delays = sec.data["detection_delays_worst_case"]
    assert delays[1]["detection_delay_s"] == 1e-3 and delays[1]["status"] == "recovered"
    assert delays[-1]["status"] == "touchdown"  # 5 ms is too late for three failed coils
    steps = sec.data["step_loads"]["rows"]
    # small loads: the nonlinear simulation is the linear loop; the largest: they part
    assert abs(steps[0]["exact_m"] / steps[0]["linear_m"] - 1) < 0.01
    assert steps[-1]["exact_m"] > 1.2 * steps[-1]["linear_m"]
    assert sec.data["closed_loop"]["iso14839_zone"] == "A"
    assert "zone A" in sec.summary and "Recovers from 10 of 10" in sec.summary


def test_the_study_comes_after_the_reference_studies():
    names = [m.__name__.rsplit(".", 1)[-1] for m in discover_studies()]
    assert names.index("closed_loop") > names.index("rotor")


def test_a_bearing_without_closed_loop_tables_has_no_section(tmp_path):
    from magsus.formats import template

    assert closed_loop_section(RadialBearing.load("sym8"), tmp_path) is None
    plain = RadialBearing.load(written(tmp_path, template("radial-bearing"), "plain.toml"))
    assert closed_loop_section(plain, tmp_path) is None


def test_a_user_bearing_section_without_the_fault_cases(tmp_path):
    text = builtin_text("bearing-sym8-si").replace('name = "sym8-si"', 'name = "my bearing"')
    b = RadialBearing.load(written(tmp_path, text, "mine.toml"))
    sec = closed_loop_section(b, tmp_path, fault_cases=False)
    assert sec.title == "Closed loop: my bearing"
    assert not any(n.filename.endswith("-faults.png") for n in sec.figures)
    assert all(f.filename.startswith("closed-loop-my-bearing-") for f in sec.figures)
    assert "fault_cases" not in sec.data and sec.data["max_step_load"]["step_load_N"] > 0
