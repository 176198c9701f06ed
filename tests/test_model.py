"""Tests of clarinet_core.model.raman: F, G (closed form), G⁻¹ and G' (Eq. 17)."""
import math

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import clarinet_core as cc
from clarinet_core.model.raman import pressure_from_x

ZETA = 0.5


def test_F_three_branches():
    # Eq. nonlin_carac_2eq_ad at Δp = γ - p = -0.25, 0.25, 1.5 (γ = 0.5)
    g, z = 0.5, 0.5
    assert cc.F(0.75, g, z) == pytest.approx(z * (-0.25 - 1) * math.sqrt(0.25))
    assert cc.F(0.25, g, z) == pytest.approx(z * (1 - 0.25) * math.sqrt(0.25))
    assert cc.F(-1.0, g, z) == 0.0


def test_G_solves_the_wave_equations():
    # x_n = (p + F(p))/2 with p - F(p) = -2 x_{n-1} (Eq. 3, y_n = -x_{n-1})
    x = np.linspace(-0.9, 0.9, 37)
    g = 0.42
    p = pressure_from_x(x, g, ZETA)
    u = cc.F(p, g, ZETA)
    np.testing.assert_allclose(p - u, -2 * x, atol=1e-13)
    np.testing.assert_allclose(cc.G(x, g, ZETA), (p + u) / 2, atol=1e-14)


def test_G_agrees_with_root_finder():
    # independent check: mpmath.findroot on p - F(p) + 2x = 0, then (p + F)/2
    with mpmath.workdps(40):
        for x, g in [(0.1, 0.42), (-0.3, 0.2), (0.5, 0.0001), (-0.5, 0.6)]:
            f = lambda p: p - cc.F(p, mpmath.mpf(g), mpmath.mpf(ZETA)) + 2 * mpmath.mpf(x)
            p = mpmath.findroot(f, (mpmath.mpf(-3), mpmath.mpf(3)), solver="anderson")
            ref = (p + cc.F(p, mpmath.mpf(g), mpmath.mpf(ZETA))) / 2
            assert abs(cc.G(mpmath.mpf(x), mpmath.mpf(g), mpmath.mpf(ZETA)) - ref) < mpmath.mpf(10) ** -35


def test_G_broadcasts():
    out = cc.G(np.zeros((3, 1)), np.array([0.2, 0.4]), np.array([[0.3], [0.5], [0.7]]))
    assert out.shape == (3, 2)


def test_fixed_point_is_fixed():
    # Eq. fixed_point_G_def with x* from Eq. phi0
    g = np.linspace(0.01, 0.99, 50)
    xs = cc.fixed_point(g, ZETA)
    np.testing.assert_allclose(cc.G(xs, g, ZETA), xs, atol=1e-14)


def test_G_inverse_identity_float64():
    # G(G⁻¹(x)) = x to ~1e-12 on the branch through the fixed point
    g = 0.6
    x = cc.fixed_point(g, ZETA) + np.linspace(-0.2, 0.05, 26)
    np.testing.assert_allclose(cc.G(cc.G_inverse(x, g, ZETA), g, ZETA), x, atol=1e-12)


@pytest.mark.parametrize("digits", [30, 100, 200])
def test_G_inverse_identity_mpmath(digits):
    # ~10^(-digits+10) at the working precision
    with mpmath.workdps(digits):
        g, z = mpmath.mpf("0.6"), mpmath.mpf("0.5")
        x = cc.fixed_point(g, z) + mpmath.mpf("0.01")
        err = abs(cc.G(cc.G_inverse(x, g, z), g, z) - x)
        assert err < mpmath.mpf(10) ** (-digits + 10)


def test_G_inverse_rejects_points_outside_its_branch():
    with pytest.raises(ValueError, match="preimage"):
        cc.G_inverse(2.0, 0.6, ZETA)


def test_dG_matches_finite_difference():
    # Eq. 17 against a central difference of the closed-form G
    h = 1e-6
    for x in [-0.3, 0.05, 0.2, 0.6]:
        fd = (cc.G(x + h, 0.42, ZETA) - cc.G(x - h, 0.42, ZETA)) / (2 * h)
        assert cc.dG(x, 0.42, ZETA) == pytest.approx(fd, rel=1e-5, abs=1e-7)


