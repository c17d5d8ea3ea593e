"""The SI operating point of a radial bearing: stiffness, current gain, bias linearization and
load capacity, against closed forms (ROSS's horseshoe magnet), finite differences of the exact
force and a brute-force search."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from magsus.actuators.circuit import radial_bearing
from magsus.constants import MU0
from magsus.errors import ConfigError, InfeasibleError
from magsus.systems.radial_bearing.model import RadialBearing
from magsus.systems.radial_bearing.operating_point import (
    bias_linearization_columns,
    operating_point,
)

ALPHA = 0.392699081698724  # 22.5 deg, ROSS's default alpha
G0, AG, NW, I0 = 1e-3, 1e-4, 200, 1.0

ROSS_FIXTURE = """
name = "ross-fixture"
description = "four horseshoes at +-22.5 deg about +x, +y, -x, -y (ROSS's test magnet)"
area = 1e-4
turns = 100
gap = 1e-3
{poles}
[operating_point]
bias_currents = [1, -1, 1, -1, 1, -1, 1, -1]
wiring = [[1, 0], [-1, 0], [0, 1], [0, -1], [-1, 0], [1, 0], [0, -1], [0, 1]]
b_sat = 1.2
""".format(
    poles="\n".join(
        f"[[poles]]\nangle_deg = {a}"
        for a in (-22.5, 22.5, 67.5, 112.5, 157.5, 202.5, 247.5, 292.5)
    )
)


@pytest.fixture(scope="module")
def ross(tmp_path_factory):
    f = tmp_path_factory.mktemp("ross") / "ross8.toml"
    f.write_text(ROSS_FIXTURE)
    return RadialBearing.load(f)


def test_ross_fixture_current_gain_and_stiffness_closed_forms(ross):
    """k_i = mu0 nw^2 ag i0 cos(alpha) / g0^2 (ROSS, Schweitzer & Maslen p. 343) to 1e-9;
    the shared-back-iron stiffness is (mu0 a / g0^3) [sum M_j^2 cos^2 th_j - (sum M_j cos
    th_j)^2 / n] = mu0 nw^2 ag i0^2 / g0^3, ROSS's k_s divided by cos(alpha)."""
    op = operating_point(ross)
    ki = MU0 * NW**2 * AG * I0 * np.cos(ALPHA) / G0**2
    ks_ross = MU0 * NW**2 * AG * I0**2 * np.cos(ALPHA) / G0**3
    th = np.deg2rad(ross.angles_deg)
    mmf = 100 * op.bias_currents_A
    shared = (
        MU0
        * AG
        / G0**3
        * (np.sum(mmf**2 * np.cos(th) ** 2) - np.sum(mmf * np.cos(th)) ** 2 / th.size)
    )
    assert op.current_gain_N_per_A == pytest.approx(ki * np.eye(2), rel=1e-9, abs=1e-9 * ki)
    assert op.position_stiffness_N_per_m == pytest.approx(
        shared * np.eye(2), rel=1e-9, abs=1e-9 * shared
    )
    assert shared == pytest.approx(ks_ross / np.cos(ALPHA), rel=1e-12)
    assert op.bias_flux_T == pytest.approx(MU0 * 100 * I0 / G0 * np.array([1, -1] * 4))
    assert np.abs(op.force_N).max() < 1e-12 and op.ok and op.units == "SI"


def test_ross_element_current_gain(ross):
    """Where ROSS is installed, its MagneticBearingElement has our current gain to 1e-9."""
    rs = pytest.importorskip("ross")
    el = rs.MagneticBearingElement(
        n=0, g0=G0, i0=I0, ag=AG, nw=NW, alpha=ALPHA, kp_pid=1.0, kd_pid=0.0
    )
    op = operating_point(ross)
    assert op.current_gain_N_per_A[0, 0] == pytest.approx(el.ki, rel=1e-9)
    assert op.position_stiffness_N_per_m[0, 0] == pytest.approx(-el.ks / np.cos(ALPHA), rel=1e-9)


def _random_bearing(seed: int):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(5, 13))
    ang = np.sort(rng.uniform(0, 360, n))
    while np.min(np.diff(np.r_[ang, ang[0] + 360])) < 8:
        ang = np.sort(rng.uniform(0, 360, n))
    area = rng.uniform(0.5e-4, 2e-4, n)
    turns = rng.uniform(50, 300, n)
    gap = rng.uniform(0.5e-3, 1.5e-3, n)
    circ = radial_bearing(ang.tolist(), area, turns, gap)
    return RadialBearing(circ, "random"), rng.uniform(-2, 2, n), rng


