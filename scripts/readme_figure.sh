#!/usr/bin/env bash
# Remakes the README's figure (docs/_static/tank_field_map.png): the report's top view of the
# main job (scripts/demo.sh, whose unchanged stages a re-run skips), copied from its report folder.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${RISKPLAN_OUT:-out/tank_field}
RISKPLAN_OUT="$OUT" bash scripts/demo.sh --quiet "$@" >/dev/null
cp "$OUT/report/map.png" docs/_static/tank_field_map.png
echo "docs/_static/tank_field_map.png: the top view of $OUT/report (riskplan.report.figures.plot_map)"
