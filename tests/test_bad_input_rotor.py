"""Bad input to ``magsus rotor`` and the rotor TOML model (Hebbale & Taylor systems) that used
to give a traceback, an unbounded run, a message without file or cause, or a silent acceptance
(findings_H2.md, rotor parts). Project rule: exit status 2 and one message naming the option
(or the file and key) and the physical reason; never NaN, never a traceback.

Every failing case runs ``magsus.cli.main`` in-process and stops at validation or at the first
model step (no long computation); RuntimeWarnings are turned into errors so that none can leak
out before the message. The few accepted cases (rescaled input directions) run the plain
zero-speed analysis (~1 s each).
"""

from __future__ import annotations

import json
from importlib import resources

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clihelp import mutated, run
from clihelp import run_bad as _run_bad
from magsus import parallel
from magsus.cli import build_parser
from magsus.commands import rotor as cmd
from magsus.errors import ConfigError
from magsus.systems.rotor.schema import (
    DIRECTION_SCALE,
    MAX_HARMONICS,
    MAX_POLE,
    load_rotor_system,
    normalised_direction,
)

DATA = resources.files("magsus") / "data"


def run_bad(capsys, argv: list[str], *words: str) -> str:
    """:func:`clihelp.run_bad`, and no NaN in the message."""
    flat = _run_bad(capsys, argv, *words)
    assert "nan" not in flat.lower().replace("nanometre", ""), flat
    return flat


# ------------------------------------------------------------------ 1. former tracebacks
def test_huge_unbalance(capsys):
    """Was ValueError (inf in lu_factor): m e is bounded by M D/2 = 15.6 * 0.15 / 2 kg m."""
    run_bad(
        capsys,
        ["rotor", "--unbalance", "1e300", "--speed", "100", "--json"],
        "--unbalance 1e+300 kg m",
        "outside any physical range",
        "M D/2 = 1.17 kg m",
        "rotor-two-magnet",
    )


def test_unbalance_at_the_bound_is_accepted():
    """The bound itself passes the option checks (centre of mass on the rotor surface)."""
    from magsus.systems.rotor import check_unbalance, load_rotor_system

    args = build_parser().parse_args(["rotor", "--unbalance", "1.17", "--speed", "100"])
    cmd.check_options(args)
    check_unbalance(load_rotor_system(args.system), args.unbalance)
    with pytest.raises(ConfigError, match="at most M D/2 = 1.17 kg m"):
        check_unbalance(load_rotor_system(args.system), 1.1701)


@pytest.mark.parametrize(
    "argv, words",
    [
        (
            ["--unbalance", "1e-4", "--speed", "1e300"],
            ("--speed 1e+300 rpm", "at most 1e+06 rpm", "bursting speed"),
        ),
        (["--speed", "1e300"], ("--speed", "at most 1e+06 rpm")),
        (["--sweep", "0:1e300"], ("--sweep", "upper limit 1e+300 rpm", "at most 1e+06 rpm")),
        (["--sweep", "0:2e6"], ("--sweep", "at most 1e+06 rpm")),
    ],
)
def test_speed_beyond_any_rotor(capsys, argv, words):
    """Was OverflowError in unbalance_force (Omega^2), or 'equilibria at 1e+300 rpm'."""
    run_bad(capsys, ["rotor", *argv, "--json"], *words)


@pytest.mark.parametrize("small", ["1e-320", "1e300"])
def test_direction_of_extreme_scale_is_rescaled(capsys, small):
    """Was LinAlgError (1e-320) or a false 'not controllable' (1e300): the design K = v k
    depends on the direction only, so (s, s) gives the gains of (1, 1)."""
    rc, out, err = run(capsys, ["rotor", "--direction", f"{small},{small}", "--json"])
    assert rc == 0, err
    k = np.array(json.loads(out)["gains"], float)
    rc, out1, err = run(capsys, ["rotor", "--direction", "1,1", "--json"])
    assert rc == 0, err
    k1 = np.array(json.loads(out1)["gains"], float)
    assert np.all(np.isfinite(k))
    np.testing.assert_allclose(k, k1, rtol=1e-9)


