"""The front door: magsus.load / magsus.analyze for every kind, kind detection, exports."""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

import magsus
from magsus.config import builtin_name
from magsus.errors import ConfigError

ROOT = Path(__file__).resolve().parents[2]  # tests/project/ -> the repository
README = ROOT / "README.md"

KIND_OF_BUILTIN = {
    "bearing-3dof": "radial-bearing",
    "bearing-asym6": "radial-bearing",
    "bearing-sym4": "radial-bearing",
    "bearing-sym8": "radial-bearing",
    "bearing-sym8-si": "radial-bearing",
    "lgmss-5coil": "planar-array",
    "lgmss-6coil": "planar-array",
    "lgmss-7coil": "planar-array",
    "lgmss-8coil": "planar-array",
    "mss": "stereotaxis-helmet",
    "mss-corners": "stereotaxis-helmet",
    "rotor-four-magnet": "rotor",
    "rotor-single-magnet": "rotor",
    "rotor-two-magnet": "rotor",
}


def test_builtin_systems_are_listed_with_their_kinds():
    assert magsus.builtin_systems() == sorted(KIND_OF_BUILTIN)
    for name, kind in KIND_OF_BUILTIN.items():
        assert magsus.systems.kind_of(magsus.load(name)) == kind, name
    assert magsus.systems.kind_of(magsus.load("sym8")) == "radial-bearing"  # alias


@pytest.mark.parametrize("name", sorted(KIND_OF_BUILTIN))
def test_every_builtin_analyzes_through_the_front_door(name):
    options = {"samples": 200} if KIND_OF_BUILTIN[name] == "stereotaxis-helmet" else {}
    result = magsus.analyze(magsus.load(name), **options)
    d = result.to_dict()
    assert isinstance(d, dict) and d
    summary = getattr(result, "summary", None)
    if summary is not None:
        text = summary()
        assert isinstance(text, str) and text.strip()


def test_readme_three_lines_run():
    """The README's front-door example runs as written."""
    text = README.read_text(encoding="utf-8")
    block = re.search(r"```python\n(import magsus\n.*?)```", text, re.S)
    assert block, "the README shows the front door in a python block starting 'import magsus'"
    code = block.group(1)
    assert "magsus.load(" in code and "magsus.analyze(" in code
    ns: dict = {}
    exec(compile(code, "README.md", "exec"), ns)  # noqa: S102 - the README's own code


def _builtin_text(name: str) -> str:
    return (resources.files("magsus") / "data" / f"{builtin_name(name)}.toml").read_text()


@pytest.mark.parametrize("name", ["lgmss-5coil", "sym8", "mss", "rotor-two-magnet"])
def test_a_file_without_kind_is_read_by_its_keys(tmp_path, name):
    text = re.sub(
        r'(?m)^kind = "(planar-array|radial-bearing|stereotaxis-helmet|rotor)"\n',
        "",
        _builtin_text(name),
    )
    f = tmp_path / "nokind.toml"
    f.write_text(text)
    assert magsus.systems.kind_of(magsus.load(f)) == KIND_OF_BUILTIN[builtin_name(name)]


def test_unknown_or_ambiguous_kind_is_a_clear_error(tmp_path):
    f = tmp_path / "x.toml"
    f.write_text('kind = "levitron"\nname = "x"\n')
    with pytest.raises(ConfigError, match="unknown kind 'levitron': one of planar-array"):
        magsus.load(f)
    f.write_text('name = "x"\n')
    with pytest.raises(ConfigError, match="cannot tell what kind of system this is"):
        magsus.load(f)
    f.write_text('kind = "radial-bearing"\nname = "x"\n')
    with pytest.raises(ConfigError, match="poles"):
        magsus.load(f)
    with pytest.raises(ConfigError, match="not a magsus system"):
        magsus.analyze(object())


def test_engines_are_one_import_away():
    assert magsus.field_tensors is magsus.fields.field_tensors
    assert magsus.Coil is magsus.geometry.Coil
    with pytest.raises(AttributeError):
        magsus.no_such_thing  # noqa: B018 - the attribute access is the test


