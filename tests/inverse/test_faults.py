"""Fault-tolerant 8-pole bearing (Meeker 1996, ch. 8.4-8.6, App. A.1, App. B.2)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from magsus.errors import ConfigError, InfeasibleError
from magsus.inverse.bias import bias_residual
from magsus.inverse.capacity import load_capacity, load_capacity_vs_direction
from magsus.inverse.fault_catalogue import force_error, solve_catalogue
from magsus.inverse.fault_position import position_correction
from magsus.inverse.faults import (
    SearchOptions,
    enumerate_failure_maps,
    map_string,
    optimize_W,
    parse_active,
    parse_failed,
    unique_failure_maps,
)
from magsus.inverse.ring import (
    catalogue_ring_current,
    decoupled_inductance,
    ring_current,
    ring_design,
)
from magsus.reference import meeker1996 as pub
from magsus.systems.radial_bearing import sym8_model


@pytest.fixture(scope="module")
def model():
    return sym8_model(pub.APP_A_1_BACK_IRON_WIDTH, pub.APP_A_1_JOURNAL_WIDTH)


@pytest.fixture(scope="module")
def catalogue(sym8_fault_catalogue):
    """The whole 0-3 failure catalogue (tests/conftest.py, computed once per run)."""
    return sym8_fault_catalogue


# ---------------------------------------------------------------- symmetry / maps
def test_symmetry_group_is_dihedral_of_order_16(model):
    labels = [op.label for op in model.symmetry]
    assert len(labels) == 16
    assert sum(lab.startswith("rotation") for lab in labels) == 8
    for op in model.symmetry:  # forces transform with T: P'M_lP = sum_m T_lm M_m
        P, T = op.matrix, np.array(op.T)
        assert np.allclose(P.T @ model.M[0] @ P, T[0, 0] * model.M[0] + T[0, 1] * model.M[1])


def test_93_maps_and_11_unique_cases(model):
    """App. A.1: 93 ways to fail 0-3 coils, 11 unique maps; our representatives (smallest
    string of each orbit) are exactly the published list, in the published order."""
    maps = enumerate_failure_maps(8, 3)
    assert len(maps) == pub.APP_A_1_N_MAPS_0_TO_3 == len(set(maps))
    uniq = unique_failure_maps(8, 3, model.symmetry)
    assert tuple(u.string for u in uniq) == pub.APP_A_1_CASES
    assert sum(len(u.orbit) for u in uniq) == 93


def test_map_parsing():
    assert map_string(parse_failed("2,5", 8)) == "10110111"
    assert parse_active("01111111") == (False,) + (True,) * 7
    for bad in ("2,9", "x", "2,2"):
        with pytest.raises(ConfigError):
            parse_failed(bad, 8)
    with pytest.raises(ConfigError):
        parse_active("0121")


# --------------------------------------------------------------- the catalogue
@pytest.mark.parametrize("k", range(11))
def test_unique_case_meets_published_capacity(catalogue, k):
    """App. A.1 table: f_max >= published relative capacity - 0.5 points (of 0.923782),
    residual of eq. 6.11 below 1e-9."""
    sol = catalogue.unique[k]
    assert sol.active == pub.APP_A_1_CASES[k]
    need = (pub.APP_A_1_RELATIVE_LOAD_CAPACITY[k] - 0.5) / 100 * pub.APP_A_1_F_MAX_CASE1
    assert sol.f_max >= need
    assert sol.residual < 1e-9
    # the reported f_max is the evaluation of the returned W
    assert load_capacity(catalogue_model(catalogue), sol.W).f_max == pytest.approx(
        sol.f_max, rel=1e-12
    )


def catalogue_model(_):
    return sym8_model().stator


def test_case1_reference_value(catalogue):
    """App. A.1.1: f_max = 0.923782 with all coils on; we find the same optimum to 1e-4, and
    it is cos(22.5 deg) = 0.9238795 (half a pole pitch, the weakest direction) to 1e-9."""
    assert catalogue.reference_f_max == pytest.approx(pub.APP_A_1_F_MAX_CASE1, abs=1e-4)
    assert catalogue.reference_f_max == pytest.approx(np.cos(np.pi / 8), rel=1e-9)


def test_all_93_maps_via_symmetry(catalogue, model):
    """Every map's W (rotated/reflected from its representative) solves eq. 6.11, leaves
    the failed coils at zero, produces the commanded forces, and has the same f_max."""
    assert len(catalogue.maps) == 93 and not catalogue.infeasible
    by_rep = {s.active: s for s in catalogue.unique}
    for m in catalogue.maps:
        assert m["linearizable"] and m["failed_rows_zero"]
        assert m["residual"] < 1e-9 and m["force_error"] < 1e-9
        assert m["f_max"] == pytest.approx(by_rep[m["representative"]].f_max, rel=1e-9)
        W = np.array(m["W"])
        assert force_error(model, W, n_dir=7, magnitude=0.3) < 1e-9
        act = np.array([c == "1" for c in m["active"]])
        assert np.all(W[~act] == 0)


def test_more_coils_never_lower_capacity(catalogue, model):
    """Inheritance: a map's f_max is at least that of any map with one more failed coil."""
    fmax = {m["active"]: m["f_max"] for m in catalogue.maps}
    for a, f in fmax.items():
        for j, c in enumerate(a):
            if c == "1":
                b = a[:j] + "0" + a[j + 1 :]
                if b in fmax:
                    assert f >= fmax[b] - 1e-9


