"""The mapping and model stages of the pipeline (DESIGN §1): scenario -> sonar survey ->
occupancy map -> roadmap -> PPDDL domain and problem.

>>> from riskplan import model, scenario
>>> s = scenario.load("scenarios/tank_field.yaml")                       # doctest: +SKIP
>>> occupancy, stats = model.build_map(s)                                # the sonar survey
>>> model.save_map(occupancy, stats, "out/map.ot")                       # map.ot + map.json
>>> out = model.build_model(s, "out/map.ot", out_dir="out/model")        # roadmap + PPDDL
>>> out["domain"], out["problem"], out["roadmap"]                        # in out/model/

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

from riskplan import _core, _io
from riskplan import artifacts as _artifacts
from riskplan import scenario as _scenario
from riskplan._options import fill
from riskplan.scenario.settings import MAX_RESOLUTION_M, LawnmowerSurvey

__all__ = [
    "SurveyBudgetExceeded",
    "survey_budget",
    "build_map",
    "save_map",
    "load_map",
    "map_notes",
    "check_map",
    "build_model",
    "read_model",
    "mission_spec",
    "roadmap_options",
    "model_options",
    "sonar_model",
    "sensor_model",
    "map_bounds",
    "survey_poses",
    "inspection_duration_s",
    "with_edge_probabilities",
]

#: Margin (m) around the scene's objects of the default mapped volume (``map.bounds: null``).
MAP_BOUNDS_MARGIN_M = 5.0

#: Bytes a survey keeps per beam of each ping (SonarScan: endpoint, true point, incidence angle,
#: status and hit flags) and per ping (pose, origin).
SCAN_BYTES_PER_BEAM = 58
SCAN_BYTES_PER_PING = 64
#: Bytes per octree leaf, OctoMap's nodes and child arrays included (about 54 measured on the
#: tank_field maps at 0.5 and 0.25 m).
OCTREE_BYTES_PER_LEAF = 64
#: OctoMap's keys are 16 bits: an octree reaches this many voxels either side of the origin.
OCTREE_HALF_KEYS = 32768


class SurveyBudgetExceeded(ValueError):
    """A survey that its scenario's limits refuse before it starts (``riskplan map`` exits 5).

    Attributes
    ----------
    setting : str
        The limit's scenario key (``map.max_memory_gib``, ``map.max_ray_steps``, ``sonar.max_rays``).
    estimate, limit : float
        The estimate and the limit, in the setting's unit.
    """

    def __init__(self, message: str, setting: str, estimate: float, limit: float):
        super().__init__(message)
        self.setting = setting
        self.estimate = estimate
        self.limit = limit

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
    return fill(_core.mapping.SonarModel(), {"sonar": s.sonar})


def survey_poses(s: "_scenario.Scenario") -> np.ndarray:
    """Sonar poses (pings, 5) [x, y, z, yaw, pitch] along the scenario's survey paths, in order:
    the vehicle pings every ``speed / ping_rate_hz`` metres; the sonar sits at
    ``sonar.mount.offset`` in the body frame (x forward along the heading) and looks the path's
    ``pitch_deg`` (default ``mount.pitch_deg``) down."""
    parts = []
    many = len(s.survey_parts()) > 1
    for i, sv in enumerate(s.survey_parts()):
        path = np.asarray(s.survey_points(i), dtype=float)
        pitch = math.radians(s.sonar.mount.pitch_deg if sv.pitch_deg is None else sv.pitch_deg)
        try:
            poses = _core.mapping.survey_poses(path, sv.speed_mps, s.sonar.ping_rate_hz, pitch)
        except ValueError as e:  # too many pings: name the scenario's keys, not the C++ arguments
            if "pings" not in str(e):
                raise
            where = f"sonar.survey[{i}]" if many else "sonar.survey"
            raise ValueError(f"{s.source or 'scenario'}: {where}.speed_mps {sv.speed_mps:g} with sonar.ping_rate_hz "
                             f"{s.sonar.ping_rate_hz:g} makes more than 1e8 pings; raise {where}.speed_mps or lower "
                             "sonar.ping_rate_hz") from None
        parts.append(np.array(poses, dtype=float).reshape(-1, 5))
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
    return fill(_core.mapping.SensorModel(), {"map": s.map})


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


def _survey_length(s: "_scenario.Scenario", i: int) -> float:
    """Length (m) of survey path ``i``, without building a lawnmower's legs (a tiny spacing would
    make millions of them)."""
    sv = s.survey_parts()[i]
    if isinstance(sv, LawnmowerSurvey):
        xmin, ymin, xmax, ymax = sv.bounds
        n = math.floor((ymax - ymin) / sv.spacing + 1e-9) + 1
        per_depth = n * (xmax - xmin) + (n - 1) * sv.spacing
        last = (xmin if n % 2 == 0 else xmax, ymin + (n - 1) * sv.spacing)
        between = sum(math.dist((*last, a), (xmin, ymin, b)) for a, b in zip(sv.depths, sv.depths[1:]))
        return len(sv.depths) * per_depth + between
    pts = s.survey_points(i)
    return float(sum(math.dist(a, b) for a, b in zip(pts, pts[1:])))


def survey_budget(s: "_scenario.Scenario", scene: Optional["_core.mapping.Scene"] = None, *, check: bool = True) -> dict:
    """What the scenario's survey and map will take, estimated before the survey, and (with
    ``check``) the check of the scenario's limits on it.

    Returns ``pings``, ``rays`` (pings x beams x elevation rays, cast against the scene),
    ``ray_steps`` (pings x beams x ``sonar.max_range_m`` / ``map.resolution_m``: the voxels the
    insertion's rays visit), ``leaves`` (the octree's leaves: the mapped volume's voxels at the
    resolution, or ``ray_steps`` if fewer), ``scan_bytes``, ``octree_bytes`` and ``memory_gib``.

    Raises
    ------
    SurveyBudgetExceeded
        (a ValueError) naming the setting, the estimate and the limit when the survey would
        take more memory than ``map.max_memory_gib``, more voxel steps than
        ``map.max_ray_steps`` or cast more rays than ``sonar.max_rays``.
    ValueError
        When the octree cannot hold the mapped volume or the survey path at ``map.resolution_m``
        (OctoMap's 16-bit keys), or ``map.bounds`` leave out a point of the mission.
    """
    where = s.source or "scenario"
    sonar, res = s.sonar, s.map.resolution_m
    lo, hi = map_bounds(s, scene)
    pings = 0
    far = max(max(abs(v) for v in lo), max(abs(v) for v in hi))
    for i, sv in enumerate(s.survey_parts()):
        pings += math.floor(_survey_length(s, i) / (sv.speed_mps / sonar.ping_rate_hz) * (1.0 + 1e-12)) + 1
        if not isinstance(sv, LawnmowerSurvey):
            far = max(far, max(abs(c) for p in s.survey_points(i) for c in p))
        else:
            b = sv.bounds
            far = max(far, *(abs(v) for v in b), *(abs(z) for z in sv.depths))
    beams = sonar.beams
    rays = float(pings) * beams * sonar.elevation_rays
    ray_steps = float(pings) * beams * sonar.max_range_m / res
    voxels = math.prod(max(1.0, (b - a) / res) for a, b in zip(lo, hi))
    leaves = min(ray_steps, voxels)
    scan_bytes = float(pings) * (beams * SCAN_BYTES_PER_BEAM + SCAN_BYTES_PER_PING)
    octree_bytes = leaves * OCTREE_BYTES_PER_LEAF
    gib = (scan_bytes + octree_bytes) / 2**30
    out = {"pings": pings, "rays": rays, "ray_steps": ray_steps, "leaves": leaves, "scan_bytes": scan_bytes,
           "octree_bytes": octree_bytes, "memory_gib": gib}
    if not check:
        return out
    reach = res * OCTREE_HALF_KEYS
    if far >= reach:
        raise ValueError(f"{where}: map.resolution_m {res:g}: an octree of this resolution reaches {reach:.4g} m from the "
                         f"origin, and the mapped volume or the survey reaches {far:.4g} m; expected a resolution of at "
                         f"least {far / OCTREE_HALF_KEYS * 1.001:.3g} m")
    if s.map.bounds is not None:
        pts = [("mission.start", s.mission.start.position), ("mission.goal", s.mission.goal)]
        pts += [(f"mission.targets[{i}] ({t.name})", t.pattern.waypoints()[0]) for i, t in enumerate(s.mission.targets)]
        pts += [(f"roadmap.critical_waypoints[{i}] ({w.name})", w.position)
                for i, w in enumerate(s.roadmap.critical_waypoints)]
        for what, p in pts:
            if any(not (a <= v <= b) for v, a, b in zip(p, lo, hi)):
                raise ValueError(f"{where}: map.bounds {list(lo) + list(hi)} leave out {what} "
                                 f"[{', '.join(f'{v:g}' for v in p)}]: expected a mapped volume that holds the start, "
                                 "the goal, the targets and the critical waypoints (or map.bounds: null)")
    shape = f"{pings} pings x {beams} beams"
    if rays > sonar.max_rays:
        raise SurveyBudgetExceeded(
            f"{where}: the survey would cast {rays:.3g} rays ({shape} x {sonar.elevation_rays} elevation rays), more than "
            f"sonar.max_rays {sonar.max_rays:.3g}: lower sonar.ping_rate_hz, sonar.beams or sonar.elevation_rays, raise "
            "the survey's speed_mps, or raise sonar.max_rays", "sonar.max_rays", rays, sonar.max_rays)
    if ray_steps > s.map.max_ray_steps:
        raise SurveyBudgetExceeded(
            f"{where}: inserting the survey would take {ray_steps:.3g} voxel steps ({shape} x sonar.max_range_m "
            f"{sonar.max_range_m:g} m / map.resolution_m {res:g} m), more than map.max_ray_steps "
            f"{s.map.max_ray_steps:.3g}: raise map.resolution_m, lower sonar.ping_rate_hz or sonar.beams, or raise "
            "map.max_ray_steps", "map.max_ray_steps", ray_steps, s.map.max_ray_steps)
    if gib > s.map.max_memory_gib:
        raise SurveyBudgetExceeded(
            f"{where}: the survey and its map would take about {gib:.3g} GiB (the scan of {shape}: "
            f"{scan_bytes / 2**30:.3g} GiB; an octree of about {leaves:.3g} leaves at map.resolution_m {res:g} m: "
            f"{octree_bytes / 2**30:.3g} GiB), more than map.max_memory_gib {s.map.max_memory_gib:g}: raise "
            "map.resolution_m, lower sonar.ping_rate_hz or sonar.beams, give smaller map.bounds, or raise "
            "map.max_memory_gib", "map.max_memory_gib", gib, s.map.max_memory_gib)
    return out


def _configure(occupancy: "_core.mapping.OccupancyMap", s: "_scenario.Scenario", scene=None) -> None:
    """Give a new map the scenario's sensor model and mapped volume (before the survey's pings)."""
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
        The map and its figures, the content of its ``map.json`` but the map file's path
        (:func:`save_map` adds it): ``scenario``, ``resolution_m``, ``sensor_model``, ``bounds``
        (``min_m``, ``max_m``), ``seed``, ``survey`` (``pings``, ``rays``), ``quality``
        (``precision``, ``recall``: None without ``quality``), ``voxels`` (``occupied``, ``free``)
        and ``timings`` (``scene_s``, ``survey_s``, ``insert_s``, ``quality_s``, ``save_s``,
        ``total_s``).
    """
    t_start = time.perf_counter()
    s = _as_scenario(scenario)
    seed = s.sonar.seed if seed is None else int(seed)
    t0 = time.perf_counter()
    scene = _scenario.build_scene(s)
    scene_s = time.perf_counter() - t0
    survey_budget(s, scene)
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
    if occupancy.num_free + occupancy.num_occupied == 0:
        lo, hi = occupancy.bounds
        raise ValueError(f"{s.source or 'scenario'}: the survey observed nothing inside the mapped volume "
                         f"{[float(v) for v in lo] + [float(v) for v in hi]} (map.bounds): expected a survey "
                         "(sonar.survey) whose sonar sees into it")
    precision = recall = None
    quality_s = 0.0
    if quality:
        _say(progress, "map quality against the true scene")
        t0 = time.perf_counter()
        q = _core.mapping.map_quality(occupancy, scene, scan, threads)
        quality_s = time.perf_counter() - t0
        precision, recall = (None if math.isnan(v) else v for v in (q.precision, q.recall))
    sm = occupancy.sensor_model
    lo, hi = occupancy.bounds
    stats = {
        "scenario": s.name,
        "resolution_m": occupancy.resolution,
        "sensor_model": {k: getattr(sm, k) for k in ("prob_hit", "prob_miss", "clamp_min", "clamp_max",
                                                     "occupancy_threshold")},
        "bounds": {"min_m": [float(v) for v in lo], "max_m": [float(v) for v in hi]},
        "seed": seed,
        "survey": {"pings": int(scan.num_pings), "rays": int(scan.rays)},
        "quality": {"precision": precision, "recall": recall},
        "voxels": {"occupied": int(occupancy.num_occupied), "free": int(occupancy.num_free)},
        "timings": {"scene_s": scene_s, "survey_s": survey_s, "insert_s": insert_s, "quality_s": quality_s,
                    "save_s": 0.0, "total_s": time.perf_counter() - t_start},
    }
    return occupancy, stats


