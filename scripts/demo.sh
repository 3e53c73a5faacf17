#!/usr/bin/env bash
# The main job on the shipped default scenario (the paper's tank field): `riskplan run`, the whole
# pipeline, each stage reading the previous stage's artifact (docs/pipeline.md):
#   map (sonar survey -> OctoMap) -> model (roadmap + PPDDL) -> gamma sweep (candidate plans) ->
#   refinement of the candidates and of the paper's five hand-written routes (H1-H5) ->
#   $RISKPLAN_RUNS Monte Carlo runs of every plan (default 100) in the true scene, into the SQLite
#   store -> metrics and selection -> the chosen plan for a plan executor -> the HTML report,
# printing the table of plans (the paper's Table I, extended) and the selection.
# Artifacts go to out/tank_field/ (or $RISKPLAN_OUT); a second run skips every stage whose inputs
# have not changed. Extra arguments go to `riskplan run` (e.g. --workers 2, --strategy constrained).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
OUT=${RISKPLAN_OUT:-out/tank_field}
.venv/bin/riskplan run scenarios/tank_field.yaml --runs "${RISKPLAN_RUNS:-100}" --out "$OUT" "$@"
