"""Property tests of the planar-array suspension (NASA TP-3229) on random inputs.

* random yaw: the currents of eq 57 give, in suspended-element axes, By = Bz = Bxx = Bxy = 0
  and Bxz = 0.096 T/m (eqs 51-52), i.e. no torque, no horizontal force and a vertical force
  v M Bxz (eqs 11, 15); they sum to zero; the minimum-inf-norm currents never exceed the
  minimum-2-norm ones.
* random layouts of N >= 5 coils (geometry fields): the equilibrium currents, fed to the
  field engine as ampere-turns, produce the required field at the core; the open-loop
  spectrum is symmetric (+/- pairs).
* random equally spaced arrays of identical coils: the B_x-null system is rank 5 (K_x and
  K_xz proportional), whatever the coil size, radius or height.
"""

import math
from functools import cache

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from magsus.reference.tp3229 import EQ_52_BXZ
from magsus.systems import planar_array as su
from magsus.systems.planar_array.schema import CoilsConfig, CoreConfig, LgmssSystem, load_lgmss

BXZ = EQ_52_BXZ  # the printed 0.096 T/m, the default B_xz of the planar-array functions


@cache
def _coeffs(n: int, fields: str):
    s = load_lgmss(f"lgmss-{n}coil")
    return su.coefficients(s, fields), su.CoreParameters.from_system(s)


@settings(max_examples=40)
@given(
    n=st.sampled_from([5, 6, 7, 8]),
    fields=st.sampled_from(["published", "geometry"]),
    yaw_deg=st.floats(0.0, 360.0, allow_nan=False),
)
def test_random_yaw_equilibrium(n, fields, yaw_deg):
    co, core = _coeffs(n, fields)
    psi = math.radians(yaw_deg)
    eq = su.equilibrium(co, yaw=psi)
    # body-frame totals by rotating the full tensors (independent of the eq 58 rows)
    b, g, _ = su.body_frame(co, psi)
    bb = eq.currents @ b[0]
    gg = np.einsum("n,nij->ij", eq.currents, g[0])
    torque = core.moment * np.cross([1.0, 0.0, 0.0], bb)  # eq 11
    force = core.moment * gg @ np.array([1.0, 0.0, 0.0])  # eq 15
    np.testing.assert_allclose(torque, 0.0, atol=1e-10)
    np.testing.assert_allclose(force, [0.0, 0.0, core.moment * BXZ], atol=1e-9)
    assert abs(eq.currents.sum()) < 1e-12
    assert eq.inf_norm.max_current <= eq.inf_norm.two_norm_max_current + 1e-9
    # the inf-norm solution is feasible too
    np.testing.assert_allclose(
        su.control_matrix(co, psi) @ eq.inf_norm.currents, su.required_fields(), atol=1e-9
    )


def _system(angles_deg, ro=0.386, ri=0.173, height=0.493, radius=0.7, equal=False):
    """A random layout; the location radius is raised where needed so that neighbouring
    windings do not overlap (CoilsConfig refuses coils closer than two outer radii)."""
    n = len(angles_deg)
    th = np.radians(np.asarray(angles_deg, dtype=float))
    gap = min(abs(np.sin(0.5 * (a - b))) for i, a in enumerate(th) for b in th[i + 1 :])
    radius = max(radius, 1.001 * ro / gap)
    coils = CoilsConfig(
        count=n,
        outer_radius=ro,
        inner_radius=ri,
        height=height,
        location_radius=radius,
        current_density_max=1.53587e7,
        angles_deg=None if equal else list(angles_deg),
    )
    core = CoreConfig(
        diameter=0.1016,
        length=0.3048,
        mass=23.11,
        inertia=0.6,
        volume=2.4711e-3,
        magnetization=9.54931e5,
        height=0.9144,
    )
    return LgmssSystem(name="random", core=core, coils=coils)


@st.composite
def layouts(draw):
    n = draw(st.integers(5, 8))
    base = np.linspace(0.0, 360.0, n, endpoint=False)
    jitter = draw(st.lists(st.floats(-15.0, 15.0), min_size=n, max_size=n))
    return [float(a + j) for a, j in zip(base, jitter)]


@settings(max_examples=12)
@given(angles=layouts())
def test_random_layout_currents_produce_required_field(angles):
    from magsus.fields import field_map

    s = _system(angles)
    res = su.analyze(s, "geometry")
    arr = su.coil_array(s)
    fm = field_map(arr, np.zeros((1, 3)), res.equilibrium.currents * s.coils.ampere_turns_max)
    b, g = fm.B[0], fm.grad[0]
    np.testing.assert_allclose([b[1], b[2], g[0, 0], g[0, 1]], 0.0, atol=1e-9)
    assert g[0, 2] == pytest.approx(BXZ, rel=1e-7)
    lam = np.array([m.eigenvalue for m in res.modes])
    np.testing.assert_allclose(np.sort_complex(lam), np.sort_complex(-lam), atol=1e-8)


@settings(max_examples=10)
@given(
    n=st.integers(6, 9),
    ro=st.floats(0.25, 0.45),
    ratio=st.floats(0.2, 0.8),
    height=st.floats(0.3, 0.6),
    radius=st.floats(0.6, 1.0),
)
def test_equally_spaced_bx_null_always_rank_deficient(n, ro, ratio, height, radius):
    s = _system(
        [360.0 * k / n for k in range(n)],
        ro=ro,
        ri=ro * ratio,
        height=height,
        radius=radius,
        equal=True,
    )
    bx = su.bx_null(su.geometry_coefficients(s))
    assert bx.rank == 5 and not bx.independently_controllable


@settings(max_examples=25)
@given(n=st.sampled_from([5, 6, 7, 8]), yaw_deg=st.floats(0.0, 360.0))
def test_yaw_sweep_matches_single_solves(n, yaw_deg):
    co, core = _coeffs(n, "published")
    psi = math.radians(yaw_deg)
    ys = su.yaw_sweep(co, core, np.array([psi]), modes=False)
    np.testing.assert_allclose(ys.currents[0], su.equilibrium(co, yaw=psi).currents, atol=1e-12)