def save_map(occupancy: "_core.mapping.OccupancyMap", stats: dict, path: Union[str, os.PathLike]) -> "_artifacts.MapFile":
    """Write the map to ``path`` (``.bt`` or ``.ot``) and its ``map.json`` beside it
    (:func:`riskplan.artifacts.map_json_path`; docs/formats.md), both atomically. ``stats`` are
    :func:`build_map`'s figures; ``save_s`` and ``total_s`` gain the time of the save. Returns
    the map.json document."""
    p = os.fspath(path)
    t0 = time.perf_counter()
    info_path = _artifacts.map_json_path(p)
    folder = os.path.dirname(os.path.abspath(p))
    # The map and its map.json appear together or not at all (a full disk, Ctrl-C): map.json, which
    # load_map needs, is moved into place last.
    with _io.StagedOutputs(folder, os.path.basename(info_path), create=False) as staged:
        occupancy.save(staged.path(os.path.basename(p)))
        save_s = time.perf_counter() - t0
        timings = dict(stats["timings"], save_s=save_s, total_s=stats["timings"]["total_s"] + save_s)
        doc = _artifacts.MapFile(**{**stats, "map": _artifacts.relative_path(p, folder), "timings": timings})
        _artifacts.write(staged.path(os.path.basename(info_path)), doc)
        staged.commit()
    return doc


