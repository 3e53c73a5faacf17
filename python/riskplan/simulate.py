"""The simulation stage of the pipeline: a scenario and one refined trajectory -> Monte Carlo runs
of the C++ simulator ``riskplan::sim`` on the scenario's **true** scene (never the occupancy map:
the map is what the planner believed, the scene is what is there).

>>> from riskplan import simulate
>>> r = simulate.simulate("scenarios/tank_field.yaml", "out/tank_field/refine/trajectories/P1.json",
...                       runs=200, seed=1)                                    # doctest: +SKIP
>>> r.collided.mean(), r.exec_time_s.mean(), r.real_time_factor             # doctest: +SKIP

How the scenario maps onto the simulator (``riskplan._core.sim``; ``riskplan._options.fill``
copies each setting into the C++ field of its name):

- ``vehicle``: the physics (``VehicleParams``, its ``thrusters`` a ``ThrusterParams``);
- ``environment``: water density, the ocean current (``CurrentParams``), the navigation error
  (``NavigationParams``) and the per-run perturbations of scene objects (``Perturbation``);
- ``simulation``: the run options (``SimOptions``), the controller gains (``ControllerParams``)
  and the Monte Carlo defaults (``runs``, ``seed``, ``workers``).

Position fixes at inspections (``environment.navigation.fixes_at_inspections``) happen at the end
of the trajectory's inspect actions. Which actions inspect is read from the action table of the
model the trajectory was refined from (``roadmap.json``, reached through the ``refine.json`` that
lists the trajectory and the ``model.json`` it names; docs/formats.md), or for a route written by
hand from the ``routes.json`` that lists it (its ``inspections``), never from the names' spelling.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from riskplan import _core
from riskplan import _frames
from riskplan import artifacts as _artifacts
from riskplan import scenario as _scenario
from riskplan._io import atomic_write_text
from riskplan._options import fill, scenario_keys

__all__ = ["sim_config", "simulator", "fix_actions", "TrajectoryModel", "trajectory_model", "simulate", "Simulation",
           "RUN_COLUMNS", "runs_csv", "OUTCOMES"]

PathLike = Union[str, os.PathLike]
Progress = Optional[Callable[[int, int], None]]

#: The outcomes of a run, as the C++ ``Outcome`` names them.
OUTCOMES = ("completed", "timeout", "collision", "diverged")


# --- the C++ structs from the scenario ------------------------------------------------------------


def _thrusters(s: "_scenario.Scenario") -> "_core.sim.ThrusterParams":
    t = s.vehicle.thrusters
    layout = [fill(_core.sim.Thruster(), {"vehicle.thrusters.layout[]": th}, validate=False) for th in t.layout]
    return fill(_core.sim.ThrusterParams(), {"vehicle.thrusters": t}, derived={"layout": layout})


def vehicle_params(s: "_scenario.Scenario") -> "_core.sim.VehicleParams":
    """The scenario's vehicle as ``riskplan._core.sim.VehicleParams`` (every physical field from
    ``vehicle``, the thrusters from ``vehicle.thrusters``)."""
    return fill(_core.sim.VehicleParams(), {"vehicle": s.vehicle}, derived={"thrusters": _thrusters(s)})


def perturbations(s: "_scenario.Scenario") -> List["_core.sim.Perturbation"]:
    """``environment.perturbations`` as ``riskplan._core.sim.Perturbation`` (one per object)."""
    return [fill(_core.sim.Perturbation(), {"environment.perturbations[]": p}) for p in s.environment.perturbations]


def sim_config(s: "_scenario.Scenario") -> "_core.sim.SimConfig":
    """The whole ``riskplan._core.sim.SimConfig`` of a scenario: ``vehicle``, ``environment`` and
    ``simulation`` (see the module doc)."""
    env, sim = s.environment, s.simulation
    return fill(_core.sim.SimConfig(), {}, derived={
        "vehicle": vehicle_params(s),
        "environment": fill(_core.sim.EnvironmentParams(), {"environment": env}),
        "current": fill(_core.sim.CurrentParams(), {"environment.current": env.current}),
        "navigation": fill(_core.sim.NavigationParams(), {"environment.navigation": env.navigation}),
        "perturbations": perturbations(s),
        "controller": fill(_core.sim.ControllerParams(), {"simulation.controller": sim.controller}),
        "options": fill(_core.sim.SimOptions(), {"simulation": sim}),
    })


def simulator(s: "_scenario.Scenario", scene: Optional["_core.mapping.Scene"] = None) -> "_core.sim.Simulator":
    """A ``riskplan._core.sim.Simulator`` of the scenario's true scene (built from ``scene`` when
    not given) with :func:`sim_config`."""
    config = sim_config(s)
    try:
        return _core.sim.Simulator(_scenario.build_scene(s) if scene is None else scene, config)
    except ValueError as e:  # e.g. a thruster layout that cannot make every wrench: name the scenario's keys
        raise ValueError(scenario_keys(str(e))) from None


# --- the trajectory's model: which actions inspect ------------------------------------------------


@dataclass(frozen=True)
class TrajectoryModel:
    """Where a trajectory came from: the ``refine.json`` that lists it and the ``roadmap.json`` of
    its model (a candidate), or the ``routes.json`` that lists it (a route written by hand), and
    per trajectory action whether it is an inspection (by the action table, or the route's
    inspections)."""

    refine_json: Optional[str]
    roadmap_json: Optional[str]
    inspections: Tuple[int, ...]
    note: Optional[str] = None
    routes_json: Optional[str] = None


def _find_listing(trajectory_path: str, name: str, cls, entries: str):
    """The artifact ``name`` (refine.json or routes.json; beside the trajectory, or in the folder
    above ``trajectories/``) whose ``entries`` list this trajectory file, with the entry's index."""
    here = os.path.dirname(os.path.abspath(trajectory_path))
    for folder in (here, os.path.dirname(here)):
        path = os.path.join(folder, name)
        if not os.path.exists(path):
            continue
        doc = _artifacts.read(path, cls)
        for i, p in enumerate(getattr(doc, entries)):
            if p.trajectory is not None and _same(_artifacts.resolve(path, p.trajectory), trajectory_path):
                return path, doc, i
    return None


