"""``riskplan run``, the whole pipeline, on a small scenario (two tanks with a gap between them, one
hand-written route round them): every artifact in --out, the table's figures against an independent
computation from the store's runs, stages skipped when their inputs have not changed and re-run
when they have, the same results on any worker count, resume after SIGKILL, progress lines in a
log, and bad command lines."""

import json
import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from riskplan import metrics

GAP = textwrap.dedent("""\
    schema_version: 2
    name: gap
    scene:
      seafloor_z: -20.0
      objects:
        - {name: north_tank, kind: cylinder, pose: [0.0, 3.0, -16.0, 0.0], inspectable: true,
           dimensions: {radius: 1.0, height: 8.0}}
        - {name: south_tank, kind: cylinder, pose: [0.0, -3.0, -16.0, 0.0], dimensions: {radius: 1.0, height: 8.0}}
    mission:
      start: [12.0, 0.0, -15.0, 3.14159]
      goal: [-12.0, 0.0, -15.0]
      targets:
        - {name: look, object: north_tank, pattern: {kind: station, position: [4.0, 3.0, -15.0]}}
    sonar:
      beams: 128
      elevation_rays: 2
      mount: {offset: [0.2, 0.0, 0.0], pitch_deg: 60.0}
      survey: {kind: lawnmower, bounds: [-16.0, -8.0, 16.0, 8.0], spacing: 4.0, depths: [-6.0], speed_mps: 0.6}
      ping_rate_hz: 1.0
    map:
      bounds: [-18.0, -10.0, -20.5, 18.0, 10.0, 0.0]
    roadmap:
      critical_clearance_m: 2.0
    motion:
      unknown_space: free
    sweep:
      samples: 20
    environment:
      current: {mean_mps: [0.03, 0.0, 0.0], sigma_mps: 0.05, correlation_time_s: 20.0}
      navigation: {fixes_at_inspections: true}
    simulation:
      runs: 4
      seed: 5
      controller: {governor_lag_start_m: 0.0}
    routes:
      - id: H1
        name: round the north tank
        legs:
          - {inspect: look}
          - {point: [0.0, 7.0, -15.0], speed_mps: 0.5}
    """)


def riskplan(*args, check=True, timeout=300, env=None):
    p = subprocess.run([sys.executable, "-m", "riskplan", *map(str, args)], capture_output=True, text=True,
                       timeout=timeout, env=env)
    if check and p.returncode != 0:
        raise AssertionError(f"riskplan {' '.join(map(str, args))}: exit {p.returncode}: {p.stderr}")
    return p


def stored(db):
    with sqlite3.connect(db) as c:
        return c.execute("SELECT plan_id, run_index, seed, outcome, collided, exec_time_s, min_clearance_m, energy_j "
                         "FROM runs ORDER BY plan_id, run_index").fetchall()


@pytest.fixture(scope="module")
def scenario_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("pipeline")
    p = d / "gap.yaml"
    p.write_text(GAP)
    return p


@pytest.fixture(scope="module")
def first(scenario_file):
    out = scenario_file.parent / "out"
    p = riskplan("run", scenario_file, "--runs", 12, "--workers", 1, "--out", out, "--json")
    return out, json.loads(p.stdout), p


def test_every_artifact_lands_in_out(first):
    out, doc, _ = first
    for rel in ("map.ot", "map.json", "model/domain.pddl", "model/problem.pddl", "model/roadmap.json",
                "model/model.json", "candidates.json", "refine/refine.json", "routes/routes.json",
                "routes/trajectories/H1.json", "riskplan.db", "assessment.json", "pipeline.json",
                "report/report.html"):
        assert (out / rel).is_file(), rel
    ids = [p["plan_id"] for p in doc["plans"]]
    assert "H1" in ids and ids[0] == "P1"
    chosen = doc["selection"]["chosen"]
    assert chosen in ids
    assert (out / "selected" / f"{chosen}.plan.json").is_file()
    assert (out / "selected" / f"waypoints_{chosen}.yaml").is_file()
    assert doc["stages"]["simulate"]["skipped"] is False


def test_the_table_matches_the_stored_runs(first):
    """Mean, variance, CVaR and collision frequency of each row, recomputed from the store's runs."""
    out, doc, p = first
    rows = stored(out / "riskplan.db")
    a = json.loads((out / "assessment.json").read_text())
    alpha = a["alpha"]
    for plan in doc["plans"]:
        mine = [r for r in rows if r[0] == plan["plan_id"]]
        assert [r[1] for r in mine] == list(range(12)) and {r[2] for r in mine} == {5}
        t = np.array([r[5] for r in mine if r[3] == "completed"])
        assert plan["runs"] == 12
        assert plan["mean_s"] == pytest.approx(t.mean(), rel=1e-12)
        assert plan["variance_s2"] == pytest.approx(t.var(ddof=1), rel=1e-9)
        assert plan["variance_s2"] > 0.0  # the current spreads the times
        srt = np.sort(t)
        assert plan["cvar_s"] == pytest.approx(metrics.var_cvar(srt, alpha)[1], rel=1e-12)
        k = sum(r[4] for r in mine)
        assert plan["collision"]["k"] == k and plan["collision"]["n"] == 12
        assert plan["collision"]["low"] == pytest.approx(metrics.wilson_interval(k, 12)[0])
    text = riskplan("run", out.parent / "gap.yaml", "--runs", 12, "--workers", 1, "--out", out).stdout
    for plan in doc["plans"]:
        assert f"{plan['mean_s']:.1f}" in text
    assert "selected: " + doc["selection"]["chosen"] in text


