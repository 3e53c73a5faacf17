"""The ``riskplan`` command (DESIGN §5). Every subcommand accepts ``--json``; bad input exits
non-zero with one line on stderr."""

from __future__ import annotations

import argparse
import math
import sys
import time
from typing import List, Optional

from riskplan import _core
from riskplan._io import json_dumps
from riskplan.planning import DEFAULT_DEAD_END_PENALTY, load, solve, sweep


def _add_solver_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--dead-ends", choices=["penalty", "maxprob"], default="penalty",
                   help="dead-end treatment (default: penalty)")
    p.add_argument("--dead-end-penalty", type=float, default=DEFAULT_DEAD_END_PENALTY, metavar="D",
                   help=f"cost of entering a dead end in penalty mode (default: {DEFAULT_DEAD_END_PENALTY:g})")
    p.add_argument("--method", choices=["auto", "explicit", "search"], default="auto",
                   help="explicit value iteration, heuristic search, or automatic (default)")
    p.add_argument("--costs", choices=["file", "unit"], default="file",
                   help="action costs from the file (default) or 1 per action")
    p.add_argument("--state-limit", type=int, default=2_000_000, metavar="N",
                   help="largest reachable state space built explicitly (default: 2000000)")
    p.add_argument("--epsilon", type=float, default=1e-9, help="bound on the error of reported values")
    p.add_argument("--memory-limit", type=float, default=0.0, metavar="GIB",
                   help="memory budget of grounding in GiB (default 0: none): a larger estimate stops it with "
                        "an error naming the problem")
    p.add_argument("--time-limit", type=float, default=0.0, metavar="S",
                   help="wall-clock budget of each heuristic search in seconds (default 0: none); grounding "
                        "gets the same budget, except with --method explicit")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the human view")


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="riskplan", description="Risk-averse mission planning for AUVs.")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")

    s = sub.add_parser("solve", help="parse, ground and solve one risk parameter gamma")
    s.add_argument("files", nargs="+", metavar="FILES", help="PPDDL files (one domain and one problem)")
    s.add_argument("--gamma", type=float, default=1.0, help="risk parameter in (0, 1] (default 1: expected cost)")
    _add_solver_options(s)
    s.add_argument("--no-anytime", action="store_true",
                   help="a search stopped by its budget fails (exit 2, its lower bound on stderr) instead of "
                        "returning its incumbent with bounds and estimates")
    s.add_argument("--expansion-limit", type=int, default=0, metavar="N",
                   help="deterministic search budget: stop after expanding N states (default 0: none)")
    s.add_argument("--rollouts", type=int, default=1000, metavar="N",
                   help="Monte Carlo runs of a stopped search's incumbent (default 1000; 0: none)")
    s.add_argument("--horizon", type=int, default=1000, metavar="N", help="steps per run (default 1000)")
    s.add_argument("--seed", type=int, default=0, help="seed of the runs (default 0)")
    s.add_argument("--likely-ratio", type=float, default=0.5, metavar="R",
                   help="determinization replanning (the runs' policy where the incumbent's nominal path misses "
                        "the goal) plans first with the outcomes at least R times as likely as their action's most "
                        "likely one, with all outcomes where that finds no plan (default 0.5; 0: all outcomes at once)")
    s.add_argument("--incumbent-time-limit", type=float, default=None, metavar="S",
                   help="budget of what follows a stop (completing the incumbent, the runs); default: --time-limit")

    w = sub.add_parser("sweep", help="candidate plans over many gamma")
    w.add_argument("files", nargs="+", metavar="FILES")
    w.add_argument("--gammas", type=float, nargs="+", metavar="G", help="explicit gamma values")
    w.add_argument("--samples", type=int, metavar="N", help="number of gamma samples")
    w.add_argument("--gamma-range", type=float, nargs=2, default=[0.4, 1.0], metavar=("LO", "HI"),
                   help="sampling interval [LO, HI) (default: 0.4 1, as in the paper)")
    w.add_argument("--seed", type=int, default=0, help="seed of the gamma samples (default 0)")
    w.add_argument("--plot", metavar="FIG", help="also draw the candidates (certainty equivalent over gamma, "
                   "expected cost and goal probability) into FIG (.png, .svg or .pdf; needs matplotlib)")
    _add_solver_options(w)

    g = sub.add_parser("ground", help="ground a problem; optionally export the MDP to Storm's DRN format")
    g.add_argument("files", nargs="+", metavar="FILES")
    g.add_argument("--drn", metavar="OUT", help="write the explicit MDP as a DRN file")
    g.add_argument("--dead-end-penalty", type=float, default=DEFAULT_DEAD_END_PENALTY, metavar="D")
    g.add_argument("--costs", choices=["file", "unit"], default="file")
    g.add_argument("--state-limit", type=int, default=2_000_000, metavar="N")
    g.add_argument("--no-relevance", action="store_true", help="keep atoms and actions nothing reads")
    g.add_argument("--memory-limit", type=float, default=0.0, metavar="GIB",
                   help="memory budget of grounding in GiB (default 0: none): a larger estimate stops it with "
                        "an error naming the problem")
    g.add_argument("--json", action="store_true")
    mp = sub.add_parser("map", help="sonar survey of a scenario's scene into an occupancy map (.bt/.ot)")
    mp.add_argument("scenario", metavar="SCENARIO", help="scenario file (YAML)")
    mp.add_argument("--out", required=True, metavar="MAP", help="map file to write: .bt (free/occupied) or .ot (log-odds)")
    mp.add_argument("--seed", type=int, help="seed of the sonar noise (default: the scenario's sonar.seed)")
    mp.add_argument("--no-quality", action="store_true", help="skip precision/recall against the true scene")
    mp.add_argument("--json", action="store_true")

    md = sub.add_parser("model", help="roadmap and PPDDL model of a scenario (from a map, or surveying first)")
    md.add_argument("scenario", metavar="SCENARIO", help="scenario file (YAML)")
    md.add_argument("--map", metavar="MAP", help="occupancy map (.bt/.ot) from 'riskplan map' (default: survey now)")
    md.add_argument("--out-dir", required=True, metavar="DIR", help="folder for domain.pddl, problem.pddl, roadmap.json")
    md.add_argument("--seed", type=int, help="seed of the sonar noise when surveying")
    md.add_argument("--json", action="store_true")

    rf = sub.add_parser("refine", help="refine the candidate plans into trajectories (OMPL + FCL paths, LIPB timing)")
    rf.add_argument("scenario", metavar="SCENARIO", help="scenario file (YAML)")
    rf.add_argument("--model-dir", metavar="DIR", help="folder from 'riskplan model' (default: run map, model and sweep now)")
    rf.add_argument("--map", metavar="MAP", help="occupancy map (default: DIR/map.ot or .bt, else a new survey)")
    rf.add_argument("--out-dir", required=True, metavar="DIR", help="folder for trajectories/<id>.json and refine.json")
    rf.add_argument("--json", action="store_true")

    b = sub.add_parser("bench", help="the benchmark suite (see benchmarks/README.md)")
    b.add_argument("--quick", action="store_true", help="fewer repeats and smaller models")
    b.add_argument("--data", help="the data folder (default: the repository's data/)")
    b.add_argument("--json", action="store_true")
    b.add_argument("--no-corpus", action="store_true", help="skip the IPPC corpus pass")
    return ap


