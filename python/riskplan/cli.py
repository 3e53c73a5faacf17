"""The ``riskplan`` command (DESIGN §5; docs/cli.md is its contract). Every subcommand accepts
``--json``; an error is one line on stderr and an exit code that says what kind it was
(:data:`EXIT_CODES`), the same for every subcommand. Options are named as the C++ option fields they
set, unit suffix included (``--time-limit-s`` sets ``SearchOptions.time_limit_s``), one meaning per
name across subcommands, and out-of-range values are usage errors that name the option and its
range; errors from the library are worded with the option or scenario key they concern."""

from __future__ import annotations

import argparse
import math
import os
import signal
import sys
import threading
import time
from typing import Callable, List, Optional

from riskplan import _core
from riskplan._io import json_dumps
from riskplan.planning import (DEFAULT_DEAD_END_PENALTY, MAX_EPSILON, cost_unit_label, goal_not_reached, load, solve,
                               sweep)
from riskplan._cli_words import RENAMED, RENAMED_IN, _cli_message, _renamed, _short  # noqa: F401 (RENAMED*: tests, docs)
from riskplan.scenario.settings import MAX_SWEEP_SAMPLES
from riskplan.scenario.simulation import MAX_RUNS

#: Exit codes (docs/cli.md).
EXIT_OK = 0
EXIT_INTERNAL = 1      #: a bug or a broken installation (one line, no traceback)
EXIT_USAGE = 2         #: the command line is wrong: unknown option, missing or out-of-range value
EXIT_INFEASIBLE = 3    #: the input is fine but has no solution: no policy of finite utility, a blocked target
EXIT_BAD_INPUT = 4     #: a file cannot be read or written, or its content is wrong
EXIT_BUDGET = 5        #: a time, memory, state or expansion budget stopped the work with nothing to return
EXIT_INTERRUPTED = 130  #: Ctrl-C (128 + SIGINT, as a shell reports it)
EXIT_BROKEN_PIPE = 141  #: stdout closed early (riskplan ... | head): 128 + SIGPIPE, as a shell reports it
EXIT_TERMINATED = 143  #: SIGTERM (kill, a scheduler's stop): 128 + SIGTERM, as a shell reports it
EXIT_CODES = {EXIT_OK: "success", EXIT_INTERNAL: "internal error", EXIT_USAGE: "usage error",
              EXIT_INFEASIBLE: "infeasible problem", EXIT_BAD_INPUT: "bad input", EXIT_BUDGET: "budget stop",
              EXIT_INTERRUPTED: "interrupted", EXIT_BROKEN_PIPE: "output closed", EXIT_TERMINATED: "terminated"}


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised in the main thread by :func:`_on_sigterm`: a KeyboardInterrupt, so that it
    stops the work on every path Ctrl-C does (the progress callbacks of the C++ work, the campaign's
    cancel-and-store) and leaves no half-written file; the command then exits 143."""


def _on_sigterm(signum, frame) -> None:
    raise Terminated()

#: The C++ integer ranges the options end in (64-bit Linux, as the extension is built).
SIZE_MAX = 2**64 - 1
UINT64_MAX = 2**64 - 1
#: What ``sweep`` does without --gammas or --samples: the paper's sweep.
PAPER_SAMPLES = 100
PAPER_GAMMA_RANGE = (0.4, 1.0)


# --- argument types: out-of-range values are usage errors naming the option and the range ----------


def _integer(lo: int, hi: int) -> Callable[[str], int]:
    rng = f"an integer in [{lo}, {hi}]"

    def parse(text: str) -> int:
        try:
            v = int(text.strip(), 10)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {rng}, got {text!r}") from None
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"expected {rng}, got {v}")
        return v
    return parse


def _show(v: float) -> str:
    return str(int(v)) if v.is_integer() and abs(v) < 1e18 else f"{v:g}"


def _number(lo: Optional[float] = None, hi: Optional[float] = None, *, lo_open: bool = False,
            hi_open: bool = False) -> Callable[[str], float]:
    if lo is not None and hi is not None:
        rng = f"a number in {'(' if lo_open else '['}{_show(lo)}, {_show(hi)}{')' if hi_open else ']'}"
    elif lo is not None:
        rng = f"a number {'>' if lo_open else '>='} {_show(lo)}"
    else:
        rng = "a number"

    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {rng}, got {text!r}") from None
        ok = math.isfinite(v)
        if ok and lo is not None:
            ok = v > lo if lo_open else v >= lo
        if ok and hi is not None:
            ok = v < hi if hi_open else v <= hi
        if not ok:
            raise argparse.ArgumentTypeError(f"expected {rng}, got {text}")
        return v
    return parse


_GAMMA = _number(0.0, 1.0, lo_open=True)
_SEED = _integer(0, UINT64_MAX)
_SECONDS = _number(0.0)
_COUNT = _integer(0, SIZE_MAX)
_POSITIVE_COUNT = _integer(1, SIZE_MAX)
#: --runs and --samples have the bounds of the scenario's simulation.runs and sweep.samples.
_RUNS = _integer(1, MAX_RUNS)
_SAMPLES = _integer(1, MAX_SWEEP_SAMPLES)
#: --memory-limit-gib in bytes must fit GroundOptions.memory_limit_bytes (std::size_t), and be 0 or at
#: least the 1 MiB the grounder accepts.
_GIB_RANGE = _number(0.0, float(SIZE_MAX >> 30))
_MIN_GIB = 1.0 / 1024


def _GIB(text: str) -> float:
    v = _GIB_RANGE(text)
    if 0 < v < _MIN_GIB:
        raise argparse.ArgumentTypeError(f"expected 0 (none) or at least {_MIN_GIB:g} GiB (1 MiB), got {text}")
    return v


def _figure(text: str) -> str:
    """--plot FIG: a file name matplotlib can write (checked before any work is done)."""
    from riskplan.plots import check_figure_path

    try:
        return check_figure_path(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


class _HelpFormatter(argparse.HelpFormatter):
    """argparse's formatter, except that description and epilog lines indented by two spaces (the
    examples) are kept as they are instead of being re-wrapped."""

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        paragraphs, out = text.split("\n"), []
        for line in paragraphs:
            out.append(indent + line if line.startswith("  ") or not line else super()._fill_text(line, width, indent))
        return "\n".join(out)


class _VersionAction(argparse.Action):
    """--version: the package version and the git describe of its build (computed only when asked)."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS, help=None):
        super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        from riskplan._version import version_line

        sys.stdout.write(version_line() + "\n")
        parser.exit(EXIT_OK)


class _Parser(argparse.ArgumentParser):
    """argparse with usage errors in one line (and exit code EXIT_USAGE)."""

    def error(self, message: str):  # noqa: D401 - argparse's hook
        self.exit(EXIT_USAGE, f"{self.prog}: error: {_short(message)} (see '{self.prog} --help')\n")


