"""Time signals of the reed and the bore, read the same way for openwind and
for the map: the outgoing and incoming waves from pressure and flow, the one
onset criterion (:func:`onset`), the envelope per round trip, the deviation
from the invariant curve, and the *map signal* (every phase of the round trip
iterated by the map, :func:`map_signal`) that a time-domain simulator of the
article's model must converge to.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.interpolate import CubicSpline

from clarinet_core.numerics.arith import (check_int, check_work, check_lam, check_positive, check_range,
                                          check_zeta)
from clarinet_core.theory.envelope import W_MACRO
from clarinet_core.theory.invariant import invariant_curve
from clarinet_core.model.raman import G

__all__ = ["P_ONSET", "T_SKIP_ROUND_TRIPS", "SAMPLES_PER_ROUND_TRIP", "RISE_ROUND_TRIPS",
           "waves_from_pressure_flow", "onset", "round_trip_envelope",
           "invariant_reference", "deviation", "smooth_step", "ramp_gamma", "map_signal",
           "high_frequency_ripple", "dominant_frequency"]


#: Onset criterion — the first time the mouthpiece pressure satisfies
#: ``|p(t)| > P_ONSET``.  With the period-doubled wave around the slowly
#: moving static state, ``p_n = x_n - x_{n-1} ≈ ±2 w_n``, so this is the
#: book's macroscopic level ``|w_n| > W_MACRO = 0.1`` of
#: :func:`clarinet_core.observed_threshold`, read on the pressure, which is
#: what a time-domain simulator (or a microphone) measures.
P_ONSET = 2.0 * W_MACRO


#: The onset is searched after this many round trips (start-up of the reed
#: and of the bore from rest).
T_SKIP_ROUND_TRIPS = 2.0


def waves_from_pressure_flow(p, u):
    """Outgoing and incoming waves ``x = (p+u)/2``, ``y = (p-u)/2`` (Eq. (2) of the article).

    ``p`` and ``u`` are dimensionless (pressure over the closing pressure,
    flow into the bore times ``Z_c`` over the closing pressure).
    """
    p = np.asarray(p, float)
    u = np.asarray(u, float)
    return (p + u) / 2.0, (p - u) / 2.0


#: samples per round trip of the stored (resampled) signals
SAMPLES_PER_ROUND_TRIP = 128


#: Time (in round trips) over which the mouth pressure rises from 0 to γ_0 at the
#: start of the runs of the mesh-convergence study (:func:`ramp_gamma`;
#: :func:`clarinet_core.experiments.cases.openwind_convergence`).  A step to γ_0 at t = 0 holds every
#: frequency, also those above what a mesh of the bore propagates correctly; those
#: stay in the bore as a ripple of about 1e-5 and, at ε = 0.005, seed the
#: period-doubled oscillation far above the map's own minimum of :math:`|w|` (about 1e-11),
#: so that the onset depends on the mesh.  A tenth of a round trip is long against
#: the 20 kHz reed (0.05 ms) and short against the round trip: the phase that starts
#: last in the first round trip, which sets the onset, starts as after a step.
RISE_ROUND_TRIPS = 0.1


def smooth_step(u):
    """A step from 0 (u <= 0) to 1 (u >= 1) with every derivative continuous:
    ``f(u) / (f(u) + f(1 - u))``, ``f(u) = exp(-1/u)`` for u > 0, 0 otherwise.
    Its spectrum falls faster than any power of the frequency."""
    u = np.clip(np.asarray(u, float), 0.0, 1.0)
    with np.errstate(divide="ignore"):
        a = np.where(u > 0, np.exp(-1.0 / np.where(u > 0, u, 1.0)), 0.0)
        b = np.where(u < 1, np.exp(-1.0 / np.where(u < 1, 1.0 - u, 1.0)), 0.0)
    return a / (a + b)


def ramp_gamma(t, gamma0, eps, tau, rise=0.0):
    """Mouth pressure of a run: ``γ(t) = γ_0 S(t / (rise·τ)) + ε t/τ`` for t >= 0.

    ``S`` is :func:`smooth_step`; ``rise = 0`` is the step ``γ(t) = γ_0 + ε t/τ``
    (the bore at rest before t = 0).  After ``rise`` round trips both are the
    linear ramp of rate ε per round trip.

    Parameters
    ----------
    t : array_like
        Time (s), >= 0.
    gamma0, eps : float
        Start of the ramp and its rate per round trip.
    tau : float
        Round-trip time (s).
    rise : float
        Duration of the rise from 0 to γ_0, in round trips (>= 0).

    Returns
    -------
    ndarray (a float for a scalar ``t``)
    """
    check_range("rise", rise, 0.0)
    return _ramp_gamma(t, gamma0, eps, tau, rise)


def _ramp_gamma(t, gamma0, eps, tau, rise):
    """:func:`ramp_gamma` without its check, for a caller that checked ``rise``
    once and asks at every time step of a simulation (the same operations)."""
    t = np.asarray(t, float)
    lin = eps * t / tau
    g = gamma0 + lin if rise == 0 else gamma0 * smooth_step(t / (rise * tau)) + lin
    return float(g) if g.ndim == 0 else g


def onset(t, p, gamma, tau, level=P_ONSET, skip=T_SKIP_ROUND_TRIPS):
    """Onset of the oscillation: first time with ``|p(t)| > level``.

    The one criterion of the chapter, applied identically to openwind's
    signal and to the map's (:func:`map_signal`): the first sample after
    ``skip`` round trips where the mouthpiece pressure leaves the band
    ``|p| <= level`` (default :data:`P_ONSET` = 2 W_MACRO, i.e. ``|w| ≈ 0.1``),
    with the crossing time interpolated linearly between the two samples
    around it.

    Parameters
    ----------
    t, p, gamma : array_like
        Time (s), dimensionless pressure and γ(t) on the same samples.
    tau : float
        Round-trip time (s).
    level : float
        Threshold on :math:`|p|` (> 0).
    skip : float
        Round trips ignored at the start (>= 0).

    Returns
    -------
    (t_onset, gamma_onset) : floats, NaN if the level is never reached.
    """
    check_positive("level", level)
    check_range("skip", skip, 0.0)
    t = np.asarray(t, float)
    a = np.abs(np.asarray(p, float))
    g = np.asarray(gamma, float)
    start = int(np.searchsorted(t, skip * tau))
    k = np.nonzero(a[start:] > level)[0]
    if k.size == 0:
        return math.nan, math.nan
    k = int(k[0]) + start
    if k == 0:
        return float(t[0]), float(g[0])
    f = (level - a[k - 1]) / (a[k] - a[k - 1])
    f = min(max(f, 0.0), 1.0)
    return (float(t[k - 1] + f * (t[k] - t[k - 1])),
            float(g[k - 1] + f * (g[k] - g[k - 1])))


def round_trip_envelope(t, v, tau, gamma):
    """Envelope per round trip: ``max |v(t)|`` over each interval
    ``[kτ, (k+1)τ)`` that the samples cover completely, against γ at its middle.

    Used with ``v = w = x - φ_ε(γ)`` (:func:`deviation`), the distance of the
    outgoing wave to the map's invariant curve, for openwind and for the map
    alike.

    Returns
    -------
    (gamma_mid, envelope) : ndarrays
    """
    t = np.asarray(t, float)
    a = np.abs(np.asarray(v, float))
    g = np.asarray(gamma, float)
    k = np.floor(t / tau + 1e-9).astype(int)
    n = int(k.max()) + 1 if k.size else 0
    env = np.zeros(n)
    np.maximum.at(env, k, a)
    gm = np.interp((np.arange(n) + 0.5) * tau, t, g)
    covered = np.bincount(k, minlength=n) > 0
    complete = (np.arange(n) + 1) * tau <= t[-1] + 2 * (t[1] - t[0])
    keep = covered & complete
    return gm[keep], env[keep]


def invariant_reference(gamma, zeta, eps, n_grid=4001):
    """φ_ε(γ) (8-term series, :func:`clarinet_core.invariant_curve`) on many
    samples: evaluated on ``n_grid`` points and interpolated by a cubic spline
    (error below 1e-13 for γ >= 0.05)."""
    g = np.asarray(gamma, float)
    lo, hi = float(g.min()), float(g.max())
    if hi - lo < 1e-9:
        return np.full_like(g, float(invariant_curve(lo, zeta, eps)))
    grid = np.linspace(lo, hi, n_grid)
    return CubicSpline(grid, np.asarray(invariant_curve(grid, zeta, eps), float))(g)


def deviation(x, gamma, zeta, eps):
    """w(t) = x(t) - φ_ε(γ(t)): distance to the map's invariant curve (§3)."""
    return np.asarray(x, float) - invariant_reference(gamma, zeta, eps)


