#!/usr/bin/env python3
"""Executors benchmark (issue 16): one Monte Carlo campaign on every executor.

    .venv/bin/python benchmarks/executors_bench.py [--refine-dir DIR] [--runs N] [--rounds N]
        [--batch-runs N] [--batch-sweep N ...] [--json]

On scenarios/tank_field.yaml and the refined candidates in ``--refine-dir`` (default
out/tank_field/refine, from ``bash scripts/demo.sh``), the same campaign (every plan x ``--runs``
runs, seed 1, into a new store each time) with

- ``cli-simulate-2``: the baseline, ``riskplan simulate --workers 2`` per plan as a command (the
  C++ thread pool, with the command's start-up and its CSV);
- ``simulate-2``: the same in this process, ``simulate.simulate(..., workers=2)`` per plan (nothing
  stored);
- ``local-1``: ``LocalExecutor(1)`` (in this process);
- ``local-2``: ``LocalExecutor(2)`` (two spawned processes);
- ``dask-2``: ``DaskExecutor()`` on a LocalCluster of two single-threaded worker processes.

Each configuration's wall time includes starting and closing its executor (its start-up is also
given alone), so it is what ``riskplan run`` pays; its CPU time is that of this process and of the
worker processes (reaped when the executor closes), which a loaded machine inflates less. Each round runs every configuration, in an
order that rotates from round to round, so that the machine's load weighs on all alike; figures
are medians over the rounds, with the 1-minute load average of each round. Every campaign's runs
are checked to be bitwise those of the baseline. ``--batch-sweep`` also times local-2 with each
batch size given (one round). Last, the fixed costs of one batch (``per_batch``).
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from riskplan import _core, artifacts, scenario, simulate  # noqa: E402
from riskplan.pipeline import executors as ex  # noqa: E402
from riskplan.pipeline.store import RUN_REAL, PlanRecord, Store  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[1]
SCENARIO = REPO / "scenarios" / "tank_field.yaml"
SEED = 1


def plans_of(refine_dir: pathlib.Path):
    s = scenario.load(SCENARIO)
    out = []
    for t in sorted((refine_dir / "trajectories").glob("*.json")):
        traj = _core.motion.Trajectory.load(str(t))
        out.append((t.stem, str(t.resolve()), simulate.fix_actions(s, simulate.trajectory_model(str(t), traj))))
    if not out:
        sys.exit(f"executors_bench: no trajectories in {refine_dir}/trajectories (run `bash scripts/demo.sh` first)")
    return out


def cpu_s() -> float:
    """CPU seconds of this process and of its finished (reaped) child processes."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def baseline(plans, runs):
    t0, c0 = time.perf_counter(), cpu_s()
    sims = {pid: simulate.simulate(SCENARIO, path, runs=runs, seed=SEED, workers=2) for pid, path, _ in plans}
    return time.perf_counter() - t0, cpu_s() - c0, sims


