"""Scaled scenarios: more structures, inspection targets and narrow passages than the tank field.

The paper's Table II scales the planning problem from 3 to 100 waypoints and from 3 to 35
critical waypoints. The roadmap (built later from the map) has one waypoint for the start, one
for the goal, one per inspection target and one per critical waypoint, so a generated scenario
fixes its counts::

    waypoints = 2 + n_targets + n_critical,   n_critical = n_narrow_passages

Each narrow passage is the gap (2.0 to 3.0 m, drawn per passage) between two neighbouring tanks
of a *row* structure (2 to 5 vertical tanks in line); the scenario names one critical waypoint in
the middle of each gap (clearance = gap / 2 < ``roadmap.critical_clearance_m``). Every other fixed
waypoint (start, goal, inspection stations, helix starts) keeps at least ``STANDOFF`` = 4 m from
every structure, more than the default critical clearance of 3 m, so the roadmap's own search for
critical places finds the passages and nothing else among the fixed waypoints.

Structures sit one per cell of a square grid of ``cell_size`` (40 m) cells, jittered by at most
2 m and turned by a random yaw; each one, with its inspection ring, fits in a circle of radius
``cell_size / 2 - 2`` around its cell centre, so structures never overlap and no inspection
station comes within 4 m of a neighbour. The same arguments and seed give the same scenario.

>>> from riskplan.scenario_gen import generate
>>> s = generate(n_structures=6, n_targets=20, n_narrow_passages=8, seed=3)   # doctest: +SKIP
>>> len(s.waypoint_names())                                                       # doctest: +SKIP
30

Command line::

    python -m riskplan.scenario_gen --out big.yaml --structures 12 --targets 60 --passages 35 --seed 1
    python -m riskplan.scenario_gen --out big.yaml --waypoints 100 --critical 35 --seed 1
"""

from __future__ import annotations

import argparse
import json
import math
import random
import sys
from typing import List, Optional, Sequence, Tuple

from riskplan.scenario import SCHEMA_VERSION, Scenario, ScenarioError, dump, from_dict

__all__ = ["generate", "generate_for_counts", "counts_for", "main", "STANDOFF",
           "MAX_PASSAGES_PER_STRUCTURE", "MAX_TARGETS_PER_STRUCTURE"]

#: Distance (m) from every structure of each generated waypoint that is not a passage.
STANDOFF = 4.0
#: Passages per row structure (a row of 5 tanks has 4 gaps).
MAX_PASSAGES_PER_STRUCTURE = 4
#: Inspection targets per structure (stations around it).
MAX_TARGETS_PER_STRUCTURE = 12
#: Largest horizontal offset of a structure from its cell centre (m).
JITTER = 2.0

SEAFLOOR_Z = -20.0
ROW_TANK_RADIUS = 1.5
ROW_TANK_HEIGHT = 8.0
GAP_RANGE = (2.0, 3.0)
PASSAGE_Z = -17.0
_PLAIN_KINDS = ("large_tank", "small_tank", "tank_pair", "platform")


def _cyl(name, x, y, z, r, h, axis="z"):
    return {"name": name, "kind": "cylinder", "pose": [x, y, z, 0.0],
            "dimensions": {"radius": r, "height": h, "axis": axis}}


def _box(name, x, y, z, size):
    return {"name": name, "kind": "box", "pose": [x, y, z, 0.0], "dimensions": {"size": list(size)}}


def _plain_structure(kind: str) -> Tuple[List[dict], float, Optional[Tuple[float, float, float]]]:
    """Parts in the structure's frame (origin on the seafloor), its horizontal bounding radius
    and, for vertical tanks, (tank radius, tank top height, helix start height)."""
    if kind == "large_tank":
        parts = [_cyl("plinth", 0, 0, 0.5, 2.8, 1.0), _cyl("body", 0, 0, 6.0, 2.5, 12.0)]
        return parts, 2.8, (2.8, 12.0, 7.0)
    if kind == "small_tank":
        parts = [_cyl("base", 0, 0, 0.25, 1.2, 0.5), _cyl("body", 0, 0, 3.5, 1.0, 7.0)]
        return parts, 1.2, (1.2, 7.0, 4.0)
    if kind == "tank_pair":
        parts = [
            {"name": "tank_a", "kind": "capsule", "pose": [0.0, 2.0, 2.0, 0.0],
             "dimensions": {"radius": 1.5, "length": 7.0, "axis": "x"}},
            {"name": "tank_b", "kind": "capsule", "pose": [0.0, -2.0, 2.0, 0.0],
             "dimensions": {"radius": 1.5, "length": 7.0, "axis": "x"}},
            _box("saddle_1", 3.0, 0.0, 0.25, (0.6, 7.0, 0.5)),
            _box("saddle_2", -3.0, 0.0, 0.25, (0.6, 7.0, 0.5)),
        ]
        return parts, math.hypot(5.0, 3.5), None
    if kind == "platform":
        parts = [_cyl(f"leg_{i}", sx * 4.0, sy * 4.0, 4.0, 0.4, 8.0)
                 for i, (sx, sy) in enumerate(((1, 1), (-1, 1), (-1, -1), (1, -1)))]
        parts.append(_box("deck", 0.0, 0.0, 8.5, (10.0, 10.0, 1.0)))
        return parts, math.hypot(5.0, 5.0), None
    raise ValueError(kind)


