"""Small helpers for figures (matplotlib, non-interactive Agg backend)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def new_figure(nrows: int = 1, ncols: int = 1, size: tuple[float, float] = (6.4, 4.4), **kw):
    """A new figure and axes (``plt.subplots`` with a constrained layout)."""
    return plt.subplots(nrows, ncols, figsize=size, layout="constrained", **kw)


def save(fig, path: Path, dpi: int = 110) -> str:
    """Save ``fig`` as PNG at ``path``, close it and return the file name."""
    path = Path(path)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path.name
