"""Scenario files: the default tank field, round trips, every kind of error (with its place in
the file), integers within their C++ types, schema versions and removed keys, composite
transforms, the JSON Schema and key reference generated from the models, and the
scaled-scenario generator."""

import itertools
import json
import math
import os
import re
import textwrap
import xml.etree.ElementTree as ET

import pytest

from riskplan import scenario as S
from riskplan import scenario_gen as G


@pytest.fixture(scope="module")
def tank_field_yaml(repo):
    return repo / "scenarios" / "tank_field.yaml"


@pytest.fixture(scope="module")
def tf(tank_field_yaml):
    return S.load(tank_field_yaml)


# A small valid scenario whose line numbers the error tests rely on (line 1 is "name: mini").
MINI = textwrap.dedent("""\
    name: mini
    scene:
      seafloor_z: -20.0
      objects:
        - name: tank
          kind: cylinder
          pose: [0.0, 0.0, -16.0, 0.0]
          inspectable: true
          dimensions: {radius: 1.0, height: 8.0}
    mission:
      start: [10.0, 0.0, -15.0, 0.0]
      goal: [-10.0, 0.0, -15.0]
      targets:
        - name: look
          object: tank
          pattern: {kind: station, position: [4.0, 0.0, -15.0]}
    map:
      resolution_m: 0.5
      unknown_space: risk
    """)


def _error(text, source="mini.yaml"):
    with pytest.raises(S.ScenarioError) as ei:
        S.loads(text, source=source)
    return ei.value


def _assert_names(e, key, value_text, expected_text, line):
    msg = str(e)
    assert e.key == key
    assert e.line == line
    assert isinstance(e, ValueError)
    assert msg.startswith(f"mini.yaml:{line}:"), msg
    assert key in msg, msg
    assert value_text in msg, msg
    assert expected_text in msg, msg
    assert e.path == "mini.yaml"


# --- the default scenario ------------------------------------------------------------------------


def test_tank_field_objects_and_poses(tf):
    names = [o.name for o in tf.scene.objects]
    assert names == ["large_vertical_tank", "platform", "horizontal_tank_pair", "vertical_tank_quad",
                     "large_vertical_tank_clone", "small_vertical_tank", "shipping_container",
                     "rust_pipe", "industrial_pipes", "oil_drum"]
    assert tf.scene.seafloor_z == -20.0
    pose = {o.name: o.pose for o in tf.scene.objects}
    assert pose["large_vertical_tank"] == S.Pose(20.0, 7.0, -19.0, 3.14)
    assert pose["platform"] == S.Pose(0.0, -20.0, -19.0, 0.0)
    assert pose["horizontal_tank_pair"] == S.Pose(0.0, 20.0, -20.0, -1.57)
    assert pose["vertical_tank_quad"] == S.Pose(-20.0, 0.0, -20.0, 1.57)
    assert pose["large_vertical_tank_clone"] == S.Pose(-30.0, -10.5, -19.0, 3.14)
    assert pose["small_vertical_tank"] == S.Pose(-30.0, 0.0, -20.0, 0.0)
    inspectable = {o.name for o in tf.scene.objects if o.inspectable}
    assert inspectable == set(names[:6])
    assert tf.mission.start == S.Pose(20.0, 0.0, -13.0, 1.5708)
    assert tf.vehicle.name == "bluerov2_heavy"


def test_tank_field_poses_match_world_file(tf, data_dir):
    world = ET.parse(data_dir / "tank-field" / "gas_infrastructure.world").getroot()
    poses = {}
    for inc in world.iter("include"):
        n = inc.find("name")
        if n is not None and inc.find("pose") is not None:
            poses[n.text.strip()] = [float(x) for x in inc.find("pose").text.split()]
    checked = 0
    for o in tf.scene.objects:
        if o.name in poses:
            x, y, z, _roll, _pitch, yaw = poses[o.name]
            assert (o.pose.x, o.pose.y, o.pose.z, o.pose.yaw) == (x, y, z, yaw), o.name
            checked += 1
    assert checked == 7  # the six structures and the container have names in the world file


def test_tank_field_targets(tf):
    t = {x.name: x for x in tf.mission.targets}
    assert list(t) == ["lg_tank", "platform", "tank_pairs", "quad_tank", "lg_tank_clone", "sm_tank"]
    lg, sm = t["lg_tank"].pattern, t["sm_tank"].pattern
    assert isinstance(lg, S.HelixPattern) and isinstance(sm, S.HelixPattern)
    assert (lg.center, lg.radius_m, lg.turns, lg.dz_m, lg.points) == ((20.0, 7.0, -13.0), 4.0, 4.0, -3.0, 50)
    assert (sm.center, sm.radius_m, sm.turns, sm.dz_m, sm.points) == ((-30.0, 0.0, -17.0), 2.0, 3.0, 3.0, 50)
    assert sm.speed_mps == 0.5 and lg.speed_mps <= tf.vehicle.max_speed_mps
    assert [x.name for x in tf.mission.targets if x.required] == ["lg_tank", "sm_tank"]
    assert t["quad_tank"].object == "vertical_tank_quad"
    pts = lg.waypoints()
    assert len(pts) == 50 and pts[0] == pytest.approx((20.0, 3.0, -13.0), abs=1e-3)
    assert pts[-1][2] == pytest.approx(-16.0)
    assert lg.length() == pytest.approx(4 * math.sqrt((3 / 4) ** 2 + (2 * math.pi * 4) ** 2))
    assert tf.mission.goal == (-26.0, 0.0, -14.0)
    assert [w.name for w in tf.roadmap.critical_waypoints] == \
        ["sm_tank_right", "quad_passage", "quad_clone_gap", "sm_tank_left"]
    assert len(tf.waypoint_names()) == 12
    # The helices clear their tanks (1.5 m and 1 m), the critical waypoints are critical.
    assert min(S.clearance(tf, p, seafloor=False)[0] for p in lg.waypoints()) == pytest.approx(1.5)
    assert min(S.clearance(tf, p, seafloor=False)[0] for p in sm.waypoints()) == pytest.approx(1.0)
    for w in tf.roadmap.critical_waypoints:
        d, _ = S.clearance(tf, w.position)
        assert tf.roadmap.vehicle_radius_m < d < tf.roadmap.critical_clearance_m, w.name


