"""The Python readers under bad input (issue 18): every input a fuzzer found that raised an error
its reader does not document, kept as a regression test, and a deterministic (seeded) run of a few
hundred mutations of each seed file per reader. The targets are tests/fuzz/py/readers.py's (atheris
runs them for longer: tests/fuzz/py/fuzz_readers.py)."""

import json
import os
import random
import sys

import pytest
import yaml

from cases_readers import CASES

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "fuzz", "py"))
import readers  # noqa: E402

TARGETS = readers.targets()
BY_ID = {c["id"]: c for c in CASES}

#: Extreme values a mutation puts in place of a JSON value or a YAML scalar.
_ODD = [None, True, -1, 0, 1e308, -1e308, 2**64, -(2**63) - 1, 0.5, "", "x" * 300, "\u00e9\u0000", [], {}, [[[]]],
        {"format": 1}, [1, 2, 3], "NaN", "../../../etc/passwd", "P1", "nan"]


def _json_mutants(text: str, rng: random.Random, n: int):
    """``n`` mutants of a JSON document: a value somewhere replaced by an odd one, a key removed or
    added, a list emptied or doubled; each from the seed."""
    doc = json.loads(text)
    for _ in range(n):
        d = json.loads(text)
        node, key = _pick(d, rng)
        op = rng.randrange(4)
        if node is None:
            yield json.dumps(rng.choice(_ODD)).encode()
            continue
        if op == 0 or not isinstance(node[key], (dict, list)):
            node[key] = rng.choice(_ODD)
        elif op == 1 and isinstance(node, dict):
            del node[key]
        elif op == 2 and isinstance(node[key], list):
            node[key] = node[key] * 2 if rng.random() < 0.5 else []
        else:
            if isinstance(node[key], dict):
                node[key]["extra_" + str(rng.randrange(9))] = rng.choice(_ODD)
            else:
                node[key] = rng.choice(_ODD)
        yield json.dumps(d).encode()
    del doc


def _pick(d, rng):
    """A random (container, key) of ``d``: the path goes down while a coin says so."""
    node, key = None, None
    cur = d
    while isinstance(cur, (dict, list)) and cur:
        keys = list(cur) if isinstance(cur, dict) else list(range(len(cur)))
        k = rng.choice(keys)
        node, key = cur, k
        if rng.random() < 0.35:
            break
        cur = cur[k]
    return node, key


def _byte_mutants(data: bytes, rng: random.Random, n: int):
    """``n`` mutants of raw bytes: a byte changed, a chunk cut, doubled or moved, the end cut off."""
    for _ in range(n):
        b = bytearray(data)
        for _ in range(rng.randint(1, 4)):
            if not b:
                break
            i = rng.randrange(len(b))
            j = min(len(b), i + rng.randint(1, 64))
            op = rng.randrange(5)
            if op == 0:
                b[i] = rng.randrange(256)
            elif op == 1:
                del b[i:j]
            elif op == 2:
                b[i:i] = b[i:j]
            elif op == 3:
                b = b[:i]
            else:
                b[i:i] = rng.choice([b"&a ", b"*a", b"{", b"[", b"- ", b": ", b"\n  ", b"null", b".nan", b"1e999"])
        yield bytes(b)


@pytest.fixture(scope="module")
def corpus(small_pipeline):
    """The folder of the small pipeline's run (its out/ holds every artifact), with the mesh seeds
    and a calibration of its model (2 runs per edge: `run` makes none), as fuzz_readers.py's corpus."""
    from riskplan import calibrate

    scenario = str(small_pipeline[0])
    folder = os.path.dirname(scenario)
    sys.path.insert(0, os.path.dirname(readers.__file__))
    import fuzz_readers

    fuzz_readers._meshes(folder)
    doc = calibrate.calibrate(scenario, os.path.join(folder, "out", "model"), runs=2, workers=1, folder=folder)
    calibrate.write(os.path.join(folder, "edge_probabilities.json"), doc)
    return folder