def _add_quiet(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quiet", "-q", action="store_true", help="no progress lines on stderr (warnings, notes and "
                   "errors still go there)")


def _add_input_limits(p: argparse.ArgumentParser) -> None:
    default = _core.ppddl.GroundOptions().max_ground_actions  # one definition: the C++ default
    p.add_argument("--max-ground-actions", type=_COUNT, default=default, metavar="N",
                   help=f"refuse to ground more than N ground actions (0: no limit; default {default}), checked "
                        f"before an action's bindings are enumerated and while they are (exit {EXIT_BUDGET})")
    max_bytes = _core.ppddl.ParseOptions().max_file_bytes
    p.add_argument("--max-file-bytes", type=_COUNT, default=max_bytes, metavar="N",
                   help=f"refuse a PPDDL file larger than N bytes (0: no limit; default {max_bytes}, 256 MiB; exit "
                        f"{EXIT_BAD_INPUT})")


def _add_time_limit(p: argparse.ArgumentParser, what: str) -> None:
    """--time-limit-s, one definition for solve, sweep and ground; ``what`` says what it bounds."""
    p.add_argument("--time-limit-s", type=_SECONDS, default=0.0, metavar="S",
                   help=f"{what} (exit {EXIT_BUDGET} when it runs out with nothing to return)")


def _add_solver_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--dead-ends", choices=["penalty", "maxprob"], default="penalty",
                   help="dead-end treatment (default: penalty)")
    p.add_argument("--dead-end-penalty", type=_number(0.0), default=DEFAULT_DEAD_END_PENALTY, metavar="D",
                   help=f"cost of entering a dead end in penalty mode, in the model's cost units (default: "
                        f"{DEFAULT_DEAD_END_PENALTY:g})")
    p.add_argument("--method", choices=["auto", "explicit", "search"], default="auto",
                   help="explicit value iteration, heuristic search, or automatic (default)")
    p.add_argument("--costs", choices=["file", "unit"], default="file",
                   help="action costs from the file (default) or 1 per action")
    p.add_argument("--state-limit", type=_POSITIVE_COUNT, default=2_000_000, metavar="N",
                   help="largest reachable state space built explicitly (default: 2000000)")
    p.add_argument("--epsilon", type=_number(0.0, MAX_EPSILON, lo_open=True), default=1e-9,
                   help=f"bound on the error of reported values, in cost units, in (0, {MAX_EPSILON:g}] (default: "
                        "1e-9)")
    p.add_argument("--memory-limit-gib", type=_GIB, default=0.0, metavar="GIB",
                   help="memory budget of grounding in GiB (default 0: none): a larger estimate stops it with "
                        "an error naming the problem")
    _add_time_limit(p, "wall-clock budget of each heuristic search in seconds (default 0: none); reading and "
                       "grounding get the same budget, except with --method explicit")
    _add_input_limits(p)
    p.add_argument("--json", action="store_true", help="print one JSON object instead of the human view")
    _add_quiet(p)


_EXIT_EPILOG = ("exit codes (the same for every command): 0 success, 1 internal error, 2 usage error, 3 infeasible "
                "problem, 4 bad input, 5 budget stop, 130 interrupted (Ctrl-C), 141 output closed (| head), "
                "143 terminated (SIGTERM); docs/cli.md")