@pytest.mark.parametrize("name", ["lgmss-5coil", "lgmss-6coil", "lgmss-7coil", "lgmss-8coil"])
def test_planar_array_statespace_poles_are_the_reported_modes(name):
    result = magsus.analyze(magsus.load(name))
    ss = result.to_statespace()
    poles = np.asarray(ss.poles())
    modes = np.array([m.eigenvalue for m in result.modes])
    for z in modes:
        assert np.min(np.abs(poles - z)) <= 1e-9 * max(1.0, abs(z))
    assert ss.ninputs == result.n_coils and ss.noutputs == 5 and ss.nstates == 10
    assert ss.input_labels[0] == "I1 (A-turn)" and ss.state_labels[9] == "z"


def test_planar_array_currents_in_amperes_with_turns(tmp_path):
    text = re.sub(r"(?m)^\[coils\].*$", "[coils]\nturns = 2000", _builtin_text("lgmss-5coil"))
    f = tmp_path / "turns.toml"
    f.write_text(text)
    a = magsus.analyze(magsus.load(f))
    b = magsus.analyze(magsus.load("lgmss-5coil"))
    assert a.current_unit == "A" and b.current_unit == "A-turn"
    assert a.equilibrium_currents_SI == pytest.approx(b.equilibrium_currents_SI / 2000)
    d = a.to_dict()
    assert d["equilibrium_currents_SI"] == pytest.approx(list(a.equilibrium_currents_SI))
    # force per ampere: F_z of the equilibrium currents carries the weight (eq 52)
    ft = a.force_torque_per_unit_current
    fz = float(ft["Fz_N"] @ a.equilibrium_currents_SI)
    assert fz == pytest.approx(a.core.moment * a.bxz.value, rel=1e-9)


def test_rotor_files_of_the_older_form_still_load(tmp_path):
    """Before the kind key, rotor files gave their layout as kind = "two-magnet"."""
    text = _builtin_text("rotor-two-magnet").replace(
        'kind = "rotor"\nlayout = "two-magnet"', 'kind = "two-magnet"'
    )
    assert 'kind = "two-magnet"' in text
    f = tmp_path / "old.toml"
    f.write_text(text)
    old = magsus.load(f)
    assert old.kind == "rotor" and old.layout == "two-magnet"
    assert old == magsus.load("two-magnet").model_copy(update={"source": old.source})
    f.write_text(text.replace('kind = "two-magnet"', 'kind = "two-magnet"\nlayout = "four-magnet"'))
    with pytest.raises(ConfigError, match="disagree"):
        magsus.load(f)


@pytest.mark.parametrize("name", ["single-magnet", "two-magnet", "four-magnet"])
def test_rotor_statespace_poles_are_the_equilibrium_eigenvalues(name):
    """The closed loop linearized about the central equilibrium: poles = its eigenvalues to
    1e-9 relative; inputs are the magnet voltages, states named with units."""
    result = magsus.analyze(magsus.load(name))
    ss = result.to_statespace()
    poles = np.asarray(ss.poles())
    for z in result.equilibria[0].eigenvalues:
        assert np.min(np.abs(poles - z)) <= 1e-9 * max(1.0, abs(z))
    assert all(lab.endswith("(V)") for lab in ss.input_labels)
    assert all(lab.endswith(("(m)", "(m/s)", "(A)")) for lab in ss.state_labels)
    # B is the voltage response: a voltage drives its own magnet's current only (1/L), not the
    # position or velocity directly, and no other current
    b = np.asarray(ss.B)
    rows = [k for k, lab in enumerate(ss.state_labels) if lab.endswith("(A)")]
    assert len(rows) == ss.ninputs
    assert np.all(b[[k for k in range(ss.nstates) if k not in rows]] == 0)
    bc = b[rows]
    assert np.all(np.diag(bc) != 0) and np.all(bc - np.diag(np.diag(bc)) == 0)
    with pytest.raises(ConfigError, match="equilibrium must be between"):
        result.to_statespace(equilibrium=99)


API = ROOT / "docs" / "api.md"


@pytest.mark.slow
def test_api_page_examples_run():
    """Every python block of docs/api.md runs, in order, in one namespace."""
    blocks = re.findall(r"```python\n(.*?)```", API.read_text(encoding="utf-8"), re.S)
    assert len(blocks) >= 6
    ns: dict = {}
    for k, code in enumerate(blocks):
        exec(compile(code, f"docs/api.md block {k + 1}", "exec"), ns)  # noqa: S102 - the page


def test_load_and_analyze_doctests():
    import doctest

    import magsus.systems

    res = doctest.testmod(magsus.systems)
    assert res.attempted >= 3 and res.failed == 0
