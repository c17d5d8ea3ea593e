"""Coil-failure maps of a radial bearing and its symmetry group (Meeker 1996, sec 8.4, App A.1).

A failure map says which coils are still active ("01111111": coil 1 failed, as App. A.1
writes them).  :func:`enumerate_failure_maps` lists every map with up to k failed coils,
:func:`symmetry_group` finds the rotations and reflections of the pole layout that leave the
force matrices M_j and the stator flux map V_s invariant (tested, not assumed), and
:func:`unique_failure_maps` groups the maps into orbits of that group (93 maps -> 11 unique
cases for the symmetric 8-pole bearing with up to 3 failures).  A solution for one map is
carried to the others of its orbit by :meth:`SymmetryOp.apply_W` (eqs. 6.13-6.14).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from magsus.errors import ConfigError
from magsus.results import Serializable

__all__ = [
    "SymmetryOp",
    "symmetry_group",
    "map_string",
    "parse_active",
    "parse_failed",
    "enumerate_failure_maps",
    "canonical_map",
    "UniqueMap",
    "unique_failure_maps",
]


@dataclass(frozen=True)
class SymmetryOp(Serializable):
    """A symmetry of the bearing: coil j -> coil perm[j], forces f -> T f.

    Currents i' = P i (i'[perm[j]] = i[j]) produce the force T f(i): P'M_lP = sum_m T_lm M_m.
    """

    perm: tuple[int, ...]
    T: tuple[tuple[float, float], tuple[float, float]]
    label: str

    @property
    def matrix(self) -> np.ndarray:
        """The permutation matrix P (P e_j = e_perm[j])."""
        n = len(self.perm)
        P = np.zeros((n, n))
        P[list(self.perm), np.arange(n)] = 1.0
        return P

    def apply_map(self, active: Sequence[bool]) -> tuple[bool, ...]:
        """The image of a failure map (active flags per coil)."""
        out = [False] * len(self.perm)
        for j, a in enumerate(active):
            out[self.perm[j]] = bool(a)
        return tuple(out)

    def apply_W(self, W: np.ndarray) -> np.ndarray:
        """W' = P W diag(1, T') (eqs. 6.13-6.14): realises force f with the image coils."""
        D = np.eye(3)
        D[1:, 1:] = np.asarray(self.T).T
        return self.matrix @ np.asarray(W, dtype=float) @ D


def _rot(phi: float) -> np.ndarray:
    c, s = np.cos(phi), np.sin(phi)
    return np.array([[c, -s], [s, c]])


def _refl(phi: float) -> np.ndarray:
    """Reflection about the line at angle phi."""
    c, s = np.cos(2 * phi), np.sin(2 * phi)
    return np.array([[c, s], [s, -c]])


def symmetry_group(
    M: np.ndarray, Vs: np.ndarray, angles_deg: Sequence[float], tol: float = 1e-9
) -> tuple[SymmetryOp, ...]:
    """Rotations and reflections of the pole layout that leave M_j and |V_s| invariant.

    Candidates map the pole angles onto themselves; each is kept only if
    P'M_lP = sum_m T_lm M_m (forces transform with T) and V_s P equals V_s up to a signed
    permutation of its rows (so the peak flux, hence f_max, is invariant).
    """
    th = np.deg2rad(np.asarray(angles_deg, dtype=float))
    n = th.size
    M = np.asarray(M, dtype=float)
    Vs = np.asarray(Vs, dtype=float)
    scale = max(float(np.max(np.abs(M))), 1e-300)
    vscale = max(float(np.max(np.abs(Vs))), 1e-300)

    def match(target):
        d = np.abs(np.mod(target[:, None] - th[None, :] + np.pi, 2 * np.pi) - np.pi)
        j = np.argmin(d, axis=1)
        if np.all(d[np.arange(n), j] < 1e-7) and len(set(j.tolist())) == n:
            return tuple(int(x) for x in j)
        return None

    cands: list[tuple[tuple[int, ...], np.ndarray, str]] = []
    for k in range(n):  # rotations taking pole 0 to pole k
        phi = th[k] - th[0]
        p = match(th + phi)
        if p is not None:
            cands.append((p, _rot(phi), f"rotation by {np.rad2deg(phi) % 360:.6g} deg"))
    for k in range(n):  # reflections about the bisector of poles 0, k
        axis = 0.5 * (th[0] + th[k])
        for ax in (axis, axis + np.pi / 2):
            p = match(2 * ax - th)
            if p is not None:
                lab = f"reflection about {np.rad2deg(ax) % 180:.6g} deg"
                if all(c[2] != lab for c in cands):
                    cands.append((p, _refl(ax), lab))
    out: list[SymmetryOp] = []
    for perm, T, lab in cands:
        op = SymmetryOp(perm, tuple(tuple(float(x) for x in r) for r in T), lab)
        P = op.matrix
        lhs = np.einsum("ai,jab,bk->jik", P, M, P)
        rhs = np.einsum("lm,mab->lab", T, M)
        if np.max(np.abs(lhs - rhs)) > tol * scale:
            continue
        VP = Vs @ P
        ok = all(
            np.min(np.minimum(np.max(np.abs(Vs - r), axis=1), np.max(np.abs(Vs + r), axis=1)))
            <= tol * vscale
            for r in VP
        )
        if ok:
            out.append(op)
    out.sort(key=lambda o: (o.label.startswith("reflection"), o.perm != tuple(range(n))))
    return tuple(out)


def map_string(active: Sequence[bool]) -> str:
    """ "01111111" style string ("1" = active coil, coil 1 first, as in App. A.1)."""
    return "".join("1" if a else "0" for a in active)


def parse_active(s: str, n: int | None = None) -> tuple[bool, ...]:
    """Parse an "01111111" map string."""
    s = s.strip()
    if not s or set(s) - {"0", "1"} or (n is not None and len(s) != n):
        raise ConfigError(
            f"a failure map is a string of {n or 'n'} characters 0/1 (1 = active coil); got {s!r}"
        )
    return tuple(c == "1" for c in s)


def parse_failed(failed: str | Sequence[int], n: int) -> tuple[bool, ...]:
    """Active flags from a list of failed coils, 1-based ("2,5" or [2, 5])."""
    if isinstance(failed, str):
        parts = [p for p in failed.replace(" ", "").split(",") if p]
        try:
            idx = [int(p) for p in parts]
        except ValueError as exc:
            raise ConfigError(
                f"--failed takes 1-based coil numbers like 2,5; got {failed!r}"
            ) from exc
    else:
        idx = [int(p) for p in failed]
    bad = [c for c in idx if not 1 <= c <= n]
    if bad:
        raise ConfigError(f"coil numbers must be between 1 and {n}; got {bad}")
    if len(set(idx)) != len(idx):
        raise ConfigError(f"a failed coil is listed twice: {idx}")
    return tuple(j + 1 not in set(idx) for j in range(n))


def enumerate_failure_maps(n: int, max_failed: int) -> list[tuple[bool, ...]]:
    """Every map with 0..max_failed failed coils of n (App. A.1: 93 for n = 8, k = 3)."""
    if max_failed < 0 or max_failed > n:
        raise ConfigError(f"max_failed must be between 0 and {n}; got {max_failed}")
    out = []
    for k in range(max_failed + 1):
        for failed in itertools.combinations(range(n), k):
            out.append(tuple(j not in failed for j in range(n)))
    return out


def canonical_map(
    active: Sequence[bool], group: Sequence[SymmetryOp]
) -> tuple[tuple[bool, ...], SymmetryOp]:
    """The representative of a map's orbit (smallest string, as App. A.1 lists them) and the
    symmetry op taking the representative to ``active``."""
    active = tuple(bool(a) for a in active)
    best: tuple[bool, ...] | None = None
    for op in group:
        img = op.apply_map(active)
        if best is None or map_string(img) < map_string(best):
            best = img
    assert best is not None
    for op in group:
        if op.apply_map(best) == active:
            return best, op
    raise AssertionError("symmetry group is not closed")  # pragma: no cover


@dataclass(frozen=True)
class UniqueMap(Serializable):
    """One unique failure map and the maps it stands for."""

    active: tuple[bool, ...]
    orbit: tuple[tuple[tuple[bool, ...], SymmetryOp], ...]

    _json_extra = ("string", "n_failed")

    @property
    def string(self) -> str:
        return map_string(self.active)

    @property
    def n_failed(self) -> int:
        return sum(not a for a in self.active)


def unique_failure_maps(n: int, max_failed: int, group: Sequence[SymmetryOp]) -> list[UniqueMap]:
    """All maps with 0..max_failed failures, grouped by symmetry (App. A.1: 93 -> 11).

    Ordered by number of failures, then by string (the order of App. A.1's table).
    """
    orbits: dict[tuple[bool, ...], list] = {}
    for act in enumerate_failure_maps(n, max_failed):
        rep, op = canonical_map(act, group)
        orbits.setdefault(rep, []).append((act, op))
    keys = sorted(orbits, key=lambda a: (sum(not x for x in a), map_string(a)))
    return [UniqueMap(k, tuple(orbits[k])) for k in keys]