@pytest.mark.parametrize("name", sorted(TARGETS))
def test_seeded_mutations(name, corpus, tmp_path):
    """A few hundred mutations of each seed (random.Random(18)), each read: only the documented
    errors may escape."""
    t = TARGETS[name]
    seeds = readers.seed_files(t, corpus)
    assert seeds, name
    rng = random.Random(18)
    n = 120 if name == "scenario" else 250
    findings = []
    for seed in seeds[:3]:
        data = open(seed, "rb").read()
        assert readers.run_one(t, data, str(tmp_path)) is None  # the seed itself reads
        mutants = list(_byte_mutants(data, rng, n // 2))
        if seed.endswith(".json"):
            mutants += list(_json_mutants(data.decode("utf-8"), rng, n - n // 2))
        elif seed.endswith(".yaml"):  # the same structural mutations, on the YAML's data
            doc = json.dumps(yaml.safe_load(data))
            mutants += [yaml.safe_dump(json.loads(m), sort_keys=False).encode()
                        for m in _json_mutants(doc, rng, n - n // 2)]
        for m in mutants:
            exc = readers.run_one(t, m, str(tmp_path))
            if exc is not None:
                findings.append((os.path.basename(seed), type(exc).__name__, str(exc)[:300], m[:200]))
    assert findings == []


#: The input of each case of cases_readers.py: (target, bytes).
_SHIPPED = open(os.path.join(str(readers.REPO), "scenarios", "tank_field.yaml"), "rb").read()

INPUTS = {
    # KeyError 'discriminator': the one-or-list survey union had no tag list of its own.
    "scenario-survey-without-kind": ("scenario", _SHIPPED.replace(b"survey: {kind: lawnmower", b"survey: {kild: lawnmower")),
    # nlohmann's message echoes the bad byte: it reached Python as a UnicodeDecodeError, not the error.
    "roadmap-json-bad-utf8-key": ("roadmap_json", b'{"format": "riskplan.roadmap", "version": 1, "\xff": 1}'),
    "trajectory-json-bad-utf8-number": ("trajectory_json", b'{"format": "riskplan.trajectory", "version": 1, "t": [4.\xd6]}'),
    "pipeline-json-a-list": ("pipeline_json", b"[1]"),
    "pipeline-json-deep": ("pipeline_json", b"[" * 100000 + b"]" * 100000),
    "pipeline-json-bad-record": ("pipeline_json", b'{"format": "riskplan.pipeline", "version": 1, "stages": {"map": []}}'),
    "artifact-long-unknown-key": ("map_json", b'{"format": "riskplan.map", "version": 1, "' + b"k" * 1_000_000 + b'": 1}'),
    "stl-short-vertex-line": ("mesh_stl", b"solid t\nouter loop\nvertex 1 2\nendloop\nendsolid t\n"),
    "obj-nan-vertex": ("mesh_obj", b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
}


@pytest.mark.parametrize("case", CASES, ids=lambda c: c["id"])
def test_regression(case, tmp_path):
    """Each input a fuzzer found: now one of the reader's documented errors (pipeline.json: a note),
    with the message declared in cases_readers.py."""
    name, data = INPUTS[case["id"]]
    t = TARGETS[name]
    path = os.path.join(str(tmp_path), t.file_name)
    with open(path, "wb") as f:
        f.write(data)
    if name == "pipeline_json":
        notes = t.read(path).notes
        assert len(notes) == 1 and case["message"] in notes[0], notes
        return
    with pytest.raises(t.allowed) as e:
        t.read(path)
    assert case["message"] in str(e.value) and len(str(e.value)) < 1000, str(e.value)[:1000]


@pytest.mark.parametrize("name", ["roadmap_json", "trajectory_json"])
def test_non_utf8_file_name_reaches_the_cpp_reader(name, tmp_path):
    """A file name with a byte that is not UTF-8 is read (the C++ reader gets the bytes) and named in
    the error with U+FFFD."""
    path = os.path.join(os.fsencode(str(tmp_path)), b"bad\xffname.json")
    with open(path, "wb") as f:
        f.write(b"{")
    with pytest.raises(TARGETS[name].allowed) as e:
        TARGETS[name].read(os.fsdecode(path))
    assert "bad\ufffdname.json:1:2: invalid JSON" in str(e.value), str(e.value)
