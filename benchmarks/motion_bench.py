#!/usr/bin/env python3
"""Plan-refinement benchmark (issue 4): the default scenario's candidate plans -> trajectories.

    .venv/bin/python benchmarks/motion_bench.py [--quick] [--json] [--map MAP.ot]

On scenarios/tank_field.yaml (its survey, roadmap and gamma sweep, computed once and not timed):

- ``setup``: building the refiner on the map (FCL octree, dense grid and distance transform);
- per plan: refinement time (best of the repeats, wall and process CPU time, which is what the
  target counts on this shared machine), the time parameterization's share, the low-level length,
  duration and minimum clearance along the trajectory;
- per action: its refinement time, method, path length, the straight-line lower bound and their
  ratio (moves: start to end; helices: the exact helix plus the way back), and the minimum
  clearance of its samples;
- ``forced_ompl``: the same plans with the straight-line shortcut off, so every move is an OMPL
  query, for each planner (RRTConnect, RRT*, Informed RRT*, BIT*; optimizing planners with the
  scenario's max_iterations), to show what the planners cost and how long their paths are.

Target: all candidate plans refined in under 1 s in total (default settings).
"""

import argparse
import os
import pathlib
import sys
import tempfile
import time

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[1]

from riskplan import _core, model, planning, refine, scenario  # noqa: E402
from riskplan._io import json_dumps  # noqa: E402


def timed(fn, repeats):
    best_wall, best_cpu, out = float("inf"), float("inf"), None
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        res = fn()
        wall, cpu = time.perf_counter() - w0, time.process_time() - c0
        if wall < best_wall:
            best_wall, out = wall, res  # the figures of the fastest repeat
        best_cpu = min(best_cpu, cpu)
    return best_wall, best_cpu, out


