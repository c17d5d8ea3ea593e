"""TOML system descriptions: lookup of built-in systems and validation with clear errors.

Every study describes its systems with a pydantic model. :func:`load_system` reads a
built-in system (by name, from ``magsus/data/NAME.toml``) or a TOML file, validates it
against the model and turns any problem into a single :class:`~magsus.errors.ConfigError`
that names the file, the offending key and what is wrong.
"""

from __future__ import annotations

import difflib
import math
import re
import tomllib
import types
import typing
from importlib import resources
from os import PathLike
from pathlib import Path
from typing import Any, ClassVar, TypeVar

from pydantic import BaseModel, ConfigDict, ValidationError, ValidationInfo, field_validator

from magsus.errors import ConfigError

M = TypeVar("M", bound=BaseModel)


def _admits(tp: Any, kind: type) -> bool:
    """True when the annotation ``tp`` accepts values of ``kind`` (str or bool) somewhere,
    or holds a nested model / ``Any`` (those validate their own input)."""
    if tp is Any or tp is kind or tp is object:
        return True
    if isinstance(tp, type):
        return issubclass(tp, BaseModel) or tp is kind or (kind is str and issubclass(tp, str))
    origin = typing.get_origin(tp)
    if origin is typing.Literal:
        return any(isinstance(a, kind) for a in typing.get_args(tp))
    if origin is typing.Annotated:
        return _admits(typing.get_args(tp)[0], kind)
    args = typing.get_args(tp)
    if origin in (typing.Union, types.UnionType) or args:
        return any(_admits(a, kind) for a in args if a is not Ellipsis)
    return True  # unknown construct: let pydantic decide


def _holds(v: Any, kind: type) -> tuple[Any, str] | None:
    """The first value of type ``kind`` in ``v`` (looking into lists, not into tables) and
    its position, e.g. ``("7", "[1]")``; None when there is none."""
    if isinstance(v, kind):
        return v, ""
    if isinstance(v, list | tuple):
        for j, x in enumerate(v):
            found = _holds(x, kind)
            if found is not None:
                return found[0], f"[{j}]{found[1]}"
    return None


class StrictModel(BaseModel):
    """Base for system descriptions: frozen, unknown keys rejected, no silent coercion of
    text or true/false to numbers, and no ``nan``/``inf`` where a number is expected (every
    physical value in a system description must be finite).

    ``toml_kind`` (class attribute) names what a file of this model describes, e.g.
    "planar-array suspension (magsus lgmss)": a file of another kind is then reported as
    such instead of as a list of missing keys.
    """

    model_config = ConfigDict(
        frozen=True, extra="forbid", strict=False, str_strip_whitespace=True, allow_inf_nan=False
    )
    toml_kind: ClassVar[str | None] = None

    @field_validator("*", mode="before")
    @classmethod
    def _no_text_for_numbers(cls, v: Any, info: ValidationInfo) -> Any:
        field = cls.model_fields.get(info.field_name or "")
        if field is None:
            return v
        ann = field.annotation
        if not (_admits(ann, float) or _admits(ann, int)):
            return v  # not a numeric field: pydantic's own message is clear
        what = "number" if _admits(ann, float) else "integer"
        if not _admits(ann, str):
            found = _holds(v, str)
            if found is not None:
                bad, at = found
                raise ValueError(
                    f"{'element ' + at + ' ' if at else ''}must be a valid "
                    f"{what}, not text (got {bad!r}): write numbers without "
                    "quotes"
                )
        if not _admits(ann, bool):
            found = _holds(v, bool)
            if found is not None:
                bad, at = found
                raise ValueError(
                    f"{'element ' + at + ' ' if at else ''}must be a valid "
                    f"{what}, not {str(bad).lower()}"
                )
        return v

    @field_validator("*", mode="after")
    @classmethod
    def _physical_range(cls, v: Any, info: ValidationInfo) -> Any:
        """Values outside the physical range of their unit (:data:`magsus.formats.RANGES`)
        are refused with the unit: subnormal and near-overflow numbers never reach the
        analyses."""
        from magsus.formats import out_of_range

        why = out_of_range(cls.__name__, info.field_name or "", v)
        if why:
            raise ValueError(why)
        return v