def load_map(path: Union[str, os.PathLike]) -> Tuple["_core.mapping.OccupancyMap", "_artifacts.MapFile"]:
    """Read a ``.bt`` or ``.ot`` map and its ``map.json`` (written beside it by ``riskplan map``),
    and configure the map from it: its sensor model and mapped volume, which OctoMap's files do
    not keep. (``.bt`` keeps only free/occupied: every observed voxel is at a clamping bound, so
    the roadmap's map risk comes from unknown voxels alone; ``.ot`` keeps the occupancy
    probabilities.)

    Returns the map and the map.json document.

    Raises
    ------
    riskplan._core.mapping.ArtifactError
        (a ValueError) for a missing or malformed map.json (naming it, and how to make one), one
        that describes another map file, or one whose resolution is not the map's.
    riskplan._core.mapping.MapFileError
        (an OSError) when the map cannot be read.
    """
    p = os.fspath(path)
    info_path = _artifacts.map_json_path(p)
    if not os.path.exists(info_path):
        raise _artifacts.error(info_path, "", f"no such file: every map needs its map.json beside it (run "
                                              f"'riskplan map SCENARIO --out {p}' to make both)")
    info = _artifacts.read(info_path, _artifacts.MapFile)
    described = _artifacts.resolve(info_path, info.map)
    if os.path.normpath(os.path.abspath(p)) != described and not (os.path.exists(described) and os.path.samefile(p, described)):
        raise _artifacts.error(info_path, "map", f"describes {info.map!r}, not the map {os.path.basename(p)!r} "
                                                 f"(run 'riskplan map SCENARIO --out {p}' to make both)")
    occupancy = _core.mapping.OccupancyMap.load(p)
    if not (0.0 < info.resolution_m <= MAX_RESOLUTION_M):
        raise _artifacts.error(info_path, "resolution_m", f"{info.resolution_m:g} m: expected a resolution in (0, "
                                                          f"{MAX_RESOLUTION_M:g}] m (the range of "
                                                          "map.resolution_m)")
    if occupancy.resolution != info.resolution_m:
        raise _artifacts.error(info_path, "resolution_m", f"{info.resolution_m:g} m is not the resolution of "
                                                          f"{os.path.basename(p)} ({occupancy.resolution:g} m)")
    sm = info.sensor_model
    occupancy.sensor_model = _core.mapping.SensorModel(sm.prob_hit, sm.prob_miss, sm.clamp_min, sm.clamp_max, sm.occupancy_threshold)
    occupancy.bounds = (tuple(info.bounds.min_m), tuple(info.bounds.max_m))
    return occupancy, info


