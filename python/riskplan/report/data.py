"""What a report shows, read from the experiment store and the artifacts its config names.

:func:`load` reads one experiment of a store (``riskplan.pipeline.store``): its plans, runs, run
histories and documents (assessment, selection, stages), and the artifacts named by the
experiment's config: the occupancy map (a horizontal slice at the mission depth), the scenario (the
true structures), each plan's trajectory file (the planned path) and the calibration document.
An optional piece that is missing or unreadable leaves a note in :attr:`ReportData.notes` and the
figure that needs it is left out; only a store that cannot be read, or an experiment it does not
hold, is an error (:class:`ReportError`, naming the file).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np

from riskplan.pipeline.store import ExperimentRecord, PlanRecord, Store, StoreError

__all__ = ["ReportData", "MapSlice", "ReportError", "load", "OUTCOME_COMPLETED", "MAP_CELLS_MAX"]

PathLike = Union[str, os.PathLike]

OUTCOME_COMPLETED = "completed"
#: The largest occupancy slice queried (cells); a coarser grid than the map's voxels above it.
MAP_CELLS_MAX = 400 * 400


class ReportError(StoreError):
    """A store that holds no experiment, or not the one asked for (the message names the file)."""


@dataclass(frozen=True)
class MapSlice:
    """The occupancy map's voxel states on a horizontal grid at height ``z_m``: ``state[j, i]`` is
    the state (0 unknown, 1 free, 2 occupied: ``OccupancyMap.state``) at the centre of cell (i, j),
    whose x edges are ``x_edges[i]..x_edges[i + 1]`` and y edges ``y_edges[j]..y_edges[j + 1]`` (m)."""

    path: str
    z_m: float
    resolution_m: float
    x_edges: np.ndarray
    y_edges: np.ndarray
    state: np.ndarray


@dataclass
class ReportData:
    """One experiment as the report shows it. ``runs[plan_id]`` holds the store's run columns
    (``Store.runs``); ``histories[plan_id][run_index]`` the flown histories; ``paths[plan_id]`` the
    planned path (N x 3, m) from the plan's trajectory file; ``primitives`` the scenario's true
    structures (``riskplan.scenario.Primitive``); ``calibration`` the edge calibration document
    (``riskplan.calibrate.CalibrationFile``); ``collision_model`` the scenario's ``model.collision``
    ("recovery" or "dead_end"). Every piece but the store's experiment and plans may be
    missing (None or empty); ``notes`` say which and why."""

    db_path: str
    experiment: ExperimentRecord
    plans: List[PlanRecord]
    runs: Dict[str, Dict[str, np.ndarray]]
    histories: Dict[str, Dict[int, Dict[str, Any]]]
    assessment: Optional[Dict[str, Any]]
    selection: Optional[Dict[str, Any]]
    stages: Optional[Dict[str, Any]]
    paths: Dict[str, np.ndarray] = field(default_factory=dict)
    map_slice: Optional[MapSlice] = None
    primitives: Optional[list] = None
    seafloor_z: Optional[float] = None
    collision_model: Optional[str] = None
    calibration: Optional[Any] = None
    notes: List[str] = field(default_factory=list)

    @property
    def config(self) -> Dict[str, Any]:
        return self.experiment.config

    @property
    def plan_ids(self) -> List[str]:
        return [p.plan_id for p in self.plans]

    @property
    def chosen(self) -> Optional[str]:
        """The selected plan's id (None without a selection document)."""
        return None if self.selection is None else self.selection.get("chosen")

    @property
    def runner_up(self) -> Optional[str]:
        return None if self.selection is None else self.selection.get("runner_up")

    def plan(self, plan_id: str) -> PlanRecord:
        for p in self.plans:
            if p.plan_id == plan_id:
                return p
        raise KeyError(plan_id)

    def plan_assessment(self, plan_id: str) -> Optional[Dict[str, Any]]:
        """The assessment document's entry of the plan (None when it has none)."""
        if self.assessment is None:
            return None
        return (self.assessment.get("plans") or {}).get(plan_id)

    def completed_times(self, plan_id: str) -> np.ndarray:
        """The execution times (s) of the plan's completed runs."""
        r = self.runs.get(plan_id)
        if r is None or r["run_index"].size == 0:
            return np.zeros(0)
        ok = r["outcome"] == OUTCOME_COMPLETED
        t = r["exec_time_s"][ok]
        return t[np.isfinite(t)]

    def counts(self, plan_id: str) -> Tuple[int, int, int]:
        """(runs, collided runs, runs not completed) of the plan."""
        r = self.runs.get(plan_id)
        if r is None:
            return 0, 0, 0
        n = int(r["run_index"].size)
        return n, int(np.count_nonzero(r["collided"])), int(np.count_nonzero(r["outcome"] != OUTCOME_COMPLETED))