def test_tank_field_quad_passage_is_narrow(tf):
    tanks = [p for p in S.scene_spec(tf) if p.object == "vertical_tank_quad" and p.kind == "cylinder"]
    assert len(tanks) == 4
    gaps = sorted(math.hypot(a.center[0] - b.center[0], a.center[1] - b.center[1]) - a.radius - b.radius
                  for a, b in itertools.combinations(tanks, 2))
    assert gaps[:4] == pytest.approx([2.5] * 4)  # neighbours; the diagonals are wider
    assert 2.0 <= gaps[0] <= 3.0
    # The passage along y = 0 is open: a point in its middle has 1.25 m to both tanks.
    d, who = S.clearance(tf, (-20.0, 0.0, -17.0), seafloor=False)
    assert who == "vertical_tank_quad" and d == pytest.approx(math.hypot(2.75, 2.75) - 1.5, abs=0.01)


def test_tank_field_other_sections(tf):
    assert tf.sonar.horizontal_fov_deg == 90 and tf.sonar.vertical_fov_deg == 20 and tf.sonar.beams == 512
    assert tf.sonar.range_noise_sigma_m == 0.027
    assert isinstance(tf.sonar.survey, S.LawnmowerSurvey)
    assert tf.map.resolution_m == 0.5 and tf.map.unknown_space == "risk"
    assert (tf.model.collision, tf.model.recovery_cost_s, tf.model.cost_unit_s) == ("recovery", 60.0, 60.0)
    assert tf.sweep.gamma_range == (0.4, 1.0)
    # The navigation error the roadmap assumes is what schema 1 derived from the simulated
    # vehicle's: 0.05 m in depth, correlated over 30 s at the slow speed of 0.2 m/s.
    assert tf.roadmap.nav_vertical_sigma_m == 0.05
    assert tf.roadmap.nav_correlation_length_m == 30.0 * tf.vehicle.slow_speed_mps == 6.0
    assert tf.vehicle.slow_speed_mps <= tf.vehicle.cruise_speed_mps <= tf.vehicle.max_speed_mps


def test_minimal_file_takes_documented_defaults():
    s = S.loads(MINI)
    assert s.schema_version == 2 and s.description == ""
    assert s.sonar == S.SonarConfig()
    assert (s.sonar.horizontal_fov_deg, s.sonar.vertical_fov_deg, s.sonar.beams, s.sonar.min_range_m,
            s.sonar.max_range_m, s.sonar.dropout_grazing) == (90.0, 20.0, 512, 1.0, 60.0, 0.95)
    assert isinstance(s.sonar.survey, S.ApproachSurvey)
    assert s.survey_points() == [(10.0, 0.0, -15.0), (4.0, 0.0, -15.0), (-10.0, 0.0, -15.0)]
    assert s.map.resolution_m == 0.5 and s.map.bounds is None
    assert s.model.collision == "recovery" and s.model.recovery_cost_s == 60.0 and s.model.cost_unit_s == 60.0
    assert s.sweep.gamma_range == (0.4, 1.0) and s.sweep.samples == 100
    assert s.vehicle == S.VehicleConfig() and s.motion == S.MotionConfig() and s.roadmap == S.RoadmapConfig()
    t = s.mission.targets[0]
    assert t.required and t.pattern == S.StationPattern(kind="station", position=(4.0, 0.0, -15.0), dwell_s=10.0)


# --- round trip -------------------------------------------------------------------------------


def test_round_trip(tf, tmp_path):
    out = tmp_path / "copy.yaml"
    S.dump(tf, out)
    back = S.load(out)
    assert back == tf
    assert back.to_dict() == tf.to_dict()
    assert S.from_dict(tf.to_dict()) == tf
    S.dump(back, out)
    assert out.read_text() == S.dumps(tf)
    assert sorted(os.listdir(tmp_path)) == ["copy.yaml"]  # no temporary file left behind
    d = tf.to_dict()
    assert list(d)[:3] == ["schema_version", "name", "description"]
    assert d["scene"]["objects"][0]["pose"] == [20.0, 7.0, -19.0, 3.14]


def test_dump_replaces_atomically(tf, tmp_path):
    out = tmp_path / "s.yaml"
    out.write_text("old")
    S.dump(tf, out)
    assert S.load(out) == tf


