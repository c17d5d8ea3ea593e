"""TOML texts of small radial bearings in the non-dimensional form of Meeker (1996) App. A
(unit pole area, turns and gap), shared by the bearing tests of several folders."""

from __future__ import annotations

HEAD = 'name = "x"\nunits = "nondimensional"\narea = 1.0\nturns = 1.0\ngap = 1.0\n'
"""The top-level keys of a non-dimensional bearing file, without its poles."""

SYM8 = [22.5 + 45.0 * k for k in range(8)]
"""Pole angles of the symmetric 8-pole bearing of App. A, deg (pole 1 at 22.5 deg)."""


def radial(angles, extra: str = "") -> str:
    """``[[poles]]`` tables of a radial bearing with poles at ``angles`` (deg), each with the
    lines ``extra``."""
    return "".join(f"[[poles]]\nangle_deg = {a}\n{extra}\n" for a in angles)


def gradients(rows) -> str:
    """``[[poles]]`` tables of a general actuator, one gap-gradient row per pole."""
    return "".join(f"[[poles]]\ngap_gradient = {list(r)}\n" for r in rows)
