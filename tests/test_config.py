"""Generic TOML loading: clear errors naming the file and key."""

from importlib import resources

import pytest
from pydantic import field_validator

from magsus.config import StrictModel, load_system
from magsus.errors import ConfigError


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
