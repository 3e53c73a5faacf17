#!/usr/bin/env bash
# Builds a portable binary wheel into dist/: `pip wheel` (the scikit-build-core build of
# pyproject.toml), then `auditwheel repair`, which copies the shared libraries the extension needs
# (OctoMap, dynamicEDT3D, FCL, OMPL, Bullet, Boost, ...) into the wheel and tags it manylinux for
# the oldest glibc those libraries allow. Needs the Debian packages of scripts/setup.sh; auditwheel
# and patchelf (PyPI: Debian 12's 0.14.3 is older than the 0.14.5 auditwheel needs) go into build/wheel-venv.
# Usage: bash scripts/wheel.sh   (RISKPLAN_PYTHON picks the interpreter, default python3)
set -euo pipefail
cd "$(dirname "$0")/.."
export CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}

PY=${RISKPLAN_PYTHON:-python3}
# A venv of its own for the build tools, so the system Python stays untouched.
if [ ! -x build/wheel-venv/bin/python ]; then
  "$PY" -m venv build/wheel-venv
fi
# The build requirements as pinned in pyproject.toml, so the build runs without isolation and the include
# paths stay the same between builds (ccache hits, incremental rebuilds).
build/wheel-venv/bin/python -m pip install -q --upgrade pip "auditwheel>=6" "patchelf>=0.14.5" \
  "scikit-build-core>=0.10" "pybind11==3.1.0" >/dev/null
export PATH="$PWD/build/wheel-venv/bin:$PATH"

rm -rf dist/raw dist/riskplan-*.whl
# Its own CMake build directory (build/wheel/<tag>), apart from setup.sh's build/pip, reused by the
# next run, so a rebuild is incremental.
build/wheel-venv/bin/python -m pip wheel . --no-deps --no-build-isolation -w dist/raw \
  -C build-dir=build/wheel/{wheel_tag}

raw=$(ls dist/raw/riskplan-*.whl)
build/wheel-venv/bin/auditwheel show "$raw"
# Without --plat, auditwheel picks the lowest manylinux tag that the bundled libraries allow.
build/wheel-venv/bin/auditwheel repair "$raw" -w dist/
rm -rf dist/raw
ls -l dist/riskplan-*.whl
