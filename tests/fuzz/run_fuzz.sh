#!/usr/bin/env bash
# Usage: tests/fuzz/run_fuzz.sh [SECONDS] [TARGET...]
# Builds the libFuzzer targets of every C++ reader in the sanitizer build (`cmake --preset asan`,
# build/asan: clang-14, ASan + UBSan, the libraries instrumented for the fuzzer too) and fuzzes
# each for SECONDS (default $RISKPLAN_FUZZ_SECONDS, else 15): ppddl_fuzz (PPDDL), mesh_fuzz
# (OBJ/STL), map_fuzz (.bt/.ot), roadmap_json_fuzz (roadmap.json), trajectory_json_fuzz
# (trajectories). TARGETs pick some of them. Seeds: the PPDDL files of data/, the meshes of
# tests/fuzz/corpus/mesh (and any under data/ or scenarios/), and maps, a roadmap and trajectories
# that build/asan/tests/fuzz/fuzz_seeds writes with the library. Each target keeps the inputs it
# found in build/asan/fuzz/<target>/corpus (so a later run goes on from there) and writes a
# crashing, hanging (-timeout) or memory-hungry (-rss_limit_mb) input to
# build/asan/fuzz/<target>/artifacts/. Exits non-zero when any target found one.
# For hours: RISKPLAN_FUZZ_SECONDS=3600 bash tests/fuzz/run_fuzz.sh  (an hour per target), or one
# target: bash tests/fuzz/run_fuzz.sh 14400 map_fuzz.
set -euo pipefail

seconds="${1:-${RISKPLAN_FUZZ_SECONDS:-15}}"
shift || true
all=(ppddl_fuzz mesh_fuzz map_fuzz roadmap_json_fuzz trajectory_json_fuzz)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$repo/build/asan"
data="${RISKPLAN_DATA_DIR:-$repo/data}"
export CMAKE_CXX_COMPILER_LAUNCHER="${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}"
command -v "$CMAKE_CXX_COMPILER_LAUNCHER" >/dev/null || unset CMAKE_CXX_COMPILER_LAUNCHER

cd "$repo"
[ -f "$build/build.ninja" ] || cmake --preset asan >/dev/null
cmake --build --preset asan --target "${targets[@]}" fuzz_seeds

seeds="$build/fuzz/seeds"
rm -rf "$seeds"
mkdir -p "$seeds/ppddl_fuzz" "$seeds/mesh_fuzz"
"$build/tests/fuzz/fuzz_seeds" "$seeds/generated" >"$seeds/fuzz_seeds.log" 2>&1 || { cat "$seeds/fuzz_seeds.log"; exit 1; }
mv "$seeds/generated/map" "$seeds/map_fuzz"
mv "$seeds/generated/roadmap" "$seeds/roadmap_json_fuzz"
mv "$seeds/generated/trajectory" "$seeds/trajectory_json_fuzz"
rmdir "$seeds/generated"
if [ -d "$data" ]; then
  # One seed per file, named after its folder so that equal file names do not overwrite each other.
  while IFS= read -r f; do
    cp -f "$f" "$seeds/ppddl_fuzz/$(basename "$(dirname "$f")")-$(basename "$f")"
  done < <(find "$data" -name '*.pddl' -size -64k)
  # Domain + problem pairs joined by a NUL byte exercise the two-file path.
  i=0
  for dir in "$data"/seed-ppddl/*/; do
    if [ -f "$dir/SonarAUVDomain.pddl" ]; then
      { cat "$dir/SonarAUVDomain.pddl"; printf '\0'; cat "$dir/SonarAUVProblem.pddl"; } >"$seeds/ppddl_fuzz/seed-pair-$i.pddl"
      i=$((i + 1))
    fi
  done
fi
cp -f "$repo"/tests/fuzz/corpus/mesh/* "$seeds/mesh_fuzz/"
while IFS= read -r f; do
  cp -f "$f" "$seeds/mesh_fuzz/$(basename "$(dirname "$f")")-$(basename "$f")"
done < <(find "$data" "$repo/scenarios" \( -iname '*.obj' -o -iname '*.stl' \) -size -64k 2>/dev/null)

# The mesh and map targets write each input to a file: in memory where there is a tmpfs.
if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then
  export TMPDIR=/dev/shm
fi
failed=()
for t in "${targets[@]}"; do
  work="$build/fuzz/$t"
  mkdir -p "$work/corpus" "$work/artifacts"
  echo "== $t: ${seconds} s =="
  # The first folder receives what the fuzzer finds; the seeds are read only.
  if ! (cd "$work" && "$build/tests/fuzz/$t" "$work/corpus" "$seeds/$t" \
          -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -max_len=65536 \
          -artifact_prefix="$work/artifacts/" -print_final_stats=1 2>"$work/log.txt"); then
    tail -n 60 "$work/log.txt"
    failed+=("$t")
  else
    grep -E '^(stat::number_of_executed_units|stat::peak_rss_mb|Done [0-9]+ runs)' "$work/log.txt" || true
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "run_fuzz.sh: findings in ${failed[*]} (inputs in $build/fuzz/<target>/artifacts/, logs in log.txt there)" >&2
  exit 1
fi