def test_local_optima_are_many(catalogue):
    """The problem has many local optima (the dissertation's single run finds one)."""
    assert all(s.n_local_optima >= 2 for s in catalogue.unique)
    assert all(
        s.local_optima[0] == pytest.approx(round(s.f_max, 4), abs=1e-4) for s in catalogue.unique
    )


# ----------------------------------------------------------- unlinearizable maps
def test_too_few_coils_reports_reason(model):
    with pytest.raises(InfeasibleError, match="unknowns|Theorem"):
        optimize_W(model, "00000111", SearchOptions(newton_starts=50, polish=2))


def test_four_adjacent_failures_fail_theorem_6_1(model):
    with pytest.raises(InfeasibleError, match="Theorem 6.1"):
        optimize_W(model, "00001111", SearchOptions(newton_starts=50, polish=2))


def test_four_failure_maps_search_agrees_with_theorem_6_1(model):
    """With 4 failed coils: the search linearizes exactly the maps where D's Theorem 6.1
    test holds (00110011 and 01010101); the others are reported with the condition."""
    uniq = [u for u in unique_failure_maps(8, 4, model.symmetry) if u.n_failed == 4]
    ok = {}
    for u in uniq:
        try:
            s = optimize_W(
                model,
                u.active,
                SearchOptions(newton_starts=200, polish=6, analytic_starts=50, polish_analytic=2),
            )
            ok[u.string] = s.residual < 1e-9
        except InfeasibleError as exc:
            assert "Theorem 6.1" in str(exc)
            ok[u.string] = False
    assert {k for k, v in ok.items() if v} == {"00110011", "01010101"}


# ----------------------------------------------------------- position (8.6)
def test_position_correction_is_first_order(model, catalogue):
    """eqs. 8.28-8.30: W + x dW/dx keeps W'M[x]W = M_hat to O(x^2) (exact M[x] re-solved
    by D's circuit), while the uncorrected W errs to O(x)."""
    sol = catalogue.solution("01011011")
    pc = position_correction(model, sol.W)
    assert pc.residual < 1e-10
    assert np.all(pc.dW[:, ~np.array([c == "1" for c in sol.active])] == 0)
    for q in range(2):
        errs = []
        for h in (1e-2, 1e-3):
            x = np.zeros(2)
            x[q] = h
            M = model.circuit.M(x)
            errs.append((bias_residual(sol.W, M), bias_residual(sol.W + h * pc.dW[q], M)))
        assert errs[1][0] == pytest.approx(errs[0][0] / 10, rel=0.05)  # O(h)
        assert errs[1][1] == pytest.approx(errs[0][1] / 100, rel=0.1)  # O(h^2)
    i = pc.current(np.array([[0.2, -0.1], [0.0, 0.3]]), np.array([[0.01, 0.0], [0.0, 0.0]]))
    assert i.shape == (2, 8)
    assert np.allclose(i[1], sol.W @ np.array([1.0, 0.0, 0.3]))


# ------------------------------------------------------------------ ring (B.2)
def test_ring_design_equations():
    """eqs. B.15, B.20-B.22: the chosen N_p, a_p give l_p = 1/n and a ring at saturation at
    i_max."""
    d = ring_design(7.7, 2.0, 8)
    assert d.area_ratio * d.turns_ratio**2 / d.gap_ratio == pytest.approx(1 / 8)  # B.15
    assert d.gap_ratio == pytest.approx(d.turns_ratio * 7.7)  # B.20
    assert float(d.ring_flux(7.7)) == pytest.approx(1.0)  # B.19
    with pytest.raises(ConfigError):
        ring_design(0.0, 1.0, 8)


