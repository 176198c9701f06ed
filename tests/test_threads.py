"""Precision is local: no public call changes a global precision (issue 9 §2).

Two threads running simulate(digits=200) and simulate(digits=20) used to
leave mpmath.mp.dps at 20 or 200 and silently round some 200-digit results
to 69 bits.  Concurrent calls must give bit-identical results to serial ones.
"""
import ast
import pathlib
import textwrap
from concurrent.futures import ThreadPoolExecutor

import gmpy2
import mpmath
import pytest

import clarinet_core as cc
from clarinet_core.theory import attacks as at
from clarinet_core.numerics.arith import to_mpf
from clarinet_core.book.claims import losses as claims_losses
from clarinet_core.book.claims import appendix
from clarinet_core.experiments import cases as X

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
    lambda: cc.I_tilde_second_derivative(0.5),
    lambda: cc.predict_envelope(0.5, 0.01, 1e-4, 0.5, 0.6, digits=40),
])
def test_no_global_precision_changes(call):
    before = (mpmath.mp.prec, gmpy2.get_context().precision)
    call()
    assert (mpmath.mp.prec, gmpy2.get_context().precision) == before


# --------------------------------------------------------------------------
# the lossy theory (lam < 1) and the experiments: same rule
# --------------------------------------------------------------------------
def _lossy_orbit(digits):
    """The lossy invariant orbit at ``digits`` digits (mpmath numbers), as raw mpf tuples."""
    phi, _ = cc.invariant_curve_grid(0.5, 0.01, 1e-4, 59, lam=0.95, digits=digits,
                                     return_info=True)
    return [v._mpf_ for v in phi]


def _lossy_envelope(digits):
    """|x_n - φ_n| of the lossy interrupted ramp (Fig. sim06 with λ = 0.95) at ``digits``."""
    A = cc.ramp_actual_envelope(0.5, 0.01, 1e-4, 0.5, 0.6, 100, lam=0.95, digits=digits)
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
    lambda: cc.invariant_curve_grid(0.5, 0.01, 1e-4, 30, lam=0.95, digits=40),
    lambda: cc.invariant_curve_grid(0.5, 0.01, 1e-4, 30, lam=0.95),
    lambda: cc.ramp_actual_envelope(0.5, 0.01, 1e-4, 0.5, 0.6, 70, lam=0.95, digits=40),
    lambda: cc.series_residual(0.5, 0.5, 0.01, 4, lam=0.9, digits=50),
    lambda: cc.ramp_profile(0.01, 1e-4, 20, 0.1, digits=40),
    lambda: cc.simulate(0.5, 0.01, 1e-4, 0.5, 20, lam=0.95, digits=40),
    lambda: X.interrupted_ramp(0.5, 0.01, 1e-4, 0.5, 0.6, digits=30, n_after=5),
    lambda: claims_losses.claim_beating(),         # ledger row L07 (30 digits)
])
def test_lossy_calls_change_no_global_precision(call):
    before = (mpmath.mp.prec, gmpy2.get_context().precision)
    call()
    assert (mpmath.mp.prec, gmpy2.get_context().precision) == before


# --------------------------------------------------------------------------
# the realistic attacks (clarinet_core.theory.attacks), their figures and the
# appendix row C27: same rule.  Each public function converted from
# mpmath.workdps runs at two precisions in two threads; every result must be
# the serial one, bit for bit; and no call may ever set mpmath's precision.
# --------------------------------------------------------------------------
def _bits(values):
    """A sequence of mpmath numbers / floats as comparable exact values
    (mpf tuples, float hex: NaN compares equal to NaN)."""
    out = []
    for v in values:
        if isinstance(v, mpmath.mpf):
            out.append(v._mpf_)
        elif v is None:
            out.append(None)
        else:
            out.append(float(v).hex())
    return out


def _exponential(digits):
    return _bits(at.exponential_attack(0.8, 30.0, 200, gamma0=0.1, digits=digits))


def _raised_cosine(digits):
    return _bits(at.raised_cosine_attack(0.7, 101, 200, gamma0=0.1, digits=digits))


def _orbit(digits):
    g = at.exponential_attack(0.8, 50.0, 300, digits=digits)
    phi, info = at.invariant_orbit(0.5, g, digits)
    return _bits(phi) + _bits(info["log10_error"]) + [info["junction_gap"]]


