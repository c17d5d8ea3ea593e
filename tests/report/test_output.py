"""The report folder promise (magsus.report.output): a new report replaces only what an earlier
report wrote, keeps every other file under DIR where it is, swaps in one step so that an
interruption at any moment leaves the old or the new report complete at DIR, and leaves no
temporary folder behind after the next run."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from magsus.errors import ConfigError
from magsus.report import output
from magsus.report.output import (
    MANIFEST,
    check_destination,
    clean_leftovers,
    install,
    new_build_folder,
    user_files,
    write_manifest,
)
from tests.clihelp import has, run_bad


def _report(folder: Path, tag: str) -> None:
    """A complete fake report: index.html, results.json, two figures, a manifest."""
    (folder / "figures").mkdir(parents=True, exist_ok=True)
    (folder / "index.html").write_text(f"<title>magsus report</title>{tag}")
    (folder / "results.json").write_text(json.dumps({"magsus_version": "x", "tag": tag}))
    for k in range(2):
        (folder / "figures" / f"f{k}.png").write_text(tag)
    write_manifest(folder)


def _complete(folder: Path) -> str:
    """The tag of the complete report at ``folder`` (fails unless it is complete)."""
    tags = {
        (folder / "index.html").read_text().split("</title>")[1],
        json.loads((folder / "results.json").read_text())["tag"],
        (folder / "figures" / "f0.png").read_text(),
        (folder / "figures" / "f1.png").read_text(),
    }
    assert len(tags) == 1, f"a mix of two reports: {tags}"
    return tags.pop()


def _publish(out: Path, tag: str) -> None:
    tmp = new_build_folder(out)
    _report(tmp, tag)
    install(tmp, out)


def _leftovers(out: Path) -> list[str]:
    return sorted(p.name for p in out.parent.iterdir() if p.name.startswith(f".{out.name}."))


def test_user_files_anywhere_under_the_report_survive(tmp_path):
    out = tmp_path / "rep"
    _publish(out, "one")
    (out / "notes.txt").write_text("mine")
    (out / "figures" / "my-sketch.png").write_text("my figure")
    (out / "sub" / "deeper").mkdir(parents=True)
    (out / "sub" / "deeper" / "data.csv").write_text("1,2")
    os.symlink("notes.txt", out / "link-to-notes")
    assert user_files(out) == [
        "figures/my-sketch.png",
        "link-to-notes",
        "notes.txt",
        "sub/deeper/data.csv",
    ]
    _publish(out, "two")
    assert _complete(out) == "two"
    assert (out / "notes.txt").read_text() == "mine"
    assert (out / "figures" / "my-sketch.png").read_text() == "my figure"
    assert (out / "sub" / "deeper" / "data.csv").read_text() == "1,2"
    assert os.readlink(out / "link-to-notes") == "notes.txt"
    assert _leftovers(out) == []
    # the manifest lists only what the report wrote
    assert "notes.txt" not in json.loads((out / MANIFEST).read_text())["files"]


def test_a_user_file_named_like_a_report_file_stops_the_swap(tmp_path):
    """A user file that the new report would overwrite is not overwritten: the swap is
    refused with a message, and the old report stays."""
    out = tmp_path / "rep"
    _publish(out, "one")
    man = json.loads((out / MANIFEST).read_text())
    man["files"].remove("figures/f1.png")  # f1.png now counts as the user's
    (out / MANIFEST).write_text(json.dumps(man))
    tmp = new_build_folder(out)
    _report(tmp, "two")
    with pytest.raises(ConfigError, match="a file of yours"):
        install(tmp, out)
    assert _complete(out) == "one"


def test_legacy_report_without_manifest_and_a_foreign_site(tmp_path):
    """A report of a magsus without manifests is recognized (its files are replaced, others
    kept); a user's own web site with an index.html is not taken for a report."""
    old = tmp_path / "old"
    _report(old, "legacy")
    (old / MANIFEST).unlink()
    (old / "keep.txt").write_text("k")
    assert user_files(old) == ["keep.txt"]
    _publish(old, "new")
    assert _complete(old) == "new" and (old / "keep.txt").read_text() == "k"
    site = tmp_path / "site"
    site.mkdir()
    (site / "index.html").write_text("<html><title>My site</title></html>")
    with pytest.raises(ConfigError, match="holds no earlier report"):
        check_destination(site)


