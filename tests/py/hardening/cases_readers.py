"""Inputs the fuzz targets of riskplan's Python readers found (tests/fuzz/py), each now a clear
error or note (issue 18; rendered into the docs' table of bad inputs). The inputs themselves are in
the test (test_hardening_readers.py INPUTS)."""

_T = "tests/py/hardening/test_hardening_readers.py"

CASES = [
    dict(id="roadmap-json-bad-utf8-key", input="`roadmap.json` with the byte 0xff in a key",
         how="riskplan.refine.load_roadmap(PATH)", exit=None, message="ill-formed UTF-8 byte; last read: '\"\ufffd'",
         test=f"{_T}::test_regression[roadmap-json-bad-utf8-key]"),
    dict(id="trajectory-json-bad-utf8-number", input="a trajectory with the byte 0xd6 inside a number (`4.\\xd6`)",
         how="riskplan.refine.load_trajectory(PATH)", exit=None, message="invalid number; expected digit after '.'",
         test=f"{_T}::test_regression[trajectory-json-bad-utf8-number]"),
    dict(id="scenario-survey-without-kind", input="the shipped scenario with its survey's `kind` misspelt `kild`",
         how="riskplan.scenario.load(PATH)", exit=None,
         message="sonar.survey.kind: missing required key (expected one of 'lawnmower', 'polyline', 'approach')",
         test=f"{_T}::test_regression[scenario-survey-without-kind]"),
    dict(id="pipeline-json-a-list", input="`pipeline.json` holding a JSON list (`[1]`)",
         how="riskplan run SCENARIO --out DIR (DIR/pipeline.json)", exit=None,
         message="not used (a JSON list, expected 'riskplan.pipeline' version 1); every stage runs",
         test=f"{_T}::test_regression[pipeline-json-a-list]"),
    dict(id="pipeline-json-deep", input="`pipeline.json` nested 100,000 lists deep",
         how="riskplan run SCENARIO --out DIR (DIR/pipeline.json)", exit=None,
         message="invalid JSON: nested too deeply", test=f"{_T}::test_regression[pipeline-json-deep]"),
    dict(id="pipeline-json-bad-record", input="`pipeline.json` whose stage record is a list",
         how="riskplan run SCENARIO --out DIR (DIR/pipeline.json)", exit=None,
         message="stages.map: expected an object with 'outputs'", test=f"{_T}::test_regression[pipeline-json-bad-record]"),
    dict(id="artifact-long-unknown-key", input="`map.json` with an unknown key of 1,000,000 characters",
         how="riskplan.artifacts.read(PATH, MapFile)", exit=None, message="unknown key 'kkk",
         test=f"{_T}::test_regression[artifact-long-unknown-key]"),
    dict(id="stl-short-vertex-line", input="an ASCII STL with a `vertex` line of two numbers",
         how="riskplan.scenario.mesh_vertices(PATH) (a scenario's mesh)", exit=None,
         message=":3: expected 'vertex X Y Z' with three finite numbers, got 'vertex 1 2'",
         test=f"{_T}::test_regression[stl-short-vertex-line]"),
    dict(id="obj-nan-vertex", input="an OBJ with a vertex `v nan 0 0`",
         how="riskplan.scenario.mesh_vertices(PATH) (a scenario's mesh)", exit=None,
         message=":1: expected 'v X Y Z' with three finite numbers, got 'v nan 0 0'",
         test=f"{_T}::test_regression[obj-nan-vertex]"),
]
