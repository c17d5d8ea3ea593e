"""The bearing axis loop (issue 14, part 1): closed-loop poles against the closed form of the
PD-controlled rigid mass, margins and sensitivity peak against an independent dense frequency
sweep in numpy, the ISO 14839-3 zones at their boundaries, the controller types, the dynamic
stiffness, the CLI and its JSON keys, and bad input named by parameter or file key.

Tolerances: poles 1e-9 relative; sensitivity peak and gain margins 0.1 dB and the phase margin
0.1 deg against a sweep of 200 000 points per decade (the acceptance of the issue).
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from magsus.cli import main
from magsus.dynamics.controllers import lqr_pd, pid, transfer_function
from magsus.dynamics.loop import Loop, RigidMass, lag, sensor
from magsus.dynamics.margins import ISO_ZONE_LIMITS, analyze_loop, db, iso14839_zone
from magsus.errors import ConfigError
from magsus.systems.radial_bearing import RadialBearing
from magsus.systems.radial_bearing.closed_loop import closed_loop, loop_settings
from tests.clihelp import builtin_text, run_bad, written

SI8 = "bearing-sym8-si"

ONE_AXIS = """kind = "radial-bearing"
name = "one-axis"
units = "SI"
directions = ["x"]
area = 4e-4
turns = 100
gap = 5e-4
[[poles]]
gap_gradient = [-1.0]
[[poles]]
gap_gradient = [1.0]
[[poles]]
gap_gradient = [0.0]
area = 8e-4
[operating_point]
bias_currents = [2.0, 2.0, -2.0]
b_sat = 1.2
[plant]
mass = 2.0
[controller]
type = "pid"
kp = 3e6
kd = 2000.0
"""
"""A one-axis actuator: two opposed poles and a flux-return pole whose gap does not change."""


def ideal_si8(tmp_path, controller: str) -> str:
    """The built-in SI 8-pole bearing without [amplifier] and [sensor] (ideal), with the
    given [controller] table."""
    text = builtin_text(SI8)
    text = re.sub(r"(?ms)^\[amplifier\].*?(?=^\[)", "", text)
    text = re.sub(r"(?ms)^\[sensor\].*?(?=^\[)", "", text)
    text = re.sub(r"(?ms)^\[controller\].*\Z", controller, text)
    assert "[amplifier]" not in text and "[sensor]" not in text
    return written(tmp_path, text, "ideal.toml")


def close(a, b, rtol=1e-9):
    """Every pole of ``a`` matches one of ``b`` (each used once) to ``rtol`` relative."""
    a, rest = list(np.asarray(a, complex)), list(np.asarray(b, complex))
    assert len(a) == len(rest)
    for z in a:
        j = int(np.argmin([abs(z - w) for w in rest]))
        assert abs(z - rest[j]) <= rtol * abs(rest[j]), (z, rest[j], a, b)
        rest.pop(j)


# ----------------------------------------------------------------- closed form (PD)
def test_one_axis_pd_poles_match_the_closed_form(tmp_path):
    """m s^2 + k_i k_d s + (k_i k_p - k_s) = 0 with an ideal amplifier and sensor."""
    res = closed_loop(written(tmp_path, ONE_AXIS, "axis.toml"))
    ks, ki = res.stiffness_N_per_m[0, 0], res.current_gain[0, 0]
    assert res.stiffness_N_per_m.shape == (1, 1) and ks > 0
    roots = np.roots([2.0, ki * 2000.0, ki * 3e6 - ks])
    close(res.analysis.complex_poles, roots)
    assert res.analysis.stable


def test_sym8_si_pd_poles_are_the_closed_form_on_each_axis(tmp_path):
    """The two axes of the symmetric bearing (isotropic K_x, K_i = I): each root twice."""
    f = ideal_si8(tmp_path, '[controller]\ntype = "pid"\nkp = 2.5e6\nkd = 4500.0\n')
    res = closed_loop(f)
    Kx = res.stiffness_N_per_m
    assert abs(Kx[0, 1]) < 1e-12 * Kx[0, 0] and abs(Kx[0, 0] / Kx[1, 1] - 1) < 1e-12
    ks, ki = Kx[0, 0], res.current_gain[0, 0]
    r = np.roots([5.0, ki * 4500.0, ki * 2.5e6 - ks])
    close(res.analysis.complex_poles, np.r_[r, r])


@settings(max_examples=25)
@given(
    m=st.floats(0.1, 100.0),
    ks=st.floats(1e4, 1e7),
    ki=st.floats(0.1, 100.0),
    ratio=st.floats(1.2, 5.0),
    zeta=st.floats(0.05, 0.9),
)
def test_pd_closed_form_property(m, ks, ki, ratio, zeta):
    kp = ratio * ks / ki
    kd = 2 * zeta * np.sqrt(m * (ki * kp - ks)) / ki
    loop = Loop(RigidMass(m, [[ks]], [[ki]]), pid(kp, 0.0, kd))
    close(loop.poles(), np.roots([m, ki * kd, ki * kp - ks]))


def test_tuned_pd_gives_the_target_stiffness_and_damping(tmp_path):
    f = ideal_si8(tmp_path, '[controller]\ntype = "tune"\nstiffness = 1.0e6\ndamping = 3000.0\n')
    res = closed_loop(f)
    r = np.roots([5.0, 3000.0, 1.0e6])
    close(res.analysis.complex_poles, np.r_[r, r])
    dyn = res.dynamic_stiffness  # at 1 Hz the PD's stiffness is the target (no filter)
    assert abs(dyn["kxx"][0] / 1.0e6 - 1) < 1e-9 and abs(dyn["cxx"][0] / 3000.0 - 1) < 1e-9


def test_lqr_poles_are_those_of_the_state_feedback():
    import control

    P = RigidMass(5.0, np.diag([1.0e6, 1.2e6]), np.eye(2))
    c = lqr_pd(P, 1e-4, 0.05, 200.0)
    A, B = P.matrices()
    K, _, ev = control.lqr(A, B, np.diag([1e8, 1e8, 400.0, 400.0]), np.eye(2) / 200.0**2)
    np.testing.assert_allclose(c.gains["K"], K, rtol=1e-9)
    close(Loop(P, c).poles(), ev)


def test_a_transfer_function_controller_equals_the_pid_it_spells():
    """kp + ki/s + kd s wd/(s + wd) written as one fraction gives the same loop."""
    kp, ki, kd, wd = 2.5e6, 1.5e7, 4500.0, 2 * np.pi * 3000.0
    num = np.polyadd(np.polymul([kp, ki], [1.0, wd]), [kd * wd, 0.0, 0.0])
    den = np.polymul([1.0, 0.0], [1.0, wd])
    P = RigidMass(5.0, [[1.03e6]], [[1.0]])
    a = analyze_loop(Loop(P, pid(kp, ki, kd, 3000.0), lag(2000.0), sensor(1e4, 5e-5)))
    b = analyze_loop(Loop(P, transfer_function(num, den), lag(2000.0), sensor(1e4, 5e-5)))
    close(a.complex_poles, b.complex_poles, 1e-7)
    assert abs(a.sensitivity_peak / b.sensitivity_peak - 1) < 1e-9
    assert abs(a.phase_margin_deg - b.phase_margin_deg) < 1e-7
    # an improper PD as a transfer function: kd s + kp
    c = transfer_function([4500.0, 2.5e6], [1.0])
    close(Loop(P, c).poles(), np.roots([5.0, 4500.0, 2.5e6 - 1.03e6]))


# ----------------------------------------------------------------- the dense sweep
def pade2(s, tau):
    """The (2, 2) Pade approximant of exp(-s tau), written out."""
    x = s * tau
    return (1 - x / 2 + x * x / 12) / (1 + x / 2 + x * x / 12)


def dense_margins(m, ks, ki, kp, kint, kd, fd, fa, fs, tau, per=200_000):
    """Peak |S| (dB, Hz), gain margins (dB), the phase margin (deg) and the lowest frequency
    swept (Hz) of the SISO loop from
    a plain numpy sweep (no python-control, no refinement) from 0.1 Hz (or a decade below the
    PID's low-frequency phase crossover, sqrt(ki/kd)) to 1 MHz."""
    lo = -1.0
    if kint:
        lo = min(lo, np.log10(np.sqrt(kint / kd) / (2 * np.pi)) - 1.0)
    decades = (lo, 6.0)
    f = np.logspace(*decades, int(per * (decades[1] - decades[0])))
    s = 2j * np.pi * f
    wd, wa, ws = 2 * np.pi * fd, 2 * np.pi * fa, 2 * np.pi * fs
    C = kp + kint / s + kd * wd * s / (s + wd)
    L = C * (ws / (s + ws)) * pade2(s, tau) * ki / (m * s * s - ks) * (wa / (s + wa))
    S = 1 / (1 + L)
    j = int(np.argmax(np.abs(S)))
    gms = []
    im = L.imag
    for i in np.flatnonzero(np.sign(im[:-1]) != np.sign(im[1:])):
        if L[i].real < 0:
            t = im[i] / (im[i] - im[i + 1])
            gms.append(-db(abs(L[i] + t * (L[i + 1] - L[i]))))
    if kint == 0:  # the loop is finite, real and negative at w = 0
        gms.append(-db(kp * ki / ks))
    mag = np.log(np.abs(L))
    pms = []
    for i in np.flatnonzero(np.sign(mag[:-1]) != np.sign(mag[1:])):
        t = mag[i] / (mag[i] - mag[i + 1])
        ph = np.degrees(np.angle(L[i]) + t * np.angle(L[i + 1] / L[i]))
        pms.append((ph + 180.0) % 360.0 - (360.0 if (ph + 180.0) % 360.0 > 180 else 0.0))
    return db(abs(S[j])), f[j], sorted(gms), min(pms), f[0]


def engine(m, ks, ki, kp, kint, kd, fd, fa, fs, tau):
    P = RigidMass(m, [[ks]], [[ki]])
    return analyze_loop(Loop(P, pid(kp, kint, kd, fd), lag(fa), sensor(fs, tau)))


def check_against_sweep(*p):
    a = engine(*p)
    pk_db, pk_hz, gms, pm, f_lo = dense_margins(*p)
    assert a.stable
    assert abs(a.sensitivity_peak_db - pk_db) <= 0.1
    assert a.sensitivity_peak_db >= pk_db - 1e-9  # the refined peak is never below the grid's
    if pk_hz > f_lo * 1.001:
        assert abs(a.sensitivity_peak_hz / pk_hz - 1) < 1e-3
    else:  # |S| falls from w = 0: the peak is the low-frequency limit
        assert a.sensitivity_peak_hz <= pk_hz
    ups = [g for g in gms if g > 0]
    downs = [g for g in gms if g < 0]
    assert abs(a.gain_margin_upper_db - min(ups)) <= 0.1
    assert abs(a.gain_margin_lower_db - max(downs)) <= 0.1
    assert abs(abs(a.gain_margin_db) - min(abs(g) for g in gms)) <= 0.1
    assert abs(a.phase_margin_deg - pm) <= 0.1
    return a


def test_built_in_margins_agree_with_a_dense_numpy_sweep():
    res = closed_loop(SI8)
    c = RadialBearing.load(SI8).config
    p = (
        c.plant.mass,
        res.stiffness_N_per_m[0, 0],
        res.current_gain[0, 0],
        c.controller.kp,
        c.controller.ki,
        c.controller.kd,
        c.controller.derivative_filter_hz,
        c.amplifier.bandwidth_hz,
        c.sensor.bandwidth_hz,
        c.sensor.delay_s,
    )
    a = check_against_sweep(*p)
    for key in ("sensitivity_peak", "gain_margin_db", "phase_margin_deg"):
        assert getattr(a, key) == pytest.approx(getattr(res.analysis, key), rel=1e-6)
    assert a.iso14839_zone == res.analysis.iso14839_zone == "A"


@settings(max_examples=10)
@given(
    ratio=st.floats(1.6, 3.5),
    zeta=st.floats(0.3, 1.0),
    kint=st.one_of(st.just(0.0), st.floats(1e3, 3e7)),
    fd=st.floats(1500.0, 6000.0),
    fa=st.floats(1500.0, 5000.0),
    tau=st.one_of(st.just(0.0), st.floats(1e-6, 6e-5)),
)
def test_margins_agree_with_the_dense_sweep_property(ratio, zeta, kint, fd, fa, tau):
    m, ks, ki = 5.0, 1.0e6, 1.0
    kp = ratio * ks
    kd = 2 * zeta * np.sqrt(m * (kp - ks))
    if not engine(m, ks, ki, kp, kint, kd, fd, fa, 1e4, tau).stable:
        return  # margins of an unstable loop are not the point here
    check_against_sweep(m, ks, ki, kp, kint, kd, fd, fa, 1e4, tau)


# ----------------------------------------------------------------- ISO 14839-3 zones
@pytest.mark.parametrize(
    "peak, zone",
    [
        (0.0, "A"),
        (1.0, "A"),
        (np.nextafter(3.0, 0.0), "A"),
        (3.0, "B"),
        (np.nextafter(4.0, 0.0), "B"),
        (4.0, "C"),
        (np.nextafter(5.0, 0.0), "C"),
        (5.0, "D"),
        (1e9, "D"),
        (np.inf, "D"),
    ],
)
def test_iso_zone_at_its_boundaries(peak, zone):
    assert iso14839_zone(peak) == zone


def test_iso_zone_limits_in_db():
    assert ISO_ZONE_LIMITS == (3.0, 4.0, 5.0)
    assert [round(float(db(v)), 2) for v in ISO_ZONE_LIMITS] == [9.54, 12.04, 13.98]


@pytest.mark.parametrize("bad", [-0.5, np.nan])
def test_iso_zone_refuses_non_peaks(bad):
    with pytest.raises(ConfigError) as exc:
        iso14839_zone(bad)
    assert exc.value.param == "peak"


def test_the_analysis_zone_follows_its_peak():
    """A lightly damped loop lands in a worse zone than the built-in one, by its own peak."""
    P = RigidMass(5.0, [[1.0e6]], [[1.0]])
    for kd, zone in ((4500.0, "A"), (900.0, None)):
        a = analyze_loop(Loop(P, pid(2.5e6, 0.0, kd, 3000.0), lag(2000.0), sensor(1e4)))
        assert a.iso14839_zone == iso14839_zone(a.sensitivity_peak)
        if zone:
            assert a.iso14839_zone == zone
    assert a.sensitivity_peak > 3.0 and a.iso14839_zone in "BCD"


# ----------------------------------------------------------------- dynamic stiffness
def test_dynamic_stiffness_is_the_engine_formula_and_k_at_0_hz(tmp_path):
    res = closed_loop(SI8)
    dyn = res.dynamic_stiffness
    w = 2 * np.pi * np.asarray(dyn["frequency_hz"])
    K = res.loop.dynamic_stiffness(1j * w)
    np.testing.assert_allclose(dyn["kxx"], K[:, 0, 0].real, rtol=1e-12)
    np.testing.assert_allclose(dyn["cyy"], K[:, 1, 1].imag / w, rtol=1e-12)
    f = ideal_si8(tmp_path, '[controller]\ntype = "pid"\nkp = 2.5e6\nkd = 4500.0\n')
    pd = closed_loop(f)
    k0 = 2.5e6 * pd.current_gain[0, 0] - pd.stiffness_N_per_m[0, 0]
    assert pd.dynamic_stiffness["kxx"][0] == pytest.approx(k0, rel=1e-12)
    assert pd.dynamic_stiffness["cxx"][0] == pytest.approx(4500.0, rel=1e-12)


def test_slew_rates_of_appendix_b():
    res = closed_loop(SI8)
    b = RadialBearing.load(SI8)
    c = b.circuit
    l = 4e-7 * np.pi * c.area[0] * c.turns[0] ** 2 / c.gap[0]
    assert res.slew_rate["per_coil_A_per_s"][0] == pytest.approx(150.0 / l, rel=1e-12)
    sv = np.linalg.svd(b.inductance, compute_uv=False)[0]
    assert res.slew_rate["eq_B4_A_per_s"] == pytest.approx(150.0 / sv, rel=1e-12)


# ----------------------------------------------------------------- overrides, bad input
def test_overrides_replace_file_values():
    base = closed_loop(SI8)
    heavier = closed_loop(SI8, mass=10.0, kp=3.0e6)
    assert heavier.settings.plant["mass"] == 10.0
    assert heavier.controller.gains["kp"][0, 0] == 3.0e6
    assert not np.allclose(base.analysis.complex_poles, heavier.analysis.complex_poles)
    tuned = closed_loop(SI8, controller_type="tune", stiffness=1e6, damping=3000.0)
    assert tuned.controller.kind == "tune" and tuned.settings.controller["kp"] is None


@pytest.mark.parametrize(
    "kw, param, words",
    [
        ({"mass": -5.0}, "mass", "positive"),
        ({"mass": 0.0}, "mass", "positive"),
        ({"ki": 1e-300}, "ki", "between"),
        ({"amplifier_bandwidth_hz": 0.0}, "amplifier_bandwidth_hz", "positive"),
        ({"sensor_bandwidth_hz": -1.0}, "sensor_bandwidth_hz", "positive"),
        ({"kp": float("nan")}, "kp", "finite"),
        ({"current_limit": -1.0}, "current_limit", "positive"),
        ({"sensor_delay_s": -1e-3}, "sensor_delay_s", "zero or positive"),
        ({"controller_type": "tune"}, "controller_type", "needs damping, stiffness"),
        ({"controller_type": "fuzzy"}, "controller_type", "pid"),
        ({"backup_clearance": 1e-3}, "backup_clearance", "below the smallest air gap"),
        ({"static_load": [1.0]}, "static_load", "2 forces"),
    ],
)
def test_bad_settings_name_the_parameter(kw, param, words):
    with pytest.raises(ConfigError) as exc:
        closed_loop(SI8, **kw)
    p = exc.value.param
    assert p == param or (isinstance(p, tuple) and param in p), (p, str(exc.value))
    assert words in str(exc.value)


def test_unknown_setting_is_refused():
    with pytest.raises(ConfigError, match="unknown closed-loop setting"):
        loop_settings(RadialBearing.load(SI8), massa=1.0)


def test_a_file_without_a_controller_or_mass_is_named(tmp_path):
    text = builtin_text(SI8)
    no_ctl = re.sub(r"(?ms)^\[controller\].*\Z", "", text)
    with pytest.raises(ConfigError) as exc:
        closed_loop(written(tmp_path, no_ctl, "noctl.toml"))
    assert exc.value.key == "controller" and exc.value.param == "controller_type"
    no_plant = re.sub(r"(?ms)^\[plant\].*?(?=^\[)", "", text)
    with pytest.raises(ConfigError) as exc:
        closed_loop(written(tmp_path, no_plant, "noplant.toml"))
    assert exc.value.key == "plant.mass" and exc.value.param == "mass"
    with pytest.raises(ConfigError, match="SI bearing"):
        closed_loop("sym8")


@pytest.mark.parametrize(
    "old, new, key",
    [
        ("mass = 5.0", "mass = -5.0", "plant.mass"),
        ("bandwidth_hz = 2000.0", "bandwidth_hz = 0.0", "amplifier.bandwidth_hz"),
        ('type = "pid"', 'type = "tune"', "controller"),
        ("kd = 4500.0", "kd = 4500.0\nstiffness = 1e6", "controller"),
        ("noise_rms = 2.0e-7", "noise_rms = -1.0", "sensor.noise_rms"),
        ("static_load = [0.0, -49.05]", "static_load = [0.0]", None),
    ],
)
def test_bad_file_values_name_the_key(tmp_path, old, new, key):
    text = builtin_text(SI8)
    assert old in text
    with pytest.raises(ConfigError) as exc:
        RadialBearing.load(written(tmp_path, text.replace(old, new, 1), "bad.toml"))
    if key is not None:
        assert exc.value.key == key, str(exc.value)
    assert "bad.toml" in str(exc.value)


# ----------------------------------------------------------------- CLI
def test_cli_json_keys(capsys):
    assert main(["bearing", "--system", "sym8-si", "--closed-loop", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    cl = d["closed_loop"]
    for key in (
        "poles",
        "stable",
        "gain_margin_db",
        "phase_margin_deg",
        "sensitivity_peak",
        "sensitivity_peak_db",
        "sensitivity_peak_hz",
        "iso14839_zone",
        "dynamic_stiffness",
    ):
        assert key in cl, key
    assert all(isinstance(p, list) and len(p) == 2 for p in cl["poles"])
    assert cl["stable"] is True and cl["iso14839_zone"] == "A"
    assert "simulation" not in d


def test_cli_simulation_json_keys(capsys):
    argv = ["bearing", "--system", "sym8-si", "--closed-loop", "--simulate", "0.03"]
    argv += ["--fail-coil", "1", "--at", "0.01", "--json"]
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    s = d["simulation"]
    for key in ("max_excursion_m", "max_current_A", "recovered", "max_flux_T", "status"):
        assert key in s, key
    assert s["recovered"] is True and s["failed_coils"] == [1]
    assert d["fault_law"]["failed"] == [1]


def test_cli_text_output(capsys):
    assert main(["bearing", "--system", "sym8-si", "--closed-loop", "--step-load", "50"]) == 0
    out = capsys.readouterr().out
    assert "ISO 14839-3 zone A" in out and "closed-loop poles" in out and "levitated" in out


@pytest.mark.parametrize(
    "extra, words",
    [
        (["--mass", "-5"], ("--mass", "positive")),
        (["--amp-bandwidth", "0"], ("--amp-bandwidth", "positive")),
        (["--controller", "tune"], ("--controller", "stiffness")),
        (["--fail-coil", "9", "--simulate", "0.02"], ("--fail-coil", "1 to 8")),
        (["--at", "0.01"], ("--at", "--fail-coil")),
        (["--simulate", "-1"], ("--simulate", "positive")),
        (["--static-load", "a,b"], ("--static-load", "numbers")),
        (["--failed", "1"], ("--failed", "--fail-coil")),
    ],
)
def test_cli_bad_options_name_the_option(capsys, extra, words):
    run_bad(capsys, ["bearing", "--system", "sym8-si", "--closed-loop", *extra], *words)


def test_cli_closed_loop_options_need_the_mode(capsys):
    run_bad(capsys, ["bearing", "--system", "sym8-si", "--mass", "5"], "--mass", "--closed-loop")


def test_cli_closed_loop_of_a_file_without_tables(capsys, tmp_path):
    from magsus.formats import template

    f = written(tmp_path, template("radial-bearing"), "plain.toml")
    run_bad(capsys, ["bearing", "--system", f, "--closed-loop"], "--mass")


def test_a_coupled_layout_is_one_mimo_loop():
    """A coupled K_x (off-diagonal, uneven) and a full K_i: the poles are those of
    m x'' = (K_x - K_i K_p) x - K_i K_d x' (ideal blocks), and the loop-at-a-time
    sensitivities are the diagonal of (I + L)^-1."""
    from magsus.dynamics.margins import channel_responses

    Kx = np.array([[0.6e6, -0.3e6], [-0.3e6, 0.4e6]])
    Ki = np.array([[1.0, 0.2], [-0.1, 0.9]])
    P = RigidMass(5.0, Kx, Ki)
    Kp, Kd = np.diag([2.0e6, 2.5e6]), np.array([[3000.0, 200.0], [0.0, 3500.0]])
    loop = Loop(P, pid(Kp, 0.0, Kd, shape=(2, 2)))
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [(Kx - Ki @ Kp) / 5.0, -Ki @ Kd / 5.0]])
    close(loop.poles(), np.linalg.eigvals(A))
    w = np.array([30.0, 700.0, 4000.0])
    Lj, Sjj, smax = channel_responses(loop, w)
    L = loop.loop_response(1j * w)
    S = np.linalg.inv(np.eye(2)[None] + L)
    np.testing.assert_allclose(Sjj, np.diagonal(S, axis1=1, axis2=2), rtol=1e-12)
    assert np.all(smax >= np.abs(Sjj).max(axis=1) - 1e-12)
    a = analyze_loop(loop)
    assert a.stable and a.sensitivity_peak_mimo >= a.sensitivity_peak


def test_cli_step_load_search_and_fault_cases(capsys):
    base = ["bearing", "--system", "sym8-si", "--closed-loop", "--json"]
    assert main([*base, "--max-step-load"]) == 0
    m = json.loads(capsys.readouterr().out)["max_step_load"]
    assert 200.0 < m["step_load_N"] < m["failed_at_N"] < 1.02 * m["step_load_N"]
    assert main([*base, "--fault-cases"]) == 0
    rows = json.loads(capsys.readouterr().out)["fault_cases"]
    assert len(rows) == 11 and all(r["recovered"] for r in rows[1:])
