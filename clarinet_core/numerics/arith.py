"""Numerical back-ends and input validation shared by all modules.

Three kinds of numbers flow through :mod:`clarinet_core`:

* float64 numpy arrays (vectorised, broadcasting over every argument);
* Python / numpy float scalars, computed with :mod:`!math` in scalar loops;
* arbitrary-precision numbers: :class:`!mpmath.mpf` at the public boundary, and
  :class:`!gmpy2.mpfr` (the MPFR library, mpmath's own fast back-end) inside the
  long simulation loops.

The physics (the map, the fixed point, ...) is written once, generically over
the number type, so that the same formula serves all three.

Reading floats given to the high-precision API (one convention)
----------------------------------------------------------------
Wherever a Python or numpy float meets high precision — mixed with mpmath
numbers in :func:`~clarinet_core.G`, :func:`~clarinet_core.dG`,
:func:`~clarinet_core.theory.fixed_point`, :func:`~clarinet_core.invariant_curve`, or
as a parameter of :func:`~clarinet_core.simulate`,
:func:`~clarinet_core.simulate_profile` and
:func:`~clarinet_core.reference_curve` with ``digits`` — it is read as the
*decimal* number its repr shows: ``1e-4`` means 1/10000 and ``0.005`` means
5/1000, as in the article, not the nearest binary doubles (which differ by
~1e-20: at ε = 0.005 that moves φ_ε by 5.5e-21, more than the smallest
amplitude of Fig. sim09).  mpmath and gmpy2 numbers are taken exactly.  The float64 API
(no mpmath number, no ``digits``) computes with the binary doubles.

Precision is local
------------------
No function changes mpmath's or gmpy2's global precision: high precision is
computed on gmpy2 numbers in a thread-local ``gmpy2.context`` and converted
to mpmath exactly (:func:`to_mpf`), so concurrent calls at different digits
are independent.

The rule for threads: **precision comes from ``digits``, or from the inputs'
own library**.

* ``digits=`` (and gmpy2 numbers, in a ``gmpy2.local_context``) is local to
  the thread: calls in threads give the serial results bit for bit, whatever
  the inputs are (floats, mpmath or gmpy2 numbers).
* mpmath numbers without ``digits`` are computed at mpmath's precision,
  ``mpmath.mp.prec``.  mpmath keeps it for the whole process, and its
  arithmetic reads it at every operation, so ``mpmath.workdps`` in one thread
  changes it for every thread.  A call that sees mpmath's precision change
  while it runs raises :class:`PrecisionChanged` instead of returning a
  result computed partly at another precision.  In threads, pass ``digits``.
"""
from __future__ import annotations

import contextvars
import decimal
import fractions
import functools
import inspect
import math
import numbers
import os
from types import SimpleNamespace

import gmpy2
import mpmath
import numpy as np

__all__ = [
    "check_zeta", "check_positive", "check_range", "check_digits",
    "check_order", "check_n_iter", "check_sigma", "check_lam", "check_int",
    "check_noise_on", "is_mp", "is_mpfr", "is_hp",
    "is_lossless", "param_reader", "sqrt_of", "local_bits", "MATH_OPS", "MPMATH_OPS",
    "gmpy2_ops", "to_mpf", "to_mpfr", "param_mpfr", "param_mpf",
    "read_decimal", "digits_to_bits", "as_result", "MPFR", "FLOAT64_PRECISION",
    "precision", "log_precision", "effective_sigma", "log_effective_sigma",
    "MAX_DIGITS", "MAX_ORDER", "MAX_N_ITER", "read_number", "reads_numbers",
    "check_seed", "work_budget", "check_work", "WORK_BUDGET", "MEMORY_BUDGET",
    "BUDGET_ENV", "hp_bytes", "PrecisionChanged", "EXPECTED",
]


def _mp_cbrt(x):
    """Real cube root for mpmath numbers (mpmath.cbrt is complex for x < 0)."""
    return -mpmath.cbrt(-x) if x < 0 else mpmath.cbrt(x)


def _clip1(x):
    return -1 if x < -1 else (1 if x > 1 else x)


#: the elementary functions of float64 arithmetic (:mod:`!math`), for the
#: formulas written once for both number kinds
MATH_OPS = SimpleNamespace(sqrt=math.sqrt, cbrt=math.cbrt, cos=math.cos,
                           acos=math.acos, log=math.log, exp=math.exp,
                           pi=math.pi, clip1=_clip1, one=1.0, name="math")

#: the same functions at the working precision of :mod:`!mpmath`
MPMATH_OPS = SimpleNamespace(sqrt=mpmath.sqrt, cbrt=_mp_cbrt, cos=mpmath.cos,
                             acos=mpmath.acos, log=mpmath.log, exp=mpmath.exp,
                             pi=None, clip1=_clip1, one=mpmath.mpf(1), name="mpmath")

