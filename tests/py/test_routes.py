"""Routes written by hand (the scenario's ``routes``, ``riskplan.routes``): strict validation with
key paths, the default scenario's P1-P5 against the paper's waypoint files, the refined
trajectories (through the waypoints in order, the mission's helices, the legs' speed limits),
routes.json through its reader, and ``riskplan simulate`` finding a route's inspections. The
scenario is the default one with a coarse sonar (a survey of about a second)."""

import hashlib
import json
import math
import re
import subprocess
import sys

import numpy as np
import pytest
import yaml

from riskplan import _core, artifacts, model, refine, routes, scenario, simulate


def strict(text):
    def refuse(name):
        raise ValueError(f"{name} is not JSON")
    return json.loads(text, parse_constant=refuse)


@pytest.fixture(scope="module")
def tank(repo):
    return scenario.load(repo / "scenarios" / "tank_field.yaml")


@pytest.fixture(scope="module")
def coarse(tank):
    """The default scenario with a coarse sonar (128 beams x 2 rays at 0.5 Hz)."""
    d = tank.to_dict()
    d["sonar"].update({"beams": 128, "elevation_rays": 2, "ping_rate_hz": 0.5})
    return scenario.from_dict(d)


@pytest.fixture(scope="module")
def refined(coarse, tmp_path_factory):
    """The coarse map saved with its map.json, and the five routes refined on it."""
    d = tmp_path_factory.mktemp("routes")
    occupancy, stats = model.build_map(coarse, quality=False)
    model.save_map(occupancy, stats, d / "map.ot")
    doc = routes.refine_routes(coarse, d / "map.ot", d / "routes")
    return {"dir": d, "out": d / "routes", "doc": doc, "scenario": coarse}


def with_routes(base, rs, **sections):
    d = base.to_dict()
    d["routes"] = rs
    d.update(sections)
    return d


def route(legs, id="R1"):
    return {"id": id, "name": "test route", "legs": legs}


LG, SM = {"inspect": "lg_tank"}, {"inspect": "sm_tank"}


def error(data):
    with pytest.raises(scenario.ScenarioError) as e:
        scenario.from_dict(data)
    return e.value


# --- the scenario section ------------------------------------------------------------------------


@pytest.mark.parametrize("legs, key, fragments", [
    ([LG, {"inspect": "big_tank"}, SM], "routes[0].legs[1].inspect",
     ["route 'R1' leg 1", "expected the name of a mission target (lg_tank, platform", "got 'big_tank'"]),
    ([LG, {"point": [0.0, 0.0, -18.0], "speed_mps": 1.5}, SM], "routes[0].legs[1].speed_mps",
     ["route 'R1' leg 1", "vehicle.max_speed_mps (0.7 m/s", "got 1.5"]),
    ([LG], "routes[0].legs", ["at least 2"]),
    ([LG, {"point": [0.0, 0.0, -18.0], "inspect": "sm_tank"}, SM], "routes[0].legs[1].inspect", ["not both"]),
    ([LG, {"speed_mps": 0.5}, SM], "routes[0].legs[1]", ["point (a waypoint) or inspect", "got neither"]),
    ([LG, {"inspect": "platform", "speed_mps": 0.5}, SM], "routes[0].legs[1].speed_mps", ["no speed_mps"]),
    ([LG, {"point": [0.0, 0.0, -18.0]}], "routes[0].legs", ["does not inspect the required target(s) 'sm_tank'"]),
    ([LG, {"point": [20.0, 7.0, -15.0]}, SM], "routes[0].legs[1].point",
     ["outside every structure", "large_vertical_tank"]),
    ([LG, {"point": [0.0, 0.0, -21.0]}, SM], "routes[0].legs[1].point", ["between the seafloor (z = -20)"]),
    ([LG, LG, SM], "routes[0].legs[1].inspect", ["where the vehicle already is", "route 'R1' leg 1"]),
    ([LG, {"point": [0.0, 0.0, -18.0], "speed": 0.5}, SM], "routes[0].legs[1].speed",
     ["unknown key 'speed'", "did you mean 'speed_mps'"]),
    ([LG, SM, {"point": [-26.0, 0.0, -14.0]}], "routes[0].legs[2]", ["ends at mission.goal already"]),
])
def test_bad_routes_name_the_key_path(tank, legs, key, fragments):
    e = error(with_routes(tank, [route(legs)]))
    assert e.key == key, (e.key, str(e))
    for f in fragments:
        assert f in str(e), (f, str(e))