def _find_refine_json(trajectory_path: str) -> Optional[Tuple[str, "_artifacts.RefineFile", int]]:
    """The refine.json (beside the trajectory, or in the folder above ``trajectories/``) whose
    plans list this trajectory file, with the plan's index."""
    return _find_listing(trajectory_path, "refine.json", _artifacts.RefineFile, "plans")


def _same(a: str, b: str) -> bool:
    a, b = os.path.abspath(a), os.path.abspath(b)
    return os.path.normpath(a) == os.path.normpath(b) or (os.path.exists(a) and os.path.exists(b) and os.path.samefile(a, b))


def trajectory_model(trajectory_path: PathLike, trajectory: "_core.motion.Trajectory") -> TrajectoryModel:
    """Which of the trajectory's actions are inspections: for a candidate, from the action table
    of the model it was refined from (the refine.json that lists the file -> its model.json ->
    roadmap.json); for a route written by hand, from the routes.json that lists the file (its
    ``inspections``, the actions refine_routes made from the route's inspect legs).

    A trajectory neither lists (one written by hand or by a script) has no model: no action
    counts as an inspection, and ``note`` says so.

    Raises ``riskplan._core.mapping.ArtifactError`` (a ValueError) naming the file and key when the
    refine.json, model.json, roadmap.json or routes.json is malformed, the trajectory names an
    action that the action table does not have, or the trajectory is not the one routes.json
    describes (its SHA-256 or its actions differ).
    """
    from riskplan import model as _model

    p = os.fspath(trajectory_path)
    found = _find_refine_json(p)
    if found is None:
        route = _find_listing(p, "routes.json", _artifacts.RoutesFile, "routes")
        if route is not None:
            return _route_model(p, trajectory, *route)
        note = (f"{p}: no refine.json lists this trajectory (nor a routes.json), so no action is known to be an "
                "inspection (no position fixes)") if len(trajectory.action_names) else None
        return TrajectoryModel(None, None, (), note)
    refine_json, doc, index = found
    model_json = _artifacts.resolve(refine_json, doc.model)
    _, mdoc = _model.read_model(os.path.dirname(model_json))
    roadmap_json = _artifacts.resolve(model_json, mdoc.roadmap)
    roadmap = _core.mapping.Roadmap.load(roadmap_json)
    table = {a.name.lower(): a for a in roadmap.actions}
    inspections = []
    for i, name in enumerate(trajectory.action_names):
        a = table.get(name.strip().strip("()").lower())
        if a is None:
            raise _artifacts.error(p, f"actions[{i}]", f"{name!r} is not in the action table of {roadmap_json} (the "
                                                       f"model {refine_json} names for plan {doc.plans[index].id})")
        if a.kind == _core.mapping.ActionKind.inspect:
            inspections.append(i)
    return TrajectoryModel(refine_json, roadmap_json, tuple(inspections))


