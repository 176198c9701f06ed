"""The whole promised domain ζ ∈ (0, 1) (issue 9 §1): property tests against a
slow, independent 50-digit reference written here (bracketed root finding of
p - F(p) = 2y on mpmath numbers; quadrature of ln|G'(x*)|)."""
import math

import mpmath
import numpy as np
import pytest
from hypothesis import assume, example, given, settings, strategies as st, HealthCheck

import clarinet_core as cc

REF_DPS = 50

# ζ from 1e-12 to 1 - 1e-12, half of the draws log-uniform near 0
zetas = st.one_of(
    st.floats(-12, -1e-9).map(lambda e: 10.0 ** e),
    st.floats(1e-12, 1 - 1e-12),
    st.floats(-12, -0.01).map(lambda e: 1 - 10.0 ** e),
)
xs = st.one_of(st.floats(-2, 2), st.floats(-300, 300).map(lambda e: math.copysign(10.0 ** abs(e), e)))
gammas = st.floats(0.0, 1.5)
lams = st.one_of(st.just(1.0), st.floats(0.05, 1.0))


def _log_bisect(h, top):
    """Root in [0, top] of an increasing h with h(0) <= 0 <= h(top): bisection
    on ln of the unknown across its orders of magnitude, then a bracketing
    bisection (so roots from 1e-600 to 1e300 are found to 50 digits)."""
    if h(top) == 0:
        return top
    lo, hi = mpmath.mpf(10) ** -700, top
    if h(lo) >= 0:
        return mpmath.mpf(0) if h(mpmath.mpf(0)) >= 0 else lo
    for _ in range(100):
        if hi / lo < 4:
            break
        mid = mpmath.sqrt(lo * hi)
        if h(mid) < 0:
            lo = mid
        else:
            hi = mid
    for _ in range(int(3.4 * mpmath.mp.dps) + 20):   # then plain bisection
        mid = (lo + hi) / 2
        if h(mid) < 0:
            lo = mid
        else:
            hi = mid
    return (lo + hi) / 2


def ref_map(x, gamma, zeta, lam=1.0, dps=REF_DPS, decimal=False):
    """x_n = (p + F(p))/2 with p - F(p) = -2λx, at ``dps`` digits, by bracketed
    root finding on Δ = γ - p.  Returns (x_n, Δ).  Floats are read as the
    binary doubles they are (the float64 API), or as decimals (``decimal``,
    the high-precision API's convention).  The precision is raised so that
    γ - c is exact (x far below γ in size)."""
    if x != 0 and math.isfinite(x):
        dps += max(0, int(-math.log10(abs(x))) + 5)
    with mpmath.workdps(dps):
        read = (lambda v: mpmath.mpf(repr(float(v)))) if decimal else mpmath.mpf
        x, g, z, l = (read(float(v)) for v in (x, gamma, zeta, lam))
        c = -2 * l * x
        if c < g - 1:                       # reed closed (Δ > 1): F = 0, p = c
            return c / 2, g - c
        if c <= g:                          # open reed: Δ in [0, min(1, γ-c)]
            # p - F(p) - c = (γ - Δ) - ζ(1-Δ)sqrt(Δ) - c, decreasing in Δ
            D = _log_bisect(lambda D: D + z * (1 - D) * mpmath.sqrt(D) - (g - c),
                            min(mpmath.mpf(1), g - c))
            return ((g - D) + z * (1 - D) * mpmath.sqrt(D)) / 2, D
        # reverse flow: Δ = -d, p = γ + d, F = -ζ(1+d)sqrt(d)
        d = _log_bisect(lambda d: d + z * (1 + d) * mpmath.sqrt(d) - (c - g), c - g)
        return ((g + d) - z * (1 + d) * mpmath.sqrt(d)) / 2, -d


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(x=xs, gamma=gammas, zeta=zetas, lam=lams)
def test_G_matches_50_digit_reference(x, gamma, zeta, lam):
    got = cc.G(x, gamma, zeta, lam=lam)
    ref, _ = ref_map(x, gamma, zeta, lam)
    # relative to the size of the waves: x_n = F(p_n) + y_n with |y_n| = λ|x|
    scale = max(abs(float(ref)), lam * abs(x), 1e-300)
    assert abs(got - float(ref)) <= 1e-12 * scale


