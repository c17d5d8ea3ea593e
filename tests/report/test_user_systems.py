"""The report of the user's own systems (``magsus report --system FILE``, ``magsus.report``):
one section per system with the figures of its kind and its numbers in results.json."""

from __future__ import annotations

import json
import re
import sys
import types

import numpy as np
import pytest

import magsus
from magsus.errors import ConfigError
from magsus.report import Comparison, Section, build_report
from magsus.report.model import Figure
from magsus.report.systems import SystemOptions, system_section

from .conftest import FILES

MIN_FIGURES = {"radial-bearing": 3, "planar-array": 4, "stereotaxis-helmet": 4, "rotor": 3}
"""Figures each kind's section must have (the issue asks for at least two)."""


def _sections(folder):
    return json.loads((folder / "results.json").read_text())["systems"]


@pytest.mark.slow
def test_four_user_systems_get_a_section_each(user_report):
    """Acceptance: a bearing, a planar array, a helmet and a rotor written for the tests each
    get a section naming the system and its file, with their figures on disk and their
    numbers in results.json."""
    folder, seconds = user_report
    print(f"user-system report of four systems: {seconds:.1f} s")
    res = json.loads((folder / "results.json").read_text())
    assert res["studies"] == {}  # no built-in study unless asked for
    secs = _sections(folder)
    assert len(secs) == 4
    page = (folder / "index.html").read_text()
    by_kind = {s["data"]["kind"]: (title, s) for title, s in secs.items()}
    assert set(by_kind) == set(FILES)
    for kind, (title, s) in by_kind.items():
        path = FILES[kind]
        assert str(path) in title and s["data"]["file"] == str(path)
        assert s["data"]["name"].startswith("test-")
        assert s["data"]["path"] == str(path.resolve())
        assert title.replace("&", "&amp;") in page
        assert len(s["figures"]) >= MIN_FIGURES[kind], (kind, s["figures"], s["notes"])
        for f in s["figures"]:
            png = folder / "figures" / f["filename"]
            assert png.stat().st_size > 5000
            assert f'src="figures/{f["filename"]}"' in page
        assert "interactive" not in s["figures"][0]
        assert s["data"]["analysis" if kind != "stereotaxis-helmet" else "point"]
    bearing = by_kind["radial-bearing"][1]["data"]
    op = bearing["analysis"]["operating_point"]
    assert op["load_capacity_N"] > 0 and len(op["bias_flux_T"]) == 8
    cases = bearing["fault_tolerance"]["cases"]
    assert cases[0]["active"] == "11111111" and cases[0]["load_capacity"] > 0
    curve = bearing["capacity_by_direction"]["file's law (bias 0.5 T)"]
    assert min(curve) == pytest.approx(op["load_capacity_N"], rel=1e-3)
    array = by_kind["planar-array"][1]["data"]
    assert len(array["analysis"]["equilibrium_currents_SI"]) == 7
    assert np.asarray(array["yaw_sweep"]["currents"]).shape[1] == 7
    assert array["field_at_core"]["gradient_T_per_m"][0][2] == pytest.approx(
        array["analysis"]["bxz_equilibrium"]["value"], rel=1e-3
    )  # the equilibrium currents make the lifting gradient at the core
    helmet = by_kind["stereotaxis-helmet"][1]["data"]
    assert len(helmet["point"]["none"]["currents"]) == 6
    assert helmet["statistics"]["samples"] == 2000
    rotor = by_kind["rotor"][1]["data"]
    assert rotor["analysis"]["hopf"] and rotor["branches"][0]["bifurcations"]
    assert rotor["analysis"]["transient"]["outcome"] == "converged"
    manifest = json.loads((folder / ".magsus-report.json").read_text())["files"]
    assert all(f"figures/{f['filename']}" in manifest for s in secs.values() for f in s["figures"])
    assert 'class="score"' not in page  # no reference to compare with: no scoreboard
    assert "plotly" not in page


