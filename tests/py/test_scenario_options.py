"""The scenario's settings in the C++ options structs: every C++ field filled from the setting of
its name (or named as derived or left to the library), the defaults the same on both sides, and
every value the schema accepts accepted by the structs' validate() (values just outside it are
ScenarioErrors naming the file's key)."""

import math
import textwrap

import pytest

import numpy as np

from riskplan import _core, model, refine, simulate
from riskplan import scenario as S
from riskplan._options import OptionsError, cpp_fields, fill
from riskplan.scenario import reference

MINI = textwrap.dedent("""\
    name: mini
    scene:
      seafloor_z: -20.0
      objects:
        - {name: tank, kind: cylinder, pose: [0.0, 0.0, -16.0, 0.0], inspectable: true,
           dimensions: {radius: 1.0, height: 8.0}}
    mission:
      start: [10.0, 0.0, -15.0, 0.0]
      goal: [-10.0, 0.0, -15.0]
      targets:
        - {name: look, object: tank, pattern: {kind: station, position: [4.0, 0.0, -15.0]}}
        - name: around
          object: tank
          pattern: {kind: helix, center: [0.0, 0.0, -15.0], radius_m: 3.0, turns: 1.0, dz_m: 1.0}
    """)

UINT64_MAX = 2**64 - 1


@pytest.fixture(scope="module")
def mini():
    return S.loads(MINI)


def _builders(s):
    """Every C++ options object the pipeline builds from a scenario, by name."""
    helix = next(t.pattern for t in s.mission.targets if t.pattern.kind == "helix")
    return {"SonarModel": model.sonar_model(s), "SensorModel": model.sensor_model(s),
            "RoadmapOptions": model.roadmap_options(s), "ModelOptions": model.model_options(s),
            "RefineOptions": refine.refine_options(s), "TimingOptions": refine.refine_options(s).timing,
            "HelixSpec": refine._helix_spec(helix), **_sim_builders(s)}


def _sim_builders(s):
    c = simulate.sim_config(s)
    return {"VehicleParams": c.vehicle, "ThrusterParams": c.vehicle.thrusters, "Thruster": c.vehicle.thrusters.layout[0],
            "EnvironmentParams": c.environment, "CurrentParams": c.current, "NavigationParams": c.navigation,
            "ControllerParams": c.controller, "SimOptions": c.options}


def _sources(s):
    """The sections each struct is filled from (as model.py and refine.py fill them)."""
    helix = next(t.pattern for t in s.mission.targets if t.pattern.kind == "helix")
    return {"SonarModel": [s.sonar], "SensorModel": [s.map], "RoadmapOptions": [s.roadmap, s.map, s.vehicle],
            "ModelOptions": [s.model], "RefineOptions": [s.motion, s.roadmap],
            "TimingOptions": [s.vehicle, s.roadmap, s.motion], "HelixSpec": [helix],
            "VehicleParams": [s.vehicle], "ThrusterParams": [s.vehicle.thrusters], "Thruster": [s.vehicle.thrusters.layout[0]],
            "EnvironmentParams": [s.environment], "CurrentParams": [s.environment.current],
            "NavigationParams": [s.environment.navigation], "ControllerParams": [s.simulation.controller],
            "SimOptions": [s.simulation]}


def _plain(v):
    if hasattr(type(v), "__members__"):
        return v.name
    if isinstance(v, np.ndarray):
        return tuple(v.reshape(-1).tolist())
    if isinstance(v, (list, tuple)):
        return tuple(_plain(x) for x in v)
    if hasattr(type(v), "model_fields"):  # a section: its keys
        return tuple((n, _plain(getattr(v, n))) for n in type(v).model_fields)
    if not isinstance(v, (str, int, float)) and v is not None and cpp_fields(v):  # a C++ struct: its fields
        return tuple((n, _plain(getattr(v, n))) for n in cpp_fields(v))
    return v


def test_every_cpp_field_is_a_setting_derived_or_left_to_the_library(mini):
    """Each field of each struct either holds the scenario setting of its name or is one the
    builders name as derived or library; nothing else is left at its C++ default unnoticed."""
    named = {"RoadmapOptions": set(model.ROADMAP_LIBRARY) | {"threads"},
             "ModelOptions": set(model.MODEL_LIBRARY) | {"domain_name", "problem_name"},
             "RefineOptions": set(refine.REFINE_LIBRARY) | {"unknown_space", "timing"},
             "TimingOptions": set(refine.TIMING_LIBRARY), "VehicleParams": {"thrusters"}, "ThrusterParams": {"layout"}}
    built, sources = _builders(mini), _sources(mini)
    for what, obj in built.items():
        for name in cpp_fields(obj):
            holders = [sec for sec in sources[what] if name in type(sec).model_fields]
            if name in named.get(what, ()):
                continue
            assert len(holders) == 1, f"{what}.{name}"
            assert _plain(getattr(obj, name)) == _plain(getattr(holders[0], name)), f"{what}.{name}"
    assert built["ModelOptions"].domain_name == "mini" and built["ModelOptions"].problem_name == "mini-mission"


