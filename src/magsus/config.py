"""TOML system descriptions: lookup of built-in systems and validation with clear errors.

Every study describes its systems with a pydantic model. :func:`load_system` reads a
built-in system (by name, from ``magsus/data/NAME.toml``) or a TOML file, validates it
against the model and turns any problem into a single :class:`~magsus.errors.ConfigError`
that names the file, the offending key and what is wrong.
"""

from __future__ import annotations

import re
import tomllib
import types
import typing
from importlib import resources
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

    model_config = ConfigDict(frozen=True, extra="forbid", strict=False,
                              str_strip_whitespace=True, allow_inf_nan=False)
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
                raise ValueError(f"{'element ' + at + ' ' if at else ''}must be a valid "
                                 f"{what}, not text (got {bad!r}): write numbers without "
                                 "quotes")
        if not _admits(ann, bool):
            found = _holds(v, bool)
            if found is not None:
                bad, at = found
                raise ValueError(f"{'element ' + at + ' ' if at else ''}must be a valid "
                                 f"{what}, not {str(bad).lower()}")
        return v


BUILTIN_ALIASES: dict[str, str] = {
    "sym8": "bearing-sym8", "asym6": "bearing-asym6", "sym4": "bearing-sym4",
    "3dof": "bearing-3dof", "single-magnet": "rotor-single-magnet",
    "two-magnet": "rotor-two-magnet", "four-magnet": "rotor-four-magnet",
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
    if not str(name_or_path).strip():
        raise ConfigError("no system given: name a built-in system or a TOML file "
                          f"(built-in systems: {', '.join(builtin_systems()) or 'none'})")
    p = Path(name_or_path)
    if p.suffix == ".toml" or p.exists():
        source = str(p)
        if p.exists() and not p.is_file() and not p.is_dir():
            raise ConfigError("not a regular file (a pipe, socket or device): give a TOML "
                              "file", source=source)
        if p.exists() and p.stat().st_size > MAX_TOML_BYTES:
            raise ConfigError(f"{p.stat().st_size} bytes: far larger than any system "
                              f"description (limit {MAX_TOML_BYTES} bytes)", source=source)
        try:
            text = p.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise ConfigError("file not found", source=source) from None
        except UnicodeDecodeError as exc:
            raise ConfigError(f"not a UTF-8 text file (byte {exc.start}): TOML files are "
                              "UTF-8 text", source=source) from None
        except OSError as exc:
            raise ConfigError(f"cannot read file ({exc.strerror})", source=source) from None
    else:
        res = resources.files("magsus") / "data" / f"{builtin_name(str(name_or_path))}.toml"
        source = f"built-in system '{builtin_name(str(name_or_path))}'"
        if not res.is_file():
            known = ", ".join(builtin_systems()) or "none"
            raise ConfigError(
                f"no such built-in system and no such file (built-in systems: {known})",
                source=str(name_or_path))
        text = res.read_text(encoding="utf-8")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"not valid TOML ({exc})", source=source) from None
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


def validation_error(exc: ValidationError, source: str) -> ConfigError:
    """Turn a pydantic ValidationError into one ConfigError naming the first bad key."""
    errs = exc.errors(include_url=False)
    first = errs[0]
    key = _format_loc(tuple(first.get("loc", ())))
    msg = first.get("msg", "invalid value")
    # pydantic prefixes custom errors with "Value error, "; drop it for readability
    msg = msg.removeprefix("Value error, ").removeprefix("Assertion failed, ")
    if first.get("type") == "missing":
        msg = "required key is missing"
    elif first.get("type") == "finite_number":
        msg = "must be a finite number (nan and inf are not allowed)"
    elif first.get("type") == "extra_forbidden":
        msg = "unknown key"
    elif "input" in first and first.get("type") not in ("value_error",):
        inp = first["input"]
        if not isinstance(inp, dict | list):
            msg = f"{msg} (got {inp!r})"
    if len(errs) > 1:
        msg += f" (and {len(errs) - 1} more problem{'s' if len(errs) > 2 else ''})"
    return ConfigError(msg, source=source, key=key or None)


def wrong_kind(model: type[BaseModel], data: Any, source: str) -> ConfigError | None:
    """A ConfigError when ``data`` is evidently a description of another kind (e.g. a rotor
    file given to ``magsus lgmss``): required top-level keys are missing AND several keys
    the model does not know are present. None otherwise (a typo in one key is reported by
    :func:`validation_error` as usual)."""
    if not isinstance(data, dict):
        return None
    fields = model.model_fields
    missing = [n for n, f in fields.items() if f.is_required() and n not in data]
    unknown = [k for k in data if k not in fields]
    if not missing or not unknown or len(missing) + len(unknown) < 3:
        return None
    kind = getattr(model, "toml_kind", None) or model.__name__
    return ConfigError(
        f"not a {kind} description: required top-level key(s) "
        f"{', '.join(repr(k) for k in missing)} missing and key(s) "
        f"{', '.join(repr(k) for k in unknown)} not used by this kind of file (is it a "
        "system for another magsus command?)", source=source)


def validate(model: type[M], data: dict[str, Any], source: str) -> M:
    """Validate parsed TOML data against ``model``; raise ConfigError on any problem."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        if isinstance(data, dict) and not data:
            kind = getattr(model, "toml_kind", None) or model.__name__
            need = [n for n, f in model.model_fields.items() if f.is_required()]
            raise ConfigError(f"the description is empty: a {kind} description needs the "
                              f"key(s) {', '.join(repr(k) for k in need)}",
                              source=source) from None
        raise (wrong_kind(model, data, source) or validation_error(exc, source)) from None


def load_system(model: type[M], name_or_path: str | Path) -> M:
    """Load and validate a system description (built-in name or TOML path)."""
    data, source = read_toml(name_or_path)
    return validate(model, data, source)