def test_route_ids_are_unique_and_names_required(tank):
    legs = [LG, SM]
    e = error(with_routes(tank, [route(legs, "A1"), route(legs, "a1")]))
    assert e.key == "routes[1].id" and "routes[0] is 'A1'" in str(e)
    e = error(with_routes(tank, [{"id": "A1", "legs": legs}]))
    assert e.key == "routes[0].name" and "missing required key" in str(e)
    e = error(with_routes(tank, [route(legs, "1st")]))
    assert e.key == "routes[0].id"
    # P<digits> are the planner's candidate ids: a route named so would be mistaken for one.
    e = error(with_routes(tank, [route(legs, "P3")]))
    assert e.key == "routes[0].id" and "other than P<digits>" in str(e)
    assert scenario.from_dict(with_routes(tank, [route(legs, "P3b")])).routes[0].id == "P3b"


def test_errors_give_the_file_line_and_column(tank):
    text = yaml.safe_dump(with_routes(tank, [route([LG, {"inspect": "nowhere"}, SM])]), sort_keys=False)
    with pytest.raises(scenario.ScenarioError) as e:
        scenario.loads(text, source="bad.yaml")
    line = next(i for i, s in enumerate(text.splitlines(), 1) if "nowhere" in s)
    assert str(e.value).startswith(f"bad.yaml:{line}:") and e.value.line == line
    assert ": routes[0].legs[1].inspect: route 'R1' leg 1: expected the name of a mission target" in str(e.value)


def test_routes_default_to_none_and_round_trip(tank, tmp_path):
    d = tank.to_dict()
    del d["routes"]
    assert scenario.from_dict(d).routes == ()
    out = tmp_path / "copy.yaml"
    scenario.dump(tank, out)
    assert scenario.load(out).routes == tank.routes


def _file_waypoints(data_dir, name):
    raw = yaml.safe_load((data_dir / "tank-field" / f"waypoints_bluerov_{name}_path.yaml").read_text())
    return [(tuple(float(c) for c in w["point"]), float(w["max_forward_speed"])) for w in raw["waypoints"] or []]


def test_the_paper_routes_are_the_waypoint_files_with_capped_speeds(tank, data_dir):
    """P1 is dangerous_path and P4 safest_path, waypoint for waypoint, at min(file speed,
    vehicle.max_speed_mps), between the two helices; P2, P3 and P5 are made of the files' waypoints
    (each with its file's capped speed) and of the mission's stations (no speed)."""
    vmax = tank.vehicle.max_speed_mps
    assert [r.id for r in tank.routes] == ["H1", "H2", "H3", "H4", "H5"]
    files = {n: _file_waypoints(data_dir, n) for n in ("dangerous", "safest", "other1", "back_init", "platform")}
    capped = {n: [(p, min(v, vmax)) for p, v in w] for n, w in files.items()}
    # The README's transit lengths identify P1 and P4.
    length = {n: sum(math.dist(a[0], b[0]) for a, b in zip(w, w[1:])) for n, w in files.items()}
    assert round(length["dangerous"], 1) == 25.2 and round(length["safest"], 1) == 34.1
    by_id = {r.id: r for r in tank.routes}
    for rid, name in (("H1", "dangerous"), ("H4", "safest")):
        legs = by_id[rid].legs
        assert legs[0].inspect == "lg_tank" and legs[-1].inspect == "sm_tank"
        assert [(tuple(g.point), g.speed_mps) for g in legs[1:-1]] == capped[name]
    stations = {tuple(t.pattern.position) for t in tank.mission.targets if t.pattern.kind == "station"}
    known = {wp for w in capped.values() for wp in w}
    for r in tank.routes:
        inspected = [g.inspect for g in r.legs if g.inspect]
        assert inspected == ["lg_tank", "sm_tank"], r.id
        for g in r.legs:
            if g.point is None:
                continue
            if g.speed_mps is None:
                assert tuple(g.point) in stations or r.id == "H5" and tuple(g.point) == (-8.0, -20.0, -16.0), (r.id, g)
            else:
                assert (tuple(g.point), g.speed_mps) in known and g.speed_mps <= vmax, (r.id, g)