def _row_structure(gaps: Sequence[float]) -> Tuple[List[dict], float, List[float]]:
    """A row of len(gaps) + 1 vertical tanks along local x with the given surface gaps: parts,
    bounding radius and the local x of each gap's middle."""
    r = ROW_TANK_RADIUS
    xs = [0.0]
    for g in gaps:
        xs.append(xs[-1] + 2 * r + g)
    mid = (xs[0] + xs[-1]) / 2
    xs = [_r(x - mid) for x in xs]
    parts = [_cyl(f"tank_{i}", x, 0.0, ROW_TANK_HEIGHT / 2, r, ROW_TANK_HEIGHT) for i, x in enumerate(xs)]
    gap_mid = [_r((xs[i] + xs[i + 1]) / 2) for i in range(len(gaps))]
    return parts, xs[-1] + r, gap_mid


def _rot(yaw: float, x: float, y: float) -> Tuple[float, float]:
    c, s = math.cos(yaw), math.sin(yaw)
    return c * x - s * y, s * x + c * y


def _r(x: float) -> float:
    # Round generated coordinates so the YAML reads well; every check uses the rounded values.
    return round(x, 4)


def counts_for(waypoints: int, critical: int) -> Tuple[int, int]:
    """(n_targets, n_narrow_passages) for a roadmap of ``waypoints`` waypoints of which
    ``critical`` are critical: waypoints = 2 + n_targets + critical, n_targets >= 1."""
    if critical < 0:
        raise ValueError(f"critical must be >= 0, got {critical}")
    targets = waypoints - 2 - critical
    if targets < 1:
        raise ValueError(f"waypoints ({waypoints}) must be at least 3 + critical ({critical}): "
                         "start, goal, one inspection target and the critical waypoints")
    return targets, critical


