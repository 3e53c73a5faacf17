"""The refinement stage of the pipeline (DESIGN §1): candidate plans -> one trajectory each.

>>> from riskplan import refine
>>> out = refine.refine("scenarios/tank_field.yaml", out_dir="out")          # doctest: +SKIP
>>> [(p["id"], p["low_level_length_m"], p["duration_s"]) for p in out["plans"]]  # doctest: +SKIP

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

import os
import time
from typing import Dict, List, Optional, Union

import numpy as np

from riskplan import _core, _io
from riskplan import artifacts as _artifacts
from riskplan import model as _model
from riskplan import planning as _planning
from riskplan import scenario as _scenario
from riskplan._options import fill

__all__ = ["refine", "refine_options", "timing_options", "plan_actions", "PlanActionError", "load_roadmap",
           "load_trajectory"]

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
    return fill(_core.motion.TimingOptions(), {"vehicle": s.vehicle, "roadmap": s.roadmap, "motion": s.motion},
                library=TIMING_LIBRARY, validate=False)


def refine_options(s: "_scenario.Scenario") -> "_core.motion.RefineOptions":
    """The scenario's ``motion``, ``roadmap`` and ``vehicle`` settings as ``_core.motion.RefineOptions``."""
    return fill(_core.motion.RefineOptions(), {"motion": s.motion, "roadmap": s.roadmap},
                derived={"unknown_space": refine_unknown_space(s), "timing": timing_options(s)}, library=REFINE_LIBRARY)


def _helix_spec(p: "_scenario.HelixPattern") -> "_core.motion.HelixSpec":
    return fill(_core.motion.HelixSpec(), {"mission.targets[].pattern": p})


class PlanActionError(ValueError):
    """A plan action that cannot be resolved (:func:`plan_actions`); ``index`` is its place in the plan."""

    def __init__(self, message: str, index: int):
        super().__init__(message)
        self.index = index


def plan_actions(s: "_scenario.Scenario", roadmap: "_core.mapping.Roadmap", plan: List[str]) -> List["_core.motion.ActionSpec"]:
    """The ``_core.motion.ActionSpec`` list of a nominal plan (action strings such as ``(move-a-b)``).

    Each name is looked up in the roadmap's action table (``roadmap.actions``, from
    :func:`load_roadmap`; names compare case-insensitively, as in PPDDL): a move runs between its
    two waypoints, an inspection flies the scenario's pattern of its target. Names are never
    taken apart, so waypoint names with hyphens and names made unique with ``-2`` resolve as
    the model generator wrote them.

    Raises :class:`PlanActionError` (a ValueError, with the action's ``index`` in the plan) naming
    an action that is not in the table, or an inspection of a target the scenario does not have.
    """
    table = {a.name.lower(): a for a in roadmap.actions}
    waypoints = roadmap.waypoints
    targets = {t.name.lower(): t for t in s.mission.targets}
    out = []
    for index, raw in enumerate(plan):
        words = raw.strip().strip("()").split()
        name = words[0].lower() if words else ""
        action = table.get(name)
        if action is None:
            raise PlanActionError(f"plan action {raw!r} is not in the roadmap's action table of {len(table)} actions "
                                  "(the model and the roadmap must come from the same 'riskplan model' run)", index)
        if action.kind == _core.mapping.ActionKind.move:
            out.append(_core.motion.ActionSpec.move(name, waypoints[action.from_].position, waypoints[action.to].position))
            continue
        target = waypoints[action.waypoint].name
        t = targets.get(target.lower())
        if t is None:
            raise PlanActionError(f"plan action {raw!r} inspects {target!r}, which is not a target of the scenario", index)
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
    return _core.mapping.Roadmap.load(os.fsencode(os.fspath(path)))  # bytes: any file name reaches C++


def load_trajectory(path: PathLike) -> "_core.motion.Trajectory":
    """Read a trajectory JSON file (docs/formats.md; DESIGN §4).

    Raises ``_core.mapping.ArtifactError`` (a ValueError) naming the file and the key of what is wrong,
    ``_core.mapping.FileError`` (an OSError) when the file cannot be read.
    """
    return _core.motion.Trajectory.load(os.fsencode(os.fspath(path)))