@settings(max_examples=25)
@given(st.integers(0, 2**32 - 1))
def test_stiffness_and_current_gain_are_derivatives_of_the_exact_force(seed):
    """Position stiffness = central difference of f(x) = i' M(x) i (circuit re-solved at the
    displaced rotor) to 1e-6 relative; current gain = a difference in u."""
    bearing, bias, rng = _random_bearing(seed)
    W = rng.normal(size=(bearing.n, 2))
    op = operating_point(bearing, bias_currents=bias, wiring=W)
    h = 1e-7
    for q in range(2):
        x = np.zeros(2)
        x[q] = h
        fp = np.einsum("a,jab,b->j", bias, bearing.circuit.M(x), bias)
        fm = np.einsum("a,jab,b->j", bias, bearing.circuit.M(-x), bias)
        fd = (fp - fm) / (2 * h)
        scale = np.abs(op.position_stiffness_N_per_m).max()
        assert np.abs(fd - op.position_stiffness_N_per_m[:, q]).max() <= 1e-6 * scale
    for m in range(2):
        u = np.zeros(2)
        u[m] = 1e-4
        f = [np.einsum("a,jab,b->j", bias + W @ s, bearing.M, bias + W @ s) for s in (u, -u)]
        fd = (f[0] - f[1]) / 2e-4
        scale = np.abs(op.current_gain_N_per_A).max()
        assert np.abs(fd - op.current_gain_N_per_A[:, m]).max() <= 1e-9 * scale


@settings(max_examples=25)
@given(st.integers(0, 2**32 - 1))
def test_bias_linearization_makes_the_force_linear(seed):
    """f(i_b + W_c f) = f_0 + f for any f (eq. 6.11 with the bias column fixed)."""
    bearing, bias, rng = _random_bearing(seed)
    try:
        Wc = bias_linearization_columns(bearing.M, bias)
    except InfeasibleError:
        return  # some random biases admit no linearization
    f0 = np.einsum("a,jab,b->j", bias, bearing.M, bias)
    for f in rng.normal(size=(5, 2)) * 50:
        i = bias + Wc @ f
        assert np.einsum("a,jab,b->j", i, bearing.M, i) == pytest.approx(
            f0 + f, abs=1e-8 * (1 + np.abs(f).max())
        )


def test_load_capacity_against_brute_force(ross):
    """The capacity (flux limit along the weakest direction) agrees with a bisection on the
    exact peak stator flux over 2000 directions: none is weaker."""
    op = operating_point(ross)
    Vs = ross.stator.Vs
    W, bias, b_sat = op.W, op.bias_currents_A, op.b_sat_T
    aim = np.linalg.pinv(op.current_gain_N_per_A)
    worst = np.inf
    for t in np.linspace(0, 2 * np.pi, 2000, endpoint=False):
        d = np.array([np.cos(t), np.sin(t)])
        lo, hi = 0.0, 1e3
        for _ in range(80):
            s = 0.5 * (lo + hi)
            i = bias + s * W @ aim @ d
            lo, hi = (s, hi) if np.abs(Vs @ i).max() <= b_sat else (lo, s)
        i = bias + lo * W @ aim @ d
        worst = min(worst, float(np.einsum("a,jab,b->j", i, ross.M, i) @ d))
    assert op.load_capacity_N == pytest.approx(worst, rel=1e-6)
    assert np.abs(Vs @ op.coil_current_at_capacity_A).max() == pytest.approx(b_sat, rel=1e-9)
    assert op.force_direction_error_deg < 1e-3  # differential pairs: force along u


