"""The pipeline's artifact chain (docs/formats.md): ``riskplan map`` -> map.json, ``riskplan model``
-> model.json, ``riskplan sweep --out`` -> candidates.json, ``riskplan refine --candidates`` ->
refine.json. Each stage reads the previous stage's artifact: the same trajectories as refine's own
sweep, paths that resolve from another working directory after the folder is copied, the cost
unit stated everywhere a cost is, and one error class per kind of bad artifact, naming the file
and the key. The scenario is the default one with a coarse sonar (a survey of about a second)."""

import json
import shutil
import subprocess
import sys

import numpy as np
import pytest

from riskplan import _core, artifacts, cli, model, refine, scenario


def run(*args, cwd=None, check=True):
    p = subprocess.run([sys.executable, "-m", "riskplan", *map(str, args)], capture_output=True, text=True,
                       timeout=300, cwd=cwd)
    if check and p.returncode != 0:
        raise AssertionError(f"riskplan {' '.join(map(str, args))}: exit {p.returncode}: {p.stderr}")
    return p


def strict(text):
    def refuse(name):
        raise ValueError(f"{name} is not JSON")
    return json.loads(text, parse_constant=refuse)


def one_error(p, code=cli.EXIT_BAD_INPUT):
    """The one line a failed command prints (after its progress lines), and its exit code."""
    assert p.returncode == code, (p.returncode, p.stderr)
    errors = [line for line in p.stderr.splitlines() if not line.startswith(("riskplan: loading", "riskplan: note"))
              and "error" in line]
    assert len(errors) == 1 and "Traceback" not in p.stderr, p.stderr
    return errors[0]


@pytest.fixture(scope="module")
def coarse(repo, tmp_path_factory):
    """The default scenario with a coarse sonar (128 beams x 2 rays at 0.5 Hz)."""
    d = scenario.load(repo / "scenarios" / "tank_field.yaml").to_dict()
    d["sonar"].update({"beams": 128, "elevation_rays": 2, "ping_rate_hz": 0.5})
    path = tmp_path_factory.mktemp("scenario") / "coarse.yaml"
    scenario.dump(scenario.from_dict(d, source=str(path), base_dir=str(path.parent)), path)
    return path


@pytest.fixture(scope="module")
def chain(coarse, tmp_path_factory):
    """map -> model --map -> sweep --out -> refine --candidates, each with --json, in one folder;
    and refine's own pipeline (survey, model, sweep) in another."""
    work = tmp_path_factory.mktemp("chain")
    out = {"work": work}
    out["map"] = strict(run("map", coarse, "--out", work / "map.ot", "--no-quality", "--json").stdout)
    out["model"] = strict(run("model", coarse, "--map", work / "map.ot", "--out-dir", work / "model", "--json").stdout)
    out["sweep"] = strict(run("sweep", work / "model" / "domain.pddl", work / "model" / "problem.pddl", "--samples", "100",
                              "--gamma-range", "0.4", "1", "--gamma-seed", "1", "--out", work / "candidates.json",
                              "--json").stdout)
    out["refine"] = strict(run("refine", coarse, "--candidates", work / "candidates.json", "--out-dir", work / "refine",
                               "--json").stdout)
    full = tmp_path_factory.mktemp("full")
    out["full_dir"] = full
    out["full"] = strict(run("refine", coarse, "--out-dir", full, "--json").stdout)
    return out


def test_each_stage_prints_the_artifact_it_writes(chain):
    w = chain["work"]
    for key, path, fmt, version in (("map", "map.json", "riskplan.map", 1), ("model", "model/model.json", "riskplan.model", 1),
                                    ("sweep", "candidates.json", "riskplan.candidates", 2),
                                    ("refine", "refine/refine.json", "riskplan.refine", 1)):
        doc = chain[key]
        assert strict((w / path).read_text()) == doc, path
        assert list(doc)[:2] == ["format", "version"] and (doc["format"], doc["version"]) == (fmt, version)
    # Every path in an artifact is relative to the artifact's own folder.
    assert chain["map"]["map"] == "map.ot"
    assert (chain["model"]["map"], chain["model"]["domain"]) == ("../map.ot", "domain.pddl")
    assert [f["path"] for f in chain["sweep"]["files"]] == ["model/domain.pddl", "model/problem.pddl"]
    assert chain["sweep"]["model"] == "model/model.json"
    r = chain["refine"]
    assert (r["candidates"], r["model"], r["map"]) == ("../candidates.json", "../model/model.json", "../map.ot")
    assert all(p["trajectory"] == f"trajectories/{p['id']}.json" for p in r["plans"])
    # The candidates' files are the model's, by content.
    for f in chain["sweep"]["files"]:
        assert f["sha256"] == artifacts.sha256(w / f["path"])


