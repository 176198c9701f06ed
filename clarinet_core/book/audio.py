"""Hear the attack: the simulated transient rendered as sound.

The mouthpiece pressure is ``p_n = x_n + y_n = x_n - x_{n-1}`` (Eq. (2) of the article with
``y_n = -x_{n-1}``).  Each iterate lasts one round trip ``τ = 2l/c`` of the
resonator.  We assume a cylindrical resonator of length ``l = 0.58 m``
(the effective length of a B♭ clarinet's lowest register) and
``c = 343 m/s``: τ = 3.38 ms, and the two-state square wave has period 2τ,
i.e. 148 Hz (about D3, the clarinet's written low E).  The lossless Raman
model has no high-frequency losses, so the wave is an ideal square wave; a
one-pole low-pass filter at ``cutoff`` Hz softens it for listening (set
``cutoff=None`` for the raw model).
"""
from __future__ import annotations

import math

import numpy as np

from clarinet_core.experiments import cases as X
from clarinet_core.numerics.arith import check_lam, check_positive
from clarinet_core.book.fmt import number

__all__ = ["LENGTH_M", "SOUND_SPEED", "round_trip_time", "pressure_signal",
           "render_pressure", "LabelledAudio", "player_html", "audio_player", "attack_audio",
           "attack_signal", "run_audio"]

#: assumed resonator length (m)
LENGTH_M = 0.58
#: speed of sound (m/s)
SOUND_SPEED = 343.0


def round_trip_time(length=LENGTH_M, c=SOUND_SPEED):
    """τ = 2l/c in seconds."""
    check_positive("length", length)
    check_positive("c", c)
    return 2.0 * length / c


def pressure_signal(x):
    """p_n = x_n - x_{n-1} (mouthpiece pressure), float64, length len(x) - 1."""
    x = np.array([float(v) for v in x]) if np.asarray(x).dtype == object else np.asarray(x, float)
    return x[1:] - x[:-1]


def render_pressure(x, rate=22050, length=LENGTH_M, c=SOUND_SPEED,
                    cutoff=3000.0, peak=0.9):
    """Waveform sampled at ``rate`` Hz: p_n held for one round trip each.

    Returns
    -------
    ndarray of float64 in [-peak, peak]
    """
    check_positive("rate", rate)
    p = pressure_signal(x)
    tau = round_trip_time(length, c)
    n_samples = int(len(p) * tau * rate)
    idx = np.minimum((np.arange(n_samples) / (tau * rate)).astype(int), len(p) - 1)
    s = p[idx]
    if cutoff:
        a = math.exp(-2 * math.pi * cutoff / rate)
        from scipy.signal import lfilter
        s = lfilter([1 - a], [1, -a], s)
    m = np.max(np.abs(s)) if s.size else 0.0
    return s * (peak / m) if m > 0 else s


class LabelledAudio:
    """An embedded WAV player with a visible label: ``<figure>`` with the
    ``<audio>`` element (``aria-label`` set) and a ``<figcaption>`` saying
    what it plays and for how long (browsers round the duration they show).

    Attributes
    ----------
    audio : IPython.display.Audio
    label : str
        The caption, duration included.
    duration : float
        Seconds.
    """

    def __init__(self, audio, label, duration):
        self.audio, self.label, self.duration = audio, label, duration

    @property
    def data(self):
        """The WAV bytes (as ``IPython.display.Audio.data``)."""
        return self.audio.data

    def _repr_html_(self):
        import html
        player = self.audio._repr_html_()
        player = player.replace("<audio ", f'<audio aria-label="{html.escape(self.label)}" ', 1)
        return _figure(self.label, player)

    def __repr__(self):
        return f"<audio player: {self.label}>"


def _figure(label, player):
    import html
    text = html.escape(label)
    for sym, sub in (("γ_M", "γ<sub>M</sub>"), ("γ₀", "γ<sub>0</sub>")):
        text = text.replace(sym, sub)
    return f'<figure class="audio-player"><figcaption>{text}</figcaption>{player}</figure>'


