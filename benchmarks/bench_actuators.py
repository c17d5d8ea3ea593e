"""Benchmarks of the quadratic-actuator core (Meeker 1996 ch. 3, 6).

1. M_j and dM_j/dx_q of a symmetric 16-pole bearing (eqs. 3.14, 3.39): target < 5 ms.
2. A numerical W (eqs. 6.19-6.24) for the asymmetric 6-pole bearing (section 8.3) from a
   random start: target < 50 ms median.

Run: ``PYTHONPATH=src python benchmarks/bench_actuators.py``; writes
benchmarks/results/bench_actuators.json and prints it.
"""

from __future__ import annotations

import json
import platform
import statistics
import time
from pathlib import Path

import numpy as np

from magsus.actuators.circuit import asymmetric_six_pole, symmetric_radial_bearing
from magsus.actuators.quadratic import gram_schmidt_rows
from magsus.inverse.bias import bias_residual, solve_newton


def time_calls(fn, repeat: int) -> list[float]:
    out = []
    for r in range(repeat):
        t = time.perf_counter()
        fn(r)
        out.append(time.perf_counter() - t)
    return out


def bench_sixteen_pole(repeat: int = 200) -> dict:
    def build(_):
        b = symmetric_radial_bearing(16)
        b.M()
        b.dM()

    build(0)
    ts = time_calls(build, repeat)
    return {
        "name": "16-pole M_j and dM_j/dx_q (build + both)",
        "repeat": repeat,
        "median_ms": 1e3 * statistics.median(ts),
        "min_ms": 1e3 * min(ts),
        "target_ms": 5.0,
        "meets_target": statistics.median(ts) < 5e-3,
    }


def bench_newton_W(repeat: int = 100) -> dict:
    a = asymmetric_six_pole()
    K = gram_schmidt_rows(a.winding_matrix()[:-1])
    M = a.actuator().reduce(K).M
    conv = []

    def run(r):
        res = solve_newton(M, rng=1000 + r, fallback=False)
        conv.append(res.converged and bias_residual(res.W, M) < 1e-10)

    run(0)
    conv.clear()
    ts = time_calls(run, repeat)
    return {
        "name": "asymmetric 6-pole W by min-norm Newton, random start",
        "repeat": repeat,
        "median_ms": 1e3 * statistics.median(ts),
        "p90_ms": 1e3 * float(np.percentile(ts, 90)),
        "converged_fraction": float(np.mean(conv)),
        "target_ms": 50.0,
        "meets_target": statistics.median(ts) < 50e-3,
    }


def main() -> dict:
    out = {
        "benchmark": "bench_actuators",
        "python": platform.python_version(),
        "machine": platform.machine(),
        "results": [bench_sixteen_pole(), bench_newton_W()],
    }
    path = Path(__file__).parent / "results" / "bench_actuators.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=2))
    print(json.dumps(out, indent=2))
    return out


if __name__ == "__main__":
    main()
