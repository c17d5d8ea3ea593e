"""Coils as magpylib sources: each thick winding as circular current loops.

A :class:`~magsus.geometry.Coil` carries a uniform current density over its rectangular winding
cross-section ``[inner_radius, outer_radius] x [-height/2, height/2]``. :func:`to_magpylib`
replaces it by ``n_radial x n_axial`` circular loops (``magpylib.current.Circle``) at the nodes
of a Gauss-Legendre rule over that cross-section, each carrying its weight's share of the coil's
ampere-turns, placed at the coil's position and turned so that positive current circulates
right-handed about the coil axis (as in :mod:`magsus.geometry`).

Accuracy: the loop sum is the Gauss-Legendre quadrature of the exact winding integral, which is
smooth away from the winding; with the default 8 x 8 loops its field agrees with the field
engine (:func:`magsus.fields.field_map`) to 1e-6 of the largest field magnitude at points
farther from every winding than the larger side of its cross-section (thickness or height;
tested at 100 random points in ``tests/project/test_interop.py``). magpylib uses the CODATA mu0,
1.3e-10 below the references' 4 pi 1e-7: far below that tolerance.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from magsus.errors import ConfigError
from magsus.fields.base import coil_frame
from magsus.geometry import Coil

DEFAULT_LOOPS = (8, 8)
"""Loops per winding, radial x axial, of :func:`to_magpylib`."""


def to_magpylib(
    coils: Sequence[Coil],
    ampere_turns: Sequence[float] | None = None,
    *,
    loops: tuple[int, int] = DEFAULT_LOOPS,
    names: Sequence[str] | None = None,
):
    """A ``magpylib.Collection`` holding one ``Collection`` of loops per coil.

    Parameters
    ----------
    coils : sequence of Coil
        The windings (m).
    ampere_turns : sequence of float, optional
        Ampere-turns of each coil, A (a current in amperes times the coil's turns); default
        1 A-turn in every coil.
    loops : (int, int)
        Loops per winding across (radial) and along (axial) the winding.
    names : sequence of str, optional
        Labels of the coils' collections (``style_label``).

    Returns
    -------
    magpylib.Collection
        Its ``getB(observers)`` is the total field in T at observers in m.
    """
    import magpylib as magpy
    from scipy.spatial.transform import Rotation

    coils = list(coils)
    at = np.ones(len(coils)) if ampere_turns is None else np.asarray(ampere_turns, float)
    if at.shape != (len(coils),) or not np.all(np.isfinite(at)):
        raise ConfigError(
            f"ampere_turns must be {len(coils)} finite numbers, one per coil "
            f"(got shape {at.shape})",
            param="ampere_turns",
        )
    nr, nz = (int(v) for v in loops)
    if nr < 1 or nz < 1:
        raise ConfigError(f"loops must be two positive integers (got {loops})", param="loops")
    xr, wr = np.polynomial.legendre.leggauss(nr)
    xz, wz = np.polynomial.legendre.leggauss(nz)
    out = magpy.Collection(style_label="magsus coils")
    for k, (coil, current) in enumerate(zip(coils, at)):
        frame = coil_frame(coil)
        rot = Rotation.from_matrix(frame)
        r = (
            0.5 * (coil.inner_radius + coil.outer_radius)
            + 0.5 * (coil.outer_radius - coil.inner_radius) * xr
        )
        z = 0.5 * coil.height * xz
        group = magpy.Collection(style_label=names[k] if names else f"coil {k + 1}")
        for ri, wi in zip(r, wr):
            for zj, wj in zip(z, wz):
                pos = np.asarray(coil.position) + frame[:, 2] * zj
                group.add(
                    magpy.current.Circle(
                        current=float(current) * wi * wj / 4.0,
                        diameter=2.0 * ri,
                        position=pos,
                        orientation=rot,
                    )
                )
        out.add(group)
    return out