def positive_or_absent(v: float | None, what: str) -> float | None:
    """The body of a pydantic field validator: ``v`` absent (None) or a positive finite
    number, else ValueError naming ``what`` (StrictModel reports it with file and key)."""
    if v is not None and not (math.isfinite(v) and v > 0):
        raise ValueError(f"{what} must be positive (got {v:g})")
    return v


BUILTIN_ALIASES: dict[str, str] = {
    "sym8": "bearing-sym8",
    "sym8-si": "bearing-sym8-si",
    "asym6": "bearing-asym6",
    "sym4": "bearing-sym4",
    "3dof": "bearing-3dof",
    "single-magnet": "rotor-single-magnet",
    "two-magnet": "rotor-two-magnet",
    "four-magnet": "rotor-four-magnet",
}
"""Short names accepted for built-in systems (the names the commands have always taken)."""


def builtin_name(name: str) -> str:
    """The file name (without ``.toml``) of a built-in system given by name or alias."""
    return BUILTIN_ALIASES.get(name, name)


def builtin_systems(prefix: str = "") -> list[str]:
    """Names of the built-in systems (TOML files shipped in ``magsus/data``); the short
    aliases of :data:`BUILTIN_ALIASES` are accepted too."""
    files = resources.files("magsus") / "data"
    names = sorted(p.name[:-5] for p in files.iterdir() if p.name.endswith(".toml"))
    return [n for n in names if n.startswith(prefix)]


MAX_TOML_BYTES = 10_000_000
"""Largest system file read (a coil table of thousands of entries is far below this)."""

MAX_TOML_DEPTH = 32
"""Deepest nesting of arrays and inline tables read (the built-in files nest 3 deep; Python's
TOML parser recurses per level and fails near a thousand)."""


def _shorten(text: str, limit: int = 120) -> str:
    """``text`` cut to ``limit`` characters for a message (a 4000-character name says no more
    than its start and end)."""
    return text if len(text) <= limit else f"{text[: limit // 2]}...{text[-limit // 2 :]}"


def _nesting_depth(text: str) -> int:
    """The deepest nesting of ``[``/``{`` in TOML ``text`` outside strings and comments (table
    headers such as ``[[coil]]`` count their brackets too, which only adds 2)."""
    depth = worst = 0
    quote = None
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if quote:
            if c == "\\" and quote == '"':
                i += 2
                continue
            if c == quote:
                quote = None
        elif c in "\"'":
            quote = c
        elif c == "#":
            j = text.find("\n", i)
            i = n if j < 0 else j
            continue
        elif c in "[{":
            depth += 1
            worst = max(worst, depth)
        elif c in "]}":
            depth = max(0, depth - 1)
        i += 1
    return worst


def _read_file(p: Path, source: str) -> str:
    """The text of system file ``p``, or a ConfigError saying why it cannot be read."""
    source = _shorten(source)
    try:
        if p.exists() and not p.is_file() and not p.is_dir():
            raise ConfigError(
                "not a regular file (a pipe, socket or device): give a TOML file", source=source
            )
        if p.exists() and p.stat().st_size > MAX_TOML_BYTES:
            raise ConfigError(
                f"{p.stat().st_size} bytes: far larger than any system "
                f"description (limit {MAX_TOML_BYTES} bytes)",
                source=source,
            )
        return p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError("file not found", source=source) from None
    except UnicodeDecodeError as exc:
        raise ConfigError(
            f"not a UTF-8 text file (byte {exc.start}): TOML files are UTF-8 text", source=source
        ) from None
    except OSError as exc:
        raise ConfigError(f"cannot read file ({exc.strerror})", source=source) from None


