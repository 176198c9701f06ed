"""Tests of clarinet_core.book.explorer (the slider machinery)."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pytest

from clarinet_core.book import explorer as ex
import clarinet_core as cc


def _fig(zeta=0.5, gamma=0.42):
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, cc.fixed_point(gamma, zeta)])
    return fig


def test_slider_change_redraws_image():
    s = ex.gamma_slider(0.42)
    box = ex.explorer(_fig, {"gamma": s})
    image = box.children[2]
    before = image.value
    s.value = 0.8
    assert image.value != before and image.value[:4] == b"\x89PNG"


def test_out_of_domain_value_shows_error_instead_of_raising():
    s = ex.zeta_slider(0.5)
    box = ex.explorer(lambda zeta: _fig(zeta=zeta * 3), {"zeta": s})
    s.value = 0.9          # 2.7 is outside (0, 1)
    assert "zeta" in box.children[3].value


@pytest.mark.parametrize("make, lo, hi", [
    (ex.zeta_slider, 0.0, 1.0), (ex.gamma_M_slider, 1 / 3, 1.0),
    (ex.gamma0_slider, 0.0, 1 / 3), (ex.gamma_slider, 0.0, 1.0)])
def test_slider_ranges_stay_inside_domain(make, lo, hi):
    s = make()
    assert lo < s.min and s.max < hi


def test_any_exception_is_shown_in_the_status_line():
    # issue 9 §3: the status line shows any exception's message, not only ValueError's
    def boom(zeta=0.5):
        raise ZeroDivisionError("division by zero in the model")
    box = ex.explorer(boom, {"zeta": ex.zeta_slider(0.5)})
    assert "ZeroDivisionError" in box.children[3].value and "division by zero" in box.children[3].value


def test_gamma_M_slider_lower_bound_follows_gamma_st():
    # the plateau must lie above γ_st(ζ): first 0.01 step above γ_st + 0.005
    s = ex.gamma_M_slider(zeta=0.5)
    assert s.min == pytest.approx(0.34)           # ceil(100 (1/3 + 0.005)) / 100
    assert s.min > cc.gamma_st(0.5)


def test_timed_parts_times_data_and_plot_apart():
    from clarinet_core.book.figures.static import fig_static_transients
    t = ex.timed_parts(fig_static_transients, gamma=0.42)
    assert set(t) == {"data", "plot", "png", "total"}
    assert abs(t["total"] - (t["data"] + t["plot"] + t["png"])) < 1e-6


def test_log_sliders_positive():
    for s in (ex.eps_slider(), ex.sigma_slider()):
        assert 10 ** s.min > 0 and s.value > 0


def test_explorer_caption_is_first_with_its_class():
    """caption= puts an HTML widget of class explorer-caption first in the box."""
    from clarinet_core.book.explorer import explorer, zeta_slider
    from clarinet_core.book.figures.static import fig_reed_and_map
    box = explorer(fig_reed_and_map, {"zetas": zeta_slider(0.5)}, caption="Move ζ.")
    assert "explorer-caption" in box.children[0]._dom_classes
    assert box.children[0].value.startswith("Move ζ.<br><small class='cc-moves'>")


_CALLS = []


def _counted(a=5):
    _CALLS.append(a)
    return {"a": a}


def _plot_a(data, ax=None):
    from clarinet_core.book.figures import axes_for
    fig, axes = axes_for(ax, 1, 1, width=2, height=2)
    axes.plot([0, 1], [0, data["a"]])
    return fig, axes


def test_a_slider_move_computes_the_next_steps_in_the_background():
    import time
    import ipywidgets as widgets
    from clarinet_core.book.figures import make_figure

    _CALLS.clear()
    s = widgets.IntSlider(value=5, min=0, max=10, step=1)
    ex.explorer(make_figure(_counted, _plot_a, "toy"), {"a": s})
    assert _CALLS == [5]                 # running the notebook: no prefetch
    s.value = 6
    deadline = time.monotonic() + 10
    while 7 not in _CALLS and time.monotonic() < deadline:
        time.sleep(0.01)
    # moved up: 7 is computed next; 5 was kept, so it is not computed again
    assert _CALLS[:3] == [5, 6, 7]


def test_a_step_to_a_new_value_shows_the_nearest_picture_then_the_exact_one():
    # a step to a value never computed leaves the kernel at once (status
    # "computing", the picture shown stays), and the exact picture arrives
    # from the background thread (status "updated in")
    import threading
    import time
    import ipywidgets as widgets
    from clarinet_core.book.figures import make_figure

    gate = threading.Event()

    def slow(a=5):
        if a != 5:
            gate.wait(10)
        return {"a": a}

    s = widgets.IntSlider(value=5, min=0, max=10, step=1)
    box = ex.explorer(make_figure(slow, _plot_a, "toy"), {"a": s})
    image, status = box.children[2], box.children[3]
    first = image.value
    s.value = 6                                         # returns while a = 6 is computed
    assert "computing the picture" in status.value and image.value == first
    gate.set()
    deadline = time.monotonic() + 10
    while "updated in" not in status.value and time.monotonic() < deadline:
        time.sleep(0.01)
    assert "updated in" in status.value and image.value != first