# --- refinement ----------------------------------------------------------------------------------


def _trajectory(refined, entry):
    return refine.load_trajectory(refined["out"] / entry["trajectory"])


def _legs_by_action(r):
    """For each action of the route, the leg it came from (None for the last move to the goal)."""
    out = []
    for leg in r.legs:
        out += [leg] if leg.inspect is None else [leg, leg]
    return out + [None]


def test_every_route_refines_and_its_trajectory_is_saved(refined):
    doc, out, s = refined["doc"], refined["out"], refined["scenario"]
    assert (doc["format"], doc["version"], doc["scenario"], doc["map"]) == ("riskplan.routes", 1, "tank_field", "../map.ot")
    assert [r["id"] for r in doc["routes"]] == ["H1", "H2", "H3", "H4", "H5"]
    for e, r in zip(doc["routes"], s.routes):
        assert e["ok"], e["reason"]
        assert e["source"] == "route" and e["gamma_range"] is None and e["name"] == r.name and e["note"] == r.note
        assert e["trajectory"] == f"trajectories/{r.id}.json"
        data = (out / e["trajectory"]).read_bytes()
        assert e["trajectory_sha256"] == hashlib.sha256(data).hexdigest()
        assert e["legs"] == len(r.legs) and e["waypoints"] == sum(g.point is not None for g in r.legs)
        # One move per waypoint, a move and the inspection per inspect leg, the move to the goal.
        assert len(e["actions"]) == e["waypoints"] + 2 * (e["legs"] - e["waypoints"]) + 1
        assert e["inspections"] == [i for i, a in enumerate(e["actions"]) if a.startswith("(inspect-")]
        tr = _trajectory(refined, e)
        assert tr.plan_id == r.id and list(tr.action_names) == [a.strip("()") for a in e["actions"]]
        assert list(np.unique(tr.action)) == list(range(len(e["actions"]))) and np.all(np.diff(tr.action) >= 0)
        assert tr.length_m == e["low_level_length_m"] and tr.duration_s == e["duration_s"]
        np.testing.assert_allclose(tr.position[0], s.mission.start.position, atol=1e-9)
        np.testing.assert_allclose(tr.position[-1], s.mission.goal, atol=1e-9)
        assert e["min_clearance_m"] >= 0.4 + 0.1 - 0.26  # radius + margin, less half a voxel of the estimate


def test_trajectories_pass_their_waypoints_in_order(refined):
    """The corner blends cut a waypoint by at most d = min(motion.corner_radius_m, half of each
    adjacent segment): every point of a blend lies within d of its corner. The move to waypoint k
    and the action after it share that corner, so their samples come within d (plus a sample's
    travel) of it; the actions' order is the legs' order."""
    doc, s = refined["doc"], refined["scenario"]
    r_corner = s.motion.corner_radius_m
    for e, r in zip(doc["routes"], s.routes):
        tr = _trajectory(refined, e)
        ra = routes.route_actions(s, r)
        ends = [np.asarray(a.end) for a in ra.specs]
        starts = [np.asarray(a.start) for a in ra.specs]
        assert len(ra.specs) == len(e["actions"])
        for i, spec in enumerate(ra.specs[:-1]):
            if spec.kind != "move":
                continue
            corner = ends[i]
            nxt = ra.specs[i + 1]
            # Into an inspection, only the incoming segment bounds d here (a looser bound).
            seg_out = np.linalg.norm(np.asarray(nxt.end) - corner) if nxt.kind == "move" else np.inf
            d = min(r_corner, np.linalg.norm(corner - starts[i]) / 2, seg_out / 2)
            near = np.isin(tr.action, (i, i + 1))
            gap = np.linalg.norm(tr.position[near] - corner, axis=1).min()
            assert gap <= d + 0.07, (e["id"], i, corner, gap, d)


