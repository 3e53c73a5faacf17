"""The JSON artifacts of the pipeline's Python stages (docs/formats.md): ``map.json`` (``riskplan
map``), ``model.json`` (``riskplan model``), ``candidates.json`` (``riskplan sweep --out``),
``refine.json`` (``riskplan refine``) and ``routes.json`` (the scenario's hand-written routes,
``riskplan.routes.refine_routes``). (``roadmap.json`` and the trajectories are the C++ core's.)

Each artifact is a pydantic model here, written by :func:`write` and read back by :func:`read`,
which follow the rules every riskplan artifact follows (docs/formats.md): the header keys
``format`` and ``version`` first, strict RFC 8259 JSON (a non-finite number is written as
``null``, and only keys documented as nullable take it), every key required and no other key
allowed, paths relative to the artifact's own folder, and atomic writes (``riskplan._io``).
Errors are ``riskplan._core.mapping.ArtifactError`` (a ValueError, as for roadmap.json) naming the file,
the key path and what was expected::

    out/candidates.json: candidates[0].gammas[2]: expected a number in (0, 1], got 1.5

>>> from riskplan import artifacts
>>> doc = artifacts.read("out/candidates.json", artifacts.CandidatesFile)   # doctest: +SKIP
>>> doc.candidates[0].actions                                               # doctest: +SKIP
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from typing import Annotated, Any, ClassVar, List, Literal, Optional, Tuple, Type, TypeVar, Union

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, Strict, StringConstraints, ValidationError, model_validator

from riskplan import _core
from riskplan._io import JsonFileError, read_json, write_json
from riskplan.scenario.base import NAME_PATTERN, UINT64_MAX
from riskplan.scenario.errors import key_str, shorten, value_at

__all__ = [
    "Artifact", "MapFile", "ModelFile", "CandidatesFile", "RefineFile", "RouteDoc", "RoutesFile", "read", "write", "error",
    "relative_path", "resolve", "sha256", "map_json_path", "model_json_beside", "candidates_file", "FORMATS",
]

PathLike = Union[str, os.PathLike]
A = TypeVar("A", bound="Artifact")


# --- value types ---------------------------------------------------------------------------------


def _integral(v: Any) -> Any:
    """An integer written as 3.0 is the integer 3 (docs/formats.md); a bool is never a number."""
    if isinstance(v, float) and math.isfinite(v) and v.is_integer():
        return int(v)
    return v


#: A finite number (an integer is accepted).
Number = Annotated[float, Strict(), Field(allow_inf_nan=False)]
NonNegative = Annotated[Number, Field(ge=0.0)]
Positive = Annotated[Number, Field(gt=0.0)]
Probability = Annotated[Number, Field(ge=0.0, le=1.0)]
Gamma = Annotated[Number, Field(gt=0.0, le=1.0)]
Seconds = NonNegative
#: A count or an index (an integer >= 0; 3.0 reads as 3).
Count = Annotated[int, BeforeValidator(_integral), Strict(), Field(ge=0)]
Seed = Annotated[int, BeforeValidator(_integral), Strict(), Field(ge=0, le=UINT64_MAX)]
Bool = Annotated[bool, Strict()]
Text = Annotated[str, Strict()]
#: A scenario or waypoint name (a PPDDL name).
Name = Annotated[str, Strict(), StringConstraints(pattern=NAME_PATTERN)]
#: A path, relative to the folder of the artifact that holds it.
RelPath = Annotated[str, Strict(), StringConstraints(min_length=1)]
Sha256 = Annotated[str, Strict(), StringConstraints(pattern=r"^[0-9a-f]{64}$")]
Vec3 = Tuple[Number, Number, Number]


class Section(BaseModel):
    """An object of an artifact: every key required, no other key allowed, frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class Artifact(Section):
    """An artifact document: ``format`` and ``version`` first (class attributes FORMAT, VERSION)."""

    FORMAT: ClassVar[str] = ""
    VERSION: ClassVar[int] = 1

    format: Text
    version: Count

    @model_validator(mode="before")
    @classmethod
    def _header(cls, data: Any) -> Any:
        # The header is its class's (read() has checked a file's); a non-finite number a writer
        # passes is null, as write() would write it (JSON read from a file has none).
        if isinstance(data, dict):
            data = _nulls({"format": cls.FORMAT, "version": cls.VERSION, **data})
        return data

    def document(self) -> dict:
        """The document as plain data (what :func:`write` writes and ``--json`` prints)."""
        return self.model_dump(mode="json", by_alias=True)