def test_model_without_a_map_saves_its_survey_beside_the_model(chain, coarse, tmp_path):
    d = strict(run("model", coarse, "--out-dir", tmp_path / "m", "--sonar-seed", "1", "--json").stdout)
    assert d["map"] == "map.ot"
    info = artifacts.read(tmp_path / "m" / "map.json", artifacts.MapFile)
    assert (info.map, info.seed, info.quality.precision) == ("map.ot", 1, None)
    # The scenario's seed is 1 too: the same map as riskplan map's, hence the same model.
    assert (tmp_path / "m" / "map.ot").read_bytes() == (chain["work"] / "map.ot").read_bytes()
    assert (tmp_path / "m" / "domain.pddl").read_bytes() == (chain["work"] / "model" / "domain.pddl").read_bytes()
    other = strict(run("model", coarse, "--out-dir", tmp_path / "m2", "--sonar-seed", "7", "--json").stdout)
    assert artifacts.read(tmp_path / "m2" / "map.json", artifacts.MapFile).seed == 7
    assert (tmp_path / "m2" / "map.ot").read_bytes() != (tmp_path / "m" / "map.ot").read_bytes()
    assert other["waypoints"] >= len(scenario.load(coarse).waypoint_names())


def test_the_sweeps_candidates_refine_to_refines_own_trajectories(chain):
    """sweep -> candidates.json -> refine --candidates gives what refine's own pipeline gives: the
    same seeds survey the same map, sweep the same plans and refine them into the same files."""
    w, full = chain["work"], chain["full_dir"]
    mine, own = chain["refine"], chain["full"]
    assert len(mine["plans"]) >= 2
    assert [(p["id"], p["actions"], p["gamma_range"]) for p in mine["plans"]] == \
        [(p["id"], p["actions"], p["gamma_range"]) for p in own["plans"]]
    for p, q in zip(mine["plans"], own["plans"]):
        assert p["ok"] and q["ok"]
        assert (w / "refine" / p["trajectory"]).read_bytes() == (full / q["trajectory"]).read_bytes()
    # refine's own run saved each stage's artifact, equal to the chain's but for timings.
    assert (full / "map.ot").read_bytes() == (w / "map.ot").read_bytes()
    assert (full / "model" / "domain.pddl").read_bytes() == (w / "model" / "domain.pddl").read_bytes()
    theirs = strict((full / "candidates.json").read_text())
    for k in ("files", "model", "cost_unit_s", "settings", "gammas", "candidates"):
        assert theirs[k] == chain["sweep"][k], k
    assert own["candidates"] == "candidates.json" and own["timings"]["sweep_s"] > 0
    assert mine["timings"]["sweep_s"] == 0.0 and mine["timings"]["model_s"] == 0.0


def test_a_copied_folder_continues_the_pipeline_from_another_working_directory(chain, coarse, tmp_path):
    copy = tmp_path / "copy"
    shutil.copytree(chain["work"], copy, ignore=shutil.ignore_patterns("refine"))
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    # Sweep the copied model with relative paths from another folder: candidates.json's paths are
    # relative to its own folder, not to the working directory.
    run("sweep", "../copy/model/domain.pddl", "../copy/model/problem.pddl", "--samples", "100", "--gamma-range", "0.4",
        "1", "--gamma-seed", "1", "--out", "../copy/again.json", cwd=elsewhere)
    again = strict((copy / "again.json").read_text())
    assert again["files"] == chain["sweep"]["files"] and again["model"] == "model/model.json"
    # The files in the other order are the same model.
    other = strict(run("sweep", "../copy/model/problem.pddl", "../copy/model/domain.pddl", "--gammas", "1", "--json",
                       cwd=elsewhere).stdout)
    assert other["model"] == "../copy/model/model.json"
    # Refine the copied candidates.json from there, into a folder of its own.
    d = strict(run("refine", coarse, "--candidates", "../copy/candidates.json", "--out-dir", "out", "--json",
                   cwd=elsewhere).stdout)
    assert (d["candidates"], d["model"], d["map"]) == ("../../copy/candidates.json", "../../copy/model/model.json",
                                                       "../../copy/map.ot")
    back = artifacts.read(elsewhere / "out" / "refine.json", artifacts.RefineFile)
    for p, q in zip(back.plans, chain["refine"]["plans"]):
        path = artifacts.resolve(elsewhere / "out" / "refine.json", p.trajectory)
        assert refine.load_trajectory(path).to_json() == \
            refine.load_trajectory(chain["work"] / "refine" / q["trajectory"]).to_json()
    # The refine.json's references resolve to the copy's files.
    assert artifacts.resolve(elsewhere / "out" / "refine.json", back.map) == str(copy / "map.ot")