def map_notes(s: "_scenario.Scenario", info: "_artifacts.MapFile", info_path: str, scene=None) -> list:
    """Where the scenario's map settings disagree with the map.json of a map built before: one
    note naming each key (the map's own settings are used; ``riskplan map`` makes a map with the
    scenario's). Empty when they agree. (Another resolution is an error: :func:`check_map`.)"""
    diffs = []
    if s.name != info.scenario:
        diffs.append(f"scenario {info.scenario!r} (this one is {s.name!r})")
    for k in ("prob_hit", "prob_miss", "clamp_min", "clamp_max", "occupancy_threshold"):
        mine, theirs = getattr(s.map, k), getattr(info.sensor_model, k)
        if mine != theirs:
            diffs.append(f"map.{k} {theirs:g} (the scenario's: {mine:g})")
    lo, hi = map_bounds(s, scene)
    if (tuple(lo), tuple(hi)) != (tuple(info.bounds.min_m), tuple(info.bounds.max_m)):
        diffs.append(f"map.bounds {list(info.bounds.min_m) + list(info.bounds.max_m)} (the scenario's: "
                     f"{list(lo) + list(hi)})")
    if not diffs:
        return []
    return [f"{info_path}: the map was made with " + "; ".join(diffs) + ": the map's own settings are used "
            "(run 'riskplan map' to make a map with the scenario's)"]