def _cmd_bench(a) -> int:
    from riskplan import bench

    argv = ((["--quick"] if a.quick else []) + (["--data", a.data] if a.data else []) + (["--json"] if a.json else [])
            + (["--no-corpus"] if a.no_corpus else []))
    return bench.main(argv)


def _fmt(x: float) -> str:
    if x is None:
        return "-"
    if math.isinf(x):
        return "inf"
    return f"{x:.6g}"


def _print_json(obj) -> None:
    sys.stdout.write(json_dumps(obj) + "\n")


def _stderr_progress(message: str) -> None:
    print(f"riskplan: {message}", file=sys.stderr, flush=True)


def _search_progress_printer(time_limit: float):
    """Progress lines on stderr; the first one of a search without a budget says how to bound it."""
    first = [time_limit <= 0]

    def report(message: str) -> None:
        _stderr_progress(message)
        if first[0]:
            first[0] = False
            _stderr_progress("(no time limit: --time-limit S returns the best policy found within S seconds; "
                             "Ctrl-C aborts)")
    return report


def _grounding_budget(a) -> float:
    """--time-limit also bounds grounding (as the Planner does with a search budget), except for
    --method explicit, whose solve the budget stops with its sound bracket instead."""
    return 0.0 if a.method == "explicit" else max(float(a.time_limit), 0.0)


