"""Scenario files: the YAML description of a mission, loaded into typed, frozen dataclasses.

A scenario holds everything the pipeline needs (DESIGN §1, §4): the ``scene`` (structures built
from primitives, the seafloor), the ``mission`` (start pose, goal, inspection targets), the
``sonar`` and its survey path, the occupancy ``map`` settings, the ``roadmap`` settings, the
``vehicle``, the ``environment`` of the Monte Carlo runs, the gamma ``sweep`` and the
``assessment`` of the candidate plans. ``scenarios/README.md`` documents every key, its unit and
its default; :func:`schema_reference` prints the same table from the code.

Validation is strict: unknown keys, wrong types, values out of range, missing required keys,
bad names and references between sections are all errors, raised as one :class:`ScenarioError`
whose message names the file, the line, the key path, the bad value and what was expected::

    scenarios/bad.yaml:12:9: scene.objects[3].dimensions.radius: expected a number > 0, got -1

Units: lengths in metres and angles in radians unless the key's suffix says otherwise
(``_deg``, ``_s``, ``_hz``, ``_mps``, ``_kg`` ...). The world frame has z up; the sea surface is
z = 0 and the seafloor is ``scene.seafloor_z``.

>>> from riskplan import scenario
>>> s = scenario.load("scenarios/tank_field.yaml")            # doctest: +SKIP
>>> [t.name for t in s.mission.targets]                          # doctest: +SKIP
>>> prims = scenario.scene_spec(s)                               # world-frame primitives
"""

from __future__ import annotations

import abc
import dataclasses
import difflib
import functools
import math
import os
import re
import struct
import tempfile
from dataclasses import MISSING, dataclass, field
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import yaml

__all__ = [
    "ScenarioError",
    "Scenario",
    "Pose",
    "Scene",
    "SceneObject",
    "Part",
    "Cylinder",
    "Box",
    "Sphere",
    "Capsule",
    "Mesh",
    "Mission",
    "Target",
    "HelixPattern",
    "StationPattern",
    "Waypoint",
    "SonarConfig",
    "SonarMount",
    "LawnmowerSurvey",
    "PolylineSurvey",
    "ApproachSurvey",
    "MapConfig",
    "RoadmapConfig",
    "Collision",
    "VehicleConfig",
    "Thrusters",
    "EnvironmentConfig",
    "Current",
    "Perturbation",
    "Navigation",
    "SweepConfig",
    "AssessmentConfig",
    "LexicographicSelection",
    "WeightedSelection",
    "MinSelection",
    "Primitive",
    "SCHEMA_VERSION",
    "METRICS",
    "load",
    "loads",
    "from_dict",
    "dump",
    "dumps",
    "scene_spec",
    "build_scene",
    "clearance",
    "object_bounding_circles",
    "schema_reference",
]

#: The schema version this module reads and writes (the file's ``schema_version`` key).
SCHEMA_VERSION = 1

Vec3 = Tuple[float, float, float]


# ---------------------------------------------------------------------------------------------
# Errors
# ---------------------------------------------------------------------------------------------


class ScenarioError(ValueError):
    """A scenario file (or dictionary) that does not follow the schema.

    Attributes
    ----------
    path : str or None
        The scenario file (``"<string>"`` or ``"<dict>"`` when not read from a file).
    key : str
        The key path of the offending value, e.g. ``scene.objects[3].dimensions.radius``
        (empty for the document itself).
    line, column : int or None
        1-based position in the file where the YAML parser knows it.
    value : object
        The offending value (the key itself for unknown keys, None for missing keys).
    expected : str
        What the schema expected there.
    """

    def __init__(self, message: str, *, path: Optional[str] = None, key: str = "",
                 line: Optional[int] = None, column: Optional[int] = None,
                 value: Any = None, expected: str = ""):
        super().__init__(message)
        self.path = path
        self.key = key
        self.line = line
        self.column = column
        self.value = value
        self.expected = expected


def _key_str(path: Sequence[Union[str, int]]) -> str:
    out = ""
    for p in path:
        if isinstance(p, int):
            out += f"[{p}]"
        else:
            out += ("." if out else "") + str(p)
    return out


def _show(v: Any) -> str:
    if isinstance(v, str):
        s = repr(v)
    elif isinstance(v, bool):
        s = "true" if v else "false"
    elif v is None:
        s = "null"
    elif isinstance(v, float):
        s = repr(v)
    elif isinstance(v, (dict, list, tuple)):
        s = yaml.safe_dump(_plain_value(v), default_flow_style=True, width=10_000).strip()
    else:
        s = repr(v)
    return s if len(s) <= 80 else s[:77] + "..."


def _plain_value(v: Any) -> Any:
    if isinstance(v, (list, tuple)):
        return [_plain_value(x) for x in v]
    if isinstance(v, dict):
        return {str(k): _plain_value(x) for k, x in v.items()}
    if isinstance(v, (str, int, float, bool)) or v is None:
        return v
    return str(v)


class _Ctx:
    """Where the data came from: file name, YAML marks of each key path, folder for meshes."""

    def __init__(self, source: Optional[str], marks: Optional[Dict[tuple, Any]] = None,
                 base_dir: Optional[str] = None):
        self.source = source
        self.marks = marks or {}
        self.base_dir = base_dir if base_dir is not None else os.getcwd()

    def position(self, path: tuple) -> Tuple[Optional[int], Optional[int]]:
        p = tuple(path)
        while True:
            m = self.marks.get(p)
            if m is not None:
                return m.line + 1, m.column + 1
            if not p:
                return None, None
            p = p[:-1]

    def _raise(self, path: tuple, problem: str, value: Any, expected: str, at: Optional[tuple] = None):
        key = _key_str(path)
        line, col = self.position(at if at is not None else path)
        where = self.source or "<scenario>"
        if line is not None:
            where += f":{line}:{col}"
        raise ScenarioError(f"{where}: {key or '(document)'}: {problem}", path=self.source, key=key,
                            line=line, column=col, value=value, expected=expected)

    def fail(self, path: tuple, value: Any, expected: str, hint: str = "") -> None:
        problem = f"expected {expected}, got {_show(value)}"
        if hint:
            problem += f" ({hint})"
        self._raise(path, problem, value, expected)

    def missing(self, path: tuple, expected: str) -> None:
        self._raise(path, f"missing required key (expected {expected})", None, expected, at=path[:-1])

    def unknown(self, path: tuple, allowed: Sequence[str]) -> None:
        name = path[-1]
        close = difflib.get_close_matches(str(name), list(allowed), n=1)
        expected = "one of the keys " + ", ".join(allowed)
        problem = f"unknown key {_show(name)}; expected {expected}"
        if close:
            problem += f" (did you mean {close[0]!r}?)"
        self._raise(path, problem, name, expected)


# ---------------------------------------------------------------------------------------------
# Value specifications: each parses one YAML value, checks it and says what it expects
# ---------------------------------------------------------------------------------------------


class _Spec(abc.ABC):
    @abc.abstractmethod
    def expected(self) -> str:
        """What the value must be, for error messages."""

    @abc.abstractmethod
    def parse(self, v: Any, path: tuple, ctx: _Ctx) -> Any:
        """The checked value; raises ScenarioError naming the key path otherwise."""


class _Number(_Spec):
    def __init__(self, lo: Optional[float] = None, hi: Optional[float] = None, *,
                 lo_open: bool = False, hi_open: bool = False, integer: bool = False):
        self.lo, self.hi, self.lo_open, self.hi_open, self.integer = lo, hi, lo_open, hi_open, integer

    def expected(self) -> str:
        what = "an integer" if self.integer else "a number"
        lo, hi = self.lo, self.hi
        f = lambda x: f"{x:g}"  # noqa: E731
        if lo is not None and hi is not None:
            return f"{what} in {'(' if self.lo_open else '['}{f(lo)}, {f(hi)}{')' if self.hi_open else ']'}"
        if lo is not None:
            return f"{what} {'>' if self.lo_open else '>='} {f(lo)}"
        if hi is not None:
            return f"{what} {'<' if self.hi_open else '<='} {f(hi)}"
        return what

    def parse(self, v, path, ctx):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            hint = ""
            if isinstance(v, str) and re.fullmatch(r"[-+]?\d+(\.\d*)?[eE][-+]?\d+", v.strip()):
                hint = "YAML 1.1 reads exponent numbers without a dot as strings: write e.g. 1.0e-3"
            ctx.fail(path, v, self.expected(), hint)
        if self.integer:
            if not isinstance(v, int):
                ctx.fail(path, v, self.expected())
        elif not math.isfinite(v):
            ctx.fail(path, v, self.expected() + " (finite)")
        x = v if self.integer else float(v)
        if self.lo is not None and (x < self.lo or (self.lo_open and x == self.lo)):
            ctx.fail(path, v, self.expected())
        if self.hi is not None and (x > self.hi or (self.hi_open and x == self.hi)):
            ctx.fail(path, v, self.expected())
        return x


class _Bool(_Spec):
    def expected(self):
        return "true or false"

    def parse(self, v, path, ctx):
        if not isinstance(v, bool):
            ctx.fail(path, v, self.expected())
        return v


_NAME_RE = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*\Z")


class _Str(_Spec):
    def __init__(self, choices: Optional[Sequence[str]] = None, *, name: bool = False,
                 nonempty: bool = False):
        self.choices, self.name, self.nonempty = choices, name, nonempty

    def expected(self):
        if self.choices:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        if self.name:
            return "a name of letters, digits, '_' and '-' starting with a letter"
        return "a non-empty string" if self.nonempty else "a string"

    def parse(self, v, path, ctx):
        if not isinstance(v, str):
            ctx.fail(path, v, self.expected())
        if self.choices and v not in self.choices:
            ctx.fail(path, v, self.expected())
        if self.name and not _NAME_RE.match(v):
            ctx.fail(path, v, self.expected())
        if self.nonempty and not v.strip():
            ctx.fail(path, v, self.expected())
        return v