def test_dG_at_fixed_point_equals_eq_GppF():
    g = np.linspace(0.05, 0.95, 19)
    np.testing.assert_allclose(cc.dG(cc.fixed_point(g, ZETA), g, ZETA),
                               cc.dG_fixed(g, ZETA), rtol=1e-10)


def test_beating_reed_branch_is_reflection():
    # Δp > 1: reed closed, u = 0, so x_n = -x_{n-1}
    assert cc.G(0.9, 0.3, ZETA) == pytest.approx(-0.9)


# ---------------------------------------------------------------- properties
finite = dict(allow_nan=False, allow_infinity=False)


@settings(max_examples=200, deadline=None)
@given(x=st.floats(-2, 2, **finite), g=st.floats(0, 1, **finite),
       z=st.floats(0.01, 0.99, **finite))
def test_property_no_nan(x, g, z):
    assert np.isfinite(cc.G(x, g, z))
    assert np.isfinite(cc.dG(x, g, z))


@settings(max_examples=100, deadline=None)
@given(x=st.floats(-1.5, 1.5, **finite), g=st.floats(0, 1, **finite),
       z=st.floats(0.02, 0.98, **finite))
def test_property_float64_and_mpmath_agree(x, g, z):
    with mpmath.workdps(40):
        ref = cc.G(mpmath.mpf(x), mpmath.mpf(g), mpmath.mpf(z))
    assert abs(cc.G(x, g, z) - float(ref)) < 1e-12


@settings(max_examples=300, deadline=None)
@given(x=st.floats(-1, 1, **finite), g=st.floats(0.05, 1, **finite),
       z=st.floats(0.05, 0.95, **finite))
def test_property_G_monotone_on_each_side_of_the_superstable_pressure(x, g, z):
    # G' = (F'+1)/(F'-1) changes sign only where Δp = γ - p equals γ_ss(ζ)
    # (F' = -1): G decreases for Δp > γ_ss and increases for 0 < Δp < γ_ss.
    # Checked with finite differences of the closed form.
    delta = g - pressure_from_x(x, g, z)
    gss = cc.gamma_ss(z)
    h = 1e-7
    slope = cc.G(x + h, g, z) - cc.G(x - h, g, z)
    if delta > gss + 1e-3:
        assert slope < 0
    elif 1e-3 < delta < gss - 1e-3:
        assert slope > 0


def test_open_reed_solver_on_arrays_is_the_scalar_solver_bit_for_bit():
    # _solve_open_float64 replays _solve_open's operations element by element: the
    # same roots to the last bit, over the open-reed range e in [0, 1] (small,
    # moderate and near-closing e) and ζ from 1e-10 to 0.999
    import math as _m
    from clarinet_core.model.raman import _solve_open, _solve_open_float64
    rng = np.random.default_rng(7)
    e = np.concatenate([rng.random(2000), 10 ** rng.uniform(-300, 0, 2000),
                        1 - 10 ** rng.uniform(-17, 0, 2000), [0.0, 1.0, 5e-324, 1 - 2 ** -53]])
    z = np.concatenate([rng.random(2000), 10 ** rng.uniform(-10, 0, 2000),
                        rng.uniform(0.01, 0.999, 2000), [0.5, 0.5, 0.5, 0.5]])
    scalar = np.array([_solve_open(float(a), float(b), _m.sqrt) for a, b in zip(e, z)])
    vector = _solve_open_float64(e, z)
    np.testing.assert_array_equal(vector.view(np.int64), scalar.view(np.int64))


def test_open_reed_solver_on_arrays_keeps_the_shape():
    from clarinet_core.model.raman import _solve_open_float64
    out = _solve_open_float64(np.full((2, 3), 0.25), 0.0)
    # ζ = 0: X² = e, so X = 0.5 exactly
    assert out.shape == (2, 3) and np.all(out == 0.5)
