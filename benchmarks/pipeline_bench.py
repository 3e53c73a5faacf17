#!/usr/bin/env python3
"""End-to-end benchmark of ``riskplan run`` (issue 16) on the default scenario.

    .venv/bin/python benchmarks/pipeline_bench.py [--runs N] [--quick] [--json] [--keep DIR]

Each configuration runs ``riskplan run scenarios/tank_field.yaml --runs N`` (default 100 per plan:
every candidate and every hand-written route) from an empty output folder, as a separate process,
and reads its stage times from ``--json``:

- ``local-1``: local processes, 1 worker;
- ``local-2``: local processes, 2 workers;
- ``dask-2``: ``--executor dask`` on a LocalCluster of 2 workers (started by the run);
- ``rerun``: the same command again on the ``local-2`` folder: every stage's inputs unchanged, so
  every stage is skipped and nothing is simulated (the cost of checking).

Reported: total wall time and each stage's seconds per configuration, the Dask overhead against
local processes (dask-2 / local-2), the 1 -> 2 worker speed-up, and whether the three stores hold
the same runs (they must: the same seed gives the same results on any executor and worker count).
Target: under 60 s in total on this machine (2 cores) with 2 workers.
"""

import argparse
import json
import os
import pathlib
import sqlite3
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parent.parent
SCENARIO = REPO / "scenarios" / "tank_field.yaml"


def _riskplan() -> list:
    exe = pathlib.Path(sys.executable).with_name("riskplan")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "riskplan"]


def run_once(out: pathlib.Path, runs: int, extra: list) -> dict:
    cmd = _riskplan() + ["run", str(SCENARIO), "--runs", str(runs), "--out", str(out), "--json", "--quiet"] + extra
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, "OPENBLAS_NUM_THREADS": "1"})
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    doc = json.loads(p.stdout)
    return {"wall_s": wall, "stages": {k: v["seconds"] for k, v in doc["stages"].items()},
            "skipped": [k for k, v in doc["stages"].items() if v["skipped"]], "selected": doc["selection"]["chosen"],
            "plans": len(doc["plans"]), "db": doc["db"], "load_1min": os.getloadavg()[0]}


def stored_runs(db: str) -> list:
    with sqlite3.connect(db) as c:
        return c.execute("SELECT plan_id, run_index, outcome, exec_time_s, min_clearance_m, energy_j FROM runs "
                         "ORDER BY plan_id, run_index").fetchall()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--quick", action="store_true", help="20 runs per plan, no Dask")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--keep", help="keep the output folders under this folder")
    a = ap.parse_args()
    runs = 20 if a.quick else a.runs
    base = pathlib.Path(a.keep) if a.keep else pathlib.Path(tempfile.mkdtemp(prefix="riskplan-pipeline-bench-"))
    configs = [("local-1", ["--workers", "1"]), ("local-2", ["--workers", "2"])]
    if not a.quick:
        configs.append(("dask-2", ["--workers", "2", "--executor", "dask"]))
    results = {}
    for name, extra in configs:
        results[name] = run_once(base / name, runs, extra)
        print(f"{name}: {results[name]['wall_s']:.1f} s", file=sys.stderr)
    results["rerun"] = run_once(base / "local-2", runs, ["--workers", "2"])
    stores = [stored_runs(r["db"]) for k, r in results.items() if k != "rerun"]
    same = all(s == stores[0] for s in stores)
    out = {"runs_per_plan": runs, "configs": results, "same_runs_on_every_executor": same,
           "speedup_1_to_2_workers": results["local-1"]["wall_s"] / results["local-2"]["wall_s"]}
    if "dask-2" in results:
        out["dask_over_local_2"] = results["dask-2"]["wall_s"] / results["local-2"]["wall_s"]
        out["dask_over_local_2_simulate"] = (results["dask-2"]["stages"]["simulate"]
                                             / results["local-2"]["stages"]["simulate"])
    if a.json:
        print(json.dumps(out, indent=2))
        return 0
    stages = list(results["local-1"]["stages"])
    print(f"riskplan run, default scenario, {runs} runs per plan ({results['local-1']['plans']} plans)")
    print(f"{'config':<8} {'total s':>8} " + " ".join(f"{s:>8}" for s in stages) + "  selected")
    for k, r in results.items():
        print(f"{k:<8} {r['wall_s']:>8.1f} " + " ".join(f"{r['stages'].get(s, 0.0):>8.2f}" for s in stages)
              + f"  {r['selected']}")
    print(f"1 -> 2 workers: {out['speedup_1_to_2_workers']:.2f}x; same runs on every executor: {same}")
    if "dask_over_local_2" in out:
        print(f"Dask LocalCluster(2) / local processes (2): {out['dask_over_local_2']:.2f}x total, "
              f"{out['dask_over_local_2_simulate']:.2f}x the simulate stage")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