@settings(max_examples=60, deadline=None)
@given(x=st.floats(-2, 2), gamma=gammas, zeta=zetas)
def test_G_at_60_digits_matches_reference(x, gamma, zeta):
    with mpmath.workdps(60):
        got = cc.G(mpmath.mpf(repr(x)), gamma, zeta)
    ref, _ = ref_map(x, gamma, zeta, dps=100, decimal=True)
    with mpmath.workdps(100):
        scale = max(abs(ref), abs(mpmath.mpf(repr(x))), mpmath.mpf(10) ** -300)
        assert abs(got - ref) <= mpmath.mpf(10) ** -47 * scale


@settings(max_examples=200, deadline=None)
@given(x=xs, gamma=gammas, zeta=zetas)
@example(x=0.5, gamma=1e-8, zeta=0.1)   # just closed, 1e-8 past the jump: G' = -1
def test_dG_matches_reference(x, gamma, zeta):
    got = cc.dG(x, gamma, zeta)
    ref, d = ref_map(x, gamma, zeta)
    # G' jumps at Δ = 1, where the reed closes: from (1 + ζ)/(ζ - 1) (open) to -1.
    # A Δ within rounding of 1 (x = 0.5, γ = 3e-31: Δ = 1 + 3e-31, which is 1.0 in
    # float64) may be read on either side, and both are right for that float.
    assume(abs(d - 1) > 1e-9)
    with mpmath.workdps(REF_DPS):
        if d > 1:
            r = mpmath.mpf(-1)
        elif d == 0:
            r = mpmath.mpf(1)
        else:
            Fp = -mpmath.mpf(zeta) * (1 - 3 * d) / (2 * mpmath.sqrt(abs(d)))
            r = (Fp + 1) / (Fp - 1)
    assert abs(got - float(r)) <= 1e-9 * max(1.0, abs(float(r)))


@settings(max_examples=200, deadline=None)
@given(t=st.floats(0, 1), gamma=st.floats(0.0, 1.2), zeta=zetas)
def test_G_inverse_is_an_inverse_up_to_the_fold(t, gamma, zeta):
    # x on the image of the branch Δp >= γ_ss: t = 0 is the fold itself
    s = math.sqrt(float(cc.gamma_ss(zeta)))
    X = s + t * (1 - s)
    x = (gamma - X * X + zeta * (1 - X * X) * X) / 2
    if x > (gamma - s * s + zeta * (1 - s * s) * s) / 2:   # rounding above the fold
        x = np.nextafter(x, -np.inf)
    prev = cc.G_inverse(x, gamma, zeta)
    back = cc.G(prev, gamma, zeta)
    # G amplifies the rounding of x_prev by |G'| (large where ζ → 1 and the
    # reed closes): the bound is the forward error of an exact-to-rounding
    # preimage
    amp = 1.0 + abs(cc.dG(prev, gamma, zeta))
    assert abs(back - x) <= 1e-13 * max(abs(x), 1.0) + 1e-15 * amp * max(abs(prev), 1.0)


def test_G_inverse_at_the_fold_issue_example():
    # issue 9 §1: was -1.2e-3
    x = 0.028152947730595068
    assert abs(cc.G(cc.G_inverse(x, 0, .5), 0, .5) - x) < 1e-16


def test_G_inverse_exactly_at_the_fold_200_digits():
    with mpmath.workdps(200):
        z, g = mpmath.mpf("0.5"), mpmath.mpf(0)
        s = mpmath.sqrt(cc.gamma_ss(z))
        xf = (g - s * s + z * (1 - s * s) * s) / 2
        assert abs(cc.G(cc.G_inverse(xf, g, z), g, z) - xf) < mpmath.mpf(10) ** -195


