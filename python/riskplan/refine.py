"""The refinement stage of the pipeline (DESIGN §1): candidate plans -> one trajectory each.

>>> from riskplan import refine
>>> out = refine.refine("scenarios/tank_field.yaml", out_dir="out")          # doctest: +SKIP
>>> [(p["id"], p["low_level_length"], p["duration"]) for p in out["plans"]]  # doctest: +SKIP

Each candidate's nominal action sequence is mapped onto the roadmap through its action table
(``roadmap.json``'s ``actions``, docs/formats.md), which names every ground action of the model:
a move is the straight line between its edge's two waypoints, an inspection its target's pattern
(a helix from and back to its entry point, or a hold at a station for ``dwell_s``). The C++
``riskplan::motion`` refiner (``refiner.hpp``) plans and times them: straight moves where the
vehicle's sphere (``roadmap.vehicle_radius_m`` + ``motion.margin_m``) stays free, OMPL elsewhere,
LIPB-style corner blends and a speed profile with the roadmap's clearance law (slow at the
free-space limit, cruise from ``roadmap.critical_clearance_m`` on), each helix's speed and
``vehicle.max_accel_mps2``. A plan whose action cannot be refined is reported with the action and
the reason; the other plans go on.
"""

from __future__ import annotations

import json
import os
import time
from typing import Dict, List, Optional, Union

import numpy as np

from riskplan import _core
from riskplan import model as _model
from riskplan import planning as _planning
from riskplan import scenario as _scenario
from riskplan._options import fill

__all__ = ["refine", "refine_options", "timing_options", "plan_actions", "load_roadmap", "load_trajectory"]

PathLike = Union[str, os.PathLike]


#: RefineOptions fields whose C++ default stands: the straight-line shortcut and OMPL's path
#: simplification on, the planning region the map's known box.
REFINE_LIBRARY = ("try_straight_line", "simplify", "bounds")
#: TimingOptions fields the library sets or keeps: the free-space limit of the speed law is the
#: refiner's collision radius (vehicle_radius_m + margin_m), the speed profile's point spacing
#: its default.
TIMING_LIBRARY = ("free_clearance_m", "profile_spacing_m")


def refine_unknown_space(s: "_scenario.Scenario") -> str:
    """``motion.unknown_space`` as the refiner reads it: 'map' follows ``map.unknown_space``
    (occupied: obstacle; risk, free: free, as in the roadmap's collision check)."""
    m = s.motion.unknown_space
    if m == "map":
        return "obstacle" if s.map.unknown_space == "occupied" else "free"
    return m


def timing_options(s: "_scenario.Scenario") -> "_core.motion.TimingOptions":
    """The speed law and limits as ``_core.motion.TimingOptions``: the speeds and acceleration from
    ``vehicle``, ``roadmap.critical_clearance_m``, ``motion.corner_radius_m`` and
    ``sample_rate_hz``."""
    return fill(_core.motion.TimingOptions(), [s.vehicle, s.roadmap, s.motion], library=TIMING_LIBRARY, validate=False)


def refine_options(s: "_scenario.Scenario") -> "_core.motion.RefineOptions":
    """The scenario's ``motion``, ``roadmap`` and ``vehicle`` settings as ``_core.motion.RefineOptions``."""
    return fill(_core.motion.RefineOptions(), [s.motion, s.roadmap],
                derived={"unknown_space": refine_unknown_space(s), "timing": timing_options(s)}, library=REFINE_LIBRARY)


def _helix_spec(p: "_scenario.HelixPattern") -> "_core.motion.HelixSpec":
    return fill(_core.motion.HelixSpec(), [p])