def test_toml_direction_of_extreme_scale_is_rescaled(tmp_path):
    """Was LinAlgError from TOML input_direction_y = [1e-320, 1e-320]."""
    f = mutated(
        tmp_path,
        "rotor-two-magnet",
        r"^input_direction_y = .*$",
        "input_direction_y = [1e-320, 1e-320]",
    )
    assert load_rotor_system(f).control.input_direction_y == (1.0, 1.0)
    # the printed 3:1 direction is kept as written
    assert load_rotor_system("two-magnet").control.input_direction_y == (3.0, 1.0)


@given(a=st.floats(-1e308, 1e308, allow_nan=False), b=st.floats(-1e308, 1e308, allow_nan=False))
@settings(max_examples=300, deadline=None)
def test_normalised_direction_keeps_the_direction(a, b):
    """Invariant: a finite non-zero direction stays parallel (same signs, same ratio), its
    largest component lands in the representable range, and ordinary ones are unchanged."""
    if a == 0 and b == 0:
        with pytest.raises(ValueError, match="zero vector"):
            normalised_direction((a, b))
        return
    u, v = normalised_direction((a, b))
    big = max(abs(u), abs(v))
    assert DIRECTION_SCALE[0] <= big <= DIRECTION_SCALE[1]
    s = max(abs(a), abs(b))
    for x, x0 in ((u, a), (v, b)):  # a component 1e-300 times smaller may underflow to 0
        assert np.sign(x) == np.sign(x0) or (x == 0 and abs(x0) / s < 1e-290)
    # parallel: the cross product of the unit-max forms vanishes (to rounding/underflow)
    assert abs(u / big * (b / s) - v / big * (a / s)) <= 1e-12
    if DIRECTION_SCALE[0] <= s <= DIRECTION_SCALE[1]:
        assert (u, v) == (a, b)
    else:
        assert big == 1.0


@pytest.mark.parametrize(
    "poles, words",
    [
        (
            "[[-1e300, 0.0], [-1e300, 0.0], [-100, 100], [-100, -100]]",
            "beyond any realisable bandwidth",
        ),
        ("[[-1e9, 0.0], [-1e9, 0.0], [-1e8, 1e8], [-1e8, -1e8]]", "at most 100000 1/s"),
        ("[[-1000.0, 0.0], [-1000.0, 0.0], [-1e-300, 100], [-1e-300, -100]]", "decays too slowly"),
    ],
)
def test_design_poles_in_a_physical_range(tmp_path, capsys, poles, words):
    """Was LinAlgError (inf in A + BK; singular equilibrium solve) or, for -1e-300, a
    marginal closed loop printed as normal."""
    f = mutated(tmp_path, "rotor-two-magnet", r"^poles = .*$", f"poles = {poles}")
    run_bad(
        capsys, ["rotor", "--system", f, "--json"], "careless.toml", "key 'control.poles'", words
    )


def test_largest_pole_is_accepted(tmp_path):
    f = mutated(
        tmp_path,
        "rotor-two-magnet",
        r"^poles = .*$",
        f"poles = [[-{MAX_POLE}, 0.0], [-1000.0, 0.0], [-100, 100], [-100, -100]]",
    )
    assert load_rotor_system(f).control.poles[0] == (-MAX_POLE, 0.0)


