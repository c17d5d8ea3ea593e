"""The fault catalogue of a radial bearing: every coil-failure map with 0..k failed coils,
solved once per symmetry orbit (Meeker 1996, sections 8.4-8.5 and Appendix A.1).

:func:`solve_catalogue` enumerates every map with 0..k failed coils, reduces it by the
bearing's dihedral symmetry (found by testing M_j and V_s, not assumed; the maps and the group
are in :mod:`magsus.inverse.failure_maps`), solves each unique map once with the search of
:mod:`magsus.inverse.faults` (maps with more failures first, so that their optimal W seed the
maps they are contained in) and maps the solution to the rest of its orbit:
W' = P_sigma W diag(1, T') for the coil permutation P_sigma and force-frame rotation or
reflection T (eqs. 6.13-6.14, :func:`map_solution`).  Every mapped W is checked: its load
capacity (eq. 8.23), its eq.-6.11 residual and the force error of the current law
i = W [i_o; f/i_o] (eq. 6.12, :func:`force_error`).  The relative load capacity of App. A.1 is
the f_max of a map over that of the intact bearing; :func:`load_capacity_polar` gives the load
capacity versus force direction (eq. 8.21, the App. A.1 polar plots).

Units: those of the model (non-dimensional for the Appendix A bearing).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import Any

import numpy as np

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.capacity import load_capacity, load_capacity_vs_direction
from magsus.inverse.failure_maps import (
    SymmetryOp,
    map_string,
    symmetry_group,
    unique_failure_maps,
)
from magsus.inverse.fault_equations import FaultModel
from magsus.inverse.faults import (
    FaultSolution,
    SearchOptions,
    _finish,
    _linearizable_reason,
    _polish_chunk,
    _start_pool,
)
from magsus.parallel import single_threaded_blas
from magsus.results import Serializable


# ------------------------------------------------------------ symmetry map and checks
def map_solution(sol: FaultSolution, op: SymmetryOp) -> np.ndarray:
    """W of the image map op(active) from the solution of ``active`` (eqs. 6.13-6.14)."""
    return op.apply_W(sol.W)


def force_error(
    model: FaultModel, W: np.ndarray, n_dir: int = 16, magnitude: float | None = None
) -> float:
    """Max relative error of the forces the current law i = W[i_o; f/i_o] produces.

    Forces of the given magnitude (default 1) in ``n_dir`` directions with i_o = 1 (eq. 6.12);
    the force of the currents is i'M_ji (eq. 3.15).
    """
    th = 2 * np.pi * np.arange(n_dir) / n_dir
    mag = 1.0 if magnitude is None else magnitude
    f = mag * np.column_stack([np.cos(th), np.sin(th)])
    i = W[:, 0][None] + f @ W[:, 1:].T
    got = np.einsum("sa,jab,sb->sj", i, model.M, i)
    return float(np.max(np.abs(got - f)) / mag)


# ======================================================================= catalogue
@dataclass(frozen=True)
class FaultCatalogue(Serializable):
    """Every failure map with 0..max_failed failed coils, solved via symmetry.

    Attributes
    ----------
    unique : tuple of FaultSolution
        One solution per unique map (App. A.1 order).
    maps : tuple of dict
        Every map: active, representative, symmetry op, f_max, residual, force error,
        ``linearizable`` and ``reason`` for maps that cannot be linearized.
    infeasible : tuple of dict
        Unique maps that cannot be linearized, with the failing condition.
    reference_f_max : float or None
        f_max of the all-coils-active map (denominator of the relative load capacity); None
        when that map was not solved (then no relative load capacity exists).
    seconds : float
    """

    unique: tuple[FaultSolution, ...]
    maps: tuple[dict, ...]
    infeasible: tuple[dict, ...]
    reference_f_max: float | None
    seconds: float
    options: SearchOptions

    def relative(self, sol: FaultSolution) -> float:
        """Relative load capacity in percent of the all-active case (App. A.1).

        Raises
        ------
        InfeasibleError
            The all-coils-active map was not solved: there is no reference.
        """
        if self.reference_f_max is None:
            raise InfeasibleError(
                "the all-coils-active map was not bias-linearized: no "
                "reference load capacity, so no relative load capacity"
            )
        return 100.0 * sol.f_max / self.reference_f_max

    def solution(self, active: str) -> FaultSolution:
        for s in self.unique:
            if s.active == active:
                return s
        raise KeyError(active)

    def to_dict(self) -> dict[str, Any]:
        """The fields as JSON values; each unique solution with its relative load capacity
        (which needs the catalogue's reference, so it is not a field of the solution)."""
        out = super().to_dict()
        ok = self.reference_f_max is not None
        out["unique"] = [
            dict(s.to_dict(), relative_load_capacity=self.relative(s) if ok else None)
            for s in self.unique
        ]
        return out


def solve_catalogue(
    model: FaultModel,
    max_failed: int = 3,
    options: SearchOptions | None = None,
    *,
    workers: int | None = None,
    executor: Executor | None = None,
    progress: Callable[[int, int], None] | None = None,
    cases: Sequence[str] | None = None,
) -> FaultCatalogue:
    """Solve every unique failure map once (most failures first) and map to all maps.

    Maps with more failures are solved first so that their W seed the maps they are
    contained in (``SearchOptions.use_inherited``). ``progress(done, total)`` counts unique
    maps. ``cases`` restricts the search to some unique maps (strings).
    """
    with single_threaded_blas():
        return _solve_catalogue(model, max_failed, options, workers, executor, progress, cases)


def _solve_catalogue(
    model, max_failed, options, workers, executor, progress, cases
) -> FaultCatalogue:
    from magsus.parallel import default_workers, map_tasks

    opts = options or SearchOptions()
    t0 = time.perf_counter()
    group = model.symmetry or symmetry_group(model.M, model.stator.Vs, model.angles_deg)
    uniq = unique_failure_maps(model.n, max_failed, group)
    if cases is not None:
        want = set(cases)
        uniq = [u for u in uniq if u.string in want]
    if workers is not None and (
        isinstance(workers, bool) or int(workers) != workers or workers < 1
    ):
        raise ConfigError(f"workers must be a positive integer, got {workers!r}")
    nw = int(workers or default_workers())
    # no pool of our own: map_tasks starts one per level with at most as many processes as
    # that level has tasks (never more workers than tasks), or uses the caller's executor
    ex = executor
    solved: dict[tuple[bool, ...], FaultSolution] = {}
    infeasible: list[dict] = []
    done = 0
    levels = sorted({u.n_failed for u in uniq}, reverse=True)
    for lev in levels:
        batch = [u for u in uniq if u.n_failed == lev]
        jobs = []
        for u in batch:
            reason = _linearizable_reason(model, u.active)
            if reason:
                infeasible.append({"active": u.string, "reason": reason})
                continue
            inh = []
            if opts.use_inherited:
                # one image of every solved map with exactly one more failed coil whose
                # active coils are active here, best f_max first
                cand = []
                for rep, sol in solved.items():
                    if sum(not a for a in rep) != u.n_failed + 1:
                        continue
                    for img, op in unique_orbit_ops(rep, group):
                        if all(a or not b for a, b in zip(u.active, img)):
                            cand.append((sol.f_max, op.apply_W(sol.W)))
                            break
                cand.sort(key=lambda t: -t[0])
                inh = [W for _, W in cand[: opts.max_inherited]]
            t1 = time.perf_counter()
            st, org, (Ms, Vk, C, K) = _start_pool(model, u.active, opts, inh)
            if not st:
                infeasible.append(
                    {
                        "active": u.string,
                        "reason": "the min-norm Newton iteration (eqs. 6.19-6.24) converged "
                        f"from none of {opts.newton_starts} random starts and no "
                        "analytic family of section 8.1 applies",
                    }
                )
                continue
            jobs.append((u, st, org, Ms, Vk, C, K, time.perf_counter() - t1))
        tasks, owners = [], []
        for jn, (u, st, org, Ms, Vk, C, K, _) in enumerate(jobs):
            nchunk = max(1, min(len(st), nw))
            for c in range(nchunk):
                tasks.append((Ms, Vk, C, st[c::nchunk], opts.maxiter))
                owners.append((jn, c, nchunk))
        t1 = time.perf_counter()
        outs = map_tasks(_polish_chunk, tasks, workers=nw, executor=ex) if tasks else []
        share = (time.perf_counter() - t1) / max(1, len(jobs))
        for jn, (u, st, org, Ms, Vk, C, K, tscreen) in enumerate(jobs):
            res, orig = [], []
            for (j2, c, nchunk), out in zip(owners, outs):
                if j2 == jn:
                    res += out
                    orig += org[c::nchunk]
            try:
                sol = _finish(model, u.active, K, res, orig, tscreen + share)
            except InfeasibleError as exc:
                infeasible.append({"active": u.string, "reason": str(exc)})
                continue
            solved[u.active] = sol
        done += len(batch)
        if progress:
            progress(done, len(uniq))
    unique = tuple(solved[u.active] for u in uniq if u.active in solved)
    ref_key = tuple([True] * model.n)
    # the reference is the intact bearing's own f_max, never a stand-in: None when the
    # all-coils-on map was not solved (not linearizable, or left out by ``cases``)
    ref = float(solved[ref_key].f_max) if ref_key in solved else None
    bad = {d["active"]: d["reason"] for d in infeasible}
    maps = []
    for u in uniq:
        sol = solved.get(u.active)
        for img, op in u.orbit:
            if sol is None:
                maps.append(
                    {
                        "active": map_string(img),
                        "representative": u.string,
                        "symmetry": op.label,
                        "linearizable": False,
                        "reason": bad.get(u.string, ""),
                    }
                )
                continue
            W = op.apply_W(sol.W)
            from magsus.inverse.bias import bias_residual

            maps.append(
                {
                    "active": map_string(img),
                    "representative": u.string,
                    "symmetry": op.label,
                    "linearizable": True,
                    "f_max": float(load_capacity(model.stator, W).f_max),
                    "residual": bias_residual(W, model.M),
                    "force_error": force_error(model, W),
                    "failed_rows_zero": bool(np.all(W[~np.asarray(img)] == 0.0)),
                    "W": W.tolist(),
                }
            )
    return FaultCatalogue(
        unique, tuple(maps), tuple(infeasible), ref, time.perf_counter() - t0, opts
    )


def unique_orbit_ops(
    rep: tuple[bool, ...], group: Sequence[SymmetryOp]
) -> list[tuple[tuple[bool, ...], SymmetryOp]]:
    """Distinct images of a map under the group, with one op each."""
    seen: dict[tuple[bool, ...], SymmetryOp] = {}
    for op in group:
        img = op.apply_map(rep)
        seen.setdefault(img, op)
    return list(seen.items())


def load_capacity_polar(
    model: FaultModel, sol: FaultSolution, n_theta: int = 361
) -> tuple[np.ndarray, np.ndarray]:
    """Load capacity versus force direction (eq. 8.21 at the optimal bias): App. A.1 plots."""
    th = np.linspace(0, 2 * np.pi, n_theta)
    return th, load_capacity_vs_direction(model.stator, sol.W, th)