def plan_actions(s: "_scenario.Scenario", roadmap: "_core.mapping.Roadmap", plan: List[str]) -> List["_core.motion.ActionSpec"]:
    """The ``_core.motion.ActionSpec`` list of a nominal plan (action strings such as ``(move-a-b)``).

    Each name is looked up in the roadmap's action table (``roadmap.actions``, from
    :func:`load_roadmap`; names compare case-insensitively, as in PPDDL): a move runs between its
    two waypoints, an inspection flies the scenario's pattern of its target. Names are never
    taken apart, so waypoint names with hyphens and names made unique with ``-2`` resolve as
    the model generator wrote them.

    Raises ValueError naming an action that is not in the table, or an inspection of a target the
    scenario does not have.
    """
    table = {a.name.lower(): a for a in roadmap.actions}
    waypoints = roadmap.waypoints
    targets = {t.name.lower(): t for t in s.mission.targets}
    out = []
    for raw in plan:
        words = raw.strip().strip("()").split()
        name = words[0].lower() if words else ""
        action = table.get(name)
        if action is None:
            raise ValueError(f"plan action {raw!r} is not in the roadmap's action table of {len(table)} actions "
                             "(the model and the roadmap must come from the same 'riskplan model' run)")
        if action.kind == _core.mapping.ActionKind.move:
            out.append(_core.motion.ActionSpec.move(name, waypoints[action.from_].position, waypoints[action.to].position))
            continue
        target = waypoints[action.waypoint].name
        t = targets.get(target.lower())
        if t is None:
            raise ValueError(f"plan action {raw!r} inspects {target!r}, which is not a target of the scenario")
        if isinstance(t.pattern, _scenario.HelixPattern):
            out.append(_core.motion.ActionSpec.inspect_helix(name, _helix_spec(t.pattern)))
        else:
            out.append(_core.motion.ActionSpec.inspect_station(name, tuple(t.pattern.position), float(t.pattern.dwell_s)))
    return out


def load_roadmap(path: PathLike) -> "_core.mapping.Roadmap":
    """Read a ``roadmap.json`` (docs/formats.md) with its action table.

    Raises ``_core.mapping.ArtifactError`` (a ValueError) naming the file and the key of what is wrong,
    ``_core.mapping.FileError`` (an OSError) when the file cannot be read.
    """
    return _core.mapping.Roadmap.load(os.fspath(path))


def load_trajectory(path: PathLike) -> "_core.motion.Trajectory":
    """Read a trajectory JSON file (docs/formats.md; DESIGN §4).

    Raises ``_core.mapping.ArtifactError`` (a ValueError) naming the file and the key of what is wrong,
    ``_core.mapping.FileError`` (an OSError) when the file cannot be read.
    """
    return _core.motion.Trajectory.load(os.fspath(path))


def _find_map(model_dir: str) -> Optional[str]:
    for name in ("map.ot", "map.bt"):
        p = os.path.join(model_dir, name)
        if os.path.exists(p):
            return p
    return None


