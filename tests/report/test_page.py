"""The report builder: one section per study, atomic replacement, machine-readable JSON."""

import json
import types

import numpy as np
import pytest

from magsus.report import Comparison, Figure, Section, Table, build
from magsus.results import to_json


def _fake_study(fail=False):
    mod = types.ModuleType("fake")

    def report_section(figdir, progress):
        progress("working")
        if fail:
            raise RuntimeError("boom")
        from magsus.plotting import new_figure, save

        fig, ax = new_figure()
        ax.plot([0, 1], [0, 1])
        name = save(fig, figdir / "fake.png")
        return Section(
            title="Fake study",
            summary="a <test> study",
            comparisons=(Comparison("x", 1.0, 1.0, "exact", True, "m"),),
            tables=(Table("t", ("a", "b"), ((1, 2.5),)),),
            figures=(Figure(name, "a line"),),
            data={"arr": np.arange(3), "z": 1 + 2j, "nan": float("nan")},
        )

    mod.report_section = report_section
    mod.REPORT_TITLE = "Fake"
    return mod


def test_report_written(tmp_path, monkeypatch):
    monkeypatch.setattr(build, "discover_studies", lambda: [_fake_study()])
    out = tmp_path / "rep"
    secs = build.build_report(out)
    assert len(secs) == 1
    html = (out / "index.html").read_text()
    assert "Fake study" in html and "a &lt;test&gt; study" in html
    assert "figures/fake.png" in html
    assert (out / "figures" / "fake.png").stat().st_size > 1000
    res = json.loads((out / "results.json").read_text())
    d = res["studies"]["Fake study"]["data"]
    assert d["arr"] == [0, 1, 2] and d["z"] == {"real": 1.0, "imag": 2.0} and d["nan"] is None


def test_failed_build_leaves_previous_report(tmp_path, monkeypatch):
    out = tmp_path / "rep"
    monkeypatch.setattr(build, "discover_studies", lambda: [_fake_study()])
    build.build_report(out)
    before = (out / "index.html").read_text()
    monkeypatch.setattr(build, "discover_studies", lambda: [_fake_study(fail=True)])
    with pytest.raises(RuntimeError):
        build.build_report(out)
    assert (out / "index.html").read_text() == before
    leftovers = [p.name for p in tmp_path.iterdir() if p.name != "rep"]
    assert leftovers == []


def test_to_json_handles_numpy():
    s = to_json({"a": np.float64(1.5), "b": np.array([[1, 2]]), "c": float("inf")})
    assert json.loads(s) == {"a": 1.5, "b": [[1, 2]], "c": "inf"}


def test_scoreboard_counts_and_wide_figures(tmp_path):
    """The page opens with a scoreboard (within / outside / not comparable per study, and
    the totals; the counts link to the rows they count), each section states its tally, a
    wide figure sits in a scroll box and links to the full-size image, rows outside tolerance
    are shown open and the rest collapsed, and round-off prints as an order of magnitude."""
    from magsus.plotting import new_figure, save
    from magsus.report.html import fmt, render_html
    from magsus.report.model import tally

    fig, _ = new_figure(size=(14.0, 4.0))
    wide = save(fig, tmp_path / "wide.png")
    a = Section(
        "A",
        "s",
        comparisons=(
            Comparison("x", 1.0, 1.0, "exact", True),
            Comparison("y", 2.0, 1.0, "exact", False),
            Comparison("z", 3.0, None, "", None),
        ),
        figures=(Figure(wide, "wide one"),),
    )
    b = Section(
        "B",
        "s",
        comparisons=(
            Comparison("x", 1.0, 1.0, "exact", True),
            Comparison("w", 1.0, 1.0, "exact", np.bool_(True)),
        ),
    )
    assert tally(a) == (1, 1, 1) and tally(b) == (2, 0, 0)  # numpy bools count too
    page = render_html([a, b], 1.0, tmp_path)
    assert "<td><b>1</b></td><td><b>3</b></td><td><b>1</b></td>" in page  # out, within, n/a
    assert (
        "3 comparisons with the reference: 1 within tolerance, 1 outside, 1 not comparable"
    ) in page
    assert '<td><a href="#s0-outside">1</a></td>' in page
    assert '<div id="s0-outside"><h3>1 outside tolerance</h3>' in page
    assert '<details id="s0-within"><summary>1 within tolerance</summary>' in page
    assert 'id="s0-outside-0"' in page and 'id="s1-within-1"' in page
    assert '<figure class="wide"><div class="scroll"><a href="figures/wide.png">' in page
    assert '(<a href="figures/wide.png">full size</a>)' in page
    assert "name='viewport'" in page
    assert page.index('class="score"') < page.index('<section id="s0">')
    assert fmt(-1.6354e-17) == "-1.6e-17" and fmt(0.290717) == "0.290717"
