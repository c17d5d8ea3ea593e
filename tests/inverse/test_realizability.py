"""Realizability verdicts (Meeker 1996 ch. 5, 6.2): the text's examples and random M sets."""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from magsus.actuators.circuit import symmetric_radial_bearing
from magsus.inverse.realizability import (
    assess,
    bias_vector_test,
    diagonal_test,
    isotropic_dimension_test,
    max_isotropic_dimension,
    newton_bias_vector,
    pencil_test,
)

# section 5.2.1: the pencil M1 + s M2 is singular for every s
M1_521 = np.array([[0, 1, 0], [1, 0, 0], [0, 0, 0.0]])
M2_521 = np.array([[0, 0, 1], [0, 0, 0], [1, 0, 0.0]])
# eq. 5.22: three-pole form, all forces but not with a finite slew rate
M1_522 = np.diag([1.0, -1.0, 0.0])
M2_522 = np.array([[0, 1, 0], [1, 0, 0], [0, 0, 0.0]])


def test_section_5_2_1_always_singular_pencil_is_indefinite():
    """Section 5.2.1: det Q[s] = 0 for all s, yet no zero crossings (s^2 + 1 = 0): Theorem 5.1
    holds (the text: 'M1 and M2 satisfy the necessary conditions')."""
    for s in (-3.0, 0.0, 0.5, 10.0):
        assert abs(np.linalg.det(M1_521 + s * M2_521)) < 1e-12
    v = pencil_test([M1_521, M2_521])
    assert v.holds is True and v.exact
    assert v.evidence["generic_zero_eigenvalues"] == 1
    assert v.evidence["critical_angles_rad"] == []


def test_eq_5_22_all_forces_but_not_finite_slew_rate():
    """Section 5.3, eq. 5.22: Theorem 5.1 holds (eigenvalues 0, +-sqrt(1 + s^2)) but zero force
    needs i1 = i2 = 0 where H = 0: Theorem 5.2 fails, as the text says."""
    t51 = pencil_test([M1_522, M2_522])
    assert t51.holds is True
    t52 = bias_vector_test([M1_522, M2_522])
    assert t52.holds is False
    assert "infinite current slew rate" in t52.reason
    iso = np.array(t52.evidence["isotropic_rank_deficient"][0])
    np.testing.assert_allclose(np.abs(iso), [0, 0, 1], atol=1e-5)
    rep = assess([M1_522, M2_522])
    assert not rep.realizable and rep.first_failure.condition == "Theorem 5.2"


def test_semidefinite_pencil_fails_theorem_5_1():
    """A pencil that is semidefinite somewhere cannot produce all forces (Theorem 5.1)."""
    Ma = np.diag([1.0, -1.0, 0.5])
    Mb = np.diag([1.0, 1.0, 1.0])  # definite: f_2 < 0 impossible
    v = pencil_test([Ma, Mb])
    assert v.holds is False and "semidefinite" in v.reason


def test_prop_5_3_diagonal_lp():
    """Prop 5.3 as an LP: diagonals (1,-1,0), (0,1,-1) have a positive bias e = (1,1,1);
    (1,-1,0), (0,1,1) do not (f_2 >= -e_2 ... no positive null vector)."""
    v = diagonal_test([np.diag([1, -1, 0.0]), np.diag([0, 1, -1.0])])
    assert v.holds is True
    e = np.array(v.evidence["bias_squares"])
    assert np.all(e >= 1 - 1e-9)
    np.testing.assert_allclose(np.array([[1, -1, 0], [0, 1, -1]]) @ e, 0, atol=1e-9)
    assert diagonal_test([np.diag([1, -1, 0.0]), np.diag([0, 1, 1.0])]).holds is False
    assert diagonal_test([np.diag([1, -1.0]), np.diag([2, -2.0])]).holds is False  # rank 1
    assert diagonal_test([M1_521, M2_521]).holds is None  # not diagonal


def test_theorem_6_1_isotropic_dimension():
    """Section 6.2: eigenvalues {1,-1,2,-3,4,5,0,0} give w = 4; eq. 5.22 fails Theorem 6.1."""
    assert max_isotropic_dimension(np.diag([1, -1, 2, -3, 4, 5, 0, 0.0])) == 4
    assert max_isotropic_dimension(np.diag([1, 1, -1.0])) == 1
    v = isotropic_dimension_test([M1_522, M2_522])
    assert v.holds is False and "w = 2 < k + w_hat = 3" in v.reason


def test_eight_pole_bearing_all_conditions_hold():
    rep = assess(symmetric_radial_bearing(8).M())
    assert rep.realizable and rep.linearizable_possible
    i_o = np.array(next(v for v in rep.verdicts if v.condition == "Theorem 5.2").evidence["i_o"])
    M = symmetric_radial_bearing(8).M()
    np.testing.assert_allclose(np.einsum("a,jab,b->j", i_o, M, i_o), 0, atol=1e-12)


def test_too_many_failed_coils_names_the_condition():
    """Six failed coils of the 8-pole bearing: Theorem 5.1 fails (semidefinite pencil)."""
    from magsus.actuators.quadratic import QuadraticActuator

    act = QuadraticActuator(symmetric_radial_bearing(8).M())
    red, _ = act.without_coils([0, 1, 2, 3, 4, 5])
    rep = assess(red.M)
    assert not rep.realizable
    assert rep.reason().startswith("Theorem 5.1 fails")