NUMPY_OPS = SimpleNamespace(sqrt=np.sqrt, cbrt=np.cbrt, cos=np.cos,
                            acos=np.arccos, log=np.log, exp=np.exp, pi=np.pi,
                            clip1=lambda x: np.clip(x, -1.0, 1.0), one=1.0,
                            name="numpy")


def gmpy2_ops():
    """Ops namespace for gmpy2 numbers at the *current* gmpy2 context precision."""
    return SimpleNamespace(sqrt=gmpy2.sqrt, cbrt=gmpy2.cbrt, cos=gmpy2.cos,
                           acos=gmpy2.acos, log=gmpy2.log, exp=gmpy2.exp,
                           pi=gmpy2.const_pi(), clip1=_clip1,
                           one=gmpy2.mpfr(1), name="gmpy2")


def digits_to_bits(digits: int) -> int:
    """Binary precision equivalent to ``digits`` decimal digits (as mpmath)."""
    return mpmath.libmp.dps_to_prec(int(digits))


def is_mp(*values) -> bool:
    """True if any value is an mpmath number (or an object array of them)."""
    for v in values:
        if isinstance(v, (mpmath.mpf, mpmath.mpc)):
            return True
        if isinstance(v, np.ndarray) and v.dtype == object and v.size:
            if isinstance(v.flat[0], mpmath.mpf):
                return True
        if isinstance(v, (list, tuple)) and v and isinstance(v[0], mpmath.mpf):
            return True
    return False


def to_mpfr(x):
    """Exact conversion mpmath.mpf -> gmpy2.mpfr (no rounding through str)."""
    if isinstance(x, mpmath.mpf):
        man, exp = x.man_exp
        return gmpy2.mul_2exp(gmpy2.mpfr(man), exp)
    return gmpy2.mpfr(x)


def param_mpfr(x):
    """A parameter as gmpy2.mpfr at the current gmpy2 precision.

    mpmath and gmpy2 numbers convert exactly (then rounded to the context);
    floats are read as their decimal repr (``1e-4`` means 1/10000, not the
    nearest binary double), the convention of every high-precision path of the
    package (:func:`read_decimal`).
    """
    if isinstance(x, mpmath.mpf):
        return gmpy2.mpfr(to_mpfr(x))
    if isinstance(x, _MPFR):
        return gmpy2.mpfr(x)
    return gmpy2.mpfr(read_decimal(x))


def param_mpf(x, prec=None):
    """A parameter as mpmath.mpf, read by the package convention
    (:func:`read_decimal`), rounded to ``prec`` bits (default: mpmath's
    current precision).  Does not change any global precision."""
    if prec is None:
        prec = mpmath.mp.prec
    if isinstance(x, mpmath.mpf):
        return mpmath.mp.make_mpf(mpmath.libmp.mpf_pos(x._mpf_, prec, "n"))
    if isinstance(x, _MPFR):
        return to_mpf(x, prec)
    return mpmath.mp.make_mpf(mpmath.libmp.from_str(read_decimal(x), prec, "n"))


def to_mpf(x, prec=None):
    """Conversion gmpy2.mpfr -> mpmath.mpf, exact unless ``prec`` (bits) is
    given; never reads or changes mpmath's global precision."""
    if isinstance(x, mpmath.mpf):
        return x if prec is None else mpmath.mp.make_mpf(
            mpmath.libmp.mpf_pos(x._mpf_, prec, "n"))
    if gmpy2.is_zero(x):
        return mpmath.mp.make_mpf(mpmath.libmp.fzero)
    if not gmpy2.is_finite(x):
        raise ValueError(f"non-finite value {x} in a high-precision result")
    man, exp = x.as_mantissa_exp()
    man, exp = int(man), int(exp)
    p = prec if prec is not None else max(man.bit_length(), 1)
    return mpmath.mp.make_mpf(mpmath.libmp.from_man_exp(man, exp, p, "n"))


_MPFR = type(gmpy2.mpfr(0))
MPFR = _MPFR   #: the gmpy2 number type (one definition for the package)


def as_result(a):
    """A 0-d array as a numpy scalar; anything else unchanged (result wrapping)."""
    return a[()] if isinstance(a, np.ndarray) and a.ndim == 0 else a


# --------------------------------------------------------------------------
# conventions, one home each
# --------------------------------------------------------------------------
#: float64 precision — the spacing of doubles at 1, 2^-52 (machine epsilon).
FLOAT64_PRECISION = 2.0 ** -52

#: upper bound of ``digits`` (about 33,000 bits; beyond it a 1000-step run
#: takes minutes and GMP may abort on memory)
MAX_DIGITS = 10_000
#: upper bound of the perturbation order K (the recursion costs ~K⁴/24
#: multiply-adds per point: K = 150 takes about 10 s at one γ)
MAX_ORDER = 150
#: upper bound of the number of iterations of one run
MAX_N_ITER = 10_000_000


