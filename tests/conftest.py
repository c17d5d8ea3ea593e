"""Test-suite settings shared by every test module."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")
# small dense solves dominate; threaded BLAS is much slower for them on a shared 2-core machine
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import pytest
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


@pytest.fixture(scope="session")
def sym8_fault_catalogue():
    """The whole 0-3 failure catalogue of the 8-pole bearing of Meeker (1996) App. A.1 with
    its half-width back iron and journal, computed once per run (about 20-40 s on 2 cores):
    used by the fault-search tests and the fault-tolerance report section."""
    from magsus.inverse.fault_catalogue import solve_catalogue
    from magsus.inverse.faults import SearchOptions
    from magsus.reference import meeker1996 as pub
    from magsus.systems.radial_bearing import sym8_model

    model = sym8_model(pub.APP_A_1_BACK_IRON_WIDTH, pub.APP_A_1_JOURNAL_WIDTH)
    return solve_catalogue(model, 3, SearchOptions(seed=0), workers=2)
