"""Routes written by hand (the scenario's ``routes``, docs/routes.md) refined into trajectories
on the candidates' map, so that they are assessed on the same footing as the planner's plans.

>>> from riskplan import routes
>>> doc = routes.refine_routes("scenarios/tank_field.yaml", "out/map.ot", "out/routes")    # doctest: +SKIP
>>> [(r["id"], r["low_level_length_m"], r["duration_s"]) for r in doc["routes"]]       # doctest: +SKIP

A route becomes a list of ``_core.motion.ActionSpec``: from ``mission.start``, a move to each
waypoint (with the leg's ``speed_mps`` as its speed limit), a move to each inspection's entry
point and the inspection itself (the target's helix or station, as the candidates fly them), and
a last move to ``mission.goal``. The C++ refiner plans and times them with the candidates'
options (``riskplan.refine.refine_options``): a straight move where the vehicle's sphere stays
free, OMPL where it does not (the action report's ``method`` says which), corner blends and the
clearance speed law. A route that cannot be refined is reported with the action and the reason;
the other routes go on.
"""

from __future__ import annotations

import os
import time
from typing import Callable, List, NamedTuple, Optional, Sequence, Tuple, Union

from riskplan import _core, _io
from riskplan import artifacts as _artifacts
from riskplan import refine as _refine
from riskplan import scenario as _scenario

__all__ = ["route_actions", "refine_routes", "ROUTES_JSON"]

PathLike = Union[str, os.PathLike]
#: The file refine_routes writes in its output folder.
ROUTES_JSON = "routes.json"


class RouteActions(NamedTuple):
    """A route as the refiner's actions: the specs, their plan names (``(move-...)``) and the
    indices of the inspections."""

    specs: List["_core.motion.ActionSpec"]
    names: List[str]
    inspections: List[int]


def route_actions(s: "_scenario.Scenario", route: "_scenario.Route") -> RouteActions:
    """The ``_core.motion.ActionSpec`` list of ``route`` (one of ``s.routes``): start -> legs -> goal.

    Moves are named ``move-<from>-<to>`` with the places ``start``, ``goal``, a target's name or
    ``wp<k>`` (the k-th leg of the route, from 0), inspections ``inspect-<target>``. The scenario
    has checked every leg (targets known, speeds within ``vehicle.max_speed_mps``)."""
    targets = {t.name: t for t in s.mission.targets}
    specs: List["_core.motion.ActionSpec"] = []
    names: List[str] = []
    inspections: List[int] = []
    here: Tuple[float, float, float] = tuple(s.mission.start.position)
    where = "start"

    def move(to: Sequence[float], label: str, speed: Optional[float]) -> None:
        name = f"move-{where}-{label}"
        specs.append(_core.motion.ActionSpec.move(name, here, tuple(to), 0.0 if speed is None else float(speed)))
        names.append(f"({name})")

    for k, leg in enumerate(route.legs):
        if leg.inspect is None:
            move(leg.point, f"wp{k}", leg.speed_mps)
            here, where = tuple(leg.point), f"wp{k}"
            continue
        t = targets[leg.inspect]
        name = f"inspect-{t.name}"
        if isinstance(t.pattern, _scenario.HelixPattern):
            helix = _refine._helix_spec(t.pattern)
            entry = tuple(float(c) for c in helix.point(0.0))
            move(entry, t.name, None)
            spec = _core.motion.ActionSpec.inspect_helix(name, helix)
        else:
            entry = tuple(float(c) for c in t.pattern.position)
            move(entry, t.name, None)
            spec = _core.motion.ActionSpec.inspect_station(name, entry, float(t.pattern.dwell_s))
        inspections.append(len(specs))
        specs.append(spec)
        names.append(f"({name})")
        here, where = entry, t.name
    move(tuple(s.mission.goal), "goal", None)
    return RouteActions(specs, names, inspections)


class _AsCandidate(NamedTuple):
    """What refine.py's plan entry reads of a candidate: a route has no gammas (its entry's
    gamma_range is set to null afterwards)."""

    id: str
    gammas: Tuple[float, ...]
    actions: List[str]