def test_round_trip_other_variants(tmp_path):
    text = MINI.replace("map:\n  resolution_m: 0.5\n", textwrap.dedent("""\
        sonar:
          survey: {kind: polyline, points: [[10, 0, -15], [0, 8, -15]], speed_mps: 0.4}
        model:
          collision: dead_end
        map:
          resolution_m: 0.5
        """))
    s = S.loads(text)
    assert s.model.collision == "dead_end"
    assert "recovery_cost_s" not in s.to_dict()["model"]  # it has no meaning for a dead end
    S.dump(s, tmp_path / "v.yaml")
    assert S.load(tmp_path / "v.yaml") == s


# --- errors -----------------------------------------------------------------------------------


def test_error_unknown_top_level_key():
    e = _error(MINI + "colour: blue\n")
    _assert_names(e, "colour", "'colour'", "expected one of the keys schema_version, name, description, scene, mission", 20)


def test_error_unknown_nested_key():
    e = _error(MINI.replace("      inspectable: true\n", "      inspectable: true\n      colour: red\n"))
    _assert_names(e, "scene.objects[0].colour", "'colour'", "expected one of the keys name, kind, pose", 9)
    e = _error(MINI.replace("{radius: 1.0, height: 8.0}", "{radius: 1.0, height: 8.0, radus: 2}"))
    _assert_names(e, "scene.objects[0].dimensions.radus", "'radus'", "did you mean 'radius'", 9)


def test_error_wrong_type():
    e = _error(MINI.replace("resolution_m: 0.5", "resolution_m: fine"))
    _assert_names(e, "map.resolution_m", "'fine'", "expected a number in (0, 10]", 18)
    e = _error(MINI.replace("inspectable: true", "inspectable: 1"))
    _assert_names(e, "scene.objects[0].inspectable", "got 1", "expected true or false", 8)
    e = _error(MINI.replace("goal: [-10.0, 0.0, -15.0]", "goal: [-10.0, 0.0]"))
    _assert_names(e, "mission.goal", "[-10.0, 0.0]", "a list of 3 numbers", 12)


def test_error_out_of_range():
    e = _error(MINI.replace("{radius: 1.0, height: 8.0}", "{radius: -1, height: 8.0}"))
    _assert_names(e, "scene.objects[0].dimensions.radius", "got -1", "expected a number > 0", 9)
    e = _error(MINI + "sweep: {gamma_range: [0.9, 0.5]}\n")
    _assert_names(e, "sweep.gamma_range", "[0.9, 0.5]", "0 < lo < hi <= 1", 20)
    e = _error(MINI + "vehicle: {max_speed_mps: 0.5}\n")
    _assert_names(e, "vehicle.cruise_speed_mps", "0.6", "a speed <= max_speed_mps (0.5)", 20)
    e = _error(MINI + "roadmap: {critical_clearance_m: 0.5}\n")
    _assert_names(e, "roadmap.critical_clearance_m", "0.5",
                  "a clearance > roadmap.vehicle_radius_m + motion.margin_m (0.5 m)", 20)


def test_error_missing_required_key():
    e = _error(MINI.replace("  seafloor_z: -20.0\n", ""))
    assert e.value is None
    _assert_names(e, "scene.seafloor_z", "missing required key", "expected a number", 2)
    e = _error(MINI.replace("      dimensions: {radius: 1.0, height: 8.0}\n", ""))
    _assert_names(e, "scene.objects[0].dimensions", "missing required key", "radius, height, axis", 5)


def test_error_bad_enum():
    e = _error(MINI.replace("unknown_space: risk", "unknown_space: maybe"))
    _assert_names(e, "map.unknown_space", "'maybe'", "one of 'risk', 'free', 'occupied'", 19)
    e = _error(MINI.replace("kind: cylinder", "kind: cone"))
    _assert_names(e, "scene.objects[0].kind", "'cone'", "'cylinder', 'box', 'sphere', 'capsule', 'mesh', 'composite'", 6)
    e = _error(MINI.replace("{kind: station,", "{kind: orbit,"))
    _assert_names(e, "mission.targets[0].pattern.kind", "'orbit'", "'helix', 'station'", 16)


def test_error_yaml_syntax_with_line():
    e = _error(MINI.replace("goal: [-10.0, 0.0, -15.0]", "goal: [-10.0, 0.0, -15.0"))
    assert e.line == 13 and e.key == ""
    assert str(e).startswith("mini.yaml:13:") and "YAML syntax error" in str(e)
    e = _error(MINI.replace("  resolution_m: 0.5\n", "  resolution_m: 0.5\n  resolution_m: 1.0\n"))
    _assert_names(e, "map.resolution_m", "duplicate key", "line 18", 19)


def test_error_references_and_geometry():
    e = _error(MINI.replace("object: tank", "object: tnak"))
    _assert_names(e, "mission.targets[0].object", "'tnak'", "the name of a scene object (tank)", 15)
    e = _error(MINI.replace("inspectable: true", "inspectable: false"))
    _assert_names(e, "mission.targets[0].object", "'tank'", "an inspectable object", 15)
    e = _error(MINI.replace("position: [4.0, 0.0, -15.0]", "position: [0.5, 0.0, -15.0]"))
    _assert_names(e, "mission.targets[0].pattern.position", "[0.5, 0.0, -15.0]", "inside 'tank'", 16)
    e = _error(MINI.replace("goal: [-10.0, 0.0, -15.0]", "goal: [-10.0, 0.0, -25.0]"))
    _assert_names(e, "mission.goal", "[-10.0, 0.0, -25.0]", "between the seafloor (z = -20)", 12)
    e = _error(MINI.replace("name: look", "name: start"))
    _assert_names(e, "mission.targets[0].name", "'start'", "other than 'start' and 'goal'", 14)
    e = _error(MINI.replace("name: look", "name: tank_side") + "roadmap: {critical_waypoints: [{name: Tank_Side, position: [0, 5, -15]}]}\n")
    _assert_names(e, "roadmap.critical_waypoints[0].name", "'Tank_Side'", "mission.targets[0].name is 'Tank_Side'", 20)
    e = _error(MINI + "mission: {}\n")
    _assert_names(e, "mission", "duplicate key", "line 10", 20)


