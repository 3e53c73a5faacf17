"""The last stages of ``riskplan run``: metrics of every plan from its stored runs, the selection
(with adaptive allocation of more runs on request), ``assessment.json``, the chosen plan for a plan
executor (``selected/``), the report, and the result table (docs/pipeline.md)."""

from __future__ import annotations

import os
import time
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

from riskplan import artifacts as _artifacts
from riskplan import metrics as _metrics
from riskplan._io import write_json
from riskplan.pipeline.stages import digest
from riskplan.pipeline.store import PlanRecord, Store

__all__ = ["assess_and_report", "format_table", "plan_metrics", "ASSESSMENT_FORMAT", "ASSESSMENT_VERSION",
           "QUANTITIES"]

ASSESSMENT_FORMAT = "riskplan.assessment"
ASSESSMENT_VERSION = 1

#: Per-run quantities summarised beside the selection quantity (name -> unit); every run counts for
#: these, while the execution time counts completed runs only (a run that ended in a collision or a
#: timeout has no execution time of the mission).
QUANTITIES = {"exec_time_s": "s", "energy_j": "J", "min_clearance_m": "m", "max_tracking_error_m": "m"}


def plan_metrics(runs: Dict[str, np.ndarray], *, alpha: float, confidence: float, seed: int,
                 bin_width_s: Optional[float]) -> Dict[str, Any]:
    """A plan's metrics from its stored runs: the execution-time :class:`riskplan.metrics.Summary`
    over completed runs, the collision and failure frequencies (Wilson intervals) over all runs, and
    a summary of each other quantity of :data:`QUANTITIES` over all runs."""
    outcome = runs["outcome"]
    completed = outcome == "completed"
    n = int(outcome.size)
    doc: Dict[str, Any] = {"runs": n, "completed": int(completed.sum())}
    doc["collision"] = _proportion(runs["collided"], confidence)
    doc["failure"] = _proportion(~completed, confidence)
    times = runs["exec_time_s"][completed]
    doc["summary"] = (_metrics.summarize(times, quantity="exec_time_s", unit="s", alpha=alpha, seed=seed,
                                         confidence=confidence, bin_width=bin_width_s).to_dict()
                      if times.size else None)
    others = {}
    for q, unit in QUANTITIES.items():
        if q == "exec_time_s":
            continue
        x = runs[q][np.isfinite(runs[q])]
        others[q] = (_metrics.summarize(x, quantity=q, unit=unit, alpha=alpha, seed=seed, confidence=confidence)
                     .to_dict() if x.size else None)
    doc["summaries"] = others
    return doc


def _proportion(flags: np.ndarray, confidence: float) -> Dict[str, Any]:
    if flags.size == 0:
        return {"k": 0, "n": 0, "p": None, "low": None, "high": None}
    p = _metrics.proportion(flags, confidence)
    return {"k": p.k, "n": p.n, "p": p.p, "low": p.ci.low, "high": p.ci.high}


def _sample(runs: Dict[str, np.ndarray]):
    """A plan's stored runs as a ``selection.PlanSample`` (run indices kept: runs pair by index)."""
    from riskplan import selection

    return selection.PlanSample(exec_time_s=runs["exec_time_s"], collided=runs["collided"],
                                failed=runs["outcome"] != "completed", run_index=runs["run_index"],
                                quantities={q: runs[q] for q in QUANTITIES if q != "exec_time_s"})


