"""Pieces every part of the rotor section uses: a Comparison in one call, the Hopf points
of the continued equilibrium itself, the fold speeds of a branch and the eigenvalue-loci
figure (Figs 6 and 10)."""

from __future__ import annotations

import numpy as np


def cmp(q, ours, pub, tol, ok, unit="", note=""):
    """A :class:`~magsus.report.Comparison` from positional fields."""
    from magsus.report import Comparison

    return Comparison(q, ours, pub, tol, ok, unit, note)


def central_hopf(branch) -> list:
    """Hopf bifurcations of a branch before its first fold (the continued equilibrium
    itself, not the branch it turns into)."""
    out = []
    for b in branch.bifurcations:
        if b.kind == "fold":
            break
        if b.kind == "hopf":
            out.append(b)
    return out


def fold_speeds(branch) -> list[float]:
    """Speeds (rpm) of the folds of a continued branch, in order."""
    return [b.p for b in branch.bifurcations if b.kind == "fold"]


def loci_figure(branch, path, xlim, title: str, caption: str, inset: float | None = None):
    """Eigenvalue loci of a continued branch up to its first fold, coloured by speed;
    ``inset`` (rad/s): zoom on the imaginary axis around this frequency (a Hopf crossing)."""
    from magsus.plotting import new_figure, save
    from magsus.report import Figure

    fig, ax = new_figure()
    upto = int(np.argmax(branch.p)) + 1  # the branch up to the fold
    ev = branch.eigenvalues[:upto]
    col = np.repeat(branch.p[:upto], ev.shape[1])
    sc = ax.scatter(ev.real.ravel(), ev.imag.ravel(), c=col, s=4, cmap="viridis")
    ax.axvline(0, color="k", lw=0.6)
    if inset is not None:
        axi = ax.inset_axes([0.13, 0.55, 0.32, 0.36])
        axi.scatter(
            ev.real.ravel(),
            ev.imag.ravel(),
            c=col,
            s=4,
            cmap="viridis",
            vmin=col.min(),
            vmax=col.max(),
        )
        axi.axvline(0, color="k", lw=0.6)
        axi.set_xlim(-40, 40)
        axi.set_ylim(0.6 * inset, 1.4 * inset)
        axi.tick_params(labelsize=6)
        axi.set_xlabel("Re (1/s)", fontsize=6, labelpad=2)
        axi.set_ylabel("Im (rad/s)", fontsize=6, labelpad=2)
        axi.set_title("Hopf crossing", fontsize=7)
    ax.set_xlim(*xlim)
    ax.set_xlabel("Re (1/s)")
    ax.set_ylabel("Im (rad/s)")
    ax.set_title(title)
    fig.colorbar(sc, ax=ax, label="rpm")
    return Figure(save(fig, path), caption)
