"""The reference docs stay in step with the code: every public module has an API section, the
README's links resolve, and the Doxygen input filter keeps the headers' code intact. (The docs
build itself, with warnings as errors, runs in scripts/test.sh.)"""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]

# Public modules whose reference lives elsewhere, with where.
NOT_IN_API = {
    "riskplan.cli": "docs/cli.md is the command line's reference",
    "riskplan.bench": "benchmarks/README.md",
    "riskplan.scenario_gen": "scenarios/README.md, 'Scaled scenarios'",
}


def public_modules():
    root = REPO / "python" / "riskplan"
    names = []
    for path in sorted(root.glob("*.py")):
        if not path.name.startswith("_"):
            names.append(f"riskplan.{path.stem}")
    for pkg in sorted(p.parent for p in root.glob("*/__init__.py")):
        if not pkg.name.startswith("_"):
            names.append(f"riskplan.{pkg.name}")
    return names


def test_every_public_module_has_an_api_section():
    page = (REPO / "docs" / "api" / "python.md").read_text(encoding="utf-8")
    documented = set(re.findall(r"^\.\. automodule:: (\S+)$", page, flags=re.M))
    missing = [m for m in public_modules() if m not in documented and m not in NOT_IN_API]
    assert missing == [], f"docs/api/python.md has no automodule for {missing}"
    assert "riskplan.pipeline.run" in documented and "riskplan" in documented


def test_readme_links_resolve():
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    targets = re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", readme)
    local = [t for t in targets if "://" not in t]
    assert len(local) >= 10, local  # the figure and the links into docs/
    broken = [t for t in local if not (REPO / t).is_file()]
    assert broken == [], f"README.md links to missing files: {broken}"


def test_readme_keeps_the_two_setup_commands():
    blocks = re.findall(r"```sh\n(.*?)```", (REPO / "README.md").read_text(encoding="utf-8"), flags=re.S)
    assert "bash scripts/demo.sh\n" in blocks and "bash scripts/test.sh\n" in blocks


def test_every_docs_page_is_in_the_toctree():
    index = (REPO / "docs" / "index.md").read_text(encoding="utf-8")
    entries = set(re.findall(r"^([a-z_/]+)$", index, flags=re.M))
    pages = {p.relative_to(REPO / "docs").with_suffix("").as_posix()
             for p in (REPO / "docs").rglob("*.md")
             if not p.relative_to(REPO / "docs").parts[0].startswith("_") and p.name != "index.md"}
    assert pages - entries == set()


def _filter(tmp_path: Path, text: str) -> str:
    header = tmp_path / "h.hpp"
    header.write_text(text, encoding="utf-8")
    script = REPO / "docs" / "_ext" / "doxygen_filter.py"
    return subprocess.run([sys.executable, str(script), str(header)], check=True, capture_output=True,
                          text=True).stdout


def test_doxygen_filter_drops_digit_separators_only(tmp_path):
    src = ("void f(std::size_t n = 1'000'000, unsigned m = 0xFF'FF);\n"
           "char c = 'a'; const char* s = \"it's\"; char d = '1';\n")
    out = _filter(tmp_path, src)
    assert "n = 1000000" in out and "m = 0xFFFF" in out
    assert "char c = 'a'; const char* s = \"it's\"; char d = '1';" in out


def test_docstring_bars_are_escaped_outside_tables():
    spec = importlib.util.spec_from_file_location("riskplan_docs", REPO / "docs" / "_ext" / "riskplan_docs.py")
    try:
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
    except ImportError:  # Sphinx is the docs extra, which scripts/test.sh installs
        if os.environ.get("RISKPLAN_TEST_SH") == "1":
            pytest.fail("sphinx is missing, but scripts/test.sh installs it (the 'docs' extra)")
        pytest.skip("sphinx is not installed (pip install '.[docs]')")
    lines = ["|estimated - true position| at the end (m)", "| a | b |", "+---+---+"]
    mod.escape_bars(None, "attribute", "x", None, None, lines)
    assert lines == ["\\|estimated - true position\\| at the end (m)", "| a | b |", "+---+---+"]
