"""The built-in planar arrays (NASA TP-3229, Tables A1-A5) and edited copies of them, shared by
the planar-array tests of several folders."""

from __future__ import annotations

from functools import cache
from importlib import resources

from magsus.systems.planar_array.schema import LgmssSystem, load_lgmss


@cache
def builtin(n: int) -> LgmssSystem:
    """The built-in n-coil array (n = 5..8)."""
    return load_lgmss(f"lgmss-{n}coil")


def with_core(n: int, **core) -> LgmssSystem:
    """Built-in n-coil system with core values replaced, validated like a TOML file."""
    d = builtin(n).model_dump()
    d["core"].update(core)
    return LgmssSystem.model_validate(d)


def core_toml(n: int, tmp_path, core_lines: dict[str, str], name: str = "custom"):
    """The built-in n-coil TOML with [core] lines replaced (or added), written to a file."""
    text = (resources.files("magsus") / "data" / f"lgmss-{n}coil.toml").read_text()
    lines = text.splitlines()
    core_at = next(i for i, s in enumerate(lines) if s.startswith("[core]"))
    for key, line in core_lines.items():
        hits = [i for i, s in enumerate(lines) if s.split("=")[0].strip() == key]
        if hits:
            lines[hits[0]] = line
        else:
            lines.insert(core_at + 1, line)
    text = "\n".join(lines) + "\n"
    text = text.replace(f'name = "lgmss-{n}coil"', f'name = "{name}"')
    p = tmp_path / f"{name}.toml"
    p.write_text(text)
    return p