def map_signal(zeta, eps, gamma0, duration, tau, n_phase=SAMPLES_PER_ROUND_TRIP, *,
               lam=1.0, rise=0.0, budget=None):
    """The signal the time-domain model converges to in the article's limit.

    Lossless cylinder, perfectly open end, quasi-static reed: every phase
    ``s`` of the round trip follows the map, ``x(s + nτ) = G(x(s+(n-1)τ),
    γ(s+nτ))``, from the bore at rest (``x = 0`` for ``t < 0``), and
    ``p(t) = x(t) - x(t - τ)`` (Eq. (2) of the article with ``y(t) = -x(t-τ)``).  Phase ``s``
    is the article's map with ``x_0 = 0`` and ``γ_0 → γ_0 - ε + ε s/τ``.

    With ``lam`` = λ < 1 it is the signal of the lossy map (chapter "Losses",
    :mod:`clarinet_core.model.raman`): the round trip returns ``y(t) = -λ x(t-τ)``,
    every phase follows ``G(·, γ, ζ, lam=λ)`` and ``p(t) = x(t) - λ x(t-τ)``.

    Parameters
    ----------
    zeta, eps, gamma0 : float
        As in :func:`clarinet_core.simulate`.
    duration, tau : float
        Length of the signal and round-trip time (s).
    n_phase : int
        Samples per round trip.

    lam : float
        Round-trip reflection λ in (0, 1] (1: lossless, the article's map).
    rise : float, keyword-only
        The mouth pressure rises from 0 to γ_0 in ``rise`` round trips
        (:func:`ramp_gamma`; 0, the default, is a step at t = 0): every phase
        then follows the map with ``γ(t)`` of that start.
    budget : float, keyword-only
        Factor of the work and memory budgets
        (:func:`clarinet_core.numerics.arith.check_work`; default: the
        environment variable ``CLARINET_WORK_BUDGET``, else 1).

    Returns
    -------
    t, gamma, x, p : ndarrays on the uniform grid ``t = j τ / n_phase``
    """
    check_zeta(zeta)
    check_lam(lam)
    check_positive("eps", eps)
    check_positive("duration", duration)
    check_positive("tau", tau)
    n_phase = check_int("n_phase", n_phase, 1, 10 ** 6)
    rt = float(duration) / float(tau)
    # the signal holds about five arrays of duration/tau × n_phase samples
    check_work("map_signal", {"duration": duration, "tau": tau, "n_phase": n_phase},
               work=16.0 * rt * n_phase, memory=5 * 8.0 * (rt + 1) * n_phase,
               budget=budget)
    n_rt = int(math.ceil(duration / tau))
    s = np.arange(n_phase) / n_phase                      # phase in round trips
    xs = np.empty((n_rt, n_phase))
    prev = np.zeros(n_phase)
    for n in range(n_rt):
        prev = G(prev, ramp_gamma((n + s) * tau, gamma0, eps, tau, rise), zeta, lam=lam)
        xs[n] = prev
    x = xs.ravel()
    t = (np.arange(x.size) / n_phase) * tau
    p = x - lam * np.concatenate([np.zeros(n_phase), x[:-n_phase]])
    keep = t <= duration
    gamma = ramp_gamma(t, gamma0, eps, tau, rise)
    return t[keep], gamma[keep], x[keep], p[keep]