def log_precision(digits):
    """ln a of the working precision: a = 10^-digits, or float64's 2^-52.

    The logarithm never underflows (``digits`` up to :data:`MAX_DIGITS`)."""
    if digits is None:
        return math.log(FLOAT64_PRECISION)
    return -int(digits) * math.log(10.0)


def precision(digits):
    """Working precision a = 10^-digits (None: float64, 2^-52), §3.2.

    This is the precision that acts as a noise level σ in the envelope theory
    (Eq. (25) of the article; see :func:`effective_sigma`).  It underflows to 0.0 as a
    float for digits > 323: use :func:`log_precision` there."""
    return math.exp(log_precision(digits))


def log_effective_sigma(sigma, digits):
    """ln σ_eff, σ_eff = max(σ, a): the precision a acts as noise (§3.2, §5.2).

    The one place where the rule "limited precision a = 10^-digits behaves
    like a noise of level a" is written."""
    la = log_precision(digits)
    return max(math.log(float(sigma)), la) if sigma > 0 else la


def effective_sigma(sigma, digits):
    """σ_eff = max(σ, a) of :func:`log_effective_sigma` (may underflow to 0.0
    for digits > 323)."""
    return math.exp(log_effective_sigma(sigma, digits))


# --------------------------------------------------------------------------
# reading numbers given to the high-precision API
# --------------------------------------------------------------------------
def read_decimal(x):
    """A parameter as an exact rational reading (for the high-precision API).

    The one convention of the package: a Python / numpy float is read as the
    *decimal* number its repr shows (``1e-4`` means 1/10000, not the nearest
    binary double 1.00000000000000004792e-4), an integer exactly, and mpmath
    or gmpy2 numbers exactly.  Returns a string or the number itself, ready
    for :func:`param_mpfr` and :func:`param_mpf`."""
    if isinstance(x, (mpmath.mpf, _MPFR)):
        return x
    if isinstance(x, numbers.Integral):
        return str(int(x))
    return repr(float(x))


# --------------------------------------------------------------------------
# validation: the one door through which public functions read numbers
# --------------------------------------------------------------------------
#
# The rule (applied by :func:`reads_numbers` to every public function and by
# the ``check_*`` helpers to every value they see):
#
# * read as they are: Python ``int`` and ``float``, numpy integers and
#   float16/32/64, :class:`mpmath.mpf` of the global context, gmpy2 ``mpfr``
#   and ``mpz``;
# * read exactly, converted at the door: an mpmath number of a private
#   ``MPContext`` (its exact value as a number of the global context, never
#   through float); a numpy long double (the float64 API computes in double:
#   it is rounded explicitly to the nearest double, exact when it holds one,
#   as ``np.longdouble(0.1)`` does; before, it leaked into numpy's long double
#   arithmetic and moved results); ``decimal.Decimal``, ``fractions.Fraction``
#   and gmpy2 ``mpq`` when they are a double exactly or the decimal that a
#   double's repr shows (the package's reading of floats: ``Decimal("0.1")``
#   is the float 0.1), else refused with a TypeError (pass an mpmath number
#   for more digits);
# * refused by name: None, bool, str, bytes, complex (of every kind),
#   containers where a number is expected, any other object (TypeError), and
#   NaN or ±inf (ValueError, from the range checks).
_REAL_KINDS = "fiu"
_MPF_BASE = mpmath.ctx_mp_python._mpf         # mpf of every mpmath context
_MPC_BASE = mpmath.ctx_mp_python._mpc
_GMPY_MPC = type(gmpy2.mpc(0))
_GMPY_MPQ = type(gmpy2.mpq(0))
_GMPY_MPZ = type(gmpy2.mpz(0))
#: types read as they are (the fast path of :func:`read_number`)
_PLAIN = frozenset({float, int, np.float64, np.float32, np.float16, np.int64,
                    np.int32, np.int16, np.int8, np.uint64, np.uint32, np.uint16,
                    np.uint8, mpmath.mpf, type(gmpy2.mpfr(0)), _GMPY_MPZ})


_INT_MAX = 2 ** 1024
#: magnitudes beyond which a failure of float64 arithmetic is blamed on the
#: value (see :func:`reads_numbers`)
_EXTREME = (1e-100, 1e100)


def _is_extreme(v):
    if isinstance(v, (bool, np.bool_, str, bytes)) or not isinstance(
            v, (numbers.Real, mpmath.mpf, _MPFR)):
        return False
    try:
        a = abs(v)
        return bool(a != 0 and (a < _EXTREME[0] or a > _EXTREME[1]))
    except (TypeError, ValueError, OverflowError):
        return False


