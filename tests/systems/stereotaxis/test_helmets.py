"""Stereotaxis helmets with six or more coils ([[coil]] systems), beyond the six-coil MSS of
Meeker (1996) ch 10: the no-skid inverse becomes the minimum-norm solution of the 6 x n
system G i = d[alpha] (eqs 10.8-10.16 with the pseudo-inverse), and ch 11's expectation that
more coils remove the symmetry singularities is measured by ``helmet_statistics``."""

from __future__ import annotations

import copy
import json
import tomllib
from importlib import resources

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st_
from scipy.optimize import minimize

from magsus.actuators.dipole import aligned_force
from magsus.config import validate
from magsus.errors import ConfigError
from magsus.fields import field_tensors
from magsus.geometry import Coil
from magsus.inverse import skid as st
from magsus.inverse.unlimited_skid import (
    unlimited_skid,
    unlimited_skid_batch,
    unlimited_skid_sphere,
)
from magsus.reference.meeker1996 import TABLE_10_2_DIRECTIONS, TABLE_10_2_POINTS_CM
from magsus.systems import stereotaxis as mw

GAMMA = 0.016
MSS = mw.load_mss("mss")
CORNERS = mw.load_mss("mss-corners")


def _data(name: str) -> dict:
    text = (resources.files("magsus") / "data" / f"{name}.toml").read_text(encoding="utf-8")
    return tomllib.loads(text)


def _check_no_skid(B, D, f, sol, rtol=1e-9):
    """The returned currents pull the seed held at m = -gamma f (no skid) with 1 N along f,
    and make b = -alpha f with alpha >= 0 (eq 10.8), so the seed is stably aligned (or, for
    alpha = 0, sees no field to turn it)."""
    force = st.force_rows(D, -GAMMA * f) @ sol.currents
    assert np.allclose(force, f, rtol=0, atol=rtol)
    b = B @ sol.currents
    scale = np.abs(B).max() * np.abs(sol.currents).max()
    assert sol.alpha >= 0
    assert np.allclose(b, -sol.alpha * f, rtol=0, atol=rtol * scale)


# ---------------------------------------------------------------- the built-in 8-coil helmet


def test_corner_helmet_geometry():
    """Eight identical coils on the cube diagonals, 32 cm out, axes towards the centre; each
    winding subtends less than half the 70.53 deg between neighbouring diagonals, so the coils
    are clear of each other (the claim of the TOML comment)."""
    assert CORNERS.n_coils == 8 and len(set(CORNERS.coil_names)) == 8
    for c in CORNERS.coil:
        centre, axis = np.array(c.centre), np.array(c.axis)
        assert np.linalg.norm(centre) == pytest.approx(0.32, rel=1e-6)
        assert np.allclose(axis, -centre / np.linalg.norm(centre), atol=1e-6)
        half = np.degrees(np.arctan(0.5 * c.outer_diameter / (0.32 - 0.5 * c.thickness)))
        assert half < 0.5 * np.degrees(np.arccos(1 / 3))
    # the winding of the MSS Z coils: 207.2 turns/cm^2 over 4.50 x 3.72 cm
    assert CORNERS.turns == pytest.approx(np.full(8, 207.2 * 4.5 * 3.72), rel=1e-9)


def test_corner_helmet_solves_the_table_cases():
    """All six Table 10.2 cases have a properly aligned no-skid solution with the eight-coil
    helmet, producing the force exactly, including 1.6, which has none with the six-coil MSS.
    Example 1.5 (seed and force in the plane x = y, z = 0) lies on a symmetry plane of this
    helmet too: G is rank deficient there as for the MSS, and realigned by eqs 10.15-10.16."""
    P = TABLE_10_2_POINTS_CM / 100
    B, D = mw.dipole_matrices(CORNERS, P)
    for k in range(6):
        f = st.unit_vectors(TABLE_10_2_DIRECTIONS[k])
        sol = st.no_skid(B[k], D[k], GAMMA, f)
        assert sol.currents.shape == (8,)
        want = "singular-realigned" if k == 4 else ("unheld" if sol.alpha == 0 else "ok")
        assert sol.status == want, (k, sol.reason)
        assert sol.alpha > 0 or k != 4
        _check_no_skid(B[k], D[k], f, sol)
    # while the six-coil MSS has no aligned solution for 1.6
    B6, D6 = mw.dipole_matrices(MSS, P[5])
    assert st.no_skid(B6[0], D6[0], GAMMA, TABLE_10_2_DIRECTIONS[5]).status == "no-aligned-solution"


