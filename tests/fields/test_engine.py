"""Tests of the coil field engine (magsus.fields).

Accuracy statements tested here (relative to the largest entry of each tensor):

* on the axis, B from both methods equals the closed-form thick-solenoid field to 1e-11;
* the exterior harmonic series and the magpylib sheet quadrature agree to 1e-12 (B),
  1e-9 (gradient) and 1e-9 (second gradient) wherever both apply; in the bore the interior
  series agrees with the quadrature to 1e-12 (B), 1e-9 (gradient), 1e-8 (second gradient,
  limited there by the finite differences of a nearly uniform field);
* the near-field quadrature equals a brute-force magpylib ``circle_field`` loop quadrature to
  1e-12;
* gradients are symmetric and traceless and second gradients fully symmetric and traceless to
  1e-9 for random coils and random points outside the winding (at least 5 % of the coil's
  bounding radius away from it);
* the Richardson error estimate of the direct method bounds its actual error;
* on an oblique coil "auto" equals an independent magpylib loop sum near and far (B 1e-9,
  gradient 1e-5 of central differences of that sum), and the forced quadrature across the
  shell where it switches methods;
* scaling every length by s scales B, grad and hess by 1/s, 1/s^2 and 1/s^3, and a common
  translation of coil and point changes nothing (1e-7).
"""

import math

import magpylib as magpy
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from magpylib.func import circle_field

from magsus import fields as F
from magsus.constants import MU0
from magsus.errors import ConfigError
from magsus.fields import axial as F_axial
from magsus.fields import base as F_base
from magsus.geometry import Coil, planar_array