def player_html(label, src):
    """A labelled player (as :class:`LabelledAudio` shows) of the sound at the URL
    ``src``: ``<figure>`` with the label as ``<figcaption>`` and as the
    ``aria-label`` of the ``<audio>`` element.  The static HTML book shows the
    explorers' sounds so, each a file fetched when its frame is shown
    (``preload="metadata"``: the player shows the duration at once)."""
    import html
    return _figure(label, f'<audio aria-label="{html.escape(label)}" controls preload="metadata" '
                          f'src="{html.escape(src)}"></audio>')


def audio_player(x, rate=22050, label=None, **kwargs):
    """A labelled player of the attack (embedded WAV, no autoplay).

    ``label`` says what is played, with its parameters ("Linear ramp at
    ε = 0.01 ..."); the duration (s) is appended to it.  Without one the
    label says what is known here: the number of round trips, their
    duration and the resonator length (two different sounds never share a
    label such as "Simulated attack transient").

    Returns
    -------
    LabelledAudio
        Shows as a ``<figure>`` with the label as its ``<figcaption>``.
    """
    from IPython.display import Audio
    s = render_pressure(x, rate=rate, **kwargs)
    duration = len(s) / rate
    if label is None:
        length = kwargs.get("length", LENGTH_M)
        tau = round_trip_time(length, kwargs.get("c", SOUND_SPEED))
        label = (f"Mouthpiece pressure of {len(x) - 1} iterates of the map, one per round "
                 f"trip of {number(1e3 * tau)} ms (a {number(length)} m resonator)")
    text = f"{label}; {duration:.2f} s"
    return LabelledAudio(Audio(s, rate=rate, normalize=False), text, duration)


def attack_audio(zeta=0.5, eps=0.01, gamma0=1e-4, x0=0.5, gamma_M=0.6, sigma=0.0, digits=60,
                 n_plateau=450, seed=1, **_ignored):
    """The simulated attack as an embedded WAV player (:func:`audio_player`).

    The ramp of Eq. (22) of the article followed by ``n_plateau`` iterations at γ_M
    (each iteration lasts τ = 3.38 ms: l = 0.58 m, c = 343 m/s), simulated
    by :func:`clarinet_core.experiments.cases.article.attack_run`.  Extra keyword
    arguments (from an explorer) are ignored.
    """
    x = X.attack_run(zeta=zeta, eps=eps, gamma0=gamma0, x0=x0, gamma_M=gamma_M, sigma=sigma,
                     digits=digits, n_plateau=int(n_plateau), seed=seed)
    noise = f", noise σ = {number(sigma)}" if sigma else ""
    precision = f"{digits} digits" if digits else "float64"
    label = (f"Sound of the attack: ramp at ε = {number(eps)} from γ₀ = {number(gamma0)} "
             f"to γ_M = {number(gamma_M)}, then {int(n_plateau)} round trips at γ_M "
             f"(ζ = {number(zeta)}, {precision}{noise})")
    return audio_player(x, label=label)


def attack_signal(x, lam=1.0):
    """A sequence whose first differences are the lossy mouthpiece pressure
    ``p_n = x_n - λ x_{n-1}``, for :func:`clarinet_core.book.audio.audio_player`
    (which plays the differences of its input, ``x_n - x_{n-1}``)."""
    check_lam(lam)
    xf = np.array([float(v) for v in x])
    p = xf[1:] - float(lam) * xf[:-1]
    return np.concatenate([[0.0], np.cumsum(p)])


def run_audio(t, p, rate=22050, **kwargs):
    """An audio player of a time-domain pressure signal ``p(t)``.

    Reuses :func:`clarinet_core.book.audio.audio_player` (same low-pass filter and
    normalisation as the map's attack): the signal is resampled at ``rate``
    and passed as the running sum ``x`` whose differences are ``p``, each
    "iteration" lasting one sample.
    """
    check_positive("rate", rate)
    t = np.asarray(t, float)
    tr = np.arange(t[0], t[-1], 1.0 / rate)
    pr = np.interp(tr, t, np.asarray(p, float))
    x = np.concatenate([[0.0], np.cumsum(pr)])
    c = 343.0
    return audio_player(x, rate=rate, length=c / (2.0 * rate) * (1 + 1e-9), c=c,
                        **kwargs)
