"""Plan export (riskplan.export): the riskplan.plan JSON and UUV Simulator's waypoint YAML of a
trajectory refined by riskplan.motion (two moves, a helical inspection, a move, a station's dwell
and a last move), checked against the trajectory itself and the tank-field data's waypoint files."""

import json
import math

import numpy as np
import pytest
import yaml

from riskplan import _core, artifacts, export, refine, scenario

SCENARIO = """\
schema_version: 2
name: export
scene:
  seafloor_z: -20.0
  objects:
    - {name: tank, kind: cylinder, pose: [20.0, 20.0, -16.0, 0.0], inspectable: true, dimensions: {radius: 1.0, height: 8.0}}
mission:
  start: [0.0, 0.0, -12.0, 0.0]
  goal: [-5.0, 25.0, -14.0]
  targets:
    - {name: look, object: tank, pattern: {kind: station, position: [20.0, 17.0, -12.0]}}
"""


@pytest.fixture(scope="module")
def traj(tmp_path_factory):
    s = scenario.loads(SCENARIO)
    occ = _core.mapping.OccupancyMap(0.5)  # one ray across the volume: everything else unknown, counted free
    occ.bounds = ((-30.0, -30.0, -20.0), (30.0, 30.0, 0.0))
    occ.insert_ping((-27.75, -27.75, -19.25), np.array([[27.75, 27.75, -0.75]]), max_range_m=100.0)
    opts = refine.refine_options(s)
    opts.unknown_space = "free"
    helix = _core.motion.HelixSpec(center=[10.0, 14.0, -12.0], radius_m=3.0, turns=2.0, dz_m=-2.0, points=40,
                                   start_angle_rad=-math.pi / 2, speed_mps=0.3)
    h0 = tuple(np.asarray(helix.vertices())[0])
    A = _core.motion.ActionSpec
    r = _core.motion.Refiner(occ, opts).refine_plan("P1", [
        A.move("m1", (0.0, 0.0, -12.0), (10.0, 0.0, -12.0)), A.move("m2", (10.0, 0.0, -12.0), h0),
        A.inspect_helix("h1", helix), A.move("m3", h0, (0.0, 20.0, -14.0)),
        A.inspect_station("st", (0.0, 20.0, -14.0), 5.0), A.move("m4", (0.0, 20.0, -14.0), (-5.0, 25.0, -14.0))])
    assert r.ok, r.reason
    path = tmp_path_factory.mktemp("export") / "P1.json"
    r.trajectory.save(str(path))
    return path


def seg_distance(points, poly):
    """Distance of each point to the polyline ``poly`` (k, 3)."""
    a, b = poly[:-1], poly[1:]
    d = b - a
    l2 = np.maximum((d * d).sum(1), 1e-300)
    out = []
    for q in np.atleast_2d(points):
        u = np.clip(((q - a) * d).sum(1) / l2, 0.0, 1.0)
        out.append(np.linalg.norm(q - (a + u[:, None] * d), axis=1).min())
    return np.array(out)


def test_plan_json_waypoints_follow_the_trajectory(traj):
    t = refine.load_trajectory(traj)
    doc = export.plan_json(traj, source="candidate P1 (test)").document()
    assert (doc["format"], doc["version"], doc["plan_id"], doc["source"]) == ("riskplan.plan", 1, "P1",
                                                                               "candidate P1 (test)")
    assert doc["actions"] == ["m1", "m2", "h1", "m3", "st", "m4"] and doc["duration_s"] == t.duration_s
    pos, act = np.asarray(t.position), np.asarray(t.action)
    np.testing.assert_array_equal(doc["trajectory"]["position"], pos)
    np.testing.assert_array_equal(doc["trajectory"]["t"], t.t)
    wps = doc["waypoints"]
    idx = [w["index"] for w in wps]
    assert idx == sorted(set(idx)) and idx[0] == 0 and idx[-1] == len(pos) - 1
    assert (wps[0]["kind"], wps[-1]["kind"]) == ("start", "end")
    wp = np.array([w["position_m"] for w in wps])
    np.testing.assert_array_equal(wp, pos[idx])  # each waypoint is a sample
    # Every action's last sample is a waypoint.
    ends = [i for i in range(len(pos) - 1) if act[i] != act[i + 1]]
    assert len(ends) == 5 and set(ends) <= set(idx)
    assert all(w["kind"] == "action_end" for w in wps if w["index"] in ends)
    # The polyline through the waypoints is within the tolerance of every sample.
    assert seg_distance(pos, wp).max() <= export.TOLERANCE_M + 1e-12
    # Consecutive waypoints are at most spacing_m of path apart (up to one sample's step).
    s = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(pos, axis=0), axis=1))]
    step = np.diff(s).max()
    assert np.diff(s[idx]).max() <= export.SPACING_M + step + 1e-9
    assert {"spacing", "shape"} <= {w["kind"] for w in wps}
    # Speeds: the nominal one at the sample, and the largest on the way from the previous waypoint.
    speed = np.linalg.norm(np.asarray(t.velocity), axis=1)
    for k in range(1, len(wps)):
        assert wps[k]["speed_mps"] == pytest.approx(speed[idx[k]])
        assert wps[k]["max_forward_speed_mps"] == pytest.approx(speed[idx[k - 1] + 1: idx[k] + 1].max())
    assert doc["max_speed_mps"] == pytest.approx(speed.max())
    # The helix (radius 3 m, 2 turns) needs points all round it: 0.1 m of sagitta allows 0.52 rad a step.
    helix = [w for w in wps if doc["actions"][w["action"]] == "h1"]
    assert len(helix) >= 2 * 2 * math.pi / (2 * math.acos(1 - 0.1 / 3.0))


