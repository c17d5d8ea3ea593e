"""Benchmark of the coil field engine (magsus.fields); writes benchmarks/results/fields.json.

1. All per-coil coefficient tables (B, gradient, second gradient) of the 8-coil array of
   NASA TP-3229 (Table A5(a), h = 0.9144 m) at the core: target < 50 ms.
2. Field-plus-gradient map of 10,000 points for the 8 coils (random points in the 0.5 m cube
   around the core, the suspended element's range of motion): target < 2 s.
   Baseline in the same script: a plain loop-discretized magpylib evaluation (each coil as
   10 x 10 midpoint-rule ``magpylib.current.Circle`` loops in one ``Collection``, gradient by
   central differences with 7 ``getB`` calls), timed on 2,000 of the points and scaled
   linearly to 10,000 (stated in the JSON), plus its deviation from the engine.
3. (information) a 1,024-point map in a plane just above the coils, where the direct
   magpylib quadrature (or the axial series) is used for coil-point pairs close to a coil.
4. Magnetic Stereotaxis System (Meeker 1996, Table 10.1; ``src/magsus/data/mss.toml``): B and
   gradient (``order=1``) of the six coils at 10,000 random points of the operating region
   (x, y in [-10, 10] cm, z in [-14, 6] cm), cold (first call: Taylor coefficients of the
   axial-series centres computed) and warm; also order 2, the method mix, and the forced
   direct method (magpylib quadrature + Richardson) timed on 200 of the points, scaled to
   10,000, with its deviation from the series.

Run:  cd /work/main && PYTHONPATH=src /work/venv/bin/python benchmarks/bench_fields.py
"""

from __future__ import annotations

import json
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

import magpylib as magpy  # noqa: E402 (after the sys.path setup above)

from magsus import fields  # noqa: E402 (after the sys.path setup above)
from magsus.constants import MU0  # noqa: E402 (after the sys.path setup above)
from magsus.geometry import planar_array  # noqa: E402 (after the sys.path setup above)

OUT = Path(__file__).resolve().parent / "results" / "fields.json"


def eight_coil_array():
    # Table A5(a): Ro 0.339, Ri 0.152, height 0.433, location radius 0.952, J 1991.83 A/cm^2
    return planar_array(8, 0.339, 0.152, 0.433, 0.952, 1991.83e4, top_face_z=-0.9144)


def best_of(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times))


def baseline_collection(array, nr=10, nz=10):
    """Each coil as nr x nz midpoint-rule Circle loops (current = ampere-turn share)."""
    loops = []
    for c in array:
        w = 1.0 / (nr * nz)
        a = c.inner_radius + (np.arange(nr) + 0.5) * (c.outer_radius - c.inner_radius) / nr
        z = -0.5 * c.height + (np.arange(nz) + 0.5) * c.height / nz
        ax = np.asarray(c.axis)
        sign = 1.0 if ax[2] > 0 else -1.0  # planar arrays: axis = +-z
        for aa in a:
            for zz in z:
                pos = np.asarray(c.position) + zz * ax
                loops.append(
                    magpy.current.Circle(
                        current=sign * w * c.ampere_turns_max, diameter=2 * aa, position=pos
                    )
                )
    return magpy.Collection(*loops)


def baseline_map(coll, pts, h=1e-4):
    B = coll.getB(pts)
    G = np.empty((len(pts), 3, 3))
    for j in range(3):
        e = np.zeros(3)
        e[j] = h
        G[:, :, j] = (coll.getB(pts + e) - coll.getB(pts - e)) / (2 * h)
    scale = MU0 / magpy.mu_0  # magpylib's CODATA mu_0 -> the seeds' 4 pi 1e-7
    return B * scale, G * scale


