"""Benchmark: the yaw sweep of the planar-array suspension (NASA TP-3229, eqs 55-58).

Equilibrium currents of eq 57 at 0.1-degree steps over 0-360 degrees (3600 yaw angles) for
the 8-coil array (the largest built-in one), vectorized over the angles. Target < 1 s
(issue 2). Also timed: the same sweep with the eigenvalues of eq 40 at every angle, and the
whole zero-yaw analysis of one configuration.

Run: ``PYTHONPATH=src python benchmarks/bench_lgmss.py``; writes
benchmarks/results/lgmss.json and prints it.
"""

from __future__ import annotations

import json
import platform
import statistics
import time
from pathlib import Path

import numpy as np

from magsus.systems import planar_array as su
from magsus.systems.planar_array.schema import load_lgmss


def _time(fn, repeat: int) -> list[float]:
    fn()
    out = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t)
    return out


def main() -> dict:
    system = load_lgmss("lgmss-8coil")
    core = su.CoreParameters.from_system(system)
    coeffs = su.published_coefficients(system)
    yaw = np.radians(np.arange(0.0, 360.0, 0.1))
    assert yaw.size == 3600
    results = []

    ts = _time(lambda: su.yaw_sweep(coeffs, core, yaw, modes=False), 10)
    ys = su.yaw_sweep(coeffs, core, yaw, modes=False)
    results.append(
        {
            "name": "yaw sweep, 8 coils, 3600 angles (currents, eq 57)",
            "repeat": 10,
            "median_s": statistics.median(ts),
            "min_s": min(ts),
            "target_s": 1.0,
            "meets_target": statistics.median(ts) < 1.0,
            "max_abs_current_sum": float(np.max(np.abs(ys.current_sum))),
        }
    )

    ts = _time(lambda: su.yaw_sweep(coeffs, core, yaw, modes=True), 3)
    results.append(
        {
            "name": "yaw sweep, 8 coils, 3600 angles, currents + eigenvalues of A",
            "repeat": 3,
            "median_s": statistics.median(ts),
            "min_s": min(ts),
            "target_s": 1.0,
            "meets_target": statistics.median(ts) < 1.0,
        }
    )

    ts = _time(lambda: su.analyze(system, "published"), 10)
    results.append(
        {
            "name": "zero-yaw analysis, 8 coils (equilibrium, LP, modes, ranks, B_x null)",
            "repeat": 10,
            "median_s": statistics.median(ts),
            "min_s": min(ts),
        }
    )

    # a plain Python loop over the angles, for scale
    def loop():
        for p in yaw[::10]:
            su.solve_currents(su.control_matrix(coeffs, float(p)), su.required_fields())

    ts = _time(loop, 3)
    results.append(
        {
            "name": "same sweep as a Python loop over 360 angles (for scale)",
            "repeat": 3,
            "median_s": statistics.median(ts),
            "extrapolated_3600_s": 10 * statistics.median(ts),
        }
    )
    return {
        "benchmark": "lgmss",
        "machine": platform.platform(),
        "python": platform.python_version(),
        "results": results,
    }


if __name__ == "__main__":
    out = main()
    path = Path(__file__).parent / "results" / "lgmss.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=1), encoding="utf-8")
    print(json.dumps(out, indent=1))