def _is_container(v):
    """A sequence, array (not 0-d), set, mapping or range given as an argument."""
    if isinstance(v, np.ndarray):
        return v.ndim > 0
    return isinstance(v, (list, tuple, set, frozenset, dict, range, slice))


def _is_odd(v):
    """Not a real number: a string, bytes, None, a complex, another object."""
    if isinstance(v, (bool, np.bool_)):
        return True
    return not isinstance(v, (numbers.Real, mpmath.mpf, _MPFR, np.ndarray))


def _exact_float(name, x):
    """A Decimal, Fraction or mpq as the float it equals exactly, or as the
    float whose repr is its decimal (the package's reading of floats)."""
    if isinstance(x, decimal.Decimal) and not x.is_finite():
        return math.nan if x.is_nan() else math.copysign(math.inf, x)
    q = fractions.Fraction(x) if not isinstance(x, _GMPY_MPQ) else \
        fractions.Fraction(int(x.numerator), int(x.denominator))
    if abs(q) > 2 ** 1023:
        raise ValueError(f"{name} = {float(q):g}... is outside the float64 range; "
                         "pass an mpmath number")
    f = float(q)
    if fractions.Fraction(f) == q or fractions.Fraction(repr(f)) == q:
        return f
    raise TypeError(f"{name} = {x!r} cannot be read exactly as a float64 number "
                    "(nor as the decimal a float shows); pass float(...) to round it, "
                    "or an mpmath.mpf for more digits")


def read_number(name, x):
    """One value given for parameter ``name``, read by the package rule (see
    the comment above): returned unchanged, converted exactly, or refused with
    a TypeError naming ``name``.  Arrays of long double become float64 arrays;
    lists, tuples and object arrays are read element by element.  Anything
    else (bool, str, None, containers, ...) is returned as is, for the
    parameter's own check to accept (flags, names, seeds) or refuse."""
    t = type(x)
    if t is int or t is _GMPY_MPZ:
        if not -_INT_MAX < x < _INT_MAX:
            raise ValueError(f"{name} = {mpmath.nstr(mpmath.mpf(int(x)), 3)} (an integer) is "
                             "outside the valid range of numbers read as float64, "
                             "(-2^1024, 2^1024); pass an mpmath.mpf for larger values")
        return x
    if t in _PLAIN:
        return x
    if isinstance(x, np.ndarray):
        if x.dtype == np.longdouble and np.longdouble is not np.float64:
            return x.astype(np.float64)
        if x.dtype == object and x.size and any(
                type(v) not in _PLAIN for v in x.flat):
            return np.array([read_number(name, v) for v in x.flat],
                            dtype=object).reshape(x.shape)
        return x
    if isinstance(x, np.longdouble):
        return np.float64(x)
    if isinstance(x, _MPF_BASE):                 # an mpf of another context
        return mpmath.mp.make_mpf(x._mpf_)
    if isinstance(x, (decimal.Decimal, fractions.Fraction, _GMPY_MPQ)):
        return _exact_float(name, x)
    if t in (list, tuple) and any(type(v) not in _PLAIN for v in x):
        return t(read_number(name, v) for v in x)
    return x


def _hp_name(names_values):
    for name, v in names_values:
        if is_hp(v):
            return name
    return None


def _check_hp_precision(names_values):
    """mpmath's and gmpy2's global precision, which high-precision inputs are
    computed at, within :data:`MAX_DIGITS` (setting ``mpmath.mp.dps`` high must
    not bypass the bound of ``digits``)."""
    cap = digits_to_bits(MAX_DIGITS) + 64
    if mpmath.mp.prec <= cap and gmpy2.get_context().precision <= cap:
        return
    name = _hp_name(names_values)
    if name is None:
        return
    raise ValueError(f"{name} is a high-precision number and the global precision "
                     f"(mpmath.mp.dps = {mpmath.mp.dps}, gmpy2 precision = "
                     f"{gmpy2.get_context().precision} bits) is above the valid range "
                     f"of digits, [5, {MAX_DIGITS}]")