def _route_model(path: str, trajectory: "_core.motion.Trajectory", routes_json: str, doc: "_artifacts.RoutesFile",
                 index: int) -> TrajectoryModel:
    """The inspections of a route's trajectory, from the routes.json entry that lists it, after
    checking that the file is the one refined (its SHA-256 and its actions)."""
    r = doc.routes[index]
    key = f"routes[{index}]"
    if _artifacts.sha256(path) != r.trajectory_sha256:
        raise _artifacts.error(routes_json, f"{key}.trajectory_sha256", f"{path} changed since the route {r.id} was "
                                                                         "refined (refine the routes again)")
    names = [a.strip().strip("()") for a in r.actions]
    if list(trajectory.action_names) != names:
        raise _artifacts.error(routes_json, f"{key}.actions", f"the actions of {path} are not the route {r.id}'s "
                                                              f"({len(trajectory.action_names)} against {len(names)})")
    return TrajectoryModel(None, None, tuple(r.inspections), routes_json=routes_json)


def fix_actions(s: "_scenario.Scenario", model: TrajectoryModel) -> List[int]:
    """The trajectory actions after whose end a position fix happens: the inspections, when
    ``environment.navigation.fixes_at_inspections`` is on."""
    return list(model.inspections) if s.environment.navigation.fixes_at_inspections else []


# --- Monte Carlo ----------------------------------------------------------------------------------


#: The per-run arrays of a result, with their units (the CSV's columns after run, seed, outcome).
RUN_ARRAYS = ("exec_time_s", "min_clearance_m", "contacts", "near_misses", "energy_j", "distance_m",
              "rms_tracking_error_m", "max_tracking_error_m", "final_nav_error_m")
#: The columns of the runs CSV (docs/formats.md).
RUN_COLUMNS = ("run", "seed", "outcome", "collided") + RUN_ARRAYS + ("min_clearance_object",)