def generate(n_structures: int, n_targets: int, n_narrow_passages: int, seed: int = 0, *,
             name: Optional[str] = None, cell_size: float = 40.0, helices: bool = True) -> Scenario:
    """A validated scenario with ``n_structures`` structures, ``n_targets`` required inspection
    targets and ``n_narrow_passages`` narrow passages, each with a named critical waypoint.

    Parameters
    ----------
    n_structures : int
        Structures (>= 1). ``ceil(n_narrow_passages / 4)`` of them are rows of vertical tanks that
        hold the passages; the rest are drawn from large tank, small tank, tank pair, platform.
    n_targets : int
        Inspection targets (1 to 12 per structure), dealt round-robin to the structures in grid
        order: the first target of a vertical tank is a helix around it (when ``helices``), every
        other one a station on a ring ``STANDOFF`` metres outside the structure.
    n_narrow_passages : int
        Narrow passages (0 to 4 per structure); the roadmap gets one critical waypoint per passage.
    seed : int
        Seed of every random choice (structure kinds, order, gaps, jitter, yaw, ring phase).
    cell_size : float
        Grid spacing (m); at least 40 so that the largest row fits its cell.

    Raises
    ------
    ValueError
        For counts that cannot be placed (the message says which limit).
    """
    for label, v, lo in (("n_structures", n_structures, 1), ("n_targets", n_targets, 1),
                         ("n_narrow_passages", n_narrow_passages, 0)):
        if isinstance(v, bool) or not isinstance(v, int) or v < lo:
            raise ValueError(f"{label} must be an integer >= {lo}, got {v!r}")
    rows_needed = math.ceil(n_narrow_passages / MAX_PASSAGES_PER_STRUCTURE)
    if rows_needed > n_structures:
        raise ValueError(f"{n_narrow_passages} narrow passages need at least {rows_needed} structures "
                         f"({MAX_PASSAGES_PER_STRUCTURE} per structure), got n_structures={n_structures}")
    if n_targets > MAX_TARGETS_PER_STRUCTURE * n_structures:
        raise ValueError(f"{n_targets} targets need at least {math.ceil(n_targets / MAX_TARGETS_PER_STRUCTURE)} "
                         f"structures ({MAX_TARGETS_PER_STRUCTURE} per structure), got n_structures={n_structures}")
    if cell_size < 40.0:
        raise ValueError(f"cell_size must be >= 40 m, got {cell_size}")

    rng = random.Random(seed)
    # Which structures hold passages, and how many each (as even as possible).
    specs: List[Tuple[str, int]] = []
    for i in range(rows_needed):
        k = n_narrow_passages // rows_needed + (1 if i < n_narrow_passages % rows_needed else 0)
        specs.append(("row", k))
    specs += [(rng.choice(_PLAIN_KINDS), 0) for _ in range(n_structures - rows_needed)]
    rng.shuffle(specs)

    cols = math.ceil(math.sqrt(n_structures))
    nrows = math.ceil(n_structures / cols)
    half = cell_size / 2

    objects: List[dict] = []
    critical: List[dict] = []
    placed = []  # (object name, cx, cy, yaw, bounding radius, tank info)
    counters = {}
    for idx, (kind, k) in enumerate(specs):
        i, j = idx % cols, idx // cols
        ang = rng.uniform(0.0, 2 * math.pi)
        rad = JITTER * math.sqrt(rng.random())
        cx = _r((i - (cols - 1) / 2) * cell_size + rad * math.cos(ang))
        cy = _r((j - (nrows - 1) / 2) * cell_size + rad * math.sin(ang))
        yaw = _r(rng.uniform(-math.pi, math.pi))
        counters[kind] = counters.get(kind, 0) + 1
        oname = f"{kind}_{counters[kind]:02d}"
        tank = None
        if kind == "row":
            gaps = [_r(rng.uniform(*GAP_RANGE)) for _ in range(k)]
            parts, bound, mids = _row_structure(gaps)
            for g, mx in zip(gaps, mids):
                dx, dy = _rot(yaw, mx, 0.0)
                critical.append({"name": f"passage_{len(critical) + 1:03d}",
                                 "position": [_r(cx + dx), _r(cy + dy), PASSAGE_Z]})
            note = (f"{k + 1} vertical tanks r {ROW_TANK_RADIUS} m, h {ROW_TANK_HEIGHT} m in a row; "
                    f"gaps {', '.join(f'{g:.2f}' for g in gaps)} m (narrow passages)")
        else:
            parts, bound, tank = _plain_structure(kind)
            note = f"generated {kind.replace('_', ' ')}"
        assert bound + STANDOFF + JITTER <= half, (kind, bound)
        objects.append({"name": oname, "kind": "composite", "pose": [cx, cy, SEAFLOOR_Z, yaw],
                        "inspectable": True, "note": note, "parts": parts})
        placed.append((oname, cx, cy, yaw, bound, tank))

    # Targets, round-robin over the structures in grid order.
    per = [0] * n_structures
    for t in range(n_targets):
        per[t % n_structures] += 1
    targets: List[dict] = []
    for (oname, cx, cy, yaw, bound, tank), m in zip(placed, per):
        phase = rng.uniform(0.0, 2 * math.pi)
        for q in range(m):
            a = phase + 2 * math.pi * q / m
            tname = f"insp_{len(targets) + 1:03d}"
            if q == 0 and tank is not None and helices:
                tank_r, top, z0 = tank
                hr = tank_r + STANDOFF
                pattern = {"kind": "helix", "center": [cx, cy, _r(SEAFLOOR_Z + z0)], "radius_m": hr,
                           "turns": 2.0, "dz_m": 2.0, "points": 50, "speed_mps": 0.5, "start_angle_rad": _r(a)}
            else:
                rr = bound + STANDOFF
                z = -16.0 + 2.0 * (q % 3)
                pattern = {"kind": "station",
                           "position": [_r(cx + rr * math.cos(a)), _r(cy + rr * math.sin(a)), z],
                           "dwell_s": 10.0}
            targets.append({"name": tname, "object": oname, "pattern": pattern})

    xmin = -(cols / 2) * cell_size
    xmax = (cols / 2) * cell_size
    ymin = -(nrows / 2) * cell_size
    ymax = (nrows / 2) * cell_size
    label = name or f"generated_s{n_structures}_t{n_targets}_p{n_narrow_passages}_seed{seed}"
    data = {
        "schema_version": SCHEMA_VERSION,
        "name": label,
        "description": (f"Generated by riskplan.scenario_gen (seed {seed}): {n_structures} structures, "
                        f"{n_targets} inspection targets, {n_narrow_passages} narrow passages; the roadmap "
                        f"has 2 + {n_targets} + {n_narrow_passages} = {2 + n_targets + n_narrow_passages} "
                        f"waypoints, {n_narrow_passages} of them critical."),
        "scene": {"seafloor_z": SEAFLOOR_Z, "objects": objects},
        "mission": {"start": [_r(xmin - 10.0), 0.0, -13.0, 0.0], "goal": [_r(xmax + 10.0), 0.0, -14.0],
                    "targets": targets},
        "sonar": {"mount": {"offset": [0.2, 0.0, 0.0], "pitch_deg": 25.0},
                  "survey": {"kind": "lawnmower", "bounds": [xmin - 15.0, ymin, xmax + 15.0, ymax],
                             "spacing": 14.0, "depths": [-6.0], "speed_mps": 0.6}},
        "map": {"bounds": [xmin - 15.0, ymin - 5.0, SEAFLOOR_Z - 0.5, xmax + 15.0, ymax + 5.0, 0.0]},
        "roadmap": {"critical_waypoints": critical},
    }
    return from_dict(data, source=f"<scenario_gen seed={seed}>")