def test_unchanged_inputs_skip_every_stage(first, scenario_file):
    out, doc, _ = first
    before = stored(out / "riskplan.db")
    again = json.loads(riskplan("run", scenario_file, "--runs", 12, "--workers", 2, "--out", out, "--json").stdout)
    for stage in ("map", "model", "sweep", "refine", "routes", "simulate"):
        assert again["stages"][stage]["skipped"], stage
    assert stored(out / "riskplan.db") == before
    assert again["selection"]["chosen"] == doc["selection"]["chosen"]
    assert [p["mean_s"] for p in again["plans"]] == [p["mean_s"] for p in doc["plans"]]


def test_a_changed_setting_reruns_only_what_reads_it(first, tmp_path):
    out, doc, _ = first
    # A copy of the first run's folder: a new sweep setting re-runs the sweep, not the map or model;
    # the candidates come out the same, so the trajectories' runs are kept.
    import shutil

    copy = tmp_path / "out"
    shutil.copytree(out, copy)
    sc = tmp_path / "gap.yaml"
    sc.write_text(GAP.replace("samples: 20", "samples: 21"))
    d = json.loads(riskplan("run", sc, "--runs", 12, "--workers", 1, "--out", copy, "--json").stdout)
    assert d["stages"]["map"]["skipped"] and d["stages"]["model"]["skipped"]
    assert not d["stages"]["sweep"]["skipped"]
    assert d["stages"]["simulate"]["skipped"]
    # Another current: a new experiment in the same store, simulated again; nothing before it re-runs.
    sc.write_text(GAP.replace("samples: 20", "samples: 21").replace("sigma_mps: 0.05", "sigma_mps: 0.04"))
    d = json.loads(riskplan("run", sc, "--runs", 12, "--workers", 1, "--out", copy, "--json").stdout)
    for stage in ("map", "model", "sweep", "refine", "routes"):
        assert d["stages"][stage]["skipped"], stage
    assert not d["stages"]["simulate"]["skipped"]
    assert d["experiment"] != doc["experiment"]
    with sqlite3.connect(copy / "riskplan.db") as c:
        assert c.execute("SELECT COUNT(*) FROM experiments").fetchone()[0] == 2


def test_the_same_seed_gives_the_same_results_on_any_worker_count(first, scenario_file, tmp_path):
    out, doc, _ = first
    d = json.loads(riskplan("run", scenario_file, "--runs", 12, "--workers", 2, "--out", tmp_path / "w2",
                            "--json").stdout)
    assert stored(tmp_path / "w2" / "riskplan.db") == stored(out / "riskplan.db")
    assert d["selection"] == doc["selection"]


def test_strategy_on_the_command_line(first, scenario_file):
    out, _, _ = first
    d = json.loads(riskplan("run", scenario_file, "--runs", 12, "--workers", 1, "--out", out,
                            "--strategy", "mean_variance", "--json").stdout)
    assert d["selection"]["strategy"] == "mean_variance"
    assert d["stages"]["simulate"]["skipped"]
    means = {p["plan_id"]: p["mean_s"] + np.sqrt(p["variance_s2"]) for p in d["plans"]}
    assert d["selection"]["chosen"] == min(means, key=means.get)  # k = 1


def test_sigkill_mid_simulation_then_resume(scenario_file, tmp_path):
    """Kill ``riskplan run`` while it simulates, run it again: every run once, equal to an
    uninterrupted run's."""
    runs = 150
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "riskplan", "run", str(scenario_file), "--runs", str(runs), "--workers", "1",
           "--out", str(out), "--quiet"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    db = out / "riskplan.db"
    deadline = time.monotonic() + 120
    seen = 0
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            if db.exists():
                try:
                    with sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=1) as c:
                        seen = c.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
                except sqlite3.OperationalError:
                    seen = 0
                if seen >= 20:
                    break
            time.sleep(0.02)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    assert 20 <= seen < 2 * runs, f"the run was not caught mid-simulation ({seen} runs stored)"
    d = json.loads(riskplan("run", scenario_file, "--runs", runs, "--workers", 1, "--out", out, "--json").stdout)
    assert not d["stages"]["simulate"]["skipped"]
    ref = tmp_path / "ref"
    riskplan("run", scenario_file, "--runs", runs, "--workers", 2, "--out", ref)
    got = stored(db)
    assert len(got) == 2 * runs and len({(r[0], r[1]) for r in got}) == 2 * runs
    assert got == stored(ref / "riskplan.db")


