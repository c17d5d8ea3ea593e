"""The planar-array suspension study against NASA TP-3229 (Groom & Britcher 1992).

Published values are in magsus.reference.tp3229 (with their repairs); the per-coil tables are
the built-in systems. Tolerances, set by the printed precision of the paper's tables:
equilibrium currents 0.0002 (I/Imax, eqs 59, 60, 62, 64); eigenvalues 0.1 % (Tables 1, 3, 4,
6, 8, 10); eigenvector components 0.002; B_x-null currents 1 % (eqs 61, 63, 65); uncontrolled
fields 1e-4 (Tables 2, 5, 7, 9: half a unit of the printed 4th decimal plus the rounding of
the coefficient tables); from geometry, eigenvalues within 2 %.
"""

import math

import numpy as np
import pytest

from magsus.reference.tp3229 import (
    BX_NULL_CURRENTS,
    EIGENVECTOR_UNREADABLE,
    EQ_52_BXZ,
    EQUILIBRIUM_CURRENTS,
    MODE_TABLE_CASE,
    MODES,
    UNCONTROLLED,
)
from magsus.systems import planar_array as su
from magsus.systems.planar_array.schema import load_lgmss

SYSTEMS = {5: "lgmss-5coil", 6: "lgmss-6coil", 7: "lgmss-7coil", 8: "lgmss-8coil"}

# components the extraction garbled beyond reading (see the notes of tp3229.TABLE_4)
UNREADABLE = EIGENVECTOR_UNREADABLE


@pytest.fixture(scope="module")
def published():
    return {n: su.analyze(load_lgmss(name), "published") for n, name in SYSTEMS.items()}


@pytest.fixture(scope="module")
def geometry():
    return {n: su.analyze(load_lgmss(name), "geometry") for n, name in SYSTEMS.items()}


# ------------------------------------------------------------------ equilibrium
@pytest.mark.parametrize("n", SYSTEMS)
def test_equilibrium_currents_eqs_59_60_62_64(published, n):
    # eqs 59, 60, 62, 64 within 0.0002 I/Imax
    np.testing.assert_allclose(
        published[n].equilibrium.currents, EQUILIBRIUM_CURRENTS[n], atol=2e-4
    )


@pytest.mark.parametrize("n", SYSTEMS)
def test_equilibrium_sets_eqs_51_52(published, n):
    u = published[n].uncontrolled
    for k in ("By", "Bz", "Bxx", "Bxy"):
        assert abs(u[k]) < 1e-12
    assert u["Bxz"] == pytest.approx(EQ_52_BXZ, abs=1e-12)


def test_method_direct_for_five_generalized_inverse_above(published):
    assert published[5].equilibrium.method == "direct inverse"
    for n in (6, 7, 8):
        assert "2-norm" in published[n].equilibrium.method


@pytest.mark.parametrize("n", (6, 7, 8))
def test_minimum_two_norm_is_minimal(published, n):
    # any other solution of eq 54 differs by a null-space vector, which adds norm
    r = published[n]
    k = su.control_matrix(r.coefficients)
    _, _, vt = np.linalg.svd(k)
    null = vt[5:]
    rng = np.random.default_rng(n)
    i0 = r.equilibrium.currents
    for _ in range(20):
        other = i0 + rng.normal(size=null.shape[0]) @ null * 0.1
        np.testing.assert_allclose(k @ other, su.required_fields(EQ_52_BXZ), atol=1e-12)
        assert np.linalg.norm(other) > np.linalg.norm(i0)


@pytest.mark.parametrize("n", SYSTEMS)
def test_min_inf_norm_solution(published, n):
    r = published[n]
    k = su.control_matrix(r.coefficients)
    inf = r.equilibrium.inf_norm
    np.testing.assert_allclose(k @ inf.currents, su.required_fields(EQ_52_BXZ), atol=1e-9)
    assert inf.max_current <= inf.two_norm_max_current + 1e-9
    if n == 5:  # square K: the solution is unique
        assert inf.reduction == pytest.approx(0.0, abs=1e-9)
    else:  # redundancy lowers the largest current (15-25 % for these arrays)
        assert 0.10 < inf.reduction < 0.30
        # no feasible point nearby has a smaller largest current (LP optimality, sampled)
        _, _, vt = np.linalg.svd(k)
        rng = np.random.default_rng(1)
        for _ in range(200):
            trial = inf.currents + rng.normal(size=n - 5) @ vt[5:] * 1e-2
            assert np.max(np.abs(trial)) >= inf.max_current - 1e-9


