"""``riskplan refine`` from Python: the DESIGN §5 fields (refine.json, docs/formats.md), the
trajectory files (DESIGN §4) and their JSON round trip, the same trajectories from a saved model,
and failures reported per plan."""

import json
import subprocess
import sys

import numpy as np
import pytest

from riskplan import _core, refine, scenario


def _run(*args, check=True):
    r = subprocess.run([sys.executable, "-m", "riskplan", *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"riskplan {' '.join(map(str, args))} failed ({r.returncode}): {r.stderr}")
    return r


@pytest.fixture(scope="module")
def full_run(repo, tmp_path_factory):
    """The whole pipeline (survey, model, sweep, refine) on the default scenario, once."""
    out = tmp_path_factory.mktemp("refine")
    r = _run("refine", repo / "scenarios" / "tank_field.yaml", "--out-dir", out, "--json")
    return json.loads(r.stdout), out


def trajectory(out, plan):
    """A plan's trajectory file: refine.json's paths are relative to its folder."""
    return out / plan["trajectory"]


def test_refine_cli_fields(full_run):
    d, out = full_run
    assert {"plans", "timings"} <= d.keys()
    assert {"map_s", "model_s", "sweep_s", "setup_s", "refine_s", "total_s"} <= d["timings"].keys()
    assert len(d["plans"]) >= 2
    for p in d["plans"]:
        assert {"id", "actions", "low_level_length_m", "duration_s", "min_clearance_m", "trajectory"} <= p.keys()
        assert p["ok"], p["reason"]
        assert p["actions"] and all(a.startswith("(move-") or a.startswith("(inspect-") for a in p["actions"])
        straight = sum(a["straight_length_m"] for a in p["action_reports"] if a["kind"] == "move")
        assert p["low_level_length_m"] > straight
        # Never faster than the vehicle's top speed, and at least the moves' lengths at that speed.
        assert p["duration_s"] > p["low_level_length_m"] / 0.7
        assert p["min_clearance_m"] >= 0.4 + 0.1 - 0.26  # radius + margin, less half a voxel of the clearance estimate
        assert (out / "trajectories" / f"{p['id']}.json").exists()
        assert p["trajectory"] == f"trajectories/{p['id']}.json"
    # --json prints refine.json; the stages refine ran saved their artifacts beside it.
    assert json.loads((out / "refine.json").read_text()) == d
    assert (d["format"], d["version"], d["candidates"], d["model"], d["map"]) == \
        ("riskplan.refine", 1, "candidates.json", "model/model.json", "map.ot")
    for name in ("map.ot", "map.json", "candidates.json", "model/model.json", "model/roadmap.json"):
        assert (out / name).exists(), name


def test_trajectory_file_and_round_trip(full_run):
    d, out = full_run
    p = d["plans"][0]
    raw = json.loads(trajectory(out, p).read_text())
    n = len(raw["t"])
    assert raw["plan_id"] == p["id"]
    for key in ("position", "velocity", "heading", "action"):
        assert len(raw[key]) == n, key
    tr = refine.load_trajectory(trajectory(out, p))
    assert len(tr) == n
    assert tr.position.shape == (n, 3) and tr.velocity.shape == (n, 3)
    assert tr.t.dtype == np.float64 and tr.action.dtype == np.int32
    assert not tr.position.flags.writeable
    np.testing.assert_array_equal(tr.position, np.array(raw["position"]))
    np.testing.assert_array_equal(tr.t, np.array(raw["t"]))
    assert tr.length_m == pytest.approx(p["low_level_length_m"], rel=0, abs=0)
    assert list(tr.action_names) == [a.strip("()") for a in p["actions"]]
    # Every action of the plan has samples, in order.
    assert list(np.unique(tr.action)) == list(range(len(p["actions"])))
    assert np.all(np.diff(tr.action) >= 0)
    back = _core.motion.Trajectory.from_json(tr.to_json())
    np.testing.assert_array_equal(back.velocity, tr.velocity)
    np.testing.assert_array_equal(back.heading, tr.heading)
    assert back.to_json() == tr.to_json()
    # Sampled at the scenario's rate; speed within the vehicle's limit.
    assert np.allclose(np.diff(tr.t)[:-1], 0.1)
    assert np.linalg.norm(tr.velocity, axis=1).max() <= 0.7 + 1e-9


def test_trajectories_are_collision_free_in_the_map(full_run):
    """Independent of the refiner (FCL and its grid): every voxel whose cube comes within the
    vehicle radius + margin of a sample, or of points between samples a quarter voxel apart, is
    looked up in the OctoMap and must not be occupied."""
    d, out = full_run
    occupancy = _core.mapping.OccupancyMap.load(str(out / "map.ot"))
    res = occupancy.resolution
    radius = d["options"]["vehicle_radius_m"] + d["options"]["margin_m"]
    k = np.arange(-2, 3)
    offsets = np.stack(np.meshgrid(k, k, k, indexing="ij"), -1).reshape(-1, 3)
    for p in d["plans"]:
        pos = refine.load_trajectory(trajectory(out, p)).position
        steps = np.maximum(1, np.ceil(np.linalg.norm(np.diff(pos, axis=0), axis=1) / (res / 4))).astype(int)
        pts = np.concatenate([pos[i] + np.outer(np.arange(n) / n, pos[i + 1] - pos[i]) for i, n in enumerate(steps)]
                             + [pos[-1:]])
        cells = np.floor(pts / res)[:, None, :] + offsets[None, :, :]  # voxel indices around each point
        lo = cells * res
        nearest = np.clip(pts[:, None, :], lo, lo + res)
        near = np.linalg.norm(nearest - pts[:, None, :], axis=2) < radius
        centres = np.ascontiguousarray((cells[near] + 0.5) * res)
        states = np.asarray(occupancy.state(centres))
        assert not np.any(states == int(_core.mapping.VoxelState.occupied)), p["id"]
        assert len(centres) > len(pts)


def test_refine_from_a_model_dir_gives_the_same_trajectories(repo, full_run, tmp_path):
    d, out = full_run
    r = _run("refine", repo / "scenarios" / "tank_field.yaml", "--model-dir", out / "model", "--map", out / "map.ot",
             "--out-dir", tmp_path, "--json")
    e = json.loads(r.stdout)
    assert [p["id"] for p in e["plans"]] == [p["id"] for p in d["plans"]]
    assert e["timings"]["model_s"] == 0.0
    for p, q in zip(d["plans"], e["plans"]):
        assert p["actions"] == q["actions"]
        a, b = refine.load_trajectory(trajectory(out, p)), refine.load_trajectory(trajectory(tmp_path, q))
        np.testing.assert_array_equal(a.position, b.position)


def test_refine_with_a_map_builds_the_model(repo, full_run, tmp_path):
    d, out = full_run
    r = _run("refine", repo / "scenarios" / "tank_field.yaml", "--map", out / "map.ot", "--out-dir", tmp_path, "--json")
    e = json.loads(r.stdout)
    assert (tmp_path / "model" / "roadmap.json").exists() and not (tmp_path / "map.ot").exists()
    assert (tmp_path / e["map"]).resolve() == (out / "map.ot").resolve()
    for p, q in zip(d["plans"], e["plans"]):
        np.testing.assert_array_equal(refine.load_trajectory(trajectory(out, p)).velocity,
                                      refine.load_trajectory(trajectory(tmp_path, q)).velocity)


def test_unrefinable_actions_are_reported_per_plan(repo, full_run, tmp_path):
    d, out = full_run
    # A margin that leaves the large tank's inspection waypoint (1 m from the tank) blocked.
    s = scenario.load(repo / "scenarios" / "tank_field.yaml").to_dict()
    s["motion"]["margin_m"] = 0.7
    path = tmp_path / "wide.yaml"
    scenario.dump(scenario.from_dict(s, source=str(path), base_dir=str(repo / "scenarios")), path)
    r = _run("refine", path, "--model-dir", out / "model", "--map", out / "map.ot", "--out-dir", tmp_path / "o", "--json",
             check=False)
    assert r.returncode == 3, r.stderr  # no plan refined: infeasible (docs/cli.md, exit codes)
    e = json.loads(r.stdout)
    assert len(e["plans"]) == len(d["plans"])  # every plan reported
    for p in e["plans"]:
        assert not p["ok"] and p["trajectory"] is None and p["duration_s"] is None
        assert p["actions"][p["failed_action"]] == "(move-start-lg_tank)"
        assert "move-start-lg_tank" in p["reason"] and "not free" in p["reason"]
        assert p["action_reports"][-1]["reason"]
    human = _run("refine", path, "--model-dir", out / "model", "--map", out / "map.ot", "--out-dir", tmp_path / "o",
                 check=False)
    assert human.returncode == 3 and "move-start-lg_tank" in human.stdout


def test_bad_input_is_one_line_error(repo, full_run, tmp_path):
    r = _run("refine", repo / "scenarios" / "tank_field.yaml", "--model-dir", tmp_path / "missing", "--map",
             tmp_path / "none.ot", "--out-dir", tmp_path, check=False)
    assert r.returncode == 4
    assert str(tmp_path / "missing" / "model.json") in r.stderr and "riskplan model" in r.stderr
    assert r.stderr.startswith("riskplan: error:") and len(r.stderr.strip().splitlines()) == 1
    s = scenario.load(repo / "scenarios" / "tank_field.yaml")
    roadmap = refine.load_roadmap(full_run[1] / "model" / "roadmap.json")
    with pytest.raises(ValueError, match="'\\(move-nowhere-else\\)' is not in the roadmap's action table"):
        refine.plan_actions(s, roadmap, ["(move-nowhere-else)"])
    with pytest.raises(ValueError, match="planner"):
        _core.motion.RefineOptions(planner="dijkstra")
    with pytest.raises(TypeError, match="radius"):
        _core.motion.RefineOptions(radius=1.0)
