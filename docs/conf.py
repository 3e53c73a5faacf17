"""Sphinx configuration of riskplan's reference documentation.

Build from the repository root with the package installed (``pip install '.[docs]'``)::

    sphinx-build -W --keep-going -b html docs docs/_build/html

The Markdown pages are read by MyST-Parser; the Python API comes from the installed package's
docstrings (autodoc), the C++ API from the public headers through Doxygen's XML and Breathe, and
the scenario key reference from the pydantic models (``docs/_ext/riskplan_docs.py``).
"""

import os
import sys

DOCS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(DOCS, "_ext"))

project = "riskplan"
author = "the riskplan authors"
copyright = "the riskplan authors"

try:
    from importlib.metadata import version as _version

    release = _version("riskplan")
except Exception:  # the package is not installed: autodoc will fail loudly on its own
    release = "unknown"
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "breathe",
    "riskplan_docs",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "_generated", "_ext", "Thumbs.db", ".DS_Store"]

# MyST: heading anchors so that the pages' own links (formats.md#map-json-...) resolve.
myst_heading_anchors = 4
myst_enable_extensions = ["colon_fence"]

# autodoc: members in source order, documented ones only; type hints in the description.
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "show-inheritance": True}
autodoc_typehints = "description"
autodoc_typehints_format = "short"
# Docstrings cross-reference many types (NumPy arrays, pydantic models, the extension's classes)
# that have no target page here; those references stay plain text instead of failing the build.
nitpicky = False
# Warnings kept out of -W, each for a reason:
# - ref.python: a bare name in a docstring (`path`, `runs`) that several classes have as an
#   attribute is ambiguous; it stays plain text, as with any unresolved name.
# - misc.highlighting_failure: formats.md's JSON examples elide with "...", which is not JSON;
#   they are shown unhighlighted.
suppress_warnings = ["ref.python", "misc.highlighting_failure"]

# Breathe: the XML that riskplan_docs runs Doxygen into before the build reads any page.
breathe_projects = {"riskplan": os.path.join(DOCS, "_build", "doxygen", "xml")}
breathe_default_project = "riskplan"
breathe_default_members = ("members",)

html_theme = "furo"
html_title = f"riskplan {release}"
html_static_path = ["_static"]
