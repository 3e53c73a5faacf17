"""The mapping and model stages of the pipeline (DESIGN §1): scenario -> sonar survey ->
occupancy map -> roadmap -> PPDDL domain and problem.

>>> from riskplan import model, scenario
>>> s = scenario.load("scenarios/tank_field.yaml")                       # doctest: +SKIP
>>> occupancy, stats = model.build_map(s)                                # the sonar survey
>>> out = model.build_model(s, occupancy, out_dir="out")                 # roadmap + PPDDL
>>> out["domain"], out["problem"], out["roadmap"]                        # file paths

The roadmap and its collision model are C++ (``riskplan::mapping``, see ``roadmap.hpp``): this
module fills the C++ option structs from the scenario's settings of the same names
(``riskplan._options.fill``) and orchestrates the stages.

How the scenario maps onto the roadmap:

- waypoints: ``start``, ``goal``, one per target at the point where its pattern starts (a
  helix's first point, a station's position), the named ``roadmap.critical_waypoints`` and the
  critical waypoints the roadmap finds in narrow passages;
- an inspection's duration: a helix's length over its speed plus the straight way back from its
  last point to its first at the same speed (the vehicle ends where it started, at its waypoint);
  a station's ``dwell_s``;
- the collision model (``RoadmapOptions``): ``roadmap.vehicle_radius_m``, the navigation error
  the planner assumes (``roadmap.nav_sigma_m``, ``nav_vertical_sigma_m``,
  ``nav_correlation_length_m``), ``map.unknown_space``, ``map.unknown_probability`` and
  ``roadmap.unknown_hazard_length_m``;
- the speed law: ``vehicle.slow_speed_mps`` at the free-space limit rising linearly to
  ``vehicle.cruise_speed_mps`` at ``roadmap.critical_clearance_m``;
- the model (``ModelOptions``): costs in units of ``model.cost_unit_s`` seconds (minutes by
  default), ``model.collision`` (recovery with ``model.recovery_cost_s``, or a dead end) and
  ``model.inspection_success_probability``.
"""

from __future__ import annotations

import math
import os
import sys
import time
from typing import Callable, Optional, Tuple, Union

import numpy as np

from riskplan import _core
from riskplan import scenario as _scenario
from riskplan._options import fill

__all__ = [
    "build_map",
    "build_model",
    "load_map",
    "mission_spec",
    "roadmap_options",
    "model_options",
    "sonar_model",
    "sensor_model",
    "map_bounds",
    "survey_poses",
    "inspection_duration_s",
]

#: Margin (m) around the scene's objects of the default mapped volume (``map.bounds: null``).
MAP_BOUNDS_MARGIN_M = 5.0

Progress = Optional[Callable[[str], None]]
ScenarioLike = Union[str, os.PathLike, "_scenario.Scenario"]


def _as_scenario(s: ScenarioLike) -> "_scenario.Scenario":
    return s if isinstance(s, _scenario.Scenario) else _scenario.load(s)


def _say(progress: Progress, message: str) -> None:
    if progress is not None:
        progress(message)


def stderr_progress(message: str) -> None:
    """A progress callback that prints to stderr."""
    print(f"riskplan: {message}", file=sys.stderr, flush=True)


def sonar_model(s: "_scenario.Scenario") -> "_core.mapping.SonarModel":
    """The scenario's sonar as a ``riskplan._core.mapping.SonarModel`` (every field from ``sonar``)."""
    return fill(_core.mapping.SonarModel(), [s.sonar])