#: Relative tolerance of the comparison of a map's resolution with the scenario's.
RESOLUTION_RTOL = 1e-9


def check_map(s: "_scenario.Scenario", occupancy: "_core.mapping.OccupancyMap", where: str,
              info: Optional["_artifacts.MapFile"] = None) -> None:
    """Refuse a map the scenario's model cannot be built on: another resolution than
    ``map.resolution_m``, no observed voxel, or a mapped volume that leaves out a point of the
    mission (start, goal, targets' entry points, critical waypoints). ``where`` names the map in
    the messages (its map.json for a file, whose key is named too).

    Raises ``riskplan._core.mapping.ArtifactError`` (a ValueError) for a map file, ValueError for
    a map in memory."""
    def fail(key: str, reason: str):
        if info is not None:
            raise _artifacts.error(where, key, reason)
        raise ValueError(f"{where}: {reason}")

    res = occupancy.resolution
    if not math.isclose(res, s.map.resolution_m, rel_tol=RESOLUTION_RTOL, abs_tol=0.0):
        fail("resolution_m", f"the map's resolution is {res:g} m: expected the scenario's map.resolution_m "
                             f"({s.map.resolution_m:g} m; run 'riskplan map' to make a map with the scenario's)")
    if occupancy.num_free + occupancy.num_occupied == 0:
        fail("", "the map is empty (no observed voxel): expected a map of a survey that saw the mission's water")
    b = occupancy.bounds
    lo, hi = b if b is not None else occupancy.known_bounds
    pts = [("mission.start", s.mission.start.position), ("mission.goal", s.mission.goal)]
    pts += [(f"mission.targets[{i}] ({t.name})", t.pattern.waypoints()[0]) for i, t in enumerate(s.mission.targets)]
    pts += [(f"roadmap.critical_waypoints[{i}] ({w.name})", w.position) for i, w in enumerate(s.roadmap.critical_waypoints)]
    for what, p in pts:
        if any(not (a <= v <= c) for v, a, c in zip(p, lo, hi)):
            fail("bounds" if b is not None else "", f"the mapped volume {[float(v) for v in lo] + [float(v) for v in hi]} "
                 f"leaves out {what} [{', '.join(f'{v:g}' for v in p)}]: expected a map that holds the mission")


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
    return fill(_core.mapping.RoadmapOptions(), {"roadmap": s.roadmap, "map": s.map, "vehicle": s.vehicle},
                derived={"threads": int(threads)},
                library=ROADMAP_LIBRARY)