def _nulls(v: Any) -> Any:
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _nulls(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_nulls(x) for x in v]
    return v


# --- map.json ------------------------------------------------------------------------------------


class SensorModelDoc(Section):
    prob_hit: Annotated[Number, Field(gt=0.5, lt=1.0)]
    prob_miss: Annotated[Number, Field(gt=0.0, lt=0.5)]
    clamp_min: Annotated[Number, Field(gt=0.0, lt=1.0)]
    clamp_max: Annotated[Number, Field(gt=0.0, lt=1.0)]
    occupancy_threshold: Annotated[Number, Field(gt=0.0, lt=1.0)]

    @model_validator(mode="after")
    def _ordered(self) -> "SensorModelDoc":
        if not (self.clamp_min < self.occupancy_threshold < self.clamp_max):
            raise _Problem("occupancy_threshold", f"expected a number between clamp_min ({self.clamp_min:g}) and "
                                                  f"clamp_max ({self.clamp_max:g}), got {self.occupancy_threshold:g}")
        return self


class BoundsDoc(Section):
    min_m: Vec3
    max_m: Vec3

    @model_validator(mode="after")
    def _ordered(self) -> "BoundsDoc":
        if not all(a < b for a, b in zip(self.min_m, self.max_m)):
            raise _Problem("max_m", f"expected a point above min_m {list(self.min_m)} on every axis, got {list(self.max_m)}")
        return self


class SurveyDoc(Section):
    pings: Count
    rays: Count


class QualityDoc(Section):
    precision: Optional[Probability]
    recall: Optional[Probability]


class VoxelsDoc(Section):
    occupied: Count
    free: Count


class MapTimings(Section):
    scene_s: Seconds
    survey_s: Seconds
    insert_s: Seconds
    quality_s: Seconds
    save_s: Seconds
    total_s: Seconds


class MapFile(Artifact):
    """``map.json`` beside a ``.bt``/``.ot`` map: how the map was made, and the settings a loaded
    map is configured with (OctoMap's files keep neither the sensor model nor the bounds)."""

    FORMAT: ClassVar[str] = "riskplan.map"

    scenario: Name
    map: RelPath
    resolution_m: Positive
    sensor_model: SensorModelDoc
    bounds: BoundsDoc
    seed: Seed
    survey: SurveyDoc
    quality: QualityDoc
    voxels: VoxelsDoc
    timings: MapTimings


# --- model.json ----------------------------------------------------------------------------------


class ModelOptionsDoc(Section):
    collision: Literal["recovery", "dead_end"]
    recovery_cost_s: Optional[NonNegative]
    inspection_success_probability: Annotated[Number, Field(gt=0.0, le=1.0)]
    cost_unit_s: Positive

    @model_validator(mode="after")
    def _recovery(self) -> "ModelOptionsDoc":
        if (self.collision == "dead_end") != (self.recovery_cost_s is None):
            raise _Problem("recovery_cost_s", "expected null with collision 'dead_end' and a number >= 0 with 'recovery', "
                                              f"got {_describe(self.recovery_cost_s)}")
        return self


class ModelTimings(Section):
    map_s: Seconds
    roadmap_s: Seconds
    model_s: Seconds
    total_s: Seconds


class ModelFile(Artifact):
    """``model.json`` in a ``riskplan model`` folder: its files, the map it was built on, the model
    options (the cost unit among them) and the build's figures."""

    FORMAT: ClassVar[str] = "riskplan.model"

    scenario: Name
    domain: RelPath
    problem: RelPath
    roadmap: RelPath
    map: Optional[RelPath]
    options: ModelOptionsDoc
    waypoints: Count
    critical_waypoints: Count
    automatic_critical_waypoints: Count
    edges: Count
    actions: Count
    warnings: List[Text]
    timings: ModelTimings


