"""The iterated map against a real time-domain simulator: openwind.

`openwind <https://openwind.inria.fr>`_ (Inria, GPL-3) solves the wave
equation in the bore by finite elements in space and an explicit scheme in
time (its step set by a stability, CFL, condition from the mesh), coupled to
a one-degree-of-freedom reed.  Its ``Reed1dof_scaled``
excitator is written in the article's dimensionless variables:

.. math::

    \\frac{\\ddot y}{\\omega_r^2} + \\frac{\\dot y}{\\omega_r Q_r} + y &= 1 - \\Delta p,
    \\\\
    \\Delta p &= \\gamma(t) - p, \\\\
    u &= \\zeta [y]^+ \\,\\mathrm{sign}(\\Delta p)\\sqrt{|\\Delta p|} \\\\
    &\\quad - \\kappa \\frac{\\dot y}{\\omega_r},

for a clarinet ("inwards") reed of opening ``y`` (1 at rest), with ``u``
the flow into the bore, ``p`` scaled by the closing pressure ``P_closed``
and ``u`` by ``P_closed / Z_c``.  In the limit of a reed without mass and flow
(``ω_r → ∞``, ``κ → 0``, damped: ``Q_r ≲ 1``) the reed opening is
``y = 1 - Δp`` and the flow is exactly the article's characteristic
``u = F(p)`` (Eq. (1) of the article).  A lossless cylinder of length ``L``
with a perfectly open end (``p = 0`` there) has the reflection function
``y(t) = -x(t - τ)``, ``τ = 2L/c``, with the outgoing and incoming waves
``x = (p + u)/2``, ``y = (p - u)/2`` (Eq. (2) of the article).  Then every phase
``s ∈ [0, τ)`` of the round trip obeys the article's map
``x(s + nτ) = G(x(s + (n-1)τ), γ(s + nτ))`` (Eq. (3) of the article), and a
ramp ``γ(t) = γ_0 + (dγ/dt) t`` has the rate per round trip
``ε = (dγ/dt) · 2L/c``.

This module builds the openwind instrument and player for given article
parameters (:func:`run`; :func:`run_many` runs a list side by side),
converts the recorded pressure and flow to the map's variables, detects the
onset of the oscillation with one criterion (:func:`onset`), computes the "map signal" that openwind must converge to
(:func:`clarinet_core.experiments.time_signals.map_signal`), and keeps openwind's raw output on disk
(:func:`openwind_raw`, the one physics cache of
:mod:`clarinet_core.experiments.cache`, keyed by all parameters, the openwind
version and the source of the code that runs openwind).

The raw runs are stored under ``openwind/`` of the package's
cache directory (:func:`clarinet_core.experiments.paths.cache_root`; in the build
directory of a clone when run through its Makefile, ignored by git); set the
environment variable ``CLARINET_OPENWIND_CACHE`` to use another directory.
"""
from __future__ import annotations

import collections.abc
import concurrent.futures
import contextlib
import importlib.metadata
import io
import math
import multiprocessing
import numbers
import os
import time
import warnings
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from clarinet_core.numerics.arith import (check_int, check_lam, check_positive,
                                          check_range, check_zeta)
from clarinet_core.experiments.time_signals import (SAMPLES_PER_ROUND_TRIP, deviation,
                                                    _ramp_gamma, onset, ramp_gamma,
                                                    round_trip_envelope, smooth_step,
                                                    waves_from_pressure_flow)
from clarinet_core.experiments.cache import cached
from clarinet_core.experiments.paths import cache_root

__all__ = ["OPENWIND_VERSION", "QUASI_STATIC_REED", "CLARINET_REED",
           "MESHES", "RADIATIONS", "LOSSES", "RunParams", "Run", "run", "run_many",
           "openwind_raw",
           "cache_dir", "sound_speed", "round_trip_time", "rate_from_eps",
           "eps_from_rate", "effective_lambda", "bore_static_threshold"]

# openwind is imported by the functions that run it, not here: its import takes
# about 2 s (scipy.stats, matplotlib, h5py), and every chapter imports this
# module through the named cases and the ledger, most of them to run nothing.
try:
    #: the version of openwind that runs the simulations (None if it is not
    #: installed), read from its metadata
    OPENWIND_VERSION = importlib.metadata.version("openwind")
except importlib.metadata.PackageNotFoundError:       # pragma: no cover
    OPENWIND_VERSION = None


