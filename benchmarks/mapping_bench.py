#!/usr/bin/env python3
"""Mapping benchmarks (issue 3): sonar ray casting per core and on all cores, map insertion
against OctoMap's own insertPointCloud on the same point clouds in the same run, and map quality.

    .venv/bin/python benchmarks/mapping_bench.py [--quick] [--json]

Scene: the default scenario (scenarios/tank_field.yaml through riskplan.scenario.build_scene)
when it loads, else a built-in field of primitives. Ray casting: a lawnmower over the scene's
bounds 10 m above the seafloor, sonar pitched 20 degrees down, P900-90 defaults (512 beams x 8
elevation rays), seed 1. Insertion and map quality: the default scenario's own survey, sonar,
sensor model and mapped volume (what `riskplan map` does), against raw insertPointCloud calls
on the same clouds; riskplan's insertion is timed on one thread and on all cores. Every figure
is the best of several repeats.
"""

import argparse
import math
import os
import pathlib
import sys
import time

import numpy as np

from riskplan import _core as core
from riskplan._io import json_dumps

REPO = pathlib.Path(__file__).resolve().parents[1]


def default_scene():
    """(scene, name, scenario): the tank field scenario, or a stand-in field (scenario None)
    when it cannot be loaded."""
    try:
        from riskplan import scenario as sc

        s = sc.load(REPO / "scenarios" / "tank_field.yaml")
        return sc.build_scene(s), "scenarios/tank_field.yaml", s
    except Exception as e:  # the scenario layer is developed separately; the bench must still run
        print(f"mapping_bench: default scenario unavailable ({type(e).__name__}: {e}); using a built-in field",
              file=sys.stderr)
    s = core.mapping.Scene()
    for x in (-1.8, 1.8):
        for y in (-1.8, 1.8):
            s.add_cylinder((20 + x, y, -15), 1.3, 10.0, object="quad_tank")
    s.add_cylinder((20, 25, -14), 2.5, 12.0, object="large_tank")
    s.add_box((0, -20, -11.5), (5, 5, 0.5), object="platform")
    s.add_cylinder((-10, 10, -18), 1.5, 10.0, axis=(1, 0, 0), object="horizontal_tank")
    s.add_sphere((35, -10, -19), 1.0, object="clutter")
    s.add_seafloor(-20)
    return s, "built-in field", None


def lawnmower(scene, spacing=10.0):
    lo, hi = scene.bounds
    z = (scene.seafloor_z if not math.isnan(scene.seafloor_z) else lo[2]) + 10.0
    x0, x1 = lo[0] - 10, hi[0] + 10
    ys = np.arange(lo[1] - 10, hi[1] + 10 + 1e-9, spacing)
    pts = []
    for i, y in enumerate(ys):
        a, b = (x0, x1) if i % 2 == 0 else (x1, x0)
        pts += [(a, y, z), (b, y, z)]
    return np.array(pts)