@pytest.mark.slow
def test_interactive_report_is_offline_and_its_figures_are_valid_plotly(interactive_report):
    """--interactive: plotly.js from the installed package is written beside the page (no
    CDN), and every figure specification is a valid plotly figure."""
    import plotly.graph_objects as go

    page = (interactive_report / "index.html").read_text()
    js = interactive_report / "plotly.min.js"
    assert js.stat().st_size > 1_000_000
    assert '<script src="plotly.min.js"></script>' in page
    assert not re.search(r"""src=["']https?:""", page) and "cdn" not in page.lower()
    specs = re.findall(r'<script type="application/json" id="([^"]+)-spec">(.*?)</script>', page)
    n_figs = sum(len(s["figures"]) for s in _sections(interactive_report).values())
    assert len(specs) == n_figs >= 12
    for div_id, text in specs:
        spec = json.loads(text.replace("<\\/", "</"))
        go.Figure(spec)  # raises on any attribute plotly does not know
        assert f'<div class="iplot" id="{div_id}"' in page
        assert spec["layout"]["title"]["text"]


def test_cli_report_of_one_system(tmp_path, capsys):
    from magsus.cli import main

    out = tmp_path / "rep"
    rc = main(["report", "--system", str(FILES["rotor"]), "--sweep", "0:30000", "--out", str(out)])
    assert rc == 0
    assert f"report written: {out / 'index.html'} (1 sections)" in capsys.readouterr().out
    ((title, sec),) = _sections(out).items()
    assert title == f"test-rotor (rotor, {FILES['rotor']})"
    assert max(sec["data"]["branches"][0]["speed_rpm"]) > 29000.0
    assert sec["data"]["analysis"]["hopf"] == []  # its Hopf point (41108 rpm) is beyond 30000


def test_cli_help_says_what_system_and_builtin_do(capsys):
    from magsus.cli import main

    with pytest.raises(SystemExit):
        main(["report", "--help"])
    text = capsys.readouterr().out
    for flag in ("--system FILE", "--builtin", "--interactive", "--point", "--basin N"):
        assert flag in text
    assert "built-in studies only when --builtin" in " ".join(text.split())


def test_cli_errors_name_the_option(tmp_path, capsys):
    from magsus.cli import main

    assert (
        main(
            [
                "report",
                "--system",
                str(FILES["rotor"]),
                "--basin",
                "1",
                "--out",
                str(tmp_path / "r"),
            ]
        )
        == 2
    )
    assert "--basin must be at least 2" in capsys.readouterr().err
    bad = tmp_path / "bad.toml"
    bad.write_text('kind = "rotor"\n[rotor]\nmass = -1.0\n')
    assert main(["report", "--system", str(bad), "--out", str(tmp_path / "r2")]) == 2
    assert "bad.toml" in capsys.readouterr().err
    assert not (tmp_path / "r2").exists()  # a bad file stops the report before any work


def test_front_door_report(tmp_path):
    """magsus.report(systems, out=...) is the front door (the report package is callable)."""
    index = magsus.report(str(FILES["planar-array"]), out=tmp_path / "rep")
    assert index == (tmp_path / "rep" / "index.html").resolve()
    assert callable(magsus.report) and magsus.report.build_report is build_report
    (sec,) = _sections(tmp_path / "rep").values()
    assert sec["data"]["kind"] == "planar-array" and len(sec["figures"]) == 4
    with pytest.raises(ConfigError, match="basin"):
        magsus.report([], out=tmp_path / "x", basin=0)


def test_built_in_names_and_loaded_systems_work_too(tmp_path):
    """--system takes a built-in name as well; a single magnet (no speed) says why it has
    no speed figures."""
    sec = system_section(magsus.load("single-magnet"), "single-magnet", tmp_path)
    assert sec.title.endswith("(rotor, single-magnet)")
    assert len(sec.figures) == 1 and "no spin speed" in sec.notes[0]
    sections = build_report(tmp_path / "rep", systems=[magsus.load(FILES["rotor"])], builtin=False)
    assert sections[0].title == "test-rotor (rotor, given from Python)"