def model_options(s: "_scenario.Scenario") -> "_core.mapping.ModelOptions":
    """The scenario's model settings as ``riskplan._core.mapping.ModelOptions`` (from ``model``; the
    domain is named after the scenario, the problem ``<name>-mission``)."""
    return fill(_core.mapping.ModelOptions(), {"model": s.model}, derived={"domain_name": s.name, "problem_name": f"{s.name}-mission"},
                library=MODEL_LIBRARY)


#: The files of a model folder (``riskplan model --out-dir``).
MODEL_FILES = {"domain": "domain.pddl", "problem": "problem.pddl", "roadmap": "roadmap.json", "model": "model.json"}


def with_edge_probabilities(roadmap: "_core.mapping.Roadmap", path: Union[str, os.PathLike]) -> Tuple["_core.mapping.Roadmap", list]:
    """The roadmap with the collision probability of each edge that the calibration file ``path``
    (``riskplan calibrate --out``, docs/formats.md) observed in the simulation in place of the
    formula's, and the notes that say what was replaced. Edges are matched by the names of their
    two waypoints (case-insensitively), never by index; an edge the file does not have keeps the
    formula's probability, and the notes name it.

    Raises ``riskplan._core.mapping.ArtifactError`` naming the file and key of a malformed file."""
    import json

    from riskplan import calibrate as _calibrate

    p = os.fspath(path)
    doc = _calibrate.read(p)
    observed = _calibrate.observed_probabilities(doc)
    data = json.loads(roadmap.to_json())
    names = [w["name"] for w in data["waypoints"]]
    used, kept = set(), []
    for e in data["edges"]:
        key = frozenset((names[e["a"]].lower(), names[e["b"]].lower()))
        if key in observed:
            e["collision_probability"] = observed[key]
            used.add(key)
        else:
            kept.append(f"{names[e['a']]}-{names[e['b']]}")
    unused = [f"{e.a}-{e.b}" for e in doc.edges
              if e.observed is not None and frozenset((e.a.lower(), e.b.lower())) not in used]
    note = (f"{p}: the collision probabilities of {len(used)} of {len(data['edges'])} edges are the ones observed in "
            f"the simulation ({doc.runs} runs per edge, sha256 {_artifacts.sha256(p)[:16]}...), not the formula's")
    if kept:
        note += f"; the formula's for {', '.join(kept[:8])}{' ...' if len(kept) > 8 else ''} (not in the file)"
    if unused:
        note += f"; the file's {', '.join(unused[:8])}{' ...' if len(unused) > 8 else ''} are not edges of this roadmap"
    return _core.mapping.Roadmap.from_json(json.dumps(data), "roadmap with observed edge probabilities"), [note]


