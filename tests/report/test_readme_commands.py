"""Every command of README.md's Usage section, run as a user would with its output piped
(a subprocess, stdout not a terminal): it succeeds and its output is never cut short (no
truncation ellipsis: "..." glued to a cut word or number, or the character U+2026).

The full report of the built-in studies (``magsus report --out DIR``, minutes) is left out;
commands that take more than a few seconds are marked slow. The example files a command
names (``my-array.toml``, ...) are written from ``magsus template``.
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[2] / "README.md"

SLOW = ("--faults", "--direct-optimal", "--basin", "report --system")
"""Commands that take more than a few seconds (tens for --faults)."""

SKIP = ("report --out DIR",)
"""Commands left out: the report of every built-in study takes minutes (CI runs it)."""

TRUNCATED = re.compile(r"\u2026|(?<=[^\s\[(])\.\.\.|\.\.\.(?=[^\s\])])")
"""A truncation ellipsis: U+2026, or "..." glued to the text it cuts ("abc...", "...xyz");
argparse's own notation (``COMMAND ...``, ``[FILE ...]``) is not one."""

TEMPLATE_OF = {
    "array": "planar-array",
    "bearing": "radial-bearing",
    "helmet": "stereotaxis-helmet",
    "rotor": "rotor",
}
"""The kind of an example file, from a word in its name (my-array.toml: planar-array)."""


def usage_commands() -> list[str]:
    """The ``magsus`` command lines of the bash blocks of README's Usage section, without
    their comments."""
    text = README.read_text(encoding="utf-8")
    start = text.index("## Usage")
    end = text.find("\n## ", start + 1)
    section = text[start : end if end > 0 else None]
    out = []
    for block in re.findall(r"```bash\n(.*?)```", section, flags=re.S):
        for line in block.splitlines():
            cmd = line.split("#", 1)[0].strip()
            if cmd.startswith("magsus ") or cmd == "magsus":
                out.append(cmd)
    return out


def _params():
    for cmd in usage_commands():
        marks = [pytest.mark.slow] if any(s in cmd for s in SLOW) else []
        if any(s in cmd for s in SKIP):
            marks.append(pytest.mark.skip(reason="the built-in report takes minutes (CI runs it)"))
        yield pytest.param(cmd, marks=marks, id=cmd[:60])


def test_the_usage_section_has_the_commands():
    cmds = usage_commands()
    assert len(cmds) >= 15
    assert any(c.startswith("magsus report --system") for c in cmds)


@pytest.mark.parametrize("cmd", list(_params()))
def test_readme_command_output_is_not_cut(cmd, tmp_path):
    from magsus.formats import template

    args = shlex.split(cmd)[1:]
    for a in args:
        if a.endswith(".toml") and not Path(a).exists():
            kind = next(k for w, k in TEMPLATE_OF.items() if w in a)
            (tmp_path / a).write_text(template(kind))
    proc = subprocess.run(
        [sys.executable, "-m", "magsus", *args],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        timeout=900,
    )
    out = proc.stdout
    assert proc.returncode == 0, out[-2000:]
    assert out.strip(), "no output"
    m = TRUNCATED.search(out)
    assert m is None, f"{cmd!r} printed a cut: {out[max(0, m.start() - 200) : m.end() + 200]}"
