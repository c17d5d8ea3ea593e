"""docs/formats.md lists every key of every kind (generated from the models and checked), and
every `magsus template KIND` loads unchanged and runs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import magsus
from magsus.cli import main
from magsus.formats import TEMPLATES, markdown, model_of, rows, template, undocumented

DOC = Path(__file__).resolve().parents[2] / "docs" / "formats.md"  # tests/project/ -> repository


def test_every_model_field_has_a_meaning():
    assert undocumented() == []


def test_the_formats_page_is_current():
    """docs/formats.md is the output of `python -m magsus.formats` (regenerate it when a
    model changes)."""
    assert DOC.read_text(encoding="utf-8") == markdown()


def test_the_page_names_every_key_in_its_table():
    text = DOC.read_text(encoding="utf-8")
    for kind in TEMPLATES:
        section = text.split(f"## {kind} ")[1].split("\n## ")[0]
        for r in rows(model_of(kind)):
            table = f"[{r['table']}]" if r["table"] else "(top level)"
            assert f"| {table} | `{r['key']}` |" in section, (kind, r["table"], r["key"])


COMMANDS = {
    "planar-array": ["lgmss"],
    "radial-bearing": ["bearing"],
    "stereotaxis-helmet": ["mss", "--point", "1", "2", "-1", "--direction", "0.3", "0.2", "0.9"],
    "rotor": ["rotor"],
}


@pytest.mark.parametrize("kind", TEMPLATES)
def test_every_template_loads_and_runs(kind, tmp_path, capsys):
    assert main(["template", kind]) == 0
    text = capsys.readouterr().out
    assert text == template(kind) and text.lstrip().startswith("#")
    f = tmp_path / f"{kind}.toml"
    f.write_text(text)
    system = magsus.load(f)
    assert magsus.systems.kind_of(system) == kind
    assert main([*COMMANDS[kind][:1], "--system", str(f), *COMMANDS[kind][1:], "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d
    options = {"samples": 100} if kind == "stereotaxis-helmet" else {}
    assert magsus.analyze(system, **options).to_dict()


def test_template_of_an_unknown_kind(capsys):
    with pytest.raises(SystemExit):
        main(["template", "levitron"])