def test_bearing_without_operating_point_says_what_is_missing(tmp_path):
    text = FILES["radial-bearing"].read_text()
    f = tmp_path / "plain.toml"
    f.write_text(text[: text.index("[operating_point]")])
    sec = system_section(magsus.load(f), str(f), tmp_path)
    notes = " ".join(sec.notes)
    assert "no operating point" in notes and "b_sat" in notes
    assert sec.data["analysis"]["W"] is not None  # the standard analysis is still there


def test_options_are_checked():
    for kw, word in (
        ({"point_m": (0.0, 1.0)}, "point_m"),
        ({"direction": (0.0, 0.0, 0.0)}, "direction"),
        ({"speed_rpm": -1.0}, "speed_rpm"),
        ({"sweep_rpm": (100.0, 10.0)}, "sweep_rpm"),
        ({"basin": 1}, "basin"),
        ({"max_failed": -1}, "max_failed"),
    ):
        with pytest.raises(ConfigError) as exc:
            SystemOptions(**kw)
        assert exc.value.param == word


def test_closed_loop_hook(tmp_path, monkeypatch):
    """A bearing gets the closed-loop part of magsus.report.closed_loop when that module
    exists (the hook for the bearing closed loop)."""
    fake = types.ModuleType("magsus.report.closed_loop")
    calls = []

    def closed_loop_section(bearing, figdir):
        calls.append(bearing.name)
        return Section(
            "closed loop",
            "loop stable",
            comparisons=(Comparison("margin", 1.0, 1.0, "exact", True),),
            figures=(Figure("cl.png", "closed loop"),),
            data={"x": 1},
        )

    fake.closed_loop_section = closed_loop_section
    monkeypatch.setitem(sys.modules, "magsus.report.closed_loop", fake)
    from magsus.report.system_bearing import closed_loop
    from magsus.report.systems import Context
    from magsus.studies.parts import Part

    part = Part()
    closed_loop(magsus.load(FILES["radial-bearing"]), Context(tmp_path, "s", SystemOptions()), part)
    assert calls and part.figures[0].filename == "cl.png" and part.data["closed_loop"] == {"x": 1}
    assert part.comparisons[0].quantity == "margin" and part.notes == ["closed loop: loop stable"]


def test_rotor_basin_when_asked(tmp_path):
    """The basin picture appears when asked (--basin N) and its numbers are in the data."""
    opts = SystemOptions(basin=3, sweep_rpm=(0.0, 20000.0), workers=1)
    sec = system_section(magsus.load(FILES["rotor"]), "rotor.toml", tmp_path, opts)
    assert [f.filename.rsplit("_", 1)[-1] for f in sec.figures][-1] == "basin.png"
    basin = sec.data["analysis"]["basin"]
    assert np.asarray(basin["outcome"]).shape == (3, 3) and 0 <= basin["converged_fraction"] <= 1


def test_user_systems_and_built_in_studies_mix(tmp_path, monkeypatch):
    """--system with --builtin: the user's sections first, then the studies; results.json
    keeps them apart and the scoreboard counts the studies' comparisons."""
    from magsus.report import build

    study = types.ModuleType("fake")

    def report_section(figdir, progress):
        return Section("Fake study", comparisons=(Comparison("x", 1.0, 1.0, "exact", True),))

    study.report_section = report_section
    monkeypatch.setattr(build, "discover_studies", lambda: [study])
    seen = []
    sections = build_report(
        tmp_path / "rep",
        on_start=lambda title, k, n: seen.append((title, k, n)),
        systems=[str(FILES["planar-array"])],
        builtin=True,
    )
    assert [s.title for s in sections] == [
        f"test-array (planar array, {FILES['planar-array']})",
        "Fake study",
    ]
    assert [k for _, k, n in seen] == [0, 1] and {n for _, _, n in seen} == {2}
    res = json.loads((tmp_path / "rep" / "results.json").read_text())
    assert list(res["studies"]) == ["Fake study"] and len(res["systems"]) == 1
    page = (tmp_path / "rep" / "index.html").read_text()
    assert page.index('<section id="s0">') < page.index('<section id="s1">')
    assert '<td><a href="#s1-within">1</a></td>' in page and 'href="#s0-' not in page