def _parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="riskplan", description="Risk-averse mission planning for AUVs (docs/cli.md).\n\n"
                 "Example:\n  riskplan run scenarios/tank_field.yaml --runs 100", epilog=_EXIT_EPILOG,
                 allow_abbrev=False, formatter_class=_HelpFormatter)
    ap.add_argument("--version", action=_VersionAction, help="print the version (and the git describe of the "
                    "build, when known) and exit")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=_Parser)

    ap.commands = {}  # name -> the subcommand's parser (for its usage errors)

    def command(name: str, example: str, **kw) -> argparse.ArgumentParser:
        """A subcommand whose help ends with its example(s) (one per line) and the exit codes."""
        epilog = "Example:\n" + "\n".join(f"  {e}" for e in example.split("\n")) + "\n\n" + _EXIT_EPILOG
        kw.setdefault("description", kw.get("help"))
        ap.commands[name] = sub.add_parser(name, allow_abbrev=False, epilog=epilog, formatter_class=_HelpFormatter,
                                           **kw)
        return ap.commands[name]

    tank = "scenarios/planning/tank_field/domain.pddl scenarios/planning/tank_field/problem.pddl"
    s = command("solve", f"riskplan solve {tank} --gamma 0.8",
                help="parse, ground and solve one risk parameter gamma")
    s.add_argument("files", nargs="+", metavar="FILES", help="PPDDL files (one domain and one problem)")
    s.add_argument("--gamma", type=_GAMMA, default=1.0, help="risk parameter in (0, 1] (default 1: expected cost)")
    _add_solver_options(s)
    s.add_argument("--no-anytime", action="store_true",
                   help=f"a search stopped by its budget fails (exit {EXIT_BUDGET}, its lower bound on stderr) instead "
                        "of returning its incumbent with bounds and estimates")
    s.add_argument("--expansion-limit", type=_COUNT, default=0, metavar="N",
                   help="deterministic search budget: stop after expanding N states (default 0: none)")
    s.add_argument("--rollouts", type=_COUNT, default=1000, metavar="N",
                   help="Monte Carlo runs of a stopped search's incumbent (default 1000; 0: none)")
    s.add_argument("--rollout-horizon", type=_POSITIVE_COUNT, default=1000, metavar="N",
                   help="steps per run (default 1000)")
    s.add_argument("--seed", type=_SEED, metavar="S", default=0, help="experiment seed: of the rollouts (default 0)")
    s.add_argument("--replan-likely-ratio", type=_number(0.0, 1.0), default=0.5, metavar="R",
                   help="determinization replanning (the runs' policy where the incumbent's nominal path misses "
                        "the goal) plans first with the outcomes at least R times as likely as their action's most "
                        "likely one, with all outcomes where that finds no plan (default 0.5; 0: all outcomes at once)")
    s.add_argument("--incumbent-time-limit-s", type=_SECONDS, default=None, metavar="S",
                   help="budget of what follows a stop (completing the incumbent, the runs); default: --time-limit-s")

    w = command("sweep", f"riskplan sweep {tank} --samples 100 --gamma-seed 1 --out candidates.json",
                help="candidate plans over many gamma (candidates.json with --out)")
    w.add_argument("files", nargs="+", metavar="FILES", help="PPDDL files (one domain and one problem)")
    w.add_argument("--gammas", type=_GAMMA, nargs="+", metavar="G", help="explicit gamma values")
    w.add_argument("--samples", type=_SAMPLES, metavar="N", help=f"number of gamma samples (default, without "
                   f"--gammas: {PAPER_SAMPLES}, as in the paper)")
    w.add_argument("--gamma-range", type=_GAMMA, nargs=2, default=list(PAPER_GAMMA_RANGE), metavar=("LO", "HI"),
                   help="sampling interval [LO, HI) (default: 0.4 1, as in the paper)")
    w.add_argument("--gamma-seed", type=_SEED, default=0, metavar="S", help="seed of the gamma samples (default 0)")
    w.add_argument("--out", metavar="FILE", help="write the candidates to FILE (candidates.json, docs/formats.md), "
                   "which 'riskplan refine --candidates' reads")
    w.add_argument("--plot", metavar="FIG", type=_figure, help="also draw the candidates (certainty equivalent over gamma, "
                   "expected cost and goal probability) into FIG (.png, .svg or .pdf; needs matplotlib)")
    _add_solver_options(w)

    g = command("ground", f"riskplan ground {tank} --drn tank_field.drn",
                help="ground a problem; optionally export the MDP to Storm's DRN format")
    g.add_argument("files", nargs="+", metavar="FILES", help="PPDDL files (one domain and one problem)")
    g.add_argument("--drn", metavar="OUT", help="write the explicit MDP as a DRN file")
    g.add_argument("--dead-end-penalty", type=_number(0.0), default=DEFAULT_DEAD_END_PENALTY, metavar="D",
                   help=f"cost of the DRN's dead-end transitions (default: {DEFAULT_DEAD_END_PENALTY:g})")
    g.add_argument("--costs", choices=["file", "unit"], default="file",
                   help="action costs from the file (default) or 1 per action")
    g.add_argument("--state-limit", type=_POSITIVE_COUNT, default=2_000_000, metavar="N",
                   help="largest reachable state space built explicitly (default: 2000000); a larger one is "
                        "reported as implicit, and cannot be exported with --drn")
    g.add_argument("--no-relevance-analysis", action="store_true", help="keep atoms and actions nothing reads")
    _add_time_limit(g, "wall-clock budget of reading and grounding in seconds (default 0: none)")
    _add_input_limits(g)
    g.add_argument("--memory-limit-gib", type=_GIB, default=0.0, metavar="GIB",
                   help="memory budget of grounding in GiB (default 0: none): a larger estimate stops it with "
                        "an error naming the problem")
    g.add_argument("--json", action="store_true", help="print one JSON object instead of the human view")

    mp = command("map", "riskplan map scenarios/tank_field.yaml --out tank_field.ot --sonar-seed 1",
                 help="sonar survey of a scenario's scene into an occupancy map (.bt/.ot) and its map.json")
    mp.add_argument("scenario", metavar="SCENARIO", help="scenario file (YAML)")
    mp.add_argument("--out", required=True, metavar="MAP",
                    help="map file to write: .bt (free/occupied) or .ot (log-odds); map.json goes beside it")
    mp.add_argument("--sonar-seed", type=_SEED, metavar="S", help="seed of the sonar noise (default: the scenario's "
                    "sonar.seed)")
    mp.add_argument("--no-quality", action="store_true", help="skip precision/recall against the true scene")
    mp.add_argument("--json", action="store_true", help="print the map.json document")
    _add_quiet(mp)

    md = command("model", "riskplan model scenarios/tank_field.yaml --map tank_field.ot --out-dir model",
                 help="roadmap and PPDDL model of a scenario (from a map, or surveying first)")
    md.add_argument("scenario", metavar="SCENARIO", help="scenario file (YAML)")
    md.add_argument("--map", metavar="MAP", help="occupancy map from 'riskplan map', with its map.json beside it "
                    "(default: survey now, saved as DIR/map.ot)")
    md.add_argument("--out-dir", required=True, metavar="DIR",
                    help="folder for domain.pddl, problem.pddl, roadmap.json and model.json")
    md.add_argument("--sonar-seed", type=_SEED, metavar="S", help="seed of the sonar noise when surveying (default: "
                    "the scenario's sonar.seed; not with --map)")
    md.add_argument("--edge-probabilities", metavar="FILE", help="collision probabilities of the edges observed in "
                    "the simulation ('riskplan calibrate --out'), used instead of the formula for the edges it has")
    md.add_argument("--json", action="store_true", help="print the model.json document")
    _add_quiet(md)

    rf = command("refine", "riskplan refine scenarios/tank_field.yaml --candidates candidates.json --out-dir refined",
                 help="refine candidate plans into trajectories (OMPL + FCL paths, LIPB timing)")
    rf.add_argument("scenario", metavar="SCENARIO", help="scenario file (YAML)")
    rf.add_argument("--candidates", metavar="FILE", help="refine exactly these plans (a candidates.json from "
                    "'riskplan sweep --out'), on the model and map they name (default: sweep now)")
    rf.add_argument("--model-dir", metavar="DIR", help="folder from 'riskplan model' (default: the one the candidates "
                    "name, else build the model now into DIR/model)")
    rf.add_argument("--map", metavar="MAP", help="occupancy map (default: the one the model names, else survey now)")
    rf.add_argument("--out-dir", required=True, metavar="DIR",
                    help="folder for trajectories/<id>.json and refine.json (and what the stages run here make)")
    rf.add_argument("--json", action="store_true", help="print the refine.json document")
    _add_quiet(rf)

    sm = command("simulate", "riskplan simulate scenarios/tank_field.yaml --trajectory refined/trajectories/P1.json "
                 "--runs 200 --seed 1 --out runs.csv",
                 help="Monte Carlo runs of a trajectory in the scenario's true scene (riskplan::sim)")
    sm.add_argument("scenario", metavar="SCENARIO", help="scenario file (YAML): its scene, vehicle, environment and "
                    "simulation settings")
    sm.add_argument("--trajectory", required=True, metavar="FILE",
                    help="trajectory JSON from 'riskplan refine' (trajectories/<id>.json)")
    sm.add_argument("--runs", type=_RUNS, metavar="N", help="runs (default: the scenario's simulation.runs)")
    sm.add_argument("--workers", type=_COUNT, metavar="K",
                    help="threads (default: simulation.workers; 0: all cores); the results do not depend on it")
    sm.add_argument("--seed", type=_SEED, metavar="S", help="experiment seed (default: simulation.seed); run i's "
                    "random streams come from the seed and i")
    sm.add_argument("--out", metavar="CSV", help="write one row per run (docs/formats.md, runs CSV)")
    sm.add_argument("--history-runs", type=_COUNT, nargs="+", metavar="I",
                    help="keep the state history of these runs (for --history-out and --plot)")
    sm.add_argument("--history-out", metavar="NPZ", help="write the kept histories (NumPy .npz, docs/formats.md)")
    sm.add_argument("--plot", metavar="FIG", type=_figure, help="draw the kept runs over the reference (top view) and their "
                    "clearance over time into FIG (.png, .svg or .pdf; needs matplotlib; default runs 0-4)")
    sm.add_argument("--json", action="store_true", help="print one JSON object instead of the human view")
    _add_quiet(sm)

    cb = command("calibrate", "riskplan calibrate scenarios/tank_field.yaml --model-dir model --runs 100 "
                 "--out edge_probabilities.json",
                 help="fly each roadmap edge in the simulation: predicted vs simulated collision "
                 "probability")
    cb.add_argument("scenario", metavar="SCENARIO", help="scenario file (YAML)")
    cb.add_argument("--model-dir", required=True, metavar="DIR", help="folder from 'riskplan model' (its roadmap.json "
                    "and map)")
    cb.add_argument("--runs", type=_RUNS, default=100, metavar="N", help="runs per edge, flown from "
                    "its first waypoint to its second (default 100)")
    cb.add_argument("--seed", type=_SEED, metavar="S", help="experiment seed (default: simulation.seed)")
    cb.add_argument("--workers", type=_COUNT, metavar="K", help="threads (default: simulation.workers; 0: all cores)")
    cb.add_argument("--confidence", type=_number(0.0, 1.0, lo_open=True, hi_open=True), default=0.95, metavar="C",
                    help="confidence of the Wilson intervals (default 0.95)")
    cb.add_argument("--out", metavar="FILE", help="write the observed probabilities (edge_probabilities.json, "
                    "docs/formats.md), which 'riskplan model --edge-probabilities' reads")
    cb.add_argument("--plot", metavar="FIG", type=_figure, help="draw the reliability diagram (predicted against observed) into FIG")
    cb.add_argument("--json", action="store_true", help="print the calibration document")
    _add_quiet(cb)

    rn = command("run", "riskplan run scenarios/tank_field.yaml --runs 100 --workers 2",
                 help="the whole pipeline: map, model, sweep, refine, routes, simulate, assess, select, "
                 "report", description="Run every stage on SCENARIO, each reading the previous stage's artifact in "
                 "--out; a stage whose inputs have not changed is not run again, and the simulation resumes from "
                 "the runs the store holds (docs/pipeline.md).")
    rn.add_argument("scenario", metavar="SCENARIO", help="scenario file (YAML)")
    rn.add_argument("--runs", type=_RUNS, metavar="N", help="Monte Carlo runs per plan (default: "
                    "simulation.runs)")
    rn.add_argument("--workers", type=_COUNT, default=0, metavar="K", help="worker processes (local) or Dask workers "
                    "of a LocalCluster (default 0: the machine's cores); the results do not depend on it")
    rn.add_argument("--executor", choices=("local", "dask"), default="local", help="where the runs are flown: local "
                    "processes (default) or Dask distributed")
    rn.add_argument("--scheduler", metavar="ADDR", help="Dask scheduler address (tcp://host:port); without it "
                    "--executor dask starts a LocalCluster of --workers workers")
    rn.add_argument("--db", metavar="FILE", help="the SQLite store (default OUT/riskplan.db); the same store and "
                    "seed resume an interrupted run")
    rn.add_argument("--out", metavar="DIR", help="output folder of every artifact (default out/<scenario name>)")
    rn.add_argument("--seed", type=_SEED, metavar="S", help="experiment seed of the simulation (default: "
                    "simulation.seed)")
    rn.add_argument("--strategy", choices=("lexicographic", "mean_variance", "constrained"),
                    help="selection strategy (default: assessment.strategy)")
    rn.add_argument("--adaptive", action=argparse.BooleanOptionalAction, default=None,
                    help="allocate more runs to the two leading plans until the choice is separated or "
                    "assessment.budget_runs is spent (default: assessment.adaptive)")
    rn.add_argument("--force", action="store_true", help="run every stage, even those whose inputs have not changed")
    rn.add_argument("--quiet", "-q", action="store_true", help="no progress display")
    rn.add_argument("--json", action="store_true", help="print the result as one JSON object")

    rp = command("report", "riskplan report out/tank_field/riskplan.db --out report",
                 help="the report of an experiment: figures and the risk metric table as one HTML page")
    rp.add_argument("db", metavar="DB", help="the experiment store (riskplan.db from 'riskplan run')")
    rp.add_argument("--html", metavar="FILE", help="write the page to FILE (default: DIR/report.html)")
    rp.add_argument("--out", metavar="DIR", help="folder for report.html and the figures' PNG files (default: "
                    "report/ beside DB; without --out, --html writes the page only)")
    rp.add_argument("--experiment", type=_integer(1, 2**63 - 1), metavar="ID",
                    help="the experiment's id in the store (default: the latest)")
    rp.add_argument("--json", action="store_true", help="print where the files went and the report's notes as JSON")

    b = command("bench", "riskplan bench --quick --no-corpus", help="the benchmark suite (see benchmarks/README.md)")
    b.add_argument("--quick", action="store_true", help="fewer repeats and smaller models")
    b.add_argument("--data", metavar="DIR", help="the data folder (default: the repository's data/)")
    b.add_argument("--json", action="store_true", help="print the figures as one JSON object")
    b.add_argument("--no-corpus", action="store_true", help="skip the IPPC corpus pass")
    _add_quiet(b)
    return ap