@pytest.mark.parametrize(
    "name, old, new, words",
    [
        (
            "rotor-two-magnet",
            r"^published_gains = \[\[",
            "published_gains = [[1.0, 2.0, 3.0, 4.0], [",
            ("a two-magnet system has 2 gain rows", "shape (2 x 4)", "dE_top, dE_bottom", "got 3"),
        ),
        (
            "rotor-four-magnet",
            r"^published_gains = \[\[",
            "published_gains = [[1, 2, 3, 4, 5, 6, 7, 8], [",
            ("a four-magnet system has 4 gain rows", "shape (4 x 8)", "got 5"),
        ),
        (
            "rotor-single-magnet",
            r"^published_gains = .*$",
            "published_gains = [[261013.13, 1486.86, -92.44], [1, 2, 3]]",
            ("a single-magnet system has 1 gain row", "shape (1 x 3)", "got 2"),
        ),
    ],
)
def test_published_gain_rows_match_the_inputs(tmp_path, capsys, name, old, new, words):
    """Was a matmul ValueError with --gains published."""
    f = mutated(tmp_path, name, old, new)
    run_bad(
        capsys,
        ["rotor", "--system", f, "--gains", "published", "--json"],
        "careless.toml",
        "control.published_gains",
        *words,
    )


# ------------------------------------------------------------------ 2. unbounded runtime
@pytest.mark.parametrize("n", ["1000", "101"])
def test_basin_cap(capsys, n):
    """--basin 1000 meant 10^6 transients (~3 h); the cap is 100 (~12 ms per transient)."""
    run_bad(capsys, ["rotor", "--basin", n, "--json"], "--basin", "2 <= N <= 100", f"got {n}")


@pytest.mark.parametrize("h", ["5000", str(MAX_HARMONICS + 1)])
def test_harmonics_cap(tmp_path, capsys, h):
    """harmonics = 5000 took 52 s for a plain run; the cap is 500 (~5 s)."""
    f = mutated(tmp_path, "rotor-two-magnet", r"^harmonics = 25", f"harmonics = {h}")
    run_bad(
        capsys,
        ["rotor", "--system", f, "--json"],
        "careless.toml",
        "key 'eddy.harmonics'",
        "between 1 and 500",
        "run time",
    )


def test_harmonics_at_the_cap_load(tmp_path):
    f = mutated(tmp_path, "rotor-two-magnet", r"^harmonics = 25", f"harmonics = {MAX_HARMONICS}")
    assert load_rotor_system(f).eddy.harmonics == MAX_HARMONICS


def test_help_states_the_caps(capsys):
    rc, out, _ = run(capsys, ["rotor", "--help"])
    assert rc == 0
    flat = " ".join(out.split())
    for w in (
        "2 <= N <= 100",
        "at most 10",
        "at most 1e+06",
        "M D/2",
        "default and maximum: the CPUs",
    ):
        assert w in flat, (w, flat)


# ------------------------------------------------------------------ 3. workers
def test_workers_above_the_cpu_count(capsys, monkeypatch):
    """--basin 30 --workers 10000 would start 900 processes: rejected, naming the count
    (as `bearing --fault-workers` does)."""
    monkeypatch.setattr(parallel, "default_workers", lambda: 2)
    run_bad(
        capsys,
        ["rotor", "--basin", "30", "--workers", "10000", "--json"],
        "--workers 10000",
        "this machine has 2 CPUs",
        "give at most 2",
    )
    monkeypatch.setattr(parallel, "default_workers", lambda: 1)
    run_bad(
        capsys,
        ["rotor", "--basin", "3", "--workers", "2", "--json"],
        "this machine has 1 CPU;",
        "give at most 1",
    )


def test_workers_at_the_cpu_count_pass_the_check():
    n = parallel.default_workers()
    cmd.check_options(build_parser().parse_args(["rotor", "--basin", "3", "--workers", str(n)]))


