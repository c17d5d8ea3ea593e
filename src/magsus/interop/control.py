"""python-control state-space models of magsus systems, with named states, inputs and outputs.

:func:`statespace` builds a ``control.StateSpace`` from matrices and names; the results of the
system analyses expose ``to_statespace()`` built on it:

* planar array (TP-3229 eqs 40, 49): the 10 states of eq 30, one input per coil in A (or
  ampere-turns when the file gives no turns), the five positions as outputs;
* rotor (Hebbale & Taylor): the closed-loop equations linearized about an equilibrium, the
  magnet voltages as inputs (V), the rotor displacement as outputs;
* radial bearing: the rigid mass ``m x'' = K_x x + K_i u`` of the operating point.

The poles of each model are the eigenvalues the analysis reports (tested to 1e-9 relative).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from magsus.errors import ConfigError


def statespace(
    a,
    b,
    c=None,
    d=None,
    *,
    states: Sequence[str],
    inputs: Sequence[str],
    outputs: Sequence[str] | None = None,
    name: str | None = None,
):
    """``control.StateSpace(a, b, c, d)`` with the given signal names.

    ``c`` defaults to the identity (all states measured) and ``d`` to zero.
    """
    import control

    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    n = a.shape[0]
    if a.shape != (n, n) or b.ndim != 2 or b.shape[0] != n:
        raise ConfigError(f"a must be square and b have as many rows (got {a.shape}, {b.shape})")
    c = np.eye(n) if c is None else np.asarray(c, dtype=float)
    d = np.zeros((c.shape[0], b.shape[1])) if d is None else np.asarray(d, dtype=float)
    outputs = list(states) if outputs is None else list(outputs)
    if len(states) != n or len(inputs) != b.shape[1] or len(outputs) != c.shape[0]:
        raise ConfigError(
            "one name per state, input and output is needed (got "
            f"{len(states)}/{n}, {len(inputs)}/{b.shape[1]}, "
            f"{len(outputs)}/{c.shape[0]})"
        )
    return control.ss(
        a, b, c, d, states=list(states), inputs=list(inputs), outputs=outputs, name=name
    )