def test_the_cost_unit_is_stated_wherever_a_cost_is(chain, coarse, tmp_path):
    w = chain["work"]
    for name in ("domain.pddl", "problem.pddl"):
        assert (w / "model" / name).read_text().splitlines()[1] == \
            "; cost_unit_s = 60: one unit of total-cost is 60 s (costs are in minutes)."
    assert chain["model"]["options"]["cost_unit_s"] == 60.0 and chain["sweep"]["cost_unit_s"] == 60.0
    solve = strict(run("solve", w / "model" / "domain.pddl", w / "model" / "problem.pddl", "--json").stdout)
    assert solve["cost_unit_s"] == 60.0
    table = run("sweep", w / "model" / "domain.pddl", w / "model" / "problem.pddl", "--gammas", "1").stdout
    assert "costs in min (cost_unit_s = 60, stated by the model's files)" in table and "E[cost] (min)" in table
    # Another unit: half a minute per unit doubles every cost, and the files say so.
    d = scenario.load(coarse).to_dict()
    d["model"]["cost_unit_s"] = 30.0
    half = tmp_path / "half.yaml"
    scenario.dump(scenario.from_dict(d, source=str(half), base_dir=str(tmp_path)), half)
    m = strict(run("model", half, "--map", w / "map.ot", "--out-dir", tmp_path / "m30", "--json").stdout)
    assert m["options"]["cost_unit_s"] == 30.0
    files = [tmp_path / "m30" / "domain.pddl", tmp_path / "m30" / "problem.pddl"]
    s30 = strict(run("sweep", *files, "--gammas", "1", "--json").stdout)
    s60 = strict(run("sweep", w / "model" / "domain.pddl", w / "model" / "problem.pddl", "--gammas", "1", "--json").stdout)
    assert s30["cost_unit_s"] == 30.0
    assert s30["candidates"][0]["actions"] == s60["candidates"][0]["actions"]
    assert s30["candidates"][0]["expected_cost"] == pytest.approx(2 * s60["candidates"][0]["expected_cost"], rel=1e-3)
    assert "costs in x 30 s (cost_unit_s = 30" in run("sweep", *files, "--gammas", "1").stdout
    # Files that disagree on the unit are refused, naming both.
    p = run("sweep", w / "model" / "domain.pddl", files[1], "--gammas", "1", check=False)
    line = one_error(p)
    assert "state different cost units" in line and "cost_unit_s = 60" in line and "cost_unit_s = 30" in line


# --- map.json ------------------------------------------------------------------------------------


@pytest.fixture()
def map_copy(chain, tmp_path):
    """A copy of the chain's map and its map.json, to break."""
    shutil.copy(chain["work"] / "map.ot", tmp_path / "map.ot")
    shutil.copy(chain["work"] / "map.json", tmp_path / "map.json")
    return tmp_path / "map.ot", tmp_path / "map.json"


def _model_error(coarse, map_path, tmp_path):
    """The error of the model stage on this map, as the command prints it (one line, exit 4)."""
    p = run("model", coarse, "--map", map_path, "--out-dir", tmp_path / "model_out", check=False)
    assert not (tmp_path / "model_out" / "model.json").exists()
    return one_error(p)


