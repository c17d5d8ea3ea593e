"""Benchmarks of the rotor study (issue 7). Plain script: writes
benchmarks/results/bench_rotor.json and prints it.

1. two-magnet speed sweep 0-50000 rpm with the Hopf located to 1 rpm (target < 10 s);
2. 1 s of simulated time of the four-magnet model, 25 harmonics (target < 2 s);
3. a 50 x 50 basin grid of the four-magnet model at 2500 rpm (target < 60 s on 2 cores).

Run: PYTHONPATH=src python benchmarks/bench_rotor.py [--basin-n 50] [--workers 2]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

import numpy as np

from magsus.dynamics import simulate as sim
from magsus.systems.rotor import dynamics as dy
from magsus.systems.rotor.analysis import bearing_model
from magsus.systems.rotor.schema import load_rotor_system
from magsus.systems.rotor.transients import basin_of_attraction


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--basin-n", type=int, default=50)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    out = {"machine": platform.platform(), "cpus": os.cpu_count()}

    m2, _, _ = bearing_model(load_rotor_system("two-magnet"))
    t0 = time.perf_counter()
    br, hopf, folds = dy.speed_sweep(m2, 50000.0, p_tol=1e-3)
    out["two_magnet_sweep"] = {
        "seconds": time.perf_counter() - t0,
        "target_s": 10.0,
        "hopf_rpm": [h.rpm for h in hopf],
        "fold_rpm": folds,
        "points": int(br.p.size),
        "hopf_tolerance_rpm": 1e-3,
    }

    m4, _, _ = bearing_model(load_rotor_system("four-magnet"))
    eq = dy.equilibria(m4, 2500.0)[0]
    x0 = eq.state.copy()
    x0[1] += 2e-5
    x0[3] += 2e-5
    t0 = time.perf_counter()
    tr = sim.simulate(
        lambda x, p: m4.rhs(x, p),
        x0,
        1.0,
        2500.0,
        jac=lambda x, p: m4.jacobian(x, p),
        method="BDF",
        scale=m4.state_scale,
        rtol=1e-6,
        inside=m4.gap_margin,
    )
    out["four_magnet_1s_simulation"] = {
        "seconds": time.perf_counter() - t0,
        "target_s": 2.0,
        "method": "BDF",
        "rtol": 1e-6,
        "harmonics": m4.eddy.harmonics,
        "nfev": tr.nfev,
        "steps": int(tr.t.size),
        "outcome": tr.outcome,
        "t_end": float(tr.t[-1]),
    }

    n = args.basin_n
    t0 = time.perf_counter()
    res = basin_of_attraction(m4, eq.state, 2500.0, 2.4e-4, n=n, workers=args.workers)
    out["four_magnet_basin"] = {
        "seconds": time.perf_counter() - t0,
        "target_s": 60.0,
        "grid": [n, n],
        "workers": args.workers,
        "converged_fraction": res.converged_fraction,
        "undecided": int(np.sum(res.outcome == "undecided")),
    }
    path = Path(__file__).parent / "results" / "bench_rotor.json"
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps(out, indent=1))
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