class _Optional(_Spec):
    def __init__(self, inner: _Spec):
        self.inner = inner

    def expected(self):
        return self.inner.expected() + " or null"

    def parse(self, v, path, ctx):
        return None if v is None else self.inner.parse(v, path, ctx)


class _Vec(_Spec):
    def __init__(self, n: int, elem: Optional[_Spec] = None, what: str = ""):
        self.n, self.elem, self.what = n, elem or _Number(), what

    def expected(self):
        e = self.elem.expected()
        e = e[2:] if e.startswith("a ") else e[3:] if e.startswith("an ") else e
        s = f"a list of {self.n} numbers" if e == "number" else f"a list of {self.n} values, each {self.elem.expected()}"
        return s + (f" {self.what}" if self.what else "")

    def parse(self, v, path, ctx):
        if not isinstance(v, list) or len(v) != self.n:
            ctx.fail(path, v, self.expected())
        return tuple(self.elem.parse(x, path + (i,), ctx) for i, x in enumerate(v))


class _List(_Spec):
    def __init__(self, elem: _Spec, *, min_len: int = 0, max_len: Optional[int] = None,
                 unique: bool = False):
        self.elem, self.min_len, self.max_len, self.unique = elem, min_len, max_len, unique

    def expected(self):
        n = ""
        if self.min_len and self.max_len:
            n = f" of {self.min_len} to {self.max_len}"
        elif self.min_len:
            n = f" of at least {self.min_len}"
        return f"a list{n} (each {self.elem.expected()})"

    def parse(self, v, path, ctx):
        if not isinstance(v, list):
            ctx.fail(path, v, self.expected())
        if len(v) < self.min_len or (self.max_len is not None and len(v) > self.max_len):
            ctx.fail(path, v, self.expected())
        out = tuple(self.elem.parse(x, path + (i,), ctx) for i, x in enumerate(v))
        if self.unique:
            seen = set()
            for i, x in enumerate(out):
                if x in seen:
                    ctx.fail(path + (i,), v[i], "a value not listed before (no duplicates)")
                seen.add(x)
        return out


class _Map(_Spec):
    """A mapping with keys from ``keys`` to values of ``value``; kept as a tuple of pairs."""

    def __init__(self, keys: _Str, value: _Spec, *, min_len: int = 0):
        self.keys, self.value, self.min_len = keys, value, min_len

    def expected(self):
        n = f"at least {self.min_len} " if self.min_len else ""
        return f"a mapping of {n}keys ({self.keys.expected()}) to {self.value.expected()}"

    def parse(self, v, path, ctx):
        if not isinstance(v, dict) or len(v) < self.min_len:
            ctx.fail(path, v, self.expected())
        out = []
        for k, x in v.items():
            if not isinstance(k, str) or (self.keys.choices and k not in self.keys.choices):
                ctx.fail(path + (k,), k, self.keys.expected())
            out.append((k, self.value.parse(x, path + (k,), ctx)))
        return tuple(out)


class _Nested(_Spec):
    def __init__(self, cls: type):
        self.cls = cls

    def expected(self):
        return f"a mapping with keys {', '.join(_field_names(self.cls))}"

    def parse(self, v, path, ctx):
        return _parse_section(self.cls, v, path, ctx)


class _Tagged(_Spec):
    """A mapping whose ``tag`` key selects the dataclass that reads it."""

    def __init__(self, tag: str, variants: Dict[str, type]):
        self.tag, self.variants = tag, variants

    def expected(self):
        return f"a mapping with {self.tag!r} one of " + ", ".join(repr(k) for k in self.variants)

    def parse(self, v, path, ctx):
        if not isinstance(v, dict):
            ctx.fail(path, v, self.expected())
        if self.tag not in v:
            ctx.missing(path + (self.tag,), "one of " + ", ".join(repr(k) for k in self.variants))
        t = v[self.tag]
        if not isinstance(t, str) or t not in self.variants:
            ctx.fail(path + (self.tag,), t, "one of " + ", ".join(repr(k) for k in self.variants))
        return _parse_section(self.variants[t], v, path, ctx)


class _OneOrList(_Spec):
    """One value of ``inner``, or a non-empty list of them (kept as a tuple)."""

    def __init__(self, inner: _Spec):
        self.inner = inner

    def expected(self):
        return f"{self.inner.expected()}, or a non-empty list of such mappings"

    def parse(self, v, path, ctx):
        if isinstance(v, list):
            if not v:
                ctx.fail(path, v, self.expected())
            return tuple(self.inner.parse(x, path + (i,), ctx) for i, x in enumerate(v))
        return self.inner.parse(v, path, ctx)


class _Exact(_Spec):
    def __init__(self, value: int, why: str):
        self.value, self.why = value, why

    def expected(self):
        return f"{self.value} ({self.why})"

    def parse(self, v, path, ctx):
        if isinstance(v, bool) or v != self.value:
            ctx.fail(path, v, self.expected())
        return self.value


class _Forbidden(_Spec):
    def __init__(self, why: str):
        self.why = why

    def expected(self):
        return "no such key " + self.why

    def parse(self, v, path, ctx):
        ctx._raise(path, f"not allowed {self.why}", v, "no such key " + self.why)


def F(spec: Union[_Spec, Callable[[dict], _Spec]], default: Any = MISSING, doc: str = "", *,
      factory: Optional[Callable[[], Any]] = None, mapping: bool = False):
    """A schema field: its value spec (or a function of the fields read before it), default, doc."""
    md = {"spec": spec, "doc": doc, "mapping": mapping}
    if factory is not None:
        return field(default_factory=factory, metadata=md)
    if default is MISSING:
        return field(metadata=md)
    return field(default=default, metadata=md)


def _schema_fields(cls: type):
    return [f for f in dataclasses.fields(cls) if "spec" in f.metadata]


def _field_names(cls: type) -> List[str]:
    return [f.name for f in _schema_fields(cls)]


def _required(f) -> bool:
    return f.default is MISSING and f.default_factory is MISSING


def _parse_section(cls: type, v: Any, path: tuple, ctx: _Ctx):
    fields = _schema_fields(cls)
    names = [f.name for f in fields]
    if not isinstance(v, dict):
        ctx.fail(path, v, f"a mapping with keys {', '.join(names)}")
    for k in v:
        if not isinstance(k, str) or k not in names:
            ctx.unknown(path + (k,), names)
    kw: Dict[str, Any] = {}
    for f in fields:
        spec = f.metadata["spec"]
        if not isinstance(spec, _Spec):
            spec = spec(kw)
        if f.name in v:
            kw[f.name] = spec.parse(v[f.name], path + (f.name,), ctx)
        elif _required(f):
            ctx.missing(path + (f.name,), spec.expected())
        else:
            kw[f.name] = f.default_factory() if f.default_factory is not MISSING else f.default
    obj = cls(**kw)
    check = getattr(cls, "_check", None)
    if check is not None:
        check(obj, v, path, ctx)
    return obj


def _to_plain(obj: Any) -> Any:
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        own = getattr(obj, "_plain", None)
        if own is not None:
            return own()
        out = {}
        fields = _schema_fields(type(obj))
        order = getattr(type(obj), "_key_order", None)
        if order:
            fields.sort(key=lambda f: order.index(f.name) if f.name in order else len(order))
        for f in fields:
            val = getattr(obj, f.name)
            if val is None:
                continue
            if f.metadata.get("mapping"):
                out[f.name] = {k: _to_plain(x) for k, x in val}
            else:
                out[f.name] = _to_plain(val)
        return out
    if isinstance(obj, (tuple, list)):
        return [_to_plain(x) for x in obj]
    return obj


# ---------------------------------------------------------------------------------------------
# Scene
# ---------------------------------------------------------------------------------------------

_AXES = ("x", "y", "z")
_AXIS_VEC = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


@dataclass(frozen=True)
class Pose:
    """A position (m) and a yaw (rad, about +z); written ``[x, y, z, yaw]``."""

    x: float
    y: float
    z: float
    yaw: float = 0.0

    @property
    def position(self) -> Vec3:
        return (self.x, self.y, self.z)

    def compose(self, child: "Pose") -> "Pose":
        """The world pose of ``child`` given relative to this pose."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return Pose(self.x + c * child.x - s * child.y, self.y + s * child.x + c * child.y,
                    self.z + child.z, self.yaw + child.yaw)

    def apply(self, p: Sequence[float]) -> Vec3:
        """A point given in this pose's frame, in the parent frame."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return (self.x + c * p[0] - s * p[1], self.y + s * p[0] + c * p[1], self.z + p[2])

    def rotate(self, v: Sequence[float]) -> Vec3:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return (c * v[0] - s * v[1], s * v[0] + c * v[1], v[2])

    def _plain(self):
        return [self.x, self.y, self.z, self.yaw]


class _PoseSpec(_Spec):
    def expected(self):
        return "a pose [x, y, z, yaw] of 4 numbers (m, m, m, rad)"

    def parse(self, v, path, ctx):
        if not isinstance(v, list) or len(v) != 4:
            ctx.fail(path, v, self.expected())
        return Pose(*(_Number().parse(x, path + (i,), ctx) for i, x in enumerate(v)))


_POS = _Number()
_POSITIVE = _Number(0.0, lo_open=True)
_NONNEG = _Number(0.0)
_PROB = _Number(0.0, 1.0)
_POINT = _Vec(3, what="[x, y, z] (m)")


@dataclass(frozen=True)
class Cylinder:
    """A solid cylinder centred on its pose: ``radius``, ``height`` (m) along local ``axis``."""

    radius: float = F(_POSITIVE, doc="radius (m)")
    height: float = F(_POSITIVE, doc="length along the axis (m)")
    axis: str = F(_Str(_AXES), "z", "axis in the object's frame: x, y (horizontal) or z (vertical)")


@dataclass(frozen=True)
class Box:
    """A box centred on its pose with full edge lengths ``size`` = [lx, ly, lz] (m)."""

    size: Vec3 = F(_Vec(3, _POSITIVE, "[lx, ly, lz] (m)"), doc="full edge lengths along the local axes (m)")