def _artifact_error(fn, file):
    """The message of the ArtifactError ``fn()`` raises about ``file``, without the file's name."""
    with pytest.raises(ValueError) as e:
        fn()
    assert isinstance(e.value, _core.mapping.ArtifactError) and e.value.file == str(file), e.value
    assert str(e.value).startswith(str(file))
    return str(e.value)[len(str(file)):]


def test_a_map_without_its_map_json_is_refused_saying_how_to_make_one(coarse, map_copy, tmp_path):
    map_path, info = map_copy
    info.unlink()
    line = _model_error(coarse, map_path, tmp_path)
    assert line == (f"riskplan: error: {info}: no such file: every map needs its map.json beside it (run "
                    f"'riskplan map SCENARIO --out {map_path}' to make both)")


@pytest.mark.parametrize("edit, expected", [
    (lambda d: None, ": expected an object (a riskplan.map document), got null"),
    (lambda d: [d], ": expected an object (a riskplan.map document), got a list"),
    (lambda d: {k: v for k, v in d.items() if k != "format"}, ": no 'format' key: not a riskplan.map document"),
    (lambda d: {**d, "format": "riskplan.roadmap"}, ": format 'riskplan.roadmap' is not 'riskplan.map'"),
    (lambda d: {**d, "version": 2}, ": version 2 is newer than the 1 this riskplan reads"),
    (lambda d: {**d, "version": "1"}, ": version: expected an integer >= 1, got \"1\""),
    (lambda d: {k: v for k, v in d.items() if k != "sensor_model"}, ": missing key 'sensor_model'"),
    (lambda d: {**d, "sensor_model": {**d["sensor_model"], "prob_hit": None}},
     ": sensor_model.prob_hit: expected a number, got null"),
    (lambda d: {**d, "sensor_model": {**d["sensor_model"], "prob_hit": "high"}},
     ': sensor_model.prob_hit: expected a number, got "high"'),
    (lambda d: {**d, "sensor_model": {**d["sensor_model"], "prob_hit": 1.5}},
     ": sensor_model.prob_hit: expected a number < 1, got 1.5"),
    (lambda d: {**d, "sensor_model": {**d["sensor_model"], "occupancy_threshold": 0.05}},
     ": sensor_model.occupancy_threshold: expected a number between clamp_min (0.1192) and clamp_max (0.971), got 0.05"),
    (lambda d: {**d, "bounds": {"min_m": [0, 0, 0], "max_m": [1, 1]}}, ": bounds.max_m: expected a list of 3 values, got 2"),
    (lambda d: {**d, "seed": -1}, ": seed: expected an integer >= 0, got -1"),
    (lambda d: {**d, "seed": True}, ": seed: expected an integer, got true"),
    (lambda d: {**d, "survey": {**d["survey"], "pings": 2.5}}, ": survey.pings: expected an integer, got 2.5"),
    (lambda d: {**d, "extra": 1}, ": unknown key 'extra'"),
    (lambda d: {**d, "quality": {"precision": 0.9}}, ": quality: missing key 'recall'"),
    (lambda d: {**d, "map": "other.ot"}, ": map: describes 'other.ot', not the map 'map.ot' (run 'riskplan map"),
    (lambda d: {**d, "resolution_m": 0.25}, ": resolution_m: 0.25 m is not the resolution of map.ot (0.5 m)"),
])
def test_each_bad_map_json_is_an_error_naming_file_and_key(map_copy, edit, expected):
    map_path, info = map_copy
    info.write_text(json.dumps(edit(json.loads(info.read_text()))))
    message = _artifact_error(lambda: model.load_map(map_path), info)
    assert message.startswith(expected), message


def test_a_bad_map_json_stops_the_model_stage_in_one_line(coarse, map_copy, tmp_path):
    map_path, info = map_copy
    info.write_text(json.dumps({**json.loads(info.read_text()), "version": 2}))
    assert _model_error(coarse, map_path, tmp_path) == \
        f"riskplan: error: {info}: version 2 is newer than the 1 this riskplan reads"


