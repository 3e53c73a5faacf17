"""The riskplan command: JSON contract of DESIGN §5, human output, exit codes, errors."""

import json
import subprocess
import sys

import pytest


def run(*args, check=True):
    p = subprocess.run([sys.executable, "-m", "riskplan", *map(str, args)], capture_output=True, text=True, timeout=120)
    if check and p.returncode != 0:
        raise AssertionError(f"exit {p.returncode}: {p.stderr}")
    return p


def test_solve_json_fields(tank_field):
    d = json.loads(run("solve", *tank_field, "--gamma", "0.8", "--json").stdout)
    for key in ("states", "actions", "transitions", "gamma", "goal_probability", "expected_cost",
                "cost_variance", "certainty_equivalent", "plan", "timings", "feasible"):
        assert key in d, key
    assert set(d["timings"]) >= {"parse_s", "ground_s", "solve_s"}
    assert d["gamma"] == 0.8 and d["feasible"] is True
    assert isinstance(d["plan"], list) and all(isinstance(a, str) for a in d["plan"])
    assert d["certainty_equivalent"] >= d["expected_cost"]


def test_sweep_json_fields(tank_field):
    d = json.loads(run("sweep", *tank_field, "--samples", "30", "--seed", "3", "--json").stdout)
    assert len(d["candidates"]) >= 2
    for c in d["candidates"]:
        assert set(c) >= {"id", "gammas", "plan", "expected_cost", "cost_variance", "goal_probability"}
    assert "timings" in d
    d2 = json.loads(run("sweep", *tank_field, "--gammas", "1", "0.5", "--json").stdout)
    assert sorted(g for c in d2["candidates"] for g in c["gammas"]) == [0.5, 1.0]


def test_sweep_human_table(tank_field):
    out = run("sweep", *tank_field, "--samples", "100", "--seed", "1").stdout
    assert "distinct candidate plans" in out and "P1" in out and "P3" in out


def test_infeasible_gamma_exit_code(tank_field):
    p = run("solve", *tank_field, "--gamma", "0.1", "--json", check=False)
    assert p.returncode != 0
    d = json.loads(p.stdout)
    assert d["feasible"] is False and d["min_feasible_gamma"] == pytest.approx(10 ** (-2 / 3), abs=1e-5)


def test_ground_exports_drn(tank_field, tmp_path):
    out = tmp_path / "m.drn"
    d = json.loads(run("ground", *tank_field, "--drn", out, "--json").stdout)
    text = out.read_text()
    assert "@type: MDP" in text and "@model" in text
    assert f"@nr_states\n{d['states']}" in text


@pytest.mark.parametrize("args, fragment", [
    (("solve", "missing.pddl"), "missing.pddl"),
    (("sweep", "{d}", "{p}"), "--gammas"),
    (("solve", "{d}", "{p}", "--gamma", "1.5"), "gamma"),
    (("solve", "{d}", "{d}"), "second domain"),
])
def test_bad_input_gives_one_line_on_stderr(tank_field, args, fragment):
    args = [a.format(d=tank_field[0], p=tank_field[1]) for a in args]
    p = run(*args, check=False)
    assert p.returncode != 0
    lines = [l for l in p.stderr.splitlines() if l.strip()]
    assert len(lines) == 1, p.stderr
    assert fragment in lines[0]


def test_time_limit_stops_a_hopeless_search_with_its_incumbent(data_dir):
    # Since anytime solves: the incumbent with its certified lower bound and its estimates.
    bw = data_dir / "ippc" / "ippc2006-blocksworld"
    p = run("solve", bw / "domain.pddl", bw / "p07.pddl", "--time-limit", "0.2", "--incumbent-time-limit", "0.1",
            "--rollouts", "20", "--json")
    d = json.loads(p.stdout)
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
        p = run(*cmd, "--time-limit", "0.5", check=False)
        assert p.returncode == 2
        err = [line for line in p.stderr.splitlines() if "warning" not in line]
        assert len(err) == 1 and "grounding problem 'rect-60-60-15-25-15'" in err[0], p.stderr
        assert "time limit of 0.5 s" in err[0]


def test_no_anytime_stops_a_hopeless_search_with_its_lower_bound(data_dir):
    bw = data_dir / "ippc" / "ippc2006-blocksworld"
    p = run("solve", bw / "domain.pddl", bw / "p07.pddl", "--time-limit", "0.3", "--no-anytime", check=False)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "time limit of 0.3 s" in lines[0] and "at least" in lines[0]


def test_solve_json_of_a_certified_solve_has_the_status_fields(tank_field):
    d = json.loads(run("solve", *tank_field, "--json").stdout)
    assert d["status"] == "solved" and d["certified"] is True and d["stopped_by"] is None
    assert d["estimate"] is None


def test_ctrl_c_stops_a_long_search_cleanly(data_dir):
    # zenotravel p06 searches for minutes; SIGINT after the first progress line (about 1 s in)
    # must end the command at the next report with exit 130 and one line, no traceback.
    import signal

    d = data_dir / "ippc" / "ippc2006-zenotravel"
    p = subprocess.Popen([sys.executable, "-m", "riskplan", "solve", str(d / "domain.pddl"), str(d / "p06.pddl")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        first = p.stderr.readline()
        assert first.startswith("riskplan: search: ") and "states expanded" in first, first
        hint = p.stderr.readline()  # without --time-limit the first report says how to bound the search
        assert "--time-limit" in hint and "Ctrl-C" in hint, hint
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 130, err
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
        d = json.loads(run("solve", p04, "--expansion-limit", "100", "--rollouts", "200", "--likely-ratio", ratio,
                           "--json").stdout)
        assert d["status"] == "estimated" and d["estimate"]["policy"] == "replan"
        est[ratio] = d["estimate"]
    assert est["0.5"]["goal_probability"] == 1.0
    assert est["0"]["expected_cost"] > 5 * est["0.5"]["expected_cost"]
    bad = run("solve", p04, "--likely-ratio", "2", check=False)
    assert bad.returncode == 2 and bad.stderr.strip().splitlines()[-1].endswith("likely_ratio must lie in [0, 1], got 2.0")


def test_memory_limit_bounds_grounding(data_dir):
    # rectangle-tireworld p13 grounds 817k actions (about 160 MB estimated): 4 MiB stops it with
    # one line naming the problem and the limit; 0.5 GiB does not; a negative limit is refused.
    rt = data_dir / "ippc" / "ippc2008-rectangle-tireworld"
    files = [rt / "domain.pddl", rt / "p13-x30-y30-h8-v8-u100-s13.pddl"]
    for cmd in (["solve", *files], ["ground", *files]):
        p = run(*cmd, "--memory-limit", str(4 / 1024), check=False)
        assert p.returncode == 2
        err = [line for line in p.stderr.splitlines() if "warning" not in line]
        assert len(err) == 1 and "grounding problem 'rect-30-30-8-8-13'" in err[0], p.stderr
        assert f"memory limit of {4 << 20} bytes" in err[0]
    d = json.loads(run("ground", *files, "--memory-limit", "0.5", "--json").stdout)
    assert d["ground_actions"] == 816844
    bad = run("ground", *files, "--memory-limit", "-1", check=False)
    assert bad.returncode == 2 and "--memory-limit must be >= 0 GiB" in bad.stderr