# ------------------------------------------------------------------ 4. messages with cause
@pytest.mark.parametrize(
    "old, new, words",
    [
        (r'^gap = "balance"', "gap = 0.1", ("key 'gap'", "0.1 m is outside 1 um .. 50 mm")),
        (r'^gap = "balance"', "gap = 10.0", ("key 'gap'", "10 m is outside")),
        (
            r"^pole_angle_deg = 15.0",
            "pole_angle_deg = 89.999",
            ("magnet.pole_angle_deg", "89.999 deg lies outside the pole faces", "5.73 .. 28.6 deg"),
        ),
        (r"^diameter = 0.15", "diameter = 15.0", ("rotor.diameter", "outside the pole faces")),
        (r"^voltages = .*$", "voltages = [7.5, -2.5]", ("voltages[1] = -2.5 V is negative",)),
        (
            r"^relative_permeability = 100.0",
            "relative_permeability = 1e-9",
            ("key 'rotor.relative_permeability'", "below 1"),
        ),
        (
            r"^core_relative_permeability = .*$",
            "core_relative_permeability = 0.5",
            ("key 'magnet.core_relative_permeability'", "below 1"),
        ),
        (r"^turns = 800", "turns = 1e300", ("magnet.turns = 1e+300", "alpha = mu0 N^2 A")),
    ],
)
def test_uncontrollable_causes_are_named_in_the_file(tmp_path, capsys, old, new, words):
    """Were 'the pair (A, B) is not controllable' (no file, no cause) or a traceback
    (turns = 1e300: OverflowError in N**2)."""
    f = mutated(tmp_path, "rotor-two-magnet", old, new)
    run_bad(capsys, ["rotor", "--system", f, "--json"], "careless.toml", *words)


@pytest.mark.parametrize(
    "old, new, words",
    [
        (
            r"^mass = 15.6",
            "mass = 1e6",
            ("weight M g = 9.807e+06 N exceeds the largest net lift", "3509 N"),
        ),
        (r"^gravity = .*$", "gravity = 980.0", ("exceeds the largest net lift",)),
        (
            r"^resistance = 3.0",
            "resistance = 1e8",
            ("exceeds the largest net lift", "bias currents"),
        ),
        (r"^mass = 15.6", "mass = 1e-9", ("even at a 50 mm gap", "more than the weight")),
        (r"^voltages = .*$", "voltages = [7.5e4, 2.5]", ("even at a 50 mm gap",)),
        (r"^turns = 800", "turns = 1e12", ("even at a 50 mm gap",)),
    ],
)
def test_no_balance_says_weight_versus_force(tmp_path, capsys, old, new, words):
    """Was 'no nominal gap balances the weight with the given voltages' with no file and no
    numbers."""
    f = mutated(tmp_path, "rotor-two-magnet", old, new)
    run_bad(
        capsys,
        ["rotor", "--system", f, "--json"],
        "careless.toml",
        "no nominal gap balances the weight",
        "rotor.mass",
        *words,
    )


@pytest.mark.parametrize(
    "old, new, words",
    [
        (r"^mass = 8.91", "mass = 1e6", ("exceeds the largest force", "x0 = -0.2602 mm")),
        (r"^mass = 8.91", "mass = 1e-9", ("even at 50 mm", "x0 = 119.3 m")),
        (r'^gap = "balance"', "gap = 0.001", ("eq 16",)),
        (r"^turns = 800", "turns = 1e300", ("alpha",)),
    ],
)
def test_single_magnet_balance(tmp_path, capsys, old, new, words):
    """mass = 1e6 printed a negative nominal gap (-0.26 mm) as a result; 1e-9 said 'not
    controllable'; a given gap was silently ignored."""
    f = mutated(tmp_path, "rotor-single-magnet", old, new)
    run_bad(capsys, ["rotor", "--system", f, "--json"], "careless.toml", *words)


def test_direction_along_the_bias_currents(capsys):
    """(3, -1) is proportional to (I_top, -I_bottom) = (2.5, -0.833) A: the rank loss is real
    (the unreachable current combination has no back-emf coupling), and the message says so
    with the system's name."""
    run_bad(
        capsys,
        ["rotor", "--direction=3,-1", "--json"],
        "rotor-two-magnet",
        "not controllable",
        "proportional to (I_top, -I_bottom)",
        "--direction",
    )


def test_four_magnet_without_x_bias(tmp_path, capsys):
    f = mutated(
        tmp_path, "rotor-four-magnet", r"^voltages = .*$", "voltages = [7.5, 0.0, 2.5, 0.0]"
    )
    run_bad(
        capsys,
        ["rotor", "--system", f, "--json"],
        "careless.toml",
        "not controllable",
        "no bias",
        "x axis",
    )


