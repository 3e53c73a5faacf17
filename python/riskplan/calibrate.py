"""Calibration of the planner's collision model against the simulation (``riskplan calibrate``).

Each roadmap edge is flown ``runs`` times in the scenario's true scene: its refined segment (a
one-move plan from the edge's first waypoint ``a`` to its second ``b``, the direction the roadmap
computes its probability in, refined by the same refiner as the plans, so at its planned speed)
with the scenario's navigation error, current and perturbations. Per edge the roadmap's predicted
collision probability (``roadmap.json``'s ``collision_probability``) stands beside the simulated
frequency (runs that touched a structure) and its Wilson score interval. Each edge starts from rest
with a fresh navigation error, as after a position fix: the error a mission accumulates before it
reaches the edge is not included.

``--out`` writes the observed frequencies as an ``edge_probabilities.json`` artifact (docs/formats.md)
that ``riskplan model --edge-probabilities FILE`` uses instead of the formula. Edges are matched by
their waypoints' names, not by index, so the file applies to a roadmap rebuilt on another map as
long as its waypoints keep their names.

>>> from riskplan import calibrate
>>> doc = calibrate.calibrate("scenarios/tank_field.yaml", "out/tank_field/model", runs=100)  # doctest: +SKIP
>>> [(e.a, e.b, e.predicted, e.observed) for e in doc.edges]                               # doctest: +SKIP
"""

from __future__ import annotations

import os
import time
from typing import Annotated, Callable, ClassVar, Dict, List, Optional, Tuple, Union

import numpy as np
from pydantic import Field, Strict, model_validator

from riskplan import _core
from riskplan import _frames
from riskplan import artifacts as _artifacts
from riskplan import scenario as _scenario
from riskplan.metrics import wilson_interval  # re-exported: calibrate.wilson_interval is public
from riskplan.artifacts import (Artifact, Count, Name, NonNegative, Number, Probability, RelPath, Section, Seed, Sha256,
                                Text, _Problem)

__all__ = ["wilson_interval", "calibrate", "CalibrationFile", "EdgeCalibration", "write", "read", "edge_seed",
           "print_table", "observed_probabilities"]

PathLike = Union[str, os.PathLike]


def edge_seed(seed: int, edge: int) -> int:
    """The seed of one edge's runs: NumPy's SeedSequence of (seed, edge index), so that edges get
    independent streams and the result does not depend on the order they are flown in."""
    return int(np.random.SeedSequence([int(seed), int(edge)]).generate_state(1, dtype=np.uint64)[0])


# --- the artifact --------------------------------------------------------------------------------


Interval = Tuple[Probability, Probability]


class EdgeCalibration(Section):
    """One roadmap edge flown from ``a`` to ``b``."""

    edge: Count
    a: Name
    b: Name
    action: Optional[Text]
    length_m: NonNegative
    min_clearance_m: NonNegative
    predicted: Probability
    nav_probability: Probability
    map_probability: Probability
    runs: Count
    collisions: Count
    observed: Optional[Probability]
    interval: Optional[Interval]
    within: Optional[Annotated[bool, Strict()]]
    sim_min_clearance_m: Optional[Number]
    mean_exec_time_s: Optional[NonNegative]
    reason: Optional[Text]

    @model_validator(mode="after")
    def _consistent(self) -> "EdgeCalibration":
        if self.collisions > self.runs:
            raise _Problem("collisions", f"expected at most runs ({self.runs}), got {self.collisions}")
        flown = self.reason is None
        if flown and (self.runs == 0 or self.observed is None or self.interval is None):
            raise _Problem("observed", "expected the runs' frequency and interval of an edge flown (reason null)")
        if not flown and self.observed is not None:
            raise _Problem("observed", "expected null for an edge not flown (it has a reason)")
        return self


class CalibrationSummary(Section):
    edges: Count
    flown: Count
    within: Count
    brier_predicted: Optional[NonNegative]
    simulated_s: NonNegative
    wall_s: NonNegative