#: Reed close to the quasi-static limit of the article — light (κ small),
#: stiff (20 kHz, far above the playing frequencies) and damped (Q = 1/2).
QUASI_STATIC_REED = {"kappa": 0.01, "pulsation": 2 * math.pi * 20e3,
                     "qfactor": 0.5}


@cached
def _openwind_reed_defaults():
    """openwind's clarinet-like reed (``WOODWIND_REED_SCALED``, median values
    of Chabassier & Auvray, DAFx 2022), read from openwind itself."""
    if OPENWIND_VERSION is None:                      # pragma: no cover
        return {}
    from openwind.technical import default_excitator_parameters as D
    return dict(D.WOODWIND_REED_SCALED)


def _contact():
    """Contact law and scaling of the reed (from openwind's defaults; the scaling
    does not change the dimensionless solution)."""
    d = _openwind_reed_defaults()
    return {k: d.get(k) for k in ("contact_stifness", "contact_exponent", "opening",
                                  "closing_pressure")}


class _OpenwindReed(collections.abc.Mapping):
    """κ, pulsation and Q of openwind's clarinet reed, read from openwind when
    first asked for (a dict's reading: ``REED["kappa"]``, ``**REED``)."""

    def _values(self):
        d = _openwind_reed_defaults()
        return {k: float(d[k]) for k in ("kappa", "pulsation", "qfactor")} if d else {}

    def __getitem__(self, key):
        return self._values()[key]

    def __iter__(self):
        return iter(self._values())

    def __len__(self):
        return len(self._values())

    def __repr__(self):
        return repr(self._values())


#: openwind's realistic clarinet reed — κ, pulsation (rad/s) and Q (a mapping).
CLARINET_REED = _OpenwindReed()

#: Named meshes — ``(l_ele, order)``.  ``None`` lets openwind choose.  "converged"
#: is the finest mesh of the convergence study (the name is kept for the callers);
#: whether its onset is converged at a given ε is decided by
#: :func:`clarinet_core.experiments.cases.openwind_converged`, not by the name.
MESHES = {"default": (None, None), "coarse": (0.1, 4), "medium": (0.05, 4),
          "fine": (0.02, 6), "finer": (0.01, 6), "converged": (0.01, 8)}

#: Radiation categories openwind can simulate in the time domain.
RADIATIONS = ("perfectly_open", "unflanged", "infinite_flanged", "planar_piston",
              "closed")

#: Loss models openwind can simulate in the time domain (False for none;
#: 'diffrepr': diffusive representation of the Zwikker–Kosten model, N = 8;
#: 'diffreprN': N additional variables).
LOSSES = (False, "diffrepr")


# --------------------------------------------------------------------------
# physical constants of openwind's air model
# --------------------------------------------------------------------------
def _physics(temperature):
    from openwind.continuous import Physics
    return Physics(float(temperature))


def sound_speed(temperature=25.0):
    """Speed of sound (m/s) of openwind's air model (humidity 0.5)."""
    check_range("temperature", temperature, -50.0, 100.0)
    return float(_physics(temperature).c(0))


def round_trip_time(length, temperature=25.0):
    """τ = 2L/c (s), with openwind's speed of sound."""
    check_positive("length", length)
    return 2.0 * float(length) / sound_speed(temperature)


def rate_from_eps(eps, length, temperature=25.0):
    """dγ/dt (1/s) of a ramp that gains ε per round trip: ε / (2L/c)."""
    check_positive("eps", eps)
    return float(eps) / round_trip_time(length, temperature)


def eps_from_rate(rate, length, temperature=25.0):
    """ε = (dγ/dt) · 2L/c: the article's ramp rate per iteration (round trip)."""
    check_positive("rate", rate)
    return float(rate) * round_trip_time(length, temperature)