def test_without_corner_blends_the_route_goes_through_each_waypoint(refined, tank):
    """With motion.corner_radius_m 0 the vehicle stops at every corner (and goes straight through
    collinear waypoints): each waypoint is within half a sample's travel of a sample, in the order
    of the legs."""
    d = refined["scenario"].to_dict()
    d["motion"]["corner_radius_m"] = 0.0
    d["routes"] = [d["routes"][0]]
    s = scenario.from_dict(d)
    out = refined["dir"] / "sharp"
    doc = routes.refine_routes(s, refined["dir"] / "map.ot", out)
    e = doc["routes"][0]
    tr = refine.load_trajectory(out / e["trajectory"])
    tol = s.vehicle.max_speed_mps / s.motion.sample_rate_hz / 2 + 1e-3
    last = -1
    for k, leg in enumerate(s.routes[0].legs):
        if leg.point is None:
            continue
        dist = np.linalg.norm(tr.position - np.asarray(leg.point), axis=1)
        assert dist.min() < tol, (k, dist.min())
        first = int(np.argmax(dist < tol))
        assert first > last, k
        last = first


def test_trajectories_fly_the_missions_helices(refined):
    """The inspect actions' samples come within half a chord of every vertex of the target's
    helix (HelixSpec.vertices; the radius the refiner flew, named in the action report) and sweep
    its turns."""
    doc, s = refined["doc"], refined["scenario"]
    targets = {t.name: t for t in s.mission.targets}
    for e in doc["routes"]:
        tr = _trajectory(refined, e)
        for i in e["inspections"]:
            t = targets[e["actions"][i].strip("()").split("-", 1)[1]]
            report = e["action_reports"][i]
            m = re.fullmatch(r"helix r=([0-9.]+)", report["method"])
            spec = refine._helix_spec(t.pattern)
            if m:
                spec.radius_m = float(m.group(1))
            else:
                assert report["method"] == "helix"
            v = spec.vertices()
            chord = np.linalg.norm(np.diff(v, axis=0), axis=1).max()
            pos = tr.position[tr.action == i]
            for p in v:
                assert np.linalg.norm(pos - p, axis=1).min() <= chord / 2 + 0.07, (e["id"], t.name, p)
            angle = np.unwrap(np.arctan2(pos[:, 1] - spec.center[1], pos[:, 0] - spec.center[0]))
            assert abs(angle.max() - angle.min()) == pytest.approx(2 * math.pi * spec.turns, abs=0.2)


def test_speeds_stay_within_each_legs_limit_and_the_vehicles(refined):
    doc, s = refined["doc"], refined["scenario"]
    vmax = s.vehicle.max_speed_mps
    helix_speed = {t.name: t.pattern.speed_mps for t in s.mission.targets if t.pattern.kind == "helix"}
    for e, r in zip(doc["routes"], s.routes):
        tr = _trajectory(refined, e)
        speed = np.linalg.norm(tr.velocity, axis=1)
        assert speed.max() <= vmax + 1e-9
        for i, leg in enumerate(_legs_by_action(r)):
            mine = speed[tr.action == i]
            if i in e["inspections"]:
                assert mine.max() <= helix_speed[leg.inspect] + 1e-9
            elif leg is not None and leg.inspect is None and leg.speed_mps is not None:
                assert mine.max() <= leg.speed_mps + 1e-9, (e["id"], i, mine.max(), leg.speed_mps)
    # The paper's P1 holds 0.2 m/s on its last two legs into the small tank.
    p1 = doc["routes"][0]
    tr = _trajectory(refined, p1)
    slow = [i for i, a in enumerate(p1["actions"]) if a in ("(move-wp7-wp8)", "(move-wp8-wp9)")]
    assert len(slow) == 2 and np.linalg.norm(tr.velocity[np.isin(tr.action, slow)], axis=1).max() <= 0.2 + 1e-9