# --- candidates.json -----------------------------------------------------------------------------


class FileRef(Section):
    path: RelPath
    sha256: Sha256


class SweepSettings(Section):
    gammas: Optional[List[Gamma]]
    samples: Optional[Annotated[Count, Field(ge=1)]]
    gamma_range: Optional[Tuple[Gamma, Gamma]]
    seed: Optional[Seed]
    dead_ends: Literal["penalty", "maxprob"]
    dead_end_penalty: NonNegative
    method: Literal["auto", "explicit", "search"]
    epsilon: Positive
    costs: Literal["file", "unit"]
    state_limit: Annotated[Count, Field(ge=1)]
    time_limit_s: Seconds

    @model_validator(mode="after")
    def _one_source(self) -> "SweepSettings":
        if self.gammas is not None:
            if self.samples is not None or self.gamma_range is not None or self.seed is not None:
                raise _Problem("samples", "expected null with an explicit list of gammas (samples, gamma_range and "
                                          "seed are for sampled gammas)")
            if not self.gammas:
                raise _Problem("gammas", "expected at least one gamma, got an empty list")
        elif self.samples is None or self.gamma_range is None or self.seed is None:
            raise _Problem("samples", "expected either gammas, or samples with gamma_range and seed")
        elif not self.gamma_range[0] < self.gamma_range[1]:
            raise _Problem("gamma_range", f"expected [lo, hi] with lo < hi, got {list(self.gamma_range)}")
        return self


class PredictedDoc(Section):
    """A candidate's exact cost distribution (``riskplan.planning.PredictedCost``), in cost units."""

    values: List[Number]
    probabilities: List[Probability]
    failure_probability: Probability
    failure_values: List[Number]
    failure_probabilities: List[Probability]
    tail_mass: Probability

    @model_validator(mode="after")
    def _consistent(self) -> "PredictedDoc":
        for v, p in (("values", "probabilities"), ("failure_values", "failure_probabilities")):
            values, probs = getattr(self, v), getattr(self, p)
            if len(probs) != len(values):
                raise _Problem(p, f"expected {len(values)} probabilities (one per entry of {v}), got {len(probs)}")
            if any(b <= a for a, b in zip(values, values[1:])):
                raise _Problem(v, "expected distinct values in ascending order")
        if abs(sum(self.failure_probabilities) - self.failure_probability) > 1e-6:
            raise _Problem("failure_probability", f"expected the sum of failure_probabilities "
                                                  f"({sum(self.failure_probabilities):.9g}), got {self.failure_probability:.9g}")
        total = sum(self.probabilities) + self.failure_probability + self.tail_mass
        if abs(total - 1.0) > 1e-6:
            raise _Problem("tail_mass", f"expected probabilities, failure_probability and tail_mass to sum to 1, "
                                        f"they sum to {total:.9g}")
        return self


class CandidateDoc(Section):
    id: Annotated[str, Strict(), StringConstraints(min_length=1)]
    gammas: Annotated[List[Gamma], Field(min_length=1)]
    actions: List[Text]
    schema_: Text = Field(alias="schema")
    expected_cost: Optional[Number]
    cost_variance: Optional[Number]
    goal_probability: Probability
    certainty_equivalents: List[Optional[Number]]
    policy_states: Count
    predicted: Optional[PredictedDoc]

    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)

    @model_validator(mode="after")
    def _consistent(self) -> "CandidateDoc":
        if len(self.certainty_equivalents) != len(self.gammas):
            raise _Problem("certainty_equivalents", f"expected {len(self.gammas)} values (one per gamma), got "
                                                    f"{len(self.certainty_equivalents)}")
        if self.schema_ != " -> ".join(self.actions):
            raise _Problem("schema", "expected the actions joined by ' -> '")
        return self


class SweepTimings(Section):
    parse_s: Seconds
    ground_s: Seconds
    solve_s: Seconds