@dataclass(frozen=True)
class Sphere:
    """A sphere centred on its pose."""

    radius: float = F(_POSITIVE, doc="radius (m)")


@dataclass(frozen=True)
class Capsule:
    """A capsule: the segment of ``length`` (m) along local ``axis`` through its pose, swept by a
    sphere of ``radius``; total extent along the axis is ``length + 2 radius``."""

    radius: float = F(_POSITIVE, doc="radius (m)")
    length: float = F(_NONNEG, doc="distance between the two hemisphere centres (m)")
    axis: str = F(_Str(_AXES), "z", "axis in the object's frame: x, y or z")


@dataclass(frozen=True)
class Mesh:
    """A triangle mesh from an OBJ or STL file (path relative to the scenario file's folder),
    scaled uniformly, then placed at its pose (as ``Scene::add_mesh`` does)."""

    path: str = F(_Str(nonempty=True), doc="OBJ or STL file, relative to the scenario file's folder")
    scale: float = F(_POSITIVE, 1.0, "uniform scale of the file's coordinates")

    def _check(self, raw, path, ctx):
        if not self.path.lower().endswith((".obj", ".stl")):
            ctx.fail(path + ("path",), self.path, "a file name ending in .obj or .stl")
        full = self.path if os.path.isabs(self.path) else os.path.join(ctx.base_dir, self.path)
        if not os.path.isfile(full):
            ctx.fail(path + ("path",), self.path, f"an existing mesh file (looked for {full})")
        try:
            _mesh_vertices(full)
        except (OSError, ValueError, struct.error) as e:
            ctx.fail(path + ("path",), self.path, f"a readable OBJ or STL mesh ({e})")


_DIMS: Dict[str, type] = {"cylinder": Cylinder, "box": Box, "sphere": Sphere, "capsule": Capsule, "mesh": Mesh}
KINDS = ("cylinder", "box", "sphere", "capsule", "mesh", "composite")
Dimensions = Union[Cylinder, Box, Sphere, Capsule, Mesh]


def _dims_spec(kw: dict) -> _Spec:
    if kw.get("kind") == "composite":
        return _Forbidden("for kind 'composite' (its geometry is its parts)")
    return _Optional(_Nested(_DIMS[kw["kind"]]))


def _parts_spec(kw: dict) -> _Spec:
    if kw.get("kind") != "composite":
        return _Forbidden(f"for kind {kw.get('kind')!r} (only a composite has parts)")
    return _Optional(_List(_Nested(Part), min_len=1))


def _check_geometry(obj, raw, path, ctx):
    if obj.kind == "composite":
        if obj.parts is None:
            ctx.missing(path + ("parts",), "a list of at least 1 part")
    elif obj.dimensions is None:
        ctx.missing(path + ("dimensions",), f"the dimensions of a {obj.kind}: {', '.join(_field_names(_DIMS[obj.kind]))}")


@dataclass(frozen=True)
class Part:
    """A child of a composite: a primitive (or composite) with a pose relative to its parent."""

    kind: str = F(_Str(KINDS), doc="cylinder, box, sphere, capsule, mesh or composite")
    pose: Pose = F(_PoseSpec(), Pose(0.0, 0.0, 0.0, 0.0), "pose relative to the parent [x, y, z, yaw]")
    name: Optional[str] = F(_Optional(_Str(name=True)), None, "label of the part (reports, debugging)")
    dimensions: Optional[Dimensions] = F(_dims_spec, None, "per kind, see below")
    parts: Optional[Tuple["Part", ...]] = F(_parts_spec, None, "children of a composite part")

    _check = _check_geometry
    _key_order = ("name", "kind", "pose", "dimensions", "parts")


@dataclass(frozen=True)
class SceneObject:
    """A named structure: one primitive, a mesh, or a composite of parts."""

    name: str = F(_Str(name=True), doc="unique name (case-insensitive), used by targets and reports")
    kind: str = F(_Str(KINDS), doc="cylinder, box, sphere, capsule, mesh or composite")
    pose: Pose = F(_PoseSpec(), doc="world pose [x, y, z, yaw] (m, rad)")
    inspectable: bool = F(_Bool(), False, "whether mission targets may inspect it")
    dimensions: Optional[Dimensions] = F(_dims_spec, None, "per kind (required unless composite)")
    parts: Optional[Tuple[Part, ...]] = F(_parts_spec, None, "children of a composite (required for it)")
    note: Optional[str] = F(_Optional(_Str()), None, "free text kept through load/dump (e.g. the chosen sizes)")

    _check = _check_geometry
    _key_order = ("name", "kind", "pose", "inspectable", "note", "dimensions", "parts")


@dataclass(frozen=True)
class Scene:
    """The true geometry: named objects and a flat seafloor."""

    objects: Tuple[SceneObject, ...] = F(_List(_Nested(SceneObject), min_len=1), doc="the structures")
    seafloor_z: float = F(_POS, doc="height of the flat seafloor (m, z up; e.g. -20)")

    def _check(self, raw, path, ctx):
        seen: Dict[str, int] = {}
        for i, o in enumerate(self.objects):
            k = o.name.lower()
            if k in seen:
                ctx.fail(path + ("objects", i, "name"), o.name,
                         f"a name not used before (scene.objects[{seen[k]}] is {self.objects[seen[k]].name!r})")
            seen[k] = i

    def object(self, name: str) -> SceneObject:
        for o in self.objects:
            if o.name.lower() == name.lower():
                return o
        raise KeyError(name)


# ---------------------------------------------------------------------------------------------
# Mission
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class HelixPattern:
    """A helical inspection (UUV Simulator's helical segment): ``points`` waypoints on
    x = cx + r cos(2 pi n u + a0), y = cy + r sin(2 pi n u + a0), z = cz + u dz, u in [0, 1]."""

    kind: str = F(_Str(("helix",)), doc="'helix'")
    center: Vec3 = F(_POINT, doc="centre of the first turn [x, y, z] (m)")
    radius: float = F(_POSITIVE, doc="helix radius (m)")
    turns: float = F(_POSITIVE, doc="number of turns n")
    dz: float = F(_POS, doc="rise over the whole helix (m, negative goes down)")
    points: int = F(_Number(2, integer=True), 50, "number of waypoints on the helix")
    speed_mps: float = F(_POSITIVE, 0.5, "nominal speed along the helix (m/s)")
    start_angle: float = F(_POS, 0.0, "angle a0 of the first point (rad)")

    def waypoints(self) -> List[Vec3]:
        """The ``points`` helix waypoints, evenly spaced in u."""
        out = []
        for i in range(self.points):
            u = i / (self.points - 1)
            a = 2.0 * math.pi * self.turns * u + self.start_angle
            out.append((self.center[0] + self.radius * math.cos(a),
                        self.center[1] + self.radius * math.sin(a), self.center[2] + u * self.dz))
        return out

    def length(self) -> float:
        """Arc length n sqrt((dz/n)^2 + (2 pi r)^2) (m)."""
        n = self.turns
        return n * math.sqrt((self.dz / n) ** 2 + (2.0 * math.pi * self.radius) ** 2)

    @property
    def position(self) -> Vec3:
        """Where the inspection starts (the first helix point)."""
        return self.waypoints()[0]


@dataclass(frozen=True)
class StationPattern:
    """An inspection from one station: the vehicle holds ``position`` facing the object for
    ``dwell_s`` seconds."""

    kind: str = F(_Str(("station",)), doc="'station'")
    position: Vec3 = F(_POINT, doc="station [x, y, z] (m)")
    dwell_s: float = F(_NONNEG, 10.0, "time spent at the station (s)")
    speed_mps: float = F(_POSITIVE, 0.3, "approach speed within the last metres (m/s)")

    def waypoints(self) -> List[Vec3]:
        return [self.position]


Pattern = Union[HelixPattern, StationPattern]


@dataclass(frozen=True)
class Target:
    """An inspection target: which object, how (``pattern``), and whether the mission needs it."""

    name: str = F(_Str(name=True), doc="waypoint name of the inspection (PPDDL object name)")
    object: str = F(_Str(name=True), doc="name of an inspectable scene object")
    pattern: Pattern = F(_Tagged("kind", {"helix": HelixPattern, "station": StationPattern}),
                         doc="the inspection pattern: helix or station")
    required: bool = F(_Bool(), True, "whether the goal needs this inspection (else it is optional)")


@dataclass(frozen=True)
class Mission:
    """Start pose, goal position, inspection targets."""

    start: Pose = F(_PoseSpec(), doc="vehicle start pose [x, y, z, yaw]")
    goal: Vec3 = F(_POINT, doc="where the vehicle must end [x, y, z] (m)")
    targets: Tuple[Target, ...] = F(_List(_Nested(Target), min_len=1), doc="inspection targets")


# ---------------------------------------------------------------------------------------------
# Sonar, map, roadmap
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SonarMount:
    """Where the sonar sits on the vehicle (body frame: x forward, z up)."""

    offset: Vec3 = F(_POINT, (0.2, 0.0, 0.0), "sonar position in the body frame (m)")
    pitch_deg: float = F(_Number(-90.0, 90.0), 10.0, "downward tilt of the fan's centre (deg, positive down)")


@dataclass(frozen=True)
class LawnmowerSurvey:
    """Back-and-forth legs along x over ``bounds``, ``spacing`` apart in y, once per depth."""

    kind: str = F(_Str(("lawnmower",)), doc="'lawnmower'")
    bounds: Tuple[float, float, float, float] = F(_Vec(4, what="[xmin, ymin, xmax, ymax] (m)"),
                                                  doc="area covered [xmin, ymin, xmax, ymax] (m)")
    spacing: float = F(_POSITIVE, 10.0, "distance between legs (m)")
    depths: Tuple[float, ...] = F(_List(_POS, min_len=1), (-15.0,), "z of each pass (m), one full pattern each")
    speed_mps: float = F(_POSITIVE, 0.5, "survey speed (m/s)")
    pitch_deg: Optional[float] = F(_Optional(_Number(-90.0, 90.0)), None,
                                   "downward tilt of the sonar on this survey (deg); null: sonar.mount.pitch_deg")

    def _check(self, raw, path, ctx):
        b = self.bounds
        if not (b[0] < b[2] and b[1] < b[3]):
            ctx.fail(path + ("bounds",), list(b), "[xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax")

    def path_points(self) -> List[Vec3]:
        """The survey polyline: legs along x alternating direction, one pattern per depth."""
        xmin, ymin, xmax, ymax = self.bounds
        n = int(math.floor((ymax - ymin) / self.spacing + 1e-9)) + 1
        pts: List[Vec3] = []
        for z in self.depths:
            for j in range(n):
                y = ymin + j * self.spacing
                a, b = (xmin, xmax) if j % 2 == 0 else (xmax, xmin)
                pts.append((a, y, z))
                pts.append((b, y, z))
        return pts