def main() -> dict:
    arr = eight_coil_array()
    res: dict = {
        "machine": {
            "python": platform.python_version(),
            "cpus": os.cpu_count(),
            "magpylib": magpy.__version__,
            "numpy": np.__version__,
        }
    }

    # 1. coefficient tables at the core -------------------------------------------------
    fields._zonal_coefficients.cache_clear()
    t0 = time.perf_counter()
    coeffs = fields.coil_coefficients(arr)
    cold = time.perf_counter() - t0
    best, med = best_of(lambda: fields.coil_coefficients(arr), 20)
    tdir, _ = best_of(lambda: fields.coil_coefficients(arr, method="quadrature"), 3)
    direct = fields.coil_coefficients(arr, method="quadrature")
    agree = max(
        float(np.max(np.abs(coeffs[k] - direct[k])) / np.max(np.abs(coeffs[k])))
        for k in fields.FIELD_NAMES
        if np.max(np.abs(coeffs[k])) > 0
    )
    res["coefficients_8coil"] = {
        "description": "15 per-coil coefficients x 8 coils at the core (Table A5 layout)",
        "cold_ms": 1e3 * cold,
        "best_ms": 1e3 * best,
        "median_ms": 1e3 * med,
        "direct_method_ms": 1e3 * tdir,
        "harmonic_vs_direct_max_rel_dev": agree,
        "target_ms": 50.0,
        "meets_target": bool(cold < 0.05 and best < 0.05),
    }

    # 2. 10,000-point field + gradient map ---------------------------------------------
    rng = np.random.default_rng(2026)
    pts = rng.uniform(-0.25, 0.25, size=(10_000, 3))
    fields.field_map(arr, pts[:10])  # warm the coefficient cache
    tmap, tmap_med = best_of(lambda: fields.field_map(arr, pts), 3)
    fm = fields.field_map(arr, pts)

    nsub = 2000
    coll = baseline_collection(arr)
    tbase_sub, _ = best_of(lambda: baseline_map(coll, pts[:nsub]), 1)
    Bb, Gb = baseline_map(coll, pts[:nsub])
    tbase = tbase_sub * len(pts) / nsub
    res["field_map_10000"] = {
        "description": "B and dB_i/dx_j of 8 coils (all at max current) at 10,000 random "
        "points in the 0.5 m cube around the core",
        "seconds_best": tmap,
        "seconds_median": tmap_med,
        "target_s": 2.0,
        "meets_target": bool(tmap < 2.0),
        "baseline": {
            "description": "magpylib Collection of 8 x 100 Circle loops (10 x 10 midpoint "
            "rule), gradient by central differences (7 getB calls)",
            "points_timed": nsub,
            "seconds_on_subset": tbase_sub,
            "seconds_scaled_to_10000": tbase,
            "max_rel_dev_B_vs_engine": float(
                np.max(np.abs(Bb - fm.B[:nsub])) / np.max(np.abs(fm.B[:nsub]))
            ),
            "max_rel_dev_grad_vs_engine": float(
                np.max(np.abs(Gb - fm.grad[:nsub])) / np.max(np.abs(fm.grad[:nsub]))
            ),
        },
        "speedup_over_baseline": tbase / tmap,
    }

    # 3. a map close to the coils (mixes the direct magpylib quadrature in) ---------------
    g = np.linspace(-1.4, 1.4, 32)
    X, Y = np.meshgrid(g, g)
    plane = np.column_stack((X.ravel(), Y.ravel(), np.full(X.size, -0.8)))
    tnear, _ = best_of(lambda: fields.field_map(arr, plane), 2)
    near_frac = float(
        np.mean(
            [
                np.linalg.norm(plane - np.asarray(c.position), axis=1)
                < fields.HARMONIC_MIN_RATIO * c.bounding_radius
                for c in arr
            ]
        )
    )
    res["field_map_near_coils"] = {
        "description": "B and gradient of 8 coils on a 32 x 32 grid (2.8 m square) in the "
        "plane z = -0.8 m, 0.114 m above the coil tops",
        "points": int(len(plane)),
        "seconds_best": tnear,
        "fraction_coil_point_pairs_within_1p5_L": near_frac,
    }

    # 4. MSS operating region ------------------------------------------------------------
    res["mss_region_10000"] = mss_case()
    return res


def mss_case(n: int = 10_000, nsub: int = 200) -> dict:
    from magsus.systems.stereotaxis import load_mss

    coils = load_mss().coils()
    rng = np.random.default_rng(0)
    pts = rng.uniform([-0.10, -0.10, -0.14], [0.10, 0.10, 0.06], size=(n, 3))
    fields._axial_shape.cache_clear()
    t0 = time.perf_counter()
    ft = fields.field_tensors(coils, pts, order=1)
    cold = time.perf_counter() - t0
    warm, _ = best_of(lambda: fields.field_tensors(coils, pts, order=1), 3)
    t2, _ = best_of(lambda: fields.field_tensors(coils, pts, order=2), 1)
    tdir_sub, _ = best_of(
        lambda: fields.field_tensors(coils, pts[:nsub], method="quadrature", order=1), 1
    )
    d = fields.field_tensors(coils, pts[:nsub], method="quadrature", order=1)
    dev_b = max(
        float(np.max(np.abs(ft.B[c, :nsub] - d.B[c])) / np.max(np.abs(d.B[c])))
        for c in range(len(coils))
    )
    dev_g = max(
        float(np.max(np.abs(ft.grad[c, :nsub] - d.grad[c])) / np.max(np.abs(d.grad[c])))
        for c in range(len(coils))
    )
    G = ft.grad
    gs = np.max(np.abs(G), axis=(2, 3))
    names, counts = np.unique(ft.method, return_counts=True)
    tdir = tdir_sub * n / nsub
    return {
        "description": "B and dB_i/dx_j (order=1) of the 6 MSS coils at 10,000 random points "
        "of the operating region (x, y in [-0.1, 0.1] m, z in [-0.14, 0.06] m)",
        "seconds_cold": cold,
        "seconds_warm_best": warm,
        "seconds_order2": t2,
        "target_s": 1.0,
        "meets_target": bool(cold < 1.0),
        "method_counts": {str(k): int(v) for k, v in zip(names, counts)},
        "max_grad_error_estimate_rel": float(np.max(ft.grad_error / gs)),
        "max_asymmetry_rel": float(
            np.max(np.abs(G - G.transpose(0, 1, 3, 2)).max(axis=(2, 3)) / gs)
        ),
        "max_trace_rel": float(np.max(np.abs(np.trace(G, axis1=2, axis2=3)) / gs)),
        "direct_method": {
            "description": "forced method='direct' (magpylib quadrature + Richardson "
            "differences), timed on a subset and scaled linearly",
            "points_timed": nsub,
            "seconds_on_subset": tdir_sub,
            "seconds_scaled_to_10000": tdir,
            "max_rel_dev_B_vs_series": dev_b,
            "max_rel_dev_grad_vs_series": dev_g,
        },
        "speedup_over_direct": tdir / cold,
    }


if __name__ == "__main__":
    out = main()
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(out, indent=2) + "\n", encoding="utf-8")
    print(json.dumps(out, indent=2))
