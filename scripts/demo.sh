#!/usr/bin/env bash
# The main job, as far as the pipeline is built: on the shipped default scenario (the paper's
# tank field), survey the scene with the simulated multibeam sonar into an OctoMap, build the
# roadmap and the PPDDL model from the map, run the gamma sweep, printing the table of
# candidate plans and drawing them (sweep.png), and refine every candidate into a trajectory (OMPL + FCL paths on the octree,
# helical inspections, LIPB timing), printing the refined plans. Artifacts go to out/tank_field/ (or $RISKPLAN_OUT).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
OUT=${RISKPLAN_OUT:-out/tank_field}
SCENARIO=scenarios/tank_field.yaml
mkdir -p "$OUT"
echo "== 1. sonar survey -> occupancy map ($OUT/map.ot) =="
.venv/bin/riskplan map "$SCENARIO" --out "$OUT/map.ot"
echo "== 2. roadmap + PPDDL model from the map ($OUT/model/) =="
.venv/bin/riskplan model "$SCENARIO" --map "$OUT/map.ot" --out-dir "$OUT/model"
echo "== 3. gamma sweep: candidate plans =="
.venv/bin/riskplan sweep "$OUT/model/domain.pddl" "$OUT/model/problem.pddl" \
  --samples 100 --gamma-range 0.4 1 --seed 1 --plot "$OUT/sweep.png" "$@"
echo "== 4. refinement: each candidate's trajectory ($OUT/refine/trajectories/) =="
.venv/bin/riskplan refine "$SCENARIO" --model-dir "$OUT/model" --map "$OUT/map.ot" --out-dir "$OUT/refine"
