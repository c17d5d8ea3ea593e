"""Benchmarks of the bearing closed loop (issue 14). Plain script: writes
benchmarks/results/bench_closed_loop.json and prints it.

1. one second of nonlinear simulation of the built-in SI 8-pole bearing (``bearing-sym8-si``:
   exact quadratic force, amplifier, sensor with delay and noise, PID) at a 10 kHz control rate
   (target < 2 s), best of ``--repeat`` runs and every run's time;
2. the same second with a coil failure and the switch to its fault-tolerant W;
3. the linear analysis (poles, margins, sensitivity peak, dynamic stiffness);
4. the recovery table of the 11 unique fault cases (the fault search included).

Run: PYTHONPATH=src python benchmarks/bench_closed_loop.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

from magsus.systems.radial_bearing.closed_loop import closed_loop
from magsus.systems.radial_bearing.fault_recovery import fault_law, recovery_table
from magsus.systems.radial_bearing.simulation import prepare, simulate

SYSTEM = "bearing-sym8-si"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    out = {"machine": platform.platform(), "cpus": os.cpu_count(), "system": SYSTEM}

    t0 = time.perf_counter()
    setup = prepare(SYSTEM)
    out["prepare_seconds"] = time.perf_counter() - t0
    simulate(setup, 0.01)  # warm-up
    times = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        sim = simulate(setup, 1.0)
        times.append(time.perf_counter() - t0)
    out["one_second_10kHz"] = {
        "seconds": min(times),
        "all_seconds": times,
        "target_s": 2.0,
        "control_rate_hz": sim.control_rate_hz,
        "substeps": sim.substeps,
        "control_periods": int(sim.t.size - 1),
        "force_model": sim.force_model,
        "status": sim.status,
        "max_excursion_m": sim.max_excursion_m,
    }

    law = fault_law(setup, [1, 2, 3])
    t0 = time.perf_counter()
    sim = simulate(setup, 1.0, failure=law, fail_at=0.1)
    out["one_second_with_failure"] = {
        "seconds": time.perf_counter() - t0,
        "failed": [1, 2, 3],
        "status": sim.status,
        "max_excursion_m": sim.max_excursion_m,
        "max_current_A": sim.max_current_A,
    }

    t0 = time.perf_counter()
    res = closed_loop(SYSTEM)
    out["linear_analysis"] = {
        "seconds": time.perf_counter() - t0,
        "sensitivity_peak": res.analysis.sensitivity_peak,
        "phase_margin_deg": res.analysis.phase_margin_deg,
        "iso14839_zone": res.analysis.iso14839_zone,
    }

    t0 = time.perf_counter()
    rows = recovery_table(setup)
    out["recovery_table"] = {
        "seconds": time.perf_counter() - t0,
        "cases": len(rows),
        "recovered": sum(bool(r.recovered) for r in rows if r.failed),
        "peak_excursion_um": {r.active: round(1e6 * r.max_excursion_m, 2) for r in rows},
    }
    path = Path(__file__).parent / "results" / "bench_closed_loop.json"
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps(out, indent=1))
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