def survey_poses(s: "_scenario.Scenario") -> np.ndarray:
    """Sonar poses (pings, 5) [x, y, z, yaw, pitch] along the scenario's survey paths, in order:
    the vehicle pings every ``speed / ping_rate_hz`` metres; the sonar sits at
    ``sonar.mount.offset`` in the body frame (x forward along the heading) and looks the path's
    ``pitch_deg`` (default ``mount.pitch_deg``) down."""
    parts = []
    for i, sv in enumerate(s.survey_parts()):
        path = np.asarray(s.survey_points(i), dtype=float)
        pitch = math.radians(s.sonar.mount.pitch_deg if sv.pitch_deg is None else sv.pitch_deg)
        parts.append(np.array(_core.mapping.survey_poses(path, sv.speed_mps, s.sonar.ping_rate_hz, pitch), dtype=float).reshape(-1, 5))
    poses = np.concatenate(parts, axis=0)
    off = s.sonar.mount.offset
    cy, sy = np.cos(poses[:, 3]), np.sin(poses[:, 3])
    poses[:, 0] += cy * off[0] - sy * off[1]
    poses[:, 1] += sy * off[0] + cy * off[1]
    poses[:, 2] += off[2]
    return np.ascontiguousarray(poses)


def sensor_model(s: "_scenario.Scenario") -> "_core.mapping.SensorModel":
    """The scenario's OctoMap sensor model (``map.prob_hit``, ``prob_miss``, ``clamp_min``,
    ``clamp_max``, ``occupancy_threshold``)."""
    return fill(_core.mapping.SensorModel(), [s.map])


def map_bounds(s: "_scenario.Scenario", scene: Optional["_core.mapping.Scene"] = None) -> Tuple[Tuple[float, ...], Tuple[float, ...]]:
    """The mapped volume (min, max): ``map.bounds``, or when it is null the bounding box of the
    scene's objects and the mission's points grown by ``MAP_BOUNDS_MARGIN_M`` horizontally, from
    1 m below the seafloor (the seafloor's voxels and its noisy returns) to the surface."""
    if s.map.bounds is not None:
        b = s.map.bounds
        return (b[0], b[1], b[2]), (b[3], b[4], b[5])
    scene = _scenario.build_scene(s) if scene is None else scene
    lo, hi = (np.asarray(v, dtype=float) for v in scene.bounds)
    pts = [s.mission.start.position, s.mission.goal] + [w.position for w in s.roadmap.critical_waypoints]
    pts += [p for t in s.mission.targets for p in t.pattern.waypoints()]
    pts = np.asarray(pts, dtype=float)
    lo = np.where(np.isfinite(lo), np.minimum(lo, pts.min(axis=0)), pts.min(axis=0))
    hi = np.where(np.isfinite(hi), np.maximum(hi, pts.max(axis=0)), pts.max(axis=0))
    m = MAP_BOUNDS_MARGIN_M
    return ((float(lo[0]) - m, float(lo[1]) - m, float(s.scene.seafloor_z) - 1.0),
            (float(hi[0]) + m, float(hi[1]) + m, 0.0))


def _configure(occupancy: "_core.mapping.OccupancyMap", s: "_scenario.Scenario", scene=None) -> None:
    occupancy.sensor_model = sensor_model(s)
    occupancy.bounds = map_bounds(s, scene)


