"""Precision is local: no public call changes a global precision (issue 9 §2).

Two threads running simulate(digits=200) and simulate(digits=20) used to
leave mpmath.mp.dps at 20 or 200 and silently round some 200-digit results
to 69 bits.  Concurrent calls must give bit-identical results to serial ones.
"""
from concurrent.futures import ThreadPoolExecutor

import gmpy2
import mpmath
import pytest

import clarinet_core as cc
from clarinet_core import claims_losses
from clarinet_core import experiments as X
from clarinet_core import losses as L

CASES = [dict(digits=200), dict(digits=20), dict(digits=45), dict(digits=200)] * 4


def _run(kw):
    g, x = cc.simulate(0.5, 1e-3, 0.1, 0.1, 300, **kw)
    return [v._mpf_ for v in x]


def _ref_curve(digits):
    ref = cc.reference_curve(0.5, 0.01, 1e-4, 80, gamma_M=0.6, digits=digits)
    return [v._mpf_ for v in ref]


def test_concurrent_simulations_equal_serial_ones():
    serial = [_run(kw) for kw in CASES]
    with ThreadPoolExecutor(max_workers=4) as pool:
        threaded = list(pool.map(_run, CASES))
    assert threaded == serial


def test_concurrent_series_references_equal_serial_ones():
    digits = [60, 20, 60, 30, 60, 20]
    serial = [_ref_curve(d) for d in digits]
    with ThreadPoolExecutor(max_workers=3) as pool:
        threaded = list(pool.map(_ref_curve, digits))
    assert threaded == serial


@pytest.mark.parametrize("call", [
    lambda: cc.simulate(0.5, 1e-3, 0.1, 0.1, 20, digits=200),
    lambda: cc.simulate_profile(0.5, [0.3, 0.4], 0.1, digits=80),
    lambda: cc.reference_curve(0.5, 0.01, 0.1, 20, digits=50),
    lambda: cc.reference_curve(0.5, 0.01, 1e-4, 70, gamma_M=0.6, method="accurate", digits=40),
    lambda: cc.invariant_curve_grid(0.5, 0.01, 0.1, 30, digits=40),
    lambda: cc.perturbation_terms(mpmath.mpf("0.4"), mpmath.mpf("0.5"), 10),
    lambda: cc.I_tilde(mpmath.mpf("0.4"), mpmath.mpf("0.5")),
    lambda: cc.envelope.I_tilde_second_derivative(0.5),
    lambda: cc.predict_envelope(0.5, 0.01, 1e-4, 0.5, 0.6, digits=40),
])
def test_no_global_precision_changes(call):
    before = (mpmath.mp.prec, gmpy2.get_context().precision)
    call()
    assert (mpmath.mp.prec, gmpy2.get_context().precision) == before


# --------------------------------------------------------------------------
# the lossy theory (clarinet_core.losses) and the experiments: same rule
# --------------------------------------------------------------------------
def _lossy_orbit(digits):
    """The lossy invariant orbit at ``digits`` digits (mpmath numbers), as raw mpf tuples."""
    phi, _ = L.invariant_curve_grid(0.5, 0.01, 1e-4, 59, lam=0.95, digits=digits)
    return [v._mpf_ for v in phi]


def _lossy_envelope(digits):
    """|x_n - φ_n| of the lossy interrupted ramp (Fig. sim06 with λ = 0.95) at ``digits``."""
    A = L.actual_envelope(0.5, 0.01, 1e-4, 0.5, 0.6, 100, lam=0.95, digits=digits)
    return A["w"].tolist()


def test_concurrent_lossy_orbits_equal_serial_ones():
    # two precisions in two threads: each result must be the serial one, bit for bit
    # (with a global mpmath.workdps the 80-digit run was partly computed at 20 digits)
    digits = [80, 20] * 3
    serial = [_lossy_orbit(d) for d in digits]
    assert serial[0] != serial[1]                 # the two precisions do differ
    with ThreadPoolExecutor(max_workers=2) as pool:
        threaded = list(pool.map(_lossy_orbit, digits))
    assert threaded == serial


def test_concurrent_lossy_envelopes_equal_serial_ones():
    digits = [60, 20] * 3
    serial = [_lossy_envelope(d) for d in digits]
    with ThreadPoolExecutor(max_workers=2) as pool:
        threaded = list(pool.map(_lossy_envelope, digits))
    assert threaded == serial


@pytest.mark.parametrize("call", [
    lambda: L.invariant_curve_grid(0.5, 0.01, 1e-4, 30, lam=0.95, digits=40),
    lambda: L.invariant_curve_grid(0.5, 0.01, 1e-4, 30, lam=0.95),
    lambda: L.actual_envelope(0.5, 0.01, 1e-4, 0.5, 0.6, 70, lam=0.95, digits=40),
    lambda: L.series_residual(0.5, 0.5, 0.01, 4, lam=0.9, digits=50),
    lambda: L.ramp_profile_mp(0.01, 1e-4, 20, gamma_M=0.1, digits=40),
    lambda: L.simulate_ramp(0.5, 0.01, 1e-4, 0.5, 20, lam=0.95, digits=40),
    lambda: X.interrupted_ramp(0.5, 0.01, 1e-4, 0.5, 0.6, digits=30, n_after=5),
    lambda: claims_losses.claim_beating(),         # ledger row L07 (30 digits)
])
def test_lossy_calls_change_no_global_precision(call):
    before = (mpmath.mp.prec, gmpy2.get_context().precision)
    call()
    assert (mpmath.mp.prec, gmpy2.get_context().precision) == before