def reads_numbers(func):
    """Decorator of the public functions: every argument goes through
    :func:`read_number` under its parameter's name (so that every check and
    every error downstream sees canonical numbers), and a high-precision
    argument is refused if the global precision it would be computed at
    exceeds :data:`MAX_DIGITS`."""
    params = list(inspect.signature(func).parameters.values())
    all_names = [p.name for p in params]
    pos = [p.name for p in params if p.kind in (p.POSITIONAL_ONLY,
                                                 p.POSITIONAL_OR_KEYWORD)]
    var = next((p.name for p in params if p.kind == p.VAR_POSITIONAL), "args")
    # flags: the parameters whose default is True or False take only a bool
    # (an integer such as 2**53 + 1 would otherwise pass as "true")
    flags = {p.name for p in params if isinstance(p.default, bool)}

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        # watched: the outermost public call of a thread, with mpmath inputs
        # and without digits= (the other calls never read mpmath's precision;
        # the package's own inner calls follow their caller's rule)
        if _OUTER.get():
            return _wrapped(*args, **kwargs)
        token = _OUTER.set(True)
        if kwargs.get("digits") is not None or not (is_mp(*args) or is_mp(*kwargs.values())):
            try:
                return _wrapped(*args, **kwargs)
            finally:
                _OUTER.reset(token)
        prec0 = mpmath.mp.prec
        try:
            out = _wrapped(*args, **kwargs)
        except PrecisionChanged:
            raise
        except Exception:
            if mpmath.mp.prec != prec0:
                raise PrecisionChanged(func.__name__, prec0) from None
            raise
        finally:
            _OUTER.reset(token)
        if mpmath.mp.prec != prec0:
            raise PrecisionChanged(func.__name__, prec0)
        return out

    def _wrapped(*args, **kwargs):
        named = []
        if args:
            args = tuple(read_number(pos[i] if i < len(pos) else var, a)
                         for i, a in enumerate(args))
            named.extend(zip(pos, args))
        if kwargs:
            kwargs = {k: read_number(k, v) for k, v in kwargs.items()}
            named.extend(kwargs.items())
        if flags:
            for k, v in named:
                if k in flags and not isinstance(v, (bool, np.bool_)):
                    raise TypeError(f"{k} must be True or False, got {_fmt_any(v)}")
        _check_hp_precision(named)
        try:
            return func(*args, **kwargs)
        except (OverflowError, ZeroDivisionError, FloatingPointError) as exc:
            # the last line of defence for extreme values (below 1e-100 or
            # above 1e100, where float64 arithmetic overflows or divides by an
            # underflowed 0): a ValueError naming them.  With ordinary values
            # the error is a bug and goes through unchanged.
            ext = [(k, v) for k, v in named if _is_extreme(v)]
            if not ext:
                raise
            given = ", ".join(f"{k} = {_fmt_any(v)}" for k, v in ext)
            want = "; ".join(f"{k} must be {_expected(k)}" for k, _ in ext)
            raise ValueError(f"{func.__name__}: {given} is outside the range this "
                             f"function computes in float64 ({type(exc).__name__}: "
                             f"{exc}); use values between 1e-100 and 1e100 in "
                             f"magnitude ({want})") from exc
        except (TypeError, ValueError) as exc:
            # an error from deep inside (numpy, math) that names no parameter:
            # blame the arguments that can cause it, containers where the
            # function reads a number first, then extreme values, then
            # strings and other non-numbers.  Without such an argument the
            # error is a bug and goes through unchanged.
            msg = str(exc)
            if any(n in msg for n in all_names):
                raise
            ext = ([(k, v) for k, v in named if _is_container(v)]
                   or [(k, v) for k, v in named if _is_extreme(v)]
                   or [(k, v) for k, v in named if _is_odd(v)])
            if not ext:
                raise
            given = ", ".join(f"{k} = {_fmt_any(v)}" for k, v in ext)
            want = "; ".join(f"{k} must be {_expected(k)}" for k, _ in ext)
            raise type(exc)(f"{func.__name__}: {given} is outside the valid arguments "
                            f"of this function: {want} ({type(exc).__name__}: {msg})") from exc
    wrapper.reads_numbers = True
    return wrapper


#: inside a public call (see :func:`reads_numbers`), per thread
_OUTER = contextvars.ContextVar("clarinet_core_watched_call", default=False)


class PrecisionChanged(RuntimeError):
    """mpmath's process-wide precision changed during a call computed at it
    (mpmath inputs without ``digits``): another thread set it.  Pass ``digits``
    in threads (see the module docstring, "Precision is local")."""

    def __init__(self, func, prec):
        super().__init__(
            f"{func}: mpmath's precision changed from {prec} bits while the call "
            "computed at it (mpmath's precision is shared by every thread of the "
            "process); in threads, pass digits=, which is local to the thread")


#: what the last line of defence of :func:`reads_numbers` says a parameter
#: must be, by name (the model's own ranges; a function may narrow them, and
#: its own check says so first)
EXPECTED = {
    "zeta": "a real number in (0, 1)",
    "lam": "a real number in (0, 1]",
    "eps": "a real number in (0, 1)",
    "sigma": "a real number in [0, 1e300]",
    "gamma": "a real number, or an array of them (a mouth pressure: in [0, 1] for "
             "the thresholds and ramps)",
    "gamma0": "a real number in [0, 1]",
    "gamma_M": "a real number in [0, 1]",
    "x": "a real number, or an array of them",
    "x0": "a real number in [-10, 10]",
    "digits": f"None or an integer in [5, {MAX_DIGITS}]",
    "order": f"an integer in [0, {MAX_ORDER}]",
    "n_iter": f"an integer in [1, {MAX_N_ITER}]",
}


