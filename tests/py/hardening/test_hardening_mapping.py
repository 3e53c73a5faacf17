"""Issue 18's probe cases of the map, model, refine and simulate stages, through the CLI (exit
code and message from cases_mapping.CASES) and the library."""

import os
import signal
import subprocess
import sys
import time

import pytest
import yaml

from cases_mapping import CASES

BY_ID = {c["id"]: c for c in CASES}

# Two tanks, a lawnmower survey from above and a station inspection: a map in about a second.
BASE = """\
schema_version: 2
name: hardening_map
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
"""

# What each scenario case changes in BASE (dotted keys).
SCENARIO_CASES = {
    "map-resolution-centimetre": {"map.resolution_m": 0.01},
    "map-ray-steps": {"sonar.ping_rate_hz": 1000.0, "map.resolution_m": 0.05},
    "map-millions-of-rays": {"sonar.beams": 1000000, "sonar.elevation_rays": 10000},
    "map-ping-rate-1e5": {"sonar.ping_rate_hz": 100000.0},
    "map-resolution-1e9": {"map.resolution_m": 1.0e9},
    "map-resolution-1e-4": {"map.resolution_m": 1.0e-4},
    "map-bounds-exclude-mission": {"map.bounds": [-18.0, -10.0, -20.5, 10.0, 10.0, 0.0]},
    "map-empty": {"sonar.survey": {"kind": "polyline", "points": [[500.0, 0.0, -6.0], [510.0, 0.0, -6.0]]},
                  "sonar.max_range_m": 5.0},
}


def scenario(tmp_path, changes, name="s.yaml"):
    doc = yaml.safe_load(BASE)
    for key, value in changes.items():
        *parents, last = key.split(".")
        d = doc
        for p in parents:
            d = d.setdefault(p, {})
        d[last] = value
    path = tmp_path / name
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def riskplan(*args, **kw):
    return subprocess.run([sys.executable, "-m", "riskplan", *map(str, args)], capture_output=True, text=True,
                          timeout=300, **kw)


def test_every_case_has_a_test_here():
    names = {n for n in globals() if n.startswith("test_")}
    for c in CASES:
        test = c["test"]
        if test.startswith("tests/py/hardening/test_hardening_mapping.py::"):
            name = test.split("::")[1].split("[")[0]
            assert name in names, c
            if "[" in test:
                assert test.split("[")[1].rstrip("]") in {**SCENARIO_CASES, **MAP_CASES}, c


@pytest.mark.parametrize("case_id", sorted(SCENARIO_CASES))
def test_map_refuses_up_front(tmp_path, case_id):
    case = BY_ID[case_id]
    out = tmp_path / "m.ot"
    p = riskplan("map", scenario(tmp_path, SCENARIO_CASES[case_id]), "--out", out, "--no-quality")
    assert p.returncode == case["exit"], p.stderr
    assert case["message"] in p.stderr, p.stderr
    assert "Traceback" not in p.stderr and len(p.stderr.strip().splitlines()) <= 3, p.stderr
    assert not out.exists() and not (tmp_path / "m.json").exists()
    assert [f.name for f in tmp_path.iterdir()] == ["s.yaml"]  # no temporary file left either


def test_survey_budget_matches_the_survey(tmp_path):
    # The estimate's ping count is the survey's own, and its leaves bound the map's.
    from riskplan import model, scenario as sc

    s = sc.load(scenario(tmp_path, {"map.resolution_m": 0.5}))
    b = model.survey_budget(s)
    occupancy, stats = model.build_map(s, quality=False)
    assert b["pings"] == stats["survey"]["pings"] == len(model.survey_poses(s))
    assert b["rays"] == stats["survey"]["rays"]
    assert b["ray_steps"] == b["pings"] * 128 * 60.0 / 0.5
    assert b["leaves"] == pytest.approx(36 * 20 * 20.5 / 0.125)
    assert occupancy.num_free + occupancy.num_occupied <= b["leaves"]
    assert b["memory_gib"] == pytest.approx((b["pings"] * (128 * 58 + 64) + b["leaves"] * 64) / 2**30)


