#!/usr/bin/env bash
# The main job, as far as the pipeline is built: the gamma sweep on the shipped tank-field
# planning problem, printing the table of candidate plans.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
.venv/bin/riskplan sweep scenarios/planning/tank_field/domain.pddl scenarios/planning/tank_field/problem.pddl \
  --samples 100 --gamma-range 0.4 1 --seed 1 "$@"