def _expected(name):
    return EXPECTED.get(name, "a real number, or an array of real numbers of one shape")


def _reject_type(name, x):
    if x is None:
        raise TypeError(f"{name} must be a real number, got None")
    if isinstance(x, (bool, np.bool_)):
        raise TypeError(f"{name} must be a real number, got the bool {x!r}")
    if isinstance(x, (str, bytes)):
        raise TypeError(f"{name} must be a real number, got the string {x!r}")
    if isinstance(x, (complex, np.complexfloating, _MPC_BASE, _GMPY_MPC)):
        raise TypeError(f"{name} must be a real number, got the complex {x!r}")


def _values(x, name="value"):
    """The values of a scalar or array parameter, type-checked: floats, or
    mpmath numbers (compared exactly, never rounded to float64)."""
    _reject_type(name, x)
    x = read_number(name, x)
    if isinstance(x, mpmath.mpf):
        return [x]
    if isinstance(x, _MPFR):
        return [to_mpf(x) if gmpy2.is_finite(x) else float(x)]
    if isinstance(x, numbers.Integral) and not isinstance(x, np.ndarray):
        # exact for every size: an int beyond float64 is compared as an mpf
        return [float(x)] if abs(x) < 2 ** 1000 else [mpmath.mpf(int(x))]
    if isinstance(x, numbers.Real) and not isinstance(x, np.ndarray):
        return [float(x)]
    if not isinstance(x, (list, tuple, np.ndarray)):
        raise TypeError(f"{name} must be a real number, got {type(x).__name__} {x!r:.60}")
    if isinstance(x, (list, tuple)) and any(
            isinstance(v, (mpmath.mpf, _MPFR)) or type(v) not in _PLAIN for v in x):
        out = []
        for v in x:
            out.extend(_values(v, name))
        return out
    try:
        arr = np.asarray(x) if not isinstance(x, np.ndarray) else x
    except (ValueError, TypeError):
        raise TypeError(f"{name} must be real numbers (a scalar or a regular array), "
                        f"got {type(x).__name__}") from None
    if arr.dtype == object:
        out = []
        for v in arr.ravel():
            if isinstance(v, (list, tuple, np.ndarray)):
                raise TypeError(f"{name} must be real numbers (a scalar or a regular "
                                "array), got a ragged sequence")
            out.extend(_values(v, name))
        return out
    if arr.dtype.kind not in _REAL_KINDS:
        kind = {"b": "bool", "c": "complex", "U": "string", "S": "bytes"}.get(
            arr.dtype.kind, str(arr.dtype))
        raise TypeError(f"{name} must be real numbers, got an array of {kind}")
    return arr.astype(float).ravel()


def _fmt_any(v):
    try:
        return mpmath.nstr(v if isinstance(v, mpmath.mpf) else to_mpf(v), 8) \
            if isinstance(v, (mpmath.mpf, _MPFR)) else f"{v!r:.40}"
    except (TypeError, ValueError):
        return f"{v!r:.40}"


def _fmt(v):
    return mpmath.nstr(v, 8) if isinstance(v, mpmath.mpf) else repr(float(v))


def check_range(name, value, lo=-math.inf, hi=math.inf, lo_open=False,
                hi_open=False):
    """Raise ``ValueError`` naming ``name`` unless lo <= value <= hi.

    Works on scalars (float, numpy, mpmath, gmpy2) and arrays; NaN and ±inf
    are always rejected; None, bool, str and complex raise ``TypeError``.
    mpmath numbers are compared exactly (``mpf('1e-400') > 0``).
    """
    vals = _values(value, name)
    lb = "(" if lo_open else "["
    rb = ")" if hi_open else "]"
    rng = f"{lb}{lo:g}, {hi:g}{rb}"
    if isinstance(vals, np.ndarray):
        bad = ~np.isfinite(vals) | (vals < lo) | (vals > hi)
        if lo_open:
            bad |= vals == lo
        if hi_open:
            bad |= vals == hi
        if bad.any():
            raise ValueError(f"{name} = {_fmt(vals[bad][0])} is outside the "
                             f"valid range {rng}")
        return value
    for v in vals:
        fin = mpmath.isfinite(v) if isinstance(v, mpmath.mpf) else math.isfinite(v)
        if (not fin or v < lo or v > hi or (lo_open and v == lo)
                or (hi_open and v == hi)):
            raise ValueError(f"{name} = {_fmt(v)} is outside the valid range {rng}")
    return value


def check_zeta(zeta):
    """ζ (embouchure parameter) must lie in the open interval (0, 1)."""
    return check_range("zeta", zeta, 0.0, 1.0, lo_open=True, hi_open=True)