def test_flux_bias_pattern_uneven_stiffness_and_bad_input(ross):
    op = operating_point(ross, bias_flux=0.6, bias_pattern="NS", b_sat=1.2)
    assert np.abs(op.bias_flux_T).max() == pytest.approx(0.6)
    sym8 = RadialBearing.load("sym8")
    nnss = operating_point(sym8, bias_flux=0.3, bias_pattern="NNSS")
    assert nnss.units == "nondimensional" and nnss.b_sat_T == 1.0
    assert operating_point(ross, b_sat=0.1).status == "saturated"
    with pytest.raises(ConfigError, match="bias_pattern 'NSN'"):
        operating_point(ross, bias_flux=0.5, bias_pattern="NSN")
    with pytest.raises(ConfigError, match="8 rows"):
        operating_point(ross, wiring=[[1.0, 0.0]])
    with pytest.raises(ConfigError, match="bias_currents must be 8"):
        operating_point(ross, bias_currents=[1.0, 2.0])
    with pytest.raises(ConfigError, match="operating point needs bias_currents"):
        operating_point(sym8)


def test_bias_linearization_of_the_nsns_eight_pole_bearing():
    """The App. A bearing with the NSNS bias of section 9.2 has a bias linearization (the
    standard one): found, and f = u exactly; K_i is the identity in N/N."""
    sym8 = RadialBearing.load("sym8")
    op = operating_point(sym8, bias_flux=0.5, bias_pattern="NSNS")
    assert op.wiring == "bias-linearization" and op.input_unit == "N"
    assert op.current_gain_N_per_A == pytest.approx(np.eye(2), abs=1e-12)
    for f in ([0.3, 0.0], [-0.1, 0.25]):
        i = op.bias_currents_A + op.W @ np.array(f)
        assert np.einsum("a,jab,b->j", i, sym8.M, i) == pytest.approx(f, abs=1e-12)
    # symmetric 8 poles, NSNS: the pull is isotropic
    assert op.position_stiffness_N_per_m == pytest.approx(
        op.position_stiffness_N_per_m[0, 0] * np.eye(2), abs=1e-12
    )
    # its load capacity is that of App. A.1 case 1 (half-width back iron): cos 22.5 deg
    assert op.load_capacity_N == pytest.approx(np.cos(np.pi / 8), rel=1e-9) and not op.notes


TWELVE_SI = """
kind = "radial-bearing"
name = "twelve"
description = "a 12-pole radial bearing of our own, in SI"
area = 3.0e-4
turns = 80
gap = 0.6e-3
{poles}
[operating_point]
bias_flux = 0.4
bias_pattern = "NS"
b_sat = 1.4
coil_resistance = 0.8
""".format(poles="\n".join(f"[[poles]]\nangle_deg = {15 + 30 * j}" for j in range(12)))

TWELVE_APP_A = """
kind = "radial-bearing"
name = "twelve"
units = "nondimensional"
area = 1.0
turns = 1.0
gap = 1.0
{poles}
""".format(poles="\n".join(f"[[poles]]\nangle_deg = {15 + 30 * j}" for j in range(12)))


def _strict(capsys):
    import json

    return json.loads(capsys.readouterr().out)


@pytest.mark.slow
def test_twelve_pole_si_bearing_faults_and_direct_law_match_the_app_a_form(tmp_path, capsys):
    """A 12-pole SI bearing runs --faults --max-failed 2 and --direct-optimal with SI
    results, and its non-dimensional figures equal those of the same bearing written in
    Appendix A form."""
    from magsus.cli import main

    si, nd = tmp_path / "twelve.toml", tmp_path / "twelve-app-a.toml"
    si.write_text(TWELVE_SI)
    nd.write_text(TWELVE_APP_A)
    scale = 3.0e-4 * 1.4**2 / MU0  # a b_sat^2 / mu0, N
    for f in (si, nd):
        assert (
            main(
                [
                    "bearing",
                    "--system",
                    str(f),
                    "--faults",
                    "--max-failed",
                    "2",
                    "--fault-starts",
                    "8",
                    "--fault-workers",
                    "1",
                    "--json",
                ]
            )
            == 0
        )
        if f == si:
            a = _strict(capsys)
        else:
            b = _strict(capsys)
    assert len(a["fault_cases"]) == len(b["fault_cases"]) >= 3
    for ca, cb in zip(a["fault_cases"], b["fault_cases"]):
        assert ca["active"] == cb["active"]
        assert ca["f_max"] == pytest.approx(cb["f_max"], rel=1e-9)
        assert ca["load_capacity_N"] == pytest.approx(cb["f_max"] * scale, rel=1e-9)
    assert a["reference_load_capacity_N"] == pytest.approx(a["reference_f_max"] * scale)
    assert "load_capacity_N" not in b["fault_cases"][0]
    for f in (si, nd):
        assert (
            main(
                [
                    "bearing",
                    "--system",
                    str(f),
                    "--direct-optimal",
                    "--bias",
                    "0.25",
                    "--saturation",
                    "none",
                    "--directions",
                    "24",
                    "--json",
                ]
            )
            == 0
        )
        if f == si:
            da = _strict(capsys)
        else:
            db = _strict(capsys)
    assert da["saturation_force"]["minimum"] == pytest.approx(
        db["saturation_force"]["minimum"], rel=1e-9
    )
    assert da["si"]["saturation_force_N"] == pytest.approx(
        db["saturation_force"]["minimum"] * scale, rel=1e-9
    )
    current = 0.6e-3 * 1.4 / (MU0 * 80)
    assert da["si"]["bias_currents_A"] == pytest.approx(
        [v * current for v in db["bias_vector"]], rel=1e-12
    )
    assert "si" not in db