# --- output helpers ------------------------------------------------------------------------------


def _fmt(x: Optional[float]) -> str:
    if x is None:
        return "-"
    if math.isinf(x):
        return "inf"
    return f"{x:.6g}"


def _print_json(obj) -> None:
    sys.stdout.write(json_dumps(obj) + "\n")


def _stderr_progress(message: str) -> None:
    print(f"riskplan: {message}", file=sys.stderr, flush=True)


def _silent(message: str) -> None:
    """The progress callback of --quiet: still called, so that Ctrl-C stops the work at its next report;
    the notes and warnings that come through it are still printed."""
    if message.startswith(("note:", "warning:")):
        _stderr_progress(message)


def _progress(a) -> Callable[[str], None]:
    return _silent if a.quiet else _stderr_progress


def _unit_line(cost_unit_s: Optional[float]) -> str:
    if cost_unit_s is None:
        return "costs in cost units of the model (its files do not state a unit)"
    return f"costs in {cost_unit_label(cost_unit_s)} (cost_unit_s = {cost_unit_s:g}, stated by the model's files)"


def _search_progress_printer(time_limit_s: float, quiet: bool = False):
    """Progress lines on stderr; the first one of a search without a budget says how to bound it."""
    if quiet:
        return _silent
    first = [time_limit_s <= 0]

    def report(message: str) -> None:
        _stderr_progress(message)
        if first[0]:
            first[0] = False
            _stderr_progress("(no time limit: --time-limit-s S returns the best policy found within S seconds; "
                             "Ctrl-C aborts)")
    return report