@pytest.mark.parametrize("when", ["before", "after"])
def test_interrupt_at_the_exchange(tmp_path, monkeypatch, when):
    """Ctrl-C just before or just after the atomic exchange: DIR holds one complete report."""
    out = tmp_path / "rep"
    _publish(out, "one")
    real = output._renameat2

    def interrupted(src, dst, flags):
        if when == "after":
            real(src, dst, flags)
        raise KeyboardInterrupt

    monkeypatch.setattr(output, "_renameat2", interrupted)
    tmp = new_build_folder(out)
    _report(tmp, "two")
    with pytest.raises(KeyboardInterrupt):
        install(tmp, out)
    assert _complete(out) == ("one" if when == "before" else "two")


_KILL_SCRIPT = textwrap.dedent("""
    import importlib, os, signal, sys
    from pathlib import Path
    from magsus.report import output
    sys.path.insert(0, sys.argv[3])  # this test module's folder; argv[4] is its name
    _report = importlib.import_module(sys.argv[4])._report
    out, point = Path(sys.argv[1]), sys.argv[2]
    real = output._renameat2
    def die(src, dst, flags):
        if point == "exchange-after":
            real(src, dst, flags)
        os.kill(os.getpid(), signal.SIGKILL)
    real_rename = Path.rename
    def rename(self, target):
        real_rename(self, target)
        if point == "fallback-between" and ".old-" in str(target):
            os.kill(os.getpid(), signal.SIGKILL)
        return Path(target)
    if point.startswith("exchange"):
        output._renameat2 = die
    else:
        output._renameat2 = lambda *a: False
        Path.rename = rename
    tmp = output.new_build_folder(out)
    _report(tmp, "two")
    output.install(tmp, out)
""")


@pytest.mark.parametrize("point", ["exchange-before", "exchange-after", "fallback-between"])
def test_sigkill_at_the_swap_and_the_next_run_cleans_up(tmp_path, point):
    """SIGKILL at the swap (with the atomic exchange, and between the two renames of the
    fallback): afterwards, or at the latest after the next run's clean-up, DIR holds a
    complete report and no temporary folder is left."""
    out = tmp_path / "rep"
    _publish(out, "one")
    proc = subprocess.run(
        [
            sys.executable,
            "-c",
            _KILL_SCRIPT,
            str(out),
            point,
            str(Path(__file__).parent),
            Path(__file__).stem,
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == -signal.SIGKILL, proc.stderr
    clean_leftovers(out)
    assert _complete(out) in ("one", "two")
    if point == "exchange-after":
        assert _complete(out) == "two"
    assert _leftovers(out) == []


def test_destination_checks(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ConfigError, match="refusing to replace the current folder"):
        check_destination(Path("."))
    (tmp_path / "f").write_text("x")
    with pytest.raises(ConfigError, match="not a folder"):
        check_destination(Path("f"))
    with pytest.raises(ConfigError, match="not a usable path"):
        check_destination(Path("x" * 300))
    with pytest.raises(ConfigError, match="cannot write in /proc"):
        check_destination(Path("/proc/magsus-report"))
    assert check_destination(Path("new-report")) == tmp_path / "new-report"
    assert not (tmp_path / "new-report").exists() and _leftovers(tmp_path / "new-report") == []


@pytest.mark.parametrize(
    "target, words",
    [
        ("/proc/magsus-x", "cannot write in /proc"),
        (".", "refusing"),
        ("", "refusing"),
        ("FILE", "not a folder"),
        ("NONEMPTY", "not empty"),
        ("SITE", "holds no earlier report"),
    ],
)
def test_report_bad_out(tmp_path, capsys, monkeypatch, target, words):
    """`magsus report --out` refuses a folder it cannot write, the current folder, a file, a
    folder of other files and a web site of one's own (exit status 2, one message), and
    leaves every file there as it was."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "FILE").write_text("x")
    (tmp_path / "NONEMPTY").mkdir()
    (tmp_path / "NONEMPTY" / "notes.txt").write_text("keep me")
    # a web site of one's own with an index.html is not an earlier report: replacing it would
    # delete the user's files
    site = tmp_path / "SITE"
    (site / "photos").mkdir(parents=True)
    (site / "index.html").write_text("<html></html>")
    (site / "precious.txt").write_text("keep me too")
    has(run_bad(capsys, ["report", "--out", target]), words)
    assert (tmp_path / "NONEMPTY" / "notes.txt").read_text() == "keep me"
    assert (site / "precious.txt").read_text() == "keep me too" and (site / "photos").is_dir()