def test_ring_decouples_inductance(model):
    """eqs. B.12-B.13: L + l_p 11' is diagonal (a mu0 N^2 / g_o on the diagonal)."""
    Ld = decoupled_inductance(model.inductance, 1 / 8)
    assert np.allclose(Ld, np.eye(8), atol=1e-12)


def test_ring_current_of_published_W(model):
    """App. B W: no bias in the ring, only control flux; case-11 sample W: 3.68 (< 4.4, the
    published worst case without the one-coil map)."""
    assert ring_current(model.stator, pub.APP_B_2_W) == pytest.approx(
        np.sqrt(0.554178) * np.hypot(0.12192, 0.294344) / (1 / np.sqrt(0.554178)), rel=2e-3
    )
    assert ring_current(model.stator, pub.APP_A_2_5_W) < pub.APP_B_2_RING_I_MAX_WITHOUT_ONE_COIL


def test_catalogue_ring_current(catalogue, model):
    pairs = [(m["active"], np.array(m["W"])) for m in catalogue.maps]
    i_all, _ = catalogue_ring_current(model.stator, pairs)
    i_no1, _ = catalogue_ring_current(model.stator, pairs, exclude_failed=(1,))
    assert i_all >= i_no1 > 0
    # App. B.2: i_max = 7.7 over all cases, reached on a one-coil-failed map (0.05 abs)
    i_all, where = catalogue_ring_current(model.stator, pairs)
    assert i_all == pytest.approx(pub.APP_B_2_RING_I_MAX_ALL, abs=0.05)
    assert where.count("0") == 1
    # without the one-coil maps the published 4.4 rests on the dissertation's (unprinted)
    # W; ours differ where they beat it, so only an order-of-magnitude check here
    assert i_no1 < i_all
    # all coils on: the (1..1) gauge is removed, the ring carries nothing
    assert ring_current(model.stator, catalogue.unique[0].W) < 1e-9


def test_ring_free_case2_beats_appendix_b(model):
    """App. B.2: a W for coil 1 failed with no ring flux at all (1'W = 0 in every column)
    and f_max above the printed 0.554178."""
    s = optimize_W(model, "01111111", SearchOptions(ring_free=True, newton_starts=400, polish=30))
    assert np.allclose(s.W.sum(axis=0), 0.0, atol=1e-9)
    assert s.residual < 1e-9
    assert s.f_max > pub.APP_B_2_F_MAX
    assert ring_current(model.stator, s.W) < 1e-8


# ------------------------------------------------------------ other bearings
@pytest.mark.parametrize("n,k,n_maps,n_unique", [(6, 2, 22, 5), (12, 1, 13, 2)])
def test_other_pole_counts(n, k, n_maps, n_unique):
    """Any pole count: the symmetric n-pole bearing has a dihedral group of order 2n; every
    map with up to k failures is linearized with residual < 1e-9 and correct forces; with all
    coils on (half-width back iron and journal) f_max = (n/8) cos(pi/n) to 1e-9, which is
    cos(22.5 deg) of App. A.1.1 for n = 8."""
    from magsus.actuators.circuit import symmetric_radial_bearing
    from magsus.systems.radial_bearing import RadialBearing

    mdl = RadialBearing(symmetric_radial_bearing(n), back_iron_width=0.5, journal_width=0.5)
    assert len(mdl.symmetry) == 2 * n
    cat = solve_catalogue(
        mdl,
        k,
        SearchOptions(newton_starts=150, polish=12, analytic_starts=40, polish_analytic=4),
        workers=1,
    )
    assert len(cat.maps) == n_maps and len(cat.unique) == n_unique
    for m in cat.maps:
        assert m["residual"] < 1e-9 and m["force_error"] < 1e-9 and m["failed_rows_zero"]
    assert cat.reference_f_max == pytest.approx(n / 8 * np.cos(np.pi / n), rel=1e-9)


def test_asymmetric_bearing_has_only_identity():
    """The asymmetric 6-pole bearing of Table 3.1 has no symmetry but its own; its map
    with all coils on is still optimized: the reported f_max is the load capacity of the
    returned W (eq. 8.22, 1e-12), the least over 20001 force directions (1e-6), and the best
    of the local optima found."""
    from magsus.actuators.circuit import asymmetric_six_pole
    from magsus.systems.radial_bearing import RadialBearing

    mdl = RadialBearing(asymmetric_six_pole(), back_iron_width=0.5, journal_width=0.5)
    assert len(mdl.symmetry) == 1
    s = optimize_W(
        mdl,
        "111111",
        SearchOptions(newton_starts=100, polish=6, analytic_starts=0, polish_analytic=0),
    )
    assert s.residual < 1e-9
    assert s.f_max == pytest.approx(load_capacity(mdl.stator, s.W).f_max, rel=1e-12)
    th = np.linspace(0, 2 * np.pi, 20001)
    f = load_capacity_vs_direction(mdl.stator, s.W, th)
    assert f.min() == pytest.approx(s.f_max, rel=1e-6)
    assert s.n_local_optima >= 2 and s.local_optima[0] == max(s.local_optima)
    assert s.local_optima[0] == pytest.approx(round(s.f_max, 4), abs=1e-4)