def build_map(scenario: ScenarioLike, seed: Optional[int] = None, *, progress: Progress = None,
              quality: bool = True, threads: int = 0) -> Tuple["_core.mapping.OccupancyMap", dict]:
    """Survey the scenario's true scene with its sonar and insert every ping into an octree.

    Parameters
    ----------
    scenario : Scenario or path
    seed : int, optional
        Seed of the sonar noise and dropouts (default ``sonar.seed``).
    progress : callable, optional
        Called with a short message before each long step.
    quality : bool
        Also compute precision and recall against the true scene.
    threads : int
        Ray-casting threads (0: all cores; the result does not depend on it).

    Returns
    -------
    (OccupancyMap, dict)
        The map and its figures: ``resolution``, ``pings``, ``rays``, ``occupied_voxels``,
        ``free_voxels``, ``precision``, ``recall`` (None without ``quality``) and ``timings``
        (``scene_s``, ``survey_s``, ``insert_s``, ``quality_s``, ``total_s``).
    """
    t_start = time.perf_counter()
    s = _as_scenario(scenario)
    seed = s.sonar.seed if seed is None else int(seed)
    t0 = time.perf_counter()
    scene = _scenario.build_scene(s)
    scene_s = time.perf_counter() - t0
    poses = survey_poses(s)
    _say(progress, f"sonar survey: {len(poses)} pings x {s.sonar.beams} beams x {s.sonar.elevation_rays} rays")
    t0 = time.perf_counter()
    scan = _core.mapping.sonar_survey(scene, sonar_model(s), poses, seed, threads)
    survey_s = time.perf_counter() - t0
    _say(progress, f"inserting {scan.num_pings} pings into the octree (resolution {s.map.resolution_m:g} m)")
    t0 = time.perf_counter()
    occupancy = _core.mapping.OccupancyMap(s.map.resolution_m)
    _configure(occupancy, s, scene)
    occupancy.insert_scan(scan)
    insert_s = time.perf_counter() - t0
    precision = recall = None
    quality_s = 0.0
    if quality:
        _say(progress, "map quality against the true scene")
        t0 = time.perf_counter()
        q = _core.mapping.map_quality(occupancy, scene, scan, threads)
        quality_s = time.perf_counter() - t0
        precision, recall = q.precision, q.recall
    stats = {
        "resolution": occupancy.resolution,
        "pings": int(scan.num_pings),
        "rays": int(scan.rays),
        "occupied_voxels": int(occupancy.num_occupied),
        "free_voxels": int(occupancy.num_free),
        "precision": precision,
        "recall": recall,
        "seed": seed,
        "timings": {"scene_s": scene_s, "survey_s": survey_s, "insert_s": insert_s, "quality_s": quality_s,
                    "total_s": time.perf_counter() - t_start},
    }
    return occupancy, stats


def load_map(path: Union[str, os.PathLike]) -> "_core.mapping.OccupancyMap":
    """Read a ``.bt`` or ``.ot`` map (``.bt`` keeps only free/occupied: every observed voxel is at
    a clamping bound, so the roadmap's map risk comes from unknown voxels alone; ``.ot`` keeps the
    occupancy probabilities)."""
    return _core.mapping.OccupancyMap.load(os.fspath(path))


def inspection_duration_s(target: "_scenario.Target") -> float:
    """Time of one inspection (s): a helix's length over its speed plus the way back from its end
    to its entry point; a station's dwell time."""
    p = target.pattern
    if isinstance(p, _scenario.HelixPattern):
        pts = p.waypoints()
        back = math.dist(pts[0], pts[-1])
        return (p.length() + back) / p.speed_mps
    return float(p.dwell_s)


def mission_spec(s: "_scenario.Scenario") -> "_core.mapping.MissionSpec":
    """The scenario's fixed waypoints as a ``riskplan._core.mapping.MissionSpec``."""
    targets = [_core.mapping.InspectionSpec(t.name, tuple(t.pattern.waypoints()[0]), t.required, inspection_duration_s(t))
               for t in s.mission.targets]
    critical = [_core.mapping.NamedWaypoint(w.name, tuple(w.position)) for w in s.roadmap.critical_waypoints]
    return _core.mapping.MissionSpec(tuple(s.mission.start.position), tuple(s.mission.goal), targets, critical)


#: RoadmapOptions fields whose C++ default stands: no margin beyond the vehicle's radius (the
#: collision model charges the navigation error instead), the automatic search for critical
#: waypoints on its default grid, and the edge sampling at half the map's resolution.
ROADMAP_LIBRARY = ("margin_m", "find_critical", "critical_grid_m", "critical_suppression_m", "max_critical",
                   "sample_spacing_m")
#: ModelOptions fields whose C++ default stands: the rational grids of costs and probabilities,
#: and inspect actions for optional targets.
MODEL_LIBRARY = ("cost_denominator", "probability_denominator", "optional_inspections")


def roadmap_options(s: "_scenario.Scenario", threads: int = 0) -> "_core.mapping.RoadmapOptions":
    """The scenario's roadmap settings as ``riskplan._core.mapping.RoadmapOptions``: from ``roadmap``,
    ``map`` (``unknown_space``, ``unknown_probability``) and ``vehicle`` (the speeds), ``threads``
    from the argument (see the module doc)."""
    return fill(_core.mapping.RoadmapOptions(), [s.roadmap, s.map, s.vehicle], derived={"threads": int(threads)},
                library=ROADMAP_LIBRARY)