@dataclass(frozen=True)
class PolylineSurvey:
    """An explicit survey polyline."""

    kind: str = F(_Str(("polyline",)), doc="'polyline'")
    points: Tuple[Vec3, ...] = F(_List(_POINT, min_len=2), doc="waypoints [[x, y, z], ...] (m)")
    speed_mps: float = F(_POSITIVE, 0.5, "survey speed (m/s)")
    pitch_deg: Optional[float] = F(_Optional(_Number(-90.0, 90.0)), None,
                                   "downward tilt of the sonar on this survey (deg); null: sonar.mount.pitch_deg")

    def path_points(self) -> List[Vec3]:
        return list(self.points)


@dataclass(frozen=True)
class ApproachSurvey:
    """Map while approaching: straight legs start -> each target's first waypoint (in file
    order) -> goal."""

    kind: str = F(_Str(("approach",)), doc="'approach'")
    speed_mps: float = F(_POSITIVE, 0.5, "survey speed (m/s)")
    pitch_deg: Optional[float] = F(_Optional(_Number(-90.0, 90.0)), None,
                                   "downward tilt of the sonar on this survey (deg); null: sonar.mount.pitch_deg")


Survey = Union[LawnmowerSurvey, PolylineSurvey, ApproachSurvey]
_SURVEY = _Tagged("kind", {"lawnmower": LawnmowerSurvey, "polyline": PolylineSurvey, "approach": ApproachSurvey})


@dataclass(frozen=True)
class SonarConfig:
    """A forward-looking multibeam (defaults: Teledyne BlueView P900-90, REFERENCES "Mapping").

    The fields and defaults are those of ``riskplan::mapping::SonarModel``. A beam's return is
    lost with probability p(theta) = dropout_normal + (dropout_grazing - dropout_normal)
    (theta / 90 deg)^dropout_exponent, theta the incidence angle to the surface normal."""

    model: str = F(_Str(nonempty=True), "p900-90", "label of the sonar model")
    horizontal_fov_deg: float = F(_Number(0.0, 360.0, lo_open=True, hi_open=True), 90.0, "horizontal aperture (deg)")
    vertical_fov_deg: float = F(_Number(0.0, 180.0, hi_open=True), 20.0, "vertical aperture of each beam's fan (deg)")
    beams: int = F(_Number(1, integer=True), 512, "beams across the horizontal aperture")
    elevation_rays: int = F(_Number(1, integer=True), 8, "rays per beam across the vertical fan (nearest return wins)")
    min_range_m: float = F(_NONNEG, 1.0, "blind zone (m): nothing closer returns")
    max_range_m: float = F(_POSITIVE, 60.0, "maximum range (m); no return beyond it (free space up to it)")
    range_noise_sigma_m: float = F(_NONNEG, 0.027, "standard deviation of the Gaussian range noise (m)")
    dropout_normal: float = F(_PROB, 0.02, "dropout probability at normal incidence")
    dropout_grazing: float = F(_PROB, 0.95, "dropout probability at grazing incidence (90 deg)")
    dropout_exponent: float = F(_POSITIVE, 4.0, "shape of the growth of dropouts with the incidence angle")
    ping_rate_hz: float = F(_POSITIVE, 10.0, "pings per second along the survey path (Hz)")
    elevation_ambiguity: bool = F(_Bool(), False, "true: a return is placed on the beam's centre axis (a 2-D imaging sonar)")
    mount: SonarMount = F(_Nested(SonarMount), factory=SonarMount, doc="mounting on the vehicle")
    survey: Union[Survey, Tuple[Survey, ...]] = F(_OneOrList(_SURVEY), factory=lambda: ApproachSurvey("approach"),
                                                  doc="the survey path, or a list of survey paths flown in order (no pings between them)")
    seed: int = F(_Number(0, integer=True), 1, "seed of the sonar noise and dropouts")

    def _check(self, raw, path, ctx):
        if self.min_range_m >= self.max_range_m:
            ctx.fail(path + ("min_range_m",), self.min_range_m, f"a number < max_range_m ({self.max_range_m:g})")


@dataclass(frozen=True)
class MapConfig:
    """The occupancy map (OctoMap) built from the survey."""

    resolution: float = F(_POSITIVE, 0.5, "voxel edge (m)")
    unknown_space: str = F(_Str(("risk", "free", "occupied")), "risk",
                           "how unobserved voxels count: 'risk' (occupied with unknown_probability), 'free' or 'occupied'")
    unknown_probability: float = F(_PROB, 0.5, "occupancy probability of unknown voxels under 'risk'")
    bounds: Optional[Tuple[float, ...]] = F(_Optional(_Vec(6, what="[xmin, ymin, zmin, xmax, ymax, zmax] (m)")), None,
                                            "mapped volume (voxels centred outside are dropped); null: the box of the scene's objects and the mission's points grown by 5 m horizontally, from 1 m below the seafloor to the surface")
    prob_hit: float = F(_Number(0.5, 1.0, lo_open=True, hi_open=True), 0.7, "OctoMap hit probability")
    prob_miss: float = F(_Number(0.0, 0.5, lo_open=True, hi_open=True), 0.4, "OctoMap miss probability")
    clamp_min: float = F(_Number(0.0, 1.0, lo_open=True, hi_open=True), 0.1192, "OctoMap lower clamping probability")
    clamp_max: float = F(_Number(0.0, 1.0, lo_open=True, hi_open=True), 0.971, "OctoMap upper clamping probability")
    occupancy_threshold: float = F(_Number(0.0, 1.0, lo_open=True, hi_open=True), 0.5, "probability at which a voxel counts as occupied")

    def _check(self, raw, path, ctx):
        if not (self.clamp_min < self.occupancy_threshold < self.clamp_max):
            ctx.fail(path + ("occupancy_threshold",), self.occupancy_threshold,
                     f"a number between clamp_min ({self.clamp_min:g}) and clamp_max ({self.clamp_max:g})")
        b = self.bounds
        if b is not None and not (b[0] < b[3] and b[1] < b[4] and b[2] < b[5]):
            ctx.fail(path + ("bounds",), list(b), "[xmin, ymin, zmin, xmax, ymax, zmax] with each min < max")


@dataclass(frozen=True)
class Waypoint:
    """A named point."""

    name: str = F(_Str(name=True), doc="waypoint name (PPDDL object name)")
    position: Vec3 = F(_POINT, doc="[x, y, z] (m)")


@dataclass(frozen=True)
class Collision:
    """What a collision on an edge does in the planning model."""

    outcome: str = F(_Str(("recovery", "dead_end")), "recovery",
                     "'recovery' (the vehicle backs off and pays recovery_cost_s) or 'dead_end' (the mission is lost)")
    recovery_cost_s: Optional[float] = F(_Optional(_NONNEG), None, "cost of a recovery (s); null means 60 with 'recovery'; not allowed with 'dead_end'")

    def __post_init__(self):
        # The documented default cost applies only to 'recovery' ('dead_end' has no cost).
        if self.outcome == "recovery" and self.recovery_cost_s is None:
            object.__setattr__(self, "recovery_cost_s", 60.0)

    def _check(self, raw, path, ctx):
        if self.outcome == "dead_end" and raw.get("recovery_cost_s") is not None:
            ctx._raise(path + ("recovery_cost_s",), "not allowed with outcome 'dead_end'",
                       self.recovery_cost_s, "no recovery_cost_s with outcome 'dead_end'")


@dataclass(frozen=True)
class RoadmapConfig:
    """How the roadmap (and from it the PPDDL model) is built from the map."""

    critical_clearance: float = F(_POSITIVE, 3.0, "a waypoint or passage with less clearance than this is critical (m)")
    critical_waypoints: Tuple[Waypoint, ...] = F(_List(_Nested(Waypoint)), (), "critical waypoints named by the scenario")
    vehicle_radius: float = F(_POSITIVE, 0.4, "radius of the sphere that bounds the vehicle in collision checks (m)")
    nav_sigma: float = F(_NONNEG, 0.25, "horizontal navigation error the planner assumes, per axis (m)")
    max_edge_length: float = F(_POSITIVE, 40.0, "longest edge considered between two waypoints (m)")
    unknown_hazard_length: float = F(_POSITIVE, 100.0,
                                     "mean distance between hidden obstacles in fully doubtful water (m): an edge through "
                                     "voxels of doubt q collides with probability 1 - exp(-integral of q ds / this)")
    inspection_success_probability: float = F(_Number(0.0, 1.0, lo_open=True), 0.95, "chance that one inspection action succeeds")
    collision: Collision = F(_Nested(Collision), factory=lambda: Collision("recovery", 60.0),
                             doc="collision outcome in the model")


# ---------------------------------------------------------------------------------------------
# Vehicle, environment
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Thrusters:
    """Thruster layout and limits (BlueROV2 Heavy: 4 vectored horizontal T200 at 45 deg, 4 vertical)."""

    horizontal: int = F(_Number(0, integer=True), 4, "horizontal thrusters")
    vertical: int = F(_Number(0, integer=True), 4, "vertical thrusters")
    horizontal_angle_deg: float = F(_Number(0.0, 90.0), 45.0, "angle of the vectored horizontal thrusters to the surge axis (deg)")
    max_thrust_n: float = F(_POSITIVE, 30.4, "thrust of one thruster at full command (N; T200 curve at V = 1)")
    time_constant_s: float = F(_POSITIVE, 0.05, "first-order thruster response time (s)")