# ------------------------------------------------------------------ 5. no silent ignoring
@pytest.mark.parametrize(
    "extra, opt",
    [
        (["--method", "lqr"], "--method"),
        (["--method", "direction"], "--method"),
        (["--direction", "1,2"], "--direction"),
        (["--method", "place", "--direction", "1,2"], "--method and --direction"),
    ],
)
def test_published_gains_with_design_options(capsys, extra, opt):
    run_bad(
        capsys,
        ["rotor", "--gains", "published", *extra, "--json"],
        opt,
        "--gains published",
        "--gains placed",
    )


@pytest.mark.parametrize(
    "name, old, new, key",
    [
        (
            "rotor-two-magnet",
            r"^input_direction_y = .*$",
            "input_direction_y = [3.0, 1.0]\ninput_direction_x = [1.0, -1.0]",
            "control.input_direction_x",
        ),
        (
            "rotor-single-magnet",
            r"^poles = .*$",
            "poles = [[-1000.0, 0.0], [-100.0, 100.0], [-100.0, -100.0]]\n"
            "input_direction_x = [1.0, 1.0]",
            "control.input_direction_x",
        ),
        (
            "rotor-single-magnet",
            r"^poles = .*$",
            "poles = [[-1000.0, 0.0], [-100.0, 100.0], [-100.0, -100.0]]\n"
            "input_direction_y = [1.0, 1.0]",
            "control.input_direction_y",
        ),
    ],
)
def test_direction_keys_without_an_axis(tmp_path, capsys, name, old, new, key):
    f = mutated(tmp_path, name, old, new)
    run_bad(capsys, ["rotor", "--system", f, "--json"], "careless.toml", key, "remove the key")


@pytest.mark.parametrize("t", ["1e300", "11"])
def test_simulate_cap(capsys, t):
    """--simulate 1e300 reported an integrator failure as 'diverged'; the time is capped."""
    run_bad(capsys, ["rotor", "--simulate", t, "--json"], "--simulate", "at most 10 s")


def test_integrator_failure_is_not_reported_as_divergence():
    """solve_ivp stopping (status < 0) is an integrator failure, not a divergence of the
    physics: dx/dt = x^2 from x = 1 blows up at t = 1, where the step size collapses."""
    from magsus.dynamics.simulate import simulate

    tr = simulate(lambda x, p: x**2, [1.0], 2.0, vectorized=False)
    assert tr.outcome.startswith("integrator failed (")
    assert simulate(lambda x, p: -x, [1.0], 1.0, vectorized=False).outcome == "undecided"


def test_library_errors_carry_the_file(tmp_path):
    """The loader names the file and key of a bad value; a built-in given by its short name
    is named by its full name."""
    from magsus.config import read_toml
    from magsus.systems.rotor import load_rotor_system

    f = mutated(tmp_path, "rotor-two-magnet", r'^gap = "balance"', "gap = 0.1")
    with pytest.raises(ConfigError) as exc:
        load_rotor_system(f)
    assert exc.value.source == f and exc.value.key == "gap"
    _, source = read_toml("two-magnet")
    assert source == "built-in system 'rotor-two-magnet'"
    assert load_rotor_system("two-magnet").layout == "two-magnet"


def test_workers_without_basin(capsys):
    """--workers alone was accepted and ignored."""
    run_bad(capsys, ["rotor", "--workers", "1"], "--workers", "without --basin")


def test_simulation_started_outside_its_region_is_diverged():
    """A start already outside the admissible region was never flagged (the event only sees
    a downward crossing)."""
    from magsus.dynamics.simulate import simulate

    tr = simulate(lambda x, p: -x, [2.0], 1.0, inside=lambda x: 1.0 - x[0], vectorized=False)
    assert tr.outcome == "diverged" and tr.t.size == 1