def test_a_route_that_cannot_be_refined_is_reported_and_the_others_go_on(refined):
    d = refined["scenario"].to_dict()
    # Outside the map's box (map.bounds end at x = 35): not free for the refiner.
    d["routes"] = [d["routes"][0], route([LG, {"point": [40.0, 0.0, -10.0]}, SM], "Far"), d["routes"][3]]
    s = scenario.from_dict(d)
    out = refined["dir"] / "far"
    doc = routes.refine_routes(s, refined["dir"] / "map.ot", out)
    ok = {e["id"]: e["ok"] for e in doc["routes"]}
    assert ok == {"H1": True, "Far": False, "H4": True}
    far = doc["routes"][1]
    assert far["failed_action"] == 2 and far["actions"][2] == "(move-lg_tank-wp1)"
    assert "(40, 0, -10)" in far["reason"] and "not free" in far["reason"]
    assert far["trajectory"] is None and far["trajectory_sha256"] is None and far["low_level_length_m"] is None
    assert not (out / "trajectories" / "Far.json").exists()
    artifacts.read(out / "routes.json", artifacts.RoutesFile)


def test_a_station_inspection_holds_at_the_station_for_its_dwell(refined):
    d = refined["scenario"].to_dict()
    d["routes"] = [route([LG, {"inspect": "quad_tank"}, {"point": [-13.0, -8.0, -18.0], "speed_mps": 0.4}, SM], "S1")]
    s = scenario.from_dict(d)
    out = refined["dir"] / "station"
    e = routes.refine_routes(s, refined["dir"] / "map.ot", out)["routes"][0]
    assert e["ok"], e["reason"]
    assert e["actions"][:5] == ["(move-start-lg_tank)", "(inspect-lg_tank)", "(move-lg_tank-quad_tank)",
                                "(inspect-quad_tank)", "(move-quad_tank-wp2)"]
    assert e["inspections"] == [1, 3, 6] and e["action_reports"][3]["method"] == "station"
    tr = refine.load_trajectory(out / e["trajectory"])
    station = next(t.pattern for t in s.mission.targets if t.name == "quad_tank")
    held = tr.action == 3
    np.testing.assert_allclose(tr.position[held], np.tile(station.position, (held.sum(), 1)), atol=1e-9)
    assert np.abs(tr.velocity[held]).max() == 0.0
    assert tr.t[held].max() - tr.t[held].min() == pytest.approx(station.dwell_s, abs=1.5 / s.motion.sample_rate_hz)
    tm = simulate.trajectory_model(out / e["trajectory"], tr)
    assert tm.inspections == (1, 3, 6)


def test_no_routes_gives_an_empty_routes_json(refined, tank):
    d = refined["scenario"].to_dict()
    d["routes"] = []
    out = refined["dir"] / "none"
    doc = routes.refine_routes(scenario.from_dict(d), refined["dir"] / "map.ot", out)
    assert doc["routes"] == [] and artifacts.read(out / "routes.json", artifacts.RoutesFile).routes == []


def test_the_candidates_folder_is_refused(refined, tmp_path):
    (tmp_path / "refine.json").write_text("{}")
    with pytest.raises(ValueError, match="holds a refine.json"):
        routes.refine_routes(refined["scenario"], refined["dir"] / "map.ot", tmp_path)


# --- routes.json ---------------------------------------------------------------------------------