_SIX = _Vec(6, what="[x, y, z, roll, pitch, yaw] axes")


@dataclass(frozen=True)
class VehicleConfig:
    """The vehicle (defaults: BlueROV2 Heavy, von Benzon et al. 2022; see the tank-field README)."""

    name: str = F(_Str(nonempty=True), "bluerov2_heavy", "label")
    mass_kg: float = F(_POSITIVE, 13.5, "mass (kg)")
    displaced_volume_m3: float = F(_POSITIVE, 0.0134, "displaced volume (m^3)")
    cob_offset: Vec3 = F(_POINT, (0.0, 0.0, 0.01), "centre of buoyancy relative to the centre of gravity (m)")
    inertia_kgm2: Vec3 = F(_Vec(3, _POSITIVE), (0.26, 0.23, 0.37), "principal moments of inertia (kg m^2)")
    added_mass: Tuple[float, ...] = F(_Vec(6, _NONNEG, "[x, y, z (kg), roll, pitch, yaw (kg m^2)]"),
                                      (6.36, 7.12, 18.68, 0.189, 0.135, 0.222), "diagonal added mass (kg, kg m^2)")
    linear_damping: Tuple[float, ...] = F(_Vec(6, _NONNEG, "[x, y, z, roll, pitch, yaw]"),
                                          (13.7, 0.0, 33.0, 0.0, 0.8, 0.0), "linear damping (N s/m, N m s/rad)")
    quadratic_damping: Tuple[float, ...] = F(_Vec(6, _NONNEG, "[x, y, z, roll, pitch, yaw]"),
                                             (141.0, 217.0, 190.0, 1.19, 0.47, 1.5), "quadratic damping (N s^2/m^2, N m s^2/rad^2)")
    size: Vec3 = F(_Vec(3, _POSITIVE, "[length, width, height] (m)"), (0.457, 0.575, 0.254), "bounding box (m)")
    thrusters: Thrusters = F(_Nested(Thrusters), factory=Thrusters, doc="thrusters")
    max_speed_mps: float = F(_POSITIVE, 0.7, "top speed used by plans (m/s); at most the thrust-limited surge speed")
    cruise_speed_mps: float = F(_POSITIVE, 0.6, "nominal speed in open water (m/s)")
    slow_speed_mps: float = F(_POSITIVE, 0.2, "nominal speed near structures (m/s)")
    max_accel_mps2: float = F(_POSITIVE, 0.3, "acceleration limit of the speed profile (m/s^2)")

    def steady_speeds(self) -> Tuple[float, float]:
        """Thrust-limited steady (surge, heave) speeds (m/s): full thrust against d u + q u^2."""
        t = self.thrusters
        fx = t.horizontal * t.max_thrust_n * math.cos(math.radians(t.horizontal_angle_deg))
        fz = t.vertical * t.max_thrust_n

        def solve(f, d, q):
            if f <= 0:
                return 0.0
            if q == 0:
                return f / d if d > 0 else math.inf
            return (-d + math.sqrt(d * d + 4 * q * f)) / (2 * q)

        return (solve(fx, self.linear_damping[0], self.quadratic_damping[0]),
                solve(fz, self.linear_damping[2], self.quadratic_damping[2]))

    @property
    def bounding_radius(self) -> float:
        """Radius of the sphere around the bounding box (m)."""
        return 0.5 * math.sqrt(sum(s * s for s in self.size))

    def _check(self, raw, path, ctx):
        surge, _ = self.steady_speeds()
        if self.max_speed_mps > surge * 1.001:
            ctx.fail(path + ("max_speed_mps",), self.max_speed_mps,
                     f"a speed <= the thrust-limited surge speed {surge:.3f} m/s of this vehicle")
        for k in ("cruise_speed_mps", "slow_speed_mps"):
            if getattr(self, k) > self.max_speed_mps:
                ctx.fail(path + (k,), getattr(self, k), f"a speed <= max_speed_mps ({self.max_speed_mps:g})")
        if self.slow_speed_mps > self.cruise_speed_mps:
            ctx.fail(path + ("slow_speed_mps",), self.slow_speed_mps,
                     f"a speed <= cruise_speed_mps ({self.cruise_speed_mps:g})")


@dataclass(frozen=True)
class Current:
    """Water current: each component an Ornstein-Uhlenbeck process around ``mean_mps``."""

    mean_mps: Vec3 = F(_Vec(3, what="[vx, vy, vz] (m/s)"), (0.0, 0.0, 0.0), "mean current [vx, vy, vz] (m/s)")
    sigma_mps: float = F(_NONNEG, 0.0, "stationary standard deviation per component (m/s)")
    correlation_time_s: float = F(_POSITIVE, 60.0, "correlation time 1/mu of the process (s)")


@dataclass(frozen=True)
class Perturbation:
    """Per-run displacement of one object's pose: radius r uniform in [0, radius] (as in the
    paper's runs; 'uniform_area' draws r = radius sqrt(U)), angle uniform, dz uniform in [0, height]."""

    object: str = F(_Str(name=True), doc="name of the scene object to displace")
    shape: str = F(_Str(("cylinder",)), "cylinder", "shape of the displacement region")
    radius: float = F(_NONNEG, 0.5, "horizontal radius of the region (m)")
    height: float = F(_NONNEG, 1.0, "vertical extent, upwards from the nominal pose (m)")
    radial: str = F(_Str(("uniform_radius", "uniform_area")), "uniform_radius", "distribution of the horizontal radius")


@dataclass(frozen=True)
class Navigation:
    """Navigation (position estimate) error of the simulated vehicle: an Ornstein-Uhlenbeck
    process per axis."""

    sigma: float = F(_NONNEG, 0.25, "stationary horizontal error per axis (m)")
    vertical_sigma: float = F(_NONNEG, 0.05, "stationary depth error (m)")
    correlation_time_s: float = F(_POSITIVE, 30.0, "correlation time (s)")


@dataclass(frozen=True)
class EnvironmentConfig:
    """Conditions of the simulated runs."""

    water_density_kgm3: float = F(_POSITIVE, 1025.0, "sea water density (kg/m^3)")
    gravity_mps2: float = F(_POSITIVE, 9.81, "gravity (m/s^2)")
    current: Current = F(_Nested(Current), factory=Current, doc="water current")
    perturbations: Tuple[Perturbation, ...] = F(_List(_Nested(Perturbation)), (), "objects displaced per run")
    navigation: Navigation = F(_Nested(Navigation), factory=Navigation, doc="navigation error")


# ---------------------------------------------------------------------------------------------
# Sweep, assessment
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class MotionConfig:
    """Refinement of the candidate plans into trajectories (``riskplan refine``; riskplan::motion)."""

    planner: str = F(_Str(("rrt_connect", "rrt_star", "informed_rrt_star", "bit_star")), "rrt_connect",
                     "OMPL planner of moves whose straight segment is blocked")
    time_limit_s: float = F(_POSITIVE, 1.0, "wall-clock budget of one move query (s)")
    max_iterations: int = F(_Number(1, integer=True), 2000, "iterations after which an optimizing planner stops")
    margin: float = F(_NONNEG, 0.1, "safety margin added to roadmap.vehicle_radius in the collision checks (m)")
    unknown_space: str = F(_Str(("map", "obstacle", "free")), "obstacle",
                           "never-observed voxels: 'obstacle', 'free', or 'map': as map.unknown_space says "
                           "(occupied: obstacle; risk, free: free, as in the roadmap's collision check)")
    corner_radius: float = F(_NONNEG, 10.0, "LIPB corner blend radius r (m); blends use min(r, half of each segment)")
    sample_rate_hz: float = F(_POSITIVE, 10.0, "trajectory sample rate (Hz)")
    max_clearance: float = F(_POSITIVE, 5.0, "clearance queries are capped here (m)")
    helix_max_expansion: float = F(_NONNEG, 1.0, "a helix that is not free in the map is flown up to this much wider (m; 0: report it)")
    seed: int = F(_Number(0, integer=True), 1, "seed of the planning queries")


@dataclass(frozen=True)
class SweepConfig:
    """The gamma sweep that produces the candidate plans."""

    gamma_range: Tuple[float, float] = F(_Vec(2, _Number(0.0, 1.0, lo_open=True), "[lo, hi]"), (0.4, 1.0),
                                         "gamma samples are uniform in [lo, hi), 0 < lo < hi <= 1")
    samples: int = F(_Number(1, integer=True), 100, "number of gamma samples")
    seed: int = F(_Number(0, integer=True), 1, "seed of the gamma samples")
    dead_ends: str = F(_Str(("penalty", "maxprob")), "penalty", "dead-end treatment of the planner")
    dead_end_penalty: float = F(_POSITIVE, 1000.0, "cost of entering a dead end in 'penalty' mode")

    def _check(self, raw, path, ctx):
        lo, hi = self.gamma_range
        if lo >= hi:
            ctx.fail(path + ("gamma_range",), list(self.gamma_range), "[lo, hi] with 0 < lo < hi <= 1")


#: Assessment metrics of the execution time (and of the runs). All are minimised except
#: ``min_clearance`` and ``success_rate``, which are maximised.
METRICS = ("mean", "variance", "std", "entropy", "var", "cvar", "worst", "collision_rate",
           "success_rate", "min_clearance")
_METRIC = _Str(METRICS)


@dataclass(frozen=True)
class LexicographicSelection:
    """Keep the plans within ``tolerance`` (relative) of the best on each metric of ``order`` in turn."""

    strategy: str = F(_Str(("lexicographic",)), doc="'lexicographic'")
    order: Tuple[str, ...] = F(_List(_METRIC, min_len=1, unique=True), ("collision_rate", "mean", "variance"),
                               "metrics in priority order")
    tolerance: float = F(_NONNEG, 0.05, "relative slack on each metric before the next decides")

    def metrics_used(self):
        return self.order


