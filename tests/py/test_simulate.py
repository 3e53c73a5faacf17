"""The simulation from Python: the scenario's ``vehicle``, ``environment`` and ``simulation``
sections (errors with file, line and key; perturbed objects named in the scene), their filling
into ``riskplan._core.sim``, and ``riskplan simulate`` on short straight trajectories refined
through ``riskplan.motion``: the JSON contract, the runs CSV, reproducibility by seed and across
worker counts, position fixes resolved through the model's action table, bad input and Ctrl-C."""

import csv
import io
import json
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from riskplan import _core, cli, refine, scenario, simulate

MINI = textwrap.dedent("""\
    schema_version: 2
    name: straight
    scene:
      seafloor_z: -20.0
      objects:
        - {name: tank, kind: cylinder, pose: [0.0, 0.0, -16.0, 0.0], inspectable: true,
           dimensions: {radius: 1.0, height: 8.0}}
    mission:
      start: [10.0, -3.0, -15.0, 3.14159]
      goal: [-10.0, -3.0, -15.0]
      targets:
        - {name: look, object: tank, pattern: {kind: station, position: [0.0, -4.0, -15.0]}}
    environment:
      current: {mean_mps: [0.02, 0.0, 0.0], sigma_mps: 0.01}
      perturbations:
        - {object: tank, radius_m: 0.5, height_m: 1.0}
    simulation:
      runs: 12
      seed: 3
    """)


def strict(text):
    def refuse(name):
        raise ValueError(f"{name} is not JSON")
    return json.loads(text, parse_constant=refuse)


def run(*args, check=True, timeout=120):
    p = subprocess.run([sys.executable, "-m", "riskplan", *map(str, args)], capture_output=True, text=True,
                       timeout=timeout)
    if check and p.returncode != 0:
        raise AssertionError(f"riskplan {' '.join(map(str, args))}: exit {p.returncode}: {p.stderr}")
    return p


def one_error(p, code):
    assert p.returncode == code, (p.returncode, p.stderr)
    lines = [x for x in p.stderr.splitlines() if not x.startswith("riskplan: note")]
    assert len(lines) == 1 and "Traceback" not in p.stderr, p.stderr
    return lines[0]


def straight(path, a, b, s):
    """A one-move trajectory from a to b refined through riskplan.motion on a map that knows two
    rays whose ends lie far beyond it (every other voxel unknown, counted free): a straight line
    timed by the scenario's speed law."""
    occ = _core.mapping.OccupancyMap(0.5)
    occ.bounds = ((-30.0, -30.0, -20.0), (30.0, 30.0, 0.0))
    occ.insert_ping((15.25, 4.25, -12.75), np.array([[-24.75, -6.25, -17.25], [-24.75, 4.25, -12.75]]), max_range_m=60.0)
    opts = refine.refine_options(s)
    opts.unknown_space = "free"
    r = _core.motion.Refiner(occ, opts).refine_plan("S1", [_core.motion.ActionSpec.move("move-start-goal", a, b)])
    assert r.ok, r.reason
    r.trajectory.save(str(path))
    return r.trajectory


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    """The scenario file and a 20 m straight trajectory that passes 3 m from the tank's axis."""
    d = tmp_path_factory.mktemp("sim")
    sc = d / "straight.yaml"
    sc.write_text(MINI)
    s = scenario.load(sc)
    traj = d / "S1.json"
    t = straight(traj, (10.0, -3.0, -15.0), (-10.0, -3.0, -15.0), s)
    return {"dir": d, "scenario": sc, "s": s, "trajectory": traj, "traj": t}


# --- the scenario's sections ---------------------------------------------------------------------


def _error(text, source="mini.yaml"):
    with pytest.raises(scenario.ScenarioError) as ei:
        scenario.loads(text, source=source)
    return ei.value


def test_default_scenario_has_the_papers_environment(repo):
    s = scenario.load(repo / "scenarios" / "tank_field.yaml")
    (p,) = s.environment.perturbations
    assert (p.object, p.radius_m, p.height_m) == ("small_vertical_tank", 0.5, 1.0)
    assert np.hypot(*s.environment.current.mean_mps[:2]) == pytest.approx(0.05, abs=1e-3)
    assert s.environment.navigation.fixes_at_inspections is True
    assert s.simulation.step_s == 0.01 and s.vehicle.hull_size_m == (0.457, 0.575, 0.254)


def test_unknown_perturbation_object_says_did_you_mean():
    e = _error(MINI.replace("- {object: tank, radius_m", "- {object: tnak, radius_m"))
    assert e.key == "environment.perturbations[0].object" and e.line == 16, str(e)
    assert "did you mean 'tank'?" in str(e) and str(e).startswith("mini.yaml:16:"), str(e)


