"""The JSON artifacts from Python (docs/formats.md): roadmap.json's action table resolves plan
actions by name (hyphenated waypoint names, names made unique with ``-2``), and every class of
malformed roadmap.json or trajectory file reaches Python as a ValueError naming the file and the
key (``_core.mapping.ArtifactError``), also through ``riskplan refine`` as one line on stderr."""

import json
import subprocess
import sys

import numpy as np
import pytest

from riskplan import _core, refine, scenario

#: Fixed waypoints whose move names collide once joined with '-': a-b -> c and a -> b-c are both
#: "move-a-b-c", and a -> b-c-2 then needs "move-a-b-c-2-2".
CRITICAL = {"a": (10.0, 5.0, -10.0), "b-c": (20.0, 5.0, -10.0), "c": (20.0, -5.0, -10.0), "b-c-2": (20.0, 12.0, -10.0)}
TARGET = ("a-b", (10.0, -5.0, -10.0))


@pytest.fixture(scope="module")
def hyphenated(tmp_path_factory):
    """roadmap.json of a mission with hyphenated names on an empty map (unknown space free: every
    pair within reach is an edge), with its model's action table."""
    mission = _core.mapping.MissionSpec((0.0, 0.0, -10.0), (30.0, 0.0, -10.0), [_core.mapping.InspectionSpec(TARGET[0], TARGET[1], True, 60.0)],
                                [_core.mapping.NamedWaypoint(n, p) for n, p in CRITICAL.items()])
    o = _core.mapping.RoadmapOptions()
    o.unknown_space = _core.mapping.UnknownSpace.free
    o.find_critical = False
    roadmap = _core.mapping.build_roadmap(_core.mapping.OccupancyMap(0.5), mission, o)
    generated = _core.mapping.generate_model(roadmap)
    roadmap.actions = generated.action_table()
    path = tmp_path_factory.mktemp("roadmap") / "roadmap.json"
    roadmap.save(str(path))
    return path, generated


@pytest.fixture(scope="module")
def tank_field_with_target_a_b(repo):
    """The default scenario with its large tank's target renamed 'a-b' (its helix is what matters)."""
    d = scenario.load(repo / "scenarios" / "tank_field.yaml").to_dict()
    d["mission"]["targets"][0]["name"] = TARGET[0]
    d["routes"] = []  # they inspect the target by its old name
    return scenario.from_dict(d, source=str(repo / "scenarios" / "x.yaml"), base_dir=str(repo / "scenarios"))


def test_plan_actions_resolve_by_name_through_the_table(repo, hyphenated, tank_field_with_target_a_b):
    path, generated = hyphenated
    roadmap = refine.load_roadmap(path)
    names = [a.name for a in roadmap.actions]
    # Exactly the generated domain's actions, in its order.
    assert names == [m.action for m in generated.moves] + [i.action for i in generated.inspections]
    assert {"move-a-b-c", "move-a-b-c-2", "move-a-b-c-2-2"} <= set(names)
    plan = ["(move-start-a-b)", "(inspect-a-b)", "(move-a-b-c)", "(MOVE-A-B-C-2)", "(move-a-b-c-2-2)", "(move-b-c-2-goal)"]
    specs = refine.plan_actions(tank_field_with_target_a_b, roadmap, plan)
    where = {**CRITICAL, TARGET[0]: TARGET[1], "start": (0.0, 0.0, -10.0), "goal": (30.0, 0.0, -10.0)}
    expected = [("start", "a-b"), None, ("a-b", "c"), ("a", "b-c"), ("a", "b-c-2"), ("b-c-2", "goal")]
    for spec, ends, raw in zip(specs, expected, plan):
        assert spec.name == raw.strip("()").lower()
        if ends is None:
            assert spec.kind == "helix"
            helix = tank_field_with_target_a_b.mission.targets[0].pattern
            np.testing.assert_allclose(spec.start, helix.waypoints()[0])
        else:
            assert spec.kind == "move"
            assert spec.start == pytest.approx(where[ends[0]]) and spec.end == pytest.approx(where[ends[1]]), raw
    assert len(names) == 2 * 21 + 1  # every pair of the 7 waypoints is an edge, each both ways; one target
    with pytest.raises(ValueError, match=r"'\(move-a-b-c-3\)' is not in the roadmap's action table of 43 actions"):
        refine.plan_actions(tank_field_with_target_a_b, roadmap, ["(move-a-b-c-3)"])
    # An inspection whose target the scenario does not have.
    plain = scenario.load(repo / "scenarios" / "tank_field.yaml")
    with pytest.raises(ValueError, match="inspects 'a-b', which is not a target of the scenario"):
        refine.plan_actions(plain, roadmap, ["(inspect-a-b)"])


