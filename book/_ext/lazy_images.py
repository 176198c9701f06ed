"""Pictures of the book's pages load when a reader scrolls near them.

Every image of a page (the chapters' figures) is written with
``loading="lazy"`` (docutils' ``loading`` option of an image, set here on
every image node that has none), so that a browser fetches at first only the
pictures near the part of the page it shows, and a chapter with many figures
costs its reader no more at first than one with a few.  The figures keep the
width and height the page gives them, so the page does not move as they arrive.
"""
from __future__ import annotations

from docutils import nodes


def lazy_images(app, doctree, docname):
    for node in doctree.findall(nodes.image):
        node.setdefault("loading", "lazy")


def setup(app):
    app.connect("doctree-resolved", lazy_images)
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}
