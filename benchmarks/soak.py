#!/usr/bin/env python3
"""Soak benchmark (issue 18): many simulations and a long gamma sweep in one process, with its
resident memory along the way.

    .venv/bin/python benchmarks/soak.py [--runs 10000] [--chunk 50] [--sweeps 2000] [--samples 100] [--json]

1. Refines the two-tank gap scenario of the tests (a mission of about 40 s) in a temporary folder.
2. Simulates its trajectory ``--runs`` times in this process through ``riskplan.simulate.simulate``
   (one thread), ``--chunk`` runs per call with a new seed each call, so that every call loads
   the trajectory and builds its simulator again, as a long campaign does.
3. Sweeps gamma ``--sweeps`` times with ``--samples`` gammas each (a new seed each time) on the
   paper's tank-field model (scenarios/planning/tank_field), loaded once, through
   ``riskplan.planning.sweep``.

Resident memory (RSS, from /proc/self/statm) is read at the start, after the warm-up (the first
tenth of the runs or sweeps) and after every tenth; the growth after the warm-up is the
least-squares slope of RSS against the runs (per 1,000 runs) or the sweeps (per 100 sweeps), and
the largest rise over the warm-up value. Target: no growth beyond noise (a slope under
1 MiB per 1,000 runs and per 100 sweeps).
"""

import argparse
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from riskplan import planning, scenario, simulate  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[1]
TANK_FIELD = REPO / "scenarios" / "planning" / "tank_field"
MIB = 1 << 20

#: The tests' two-tank gap scenario (tests/py/test_simulate.py, GAP): a 24 m mission with one inspection.
GAP = """\
schema_version: 2
name: gap
scene:
  seafloor_z: -20.0
  objects:
    - {name: north_tank, kind: cylinder, pose: [0.0, 3.0, -16.0, 0.0], inspectable: true,
       dimensions: {radius: 1.0, height: 8.0}}
    - {name: south_tank, kind: cylinder, pose: [0.0, -3.0, -16.0, 0.0], dimensions: {radius: 1.0, height: 8.0}}
mission:
  start: [12.0, 0.0, -15.0, 3.14159]
  goal: [-12.0, 0.0, -15.0]
  targets:
    - {name: look, object: north_tank, pattern: {kind: station, position: [4.0, 3.0, -15.0]}}
sonar:
  beams: 128
  elevation_rays: 2
  mount: {offset: [0.2, 0.0, 0.0], pitch_deg: 60.0}
  survey: {kind: lawnmower, bounds: [-16.0, -8.0, 16.0, 8.0], spacing: 4.0, depths: [-6.0], speed_mps: 0.6}
  ping_rate_hz: 1.0
map:
  bounds: [-18.0, -10.0, -20.5, 18.0, 10.0, 0.0]
roadmap:
  critical_clearance_m: 2.0
motion:
  unknown_space: free
environment:
  current: {mean_mps: [0.03, 0.0, 0.0], sigma_mps: 0.05, correlation_time_s: 20.0}
  navigation: {fixes_at_inspections: true}
simulation:
  runs: 4
"""


def rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def slope(xs, ys) -> float:
    """Least-squares slope of ys against xs."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx else 0.0


def summary(points, per: float, start: int):
    """points: (count, rss) after each tenth; the first is the warm-up."""
    warm = points[0][1]
    return {"rss_start_mib": start / MIB, "rss_warm_mib": warm / MIB, "rss_end_mib": points[-1][1] / MIB,
            "growth_mib_per_unit": slope([c for c, _ in points], [r for _, r in points]) * per / MIB,
            "max_rise_over_warm_mib": max(r - warm for _, r in points) / MIB,
            "points": [{"count": c, "rss_mib": r / MIB} for c, r in points]}


def soak_simulate(folder: pathlib.Path, runs: int, chunk: int):
    sc = folder / "gap.yaml"
    sc.write_text(GAP)
    p = subprocess.run([sys.executable, "-m", "riskplan", "refine", str(sc), "--out-dir", str(folder / "refine"),
                        "--quiet"], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"soak: refine failed: {p.stderr}")
    traj = folder / "refine" / "trajectories" / "P1.json"
    s = scenario.load(sc)
    start = rss_bytes()
    tenth = max(chunk, runs // 10)
    done, points, outcomes, simulated_s = 0, [], {}, 0.0
    t0 = time.perf_counter()
    while done < runs:
        n = min(chunk, runs - done)
        r = simulate.simulate(s, traj, runs=n, seed=1000 + done // chunk, workers=1)
        for k, v in r.outcome_counts().items():
            outcomes[k] = outcomes.get(k, 0) + v
        simulated_s += r.simulated_s
        before = done
        done += n
        if done // tenth != before // tenth or done == runs:
            points.append((done, rss_bytes()))
    out = summary(points, 1000.0, start)
    out.update(runs=runs, chunk=chunk, wall_s=time.perf_counter() - t0, simulated_s=simulated_s,
               outcomes=outcomes, nominal_duration_s=r.duration_s)
    return out


def soak_sweep(sweeps: int, samples: int):
    problem = planning.load([str(TANK_FIELD / "domain.pddl"), str(TANK_FIELD / "problem.pddl")])
    start = rss_bytes()
    tenth = max(1, sweeps // 10)
    points, candidates = [], set()
    t0 = time.perf_counter()
    for i in range(sweeps):
        r = planning.sweep(problem, samples=samples, seed=i)
        candidates.add(len(r.candidates))
        if (i + 1) % tenth == 0 or i + 1 == sweeps:
            points.append((i + 1, rss_bytes()))
    out = summary(points, 100.0, start)
    out.update(sweeps=sweeps, samples=samples, gammas=sweeps * samples, wall_s=time.perf_counter() - t0,
               candidates_per_sweep=sorted(candidates))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=10000, help="simulations (0: no simulation part)")
    ap.add_argument("--chunk", type=int, default=50, help="runs per simulate() call")
    ap.add_argument("--sweeps", type=int, default=2000, help="sweeps (0: no sweep part)")
    ap.add_argument("--samples", type=int, default=100, help="gammas per sweep")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    load = os.getloadavg()
    sim = sw = None
    if a.runs > 0:
        with tempfile.TemporaryDirectory(prefix="soak-") as d:
            sim = soak_simulate(pathlib.Path(d), a.runs, a.chunk)
    if a.sweeps > 0:
        sw = soak_sweep(a.sweeps, a.samples)
    doc = {"load_avg_1_5_15": load, "load_avg_end": os.getloadavg(), "simulate": sim, "sweep": sw}
    if a.json:
        print(json.dumps(doc, indent=2))
        return 0
    print(f"load average at the start {load[0]:.1f} / {load[1]:.1f} / {load[2]:.1f}, "
          f"at the end {doc['load_avg_end'][0]:.1f}")
    if sim:
        _print_simulate(sim)
    if sw:
        _print_sweep(sw)
    return 0


def _print_simulate(sim) -> None:
    print(f"simulate: {sim['runs']} runs of a {sim['nominal_duration_s']:.0f} s mission in {sim['runs'] // sim['chunk']} "
          f"calls, {sim['wall_s']:.0f} s; outcomes {sim['outcomes']}")
    print(f"  RSS start {sim['rss_start_mib']:.1f} MiB, after warm-up {sim['rss_warm_mib']:.1f} MiB, end "
          f"{sim['rss_end_mib']:.1f} MiB; growth {sim['growth_mib_per_unit']:+.3f} MiB per 1,000 runs, "
          f"largest rise over warm-up {sim['max_rise_over_warm_mib']:+.2f} MiB")


def _print_sweep(sw) -> None:
    print(f"sweep: {sw['sweeps']} sweeps x {sw['samples']} gammas = {sw['gammas']} gammas, {sw['wall_s']:.0f} s")
    print(f"  RSS start {sw['rss_start_mib']:.1f} MiB, after warm-up {sw['rss_warm_mib']:.1f} MiB, end "
          f"{sw['rss_end_mib']:.1f} MiB; growth {sw['growth_mib_per_unit']:+.3f} MiB per 100 sweeps, "
          f"largest rise over warm-up {sw['max_rise_over_warm_mib']:+.2f} MiB")


if __name__ == "__main__":
    raise SystemExit(main())
