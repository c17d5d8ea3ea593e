"""``magsus rotor`` (the magnetic bearings of Hebbale & Taylor): equilibria, Hopf points and
folds as tables or JSON, the audit of the printed gains, and bad options refused with exit
status 2 and one message naming the option and the physical reason: never NaN, a traceback or
an unbounded run.

The failing cases run ``magsus.cli.main`` in-process and stop at validation or at the first
model step; RuntimeWarnings are errors there, so none can leak out before the message.
"""

import json

import numpy as np
import pytest

from magsus import parallel
from magsus.cli import build_parser, main
from magsus.commands import rotor as cmd
from magsus.errors import ConfigError
from tests.clihelp import builtin_text, has, run, run_bad, run_bad_without_nan, written


def test_cli_single_magnet_json(capsys):
    assert main(["rotor", "--system", "single-magnet", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) >= {"equilibria", "hopf", "folds", "gains"}
    np.testing.assert_allclose(out["gains"][0], [261013.13, 1486.86, -92.44], rtol=5e-4)
    assert len(out["equilibria"]) == 2


def test_cli_two_magnet_sweep_json(capsys):
    assert main(["rotor", "--system", "two-magnet", "--sweep", "0:50000", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["equilibria"]) == 3
    assert len(out["hopf"]) == 1 and out["hopf"][0]["kind"] == "supercritical"
    assert {"speed_rpm", "frequency", "lyapunov_coefficient", "kind"} <= set(out["hopf"][0])
    assert len(out["folds"]) == 1 and out["folds"][0]["speed_rpm"] > out["hopf"][0]["speed_rpm"]


def test_cli_published_gain_audit(capsys):
    """`--gains published` reports the poles the printed gains really give and says they
    differ from the design poles."""
    assert main(["rotor", "--system", "two-magnet", "--gains", "published"]) == 0
    out = capsys.readouterr().out
    assert "published gains used as printed" in out and "not the stated" in out


def test_cli_bad_input(capsys):
    assert main(["rotor", "--system", "single-magnet", "--sweep", "0:100"]) == 2
    assert main(["rotor", "--system", "two-magnet", "--sweep", "100:10"]) == 2
    assert main(["rotor", "--system", "two-magnet", "--basin", "1"]) == 2
    assert main(["rotor", "--system", "no-such-rotor"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "error:" in err


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--speed", "nan"], "--speed"),
        (["--speed", "-1"], "non-negative"),
        (["--sweep", "5:1"], "0 <= LO < HI"),
        (["--sweep", "abc"], "LO:HI"),
        (["--sweep", "0:inf"], "finite LO:HI"),
        (["--simulate", "-1"], "--simulate"),
        (["--simulate", "0"], "--simulate"),
        (["--simulate", "nan"], "--simulate"),
        (["--simulate", "inf"], "--simulate"),
        (["--basin", "0"], "--basin"),
        (["--basin", "1000000000"], "N <= 100 ("),
        (["--workers", "0"], "--workers"),
        (["--unbalance", "nan", "--speed", "100"], "--unbalance"),
        (["--unbalance", "inf", "--speed", "100"], "--unbalance"),
        (["--unbalance", "1e-4"], "--speed > 0"),
        (["--direction", "nan,1"], "finite, non-zero"),
        (["--direction", "0,0"], "finite, non-zero"),
        (["--system", "single-magnet", "--speed", "100"], "single-magnet"),
        (["--system", "single-magnet", "--method", "lqr"], "--method"),
        (["--speed", "1e400"], "--speed"),
        (["--speed", "inf"], "--speed"),
        (["--sweep", ":"], "LO:HI"),
        (["--sweep", "1:2:3"], "LO:HI"),
        (["--sweep", "0:nan"], "finite LO:HI"),
        (["--direction", "1,1,1"], "V1,V2"),
        (["--direction", "1"], "V1,V2"),
        (["--direction", "inf,1"], "finite, non-zero"),
        (["--basin", "1"], "2 <= N <= 100 ("),
        (["--basin", "-3"], "2 <= N <= 100 ("),
        (["--workers", "-2"], "--workers"),
        (["--system", "single-magnet", "--sweep", "0:100"], "single-magnet"),
        (["--system", "single-magnet", "--direction", "1,0"], "single-magnet"),
        (["--system", "single-magnet", "--simulate", "0.01"], "single-magnet"),
        (["--system", "rotor-two-magnet.toml"], "file not found"),
    ],
)
def test_bad_options(capsys, argv, words):
    has(run_bad(capsys, ["rotor", *argv, "--json"]), words)


def test_huge_unbalance(capsys):
    """An unbalance m e beyond M D/2 (all of the rotor's mass on its surface:
    15.6 kg x 0.15 m / 2 = 1.17 kg m) is refused with the bound, before any solve."""
    run_bad_without_nan(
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
    """Speeds are capped at 1e6 rpm, beyond any rotor's bursting speed (Omega^2 of the
    unbalance force would overflow), for --speed and for the upper end of --sweep."""
    run_bad_without_nan(capsys, ["rotor", *argv, "--json"], *words)


@pytest.mark.parametrize("small", ["1e-320", "1e300"])
def test_direction_of_extreme_scale_is_rescaled(capsys, small):
    """--direction s,s with a subnormal or a huge s is the direction (1, 1): the design
    K = v k depends on the direction only, so the gains are those of (1, 1) to 1e-9 (no
    LinAlgError, no false 'not controllable')."""
    rc, out, err = run(capsys, ["rotor", "--direction", f"{small},{small}", "--json"])
    assert rc == 0, err
    k = np.array(json.loads(out)["gains"], float)
    rc, out1, err = run(capsys, ["rotor", "--direction", "1,1", "--json"])
    assert rc == 0, err
    k1 = np.array(json.loads(out1)["gains"], float)
    assert np.all(np.isfinite(k))
    np.testing.assert_allclose(k, k1, rtol=1e-9)


@pytest.mark.parametrize("n", ["1000", "101"])
def test_basin_cap(capsys, n):
    """--basin 1000 meant 10^6 transients (~3 h); the cap is 100 (~12 ms per transient)."""
    run_bad_without_nan(
        capsys, ["rotor", "--basin", n, "--json"], "--basin", "2 <= N <= 100", f"got {n}"
    )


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


def test_workers_above_the_cpu_count(capsys, monkeypatch):
    """--basin 30 --workers 10000 would start 900 processes: rejected, naming the count
    (as `bearing --fault-workers` does)."""
    monkeypatch.setattr(parallel, "default_workers", lambda: 2)
    run_bad_without_nan(
        capsys,
        ["rotor", "--basin", "30", "--workers", "10000", "--json"],
        "--workers 10000",
        "this machine has 2 CPUs",
        "give at most 2",
    )
    monkeypatch.setattr(parallel, "default_workers", lambda: 1)
    run_bad_without_nan(
        capsys,
        ["rotor", "--basin", "3", "--workers", "2", "--json"],
        "this machine has 1 CPU;",
        "give at most 1",
    )


def test_workers_at_the_cpu_count_pass_the_check():
    n = parallel.default_workers()
    cmd.check_options(build_parser().parse_args(["rotor", "--basin", "3", "--workers", str(n)]))


def test_workers_without_basin(capsys):
    """--workers sets the processes of a --basin run: alone it is refused, not ignored."""
    run_bad_without_nan(capsys, ["rotor", "--workers", "1"], "--workers", "without --basin")


def test_direction_along_the_bias_currents(capsys):
    """(3, -1) is proportional to (I_top, -I_bottom) = (2.5, -0.833) A: the rank loss is real
    (the unreachable current combination has no back-emf coupling), and the message says so
    with the system's name."""
    run_bad_without_nan(
        capsys,
        ["rotor", "--direction=3,-1", "--json"],
        "rotor-two-magnet",
        "not controllable",
        "proportional to (I_top, -I_bottom)",
        "--direction",
    )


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
    """The design options (--method, --direction) mean nothing with the printed gains:
    refused, naming both ways of choosing gains."""
    run_bad_without_nan(
        capsys,
        ["rotor", "--gains", "published", *extra, "--json"],
        opt,
        "--gains published",
        "--gains placed",
    )


@pytest.mark.parametrize("t", ["1e300", "11"])
def test_simulate_cap(capsys, t):
    """Simulated time is capped at 10 s (a run of 1e300 s could only end in an integrator
    failure, which is not a divergence of the rotor)."""
    run_bad_without_nan(capsys, ["rotor", "--simulate", t, "--json"], "--simulate", "at most 10 s")


def test_pole_placement_python_control_refuses(capsys, tmp_path):
    """A pole area 1000 times too small leaves a pair our scaled rank test calls
    controllable but python-control's acker refuses: one line (exit 2), not its ValueError."""
    text = builtin_text("rotor-two-magnet").replace("pole_area = 0.00025", "pole_area = 2.5e-7")
    run_bad(
        capsys, ["rotor", "--system", written(tmp_path, text)], "pole placement failed", "round-off"
    )