def generate_for_counts(waypoints: int, critical: int, seed: int = 0, *,
                        n_structures: Optional[int] = None, name: Optional[str] = None) -> Scenario:
    """A scenario whose roadmap has ``waypoints`` waypoints, ``critical`` of them critical (see
    :func:`counts_for`). By default the structures number max(2, ceil(critical / 4),
    ceil(targets / 6))."""
    targets, passages = counts_for(waypoints, critical)
    if n_structures is None:
        n_structures = max(2, math.ceil(passages / MAX_PASSAGES_PER_STRUCTURE), math.ceil(targets / 6))
    return generate(n_structures, targets, passages, seed, name=name)


def _summary(s: Scenario, out: str) -> dict:
    return {"out": out, "name": s.name, "structures": len(s.scene.objects),
            "targets": len(s.mission.targets), "narrow_passages": len(s.roadmap.critical_waypoints),
            "waypoints": len(s.waypoint_names()), "critical_waypoints": len(s.roadmap.critical_waypoints)}


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m riskplan.scenario_gen",
                                 description="Write a scaled scenario (waypoints = 2 + targets + passages).")
    ap.add_argument("--out", required=True, metavar="FILE", help="scenario file to write")
    ap.add_argument("--structures", type=int, metavar="N", help="number of structures")
    ap.add_argument("--targets", type=int, metavar="T", help="number of inspection targets")
    ap.add_argument("--passages", type=int, metavar="P", help="number of narrow passages (= critical waypoints)")
    ap.add_argument("--waypoints", type=int, metavar="W", help="roadmap waypoints (instead of --targets)")
    ap.add_argument("--critical", type=int, metavar="C", help="critical waypoints (with --waypoints)")
    ap.add_argument("--seed", type=int, default=0, help="seed (default 0)")
    ap.add_argument("--name", help="scenario name (default: from the counts and seed)")
    ap.add_argument("--json", action="store_true", help="print a JSON summary")
    a = ap.parse_args(argv)
    try:
        if a.waypoints is not None or a.critical is not None:
            if a.waypoints is None or a.critical is None or a.targets is not None or a.passages is not None:
                raise ValueError("give --waypoints and --critical together, without --targets/--passages")
            s = generate_for_counts(a.waypoints, a.critical, a.seed, n_structures=a.structures, name=a.name)
        else:
            targets = 5 if a.targets is None else a.targets
            passages = 3 if a.passages is None else a.passages
            structures = a.structures if a.structures is not None else max(
                2, math.ceil(passages / MAX_PASSAGES_PER_STRUCTURE), math.ceil(targets / 6))
            s = generate(structures, targets, passages, a.seed, name=a.name)
        dump(s, a.out)
    except (ValueError, ScenarioError, OSError) as e:
        print(f"scenario_gen: error: {e}", file=sys.stderr)
        return 2
    info = _summary(s, a.out)
    if a.json:
        print(json.dumps(info))
    else:
        print(f"wrote {a.out}: {info['structures']} structures, {info['targets']} targets, "
              f"{info['narrow_passages']} narrow passages -> {info['waypoints']} waypoints "
              f"({info['critical_waypoints']} critical)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