def cli_baseline(plans, runs, folder):
    """``riskplan simulate --workers 2`` per plan, as a command (its start-up and CSV included)."""
    exe = pathlib.Path(sys.executable).with_name("riskplan")
    t0, c0 = time.perf_counter(), cpu_s()
    for pid, path, _ in plans:
        subprocess.run([str(exe), "simulate", str(SCENARIO), "--trajectory", path, "--runs", str(runs), "--workers",
                        "2", "--seed", str(SEED), "--out", os.path.join(folder, f"{pid}.csv")], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0, cpu_s() - c0


def campaign(plans, runs, executor, batch_runs, folder):
    db = pathlib.Path(tempfile.mkdtemp(dir=folder)) / "bench.db"
    with Store(db) as st:
        e = st.experiment(key="bench", seed=SEED, name="tank_field", scenario_path=str(SCENARIO))
        for pid, path, fixes in plans:
            st.put_plan(e, PlanRecord(pid, "planner", path, artifacts.sha256(path), {"fix_actions": fixes}))
        t0, c0 = time.perf_counter(), cpu_s()
        executor.start()
        started = time.perf_counter() - t0
        r = ex.run_campaign(st, e, plans, runs, SEED, executor, batch_runs=batch_runs)
        executor.close()
        wall, cpu = time.perf_counter() - t0, cpu_s() - c0
        stored = {pid: st.runs(e, pid) for pid, _, _ in plans}
    return wall, cpu, started, r, stored


def same(stored, sims) -> bool:
    return all(np.array_equal(stored[p][c], sims[p].arrays[c], equal_nan=True) for p in sims for c in RUN_REAL) and \
        all(list(stored[p]["outcome"]) == list(sims[p].outcome) for p in sims)


def per_batch(plans, folder, repeats=3):
    """The fixed costs of one batch of 10 runs of the first plan, in this process: pickling the
    task, one store transaction, a worker's first trajectory parse and Simulator build; and 10
    ``Simulator.run`` calls against one ``monte_carlo(threads=1)`` call (CPU, alternating)."""
    import pickle

    pid, path, fixes = plans[0]
    b = ex.Batch(ex.ScenarioText.from_path(SCENARIO), ex.TrajectoryText.from_path(path), pid, tuple(range(10)), SEED,
                 tuple(fixes))
    out = {"batch_bytes": len(pickle.dumps(b))}
    c = time.process_time()
    for _ in range(50):
        pickle.loads(pickle.dumps(b))
    out["pickle_ms"] = (time.process_time() - c) / 50 * 1e3
    c = time.process_time()
    traj = _core.motion.Trajectory.from_json(b.trajectory.text, path)
    out["parse_trajectory_ms"] = (time.process_time() - c) * 1e3
    c = time.process_time()
    sim = simulate.simulator(scenario.loads(b.scenario.text, source=b.scenario.source, base_dir=b.scenario.base_dir))
    out["build_simulator_ms"] = (time.process_time() - c) * 1e3
    rows = ex.run_batch(b)["rows"]
    with Store(pathlib.Path(tempfile.mkdtemp(dir=folder)) / "tx.db") as st:
        e = st.experiment(key="tx", seed=SEED, name="tx", scenario_path=str(SCENARIO))
        st.put_plan(e, PlanRecord(pid, "planner", path, "0" * 64))
        t0 = time.perf_counter()
        for k in range(50):
            st.add_runs(e, pid, dict(rows, run_index=[i + 10 * k for i in range(10)]))
        out["store_batch_ms"] = (time.perf_counter() - t0) / 50 * 1e3
    ratios = []
    for _ in range(repeats):
        c = time.process_time()
        for i in range(10):
            sim.run(traj, SEED, i, list(fixes))
        loop = time.process_time() - c
        c = time.process_time()
        sim.monte_carlo(traj, 10, SEED, 1, fix_actions=list(fixes))
        ratios.append(loop / (time.process_time() - c))
    out["run_loop_over_monte_carlo_cpu"] = ratios
    return out


def make(name):
    return {"local-1": lambda: ex.LocalExecutor(1), "local-2": lambda: ex.LocalExecutor(2),
            "dask-2": lambda: ex.DaskExecutor(None, 2)}[name]()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--refine-dir", type=pathlib.Path, default=REPO / "out" / "tank_field" / "refine")
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--batch-runs", type=int, default=ex.DEFAULT_BATCH_RUNS)
    ap.add_argument("--batch-sweep", type=int, nargs="*", default=[])
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    plans = plans_of(a.refine_dir)
    total = a.runs * len(plans)
    names = ["cli-simulate-2", "simulate-2", "local-1", "local-2", "dask-2"]
    times = {n: [] for n in names}
    cpus = {n: [] for n in names}
    starts = {n: [] for n in names}
    loads, checks = [], []
    with tempfile.TemporaryDirectory() as folder:
        for k in range(a.rounds):
            order = names[k % len(names):] + names[:k % len(names)]
            sims = None
            results = {}
            for n in order:
                if n == "cli-simulate-2":
                    wall, cpu = cli_baseline(plans, a.runs, folder)
                    times[n].append(wall)
                    cpus[n].append(cpu)
                    starts[n].append(0.0)
                elif n == "simulate-2":
                    wall, cpu, sims = baseline(plans, a.runs)
                    times[n].append(wall)
                    cpus[n].append(cpu)
                    starts[n].append(0.0)
                else:
                    wall, cpu, started, r, stored = campaign(plans, a.runs, make(n), a.batch_runs, folder)
                    assert r.stored_runs == total, r.to_json()
                    times[n].append(wall)
                    cpus[n].append(cpu)
                    starts[n].append(started)
                    results[n] = stored
            checks.append(all(same(st, sims) for st in results.values()))
            loads.append(os.getloadavg()[0])
            print(f"round {k + 1}: " + ", ".join(f"{n} {times[n][-1]:.2f} s (CPU {cpus[n][-1]:.2f} s)" for n in names) +
                  f"; load {loads[-1]:.2f}; bitwise equal: {checks[-1]}", file=sys.stderr)
        fixed = per_batch(plans, folder)
        sweep = {}
        for b in a.batch_sweep:
            wall, cpu, started, r, _ = campaign(plans, a.runs, make("local-2"), b, folder)
            sweep[b] = {"wall_s": wall, "cpu_s": cpu, "runs_per_s": total / wall, "batches": r.submitted_batches}
            print(f"local-2 batch_runs {b}: {wall:.2f} s, CPU {cpu:.2f} s ({r.submitted_batches} batches)",
                  file=sys.stderr)
    med = {n: statistics.median(v) for n, v in times.items()}
    cmed = {n: statistics.median(v) for n, v in cpus.items()}
    doc = {"plans": [p for p, _, _ in plans], "runs_per_plan": a.runs, "batch_runs": a.batch_runs, "rounds": a.rounds,
           "load": loads, "bitwise_equal": all(checks),
           "configs": {n: {"wall_s": med[n], "runs_per_s": total / med[n], "rounds_s": times[n],
                           "cpu_s": cmed[n], "cpu_ms_per_run": 1e3 * cmed[n] / total, "rounds_cpu_s": cpus[n],
                           "start_s": statistics.median(starts[n])} for n in names},
           "dask_over_local": med["dask-2"] / med["local-2"], "dask_over_local_cpu": cmed["dask-2"] / cmed["local-2"],
           "local2_over_cli": med["local-2"] / med["cli-simulate-2"],
           "local2_over_simulate2": med["local-2"] / med["simulate-2"],
           "local1_over_local2": med["local-1"] / med["local-2"], "batch_sweep": sweep, "per_batch": fixed}
    if a.json:
        print(json.dumps(doc, indent=2))
        return 0
    print(f"{len(plans)} plans x {a.runs} runs, batch_runs {a.batch_runs}, {a.rounds} rounds (medians), "
          f"load {min(loads):.2f}-{max(loads):.2f}, bitwise equal to the baseline: {doc['bitwise_equal']}")
    print(f"{'config':<12}{'wall s':>10}{'runs/s':>10}{'start s':>10}{'CPU s':>10}{'CPU ms/run':>12}   rounds (wall s)")
    for n in names:
        c = doc["configs"][n]
        print(f"{n:<12}{c['wall_s']:>10.2f}{c['runs_per_s']:>10.2f}{c['start_s']:>10.2f}{c['cpu_s']:>10.2f}"
              f"{c['cpu_ms_per_run']:>12.1f}   " + " ".join(f"{t:.2f}" for t in c["rounds_s"]))
    print(f"dask-2 / local-2: wall {doc['dask_over_local']:.3f}, CPU {doc['dask_over_local_cpu']:.3f}; "
          f"local-2 / cli-simulate-2: {doc['local2_over_cli']:.3f}; local-2 / simulate-2: {doc['local2_over_simulate2']:.3f}; "
          f"local-1 / local-2: {doc['local1_over_local2']:.3f}")
    print(f"per batch of 10 runs of {doc['plans'][0]}: task {fixed['batch_bytes'] / 1e3:.0f} kB, pickle + unpickle "
          f"{fixed['pickle_ms']:.2f} ms, store {fixed['store_batch_ms']:.2f} ms; once per worker: trajectory parse "
          f"{fixed['parse_trajectory_ms']:.1f} ms, Simulator {fixed['build_simulator_ms']:.1f} ms; run() loop / "
          f"monte_carlo CPU " + ", ".join(f"{r:.3f}" for r in fixed["run_loop_over_monte_carlo_cpu"]))
    for b, v in sweep.items():
        print(f"local-2, batch_runs {b}: {v['wall_s']:.2f} s, {v['runs_per_s']:.2f} runs/s, CPU {v['cpu_s']:.2f} s "
              f"({v['batches']} batches)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