def test_error_without_file_positions():
    d = S.loads(MINI).to_dict()
    d["sonar"]["beams"] = 0
    with pytest.raises(S.ScenarioError) as ei:
        S.from_dict(d)
    assert ei.value.key == "sonar.beams" and ei.value.line is None
    assert str(ei.value) == "<dict>: sonar.beams: expected an integer in [1, 1000000], got 0"


def test_load_names_the_file(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text(MINI.replace("resolution_m: 0.5", "resolution_m: 0"))
    with pytest.raises(S.ScenarioError) as ei:
        S.load(p)
    assert ei.value.path == str(p) and str(ei.value).startswith(f"{p}:18:")


# --- composite transforms -----------------------------------------------------------------------


COMPOSITE = textwrap.dedent("""\
    name: comp
    scene:
      seafloor_z: -30.0
      objects:
        - name: rig
          kind: composite
          pose: [10.0, 5.0, -20.0, 1.5707963267948966]
          parts:
            - {name: pipe, kind: cylinder, pose: [2.0, 0.0, 1.0, 0.0], dimensions: {radius: 0.5, height: 4.0, axis: x}}
            - name: arm
              kind: composite
              pose: [0.0, 3.0, 0.0, 1.5707963267948966]
              parts:
                - {name: block, kind: box, pose: [1.0, 0.0, 0.5, 0.1], dimensions: {size: [2.0, 1.0, 0.5]}}
                - {name: rod, kind: capsule, pose: [0.0, 1.0, 0.0, 0.0], dimensions: {radius: 0.2, length: 2.0, axis: y}}
            - {name: ball, kind: sphere, pose: [0.0, 0.0, 3.0, 0.0], dimensions: {radius: 1.0}}
        - name: post
          kind: box
          pose: [-5.0, 0.0, -25.0, 0.5]
          inspectable: true
          dimensions: {size: [1.0, 2.0, 3.0]}
    mission:
      start: [30.0, 0.0, -10.0, 0.0]
      goal: [-20.0, 0.0, -10.0]
      targets:
        - {name: look, object: post, pattern: {kind: station, position: [-5.0, 5.0, -25.0]}}
    """)


def test_composite_transforms():
    s = S.loads(COMPOSITE)
    prims = {p.part or p.object: p for p in S.scene_spec(s)}
    assert set(prims) == {"pipe", "arm/block", "arm/rod", "ball", "post"}
    pipe = prims["pipe"]
    # Parent yaw 90 deg: local +x becomes world +y.
    assert pipe.kind == "cylinder" and pipe.object == "rig"
    assert pipe.center == pytest.approx((10.0, 7.0, -19.0))
    assert pipe.axis == pytest.approx((0.0, 1.0, 0.0))
    assert (pipe.radius, pipe.height) == (0.5, 4.0)
    # The arm sits at (10 - 3, 5, -20) with yaw 180 deg; its block at local x = 1 lands at x = 6.
    block = prims["arm/block"]
    assert block.center == pytest.approx((6.0, 5.0, -19.5))
    assert block.yaw == pytest.approx(math.pi + 0.1)
    assert block.half_extents == (1.0, 0.5, 0.25)
    rod = prims["arm/rod"]
    assert rod.center == pytest.approx((7.0, 4.0, -20.0))
    assert sorted([rod.p0, rod.p1]) == [pytest.approx((7.0, 3.0, -20.0)), pytest.approx((7.0, 5.0, -20.0))]
    assert prims["ball"].center == pytest.approx((10.0, 5.0, -17.0))
    post = prims["post"]
    assert post.part == "" and post.center == (-5.0, 0.0, -25.0) and post.yaw == 0.5
    # Signed distances against the hand-computed geometry.
    assert block.signed_distance((6.0, 5.0, -19.5)) == pytest.approx(-0.25)
    assert pipe.signed_distance((10.0, 7.0, -17.5)) == pytest.approx(1.0)
    assert rod.signed_distance((7.0, 6.0, -20.0)) == pytest.approx(0.8)
    assert prims["ball"].aabb() == ((9.0, 4.0, -18.0), (11.0, 6.0, -16.0))


def test_tank_field_composite_positions(tf):
    prims = {(p.object, p.part): p for p in S.scene_spec(tf)}
    c, s_ = math.cos(1.57), math.sin(1.57)
    ne = prims[("vertical_tank_quad", "tank_ne")]
    assert ne.center == pytest.approx((-20.0 + 2.75 * c - 2.75 * s_, 2.75 * s_ + 2.75 * c, -16.0))
    body = prims[("large_vertical_tank", "body")]
    assert body.center == pytest.approx((20.0, 7.0, -14.0)) and body.axis == (0.0, 0.0, 1.0)
    tank_a = prims[("horizontal_tank_pair", "tank_a")]
    c2, s2 = math.cos(-1.57), math.sin(-1.57)
    assert tank_a.center == pytest.approx((-2.0 * s2, 20.0 + 2.0 * c2, -18.0))
    assert tank_a.kind == "capsule" and tank_a.axis == pytest.approx((c2, s2, 0.0))
    assert len(S.scene_spec(tf)) == sum(len(o.parts) for o in tf.scene.objects)


def test_mesh_object(tmp_path):
    (tmp_path / "block.obj").write_text("v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 3\nf 1 2 3\nf 1 3 4\n")
    mesh = ("    - name: wreck\n"
            "      kind: mesh\n"
            "      pose: [20.0, -10.0, -28.0, 0.0]\n"
            "      dimensions: {path: block.obj, scale: 2.0}\n")
    text = COMPOSITE.replace("\nmission:", "\n" + mesh + "mission:")
    p = tmp_path / "m.yaml"
    p.write_text(text)
    s = S.load(p)
    mesh = [q for q in S.scene_spec(s) if q.kind == "mesh"][0]
    assert mesh.path == str(tmp_path / "block.obj")
    assert mesh.aabb() == ((20.0, -10.0, -28.0), (24.0, -8.0, -22.0))
    sub = tmp_path / "sub"
    sub.mkdir()
    S.dump(s, sub / "m.yaml")  # relative mesh paths follow the file
    assert S.load(sub / "m.yaml").scene.objects[-1].dimensions.path == os.path.join("..", "block.obj")
    p.write_text(text.replace("block.obj", "nothere.obj"))
    with pytest.raises(S.ScenarioError) as ei:
        S.load(p)
    assert ei.value.key == "scene.objects[2].dimensions.path" and "an existing mesh file" in str(ei.value)


def test_readme_documents_every_key(repo):
    readme = (repo / "scenarios" / "README.md").read_text()
    assert S.schema_reference() in readme, "regenerate the key reference in scenarios/README.md"


# --- generator --------------------------------------------------------------------------------


@pytest.mark.parametrize("waypoints,critical", [(3, 0), (6, 3), (20, 6), (50, 15), (100, 35)])
def test_generator_counts(waypoints, critical):
    s = G.generate_for_counts(waypoints, critical, seed=7)
    assert len(s.waypoint_names()) == waypoints
    assert len(s.roadmap.critical_waypoints) == critical
    assert len(s.mission.targets) == waypoints - 2 - critical
    assert all(t.required for t in s.mission.targets)


def test_generator_explicit_counts_and_passages():
    s = G.generate(n_structures=5, n_targets=17, n_narrow_passages=9, seed=3)
    assert len(s.scene.objects) == 5
    assert len(s.mission.targets) == 17 and len(s.roadmap.critical_waypoints) == 9
    assert len(s.waypoint_names()) == 2 + 17 + 9
    rows = [o for o in s.scene.objects if o.name.startswith("row_")]
    assert sum(len(o.parts) - 1 for o in rows) == 9  # one passage per gap between neighbours
    prims = S.scene_spec(s)
    for w in s.roadmap.critical_waypoints:
        d, who = S.clearance(s, w.position, seafloor=False)
        assert who.startswith("row_")
        assert s.roadmap.vehicle_radius_m < d < s.roadmap.critical_clearance_m  # narrow but passable
        assert G.GAP_RANGE[0] / 2 - 1e-3 <= d <= G.GAP_RANGE[1] / 2 + 1e-3
    for t in s.mission.targets:
        d = min(S.clearance(s, p, seafloor=False)[0] for p in t.pattern.waypoints())
        assert d >= G.STANDOFF - 1e-3, t.name
    for p in (s.mission.start.position, s.mission.goal):
        assert min(q.signed_distance(p) for q in prims) >= G.STANDOFF


def test_generator_deterministic():
    a = G.generate(6, 20, 8, seed=11)
    b = G.generate(6, 20, 8, seed=11)
    c = G.generate(6, 20, 8, seed=12)
    assert a == b and S.dumps(a) == S.dumps(b)
    assert a != c


@pytest.mark.parametrize("seed", range(6))
def test_generator_no_overlaps(seed):
    s = G.generate(12, 40, 20, seed=seed)
    circles = S.object_bounding_circles(s)
    assert len(circles) == 12
    for (na, a), (nb, b) in itertools.combinations(circles.items(), 2):
        assert math.hypot(a[0] - b[0], a[1] - b[1]) > a[2] + b[2], (na, nb)


def test_generator_round_trips(tmp_path):
    s = G.generate(4, 9, 5, seed=2)
    S.dump(s, tmp_path / "g.yaml")
    assert S.load(tmp_path / "g.yaml") == s


def test_generator_rejects_impossible_counts():
    with pytest.raises(ValueError, match="narrow passages need at least 3 structures"):
        G.generate(2, 3, 9, seed=0)
    with pytest.raises(ValueError, match="targets need at least"):
        G.generate(1, 13, 0, seed=0)
    with pytest.raises(ValueError, match="at least 3 \\+ critical"):
        G.counts_for(5, 3)
    with pytest.raises(ValueError, match="n_targets must be an integer >= 1"):
        G.generate(2, 0, 0)


def test_generator_command(tmp_path, capsys):
    out = tmp_path / "g.yaml"
    assert G.main(["--out", str(out), "--waypoints", "30", "--critical", "10", "--seed", "4", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["waypoints"] == 30 and info["critical_waypoints"] == 10 and info["targets"] == 18
    s = S.load(out)
    assert len(s.waypoint_names()) == 30
    assert G.main(["--out", str(out), "--waypoints", "4", "--critical", "3"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "at least 3 + critical" in err


def test_unreadable_mesh_is_a_scenario_error(tmp_path):
    (tmp_path / "empty.stl").write_bytes(b"")
    text = COMPOSITE.replace("\nmission:", "\n    - {name: junk, kind: mesh, pose: [20.0, -10.0, -28.0, 0.0],"
                             " dimensions: {path: empty.stl}}\nmission:")
    p = tmp_path / "m.yaml"
    p.write_text(text)
    with pytest.raises(S.ScenarioError) as ei:
        S.load(p)
    assert ei.value.key == "scene.objects[2].dimensions.path" and "a readable OBJ or STL mesh" in str(ei.value)


def test_build_scene_matches_scene_spec(tf):
    """build_scene gives the C++ Scene of scene_spec: every primitive, named by its object, and
    the seafloor; its distances agree with the primitives' own signed distances outside them."""
    scene = S.build_scene(tf)
    prims = S.scene_spec(tf)
    assert scene.num_primitives == len(prims)
    assert set(scene.object_names) == {o.name for o in tf.scene.objects} | {"seafloor"}
    assert scene.seafloor_z == tf.scene.seafloor_z
    # The start (20, 0, -13) is 4.5 m from the large tank's body (r 2.5 around (20, 7)).
    assert scene.distance([[20.0, 0.0, -13.0]])[0] == pytest.approx(4.5, abs=1e-9)
    for p in ([-20.0, 0.0, -17.0], [-15.0, 0.0, -17.0], [0.0, 12.0, -17.0], [-26.0, 0.0, -14.0]):
        d, _ = S.clearance(tf, p)
        assert scene.distance([p])[0] == pytest.approx(d, abs=1e-9)


def test_survey_list_round_trips_and_names_its_parts(tmp_path):
    """``sonar.survey`` may list several paths flown in order, each with its own sonar pitch."""
    two = textwrap.dedent("""\
        sonar:
          survey:
            - {kind: lawnmower, bounds: [-10, -10, 10, 10], spacing: 5.0, depths: [-5.0]}
            - {kind: polyline, points: [[10, 0, -15], [0, 8, -15]], speed_mps: 0.4, pitch_deg: 5.0}
        map:
          resolution_m: 0.5
        """)
    s = S.loads(MINI.replace("map:\n  resolution_m: 0.5\n", two))
    parts = s.survey_parts()
    assert [type(p) for p in parts] == [S.LawnmowerSurvey, S.PolylineSurvey]
    assert parts[0].pitch_deg is None and parts[1].pitch_deg == 5.0
    assert s.survey_points(1) == [(10, 0, -15), (0, 8, -15)]
    S.dump(s, tmp_path / "two.yaml")
    assert S.load(tmp_path / "two.yaml") == s
    # Errors name the part: its index in the list.
    bad = two.replace("speed_mps: 0.4", "speed_mps: 0.9")
    e = _error(MINI.replace("map:\n  resolution_m: 0.5\n", bad))
    assert "sonar.survey[1].speed_mps" in str(e)
    bad = two.replace("[0, 8, -15]", "[0, 8, -25]")
    e = _error(MINI.replace("map:\n  resolution_m: 0.5\n", bad))
    assert "sonar.survey[1].points[1]" in str(e)
    e = _error(MINI.replace("map:\n  resolution_m: 0.5\n", "sonar:\n  survey: []\nmap:\n  resolution_m: 0.5\n"))
    assert "sonar.survey" in str(e) and "non-empty list" in str(e)


# --- strict values, C++ integer types, schema versions --------------------------------------------


UINT64_MAX = 2**64 - 1


@pytest.mark.parametrize("key", ["sonar.seed", "motion.seed", "sweep.seed"])
@pytest.mark.parametrize("text,shown", [("-3", "got -3"), ("1e26", "got '1e26'"), ("1.0e+26", "got 1e+26"),
                                        ("99999999999999999999999", "got 99999999999999999999999"),
                                        ("18446744073709551616", "got 18446744073709551616"),
                                        ("true", "got true"), ("7.0", "got 7.0")])
def test_seeds_fit_their_cpp_type(key, text, shown):
    """Seeds are std::uint64_t in C++: anything else is a ScenarioError naming the key and the
    range, before any C++ code sees it."""
    section, name = key.split(".")
    e = _error(MINI + f"{section}: {{{name}: {text}}}\n")
    _assert_names(e, key, shown, f"expected an integer in [0, {UINT64_MAX}]", 20)
    if text == "1e26":
        assert "YAML 1.1" in str(e) and "1.0e+26" in str(e)


def test_largest_seed_is_accepted():
    s = S.loads(MINI + f"sonar: {{seed: {UINT64_MAX}}}\nmotion: {{seed: 0}}\nsweep: {{seed: {UINT64_MAX}}}\n")
    assert (s.sonar.seed, s.motion.seed, s.sweep.seed) == (UINT64_MAX, 0, UINT64_MAX)


@pytest.mark.parametrize("edit,key,shown,expected", [
    ("sonar: {beams: 1000001}", "sonar.beams", "got 1000001", "an integer in [1, 1000000]"),
    ("sonar: {elevation_rays: 512.0}", "sonar.elevation_rays", "got 512.0", "an integer in [1, 10000]"),
    ("motion: {max_iterations: 18446744073709551616}", "motion.max_iterations", "got 18446744073709551616",
     "an integer in [1, 18446744073709551615]"),
    ("sonar: {max_range_m: .inf}", "sonar.max_range_m", "got inf", "a number > 0"),
    ("map: {unknown_probability: .nan}", "map.unknown_probability", "got nan", "a number in [0, 1]"),
    ("vehicle: {max_accel_mps2: true}", "vehicle.max_accel_mps2", "got true", "a number > 0"),
    ("sonar: {elevation_ambiguity: 0}", "sonar.elevation_ambiguity", "got 0", "true or false"),
    ("roadmap: {nav_sigma_m: 1e-2}", "roadmap.nav_sigma_m", "got '1e-2'", "YAML 1.1"),
    ("motion: {planner: dijkstra}", "motion.planner", "got 'dijkstra'", "one of 'rrt_connect', 'rrt_star'"),
])
def test_strict_values(edit, key, shown, expected):
    e = _error(MINI.replace("map:\n  resolution_m: 0.5\n  unknown_space: risk\n", "") + edit + "\n")
    _assert_names(e, key, shown, expected, 17)


def test_helix_points_are_bounded():
    text = MINI.replace("pattern: {kind: station, position: [4.0, 0.0, -15.0]}",
                        "pattern: {kind: helix, center: [0.0, 0.0, -15.0], radius_m: 3.0, turns: 1.0, dz_m: 1.0, "
                        "points: 10001}")
    _assert_names(_error(text), "mission.targets[0].pattern.points", "got 10001", "an integer in [2, 10000]", 16)
    s = S.loads(text.replace("points: 10001", "points: 10000"))
    assert len(s.mission.targets[0].pattern.waypoints()) == 10000


# A schema 1 file (the keys it uses that schema 2 renamed or no longer reads).
V1 = MINI.replace("resolution_m: 0.5", "resolution: 0.5").replace(
    "pattern: {kind: station, position: [4.0, 0.0, -15.0]}",
    "pattern: {kind: station, position: [4.0, 0.0, -15.0], speed_mps: 0.3}") + textwrap.dedent("""\
    roadmap:
      vehicle_radius: 0.4
      collision: {outcome: recovery, recovery_cost_s: 60.0}
    motion:
      margin: 0.1
    vehicle:
      mass_kg: 13.5
      cob_offset: [0.0, 0.0, 0.01]
    environment:
      navigation: {vertical_sigma: 0.05, correlation_time_s: 30.0}
      perturbations:
        - {object: tank, shape: cylinder, radius: 0.5, height: 1.0}
    """)


def test_schema_1_file_is_rejected_naming_its_renamed_keys():
    e = _error("schema_version: 1\n" + V1)
    assert e.key == "schema_version" and e.line == 1 and e.value == 1
    msg = str(e)
    for old, new in [("map.resolution", "map.resolution_m"), ("roadmap.vehicle_radius", "roadmap.vehicle_radius_m"),
                     ("roadmap.collision.outcome", "model.collision"),
                     ("roadmap.collision.recovery_cost_s", "model.recovery_cost_s"),
                     ("motion.margin", "motion.margin_m"),
                     ("environment.navigation.vertical_sigma", "roadmap.nav_vertical_sigma_m"),
                     ("environment.navigation.correlation_time_s", "roadmap.nav_correlation_length_m"),
                     ("vehicle.cob_offset", "vehicle.center_of_buoyancy_m"),
                     ("environment.perturbations[].radius", "environment.perturbations[].radius_m"),
                     ("environment.perturbations[].height", "environment.perturbations[].height_m")]:
        assert f"{old} -> {new}" in msg, old
    for gone in ("environment.perturbations[0].shape", "mission.targets[0].pattern.speed_mps"):
        assert gone in msg.split("not read any more")[1], gone
    # Only the keys this file uses are named; vehicle.mass_kg and the environment section are read
    # by schema 2 under the same names.
    assert "corner_radius" not in msg and "nav_sigma " not in msg and "assessment" not in msg
    assert "mass_kg" not in msg and "environment," not in msg


def test_schema_1_key_in_a_schema_2_file_names_its_new_name():
    e = _error(MINI + "motion: {corner_radius: 5.0}\n")
    _assert_names(e, "motion.corner_radius", "unknown key 'corner_radius'", "now motion.corner_radius_m", 20)
    e = _error(MINI.replace("position: [4.0, 0.0, -15.0]}", "position: [4.0, 0.0, -15.0], speed_mps: 0.3}"))
    _assert_names(e, "mission.targets[0].pattern.speed_mps", "unknown key 'speed_mps'", "one of the keys kind, position, dwell_s", 16)


def test_assessment_section_reads_and_checks_its_keys():
    assert S.loads(MINI).assessment == S.AssessmentConfig()
    a = S.loads(MINI + "assessment:\n  strategy: constrained\n  max_cvar_s: 120.0\n  alpha: 0.95\n").assessment
    assert (a.strategy, a.max_cvar_s, a.alpha, a.max_failure_probability) == ("constrained", 120.0, 0.95, 0.05)
    assert S.loads(S.dumps(S.loads(MINI + "assessment: {strategy: mean_variance, k: 2.0}\n"))).assessment.k == 2.0
    e = _error(MINI + "assessment:\n  strategy: safest\n")
    _assert_names(e, "assessment.strategy", "'safest'", "one of 'lexicographic', 'mean_variance', 'constrained'", 21)
    e = _error(MINI + "assessment:\n  cvar_alpha: 0.9\n")
    _assert_names(e, "assessment.cvar_alpha", "unknown key 'cvar_alpha'", "schema 1's key, now assessment.alpha", 21)
    e = _error(MINI + "assessment:\n  adaptive: true\n  budget_runs: 30\n  batch_runs: 20\n")
    assert e.key == "assessment.batch_runs" and "at most half of budget_runs (30)" in str(e)


def test_schema_1_assessment_keys_are_named():
    e = _error("schema_version: 1\n" + MINI + "assessment: {cvar_alpha: 0.9, metrics: [mean], runs_per_plan: 10}\n")
    msg = str(e)
    assert "assessment.cvar_alpha -> assessment.alpha" in msg and "assessment.runs_per_plan -> simulation.runs" in msg
    assert "assessment.metrics" in msg.split("not read any more")[1]


@pytest.mark.parametrize("old,new", [("cob_offset", "vehicle.center_of_buoyancy_m"), ("size", "vehicle.hull_size_m")])
def test_vehicle_physics_under_its_schema_1_name_says_the_new_one(old, new):
    e = _error(MINI + f"vehicle:\n  {old}: [0.1, 0.2, 0.3]\n")
    _assert_names(e, f"vehicle.{old}", f"unknown key '{old}'", f"schema 1's key, now {new}", 21)


def test_helix_speed_within_the_vehicle_limit():
    text = MINI.replace("pattern: {kind: station, position: [4.0, 0.0, -15.0]}",
                        "pattern: {kind: helix, center: [0.0, 0.0, -15.0], radius_m: 3.0, turns: 1.0, dz_m: 1.0, "
                        "speed_mps: 0.71}")
    _assert_names(_error(text), "mission.targets[0].pattern.speed_mps", "got 0.71", "vehicle.max_speed_mps (0.7", 16)
    assert S.loads(text.replace("0.71", "0.7")).mission.targets[0].pattern.speed_mps == 0.7


# --- JSON Schema and key reference ---------------------------------------------------------------


def test_shipped_json_schema_is_the_generated_one(repo):
    shipped = (repo / "scenarios" / "scenario.schema.json").read_text()
    assert shipped == S.json_schema_text(), \
        "regenerate it: python -m riskplan.scenario --schema scenarios/scenario.schema.json"


def test_schema_command_writes_the_files(repo, tmp_path):
    import subprocess
    import sys

    readme = tmp_path / "README.md"
    text = (repo / "scenarios" / "README.md").read_text()
    start = text.index("| `schema_version`")
    readme.write_text(text[:start] + "| stale |\n" + text[text.index("<!-- end of key reference -->"):])
    r = subprocess.run([sys.executable, "-m", "riskplan.scenario", "--schema", str(tmp_path / "s.json"),
                        "--readme", str(readme), str(repo / "scenarios" / "tank_field.yaml")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "s.json").read_text() == S.json_schema_text()
    assert readme.read_text() == text
    assert "tank_field.yaml: ok" in r.stdout
    r = subprocess.run([sys.executable, "-m", "riskplan.scenario", "--schema"], capture_output=True, text=True)
    assert r.stdout == S.json_schema_text()


def test_json_schema_accepts_the_scenarios_and_rejects_what_the_models_reject(repo, tf):
    """An independent validator (jsonschema) with the shipped schema agrees with the models on
    the tank field, a generated scenario and a few bad edits."""
    jsonschema = pytest.importorskip("jsonschema")
    import yaml

    schema = json.loads((repo / "scenarios" / "scenario.schema.json").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    v = jsonschema.Draft202012Validator(schema)
    raw = yaml.safe_load((repo / "scenarios" / "tank_field.yaml").read_text())
    assert not list(v.iter_errors(raw))
    assert not list(v.iter_errors(tf.to_dict()))
    assert not list(v.iter_errors(G.generate(4, 9, 5, seed=2).to_dict()))
    two = json.loads(json.dumps(raw))
    two["sonar"]["survey"] = [raw["sonar"]["survey"], {"kind": "approach"}]
    assert not list(v.iter_errors(two))
    for path, value in [(("sonar", "seed"), -3), (("sonar", "beams"), 512.5), (("vehicle", "mass_kg"), -13.5),
                        (("mission", "start"), [1, 2, 3]), (("map", "unknown_space"), "maybe"),
                        (("roadmap", "vehicle_radius_m"), 0), (("sonar", "elevation_ambiguity"), 1)]:
        bad = json.loads(json.dumps(raw))
        bad[path[0]][path[1]] = value
        assert list(v.iter_errors(bad)), path
        with pytest.raises(S.ScenarioError):
            S.from_dict(bad)


def test_tank_field_points_editors_at_the_schema(repo, tank_field_yaml):
    lines = tank_field_yaml.read_text().splitlines()
    assert "# yaml-language-server: $schema=scenario.schema.json" in lines
    assert (tank_field_yaml.parent / "scenario.schema.json").is_file()


def test_every_model_field_is_documented():
    """Each setting carries its one line of documentation (the JSON Schema's descriptions)."""
    missing = []

    def walk(node, where):
        if isinstance(node, dict):
            for name, prop in node.get("properties", {}).items():
                if name != "kind" and not prop.get("description"):
                    missing.append(f"{where}.{name}")
            for k, v in node.items():
                if k != "default":
                    walk(v, f"{where}/{k}")
        elif isinstance(node, list):
            for x in node:
                walk(x, where)

    walk(S.json_schema(), "")
    assert not missing
