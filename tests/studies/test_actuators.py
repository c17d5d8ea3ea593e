"""The "Quadratic actuators" report section builds and its comparisons hold."""

import json

import pytest

from magsus.report import build
from magsus.studies import actuators as study


def test_report_section_builds(tmp_path, monkeypatch):
    monkeypatch.setattr(build, "discover_studies", lambda: [study])
    secs = build.build_report(tmp_path / "rep")
    assert len(secs) == 1 and secs[0].title == study.REPORT_TITLE
    res = json.loads((tmp_path / "rep" / "results.json").read_text())
    comps = res["studies"][study.REPORT_TITLE]["comparisons"]
    assert len(comps) >= 20
    # every comparison agrees; the two misprinted Appendix A entries are compared with
    # their repaired values and say so
    bad = [c["quantity"] for c in comps if c["ok"] is False]
    assert bad == []
    repaired = [c for c in comps if "(repaired)" in c["quantity"]]
    assert len(repaired) == 2 and all(
        "print error" in c["note"] or "in print" in c["note"] for c in repaired
    )
    assert (tmp_path / "rep" / "figures" / "actuators_pencil.png").exists()


def test_semidefinite_intervals_of_the_pencil_figure():
    """The interval the pencil figure shades: with coils 00000111 of the symmetric 8-pole
    bearing the pencil cos(t) M1 + sin(t) M2 is semidefinite for t in (72.6, 152.4) deg
    (Theorem 5.1 fails); with 00001111 and for the asymmetric 6-pole bearing never.  Checked
    against a dense sample of the smallest/largest eigenvalues."""
    import numpy as np

    from magsus.actuators.circuit import asymmetric_six_pole, symmetric_radial_bearing
    from magsus.inverse.faults import parse_active
    from magsus.studies.actuators import semidefinite_intervals

    M8 = symmetric_radial_bearing(8).M()

    def reduced(act):
        keep = np.flatnonzero(parse_active(act, 8))
        return M8[:, keep][:, :, keep]

    iv = semidefinite_intervals(reduced("00000111"))
    assert len(iv) == 1 and iv[0][0] == pytest.approx(72.6, abs=0.1)
    assert iv[0][1] == pytest.approx(152.4, abs=0.1)
    assert semidefinite_intervals(reduced("00001111")) == []
    assert semidefinite_intervals(asymmetric_six_pole().M()) == []
    M = reduced("00000111")
    for t in np.radians(np.linspace(0.5, 179.5, 359)):
        ev = np.linalg.eigvalsh(np.cos(t) * M[0] + np.sin(t) * M[1])
        semi = ev.min() >= -1e-12 * np.abs(ev).max() or ev.max() <= 1e-12 * np.abs(ev).max()
        inside = iv[0][0] < np.degrees(t) < iv[0][1]
        assert semi == inside, np.degrees(t)