def test_survey_budget_limits_can_be_raised(tmp_path):
    from riskplan import model, scenario as sc

    s = sc.load(scenario(tmp_path, {"map.resolution_m": 0.01}))
    with pytest.raises(model.SurveyBudgetExceeded) as e:
        model.survey_budget(s)
    assert e.value.setting == "map.max_memory_gib" and e.value.limit == 4.0 and e.value.estimate > 4.0
    raised = sc.load(scenario(tmp_path, {"map.resolution_m": 0.01, "map.max_memory_gib": 1000.0}, "raised.yaml"))
    assert model.survey_budget(raised)["memory_gib"] == pytest.approx(e.value.estimate)


def test_ctrl_c_stops_the_map_within_a_second(tmp_path):
    # 100 pings a second: about 29,000 pings whose insertion takes a minute or more; SIGINT a
    # second into it must end the command at the next batch of pings, not after the insertion.
    case = BY_ID["map-sigint-in-insertion"]
    path = scenario(tmp_path, {"sonar.ping_rate_hz": 100.0})
    out = tmp_path / "m.ot"
    # A shell that starts the suite in the background leaves SIGINT ignored; give the child the
    # default disposition, as a terminal does.
    p = subprocess.Popen([sys.executable, "-m", "riskplan", "map", str(path), "--out", str(out), "--no-quality"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        assert "sonar survey" in p.stderr.readline()
        line = p.stderr.readline()
        assert "inserting" in line, line
        time.sleep(1.0)
        assert p.poll() is None
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=120)
        late = time.monotonic() - sent
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == case["exit"], err
    assert err.strip().splitlines()[-1] == case["message"] and "Traceback" not in err, err
    assert late < 10.0, f"the map stopped {late:.1f} s after SIGINT"
    assert not out.exists()


@pytest.fixture(scope="module")
def base_map(tmp_path_factory):
    """BASE's map (.ot) and its map.json, made once."""
    from riskplan import model

    d = tmp_path_factory.mktemp("base_map")
    occupancy, stats = model.build_map(str(scenario(d, {})), quality=False)
    model.save_map(occupancy, stats, d / "m.ot")
    return d


def _set_float(data: bytes, at: int, value: float) -> bytes:
    import struct

    return data[:at] + struct.pack("<f", value) + data[at + 4:]


def _edit_json(path, **changes):
    import json

    doc = json.loads(path.read_text())
    for k, v in changes.items():
        doc[k] = v
    path.write_text(json.dumps(doc))


def _empty_map(d):
    from riskplan import _core

    _core.mapping.OccupancyMap(0.5).save(str(d / "m.ot"))


# How each map case spoils a copy of BASE's map (d holds m.ot and m.json), and the scenario changes.
MAP_CASES = {
    "model-map-other-resolution": (lambda d: None, {"map.resolution_m": 1.0}),
    "model-map-resolution-100x": (lambda d: ((d / "m.ot").write_bytes((d / "m.ot").read_bytes().replace(
        b"\nres 0.5\n", b"\nres 50\n", 1)), _edit_json(d / "m.json", resolution_m=50.0)), {}),
    "model-map-nan-log-odds": (lambda d: (d / "m.ot").write_bytes(_set_float(
        (d / "m.ot").read_bytes(), (d / "m.ot").read_bytes().index(b"\ndata\n") + 6, float("nan"))), {}),
    "model-map-inf-log-odds": (lambda d: (d / "m.ot").write_bytes(_set_float(
        (d / "m.ot").read_bytes(), len((d / "m.ot").read_bytes()) - 5, float("inf"))), {}),
    "model-map-empty": (_empty_map, {}),
    "model-map-bounds-exclude-mission": (lambda d: _edit_json(
        d / "m.json", bounds={"min_m": [-18.0, -10.0, -20.5], "max_m": [10.0, 10.0, 0.0]}), {}),
}


@pytest.mark.parametrize("case_id", sorted(MAP_CASES))
def test_model_refuses_the_map(tmp_path, base_map, case_id):
    import shutil

    case = BY_ID[case_id]
    spoil, changes = MAP_CASES[case_id]
    for f in ("m.ot", "m.json"):
        shutil.copy(base_map / f, tmp_path / f)
    spoil(tmp_path)
    p = riskplan("model", scenario(tmp_path, changes), "--map", tmp_path / "m.ot", "--out-dir", tmp_path / "model")
    assert p.returncode == case["exit"], p.stderr
    assert case["message"] in p.stderr, p.stderr
    assert "Traceback" not in p.stderr and len(p.stderr.strip().splitlines()) <= 2, p.stderr
    assert not (tmp_path / "model").exists() or not any((tmp_path / "model").iterdir())


def test_the_unspoilt_map_gives_a_model(tmp_path, base_map):
    # The same commands on the map as made succeed: the refusals above are the spoiling's.
    p = riskplan("model", scenario(tmp_path, {}), "--map", base_map / "m.ot", "--out-dir", tmp_path / "model")
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "model" / "problem.pddl").is_file()