def _grounding_budget(a) -> float:
    """--time-limit-s also bounds grounding (as the Planner does with a search budget), except for
    --method explicit, whose solve the budget stops with its sound bracket instead."""
    return 0.0 if a.method == "explicit" else a.time_limit_s


def _memory_budget(a) -> int:
    """--memory-limit-gib in bytes (GroundOptions.memory_limit_bytes)."""
    return int(round(a.memory_limit_gib * 2**30))


def _load(a, **kw):
    return load(a.files, costs=a.costs, state_limit=a.state_limit, memory_limit_bytes=_memory_budget(a),
                max_ground_actions=a.max_ground_actions, max_file_bytes=a.max_file_bytes, **kw)


# --- subcommands ---------------------------------------------------------------------------------


def _check_dead_ends(a, usage: Callable[[str], None]) -> None:
    if a.dead_ends == "maxprob" and a.method == "search":
        usage("argument --dead-ends: maxprob needs the goal probability of every state, which heuristic search does "
              "not compute: use --method explicit or auto, or --dead-ends penalty")


def _cmd_solve(a, usage: Callable[[str], None]) -> int:
    _check_dead_ends(a, usage)
    t0 = time.perf_counter()
    problem = _load(a, progress=_progress(a), time_limit_s=_grounding_budget(a))
    # --time-limit-s covers reading and grounding too: the search gets what is left of it.
    spent = time.perf_counter() - t0 if _grounding_budget(a) > 0 else 0.0
    r = solve(problem, a.gamma, time_spent_s=spent, dead_ends=a.dead_ends, dead_end_penalty=a.dead_end_penalty,
              method=a.method, epsilon=a.epsilon, time_limit_s=a.time_limit_s, anytime=not a.no_anytime,
              expansion_limit=a.expansion_limit, rollouts=a.rollouts, rollout_horizon=a.rollout_horizon, seed=a.seed,
              incumbent_time_limit_s=a.incumbent_time_limit_s, replan_likely_ratio=a.replan_likely_ratio,
              progress=_search_progress_printer(a.time_limit_s, a.quiet))
    # A policy that never reaches the goal is no plan: infeasible (exit 3), saying why.
    unreached = goal_not_reached(r.goal_probability, a.dead_ends, a.dead_end_penalty) if r.feasible else None
    if unreached:
        unreached = _cli_message(unreached, "solve")
    if a.json:
        d = r.to_dict()
        d["message"] = _cli_message(d["message"], "solve")  # worded as on stderr: options, not fields
        d["warnings"] = problem.warnings
        if unreached:
            d["feasible"], d["message"] = False, unreached
        _print_json(d)
    else:
        for w in problem.warnings:
            print(_short(w), file=sys.stderr)
        _print_solution(problem, r, unreached)
    if unreached:
        print(f"riskplan: infeasible: {_short(unreached)}", file=sys.stderr)
        return EXIT_INFEASIBLE
    return EXIT_OK if r.feasible else EXIT_INFEASIBLE


def _print_solution(problem, r, unreached: Optional[str] = None) -> None:
    u = cost_unit_label(r.cost_unit_s)
    print(f"problem {problem.problem_name} (domain {problem.domain_name}), gamma = {r.gamma:g}, "
          f"{r.method} model: {r.states} states, {r.actions} actions, {r.transitions} transitions")
    if not r.feasible:
        print(f"infeasible: {_cli_message(r.message, 'solve')}")
        if r.min_feasible_gamma is not None:
            print(f"smallest feasible gamma found: {r.min_feasible_gamma:.6g}")
    else:
        print(_unit_line(r.cost_unit_s))
        print(f"status                {'infeasible: the goal is not reached' if unreached else _status_line(r)}")
        exact = "" if r.certified else "   (exact, of the returned policy)"
        if r.expected_cost is not None:
            print(f"goal probability      {_fmt(r.goal_probability)}{exact}")
            print(f"expected cost         {_fmt(r.expected_cost)} {u}   (optimum in [{_fmt(r.lower_bound)}, "
                  f"{_fmt(r.upper_bound)}])")
            print(f"cost variance         {_fmt(r.cost_variance)} ({u})^2")
            print(f"certainty equivalent  {_fmt(r.certainty_equivalent)} {u}")
        else:
            print(f"optimum               >= {_fmt(r.lower_bound)} {u} (certified); the policy's figures are not "
                  "certified")
        e = r.estimate
        if e is not None:
            ci = lambda t: f"[{_fmt(t[0])}, {_fmt(t[1])}]"  # noqa: E731
            print(f"estimated by {e.runs} runs (horizon {e.horizon}, seed {e.seed}, "
                  f"{e.confidence:.0%} intervals; {e.truncated_runs} truncated):")
            print(f"  goal probability      {_fmt(e.goal_probability)} {ci(e.goal_probability_ci)}")
            print(f"  expected cost         {_fmt(e.expected_cost)} {ci(e.expected_cost_ci)} {u}")
            if r.gamma < 1.0:
                print(f"  certainty equivalent  {_fmt(e.certainty_equivalent)} {ci(e.certainty_equivalent_ci)} {u}")
        print(f"plan ({len(r.plan)} actions):")
        for i, act in enumerate(r.plan, 1):
            print(f"  {i:3d}. {act}")
    t = r.timings
    print(f"time: parse {t['parse_s'] * 1e3:.3f} ms, ground {t['ground_s'] * 1e3:.3f} ms, "
          f"solve {t['solve_s'] * 1e3:.3f} ms")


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