# ------------------------------------------------------------------ uncontrolled fields
@pytest.mark.parametrize("n", SYSTEMS)
def test_uncontrolled_fields_tables_2_5_7_9(published, n):
    u = published[n].uncontrolled
    for k, v in UNCONTROLLED[n].items():
        assert u[k] == pytest.approx(v, abs=1e-4), k
    # zero by the xz mirror symmetry (printed 0)
    for k in ("By", "Bxy", "Byz", "Bxyx", "Bxyz"):
        assert abs(u[k]) < 1e-12, k


# ------------------------------------------------------------------ linear model
def test_weighting_and_eq_53(published):
    r = published[5]
    core = r.core
    a = r.a
    assert a[4, 2] == pytest.approx(-EQ_52_BXZ * core.moment / core.mass, rel=1e-12)  # eq 53
    assert a[0, 7] == pytest.approx(-EQ_52_BXZ * core.moment / core.inertia, rel=1e-12)
    assert a[0, 2] == pytest.approx(-r.uncontrolled["Bx"] * core.moment / core.inertia)
    w = np.diag(su.weighting_matrix(core))
    assert w[0] == pytest.approx(2359.73 / 0.6, rel=1e-5)
    assert w[4] == pytest.approx(2359.73 / 23.11, rel=1e-5)
    # kinematic rows
    for row, col in ((2, 0), (3, 1), (7, 4), (8, 5), (9, 6)):
        assert a[row, col] == 1.0 and np.count_nonzero(a[row]) == 1


def test_input_matrix_eq_49(published):
    r = published[6]
    co, core = r.coefficients, r.core
    b = r.b
    np.testing.assert_allclose(b[0], -co["Bz"] * core.moment / core.inertia)
    np.testing.assert_allclose(b[1], co["By"] * core.moment / core.inertia)
    np.testing.assert_allclose(
        b[4:7], np.array([co["Bxx"], co["Bxy"], co["Bxz"]]) * core.moment / core.mass
    )
    assert not np.any(b[[2, 3, 7, 8, 9]])


def _plus(modes):
    return [
        m
        for m in modes
        if m.eigenvalue.real > 1e-12
        or (abs(m.eigenvalue.real) <= 1e-12 and m.eigenvalue.imag > 1e-12)
    ]


def _match(modes, lam):
    cands = [
        m
        for m in _plus(modes)
        if (abs(m.eigenvalue.imag) > abs(m.eigenvalue.real)) == (abs(lam.imag) > 0)
    ]
    return min(cands, key=lambda m: abs(abs(m.eigenvalue) - abs(lam)))


def _case(published, table):
    n, case = MODE_TABLE_CASE[table]
    r = published[n]
    return {"full": r.modes, "bxz_only": r.modes_bxz_only, "bxz_bx": r.modes_bxz_bx}[case]


@pytest.mark.parametrize("table", MODES)
def test_eigenvalues_tables_1_3_4_6_8_10(published, table):
    modes = _case(published, table)
    nonzero = [m for m in modes if abs(m.eigenvalue) > 1e-6]
    assert len(nonzero) == 2 * len(MODES[table])  # the tables list nonzero pairs
    for lam, label, _ in MODES[table]:
        m = _match(modes, lam)
        assert abs(m.eigenvalue) == pytest.approx(abs(lam), rel=1e-3), (table, lam)
        assert abs(m.eigenvalue - lam) <= 1e-3 * abs(lam)
        assert m.label == label, (table, lam, m.label)


@pytest.mark.parametrize("table", MODES)
def test_eigenvectors_tables_1_3_4_6_8_10(published, table):
    for k, (lam, _, printed) in enumerate(MODES[table]):
        m = _match(_case(published, table), lam)
        skip = UNREADABLE.get((table, k), set())
        for s, ours in zip(su.STATE_NAMES, m.vector):
            if s in skip:
                continue
            want = complex(printed.get(s, 0.0))
            assert abs(ours - want) <= 2e-3, (table, lam, s, ours, want)