def test_refine_bounds_the_samples_up_front(tmp_path):
    case = BY_ID["refine-sample-rate-1e9"]
    path = scenario(tmp_path, {"motion.sample_rate_hz": 1.0e9, "sweep.samples": 4})
    p = riskplan("refine", path, "--out-dir", tmp_path / "out")
    assert p.returncode == case["exit"], p.stderr
    assert case["message"] in p.stderr and "samples at sample_rate_hz 1e+09 Hz" in p.stderr, p.stderr
    assert "Traceback" not in p.stderr, p.stderr
    assert not list((tmp_path / "out").glob("trajectories/*.json"))


def _straight_trajectory(s, path):
    """A 20 m straight move 4.75 m deep, above the tanks, refined on a map that knows two long rays
    (every other voxel unknown, counted free)."""
    import numpy as np

    from riskplan import _core, refine

    occ = _core.mapping.OccupancyMap(0.5)
    occ.bounds = ((-30.0, -30.0, -20.0), (30.0, 30.0, 0.0))
    occ.insert_ping((15.25, 0.25, -4.75), np.array([[-24.75, -6.25, -4.75], [-24.75, 6.25, -4.75]]), max_range_m=60.0)
    opts = refine.refine_options(s)
    opts.unknown_space = "free"
    r = _core.motion.Refiner(occ, opts).refine_plan("S1", [_core.motion.ActionSpec.move("move-start-goal",
                                                                                        (10.0, 0.25, -4.75),
                                                                                        (-10.0, 0.25, -4.75))])
    assert r.ok, r.reason
    r.trajectory.save(str(path))


def test_a_diverging_simulation_is_recorded_and_counted_as_failed(tmp_path):
    from riskplan import scenario as sc
    from riskplan import simulate
    from riskplan.pipeline.assess import plan_metrics

    case = BY_ID["simulate-diverging-vehicle"]
    unstable = {"vehicle.mass_kg": 0.001, "vehicle.added_mass": [0.0] * 6, "simulation.runs": 3, "simulation.seed": 2}
    traj = tmp_path / "S1.json"
    _straight_trajectory(sc.load(scenario(tmp_path, {})), traj)
    sim = simulate.simulate(scenario(tmp_path, unstable, "unstable.yaml"), traj, workers=1)
    assert list(sim.outcome) == [case["message"]] * 3
    assert all(t < 5.0 for t in sim.arrays["exec_time_s"])  # ended when it blew up, not at the timeout
    stable = simulate.simulate(scenario(tmp_path, {"simulation.runs": 3, "simulation.seed": 2}, "stable.yaml"), traj,
                               workers=1)
    assert list(stable.outcome) == ["completed"] * 3
    # The stored runs' metrics count a diverged run as a failure (and not as a collision).
    import numpy as np

    runs = {"outcome": np.asarray(sim.outcome), "collided": np.asarray(sim.collided), **sim.arrays}
    m = plan_metrics(runs, alpha=0.05, confidence=0.95, seed=1, bin_width_s=None)
    assert m["completed"] == 0 and m["failure"]["k"] == 3 and m["collision"]["k"] == 0
