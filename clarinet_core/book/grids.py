"""Slider grids of the static explorers: which values of which sliders are
precomputed, and how a value is named on the page (labels, CSS classes)."""
from __future__ import annotations

import math

import numpy as np

__all__ = ["N_1D", "N_2D", "EPS_GRID", "GAMMA_M_GRID", "SIGMA_GRID", "DIGITS_GRID",
           "EPS_GRID_SOUND", "SIGMA_GRID_SOUND",
           "STATIC_GRIDS", "grid_spec", "slider_grid", "value_label",
           "frame_class"]

#: values of the slider of a figure with one precomputed slider
N_1D = 9

#: values of each slider of a figure with two precomputed sliders
N_2D = 7


#: the ε values of the explorers' grids, the 1-2-5 ladder from 5e-4 to 0.1, holding the
#: article's ε = 10⁻³ (Figs. 3 and 5), 0.005 (Fig. 8), 0.01 (Figs. 7 and 9) and
#: 1/20 (Fig. 4); each explorer takes the part inside its ε slider's range
EPS_GRID = (5e-4, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1)

#: plateaus γ_M of the interrupted ramps, from just above γ_st = 1/3 to 0.9 (the
#: largest plateau the recipe takes at ε = 0.1, γ_M <= 1 − ε), holding the
#: article's γ_M = 0.6 (Fig. 7) and 0.9 (Fig. 8)
GAMMA_M_GRID = (0.34, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9)

#: noise levels σ, holding the article's σ = 10⁻⁴ (Fig. 9)
SIGMA_GRID = (1e-12, 1e-10, 1e-8, 1e-6, 1e-4, 1e-3, 1e-2)

#: working precisions, holding the article's 12, 45 and 200 digits (Fig. 5)
DIGITS_GRID = (5, 12, 20, 45, 80, 120, 200, 250)


#: the ε values of the explorers that carry a sound with every frame (chapters 8
#: to 10), EPS_GRID without 0.002: each frame of these costs a simulation and a
#: sound, computed at build time and stored in the book
EPS_GRID_SOUND = tuple(e for e in EPS_GRID if e != 0.002)

#: the noise levels of the noisy-ramp explorer (a sound with every frame), three
#: decades apart below 1e-6 and holding the article's σ = 10⁻⁴ (Fig. 9)
SIGMA_GRID_SOUND = (1e-12, 1e-9, 1e-6, 1e-4, 1e-3, 1e-2)


def _within(values, lo, hi):
    return [v for v in values if lo * (1 - 1e-9) <= v <= hi * (1 + 1e-9)]


#: Precomputed sliders of each figure (keywords of the explorer's sliders), and
#: the number of values of each, or the values themselves.  Two sliders where the
#: chapter is about their interplay (a reader learns most from moving them
#: together): ζ and γ for the model, digits and ε for precision, ε and σ for
#: noise, ε and γ_M for interrupted ramps.  Explicit grids hold the article's
#: values (:data:`EPS_GRID`...); they must lie inside the explorer's slider.
STATIC_GRIDS = {
    "fig_reed_and_map": {"zetas": N_2D, "gamma": N_2D},
    "fig_static_transients": {"gamma": N_1D},
    "fig_static_bifurcation": {"zeta": N_1D},
    # the zoom window of 12 iterations around γ = 0.5 fits in the ramp up to
    # ε = 0.0357 (clarinet_core.book.figures.envelopes.zoom_eps_max)
    "fig_invariant_curve_zoom": {"eps": _within(EPS_GRID, 5e-4, 0.02)},
    "fig_base_curve": {"eps": _within(EPS_GRID, 1e-3, 0.1)},
    "fig_dynamic_bifurcation": {"digits": DIGITS_GRID, "eps": _within(EPS_GRID, 5e-4, 0.02)},
    "fig_noise_envelopes": {"sigma": SIGMA_GRID, "eps": EPS_GRID},
    "fig_recipe_envelope": {"gamma_M": GAMMA_M_GRID, "eps": EPS_GRID},
    "fig_interruption_below": {"gamma_M": GAMMA_M_GRID, "eps": EPS_GRID_SOUND},
    "fig_interruption_near": {"gamma_M": GAMMA_M_GRID, "eps": EPS_GRID_SOUND},
    "fig_noisy_ramp": {"sigma": SIGMA_GRID_SOUND, "eps": EPS_GRID_SOUND},
    "fig_transient_after_interruption": {"gamma_M": N_1D},
    "fig_perturbation_term_curves": {"zeta": N_1D},
    "fig_noise_ensemble_spread": {"sigma": N_1D, "noise_on": None},
}


