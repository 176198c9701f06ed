"""The recipe of Fig. 6 of the article (§4, Fig. algo), the "actual envelope" (§5)
and the observed threshold, for the lossless and the lossy resonator.

:func:`predict_envelope` follows the flowchart of Fig. 6 of the article:

1. ``N_lin`` explicit iterations of the map until ``|w_n| < ε`` and
   ``γ_n > γ_ss`` (§4.1, Eq. (23) of the article);
2. growing phase ``N_lin <= n <= M``: ``w̃⁻`` from Eq. (24) of the article,
   or Eq. (25) of the article when noise or limited precision
   dominates; both are combined as ``sqrt(A + B)`` in the spirit of Eq. (16) of the article;
3. at ``n = M`` the reference changes from φ_ε to x*(γ_M): ``w⁺_M`` from
   Eq. (27) of the article, or Eq. (28) when
   ``w̃⁻(γ_M) ≪ |φ_ε(γ_M) - x*(γ_M)|``;
4. static phase ``n > M``: ``w̃⁺_n = |w⁺_M| |G'(x*(γ_M))|^{n-M}`` (Eq. (26)).

With a reflection coefficient λ < 1 (``y_n = -λ x_{n-1}``, chapter
"Frequency-independent losses") every step uses its lossy counterpart: the
lossy map, φ_ε, x*, γ_ss and γ_st, the lossy Ĩ, its curvature Ĩ''(γ_st) in
place of 3√3ζ in Eq. (25), and the lossy slope in Eq. (26).  Without
``gamma_M`` the ramp does not stop and the recipe is steps 1–2 up to the end
of the run.

The predicted envelope carries its onset (:mod:`clarinet_core.theory.onset`): the
first n past N_lin and γ_st where it exceeds the macroscopic level.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import gmpy2
import mpmath
import numpy as np

from clarinet_core.numerics.arith import (reads_numbers, MAX_N_ITER, check_array, check_digits,
                                          check_int, check_lam, check_n_iter,
                                          check_noise_on, check_order, check_positive,
                                          check_range, check_sigma, check_zeta,
                                          digits_to_bits, log_effective_sigma,
                                          param_mpfr, to_mpf)
from clarinet_core.numerics.conventions import W_MACRO
from clarinet_core.theory.envelope import I_tilde, _curvature
from clarinet_core.theory.fixed_point import dG_fixed, fixed_point, gamma_ss, gamma_st
from clarinet_core.theory.invariant import (_series_mpfr, invariant_curve,
                                            invariant_curve_grid)
from clarinet_core.model.raman import G
from clarinet_core.theory.noise import log_B_gamma_noise
from clarinet_core.theory.onset import Onset, envelope_level, first_above, pressure_jump
from clarinet_core.model.profiles import (_ramp_mpfr, interruption_index,
                                          last_step_below, ramp_profile)
from clarinet_core.model.simulation import GUARD_BITS, simulate

__all__ = ["Prediction", "predict_envelope", "reference_curve", "actual_envelope",
           "ramp_actual_envelope", "observed_onset", "observed_threshold",
           "simulated_onset", "threshold_iteration", "EQ141_RATIO"]

#: w̃⁻(γ_M) < EQ141_RATIO :math:`|φ - x*|` counts as "≪" (Eq. (28) of the article instead of Eq. (27))
EQ141_RATIO = 0.1
#: ln of the largest float64 (about 709.78): beyond it exp() overflows
_LOG_FLOAT_MAX = math.log(np.finfo(float).max)

#: marks "not given" for the deprecated positional arguments
_OLD = object()



# --------------------------------------------------------------------------
# pieces shared with the profile recipe (clarinet_core.theory.attacks.predict_profile)
# --------------------------------------------------------------------------
def _n_lin(w_exp, rate, gamma, g_ss, default):
    """Step 1 of Fig. 6 of the article: the first n with ``|w_n| <`` the rate
    (ε, or the local rate of a profile) and ``γ_n > γ_ss``; ``default`` if none."""
    ok = np.nonzero((w_exp < rate) & (gamma > g_ss))[0]
    return int(ok[0]) if ok.size else default


def _envelope(log_A, log_B):
    """ln sqrt(A + B) from ln A and ln B (Eq. (16) of the article: the
    deterministic and the noise variance add)."""
    return 0.5 * np.logaddexp(log_A, log_B)


def _prediction_onset(log_w, gamma, start, level):
    """Onset of a predicted envelope: the first n >= ``start`` where ln w̃
    exceeds ln(level) (:func:`clarinet_core.theory.onset.envelope_level`)."""
    return envelope_level(log_w, level, gamma=gamma, start=min(int(start), len(log_w)),
                          log=True)


@dataclass
class Prediction:
    """Result of :func:`predict_envelope`.

    Attributes
    ----------
    n, gamma : ndarray
        Iteration numbers 0..N and nominal γ_n.
    log_w : ndarray
        Natural log of the predicted envelope (explicit :math:`|w_n|` for n < N_lin).
    N_lin : int
        Explicit iterations (step 1 of Fig. 6 of the article).
    M : int or None
        Interruption index (first n with γ_n = γ_M); None for a ramp that
        does not stop (``gamma_M=None``).
    growing_branch : str
        ``"WfunctionPl"`` (Eq. (24) of the article) or ``"rec-noise"``
        (Eq. (25)): the term that dominates at γ_M (at the end of a plain ramp).
    static_branch : str
        ``"eq14"`` (Eq. (27) of the article) or ``"eq141"`` (Eq. (28)); ``"none"``
        for a plain ramp.
    log_w_minus_M, gap_M, w_plus_M : float
        ln w̃⁻(γ_M), φ_ε(γ_M) - x*(γ_M), and w⁺_M (NaN for a plain ramp).
    sigma_eff : float
        Noise level on x used in Eq. (25) of the article: max(σ, precision a)
        with ``noise_on="x"``, the precision a alone with ``noise_on="gamma"``.
    noise_on : str
        Where σ entered ("gamma" or "x").
    lam : float
        Reflection coefficient λ of the resonator.
    onset : :class:`clarinet_core.theory.onset.Onset`
        Where the predicted envelope first exceeds ``onset.level`` (default
        ``W_MACRO``) past N_lin and γ_st: ``onset.reached``, ``onset.n``,
        ``onset.gamma`` (the last two raise if the level is not reached within
        the run).
    """
    n: np.ndarray
    gamma: np.ndarray
    log_w: np.ndarray
    N_lin: int
    M: object
    growing_branch: str
    static_branch: str
    log_w_minus_M: float
    gap_M: float
    w_plus_M: float
    sigma_eff: float
    explicit: np.ndarray = field(repr=False, default=None)
    noise_on: str = "gamma"
    lam: float = 1.0
    onset: Onset = None

    @property
    def log10_w(self):
        return self.log_w / math.log(10)

    @property
    def n_onset(self):
        """``onset.n``: first n where the envelope exceeds the level (raises if never)."""
        return self.onset.n

    @property
    def gamma_onset(self):
        """``onset.gamma``: γ there (raises if never)."""
        return self.onset.gamma


@reads_numbers
def predict_envelope(zeta, eps, gamma0, x0, gamma_M=None, *, lam=1.0, sigma=0.0,
                     noise_on="gamma", digits=None, n_iter=None, order=8, n_after=80,
                     level=W_MACRO):
    """Predicted envelope of a ramp, interrupted or not (§4, Fig. 6 of the article).

    Parameters
    ----------
    zeta : float
        ζ in (0, 1).
    eps : float
        ε > 0.
    gamma0 : float
        γ_0 in (0, γ_M) (in (0, 1 - ε) for a plain ramp).
    x0 : float
        Initial x_0.
    gamma_M : float, optional
        Plateau γ_M in (γ_st(ζ, λ), 1 - ε] (Eq. (22) of the article).  None:
        the ramp does not stop (Eq. (7)); the prediction is the explicit
        iterations and the growing phase up to ``n_iter``.
    lam : float, keyword-only
        Reflection coefficient λ ∈ (0, 1] per round trip, ``y_n = -λ x_{n-1}``
        (1, the default: the article's lossless resonator); chapter
        "Frequency-independent losses".
    sigma : float, keyword-only
        Noise level (0: deterministic).
    noise_on : {"gamma", "x"}, keyword-only
        Where the noise σ enters.  "gamma" is the default of every simulation
        and prediction of the package (:func:`clarinet_core.simulate`,
        :func:`clarinet_core.theory.attacks.predict_profile`, ...): the article's §5.3.
        On x: Eq. (25) of the article with σ_eff = max(σ, a).  On γ: the
        precision a still acts on x, and σ enters through the γ-noise integral
        of §5.3 (:func:`clarinet_core.theory.noise.log_B_gamma_noise`, each sample
        weighted by (∂G/∂γ)²); the two variances add.
    digits : int, keyword-only, optional
        Precision of the explicit iterations and of the modelled system;
        ``10**-digits`` acts as noise in Eq. (25).  None: float64.
    n_iter : int, keyword-only, optional
        Last iteration N (default ``M + n_after``; for a plain ramp the last n
        with ``γ_n <= 1 - ε``).
    order : int, keyword-only
        Terms of the invariant-curve series (the article uses 8).
    n_after : int, keyword-only
        Iterations after M (default length of the prediction).
    level : float, keyword-only
        Macroscopic level of the onset (default ``W_MACRO`` = 0.1).

    Returns
    -------
    Prediction
        With ``onset`` (:class:`clarinet_core.theory.onset.Onset`).

    Raises
    ------
    ValueError
        Naming ``lam`` for λ outside (0, 1], ``gamma_M`` at or below
        γ_st(ζ, λ); naming ``noise_on`` for λ < 1 with σ > 0 on γ when the
        installed :func:`clarinet_core.theory.noise.log_B_gamma_noise` has no lossy
        form.

    Notes
    -----
    At λ = 1 the values are those of the lossless recipe bit for bit
    (``tests/test_recipe_unified.py`` holds them).  The former positional
    options (``sigma, n_iter, digits, order, n_after`` after ``gamma_M``) are
    keyword-only.
    """
    check_zeta(zeta)
    check_positive("eps", eps)
    check_sigma(sigma)
    digits = check_digits(digits)
    check_noise_on(noise_on)
    check_range("x0", x0, -10.0, 10.0)
    check_order(order)
    check_positive("level", level)
    n_after = check_int("n_after", n_after, 1, MAX_N_ITER)
    la = float(check_lam(lam))
    e, z = float(eps), float(zeta)
    g_st = float(gamma_st(z, lam=la))
    if not g_st < 1.0:
        raise ValueError(f"lam = {lam!r}: the static threshold γ_st(ζ, λ) = {g_st:.6g} "
                         "is not below 1, there is no oscillation to predict")
    # ε first: a step too large for any ramp below 1 (or, interrupted, for
    # any plateau between γ_st and 1 - ε) is a bad ε, not a bad γ_0 or γ_M
    check_range("eps", eps, 0.0, 1.0 if gamma_M is None else 1.0 - g_st,
                lo_open=True, hi_open=True)
    if gamma_M is None:
        check_range("gamma0", gamma0, 0.0, 1.0 - e, lo_open=True, hi_open=True)
        N = last_step_below(1.0 - e, e, gamma0) if n_iter is None else check_n_iter(n_iter)
        if float(gamma0) + N * e > 1.0 - e + 1e-12:
            raise ValueError(f"n_iter = {N}: γ_N + ε = {float(gamma0) + (N + 1) * e:.6g} "
                             "exceeds 1 (the ramp must stay below the closing pressure)")
        M = None
        last = N
    else:
        check_range("gamma_M", gamma_M, g_st, 1.0 - e, lo_open=True)
        check_range("gamma0", gamma0, 0.0, float(gamma_M), lo_open=True)
        M = interruption_index(e, gamma0, gamma_M)
        N = M + n_after if n_iter is None else check_n_iter(n_iter)
        if N <= M:
            raise ValueError(f"n_iter = {N} must exceed M = {M}")
        last = M
    gam = ramp_profile(e, gamma0, N, gamma_M)
    if gam.dtype == object:         # high-precision γ_0 or γ_M: the recipe is float64
        gam = np.array([float(v) for v in gam])
    # 1. explicit iterations, until |w_n| < ε beyond γ_ss
    _, x = simulate(z, e, gamma0, x0, last, gamma_M=gamma_M, digits=digits, lam=la)
    x = np.array([float(v) for v in x]) if digits else x
    phi = np.asarray(invariant_curve(gam[:last + 1], z, e, order, lam=la), float)
    w_exp = np.abs(x - phi)
    N_lin = _n_lin(w_exp, e, gam[:last + 1], float(gamma_ss(z, lam=la)), last)
    log_w = np.empty(N + 1)
    explicit = np.zeros(N + 1, bool)
    explicit[:N_lin] = True
    with np.errstate(divide="ignore"):
        log_w[:N_lin] = np.log(w_exp[:N_lin])
    # 2. growing phase
    # noise on x (Eq. (25) of the article): σ and the precision a (noise_on="x"), or a
    # alone (noise_on="gamma", σ then enters through the γ-noise integral)
    on_x = sigma if noise_on == "x" else 0.0
    log_sig = log_effective_sigma(on_x, digits)      # precision acts as noise
    sig = math.exp(log_sig)
    nn = np.arange(N_lin, last + 1)
    # γ_n + ε <= 1 on the grid; the clip only absorbs the rounding of γ_0 + nε
    It = np.asarray(I_tilde(np.minimum(gam[nn] + e, 1.0), z, lam=la))
    I_lin = float(I_tilde(min(gam[N_lin] + e, 1.0), z, lam=la))
    with np.errstate(divide="ignore"):
        log_det = math.log(max(w_exp[N_lin], 1e-300)) + (It - I_lin) / e
    log_noise = (log_sig + 0.25 * math.log(math.pi / (_curvature(z, la) * e))
                 + It / e)                                     # Eq. (25)
    log_noise = np.where(gam[nn] >= g_st, log_noise, log_sig)
    if noise_on == "gamma" and sigma > 0:
        gq = np.clip(gam[nn], float(gamma0), 1.0 - 2 * e)
        kw = {} if la == 1 else {"lam": la}
        log_g = 0.5 * np.asarray(log_B_gamma_noise(gq, z, e, gamma0, sigma, **kw), float)
        log_noise = np.logaddexp(log_noise, log_g)
    log_w[N_lin:last + 1] = _envelope(2 * log_det, 2 * log_noise)
    growing = "WfunctionPl" if log_det[-1] >= log_noise[-1] else "rec-noise"
    if M is None:
        onset = _prediction_onset(log_w, gam, max(N_lin, int(np.searchsorted(gam, g_st))),
                                  level)
        return Prediction(n=np.arange(N + 1), gamma=gam, log_w=log_w, N_lin=N_lin,
                          M=None, growing_branch=growing, static_branch="none",
                          log_w_minus_M=math.nan, gap_M=math.nan, w_plus_M=math.nan,
                          sigma_eff=sig, explicit=explicit, noise_on=noise_on, lam=la,
                          onset=onset)
    # 3. change of reference at n = M
    lwm = float(log_w[M])
    gap = float(invariant_curve(float(gamma_M), z, e, order, lam=la)
                - fixed_point(float(gamma_M), z, lam=la))
    if gap != 0 and lwm < math.log(EQ141_RATIO * abs(gap)):   # gap = 0 at order 0
        branch, wp = "eq141", abs(gap)                         # Eq. (28)
        log_wp = math.log(wp)
    elif lwm < _LOG_FLOAT_MAX:
        branch, wp = "eq14", abs(math.exp(lwm) + gap)          # Eq. (27)
        log_wp = math.log(wp)
    else:
        # a small ε lets the envelope reach exp(1000) and more in log space:
        # Eq. (27) in logs, ln|e^lwm + gap| = lwm + ln(1 + gap e^-lwm)
        branch = "eq14"
        log_wp = lwm + math.log1p(gap * math.exp(-lwm))
        wp = math.inf
    # 4. static phase, Eq. (26)
    lg = math.log(abs(float(dG_fixed(float(gamma_M), z, lam=la))))
    k = np.arange(1, N - M + 1)
    log_w[M + 1:] = log_wp + k * lg
    onset = _prediction_onset(log_w, gam, max(N_lin, int(np.searchsorted(gam, g_st))),
                              level)
    return Prediction(n=np.arange(N + 1), gamma=gam, log_w=log_w, N_lin=N_lin,
                      M=M, growing_branch=growing, static_branch=branch,
                      log_w_minus_M=lwm, gap_M=gap, w_plus_M=wp,
                      sigma_eff=sig, explicit=explicit, noise_on=noise_on, lam=la,
                      onset=onset)


def _steps_to_one(gamma0, eps):
    """(1 - γ_0)/ε, refused by name when ε is too small to count the steps."""
    q = (1.0 - float(gamma0)) / float(eps) if float(eps) != 0 else math.inf
    if not q <= MAX_N_ITER:
        raise ValueError(f"eps = {eps!r} is outside the valid range: the ramp from "
                         f"gamma0 = {gamma0!r} to 1 would take more than {MAX_N_ITER} "
                         "iterations")
    return q


def _grid_kw(lam):
    """``lam`` for the invariant-orbit sweep: passed only when λ ≠ 1 (the
    lossless call stays the one it was)."""
    return {} if lam == 1 else {"lam": lam}


@reads_numbers
def reference_curve(zeta, eps, gamma0, n_iter, gamma_M=None, method="series",
                    order=8, digits=None, *, lam=1.0):
    """Reference of the "actual envelope": φ_ε(γ_n) for n <= M, x*(γ_M) after.

    M is the first n with γ_n = γ_M (:func:`clarinet_core.interruption_index`).
    When γ_M is not on the grid γ_0 + nε, the reference at n = M is the
    invariant orbit continued by the map, ``G(φ_ε(γ_{M-1}), γ_M)``, the
    state the ramp actually reaches (it differs from φ_ε(γ_M) by about
    ``G'·φ_ε'·(γ_0 + Mε - γ_M)``, 2e-5 for Fig. 7 of the article).

    Parameters
    ----------
    zeta, eps, gamma0 : float
        ζ, ε and γ_0 of the ramp.
    n_iter : int
        Last iteration N.
    gamma_M : float, optional
        Plateau of an interrupted ramp (None: a plain ramp, φ_ε throughout).
    method : {"series", "accurate"}
        ``"series"``: the perturbation series of ``order`` terms (the article's
        choice, 8 terms); ``"accurate"``: :func:`invariant_curve_grid` (the
        invariant orbit to working precision).
    order : int
        Terms of the series.
    digits : int, optional
        Precision of the reference (both methods): mpmath numbers at that many
        digits; None gives float64.
    lam : float, keyword-only
        Reflection coefficient λ ∈ (0, 1] (1: the article's lossless
        resonator): the lossy φ_ε, map and x*.

    Returns
    -------
    ndarray (n_iter + 1,)
        float64, or mpmath numbers with ``digits``.
    """
    check_zeta(zeta)
    digits = check_digits(digits)
    check_order(order)
    la = check_lam(lam)
    if method == "series":          # the series is defined for γ in (0, 1)
        check_range("gamma0", gamma0, 0.0, 1.0, lo_open=True, hi_open=True)
    if method not in ("series", "accurate"):
        raise ValueError(f"method = {method!r} is outside the valid range: "
                         "'series' or 'accurate'")
    gam = ramp_profile(eps, gamma0, n_iter, gamma_M)
    M = n_iter if gamma_M is None else min(interruption_index(eps, gamma0, gamma_M), n_iter)
    lossless = la == 1
    if method == "series" and digits:
        bits = digits_to_bits(digits)
        with gmpy2.context(gmpy2.get_context(), precision=bits + GUARD_BITS):
            z, e, g0 = (param_mpfr(v) for v in (zeta, eps, gamma0))
            gM = None if gamma_M is None else param_mpfr(gamma_M)
            gm = _ramp_mpfr(g0, e, M, gM)
            if lossless:
                vals = _series_mpfr(gm, z, e, order)
            else:
                vals = list(invariant_curve(np.array(gm, dtype=object), z, e, order,
                                            lam=param_mpfr(la)))
        ref = np.empty(n_iter + 1, dtype=object)
        # the lossy series may come back as mpmath numbers: read them exactly
        ref[:M + 1] = [to_mpf(param_mpfr(v), bits) for v in vals]
    elif method == "series":
        ref = np.asarray(invariant_curve(gam, zeta, eps, order, lam=la), float)
    else:
        ref = invariant_curve_grid(zeta, eps, gamma0, max(M, 1), digits=digits,
                                   order=order, **_grid_kw(la))
        if isinstance(ref, tuple):
            ref = ref[0]
        if digits:
            ref = np.concatenate([ref[:M + 1], np.empty(n_iter - M, dtype=object)])
        else:
            ref = np.concatenate([ref[:M + 1], np.empty(n_iter - M)])
    if gamma_M is not None and 0 < M <= n_iter and \
            float(gamma0) + M * float(eps) > float(gamma_M) + 1e-12:
        # γ_M is reached at n = M off the grid γ_0 + nε: the orbit that is
        # on the invariant curve at M-1 meets γ_M (Eq. (22) of the article)
        if digits:
            bits = digits_to_bits(digits)
            with gmpy2.context(gmpy2.get_context(), precision=bits + GUARD_BITS):
                kw = {} if lossless else {"lam": param_mpfr(la)}
                ref[M] = to_mpf(G(param_mpfr(ref[M - 1]), param_mpfr(gamma_M),
                                  param_mpfr(zeta), **kw), bits)
        else:
            kw = {} if lossless else {"lam": la}
            ref[M] = G(float(ref[M - 1]), float(gamma_M), float(zeta), **kw)
    if gamma_M is not None and M < n_iter:
        if ref.dtype == object:
            bits = digits_to_bits(digits or 15)
            with gmpy2.context(gmpy2.get_context(), precision=bits + GUARD_BITS):
                g, z = param_mpfr(gamma_M), param_mpfr(zeta)
                if lossless:
                    xs = to_mpf(z * (1 - g) * gmpy2.sqrt(g) / 2, bits)   # Eq. (43)
                else:
                    xs = to_mpf(param_mpfr(fixed_point(g, z, lam=param_mpfr(la))), bits)
        else:
            xs = fixed_point(float(gamma_M), zeta, lam=la)
        ref[M + 1:] = xs
    return ref


@reads_numbers
def actual_envelope(x, ref):
    """:math:`|w_n|` = :math:`|x_n - reference_n|` as float64, computed at the precision of x.

    The "actual envelope" of §5 of the article, against a reference from
    :func:`reference_curve` (any λ: the reference carries it).
    :func:`ramp_actual_envelope` simulates a ramp and does both steps.

    Parameters
    ----------
    x, ref : 1-D sequences of the same length (float64 or mpmath numbers)

    Returns
    -------
    ndarray of float64 (may contain 0 where x equals the reference exactly)
    """
    if np.ndim(x) != 1 or np.ndim(ref) != 1 or len(x) != len(ref):
        raise ValueError(f"x and ref must be 1-D sequences of the same length "
                         f"(got shapes {np.shape(x)} and {np.shape(ref)})")
    if np.asarray(x).dtype == object or np.asarray(ref).dtype == object:
        # subtract exactly (the difference of two binary numbers), then round to
        # float64: no global precision is read or changed
        def raw(v):
            if isinstance(v, mpmath.mpf):
                return v._mpf_
            return mpmath.libmp.from_float(float(v))
        out = np.empty(len(x))
        for k, (a, b) in enumerate(zip(x, ref)):
            d = mpmath.libmp.mpf_sub(raw(a), raw(b), 53, "n")
            out[k] = abs(mpmath.libmp.to_float(d))
        return out
    return np.abs(np.asarray(x, float) - np.asarray(ref, float))


@reads_numbers
def ramp_actual_envelope(zeta, eps, gamma0, x0, gamma_M, n_iter, *, lam=1.0,
                         digits=60, order=8, method="accurate", sigma=0.0,
                         noise_on="gamma", seed=None):
    """A simulated (interrupted) ramp and its "actual envelope" (§5 of the article).

    :func:`clarinet_core.simulate` of the ramp, then :math:`|x_n - reference_n|` with
    the :func:`reference_curve` of ``method`` (default: the invariant orbit
    to working precision for n < M, at n = M the orbit continued by the map
    when γ_M is off the grid γ_0 + nε, x*(γ_M) after), for any λ.

    Parameters
    ----------
    zeta, eps, gamma0, x0, gamma_M, n_iter :
        As in :func:`clarinet_core.simulate` (``gamma_M`` None: a plain ramp).
    lam, digits, sigma, noise_on, seed : keyword-only
        As in :func:`clarinet_core.simulate`.
    order, method : keyword-only
        As in :func:`reference_curve`.

    Returns
    -------
    dict
        ``gamma``, ``x`` (float64), ``w`` (float64), ``M`` (None for a plain
        ramp), ``phi`` (the reference, float64).
    """
    M = None if gamma_M is None else interruption_index(eps, gamma0, gamma_M)
    g, x = simulate(zeta, eps, gamma0, x0, n_iter, gamma_M=gamma_M, sigma=sigma,
                    digits=digits, seed=seed, noise_on=noise_on, lam=lam)
    ref = reference_curve(zeta, eps, gamma0, n_iter, gamma_M=gamma_M, method=method,
                          order=order, digits=digits, lam=lam)
    return dict(gamma=np.array([float(v) for v in g]), x=np.array([float(v) for v in x]),
                w=actual_envelope(x, ref), M=M, phi=np.array([float(v) for v in ref]))


@reads_numbers
def threshold_iteration(w, level=W_MACRO, start=0):
    """First n >= start where :math:`|w_n|` exceeds ``level``, or None.

    Deprecated alias of :func:`clarinet_core.theory.onset.envelope_level`
    (``envelope_level(w, level, start=start)`` returns an
    :class:`~clarinet_core.theory.onset.Onset`; ``.reached`` asks whether it started).
    """
    warnings.warn("threshold_iteration is deprecated: use "
                  "clarinet_core.theory.onset.envelope_level(w, level, start=start)",
                  DeprecationWarning, stacklevel=2)
    check_array("w", w, ndim=1, allow_inf=True)
    check_positive("level", level)
    start = check_int("start", start, 0, max(len(w), 0))
    return first_above(w, level, start)


@reads_numbers
def observed_onset(gamma, x, zeta, *, lam=1.0, level=W_MACRO):
    """The observed dynamic threshold of a simulated ramp, as an :class:`Onset`.

    The first n with γ_n >= γ_st(ζ, λ) where ``|x_n - x*(γ_n)| > level`` (the
    oscillation has become macroscopic): the criterion of Fig. 5 of the
    article (:func:`clarinet_core.theory.onset.envelope_level` started at γ_st).
    ``onset.reached`` says whether it happened within the run, without an
    exception.

    Parameters
    ----------
    gamma, x : array_like
        Output of :func:`clarinet_core.simulate` (float64 or mpmath numbers).
    zeta : float
        Embouchure parameter.
    lam : float, keyword-only
        Reflection coefficient λ of the simulated resonator (x* and γ_st of
        the lossy map).
    level : float, keyword-only
        Macroscopic level (default ``W_MACRO`` = 0.1).

    Returns
    -------
    Onset
    """
    check_zeta(zeta)
    check_array("gamma", gamma, ndim=1)
    check_array("x", x, ndim=1)
    check_positive("level", level)
    la = check_lam(lam)
    if len(gamma) != len(x):
        raise ValueError(f"gamma and x must have the same length ({len(gamma)} != {len(x)})")
    g = np.array([float(v) for v in gamma])
    x_star, start = _onset_reference(g, zeta, la)
    w = np.abs(np.array([float(v) for v in x]) - x_star)
    return envelope_level(w, level, gamma=g, start=start)


def _onset_reference(g, zeta, lam):
    """What the observed onset of a ramp ``g`` (γ_n, float64) is measured from:
    x*(γ_n; ζ, λ) and the first n with γ_n >= γ_st(ζ, λ) (checked inputs).  The
    ensemble form of :func:`observed_onset`
    (:func:`clarinet_core.experiments.cases.run_thresholds`) reads it here too."""
    return (np.asarray(fixed_point(g, zeta, lam=lam), float),
            int(np.searchsorted(g, gamma_st(zeta, lam=lam))))


@reads_numbers
def observed_threshold(gamma, x, zeta, _level=_OLD, *, lam=1.0, level=W_MACRO):
    """Observed dynamic threshold (n, γ_n) of a simulated ramp (Fig. 5 of the article).

    :func:`observed_onset` as a pair: the first n with γ_n >= γ_st(ζ, λ)
    where ``|x_n - x*(γ_n)| > level``.

    Parameters
    ----------
    gamma, x : array_like
        Output of :func:`clarinet_core.simulate` (float64 or mpmath numbers).
    zeta : float
        Embouchure parameter.
    lam : float, keyword-only
        Reflection coefficient λ of the simulated resonator.
    level : float, keyword-only
        Macroscopic level (default ``W_MACRO`` = 0.1, as for the noisy
        :func:`clarinet_core.dynamic_threshold`).

    Returns
    -------
    (n, gamma_n) : (int, float)

    Raises
    ------
    clarinet_core.theory.onset.OnsetNotReached
        (a ``ValueError``) when the level is not reached within the run: the
        run is too short (or too quiet) for the question.  Ask
        ``observed_onset(...).reached`` to test without an exception.

    Notes
    -----
    Deprecated form: ``observed_threshold(gamma, x, zeta, level)`` with the
    level *positional* returns ``(None, None)`` when the level is not
    reached, as before, with a ``DeprecationWarning``.
    """
    if _level is not _OLD:
        warnings.warn("observed_threshold(gamma, x, zeta, level) with the level "
                      "positional is deprecated (it returns (None, None) when the "
                      "level is not reached); use observed_threshold(..., level=...), "
                      "which raises then, or observed_onset(...).reached",
                      DeprecationWarning, stacklevel=2)
        return observed_onset(gamma, x, zeta, lam=lam, level=_level).as_tuple()
    on = observed_onset(gamma, x, zeta, lam=lam, level=level)
    return on.n, on.gamma


@reads_numbers
def simulated_onset(zeta, eps, gamma0=0.0, *, lam=1.0, digits=200, x0=0.0,
                    level=0.01, n_min=10):
    """Onset of a linear ramp simulated to γ < 1: the pressure-jump criterion.

    :func:`clarinet_core.simulate` of ``γ_n = γ_0 + nε`` up to the last n
    with γ_n < 1 - ε, then :func:`clarinet_core.theory.onset.pressure_jump` (first
    n > ``n_min`` with ``|x_n - x_{n-1}| > level``), the onset of the chapter
    "Frequency-independent losses".

    Parameters
    ----------
    zeta, eps, gamma0 : float
    lam, digits, x0 : keyword-only
        As in :func:`clarinet_core.simulate` (defaults: λ = 1, 200 digits, x_0 = 0).
    level, n_min : keyword-only
        Of :func:`clarinet_core.theory.onset.pressure_jump` (0.01, 10).

    Returns
    -------
    Onset
        ``.as_tuple()`` gives the former ``(n, γ_n)`` or ``(None, None)``.
    """
    check_range("eps", eps, 0.0, 0.5, lo_open=True)
    check_range("gamma0", gamma0, 0.0, 1.0)
    n_iter = int(math.floor(_steps_to_one(gamma0, eps))) - 1
    if n_iter < 1:
        raise ValueError(f"eps = {eps!r} and gamma0 = {gamma0!r}: the ramp below 1 has no "
                         "iteration (eps is outside the valid range (0, 1 - gamma0))")
    _, x = simulate(zeta, eps, gamma0, x0, n_iter, digits=digits, lam=lam)
    # γ_n as the exact decimals γ_0 + nε rounded once to float64
    g = ramp_profile(eps, gamma0, n_iter, digits=digits)
    return pressure_jump(x, level, n_min=n_min, gamma=[float(v) for v in g])
