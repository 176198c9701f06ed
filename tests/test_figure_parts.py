"""``clarinet_core.book.figures._style.make_figure``: each figure function is its
data and its drawing, and keeps both (the explorers call them separately)."""
from __future__ import annotations

import importlib
import inspect

import pytest

from clarinet_core.book import figures
from clarinet_core.book.figures import make_figure


def _toy_data(a=1.0, b=2.0):
    """The toy's numbers."""
    return {"a": a, "b": b}


def plot_toy(data, ax=None):
    from clarinet_core.book.figures import new_figure
    fig, ax = new_figure() if ax is None else (ax.figure, ax)
    ax.plot([0, 1], [data["a"], data["b"]])
    return fig, ax


def test_default_name_and_doc_come_from_the_parts():
    f = make_figure(_toy_data, plot_toy, "Fig. sim06")
    assert f.__name__ == "fig_toy"
    assert f.__doc__.startswith("Fig. 7 of the article: ``plot_toy(_toy_data(**params))``")
    assert f.__doc__.endswith("The toy's numbers.")


def test_name_and_doc_given_replace_the_defaults_and_a_label_may_be_absent():
    f = make_figure(_toy_data, plot_toy, name="fig_named", doc="A named toy.")
    assert (f.__name__, f.__qualname__, f.__doc__, f.label) == (
        "fig_named", "fig_named", "A named toy.", None)


def test_the_signature_is_the_data_functions():
    f = make_figure(_toy_data, plot_toy, name="fig_named")
    assert inspect.signature(f) == inspect.signature(_toy_data)
    assert (f.data, f.plot) == (_toy_data, plot_toy)


def _figure_functions():
    for mod in figures.MODULES + figures.BEYOND_MODULES:
        m = importlib.import_module(f"clarinet_core.book.figures.{mod}")
        for name in getattr(m, "__all__", ()):
            f = getattr(m, name)
            if name.startswith("fig_") and callable(f) and hasattr(f, "data"):
                yield pytest.param(f, id=f"{mod}.{name}")


@pytest.mark.parametrize("fig", list(_figure_functions()))
def test_every_figure_with_parts_is_made_by_make_figure(fig):
    # made by make_figure: it wraps its data function and carries the label; a
    # function with parts attached by hand would draw what its own body does,
    # which nothing forces to be plot(data(**kw))
    assert fig.__wrapped__ is fig.data and hasattr(fig, "label")
    assert fig.__name__ == fig.__qualname__
