"""Shared helpers of the command-line tests: built-in system texts, edited copies of them, and
running the CLI in-process with its promises for bad input checked (exit status 2, one error
message, no traceback, no warning)."""

from __future__ import annotations

import re
import warnings
from importlib import resources
from pathlib import Path

from magsus.cli import main
from magsus.config import builtin_name

DATA = resources.files("magsus") / "data"


def builtin_text(name: str) -> str:
    """The TOML text of built-in system ``name``."""
    return (DATA / f"{builtin_name(name)}.toml").read_text(encoding="utf-8")


def written(tmp_path: Path, text: str, filename: str = "careless.toml") -> str:
    """``text`` written to a file in ``tmp_path``; its path."""
    p = tmp_path / filename
    p.write_text(text, encoding="utf-8")
    return str(p)


def variant(
    tmp_path: Path, name: str, old: str, new: str, filename: str = "bad-system.toml"
) -> str:
    """A copy of built-in system ``name`` with the text ``old`` replaced by ``new``; ``old``
    must occur, so that a changed built-in file fails loudly here."""
    text = builtin_text(name)
    assert old in text, (name, old)
    return written(tmp_path, text.replace(old, new, 1), filename)


def mutated(tmp_path: Path, name: str, old: str, new: str, filename: str = "careless.toml") -> str:
    """As :func:`variant` with ``old`` a regular expression (multiline, first match)."""
    out, n = re.subn(old, new, builtin_text(name), count=1, flags=re.M)
    assert n == 1, (name, old)
    return written(tmp_path, out, filename)


def run(capsys, argv: list[str]) -> tuple[int, str, str]:
    """Run the CLI in-process with RuntimeWarnings as errors; (exit code, stdout, stderr)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        try:
            rc = main(argv)
        except SystemExit as exc:  # argparse's own usage errors
            rc = exc.code
    out, err = capsys.readouterr()
    return rc, out, err


def run_bad(capsys, argv: list[str], *words: str) -> str:
    """Exit 2 with exactly one error message, no traceback and no warning, containing every
    one of ``words``; returns the message with whitespace collapsed."""
    rc, out, err = run(capsys, argv)
    assert rc == 2, (argv, rc, out[-500:], err[-500:])
    flat = " ".join(err.split())
    assert "Traceback" not in err and "Warning" not in err, err
    assert flat.count("error:") == 1, err
    has(flat, *words)
    return flat


def run_bad_without_nan(capsys, argv: list[str], *words: str) -> str:
    """:func:`run_bad`, and no NaN in the message (the word "nanometre" aside)."""
    flat = run_bad(capsys, argv, *words)
    assert "nan" not in flat.lower().replace("nanometre", ""), flat
    return flat


def has(text: str, *words: str) -> None:
    """Every one of ``words`` occurs in ``text`` (whitespace collapsed)."""
    flat = " ".join(text.split())
    for w in words:
        assert w in flat, (w, flat)
