"""Actuators shared by the tests of several inverse laws."""

from __future__ import annotations

import numpy as np

M3 = np.array(
    [
        [
            [1.744791, 2.33517, 0.911603],
            [2.33517, 0.35612, 1.427645],
            [0.911603, 1.427645, 0.64862],
        ],
        [
            [0.346228, -2.914404, 1.732742],
            [-2.914404, 0.351465, 2.128134],
            [1.732742, 2.128134, 1.967205],
        ],
    ]
)
"""A random 3-coil, 2-force actuator whose direct-optimal branch along +x ends at
|f| = 0.502304 (the KKT matrix of eq. 7.6 becomes singular) with the bias IO3; along +y the
branch reaches |f| = 2."""

IO3 = np.array([0.2539141910155627, 0.17648655235337135, -0.9509890012189064])
"""A bias vector of M3 (i_o' M_j i_o = 0, eq. 7.2)."""