# --------------------------------------------------------------------------
# parameters, validation, cache
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class RunParams:
    """All parameters of one openwind run (the cache key).

    Attributes
    ----------
    zeta : float
        ζ in (0, 1).
    eps : float
        Ramp rate per round trip ε in (0, 0.1].
    gamma0, gamma_end : float
        The ramp ``γ(t) = γ_0 + ε t/τ`` runs from γ_0 to γ_end (end of the run),
        0 <= γ_0 < γ_end <= 1.2.
    rise : float
        The mouth pressure rises from 0 to γ_0 in ``rise`` round trips
        (:func:`clarinet_core.experiments.time_signals.ramp_gamma`), in [0, 0.5];
        0 (the default) is a step at t = 0.  The convergence study uses
        :data:`~clarinet_core.experiments.time_signals.RISE_ROUND_TRIPS`.
    length, radius : float
        Cylinder length (m, in [0.1, 2]) and radius (m, in [1 mm, 2 cm]).
    kappa, pulsation, qfactor : float
        Reed flow parameter κ >= 0, reed angular frequency ω_r (rad/s) > 0,
        quality factor Q_r > 0.
    l_ele, order : float or None, int or None
        Mesh: element length (m) and order of the finite elements; None lets
        openwind choose.
    losses : False or str
        False or 'diffrepr' / 'diffreprN'.
    radiation : str
        One of :data:`RADIATIONS`.
    temperature : float
        °C.
    """
    zeta: float = 0.5
    eps: float = 0.01
    gamma0: float = 0.1
    gamma_end: float = 0.8
    rise: float = 0.0
    length: float = 0.5
    radius: float = 0.007
    kappa: float = QUASI_STATIC_REED["kappa"]
    pulsation: float = QUASI_STATIC_REED["pulsation"]
    qfactor: float = QUASI_STATIC_REED["qfactor"]
    l_ele: object = MESHES["converged"][0]
    order: object = MESHES["converged"][1]
    losses: object = False
    radiation: str = "perfectly_open"
    temperature: float = 25.0

    def validate(self):
        """Raise ValueError/TypeError naming the first invalid parameter."""
        check_zeta(self.zeta)
        check_range("eps", self.eps, 0.0, 0.1, lo_open=True)
        check_range("gamma0", self.gamma0, 0.0, 1.0)
        check_range("gamma_end", self.gamma_end, float(self.gamma0), 1.2,
                    lo_open=True)
        check_range("rise", self.rise, 0.0, 0.5)
        check_range("length", self.length, 0.1, 2.0)
        check_range("radius", self.radius, 1e-3, 2e-2)
        check_range("kappa", self.kappa, 0.0, 10.0)
        check_range("pulsation", self.pulsation, 2 * math.pi * 100, 2 * math.pi * 1e5)
        check_range("qfactor", self.qfactor, 0.05, 100.0)
        check_range("temperature", self.temperature, -50.0, 100.0)
        if self.l_ele is not None:
            check_range("l_ele", self.l_ele, 1e-3, float(self.length))
        if self.order is not None:
            if not isinstance(self.order, numbers.Integral) or not 1 <= self.order <= 20:
                raise ValueError(f"order = {self.order!r} is outside the valid range: "
                                 "an integer in [1, 20] or None")
        if not (self.losses is False or (isinstance(self.losses, str)
                                         and self.losses.startswith("diffrepr"))):
            raise ValueError(f"losses = {self.losses!r} must be False or 'diffrepr' "
                             "(the loss models openwind simulates in the time domain)")
        if self.radiation not in RADIATIONS:
            raise ValueError(f"radiation = {self.radiation!r} must be one of {RADIATIONS}")
        return self

    @property
    def tau(self):
        """Round-trip time 2L/c (s)."""
        return round_trip_time(self.length, self.temperature)

    def gamma(self, t):
        """γ(t) of the run (s -> dimensionless), the rise included."""
        return ramp_gamma(t, self.gamma0, self.eps, self.tau, self.rise)

    @property
    def duration(self):
        """Simulated time (s) for the ramp from γ_0 to γ_end."""
        return (self.gamma_end - self.gamma0) / self.eps * self.tau


def cache_dir():
    """Directory of the stored raw openwind runs (created on demand).

    ``$CLARINET_OPENWIND_CACHE`` if set, else ``openwind/`` under
    :func:`clarinet_core.experiments.paths.cache_root` (in the build
    directory of a clone when run through the repository's Makefile).
    """
    env = os.environ.get("CLARINET_OPENWIND_CACHE")
    if env:
        d = Path(env)
    else:
        d = Path(cache_root()) / "openwind"
    d.mkdir(parents=True, exist_ok=True)
    return d


