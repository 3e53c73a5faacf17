#!/usr/bin/env python3
"""Render docs/robustness.md from every tests/py/hardening/cases_*.py (issue 18: the table of the
inputs tried, the faults injected and what each gives, kept current by the tests that produce it).

    python scripts/robustness_table.py            # print the page
    python scripts/robustness_table.py --write    # write docs/robustness.md
    python scripts/robustness_table.py --check    # exit 1 when docs/robustness.md differs

Each cases file is a plain module with ``CASES``, a list of dicts with the keys ``id``, ``input``,
``how``, ``exit`` (an int, or None for a library call), ``message`` and ``test`` (the format in
tests/py/hardening/); the page has one section per file, in the order of their names, so a cases
file added later appears on the next --write."""

from __future__ import annotations

import argparse
import importlib.util
import pathlib
import sys
from typing import Dict, List

REPO = pathlib.Path(__file__).resolve().parents[1]
CASES_DIR = REPO / "tests" / "py" / "hardening"
PAGE = REPO / "docs" / "robustness.md"
KEYS = ("id", "input", "how", "exit", "message", "test")
REGENERATE = "python scripts/robustness_table.py --write"

HEADER = f"""# Robustness: bad inputs and faults

What riskplan does with input a careless or hostile user might give it and with the faults a long
campaign meets (a full or read-only disk, a killed process or worker, SIGINT and SIGTERM). Each
row is a case that a test runs: the test asserts the exit code and that the message contains the
text shown, so the table says what the code does. An exit code is that of the `riskplan`
command (docs/cli.md, "Exit codes"); "library" marks a call of the Python API. How the stages keep
their outputs whole is in docs/pipeline.md ("Outputs appear together or not at all").

This page is generated from `tests/py/hardening/cases_*.py` by `scripts/robustness_table.py`; do
not edit it by hand (`{REGENERATE}` after changing a cases file; a test fails while the page
differs).
"""


def load_cases(folder: pathlib.Path = CASES_DIR) -> Dict[str, List[dict]]:
    """{area: CASES} of every cases_<area>.py in ``folder``, by area name. A malformed file or case
    is an error naming it and the key."""
    out: Dict[str, List[dict]] = {}
    for path in sorted(folder.glob("cases_*.py")):
        area = path.stem[len("cases_"):]
        spec = importlib.util.spec_from_file_location(f"_robustness_cases_{area}", path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        cases = getattr(module, "CASES", None)
        if not isinstance(cases, list):
            raise ValueError(f"{path}: expected a list CASES")
        for i, c in enumerate(cases):
            missing = [k for k in KEYS if not isinstance(c, dict) or k not in c]
            if missing:
                raise ValueError(f"{path}: CASES[{i}] has no {', '.join(missing)}")
            if c["exit"] is not None and not isinstance(c["exit"], int):
                raise ValueError(f"{path}: CASES[{i}] ({c['id']}): exit: expected an int or None, got {c['exit']!r}")
        ids = [c["id"] for c in cases]
        dup = sorted({x for x in ids if ids.count(x) > 1})
        if dup:
            raise ValueError(f"{path}: the ids {dup} appear twice")
        out[area] = cases
    return out


def _cell(text: str) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def _code(text: str) -> str:
    text = _cell(text)
    if not text:
        return ""
    return f"`{text}`" if "`" not in text else text


def render(cases: Dict[str, List[dict]]) -> str:
    lines = [HEADER]
    total = sum(len(v) for v in cases.values())
    lines.append(f"{total} cases in {len(cases)} areas.\n")
    for area, rows in cases.items():
        lines.append(f"## {area} ({len(rows)} cases, `tests/py/hardening/cases_{area}.py`)\n")
        lines.append("| id | input or fault | how | exit | message contains | test |")
        lines.append("|---|---|---|---|---|---|")
        for c in rows:
            exit_code = "library" if c["exit"] is None else str(c["exit"])
            lines.append(f"| {_cell(c['id'])} | {_cell(c['input'])} | {_code(c['how'])} | {exit_code} | "
                         f"{_code(c['message'])} | {_code(c['test'])} |")
        lines.append("")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--write", action="store_true", help=f"write {PAGE.relative_to(REPO)}")
    g.add_argument("--check", action="store_true", help=f"exit 1 when {PAGE.relative_to(REPO)} differs")
    a = ap.parse_args(argv)
    text = render(load_cases())
    if a.write:
        PAGE.write_text(text, encoding="utf-8")
        print(f"wrote {PAGE}")
        return 0
    if a.check:
        if not PAGE.exists() or PAGE.read_text(encoding="utf-8") != text:
            print(f"{PAGE} differs from the cases files: run '{REGENERATE}'", file=sys.stderr)
            return 1
        return 0
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