def refine_routes(scenario: Union[PathLike, "_scenario.Scenario"], map_path: PathLike, out_dir: PathLike,
                  progress: Optional[Callable[[str], None]] = None) -> dict:
    """Refine every route of the scenario's ``routes`` on the occupancy map ``map_path`` (with its
    map.json beside it: the candidates' map, ``riskplan map``'s output).

    Parameters
    ----------
    scenario : Scenario or path
        Its ``routes``, ``mission`` (start, goal, the targets' patterns) and the refinement
        settings (``motion``, ``roadmap``, ``vehicle``), as for the candidates.
    map_path : path
        The ``.ot``/``.bt`` map.
    out_dir : path
        Receives ``trajectories/<route id>.json`` and ``routes.json``. It must not be the folder of
        a ``refine.json`` (the candidates' trajectories are ``trajectories/<id>.json`` too).
    progress : callable(str), optional
        Called with a short message before each route (as ``riskplan.refine.refine``'s).

    Returns
    -------
    dict
        The routes.json document (docs/formats.md; paths relative to ``out_dir``): ``scenario``,
        ``map``, ``options``, ``routes`` (per route refine.json's plan keys with ``gamma_range``
        null, and ``name``, ``note``, ``source`` "route", ``trajectory_sha256``, ``legs``,
        ``waypoints``, ``inspections``) and ``timings`` (``map_s``, ``setup_s``, ``refine_s``,
        ``total_s``).

    Raises
    ------
    riskplan._core.mapping.ArtifactError
        (a ValueError) for a missing or malformed map.json beside the map.
    ValueError
        For an ``out_dir`` that holds a refine.json.
    """
    from riskplan import model as _model

    t_start = time.perf_counter()
    s = scenario if isinstance(scenario, _scenario.Scenario) else _scenario.load(scenario)
    out = os.fspath(out_dir)
    if os.path.exists(os.path.join(out, "refine.json")):
        raise ValueError(f"{out}: the folder holds a refine.json, whose candidates' trajectories are "
                         "trajectories/<id>.json too: write the routes to a folder of their own (e.g. out/routes)")
    # trajectories/ and routes.json are staged and moved into out together, routes.json last
    # (docs/pipeline.md, "Outputs appear together or not at all").
    with _io.StagedOutputs(out, ROUTES_JSON) as staged:
        os.makedirs(staged.path("trajectories"), exist_ok=True)
        t0 = time.perf_counter()
        occupancy, _ = _model.load_map(map_path)
        map_s = time.perf_counter() - t0
        refiner = _core.motion.Refiner(occupancy, _refine.refine_options(s))
        t_refine = time.perf_counter()
        entries = []
        for k, route in enumerate(s.routes):
            if progress:
                progress(f"refining route {route.id} ({k + 1}/{len(s.routes)}): {route.name}")
            entries.append(_route_entry(route, route_actions(s, route), refiner, out, staged))
        timings = {"map_s": map_s, "setup_s": refiner.setup_s, "refine_s": time.perf_counter() - t_refine}
        timings["total_s"] = time.perf_counter() - t_start
        doc = _artifacts.RoutesFile(scenario=s.name, map=_artifacts.relative_path(map_path, out),
                                    options=_refine._options_dict(refiner.options), routes=entries, timings=timings)
        _artifacts.write(staged.path(ROUTES_JSON), doc)
        staged.commit()
    return doc.document()


def _route_entry(route: "_scenario.Route", ra: RouteActions, refiner: "_core.motion.Refiner", out: str,
                 staged: "_io.StagedOutputs") -> dict:
    """routes.json's entry of one route: refine.json's plan entry (the same keys, the trajectory
    saved by the same code) with gamma_range null and the route's own keys."""
    result = refiner.refine_plan(route.id, ra.specs)
    entry = _refine._plan_entry(_AsCandidate(route.id, (1.0,), ra.names), result, out, staged)
    path = None if entry["trajectory"] is None else staged.path(entry["trajectory"])
    entry.update(gamma_range=None, name=route.name, note=route.note, source="route",
                 trajectory_sha256=None if path is None else _artifacts.sha256(path), legs=len(route.legs),
                 waypoints=route.waypoint_count(), inspections=list(ra.inspections))
    return entry