def best(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer pings and repeats")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--resolution", type=float, default=0.5, help="map resolution (m)")
    args = ap.parse_args(argv)
    repeats = 2 if args.quick else 5
    scene, scene_name, scen = default_scene()
    sonar = core.mapping.SonarModel()
    path = lawnmower(scene)
    poses = core.mapping.survey_poses(path, speed_mps=1.0, ping_rate_hz=sonar.ping_rate_hz, pitch_rad=math.radians(20))
    if args.quick:
        poses = poses[: min(len(poses), 300)]
    cores = os.cpu_count() or 1
    out = {"scene": scene_name, "pings": int(len(poses)), "beams": sonar.beams, "elevation_rays": sonar.elevation_rays,
           "cores": cores}

    # Sonar ray casting.
    scan = core.mapping.sonar_survey(scene, sonar, poses, seed=1, threads=1)
    rays = scan.rays
    t1 = best(lambda: core.mapping.sonar_survey(scene, sonar, poses, seed=1, threads=1), repeats)
    tn = best(lambda: core.mapping.sonar_survey(scene, sonar, poses, seed=1, threads=0), repeats)
    out["survey"] = {"rays": int(rays), "rays_per_s_1_thread": rays / t1, "rays_per_s_all_cores": rays / tn,
                     "speedup": t1 / tn, "hit_fraction": float(scan.hit.mean())}

    # Batch Scene.raycast on the same rays (origins repeated per ray).
    n = min(400_000, rays)
    rng = np.random.default_rng(1)
    lo, hi = scene.bounds
    o = rng.uniform(lo, hi, size=(n, 3))
    d = rng.normal(size=(n, 3))
    r1 = best(lambda: scene.raycast(o, d, sonar.max_range_m, threads=1), repeats)
    rn = best(lambda: scene.raycast(o, d, sonar.max_range_m, threads=0), repeats)
    out["raycast"] = {"rays": n, "rays_per_s_1_thread": n / r1, "rays_per_s_all_cores": n / rn}

    # Insertion: OccupancyMap.insert_scan (builds each ping's cloud, traces rays, applies the
    # updates, crops to the mapped volume) against raw insertPointCloud calls on the same clouds,
    # prepared before timing, in this run.
    resolution = args.resolution
    configure = None
    map_scan = scan
    if scen is not None:
        from riskplan import model

        map_poses = model.survey_poses(scen)
        if args.quick:
            map_poses = map_poses[: min(len(map_poses), 300)]
        map_scan = core.mapping.sonar_survey(scene, model.sonar_model(scen), map_poses, seed=scen.sonar.seed)
        resolution = scen.map.resolution_m

        def configure(m):
            m.sensor_model = model.sensor_model(scen)
            m.bounds = model.map_bounds(scen, scene)

    def ours(threads):
        m = core.mapping.OccupancyMap(resolution)
        if configure:
            configure(m)
        m.insert_scan(map_scan, threads=threads)
        return m

    # Interleaved rounds, best of each: a load spike hits all three alike.
    t_1, t_n, t_raw = [], [], []
    for _ in range(repeats):
        t_1.append(best(lambda: ours(1), 1))
        t_n.append(best(lambda: ours(0), 1))
        t_raw.append(core.mapping.octomap_insert_baseline_s(map_scan, resolution))
    ours_1, ours_n, raw_s = min(t_1), min(t_n), min(t_raw)
    m = ours(0)
    out["insert"] = {"survey": "scenario" if scen is not None else "lawnmower", "pings": int(map_scan.num_pings),
                     "resolution": resolution, "riskplan_s": ours_n, "riskplan_1_thread_s": ours_1, "octomap_s": raw_s,
                     "ratio_octomap_over_riskplan": raw_s / ours_n, "ratio_1_thread": raw_s / ours_1,
                     "ms_per_ping": 1e3 * ours_n / map_scan.num_pings,
                     "occupied_voxels": m.num_occupied, "free_voxels": m.num_free}

    q = core.mapping.map_quality(m, scene, map_scan)
    out["quality"] = {"precision": q.precision, "recall": q.recall, "occupied_voxels_full_res": q.occupied_voxels,
                      "visible_voxels": q.visible_voxels}

    if args.json:
        print(json_dumps(out))  # strict JSON: a figure that is not finite is null
        return 0
    s, r, i = out["survey"], out["raycast"], out["insert"]
    print(f"scene: {scene_name}; survey {out['pings']} pings x {out['beams']} beams x {out['elevation_rays']} rays "
          f"= {s['rays']:,} rays, {100 * s['hit_fraction']:.0f}% of beams return; {cores} cores")
    print(f"sonar survey     : {s['rays_per_s_1_thread'] / 1e6:7.2f} M rays/s on 1 thread, "
          f"{s['rays_per_s_all_cores'] / 1e6:7.2f} M rays/s on all cores (x{s['speedup']:.2f})")
    print(f"Scene.raycast    : {r['rays_per_s_1_thread'] / 1e6:7.2f} M rays/s on 1 thread, "
          f"{r['rays_per_s_all_cores'] / 1e6:7.2f} M rays/s on all cores (random rays in the bounds)")
    print(f"map insertion    : {i['pings']} pings of the {i['survey']} survey: {i['riskplan_s']:.3f} s on all cores "
          f"({i['ms_per_ping']:.2f} ms/ping), {i['riskplan_1_thread_s']:.3f} s on 1 thread, vs raw OctoMap "
          f"insertPointCloud {i['octomap_s']:.3f} s: ratio {i['ratio_octomap_over_riskplan']:.3f} all cores, "
          f"{i['ratio_1_thread']:.3f} 1 thread (target >= 0.9)")
    print(f"map              : {i['occupied_voxels']} occupied, {i['free_voxels']} free leaves at {i['resolution']} m")
    print(f"map quality      : precision {q.precision:.3f}, recall {q.recall:.3f} "
          f"({q.occupied_voxels} occupied voxels, {q.visible_voxels} visible-surface voxels)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