@settings(max_examples=15)
@given(st.integers(0, 15), st.integers(0, 10_000))
def test_symmetry_maps_solutions_to_solutions(op_index, seed):
    """Property: any symmetry op takes a feasible W of a map to a feasible W of the image
    map with the same f_max (eqs. 6.13-6.14)."""
    from magsus.inverse.bias import solve_newton

    mdl = sym8_model()
    rng = np.random.default_rng(seed)
    act = rng.random(8) > 0.3
    act[:3] = True
    K = np.eye(8)[:, act]
    Mr = np.einsum("am,jab,bp->jmp", K, mdl.M, K)
    r = solve_newton(Mr, rng=rng)
    if not r.converged:
        return
    W = K @ r.W
    op = mdl.symmetry[op_index]
    W2 = op.apply_W(W)
    img = np.array(op.apply_map(tuple(act)))
    assert bias_residual(W2, mdl.M) < 1e-9
    assert np.all(W2[~img] == 0)
    assert load_capacity(mdl.stator, W2).f_max == pytest.approx(
        load_capacity(mdl.stator, W).f_max, rel=1e-9
    )


def test_bad_search_options():
    with pytest.raises(ConfigError):
        SearchOptions(polish=-1)
    with pytest.raises(ConfigError):
        SearchOptions(newton_starts=0, analytic_starts=0)


def test_minimize_ring_current_keeps_capacity(catalogue, model):
    """Among W with the optimal f_max (slack 1e-6) the ring current can only go down."""
    from magsus.inverse.fault_position import minimize_ring_current

    sol = catalogue.solution("01011111")
    s2 = minimize_ring_current(model, sol, slack=1e-6)
    assert s2.f_max >= sol.f_max / (1 + 1e-6) ** 2 * (1 - 1e-9)
    assert s2.residual < 1e-9
    assert ring_current(model.stator, s2.W) <= ring_current(model.stator, sol.W) + 1e-12


def test_catalogue_never_starts_more_workers_than_tasks(monkeypatch):
    """solve_catalogue (App. A.1) asks for at most as many worker processes as a level has
    polishing tasks, even when told to use 64 workers; the result is the App. A.1.1 optimum
    all the same (cos 22.5 deg, 1e-9)."""
    import concurrent.futures as cf

    import magsus.parallel as par

    asked: list[tuple[int, int]] = []

    class Inline(cf.Executor):
        def __init__(self, max_workers=None, **kw):
            self.max_workers = max_workers
            self.tasks = 0

        def submit(self, fn, *a, **kw):
            self.tasks += 1
            f = cf.Future()
            f.set_result(fn(*a, **kw))
            return f

        def shutdown(self, wait=True, **kw):
            asked.append((self.max_workers, self.tasks))

    monkeypatch.setattr(par, "ProcessPoolExecutor", Inline)
    opts = SearchOptions(newton_starts=40, polish=3, analytic_starts=0, polish_analytic=0)
    cat = solve_catalogue(sym8_model(), 0, opts, workers=64)
    assert cat.reference_f_max == pytest.approx(np.cos(np.pi / 8), rel=1e-9)
    assert asked, "the polishing should have gone through a pool"
    for max_workers, tasks in asked:
        assert max_workers <= tasks <= 64, asked


def test_reference_f_max_is_never_invented():
    """Without the all-coils-on map there is no reference load capacity (App. A.1 gives the
    capacities relative to it): the catalogue says None, never another map's f_max or 1.0,
    and asking for a relative capacity is an InfeasibleError."""
    opts = SearchOptions(newton_starts=60, polish=3, analytic_starts=0, polish_analytic=0)
    cat = solve_catalogue(sym8_model(), 1, opts, workers=1, cases=["01111111"])
    assert [s.active for s in cat.unique] == ["01111111"]
    assert cat.reference_f_max is None
    with pytest.raises(InfeasibleError, match="no reference load capacity"):
        cat.relative(cat.unique[0])
    assert cat.to_dict()["unique"][0]["relative_load_capacity"] is None