class CandidatesFile(Artifact):
    """``candidates.json``: the candidate plans of a gamma sweep, with the model files they came
    from (and their SHA-256, so that a model rebuilt since is noticed), the sweep's settings and
    the cost unit."""

    FORMAT: ClassVar[str] = "riskplan.candidates"
    #: Version 2 added each candidate's ``predicted`` cost distribution (null when read from version 1).
    VERSION: ClassVar[int] = 2

    files: Annotated[List[FileRef], Field(min_length=1)]
    model: Optional[RelPath]
    domain_name: Text
    problem_name: Text
    cost_unit_s: Optional[Positive]
    settings: SweepSettings
    gammas: Annotated[List[Gamma], Field(min_length=1)]
    infeasible_gammas: List[Gamma]
    candidates: List[CandidateDoc]
    warnings: List[Text]
    plot: Optional[RelPath]
    timings: SweepTimings

    @model_validator(mode="before")
    @classmethod
    def _version_1(cls, data: Any) -> Any:
        # Version 1 had no predicted distributions: its candidates read with predicted null.
        if isinstance(data, dict) and _integral(data.get("version")) == 1 and isinstance(data.get("candidates"), list):
            data = {**data, "candidates": [{"predicted": None, **c} if isinstance(c, dict) else c
                                           for c in data["candidates"]]}
        return data

    @model_validator(mode="after")
    def _unique_ids(self) -> "CandidatesFile":
        seen = set()
        for i, c in enumerate(self.candidates):
            if c.id in seen:
                raise _Problem(f"candidates[{i}].id", f"the id {c.id!r} is used by another candidate too")
            seen.add(c.id)
        return self


# --- refine.json ---------------------------------------------------------------------------------


class RefineOptionsDoc(Section):
    planner: Text
    vehicle_radius_m: Positive
    margin_m: NonNegative
    unknown_space: Text
    time_limit_s: Positive
    max_iterations: Annotated[Count, Field(ge=1)]
    seed: Seed
    corner_radius_m: NonNegative
    sample_rate_hz: Positive


class ActionReportDoc(Section):
    name: Text
    kind: Text
    method: Text
    ok: Bool
    reason: Optional[Text]
    path_length_m: Optional[NonNegative]
    straight_length_m: Optional[NonNegative]
    vertices: Count
    planning_s: Seconds
    hit_time_limit: Bool


class PlanDoc(Section):
    id: Annotated[str, Strict(), StringConstraints(min_length=1)]
    gamma_range: Tuple[Gamma, Gamma]
    actions: List[Text]
    ok: Bool
    low_level_length_m: Optional[NonNegative]
    duration_s: Optional[NonNegative]
    min_clearance_m: Optional[NonNegative]
    trajectory: Optional[RelPath]
    failed_action: Optional[Count]
    reason: Optional[Text]
    refine_s: Seconds
    blends_reduced: Count
    action_reports: List[ActionReportDoc]

    @model_validator(mode="after")
    def _outcome(self) -> "PlanDoc":
        if self.ok and (self.trajectory is None or self.low_level_length_m is None or self.duration_s is None):
            raise _Problem("trajectory", "expected the trajectory, low_level_length_m and duration_s of a refined plan "
                                         "(ok: true), got null")
        if not self.ok and (self.failed_action is None or self.reason is None):
            raise _Problem("failed_action", "expected the failed action's index and the reason of a plan not refined "
                                            "(ok: false), got null")
        if self.failed_action is not None and self.failed_action >= len(self.actions):
            raise _Problem("failed_action", f"expected an index into the {len(self.actions)} actions, got {self.failed_action}")
        return self


class RefineTimings(Section):
    map_s: Seconds
    model_s: Seconds
    sweep_s: Seconds
    setup_s: Seconds
    refine_s: Seconds
    total_s: Seconds


class RefineFile(Artifact):
    """``refine.json``: each candidate of a candidates file refined into a trajectory (or the
    action that could not be, and why)."""

    FORMAT: ClassVar[str] = "riskplan.refine"

    scenario: Name
    candidates: RelPath
    model: RelPath
    map: RelPath
    options: RefineOptionsDoc
    plans: List[PlanDoc]
    timings: RefineTimings


# --- routes.json ---------------------------------------------------------------------------------