@dataclass
class Run:
    """One openwind run, in the map's variables.

    Attributes
    ----------
    params : RunParams
    t : ndarray
        Uniform time grid (s), :data:`SAMPLES_PER_ROUND_TRIP` per round trip.
    gamma : ndarray
        γ(t) of the ramp (the rise at the start included).
    p, u : ndarray
        Mouthpiece pressure over the closing pressure, and flow into the bore
        times ``Z_c`` over the closing pressure (resampled on ``t``).
    x, y : ndarray
        Outgoing and incoming waves (Eq. (2) of the article).
    reed : ndarray
        Dimensionless reed opening (1 at rest, 0 closed).
    onset_t, onset_gamma : float
        Onset (:func:`onset`) on the full-rate signal; NaN if not reached.
    env_gamma, env_w : ndarray
        Round-trip envelope of ``|w| = |x - φ_ε(γ)|`` (:func:`round_trip_envelope`)
        on the full-rate signal, against γ at the middle of each round trip.
    dt : float
        openwind's time step (s).
    n_dof : int
        Degrees of freedom of the bore.
    seconds : float
        Wall-clock time of the openwind run (s).
    from_cache : bool
    """
    params: RunParams
    t: np.ndarray
    gamma: np.ndarray
    p: np.ndarray
    u: np.ndarray
    x: np.ndarray
    y: np.ndarray
    reed: np.ndarray
    onset_t: float
    onset_gamma: float
    env_gamma: np.ndarray
    env_w: np.ndarray
    dt: float
    n_dof: int
    seconds: float
    from_cache: bool = field(default=False)

    @property
    def tau(self):
        return self.params.tau


def _ramp(gamma0, eps, tau, rise):
    # openwind asks for γ at every time step: the rise is checked once here
    check_range("rise", rise, 0.0)

    def gamma(t):
        return _ramp_gamma(t, gamma0, eps, tau, rise)
    return gamma


def _simulate_openwind(P):
    """Run openwind for ``P`` and return the full-rate arrays."""
    if OPENWIND_VERSION is None:                      # pragma: no cover
        raise ImportError("openwind is not installed (pip install openwind==0.12.4)")
    from openwind import Player, simulate
    contact = _contact()
    tau = P.tau
    player = Player({"excitator_type": "Reed1dof_scaled",
                     "gamma": _ramp(P.gamma0, P.eps, tau, P.rise),
                     "zeta": float(P.zeta), "kappa": float(P.kappa),
                     "pulsation": float(P.pulsation), "qfactor": float(P.qfactor),
                     "model": "inwards", **contact})
    geom = [[0.0, float(P.radius)], [float(P.length), float(P.radius)]]
    t0 = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rec = simulate(P.duration, geom, player=player, losses=P.losses,
                       radiation_category=P.radiation, temperature=P.temperature,
                       l_ele=P.l_ele, order=P.order, verbosity=0)
    seconds = time.perf_counter() - t0
    label = "entrance_reed1dof_scaled_source_"
    ts = np.asarray(rec.ts, float)
    pressure = np.asarray(rec.values[label + "pressure"], float)
    flow = np.asarray(rec.values[label + "flow"], float)
    reed = np.asarray(rec.values[label + "y"], float)
    ph = _physics(P.temperature)
    zc = float(ph.rho(0)) * float(ph.c(0)) / (math.pi * P.radius ** 2)
    pc = float(contact["closing_pressure"])
    p = pressure / pc
    # openwind records the flow leaving the bore towards the reed: the map's
    # u (into the bore) is its opposite (checked in the tests: y(t) = -x(t-τ))
    u = -flow * zc / pc
    n_dof = int(sum(tp.mesh.get_nL2() for tp in rec.t_solver.t_pipes)) \
        if hasattr(rec, "t_solver") else -1
    return ts, p, u, reed, float(rec.dt), n_dof, seconds


@cached(persist=True, memory=False, directory=cache_dir,
        depends=(_simulate_openwind, _contact, _ramp, ramp_gamma, _ramp_gamma, smooth_step,
                 _physics, RunParams, round_trip_time, sound_speed))
def openwind_raw(params, openwind_version=OPENWIND_VERSION, contact=None):
    """openwind's raw output for ``params``, stored on disk.

    Only this, the expensive part, is stored: it is keyed by the parameters,
    the openwind version, the contact law and the source of the code that
    builds and runs openwind's model (not by the whole physics of the
    package), so that a change of the onset criterion or of the map does not
    discard hours of openwind runs; :func:`run` derives the rest from it
    each time.

    Parameters
    ----------
    params : RunParams
        Validated parameters.
    openwind_version, contact
        Enter the key only (their defaults: the installed openwind, and None
        for openwind's own contact law of the reed, which its version fixes).

    Returns
    -------
    dict
        ``ts`` (openwind's time steps, s), ``p``, ``u`` (map variables at
        those steps), ``reed`` (opening), ``dt``, ``n_dof``, ``seconds``.
    """
    ts, p, u, reed, dt, n_dof, seconds = _simulate_openwind(params)
    return dict(ts=ts, p=p, u=u, reed=reed, dt=dt, n_dof=n_dof, seconds=seconds)


