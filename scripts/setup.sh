#!/usr/bin/env bash
# Installs what riskplan needs on Debian 12 (run as root) and the Python package into .venv.
# Idempotent: packages already present are not reinstalled; the C++ build is incremental.
set -euo pipefail
cd "$(dirname "$0")/.."

DEBIAN_PACKAGES=(g++ cmake ninja-build pkg-config python3 python3-venv python3-dev
                 libeigen3-dev libgtest-dev libgmock-dev liboctomap-dev libdynamicedt3d-dev octomap-tools
                 libompl-dev libfcl-dev libboost-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
                 nlohmann-json3-dev libbullet-dev ccache)
if [ "${RISKPLAN_WITH_FUZZ:-0}" = 1 ]; then
  DEBIAN_PACKAGES+=(clang-14 libfuzzer-14-dev libclang-rt-14-dev)
fi
# Headless Chromium opens the HTML report in tests/py/test_report.py (scripts/test.sh asks for it).
if [ "${RISKPLAN_WITH_BROWSER:-0}" = 1 ]; then
  DEBIAN_PACKAGES+=(chromium)
fi
# Doxygen reads the C++ headers for the reference docs (scripts/test.sh builds them).
if [ "${RISKPLAN_WITH_DOCS:-0}" = 1 ]; then
  DEBIAN_PACKAGES+=(doxygen)
fi

missing=()
for p in "${DEBIAN_PACKAGES[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "riskplan setup: installing Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# Every C++ build (this pip build, the dev and asan presets of scripts/test.sh, scripts/wheel.sh)
# compiles through ccache unless the user set another launcher, so a fresh clone on a machine
# that has built riskplan before mostly hits the cache.
export CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}

PY=${RISKPLAN_PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$PY" -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip >/dev/null
# Build requirements are installed into the venv so the package builds without isolation
# (incremental rebuilds in build/pip). pybind11 from PyPI (Debian's 2.10 breaks with NumPy 2), pinned as
# in pyproject.toml: the committed stubs python/riskplan/_core/*.pyi are generated from its signatures.
.venv/bin/python -m pip install -q "scikit-build-core>=0.10" "pybind11==3.1.0" "numpy>=1.23" "pytest>=7" "scipy>=1.15" pyyaml \
  "matplotlib>=3.6" "pydantic>=2.5"
extras=test
if [ "${RISKPLAN_WITH_DOCS:-0}" = 1 ]; then
  extras=test,docs
fi
.venv/bin/python -m pip install -q --no-build-isolation ".[$extras]"