def _cmd_sweep(a, usage: Callable[[str], None]) -> int:
    from riskplan import artifacts

    _check_dead_ends(a, usage)
    if a.gammas is not None and a.samples is not None:
        usage("give --gammas or --samples, not both")
    if a.gammas is None and not a.gamma_range[0] < a.gamma_range[1]:
        usage(f"argument --gamma-range: expected LO < HI, got {a.gamma_range[0]:g} {a.gamma_range[1]:g}")
    if a.gammas is None and a.samples is None:  # the paper's sweep; said on stderr, since nothing asked for it
        a.samples = PAPER_SAMPLES
        lo, hi = a.gamma_range
        print(f"riskplan: note: neither --gammas nor --samples given: sampling {PAPER_SAMPLES} gammas in "
              f"[{_show(lo)}, {_show(hi)}) with --gamma-seed {a.gamma_seed}, as in the paper", file=sys.stderr)
    problem = _load(a, progress=_progress(a), time_limit_s=_grounding_budget(a))
    r = sweep(problem, a.gammas, samples=a.samples, gamma_range=tuple(a.gamma_range), seed=a.gamma_seed,
              dead_ends=a.dead_ends, dead_end_penalty=a.dead_end_penalty, method=a.method, epsilon=a.epsilon,
              time_limit_s=a.time_limit_s, progress=_progress(a))
    if a.plot:
        from riskplan.plots import plot_sweep

        plot_sweep(r, a.plot, title=f"{problem.problem_name}: {len(r.candidates)} candidate plans over "
                                    f"{len(r.gammas)} gammas", cost_unit=cost_unit_label(r.cost_unit_s))
    folder = os.path.dirname(os.path.abspath(a.out)) if a.out else os.getcwd()
    doc = artifacts.candidates_file(problem, r, folder, plot=a.plot)
    if a.out:
        artifacts.write(a.out, doc)
    # Candidates that never reach the goal are no plans: each is warned about, and a sweep with no
    # other candidate is infeasible (exit 3), as solve of such a gamma is.
    unreached = [c for c in r.candidates if goal_not_reached(c.goal_probability, a.dead_ends, a.dead_end_penalty)]
    for c in unreached:
        why = _cli_message(goal_not_reached(c.goal_probability, a.dead_ends, a.dead_end_penalty), "sweep")
        print(f"riskplan: warning: candidate {c.id} (gamma {min(c.gammas):.4g}-{max(c.gammas):.4g}): {why}",
              file=sys.stderr)
    code = EXIT_OK if len(r.candidates) > len(unreached) else EXIT_INFEASIBLE
    if unreached and code == EXIT_INFEASIBLE:
        print(f"riskplan: infeasible: no candidate plan reaches the goal ({len(unreached)} candidates, each with goal "
              "probability 0)", file=sys.stderr)
    if a.json:
        _print_json(doc.document())
        return code
    for w in problem.warnings:
        print(_short(w), file=sys.stderr)
    u = cost_unit_label(r.cost_unit_s)
    print(f"problem {problem.problem_name}: {len(r.gammas)} gamma values in "
          f"[{min(r.gammas):.4g}, {max(r.gammas):.4g}] -> {len(r.candidates)} distinct candidate plans")
    print(_unit_line(r.cost_unit_s))
    short = u if len(u) <= 8 else "cost"
    e_head, v_head = f"E[cost] ({short})", f"Var ({short}^2)"
    header = f"{'id':<4} {'gammas':>5} {'gamma range':>15} {e_head:>14} {v_head:>15} {'P(goal)':>8} {'len':>4}  plan"
    print(header)
    print("-" * len(header))
    for c in r.candidates:
        rng = f"{min(c.gammas):.3f}-{max(c.gammas):.3f}"
        print(f"{c.id:<4} {len(c.gammas):>5} {rng:>15} {_fmt(c.expected_cost):>14} {_fmt(c.cost_variance):>15} "
              f"{_fmt(c.goal_probability):>8} {len(c.plan):>4}  {c.schema}")
    if r.infeasible_gammas:
        print(f"{len(r.infeasible_gammas)} gamma values had no policy of finite utility "
              f"(largest: {max(r.infeasible_gammas):.4g})")
    t = r.timings
    print(f"time: parse {t['parse_s'] * 1e3:.3f} ms, ground {t['ground_s'] * 1e3:.3f} ms, "
          f"solve (all gamma) {t['solve_s'] * 1e3:.3f} ms")
    if a.out:
        print(f"candidates: {a.out}")
    if a.plot:
        print(f"figure: {a.plot}")
    return code


def _cmd_ground(a) -> int:
    t0 = time.perf_counter()
    problem = load(a.files, costs=a.costs, state_limit=a.state_limit, relevance_analysis=not a.no_relevance_analysis,
                   memory_limit_bytes=_memory_budget(a), max_ground_actions=a.max_ground_actions,
                   max_file_bytes=a.max_file_bytes, time_limit_s=a.time_limit_s,
                   progress=_silent)  # no progress lines, but Ctrl-C and SIGTERM stop grounding at its reports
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
            print(_short(w), file=sys.stderr)
        if m is None:
            print(f"reachable state space exceeds {a.state_limit} states (implicit model only)")
        else:
            print(f"{m.num_states} states, {m.num_choices} actions, {m.num_transitions} transitions")
        print(f"atoms {s.relevant_atoms}/{s.atoms} relevant, ground actions {s.relevant_actions}/{s.ground_actions} relevant")
        if a.drn:
            print(f"wrote {a.drn}")
    return EXIT_OK


def _cmd_map(a, usage: Callable[[str], None]) -> int:
    from riskplan import artifacts, model

    if os.path.splitext(a.out)[1].lower() not in (".bt", ".ot"):
        usage(f"argument --out: expected a .bt or .ot file, got {a.out!r}")
    occupancy, stats = model.build_map(a.scenario, a.sonar_seed, progress=_progress(a), quality=not a.no_quality)
    doc = model.save_map(occupancy, stats, a.out)
    if a.json:
        _print_json(doc.document())
        return EXIT_OK
    t = doc.timings
    print(f"map {a.out} (and {artifacts.map_json_path(a.out)}): resolution {doc.resolution_m:g} m, "
          f"{doc.survey.pings} pings, {doc.survey.rays} rays")
    print(f"voxels: {doc.voxels.occupied} occupied, {doc.voxels.free} free (leaves)")
    if doc.quality.precision is not None:
        print(f"quality: precision {_fmt(doc.quality.precision)}, recall {_fmt(doc.quality.recall)}")
    print(f"time: survey {t.survey_s:.3f} s, insert {t.insert_s:.3f} s, quality {t.quality_s:.3f} s, "
          f"save {t.save_s:.3f} s, total {t.total_s:.3f} s")
    return EXIT_OK


def _cmd_model(a, usage: Callable[[str], None]) -> int:
    from riskplan import model

    if a.sonar_seed is not None and a.map is not None:
        usage("argument --sonar-seed: only without --map (the seed of a map is in its map.json)")
    out = model.build_model(a.scenario, a.map, a.out_dir, seed=a.sonar_seed, progress=_progress(a),
                            edge_probabilities=a.edge_probabilities)
    for w in out["warnings"]:
        print(f"riskplan: warning: {_short(w)}", file=sys.stderr)
    if a.json:
        _print_json(out)
        return EXIT_OK
    t = out["timings"]
    path = lambda k: os.path.join(a.out_dir, out[k])  # noqa: E731
    print(f"roadmap {path('roadmap')}: {out['waypoints']} waypoints ({out['critical_waypoints']} critical, "
          f"{out['automatic_critical_waypoints']} of them found in the map), {out['edges']} edges")
    print(f"model {path('domain')} + {path('problem')}: {out['actions']} actions, costs in "
          f"{cost_unit_label(out['options']['cost_unit_s'])} (cost_unit_s = {out['options']['cost_unit_s']:g})")
    print(f"time: map {t['map_s']:.3f} s, roadmap {t['roadmap_s']:.3f} s, model {t['model_s']:.3f} s, "
          f"total {t['total_s']:.3f} s")
    return EXIT_OK


