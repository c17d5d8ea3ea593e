"""Dipole (Lorentz-force) actuator, Meeker (1996) eqs. 4.1-4.16, on synthetic fields."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from magsus.actuators.dipole import DipoleActuator
from magsus.errors import ConfigError


def field_model(seed, n):
    """Per coil: b_c(x) = b0 + G x + H[x, x]/2 with G, H symmetric (curl-free)."""
    rng = np.random.default_rng(seed)
    b0 = rng.standard_normal((n, 3))
    G = rng.standard_normal((n, 3, 3))
    G = G + np.swapaxes(G, 1, 2)
    H = rng.standard_normal((n, 3, 3, 3))
    H = (
        sum(
            np.transpose(H, p)
            for p in [
                (0, 1, 2, 3),
                (0, 2, 1, 3),
                (0, 3, 2, 1),
                (0, 1, 3, 2),
                (0, 2, 3, 1),
                (0, 3, 1, 2),
            ]
        )
        / 6
    )

    def tensors(x):
        B = b0 + np.einsum("cij,j->ci", G, x) + 0.5 * np.einsum("cijk,j,k->ci", H, x, x)
        grad = G + np.einsum("cijk,k->cij", H, x)
        return B, grad, H

    return tensors


@given(st.integers(0, 10_000), st.integers(2, 7))
def test_forces_torques_and_quadratic_form(seed, n):
    tensors = field_model(seed, n)
    B, grad, hess = tensors(np.zeros(3))
    act = DipoleActuator.from_tensors(B, grad, moment=0.016, hess=hess)
    rng = np.random.default_rng(seed + 1)
    i = rng.standard_normal(n)
    m = rng.standard_normal(3)
    # eq. 4.1: f = grad(m . b), by central differences of the field model
    h = 1e-6
    fd = [
        (m @ (tensors(h * e)[0].T @ i) - m @ (tensors(-h * e)[0].T @ i)) / (2 * h)
        for e in np.eye(3)
    ]
    np.testing.assert_allclose(act.force_on(m, i), fd, rtol=1e-7, atol=1e-9)
    # eq. 4.2: no torque on an aligned seed
    ma = act.aligned_moment(i)
    np.testing.assert_allclose(act.torque_on(ma, i), 0, atol=1e-12 * np.abs(ma).max())
    assert np.linalg.norm(ma) == pytest.approx(0.016)
    # eqs. 4.12-4.16: the aligned force equals iota'M_j iota with i = iota|B iota|/gamma
    iota = rng.standard_normal(n)
    i_phys = act.physical_current(iota)
    np.testing.assert_allclose(
        act.aligned_force(i_phys), act.quadratic().force(iota), rtol=1e-9, atol=1e-12
    )
    np.testing.assert_allclose(act.transformed_current(i_phys), iota, rtol=1e-12)
    # eq. 6.29 form: G[q] iota = [B iota; f] for q = B iota
    q = act.field(iota)
    np.testing.assert_allclose(
        act.G_of_q(q) @ iota,
        np.concatenate([q, act.quadratic().force(iota)]),
        rtol=1e-10,
        atol=1e-12,
    )


def test_position_derivative_of_M():
    tensors = field_model(3, 4)
    act0 = DipoleActuator.from_tensors(*tensors(np.zeros(3))[:2], hess=tensors(np.zeros(3))[2])
    dM = act0.dM()
    h = 1e-6
    for q in range(3):
        e = np.zeros(3)
        e[q] = h
        Mp = DipoleActuator.from_tensors(*tensors(e)[:2]).M
        Mm = DipoleActuator.from_tensors(*tensors(-e)[:2]).M
        np.testing.assert_allclose(dM[q], (Mp - Mm) / (2 * h), atol=1e-7)


def test_bad_shapes():
    with pytest.raises(ConfigError, match="shape"):
        DipoleActuator(np.zeros((2, 3)), np.zeros((3, 3, 3)))
    with pytest.raises(ConfigError, match="moment"):
        DipoleActuator(np.ones((3, 2)), np.zeros((3, 3, 2)), moment=0.0)
    with pytest.raises(ConfigError, match="second field derivatives"):
        DipoleActuator(np.ones((3, 2)), np.zeros((3, 3, 2))).dM()


def test_field_engine_adaptor():
    """With magsus.fields: the force on an aligned seed matches grad(m . b) of the engine."""
    fields = pytest.importorskip("magsus.fields")
    geometry = pytest.importorskip("magsus.geometry")
    coils = [
        geometry.Coil(0.05, 0.1, 0.05, position=(0.3, 0, 0), axis=(1, 0, 0)),
        geometry.Coil(0.05, 0.1, 0.05, position=(0, 0.3, 0.05), axis=(0, 1, 0)),
        geometry.Coil(0.05, 0.1, 0.05, position=(0, 0, -0.3), axis=(0, 0, 1)),
    ]
    p = np.array([0.01, -0.02, 0.015])
    act = DipoleActuator.from_field_engine(coils, p, moment=0.016)
    i = np.array([1000.0, -500.0, 800.0])
    m = act.aligned_moment(i)
    h = 1e-5
    fd = []
    for e in np.eye(3):
        bp = fields.field_tensors(coils, (p + h * e)[None]).B[:, 0].T @ i
        bm = fields.field_tensors(coils, (p - h * e)[None]).B[:, 0].T @ i
        fd.append(m @ (bp - bm) / (2 * h))
    np.testing.assert_allclose(act.force_on(m, i), fd, rtol=1e-6)


@given(st.integers(0, 10_000), st.integers(2, 7), st.integers(1, 5))
def test_vectorized_functions_match_actuator(seed, n, K):
    """The module functions (the one implementation, vectorized over positions) give, row by
    row, what the one-position DipoleActuator gives (eqs. 4.5, 4.8, 4.11-4.15), to 1e-12."""
    from magsus.actuators import dipole as dip

    rng = np.random.default_rng(seed)
    acts, Bs, Ds = [], [], []
    for k in range(K):
        B, grad, _ = field_model(seed + k, n)(rng.standard_normal(3) * 0.1)
        a = DipoleActuator.from_tensors(B, grad, moment=0.016)
        acts.append(a)
        Bs.append(a.B)
        Ds.append(a.D)
    B, D = np.array(Bs), np.array(Ds)
    i = rng.standard_normal((K, n))
    m = rng.standard_normal((K, 3))
    M = dip.dipole_M(B, D)
    F = dip.aligned_force(B, D, 0.016, i)
    f_m = dip.force_on(D, m, i)
    ph = dip.physical_current(i, B, 0.016)
    for k, a in enumerate(acts):
        np.testing.assert_allclose(M[k], a.M, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(F[k], a.aligned_force(i[k]), rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(f_m[k], a.force_on(m[k], i[k]), rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(ph[k], a.physical_current(i[k]), rtol=1e-12)
        np.testing.assert_allclose(dip.force_rows(D, m)[k] @ i[k], f_m[k], rtol=1e-12, atol=1e-14)


def test_zero_field_orientation_is_an_error():
    from magsus.actuators import dipole as dip

    B = np.zeros((2, 3, 4))
    with pytest.raises(ConfigError, match="zero field"):
        dip.aligned_moment(B, np.ones((2, 4)), 0.016)
