"""Shared look of the book's figures."""
import matplotlib

matplotlib.use(matplotlib.get_backend())  # keep inline backend in notebooks
import matplotlib.pyplot as plt

COLORS = {"sim": "k", "invariant": "k", "fixed": "tab:blue",
          "prediction": "tab:red", "static": "0.6", "noise": "tab:green"}


def new_figure(nrows=1, ncols=1, width=7.0, height=4.0, **kw):
    """A figure with constrained layout, of the book's default size."""
    fig, ax = plt.subplots(nrows, ncols, figsize=(width, height),
                           layout="constrained", **kw)
    return fig, ax
