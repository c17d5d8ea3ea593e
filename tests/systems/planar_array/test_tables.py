"""The transcribed per-coil tables of NASA TP-3229 (Tables A2-A5, built-in systems
lgmss-5coil ... lgmss-8coil) are consistent with the symmetry of the array.

The extraction dropped minus signs and garbled entries (repairs commented in the TOML
files). Two independent checks catch a wrong sign or a misread digit:

* mirror symmetry y -> -y maps coil n to coil N+2-n; By, Bxy, Byz, B_(xy)x, B_(xy)z change
  sign, the others do not. This must hold exactly for the transcription.
* identical coils: each coil's field, gradient and second gradient are coil 1's rotated to
  the coil's azimuth 2*pi*(n-1)/N. This holds to the rounding of the tables and the
  numerical noise of OPERA: within 5e-4 (T, T/m, T/m^2), about 10 units of the 4th decimal
  for the worst entry (B_(xz)x of the five-coil array is 0.0570 vs 0.0574 rotated).
"""

import math
import tomllib
from importlib import resources

import numpy as np
import pytest

from magsus.systems.planar_array import rotation_z
from magsus.systems.planar_array.schema import FIELD_NAMES, load_lgmss

SYSTEMS = {5: "lgmss-5coil", 6: "lgmss-6coil", 7: "lgmss-7coil", 8: "lgmss-8coil"}
ODD = {"By", "Bxy", "Byz", "Bxyx", "Bxyz"}


def _table(name):
    s = load_lgmss(name)
    return s, {k: np.array(getattr(s.published, k)) for k in FIELD_NAMES}


@pytest.mark.parametrize("n", SYSTEMS)
def test_schema_keys_and_lengths(n):
    raw = tomllib.loads(
        (resources.files("magsus") / "data" / f"{SYSTEMS[n]}.toml").read_text(encoding="utf-8")
    )
    assert raw["name"] == SYSTEMS[n]
    assert "TP-3229" in raw["source"]
    assert set(raw["core"]) == {
        "diameter",
        "length",
        "mass",
        "inertia",
        "volume",
        "magnetization",
        "height",
    }
    assert raw["coils"]["count"] == n
    assert set(raw["published"]) == set(FIELD_NAMES)
    assert all(len(v) == n for v in raw["published"].values())


@pytest.mark.parametrize("n", SYSTEMS)
def test_mirror_symmetry_exact(n):
    _, t = _table(SYSTEMS[n])
    for k, v in t.items():
        mirror = v[[(-i) % n for i in range(n)]]  # coil n <-> coil N+2-n (0-based -i)
        sign = -1.0 if k in ODD else 1.0
        np.testing.assert_array_equal(v, sign * mirror, err_msg=f"{SYSTEMS[n]} {k}")
        if k in ODD:
            assert v[0] == 0.0


@pytest.mark.parametrize("n", SYSTEMS)
def test_bz_bzz_same_for_all_coils(n):
    # printed once with down-arrows (Tables A2(b)-A5(b))
    _, t = _table(SYSTEMS[n])
    assert np.all(t["Bz"] == t["Bz"][0]) and np.all(t["Bzz"] == t["Bzz"][0])


@pytest.mark.parametrize("n", SYSTEMS)
def test_traceless_to_rounding(n):
    # div B = 0: Bxx + Byy + Bzz = 0 and B_(xx)x + B_(xy)y + B_(xz)z = 0 (printed to 1e-4;
    # OPERA noise makes the second up to 8e-4 for coil 1 of the five-coil array, and the
    # first 4e-4 for the 45-degree coils of the eight-coil array: Bxx = Byy printed 0.0003
    # where the trace and the rotation of coil 1 give 0.0005)
    _, t = _table(SYSTEMS[n])
    assert np.max(np.abs(t["Bxx"] + t["Byy"] + t["Bzz"])) <= 4.5e-4
    assert np.max(np.abs(t["Bxxx"] + t["Bxyy"] + t["Bxzz"])) <= 1e-3


