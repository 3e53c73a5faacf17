#!/usr/bin/env bash
# Every test: the C++ suite (GoogleTest and the install consumer, through ctest), the C++ suite
# again under AddressSanitizer and UndefinedBehaviorSanitizer (the asan preset, clang-14), a short
# fuzz run of every C++ reader (tests/fuzz/run_fuzz.sh, in the same sanitizer build) and of every
# Python reader (tests/fuzz/py, atheris), the
# reference docs (Sphinx, warnings as errors), the portable wheel (scripts/wheel.sh, installed
# and run by tests/py/test_wheel.py), and the Python suite (pytest; the report test opens its page
# in headless Chromium, which setup.sh installs here and whose absence then fails that test
# instead of skipping it). Each step prints how long it took.
set -euo pipefail
cd "$(dirname "$0")/.."
# Every C++ build compiles through ccache unless the user set another launcher.
export CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}
step_start=$SECONDS
step() {
  echo "(took $((SECONDS - step_start)) s)"
  step_start=$SECONDS
  echo "== $1 =="
}
echo "== setup =="
RISKPLAN_WITH_FUZZ=1 RISKPLAN_WITH_BROWSER=1 RISKPLAN_WITH_DOCS=1 bash scripts/setup.sh

step "C++ build and ctest"
cmake --preset dev >/dev/null
cmake --build --preset dev
ctest --preset dev

step "C++ build under ASan + UBSan (asan preset)"
cmake --preset asan >/dev/null
cmake --build --preset asan
step "ctest under ASan + UBSan (without the install tests)"
# The preset leaves out the few tests that take minutes under the sanitizers (docs/hardening.md);
# `ctest --preset asan-all` runs the whole suite.
ctest --preset asan
step "fuzzing every C++ reader"
# Seconds per target (five targets); the same build as the asan ctest above.
bash tests/fuzz/run_fuzz.sh "${RISKPLAN_FUZZ_SECONDS:-15}"

step "docs"
# Warnings are errors, so a docstring, header comment or scenario key that breaks a page fails here.
.venv/bin/sphinx-build -W --keep-going -q -b html docs docs/_build/html

step "portable wheel"
# Incremental after the first build (build/wheel); tests/py/test_wheel.py installs it into a fresh venv.
bash scripts/wheel.sh >/dev/null

step "fuzzing every Python reader"
# One atheris process over every reader (tests/fuzz/py/README.md); needs the installed package.
.venv/bin/python tests/fuzz/py/fuzz_readers.py brief --seconds "${RISKPLAN_FUZZ_PY_SECONDS:-30}"

step "pytest"
RISKPLAN_TEST_SH=1 RISKPLAN_TEST_WHEEL=1 .venv/bin/python -m pytest tests/py -q
echo "(took $((SECONDS - step_start)) s; $SECONDS s in all)"