def _open(db_path: PathLike) -> Store:
    path = os.fspath(db_path)
    if os.path.isdir(path):
        raise ReportError(f"{path}: a folder, expected a riskplan store file (riskplan.db)")
    if os.path.exists(path) and os.path.getsize(path) == 0:
        raise ReportError(f"{path}: an empty file, expected a riskplan store (riskplan.db)")
    return Store(path, create=False)


def _pick(db: Store, experiment: Optional[int]) -> ExperimentRecord:
    exps = db.experiments()
    if not exps:
        raise ReportError(f"{db.path}: the store holds no experiment (run 'riskplan run' first)")
    if experiment is None:
        return exps[-1]
    for e in exps:
        if e.id == experiment:
            return e
    ids = ", ".join(str(e.id) for e in exps)
    raise ReportError(f"{db.path}: no experiment {experiment}; the store holds experiments {ids}")


def _resolve(path: Optional[str], base: str) -> Optional[str]:
    if not path:
        return None
    return path if os.path.isabs(path) else os.path.normpath(os.path.join(base, path))


def load(db_path: PathLike, experiment: Optional[int] = None) -> ReportData:
    """Read experiment ``experiment`` (its id; default the latest) of the store ``db_path`` and the
    artifacts its config names. Raises :class:`ReportError` (a ValueError) naming the file when the
    store holds no experiment or not that one, ``riskplan.pipeline.store.StoreError`` when the file is
    not a riskplan store, OSError when it cannot be opened."""
    with _open(db_path) as db:
        e = _pick(db, experiment)
        plans = db.plans(e.id)
        data = ReportData(
            db_path=db.path, experiment=e, plans=plans,
            runs={p.plan_id: db.runs(e.id, p.plan_id) for p in plans},
            histories={p.plan_id: db.histories(e.id, p.plan_id) for p in plans},
            assessment=db.document(e.id, "assessment"), selection=db.document(e.id, "selection"),
            stages=db.document(e.id, "stages"))
    base = _resolve(e.config.get("out_dir"), os.path.dirname(os.path.abspath(data.db_path))) \
        or os.path.dirname(os.path.abspath(data.db_path))
    if not plans:
        data.notes.append(f"experiment {e.id} has no plans stored yet")
    if data.assessment is None:
        data.notes.append("no assessment document in the store: the table has no metrics and the calibration "
                          "plot is left out")
    if data.selection is None:
        data.notes.append("no selection document in the store: no plan is marked as selected")
    _load_paths(data, base)
    _load_scene(data, _resolve(e.config.get("scenario_path") or e.scenario_path, base))
    _load_map(data, _resolve(e.config.get("map_path"), base))
    _load_calibration(data, _resolve(e.config.get("calibration_json"), base))
    return data


def _problem(e: BaseException) -> str:
    return str(e).splitlines()[0] if str(e) else type(e).__name__