def _prediction(digits):
    g = at.exponential_attack(0.8, 50.0, 300, digits=digits)
    p = at.predict_profile(0.5, g, 0.0, digits=digits, start="gamma_st")
    return _bits(p.w_explicit) + _bits(p.log_w) + [p.N_lin, p.n_onset]


def _eq16(digits):
    return sorted(appendix.eq16_vs_eq18(digits=digits).items())


def _comparison(digits):
    # the experiment itself, not its cache: each thread computes
    d = X.attack_comparison.__wrapped__(tau=30.0, n_iter=200, digits=digits)
    return [_bits(d[k][f]) for k in ("exponential", "ramp")
            for f in ("x", "w", "log10_pred", "log10_pred_st")]


ATTACK_CALLS = {
    "exponential_attack": (_exponential, (80, 20)),
    "raised_cosine_attack": (_raised_cosine, (80, 20)),
    "invariant_orbit": (_orbit, (80, 20)),
    "predict_profile": (_prediction, (80, 20)),
    "eq16_vs_eq18": (_eq16, (40, 8)),            # C27; at 20 digits the floats equal 40's
    "attack_comparison": (_comparison, (60, 15)),
}


@pytest.fixture
def private_cache(tmp_path, monkeypatch):
    """A fresh disk cache (nothing reads results stored by another run)."""
    monkeypatch.setenv("CLARINET_CACHE_DIR", str(tmp_path))


@pytest.mark.parametrize("name", sorted(ATTACK_CALLS))
def test_concurrent_attack_calls_equal_serial_ones(name, private_cache):
    fn, (hi, lo) = ATTACK_CALLS[name]
    digits = [hi, lo] * 3
    serial = [fn(d) for d in digits]
    assert serial[0] != serial[1]                 # the two precisions do differ
    with ThreadPoolExecutor(max_workers=2) as pool:
        threaded = list(pool.map(fn, digits))
    assert threaded == serial


@pytest.fixture
def global_precision_writes(monkeypatch):
    """Records every assignment to mpmath's global precision (``mp.prec``,
    ``mp.dps``: what ``mpmath.workdps`` does on entry and exit) during a test.
    Private contexts (``mpmath.MPContext()``) are not recorded."""
    writes = []
    cls = type(mpmath.mp)
    for attr in ("prec", "dps"):
        prop = getattr(cls, attr)

        def setter(ctx, n, _set=prop.fset, _attr=attr):
            if ctx is mpmath.mp:
                writes.append((_attr, n))
            _set(ctx, n)
        monkeypatch.setattr(cls, attr, property(prop.fget, setter))
    return writes


def test_the_precision_monitor_sees_workdps(global_precision_writes):
    # the monitor of the next test must be able to fail
    with mpmath.workdps(30):
        pass
    assert [a for a, _ in global_precision_writes] == ["dps", "prec"]


@pytest.mark.parametrize("name", sorted(ATTACK_CALLS))
def test_attack_calls_never_set_the_global_precision(name, private_cache,
                                                     global_precision_writes):
    fn, (hi, _) = ATTACK_CALLS[name]
    before = (mpmath.mp.prec, gmpy2.get_context().precision)
    fn(hi)
    assert global_precision_writes == []
    assert (mpmath.mp.prec, gmpy2.get_context().precision) == before


# --------------------------------------------------------------------------
# no module of clarinet_core changes mpmath's global precision (source scan)
# --------------------------------------------------------------------------
_PRECISION_MANAGERS = {"workdps", "workprec", "extradps", "extraprec"}


def _is_global_context(node):
    """``mpmath``, ``mp`` or ``mpmath.mp`` (the global context or the module)."""
    if isinstance(node, ast.Name):
        return node.id in ("mpmath", "mp")
    return (isinstance(node, ast.Attribute) and node.attr == "mp"
            and isinstance(node.value, ast.Name) and node.value.id == "mpmath")


