"""Test-suite settings shared by every test module."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")
# small dense solves dominate; threaded BLAS is much slower for them on a shared 2-core machine
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

from hypothesis import HealthCheck, settings

# Tests must never fail because a machine is slow: no per-example deadline.
# Under CI (CI=true) the examples are derandomized, so a run is reproducible; locally every
# run explores new random examples (and hypothesis keeps failures in .hypothesis/).
settings.register_profile(
    "magsus",
    deadline=None,
    max_examples=40,
    derandomize=bool(os.environ.get("CI")),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.differing_executors],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "magsus"))