def _roadmap_error(tmp_path, text):
    path = tmp_path / "roadmap.json"
    path.write_text(text)
    with pytest.raises(ValueError) as e:
        refine.load_roadmap(path)
    assert isinstance(e.value, _core.mapping.ArtifactError) and e.value.file == str(path)
    message = str(e.value)
    assert message.startswith(f"{path}:")
    return message[len(str(path)):]


def _edited(path, edit):
    doc = json.loads(path.read_text())
    edit(doc)
    return json.dumps(doc)


def test_each_bad_roadmap_is_a_value_error_naming_file_and_key(hyphenated, tmp_path):
    good = hyphenated[0]

    def change(edit):
        return _roadmap_error(tmp_path, _edited(good, edit))

    assert _roadmap_error(tmp_path, "null") == ": expected an object (a riskplan.roadmap document), got null"
    assert _roadmap_error(tmp_path, "[]") == ": expected an object (a riskplan.roadmap document), got an empty list"
    assert change(lambda d: d["edges"][3].pop("collision_probability")) == ": edges[3]: missing key 'collision_probability'"
    assert change(lambda d: d["edges"][3].update(collision_probability="x")) == \
        ': edges[3].collision_probability: expected a number, got "x"'
    assert change(lambda d: d.update(format="x")) == ": format 'x' is not 'riskplan.roadmap'"
    assert change(lambda d: d.update(version=3)) == ": version 3 is newer than the 1 this riskplan reads"
    assert change(lambda d: d["edges"][3].update(b=99)) == \
        ": edges[3].b: expected an index into the 7 waypoints (0 to 6), got 99"
    assert change(lambda d: d["actions"][0].update(edge=99)) == \
        ": actions[0].edge: expected an index into the 21 edges (0 to 20), got 99"
    syntax = _roadmap_error(tmp_path, good.read_text().replace('"version": 1,', '"version": 1'))
    assert syntax.startswith(":4:16: invalid JSON: syntax error while parsing object"), syntax
    deep = _roadmap_error(tmp_path, '{"format": "riskplan.roadmap", "stats": ' + "[" * 300000 + "]" * 300000 + "}")
    assert deep == ": stats" + "[0]" * 15 + ": nested deeper than 16 levels (riskplan artifacts nest a few levels)"
    assert _roadmap_error(tmp_path, '{"format": NaN}').startswith(":1:12: invalid JSON: syntax error")


