"""The riskplan command: JSON contract of DESIGN §5 (strict JSON, costs with their unit), human
output, exit codes (docs/cli.md), option ranges and errors in one line."""

import argparse
import json
import pathlib
import shlex
import subprocess
import sys

import pytest

from riskplan import cli


def strict(text):
    """json.loads that refuses NaN and Infinity (RFC 8259)."""
    def refuse(name):
        raise ValueError(f"{name} is not JSON")
    return json.loads(text, parse_constant=refuse)


def run(*args, check=True):
    p = subprocess.run([sys.executable, "-m", "riskplan", *map(str, args)], capture_output=True, text=True, timeout=120)
    if check and p.returncode != 0:
        raise AssertionError(f"exit {p.returncode}: {p.stderr}")
    return p


def test_solve_json_fields(tank_field):
    d = strict(run("solve", *tank_field, "--gamma", "0.8", "--json").stdout)
    for key in ("states", "actions", "transitions", "gamma", "goal_probability", "expected_cost",
                "cost_variance", "certainty_equivalent", "plan", "timings", "feasible", "cost_unit_s"):
        assert key in d, key
    # The shipped example is not a riskplan model: its files state no cost unit.
    assert d["cost_unit_s"] is None
    assert set(d["timings"]) >= {"parse_s", "ground_s", "solve_s"}
    assert d["gamma"] == 0.8 and d["feasible"] is True
    assert isinstance(d["plan"], list) and all(isinstance(a, str) for a in d["plan"])
    assert d["certainty_equivalent"] >= d["expected_cost"]


def test_sweep_json_fields(tank_field):
    d = strict(run("sweep", *tank_field, "--samples", "30", "--gamma-seed", "3", "--json").stdout)
    assert (d["format"], d["version"]) == ("riskplan.candidates", 2)
    assert len(d["candidates"]) >= 2
    for c in d["candidates"]:
        assert set(c) == {"id", "gammas", "actions", "schema", "expected_cost", "cost_variance", "goal_probability",
                          "certainty_equivalents", "policy_states", "predicted"}
        assert sum(c["predicted"]["probabilities"]) == pytest.approx(c["goal_probability"], abs=1e-8)
        assert c["schema"] == " -> ".join(c["actions"]) and len(c["certainty_equivalents"]) == len(c["gammas"])
    assert "timings" in d and d["cost_unit_s"] is None and d["model"] is None
    assert d["settings"]["samples"] == 30 and d["settings"]["seed"] == 3 and d["settings"]["gammas"] is None
    d2 = strict(run("sweep", *tank_field, "--gammas", "1", "0.5", "--json").stdout)
    assert sorted(g for c in d2["candidates"] for g in c["gammas"]) == [0.5, 1.0]
    assert d2["settings"]["gammas"] == [1.0, 0.5] and d2["settings"]["samples"] is None


def test_sweep_human_table(tank_field):
    out = run("sweep", *tank_field, "--samples", "100", "--gamma-seed", "1").stdout
    assert "distinct candidate plans" in out and "P1" in out and "P3" in out


def test_infeasible_gamma_exit_code(tank_field):
    p = run("solve", *tank_field, "--gamma", "0.1", "--json", check=False)
    assert p.returncode == cli.EXIT_INFEASIBLE == 3
    d = strict(p.stdout)
    assert d["feasible"] is False and d["min_feasible_gamma"] == pytest.approx(10 ** (-2 / 3), abs=1e-5)


def test_ground_exports_drn(tank_field, tmp_path):
    out = tmp_path / "m.drn"
    d = strict(run("ground", *tank_field, "--drn", out, "--json").stdout)
    text = out.read_text()
    assert "@type: MDP" in text and "@model" in text
    assert f"@nr_states\n{d['states']}" in text