def test_eigenvalue_pairs_and_stability_pattern(published):
    # undamped model: eigenvalues come in +/- pairs; one divergent pair each for
    # compass-needle pitch, compass-needle yaw and y; oscillatory rocking and z
    for r in published.values():
        lam = np.array([m.eigenvalue for m in r.modes])
        np.testing.assert_allclose(np.sort_complex(lam), np.sort_complex(-lam), atol=1e-9)
        labels = sorted({m.label for m in r.modes})
        assert labels == sorted(
            {
                "compass-needle (pitch)",
                "compass-needle (yaw)",
                "translational divergence (y)",
                "rocking",
                "vertical oscillation (z)",
            }
        )


def test_table1_closed_form(published):
    # only Bxz: lambda^4 = (vM Bxz)^2 / (Ic mc)  (eqs 40, 53)
    core = published[5].core
    lam4 = (core.moment * EQ_52_BXZ) ** 2 / (core.inertia * core.mass)
    for m in published[5].modes_bxz_only:
        if abs(m.eigenvalue) > 1e-6:
            assert abs(m.eigenvalue) == pytest.approx(lam4**0.25, rel=1e-12)


@pytest.mark.parametrize("n", SYSTEMS)
def test_controllable_and_observable(published, geometry, n):
    for r in (published[n], geometry[n]):
        assert r.controllable and r.controllability.rank == 10
        assert r.observable and r.observability.rank == 10
        assert 0 < r.controllability.tol < 1e-6


def test_rank_tests_can_fail(published):
    # Table 1 model (only Bxz): y, z and yaw are decoupled from pitch, so pitch alone does
    # not observe them, and coil currents cannot reach y if only Bxz (K_xz) drives
    from magsus.dynamics.control import controllability_rank, observability_rank

    r = published[5]
    a1 = su.system_matrix(su.reduced_fields(r.uncontrolled, ()), r.core)
    c = np.zeros((1, 10))
    c[0, 2] = 1.0
    assert observability_rank(a1, c).rank == 4
    b = np.zeros((10, 1))
    b[6, 0] = 1.0  # a pure vertical force
    assert controllability_rank(a1, b).rank == 2


# ------------------------------------------------------------------ B_x null
@pytest.mark.parametrize("n", (6, 7, 8))
def test_bx_null_paper_style_eqs_61_63_65(published, n):
    bx = published[n].bx_null
    assert bx.currents is not None and bx.exact_rank == 6
    want = np.array(BX_NULL_CURRENTS[n])
    np.testing.assert_allclose(bx.currents, want, rtol=1e-2, atol=1e-2 * np.max(np.abs(want)))
    assert bx.ill_conditioned and bx.condition_number > 300
    assert bx.max_current == pytest.approx(np.max(np.abs(want)), rel=1e-2)
    assert bx.max_current > 100  # exceeds the coil limit (|I/Imax| <= 1)
    # and within the rounding of the printed tables the extended system is rank 5
    assert bx.rank == 5 and not bx.independently_controllable


def test_bx_null_five_coils_impossible(published):
    bx = published[5].bx_null
    assert bx.rank == 5 and bx.exact_rank == 5 and bx.currents is None
    assert bx.verdict == "not independently controllable"


@pytest.mark.parametrize("n", SYSTEMS)
def test_bx_null_geometry_rank_deficient(geometry, n):
    # Kx and Kxz both proportional to cos(phi_n): exactly rank 5
    bx = geometry[n].bx_null
    assert bx.rank == 5 and bx.exact_rank == 5
    assert not bx.independently_controllable and bx.currents is None
    if n > 5:  # (with 5 coils the 6 x 5 system is short of a column anyway)
        assert bx.singular_values[5] < 1e-9 * bx.singular_values[0]


def test_bx_null_rank_test_can_pass():
    # perturbing the per-coil B breaks the proportionality of K_x and K_xz: full rank 6
    rng = np.random.default_rng(0)
    base = su.published_coefficients(load_lgmss("lgmss-6coil"))
    b = base.B + rng.normal(scale=0.01, size=base.B.shape)
    co = su.CoilCoefficients(b, base.G, base.T, "test", base.angles, precision=1e-8)
    bx = su.bx_null(co)
    assert bx.rank == 6 and bx.independently_controllable


