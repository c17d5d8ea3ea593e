"""The layout rules of docs/architecture.md, checked on the source tree.

* every package and module under src/magsus is named in docs/architecture.md;
* imports flow one way: stage packages (geometry, fields, actuators, inverse, dynamics) never
  import systems, reference, studies, report or commands, and import each other only in
  pipeline order; systems never import studies, report or commands; studies never import
  commands; nothing but the CLI (and commands themselves) imports commands;
* no source file is over 600 lines unless its docstring says why.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]  # tests/project/ -> the repository
SRC = ROOT / "src" / "magsus"
DOC = ROOT / "docs" / "architecture.md"

STAGES = ("geometry", "fields", "actuators", "inverse", "dynamics")
"""The engine packages, in pipeline order."""
SHARED = ("constants", "errors", "config", "formats", "results", "validate", "parallel", "plotting")
"""Modules every layer may use."""
MAX_LINES = 600


def _modules(src: Path = SRC) -> list[Path]:
    return sorted(p for p in src.rglob("*.py") if "__pycache__" not in p.parts)


def _layer(parts: tuple[str, ...]) -> str:
    """The top-level name of a module under magsus ("fields", "systems", "cli", ...)."""
    return parts[0] if parts else "__init__"


def _imports(path: Path) -> set[tuple[str, ...]]:
    """Every magsus module ``path`` imports, as name parts below magsus (``("fields",
    "base")``); ``from magsus import x`` counts as importing ``magsus.x``."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out: set[tuple[str, ...]] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name.split(".")[0] == "magsus":
                    out.add(tuple(a.name.split(".")[1:]))
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0, f"{path}: relative import (the tree uses absolute imports)"
            mod = (node.module or "").split(".")
            if mod[0] != "magsus":
                continue
            if len(mod) == 1:
                out.update((a.name,) for a in node.names)
            else:
                out.add(tuple(mod[1:]))
    return out


def _rel(path: Path, src: Path = SRC) -> tuple[str, ...]:
    return path.relative_to(src).with_suffix("").parts


def violations(src: Path = SRC) -> list[str]:
    """One line per import that breaks the rules of the module docstring."""
    bad = []
    for path in _modules(src):
        me = _rel(path, src)
        mine = _layer(me)
        for target in _imports(path):
            theirs = _layer(target)
            if theirs == mine or not target:
                continue
            why = None
            if mine in STAGES:
                if theirs in STAGES and STAGES.index(theirs) > STAGES.index(mine):
                    why = "a stage imports a later stage"
                elif theirs not in STAGES + SHARED:
                    why = f"a stage imports {theirs}"
            elif mine == "systems" and theirs in ("studies", "report", "commands", "cli"):
                why = f"systems import {theirs}"
            elif mine == "studies" and theirs in ("commands", "cli"):
                why = f"studies import {theirs}"
            elif theirs == "commands" and mine not in ("cli", "commands"):
                why = "only the CLI imports commands"
            elif mine in SHARED and theirs not in SHARED:
                why = f"shared module {mine} imports {theirs}"
            if why:
                bad.append(f"magsus.{'.'.join(me)} imports magsus.{'.'.join(target)}: {why}")
    return bad


def test_imports_flow_one_way():
    assert violations() == []


def test_the_rule_checker_sees_a_violation(tmp_path):
    """The checker is not vacuous: a stage importing a system or a later stage is reported,
    an import in pipeline order is not."""
    fake = tmp_path / "magsus"
    (fake / "inverse").mkdir(parents=True)
    (fake / "inverse" / "x.py").write_text(
        "from magsus.systems.rotor import analyze\nfrom magsus.actuators import circuit\n"
    )
    (fake / "fields").mkdir()
    (fake / "fields" / "y.py").write_text("import magsus.inverse.bias\n")
    (fake / "studies").mkdir()
    (fake / "studies" / "z.py").write_text("from magsus.commands.mss import run\n")
    found = violations(fake)
    assert len(found) == 3, found
    assert any(
        "inverse.x imports magsus.systems.rotor: a stage imports systems" in v for v in found
    )
    assert any(
        "fields.y imports magsus.inverse.bias: a stage imports a later stage" in v for v in found
    )
    assert any("studies.z imports magsus.commands.mss: studies import commands" in v for v in found)


def test_every_package_and_module_is_in_the_architecture_page():
    """Each package appears as ``name/`` and each module as ``name.py`` in
    docs/architecture.md, a module of a package after its package's ``name/``."""
    text = DOC.read_text(encoding="utf-8")
    missing = []
    for path in _modules():
        parts = _rel(path)
        if parts[-1] == "__init__":
            if len(parts) > 1 and f"{parts[-2]}/" not in text:
                missing.append("/".join(parts[:-1]) + "/")
            continue
        start = text.find(f"{parts[-2]}/") if len(parts) > 1 else 0
        if start < 0 or f"{parts[-1]}.py" not in text[start:]:
            missing.append("/".join(parts) + ".py")
    assert missing == [], f"not described in docs/architecture.md: {missing}"


@pytest.mark.parametrize("path", _modules(), ids=lambda p: "/".join(_rel(p)))
def test_no_file_over_600_lines_without_a_reason(path):
    lines = path.read_text(encoding="utf-8").count("\n")
    if lines <= MAX_LINES:
        return
    doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8"))) or ""
    assert "Length:" in doc, (
        f"{path.name} has {lines} lines (> {MAX_LINES}); split it, or "
        "say in its docstring why it is one file ('Length: ...')"
    )