def build_model(scenario: ScenarioLike, map: Optional[Union["_core.mapping.OccupancyMap", str, os.PathLike]] = None,
                out_dir: Union[str, os.PathLike] = ".", *, seed: Optional[int] = None, progress: Progress = None,
                threads: int = 0, edge_probabilities: Optional[Union[str, os.PathLike]] = None) -> dict:
    """Roadmap and PPDDL model of a scenario, written to ``out_dir``.

    Parameters
    ----------
    scenario : Scenario or path
    map : path of a .bt/.ot file, OccupancyMap, or None
        The occupancy map: a file from ``riskplan map`` (read with its map.json,
        :func:`load_map`: the map's settings are its own, and where the scenario's map settings
        disagree a note says so in ``warnings``); a map in memory (used as it is; model.json then
        names no map); None surveys the scene first (:func:`build_map`, with ``seed``) and saves
        the map as ``out_dir/map.ot`` with its ``map.json``.
    out_dir : path
        Created if missing; receives ``domain.pddl``, ``problem.pddl``, ``roadmap.json`` and
        ``model.json`` (docs/formats.md).
    edge_probabilities : path, optional
        A calibration file (``riskplan calibrate --out``): the edges' collision probabilities
        observed in the simulation replace the formula's (:func:`with_edge_probabilities`); the
        roadmap.json holds the probabilities used, and model.json's ``warnings`` say so.

    Returns
    -------
    dict
        The model.json document (paths relative to ``out_dir``): ``scenario``, ``domain``,
        ``problem``, ``roadmap``, ``map``, ``options`` (the model options, ``cost_unit_s`` among
        them), ``waypoints``, ``critical_waypoints`` (named and found),
        ``automatic_critical_waypoints``, ``edges``, ``actions``, ``warnings`` and ``timings``
        (``map_s``, ``roadmap_s``, ``model_s``, ``total_s``).

    Raises
    ------
    riskplan._core.mapping.RoadmapError
        (a ValueError) naming a target or waypoint that is blocked or cannot be reached.
    riskplan._core.mapping.ArtifactError
        For a map file without a readable map.json.
    """
    t_start = time.perf_counter()
    s = _as_scenario(scenario)
    out = os.fspath(out_dir)
    # The model's files are written into a staging folder and moved into out together, model.json
    # (which names the others and which every later stage reads first) last: an error, a full disk
    # or Ctrl-C leaves the old model as it was, never new PPDDL beside an old roadmap.json.
    with _io.StagedOutputs(out, MODEL_FILES["model"]) as staged:
        doc = _build_model(s, map, out, staged, seed=seed, progress=progress, threads=threads,
                           edge_probabilities=edge_probabilities, t_start=t_start)
        staged.commit()
    return doc