def _load_paths(data: ReportData, base: str) -> None:
    from riskplan import _core

    for p in data.plans:
        path = _resolve(p.trajectory_path, base)
        if path is None or not os.path.exists(path):
            data.notes.append(f"plan {p.plan_id}: trajectory file {path or '(none)'} not found: its planned path is "
                              "not drawn")
            continue
        try:
            pos = np.asarray(_core.motion.Trajectory.load(path).position, dtype=float)
        except Exception as ex:  # any unreadable file is a note, not a failed report
            data.notes.append(f"plan {p.plan_id}: cannot read the trajectory {path}: {_problem(ex)}")
            continue
        if pos.ndim == 2 and pos.shape[0] > 0 and pos.shape[1] == 3:
            data.paths[p.plan_id] = pos


def _load_scene(data: ReportData, path: Optional[str]) -> None:
    from riskplan import scenario as _scenario

    if path is None:
        data.notes.append("the experiment names no scenario: the true structures are not drawn")
        return
    try:
        s = _scenario.load(path)
        data.primitives = _scenario.scene_spec(s)
        data.seafloor_z = float(s.scene.seafloor_z)
        data.collision_model = s.model.collision
    except Exception as ex:
        data.notes.append(f"cannot read the scenario {path}: {_problem(ex)}: the true structures are not drawn")


def mission_depth(data: ReportData) -> Optional[float]:
    """The height of the map slice (m, z up): the median height of the selected plan's planned path
    (else of every planned path), None without paths."""
    chosen = data.chosen
    pts = [data.paths[chosen]] if chosen in data.paths else list(data.paths.values())
    if not pts:
        return None
    return float(np.median(np.concatenate([p[:, 2] for p in pts])))


def _slice(occ, path: str, z: float, lo: np.ndarray, hi: np.ndarray) -> MapSlice:
    res = float(occ.resolution)
    step = res
    nx, ny = (max(1, int(np.ceil((hi[k] - lo[k]) / step))) for k in (0, 1))
    while nx * ny > MAP_CELLS_MAX:
        step *= 2.0
        nx, ny = (max(1, int(np.ceil((hi[k] - lo[k]) / step))) for k in (0, 1))
    xe = lo[0] + step * np.arange(nx + 1)
    ye = lo[1] + step * np.arange(ny + 1)
    xc, yc = (xe[:-1] + xe[1:]) / 2.0, (ye[:-1] + ye[1:]) / 2.0
    gx, gy = np.meshgrid(xc, yc)
    # The voxel layer that holds z: query at its centre, so the slice does not straddle two layers.
    zc = (np.floor(z / res) + 0.5) * res
    pts = np.column_stack([gx.ravel(), gy.ravel(), np.full(gx.size, zc)])
    state = np.asarray(occ.state(pts), dtype=np.uint8).reshape(ny, nx)
    return MapSlice(path=path, z_m=float(zc), resolution_m=step, x_edges=xe, y_edges=ye, state=state)


def _load_map(data: ReportData, path: Optional[str]) -> None:
    from riskplan import _core

    if path is None:
        data.notes.append("the experiment names no map: the occupancy slice is not drawn")
        return
    z = mission_depth(data)
    if z is None:
        data.notes.append("no planned path to take the mission depth from: the occupancy slice is not drawn")
        return
    try:
        occ = _core.mapping.OccupancyMap.load(path)
    except Exception as ex:
        data.notes.append(f"cannot read the map {path}: {_problem(ex)}: the occupancy slice is not drawn")
        return
    lo, hi = (np.asarray(v, dtype=float) for v in (occ.bounds or occ.known_bounds))
    if not np.all(hi > lo):
        data.notes.append(f"the map {path} knows no space: the occupancy slice is not drawn")
        return
    data.map_slice = _slice(occ, path, z, lo, hi)


def _load_calibration(data: ReportData, path: Optional[str]) -> None:
    if path is None:
        return  # optional: the experiment was run without a calibration
    from riskplan import calibrate as _calibrate

    try:
        data.calibration = _calibrate.read(path)
    except Exception as ex:
        data.notes.append(f"cannot read the calibration {path}: {_problem(ex)}: the edge reliability diagram is "
                          "left out")