def refine(scenario: Union[PathLike, "_scenario.Scenario"], model_dir: Optional[PathLike] = None,
           out_dir: PathLike = ".", *, map: Optional[PathLike] = None, progress=None) -> dict:
    """Refine every candidate plan of the scenario's gamma sweep into a trajectory.

    Parameters
    ----------
    scenario : Scenario or path
    model_dir : path, optional
        A folder from ``riskplan model`` (``domain.pddl``, ``problem.pddl``, ``roadmap.json``). None
        runs the model (and without ``map`` the survey, saved as ``out_dir/map.ot``) first, into
        ``out_dir/model``; the sweep always runs, with the scenario's ``sweep`` settings.
    out_dir : path
        Receives ``trajectories/<plan id>.json`` and ``refine.json`` (the returned summary).
    map : path, optional
        The occupancy map; default ``model_dir/map.ot`` or ``.bt`` if present, else a new survey.

    Returns
    -------
    dict
        ``plans``: per candidate ``id``, ``gamma_range`` (of the gammas that gave it), ``actions`` (the nominal plan), ``ok``,
        ``low_level_length`` (m), ``duration`` (s), ``min_clearance`` (m), ``trajectory`` (its JSON
        path), ``failed_action`` / ``reason`` (when not ok), ``refine_s`` and per-action reports
        (``action_reports``: name, method, ok, reason, path and straight-line lengths, time);
        ``timings`` (``map_s``, ``model_s``, ``sweep_s``, ``setup_s``, ``refine_s``, ``total_s``).
    """
    t_start = time.perf_counter()
    s = scenario if isinstance(scenario, _scenario.Scenario) else _scenario.load(scenario)
    out = os.fspath(out_dir)
    os.makedirs(os.path.join(out, "trajectories"), exist_ok=True)
    timings: Dict[str, float] = {"map_s": 0.0, "model_s": 0.0}
    occupancy = None
    if model_dir is None:
        t0 = time.perf_counter()
        if map is not None:
            map_path = os.fspath(map)
            occupancy = _model.load_map(map_path)
        else:
            occupancy, _ = _model.build_map(s, progress=progress, quality=False)
            map_path = os.path.join(out, "map.ot")
            occupancy.save(map_path)
        timings["map_s"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        model_dir = os.path.join(out, "model")
        _model.build_model(s, occupancy, model_dir, progress=progress)
        timings["model_s"] = time.perf_counter() - t0
    else:
        model_dir = os.fspath(model_dir)
        map_path = os.fspath(map) if map is not None else _find_map(model_dir)
        t0 = time.perf_counter()
        if map_path is not None:
            occupancy = _model.load_map(map_path)
        else:
            if progress:
                progress(f"no map given or in {model_dir}: surveying the scene again")
            occupancy, _ = _model.build_map(s, progress=progress, quality=False)
        timings["map_s"] = time.perf_counter() - t0
    paths = {k: os.path.join(model_dir, f) for k, f in
             (("domain", "domain.pddl"), ("problem", "problem.pddl"), ("roadmap", "roadmap.json"))}
    for k, p in paths.items():
        if not os.path.exists(p):
            raise ValueError(f"{model_dir}: no {os.path.basename(p)} (a folder written by 'riskplan model' is expected)")
    roadmap = load_roadmap(paths["roadmap"])
    t0 = time.perf_counter()
    problem = _planning.load([paths["domain"], paths["problem"]])
    sw = s.sweep
    result = _planning.sweep(problem, samples=sw.samples, gamma_range=tuple(sw.gamma_range), seed=sw.seed,
                             dead_ends=sw.dead_ends, dead_end_penalty=sw.dead_end_penalty)
    timings["sweep_s"] = time.perf_counter() - t0
    if progress:
        progress(f"refining {len(result.candidates)} candidate plans")
    refiner = _core.motion.Refiner(occupancy, refine_options(s))
    timings["setup_s"] = refiner.setup_s
    plans = []
    t_refine = time.perf_counter()
    for c in result.candidates:
        try:
            actions = plan_actions(s, roadmap, list(c.plan))
        except ValueError as e:
            raise ValueError(f"{paths['roadmap']}: candidate {c.id}: {e}") from None
        r = refiner.refine_plan(c.id, actions)
        entry = {
            "id": c.id,
            "gamma_range": [min(c.gammas), max(c.gammas)],
            "actions": list(c.plan),
            "ok": bool(r.ok),
            "low_level_length": None,
            "duration": None,
            "min_clearance": None,
            "trajectory": None,
            "failed_action": None if r.ok else int(r.failed_action),
            "reason": None if r.ok else r.reason,
            "refine_s": r.refine_s,
            "blends_reduced": int(r.blends_reduced),
            "action_reports": [{"name": a.name, "kind": a.kind, "method": a.method, "ok": a.ok, "reason": a.reason or None,
                                "path_length": a.path_length_m, "straight_length": a.straight_length_m,
                                "vertices": int(a.vertices), "planning_s": a.planning_s,
                                "hit_time_limit": bool(a.hit_time_limit)} for a in r.actions],
        }
        if r.ok:
            tr = r.trajectory
            path = os.path.join(out, "trajectories", f"{c.id}.json")
            tr.save(path)
            entry.update(low_level_length=tr.length_m, duration=tr.duration_s,
                         min_clearance=None if np.isnan(tr.min_clearance_m) else tr.min_clearance_m, trajectory=path)
        plans.append(entry)
    timings["refine_s"] = time.perf_counter() - t_refine
    timings["total_s"] = time.perf_counter() - t_start
    summary = {"scenario": s.name, "model_dir": model_dir, "map": map_path, "options": _options_dict(refiner.options),
               "plans": plans, "timings": timings}
    with open(os.path.join(out, "refine.json"), "w") as f:
        json.dump(summary, f, indent=2)
    return summary


def _options_dict(o: "_core.motion.RefineOptions") -> dict:
    return {"planner": o.planner, "vehicle_radius_m": o.vehicle_radius_m, "margin_m": o.margin_m,
            "unknown_space": o.unknown_space, "time_limit_s": o.time_limit_s, "max_iterations": int(o.max_iterations),
            "seed": int(o.seed), "corner_radius_m": o.timing.corner_radius_m, "sample_rate_hz": o.timing.sample_rate_hz}