def global_precision_uses(source):
    """Line numbers of ``mpmath.workdps``/``workprec``/``extradps``/``extraprec``
    (also imported from mpmath) and of assignments ``mp.dps =``/``mp.prec =``
    (``mpmath.mp``, augmented assignments included) in a module's source."""
    hits = []
    for node in ast.walk(ast.parse(source)):
        if (isinstance(node, ast.Attribute) and node.attr in _PRECISION_MANAGERS
                and _is_global_context(node.value)):
            hits.append(node.lineno)
        elif isinstance(node, ast.ImportFrom) and node.module == "mpmath":
            hits += [node.lineno for a in node.names if a.name in _PRECISION_MANAGERS]
        elif isinstance(node, (ast.Assign, ast.AugAssign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for t in targets:
                for e in (t.elts if isinstance(t, ast.Tuple) else [t]):
                    if (isinstance(e, ast.Attribute) and e.attr in ("dps", "prec")
                            and _is_global_context(e.value)):
                        hits.append(node.lineno)
    return sorted(hits)


def test_the_scanner_detects_global_precision_changes():
    sample = textwrap.dedent('''\
        import mpmath
        from mpmath import mp, workprec
        with mpmath.workdps(50):
            pass
        mp.dps = 30
        mpmath.mp.prec += 10
        with mp.extraprec(5):
            pass
        ctx = mpmath.MPContext()
        ctx.dps = 40                  # a private context: allowed
        """mpmath.workdps(50) in a docstring: allowed"""
        ''')
    assert global_precision_uses(sample) == [2, 3, 5, 6, 7]


def test_no_module_changes_the_global_precision():
    root = pathlib.Path(cc.__file__).parent
    found = {str(p.relative_to(root)): global_precision_uses(p.read_text(encoding="utf-8"))
             for p in sorted(root.rglob("*.py"))}
    assert len(found) > 20                        # the scan did read the package
    assert {k: v for k, v in found.items() if v} == {}


def test_fixed_point_and_eq18_on_gmpy2_numbers_equal_the_mpmath_ones():
    # the gmpy2 path of fixed_point / d2G_fixed (used by C27 in a local context)
    # does the mpmath path's correctly rounded operations: the same bits at 200 bits
    with gmpy2.context(gmpy2.get_context(), precision=200):
        g, z = gmpy2.mpfr("0.42"), gmpy2.mpfr("0.5")
        ours = [cc.fixed_point(g, z), cc.d2G_fixed(g, z)]
    with mpmath.workprec(200):
        ref = [cc.fixed_point(mpmath.mpf("0.42"), mpmath.mpf("0.5")),
               cc.d2G_fixed(mpmath.mpf("0.42"), mpmath.mpf("0.5"))]
    assert all(isinstance(v, gmpy2.mpfr) for v in ours)
    assert [to_mpf(v)._mpf_ for v in ours] == [v._mpf_ for v in ref]   # exact conversion


# The rule for threads (numerics.arith, "Precision is local"): digits= is
# local to the thread, also for mpmath inputs; mpmath's own precision is
# process-wide, and a call that sees it change raises PrecisionChanged.
MP_INPUTS = None


def _mp_job(k):
    d = (20, 45, 80)[k % 3]
    # each thread sets its own mpmath precision, as a user would; the result
    # must come from digits= alone
    with mpmath.workdps(10 + 7 * k):
        g, x = cc.simulate(MP_INPUTS[0], 1e-3, MP_INPUTS[1], MP_INPUTS[2], 200, digits=d)
    return [v._mpf_ for v in x]


def test_mpmath_inputs_with_digits_are_thread_safe():
    global MP_INPUTS
    with mpmath.workdps(60):
        MP_INPUTS = (mpmath.mpf("0.5"), mpmath.mpf("0.1"), mpmath.mpf(1) / 7)
    serial = [_mp_job(k) for k in range(36)]
    with ThreadPoolExecutor(6) as pool:
        threaded = list(pool.map(_mp_job, range(36)))
    assert threaded == serial


def test_a_precision_change_during_an_mpmath_call_is_an_error():
    from clarinet_core.numerics.arith import PrecisionChanged, reads_numbers

    @reads_numbers
    def other_thread_sets_dps(x):
        mpmath.mp.dps = 30               # what a workdps of another thread does
        return x

    saved = mpmath.mp.prec
    try:
        with pytest.raises(PrecisionChanged, match="digits="):
            other_thread_sets_dps(mpmath.mpf(1))
        mpmath.mp.prec = saved
        assert other_thread_sets_dps(0.5) == 0.5      # float64 never reads it
    finally:
        mpmath.mp.prec = saved