def refine(scenario: Union[PathLike, "_scenario.Scenario"], model_dir: Optional[PathLike] = None,
           out_dir: PathLike = ".", *, map: Optional[PathLike] = None, candidates: Optional[PathLike] = None,
           progress=None) -> dict:
    """Refine candidate plans into trajectories.

    With ``candidates`` (a candidates.json from ``riskplan sweep --out``) exactly those plans are
    refined, on the model folder and the map they name (the model.json beside the swept problem
    file, and the map it names); ``model_dir`` and ``map``, when given, must be those. Without it
    the missing stages run first and their artifacts are saved in ``out_dir``: the survey
    (``map.ot`` and ``map.json``, unless ``model_dir`` or ``map`` is given), the model (``model/``,
    unless ``model_dir`` is given) and the scenario's gamma sweep (``candidates.json``).

    Parameters
    ----------
    scenario : Scenario or path
        Its ``motion``, ``roadmap`` and ``vehicle`` settings and its targets' patterns.
    model_dir : path, optional
        A folder from ``riskplan model`` (``domain.pddl``, ``problem.pddl``, ``roadmap.json``,
        ``model.json``).
    out_dir : path
        Receives ``trajectories/<plan id>.json`` and ``refine.json`` (and what the stages run here
        made).
    map : path, optional
        The occupancy map (with its map.json beside it); default the one model.json names.
    candidates : path, optional
        The candidates file to refine.

    Returns
    -------
    dict
        The refine.json document (docs/formats.md; paths relative to ``out_dir``): ``scenario``,
        ``candidates``, ``model`` (model.json), ``map``, ``options`` and ``plans``: per candidate
        ``id``, ``gamma_range`` (of the gammas that gave it), ``actions`` (the nominal plan),
        ``ok``, ``low_level_length_m``, ``duration_s``, ``min_clearance_m``, ``trajectory``,
        ``failed_action`` / ``reason`` (when not ok), ``refine_s``, ``blends_reduced`` and
        per-action reports (``action_reports``: ``name``, ``kind``, ``method``, ``ok``,
        ``reason``, ``path_length_m``, ``straight_length_m``, ``vertices``, ``planning_s``,
        ``hit_time_limit``); ``timings`` (``map_s``, ``model_s``, ``sweep_s``, ``setup_s``,
        ``refine_s``, ``total_s``).

    Raises
    ------
    riskplan._core.mapping.ArtifactError
        (a ValueError) naming the file and key of a missing, malformed or inconsistent artifact:
        a candidates file whose model files moved or changed since the sweep, a plan action the
        model's action table does not have, a ``model_dir`` or ``map`` that is not the one the
        candidates or the model name.
    """
    t_start = time.perf_counter()
    s = scenario if isinstance(scenario, _scenario.Scenario) else _scenario.load(scenario)
    out = os.fspath(out_dir)
    # trajectories/, refine.json and the candidates swept here are staged and moved into out
    # together, refine.json last: an error, a full disk or Ctrl-C leaves the old set as it was, and
    # the new trajectories/ replaces the old folder whole (no stale trajectory of an earlier run).
    with _io.StagedOutputs(out, "refine.json") as staged:
        doc = _refine(s, model_dir, out, staged, map=map, candidates=candidates, progress=progress, t_start=t_start)
        staged.commit()
    return doc