@pytest.mark.parametrize("x, gamma, zeta, true", [
    (-0.5, 0.4, 1e-9, None),                # was 1.24e13
    (-0.2 + 5.6e-17, 0.4, 1e-5, 0.2),       # was 0.0073
    (0.1, 0.4, 1e-160, -0.1),               # was NaN
    (-1e300, 0.4, 0.5, None),               # was NaN
])
def test_issue_examples_of_G(x, gamma, zeta, true):
    got = cc.G(x, gamma, zeta)
    ref = float(ref_map(x, gamma, zeta)[0]) if true is None else true
    assert got == pytest.approx(ref, rel=1e-12)


def test_G_mpmath_15_digits_small_zeta():
    # issue: G(mpf(.1), mpf(.4), mpf(1e-10)) gave -2.2e10 at 15 digits
    got = cc.G(mpmath.mpf(.1), mpmath.mpf(.4), mpmath.mpf(1e-10))
    assert abs(float(got) + 0.1) < 1e-10


def test_simulate_tiny_zeta():
    # was -1.87e12; with ζ = 1e-20 the reed barely lets air through: x_n ≈ -x_{n-1}
    _, x = cc.simulate(1e-20, .01, .1, .5, 5, digits=20)
    assert abs(float(x[-1]) + 0.5) < 1e-12


def _ref_I_tilde(gamma, zeta):
    """∫_{γ_st}^{γ} ln|G'(x*(γ'))| dγ' by mpmath quadrature at 50 digits,
    split at the integrable singularity γ_ss."""
    with mpmath.workdps(REF_DPS):
        z = mpmath.mpf(zeta)          # the binary doubles (float64 API)
        g = mpmath.mpf(gamma)

        def f(t):
            s = mpmath.sqrt(t)
            a = (1 - 3 * t) * z
            return mpmath.log(abs((-2 * s + a) / (2 * s + a)))
        gss = ((mpmath.sqrt(1 + 3 * z * z) - 1) / (3 * z)) ** 2
        gst = mpmath.mpf(1) / 3
        pts = [gst] + ([gss] if g < gss else []) + [g]
        return mpmath.quad(f, pts)


@settings(max_examples=40, deadline=None)
@given(gamma=st.floats(1e-6, 1.0), zeta=zetas)
def test_I_tilde_matches_quadrature(gamma, zeta):
    ref = float(_ref_I_tilde(gamma, zeta))
    assert cc.I_tilde(gamma, zeta) == pytest.approx(ref, rel=1e-11, abs=1e-300)


def test_I_tilde_issue_example_and_threshold():
    # was 2.57e-8 (true 1.15e-8); dynamic_threshold(1e-8, ...) failed in scipy
    assert cc.I_tilde(0.34, 1e-4) == pytest.approx(float(_ref_I_tilde(0.34, 1e-4)), rel=1e-11)
    g = cc.dynamic_threshold(1e-8, .01, .1)
    # the threshold solves Ĩ(γ+ε) = Ĩ(γ_0+ε)
    assert cc.I_tilde(g + .01, 1e-8) == pytest.approx(cc.I_tilde(.11, 1e-8), rel=1e-9)


def test_log_B_erf_in_log_space():
    # was -inf (1 - 1 in erf); now finite, and the erf difference itself is
    # checked against mpmath at 50 digits
    from clarinet_core.theory.envelope import _log_erf_difference
    a, a0 = 40.0, 30.0
    with mpmath.workdps(REF_DPS):
        ref = mpmath.log(mpmath.erfc(a0) - mpmath.erfc(a))  # = erf(a) - erf(a0)
    assert _log_erf_difference(a, a0) == pytest.approx(float(ref), rel=1e-13)
    assert _log_erf_difference(-30.0, -40.0) == pytest.approx(float(ref), rel=1e-13)
    assert math.isfinite(cc.log_B_erf(.6, .5, 1e-3, .45, 1e-4))


@pytest.mark.parametrize("call", [
    lambda: cc.F(1e300, .4, .5),                      # |F| ~ 5e449: not a float64
    lambda: cc.perturbation_terms(0.4, .5, 200),      # φ_200 overflows float64
    lambda: cc.perturbation_terms(1.2e-38, .5, 8),
    lambda: cc.invariant_curve(1e-300, .5, .01),
])
def test_values_beyond_float64_raise(call):
    with pytest.raises(ValueError):
        call()
