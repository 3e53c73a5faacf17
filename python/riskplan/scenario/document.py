"""The whole scenario document and the checks that span its sections: unique waypoint names,
references to scene objects (targets, perturbations) and to targets (routes), points between the
seafloor and the surface and outside every structure, speeds within ``vehicle.max_speed_mps``,
the roadmap's critical clearance beyond the refiner's collision radius."""

from __future__ import annotations

import difflib
from typing import Dict, List, Literal, Optional, Sequence, Tuple

from pydantic import Field, PrivateAttr, ValidationInfo, model_validator

from riskplan.scenario.assessment import AssessmentConfig
from riskplan.scenario.base import Name, Section, Text
from riskplan.scenario.errors import FieldProblem, key_str
from riskplan.scenario.geometry import nearest, scene_primitives
from riskplan.scenario.mission import HelixPattern, Mission
from riskplan.scenario.routes import Route, check_routes
from riskplan.scenario.scene import Scene
from riskplan.scenario.settings import (ApproachSurvey, LawnmowerSurvey, MapConfig, ModelConfig, MotionConfig,
                                        PolylineSurvey, RoadmapConfig, SonarConfig, SweepConfig)
from riskplan.scenario.simulation import EnvironmentConfig, SimulationConfig, VehicleConfig

#: The schema version this package reads and writes (the file's ``schema_version`` key).
SCHEMA_VERSION = 2

_RESERVED = ("start", "goal")


class Scenario(Section):
    """A whole scenario. Build one with :func:`load`, :func:`loads` or :func:`from_dict` (which
    validate and report errors with their place in the file); ``to_dict()`` gives the plain
    data that :func:`dump` writes. ``source`` (the file it was read from) and ``base_dir`` (the
    folder relative mesh paths are resolved against) are not part of the data."""

    schema_version: Literal[2] = Field(SCHEMA_VERSION, description="schema version of the file; must be 2")
    name: Name = Field(description="scenario name (the PPDDL domain's name)")
    description: Text = Field("", description="free text")
    scene: Scene = Field(description="structures and seafloor")
    mission: Mission = Field(description="start, goal, inspection targets")
    routes: Tuple[Route, ...] = Field((), description="plans written by hand (start -> legs -> goal), refined and "
                                                      "assessed beside the planner's candidates")
    sonar: SonarConfig = Field(SonarConfig.model_construct(), description="sonar and survey")
    map: MapConfig = Field(MapConfig.model_construct(), description="occupancy map")
    roadmap: RoadmapConfig = Field(RoadmapConfig.model_construct(), description="roadmap and its collision model")
    model: ModelConfig = Field(ModelConfig.model_construct(), description="the PPDDL model generated from the roadmap")
    vehicle: VehicleConfig = Field(VehicleConfig.model_construct(), description="vehicle speeds and physics")
    sweep: SweepConfig = Field(SweepConfig.model_construct(), description="gamma sweep")
    motion: MotionConfig = Field(MotionConfig.model_construct(), description="plan refinement into trajectories")
    environment: EnvironmentConfig = Field(EnvironmentConfig.model_construct(),
                                           description="water, current, navigation error and perturbations the "
                                                       "simulation flies in")
    simulation: SimulationConfig = Field(SimulationConfig.model_construct(),
                                         description="simulation options, controller and Monte Carlo defaults")
    assessment: AssessmentConfig = Field(AssessmentConfig.model_construct(),
                                         description="metrics and the selection of a plan from its simulated runs")

    _source: Optional[str] = PrivateAttr(None)
    _base_dir: Optional[str] = PrivateAttr(None)

    @property
    def source(self) -> Optional[str]:
        """The file the scenario was read from (None otherwise)."""
        return self._source

    @property
    def base_dir(self) -> Optional[str]:
        """The folder relative mesh paths are resolved against."""
        return self._base_dir

    def __eq__(self, other) -> bool:
        # The data only: where a scenario was read from does not make it another scenario.
        return type(self) is type(other) and self.__dict__ == other.__dict__

    def __hash__(self) -> int:
        return hash(tuple(self.__dict__.values()))

    def to_dict(self) -> dict:
        """Plain data (dicts, lists, numbers, strings) in schema order, omitting null values."""
        return self.model_dump(mode="json", exclude_none=True)

    def waypoint_names(self) -> List[str]:
        """The roadmap's waypoints this scenario fixes: start, goal, one per target, the named
        critical ones (the roadmap may add critical waypoints it finds in the map)."""
        return (["start", "goal"] + [t.name for t in self.mission.targets]
                + [w.name for w in self.roadmap.critical_waypoints])

    def survey_parts(self) -> list:
        """The survey paths in the order they are flown (``sonar.survey`` as a list)."""
        sv = self.sonar.survey
        return list(sv) if isinstance(sv, tuple) else [sv]

    def survey_points(self, part: int = 0) -> List[Tuple[float, float, float]]:
        """One survey path as a polyline (m)."""
        sv = self.survey_parts()[part]
        if isinstance(sv, ApproachSurvey):
            pts = [self.mission.start.position]
            pts += [t.pattern.waypoints()[0] for t in self.mission.targets]
            pts.append(tuple(self.mission.goal))
            return pts
        return sv.path_points()

    @model_validator(mode="after")
    def _across_sections(self, info: ValidationInfo) -> "Scenario":
        _check(self, (info.context or {}).get("base_dir"))
        return self