@dataclass(frozen=True)
class WeightedSelection:
    """Minimise the weighted sum of the metrics, each normalised to [0, 1] over the candidates
    (maximised metrics enter as 1 - normalised value)."""

    strategy: str = F(_Str(("weighted",)), doc="'weighted'")
    weights: Tuple[Tuple[str, float], ...] = F(_Map(_METRIC, _NONNEG, min_len=1), doc="metric: weight",
                                               mapping=True)

    def metrics_used(self):
        return tuple(k for k, _ in self.weights)


@dataclass(frozen=True)
class MinSelection:
    """Pick the best plan on one metric."""

    strategy: str = F(_Str(("min",)), doc="'min' (best on one metric)")
    metric: str = F(_METRIC, doc="the metric")

    def metrics_used(self):
        return (self.metric,)


Selection = Union[LexicographicSelection, WeightedSelection, MinSelection]


@dataclass(frozen=True)
class AssessmentConfig:
    """Monte Carlo assessment of the candidate plans and the selection of one."""

    runs_per_plan: int = F(_Number(1, integer=True), 10, "simulated runs per candidate plan")
    seed: int = F(_Number(0, integer=True), 1, "seed of the runs (perturbations, currents, navigation error)")
    metrics: Tuple[str, ...] = F(_List(_METRIC, min_len=1, unique=True),
                                 ("mean", "variance", "entropy", "cvar", "collision_rate"),
                                 "metrics reported per plan: " + ", ".join(METRICS))
    entropy_bin_s: float = F(_POSITIVE, 1.0, "bin width of the execution-time histogram for the entropy (s; entropy in bits)")
    cvar_alpha: float = F(_Number(0.0, 1.0, lo_open=True, hi_open=True), 0.9, "tail level of VaR and CVaR")
    time_limit_s: float = F(_POSITIVE, 1200.0, "a run that takes longer is stopped and counts as failed (s)")
    selection: Selection = F(_Tagged("strategy", {"lexicographic": LexicographicSelection,
                                                  "weighted": WeightedSelection, "min": MinSelection}),
                             factory=lambda: LexicographicSelection("lexicographic"),
                             doc="selection strategy: lexicographic, weighted or min")

    def _check(self, raw, path, ctx):
        for m in self.selection.metrics_used():
            if m not in self.metrics:
                sub = "order" if self.selection.strategy == "lexicographic" else \
                      "weights" if self.selection.strategy == "weighted" else "metric"
                idx = self.selection.metrics_used().index(m)
                key = path + ("selection", sub) + ((idx,) if sub == "order" else (m,) if sub == "weights" else ())
                ctx.fail(key, m, f"a metric listed in assessment.metrics ({', '.join(self.metrics)})")


# ---------------------------------------------------------------------------------------------
# The scenario
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Scenario:
    """A whole scenario. Build one with :func:`load`, :func:`loads` or :func:`from_dict` (which
    validate); ``to_dict()`` gives the plain data that :func:`dump` writes."""

    name: str = F(_Str(name=True), doc="scenario name")
    scene: Scene = F(_Nested(Scene), doc="structures and seafloor")
    mission: Mission = F(_Nested(Mission), doc="start, goal, inspection targets")
    schema_version: int = F(_Exact(SCHEMA_VERSION, "the schema this riskplan reads"), SCHEMA_VERSION,
                            f"schema version; must be {SCHEMA_VERSION}")
    description: str = F(_Str(), "", "free text")
    sonar: SonarConfig = F(_Nested(SonarConfig), factory=SonarConfig, doc="sonar and survey")
    map: MapConfig = F(_Nested(MapConfig), factory=MapConfig, doc="occupancy map")
    roadmap: RoadmapConfig = F(_Nested(RoadmapConfig), factory=RoadmapConfig, doc="roadmap and model")
    vehicle: VehicleConfig = F(_Nested(VehicleConfig), factory=VehicleConfig, doc="vehicle")
    environment: EnvironmentConfig = F(_Nested(EnvironmentConfig), factory=EnvironmentConfig, doc="simulated conditions")
    sweep: SweepConfig = F(_Nested(SweepConfig), factory=SweepConfig, doc="gamma sweep")
    motion: MotionConfig = F(_Nested(MotionConfig), factory=MotionConfig, doc="plan refinement into trajectories")
    assessment: AssessmentConfig = F(_Nested(AssessmentConfig), factory=AssessmentConfig, doc="plan assessment")
    # schema_version first: it says how to read the rest.
    _key_order = ("schema_version", "name", "description")
    #: The file the scenario was read from (None otherwise); not part of the data.
    source: Optional[str] = field(default=None, compare=False, repr=False)
    #: The folder relative mesh paths are resolved against; not part of the data.
    base_dir: Optional[str] = field(default=None, compare=False, repr=False)

    def to_dict(self) -> dict:
        """Plain data (dicts, lists, numbers, strings) in schema order, omitting null values."""
        return _to_plain(self)

    def waypoint_names(self) -> List[str]:
        """The roadmap's waypoints this scenario fixes: start, goal, one per target, the named
        critical ones (the roadmap may add critical waypoints it finds in the map)."""
        return (["start", "goal"] + [t.name for t in self.mission.targets]
                + [w.name for w in self.roadmap.critical_waypoints])

    def survey_parts(self) -> List["Survey"]:
        """The survey paths in the order they are flown (``sonar.survey`` as a list)."""
        sv = self.sonar.survey
        return list(sv) if isinstance(sv, tuple) else [sv]

    def survey_points(self, part: int = 0) -> List[Vec3]:
        """One survey path as a polyline (m)."""
        sv = self.survey_parts()[part]
        if isinstance(sv, ApproachSurvey):
            pts = [self.mission.start.position]
            pts += [t.pattern.waypoints()[0] for t in self.mission.targets]
            pts.append(self.mission.goal)
            return pts
        return sv.path_points()

    def _check(self, raw, path, ctx):
        _check_scenario(self, ctx)


_RESERVED = ("start", "goal")


def _check_scenario(s: Scenario, ctx: _Ctx) -> None:
    objects = {o.name.lower(): (i, o) for i, o in enumerate(s.scene.objects)}
    floor = s.scene.seafloor_z
    if floor >= 0:
        ctx.fail(("scene", "seafloor_z"), floor, "a number < 0 (the sea surface is z = 0)")

    names: Dict[str, tuple] = {}

    def claim(name: str, key: tuple):
        k = name.lower()
        if k in _RESERVED:
            ctx.fail(key, name, "a waypoint name other than 'start' and 'goal'")
        if k in names:
            ctx.fail(key, name, f"a waypoint name not used before ({_key_str(names[k])} is {name!r})")
        names[k] = key

    def depth(p: Sequence[float], key: tuple):
        if not (floor < p[2] <= 0.0):
            ctx.fail(key, list(p), f"a point between the seafloor (z = {floor:g}) and the surface (z = 0)")

    depth(s.mission.start.position, ("mission", "start"))
    depth(s.mission.goal, ("mission", "goal"))
    for i, t in enumerate(s.mission.targets):
        key = ("mission", "targets", i)
        claim(t.name, key + ("name",))
        ent = objects.get(t.object.lower())
        if ent is None:
            ctx.fail(key + ("object",), t.object, "the name of a scene object (" +
                     ", ".join(o.name for o in s.scene.objects) + ")")
        elif not ent[1].inspectable:
            ctx.fail(key + ("object",), t.object,
                     f"an inspectable object (scene.objects[{ent[0]}] has inspectable: false)")
        for j, p in enumerate(t.pattern.waypoints()):
            k = key + ("pattern", "center" if isinstance(t.pattern, HelixPattern) else "position")
            if not (floor < p[2] <= 0.0):
                ctx.fail(k, list(p), f"a pattern whose points (here point {j}) lie between the seafloor "
                                     f"(z = {floor:g}) and the surface")
    for i, w in enumerate(s.roadmap.critical_waypoints):
        claim(w.name, ("roadmap", "critical_waypoints", i, "name"))
        depth(w.position, ("roadmap", "critical_waypoints", i, "position"))
    for i, p in enumerate(s.environment.perturbations):
        if p.object.lower() not in objects:
            ctx.fail(("environment", "perturbations", i, "object"), p.object, "the name of a scene object")

    # Nominal speeds must be ones the vehicle can hold.
    vmax = s.vehicle.max_speed_mps
    parts = s.survey_parts()
    survey_key = (lambda i: ("sonar", "survey", i)) if isinstance(s.sonar.survey, tuple) else (lambda i: ("sonar", "survey"))
    speeds = [(survey_key(i) + ("speed_mps",), sv.speed_mps) for i, sv in enumerate(parts)]
    speeds += [(("mission", "targets", i, "pattern", "speed_mps"), t.pattern.speed_mps)
               for i, t in enumerate(s.mission.targets)]
    for key, v in speeds:
        if v > vmax:
            ctx.fail(key, v, f"a speed <= vehicle.max_speed_mps ({vmax:g} m/s, what the vehicle can hold)")

    for j, sv in enumerate(parts):
        if isinstance(sv, LawnmowerSurvey):
            for i, z in enumerate(sv.depths):
                if not (floor < z <= 0.0):
                    ctx.fail(survey_key(j) + ("depths", i), z, f"a z between the seafloor ({floor:g}) and the surface (0)")
        elif isinstance(sv, PolylineSurvey):
            for i, p in enumerate(sv.points):
                depth(p, survey_key(j) + ("points", i))

    # No fixed waypoint may lie inside a structure.
    prims = _scene_primitives(s.scene, ctx.base_dir)
    checks = [(("mission", "start"), s.mission.start.position), (("mission", "goal"), s.mission.goal)]
    for i, t in enumerate(s.mission.targets):
        k = ("mission", "targets", i, "pattern", "center" if isinstance(t.pattern, HelixPattern) else "position")
        checks += [(k, p) for p in t.pattern.waypoints()]
    checks += [(("roadmap", "critical_waypoints", i, "position"), w.position)
               for i, w in enumerate(s.roadmap.critical_waypoints)]
    for key, p in checks:
        d, who = _clearance(p, prims)
        if d <= 0.0:
            ctx.fail(key, [round(c, 3) for c in p], f"a point outside every structure (it lies inside {who!r})")


