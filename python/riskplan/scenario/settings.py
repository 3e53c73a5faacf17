"""The settings sections: ``sonar`` and its survey, ``map``, ``roadmap``, ``model``, ``motion`` and
``sweep`` (``vehicle``, ``environment`` and ``simulation`` are in ``riskplan.scenario.simulation``).

A key that a C++ options struct also has carries that field's name, unit suffix included, and its
bounds are at least as strict as the struct's ``validate()``: ``sonar`` holds the fields of
``riskplan::mapping::SonarModel``, ``map`` those of ``SensorModel`` (and ``unknown_space``,
``unknown_probability`` of ``RoadmapOptions``), ``roadmap`` those of ``RoadmapOptions``,
``model`` those of ``ModelOptions``, ``vehicle`` the speeds of ``RoadmapOptions`` and
``riskplan::motion::TimingOptions`` (and the physics of ``riskplan::sim::VehicleParams``), ``motion``
those of ``RefineOptions`` and the rest of ``TimingOptions``. ``riskplan._options.fill`` copies them into the structs by name.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal, Optional, Tuple, Union

from pydantic import Discriminator, Field, Tag, model_serializer, model_validator

from riskplan.scenario.base import (SIZE_MAX, Bool, Integer, Label, Name, Number, Section, Vec3,
                                    seed_field)
from riskplan.scenario.errors import FieldProblem
from riskplan.scenario.simulation import VehicleConfig  # noqa: F401 - defined with the physics, re-exported here

#: Most gamma samples of a sweep: each is a solve of the model, and the paper's sweep takes 100.
MAX_SWEEP_SAMPLES = 100_000

Tilt = Annotated[Number, Field(ge=-90.0, le=90.0)]

#: Resource limits of the survey and the map (riskplan.model checks them before the survey).
MAX_PING_RATE_HZ = 1000.0
MAX_RESOLUTION_M = 10.0
Probability = Annotated[Number, Field(ge=0.0, le=1.0)]
OpenProbability = Annotated[Number, Field(gt=0.0, lt=1.0)]


# --- sonar and survey ----------------------------------------------------------------------------


class SonarMount(Section):
    """Where the sonar sits on the vehicle (body frame: x forward, z up)."""

    offset: Vec3 = Field((0.2, 0.0, 0.0), description="sonar position in the body frame [x, y, z] (m)")
    pitch_deg: Tilt = Field(10.0, description="downward tilt of the fan's centre (deg, positive down)")


class LawnmowerSurvey(Section):
    """Back-and-forth legs along x over ``bounds``, ``spacing`` apart in y, once per depth."""

    kind: Literal["lawnmower"] = Field(description="'lawnmower'")
    bounds: Tuple[Number, Number, Number, Number] = Field(description="area covered [xmin, ymin, xmax, ymax] (m)")
    spacing: Number = Field(10.0, gt=0, description="distance between legs (m)")
    depths: Tuple[Number, ...] = Field((-15.0,), min_length=1, description="z of each pass (m), one full pattern each")
    speed_mps: Number = Field(0.5, gt=0, description="survey speed (m/s)")
    pitch_deg: Optional[Tilt] = Field(
        None, description="downward tilt of the sonar on this survey (deg); null: sonar.mount.pitch_deg")

    @model_validator(mode="after")
    def _area(self) -> "LawnmowerSurvey":
        b = self.bounds
        if not (b[0] < b[2] and b[1] < b[3]):
            raise FieldProblem(("bounds",), list(b), "[xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax")
        return self

    def path_points(self):
        """The survey polyline: legs along x alternating direction, one pattern per depth."""
        xmin, ymin, xmax, ymax = self.bounds
        n = int(math.floor((ymax - ymin) / self.spacing + 1e-9)) + 1
        pts = []
        for z in self.depths:
            for j in range(n):
                y = ymin + j * self.spacing
                a, b = (xmin, xmax) if j % 2 == 0 else (xmax, xmin)
                pts.append((a, y, z))
                pts.append((b, y, z))
        return pts


class PolylineSurvey(Section):
    """An explicit survey polyline."""

    kind: Literal["polyline"] = Field(description="'polyline'")
    points: Tuple[Vec3, ...] = Field(min_length=2, description="waypoints [[x, y, z], ...] (m)")
    speed_mps: Number = Field(0.5, gt=0, description="survey speed (m/s)")
    pitch_deg: Optional[Tilt] = Field(
        None, description="downward tilt of the sonar on this survey (deg); null: sonar.mount.pitch_deg")

    def path_points(self):
        return list(self.points)


class ApproachSurvey(Section):
    """Map while approaching: straight legs start -> each target's first waypoint (in file
    order) -> goal."""

    kind: Literal["approach"] = Field(description="'approach'")
    speed_mps: Number = Field(0.5, gt=0, description="survey speed (m/s)")
    pitch_deg: Optional[Tilt] = Field(
        None, description="downward tilt of the sonar on this survey (deg); null: sonar.mount.pitch_deg")


Survey = Annotated[Union[LawnmowerSurvey, PolylineSurvey, ApproachSurvey], Field(discriminator="kind")]


def _one_or_list(v) -> str:
    return "list" if isinstance(v, (list, tuple)) else "one"


#: One survey path, or a non-empty list of them flown in order.
Surveys = Annotated[Union[Annotated[Survey, Tag("one")],
                          Annotated[Tuple[Survey, ...], Field(min_length=1), Tag("list")]],
                    Discriminator(_one_or_list)]


class SonarConfig(Section):
    """A forward-looking multibeam (defaults: Teledyne BlueView P900-90, REFERENCES "Mapping").

    The keys from ``horizontal_fov_deg`` to ``elevation_ambiguity`` are the fields of
    ``riskplan::mapping::SonarModel``. A beam's return is lost with probability
    p(theta) = dropout_normal + (dropout_grazing - dropout_normal) (theta / 90 deg)^dropout_exponent,
    theta the incidence angle to the surface normal."""

    model: Label = Field("p900-90", description="label of the sonar model")
    horizontal_fov_deg: Number = Field(90.0, gt=0.0, lt=360.0, description="horizontal aperture (deg)")
    vertical_fov_deg: Number = Field(20.0, ge=0.0, lt=180.0, description="vertical aperture of each beam's fan (deg)")
    beams: Integer = Field(512, ge=1, le=1_000_000, description="beams across the horizontal aperture")
    elevation_rays: Integer = Field(8, ge=1, le=10_000,
                                    description="rays per beam across the vertical fan (nearest return wins)")
    min_range_m: Number = Field(1.0, ge=0.0, description="blind zone (m): nothing closer returns")
    max_range_m: Number = Field(60.0, gt=0.0,
                                description="maximum range (m), > min_range_m; no return beyond it (free space up to it)")
    range_noise_sigma_m: Number = Field(0.027, ge=0.0, description="standard deviation of the Gaussian range noise (m)")
    dropout_normal: Probability = Field(0.02, description="dropout probability at normal incidence")
    dropout_grazing: Probability = Field(0.95, description="dropout probability at grazing incidence (90 deg)")
    dropout_exponent: Number = Field(4.0, gt=0.0, description="shape of the growth of dropouts with the incidence angle")
    ping_rate_hz: Number = Field(10.0, gt=0.0, le=MAX_PING_RATE_HZ,
                                 description="pings per second along the survey path (Hz; multibeams ping at most a "
                                             "few tens of Hz)")
    elevation_ambiguity: Bool = Field(
        False, description="true: a return is placed on the beam's centre axis (a 2-D imaging sonar)")
    mount: SonarMount = Field(SonarMount.model_construct(), description="mounting on the vehicle")
    survey: Surveys = Field(ApproachSurvey.model_construct(kind="approach"),
                            description="the survey path, or a list of survey paths flown in order (no pings between them)")
    seed: Integer = seed_field("seed of the sonar noise and dropouts (C++ std::uint64_t)")
    max_rays: Number = Field(1e9, gt=0.0, description="limit on the rays the survey casts (pings x beams x "
                                                       "elevation_rays, about 4 million a second): a survey that "
                                                       "would cast more is refused before it starts")

    @model_validator(mode="after")
    def _ranges(self) -> "SonarConfig":
        if self.min_range_m >= self.max_range_m:
            raise FieldProblem(("min_range_m",), self.min_range_m, f"a number < max_range_m ({self.max_range_m:g})")
        return self


# --- map, roadmap, model -------------------------------------------------------------------------


class MapConfig(Section):
    """The occupancy map (OctoMap) built from the survey, and how its unknown voxels count."""

    resolution_m: Number = Field(0.5, gt=0.0, le=MAX_RESOLUTION_M, description="voxel edge (m)")
    unknown_space: Literal["risk", "free", "occupied"] = Field(
        "risk", description="how unobserved voxels count in the roadmap's collision model: 'risk' (occupied with "
                            "unknown_probability), 'free' or 'occupied'")
    unknown_probability: Probability = Field(0.5, description="occupancy probability of unknown voxels under 'risk'")
    bounds: Optional[Tuple[Number, Number, Number, Number, Number, Number]] = Field(
        None, description="mapped volume [xmin, ymin, zmin, xmax, ymax, zmax] (m; voxels centred outside are dropped); "
                          "null: the box of the scene's objects and the mission's points grown by 5 m horizontally, "
                          "from 1 m below the seafloor to the surface")
    prob_hit: Number = Field(0.7, gt=0.5, lt=1.0, description="OctoMap hit probability")
    prob_miss: Number = Field(0.4, gt=0.0, lt=0.5, description="OctoMap miss probability")
    clamp_min: OpenProbability = Field(0.1192, description="OctoMap lower clamping probability")
    clamp_max: OpenProbability = Field(0.971, description="OctoMap upper clamping probability")
    occupancy_threshold: OpenProbability = Field(
        0.5, description="probability at which a voxel counts as occupied, in (clamp_min, clamp_max)")
    max_memory_gib: Number = Field(
        4.0, gt=0.0, description="limit on the memory of the survey and the octree (GiB), estimated before the survey "
                                 "(58 bytes per beam of each ping, 64 per octree leaf: the mapped volume's voxels, or "
                                 "the rays' voxel steps if fewer); a survey estimated above it is refused")
    max_ray_steps: Number = Field(
        1e10, gt=0.0, description="limit on the voxel steps of the insertion's rays (pings x beams x "
                                  "sonar.max_range_m / resolution_m, some 10 million a second): a survey that would "
                                  "take more is refused before it starts")

    @model_validator(mode="after")
    def _consistent(self) -> "MapConfig":
        if not (self.clamp_min < self.occupancy_threshold < self.clamp_max):
            raise FieldProblem(("occupancy_threshold",), self.occupancy_threshold,
                               f"a number between clamp_min ({self.clamp_min:g}) and clamp_max ({self.clamp_max:g})")
        b = self.bounds
        if b is not None and not (b[0] < b[3] and b[1] < b[4] and b[2] < b[5]):
            raise FieldProblem(("bounds",), list(b), "[xmin, ymin, zmin, xmax, ymax, zmax] with each min < max")
        return self


class Waypoint(Section):
    """A named point."""

    name: Name = Field(description="waypoint name (PPDDL object name)")
    position: Vec3 = Field(description="[x, y, z] (m)")


class RoadmapConfig(Section):
    """How the roadmap is built from the map (``riskplan::mapping::RoadmapOptions``); the collision
    model's navigation error is the planner's assumption."""

    critical_clearance_m: Number = Field(
        3.0, gt=0.0, description="a waypoint or passage with less clearance than this is critical (m), "
                                 "> vehicle_radius_m + motion.margin_m")
    critical_waypoints: Tuple[Waypoint, ...] = Field((), description="critical waypoints named by the scenario")
    vehicle_radius_m: Number = Field(0.4, gt=0.0,
                                     description="radius of the sphere that bounds the vehicle in collision checks (m)")
    nav_sigma_m: Number = Field(0.25, ge=0.0, description="horizontal navigation error the planner assumes, per axis (m)")
    nav_vertical_sigma_m: Number = Field(0.05, ge=0.0, description="vertical navigation error the planner assumes (m)")
    nav_correlation_length_m: Number = Field(
        6.0, gt=0.0, description="distance over which the assumed navigation error stays correlated (m)")
    max_edge_length_m: Number = Field(40.0, gt=0.0, description="longest edge considered between two waypoints (m)")
    unknown_hazard_length_m: Number = Field(
        100.0, gt=0.0, description="mean distance between hidden obstacles in fully doubtful water (m): an edge "
                                   "through voxels of doubt q collides with probability 1 - exp(-integral of q ds / this)")


class ModelConfig(Section):
    """How the roadmap becomes the PPDDL model (``riskplan::mapping::ModelOptions``)."""

    collision: Literal["recovery", "dead_end"] = Field(
        "recovery", description="what a collision on a move does: 'recovery' (the vehicle backs off and pays "
                                "recovery_cost_s) or 'dead_end' (the mission is lost)")
    recovery_cost_s: Number = Field(60.0, ge=0.0, description="extra time of a recovery (s); not with 'dead_end'")
    inspection_success_probability: Number = Field(0.95, gt=0.0, le=1.0,
                                                   description="chance that one inspection action succeeds")
    cost_unit_s: Number = Field(
        60.0, gt=0.0, description="seconds per unit of the models' total-cost (60: minutes, so that the sweep's "
                                  "gamma range spans risk-neutral to strongly risk-averse plans of a mission of minutes)")

    @model_validator(mode="after")
    def _recovery(self) -> "ModelConfig":
        if self.collision == "dead_end" and "recovery_cost_s" in self.model_fields_set:
            raise FieldProblem(("recovery_cost_s",), self.recovery_cost_s, "no recovery_cost_s with collision 'dead_end'",
                               problem="not allowed with collision 'dead_end'")
        return self

    @model_serializer(mode="wrap")
    def _plain(self, handler):
        d = handler(self)
        if self.collision == "dead_end":
            d.pop("recovery_cost_s", None)
        return d


# --- motion, sweep ----------------------------------------------------------------------


class MotionConfig(Section):
    """Refinement of the candidate plans into trajectories (``riskplan refine``;
    ``riskplan::motion::RefineOptions`` and ``TimingOptions``)."""

    planner: Literal["rrt_connect", "rrt_star", "informed_rrt_star", "bit_star"] = Field(
        "rrt_connect", description="OMPL planner of moves whose straight segment is blocked")
    time_limit_s: Number = Field(1.0, gt=0.0, description="wall-clock budget of one move query (s)")
    max_iterations: Integer = Field(2000, ge=1, le=SIZE_MAX,
                                    description="iterations after which an optimizing planner stops (C++ std::size_t)")
    margin_m: Number = Field(0.1, ge=0.0,
                             description="safety margin added to roadmap.vehicle_radius_m in the collision checks (m)")
    unknown_space: Literal["map", "obstacle", "free"] = Field(
        "obstacle", description="never-observed voxels: 'obstacle', 'free', or 'map': as map.unknown_space says "
                                "(occupied: obstacle; risk, free: free, as in the roadmap's collision check)")
    corner_radius_m: Number = Field(10.0, ge=0.0,
                                    description="LIPB corner blend radius r (m); blends use min(r, half of each segment)")
    sample_rate_hz: Number = Field(10.0, gt=0.0, description="trajectory sample rate (Hz)")
    max_clearance_m: Number = Field(5.0, gt=0.0, description="clearance queries are capped here (m)")
    max_samples: Integer = Field(
        10_000_000, ge=1, le=SIZE_MAX,
        description="limit on a trajectory's samples (duration x sample_rate_hz) and speed-profile points (length / "
                    "0.05 m), checked before they are made: a plan whose trajectory would have more is refused "
                    "(C++ std::size_t)")
    helix_max_expansion_m: Number = Field(
        1.0, ge=0.0, description="a helix that is not free in the map is flown up to this much wider (m; 0: report it)")
    seed: Integer = seed_field("seed of the planning queries (C++ std::uint64_t)")


class SweepConfig(Section):
    """The gamma sweep that produces the candidate plans."""

    gamma_range: Tuple[Annotated[Number, Field(gt=0.0, le=1.0)], Annotated[Number, Field(gt=0.0, le=1.0)]] = Field(
        (0.4, 1.0), description="gamma samples are uniform in [lo, hi), 0 < lo < hi <= 1")
    samples: Integer = Field(100, ge=1, le=MAX_SWEEP_SAMPLES,
                             description="number of gamma samples (each a solve of the model)")
    seed: Integer = seed_field("seed of the gamma samples (C++ std::uint64_t)")
    dead_ends: Literal["penalty", "maxprob"] = Field("penalty", description="dead-end treatment of the planner")
    dead_end_penalty: Number = Field(1000.0, gt=0.0, description="cost of entering a dead end in 'penalty' mode")

    @model_validator(mode="after")
    def _range(self) -> "SweepConfig":
        lo, hi = self.gamma_range
        if lo >= hi:
            raise FieldProblem(("gamma_range",), list(self.gamma_range), "[lo, hi] with 0 < lo < hi <= 1")
        return self