def _check(s: Scenario, base_dir: Optional[str]) -> None:
    """The checks between sections; raises FieldProblem with the key path from the document."""
    objects = {o.name.lower(): (i, o) for i, o in enumerate(s.scene.objects)}
    floor = s.scene.seafloor_z
    names: Dict[str, tuple] = {}

    def claim(name: str, key: tuple):
        k = name.lower()
        if k in _RESERVED:
            raise FieldProblem(key, name, "a waypoint name other than 'start' and 'goal'")
        if k in names:
            raise FieldProblem(key, name, f"a waypoint name not used before ({key_str(names[k])} is {name!r})")
        names[k] = key

    def depth(p: Sequence[float], key: tuple):
        if not (floor < p[2] <= 0.0):
            raise FieldProblem(key, list(p), f"a point between the seafloor (z = {floor:g}) and the surface (z = 0)")

    depth(s.mission.start.position, ("mission", "start"))
    depth(s.mission.goal, ("mission", "goal"))
    for i, t in enumerate(s.mission.targets):
        key = ("mission", "targets", i)
        claim(t.name, key + ("name",))
        ent = objects.get(t.object.lower())
        if ent is None:
            raise FieldProblem(key + ("object",), t.object, "the name of a scene object (" +
                               ", ".join(o.name for o in s.scene.objects) + ")")
        if not ent[1].inspectable:
            raise FieldProblem(key + ("object",), t.object,
                               f"an inspectable object (scene.objects[{ent[0]}] has inspectable: false)")
        k = key + ("pattern", "center" if isinstance(t.pattern, HelixPattern) else "position")
        for j, p in enumerate(t.pattern.waypoints()):
            if not (floor < p[2] <= 0.0):
                raise FieldProblem(k, list(p), f"a pattern whose points (here point {j}) lie between the seafloor "
                                               f"(z = {floor:g}) and the surface")
    perturbed: Dict[str, int] = {}
    for i, p in enumerate(s.environment.perturbations):
        key = ("environment", "perturbations", i, "object")
        known = [o.name for o in s.scene.objects]
        if p.object not in known:  # exactly: the simulator finds the object by its name
            close = difflib.get_close_matches(p.object, known, n=1) or [n for n in known if n.lower() == p.object.lower()]
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise FieldProblem(key, p.object, "the name of a scene object (" + ", ".join(known) + ")",
                               problem=f"expected the name of a scene object, got {p.object!r}{hint}; the scene's "
                                       "objects are " + ", ".join(known))
        if p.object in perturbed:
            raise FieldProblem(key, p.object, f"an object not perturbed before (environment.perturbations"
                                              f"[{perturbed[p.object]}] perturbs {p.object!r})")
        perturbed[p.object] = i
    for i, w in enumerate(s.roadmap.critical_waypoints):
        claim(w.name, ("roadmap", "critical_waypoints", i, "name"))
        depth(w.position, ("roadmap", "critical_waypoints", i, "position"))

    # Nominal speeds must be ones the vehicle can hold.
    vmax = s.vehicle.max_speed_mps
    parts = s.survey_parts()
    listed = isinstance(s.sonar.survey, tuple)

    def survey_key(i: int) -> tuple:
        return ("sonar", "survey", i) if listed else ("sonar", "survey")

    speeds = [(survey_key(i) + ("speed_mps",), sv.speed_mps) for i, sv in enumerate(parts)]
    speeds += [(("mission", "targets", i, "pattern", "speed_mps"), t.pattern.speed_mps)
               for i, t in enumerate(s.mission.targets) if isinstance(t.pattern, HelixPattern)]
    for key, v in speeds:
        if v > vmax:
            raise FieldProblem(key, v, f"a speed <= vehicle.max_speed_mps ({vmax:g} m/s, what the vehicle can hold)")

    for j, sv in enumerate(parts):
        if isinstance(sv, LawnmowerSurvey):
            for i, z in enumerate(sv.depths):
                if not (floor < z <= 0.0):
                    raise FieldProblem(survey_key(j) + ("depths", i), z,
                                       f"a z between the seafloor ({floor:g}) and the surface (0)")
        elif isinstance(sv, PolylineSurvey):
            for i, p in enumerate(sv.points):
                depth(p, survey_key(j) + ("points", i))

    # The refiner's speed law rises from its collision radius to the critical clearance.
    free = s.roadmap.vehicle_radius_m + s.motion.margin_m
    if not s.roadmap.critical_clearance_m > free:
        raise FieldProblem(("roadmap", "critical_clearance_m"), s.roadmap.critical_clearance_m,
                           f"a clearance > roadmap.vehicle_radius_m + motion.margin_m ({free:g} m)")

    # No fixed waypoint may lie inside a structure.
    prims = scene_primitives(s.scene, base_dir)
    checks = [(("mission", "start"), s.mission.start.position), (("mission", "goal"), s.mission.goal)]
    for i, t in enumerate(s.mission.targets):
        k = ("mission", "targets", i, "pattern", "center" if isinstance(t.pattern, HelixPattern) else "position")
        checks += [(k, p) for p in t.pattern.waypoints()]
    checks += [(("roadmap", "critical_waypoints", i, "position"), w.position)
               for i, w in enumerate(s.roadmap.critical_waypoints)]
    for key, p in checks:
        d, who = nearest(p, prims)
        if d <= 0.0:
            raise FieldProblem(key, [round(c, 3) for c in p], f"a point outside every structure (it lies inside {who!r})")
    check_routes(s, prims)