def _memory_budget(a) -> int:
    """--memory-limit (GiB) in bytes for load()."""
    if not (a.memory_limit >= 0.0):
        raise ValueError(f"--memory-limit must be >= 0 GiB (0: none), got {a.memory_limit}")
    return int(round(a.memory_limit * 2**30))


def _cmd_solve(a) -> int:
    problem = load(a.files, costs=a.costs, state_limit=a.state_limit, progress=_stderr_progress,
                   time_limit=_grounding_budget(a), memory_limit=_memory_budget(a))
    r = solve(problem, a.gamma, dead_ends=a.dead_ends, dead_end_penalty=a.dead_end_penalty,
              method=a.method, epsilon=a.epsilon, time_limit=a.time_limit, anytime=not a.no_anytime,
              expansion_limit=a.expansion_limit, rollouts=a.rollouts, horizon=a.horizon, seed=a.seed,
              incumbent_time_limit=a.incumbent_time_limit, likely_ratio=a.likely_ratio,
              progress=_search_progress_printer(a.time_limit))
    if a.json:
        d = r.to_dict()
        d["warnings"] = problem.warnings
        _print_json(d)
    else:
        for w in problem.warnings:
            print(w, file=sys.stderr)
        print(f"problem {problem.problem_name} (domain {problem.domain_name}), gamma = {r.gamma:g}, "
              f"{r.method} model: {r.states} states, {r.actions} actions, {r.transitions} transitions")
        if not r.feasible:
            print(f"infeasible: {r.message}")
            if r.min_feasible_gamma is not None:
                print(f"smallest feasible gamma found: {r.min_feasible_gamma:.6g}")
        else:
            print(f"status                {_status_line(r)}")
            exact = "" if r.certified else "   (exact, of the returned policy)"
            if r.expected_cost is not None:
                print(f"goal probability      {_fmt(r.goal_probability)}{exact}")
                print(f"expected cost         {_fmt(r.expected_cost)}   (optimum in [{_fmt(r.lower_bound)}, {_fmt(r.upper_bound)}])")
                print(f"cost variance         {_fmt(r.cost_variance)}")
                print(f"certainty equivalent  {_fmt(r.certainty_equivalent)}")
            else:
                print(f"optimum               >= {_fmt(r.lower_bound)} (certified); the policy's figures are not certified")
            e = r.estimate
            if e is not None:
                ci = lambda t: f"[{_fmt(t[0])}, {_fmt(t[1])}]"  # noqa: E731
                print(f"estimated by {e.runs} runs (horizon {e.horizon}, seed {e.seed}, "
                      f"{e.confidence:.0%} intervals; {e.truncated_runs} truncated):")
                print(f"  goal probability      {_fmt(e.goal_probability)} {ci(e.goal_probability_ci)}")
                print(f"  expected cost         {_fmt(e.expected_cost)} {ci(e.expected_cost_ci)}")
                if r.gamma < 1.0:
                    print(f"  certainty equivalent  {_fmt(e.certainty_equivalent)} {ci(e.certainty_equivalent_ci)}")
            print(f"plan ({len(r.plan)} actions):")
            for i, act in enumerate(r.plan, 1):
                print(f"  {i:3d}. {act}")
        t = r.timings
        print(f"time: parse {t['parse_s'] * 1e3:.3f} ms, ground {t['ground_s'] * 1e3:.3f} ms, "
              f"solve {t['solve_s'] * 1e3:.3f} ms")
    return 0 if r.feasible else 3


def _status_line(r) -> str:
    if r.status == "solved":
        return "solved (certified)"
    # stopped_by is a StopReason name ("time_limit"): in words, "stopped by its time limit".
    by = f"stopped by its {r.stopped_by.replace('_', ' ')}" if r.stopped_by else "stopped by its budget"
    if r.status == "bounded":
        return f"bounded with gap {_fmt(r.gap)} ({by})"
    if r.status == "estimated":
        return f"estimated ({by}; no upper bound known)"
    return f"unevaluated ({by}; only the lower bound is known)"