def test_map_json_syntax_errors_name_the_line(map_copy):
    map_path, info = map_copy
    text = info.read_text()
    load = lambda: model.load_map(map_path)  # noqa: E731
    info.write_text(text.replace('"version": 1,', '"version": 1', 1))
    assert _artifact_error(load, info) == ":4:3: invalid JSON: Expecting ',' delimiter"
    info.write_text(text.replace('"seed": 1', '"seed": NaN', 1))
    assert _artifact_error(load, info) == ": invalid JSON: NaN is not a JSON number (RFC 8259)"
    info.write_text(text.replace('"seed": 1', '"seed": 1, "seed": 2', 1))
    assert _artifact_error(load, info) == ': invalid JSON: the key "seed" appears twice in one object'
    info.write_bytes(b'{"format": "\xff"}')
    assert _artifact_error(load, info) == ": invalid JSON: not UTF-8 text (byte 12)"
    info.write_text('{"format": "riskplan.map", "survey": ' + "[" * 40 + "]" * 40 + "}")
    assert _artifact_error(load, info) == \
        ": survey" + "[0]" * 15 + ": nested deeper than 16 levels (riskplan artifacts nest a few levels)"
    info.write_text('{"survey": ' + "[" * 100000 + "]" * 100000 + "}")
    assert _artifact_error(load, info) == ": invalid JSON: nested too deeply"


def test_the_loaded_map_is_configured_from_map_json_not_the_scenario(chain, coarse, map_copy, tmp_path):
    """A scenario whose map settings differ from the map's gets a note naming each key, and the
    model is the one the map's own settings give."""
    map_path, info = map_copy
    d = scenario.load(coarse).to_dict()
    d["map"].update({"prob_hit": 0.8, "clamp_min": 0.2})
    other = tmp_path / "other.yaml"
    scenario.dump(scenario.from_dict(d, source=str(other), base_dir=str(tmp_path)), other)
    p = run("model", other, "--map", map_path, "--out-dir", tmp_path / "m", "--json")
    doc = strict(p.stdout)
    assert len(doc["warnings"]) == 1
    note = doc["warnings"][0]
    assert note.startswith(f"{info}: the map was made with map.prob_hit 0.7 (the scenario's: 0.8); "
                           "map.clamp_min 0.1192 (the scenario's: 0.2): the map's own settings are used")
    assert f"riskplan: warning: {note}" in p.stderr
    # The same roadmap as with the map's own scenario (clamp_min enters every edge's map risk).
    mine = json.loads((tmp_path / "m" / "roadmap.json").read_text())
    theirs = json.loads((chain["work"] / "model" / "roadmap.json").read_text())
    assert mine["edges"] == theirs["edges"] and mine["waypoints"] == theirs["waypoints"]
    occupancy, loaded = model.load_map(map_path)
    assert occupancy.sensor_model.clamp_min == loaded.sensor_model.clamp_min == 0.1192
    assert tuple(occupancy.bounds[0]) == tuple(loaded.bounds.min_m)


# --- candidates.json -----------------------------------------------------------------------------


@pytest.fixture()
def cands_copy(chain, tmp_path):
    """The chain's candidates.json, copied beside the chain's model (a folder of its own)."""
    w = tmp_path / "w"
    shutil.copytree(chain["work"], w, ignore=shutil.ignore_patterns("refine"))
    return w / "candidates.json"


def _refine_error(coarse, cands, tmp_path, *extra):
    p = run("refine", coarse, "--candidates", cands, "--out-dir", tmp_path / "refined", *extra, check=False)
    assert not (tmp_path / "refined" / "refine.json").exists()
    return one_error(p)


