#!/usr/bin/env python3
"""The analogue of the paper's Table II (issue 16): the whole pipeline on scaled scenarios.

    .venv/bin/python benchmarks/table2.py [--runs N] [--quick] [--json] [--keep DIR] [--workers K]

For each row of the paper's Table II (its "depth" read as the roadmap's waypoints, and its
critical states as critical waypoints; a generated scenario needs waypoints >= 3 + critical, so
rows that ask for more critical waypoints than that get as many as fit) and for the 100-waypoint,
35-passage scenario, a scenario from :func:`riskplan.scenario_gen.generate_for_counts` (seed 1) runs
through ``riskplan.pipeline.run`` (map, model, sweep, refinement, N simulated runs per candidate,
selection), with ``motion.unknown_space: map`` as in the default scenario. Printed per row: ID, waypoints and critical waypoints of the generated roadmap, the
selected plan's length (high-level actions), the γ values that produced it (its range), the
planning time (parse + ground + the whole 100-γ sweep, s; the paper's column is its planner's time
for one plan), the number of candidates, and the wall time of the row. The paper's values are
printed beside.
"""

import argparse
import json
import os
import pathlib
import sys
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from riskplan import _core, artifacts, scenario, scenario_gen  # noqa: E402
from riskplan.pipeline import run as pipeline  # noqa: E402

#: The paper's Table II: (ID, depth [states], critical states, length, gamma, planning time s).
PAPER = [(1, 3, 3, 5, 0.95, 0.05), (2, 4, 4, 5, 0.74, 0.06), (3, 5, 5, 6, 0.40, 0.11), (4, 6, 6, 17, 0.57, 0.10),
         (5, 10, 5, 13, 0.67, 0.11), (6, 15, 5, 13, 0.49, 0.14), (7, 20, 6, 17, 0.84, 0.08),
         (8, 30, 10, 52, 0.58, 0.13), (9, 40, 15, 66, 0.84, 0.16), (10, 50, 15, 86, 0.96, 0.21),
         (11, 60, 15, 106, 0.97, 0.29), (12, 70, 15, 126, 0.95, 0.40), (13, 80, 15, 146, 0.59, 0.54),
         (14, 90, 15, 166, 0.57, 0.93), (15, 90, 25, 166, 0.42, 0.98), (16, 90, 35, 166, 0.75, 1.04)]
EXTRA = [(17, 100, 35, None, None, None)]
QUICK = (1, 3, 5, 8, 12, 17)


def row(base: pathlib.Path, rid: int, depth: int, crit: int, runs: int, workers: int) -> dict:
    waypoints = max(depth, 4)
    critical = min(crit, waypoints - 3)
    folder = base / f"s{rid}"
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "scenario.yaml"
    d = scenario_gen.generate_for_counts(waypoints=waypoints, critical=critical, seed=1).to_dict()
    # As the default scenario: the refiner treats never-observed water as the map does (risk: free),
    # since the generated surveys leave the passages' far sides unobserved; the simulation flies
    # in the true scene, so a path through an unseen obstacle shows as collisions.
    d.setdefault("motion", {})["unknown_space"] = "map"
    scenario.dump(scenario.from_dict(d), path)
    t0 = time.perf_counter()
    try:
        r = pipeline.run(path, pipeline.RunOptions(runs=runs, workers=workers, out=folder / "out"))
    except _core.mapping.RoadmapError as e:  # the generated field has no roadmap from start to goal
        return {"id": rid, "asked": [waypoints, critical], "error": str(e), "wall_s": time.perf_counter() - t0}
    wall = time.perf_counter() - t0
    mdoc = artifacts.read(folder / "out" / "model" / "model.json", artifacts.ModelFile)
    cands = artifacts.read(folder / "out" / "candidates.json", artifacts.CandidatesFile)
    chosen = r.selection["chosen"] if r.selection else None
    sel = next((c for c in cands.candidates if c.id == chosen), None)
    t = cands.timings
    return {"id": rid, "waypoints": mdoc.waypoints, "critical_waypoints": mdoc.critical_waypoints,
            "asked": [waypoints, critical], "candidates": len(cands.candidates), "selected": chosen,
            "length": len(sel.actions) if sel else None,
            "gamma_range": [min(sel.gammas), max(sel.gammas)] if sel else None,
            "planning_time_s": t.parse_s + t.ground_s + t.solve_s, "wall_s": wall,
            "stages": {k: v["seconds"] for k, v in r.stages.items()}}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=20, help="simulated runs per candidate (default 20)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--quick", action="store_true", help=f"only the rows {QUICK}")
    ap.add_argument("--rows", type=int, nargs="+", metavar="ID", help="only these rows (IDs 1-17)")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--keep", help="keep the scenarios and outputs under this folder")
    a = ap.parse_args()
    base = pathlib.Path(a.keep) if a.keep else pathlib.Path(tempfile.mkdtemp(prefix="riskplan-table2-"))
    rows = []
    for rid, depth, crit, length, gamma, ptime in PAPER + EXTRA:
        if (a.quick and rid not in QUICK) or (a.rows and rid not in a.rows):
            continue
        r = row(base, rid, depth, crit, a.runs, a.workers)
        r["paper"] = {"depth": depth, "critical": crit, "length": length, "gamma": gamma, "planning_time_s": ptime}
        rows.append(r)
        print(f"row {rid}: {r['wall_s']:.1f} s", file=sys.stderr)
    if a.json:
        print(json.dumps(rows, indent=2))
        return 0
    print(f"{'ID':>3} {'wp':>4} {'crit':>4} {'cands':>5} {'sel':>4} {'len':>4} {'gamma range':>13} {'plan s':>7} "
          f"{'row s':>6} | paper: {'depth':>5} {'crit':>4} {'len':>4} {'gamma':>5} {'plan s':>6}")
    for r in rows:
        if "error" in r:
            print(f"{r['id']:>3} asked {r['asked'][0]} waypoints, {r['asked'][1]} critical: {r['error']}")
            continue
        g = "-" if r["gamma_range"] is None else f"{r['gamma_range'][0]:.2f}-{r['gamma_range'][1]:.2f}"
        p = r["paper"]
        pv = lambda v, f: "-" if v is None else format(v, f)  # noqa: E731
        print(f"{r['id']:>3} {r['waypoints']:>4} {r['critical_waypoints']:>4} {r['candidates']:>5} "
              f"{r['selected'] or '-':>4} {r['length'] if r['length'] is not None else '-':>4} {g:>13} "
              f"{r['planning_time_s']:>7.3f} {r['wall_s']:>6.1f} |        {p['depth']:>5} {p['critical']:>4} "
              f"{pv(p['length'], 'd'):>4} {pv(p['gamma'], '.2f'):>5} {pv(p['planning_time_s'], '.2f'):>6}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