def run(params=None, use_cache=True, **kwargs):
    """Run openwind (or load the stored raw run) for the article's parameters.

    Parameters
    ----------
    params : RunParams, optional
        All parameters; keyword arguments override its fields (or build one
        from the defaults of :class:`RunParams`).
    use_cache : bool
        Read and write the stored raw run (:func:`openwind_raw`, files
        under :func:`cache_dir`).

    Returns
    -------
    Run
        Onset, envelope and the resampled signals are computed from the raw
        run on every call (cheap); ``from_cache`` tells whether openwind ran.
    """
    if params is None:
        params = RunParams(**kwargs)
    elif kwargs:
        params = RunParams(**{**asdict(params), **kwargs})
    P = params.validate()
    if use_cache:
        raw, source = openwind_raw.call(P)
    else:
        raw, source = openwind_raw.__wrapped__(P), "computed"
    ts, p, u, reed = raw["ts"], raw["p"], raw["u"], raw["reed"]
    tau = P.tau
    gamma_full = P.gamma(ts)
    t_on, g_on = onset(ts, p, gamma_full, tau)
    x_full, _ = waves_from_pressure_flow(p, u)
    # |w| is measured from the invariant curve at the linear ramp's γ, which the
    # rise joins at its end: the curve is not defined at γ = 0
    ramp = ramp_gamma(ts, P.gamma0, P.eps, tau)
    env_g, env_w = round_trip_envelope(
        ts, deviation(x_full, ramp, P.zeta, P.eps), tau, ramp)
    # resample on a uniform grid (plots, audio, explorer)
    n = int(math.floor(ts[-1] / tau * SAMPLES_PER_ROUND_TRIP))
    t = np.arange(n) * (tau / SAMPLES_PER_ROUND_TRIP)
    t = t[t >= ts[0]]
    pr, ur, yr = (np.interp(t, ts, v) for v in (p, u, reed))
    x, y = waves_from_pressure_flow(pr, ur)
    return Run(params=P, t=t, gamma=P.gamma(t), p=pr, u=ur, x=x, y=y,
               reed=yr, env_gamma=env_g, env_w=env_w, onset_t=t_on, onset_gamma=g_on,
               dt=float(raw["dt"]), n_dof=int(raw["n_dof"]), seconds=float(raw["seconds"]),
               from_cache=source != "computed")



def _stored_raw(P):
    """openwind's raw output for ``P``, computed and stored if missing (a worker's
    task of :func:`run_many`; the stored file is what it hands back)."""
    openwind_raw.call(P)


def _cost(P):
    # openwind's work grows with the simulated time over the time step (which
    # shrinks with the element length) times the degrees of freedom
    per_metre = (P.order or 1) / (P.l_ele or 0.01)
    return P.duration * per_metre * per_metre


def run_many(params, workers=None):
    """:func:`run` for each of ``params``, the missing openwind runs side by side.

    The runs whose raw output is not stored yet are computed first by
    ``workers`` worker processes (by default one per core the process may
    use), the longest first; then every run is read from the store in order.  The results are those of :func:`run`, one by
    one.

    Parameters
    ----------
    params : sequence of RunParams
    workers : int, optional
        Processes running openwind at once, in [1, 256] (1: every run in this
        process, as in a daemonic process, which may not start any).

    Returns
    -------
    list of Run
    """
    P = [p.validate() for p in params]
    if workers is None:
        workers = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") \
            else (os.cpu_count() or 1)
    check_int("workers", workers, 1, 256)
    missing = list({p: None for p in P if not os.path.isfile(openwind_raw.path(p))})
    # a daemonic process (a worker of a multiprocessing pool or of a Dask
    # cluster) may not start processes: it runs them itself
    if workers > 1 and len(missing) > 1 and not multiprocessing.current_process().daemon:
        missing.sort(key=_cost, reverse=True)
        with concurrent.futures.ProcessPoolExecutor(min(int(workers), len(missing))) as pool:
            for f in [pool.submit(_stored_raw, p) for p in missing]:
                f.result()
    return [run(p) for p in P]