def test_an_object_perturbed_twice_is_an_error():
    text = MINI.replace("    - {object: tank, radius_m: 0.5, height_m: 1.0}\n",
                        "    - {object: tank, radius_m: 0.5, height_m: 1.0}\n    - {object: tank}\n")
    e = _error(text)
    assert e.key == "environment.perturbations[1].object" and "environment.perturbations[0]" in str(e), str(e)


@pytest.mark.parametrize("edit, key, line, fragment", [
    (("mean_mps: [0.02, 0.0, 0.0]", "mean_mps: [0.02, 0.0]"), "environment.current.mean_mps", 14, "a list of 3 numbers"),
    (("sigma_mps: 0.01", "sigma_mps: -0.01"), "environment.current.sigma_mps", 14, "a number >= 0"),
    (("runs: 12", "runs: 0"), "simulation.runs", 18, "an integer in [1, "),
    (("seed: 3", "seed: -1"), "simulation.seed", 19, "an integer in [0, 18446744073709551615]"),
    (("runs: 12", "rusn: 12"), "simulation.rusn", 18, "did you mean 'runs'?"),
    (("seed: 3", "seed: 3\n  controller: {kp_positon: 1.0}"), "simulation.controller.kp_positon", 20,
     "did you mean 'kp_position'?"),
])
def test_bad_keys_are_errors_with_line_and_key(edit, key, line, fragment):
    e = _error(MINI.replace(*edit))
    assert e.key == key and e.line == line and fragment in str(e), str(e)


def test_vehicle_physics_keys_and_thruster_directions():
    e = _error(MINI + "vehicle:\n  thrusters:\n    layout:\n" + "".join(
        f"      - {{position_m: [0.0, 0.0, 0.0], direction: [{d}]}}\n" for d in
        ["1.0, 0.0, 0.0"] * 5 + ["0.0, 0.5, 0.0"]))
    assert e.key == "vehicle.thrusters.layout[5].direction" and "a unit vector" in str(e), str(e)
    e = _error(MINI + "vehicle:\n  mass_kg: 0\n")
    assert e.key == "vehicle.mass_kg" and "a number > 0" in str(e)


def test_sim_config_fills_every_field_from_the_scenario(case):
    s = case["s"]
    c = simulate.sim_config(s)
    assert c.perturbations[0].object == "tank" and c.perturbations[0].radius_m == 0.5
    assert tuple(c.current.mean_mps) == (0.02, 0.0, 0.0) and c.current.sigma_mps == 0.01
    assert c.options.step_s == 0.01 and c.vehicle.mass_kg == 13.5
    assert len(c.vehicle.thrusters.layout) == 8
    # A value only C++ rejects names the scenario's key (here the layout's rank); the control rate
    # against the step is checked in the scenario, as SimConfig.validate() checks it.
    d = s.to_dict()
    d["vehicle"] = {"thrusters": {"layout": [{"position_m": [0.0, 0.0, 0.0], "direction": [1.0, 0.0, 0.0]}] * 6}}
    with pytest.raises(ValueError) as ei:
        simulate.simulator(scenario.from_dict(d))
    msg = str(ei.value)
    assert msg.startswith("vehicle.thrusters.layout: ") and "rank < 6" in msg and "Params" not in msg, msg
    d["vehicle"] = {}
    d["simulation"] = {"controller": {"rate_hz": 200.0}}
    with pytest.raises(scenario.ScenarioError, match=r"simulation\.controller\.rate_hz: expected a rate <= 1 / step_s"):
        scenario.from_dict(d)


# --- riskplan simulate ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def sim_json(case):
    out = case["dir"] / "runs.csv"
    d = strict(run("simulate", case["scenario"], "--trajectory", case["trajectory"], "--json", "--out", out).stdout)
    return d, out.read_text()