def _refine(s: "_scenario.Scenario", model_dir, out: str, staged: "_io.StagedOutputs", *, map, candidates, progress,
            t_start: float) -> dict:
    """:func:`refine`'s work, its own files written through ``staged``."""
    os.makedirs(staged.path("trajectories"), exist_ok=True)
    timings: Dict[str, float] = {"map_s": 0.0, "model_s": 0.0, "sweep_s": 0.0}
    cands = None
    if candidates is not None:
        cand_path = os.fspath(candidates)
        cands = _artifacts.read(cand_path, _artifacts.CandidatesFile)
        model_dir = os.path.dirname(_candidates_model(cand_path, cands, model_dir))
    elif model_dir is None:
        t0 = time.perf_counter()
        if map is None:
            occupancy, stats = _model.build_map(s, progress=progress, quality=False)
            map = os.path.join(out, "map.ot")
            _model.save_map(occupancy, stats, map)
        timings["map_s"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        model_dir = os.path.join(out, "model")
        _model.build_model(s, map, model_dir, progress=progress)
        timings["model_s"] = time.perf_counter() - t0
    # Every artifact the refinement reads is checked before any work: the model, its map, its roadmap.
    model_json, mdoc = _model.read_model(model_dir)
    if mdoc.scenario != s.name and progress:
        progress(f"note: {model_json}: the model is of scenario {mdoc.scenario!r}, the scenario given is {s.name!r}")
    map_path = _model_map(model_json, mdoc, map)
    t0 = time.perf_counter()
    occupancy, _ = _model.load_map(map_path)
    timings["map_s"] += time.perf_counter() - t0
    roadmap_path = _artifacts.resolve(model_json, mdoc.roadmap)
    roadmap = load_roadmap(roadmap_path)
    if cands is None:  # the scenario's sweep, saved as out_dir/candidates.json
        t0 = time.perf_counter()
        problem = _planning.load([_artifacts.resolve(model_json, mdoc.domain), _artifacts.resolve(model_json, mdoc.problem)])
        sw = s.sweep
        result = _planning.sweep(problem, samples=sw.samples, gamma_range=tuple(sw.gamma_range), seed=sw.seed,
                                 dead_ends=sw.dead_ends, dead_end_penalty=sw.dead_end_penalty)
        cand_path = staged.final("candidates.json")
        cands = _artifacts.candidates_file(problem, result, out)
        _artifacts.write(staged.path("candidates.json"), cands)
        timings["sweep_s"] = time.perf_counter() - t0
    specs = []  # every plan resolved through the action table before the first is refined
    for i, c in enumerate(cands.candidates):
        try:
            specs.append(plan_actions(s, roadmap, list(c.actions)))
        except PlanActionError as e:
            raise _artifacts.error(cand_path, f"candidates[{i}].actions[{e.index}]",
                                   f"{e} ({roadmap_path}, candidate {c.id})") from None
    if progress:
        progress(f"refining {len(cands.candidates)} candidate plans")
    refiner = _core.motion.Refiner(occupancy, refine_options(s))
    timings["setup_s"] = refiner.setup_s
    t_refine = time.perf_counter()
    plans = [_plan_entry(c, refiner.refine_plan(c.id, actions), out, staged) for c, actions in zip(cands.candidates, specs)]
    timings["refine_s"] = time.perf_counter() - t_refine
    timings["total_s"] = time.perf_counter() - t_start
    doc = _artifacts.RefineFile(scenario=s.name, candidates=_artifacts.relative_path(cand_path, out),
                                model=_artifacts.relative_path(model_json, out), map=_artifacts.relative_path(map_path, out),
                                options=_options_dict(refiner.options), plans=plans, timings=timings)
    _artifacts.write(staged.path("refine.json"), doc)
    return doc.document()


def _plan_entry(c: "_artifacts.CandidateDoc", r, out: str, staged: "_io.StagedOutputs") -> dict:
    """refine.json's entry of candidate ``c`` refined into ``r`` (a ``_core`` refine result); its
    trajectory is saved as ``out/trajectories/<id>.json`` (staged)."""
    entry = {
        "id": c.id,
        "gamma_range": [min(c.gammas), max(c.gammas)],
        "actions": list(c.actions),
        "ok": bool(r.ok),
        "low_level_length_m": None,
        "duration_s": None,
        "min_clearance_m": None,
        "trajectory": None,
        "failed_action": None if r.ok else int(r.failed_action),
        "reason": None if r.ok else r.reason,
        "refine_s": r.refine_s,
        "blends_reduced": int(r.blends_reduced),
        "action_reports": [{"name": a.name, "kind": a.kind, "method": a.method, "ok": a.ok, "reason": a.reason or None,
                            "path_length_m": _finite(a.path_length_m), "straight_length_m": _finite(a.straight_length_m),
                            "vertices": int(a.vertices), "planning_s": a.planning_s,
                            "hit_time_limit": bool(a.hit_time_limit)} for a in r.actions],
    }
    if r.ok:
        tr = r.trajectory
        path = staged.final(os.path.join("trajectories", f"{c.id}.json"))
        tr.save(staged.path(os.path.join("trajectories", f"{c.id}.json")))
        entry.update(low_level_length_m=tr.length_m, duration_s=tr.duration_s,
                     min_clearance_m=_finite(tr.min_clearance_m), trajectory=_artifacts.relative_path(path, out))
    return entry


def _finite(x: float) -> Optional[float]:
    return None if x is None or not np.isfinite(x) else float(x)


def _same_file(a: PathLike, b: PathLike) -> bool:
    a, b = os.path.abspath(os.fspath(a)), os.path.abspath(os.fspath(b))
    if os.path.normpath(a) == os.path.normpath(b):
        return True
    return os.path.exists(a) and os.path.exists(b) and os.path.samefile(a, b)


def _candidates_model(cand_path: str, cands: "_artifacts.CandidatesFile", model_dir: Optional[PathLike]) -> str:
    """The model.json the candidates name, after checking that their model files are where they
    were, unchanged, and that ``model_dir`` (when given) is that model's folder."""
    if cands.model is None:
        raise _artifacts.error(cand_path, "model", "null: the candidates were swept from PPDDL files that are not a "
                                                   "'riskplan model' folder (no model.json beside them), so nothing "
                                                   "says how their actions move the vehicle")
    for i, f in enumerate(cands.files):
        p = _artifacts.resolve(cand_path, f.path)
        if not os.path.exists(p):
            raise _artifacts.error(cand_path, f"files[{i}].path", f"{p} does not exist (the model files moved? paths "
                                                                  "are relative to the candidates file's folder)")
        if _artifacts.sha256(p) != f.sha256:
            raise _artifacts.error(cand_path, f"files[{i}].sha256", f"{p} changed since the sweep (sweep it again)")
    model_json = _artifacts.resolve(cand_path, cands.model)
    if not os.path.exists(model_json):
        raise _artifacts.error(cand_path, "model", f"{model_json} does not exist (the model folder moved? paths are "
                                                   "relative to the candidates file's folder)")
    if model_dir is not None and not _same_file(model_dir, os.path.dirname(model_json)):
        raise _artifacts.error(cand_path, "model", f"the candidates come from the model in {os.path.dirname(model_json)}, "
                                                   f"not from the model folder {os.fspath(model_dir)} given")
    return model_json


def _model_map(model_json: str, mdoc: "_artifacts.ModelFile", map: Optional[PathLike]) -> str:
    """The map a model was built on, or ``map`` when given (which must then be that one)."""
    if mdoc.map is None:
        if map is None:
            raise _artifacts.error(model_json, "map", "null: the model was built from a map in memory; give the map "
                                                      "file (--map)")
        return os.fspath(map)
    named = _artifacts.resolve(model_json, mdoc.map)
    if map is not None and not _same_file(map, named):
        raise _artifacts.error(model_json, "map", f"the model was built on {named}, not on the map {os.fspath(map)} given")
    return named


def _options_dict(o: "_core.motion.RefineOptions") -> dict:
    return {"planner": o.planner, "vehicle_radius_m": o.vehicle_radius_m, "margin_m": o.margin_m,
            "unknown_space": o.unknown_space, "time_limit_s": o.time_limit_s, "max_iterations": int(o.max_iterations),
            "seed": int(o.seed), "corner_radius_m": o.timing.corner_radius_m, "sample_rate_hz": o.timing.sample_rate_hz}