def assess_and_report(pl, store: Store, e: int, plans: List[PlanRecord], runs: int):
    """The assess, export and report stages of pipeline ``pl`` (a ``run._Pipeline``) on experiment
    ``e`` of ``store``; returns the ``run.PipelineResult``."""
    from riskplan import selection
    from riskplan.pipeline.run import PipelineResult

    a = pl.s.assessment
    settings = a if pl.o.strategy is None else a.model_copy(update={"strategy": pl.o.strategy})
    adaptive = a.adaptive if pl.o.adaptive is None else bool(pl.o.adaptive)
    seed = pl.config["seed"]
    # Runs per plan that count: the asked number, or more for the plans adaptive allocation extended.
    limits = {r.plan_id: runs for r in plans}
    before = (store.document(e, "allocation") or {}) if adaptive else {}
    spent = {}  # runs an earlier allocation of this experiment added, per plan: the budget is for all
    if before.get("runs_asked") == runs:
        for pid, n in (before.get("runs") or {}).items():
            if pid in limits:
                limits[pid] = max(limits[pid], int(n))
        spent = {pid: int(n) for pid, n in (before.get("added") or {}).items() if pid in limits}

    t0 = time.perf_counter()
    allocation = None
    with pl.p.stage("assess") as st:
        samples = {r.plan_id: _sample(store.runs(e, r.plan_id, limit=limits[r.plan_id])) for r in plans}
        chosen = selection.select(samples, settings)
        budget = settings.budget_runs - sum(spent.values())
        if adaptive and not chosen.separated and chosen.chosen is not None and chosen.runner_up is not None \
                and budget > 0:
            st.note(f"{chosen.chosen} and {chosen.runner_up} not separated: more runs")
            allocation = _allocate(pl, store, e, plans, samples, settings, limits, st, budget)
            chosen = allocation.selection
            added = {pid: spent.get(pid, 0) + n for pid, n in allocation.added.items()}
            store.put_document(e, "allocation", {"runs_asked": runs, "runs": limits, "added": added,
                                                 "stopped": allocation.stopped, "rounds": allocation.rounds})
        elif adaptive and spent:
            allocation = _Earlier(before)
        per_plan = {r.plan_id: plan_metrics(store.runs(e, r.plan_id, limit=limits[r.plan_id]), alpha=settings.alpha,
                                            confidence=settings.confidence, seed=settings.seed,
                                            bin_width_s=settings.bin_width_s) for r in plans}
        sel_doc = chosen.to_dict()
        assessment = {"format": ASSESSMENT_FORMAT, "version": ASSESSMENT_VERSION, "quantity": settings.quantity,
                      "alpha": settings.alpha, "confidence": settings.confidence, "seed": seed,
                      "experiment": e, "plans": per_plan, "selection": sel_doc,
                      "allocation": None if allocation is None else {"added": allocation.added,
                                                                     "stopped": allocation.stopped,
                                                                     "rounds": allocation.rounds}}
        store.put_document(e, "assessment", assessment)
        store.put_document(e, "selection", sel_doc)
        write_json(pl.assessment_json, assessment)
    pl.times["assess"] = {"seconds": time.perf_counter() - t0, "skipped": False}

    selected_dir = _export(pl, plans, chosen)
    store.put_document(e, "stages", pl.times)
    report_path = _report(pl, store, e)
    store.put_document(e, "stages", pl.times)
    rows = _rows(plans, per_plan, chosen)
    return PipelineResult(out_dir=pl.out, db=pl.db_path, experiment_id=e, stages=dict(pl.times), rows=rows,
                          selection=sel_doc, assessment=assessment, report=report_path,
                          selected_dir=selected_dir, notes=pl.notes)


class _Earlier:
    """An allocation made by an earlier run of the same experiment (its budget spent)."""

    def __init__(self, doc: Dict[str, Any]):
        self.added, self.stopped, self.rounds = dict(doc["added"]), doc["stopped"], int(doc["rounds"])


def _allocate(pl, store, e, plans, samples, settings, limits, st, budget: int):
    """Adaptive allocation: more runs for the contenders until the choice is separated from the
    runner-up or ``assessment.budget_runs`` runs are spent (``assessment.batch_runs`` per round)."""
    from riskplan import selection
    from riskplan.pipeline import executors

    by_id = {r.plan_id: r for r in plans}
    with executors.make_executor(pl.o.executor, pl.workers, pl.o.scheduler) as ex:
        def sample_more(plan_id: str, n: int):
            r = by_id[plan_id]
            start = limits[plan_id]
            executors.run_campaign(store, e, [(r.plan_id, r.trajectory_path, r.info["fix_actions"])],
                                   runs=start + n, seed=pl.config["seed"], executor=ex, scenario=pl.scenario_path)
            limits[plan_id] = start + n
            runs = store.runs(e, plan_id, limit=start + n)
            keep = runs["run_index"] >= start
            st.note(f"{plan_id}: {start + n} runs")
            return _sample({k: v[keep] for k, v in runs.items()})

        return selection.allocate(samples, sample_more, settings=settings, budget_runs=budget)