def read_toml(name_or_path: str | Path) -> tuple[dict[str, Any], str]:
    """Read a built-in system by name or a TOML file by path.

    Returns
    -------
    data : dict
        The parsed TOML document.
    source : str
        A human-readable name of where it came from (for error messages).
    """
    text: str
    if not isinstance(name_or_path, str | PathLike):
        raise ConfigError(
            f"a system is named by a string or a path (got {type(name_or_path).__name__}): "
            f"a built-in name such as {', '.join(builtin_systems()[:3])} or a TOML file"
        )
    if not str(name_or_path).strip():
        raise ConfigError(
            "no system given: name a built-in system or a TOML file "
            f"(built-in systems: {', '.join(builtin_systems()) or 'none'})"
        )
    p = Path(name_or_path)
    try:
        is_file_name = p.suffix == ".toml" or p.exists()
    except OSError as exc:  # e.g. a name longer than the file system allows
        raise ConfigError(
            f"not a usable file name ({exc.strerror})", source=_shorten(str(p))
        ) from None
    if is_file_name:
        source = _shorten(str(p))
        text = _read_file(p, source)
    else:
        res = resources.files("magsus") / "data" / f"{builtin_name(str(name_or_path))}.toml"
        source = f"built-in system '{builtin_name(str(name_or_path))}'"
        if not res.is_file():
            known = ", ".join(builtin_systems()) or "none"
            raise ConfigError(
                f"no such built-in system and no such file (built-in systems: {known})",
                source=_shorten(str(name_or_path)),
            )
        text = res.read_text(encoding="utf-8")
    depth = _nesting_depth(text)
    if depth > MAX_TOML_DEPTH:
        raise ConfigError(
            f"arrays or tables nested {depth} levels deep: far deeper than any "
            f"system description (limit {MAX_TOML_DEPTH})",
            source=source,
        )
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"not valid TOML ({exc})", source=source) from None
    except RecursionError:  # pragma: no cover - the depth check comes first
        raise ConfigError("nested too deeply to read", source=source) from None
    return data, source


_TYPE_TAG = re.compile(r"^(float|int|str|bool|none|[a-z][a-z0-9_-]*\[.*\])$")
"""Location parts pydantic adds for union members (``gap.float``, ``literal['balance']``):
not keys of the file."""


def _format_loc(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, str) and _TYPE_TAG.match(part):
            continue
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


MAX_LISTED_PROBLEMS = 8
"""At most this many problems of one file are spelled out in its error (the count of the rest
is given)."""


def _model_at(model: type[BaseModel] | None, loc: tuple[Any, ...]) -> type[BaseModel] | None:
    """The pydantic model that holds the key at ``loc`` (a location of a validation error,
    without its last part), following nested models, lists and optional values."""
    for part in loc:
        if model is None:
            return None
        if isinstance(part, int):
            continue
        field = model.model_fields.get(str(part))
        if field is None:
            return None
        model = _inner_model(field.annotation)
    return model


def _inner_model(tp: Any) -> type[BaseModel] | None:
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return tp
    for arg in typing.get_args(tp):
        found = _inner_model(arg)
        if found is not None:
            return found
    return None


def _problem(err: dict[str, Any], model: type[BaseModel] | None) -> tuple[str, str]:
    """(key, what is wrong) of one pydantic error, in the words of a file's author."""
    loc = tuple(err.get("loc", ()))
    key = _format_loc(loc)
    msg = err.get("msg", "invalid value")
    # pydantic prefixes custom errors with "Value error, "; drop it for readability
    msg = msg.removeprefix("Value error, ").removeprefix("Assertion failed, ")
    kind = err.get("type")
    if kind == "missing":
        msg = "required key is missing"
    elif kind == "finite_number":
        msg = "must be a finite number (nan and inf are not allowed)"
    elif kind == "extra_forbidden":
        name = str(loc[-1]) if loc else key
        where = _format_loc(tuple(p for p in loc[:-1] if not isinstance(p, int)))
        parent = _model_at(model, tuple(p for p in loc[:-1] if isinstance(p, str)))
        known = [k for k in (parent.model_fields if parent else {}) if k != "toml_kind"]
        close = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
        msg = (
            f"unknown key '{name}'"
            + (f" in [{where}]" if where else "")
            + (
                f": did you mean '{close[0]}'?"
                if close
                else (f" (keys here: {', '.join(known)})" if known else "")
            )
        )
    elif "input" in err and kind not in ("value_error",):
        inp = err["input"]
        if not isinstance(inp, dict | list):
            msg = f"{msg} (got {inp!r})"
    return key, msg