def _rel(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


COIL = Coil(
    0.173,
    0.386,
    0.493,
    position=(0.1, -0.2, 0.3),
    axis=_unit((0.3, -0.2, 1.0)),
    ampere_turns_max=1.6e6,
)


def _random_directions(n, seed):
    d = np.random.default_rng(seed).normal(size=(n, 3))
    return d / np.linalg.norm(d, axis=1)[:, None]


# ------------------------------------------------------------------------- closed form
@pytest.mark.parametrize("method", ["quadrature", "exterior", "auto"])
def test_on_axis_field_matches_closed_form(method):
    """B_z on the axis = mu0 J/2 [(s+L/2) ln(...) - (s-L/2) ln(...)] (thick solenoid)."""
    s = np.array([-3.0, -1.2, -0.7, 0.6, 0.9, 1.5, 4.0])
    if method != "exterior":
        s = np.concatenate((s, [-0.2, 0.0, 0.05, 0.12, 0.3]))  # also inside the bore
    ax = np.asarray(COIL.axis)
    pts = np.asarray(COIL.position) + s[:, None] * ax
    ft = F.field_tensors(COIL, pts, method=method)
    exact = F.on_axis_field(COIL, s)
    along = ft.B[0] @ ax
    np.testing.assert_allclose(along, exact, rtol=1e-11, atol=0)
    # no transverse component on the axis
    assert np.max(np.linalg.norm(ft.B[0] - along[:, None] * ax, axis=1)) < 1e-12 * np.max(
        np.abs(exact)
    )


def test_on_axis_gradient_matches_closed_form_derivative():
    """dB_s/ds on the axis against a fine Richardson difference of the closed form."""
    s = np.array([-1.5, -0.8, 0.0, 0.15, 0.9, 2.0])
    ax = np.asarray(COIL.axis)
    pts = np.asarray(COIL.position) + s[:, None] * ax
    ft = F.field_tensors(COIL, pts)
    dbds = np.einsum("pij,i,j->p", ft.grad[0], ax, ax)
    h = 1e-3
    d1 = (F.on_axis_field(COIL, s + h) - F.on_axis_field(COIL, s - h)) / (2 * h)
    d2 = (F.on_axis_field(COIL, s + h / 2) - F.on_axis_field(COIL, s - h / 2)) / h
    ref = (4 * d2 - d1) / 3
    np.testing.assert_allclose(dbds, ref, rtol=1e-7, atol=1e-9 * np.max(np.abs(ref)))


# -------------------------------------------------------------- method cross-checks
@pytest.mark.parametrize("radius", [1.6, 2.0, 3.0, 5.0])
def test_harmonic_series_agrees_with_magpylib_quadrature(radius):
    pts = np.asarray(COIL.position) + _random_directions(60, 1) * radius * COIL.bounding_radius
    a = F.field_tensors(COIL, pts, method="quadrature")
    b = F.field_tensors(COIL, pts, method="exterior")
    assert b.harmonic.all() and not a.harmonic.any()
    assert _rel(a.B, b.B) < 1e-12
    assert _rel(a.grad, b.grad) < 1e-9
    assert _rel(a.hess, b.hess) < 1e-9


def test_interior_series_agrees_with_magpylib_quadrature_in_the_bore():
    """Bore points (|x - centre| <= 0.75 inner radius) use the interior zonal series."""
    rng = np.random.default_rng(4)
    d = _random_directions(30, 5) * rng.uniform(0.1, 0.75, 30)[:, None] * COIL.inner_radius
    pts = np.asarray(COIL.position) + d
    a = F.field_tensors(COIL, pts, method="quadrature")
    b = F.field_tensors(COIL, pts)
    assert b.harmonic.all()
    assert _rel(a.B, b.B) < 1e-12
    assert _rel(a.grad, b.grad) < 1e-9
    assert _rel(a.hess, b.hess) < 1e-8  # FD of the nearly uniform bore field: ~1e-9
    H = b.hess[0]
    assert np.max(np.abs(np.einsum("pijj->pi", H))) < 1e-13 * np.max(np.abs(H))


def test_direct_error_estimate_bounds_actual_error():
    """The Richardson estimate (difference of the last two extrapolants) is an upper bound."""
    pts = (
        np.asarray(COIL.position)
        + _random_directions(40, 2) * np.linspace(1.6, 4.0, 40)[:, None] * COIL.bounding_radius
    )
    a = F.field_tensors(COIL, pts, method="quadrature")
    b = F.field_tensors(COIL, pts, method="exterior")
    gerr = np.max(np.abs(a.grad - b.grad), axis=(2, 3))
    herr = np.max(np.abs(a.hess - b.hess), axis=(2, 3, 4))
    gscale = np.max(np.abs(b.grad), axis=(2, 3))
    hscale = np.max(np.abs(b.hess), axis=(2, 3, 4))
    # actual error <= estimate
    assert np.all(gerr <= a.grad_error)
    assert np.all(herr <= a.hess_error)
    # and the estimate is informative: it certifies >= 6 significant digits
    assert np.all(a.grad_error < 1e-6 * gscale)
    assert np.all(a.hess_error < 1e-6 * hscale)
    assert np.all(b.grad_error < 1e-12 * gscale)


def _loop_reference(coil, pts, n=64):
    """Brute force: n x n Gauss-Legendre loops (magpylib circle_field) over the winding."""
    x, w = np.polynomial.legendre.leggauss(n)
    ri, ro, hgt = coil.inner_radius, coil.outer_radius, coil.height
    a = 0.5 * (ri + ro) + 0.5 * (ro - ri) * x
    z = 0.5 * hgt * x
    A, Z = np.meshgrid(a, z, indexing="ij")
    W = np.outer(0.5 * (ro - ri) * w, 0.5 * hgt * w) / ((ro - ri) * hgt)  # per ampere-turn
    R = F_base.coil_frame(coil)
    loc = (np.asarray(pts) - np.asarray(coil.position)) @ R
    out = np.zeros((len(loc), 3))
    for aa, zz, ww in zip(A.ravel(), Z.ravel(), W.ravel()):
        out += circle_field("B", loc, 2 * aa, ww, positions=(0, 0, zz))
    # magpylib's circle_field uses its own mu_0 (CODATA 2022, 1.3e-10 relative below
    # 4 pi 1e-7); magsus uses the classical MU0 = 4 pi 1e-7 of the seeds
    return (out @ R.T) * (MU0 / magpy.mu_0)


def test_sheet_quadrature_matches_brute_force_loops():
    c = Coil(0.173, 0.386, 0.493, position=(0, 0, 0), axis=(0, 0, 1))
    pts = np.array(
        [
            [0.0, 0.0, 0.0],
            [0.08, 0.03, -0.1],
            [0.45, 0.0, 0.1],
            [0.3, 0.2, 0.4],
            [0.5, -0.2, -0.35],
            [0.12, 0.0, 0.3],
        ]
    )
    ft = F.field_tensors(c, pts, method="quadrature")
    assert _rel(ft.B[0], _loop_reference(c, pts)) < 1e-12


# --------------------------------------------------------------- invariants (hypothesis)
@st.composite
def coil_and_points(draw):
    ri = draw(st.floats(0.02, 0.5))
    ro = ri + draw(st.floats(0.01, 0.5))
    hgt = draw(st.floats(0.01, 1.0))
    pos = [draw(st.floats(-1, 1)) for _ in range(3)]
    ax = [draw(st.floats(-1, 1)) for _ in range(3)]
    if np.linalg.norm(ax) < 0.1:
        ax = [0.0, 0.0, 1.0]
    coil = Coil(ri, ro, hgt, position=pos, axis=ax)
    L = coil.bounding_radius
    seed = draw(st.integers(0, 2**31 - 1))
    rng = np.random.default_rng(seed)
    # points in local cylindrical coordinates within 4 L of the centre, at least 0.05 L
    # from the winding
    n = 12
    rho = rng.uniform(0, 4 * L, 4 * n)
    z = rng.uniform(-4 * L, 4 * L, 4 * n)
    dr = np.maximum(np.maximum(ri - rho, rho - ro), 0)
    dz = np.maximum(np.abs(z) - hgt / 2, 0)
    ok = np.hypot(dr, dz) >= 0.05 * L
    rho, z = rho[ok][:n], z[ok][:n]
    phi = rng.uniform(0, 2 * np.pi, rho.size)
    R = F_base.coil_frame(coil)
    loc = np.column_stack((rho * np.cos(phi), rho * np.sin(phi), z))
    return coil, np.asarray(coil.position) + loc @ R.T


@given(coil_and_points())
def test_gradient_and_second_gradient_are_curl_and_divergence_free(cp):
    coil, pts = cp
    if len(pts) == 0:
        return
    ft = F.field_tensors(coil, pts)
    G, H = ft.grad[0], ft.hess[0]
    gs = np.max(np.abs(G), axis=(1, 2))[:, None, None]
    hs = np.max(np.abs(H), axis=(1, 2, 3))[:, None, None, None]
    assert np.all(np.abs(G - G.transpose(0, 2, 1)) <= 1e-9 * gs)  # curl B = 0
    assert np.all(np.abs(np.trace(G, axis1=1, axis2=2)) <= 1e-9 * gs[:, 0, 0])  # div B = 0
    for perm in [(0, 2, 1, 3), (0, 1, 3, 2), (0, 3, 2, 1)]:  # full symmetry
        assert np.all(np.abs(H - H.transpose(perm)) <= 1e-9 * hs)
    assert np.all(np.abs(np.einsum("pijj->pi", H)) <= 1e-9 * hs[:, :, 0, 0])  # traceless


@given(st.floats(-3, 3), st.floats(0.1, 10.0))
def test_linear_scaling_with_current(scale, at):
    c = Coil(0.1, 0.3, 0.2, position=(0.5, 0, -1), axis=(0, 0, -1), ampere_turns_max=at)
    c2 = Coil(0.1, 0.3, 0.2, position=(0.5, 0, -1), axis=(0, 0, -1), ampere_turns_max=at * scale)
    k1 = F.coil_coefficients(c)
    k2 = F.coil_coefficients(c2)
    for name in F.FIELD_NAMES:
        np.testing.assert_allclose(k2[name], scale * k1[name], rtol=1e-12, atol=1e-300)


def test_reversed_axis_reverses_field():
    a = Coil(0.1, 0.3, 0.2, position=(0.2, 0.1, -0.5), axis=(0.1, 0.2, 1.0))
    b = Coil(0.1, 0.3, 0.2, position=(0.2, 0.1, -0.5), axis=(-0.1, -0.2, -1.0))
    pts = np.array([[0.0, 0.0, 0.0], [0.3, -0.2, 0.1], [0.25, 0.1, -0.5]])
    fa, fb = F.field_tensors(a, pts), F.field_tensors(b, pts)
    np.testing.assert_allclose(fb.B, -fa.B, atol=1e-15 * np.max(np.abs(fa.B)))
    np.testing.assert_allclose(fb.hess, -fa.hess, atol=1e-12 * np.max(np.abs(fa.hess)))


def test_rotation_equivariance():
    """Rotating coil and points together rotates B, grad and hess."""
    th = 0.7
    Q = np.array([[math.cos(th), -math.sin(th), 0], [math.sin(th), math.cos(th), 0], [0, 0, 1]])
    a = Coil(0.15, 0.3, 0.25, position=(0.6, 0.0, -0.9), axis=(0.2, 0.0, 1.0))
    b = Coil(0.15, 0.3, 0.25, position=Q @ [0.6, 0.0, -0.9], axis=Q @ [0.2, 0.0, 1.0])
    pts = np.array([[0.0, 0.0, 0.0], [0.1, 0.2, -0.1]])
    fa, fb = F.field_tensors(a, pts), F.field_tensors(b, pts @ Q.T)
    np.testing.assert_allclose(fb.B[0], fa.B[0] @ Q.T, atol=1e-13 * np.abs(fa.B).max())
    Gr = np.einsum("ia,pab,jb->pij", Q, fa.grad[0], Q)
    np.testing.assert_allclose(fb.grad[0], Gr, atol=1e-12 * np.abs(Gr).max())
    Hr = np.einsum("ia,jb,kc,pabc->pijk", Q, Q, Q, fa.hess[0])
    np.testing.assert_allclose(fb.hess[0], Hr, atol=1e-11 * np.abs(Hr).max())


@settings(max_examples=12)
@given(st.integers(0, 2**31 - 1), st.floats(-3, 3))
def test_field_tensors_scale_and_translation(seed, ls):
    """Biot-Savart per ampere-turn: scaling every length by s gives B/s, grad/s^2,
    hess/s^3; translating coil and point together changes nothing. 1e-7 relative to each
    tensor's largest entry (the engine's stated accuracy is 1e-9 for gradients)."""
    rng = np.random.default_rng(seed)
    ri = rng.uniform(0.02, 0.5)
    ro = ri + rng.uniform(0.01, 0.5)
    h = rng.uniform(0.01, 1.0)
    ax = rng.standard_normal(3)
    pos = rng.uniform(-1, 1, 3)
    L = np.hypot(ro, h / 2)
    d = rng.standard_normal(3)
    p = pos + d / np.linalg.norm(d) * L * rng.uniform(0.3, 3.0)
    rel = p - pos
    u = rel @ (ax / np.linalg.norm(ax))
    rho = np.linalg.norm(rel - u * ax / np.linalg.norm(ax))
    assume(not (ri * 0.98 <= rho <= ro * 1.02 and abs(u) <= 0.51 * h))  # outside winding
    s = 10.0**ls
    t = rng.uniform(-5, 5, 3)
    a = F.field_tensors(Coil(ri, ro, h, tuple(pos), tuple(ax)), p)
    b = F.field_tensors(Coil(s * ri, s * ro, s * h, tuple(s * pos), tuple(ax)), s * p)
    c = F.field_tensors(Coil(ri, ro, h, tuple(pos + t), tuple(ax)), p + t)
    for x, y, z, pw in (
        (a.B, b.B, c.B, 1),
        (a.grad, b.grad, c.grad, 2),
        (a.hess, b.hess, c.hess, 3),
    ):
        sc = np.abs(x).max()
        assert np.abs(y * s**pw - x).max() <= 1e-7 * sc
        assert np.abs(z - x).max() <= 1e-7 * sc


# ----------------------------------------------------------------------- superposition
def test_superposition_over_an_array_and_field_map():
    arr = planar_array(6, 0.386, 0.173, 0.493, 0.822, 1535.87e4, -0.9144)
    rng = np.random.default_rng(3)
    pts = rng.uniform(-0.3, 0.3, size=(50, 3))
    pts[:3] = [[0.8, 0.0, -0.5], [0.0, 0.0, -0.6], [0.4, 0.4, -0.4]]  # some near coils
    ft = F.field_tensors(arr, pts)
    for i, c in enumerate(arr):
        one = F.field_tensors(c, pts)
        np.testing.assert_allclose(ft.B[i], one.B[0], rtol=1e-12, atol=1e-13 * np.abs(ft.B).max())
        np.testing.assert_allclose(
            ft.grad[i], one.grad[0], rtol=1e-9, atol=1e-12 * np.abs(ft.grad).max()
        )
    cur = rng.uniform(-1, 1, len(arr)) * arr.ampere_turns_max
    fm = F.field_map(arr, pts, cur)
    np.testing.assert_allclose(fm.B, np.einsum("c,cpi->pi", cur, ft.B), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(
        fm.grad,
        np.einsum("c,cpij->pij", cur, ft.grad),
        rtol=1e-9,
        atol=1e-12 * np.abs(fm.grad).max(),
    )
    # superposition of two coils equals the field of one coil built from both windings
    # (a thick coil = inner part + outer part, current density equal)
    whole = Coil.from_current_density(0.1, 0.3, 0.2, 1.0, position=(0.3, 0, -1))
    inner = Coil.from_current_density(0.1, 0.17, 0.2, 1.0, position=(0.3, 0, -1))
    outer = Coil.from_current_density(0.17, 0.3, 0.2, 1.0, position=(0.3, 0, -1))
    kw, ki, ko = (F.coil_coefficients(c) for c in (whole, inner, outer))
    for name in F.FIELD_NAMES:
        np.testing.assert_allclose(
            kw[name], ki[name] + ko[name], rtol=1e-11, atol=1e-13 * abs(kw["Bz"][0])
        )


def test_field_map_defaults_to_maximum_current_and_has_to_dict():
    arr = planar_array(5, 0.386, 0.173, 0.493, 0.7, 1535.87e4, -0.9144)
    fm = F.field_map(arr, [[0, 0, 0]])
    k = F.coil_coefficients(arr)
    assert fm.B[0, 0] == pytest.approx(np.sum(k["Bx"]), abs=1e-15)
    assert fm.grad[0, 0, 2] == pytest.approx(np.sum(k["Bxz"]), abs=1e-15)
    assert set(fm.to_dict()) == {"points", "currents", "B", "grad"}
    assert set(F.field_tensors(arr, [0, 0, 0]).to_dict()) >= {"B", "grad", "hess"}


# ---------------------------------------------------------------------------- bad input
def test_bad_points_and_options_raise_clear_messages():
    with pytest.raises(ConfigError, match=r"points must have shape \(3,\) or \(n, 3\)"):
        F.field_tensors(COIL, [[1.0, 2.0]])
    with pytest.raises(ConfigError, match="points must be finite"):
        F.field_tensors(COIL, [0.0, np.inf, 0.0])
    with pytest.raises(ConfigError, match="method must be 'auto', 'exterior', 'axial', 'ends' or"):
        F.field_tensors(COIL, [0.0, 0.0, 0.0], method="fast")
    with pytest.raises(ConfigError, match="exterior method needs points outside the sphere"):
        F.field_tensors(COIL, COIL.position, method="exterior")
    with pytest.raises(ConfigError, match=r"currents must have one value per coil \(1\)"):
        F.field_map(COIL, [[0.0, 0.0, 0.0]], currents=[1.0, 2.0])
    with pytest.raises(ConfigError, match="point must be a single point"):
        F.coil_coefficients(COIL, [[0, 0, 0], [1, 1, 1]])
    with pytest.raises(ConfigError, match="1 point.* lie inside or on the winding of coil 1"):
        F.field_tensors(Coil(0.1, 0.2, 0.3), [[0.15, 0.0, 0.0], [1.0, 1.0, 1.0]])
    with pytest.raises(ConfigError, match="inside or on the winding of coil 2"):
        F.field_map(
            [Coil(0.1, 0.2, 0.3), Coil(0.1, 0.2, 0.3, position=(1, 0, 0))], [[1.2, 0.0, 0.15]]
        )
    with pytest.raises(ConfigError, match="at least one coil"):
        F.field_tensors([], [0, 0, 0])


# ------------------------------------------------- independent loop sums and method switch
def _loop_field(coil, pts, nsub=8, nq=6):
    """Independent B per ampere-turn: composite Gauss-Legendre sum of circular loops over
    the winding cross-section with magpylib's vectorised loop kernel (current_circle_Hfield),
    in the coil's local cylinder coordinates; magsus's MU0 (4 pi 1e-7)."""
    from magpylib.core import current_circle_Hfield

    def rule(lo, hi):
        x, w = np.polynomial.legendre.leggauss(nq)
        e = np.linspace(lo, hi, nsub + 1)
        return (
            np.concatenate([0.5 * (a + b) + 0.5 * (b - a) * x for a, b in zip(e, e[1:])]),
            np.concatenate([0.5 * (b - a) * w for a, b in zip(e, e[1:])]),
        )

    ri, ro, h = coil.inner_radius, coil.outer_radius, coil.height
    rr, wr = rule(ri, ro)
    zz, wz = rule(-h / 2, h / 2)
    R0, Z0 = (a.ravel() for a in np.meshgrid(rr, zz, indexing="ij"))
    W = np.outer(wr, wz).ravel() / ((ro - ri) * h)
    ax = np.asarray(coil.axis)
    e1 = np.cross(ax, [1.0, 0, 0] if abs(ax[0]) < 0.9 else [0, 1.0, 0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(ax, e1)
    d = np.asarray(pts) - np.asarray(coil.position)
    u1, u2, u3 = d @ e1, d @ e2, d @ ax
    rho = np.hypot(u1, u2)
    m, L = len(d), R0.size
    H = current_circle_Hfield(
        np.tile(R0, m), np.repeat(rho, L), np.repeat(u3, L) - np.tile(Z0, m), np.tile(W, m)
    ).reshape(3, m, L)
    Hr, Hz = H[0].sum(axis=1), H[2].sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        c, s = np.where(rho > 0, u1 / rho, 0.0), np.where(rho > 0, u2 / rho, 0.0)
    return MU0 * (Hr[:, None] * (c[:, None] * e1 + s[:, None] * e2) + Hz[:, None] * ax)


def test_auto_engine_matches_independent_loop_sum_near_and_far():
    """F.field_tensors(method="auto") vs an independent magpylib loop quadrature (48 x 48
    loops) on an oblique MSS-size coil: on the axis, in the bore, 6 mm from the inner, outer
    and face surfaces, at a winding corner, and far away.  B to 1e-9 rel (observed 2e-16
    far, <= 2e-10 next to the winding: the loop sum's own quadrature limit), the gradient
    against central differences of the loop sum (h = 20 um) to 1e-5 of its norm (observed
    <= 5e-7)."""
    coil = Coil(0.1605, 0.2055, 0.0372, (0.01, -0.02, 0.25), (0.1, 0.2, -1.0), 1.0)
    ax = np.asarray(coil.axis)
    e1 = np.cross(ax, [1.0, 0, 0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(ax, e1)

    def at(rho, z, phi=0.3):
        return np.asarray(coil.position) + z * ax + rho * (np.cos(phi) * e1 + np.sin(phi) * e2)

    P = np.array(
        [
            at(0, 0.12),
            at(0.12, 0.01),
            at(0.1545, 0.0),
            at(0.2115, 0.0),
            at(0.18, 0.0246),
            at(0.212, 0.026),
            at(0.3, 0.2),
            at(2.0, 1.5),
        ]
    )
    ft = F.field_tensors(coil, P, method="auto")
    Bref = _loop_field(coil, P)
    eb = np.linalg.norm(ft.B[0] - Bref, axis=1) / np.linalg.norm(Bref, axis=1)
    assert eb.max() < 1e-9
    h = 2e-5
    G = np.stack(
        [
            (_loop_field(coil, P + h * e) - _loop_field(coil, P - h * e)) / (2 * h)
            for e in np.eye(3)
        ],
        axis=-1,
    )
    eg = np.linalg.norm(ft.grad[0] - G, axis=(1, 2)) / np.linalg.norm(G, axis=(1, 2))
    assert eg.max() < 1e-5


def test_methods_agree_across_the_switching_shell_and_hessian_is_the_gradient_slope():
    """Around |x - c| = 1.5 x bounding radius (harmonic <-> axial/direct switch of "auto")
    and inside the helmet: auto equals the forced direct quadrature (B 1e-12 rel, gradient
    1e-12 and second gradient 1e-10 of their largest norm; observed 6e-15 / 4e-14 / 4e-12);
    the second gradient equals central differences of the gradient (1e-6, observed 8e-8)."""
    coil = Coil(0.1605, 0.2055, 0.0372, (0.0, 0.0, 0.25), (0.0, 0.0, -1.0), 1.0)
    rng = np.random.default_rng(2)
    c = np.asarray(coil.position)
    rb = np.hypot(coil.outer_radius, coil.height / 2)
    d = rng.normal(size=(16, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    P = np.vstack(
        [
            c + d * (1.5 * rb * (1 + rng.uniform(-0.02, 0.02, 16)))[:, None],
            c + rng.uniform(-0.12, 0.12, (16, 3)) * [1, 1, 0.5],
        ]
    )
    a = F.field_tensors(coil, P, method="auto")
    b = F.field_tensors(coil, P, method="quadrature")
    assert np.max(np.linalg.norm(a.B[0] - b.B[0], axis=1) / np.linalg.norm(b.B[0], axis=1)) < 1e-12
    assert np.abs(a.grad - b.grad).max() < 1e-12 * np.linalg.norm(b.grad[0], axis=(1, 2)).max()
    hn = np.linalg.norm(b.hess[0].reshape(len(P), -1), axis=1)
    assert np.abs(a.hess - b.hess).max() < 1e-10 * hn.max()
    h = 1e-5
    H = np.stack(
        [
            (
                F.field_tensors(coil, P + h * e, order=1).grad[0]
                - F.field_tensors(coil, P - h * e, order=1).grad[0]
            )
            / (2 * h)
            for e in np.eye(3)
        ],
        axis=-1,
    )
    hd = np.linalg.norm((H - a.hess[0]).reshape(len(P), -1), axis=1)
    assert np.max(hd / hn) < 1e-6


# ---------------------------------------------------------- order keyword and methods
def _local_points(coil, rho_z):
    """Global points from coil-frame (rho, z) pairs (azimuth 0.7 rad), m."""
    rz = np.asarray(rho_z, dtype=float)
    loc = np.column_stack((rz[:, 0] * math.cos(0.7), rz[:, 0] * math.sin(0.7), rz[:, 1]))
    return np.asarray(coil.position) + loc @ F_base.coil_frame(coil).T


def test_order_keyword_skips_higher_derivatives_on_every_method():
    # bore / above the face (axial), beside the coil (ends), far (exterior), at the corner
    # of the winding (direct)
    pts = _local_points(
        COIL,
        [
            [0.0, 0.0],
            [0.1, 0.2],
            [0.05, 0.45],
            [0.55, 0.0],
            [0.6, 0.1],
            [0.9, 0.5],
            [0.0, -1.2],
            [0.40, 0.26],
            [0.15, 0.26],
        ],
    )
    full = F.field_tensors(COIL, pts)
    assert set(full.method[0]) == {"axial", "ends", "exterior", "quadrature"}
    assert full.order == 2 and full.hess.shape == (1, len(pts), 3, 3, 3)
    assert np.array_equal(full.harmonic, full.method != "quadrature")
    for order in (0, 1):
        ft = F.field_tensors(COIL, pts, order=order)
        assert ft.order == order and ft.hess is None and ft.hess_error is None
        assert np.array_equal(ft.method, full.method)
        np.testing.assert_allclose(ft.B, full.B, rtol=0, atol=1e-14 * np.abs(full.B).max())
        if order == 0:
            assert ft.grad is None and ft.grad_error is None
        else:
            np.testing.assert_allclose(
                ft.grad, full.grad, rtol=0, atol=1e-12 * np.abs(full.grad).max()
            )
        d = ft.to_dict()
        assert d["hess"] is None and d["order"] == order
    for bad in (-1, 3, 1.5, True, "2"):
        with pytest.raises(ConfigError, match="order must be 0 .* 1 .* or 2"):
            F.field_tensors(COIL, pts, order=bad)
    with pytest.raises(ConfigError, match="axial method: 1 point.* too close to the winding"):
        F.field_tensors(COIL, pts[-2:], method="axial")
    with pytest.raises(ConfigError, match="ends method: 1 point.* too close to an end face"):
        F.field_tensors(COIL, pts[-3:-1], method="ends")


@st.composite
def coil_and_axial_points(draw):
    """A random coil and up to 12 random points (closer to the axis than the inner radius,
    within 2 L of the centre) where "auto" picks the axial series."""
    coil, _ = draw(coil_and_points())
    rng = np.random.default_rng(draw(st.integers(0, 2**31 - 1)))
    L = coil.bounding_radius
    rho = rng.uniform(0, 0.999 * coil.inner_radius, 24)
    z = rng.uniform(-2 * L, 2 * L, 24)
    pts = _local_points(coil, np.column_stack((rho, z)))
    return coil, pts[F.field_tensors(coil, pts, order=0).method[0] == "axial"][:12]


@given(coil_and_axial_points())
def test_axial_series_agrees_with_direct_quadrature_within_error_estimates(cp):
    """Axial series (analytic derivatives) vs magpylib quadrature + Richardson differences:
    B to 1e-12, and |difference| <= twice the sum of both methods' error estimates (plus
    1e-10 / 1e-9 of the point's largest gradient / second-gradient entry), the axial
    estimate certifying >= 9 significant digits of the gradient and >= 7 of the second
    gradient (the issue asks for 6; the estimate is a conservative tail bound)."""
    coil, pts = cp
    if len(pts) == 0:
        return
    a = F.field_tensors(coil, pts)
    # (a point near the winding may need the direct method for the second gradient only)
    pts = pts[a.method[0] == "axial"]
    if len(pts) == 0:
        return
    a = F.field_tensors(coil, pts, method="axial")
    d = F.field_tensors(coil, pts, method="quadrature")
    assert _rel(a.B, d.B) < 1e-12
    gs = np.abs(a.grad[0]).max(axis=(1, 2))
    hs = np.abs(a.hess[0]).max(axis=(1, 2, 3))
    # the Richardson estimate is an estimate, not a strict bound (in long thin coils it is
    # optimistic by up to ~5 x at the 1e-10 level): allow a factor 2 plus 1e-10 (grad) /
    # 1e-9 (hess) of the point's largest entry, and use the quadrature as the reference
    # only where its tableau has converged (estimate < 1e-7 of the point's entries; bore
    # points of long thin coils, where the direct method loses digits to cancellation, are
    # covered by the centre-to-centre test)
    sg = d.grad_error[0] < 1e-7 * gs
    sh = d.hess_error[0] < 1e-7 * hs
    assert np.all(
        (
            np.abs(a.grad[0] - d.grad[0]).max(axis=(1, 2))
            <= 2 * (a.grad_error[0] + d.grad_error[0]) + 1e-10 * gs
        )[sg]
    )
    assert np.all(
        (
            np.abs(a.hess[0] - d.hess[0]).max(axis=(1, 2, 3))
            <= 2 * (a.hess_error[0] + d.hess_error[0]) + 1e-9 * hs
        )[sh]
    )
    # certified digits relative to the largest entry over the points (a tensor can
    # vanish at a point, e.g. the second gradient near the centre of a symmetric coil)
    assert np.all(a.grad_error[0] < 1e-9 * gs.max())
    assert np.all(a.hess_error[0] < 1e-7 * hs.max())


@given(st.integers(0, 2**31 - 1))
def test_axial_series_about_different_centres_agree(seed):
    """Two independent expansions (the best centre and the 4th best, both with ratio
    <= AXIAL_MAX_RATIO) of the same field agree: B and gradient to 2e-12, second gradient
    to 2e-11 relative to the largest entry over the points."""
    rng = np.random.default_rng(seed)
    ri = rng.uniform(0.02, 0.5)
    coil = Coil(
        ri,
        ri + rng.uniform(0.01, 0.5),
        rng.uniform(0.01, 1.0),
        position=rng.uniform(-1, 1, 3),
        axis=rng.normal(size=3) + [0, 0, 0.1],
    )
    L = coil.bounding_radius
    rho, z = rng.uniform(0, 1.5 * L, 60), rng.uniform(-1.5 * L, 1.5 * L, 60)
    ul = np.column_stack((rho * 0.6, rho * 0.8, z))
    shape = F_axial._axial_shape(coil.inner_radius, coil.outer_radius, coil.height)
    q = np.hypot(rho[:, None], z[:, None] - shape.zc[None]) / shape.rc[None]
    rank = np.argsort(q, axis=1)
    k1, k2 = rank[:, 0], rank[:, 3]
    sel = q[np.arange(60), k2] <= F_axial.AXIAL_MAX_RATIO
    out = []
    for k in (k1[sel], k2[sel]):
        shape.ensure(k)
        qk = np.hypot(rho[sel], z[sel] - shape.zc[k]) / shape.rc[k]
        nt = np.array(
            [
                shape.nterms[int(i)][max(int(np.ceil(v / 0.01 - 1e-9)) - 1, 0), 2]
                for i, v in zip(k, qk)
            ]
        )
        sel2 = nt <= F_axial.AXIAL_TERMS_MAX
        out.append(
            (
                F_axial._axial_tensors(
                    coil, ul[sel], shape, k, np.minimum(nt, F_axial.AXIAL_TERMS_MAX), 2
                ),
                sel2,
            )
        )
    (a, oka), (b, okb) = out
    ok = oka & okb
    for i, tol in ((0, 2e-12), (1, 2e-12), (2, 2e-11)):
        x, y = a[i][ok], b[i][ok]
        assert np.all(np.abs(x - y) <= tol * np.abs(y).max(initial=0.0))


def test_end_face_series_agrees_with_exterior_series_and_fixes_long_coils():
    """The end-face (magnetic charge disc) series vs the exterior series where both apply,
    and beside a long thin coil, where the direct quadrature loses digits to cancellation
    (a point that failed the 1e-9 trace test with the direct method: trace 1.7e-9)."""
    pts = (
        np.asarray(COIL.position)
        + _random_directions(40, 8) * np.linspace(1.6, 4.0, 40)[:, None] * COIL.bounding_radius
    )
    e = F.field_tensors(COIL, pts, method="ends")
    h = F.field_tensors(COIL, pts, method="exterior")
    assert _rel(e.B, h.B) < 1e-13 and _rel(e.grad, h.grad) < 1e-13
    assert _rel(e.hess, h.hess) < 1e-13
    long = Coil(0.0625, 0.0725, 1.0, position=(0.0, 0.0, 1.0), axis=(0.0, 1.0, 1.0))
    p = _local_points(long, [[0.1595, 0.0230], [0.3, -0.2], [0.12, 0.4]])
    ft = F.field_tensors(long, p)
    assert np.all(ft.method[0] == "ends")
    d = F.field_tensors(long, p, method="quadrature")
    H = ft.hess[0]
    hs = np.abs(H).max(axis=(1, 2, 3))
    assert np.all(np.abs(np.einsum("pijj->pi", H)).max(axis=1) <= 1e-13 * hs)
    assert np.all(np.abs(H - d.hess[0]).max(axis=(1, 2, 3)) <= ft.hess_error[0] + d.hess_error[0])
    assert _rel(ft.grad, d.grad) < 1e-9


def _mss_coils():
    from magsus.systems.stereotaxis import load_mss

    return load_mss().coils()


@settings(max_examples=12)
@given(st.integers(0, 2**31 - 1))
def test_mss_operating_region_uses_series_and_agrees_with_quadrature(seed):
    """Six MSS coils (Meeker 1996 Table 10.1) at random points of the operating region
    (x, y in [-10, 10] cm, z in [-14, 6] cm): no point needs the direct method, and the
    series agree with the magpylib quadrature: B to 1e-12 and the gradient to 1e-9
    relative to each coil's largest entry."""
    coils = _mss_coils()
    rng = np.random.default_rng(seed)
    pts = rng.uniform([-0.10, -0.10, -0.14], [0.10, 0.10, 0.06], size=(5, 3))
    a = F.field_tensors(coils, pts, order=1)
    assert not np.any(a.method == "quadrature")
    d = F.field_tensors(coils, pts, method="quadrature", order=1)
    for c in range(6):
        assert _rel(a.B[c], d.B[c]) < 1e-12
        assert _rel(a.grad[c], d.grad[c]) < 1e-9


def test_mss_series_match_brute_force_magpylib_loops():
    """B of the -Z coil (the one closest to the region: z = -14 cm lies 0.7 cm from its
    inner face plane) at the region's corners equals 64 x 64 magpylib loops to 1e-12."""
    coils = _mss_coils()
    pts = np.array(
        [
            [0.1, 0.1, -0.14],
            [-0.1, 0.05, -0.14],
            [0.0, 0.0, -0.14],
            [0.1, -0.1, 0.06],
            [0.03, 0.02, -0.05],
        ]
    )
    a = F.field_tensors(coils[4], pts, order=0)
    assert set(a.method[0]) <= {"axial", "exterior"}
    assert _rel(a.B[0], _loop_reference(coils[4], pts)) < 1e-12


def test_former_method_names_are_aliases():
    """``method="harmonic"`` and ``"direct"`` (the names before the engine was split into one
    module per method) give exactly the results of ``"exterior"`` and ``"quadrature"``, and
    the methods used are reported under the new names."""
    far = np.array([[0.9, 0.2, 1.1], [-1.0, 0.4, 0.8]])
    near = np.asarray(COIL.position) + F_base.coil_frame(COIL) @ [COIL.outer_radius * 1.05, 0, 0]
    for old, new, pts in (("harmonic", "exterior", far), ("direct", "quadrature", near)):
        a = F.field_tensors(COIL, pts, method=old)
        b = F.field_tensors(COIL, pts, method=new)
        assert np.array_equal(a.B, b.B) and np.array_equal(a.hess, b.hess)
        assert set(a.method.ravel()) == {new}
    with pytest.raises(ConfigError, match="'exterior', 'axial', 'ends' or 'quadrature'"):
        F.field_tensors(COIL, far, method="multipole")
