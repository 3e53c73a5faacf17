"""The benchmark suite (``riskplan bench`` / ``benchmarks/run.py``).

Figures, all measured in one invocation on this machine:

* ``seed``: parse + ground + solve time of each of the paper's PPDDL problems for one gamma and
  for a 100-sample sweep in [0.4, 1), the plan length against the paper's planner, and the
  speed-up against that planner's published planning time for the same problem (the paper's
  Table II) and against its fastest published time (about 0.03 s; its range is 0.03-0.9 s). It
  cannot be run here (no network), so the baseline is the published figure.
* ``corpus``: every IPPC problem in data/ippc at gamma = 1 (automatic method) with a
  per-problem budget, each classified (``CORPUS_CLASSES``): solved (certified), bounded (a
  sound gap), estimated (a policy with P(goal) and cost estimated by rollouts), over budget
  (nothing returned), rejected (invalid file or unsupported model).
* ``throughput``: transition updates per CPU second of the explicit solvers (expected cost and
  exponential utility) on large ground IPPC models: of the whole solve (every transition the
  solver touched, over all its time) and of its Bellman-sweep kernel alone
  (``SolveResult.sweep_updates / sweep_seconds``).
* ``replan``: the determinization-replanning policy (the runs' policy where a stopped search's
  incumbent misses the goal) with the likely outcomes first (``replan_likely_ratio`` 0.5, the default)
  against all outcomes at once (0, the baseline), on IPPC problems stopped after 100
  expansions: 200 (full run: 1000) seeded runs each, with the ratios of expected cost and CPU
  time.
* ``storm``: the same minimum-expected-cost query on the same exported DRN models in Storm
  (stormpy, optional: ``pip install stormpy``), with its default (unsound) value iteration and
  with its sound methods (``stormpy.environments.sound()``; riskplan's values carry an error
  bound too), and the ratios of the CPU times.
"""

from __future__ import annotations

import argparse
import math
import os
import pathlib
import statistics
import sys
import tempfile
import time
from typing import Optional

from riskplan import _core
from riskplan._io import json_dumps
from riskplan.planning import load, solve, sweep

#: Plan lengths the paper's planner reported (data/tank-field/README.md).
PAPER_PLAN_LENGTH = {"3states": 5, "4states": 5, "5states": 6, "6states": 17, "10states": 13,
                     "20states": 17, "40states": 66, "50states": 86}
#: The paper's planner: published and re-measured solve times lie in about 0.03-0.9 s.
PAPER_PLANNER_FASTEST_S = 0.03
#: Its planning time per problem, the paper's Table II (s).
PAPER_PLANNING_TIME_S = {"3states": 0.05, "4states": 0.06, "5states": 0.11, "6states": 0.10,
                         "10states": 0.11, "15states": 0.14, "20states": 0.08, "40states": 0.16,
                         "50states": 0.21}


def _default_data() -> pathlib.Path:
    """The benchmark data: RISKPLAN_DATA_DIR, else the repository's data/ folder (beside the
    working directory, or above this file for an editable checkout)."""
    env = os.environ.get("RISKPLAN_DATA_DIR")
    if env:
        return pathlib.Path(env)
    here = pathlib.Path(__file__).resolve()
    for base in [pathlib.Path.cwd(), *here.parents]:
        cand = base / "data" / "seed-ppddl"
        if cand.is_dir():
            return cand.parent
    return pathlib.Path.cwd() / "data"


def _best_of(fn, repeats: int, clock=time.perf_counter) -> tuple:
    """Best time of `repeats` calls by `clock` (wall by default)."""
    best, out = math.inf, None
    for _ in range(repeats):
        t0 = clock()
        out = fn()
        best = min(best, clock() - t0)
    return best, out


#: --quiet: no progress lines (set by main).
_quiet = False


def _progress(msg: str) -> None:
    if not _quiet:
        print(msg, file=sys.stderr, flush=True)


