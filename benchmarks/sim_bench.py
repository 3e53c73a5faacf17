#!/usr/bin/env python3
"""Simulation benchmark (issue 15): riskplan.sim's Monte Carlo on the default scenario's trajectories.

    .venv/bin/python benchmarks/sim_bench.py [--quick] [--json] [--refine-dir DIR] [--rounds N] [--runs N]

On scenarios/tank_field.yaml, every refined candidate trajectory (``--refine-dir``: a folder that
``riskplan refine`` wrote, e.g. out/tank_field/refine from ``bash scripts/demo.sh``; by default
the survey, model, sweep and refinement run here first, not timed), with the scenario's
simulation settings (navigation error, current, perturbation; monitoring on, 0.01 s step):

- ``per_core``: the real-time factor of ``Simulator.monte_carlo`` on 1 thread (simulated seconds
  over wall seconds of the call, all trajectories together; per trajectory too, and the time of
  one 550 s mission at that rate); also over process CPU time, which a loaded machine inflates
  less;
- ``scaling``: the same runs on 2 threads, real-time factor over the 1-thread one;
- ``vs_pybullet``: the same vehicle model flown from Python with pybullet (benchmarks/sim_pybullet.py),
  same trajectory, same step, monitoring every object every step with getClosestPoints: the
  real-time factor of 1 riskplan thread over pybullet's (and pybullet without monitoring);
- ``vs_no_cull``: riskplan with ``SimOptions.cull`` off (FCL distance to every object at every
  step) against culling on, 1 thread.

The measurements are interleaved: each round runs every configuration on every trajectory, in
an order that rotates from round to round, so that the machine's load weighs on all of them
alike; the figures are medians over rounds, with the 1-minute load average of each round.

Targets: >= 5,000x per core (a 550 s mission in < 110 ms), goal 10,000x; 1 -> 2 threads >= 1.8x.
"""

import argparse
import os
import pathlib
import statistics
import sys
import tempfile
import time

# NumPy's BLAS threads would spin beside the simulator's workers on a 2-core machine; nothing
# here needs them. Set before NumPy is first imported.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "benchmarks"))

from riskplan import _core, refine, scenario, simulate  # noqa: E402
from riskplan._io import json_dumps  # noqa: E402

import sim_pybullet  # noqa: E402

TARGET_RTF, GOAL_RTF, TARGET_SCALING, MISSION_S = 5000.0, 10000.0, 1.8, 550.0


def load_trajectories(s, refine_dir):
    """[(path, Trajectory)] of every refined candidate in ``refine_dir``'s refine.json (the
    pipeline runs into ``refine_dir`` first when it has none)."""
    rj = os.path.join(refine_dir, "refine.json")
    if not os.path.exists(rj):
        refine.refine(s, out_dir=refine_dir)
    from riskplan import artifacts

    doc = artifacts.read(rj, artifacts.RefineFile)
    out = []
    for p in doc.plans:
        if p.ok and p.trajectory is not None:
            path = artifacts.resolve(rj, p.trajectory)
            out.append((path, refine.load_trajectory(path)))
    if not out:
        raise SystemExit(f"sim_bench: {rj} lists no refined trajectory")
    return out


class Case:
    """One trajectory with what every configuration needs: its fix actions, its pybullet reference."""

    def __init__(self, s, path, traj):
        self.path, self.traj, self.plan_id = path, traj, traj.plan_id
        self.fixes = simulate.fix_actions(s, simulate.trajectory_model(path, traj))
        self.reference = sim_pybullet.Reference.from_trajectory(traj)


def run_riskplan(sim, case, runs, seed, threads):
    w0, c0 = time.perf_counter(), time.process_time()
    mc = sim.monte_carlo(case.traj, runs, seed, threads, fix_actions=list(case.fixes))
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    outcomes = [str(o) for o in mc.outcome]
    steps = sum(r.steps for r in mc.runs)
    return {"simulated_s": float(mc.simulated_s), "wall_s": wall, "cpu_s": cpu, "steps": steps,
            "queries_per_step": float(np.sum(np.asarray(mc.distance_queries))) / max(1, steps),
            "exec_time_s": float(np.median(np.asarray(mc.exec_time_s))),
            "min_clearance_m": float(np.min(np.asarray(mc.min_clearance_m))),
            "collided": int(np.count_nonzero(np.asarray(mc.collided))),
            "completed": sum(o == "completed" for o in outcomes),
            "rms_tracking_error_m": float(np.median(np.asarray(mc.rms_tracking_error_m)))}