def _rotated_coil1(t, n, location_radius):
    """Coil 1's tensors rotated to every azimuth; B_(yy)z = -B_xz/R for coil 1 (exact for
    an axisymmetric coil), B_(zz)z from the trace."""
    b = np.array([t["Bx"][0], 0.0, t["Bz"][0]])
    g = np.array(
        [[t["Bxx"][0], 0, t["Bxz"][0]], [0, t["Byy"][0], 0], [t["Bxz"][0], 0, t["Bzz"][0]]]
    )
    tyyz = -t["Bxz"][0] / location_radius
    comp = {
        (0, 0, 0): t["Bxxx"][0],
        (0, 0, 2): t["Bxzx"][0],
        (0, 1, 1): t["Bxyy"][0],
        (0, 2, 2): t["Bxzz"][0],
        (1, 1, 2): tyyz,
        (2, 2, 2): -t["Bxzx"][0] - tyyz,
    }
    from itertools import permutations

    tt = np.zeros((3, 3, 3))
    for idx, v in comp.items():
        for p in set(permutations(idx)):
            tt[p] = v
    out = {k: np.zeros(n) for k in FIELD_NAMES}
    for m in range(n):
        r = rotation_z(2 * math.pi * m / n)
        bb, gg = r @ b, r @ g @ r.T
        t3 = np.einsum("ai,bj,ck,ijk->abc", r, r, r, tt)
        vals = [
            *bb,
            gg[0, 0],
            gg[0, 1],
            gg[0, 2],
            gg[1, 1],
            gg[1, 2],
            gg[2, 2],
            t3[0, 0, 0],
            t3[0, 0, 1],
            t3[0, 0, 2],
            t3[0, 1, 1],
            t3[0, 1, 2],
            t3[0, 2, 2],
        ]
        for k, v in zip(FIELD_NAMES, vals):
            out[k][m] = v
    return out


@pytest.mark.parametrize("n", SYSTEMS)
def test_rotation_of_coil1_reproduces_every_coil(n):
    s, t = _table(SYSTEMS[n])
    rot = _rotated_coil1(t, n, s.coils.location_radius)
    worst = max(float(np.max(np.abs(t[k] - rot[k]))) for k in FIELD_NAMES)
    assert worst <= 5e-4, worst
    # and every entry larger than 1e-3 has the sign of the rotated value (the sign repairs)
    for k in FIELD_NAMES:
        big = np.abs(rot[k]) > 1e-3
        assert np.all(np.sign(t[k][big]) == np.sign(rot[k][big])), (SYSTEMS[n], k)


def test_byy_of_coil1_is_axisymmetric_value():
    # B_yy = B_rho/rho = -B_x/R for an axisymmetric coil: the tables agree to ~1 %
    for _n, name in SYSTEMS.items():
        s, t = _table(name)
        assert t["Byy"][0] == pytest.approx(-t["Bx"][0] / s.coils.location_radius, rel=0.015)


def test_repaired_entries():
    # the specific repairs named in the TOML comments
    _, t5 = _table("lgmss-5coil")
    assert t5["Bxz"][1] == -0.0152  # A2(b) coil 2, printed ".0152"
    assert t5["Bxx"][1] == -0.0269  # printed "0269"
    _, t7 = _table("lgmss-7coil")
    assert t7["Bx"][3] == t7["Bx"][4] == -0.0153  # A4(b) rows 3/4 merged
    _, t8 = _table("lgmss-8coil")
    assert t8["Bxz"][7] == -0.0174  # A5(b) coil 8, printed "´0174"
    assert t8["Bxx"][1] == t8["Bxx"][7] == 0.0003  # A5(b) coils 2, 4 printed "0003"


def test_core_parameters_balance_weight():
    # eq 52: B_xz = m_c g/(v M_x) = 0.096 T/m (TP-3229 p. 10) with Table A1
    s = load_lgmss("lgmss-5coil")
    bxz = s.core.mass * 9.81 / (s.core.volume * s.core.magnetization)
    assert bxz == pytest.approx(0.096, abs=5e-4)


def test_ampere_turns_constant_for_7_and_8_coils():
    # TP-3229 appendix: 7- and 8-coil arrays keep the maximum ampere-turns of the 5-coil one
    at = [load_lgmss(SYSTEMS[n]).coils.ampere_turns_max for n in (5, 6, 7, 8)]
    assert max(at) / min(at) - 1 < 0.002


def test_table_geometry_check_of_the_builtins():
    """The printed TP-3229 tables belong to their geometry: every name within 5 % of its
    field's scale (Tables A2-A5 against the field engine; 1.7-4.6 % today)."""
    from magsus.systems.planar_array import table_geometry_check

    for n in (5, 6, 7, 8):
        c = table_geometry_check(load_lgmss(f"lgmss-{n}coil"))
        assert c["consistent"] and c["difference"] < 0.05, (n, c)