# ------------------------------------------------------------------ geometry
@pytest.mark.parametrize("table", MODES)
def test_geometry_eigenvalues_within_2_percent(geometry, table):
    modes = _case(geometry, table)
    for lam, label, _ in MODES[table]:
        m = _match(modes, lam)
        assert abs(m.eigenvalue) == pytest.approx(abs(lam), rel=0.02), (table, lam)
        assert m.label == label


@pytest.mark.parametrize("n", SYSTEMS)
def test_geometry_currents_close_to_published(geometry, n):
    # the engine's coefficients are ~1-2 % above OPERA's, so the currents are ~1-2 % lower
    cur = geometry[n].equilibrium.currents
    np.testing.assert_allclose(cur, EQUILIBRIUM_CURRENTS[n], atol=0.025)
    assert np.max(np.abs(cur)) < np.max(np.abs(EQUILIBRIUM_CURRENTS[n]))


@pytest.mark.parametrize("n", SYSTEMS)
def test_geometry_currents_are_a_cosine(geometry, n):
    # identical, equally spaced coils: I_n = alpha cos(phi_n) with
    # alpha = 2 Bxz / (N K_xz1) (sum of cos^2 = N/2)
    r = geometry[n]
    phi = r.coefficients.angles
    alpha = 2 * EQ_52_BXZ / (n * r.coefficients["Bxz"][0])
    # (to the field engine's accuracy: its per-coil values agree with symmetry to ~1e-9)
    np.testing.assert_allclose(r.equilibrium.currents, alpha * np.cos(phi), atol=1e-7)


# ------------------------------------------------------------------ yaw (eqs 55-58)
@pytest.mark.parametrize("fields", ("published", "geometry"))
@pytest.mark.parametrize("n", SYSTEMS)
def test_yaw_sweep_invariants(n, fields):
    s = load_lgmss(SYSTEMS[n])
    co = su.coefficients(s, fields)
    core = su.CoreParameters.from_system(s)
    psi = np.radians(np.arange(0.0, 360.0, 1.0))
    ys = su.yaw_sweep(co, core, psi)
    # sum of currents zero (all K_z equal, row Bz of eq 57)
    assert np.max(np.abs(ys.current_sum)) < 1e-12
    # sinusoidal in yaw (Figures 3-6): exact for geometry, to 0.2 % with the printed tables
    rel = ys.sinusoid_residual / ys.amplitude
    assert np.max(rel) < (1e-7 if fields == "geometry" else 2e-3)
    # yaw 0 matches the equilibrium of eq 54 and the eigenvalues of Tables 4-10
    r = su.analyze(s, coeffs=co)
    np.testing.assert_allclose(ys.currents[0], r.equilibrium.currents, atol=1e-12)
    lam0 = np.array(sorted(np.abs([m.eigenvalue for m in r.modes])))
    np.testing.assert_allclose(np.sort(np.abs(ys.eigenvalues[0])), lam0, rtol=1e-9)
    # "the open-loop modes do not change significantly with yaw": below 1.5 %
    mag = np.sort(np.abs(ys.eigenvalues), axis=1)
    spread = (mag.max(axis=0) - mag.min(axis=0)) / mag.mean(axis=0)
    assert np.max(spread) < (1e-7 if fields == "geometry" else 0.015)


@pytest.mark.parametrize("n", SYSTEMS)
def test_yaw_by_one_coil_pitch_permutes_currents(geometry, n):
    co = geometry[n].coefficients
    core = geometry[n].core
    ys = su.yaw_sweep(co, core, np.array([0.0, 2 * math.pi / n]), modes=False)
    np.testing.assert_allclose(ys.currents[1], np.roll(ys.currents[0], 1), atol=1e-8)


def test_eq_58_rows_equal_tensor_rotation(published):
    # the closed-form rows of eq 58 against a rotation of the full tensors
    co = published[7].coefficients
    psi = np.radians([0.0, 17.0, 123.0, 301.0])
    k = su.control_matrix(co, psi)
    b, g, _ = su.body_frame(co, psi)
    ref = np.stack([b[..., 1], b[..., 2], g[..., 0, 0], g[..., 0, 1], g[..., 0, 2]], axis=1)
    np.testing.assert_allclose(k, ref, atol=1e-15)