class CalibrationFile(Artifact):
    """``edge_probabilities.json``: the collision probability of each roadmap edge observed in
    the simulation, beside the roadmap's prediction."""

    FORMAT: ClassVar[str] = "riskplan.edge_probabilities"

    scenario: Name
    model: RelPath
    roadmap: RelPath
    roadmap_sha256: Sha256
    runs: Annotated[Count, Field(ge=1)]
    seed: Seed
    confidence: Annotated[Number, Field(gt=0.0, lt=1.0)]
    edges: List[EdgeCalibration]
    summary: CalibrationSummary
    warnings: List[Text]

    def __repr__(self) -> str:
        sm = self.summary
        brier = "-" if sm.brier_predicted is None else f"{sm.brier_predicted:.3g}"
        return (f"CalibrationFile({self.scenario}: {sm.flown} of {sm.edges} roadmap edges flown {self.runs} times each, "
                f"seed {self.seed})\n  predicted within the {self.confidence:.0%} Wilson interval on {sm.within} of "
                f"{sm.flown} edges; Brier score {brier}; {len(self.warnings)} warnings")

    __str__ = __repr__  # print() shows the summary too, not pydantic's dump of every field

    #: The columns of :meth:`to_dataframe`, after the index ``edge``.
    DATAFRAME_COLUMNS: ClassVar[Tuple[str, ...]] = (
        "a", "b", "action", "length_m", "min_clearance_m", "predicted", "nav_probability", "map_probability", "runs",
        "collisions", "observed", "interval_low", "interval_high", "within", "sim_min_clearance_m", "mean_exec_time_s",
        "reason")

    def to_dataframe(self):
        """One row per roadmap edge, indexed by ``edge``: its ends, length and clearance (m), the
        predicted collision probability and its parts, the runs and collisions, the observed
        frequency with its Wilson interval (``interval_low``, ``interval_high``; NaN for an edge not
        flown, whose ``reason`` says why), the simulated clearance (m) and mean execution time (s).
        Needs pandas (``pip install riskplan[pandas]``)."""
        rows = []
        for e in self.edges:
            d = e.model_dump()
            lo, hi = e.interval if e.interval is not None else (None, None)
            d.pop("interval")
            d.update(interval_low=lo, interval_high=hi)
            rows.append(d)
        return _frames.frame(rows, ("edge",) + self.DATAFRAME_COLUMNS, index="edge")

    @model_validator(mode="after")
    def _unique(self) -> "CalibrationFile":
        seen: Dict[frozenset, int] = {}
        for i, e in enumerate(self.edges):
            key = frozenset((e.a.lower(), e.b.lower()))
            if key in seen:
                raise _Problem(f"edges[{i}]", f"the edge {e.a}-{e.b} is also edges[{seen[key]}]")
            seen[key] = i
        return self


def write(path: PathLike, doc: CalibrationFile) -> None:
    """Write the artifact atomically (its paths must be relative to ``path``'s folder: give that
    folder to :func:`calibrate`)."""
    _artifacts.write(path, doc)


def read(path: PathLike) -> CalibrationFile:
    """Read an ``edge_probabilities.json`` (``riskplan._core.mapping.ArtifactError`` naming the file
    and key when malformed)."""
    return _artifacts.read(path, CalibrationFile)


def observed_probabilities(doc: CalibrationFile) -> Dict[frozenset, float]:
    """The observed probability of each edge flown, by the (case-insensitive) names of its two
    waypoints."""
    return {frozenset((e.a.lower(), e.b.lower())): e.observed for e in doc.edges if e.observed is not None}


# --- flying the edges ----------------------------------------------------------------------------


def _move_actions(roadmap) -> Dict[Tuple[int, int], str]:
    return {(a.from_, a.to): a.name for a in roadmap.actions if a.kind == _core.mapping.ActionKind.move}