def bench_seed(data: pathlib.Path, repeats: int) -> list:
    rows = []
    for name in sorted(PAPER_PLAN_LENGTH, key=lambda n: int(n.replace("states", ""))):
        files = [str(data / "seed-ppddl" / name / f) for f in ("SonarAUVDomain.pddl", "SonarAUVProblem.pddl")]
        _progress(f"seed {name} ...")

        def one():
            p = load(files)
            return p, solve(p, 1.0)

        t_one, (problem, r) = _best_of(one, repeats)

        def many():
            p = load(files)
            return sweep(p, samples=100, gamma_range=(0.4, 1.0), seed=0)

        t_sweep, s = _best_of(many, max(3, repeats // 3))
        rows.append({
            "problem": name,
            "method": r.method,
            "states": r.states,
            "goal_probability": r.goal_probability,
            "plan_length": len(r.plan),
            "paper_plan_length": PAPER_PLAN_LENGTH[name],
            "expected_cost": r.expected_cost,
            "one_gamma_s": t_one,
            "one_gamma_parse_s": r.timings["parse_s"],
            "one_gamma_ground_s": r.timings["ground_s"],
            "one_gamma_solve_s": r.timings["solve_s"],
            "sweep100_s": t_sweep,
            "sweep100_candidates": len(s.candidates),
            "paper_planning_time_s": PAPER_PLANNING_TIME_S[name],
            "speedup_vs_paper_planner": PAPER_PLANNING_TIME_S[name] / t_one,
            "speedup_vs_paper_planner_fastest": PAPER_PLANNER_FASTEST_S / t_one,
        })
    return rows


def _ippc_tasks(data: pathlib.Path) -> list:
    """(folder, files) for every IPPC problem, with the folder's domain when the file has none."""
    tasks = []
    for d in sorted((data / "ippc").iterdir()):
        if not d.is_dir():
            continue
        dom = d / "domain.pddl"
        for p in sorted(d.glob("p*.pddl")):
            if p.name == "p_map":
                continue
            text = p.read_text(errors="replace").lower()
            files = [str(p)] if "(domain" in text.split("(problem")[0] or not dom.exists() else [str(dom), str(p)]
            tasks.append((d.name, p.name, files))
    return tasks


#: How bench_corpus classifies a problem (row["class"]), in report order.
CORPUS_CLASSES = ("solved", "bounded", "estimated", "over budget", "rejected", "infeasible")
#: Share of a problem's budget given to what follows a search's stop (completing the incumbent's
#: closure, rollouts), on top of the budget itself.
CORPUS_INCUMBENT_SHARE = 0.5


def _corpus_class(status: str) -> str:
    if status.startswith("rejected"):
        return "rejected"
    if status.startswith("over") or status == "unevaluated":
        return "over budget"
    if status == "no finite-cost policy":
        return "infeasible"
    return status  # solved, bounded, estimated


def bench_corpus(data: pathlib.Path, time_limit_s: float, rollouts: int = 1000, seed: int = 0) -> list:
    """Every IPPC problem at gamma = 1 (automatic method), classified (CORPUS_CLASSES).

    ``time_limit_s`` covers parsing, grounding (``load(time_limit_s=...)``: a grounding that
    runs out raises GroundingBudgetExceeded, naming the problem, and the row is over budget) and
    the solve, which gets what grounding left of it. A search stopped by its budget returns its
    incumbent (riskplan.solve's anytime result) with another ``CORPUS_INCUMBENT_SHARE *
    time_limit_s`` for completing and estimating it (``rollouts`` runs from ``seed``); a stopped
    explicit solve returns its sound bracket.
    """
    rows = []
    tasks = _ippc_tasks(data)
    for i, (folder, pname, files) in enumerate(tasks):
        _progress(f"corpus [{i + 1}/{len(tasks)}] {folder}/{pname} ...")
        t0 = time.perf_counter()
        row = {"problem": f"{folder}/{pname}"}
        try:
            p = load(files, time_limit_s=time_limit_s)
            # What grounding left of the budget (at least a hundredth of it, so that a solve is
            # always attempted: solve() takes 0 as no limit).
            left = max(time_limit_s - (time.perf_counter() - t0), 0.01 * time_limit_s)
            r = solve(p, 1.0, time_limit_s=left, rollouts=rollouts, seed=seed,
                      incumbent_time_limit_s=CORPUS_INCUMBENT_SHARE * time_limit_s)
            undecided = not r.feasible and r.stopped_by is not None  # an explicit solve out of time
            status = "over budget" if undecided else r.status if r.feasible else "no finite-cost policy"
            row.update(status=status, method=r.method, certified=r.certified, stopped_by=r.stopped_by,
                       states=r.states, goal_probability=r.goal_probability, expected_cost=r.expected_cost,
                       lower_bound=r.lower_bound, upper_bound=r.upper_bound, gap=r.gap,
                       plan_length=len(r.plan))
            if r.estimate is not None:
                e = r.estimate
                row["estimate"] = {"runs": e.runs, "goal_probability": e.goal_probability,
                                   "goal_probability_ci": list(e.goal_probability_ci),
                                   "expected_cost": e.expected_cost, "expected_cost_ci": list(e.expected_cost_ci),
                                   "truncated_runs": e.truncated_runs, "time_limited": e.time_limited,
                                   "policy": e.policy}
            if not r.feasible or not r.certified:
                row["reason"] = r.message
        except _core.ppddl.ParseError as e:
            row.update(status="rejected (invalid file)", reason=str(e))
        except (_core.mdp.SearchBudgetExceeded, _core.ppddl.GroundingBudgetExceeded) as e:
            row.update(status="over budget", reason=str(e))
        except _core.mdp.StateLimitExceeded as e:
            # ModelTooLarge (a StateLimitExceeded) carries the budget the explicit build ran out of.
            status = ("over budget" if e.stopped_by == "time_limit" else
                      "over memory budget" if e.stopped_by == "memory_limit" else "over state limit")
            row.update(status=status, reason=str(e))
        except (ValueError, RuntimeError) as e:
            row.update(status="rejected", reason=str(e))
        row["class"] = _corpus_class(row["status"])
        row["time_s"] = time.perf_counter() - t0
        rows.append(row)
    return rows


def corpus_counts(rows: list) -> dict:
    """Problems per class (CORPUS_CLASSES order, every class listed)."""
    counts = {c: 0 for c in CORPUS_CLASSES}
    for r in rows:
        counts[r["class"]] += 1
    return counts


def find_large_models(data: pathlib.Path, count: int, state_limit: int, time_budget_s: float) -> list:
    """The `count` IPPC problems with the most transitions whose explicit MDP fits `state_limit`."""
    found = []
    t_end = time.perf_counter() + time_budget_s
    for folder, pname, files in _ippc_tasks(data):
        if time.perf_counter() > t_end:
            _progress("  (scan time budget used up)")
            break
        try:
            p = load(files, state_limit=state_limit, costs="unit")
            m = p.mdp()
        except Exception:  # rejected files and over-limit models are simply not candidates
            continue
        if m is None:
            continue
        found.append((m.num_transitions, folder, pname, files, p))
        found.sort(key=lambda x: -x[0])
        del found[count:]
    return found


#: The throughput and Storm models of every run: the largest ground IPPC model with small SCCs
#: (tireworld p05, 0.8 M transitions), one with a single 103k-state SCC (blocksworld p01, 1.3 M
#: transitions) and two with mid-sized SCCs (elevators p06, p10). The full run adds the largest
#: models its scan finds.
THROUGHPUT_MODELS = [("ippc2006-tireworld", "p05.pddl"), ("ippc2006-blocksworld", "p01.pddl"),
                     ("ippc2006-elevators", "p06.pddl"), ("ippc2006-elevators", "p10.pddl")]
#: Time limit of the exponential-utility throughput solves (SolveOptions.time_limit_s), a guard:
#: blocksworld p01 at gamma 0.9 has a 50k-state region of radius exactly 1 (pick-tower retries,
#: 9/10 e^lambda = 1) that the divergence certificate proves infinite in about 2.5 s (before it
#: accepted ties within rounding it ran for minutes); a limited solve reports "undecided" with
#: its sound lower bound.
THROUGHPUT_TIME_LIMIT_S = 10.0


def _cpu_best_of(fn, repeats: int) -> tuple:
    """Best process CPU time of `repeats` calls (other load on the machine does not count)."""
    return _best_of(fn, repeats, clock=time.process_time)


def fixed_models(data: pathlib.Path) -> list:
    """THROUGHPUT_MODELS loaded with unit costs, in the form find_large_models returns."""
    out = []
    tasks = {(f, pn): files for f, pn, files in _ippc_tasks(data)}
    for folder, pname in THROUGHPUT_MODELS:
        files = tasks.get((folder, pname))
        if files is None:
            continue
        p = load(files, state_limit=3_000_000, costs="unit")
        m = p.mdp()
        if m is not None:
            out.append((m.num_transitions, folder, pname, files, p))
    return out


def bench_throughput(models: list, repeats: int) -> list:
    rows = []
    for transitions, folder, pname, files, p in models:
        m = p.mdp()
        _progress(f"throughput {folder}/{pname}: {m.num_states} states, {transitions} transitions ...")
        # The form the gamma sweeps use: the model prepared once (PreparedMdp), each gamma's solve
        # on it. Its one-off cost (the constructor, and the first solve's building of the penalty
        # mode beyond a steady solve) is reported beside it.
        c0 = time.process_time()
        pm = _core.mdp.PreparedMdp(m)
        o1 = _core.mdp.SolveOptions()
        o1.epsilon = 1e-6
        o1.find_min_gamma = False
        _core.mdp.solve_mdp(pm, o1)
        first_s = time.process_time() - c0
        for gamma in (1.0, 0.9):
            o = _core.mdp.SolveOptions()
            o.gamma = gamma
            o.epsilon = 1e-6
            o.find_min_gamma = False
            if gamma < 1.0:
                o.time_limit_s = THROUGHPUT_TIME_LIMIT_S
            t, r = _cpu_best_of(lambda: _core.mdp.solve_mdp(m, o), repeats)
            tp, rp = _cpu_best_of(lambda: _core.mdp.solve_mdp(pm, o), repeats)
            timed_out = _core.mdp.StopReason.time_limit in (r.stopped_by, rp.stopped_by)  # stopped by the time limit
            if not timed_out and (rp.value_at_initial != r.value_at_initial or list(rp.policy) != list(r.policy)):
                raise RuntimeError(f"{folder}/{pname}: the prepared solve differs from the plain one at gamma {gamma}")
            rows.append({
                "model": f"{folder}/{pname}",
                "states": m.num_states,
                "transitions": m.num_transitions,
                "criterion": "expected_cost" if gamma == 1.0 else f"exp_utility(gamma={gamma})",
                "solve_cpu_s": t,
                "transition_updates": r.transition_updates,
                "updates_per_s": r.transition_updates / t if t > 0 else float("nan"),
                "sweep_updates": r.sweep_updates,
                "sweep_s": r.sweep_seconds,
                "sweep_updates_per_s": r.sweep_updates / r.sweep_seconds if r.sweep_seconds > 0 else float("nan"),
                "prepared_solve_cpu_s": tp,
                "prepared_transition_updates": rp.transition_updates,
                "prepared_updates_per_s": rp.transition_updates / tp if tp > 0 else float("nan"),
                "prepare_once_cpu_s": max(first_s - tp, 0.0) if gamma == 1.0 else None,
                "value": r.value_at_initial,
                "bracket": [r.lower_bound, r.upper_bound],
                "feasible": r.feasible,
                "message": r.message,
            })
    return rows


def bench_storm(models: list, repeats: int) -> Optional[list]:
    try:
        import stormpy  # noqa: F401
    except ImportError:
        return None
    import stormpy

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for transitions, folder, pname, files, p in models:
            m = p.mdp()
            _progress(f"storm {folder}/{pname} ...")
            path = os.path.join(tmp, f"{folder}-{pname}.drn")
            p.write_drn(path)
            model = stormpy.build_model_from_drn(path)
            prop = stormpy.parse_properties('Rmin=? [F "goal"]')[0]
            t_storm, res = _cpu_best_of(lambda: stormpy.model_checking(model, prop), repeats)
            s0 = model.initial_states[0]
            storm_value = res.at(s0) if hasattr(res, "at") else res.get_value(s0)  # stormpy < 2 / >= 2
            # Storm with sound methods (interval iteration / sound value iteration): like ours,
            # the value it reports comes with an error bound.
            t_sound = sound_value = None
            if hasattr(stormpy, "environments") and hasattr(stormpy.environments, "sound"):
                env = stormpy.environments.sound()
                t_sound, res_s = _cpu_best_of(lambda: stormpy.model_checking(model, prop, environment=env), repeats)
                sound_value = res_s.at(s0) if hasattr(res_s, "at") else res_s.get_value(s0)
            o = _core.mdp.SolveOptions()
            o.epsilon = 1e-6
            t_ours, r = _cpu_best_of(lambda: _core.mdp.solve_mdp(m, o), repeats)
            rows.append({
                "model": f"{folder}/{pname}",
                "states": m.num_states,
                "transitions": m.num_transitions,
                "storm_s": t_storm,
                "riskplan_s": t_ours,
                "storm_over_riskplan": t_storm / t_ours if t_ours > 0 else float("nan"),
                "storm_sound_s": t_sound,
                "storm_sound_over_riskplan": (t_sound / t_ours) if (t_sound is not None and t_ours > 0) else None,
                "storm_sound_value": sound_value,
                "storm_value": storm_value,
                "riskplan_value": r.value_at_initial,
                "abs_difference": abs(storm_value - r.value_at_initial),
            })
    return rows


#: The replanner comparison's problems (bench_replan); the full run adds REPLAN_MODELS_FULL.
REPLAN_MODELS = [("ippc2008-boxworld", "p04-b10-c10-dc0-fc0-dr0-gr1.pddl"),
                 ("ippc2008-boxworld", "p08-b15-c10-dc0-fc0-dr0-gr1.pddl"),
                 ("ippc2006-random", "p12.pddl"), ("ippc2006-random", "p15.pddl"),
                 ("ippc2006-blocksworld", "p08.pddl"), ("ippc2006-zenotravel", "p05.pddl"),
                 ("ippc2006-elevators", "p15.pddl"), ("ippc2008-ex-blocksworld", "p08.pddl")]
#: All outcomes at once take about 45 s on ippc2008 blocksworld p10 (1000 runs, under 1 s first).
REPLAN_MODELS_FULL = [("ippc2008-blocksworld", "p10.pddl")]


def bench_replan(data: pathlib.Path, runs: int, full: bool = False) -> list:
    """The replanner's policy with likely outcomes first (ratio 0.5) and with all outcomes (0).

    Each problem is loaded afresh for each ratio, stopped after 100 expansions (a deterministic
    stop) and estimated by ``runs`` seeded runs with no incumbent time limit, so the figures are
    the same on any machine except the times."""
    tasks = {(f, pn): files for f, pn, files in _ippc_tasks(data)}
    rows = []
    for folder, pname in REPLAN_MODELS + (REPLAN_MODELS_FULL if full else []):
        files = tasks.get((folder, pname))
        if files is None:
            continue
        row = {"model": f"{folder}/{pname}"}
        for ratio, key in ((0.0, "all"), (0.5, "likely")):
            _progress(f"replan {folder}/{pname} replan_likely_ratio {ratio} ...")
            p = load(files)
            c0 = time.process_time()
            r = solve(p, 1.0, expansion_limit=100, rollouts=runs, incumbent_time_limit_s=0, replan_likely_ratio=ratio)
            cpu = time.process_time() - c0
            e = r.estimate
            row[key] = {"status": r.status, "policy": e.policy if e else None,
                        "goal_probability": e.goal_probability if e else None,
                        "expected_cost": e.expected_cost if e else None,
                        "expected_cost_ci": list(e.expected_cost_ci) if e else None,
                        "runs": e.runs if e else 0, "solve_cpu_s": cpu}
        a, b = row["all"], row["likely"]
        same = a["policy"] == b["policy"] == "replan"
        row["cost_ratio_all_over_likely"] = (a["expected_cost"] / b["expected_cost"]
                                             if same and b["expected_cost"] else None)
        row["cpu_ratio_all_over_likely"] = a["solve_cpu_s"] / b["solve_cpu_s"] if b["solve_cpu_s"] > 0 else None
        rows.append(row)
    return rows


def run(quick: bool = False, data: Optional[str] = None, corpus: bool = True) -> dict:
    d = pathlib.Path(data) if data else _default_data()
    if not (d / "seed-ppddl").is_dir():
        raise ValueError(f"benchmark data not found in {d} (give --data DIR, the repository's data/ folder)")
    repeats = 3 if quick else 10
    out = {"seed": bench_seed(d, repeats)}
    models = fixed_models(d)
    if not quick:
        have = {(f, pn) for _, f, pn, _, _ in models}
        models += [x for x in find_large_models(d, count=4, state_limit=3_000_000, time_budget_s=400)
                   if (x[1], x[2]) not in have]
    out["throughput"] = bench_throughput(models, 1 if quick else 3)
    storm = bench_storm(models, 1 if quick else 3)
    out["storm"] = storm if storm is not None else "stormpy not installed (pip install stormpy)"
    out["replan"] = bench_replan(d, 200 if quick else 1000, full=not quick)
    if corpus:
        out["corpus"] = bench_corpus(d, time_limit_s=2.0 if quick else 10.0)
        out["corpus_counts"] = corpus_counts(out["corpus"])
    return out


def _print_human(res: dict) -> None:
    print("\n== seed problems (parse + ground + solve; best of repeats) ==")
    print(f"{'problem':<10} {'method':<8} {'states':>8} {'P(goal)':>8} {'len':>4} {'paper':>5} "
          f"{'1 gamma ms':>11} {'paper ms':>9} {'x paper':>8} {'x 0.03 s':>9} {'sweep100 ms':>12} {'cands':>5}")
    for r in res["seed"]:
        print(f"{r['problem']:<10} {r['method']:<8} {r['states']:>8} {r['goal_probability']:>8.4g} "
              f"{r['plan_length']:>4} {r['paper_plan_length']:>5} {r['one_gamma_s'] * 1e3:>11.3f} "
              f"{r['paper_planning_time_s'] * 1e3:>9.0f} {r['speedup_vs_paper_planner']:>8.0f} "
              f"{r['speedup_vs_paper_planner_fastest']:>9.0f} {r['sweep100_s'] * 1e3:>12.3f} "
              f"{r['sweep100_candidates']:>5}")
    print("\n== solver throughput ==")
    print("(whole solve of the plain model; the Bellman-sweep kernel alone; the solve on the model prepared once, "
          "as the gamma sweeps run, with the preparation's one-off CPU time)")
    print(f"{'model':<36} {'criterion':<24} {'transitions':>11} {'CPU ms':>9} {'M upd/s':>8} "
          f"{'sweep M upd/s':>13} {'prep. CPU ms':>12} {'prep. M upd/s':>13} {'prep. once ms':>13}  note")
    for r in res["throughput"]:
        once = f"{r['prepare_once_cpu_s'] * 1e3:13.1f}" if r.get("prepare_once_cpu_s") is not None else f"{'':>13}"
        print(f"{r['model']:<36} {r['criterion']:<24} {r['transitions']:>11} {r['solve_cpu_s'] * 1e3:9.2f} "
              f"{r['updates_per_s'] / 1e6:8.1f} {r['sweep_updates_per_s'] / 1e6:13.1f} "
              f"{r['prepared_solve_cpu_s'] * 1e3:12.2f} {r['prepared_updates_per_s'] / 1e6:13.1f} {once}  "
              f"{r['message'][:60]}")
    print("\n== Storm (Rmin=? [F goal]) on the same DRN models ==")
    if isinstance(res["storm"], str):
        print(res["storm"])
    else:
        for r in res["storm"]:
            sound = (f"  storm sound {r['storm_sound_s'] * 1e3:9.2f} ms ratio {r['storm_sound_over_riskplan']:6.2f}"
                     if r.get("storm_sound_s") is not None else "")
            print(f"{r['model']:<50} storm {r['storm_s'] * 1e3:9.2f} ms  riskplan {r['riskplan_s'] * 1e3:9.2f} ms  "
                  f"ratio {r['storm_over_riskplan']:6.2f}  |diff| {r['abs_difference']:.2e}{sound}")
    if "replan" in res:
        print("\n== determinization replanning: likely outcomes first (ratio 0.5) against all outcomes (0) ==")
        print("(stopped after 100 expansions; seeded runs; E[cost] with its 95% interval; CPU: the solve, its 100-expansion search included, and its runs)")
        print(f"{'model':<52} {'ratio':>5} {'policy':<7} {'P(goal)':>7} {'E[cost]':>9} {'interval':>19} {'CPU s':>7}"
              f"  {'E all/likely':>12} {'CPU all/likely':>14}")
        for r in res["replan"]:
            for key, ratio in (("all", 0.0), ("likely", 0.5)):
                x = r[key]
                ci = x["expected_cost_ci"]
                ci_s = f"[{ci[0]:.4g}, {ci[1]:.4g}]" if ci else ""
                tail = ""
                if key == "likely":
                    cr, tr = r["cost_ratio_all_over_likely"], r["cpu_ratio_all_over_likely"]
                    tail = f"  {cr:12.2f}" if cr is not None else f"  {'-':>12}"
                    tail += f" {tr:14.2f}" if tr is not None else ""
                gp = f"{x['goal_probability']:7.3g}" if x["goal_probability"] is not None else f"{'-':>7}"
                ec = f"{x['expected_cost']:9.4g}" if x["expected_cost"] is not None else f"{'-':>9}"
                print(f"{r['model'] if key == 'all' else '':<52} {ratio:5.1f} {str(x['policy']):<7} {gp} {ec} "
                      f"{ci_s:>19} {x['solve_cpu_s']:7.2f}{tail}")
    if "corpus" in res:
        _print_corpus(res["corpus"])


def _corpus_figures(r: dict) -> str:
    if "method" not in r:
        return r.get("reason", "")[:110]
    head = f"{r['method']:<8} {r['states']:>9} "
    if r["status"] in ("solved", "bounded"):
        gap = f" gap {r['gap']:.3g}" if r["status"] == "bounded" and r.get("gap") is not None else ""
        return head + f"P(goal) {r['goal_probability']:.6g} E[cost] {r['expected_cost']:.6g}{gap}"
    e = r.get("estimate")
    if e is None:
        return head + f"E[cost] >= {r['lower_bound']:.6g}"
    g, c = e["goal_probability_ci"], e["expected_cost_ci"]
    return head + (f"~P(goal) {e['goal_probability']:.3g} [{g[0]:.3g}, {g[1]:.3g}] ~E[cost] {e['expected_cost']:.4g} "
                   f"[{c[0]:.4g}, {c[1]:.4g}] ({e['runs']} runs, {e.get('policy', 'greedy')}) >= {r['lower_bound']:.4g}")


#: Report labels of CORPUS_CLASSES.
_CLASS_LABELS = {"solved": "solved (certified)", "bounded": "bounded (sound gap)",
                 "estimated": "estimated (policy, P(goal) and cost by rollouts)", "over budget": "over budget (nothing)",
                 "rejected": "rejected", "infeasible": "no finite-cost policy"}


def _print_corpus(rows: list) -> None:
    print("\n== IPPC corpus (gamma = 1, automatic method) ==")
    detail: dict = {}
    for r in rows:
        detail[r["status"]] = detail.get(r["status"], 0) + 1
        print(f"{r['problem']:<58} {r['status']:<24} {r['time_s']:7.2f} s  {_corpus_figures(r)}")
    counts = corpus_counts(rows)
    print(f"  {len(rows)} problems: " + ", ".join(f"{_CLASS_LABELS[k]}: {v}" for k, v in counts.items()))
    print("  by status: " + ", ".join(f"{k}: {v}" for k, v in sorted(detail.items())))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="riskplan bench", description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats and smaller models")
    ap.add_argument("--data", metavar="DIR", help="the data folder (default: the repository's data/)")
    ap.add_argument("--json", action="store_true", help="print the figures as one JSON object")
    ap.add_argument("--no-corpus", action="store_true", help="skip the IPPC corpus pass")
    ap.add_argument("--quiet", "-q", action="store_true", help="no progress lines on stderr")
    a = ap.parse_args(argv)
    global _quiet
    _quiet = a.quiet
    res = run(quick=a.quick, data=a.data, corpus=not a.no_corpus)
    if a.json:
        sys.stdout.write(json_dumps(res) + "\n")
    else:
        _print_human(res)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