def run_pybullet(s, case, monitor, step_s, vehicle, warning_m):
    c0 = time.process_time()
    r = sim_pybullet.fly(case.reference, scenario.scene_spec(s), s.scene.seafloor_z, monitor=monitor, step_s=step_s,
                         vehicle=vehicle, warning_distance_m=warning_m,
                         current_mps=tuple(s.environment.current.mean_mps))
    return {"simulated_s": r.simulated_s, "wall_s": r.wall_s, "cpu_s": time.process_time() - c0,
            "exec_time_s": r.exec_time_s, "min_clearance_m": r.min_clearance_m, "outcome": r.outcome,
            "contacts": r.contacts, "near_misses": r.near_misses, "rms_tracking_error_m": r.rms_tracking_error_m}


def rtf(rows, key="wall_s"):
    sim_s, t = sum(r["simulated_s"] for r in rows), sum(r[key] for r in rows)
    return sim_s / t if t > 0 else float("inf")


def median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def measure(s, cases, rounds, runs, seed, with_pybullet):
    """Interleaved rounds: every configuration on every trajectory per round. Returns the raw
    rows per configuration and round, and the load average at each round's start."""
    config = simulate.sim_config(s)
    scene = scenario.build_scene(s)
    culled = _core.sim.Simulator(scene, config)
    config_all = simulate.sim_config(s)
    config_all.options.cull = False
    every = _core.sim.Simulator(scene, config_all)
    step_s, warning_m = config.options.step_s, config.options.warning_distance_m
    vehicle = sim_pybullet.Vehicle.from_params(config.vehicle)
    jobs = {"riskplan_1": lambda c: run_riskplan(culled, c, runs, seed, 1),
            "riskplan_2": lambda c: run_riskplan(culled, c, runs, seed, 2),
            "riskplan_no_cull": lambda c: run_riskplan(every, c, runs, seed, 1)}
    if with_pybullet:
        jobs["pybullet"] = lambda c: run_pybullet(s, c, True, step_s, vehicle, warning_m)
        jobs["pybullet_no_monitor"] = lambda c: run_pybullet(s, c, False, step_s, vehicle, warning_m)
    names = list(jobs)
    rows = {n: [[] for _ in range(rounds)] for n in names}
    loads = []
    for r in range(rounds):
        loads.append(os.getloadavg()[0])
        order = names[r % len(names):] + names[:r % len(names)]
        for case in cases:
            for n in order:
                rows[n][r].append({"plan_id": case.plan_id, **jobs[n](case)})
        print(f"sim_bench: round {r + 1}/{rounds} done (load {loads[-1]:.2f})", file=sys.stderr)
    return rows, loads, {"step_s": step_s, "warning_distance_m": warning_m}