def _cmd_sweep(a) -> int:
    if a.gammas is None and a.samples is None:
        raise ValueError("sweep needs --gammas G... or --samples N")
    problem = load(a.files, costs=a.costs, state_limit=a.state_limit, progress=_stderr_progress,
                   time_limit=_grounding_budget(a), memory_limit=_memory_budget(a))
    r = sweep(problem, a.gammas, samples=a.samples, gamma_range=tuple(a.gamma_range), seed=a.seed,
              dead_ends=a.dead_ends, dead_end_penalty=a.dead_end_penalty, method=a.method, epsilon=a.epsilon, time_limit=a.time_limit,
              progress=_stderr_progress)
    if a.plot:
        from riskplan.plots import plot_sweep

        plot_sweep(r, a.plot, title=f"{problem.problem_name}: {len(r.candidates)} candidate plans over "
                                    f"{len(r.gammas)} gammas")
    if a.json:
        d = r.to_dict()
        d["warnings"] = problem.warnings
        if a.plot:
            d["plot"] = a.plot
        _print_json(d)
        return 0
    for w in problem.warnings:
        print(w, file=sys.stderr)
    print(f"problem {problem.problem_name}: {len(r.gammas)} gamma values in "
          f"[{min(r.gammas):.4g}, {max(r.gammas):.4g}] -> {len(r.candidates)} distinct candidate plans")
    header = f"{'id':<4} {'gammas':>5} {'gamma range':>15} {'E[cost]':>10} {'Var[cost]':>10} {'P(goal)':>8} {'len':>4}  plan"
    print(header)
    print("-" * len(header))
    for c in r.candidates:
        rng = f"{min(c.gammas):.3f}-{max(c.gammas):.3f}"
        print(f"{c.id:<4} {len(c.gammas):>5} {rng:>15} {_fmt(c.expected_cost):>10} {_fmt(c.cost_variance):>10} "
              f"{_fmt(c.goal_probability):>8} {len(c.plan):>4}  {c.schema}")
    if r.infeasible_gammas:
        print(f"{len(r.infeasible_gammas)} gamma values had no policy of finite utility "
              f"(largest: {max(r.infeasible_gammas):.4g})")
    t = r.timings
    print(f"time: parse {t['parse_s'] * 1e3:.3f} ms, ground {t['ground_s'] * 1e3:.3f} ms, "
          f"solve (all gamma) {t['solve_s'] * 1e3:.3f} ms")
    if a.plot:
        print(f"figure: {a.plot}")
    return 0


def _cmd_ground(a) -> int:
    t0 = time.perf_counter()
    problem = load(a.files, costs=a.costs, state_limit=a.state_limit, relevance=not a.no_relevance,
                   memory_limit=_memory_budget(a))
    m = problem.mdp()
    s = problem.stats
    out = {
        "explicit": m is not None,
        "states": m.num_states if m is not None else None,
        "actions": m.num_choices if m is not None else None,
        "transitions": m.num_transitions if m is not None else None,
        "atoms": s.atoms,
        "relevant_atoms": s.relevant_atoms,
        "ground_actions": s.ground_actions,
        "relevant_actions": s.relevant_actions,
        "unit_costs": s.unit_costs,
        "warnings": problem.warnings,
    }
    if a.drn:
        problem.write_drn(a.drn, a.dead_end_penalty)
        out["drn"] = a.drn
    out["timings"] = {"total_s": time.perf_counter() - t0}
    if a.json:
        _print_json(out)
    else:
        for w in problem.warnings:
            print(w, file=sys.stderr)
        if m is None:
            print(f"reachable state space exceeds {a.state_limit} states (implicit model only)")
        else:
            print(f"{m.num_states} states, {m.num_choices} actions, {m.num_transitions} transitions")
        print(f"atoms {s.relevant_atoms}/{s.atoms} relevant, ground actions {s.relevant_actions}/{s.ground_actions} relevant")
        if a.drn:
            print(f"wrote {a.drn}")
    return 0