def _cmd_refine(a) -> int:
    from riskplan import model, refine

    out = refine.refine(a.scenario, a.model_dir, a.out_dir, map=a.map, candidates=a.candidates,
                        progress=_progress(a))
    # No plan refined: the mission has no trajectory on this map (each plan's reason says why).
    code = EXIT_OK if any(p["ok"] for p in out["plans"]) else EXIT_INFEASIBLE
    if not out["plans"]:  # nothing to refine: the sweep found no feasible gamma
        cands = os.path.normpath(os.path.join(a.out_dir, out["candidates"]))
        print(f"riskplan: error: {cands}: no candidate plan to refine (the sweep found no feasible gamma); "
              f"{os.path.join(a.out_dir, 'refine.json')} lists none", file=sys.stderr)
    if a.json:
        _print_json(out)
        return code
    header = (f"{'id':<4} {'ok':<3} {'length m':>9} {'duration s':>10} {'min clr m':>9} {'refine ms':>9}  "
              "trajectory / reason")
    print(header)
    print("-" * len(header))
    for p in out["plans"]:
        if p["ok"]:
            print(f"{p['id']:<4} {'yes':<3} {p['low_level_length_m']:>9.2f} {p['duration_s']:>10.1f} "
                  f"{_fmt(p['min_clearance_m']):>9} {p['refine_s'] * 1e3:>9.1f}  {os.path.join(a.out_dir, p['trajectory'])}")
        else:
            print(f"{p['id']:<4} {'no':<3} {'-':>9} {'-':>10} {'-':>9} {p['refine_s'] * 1e3:>9.1f}  {p['reason']}")
    t = out["timings"]
    print(f"time: map {t['map_s']:.3f} s, model {t['model_s']:.3f} s, sweep {t['sweep_s']:.3f} s, "
          f"refiner setup {t['setup_s']:.3f} s, refine (all plans) {t['refine_s']:.3f} s, total {t['total_s']:.3f} s")
    print(f"summary: {os.path.join(a.out_dir, 'refine.json')} "
          f"(candidates {os.path.normpath(os.path.join(a.out_dir, out['candidates']))})")
    return code


class _RunProgress:
    """The C++ progress callback (done, total): a line on stderr about once a second once the work
    has taken a second (short work prints none). Ctrl-C raises KeyboardInterrupt in it, which stops
    the runs."""

    def __init__(self, what: str, quiet: bool = False):
        self.what = what
        self.quiet = quiet
        self.start = time.monotonic()
        self.last = self.start

    def __call__(self, done: int, total: int) -> None:
        now = time.monotonic()
        if now - self.last >= 1.0 and not self.quiet:
            self.last = now
            _stderr_progress(f"{self.what}: {done}/{total} runs, {now - self.start:.0f} s")


def _cmd_simulate(a, usage: Callable[[str], None]) -> int:
    from riskplan import scenario as _scenario
    from riskplan import simulate as _simulate

    if a.history_out and not a.history_runs:
        usage("argument --history-out: give the runs to keep with --history-runs I...")
    s = _scenario.load(a.scenario)
    runs = s.simulation.runs if a.runs is None else a.runs
    keep = list(a.history_runs or [])
    if a.plot and not keep:
        keep = list(range(min(5, runs)))
    for h in keep:
        if h >= runs:
            usage(f"argument --history-runs: expected run indices in [0, {runs - 1}], got {h}")
    r = _simulate.simulate(s, a.trajectory, runs=runs, seed=a.seed, workers=a.workers, history_runs=keep,
                           progress=_RunProgress(f"simulate {os.path.basename(a.trajectory)}", a.quiet))
    for n in r.notes:
        print(f"riskplan: note: {_short(n)}", file=sys.stderr)
    # Every file is made in memory first, then written atomically: an error or Ctrl-C leaves none half-written.
    if a.plot:
        from riskplan.plots import plot_runs

        plot_runs(r, _core.motion.Trajectory.load(a.trajectory), a.plot, scenario=s)
    if a.history_out:
        _simulate.write_histories(a.history_out, r)
    if a.out:
        _simulate.write_runs_csv(a.out, r)
    if a.json:
        d = r.to_dict()
        d.update(out=a.out, history_out=a.history_out, plot=a.plot)
        _print_json(d)
        return EXIT_OK
    _print_simulation(r)
    for label, path in (("runs", a.out), ("histories", a.history_out), ("figure", a.plot)):
        if path:
            print(f"{label}: {path}")
    return EXIT_OK


def _print_simulation(r) -> None:
    from riskplan.metrics import wilson_interval

    print(f"trajectory {r.plan_id} ({r.trajectory}): nominal {r.duration_s:.1f} s, {r.length_m:.1f} m; "
          f"{r.runs} runs, seed {r.seed}, {r.workers or 'all'} workers, "
          f"{len(r.fixes)} position fixes (at inspections)")
    c = r.outcome_counts()
    k = int(r.collided.sum())
    lo, hi = wilson_interval(k, r.runs)
    print(f"outcomes: {c['completed']} completed, {c['timeout']} timeout, {c['collision']} collision, "
          f"{c['diverged']} diverged; collided {k}/{r.runs} = {k / r.runs:.3g} (95% Wilson [{lo:.3g}, {hi:.3g}])")
    header = f"{'per run':<22} {'mean':>10} {'std':>10} {'min':>10} {'max':>10}"
    print(header)
    print("-" * len(header))
    for name, st in r.to_dict()["summary"].items():
        print(f"{name:<22} {_fmt(st['mean']):>10} {_fmt(st['std']):>10} {_fmt(st['min']):>10} {_fmt(st['max']):>10}")
    contacts = [i for i in r.incidents if i["kind"] == "contact"]
    near = [i for i in r.incidents if i["kind"] == "near_miss"]
    line = f"incidents: {len(contacts)} contacts, {len(near)} near misses"
    if contacts:
        f = contacts[0]
        line += f" (first contact: run {f['run']} at t = {f['t_s']:.1f} s with {f['object']})"
    print(line)
    print(f"simulated {r.simulated_s:.0f} s in {r.wall_s:.3f} s: real-time factor {r.real_time_factor:.0f}x")


