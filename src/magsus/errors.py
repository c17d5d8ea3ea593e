"""Exceptions raised by magsus for bad input and infeasible problems.

Library code raises these with a message a user can act on; the CLI prints the message and
exits with status 2, never a traceback.
"""

from __future__ import annotations


class MagsusError(Exception):
    """Base class of every error magsus reports to a user."""


class ConfigError(MagsusError, ValueError):
    """A system description is invalid.

    Parameters
    ----------
    message : str
        What is wrong.
    source : str, optional
        The file (or built-in system name) the description came from.
    key : str, optional
        Dotted path of the offending key, e.g. ``coils.inner_radius``.
    param : str or tuple of str, optional
        The Python parameter(s) the message names (e.g. ``"bias_level must be positive"``);
        the CLI shows its options instead.
    """

    def __init__(
        self,
        message: str,
        source: str | None = None,
        key: str | None = None,
        param: str | tuple[str, ...] | None = None,
    ):
        self.message = message
        self.source = source
        self.key = key
        self.param = param
        super().__init__(str(self))

    def __str__(self) -> str:
        where = []
        if self.source:
            where.append(str(self.source))
        if self.key:
            where.append(f"key '{self.key}'")
        prefix = ": ".join(where)
        return f"{prefix}: {self.message}" if prefix else self.message


class InfeasibleError(MagsusError):
    """A well-posed request has no solution (e.g. no bias vector exists, singular G).

    The message says which condition fails.
    """
