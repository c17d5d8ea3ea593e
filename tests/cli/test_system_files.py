"""The ``--system`` option of every command: a built-in name, or a TOML file. Names that are no
built-in, missing or unreadable files, folders, pipes and devices, empty files, and files of
another kind of system each give exit status 2 and one message naming what was given and why
it is not a system description; never a traceback, and never a read that blocks.

Each case runs ``magsus.cli.main`` in-process and stops before any computation.
"""

from __future__ import annotations

import os

import pytest

from tests.clihelp import has, run_bad

COMMANDS = [["lgmss"], ["bearing"], ["rotor"], ["mss", "--table"]]
"""Every command that reads a system, with the options that make it read one."""

POINT = ["--point", "2.88", "2.09", "-2.89", "--direction", "0.736", "-0.624", "0.259"]


@pytest.mark.parametrize(
    "command, system, kind",
    [
        (["lgmss"], "rotor-two-magnet", "planar-array suspension"),
        (["rotor"], "lgmss-5coil", "rotor-bearing system"),
        (["bearing"], "mss", "reluctance actuator"),
        (
            ["mss", "--point", "0", "0", "0", "--direction", "1", "0", "0"],
            "sym8",
            "stereotaxis system",
        ),
    ],
)
def test_file_of_another_kind(capsys, command, system, kind):
    err = run_bad(capsys, [*command, "--system", system])
    has(err, system, f"not a {kind}", "another magsus command")


@pytest.mark.parametrize("command", COMMANDS)
def test_nonexistent_file(tmp_path, capsys, command):
    err = run_bad(capsys, [*command, "--system", str(tmp_path / "missing.toml")])
    has(err, "missing.toml", "file not found")


@pytest.mark.parametrize(
    "content, words",
    [
        (b"", "description is empty"),
        (b"name = 'x'\n[core\n", "not valid TOML"),
        (b"\xff\xfe\x00", "not a UTF-8 text file"),
    ],
)
def test_unreadable_or_empty_files(tmp_path, capsys, content, words):
    p = tmp_path / "odd.toml"
    p.write_bytes(content)
    for command in COMMANDS:
        has(run_bad(capsys, [*command, "--system", str(p)]), "odd.toml", words)


@pytest.mark.parametrize("command", [["lgmss"], ["rotor"], ["bearing"], ["mss", *POINT]])
def test_empty_system_name(capsys, command):
    has(run_bad(capsys, [*command, "--system", ""]), "no system given")


@pytest.mark.parametrize("command", [["rotor"], ["mss", *POINT]])
def test_directory_as_system(tmp_path, capsys, command):
    has(run_bad(capsys, [*command, "--system", str(tmp_path)]), "cannot read file")


def test_system_file_that_is_a_pipe(tmp_path, capsys):
    """A named pipe is not read (the read would block until someone writes to it)."""
    fifo = tmp_path / "sys.toml"
    os.mkfifo(fifo)
    has(run_bad(capsys, ["lgmss", "--system", str(fifo)]), "not a regular file")


@pytest.mark.parametrize("command", COMMANDS)
def test_dev_null_is_not_a_description(capsys, command):
    """A device is not a system file (a pipe or device could block the read)."""
    has(run_bad(capsys, [*command, "--system", "/dev/null"]), "/dev/null", "not a regular file")


@pytest.mark.parametrize("command", COMMANDS)
def test_file_without_toml_suffix_is_read(tmp_path, capsys, command):
    """An existing file without the .toml suffix is read as TOML (not looked up as a name)."""
    p = tmp_path / "mysystem"
    p.write_text('name = "x"\n', encoding="utf-8")
    has(run_bad(capsys, [*command, "--system", str(p)]), "mysystem", "required key is missing")


@pytest.mark.parametrize("name", ["LGMSS-5COIL", "lgmss_5coil", "5coil"])
def test_misspelt_builtin_name_lists_the_builtins(capsys, name):
    has(run_bad(capsys, ["lgmss", "--system", name]), "no such built-in system", "lgmss-5coil")