class RouteDoc(PlanDoc):
    """A hand-written route refined: refine.json's plan entry (no gamma gave it: ``gamma_range``
    is null) with the route's name, note and source, the SHA-256 of its trajectory file, its
    numbers of legs and waypoints, and which of its actions are inspections."""

    gamma_range: None
    name: Text
    note: Text
    source: Literal["route"]
    trajectory_sha256: Optional[Sha256]
    legs: Count
    waypoints: Count
    inspections: List[Count]

    @model_validator(mode="after")
    def _route(self) -> "RouteDoc":
        if (self.trajectory is None) != (self.trajectory_sha256 is None):
            raise _Problem("trajectory_sha256", "expected a digest with a trajectory and null without one, got "
                                                f"{_describe(self.trajectory_sha256)}")
        for i, k in enumerate(self.inspections):
            if k >= len(self.actions):
                raise _Problem(f"inspections[{i}]", f"expected an index into the {len(self.actions)} actions, got {k}")
        if list(self.inspections) != sorted(set(self.inspections)):
            raise _Problem("inspections", "expected increasing action indices, each once")
        return self


class RoutesTimings(Section):
    map_s: Seconds
    setup_s: Seconds
    refine_s: Seconds
    total_s: Seconds


class RoutesFile(Artifact):
    """``routes.json``: each route of the scenario's ``routes`` refined into a trajectory on the
    candidates' map (or the action that could not be, and why)."""

    FORMAT: ClassVar[str] = "riskplan.routes"

    scenario: Name
    map: RelPath
    options: RefineOptionsDoc
    routes: List[RouteDoc]
    timings: RoutesTimings

    @model_validator(mode="after")
    def _unique_ids(self) -> "RoutesFile":
        seen = set()
        for i, r in enumerate(self.routes):
            if r.id.lower() in seen:
                raise _Problem(f"routes[{i}].id", f"the id {r.id!r} is used by another route too")
            seen.add(r.id.lower())
        return self


#: Every artifact class by its format name.
FORMATS = {c.FORMAT: c for c in (MapFile, ModelFile, CandidatesFile, RefineFile, RoutesFile)}


# --- errors --------------------------------------------------------------------------------------


class _Problem(ValueError):
    """Raised by a validator: the key (relative to its object) and the reason."""

    def __init__(self, key: str, reason: str):
        super().__init__(reason)
        self.key = key
        self.reason = reason


def error(file: PathLike, key: str, reason: str, line: int = 0, column: int = 0) -> "_core.mapping.ArtifactError":
    """A ``riskplan._core.mapping.ArtifactError`` (the C++ readers' error, a ValueError) with the same
    attributes: ``file``, ``key`` (the key path, "" for the document), ``line`` and ``column`` (of a
    syntax error, else 0) and ``reason``. The message reads ``FILE[:LINE:COLUMN]: [KEY: ]REASON``."""
    f = os.fsdecode(os.fspath(file))
    where = shorten(f) + (f":{line}:{column}" if line else "")
    e = _core.mapping.ArtifactError(f"{where}: {shorten(key)}: {reason}" if key else f"{where}: {reason}")
    e.file, e.key, e.line, e.column, e.reason = f, key, line, column, reason
    return e


def _describe(v: Any) -> str:
    """A value as the C++ readers show it: JSON, strings cut at 40 characters, lists and objects
    by kind."""
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "an empty list" if not v else "a list"
    if isinstance(v, dict):
        return "an empty object" if not v else "an object"
    if isinstance(v, str):
        return json.dumps(v if len(v) <= 40 else v[:37] + "...")
    return json.dumps(v)




_EXPECTED = {
    "float_type": "a number", "float_parsing": "a number", "finite_number": "a finite number",
    "int_type": "an integer", "int_from_float": "an integer", "int_parsing": "an integer",
    "string_type": "a string", "bool_type": "true or false", "list_type": "a list", "tuple_type": "a list",
    "model_type": "an object", "dict_type": "an object", "model_attributes_type": "an object",
}


