"""Loading system descriptions (magsus.config): clear errors naming the file and the key, and
for every number of every built-in system a ConfigError naming that key when it is replaced by
nan, inf, text or a boolean (``StrictModel``: finite numbers only, no coercion of text or
true/false to numbers); a file of one kind given to another kind's model is named as such."""

import copy
import math
import tomllib
from importlib import resources
from typing import Any

import pytest
from pydantic import field_validator

from magsus.config import StrictModel, builtin_systems, load_system, validate, wrong_kind
from magsus.errors import ConfigError
from magsus.systems.planar_array.schema import LgmssSystem
from magsus.systems.radial_bearing.schema import ReluctanceActuatorModel
from magsus.systems.rotor.schema import RotorSystem
from magsus.systems.stereotaxis import MSSSystem


class Thing(StrictModel):
    radius: float
    count: int

    @field_validator("radius")
    @classmethod
    def _pos(cls, v):
        if v <= 0:
            raise ValueError("must be positive")
        return v


def test_valid(tmp_path):
    p = tmp_path / "a.toml"
    p.write_text("radius = 0.5\ncount = 3\n")
    t = load_system(Thing, p)
    assert t.radius == 0.5 and t.count == 3


@pytest.mark.parametrize(
    "text, key, words",
    [
        ("radius = -1.0\ncount = 3\n", "radius", "must be positive"),
        ("radius = 1.0\n", "count", "missing"),
        ("radius = 'big'\ncount = 3\n", "radius", "number"),
        ("radius = 1.0\ncount = 3\ncolour = 2\n", "colour", "unknown key"),
    ],
)
def test_errors_name_file_and_key(tmp_path, text, key, words):
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(ConfigError) as exc:
        load_system(Thing, p)
    msg = str(exc.value)
    assert "bad.toml" in msg and f"'{key}'" in msg and words in msg


def test_not_toml(tmp_path):
    p = tmp_path / "x.toml"
    p.write_text("radius = = 2")
    with pytest.raises(ConfigError, match="not valid TOML"):
        load_system(Thing, p)


def test_unknown_builtin():
    with pytest.raises(ConfigError, match="no such built-in system"):
        load_system(Thing, "no-such-system")


def test_a_misspelt_key_is_named_first_with_a_suggestion(tmp_path):
    """A typo in a key is reported before the "required key is missing" it causes, with the
    closest key of its table; every problem of the file is listed, none masked."""
    from magsus.systems.planar_array import load_lgmss

    text = (resources.files("magsus") / "data" / "lgmss-5coil.toml").read_text(encoding="utf-8")
    f = tmp_path / "typo.toml"
    f.write_text(text.replace("mass =", "mas =", 1).replace("height =", "hieght =", 1))
    with pytest.raises(ConfigError) as exc:
        load_lgmss(f)
    msg = str(exc.value)
    assert exc.value.key == "core.mas"
    assert "unknown key 'mas' in [core]: did you mean 'mass'?" in msg
    assert "unknown key 'hieght' in [core]: did you mean 'height'?" in msg
    assert "key 'core.mass': required key is missing" in msg
    assert msg.index("did you mean 'mass'") < msg.index("required key is missing")
    f.write_text(text.replace("[core]", "[core]\nzzzz = 1", 1))
    with pytest.raises(ConfigError, match=r"unknown key 'zzzz' in \[core\] \(keys here: "):
        load_lgmss(f)


# ------------------------------------------------------------------ every built-in number
def model_of(name: str):
    if name.startswith("lgmss-"):
        return LgmssSystem
    if name.startswith("rotor-"):
        return RotorSystem
    if name == "mss" or name.startswith("mss-"):
        return MSSSystem
    return ReluctanceActuatorModel


def data_of(name: str) -> dict[str, Any]:
    text = (resources.files("magsus") / "data" / f"{name}.toml").read_text(encoding="utf-8")
    return tomllib.loads(text)


def numeric_leaves(d: Any, path: tuple = ()) -> list[tuple]:
    """Paths (keys and list indices) of every number (not bool) in a parsed TOML document."""
    out = []
    if isinstance(d, dict):
        for k, v in d.items():
            out += numeric_leaves(v, path + (k,))
    elif isinstance(d, list):
        for j, v in enumerate(d):
            out += numeric_leaves(v, path + (j,))
    elif isinstance(d, int | float) and not isinstance(d, bool):
        out.append(path)
    return out


def key_text(path: tuple) -> str:
    s = ""
    for p in path:
        s += f"[{p}]" if isinstance(p, int) else ("." if s else "") + p
    return s


def replaced(d: dict, path: tuple, value: Any) -> dict:
    d = copy.deepcopy(d)
    node = d
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value
    return d


SYSTEMS = builtin_systems()


def test_builtins_still_validate():
    for name in SYSTEMS:
        validate(model_of(name), data_of(name), name)


@pytest.mark.parametrize("name", SYSTEMS)
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, "1.0", True])
def test_every_number_rejects_bad_values(name, bad):
    """Each numeric key in turn set to ``bad``: a ConfigError naming exactly that key (or,
    inside a list, its element) and the file."""
    model, data = model_of(name), data_of(name)
    leaves = numeric_leaves(data)
    assert leaves
    for path in leaves:
        with pytest.raises(ConfigError) as exc:
            validate(model, replaced(data, path, bad), "sys.toml")
        msg = str(exc.value)
        key = key_text(path)
        assert exc.value.source == "sys.toml", msg
        # a bad list element is named by its key, or by the list's key and its position
        assert exc.value.key == key or (
            key.startswith(exc.value.key + "[") and f"element {key[len(exc.value.key) :]} " in msg
        ), (key, msg)
        if isinstance(bad, float):
            assert "finite" in msg or "valid integer" in msg, msg
        elif isinstance(bad, str):
            assert "not text" in msg, msg
        else:
            assert "not true" in msg, msg


@pytest.mark.parametrize("name", SYSTEMS)
def test_wrong_kind_is_named(name):
    """Each built-in file validated against the three other kinds of model."""
    own = model_of(name)
    for model in {LgmssSystem, RotorSystem, MSSSystem, ReluctanceActuatorModel} - {own}:
        with pytest.raises(ConfigError) as exc:
            validate(model, data_of(name), name)
        assert "not a " in str(exc.value) and model.toml_kind in str(exc.value)


def test_one_typo_is_not_a_wrong_kind():
    """A single misspelt key is reported as missing/unknown, not as another kind of file."""
    data = data_of("lgmss-5coil")
    data["cores"] = data.pop("core")
    assert wrong_kind(LgmssSystem, data, "x.toml") is None
    with pytest.raises(ConfigError) as exc:
        validate(LgmssSystem, data, "x.toml")
    assert exc.value.key in ("core", "cores")
