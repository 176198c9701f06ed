"""Tests of clarinet_core.explorer (the slider machinery)."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import pytest

from clarinet_core import explorer as ex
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


def test_log_sliders_positive():
    for s in (ex.eps_slider(), ex.sigma_slider()):
        assert 10 ** s.min > 0 and s.value > 0
