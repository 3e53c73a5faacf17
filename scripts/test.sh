#!/usr/bin/env bash
# Every test: the C++ suite (GoogleTest and the install consumer, through ctest), a short fuzz
# run of the PPDDL reader, the reference docs (Sphinx, warnings as errors), the portable wheel
# (scripts/wheel.sh, installed and run by tests/py/test_wheel.py), and the Python suite
# (pytest; the report test opens its page in headless Chromium, which setup.sh installs here and
# whose absence then fails that test instead of skipping it).
set -euo pipefail
cd "$(dirname "$0")/.."
RISKPLAN_WITH_FUZZ=1 RISKPLAN_WITH_BROWSER=1 RISKPLAN_WITH_DOCS=1 bash scripts/setup.sh

echo "== C++ build and ctest =="
cmake --preset dev >/dev/null
cmake --build --preset dev
ctest --preset dev

echo "== fuzzing the PPDDL reader =="
bash tests/fuzz/run_fuzz.sh "${RISKPLAN_FUZZ_SECONDS:-20}"

echo "== docs =="
# Warnings are errors, so a docstring, header comment or scenario key that breaks a page fails here.
.venv/bin/sphinx-build -W --keep-going -q -b html docs docs/_build/html

echo "== portable wheel =="
# Incremental after the first build (build/wheel); tests/py/test_wheel.py installs it into a fresh venv.
bash scripts/wheel.sh >/dev/null

echo "== pytest =="
RISKPLAN_TEST_SH=1 RISKPLAN_TEST_WHEEL=1 .venv/bin/python -m pytest tests/py -q
