"""Sphinx extension for riskplan's docs: what is generated at build time rather than committed.

- The scenario key reference: ``riskplan.scenario.schema_reference()`` (the generator behind
  ``python -m riskplan.scenario --readme``) is written to ``docs/_generated/scenario_keys.md``,
  which ``docs/scenarios.md`` includes; so the page always matches the pydantic models.
- Docstrings: absolute values written ``|x|`` are escaped before reStructuredText reads them.
- The C++ API: Doxygen reads the public headers (``cpp/<module>/include``) into XML under
  ``docs/_build/doxygen/xml``, which Breathe's directives in ``docs/api/cpp.md`` render.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from typing import List

from sphinx.application import Sphinx
from sphinx.errors import ExtensionError

DOCS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROOT = os.path.dirname(DOCS)
MODULES = ("mdp", "ppddl", "mapping", "motion", "sim")


def write_if_changed(path: str, text: str) -> None:
    """Writes ``text`` to ``path`` unless it holds it already (keeps Sphinx's incremental build)."""
    try:
        with open(path, encoding="utf-8") as f:
            if f.read() == text:
                return
    except FileNotFoundError:
        pass
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def scenario_reference(app: Sphinx) -> None:
    try:
        from riskplan.scenario import schema_reference
    except ImportError as e:
        raise ExtensionError(f"riskplan docs: the scenario reference and the API pages need the riskplan package "
                             f"installed in this Python (pip install '.[docs]'): {e}") from None

    write_if_changed(os.path.join(DOCS, "_generated", "scenario_keys.md"), schema_reference())


def doxyfile(out_dir: str) -> str:
    """The Doxygen settings: XML only, of the public headers, with the include paths stripped so
    that files are named as they are included (``riskplan/ppddl/planner.hpp``)."""
    inputs: List[str] = [os.path.join(ROOT, "cpp", m, "include") for m in MODULES]
    lines = {
        "PROJECT_NAME": "riskplan",
        "OUTPUT_DIRECTORY": out_dir,
        "INPUT": " ".join(f'"{p}"' for p in inputs),
        "STRIP_FROM_PATH": " ".join(f'"{p}"' for p in inputs),
        "STRIP_FROM_INC_PATH": " ".join(f'"{p}"' for p in inputs),
        "FILE_PATTERNS": "*.hpp",
        "INPUT_FILTER": f'"{sys.executable} {os.path.join(DOCS, "_ext", "doxygen_filter.py")}"',
        "RECURSIVE": "YES",
        "EXTRACT_ALL": "YES",
        "EXTRACT_PRIVATE": "NO",
        # Implementation helpers and the forward declarations of other libraries' types.
        "EXCLUDE_SYMBOLS": "*::detail detail octomap std",
        "HIDE_UNDOC_MEMBERS": "NO",
        "GENERATE_XML": "YES",
        "GENERATE_HTML": "NO",
        "GENERATE_LATEX": "NO",
        "XML_PROGRAMLISTING": "NO",
        "MARKDOWN_SUPPORT": "YES",
        "JAVADOC_AUTOBRIEF": "YES",
        "QUIET": "YES",
        "WARNINGS": "NO",
        "ENABLE_PREPROCESSING": "YES",
        "MACRO_EXPANSION": "NO",
    }
    return "".join(f"{k} = {v}\n" for k, v in lines.items())


def run_doxygen(app: Sphinx) -> None:
    exe = shutil.which("doxygen")
    if exe is None:
        raise ExtensionError("riskplan docs: the C++ API needs Doxygen (Debian package doxygen; scripts/setup.sh "
                             "installs it with RISKPLAN_WITH_DOCS=1)")
    out_dir = os.path.join(DOCS, "_build", "doxygen")
    os.makedirs(out_dir, exist_ok=True)
    done = subprocess.run([exe, "-"], input=doxyfile(out_dir), text=True, capture_output=True, cwd=ROOT)
    if done.returncode != 0:
        raise ExtensionError(f"riskplan docs: doxygen failed ({done.returncode}): {done.stderr.strip()}")


def escape_bars(app: Sphinx, what: str, name: str, obj: object, options: object, lines: List[str]) -> None:
    """The docstrings are plain text in which ``|x|`` is an absolute value or a norm, which
    reStructuredText would read as a substitution: the bars are escaped (grid table rows and line blocks, ``| `` at the start, excepted)."""
    for i, line in enumerate(lines):
        if not line.lstrip().startswith(("| ", "+-", "+=")):
            lines[i] = line.replace("|", "\\|")


def setup(app: Sphinx):
    app.connect("autodoc-process-docstring", escape_bars)
    app.connect("builder-inited", scenario_reference)
    app.connect("builder-inited", run_doxygen)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