def test_routes_json_round_trips_and_bad_ones_name_the_key(refined, tmp_path):
    path = refined["out"] / "routes.json"
    good = strict(path.read_text())
    assert good == refined["doc"]
    doc = artifacts.read(path, artifacts.RoutesFile)
    assert doc.document() == good and artifacts.FORMATS["riskplan.routes"] is artifacts.RoutesFile
    assert isinstance(doc.routes[0], artifacts.PlanDoc)  # refine.json's plan entry, with the route's keys

    def bad(edit):
        p = tmp_path / "routes.json"
        p.write_text(json.dumps(edit(json.loads(json.dumps(good)))))
        with pytest.raises(ValueError) as e:
            artifacts.read(p, artifacts.RoutesFile)
        assert isinstance(e.value, _core.mapping.ArtifactError) and e.value.file == str(p)
        return str(e.value)[len(str(p)):]

    def entry(**kv):
        return lambda d: {**d, "routes": [{**d["routes"][0], **kv}] + d["routes"][1:]}

    assert bad(entry(gamma_range=[0.5, 1.0])).startswith(": routes[0].gamma_range:")
    assert bad(entry(source="candidate")).startswith(": routes[0].source:")
    assert bad(entry(inspections=[1, 99])) == ": routes[0].inspections[1]: expected an index into the 14 actions, got 99"
    assert bad(entry(inspections=[12, 1])) == ": routes[0].inspections: expected increasing action indices, each once"
    assert bad(entry(trajectory_sha256=None)).startswith(": routes[0].trajectory_sha256: expected a digest")
    assert bad(entry(trajectory_sha256="abc")).startswith(": routes[0].trajectory_sha256: expected a SHA-256")
    assert bad(lambda d: {**d, "routes": [d["routes"][0], d["routes"][0]]}) == \
        ": routes[1].id: the id 'H1' is used by another route too"
    assert bad(lambda d: {**d, "format": "riskplan.refine"}) == ": format 'riskplan.refine' is not 'riskplan.routes'"
    assert bad(lambda d: {**d, "timings": {}}) == ": timings: missing key 'map_s'"


# --- simulation ----------------------------------------------------------------------------------


def test_simulate_finds_a_routes_inspections(refined, tmp_path, repo):
    out, s = refined["out"], refined["scenario"]
    e = refined["doc"]["routes"][0]
    path = out / e["trajectory"]
    tm = simulate.trajectory_model(path, refine.load_trajectory(path))
    assert tm.inspections == tuple(e["inspections"]) == (1, 12)
    assert tm.routes_json == str(out / "routes.json") and tm.refine_json is None and tm.note is None
    scen = tmp_path / "coarse.yaml"
    scenario.dump(s, scen)
    p = subprocess.run([sys.executable, "-m", "riskplan", "simulate", str(scen), "--trajectory", str(path),
                        "--runs", "2", "--json"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    d = strict(p.stdout)
    assert d["fix_actions"] == [1, 12] and d["notes"] == [] and d["plan_id"] == "H1"


def test_a_route_trajectory_changed_since_routes_json_is_refused(refined, tmp_path):
    import shutil

    copy = tmp_path / "routes"
    shutil.copytree(refined["out"], copy)
    path = copy / "trajectories" / "H4.json"
    raw = json.loads(path.read_text())
    raw["plan_id"] = "H4b"
    path.write_text(json.dumps(raw))
    with pytest.raises(ValueError) as e:
        simulate.trajectory_model(path, refine.load_trajectory(path))
    assert str(e.value).startswith(f"{copy / 'routes.json'}: routes[3].trajectory_sha256: ") and "changed" in str(e.value)
    # A copy no routes.json lists has no known inspections, and a note says so.
    lonely = tmp_path / "H1.json"
    lonely.write_bytes((refined["out"] / "trajectories" / "H1.json").read_bytes())
    tm = simulate.trajectory_model(lonely, refine.load_trajectory(lonely))
    assert tm.inspections == () and "no refine.json lists this trajectory (nor a routes.json)" in tm.note