# ---------------------------------------------------------------------------------------------
# Reading and writing
# ---------------------------------------------------------------------------------------------


def _compose(text: str, source: str) -> Tuple[Any, Dict[tuple, Any]]:
    loader = yaml.SafeLoader(text)
    try:
        try:
            node = loader.get_single_node()
            marks: Dict[tuple, Any] = {}
            if node is not None:
                marks[()] = node.start_mark
                _walk(node, (), marks, source)
                data = loader.construct_document(node)
            else:
                data = None
        except yaml.MarkedYAMLError as e:
            m = e.problem_mark or e.context_mark
            line = m.line + 1 if m is not None else None
            col = m.column + 1 if m is not None else None
            what = " ".join(x for x in (e.context, e.problem) if x)
            where = f"{source}:{line}:{col}" if line is not None else source
            raise ScenarioError(f"{where}: YAML syntax error: {what}", path=source, key="", line=line,
                                column=col, value=None, expected="valid YAML") from None
        except yaml.YAMLError as e:
            raise ScenarioError(f"{source}: YAML error: {e}", path=source, expected="valid YAML") from None
    finally:
        loader.dispose()
    return data, marks


def _walk(node, path: tuple, marks: Dict[tuple, Any], source: str) -> None:
    if isinstance(node, yaml.MappingNode):
        seen: Dict[Any, Any] = {}
        for k, v in node.value:
            key = k.value if isinstance(k, yaml.ScalarNode) else None
            if key == "<<":
                continue
            if key in seen:
                line = k.start_mark.line + 1
                ks = _key_str(path + (key,))
                raise ScenarioError(f"{source}:{line}:{k.start_mark.column + 1}: {ks}: duplicate key "
                                    f"(first given on line {seen[key].line + 1})", path=source, key=ks,
                                    line=line, column=k.start_mark.column + 1, value=key,
                                    expected="each key once")
            seen[key] = k.start_mark
            # Keys written as numbers reach the constructor as ints; keep marks under both.
            marks[path + (key,)] = k.start_mark
            _walk(v, path + (key,), marks, source)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            marks[path + (i,)] = item.start_mark
            _walk(item, path + (i,), marks, source)


def from_dict(data: Any, *, source: Optional[str] = None, base_dir: Optional[str] = None,
              _marks: Optional[Dict[tuple, Any]] = None) -> Scenario:
    """Validate plain data (as read from YAML) into a :class:`Scenario`.

    Raises
    ------
    ScenarioError
        On the first violation of the schema, naming the key path, value and expectation.
    """
    ctx = _Ctx(source or "<dict>", _marks, base_dir)
    if data is None:
        ctx.fail((), None, "a mapping with the scenario's sections (the document is empty)")
    s = _parse_section(Scenario, data, (), ctx)
    return dataclasses.replace(s, source=source, base_dir=ctx.base_dir)


def loads(text: str, *, source: str = "<string>", base_dir: Optional[str] = None) -> Scenario:
    """Read a scenario from YAML text (``source`` names it in error messages)."""
    data, marks = _compose(text, source)
    return from_dict(data, source=source, base_dir=base_dir, _marks=marks)


def load(path: Union[str, os.PathLike]) -> Scenario:
    """Read and validate the scenario file ``path``.

    Raises
    ------
    ScenarioError
        For a file that does not follow the schema or is not valid YAML (also a ValueError).
    OSError
        When the file cannot be read.
    """
    p = os.fspath(path)
    with open(p, encoding="utf-8") as f:
        text = f.read()
    return loads(text, source=p, base_dir=os.path.dirname(os.path.abspath(p)))


def dumps(scenario: Scenario) -> str:
    """The scenario as YAML text (what :func:`dump` writes)."""
    header = f"# riskplan scenario (schema {SCHEMA_VERSION}); keys and defaults: scenarios/README.md\n"
    return header + yaml.safe_dump(scenario.to_dict(), sort_keys=False, default_flow_style=None,
                                   allow_unicode=True, width=100)


def dump(scenario: Scenario, path: Union[str, os.PathLike]) -> None:
    """Write ``scenario`` to ``path`` as YAML, atomically (a temporary file in the same folder,
    then a rename). ``load(path)`` gives back an equal scenario. Relative mesh paths are rewritten
    for the new folder when it differs from the scenario's own."""
    p = os.path.abspath(os.fspath(path))
    folder = os.path.dirname(p)
    s = scenario
    if scenario.base_dir and os.path.abspath(scenario.base_dir) != folder:
        s = _rebase_meshes(scenario, scenario.base_dir, folder)
    text = dumps(s)
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(p) + ".", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, p)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def _rebase_meshes(s: Scenario, old: str, new: str) -> Scenario:
    def fix(o):
        if o.kind == "mesh" and not os.path.isabs(o.dimensions.path):
            rel = os.path.relpath(os.path.join(old, o.dimensions.path), new)
            return dataclasses.replace(o, dimensions=dataclasses.replace(o.dimensions, path=rel))
        if o.kind == "composite":
            return dataclasses.replace(o, parts=tuple(fix(c) for c in o.parts))
        return o

    scene = dataclasses.replace(s.scene, objects=tuple(fix(o) for o in s.scene.objects))
    return dataclasses.replace(s, scene=scene, base_dir=new)


# ---------------------------------------------------------------------------------------------
# World-frame primitives
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Primitive:
    """One world-frame primitive of the scene (what ``riskplan._core.Scene`` is built from).

    ``kind`` is box, cylinder, sphere, capsule or mesh; ``object`` the top-level scene object it
    belongs to and ``part`` its path inside it (``"tank_ne"``, ``"frame/leg_0"``, or ``""``).
    Fields by kind (others are None): box: ``center``, ``half_extents``, ``yaw``; cylinder:
    ``center``, ``radius``, ``height``, ``axis`` (world unit vector); sphere: ``center``,
    ``radius``; capsule: ``p0``, ``p1``, ``radius`` (``center`` the midpoint, ``axis`` p0 -> p1);
    mesh: ``path`` (absolute), ``center`` and ``yaw`` (the mesh frame's pose), ``scale``.
    """

    kind: str
    object: str
    part: str
    center: Vec3
    yaw: float = 0.0
    axis: Optional[Vec3] = None
    half_extents: Optional[Vec3] = None
    radius: Optional[float] = None
    height: Optional[float] = None
    p0: Optional[Vec3] = None
    p1: Optional[Vec3] = None
    path: Optional[str] = None
    scale: Optional[float] = None

    @property
    def pose(self) -> Pose:
        return Pose(self.center[0], self.center[1], self.center[2], self.yaw)

    def aabb(self) -> Tuple[Vec3, Vec3]:
        """Axis-aligned bounds (lower corner, upper corner) in the world frame (m)."""
        c = self.center
        if self.kind == "sphere":
            r = self.radius
            return (c[0] - r, c[1] - r, c[2] - r), (c[0] + r, c[1] + r, c[2] + r)
        if self.kind == "box":
            co, si = abs(math.cos(self.yaw)), abs(math.sin(self.yaw))
            hx, hy, hz = self.half_extents
            ex, ey = co * hx + si * hy, si * hx + co * hy
            return (c[0] - ex, c[1] - ey, c[2] - hz), (c[0] + ex, c[1] + ey, c[2] + hz)
        if self.kind == "cylinder":
            a, r, h = self.axis, self.radius, self.height / 2
            e = [abs(a[i]) * h + r * math.sqrt(max(0.0, 1.0 - a[i] * a[i])) for i in range(3)]
            return tuple(c[i] - e[i] for i in range(3)), tuple(c[i] + e[i] for i in range(3))
        if self.kind == "capsule":
            r = self.radius
            lo = tuple(min(self.p0[i], self.p1[i]) - r for i in range(3))
            hi = tuple(max(self.p0[i], self.p1[i]) + r for i in range(3))
            return lo, hi
        verts = _mesh_vertices(self.path)
        pose = self.pose
        k = self.scale
        pts = [pose.apply((v[0] * k, v[1] * k, v[2] * k)) for v in verts]
        return (tuple(min(p[i] for p in pts) for i in range(3)), tuple(max(p[i] for p in pts) for i in range(3)))

    def signed_distance(self, p: Sequence[float]) -> float:
        """Signed distance from ``p`` to the surface (m; negative inside). For meshes, the
        distance to the bounding box (a lower bound of the true distance outside)."""
        if self.kind == "sphere":
            return _norm(_sub(p, self.center)) - self.radius
        if self.kind == "capsule":
            return _segment_distance(p, self.p0, self.p1) - self.radius
        if self.kind == "cylinder":
            d = _sub(p, self.center)
            h = _dot(d, self.axis)
            radial = _norm(_sub(d, tuple(h * a for a in self.axis)))
            return _box_sdf2(radial - self.radius, abs(h) - self.height / 2)
        if self.kind == "box":
            d = _sub(p, self.center)
            co, si = math.cos(self.yaw), math.sin(self.yaw)
            q = (co * d[0] + si * d[1], -si * d[0] + co * d[1], d[2])
            return _box_sdf([abs(q[i]) - self.half_extents[i] for i in range(3)])
        lo, hi = self.aabb()
        c = tuple((lo[i] + hi[i]) / 2 for i in range(3))
        return _box_sdf([abs(p[i] - c[i]) - (hi[i] - lo[i]) / 2 for i in range(3)])


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _norm(a):
    return math.sqrt(_dot(a, a))


def _box_sdf(q) -> float:
    outside = math.sqrt(sum(max(x, 0.0) ** 2 for x in q))
    return outside + min(max(q), 0.0)


def _box_sdf2(a: float, b: float) -> float:
    return math.hypot(max(a, 0.0), max(b, 0.0)) + min(max(a, b), 0.0)


def _segment_distance(p, a, b) -> float:
    ab = _sub(b, a)
    L = _dot(ab, ab)
    t = 0.0 if L == 0 else max(0.0, min(1.0, _dot(_sub(p, a), ab) / L))
    return _norm(_sub(p, (a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2])))


