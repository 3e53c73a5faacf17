"""The mapping and model stages from Python: ``riskplan map`` / ``riskplan model`` and their JSON,
the roadmap file, the generated PPDDL, and the default scenario's gamma sweep (a short risky plan
through the quad tank's passage and a longer one around it)."""

import json
import subprocess
import sys

import numpy as np
import pytest

import riskplan
from riskplan import _core, model, scenario


@pytest.fixture(scope="module")
def default_scenario(repo):
    return scenario.load(repo / "scenarios" / "tank_field.yaml")


@pytest.fixture(scope="module")
def coarse_scenario_file(default_scenario, tmp_path_factory):
    """The default scenario with a coarse sonar (128 beams x 2 rays, 0.5 Hz): a fast survey."""
    d = default_scenario.to_dict()
    d["sonar"].update({"beams": 128, "elevation_rays": 2, "ping_rate_hz": 0.5})
    path = tmp_path_factory.mktemp("coarse") / "tank_field_coarse.yaml"
    scenario.dump(scenario.from_dict(d, source=str(path), base_dir=str(path.parent)), path)
    return path


@pytest.fixture(scope="module")
def default_map(default_scenario, tmp_path_factory):
    """The default scenario's own survey, mapped once (about 5 s) and saved with log-odds and its
    map.json."""
    occupancy, stats = model.build_map(default_scenario, quality=False)
    path = tmp_path_factory.mktemp("map") / "tank_field.ot"
    model.save_map(occupancy, stats, path)
    return path, stats


@pytest.fixture(scope="module")
def default_model(repo, default_map, tmp_path_factory):
    out = tmp_path_factory.mktemp("model")
    r = subprocess.run([sys.executable, "-m", "riskplan", "model", str(repo / "scenarios" / "tank_field.yaml"),
                        "--map", str(default_map[0]), "--out-dir", str(out), "--json"],
                       capture_output=True, text=True, check=True)
    d = json.loads(r.stdout)
    for k in ("domain", "problem", "roadmap"):  # model.json's paths are relative to its folder
        d[k] = str(out / d[k])
    return d, r.stderr


