"""``magsus bearing`` (Meeker 1996 ch. 3-9): the plain analysis, ``--faults`` and
``--direct-optimal``: tables, JSON keys, failed coils, and bad options refused with exit status
2 and one message naming the option and the reason (never a traceback, a hang or an option
ignored in silence).

The bad-input cases run ``magsus.cli.main`` in-process and stop at validation; the few that run
a mode use a handful of starts or directions.
"""

import argparse
import json

import numpy as np
import pytest
from rich.console import Console

from magsus.cli import main
from magsus.commands._direct import add_direct_arguments, handle_direct, run_direct
from magsus.errors import ConfigError
from tests.clihelp import has, run_bad, written
from tests.systems.radial_bearing.helpers import HEAD, SYM8, radial


def run_json(capsys, *argv):
    assert main(["bearing", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_keys_sym8(capsys):
    d = run_json(capsys, "--system", "sym8")
    for key in ("M", "realizable", "bias_vector", "W", "W_residual", "inductance"):
        assert key in d
    assert np.array(d["M"]).shape == (2, 8, 8)
    assert d["realizable"]["verdict"] is True and d["realizable"]["reason"]
    assert d["W_residual"] < 1e-10
    assert d["W_analytic_residual"] < 1e-10
    M = np.array(d["M"])
    i_o = np.array(d["bias_vector"])
    np.testing.assert_allclose(np.einsum("a,jab,b->j", i_o, M, i_o), 0, atol=1e-10)


def test_failed_coils_and_asym6(capsys):
    d = run_json(capsys, "--system", "sym8", "--failed", "2,5")
    W = np.array(d["W"])
    np.testing.assert_allclose(W[[1, 4]], 0, atol=1e-14)
    assert d["W_residual"] < 1e-9
    d = run_json(capsys, "--system", "asym6")
    assert d["units"] == "SI" and d["W_residual"] < 1e-10
    assert np.array(d["inductance"]).shape == (6, 6)


def test_tables_print(capsys):
    assert main(["bearing", "--system", "sym4"]) == 0
    out = capsys.readouterr().out
    assert "Theorem 5.2" in out and "W residual" in out


def test_unrealizable_failure_map_names_condition(capsys):
    assert main(["bearing", "--system", "sym8", "--failed", "1,2,3,4,5,6"]) == 2
    err = capsys.readouterr().err
    assert "cannot produce all forces" in err and "Theorem 5.1 fails" in err


@pytest.mark.parametrize(
    "argv, msg",
    [
        (["--failed", "1,x"], "comma-separated"),
        (["--failed", "9"], "1..8"),
        (["--system", "nonesuch"], "no such built-in system"),
    ],
)
def test_bad_input_messages(capsys, argv, msg):
    assert main(["bearing", *argv]) == 2
    assert msg in capsys.readouterr().err


def test_bad_toml_file(tmp_path, capsys):
    f = tmp_path / "b.toml"
    f.write_text(
        'units = "SI"\narea = 1e-4\nturns = 100\ngap = 0\n'
        + "".join(f"[[poles]]\nangle_deg = {a}\n" for a in (0, 120, 240))
    )
    assert main(["bearing", "--system", str(f)]) == 2
    err = capsys.readouterr().err
    assert "gap" in err and "positive" in err


def test_extra_modes_plug_in(monkeypatch, capsys):
    """Modes (--faults, --direct-optimal) plug in through MODES / BEARING_MODE."""
    from magsus.commands import bearing

    def add(p):
        p.add_argument("--fake-mode", action="store_true")

    def handler(args, console):
        if not args.fake_mode:
            return None
        print("fake mode ran", args.system)
        return 0

    monkeypatch.setattr(bearing, "MODES", [(add, handler)])
    assert main(["bearing", "--system", "sym4", "--fake-mode"]) == 0
    assert "fake mode ran sym4" in capsys.readouterr().out
    d = run_json(capsys, "--system", "sym4")  # default mode still runs
    assert d["system"] == "sym4"


# ------------------------------------------------------------------ --direct-optimal
def _args(*argv):
    p = argparse.ArgumentParser()
    p.add_argument("--system", default="sym8")
    p.add_argument("--failed", default="")
    p.add_argument("--json", action="store_true")
    add_direct_arguments(p)
    return p.parse_args(list(argv))


def _json(capsys, *argv):
    assert run_direct(_args(*argv), Console()) == 0
    return json.loads(capsys.readouterr().out)


def test_direct_json_hard(capsys):
    d = _json(capsys, "--direct-optimal", "--json", "--directions", "16")
    for key in (
        "bias_vector",
        "saturation_force",
        "max_force",
        "power",
        "peak_flux",
        "table_error",
    ):
        assert key in d
    assert np.allclose(d["bias_vector"], 0.25 * (-1.0) ** np.arange(8))
    assert abs(d["saturation_force"]["minimum"] - 0.7326) < 1e-4
    assert len(d["saturation_force"]["force"]) == 16
    assert d["max_force"]["minimum"] >= 1.0  # hard limits: full load everywhere
    assert d["table_error"]["relative_to_bias"] < 0.01  # 201 x 720 grid (8-fold symmetry)
    assert max(d["peak_flux"]["direct_hard"]["max"]) <= 1 + 1e-9
    assert d["power"]["direct"]["mean"][0] == pytest.approx(0.5)


def test_direct_json_none_and_bias(capsys):
    d = _json(
        capsys,
        "--direct-optimal",
        "--json",
        "--saturation",
        "none",
        "--bias",
        "0.5",
        "--directions",
        "8",
    )
    assert d["saturation"] == "none"
    assert "direct_hard" not in d["power"]
    assert d["max_force"]["minimum"] == d["saturation_force"]["minimum"]
    assert d["notes"] == []  # the printed 0.713 concerns c = 0.25 only


def test_direct_tables(capsys):
    assert (
        run_direct(
            _args("--direct-optimal", "--directions", "8", "--saturation", "none"),
            Console(width=200),
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "Direct-optimal current law" in out and "0.713" in out  # the sec 9.2 note


def test_direct_handler_only_with_flag():
    assert handle_direct(_args(), Console()) is None


def test_direct_json_smooth(capsys):
    d = _json(capsys, "--direct-optimal", "--json", "--saturation", "smooth", "--directions", "4")
    assert d["saturation"] == "smooth"
    assert d["max_force"]["minimum"] == 1.0
    # flux is redistributed: the peak stays below b_sat (linear law: 1.03 at |f| = 1, 0 deg)
    assert max(d["peak_flux"]["direct_smooth"]["max"]) < 1.0
    assert max(d["peak_flux"]["direct"]["max"]) > 1.0
    assert np.isfinite(d["table_error"]["max_abs_error"])


def test_direct_errors():
    with pytest.raises(ConfigError, match="bias"):
        run_direct(_args("--direct-optimal", "--bias", "-1"), Console())
    with pytest.raises(ConfigError, match="failed"):
        run_direct(_args("--direct-optimal", "--failed", "2"), Console())
    with pytest.raises(ConfigError, match="non-dimensional"):
        run_direct(_args("--direct-optimal", "--system", "asym6"), Console())


# ------------------------------------------------------------------ --faults
def _ns(**kw):
    base = dict(
        system="sym8",
        failed="",
        seed=0,
        json=True,
        faults=True,
        max_failed=1,
        ring_free=False,
        iron_width=0.5,
        fault_starts=20,
        fault_workers=1,
    )
    base.update(kw)
    return argparse.Namespace(**base)


def test_faults_table_json(capsys):
    from magsus.commands._faults import run_faults

    assert run_faults(_ns(), Console()) == 0
    d = json.loads(capsys.readouterr().out)
    cases = d["fault_cases"]
    assert [c["active"] for c in cases] == ["11111111", "01111111"]
    for c in cases:
        assert set(c) >= {"active", "f_max", "relative_load_capacity", "W", "residual"}
        assert c["residual"] < 1e-9 and len(c["W"]) == 8
    assert cases[0]["relative_load_capacity"] == pytest.approx(100.0)
    assert len(d["maps"]) == 9


def test_faults_one_map_and_text(capsys):
    from magsus.commands._faults import fault_handler, run_faults

    assert run_faults(_ns(failed="2,5", fault_starts=10), Console()) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["active"] == "10110111" and d["failed"] == [2, 5]
    assert d["fault_case"]["residual"] < 1e-9
    assert fault_handler(_ns(faults=False), Console()) is None
    con = Console(record=True, width=140)
    assert run_faults(_ns(json=False, max_failed=0, fault_starts=5), con) == 0
    assert "11111111" in con.export_text()


def test_faults_bad_options():
    from magsus.commands._faults import run_faults

    with pytest.raises(ConfigError):
        run_faults(_ns(max_failed=9), Console())
    with pytest.raises(ConfigError):
        run_faults(_ns(iron_width=-1.0), Console())


def test_faults_wired_into_bearing_command(capsys):
    """The bearing command picks up BEARING_MODE: `magsus bearing --faults ... --json`."""
    from magsus.cli import build_parser, main

    a = build_parser().parse_args(
        ["bearing", "--system", "sym8", "--faults", "--max-failed", "2", "--json"]
    )
    assert a.faults and a.max_failed == 2 and a.json and a.failed == ""
    assert (
        main(
            [
                "bearing",
                "--system",
                "sym8",
                "--faults",
                "--max-failed",
                "0",
                "--fault-starts",
                "5",
                "--fault-workers",
                "1",
                "--json",
            ]
        )
        == 0
    )
    d = json.loads(capsys.readouterr().out)
    assert d["fault_cases"][0]["active"] == "11111111"
    assert main(["bearing", "--faults", "--max-failed", "12"]) == 2  # clear error


def test_fault_workers_above_cpu_count_refused_before_any_process(capsys):
    """--fault-workers is capped at the CPU count (10000 would start thousands of processes
    and hang the machine): refused before any worker starts, naming the count."""
    from magsus.parallel import default_workers

    err = run_bad(
        capsys, ["bearing", "--faults", "--fault-workers", "10000", "--max-failed", "0", "--json"]
    )
    has(err, "--fault-workers 10000", f"has {default_workers()} CPU", "at most")


@pytest.mark.parametrize("extra", [["--max-failed", "0"], ["--failed", "1"]])
@pytest.mark.parametrize("width", ["1e-300", "1e-160", "1e-100", "0.001", "1e6"])
def test_iron_width_outside_physical_range(capsys, width, extra):
    """--iron-width (the back-iron and journal width relative to a pole leg, eqs. 8.10-8.16)
    must lie in [0.01, 100]; tiny widths would overflow 1/b_max^2 of the load capacity."""
    err = run_bad(capsys, ["bearing", "--faults", "--iron-width", width, *extra, "--json"])
    has(err, "--iron-width must be between 0.01 and 100", "pole-leg width")


def test_faults_pole_count_and_catalogue_size_capped(tmp_path, capsys):
    """--faults handles at most 32 poles and 1000 failure maps (a 24-pole bearing with up to 3
    failed coils has 2325): larger requests are refused up front with the count."""
    f = written(tmp_path, HEAD + radial([9.0 * k for k in range(40)]))
    has(
        run_bad(capsys, ["bearing", "--system", f, "--faults", "--json"]),
        "careless.toml",
        "at most 32 poles",
        "has 40",
    )
    f = written(tmp_path, HEAD + radial([15.0 * k for k in range(24)]))
    has(
        run_bad(capsys, ["bearing", "--system", f, "--faults", "--max-failed", "3", "--json"]),
        "--max-failed 3",
        "2325 failure maps",
        "at most 1000",
    )


@pytest.mark.parametrize("mode", [["--faults", "--max-failed", "0"], ["--direct-optimal"]])
@pytest.mark.parametrize(
    "old, new, key, shown",
    [
        ("gap = 1.0", "gap = 1e-6", "key 'gap'", "gap = 1e-06"),
        ("turns = 1.0", "turns = 3.0", "key 'turns'", "turns = 3"),
    ],
)
def test_nondimensional_modes_refuse_other_scales(tmp_path, capsys, mode, old, new, key, shown):
    """--faults and --direct-optimal work in the units of App. A only (currents
    g_o b_sat/(mu0 N), flux b_sat): a non-dimensional file with another gap or number of
    turns is refused naming the key, rather than analysed as if it were in those units (the
    intact bearing would come out "not linearizable" or "not symmetric enough")."""
    f = written(tmp_path, HEAD.replace(old, new) + radial(SYM8))
    err = run_bad(capsys, ["bearing", "--system", f, *mode, "--json"])
    has(err, "careless.toml", key, "non-dimensional form of App. A", shown)


def test_faults_refuses_SI_files_and_unnormalized_areas(tmp_path, capsys):
    has(
        run_bad(
            capsys, ["bearing", "--system", "asym6", "--faults", "--max-failed", "0", "--json"]
        ),
        "asym6",
        "SI units",
        'units = "nondimensional"',
    )
    f = written(
        tmp_path, HEAD + radial(SYM8[:7]) + f"[[poles]]\nangle_deg = {SYM8[7]}\narea = 2.0\n"
    )
    has(
        run_bad(capsys, ["bearing", "--system", f, "--faults", "--max-failed", "0", "--json"]),
        "key 'poles[7].area'",
        "largest pole area is 2",
    )
    f = written(tmp_path, HEAD.replace("area = 1.0", "area = 0.5") + radial(SYM8))
    has(
        run_bad(capsys, ["bearing", "--system", f, "--direct-optimal", "--json"]),
        "key 'area'",
        "area = 0.5",
    )


def test_fault_table_without_reference_is_an_error(monkeypatch, capsys):
    """If the intact bearing cannot be linearized, --faults says so (exit 2) instead of
    printing relative load capacities against a made-up reference (App. A.1 gives them
    relative to the all-coils-on map)."""
    import magsus.inverse.fault_catalogue as F
    import magsus.systems.radial_bearing.faults as RF

    def no_reference(model, k, opts, **kw):
        return F.FaultCatalogue(
            (),
            (),
            ({"active": "1" * model.n, "reason": "Theorem 5.2 fails: test"},),
            None,
            0.0,
            opts,
        )

    monkeypatch.setattr(RF, "solve_catalogue", no_reference)
    err = run_bad(
        capsys, ["bearing", "--faults", "--max-failed", "0", "--fault-workers", "1", "--json"]
    )
    has(err, "intact bearing", "Theorem 5.2 fails: test", "no reference load capacity")


def test_odd_pole_count_refused_by_direct_optimal(tmp_path, capsys):
    """The direct-optimal study uses the NSNS bias of section 9.2, which needs an even number
    of poles."""
    f = written(tmp_path, HEAD + radial([0, 72, 144, 216, 288]))
    err = run_bad(capsys, ["bearing", "--system", f, "--direct-optimal", "--json"])
    has(err, "careless.toml", "even number of poles")


# ------------------------------------------------------------------ bad options
@pytest.mark.parametrize(
    "argv, words",
    [
        # --failed and --seed
        (["--failed", "1,1"], "more than once"),
        (["--failed", "1,,2"], "comma-separated"),
        (["--failed", "abc"], "comma-separated"),
        (["--failed", "9"], "1..8"),
        (["--failed", "0"], "1..8"),
        (["--failed", "-1"], "1..8"),
        (["--failed", "99999999999999999999999"], "1..8"),
        (["--failed", "1.5"], "comma-separated"),
        (["--failed", "1e400"], "comma-separated"),
        (["--failed", "1,2,3,4,5,6,7,8"], "every coil has failed"),
        (["--failed", "1,2,3,4,5,6,7"], "Prop 5.3 fails"),
        (["--system", "3dof", "--failed", "7"], "1..6"),
        (["--system", "sym4", "--failed", "1,2"], "Theorem 5.1 fails"),
        (["--seed", "-1"], "integer >= 0"),
        (["--seed", "1e400"], "integer >= 0"),
        (["--seed", "nan"], "integer >= 0"),
        # --faults
        (["--faults", "--max-failed", "99"], "between 0 and 7"),
        (["--faults", "--system", "asym6", "--max-failed", "99"], "between 0 and 5"),
        (["--faults", "--max-failed", "-1"], "between 0 and 7"),
        (["--faults", "--fault-workers", "-1"], "--fault-workers"),
        (["--faults", "--fault-starts", "0"], "--fault-starts"),
        (["--faults", "--fault-starts", "1e9"], "--fault-starts"),
        (["--faults", "--iron-width", "nan"], "--iron-width"),
        (["--faults", "--iron-width", "1e400"], "--iron-width"),
        (["--faults", "--iron-width", "-0.5"], "--iron-width"),
        (["--faults", "--failed", "1,1"], "twice"),
        (["--faults", "--system", "3dof"], "2-direction radial bearings"),
        # --direct-optimal
        (["--direct-optimal", "--bias", "0"], "--bias"),
        (["--direct-optimal", "--bias", "-1"], "--bias"),
        (["--direct-optimal", "--bias", "nan"], "--bias"),
        (["--direct-optimal", "--bias", "1e300"], "already saturate"),
        (["--direct-optimal", "--back-iron", "0"], "back-iron"),
        (["--direct-optimal", "--back-iron", "nan"], "--back-iron must be a positive number"),
        (["--direct-optimal", "--directions", "100000000"], "--directions"),
        (["--direct-optimal", "--directions", "3"], "--directions"),
        (["--direct-optimal", "--directions", "4.5"], "--directions"),
        (["--direct-optimal", "--directions", "-4"], "between 4 and 3600"),
        (["--direct-optimal", "--failed", "2"], "--failed"),
        (["--direct-optimal", "--system", "asym6"], 'units = "nondimensional"'),
        (["--direct-optimal", "--system", "3dof"], "needs a radial bearing"),
        # options of one mode given without it, or two modes at once
        (["--bias", "0"], "--bias only applies with --direct-optimal"),
        (["--saturation", "smooth"], "only applies with --direct-optimal"),
        (["--max-failed", "99"], "--max-failed only applies with --faults"),
        (["--ring-free"], "only applies with --faults"),
        (["--fault-starts", "3"], "only applies with --faults"),
        (["--faults", "--directions", "8"], "--directions only applies with --direct-optimal"),
        (["--faults", "--direct-optimal"], "cannot be combined"),
    ],
)
def test_bad_options(capsys, argv, words):
    has(run_bad(capsys, ["bearing", *argv, "--json"]), words)


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--iron-width", "0.5"], "--iron-width only applies with --faults"),
        (["--max-failed", "3"], "--max-failed only applies with --faults"),
        (["--bias", "0.25"], "--bias only applies with --direct-optimal"),
        (["--directions", "72"], "--directions only applies with --direct-optimal"),
        (["--faults", "--back-iron", "1.0"], "--back-iron only applies with --direct-optimal"),
        (["--failed", ""], "--failed '' names no coil"),
        (["--failed", " , "], "names no coil"),
        (["--faults", "--failed", ""], "--failed '' names no coil"),
        (["--direct-optimal", "--failed", ""], "--failed '' names no coil"),
    ],
)
def test_options_given_with_their_default_are_not_ignored(capsys, argv, words):
    """An option of a mode given without that mode is refused even when its value is the
    default (as --ring-free alone is), and an empty --failed names no coil."""
    has(run_bad(capsys, ["bearing", *argv, "--json"]), words)


def test_defaults_still_work_without_the_options(capsys):
    """Leaving the mode options out keeps their defaults, and the plain analysis of the
    4-pole bearing prints a W that meets eq. 6.11."""
    from magsus.cli import build_parser
    from magsus.inverse.bias import bias_residual

    a = build_parser().parse_args(["bearing"])
    assert a.iron_width == 0.5 and a.failed == "" and a.max_failed == 3
    assert main(["bearing", "--system", "sym4", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["failed"] == [] and d["W_residual"] < 1e-10
    assert bias_residual(np.array(d["W"]), np.array(d["M"])) < 1e-10