@pytest.mark.parametrize("edit, expected", [
    (lambda d: None, ": expected an object (a riskplan.candidates document), got null"),
    (lambda d: [], ": expected an object (a riskplan.candidates document), got an empty list"),
    (lambda d: {**d, "version": 9}, ": version 9 is newer than the 2 this riskplan reads"),
    (lambda d: {**d, "format": "riskplan.refine"}, ": format 'riskplan.refine' is not 'riskplan.candidates'"),
    (lambda d: {k: v for k, v in d.items() if k != "candidates"}, ": missing key 'candidates'"),
    (lambda d: {**d, "candidates": {}}, ": candidates: expected a list, got an empty object"),
    (lambda d: {**d, "candidates": [{**d["candidates"][0], "gammas": [0.5, 1.5]}] + d["candidates"][1:]},
     ": candidates[0].gammas[1]: expected a number <= 1, got 1.5"),
    (lambda d: {**d, "candidates": [{**d["candidates"][0], "actions": None}]}, ": candidates[0].actions: expected a list, got null"),
    (lambda d: {**d, "candidates": [{**d["candidates"][0], "schema": "x"}]},
     ": candidates[0].schema: expected the actions joined by ' -> '"),
    (lambda d: {**d, "candidates": [d["candidates"][0], d["candidates"][0]]}, ": candidates[1].id: the id 'P1' is used"),
    (lambda d: {**d, "cost_unit_s": 0}, ": cost_unit_s: expected a number > 0, got 0"),
    (lambda d: {**d, "settings": {**d["settings"], "gammas": [0.5]}}, ": settings.samples: expected null with an explicit"),
    (lambda d: {**d, "files": [{**d["files"][0], "sha256": "abc"}]}, ": files[0].sha256: expected a SHA-256 digest"),
])
def test_each_bad_candidates_file_is_an_error_naming_file_and_key(coarse, cands_copy, tmp_path, edit, expected):
    cands_copy.write_text(json.dumps(edit(json.loads(cands_copy.read_text()))))
    message = _artifact_error(lambda: refine.refine(coarse, out_dir=tmp_path / "o", candidates=cands_copy), cands_copy)
    assert message.startswith(expected), message
    assert not (tmp_path / "o" / "refine.json").exists()


def test_a_bad_candidates_file_stops_refine_in_one_line(coarse, cands_copy, tmp_path):
    cands_copy.write_text("null")
    assert _refine_error(coarse, cands_copy, tmp_path) == \
        f"riskplan: error: {cands_copy}: expected an object (a riskplan.candidates document), got null"


def test_a_plan_action_the_model_does_not_have_is_named(coarse, cands_copy, tmp_path):
    d = json.loads(cands_copy.read_text())
    c = d["candidates"][1]
    c["actions"][2] = "(move-start-atlantis)"
    c["schema"] = " -> ".join(c["actions"])
    cands_copy.write_text(json.dumps(d))
    roadmap = cands_copy.parent / "model" / "roadmap.json"
    n = len(json.loads(roadmap.read_text())["actions"])
    assert _refine_error(coarse, cands_copy, tmp_path) == (
        f"riskplan: error: {cands_copy}: candidates[1].actions[2]: plan action '(move-start-atlantis)' is not in the "
        f"roadmap's action table of {n} actions (the model and the roadmap must come from the same 'riskplan model' "
        f"run) ({roadmap}, candidate {c['id']})")
    # Every plan is resolved before the first is refined: no trajectory of P1 either.
    assert not (tmp_path / "refined" / "trajectories" / "P1.json").exists()


def test_candidates_whose_model_moved_or_changed_are_refused(coarse, cands_copy, tmp_path):
    # The candidates file alone, away from its model: the model files are not where it says.
    alone = tmp_path / "alone" / "candidates.json"
    alone.parent.mkdir()
    shutil.copy(cands_copy, alone)
    line = _refine_error(coarse, alone, tmp_path)
    assert line.startswith(f"riskplan: error: {alone}: files[0].path: {tmp_path / 'alone' / 'model' / 'domain.pddl'} "
                           "does not exist (the model files moved?")
    # The model rebuilt (here: edited) since the sweep.
    domain = cands_copy.parent / "model" / "domain.pddl"
    domain.write_text(domain.read_text() + "\n; edited\n")
    assert _refine_error(coarse, cands_copy, tmp_path) == \
        f"riskplan: error: {cands_copy}: files[0].sha256: {domain} changed since the sweep (sweep it again)"


def test_a_model_dir_or_map_other_than_the_candidates_ones_is_refused(chain, coarse, cands_copy, tmp_path):
    line = _refine_error(coarse, cands_copy, tmp_path, "--model-dir", chain["work"] / "model")
    assert line.startswith(f"riskplan: error: {cands_copy}: model: the candidates come from the model in "
                           f"{cands_copy.parent / 'model'}, not from the model folder {chain['work'] / 'model'} given")
    line = _refine_error(coarse, cands_copy, tmp_path, "--map", chain["work"] / "map.ot")
    model_json = cands_copy.parent / "model" / "model.json"
    assert line == (f"riskplan: error: {model_json}: map: the model was built on {cands_copy.parent / 'map.ot'}, "
                    f"not on the map {chain['work'] / 'map.ot'} given")
    # The same folder and map, named again, are fine.
    d = strict(run("refine", coarse, "--candidates", cands_copy, "--model-dir", cands_copy.parent / "model", "--map",
                   cands_copy.parent / "map.ot", "--out-dir", tmp_path / "ok", "--json").stdout)
    assert [p["id"] for p in d["plans"]] == [p["id"] for p in chain["refine"]["plans"]]