def test_a_cpp_field_without_a_setting_is_an_error(mini):
    """As with a new C++ field that no scenario key, derived value or library default covers."""
    with pytest.raises(OptionsError, match=r"RoadmapOptions\.cruise_speed_mps"):
        fill(_core.mapping.RoadmapOptions(), [mini.roadmap, mini.map], derived={"threads": 0}, library=model.ROADMAP_LIBRARY)
    with pytest.raises(OptionsError, match=r"RoadmapOptions\.margin_m"):
        fill(_core.mapping.RoadmapOptions(), [mini.roadmap, mini.map, mini.vehicle], derived={"threads": 0})
    with pytest.raises(OptionsError, match=r"no such field\(s\) nav_sigma"):
        fill(_core.mapping.RoadmapOptions(), [mini.roadmap, mini.map, mini.vehicle], derived={"threads": 0},
             library=(*model.ROADMAP_LIBRARY, "nav_sigma"))
    # A name two sections have would be ambiguous.
    with pytest.raises(OptionsError, match=r"RefineOptions\.seed: in MotionConfig and SonarConfig"):
        fill(_core.motion.RefineOptions(), [mini.motion, mini.roadmap, mini.sonar],
             derived={"unknown_space": "free", "timing": _core.motion.TimingOptions()}, library=refine.REFINE_LIBRARY)


def test_defaults_are_the_cpp_defaults():
    """The defaults declared in the models equal those of the default-constructed structs."""
    classes = {_core.mapping.SonarModel: [S.SonarConfig], _core.mapping.SensorModel: [S.MapConfig],
               _core.mapping.RoadmapOptions: [S.RoadmapConfig, S.MapConfig, S.VehicleConfig],
               _core.mapping.ModelOptions: [S.ModelConfig],
               _core.motion.RefineOptions: [S.MotionConfig, S.RoadmapConfig],
               _core.motion.TimingOptions: [S.VehicleConfig, S.RoadmapConfig, S.MotionConfig],
               _core.motion.HelixSpec: [S.HelixPattern],
               _core.sim.VehicleParams: [S.VehicleConfig], _core.sim.ThrusterParams: [S.ThrusterConfig],
               _core.sim.EnvironmentParams: [S.EnvironmentConfig], _core.sim.CurrentParams: [S.CurrentConfig],
               _core.sim.NavigationParams: [S.NavigationConfig], _core.sim.Perturbation: [S.PerturbationConfig],
               _core.sim.ControllerParams: [S.ControllerConfig], _core.sim.SimOptions: [S.SimulationConfig]}
    compared = 0
    for cls, models in classes.items():
        obj, what = cls(), cls.__name__
        for name in cpp_fields(obj):
            for m in models:
                f = m.model_fields.get(name)
                if f is not None and not f.is_required():
                    assert _plain(getattr(obj, name)) == _plain(f.default), f"{m.__name__}.{name} vs {what}.{name}"
                    compared += 1
    assert compared >= 100
    # The thruster layout: the C++ default (the BlueROV2 Heavy's) entry by entry.
    layout = _core.sim.ThrusterParams().layout
    assert len(layout) == len(S.ThrusterConfig().layout) == 8
    for cpp, py in zip(layout, S.ThrusterConfig().layout):
        assert np.allclose(cpp.position_m, py.position_m, rtol=0, atol=1e-15), (cpp.position_m, py.position_m)
        assert np.allclose(cpp.direction, py.direction, rtol=0, atol=1e-15), (cpp.direction, py.direction)


def _bounded_fields():
    """(key path, boundary values the schema accepts, values just outside) of every numeric
    setting that reaches a C++ struct."""
    schema = S.json_schema()
    defs = schema["$defs"]
    sections = {"sonar": "SonarConfig", "map": "MapConfig", "roadmap": "RoadmapConfig", "model": "ModelConfig",
                "vehicle": "VehicleConfig", "motion": "MotionConfig"}
    out = []
    sections.update({"vehicle.thrusters": "ThrusterConfig", "environment": "EnvironmentConfig",
                     "environment.current": "CurrentConfig", "environment.navigation": "NavigationConfig",
                     "simulation": "SimulationConfig", "simulation.controller": "ControllerConfig"})
    for sec, d in [*sections.items(), ("mission.targets.1.pattern", "HelixPattern")]:
        for name, prop in defs[d]["properties"].items():
            prop = reference.resolve(prop)
            if prop.get("type") not in ("number", "integer"):
                continue
            integer = prop["type"] == "integer"
            inside, outside = [], []
            for key, step in (("minimum", 0), ("exclusiveMinimum", 1), ("maximum", 0), ("exclusiveMaximum", -1)):
                if key not in prop:
                    continue
                b = prop[key]
                up = key in ("minimum", "exclusiveMinimum")
                if integer:
                    inside.append(b + step)
                    outside.append(b + step + (-1 if up else 1))
                else:
                    toward = math.inf if up else -math.inf
                    inside.append(b if step == 0 else math.nextafter(b, toward))
                    outside.append(math.nextafter(b, -toward) if step == 0 else b)
            if "maximum" not in prop and "exclusiveMaximum" not in prop:
                inside.append(10**6 if integer else 1e300)
            out.append((f"{sec}.{name}", inside, outside))
    return out