def check_lam(lam):
    """λ (reflection coefficient of the wave relation y_n = -λ x_{n-1}): one
    real number in (0, 1] (the theory takes one resonator at a time)."""
    _reject_type("lam", lam)
    if np.ndim(lam) != 0:
        raise TypeError(f"lam must be a scalar in (0, 1], got an array of shape "
                        f"{np.shape(lam)} (one resonator at a time)")
    return check_range("lam", lam, 0.0, 1.0, lo_open=True)


def is_lossless(lam):
    """True for λ = 1 (after :func:`check_lam`): the article's resonator, where
    the theory functions use their exact λ = 1 specialisations."""
    if type(lam) in (float, int) and lam == 1:     # the default (bool excluded)
        return True
    check_lam(lam)
    return bool(lam == 1)


def is_mpfr(*values) -> bool:
    """True if any value is a gmpy2 number (or an object array / list of them)."""
    for v in values:
        if isinstance(v, _MPFR):
            return True
        if isinstance(v, np.ndarray) and v.dtype == object and v.size:
            if isinstance(v.flat[0], _MPFR):
                return True
        if isinstance(v, (list, tuple)) and v and isinstance(v[0], _MPFR):
            return True
    return False


def is_hp(*values) -> bool:
    """True if any value is a high-precision number (mpmath or gmpy2)."""
    return is_mp(*values) or is_mpfr(*values)


def param_reader(*values):
    """The reader of parameters for the high-precision numbers among ``values``:
    :func:`param_mpfr` (the current gmpy2 context precision) when they are
    gmpy2 numbers and none is an mpmath number, else :func:`param_mpf`
    (mpmath's current precision, read and never changed)."""
    return param_mpfr if is_mpfr(*values) and not is_mp(*values) else param_mpf


def sqrt_of(x):
    """The square root for the number type of ``x`` (gmpy2, mpmath or float)."""
    if isinstance(x, _MPFR):
        return gmpy2.sqrt
    if isinstance(x, mpmath.mpf):
        return mpmath.sqrt
    return math.sqrt


def local_bits(digits):
    """A gmpy2 context of ``digits`` decimal digits (the binary precision that
    ``mpmath.workdps(digits)`` would set), local to the thread and the block:
    high-precision parts run inside it on gmpy2 numbers and convert their
    results to mpmath exactly (:func:`to_mpf`); no global precision changes."""
    return gmpy2.context(gmpy2.get_context(), precision=digits_to_bits(digits))


def check_positive(name, value):
    """A real parameter ``name`` > 0."""
    return check_range(name, value, 0.0, math.inf, lo_open=True)


def check_sigma(sigma):
    """σ (noise level) must be a real number in [0, 1e300] (the uniform noise
    of level σ spans 2√3σ, finite below about 5e307)."""
    return check_range("sigma", sigma, 0.0, 1e300)