def summarize(rows, loads, cases, runs, rounds, settings):
    def per_round(name, key="wall_s"):
        return [rtf(rr, key) for rr in rows[name]]

    def ratios(a, b, key="wall_s"):
        return [x / y for x, y in zip(per_round(a, key), per_round(b, key))]

    def ratio(a, b):
        return median(ratios(a, b))

    one = median(per_round("riskplan_1"))
    out = {"scenario": "tank_field", "trajectories": [c.plan_id for c in cases], "rounds": rounds,
           "runs_per_trajectory": runs, **settings, "cpu_count": os.cpu_count(),
           "load_average_1min": {"per_round": loads, "median": median(loads), "max": max(loads)}}
    out["per_core"] = {
        "real_time_factor": one, "real_time_factor_cpu": median(per_round("riskplan_1", "cpu_s")),
        "per_round": per_round("riskplan_1"), "best_round": max(per_round("riskplan_1")),
        "mission_550s_ms": MISSION_S / one * 1e3, "target": TARGET_RTF, "goal": GOAL_RTF,
        "met": one >= TARGET_RTF, "goal_met": one >= GOAL_RTF,
        "per_trajectory": {c.plan_id: {
            "real_time_factor": median([rr[i]["simulated_s"] / rr[i]["wall_s"] for rr in rows["riskplan_1"]]),
            "nominal_duration_s": float(c.traj.duration_s),
            "ms_per_run": median([rr[i]["wall_s"] / runs * 1e3 for rr in rows["riskplan_1"]]),
            "exec_time_s_median": rows["riskplan_1"][0][i]["exec_time_s"],
            "min_clearance_m": rows["riskplan_1"][0][i]["min_clearance_m"],
            "collided_runs": rows["riskplan_1"][0][i]["collided"],
            "completed_runs": rows["riskplan_1"][0][i]["completed"],
            "rms_tracking_error_m_median": rows["riskplan_1"][0][i]["rms_tracking_error_m"]}
            for i, c in enumerate(cases)}}
    sc = ratio("riskplan_2", "riskplan_1")
    out["scaling"] = {"real_time_factor_2_threads": median(per_round("riskplan_2")), "speedup": sc,
                      "per_round": ratios("riskplan_2", "riskplan_1"),
                      "target": TARGET_SCALING, "met": sc >= TARGET_SCALING}
    nc = median(per_round("riskplan_no_cull"))
    def queries(name):  # primitive distance queries per physics step, all trajectories of the first round
        rr = rows[name][0]
        return sum(r["queries_per_step"] * r["steps"] for r in rr) / max(1, sum(r["steps"] for r in rr))

    out["vs_no_cull"] = {"real_time_factor_no_cull": nc, "ratio": ratio("riskplan_1", "riskplan_no_cull"),
                         "per_round": ratios("riskplan_1", "riskplan_no_cull"),
                         "queries_per_step_cull": queries("riskplan_1"), "queries_per_step_no_cull": queries("riskplan_no_cull")}
    if "pybullet" in rows:
        out["vs_pybullet"] = {
            "real_time_factor_pybullet": median(per_round("pybullet")),
            "real_time_factor_pybullet_no_monitor": median(per_round("pybullet_no_monitor")),
            "ratio": ratio("riskplan_1", "pybullet"), "per_round": ratios("riskplan_1", "pybullet"),
            "ratio_cpu": median(ratios("riskplan_1", "pybullet", "cpu_s")),
            "monitoring_cost": ratio("pybullet_no_monitor", "pybullet"),
            "per_trajectory": {c.plan_id: {k: rows["pybullet"][0][i][k] for k in
                                           ("outcome", "exec_time_s", "min_clearance_m", "contacts", "near_misses",
                                            "rms_tracking_error_m")} for i, c in enumerate(cases)}}
    else:
        out["vs_pybullet"] = None
    return out


def pybullet_skipped(no_pybullet):
    """Why the pybullet baseline is not run, or None when it is."""
    if no_pybullet:
        return "--no-pybullet"
    try:
        import pybullet  # noqa: F401
    except ImportError:
        return "pybullet is not installed: .venv/bin/python -m pip install pybullet==3.2.7 (riskplan[bench])"
    return None