def grid_spec(fig_func, sliders, vary=None):
    """``{keyword: count, values or None}`` of the sliders to precompute, in slider order.

    ``vary`` (a dict, or a sequence of keywords) overrides :data:`STATIC_GRIDS`;
    a figure absent from both varies its first slider over :data:`N_1D` values.
    A count asks for that many values spread over the slider's range; a list
    (or tuple) of values gives the grid explicitly (:func:`slider_grid`);
    ``None`` means every option (a ``Dropdown``), or the default count.
    """
    if vary is None:
        vary = STATIC_GRIDS.get(getattr(fig_func, "__name__", ""), None)
    if vary is None:
        vary = {next(iter(sliders)): N_1D}
    if not isinstance(vary, dict):
        vary = list(vary)
        vary = {k: (N_1D if len(vary) == 1 else N_2D) for k in vary}
    unknown = [k for k in vary if k not in sliders]
    if unknown:
        raise ValueError(f"vary names {unknown}, which are not sliders of the explorer "
                         f"(sliders: {list(sliders)})")
    if not 1 <= len(vary) <= 2:
        raise ValueError(f"vary must name 1 or 2 sliders, got {list(vary)}")
    out = {}
    for k in sliders:
        if k in vary:
            n = vary[k]
            out[k] = tuple(n) if isinstance(n, list | tuple | np.ndarray) else n
    return out


def _round_sig(x, sig=2, direction=0):
    """``x`` rounded to ``sig`` significant digits (up if direction > 0, down if < 0)."""
    if x == 0 or not math.isfinite(x):
        return x
    q = 10.0 ** (math.floor(math.log10(abs(x))) - sig + 1)
    f = {0: round, 1: math.ceil, -1: math.floor}[direction]
    return float(f"{f(x / q) * q:.{sig + 2}g}")


def _round_step(x, lo, step, direction=0):
    f = {0: round, 1: math.ceil, -1: math.floor}[direction]
    k = f((x - lo) / step - direction * 1e-9)
    return float(f"{lo + k * step:.12g}")


def slider_grid(slider, n=None):
    """Values of the static grid of one slider: ``(values, labels)``.

    * ``FloatSlider``: ``n`` values evenly spaced over ``[min, max]`` and
      rounded to the slider's step (end points rounded inwards);
    * ``FloatLogSlider``: ``n`` values evenly spaced in the exponent, to two
      significant digits (end points rounded inwards);
    * ``IntSlider``: ``n`` integers evenly spaced, on the slider's step;
    * widgets with ``options`` (``Dropdown``...): every option (``n`` ignored);
    * ``n`` a list or tuple of values: those values (checked inside the slider's
      range, on an ``IntSlider``'s step, and holding the slider's value).

    The slider's current value is always in the grid, exactly: it replaces the
    grid point nearest to it (nearest in the exponent for a log slider).

    Returns
    -------
    values : list
    labels : list of str
        :func:`value_label` of each value (unique).
    """
    import ipywidgets as widgets

    if hasattr(slider, "options") and not isinstance(slider, widgets.SelectionSlider):
        opts = list(slider.options)
        values = [o[1] if isinstance(o, tuple) else o for o in opts]
        labels = [str(o[0]) if isinstance(o, tuple) else str(o) for o in opts]
        return values, [_css_token(s) for s in labels]
    if isinstance(n, list | tuple | np.ndarray):
        return _explicit_grid(slider, list(n))
    n = N_1D if n is None else int(n)
    if n < 2:
        raise ValueError(f"n = {n}: a grid needs at least 2 values")
    value = slider.value
    if isinstance(slider, widgets.FloatLogSlider):
        b = slider.base
        lo, hi = slider.min, slider.max
        ts = _even_through(lo, hi, math.log(value, b), n)
        vals = [_round_sig(b ** t) for t in ts]
        vals[0] = _round_sig(b ** lo, direction=1)
        vals[-1] = _round_sig(b ** hi, direction=-1)
    elif isinstance(slider, widgets.IntSlider):
        lo, hi, step = slider.min, slider.max, max(int(slider.step), 1)
        ts = _even_through(lo, hi, value, n)
        vals = [min(max(int(lo + step * round((t - lo) / step)), lo), hi) for t in ts]
    elif isinstance(slider, widgets.FloatSlider):
        lo, hi, step = slider.min, slider.max, slider.step
        ts = _even_through(lo, hi, value, n)
        vals = [_round_step(t, lo, step) if step else float(t) for t in ts]
        vals[0], vals[-1] = float(lo), float(f"{hi:.12g}")
    else:
        raise TypeError(f"slider {getattr(slider, 'description', slider)!r}: cannot derive "
                        f"a grid from a {type(slider).__name__}")
    vals = [value if abs(t - _t0(slider, value)) < 1e-12 else v for t, v in zip(ts, vals)]
    values = []
    for v in vals:                         # unique, in order
        if v not in values:
            values.append(v)
    values.sort()
    return values, _labels(values)


