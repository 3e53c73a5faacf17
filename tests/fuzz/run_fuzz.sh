#!/usr/bin/env bash
# Usage: tests/fuzz/run_fuzz.sh [SECONDS]
# Builds the PPDDL fuzzer with clang (libFuzzer + ASan + UBSan) in build/fuzz, seeds a corpus from
# the repository's PPDDL files (data/) and fuzzes for SECONDS (default 20). Exits non-zero on a crash or a hang.
set -euo pipefail

seconds="${1:-20}"
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$repo/build/fuzz"
data="${RISKPLAN_DATA_DIR:-$repo/data}"
cxx="${CXX_FUZZ:-clang++-14}"
sanitize="-fsanitize=address,undefined -fno-omit-frame-pointer"

# The library is built with the same sanitizers (without the fuzzer's main) so that errors
# inside it are reported too.
cmake -S "$repo" -B "$build" -G Ninja \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DRISKPLAN_BUILD_FUZZ=ON -DRISKPLAN_BUILD_TESTS=OFF -DRISKPLAN_BUILD_PYTHON=OFF \
  -DCMAKE_CXX_FLAGS="$sanitize -fsanitize=fuzzer-no-link" >/dev/null
cmake --build "$build" --target ppddl_fuzz -j2

corpus="$build/corpus"
mkdir -p "$corpus"
if [ -d "$data" ]; then
  # One seed per file, named after its folder so that equal file names do not overwrite each other.
  while IFS= read -r f; do
    cp -f "$f" "$corpus/$(basename "$(dirname "$f")")-$(basename "$f")"
  done < <(find "$data" -name '*.pddl' -size -64k)
  # Domain + problem pairs joined by a NUL byte exercise the two-file path.
  i=0
  for dir in "$data"/seed-ppddl/*/; do
    if [ -f "$dir/SonarAUVDomain.pddl" ]; then
      { cat "$dir/SonarAUVDomain.pddl"; printf '\0'; cat "$dir/SonarAUVProblem.pddl"; } >"$corpus/seed-pair-$i.pddl"
      i=$((i + 1))
    fi
  done
fi

artifacts="$build/artifacts"
mkdir -p "$artifacts"
cd "$build"
"$build/tests/fuzz/ppddl_fuzz" "$corpus" \
  -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -max_len=65536 \
  -artifact_prefix="$artifacts/" -print_final_stats=1
