"""Scenario files: the YAML description of a mission, validated into frozen pydantic models.

A scenario holds everything the pipeline reads (DESIGN §1, §4): the ``scene`` (structures built
from primitives, the seafloor), the ``mission`` (start pose, goal, inspection targets), the
``routes`` written by hand (waypoints and inspections, refined and assessed beside the planner's
candidates), the ``sonar`` and its survey path, the occupancy ``map``, the ``roadmap`` and its collision model,
the PPDDL ``model``, the ``vehicle`` (its speeds and physics), the gamma ``sweep``, the refinement
of plans into trajectories (``motion``), and what the simulation flies in (``environment``: water,
current, navigation error, perturbations) and how (``simulation``). ``scenarios/README.md`` documents every key, its unit and its
default (:func:`schema_reference` prints the same table), and ``scenarios/scenario.schema.json``
is the JSON Schema of the file (:func:`json_schema`); ``python -m riskplan.scenario --schema FILE
--readme FILE`` regenerates both.

Each setting is defined once, in the models of ``riskplan.scenario.settings`` (and ``scene``,
``mission``): its name, type, default, bounds and a line of documentation. A setting that a C++
options struct also has carries the C++ field's name, unit suffix included (``vehicle_radius_m``,
``corner_radius_m``, ``cost_unit_s``), and ``riskplan._options.fill`` copies the scenario's
settings into the struct by that name. Defaults are declared here, in the models, rather than
read from the default-constructed C++ structs: reading a scenario, its JSON Schema and its key
reference need no compiled extension, and a file means the same whatever build reads it; a test
(``tests/py/test_scenario_options.py``) checks every such default against the C++ struct's.

Validation is strict: unknown keys, wrong types (a bool is not a number, 512.5 is not an
integer), non-finite numbers, values out of range (integers that reach C++ within their C++
type), missing required keys, bad names and references between sections are all errors, raised
as one :class:`ScenarioError` whose message names the file, the line, the key path, the bad value
and what was expected::

    scenarios/bad.yaml:12:9: scene.objects[3].dimensions.radius: expected a number > 0, got -1

Units: lengths in metres and angles in radians unless the key's suffix says otherwise
(``_deg``, ``_s``, ``_hz``, ``_mps``, ``_mps2`` ...; ``_m`` and ``_rad`` where the C++ field's name
has them). The world frame has z up; the sea surface is z = 0 and the seafloor is
``scene.seafloor_z``.

>>> from riskplan import scenario
>>> s = scenario.load("scenarios/tank_field.yaml")            # doctest: +SKIP
>>> [t.name for t in s.mission.targets]                          # doctest: +SKIP
>>> prims = scenario.scene_spec(s)                               # world-frame primitives
"""

from riskplan.scenario.assessment import AssessmentConfig
from riskplan.scenario.base import Pose
from riskplan.scenario.document import SCHEMA_VERSION, Scenario
from riskplan.scenario.errors import ScenarioError
from riskplan.scenario.geometry import (Primitive, build_scene, clearance, mesh_vertices,
                                        object_bounding_circles, scene_spec)
from riskplan.scenario.mission import HelixPattern, Mission, StationPattern, Target
from riskplan.scenario.routes import Route, RouteLeg
from riskplan.scenario.reference import json_schema, json_schema_text, schema_reference
from riskplan.scenario.scene import (KINDS, Box, BoxObject, BoxPart, Capsule, CapsuleObject, CapsulePart,
                                     CompositeObject, CompositePart, Cylinder, CylinderObject, CylinderPart,
                                     Mesh, MeshObject, MeshPart, Part, Scene, SceneObject, Sphere, SphereObject,
                                     SpherePart)
from riskplan.scenario.settings import (ApproachSurvey, LawnmowerSurvey, MapConfig, ModelConfig, MotionConfig,
                                        PolylineSurvey, RoadmapConfig, SonarConfig, SonarMount, SweepConfig,
                                        Waypoint)
from riskplan.scenario.simulation import (ControllerConfig, CurrentConfig, EnvironmentConfig, NavigationConfig,
                                          PerturbationConfig, SimulationConfig, ThrusterConfig, ThrusterMount,
                                          VehicleConfig)
from riskplan.scenario.yaml_io import dump, dumps, from_dict, load, loads

__all__ = [
    "ScenarioError",
    "Scenario",
    "Pose",
    "Scene",
    "SceneObject",
    "Part",
    "KINDS",
    "Cylinder",
    "Box",
    "Sphere",
    "Capsule",
    "Mesh",
    "CylinderObject",
    "BoxObject",
    "SphereObject",
    "CapsuleObject",
    "MeshObject",
    "CompositeObject",
    "CylinderPart",
    "BoxPart",
    "SpherePart",
    "CapsulePart",
    "MeshPart",
    "CompositePart",
    "Mission",
    "Target",
    "HelixPattern",
    "StationPattern",
    "Route",
    "RouteLeg",
    "Waypoint",
    "SonarConfig",
    "SonarMount",
    "LawnmowerSurvey",
    "PolylineSurvey",
    "ApproachSurvey",
    "MapConfig",
    "RoadmapConfig",
    "ModelConfig",
    "VehicleConfig",
    "ThrusterConfig",
    "ThrusterMount",
    "EnvironmentConfig",
    "CurrentConfig",
    "NavigationConfig",
    "PerturbationConfig",
    "SimulationConfig",
    "ControllerConfig",
    "MotionConfig",
    "SweepConfig",
    "AssessmentConfig",
    "Primitive",
    "SCHEMA_VERSION",
    "load",
    "loads",
    "from_dict",
    "dump",
    "dumps",
    "scene_spec",
    "build_scene",
    "clearance",
    "object_bounding_circles",
    "mesh_vertices",
    "schema_reference",
    "json_schema",
    "json_schema_text",
]
