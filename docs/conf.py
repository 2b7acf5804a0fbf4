"""Sphinx configuration of the tetrisdrag documentation.

Build: ``python -m sphinx -W -b html docs docs/_build/html`` (after
``pip install -e '.[docs]'``).  Pages are Markdown (MyST), tutorials are
notebooks (MyST-NB), the API reference comes from the docstrings (autodoc,
autosummary, numpydoc).  A notebook without outputs is executed at build
time; CI executes the tutorials once with nbmake (``--overwrite``) before
the build, so the site renders those outputs without running them again.
"""

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

project = "tetrisdrag"
author = "The tetrisdrag developers"
copyright = "2026, The tetrisdrag developers"

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.intersphinx",
    "sphinx.ext.mathjax",
    "numpydoc",
    "claims_table",
    "registered_figure",
]

# .rst first: autosummary writes its stubs with the first suffix.
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = ["_build", "_parts", "**.ipynb_checkpoints", "Thumbs.db", ".DS_Store"]

myst_enable_extensions = ["colon_fence", "dollarmath", "deflist"]
myst_heading_anchors = 3

#: Tutorials that carry outputs (CI's nbmake run) are rendered as they are;
#: one without outputs is executed here.
nb_execution_mode = "auto"
nb_execution_timeout = 600
nb_execution_raise_on_error = True

autosummary_generate = True
autodoc_default_options = {"members": True, "inherited-members": False}
autodoc_typehints = "none"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False

intersphinx_mapping = {}

html_theme = "pydata_sphinx_theme"
html_title = "tetrisdrag"
html_static_path = ["_static"]
html_favicon = "_static/favicon.svg"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "header_links_before_dropdown": 6,
}
html_show_sourcelink = False
# Unset, the theme logs a console error on a visitor's first page ("invalid theme mode").
html_context = {"default_mode": "auto"}
