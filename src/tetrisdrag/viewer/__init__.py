"""The browser viewer of one run: a live Bokeh server, a self-contained HTML export,
and :func:`show`, which embeds the live viewer in a notebook cell.

``show`` is imported when first used (PEP 562), so that importing a viewer
module imports no more than it needs.
"""

__all__ = ["show"]


def __getattr__(name):
    if name == "show":
        from .notebook import show
        return show
    raise AttributeError(f"module 'tetrisdrag.viewer' has no attribute {name!r}")
