"""The ``mission`` section: start pose, goal, and the inspection targets with their patterns. A
helix pattern's keys are the fields of ``riskplan::motion::HelixSpec``."""

from __future__ import annotations

import math
from typing import Annotated, List, Literal, Tuple, Union

from pydantic import Field

from riskplan.scenario.base import Bool, Integer, Name, Number, Pose, Section, Vec3

#: Most waypoints of a helix: the loader checks each one against every structure (HelixSpec's
#: C++ int would take 2147483647).
MAX_HELIX_POINTS = 10_000


class HelixPattern(Section):
    """A helical inspection (UUV Simulator's helical segment): ``points`` waypoints on
    x = cx + r cos(2 pi n u + a0), y = cy + r sin(2 pi n u + a0), z = cz + u dz, u in [0, 1]."""

    kind: Literal["helix"] = Field(description="'helix'")
    center: Vec3 = Field(description="centre of the first turn [x, y, z] (m)")
    radius_m: Number = Field(gt=0, description="helix radius r (m)")
    turns: Number = Field(gt=0, description="number of turns n")
    dz_m: Number = Field(description="rise over the whole helix (m, negative goes down)")
    points: Integer = Field(50, ge=2, le=MAX_HELIX_POINTS,
                            description="number of waypoints on the helix (the checks visit every one)")
    speed_mps: Number = Field(0.5, gt=0, description="nominal speed along the helix (m/s)")
    start_angle_rad: Number = Field(0.0, description="angle a0 of the first point (rad)")

    def waypoints(self) -> List[Tuple[float, float, float]]:
        """The ``points`` helix waypoints, evenly spaced in u."""
        out = []
        for i in range(self.points):
            u = i / (self.points - 1)
            a = 2.0 * math.pi * self.turns * u + self.start_angle_rad
            out.append((self.center[0] + self.radius_m * math.cos(a),
                        self.center[1] + self.radius_m * math.sin(a), self.center[2] + u * self.dz_m))
        return out

    def length(self) -> float:
        """Arc length n sqrt((dz/n)^2 + (2 pi r)^2) (m)."""
        n = self.turns
        return n * math.sqrt((self.dz_m / n) ** 2 + (2.0 * math.pi * self.radius_m) ** 2)

    @property
    def position(self) -> Tuple[float, float, float]:
        """Where the inspection starts (the first helix point)."""
        return self.waypoints()[0]


class StationPattern(Section):
    """An inspection from one station: the vehicle holds ``position`` for ``dwell_s`` seconds."""

    kind: Literal["station"] = Field(description="'station'")
    position: Vec3 = Field(description="station [x, y, z] (m)")
    dwell_s: Number = Field(10.0, ge=0, description="time spent at the station (s)")

    def waypoints(self) -> List[Tuple[float, float, float]]:
        return [tuple(self.position)]


Pattern = Annotated[Union[HelixPattern, StationPattern], Field(discriminator="kind")]


class Target(Section):
    """An inspection target: which object, how (``pattern``), and whether the mission needs it."""

    name: Name = Field(description="waypoint name of the inspection (PPDDL object name)")
    object: Name = Field(description="name of an inspectable scene object")
    pattern: Pattern = Field(description="the inspection pattern: helix or station")
    required: Bool = Field(True, description="whether the goal needs this inspection (else it is optional)")


class Mission(Section):
    """Start pose, goal position, inspection targets."""

    start: Pose = Field(description="vehicle start pose [x, y, z, yaw] (m, rad)")
    goal: Vec3 = Field(description="where the vehicle must end [x, y, z] (m)")
    targets: Tuple[Target, ...] = Field(min_length=1, description="inspection targets")
