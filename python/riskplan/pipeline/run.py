"""``riskplan run``: the whole pipeline on one scenario (docs/pipeline.md).

map -> model -> gamma sweep -> refinement of the candidates -> refinement of the scenario's
hand-written routes -> Monte Carlo simulation of every plan (into the store) -> metrics and
selection (``assessment.json``) -> the chosen plan for a plan executor (``selected/``) -> report.

Each stage reads the previous stage's artifact from the output folder and writes its own there; a
stage whose inputs have not changed since it last ran (``pipeline.json``, :mod:`.stages`) is not
run again, and the simulation stage only flies the runs that the store does not hold yet, so a run
interrupted at any point resumes where it stopped.

>>> from riskplan.pipeline import run
>>> result = run.run("scenarios/tank_field.yaml", run.RunOptions(runs=100, workers=2))  # doctest: +SKIP
>>> print(run.table(result))                                                          # doctest: +SKIP
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from riskplan import _frames
from riskplan import artifacts as _artifacts
from riskplan import scenario as _scenario
from riskplan._io import write_json
from riskplan.pipeline import NoPlanError
from riskplan.pipeline.progress import StageProgress
from riskplan.pipeline.stages import StageRecords, digest
from riskplan.pipeline.store import PlanRecord, Store

__all__ = ["NoPlanError", "RunOptions", "PipelineResult", "PlanRow", "run", "table", "STAGES", "experiment_key"]

PathLike = Union[str, os.PathLike]

#: The stages in order, as the progress display and pipeline.json name them.
STAGES = ("map", "model", "sweep", "refine", "routes", "simulate", "assess", "export", "report")

#: Scenario sections each file-producing stage reads (its inputs digest covers them).
_READS = {
    "map": ("scene", "mission", "sonar", "map"),
    "model": ("scene", "mission", "map", "roadmap", "model", "vehicle"),
    "sweep": ("sweep",),
    "refine": ("mission", "roadmap", "motion", "vehicle"),
    "routes": ("mission", "roadmap", "motion", "vehicle", "routes"),
}
#: Simulation settings that do not change a run's result (they are not part of the experiment key).
_NOT_IN_KEY = ("runs", "seed", "workers")


@dataclass
class RunOptions:
    """What ``riskplan run`` is asked: ``runs`` per plan (default ``simulation.runs``), ``workers``
    (local processes or Dask workers; 0: the machine's cores), ``executor`` ("local" or "dask"),
    ``scheduler`` (a Dask scheduler address; none: a LocalCluster of ``workers``), ``db`` (default
    OUT/riskplan.db), ``out`` (default out/<scenario name>), ``seed`` (the experiment seed, default
    ``simulation.seed``), ``strategy`` (default ``assessment.strategy``), ``adaptive`` (default
    ``assessment.adaptive``), ``history_runs`` (runs per plan whose flown path is kept), ``force``
    (run every stage even when its inputs have not changed)."""

    runs: Optional[int] = None
    workers: int = 0
    executor: str = "local"
    scheduler: Optional[str] = None
    db: Optional[PathLike] = None
    out: Optional[PathLike] = None
    seed: Optional[int] = None
    strategy: Optional[str] = None
    adaptive: Optional[bool] = None
    history_runs: int = 3
    force: bool = False


@dataclass
class PlanRow:
    """One row of the result table: a plan (candidate or route) and its figures."""

    plan_id: str
    source: str
    label: str
    planning_time_s: Optional[float]
    high_level_length: Optional[int]
    low_level_length_m: Optional[float]
    runs: int
    mean_s: Optional[float]
    variance_s2: Optional[float]
    entropy_bits: Optional[float]
    cvar_s: Optional[float]
    collision: Dict[str, Any]
    failure: Dict[str, Any]
    predicted_mean_s: Optional[float]
    selected: bool = False


@dataclass
class PipelineResult:
    """What a pipeline run produced: the output folder, the store and experiment id, per-stage
    seconds and whether each was skipped, the table rows, the selection document, notes."""

    out_dir: str
    db: str
    experiment_id: int
    stages: Dict[str, Dict[str, Any]]
    rows: List[PlanRow]
    selection: Optional[Dict[str, Any]]
    assessment: Dict[str, Any]
    report: Optional[str] = None
    selected_dir: Optional[str] = None
    notes: List[str] = field(default_factory=list)

    def __repr__(self) -> str:
        sel = self.selection or {}
        chosen = sel.get("chosen")
        head = (f"PipelineResult: {len(self.rows)} plans, {sum(r.runs for r in self.rows)} runs, "
                + (f"selected {chosen}" if chosen else "no plan selected") + f" (experiment {self.experiment_id})")
        body = [f"{'*' if r.selected else ' '} {r.plan_id:<4} {r.source:<9} {r.runs:>4} runs, mean "
                f"{_frames.fmt(r.mean_s, '.1f')} s, CVaR {_frames.fmt(r.cvar_s, '.1f')} s, failure "
                f"{_frames.fmt(r.failure.get('p'), '.2f')}" for r in self.rows[:10]]
        if sel.get("reason"):
            body.append(_frames.clip(f"why: {sel['reason']}", 100))
        body.append(f"out: {self.out_dir}" + (f"; report: {self.report}" if self.report else ""))
        return _frames.lines(head, body, 0 if len(self.rows) <= 10 else len(self.rows) - 10)

    #: The columns of :meth:`to_dataframe`, after the index ``plan_id``.
    DATAFRAME_COLUMNS = ("source", "label", "selected", "runs", "planning_time_s", "high_level_length",
                         "low_level_length_m", "mean_s", "variance_s2", "std_s", "entropy_bits", "cvar_s",
                         "failure_k", "failure_p", "failure_low", "failure_high", "collision_k", "collision_p",
                         "collision_low", "collision_high", "predicted_mean_s")

    def to_dataframe(self):
        """One row per plan (candidate or route), indexed by ``plan_id``: the table of
        :func:`table` with the units in the column names (``mean_s``, ``variance_s2``, ``cvar_s``,
        ``entropy_bits``, ...), the failure and collision proportions with their Wilson intervals
        (``failure_p``, ``failure_low``, ``failure_high``; ``_k`` the runs counted), and
        ``selected``. Missing figures are NaN. Needs pandas (``pip install riskplan[pandas]``)."""
        rows = []
        for r in self.rows:
            d = {"plan_id": r.plan_id, "source": r.source, "label": r.label, "selected": r.selected, "runs": r.runs,
                 "planning_time_s": r.planning_time_s, "high_level_length": r.high_level_length,
                 "low_level_length_m": r.low_level_length_m, "mean_s": r.mean_s, "variance_s2": r.variance_s2,
                 "std_s": None if r.variance_s2 is None else float(np.sqrt(max(r.variance_s2, 0.0))),
                 "entropy_bits": r.entropy_bits, "cvar_s": r.cvar_s, "predicted_mean_s": r.predicted_mean_s}
            for name, prop in (("failure", r.failure), ("collision", r.collision)):
                d.update({f"{name}_{k}": prop.get(k) for k in ("k", "p", "low", "high")})
            rows.append(d)
        return _frames.frame(rows, ("plan_id",) + self.DATAFRAME_COLUMNS, index="plan_id")


def _section(s: "_scenario.Scenario", name: str) -> Any:
    v = getattr(s, name, None)
    return None if v is None else _dump(v)


def _dump(v: Any) -> Any:
    if hasattr(v, "model_dump"):
        return v.model_dump(mode="json")
    if isinstance(v, (list, tuple)):
        return [_dump(x) for x in v]
    return v


def experiment_key(s: "_scenario.Scenario") -> str:
    """The digest of everything a simulated run depends on besides its trajectory and seed: the
    true scene, the vehicle, the environment and the simulation options (not ``runs``, ``seed``,
    ``workers``)."""
    sim = {k: v for k, v in _section(s, "simulation").items() if k not in _NOT_IN_KEY}
    return digest("experiment", _section(s, "scene"), _section(s, "vehicle"), _section(s, "environment"), sim,
                  _mesh_digests(s))


def _mesh_digests(s: "_scenario.Scenario") -> Dict[str, str]:
    """SHA-256 of every mesh file the scene names (a mesh edited in place changes the scene)."""
    out: Dict[str, str] = {}
    base = s.base_dir or "."

    def walk(o: Any) -> None:
        path = getattr(o, "path", None)
        if getattr(o, "kind", None) == "mesh" and isinstance(path, str):
            full = path if os.path.isabs(path) else os.path.join(base, path)
            if os.path.isfile(full):
                out[path] = _artifacts.sha256(full)
        for child in getattr(o, "parts", None) or ():
            walk(child)

    for o in s.scene.objects:
        walk(o)
    return out


class _Pipeline:
    """One run of the pipeline (the stages as methods, in :data:`STAGES` order)."""

    def __init__(self, scenario: PathLike, options: RunOptions, progress: StageProgress):
        self.scenario_path = os.path.abspath(os.fspath(scenario))
        self.s = _scenario.load(self.scenario_path)
        self.o = options
        self.p = progress
        self.out = os.path.abspath(os.fspath(options.out) if options.out else os.path.join("out", self.s.name))
        os.makedirs(self.out, exist_ok=True)
        self.db_path = os.path.abspath(os.fspath(options.db)) if options.db else os.path.join(self.out, "riskplan.db")
        self.records = StageRecords(self.out, force=options.force)
        self.workers = options.workers or os.cpu_count() or 1
        self.notes: List[str] = list(self.records.notes)
        self.times: Dict[str, Dict[str, Any]] = {}
        self.map_path = os.path.join(self.out, "map.ot")
        self.model_dir = os.path.join(self.out, "model")
        self.candidates_json = os.path.join(self.out, "candidates.json")
        self.refine_dir = os.path.join(self.out, "refine")
        self.routes_dir = os.path.join(self.out, "routes")
        self.assessment_json = os.path.join(self.out, "assessment.json")

    # --- helpers ----------------------------------------------------------------------------------

    def _inputs(self, name: str, *files: str, extra: Any = None) -> str:
        sections = [_section(self.s, k) for k in _READS.get(name, ())]
        return digest(name, sections, extra, {os.path.relpath(f, self.out): _artifacts.sha256(f) for f in files},
                      _mesh_digests(self.s) if name == "map" else None)

    def _file_stage(self, name: str, inputs: str, work, total: Optional[int] = None) -> None:
        """Run ``work(stage) -> list of output files`` unless the stage is up to date."""
        if self.records.up_to_date(name, inputs):
            with self.p.stage(name, skipped=True):
                pass
            self.times[name] = {"seconds": 0.0, "skipped": True}
            return
        t0 = time.perf_counter()
        with self.p.stage(name, total=total) as st:
            outputs = work(st)
        seconds = time.perf_counter() - t0
        self.records.record(name, inputs, outputs, seconds)
        self.times[name] = {"seconds": seconds, "skipped": False}

    # --- stages -----------------------------------------------------------------------------------

    def map(self) -> None:
        from riskplan import model

        def work(st):
            occupancy, stats = model.build_map(self.s, progress=st.note)
            model.save_map(occupancy, stats, self.map_path)
            return [self.map_path, _artifacts.map_json_path(self.map_path)]

        self._file_stage("map", self._inputs("map"), work)

    def model(self) -> None:
        from riskplan import model

        def work(st):
            out = model.build_model(self.s, self.map_path, self.model_dir, progress=st.note)
            self.notes.extend(out["warnings"])
            return [os.path.join(self.model_dir, out[k]) for k in ("domain", "problem", "roadmap")] + \
                [os.path.join(self.model_dir, "model.json")]

        self._file_stage("model", self._inputs("model", self.map_path, _artifacts.map_json_path(self.map_path)), work)

    def sweep(self) -> None:
        from riskplan import planning

        files = [os.path.join(self.model_dir, f) for f in ("domain.pddl", "problem.pddl")]
        plot = os.path.join(self.out, "sweep.png")

        def work(st):
            sw = self.s.sweep
            problem = planning.load(files, progress=st.note)
            r = planning.sweep(problem, samples=sw.samples, gamma_range=tuple(sw.gamma_range), seed=sw.seed,
                               dead_ends=sw.dead_ends, dead_end_penalty=sw.dead_end_penalty, progress=st.note)
            self.notes.extend(problem.warnings)
            outputs = [self.candidates_json]
            try:
                from riskplan.plots import plot_sweep

                plot_sweep(r, plot, title=f"{self.s.name}: {len(r.candidates)} candidate plans over "
                                          f"{len(r.gammas)} gammas",
                           cost_unit=planning.cost_unit_label(r.cost_unit_s))
                outputs.append(plot)
            except ImportError:
                self.notes.append("sweep.png not drawn: matplotlib is not installed")
            doc = _artifacts.candidates_file(problem, r, self.out, plot=plot if plot in outputs else None)
            _artifacts.write(self.candidates_json, doc)
            st.note(f"{len(r.candidates)} candidates")
            return outputs

        self._file_stage("sweep", self._inputs("sweep", *files, os.path.join(self.model_dir, "model.json")), work)

    def refine(self) -> None:
        from riskplan import refine

        def work(st):
            doc = refine.refine(self.s, out_dir=self.refine_dir, candidates=self.candidates_json, progress=st.note)
            return [os.path.join(self.refine_dir, "refine.json")] + [
                os.path.join(self.refine_dir, p["trajectory"]) for p in doc["plans"] if p["ok"]]

        self._file_stage("refine", self._inputs("refine", self.candidates_json, self.map_path), work)

    def routes(self) -> None:
        if not self.s.routes:
            self.times["routes"] = {"seconds": 0.0, "skipped": True}
            with self.p.stage("routes", skipped=True, reason="the scenario has no routes"):
                pass
            return
        from riskplan import routes

        def work(st):
            doc = routes.refine_routes(self.s, self.map_path, self.routes_dir, progress=st.note)
            return [os.path.join(self.routes_dir, "routes.json")] + [
                os.path.join(self.routes_dir, p["trajectory"]) for p in doc["routes"] if p.get("trajectory")]

        self._file_stage("routes", self._inputs("routes", self.map_path), work)

    # --- the store --------------------------------------------------------------------------------

    def plan_records(self) -> List[PlanRecord]:
        """Every refined plan (candidates, then routes) as a store record with its table info."""
        cands = _artifacts.read(self.candidates_json, _artifacts.CandidatesFile)
        by_id = {c.id: c for c in cands.candidates}
        unit = cands.cost_unit_s
        solve_s = cands.timings.solve_s
        n_gammas = max(len(cands.gammas), 1)
        refine_json = os.path.join(self.refine_dir, "refine.json")
        rdoc = _artifacts.read(refine_json, _artifacts.RefineFile)
        records: List[PlanRecord] = []
        roadmap = self._roadmap()
        for p in rdoc.plans:
            if not p.ok:
                self.notes.append(f"{p.id} not simulated: its refinement failed ({p.reason})")
                continue
            c = by_id[p.id]
            traj = _artifacts.resolve(refine_json, p.trajectory)
            predicted = getattr(c, "predicted", None)
            info = {
                "label": plan_label(roadmap, c.actions), "name": None, "gammas": list(c.gammas), "actions": list(c.actions),
                "planning_time_s": solve_s * len(c.gammas) / n_gammas,
                "high_level_length": len(c.actions), "low_level_length_m": p.low_level_length_m,
                "duration_s": p.duration_s,
                "expected_cost_s": None if c.expected_cost is None or unit is None else c.expected_cost * unit,
                "cost_variance_s2": None if c.cost_variance is None or unit is None else c.cost_variance * unit * unit,
                "goal_probability": c.goal_probability,
                "predicted": _predicted_s(predicted, unit),
                "fix_actions": self._fixes(traj), "refine_status": "ok",
            }
            records.append(PlanRecord(p.id, "planner", traj, _artifacts.sha256(traj), info))
        routes_json = os.path.join(self.routes_dir, "routes.json")
        if self.s.routes and os.path.exists(routes_json):
            for r in _artifacts.read(routes_json, _artifacts.RoutesFile).routes:
                if not r.ok:
                    self.notes.append(f"route {r.id} not simulated: its refinement failed ({r.reason})")
                    continue
                traj = _artifacts.resolve(routes_json, r.trajectory)
                info = {"label": r.name, "name": r.name, "gammas": [], "actions": list(r.actions),
                        "planning_time_s": None, "high_level_length": r.legs,
                        "low_level_length_m": r.low_level_length_m, "duration_s": r.duration_s,
                        "expected_cost_s": None, "cost_variance_s2": None, "goal_probability": None,
                        "predicted": None, "fix_actions": self._fixes(traj), "refine_status": "ok"}
                records.append(PlanRecord(r.id, "route", traj, _artifacts.sha256(traj), info))
        return records

    def _roadmap(self):
        from riskplan import refine

        return refine.load_roadmap(os.path.join(self.model_dir, "roadmap.json"))

    def _fixes(self, trajectory_path: str) -> List[int]:
        from riskplan import refine, simulate

        t = refine.load_trajectory(trajectory_path)
        return simulate.fix_actions(self.s, simulate.trajectory_model(trajectory_path, t))

    def simulate(self, store: Store) -> Tuple[int, List[PlanRecord], int]:
        from riskplan.pipeline import executors

        seed = self.s.simulation.seed if self.o.seed is None else int(self.o.seed)
        runs = self.s.simulation.runs if self.o.runs is None else int(self.o.runs)
        plans = self.plan_records()
        if not plans:
            raise NoPlanError(f"no plan to simulate: no candidate{' or route' if self.s.routes else ''} could be "
                              "refined into a trajectory (" + "; ".join(self.notes[-5:]) + ")")
        e = store.experiment(key=experiment_key(self.s), seed=seed, name=self.s.name, scenario_path=self.scenario_path,
                             config={})
        for rec in plans:
            store.put_plan(e, rec)
        gone = store.remove_plans_except(e, [r.plan_id for r in plans])
        if gone:
            self.notes.append(f"plans no longer produced, removed from the store: {', '.join(gone)}")
        self.config = {"scenario_path": self.scenario_path, "out_dir": self.out, "map_path": self.map_path,
                       "candidates_json": self.candidates_json,
                       "refine_json": os.path.join(self.refine_dir, "refine.json"),
                       "routes_json": os.path.join(self.routes_dir, "routes.json") if self.s.routes else None, "calibration_json": None, "runs": runs, "seed": seed,
                       "history_runs": list(range(min(self.o.history_runs, runs))), "quantity": "exec_time_s"}
        store.set_config(e, self.config)
        missing = sum(runs - len([i for i in store.done_runs(e, r.plan_id) if i < runs]) for r in plans)
        histories = sum(len(set(self.config["history_runs"]) - set(store.histories(e, r.plan_id))) for r in plans)
        t0 = time.perf_counter()
        if missing == 0 and histories == 0:
            with self.p.stage("simulate", skipped=True, reason=f"all {runs} runs of {len(plans)} plans stored"):
                pass
            self.times["simulate"] = {"seconds": 0.0, "skipped": True}
            return e, plans, runs
        with self.p.stage("simulate", total=missing) as st:
            with executors.make_executor(self.o.executor, self.workers, self.o.scheduler) as ex:
                executors.run_campaign(store, e, [(r.plan_id, r.trajectory_path, r.info["fix_actions"]) for r in plans],
                                       runs=runs, seed=seed, executor=ex, scenario=self.scenario_path,
                                       history_runs=self.config["history_runs"],
                                       progress=lambda done, total: st.update(done, total))
        self.times["simulate"] = {"seconds": time.perf_counter() - t0, "skipped": False}
        return e, plans, runs


def plan_label(roadmap, actions: Sequence[str]) -> str:
    """A plan as the waypoints it visits, resolved through the roadmap's action table: ``start >
    lg_tank* > ...`` (``*``: inspected there)."""
    from riskplan import _core

    names = [w.name for w in roadmap.waypoints]
    table = {a.name.lower(): a for a in roadmap.actions}
    seq: List[str] = []
    for a in actions:
        words = a.strip().strip("()").split()
        act = table.get(words[0].lower() if words else "")
        if act is None:  # refine has resolved every action already; keep the name if not
            seq.append(a)
            continue
        if act.kind == _core.mapping.ActionKind.inspect:
            if not seq or seq[-1] != names[act.waypoint]:
                seq.append(names[act.waypoint])
            seq[-1] += "*"
        else:
            if not seq:
                seq.append(names[act.from_])
            seq.append(names[act.to])
    return " > ".join(seq)


def _predicted_s(predicted: Any, unit: Optional[float]) -> Optional[Dict[str, Any]]:
    """A candidate's MDP-predicted cost distribution in seconds (None when it has none)."""
    if predicted is None or unit is None:
        return None
    d = predicted.model_dump() if hasattr(predicted, "model_dump") else dict(predicted)
    return {"values_s": [float(v) * unit for v in d["values"]], "probabilities": [float(p) for p in d["probabilities"]],
            "failure_probability": float(d["failure_probability"]), "tail_mass": float(d["tail_mass"])}


def run(scenario: PathLike, options: Optional[RunOptions] = None, progress: Optional[StageProgress] = None) -> PipelineResult:
    """Run every stage on ``scenario`` (see the module doc); returns the :class:`PipelineResult`."""
    o = options or RunOptions()
    p = progress or StageProgress(quiet=True)
    pl = _Pipeline(scenario, o, p)
    pl.map()
    pl.model()
    pl.sweep()
    pl.refine()
    pl.routes()
    with Store(pl.db_path) as store:
        e, plans, runs = pl.simulate(store)
        from riskplan.pipeline import assess

        result = assess.assess_and_report(pl, store, e, plans, runs)
    return result


def table(result: PipelineResult) -> str:
    """The result as a text table like the paper's Table I, extended with CVaR, the collision
    probability and its interval, and the selection."""
    from riskplan.pipeline import assess

    return assess.format_table(result)


def result_dict(result: PipelineResult) -> Dict[str, Any]:
    """The ``riskplan run --json`` document: folders, stage times, one entry per plan, the selection."""
    from dataclasses import asdict

    return {"out_dir": result.out_dir, "db": result.db, "experiment": result.experiment_id, "stages": result.stages,
            "plans": [asdict(r) for r in result.rows], "selection": result.selection, "report": result.report,
            "selected_dir": result.selected_dir, "notes": list(result.notes)}