def _build_model(s: "_scenario.Scenario", map, out: str, staged: "_io.StagedOutputs", *, seed, progress, threads,
                 edge_probabilities, t_start: float) -> dict:
    """:func:`build_model`'s work, its files written through ``staged``."""
    paths = {k: staged.path(f) for k, f in MODEL_FILES.items()}
    notes = []
    map_path: Optional[str] = None
    t0 = time.perf_counter()
    if map is None:
        occupancy, stats = build_map(s, seed, progress=progress, quality=False, threads=threads)
        map_path = os.path.join(out, "map.ot")  # where it will be; it is staged with the model
        save_map(occupancy, stats, staged.path("map.ot"))
    elif isinstance(map, (str, os.PathLike)):
        map_path = os.fspath(map)
        _say(progress, f"loading map {map_path}")
        occupancy, info = load_map(map_path)
        check_map(s, occupancy, _artifacts.map_json_path(map_path), info)
        notes = map_notes(s, info, _artifacts.map_json_path(map_path))
    else:
        occupancy = map
        check_map(s, occupancy, "the map given")
    map_s = time.perf_counter() - t0
    for n in notes:
        _say(progress, f"note: {n}")
    _say(progress, "roadmap: clearance, critical passages, edges")
    t0 = time.perf_counter()
    roadmap = _core.mapping.build_roadmap(occupancy, mission_spec(s), roadmap_options(s, threads))
    roadmap_s = time.perf_counter() - t0
    if edge_probabilities is not None:
        roadmap, calibrated = with_edge_probabilities(roadmap, edge_probabilities)
        notes = notes + calibrated  # in model.json's warnings (riskplan model prints them)
    _say(progress, f"PPDDL model: {len(roadmap.waypoints)} waypoints, {len(roadmap.edges)} edges")
    t0 = time.perf_counter()
    generated = _core.mapping.generate_model(roadmap, model_options(s))
    generated.write(paths["domain"], paths["problem"])
    roadmap.actions = generated.action_table()  # roadmap.json names every ground action (refine resolves plans by it)
    roadmap.save(paths["roadmap"])
    model_s = time.perf_counter() - t0
    m = s.model
    doc = _artifacts.ModelFile(
        scenario=s.name, domain=MODEL_FILES["domain"], problem=MODEL_FILES["problem"], roadmap=MODEL_FILES["roadmap"],
        map=None if map_path is None else _artifacts.relative_path(map_path, out),
        options={"collision": m.collision, "recovery_cost_s": None if m.collision == "dead_end" else m.recovery_cost_s,
                 "inspection_success_probability": m.inspection_success_probability, "cost_unit_s": m.cost_unit_s},
        waypoints=len(roadmap.waypoints), critical_waypoints=int(roadmap.num_critical),
        automatic_critical_waypoints=int(roadmap.num_automatic), edges=len(roadmap.edges),
        actions=int(generated.num_actions), warnings=list(roadmap.stats.warnings) + notes,
        timings={"map_s": map_s, "roadmap_s": roadmap_s, "model_s": model_s, "total_s": time.perf_counter() - t_start})
    _artifacts.write(paths["model"], doc)
    return doc.document()


def read_model(model_dir: Union[str, os.PathLike]) -> Tuple[str, "_artifacts.ModelFile"]:
    """The ``model.json`` of a ``riskplan model`` folder: its path and its document.

    Raises ``riskplan._core.mapping.ArtifactError`` naming the file when it is missing (with how to make
    it) or malformed, or when a file it names does not exist."""
    path = os.path.join(os.fspath(model_dir), MODEL_FILES["model"])
    if not os.path.exists(path):
        raise _artifacts.error(path, "", "no such file: expected a folder written by 'riskplan model' (run "
                                         f"'riskplan model SCENARIO --map MAP --out-dir {os.fspath(model_dir)}')")
    doc = _artifacts.read(path, _artifacts.ModelFile)
    for key in ("domain", "problem", "roadmap", "map"):
        rel = getattr(doc, key)
        if rel is not None and not os.path.exists(_artifacts.resolve(path, rel)):
            raise _artifacts.error(path, key, f"{_artifacts.resolve(path, rel)} does not exist (the folder's files moved?)")
    return path, doc