def test_simulate_json_contract(case, sim_json):
    d, _ = sim_json
    n = d["runs"]
    assert n == 12 and d["seed"] == 3
    for key in ("exec_time", "collided", "min_clearance", "energy_j", "distance_m", "rms_tracking_error_m",
                "max_tracking_error_m", "final_nav_error_m", "contacts", "near_misses", "outcome"):
        assert len(d[key]) == n, key
    assert all(isinstance(c, bool) for c in d["collided"])
    assert d["real_time_factor"] == pytest.approx(d["simulated_s"] / d["wall_s"], rel=1e-9)
    assert d["simulated_s"] == pytest.approx(sum(d["exec_time"]), rel=1e-9)
    assert sum(d["outcomes"].values()) == n and set(d["outcomes"]) == set(simulate.OUTCOMES)
    assert d["collided"] == [o == "collision" for o in d["outcome"]]
    # A 20 m straight line, 3 m from the axis of a tank of radius 1 perturbed by at most 0.5 m,
    # flown at the scenario's speeds: completed in about its nominal time, the hull (at most half
    # its diagonal from its centre, at least half its width) between 3 - 1 - 0.5 - that and
    # 3 - 1 + 0.5 from the tank, give or take 0.3 m of tracking and navigation error.
    nominal = case["traj"].duration_s
    assert d["outcomes"]["completed"] == n
    assert all(nominal <= t <= nominal + 30.0 for t in d["exec_time"]), (nominal, d["exec_time"])
    half_diag, half_width = 0.5 * float(np.hypot(0.457, 0.575)), 0.575 / 2
    assert all(1.5 - half_diag - 0.3 <= c <= 2.5 - half_width + 0.3 for c in d["min_clearance"]), d["min_clearance"]
    assert all(19.0 <= x <= 22.0 for x in d["distance_m"]), d["distance_m"]
    assert all(e > 30.0 * nominal for e in d["energy_j"])  # at least the 30 W hotel load


def test_runs_csv_has_units_and_one_row_per_run(sim_json):
    d, text = sim_json
    rows = list(csv.DictReader(io.StringIO(text)))
    assert list(rows[0]) == list(simulate.RUN_COLUMNS)
    assert all(c == "run" or c in ("seed", "outcome", "collided", "contacts", "near_misses", "min_clearance_object")
               or c.endswith(("_s", "_m", "_j")) for c in rows[0])
    assert [int(r["run"]) for r in rows] == list(range(d["runs"]))
    assert [float(r["exec_time_s"]) for r in rows] == d["exec_time"]
    assert [float(r["min_clearance_m"]) for r in rows] == d["min_clearance"]
    assert all(r["min_clearance_object"] == "tank" for r in rows)


def test_same_seed_same_csv_any_workers_other_seed_other_csv(case, sim_json, tmp_path):
    _, first = sim_json
    common = ("simulate", case["scenario"], "--trajectory", case["trajectory"])
    run(*common, "--workers", "1", "--out", tmp_path / "w1.csv")
    run(*common, "--workers", "2", "--out", tmp_path / "w2.csv")
    run(*common, "--seed", "4", "--out", tmp_path / "s4.csv")
    assert (tmp_path / "w1.csv").read_text() == first
    assert (tmp_path / "w2.csv").read_text() == first
    assert (tmp_path / "s4.csv").read_text() != first


def test_an_obstacle_on_the_path_is_a_collision(case, tmp_path):
    traj = tmp_path / "through.json"
    straight(traj, (10.0, 0.0, -15.0), (-10.0, 0.0, -15.0), case["s"])
    d = strict(run("simulate", case["scenario"], "--trajectory", traj, "--runs", "4", "--json").stdout)
    assert d["outcomes"]["collision"] == 4 and all(d["collided"])
    assert all(c <= 0.0 for c in d["min_clearance"])
    contacts = [i for i in d["incidents"] if i["kind"] == "contact"]
    assert sorted({i["run"] for i in contacts}) == [0, 1, 2, 3] and all(i["object"] == "tank" for i in contacts)
    # The vehicle meets the tank's side about 9 m along the path (10 - 1 m radius, within the perturbation).
    assert all(8.0 <= 10.0 - i["position_m"][0] <= 10.5 for i in contacts), contacts


def test_human_view_histories_and_plot(case, tmp_path):
    npz, fig = tmp_path / "h.npz", tmp_path / "runs.png"
    p = run("simulate", case["scenario"], "--trajectory", case["trajectory"], "--runs", "3", "--history-runs", "0", "2",
            "--history-out", npz, "--plot", fig)
    assert "outcomes: 3 completed" in p.stdout and "real-time factor" in p.stdout and "exec_time_s" in p.stdout
    h = np.load(npz)
    assert list(h["runs"]) == [0, 2]
    t, pos, ref = h["run0/t_s"], h["run0/position_m"], h["run0/reference_position_m"]
    assert pos.shape == (len(t), 3) and ref.shape == (len(t), 3) and h["run2/thrust_n"].shape == (len(h["run2/t_s"]), 8)
    assert np.all(np.diff(t) > 0) and np.max(np.linalg.norm(pos - ref, axis=1)) < 1.0
    assert fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# Two tanks with a 4 m gap, a required station inspection of one of them, a coarse survey: the