def test_candidates_of_ppddl_that_is_not_a_riskplan_model_cannot_be_refined(coarse, tank_field, tmp_path):
    run("sweep", *tank_field, "--gammas", "1", "--out", tmp_path / "c.json")
    d = strict((tmp_path / "c.json").read_text())
    assert d["model"] is None and d["cost_unit_s"] is None
    line = _refine_error(coarse, tmp_path / "c.json", tmp_path)
    assert line.startswith(f"riskplan: error: {tmp_path / 'c.json'}: model: null: the candidates were swept from PPDDL "
                           "files that are not a 'riskplan model' folder")


def test_a_model_folder_without_model_json_is_refused_saying_how_to_make_one(chain, coarse, tmp_path):
    folder = tmp_path / "old_model"
    shutil.copytree(chain["work"] / "model", folder)
    (folder / "model.json").unlink()
    p = run("refine", coarse, "--model-dir", folder, "--out-dir", tmp_path / "o", check=False)
    assert one_error(p) == (f"riskplan: error: {folder / 'model.json'}: no such file: expected a folder written by "
                            f"'riskplan model' (run 'riskplan model SCENARIO --map MAP --out-dir {folder}')")


# --- refine.json ---------------------------------------------------------------------------------


def test_refine_json_reads_back_and_bad_ones_name_the_key(chain, tmp_path):
    path = chain["work"] / "refine" / "refine.json"
    doc = artifacts.read(path, artifacts.RefineFile)
    assert doc.document() == chain["refine"]
    good = json.loads(path.read_text())

    def bad(edit):
        p = tmp_path / "refine.json"
        p.write_text(json.dumps(edit(json.loads(json.dumps(good)))))
        with pytest.raises(ValueError) as e:
            artifacts.read(p, artifacts.RefineFile)
        assert isinstance(e.value, _core.mapping.ArtifactError) and e.value.file == str(p)
        return str(e.value)[len(str(p)):]

    def plan(**kv):
        return lambda d: {**d, "plans": [{**d["plans"][0], **kv}]}

    assert bad(plan(trajectory=None)) == (": plans[0].trajectory: expected the trajectory, low_level_length_m and "
                                          "duration_s of a refined plan (ok: true), got null")
    assert bad(plan(ok=False)) == (": plans[0].failed_action: expected the failed action's index and the reason of a "
                                   "plan not refined (ok: false), got null")
    assert bad(plan(duration_s=-1)) == ": plans[0].duration_s: expected a number >= 0, got -1"
    assert bad(plan(low_level_length=1.0)) == ": plans[0]: unknown key 'low_level_length'"
    assert bad(lambda d: {**d, "timings": {}}) == ": timings: missing key 'map_s'"
    assert bad(lambda d: {**d, "version": 0}) == ": version: expected an integer >= 1, got 0"
    assert bad(lambda d: {**d, "map": ""}) == ': map: expected a non-empty string, got ""'


def test_every_artifact_class_round_trips_through_its_reader(chain):
    w = chain["work"]
    for path, cls in ((w / "map.json", artifacts.MapFile), (w / "model" / "model.json", artifacts.ModelFile),
                      (w / "candidates.json", artifacts.CandidatesFile), (w / "refine" / "refine.json", artifacts.RefineFile)):
        doc = artifacts.read(path, cls)
        assert doc.document() == strict(path.read_text())
        assert artifacts.FORMATS[cls.FORMAT] is cls
    c = artifacts.read(w / "candidates.json", artifacts.CandidatesFile)
    for cand in c.candidates:
        assert cand.schema_ == " -> ".join(cand.actions) and len(cand.certainty_equivalents) == len(cand.gammas)
    # The candidates' gammas partition the sweep's feasible gammas.
    feasible = sorted(set(c.gammas) - set(c.infeasible_gammas))
    np.testing.assert_array_equal(sorted(g for cand in c.candidates for g in cand.gammas), feasible)
    assert len(c.gammas) == c.settings.samples == 100
