"""Numerical back-ends and input validation shared by all modules.

Three kinds of numbers flow through :mod:`clarinet_core`:

* float64 numpy arrays (vectorised, broadcasting over every argument);
* Python / numpy float scalars, computed with :mod:`math` in scalar loops;
* arbitrary-precision numbers: :class:`mpmath.mpf` at the public boundary, and
  :class:`gmpy2.mpfr` (the MPFR library, mpmath's own fast back-end) inside the
  long simulation loops.

The physics (the closed-form map, the fixed point, ...) is written once against
a small "ops" namespace, so that the same formula serves all three.
"""
from __future__ import annotations

import math
import numbers
from types import SimpleNamespace

import gmpy2
import mpmath
import numpy as np

__all__ = [
    "check_zeta", "check_positive", "check_range", "check_digits",
    "check_order", "check_n_iter", "check_sigma", "is_mp", "MATH_OPS",
    "MPMATH_OPS", "gmpy2_ops", "to_mpf", "to_mpfr", "param_mpfr", "digits_to_bits",
]


def _mp_cbrt(x):
    """Real cube root for mpmath numbers (mpmath.cbrt is complex for x < 0)."""
    return -mpmath.cbrt(-x) if x < 0 else mpmath.cbrt(x)


def _clip1(x):
    return -1 if x < -1 else (1 if x > 1 else x)


MATH_OPS = SimpleNamespace(sqrt=math.sqrt, cbrt=math.cbrt, cos=math.cos,
                           acos=math.acos, log=math.log, exp=math.exp,
                           pi=math.pi, clip1=_clip1, one=1.0, name="math")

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

    mpmath numbers convert exactly; floats are read as their decimal repr
    (``1e-4`` means 1/10000, not the nearest binary double), the convention of
    every high-precision path of the package.
    """
    return to_mpfr(x) if isinstance(x, mpmath.mpf) else gmpy2.mpfr(str(x))


def to_mpf(x):
    """Exact conversion gmpy2.mpfr -> mpmath.mpf."""
    if isinstance(x, mpmath.mpf):
        return x
    if gmpy2.is_zero(x):
        return mpmath.mpf(0)
    man, exp = x.as_mantissa_exp()
    return mpmath.mpf((int(man), int(exp)))


_MPFR = type(gmpy2.mpfr(0))


# --------------------------------------------------------------------------
# validation
# --------------------------------------------------------------------------
def _values(x):
    if isinstance(x, np.ndarray) and x.dtype == object:
        return [float(v) for v in x.ravel()]
    if isinstance(x, (mpmath.mpf, _MPFR)):
        return [float(x)]
    arr = np.asarray(x, dtype=float)
    return arr.ravel()


def check_range(name, value, lo=-math.inf, hi=math.inf, lo_open=False,
                hi_open=False):
    """Raise ``ValueError`` naming ``name`` unless lo <= value <= hi.

    Works on scalars (float or mpmath) and arrays; NaN is always rejected.
    """
    vals = np.asarray(_values(value), dtype=float)
    bad = ~np.isfinite(vals) | (vals < lo) | (vals > hi)
    if lo_open:
        bad |= vals == lo
    if hi_open:
        bad |= vals == hi
    if bad.any():
        first = vals[bad][0]
        lb = "(" if lo_open else "["
        rb = ")" if hi_open else "]"
        raise ValueError(f"{name} = {first!r} is outside the valid range "
                         f"{lb}{lo:g}, {hi:g}{rb}")
    return value


def check_zeta(zeta):
    """ζ (embouchure parameter) must lie in the open interval (0, 1)."""
    return check_range("zeta", zeta, 0.0, 1.0, lo_open=True, hi_open=True)


def check_positive(name, value):
    return check_range(name, value, 0.0, math.inf, lo_open=True)


def check_sigma(sigma):
    return check_range("sigma", sigma, 0.0, math.inf)


def check_digits(digits):
    if digits is None:
        return None
    if not isinstance(digits, numbers.Integral) or digits < 5:
        raise ValueError(f"digits = {digits!r} is outside the valid range: an "
                         "integer >= 5 (or None for float64)")
    return int(digits)


def check_order(order):
    if not isinstance(order, numbers.Integral) or order < 0:
        raise ValueError(f"order = {order!r} is outside the valid range: an "
                         "integer >= 0")
    return int(order)


def check_n_iter(n_iter):
    if not isinstance(n_iter, numbers.Integral) or n_iter < 1:
        raise ValueError(f"n_iter = {n_iter!r} is outside the valid range: an "
                         "integer >= 1")
    return int(n_iter)