TRAJECTORY = {"format": "riskplan.trajectory", "version": 1, "plan_id": "P1", "sample_rate_hz": 10.0, "length_m": 0.1,
              "duration_s": 0.1, "min_clearance_m": None, "actions": ["move-a-b"], "t": [0.0, 0.1],
              "position": [[0.0, 0.0, -10.0], [0.1, 0.0, -10.0]], "velocity": [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
              "heading": [0.0, 0.0], "action": [0, 0]}


def _trajectory_error(tmp_path, text):
    path = tmp_path / "P1.json"
    path.write_text(text)
    with pytest.raises(ValueError) as e:
        refine.load_trajectory(path)
    assert isinstance(e.value, _core.mapping.ArtifactError) and e.value.file == str(path)
    assert str(e.value).startswith(f"{path}:")
    return str(e.value)[len(str(path)):]


def test_a_trajectory_written_from_the_documented_format_loads(tmp_path):
    path = tmp_path / "P1.json"
    path.write_text(json.dumps(TRAJECTORY))
    tr = refine.load_trajectory(path)
    assert tr.plan_id == "P1" and len(tr) == 2 and np.isnan(tr.min_clearance_m)
    np.testing.assert_array_equal(tr.velocity, [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    assert json.loads(tr.to_json()) == TRAJECTORY


def test_each_bad_trajectory_is_a_value_error_naming_file_and_key(tmp_path):
    def change(**kv):
        return _trajectory_error(tmp_path, json.dumps({**TRAJECTORY, **kv}))

    assert _trajectory_error(tmp_path, "null") == ": expected an object (a riskplan.trajectory document), got null"
    assert _trajectory_error(tmp_path, "[1]") == ": expected an object (a riskplan.trajectory document), got a list"
    assert _trajectory_error(tmp_path, json.dumps({k: v for k, v in TRAJECTORY.items() if k != "t"})) == \
        ": missing key 't'"
    assert change(heading=[0.0, "north"]) == ': heading[1]: expected a number, got "north"'
    assert change(format="riskplan.roadmap") == ": format 'riskplan.roadmap' is not 'riskplan.trajectory'"
    assert change(version=2) == ": version 2 is newer than the 1 this riskplan reads"
    assert change(action=[0, 1]) == ": action[1]: expected an index into the 1 actions (0 to 0), got 1"
    assert change(velocity=[[0.0, 0.0, 0.0]]) == ": velocity: expected 2 samples (as many as t), got 1"
    assert _trajectory_error(tmp_path, json.dumps(TRAJECTORY)[:-1]).startswith(":1:")
    deep = _trajectory_error(tmp_path, '{"t": ' + "[" * 100000)
    assert deep.startswith(": t[0][0]") and deep.endswith("]: nested deeper than 16 levels (riskplan artifacts nest a few levels)")


def test_refine_reports_a_bad_roadmap_in_one_line(repo, tmp_path):
    # A model folder whose model.json and map are fine, and whose roadmap.json is of a newer version:
    # refine checks the artifacts it reads before any work, and says so in one line.
    from riskplan import artifacts, model as model_stage

    model = tmp_path / "model"
    model.mkdir()
    for name in ("domain.pddl", "problem.pddl"):
        (model / name).write_text("")
    (model / "roadmap.json").write_text('{"format": "riskplan.roadmap", "version": 7}')
    occupancy = _core.mapping.OccupancyMap(0.5)
    occupancy.bounds = ((-1.0, -1.0, -1.0), (1.0, 1.0, 0.0))
    stats = {"scenario": "tank_field", "resolution_m": 0.5, "seed": 1,
             "sensor_model": {"prob_hit": 0.7, "prob_miss": 0.4, "clamp_min": 0.1192, "clamp_max": 0.971,
                              "occupancy_threshold": 0.5},
             "bounds": {"min_m": [-1.0, -1.0, -1.0], "max_m": [1.0, 1.0, 0.0]}, "survey": {"pings": 0, "rays": 0},
             "quality": {"precision": None, "recall": None}, "voxels": {"occupied": 0, "free": 0},
             "timings": {"scene_s": 0, "survey_s": 0, "insert_s": 0, "quality_s": 0, "save_s": 0, "total_s": 0}}
    model_stage.save_map(occupancy, stats, tmp_path / "map.ot")
    artifacts.write(model / "model.json", artifacts.ModelFile(
        scenario="tank_field", domain="domain.pddl", problem="problem.pddl", roadmap="roadmap.json", map="../map.ot",
        options={"collision": "recovery", "recovery_cost_s": 60.0, "inspection_success_probability": 0.95,
                 "cost_unit_s": 60.0},
        waypoints=0, critical_waypoints=0, automatic_critical_waypoints=0, edges=0, actions=0, warnings=[],
        timings={"map_s": 0, "roadmap_s": 0, "model_s": 0, "total_s": 0}))
    r = subprocess.run([sys.executable, "-m", "riskplan", "refine", str(repo / "scenarios" / "tank_field.yaml"),
                        "--model-dir", str(model), "--map", str(tmp_path / "map.ot"), "--out-dir", str(tmp_path / "out")],
                       capture_output=True, text=True)
    assert r.returncode == 4
    # Nothing but that line: loading the .ot map keeps OctoMap's own messages off stderr.
    assert r.stderr.strip().splitlines() == [f"riskplan: error: {model / 'roadmap.json'}: version 7 is newer than the 1 "
                                             "this riskplan reads"]


def test_atomic_writes_keep_the_file_mode(tmp_path):
    """A new file gets the mode the umask allows (not mkstemp's 0600), a replaced one keeps its own."""
    import os
    import stat

    from riskplan import _io

    old = os.umask(0o022)
    try:
        new = tmp_path / "new.json"
        _io.write_json(new, {"a": 1})
        assert stat.S_IMODE(new.stat().st_mode) == 0o644
        kept = tmp_path / "kept.txt"
        kept.write_text("x")
        kept.chmod(0o640)
        _io.atomic_write_text(kept, "y")
        assert stat.S_IMODE(kept.stat().st_mode) == 0o640 and kept.read_text() == "y"
    finally:
        os.umask(old)
