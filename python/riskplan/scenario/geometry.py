"""World-frame geometry of a scenario's scene: the flat list of primitives (composite poses
applied), signed distances and clearance, bounding boxes and circles, mesh vertices, and the C++
``Scene`` built from them."""

from __future__ import annotations

import functools
import math
import os
import struct
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

from riskplan.scenario.base import Pose
from riskplan.scenario.errors import shorten

Vec3 = Tuple[float, float, float]

_AXIS_VEC = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}


@dataclass(frozen=True)
class Primitive:
    """One world-frame primitive of the scene (what ``riskplan._core.mapping.Scene`` is built from).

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
        verts = mesh_vertices(self.path)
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


def _clean(v: Vec3) -> Vec3:
    # cos(pi/2) is 6e-17, not 0: snap round-off so that axes read as the user meant them.
    return tuple(0.0 if abs(x) < 1e-12 else x for x in v)


def _flatten(obj_name: str, part_path: str, node, pose: Pose, base_dir: str, out: List[Primitive]) -> None:
    """Append the world-frame primitives of ``node`` (a scene object or part) at ``pose``."""
    kind = node.kind
    if kind == "composite":
        for i, c in enumerate(node.parts):
            label = c.name or str(i)
            _flatten(obj_name, f"{part_path}/{label}" if part_path else label, c, pose.compose(c.pose), base_dir, out)
        return
    dims = node.dimensions
    center = pose.position
    if kind == "box":
        out.append(Primitive("box", obj_name, part_path, center, pose.yaw,
                             half_extents=tuple(s / 2 for s in dims.size)))
    elif kind == "sphere":
        out.append(Primitive("sphere", obj_name, part_path, center, pose.yaw, radius=dims.radius))
    elif kind == "cylinder":
        out.append(Primitive("cylinder", obj_name, part_path, center, pose.yaw,
                             axis=_clean(pose.rotate(_AXIS_VEC[dims.axis])), radius=dims.radius, height=dims.height))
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


def scene_primitives(scene, base_dir: Optional[str]) -> List[Primitive]:
    """The primitives of a validated ``Scene`` section (mesh paths resolved against ``base_dir``)."""
    out: List[Primitive] = []
    for o in scene.objects:
        _flatten(o.name, "", o, o.pose, base_dir or os.getcwd(), out)
    return out


def scene_spec(scenario) -> List[Primitive]:
    """The scene as a flat list of world-frame primitives, composite poses applied (a child's
    world pose is its parent's pose composed with its own: p = p_parent + Rz(yaw_parent) p_child,
    yaw = yaw_parent + yaw_child). The seafloor is ``scenario.scene.seafloor_z``."""
    return scene_primitives(scenario.scene, scenario.base_dir)


def build_scene(scenario):
    """The true scene as a ``riskplan._core.mapping.Scene``: every primitive of :func:`scene_spec` under
    its top-level object's name, plus the seafloor plane ``scene.seafloor_z``.

    Meshes are read by the C++ loader (a bad file raises ``riskplan._core.mapping.MeshError`` naming the
    file and line).
    """
    from riskplan import _core  # the extension is only needed here, not to read scenarios

    scene = _core.mapping.Scene()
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


def nearest(p: Sequence[float], prims: Sequence[Primitive]) -> Tuple[float, str]:
    """The smallest signed distance from ``p`` to ``prims`` and the object it belongs to."""
    best, who = math.inf, ""
    for q in prims:
        d = q.signed_distance(p)
        if d < best:
            best, who = d, q.object
    return best, who


def clearance(scenario, point: Sequence[float], *, seafloor: bool = True) -> Tuple[float, str]:
    """Distance (m) from ``point`` to the nearest structure (negative inside one) and that
    structure's name ("seafloor" when the floor is nearest and ``seafloor`` is true)."""
    d, who = nearest(point, scene_spec(scenario))
    if seafloor:
        f = point[2] - scenario.scene.seafloor_z
        if f < d:
            return f, "seafloor"
    return d, who


def object_bounding_circles(scenario) -> Dict[str, Tuple[float, float, float]]:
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


def mesh_vertices(path: str) -> Tuple[Vec3, ...]:
    """The vertices of an OBJ or STL (binary or ASCII) file, cached while the file is unchanged.

    Raises OSError when it cannot be read, ValueError when it has no vertices."""
    st = os.stat(path)
    return _read_mesh_vertices(path, st.st_mtime_ns, st.st_size)


def _vertex(path: str, number: int, line: str, word: str) -> Vec3:
    """The point of an OBJ ``v x y z`` or ASCII STL ``vertex x y z`` line, or a ValueError naming
    the file and line."""
    xs = line.split()
    try:
        v = (float(xs[1]), float(xs[2]), float(xs[3]))
    except (IndexError, ValueError):
        v = None
    if v is None or not all(math.isfinite(c) for c in v):
        raise ValueError(f"{shorten(path)}:{number}: expected '{word} X Y Z' with three finite numbers, got "
                         f"{shorten(line.strip(), 80)!r}")
    return v


@functools.lru_cache(maxsize=64)
def _read_mesh_vertices(path: str, _mtime_ns: int, _size: int) -> Tuple[Vec3, ...]:
    with open(path, "rb") as f:
        data = f.read()
    verts: List[Vec3] = []
    if path.lower().endswith(".obj"):
        for i, line in enumerate(data.decode("utf-8", "replace").splitlines()):
            if line.startswith("v "):
                verts.append(_vertex(path, i + 1, line, "v"))
    else:
        head = data[:256].lstrip().lower()
        n = struct.unpack_from("<I", data, 80)[0] if len(data) >= 84 else 0
        if len(data) == 84 + 50 * n:
            for t in range(n):
                vals = struct.unpack_from("<12f", data, 84 + 50 * t)
                if not all(math.isfinite(c) for c in vals[3:]):
                    raise ValueError(f"{shorten(path)}: triangle {t}: a vertex coordinate is not finite")
                verts += [vals[3:6], vals[6:9], vals[9:12]]
        elif head.startswith(b"solid"):
            for i, line in enumerate(data.decode("utf-8", "replace").splitlines()):
                xs = line.split()
                if xs and xs[0] == "vertex":
                    verts.append(_vertex(path, i + 1, line, "vertex"))
    if not verts:
        raise ValueError(f"{shorten(path)}: no vertices found (expected an OBJ or STL mesh)")
    return tuple(verts)