def report(out):
    pc, sc, nc, pb = out["per_core"], out["scaling"], out["vs_no_cull"], out["vs_pybullet"]
    ld = out["load_average_1min"]
    print(f"{len(out['trajectories'])} trajectories ({', '.join(out['trajectories'])}), {out['runs_per_trajectory']} runs "
          f"each, {out['rounds']} interleaved rounds, step {out['step_s']} s, monitoring on; "
          f"{out['cpu_count']} cores, load average {ld['median']:.2f} (max {ld['max']:.2f})")
    print(f"\nper core (1 thread): real-time factor {pc['real_time_factor']:,.0f}x (over CPU time "
          f"{pc['real_time_factor_cpu']:,.0f}x); a 550 s mission in {pc['mission_550s_ms']:.1f} ms: target 5,000x "
          f"{'met' if pc['met'] else 'NOT met'}, goal 10,000x {'met' if pc['goal_met'] else 'not met'}; per round "
          f"{', '.join(f'{x:,.0f}' for x in pc['per_round'])}")
    print(f"  {'plan':<6} {'nominal s':>9} {'RTF':>9} {'ms/run':>8} {'exec s':>8} {'min clr m':>9} {'collided':>8} "
          f"{'completed':>9} {'rms err m':>9}")
    for pid, p in pc["per_trajectory"].items():
        print(f"  {pid:<6} {p['nominal_duration_s']:>9.1f} {p['real_time_factor']:>9,.0f} {p['ms_per_run']:>8.1f} "
              f"{p['exec_time_s_median']:>8.1f} {p['min_clearance_m']:>9.3f} {p['collided_runs']:>8} "
              f"{p['completed_runs']:>9} {p['rms_tracking_error_m_median']:>9.3f}")
    print(f"\n1 -> 2 threads: {sc['speedup']:.2f}x ({sc['real_time_factor_2_threads']:,.0f}x on 2 threads): "
          f"target 1.8x {'met' if sc['met'] else 'NOT met'}; per round "
          f"{', '.join(f'{x:.2f}' for x in sc['per_round'])}")
    print(f"culling on / monitoring every object every step: {nc['ratio']:.2f}x "
          f"(no culling {nc['real_time_factor_no_cull']:,.0f}x); primitive distance queries per step "
          f"{nc['queries_per_step_cull']:.2f} against {nc['queries_per_step_no_cull']:.2f}")
    if pb is None:
        print(f"riskplan / pybullet: not measured ({out['pybullet_skipped']})")
        return
    print(f"riskplan (1 thread) / pybullet loop (getClosestPoints on every object every step): {pb['ratio']:,.0f}x "
          f"(over CPU time {pb['ratio_cpu']:,.0f}x); pybullet {pb['real_time_factor_pybullet']:,.0f}x, without "
          f"monitoring {pb['real_time_factor_pybullet_no_monitor']:,.0f}x (monitoring costs {pb['monitoring_cost']:.2f}x)")
    print(f"  pybullet runs (same model, PD tracker, no navigation error):")
    for pid, p in pb["per_trajectory"].items():
        print(f"  {pid:<6} {p['outcome']:<10} exec {p['exec_time_s']:7.1f} s, min clearance {p['min_clearance_m']:.3f} m, "
              f"contacts {p['contacts']}, near misses {p['near_misses']}, rms tracking error {p['rms_tracking_error_m']:.3f} m")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="2 rounds of 2 runs per trajectory (default 5 rounds of 4 runs)")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--refine-dir", help="a folder riskplan refine wrote (default: run the pipeline into a temporary one)")
    ap.add_argument("--rounds", type=int, help="interleaved rounds")
    ap.add_argument("--runs", type=int, help="Monte Carlo runs per trajectory and configuration (even, for 2 threads)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-pybullet", action="store_true", help="skip the pybullet baseline")
    a = ap.parse_args(argv)
    rounds = a.rounds or (2 if a.quick else 5)
    runs = a.runs or (2 if a.quick else 4)
    if rounds < 1 or runs < 2:
        ap.error("--rounds must be >= 1 and --runs >= 2 (two threads need two runs)")
    skipped = pybullet_skipped(a.no_pybullet)
    s = scenario.load(REPO / "scenarios" / "tank_field.yaml")
    with tempfile.TemporaryDirectory() as tmp:
        cases = [Case(s, path, traj) for path, traj in load_trajectories(s, a.refine_dir or tmp)]
        rows, loads, settings = measure(s, cases, rounds, runs, a.seed, skipped is None)
    out = summarize(rows, loads, cases, runs, rounds, settings)
    out["pybullet_skipped"] = skipped
    if a.json:
        sys.stdout.write(json_dumps(out) + "\n")
    else:
        report(out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