@dataclass
class Simulation:
    """Monte Carlo runs of one trajectory: per-run NumPy arrays (index = run index; ``collided``:
    at least one contact), the incidents, and the totals. ``histories`` maps a run index to its ``riskplan._core.sim.History``
    for the runs asked for."""

    scenario: str
    trajectory: str
    plan_id: str
    duration_s: float
    length_m: float
    runs: int
    seed: int
    workers: int
    fixes: List[int]
    outcome: np.ndarray
    collided: np.ndarray
    arrays: Dict[str, np.ndarray]
    min_clearance_object: List[str]
    incidents: List[dict]
    simulated_s: float
    wall_s: float
    real_time_factor: float
    histories: Dict[int, object] = field(default_factory=dict)
    notes: List[str] = field(default_factory=list)

    warning_distance_m: float = 0.0

    @property
    def exec_time_s(self) -> np.ndarray:
        """(runs,) simulated time until each run ended (s)."""
        return self.arrays["exec_time_s"]

    @property
    def min_clearance_m(self) -> np.ndarray:
        """(runs,) smallest hull-to-structure distance of each run (m; <= 0: contact)."""
        return self.arrays["min_clearance_m"]

    @property
    def energy_j(self) -> np.ndarray:
        """(runs,) thruster and hotel energy (J)."""
        return self.arrays["energy_j"]

    def outcome_counts(self) -> Dict[str, int]:
        return {k: int(np.count_nonzero(self.outcome == k)) for k in OUTCOMES}

    def __repr__(self) -> str:
        counts = ", ".join(f"{v} {k}" for k, v in self.outcome_counts().items() if v)
        t = self.exec_time_s[self.outcome == "completed"] if self.runs else np.zeros(0)
        head = (f"Simulation of {self.plan_id} ({self.scenario}): {self.runs} runs (seed {self.seed}), "
                f"{counts or 'no runs'}; {int(np.count_nonzero(self.collided))} collided")
        body = [f"nominal {self.duration_s:.1f} s over {self.length_m:.1f} m; completed runs' execution time "
                + (f"mean {t.mean():.1f} s, {t.min():.1f}-{t.max():.1f} s" if t.size else "-"),
                f"{self.simulated_s:.0f} s simulated in {self.wall_s:.1f} s ({self.real_time_factor:.0f}x real time); "
                f"{len(self.histories)} histories kept, {len(self.incidents)} incidents"]
        return _frames.lines(head, body)

    def to_dataframe(self):
        """One row per run, indexed by ``run`` (the runs CSV's columns, docs/formats.md): ``seed``,
        ``outcome``, ``collided``, then the per-run quantities with their units in the names
        (``exec_time_s``, ``min_clearance_m``, ``energy_j``, ...) and ``min_clearance_object``.
        Needs pandas (``pip install riskplan[pandas]``)."""
        pd = _frames.pandas()
        cols = {"run": np.arange(self.runs), "seed": np.full(self.runs, self.seed), "outcome": np.asarray(self.outcome, dtype=str),
                "collided": np.asarray(self.collided, dtype=bool)}
        cols.update({k: np.asarray(self.arrays[k]) for k in RUN_ARRAYS})
        cols["min_clearance_object"] = list(self.min_clearance_object)
        return pd.DataFrame(cols, columns=list(RUN_COLUMNS)).set_index("run")

    def to_dict(self) -> dict:
        """The ``riskplan simulate --json`` document (docs/cli.md): the contract's ``runs``,
        ``simulated_s``, ``wall_s``, ``real_time_factor``, ``exec_time`` (s), ``collided`` and
        ``min_clearance`` (m) per run, then the rest with unit keys."""
        a = self.arrays
        n = max(self.runs, 1)
        collisions = int(np.count_nonzero(self.collided))
        return {
            "scenario": self.scenario,
            "trajectory": self.trajectory,
            "plan_id": self.plan_id,
            "runs": self.runs,
            "seed": self.seed,
            "workers": self.workers,
            "simulated_s": self.simulated_s,
            "wall_s": self.wall_s,
            "real_time_factor": self.real_time_factor,
            "exec_time": a["exec_time_s"].tolist(),
            "collided": [bool(c) for c in self.collided],
            "min_clearance": a["min_clearance_m"].tolist(),
            "outcomes": self.outcome_counts(),
            "outcome": [str(o) for o in self.outcome],
            "collision_probability": collisions / n,
            "nominal_duration_s": self.duration_s,
            "nominal_length_m": self.length_m,
            "fix_actions": list(self.fixes),
            "contacts": a["contacts"].tolist(),
            "near_misses": a["near_misses"].tolist(),
            "energy_j": a["energy_j"].tolist(),
            "distance_m": a["distance_m"].tolist(),
            "rms_tracking_error_m": a["rms_tracking_error_m"].tolist(),
            "max_tracking_error_m": a["max_tracking_error_m"].tolist(),
            "final_nav_error_m": a["final_nav_error_m"].tolist(),
            "min_clearance_object": list(self.min_clearance_object),
            "incidents": list(self.incidents),
            "summary": _summary(self),
            "notes": list(self.notes),
        }


def _stats(x: np.ndarray) -> dict:
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    if x.size == 0:
        return {"mean": None, "std": None, "min": None, "max": None}
    return {"mean": float(x.mean()), "std": float(x.std(ddof=1)) if x.size > 1 else 0.0,
            "min": float(x.min()), "max": float(x.max())}


def _summary(r: Simulation) -> dict:
    """Mean, standard deviation, min and max of each per-run quantity (finite values)."""
    return {k: _stats(v) for k, v in r.arrays.items()}


def _incident(i) -> dict:
    return {"run": int(i.run), "kind": i.kind, "t_s": float(i.t_s), "duration_s": float(i.duration_s),
            "position_m": [float(v) for v in i.position_m], "object": i.object, "distance_m": float(i.distance_m)}