def test_an_si_bearing_without_b_sat_is_refused_for_faults(tmp_path, capsys):
    from tests.clihelp import run_bad

    f = tmp_path / "t.toml"
    f.write_text(TWELVE_SI.replace("b_sat = 1.4\n", ""))
    err = run_bad(capsys, ["bearing", "--system", str(f), "--faults"])
    assert "--b-sat" in err and "non-dimensional form of App. A" in err


def _pd(kp=6000.0, kd=8.0, wf=2 * np.pi * 2000):
    import control

    return control.tf([kd * wf + kp, kp * wf], [1.0, wf])  # kp + kd s wf / (s + wf)


def test_bearing_coefficients_at_zero_frequency(ross):
    """k(w -> 0) = K_i C(0) - K_x and c(w -> 0) = K_i C'(0) (the controller's DC gain and
    its derivative gain), the ROSS sign (F = -(k + j w c) x)."""
    from magsus.interop.ross import bearing_coefficients

    op = operating_point(ross)
    C = _pd()
    co = bearing_coefficients(op, C, [1e-6, 1e-5])
    k0 = op.current_gain_N_per_A * np.real(C(0)) - op.position_stiffness_N_per_m
    assert co["kxx"][0] == pytest.approx(k0[0, 0], rel=1e-9)
    assert co["kyy"][0] == pytest.approx(k0[1, 1], rel=1e-9)
    assert abs(co["kxy"][0]) <= 1e-9 * abs(k0[0, 0])
    assert co["cxx"][0] == pytest.approx(op.current_gain_N_per_A[0, 0] * 8.0, rel=1e-6)
    with pytest.raises(ConfigError, match="positive angular frequencies"):
        bearing_coefficients(op, C, [0.0, 1.0])


def test_ross_elements(ross):
    """With the extra installed: ROSS's own magnet becomes a MagneticBearingElement with our
    k_i (to 1e-9); another layout a BearingElement whose 0 Hz coefficients are K_i C(0) - K_x."""
    rs = pytest.importorskip("ross")
    from magsus.systems.radial_bearing import analyze_bearing

    res = analyze_bearing(ross)
    el = res.to_ross(3, _pd())
    assert isinstance(el, rs.MagneticBearingElement) and el.n == 3
    assert el.ki == pytest.approx(res.operating_point.current_gain_N_per_A[0, 0], rel=1e-9)
    assert -el.ks / np.cos(ALPHA) == pytest.approx(
        res.operating_point.position_stiffness_N_per_m[0, 0], rel=1e-9
    )
    twelve = RadialBearing.load(_written_twelve())
    r12 = analyze_bearing(twelve)
    C = _pd(kp=1.0e6 / 1.0, kd=300.0)
    e12 = r12.to_ross(0, C, frequencies=[1e-3, 10.0, 100.0])
    assert isinstance(e12, rs.BearingElement) and not isinstance(e12, rs.MagneticBearingElement)
    op = r12.operating_point
    k0 = op.current_gain_N_per_A[0, 0] * np.real(C(1e-3j)) - op.position_stiffness_N_per_m[0, 0]
    assert e12.kxx[0] == pytest.approx(k0, rel=1e-9)


def _written_twelve():
    import tempfile

    f = Path(tempfile.mkdtemp()) / "twelve.toml"
    f.write_text(TWELVE_SI)
    return f