@given(st.integers(0, 10_000), st.integers(3, 7))
def test_bias_vector_newton_on_random_sets(seed, n):
    """Random indefinite symmetric pairs: a returned i_o satisfies eq. 5.38 and rank H = k."""
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((2, n, n))
    M = A + np.swapaxes(A, 1, 2)
    v = bias_vector_test(M, starts=10, rng=seed)
    if v.holds:
        i_o = np.array(v.evidence["i_o"])
        assert np.linalg.norm(i_o) == pytest.approx(1.0, abs=1e-10)
        np.testing.assert_allclose(np.einsum("a,jab,b->j", i_o, M, i_o), 0, atol=1e-10)
        H = np.einsum("a,jab->jb", i_o, M)
        assert np.linalg.matrix_rank(H) == 2
        # Theorem 5.2 implies Theorem 5.1
        assert pencil_test(M).holds is True
    else:
        assert "no" in v.reason


@given(st.integers(0, 2**31 - 1), st.integers(2, 5))
def test_pencil_verdict_invariant_under_congruence_frame_and_scale(seed, n):
    """Theorem 5.1 is a statement about inertias: the verdict cannot change under a
    congruence M_j -> T'M_jT (T invertible, Sylvester), a rotation of the force frame
    (c1, c2 mixed orthonormally) or a positive scale. Cases within 1e-3 (relative) of the
    semidefinite boundary are skipped, since there rounding decides."""
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((2, n, n))
    M = 0.5 * (A + np.swapaxes(A, 1, 2))
    th = np.linspace(0, np.pi, 4001)
    ev = np.linalg.eigvalsh(np.cos(th)[:, None, None] * M[0] + np.sin(th)[:, None, None] * M[1])
    margin = np.min(np.minimum(ev[:, -1], -ev[:, 0])) / np.abs(M).max()
    assume(abs(margin) > 1e-3)
    T = rng.standard_normal((n, n))
    assume(abs(np.linalg.det(T)) > 1e-2)
    phi = rng.uniform(0, 2 * np.pi)
    R = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
    M2 = np.einsum("jl,ai,lab,bk->jik", R, T, M, T) * 10.0 ** rng.uniform(-6, 6)
    assert pencil_test(M).holds == pencil_test(M2).holds == (margin > 0)


def test_newton_iteration_converges_quadratically():
    M = symmetric_radial_bearing(8).M()
    i, res, it = newton_bias_vector(M, np.random.default_rng(3).standard_normal(8))
    assert res < 1e-13 and it < 15


@given(st.integers(0, 10_000), st.integers(2, 6), st.floats(-3, 3))
def test_pencil_test_agrees_with_dense_sampling(seed, n, shift):
    """Theorem 5.1 verdict vs. the inertia of cos M1 + sin M2 on 2000 angles: a 'holds' never
    meets a semidefinite sample, and a 'fails' reports a semidefinite combination."""
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((2, n, n))
    M = A + np.swapaxes(A, 1, 2)
    M[1] += shift * np.eye(n)
    v = pencil_test(M)
    th = np.linspace(0, np.pi, 2000, endpoint=False)
    ev = np.linalg.eigvalsh(np.cos(th)[:, None, None] * M[0] + np.sin(th)[:, None, None] * M[1])
    tol = 1e-9 * np.abs(M).max() * n
    semidef = (ev[:, -1] <= tol) | (ev[:, 0] >= -tol)
    if v.holds:
        assert not semidef.any()
    else:
        c = np.array(v.evidence["c"])
        e = np.linalg.eigvalsh(c[0] * M[0] + c[1] * M[1])
        assert e[-1] <= 1e-8 * np.abs(M).max() * n or e[0] >= -1e-8 * np.abs(M).max() * n


def test_one_direction_pencil_is_exact():
    """k = 1: the combinations are +-M_1, so the sampled Theorem 5.1 verdict is exact."""
    import numpy as np

    from magsus.inverse.realizability import pencil_test

    ind = pencil_test([np.diag([1.0, -1.0])])
    assert ind.holds and ind.exact and "k = 1: exact" in ind.reason
    semi = pencil_test([np.diag([1.0, 2.0])])
    assert semi.holds is False


def test_verdicts_and_report_follow_the_result_protocol():
    """Verdict: status "holds"/"fails"/"not-applicable" from ``holds`` (ok only for
    "holds"), message = reason; RealizabilityReport: "realizable"/"not-realizable", message
    = reason(); the JSON keeps verdict, reason, bias_linearization_possible, conditions."""
    from magsus.actuators.quadratic import QuadraticActuator

    M = symmetric_radial_bearing(8).M()
    rep = assess(M)
    assert rep.ok and rep.status == "realizable" and rep.status in rep.STATUSES
    assert rep.message == rep.reason() and rep.message.startswith("all forces realizable")
    d = rep.to_dict()
    assert d["ok"] is True and d["verdict"] is True and d["reason"] == rep.reason()
    assert d["bias_linearization_possible"] is True and len(d["conditions"]) == 4
    for v, dv in zip(rep.verdicts, d["conditions"]):
        assert v.status in v.STATUSES and v.message == v.reason and v.ok is (v.holds is True)
        assert dv["holds"] is v.holds and dv["reason"] == v.reason and dv["status"] == v.status
    prop = rep.verdicts[0]  # the bearing's M_j are not diagonal
    assert prop.condition == "Prop 5.3" and prop.holds is None
    assert prop.status == "not-applicable" and not prop.ok
    red, _ = QuadraticActuator(M).without_coils([0, 1, 2, 3, 4, 5])
    bad = assess(red.M)
    assert not bad.ok and bad.status == "not-realizable"
    assert bad.message.startswith("Theorem 5.1 fails") and bad.to_dict()["ok"] is False
    f = bad.first_failure
    assert f.status == "fails" and not f.ok and f.message == f.reason