def _cmd_calibrate(a) -> int:
    from riskplan import calibrate as _calibrate

    doc = _calibrate.calibrate(a.scenario, a.model_dir, runs=a.runs, seed=a.seed, workers=a.workers,
                               confidence=a.confidence, progress=_progress(a),
                               run_progress=_RunProgress("calibrate", a.quiet),
                               folder=os.path.dirname(os.path.abspath(a.out)) if a.out else None)
    if a.plot:
        from riskplan.plots import plot_reliability

        plot_reliability(doc, a.plot)
    if a.out:
        _calibrate.write(a.out, doc)
    if a.json:
        _print_json(doc.document())
        return EXIT_OK
    _calibrate.print_table(doc)
    for label, path in (("edge probabilities", a.out), ("figure", a.plot)):
        if path:
            print(f"{label}: {path}")
    return EXIT_OK


def _cmd_report(a) -> int:
    from riskplan import report

    data = report.load(a.db, a.experiment)
    out = a.out
    if out is None and a.html is None:
        out = os.path.join(os.path.dirname(os.path.abspath(a.db)), "report")
    w = report.write_report(data, out, a.html)
    if a.json:
        _print_json({"db": a.db, "experiment": data.experiment.id, "html": w.html, "figures": w.figures,
                     "notes": w.notes})
        return EXIT_OK
    for n in w.notes:
        print(f"riskplan: note: {_short(n)}", file=sys.stderr)
    print(f"report of experiment {data.experiment.id} ({data.experiment.name}, {len(data.plans)} plans): {w.html}")
    if w.figures:
        print(f"figures: {len(w.figures)} PNG files in {os.path.dirname(w.figures[0])}")
    return EXIT_OK


def _cmd_bench(a) -> int:
    from riskplan import bench

    argv = ((["--quick"] if a.quick else []) + (["--data", a.data] if a.data else []) + (["--json"] if a.json else [])
            + (["--no-corpus"] if a.no_corpus else []) + (["--quiet"] if a.quiet else []))
    return bench.main(argv)


def _cmd_run(a, usage: Callable[[str], None]) -> int:
    from riskplan.pipeline import run as _run
    from riskplan.pipeline.progress import StageProgress

    if a.scheduler and a.executor != "dask":
        usage("argument --scheduler: only with --executor dask")
    options = _run.RunOptions(runs=a.runs, workers=a.workers, executor=a.executor, scheduler=a.scheduler, db=a.db,
                              out=a.out, seed=a.seed, strategy=a.strategy, adaptive=a.adaptive, force=a.force)
    with StageProgress(sys.stderr, quiet=a.quiet or a.json) as progress:
        result = _run.run(a.scenario, options, progress)
    if a.json:
        _print_json(_run.result_dict(result))
        return EXIT_OK
    for n in result.notes:
        print(f"riskplan: note: {_short(n)}", file=sys.stderr)
    print(_run.table(result))
    times = ", ".join(f"{k} {'skipped' if v['skipped'] else format(v['seconds'], '.1f') + ' s'}"
                      for k, v in result.stages.items())
    print(f"stages: {times}")
    print(f"artifacts: {result.out_dir}  store: {result.db}  report: {result.report}")
    if result.selected_dir:
        print(f"selected plan for the executor: {result.selected_dir}")
    return EXIT_OK


# --- main ----------------------------------------------------------------------------------------


def _quiet_stdout() -> None:
    """After a broken pipe: point stdout at /dev/null, so that the interpreter's final flush of what
    is still buffered does not fail again."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):  # stdout is not a file (a test's capture): nothing to flush there
        pass
    finally:
        os.close(devnull)


def main(argv: Optional[List[str]] = None) -> int:
    argv = sys.argv[1:] if argv is None else [str(x) for x in argv]
    ap = _parser()
    moved = _renamed(argv, ap.commands)
    if moved:
        (moved[0] or ap).error(moved[1])
    args = ap.parse_args(argv)
    sub = ap.commands[args.command]
    commands = {"solve": lambda a: _cmd_solve(a, sub.error), "ground": _cmd_ground, "bench": _cmd_bench,
                "refine": _cmd_refine,
                "sweep": lambda a: _cmd_sweep(a, sub.error), "map": lambda a: _cmd_map(a, sub.error),
                "model": lambda a: _cmd_model(a, sub.error), "simulate": lambda a: _cmd_simulate(a, sub.error),
                "calibrate": _cmd_calibrate, "run": lambda a: _cmd_run(a, sub.error), "report": _cmd_report}
    from riskplan.model import SurveyBudgetExceeded
    from riskplan.pipeline import NoPlanError

    budget = (_core.ppddl.GroundingBudgetExceeded, _core.mdp.SearchBudgetExceeded, _core.mdp.StateLimitExceeded,
              SurveyBudgetExceeded)

    def error(e: BaseException, code: int) -> int:
        print(f"riskplan: error: {_cli_message(str(e), args.command)}", file=sys.stderr)
        return code

    previous = _install_sigterm()
    try:
        code = commands[args.command](args)
        sys.stdout.flush()  # here, so that a closed pipe is met inside the handlers below
        return code
    except BrokenPipeError:  # riskplan ... | head: the reader has what it wanted
        _quiet_stdout()
        return EXIT_BROKEN_PIPE
    except Terminated:  # SIGTERM: as Ctrl-C, with its own code
        print("riskplan: terminated", file=sys.stderr)
        return EXIT_TERMINATED
    except KeyboardInterrupt:  # Ctrl-C; a running search stops at its next progress report
        print("riskplan: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except budget as e:
        return error(e, EXIT_BUDGET)
    except NoPlanError as e:  # riskplan run: no plan could be refined
        return error(e, EXIT_INFEASIBLE)
    except _core.mapping.RoadmapError as e:  # a target or waypoint blocked or out of reach: no mission on this map
        return error(e, EXIT_INFEASIBLE)
    except _core.ppddl.ParseError as e:
        print(_short(_cli_message(str(e), args.command)), file=sys.stderr)
        return EXIT_BAD_INPUT
    except (ValueError, OSError) as e:
        return error(e, EXIT_BAD_INPUT)
    except RuntimeError as e:  # e.g. plotting without matplotlib
        return error(e, EXIT_INTERNAL)
    except Exception as e:  # a bug: still one line, naming what failed
        print(f"riskplan: internal error: {type(e).__name__}: {_short(str(e))}", file=sys.stderr)
        return EXIT_INTERNAL
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _install_sigterm():
    """SIGTERM raises :class:`Terminated` while a command runs (the main thread only; elsewhere, as
    in a test calling main() from a thread, SIGTERM keeps its handler). Returns the old handler."""
    if threading.current_thread() is not threading.main_thread():
        return None
    return signal.signal(signal.SIGTERM, _on_sigterm)


if __name__ == "__main__":
    raise SystemExit(main())