def test_published_completion_keeps_printed_values(published):
    for r in published.values():
        s = load_lgmss(SYSTEMS[r.n_coils])
        for k, v in r.coefficients.table().items():
            np.testing.assert_array_equal(v, getattr(s.published, k))
        t = r.coefficients.T
        np.testing.assert_allclose(t, np.transpose(t, (0, 2, 1, 3)))
        np.testing.assert_allclose(t, np.transpose(t, (0, 3, 2, 1)))
        # y and z traces exact by construction
        assert np.max(np.abs(np.einsum("nijj->ni", t)[:, 1:])) < 1e-15


def test_completion_exact_for_geometry(geometry):
    # the completion rule recovers the engine's full second-gradient tensors
    for r in geometry.values():
        co = r.coefficients
        R = load_lgmss(SYSTEMS[r.n_coils]).coils.location_radius
        six = {k: co[k][0] for k in ("Bxxx", "Bxzx", "Bxyy", "Bxzz")}
        ref = su.reference_tensor(six, co["Bxz"][0], R)
        for m in range(r.n_coils):
            known = {k: co[k][m] for k in ("Bxxx", "Bxyx", "Bxzx", "Bxyy", "Bxyz", "Bxzz")}
            t = su.complete_tensor(known, co.angles[m], ref)
            np.testing.assert_allclose(t, co.T[m], atol=1e-7)


def test_to_dict_keys(published):
    d = published[5].to_dict()
    for key in (
        "equilibrium_currents",
        "equilibrium_currents_inf_norm",
        "uncontrolled",
        "modes",
        "controllable",
        "observable",
        "bx_null_currents",
        "coil_coefficients",
    ):
        assert key in d
    assert len(d["coil_coefficients"]) == 5 and set(d["coil_coefficients"][0]) >= {"Bx", "Bxzz"}
    m = d["modes"][0]
    assert set(m) >= {"eigenvalue_real", "eigenvalue_imag", "label", "eigenvector"}
    assert set(m["eigenvector"]) == set(su.STATE_NAMES)


def test_geometry_coefficients_equal_engine_table(geometry):
    # the 15 names used by the study are those of magsus.fields.coil_coefficients
    from magsus.fields import coil_coefficients

    for n, r in geometry.items():
        tab = coil_coefficients(su.coil_array(load_lgmss(SYSTEMS[n])))
        for k, v in r.coefficients.table().items():
            np.testing.assert_allclose(v, tab[k], rtol=1e-9, atol=1e-13)


# ------------------------------------------------------------------ result protocol
@pytest.mark.parametrize("n", SYSTEMS)
def test_inf_norm_solution_result_protocol(published, n):
    """The LP result follows ok/status/message; its JSON keeps the solver's text under
    "status" (what `magsus lgmss --json` printed before) and the protocol status as
    "outcome"."""
    inf = published[n].equilibrium.inf_norm
    assert inf.ok and inf.status == "optimal" and inf.status in inf.STATUSES
    assert "Optimal" in inf.message
    d = inf.to_dict()
    assert d["status"] == inf.message and d["message"] == inf.message
    assert d["outcome"] == "optimal" and d["ok"] is True
    assert published[n].to_dict()["inf_norm"] == d


def test_bx_null_result_protocol(published):
    """Not ok for the printed 5-coil tables (rank 5 of 6); ok once the proportionality of
    K_x and K_xz is broken (rank 6)."""
    bx = published[5].bx_null
    assert not bx.ok and bx.status == "not-independently-controllable"
    assert bx.status in bx.STATUSES
    assert "rank 5 of 6" in bx.message and "cannot be set independently" in bx.message
    d = bx.to_dict()
    assert d["ok"] is False and d["status"] == bx.status
    assert d["verdict"] == "not independently controllable"
    rng = np.random.default_rng(0)
    base = su.published_coefficients(load_lgmss("lgmss-6coil"))
    b = base.B + rng.normal(scale=0.01, size=base.B.shape)
    full = su.bx_null(su.CoilCoefficients(b, base.G, base.T, "test", base.angles, precision=1e-8))
    assert full.ok and full.status == "independently-controllable"
    assert "rank 6 of 6" in full.message and "can be set independently" in full.message
    assert full.to_dict()["verdict"] == "independently controllable"
