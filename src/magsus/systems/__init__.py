"""The system kinds a user describes in a file, one package each, and the front door over them.

=======================  ============================  =======================================
kind                     package                       model :func:`load` returns
=======================  ============================  =======================================
``planar-array``         :mod:`.planar_array`          ``LgmssSystem`` (core, coils, table)
``radial-bearing``       :mod:`.radial_bearing`        ``RadialBearing``
``stereotaxis-helmet``   :mod:`.stereotaxis`           ``MSSSystem``
``rotor``                :mod:`.rotor`                 ``RotorSystem``
=======================  ============================  =======================================

A file may declare its kind at the top (``kind = "radial-bearing"``; the built-ins do); a file
without one is read when its top-level keys say which kind it is. :func:`analyze` runs the
kind's standard analysis. The packages are imported only when a system of their kind is used.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from magsus.config import COMMAND_OF_KIND, builtin_systems, read_toml, validate
from magsus.errors import ConfigError

KINDS = tuple(COMMAND_OF_KIND)
"""The system kinds, in the order of the table above."""

ROTOR_LAYOUTS = ("single-magnet", "two-magnet", "four-magnet")
"""Rotor layouts (older rotor files give their layout as ``kind``)."""

_SIGNATURE_KEYS = {
    "planar-array": ({"core", "coils"}, "[core] and [coils]"),
    "radial-bearing": ({"poles"}, "[[poles]]"),
    "stereotaxis-helmet": ({"seed_moment", "region"}, "seed_moment and [region]"),
    "rotor": ({"rotor", "magnet"}, "[rotor] and [magnet]"),
}
"""Top-level keys that identify a kind in a file without ``kind``."""


def detect_kind(data: dict[str, Any], source: str) -> str:
    """The kind of a parsed system file: its ``kind`` key, or the kind whose top-level keys it
    has. ConfigError when neither says (naming the kinds and their keys)."""
    kind = data.get("kind")
    if isinstance(kind, str) and kind in ROTOR_LAYOUTS:
        return "rotor"
    if kind is not None:
        if kind not in KINDS:
            raise ConfigError(
                f"unknown kind {kind!r}: one of {', '.join(KINDS)}", source=source, key="kind"
            )
        return kind
    hits = [k for k, (keys, _) in _SIGNATURE_KEYS.items() if keys <= set(data)]
    if len(hits) == 1:
        return hits[0]
    what = "; ".join(f"{k}: {desc}" for k, (_, desc) in _SIGNATURE_KEYS.items())
    raise ConfigError(
        'cannot tell what kind of system this is: give kind = "..." at the '
        f"top ({', '.join(KINDS)}), or the keys of one kind ({what})",
        source=source,
    )


def load(name_or_path: str | Path):
    """A system from a built-in name (see :func:`builtin_systems`) or a TOML file.

    Returns the kind's model; its ``kind`` attribute is one of :data:`KINDS`.

    Raises
    ------
    ConfigError
        Naming the file and the key when the description is not valid.

    Examples
    --------
    >>> import magsus
    >>> magsus.load("sym8").kind
    'radial-bearing'
    >>> magsus.load("lgmss-5coil").coils.count
    5
    """
    data, source = read_toml(name_or_path)
    kind = detect_kind(data, source)
    if kind == "planar-array":
        from magsus.systems.planar_array.schema import LgmssSystem

        return validate(LgmssSystem, data, source)
    if kind == "radial-bearing":
        from magsus.systems.radial_bearing.model import RadialBearing

        return RadialBearing.load(name_or_path)
    if kind == "stereotaxis-helmet":
        from magsus.systems.stereotaxis.schema import MSSSystem

        return validate(MSSSystem, data, source)
    from magsus.systems.rotor.schema import RotorSystem

    return validate(RotorSystem, data, source)


def kind_of(system: Any) -> str:
    """The kind of a loaded system (its ``kind`` attribute; a rotor model gives its layout
    there, which :data:`ROTOR_LAYOUTS` maps to ``"rotor"``)."""
    kind = getattr(system, "kind", None)
    if kind in ROTOR_LAYOUTS:
        return "rotor"
    if kind not in KINDS:
        raise ConfigError(
            f"not a magsus system (got {type(system).__name__}): load one with "
            "magsus.load(name_or_path)",
            param="system",
        )
    return kind


def analyze(system: Any, **options: Any):
    """The standard analysis of a system of any kind; ``options`` are the keywords of the
    kind's analysis.

    ==================  ===================================================================
    kind                analysis (and its options)
    ==================  ===================================================================
    planar-array        :func:`magsus.systems.planar_array.analyze` (``fields``, ``bxz``):
                        equilibrium, uncontrolled fields, modes, controllability, B_x null;
                        ``fields`` defaults to the printed table when the file has one,
                        else the coil geometry
    radial-bearing      :func:`magsus.systems.radial_bearing.analyze_bearing` (``failed``,
                        ``starts``, ``seed`` and the operating-point keywords): M_j,
                        realizability, W, inductance, the SI operating point
    stereotaxis-helmet  :func:`magsus.systems.stereotaxis.analyze` (``point``,
                        ``direction``, ``skid``, or ``samples``): currents per newton at a
                        point (m), or the helmet statistics over its region
    rotor               :func:`magsus.systems.rotor.analyze` (``gains``, ``speed``,
                        ``sweep``, ``simulate``, ``basin``, ...)
    ==================  ===================================================================

    Examples
    --------
    >>> import magsus
    >>> result = magsus.analyze(magsus.load("lgmss-5coil"))
    >>> result.controllable
    True
    """
    if isinstance(system, str | Path):
        system = load(system)
    kind = kind_of(system)
    if kind == "planar-array":
        from magsus.systems.planar_array import analyze as run

        if "fields" not in options:
            options["fields"] = "published" if system.published is not None else "geometry"
        return run(system, **options)
    if kind == "radial-bearing":
        from magsus.systems.radial_bearing import analyze_bearing

        return analyze_bearing(system, **options)
    if kind == "stereotaxis-helmet":
        from magsus.systems.stereotaxis.analysis import analyze as run

        return run(system, **options)
    from magsus.systems.rotor import analyze as run

    return run(system, **options)


__all__ = ["KINDS", "analyze", "builtin_systems", "detect_kind", "kind_of", "load"]
