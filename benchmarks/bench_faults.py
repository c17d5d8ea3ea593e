"""Benchmark: the whole 11-case fault table of the 8-pole bearing (Meeker 1996, App. A.1).

1. The catalogue as the library runs it (``solve_catalogue``, default effort, 2 workers):
   wall time for all 93 maps (11 unique), target < 60 s on a 2-core machine (the
   dissertation: about 4.5 minutes for one case on an IBM RS6000).
2. Time to target, per unique case, in one process: starts polished one after the other
   until f_max reaches the catalogue's best minus 1e-4,
   - "ours": inherited solutions of the maps with one more failed coil, then the screened
     analytic-family starts (section 8.1), then the screened Newton starts;
   - "plain": the same epigraph SLSQP from random feasible Newton starts (no analytic,
     screened or inherited starts), each random seed run through Newton when needed,
     capped at ``PLAIN_CAP`` starts.
   The speed-up is the ratio of the summed times (start generation included); the ratio of
   the numbers of polished starts is reported too. The plain runs stop at the target they
   are told (an oracle): a real plain multi-start must keep polishing to be confident.

3. With ``--exhaustive N``: N polished starts per case (plus N/4 analytic) from another
   seed, to see whether a better optimum exists than the default search finds.

Writes benchmarks/results/faults.json and prints it.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # tiny matrices, several processes

import itertools  # noqa: E402 (after the environment set-up above)
import json  # noqa: E402 (after the environment set-up above)
import sys  # noqa: E402 (after the environment set-up above)
import time  # noqa: E402 (after the environment set-up above)
from pathlib import Path  # noqa: E402 (after the environment set-up above)

import numpy as np  # noqa: E402 (after the environment set-up above)

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from magsus.inverse import fault_catalogue as FC  # noqa: E402 (after the environment set-up above)
from magsus.inverse import fault_equations as FE  # noqa: E402 (after the environment set-up above)
from magsus.inverse import faults as F  # noqa: E402 (after the environment set-up above)
from magsus.parallel import single_threaded_blas  # noqa: E402 (after the environment set-up above)
from magsus.reference import meeker1996 as pub  # noqa: E402 (after the environment set-up above)
from magsus.systems.radial_bearing import sym8_model  # noqa: E402 (after the environment set-up above)

PUBLISHED = dict(zip(pub.APP_A_1_CASES, pub.APP_A_1_RELATIVE_LOAD_CAPACITY))
PLAIN_CAP = 400
SEEDS = (1, 2, 3)


def time_to_target(model, active, target, starts_fn, cap):
    """Polish starts in the order given until f_max >= target; (seconds, polished, best)."""
    t0 = time.perf_counter()
    starts, C, Ms, Vk = starts_fn()
    best = 0.0
    k = 0
    for k, W0 in enumerate(itertools.islice(starts, cap), 1):
        _, b = F._polish_one(Ms, Vk, C, W0, 80)
        if np.isfinite(b):
            best = max(best, 1.0 / b**2)
        if best >= target:
            break
    return time.perf_counter() - t0, k, best


def main() -> dict:
    model = sym8_model(0.5, 0.5)
    opts = F.SearchOptions(seed=0)
    t0 = time.perf_counter()
    cat = FC.solve_catalogue(model, 3, opts, workers=2)
    t_cat = time.perf_counter() - t0
    ref = cat.reference_f_max
    best = {s.active: s.f_max for s in cat.unique}
    group = model.symmetry

    # inherited starts as the catalogue uses them (from its own solutions)
    def inherited_for(active):
        nf = active.count("0")
        out = []
        for s in cat.unique:
            if s.active.count("0") != nf + 1:
                continue
            for img, op in FC.unique_orbit_ops(F.parse_active(s.active), group):
                if all(a or not b for a, b in zip(F.parse_active(active), img)):
                    out.append((s.f_max, op.apply_W(s.W)))
                    break
        out.sort(key=lambda t: -t[0])
        return [W for _, W in out[: opts.max_inherited]]

    per_case = []
    with single_threaded_blas():
        for active in pub.APP_A_1_CASES:
            act = F.parse_active(active)
            target = best[active] - 1e-4
            row = {
                "active": active,
                "f_max": best[active],
                "relative": 100 * best[active] / ref,
                "published": PUBLISHED[active],
                "ours": [],
                "plain": [],
            }
            for seed in SEEDS:

                def ours_fn(seed=seed, act=act, active=active):
                    o = F.SearchOptions(seed=seed)
                    st, org, (Ms, Vk, C, K) = F._start_pool(model, act, o, inherited_for(active))
                    pri = {"inherited": 0, "newton-screened": 1, "analytic": 2, "newton": 3}
                    order = sorted(range(len(st)), key=lambda i: pri[org[i]])  # stable
                    return [st[i] for i in order], C, Ms, Vk

                def plain_fn(seed=seed, act=act):
                    # random seed -> Newton -> polish, generated lazily 4 at a time
                    Ms, Vk, C, K = FE._reduced(model, act)
                    rng = np.random.default_rng(seed)

                    def gen():
                        while True:
                            W0 = FE._project(rng.uniform(-1, 1, (4, K.shape[1], 3)), C)
                            Wn, ok = FE._newton_batch(W0, Ms, C=C)
                            yield from Wn[ok]

                    return gen(), C, Ms, Vk

                row["ours"].append(time_to_target(model, act, target, ours_fn, 10**6))
                row["plain"].append(time_to_target(model, act, target, plain_fn, PLAIN_CAP))
            per_case.append(row)

    t_ours = sum(t for r in per_case for t, _, _ in r["ours"])
    t_plain = sum(t for r in per_case for t, _, _ in r["plain"])
    plain_missed = sum(1 for r in per_case for _, _, b in r["plain"] if b < r["f_max"] - 1e-4)
    ours_missed = sum(1 for r in per_case for _, _, b in r["ours"] if b < r["f_max"] - 1e-4)
    out = {
        "catalogue_seconds": t_cat,
        "catalogue_target_seconds": 60.0,
        "catalogue_under_target": t_cat < 60.0,
        "cpus": os.cpu_count(),
        "maps": len(cat.maps),
        "unique": len(cat.unique),
        "reference_f_max": ref,
        "cases": [
            {
                "active": r["active"],
                "f_max": r["f_max"],
                "relative_load_capacity": r["relative"],
                "published": r["published"],
                "beats_by_points": r["relative"] - r["published"],
                "n_local_optima": cat.solution(r["active"]).n_local_optima,
                "ours_seconds": [t for t, _, _ in r["ours"]],
                "ours_polished": [k for _, k, _ in r["ours"]],
                "plain_seconds": [t for t, _, _ in r["plain"]],
                "plain_polished": [k for _, k, _ in r["plain"]],
                "plain_reached": [bool(b >= r["f_max"] - 1e-4) for _, _, b in r["plain"]],
            }
            for r in per_case
        ],
        "time_to_target_ours_seconds": t_ours,
        "time_to_target_plain_seconds": t_plain,
        "speedup_over_plain_multistart": t_plain / t_ours if t_ours > 0 else None,
        "polished_to_target_ours": sum(k for r in per_case for _, k, _ in r["ours"]),
        "polished_to_target_plain": sum(k for r in per_case for _, k, _ in r["plain"]),
        "median_polished_ours": float(np.median([k for r in per_case for _, k, _ in r["ours"]])),
        "median_polished_plain": float(np.median([k for r in per_case for _, k, _ in r["plain"]])),
        "plain_runs_missing_target": plain_missed,
        "ours_runs_missing_target": ours_missed,
        "seeds": list(SEEDS),
        "plain_cap": PLAIN_CAP,
        "dissertation_seconds_per_case": 4.5 * 60,
        "note": (
            "time to target: starts polished one by one until f_max >= best - 1e-4; "
            "plain runs that never reach it within plain_cap starts count their full "
            "time (the speed-up is then a lower bound)"
        ),
    }
    return out


def exhaustive(polish: int, seed: int = 7) -> dict:
    """Many more starts per case (``--exhaustive N``): is a better optimum out there?"""
    model = sym8_model(0.5, 0.5)
    out = {}
    with single_threaded_blas():
        for active in pub.APP_A_1_CASES:
            t0 = time.perf_counter()
            o = F.SearchOptions(
                seed=seed,
                newton_starts=3 * polish,
                polish=polish,
                analytic_starts=polish // 2,
                polish_analytic=polish // 4,
            )
            st, org, (Ms, Vk, C, K) = F._start_pool(model, F.parse_active(active), o)
            res = [F._polish_one(Ms, Vk, C, W, 150) for W in st]
            f = [1 / b**2 for _, b in res if np.isfinite(b)]
            out[active] = {
                "best": max(f),
                "polished": len(st),
                "distinct_optima": len({round(x, 4) for x in f}),
                "seconds": time.perf_counter() - t0,
            }
    return out


if __name__ == "__main__":
    res = main()
    if "--exhaustive" in sys.argv:
        n = int(sys.argv[sys.argv.index("--exhaustive") + 1])
        ex = exhaustive(n)
        res["exhaustive"] = ex
        res["exhaustive_improves_on"] = [
            a
            for a, v in ex.items()
            if v["best"] > next(c["f_max"] for c in res["cases"] if c["active"] == a) + 1e-6
        ]
    path = Path(__file__).resolve().parent / "results" / "faults.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(res, indent=2))
    print(json.dumps(res, indent=2))
