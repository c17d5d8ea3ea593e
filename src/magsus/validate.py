"""Input checks of the public Python functions: arrays of real, finite numbers of the right
shape, positive scalars, counts. Every failure is a :class:`~magsus.errors.ConfigError` that
names the parameter (``param``), so a Python caller reads ``M must be ...`` and the command line
its option; never a raw numpy or scipy error, and never NaN passed on silently.
"""

from __future__ import annotations

from numbers import Integral, Real
from typing import Any

import numpy as np

from magsus.errors import ConfigError


def real_array(
    value: Any,
    name: str,
    *,
    ndim: int | tuple[int, ...] | None = None,
    shape: tuple[int | None, ...] | None = None,
    finite: bool = True,
    nonempty: bool = True,
) -> np.ndarray:
    """``value`` as a float array, or a ConfigError naming ``name``.

    Parameters
    ----------
    ndim : int or tuple of int, optional
        The accepted numbers of dimensions.
    shape : tuple, optional
        The required shape; ``None`` entries accept any length (and ``-1`` last entries are
        not supported: give ``ndim`` for free shapes).
    finite : bool
        Refuse NaN and infinity.
    nonempty : bool
        Refuse an array with no elements.
    """
    if value is None:
        raise ConfigError(f"{name} is required (got None)", param=name)
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{name} must be an array of numbers ({exc})", param=name) from None
    if arr.dtype == object:
        try:
            arr = arr.astype(float)
        except (TypeError, ValueError):
            raise ConfigError(
                f"{name} must be an array of numbers (got {value!r:.80})", param=name
            ) from None
    if arr.dtype.kind == "c":
        raise ConfigError(f"{name} must be real (got complex numbers)", param=name)
    if arr.dtype.kind not in "biuf":
        raise ConfigError(f"{name} must be an array of numbers (got dtype {arr.dtype})", param=name)
    arr = arr.astype(float)
    if ndim is not None:
        dims = (ndim,) if isinstance(ndim, int) else tuple(ndim)
        if arr.ndim not in dims:
            want = " or ".join(str(d) for d in dims)
            raise ConfigError(
                f"{name} must have {want} dimension(s) (got shape {arr.shape})", param=name
            )
    if shape is not None:
        if arr.ndim != len(shape) or any(
            s is not None and s != a for s, a in zip(shape, arr.shape)
        ):
            want = "(" + ", ".join("n" if s is None else str(s) for s in shape) + ")"
            raise ConfigError(f"{name} must have shape {want} (got {arr.shape})", param=name)
    if nonempty and arr.size == 0:
        raise ConfigError(f"{name} is empty", param=name)
    if finite and not np.all(np.isfinite(arr)):
        raise ConfigError(f"{name} must be finite (it holds NaN or infinity)", param=name)
    return arr


def positive(value: Any, name: str, unit: str = "", *, allow_zero: bool = False) -> float:
    """``value`` as a positive (or non-negative) finite float, or a ConfigError."""
    if isinstance(value, bool) or not isinstance(value, Real | np.floating | np.integer):
        raise ConfigError(
            f"{name} must be a number{', ' + unit if unit else ''} (got {value!r})", param=name
        )
    v = float(value)
    ok = np.isfinite(v) and (v >= 0 if allow_zero else v > 0)
    if not ok:
        what = "non-negative" if allow_zero else "positive"
        raise ConfigError(
            f"{name} must be a {what} finite number{', ' + unit if unit else ''} (got {value!r})",
            param=name,
        )
    return v


def count(value: Any, name: str, minimum: int = 1, maximum: int | None = None) -> int:
    """``value`` as an integer within ``[minimum, maximum]``, or a ConfigError."""
    if isinstance(value, bool) or not isinstance(value, Integral):
        raise ConfigError(f"{name} must be an integer (got {value!r})", param=name)
    v = int(value)
    if v < minimum or (maximum is not None and v > maximum):
        rng = f"at least {minimum}" if maximum is None else f"between {minimum} and {maximum}"
        raise ConfigError(f"{name} must be {rng} (got {v})", param=name)
    return v