def _reason(err: dict, value: Any) -> str:
    """What pydantic's error ``err`` says, in the words of the C++ readers."""
    kind, ctx = err["type"], err.get("ctx") or {}
    got = _describe(value)
    if kind in _EXPECTED:
        return f"expected {_EXPECTED[kind]}, got {got}"
    bounds = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<", "less_than_equal": "<="}
    if kind in bounds:
        limit = next(iter(ctx.values()))
        what = "a number" if isinstance(limit, float) else "an integer"  # the field's type, not the value's
        return f"expected {what} {bounds[kind]} {limit:g}, got {got}"
    if kind == "literal_error":
        return f"expected {ctx.get('expected', 'a known value')}, got {got}"
    if kind == "string_pattern_mismatch":
        what = {NAME_PATTERN: "a name (a letter, then letters, digits, '_' or '-')",
                r"^[0-9a-f]{64}$": "a SHA-256 digest (64 lower-case hex digits)"}.get(ctx.get("pattern"), "a valid string")
        return f"expected {what}, got {got}"
    if kind == "string_too_short":
        return f"expected a non-empty string, got {got}"
    if kind in ("too_short", "too_long"):
        n = len(value) if isinstance(value, (list, tuple)) else 0
        if "max_length" in ctx and ctx.get("min_length", ctx["max_length"]) == ctx["max_length"]:
            return f"expected a list of {ctx['max_length']} values, got {n}"
        if kind == "too_short":
            return f"expected at least {ctx['min_length']} values, got {n}"
        return f"expected at most {ctx['max_length']} values, got {n}"
    return err["msg"]


def _translate(exc: ValidationError, data: Any, file: str) -> "_core.mapping.ArtifactError":
    errors = exc.errors(include_url=False)
    err = errors[0]
    if err["type"] == "missing":  # an unknown key beats a missing one in the same object (a typo)
        for e in errors:
            if e["type"] == "extra_forbidden" and tuple(e["loc"][:-1]) == tuple(err["loc"][:-1]):
                err = e
                break
    loc = tuple("schema" if p == "schema_" else p for p in err["loc"])
    problem = (err.get("ctx") or {}).get("error")
    if isinstance(problem, _Problem):
        key = key_str(loc)
        return error(file, f"{key}.{problem.key}" if key else problem.key, problem.reason)
    if err["type"] == "missing" and isinstance(loc[-1], int):  # a fixed-length list (a point) one value short
        n = 1 + max(e["loc"][-1] for e in errors if e["type"] == "missing" and tuple(e["loc"][:-1]) == tuple(err["loc"][:-1]))
        value = value_at(data, loc[:-1])
        return error(file, key_str(loc[:-1]), f"expected a list of {n} values, got {len(value) if isinstance(value, list) else 0}")
    if err["type"] == "missing":
        return error(file, key_str(loc[:-1]), f"missing key '{loc[-1]}'")
    if err["type"] == "extra_forbidden":
        return error(file, key_str(loc[:-1]), f"unknown key '{shorten(str(loc[-1]))}'")
    return error(file, key_str(loc), _reason(err, value_at(data, loc)))


# --- reading and writing -------------------------------------------------------------------------


#: Objects and lists nest at most this deep in an artifact (docs/formats.md; as the C++ readers).
MAX_DEPTH = 16


def _too_deep(v: Any, key: str, level: int) -> Optional[str]:
    """The key path of the first object or list nested deeper than MAX_DEPTH, or None."""
    if isinstance(v, dict):
        items = [(f"{key}.{k}" if key else str(k), x) for k, x in v.items()]
    elif isinstance(v, list):
        items = [(f"{key}[{i}]", x) for i, x in enumerate(v)]
    else:
        return None
    if level > MAX_DEPTH:
        return key
    for k, x in items:
        found = _too_deep(x, k, level + 1)
        if found is not None:
            return found
    return None