def test_map_cli_json(coarse_scenario_file, tmp_path):
    out = tmp_path / "m.bt"
    r = subprocess.run([sys.executable, "-m", "riskplan", "map", str(coarse_scenario_file), "--out", str(out), "--json"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    # --json prints the map.json written beside the map.
    assert json.loads((tmp_path / "m.json").read_text()) == d
    assert set(d) == {"format", "version", "scenario", "map", "resolution_m", "sensor_model", "bounds", "seed", "survey",
                      "quality", "voxels", "timings"}
    assert (d["format"], d["version"], d["map"], d["scenario"]) == ("riskplan.map", 1, "m.bt", "tank_field")
    assert d["resolution_m"] == 0.5
    assert d["survey"]["rays"] == d["survey"]["pings"] * 128 * 2
    assert d["voxels"]["occupied"] > 1000 and d["voxels"]["free"] > d["voxels"]["occupied"]
    assert 0.5 < d["quality"]["precision"] <= 1.0 and 0.5 < d["quality"]["recall"] <= 1.0
    assert {"survey_s", "insert_s", "save_s", "total_s"} <= set(d["timings"])
    assert "sonar survey" in r.stderr  # progress on stderr
    assert _core.mapping.OccupancyMap.load(str(out)).num_occupied > 0


def test_model_cli_json_and_files(default_model, default_scenario):
    d, stderr = default_model
    for key in ("domain", "problem", "roadmap", "waypoints", "critical_waypoints", "edges"):
        assert key in d
    fixed = len(default_scenario.waypoint_names())
    assert d["waypoints"] >= fixed
    assert d["critical_waypoints"] >= len(default_scenario.roadmap.critical_waypoints)
    assert d["critical_waypoints"] == len(default_scenario.roadmap.critical_waypoints) + d["automatic_critical_waypoints"]
    assert d["edges"] > d["waypoints"]
    assert "roadmap" in stderr
    # The roadmap file: every fixed waypoint by name and kind, edges with all their fields.
    rm = json.load(open(d["roadmap"]))
    assert rm["format"] == "riskplan.roadmap" and rm["version"] == 1
    kinds = {w["name"]: w["kind"] for w in rm["waypoints"]}
    assert kinds["start"] == "start" and kinds["goal"] == "goal"
    for t in default_scenario.mission.targets:
        assert kinds[t.name] == "inspection"
    for w in default_scenario.roadmap.critical_waypoints:
        assert kinds[w.name] == "critical"
    assert len(rm["edges"]) == d["edges"]
    e = rm["edges"][0]
    assert {"a", "b", "length_m", "min_clearance_m", "travel_time_s", "collision_probability"} <= set(e)
    assert all(0.0 <= e["collision_probability"] < 1.0 for e in rm["edges"])
    assert all(e["length_m"] <= default_scenario.roadmap.max_edge_length_m + 1e-9 for e in rm["edges"])
    loaded = _core.mapping.Roadmap.load(d["roadmap"])
    assert len(loaded.waypoints) == d["waypoints"] and len(loaded.edges) == d["edges"]
    # Both PPDDL files state the cost unit (model.cost_unit_s) in their header comment.
    for k in ("domain", "problem"):
        head = open(d[k]).read().splitlines()[:2]
        assert head[0].startswith("; PPDDL model generated by riskplan")
        assert head[1] == "; cost_unit_s = 60: one unit of total-cost is 60 s (costs are in minutes)."
    # The PPDDL reads back and solves.
    problem = riskplan.load([d["domain"], d["problem"]])
    assert problem.cost_unit_s == 60.0
    sol = riskplan.solve(problem, 1.0)
    assert sol.feasible and sol.goal_probability == pytest.approx(1.0)
    assert "(inspect-lg_tank)" in sol.plan and "(inspect-sm_tank)" in sol.plan
    assert sol.plan[-1].startswith("(move-") and sol.plan[-1].endswith("-goal)")


def test_default_sweep_has_passage_and_detour_plans(default_model, default_scenario):
    d, _ = default_model
    sw = default_scenario.sweep
    r = riskplan.sweep(riskplan.load([d["domain"], d["problem"]]), samples=sw.samples,
                       gamma_range=tuple(sw.gamma_range), seed=sw.seed)
    assert len(r.candidates) >= 2
    through = [c for c in r.candidates if any("quad_passage" in a for a in c.plan)]
    around = [c for c in r.candidates if not any("quad_passage" in a for a in c.plan)]
    assert through and around
    # The passage plan is the risk-neutral choice (the largest gamma); the one around it is chosen
    # by more risk-averse gammas.
    assert max(max(c.gammas) for c in through) > max(max(c.gammas) for c in around)


def test_build_model_in_python_matches_options(default_scenario, default_map, tmp_path):
    occupancy, _ = model.load_map(default_map[0])
    out = model.build_model(default_scenario, occupancy, tmp_path)
    assert out["map"] is None and out["timings"]["total_s"] < 10  # a map in memory: model.json names no file
    assert out["options"] == {"collision": "recovery", "recovery_cost_s": 60.0, "inspection_success_probability": 0.95,
                              "cost_unit_s": 60.0}
    o = model.roadmap_options(default_scenario)
    assert o.vehicle_radius_m == default_scenario.roadmap.vehicle_radius_m
    assert o.nav_correlation_length_m == default_scenario.roadmap.nav_correlation_length_m == 6.0
    assert o.unknown_space == _core.mapping.UnknownSpace.risk
    mo = model.model_options(default_scenario)
    assert mo.collision == _core.mapping.CollisionOutcome.recovery and mo.recovery_cost_s == 60.0
    assert mo.cost_unit_s == default_scenario.model.cost_unit_s == 60.0
    helix = default_scenario.mission.targets[0]
    assert model.inspection_duration_s(helix) == pytest.approx((helix.pattern.length() + 3.0) / 0.6)


def test_cost_unit_scales_the_model_costs(default_scenario, default_map):
    """model.cost_unit_s is ModelOptions.cost_unit_s: halving it doubles every cost of the model."""
    occupancy, _ = model.load_map(default_map[0])
    roadmap = _core.mapping.build_roadmap(occupancy, model.mission_spec(default_scenario), model.roadmap_options(default_scenario))
    d = default_scenario.to_dict()
    d["model"]["cost_unit_s"] = 30.0
    g60, g30 = (_core.mapping.generate_model(roadmap, model.model_options(s)) for s in (default_scenario, scenario.from_dict(d)))
    assert len(g60.moves) > 10 and [a.action for a in g60.moves] == [a.action for a in g30.moves]

    def value(r):
        n, _, q = r.partition("/")
        return int(n) / int(q or 1)

    for a, b in zip(list(g60.moves) + list(g60.inspections), list(g30.moves) + list(g30.inspections)):
        assert value(b.cost) == pytest.approx(2 * value(a.cost), abs=2e-3)


def test_errors_are_one_line_and_non_zero(repo, tmp_path):
    r = subprocess.run([sys.executable, "-m", "riskplan", "model", str(repo / "scenarios" / "tank_field.yaml"),
                        "--map", str(tmp_path / "missing.bt"), "--out-dir", str(tmp_path)], capture_output=True, text=True)
    assert r.returncode != 0
    lines = [line for line in r.stderr.splitlines() if line.startswith("riskplan: error")]
    assert len(lines) == 1 and "missing.bt" in lines[0]
    r = subprocess.run([sys.executable, "-m", "riskplan", "map", str(tmp_path / "nope.yaml"), "--out", str(tmp_path / "m.bt")],
                       capture_output=True, text=True)
    assert r.returncode != 0 and "nope.yaml" in r.stderr


def test_blocked_target_is_named(default_scenario, default_map):
    """A target whose waypoint the vehicle cannot reach: RoadmapError names it."""
    occupancy, _ = model.load_map(default_map[0])
    spec = model.mission_spec(default_scenario)
    # Put the large tank's inspection point just inside the tank's mapped wall.
    targets = list(spec.targets)
    targets[0] = _core.mapping.InspectionSpec("lg_tank", (20.0, 4.6, -13.0), True, 10.0)
    spec.targets = targets
    with pytest.raises(_core.mapping.RoadmapError) as e:
        _core.mapping.build_roadmap(occupancy, spec, model.roadmap_options(default_scenario))
    assert e.value.waypoint == "lg_tank"
    assert "lg_tank" in str(e.value)


def test_map_settings_reach_the_octree(default_scenario, default_map):
    """The scenario's sensor model and mapped volume are the map's: the survey leaves nothing
    outside ``map.bounds``, every stored probability lies within the scenario's clamping bounds,
    and a loaded map gets its settings back from its map.json."""
    lo, hi = model.map_bounds(default_scenario)
    assert (lo, hi) == (tuple(default_scenario.map.bounds[:3]), tuple(default_scenario.map.bounds[3:]))
    assert _core.mapping.OccupancyMap.load(str(default_map[0])).bounds is None  # files store no volume ...
    occupancy, info = model.load_map(default_map[0])  # ... map.json does
    assert tuple(map(tuple, occupancy.bounds)) == (lo, hi) and tuple(info.bounds.min_m) == lo
    assert occupancy.sensor_model.prob_hit == default_scenario.map.prob_hit == info.sensor_model.prob_hit
    for centres, probs, sizes in (occupancy.occupied_voxels(), occupancy.free_voxels()):
        inner_lo = centres - sizes[:, None] / 2 + occupancy.resolution / 2
        inner_hi = centres + sizes[:, None] / 2 - occupancy.resolution / 2
        assert (inner_lo >= np.array(lo) - 1e-6).all() and (inner_hi <= np.array(hi) + 1e-6).all()
        assert (probs >= 0.1192 - 1e-4).all() and (probs <= 0.971 + 1e-4).all()

    # Another sensor model changes the map: lower clamping keeps free space less certain.
    d = default_scenario.to_dict()
    d["sonar"].update({"beams": 64, "elevation_rays": 1, "ping_rate_hz": 0.2})
    d["map"].update({"clamp_min": 0.3, "bounds": None})
    s = scenario.from_dict(d)
    occ, _ = model.build_map(s, quality=False)
    free_probs = occ.free_voxels()[1]
    assert free_probs.min() == pytest.approx(0.3, abs=1e-4)
    # Null bounds: the scene and mission box grown by 5 m, 1 m below the seafloor to the surface.
    (x0, y0, z0), (x1, y1, z1) = model.map_bounds(s)
    assert z0 == pytest.approx(-21.0) and z1 == 0.0
    # Extremes: the clone's plinth (x = -30 - 2.8), the large tank's inlet (x = 20 + 4.5), the tank
    # pair's north end (y = 25), the platform deck's south edge (y = -25).
    assert (x0, x1) == (pytest.approx(-37.8, abs=0.05), pytest.approx(29.5, abs=0.05))
    assert (y0, y1) == (pytest.approx(-30.0, abs=0.05), pytest.approx(30.0, abs=0.05))
    c = occ.occupied_voxels()[0]
    assert c[:, 0].min() >= x0 - 1e-6 and c[:, 2].max() <= z1


def test_unknown_hazard_length_scales_the_map_term(default_scenario, default_map):
    """A shorter hazard length makes doubtful water riskier: every edge's map term grows as
    1 - exp(-I / H) predicts from the same integral I."""
    occupancy, _ = model.load_map(default_map[0])
    spec = model.mission_spec(default_scenario)
    o1 = model.roadmap_options(default_scenario)
    assert o1.unknown_hazard_length_m == default_scenario.roadmap.unknown_hazard_length_m == 100.0
    o2 = model.roadmap_options(default_scenario)
    o2.unknown_hazard_length_m = 25.0
    r1, r2 = (_core.mapping.build_roadmap(occupancy, spec, o) for o in (o1, o2))
    e1 = {(e.a, e.b): e.map_probability for e in r1.edges}
    e2 = {(e.a, e.b): e.map_probability for e in r2.edges}
    common = [k for k in e1 if k in e2 and 1e-6 < e1[k] < 0.5]
    assert len(common) > 3
    for k in common:
        integral = -np.log1p(-e1[k]) * 100.0
        assert e2[k] == pytest.approx(-np.expm1(-integral / 25.0), rel=1e-6)


def test_survey_parts_are_flown_in_order_with_their_pitch(default_scenario):
    d = default_scenario.to_dict()
    first = d["sonar"]["survey"]
    second = {"kind": "polyline", "points": [[30.0, 12.0, -16.0], [-40.0, 12.0, -16.0]], "speed_mps": 0.5,
              "pitch_deg": 5.0}
    d["sonar"]["survey"] = [first, second]
    two = scenario.from_dict(d)
    d["sonar"]["survey"] = first
    one = scenario.from_dict(d)
    d["sonar"]["survey"] = second
    only_second = scenario.from_dict(d)
    p_two, p_one, p_second = (model.survey_poses(x) for x in (two, one, only_second))
    assert len(p_two) == len(p_one) + len(p_second)
    np.testing.assert_array_equal(p_two[: len(p_one)], p_one)
    np.testing.assert_array_equal(p_two[len(p_one):], p_second)
    assert np.allclose(p_one[:, 4], np.radians(default_scenario.sonar.mount.pitch_deg))
    assert np.allclose(p_second[:, 4], np.radians(5.0))
    # 70 m at 0.5 m/s and 1 Hz: a ping every 0.5 m.
    assert len(p_second) == pytest.approx(70.0 / 0.5 + 1, abs=1)


def test_option_errors_name_the_scenario_key_not_the_cpp_field(default_scenario):
    """An options struct's validate() speaks of its C++ fields; through fill() (and
    _options.scenario_keys, which the CLI applies to every error) they read as the scenario's keys."""
    from riskplan import _options, refine

    # Settings the schema would refuse, made without it, reach the C++ check.
    bad = default_scenario.model_copy(update={"roadmap": default_scenario.roadmap.model_copy(
        update={"critical_clearance_m": 0.3})})
    with pytest.raises(ValueError) as e:
        model.roadmap_options(bad)
    assert str(e.value).startswith("roadmap.critical_clearance_m: expected more than vehicle_radius_m + margin_m")
    assert "RoadmapOptions" not in str(e.value)
    refine.refine_options(default_scenario)  # fills TimingOptions and RefineOptions (timing is derived)
    assert _options.scenario_keys("RefineOptions.timing: TimingOptions.slow_speed_mps: expected at most "
                                  "cruise_speed_mps (0.6), got 0.7") == \
        "vehicle.slow_speed_mps: expected at most cruise_speed_mps (0.6), got 0.7"
    model.sonar_model(default_scenario)
    assert _options.scenario_keys("SonarModel.beams: expected 1 to 1000000 beams, got 0") == \
        "sonar.beams: expected 1 to 1000000 beams, got 0"
    # Names that no scenario setting filled stay as they are.
    assert _options.scenario_keys("RoadmapOptions.threads: x; Foo.bar: y") == "RoadmapOptions.threads: x; Foo.bar: y"


def test_a_survey_with_too_many_pings_names_the_scenario_keys(default_scenario):
    # sonar.ping_rate_hz is at most 1000 Hz: a crawling survey makes the pings instead.
    d = default_scenario.to_dict()
    d["sonar"]["ping_rate_hz"] = 1000.0
    survey = d["sonar"]["survey"]
    (survey[0] if isinstance(survey, list) else survey)["speed_mps"] = 1e-6
    s = scenario.from_dict(d, source="big.yaml")
    with pytest.raises(ValueError) as e:
        model.survey_poses(s)
    speed = s.survey_parts()[0].speed_mps
    assert str(e.value) == (f"big.yaml: sonar.survey.speed_mps {speed:g} with sonar.ping_rate_hz 1000 makes more than "
                            "1e8 pings; raise sonar.survey.speed_mps or lower sonar.ping_rate_hz")