def high_frequency_ripple(t, v, tau, gamma, at, width=1.0 / 40):
    """The part of ``v`` that varies faster than ``width`` round trips, over the
    round trip whose middle is at ``γ = at``.

    ``v`` minus its moving average over ``width`` round trips (the slowly varying
    state and the period-doubled wave, which change over a round trip, are left
    out; a ripple of a few samples per period is what remains), on the samples of
    the round trip ``[kτ, (k+1)τ)`` with γ at its middle closest to ``at``, away
    from its two ends by ``width``.

    Parameters
    ----------
    t, v, gamma : array_like
        Uniform time grid (s), signal and γ(t) on it.
    tau : float
        Round-trip time (s).
    at : float
        γ of the round trip looked at.
    width : float
        Window of the moving average, in round trips (0 < width < 0.5).

    Returns
    -------
    dict with ``amplitude`` (max of the ripple's magnitude), ``frequency`` (Hz, the largest
    peak of its spectrum) and ``gamma`` (γ at the middle of that round trip).
    """
    check_range("width", width, 0.0, 0.5, lo_open=True, hi_open=True)
    t = np.asarray(t, float)
    v = np.asarray(v, float)
    g = np.asarray(gamma, float)
    k_all = np.floor(t / tau + 1e-9).astype(int)
    mid = np.interp((np.arange(k_all.max() + 1) + 0.5) * tau, t, g)
    k = int(np.argmin(np.abs(mid - at)))
    sel = k_all == k
    tt, vv = t[sel], v[sel]
    dt = tt[1] - tt[0]
    # an odd window is centred on its sample: a linear drift leaves no residual
    m = max(3, 2 * int(round(width * tau / dt / 2)) + 1)
    r = vv - np.convolve(vv, np.ones(m) / m, mode="same")
    r = r[m:-m]
    if r.size < 8:
        raise ValueError(f"width = {width!r} leaves fewer than 8 samples in the round trip")
    spec = np.abs(np.fft.rfft((r - r.mean()) * np.hanning(r.size), 8 * r.size))
    f = np.fft.rfftfreq(8 * r.size, dt)
    return {"amplitude": float(np.max(np.abs(r))),
            "frequency": float(f[int(np.argmax(spec[1:])) + 1]), "gamma": float(mid[k])}


def dominant_frequency(run, t_start, n_round_trips=4.0):
    """Frequency (Hz) of the largest peak of the spectrum of ``p`` over
    ``n_round_trips`` round trips from ``t_start`` (mean removed, Hann window,
    zero-padded to 16 times the length)."""
    check_positive("n_round_trips", n_round_trips)
    t = np.asarray(run.t, float)
    sel = (t >= t_start) & (t < t_start + n_round_trips * run.tau)
    if sel.sum() < 8:
        raise ValueError(f"t_start = {t_start!r} leaves fewer than 8 samples in the run")
    p = np.asarray(run.p, float)[sel]
    p = (p - p.mean()) * np.hanning(p.size)
    dt = t[1] - t[0]
    n = 16 * p.size
    spec = np.abs(np.fft.rfft(p, n))
    return float(np.fft.rfftfreq(n, dt)[int(np.argmax(spec[1:])) + 1])
