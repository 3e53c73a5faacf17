"""``riskplan calibrate``: every roadmap edge flown in the simulation beside its predicted collision
probability (the Wilson interval against SciPy's), the edge_probabilities.json artifact, and
``riskplan model --edge-probabilities`` using the observed frequencies, edges matched by their
waypoints' names."""

import json
import subprocess
import sys
import textwrap

import pytest
from scipy import stats

from riskplan import _core, calibrate, cli

# Two tanks 6 m apart with a 4 m gap between them, the start east and the goal west of them; a
# coarse sonar survey from above. A large navigation error makes the passage between the tanks risky.
SCENARIO = textwrap.dedent("""\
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
        - {name: look, object: north_tank, required: false, pattern: {kind: station, position: [4.0, 3.0, -15.0]}}
    sonar:
      beams: 128
      elevation_rays: 2
      ping_rate_hz: 1.0
      mount: {offset: [0.2, 0.0, 0.0], pitch_deg: 60.0}
      survey: {kind: lawnmower, bounds: [-16.0, -8.0, 16.0, 8.0], spacing: 4.0, depths: [-6.0], speed_mps: 0.6}
    map:
      bounds: [-18.0, -10.0, -20.5, 18.0, 10.0, 0.0]
    roadmap:
      critical_clearance_m: 2.0
      max_edge_length_m: 30.0
    motion:
      unknown_space: free
    environment:
      navigation: {heading_bias_sigma_rad: 0.05, random_walk_m_per_sqrt_m: 0.2}
    simulation:
      seed: 5
    """)


def run(*args, check=True):
    p = subprocess.run([sys.executable, "-m", "riskplan", *map(str, args)], capture_output=True, text=True, timeout=300)
    if check and p.returncode != 0:
        raise AssertionError(f"riskplan {' '.join(map(str, args))}: exit {p.returncode}: {p.stderr}")
    return p


@pytest.fixture(scope="module")
def model_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("calibrate")
    sc = d / "gap.yaml"
    sc.write_text(SCENARIO)
    run("model", sc, "--out-dir", d / "model")
    return sc, d / "model"


@pytest.fixture(scope="module")
def calibrated(model_dir):
    sc, md = model_dir
    out = md.parent / "edges.json"
    p = run("calibrate", sc, "--model-dir", md, "--runs", "20", "--out", out, "--json")
    return json.loads(p.stdout), out


def test_every_edge_is_flown_beside_its_prediction(model_dir, calibrated):
    _, md = model_dir
    d, out = calibrated
    roadmap = _core.mapping.Roadmap.load(str(md / "roadmap.json"))
    names = [w.name for w in roadmap.waypoints]
    assert (d["format"], d["version"], d["runs"], d["seed"]) == ("riskplan.edge_probabilities", 1, 20, 5)
    assert len(d["edges"]) == len(roadmap.edges) >= 3
    for e, r in zip(d["edges"], roadmap.edges):
        assert (e["a"], e["b"]) == (names[r.a], names[r.b])
        assert e["predicted"] == r.collision_probability
        assert e["reason"] is None, e["reason"]
        assert e["observed"] == e["collisions"] / e["runs"] and e["runs"] == 20
        ci = stats.binomtest(e["collisions"], 20).proportion_ci(confidence_level=0.95, method="wilson")
        assert e["interval"] == pytest.approx([ci.low, ci.high], abs=1e-12)
        assert e["within"] == (e["interval"][0] <= e["predicted"] <= e["interval"][1])
        action = roadmap.actions[roadmap.find_action(e["action"])]
        assert (action.from_, action.to) == (r.a, r.b)
    assert d["summary"]["flown"] == len(d["edges"])
    assert d["summary"]["within"] == sum(e["within"] for e in d["edges"])
    # The artifact reads back, its paths relative to its folder.
    doc = calibrate.read(out)
    assert doc.model == "model/model.json" and doc.roadmap == "model/roadmap.json"
    # Some edge through the gap between the tanks collides with this navigation error.
    assert max(e["collisions"] for e in d["edges"]) > 0


def test_same_seed_same_frequencies(model_dir, calibrated):
    sc, md = model_dir
    d, _ = calibrated
    again = json.loads(run("calibrate", sc, "--model-dir", md, "--runs", "20", "--workers", "1", "--json").stdout)
    assert [e["collisions"] for e in again["edges"]] == [e["collisions"] for e in d["edges"]]


def test_model_uses_the_observed_probabilities(model_dir, calibrated, tmp_path):
    sc, md = model_dir
    d, out = calibrated
    # One entry written with its waypoints the other way round still matches its edge by name;
    # one that names no edge of the roadmap is reported.
    doc = json.loads(out.read_text())
    doc["edges"][0]["a"], doc["edges"][0]["b"] = doc["edges"][0]["b"], doc["edges"][0]["a"]
    extra = dict(doc["edges"][1], a="start", b="nowhere", edge=99)
    doc["edges"].append(extra)
    doc["model"] = str(md / "model.json")
    doc["roadmap"] = str(md / "roadmap.json")
    edited = tmp_path / "edges.json"
    edited.write_text(json.dumps(doc))
    m2 = json.loads(run("model", sc, "--map", md / "map.ot", "--out-dir", tmp_path / "m2", "--edge-probabilities",
                        edited, "--json").stdout)
    roadmap = _core.mapping.Roadmap.load(str(tmp_path / "m2" / "roadmap.json"))
    names = [w.name for w in roadmap.waypoints]
    observed = {frozenset((e["a"], e["b"])): e["observed"] for e in d["edges"]}
    for r in roadmap.edges:
        assert r.collision_probability == observed[frozenset((names[r.a], names[r.b]))]
    note = next(w for w in m2["warnings"] if "edges.json" in w)
    assert f"{len(roadmap.edges)} of {len(roadmap.edges)} edges" in note and "start-nowhere" in note, note


def test_bad_calibration_file_is_bad_input(model_dir, tmp_path):
    sc, md = model_dir
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": "riskplan.edge_probabilities", "version": 1, "scenario": "gap"}))
    p = run("model", sc, "--map", md / "map.ot", "--out-dir", tmp_path / "m3", "--edge-probabilities", bad,
            check=False)
    assert p.returncode == cli.EXIT_BAD_INPUT and "bad.json" in p.stderr and "missing key" in p.stderr, p.stderr
