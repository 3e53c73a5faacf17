#!/usr/bin/env bash
# The main job, as far as the pipeline is built, on the shipped default scenario (the paper's tank
# field), as a chain of stages each reading the previous stage's artifact (docs/formats.md):
#   1. survey the scene with the simulated multibeam sonar into an OctoMap (map.ot + map.json),
#   2. build the roadmap and the PPDDL model from that map (model/: domain.pddl, problem.pddl,
#      roadmap.json, model.json),
#   3. run the gamma sweep, printing the table of candidate plans, saving them (candidates.json)
#      and drawing them (sweep.png),
#   4. refine exactly those candidates into trajectories (OMPL + FCL paths on the octree, helical
#      inspections, LIPB timing), printing the refined plans (refine/refine.json, refine/trajectories/),
#   5. fly each trajectory $RISKPLAN_SIM_RUNS times (default 20, seed 1) in the true scene with the
#      simulator, printing its outcomes, clearances and times (sim/<id>.csv).
# Artifacts go to out/tank_field/ (or $RISKPLAN_OUT); extra arguments go to the sweep.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
OUT=${RISKPLAN_OUT:-out/tank_field}
SCENARIO=scenarios/tank_field.yaml
mkdir -p "$OUT"
echo "== 1. sonar survey -> occupancy map ($OUT/map.ot, $OUT/map.json) =="
.venv/bin/riskplan map "$SCENARIO" --out "$OUT/map.ot"
echo "== 2. roadmap + PPDDL model from the map ($OUT/model/) =="
.venv/bin/riskplan model "$SCENARIO" --map "$OUT/map.ot" --out-dir "$OUT/model"
echo "== 3. gamma sweep: candidate plans ($OUT/candidates.json, $OUT/sweep.png) =="
.venv/bin/riskplan sweep "$OUT/model/domain.pddl" "$OUT/model/problem.pddl" \
  --samples 100 --gamma-range 0.4 1 --seed 1 --out "$OUT/candidates.json" --plot "$OUT/sweep.png" "$@"
echo "== 4. refinement of those candidates: each one's trajectory ($OUT/refine/) =="
.venv/bin/riskplan refine "$SCENARIO" --candidates "$OUT/candidates.json" --out-dir "$OUT/refine"
SIM_RUNS=${RISKPLAN_SIM_RUNS:-20}
echo "== 5. simulation: each trajectory flown $SIM_RUNS times in the true scene ($OUT/sim/) =="
mkdir -p "$OUT/sim"
for t in "$OUT"/refine/trajectories/*.json; do
  id=$(basename "$t" .json)
  echo "-- $id --"
  .venv/bin/riskplan simulate "$SCENARIO" --trajectory "$t" --runs "$SIM_RUNS" --seed 1 --out "$OUT/sim/$id.csv"
done
