"""The ``routes`` section: plans written by hand as waypoint lists (the paper's P1-P5 in the
default scenario), refined and assessed beside the planner's candidates (``riskplan.routes``).

A route starts at ``mission.start``, flies its ``legs`` in order and ends at ``mission.goal``. A
leg is either a waypoint (``point``, with an optional ``speed_mps`` for the way to it, as UUV
Simulator's ``max_forward_speed``) or an inspection (``inspect``: a mission target, flown with
the target's own pattern, so a helix is the mission's helix).
"""

from __future__ import annotations

import re

from typing import Dict, List, Optional, Sequence, Tuple

from pydantic import Field, model_validator

from riskplan.scenario.base import Label, Name, Number, Section, Text, Vec3
from riskplan.scenario.errors import FieldProblem
from riskplan.scenario.geometry import nearest

#: Two consecutive places closer than this are the same place (m): a move between them has no length.
SAME_PLACE_M = 1e-6


class RouteLeg(Section):
    """One leg of a route: a waypoint (``point``, optionally ``speed_mps``) or an inspection
    (``inspect``), never both."""

    point: Optional[Vec3] = Field(None, description="waypoint [x, y, z] (m); not with inspect")
    speed_mps: Optional[Number] = Field(
        None, gt=0, description="speed limit on the way to the waypoint (m/s), <= vehicle.max_speed_mps; null: the "
                                "refiner's speed law alone")
    inspect: Optional[Name] = Field(None, description="name of a mission target to inspect with its pattern; not "
                                                      "with point")

    @model_validator(mode="after")
    def _one_kind(self) -> "RouteLeg":
        if self.inspect is not None and self.point is not None:
            raise FieldProblem(("inspect",), self.inspect, "either point (a waypoint) or inspect (an inspection), "
                                                           "not both in one leg")
        if self.inspect is None and self.point is None:
            raise FieldProblem((), {}, "a leg with point (a waypoint) or inspect (an inspection)",
                               problem="expected a leg with point (a waypoint) or inspect (an inspection), got "
                                       "neither")
        if self.inspect is not None and self.speed_mps is not None:
            raise FieldProblem(("speed_mps",), self.speed_mps, "no speed_mps in an inspection leg (the target's "
                                                               "pattern sets its speed)")
        return self


class Route(Section):
    """A plan written by hand: start -> legs -> goal."""

    id: Name = Field(description="route id (its trajectory file is <id>.json; e.g. 'H1'); not P<digits>, the "
                                 "planner's candidate ids")
    name: Label = Field(description="what the route does, in a few words")
    note: Text = Field("", description="free text: where the route comes from, how it was made")
    legs: Tuple[RouteLeg, ...] = Field(min_length=2, description="waypoints and inspections, flown in order from "
                                                                 "mission.start; the route ends at mission.goal")

    def waypoint_count(self) -> int:
        """The number of waypoint legs."""
        return sum(1 for leg in self.legs if leg.point is not None)


def check_routes(s, prims: Sequence) -> None:
    """The checks of ``routes`` against the other sections (called by the document's checks):
    unique ids, inspections of mission targets, every required target inspected, speeds within
    ``vehicle.max_speed_mps``, waypoints between the seafloor and the surface and outside every
    structure, and no leg that starts where it ends. Raises FieldProblem with the key path."""
    targets = {t.name: t for t in s.mission.targets}
    required = [t.name for t in s.mission.targets if t.required]
    vmax = s.vehicle.max_speed_mps
    floor = s.scene.seafloor_z
    ids: Dict[str, int] = {}
    for i, r in enumerate(s.routes):
        key = ("routes", i)
        if r.id.lower() in ids:
            raise FieldProblem(key + ("id",), r.id, f"a route id not used before (routes[{ids[r.id.lower()]}] is "
                                                    f"{s.routes[ids[r.id.lower()]].id!r})")
        ids[r.id.lower()] = i
        if re.fullmatch(r"[Pp][0-9]+", r.id):
            raise FieldProblem(key + ("id",), r.id, "an id other than P<digits> (the planner names its candidate "
                                                    "plans P1, P2, ...; e.g. H1 for a hand-written route)")
        here: Tuple[float, ...] = tuple(s.mission.start.position)
        inspected: List[str] = []
        for j, leg in enumerate(r.legs):
            lk = key + ("legs", j)
            where = f"route {r.id!r} leg {j}"
            if leg.inspect is not None:
                t = targets.get(leg.inspect)
                if t is None:
                    expected = "the name of a mission target (" + ", ".join(targets) + ")"
                    raise FieldProblem(lk + ("inspect",), leg.inspect, expected,
                                       problem=f"{where}: expected {expected}, got {leg.inspect!r}")
                inspected.append(t.name)
                at = tuple(t.pattern.waypoints()[0])  # a helix starts and ends at its first point
                what = f"the entry point {_pt(at)} of {t.name!r}"
                k = lk + ("inspect",)
                value = leg.inspect
            else:
                at = tuple(leg.point)
                what = "the waypoint"
                k = lk + ("point",)
                value = list(leg.point)
                if leg.speed_mps is not None and leg.speed_mps > vmax:
                    raise FieldProblem(lk + ("speed_mps",), leg.speed_mps,
                                       f"a speed <= vehicle.max_speed_mps ({vmax:g} m/s, what the vehicle can hold)",
                                       problem=f"{where}: expected a speed <= vehicle.max_speed_mps ({vmax:g} m/s, "
                                               f"what the vehicle can hold), got {leg.speed_mps:g}")
                if not (floor < at[2] <= 0.0):
                    raise FieldProblem(k, value, f"a point between the seafloor (z = {floor:g}) and the surface (z = 0)")
                d, who = nearest(at, prims)
                if d <= 0.0:
                    raise FieldProblem(k, value, f"a point outside every structure (it lies inside {who!r})")
            if _dist(here, at) < SAME_PLACE_M:
                raise FieldProblem(k, value, f"a leg that moves: {what} is where the vehicle already is "
                                             f"({where} would be a move of length 0)")
            here = at
        if _dist(here, s.mission.goal) < SAME_PLACE_M:
            raise FieldProblem(key + ("legs", len(r.legs) - 1), None,
                               "a last leg away from mission.goal (the route ends with a move to the goal)",
                               problem=f"route {r.id!r} ends at mission.goal already; the route adds the move to "
                                       "the goal itself, so the last leg must end elsewhere")
        missing = [n for n in required if n not in inspected]
        if missing:
            raise FieldProblem(key + ("legs",), None, "legs that inspect every required target",
                               problem=f"route {r.id!r} does not inspect the required target(s) "
                                       + ", ".join(repr(n) for n in missing) + " (a route must do the mission: "
                                       "add {inspect: NAME} legs)")


def _dist(a: Sequence[float], b: Sequence[float]) -> float:
    return sum((x - y) ** 2 for x, y in zip(a, b)) ** 0.5


def _pt(p: Sequence[float]) -> str:
    return "(" + ", ".join(f"{c:g}" for c in p) + ")"
