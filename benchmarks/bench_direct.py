"""Benchmark: real-time direct-optimal inverse of the 8-pole bearing (Meeker 1996, ch 7, 9).

Measures, in one run on this machine:

* building the polar look-up table (continuation of eq. 7.6 on 360 rays x 101 magnitudes);
* its max current error against the exact continuation at 500 random forces (target < 1 % of
  the bias current);
* batch evaluation rate (target >= 1,000,000 forces/s) and single-call latency (target
  < 20 us);
* the same inverse by solving eq. 7.2 with scipy SLSQP for every force (warm-free, from i_o),
  and by a fresh continuation per force, giving the speed-ups.

Writes ``benchmarks/results/direct.json`` and prints it.  Run:
``PYTHONPATH=src /work/venv/bin/python benchmarks/bench_direct.py``.
"""

from __future__ import annotations

import os

# Small dense solves: multi-threaded BLAS only adds synchronisation cost (and on a shared
# 2-core machine can be 100x slower); must be set before numpy is imported.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import json  # noqa: E402 (after the thread settings above)
import time  # noqa: E402 (after the thread settings above)
import timeit  # noqa: E402 (after the thread settings above)
from pathlib import Path  # noqa: E402 (after the thread settings above)

import numpy as np  # noqa: E402 (after the thread settings above)

from magsus.actuators.circuit import symmetric_radial_bearing  # noqa: E402 (after the thread settings above)
from magsus.errors import InfeasibleError  # noqa: E402 (after the thread settings above)
from magsus.inverse.direct import solve_direct  # noqa: E402 (after the thread settings above)
from magsus.inverse.lookup import build_table, table_error  # noqa: E402 (after the thread settings above)
from magsus.inverse.saturation_slsqp import direct_slsqp  # noqa: E402 (after the thread settings above)


def main() -> dict:
    M = symmetric_radial_bearing(8).M()
    io = 0.25 * (-1.0) ** np.arange(8)
    t0 = time.perf_counter()
    table = build_table(M, io, 1.0, n_s=101, n_theta=360, n_check=0)
    t_build = time.perf_counter() - t0
    err = table_error(table, M, io, n_check=500, rng=7)

    gen = np.random.default_rng(0)
    N = 1_000_000
    F = gen.normal(size=(N, 2))
    F *= (gen.uniform(0, 1, N) ** 0.5 / np.linalg.norm(F, axis=1))[:, None]
    table(F[:1000])  # warm up
    batch = []
    for _ in range(5):
        t = time.perf_counter()
        table(F)
        batch.append(time.perf_counter() - t)
    rate = N / min(batch)

    pts = [tuple(F[j]) for j in range(1000)]
    single = table.single
    reps = []
    for _ in range(5):
        t = timeit.timeit(lambda: [single(a, b) for a, b in pts], number=5)
        reps.append(t / (5 * len(pts)))
    t_single = float(np.median(reps))

    n_opt = 40
    n_fail = 0
    t = time.perf_counter()
    for f in F[:n_opt]:
        try:
            direct_slsqp(M, io, f, starts=1, ftol=1e-12)
        except InfeasibleError:
            n_fail += 1  # SLSQP did not reach 1e-9 feasibility from i_o
    t_slsqp = (time.perf_counter() - t) / n_opt

    t = time.perf_counter()
    for f in F[:n_opt]:
        solve_direct(M, io, f[None])
    t_cont = (time.perf_counter() - t) / n_opt

    out = {
        "system": "sym8 (Meeker 1996 App A), i_o = 0.25 NSNS, |f| <= 1, no saturation",
        "table": {"n_s": 101, "n_theta": 360, "build_s": t_build},
        "table_error": err,
        "batch_evals_per_s": rate,
        "batch_target_per_s": 1_000_000,
        "single_call_us": t_single * 1e6,
        "single_target_us": 20.0,
        "scipy_slsqp_per_force_ms": t_slsqp * 1e3,
        "scipy_slsqp_failures": f"{n_fail} of {n_opt}",
        "continuation_per_force_ms": t_cont * 1e3,
        "speedup_single_vs_slsqp": t_slsqp / t_single,
        "speedup_batch_vs_slsqp": t_slsqp * rate,
        "speedup_single_vs_continuation": t_cont / t_single,
        "meets_targets": bool(rate >= 1e6 and t_single < 20e-6 and err["relative_to_bias"] < 0.01),
    }
    res = Path(__file__).resolve().parent / "results"
    res.mkdir(exist_ok=True)
    (res / "direct.json").write_text(json.dumps(out, indent=2))
    print(json.dumps(out, indent=2))
    return out


if __name__ == "__main__":
    main()
