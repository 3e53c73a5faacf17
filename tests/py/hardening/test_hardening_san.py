"""The cases of cases_san.py, each built here and given to the reader through the bindings: the
message must be the one the docs table lists, and a long key must come back shortened."""
import json

import pytest

from cases_san import CASES
from riskplan import _core as core


def _header(binary: bool, size: int) -> bytes:
    first = b"# Octomap OcTree binary file\n" if binary else b"# Octomap OcTree file\n"
    return first + b"id OcTree\nsize %d\nres 0.5\ndata\n" % size


def _chain(binary: bool, levels: int) -> bytes:
    """`levels` nodes, each the first child of the previous one, the last a leaf."""
    inner, leaf = (b"\x03\x00", b"\x01\x00") if binary else (b"\0\0\0\0\x01", b"\0" * 5)
    return inner * (levels - 1) + leaf


def _roadmap_text(stats_keys: str) -> str:
    return '{"format": "riskplan.roadmap", "version": 1, "stats": {' + stats_keys + "}}"


# id -> (reader, input): reader "map.ot"/"map.bt" loads the bytes as that file, "roadmap" parses text.
BUILD = {
    "map-node-data-100000-deep": ("map.bt", lambda: _header(True, 100000) + _chain(True, 100000)),
    "map-node-data-short": ("map.ot", lambda: _header(False, 17) + _chain(False, 17)[:40]),
    "map-node-data-more-than-header": ("map.ot", lambda: _header(False, 5) + _chain(False, 17)),
    "map-header-joined-line": ("map.ot", lambda: b"# Octomap OcTree file\nid OcTree\nsize 1\nres 0.5 data\n" + _chain(False, 1)),
    "json-object-of-300000-keys": (
        "roadmap", lambda: _roadmap_text(", ".join(f'"k{i}": 0' for i in range(300000)))),
    "json-100000-byte-key": ("roadmap", lambda: _roadmap_text(
        (json.dumps("k" * 56 + "\u00e9" + "x" * 100000, ensure_ascii=False) + ": 0, ") * 2 + '"last": 1')),
}


def test_every_case_is_built():
    assert sorted(BUILD) == sorted(c["id"] for c in CASES)


@pytest.mark.parametrize("case", CASES, ids=[c["id"] for c in CASES])
def test_case(case, tmp_path):
    reader, build = BUILD[case["id"]]
    data = build()
    if reader.startswith("map."):
        path = tmp_path / reader
        path.write_bytes(data)
        with pytest.raises(core.mapping.MapFileError) as e:
            core.mapping.OccupancyMap.load(str(path))
        assert str(path) in str(e.value)
    else:
        with pytest.raises(core.mapping.ArtifactError) as e:
            core.mapping.Roadmap.from_json(data, "case.json")
        assert str(e.value).startswith("case.json: ")
    assert case["exit"] is None
    assert case["message"] in str(e.value)
    assert len(str(e.value)) < 400