def check_int(name, value, lo, hi, what=""):
    """An integer parameter in [lo, hi] (numpy integers accepted, bool not)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} = {value!r} must be an integer in [{lo}, {hi}]{what}")
    if not lo <= value <= hi:
        raise ValueError(f"{name} = {value!r} is outside the valid range: an "
                         f"integer in [{lo}, {hi}]{what}")
    return int(value)


def check_digits(digits):
    """``digits`` (working precision): None for float64, or an integer in
    [5, :data:`MAX_DIGITS`]."""
    if digits is None:
        return None
    return check_int("digits", digits, 5, MAX_DIGITS, " (or None for float64)")


def check_order(order):
    """Order of a series: an integer in [0, :data:`MAX_ORDER`]."""
    return check_int("order", order, 0, MAX_ORDER)


def check_n_iter(n_iter, name="n_iter"):
    """A number of iterations: an integer in [1, :data:`MAX_N_ITER`]."""
    return check_int(name, n_iter, 1, MAX_N_ITER)


def check_noise_on(noise_on):
    """``noise_on``: ``"gamma"`` (noise on the mouth pressure) or ``"x"``."""
    if not isinstance(noise_on, str) or noise_on not in ("gamma", "x"):
        raise ValueError(f"noise_on = {noise_on!r} is outside the valid range: "
                         "'gamma' or 'x'")
    return noise_on


def log_abs(name, w):
    """ln|w| of a finite, non-zero scalar (float, numpy or mpmath: an mpmath
    number below the float64 range, e.g. mpf('1e-400'), is not taken as 0)."""
    _reject_type(name, w)
    if np.ndim(w) != 0:
        raise TypeError(f"{name} must be a scalar")
    check_range(name, w)
    if isinstance(w, (mpmath.mpf, MPFR)):
        v = w if isinstance(w, mpmath.mpf) else to_mpf(w)
        if v == 0:
            raise ValueError(f"|{name}| = 0 is outside the valid range (0, inf)")
        return float(mpmath.log(abs(v)))
    if float(w) == 0:
        raise ValueError(f"|{name}| = 0.0 is outside the valid range (0, inf)")
    return math.log(abs(float(w)))


def check_array(name, x, ndim=None, allow_inf=False):
    """A real array parameter (finite unless ``allow_inf``; NaN never)."""
    _reject_type(name, x)
    if ndim is not None and np.ndim(x) != ndim:
        raise ValueError(f"{name} must be a {ndim}-D array (got shape {np.shape(x)})")
    vals = _values(x, name)
    arr = np.asarray([float(v) for v in vals]) if not isinstance(vals, np.ndarray) else vals
    bad = np.isnan(arr) if allow_inf else ~np.isfinite(arr)
    if bad.any():
        raise ValueError(f"{name} contains {arr[bad][0]!r}, outside the valid range "
                         + ("(no NaN)" if allow_inf else "[-inf, inf] (finite values)"))
    return x


def check_seed(seed, name="seed"):
    """A seed of numpy's generator: None, an integer >= 0, a
    ``numpy.random.SeedSequence`` or a ``Generator`` (refused otherwise even
    when no noise is drawn, so that a typo does not pass unnoticed)."""
    if seed is None or isinstance(seed, (np.random.SeedSequence, np.random.Generator,
                                         np.random.BitGenerator)):
        return seed
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, numbers.Integral):
        raise TypeError(f"{name} = {seed!r:.60} must be None, an integer >= 0, a "
                        "numpy SeedSequence or a Generator")
    if seed < 0:
        raise ValueError(f"{name} = {seed!r} is outside the valid range: an integer >= 0")
    return int(seed)


# --------------------------------------------------------------------------
# the work budget: an expensive call estimates its cost before it starts
# --------------------------------------------------------------------------
#: default work budget, in digit-steps (iterations × decimal digits of the
#: working precision, float64 counted as 16 digits): 10^9 is about a minute
#: of a high-precision run (10^5 steps at 10,000 digits, 10^6 at 1,000)
WORK_BUDGET = 1e9
#: default memory budget of one call, in bytes (the arrays it would allocate)
MEMORY_BUDGET = 2 * 2 ** 30
#: the environment variable that multiplies both budgets (e.g. ``10``, or ``inf``)
BUDGET_ENV = "CLARINET_WORK_BUDGET"


def work_budget(budget=None):
    """The factor applied to :data:`WORK_BUDGET` and :data:`MEMORY_BUDGET`:
    ``budget`` if given (a keyword of the expensive functions), else the
    environment variable ``CLARINET_WORK_BUDGET``, else 1."""
    if budget is None:
        env = os.environ.get(BUDGET_ENV)
        if env is None or env.strip() == "":
            return 1.0
        try:
            budget = float(env)
        except ValueError:
            raise ValueError(f"{BUDGET_ENV} = {env!r} must be a number > 0 (a factor "
                             "of the default budgets)") from None
        name = BUDGET_ENV
    else:
        name = "budget"
        _reject_type(name, budget)
        if not isinstance(budget, numbers.Real):
            raise TypeError(f"budget = {budget!r:.60} must be a number > 0")
        budget = float(budget)
    if not budget > 0:
        raise ValueError(f"{name} = {budget!r} is outside the valid range (0, inf]")
    return budget


def _bytes(n):
    for unit, size in (("GiB", 2 ** 30), ("MiB", 2 ** 20), ("KiB", 2 ** 10)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n:.0f} B"


def check_work(what, params, work=0.0, memory=0.0, budget=None, unit="digit-steps"):
    """Refuse a call whose estimated ``work`` (in ``unit``) or ``memory``
    (bytes) exceeds the budget (:func:`work_budget`), with a ValueError that
    names the parameters (``params``: the names and values the estimate
    comes from), the estimate and how to raise the budget."""
    factor = work_budget(budget)
    wmax, mmax = WORK_BUDGET * factor, MEMORY_BUDGET * factor
    if work <= wmax and memory <= mmax:
        return
    given = ", ".join(f"{k} = {v!r}" for k, v in params.items())
    if work > wmax:
        est = f"about {work:.3g} {unit}, above the work budget of {wmax:.3g}"
    else:
        est = f"about {_bytes(memory)} of memory, above the budget of {_bytes(mmax)}"
    raise ValueError(f"{what}: {given} needs {est}; lower {' or '.join(params)}, or "
                     f"raise the budget (keyword budget=<factor> or the environment "
                     f"variable {BUDGET_ENV}=<factor>)")


def hp_bytes(digits):
    """Bytes of one stored number at ``digits`` decimal digits (None: float64):
    the mantissa plus the object's overhead (mpmath.mpf, about 100 bytes)."""
    if digits is None:
        return 8
    return digits_to_bits(digits) / 8 + 100