@pytest.mark.parametrize("args, fragment", [
    (("solve", "missing.pddl"), "missing.pddl"),
    (("sweep", "{d}", "{p}", "--gammas", "0.5", "--samples", "3"), "--gammas"),
    (("solve", "{d}", "{p}", "--gamma", "1.5"), "gamma"),
    (("solve", "{d}", "{d}"), "second domain"),
])
def test_bad_input_gives_one_line_on_stderr(tank_field, args, fragment):
    args = [a.format(d=tank_field[0], p=tank_field[1]) for a in args]
    p = run(*args, check=False)
    assert p.returncode in (cli.EXIT_USAGE, cli.EXIT_BAD_INPUT)
    lines = [l for l in p.stderr.splitlines() if l.strip()]
    assert len(lines) == 1, p.stderr
    assert fragment in lines[0]


def test_time_limit_stops_a_hopeless_search_with_its_incumbent(data_dir):
    # Since anytime solves: the incumbent with its certified lower bound and its estimates.
    bw = data_dir / "ippc" / "ippc2006-blocksworld"
    p = run("solve", bw / "domain.pddl", bw / "p07.pddl", "--time-limit-s", "0.2", "--incumbent-time-limit-s", "0.1",
            "--rollouts", "20", "--json")
    d = strict(p.stdout)
    # Which of these depends on the machine's speed (how many runs fit in the incumbent budget).
    assert d["status"] in ("bounded", "estimated", "unevaluated") and d["certified"] is False
    assert d["stopped_by"] == "time_limit" and "time limit of 0.2 s" in d["message"]
    assert d["lower_bound"] > 0 and d["plan"]
    if d["status"] == "estimated":
        assert d["estimate"]["runs"] >= 1 and d["expected_cost"] is None
    human = run("solve", bw / "domain.pddl", bw / "p07.pddl", "--expansion-limit", "20", "--rollouts", "20").stdout
    assert "stopped by its expansion limit" in human and "estimated by 20 runs" in human


def test_time_limit_also_bounds_grounding(data_dir):
    # rectangle-tireworld p15 grounds 13M ghostTeleport actions (37 s, 11.6 GB without a budget); with
    # the budget the error names grounding, not the search that would follow it.
    rt = data_dir / "ippc" / "ippc2008-rectangle-tireworld"
    files = [rt / "domain.pddl", rt / "p15-x60-y60-h15-v25-u1500-s15.pddl"]
    for cmd in (["solve", *files], ["sweep", *files, "--gammas", "1"]):
        p = run(*cmd, "--time-limit-s", "0.5", check=False)
        assert p.returncode == cli.EXIT_BUDGET
        err = [line for line in p.stderr.splitlines() if "warning" not in line]
        assert len(err) == 1 and "grounding problem 'rect-60-60-15-25-15'" in err[0], p.stderr
        assert "time limit of 0.5 s" in err[0]


def test_no_anytime_stops_a_hopeless_search_with_its_lower_bound(data_dir):
    bw = data_dir / "ippc" / "ippc2006-blocksworld"
    p = run("solve", bw / "domain.pddl", bw / "p07.pddl", "--time-limit-s", "0.3", "--no-anytime", check=False)
    assert p.returncode == cli.EXIT_BUDGET
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "time limit of 0.3 s" in lines[0] and "at least" in lines[0]


def test_solve_json_of_a_certified_solve_has_the_status_fields(tank_field):
    d = strict(run("solve", *tank_field, "--json").stdout)
    assert d["status"] == "solved" and d["certified"] is True and d["stopped_by"] is None
    assert d["estimate"] is None


