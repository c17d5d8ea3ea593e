"""One result protocol and one JSON serialization for every solver and analysis result.

Every result is a frozen dataclass. Those of solvers and analyses that can end in more than one
way follow :class:`Result`, the protocol of ``scipy.optimize.OptimizeResult``:

``ok`` (bool)
    True when the result is what was asked for.
``status`` (str)
    A short word from the documented set of the result type (its ``STATUSES``), e.g.
    ``"converged"``, ``"singular"``, ``"no-solution"``.
``message`` (str)
    One human sentence saying what happened, and why when it is not ``ok``.

:class:`Serializable` (which :class:`Result` extends) gives every result ``to_dict()``: its
dataclass fields (and the derived values it names in ``_json_extra``), with numpy arrays,
complex numbers and nested results turned into Python containers by :func:`plain`;
:func:`to_json` writes one JSON text (non-finite floats mapped by :func:`to_jsonable`).
"""

from __future__ import annotations

import dataclasses
import json
import math
from typing import Any, ClassVar

import numpy as np

__all__ = ["Result", "Serializable", "plain", "to_json", "to_jsonable"]


def plain(obj: Any) -> Any:
    """``obj`` as Python containers and numbers: numpy arrays become (nested) lists, numpy
    scalars Python numbers, complex numbers ``{"real", "imag"}``, objects with ``to_dict()``
    (every result) their dictionary. Non-finite floats are kept (:func:`to_jsonable` maps
    them for JSON)."""
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, np.generic):
        return plain(obj.item())
    if isinstance(obj, complex):
        return {"real": obj.real, "imag": obj.imag}
    if hasattr(obj, "to_dict"):
        return plain(obj.to_dict())
    return obj


def to_jsonable(obj: Any) -> Any:
    """``obj`` as plain JSON values (:func:`plain`, then NaN as ``None`` and +-inf as
    ``"inf"``/``"-inf"``, which JSON cannot hold)."""
    obj = plain(obj)
    if isinstance(obj, dict):
        return {k: to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None if math.isnan(obj) else ("inf" if obj > 0 else "-inf")
    return obj


def to_json(obj: Any, **kw: Any) -> str:
    """JSON text of results holding numpy arrays, complex numbers and dataclasses."""
    return json.dumps(to_jsonable(obj), **kw)


class Serializable:
    """``to_dict()`` for a dataclass: its fields, then the attributes named in
    ``_json_extra`` (derived values such as properties), minus those in ``_json_exclude``;
    ``_json_rename`` maps a field name to the key it is written under."""

    _json_exclude: ClassVar[tuple[str, ...]] = ()
    _json_extra: ClassVar[tuple[str, ...]] = ()
    _json_rename: ClassVar[dict[str, str]] = {}

    def to_dict(self) -> dict[str, Any]:
        """The result as Python containers (:func:`plain` of every field and extra)."""
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):  # type: ignore[arg-type]
            if f.name in self._json_exclude:
                continue
            out[self._json_rename.get(f.name, f.name)] = plain(getattr(self, f.name))
        for name in self._json_extra:
            out[name] = plain(getattr(self, name))
        return out


class Result(Serializable):
    """The ``ok`` / ``status`` / ``message`` protocol (see the module docstring).

    A subclass is a frozen dataclass with fields (or properties) ``status`` and ``message``
    and documents its statuses in ``STATUSES`` (status -> meaning); ``OK`` is the subset
    for which ``ok`` is True.
    """

    STATUSES: ClassVar[dict[str, str]] = {}
    OK: ClassVar[frozenset[str]] = frozenset()

    status: str
    message: str

    @property
    def ok(self) -> bool:
        """True when ``status`` is one of ``OK``."""
        return self.status in self.OK

    def to_dict(self) -> dict[str, Any]:
        """The fields as JSON values, with ``ok`` (:meth:`Serializable.to_dict`)."""
        out = super().to_dict()
        out.setdefault("ok", self.ok)
        return out
