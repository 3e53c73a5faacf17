#!/usr/bin/env python3
"""Model-generation benchmark (issue 3): time from a scenario file to its PPDDL files.

    .venv/bin/python benchmarks/model_bench.py [--quick] [--json]

For the default scenario (scenarios/tank_field.yaml) and the largest scaled scenario of
riskplan.scenario_gen (100 waypoints, 35 critical passages, seed 1):

- ``from_map_s``: scenario file + an occupancy map already on disk (.ot) -> roadmap.json,
  domain.pddl, problem.pddl (load the scenario, load the map, build the roadmap, write the
  model): the ``riskplan model --map`` path. Target: under 2 s for the default scenario.
- ``end_to_end_s``: the same without a map: the sonar survey and the map insertion first.
- the roadmap's stages (clearance grid, critical-passage search, edges), its counts and the
  generated model's size; for the default scenario also the gamma sweep of the scenario
  (its samples, range and seed) and its candidate plans.

Each time is the best of several repeats (the survey once in --quick mode).
"""

import argparse
import os
import pathlib
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parents[1]

import riskplan  # noqa: E402
from riskplan import _core, model, scenario, scenario_gen  # noqa: E402
from riskplan._io import json_dumps  # noqa: E402


def best(fn, repeats):
    out, times = None, []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def bench_one(label, scenario_path, work, repeats, sweep=False):
    s = scenario.load(scenario_path)
    map_path = os.path.join(work, f"{label}.ot")
    t0 = time.perf_counter()
    occupancy, mstats = model.build_map(s, quality=False)
    survey_and_map_s = time.perf_counter() - t0
    model.save_map(occupancy, mstats, map_path)

    def from_map():
        sc = scenario.load(scenario_path)
        return model.build_model(sc, map_path, os.path.join(work, label))

    from_map_s, out = best(from_map, repeats)
    end_to_end_s, _ = best(lambda: model.build_model(scenario.load(scenario_path), None, os.path.join(work, label + "_e2e")),
                           1 if repeats <= 2 else 2)
    folder = os.path.join(work, label)  # model.json's paths are relative to its folder
    rm = _core.mapping.Roadmap.load(os.path.join(folder, out["roadmap"]))
    probs = sorted(e.collision_probability for e in rm.edges)
    res = {
        "scenario": str(scenario_path),
        "waypoints": out["waypoints"],
        "critical_waypoints": out["critical_waypoints"],
        "automatic_critical_waypoints": out["automatic_critical_waypoints"],
        "edges": out["edges"],
        "actions": out["actions"],
        "pings": mstats["survey"]["pings"],
        "rays": mstats["survey"]["rays"],
        "from_map_s": from_map_s,
        "end_to_end_s": end_to_end_s,
        "survey_and_map_s": survey_and_map_s,
        "roadmap_stages_s": {"clearance_s": rm.stats.clearance_s, "critical_s": rm.stats.critical_s,
                             "edges_s": rm.stats.edges_s},
        "pairs_tested": rm.stats.pairs_tested,
        "edges_blocked": rm.stats.edges_blocked,
        "collision_probability": {"median": probs[len(probs) // 2] if probs else None, "max": probs[-1] if probs else None},
    }
    if sweep:
        sw = s.sweep
        t0 = time.perf_counter()
        problem = riskplan.load([os.path.join(folder, out["domain"]), os.path.join(folder, out["problem"])])
        r = riskplan.sweep(problem, samples=sw.samples, gamma_range=tuple(sw.gamma_range), seed=sw.seed)
        res["sweep"] = {
            "s": time.perf_counter() - t0,
            "gammas": len(r.gammas),
            "infeasible": len(r.infeasible_gammas),
            "candidates": [{"id": c.id, "gamma_range": [min(c.gammas), max(c.gammas)], "gammas": len(c.gammas),
                            "expected_cost_min": c.expected_cost, "variance": c.cost_variance,
                            "through_quad_passage": any("quad_passage" in a for a in c.plan),
                            "plan": list(c.plan)} for c in r.candidates],
        }
    return res


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer repeats")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args(argv)
    repeats = 2 if args.quick else 5
    out = {"cores": os.cpu_count()}
    with tempfile.TemporaryDirectory(prefix="riskplan_model_bench_") as work:
        out["default"] = bench_one("tank_field", REPO / "scenarios" / "tank_field.yaml", work, repeats, sweep=True)
        big = os.path.join(work, "scaled_100_35.yaml")
        scenario.dump(scenario_gen.generate_for_counts(waypoints=100, critical=35, seed=1), big)
        out["scaled_100_35"] = bench_one("scaled", big, work, max(1, repeats // 2))
    out["target_default_from_map_s"] = 2.0
    out["target_met"] = out["default"]["from_map_s"] < 2.0
    if args.json:
        sys.stdout.write(json_dumps(out) + "\n")  # strict JSON: a figure that is not finite is null
        return 0
    for key in ("default", "scaled_100_35"):
        r = out[key]
        st = r["roadmap_stages_s"]
        print(f"{key}: {r['waypoints']} waypoints ({r['critical_waypoints']} critical, {r['automatic_critical_waypoints']} found), "
              f"{r['edges']} edges of {r['pairs_tested']} pairs, {r['actions']} PPDDL actions")
        print(f"  scenario + map -> PPDDL: {r['from_map_s']:.3f} s (clearance {st['clearance_s']:.3f} s, critical "
              f"{st['critical_s']:.3f} s, edges {st['edges_s']:.3f} s)")
        print(f"  scenario -> PPDDL with the survey: {r['end_to_end_s']:.3f} s ({r['pings']} pings, {r['rays']} rays; "
              f"survey + map {r['survey_and_map_s']:.3f} s)")
        if "sweep" in r:
            sw = r["sweep"]
            print(f"  sweep: {sw['gammas']} gammas in {sw['s']:.3f} s, {len(sw['candidates'])} candidates, "
                  f"{sw['infeasible']} infeasible")
            for c in sw["candidates"]:
                lo, hi = c["gamma_range"]
                print(f"    {c['id']}: gamma {lo:.3f}-{hi:.3f} ({c['gammas']}), E[C] {c['expected_cost_min']:.3f} min, "
                      f"Var {c['variance']:.3f}, {'through' if c['through_quad_passage'] else 'around'} the quad passage")
    print(f"default scenario + map -> PPDDL under 2 s: {'yes' if out['target_met'] else 'NO'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