def test_ctrl_c_stops_a_long_search_cleanly(data_dir):
    # zenotravel p06 searches for minutes; SIGINT after the first progress line (about 1 s in)
    # must end the command at the next report with exit 130 and one line, no traceback.
    import signal

    d = data_dir / "ippc" / "ippc2006-zenotravel"
    # A shell that starts the suite in the background leaves SIGINT ignored, and the child would
    # inherit that: give it the default disposition, as a terminal does.
    p = subprocess.Popen([sys.executable, "-m", "riskplan", "solve", str(d / "domain.pddl"), str(d / "p06.pddl")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        first = p.stderr.readline()
        assert first.startswith("riskplan: search: ") and "states expanded" in first, first
        hint = p.stderr.readline()  # without --time-limit-s the first report says how to bound the search
        assert "--time-limit-s" in hint and "Ctrl-C" in hint, hint
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == cli.EXIT_INTERRUPTED == 130, err
    assert "Traceback" not in err and err.strip().splitlines()[-1] == "riskplan: interrupted", err


def test_a_failed_drn_export_keeps_the_old_file(tank_field, tmp_path, monkeypatch):
    import os

    import riskplan

    out = tmp_path / "m.drn"
    out.write_text("the user's earlier export\n")
    problem = riskplan.load(tank_field)

    def fail(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(OSError, match="disk full"):
        problem.write_drn(out)
    assert out.read_text() == "the user's earlier export\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.drn"]  # no temporary left behind
    monkeypatch.undo()
    problem.write_drn(out)
    assert out.read_text().startswith("// riskplan explicit MDP")


def test_likely_ratio_sets_the_replanners_determinization(data_dir):
    # ippc2008 boxworld p04 stopped after 100 expansions: the runs follow determinization
    # replanning. On all outcomes its plans drive trucks to the wrong city on purpose (a 1-in-15
    # outcome); with the likely outcomes first (the default) a run costs about 38, ten times less.
    p04 = data_dir / "ippc" / "ippc2008-boxworld" / "p04-b10-c10-dc0-fc0-dr0-gr1.pddl"
    est = {}
    for ratio in ("0.5", "0"):
        d = strict(run("solve", p04, "--expansion-limit", "100", "--rollouts", "200", "--replan-likely-ratio", ratio,
                       "--json").stdout)
        assert d["status"] == "estimated" and d["estimate"]["policy"] == "replan"
        est[ratio] = d["estimate"]
    assert est["0.5"]["goal_probability"] == 1.0
    assert est["0"]["expected_cost"] > 5 * est["0.5"]["expected_cost"]
    bad = run("solve", p04, "--replan-likely-ratio", "2", check=False)
    assert bad.returncode == cli.EXIT_USAGE
    assert bad.stderr.strip() == ("riskplan solve: error: argument --replan-likely-ratio: expected a number in [0, 1], "
                                  "got 2 (see 'riskplan solve --help')")


def test_memory_limit_bounds_grounding(data_dir):
    # rectangle-tireworld p13 grounds 817k actions (about 160 MB estimated): 4 MiB stops it with
    # one line naming the problem and the limit; 0.5 GiB does not; a negative limit is refused.
    rt = data_dir / "ippc" / "ippc2008-rectangle-tireworld"
    files = [rt / "domain.pddl", rt / "p13-x30-y30-h8-v8-u100-s13.pddl"]
    for cmd in (["solve", *files], ["ground", *files]):
        p = run(*cmd, "--memory-limit-gib", str(4 / 1024), check=False)
        assert p.returncode == cli.EXIT_BUDGET
        err = [line for line in p.stderr.splitlines() if "warning" not in line]
        assert len(err) == 1 and "grounding problem 'rect-30-30-8-8-13'" in err[0], p.stderr
        assert f"memory limit of {4 << 20} bytes" in err[0]
    d = strict(run("ground", *files, "--memory-limit-gib", "0.5", "--json").stdout)
    assert d["ground_actions"] == 816844
    bad = run("ground", *files, "--memory-limit-gib", "-1", check=False)
    assert bad.returncode == cli.EXIT_USAGE and "argument --memory-limit-gib: expected a number in [0, " in bad.stderr


def one_usage_error(p, option):
    """Exit 2 and one line that names the option."""
    assert p.returncode == cli.EXIT_USAGE, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and f"argument {option}:" in lines[0] and "Traceback" not in p.stderr, p.stderr
    return lines[0]


@pytest.mark.parametrize("args, option, expected", [
    (("solve", "{d}", "{p}", "--seed", "-3"), "--seed", "expected an integer in [0, 18446744073709551615], got -3"),
    (("solve", "{d}", "{p}", "--seed", "99999999999999999999999"), "--seed",
     "expected an integer in [0, 18446744073709551615], got 99999999999999999999999"),
    (("solve", "{d}", "{p}", "--seed", "18446744073709551616"), "--seed", "got 18446744073709551616"),
    (("solve", "{d}", "{p}", "--seed", "1.5"), "--seed", "expected an integer in [0, 18446744073709551615], got '1.5'"),
    (("solve", "{d}", "{p}", "--rollouts", "-1"), "--rollouts", "expected an integer in [0, 18446744073709551615], got -1"),
    (("solve", "{d}", "{p}", "--rollout-horizon", "0"), "--rollout-horizon", "expected an integer in [1, "),
    (("solve", "{d}", "{p}", "--expansion-limit", "-2"), "--expansion-limit", "got -2"),
    (("solve", "{d}", "{p}", "--state-limit", "0"), "--state-limit", "expected an integer in [1, "),
    (("solve", "{d}", "{p}", "--gamma", "0"), "--gamma", "expected a number in (0, 1], got 0"),
    (("solve", "{d}", "{p}", "--gamma", "nan"), "--gamma", "got nan"),
    (("solve", "{d}", "{p}", "--epsilon", "0"), "--epsilon", "expected a number in (0, 1], got 0"),
    (("solve", "{d}", "{p}", "--time-limit-s", "-1"), "--time-limit-s", "expected a number >= 0, got -1"),
    (("solve", "{d}", "{p}", "--incumbent-time-limit-s", "inf"), "--incumbent-time-limit-s", "got inf"),
    (("solve", "{d}", "{p}", "--dead-end-penalty", "-5"), "--dead-end-penalty", "expected a number >= 0, got -5"),
    (("solve", "{d}", "{p}", "--memory-limit-gib", "17179869184"), "--memory-limit-gib",
     "expected a number in [0, 17179869183], got 17179869184"),  # more bytes than a std::size_t holds
    (("sweep", "{d}", "{p}", "--samples", "0"), "--samples", "expected an integer in [1, 100000], got 0"),
    (("sweep", "{d}", "{p}", "--samples", "5", "--gamma-seed", "-1"), "--gamma-seed", "got -1"),
    (("sweep", "{d}", "{p}", "--gammas", "0.5", "1.2"), "--gammas", "expected a number in (0, 1], got 1.2"),
    (("sweep", "{d}", "{p}", "--samples", "5", "--gamma-range", "0.8", "0.6"), "--gamma-range", "expected LO < HI"),
    (("ground", "{d}", "{p}", "--state-limit", "-4"), "--state-limit", "got -4"),
    (("map", "{s}", "--out", "m.ot", "--sonar-seed", "-3"), "--sonar-seed", "expected an integer in [0, 18446744073709551615]"),
    (("map", "{s}", "--out", "m.png"), "--out", "expected a .bt or .ot file, got 'm.png'"),
    (("model", "{s}", "--out-dir", "x", "--sonar-seed", "99999999999999999999999"), "--sonar-seed", "got 99999999999999999999999"),
    (("model", "{s}", "--out-dir", "x", "--map", "m.ot", "--sonar-seed", "3"), "--sonar-seed", "only without --map"),
])
def test_out_of_range_options_are_usage_errors_naming_option_and_range(repo, tank_field, tmp_path, args, option, expected):
    scenario_file = repo / "scenarios" / "tank_field.yaml"
    args = [a.format(d=tank_field[0], p=tank_field[1], s=scenario_file) for a in args]
    p = subprocess.run([sys.executable, "-m", "riskplan", *args], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    line = one_usage_error(p, option)
    assert expected in line, line
    assert not list(tmp_path.iterdir())  # refused before any work: nothing written


@pytest.mark.parametrize("old, new", sorted(cli.RENAMED.items()))
def test_renamed_options_say_their_new_name(tank_field, old, new):
    p = run("solve", *tank_field, old, "1", check=False)
    assert p.returncode == cli.EXIT_USAGE
    assert p.stderr.strip().splitlines() == [f"riskplan: error: {old} is now {new} (options take the names of the C++ "
                                             "settings, unit included) (see 'riskplan --help')"]


def test_exit_codes_tell_the_kinds_of_failure_apart(tank_field, tmp_path):
    assert cli.EXIT_CODES == {0: "success", 1: "internal error", 2: "usage error", 3: "infeasible problem",
                              4: "bad input", 5: "budget stop", 130: "interrupted", 141: "output closed",
                              143: "terminated"}
    assert run("solve", *tank_field).returncode == cli.EXIT_OK
    assert run("solve", *tank_field, "--no-such-option", check=False).returncode == cli.EXIT_USAGE
    assert run("solve", *tank_field, "--gamma", "0.1", check=False).returncode == cli.EXIT_INFEASIBLE
    bad = tmp_path / "bad.pddl"
    bad.write_text("(define (domain x) (:action a :effect (and (p)))")
    p = run("solve", bad, check=False)
    assert p.returncode == cli.EXIT_BAD_INPUT and len(p.stderr.strip().splitlines()) == 1
    p = run("solve", *tank_field, "--expansion-limit", "1", "--no-anytime", check=False)
    assert p.returncode == cli.EXIT_BUDGET and len(p.stderr.strip().splitlines()) == 1, p.stderr


def test_human_output_states_the_cost_unit(tank_field):
    out = run("solve", *tank_field).stdout
    assert "costs in cost units of the model (its files do not state a unit)" in out
    assert "expected cost" in out and "cost units of the model" in out.split("expected cost", 1)[1].splitlines()[0]
    table = run("sweep", *tank_field, "--samples", "10").stdout
    assert "E[cost] (cost)" in table and "Var (cost^2)" in table


def test_bench_json_is_strict(monkeypatch, capsys):
    """bench --json writes through riskplan._io: a figure that is not finite is null, not NaN."""
    from riskplan import bench

    monkeypatch.setattr(bench, "run", lambda **kw: {"cores": 2, "ratio": float("nan"), "speed": [float("inf"), 1.0]})
    assert bench.main(["--json"]) == 0
    assert strict(capsys.readouterr().out) == {"cores": 2, "ratio": None, "speed": [None, 1.0]}


# --- issue 17: the command line for the people who use it -----------------------------------------


def _options(parser):
    """The parser's options (help excluded) and its positionals, as argparse actions."""
    return [a for a in parser._actions if not isinstance(a, (argparse._HelpAction, argparse._SubParsersAction))]


def test_every_option_has_help_and_every_subcommand_an_example():
    ap = cli._parser()
    assert set(ap.commands) == {"solve", "sweep", "ground", "map", "model", "refine", "simulate", "calibrate", "run",
                                "report", "bench"}
    for action in _options(ap):
        assert action.help and action.help != argparse.SUPPRESS, action.option_strings
    missing = []
    for name, sub in ap.commands.items():
        for action in _options(sub):
            if not action.help or action.help == argparse.SUPPRESS:
                missing.append(f"{name} {'/'.join(action.option_strings) or action.dest}")
        # The example is a full command line of this subcommand, and every option it uses exists.
        text = sub.format_help()
        assert "Example:\n  riskplan " + name + " " in text, name
        example = text.split("Example:\n  ", 1)[1].splitlines()[0].split()
        known = {o for a in sub._actions for o in a.option_strings}
        assert all(w in known for w in example if w.startswith("--")), (name, example)
        assert "exit codes" in text
    assert not missing, missing


def test_every_option_name_has_one_meaning():
    """An option name's help says the same thing (its defaults aside) in every subcommand that has it;
    the seeds have one name each."""
    ap = cli._parser()
    seeds = {}
    for name, sub in ap.commands.items():
        for action in _options(sub):
            for opt in action.option_strings:
                if "seed" in opt:
                    seeds.setdefault(opt, set()).add(name)
    assert seeds == {"--seed": {"solve", "simulate", "calibrate", "run"}, "--gamma-seed": {"sweep"},
                     "--sonar-seed": {"map", "model"}}
    for name, sub in ap.commands.items():
        for action in _options(sub):
            if action.option_strings == ["--seed"]:
                assert "experiment seed" in action.help, (name, action.help)


@pytest.mark.parametrize("command, new", [("sweep", "--gamma-seed"), ("map", "--sonar-seed"),
                                          ("model", "--sonar-seed")])
def test_the_old_seed_names_say_their_new_name(repo, tank_field, tmp_path, command, new):
    first = list(tank_field) if command == "sweep" else [repo / "scenarios" / "tank_field.yaml", "--out", "m.ot"]
    for seed in (["--seed", "3"], ["--seed=3"]):
        p = subprocess.run([sys.executable, "-m", "riskplan", command, *map(str, first), *seed], capture_output=True,
                           text=True, timeout=120, cwd=tmp_path)
        assert p.returncode == cli.EXIT_USAGE
        line, = p.stderr.strip().splitlines()
        assert line.startswith(f"riskplan {command}: error: --seed is now {new}, "), line
        assert line.endswith(f"(see 'riskplan {command} --help')")
    assert not list(tmp_path.iterdir())


def test_version_names_the_package_and_its_build():
    import re

    import riskplan
    from riskplan import _version

    p = run("--version")
    m = re.fullmatch(r"riskplan (\S+)( \(git (\S+)\))?\n", p.stdout)
    assert m, p.stdout
    assert m.group(1) == riskplan.__version__ == _version.package_version()
    assert m.group(3) == _version.git_describe()
    if m.group(3) is not None:  # a build from a git checkout: the describe names a commit of this repository
        commit = m.group(3).removesuffix("-dirty").rsplit("-g", 1)[-1]
        here = str(pathlib.Path(__file__).parent)
        git = subprocess.run(["git", "-C", here, "cat-file", "-e", f"{commit}^{{commit}}"], capture_output=True)
        assert git.returncode == 0, commit


def test_sweep_without_samples_or_gammas_is_the_papers_sweep_and_says_so(tank_field):
    p = run("sweep", *tank_field, "--json")
    note, = [line for line in p.stderr.splitlines() if line.strip()]
    assert note == ("riskplan: note: neither --gammas nor --samples given: sampling 100 gammas in [0.4, 1) with "
                    "--gamma-seed 0, as in the paper")
    d = strict(p.stdout)
    assert (d["settings"]["samples"], d["settings"]["gamma_range"], d["settings"]["seed"]) == (100, [0.4, 1.0], 0)
    explicit = strict(run("sweep", *tank_field, "--samples", "100", "--gamma-range", "0.4", "1", "--gamma-seed", "0",
                          "--json").stdout)
    assert d["candidates"] == explicit["candidates"]
    assert all(0.4 <= g < 1.0 for c in d["candidates"] for g in c["gammas"])
    assert sum(len(c["gammas"]) for c in d["candidates"]) == 100


def test_a_sweep_where_every_gamma_is_infeasible_exits_3(tank_field, tmp_path):
    # The tank field's smallest feasible gamma is 10^(-2/3) = 0.215 (test_infeasible_gamma_exit_code).
    out = tmp_path / "c.json"
    for extra in ([], ["--json"]):
        p = run("sweep", *tank_field, "--gammas", "0.1", "0.2", "--out", out, *extra, check=False)
        assert p.returncode == cli.EXIT_INFEASIBLE, p.stderr
        assert strict(out.read_text())["candidates"] == []
    assert "2 gamma values had no policy of finite utility" in run("sweep", *tank_field, "--gammas", "0.1", "0.2",
                                                                    check=False).stdout


def test_output_into_a_closed_pipe_ends_quietly(tank_field):
    """riskplan ... | head -1, where head has its line (the echo's) before riskplan writes: every
    write meets a closed pipe. riskplan exits 141 (128 + SIGPIPE, as a shell reports a tool killed
    by it) and prints nothing on stderr."""
    cmd = " ".join(shlex.quote(str(a)) for a in [sys.executable, "-m", "riskplan", "sweep", *tank_field, "--samples",
                                                  "30", "--quiet"])
    p = subprocess.run(["bash", "-c", f"{{ echo first; {cmd}; }} | head -1; echo \"status ${{PIPESTATUS[0]}}\" >&2"],
                       capture_output=True, text=True, timeout=300)
    assert p.stdout == "first\n"
    assert p.stderr.splitlines() == [f"status {cli.EXIT_BROKEN_PIPE}"], p.stderr
    assert cli.EXIT_BROKEN_PIPE == 141


@pytest.mark.parametrize("args, expected", [
    # The explicit model's state limit: the option to raise, and the method that needs none.
    (("--method", "explicit", "--state-limit", "3"), "more than 3 states are reachable (--state-limit 3); raise "
     "--state-limit, or use --method search, which expands only the states a good policy reaches"),
    (("--expansion-limit", "1", "--no-anytime"), "; raise --expansion-limit or use a more informed heuristic"),
])
def test_library_messages_name_the_command_line_option(tank_field, args, expected):
    p = run("solve", *tank_field, *args, check=False)
    assert p.returncode == cli.EXIT_BUDGET
    line, = p.stderr.strip().splitlines()
    assert line.startswith("riskplan: error: ") and expected in line, line
    for cpp in ("state_limit =", "search()", "Options.", "the expansion limit"):
        assert cpp not in line


@pytest.mark.parametrize("message, command, expected", [
    ("grounding stopped at its time limit of 2 s after instantiating 5 ground actions; raise the time limit "
     "(GroundOptions.time_limit_s, or the search time limit that the planner passes on) or simplify the problem",
     "solve", "grounding stopped at its time limit of 2 s after instantiating 5 ground actions; raise --time-limit-s "
     "or simplify the problem"),
    ("x; raise the memory limit (GroundOptions.memory_limit_bytes, 0 for none) or simplify the problem", "ground",
     "x; raise --memory-limit-gib (0: none) or simplify the problem"),
    ("search: SolveOptions.dead_ends = MaxProb needs the maximal goal probability of every state, which requires an "
     "explicit model; use build_explicit() and solve(), or Penalty mode", "sweep",
     "--dead-ends maxprob needs the maximal goal probability of every state, which requires an explicit model; use "
     "--method explicit, or --dead-ends penalty"),
    ("time_limit_s reached before the bracket closed to epsilon", "solve",
     "--time-limit-s reached before the bracket closed to epsilon"),
    ("the checks ran out of incumbent_time_limit_s", "solve", "the checks ran out of --incumbent-time-limit-s"),
    ("more than 9 states are reachable (state_limit = 9); raise state_limit, or use heuristic search (search()) which "
     "expands only the states a good policy reaches", "run", "more than 9 states are reachable (a state limit of 9); "
     "sweep the model's PPDDL files with 'riskplan sweep --state-limit N' or '--method search', which expands only the "
     "states a good policy reaches"),
])
def test_library_wording_is_translated_to_options_and_keys(message, command, expected):
    """The C++ messages (cpp/mdp/src/build.cpp, search.cpp, solve.cpp, cpp/ppddl/src/ground_support.cpp),
    as the command line words them."""
    assert cli._cli_message(message, command) == expected


@pytest.mark.parametrize("args, option, expected", [
    (("--dead-ends", "maxprob", "--method", "search"), "--dead-ends", "use --method explicit or auto"),
    (("--memory-limit-gib", "0.0001"), "--memory-limit-gib", "expected 0 (none) or at least 0.000976562 GiB (1 MiB)"),
])
def test_options_the_library_would_refuse_are_usage_errors(tank_field, args, option, expected):
    for command in ("solve", "sweep") if option == "--dead-ends" else ("solve", "ground"):
        line = one_usage_error(run(command, *tank_field, *args, check=False), option)
        assert expected in line and "Options" not in line, line


@pytest.fixture(scope="module")
def coarse(repo, tmp_path_factory):
    """The default scenario with a coarse sonar (128 beams x 2 rays at 0.5 Hz): a survey of seconds."""
    from riskplan import scenario

    d = scenario.load(repo / "scenarios" / "tank_field.yaml").to_dict()
    d["sonar"].update({"beams": 128, "elevation_rays": 2, "ping_rate_hz": 0.5})
    path = tmp_path_factory.mktemp("scenario") / "coarse.yaml"
    scenario.dump(scenario.from_dict(d, source=str(path), base_dir=str(path.parent)), path)
    return path


def test_quiet_leaves_out_the_progress_lines_and_nothing_else(coarse, tmp_path):
    loud = run("map", coarse, "--out", tmp_path / "loud.ot", "--no-quality")
    quiet = run("map", coarse, "--out", tmp_path / "quiet.ot", "--no-quality", "--quiet")
    assert [l for l in loud.stderr.splitlines() if l.startswith("riskplan: sonar survey: ")], loud.stderr
    assert quiet.stderr == ""
    assert (tmp_path / "loud.ot").read_bytes() == (tmp_path / "quiet.ot").read_bytes()
    strip = lambda out: [l for l in out.splitlines() if not l.startswith(("map ", "time:"))]  # noqa: E731
    assert strip(loud.stdout) == strip(quiet.stdout)


def test_quiet_is_offered_by_every_subcommand_that_prints_progress():
    ap = cli._parser()
    with_quiet = {name for name, sub in ap.commands.items() if any("--quiet" in a.option_strings for a in sub._actions)}
    assert with_quiet == {"solve", "sweep", "map", "model", "refine", "simulate", "calibrate", "run", "bench"}


def test_refine_with_no_plan_refined_exits_3(coarse, tmp_path):
    """A margin of 2.5 m around a 0.4 m vehicle leaves the first inspection point of every candidate
    within 2.9 m of an occupied voxel: no plan refines, so the mission has no trajectory (exit 3);
    with the scenario's own margin they all refine (exit 0)."""
    from riskplan import scenario

    run("map", coarse, "--out", tmp_path / "map.ot", "--no-quality", "--quiet")
    run("model", coarse, "--map", tmp_path / "map.ot", "--out-dir", tmp_path / "model", "--quiet")
    run("sweep", tmp_path / "model" / "domain.pddl", tmp_path / "model" / "problem.pddl", "--samples", "20",
        "--out", tmp_path / "candidates.json", "--quiet")
    d = scenario.load(coarse).to_dict()
    d["motion"]["margin_m"] = 2.5
    fat = tmp_path / "fat.yaml"
    scenario.dump(scenario.from_dict(d, source=str(fat), base_dir=str(fat.parent)), fat)
    p = run("refine", fat, "--candidates", tmp_path / "candidates.json", "--out-dir", tmp_path / "r", "--json",
            check=False)
    assert p.returncode == cli.EXIT_INFEASIBLE, p.stderr
    plans = strict(p.stdout)["plans"]
    assert plans and all(not q["ok"] and "not free" in q["reason"] for q in plans)
    ok = run("refine", coarse, "--candidates", tmp_path / "candidates.json", "--out-dir", tmp_path / "r2", "--json")
    assert all(q["ok"] for q in strict(ok.stdout)["plans"])


def test_docs_cli_md_names_every_option_of_every_subcommand(repo):
    """docs/cli.md is the contract: an option the parser has and the page does not is a gap in it."""
    text = (repo / "docs" / "cli.md").read_text()
    ap = cli._parser()
    missing = [f"{name} {opt}" for name, sub in ap.commands.items() for a in _options(sub)
               for opt in a.option_strings if opt.startswith("--") and f"`{opt}" not in text]
    assert not missing, missing
    assert "`riskplan --version`" in text