def _flatten(obj_name: str, part_path: str, kind: str, pose: Pose, dims, parts, base_dir: str,
             out: List[Primitive]) -> None:
    if kind == "composite":
        for i, c in enumerate(parts):
            label = c.name or str(i)
            _flatten(obj_name, f"{part_path}/{label}" if part_path else label, c.kind, pose.compose(c.pose),
                     c.dimensions, c.parts, base_dir, out)
        return
    center = pose.position
    if kind == "box":
        out.append(Primitive("box", obj_name, part_path, center, pose.yaw,
                             half_extents=tuple(s / 2 for s in dims.size)))
    elif kind == "sphere":
        out.append(Primitive("sphere", obj_name, part_path, center, pose.yaw, radius=dims.radius))
    elif kind == "cylinder":
        out.append(Primitive("cylinder", obj_name, part_path, center, pose.yaw, axis=_clean(pose.rotate(_AXIS_VEC[dims.axis])),
                             radius=dims.radius, height=dims.height))
    elif kind == "capsule":
        a = _clean(pose.rotate(_AXIS_VEC[dims.axis]))
        h = dims.length / 2
        p0 = tuple(center[i] - h * a[i] for i in range(3))
        p1 = tuple(center[i] + h * a[i] for i in range(3))
        out.append(Primitive("capsule", obj_name, part_path, center, pose.yaw, axis=a, radius=dims.radius,
                             p0=p0, p1=p1))
    elif kind == "mesh":
        path = dims.path if os.path.isabs(dims.path) else os.path.normpath(os.path.join(base_dir, dims.path))
        out.append(Primitive("mesh", obj_name, part_path, center, pose.yaw, path=path, scale=dims.scale))


def _clean(v: Vec3) -> Vec3:
    # cos(pi/2) is 6e-17, not 0: snap round-off so that axes read as the user meant them.
    return tuple(0.0 if abs(x) < 1e-12 else x for x in v)


def _scene_primitives(scene: Scene, base_dir: Optional[str]) -> List[Primitive]:
    out: List[Primitive] = []
    for o in scene.objects:
        _flatten(o.name, "", o.kind, o.pose, o.dimensions, o.parts, base_dir or os.getcwd(), out)
    return out


def scene_spec(scenario: Scenario) -> List[Primitive]:
    """The scene as a flat list of world-frame primitives, composite poses applied (a child's
    world pose is its parent's pose composed with its own: p = p_parent + Rz(yaw_parent) p_child,
    yaw = yaw_parent + yaw_child). The seafloor is ``scenario.scene.seafloor_z``."""
    return _scene_primitives(scenario.scene, scenario.base_dir)


def build_scene(scenario: Scenario):
    """The true scene as a ``riskplan._core.Scene``: every primitive of :func:`scene_spec` under
    its top-level object's name, plus the seafloor plane ``scene.seafloor_z``.

    Meshes are read by the C++ loader (a bad file raises ``riskplan._core.MeshError`` naming the
    file and line).
    """
    from riskplan import _core  # the extension is only needed here, not to read scenarios

    scene = _core.Scene()
    for q in scene_spec(scenario):
        if q.kind == "box":
            scene.add_box(q.center, q.half_extents, q.yaw, q.object)
        elif q.kind == "cylinder":
            scene.add_cylinder(q.center, q.radius, q.height, q.axis, q.object)
        elif q.kind == "sphere":
            scene.add_sphere(q.center, q.radius, q.object)
        elif q.kind == "capsule":
            scene.add_capsule(q.p0, q.p1, q.radius, q.object)
        elif q.kind == "mesh":
            scene.add_mesh(q.path, (q.center[0], q.center[1], q.center[2], q.yaw), q.scale, q.object)
        else:  # pragma: no cover - scene_spec only makes the kinds above
            raise ValueError(f"build_scene: unknown primitive kind {q.kind!r}")
    scene.add_seafloor(scenario.scene.seafloor_z)
    return scene


def _clearance(p: Sequence[float], prims: Sequence[Primitive]) -> Tuple[float, str]:
    best, who = math.inf, ""
    for q in prims:
        d = q.signed_distance(p)
        if d < best:
            best, who = d, q.object
    return best, who


def clearance(scenario: Scenario, point: Sequence[float], *, seafloor: bool = True) -> Tuple[float, str]:
    """Distance (m) from ``point`` to the nearest structure (negative inside one) and that
    structure's name ("seafloor" when the floor is nearest and ``seafloor`` is true)."""
    d, who = _clearance(point, scene_spec(scenario))
    if seafloor:
        f = point[2] - scenario.scene.seafloor_z
        if f < d:
            return f, "seafloor"
    return d, who


def object_bounding_circles(scenario: Scenario) -> Dict[str, Tuple[float, float, float]]:
    """Per object, a horizontal circle (cx, cy, r) around its pose's xy that contains all of it."""
    out: Dict[str, Tuple[float, float, float]] = {}
    for o in scenario.scene.objects:
        out[o.name] = (o.pose.x, o.pose.y, 0.0)
    for q in scene_spec(scenario):
        cx, cy, r = out[q.object]
        lo, hi = q.aabb()
        if q.kind in ("cylinder", "capsule", "sphere"):
            # Exact horizontal extent of round shapes: the xy projection of the axis plus the radius.
            ends = [q.center] if q.kind == "sphere" else (
                [q.p0, q.p1] if q.kind == "capsule" else
                [tuple(q.center[i] + s * q.height / 2 * q.axis[i] for i in range(3)) for s in (-1, 1)])
            ext = max(math.hypot(e[0] - cx, e[1] - cy) for e in ends) + q.radius
        else:
            ext = max(math.hypot(x - cx, y - cy) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]))
        out[q.object] = (cx, cy, max(r, ext))
    return out


def _mesh_vertices(path: str) -> Tuple[Vec3, ...]:
    st = os.stat(path)
    return _read_mesh_vertices(path, st.st_mtime_ns, st.st_size)


@functools.lru_cache(maxsize=64)
def _read_mesh_vertices(path: str, _mtime_ns: int, _size: int) -> Tuple[Vec3, ...]:
    with open(path, "rb") as f:
        data = f.read()
    verts: List[Vec3] = []
    if path.lower().endswith(".obj"):
        for line in data.decode("utf-8", "replace").splitlines():
            if line.startswith("v "):
                xs = line.split()
                verts.append((float(xs[1]), float(xs[2]), float(xs[3])))
    else:
        head = data[:256].lstrip().lower()
        n = struct.unpack_from("<I", data, 80)[0] if len(data) >= 84 else 0
        if len(data) == 84 + 50 * n:
            for t in range(n):
                vals = struct.unpack_from("<12f", data, 84 + 50 * t)
                verts += [vals[3:6], vals[6:9], vals[9:12]]
        elif head.startswith(b"solid"):
            for line in data.decode("utf-8", "replace").splitlines():
                xs = line.split()
                if xs and xs[0] == "vertex":
                    verts.append((float(xs[1]), float(xs[2]), float(xs[3])))
    if not verts:
        raise ValueError(f"{path}: no vertices found (expected an OBJ or STL mesh)")
    return tuple(verts)


# ---------------------------------------------------------------------------------------------
# Documentation of the schema from the code
# ---------------------------------------------------------------------------------------------


def _default_text(f) -> str:
    if _required(f):
        return "required"
    v = f.default_factory() if f.default_factory is not MISSING else f.default
    if isinstance(v, Pose):
        return f"`{v._plain()}`"
    if dataclasses.is_dataclass(v):
        return "see below"
    if v is None:
        return "null"
    p = _to_plain(v)
    if f.metadata.get("mapping"):
        p = {k: x for k, x in v}
    return "`" + yaml.safe_dump(p, default_flow_style=True, width=10_000).strip().replace("...", "").strip() + "`"


def schema_reference() -> str:
    """Markdown tables of every key: path, expectation, default and meaning."""
    rows: List[Tuple[str, str, str, str]] = []

    def walk(cls: type, prefix: str):
        fields = _schema_fields(cls)
        order = getattr(cls, "_key_order", None)
        if order:
            fields.sort(key=lambda f: order.index(f.name) if f.name in order else len(order))
        for f in fields:
            key = f"{prefix}.{f.name}" if prefix else f.name
            spec = f.metadata["spec"]
            if f.name in ("dimensions",) and not isinstance(spec, _Spec):
                rows.append((key, "per kind", "required unless composite", f.metadata["doc"]))
                for k, dc in _DIMS.items():
                    walk(dc, f"{key}({k})")
                continue
            if f.name == "parts" and not isinstance(spec, _Spec):
                rows.append((key + "[]", "a list of parts (composite only)", "required for composite",
                             "children with poses relative to the parent; same keys as a part"))
                continue
            inner = spec.inner if isinstance(spec, _Optional) else spec
            if isinstance(inner, _Nested):
                rows.append((key, "a mapping", _default_text(f), f.metadata["doc"]))
                walk(inner.cls, key)
            elif isinstance(inner, _List) and isinstance(inner.elem, _Nested):
                rows.append((key + "[]", inner.expected().split(" (each")[0], _default_text(f), f.metadata["doc"]))
                walk(inner.elem.cls, key + "[]")
            elif isinstance(inner, _Tagged) or (isinstance(inner, _OneOrList) and isinstance(inner.inner, _Tagged)):
                rows.append((key, inner.expected(), _default_text(f), f.metadata["doc"]))
                tagged = inner if isinstance(inner, _Tagged) else inner.inner
                for tag, dc in tagged.variants.items():
                    walk(dc, f"{key}({tag})")
            else:
                rows.append((key, spec.expected(), _default_text(f), f.metadata["doc"]))

    walk(Scenario, "")
    walk(Part, "scene.objects[].parts[]")
    out = ["| key | expected | default | meaning |", "|---|---|---|---|"]
    for k, e, d, m in rows:
        out.append(f"| `{k}` | {e.replace('|', '/')} | {d.replace('|', '/')} | {m.replace('|', '/')} |")
    return "\n".join(out) + "\n"
