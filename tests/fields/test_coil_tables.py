"""Per-coil coefficients of NASA TP-3229 Tables A2-A5 reproduced from the coil geometry.

The paper's values (Tables A2(b,c)-A5(b,c), OPERA results) are read from the built-in systems
``src/magsus/data/lgmss-{5,6,7,8}coil.toml`` (transcribed there with the sign repairs
documented in those files); the geometry is taken from the same files (Tables A2(a)-A5(a)
and h of Table A1), so nothing published is duplicated here.

Tolerance (OPERA's finite-element values carry their own mesh error): the published sign and
within 5 % for |value| >= 0.005 (T, T/m, T/m^2), otherwise within 1.5e-3 absolute. Our
exact-geometry values come out about 1-2 % above OPERA's (median ratio 1.012-1.016, see
docs/fields.md).
"""

import tomllib
from importlib import resources

import numpy as np
import pytest

from magsus.fields import FIELD_NAMES, coil_coefficients
from magsus.geometry import planar_array

SYSTEMS = ["lgmss-5coil", "lgmss-6coil", "lgmss-7coil", "lgmss-8coil"]


def _load(name):
    res = resources.files("magsus") / "data" / f"{name}.toml"
    if not res.is_file():
        pytest.skip(f"built-in system {name} not present")
    return tomllib.loads(res.read_text(encoding="utf-8"))


def _array(doc):
    c = doc["coils"]
    return planar_array(
        c["count"],
        c["outer_radius"],
        c["inner_radius"],
        c["height"],
        c["location_radius"],
        c["current_density_max"],
        top_face_z=-doc["core"]["height"],
    )


def _published(doc):
    pub = doc["published"]
    n = doc["coils"]["count"]
    out = {}
    for name in FIELD_NAMES:
        v = np.asarray(pub[name], dtype=float)
        assert v.shape == (n,), f"{name}: expected {n} values"
        out[name] = v
    return out


@pytest.fixture(scope="module", params=SYSTEMS)
def system(request):
    doc = _load(request.param)
    return request.param, _published(doc), coil_coefficients(_array(doc))


def test_every_published_coefficient_is_reproduced(system):
    """Tables A2(b,c)-A5(b,c): sign and 5 % (|v| >= 0.005) or 1.5e-3 absolute."""
    name, pub, ours = system
    failures = []
    for key in FIELD_NAMES:
        for i, (p, o) in enumerate(zip(pub[key], ours[key]), start=1):
            if abs(p) >= 0.005:
                ok = np.sign(o) == np.sign(p) and abs(o - p) <= 0.05 * abs(p)
            else:
                ok = abs(o - p) <= 1.5e-3
                if abs(p) >= 1e-3:  # printed nonzero: sign too
                    ok = ok and np.sign(o) == np.sign(p)
            if not ok:
                failures.append(f"{key} coil {i}: published {p:+.4f}, computed {o:+.5f}")
    assert not failures, f"{name}: " + "; ".join(failures)


def test_values_lie_slightly_above_opera(system):
    """Exact geometry gives magnitudes 0-5 % above OPERA's (median 1-2 %)."""
    name, pub, ours = system
    ratios = np.array(
        [o / p for key in FIELD_NAMES for p, o in zip(pub[key], ours[key]) if abs(p) >= 0.005]
    )
    assert 1.005 < np.median(ratios) < 1.025, name
    assert ratios.min() > 0.95 and ratios.max() < 1.05, name


def test_top_face_convention_is_the_one_that_fits():
    """h is measured to the coils' TOP faces: measuring it to the coil centres misses the
    5-coil table by far more than 5 % (most of coil 1's entries off by > 20 %)."""
    doc = _load("lgmss-5coil")
    pub = _published(doc)
    c = doc["coils"]
    alt = planar_array(
        c["count"],
        c["outer_radius"],
        c["inner_radius"],
        c["height"],
        c["location_radius"],
        c["current_density_max"],
        top_face_z=-doc["core"]["height"] + 0.5 * c["height"],
    )
    k = coil_coefficients(alt)
    dev = np.array(
        [abs(k[key][0] / pub[key][0] - 1) for key in FIELD_NAMES if abs(pub[key][0]) >= 0.005]
    )
    assert np.mean(dev > 0.2) > 0.5 and dev.max() > 1.0


def test_uniform_coefficients_repeat_for_every_coil(system):
    """Bz and Bzz are the same for all coils (printed once with a down-arrow)."""
    _, _, ours = system
    for key in ("Bz", "Bzz"):
        np.testing.assert_allclose(
            ours[key], ours[key][0], rtol=1e-9, atol=1e-12 * np.abs(ours[key]).max()
        )