def _cmd_map(a) -> int:
    from riskplan import model

    t0 = time.perf_counter()
    occupancy, stats = model.build_map(a.scenario, a.seed, progress=model.stderr_progress, quality=not a.no_quality)
    t1 = time.perf_counter()
    occupancy.save(a.out)
    stats["timings"]["save_s"] = time.perf_counter() - t1
    stats["timings"]["total_s"] = time.perf_counter() - t0
    stats["out"] = a.out
    if a.json:
        _print_json(stats)
        return 0
    t = stats["timings"]
    print(f"map {a.out}: resolution {stats['resolution']:g} m, {stats['pings']} pings, {stats['rays']} rays")
    print(f"voxels: {stats['occupied_voxels']} occupied, {stats['free_voxels']} free (leaves)")
    if stats["precision"] is not None:
        print(f"quality: precision {_fmt(stats['precision'])}, recall {_fmt(stats['recall'])}")
    print(f"time: survey {t['survey_s']:.3f} s, insert {t['insert_s']:.3f} s, quality {t['quality_s']:.3f} s, "
          f"total {t['total_s']:.3f} s")
    return 0


def _cmd_model(a) -> int:
    from riskplan import model

    out = model.build_model(a.scenario, a.map, a.out_dir, seed=a.seed, progress=model.stderr_progress)
    for w in out["warnings"]:
        print(f"riskplan: warning: {w}", file=sys.stderr)
    if a.json:
        _print_json(out)
        return 0
    t = out["timings"]
    print(f"roadmap {out['roadmap']}: {out['waypoints']} waypoints ({out['critical_waypoints']} critical, "
          f"{out['automatic_critical_waypoints']} of them found in the map), {out['edges']} edges")
    print(f"model {out['domain']} + {out['problem']}: {out['actions']} actions")
    print(f"time: map {t['map_s']:.3f} s, roadmap {t['roadmap_s']:.3f} s, model {t['model_s']:.3f} s, "
          f"total {t['total_s']:.3f} s")
    return 0


def _cmd_refine(a) -> int:
    from riskplan import model, refine

    out = refine.refine(a.scenario, a.model_dir, a.out_dir, map=a.map, progress=model.stderr_progress)
    if a.json:
        _print_json(out)
        return 0
    header = f"{'id':<4} {'ok':<3} {'length m':>9} {'duration s':>10} {'min clr m':>9} {'refine ms':>9}  trajectory / reason"
    print(header)
    print("-" * len(header))
    for p in out["plans"]:
        if p["ok"]:
            print(f"{p['id']:<4} {'yes':<3} {p['low_level_length']:>9.2f} {p['duration']:>10.1f} {_fmt(p['min_clearance']):>9} "
                  f"{p['refine_s'] * 1e3:>9.1f}  {p['trajectory']}")
        else:
            print(f"{p['id']:<4} {'no':<3} {'-':>9} {'-':>10} {'-':>9} {p['refine_s'] * 1e3:>9.1f}  {p['reason']}")
    t = out["timings"]
    print(f"time: map {t['map_s']:.3f} s, model {t['model_s']:.3f} s, sweep {t['sweep_s']:.3f} s, "
          f"refiner setup {t['setup_s']:.3f} s, refine (all plans) {t['refine_s']:.3f} s, total {t['total_s']:.3f} s")
    return 0


def main(argv: Optional[List[str]] = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return {"solve": _cmd_solve, "sweep": _cmd_sweep, "ground": _cmd_ground, "bench": _cmd_bench,
                "map": _cmd_map, "model": _cmd_model, "refine": _cmd_refine}[args.command](args)
    except _core.ppddl.ParseError as e:
        print(str(e), file=sys.stderr)
    except (ValueError, _core.mdp.StateLimitExceeded, OSError, RuntimeError) as e:
        print(f"riskplan: error: {e}", file=sys.stderr)
    except KeyboardInterrupt:  # Ctrl-C; a running search stops at its next progress report
        print("riskplan: interrupted", file=sys.stderr)
        return 130
    return 2


if __name__ == "__main__":
    raise SystemExit(main())