def validation_error(
    exc: ValidationError, source: str, model: type[BaseModel] | None = None
) -> ConfigError:
    """One ConfigError listing every problem of a file (the first one's key as its ``key``):
    an unknown key with the closest known key of its table, a missing key, a bad value."""
    errs = exc.errors(include_url=False)
    # a misspelt key first: it explains the "required key is missing" that comes with it
    errs = sorted(errs, key=lambda e: e.get("type") != "extra_forbidden")
    problems = [_problem(e, model) for e in errs]
    key, msg = problems[0]
    rest = problems[1:MAX_LISTED_PROBLEMS]
    if rest:
        msg += "; and " + "; ".join(f"key '{k}': {m}" if k else m for k, m in rest)
    if len(problems) > MAX_LISTED_PROBLEMS:
        n = len(problems) - MAX_LISTED_PROBLEMS
        msg += f"; and {n} more problem{'s' if n > 1 else ''}"
    return ConfigError(msg, source=source, key=key or None)


COMMAND_OF_KIND = {
    "planar-array": "magsus lgmss",
    "radial-bearing": "magsus bearing",
    "stereotaxis-helmet": "magsus mss",
    "rotor": "magsus rotor",
}
"""The system kinds a file may declare (``kind = "..."``) and the command of each."""


def wrong_kind(model: type[BaseModel], data: Any, source: str) -> ConfigError | None:
    """A ConfigError when ``data`` is evidently a description of another kind (e.g. a rotor
    file given to ``magsus lgmss``): required top-level keys are missing AND several keys
    the model does not know are present. None otherwise (a typo in one key is reported by
    :func:`validation_error` as usual)."""
    if not isinstance(data, dict):
        return None
    fields = model.model_fields
    mine = fields["kind"].default if "kind" in fields else None
    theirs = data.get("kind")
    if (
        isinstance(mine, str)
        and isinstance(theirs, str)
        and theirs != mine
        and theirs in COMMAND_OF_KIND
    ):
        what = getattr(model, "toml_kind", None) or mine
        return ConfigError(
            f"this file describes a {theirs} (kind = {theirs!r}), not a "
            f"{what}: it is a system for another magsus command, "
            f"{COMMAND_OF_KIND[theirs]}",
            source=source,
            key="kind",
        )
    missing = [n for n, f in fields.items() if f.is_required() and n not in data]
    unknown = [k for k in data if k not in fields]
    if not missing or not unknown or len(missing) + len(unknown) < 3:
        return None
    kind = getattr(model, "toml_kind", None) or model.__name__
    return ConfigError(
        f"not a {kind} description: required top-level key(s) "
        f"{', '.join(repr(k) for k in missing)} missing and key(s) "
        f"{', '.join(repr(k) for k in unknown)} not used by this kind of file (is it a "
        "system for another magsus command?)",
        source=source,
    )


def validate(model: type[M], data: dict[str, Any], source: str) -> M:
    """Validate parsed TOML data against ``model``; raise ConfigError on any problem."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        if isinstance(data, dict) and not data:
            kind = getattr(model, "toml_kind", None) or model.__name__
            need = [n for n, f in model.model_fields.items() if f.is_required()]
            raise ConfigError(
                f"the description is empty: a {kind} description needs the "
                f"key(s) {', '.join(repr(k) for k in need)}",
                source=source,
            ) from None
        raise (wrong_kind(model, data, source) or validation_error(exc, source, model)) from None


def load_system(model: type[M], name_or_path: str | Path) -> M:
    """Load and validate a system description (built-in name or TOML path)."""
    data, source = read_toml(name_or_path)
    return validate(model, data, source)