def _explicit_grid(slider, given):
    """The explicit grid ``given`` of one slider, checked against its range and
    holding its value (the start of the explorer)."""
    import ipywidgets as widgets

    desc = getattr(slider, "description", "") or "slider"
    if len(given) < 2:
        raise ValueError(f"{desc}: a grid needs at least 2 values, got {given}")
    if isinstance(slider, widgets.FloatLogSlider):
        lo, hi = slider.base ** slider.min, slider.base ** slider.max
    else:
        lo, hi = slider.min, slider.max
    tol = 1e-9 * max(abs(lo), abs(hi))
    values = []
    for v in given:
        v = int(v) if isinstance(slider, widgets.IntSlider) else float(v)
        if not lo - tol <= v <= hi + tol:
            raise ValueError(f"{desc} = {v:g} of the grid {given} is outside the slider's "
                             f"range [{lo:g}, {hi:g}]")
        if isinstance(slider, widgets.IntSlider) and (v - slider.min) % max(slider.step, 1):
            raise ValueError(f"{desc} = {v} of the grid {given} is not on the slider's "
                             f"step {slider.step}")
        if v not in values:
            values.append(v)
    value = slider.value
    near = [v for v in values if abs(v - value) <= 1e-9 * max(abs(value), 1e-300)]
    if not near:
        raise ValueError(f"{desc}: the grid {given} does not hold the slider's value "
                         f"{value:g}, where the explorer starts")
    values[values.index(near[0])] = value        # exactly the slider's value
    values.sort()
    return values, _labels(values)


def _t0(slider, value):
    import ipywidgets as widgets
    return math.log(value, slider.base) if isinstance(slider, widgets.FloatLogSlider) else value


def _even_through(a, b, t0, n):
    """``n`` points from ``a`` to ``b`` holding ``t0`` exactly, evenly spaced on each
    side of it, with the number of points on each side making the largest spacing
    smallest."""
    if not a <= t0 <= b:
        raise ValueError(f"the slider's value {t0} is outside its range [{a}, {b}]")
    if t0 in (a, b) or n < 3:
        pts = list(np.linspace(a, b, n))
        pts[int(np.argmin([abs(p - t0) for p in pts]))] = t0
        return pts
    best = None
    for k in range(1, n - 1):                    # k points below t0, n - 1 - k above
        gap = max((t0 - a) / k, (b - t0) / (n - 1 - k))
        if best is None or gap < best[0]:
            best = (gap, k)
    k = best[1]
    return list(np.linspace(a, t0, k + 1)[:-1]) + [t0] + list(np.linspace(t0, b, n - k)[1:])


def value_label(v, sig=3):
    """Short text of a grid value, as a reader writes it: integers as such
    (``1000``), floats to ``sig`` significant digits, in positional notation
    from 0.001 to 10⁵ (``0.005``, ``0.42``, ``1000``) and as ``5.1e-4``,
    ``1e-40`` otherwise (no ``+``, no leading zero in the exponent)."""
    if isinstance(v, (bool, np.bool_)):
        return str(v)
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        x = float(v)
        if x == 0 or not math.isfinite(x):
            return f"{x:g}"
        m, e = f"{x:.{sig - 1}e}".split("e")
        e = int(e)
        if -3 <= e < 5:
            return np.format_float_positional(float(f"{m}e{e}"), trim="-")
        if "." in m:
            m = m.rstrip("0").rstrip(".")
        return f"{m}e{e}"
    return _css_token(str(v))


def _labels(values):
    for sig in (3, 4, 6, 8, 12, 17):
        labels = [value_label(v, sig) for v in values]
        if len(set(labels)) == len(labels):
            return labels
    raise ValueError(f"grid values {values} have no distinct labels")


def _css_token(s):
    return "".join(c if c.isalnum() or c in "._+-" else "_" for c in s)


def frame_class(names, labels):
    """CSS class naming a frame's parameter values, e.g. ``cc-frame-eps-0.01-sigma-0.0001``."""
    return "cc-frame-" + "-".join(f"{_css_token(n)}-{lab}" for n, lab in zip(names, labels))