def read(path: PathLike, cls: Type[A]) -> A:
    """The artifact of class ``cls`` in ``path``.

    Raises
    ------
    riskplan._core.mapping.ArtifactError
        (a ValueError) for a file that is not valid JSON (naming the line and column), not an
        object, of another format, of a version newer than ``cls.VERSION``, or with a missing,
        unknown, null or wrongly typed key (naming the key path).
    OSError
        When the file cannot be read.
    """
    p = os.fspath(path)
    try:
        data = read_json(p)
    except JsonFileError as e:
        raise error(p, "", e.reason, e.line, e.column) from None
    fmt = cls.FORMAT
    deep = _too_deep(data, "", 1)
    if deep is not None:
        raise error(p, deep, f"nested deeper than {MAX_DEPTH} levels (riskplan artifacts nest a few levels)")
    if not isinstance(data, dict):
        raise error(p, "", f"expected an object (a {fmt} document), got {_describe(data)}")
    if "format" not in data:
        raise error(p, "", f"no 'format' key: not a {fmt} document")
    name = data["format"]
    if not isinstance(name, str):
        raise error(p, "format", f"expected a string, got {_describe(name)}")
    if name != fmt:
        raise error(p, "", f"format '{name if len(name) <= 40 else name[:37] + '...'}' is not '{fmt}'")
    if "version" not in data:
        raise error(p, "", "missing key 'version'")
    version = _integral(data["version"])
    if not isinstance(version, int) or isinstance(version, bool) or version < 1:
        raise error(p, "version", f"expected an integer >= 1, got {_describe(data['version'])}")
    if version > cls.VERSION:
        raise error(p, "", f"version {version} is newer than the {cls.VERSION} this riskplan reads")
    try:
        return cls.model_validate(data)
    except ValidationError as e:
        raise _translate(e, data, p) from None


def write(path: PathLike, doc: "Artifact") -> None:
    """Write the artifact ``doc`` to ``path`` as strict JSON, atomically."""
    write_json(path, doc.document())


# --- paths ---------------------------------------------------------------------------------------


def relative_path(target: PathLike, folder: PathLike) -> str:
    """``target`` relative to ``folder`` (how artifacts store paths), with '/' separators."""
    rel = os.path.relpath(os.path.abspath(os.fspath(target)), os.path.abspath(os.fspath(folder)))
    return rel.replace(os.sep, "/")


def resolve(artifact: PathLike, rel: str) -> str:
    """A path stored in the artifact file ``artifact``, resolved against that file's folder."""
    return os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(os.fspath(artifact))), rel))


def sha256(path: PathLike) -> str:
    """The SHA-256 of a file's bytes, in hex."""
    h = hashlib.sha256()
    with open(os.fspath(path), "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def model_json_beside(files) -> Optional[str]:
    """The model.json of the riskplan model folder that holds the PPDDL ``files`` (beside the
    last one), when it names exactly these files, in either order, as its domain and problem;
    else None."""
    paths = [os.path.abspath(os.fspath(f)) for f in files]
    candidate = os.path.join(os.path.dirname(paths[-1]), "model.json")
    if not os.path.exists(candidate):
        return None
    try:
        doc = read(candidate, ModelFile)
    except (ValueError, OSError):
        return None
    named = [resolve(candidate, doc.domain), resolve(candidate, doc.problem)]
    if len(paths) != 2 or not all(os.path.exists(n) for n in named):
        return None
    same = any(all(os.path.samefile(a, n) for a, n in zip(order, named)) for order in (paths, paths[::-1]))
    return candidate if same else None


def candidates_file(problem, result, folder: PathLike, plot: Optional[PathLike] = None) -> CandidatesFile:
    """The candidates.json document of a sweep (``riskplan.planning.Sweep``) of ``problem``
    (``riskplan.planning.Problem``), with its paths relative to ``folder`` (where it is written;
    the working directory for ``--json`` without ``--out``)."""
    model = model_json_beside(problem.files)
    return CandidatesFile(
        files=[{"path": relative_path(f, folder), "sha256": sha256(f)} for f in problem.files],
        model=None if model is None else relative_path(model, folder),
        domain_name=problem.domain_name, problem_name=problem.problem_name, cost_unit_s=result.cost_unit_s,
        settings=result.settings, gammas=list(result.gammas), infeasible_gammas=list(result.infeasible_gammas),
        candidates=[c.to_dict() for c in result.candidates], warnings=list(problem.warnings),
        plot=None if plot is None else relative_path(plot, folder), timings=dict(result.timings))


def map_json_path(map_path: PathLike) -> str:
    """Where the ``map.json`` of a map file is: beside it, named as the map with ``.json`` for its
    extension (``out/map.ot`` -> ``out/map.json``)."""
    root, _ = os.path.splitext(os.fspath(map_path))
    return root + ".json"
