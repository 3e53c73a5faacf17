"""Handing a refined plan to a plan executor (docs/formats.md): its waypoints and timed trajectory
as a ``riskplan.plan`` JSON document, and as UUV Simulator's waypoint YAML (the format of the
tank-field data's ``waypoints_bluerov_*.yaml``) so that it can be flown in Gazebo.

Waypoints are samples of the trajectory, so they lie on it: its two ends, the end of every action,
points at most ``spacing_m`` of path apart, and between those the points the path's shape needs
(corners, the turns of a helix), chosen by Ramer-Douglas-Peucker simplification so that every
sample lies within ``tolerance_m`` of the polyline through the waypoints.

>>> from riskplan import export
>>> doc = export.plan_json("out/refine/trajectories/P1.json", source="candidate P1")   # doctest: +SKIP
>>> text = export.uuv_waypoints_yaml("out/refine/trajectories/P1.json")                 # doctest: +SKIP
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Annotated, Any, ClassVar, List, Literal, Optional, Tuple, Union

import numpy as np
from pydantic import Field, model_validator

from riskplan import _core
from riskplan import _io
from riskplan.artifacts import Artifact, Count, Number, NonNegative, Positive, Section, Text, Vec3, _Problem

__all__ = ["Waypoint", "PlanFile", "waypoints", "plan_json", "write_plan_json", "uuv_waypoints_yaml",
           "write_uuv_waypoints", "export_plan", "TOLERANCE_M", "SPACING_M", "MIN_SPEED_MPS"]

PathLike = Union[str, os.PathLike]
Traj = Union[PathLike, "_core.motion.Trajectory"]

#: Default largest distance of a trajectory sample from the waypoints' polyline (m).
TOLERANCE_M = 0.1
#: Default largest path length between consecutive waypoints (m); the shipped routes use 2-5 m.
SPACING_M = 5.0
#: Slowest max_forward_speed written to the YAML (m/s): a segment the plan flies at rest (a
#: station's dwell) still needs a speed to be reached at.
MIN_SPEED_MPS = 0.1

KINDS = ("start", "action_end", "spacing", "shape", "end")


@dataclass(frozen=True)
class Waypoint:
    """One waypoint: sample ``index`` of the trajectory, its time ``t`` (s), ``position`` (m), the
    nominal speed there (``speed_mps``), the largest speed of the samples from the previous
    waypoint to this one (``max_forward_speed_mps``; for the first, of those to the second), the
    ``heading`` (rad), the ``action`` it belongs to (index into the plan's actions) and its ``kind``
    (``start``, ``action_end``, ``spacing``, ``shape`` or ``end``)."""

    index: int
    t: float
    position: Tuple[float, float, float]
    speed_mps: float
    max_forward_speed_mps: float
    heading: float
    action: int
    kind: str


def _trajectory(t: Traj) -> "_core.motion.Trajectory":
    if isinstance(t, (str, os.PathLike)):
        return _core.motion.Trajectory.load(os.fspath(t))
    if not isinstance(t, _core.motion.Trajectory):
        raise TypeError(f"expected a riskplan._core.motion.Trajectory or the path of a trajectory file, got "
                        f"{type(t).__name__}")
    return t


def _check(name: str, v: Any, *, positive: bool) -> float:
    try:
        x = float(v)
    except (TypeError, ValueError):
        x = math.nan
    if not (math.isfinite(x) and (x > 0.0 if positive else x >= 0.0)):
        raise ValueError(f"{name} must be a finite number {'> 0' if positive else '>= 0'}, got {v!r}")
    return x


def _rdp(p: np.ndarray, a: int, b: int, tol: float) -> List[int]:
    """The indices strictly between a and b that Ramer-Douglas-Peucker keeps on p[a..b] at ``tol``."""
    keep, stack = [], [(a, b)]
    while stack:
        i, j = stack.pop()
        if j <= i + 1:
            continue
        seg, x = p[j] - p[i], p[i + 1:j] - p[i]
        l2 = float(seg @ seg)
        u = np.clip(x @ seg / l2, 0.0, 1.0) if l2 > 0.0 else np.zeros(len(x))
        d = np.linalg.norm(x - u[:, None] * seg, axis=1)
        k = int(np.argmax(d))
        if d[k] > tol:
            m = i + 1 + k
            keep.append(m)
            stack += [(i, m), (m, j)]
    return keep


def waypoints(trajectory: Traj, *, tolerance_m: float = TOLERANCE_M, spacing_m: float = SPACING_M) -> List[Waypoint]:
    """The trajectory's waypoints (see the module): its ends, each action's last sample, samples
    splitting each action's path into equal pieces of at most ``spacing_m`` (to the next sample),
    and the Ramer-Douglas-Peucker points at ``tolerance_m`` between them."""
    tr = _trajectory(trajectory)
    tol = _check("tolerance_m", tolerance_m, positive=True)
    spacing = _check("spacing_m", spacing_m, positive=True)
    p, v = np.asarray(tr.position, dtype=float), np.asarray(tr.velocity, dtype=float)
    n = len(p)
    if n == 0:
        raise ValueError(f"trajectory {tr.plan_id!r} has no samples")
    act = np.asarray(tr.action)
    s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))]  # arc length at each sample
    kind = {0: "start"}
    for i in np.flatnonzero(act[1:] != act[:-1]):  # the last sample of each action but the last
        kind.setdefault(int(i), "action_end")
    kind[n - 1] = "end" if n > 1 else "start"
    bounds = sorted(kind)
    for a, b in zip(bounds, bounds[1:]):
        pieces = math.ceil((s[b] - s[a]) / spacing - 1e-9)
        for j in range(1, pieces):
            i = int(np.searchsorted(s, s[a] + j * (s[b] - s[a]) / pieces))
            if a < i < b:
                kind.setdefault(i, "spacing")
    keys = sorted(kind)
    for a, b in zip(keys, keys[1:]):
        for i in _rdp(p, a, b, tol):
            kind[i] = "shape"
    idx = sorted(kind)
    speed = np.linalg.norm(v, axis=1)
    out = []
    for k, i in enumerate(idx):
        lo, hi = (idx[k - 1] + 1, i) if k > 0 else (0, idx[1] if len(idx) > 1 else 0)
        out.append(Waypoint(index=i, t=float(tr.t[i]), position=tuple(float(c) for c in p[i]),
                            speed_mps=float(speed[i]), max_forward_speed_mps=float(speed[lo:hi + 1].max()),
                            heading=float(tr.heading[i]), action=int(act[i]), kind=kind[i]))
    return out


# --- riskplan.plan -------------------------------------------------------------------------------


class WaypointDoc(Section):
    index: Count
    t_s: NonNegative
    position_m: Vec3
    speed_mps: NonNegative
    max_forward_speed_mps: NonNegative
    heading_rad: Number
    action: Count
    kind: Literal[KINDS]  # type: ignore[valid-type]


class DecimationDoc(Section):
    tolerance_m: Positive
    spacing_m: Positive


class SamplesDoc(Section):
    t: List[NonNegative]
    position: List[Vec3]
    velocity: List[Vec3]
    heading: List[Number]
    action: List[Count]

    @model_validator(mode="after")
    def _lengths(self) -> "SamplesDoc":
        for k in ("position", "velocity", "heading", "action"):
            if len(getattr(self, k)) != len(self.t):
                raise _Problem(k, f"expected {len(self.t)} samples (as many as t), got {len(getattr(self, k))}")
        return self


class PlanFile(Artifact):
    """``riskplan.plan``: a plan for a plan executor: its id, where it came from, its actions, its
    waypoints and its timed trajectory (docs/formats.md)."""

    FORMAT: ClassVar[str] = "riskplan.plan"

    plan_id: Annotated[str, Field(min_length=1)]
    source: Text
    actions: List[Text]
    duration_s: NonNegative
    length_m: NonNegative
    sample_rate_hz: Positive
    max_speed_mps: NonNegative
    decimation: DecimationDoc
    waypoints: Annotated[List[WaypointDoc], Field(min_length=1)]
    trajectory: SamplesDoc

    @model_validator(mode="after")
    def _consistent(self) -> "PlanFile":
        n = len(self.trajectory.t)
        for i, w in enumerate(self.waypoints):
            if w.index >= n:
                raise _Problem(f"waypoints[{i}].index", f"expected a sample index below {n}, got {w.index}")
            if self.actions and w.action >= len(self.actions):
                raise _Problem(f"waypoints[{i}].action", f"expected an index into actions (below "
                                                         f"{len(self.actions)}), got {w.action}")
        return self


def plan_json(trajectory: Traj, *, source: str, tolerance_m: float = TOLERANCE_M,
              spacing_m: float = SPACING_M) -> PlanFile:
    """The ``riskplan.plan`` document of a refined trajectory (a ``Trajectory`` or its file);
    ``source`` says in words where the plan came from (e.g. ``"candidate P1 of candidates.json"``,
    ``"route R2 of the scenario"``). ``.document()`` gives the plain data, :func:`write_plan_json`
    writes it."""
    tr = _trajectory(trajectory)
    if not isinstance(source, str):
        raise ValueError(f"source must be a string, got {type(source).__name__}")
    wps = waypoints(tr, tolerance_m=tolerance_m, spacing_m=spacing_m)
    v = np.asarray(tr.velocity, dtype=float)
    return PlanFile(
        plan_id=tr.plan_id, source=source, actions=list(tr.action_names), duration_s=tr.duration_s,
        length_m=tr.length_m, sample_rate_hz=tr.sample_rate_hz,
        max_speed_mps=float(np.linalg.norm(v, axis=1).max()),
        decimation={"tolerance_m": float(tolerance_m), "spacing_m": float(spacing_m)},
        waypoints=[{"index": w.index, "t_s": w.t, "position_m": list(w.position), "speed_mps": w.speed_mps,
                    "max_forward_speed_mps": w.max_forward_speed_mps, "heading_rad": w.heading, "action": w.action,
                    "kind": w.kind} for w in wps],
        trajectory={"t": np.asarray(tr.t).tolist(), "position": np.asarray(tr.position).tolist(),
                    "velocity": v.tolist(), "heading": np.asarray(tr.heading).tolist(),
                    "action": np.asarray(tr.action).tolist()})


def write_plan_json(path: PathLike, trajectory: Traj, *, source: str, **kw: Any) -> PlanFile:
    """Write :func:`plan_json` of ``trajectory`` to ``path`` (strict JSON, atomically); returns it."""
    doc = plan_json(trajectory, source=source, **kw)
    _io.write_json(path, doc.document())
    return doc


# --- UUV Simulator's waypoint YAML ---------------------------------------------------------------


def _num(x: float) -> str:
    """A number as the shipped files write it: ``-18``, ``0.5``, ``-17.25`` (millimetres at most)."""
    text = f"{x:.3f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _floor_mm(x: float) -> float:
    return math.floor(x * 1000.0 + 1e-9) / 1000.0


def uuv_waypoints_yaml(trajectory: Traj, *, tolerance_m: float = TOLERANCE_M, spacing_m: float = SPACING_M,
                       min_speed_mps: float = MIN_SPEED_MPS, inertial_frame_id: str = "world") -> str:
    """UUV Simulator's waypoint file (``uuv_control_utils``' ``WaypointSet`` YAML, as the
    tank-field data's ``waypoints_bluerov_*.yaml``) of a refined trajectory: ``inertial_frame_id``
    and a list of ``waypoints``, each with ``point`` [x, y, z] (m, to the millimetre),
    ``max_forward_speed`` (m/s: the largest nominal speed of the trajectory on the way to the
    point, at least ``min_speed_mps`` and never above the trajectory's top speed, rounded down to
    the mm/s), ``heading`` 0 and ``use_fixed_heading`` False (the vehicle heads along its path, as
    in the shipped files). Waypoints as :func:`waypoints`, less any that repeats the point before it
    (a station's dwell)."""
    tr = _trajectory(trajectory)
    floor = _check("min_speed_mps", min_speed_mps, positive=True)
    if not isinstance(inertial_frame_id, str) or not inertial_frame_id.strip():
        raise ValueError(f"inertial_frame_id must be a non-empty string, got {inertial_frame_id!r}")
    wps = waypoints(tr, tolerance_m=tolerance_m, spacing_m=spacing_m)
    top = float(np.linalg.norm(np.asarray(tr.velocity, dtype=float), axis=1).max())
    kept: List[Tuple[Tuple[float, ...], float]] = []
    for w in wps:
        point = tuple(round(c, 3) for c in w.position)
        speed = w.max_forward_speed_mps
        if kept and kept[-1][0] == point:  # the same point again: keep one, reached at the larger speed
            kept[-1] = (point, max(kept[-1][1], speed))
        else:
            kept.append((point, speed))
    lines = [f"# riskplan plan {tr.plan_id}: {len(kept)} waypoints along {tr.length_m:.1f} m, nominal "
             f"{tr.duration_s:.1f} s (riskplan.export.uuv_waypoints_yaml)",
             f"inertial_frame_id: {inertial_frame_id}", "waypoints:"]
    for point, speed in kept:
        v = _floor_mm(min(top, max(floor, speed)))
        lines += ["  -", f"    point: [{', '.join(_num(c) for c in point)}]", f"    max_forward_speed: {_num(v)}",
                  "    heading: 0", "    use_fixed_heading: False"]
    return "\n".join(lines) + "\n"


def write_uuv_waypoints(path: PathLike, trajectory: Traj, **kw: Any) -> str:
    """Write :func:`uuv_waypoints_yaml` of ``trajectory`` to ``path`` atomically; returns the text."""
    text = uuv_waypoints_yaml(trajectory, **kw)
    _io.atomic_write_text(path, text)
    return text


def export_plan(trajectory: Traj, out_dir: PathLike, *, source: str, tolerance_m: float = TOLERANCE_M,
                spacing_m: float = SPACING_M, min_speed_mps: float = MIN_SPEED_MPS) -> Tuple[str, str]:
    """Both files of a plan in ``out_dir``: ``<plan id>.plan.json`` and ``waypoints_<plan id>.yaml``;
    returns their paths."""
    tr = _trajectory(trajectory)
    os.makedirs(out_dir, exist_ok=True)
    j = os.path.join(os.fspath(out_dir), f"{tr.plan_id}.plan.json")
    y = os.path.join(os.fspath(out_dir), f"waypoints_{tr.plan_id}.yaml")
    write_plan_json(j, tr, source=source, tolerance_m=tolerance_m, spacing_m=spacing_m)
    write_uuv_waypoints(y, tr, tolerance_m=tolerance_m, spacing_m=spacing_m, min_speed_mps=min_speed_mps)
    return j, y