def test_a_finer_tolerance_gives_more_waypoints(traj):
    coarse = export.waypoints(traj, tolerance_m=0.5, spacing_m=50.0)
    fine = export.waypoints(traj, tolerance_m=0.02, spacing_m=50.0)
    assert len(fine) > len(coarse) >= 7  # at least the ends and the five action ends
    pos = np.asarray(refine.load_trajectory(traj).position)
    assert seg_distance(pos, np.array([w.position for w in fine])).max() <= 0.02 + 1e-12


def test_plan_json_round_trips_through_its_reader(traj, tmp_path):
    path = tmp_path / "P1.plan.json"
    doc = export.write_plan_json(path, traj, source="route R1")
    text = path.read_text()
    assert json.loads(text) == doc.document()
    assert artifacts.read(path, export.PlanFile).document() == doc.document()
    d = json.loads(text)
    d["waypoints"][3]["index"] = 10 ** 6
    path.write_text(json.dumps(d))
    with pytest.raises(ValueError) as e:
        artifacts.read(path, export.PlanFile)
    assert str(e.value).startswith(f"{path}: waypoints[3].index: expected a sample index below ")
    d = json.loads(text)
    d["trajectory"]["heading"] = d["trajectory"]["heading"][:-1]
    path.write_text(json.dumps(d))
    with pytest.raises(ValueError, match="trajectory.heading: expected .* samples \\(as many as t\\)"):
        artifacts.read(path, export.PlanFile)


def test_uuv_yaml_has_the_structure_of_the_shipped_waypoint_files(traj, data_dir):
    text = export.uuv_waypoints_yaml(traj)
    ours = yaml.safe_load(text)
    shipped = yaml.safe_load((data_dir / "tank-field" / "waypoints_bluerov_safest_path.yaml").read_text())
    assert set(ours) == set(shipped) == {"inertial_frame_id", "waypoints"}
    assert ours["inertial_frame_id"] == shipped["inertial_frame_id"] == "world"
    for w in ours["waypoints"]:
        assert set(w) == set(shipped["waypoints"][0])
        assert len(w["point"]) == 3 and all(isinstance(c, (int, float)) for c in w["point"])
        assert isinstance(w["max_forward_speed"], (int, float)) and w["use_fixed_heading"] is False
        assert w["heading"] == 0
    # The same layout line by line as the shipped file (after our header comment).
    layout = [ln.split(":")[0] for ln in text.splitlines()[1:8]]
    assert layout == [ln.split(":")[0] for ln in
                      (data_dir / "tank-field" / "waypoints_bluerov_safest_path.yaml").read_text().splitlines()[:7]]


def test_uuv_waypoints_lie_on_the_trajectory_with_speeds_it_flies(traj):
    t = refine.load_trajectory(traj)
    pos = np.asarray(t.position)
    w = yaml.safe_load(export.uuv_waypoints_yaml(traj))["waypoints"]
    pts = np.array([x["point"] for x in w], dtype=float)
    assert seg_distance(pts, pos).max() < 1e-3  # on the path, to the millimetre the file is written to
    assert np.abs(pts[0] - pos[0]).max() <= 5e-4 and np.abs(pts[-1] - pos[-1]).max() <= 5e-4
    assert not (np.abs(np.diff(pts, axis=0)).max(axis=1) == 0).any()  # the station's dwell gives no repeat
    speeds = np.array([x["max_forward_speed"] for x in w])
    top = np.linalg.norm(np.asarray(t.velocity), axis=1).max()
    assert speeds.max() <= top and speeds.min() >= export.MIN_SPEED_MPS
    assert speeds.max() == pytest.approx(top, abs=1e-3) and speeds.min() <= 0.3 + 1e-9  # the helix at 0.3 m/s
    assert len(w) == len(export.waypoints(traj)) - 1  # the station's end repeats the move's


def test_export_plan_writes_both_files_and_bad_input_is_named(traj, tmp_path):
    j, y = export.export_plan(traj, tmp_path / "plan", source="candidate P1")
    assert j.endswith("P1.plan.json") and y.endswith("waypoints_P1.yaml")
    assert json.loads(open(j).read())["plan_id"] == "P1" and yaml.safe_load(open(y).read())["waypoints"]
    with pytest.raises(ValueError, match="tolerance_m must be a finite number > 0, got 0"):
        export.waypoints(traj, tolerance_m=0)
    with pytest.raises(ValueError, match="spacing_m must be a finite number > 0, got nan"):
        export.waypoints(traj, spacing_m=float("nan"))
    with pytest.raises(ValueError, match="min_speed_mps must be a finite number > 0"):
        export.uuv_waypoints_yaml(traj, min_speed_mps=-1)
    with pytest.raises(TypeError, match="expected a riskplan._core.motion.Trajectory or the path"):
        export.plan_json(42, source="x")
    with pytest.raises(OSError, match="missing.json: cannot open"):
        export.plan_json(tmp_path / "missing.json", source="x")