def calibrate(scenario: Union[PathLike, "_scenario.Scenario"], model_dir: PathLike, *, runs: int = 100,
              seed: Optional[int] = None, workers: Optional[int] = None, confidence: float = 0.95,
              progress: Optional[Callable[[str], None]] = None,
              run_progress: Optional[Callable[[int, int], None]] = None,
              folder: Optional[PathLike] = None) -> CalibrationFile:
    """Fly every edge of the model's roadmap ``runs`` times (see the module doc).

    ``seed`` (default ``simulation.seed``) seeds each edge's runs through :func:`edge_seed`;
    ``workers`` (default ``simulation.workers``) does not change the result. Paths in the returned
    document are relative to ``folder`` (where it will be written; default the working folder).

    Raises ``riskplan._core.mapping.ArtifactError`` naming the file and key of a malformed model
    folder, map or roadmap.
    """
    from riskplan import model as _model
    from riskplan import refine as _refine
    from riskplan import simulate as _simulate

    t_start = time.perf_counter()
    s = scenario if isinstance(scenario, _scenario.Scenario) else _scenario.load(scenario)
    seed = s.simulation.seed if seed is None else int(seed)
    workers = s.simulation.workers if workers is None else int(workers)
    model_json, mdoc = _model.read_model(model_dir)
    roadmap_path = _artifacts.resolve(model_json, mdoc.roadmap)
    roadmap = _refine.load_roadmap(roadmap_path)
    if mdoc.map is None:
        raise _artifacts.error(model_json, "map", "null: the model names no map file to refine the edges on")
    occupancy, _ = _model.load_map(_artifacts.resolve(model_json, mdoc.map))
    warnings = []
    if mdoc.scenario != s.name:
        warnings.append(f"{model_json}: the model is of scenario {mdoc.scenario!r}, the scenario given is {s.name!r}")
    refiner = _core.motion.Refiner(occupancy, _refine.refine_options(s))
    sim = _simulate.simulator(s)
    moves = _move_actions(roadmap)
    wps = roadmap.waypoints
    entries: List[dict] = []
    simulated = wall = 0.0
    edges = roadmap.edges
    last = -1.0
    for idx, e in enumerate(edges):
        name = moves.get((e.a, e.b))  # None for a roadmap saved without its model's action table
        if progress is not None and (last < 0 or time.perf_counter() - last >= 1.0):  # about once a second
            last = time.perf_counter()
            progress(f"calibrate: edge {idx + 1}/{len(edges)} {wps[e.a].name} -> {wps[e.b].name} ({e.length_m:.1f} m), "
                     f"{runs} runs")
        entry = {"edge": idx, "a": wps[e.a].name, "b": wps[e.b].name, "action": name, "length_m": e.length_m,
                 "min_clearance_m": e.min_clearance_m, "predicted": e.collision_probability,
                 "nav_probability": max(0.0, e.nav_probability), "map_probability": max(0.0, e.map_probability),
                 "runs": 0, "collisions": 0, "observed": None, "interval": None, "within": None,
                 "sim_min_clearance_m": None, "mean_exec_time_s": None, "reason": None}
        spec = _core.motion.ActionSpec.move(name or f"edge{idx}", tuple(wps[e.a].position), tuple(wps[e.b].position))
        refined = refiner.refine_plan(f"edge{idx}", [spec])
        if not refined.ok:
            entry["reason"] = f"not refined: {refined.reason}"
            entries.append(entry)
            continue
        mc = sim.monte_carlo(refined.trajectory, runs, edge_seed(seed, idx), workers, progress=run_progress)
        simulated += float(mc.simulated_s)
        wall += float(mc.wall_s)
        k = int(np.count_nonzero(np.asarray(mc.collided)))
        lo, hi = wilson_interval(k, runs, confidence)
        clearance = np.asarray(mc.min_clearance_m, dtype=float)
        exec_time = np.asarray(mc.exec_time_s, dtype=float)
        entry.update(runs=runs, collisions=k, observed=k / runs, interval=(lo, hi),
                     within=bool(lo <= e.collision_probability <= hi),
                     sim_min_clearance_m=float(np.min(clearance)) if clearance.size else None,
                     mean_exec_time_s=float(np.mean(exec_time)) if exec_time.size else None)
        entries.append(entry)
    flown = [x for x in entries if x["observed"] is not None]
    summary = {"edges": len(entries), "flown": len(flown), "within": sum(1 for x in flown if x["within"]),
               "brier_predicted": (sum((x["predicted"] - x["observed"]) ** 2 for x in flown) / len(flown)) if flown else None,
               "simulated_s": simulated, "wall_s": time.perf_counter() - t_start}
    here = os.getcwd() if folder is None else os.fspath(folder)
    return CalibrationFile(scenario=s.name, model=_artifacts.relative_path(model_json, here),
                           roadmap=_artifacts.relative_path(roadmap_path, here),
                           roadmap_sha256=_artifacts.sha256(roadmap_path), runs=runs, seed=seed, confidence=confidence,
                           edges=entries, summary=summary, warnings=warnings)


def print_table(doc: CalibrationFile) -> None:
    """The human view of ``riskplan calibrate``: one line per edge."""
    pct = f"{doc.confidence:.0%}"
    header = (f"{'edge':>4} {'from':<16} {'to':<16} {'len m':>6} {'clr m':>6} {'predicted':>10} {'observed':>9} "
              f"{pct + ' Wilson':>19} {'in':>3}")
    print(f"{doc.scenario}: {doc.summary.flown} of {doc.summary.edges} roadmap edges flown {doc.runs} times each "
          f"(seed {doc.seed})")
    print(header)
    print("-" * len(header))
    for e in doc.edges:
        if e.observed is None:
            print(f"{e.edge:>4} {e.a:<16} {e.b:<16} {e.length_m:>6.1f} {e.min_clearance_m:>6.2f} {e.predicted:>10.4f}  "
                  f"{e.reason}")
            continue
        ci = f"[{e.interval[0]:.4f}, {e.interval[1]:.4f}]"
        print(f"{e.edge:>4} {e.a:<16} {e.b:<16} {e.length_m:>6.1f} {e.min_clearance_m:>6.2f} {e.predicted:>10.4f} "
              f"{e.observed:>9.4f} {ci:>19} {'yes' if e.within else 'no':>3}")
    sm = doc.summary
    brier = "-" if sm.brier_predicted is None else f"{sm.brier_predicted:.3g}"
    print(f"predicted within the interval on {sm.within} of {sm.flown} edges; Brier score of the predictions {brier}; "
          f"simulated {sm.simulated_s:.0f} s in {sm.wall_s:.1f} s")
    for w in doc.warnings:
        print(f"warning: {w}")