# whole pipeline (survey, model, sweep, refine) in about a second.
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
    environment:
      navigation: {fixes_at_inspections: true}
    simulation:
      runs: 4
    """)


@pytest.fixture(scope="module")
def pipeline(tmp_path_factory):
    d = tmp_path_factory.mktemp("gap")
    sc = d / "gap.yaml"
    sc.write_text(GAP)
    run("refine", sc, "--out-dir", d / "refine")
    return sc, d / "refine"


def test_fix_actions_come_from_the_action_table(case, pipeline, tmp_path):
    """A trajectory that a refine.json lists resolves its actions through its model's roadmap.json:
    the fixes follow its inspections. One no refine.json lists has no known inspections (a note
    says so)."""
    sc, out = pipeline
    traj = out / "trajectories" / "P1.json"
    t = _core.motion.Trajectory.load(str(traj))
    roadmap = _core.mapping.Roadmap.load(str(out / "model" / "roadmap.json"))
    inspect = [i for i, n in enumerate(t.action_names)
               if roadmap.actions[roadmap.find_action(n)].kind == _core.mapping.ActionKind.inspect]
    assert inspect == [t.action_names.index("inspect-look")]
    d = strict(run("simulate", sc, "--trajectory", traj, "--json").stdout)
    assert d["fix_actions"] == inspect and d["notes"] == []
    # The same file copied where no refine.json lists it: no fixes, and a note.
    lonely = tmp_path / "P1.json"
    lonely.write_bytes(traj.read_bytes())
    p = run("simulate", sc, "--trajectory", lonely, "--json")
    assert strict(p.stdout)["fix_actions"] == [] and "no refine.json lists this trajectory" in p.stderr
    tm = simulate.trajectory_model(case["trajectory"], case["traj"])
    assert tm.inspections == () and tm.refine_json is None and "no refine.json lists" in tm.note


def test_an_action_the_table_does_not_have_is_bad_input(pipeline, tmp_path):
    import shutil

    sc, out = pipeline
    copy = tmp_path / "refine"
    shutil.copytree(out, copy)
    traj = copy / "trajectories" / "P1.json"
    traj.write_text(traj.read_text().replace('"inspect-look"', '"inspect-elsewhere"'))
    line = one_error(run("simulate", sc, "--trajectory", traj, check=False), cli.EXIT_BAD_INPUT)
    assert "P1.json: actions[" in line and "inspect-elsewhere" in line and "roadmap.json" in line, line


@pytest.mark.parametrize("args, code, fragment", [
    (("--trajectory", "missing.json"), cli.EXIT_BAD_INPUT, "missing.json"),
    (("--trajectory", "{bad}"), cli.EXIT_BAD_INPUT, "bad.json"),
    (("--trajectory", "{traj}", "--runs", "0"), cli.EXIT_USAGE, "--runs"),
    (("--trajectory", "{traj}", "--history-runs", "12"), cli.EXIT_USAGE, "--history-runs"),
    (("--trajectory", "{traj}", "--history-out", "x.npz"), cli.EXIT_USAGE, "--history-runs"),
    (("--trajectory", "{traj}", "--seed", "-1"), cli.EXIT_USAGE, "--seed"),
])
def test_bad_input_exit_codes(case, tmp_path, args, code, fragment):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": "riskplan.trajectory", "version": 1, "plan_id": "X"}))
    args = [a.format(bad=bad, traj=case["trajectory"]) for a in args]
    line = one_error(run("simulate", case["scenario"], *args, check=False), code)
    assert fragment in line, line


def test_bad_scenario_is_bad_input_naming_the_file_and_key(case, tmp_path):
    sc = tmp_path / "s.yaml"
    sc.write_text(MINI.replace("radius_m: 0.5, height_m", "radius_m: -0.5, height_m"))
    line = one_error(run("simulate", sc, "--trajectory", case["trajectory"], check=False), cli.EXIT_BAD_INPUT)
    assert "s.yaml:16:" in line and "environment.perturbations[0].radius_m" in line, line


def test_ctrl_c_stops_the_runs_and_writes_nothing(case, tmp_path):
    out = tmp_path / "never.csv"
    p = subprocess.Popen([sys.executable, "-m", "riskplan", "simulate", str(case["scenario"]), "--trajectory",
                          str(case["trajectory"]), "--runs", "1000000", "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         # a suite started from a background job inherits SIGINT ignored: reset it
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        first = p.stderr.readline()
        assert first.startswith("riskplan: simulate S1.json: ") and "runs" in first, first
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == cli.EXIT_INTERRUPTED, err
    assert "Traceback" not in err and err.strip().splitlines()[-1] == "riskplan: interrupted", err
    assert not out.exists() and not list(tmp_path.glob(".never.csv.*"))
