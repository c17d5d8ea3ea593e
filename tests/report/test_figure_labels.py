"""Figure defects of issue 13, fixed without changing a number: the inset axes of the rotor
loci and transients have labels with units, the power/flux and coil-current figures of the
direct-optimal study name their (non-dimensional) units, and the radial tick labels of the
fault polar plots no longer sit on the curves (their values are in the legend title)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

import magsus.plotting


@pytest.fixture
def captured(monkeypatch, tmp_path):
    """The figures the study functions save (kept open for inspection)."""
    figs = []

    def keep(fig, path, dpi=110):
        figs.append(fig)
        return str(path).rsplit("/", 1)[-1]

    monkeypatch.setattr(magsus.plotting, "save", keep)
    yield figs
    import matplotlib.pyplot as plt

    for f in figs:
        plt.close(f)


def _labels(ax) -> list[str]:
    out = [ax.get_xlabel(), ax.get_ylabel()]
    if hasattr(ax, "get_zlabel"):
        out.append(ax.get_zlabel())
    return out


def test_rotor_loci_inset_has_labels_with_units(captured, tmp_path):
    from magsus.studies.rotor.common import loci_figure

    p = np.linspace(0.0, 30000.0, 12)
    ev = np.stack([[-500 + 0j, -90 + 110j + k, -90 - 110j - k, -3000 + 0j] for k in range(12)])
    loci_figure(
        SimpleNamespace(p=p, eigenvalues=ev), tmp_path / "x.png", (-600, 100), "t", "c", 110
    )
    (fig,) = captured
    main, inset = fig.axes[0], fig.axes[0].child_axes[0]
    assert _labels(main) == ["Re (1/s)", "Im (rad/s)"]
    assert _labels(inset) == ["Re (1/s)", "Im (rad/s)"]


def test_direct_figures_name_their_units(captured, tmp_path):
    from magsus.studies.direct import figures as df
    from magsus.systems.radial_bearing.direct import bearing_setup

    s = np.linspace(0, 1, 5)
    band = {"min": s, "mean": s, "max": s}
    df.figure_power_flux(
        tmp_path, {"power": {"force": s, "direct": band}, "peak_flux": {"direct": band}}
    )
    setup = bearing_setup("sym8", 0.25)
    D = np.column_stack(
        [np.cos(np.linspace(0, 2 * np.pi, 9)), np.sin(np.linspace(0, 2 * np.pi, 9))]
    )
    cur = 0.25 + 0.1 * np.random.default_rng(0).random((9, 5, 8))
    df.figure_coil_surface(tmp_path, setup, cur, D, s, "c.png", "coil 1", hard=False)
    power, surface = captured
    for ax in power.axes:
        assert df.FORCE_UNIT in ax.get_xlabel()
    assert df.CURRENT_UNIT in power.axes[0].get_ylabel()
    a3 = next(ax for ax in surface.axes if hasattr(ax, "get_zlabel"))
    x, y, z = _labels(a3)
    assert df.FORCE_UNIT in x and df.FORCE_UNIT in y and df.CURRENT_UNIT in z


def test_fault_polar_ring_values_are_off_the_curves(captured, tmp_path):
    from magsus.inverse.capacity import load_capacity
    from magsus.reference import meeker1996 as pub
    from magsus.studies.faults import RINGS, _polar_figure
    from magsus.systems.radial_bearing import sym8_model

    model = sym8_model(0.5, 0.5)
    lc = load_capacity(model.stator, pub.APP_A_2_5_W)
    sol = SimpleNamespace(active="01011011", f_max=lc.f_max, W=pub.APP_A_2_5_W)
    cat = SimpleNamespace(unique=[sol], reference_f_max=0.92, relative=lambda s: 31.5)
    _polar_figure(model, cat, tmp_path)
    (fig,) = captured
    ax = fig.axes[0]
    assert all(not t.get_text() for t in ax.get_yticklabels())  # none inside the disc
    assert list(ax.get_yticks()) == [t for t in RINGS if t < ax.get_rmax()]
    title = fig.legends[0].get_title().get_text()
    assert "grid rings at |f| = 0.25, 0.5" in title and "a b_sat^2/mu0" in title