def model_options(s: "_scenario.Scenario") -> "_core.mapping.ModelOptions":
    """The scenario's model settings as ``riskplan._core.mapping.ModelOptions`` (from ``model``; the
    domain is named after the scenario, the problem ``<name>-mission``)."""
    return fill(_core.mapping.ModelOptions(), [s.model], derived={"domain_name": s.name, "problem_name": f"{s.name}-mission"},
                library=MODEL_LIBRARY)


def build_model(scenario: ScenarioLike, map: Optional[Union["_core.mapping.OccupancyMap", str, os.PathLike]] = None,
                out_dir: Union[str, os.PathLike] = ".", *, seed: Optional[int] = None, progress: Progress = None,
                threads: int = 0) -> dict:
    """Roadmap and PPDDL model of a scenario, written to ``out_dir``.

    Parameters
    ----------
    scenario : Scenario or path
    map : OccupancyMap, path of a .bt/.ot file, or None
        The occupancy map; None surveys the scene first (:func:`build_map`).
    out_dir : path
        Created if missing; receives ``domain.pddl``, ``problem.pddl`` and ``roadmap.json``.

    Returns
    -------
    dict
        ``domain``, ``problem``, ``roadmap`` (paths), ``waypoints``, ``critical_waypoints`` (named
        and found), ``automatic_critical_waypoints``, ``edges``, ``actions``, ``warnings``, ``map``
        (the figures of :func:`build_map` when it ran, else None) and ``timings`` (``map_s``,
        ``roadmap_s``, ``model_s``, ``total_s``).

    Raises
    ------
    riskplan._core.mapping.RoadmapError
        (a ValueError) naming a target or waypoint that is blocked or cannot be reached.
    """
    t_start = time.perf_counter()
    s = _as_scenario(scenario)
    out = os.fspath(out_dir)
    os.makedirs(out, exist_ok=True)
    map_stats = None
    t0 = time.perf_counter()
    if map is None:
        occupancy, map_stats = build_map(s, seed, progress=progress, quality=False, threads=threads)
    elif isinstance(map, (str, os.PathLike)):
        _say(progress, f"loading map {os.fspath(map)}")
        occupancy = load_map(map)
        _configure(occupancy, s)  # files keep neither the sensor model nor the volume
    else:
        occupancy = map
    map_s = time.perf_counter() - t0
    if abs(occupancy.resolution - s.map.resolution_m) > 1e-9 and map is not None:
        _say(progress, f"note: the map's resolution {occupancy.resolution:g} m differs from the scenario's "
                       f"{s.map.resolution_m:g} m")
    _say(progress, "roadmap: clearance, critical passages, edges")
    t0 = time.perf_counter()
    roadmap = _core.mapping.build_roadmap(occupancy, mission_spec(s), roadmap_options(s, threads))
    roadmap_s = time.perf_counter() - t0
    _say(progress, f"PPDDL model: {len(roadmap.waypoints)} waypoints, {len(roadmap.edges)} edges")
    t0 = time.perf_counter()
    generated = _core.mapping.generate_model(roadmap, model_options(s))
    paths = {k: os.path.join(out, f) for k, f in
             (("domain", "domain.pddl"), ("problem", "problem.pddl"), ("roadmap", "roadmap.json"))}
    generated.write(paths["domain"], paths["problem"])
    roadmap.actions = generated.action_table()  # roadmap.json names every ground action (refine resolves plans by it)
    roadmap.save(paths["roadmap"])
    model_s = time.perf_counter() - t0
    return {
        **paths,
        "waypoints": len(roadmap.waypoints),
        "critical_waypoints": int(roadmap.num_critical),
        "automatic_critical_waypoints": int(roadmap.num_automatic),
        "edges": len(roadmap.edges),
        "actions": int(generated.num_actions),
        "warnings": list(roadmap.stats.warnings),
        "map": map_stats,
        "timings": {"map_s": map_s, "roadmap_s": roadmap_s, "model_s": model_s,
                    "total_s": time.perf_counter() - t_start},
    }