def _export(pl, plans: List[PlanRecord], chosen) -> Optional[str]:
    """The chosen plan for a plan executor: ``selected/<id>.plan.json`` and UUV Simulator's
    ``selected/waypoints_<id>.yaml``."""
    if chosen.chosen is None:
        return None
    from riskplan import export

    rec = next(r for r in plans if r.plan_id == chosen.chosen)
    folder = os.path.join(pl.out, "selected")
    t0 = time.perf_counter()
    with pl.p.stage("export") as st:
        for old in os.listdir(folder) if os.path.isdir(folder) else ():  # an earlier choice's files
            if old.endswith(".plan.json") or (old.startswith("waypoints_") and old.endswith(".yaml")):
                os.unlink(os.path.join(folder, old))
        export.export_plan(rec.trajectory_path, folder, source=rec.source)
        st.note(f"{rec.plan_id} -> {folder}")
    pl.times["export"] = {"seconds": time.perf_counter() - t0, "skipped": False}
    return folder


def _report(pl, store: Store, e: int) -> Optional[str]:
    from riskplan import report

    folder = os.path.join(pl.out, "report")
    t0 = time.perf_counter()
    with pl.p.stage("report") as st:
        written = report.write_report(report.load(store.path, e), folder)
        path = written.html
        pl.notes.extend(f"report: {n}" for n in written.notes)
        st.note(path)
    pl.times["report"] = {"seconds": time.perf_counter() - t0, "skipped": False}
    return path


def _rows(plans: List[PlanRecord], per_plan: Dict[str, Any], chosen) -> list:
    from riskplan.pipeline.run import PlanRow

    rows = []
    for r in plans:
        m = per_plan[r.plan_id]
        s = m["summary"]
        val = (lambda k: None if s is None else s[k]["value"])  # noqa: E731
        pred = r.info.get("predicted")
        pred_mean = None
        if pred:
            v, pr = np.asarray(pred["values_s"]), np.asarray(pred["probabilities"])
            pred_mean = float((v * pr).sum() / pr.sum()) if pr.sum() > 0 else None
        rows.append(PlanRow(plan_id=r.plan_id, source=r.source, label=r.info["label"],
                            planning_time_s=r.info["planning_time_s"], high_level_length=r.info["high_level_length"],
                            low_level_length_m=r.info["low_level_length_m"], runs=m["runs"], mean_s=val("mean"),
                            variance_s2=val("variance"), entropy_bits=val("entropy"), cvar_s=val("cvar"),
                            collision=m["collision"], failure=m["failure"], predicted_mean_s=pred_mean,
                            selected=(r.plan_id == chosen.chosen)))
    return rows


def _f(x: Optional[float], spec: str) -> str:
    return "-" if x is None or not np.isfinite(x) else format(x, spec)


def format_table(result) -> str:
    """The text table of a pipeline result (one row per plan; the chosen plan marked ``*``)."""
    sel = result.selection or {}
    alpha = result.assessment.get("alpha")
    head = (f"{'':1} {'ID':<4} {'src':<7} {'plan':<40} {'plan s':>7} {'HL':>3} {'LL m':>6} {'runs':>5} "
            f"{'mean s':>7} {'MDP s':>7} {'var s2':>8} {'H bits':>6} {'CVaR s':>7} {'P(coll) [95% CI]':>22}")
    lines = [head, "-" * len(head)]
    for r in result.rows:
        label = r.label if len(r.label) <= 40 else r.label[:37] + "..."
        c = r.collision
        coll = "-" if c["p"] is None else f"{c['p']:.3f} [{c['low']:.3f}, {c['high']:.3f}]"
        lines.append(f"{'*' if r.selected else '':1} {r.plan_id:<4} {r.source:<7} {label:<40} "
                     f"{_f(r.planning_time_s, '.3f'):>7} {r.high_level_length if r.high_level_length is not None else '-':>3} "
                     f"{_f(r.low_level_length_m, '.1f'):>6} {r.runs:>5} {_f(r.mean_s, '.1f'):>7} "
                     f"{_f(r.predicted_mean_s, '.1f'):>7} {_f(r.variance_s2, '.2f'):>8} {_f(r.entropy_bits, '.2f'):>6} {_f(r.cvar_s, '.1f'):>7} {coll:>22}")
    lines.append(f"CVaR at alpha = {alpha}; mean, variance (ddof 1), entropy (binned, bits) and CVaR of the execution "
                 "time over completed runs; MDP s: the mean cost the model predicts for the plan (s); P(coll) over "
                 "all runs (Wilson interval).")
    if sel:
        lines.append(f"selected: {sel.get('chosen') or 'none'} ({sel.get('strategy')}); {sel.get('reason', '')}")
        front = sel.get("pareto_front") or []
        lines.append(f"Pareto front (failure probability, CVaR, mean): {', '.join(front) if front else 'none'}; "
                     f"ranking: {', '.join(sel.get('ranking') or [])}")
    return "\n".join(lines)