def _set(data, key, value):
    node = data
    parts = [int(k) if k.isdigit() else k for k in key.split(".")]
    for k in parts[:-1]:
        node = node.setdefault(k, {}) if isinstance(k, str) else node[k]
    node[parts[-1]] = value


def test_cpp_accepts_every_value_the_schema_accepts(mini):
    """Values on each bound the schema accepts: the builders' validate() accepts them too, or
    the scenario is rejected by a check across keys that names the file's key (never a C++
    field). Values just past each bound are ScenarioErrors naming the key."""
    fields = _bounded_fields()
    assert len(fields) >= 40
    checked = 0
    for key, inside, outside in fields:
        for v in inside:
            d = mini.to_dict()
            _set(d, key, v)
            try:
                s = S.from_dict(d)
            except S.ScenarioError as e:
                assert e.key and "Options." not in str(e) and "SonarModel" not in str(e), (key, v, str(e))
                continue
            built = _builders(s)
            _core.mapping.OccupancyMap(s.map.resolution_m)
            built["RefineOptions"].validate()
            checked += 1
        for v in outside:
            d = mini.to_dict()
            _set(d, key, v)
            with pytest.raises(S.ScenarioError) as ei:
                S.from_dict(d)
            msg = str(ei.value)
            assert ei.value.key.replace("[", ".").replace("]", "") == key, (key, v, msg)
            assert "Options." not in msg and "SonarModel." not in msg and "HelixSpec." not in msg, msg
    assert checked >= 60


def test_speeds_and_clearances_on_their_cross_bounds(mini):
    """The checks across keys are as strict as TimingOptions and RoadmapOptions: equal speeds, and
    a critical clearance a hair above the refiner's collision radius, are accepted by both."""
    d = mini.to_dict()
    d["vehicle"].update(max_speed_mps=0.5, cruise_speed_mps=0.5, slow_speed_mps=0.5)
    d["mission"]["targets"][1]["pattern"]["speed_mps"] = 0.5
    d["roadmap"].update(vehicle_radius_m=0.4, critical_clearance_m=math.nextafter(0.4 + 0.1, 1.0))
    s = S.from_dict(d)
    _builders(s)
    d["roadmap"]["critical_clearance_m"] = 0.4 + 0.1
    with pytest.raises(S.ScenarioError, match=r"roadmap\.critical_clearance_m: expected a clearance > "):
        S.from_dict(d)
    d["roadmap"]["critical_clearance_m"] = 3.0
    d["map"].update(clamp_min=0.2, occupancy_threshold=math.nextafter(0.2, 1.0))
    model.sensor_model(S.from_dict(d))
    d["map"]["occupancy_threshold"] = 0.2
    with pytest.raises(S.ScenarioError, match=r"map\.occupancy_threshold: expected a number between clamp_min"):
        S.from_dict(d)


def test_extreme_integers_reach_cpp(mini, tmp_path):
    """The largest seeds and counts the schema accepts convert to their C++ types."""
    d = mini.to_dict()
    d["sonar"].update(seed=UINT64_MAX, beams=1_000_000, elevation_rays=10_000)
    d["motion"].update(seed=UINT64_MAX, max_iterations=UINT64_MAX)
    d["sweep"]["seed"] = UINT64_MAX
    s = S.from_dict(d)
    o = refine.refine_options(s)
    assert (o.seed, o.max_iterations) == (UINT64_MAX, UINT64_MAX)
    sonar = model.sonar_model(s)
    assert (sonar.beams, sonar.elevation_rays) == (1_000_000, 10_000)
    assert len(_core.ppddl.sample_gammas(3, 0.4, 1.0, s.sweep.seed)) == 3
    small = S.from_dict({**mini.to_dict(), "sonar": {"beams": 4, "elevation_rays": 1, "seed": UINT64_MAX}})
    scan = _core.mapping.sonar_survey(S.build_scene(small), model.sonar_model(small), model.survey_poses(small)[:2],
                              small.sonar.seed)
    assert scan.num_pings == 2