@given(
    st_.floats(0, 1),
    st_.floats(0, 1),
    st_.floats(0, 1),
    st_.floats(-1, 1),
    st_.floats(-1, 1),
    st_.floats(-1, 1),
)
def test_corner_helmet_no_skid_and_unlimited_forces(u, v, w, fx, fy, fz):
    """Random point of the operating region and direction: no-skid currents give 1 N along f
    with b anti-parallel to f (1e-9 relative); unlimited-skid currents give 1 N along f on
    the seed aligned with b."""
    f = np.array([fx, fy, fz])
    if np.linalg.norm(f) < 1e-3:
        return
    f = f / np.linalg.norm(f)
    r = CORNERS.region
    p = np.array(
        [
            r.x[0] + u * (r.x[1] - r.x[0]),
            r.y[0] + v * (r.y[1] - r.y[0]),
            r.z[0] + w * (r.z[1] - r.z[0]),
        ]
    )
    B, D = mw.dipole_matrices(CORNERS, p)
    sol = st.no_skid(B[0], D[0], GAMMA, f)
    if sol.status != "no-aligned-solution":
        _check_no_skid(B[0], D[0], f, sol)
    un = unlimited_skid(B[0], D[0], GAMMA, f, n_starts=40)
    force = aligned_force(B[0], D[0], GAMMA, un.currents)
    assert np.allclose(force, f, atol=1e-8)


# ----------------------------------------------------------- more coils: the minimum-norm inverse


@given(st_.integers(0, 10_000), st_.integers(1, 4))
def test_extra_coils_never_cost_more(seed, extra):
    """Adding coils to the MSS can only lower the cheapest no-skid i'i (the padded six-coil
    solution stays feasible): random extra columns of B and D (a field-like, traceless
    symmetric gradient) at a random Table 10.2 point."""
    rng = np.random.default_rng(seed)
    k = int(rng.integers(0, 5))  # 1.1-1.5 (1.6 has no six-coil solution)
    B, D = mw.dipole_matrices(MSS, TABLE_10_2_POINTS_CM[k] / 100)
    B, D = B[0], D[0]
    f = st.unit_vectors(TABLE_10_2_DIRECTIONS[k])
    six = st.no_skid(B, D, GAMMA, f)
    scale_b, scale_d = np.abs(B).max(), np.abs(D).max()
    Bx = rng.normal(size=(3, extra)) * scale_b
    Dx = rng.normal(size=(3, 3, extra)) * scale_d
    Dx = 0.5 * (Dx + np.swapaxes(Dx, 0, 1))
    Dx -= np.einsum("iic->c", Dx)[None, None, :] * np.eye(3)[:, :, None] / 3
    Bn, Dn = np.concatenate([B, Bx], axis=1), np.concatenate([D, Dx], axis=2)
    more = st.no_skid(Bn, Dn, GAMMA, f)
    assert more.status != "no-aligned-solution"
    assert more.cost <= six.cost * (1 + 1e-9)
    _check_no_skid(Bn, Dn, f, more, rtol=1e-8)