def plan_figures(refiner, result):
    tr = result.trajectory
    clear = refiner.clearance(np.ascontiguousarray(tr.position)) if result.ok else None
    actions = []
    for a in result.actions:
        entry = {"name": a.name, "method": a.method, "ok": a.ok, "time_ms": a.planning_s * 1e3,
                 "path_length_m": a.path_length_m, "straight_length_m": a.straight_length_m,
                 "length_ratio": a.path_length_m / a.straight_length_m if a.straight_length_m > 0 else None}
        if result.ok:
            sel = np.asarray(tr.action) == a.index
            entry["min_clearance_m"] = float(np.nanmin(clear[sel])) if sel.any() else None
        actions.append(entry)
    return {"ok": result.ok, "reason": result.reason or None,
            "low_level_length_m": tr.length_m if result.ok else None,
            "duration_s": tr.duration_s if result.ok else None,
            "min_clearance_m": float(np.nanmin(clear)) if result.ok else None,
            "timing_ms": result.timing_s * 1e3, "actions": actions}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats, two planners in the forced-OMPL pass")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--map", help="an occupancy map of the default scenario, with its map.json (default: survey now)")
    a = ap.parse_args(argv)
    repeats = 3 if a.quick else 10
    s = scenario.load(REPO / "scenarios" / "tank_field.yaml")
    occupancy = model.load_map(a.map)[0] if a.map else model.build_map(s, quality=False)[0]
    with tempfile.TemporaryDirectory() as tmp:
        model.build_model(s, occupancy, tmp)
        roadmap = refine.load_roadmap(os.path.join(tmp, "roadmap.json"))
        problem = planning.load([os.path.join(tmp, "domain.pddl"), os.path.join(tmp, "problem.pddl")])
    sw = s.sweep
    sweep = planning.sweep(problem, samples=sw.samples, gamma_range=tuple(sw.gamma_range), seed=sw.seed,
                           dead_ends=sw.dead_ends, dead_end_penalty=sw.dead_end_penalty)
    plans = [(c.id, refine.plan_actions(s, roadmap, list(c.plan))) for c in sweep.candidates]
    options = refine.refine_options(s)
    setup_wall, setup_cpu, refiner = timed(lambda: _core.motion.Refiner(occupancy, options), max(1, repeats // 3))
    out = {"scenario": s.name, "candidates": len(plans), "repeats": repeats,
           "setup": {"wall_s": setup_wall, "cpu_s": setup_cpu}, "plans": {}}
    total_wall = total_cpu = 0.0
    for pid, actions in plans:
        wall, cpu, res = timed(lambda: refiner.refine_plan(pid, actions), repeats)
        total_wall += wall
        total_cpu += cpu
        out["plans"][pid] = {"wall_ms": wall * 1e3, "cpu_ms": cpu * 1e3, **plan_figures(refiner, res)}
    out["all_plans"] = {"wall_s": total_wall, "cpu_s": total_cpu, "target_s": 1.0, "met": total_cpu < 1.0}
    planners = ["rrt_connect", "bit_star"] if a.quick else ["rrt_connect", "rrt_star", "informed_rrt_star", "bit_star"]
    forced = {}
    for name in planners:
        o = refine.refine_options(s)
        o.try_straight_line = False
        o.planner = name
        r = _core.motion.Refiner(occupancy, o)
        entry = {}
        for pid, actions in plans:
            wall, cpu, res = timed(lambda: r.refine_plan(pid, actions), 1)
            moves = [x for x in res.actions if x.kind == "move" and x.straight_length_m > 0]
            entry[pid] = {"ok": res.ok, "reason": res.reason or None, "wall_ms": wall * 1e3, "cpu_ms": cpu * 1e3,
                          "move_ms_mean": float(np.mean([x.planning_s for x in moves]) * 1e3) if moves else None,
                          "move_length_ratio_max": max((x.path_length_m / x.straight_length_m for x in moves), default=None),
                          "low_level_length_m": res.trajectory.length_m if res.ok else None}
        forced[name] = entry
    out["forced_ompl"] = forced
    if a.json:
        sys.stdout.write(json_dumps(out) + "\n")  # strict JSON: a figure that is not finite is null
        return 0
    print(f"refiner setup on the map: {setup_wall * 1e3:.1f} ms wall, {setup_cpu * 1e3:.1f} ms CPU")
    for pid, p in out["plans"].items():
        print(f"\n{pid}: {'ok' if p['ok'] else 'FAILED: ' + p['reason']}; refine {p['wall_ms']:.1f} ms wall, {p['cpu_ms']:.1f} ms CPU "
              f"(timing {p['timing_ms']:.1f} ms); length {p['low_level_length_m']:.2f} m, duration {p['duration_s']:.1f} s, "
              f"min clearance {p['min_clearance_m']:.3f} m")
        print(f"  {'action':<30} {'method':<18} {'ms':>7} {'path m':>8} {'straight m':>10} {'ratio':>6} {'min clr m':>9}")
        for x in p["actions"]:
            ratio = f"{x['length_ratio']:.3f}" if x["length_ratio"] is not None else "-"
            mc = f"{x['min_clearance_m']:.3f}" if x.get("min_clearance_m") is not None else "-"
            print(f"  {x['name']:<30} {x['method']:<18} {x['time_ms']:>7.2f} {x['path_length_m']:>8.2f} "
                  f"{x['straight_length_m']:>10.2f} {ratio:>6} {mc:>9}")
    t = out["all_plans"]
    print(f"\nall {len(plans)} plans: {t['wall_s'] * 1e3:.1f} ms wall, {t['cpu_s'] * 1e3:.1f} ms CPU "
          f"(target < 1 s: {'met' if t['met'] else 'NOT met'})")
    print("\nevery move through OMPL (no straight-line shortcut):")
    for name, entry in forced.items():
        for pid, e in entry.items():
            if e["ok"]:
                print(f"  {name:<18} {pid}: {e['cpu_ms']:8.1f} ms CPU, {e['move_ms_mean']:6.1f} ms per move, "
                      f"max move length ratio {e['move_length_ratio_max']:.3f}, length {e['low_level_length_m']:.2f} m")
            else:
                print(f"  {name:<18} {pid}: FAILED {e['reason']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