# --------------------------------------------------------------------------
# the lossy bore: effective λ from the first impedance peak
# --------------------------------------------------------------------------
def effective_lambda(length=0.5, radius=0.007, losses="diffrepr",
                     radiation="perfectly_open", temperature=25.0):
    """Effective round-trip reflection λ of the bore, from its first impedance peak.

    A cylinder whose round trip multiplies the wave by ``-λ`` (the map with
    ``y_n = -λ x_{n-1}``) has the input impedance
    ``Z/Z_c = (1 - λ e^{-iωτ}) / (1 + λ e^{-iωτ})``, maximal at the first
    resonance where ``e^{-iωτ} = -1``: ``Z_1/Z_c = (1+λ)/(1-λ)``.  Hence

    ``λ = (Z_1/Z_c - 1) / (Z_1/Z_c + 1)``,

    with ``Z_1`` the first peak of openwind's input impedance (frequency
    domain, same loss model and radiation).  For ``losses='diffrepr'`` the
    frequency-domain model is its reference, the Zwikker–Kosten model
    (``losses=True``), which 'diffrepr' approximates.

    Returns
    -------
    dict with ``lambda``, ``f1`` (Hz), ``Z1`` (:math:`|Z_1|`/Z_c), ``loss_per_round_trip``
    (``1 - λ``) and ``alpha_L`` (``-ln λ / 2``, attenuation per length × L).
    """
    check_range("length", length, 0.1, 2.0)
    check_range("radius", radius, 1e-3, 2e-2)
    if radiation not in RADIATIONS:
        raise ValueError(f"radiation = {radiation!r} must be one of {RADIATIONS}")
    from openwind import ImpedanceComputation
    freq_losses = True if (isinstance(losses, str) and losses.startswith("diffrepr")) \
        else losses
    c = sound_speed(temperature)
    f_guess = c / (4 * length)
    f = np.linspace(0.6 * f_guess, 1.3 * f_guess, 1401)
    geom = [[0.0, float(radius)], [float(length), float(radius)]]
    with contextlib.redirect_stdout(io.StringIO()), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ic = ImpedanceComputation(f, geom, losses=freq_losses,
                                  radiation_category=radiation,
                                  temperature=temperature)
    z = np.abs(np.asarray(ic.impedance) / ic.Zc)
    k = int(np.argmax(z))
    if not 0 < k < len(f) - 1:
        raise ValueError("no impedance peak found near c/4L")
    # parabolic refinement of the peak in log|Z|
    lz = np.log(z[k - 1:k + 2])
    d = 0.5 * (lz[0] - lz[2]) / (lz[0] - 2 * lz[1] + lz[2])
    z1 = float(np.exp(lz[1] - 0.25 * (lz[0] - lz[2]) * d))
    f1 = float(f[k] + d * (f[1] - f[0]))
    if not math.isfinite(z1) or z1 > 1e12:
        return {"lambda": 1.0, "f1": f1, "Z1": math.inf,
                "loss_per_round_trip": 0.0, "alpha_L": 0.0}
    lam = (z1 - 1.0) / (z1 + 1.0)
    return {"lambda": lam, "f1": f1, "Z1": z1, "loss_per_round_trip": 1.0 - lam,
            "alpha_L": -0.5 * math.log(lam)}


def bore_static_threshold(zeta, lam):
    """Static threshold of a bore that loses λ per round trip at its resonance
    but nothing at zero frequency (a real bore: its DC resistance is negligible).

    This is not the threshold of the lossy map, :func:`clarinet_core.gamma_st`
    ``(zeta, lam=λ)``, whose frequency-independent loss also acts on the static
    state (``p* = βF(p*) > 0``).  Linearising ``p - F(p) = -2λ x_{n-1}``, ``x_n = (p + F(p))/2`` about the
    fixed point gives ``δx_n = -λ (1+F')/(1-F') δx_{n-1}``; the flip
    (period-doubling) happens at ``F' = (1-λ)/(1+λ)``.  With the static
    pressure ``p* ≈ 0`` (a cylinder's resistance at zero frequency is
    negligible), ``F'(0) = ζ(3γ-1)/(2√γ)`` and the threshold solves
    ``ζ(3γ-1)/(2√γ) = (1-λ)/(1+λ)``; for λ = 1 it is γ_st = 1/3.

    Returns
    -------
    float
    """
    check_zeta(zeta)
    check_range("lam", lam, 0.0, 1.0, lo_open=True)
    r = (1.0 - lam) / (1.0 + lam)
    # ζ(3s²-1) = 2 r s  ->  3ζ s² - 2 r s - ζ = 0, s = √γ > 0
    s = (2 * r + math.sqrt(4 * r * r + 12 * zeta * zeta)) / (6 * zeta)
    return s * s