@settings(max_examples=12)
@given(seed=st_.integers(0, 2**31 - 1))
def test_no_skid_is_minimum_norm_for_more_than_six_coils(seed):
    """Eqs 10.8-10.14 with n = 7..10 coils: the no-skid currents minimise i'i over all
    currents and all alpha >= alpha_min that meet the 6 linear conditions (force on the seed
    held at -gamma f, field -alpha f): SLSQP on (i, alpha) from a random start agrees to
    1e-8 rel (observed 1e-14).  Random helmets of identical coils 30 cm from the centre."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(7, 11))
    dirs = rng.normal(size=(n, 3))
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    coils = [Coil(0.08, 0.11, 0.04, tuple(0.3 * d), tuple(-d), 1.0) for d in dirs]
    ft = field_tensors(coils, rng.uniform(-0.05, 0.05, 3), order=1)
    B = ft.B[:, 0, :].T  # (3, n) T/A
    D = np.transpose(ft.grad[:, 0], (2, 1, 0))  # D[j, k, c] = dB_k/dx_j
    g, amin = 0.016, float(rng.choice([0.0, 0.5, 5.0]))
    f = rng.normal(size=3)
    f /= np.linalg.norm(f)
    r = st.no_skid(B, D, g, f, alpha_min=amin)
    if r.status != st.STATUS_OK:  # generic helmets: essentially never
        return
    A = np.block([[st.force_rows(D, -g * f), np.zeros((3, 1))], [B, f[:, None]]])
    rhs = np.r_[f, np.zeros(3)]
    sc = np.linalg.norm(r.currents)  # work in order-one unknowns
    row = np.r_[np.ones(3), np.full(3, np.abs(B).max() * sc)]
    col = np.r_[np.full(n, sc), 1.0]
    cons = [
        {
            "type": "eq",
            "fun": lambda x: (A @ (col * x) - rhs) / row,
            "jac": lambda x: A * col / row[:, None],
        },
        {"type": "ineq", "fun": lambda x: x[n] - amin, "jac": lambda x: np.r_[np.zeros(n), 1.0]},
    ]
    res = minimize(
        lambda x: x[:n] @ x[:n],
        np.r_[rng.normal(size=n), max(amin, 1.0)],
        jac=lambda x: np.r_[2 * x[:n], 0.0],
        constraints=cons,
        method="SLSQP",
        options={"ftol": 1e-15, "maxiter": 1000},
    )
    assert res.success
    assert r.cost == pytest.approx(res.fun * sc**2, rel=1e-8)
    assert r.alpha == pytest.approx(res.x[n], rel=1e-6, abs=1e-6)


def test_unlimited_newton_equals_sphere_search_on_the_eight_coil_helmet():
    """Eqs 10.1-10.4 on the 8-coil helmet (n > 6: minimum-norm pseudo-inverse in the sphere
    method): Newton's global minimum of C = i'i/|B i| equals the independent sphere search
    to 1e-8 rel (observed 1e-13), both currents give the unit force (1e-9) and are the same
    vector up to the sign of the whole (1e-5 rel)."""
    P, F = mw.random_cases(CORNERS, 3, seed=11)
    B, D = mw.dipole_matrices(CORNERS, P)
    g = CORNERS.seed_moment
    for k in range(3):
        u = unlimited_skid(B[k], D[k], g, F[k], n_starts=100)
        s = unlimited_skid_sphere(B[k], D[k], g, F[k], n_grid=8000)
        assert u.cost / u.alpha == pytest.approx(s["C"], rel=1e-8)
        for i in (u.currents, s["currents"]):
            assert np.linalg.norm(st.seed_force(B[k], D[k], g, i) - F[k]) < 1e-9
        d = min(
            np.linalg.norm(u.currents - s["currents"]), np.linalg.norm(u.currents + s["currents"])
        )
        assert d <= 1e-5 * np.linalg.norm(u.currents)


def test_idle_extra_coils_change_nothing():
    """Coils with no field at the seed (zero columns) get zero current and leave the
    six-coil solution, alpha and status unchanged; the rank-5 route of example 1.5 too."""
    B, D = mw.dipole_matrices(MSS, TABLE_10_2_POINTS_CM / 100)
    for k in range(6):
        f = TABLE_10_2_DIRECTIONS[k]
        six = st.no_skid(B[k], D[k], GAMMA, f)
        Bn = np.concatenate([B[k], np.zeros((3, 2))], axis=1)
        Dn = np.concatenate([D[k], np.zeros((3, 3, 2))], axis=2)
        eight = st.no_skid(Bn, Dn, GAMMA, f)
        assert eight.status == six.status
        assert eight.alpha == pytest.approx(six.alpha, rel=1e-8, abs=1e-10)
        if six.ok:
            assert np.allclose(eight.currents[:6], six.currents, rtol=1e-8)
            assert np.all(eight.currents[6:] == 0) or np.abs(eight.currents[6:]).max() < 1e-9


def test_fewer_than_six_coils_is_refused():
    B, D = mw.dipole_matrices(MSS, [0.01, 0.02, 0.03])
    with pytest.raises(ConfigError, match="at least 6 coils, got 5"):
        st.no_skid(B[0][:, :5], D[0][:, :, :5], GAMMA, [1, 0, 0])


# ------------------------------------------------------------------------ helmet statistics


def test_helmet_statistics_more_coils_remove_singularities():
    """Meeker (1996) ch 11: "the use of many coils would also help to eliminate the
    singularity problems that arise in the present MSS along lines of symmetry".  Over the
    same 2000 random (point, direction) cases: the six-coil MSS has cases with no aligned
    no-skid solution and ~3 % ill-conditioned (sigma ratio of the row-scaled G < 1e-3); the
    eight-coil helmet has none of either, and a lighter 99th-percentile tail of current per
    newton, although its coils sit farther out (higher median)."""
    six = mw.helmet_statistics(MSS, samples=2000, unlimited_samples=100)
    eight = mw.helmet_statistics(CORNERS, samples=2000, unlimited_samples=100)
    assert six.no_aligned_fraction > 0 and eight.no_aligned_fraction == 0
    assert six.ill_conditioned_fraction > 0.01 and eight.ill_conditioned_fraction < 0.002
    assert eight.min_sigma_ratio > 100 * six.min_sigma_ratio
    assert eight.no_skid_norm_pct[2] < six.no_skid_norm_pct[2]
    assert eight.no_skid_norm_pct[0] > six.no_skid_norm_pct[0]
    # unlimited skid is never dearer than no skid at the same case, in the cost it minimises
    # (C = i'i/|b|, eq 10.1), for both helmets
    for h in (six, eight):  # Newton from 8 starts finds a minimum in (almost) every case
        assert h.unlimited_samples == 100 and np.mean(np.isfinite(h.unlimited_norms)) > 0.9
        json.dumps(h.to_dict())
    P, F = mw.random_cases(CORNERS, 100)
    B, D = mw.dipole_matrices(CORNERS, P)
    r = st.no_skid_batch(B, D, GAMMA, F)
    u = unlimited_skid_batch(B, D, GAMMA, F, n_starts=8)
    c_unl = u["cost"] / u["alpha"]
    ok = (r.alpha > 0) & np.isfinite(r.cost) & np.isfinite(c_unl)  # alpha = 0: C undefined
    c_none = r.cost[ok] / r.alpha[ok]
    assert ok.sum() > 20 and np.all(c_unl[ok] <= c_none * (1 + 1e-6))


def test_helmet_statistics_reproducible():
    """Same seed -> identical statistics (every array and percentile); another seed ->
    different samples."""
    a = mw.helmet_statistics(CORNERS, samples=200, unlimited_samples=10, seed=4).to_dict()
    b = mw.helmet_statistics(CORNERS, samples=200, unlimited_samples=10, seed=4).to_dict()
    c = mw.helmet_statistics(CORNERS, samples=200, unlimited_samples=10, seed=5)
    assert a.keys() == b.keys()
    for k in a:
        assert np.array_equal(np.asarray(a[k]), np.asarray(b[k])), k
    assert not np.array_equal(c.no_skid_norms, np.asarray(a["no_skid_norms"]))


def test_helmet_statistics_arguments():
    with pytest.raises(ConfigError, match="positive integer"):
        mw.helmet_statistics(MSS, samples=0)
    with pytest.raises(ConfigError, match="unlimited_samples"):
        mw.helmet_statistics(MSS, samples=10, unlimited_samples=11)


# ---------------------------------------------------------------------- [[coil]] validation


def _bad(data: dict, match: str) -> None:
    with pytest.raises(ConfigError, match=match):
        validate(mw.MSSSystem, data, "helmet.toml")


def test_coil_table_validation():
    base = _data("mss-corners")
    d = copy.deepcopy(base)
    d["coil"] = d["coil"][:5]
    _bad(d, "5 \\[\\[coil\\]\\] tables: a stereotaxis helmet needs at least 6 coils")
    d = copy.deepcopy(base)
    d["coil"][3]["name"] = d["coil"][0]["name"]
    _bad(d, "coil names must be unique; repeated: ---")
    d = copy.deepcopy(base)
    d["coil"][2]["axis"] = [-x for x in d["coil"][2]["axis"]]  # pointing outwards
    _bad(d, "coil '-\\+-': the operating region reaches its inner face")
    d = copy.deepcopy(base)
    d["coil"][1]["axis"] = [0, 0, 0]
    _bad(d, "non-zero direction")
    d = copy.deepcopy(base)
    d["coil"][1]["inner_diameter"] = 0.5
    _bad(d, "inner_diameter .* must be smaller than outer_diameter")
    d = copy.deepcopy(base)
    d["coil"][0]["centre"] = [0.1, 0.1]
    _bad(d, "coil")
    d = copy.deepcopy(base)
    d["pairs"] = _data("mss")["pairs"]
    _bad(d, "either as \\[pairs\\] .* not both")
    d = copy.deepcopy(base)
    del d["coil"]
    _bad(d, "not neither")
    d = copy.deepcopy(base)
    d["region"]["z"] = [-0.40, 0.06]  # the region reaches the lower coils
    _bad(d, "the operating region reaches its inner face")


def test_point_outside_a_general_helmet_is_named():
    with pytest.raises(
        ConfigError, match="outside the helmet: .* beyond the inner face of coil '---'"
    ):
        mw.solve([-20, -20, -20], [1, 0, 0], system=CORNERS)


def test_workspace_slice_checks_all_four_corners():
    """The helmet interior is convex, so a slice is inside when its four corners are, and all
    four are checked: a six-coil helmet (mss-corners without --+ and +++) has (-10, -10) and
    (10, 10) cm inside at z = 32.5 cm but (-10, 10) 0.17 cm past the face of coil -++."""
    d = _data("mss-corners")
    d["coil"] = [c for c in d["coil"] if c["name"] not in ("--+", "+++")]
    sysm = validate(mw.MSSSystem, d, "six.toml")
    with pytest.raises(ConfigError, match="beyond the inner face of coil '-\\+\\+'"):
        mw.workspace_slice("z", 32.5, n=5, system=sysm, modes=("none",))


def test_intersecting_helmet_coils_are_refused():
    """Two [[coil]] windings that share space are refused, naming both coils; the built-in
    eight coils are clear of each other (checked by the same test at load)."""
    d = _data("mss-corners")
    d["coil"][1]["centre"] = [x * 1.02 for x in d["coil"][0]["centre"]]
    d["coil"][1]["axis"] = d["coil"][0]["axis"]
    _bad(d, "coils '---' and '--\\+' intersect")
    # coils that only just clear: the corner helmet with its coils 30 cm out instead of 32
    d = _data("mss-corners")
    for c in d["coil"]:
        c["centre"] = [x * 30 / 32 for x in c["centre"]]
    _bad(d, "intersect")
