"""Every configuration number is checked against the physical range of its unit at load time:
subnormal, near-overflow and absurd values are refused with the key and the unit (they pass
the finite checks, and would fail later with ZeroDivisionError, OverflowError or "SVD did not
converge")."""

from __future__ import annotations

import re
from importlib import resources

import pytest

import magsus
from magsus.cli import main
from magsus.config import builtin_name
from magsus.errors import ConfigError
from magsus.formats import RANGES, TEMPLATES, model_of, rows, template


def _text(name: str) -> str:
    return (resources.files("magsus") / "data" / f"{builtin_name(name)}.toml").read_text()


def _scalar_keys(kind: str) -> list[tuple[str, str, str]]:
    """(table, key, unit) of the scalar number keys with a physical range."""
    return [
        (r["table"], r["key"], r["unit"])
        for r in rows(model_of(kind))
        if r["unit"] in RANGES and r["type"] in ("number", 'number or "balance"')
    ]


@pytest.mark.parametrize("kind", TEMPLATES)
@pytest.mark.parametrize("bad", [5e-324, 1e308])
def test_extreme_numbers_are_refused_with_key_and_unit(kind, bad, tmp_path):
    base = template(kind)
    tried = 0
    for table, key, unit in _scalar_keys(kind):
        header = (
            ""
            if not table
            else (
                rf"^\[\[?{re.escape(table)}\]\]?[^\n]*\n"
                r"(?:(?!\[)[^\n]*\n)*?"
            )
        )
        pattern = re.compile(rf"(?m)({header})^{key} = [^\n#]*", re.M)
        if not pattern.search(base):
            continue
        text = pattern.sub(lambda m, key=key: f"{m.group(1)}{key} = {bad!r}", base, count=1)
        f = tmp_path / f"{key}.toml"
        f.write_text(text)
        with pytest.raises(ConfigError) as exc:
            magsus.load(f)
        msg = str(exc.value)
        assert exc.value.key and exc.value.key.endswith(key), (key, msg)
        assert ("physical range" in msg and unit in msg) or "must be" in msg, msg
        tried += 1
    assert tried >= 3, f"{kind}: only {tried} keys mutated"


@pytest.mark.parametrize(
    "argv, old, new, key",
    [
        (["lgmss"], "mass = 23.11", "mass = 5e-324", "core.mass"),
        (["lgmss", "--fields", "geometry"], "height = 0.9144", "height = 1e308", "core.height"),
        (["mss"], "thickness = 0.0701", "thickness = 5e-324", "pairs.x.thickness"),
        (["mss"], "outer_diameter = 0.3720", "outer_diameter = 1e308", "pairs.x.outer_diameter"),
    ],
)
def test_the_reported_extremes_give_one_line(argv, old, new, key, tmp_path, capsys):
    name = "lgmss-5coil" if argv[0] == "lgmss" else "mss"
    text = _text(name)
    assert old in text, old
    f = tmp_path / "x.toml"
    f.write_text(text.replace(old, new, 1))
    extra = ["--point", "1", "1", "1", "--direction", "1", "0", "0"] if argv[0] == "mss" else []
    assert main([argv[0], "--system", str(f), *argv[1:], *extra]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and f"key '{key}'" in err and "physical range" in err
    assert len(err.strip().splitlines()) == 1