def simulate(scenario: Union[PathLike, "_scenario.Scenario"], trajectory: PathLike, *, runs: Optional[int] = None,
             seed: Optional[int] = None, workers: Optional[int] = None, history_runs: Sequence[int] = (),
             progress: Progress = None, scene=None) -> Simulation:
    """Fly the trajectory ``runs`` times in the scenario's true scene.

    Parameters
    ----------
    scenario : Scenario or path
    trajectory : path
        A trajectory JSON (``riskplan refine``'s ``trajectories/<id>.json``).
    runs, seed, workers : int, optional
        Default ``simulation.runs``, ``simulation.seed``, ``simulation.workers`` (0: all cores).
        The results do not depend on ``workers``.
    history_runs : run indices
        Runs whose state history is kept (``Simulation.histories``).
    progress : callable(done, total), optional
        Called from this thread while the runs go on; it may raise KeyboardInterrupt to stop.

    Raises
    ------
    riskplan._core.mapping.ArtifactError
        (a ValueError) naming the file and key of a malformed trajectory or of its model's files.
    ValueError
        For a history run index outside [0, runs).
    """
    s = scenario if isinstance(scenario, _scenario.Scenario) else _scenario.load(scenario)
    path = os.fspath(trajectory)
    traj = _core.motion.Trajectory.load(path)
    tm = trajectory_model(path, traj)
    fixes = fix_actions(s, tm)
    runs = s.simulation.runs if runs is None else int(runs)
    seed = s.simulation.seed if seed is None else int(seed)
    workers = s.simulation.workers if workers is None else int(workers)
    bad = [h for h in history_runs if not 0 <= int(h) < runs]
    if bad:
        raise ValueError(f"history run {bad[0]} is not a run index in [0, {runs})")
    sim = simulator(s, scene)
    mc = sim.monte_carlo(traj, runs, seed, workers, fix_actions=fixes, history_runs=sorted({int(h) for h in history_runs}),
                         progress=progress)
    return _result(s, path, traj, mc, runs, seed, workers, fixes, tm)


def _result(s, path, traj, mc, runs, seed, workers, fixes, tm) -> Simulation:
    notes = [tm.note] if tm.note else []
    return Simulation(
        scenario=s.name, trajectory=path, plan_id=traj.plan_id, duration_s=float(traj.duration_s),
        length_m=float(traj.length_m), runs=runs, seed=seed, workers=workers, fixes=list(fixes),
        outcome=np.asarray(mc.outcome).astype(str), collided=np.asarray(mc.collided, dtype=bool),
        arrays={k: np.asarray(getattr(mc, k)) for k in RUN_ARRAYS},
        min_clearance_object=[r.min_clearance_object for r in mc.runs],
        incidents=[_incident(i) for i in mc.incidents], simulated_s=float(mc.simulated_s), wall_s=float(mc.wall_s),
        real_time_factor=float(mc.real_time_factor), histories={int(h.run): h for h in mc.histories}, notes=notes,
        warning_distance_m=s.simulation.warning_distance_m)


# --- the runs CSV ---------------------------------------------------------------------------------


def _cell(v) -> str:
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v)) if np.isfinite(v) else ""
    text = str(v)
    if any(c in text for c in ',"\n\r'):
        return '"' + text.replace('"', '""') + '"'
    return text


def runs_csv(r: Simulation) -> str:
    """One row per run (docs/formats.md, "runs CSV"): ``run``, ``seed`` (the experiment's: run i
    is reproduced by seed and run index), ``outcome``, ``collided``, then the per-run quantities
    with their units in the column names; an empty cell is a value that is not finite."""
    lines = [",".join(RUN_COLUMNS)]
    for i in range(r.runs):
        row = [i, r.seed, r.outcome[i], bool(r.collided[i])] + [r.arrays[k][i] for k in RUN_ARRAYS]
        row.append(r.min_clearance_object[i])
        lines.append(",".join(_cell(v) for v in row))
    return "\n".join(lines) + "\n"


def write_runs_csv(path: PathLike, r: Simulation) -> None:
    """:func:`runs_csv` written to ``path`` atomically."""
    atomic_write_text(path, runs_csv(r))


# --- state histories ------------------------------------------------------------------------------


#: The arrays of a ``riskplan._core.sim.History`` (rows are samples), with their units.
HISTORY_ARRAYS = ("t_s", "position_m", "velocity_mps", "attitude_rad", "estimated_position_m",
                  "reference_position_m", "current_mps", "thrust_n", "clearance_m")


def histories_npz(r: Simulation) -> bytes:
    """The kept histories as a NumPy ``.npz`` (docs/formats.md): ``runs`` (the run indices) and per
    run ``run<i>/<array>`` for each of :data:`HISTORY_ARRAYS`."""
    import io

    arrays = {"runs": np.array(sorted(r.histories), dtype=np.int64)}
    for i, h in sorted(r.histories.items()):
        for name in HISTORY_ARRAYS:
            arrays[f"run{i}/{name}"] = np.asarray(getattr(h, name))
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    return buf.getvalue()


def write_histories(path: PathLike, r: Simulation) -> None:
    """:func:`histories_npz` written to ``path`` atomically."""
    from riskplan._io import atomic_write_bytes

    atomic_write_bytes(path, histories_npz(r))
