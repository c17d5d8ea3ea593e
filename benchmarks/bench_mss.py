"""Benchmark of the Magnetic Stereotaxis System inverse (Meeker 1996, ch 10).

Writes ``benchmarks/results/mss.json`` and prints it.  Targets (issue "Magnetic Stereotaxis
System"): no-skid currents for 10,000 (point, direction) pairs < 5 s; 100,000 directions at one
point < 1 s (batched 6x6 solves); the full table set of three modes (Tables 10.3-10.5) < 2 s.
For the 10,000 pairs the time of the coil field engine (B, D at 10,000 points, computed with
``order=1``: no second gradient) is reported separately from the inverse itself, and the
end-to-end time (fields + inverse in one call, best of three) is what the target refers to.
Beyond the issue: the same 10,000 pairs for the eight-coil helmet ``mss-corners`` (minimum-norm
inverse of the 6 x 8 system), as a ratio to the six-coil time, and ``helmet_statistics``
(4000 no-skid + 400 unlimited-skid cases) for both helmets.

Run: ``PYTHONPATH=src python benchmarks/bench_mss.py``
"""

from __future__ import annotations

import json
import os
import platform
import time
from pathlib import Path

import numpy as np

from magsus.inverse import skid as st
from magsus.reference.meeker1996 import TABLE_10_2_POINTS_CM
from magsus.systems import stereotaxis as mw

CPU = {}


def best_of(fn, repeat=3, key=None):
    """Best wall time of ``repeat`` runs (and the CPU time of that run in CPU[key])."""
    ts, cs = [], []
    out = None
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        out = fn()
        ts.append(time.perf_counter() - t)
        cs.append(time.process_time() - c)
    if key:
        CPU[key] = cs[int(np.argmin(ts))]
    return min(ts), out


def main() -> dict:
    system = mw.load_mss()
    g = system.seed_moment
    rng = np.random.default_rng(0)
    n = 10_000
    lo = np.array([system.region.x[0], system.region.y[0], system.region.z[0]])
    hi = np.array([system.region.x[1], system.region.y[1], system.region.z[1]])
    P = rng.uniform(lo, hi, (n, 3))
    F = rng.standard_normal((n, 3))

    t_field, (B, D) = best_of(lambda: mw.dipole_matrices(system, P), repeat=1, key="field")
    t_pairs, r = best_of(lambda: st.no_skid_batch(B, D, g, F), key="pairs")
    t_e2e, _ = best_of(
        lambda: st.no_skid_batch(*mw.dipole_matrices(system, P), g, F), key="end_to_end"
    )
    n_sing = int(np.sum(r.rank < 6))

    B1, D1 = mw.dipole_matrices(system, TABLE_10_2_POINTS_CM[1] / 100)
    F2 = rng.standard_normal((100_000, 3))
    t_dirs, r2 = best_of(lambda: st.no_skid_batch(B1[0], D1[0], g, F2), key="dirs")

    t_tables, _ = best_of(lambda: mw.tables(system), repeat=3, key="tables")

    corners = mw.load_mss("mss-corners")
    B8, D8 = mw.dipole_matrices(corners, P)
    t_pairs8, r8 = best_of(lambda: st.no_skid_batch(B8, D8, g, F), key="pairs_8_coils")
    t_stats = {}
    for sysm in (system, corners):
        t_stats[sysm.name], _ = best_of(
            lambda sysm=sysm: mw.helmet_statistics(sysm, samples=4000, unlimited_samples=400),
            repeat=1,
            key=f"helmet_statistics_{sysm.name}",
        )

    res = {
        "machine": platform.platform(),
        "python": platform.python_version(),
        "load_average_1min": os.getloadavg()[0],
        "cpus": os.cpu_count(),
        "cpu_seconds": CPU,
        "no_skid_10000_pairs": {
            "inverse_s": t_pairs,
            "field_engine_s": t_field,
            "total_s": t_pairs + t_field,
            "end_to_end_s": t_e2e,
            "target_s": 5.0,
            "meets_target_inverse": t_pairs < 5.0,
            "meets_target_with_field_engine": t_e2e < 5.0,
            "rank_deficient": n_sing,
        },
        "no_skid_100000_directions_one_point": {
            "seconds": t_dirs,
            "target_s": 1.0,
            "meets_target": t_dirs < 1.0,
            "rank_deficient": int(np.sum(r2.rank < 6)),
        },
        "tables_10_3_to_10_5": {
            "seconds": t_tables,
            "target_s": 2.0,
            "meets_target": t_tables < 2.0,
        },
        "no_skid_10000_pairs_8_coils": {
            "inverse_s": t_pairs8,
            "ratio_to_6_coils": t_pairs8 / t_pairs,
            "rank_deficient": int(np.sum(r8.rank < 6)),
        },
        "helmet_statistics_4000_plus_400_s": t_stats,
    }
    out = Path(__file__).resolve().parent / "results" / "mss.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(res, indent=2))
    print(json.dumps(res, indent=2))
    return res


if __name__ == "__main__":
    main()