def test_progress_lines_in_a_log(first, scenario_file, tmp_path):
    p = riskplan("run", scenario_file, "--runs", 3, "--workers", 1, "--out", tmp_path / "o")
    for stage in ("map", "model", "sweep", "refine", "routes", "simulate", "assess", "export", "report"):
        assert f"[{stage}] started" in p.stderr, stage
        assert f"[{stage}] done in" in p.stderr, stage
    assert "\x1b[" not in p.stderr  # no terminal control codes in a log


def test_bad_command_lines_and_files(scenario_file, tmp_path):
    p = riskplan("run", scenario_file, "--scheduler", "tcp://127.0.0.1:1", check=False)
    assert p.returncode == 2 and "--scheduler" in p.stderr and "Traceback" not in p.stderr
    p = riskplan("run", scenario_file, "--runs", 0, check=False)
    assert p.returncode == 2 and "--runs" in p.stderr
    bad = tmp_path / "bad.yaml"
    bad.write_text(GAP.replace("samples: 20", "samples: -1"))
    p = riskplan("run", bad, "--out", tmp_path / "o", check=False)
    assert p.returncode == 4 and str(bad) in p.stderr and "sweep.samples" in p.stderr and "Traceback" not in p.stderr
    store = tmp_path / "not.db"
    store.write_text("not a database")
    p = riskplan("run", scenario_file, "--runs", 2, "--out", tmp_path / "o2", "--db", store, check=False)
    assert p.returncode == 4 and str(store) in p.stderr and "Traceback" not in p.stderr
    assert store.read_text() == "not a database"  # nothing a user saved is overwritten


def test_adaptive_allocation_gives_the_contenders_more_runs(tmp_path):
    """A route that flies the planner's P1 by hand makes the same trajectory, so the two are never
    separated: the allocation gives both runs until the budget is spent, and a second run reads
    the allocation back instead of simulating again."""
    sc = tmp_path / "gap.yaml"
    sc.write_text(GAP + textwrap.indent(textwrap.dedent("""\
          - {id: D1, name: the planner's P1 by hand,
             legs: [{inspect: look}, {point: [1.0, 0.0, -15.0]}, {point: [-1.0, 0.0, -15.0]}]}
        """), "  ") + "assessment: {adaptive: true, budget_runs: 8, batch_runs: 4}\n")
    out = tmp_path / "out"
    d = json.loads(riskplan("run", sc, "--runs", 6, "--workers", 1, "--out", out, "--json").stdout)
    a = json.loads((out / "assessment.json").read_text())
    assert a["allocation"] == {"added": {"P1": 4, "H1": 0, "D1": 4}, "stopped": "budget", "rounds": 1}
    assert {p["plan_id"]: p["runs"] for p in d["plans"]} == {"P1": 10, "H1": 6, "D1": 10}
    assert not d["selection"]["separated"]
    got = stored(out / "riskplan.db")
    assert [r[1] for r in got if r[0] == "D1"] == list(range(10))
    assert [r[5:] for r in got if r[0] == "D1"] == [r[5:] for r in got if r[0] == "P1"]  # the same runs
    again = json.loads(riskplan("run", sc, "--runs", 6, "--workers", 1, "--out", out, "--json").stdout)
    assert again["stages"]["simulate"]["skipped"] and stored(out / "riskplan.db") == got
    assert {p["plan_id"]: p["runs"] for p in again["plans"]} == {"P1": 10, "H1": 6, "D1": 10}


def test_dask_executor_gives_the_same_store(first, scenario_file, tmp_path):
    """--executor dask starts a LocalCluster of --workers workers; the runs equal the local ones."""
    pytest.importorskip("distributed")
    out, doc, _ = first
    d = json.loads(riskplan("run", scenario_file, "--runs", 12, "--workers", 2, "--executor", "dask",
                            "--out", tmp_path / "dask", "--json").stdout)
    assert stored(tmp_path / "dask" / "riskplan.db") == stored(out / "riskplan.db")
    assert d["selection"]["chosen"] == doc["selection"]["chosen"]


def test_no_refinable_plan_is_an_infeasible_problem(tmp_path):
    """A vehicle sphere wider than the gap: the planner's plans through it cannot be refined, and
    without a route there is nothing to simulate (exit 3, the reasons named), no traceback."""
    sc = tmp_path / "gap.yaml"
    text = GAP[:GAP.index("routes:")].replace("unknown_space: free", "unknown_space: free\n  margin_m: 1.5")
    sc.write_text(text)
    p = riskplan("run", sc, "--runs", 2, "--workers", 1, "--out", tmp_path / "o", check=False)
    assert p.returncode == 3, p.stderr
    assert "no plan to simulate" in p.stderr and "refinement failed" in p.stderr and "Traceback" not in p.stderr
